"""Planner ratios of annex A.5: relaxing (soft-RRT*) against projecting, and OMPL.

One run measures, on the Sec. VI problem (``HandProblem``), with the same CPU budget and the same
seeds for every planner: time to the first solution (CPU s), path cost after the budget (rad),
solved fraction, equilibrium solves; then medians and ratios to soft-RRT*.  Also the cost of
the primitives: one relaxed check (equilibrium, eq. 2-6) and one projection onto C(q) = 0.

Writes ``benchmarks/results/soft_rrt.json``. Usage:
``python benchmarks/bench_soft_rrt.py [--seeds 4] [--budget 3.0] [--planners ...]``.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import time

import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")


def main() -> dict:
    from pacman_lab.core.paths import REPO_ROOT
    from pacman_lab.core.report import to_jsonable
    from pacman_lab.core.seeds import DEFAULT_SEED
    from pacman_lab.soft_rrt.chapter import PLANNERS, Params, Results, _run_planner
    from pacman_lab.soft_rrt.equilibrium import EquilibriumSolver
    from pacman_lab.soft_rrt.planner import PlannerConfig, SoftRRTStar

    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--budget", type=float, default=3.0, help="s CPU per planner run")
    ap.add_argument("--planners", nargs="*", default=list(PLANNERS))
    args = ap.parse_args()

    P = Params().problem
    solver = EquilibriumSolver(P)
    qs, qg = P.grasp_ik(P.start_disk), P.grasp_ik(P.goal_disk)

    # primitives: one relaxed check vs one projection (batch of 64 references near the manifold)
    rng = np.random.default_rng(0)
    Q = qs + rng.normal(0, 0.1, (64, 4))
    pl = SoftRRTStar(P, qs, qg, PlannerConfig(), np.random.default_rng(0), mode="project", solver=solver)
    reps = 20
    t0 = time.process_time()
    for _ in range(reps):
        solver.solve(Q)
    t_check = (time.process_time() - t0) / (reps * len(Q))
    n0 = solver.n_solves
    t0 = time.process_time()
    for _ in range(reps):
        pl.project(Q)
    t_proj = (time.process_time() - t0) / (reps * len(Q))
    solves_per_projection = (solver.n_solves - n0) / (reps * len(Q))

    cfg = PlannerConfig(n_iter=10 ** 6, time_budget=args.budget)
    records = []
    for k in range(args.seeds):
        for name in args.planners:
            d = _run_planner(name, P, qs, qg, cfg, DEFAULT_SEED + 1000 * k, solver)
            d["seed_index"] = k
            records.append(to_jsonable(d))
            print(f"seed {k} {name}: t_first {d['first_solution_time']:.3f} s, cost {d['path_cost']:.3f}",
                  flush=True)
    res = Results(params={}, problem={}, rho=[], main={}, tree_edge_max_C=[], path={}, fine_max_C=0.0,
                  free_run={}, comparison=records, execution={}, timings={})
    summary = res.summary()
    out = {
        "benchmark": "soft_rrt planner ratios (annex A.5)",
        "machine": f"{platform.node()} {platform.machine()} {os.cpu_count()} cores",
        "seeds": args.seeds, "budget_cpu_s": args.budget,
        "primitives": {"relaxed_check_us": t_check * 1e6, "projection_us": t_proj * 1e6,
                       "projection_over_check": t_proj / t_check,
                       "equilibrium_solves_per_projection": solves_per_projection},
        "summary": summary,
        "ratios_to_soft_rrt": {n: {"time_to_first_solution": s["t_ratio_to_soft"],
                                   "path_cost": s["cost_ratio_to_soft"],
                                   "solved": f"{s['solved']}/{s['runs']}"} for n, s in summary.items()},
        "records": records,
    }
    path = REPO_ROOT / "benchmarks" / "results" / "soft_rrt.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(to_jsonable(out), indent=1, allow_nan=False))
    print(json.dumps(to_jsonable({"primitives": out["primitives"], "ratios": out["ratios_to_soft_rrt"]}), indent=1))
    return out


if __name__ == "__main__":
    main()
