"""Graph build and query time against graph size for the semantic planner of annex A.6.

Random databases (a chain of strip workspaces, one table reaching all of them, hands reaching
random workspaces, a few transitions per grasp) are grown until the graph has about 10^5
states. For each size, one run measures, old beside new:

* build: the rule-by-rule construction (``graph.build_graph_reference``, loops over states)
  and the vectorised one (``graph.build_graph``), wall and CPU time, checked to give the same
  graph (node and arc lists with their attributes, in order);
* query: networkx's Dijkstra and scipy's compiled ``csgraph.dijkstra`` on the same random
  (start, target) pairs, median and max; every cost checked equal, and the paths checked equal
  wherever the minimum-cost path is unique (counted on the arcs tight for both searches);
* up to ``--check-max-states``, the independent uniform-cost search (pure Python heap).

The machine is shared: wall times include other jobs, so builds and queries are also given in
CPU time (the growth slopes and speed-ups use it), as ratios within this one run. Writes
``benchmarks/results/handoff_planning.json``. Usage:
``python benchmarks/bench_handoff_planning.py [--queries 20] [--max-states 100000]``.
"""
from __future__ import annotations

import argparse
import time

import numpy as np


def random_large(rng, n_workspaces: int, n_hands: int, grasps_per_ee: int, transitions_per_grasp: int = 4):
    from pacman_lab.handoff_planning import builders

    n_grasps = (n_hands + 1) * grasps_per_ee
    p = min(0.5, transitions_per_grasp / max(1, n_grasps))
    return builders.random_snapshot(rng, n_workspaces=n_workspaces, n_end_effectors=n_hands + 1,
                                    grasps_per_ee=grasps_per_ee, p_transition=p, p_reach=0.8)


def timed(fn, *args, **kw):
    """``(result, wall s, CPU s)``."""
    t, c = time.perf_counter(), time.process_time()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t, time.process_time() - c


def n_min_paths(view, s: int, t: int, tol: float = 1e-9) -> int:
    """Number of minimum-cost ``s -> t`` paths (capped at 2): forward and backward csgraph
    distances mark the arcs on some optimal path; paths are counted over them in distance order."""
    from scipy.sparse import csgraph

    ds = csgraph.dijkstra(view.matrix, indices=s)
    dt = csgraph.dijkstra(view.transposed, indices=t)
    total = ds[t]
    if not np.isfinite(total):
        return 0
    M = view.matrix.tocoo()
    tight = np.abs(ds[M.row] + M.data + dt[M.col] - total) < tol
    u, v = M.row[tight], M.col[tight]
    count = {s: 1}
    for k in np.argsort(ds[u], kind="stable"):  # weights > 0: a topological order of the tight arcs
        count[int(v[k])] = min(2, count.get(int(v[k]), 0) + count.get(int(u[k]), 0))
    return count[t]


def slope(rows, x: str, y: str) -> float:
    a = np.array([[r[x], r[y]] for r in rows if r.get(y) and r[y] > 0])
    return float(np.polyfit(np.log(a[:, 0]), np.log(a[:, 1]), 1)[0]) if len(a) >= 2 else float("nan")


