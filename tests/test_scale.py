"""Swarm size and density (issue 18): the range rules, their refusals, and chapter 7's sweep task."""
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

from uavstudy import InputError, generate_swarm, load_trajectories
from cli_runner import run_cli
from uavstudy.data.swarm import RANGE_RULES, range_rule
from uavstudy.icdab import Swarm, detect_collisions
from uavstudy.icdab.pads import expected_pad_pairs, pad_pairs

ROOT = Path(__file__).resolve().parents[1]


def run(args, capsys):
    return run_cli(capsys, *args)


@pytest.mark.parametrize("n", [250, 500, 2000, 10_000])
def test_constant_density_keeps_the_paper_density(n):
    (s_lo, s_hi), (d_lo, d_hi) = range_rule(n, "constant_density")
    # UAVs per square metre of the take-off and of the landing square, as at 500 UAVs
    assert n / (s_hi - s_lo) ** 2 == pytest.approx(500 / 40.0 ** 2, rel=1e-12)
    assert n / (d_hi - d_lo) ** 2 == pytest.approx(500 / 100.0 ** 2, rel=1e-12)
    assert (s_lo, d_lo) == (10.0, 200.0)  # widened from the low ends
    assert range_rule(n, "paper") == ((10.0, 50.0), (200.0, 300.0))


def test_constant_density_draws_from_the_wider_squares():
    s = generate_swarm(2000, 4, ranges="constant_density")
    wp = s.waypoints
    assert wp[:, 0, :2].min() >= 10.0 and wp[:, 0, :2].max() <= 90.0
    assert wp[:, 2, :2].min() >= 200.0 and wp[:, 2, :2].max() <= 400.0
    # the draws fill the square: the largest start coordinate is near its top
    assert wp[:, 0, :2].max() > 89.0
    assert s.metadata["ranges"] == "constant_density"
    assert s.metadata["start_range"] == [10.0, 90.0]
    # the same uniform draws, rescaled: the paper's swarm of the same seed, widened
    p = generate_swarm(2000, 4)
    k = np.sqrt(2000 / 500)
    np.testing.assert_allclose(wp[:, 0, :2], 10.0 + k * (p.waypoints[:, 0, :2] - 10.0),
                               rtol=1e-12)


def test_the_default_stays_the_same_bytes():
    a, b = generate_swarm(500, 0), generate_swarm(500, 0, ranges="paper")
    assert a.equals(b) and "ranges" not in a.metadata
    assert a.metadata == load_trajectories(ROOT / "data" / "swarm_minjerk.npz").metadata


def test_constant_density_pads_match_their_expectation():
    # closer-than-2R pad pairs over ten swarms against the closed form, at 1,000 UAVs
    n, seen = 1000, []
    for seed in range(10):
        s = generate_swarm(n, seed, ranges="constant_density")
        seen.append(len(pad_pairs(s.positions, 1.0)["takeoff"]))
    side = np.diff(range_rule(n, "constant_density")[0])[0]
    expected = expected_pad_pairs(n, 1.0, side)
    assert abs(np.mean(seen) - expected) < 4 * np.sqrt(expected / 10)
    # the paper's areas hold twice the UAVs per square metre: about twice the pairs per UAV
    paper = np.mean([len(pad_pairs(generate_swarm(n, s).positions, 1.0)["takeoff"])
                     for s in range(3)])
    assert paper > 1.6 * np.mean(seen)


@pytest.mark.parametrize("bad", ["dense", "", None, 3])
def test_unknown_rule_is_one_line(bad):
    with pytest.raises(InputError, match="ranges"):
        generate_swarm(10, 0, ranges=bad)


