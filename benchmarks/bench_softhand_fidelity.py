"""Fidelity against cost of the A.1 grasp trial's numerical settings.

The speed target (10x real time per core) can be bought with a coarser step or fewer solver
iterations; this benchmark measures what that costs in outcomes. The same postures (random mesh
points of the paper's strategy that do not start interpenetrating) are run under each setting
(SR-joint model, armature, dt, TGS position iterations) and compared with fine-step
references: stable count, per-posture agreement of the outcome, median net force (eq. 5) of the
stable grasps and the simulated-to-CPU time ratio.

Writes ``benchmarks/results/softhand_fidelity.json``. Usage:
``python benchmarks/bench_softhand_fidelity.py [--objects cup pot] [--postures 24] [--workers 2]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

#: (label, PhysicsParams overrides). The first is the chosen model's fine-step reference, the
#: second the chosen setting (``PhysicsParams()``); every row is compared with both references
#: (``REFERENCES``).
SETTINGS = [
    ("reference: single SR, armature 1e-5, dt 1/1000, 30 it",
     dict(sr_joints="single", joint_armature=1e-5, dt=1 / 1000, solver_position_iterations=30)),
    ("chosen: single SR, armature 1e-5, dt 1/250, 20 it", {}),
    ("single SR, no armature, dt 1/1000, 30 it",
     dict(sr_joints="single", joint_armature=0.0, dt=1 / 1000, solver_position_iterations=30)),
    ("single SR, no armature, dt 1/250, 20 it", dict(sr_joints="single", joint_armature=0.0)),
    ("single SR, armature 1e-5, dt 1/250, 10 it", dict(solver_position_iterations=10)),
    ("former: twin SR, no armature, dt 1/500, 20 it",
     dict(sr_joints="twin", joint_armature=0.0, dt=1 / 500, solver_position_iterations=20)),
    ("twin SR, no armature, dt 1/1000, 30 it",
     dict(sr_joints="twin", joint_armature=0.0, dt=1 / 1000, solver_position_iterations=30)),
]
#: rows the outcomes are compared with: the chosen model at a fine step, and without armature
REFERENCES = (SETTINGS[0][0], SETTINGS[2][0])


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


def run_object(args: tuple[str, int]) -> dict:
    """Every setting on ``postures(obj, n)``: {"parts", "source", "rows"} (one process)."""
    from tqdm import tqdm

    from pacman_lab.softhand_grasping.physics import PhysicsParams
    from pacman_lab.softhand_grasping.trial import resolve_object, simulate_grasp

    obj, n = args
    om = resolve_object(obj)
    poses = postures(obj, n)
    rows, flags = {}, {}
    for label, kw in SETTINGS:
        ph = PhysicsParams(**kw)
        outs = [simulate_grasp(om, T, ph) for T in tqdm(poses, desc=f"{obj}: {label}", leave=False)]
        stable = [o.stable for o in outs]
        flags[label] = stable
        rows[label] = {
            "physics": {k: v for k, v in ph.to_dict().items() if k in
                        ("sr_joints", "joint_armature", "dt", "solver_position_iterations")},
            "stable": int(sum(stable)), "postures": len(outs),
            "statuses": "".join("s" if o.stable else o.status[0] for o in outs),
            "stable_by_solver_velocity": int(sum(o.stable and o.object_speed_physx < ph.speed_tol for o in outs)),
            "median_net_force_stable_N": float(np.median([o.net_force for o in outs if o.stable]))
            if any(stable) else None,
            "sim_to_cpu": sum(o.sim_time for o in outs) / sum(o.cpu_time for o in outs),
        }
    for label in rows:
        rows[label]["agreement"] = {ref: float(np.mean([a == b for a, b in zip(flags[label], flags[ref])]))
                                    for ref in REFERENCES}
    return {"parts": len(om.parts), "source": om.source, "rows": rows}


def main() -> dict:
    ap = argparse.ArgumentParser()
    ap.add_argument("--objects", nargs="*", default=["cup", "pot"])
    ap.add_argument("--postures", type=int, default=24)
    ap.add_argument("--workers", type=int, default=2, help="processes (one object each)")
    args = ap.parse_args()

    from pacman_lab.core.report import write_benchmark
    from pacman_lab.sim.batch import map_in_processes

    t_start = time.perf_counter()
    result = {"settings": [s[0] for s in SETTINGS], "references": list(REFERENCES), "objects": {}}
    jobs = [(o, args.postures) for o in args.objects]
    for (obj, _), res in zip(jobs, map_in_processes(run_object, jobs, args.workers)):
        result["objects"][obj] = res
        for label, r in res["rows"].items():
            agree = " ".join(f"{v:.2f}" for v in r["agreement"].values())
            print(f"{obj:6s} {label:52s} stable {r['stable']:2d}/{r['postures']}  agree {agree}  "
                  f"sim/cpu {r['sim_to_cpu']:.1f}", flush=True)
    out = write_benchmark("softhand_fidelity", result, duration_s=time.perf_counter() - t_start)
    print(f"wrote {out}")
    return result


if __name__ == "__main__":
    main()
