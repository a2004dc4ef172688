"""``uavstudy icdab`` and ``uavstudy sweep-safe-distance``."""
import json
import zipfile

import numpy as np
import pytest

from uavstudy.cli import main
from uavstudy.data import generate_swarm, load_trajectories
from uavstudy.icdab.detection import detect_collisions


@pytest.fixture(scope="module")
def data_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("data") / "small.npz"
    generate_swarm(60, seed=5, start_range=(10, 20), destination_range=(40, 50)).save(path)
    return path


def _run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_json_record(capsys, data_file):
    code, out, err = _run(capsys, "icdab", "--data", data_file, "--json", "--ground", "absent")
    assert code == 0
    rec = json.loads(out)
    for key in ("pairs", "uavs", "events"):
        assert isinstance(rec["detection"][key], int)
    for key in ("mode", "converged", "manipulations", "remaining_pairs", "batching_list"):
        assert key in rec["avoidance"]
    for key in ("batches", "largest", "sizes"):
        assert key in rec["batching"] and key in rec["baseline_batching"]
    assert rec["verification"]["collisions"] == 0 and rec["verification"]["delta"] > 0
    assert rec["avoidance"]["mode"] == "modified"


def test_text_output(capsys, data_file):
    code, out, _ = _run(capsys, "icdab", "--data", data_file, "--no-verify")
    assert code == 0 and "detection" in out and "batches" in out


def test_save_writes_safe_batches(capsys, tmp_path, data_file):
    code, out, _ = _run(capsys, "icdab", "--data", data_file, "--save", tmp_path, "--json",
                        "--no-verify")
    assert code == 0
    after = load_trajectories(tmp_path / "trajectories_after_avoidance.npz")
    record = json.loads((tmp_path / "batches.json").read_text())
    batches = record["batches"]
    flat = sorted(u for b in batches for u in b)
    assert flat == list(range(60))  # each UAV exactly once, 0-based
    for b in batches:  # checked independently, by the brute-force reference
        assert detect_collisions(after.positions[b], 0.5, method="brute").n_pairs == 0
    assert json.loads(out)["batching"]["sizes"] == [len(b) for b in batches]


def test_standard_mode_reports_no_convergence(capsys, data_file):
    code, out, _ = _run(capsys, "icdab", "--data", data_file, "--mode", "standard",
                        "--budget", "100", "--json", "--no-verify")
    rec = json.loads(out)
    assert code == 0 and rec["avoidance"]["converged"] is False
    assert rec["avoidance"]["manipulations"] == 100 == sum(rec["avoidance"]["tracking_array"])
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
])
def test_bad_values_exit_2_without_writing(capsys, tmp_path, data_file, extra, match):
    code, out, err = _run(capsys, "icdab", "--data", data_file, "--save", tmp_path, *extra)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and match in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("maker, match", [(_nan_file, "finite"), (_wrong_shape_file, "equal 2-D")])
def test_bad_datasets_exit_2(capsys, tmp_path, maker, match):
    path = maker(tmp_path)
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    code, out, err = _run(capsys, "icdab", "--data", path, "--save", out_dir)
    assert code == 2 and err.count("\n") == 1 and match in err
    assert list(out_dir.iterdir()) == []


def test_missing_data_file(capsys, tmp_path):
    code, _, err = _run(capsys, "icdab", "--data", tmp_path / "nope.npz")
    assert code == 2 and "does not exist" in err and err.count("\n") == 1


@pytest.mark.parametrize("where", ["missing", "file", "proc"])
def test_unwritable_save_folder(capsys, tmp_path, data_file, where):
    target = {"missing": tmp_path / "no" / "such", "file": data_file, "proc": "/proc"}[where]
    code, out, err = _run(capsys, "icdab", "--data", data_file, "--save", target)
    if where == "proc" and code == 0:
        pytest.skip("/proc accepts files on this system")
    assert code == 2 and out == "" and err.count("\n") == 1 and "--save" in err


def test_sweep_writes_csv(capsys, tmp_path, data_file):
    out_csv = tmp_path / "sweep.csv"
    code, out, err = _run(capsys, "sweep-safe-distance", "--data", data_file, "--values",
                          "0.5, 2.3", "--out", out_csv, "--ground", "absent")
    assert code == 0 and out_csv.is_file()
    import pandas as pd

    table = pd.read_csv(out_csv, index_col="safe_distance")
    assert table.index.tolist() == [0.5, 2.3]
    assert "safe distance" in err  # the progress bar is on standard error
    assert "remaining_pairs" in out


def test_sweep_json(capsys, data_file):
    code, out, _ = _run(capsys, "sweep-safe-distance", "--data", data_file, "--values", "0.5",
                        "--json", "--no-progress", "--no-verify")
    rows = json.loads(out)["rows"]
    assert code == 0 and len(rows) == 1 and rows[0]["safe_distance"] == 0.5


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
                 "--save", "--json", "--threshold", "--k", "--direction", "--alignment",
                 "--ground", "--budget"):
        assert flag in out
    with pytest.raises(SystemExit):
        main(["sweep-safe-distance", "--help"])
    out = capsys.readouterr().out
    assert "--values" in out and "--out" in out
