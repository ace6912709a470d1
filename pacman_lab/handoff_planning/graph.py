"""The semantic graph of A.6 Sec. IV-A (Fig. 5).

A node is a state ``S(e, g, w)``: end-effector ``e`` holds the object with grasp ``g`` in
workspace ``w`` (one node per grasp and per workspace its end-effector reaches). Arcs:

1. ``S(e, g, w_i) -> S(e, g, w_j)``: same grasp, ``w_i`` and ``w_j`` adjacent, ``e`` movable
   (both directions; dashed in Fig. 5), weight ``type1`` (default 1, as the original planner);
2. ``S(e_i, g_k, w) -> S(e_j, g_l, w)``: a listed grasp transition ``g_k -> g_l`` inside one
   workspace both end-effectors reach (solid in Fig. 5), weight ``type2`` (default 2).

Beyond the paper (its Sec. VII future work), :class:`ArcCosts` can add a penalty for low
grasp quality and scale type-2 arcs by the stored transition cost.

Two constructions give the same graph: :func:`build_graph_reference` states the two rules as
loops over states (the definition, readable, slow), :func:`build_graph` computes the same
states and arcs with numpy over the snapshot's tables (:func:`graph_arrays`, seconds at 10^5
states) and keeps the arc-weight matrix beside the networkx graph (:func:`sparse_view`) for the
compiled Dijkstra of :mod:`.planner`.
"""
from __future__ import annotations

import gc
from dataclasses import dataclass
from typing import NamedTuple

import networkx as nx
import numpy as np
from scipy import sparse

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


def build_graph_reference(db: Snapshot, costs: ArcCosts = ArcCosts(), object_id: int | None = None) -> nx.DiGraph:
    """The directed graph of states and arcs (Sec. IV-A), written out rule by rule.

    The definition :func:`build_graph` is tested against (same nodes, arcs, weights and
    insertion order); it loops over states in Python, so it takes minutes at 10^5 states.
    """
    G = nx.DiGraph()
    grasps = {g.id: g for g in db.grasps.values() if object_id is None or g.object_id == object_id}
    for g in grasps.values():
        for w in sorted(db.reachability.get(g.end_effector_id, ())):
            s = State(g.end_effector_id, g.id, w)
            ee = db.end_effectors[g.end_effector_id]
            G.add_node(s, ee=ee.name, movable=ee.movable, grasp=g.name, workspace=db.workspaces[w].name)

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


@dataclass(frozen=True)
class GraphArrays:
    """The semantic graph as arrays: state ``k`` is ``S(e[k], g[k], w[k])``; arc ``j`` runs
    ``src[j] -> dst[j]`` with weight ``weight[j]`` and type ``kind[j]`` (1 or 2); for a type-2
    arc ``transition[j]`` is its ``Transition_type`` (``None`` for type 1). States and arcs are
    in the insertion order of :func:`build_graph_reference`."""

    e: np.ndarray
    g: np.ndarray
    w: np.ndarray
    src: np.ndarray
    dst: np.ndarray
    weight: np.ndarray
    kind: np.ndarray
    transition: list

    def states(self) -> list[State]:
        return list(map(State, self.e.tolist(), self.g.tolist(), self.w.tolist()))

    def matrix(self) -> sparse.csr_array:
        """``n x n`` sparse matrix of arc weights (what ``scipy.sparse.csgraph`` searches)."""
        n = len(self.e)
        return sparse.csr_array((self.weight, (self.src, self.dst)), shape=(n, n))


