"""Planning time against graph size for the semantic planner of annex A.6.

Random databases (a chain of strip workspaces, one table reaching all of them, hands reaching
random workspaces, a few transitions per grasp) are grown until the graph has about 10^5
states. For each size, one run measures: graph construction (s), Dijkstra per query (networkx,
median over queries), the independent uniform-cost search per query (pure Python heap) and
their ratio, with the costs checked equal.

Writes ``benchmarks/results/handoff_planning.json``. Usage:
``python benchmarks/bench_handoff_planning.py [--queries 10] [--max-states 100000]``.
"""
from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np


def random_large(rng, n_workspaces: int, n_hands: int, grasps_per_ee: int, transitions_per_grasp: int = 4):
    from pacman_lab.handoff_planning import builders

    n_grasps = (n_hands + 1) * grasps_per_ee
    p = min(0.5, transitions_per_grasp / max(1, n_grasps))
    return builders.random_snapshot(rng, n_workspaces=n_workspaces, n_end_effectors=n_hands + 1,
                                    grasps_per_ee=grasps_per_ee, p_transition=p, p_reach=0.8)


def main() -> dict:
    from pacman_lab.core.paths import REPO_ROOT
    from pacman_lab.handoff_planning import graph, planner
    from pacman_lab.handoff_planning import reference_search as rs

    ap = argparse.ArgumentParser()
    ap.add_argument("--queries", type=int, default=10)
    ap.add_argument("--max-states", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--check-max-states", type=int, default=20_000, help="independent check up to this size")
    args = ap.parse_args()

    # (workspaces, hands, grasps per end-effector): about 1e2 ... 1e5 states
    sizes = [(3, 2, 3), (10, 3, 8), (30, 4, 25), (60, 6, 50), (100, 9, 100), (115, 10, 100)]
    rows = []
    rng = np.random.default_rng(args.seed)
    for nw, nh, ng in sizes:
        snap = random_large(rng, nw, nh, ng)
        t = time.perf_counter()
        G = graph.build_graph(snap)
        t_build = time.perf_counter() - t
        n = G.number_of_nodes()
        if n > 1.3 * args.max_states:
            break
        nodes = list(G.nodes)
        t_dij, t_ucs, mism, solved = [], [], 0, 0
        for _ in range(args.queries):
            s, g = (nodes[i] for i in rng.integers(0, n, 2))
            t = time.perf_counter()
            try:
                c = planner.plan(G, s, g).cost
            except planner.NoPathError:
                c = None
            t_dij.append(time.perf_counter() - t)
            if n <= args.check_max_states:  # the independent search scans every transition per state
                t = time.perf_counter()
                ref = rs.uniform_cost(snap, s).get(g)
                t_ucs.append(time.perf_counter() - t)
                mism += int((c is None) != (ref is None) or (c is not None and abs(c - ref) > 1e-9))
            solved += c is not None
        row = {"workspaces": nw, "hands": nh, "grasps_per_ee": ng, "states": n, "arcs": G.number_of_edges(),
               "build_s": t_build, "dijkstra_median_s": float(np.median(t_dij)),
               "dijkstra_max_s": float(np.max(t_dij)),
               "independent_ucs_median_s": float(np.median(t_ucs)) if t_ucs else None,
               "ucs_over_dijkstra": float(np.median(t_ucs) / max(np.median(t_dij), 1e-9)) if t_ucs else None,
               "solved": solved, "queries": args.queries, "cost_mismatches": mism}
        rows.append(row)
        print(f"{n:7d} states {row['arcs']:8d} arcs: build {t_build:6.2f} s, Dijkstra {row['dijkstra_median_s'] * 1e3:8.2f} ms "
              f"(max {row['dijkstra_max_s'] * 1e3:8.2f}), independent UCS "
              f"{'-' if not t_ucs else format(row['independent_ucs_median_s'] * 1e3, '8.2f')} ms, "
              f"{solved}/{args.queries} solved, {mism} mismatches", flush=True)
    # growth exponent of the Dijkstra time with the number of arcs (log-log fit over the sizes)
    a = np.array([[r["arcs"], r["dijkstra_median_s"]] for r in rows if r["dijkstra_median_s"] > 0])
    slope = float(np.polyfit(np.log(a[:, 0]), np.log(a[:, 1]), 1)[0]) if len(a) >= 2 else float("nan")
    out = {"benchmark": "handoff_planning", "rows": rows, "dijkstra_time_vs_arcs_loglog_slope": slope,
           "machine": f"{platform.machine()} {platform.processor()}", "python": platform.python_version()}
    path = REPO_ROOT / "benchmarks" / "results" / "handoff_planning.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    print(f"log-log slope of Dijkstra time vs arcs: {slope:.2f}; wrote {path}")
    return out


if __name__ == "__main__":
    main()
