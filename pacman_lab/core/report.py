"""Run records: comparisons with the paper, provenance, and the files a chapter run writes.

``write_report`` is what ``pacman-lab run`` calls after a chapter's ``run``; the notebooks show
the same tables, figures and provenance inline.
"""
from __future__ import annotations

import dataclasses
import datetime as _dt
import json
import os
import platform
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .paths import REPO_ROOT
from .tables import comparison_table, markdown_table


@dataclass(frozen=True)
class Comparison:
    """One quantity, the paper's value beside ours.

    ``paper`` may be a ``PaperValue`` (its reference is taken from it) or a plain value.
    """

    quantity: str
    paper: Any
    ours: Any
    unit: str = ""
    note: str = ""
    ref: str = ""

    def __post_init__(self):
        if hasattr(self.paper, "ref") and not self.ref:
            object.__setattr__(self, "ref", self.paper.ref)
        if hasattr(self.paper, "unit") and not self.unit:
            object.__setattr__(self, "unit", self.paper.unit)

    def to_dict(self) -> dict:
        p = self.paper.value if hasattr(self.paper, "value") else self.paper
        return {"quantity": self.quantity, "paper": to_jsonable(p), "ours": to_jsonable(self.ours),
                "unit": self.unit, "ref": self.ref, "note": self.note}


def to_jsonable(obj: Any, nonfinite: str = "null", drop_private: bool = False) -> Any:
    """Convert numpy types, dataclasses, tuples, paths and ``PaperValue``s into JSON values.

    The one sanitiser of the package. ``nonfinite="null"`` writes NaN and inf as None (strict
    JSON, ``allow_nan=False``); ``"keep"`` leaves them numbers, for callers that must still see a
    blown-up value or hash it unchanged (the batch runner's records and trial keys).
    ``drop_private`` leaves out dict entries whose key starts with ``_`` (live objects a chapter
    keeps beside its record, such as A.6's plans).
    """
    if nonfinite not in ("null", "keep"):
        raise ValueError(f"to_jsonable: nonfinite = {nonfinite!r}: must be one of 'null', 'keep'")

    def conv(o: Any) -> Any:
        if dataclasses.is_dataclass(o) and not isinstance(o, type):
            return {k: conv(v) for k, v in dataclasses.asdict(o).items()}
        if isinstance(o, dict):
            return {str(k): conv(v) for k, v in o.items() if not (drop_private and str(k).startswith("_"))}
        if isinstance(o, (list, tuple)):
            return [conv(v) for v in o]
        if isinstance(o, np.ndarray):
            return conv(o.tolist())
        if isinstance(o, np.generic):
            return conv(o.item())
        if isinstance(o, float) and nonfinite == "null" and (o != o or o in (float("inf"), float("-inf"))):
            return None
        if isinstance(o, Path):
            return str(o)
        if hasattr(o, "value") and hasattr(o, "ref"):
            return conv(o.value)
        return o

    return conv(obj)


