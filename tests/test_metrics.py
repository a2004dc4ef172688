"""The five metrics of the paper's Table 4 against explicit loops, and the near-zero rule."""
import math

import numpy as np
import pytest

from uavstudy import InputError
from uavstudy.prediction.metrics import METRICS, regression_metrics


def _loops(y, p, tol=1e-9):
    n = len(y)
    mse = sum((a - b) ** 2 for a, b in zip(y, p)) / n
    mae = sum(abs(a - b) for a, b in zip(y, p)) / n
    def kept(a):  # a target that counts as zero leaves MAPE and SMAPE
        return abs(a) >= tol if tol > 0 else a != 0

    ape = [abs(a - b) / abs(a) for a, b in zip(y, p) if kept(a)]
    sape = [2 * abs(a - b) / (abs(a) + abs(b)) for a, b in zip(y, p) if kept(a)]
    literal = [2 * abs(a - b) / (abs(a) + abs(b)) for a, b in zip(y, p) if abs(a) + abs(b) != 0]
    return {"mse": mse, "rmse": math.sqrt(mse), "mae": mae, "mape": 100 * sum(ape) / len(ape),
            "smape": 100 * sum(sape) / len(sape),
            "smape_with_near_zero": 100 * sum(literal) / len(literal),
            "mape_left_out": n - len(ape), "smape_left_out": n - len(sape)}


def test_metrics_match_explicit_loops(rng):
    y = rng.uniform(-5, 50, size=(7, 21))
    y[:, 0] = 0.0  # take-off altitude
    p = y + rng.normal(scale=0.3, size=y.shape)
    p[:3, 0] = 0.0  # three exact zeros predicted: 0/0 in SMAPE
    y[:, -1] = rng.uniform(-1e-12, 1e-12, size=7)  # landing: rounding residue
    y[0, 5] = 5e-10  # one more target below the tolerance
    got = regression_metrics(y, p)
    ref = _loops(y.ravel().tolist(), p.ravel().tolist())
    for k in (*METRICS, "smape_with_near_zero"):
        assert got[k] == pytest.approx(ref[k], rel=1e-12)
    assert got["mape_left_out"] == ref["mape_left_out"] == 15  # 7 zeros, 7 residues, 1 more
    assert got["smape_left_out"] == ref["smape_left_out"] == 15
    assert got["n"] == y.size
    # the residue terms are each worth about 200 %: the literal formula is far larger
    assert got["smape_with_near_zero"] > 3 * got["smape"]


def test_zero_tolerance_zero_leaves_out_exact_zeros_only(rng):
    y = rng.uniform(1, 50, size=(5, 9))
    y[:, 0] = 0.0
    y[:, -1] = 1e-12
    p = y + rng.normal(scale=0.1, size=y.shape)
    p[:2, 0] = 0.0
    got = regression_metrics(y, p, zero_tolerance=0.0)
    ref = _loops(y.ravel().tolist(), p.ravel().tolist(), tol=0.0)
    for k in (*METRICS, "smape_with_near_zero"):
        assert got[k] == pytest.approx(ref[k], rel=1e-12)
    assert (got["mape_left_out"], got["smape_left_out"]) == (5, 5)  # the exact zeros only


def test_one_rounding_level_target_makes_the_literal_smape():
    # 200 samples predicted to 1e-9 of their size, and one landing residue predicted as 1e-6 m
    y = np.concatenate([np.linspace(1, 40, 200), [1.3e-12]])
    p = np.concatenate([y[:200] * (1 + 1e-9), [1e-6]])
    m = regression_metrics(y, p)
    assert m["smape"] == pytest.approx(1e-7, rel=1e-3)  # 1e-9 relative, in per cent
    assert m["smape_with_near_zero"] == pytest.approx(200 / 201, rel=1e-3)
    assert m["smape_left_out"] == 1
    with pytest.raises(InputError, match="zero_tolerance"):
        regression_metrics(y, p, zero_tolerance=-1.0)


def test_perfect_prediction():
    y = np.array([[0.0, 1.0, -2.0]])
    m = regression_metrics(y, y)
    assert m["mse"] == m["rmse"] == m["mae"] == m["mape"] == m["smape"] == 0.0
    assert (m["mape_left_out"], m["smape_left_out"]) == (1, 1)


def test_all_terms_left_out_gives_nan():
    m = regression_metrics(np.zeros(4), np.zeros(4))
    assert math.isnan(m["mape"]) and math.isnan(m["smape"])
    assert m["mape_left_out"] == m["smape_left_out"] == 4


def test_smape_is_symmetric_and_bounded(rng):
    y = rng.uniform(1, 10, 100)
    p = rng.uniform(-10, 10, 100)
    assert regression_metrics(y, p)["smape"] == pytest.approx(regression_metrics(p, y)["smape"])
    assert regression_metrics(y, -y)["smape"] == pytest.approx(200.0)


def test_bad_input():
    with pytest.raises(InputError, match="same shape"):
        regression_metrics(np.zeros(3), np.zeros(4))
    with pytest.raises(InputError, match="NaN"):
        regression_metrics([1.0, np.nan], [1.0, 2.0])
    with pytest.raises(InputError, match="empty"):
        regression_metrics([], [])


def test_smape_upper_bound_holds_and_is_tight_for_equal_terms():
    from uavstudy.prediction.metrics import smape_upper_bound

    rng = np.random.default_rng(7)
    for _ in range(200):
        y = rng.uniform(1, 300, size=50) * rng.choice([-1, 1], size=50)
        p = y + rng.normal(scale=rng.uniform(1e-6, 5), size=50)
        m = regression_metrics(y, p)
        assert m["smape"] <= smape_upper_bound(m["mse"], y) * (1 + 1e-12)
    # with equal relative errors it is within its factor 2 (|y| + |y_hat| ~ 2 |y|) of SMAPE
    y = np.full(10, 50.0)
    p = y * (1 + 1e-9)
    m = regression_metrics(y, p)
    assert smape_upper_bound(m["mse"], y) == pytest.approx(2 * m["smape"], rel=1e-6)
    with pytest.raises(InputError, match="non-zero"):
        smape_upper_bound(1.0, [0.0, 0.0])
