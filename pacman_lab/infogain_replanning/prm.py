"""The hierarchical roadmap planner (A.4 Sec. 4.3-4.4): PRM + A*, local refinement, smoothing.

1. Global: a PRM in the arm's 7-D configuration space; the hand joints are interpolated from
   the root's to the goal's by the arm's progress along root -> goal ("the rest of the joints of
   the manipulator are interpolated", Sec. 4.4). Nodes are sampled in the box spanned by the
   root and goal arm angles widened by ``margin`` (ours: the annex does not say where).
2. Local: a second PRM in the full arm + hand space (22-D) restricted to a neighbourhood of the
   global path (the public code's local finder: per-joint range 0.314 rad around it).
3. Smoothing: random shortcuts, kept only when they lower the path's cost under the same
   heuristic (so IR3NE's informative detours survive; the annex's "optimisation procedure" is
   not described, the public code anneals).

Connections are built incrementally during the query (Sec. 4.3), lazily: the roadmap holds the
k nearest neighbours of each (collision-free) node; an edge is costed when A*
(``networkx.astar_path``) first looks at it (``d_bound = inf`` costs ``None``, which networkx
treats as absent) and collision-checked only when it lies on the path A* returns; a colliding
edge is removed and A* runs again (Lazy PRM). Edges are checked at ``resolution`` rad steps
(largest joint change).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import networkx as nx
import numpy as np
from scipy.spatial import cKDTree

from .collision import CloudCollider
from .costs import CostParams, d_bound, d_cfg, information_J, mahalanobis, rot_term, workspace_distance
from .observation import ObjectModel, contact_probabilities

__all__ = ["PRMParams", "InfoTerm", "Planner", "PlanResult", "PlanningError", "astar"]


class PlanningError(RuntimeError):
    """No collision-free path (or an invalid root/goal)."""


@dataclass(frozen=True)
class PRMParams:
    n_global: int = 750  # arm-space nodes (with n_local: the annex's "only 1,000 sampled configurations")
    n_local: int = 250  # full-space nodes around the global path (public code: 250 online nodes)
    k: int = 10  # neighbours per node (ours; public code 100)
    margin: float = 0.5  # rad, widening of the root-goal box for global samples (ours)
    local_arm: float = 0.314  # rad, local per-joint range (public code)
    local_hand: float = 0.3  # rad, local hand range (ours)
    resolution: float = 0.05  # rad, edge collision-check step (ours)
    smooth_iters: int = 40  # shortcut attempts (ours)
    max_rounds: int = 3  # global re-sampling rounds before giving up
    lazy_rounds: int = 60  # A* re-runs after removing a colliding path edge


@dataclass
class InfoTerm:
    """What IR3NE's Eq. (6) needs: the model, the hypotheses p^{1:k}, Sec. 4.1's lambda, d_max."""

    model: ObjectModel
    hyps: np.ndarray
    lam: float
    d_max: float
    A_diag: np.ndarray  # (3,) position variances of the hypotheses, floor included


@dataclass
class PlanResult:
    path: np.ndarray  # (m, 22) waypoints, root first, goal last
    cost: float
    global_nodes: int
    local_nodes: int
    edges_checked: int
    states_checked: int
    t_global: float
    t_local: float
    t_smooth: float
    mean_J: float = 1.0
    info: dict = field(default_factory=dict)


def astar(G: nx.Graph, source, target, weight, heuristic=None):
    """A* over ``G`` with a weight function (``None`` = absent edge); returns (path, cost)."""
    path = nx.astar_path(G, source, target, heuristic=heuristic, weight=weight)
    cost = sum(weight(u, v, G[u][v]) for u, v in zip(path[:-1], path[1:]))
    return path, float(cost)


class Planner:
    """Plans from ``x_root`` to ``x_goal`` (22-D) against the cloud of the expected pose."""

    def __init__(self, robot, collider: CloudCollider, cp: CostParams, pp: PRMParams, rng: np.random.Generator,
                 info: InfoTerm | None = None):
        self.robot, self.col, self.cp, self.pp, self.rng, self.info = robot, collider, cp, pp, rng, info
        self.states_checked = 0
        self.edges_checked = 0
        self._skip = robot.is_arm_base

    # ------------------------------------------------------------------ validity
    def valid(self, x) -> bool:
        self.states_checked += 1
        a, b, r, Tb, half = self.robot.geometry(x)
        return not self.col.collides(a, b, r, Tb, half, skip_table=self._skip)

    def edge_valid(self, x1, x2) -> bool:
        self.edges_checked += 1
        n = int(np.ceil(np.max(np.abs(np.asarray(x2) - x1)) / self.pp.resolution))
        for s in np.linspace(0, 1, n + 1)[1:-1]:
            if not self.valid((1 - s) * x1 + s * x2):
                return False
        return True

    # ------------------------------------------------------------------ costs
    def _node_J(self, x) -> float:
        if self.info is None:
            return 1.0
        tips, nrm = self.robot.fingertips(x)
        h = contact_probabilities(self.info.model, self.info.hyps, tips, nrm, self.info.lam, self.info.d_max)
        return information_J(h, self.cp.j_form)

    def _heuristic(self, T, T_goal) -> float:
        if self.info is None:  # Eq. (5): beta d(x', x_goal)
            return self.cp.beta * workspace_distance(T, T_goal, self.cp)
        ang = rot_term(T, T_goal)
        return self.cp.beta_A * mahalanobis(T[:3, 3], T_goal[:3, 3], self.info.A_diag) + self.cp.w_ang * ang

    def _search(self, X: np.ndarray, edges, i_root: int, i_goal: int):
        """A* on nodes ``X`` with candidate ``edges``; costs and collisions evaluated lazily."""
        G = nx.Graph()
        G.add_nodes_from(range(len(X)))
        G.add_edges_from(edges)
        T = {}
        J = {}

        def palm(i):
            if i not in T:
                T[i] = self.robot.palm_pose(X[i])
            return T[i]

        def jval(i):
            if i not in J:
                J[i] = self._node_J(X[i])
            return J[i]

        cache = {}
        checked = set()

        def weight(u, v, _d):
            key = (u, v) if u < v else (v, u)
            if key not in cache:
                db = d_bound(X[u], X[v], palm(u), palm(v), self.cp)
                cache[key] = db if np.isfinite(db) else None
            db = cache[key]
            if db is None:
                return None
            c = self.cp.alpha * jval(v) * db
            if self.cp.gamma:
                c += self.cp.gamma * d_cfg(X[v], self.robot.lower, self.robot.upper)
            return c

        Tg = palm(i_goal)
        for _ in range(self.pp.lazy_rounds):
            path, cost = astar(G, i_root, i_goal, weight, heuristic=lambda u, _t: self._heuristic(palm(u), Tg))
            bad = None
            for u, v in zip(path[:-1], path[1:]):
                key = (u, v) if u < v else (v, u)
                if key in checked:
                    continue
                if not self.edge_valid(X[u], X[v]):
                    bad = key
                    break
                checked.add(key)
            if bad is None:
                return path, cost, [jval(i) for i in path]
            G.remove_edge(*bad)
        raise nx.NetworkXNoPath(f"no collision-free path after {self.pp.lazy_rounds} lazy A* rounds")

    def _knn_edges(self, Y: np.ndarray, k: int) -> list:
        tree = cKDTree(Y)
        _, nb = tree.query(Y, k=min(k + 1, len(Y)))
        return list({(min(i, j), max(i, j)) for i, row in enumerate(nb) for j in row[1:] if i != j})

    def _hand_interp(self, arm: np.ndarray, x_root, x_goal) -> np.ndarray:
        na = self.robot.n_arm
        d = x_goal[:na] - x_root[:na]
        s = np.clip((arm - x_root[:na]) @ d / max(float(d @ d), 1e-12), 0.0, 1.0)
        return x_root[na:] + s[:, None] * (x_goal[na:] - x_root[na:])

    # ------------------------------------------------------------------ the planner
    def plan(self, x_root, x_goal) -> PlanResult:
        x_root, x_goal = np.asarray(x_root, float), np.asarray(x_goal, float)
        pp, na = self.pp, self.robot.n_arm
        if not self.valid(x_goal):
            raise PlanningError("the goal configuration collides with the expected object or the table")
        if not self.valid(x_root):
            raise PlanningError("the root configuration collides with the expected object or the table")
        # 1) global PRM in arm space, hand interpolated
        t0 = time.perf_counter()
        lo = np.maximum(np.minimum(x_root[:na], x_goal[:na]) - pp.margin, self.robot.lower[:na])
        hi = np.minimum(np.maximum(x_root[:na], x_goal[:na]) + pp.margin, self.robot.upper[:na])
        arms = [x_root[:na], x_goal[:na]]
        path = None
        for _ in range(pp.max_rounds):
            cand = self.rng.uniform(lo, hi, (pp.n_global, na))
            Xc = np.concatenate([cand, self._hand_interp(cand, x_root, x_goal)], axis=1)
            arms += [c for c, x in zip(cand, Xc) if self.valid(x)]
            A = np.array(arms)
            X = np.concatenate([A, self._hand_interp(A, x_root, x_goal)], axis=1)
            X[0], X[1] = x_root, x_goal
            try:
                path, _, _ = self._search(X, self._knn_edges(A, pp.k), 0, 1)
                break
            except nx.NetworkXNoPath:
                continue
        if path is None:
            raise PlanningError(f"no global path in {pp.max_rounds} rounds of {pp.n_global} arm samples")
        gpath = X[path]
        n_global = len(X)
        t_global = time.perf_counter() - t0
        # 2) local PRM in the full space around the global path
        t0 = time.perf_counter()
        dense = _densify(gpath, 4 * pp.resolution)
        idx = self.rng.integers(0, len(dense), pp.n_local)
        span = np.r_[np.full(na, pp.local_arm), np.full(self.robot.n - na, pp.local_hand)]
        loc = self.robot.clip(dense[idx] + self.rng.uniform(-span, span, (pp.n_local, self.robot.n)))
        loc = np.array([x for x in loc if self.valid(x)]).reshape(-1, self.robot.n)
        X2 = np.concatenate([dense, loc])
        w = 1.0 / span  # scale the full space so both groups' ranges count alike
        edges = set(self._knn_edges(X2 * w, pp.k)) | {(i, i + 1) for i in range(len(dense) - 1)}
        path2, cost, Js = self._search(X2, sorted(edges), 0, len(dense) - 1)
        P = X2[path2]
        t_local = time.perf_counter() - t0
        # 3) smoothing by cost-aware shortcuts
        t0 = time.perf_counter()
        P, cost = self._smooth(P)
        t_smooth = time.perf_counter() - t0
        return PlanResult(path=P, cost=cost, global_nodes=n_global, local_nodes=len(X2),
                          edges_checked=self.edges_checked, states_checked=self.states_checked,
                          t_global=t_global, t_local=t_local, t_smooth=t_smooth,
                          mean_J=float(np.mean([self._node_J(x) for x in P])))

    def edge_cost(self, x1, x2) -> float:
        """Eq. (5)/(6) edge cost, ``inf`` when the edge is invalid."""
        db = d_bound(x1, x2, self.robot.palm_pose(x1), self.robot.palm_pose(x2), self.cp)
        if not np.isfinite(db) or not self.edge_valid(x1, x2):
            return float("inf")
        return self.cp.alpha * self._node_J(x2) * db

    def _smooth(self, P: np.ndarray):
        P = list(P)
        costs = [self.edge_cost(a, b) for a, b in zip(P[:-1], P[1:])]
        for _ in range(self.pp.smooth_iters):
            if len(P) < 3:
                break
            i, j = sorted(self.rng.choice(len(P), 2, replace=False))
            if j - i < 2:
                continue
            c = self.edge_cost(P[i], P[j])
            if c < sum(costs[i:j]):
                P = P[:i + 1] + P[j:]
                costs = costs[:i] + [c] + costs[j:]
        return np.array(P), float(sum(costs))


def _densify(P: np.ndarray, step: float) -> np.ndarray:
    out = [P[0]]
    for a, b in zip(P[:-1], P[1:]):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        out += [a + (b - a) * s for s in np.linspace(0, 1, n + 1)[1:]]
    return np.array(out)
