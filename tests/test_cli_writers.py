"""No silent overwrite: every command that writes a file or a folder refuses an existing target
with one line and exit status 2, before any work, and leaves it byte for byte as it was;
--force replaces it. A sweep folder of the same task and grid resumes; another grid is refused."""
import shutil
from pathlib import Path

import pytest

from cli_runner import run_cli
from uavstudy.data import generate_swarm

SMALL_TRAIN = ["--axis", "z", "--hidden", "2", "--epochs", "2"]


@pytest.fixture(scope="module")
def data(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("data") / "swarm.npz"
    generate_swarm(24, seed=1, start_range=(10, 16), destination_range=(30, 36)).save(path)
    return path


def _snapshot(target: Path) -> dict:
    """Every file under ``target`` (or the file itself) and its bytes."""
    if target.is_file():
        return {".": target.read_bytes()}
    return {str(p.relative_to(target)): p.read_bytes() for p in sorted(target.rglob("*"))
            if p.is_file()}


def _run(capsys, argv):
    return run_cli(capsys, *argv)


# (name, how to lay out the existing target, the command writing into it)
WRITERS = {
    "generate --out": (
        lambda tmp: tmp / "swarm.npz",
        lambda data, target: ["generate", "--n-uavs", "5", "--out", target]),
    "train --out": (
        lambda tmp: tmp / "net.npz",
        lambda data, target: ["train", "--data", data, *SMALL_TRAIN, "--activation", "tanh",
                              "--out", target]),
    "compare --out": (
        lambda tmp: tmp / "table.csv",
        lambda data, target: ["compare", "--data", data, "--axes", "z", "--activations",
                              "tanh", "--seeds", "0:1", "--hidden", "2", "--epochs", "2",
                              "--out", target]),
    "icdab --out-dir": (
        lambda tmp: tmp / "run",
        lambda data, target: ["icdab", "--data", data, "--no-verify", "--out-dir", target]),
    "sweep-safe-distance --out": (
        lambda tmp: tmp / "table9.csv",
        lambda data, target: ["sweep-safe-distance", "--data", data, "--values", "0.5",
                              "--no-verify", "--out", target]),
}


def _existing(name: str, target: Path) -> None:
    """A target that already holds something: a file of other bytes, or a written folder."""
    if name.startswith("icdab"):
        target.mkdir()
        (target / "trajectories_after_avoidance.npz").write_bytes(b"an earlier run")
        (target / "batches.json").write_text("{}\n")
    else:
        target.write_bytes(b"a file that is not this command's")


@pytest.mark.parametrize("name", list(WRITERS))
def test_every_writer_refuses_an_existing_target_and_leaves_it_as_it_was(
        capsys, tmp_path, data, name):
    where, command = WRITERS[name]
    target = where(tmp_path)
    _existing(name, target)
    before = _snapshot(target)
    code, out, err = _run(capsys, command(data, target))
    assert code == 2, err
    assert out == "" and err.count("\n") == 1 and "--force" in err, err
    assert _snapshot(target) == before  # byte for byte
    assert sorted(p.name for p in tmp_path.iterdir()) == [target.name]  # nothing else left
    code, out, err = _run(capsys, [*command(data, target), "--force"])
    assert code == 0, err
    assert _snapshot(target) != before


def test_a_folder_holding_one_of_the_files_is_refused_too(capsys, tmp_path, data):
    (tmp_path / "batches.json").write_text("{}\n")
    code, _, err = _run(capsys, ["icdab", "--data", data, "--no-verify", "--out-dir", tmp_path])
    assert code == 2 and "already holds batches.json" in err
    assert not (tmp_path / "trajectories_after_avoidance.npz").exists()


SWEEP = ["sweep", "icdab", "--seeds", "0:2", "--workers", "1", "--grid", "n_uavs=20",
         "--grid", "verify=false"]


def test_a_sweep_folder_resumes_its_grid_and_refuses_another(capsys, tmp_path):
    folder = tmp_path / "sweep"
    code, _, err = _run(capsys, [*SWEEP, "--out-dir", folder])
    assert code == 0, err
    before = _snapshot(folder)
    # the same task and grid: a resume, which computes nothing and overwrites nothing
    code, out, err = _run(capsys, [*SWEEP, "--out-dir", folder])
    assert code == 0 and "0 computed, 2 reused" in out, err
    assert _snapshot(folder) == before
    # another grid (more seeds): refused with one line, the folder as it was
    other = [*SWEEP[:3], "0:3", *SWEEP[4:]]
    code, out, err = _run(capsys, [*other, "--out-dir", folder])
    assert code == 2 and out == "" and err.count("\n") == 1 and "another grid" in err, err
    assert _snapshot(folder) == before
    # --force: the matching cells are reused, the results are this grid's
    code, out, err = _run(capsys, [*other, "--out-dir", folder, "--force"])
    assert code == 0 and "1 computed, 2 reused" in out, err
    assert (folder / "results.csv").read_text().count("\n") == 4  # a header and 3 rows
    # another task into the same folder is refused too, forced or not
    shutil.copytree(folder, tmp_path / "copy")
    code, _, err = _run(capsys, ["sweep", "train", "--seeds", "0:1", "--workers", "1",
                                 "--grid", "axis=z", "--grid", "n_uavs=20", "--grid", "epochs=1",
                                 "--grid", "hidden=2", "--out-dir", tmp_path / "copy",
                                 "--force"])
    assert code == 2 and "holds cells of task 'icdab'" in err


def test_the_help_says_so(capsys):
    for command in ("generate", "train", "compare", "icdab", "sweep-safe-distance", "sweep"):
        code, out, _ = _run(capsys, [command, "--help"])
        assert code == 0 and "--force" in out, command
    _, out, _ = _run(capsys, ["sweep", "--help"])
    assert "resumes" in " ".join(out.split())
