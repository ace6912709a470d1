"""Choose coacd settings: shape error vs part count and time on the chapter scans.

Run: ``nice -n 10 python benchmarks/bench_objects.py [--objects cup,pot,kettle,plate]
[--thresholds 0.1,0.2] [--export]``. Results go to ``benchmarks/results/objects.json``;
``--export`` copies the decompositions made with ``DEFAULT_PARAMS`` into
``assets/objects/decomp`` (committed, so tests and chapters never run coacd).

Shape error of a decomposition (parts P, scan surface S, both in the object frame):

* ``scan_to_parts`` : distance from 20k area-uniform samples of S to the boundary of the union
  of the parts (signed distance of a convex part = max over its face planes; of the union = min
  over parts): mean, 95th percentile and max (the one-sided Hausdorff distance), mm.
* ``parts_to_scan`` : distance from samples on the union's boundary (part-surface samples not
  inside another part) to S (nearest of 200k samples of S): mean, p95, max, mm. Large values
  mean the parts fill in concavities (a mug's inside, the hole of a handle).
* ``volume_ratio`` : voxel volume of the union of the parts / voxel-fill volume of the scan.
* ``sim_steps_per_s`` : SAPIEN PhysX CPU, the object as a dynamic actor resting on the ground,
  dt = 1/500, 500 steps (how the part count sets the simulation speed).
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pacman_lab.core import paths  # noqa: E402
from pacman_lab.objects import load_object  # noqa: E402
from pacman_lab.objects.decomposition import DEFAULT_PARAMS, cache_file, decompose, hull_parts  # noqa: E402


def union_signed_distance(points: np.ndarray, hulls: list) -> np.ndarray:
    """Signed distance (approximate outside: max plane distance) to a union of convex meshes."""
    sd = np.full(len(points), np.inf)
    for h in hulls:
        n = h.face_normals
        d = -(n * h.triangles[:, 0]).sum(axis=1)
        sd = np.minimum(sd, (points @ n.T + d).max(axis=1))
    return sd


def shape_error(obj, hulls: list, seed: int = 0) -> dict:
    from scipy.spatial import cKDTree

    import trimesh

    rng = np.random.default_rng(seed)
    s_pts, _ = trimesh.sample.sample_surface(obj.mesh, 20000, seed=int(rng.integers(1 << 31)))
    a = np.abs(union_signed_distance(s_pts, hulls)) * 1e3
    # boundary samples of the union: samples of each part not strictly inside another
    bpts = []
    for i, h in enumerate(hulls):
        p, _ = trimesh.sample.sample_surface(h, max(50, int(40000 * h.area / sum(x.area for x in hulls))),
                                             seed=int(rng.integers(1 << 31)))
        others = [g for j, g in enumerate(hulls) if j != i]
        if others:
            p = p[union_signed_distance(p, others) > -1e-4]
        bpts.append(p)
    bpts = np.concatenate(bpts)
    dense, _ = trimesh.sample.sample_surface(obj.mesh, 200000, seed=int(rng.integers(1 << 31)))
    b = cKDTree(dense).query(bpts)[0] * 1e3
    from pacman_lab.objects.mass import voxel_volume

    union = trimesh.util.concatenate(hulls)
    stats = lambda x: {"mean": float(x.mean()), "p95": float(np.percentile(x, 95)), "max": float(x.max())}  # noqa: E731
    return {
        "scan_to_parts_mm": stats(a),
        "parts_to_scan_mm": stats(b),
        "volume_ratio": voxel_volume(union, 0.002) / obj.volume,
    }


def sim_speed(obj, hulls: list, steps: int = 500) -> float:
    import sapien

    from pacman_lab.objects.sapien_actor import build_object_actor

    scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
    scene.set_timestep(1 / 500)
    scene.add_ground(0.0, render=False)
    T = np.eye(4)
    T[2, 3] = 0.001
    build_object_actor(scene, obj, T, friction=0.8, parts=hulls)
    t0 = time.perf_counter()
    for _ in range(steps):
        scene.step()
    return steps / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--objects", default="cup,pot,kettle,plate")
    ap.add_argument("--thresholds", default="0.1,0.2", help='comma list; "hull" = one convex hull (baseline)')
    ap.add_argument("--export", action="store_true")
    ap.add_argument("--no-sim", action="store_true")
    ap.add_argument("--merge-log", action="append", default=[],
                    help="JSON lines printed by earlier (parallel) runs to merge into the results")
    args = ap.parse_args()
    out = ROOT / "benchmarks" / "results" / "objects.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    results = json.loads(out.read_text()) if out.exists() else {"runs": []}
    for log in args.merge_log:
        for line in Path(log).read_text().splitlines():
            if line.startswith("{"):
                r = json.loads(line)
                results["runs"] = [x for x in results["runs"] if (x["object"], x["params"]) != (r["object"], r["params"])]
                results["runs"].append(r)
    for name in args.objects.split(","):
        obj = load_object(name, source="scan")
        for thr in args.thresholds.split(","):
            if thr == "hull":  # baseline: one convex hull of the whole scan
                params = {"threshold": "hull"}
                hulls = [obj.mesh.convex_hull]
                meta = {"n_parts": 1, "seconds": 0.0}
            else:
                params = replace(DEFAULT_PARAMS, threshold=float(thr))
                m = obj._scan_mesh_m
                parts, meta = decompose(m.vertices, m.faces, params, key=obj.decomposition_key)
                hulls = hull_parts(parts)
                for h in hulls:
                    h.apply_transform(obj.scan_to_object)
                params = asdict(params)
            prev = next((r for r in results["runs"] if (r["object"], r["params"]) == (name, params)), None)
            if prev is not None and "scan_to_parts_mm" in prev and prev["n_parts"] == meta["n_parts"]:
                rec = prev  # measured before on this decomposition: only add what is missing
            else:
                rec = {"object": name, "params": params, "n_parts": meta["n_parts"],
                       "coacd_seconds": meta["seconds"], **shape_error(obj, hulls)}
            if not args.no_sim and "sim_steps_per_s" not in rec:
                rec["sim_steps_per_s"] = sim_speed(obj, hulls)
            print(json.dumps(rec), flush=True)
            results["runs"] = [r for r in results["runs"] if (r["object"], r["params"]) != (name, params)]
            results["runs"].append(rec)
            out.write_text(json.dumps(results, indent=1))
        if args.export:
            src = cache_file(obj.decomposition_key, DEFAULT_PARAMS)
            dst = paths.ASSETS / "objects" / "decomp"
            dst.mkdir(parents=True, exist_ok=True)
            if src is not None and src.parent != dst:
                shutil.copy(src, dst / src.name)
    results["chosen"] = asdict(DEFAULT_PARAMS)
    out.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