def main() -> dict:
    from pacman_lab.core.report import write_benchmark
    from pacman_lab.handoff_planning import graph, planner
    from pacman_lab.handoff_planning import reference_search as rs
    from pacman_lab.handoff_planning.graph import ArcCosts

    quality = ArcCosts(quality=1.0)  # the cross-check's second cost model: 1 and 2 plus 1 - Q_g per arc

    ap = argparse.ArgumentParser()
    ap.add_argument("--queries", type=int, default=20)
    ap.add_argument("--max-states", type=int, default=100_000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--check-max-states", type=int, default=20_000, help="independent check up to this size")
    ap.add_argument("--old-max-states", type=int, default=200_000, help="old build and networkx queries up to this size")
    args = ap.parse_args()
    t_run = time.perf_counter()

    # (workspaces, hands, grasps per end-effector): about 1e2 ... 1e5 states
    sizes = [(3, 2, 3), (10, 3, 8), (30, 4, 25), (60, 6, 50), (100, 9, 100), (115, 10, 100)]
    rows = []
    rng = np.random.default_rng(args.seed)
    for nw, nh, ng in sizes:
        snap = random_large(rng, nw, nh, ng)
        G, t_new, c_new = timed(graph.build_graph, snap)
        n = G.number_of_nodes()
        if n > 1.3 * args.max_states:
            break
        old = n <= args.old_max_states
        if old:
            R, t_old, c_old = timed(graph.build_graph_reference, snap)
            same = list(G.nodes(data=True)) == list(R.nodes(data=True)) and list(G.edges(data=True)) == list(R.edges(data=True))
            del R
        view = graph.sparse_view(G)
        nodes = list(G.nodes)
        t_nx, t_cs, t_ucs, c_nx, c_cs = [], [], [], [], []
        mism = ucs_mism = unique = path_mism = solved = 0
        q_solved = q_mism = q_unique = q_path_mism = 0
        pairs = []
        for _ in range(args.queries):
            s, g = (nodes[i] for i in rng.integers(0, n, 2))
            t, c = time.perf_counter(), time.process_time()
            try:
                got = planner.plan(G, s, g, engine="csgraph")
            except planner.NoPathError:
                got = None
            t_cs.append(time.perf_counter() - t)
            c_cs.append(time.process_time() - c)
            if old:
                t, c = time.perf_counter(), time.process_time()
                try:
                    ref = planner.plan(G, s, g, engine="networkx")
                except planner.NoPathError:
                    ref = None
                t_nx.append(time.perf_counter() - t)
                c_nx.append(time.process_time() - c)
                mism += int((got is None) != (ref is None) or (got is not None and got.cost != ref.cost))
                if got is not None and n_min_paths(view, view.index[s], view.index[g]) == 1:
                    unique += 1
                    path_mism += int(got.states != ref.states)
            if n <= args.check_max_states:  # the independent search scans every transition per state
                t = time.perf_counter()
                ind = rs.uniform_cost(snap, s).get(g)
                t_ucs.append(time.perf_counter() - t)
                ucs_mism += int((got is None) != (ind is None) or (got is not None and abs(got.cost - ind) > 1e-9))
            solved += got is not None
            pairs.append((s, g))
        if old:  # non-integer weights (quality-aware costs): few ties, so most paths are checked
            Gq = graph.build_graph(snap, quality)
            vq = graph.sparse_view(Gq)
            for s, g in pairs:
                try:
                    a = planner.plan(Gq, s, g, engine="csgraph")
                    b = planner.plan(Gq, s, g, engine="networkx")
                except planner.NoPathError:
                    continue
                q_solved += 1
                q_mism += int(abs(a.cost - b.cost) > 1e-9)
                if n_min_paths(vq, vq.index[s], vq.index[g]) == 1:
                    q_unique += 1
                    q_path_mism += int(a.states != b.states)
            del Gq, vq
        med = lambda a: float(np.median(a)) if a else None  # noqa: E731
        row = {"workspaces": nw, "hands": nh, "grasps_per_ee": ng, "states": n, "arcs": G.number_of_edges(),
               "old_build_s": t_old if old else None, "old_build_cpu_s": c_old if old else None,
               "new_build_s": t_new, "new_build_cpu_s": c_new,
               "build_cpu_speedup": c_old / max(c_new, 1e-9) if old else None, "same_graph": same if old else None,
               "networkx_query_median_s": med(t_nx), "networkx_query_max_s": max(t_nx) if t_nx else None,
               "csgraph_query_median_s": med(t_cs), "csgraph_query_max_s": max(t_cs),
               "networkx_query_cpu_median_s": med(c_nx), "csgraph_query_cpu_median_s": med(c_cs),
               "query_cpu_speedup": med(c_nx) / max(med(c_cs), 1e-9) if c_nx else None,
               "independent_ucs_median_s": med(t_ucs),
               "queries": args.queries, "solved": solved, "cost_mismatches": mism if old else None,
               "unique_paths": unique if old else None, "unique_path_mismatches": path_mism if old else None,
               "independent_cost_mismatches": ucs_mism if t_ucs else None,
               "quality_costs": {"solved": q_solved, "cost_mismatches": q_mism, "unique_paths": q_unique,
                                 "unique_path_mismatches": q_path_mism} if old else None}
        rows.append(row)
        f = lambda v, k=1.0, d="8.2f": "-" if v is None else format(v * k, d)  # noqa: E731
        print(f"{n:7d} states {row['arcs']:7d} arcs: build {f(row['old_build_s'])} -> {f(t_new)} s "
              f"({f(row['old_build_cpu_s'])} -> {f(c_new)} s CPU, same: {row['same_graph']}), query "
              f"{f(row['networkx_query_median_s'], 1e3)} -> {f(row['csgraph_query_median_s'], 1e3)} ms "
              f"({f(row['networkx_query_cpu_median_s'], 1e3)} -> {f(row['csgraph_query_cpu_median_s'], 1e3)} ms CPU); "
              f"{solved}/{args.queries} solved, {mism} cost mismatches, "
              f"{path_mism}/{unique} unique-path mismatches, UCS {f(row['independent_ucs_median_s'], 1e3)} ms; "
              f"quality costs: {q_mism} cost and {q_path_mism}/{q_unique} unique-path mismatches", flush=True)
        del G, view
    out = {"benchmark": "handoff_planning", "rows": rows,
           "loglog_slope_vs_arcs": {k: slope(rows, "arcs", k) for k in
                                    ("old_build_cpu_s", "new_build_cpu_s", "networkx_query_cpu_median_s",
                                     "csgraph_query_cpu_median_s")},
           "targets_at_1e5_states": {"build_s": 5.0, "query_median_s": 0.1}}
    path = write_benchmark("handoff_planning", out, duration_s=time.perf_counter() - t_run)
    print(f"log-log slopes vs arcs: {out['loglog_slope_vs_arcs']}; wrote {path}")
    return out


if __name__ == "__main__":
    main()
