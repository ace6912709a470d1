"""Grasp-generation time of annex A.3 at Table 1's settings, against the paper's timings.

The paper (Sec. 5.2) reports, on an Intel Core i7 with 4 cores at 2.6 GHz (C++): grasp
generation 23 s (1 view: 5,000 kernels, 50,000 initial candidates, 500 SA steps, selection at
steps 1 and 50 keeping 10 %) and 12 s (7 views: 2,000 kernels, 2,500 candidates, 500 steps, no
selection); query densities 0.7 s and 0.23 s. This script runs
``pacman_lab.oneshot_grasping.inference.generate`` with exactly those settings, five grasp
types (as in the paper) learned from procedural demonstrations (``models.close_fingers`` on a
cylinder and a box: wrap, pinch and power grasps), on a test cloud of another object (a wider,
taller cylinder standing on a table). It reports per condition the wall and CPU seconds of the
query densities and of the whole generation, and their ratios to the paper's numbers (ratio < 1:
faster than the paper). CPU seconds are the honest measure on a shared machine; wall seconds
include the other jobs.

Run: ``OMP_NUM_THREADS=1 nice -n 10 .venv/bin/python benchmarks/bench_oneshot_grasping.py
[--conditions 1view,7views] [--seed 0]``. Writes ``benchmarks/results/oneshot_grasping.json``.
"""
from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

#: Sec. 5.2 of the annex: mean seconds on an Intel Core i7 4-core 2.6 GHz (C++)
PAPER = {"1view": {"generation_s": 23.0, "query_density_s": 0.7},
         "7views": {"generation_s": 12.0, "query_density_s": 0.23}}


def _cloud(kind: str, n: int, seed: int):
    import trimesh

    if kind == "cylinder":
        m = trimesh.creation.cylinder(radius=0.035, height=0.16, sections=128)
    elif kind == "box":
        m = trimesh.creation.box(extents=(0.06, 0.07, 0.14))
    elif kind == "test":
        m = trimesh.creation.cylinder(radius=0.045, height=0.20, sections=128)
    else:
        raise ValueError(kind)
    pts, fi = trimesh.sample.sample_surface(m, n, seed=seed)
    return np.asarray(pts), np.asarray(m.face_normals[fi])


def _wrist(gap: float, half_width: float, y0: float) -> np.ndarray:
    """Palm normal (hand x) towards the object's z axis, fingers (hand y) horizontal, the axis at
    hand-frame (0.01 + half_width + gap, y0, 0): the palm face is ``gap`` off the surface."""
    Rw = np.column_stack([[-1.0, 0, 0], [0, 1.0, 0], [0, 0, -1.0]])
    W = np.eye(4)
    W[:3, :3] = Rw
    W[:3, 3] = -Rw @ np.array([0.01 + half_width + gap, y0, 0.0])
    return W


def training_grasps(hand, seed: int = 0):
    """Five grasp types from procedural demonstrations (name, object, gap, y0, closing fingers)."""
    from pacman_lab.oneshot_grasping.features import surface_features
    from pacman_lab.oneshot_grasping.models import close_fingers, learn_grasp

    specs = [("wrap", "cylinder", 0.02, 0.04, None), ("pinch", "cylinder", 0.03, 0.06, ["thumb", "index"]),
             ("power-box", "box", 0.01, 0.05, None), ("pinch-box", "box", 0.02, 0.06, ["thumb", "index", "middle"]),
             ("wrap-loose", "cylinder", 0.035, 0.05, None)]
    clouds = {k: _cloud(k, 6000, seed) for k in ("cylinder", "box")}
    feats = {k: surface_features(p, normals=n, radius=0.012, rng=np.random.default_rng(seed)) for k, (p, n) in clouds.items()}
    out = []
    for name, obj, gap, y0, fingers in specs:
        half = 0.035 if obj == "cylinder" else 0.03
        W = _wrist(gap, half, y0)
        q = close_fingers(hand, W, np.zeros(hand.D), clouds[obj][0], fingers=fingers)
        out.append(learn_grasp(name, hand, W, q, feats[obj]))
    return out


