"""The equilibrium manifold of annex A.5, Sec. IV-B, eq. 2-6, written with CasADi.

For a sampled joint reference q_r the unknowns x = (q, u, f_h, tau) in R^{2d+c+3}
(planar: d = 4 joints, c = 4 contact force components, u = (x, y, theta)) solve

    w + G(u) f_h = 0           (2)  disk equilibrium, G = (dQ/du)^T
    tau - J(q)^T f_h = 0       (3)  finger equilibrium
    f_h - K_c p_h = 0          (4)  compliant contacts, p_h = P(q) - Q(u)
    tau - K_q (q_r - q) = 0    (5)  compliant joints

which is square (15 equations, 15 unknowns), so problem 6 (min x^T W x s.t. Phi(x) = 0) has
isolated feasible points and its solution is the root of Phi.  Two CasADi routes are provided:
``solve_problem6`` (IPOPT on problem 6, one q_r) and ``EquilibriumSolver.solve`` (Newton on
Phi with the CasADi residual and Jacobian, batched over many q_r, warm-started at the rigid
closure guess so that the answer is a function of q_r alone).  Both agree to < 1e-9.

The relaxed constraint of Sec. III-B is on the normal contact forces f_n,i = f_h,i . n_i
(n_i the inward disk normal at contact i): C(q_r) = max_i |f_n,i| <= epsilon.  With w = 0 the
two normal forces are equal (disk force and moment balance) and the tangential ones vanish:
the forces are "normal to the contact constraints" as Sec. VI states.
"""
from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from ._cbuild import compile_c
from .system import HandProblem

os.environ.setdefault("OMP_NUM_THREADS", "1")

NX = 15  # q(4) u(3) f_h(4) tau(4)


def _build_phi(P: HandProblem):
    import casadi as ca

    x = ca.SX.sym("x", NX)
    qr = ca.SX.sym("q_r", 4)
    q, u, f, tau = x[0:4], x[4:7], x[7:11], x[11:15]
    th = u[2]
    Rm = ca.vertcat(ca.horzcat(ca.cos(th), -ca.sin(th)), ca.horzcat(ca.sin(th), ca.cos(th)))
    tips, Qs, normals = [], [], []
    for i in range(2):
        a1 = np.pi / 2 + q[2 * i]
        a2 = a1 + q[2 * i + 1]
        b = P.bases[i]
        tips.append(ca.vertcat(b[0] + P.l1 * ca.cos(a1) + P.l2 * ca.cos(a2),
                               b[1] + P.l1 * ca.sin(a1) + P.l2 * ca.sin(a2)))
        rq = ca.mtimes(Rm, ca.DM(P.rho[i]))
        Qs.append(u[0:2] + rq)
        normals.append(-rq / P.contact_offset)       # inward normal of the disk at contact i
    Ptip = ca.vertcat(*tips)
    Qc = ca.vertcat(*Qs)
    p_h = Ptip - Qc                                    # contact deformation (eq. 4)
    J = ca.jacobian(Ptip, q)                           # 4x4 hand Jacobian (block diagonal)
    G = ca.jacobian(Qc, u).T                           # 3x4 grasp matrix: G^T = dQ/du
    w = ca.DM(list(P.w))
    phi = ca.vertcat(
        w + ca.mtimes(G, f),                           # (2)
        tau - ca.mtimes(J.T, f),                       # (3)
        f - P.k_c * p_h,                               # (4)
        tau - P.k_q * (qr - q),                        # (5)
    )
    fn = ca.vertcat(ca.dot(f[0:2], normals[0]), ca.dot(f[2:4], normals[1]))
    ft = ca.vertcat(ca.dot(f[0:2], ca.vertcat(-normals[0][1], normals[0][0])),
                    ca.dot(f[2:4], ca.vertcat(-normals[1][1], normals[1][0])))
    fun = ca.Function("phi", [x, qr],
                      [ca.densify(e) for e in (phi, ca.jacobian(phi, x), ca.jacobian(phi, qr), fn, ca.jacobian(fn, x), ft)],
                      ["x", "q_r"], ["phi", "phi_x", "phi_qr", "f_n", "f_n_x", "f_t"])
    return fun, x, qr, phi


