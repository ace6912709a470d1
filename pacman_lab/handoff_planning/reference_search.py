"""Independent searches to check the Dijkstra plans (no networkx, no graph object).

Successors are computed straight from the database tables by re-reading the arc rules of
Sec. IV-A, so a bug in :func:`graph.build_graph` or in the planner does not hide itself.

* :func:`uniform_cost` - textbook uniform-cost search with a binary heap; returns the cost of
  every settled state from the start (used to check a plan step by step: every prefix of an
  optimal plan must be optimal).
* :func:`bfs_cost` - breadth-first search on the graph with every integer-weight arc split
  into unit arcs (the classical reduction), for integer weights only.
"""
from __future__ import annotations

import heapq
from collections import deque

from .database import Snapshot
from .graph import ArcCosts, State


def successors(db: Snapshot, s: State, costs: ArcCosts = ArcCosts()) -> list[tuple[State, float]]:
    out = []
    g = db.grasps[s.g]
    ee = db.end_effectors[s.e]

    def pen(gid):
        return costs.quality * (1.0 - db.grasps[gid].quality)

    if ee.movable:
        for (a, b) in db.adjacency:
            for w1, w2 in ((a, b), (b, a)):
                if w1 == s.w and w2 in db.reachability[s.e]:
                    out.append((State(s.e, s.g, w2), costs.type1 + pen(s.g)))
    for t in db.transitions:
        if t.source != g.id or t.target not in db.grasps:
            continue
        e2 = db.grasps[t.target].end_effector_id
        if s.w in db.reachability[e2] and s.w in db.reachability[s.e]:
            c = costs.type2 * (t.cost if costs.use_transition_cost else 1.0) + pen(t.target)
            out.append((State(e2, t.target, s.w), c))
    return out


def uniform_cost(db: Snapshot, start: State, costs: ArcCosts = ArcCosts()) -> dict[State, float]:
    """Cost of the cheapest path from ``start`` to every reachable state."""
    start = State(*start)
    dist: dict[State, float] = {}
    heap = [(0.0, 0, start)]
    tie = 1
    while heap:
        d, _, s = heapq.heappop(heap)
        if s in dist:
            continue
        dist[s] = d
        for n, c in successors(db, s, costs):
            if n not in dist:
                heapq.heappush(heap, (d + c, tie, n))
                tie += 1
    return dist


def bfs_cost(db: Snapshot, start: State, target: State, costs: ArcCosts = ArcCosts()) -> float | None:
    """Shortest path cost by BFS on unit-subdivided arcs (integer weights only); None if unreachable."""
    start, target = State(*start), State(*target)
    # nodes of the subdivided graph: a state, or (arc, k) for the k-th interior point of an arc
    dist = {start: 0}
    q = deque([start])
    while q:
        u = q.popleft()
        if u == target:
            return float(dist[u])
        if isinstance(u, State):
            nexts = []
            for v, c in successors(db, u, costs):
                n = int(round(c))
                if abs(c - n) > 1e-9 or n < 1:
                    raise ValueError(f"bfs_cost needs positive integer weights, got {c}")
                nexts.append(v if n == 1 else ("mid", u, v, 1, n))
        else:
            _, a, b, k, n = u
            nexts = [b if k + 1 == n else ("mid", a, b, k + 1, n)]
        for v in nexts:
            if v not in dist:
                dist[v] = dist[u] + 1
                q.append(v)
    return None


def check_plan_stepwise(db: Snapshot, states: list[State], cost: float, costs: ArcCosts = ArcCosts(),
                        tol: float = 1e-9) -> list[str]:
    """Problems found when replaying a plan against the independent search ([] = plan verified).

    Checks: each step is an arc of the rules; the step costs add up to ``cost``; each prefix
    cost equals the independent optimal cost to that state; the total equals the optimum.
    """
    problems = []
    dist = uniform_cost(db, states[0], costs)
    acc = 0.0
    for k, (a, b) in enumerate(zip(states[:-1], states[1:])):
        step = [c for n, c in successors(db, a, costs) if n == b]
        if not step:
            problems.append(f"step {k}: {a} -> {b} is not an arc")
            continue
        acc += min(step)
        if abs(dist.get(b, float("inf")) - acc) > tol:
            problems.append(f"step {k}: cost to {b} is {acc}, independent optimum {dist.get(b)}")
    if abs(acc - cost) > tol:
        problems.append(f"plan cost {cost} differs from the sum of its steps {acc}")
    if abs(dist.get(states[-1], float("inf")) - cost) > tol:
        problems.append(f"plan cost {cost} is not the optimum {dist.get(states[-1])}")
    return problems
