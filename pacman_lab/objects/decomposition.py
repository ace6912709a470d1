"""Convex decomposition (coacd) cached on disk, keyed by mesh hash and parameters.

coacd 1.0 costs 50-140 s per scan on a 2-core machine at its defaults, and the part count sets the
simulation speed, so decompositions are computed once and looked up in:

1. ``assets/objects/decomp/<key>.npz`` (small, committed: the scans the chapters use),
2. ``<cache>/decomp/<key>.npz`` with ``<cache>`` = ``pacman_lab.core.paths.cache_dir()``
   (``$PACMAN_LAB_CACHE`` or ``~/.cache/pacman-lab``), written after a computation.

``key = <mesh key>[:24]-<sha256 of the canonical parameter JSON>[:12]``. The mesh key names the
geometry actually decomposed. For a scan it is :func:`scan_key`: the file's sha256 plus every load
setting that changes the vertices (the scale to metres), stable across machines unlike a hash of
transformed floats; for any other mesh, the sha256 of its float64 vertices and int64 faces. Parts
are stored in the coordinates of the mesh that was decomposed; callers transform them.

A cache hit is checked against the mesh it is served for: the parts' bounding box must agree with
the mesh's within :data:`BBOX_TOLERANCE`. An entry that does not (a stale or mislabelled file) is
passed over with a :class:`DecompositionCacheWarning` naming it, and the parts are recomputed.

Chosen settings (:data:`DEFAULT_PARAMS`: coacd defaults except ``threshold=0.1``), measured with
``benchmarks/bench_objects.py`` (``benchmarks/results/objects.json``). Distances in mm between the
scan surface S and the boundary of the union of the parts P (S->P: mean / p95 / max; P->S: p95 /
max, large where parts fill concavities); coacd wall time on a machine loaded ~10x (2 cores):

=======  =========  =====  ===================  ===========  ======
scan     threshold  parts  S->P mean/p95/max    P->S p95/max coacd s
=======  =========  =====  ===================  ===========  ======
cup      0.1        32     1.1 / 3.5 / 5.2      4.2 / 6.1    2431
cup      0.2        12     1.6 / 4.6 / 8.2      6.2 / 11.7   1320
cup      one hull   1      3.7 / 14.5 / 24.6    15.0 / 38.4  0
pot      0.1        12     2.1 / 4.5 / 9.1      9.2 / 12.5   442
plate    0.1        10     2.9 / 6.4 / 9.6      10.3 / 12.5  814
kettle   0.1        49     1.8 / 3.6 / 10.6     9.6 / 13.2   1591
kettle   one hull   1      6.9 / 29.9 / 50.0    27.6 / 38.6  0
=======  =========  =====  ===================  ===========  ======

0.2 nearly triples the cup's part count saving (32 -> 12) but its worst error (8-12 mm) is the
size of the handle's opening, which the A.1/A.2 grasps use; 0.1 keeps every error below ~1 cm
with 10-49 parts (SAPIEN 3.0.3 on 2 cores: 34 parts run a hand closing at ~1,180 steps/s, the defaults'
100-180 parts at ~450). coacd's default 0.05 was not run: 50-140 s per scan unloaded and more parts.
"""
from __future__ import annotations

import hashlib
import json
import os
import time
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

__all__ = ["CoacdParams", "DEFAULT_PARAMS", "mesh_key", "scan_key", "decompose", "cache_file", "hull_parts",
           "DecompositionCacheWarning", "BBOX_TOLERANCE", "bbox_mismatch"]

#: (absolute m, share of the mesh's bounding-box diagonal): a cached decomposition is accepted when
#: every corner of its parts' bounding box is within the larger of the two of the mesh's. coacd's
#: parts of the committed scans stay within 1.3 mm; a wrong scale is off by tens of percent.
BBOX_TOLERANCE = (3e-3, 0.02)


class DecompositionCacheWarning(UserWarning):
    """A cached decomposition did not fit the mesh it was looked up for and was recomputed."""


@dataclass(frozen=True)
class CoacdParams:
    """coacd.run_coacd arguments (names as in coacd 1.0)."""

    threshold: float = 0.1  # concavity threshold (coacd default 0.05)
    max_convex_hull: int = -1  # -1: no limit
    preprocess_mode: str = "auto"
    preprocess_resolution: int = 50
    resolution: int = 2000
    mcts_nodes: int = 20
    mcts_iterations: int = 150
    mcts_max_depth: int = 3
    merge: bool = True
    seed: int = 0

    def key(self) -> str:
        blob = json.dumps(asdict(self), sort_keys=True)
        return hashlib.sha256(blob.encode()).hexdigest()[:12]


#: Settings used by the chapters (see the module docstring).
DEFAULT_PARAMS = CoacdParams()


def mesh_key(vertices: np.ndarray, faces: np.ndarray) -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(faces, dtype=np.int64).tobytes())
    return h.hexdigest()


