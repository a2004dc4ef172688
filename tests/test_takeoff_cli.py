"""``uavstudy takeoff``: its files, its refusals, and the take-off targets on the default swarm."""
import json
from pathlib import Path

import numpy as np
import pytest

import takeoff_checker
from cli_runner import run_cli
from uavstudy.cli import main
from uavstudy.cli import takeoff as cli
from uavstudy.data import generate_swarm, load_trajectories
from uavstudy.takeoff import CLIMB_DEFAULTS, PLANNERS, TAKEOFF_CAP_S
from uavstudy.takeoff.planners import DEFAULT_BUDGET

DEFAULT = Path(__file__).resolve().parents[1] / "data" / "swarm_minjerk.npz"


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    path = tmp_path_factory.mktemp("data") / "small.npz"
    generate_swarm(40, seed=3, start_range=(10, 18), destination_range=(200, 215)).save(path)
    return path


def _run(capsys, *argv):
    return run_cli(capsys, "takeoff", *argv)


def test_the_command_line_names_agree_with_the_library():
    assert cli.PLANNERS == tuple(PLANNERS) and cli.CAP_S == TAKEOFF_CAP_S
    assert cli.DEFAULT_BUDGET == DEFAULT_BUDGET
    assert (cli.CLIMB_HEIGHT, cli.JOIN_TIME) == (CLIMB_DEFAULTS["height"],
                                                 CLIMB_DEFAULTS["join_time"])


@pytest.mark.parametrize("planner", list(PLANNERS))
def test_it_writes_the_three_files_of_the_format(small, tmp_path, capsys, planner):
    out_dir = tmp_path / "plan"
    code, out, err = _run(capsys, "--data", small, "--planner", planner, "--out-dir", out_dir,
                          "--json", "--launch-tolerance", "0.25")
    assert code == 0 and err == ""
    summary = json.loads(out)
    for key in ("takeoff_makespan_s", "formation_s", "mission_makespan_s", "longest_flight_s",
                "lower_bound_s", "closest_planned_m", "n_pairs_below_threshold",
                "safe_as_planned", "settings", "planning_s", "verification_s", "time_grid"):
        assert key in summary, key
    assert summary["safe_as_planned"] and summary["safe_as_planned_within_tolerance"]
    # only ever "as planned"
    assert "safe" not in summary and "safe_within_tolerance" not in summary
    assert "closest_m" not in summary
    assert summary["lower_bound_s"] <= summary["takeoff_makespan_s"] + 1e-9
    assert summary["takeoff_makespan_s"] <= summary["formation_s"] + 1e-9
    assert summary["longest_flight_s"] <= summary["mission_makespan_s"] + 1e-9
    launch = json.loads((out_dir / "launch.json").read_text())
    assert len(launch["launch_s"]) == len(launch["flight_s"]) == 40
    assert launch["planner"] == planner and launch["ground"] == "absent"
    paths = load_trajectories(out_dir / "paths.npz")
    assert paths.times[0] == 0.0 and paths.metadata["time_grid"] == summary["time_grid"]
    if planner == "climb-offsets":  # its own clock: 0.1 s in the joins (changed on purpose)
        steps = np.unique(np.round(np.diff(paths.times), 9))
        assert steps.tolist() == [0.1, 1.0] and paths.positions.shape[0] == 40
        assert summary["formation_s"] > summary["takeoff_makespan_s"]
    else:
        assert paths.positions.shape == (40, 201, 3)
        assert summary["formation_s"] == summary["takeoff_makespan_s"]
    assert json.loads((out_dir / "summary.json").read_text()) == \
        {k: v for k, v in summary.items() if k not in ("schema_version", "written_files")}
    check = takeoff_checker.check(out_dir)
    assert check["pairs_below"] == []
    assert check["closest_m"] == pytest.approx(summary["closest_planned_m"], abs=1e-9)


def test_text_output_and_force(small, tmp_path, capsys):
    out_dir = tmp_path / "plan"
    code, out, _ = _run(capsys, "--data", small, "--planner", "dsatur", "--out-dir", out_dir)
    assert code == 0 and "dsatur take-off of 40 UAVs" in out and \
        "safe as planned in continuous time" in out
    before = (out_dir / "launch.json").read_text()
    code, _, err = _run(capsys, "--data", small, "--planner", "launch-offsets", "--out-dir",
                        out_dir)
    assert code == 2 and "already holds launch.json" in err and "--force" in err and (out_dir / "launch.json").read_text() == before
    code, _, _ = _run(capsys, "--data", small, "--planner", "launch-offsets", "--out-dir",
                      out_dir, "--force")
    assert code == 0 and json.loads((out_dir / "launch.json").read_text())["planner"] == \
        "launch-offsets"


def _different_clocks(tmp_path):
    path = tmp_path / "clocks.csv"
    rows = ["uav,t,x,y,z"]
    for uav, offset in ((0, 0.0), (1, 0.5)):
        rows += [f"{uav},{k + offset},{10 + k},{10 + uav},{min(k, 3)}" for k in range(5)]
    path.write_text("\n".join(rows) + "\n")
    return path


