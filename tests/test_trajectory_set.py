"""The trajectory-set type: round trips through every format, atomic writes, clear refusals."""
import json
import os

import numpy as np
import pytest

from uavstudy import InputError, TrajectorySet, generate_swarm, load_trajectories


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(12, seed=4)


@pytest.mark.parametrize("fmt", ["npz", "csv", "mat"])
def test_round_trip_is_exact(swarm, tmp_path, fmt):
    path = swarm.save(tmp_path / f"s.{fmt}")
    back = load_trajectories(path)
    assert back.equals(swarm)
    assert back.metadata["generator"] == "minjerk" and back.metadata["seed"] == 4


def test_npz_bytes_are_reproducible(swarm, tmp_path):
    a = swarm.save(tmp_path / "a.npz").read_bytes()
    b = generate_swarm(12, seed=4).save(tmp_path / "b.npz").read_bytes()
    assert a == b


def test_csv_is_long_form(swarm, tmp_path):
    path = swarm.save(tmp_path / "s.csv")
    lines = path.read_text().splitlines()
    assert lines[0].startswith("# uavstudy-metadata: ")
    assert lines[1] == "uav,t,x,y,z"
    assert len(lines) == 2 + swarm.n_uavs * swarm.n_samples
    uav, t, x, y, z = (float(v) for v in lines[2 + swarm.n_samples + 3].split(","))
    assert (uav, t) == (1.0, swarm.times[3])
    np.testing.assert_array_equal([x, y, z], swarm.positions[1, 3])


def test_plain_csv_without_metadata_is_read(tmp_path):
    rows = ["uav,t,x,y,z"] + [f"{u},{t},{u + t},{2 * t},{t % 3}" for u in range(2) for t in range(5)]
    (tmp_path / "plain.csv").write_text("\n".join(rows) + "\n")
    s = load_trajectories(tmp_path / "plain.csv")
    assert s.positions.shape == (2, 5, 3)
    np.testing.assert_array_equal(s.positions[1, :, 0], np.arange(5) + 1)
    np.testing.assert_array_equal(s.time_points, [0, 2, 4])


def test_reads_the_authors_layout(authors_path):
    s = load_trajectories(authors_path)
    assert s.positions.shape == (500, 201, 3)
    np.testing.assert_array_equal(s.time_points, [0, 100, 200])
    assert s.metadata["generator"] == "authors"
    # start and destination z are 0; the intermediate z is the maximum altitude in [30, 40]
    assert np.all(s.waypoints[:, [0, 2], 2] == 0)
    assert 30 <= s.waypoints[:, 1, 2].min() and s.waypoints[:, 1, 2].max() <= 40


def test_a_failed_write_keeps_the_good_file(swarm, tmp_path, monkeypatch):
    path = swarm.save(tmp_path / "good.npz")
    before = path.read_bytes()

    def boom(self, tmp):
        tmp.write_bytes(b"half")
        raise RuntimeError("disk full")

    monkeypatch.setattr(TrajectorySet, "_write_npz", boom)
    with pytest.raises(RuntimeError):
        generate_swarm(3, seed=9).save(path)
    assert path.read_bytes() == before
    assert os.listdir(tmp_path) == ["good.npz"]  # no temporary file left behind


@pytest.mark.parametrize("content, message", [
    (b"not a zip", "corrupt"),
    (b"PK\x03\x04garbage", "corrupt"),
])
def test_corrupt_npz_is_refused_in_one_line(tmp_path, content, message):
    (tmp_path / "bad.npz").write_bytes(content)
    with pytest.raises(InputError, match=message) as info:
        load_trajectories(tmp_path / "bad.npz")
    assert "\n" not in str(info.value) and "bad.npz" in str(info.value)


def test_npz_missing_arrays_is_refused(tmp_path):
    np.savez(tmp_path / "other.npz", positions=np.zeros((2, 3, 3)))
    with pytest.raises(InputError, match="missing"):
        load_trajectories(tmp_path / "other.npz")


@pytest.mark.parametrize("name, message", [("nope.npz", "does not exist"), ("data.txt", "unknown format")])
def test_missing_or_unknown_files(tmp_path, name, message):
    (tmp_path / "data.txt").write_text("x")
    with pytest.raises(InputError, match=message):
        load_trajectories(tmp_path / name)


def test_csv_with_nan_is_refused(swarm, tmp_path):
    path = swarm.save(tmp_path / "s.csv")
    lines = path.read_text().splitlines()
    lines[5] = ",".join(lines[5].split(",")[:2] + ["nan", "1", "2"])
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match="finite"):
        load_trajectories(path)


def test_constructor_checks_shapes_and_values(swarm):
    with pytest.raises(InputError, match=r"positions must be an array of shape \(n, n, 3\)"):
        TrajectorySet(np.zeros((2, 5)), np.arange(5.0), np.zeros((2, 3, 3)), [0, 1, 2])
    with pytest.raises(InputError, match="times must be an array of shape"):
        TrajectorySet(np.zeros((2, 5, 3)), np.arange(4.0), np.zeros((2, 3, 3)), [0, 1, 2])
    with pytest.raises(InputError, match="strictly increasing"):
        TrajectorySet(np.zeros((2, 3, 3)), [0, 2, 1], np.zeros((2, 3, 3)), [0, 1, 2])
    bad = np.array(swarm.positions)
    bad[0, 0, 0] = np.inf
    with pytest.raises(InputError, match="finite"):
        swarm.with_positions(bad)


def test_arrays_are_read_only_and_metadata_is_json(swarm):
    with pytest.raises(ValueError):
        swarm.positions[0, 0, 0] = 1.0
    json.dumps(swarm.metadata)
    assert swarm.axis("y").shape == (12, 201)
    with pytest.raises(InputError, match="unknown axis"):
        swarm.axis("w")


def test_save_to_missing_folder_is_refused(swarm, tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        swarm.save(tmp_path / "no" / "s.npz")
    with pytest.raises(InputError, match="unknown format"):
        swarm.save(tmp_path / "s.xyz")


def test_a_set_copies_the_callers_arrays_and_leaves_them_writeable(swarm):
    pos = np.array(swarm.positions)
    s = TrajectorySet(pos, swarm.times, swarm.waypoints, swarm.time_points, {})
    assert pos.flags.writeable and not s.positions.flags.writeable
    pos[0, 0, 0] += 1.0
    assert s.positions[0, 0, 0] == swarm.positions[0, 0, 0]
