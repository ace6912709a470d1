"""Resumable batch runner: N independent trials over the cores, one JSON line per finished trial.

Every trial's inputs, outcome, metrics and failure reason go to an append-only
cache (JSON lines, each flushed and fsync'ed), so a killed run resumes where it stopped and
skips finished trials; a trial that raises, returns a non-finite number or an exploding value
(|x| > ``max_abs``, e.g. a PhysX blow-up) is recorded ``failed`` with its reason and never stops
the batch; a worker process that dies (segfault) is detected, the trials it may have held are
re-run one at a time, and the one that kills a worker alone is recorded failed.

Processes are started with the ``spawn`` method: SAPIEN/PhysX is not fork-safe. ``trial_fn`` must
therefore be a picklable top-level function ``dict -> dict`` (scripts need a ``__main__`` guard).

Backends. By default the trials run in a local pool of ``workers`` processes (``workers=1``: in this
process). With a Dask scheduler (the ``scheduler`` argument, else :func:`use_backend`, which the CLI's
``--scheduler`` sets, else ``$PACMAN_LAB_SCHEDULER``) they go to that cluster instead, with the same
records and the same resume, failure and dead-worker semantics (``sim.cluster``); chapters call
``run_batch``/``map_in_processes`` the same way for both. ``use_backend(workers=N)`` (the CLI's
``--workers``) sets the local pool size of every call in place of the chapter's.

Record layout (one line of ``cache_path``)::

    {"key": str, "inputs": dict, "outcome": any, "metrics": dict,
     "status": "ok" | "failed", "reason": str | None, "duration": float (s)}

``trial_fn`` returns a dict; its ``"outcome"`` entry (default ``None``) and ``"metrics"`` entry
are stored as such; any other entries are merged into ``metrics``.

A line of the cache that is not such a record (cut off by a kill, garbage, valid JSON lacking a
field) is never used: a :class:`TrialCacheWarning` names the file and the line, says its trial
will be rerun, and ``run_batch`` moves the line to ``<cache>.rejected`` so it is reported once.
"""
from __future__ import annotations

import concurrent.futures as cf
import hashlib
import json
import math
import multiprocessing as mp
import numbers
import os
import time
import traceback
import warnings
from collections import deque
from collections.abc import Callable, Iterable
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from pacman_lab.core.report import to_jsonable

from .cluster import ClusterError

__all__ = ["run_batch", "default_key", "load_records", "check_finite", "map_in_processes", "TrialCacheWarning",
           "RECORD_FIELDS", "use_backend", "scheduler_for", "SCHEDULER_VAR", "ClusterError"]

#: Environment variable naming a Dask scheduler address: trials and maps go to that cluster.
SCHEDULER_VAR = "PACMAN_LAB_SCHEDULER"

# set by use_backend (the CLI); None: the chapter's workers, the environment's scheduler
_BACKEND: dict[str, Any] = {"scheduler": None, "workers": None}

#: Values beyond this magnitude mark a trial as unstable (PhysX blow-ups give ~1e8..1e30).
DEFAULT_MAX_ABS = 1e6

#: Every record has these fields (see the module docstring).
RECORD_FIELDS = ("key", "inputs", "outcome", "metrics", "status", "reason", "duration")


class TrialCacheWarning(UserWarning):
    """A line of a trial cache was skipped (cut off, garbage or incomplete): its trial is rerun."""