@pytest.mark.parametrize("argv, message", [
    (["--planner", "nope"], "invalid choice: 'nope'"),
    (["--planner", "dsatur", "--margin", "-0.1"], "--margin must be"),
    (["--planner", "dsatur", "--launch-tolerance", "-1"], "--launch-tolerance must be"),
    (["--planner", "launch-offsets", "--margin", "200"], "3600 s cap"),
    (["--planner", "dsatur", "--climb-height", "1"], "only to --planner climb-offsets"),
    (["--planner", "climb-offsets", "--join-time", "30.5"], "multiple of 1 s"),
    (["--planner", "launch-offsets", "--budget", "-1"], "--budget must be"),
])
def test_bad_input_gets_one_line_and_exit_status_2_before_any_work(small, tmp_path, capsys,
                                                                   argv, message):
    out_dir = tmp_path / "plan"
    argv = ["--data", str(small), *argv, "--out-dir", str(out_dir)]
    if "nope" in argv:
        with pytest.raises(SystemExit) as exit_:
            main(["takeoff", *argv])
        code, err = exit_.value.code, capsys.readouterr().err
    else:
        code, _, err = _run(capsys, *argv)
    assert code == 2 and message in err and err.count("\n") == 1
    assert not out_dir.exists()


def test_a_file_whose_uavs_have_different_clocks_is_refused(tmp_path, capsys):
    code, _, err = _run(capsys, "--data", _different_clocks(tmp_path), "--planner", "dsatur",
                        "--out-dir", tmp_path / "plan")
    assert code == 2 and "same sample times" in err and err.count("\n") == 1
    assert not (tmp_path / "plan").exists()


@pytest.fixture(scope="module")
def default_runs(tmp_path_factory):
    """The default swarm through the command line: DSatur, launch offsets, climb offsets."""
    root = tmp_path_factory.mktemp("default")
    out = {}
    for planner, extra in (("dsatur", []), ("launch-offsets", []), ("climb-offsets", []),
                           ("launch-offsets", ["--launch-tolerance", "0.5"])):
        name = planner + ("-tol" if extra else "")
        assert main(["takeoff", "--data", str(DEFAULT), "--planner", planner, "--out-dir",
                     str(root / name), *extra]) == 0
        out[name] = (root / name, json.loads((root / name / "summary.json").read_text()))
    return out


@pytest.mark.slow
def test_launch_offsets_take_off_in_at_most_065_of_dsatur_on_the_default_swarm(default_runs):
    dsatur = default_runs["dsatur"][1]["takeoff_makespan_s"]
    folder, summary = default_runs["launch-offsets"]
    assert summary["takeoff_makespan_s"] <= 0.65 * dsatur
    assert takeoff_checker.check(folder)["pairs_below"] == []


@pytest.mark.slow
def test_climb_offsets_beat_the_unchanged_bound_and_report_their_own(default_runs):
    """The trackable profile (changed on purpose: 7-9 s joins, not 3 s) still takes off in
    at most half the unchanged paths' bound; its summary gives its own bound only."""
    folder, summary = default_runs["climb-offsets"]
    unchanged = default_runs["launch-offsets"][1]["lower_bound_s"]
    assert "unchanged_lower_bound_s" not in summary and "ratio_to_unchanged_bound" not in summary
    assert summary["takeoff_makespan_s"] <= 0.5 * unchanged
    assert summary["lower_bound_s"] <= summary["takeoff_makespan_s"]
    assert summary["ratio_to_bound"] == pytest.approx(summary["takeoff_makespan_s"]
                                                      / summary["lower_bound_s"])
    assert takeoff_checker.check(folder)["pairs_below"] == []


@pytest.mark.slow
def test_random_launch_errors_within_half_a_second_stay_safe_on_the_default_swarm(default_runs):
    folder, summary = default_runs["launch-offsets-tol"]
    assert summary["safe_as_planned_within_tolerance"]
    launch = np.array(json.loads((folder / "launch.json").read_text())["launch_s"])
    rng = np.random.default_rng(0)
    for _ in range(3):
        moved = launch + rng.uniform(-0.5, 0.5, launch.size)
        assert takeoff_checker.check(folder, launch_s=moved)["pairs_below"] == []


def test_fly_writes_one_draw_of_the_air_that_anyone_can_recount(small, tmp_path, capsys):
    out_dir = tmp_path / "plan"
    code, out, _ = _run(capsys, "--data", small, "--planner", "launch-offsets", "--out-dir",
                        out_dir, "--fly", "--budget", "5", "--flight-seed", "4", "--envelope",
                        "gusty", "--json")
    summary = json.loads(out)
    assert code == 0 and (out_dir / "flown.npz").is_file()
    flown = summary["flown_one_draw"]
    assert flown["flight_seed"] == 4 and flown["envelope"]["name"] == "gusty"
    assert "true state" in flown["checked"] and "risk" in flown["note"]
    assert 0 < flown["max_tracking_error_m"] < 2.0  # it tracks the path, not exactly
    recount = takeoff_checker.recount_draw(out_dir / "flown.npz")
    assert len(recount["pairs_below"]) == flown["pairs_below_2r"]
    assert recount["closest_m"] == pytest.approx(flown["min_separation_m"], abs=1e-9)
    with np.load(out_dir / "flown.npz") as z:
        np.testing.assert_allclose(np.diff(z["times"]), 0.02, atol=1e-9)  # every 50 Hz step
    # the flight's seed is its own: another search seed plans otherwise, flies the same air
    code, out, _ = _run(capsys, "--data", small, "--planner", "dsatur", "--out-dir",
                        tmp_path / "d", "--fly", "--search-seed", "9", "--json")
    assert code == 0 and json.loads(out)["flown_one_draw"]["flight_seed"] == 0


def test_the_same_parameters_give_the_same_bytes(small, tmp_path, capsys):
    for name in ("a", "b"):
        assert _run(capsys, "--data", small, "--planner", "climb-offsets", "--out-dir",
                    tmp_path / name, "--search-seed", "3", "--launch-tolerance", "0.25")[0] == 0
    for file in ("launch.json", "paths.npz"):
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes()
