"""``uavstudy train`` and ``uavstudy compare``: output, formats, the dialect, refusals."""
import argparse
import ast
import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from uavstudy.cli import main
from uavstudy.cli import prediction as cli_prediction
from uavstudy.data import generate_swarm
from uavstudy.prediction import INPUT_MODES, PAPER_ACTIVATIONS, Activation, Network


@pytest.fixture(scope="module")
def data_files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("prediction_cli")
    swarm = generate_swarm(30, seed=5)
    return {fmt: swarm.save(folder / f"swarm.{fmt}") for fmt in ("npz", "csv", "mat")}


def _run(capsys, argv):
    code = main(argv)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("fmt", ["npz", "csv", "mat"])
def test_train_json_on_every_format(capsys, data_files, fmt):
    code, out, err = _run(capsys, ["train", "--data", str(data_files[fmt]), "--axis", "z",
                                   "--activation", "tanh", "--hidden", "3", "--epochs", "5", "--json"])
    assert code == 0, err
    rec = json.loads(out)
    assert list(rec)[0] == "schema_version"
    assert {"test_mse_m2", "test_rmse_m", "test_mae_m", "test_mape_pct", "test_smape_pct"} <= set(rec)
    assert {"n_epochs", "best_epoch", "stop_reason", "seconds", "n_test_terms"} <= set(rec)
    assert rec["n_epochs"] <= 5
    assert (rec["n_train_uavs"], rec["n_val_uavs"], rec["n_test_uavs"]) == (20, 5, 5)
    assert rec["test_rmse_m"] == pytest.approx(np.sqrt(rec["test_mse_m2"]))
    # z(0) = 0, and z(200) is rounding residue below the 1e-9 m tolerance
    assert rec["n_test_terms"] == 5 * 201 and rec["n_mape_left_out"] == 2 * 5
    assert rec["activation_config"] == {"name": "tanh"} and rec["out"] is None


def test_formats_give_the_same_result(capsys, data_files):
    results = []
    for fmt in ("npz", "csv", "mat"):
        _, out, _ = _run(capsys, ["train", "--data", str(data_files[fmt]), "--axis", "x", "--activation",
                                  "swish", "--hidden", "3", "--epochs", "4", "--seed", "1", "--json"])
        rec = json.loads(out)
        results.append({k: v for k, v in rec.items() if k.endswith(("_m2", "_m", "_pct"))})
    assert results[0] == results[1] == results[2]


def test_train_text_output(capsys, data_files):
    code, out, _ = _run(capsys, ["train", "--data", str(data_files["npz"]), "--axis", "y",
                                 "--activation", "maxout", "--hidden", "2", "--epochs", "3"])
    assert code == 0
    assert "test MSE" in out and "test SMAPE" in out and "terms left out" in out


def test_train_on_the_authors_dataset(capsys, authors_path):
    # Standard activations reach test MSEs of the paper's order (Table 5: tanh 1.4e-7 m^2).
    code, out, err = _run(capsys, ["train", "--data", str(authors_path), "--axis", "x",
                                   "--activation", "tanh", "--json"])
    assert code == 0, err
    rec = json.loads(out)
    assert rec["n_parameters"] == 3276
    assert rec["test_mse_m2"] < 1e-5


def test_compare_writes_the_table(capsys, data_files, tmp_path):
    out_csv = tmp_path / "results.csv"
    code, out, err = _run(capsys, ["compare", "--data", str(data_files["npz"]), "--seeds", "0:2",
                                   "--axes", "z", "--activations", "tanh,relu", "--hidden", "2",
                                   "--epochs", "3", "--out", str(out_csv), "--json"])
    assert code == 0, err
    table = pd.read_csv(out_csv)
    rec = json.loads(out)
    assert len(table) == 3 * 2 * 3 and rec["n_rows"] == len(table)
    assert rec["seeds"] == [0, 1] and rec["activations"] == ["tanh", "relu"]
    assert rec["n_trainings"] == 4 and rec["axes"] == ["z"] and rec["seconds"] > 0
    assert set(table["activation"]) == {"tanh", "relu", "linear"}
    assert (table["dataset"] == "swarm").all()
    assert err == ""  # no progress bar: standard error is not a terminal here, and --json
    assert [p.name for p in tmp_path.iterdir()] == ["results.csv"]  # no temporary left behind


