"""A.6 at scale: the vectorised graph build equals the rule-by-rule one, and scipy's compiled
Dijkstra answers as networkx's does (costs; paths where the minimum is unique)."""
from __future__ import annotations

import dataclasses

import networkx as nx
import numpy as np
import pytest

from pacman_lab.handoff_planning import builders, graph, planner
from pacman_lab.handoff_planning.database import Transition
from pacman_lab.handoff_planning.graph import ArcCosts, State

TABLE = builders.TABLE
QUALITY_COSTS = ArcCosts(type1=1.5, type2=2.5, quality=3.0, use_transition_cost=True)  # non-integer weights


def mid_snapshot(seed: int = 0):
    """About 2,500 states and 10^4 arcs: the benchmark's generator at a size the reference builds fast."""
    rng = np.random.default_rng(seed)
    return builders.random_snapshot(rng, n_workspaces=25, n_end_effectors=5, grasps_per_ee=25,
                                    p_transition=4 / 125, p_reach=0.8)


def assert_same_graph(A: nx.DiGraph, B: nx.DiGraph) -> None:
    """Same nodes, arcs and attributes, in the same insertion order (which fixes networkx's ties)."""
    assert list(A.nodes(data=True)) == list(B.nodes(data=True))
    assert list(A.edges(data=True)) == list(B.edges(data=True))
    assert all(list(A.pred[v]) == list(B.pred[v]) for v in A)
    assert A.graph == B.graph == {}  # nothing extra in the graph attributes either


@pytest.fixture(scope="module")
def mid():
    snap = mid_snapshot()
    return snap, graph.build_graph(snap)


# ------------------------------------------------------------------------------- the build
@pytest.mark.parametrize("costs", [ArcCosts(), QUALITY_COSTS], ids=["default", "quality"])
def test_vectorised_build_equals_reference_on_a_mid_size_database(costs):
    snap = mid_snapshot(1)
    G = graph.build_graph(snap, costs)
    assert G.number_of_nodes() > 2000 and G.number_of_edges() > 5000
    assert_same_graph(G, graph.build_graph_reference(snap, costs))
    # and the kept weight matrix is the graph's
    view = graph.sparse_view(G)
    assert view.states == list(G.nodes)
    assert (view.matrix != graph.SparseView.from_graph(G).matrix).nnz == 0


@pytest.mark.parametrize("seed", range(12))
def test_vectorised_build_equals_reference_on_corner_cases(seed):
    rng = np.random.default_rng(100 + seed)
    snap = builders.random_snapshot(rng, n_workspaces=int(rng.integers(1, 7)), n_end_effectors=int(rng.integers(2, 6)),
                                    grasps_per_ee=int(rng.integers(0, 4)), p_transition=0.4, p_reach=0.5)
    if snap.transitions:  # a repeated transition: first position, last record (as add_edge updates)
        t = snap.transitions[0]
        snap.transitions.append(dataclasses.replace(t, cost=t.cost + 1.0))
    snap.adjacency |= {(b, a) for a, b in snap.adjacency}  # reversed pairs: Snapshot.adjacent ignores them
    if seed % 3 == 0 and snap.grasps:  # a second object: filtering by object_id
        g = next(iter(snap.grasps.values()))
        snap.grasps[999] = dataclasses.replace(g, id=999, object_id=2, name="other")
        snap.transitions.append(Transition(999, g.id, "handoff", 1.0))
    for costs in (ArcCosts(), QUALITY_COSTS):
        for obj in (None, 1, 2):
            assert_same_graph(graph.build_graph(snap, costs, obj), graph.build_graph_reference(snap, costs, obj))