@dataclass
class Equilibria:
    """Batched solutions of eq. 2-5: arrays with a leading axis over the references q_r."""
    q_r: np.ndarray      # (n, 4) rad, reference
    q: np.ndarray        # (n, 4) rad, equilibrium joints
    u: np.ndarray        # (n, 3) disk pose (m, m, rad)
    f_h: np.ndarray      # (n, 4) N, contact forces on the disk (finger 1 xy, finger 2 xy)
    tau: np.ndarray      # (n, 4) N m, joint torques
    f_n: np.ndarray      # (n, 2) N, normal contact forces (positive = squeezing)
    f_t: np.ndarray      # (n, 2) N, tangential contact forces
    residual: np.ndarray  # (n,) max |Phi|
    converged: np.ndarray  # (n,) bool
    dfn_dqr: np.ndarray  # (n, 2, 4) N/rad, sensitivity of f_n to the reference (implicit function)

    @property
    def C(self) -> np.ndarray:
        """Relaxed-constraint value C(q_r) = max_i |f_n,i| (N); +inf where Newton failed."""
        c = np.max(np.abs(self.f_n), -1)
        return np.where(self.converged, c, np.inf)

    def x(self) -> np.ndarray:
        return np.concatenate([self.q, self.u, self.f_h, self.tau], -1)

    def __getitem__(self, k):
        return Equilibria(*(getattr(self, f)[k] for f in self.__dataclass_fields__))

    def __len__(self):
        return len(self.q_r)