@pytest.mark.parametrize("seeds, expected", [("0:2", [0, 1]), ("3,7", [3, 7])])
def test_compare_seeds_range_or_list(capsys, data_files, tmp_path, seeds, expected):
    out_csv = tmp_path / "r.csv"
    code, out, err = _run(capsys, ["compare", "--data", str(data_files["npz"]), "--seeds", seeds,
                                   "--axes", "x", "--activations", "tanh", "--hidden", "2",
                                   "--epochs", "2", "--out", str(out_csv), "--json"])
    assert code == 0
    assert sorted(pd.read_csv(out_csv)["seed"].unique()) == expected
    assert json.loads(out)["seeds"] == expected
    assert err == ""


def test_train_out_keeps_the_network(capsys, data_files, tmp_path):
    net_file = tmp_path / "net.npz"
    code, out, err = _run(capsys, ["train", "--data", str(data_files["npz"]), "--axis", "x",
                                   "--activation", "swish", "--hidden", "3", "--epochs", "6",
                                   "--seed", "2", "--out", str(net_file), "--json"])
    assert code == 0, err
    rec = json.loads(out)
    net = Network.load(net_file)
    assert rec["out"] == str(net_file) and net.metadata["seed"] == 2 and net.hidden == 3
    from uavstudy.prediction import prediction_problem, regression_metrics, train_axis

    run = train_axis(data_files["npz"], "x", "swish", seed=2, hidden=3, epochs=6)
    x, t = prediction_problem(data_files["npz"], "x")
    np.testing.assert_array_equal(net.predict(x), run.network.predict(x))
    te = run.split[2]
    assert rec["test_mse_m2"] == regression_metrics(t[te], net.predict(x[te]))["mse"]


def test_the_python_entry_points_take_an_instance(capsys, data_files, tmp_path):
    class MyTanh(Activation):
        def __call__(self, x):
            return np.tanh(x)

        def derivative(self, x):
            return 1 - np.tanh(x) ** 2

    args = argparse.Namespace(data=str(data_files["npz"]), axis="z", activation=MyTanh(),
                              hidden=3, epochs=4, inputs="axis", split=(0.7, 0.15, 0.15), seed=0,
                              out=None, force=False, json=True, command="train")
    assert cli_prediction._train(args) == 0
    mine = json.loads(capsys.readouterr().out)
    assert mine["activation"] == "my_tanh"
    code, out, _ = _run(capsys, ["train", "--data", str(data_files["npz"]), "--axis", "z",
                                 "--activation", "tanh", "--hidden", "3", "--epochs", "4",
                                 "--json"])
    ours = json.loads(out)
    assert mine["test_mse_m2"] == ours["test_mse_m2"]
    args = argparse.Namespace(data=str(data_files["npz"]), axes=["z"], activations=[MyTanh()],
                              seeds=[0], hidden=2, epochs=2, inputs="axis",
                              split=(0.7, 0.15, 0.15), workers=1, out=str(tmp_path / "r.csv"),
                              force=False, json=True, progress=False, command="compare")
    assert cli_prediction._compare(args) == 0
    assert set(pd.read_csv(tmp_path / "r.csv")["activation"]) == {"my_tanh", "linear"}


def test_help_lists_the_paper_eight_and_imports_nothing_heavy():
    assert cli_prediction._PAPER_EIGHT == PAPER_ACTIVATIONS
    assert cli_prediction._INPUT_MODES == INPUT_MODES
    # uavstudy --help builds every parser: this module's top level and register() import only
    # argparse, typing and the shared dialect.
    tree = ast.parse(Path(cli_prediction.__file__).read_text())
    top = [n for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom))]
    names = {(n.module or "") if isinstance(n, ast.ImportFrom) else n.names[0].name for n in top}
    assert names <= {"__future__", "argparse", "typing", "_common"}, names
    register = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "register")
    assert not [n for n in ast.walk(register) if isinstance(n, (ast.Import, ast.ImportFrom))]


