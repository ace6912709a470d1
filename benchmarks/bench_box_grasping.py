"""MVBB decomposition time against the number of points (annex A.2, Algorithm 1).

Run: ``nice -n 10 python benchmarks/bench_box_grasping.py [--repeats 3] [--objects kettle,cup]``.
Clouds of 10^3 .. 10^5 area-uniform samples of each object's mesh are decomposed with the
paper's PCA ``FindBoundingBox`` (t = 0.9, the chapter's other settings) and, up to 10^4
points, with the true minimum-volume box (trimesh). Reported per size: best-of-``repeats``
wall time, number of boxes, and the time ratio to the smallest size; the log-log slope of time
against N says how the cost scales (one pass over the points per node and face: ~N log N).
Results go to ``benchmarks/results/box_grasping.json``.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pacman_lab.box_grasping import mvbb  # noqa: E402
from pacman_lab.box_grasping.chapter import Params  # noqa: E402
from pacman_lab.geometry.pointclouds import sample_surface  # noqa: E402

SIZES = (1_000, 3_000, 10_000, 30_000, 100_000)


def bench(obj: str, sizes, repeats: int, minimum_up_to: int) -> dict:
    from pacman_lab.objects import StandInWarning, load_object

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StandInWarning)
        mesh = load_object(obj).mesh
    p = Params.paper()
    rows = []
    for n in sizes:
        pts, _ = sample_surface(mesh, n, seed=0)
        mp = max(4, int(round(p.min_points_fraction * n)))
        row = {"n_points": n}
        for method in ("pca", "minimum"):
            if method == "minimum" and n > minimum_up_to:
                continue
            best, tree = np.inf, None
            for _ in range(repeats):
                t0 = time.perf_counter()
                tree = mvbb.decompose(pts, p.t, method=method, n_grid=p.n_grid, min_points=mp,
                                      criterion=p.split_criterion)
                best = min(best, time.perf_counter() - t0)
            row[method] = {"seconds": best, "boxes": len(tree.leaves()), "nodes": len(tree.nodes())}
        rows.append(row)
        print(obj, row, flush=True)
    t = np.array([r["pca"]["seconds"] for r in rows])
    ns = np.array([r["n_points"] for r in rows], float)
    slope = float(np.polyfit(np.log(ns), np.log(t), 1)[0]) if len(rows) > 1 else None
    for r in rows:
        r["pca"]["ratio_to_smallest"] = r["pca"]["seconds"] / t[0]
    return {"rows": rows, "pca_loglog_slope": slope}


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", default="kettle,cup")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--minimum-up-to", type=int, default=10_000)
    args = ap.parse_args(argv)
    out = {"t": Params.paper().t, "method_note": "pca = the paper's FindBoundingBox; minimum = trimesh oriented_bounds",
           "objects": {o: bench(o, SIZES, args.repeats, args.minimum_up_to) for o in args.objects.split(",")}}
    path = ROOT / "benchmarks" / "results" / "box_grasping.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    print("wrote", path.relative_to(ROOT))
    return out


if __name__ == "__main__":
    main()
