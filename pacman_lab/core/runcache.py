"""Whole-chapter result cache: a paper-scale run is computed once and then reused.

``make reproduce`` runs every chapter through ``pacman-lab reproduce`` and then builds the book,
which executes the notebooks, which call the same ``run(params, out)``. Without this cache the
book would redo every paper-scale experiment (A.5's planner study, A.7's solves). With it, a
chapter's ``run`` stores its ``Results`` in ``out/_run/<key>.pkl`` and a later call with the
same key loads them and says so.

The key covers everything that decides the result: the chapter, its ``Params`` (every field),
the source of the package (the shared library, this chapter's subpackage and those of the
chapters it imports, not the others), the model assets, the versions of the libraries that
compute (SAPIEN, CasADi, Pinocchio, ...), and which object-scan sources exist (scans or
stand-ins). Any change to one of them means a fresh run. ``PACMAN_LAB_REUSE=0`` forces a fresh run anyway;
batch caches of single trials (A.1, A.2) resume as before underneath.
"""
from __future__ import annotations

import dataclasses
import datetime as _dt
import functools
import hashlib
import json
import os
import pickle
import time
import warnings
from pathlib import Path
from typing import Any, Callable

from .paths import ASSETS, REPO_ROOT

REUSE_VAR = "PACMAN_LAB_REUSE"
CACHE_DIR = "_run"
_PACKAGE = REPO_ROOT / "pacman_lab"


def reuse_enabled() -> bool:
    """False when ``$PACMAN_LAB_REUSE`` is 0/false/no, else True."""
    return os.environ.get(REUSE_VAR, "1").strip().lower() not in ("0", "false", "no")


def _params_blob(params: Any) -> str:
    from .report import to_jsonable

    data = dataclasses.asdict(params) if dataclasses.is_dataclass(params) else params
    return json.dumps(to_jsonable(data), sort_keys=True, default=repr)


def chapter_dependencies(chapter: str) -> set[str]:
    """``chapter`` and the other chapters its subpackage imports (A.2 and A.6 run their grasps
    in A.1's harness), found by reading its import lines."""
    import re

    from .chapters import CHAPTERS

    names = {c.name for c in CHAPTERS}
    deps, todo = set(), [chapter]
    while todo:
        name = todo.pop()
        if name in deps:
            continue
        deps.add(name)
        for p in (_PACKAGE / name).rglob("*.py"):
            for m in re.finditer(r"^\s*(?:from|import)\s+(?:pacman_lab)?\.*([a-z_]+)", p.read_text(), re.M):
                if m.group(1) in names:
                    todo.append(m.group(1))
    return deps


def source_digest(chapter: str) -> str:
    """sha256 over the package's ``.py`` files (the shared library, this chapter's subpackage and
    the chapters it imports, not the others) and the model assets (not the recorded paper runs)."""
    from .chapters import CHAPTERS

    skip = {c.name for c in CHAPTERS} - chapter_dependencies(chapter)
    h = hashlib.sha256()
    files = [p for p in sorted(_PACKAGE.rglob("*.py"))
             if p.relative_to(_PACKAGE).parts[0] not in skip]
    files += [p for p in sorted(ASSETS.rglob("*"))
              if p.is_file() and p.relative_to(ASSETS).parts[0] != "paper_runs"]
    for p in files:
        h.update(str(p.relative_to(REPO_ROOT)).encode())
        h.update(hashlib.sha256(p.read_bytes()).digest())
    return h.hexdigest()


def _scan_sources() -> list[str]:
    from pacman_lab.objects import database

    labels = [label for label, root in database._roots() if root.is_dir()]
    if database.user_cache_root().is_dir():
        labels.append("user cache")
    return labels


def _library_versions() -> str:
    from .report import provenance_libraries

    return json.dumps(provenance_libraries(), sort_keys=True)


def run_key(chapter: str, params: Any) -> str:
    """The cache key of ``run(params)`` for ``chapter`` (see the module docstring)."""
    h = hashlib.sha256()
    for part in (chapter, _params_blob(params), source_digest(chapter), _library_versions(),
                 json.dumps(_scan_sources())):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()[:20]


def cache_path(out: Path, chapter: str, params: Any) -> Path:
    return Path(out) / CACHE_DIR / f"{run_key(chapter, params)}.pkl"


def cached_run(chapter: str) -> Callable:
    """Decorate a chapter's ``run(params, out=None, progress=True)`` with the cache.

    Nothing is cached when ``out`` is None. A cache file that cannot be read is reported and
    recomputed; a result that cannot be pickled is reported and simply not cached.
    The returned ``Results`` carries ``run_cache`` (where it came from, when it was computed
    and how long that took), which the report's provenance shows.
    """
    def deco(fn: Callable) -> Callable:
        @functools.wraps(fn)
        def wrapper(params, out: Path | None = None, progress: bool = True):
            if out is None:
                return fn(params, out=out, progress=progress)
            path = cache_path(out, chapter, params)
            meta_path = path.with_suffix(".json")
            if reuse_enabled() and path.is_file():
                try:
                    with open(path, "rb") as f:
                        results = pickle.load(f)
                    meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
                except Exception as e:  # noqa: BLE001 - any unreadable cache means recompute
                    warnings.warn(f"unreadable run cache {path} ({type(e).__name__}: {e}); recomputing",
                                  stacklevel=2)
                else:
                    # relative to the chapter's output folder (where its report lives): reports
                    # and the book must not carry machine paths
                    rel = path.relative_to(Path(out)).as_posix()
                    meta = {**meta, "reused_from": rel}
                    _attach(results, meta)
                    if progress:
                        print(f"[{chapter}] reusing the run computed {meta.get('computed', '?')} in "
                              f"{meta.get('duration_s', float('nan')):.0f} s ({rel} in the results folder); "
                              f"{REUSE_VAR}=0 recomputes", flush=True)
                    return results
            t0 = time.perf_counter()
            results = fn(params, out=out, progress=progress)
            meta = {"key": path.stem, "chapter": chapter,
                    "computed": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
                    "duration_s": round(time.perf_counter() - t0, 2)}
            try:
                blob = pickle.dumps(results, protocol=pickle.HIGHEST_PROTOCOL)
            except Exception as e:  # noqa: BLE001
                warnings.warn(f"[{chapter}] results not cached: {type(e).__name__}: {e}", stacklevel=2)
            else:
                path.parent.mkdir(parents=True, exist_ok=True)
                tmp = path.with_suffix(f".tmp{os.getpid()}")
                tmp.write_bytes(blob)
                os.replace(tmp, path)
                meta_path.write_text(json.dumps(meta, indent=1))
            _attach(results, {**meta, "reused_from": None})
            return results
        return wrapper
    return deco


def _attach(results: Any, meta: dict) -> None:
    try:
        object.__setattr__(results, "run_cache", meta)
    except (AttributeError, TypeError):
        pass