def run_condition(name: str, settings, models, hand, feats, cloud, table_z: float, seed: int) -> dict:
    from pacman_lab.oneshot_grasping.inference import generate

    stats: dict = {}
    w0, c0 = time.perf_counter(), time.process_time()
    cands = generate(models, feats, hand, settings, np.random.default_rng(seed), cloud=cloud, table_z=table_z,
                     stats=stats)
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    # the query densities alone, timed again in CPU seconds (generate times them in wall seconds)
    from pacman_lab.oneshot_grasping.inference import query_density

    rng = np.random.default_rng(seed + 1)
    c1 = time.process_time()
    for g in models:
        for cm in g.contacts.values():
            query_density(cm, feats, settings.n_kernels, rng, settings)
    qd_cpu = time.process_time() - c1
    paper = PAPER[name]
    types = {}
    for c in cands:
        types[c.grasp_type] = types.get(c.grasp_type, 0) + 1
    row = {
        "settings": {k: getattr(settings, k) for k in ("n_kernels", "n_initial", "n_steps", "selection_steps",
                                                       "selected_fraction", "T1", "TK")},
        "generation_wall_s": wall, "generation_cpu_s": cpu,
        "query_density_wall_s": stats["query_density_s"], "query_density_cpu_s": qd_cpu,
        "sa_wall_s": stats["optimisation_s"], "selection_wall_s": stats["selection_s"],
        "initial_wall_s": stats["initial_s"], "final_wall_s": stats["final_s"],
        "n_query_densities": stats["n_query_densities"], "n_final": len(cands),
        "n_pruned_table": stats["n_pruned_table"], "final_by_type": types,
        "best": {"type": cands[0].grasp_type, "log_likelihood": cands[0].log_likelihood} if cands else None,
        "paper_generation_s": paper["generation_s"], "paper_query_density_s": paper["query_density_s"],
        "ratio_generation_cpu_to_paper": cpu / paper["generation_s"],
        "ratio_generation_wall_to_paper": wall / paper["generation_s"],
        "ratio_query_density_cpu_to_paper": qd_cpu / paper["query_density_s"],
    }
    print(name, {k: (round(v, 3) if isinstance(v, float) else v) for k, v in row.items() if k != "settings"}, flush=True)
    return row


def main(argv=None) -> dict:
    from pacman_lab.core.report import write_benchmark
    from pacman_lab.oneshot_grasping.features import surface_features
    from pacman_lab.oneshot_grasping.inference import GenerationSettings
    from pacman_lab.oneshot_grasping.models import HandKinematics

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--conditions", default="1view,7views")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    t_all = time.perf_counter()
    hand = HandKinematics()
    models = training_grasps(hand, args.seed)
    pts, nrm = _cloud("test", 8000, args.seed + 1)
    pts = pts + np.array([0.0, 0.0, 0.10])  # standing on the table z = 0
    feats = surface_features(pts, normals=nrm, radius=0.012, rng=np.random.default_rng(args.seed))
    settings = {"1view": GenerationSettings.table1_1view(), "7views": GenerationSettings.table1_7views()}
    data = {
        "what": "A.3 grasp generation at Table 1's settings vs the paper's Sec. 5.2 timings (Intel Core i7 "
                "4-core 2.6 GHz, C++); ours: numpy on this machine, one process, OMP_NUM_THREADS=1",
        "machine": {"cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(),
                    "load_average_at_start": os.getloadavg()},
        "grasp_types": {g.name: g.n_q for g in models},
        "test_cloud_points": len(feats),
        "conditions": {},
    }
    for name in args.conditions.split(","):
        data["conditions"][name] = run_condition(name, settings[name], models, hand, feats, pts, 0.0, args.seed)
    data["machine"]["load_average_at_end"] = os.getloadavg()  # other jobs inflate wall (and CPU) time
    path = write_benchmark("oneshot_grasping", data, duration_s=time.perf_counter() - t_all)
    print("wrote", path.relative_to(ROOT))
    return data


if __name__ == "__main__":
    main()