@contextmanager
def use_backend(scheduler: Any = None, workers: int | None = None):
    """Within the block, parallel trials and maps go to the Dask ``scheduler`` (an address, a
    cluster or a ``distributed.Client``; None: ``$PACMAN_LAB_SCHEDULER`` or the local pool) and
    local pools have ``workers`` processes (None: what each call asks). Connects at entry (a
    :class:`ClusterError` names an unreachable scheduler) and closes the client it opened at exit."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, numbers.Integral)
                                or workers < 1):
        raise ValueError(f"workers must be an integer >= 1 (1: in this process), got {workers!r}")
    old = dict(_BACKEND)
    owned = None
    if scheduler is not None:
        from . import cluster

        known = list(cluster._CLIENTS.values())
        scheduler = cluster.connect(scheduler)
        if scheduler is not old["scheduler"] and all(scheduler is not c for c in known):
            owned = scheduler  # opened here: closed here; a client the caller holds stays open
    _BACKEND.update(scheduler=scheduler, workers=workers)
    try:
        yield
    finally:
        _BACKEND.update(old)
        if owned is not None:
            from . import cluster

            cluster.close_clients(owned)


def scheduler_for(scheduler: Any = None) -> Any:
    """The Dask scheduler a parallel call uses: ``scheduler`` if given (False: none, the local
    pool), else :func:`use_backend`'s, else ``$PACMAN_LAB_SCHEDULER``, else None (local pool)."""
    if scheduler is False:
        return None
    if scheduler is not None:
        return scheduler
    if _BACKEND["scheduler"] is not None:
        return _BACKEND["scheduler"]
    return os.environ.get(SCHEDULER_VAR) or None


def _jsonable(x: Any) -> Any:
    """Trial inputs and records as JSON values: the package's one sanitiser, with NaN and inf kept
    as numbers so that a blown-up trial still meets :func:`check_finite` and a key hashes its
    inputs unchanged."""
    return to_jsonable(x, nonfinite="keep")