def test_fig4_graph_and_plans_unchanged():
    """Figs 5, 7 and 8: the graph and plans of the rule-by-rule build and networkx's Dijkstra
    (the states below are what the chapter showed before the vectorised build)."""
    snap = builders.fig4_snapshot()
    G = graph.build_graph(snap)
    assert_same_graph(G, graph.build_graph_reference(snap))
    assert (G.number_of_nodes(), G.number_of_edges()) == (21, 64)
    fig7 = planner.plan(G, State(1, 3, 3), State(1, 3, 1))
    assert [tuple(s) for s in fig7.states] == [(1, 3, 3), (3, 7, 3), (3, 7, 2), (2, 5, 2), (2, 5, 1), (1, 3, 1)]
    assert (fig7.cost, fig7.arc_types) == (8.0, [2, 1, 2, 1, 2])
    fig8 = planner.plan(G, State(1, 2, 3), State(1, 2, 1))  # a tie: TopTable (g1) in w2 is the one shown
    assert [tuple(s) for s in fig8.states] == [(1, 2, 3), (3, 8, 3), (3, 8, 2), (1, 1, 2), (2, 5, 2), (2, 5, 1), (1, 2, 1)]
    assert (fig8.cost, fig8.arc_types) == (10.0, [2, 1, 2, 2, 1, 2])
    cycle = planner.plan(G, State(1, 2, 1), State(1, 2, 1), move_object=True)
    assert [tuple(s) for s in cycle.states] == [(1, 2, 1), (2, 5, 1), (1, 2, 1)] and cycle.cost == 4.0
    db = dataclasses.replace(snap, grasps=dict(snap.grasps))
    db.grasps[1] = dataclasses.replace(db.grasps[1], quality=0.1)
    costs = ArcCosts(quality=5.0)
    assert_same_graph(graph.build_graph(db, costs), graph.build_graph_reference(db, costs))
    q = planner.plan(graph.build_graph(db, costs), State(1, 2, 3), State(1, 2, 1))
    assert [tuple(s) for s in q.states] == [(1, 2, 3), (3, 8, 3), (3, 8, 2), (1, 2, 2), (2, 5, 2), (2, 5, 1), (1, 2, 1)]


# ------------------------------------------------------------------------------- the queries
def n_min_paths(G: nx.DiGraph, s: State, t: State, tol: float = 1e-9) -> int:
    """Number of minimum-cost ``s -> t`` paths, capped at 2 (counted on the tight arcs)."""
    d = nx.single_source_dijkstra_path_length(G, s)
    if t not in d:
        return 0
    count = {s: 1}
    # arc weights are > 0, so increasing distance orders the tight arcs topologically
    for v in sorted((v for v in d if d[v] <= d[t] + tol and v != s), key=d.get):
        count[v] = min(2, sum(count.get(u, 0) for u, _, w in G.in_edges(v, data="weight")
                              if u in d and abs(d[u] + w - d[v]) < tol))
    return count[t]


def path_cost(G: nx.DiGraph, states: list[State]) -> float:
    return sum(G.edges[a, b]["weight"] for a, b in zip(states[:-1], states[1:]))


@pytest.mark.parametrize("costs", [ArcCosts(), QUALITY_COSTS], ids=["default", "quality"])
def test_csgraph_answers_as_networkx_on_random_queries(costs):
    snap = mid_snapshot(2)
    G = graph.build_graph(snap, costs)
    nodes = list(G)
    rng = np.random.default_rng(7)
    tally = {"unreachable": 0, "unique": 0, "tied": 0}
    for _ in range(150):
        s, t = (nodes[i] for i in rng.integers(0, len(nodes), 2))
        try:
            ref = planner.plan(G, s, t, engine="networkx")
        except planner.NoPathError:
            with pytest.raises(planner.NoPathError, match=r"^no path from"):
                planner.plan(G, s, t, engine="csgraph")
            tally["unreachable"] += 1
            continue
        got = planner.plan(G, s, t, engine="csgraph")
        # integer weights sum exactly; others may differ in the last bit between tied paths
        assert got.cost == ref.cost if costs == ArcCosts() else abs(got.cost - ref.cost) < 1e-9
        assert got.states[0] == s and got.states[-1] == t
        assert abs(path_cost(G, got.states) - got.cost) < 1e-9  # a path of G, of the cost it claims
        assert got.arc_types == [G.edges[a, b]["type"] for a, b in zip(got.states[:-1], got.states[1:])]
        if n_min_paths(G, s, t) == 1:
            assert got.states == ref.states
            tally["unique"] += 1
        else:
            tally["tied"] += 1
    assert tally["unique"] >= 5 and tally["unreachable"] >= 5, tally
    if costs == ArcCosts():  # integer weights: many ties, where the two engines may pick different paths
        assert tally["tied"] >= 5, tally


