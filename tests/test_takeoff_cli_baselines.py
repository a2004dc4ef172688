"""``uavstudy takeoff --planner orca | layers`` and ``--fly``: files an independent checker reads.

The checker (``tests/takeoff_checker.py``) imports numpy and json only: it
reads ``launch.json`` and ``paths.npz`` and finds every pair below the
threshold by dense resampling and exact segment minima, its own way; it
recounts the draw that ``--fly`` keeps in ``flown.npz`` from that file alone.
"""
import json
import sys

import numpy as np
import pytest

import takeoff_checker
from cli_runner import run_cli
from uavstudy.cli import main
from uavstudy.cli import takeoff as cli
from uavstudy.data import generate_swarm, load_trajectories


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    path = tmp_path_factory.mktemp("data") / "small.npz"
    generate_swarm(30, seed=3, start_range=(10, 17), destination_range=(200, 212)).save(path)
    return path


def _run(capsys, *argv):
    return run_cli(capsys, "takeoff", *argv)


def test_the_baselines_are_planners_of_the_command_line():
    assert set(cli.BASELINES) == {"orca", "layers"}
    from uavstudy.takeoff import ENVELOPES

    assert cli.ENVELOPES == tuple(ENVELOPES)


@pytest.mark.parametrize("planner, extra", [("orca", ["--margin", "0.1"]),
                                            ("layers", [])])
def test_a_baseline_writes_the_three_files_and_the_checker_agrees(small, tmp_path, capsys,
                                                                  planner, extra):
    out_dir = tmp_path / planner
    code, out, err = _run(capsys, "--data", small, "--planner", planner, "--out-dir", out_dir,
                          "--json", *extra)
    assert code == 0 and err == ""
    summary = json.loads(out)
    launch = json.loads((out_dir / "launch.json").read_text())
    assert launch["planner"] == planner and launch["ground"] == "absent"
    assert len(launch["launch_s"]) == len(launch["flight_s"]) == 30
    assert launch["threshold_m"] == pytest.approx(1.0 + (0.1 if planner == "orca" else 0.0))
    paths = load_trajectories(out_dir / "paths.npz")
    assert paths.positions.shape[0] == 30 and paths.times[0] == 0.0
    assert max(launch["flight_s"]) <= paths.times[-1] + 1e-9
    check = takeoff_checker.check(out_dir)
    assert len(check["pairs_below"]) == summary["n_pairs_below_threshold"]
    assert summary["safe_as_planned"] == (check["pairs_below"] == [])
    assert check["closest_m"] == pytest.approx(summary["closest_planned_m"], abs=1e-9)
    assert summary["lower_bound_s"] is None  # the paths changed: no bound of ours applies
    assert summary["baseline"]["n_reached"] <= 30
    assert json.loads((out_dir / "summary.json").read_text()) == \
        {k: v for k, v in summary.items() if k not in ("schema_version", "written_files")}


def test_layers_keep_2r_as_planned_and_orca_reports_its_pad_pairs(small, tmp_path, capsys):
    for planner in ("layers", "orca"):
        code, out, _ = _run(capsys, "--data", small, "--planner", planner, "--out-dir",
                            tmp_path / planner, "--json")
        summary = json.loads(out)
        if planner == "layers":
            assert summary["safe_as_planned"] and summary["baseline"]["n_waves"] >= 1
        else:  # launched at once, the pads closer than 2R are below 2R at the launch
            assert summary["baseline"]["pad_pairs"] > 0 and not summary["safe_as_planned"]


@pytest.mark.parametrize("planner", ["dsatur", "launch-offsets", "layers"])
def test_flown_npz_shows_the_summary_numbers_to_the_independent_checker(small, tmp_path,
                                                                         capsys, planner):
    out_dir = tmp_path / "plan"
    code, out, _ = _run(capsys, "--data", small, "--planner", planner, "--out-dir", out_dir,
                        "--fly", "--budget", "5", "--json")
    assert code == 0
    flown = json.loads(out)["flown_one_draw"]
    with np.load(out_dir / "flown.npz") as z:
        n_uavs = z["positions"].shape[0]
        launched = z["launch_s"]
    assert n_uavs == 30 and flown["envelope"]["name"] == "default"
    planned = np.array(json.loads((out_dir / "launch.json").read_text())["launch_s"])
    assert np.all(np.abs(launched - planned) < 0.02 + 1e-9)  # at the autopilot's next step
    check = takeoff_checker.recount_draw(out_dir / "flown.npz")  # 2R, on the true state
    assert len(check["pairs_below"]) == flown["pairs_below_2r"]
    assert check["closest_m"] == pytest.approx(flown["min_separation_m"], abs=1e-9)


def test_fly_in_calm_air_flies_closer_to_the_plan(small, tmp_path, capsys):
    errors = {}
    for name in ("calm", "default"):
        code, out, _ = _run(capsys, "--data", small, "--planner", "dsatur", "--out-dir",
                            tmp_path / name, "--fly", "--json", "--envelope", name)
        flown = json.loads(out)["flown_one_draw"]
        assert code == 0 and flown["envelope"]["gust_sd_m_s"] == (0.0 if name == "calm" else 0.5)
        errors[name] = flown["rms_tracking_error_m"]
    assert errors["calm"] < errors["default"] / 3


