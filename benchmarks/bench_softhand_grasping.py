"""Speed of the A.1 grasp trial.

Measures, in one run:
* the simulated-to-wall-time ratio of a 5 s trial on one core (whole trial incl. scene
  build, and stepping only), and simulated time over the process's CPU time (the ratio on
  a core of its own: the machine is shared), target >= 10x;
* the share of the trial's wall time spent inside ``scene.step()`` (PhysX), target >= 80 %;
* trials per minute over 2 worker processes with the batch runner;
* for the design record, the same postures under the former setting (twin SR joints, no
  armature, dt 1/500, 20 iterations; ``PhysicsParams`` says why it was left) and a coarse
  step (dt 1/200, 6 iterations; faster, but it loses grasps): compare the statuses.

Writes ``benchmarks/results/softhand_grasping.json``. Usage:
``python benchmarks/bench_softhand_grasping.py [--object cup] [--batch 8]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np


def main() -> dict:
    ap = argparse.ArgumentParser()
    ap.add_argument("--object", default="cup")
    ap.add_argument("--batch", type=int, default=16, help="trials for the two-worker batch")
    ap.add_argument("--repeats", type=int, default=8, help="trials for the one-core measurements")
    args = ap.parse_args()

    from pacman_lab.core.report import write_benchmark
    from pacman_lab.sim.batch import run_batch
    from pacman_lab.softhand_grasping import _trial_input
    from pacman_lab.softhand_grasping.physics import PhysicsParams
    from pacman_lab.softhand_grasping.sampling import mesh_point_poses, mesh_points
    from pacman_lab.softhand_grasping.trial import grasp_trial, resolve_object, simulate_grasp

    om = resolve_object(args.object)
    from pacman_lab.objects import load_object

    pts, nrm = mesh_points(load_object(args.object).mesh, 3000, seed=0)
    rng = np.random.default_rng(0)
    idx = rng.choice(len(pts), size=len(pts), replace=False)
    candidates = (mesh_point_poses(pts[i], nrm[i], 8, 0.005)[0] for i in idx)

    def one(physics, pose_list):
        rows = [simulate_grasp(om, T, physics) for T in pose_list]
        sim = sum(o.sim_time for o in rows)
        wall = sum(o.wall_time for o in rows)
        cpu = sum(o.cpu_time for o in rows)
        step = sum(o.step_time for o in rows)
        return {"trials": len(rows), "statuses": [o.status for o in rows],
                "sim_to_wall": sim / wall, "sim_to_cpu": sim / cpu, "sim_to_step_wall": sim / step,
                "physx_share": step / wall, "wall_per_trial_s": wall / max(1, len(rows)),
                "build_s_mean": float(np.mean([o.build_time for o in rows]))}

    ph = PhysicsParams()
    # postures that do not start interpenetrating (those stop after one step): the batch and
    # the per-core measurement run whole trials only
    probe = ph.with_(phase1=0.01, phase2=0.0)
    runnable = []
    for T in candidates:
        if simulate_grasp(om, T, probe).status != "interpenetration":  # (the first call warms up)
            runnable.append(T)
        if len(runnable) >= max(args.batch, args.repeats):
            break
    chosen = one(ph, runnable[: args.repeats])
    former = one(ph.with_(sr_joints="twin", joint_armature=0.0, dt=1 / 500, solver_position_iterations=20),
                 runnable[: args.repeats])
    coarse = one(ph.with_(dt=1 / 200, solver_position_iterations=6, solver_velocity_iterations=1),
                 runnable[: args.repeats])

    inputs = [_trial_input(args.object, T, ph, stage="bench", point=i, rot=0) for i, T in enumerate(runnable)]
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        recs = run_batch(grasp_trial, inputs[: args.batch], Path(tmp) / "bench.jsonl", workers=2, desc="bench",
                         progress=False)
        wall2 = time.perf_counter() - t0
    result = {
        "object": args.object, "object_parts": len(om.parts), "object_source": om.source,
        "physics": ph.to_dict(),
        "one_core_chosen_settings": chosen,
        "one_core_former_twin_dt500_it20_same_postures": former,
        "one_core_coarse_dt200_it6_same_postures": coarse,
        "two_workers": {"trials": len(recs), "wall_s": wall2, "trials_per_min": 60 * len(recs) / wall2,
                        "failed": sum(r["status"] != "ok" for r in recs)},
        "targets": {"sim_to_wall": 10.0, "physx_share": 0.8},
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(),
                    "load_average_1min": os.getloadavg()[0]},
        "note": ("2 shared cores; load average at the time recorded (other jobs slow every wall-clock "
                 "number down); sim_to_cpu divides by this process's CPU time, i.e. the speed on a core "
                 "of its own. Same postures in both settings: compare the statuses for fidelity."),
    }
    write_benchmark("softhand_grasping", result)
    print(json.dumps(result, indent=1))
    return result


if __name__ == "__main__":
    main()