def default_key(inputs: dict) -> str:
    """Key of a trial: ``inputs["key"]`` if present, else a hash of the canonical JSON inputs."""
    if "key" in inputs:
        return str(inputs["key"])
    blob = json.dumps(_jsonable(inputs), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def check_finite(value: Any, max_abs: float = DEFAULT_MAX_ABS, where: str = "result") -> str | None:
    """First non-finite or exploding number in a nested structure, as a reason string, or None."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return None
    if isinstance(value, (int, float)):
        v = float(value)
        if not math.isfinite(v):
            return f"non-finite value {v} at {where}"
        if abs(v) > max_abs:
            return f"exploding value {v:.3g} at {where} (|x| > {max_abs:g})"
        return None
    if isinstance(value, dict):
        for k, v in value.items():
            r = check_finite(v, max_abs, f"{where}.{k}")
            if r:
                return r
        return None
    if isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            r = check_finite(v, max_abs, f"{where}[{i}]")
            if r:
                return r
        return None
    return None


def _execute(trial_fn: Callable[[dict], dict], key: str, inputs: dict, max_abs: float) -> dict:
    """Run one trial and build its record; never raises (runs in the worker)."""
    t0 = time.perf_counter()
    outcome: Any = None
    metrics: dict = {}
    status, reason = "ok", None
    try:
        result = trial_fn(dict(inputs))
        if not isinstance(result, dict):
            raise TypeError(f"trial_fn must return a dict, got {type(result).__name__}")
        result = _jsonable(dict(result))
        outcome = result.pop("outcome", None)
        metrics = result.pop("metrics", {}) or {}
        if not isinstance(metrics, dict):
            raise TypeError(f"'metrics' must be a dict, got {type(metrics).__name__}")
        metrics.update(result)
        bad = check_finite({"outcome": outcome, "metrics": metrics}, max_abs, "result")
        if bad:
            status, reason = "failed", f"unstable: {bad}"
    except Exception as exc:  # a failing trial must never stop the batch
        status = "failed"
        tb = traceback.extract_tb(exc.__traceback__)
        where = f" (at {Path(tb[-1].filename).name}:{tb[-1].lineno})" if tb else ""
        reason = f"{type(exc).__name__}: {exc}{where}"
    return {
        "key": key,
        "inputs": _jsonable(inputs),
        "outcome": outcome,
        "metrics": metrics,
        "status": status,
        "reason": reason,
        "duration": time.perf_counter() - t0,
    }


def _record_problem(rec: Any) -> str | None:
    """Why a parsed line is not a usable record, or None."""
    if not isinstance(rec, dict):
        return f"a JSON {type(rec).__name__}, not a record"
    missing = [f for f in RECORD_FIELDS if f not in rec]
    if missing:
        return f"record lacks {', '.join(missing)}"
    for f, typ in (("key", str), ("inputs", dict), ("metrics", dict)):
        if not isinstance(rec[f], typ):
            return f"record field {f!r} is a {type(rec[f]).__name__}, not a {typ.__name__}"
    if rec["status"] not in ("ok", "failed"):
        return f"record status {rec['status']!r} is neither 'ok' nor 'failed'"
    return None


def _warn_skipped(cache_path: Path, skipped: list[tuple[int, str]], moved_to: Path | None) -> None:
    where = f"; moved to {moved_to}" if moved_to is not None else ""
    for n, why in skipped[:10]:
        warnings.warn(f"trial cache {cache_path}: line {n} skipped ({why}){where}; its trial will be rerun",
                      TrialCacheWarning, stacklevel=3)
    if len(skipped) > 10:
        warnings.warn(f"trial cache {cache_path}: {len(skipped) - 10} more bad lines skipped (lines "
                      f"{', '.join(str(n) for n, _ in skipped[10:20])}{', ...' if len(skipped) > 20 else ''}){where}; "
                      "their trials will be rerun", TrialCacheWarning, stacklevel=3)


def load_records(cache_path: Path, repair: bool = False) -> dict[str, dict]:
    """Finished records by key from a cache file (the last record of a key wins: with
    ``retry_failed`` a re-run supersedes a failed record).

    A line that is not a record (a truncated last line of a killed run, garbage, a record lacking
    a field) is skipped with a :class:`TrialCacheWarning` naming the file and the line. With
    ``repair=True`` the bad lines are moved out of the cache into ``<cache>.rejected`` (kept, not
    lost), so that the next append starts on a fresh line and the warning is given once.
    """
    cache_path = Path(cache_path)
    records: dict[str, dict] = {}
    if not cache_path.exists():
        return records
    if cache_path.is_dir():
        raise IsADirectoryError(f"trial cache {cache_path} is a directory, not a JSON-lines file")
    data = cache_path.read_bytes()
    lines = data.split(b"\n")
    cut_tail = bool(data) and not data.endswith(b"\n")
    skipped: list[tuple[int, str]] = []
    good: list[bytes] = []
    for n, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            rec = json.loads(line.decode("utf-8"))
            why = _record_problem(rec)
        except UnicodeDecodeError as exc:
            rec, why = None, f"not UTF-8 text: {exc.reason} at byte {exc.start}"
        except json.JSONDecodeError as exc:
            rec, why = None, f"not JSON: {exc.msg.removesuffix(' at')} at column {exc.colno}"
        if why is not None and n == len(lines) and cut_tail:
            why = f"cut off, the last write of a killed run: {why}"
        if why is None:
            records[rec["key"]] = rec
            good.append(line)
        else:
            skipped.append((n, why))
    moved_to = None
    if repair and (skipped or cut_tail):
        moved_to = cache_path.with_name(cache_path.name + ".rejected") if skipped else None
        if skipped:
            with open(moved_to, "ab") as f:
                f.write(b"".join(lines[n - 1] + b"\n" for n, _ in skipped))
                f.flush()
                os.fsync(f.fileno())
        # atomic: a kill leaves either the old file or the cleaned one
        tmp = cache_path.with_name(cache_path.name + f".part{os.getpid()}")
        with open(tmp, "wb") as f:
            f.write(b"".join(line + b"\n" for line in good))
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, cache_path)
    if skipped:
        _warn_skipped(cache_path, skipped, moved_to)
    return records


class _Writer:
    """Append-only JSON-lines writer: one line per record, flushed and fsync'ed."""

    def __init__(self, path: Path):
        path.parent.mkdir(parents=True, exist_ok=True)
        self._f = open(path, "a", encoding="utf-8")

    def write(self, rec: dict) -> None:
        self._f.write(json.dumps(rec, sort_keys=True, allow_nan=True) + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self) -> None:
        self._f.close()


def run_batch(
    trial_fn: Callable[[dict], dict],
    inputs: Iterable[dict],
    cache_path: Path,
    workers: int = 2,
    desc: str = "",
    key_fn: Callable[[dict], str] | None = None,
    progress: bool = True,
    *,
    max_abs: float = DEFAULT_MAX_ABS,
    retry_failed: bool = False,
    scheduler: Any = None,
) -> list[dict]:
    """Run ``trial_fn`` on every input not yet in ``cache_path``; return all records in input order.

    Parameters
    ----------
    trial_fn : picklable top-level function ``dict -> dict`` (see the module docstring).
    inputs : one dict per trial (JSON-serialisable).
    cache_path : JSON-lines cache; created if missing, appended to, never rewritten except to move
        bad lines (a truncated last line of a killed run, garbage) out, see :func:`load_records`.
    workers : processes in a spawn-context pool; ``1`` runs in this process (tests, debugging),
        with or without a scheduler; :func:`use_backend` may set another pool size.
    desc : tqdm label.
    key_fn : ``inputs -> str`` identifying a trial (default :func:`default_key`); keys must be unique.
    progress : show a tqdm bar.
    max_abs : magnitude beyond which a returned number marks the trial unstable (failed).
    retry_failed : re-run trials recorded ``failed`` (their new record supersedes the old one).
    scheduler : a Dask scheduler address, cluster or ``distributed.Client`` to run the trials on
        (``workers`` > 1); default :func:`scheduler_for` (``use_backend``, ``$PACMAN_LAB_SCHEDULER``);
        ``False``: the local pool whatever the environment.
    """
    from tqdm.auto import tqdm

    if not callable(trial_fn):
        raise TypeError(f"run_batch: trial_fn must be a function dict -> dict, got {type(trial_fn).__name__}")
    if isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or workers < 1:
        raise ValueError(f"run_batch: workers must be an integer >= 1 (1: in this process), got {workers!r}")
    if not (isinstance(max_abs, (int, float)) and max_abs > 0):
        raise ValueError(f"run_batch: max_abs must be a positive number, got {max_abs!r}")
    scheduler = scheduler_for(scheduler)
    if scheduler is None and _BACKEND["workers"] is not None:
        workers = _BACKEND["workers"]
    inputs = list(inputs)
    for n, i in enumerate(inputs):
        if not isinstance(i, dict):
            raise TypeError(f"run_batch: input {n} is a {type(i).__name__}, not a dict: {i!r:.80}")
    inputs = [dict(i) for i in inputs]
    key_fn = key_fn or default_key
    keys = [str(key_fn(i)) for i in inputs]
    seen: set[str] = set()
    dups = sorted({k for k in keys if k in seen or seen.add(k)})
    if dups:
        raise ValueError(f"run_batch: duplicate trial keys {dups[:5]} (give key_fn or a 'key' entry)")
    cache_path = Path(cache_path)
    done = load_records(cache_path, repair=True)
    if retry_failed:
        done = {k: r for k, r in done.items() if r.get("status") == "ok"}
    todo = [(k, i) for k, i in zip(keys, inputs) if k not in done]
    results: dict[str, dict] = {k: done[k] for k in keys if k in done}
    writer = _Writer(cache_path)
    bar = tqdm(total=len(keys), initial=len(keys) - len(todo), desc=desc or "trials",
               disable=not progress, leave=True)

    def finish(rec: dict) -> None:
        writer.write(rec)
        results[rec["key"]] = rec
        bar.update(1)
        if rec["status"] != "ok":
            bar.set_postfix_str(f"failed {sum(r['status'] != 'ok' for r in results.values())}")

    try:
        if workers <= 1:
            for k, i in todo:
                finish(_execute(trial_fn, k, i, max_abs))
        elif todo and scheduler is not None:
            from . import cluster

            cluster.run_trials(cluster.connect(scheduler), _execute, trial_fn, todo, max_abs, finish)
        elif todo:
            _run_pool(trial_fn, todo, workers, max_abs, finish)
    finally:
        bar.close()
        writer.close()
    return [results[k] for k in keys]


def _run_pool(trial_fn, todo, workers, max_abs, finish) -> None:
    """Keep at most ``workers`` trials in flight; survive dying workers.

    Bounded submission keeps the set of suspects small when a worker dies (the pool then breaks
    and every in-flight future fails); suspects are re-run alone, so a trial that kills a
    worker on its own is identified and recorded failed, and innocent neighbours are re-run.
    """
    ctx = mp.get_context("spawn")
    queue = deque(todo)
    solo: deque = deque()
    while queue or solo:
        pool = cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
        inflight: dict[cf.Future, tuple[str, dict, bool]] = {}
        broken = False
        try:
            while (queue or solo or inflight) and not broken:
                # solo suspects run with nothing else in flight
                while not broken and (queue or solo) and len(inflight) < workers:
                    alone = bool(solo)
                    if alone and inflight:
                        break
                    k, i = (solo if alone else queue).popleft()
                    try:
                        inflight[pool.submit(_execute, trial_fn, k, i, max_abs)] = (k, i, alone)
                    except cf.process.BrokenProcessPool:  # a worker died since the last wait
                        (solo if alone else queue).appendleft((k, i))
                        broken = True
                    if alone:
                        break
                if not inflight:
                    continue
                finished, _ = cf.wait(list(inflight), return_when=cf.FIRST_COMPLETED)
                for fut in finished:
                    k, i, alone = inflight.pop(fut)
                    try:
                        finish(fut.result())
                    except cf.process.BrokenProcessPool:
                        broken = True
                        if alone:
                            finish({"key": k, "inputs": _jsonable(i), "outcome": None, "metrics": {},
                                    "status": "failed",
                                    "reason": "worker process died (crash or kill) while running this trial alone",
                                    "duration": float("nan")})
                        else:
                            solo.append((k, i))
                    except Exception as exc:  # e.g. unpicklable inputs or result
                        finish({"key": k, "inputs": _jsonable(i), "outcome": None, "metrics": {},
                                "status": "failed", "reason": f"{type(exc).__name__}: {exc}",
                                "duration": float("nan")})
            if broken:
                for fut, (k, i, _alone) in inflight.items():
                    solo.append((k, i))
        except KeyboardInterrupt:
            # Ctrl-C: stop now rather than wait for the trials in flight (unrecorded, they rerun on
            # resume); the executor has no public way to stop its workers
            procs = list((getattr(pool, "_processes", None) or {}).values())
            for proc in procs:
                proc.terminate()
            for proc in procs:
                proc.join(timeout=10)
            broken = True
            raise
        finally:
            pool.shutdown(wait=not broken, cancel_futures=True)


def map_in_processes(fn: Callable, items: Iterable, workers: int, scheduler: Any = None):
    """``fn(item)`` for every item, in order, in up to ``workers`` spawned processes (one
    process: in this one), or on the Dask cluster of :func:`scheduler_for` (``scheduler``, as for
    ``run_batch``) when ``workers`` > 1. A generator: results come as soon as they are next in order.

    For independent jobs whose results are objects rather than trial records, with no cache
    (``run_batch`` is the resumable, fault-isolating runner for trials); ``fn`` must be a
    picklable top-level function, as for ``run_batch``."""
    items = list(items)
    scheduler = scheduler_for(scheduler)
    if scheduler is None and _BACKEND["workers"] is not None:
        workers = _BACKEND["workers"]
    workers = min(max(1, int(workers)), len(items)) if items else 1
    if workers == 1:
        yield from map(fn, items)
        return
    if scheduler is not None:
        from . import cluster

        yield from cluster.map_on_cluster(cluster.connect(scheduler), fn, items)
        return
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn")) as pool:
        try:
            yield from pool.map(fn, items)
        except BaseException:
            pool.shutdown(cancel_futures=True)
            raise