def test_csgraph_cheapest_cycle_equals_networkx(mid):
    _, G = mid
    nodes = list(G)
    rng = np.random.default_rng(3)
    found = 0
    for i in rng.integers(0, len(nodes), 30):
        s = nodes[i]
        try:
            ref = planner.plan(G, s, s, move_object=True, engine="networkx")
        except planner.NoPathError:
            with pytest.raises(planner.NoPathError, match="back to itself"):
                planner.plan(G, s, s, move_object=True, engine="csgraph")
            continue
        found += 1
        got = planner.plan(G, s, s, move_object=True, engine="csgraph")
        assert got.cost == ref.cost and got.states[0] == got.states[-1] == s and len(got.states) >= 3
        assert path_cost(G, got.states) == got.cost
    assert found >= 10


def test_csgraph_replanning_reaches_the_feasible_optimum_and_leaves_the_graph(mid):
    _, G = mid
    before = G.number_of_edges()

    def feasible(a: State, b: State) -> bool:  # hand-to-hand handoffs fail in odd workspaces
        return not (a.e != TABLE and b.e != TABLE and a.e != b.e and a.w % 2 == 1)

    H = G.copy()
    H.remove_edges_from([(a, b) for a, b in G.edges if not feasible(a, b)])
    nodes = list(G)
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(40):
        s, t = (nodes[i] for i in rng.integers(0, len(nodes), 2))
        try:
            best = planner.plan(H, s, t, engine="networkx").cost
        except planner.NoPathError:
            continue
        for engine in ("networkx", "csgraph"):
            p = planner.plan_with_feasibility(G, s, t, feasible, max_replans=500, engine=engine)
            assert p.cost == best
            assert all(feasible(a, b) for a, b in zip(p.states[:-1], p.states[1:]))
            assert all(not feasible(a, b) for a, b in p.removed_arcs) and len(p.removed_arcs) == p.replans
        checked += 1
    assert checked >= 10 and G.number_of_edges() == before


def test_edited_graphs_get_a_new_matrix(mid):
    """A copy, or a graph whose arcs changed, is not searched on the matrix of the build."""
    snap, _ = mid
    G = graph.build_graph(snap)
    nodes = list(G)
    rng = np.random.default_rng(5)
    while True:
        s, t = (nodes[i] for i in rng.integers(0, len(nodes), 2))
        if s != t and nx.has_path(G, s, t):
            break
    first = planner.plan(G, s, t, engine="csgraph")
    arc = (first.states[0], first.states[1])
    H = G.copy()
    H.remove_edge(*arc)
    for X in (H, G):  # the copy, then the original edited in place
        if X is G:
            G.remove_edge(*arc)
        try:
            ref = planner.plan(X, s, t, engine="networkx").cost
        except planner.NoPathError:
            ref = None
        try:
            p = planner.plan(X, s, t, engine="csgraph")
        except planner.NoPathError:
            assert ref is None
            continue
        assert arc not in set(zip(p.states[:-1], p.states[1:])) and p.cost == ref


def test_auto_engine_picks_networkx_for_small_graphs_and_csgraph_for_large(mid, monkeypatch):
    _, G = mid
    fig = graph.build_graph(builders.fig4_snapshot())
    calls = []
    real = planner._plan_csgraph
    monkeypatch.setattr(planner, "_plan_csgraph", lambda *a, **k: calls.append(len(a[0])) or real(*a, **k))
    planner.plan(fig, State(1, 3, 3), State(1, 3, 1))
    assert calls == []
    s = next(iter(G))
    planner.plan(G, s, s)
    assert calls == [G.number_of_nodes()] and G.number_of_nodes() >= planner.CSGRAPH_MIN_STATES
    with pytest.raises(ValueError, match="unknown engine 'lemon'"):
        planner.plan(G, s, s, engine="lemon")
