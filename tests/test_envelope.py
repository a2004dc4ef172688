"""The operating envelope, the draws of the air and the risk of a mission, against references."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.stats import binom

from uavstudy import InputError
from uavstudy.takeoff.air import air_streams, flown_launch_ticks, gauss_markov, ticks_per_fix
from uavstudy.takeoff.envelopes import ENVELOPE_FIELDS, ENVELOPES, envelope, envelope_table
from uavstudy.takeoff.risk import clopper_pearson, mission_risk


def test_the_named_envelopes_are_those_of_the_study():
    calm, default, gusty = (envelope(n) for n in ("calm", "default", "gusty"))
    assert calm.quiet and calm.mean_wind == (-0.0, -0.0, 0.0)
    assert (default.gust_sd_m_s, default.gust_time_constant_s, default.nav_noise_m,
            default.nav_bias_m, default.launch_jitter_s) == (0.5, 3.0, 0.02, 0.0, 0.0)
    assert (gusty.gust_sd_m_s, gusty.launch_jitter_s) == (1.5, 0.1)
    assert gusty.nav_error_m == pytest.approx(0.03, abs=0.002)  # about 3 cm, bias and noise
    table = envelope_table()
    assert list(table.index) == list(ENVELOPES) and list(table.columns) == list(ENVELOPE_FIELDS)
    assert table.loc["default", "gust_correlation"] == 0.5


def test_a_mean_wind_blows_from_its_direction():
    e = envelope("calm", wind_speed_m_s=4.0, wind_from_deg=90.0)  # from the east
    np.testing.assert_allclose(e.mean_wind, (-4.0, 0.0, 0.0), atol=1e-12)
    assert e.name == "custom" and envelope(e).name == "custom"
    assert envelope("default", nav_noise_m=0.02).name == "default"  # nothing changed


@pytest.mark.parametrize("bad, message", [
    ({"launch_jitter_s": -0.1}, "launch_jitter_s"),
    ({"wind_speed_m_s": -1.0}, "wind_speed_m_s"),
    ({"gust_correlation": 1.5}, "gust_correlation"),
    ({"gust_time_constant_s": 0.0}, "gust_time_constant_s"),
    ({"sensor_noise": 0.02}, "unknown envelope field"),
])
def test_bad_envelopes_get_one_line(bad, message):
    with pytest.raises(InputError, match=message) as info:
        envelope("default", **bad)
    assert "\n" not in str(info.value)
    with pytest.raises(InputError, match="unknown envelope .stormy.; valid: calm, default"):
        envelope("stormy")


def test_each_uav_has_its_own_stream_whatever_the_swarm():
    few, shared_a = air_streams(11, 3)
    many, shared_b = air_streams(11, 50)
    for g, h in zip(few, many[:3]):
        np.testing.assert_array_equal(g.standard_normal(20), h.standard_normal(20))
    np.testing.assert_array_equal(shared_a.standard_normal(5), shared_b.standard_normal(5))
    other, _ = air_streams(12, 3)
    assert other[0].standard_normal() != air_streams(11, 3)[0][0].standard_normal()


def test_gauss_markov_has_the_stated_variance_and_correlation():
    rng = np.random.default_rng(0)
    a = math.exp(-0.1 / 3.0)
    x = gauss_markov(rng.standard_normal((200_000, 1)), 0.5, a)[:, 0]
    assert x.std() == pytest.approx(0.5, rel=0.03)
    lag = int(round(3.0 / 0.1))  # one time constant: correlation 1/e
    r = np.corrcoef(x[:-lag], x[lag:])[0, 1]
    assert r == pytest.approx(math.exp(-1.0), abs=0.03)


def test_launch_steps_and_fix_grid():
    assert flown_launch_ticks([0.0, 0.02, 0.021, -0.03], 0.0, 0.02).tolist() == [0, 1, 2, -1]
    assert ticks_per_fix(10.0, 0.02) == 5 and ticks_per_fix(50.0, 0.02) == 1
    with pytest.raises(InputError, match="divided by a whole number"):
        ticks_per_fix(7.0, 0.02)


@pytest.mark.parametrize("failed, missions", [(0, 1000), (0, 100), (0, 3), (3, 10), (17, 50),
                                              (50, 50)])
def test_clopper_pearson_against_the_binomial_it_inverts(failed, missions):
    cp = clopper_pearson(failed, missions)
    up, (lo, hi) = cp["upper_one_sided"], cp["interval"]
    # the one-sided bound u: P(X <= k | n, u) = 0.05 (u = 1 when every mission failed)
    if failed < missions:
        ref = brentq(lambda p: binom.cdf(failed, missions, p) - 0.05, 1e-12, 1 - 1e-12)
        assert up == pytest.approx(ref, rel=1e-8)
        assert hi == pytest.approx(brentq(lambda p: binom.cdf(failed, missions, p) - 0.025,
                                          1e-12, 1 - 1e-12), rel=1e-8)
    else:
        assert up == hi == 1.0
    if failed > 0:
        assert lo == pytest.approx(brentq(lambda p: binom.sf(failed - 1, missions, p) - 0.025,
                                          1e-12, 1 - 1e-12), rel=1e-8)
    else:
        assert lo == 0.0


def test_clopper_pearson_known_values():
    # the study's figures (SPEC: 0 of 1,000 below 0.30 %, 0 of 100 below 3.0 %, 0 of 3 below 63 %)
    assert clopper_pearson(0, 1000)["upper_one_sided"] == pytest.approx(0.002991, abs=5e-7)
    assert clopper_pearson(0, 100)["upper_one_sided"] == pytest.approx(0.0295, abs=5e-5)
    assert clopper_pearson(0, 3)["upper_one_sided"] == pytest.approx(0.6316, abs=5e-5)
    lo, hi = clopper_pearson(3, 10)["interval"]
    assert (round(lo, 4), round(hi, 4)) == (0.0667, 0.6525)
    r = mission_risk(2, 40)
    assert r["estimate"] == 0.05 and r["method"].startswith("Clopper-Pearson")
    with pytest.raises(InputError, match="failed"):
        clopper_pearson(5, 4)
    with pytest.raises(InputError, match="missions"):
        clopper_pearson(0, 0)


def test_the_methods_page_tabulates_the_library_envelopes():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "book" / "methods.md").read_text()
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells and cells[0] in ENVELOPES and len(cells) == 10:
            rows[cells[0]] = [float(c) for c in cells[1:]]
    assert set(rows) == set(ENVELOPES)
    fields = ("gust_sd_m_s", "gust_time_constant_s", "gust_correlation", "wind_speed_m_s",
              "nav_noise_m", "nav_bias_m", "nav_bias_time_constant_s", "fix_rate_hz",
              "launch_jitter_s")
    for name, values in rows.items():
        e = envelope(name)
        assert values == [getattr(e, f) for f in fields], name
