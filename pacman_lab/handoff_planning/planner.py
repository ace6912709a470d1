"""High-level planning on the semantic graph (A.6 Sec. IV-C) and IK-driven re-planning (Sec. IV-D).

Dijkstra's algorithm [16] (networkx) finds the minimum-cost path from the initial state
``S_i`` to the target state ``S_t``. As in the original planner, an arc whose Cartesian
conversion fails (no inverse-kinematics solution for the arms involved) is removed from the
graph and Dijkstra runs again (:func:`plan_with_feasibility`).

Two engines answer the same query: networkx's Dijkstra (the chapter's small graphs, whose
tie-breaking the figures show) and, from :data:`CSGRAPH_MIN_STATES` states on, the compiled
Dijkstra of ``scipy.sparse.csgraph`` on the graph's weight matrix (:func:`graph.sparse_view`,
kept from the build): tens of ms instead of seconds at 10^5 states. Both return a minimum-cost
path; where several paths tie, they may return different ones.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Literal

import networkx as nx
import numpy as np
from scipy.sparse import csgraph

from . import graph
from .graph import State

# From this many states on, "auto" queries scipy's compiled Dijkstra: the figures' graphs (21
# states) keep networkx's tie-breaking, and a query on a few thousand states already takes
# networkx tens of ms.
CSGRAPH_MIN_STATES = 2_000
Engine = Literal["auto", "networkx", "csgraph"]


class NoPathError(RuntimeError):
    """No sequence of arcs joins the start and target states."""


@dataclass
class Plan:
    states: list[State]
    cost: float
    arc_types: list[int] = field(default_factory=list)  # 1 = move, 2 = grasp transition
    removed_arcs: list[tuple[State, State]] = field(default_factory=list)  # by re-planning
    replans: int = 0

    @property
    def n_transitions(self) -> int:
        return sum(1 for t in self.arc_types if t == 2)

    def uses_intermediate(self, end_effector: int) -> bool:
        """True if ``end_effector`` holds the object somewhere strictly inside the plan."""
        return any(s.e == end_effector for s in self.states[1:-1])

    def to_dict(self) -> dict:
        return {
            "states": [list(s) for s in self.states],
            "cost": self.cost,
            "arc_types": self.arc_types,
            "removed_arcs": [[list(a), list(b)] for a, b in self.removed_arcs],
            "replans": self.replans,
        }


def _check_states(G: nx.DiGraph, start: State, target: State) -> None:
    for name, s in (("start", start), ("target", target)):
        if s not in G:
            raise NoPathError(f"{name} state {State(*s)} is not a node of the graph")


def _use_csgraph(G: nx.DiGraph, engine: Engine) -> bool:
    if engine not in ("auto", "networkx", "csgraph"):
        raise ValueError(f"unknown engine {engine!r}: choose auto, networkx or csgraph")
    return engine == "csgraph" or (engine == "auto" and G.number_of_nodes() >= CSGRAPH_MIN_STATES)


def _walk(pred: np.ndarray, first: int, last: int) -> list[int]:
    """Indices ``first ... last`` following ``pred`` (csgraph's -9999 = none) from ``first``."""
    path = [first]
    while path[-1] != last:
        path.append(int(pred[path[-1]]))
    return path


def _plan_csgraph(G: nx.DiGraph, start: State, target: State, move_object: bool,
                  matrix=None) -> tuple[float, list[State]]:
    """Cost and states of a minimum-cost path by ``csgraph.dijkstra`` (one single-source search;
    ``matrix``: the weight matrix with some arcs removed, else the view's own)."""
    view = graph.sparse_view(G)
    M = view.matrix if matrix is None else matrix
    i, j = view.index[start], view.index[target]
    if move_object and start == target:
        # one search on the reversed graph gives every successor's cost back to the target
        MT = view.transposed if matrix is None else M.T.tocsr()
        d, nxt = csgraph.dijkstra(MT, directed=True, indices=j, return_predecessors=True)
        best = None
        row = slice(M.indptr[i], M.indptr[i + 1])
        for k, w in zip(M.indices[row].tolist(), M.data[row].tolist()):
            if np.isfinite(d[k]) and (best is None or d[k] + w < best[0]):
                best = (float(d[k] + w), k)
        if best is None:
            raise NoPathError(f"no path from {start} back to itself through another state")
        return best[0], [start] + [view.states[k] for k in _walk(nxt, best[1], j)]
    d, pred = csgraph.dijkstra(M, directed=True, indices=i, return_predecessors=True)
    if not np.isfinite(d[j]):
        raise NoPathError(f"no path from {start} to {target}")
    return float(d[j]), [view.states[k] for k in reversed(_walk(pred, j, i))]


def plan(G: nx.DiGraph, start: State, target: State, move_object: bool = False, engine: Engine = "auto") -> Plan:
    """Dijkstra shortest path ``start -> target``; :class:`NoPathError` names both states.

    ``engine``: ``networkx``, ``csgraph`` (scipy's compiled Dijkstra on the weight matrix), or
    ``auto`` (csgraph from :data:`CSGRAPH_MIN_STATES` states on). Same cost either way.

    ``move_object``: the plan must take the object up even if ``start == target``. The semantic
    state does not see where in its workspace the object lies (Sec. IV-B), so putting an object
    back onto its target pose from a few cm away (the execution monitor's re-place, beyond the
    paper) is the same state at both ends: the plan is then the cheapest cycle, one arc to a
    successor and Dijkstra back."""
    start, target = State(*start), State(*target)
    _check_states(G, start, target)
    if _use_csgraph(G, engine):
        cost, path = _plan_csgraph(G, start, target, move_object)
    elif move_object and start == target:
        best = None
        for n in G.successors(start):
            try:
                c, path = nx.single_source_dijkstra(G, n, target, weight="weight")
            except nx.NetworkXNoPath:
                continue
            c += G.edges[start, n]["weight"]
            if best is None or c < best[0]:
                best = (c, [start, *path])
        if best is None:
            raise NoPathError(f"no path from {start} back to itself through another state")
        cost, path = best
    else:
        try:
            cost, path = nx.single_source_dijkstra(G, start, target, weight="weight")
        except nx.NetworkXNoPath:
            raise NoPathError(f"no path from {start} to {target}") from None
    return _as_plan(G, cost, path)


def _as_plan(G: nx.DiGraph, cost: float, path: list[State]) -> Plan:
    return Plan(list(path), float(cost), [G.edges[a, b]["type"] for a, b in zip(path[:-1], path[1:])])


def plan_with_feasibility(
    G: nx.DiGraph,
    start: State,
    target: State,
    arc_feasible: Callable[[State, State], bool],
    max_replans: int = 100,
    engine: Engine = "auto",
) -> Plan:
    """Plan, check every arc with ``arc_feasible`` (e.g. IK of Sec. IV-D), remove failing arcs, repeat.

    Leaves ``G`` unchanged (networkx: works on a copy; csgraph: removes the arcs from a copy of
    the weight matrix). Raises :class:`NoPathError` once no feasible path remains.
    """
    sparse_engine = _use_csgraph(G, engine)
    H = None if sparse_engine else G.copy()
    M = graph.sparse_view(G).matrix.copy() if sparse_engine else None
    removed: list[tuple[State, State]] = []
    checked: dict[tuple[State, State], bool] = {}
    for k in range(max_replans + 1):
        try:
            if sparse_engine:
                start, target = State(*start), State(*target)
                _check_states(G, start, target)
                p = _as_plan(G, *_plan_csgraph(G, start, target, False, matrix=M))
            else:
                p = plan(H, start, target, engine="networkx")
        except NoPathError as err:
            raise NoPathError(f"{err} after removing {len(removed)} infeasible arcs") from None
        bad = None
        for a, b in zip(p.states[:-1], p.states[1:]):
            if (a, b) not in checked:
                checked[(a, b)] = bool(arc_feasible(a, b))
            if not checked[(a, b)]:
                bad = (a, b)
                break
        if bad is None:
            p.removed_arcs, p.replans = removed, k
            return p
        if sparse_engine:
            index = graph.sparse_view(G).index
            M[index[bad[0]], index[bad[1]]] = 0.0
            M.eliminate_zeros()  # an explicit zero would be a free arc for csgraph
        else:
            H.remove_edge(*bad)
        removed.append(bad)
    raise NoPathError(f"no feasible path from {State(*start)} to {State(*target)} within {max_replans} re-plans")