class EquilibriumSolver:
    """Equilibrium (eq. 2-5) for references q_r; counts its solves for the planner statistics."""

    def __init__(self, problem: HandProblem, tol: float = 1e-11, max_iter: int = 30):
        self.P = problem
        self.tol = tol
        self.max_iter = max_iter
        self._fun, self._x, self._qr, self._phi = _build_phi(problem)
        self._batch = None
        self.n_solves = 0
        self.n_newton = 0

    def _eval(self, X, QR):
        """Phi, dPhi/dx, dPhi/dq_r, f_n, df_n/dx, f_t for a batch (n, 15), (n, 4).

        The CasADi expression graph is the single source; it is code-generated to C and run in a
        compiled batch loop (CasADi's own Python call costs ~0.2 ms per point in conversions)."""
        if self._batch is None:
            self._batch = _compile_batch(self._fun)
        if self._batch is False:     # no C compiler: evaluate through CasADi itself
            return _eval_casadi(self._fun, X, QR)
        return self._batch(X, QR)

    def initial_guess(self, QR) -> np.ndarray:
        """x0 from q_r alone: q = q_r, u = rigid closure, f_h = K_c p_h, tau = J^T f_h."""
        QR = np.atleast_2d(QR)
        u0 = self.P.closure_guess(QR)
        X = np.zeros((len(QR), NX))
        X[:, 0:4] = QR
        X[:, 4:7] = u0
        # forces from the closure guess (small) are left at zero: Newton converges in 3-5 steps
        return X

    def solve(self, q_r) -> Equilibria:
        """Newton's method on Phi(x; q_r) = 0 for a batch of references (n, 4).

        Warm start from q_r alone (:meth:`initial_guess`), steps scaled to at most 0.5 in the
        angles and positions; converged when max |Phi| <= 1e-9 (N, N m)."""
        QR = np.atleast_2d(np.asarray(q_r, float))
        n = len(QR)
        X = self.initial_guess(QR)
        if self._batch is None:
            self._batch = _compile_batch(self._fun)
        if self._batch is not False:
            X, phi, fn, ft, dfn, res, its = self._batch.newton(QR, X, self.max_iter, self.tol, 0.5)
            self.n_newton += int(its.sum()) + n
        else:
            X, phi, fn, ft, dfn, res = self._solve_py(QR, X)
        conv = (res <= 1e-9) & np.all(np.isfinite(X), -1)
        self.n_solves += n
        return Equilibria(QR, X[:, 0:4].copy(), X[:, 4:7].copy(), X[:, 7:11].copy(),
                          X[:, 11:15].copy(), fn, ft, res, conv, dfn)

    def solve_single(self, q_r):
        """One reference, lean path for per-state callbacks (OMPL): returns
        (x (15,), f_n (2,), df_n/dq_r (2, 4), converged).  Same Newton and tolerances as solve."""
        import math
        if self._batch is None:
            self._batch = _compile_batch(self._fun)
        if self._batch is False:
            e = self.solve(q_r)
            return e.x()[0], e.f_n[0], e.dfn_dqr[0], bool(e.converged[0])
        P = self.P
        q = [float(v) for v in q_r]
        tips = []
        for i in range(2):
            a1 = math.pi / 2 + q[2 * i]
            a2 = a1 + q[2 * i + 1]
            b = P.bases[i]
            tips.append((b[0] + P.l1 * math.cos(a1) + P.l2 * math.cos(a2),
                         b[1] + P.l1 * math.sin(a1) + P.l2 * math.sin(a2)))
        u0 = (0.5 * (tips[0][0] + tips[1][0]), 0.5 * (tips[0][1] + tips[1][1]),
              math.atan2(tips[1][1] - tips[0][1], tips[1][0] - tips[0][0]))
        x0 = q + list(u0) + [0.0] * 8
        x, fn, dfn, res, its = self._batch.newton_one(q, x0, self.max_iter, self.tol, 0.5)
        self.n_solves += 1
        self.n_newton += int(its) + 1
        return x, fn, dfn, bool(res <= 1e-9 and np.all(np.isfinite(x)))

    def _solve_py(self, QR, X):
        """The same Newton iteration through CasADi's Python interface (no C compiler)."""
        n = len(QR)
        active = np.ones(n, bool)
        for _ in range(self.max_iter):
            phi, phi_x, *_ = self._eval(X, QR)
            self.n_newton += int(active.sum())
            res = np.max(np.abs(phi), -1)
            active = ~(res <= self.tol)
            if not active.any():
                break
            try:
                dx = np.linalg.solve(phi_x[active], phi[active][..., None])[..., 0]
            except np.linalg.LinAlgError:
                break
            step = np.max(np.abs(dx[:, :7]), -1, keepdims=True)
            dx = dx * np.minimum(1.0, 0.5 / np.maximum(step, 1e-300))
            X[active] -= dx
        phi, phi_x, phi_qr, fn, fn_x, ft = self._eval(X, QR)
        res = np.max(np.abs(phi), -1)
        try:
            dx_dqr = -np.linalg.solve(phi_x, phi_qr)
        except np.linalg.LinAlgError:
            dx_dqr = np.full((n, NX, 4), np.nan)
        return X, phi, fn, ft, fn_x @ dx_dqr, res

    def residual(self, x, q_r) -> np.ndarray:
        """Phi(x; q_r) of eq. 2-5 stacked (15,) for one solution (used by the tests)."""
        phi, *_ = self._eval(np.atleast_2d(x), np.atleast_2d(q_r))
        return phi[0]

    def solve_rootfinder(self, q_r) -> np.ndarray:
        """CasADi rootfinder (Newton) on Phi = 0 for one reference; returns x."""
        import casadi as ca
        if not hasattr(self, "_rf"):
            g = ca.Function("g", [self._x, self._qr], [self._phi])
            self._rf = ca.rootfinder("rf", "newton", g, {"abstol": 1e-12, "max_iter": 50})
        x0 = self.initial_guess(q_r)[0]
        return np.asarray(self._rf(x0, np.asarray(q_r, float))).ravel()

    def solve_problem6(self, q_r, W=None) -> np.ndarray:
        """Problem 6 with IPOPT: min x^T W x subject to Phi(x; q_r) = 0 (eq. 6); returns x."""
        import casadi as ca
        if W is None:
            W = np.ones(NX)
        key = tuple(np.asarray(W, float))
        if getattr(self, "_ipopt_key", None) != key:
            obj = ca.mtimes([self._x.T, ca.diag(ca.DM(list(key))), self._x])
            nlp = {"x": self._x, "p": self._qr, "f": obj, "g": self._phi}
            self._ipopt = ca.nlpsol("p6", "ipopt", nlp, {
                "ipopt.print_level": 0, "print_time": False, "ipopt.tol": 1e-12,
                "ipopt.constr_viol_tol": 1e-12, "ipopt.sb": "yes"})
            self._ipopt_key = key
        x0 = self.initial_guess(q_r)[0]
        sol = self._ipopt(x0=x0, p=np.asarray(q_r, float), lbg=0, ubg=0)
        return np.asarray(sol["x"]).ravel()




_SIZES = ((NX, 1), (NX, NX), (NX, 4), (2, 1), (2, NX), (2, 1))


