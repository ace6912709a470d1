"""soft-RRT* (annex A.5, Algorithm 1) and its projection-based counterpart.

One RRT* core (Karaman and Frazzoli [4]: Sample, Nearest, Steer, Near, BestParent, Rewire) with
two ways of meeting the task constraint on the joint references q_r:

* ``mode="relaxed"`` (soft-RRT*, Sec. III-B/IV): the constraint is relaxed to
  C(q_r) = max_i |f_n,i| <= epsilon.  ``Constraints(a, b)`` solves the equilibrium (eq. 2-6)
  at every point of the segment a-b at the edge resolution and accepts it if all points are
  within epsilon and collision free; it is called for the new edge (line 6) and for every
  candidate edge inside BestParent and Rewire (the segment near-new is checked once and its
  verdict used by both, the check being symmetric).
* ``mode="project"`` (the works the paper cites [2, 3]): samples, new nodes and every point of an
  edge are projected onto C(q_r) = 0 (signed normal force zero) by Newton iterations
  q <- q - g c / |g|^2 with g = dc/dq_r from the implicit function theorem on eq. 2-5.

``Sample`` is either uniform over the joint box M, or biased after Bialkowski et al. [22]
(:class:`BiasedSampler`): the box is split into kd-cells whose proposal weights are their
volume times the estimated fraction of M_r (valid samples) inside, so that accepted samples
converge to a uniform distribution over M_r rather than M (Fig. 5b).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from pacman_lab.core.interface import ParamGroup, param

from .equilibrium import EquilibriumSolver, Equilibria
from .system import HandProblem

START_ERROR = ("start configuration violates the relaxed constraint: "
               "C(q_start) = {c:.4g} N > epsilon = {eps:.4g} N")
START_COLLISION_ERROR = "start configuration is in collision (clearance {c:.4g} m)"
GOAL_ERROR = ("goal configuration violates the relaxed constraint: "
              "C(q_goal) = {c:.4g} N > epsilon = {eps:.4g} N")


@dataclass(frozen=True)
class PlannerConfig(ParamGroup):
    """RRT* knobs (the paper gives none; same values for every planner compared)."""
    n_iter: int = param(1500, lo=1, doc='iterations N of Algorithm 1 (upper bound)')
    time_budget: float = param(30.0, lo=0.0, lo_open=True, doc='s of process CPU time (the budget that stops a run)')
    step: float = param(0.25, lo=0.0, lo_open=True, doc="rad, Steer's maximum step eta")
    resolution: float = param(0.05, lo=0.0, lo_open=True, doc='rad, edge checking resolution of Constraints')
    gamma: float = param(2.0, lo=0.0, lo_open=True, doc='rad, RRT* ball radius gamma (log n / n)^(1/d)')
    max_near: int = param(25, lo=1, doc='cap on |X_near| (cost bound per iteration)')
    goal_bias: float = param(0.05, lo=0.0, hi=1.0, doc='probability of Sample returning q_goal')
    goal_radius: float = param(0.25, lo=0.0, lo_open=True, doc='rad, connect to the goal from nodes this close')
    sampler: str = param("biased", choices=('biased', 'uniform'), doc='"biased" (Bialkowski et al. [22]) or "uniform"')
    proj_tol: float = param(1e-4, lo=0.0, lo_open=True, doc='N, |c(q_r)| accepted as "on C = 0" (projection mode)')
    proj_iter: int = param(12, lo=1, doc='Newton iterations per projection')
    stop_at_first: bool = param(False, choices=(False, True), doc='stop when the first solution is found')


class BiasedSampler:
    """Free-configuration biased sampling after Bialkowski, Otte and Frazzoli [22].

    kd-cells over the joint box; each leaf keeps counts of proposals n and accepted samples a.
    A leaf is proposed with probability proportional to vol * (a + 1) / (n + 2) (the estimated
    measure of M_r in it), uniformly inside; a fraction ``uniform_mix`` of proposals stays
    uniform over M so that no region is ever excluded.  Leaves split at their midpoint along the
    longest relative side after ``n_split`` proposals.
    """

    def __init__(self, lo, hi, rng, n_split: int = 12, max_leaves: int = 4096,
                 uniform_mix: float = 0.1):
        self.lo0, self.hi0 = np.asarray(lo, float), np.asarray(hi, float)
        d = len(self.lo0)
        self.rng = rng
        self.n_split = n_split
        self.max_leaves = max_leaves
        self.uniform_mix = uniform_mix
        self.lo = np.zeros((max_leaves, d))
        self.hi = np.zeros((max_leaves, d))
        self.lo[0], self.hi[0] = self.lo0, self.hi0
        self.cnt = np.zeros(max_leaves)
        self.acc = np.zeros(max_leaves)
        self.n_leaves = 1
        self.pts = np.zeros((0, d))         # every proposal seen, with its label and leaf
        self.lab = np.zeros(0, bool)
        self.leaf = np.zeros(0, int)

    def weights(self) -> np.ndarray:
        L = self.n_leaves
        vol = np.prod(self.hi[:L] - self.lo[:L], -1)
        return vol * (self.acc[:L] + 1.0) / (self.cnt[:L] + 2.0)

    def propose(self, k: int) -> np.ndarray:
        w = self.weights()
        w = w / w.sum()
        d = len(self.lo0)
        uni = self.rng.random(k) < self.uniform_mix
        leaves = self.rng.choice(len(w), size=k, p=w)
        r = self.rng.random((k, d))
        out = self.lo[leaves] + r * (self.hi[leaves] - self.lo[leaves])
        out[uni] = self.lo0 + r[uni] * (self.hi0 - self.lo0)
        return out

    def _leaf_of(self, p) -> np.ndarray:
        L = self.n_leaves
        inside = np.all((p[:, None, :] >= self.lo[None, :L]) & (p[:, None, :] <= self.hi[None, :L]), -1)
        return np.argmax(inside, -1)

    def update(self, pts, ok) -> None:
        pts = np.atleast_2d(pts)
        ok = np.asarray(ok, bool)
        lf = self._leaf_of(pts)
        self.pts = np.concatenate([self.pts, pts])
        self.lab = np.concatenate([self.lab, ok])
        self.leaf = np.concatenate([self.leaf, lf])
        np.add.at(self.cnt, lf, 1)
        np.add.at(self.acc, lf, ok.astype(float))
        for j in np.unique(lf):
            if self.cnt[j] >= self.n_split and self.n_leaves < self.max_leaves:
                self._split(int(j))

    def _split(self, j) -> None:
        lo, hi = self.lo[j].copy(), self.hi[j].copy()
        ax = int(np.argmax((hi - lo) / (self.hi0 - self.lo0)))
        mid = 0.5 * (lo[ax] + hi[ax])
        k = self.n_leaves
        self.n_leaves += 1
        self.hi[j, ax] = mid
        self.lo[k], self.hi[k] = lo, hi
        self.lo[k, ax] = mid
        mine = np.flatnonzero(self.leaf == j)
        move = mine[self.pts[mine, ax] > mid]
        self.leaf[move] = k
        for m in (j, k):
            sel = self.leaf == m
            self.cnt[m] = sel.sum()
            self.acc[m] = self.lab[sel].sum()


class UniformSampler:
    def __init__(self, lo, hi, rng):
        self.lo, self.hi, self.rng = np.asarray(lo, float), np.asarray(hi, float), rng

    def propose(self, k):
        return self.lo + self.rng.random((k, len(self.lo))) * (self.hi - self.lo)

    def update(self, pts, ok):
        pass


def make_sampler(kind, problem, rng):
    if kind == "biased":
        return BiasedSampler(problem.lo, problem.hi, rng)
    if kind == "uniform":
        return UniformSampler(problem.lo, problem.hi, rng)
    raise ValueError(f"unknown sampler {kind!r}: expected 'biased' or 'uniform'")


@dataclass
class PlanResult:
    """A planner run: the tree, the path, and its statistics."""
    planner: str
    nodes: np.ndarray                 # (n, 4) rad, q_r of every node
    parent: np.ndarray                # (n,) parent index (-1 for the root)
    cost: np.ndarray                  # (n,) rad, cost-to-come
    edge_max_C: np.ndarray            # (n,) N, max C along the edge parent->node
    path: np.ndarray | None           # (m, 4) rad, node references from start to goal
    path_cost: float                  # rad (inf if no solution)
    first_solution_time: float        # s CPU (inf if none)
    first_solution_iter: int
    first_solution_cost: float
    anytime: list                     # [(iteration, cpu time s, best cost)] at every change
    iterations: int
    cpu_time: float
    n_proposals: int                  # Sample proposals drawn (biased/uniform)
    n_accepted: int                   # proposals inside M_r (relaxed) / projected successfully
    n_edges_checked: int
    n_edges_rejected: int
    n_equilibria: int                 # equilibrium solves (eq. 2-6)
    cost_increases: int = 0           # times the best cost went up (must stay 0)

    @property
    def solved(self) -> bool:
        return bool(np.isfinite(self.path_cost))

    def to_dict(self) -> dict:
        return {
            "planner": self.planner, "n_nodes": int(len(self.nodes)),
            "path_cost": float(self.path_cost), "first_solution_time": float(self.first_solution_time),
            "first_solution_iter": int(self.first_solution_iter),
            "first_solution_cost": float(self.first_solution_cost),
            "anytime": [[int(i), float(t), float(c)] for i, t, c in self.anytime],
            "iterations": int(self.iterations), "cpu_time": float(self.cpu_time),
            "n_proposals": int(self.n_proposals), "n_accepted": int(self.n_accepted),
            "n_edges_checked": int(self.n_edges_checked), "n_edges_rejected": int(self.n_edges_rejected),
            "n_equilibria": int(self.n_equilibria), "cost_increases": int(self.cost_increases),
            "max_edge_C": float(np.max(self.edge_max_C[1:])) if len(self.nodes) > 1 else 0.0,
            "path": None if self.path is None else self.path.tolist(),
        }


class SoftRRTStar:
    """Algorithm 1 (mode="relaxed") or projection-based constrained RRT* (mode="project")."""

    def __init__(self, problem: HandProblem, q_start, q_goal, config: PlannerConfig,
                 rng: np.random.Generator, mode: str = "relaxed",
                 solver: EquilibriumSolver | None = None):
        if mode not in ("relaxed", "project"):
            raise ValueError(f"unknown mode {mode!r}: expected 'relaxed' or 'project'")
        self.P = problem
        self.cfg = config
        self.rng = rng
        self.mode = mode
        self.eq = solver or EquilibriumSolver(problem)
        self.eps = problem.epsilon
        self.q_start = np.asarray(q_start, float)
        self.q_goal = np.asarray(q_goal, float)
        e = self.eq.solve(np.stack([self.q_start, self.q_goal]))
        c = e.C
        if not c[0] <= self.eps:
            raise ValueError(START_ERROR.format(c=c[0], eps=self.eps))
        if not c[1] <= self.eps:
            raise ValueError(GOAL_ERROR.format(c=c[1], eps=self.eps))
        cl = self.P.clearance(e.q, e.u)
        if cl[0] < 0:
            raise ValueError(START_COLLISION_ERROR.format(c=cl[0]))
        self.sampler = make_sampler(config.sampler, problem, rng)
        self._queue = []
        self.n_prop = 0
        self.n_acc = 0
        self.n_edges = 0
        self.n_edges_rej = 0
        self.edge_cache = {}

    # ---- validity ----------------------------------------------------------------------
    def _point_ok(self, E: Equilibria, q_r) -> np.ndarray:
        """Relaxed validity of references: equilibrium found, C <= epsilon, limits, clearance."""
        ok = E.converged & (E.C <= self.eps) & self.P.in_limits(q_r)
        ok &= self.P.clearance(E.q, E.u) >= 0
        return ok

    def project(self, Q) -> tuple[np.ndarray, np.ndarray]:
        """Newton projection of references onto c(q_r) = 0 (c = mean signed normal force)."""
        Q = np.array(np.atleast_2d(Q), float)
        done = np.zeros(len(Q), bool)
        for _ in range(self.cfg.proj_iter):
            idx = np.flatnonzero(~done)
            if len(idx) == 0:
                break
            E = self.eq.solve(Q[idx])
            c = E.f_n.mean(-1)
            g = E.dfn_dqr.mean(1)
            conv = E.converged & (np.abs(c) <= self.cfg.proj_tol)
            done[idx[conv]] = True
            move = idx[~conv]
            gg = np.sum(g * g, -1)
            step = (c / np.maximum(gg, 1e-12))[:, None] * g
            sn = np.linalg.norm(step, axis=-1, keepdims=True)
            step = step * np.minimum(1.0, 0.5 / np.maximum(sn, 1e-300))   # trust region 0.5 rad
            Q[move] -= step[~conv]
        E = self.eq.solve(Q)
        ok = E.converged & (np.abs(E.f_n.mean(-1)) <= self.cfg.proj_tol) & self.P.in_limits(Q)
        ok &= self.P.clearance(E.q, E.u) >= 0
        return Q, ok

    def constraints_many(self, A, b) -> tuple[np.ndarray, np.ndarray]:
        """Constraints(a, b) of Algorithm 1 for several segments a_k-b at once.

        Returns (valid (k,), max C along each segment (k,)); the end point b is included, the
        start points a_k are tree nodes (already valid)."""
        A = np.atleast_2d(A)
        seg = [(a, b) for a in A]
        pts, owner = [], []
        for k, (a, bb) in enumerate(seg):
            n = max(1, int(np.ceil(np.linalg.norm(bb - a) / self.cfg.resolution)))
            t = np.arange(1, n + 1) / n
            pts.append(a + t[:, None] * (bb - a))
            owner.append(np.full(n, k))
        pts = np.concatenate(pts)
        owner = np.concatenate(owner)
        self.n_edges += len(A)
        if self.mode == "relaxed":
            E = self.eq.solve(pts)
            ok_pt = self._point_ok(E, pts)
            cval = np.where(E.converged, E.C, np.inf)
        else:
            proj, ok_pt = self.project(pts)
            # the projected curve must follow the chord (no jumps between sheets)
            seg_len = np.linalg.norm(b - A[owner], axis=-1)
            ok_pt &= np.linalg.norm(proj - pts, axis=-1) <= np.maximum(2 * self.cfg.resolution,
                                                                       0.5 * seg_len)
            E = self.eq.solve(proj)
            cval = np.where(E.converged, E.C, np.inf)
        valid = np.ones(len(A), bool)
        cmax = np.zeros(len(A))
        np.logical_and.at(valid, owner, ok_pt)
        np.maximum.at(cmax, owner, cval)
        self.n_edges_rej += int((~valid).sum())
        return valid, cmax

    # ---- Sample / Steer ------------------------------------------------------------------
    def sample(self) -> np.ndarray:
        """Sample(i): goal with probability goal_bias, else the next accepted proposal."""
        if self.rng.random() < self.cfg.goal_bias:
            return self.q_goal.copy()
        while not self._queue:
            props = self.sampler.propose(16)
            self.n_prop += len(props)
            if self.mode == "relaxed":
                E = self.eq.solve(props)
                ok = self._point_ok(E, props)
                self.sampler.update(props, ok)
                acc = props[ok]
            else:
                proj, ok = self.project(props)
                self.sampler.update(props, ok)
                acc = proj[ok]
            self.n_acc += len(acc)
            self._queue.extend(list(acc))
        return self._queue.pop(0)

    def steer(self, a, b) -> np.ndarray:
        d = np.linalg.norm(b - a)
        if d <= self.cfg.step:
            return b.copy()
        return a + (b - a) * (self.cfg.step / d)

    # ---- main loop -----------------------------------------------------------------------
    def plan(self, progress=None) -> PlanResult:
        cfg = self.cfg
        cap = cfg.n_iter + 2
        V = np.zeros((cap, 4))
        parent = -np.ones(cap, int)
        cost = np.zeros(cap)
        emax = np.zeros(cap)
        children = [[] for _ in range(cap)]
        V[0] = self.q_start
        n = 1
        goal_idx = -1
        best = np.inf
        anytime = []
        first_t, first_i, first_c = np.inf, -1, np.inf
        increases = 0
        t0 = time.process_time()
        n_eq0 = self.eq.n_solves
        it = 0
        for it in range(1, cfg.n_iter + 1):
            if time.process_time() - t0 > cfg.time_budget:
                break
            x_rand = self.sample()
            dist = np.linalg.norm(V[:n] - x_rand, axis=-1)
            i_near = int(np.argmin(dist))
            x_new = self.steer(V[i_near], x_rand)
            if self.mode == "project":
                pr, okp = self.project(x_new)
                if not okp[0]:
                    continue
                x_new = pr[0]
            if np.linalg.norm(x_new - V[i_near]) < 1e-9:
                continue
            ok, cm = self.constraints_many(V[i_near], x_new)          # line 6
            if not ok[0]:
                continue
            # Near (line 7): RRT* ball, capped
            r = min(cfg.step, cfg.gamma * (np.log(n + 1) / (n + 1)) ** 0.25)
            dn = np.linalg.norm(V[:n] - x_new, axis=-1)
            near = np.flatnonzero(dn <= max(r, 1e-9))
            near = near[np.argsort(dn[near])][: cfg.max_near]
            near = near[near != i_near]
            valid = {i_near: (True, cm[0])}
            if len(near):
                okn, cmn = self.constraints_many(V[near], x_new)      # inside BestParent/Rewire
                for j, o, c in zip(near, okn, cmn):
                    valid[int(j)] = (bool(o), float(c))
            # BestParent (line 8)
            cands = [j for j, (o, _) in valid.items() if o]
            cc = [cost[j] + np.linalg.norm(V[j] - x_new) for j in cands]
            jmin = cands[int(np.argmin(cc))]
            k = n
            V[k] = x_new
            parent[k] = jmin
            cost[k] = min(cc)
            emax[k] = valid[jmin][1]
            children[jmin].append(k)
            n += 1
            # Rewire (line 10)
            for j in cands:
                if j == jmin or j == 0:
                    continue
                cn = cost[k] + np.linalg.norm(V[j] - x_new)
                if cn < cost[j] - 1e-12:
                    children[parent[j]].remove(j)
                    parent[j] = k
                    children[k].append(j)
                    emax[j] = valid[j][1]
                    delta = cost[j] - cn
                    stack = [j]
                    while stack:                      # propagate the cost decrease
                        m = stack.pop()
                        cost[m] -= delta
                        stack.extend(children[m])
            # goal connection: the goal becomes a node once reachable; rewiring improves it
            if goal_idx < 0 and np.linalg.norm(x_new - self.q_goal) <= cfg.goal_radius:
                if np.linalg.norm(x_new - self.q_goal) < 1e-12:
                    goal_idx = k
                else:
                    okg, cmg = self.constraints_many(x_new, self.q_goal)
                    if okg[0] and n < cap:
                        g = n
                        V[g] = self.q_goal
                        parent[g] = k
                        cost[g] = cost[k] + np.linalg.norm(self.q_goal - x_new)
                        emax[g] = cmg[0]
                        children[k].append(g)
                        n += 1
                        goal_idx = g
            if goal_idx >= 0:
                c_goal = cost[goal_idx]
                if c_goal > best + 1e-12:
                    increases += 1                    # would break RRT*'s monotonicity
                elif c_goal < best - 1e-12:
                    if not np.isfinite(best):
                        first_t, first_i, first_c = time.process_time() - t0, it, c_goal
                    best = c_goal
                    anytime.append((it, time.process_time() - t0, best))
                    if cfg.stop_at_first:
                        break
            if progress is not None:
                progress(it, n, best)
        cpu = time.process_time() - t0
        path = None
        if goal_idx >= 0:
            chain = [goal_idx]
            while parent[chain[-1]] >= 0:
                chain.append(parent[chain[-1]])
            path = V[chain[::-1]].copy()
        return PlanResult(
            planner=("soft-RRT*" if self.mode == "relaxed" else "projection RRT*")
            + f" ({cfg.sampler})",
            nodes=V[:n].copy(), parent=parent[:n].copy(), cost=cost[:n].copy(),
            edge_max_C=emax[:n].copy(), path=path, path_cost=float(best),
            first_solution_time=float(first_t), first_solution_iter=int(first_i),
            first_solution_cost=float(first_c), anytime=anytime, iterations=it, cpu_time=cpu,
            n_proposals=self.n_prop, n_accepted=self.n_acc, n_edges_checked=self.n_edges,
            n_edges_rejected=self.n_edges_rej, n_equilibria=self.eq.n_solves - n_eq0,
            cost_increases=increases)


def densify(path, resolution) -> np.ndarray:
    """Path references at the edge resolution (the points Constraints checked)."""
    out = [path[0]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / resolution)))
        t = np.arange(1, n + 1) / n
        out.extend(a + t[:, None] * (b - a))
    return np.array(out)


def acceptance_rate(problem: HandProblem, epsilon: float, kind: str, n: int, rng,
                    solver: EquilibriumSolver | None = None, batch: int = 64) -> dict:
    """rho of eq. 1 for one epsilon: fraction of proposals inside M_r = {C <= eps, free}.

    For uniform sampling it estimates volume(M_r)/volume(M); for the biased sampler it is the
    acceptance over its n proposals (it learns where M_r is)."""
    from dataclasses import replace
    P = replace(problem, epsilon=float(epsilon))
    eq = solver or EquilibriumSolver(P)
    s = make_sampler(kind, P, rng)
    acc = 0
    tot = 0
    acc_last = 0
    tot_last = 0
    while tot < n:
        props = s.propose(min(batch, n - tot))
        E = eq.solve(props)
        ok = E.converged & (E.C <= P.epsilon) & P.in_limits(props) & (P.clearance(E.q, E.u) >= 0)
        s.update(props, ok)
        acc += int(ok.sum())
        tot += len(props)
        if tot > n // 2:
            acc_last += int(ok.sum())
            tot_last += len(props)
    return {"epsilon": float(epsilon), "sampler": kind, "n": tot, "accepted": acc,
            "rho": acc / tot, "rho_second_half": acc_last / max(tot_last, 1)}
