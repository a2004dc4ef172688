"""The verdict rules of the reproduction summary."""
import math

import pytest

from uavstudy import InputError
from uavstudy.reproduction import (VERDICTS, agrees, claim, claims_table, decades, verdict,
                                   verdict_counts)


@pytest.mark.parametrize("ours, paper, kind, expected", [
    (1.0e-10, 1.0e-9, "mse", True),      # exactly one decade: agrees
    (0.99e-10, 1.0e-9, "mse", False),    # just past it
    (5e-9, 1e-9, "mse", True),
    (2e-26, 1.7e-10, "mse", False),
    (0.30, 0.15, "percent", True),
    (0.31, 0.15, "percent", False),
    (7e-5, 0.16, "percent", False),
    (236, 262, "count", True),           # -9.9 %
    (235, 262, "count", False),          # -10.3 %
    (0, 0, "count", True),
    (None, 1.0, "mse", None),
    (float("nan"), 1.0, "count", None),
])
def test_agreement_rules(ours, paper, kind, expected):
    assert agrees(ours, paper, kind) is expected


def test_verdict_words_and_counts():
    assert [verdict(True), verdict(False), verdict(None)] == list(VERDICTS)
    table = claims_table([
        claim("4.1", "a", 1, 1, True, "same"),
        claim("4.1", "b", 1, 9, False, "differs"),
        claim("4.2", "c", 1, None, None, "unknown"),
        claim("4.2", "d", 2, 2, True, "same"),
    ])
    assert list(table.index) == [1, 2, 3, 4]
    assert verdict_counts(table).to_dict() == {"reproduced": 2, "not reproduced": 1, "not determinable": 1}


def test_decades_and_refusals():
    assert decades(1e-6, 1e-9) == pytest.approx(3.0)
    assert math.isclose(decades(2.0, 2.0), 0.0)
    with pytest.raises(InputError, match="ours"):
        decades(0.0, 1.0)
    with pytest.raises(InputError, match="unknown kind"):
        agrees(1, 1, "ratio")
    with pytest.raises(InputError, match="claim needs"):
        claim("1", "", 1, 1, True, "")