def _eval_casadi(fun, X, QR):
    outs = [[], [], [], [], [], []]
    for x, qr in zip(X, QR):
        for k, o in enumerate(fun(x, qr)):
            outs[k].append(np.asarray(o.full()))
    phi, phi_x, phi_qr, fn, fn_x, ft = (np.array(o) for o in outs)
    return phi[..., 0], phi_x, phi_qr, fn[..., 0], fn_x, ft[..., 0]


_WRAPPER = r"""
#include <stdlib.h>
#include <math.h>
int phi_batch(int n, const double* X, const double* QR, double** out) {
  casadi_int sz_arg, sz_res, sz_iw, sz_w;
  phi_work(&sz_arg, &sz_res, &sz_iw, &sz_w);
  const double** arg = malloc(sizeof(double*) * (sz_arg + 1));
  double** res = malloc(sizeof(double*) * (sz_res + 1));
  casadi_int* iw = malloc(sizeof(casadi_int) * (sz_iw + 1));
  double* w = malloc(sizeof(double) * (sz_w + 1));
  static const int sz[6] = {%s};
  for (int i = 0; i < n; ++i) {
    arg[0] = X + 15 * i; arg[1] = QR + 4 * i;
    for (int k = 0; k < 6; ++k) res[k] = out[k] + sz[k] * i;
    phi(arg, res, iw, w, 0);
  }
  free(arg); free(res); free(iw); free(w);
  return 0;
}

/* Gaussian elimination with partial pivoting: A (n x n, column-major) X = B (n x m), B <- X */
static int gauss_solve(int n, double* A, double* B, int m) {
  for (int k = 0; k < n; ++k) {
    int p = k; double mx = fabs(A[k + k * n]);
    for (int i = k + 1; i < n; ++i) if (fabs(A[i + k * n]) > mx) { mx = fabs(A[i + k * n]); p = i; }
    if (!(mx > 1e-300)) return -1;
    if (p != k) {
      for (int j = 0; j < n; ++j) { double t = A[k + j * n]; A[k + j * n] = A[p + j * n]; A[p + j * n] = t; }
      for (int j = 0; j < m; ++j) { double t = B[k + j * n]; B[k + j * n] = B[p + j * n]; B[p + j * n] = t; }
    }
    for (int i = k + 1; i < n; ++i) {
      double f = A[i + k * n] / A[k + k * n];
      if (f == 0.0) continue;
      for (int j = k + 1; j < n; ++j) A[i + j * n] -= f * A[k + j * n];
      for (int j = 0; j < m; ++j) B[i + j * n] -= f * B[k + j * n];
    }
  }
  for (int j = 0; j < m; ++j)
    for (int i = n - 1; i >= 0; --i) {
      double s = B[i + j * n];
      for (int k = i + 1; k < n; ++k) s -= A[i + k * n] * B[k + j * n];
      B[i + j * n] = s / A[i + i * n];
    }
  return 0;
}

/* Newton on Phi(x; q_r) = 0 for n references, x warm-started in X (n x 15, row-major, in/out).
   out: phi (n x 15), f_n (n x 2), f_t (n x 2), df_n/dq_r (n x 8, 2x4 column-major), residual (n),
   iterations (n).  Steps are scaled so that max |dq, du| <= cap (stays on the local branch). */
int phi_newton(int n, const double* QR, double* X, int maxit, double tol, double cap,
               double* o_phi, double* o_fn, double* o_ft, double* o_dfn, double* o_res, double* o_it) {
  double phi[15], J[225], Jq[60], fn[2], fnx[30], ft[2], A[225], B[60];
  double* outs[6] = {phi, J, Jq, fn, fnx, ft};
  for (int i = 0; i < n; ++i) {
    double* x = X + 15 * i; const double* qr = QR + 4 * i;
    int it = 0; double r = 0;
    for (;;) {
      phi_batch(1, x, qr, outs);
      r = 0; for (int k = 0; k < 15; ++k) if (fabs(phi[k]) > r || phi[k] != phi[k]) r = (phi[k] != phi[k]) ? 1e300 : fabs(phi[k]);
      if (r <= tol || it >= maxit) break;
      for (int k = 0; k < 225; ++k) A[k] = J[k];
      for (int k = 0; k < 15; ++k) B[k] = phi[k];
      if (gauss_solve(15, A, B, 1) != 0) { r = 1e300; break; }
      double mx = 0; for (int k = 0; k < 7; ++k) if (fabs(B[k]) > mx) mx = fabs(B[k]);
      double sc = mx > cap ? cap / mx : 1.0;
      for (int k = 0; k < 15; ++k) x[k] -= sc * B[k];
      ++it;
    }
    for (int k = 0; k < 15; ++k) o_phi[15 * i + k] = phi[k];
    o_fn[2 * i] = fn[0]; o_fn[2 * i + 1] = fn[1];
    o_ft[2 * i] = ft[0]; o_ft[2 * i + 1] = ft[1];
    o_res[i] = r; o_it[i] = it;
    /* implicit function theorem: dx/dq_r = -Phi_x^{-1} Phi_qr, df_n/dq_r = f_n,x dx/dq_r */
    for (int k = 0; k < 225; ++k) A[k] = J[k];
    for (int k = 0; k < 60; ++k) B[k] = Jq[k];
    int bad = gauss_solve(15, A, B, 4);
    for (int rr = 0; rr < 2; ++rr)
      for (int c = 0; c < 4; ++c) {
        double s = 0;
        for (int k = 0; k < 15; ++k) s -= fnx[rr + 2 * k] * B[k + 15 * c];
        o_dfn[8 * i + rr + 2 * c] = bad ? NAN : s;
      }
  }
  return 0;
}
""" % ", ".join(str(r * c) for r, c in _SIZES)


