"""Markdown tables, and the side-by-side table of the paper's numbers beside ours."""
from __future__ import annotations

import math
from typing import Any, Iterable, Sequence


def fmt(value: Any, digits: int = 3) -> str:
    """Format a number, a ``(min, max)`` range, ``None`` or a string for a table cell."""
    if value is None:
        return "–"
    if hasattr(value, "value") and hasattr(value, "ref"):  # a PaperValue
        value = value.value
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (tuple, list)) and len(value) == 2 and all(isinstance(v, (int, float)) for v in value):
        return f"{fmt(value[0], digits)}-{fmt(value[1], digits)}"
    if isinstance(value, float):
        if math.isnan(value):
            return "n/a"
        if math.isinf(value):  # e.g. a time ratio where the median run found no solution
            return "∞" if value > 0 else "-∞"
        if value == int(value) and abs(value) < 1e6:
            return str(int(value))
        return f"{value:.{digits}g}"
    return str(value)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def markdown_table(headers: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """A GitHub-flavoured markdown table; cells are formatted with :func:`fmt`."""
    lines = ["| " + " | ".join(_cell(str(h)) for h in headers) + " |",
             "|" + "|".join("---" for _ in headers) + "|"]
    for row in rows:
        row = list(row)
        if len(row) != len(headers):
            raise ValueError(f"table row has {len(row)} cells, the header has {len(headers)}: {row!r}")
        lines.append("| " + " | ".join(_cell(fmt(c)) for c in row) + " |")
    return "\n".join(lines)


def comparison_table(rows: Iterable[Any]) -> str:
    """Markdown table of ``Comparison`` rows: quantity, paper, ours, unit, reference, note."""
    return markdown_table(
        ["quantity", "paper", "ours", "unit", "paper ref.", "note"],
        [(r.quantity, r.paper, r.ours, r.unit, r.ref, r.note) for r in rows],
    )
