"""Chapter 4's figures take every input type and draw what they say."""
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from uavstudy.data import generate_swarm  # noqa: E402
from uavstudy.icdab import (cascade_example, detect_collisions, padding_array,  # noqa: E402
                            run_icdab)
from uavstudy.icdab.plots import (plot_cascade, plot_manoeuvre, plot_pad_map,  # noqa: E402
                                  plot_padding_array, plot_sweep)


@pytest.fixture(scope="module")
def swarm():
    return generate_swarm(60, seed=5, start_range=(10, 20), destination_range=(40, 50))


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


@pytest.mark.parametrize("form", ["set", "path", "array"])
def test_pad_map_joins_the_pairs_that_collide_on_the_pads(swarm, tmp_path, form):
    data = {"set": swarm, "path": swarm.save(tmp_path / "s.npz"), "array": swarm.positions}[form]
    report = detect_collisions(swarm, 0.5)
    axes = plot_pad_map(data, report)
    at_takeoff = int(np.count_nonzero(report.events[:, 2] == 0))
    red = [ln for ln in axes[0].get_lines() if ln.get_color() == "tab:red"]
    assert len(red) == at_takeoff > 0
    x, y = red[0].get_data()
    i, j = report.events[report.events[:, 2] == 0][0, :2]
    np.testing.assert_array_equal(x, swarm.positions[[i, j], 0, 0])


def test_manoeuvre_uses_the_sets_clock_or_sample_indices(swarm):
    r = run_icdab(swarm, verify=False)
    u1, u2, w = r.avoidance.log[0].tolist()
    axes = plot_manoeuvre(swarm, r.avoidance.positions, u1, u2, w, threshold=1.0)
    x = axes[0].get_lines()[0].get_xdata()
    np.testing.assert_array_equal(x, swarm.times[max(w - 20, 0):w + 21])
    assert axes[0].get_xlabel() == "t (s)"
    axes = plot_manoeuvre(swarm.positions, r.avoidance.positions, u1, u2, w, threshold=1.0)
    assert axes[0].get_xlabel() == "sample"
    y = axes[0].get_lines()[1].get_ydata()
    np.testing.assert_array_equal(y, r.avoidance.positions[u1, max(w - 20, 0):w + 21, 2])


def test_padding_plot_draws_the_array_or_a_strategy():
    ax = plot_padding_array(padding_array(0.5, 0.5, 5), 0.5, 0.5)
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), padding_array(0.5, 0.5, 5))
    ax = plot_padding_array("triangle", 0.5, 0.5, k=4)
    line = ax.get_lines()[0]
    np.testing.assert_array_equal(line.get_xdata(), np.arange(-4, 5))
    np.testing.assert_allclose(line.get_ydata(), padding_array(0.5, 0.5, 4))


def test_cascade_and_sweep_figures(swarm):
    from pathlib import Path

    from uavstudy.data import load_trajectories

    default = load_trajectories(Path(__file__).resolve().parents[1] / "data" / "swarm_minjerk.npz")
    e = cascade_example(default, 0.5, 0.5, 2.9)
    axes = plot_cascade(default, e, threshold=1.0)
    assert axes.shape == (2, 2) and axes[1, 0].get_xlabel() == "t (s)"
    import pandas as pd

    from uavstudy.icdab import sweep_safe_distance

    table = sweep_safe_distance(swarm, [0.5, 1.5], verify=False)
    paper = pd.DataFrame({"paper_collisions": [41], "paper_batches": [5],
                          "paper_largest_batch": [315]}, index=[0.5])
    axes = plot_sweep(table, paper)
    np.testing.assert_array_equal(axes[1].get_lines()[0].get_ydata(), table["n_batches"])
