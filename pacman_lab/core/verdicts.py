"""A verdict for every number set beside the paper's.

Each row of a chapter's comparison gets one of four verdicts, and says why:

- **reproduced**: ours is within the row's stated tolerance of the paper's value (or inside the
  paper's range, widened by the tolerance);
- **trend only**: outside the tolerance, but the row's trend (a direction or an ordering the paper
  reports, checked on our data) holds;
- **contradicted**: outside the tolerance and the trend, if one is stated, does not hold;
- **not comparable**: a value is missing or not a number, or the row says why it cannot be compared.

Rows that only restate an input or hold by construction (a problem size, a recomputed total) are
**consistency checks**: they are listed apart and never counted as reproductions.

A tolerance is relative (``rel=0.2``: within 20 % of the paper's value) or absolute (``abs=5``, in
the row's unit), or both (either suffices).
"""
from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import Any, Iterable

__all__ = ["REPRODUCED", "TREND", "CONTRADICTED", "NOT_COMPARABLE", "CONSISTENCY", "VERDICTS",
           "Tolerance", "judge", "verdict_counts", "verdict_summary"]

REPRODUCED, TREND, CONTRADICTED = "reproduced", "trend only", "contradicted"
NOT_COMPARABLE, CONSISTENCY = "not comparable", "consistency check"
VERDICTS = (REPRODUCED, TREND, CONTRADICTED, NOT_COMPARABLE)


@dataclass(frozen=True)
class Tolerance:
    """How far ours may be from the paper's value and still count as reproduced."""

    rel: float | None = None  # share of |paper|
    abs: float | None = None  # in the row's unit

    def __post_init__(self):
        for name in ("rel", "abs"):
            v = getattr(self, name)
            if v is not None and not (isinstance(v, (int, float)) and v >= 0 and math.isfinite(v)):
                raise ValueError(f"Tolerance.{name} = {v!r}: must be a finite number >= 0 or None")
        if self.rel is None and self.abs is None:
            raise ValueError("Tolerance: give rel, abs or both")

    def describe(self) -> str:
        parts = ([f"±{self.rel * 100:g} %"] if self.rel is not None else []) + (
            [f"±{self.abs:g}"] if self.abs is not None else [])
        return " or ".join(parts)

    def slack(self, paper: float) -> float:
        return max(self.rel * abs(paper) if self.rel is not None else 0.0,
                   self.abs if self.abs is not None else 0.0)


def _number(x: Any) -> float | None:
    if hasattr(x, "value") and hasattr(x, "ref"):  # a PaperValue
        x = x.value
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        try:
            import numpy as np

            if isinstance(x, np.number):
                return float(x)
        except ImportError:  # pragma: no cover
            pass
        return None
    return float(x) if math.isfinite(float(x)) else None


def _range(x: Any) -> tuple[float, float] | None:
    if hasattr(x, "value") and hasattr(x, "ref"):
        x = x.value
    if isinstance(x, (tuple, list)) and len(x) == 2:
        lo, hi = _number(x[0]), _number(x[1])
        if lo is not None and hi is not None:
            return (min(lo, hi), max(lo, hi))
    return None


def judge(paper: Any, ours: Any, tolerance: Tolerance | None, trend: bool | None = None,
          why_not: str = "") -> tuple[str, str]:
    """(verdict, reason) of one row: see the module docstring.

    ``trend`` is whether the paper's trend holds in our data (None: the row states no trend).
    ``why_not``: the reason a row cannot be compared (forces "not comparable").
    """
    if why_not:
        return NOT_COMPARABLE, why_not
    p_rng, p, o = _range(paper), _number(paper), _number(ours)
    if o is None or (p is None and p_rng is None):
        return NOT_COMPARABLE, "no number on one side"
    if tolerance is None:
        return NOT_COMPARABLE, "no tolerance stated"
    if p_rng is not None:
        lo, hi = p_rng
        s = max(tolerance.slack(lo), tolerance.slack(hi))
        inside = lo - s <= o <= hi + s
        where = f"inside the paper's range {lo:g}-{hi:g} ({tolerance.describe()})"
        off = min(abs(o - lo), abs(o - hi))
    else:
        s = tolerance.slack(p)
        inside = abs(o - p) <= s
        where = f"within {tolerance.describe()} of {p:g}"
        off = abs(o - p)
    if inside:
        return REPRODUCED, where
    miss = f"{off:.3g} off, outside {tolerance.describe()}"
    if trend is None:
        return CONTRADICTED, miss
    return (TREND, f"{miss}; the paper's trend holds") if trend else (
        CONTRADICTED, f"{miss}; the paper's trend does not hold")


def verdict_counts(rows: Iterable[Any]) -> Counter:
    """How many rows have each verdict (rows with a ``verdict`` attribute; consistency checks apart)."""
    return Counter(getattr(r, "verdict", NOT_COMPARABLE) for r in rows)


def verdict_summary(rows: Iterable[Any]) -> str:
    """"3 reproduced, 1 trend only, 2 contradicted, 0 not comparable (4 consistency checks apart)"."""
    c = verdict_counts(rows)
    text = ", ".join(f"{c.get(v, 0)} {v}" for v in VERDICTS)
    if c.get(CONSISTENCY):
        text += f" ({c[CONSISTENCY]} consistency check{'s' if c[CONSISTENCY] != 1 else ''} apart)"
    return text
