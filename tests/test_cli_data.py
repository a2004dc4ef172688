"""``uavstudy generate`` and ``uavstudy info``: output, JSON, and refusals with exit status 2."""
import json
import subprocess
import sys

import pytest

from uavstudy import generate_swarm, load_trajectories
from uavstudy._io import sha256
from cli_runner import run_cli


def run(args, capsys):
    """Run the CLI in-process; argparse's own refusals exit through SystemExit."""
    return run_cli(capsys, *args)


def test_generate_json_and_file(tmp_path, capsys):
    out = tmp_path / "s.npz"
    code, stdout, err = run(["generate", "--n-uavs", "6", "--seed", "5", "--out", str(out),
                             "--json"], capsys)
    assert code == 0 and err == ""
    record = json.loads(stdout)
    assert record == {"schema_version": 1, "n_uavs": 6, "n_samples": 201, "generator": "minjerk",
                      "seed": 5, "path": str(out), "format": "npz", "sha256": sha256(out),
                      "pads": None, "destinations": None}
    assert load_trajectories(out).equals(generate_swarm(6, seed=5))


def test_generate_csv_by_flag(tmp_path, capsys):
    out = tmp_path / "s.data"
    code, _, _ = run(["generate", "--n-uavs", "2", "--out", str(out), "--format", "csv"], capsys)
    assert code == 0
    assert out.read_text().splitlines()[1] == "uav,t,x,y,z"


def test_info_text_and_json(tmp_path, capsys):
    path = generate_swarm(4, seed=1).save(tmp_path / "s.npz")
    code, text, err = run(["info", "--data", str(path)], capsys)
    assert code == 0 and "UAVs        4" in text and "generator   minjerk" in text and err == ""
    code, js, _ = run(["info", "--data", str(path), "--json"], capsys)
    info = json.loads(js)
    assert info["n_uavs"] == 4 and info["n_samples"] == 201 and info["metadata"]["seed"] == 1
    swarm = generate_swarm(4, seed=1)
    assert info["max_altitude_m"] == pytest.approx(swarm.positions[:, :, 2].max())
    assert info["time_span_s"] == [0.0, 200.0] and info["time_points_s"] == [0.0, 100.0, 200.0]
    assert info["bounds_m"]["x"] == pytest.approx([swarm.positions[..., 0].min(),
                                                   swarm.positions[..., 0].max()])


def test_info_takes_its_file_as_data(tmp_path, capsys):
    path = generate_swarm(4, seed=1).save(tmp_path / "s.npz")
    code, _, err = run(["info", str(path), "--json"], capsys)  # a bare path is not its spelling
    assert code == 2 and "required: --data" in err and err.count("\n") == 1
    code, js, err = run(["info", "--data", str(path), "--json"], capsys)
    assert code == 0 and json.loads(js)["n_uavs"] == 4


def test_info_reads_the_authors_file(authors_path, capsys):
    code, js, _ = run(["info", "--data", str(authors_path), "--json"], capsys)
    assert code == 0 and json.loads(js)["n_uavs"] == 500


@pytest.mark.parametrize("args, message", [
    (["generate", "--n-uavs", "0", "--out", "{tmp}/a.npz"],
     "--n-uavs must be an integer >= 1, got 0"),
    (["generate", "--n-uavs", "-3", "--out", "{tmp}/a.npz"], "--n-uavs must be an integer >= 1"),
    (["generate", "--seed", "-1", "--out", "{tmp}/a.npz"], "--seed must be an integer >= 0"),
    (["generate", "--generator", "flight", "--wind-gust", "-1", "--out", "{tmp}/a.npz"],
     "--wind-gust must be a finite number in [0, 20], got -1"),
    (["generate", "--wind-gust", "1", "--out", "{tmp}/a.npz"],
     "--wind-gust apply only to --generator flight"),
    (["generate", "--out", "{tmp}"], "is a folder"),
    (["generate", "--n-uavs", "100000000", "--out", "{tmp}/a.npz"],
     "--n-uavs 100000000 (minjerk) needs about"),
    (["generate", "--n-uavs", "many", "--out", "{tmp}/a.npz"], "expected an integer, got 'many'"),
    (["generate", "--generator", "simulink", "--out", "{tmp}/a.npz"], "invalid choice: 'simulink'"),
    (["generate", "--out", "{tmp}/missing/a.npz"], "does not exist"),
    (["generate", "--out", "{tmp}/a.txt"], "cannot tell the format"),
    (["info", "--data", "{tmp}/none.npz"], "does not exist"),
    (["info", "--data", "{tmp}/bad.npz"], "corrupt"),
    (["info", "--data", "{tmp}/bad.csv"], "header must be"),
])
def test_refusals_are_one_line_exit_2_and_write_nothing(tmp_path, capsys, args, message):
    (tmp_path / "bad.npz").write_bytes(b"\x00garbage")
    (tmp_path / "bad.csv").write_text("a,b\n1,2\n")
    before = sorted(p.name for p in tmp_path.iterdir())
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    code, _, err = run(args, capsys)
    assert code == 2
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_existing_good_file_survives_a_refused_generate(tmp_path, capsys):
    good = generate_swarm(3, seed=0).save(tmp_path / "good.npz")
    before = good.read_bytes()
    code, _, _ = run(["generate", "--n-uavs", "0", "--out", str(good), "--force"], capsys)
    assert code == 2 and good.read_bytes() == before


def test_generate_replaces_a_file_only_with_force(tmp_path, capsys):
    good = generate_swarm(3, seed=0).save(tmp_path / "good.npz")
    before = good.read_bytes()
    code, out, err = run(["generate", "--n-uavs", "4", "--out", str(good)], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "exists; pass --force to replace it" in err
    assert good.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["good.npz"]
    code, _, _ = run(["generate", "--n-uavs", "4", "--out", str(good), "--force"], capsys)
    assert code == 0 and load_trajectories(good).n_uavs == 4


def test_a_request_that_cannot_fit_is_refused_before_any_work(tmp_path, capsys, monkeypatch):
    from uavstudy import _memory

    monkeypatch.setattr(_memory, "available_memory", lambda *a: 1000)
    code, out, err = run(["generate", "--n-uavs", "50", "--out", str(tmp_path / "a.npz")], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert "--n-uavs 50 (minjerk) needs about 235.5 KB of memory, but 1000 B is available" in err
    assert list(tmp_path.iterdir()) == []


def test_the_command_lists_agree_with_the_library():
    from uavstudy.cli import data as cli_data
    from uavstudy.data import FORMATS, GENERATORS

    assert cli_data.GENERATORS == GENERATORS and cli_data.FORMATS == FORMATS


def test_console_script_help_is_complete():
    done = subprocess.run([sys.executable, "-m", "uavstudy.cli", "generate", "--help"],
                          capture_output=True, text=True, check=True)
    for flag in ("--generator", "--n-uavs", "--seed", "--out", "--format", "--json"):
        assert flag in done.stdout
    bad = subprocess.run([sys.executable, "-m", "uavstudy.cli", "generate", "--n-uavs", "0",
                          "--out", "x.npz"], capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr
