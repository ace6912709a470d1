"""The batch runner's Dask distributed backend (``sim.batch`` chooses it; see ``book/campaigns.md``).

Same semantics as the local pool: the client (this process) writes one append-only record per
finished trial, so a killed client resumes without losing or repeating a trial; a trial that
raises or blows up is recorded ``failed`` by the worker (``batch._execute``); a worker that dies
has its trials re-run by the scheduler, and a trial the scheduler gives up on (``KilledWorker``:
every worker it ran on died) is re-run alone, then recorded failed if it kills a worker alone.

How workers start. SAPIEN/PhysX is not fork-safe. A Dask worker process is started by its nanny
with the ``distributed.worker.multiprocessing-method`` context, ``spawn`` by default; the
clusters made here set it explicitly, and :func:`worker_start_method` reports the command line a
worker was started with (``spawn_main`` for a spawned one), which the tests check.

How object assets travel. Workers may have no shared filesystem (a SLURM cluster's nodes): the
client collects the files the trials' ``object``/``objects`` inputs need (the scan, by its
MANIFEST sha256, and its cached convex decompositions), ships their bytes keyed by sha256 in a
worker plugin (installed on every worker, including the ones that start later or replace a dead
one), and each worker checks every file's sha256 before it writes it into its own cache
(``core.paths.cache_dir()`` of the worker), where the object loader looks for it.
"""
from __future__ import annotations

import hashlib
import os
import sys
import uuid
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import Any

from pacman_lab.core.report import to_jsonable


class ClusterError(RuntimeError):
    """The Dask backend cannot be used (dask not installed, scheduler unreachable)."""

__all__ = ["ClusterError", "AssetError", "AssetFile", "connect", "local_cluster", "trial_assets", "install_assets",
           "run_trials", "map_on_cluster", "worker_start_method", "ship_assets", "close_clients", "AssetPlugin",
           "INSTALL_HINT", "QUIET_CONFIG"]

INSTALL_HINT = "pip install 'pacman-lab[cluster]' (or: pip install 'dask[distributed]')"

#: Keys of a trial's inputs that name objects whose files the workers need.
OBJECT_KEYS = ("object", "objects")


class AssetError(ValueError):
    """An asset file received by a worker does not have the sha256 it was shipped under."""


@dataclass(frozen=True)
class AssetFile:
    """A file a trial needs, at ``relpath`` under the worker's cache dir, with its content."""

    relpath: str  # POSIX, relative to core.paths.cache_dir()
    sha256: str
    data: bytes


def _require_distributed():
    try:
        import distributed
    except ImportError:
        raise ClusterError(f"the Dask backend needs dask[distributed]: {INSTALL_HINT}") from None
    return distributed


_CLIENTS: dict[str, Any] = {}

#: Seconds to wait for a scheduler before :func:`connect` gives up.
CONNECT_TIMEOUT = 10.0


def connect(scheduler: Any, timeout: float | None = None):
    """A ``distributed.Client`` for ``scheduler`` (an address, a cluster or a client), reused
    while it stays connected. Raises :class:`ClusterError` naming the address when it is unreachable."""
    distributed = _require_distributed()
    if isinstance(scheduler, distributed.Client):
        return scheduler
    address = getattr(scheduler, "scheduler_address", None) or str(scheduler)
    timeout = CONNECT_TIMEOUT if timeout is None else timeout
    client = _CLIENTS.get(address)
    if client is not None and client.status == "running":
        return client
    _probe(address, timeout)
    try:
        client = distributed.Client(address, timeout=timeout, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ClusterError(f"cannot reach the Dask scheduler at {address} within {timeout:g} s: "
                           f"{type(exc).__name__}: {exc}") from None
    _CLIENTS[address] = client
    return client


def _probe(address: str, timeout: float) -> None:
    """Fail fast, before a ``Client`` exists: a Client that failed to connect still spends 20 s
    closing itself when it is garbage-collected."""
    import socket

    from distributed.comm import parse_address, parse_host_port

    try:
        scheme, loc = parse_address(address)
        host, port = parse_host_port(loc)
    except ValueError as exc:
        raise ClusterError(f"not a Dask scheduler address: {address!r} ({exc}); give e.g. tcp://127.0.0.1:8786") from None
    if scheme not in ("tcp", "tls"):
        return  # other transports: Client reports
    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError as exc:
        raise ClusterError(f"cannot reach the Dask scheduler at {address}: {type(exc).__name__}: {exc}") from None


def close_clients(*clients) -> None:
    """Close ``clients`` (default: every client :func:`connect` opened) and forget them."""
    clients = clients or tuple(_CLIENTS.values())
    for address, client in list(_CLIENTS.items()):
        if any(client is c for c in clients):
            del _CLIENTS[address]
    for client in clients:
        client.close()


#: Dask settings of :func:`local_cluster` (and ``book/campaigns.md``'s workers). The defaults wake
#: every server's event loop 50 times a second (tick), poll the workers' memory 10 times a second
#: and sample the trial's thread every 10 ms (profiler, for the dashboard): on 1 s CPU-bound tasks
#: ~15 % of the work in extra CPU, ~4 % with these (measured on 2 worker processes).
QUIET_CONFIG = {"distributed.worker.profile.enabled": False, "distributed.admin.tick.interval": "1s",
                "distributed.worker.memory.monitor-interval": "1s",
                "distributed.admin.system-monitor.interval": "2s"}


def local_cluster(n_workers: int = 2, **kwargs):
    """A ``distributed.LocalCluster`` on loopback: ``n_workers`` spawned processes of one thread
    each (one trial per core, as with the local pool), no dashboard, :data:`QUIET_CONFIG`.
    ``kwargs`` go to LocalCluster (e.g. ``env`` for the workers' environment)."""
    _require_distributed()
    import dask
    from distributed import LocalCluster

    opts = dict(n_workers=n_workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                dashboard_address=None, silence_logs=40)
    opts.update(kwargs)
    # spawn explicitly, not inherited: a forked worker would crash in SAPIEN
    with dask.config.set({"distributed.worker.multiprocessing-method": "spawn", **QUIET_CONFIG}):
        return LocalCluster(**opts)


def worker_start_method() -> dict:
    """How this process was started (run on a worker): its pid, the configured multiprocessing
    method and whether its command line is a ``spawn`` child's."""
    import dask

    try:
        cmdline = Path(f"/proc/{os.getpid()}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except OSError:  # not Linux: argv of a spawned child is python -c "... spawn_main(...)"
        cmdline = " ".join(sys.orig_argv)
    return {"pid": os.getpid(), "method": dask.config.get("distributed.worker.multiprocessing-method"),
            "spawned": "spawn_main" in cmdline and "forkserver" not in cmdline}


# --- assets -------------------------------------------------------------------------------------------------


def _object_names(x: Any, out: set[str]) -> None:
    if isinstance(x, dict):
        for k, v in x.items():
            if k in OBJECT_KEYS:
                for name in ([v] if isinstance(v, str) else v if isinstance(v, (list, tuple)) else []):
                    if isinstance(name, str):
                        out.add(name)
            else:
                _object_names(v, out)
    elif isinstance(x, (list, tuple)):
        for v in x:
            _object_names(v, out)


def trial_assets(inputs: Iterable[Any]) -> list[AssetFile]:
    """The files the workers need for trials naming objects (``object``/``objects`` entries, at
    any depth): each scan found here (sha256 from the database MANIFEST) and every cached convex
    decomposition of it. Procedural objects and scans not found here need no file."""
    from pacman_lab.objects import catalog, database as db, decomposition as dec

    names: set[str] = set()
    for i in inputs:
        _object_names(i, names)
    files: dict[str, AssetFile] = {}
    for name in sorted(names):
        asset = catalog.OBJECTS.get(name)
        entry = db.MANIFEST.get(asset.scan) if asset is not None and asset.scan else db.MANIFEST.get(name)
        if entry is None:
            continue
        found = db.find_scan(entry)  # sha256-checked against the MANIFEST
        if found is None:
            continue
        rel = str(PurePosixPath("objects", db.COMMIT, entry.path))
        files[rel] = AssetFile(rel, entry.sha256, found[0].read_bytes())
        prefix = dec.scan_key(entry.sha256, 1e-3)[:24]  # the catalog loads scans in millimetres
        for d in dec._dirs():
            for p in sorted(d.glob(f"{prefix}-*.npz")):
                rel = f"decomp/{p.name}"
                if rel not in files:  # the first directory wins, as in decomposition.cache_file
                    data = p.read_bytes()
                    files[rel] = AssetFile(rel, hashlib.sha256(data).hexdigest(), data)
    return list(files.values())


def install_assets(files: Iterable[AssetFile], root: Path | None = None) -> list[str]:
    """Write ``files`` under ``root`` (default: this process's ``core.paths.cache_dir()``) after
    checking each one's sha256; a file already there with that hash is kept. Returns the paths
    written. Raises :class:`AssetError` for bytes that do not match their hash (nothing written)."""
    from pacman_lab.core import paths
    from pacman_lab.objects.database import sha256_file

    root = Path(root) if root is not None else paths.cache_dir()
    written = []
    for f in files:
        rel = PurePosixPath(f.relpath)
        if rel.is_absolute() or ".." in rel.parts:
            raise AssetError(f"asset {f.relpath}: not a path inside the cache")
        dest = root.joinpath(*rel.parts)
        if dest.is_file() and sha256_file(dest) == f.sha256:
            continue
        got = hashlib.sha256(f.data).hexdigest()
        if got != f.sha256:
            raise AssetError(f"asset {f.relpath}: the bytes received have sha256 {got}, expected {f.sha256}; "
                             "not installed")
        dest.parent.mkdir(parents=True, exist_ok=True)
        tmp = dest.with_name(dest.name + f".part{os.getpid()}")
        tmp.write_bytes(f.data)
        os.replace(tmp, dest)  # atomic: a concurrent reader sees the old file or the whole new one
        written.append(str(dest))
    return written


try:  # the plugin must subclass WorkerPlugin; without distributed, connect() says what to install
    from distributed import WorkerPlugin as _WorkerPlugin
except ImportError:  # pragma: no cover - dask is in the test extra
    _WorkerPlugin = object


class AssetPlugin(_WorkerPlugin):
    """Installs the shipped files on each worker when it starts (and on every later one)."""

    def __init__(self, files: list[AssetFile]):
        self.files = files

    def setup(self, worker) -> None:
        install_assets(self.files)


_SHIPPED: set[tuple[str, str]] = set()


def ship_assets(client, inputs: Iterable[Any]) -> list[AssetFile]:
    """Register the files the trials need as a worker plugin (once per client and file set)."""
    files = trial_assets(inputs)
    if not files:
        return files
    digest = hashlib.sha256("".join(sorted(f.relpath + f.sha256 for f in files)).encode()).hexdigest()[:16]
    if (client.id, digest) not in _SHIPPED:
        client.register_plugin(AssetPlugin(files), name=f"pacman-lab-assets-{digest}")
        _SHIPPED.add((client.id, digest))
    return files


# --- running ------------------------------------------------------------------------------------------------


def _died(k: str, i: dict, reason: str) -> dict:
    return {"key": k, "inputs": to_jsonable(i, nonfinite="keep"), "outcome": None, "metrics": {}, "status": "failed",
            "reason": reason, "duration": float("nan")}


def run_trials(client, execute: Callable, trial_fn: Callable, todo: list[tuple[str, dict]], max_abs: float,
               finish: Callable[[dict], None]) -> None:
    """Run ``execute(trial_fn, key, inputs, max_abs)`` for every ``(key, inputs)`` of ``todo`` on
    the cluster and pass each record to ``finish`` (in this process) as it arrives."""
    from concurrent.futures import CancelledError

    from distributed import KilledWorker, as_completed

    ship_assets(client, [i for _, i in todo])
    tag = uuid.uuid4().hex[:8]  # fresh task keys: a killed client's stale tasks are never taken for ours
    futs: dict = {}
    solo: list[tuple[str, dict]] = []

    def record(fut, k: str, i: dict, alone: bool) -> None:
        try:
            finish(fut.result())
        except KilledWorker:  # its neighbours on a dying worker are blamed too: re-run it alone first
            if alone:
                finish(_died(k, i, "worker process died (crash or kill) while running this trial alone"))
            else:
                solo.append((k, i))
        except CancelledError as exc:  # not the trial's doing: leave it unrecorded, to rerun on resume
            raise ClusterError(f"the Dask scheduler dropped trial {k} ({type(exc).__name__}: {exc}); the trials "
                               "finished so far are recorded: rerun the same command to resume") from None
        except Exception as exc:  # e.g. unpicklable inputs or result
            finish(_died(k, i, f"{type(exc).__name__}: {exc}"))

    try:
        for k, i in todo:
            futs[client.submit(execute, trial_fn, k, i, max_abs, key=f"trial-{tag}-{k}", pure=False)] = (k, i)
        for fut in as_completed(list(futs), loop=client.loop):
            k, i = futs.pop(fut)
            record(fut, k, i, False)
        for k, i in solo:
            fut = client.submit(execute, trial_fn, k, i, max_abs, key=f"trial-{tag}-{k}-alone", pure=False)
            futs[fut] = (k, i)
            record(fut, k, i, True)
            futs.pop(fut)
    finally:
        if futs:  # Ctrl-C or an error in finish: the rest is not waited for (it reruns on resume)
            client.cancel(list(futs))


def map_on_cluster(client, fn: Callable, items: list) -> Iterator:
    """``fn(item)`` for every item on the cluster, results in order (a generator); an exception
    of ``fn`` is raised here, as by ``batch.map_in_processes``."""
    ship_assets(client, items)
    futs = client.map(fn, items, pure=False, key=[f"map-{uuid.uuid4().hex[:8]}-{n}" for n in range(len(items))])
    try:
        for fut in futs:
            yield fut.result()
    finally:
        client.cancel(futs)