def _segments(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For items repeated ``counts[i]`` times: the owner ``i`` and the index within its run."""
    counts = np.asarray(counts, dtype=np.int64)
    owner = np.repeat(np.arange(len(counts)), counts)
    return owner, np.arange(len(owner)) - (np.cumsum(counts) - counts)[owner]


def graph_arrays(db: Snapshot, costs: ArcCosts = ArcCosts(), object_id: int | None = None) -> GraphArrays:
    """States and arcs of Sec. IV-A with numpy over the snapshot's tables (no loop over states).

    Python loops run only over grasps, end-effectors, end-effector pairs and transitions; the
    set iteration orders of :func:`build_graph_reference` are reproduced, so that networkx's
    Dijkstra breaks ties the same way on both graphs.
    """
    grasps = [g for g in db.grasps.values() if object_id is None or g.object_id == object_id]
    gpos = {g.id: k for k, g in enumerate(grasps)}
    g_id = np.array([g.id for g in grasps], dtype=np.int64)
    g_ee = np.array([g.end_effector_id for g in grasps], dtype=np.int64)
    g_q = np.array([g.quality for g in grasps], dtype=float)
    # rank[e][w]: position of workspace w in sorted(reach[e]), i.e. the node's offset within its grasp
    reach_sorted = {e: sorted(ws) for e, ws in db.reachability.items()}
    rank = {e: {w: r for r, w in enumerate(ws)} for e, ws in reach_sorted.items()}
    n_per_grasp = np.array([len(reach_sorted.get(e, ())) for e in g_ee.tolist()], dtype=np.int64)
    g_off = np.cumsum(n_per_grasp) - n_per_grasp
    node_grasp, node_pos = _segments(n_per_grasp)  # node_pos = rank of the node's workspace
    # per end-effector "slots" (one per reachable workspace, in sorted order)
    ees = sorted({int(e) for e in g_ee.tolist() if e in reach_sorted})
    e_slot0 = {e: 0 for e in ees}
    slot_w, slot_nbr_cnt, nbr_rank = [], [], []
    adj = {}
    for a, b in db.adjacency:
        if a < b:  # Snapshot.adjacent reads only (min, max) pairs
            adj.setdefault(a, set()).add(b)
            adj.setdefault(b, set()).add(a)
    for e in ees:
        e_slot0[e] = len(slot_w)
        movable = db.end_effectors[e].movable
        order = list(db.reachability[e])  # set order, as the reference iterates it
        for w in reach_sorted[e]:
            nb = [w2 for w2 in order if w2 in adj.get(w, ())] if movable else []
            slot_w.append(w)
            slot_nbr_cnt.append(len(nb))
            nbr_rank.extend(rank[e][w2] for w2 in nb)
    slot_w = np.array(slot_w, dtype=np.int64)
    slot_nbr_cnt = np.array(slot_nbr_cnt, dtype=np.int64)
    slot_nbr0 = np.cumsum(slot_nbr_cnt) - slot_nbr_cnt
    nbr_rank = np.array(nbr_rank, dtype=np.int64)
    e_slot0_g = np.array([e_slot0.get(e, 0) for e in g_ee.tolist()], dtype=np.int64)
    node_slot = e_slot0_g[node_grasp] + node_pos
    node_e, node_g = g_ee[node_grasp], g_id[node_grasp]
    node_w = slot_w[node_slot]

    # type 1: every node repeated once per adjacent reachable workspace of its end-effector
    k1 = slot_nbr_cnt[node_slot]
    src1, within1 = _segments(k1)
    dst1 = g_off[node_grasp[src1]] + nbr_rank[slot_nbr0[node_slot[src1]] + within1]
    w1 = costs.type1 + costs.quality * (1.0 - g_q[node_grasp[src1]])

    # type 2: a duplicated transition keeps its first position and its last record (as add_edge)
    trans = {}
    for t in db.transitions:
        if t.source in gpos and t.target in gpos:
            trans[(t.source, t.target)] = t
    trans = list(trans.values())
    pair_id, pair_ra, pair_rb, pair_cnt = {}, [], [], []
    t_pair = []
    for t in trans:
        ea, eb = grasps[gpos[t.source]].end_effector_id, grasps[gpos[t.target]].end_effector_id
        if (ea, eb) not in pair_id:
            ws = list(db.reachability[ea] & db.reachability[eb])  # the reference's iteration order
            pair_id[(ea, eb)] = len(pair_cnt)
            pair_ra.extend(rank[ea][w] for w in ws)
            pair_rb.extend(rank[eb][w] for w in ws)
            pair_cnt.append(len(ws))
        t_pair.append(pair_id[(ea, eb)])
    t_pair = np.array(t_pair, dtype=np.int64)
    pair_cnt = np.array(pair_cnt, dtype=np.int64)
    pair0 = np.cumsum(pair_cnt) - pair_cnt
    pair_ra, pair_rb = np.array(pair_ra, dtype=np.int64), np.array(pair_rb, dtype=np.int64)
    t_src = np.array([gpos[t.source] for t in trans], dtype=np.int64)
    t_tgt = np.array([gpos[t.target] for t in trans], dtype=np.int64)
    t_cost = np.array([t.cost if costs.use_transition_cost else 1.0 for t in trans], dtype=float)
    arc_t, within2 = _segments(pair_cnt[t_pair])
    flat = pair0[t_pair[arc_t]] + within2
    src2 = g_off[t_src[arc_t]] + pair_ra[flat]
    dst2 = g_off[t_tgt[arc_t]] + pair_rb[flat]
    w2 = costs.type2 * t_cost[arc_t] + costs.quality * (1.0 - g_q[t_tgt[arc_t]])
    t_type = [t.type for t in trans]

    return GraphArrays(
        e=node_e, g=node_g, w=node_w,
        src=np.concatenate([src1, src2]).astype(np.int64), dst=np.concatenate([dst1, dst2]).astype(np.int64),
        weight=np.concatenate([w1, w2]).astype(float),
        kind=np.concatenate([np.ones(len(src1), np.int8), np.full(len(src2), 2, np.int8)]),
        transition=[None] * len(src1) + [t_type[k] for k in arc_t.tolist()],
    )


def build_graph(db: Snapshot, costs: ArcCosts = ArcCosts(), object_id: int | None = None) -> nx.DiGraph:
    """The directed graph of states and arcs (Sec. IV-A) for one object's grasps.

    Equal to :func:`build_graph_reference` (nodes, arcs, attributes, insertion order), built from
    :func:`graph_arrays`; the weight matrix is kept with the graph for :func:`sparse_view`.
    """
    A = graph_arrays(db, costs, object_id)
    states = A.states()
    G = nx.DiGraph()
    # the bulk insert makes ~10^6 small dicts and tuples, none garbage: skip the cyclic GC's rescans
    gc_was_on = gc.isenabled()
    gc.disable()
    try:
        _fill(G, A, states, db)
    finally:
        if gc_was_on:
            gc.enable()
    _store(G, SparseView(G, states, A.matrix()))
    return G


def _fill(G: nx.DiGraph, A: GraphArrays, states: list[State], db: Snapshot) -> None:
    names = {e: (ee.name, ee.movable) for e, ee in db.end_effectors.items()}
    gname = {g.id: g.name for g in db.grasps.values()}
    wname = {w: ws.name for w, ws in db.workspaces.items()}
    G.add_nodes_from((s, {"ee": names[s.e][0], "movable": names[s.e][1], "grasp": gname[s.g], "workspace": wname[s.w]})
                     for s in states)
    # type-2 arcs carry their Transition_type, type-1 arcs do not (as the reference adds them)
    G.add_edges_from((states[u], states[v], {"weight": c, "type": 1} if t is None else
                      {"weight": c, "type": 2, "transition": t})
                     for u, v, c, t in zip(A.src.tolist(), A.dst.tolist(), A.weight.tolist(), A.transition))


# networkx empties a graph's __networkx_cache__ (its store for converted graphs) on every
# node or arc added or removed, so a view kept there can never outlive an edit of the arcs
_SPARSE_KEY = "pacman_lab.sparse_view"


class SparseView:
    """The graph's states numbered ``0..n-1`` and its ``n x n`` arc-weight matrix (CSR), for
    ``scipy.sparse.csgraph``. Kept in the graph's ``__networkx_cache__``, which networkx clears
    when nodes or arcs are added or removed; a copy of the graph gets its own. (An arc weight
    edited in place through ``G.edges[u, v]`` is not noticed: call ``nx._clear_cache(G)``.)"""

    def __init__(self, G: nx.DiGraph, states: list[State], matrix: sparse.csr_array):
        self.states = states
        self.index = {s: k for k, s in enumerate(states)}
        self.matrix = matrix
        self._succ = G._succ  # identity: a copy or a view of G has its own adjacency
        self._transposed = None

    @property
    def transposed(self) -> sparse.csr_array:
        """The reversed graph (costs *to* a state), built on first use."""
        if self._transposed is None:
            self._transposed = self.matrix.T.tocsr()
        return self._transposed

    def valid_for(self, G: nx.DiGraph) -> bool:
        return G._succ is self._succ and len(self.states) == len(G)

    @classmethod
    def from_graph(cls, G: nx.DiGraph) -> "SparseView":
        """From any weighted graph (a loop over its arcs: for graphs not made by :func:`build_graph`)."""
        states = list(G.nodes)
        index = {s: k for k, s in enumerate(states)}
        m = G.number_of_edges()
        src, dst, w = np.empty(m, np.int64), np.empty(m, np.int64), np.empty(m)
        for k, (u, v, c) in enumerate(G.edges(data="weight")):
            src[k], dst[k], w[k] = index[u], index[v], c
        n = len(states)
        return cls(G, states, sparse.csr_array((w, (src, dst)), shape=(n, n)))


def _store(G: nx.DiGraph, view: SparseView) -> None:
    cache = getattr(G, "__networkx_cache__", None)
    if cache is not None:
        cache[_SPARSE_KEY] = view


def sparse_view(G: nx.DiGraph) -> SparseView:
    """The :class:`SparseView` of ``G``: the one :func:`build_graph` kept, unless nodes or arcs
    changed since; else a new one (kept for the next query)."""
    view = getattr(G, "__networkx_cache__", {}).get(_SPARSE_KEY)
    if view is None or not view.valid_for(G):
        view = SparseView.from_graph(G)
        _store(G, view)
    return view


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
