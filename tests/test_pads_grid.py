"""Pads a practitioner lays out: the grid, a pads file, and the matching to the destinations.

References: brute force over every assignment on small cases, and the draws of the
swarm without pads (the same seed gives the same destinations and altitudes).
"""
import itertools
import json

import numpy as np
import pytest
from scipy.spatial.distance import pdist

from cli_runner import run_cli
from uavstudy._checks import InputError
from uavstudy.data import generate_swarm, load_trajectories
from uavstudy.data.layout import assign_pads, pad_grid, read_pads


@pytest.mark.parametrize("n", [1, 7, 16, 500])
def test_the_grid_holds_one_pad_per_uav_spacing_apart_around_the_centre(n):
    pads = pad_grid(n, 1.5, (30.0, 30.0))
    assert pads.shape == (n, 2)
    if n > 1:
        assert pdist(pads).min() == pytest.approx(1.5)
    cols = int(np.ceil(np.sqrt(n)))
    assert np.unique(np.round(pads[:, 0], 9)).size == min(n, cols)
    # the full grid is centred: its corners are symmetric about the centre
    full = pad_grid(cols * int(np.ceil(n / cols)), 1.5, (30.0, 30.0))
    np.testing.assert_allclose(full.mean(axis=0), [30.0, 30.0], atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_the_assignment_is_the_smallest_total_distance_of_all(seed):
    rng = np.random.default_rng(seed)
    dest = rng.uniform(0, 10, (5, 2))
    pads = rng.uniform(0, 10, (6, 2))
    got = assign_pads(dest, pads)
    cost = np.linalg.norm(dest[:, None] - pads[None], axis=-1)
    best = min(sum(cost[i, p[i]] for i in range(5)) for p in itertools.permutations(range(6), 5))
    assert np.unique(got).size == 5
    assert sum(cost[i, got[i]] for i in range(5)) == pytest.approx(best, abs=1e-12)


def test_a_grid_changes_the_pads_only():
    paper = generate_swarm(200, seed=4)
    grid = generate_swarm(200, seed=4, pads="grid:1.5")
    np.testing.assert_array_equal(grid.waypoints[:, 2], paper.waypoints[:, 2])  # destinations
    np.testing.assert_array_equal(grid.waypoints[:, 1, 2], paper.waypoints[:, 1, 2])  # altitudes
    pads = grid.positions[:, 0]
    np.testing.assert_array_equal(pads[:, :2], grid.waypoints[:, 0, :2])
    assert pads[:, 2].max() == 0.0 and pdist(pads[:, :2]).min() == pytest.approx(1.5)
    np.testing.assert_allclose(grid.waypoints[:, 1, :2],
                               0.5 * (grid.waypoints[:, 0, :2] + grid.waypoints[:, 2, :2]))
    # every pad of the grid is used once, matched at the smallest total distance
    layout = pad_grid(200, 1.5, (30.0, 30.0))
    chosen = layout[assign_pads(paper.waypoints[:, 2, :2], layout)]
    np.testing.assert_array_equal(pads[:, :2], chosen)
    assert grid.metadata["pads"] == "grid:1.5" and "linear_sum_assignment" in \
        grid.metadata["pad_assignment"]
    assert "pads" not in paper.metadata
    assert pdist(paper.positions[:, 0, :2]).min() < 1.0  # the paper's random pads crowd


def test_a_destination_layout_keeps_the_destinations_apart():
    swarm = generate_swarm(100, seed=1, pads="grid:1.5", destinations="grid:4.5")
    assert pdist(swarm.positions[:, -1, :2]).min() == pytest.approx(4.5)
    assert swarm.metadata["destinations"] == "grid:4.5"
    np.testing.assert_allclose(swarm.positions[:, -1, :2].mean(axis=0), [250.0, 250.0], atol=3)


def test_a_pads_file_with_or_without_its_header(tmp_path):
    pads = pad_grid(12, 2.0, (20.0, 25.0))
    with_head = tmp_path / "pads.csv"
    with_head.write_text("x,y\n" + "\n".join(f"{x},{y}" for x, y in pads) + "\n")
    bare = tmp_path / "bare.csv"
    bare.write_text("\n".join(f"{x},{y}" for x, y in pads[::-1]) + "\n")
    np.testing.assert_array_equal(read_pads(with_head), pads)
    a = generate_swarm(10, seed=2, pads=with_head)
    b = generate_swarm(10, seed=2, pads=bare)
    np.testing.assert_array_equal(np.sort(a.positions[:, 0, 0]), np.sort(b.positions[:, 0, 0]))
    assert a.metadata["pads"] == "file pads.csv (12 pads)"


@pytest.mark.parametrize("text, message", [
    ("x,y\n1,2\n3,4\n", "2 pads for 10 UAVs"),
    ("x,z\n1,2\n", "must name the columns x and y"),
    ("1,2\nthree,4\n", "every row must hold"),
    ("", "holds no pads"),
])
def test_a_bad_pads_file_gets_one_line(tmp_path, text, message):
    path = tmp_path / "pads.csv"
    path.write_text(text)
    with pytest.raises(InputError, match=message) as err:
        generate_swarm(10, seed=0, pads=path)
    assert "\n" not in str(err.value)


def test_the_command_line_lays_pads_out_and_refuses_too_few(tmp_path, capsys):
    out = tmp_path / "grid.npz"
    code, stdout, err = run_cli(capsys, "generate", "--n-uavs", "20", "--pads", "grid:1.5",
                                "--out", out, "--json")
    record = json.loads(stdout)
    assert code == 0 and err == "" and record["pads"] == "grid:1.5"
    assert load_trajectories(out).equals(generate_swarm(20, seed=0, pads="grid:1.5"))
    few = tmp_path / "few.csv"
    few.write_text("x,y\n0,0\n5,5\n")
    code, _, err = run_cli(capsys, "generate", "--n-uavs", "20", "--pads", str(few), "--out",
                           tmp_path / "no.npz")
    assert code == 2 and "2 pads for 20 UAVs" in err and err.count("\n") == 1
    assert not (tmp_path / "no.npz").exists()
    for bad, message in (("grid:x", "grid:SPACING needs a spacing"),
                         ("grid:-1", "spacing must be"),
                         (str(tmp_path / "missing.csv"), "does not exist")):
        code, _, err = run_cli(capsys, "generate", "--pads", bad, "--out", tmp_path / "n.npz")
        assert code == 2 and message in err and err.count("\n") == 1
