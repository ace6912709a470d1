"""Trials per minute of the batch runner on the local pool and on a 2-worker Dask LocalCluster.

The same A.1 grasp trials (the cup, the chapter's physics: 5 s simulated each, postures that do
not start interpenetrating) run through ``sim.batch.run_batch`` with ``workers=2`` on both
backends, alternately, ``--repeats`` times each:

* ``local``: the spawn-context process pool (a fresh pool per call: its start-up is included);
* ``dask``: a LocalCluster of 2 spawned worker processes (1 thread each) on loopback, started
  before the timing (its start-up is reported apart), its workers cold for the first batch, as
  the pool's are; ``dask_warm``: a second batch of other trials on the same, now warm, workers.

Target: the distributed path's overhead, ``dask_wall / local_wall - 1`` on the same trials, below
10 %. The records of both backends must be the same (timings aside).
Writes ``benchmarks/results/cluster.json``. Usage: ``python benchmarks/bench_cluster.py [--trials 40]``.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import resource
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

TIMINGS = ("wall_time", "cpu_time", "step_time", "build_time")


def _canon(r: dict) -> dict:
    r = {k: v for k, v in r.items() if k != "duration"}
    r["metrics"] = {k: v for k, v in r["metrics"].items() if k not in TIMINGS}
    return r


def _close(a, b, rel: float) -> bool:
    """Equal, floats within ``rel`` (relative)."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isfinite(a) and abs(a - b) <= rel * max(abs(a), abs(b)))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_close(a[k], b[k], rel) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_close(x, y, rel) for x, y in zip(a, b))
    return a == b


def _compare(a: list[dict], b: list[dict]) -> dict:
    a, b = [_canon(r) for r in a], [_canon(r) for r in b]
    return {"same_outcomes": [r["outcome"] for r in a] == [r["outcome"] for r in b],
            "bitwise_equal_records": sum(json.dumps(x, sort_keys=True) == json.dumps(y, sort_keys=True)
                                         for x, y in zip(a, b)),
            "equal_records_within_1e-12": sum(_close(x, y, 1e-12) for x, y in zip(a, b)), "of": len(a)}


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)  # reaped children: the pool's workers once it is shut down
    return r.ru_utime + r.ru_stime


def _workers_cpu(client) -> float:
    return sum(client.run(time.process_time).values())