def test_cli_ranges(tmp_path, capsys):
    out = tmp_path / "s.npz"
    code, stdout, err = run(["generate", "--n-uavs", "40", "--ranges", "constant-density",
                             "--out", str(out)], capsys)
    assert code == 0 and "ranges constant-density" in stdout
    assert load_trajectories(out).equals(generate_swarm(40, 0, ranges="constant_density"))
    code, stdout, err = run(["generate", "--n-uavs", "40", "--ranges", "dense", "--out",
                             str(tmp_path / "t.npz")], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "--ranges 'dense'" in err and "constant-density" in err
    assert not (tmp_path / "t.npz").exists()


def test_memory_guard_refuses_before_any_work(tmp_path, capsys, monkeypatch):
    import uavstudy._memory as memory

    monkeypatch.setattr(memory, "available_memory", lambda meminfo=None: 10 ** 9)
    with pytest.raises(InputError, match=r"needs about .* available"):
        generate_swarm(2_000_000, 0, ranges="constant_density")
    code, _, err = run(["generate", "--n-uavs", "2000000", "--ranges", "constant-density",
                        "--out", str(tmp_path / "big.npz")], capsys)
    assert code == 2 and "needs about 9.0 GB" in err and "953.7 MB" in err
    assert not (tmp_path / "big.npz").exists()


def test_range_rule_is_a_grid_key():
    from uavstudy.sweep import run_grid

    r = run_grid("icdab", {"n_uavs": [30], "ranges": ["paper", "constant-density"],
                           "verify": [False]}, seeds="0:1", workers=1)
    assert r.failed == 0
    assert r.table["ranges"].tolist() == ["paper", "constant_density"]
    sparse = Swarm(generate_swarm(30, 0, ranges="constant_density")).conflicts("linear")
    assert r.table["n_pairs"].tolist()[1] == sparse.n_pairs
    with pytest.raises(InputError, match="ranges"):
        run_grid("icdab", {"n_uavs": [30], "ranges": ["dense"]}, workers=1)


def test_scale_cell_against_its_parts():
    """One cell's record against each step run on its own, and checked independently."""
    from uavstudy.studies.scale_cells import scale_cell
    from uavstudy.takeoff import plan_launch_offsets, verify_takeoff

    params = {"n_uavs": 60, "ranges": "constant_density", "strategies": "dsatur+launch_offsets",
              "budget": 3}
    rec = scale_cell(params, 1)
    swarm = generate_swarm(60, 1, ranges="constant_density")
    brute = detect_collisions(swarm.positions, method="brute")
    assert rec["pairs_linear"] == brute.n_pairs
    assert rec["pairs_samples"] == detect_collisions(swarm.positions, method="brute",
                                                     time_model="samples").n_pairs
    plan = plan_launch_offsets(swarm, budget=3)
    assert rec["launch_offsets_takeoff_makespan_s"] == plan.takeoff_makespan_s
    assert rec["launch_offsets_safe"] and verify_takeoff(plan).safe
    assert rec["dsatur_safe"] and rec["dsatur_takeoff_makespan_s"] > 0
    assert rec["standard_takeoff_makespan_s"] is None and rec["icdab_safe"] is None
    assert all(rec[k] >= 0 for k in ("detection_s", "shifts_s", "planning_s",
                                      "verification_s", "dsatur_s"))


@pytest.mark.parametrize("bad, match", [({"strategies": "fastest"}, "strategy"),
                                        ({"ranges": "dense"}, "ranges"),
                                        ({"n_uavs": 1}, "n_uavs")])
def test_scale_task_refuses_bad_cells(bad, match):
    from uavstudy.sweep import run_grid

    with pytest.raises(InputError, match=match):
        run_grid("swarm_scaling", {k: [v] for k, v in bad.items()}, workers=1)


def test_expected_growth():
    from uavstudy.studies.scale_cells import expected_growth

    assert expected_growth(1000, 500, 240.0, "paper") == pytest.approx(
        240.0 * 1000 * 999 / (500 * 499))
    assert expected_growth(1000, 500, 240.0, "constant_density") == pytest.approx(
        240.0 * 1000 * 999 / (500 * 499) / 2)


def test_chunked_checker_agrees_with_the_all_pairs_checker(tmp_path):
    """The benchmark's chunked checker and the tests' checker: the same answer, safe or not."""
    spec = importlib.util.spec_from_file_location("chunked_checker",
                                                  ROOT / "benchmarks" / "chunked_checker.py")
    chunked = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(chunked)
    import takeoff_checker
    from uavstudy.takeoff import plan_launch_offsets

    plan = plan_launch_offsets(generate_swarm(80, 2), budget=2)
    for name, launch in (("planned", plan.launch_s), ("late", plan.launch_s * 0.5)):
        folder = tmp_path / name
        folder.mkdir()
        (folder / "launch.json").write_text(json.dumps(
            {"launch_s": launch.tolist(), "flight_s": plan.flight_s.tolist(),
             "threshold_m": plan.threshold_m}))
        np.savez(folder / "paths.npz", positions=plan.positions, times=plan.times)
        a, b = takeoff_checker.check(str(folder)), chunked.check(str(folder))
        assert a["closest_m"] == b["closest_m"] and a["closest_pair"] == b["closest_pair"]
        assert sorted(a["pairs_below"]) == sorted(b["pairs_below"])
        assert bool(a["pairs_below"]) == (name == "late")
