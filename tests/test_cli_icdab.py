"""``uavstudy icdab`` and ``uavstudy sweep-safe-distance``."""
import json
import zipfile

import numpy as np
import pytest

from cli_runner import run_cli
from uavstudy.cli import main
from uavstudy.data import generate_swarm, load_trajectories
from uavstudy.icdab.detection import detect_collisions


@pytest.fixture(scope="module")
def data_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("data") / "small.npz"
    generate_swarm(60, seed=5, start_range=(10, 20), destination_range=(40, 50)).save(path)
    return path


_run = run_cli


def test_json_record(capsys, data_file):
    code, out, err = _run(capsys, "icdab", "--data", data_file, "--json", "--ground", "absent")
    assert code == 0 and err == ""
    rec = json.loads(out)
    assert list(rec)[:2] == ["schema_version", "data"] and rec["schema_version"] == 1
    det = rec["detection"]
    for key in ("n_pairs", "n_uavs", "n_events", "list_count"):
        assert isinstance(det[key], int)
    assert det["n_pairs"] == len(det["pairs"]) and det["n_uavs"] == len(det["uavs"])
    truth = detect_collisions(load_trajectories(data_file), method="brute", time_model="samples")
    assert det["pairs"] == truth.pairs.tolist() and det["threshold_m"] == 1.0
    av = rec["avoidance"]
    for key in ("mode", "converged", "n_manipulations", "n_remaining_pairs", "batching_list",
                "tracking_array", "n_listed_uavs"):
        assert key in av
    assert av["n_listed_uavs"] == len(av["batching_list"])
    assert sum(av["tracking_array"]) == av["n_manipulations"]
    for key in ("n_batches", "largest_batch", "sizes"):
        assert key in rec["batching"] and key in rec["baseline_batching"]
    assert rec["batching"]["n_batched_uavs"] == len(rec["batching"]["batched_uavs"])
    v = rec["verification"]
    assert v["n_pairs"] == 0 and v["delay_s"] > 0 and v["safe"] is True
    assert v["takeoff_makespan_s"] == v["delay_s"] * (rec["batching"]["n_batches"] - 1)
    assert av["mode"] == "modified" and rec["parameters"]["padding"] == "triangle"
    assert rec["parameters"]["direction"] == "z"


def test_text_output(capsys, data_file):
    code, out, _ = _run(capsys, "icdab", "--data", data_file, "--no-verify")
    assert code == 0 and "detection" in out and "batches" in out


def test_out_dir_writes_safe_batches(capsys, tmp_path, data_file):
    code, out, err = _run(capsys, "icdab", "--data", data_file, "--out-dir", tmp_path, "--json",
                          "--no-verify")
    assert code == 0 and err == ""
    after = load_trajectories(tmp_path / "trajectories_after_avoidance.npz")
    record = json.loads((tmp_path / "batches.json").read_text())
    batches = record["batches"]
    flat = sorted(u for b in batches for u in b)
    assert flat == list(range(60))  # each UAV exactly once, 0-based
    for b in batches:  # checked independently, by the brute-force reference
        assert detect_collisions(after.positions[b], method="brute",
                                 time_model="samples").n_pairs == 0
    assert json.loads(out)["batching"]["sizes"] == [len(b) for b in batches]
    assert json.loads(out)["written_files"] == [str(tmp_path / "trajectories_after_avoidance.npz"),
                                                str(tmp_path / "batches.json")]


def _shifted_by_hand(positions, batches, delay_samples):
    """Every UAV on one clock, batch b launched b * delay samples late, and where it is in the air.

    Written here, not taken from the pipeline, so that the check below is independent of it.
    """
    n, s, _ = positions.shape
    total = s + (len(batches) - 1) * delay_samples
    out = np.zeros((n, total, 3))
    active = np.zeros((n, total), dtype=bool)
    for b, members in enumerate(batches):
        start = b * delay_samples
        for u in members:
            out[u, :start] = positions[u, 0]
            out[u, start:start + s] = positions[u]
            out[u, start + s:] = positions[u, -1]
            active[u, start:start + s] = True
    return out, active


