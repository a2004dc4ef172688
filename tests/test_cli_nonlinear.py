"""``uavstudy nonlinear``: bad input is one line and exit status 2; a small run writes the record."""
import csv

import numpy as np
import pytest

from cli_runner import run_cli

FILES = ("nonlinear_task.npz", "nonlinear_prediction.csv")


@pytest.mark.parametrize("extra, match", [
    (["--duration", "28"], "every path is saturated"),
    (["--duration", "42"], "multiple of 4 s"),
    (["--duration", "-120"], "duration_s must be a finite number in (0, inf]"),
    (["--split", "0.7,0.3,0"], "--split: the split 0.7/0.3/0 of 500 samples leaves the test "
                               "set empty"),
    (["--baselines", "linear,svm"], "unknown baseline 'svm'; valid: linear, poly2, poly3"),
    (["--activations", "tanh,softsign"], "softsign"),
    (["--repeats", "1"], "--repeats must be an integer >= 2"),
])
def test_bad_input_is_one_line_and_exit_status_2_before_any_flight(capsys, tmp_path, extra,
                                                                   match):
    args = {"--duration": "120", "--seeds": "0:2", "--out-dir": str(tmp_path)}
    for flag, value in zip(extra[::2], extra[1::2]):
        args[flag] = value
    code, out, err = run_cli(capsys, "nonlinear", *[x for kv in args.items() for x in kv])
    assert code == 2 and out == ""
    assert err.startswith("uavstudy nonlinear: error: ") and err.count("\n") == 1
    assert match in err
    assert not any((tmp_path / f).exists() for f in FILES)


def test_argparse_refuses_a_duration_that_is_no_number(capsys, tmp_path):
    code, _, err = run_cli(capsys, "nonlinear", "--duration", "long", "--seeds", "0:2",
                           "--out-dir", tmp_path)
    assert code == 2 and "expected a number of seconds" in err and err.count("\n") == 1


def test_a_missing_folder_is_refused(capsys, tmp_path):
    code, _, err = run_cli(capsys, "nonlinear", "--duration", "120", "--seeds", "0:2",
                           "--out-dir", tmp_path / "nowhere")
    assert code == 2 and "does not exist" in err


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    from uavstudy.cli import main

    folder = tmp_path_factory.mktemp("nonlinear")
    code = main(["nonlinear", "--duration", "120", "--seeds", "0:2", "--out-dir", str(folder),
                 "--n-uavs", "24", "--repeats", "2", "--baselines", "linear",
                 "--activations", "tanh", "--no-ablation", "--json"])
    return code, folder


def test_a_small_run_writes_the_task_and_the_record_with_the_chapters_columns(small_run):
    from uavstudy.studies.nonlinear_cells import RECORD_COLUMNS

    code, folder = small_run
    assert code == 0
    assert sorted(p.name for p in folder.iterdir()) == sorted(FILES)  # nothing left over
    with open(folder / FILES[1], newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == RECORD_COLUMNS
    assert [(r["model"], r["activation"], r["seed"]) for r in rows] == [
        ("network", "tanh", "0"), ("network", "tanh", "1"), ("linear", "none", "0"),
        ("linear", "none", "1"), ("network_axis", "tanh", "0"), ("network_axis", "tanh", "1"),
        ("linear_axis", "none", "0"), ("linear_axis", "none", "1")]
    # the least-squares map refitted here from the task file gives the recorded test MSE
    with np.load(folder / FILES[0]) as z:
        x, y, seeds = z["inputs"], z["outputs"], z["seeds"].tolist()
        train, test = z["train_index"], z["test_index"]
    design = np.column_stack([x, np.ones(len(x))])
    for r in rows:
        if r["model"] == "linear":
            i = seeds.index(int(r["seed"]))
            coef = np.linalg.lstsq(design[train[i]], y[train[i]], rcond=None)[0]
            mse = np.mean((design[test[i]] @ coef - y[test[i]]) ** 2)
            assert abs(mse - float(r["test_mse_m2"])) <= 1e-6 * mse


def test_the_files_are_refused_without_force_and_left_as_they_are(small_run, capsys):
    _, folder = small_run
    before = [(folder / f).read_bytes() for f in FILES]
    code, _, err = run_cli(capsys, "nonlinear", "--duration", "120", "--seeds", "0:2",
                           "--out-dir", folder, "--n-uavs", "24")
    assert code == 2 and "already holds nonlinear_task.npz; pass --force" in err
    assert [(folder / f).read_bytes() for f in FILES] == before