BAD_ARGUMENTS = [  # refused by the parser
    (["--axis", "w", "--activation", "tanh"], "invalid choice"),
    (["--axis", "x", "--activation", "tanh", "--split", "0.7,0.3"], "three numbers"),
    (["--axis", "x", "--activation", "tanh", "--hidden", "many"], "expected an integer"),
]
BAD_TRAIN = [  # refused by the package's validation, naming the flag the user typed
    (["--axis", "x", "--activation", "softsign"], "unknown --activation 'softsign'; valid: sigmoid"),
    (["--axis", "x", "--activation", "tanh", "--hidden", "0"], "--hidden must be"),
    (["--axis", "x", "--activation", "tanh", "--epochs", "0"], "--epochs must be"),
    (["--axis", "x", "--activation", "tanh", "--split", "0.9,0.1,0"], "--split: the split"),
    (["--axis", "x", "--activation", "tanh", "--seed", "-1"], "--seed must be"),
    (["--axis", "x", "--activation", "tanh", "--hidden", "100000"],
     r"--hidden = 100000 needs about .* of memory .* --hidden <= \d+ fits"),
    (["--axis", "x", "--activation", "tanh", "--out", "/no/such/folder/net.npz"],
     "--out: output folder"),
]


@pytest.mark.parametrize("args, message", BAD_TRAIN)
def test_train_refuses_bad_input(capsys, data_files, args, message):
    code, out, err = _run(capsys, ["train", "--data", str(data_files["npz"]), *args])
    assert code == 2 and out == ""
    assert re.search(message, err) and len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


def _run_exit(capsys, argv):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    out = capsys.readouterr()
    return exc.value.code, out.out, out.err


@pytest.mark.parametrize("args, message", BAD_ARGUMENTS)
def test_argparse_refusals_exit_2(capsys, data_files, args, message):
    code, out, err = _run_exit(capsys, ["train", "--data", str(data_files["npz"]), *args])
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_bad_data_files(capsys, tmp_path, data_files):
    nan_csv = tmp_path / "nan.csv"
    text = data_files["csv"].read_text().splitlines()
    fields = text[5].split(",")
    fields[2] = "nan"
    text[5] = ",".join(fields)
    nan_csv.write_text("\n".join(text) + "\n")
    wrong = tmp_path / "wrong.npz"
    np.savez(wrong, positions=np.zeros((3, 4)))
    missing = tmp_path / "missing.npz"
    for path, message in ((nan_csv, "NaN"), (wrong, "not a uavstudy"), (missing, "does not exist")):
        code, out, err = _run(capsys, ["train", "--data", str(path), "--axis", "x", "--activation", "tanh"])
        assert code == 2 and out == "" and message in err and len(err.strip().splitlines()) == 1


def test_compare_writes_nothing_on_bad_input(capsys, data_files, tmp_path):
    good = tmp_path / "results.csv"
    good.write_text("keep me\n")
    for extra in (["--split", "1,0,0"], ["--hidden", "0"], ["--activations", "tanh,nope"],
                  ["--workers", "0"], ["--hidden", "5000", "--workers", "2"]):
        code, _, err = _run(capsys, ["compare", "--data", str(data_files["npz"]), "--out", str(good),
                                     "--axes", "z", "--activations", "tanh", "--epochs", "2", *extra])
        assert code == 2 and len(err.strip().splitlines()) == 1, err
        assert good.read_text() == "keep me\n"
    for extra in (["--seeds", "x"], ["--seeds", "5:2"]):  # refused by the parser, in one line
        code, _, err = _run_exit(capsys, ["compare", "--data", str(data_files["npz"]), "--out",
                                          str(good), *extra])
        assert code == 2 and len(err.strip().splitlines()) == 1 and "--seeds" in err
        assert good.read_text() == "keep me\n"
    code, _, err = _run(capsys, ["compare", "--data", str(data_files["npz"]),
                                 "--out", str(tmp_path / "no" / "r.csv")])
    assert code == 2 and "does not exist" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.csv"]


@pytest.mark.parametrize("command, options", [
    ("train", ["--data", "--axis", "--activation", "--hidden", "--epochs", "--seed", "--inputs",
               "--split", "--out", "--json"]),
    ("compare", ["--data", "--seeds", "--out", "--axes", "--activations", "--hidden", "--epochs",
                 "--inputs", "--split", "--workers", "--no-progress", "--json"]),
])
def test_help_is_complete(capsys, command, options):
    code, out, _ = _run_exit(capsys, [command, "--help"])
    assert code == 0
    for opt in options:
        assert opt in out
