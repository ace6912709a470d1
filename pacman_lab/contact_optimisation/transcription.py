"""Direct transcription into the NLP of eq. 13 and its solution with IPOPT through CasADi.

Structure (Sec. V-D): one *stage function* per interval is built from ``SX`` symbols (scalar graph,
fast to evaluate and differentiate) and then embedded N times, with ``Function.map``, into an
``MX`` graph (matrix graph, memory-light) that forms f(v) and g(v) of eq. 13. The alternatives
measured in the benchmark are ``"mx"`` (stage function itself from MX symbols) and ``"expand"``
(the whole MX graph expanded to one SX graph).

Stage layout: the decision variables of stage k are one column ``w_k`` whose *last* ``nx``
entries are the state x_k+1 carried to the next stage; ``w_-1`` is a fixed column holding x_0.
The stage function is ``F(w_k-1, w_k, r_k, p) -> (g_k, l_k)`` with per-stage bounds on g_k and w_k,
reference values r_k (suggested trajectories) and the homotopy parameters p (Sec. IV-C).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.sparse import csc_matrix

OK_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
ACCEPTABLE_TOL = 1e-4  # IPOPT's acceptable_tol: "Solved_To_Acceptable_Level" certifies this, not tol


class SolveFailed(RuntimeError):
    """IPOPT did not return a (locally) optimal point; carries IPOPT's ``return_status``."""

    def __init__(self, task: str, stage: int, status: str, iterations: int):
        self.task, self.stage, self.status, self.iterations = task, stage, status, iterations
        super().__init__(
            f"IPOPT failed on task {task!r} (homotopy stage {stage}): return_status={status}, iterations={iterations}"
        )


@dataclass
class Layout:
    """Named blocks of a stage column w_k."""

    blocks: list[tuple[str, int]]

    @property
    def size(self) -> int:
        return sum(n for _, n in self.blocks)

    def slice(self, name: str) -> slice:
        i = 0
        for b, n in self.blocks:
            if b == name:
                return slice(i, i + n)
            i += n
        raise KeyError(f"no block {name!r} in stage layout {[b for b, _ in self.blocks]}")

    def split(self, w) -> dict:
        return {b: w[self.slice(b)] for b, _ in self.blocks}


@dataclass
class MultiStageProblem:
    """Data of one NLP (13): stage function, bounds, scaling, guess, homotopy parameter values."""

    name: str
    N: int
    h: float
    layout: Layout
    nx: int  # carried state = last nx entries of w
    stage: "callable"  # (wprev, w, r, p) -> (g, l) on symbolic column vectors
    lbg: np.ndarray  # (ng,)
    ubg: np.ndarray
    lbw: np.ndarray  # (nw, N)
    ubw: np.ndarray
    w_init: np.ndarray  # (nw,) column "w_-1" holding x_0
    ref: np.ndarray  # (nr, N)
    p_names: list[str]
    homotopy: list[np.ndarray]  # parameter vectors, solved in order (warm-started)
    w_scale: np.ndarray  # (nw,) nominal magnitudes of the variables
    g_scale: np.ndarray  # (ng,) nominal magnitudes of the constraints
    guess: np.ndarray  # (nw, N)
    meta: dict = field(default_factory=dict)
    # (block, carried block, first row of g_k): a block of w_k defined as the midpoint of the
    # carried states, (x_k + x_k+1)/2, by the rows [row, row + size) of g_k (eq. 6's x_bar_k).
    # The optimiser may condense it out (``TrajectoryOptimiser(condense=True)``).
    midpoint: tuple[str, str, int] | None = None

    @property
    def nw(self) -> int:
        return self.layout.size

    @property
    def ng(self) -> int:
        return int(self.lbg.size)

    def size(self) -> dict:
        """n of eq. 13: all entries of v, and those left free by the initial/terminal conditions."""
        fixed = int(np.sum(self.lbw == self.ubw))
        out = {"n_total": self.nw * self.N, "n_fixed": fixed, "n": self.nw * self.N - fixed, "m": self.ng * self.N}
        if self.midpoint is not None:
            nm = self.layout.slice(self.midpoint[0])
            nm = nm.stop - nm.start
            out.update(n_condensed=out["n"] - nm * self.N, m_condensed=out["m"] - nm * self.N)
        return out