def scan_key(file_sha256: str, scale: float) -> str:
    """Mesh key of a scan loaded from a file with sha256 ``file_sha256`` at ``scale`` (file units
    to metres): the same file at another scale is other geometry, so it gets another key."""
    blob = json.dumps({"file_sha256": file_sha256, "scale": float(scale)}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()


def bbox_mismatch(parts: list[tuple[np.ndarray, np.ndarray]], vertices: np.ndarray) -> float | None:
    """The largest corner distance (m) between the parts' and the mesh's bounding boxes when it
    exceeds :data:`BBOX_TOLERANCE`, else None."""
    v = np.asarray(vertices, dtype=float)
    pv = np.vstack([np.asarray(p, dtype=float) for p, _ in parts])
    lo, hi = v.min(axis=0), v.max(axis=0)
    err = float(max(np.abs(pv.min(axis=0) - lo).max(), np.abs(pv.max(axis=0) - hi).max()))
    tol = max(BBOX_TOLERANCE[0], BBOX_TOLERANCE[1] * float(np.linalg.norm(hi - lo)))
    return err if err > tol else None


def _dirs() -> list[Path]:
    from pacman_lab.core import paths

    return [paths.ASSETS / "objects" / "decomp", paths.cache_dir() / "decomp"]


def cache_file(key: str, params: CoacdParams) -> Path | None:
    """The first cache file named for ``key`` and ``params`` (committed assets, then user cache)."""
    files = cache_files(key, params)
    return files[0] if files else None


def cache_files(key: str, params: CoacdParams) -> list[Path]:
    name = f"{key[:24]}-{params.key()}.npz"
    return [d / name for d in _dirs() if (d / name).is_file()]


def _save(path: Path, parts: list[tuple[np.ndarray, np.ndarray]], meta: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {}
    for i, (v, f) in enumerate(parts):
        arrays[f"v{i}"] = np.asarray(v, dtype=np.float32)
        arrays[f"f{i}"] = np.asarray(f, dtype=np.int32)
    tmp = path.with_name(path.name + f".part{os.getpid()}.npz")
    np.savez_compressed(tmp, meta=np.array(json.dumps(meta)), **arrays)
    os.replace(tmp, path)


def _load(path: Path) -> tuple[list[tuple[np.ndarray, np.ndarray]], dict]:
    with np.load(path) as z:
        meta = json.loads(str(z["meta"]))
        n = meta["n_parts"]
        parts = [(z[f"v{i}"].astype(float), z[f"f{i}"].astype(np.int64)) for i in range(n)]
    return parts, meta


def hull_parts(parts: list[tuple[np.ndarray, np.ndarray]]) -> list:
    """Parts as closed convex ``trimesh.Trimesh`` (hull of each part's vertices)."""
    import trimesh

    return [trimesh.convex.convex_hull(v) for v, _ in parts]


def decompose(vertices: np.ndarray, faces: np.ndarray, params: CoacdParams = DEFAULT_PARAMS,
              key: str | None = None, write_to: Path | None = None) -> tuple[list, dict]:
    """Convex parts ``[(vertices, faces), ...]`` and metadata, from cache or computed by coacd.

    ``write_to``: directory for a new cache file (default ``<cache>/decomp``).
    """
    from pacman_lab.core import paths

    key = key or mesh_key(vertices, faces)
    rejected = []
    for hit in cache_files(key, params):
        parts, meta = _load(hit)
        err = bbox_mismatch(parts, vertices)
        if err is None:
            meta["cache"] = str(hit.name)
            meta["cached"] = True
            return parts, meta
        rejected.append(hit)
        warnings.warn(f"cached decomposition {hit} does not fit the mesh it was looked up for (bounding boxes "
                      f"differ by {err * 1e3:.1f} mm); recomputing it", DecompositionCacheWarning, stacklevel=2)
    import coacd

    coacd.set_log_level("error")
    t0 = time.perf_counter()
    m = coacd.Mesh(np.asarray(vertices, dtype=float), np.asarray(faces, dtype=int))
    kw = asdict(params)
    res = coacd.run_coacd(m, **kw)
    dt = time.perf_counter() - t0
    parts = [(np.asarray(v, float), np.asarray(f, np.int64)) for v, f in res]
    if not parts:
        raise ValueError(f"coacd returned no parts for mesh {key[:16]}")
    meta = {"n_parts": len(parts), "seconds": dt, "params": asdict(params), "mesh_key": key}
    out_dir = Path(write_to) if write_to is not None else paths.cache_dir() / "decomp"
    path = out_dir / f"{key[:24]}-{params.key()}.npz"
    if path in rejected and path.parent == paths.ASSETS / "objects" / "decomp":
        path = paths.cache_dir() / "decomp" / path.name  # never overwrite a committed asset
    _save(path, parts, meta)
    meta = dict(meta, cache=path.name, cached=False, recomputed_over=[str(p) for p in rejected])
    return parts, meta
