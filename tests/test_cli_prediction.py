"""``uavstudy train`` and ``uavstudy compare``: output, formats, refusals."""
import json

import numpy as np
import pandas as pd
import pytest

from uavstudy.cli import main
from uavstudy.data import generate_swarm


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
    assert set(rec["metrics"]) == {"mse", "rmse", "mae", "mape", "smape"}
    assert {"epochs", "stop_reason", "seconds"} <= set(rec)
    assert rec["epochs"] <= 5 and rec["split"] == {"train": 20, "val": 5, "test": 5}
    assert rec["metrics"]["rmse"] == pytest.approx(np.sqrt(rec["metrics"]["mse"]))


def test_formats_give_the_same_result(capsys, data_files):
    results = []
    for fmt in ("npz", "csv", "mat"):
        _, out, _ = _run(capsys, ["train", "--data", str(data_files[fmt]), "--axis", "x", "--activation",
                                  "swish", "--hidden", "3", "--epochs", "4", "--seed", "1", "--json"])
        results.append(json.loads(out)["metrics"])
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
    assert rec["metrics"]["mse"] < 1e-5


def test_compare_writes_the_table(capsys, data_files, tmp_path):
    out_csv = tmp_path / "results.csv"
    code, out, err = _run(capsys, ["compare", "--data", str(data_files["npz"]), "--seeds", "2",
                                   "--axes", "z", "--activations", "tanh,relu", "--hidden", "2",
                                   "--epochs", "3", "--out", str(out_csv), "--json"])
    assert code == 0, err
    table = pd.read_csv(out_csv)
    assert len(table) == 3 * 2 * 3 and json.loads(out)["rows"] == len(table)
    assert set(table["activation"]) == {"tanh", "relu", "linear"}
    assert (table["dataset"] == "swarm").all()
    assert "training" in err  # the progress bar, on standard error
    assert [p.name for p in tmp_path.iterdir()] == ["results.csv"]  # no temporary left behind


BAD_ARGUMENTS = [  # refused by the parser
    (["--axis", "x", "--activation", "softsign"], "invalid choice"),
    (["--axis", "w", "--activation", "tanh"], "invalid choice"),
    (["--axis", "x", "--activation", "tanh", "--split", "0.7,0.3"], "three numbers"),
    (["--axis", "x", "--activation", "tanh", "--hidden", "many"], "expected an integer"),
]
BAD_TRAIN = [  # refused by the package's validation
    (["--axis", "x", "--activation", "tanh", "--hidden", "0"], "hidden"),
    (["--axis", "x", "--activation", "tanh", "--epochs", "0"], "epochs"),
    (["--axis", "x", "--activation", "tanh", "--split", "0.9,0.1,0"], "test set empty"),
    (["--axis", "x", "--activation", "tanh", "--seed", "-1"], "seed"),
]


@pytest.mark.parametrize("args, message", BAD_TRAIN)
def test_train_refuses_bad_input(capsys, data_files, args, message):
    code, out, err = _run(capsys, ["train", "--data", str(data_files["npz"]), *args])
    assert code == 2 and out == ""
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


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
    for extra in (["--split", "1,0,0"], ["--hidden", "0"], ["--seeds", "0"]):
        code, _, err = _run(capsys, ["compare", "--data", str(data_files["npz"]), "--out", str(good),
                                     "--axes", "z", "--activations", "tanh", "--epochs", "2", *extra])
        assert code == 2 and len(err.strip().splitlines()) == 1
        assert good.read_text() == "keep me\n"
    code, _, err = _run(capsys, ["compare", "--data", str(data_files["npz"]),
                                 "--out", str(tmp_path / "no" / "r.csv")])
    assert code == 2 and "does not exist" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results.csv"]


@pytest.mark.parametrize("command, options", [
    ("train", ["--data", "--axis", "--activation", "--hidden", "--epochs", "--seed", "--inputs",
               "--split", "--json"]),
    ("compare", ["--data", "--seeds", "--out", "--axes", "--activations", "--hidden", "--epochs",
                 "--inputs", "--split", "--workers", "--no-progress", "--json"]),
])
def test_help_is_complete(capsys, command, options):
    code, out, _ = _run_exit(capsys, [command, "--help"])
    assert code == 0
    for opt in options:
        assert opt in out
