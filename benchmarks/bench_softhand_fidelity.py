"""Fidelity against cost of the A.1 grasp trial's numerical settings (issue 3, "Scale and speed").

The speed target (10x real time per core) can be bought with a coarser step or fewer solver
iterations; this benchmark measures what that costs in outcomes. The same postures (random mesh
points of the paper's strategy that do not start interpenetrating) are run under each setting
(dt, TGS position iterations, finger mass scale, inertia floor) and compared with the finest
setting: stable count, per-posture agreement of the outcome, median net force (eq. 5) of the
stable grasps and the simulated-to-CPU time ratio.

Writes ``benchmarks/results/softhand_fidelity.json``. Usage:
``python benchmarks/bench_softhand_fidelity.py [--objects cup pot] [--postures 32]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

#: (label, dt, position iterations, finger mass scale, finger inertia floor); the first is the reference
SETTINGS = [
    ("reference dt 1/1000, 30 it", 1 / 1000, 30, 1.0, 0.0),
    ("chosen dt 1/500, 20 it", 1 / 500, 20, 1.0, 0.0),
    ("dt 1/250, 10 it", 1 / 250, 10, 1.0, 0.0),
    ("dt 1/250, 10 it, fingers x4", 1 / 250, 10, 4.0, 1e-6),
    ("dt 1/1000, 30 it, fingers x4", 1 / 1000, 30, 4.0, 1e-6),
]


def postures(obj: str, n: int, seed: int = 2) -> list[np.ndarray]:
    """``n`` palm poses of the paper's strategy (A.1 Sec. V) on ``obj`` that do not start
    interpenetrating, one random rotation per mesh point."""
    from pacman_lab.objects import load_object
    from pacman_lab.softhand_grasping.physics import PhysicsParams
    from pacman_lab.softhand_grasping.sampling import mesh_point_poses, mesh_points
    from pacman_lab.softhand_grasping.trial import resolve_object, simulate_grasp

    om = resolve_object(obj)
    pts, nrm = mesh_points(load_object(obj).mesh, 3000, seed=seed)
    rng = np.random.default_rng(seed)
    probe = PhysicsParams(phase1=0.01, phase2=0.0)
    out = []
    for i in rng.choice(len(pts), size=len(pts), replace=False):
        T = mesh_point_poses(pts[i], nrm[i], 8, 0.005)[int(rng.integers(8))]
        if simulate_grasp(om, T, probe).status != "interpenetration":
            out.append(T)
        if len(out) >= n:
            break
    return out


def main() -> dict:
    ap = argparse.ArgumentParser()
    ap.add_argument("--objects", nargs="*", default=["cup", "pot"])
    ap.add_argument("--postures", type=int, default=32)
    args = ap.parse_args()

    from tqdm import tqdm

    from pacman_lab.core.report import write_benchmark
    from pacman_lab.softhand_grasping.physics import PhysicsParams
    from pacman_lab.softhand_grasping.trial import resolve_object, simulate_grasp

    t_start = time.perf_counter()
    result = {"settings": [s[0] for s in SETTINGS], "objects": {}}
    for obj in args.objects:
        om = resolve_object(obj)
        poses = postures(obj, args.postures)
        rows = {}
        ref = None
        for label, dt, it, mass, floor in SETTINGS:
            ph = PhysicsParams(dt=dt, solver_position_iterations=it, finger_mass_scale=mass,
                               finger_inertia_floor=floor)
            outs = [simulate_grasp(om, T, ph) for T in tqdm(poses, desc=f"{obj}: {label}", leave=False)]
            stable = [o.stable for o in outs]
            ref = stable if ref is None else ref
            rows[label] = {
                "stable": int(sum(stable)), "postures": len(outs),
                "statuses": "".join("s" if o.stable else o.status[0] for o in outs),
                "agreement_with_reference": float(np.mean([a == b for a, b in zip(stable, ref)])),
                "median_net_force_stable_N": float(np.median([o.net_force for o in outs if o.stable]))
                if any(stable) else None,
                "sim_to_cpu": sum(o.sim_time for o in outs) / sum(o.cpu_time for o in outs),
            }
            print(f"{obj:6s} {label:30s} stable {rows[label]['stable']:2d}/{len(outs)}  agree "
                  f"{rows[label]['agreement_with_reference']:.2f}  sim/cpu {rows[label]['sim_to_cpu']:.1f}", flush=True)
        result["objects"][obj] = {"parts": len(om.parts), "source": om.source, "rows": rows}
    out = write_benchmark("softhand_fidelity", result, duration_s=time.perf_counter() - t_start)
    print(f"wrote {out}")
    return result


if __name__ == "__main__":
    main()