def git_commit() -> str:
    """The checkout's commit (``+dirty`` when it has uncommitted changes), or ``unknown``."""
    try:
        sha = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=REPO_ROOT, capture_output=True,
                             text=True, timeout=10).stdout.strip()
        if not sha:
            return "unknown"
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=REPO_ROOT,
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return sha + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def provenance_libraries() -> dict:
    """Installed versions of the libraries a result depends on (None: not installed)."""
    from importlib import metadata

    libs = {}
    for name in ("numpy", "scipy", "sapien", "pin", "casadi", "ompl", "trimesh", "networkx", "meshcat", "coacd"):
        try:
            libs[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            libs[name] = None
    return libs


def cpu_model() -> str:
    """The CPU's model name and widest vector extension (Linux ``/proc/cpuinfo``): IPOPT's path on
    the A.7 problems differs between machines whose BLAS and MUMPS kernels round differently."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return f"{platform.processor() or 'unknown'}, unknown"
    first = {}  # the first processor's entries
    for ln in text.splitlines():
        key, _, value = ln.partition(":")
        first.setdefault(key.strip(), value.strip())
    name, flags = first.get("model name", "unknown"), set(first.get("flags", "").split())
    simd = next((f for f in ("avx512f", "avx2", "avx", "sse4_2") if f in flags), "none")
    return f"{name}, {simd}"


def provenance(mode: str | None = None, seed: int | None = None, duration_s: float | None = None,
               extra: dict | None = None) -> dict:
    """Version, commit, mode, seed, machine, library versions and duration of a run."""
    from .. import __version__
    from .modes import current_mode

    libs = provenance_libraries()
    out = {
        "pacman_lab": __version__,
        "git_commit": git_commit(),
        "mode": mode or current_mode(),
        "seed": seed,
        "machine": f"{platform.node()} {platform.machine()} {os.cpu_count()} cores, {platform.system()} {platform.release()}",
        "cpu": cpu_model(),
        "python": platform.python_version(),
        "libraries": libs,
        "date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "duration_s": None if duration_s is None else round(float(duration_s), 2),
    }
    if extra:
        out.update(extra)
    return out


def write_benchmark(name: str, data: dict, duration_s: float | None = None) -> Path:
    """Write ``benchmarks/results/<name>.json``: ``data`` plus a ``provenance`` entry (version,
    commit, machine, libraries, date, duration), so every ratio carries the run it came from."""
    from .paths import REPO_ROOT

    path = REPO_ROOT / "benchmarks" / "results" / f"{name}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    body = {**to_jsonable(data), "provenance": provenance(duration_s=duration_s)}
    path.write_text(json.dumps(body, indent=1))
    return path


def provenance_markdown(prov: dict) -> str:
    rows = [(k, v if not isinstance(v, dict) else ", ".join(f"{a} {b}" for a, b in v.items()))
            for k, v in prov.items()]
    return markdown_table(["", "value"], rows)


def write_report(out: Path, chapter: Any, params: Any, results: Any, duration_s: float, mode: str) -> Path:
    """Write ``results.json``, ``figures/*.png``, ``scenes/*.html`` and ``report.md`` into ``out``.

    ``chapter`` is a ``pacman_lab.core.chapters.Chapter``. Returns the report path.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    cache = getattr(results, "run_cache", None)
    prov = provenance(mode=mode, seed=getattr(params, "seed", None), duration_s=duration_s,
                      extra={"run_cache": cache} if cache else None)
    comparisons = list(results.comparisons())
    checks = results.checks(mode)
    record = {
        "chapter": chapter.name, "section": chapter.section, "annex": chapter.annex,
        "provenance": prov, "params": to_jsonable(params),
        "comparisons": [c.to_dict() for c in comparisons],
        "checks": {k: bool(v) for k, v in checks.items()},
        "results": to_jsonable(results.to_dict()),
    }
    tmp = out / "results.json.tmp"
    tmp.write_text(json.dumps(record, indent=1, allow_nan=False))
    tmp.replace(out / "results.json")

    fig_names = []
    for name, fig in results.figures().items():
        fig.savefig(out / "figures" / f"{name}.png", dpi=110, bbox_inches="tight")
        plt.close(fig)
        fig_names.append(name)
    scene_names = []
    scenes = results.scenes()
    if scenes:
        (out / "scenes").mkdir(exist_ok=True)
        for name, html in scenes.items():
            (out / "scenes" / f"{name}.html").write_text(html)
            scene_names.append(name)

    parts = [f"# {chapter.section} ({chapter.annex}) {chapter.title}", "",
             f"Reproduces: {chapter.reproduces}. Mode `{mode}`, seed {prov['seed']}, "
             f"{duration_s:.1f} s.", "", "## The paper's numbers beside ours", "",
             comparison_table(comparisons) if comparisons else "(no numeric comparison)", ""]
    for name, table in results.tables().items():
        parts += [f"## {name}", "", table, ""]
    parts += ["## Where we differ and why", "", results.discussion(), "", "## Checks", "",
              checks_markdown(checks), ""]
    if fig_names:
        parts += ["## Figures", ""] + [f"![{n}](figures/{n}.png)" for n in fig_names] + [""]
    if scene_names:
        parts += ["## 3-D scenes (open in a browser)", ""] + [f"- [{n}](scenes/{n}.html)" for n in scene_names] + [""]
    parts += ["## Provenance", "", provenance_markdown(prov), ""]
    path = out / "report.md"
    path.write_text("\n".join(parts))
    return path


class Timer:
    """``with Timer() as t: ...; t.seconds``"""

    def __enter__(self):
        self._t0 = time.perf_counter()
        self.seconds = 0.0
        return self

    def __exit__(self, *exc):
        self.seconds = time.perf_counter() - self._t0
        return False


def split_checks(checks: dict[str, bool]) -> tuple[dict[str, bool], dict[str, bool]]:
    """(invariants, reported): keys starting with ``claim`` (the paper's claims) or ``measured``
    (results we report, such as re-simulation agreement) are checked and shown but not required
    to hold; every other check is an invariant that must hold."""
    claims = {k: bool(v) for k, v in checks.items() if k.lower().startswith(("claim", "measured"))}
    return {k: bool(v) for k, v in checks.items() if k not in claims}, claims


def checks_markdown(checks: dict[str, bool]) -> str:
    """The checks as a markdown list: invariants first, then the paper's claims."""
    inv, claims = split_checks(checks)
    lines = ["**Invariants** (must hold):", ""] + [f"- {'✅' if v else '❌'} {k}" for k, v in inv.items()]
    if claims:
        lines += ["", "**The paper's claims and measured properties** (checked, not assumed):", ""]
        lines += [f"- {'✅ holds' if v else '✗ does not hold here'}: {k}" for k, v in claims.items()]
    return "\n".join(lines)


def assert_checks(checks: dict[str, bool]) -> str:
    """Raise ``AssertionError`` naming every failed invariant; return :func:`checks_markdown`."""
    inv, _ = split_checks(checks)
    failed = [k for k, v in inv.items() if not v]
    if failed:
        raise AssertionError("invariants that do not hold: " + "; ".join(failed))
    return checks_markdown(checks)
