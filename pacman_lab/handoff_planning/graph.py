"""The semantic graph of A.6 Sec. IV-A (Fig. 5).

A node is a state ``S(e, g, w)``: end-effector ``e`` holds the object with grasp ``g`` in
workspace ``w`` (one node per grasp and per workspace its end-effector reaches). Arcs:

1. ``S(e, g, w_i) -> S(e, g, w_j)``: same grasp, ``w_i`` and ``w_j`` adjacent, ``e`` movable
   (both directions; dashed in Fig. 5), weight ``type1`` (default 1, as the original planner);
2. ``S(e_i, g_k, w) -> S(e_j, g_l, w)``: a listed grasp transition ``g_k -> g_l`` inside one
   workspace both end-effectors reach (solid in Fig. 5), weight ``type2`` (default 2).

Beyond the paper (its Sec. VII future work), :class:`ArcCosts` can add a penalty for low
grasp quality and scale type-2 arcs by the stored transition cost.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import networkx as nx
import numpy as np

from .database import Snapshot


class State(NamedTuple):
    """``S(e, g, w)``: end-effector id, grasp id, workspace id."""

    e: int
    g: int
    w: int

    def __str__(self) -> str:
        return f"S(e{self.e}, g{self.g}, w{self.w})"


@dataclass(frozen=True)
class ArcCosts:
    """Arc weights. Defaults reproduce the original planner (1 and 2, Sec. IV-A).

    ``quality``: extra cost ``quality * (1 - Q_g)`` on every arc entering a state with grasp
    ``g`` of quality ``Q_g`` (ours: Sec. VII asks for quality-aware costs);
    ``use_transition_cost``: multiply ``type2`` by the stored ``Grasp_transitions.Cost``.
    """

    type1: float = 1.0
    type2: float = 2.0
    quality: float = 0.0
    use_transition_cost: bool = False

    def __post_init__(self):
        if not (self.type1 > 0 and self.type2 > 0 and self.quality >= 0):
            raise ValueError(f"arc weights must be positive (type1={self.type1}, type2={self.type2}, quality={self.quality})")


def build_graph(db: Snapshot, costs: ArcCosts = ArcCosts(), object_id: int | None = None) -> nx.DiGraph:
    """The directed graph of states and arcs (Sec. IV-A) for one object's grasps."""
    G = nx.DiGraph()
    grasps = {g.id: g for g in db.grasps.values() if object_id is None or g.object_id == object_id}
    by_ee_ws: dict[tuple[int, int], list[int]] = {}
    for g in grasps.values():
        for w in sorted(db.reachability.get(g.end_effector_id, ())):
            s = State(g.end_effector_id, g.id, w)
            ee = db.end_effectors[g.end_effector_id]
            G.add_node(s, ee=ee.name, movable=ee.movable, grasp=g.name, workspace=db.workspaces[w].name)
            by_ee_ws.setdefault((g.end_effector_id, w), []).append(g.id)

    def enter_penalty(gid: int) -> float:
        return costs.quality * (1.0 - grasps[gid].quality)

    # type 1: same grasp, adjacent workspaces, movable end-effector, both ways
    for s in list(G.nodes):
        if not db.end_effectors[s.e].movable:
            continue
        for w2 in db.reachability[s.e]:
            if w2 != s.w and db.adjacent(s.w, w2):
                G.add_edge(s, State(s.e, s.g, w2), weight=costs.type1 + enter_penalty(s.g), type=1)
    # type 2: listed transition inside one workspace reached by both end-effectors
    for t in db.transitions:
        if t.source not in grasps or t.target not in grasps:
            continue
        ea, eb = grasps[t.source].end_effector_id, grasps[t.target].end_effector_id
        for w in db.reachability[ea] & db.reachability[eb]:
            wgt = costs.type2 * (t.cost if costs.use_transition_cost else 1.0) + enter_penalty(t.target)
            G.add_edge(State(ea, t.source, w), State(eb, t.target, w), weight=wgt, type=2, transition=t.type)
    return G


# ------------------------------------------------------------------------------------------
# Fig. 5 drawing
# ------------------------------------------------------------------------------------------
EE_COLOURS = {"table": "red", "left": "cyan", "right": "green"}  # Fig. 5 caption
_FALLBACK = ("orange", "violet", "gold", "grey", "brown")


