"""Verdicts of the paper-vs-ours rows."""
import pytest

from pacman_lab.core.paper_values import PaperValue
from pacman_lab.core.verdicts import (CONTRADICTED, NOT_COMPARABLE, REPRODUCED, TREND, Tolerance, judge,
                                      verdict_summary)


def test_within_relative_or_absolute_tolerance_is_reproduced():
    assert judge(100, 115, Tolerance(rel=0.2)) == (REPRODUCED, "within ±20 % of 100")
    assert judge(2.0, 6.5, Tolerance(rel=0.1, abs=5)) == (REPRODUCED, "within ±10 % or ±5 of 2")
    assert judge(PaperValue(77.8, "A.3 Table 2", "%"), 80.0, Tolerance(abs=5))[0] == REPRODUCED


def test_outside_tolerance_is_trend_or_contradicted():
    assert judge(30, 820, Tolerance(rel=0.2)) == (CONTRADICTED, "790 off, outside ±20 %")
    assert judge(30, 820, Tolerance(rel=0.2), trend=True) == (TREND, "790 off, outside ±20 %; the paper's trend holds")
    assert judge(30, 820, Tolerance(rel=0.2), trend=False)[1].endswith("the paper's trend does not hold")


def test_paper_range_widened_by_tolerance():
    assert judge((11, 42), 44, Tolerance(abs=3)) == (REPRODUCED, "inside the paper's range 11-42 (±3)")
    assert judge((11, 42), 71, Tolerance(abs=3))[0] == CONTRADICTED


def test_not_comparable():
    assert judge("n/a", 3, Tolerance(rel=0.1)) == (NOT_COMPARABLE, "no number on one side")
    assert judge(3, float("nan"), Tolerance(rel=0.1)) == (NOT_COMPARABLE, "no number on one side")
    assert judge(3, 3, None) == (NOT_COMPARABLE, "no tolerance stated")
    assert judge(3, 3, Tolerance(rel=0.1), why_not="a real robot") == (NOT_COMPARABLE, "a real robot")


def test_bad_tolerance():
    with pytest.raises(ValueError, match=r"^Tolerance.rel = -0.1: must be a finite number >= 0 or None$"):
        Tolerance(rel=-0.1)
    with pytest.raises(ValueError, match=r"^Tolerance: give rel, abs or both$"):
        Tolerance()


def test_summary_counts_consistency_checks_apart():
    class R:
        def __init__(self, v):
            self.verdict = v
    rows = [R(REPRODUCED), R(REPRODUCED), R(CONTRADICTED), R("consistency check")]
    assert verdict_summary(rows) == ("2 reproduced, 0 trend only, 1 contradicted, 0 not comparable "
                                     "(1 consistency check apart)")