@pytest.mark.parametrize("padding", ["triangle", "smooth"])
def test_out_dir_schedule_is_collision_free_in_continuous_time(capsys, tmp_path, data_file,
                                                                padding):
    # the default command: continuous time; the written files, reloaded and checked by the
    # all-pairs closed-form reference over the whole shifted schedule
    code, out, err = _run(capsys, "icdab", "--data", data_file, "--out-dir", tmp_path, "--json",
                          "--padding", padding)
    assert code == 0 and err == ""
    rec = json.loads(out)
    assert rec["verification"]["time_model"] == "linear" and rec["verification"]["safe"]
    after = load_trajectories(tmp_path / "trajectories_after_avoidance.npz")
    written = json.loads((tmp_path / "batches.json").read_text())
    assert written["time_model"] == "linear" and written["safe"] is True
    dt = float(after.times[1] - after.times[0])
    m = written["delay_samples"]
    assert m * dt == written["delay_s"] == rec["verification"]["delay_s"]
    g, active = _shifted_by_hand(after.positions, written["batches"], m)
    check = detect_collisions(g, active=active, method="brute", time_model="linear")
    assert check.n_pairs == 0
    # and the same schedule one sample sooner is not safe (the delay is the smallest)
    g, active = _shifted_by_hand(after.positions, written["batches"], m - 1)
    assert detect_collisions(g, active=active, method="brute", time_model="linear").n_pairs > 0


def test_the_paper_reading_is_checked_at_the_samples(capsys, data_file):
    code, out, _ = _run(capsys, "icdab", "--data", data_file, "--json", "--time-model", "samples")
    rec = json.loads(out)
    assert code == 0 and rec["parameters"]["time_model"] == "samples"
    assert rec["verification"]["time_model"] == "samples"
    assert rec["batching"]["time_model"] == rec["baseline_batching"]["time_model"] == "samples"
    assert rec["detection"]["time_model"] == "samples"
    assert rec["detection_linear"]["time_model"] == "linear"
    # continuous time sees every pair the samples see
    assert set(map(tuple, rec["detection"]["pairs"])) <= set(map(tuple,
                                                                 rec["detection_linear"]["pairs"]))


def test_standard_mode_reports_no_convergence(capsys, data_file):
    code, out, _ = _run(capsys, "icdab", "--data", data_file, "--mode", "standard",
                        "--budget", "100", "--json", "--no-verify")
    rec = json.loads(out)
    assert code == 0 and rec["avoidance"]["converged"] is False
    assert rec["avoidance"]["n_manipulations"] == 100 == sum(rec["avoidance"]["tracking_array"])
    assert rec["avoidance"]["budget_exhausted"] is True and rec["verification"] is None
    assert len(rec["avoidance"]["tracking_array"]) == 60


def test_authors_mat(capsys, authors_path):
    code, out, _ = _run(capsys, "icdab", "--data", authors_path, "--threshold", "0.5",
                        "--json", "--no-verify")
    assert code == 0 and json.loads(out)["detection"]["list_count"] == 252


def _nan_file(tmp_path):
    path = tmp_path / "nan.npz"
    good = generate_swarm(5, seed=0)
    good.save(path)
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["positions"] = arrays["positions"].copy()
    arrays["positions"][2, 7, 1] = np.nan
    with zipfile.ZipFile(path, "w") as zf:
        for name, arr in arrays.items():
            with zf.open(f"{name}.npy", "w") as fh:
                np.lib.format.write_array(fh, arr)
    return path


def _wrong_shape_file(tmp_path):
    from scipy.io import savemat

    path = tmp_path / "wrong.mat"
    savemat(path, {"X": np.zeros((20, 4)), "Y": np.zeros((20, 4)), "Z": np.zeros((21, 4)),
                   "X_input": np.zeros((4, 3)), "Y_input": np.zeros((4, 3)),
                   "Z_input": np.zeros((4, 3))})
    return path