def ee_colour(name: str, index: int = 0) -> str:
    for key, c in EE_COLOURS.items():
        if key in name.lower():
            return c
    return _FALLBACK[index % len(_FALLBACK)]


def grasp_letter(name: str) -> str:
    """T, B or S from the grasp name (Fig. 5 labels); else the first letter."""
    for word, letter in (("top", "T"), ("bottom", "B"), ("side", "S")):
        if word in name.lower():
            return letter
    return name[:1].upper()


def layout(G: nx.DiGraph, db: Snapshot) -> dict[State, tuple[float, float]]:
    """Workspaces left to right (columns), end-effectors stacked, grasps in rows within each."""
    ws = sorted(db.workspaces)
    ees = sorted(db.end_effectors, key=lambda e: (db.end_effectors[e].movable, e))
    pos = {}
    row = 0.0
    for e in ees:
        gids = sorted({s.g for s in G.nodes if s.e == e})
        for k, g in enumerate(gids):
            for s in G.nodes:
                if s.e == e and s.g == g:
                    # stagger grasps so that arcs inside one workspace stay visible
                    pos[s] = (ws.index(s.w) * 3.0 + 0.5 * (k - (len(gids) - 1) / 2), -(row + k))
        row += len(gids) + 1.0
    return pos


def draw_graph(G: nx.DiGraph, db: Snapshot, ax=None, path: list[State] | None = None,
               endpoints: tuple[State, State] | None = None, title: str | None = None):
    """Fig. 5 conventions: one colour per end-effector (left cyan, right green, table red),
    T/B/S labels, type-1 arcs dashed and type-2 arcs solid. ``path`` (red) and ``endpoints``
    (blue rings) reproduce Figs. 6-8."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(9, 6))
    pos = layout(G, db)
    ee_index = {e: k for k, e in enumerate(sorted(db.end_effectors))}
    colours = [ee_colour(db.end_effectors[s.e].name, ee_index[s.e]) for s in G.nodes]
    e1 = [(u, v) for u, v, d in G.edges(data=True) if d["type"] == 1]
    e2 = [(u, v) for u, v, d in G.edges(data=True) if d["type"] == 2]
    nx.draw_networkx_edges(G, pos, edgelist=e1, ax=ax, style="dashed", alpha=0.5, arrows=False, width=0.8)
    nx.draw_networkx_edges(G, pos, edgelist=e2, ax=ax, style="solid", alpha=0.25, arrows=False, width=0.6)
    if path:
        pe = list(zip(path[:-1], path[1:]))
        nx.draw_networkx_edges(G, pos, edgelist=pe, ax=ax, edge_color="red", width=2.5, arrows=True,
                               arrowsize=14, connectionstyle="arc3,rad=0.15")
    nx.draw_networkx_nodes(G, pos, ax=ax, node_color=colours, node_size=420, edgecolors="black", linewidths=0.6)
    if endpoints:
        nx.draw_networkx_nodes(G, pos, nodelist=list(endpoints), ax=ax, node_color="none", node_size=800,
                               edgecolors="blue", linewidths=2.5)
    nx.draw_networkx_labels(G, pos, {s: grasp_letter(db.grasps[s.g].name) for s in G.nodes}, ax=ax, font_size=9)
    ws = sorted(db.workspaces)
    ymin = min(p[1] for p in pos.values()) - 0.8
    for k, w in enumerate(ws):
        ax.text(k * 3.0, ymin, db.workspaces[w].name, ha="center", va="top", fontsize=10)
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], marker="o", ls="", color=ee_colour(db.end_effectors[e].name, ee_index[e]),
                      markeredgecolor="k", label=db.end_effectors[e].name) for e in sorted(db.end_effectors)]
    handles += [Line2D([], [], ls="--", color="k", label="type 1: change workspace"),
                Line2D([], [], ls="-", color="k", label="type 2: grasp transition")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)
    ax.set_title(title or f"Semantic graph: {G.number_of_nodes()} states, {G.number_of_edges()} arcs")
    ax.set_axis_off()
    ax.set_ylim(ymin - 0.8, 1.0)
    return ax