def main() -> dict:
    ap = argparse.ArgumentParser()
    ap.add_argument("--object", default="cup")
    ap.add_argument("--trials", type=int, default=40, help="trials per batch")
    ap.add_argument("--repeats", type=int, default=2, help="batches per backend (alternating)")
    args = ap.parse_args()

    from pacman_lab.core.report import write_benchmark
    from pacman_lab.objects import load_object
    from pacman_lab.sim import cluster
    from pacman_lab.sim.batch import run_batch
    from pacman_lab.softhand_grasping import _trial_input
    from pacman_lab.softhand_grasping.physics import PhysicsParams
    from pacman_lab.softhand_grasping.sampling import mesh_point_poses, mesh_points
    from pacman_lab.softhand_grasping.trial import grasp_trial, resolve_object, simulate_grasp

    om = resolve_object(args.object)
    pts, nrm = mesh_points(load_object(args.object).mesh, 3000, seed=0)
    rng = np.random.default_rng(0)
    ph = PhysicsParams()
    probe = ph.with_(phase1=0.01, phase2=0.0)
    poses = []
    for i in rng.choice(len(pts), size=len(pts), replace=False):
        T = mesh_point_poses(pts[i], nrm[i], 8, 0.005)[0]
        if simulate_grasp(om, T, probe).status != "interpenetration":
            poses.append(T)
        if len(poses) >= 2 * args.trials:
            break
    batch = [_trial_input(args.object, T, ph, stage="bench-cluster", point=n, rot=0) for n, T in enumerate(poses)]
    first, second = batch[: args.trials], batch[args.trials: 2 * args.trials]

    runs: dict[str, list[dict]] = {"local": [], "dask": [], "dask_warm": []}
    records: dict[str, list] = {}
    starts = []
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(args.repeats):
            t0, c0, k0 = time.perf_counter(), time.process_time(), _children_cpu()
            recs = run_batch(grasp_trial, first, Path(tmp) / f"local{rep}.jsonl", workers=2, progress=False,
                             scheduler=False)
            runs["local"].append({"wall_s": time.perf_counter() - t0, "load_1min": os.getloadavg()[0],
                                  "cpu_s": time.process_time() - c0 + _children_cpu() - k0})
            records.setdefault("local", recs)

            t0 = time.perf_counter()
            lc = cluster.local_cluster(2, env={"OMP_NUM_THREADS": "1"})
            client = cluster.connect(lc)
            starts.append(time.perf_counter() - t0)
            try:
                for name, trials in (("dask", first), ("dask_warm", second)):
                    # this process's CPU includes the scheduler's and the nannies' (LocalCluster runs them here)
                    t0, c0, w0 = time.perf_counter(), time.process_time(), _workers_cpu(client)
                    recs = run_batch(grasp_trial, trials, Path(tmp) / f"{name}{rep}.jsonl", workers=2,
                                     progress=False, scheduler=client)
                    runs[name].append({"wall_s": time.perf_counter() - t0, "load_1min": os.getloadavg()[0],
                                       "cpu_s": time.process_time() - c0 + _workers_cpu(client) - w0})
                    records.setdefault(name, recs)
            finally:
                cluster.close_clients(client)
                lc.close()
    for rows in runs.values():
        for r in rows:
            r["trials_per_min"] = 60 * args.trials / r["wall_s"]
    med = {k: statistics.median(r["wall_s"] for r in v) for k, v in runs.items()}
    cpu = {k: statistics.median(r["cpu_s"] for r in v) for k, v in runs.items()}
    overhead = med["dask"] / med["local"] - 1
    result = {
        "object": args.object, "trials_per_batch": args.trials, "repeats": args.repeats, "physics": ph.to_dict(),
        "statuses": {s: sum(r["outcome"] == s for r in records["local"]) for s in
                     sorted({r["outcome"] for r in records["local"]})},
        "failed": sum(r["status"] != "ok" for r in records["local"]),
        "runs": runs,
        "median_trials_per_min": {k: 60 * args.trials / v for k, v in med.items()},
        "dask_over_local_wall": med["dask"] / med["local"],
        "dask_overhead": overhead,
        "dask_warm_over_local_wall": med["dask_warm"] / med["local"],
        "median_cpu_s": cpu,
        "dask_over_local_cpu": cpu["dask"] / cpu["local"],
        "dask_warm_over_local_cpu": cpu["dask_warm"] / cpu["local"],
        "cluster_start_s": starts,
        "records_local_vs_dask": _compare(records["local"], records["dask"]),
        "records_local_vs_local_rerun_note": ("contact-force sums (net_force, net_force_fingers, "
                                              "palm_force_share) may differ in the last bit between two runs of "
                                              "a trial in one process, whatever the backend"),
        "dask_warm_overhead": med["dask_warm"] / med["local"] - 1,
        # cold: each backend's first batch on fresh processes; warm: the cluster's workers have run a
        # batch (a campaign's later batches; the local pool starts afresh at every run_batch call)
        "target": {"dask_overhead_below": 0.10, "cold_wall_met": overhead < 0.10,
                   "cold_cpu_met": cpu["dask"] / cpu["local"] - 1 < 0.10,
                   "warm_wall_met": med["dask_warm"] / med["local"] - 1 < 0.10,
                   "warm_cpu_met": cpu["dask_warm"] / cpu["local"] - 1 < 0.10},
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform()},
        "note": ("2 shared cores: the load average at each batch is recorded (other jobs slow every "
                 "wall-clock number); backends alternate so that they share the load; cpu_s is the CPU time "
                 "of every process of the backend (client, scheduler, nannies, workers or pool), the measure "
                 "the other jobs disturb least. Both cold batches "
                 "include each process's first object load and SAPIEN start-up; the cluster's own start "
                 "(scheduler, nannies, spawned workers) is cluster_start_s, paid once per campaign."),
    }
    write_benchmark("cluster", result)
    print(json.dumps(result, indent=1))
    return result


if __name__ == "__main__":
    main()