def stage_function(prob: MultiStageProblem, graph: str = "sx") -> ca.Function:
    """The scaled stage function F_s(w_prev_s, w_s, r, p) = F(S w_prev_s, S w_s) / S_g (SX or MX)."""
    Sym = ca.SX if graph in ("sx", "expand") else ca.MX
    nw, nr, npar = prob.nw, prob.ref.shape[0], len(prob.p_names)
    wp, w, r, p = Sym.sym("wprev", nw), Sym.sym("w", nw), Sym.sym("r", nr), Sym.sym("p", npar)
    S = ca.DM(prob.w_scale)
    g, l = prob.stage(wp * S, w * S, r, p)
    g = g / ca.DM(prob.g_scale)
    return ca.Function("stage", [wp, w, r, p], [g, l], ["wprev", "w", "r", "p"], ["g", "l"])


@dataclass
class Solution:
    task: str
    W: np.ndarray  # (nw, N) physical units
    stats: list[dict]  # one per homotopy stage: status, iterations, time
    size: dict
    success: bool
    f: float
    g_violation: float  # max scaled bound violation of g at the final point

    @property
    def status(self) -> str:
        return self.stats[-1]["status"]

    @property
    def iterations(self) -> int:
        return int(sum(s["iterations"] for s in self.stats))

    @property
    def solve_time(self) -> float:
        return float(sum(s["time"] for s in self.stats))


