"""Chapter 1's figures: what they draw is the computation, and every axis names its unit."""
import re

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from uavstudy import InputError  # noqa: E402
from uavstudy.data import generate_swarm, minimum_jerk_basis  # noqa: E402
from uavstudy.data import plots  # noqa: E402

UNIT = re.compile(r"\((m|mm|m/s|m/s²|mm/s³|s)\)$")


@pytest.fixture(scope="module")
def swarms():
    return {
        "minjerk": generate_swarm(6, seed=3),
        "flight": generate_swarm(6, seed=3, generator="flight"),
        "calm": generate_swarm(6, seed=3, generator="flight", wind_gust=0, sensor_noise=0),
    }


@pytest.fixture(scope="module")
def figures(swarms):
    mj = swarms["minjerk"]
    made = {
        "paths_3d": plots.figure_paths_3d(mj),
        "top_view_and_altitude": plots.figure_top_view_and_altitude(mj),
        "minjerk_vs_quintic": plots.figure_minjerk_vs_quintic(mj.waypoints[0], mj.time_points),
        "flight_deviation": plots.figure_flight_deviation(mj, swarms["flight"], swarms["calm"]),
        "speed_profiles": plots.figure_speed_profiles({"minjerk": mj,
                                                       "flight": swarms["flight"]}),
    }
    yield made
    for fig in made.values():
        plt.close(fig)


def _line(ax, label):
    return next(line for line in ax.get_lines() if line.get_label() == label)


def test_every_axis_of_every_figure_names_its_quantity_and_unit(figures):
    for name, fig in figures.items():
        for ax in fig.axes:
            labels = [ax.get_xlabel(), ax.get_ylabel()]
            if hasattr(ax, "get_zlabel"):
                labels.append(ax.get_zlabel())
            for label in labels:
                assert UNIT.search(label), f"{name}: axis label {label!r} has no unit"
                assert len(label.split("(")[0].strip()) > 0, f"{name}: {label!r} names no quantity"


def test_figures_fit_the_column_with_at_most_three_panels_a_row(figures):
    assert plots.STYLE["figure.dpi"] >= 150 and plots.STYLE["savefig.dpi"] >= 150
    assert plots.STYLE["font.size"] >= 9
    for name, fig in figures.items():
        assert fig.get_size_inches()[0] <= plots.FIGURE_WIDTH + 1e-9, name
        rows = {}
        for ax in fig.axes:
            bottom = round(ax.get_position().y0, 2)
            rows[bottom] = rows.get(bottom, 0) + 1
        assert max(rows.values()) <= 3, f"{name}: {rows}"


def test_panels_are_lettered_in_order(figures):
    for name in ("top_view_and_altitude", "minjerk_vs_quintic", "flight_deviation"):
        titles = [ax.get_title(loc="left") for ax in figures[name].axes]
        assert [t[:3] for t in titles] == [f"({c})" for c in "abcdef"[:len(titles)]], name
        assert all(ax.get_title() == "" for ax in figures[name].axes)


def test_the_deviation_figure_draws_flight_minus_minjerk(figures, swarms):
    fig = figures["flight_deviation"]
    mj, fl, calm = swarms["minjerk"], swarms["flight"], swarms["calm"]
    one, quiet, swarm = fig.axes
    for a, name in enumerate("xyz"):
        np.testing.assert_allclose(_line(one, f"{name} axis").get_ydata(),
                                   fl.positions[0, :, a] - mj.positions[0, :, a])
        np.testing.assert_allclose(_line(quiet, f"{name} axis").get_ydata(),  # in mm
                                   1e3 * (calm.positions[0, :, a] - mj.positions[0, :, a]))
    distance = np.sqrt(((fl.positions - mj.positions) ** 2).sum(axis=2))
    median = _line(swarm, "flight")
    np.testing.assert_allclose(median.get_xdata(), mj.times[1:])
    np.testing.assert_allclose(median.get_ydata(), np.median(distance[:, 1:], axis=0))
    assert swarm.get_yscale() == "log"


