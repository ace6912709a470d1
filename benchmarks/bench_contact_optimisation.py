"""Benchmark of chapter 07 (A.7): solve time per task, SX vs MX graphs, linear solvers, growth with N.

Usage:  OMP_NUM_THREADS=1 python benchmarks/bench_contact_optimisation.py [--paper] [--tasks a,b] [--quick] [--only-tasks]
        [--only-midpoints] [--only-unscaled TASK] [--only-workspace TASK] [--only-weight-steps TASK]

* per task, solved as the chapter solves it: IPOPT iterations, status and solve time and the
  problem size n beside the paper's (``--paper``: the paper's N = 180/160/200 warm-started from the
  fast-mode N, target <= 60 s each; default: the fast-mode N); kept per mode and per task, so
  that ``--only-tasks --tasks X`` measures one task at a time;
* SX stage functions inside MX (Sec. V-D) vs MX stage functions vs the whole graph expanded to SX,
  on one task: build time and the time IPOPT spent in function/derivative evaluations;
* linear solvers: each one IPOPT can load here (MUMPS, SPRAL; MA27/MA57 of HSL are tried and the
  loading error is recorded);
* lifted vs condensed midpoints (x_bar_k of eq. 6 a variable, or substituted by (x_k + x_k+1)/2):
  disk_env solved directly (full homotopy) at ``--midpoints-N``: iterations, time, objective and
  the funnel excess of the optimum reached;
* growth with N on one task;
* ``--only-unscaled``: one task's paper-N stage with MUMPS scaling the KKT matrix and without it
  (``chapter.Params.unscaled_fine``), from the same coarse solution: iterations, time per
  iteration and their ratio.
* ``--only-workspace``: one task's paper-N stage with IPOPT's default MUMPS workspace (10x its
  estimate) and with the chapter's (``chapter.Params.fine_mumps_workspace``): iterations and time.
* ``--only-weight-steps``: one task's paper-N stage as the final homotopy stage only and after the
  lower exact-penalty weights of ``chapter.Params.fine_weight_steps``: status, iterations and time.
Results are written to benchmarks/results/contact_optimisation.json (all ratios from one run).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

from pacman_lab.contact_optimisation import chapter as ch  # noqa: E402
from pacman_lab.contact_optimisation import tasks as tk  # noqa: E402
from pacman_lab.contact_optimisation.transcription import TrajectoryOptimiser  # noqa: E402
from pacman_lab.core.paper_values import A7  # noqa: E402
from pacman_lab.core.paths import REPO_ROOT  # noqa: E402


def _solve(task: str, N: int, **kw) -> dict:
    model, prob = tk.build(task, N)
    t0 = time.perf_counter()
    opt = TrajectoryOptimiser(prob, **kw)
    build = time.perf_counter() - t0
    sol = opt.solve(require_success=False)
    st = opt.solver_warm.stats() if len(sol.stats) > 1 else opt.solver.stats()
    evals = sum(v for k, v in st.items() if k.startswith("t_proc_nlp"))
    return {"task": task, "N": N, "n": sol.size["n"], "build_s": build, "solve_s": sol.solve_time,
            "iterations": sol.iterations, "status": sol.status, "success": sol.success,
            "last_stage_eval_s": evals, "stages": [(s["status"], s["iterations"], round(s["time"], 2)) for s in sol.stats]}


def _midpoints(N: int) -> list[dict]:
    from pacman_lab.contact_optimisation import resim

    rows = []
    for condense in (False, True):
        model, prob = tk.build("disk_env", N)
        t0 = time.perf_counter()
        opt = TrajectoryOptimiser(prob, graph="expand", max_iter=3000, condense=condense)
        build = time.perf_counter() - t0
        sol = opt.solve(require_success=False)
        res = resim.penalty_residuals(model, prob, sol.W, prob.homotopy[-1])
        n = sol.size["n_condensed"] if condense else sol.size["n"]
        rows.append({"task": "disk_env", "N": N, "condensed": condense, "n": n, "build_s": build,
                     "solve_s": sol.solve_time, "iterations": sol.iterations, "status": sol.status,
                     "ms_per_iteration": 1e3 * sol.solve_time / max(1, sol.iterations), "f": sol.f,
                     "funnel_excess_m_s": res["funnel_eq4_max_excess"]})
        print("midpoints", "condensed" if condense else "lifted", N, sol.status, sol.iterations,
              f"{sol.solve_time:.1f}s f={sol.f:.4g}", flush=True)
    return rows


def _variants(task: str, params, field: str, variants: dict, key: str) -> dict:
    """The task solved as the chapter solves it, once per value of ``Params.<field>`` in ``variants``
    (name -> value; the first is the reference): its paper-N stage's iterations and time, and the
    last variant's time and time per iteration relative to the first."""
    rows = {}
    for name, value in variants.items():
        r = _solve_chapter(task, dataclasses.replace(params, **{field: value}))
        r["ms_per_iteration_at_N"] = 1e3 * r["solve_s_at_N"] / max(1, r["iterations_at_N"])
        rows[name] = r
        print(key, name, task, r["status"], r["iterations_at_N"], f"{r['solve_s_at_N']:.1f}s at N", flush=True)
    names = list(variants)
    ref, new = rows[names[0]], rows[names[-1]]
    rows["time_at_N_ratio"] = new["solve_s_at_N"] / ref["solve_s_at_N"]
    rows["ms_per_iteration_ratio"] = new["ms_per_iteration_at_N"] / ref["ms_per_iteration_at_N"]
    rows["same_iterations"] = new["iterations_at_N"] == ref["iterations_at_N"]
    return rows