def test_orca_at_another_schedules_launch_times(small, tmp_path, capsys):
    assert _run(capsys, "--data", small, "--planner", "dsatur", "--out-dir",
                tmp_path / "d")[0] == 0
    given = np.array(json.loads((tmp_path / "d" / "launch.json").read_text())["launch_s"])
    code, out, _ = _run(capsys, "--data", small, "--planner", "orca", "--out-dir",
                        tmp_path / "o", "--orca-launches", tmp_path / "d" / "launch.json",
                        "--json")
    assert code == 0
    got = np.array(json.loads((tmp_path / "o" / "launch.json").read_text())["launch_s"])
    # each UAV joins ORCA at its launch, rounded up to ORCA's 0.1 s step
    assert np.all(got >= given - 1e-9) and np.all(got - given < 0.1 + 1e-9)
    assert json.loads(out)["takeoff_makespan_s"] == pytest.approx(given.max(), abs=0.1)


def test_orca_gives_the_same_bytes_for_the_same_parameters(small, tmp_path, capsys):
    for name in ("a", "b"):
        assert _run(capsys, "--data", small, "--planner", "orca", "--out-dir",
                    tmp_path / name, "--search-seed", "2")[0] == 0
    for file in ("launch.json", "paths.npz"):
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes()


def _no_times(tmp_path):
    path = tmp_path / "no_times.csv"
    path.write_text("uav,x,y,z\n0,1,2,3\n0,2,3,4\n")
    return path


def _npz_without_times(tmp_path):
    path = tmp_path / "no_times.npz"
    np.savez(path, positions=np.zeros((2, 3, 3)))
    return path


def _no_launches(tmp_path):
    path = tmp_path / "launch.json"
    path.write_text(json.dumps({"flight_s": [1.0]}))
    return path


@pytest.mark.parametrize("argv, message", [
    (["--planner", "rrt"], "invalid choice: 'rrt'"),
    (["--planner", "orca", "--margin", "-0.5"], "--margin must be"),
    (["--planner", "layers", "--fly", "--envelope", "stormy"], "invalid choice: 'stormy'"),
    (["--planner", "layers", "--fly", "--flight-seed", "-1"], "--flight-seed must be"),
    (["--planner", "dsatur", "--envelope", "calm"], "apply only with --fly"),
    (["--planner", "dsatur", "--flight-seed", "3"], "apply only with --fly"),
    (["--planner", "orca", "--launch-tolerance", "0.5"], "only to the take-off planners"),
    (["--planner", "layers", "--orca-launches", "x.json"], "only to --planner orca"),
    (["--planner", "orca", "--layers-launch", "at_once"], "only to --planner layers"),
    (["--planner", "dsatur", "--fly", "--rotorpy", "-2"], "--rotorpy must be"),
])
def test_bad_input_gets_one_line_and_exit_status_2(small, tmp_path, capsys, argv, message):
    out_dir = tmp_path / "plan"
    argv = ["--data", str(small), *argv, "--out-dir", str(out_dir)]
    if "rrt" in argv or "stormy" in argv:
        with pytest.raises(SystemExit) as exit_:
            main(["takeoff", *argv])
        code, err = exit_.value.code, capsys.readouterr().err
    else:
        code, _, err = _run(capsys, *argv)
    assert code == 2 and message in err and err.count("\n") == 1, err
    assert not out_dir.exists()


@pytest.mark.parametrize("make", [_no_times, _npz_without_times])
def test_a_file_without_times_gets_one_line(tmp_path, capsys, make):
    code, _, err = _run(capsys, "--data", make(tmp_path), "--planner", "layers", "--out-dir",
                        tmp_path / "plan")
    assert code == 2 and err.count("\n") == 1 and ("times" in err or "uav,t,x,y,z" in err)
    assert not (tmp_path / "plan").exists()


def test_a_launch_file_without_launch_times_gets_one_line(small, tmp_path, capsys):
    code, _, err = _run(capsys, "--data", small, "--planner", "orca", "--orca-launches",
                        _no_launches(tmp_path), "--out-dir", tmp_path / "plan")
    assert code == 2 and "holds no launch_s" in err and err.count("\n") == 1
    assert not (tmp_path / "plan").exists()


@pytest.mark.parametrize("module, argv, extra", [
    ("pyrvo", ["--planner", "orca"], "pip install 'uavstudy[orca]'"),
    ("rotorpy.controllers.quadrotor_control", ["--planner", "dsatur", "--fly", "--rotorpy", "1"],
     "pip install 'uavstudy[rotorpy]'"),
])
def test_a_missing_extra_is_named_in_one_line(small, tmp_path, capsys, monkeypatch, module,
                                              argv, extra):
    monkeypatch.setitem(sys.modules, module, None)  # import fails as if not installed
    code, _, err = _run(capsys, "--data", small, *argv, "--out-dir", tmp_path / "plan")
    assert code == 2 and extra in err and err.count("\n") == 1
    assert not (tmp_path / "plan").exists()