class TrajectoryOptimiser:
    """Builds the NLP of eq. 13 once and solves it for every homotopy parameter vector.

    ``condense``: when the problem has a midpoint block (eq. 6's x_bar_k = (x_k + x_k+1)/2), it is
    not a decision variable of the NLP handed to IPOPT but that linear function of the carried
    states, and its defining rows of g are dropped. The solution, bounds and residuals are the same
    (x_bar_k's box bounds are those of x, which a midpoint of two points in the box satisfies);
    the KKT system loses 2 nx rows per interval, and its factorisation (86 % of the solve time,
    measured) gets cheaper. Results are always returned in the full layout. Off by default: see
    ``chapter.Params.condense_midpoints`` for what it changes.
    """

    def __init__(self, prob: MultiStageProblem, graph: str = "sx", linear_solver: str = "mumps",
                 max_iter: int = 3000, tol: float = 1e-6, print_level: int = 0, extra_opts: dict | None = None,
                 warm_start: bool = True, condense: bool = False):
        t0 = time.perf_counter()
        self.warm_start = warm_start
        self.prob, self.graph = prob, graph
        N, nw = prob.N, prob.nw
        F = stage_function(prob, graph)
        self._condense_map(condense)
        V = ca.MX.sym("V", self._keep_w.size * N)
        Ws = ca.reshape(V if self._A is None else ca.mtimes(self._A, V) + ca.DM(self._c), nw, N)
        P = ca.MX.sym("P", len(prob.p_names))
        w_init_s = ca.DM(prob.w_init / prob.w_scale)
        Wprev = ca.horzcat(w_init_s, Ws[:, : N - 1])
        G, L = F.map(N)(Wprev, Ws, ca.DM(prob.ref), ca.repmat(P, 1, N))
        G = G[self._keep_g.tolist(), :]
        nlp = {"x": V, "p": P, "f": ca.sum2(L), "g": ca.vec(G)}
        opts = {
            "ipopt.linear_solver": linear_solver,
            "ipopt.max_iter": max_iter,
            "ipopt.tol": tol,
            "ipopt.acceptable_tol": ACCEPTABLE_TOL,
            "ipopt.acceptable_iter": 10,
            "ipopt.mu_strategy": "adaptive",
            "ipopt.print_level": print_level,
            "print_time": False,
            "expand": graph == "expand",
        }
        opts.update(prob.meta.get("ipopt", {}))  # task-specific IPOPT settings (e.g. monotone mu for 9a-c)
        opts.update(extra_opts or {})
        self.solver = ca.nlpsol(f"nlp_{prob.name}", "ipopt", nlp, opts)
        # homotopy stages after the first restart from the previous primal-dual point (Sec. IV-C)
        warm = dict(opts)
        warm.update({"ipopt.warm_start_init_point": "yes", "ipopt.mu_init": 1e-4,
                     "ipopt.warm_start_bound_push": 1e-6, "ipopt.warm_start_mult_bound_push": 1e-6,
                     "ipopt.warm_start_slack_bound_push": 1e-6})
        warm.update(prob.meta.get("ipopt", {}))
        warm.update(extra_opts or {})
        # built on first use: a single-stage solve (the coarse-to-fine stage) never needs it, and
        # building an expanded solver is much of the set-up time at the paper's N
        self._nlp, self._warm_opts, self._solver_warm = nlp, warm, None
        self.fg = ca.Function("fg", [V, P], [nlp["f"], nlp["g"]])  # f(v), g(v) of eq. 13 as handed to IPOPT
        self.build_time = time.perf_counter() - t0
        kw = self._keep_w
        self._lbx = (prob.lbw[kw] / prob.w_scale[kw, None]).ravel(order="F")
        self._ubx = (prob.ubw[kw] / prob.w_scale[kw, None]).ravel(order="F")
        kg = self._keep_g
        self._lbg = np.tile(prob.lbg[kg] / prob.g_scale[kg], N)
        self._ubg = np.tile(prob.ubg[kg] / prob.g_scale[kg], N)

    @property
    def solver_warm(self):
        """The solver of the homotopy stages after the first (IPOPT warm-started, Sec. IV-C)."""
        if self._solver_warm is None:
            self._solver_warm = ca.nlpsol(f"nlp_{self.prob.name}_warm", "ipopt", self._nlp, self._warm_opts)
        return self._solver_warm

    def _condense_map(self, condense: bool) -> None:
        """vec(W_s) = A v + c: the scaled full columns from the NLP's variables v (sparse, linear).

        Without condensation A selects every entry (v = vec(W_s)). With it, the midpoint rows of
        column k are 0.5 (x_k + x_k+1) in physical units, x_-1 = x_0 being the fixed column w_-1.
        """
        prob = self.prob
        N, nw = prob.N, prob.nw
        idx = np.arange(nw)
        self.condensed = bool(condense and prob.midpoint is not None)
        if not self.condensed:
            self._keep_w, self._keep_g = idx, np.arange(prob.ng)
            self._A = self._A_np = None
            return
        mb, xb, row0 = prob.midpoint
        sm, sx = prob.layout.slice(mb), prob.layout.slice(xb)
        if sm.stop - sm.start != sx.stop - sx.start:
            raise ValueError(f"midpoint block {mb!r} and carried block {xb!r} differ in size")
        keep = np.setdiff1d(idx, idx[sm])
        self._keep_w = keep
        self._keep_g = np.setdiff1d(np.arange(prob.ng), np.arange(row0, row0 + sm.stop - sm.start))
        nr = keep.size
        pos = {int(j): i for i, j in enumerate(keep)}  # full row -> row of the reduced column
        rows, cols, vals = [], [], []
        c = np.zeros(nw * N)
        S = prob.w_scale
        for k in range(N):
            for j in keep:
                rows.append(k * nw + j); cols.append(k * nr + pos[int(j)]); vals.append(1.0)
            for jm, jx in zip(range(sm.start, sm.stop), range(sx.start, sx.stop)):
                f = 0.5 * S[jx] / S[jm]
                rows.append(k * nw + jm); cols.append(k * nr + pos[jx]); vals.append(f)  # x_k+1
                if k == 0:
                    c[jm] = 0.5 * prob.w_init[jx] / S[jm]  # x_0
                else:
                    rows.append(k * nw + jm); cols.append((k - 1) * nr + pos[jx]); vals.append(f)  # x_k
        A = csc_matrix((vals, (rows, cols)), shape=(nw * N, nr * N))
        self._A_np, self._c = A, c
        self._A = ca.DM(ca.Sparsity(A.shape[0], A.shape[1], A.indptr.tolist(), A.indices.tolist()), A.data.tolist())

    def variables(self, W: np.ndarray) -> np.ndarray:
        """The NLP's variables v (scaled) of a trajectory W (nw, N) in physical units."""
        kw = self._keep_w
        return (W[kw] / self.prob.w_scale[kw, None]).ravel(order="F")

    def _full(self, v: np.ndarray) -> np.ndarray:
        """Scaled full vec(W_s) from the NLP's variables."""
        return v if self._A_np is None else self._A_np @ v + self._c

    def solve(self, require_success: bool = True, homotopy: list[np.ndarray] | None = None, guess: np.ndarray | None = None) -> Solution:
        """Solve the homotopy sequence; each stage starts from the previous stage's solution.

        Raises ``SolveFailed`` (with IPOPT's return_status) when ``require_success`` and a stage fails.
        """
        prob = self.prob
        seq = prob.homotopy if homotopy is None else homotopy
        guess = prob.guess if guess is None else guess
        x0 = np.clip(self.variables(guess), self._lbx, self._ubx)
        stats, lam = [], {}
        res = None
        for j, p in enumerate(seq):
            t0 = time.perf_counter()
            solver = self.solver_warm if lam else self.solver
            res = solver(x0=x0, p=p, lbx=self._lbx, ubx=self._ubx, lbg=self._lbg, ubg=self._ubg, **lam)
            st = solver.stats()
            status = st.get("return_status", "unknown")
            stats.append({"stage": j, "p": dict(zip(prob.p_names, map(float, p))), "status": status,
                          "iterations": int(st.get("iter_count", -1)), "time": time.perf_counter() - t0,
                          "f": float(res["f"])})
            if status not in OK_STATUSES:
                if require_success:
                    raise SolveFailed(prob.name, j, status, int(st.get("iter_count", -1)))
                break
            x0 = np.array(res["x"]).ravel()
            if self.warm_start:
                lam = {"lam_x0": res["lam_x"], "lam_g0": res["lam_g"]}
        xs = np.array(res["x"]).ravel()
        gv = np.array(res["g"]).ravel()
        viol = float(max(np.max(self._lbg - gv, initial=0.0), np.max(gv - self._ubg, initial=0.0)))
        W = self._full(xs).reshape(prob.nw, prob.N, order="F") * prob.w_scale[:, None]
        ok = all(s["status"] in OK_STATUSES for s in stats) and len(stats) == len(seq)
        return Solution(prob.name, W, stats, prob.size(), ok, float(res["f"]), viol)