@pytest.mark.parametrize("extra, match", [
    (["--collision-radius", "0"], "collision-radius"),
    (["--collision-radius", "-1"], "collision-radius"),
    (["--safe-distance", "0"], "safe-distance"),
    (["--limit", "0"], "limit"),
    (["--k", "0"], "--k"),
    (["--threshold", "-2"], "threshold"),
    (["--budget", "0"], "budget"),
    (["--time-model", "exact"], "time-model"),
    (["--padding", "round"], "padding"),
    (["--airborne-only", "--ground", "present"], "airborne-only"),
])
def test_bad_values_exit_2_without_writing(capsys, tmp_path, data_file, extra, match):
    code, out, err = _run(capsys, "icdab", "--data", data_file, "--out-dir", tmp_path, *extra)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and match in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("maker, match", [(_nan_file, "finite"), (_wrong_shape_file, "equal 2-D")])
def test_bad_datasets_exit_2(capsys, tmp_path, maker, match):
    path = maker(tmp_path)
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    code, out, err = _run(capsys, "icdab", "--data", path, "--out-dir", out_dir)
    assert code == 2 and err.count("\n") == 1 and match in err
    assert list(out_dir.iterdir()) == []


def test_missing_data_file(capsys, tmp_path):
    code, _, err = _run(capsys, "icdab", "--data", tmp_path / "nope.npz")
    assert code == 2 and "does not exist" in err and err.count("\n") == 1


@pytest.mark.parametrize("where", ["missing", "file", "proc"])
def test_unwritable_save_folder(capsys, tmp_path, data_file, where):
    target = {"missing": tmp_path / "no" / "such", "file": data_file, "proc": "/proc"}[where]
    code, out, err = _run(capsys, "icdab", "--data", data_file, "--out-dir", target)
    if where == "proc" and code == 0:
        pytest.skip("/proc accepts files on this system")
    assert code == 2 and out == "" and err.count("\n") == 1 and "--out-dir" in err


def test_sweep_writes_csv(capsys, tmp_path, data_file):
    out_csv = tmp_path / "sweep.csv"
    code, out, err = _run(capsys, "sweep-safe-distance", "--data", data_file, "--values",
                          "0.5, 2.3", "--out", out_csv, "--ground", "absent")
    assert code == 0 and out_csv.is_file()
    import pandas as pd

    table = pd.read_csv(out_csv, index_col="safe_distance_m")
    assert table.index.tolist() == [0.5, 2.3]
    assert err == ""  # standard error is not a terminal here: no progress bar
    assert "n_remaining_pairs" in out and "delay_s" in table.columns


def test_sweep_json(capsys, data_file):
    code, out, _ = _run(capsys, "sweep-safe-distance", "--data", data_file, "--values", "0.5",
                        "--json", "--no-progress", "--no-verify")
    rec = json.loads(out)
    rows = rec["rows"]
    assert code == 0 and len(rows) == 1 == rec["n_rows"] and rows[0]["safe_distance_m"] == 0.5
    assert {"n_listed_uavs", "n_batches", "largest_batch", "n_remaining_pairs"} <= set(rows[0])
    assert "delay_s" not in rows[0] and "batching_list" not in rows[0]


@pytest.mark.parametrize("values", ["", "0.5,abc", "0.5,-1", "0"])
def test_sweep_bad_values(capsys, tmp_path, data_file, values):
    out_csv = tmp_path / "sweep.csv"
    code, out, err = _run(capsys, "sweep-safe-distance", "--data", data_file, "--values", values,
                          "--out", out_csv)
    assert code == 2 and err.count("\n") == 1 and not out_csv.exists()