def _unscaled(task: str, params) -> dict:
    """The paper-N stage with and without MUMPS's scaling (``Params.unscaled_fine``)."""
    return _variants(task, params, "unscaled_fine", {"scaled": (), "unscaled": (task,)}, "unscaled")


def _workspace(task: str, params) -> dict:
    """The paper-N stage with IPOPT's default MUMPS workspace (10x the estimate) and the chapter's
    (``Params.fine_mumps_workspace``)."""
    return _variants(task, params, "fine_mumps_workspace",
                     {"ipopt_default": 1000, "chapter": params.fine_mumps_workspace}, "workspace")


def _weight_steps(task: str, params) -> dict:
    """The paper-N stage as the final homotopy stage only, and after the chapter's lower
    exact-penalty weights (``Params.fine_weight_steps``; for a task without any there, one)."""
    steps = dict(params.fine_weight_steps).get(task, 0) or 1
    others = tuple((t, n) for t, n in params.fine_weight_steps if t != task)
    return _variants(task, params, "fine_weight_steps", {"final_only": others, f"{steps}_lower": others + ((task, steps),)},
                     "weight steps")


def _solve_chapter(task: str, params) -> dict:
    """One task exactly as the chapter solves it (paper mode: coarse-to-fine warm start)."""
    N = params.n_of(task)
    t0 = time.perf_counter()
    model, prob, opt, sol = ch.solve_task(task, N, params)
    wall = time.perf_counter() - t0
    key = tk.TASKS[task].paper_key
    return {"task": task, "N": N, "n": sol.size["n"], "n_paper": A7[key]["n"].value if key else None,
            "status": sol.status, "success": sol.success, "iterations": sol.iterations,
            "solve_s": sol.solve_time, "wall_s_incl_build": wall,
            "solve_s_at_N": float(sum(s["time"] for s in sol.stats if s.get("N") == N)),
            "iterations_at_N": int(sum(s["iterations"] for s in sol.stats if s.get("N") == N)),
            "stages": [(s.get("N"), s["status"], s["iterations"], round(s["time"], 2)) for s in sol.stats]}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--paper", action="store_true", help="the paper's N per task")
    ap.add_argument("--tasks", default=",".join(ch.ALL_TASKS))
    ap.add_argument("--quick", action="store_true", help="skip the per-task solves (graph/solver/growth only)")
    ap.add_argument("--only-tasks", action="store_true",
                    help="only the per-task solves; merged into the existing results file (one task at a time)")
    ap.add_argument("--midpoints-N", type=int, default=40, help="N of the lifted/condensed comparison")
    ap.add_argument("--only-midpoints", action="store_true", help="only that comparison (merged into the results)")
    ap.add_argument("--only-unscaled", default=None, metavar="TASK",
                    help="only the scaled/unscaled comparison of TASK's paper-N stage (merged into the results)")
    ap.add_argument("--only-workspace", default=None, metavar="TASK",
                    help="only TASK's paper-N stage with MUMPS's workspace at IPOPT's default and at the chapter's")
    ap.add_argument("--only-weight-steps", default=None, metavar="TASK",
                    help="one task's paper-N stage as the final stage only and after lower penalty weights")
    ap.add_argument("--max-wall", type=float, default=None, help="s per IPOPT call (the capped status is recorded)")
    args = ap.parse_args(argv)
    params = ch.Params.paper() if args.paper else ch.Params.fast()
    if args.max_wall:
        params = dataclasses.replace(params, max_wall_time=args.max_wall)
    mode = "paper" if args.paper else "fast"
    path = REPO_ROOT / "benchmarks" / "results" / "contact_optimisation.json"
    out = json.loads(path.read_text()) if path.exists() else {}
    out.update({"machine": f"{platform.node()} {os.cpu_count()} cores", "python": platform.python_version(),
                "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())})
    out.pop("mode", None)

    for section, task, compare in (("unscaled_fine", args.only_unscaled, _unscaled),
                                   ("fine_mumps_workspace", args.only_workspace, _workspace),
                                   ("fine_weight_steps", args.only_weight_steps, _weight_steps)):
        if task:  # one paper-N comparison, merged into the results
            out.setdefault(section, {})[task] = compare(task, ch.Params.paper())
            path.write_text(json.dumps(out, indent=1))
            print(path)
            return 0
    if args.only_midpoints:
        out.setdefault("midpoints", {})[str(args.midpoints_N)] = _midpoints(args.midpoints_N)
        path.write_text(json.dumps(out, indent=1))
        print(path)
        return 0
    if not args.quick:
        rows = out.setdefault(f"per_task_{mode}", {})
        for task in args.tasks.split(","):
            r = _solve_chapter(task, params)
            r["date"] = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
            r["load_average_1min"] = os.getloadavg()[0]  # the machine is shared: times depend on it
            rows[task] = r
            print(task, r["N"], r["n"], r["status"], r["iterations"], f"{r['solve_s']:.1f}s", flush=True)
            path.write_text(json.dumps(out, indent=1))
        out.pop("per_task", None)
    if args.only_tasks:
        path.write_text(json.dumps(out, indent=1))
        print(path)
        return 0

    task, N = "disk_three_ts", 12
    graphs = []
    for graph in ("sx", "mx", "expand"):
        r = _solve(task, N, graph=graph, max_iter=1500)
        r["graph"] = graph
        graphs.append(r)
        print("graph", graph, r["status"], f"build {r['build_s']:.2f}s eval {r['last_stage_eval_s']:.2f}s", flush=True)
    out["graphs"] = graphs

    solvers = []
    for ls in ("mumps", "spral", "ma27", "ma57"):
        try:
            r = _solve("disk_three_ts", 12, linear_solver=ls, max_iter=1500)
            r["linear_solver"] = ls
        except Exception as e:  # a solver that cannot be loaded reports why
            r = {"linear_solver": ls, "error": str(e).splitlines()[0][:200]}
        if r.get("status") in (None, "Invalid_Option") or "error" in r:
            r.setdefault("error", r.get("status"))
        solvers.append(r)
        print("linear solver", ls, r.get("status", r.get("error")), flush=True)
    out["linear_solvers"] = solvers

    out.setdefault("midpoints", {})[str(args.midpoints_N)] = _midpoints(args.midpoints_N)

    growth = []
    for N in (6, 12, 24):
        r = _solve("disk_three_ts", N, max_iter=1500)
        growth.append(r)
        print("growth N", N, r["status"], f"{r['solve_s']:.1f}s", flush=True)
    out["growth"] = growth

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    print(path)


if __name__ == "__main__":
    sys.exit(main())