def test_the_quintic_figure_compares_the_two_curves_through_the_waypoints(figures, swarms):
    mj = swarms["minjerk"]
    wp, tp = mj.waypoints[0], mj.time_points
    axes = np.array(figures["minjerk_vs_quintic"].axes).reshape(2, 3)
    for row, a in enumerate((0, 2)):  # x and z
        position, velocity, jerk = axes[row]
        for label in ("minjerkpolytraj (degree 7)", "Flash-Hogan quintic, rest to rest"):
            line = _line(position, label)
            t, q = line.get_xdata(), line.get_ydata()
            np.testing.assert_allclose(np.interp(tp, t, q), wp[:, a], atol=1e-9)
        # MATLAB's curve starts with zero jerk; the quintic with 60 (Delta x) / T^3 (mm/s^3)
        start_jerk = _line(jerk, "minjerkpolytraj (degree 7)").get_ydata()[0]
        assert start_jerk == pytest.approx(0, abs=1e-12)
        quintic_jerk = _line(jerk, "Flash-Hogan quintic, rest to rest").get_ydata()[0]
        assert quintic_jerk == pytest.approx(1e3 * 60 * (wp[1, a] - wp[0, a]) / 100.0**3)
        # the quintic stops at the interior waypoint; MATLAB's x keeps moving there
        v = _line(velocity, "Flash-Hogan quintic, rest to rest")
        assert abs(np.interp(100.0, v.get_xdata(), v.get_ydata())) < 1e-9
    v = _line(axes[0, 1], "minjerkpolytraj (degree 7)")
    assert np.interp(100.0, v.get_xdata(), v.get_ydata()) > 0.5


def test_speed_profiles_fill_the_first_dataset_and_outline_the_others(figures, swarms):
    speed_ax = figures["speed_profiles"].axes[0]
    filled = [c for c in speed_ax.collections if c.get_label() == "minjerk, 5-95 %"]
    assert len(filled) == 1 and not [c for c in speed_ax.collections
                                     if c.get_label().startswith("flight")]
    speed, _ = plots.speed_and_acceleration(swarms["flight"])
    np.testing.assert_allclose(_line(speed_ax, "flight, 5-95 %").get_ydata(),
                               np.percentile(speed, 5, axis=0))


def test_speed_and_acceleration_match_the_exact_derivatives(swarms):
    mj = swarms["minjerk"]
    speed, acceleration = plots.speed_and_acceleration(mj)
    v = np.einsum("ti,nid->ntd", minimum_jerk_basis(mj.time_points, mj.times, 1), mj.waypoints)
    a = np.einsum("ti,nid->ntd", minimum_jerk_basis(mj.time_points, mj.times, 2), mj.waypoints)
    inner = slice(2, -2)  # central differences, one-sided at the ends
    np.testing.assert_allclose(speed[:, inner], np.linalg.norm(v, axis=2)[:, inner],
                               rtol=0, atol=1e-3)
    np.testing.assert_allclose(acceleration[:, inner], np.linalg.norm(a, axis=2)[:, inner],
                               rtol=0, atol=1e-3)


def test_path_deviation_is_the_distance_and_checks_shapes(swarms):
    mj, fl = swarms["minjerk"], swarms["flight"]
    d = plots.path_deviation(mj, fl)
    assert d.shape == (6, 201) and np.all(d[:, 0] == 0)  # both start on the pad
    k = (2, 57)
    assert d[k] == pytest.approx(np.sqrt(((fl.positions[k] - mj.positions[k]) ** 2).sum()))
    with pytest.raises(InputError, match="same shape"):
        plots.path_deviation(mj, generate_swarm(2, seed=0))


def test_one_dataset_is_labelled_with_its_own_generator(swarms):
    fig = plots.figure_top_view_and_altitude(swarms["flight"])
    try:
        altitude = fig.axes[1]
        labels = [t.get_text() for t in altitude.get_legend().get_texts()]
        assert labels == ["flight", "waypoints"]
        assert altitude.get_lines()[0].get_color() == plots.COLORS["flight"]
    finally:
        plt.close(fig)