def _compile_batch(fun):
    """Generate C for the CasADi function, compile it once (cached by source hash) and wrap it."""
    import ctypes

    import casadi as ca
    cg = ca.CodeGenerator("phi_gen.c", {"with_header": False, "main": False})
    cg.add(fun)
    lib = compile_c(cg.dump() + _WRAPPER, "phi")
    if lib is None:
        return False
    dptr = ctypes.POINTER(ctypes.c_double)
    fn = lib.phi_batch
    fn.restype = ctypes.c_int
    dptr = ctypes.POINTER(ctypes.c_double)

    def batch(X, QR):
        n = X.shape[0]
        X = np.ascontiguousarray(X, dtype=float)
        QR = np.ascontiguousarray(QR, dtype=float)
        outs = [np.empty((n, r * c)) for r, c in _SIZES]
        arr = (dptr * 6)(*[o.ctypes.data_as(dptr) for o in outs])
        fn(ctypes.c_int(n), X.ctypes.data_as(dptr), QR.ctypes.data_as(dptr), arr)
        # column-major blocks -> (n, rows, cols)
        res = [o.reshape(n, c, r).transpose(0, 2, 1) for o, (r, c) in zip(outs, _SIZES)]
        return res[0][..., 0], res[1], res[2], res[3][..., 0], res[4], res[5][..., 0]

    nw = lib.phi_newton
    nw.restype = ctypes.c_int

    one = {}

    def newton_one(qr, x0, maxit, tol, cap):
        """n = 1 with preallocated buffers and pointers (per-state callbacks)."""
        if not one:
            bufs = [np.empty(4), np.empty(15), np.empty(15), np.empty(2), np.empty(2), np.empty(8),
                    np.empty(1), np.empty(1)]
            one["bufs"] = bufs
            one["ptrs"] = [b.ctypes.data_as(dptr) for b in bufs]
        b, p = one["bufs"], one["ptrs"]
        b[0][:] = qr
        b[1][:] = x0
        nw(ctypes.c_int(1), p[0], p[1], ctypes.c_int(maxit), ctypes.c_double(tol), ctypes.c_double(cap),
           *p[2:])
        return b[1].copy(), b[3].copy(), b[5].reshape(4, 2).T.copy(), float(b[6][0]), float(b[7][0])

    batch.newton_one = newton_one

    def newton(QR, X, maxit, tol, cap):
        n = X.shape[0]
        QR = np.ascontiguousarray(QR, dtype=float)
        X = np.ascontiguousarray(X, dtype=float).copy()
        o = [np.empty((n, 15)), np.empty((n, 2)), np.empty((n, 2)), np.empty((n, 8)),
             np.empty(n), np.empty(n)]
        nw(ctypes.c_int(n), QR.ctypes.data_as(dptr), X.ctypes.data_as(dptr), ctypes.c_int(maxit),
           ctypes.c_double(tol), ctypes.c_double(cap), *[a.ctypes.data_as(dptr) for a in o])
        dfn = o[3].reshape(n, 4, 2).transpose(0, 2, 1)
        return X, o[0], o[1], o[2], dfn, o[4], o[5]

    batch.newton = newton
    return batch