def test_help_lists_every_option(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["icdab", "--help"])
    out = capsys.readouterr().out
    assert exc.value.code == 0
    for flag in ("--data", "--collision-radius", "--safe-distance", "--limit", "--mode",
                 "--out-dir", "--json", "--threshold", "--k", "--padding", "--direction",
                 "--alignment", "--ground", "--budget", "--time-model", "--airborne-only"):
        assert flag in out
    with pytest.raises(SystemExit):
        main(["sweep-safe-distance", "--help"])
    out = capsys.readouterr().out
    assert "--values" in out and "--out" in out


def test_the_command_lists_agree_with_the_library():
    from uavstudy.cli import icdab as cli
    from uavstudy.icdab import avoidance, direction_names, padding_names, schedule, strategies

    assert cli.MODES == avoidance.MODES and cli.ALIGNMENTS == strategies.ALIGNMENTS
    assert cli.GROUND_RULES == schedule.GROUND_RULES
    assert cli.DEFAULT_BUDGET == avoidance.DEFAULT_BUDGET
    assert set(cli.PADDINGS) <= set(padding_names())
    assert set(cli.DIRECTIONS) <= set(direction_names())
    assert cli.DIRECTIONS == avoidance.DIRECTIONS


def test_no_progress_bar_off_a_terminal_or_with_json(capsys, data_file, monkeypatch):
    import sys

    from uavstudy.cli._common import show_progress
    from uavstudy.cli import build_parser

    args = build_parser().parse_args(["sweep-safe-distance", "--data", str(data_file),
                                      "--values", "0.5"])
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    assert show_progress(args) is True
    args.json = True
    assert show_progress(args) is False
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False, raising=False)
    args.json = False
    assert show_progress(args) is False


def test_a_swarm_too_large_is_refused_from_the_file_header(capsys, data_file, monkeypatch):
    from uavstudy import _memory
    from uavstudy.data import trajectory_set

    def no_load(path):
        raise AssertionError("the file was read")

    monkeypatch.setattr(_memory, "available_memory", lambda *a: 1_000_000)
    monkeypatch.setattr(trajectory_set, "load_trajectories", no_load)
    code, out, err = _run(capsys, "icdab", "--data", data_file, "--json")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "ICDAB on 60 UAVs x 201 samples needs about" in err and "MemAvailable" in err


def test_a_closed_pipe_ends_quietly(data_file):
    import subprocess
    import sys

    # the reader is gone before the record is written: `uavstudy icdab --json | head -c 0`
    cmd = (f"{sys.executable} -m uavstudy.cli icdab --data {data_file} --json --no-verify "
           f"| head -c 0; exit ${{PIPESTATUS[0]}}")
    proc = subprocess.run(cmd, shell=True, executable="/bin/bash", capture_output=True,
                          text=True, timeout=120)
    assert proc.stderr == "" and proc.returncode == 0
    cmd = f"{sys.executable} -m uavstudy.cli icdab --data {data_file} --json | head -c 20"
    proc = subprocess.run(cmd, shell=True, executable="/bin/bash", capture_output=True,
                          text=True, timeout=120)
    assert proc.stdout == '{"schema_version": 1' and proc.stderr == ""


def test_smooth_padding_paths_keep_within_the_flight_limits(capsys, tmp_path, data_file):
    from uavstudy.icdab.flyability import flyability

    code, out, _ = _run(capsys, "icdab", "--data", data_file, "--padding", "smooth",
                        "--out-dir", tmp_path, "--json", "--no-verify")
    assert code == 0 and json.loads(out)["parameters"]["padding"] == "smooth"
    after = load_trajectories(tmp_path / "trajectories_after_avoidance.npz")
    assert json.loads(out)["avoidance"]["n_manipulations"] > 0
    assert flyability(after)["n_unflyable"] == 0
    code, out, _ = _run(capsys, "icdab", "--data", data_file, "--out-dir", tmp_path, "--json",
                        "--no-verify", "--force")
    after = load_trajectories(tmp_path / "trajectories_after_avoidance.npz")
    assert flyability(after)["n_unflyable"] > 0  # the paper's triangle does not