def jacobian_check(prob: MultiStageProblem, W: np.ndarray, p: np.ndarray, eps: float = 1e-6, n_cols: int = 20, seed: int = 0):
    """Compare the AD Jacobian of the scaled constraints g(v) with central finite differences.

    Returns the max absolute error over ``n_cols`` random columns and the max |entry| of those columns.
    """
    F = stage_function(prob, "sx")
    N = prob.N
    Ws = ca.SX.sym("W", prob.nw, N)
    Wprev = ca.horzcat(ca.DM(prob.w_init / prob.w_scale), Ws[:, : N - 1])
    G, _ = F.map(N)(Wprev, Ws, ca.DM(prob.ref), ca.repmat(ca.DM(p), 1, N))
    g = ca.Function("g", [ca.vec(Ws)], [ca.vec(G)])
    J = ca.Function("J", [ca.vec(Ws)], [ca.jacobian(ca.vec(G), ca.vec(Ws))])
    x = (W / prob.w_scale[:, None]).ravel(order="F")
    Jad = np.array(J(x).full())
    rng = np.random.default_rng(seed)
    cols = rng.choice(x.size, size=min(n_cols, x.size), replace=False)
    err, mag = 0.0, 0.0
    for c in cols:
        e = np.zeros_like(x)
        e[c] = eps
        fd = (np.array(g(x + e)).ravel() - np.array(g(x - e)).ravel()) / (2 * eps)
        err = max(err, float(np.max(np.abs(fd - Jad[:, c]))))
        mag = max(mag, float(np.max(np.abs(Jad[:, c]))))
    return err, mag


def interpolate_guess(coarse: MultiStageProblem, W_coarse: np.ndarray, fine: MultiStageProblem) -> np.ndarray:
    """Initial guess for ``fine`` (same task, more intervals) from a solution of ``coarse``.

    Every block of a stage column is interpolated linearly in time: blocks evaluated at the
    interval midpoint (penalty model: x_bar_k and the piecewise-constant u_k of eq. 6-7) at
    t_k + h/2, the others (x_k+1; time stepping: q_k+1, v_k+1, impulses) at t_k+1, with the fixed
    column w_-1 (x_0) at t = 0. Impulses (lambda_N, lambda_T of eq. 8b) scale with h.
    """
    if [b for b, _ in coarse.layout.blocks] != [b for b, _ in fine.layout.blocks]:
        raise ValueError("coarse and fine problems must have the same stage layout")
    mid = {"xbar", "u"}
    impulses = {"lam_n", "lam_t"}
    G = np.zeros((fine.nw, fine.N))
    for name, _ in coarse.layout.blocks:
        sl = coarse.layout.slice(name)
        if name in mid:
            tc = (np.arange(coarse.N) + 0.5) * coarse.h
            tf = (np.arange(fine.N) + 0.5) * fine.h
            Y = W_coarse[sl]
        else:
            tc = np.arange(coarse.N + 1) * coarse.h
            tf = np.arange(1, fine.N + 1) * fine.h
            Y = np.c_[coarse.w_init[sl], W_coarse[sl]]
        F = np.array([np.interp(tf, tc, row) for row in Y])
        if name in impulses:
            F *= fine.h / coarse.h
        G[fine.layout.slice(name)] = F
    return np.clip(G, fine.lbw, fine.ubw)
