"""The committed datasets in data/ regenerate from their manifest, to 1e-9 m.

Not to the bit: another processor or BLAS kernel sums the generator's products in
another order, and the positions differ from the record's in their last digits
(about 1e-11 m, 1e-13 relative). On the record's own machine they are the same bits.
"""
from pathlib import Path

import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.data import generate_swarm, load_trajectories
from uavstudy.data.manifest import check_folder, read_manifest, regenerate, write_datasets

DATA = Path(__file__).resolve().parents[1] / "data"


def test_manifest_lists_both_default_datasets():
    entries = {e["file"]: e for e in read_manifest(DATA)}
    assert set(entries) == {"swarm_minjerk.npz", "swarm_flight.npz"}
    for name, entry in entries.items():
        assert entry["n_uavs"] == 500 and entry["seed"] == 0
        assert name == f"swarm_{entry['generator']}.npz"


@pytest.mark.parametrize("name", ["swarm_minjerk.npz", "swarm_flight.npz"])
def test_regenerating_gives_identical_arrays_and_metadata(name):
    entry = next(e for e in read_manifest(DATA) if e["file"] == name)
    stored = load_trajectories(DATA / name)
    fresh = regenerate(entry)
    assert fresh.metadata == stored.metadata
    for field in ("positions", "times", "waypoints", "time_points"):
        np.testing.assert_allclose(getattr(fresh, field), getattr(stored, field), rtol=0,
                                   atol=1e-9, err_msg=f"{name} no longer regenerates: "
                                   f"re-execute chapter 1")
    assert fresh.allclose(stored)
    moved = stored.positions.copy()
    moved[0, 5, 2] += 1e-8  # a change above the tolerance is seen
    assert not fresh.allclose(stored.with_positions(moved))


def test_write_and_check_round_trip(tmp_path):
    entries = write_datasets({"small": generate_swarm(3, seed=1)}, tmp_path)
    assert [e["file"] for e in entries] == ["small.npz"]
    assert check_folder(tmp_path) == {"small.npz": True}
    # a changed file no longer checks out
    generate_swarm(3, seed=2).save(tmp_path / "small.npz")
    assert check_folder(tmp_path) == {"small.npz": False}


def test_corrupt_manifest_is_one_line(tmp_path):
    (tmp_path / "MANIFEST.json").write_text("{not json")
    with pytest.raises(InputError, match="corrupt manifest"):
        read_manifest(tmp_path)
    with pytest.raises(InputError, match="no manifest"):
        read_manifest(tmp_path / "nowhere")


def test_a_rerun_on_another_machine_keeps_the_records_file(tmp_path):
    # the same set to its last digits (another processor) leaves the file and its digest
    from uavstudy.data import TrajectorySet

    swarm = generate_swarm(6, seed=2)
    (first,) = write_datasets({"s": swarm}, tmp_path)
    before = (tmp_path / "s.npz").read_bytes()

    def moved(by):
        return TrajectorySet(swarm.positions * (1 + by), swarm.times, swarm.waypoints,
                             swarm.time_points, swarm.metadata)

    (again,) = write_datasets({"s": moved(1e-12)}, tmp_path)
    assert (tmp_path / "s.npz").read_bytes() == before and again["sha256"] == first["sha256"]
    (changed,) = write_datasets({"s": moved(1e-6)}, tmp_path)  # ~0.2 mm: a real change
    assert changed["sha256"] != first["sha256"]
