"""High-level planning on the semantic graph (A.6 Sec. IV-C) and IK-driven re-planning (Sec. IV-D).

Dijkstra's algorithm [16] (networkx) finds the minimum-cost path from the initial state
``S_i`` to the target state ``S_t``. As in the original planner, an arc whose Cartesian
conversion fails (no inverse-kinematics solution for the arms involved) is removed from the
graph and Dijkstra runs again (:func:`plan_with_feasibility`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import networkx as nx

from .graph import State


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


def plan(G: nx.DiGraph, start: State, target: State, move_object: bool = False) -> Plan:
    """Dijkstra shortest path ``start -> target``; :class:`NoPathError` names both states.

    ``move_object``: the plan must take the object up even if ``start == target``. The semantic
    state does not see where in its workspace the object lies (Sec. IV-B), so putting an object
    back onto its target pose from a few cm away (the execution monitor's re-place, beyond the
    paper) is the same state at both ends: the plan is then the cheapest cycle, one arc to a
    successor and Dijkstra back."""
    start, target = State(*start), State(*target)
    _check_states(G, start, target)
    if move_object and start == target:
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
    return Plan(list(path), float(cost), [G.edges[a, b]["type"] for a, b in zip(path[:-1], path[1:])])


def plan_with_feasibility(
    G: nx.DiGraph,
    start: State,
    target: State,
    arc_feasible: Callable[[State, State], bool],
    max_replans: int = 100,
) -> Plan:
    """Plan, check every arc with ``arc_feasible`` (e.g. IK of Sec. IV-D), remove failing arcs, repeat.

    Works on a copy of ``G``. Raises :class:`NoPathError` once no feasible path remains.
    """
    H = G.copy()
    removed: list[tuple[State, State]] = []
    checked: dict[tuple[State, State], bool] = {}
    for k in range(max_replans + 1):
        try:
            p = plan(H, start, target)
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
        H.remove_edge(*bad)
        removed.append(bad)
    raise NoPathError(f"no feasible path from {State(*start)} to {State(*target)} within {max_replans} re-plans")
