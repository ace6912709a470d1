"""Independent forward re-simulation of optimised control sequences, residuals and emergent behaviour.

The optimiser solves all N intervals at once (NLP 13). Here the controls alone are replayed and the
same contact model is integrated forward *one step at a time* with a separate Newton solver
(no IPOPT, no NLP), then the object's trajectory is compared with the optimised one:

* penalty model: replayed finger accelerations a_k and friction utilisations sigma_k; the normal
  forces are recomputed from eq. 7 at each midpoint, x_k+1 solved from eq. 6 by Newton;
* time stepping: replayed hand velocities v_H,k+1; the object's (q, v) and the impulses
  (lambda_N, lambda_T, gamma) of each step solved from eq. 8a-b and 9a-c as one small
  complementarity problem per step (minimum of the complementarity gap, zero when exact).
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .models import PenaltyModel, TimeSteppingModel, funnel_bound, log_normal_force, normal_force
from .transcription import MultiStageProblem


# a replay that diverges (reported as such by the chapter) overflows ||F||: inf, not a warning
@np.errstate(over="ignore", invalid="ignore")
def _newton(fun, jac, z0, tol=1e-10, max_iter=100):
    """Damped Newton on a square system (backtracking on ||F||); returns (z, ||F||, iterations)."""
    z = np.array(z0, float)
    r = np.asarray(fun(z)).ravel()
    nr = np.linalg.norm(r)
    for it in range(max_iter):
        if nr < tol:
            return z, nr, it
        J = np.asarray(jac(z))
        try:
            dz = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            dz = np.linalg.lstsq(J, -r, rcond=None)[0]
        a = 1.0
        while a > 1e-6:
            zn = z + a * dz
            rn = np.asarray(fun(zn)).ravel()
            if np.all(np.isfinite(rn)) and np.linalg.norm(rn) < (1 - 1e-4 * a) * nr:
                break
            a *= 0.5
        z, r, nr = zn, rn, np.linalg.norm(rn)
    return z, nr, max_iter


@dataclass
class Resim:
    t: np.ndarray  # (N+1,)
    q_opt: np.ndarray  # (N+1, 3) optimised object pose
    q_sim: np.ndarray  # (N+1, 3) re-simulated object pose
    step_residual: float  # max Newton residual of the forward steps
    drift_pos: float  # m, max |p_sim - p_opt|
    drift_angle: float  # rad, max |theta_sim - theta_opt|
    drift_pos_final: float  # m
    one_step_pos: float = float("nan")  # m, max local defect of one forward step from the optimised state
    # s: the open loop follows the optimised path within TRACK_TOL up to this time (T: all along);
    # an unstable open loop amplifies even the optimiser's 1e-6 defects, so where it leaves says more
    # than the size of the drift after it has left
    t_track: float = float("nan")

    def to_dict(self) -> dict:
        return {"drift_pos": self.drift_pos, "drift_angle": self.drift_angle, "drift_pos_final": self.drift_pos_final,
                "step_residual": self.step_residual, "one_step_pos": self.one_step_pos, "t_track": self.t_track}


TRACK_TOL = 0.01  # m, position drift that ends the open loop's tracking (``Resim.t_track``)
# m: the open loop re-run with the object's initial x moved by this much measures how unstable it
# is, i.e. how much of a drift is amplified rounding rather than a wrong solution (``x0_shift``)
PERTURBATION = 1e-6


def _drift(t, q_opt, q_sim, res):
    dp = np.linalg.norm(q_sim[:, :2] - q_opt[:, :2], axis=1)
    off = np.flatnonzero(dp > TRACK_TOL)
    t_track = float(t[-1]) if off.size == 0 else float(t[max(off[0] - 1, 0)])
    return Resim(t, q_opt, q_sim, float(res), float(dp.max()), float(np.abs(q_sim[:, 2] - q_opt[:, 2]).max()), float(dp[-1]),
                 t_track=t_track)


# ------------------------------------------------------------------------------------ penalty
def penalty_trajectories(model: PenaltyModel, prob: MultiStageProblem, W: np.ndarray, p: np.ndarray) -> dict:
    """Unpack the optimised stages into time series (states, forces, gaps, slips) in physical units."""
    lay, nx = prob.layout, model.nx
    X = np.c_[prob.w_init[-nx:], W[lay.slice("x")]]  # (nx, N+1)
    Xb, U = W[lay.slice("xbar")], W[lay.slice("u")]
    xs = ca.SX.sym("x", nx)
    cs = model.contacts(xs)
    geo = ca.Function("geo", [xs], [ca.vertcat(*[c[0] for c in cs]), ca.vertcat(*[c[4] for c in cs])])
    G, S = geo.map(prob.N)(Xb)
    G, S = np.array(G), np.array(S)
    mu = p[6]
    F = model.n_fingers
    nc = model.n_contacts
    a, fn, sig = U[: 2 * F], U[2 * F : 2 * F + nc], U[2 * F + nc : 2 * F + 2 * nc]
    if model.log_force:
        fn = np.exp(fn)
    slack = U[2 * F + 2 * nc :]
    bnd = np.array(ca.Function("b", [xs], [ca.vertcat(*[funnel_bound(c[0], p[3], p[4], p[5]) for c in cs])]).map(prob.N)(Xb))
    fn_model = np.array(ca.Function("fn", [xs], [ca.vertcat(*[normal_force(c[0], p[0], p[1], p[2]) for c in cs])]).map(prob.N)(Xb))
    t = np.arange(prob.N + 1) * prob.h
    return {"t": t, "tm": t[:-1] + prob.h / 2, "X": X, "Xbar": Xb, "a": a, "fN": fn, "fT": mu * sig * fn, "sigma": sig,
            "gap": G, "slip": S, "funnel": bnd, "slack": slack, "fN_model": fn_model, "names": model.contact_names()}


def penalty_residuals(model, prob, W, p) -> dict:
    """Constraint residuals of the optimised solution in physical units (eq. 3, 4-5, 6, 7)."""
    tr = penalty_trajectories(model, prob, W, p)
    nx = model.nx
    xs, us, x1 = ca.SX.sym("x", nx), ca.SX.sym("u", model.nu), ca.SX.sym("x1", nx)
    xb = 0.5 * (xs + x1)
    dyn = ca.Function("d", [xs, us, x1], [x1 - xs - prob.h * model.dynamics(xb, us, p[6])]).map(prob.N)
    r6 = np.array(dyn(tr["X"][:, :-1], W[prob.layout.slice("u")], tr["X"][:, 1:]))
    funnel_excess = np.abs(tr["slip"]) - tr["funnel"]
    return {
        "dynamics_eq6_max": float(np.abs(r6).max()),
        "normal_force_eq7_max": float(np.abs(tr["fN"] - tr["fN_model"]).max()),
        "friction_eq3_max_ratio": float(np.max(np.abs(tr["sigma"]))),
        "funnel_eq4_max_excess": float(max(funnel_excess.max(), 0.0)),  # m/s beyond the funnel (elastic slack)
    }


def resimulate_penalty(model: PenaltyModel, prob: MultiStageProblem, W: np.ndarray, p: np.ndarray,
                       x0_shift: float = 0.0) -> Resim:
    """Forward integration of eq. 6-7 with the optimised controls replayed (open loop).

    ``x0_shift`` (m): the object's initial x is moved by this much (the sensitivity of the open
    loop: ``PERTURBATION``)."""
    nx, nu, F, nc = model.nx, model.nu, model.n_fingers, model.n_contacts
    h = prob.h
    x0s, x1s, us = ca.SX.sym("x0", nx), ca.SX.sym("x1", nx), ca.SX.sym("u", nu)
    xb = 0.5 * (x0s + x1s)
    # eq. 7: the normal forces follow the state at the midpoint (not replayed)
    law = log_normal_force if model.log_force else normal_force
    fn = ca.vertcat(*[law(c[0], p[0], p[1], p[2]) for c in model.contacts(xb)])
    u_eff = ca.vertcat(us[: 2 * F], fn, us[2 * F + nc :])
    r = x1s - x0s - h * model.dynamics(xb, u_eff, p[6])
    R = ca.Function("R", [x1s, x0s, us], [r])
    J = ca.Function("J", [x1s, x0s, us], [ca.jacobian(r, x1s)])
    U = W[prob.layout.slice("u")]
    X = np.c_[prob.w_init[-nx:], W[prob.layout.slice("x")]]
    xk = X[:, 0].copy()
    xk[0] += x0_shift
    sim = [xk.copy()]
    worst = 0.0
    def forward(x_now, x_prev, uk, hint=None):
        """Newton on eq. 6-7 for x_k+1. Starts: ``hint`` (the optimised step shifted to the current
        state: at large h the implicit midpoint step of a stiff spring has several roots, and this
        selects the optimiser's branch), then the constant-velocity extrapolation, then x_k."""
        best = None
        starts = ([hint] if hint is not None else []) + [2 * x_now - x_prev, x_now]
        for start in starts:
            z, nr, _ = _newton(lambda zz: R(zz, x_now, uk), lambda zz: J(zz, x_now, uk), start)
            if best is None or nr < best[1]:
                best = (z, nr)
            if nr < 1e-9:
                break
        return best

    # local defect: one forward step from the optimised x_k, Newton started WITHOUT the optimised
    # x_k+1 (extrapolation), vs the optimised x_k+1 -- measures the non-uniqueness of the step
    one_step = 0.0
    x_prev = xk.copy()
    for k in range(prob.N):
        uk = U[:, k]
        if not x0_shift:
            zl, _ = forward(X[:, k], X[:, k - 1] if k else X[:, 0], uk)
            one_step = max(one_step, float(np.abs(zl[:2] - X[:2, k + 1]).max()))
        z, nr = forward(xk, x_prev, uk, hint=X[:, k + 1] + (xk - X[:, k]))
        worst = max(worst, nr)
        x_prev, xk = xk, z
        sim.append(xk.copy())
    sim = np.array(sim)
    t = np.arange(prob.N + 1) * h
    out = _drift(t, X[:3].T, sim[:, :3], worst)
    out.one_step_pos = np.nan if x0_shift else one_step
    return out


# ------------------------------------------------------------------------------------ time stepping
def ts_trajectories(model: TimeSteppingModel, prob: MultiStageProblem, W: np.ndarray, p: np.ndarray) -> dict:
    lay, nq, c = prob.layout, model.nq, model.n_contacts
    Q = np.c_[prob.w_init[lay.slice("q")], W[lay.slice("q")]]
    V = np.c_[prob.w_init[lay.slice("v")], W[lay.slice("v")]]
    qs, vs = ca.SX.sym("q", nq), ca.SX.sym("v", nq)
    cs = model.contacts(qs, vs)
    geo = ca.Function("geo", [qs, vs], [ca.vertcat(*[x[0] for x in cs]), ca.vertcat(*[x[4] for x in cs])]).map(prob.N)
    G, S = geo(Q[:, 1:], V[:, 1:])
    t = np.arange(prob.N + 1) * prob.h
    lam_t = W[lay.slice("lam_t")]
    return {"t": t, "Q": Q, "V": V, "lamN": W[lay.slice("lam_n")], "lamT": lam_t[0::2] - lam_t[1::2],
            "lamT_raw": lam_t, "gamma": W[lay.slice("gam")], "gap": np.array(G), "slip": np.array(S),
            "names": model.contact_names(), "h": prob.h}


def _ts_pairs_function(model: TimeSteppingModel, h: float, mu: float):
    nq, c = model.nq, model.n_contacts
    qk, vk, q1, v1 = (ca.SX.sym(n, nq) for n in ("qk", "vk", "q1", "v1"))
    ln, lt, gm = ca.SX.sym("ln", c), ca.SX.sym("lt", 2 * c), ca.SX.sym("gm", c)
    eq8, pairs = model.step_residuals(qk, vk, q1, v1, ln, lt, gm, h, mu)
    A = ca.vertcat(*[a for _, a, _ in pairs])
    B = ca.vertcat(*[b for _, _, b in pairs])
    return (qk, vk, q1, v1, ln, lt, gm), eq8, A, B


def ts_residuals(model, prob, W, p, lam_ref: float, L_ref=0.01, v_ref=0.1) -> dict:
    """Residuals of eq. 8 and the natural complementarity residual max |min(a, b)| of 9a-c (scaled)."""
    (qk, vk, q1, v1, ln, lt, gm), eq8, A, B = _ts_pairs_function(model, prob.h, p[0])
    f = ca.Function("f", [qk, vk, q1, v1, ln, lt, gm], [eq8, A, B]).map(prob.N)
    tr = ts_trajectories(model, prob, W, p)
    lay = prob.layout
    E, Am, Bm = (np.array(x) for x in f(tr["Q"][:, :-1], tr["V"][:, :-1], tr["Q"][:, 1:], tr["V"][:, 1:],
                                         W[lay.slice("lam_n")], W[lay.slice("lam_t")], W[lay.slice("gam")]))
    c = model.n_contacts
    kinds = []
    for i in range(c):
        kinds += ["9a", "9b", "9b", "9c"]
    sa = np.array([{"9a": lam_ref, "9b": lam_ref, "9c": v_ref}[k] for k in kinds])[:, None]
    sb = np.array([{"9a": L_ref, "9b": v_ref, "9c": lam_ref}[k] for k in kinds])[:, None]
    nat = np.abs(np.minimum(Am / sa, Bm / sb))
    prod = (Am / sa) * (Bm / sb)
    out = {"dynamics_eq8_max": float(np.abs(E).max()), "complementarity_natural_max": float(nat.max()),
           "complementarity_product_max": float(prod.max())}
    for kind in ("9a", "9b", "9c"):
        rows = [i for i, k in enumerate(kinds) if k == kind]
        out[f"complementarity_{kind}_natural_max"] = float(nat[rows].max())
    out["gap_min"] = float(np.min(Bm[[i for i, k in enumerate(kinds) if k == "9a"]]))
    return out


def resimulate_ts(model: TimeSteppingModel, prob: MultiStageProblem, W: np.ndarray, p: np.ndarray, lam_ref: float,
                  L_ref=0.01, v_ref=0.1, x0_shift: float = 0.0) -> Resim:
    """Forward time stepping with the hand velocities replayed (``x0_shift``: as in
    :func:`resimulate_penalty`).

    Each step is its own small problem in z = [q_O, v_O, lambda_N, lambda_T, gamma]_k+1: eq. 8a-b
    (object rows) as equalities, a >= 0 and b >= 0 for every pair of 9a-c, and the complementarity
    gap sum(a b) (scaled) minimised -- zero at an exact solution of the step's NCP. The step
    residual reported is the largest remaining sum(a b).
    """
    nq, c, h = model.nq, model.n_contacts, prob.h
    qk, vk = ca.SX.sym("qk", nq), ca.SX.sym("vk", nq)
    qh1, vh1 = ca.SX.sym("qh1", nq - 3), ca.SX.sym("vh1", nq - 3)
    z = ca.SX.sym("z", 6 + 4 * c)
    ln, lt, gm = z[6 : 6 + c] * lam_ref, z[6 + c : 6 + 3 * c] * lam_ref, z[6 + 3 * c :] * v_ref
    q1, v1 = ca.vertcat(z[0:3], qh1), ca.vertcat(z[3:6], vh1)
    eq8, pairs = model.step_residuals(qk, vk, q1, v1, ln, lt, gm, h, p[0])
    scale = {"9a": (lam_ref, L_ref), "9b": (lam_ref, v_ref), "9c": (v_ref, lam_ref)}
    B = ca.vertcat(*[b / scale[k][1] for k, _, b in pairs])
    A = ca.vertcat(*[a / scale[k][0] for k, a, _ in pairs])
    # object rows of 8a (first 3) and 8b (after the nq rows of 8a); the hand rows hold by replay
    g = ca.vertcat(eq8[0:3] / (h * 0.01), eq8[nq : nq + 3] / lam_ref, B)
    gap = ca.sum1(A * B)
    par = ca.vertcat(qk, vk, qh1, vh1)
    solver = ca.nlpsol("step", "ipopt", {"x": z, "p": par, "f": gap, "g": g},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.tol": 1e-10,
                        "ipopt.mu_strategy": "monotone", "ipopt.max_iter": 500})
    ng = g.size1()
    lbg = np.r_[np.zeros(6), np.zeros(ng - 6)]
    ubg = np.r_[np.zeros(6), np.full(ng - 6, np.inf)]
    lbx = np.r_[np.full(6, -np.inf), np.zeros(4 * c)]
    # the same impulse bounds as the NLP (50 lambda_ref): keeps a failing step from running away
    ubx = np.r_[np.full(6, np.inf), np.full(4 * c, 50.0)]
    tr = ts_trajectories(model, prob, W, p)
    Q, V = tr["Q"], tr["V"]
    lay = prob.layout

    def step(qs, vs, k, start_q):
        qh, vh = Q[3:, k + 1], V[3:, k + 1]
        z0 = np.r_[start_q, V[:3, k + 1], W[lay.slice("lam_n"), k] / lam_ref, W[lay.slice("lam_t"), k] / lam_ref,
                   W[lay.slice("gam"), k] / v_ref]
        r = solver(x0=np.clip(z0, lbx, ubx), p=np.r_[qs, vs, qh, vh], lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
        return np.array(r["x"]).ravel(), float(r["f"]), qh, vh

    q, v = Q[:, 0].copy(), V[:, 0].copy()
    q[0] += x0_shift
    sim, worst, one_step = [q[:3].copy()], 0.0, 0.0
    for k in range(prob.N):
        if not x0_shift:  # from the optimised state: local defect
            zl, _, _, _ = step(Q[:, k], V[:, k], k, Q[:3, k + 1])
            one_step = max(one_step, float(np.abs(zl[:2] - Q[:2, k + 1]).max()))
        # open loop: started at the optimised step shifted to the re-simulated state (branch selection)
        zs, gap_k, qh, vh = step(q, v, k, Q[:3, k + 1] + (q[:3] - Q[:3, k]))
        worst = max(worst, gap_k)
        q, v = np.r_[zs[0:3], qh], np.r_[zs[3:6], vh]
        sim.append(q[:3].copy())
    out = _drift(tr["t"], Q[:3].T, np.array(sim), worst)
    out.one_step_pos = np.nan if x0_shift else one_step
    return out


# ------------------------------------------------------------------------------------ emergent behaviour
def contact_intervals(active: np.ndarray, t: np.ndarray) -> list[tuple[float, float]]:
    """[start, end) times of the runs where ``active`` is True."""
    out, start = [], None
    for i, a in enumerate(active):
        if a and start is None:
            start = t[i]
        if not a and start is not None:
            out.append((float(start), float(t[i])))
            start = None
    if start is not None:
        out.append((float(start), float(t[-1])))
    return out


def emergent_penalty(tr: dict, f_on: float, n_fingers: int) -> dict:
    """Environment use, handover and gait, measured from the force time series."""
    names, fn, tm = tr["names"], tr["fN"], tr["tm"]
    h = tm[1] - tm[0]
    act = fn > f_on
    out = {"f_on": f_on, "impulse": {n: float(fn[i].sum() * h) for i, n in enumerate(names)},
           "contact_fraction": {n: float(act[i].mean()) for i, n in enumerate(names)},
           "intervals": {n: contact_intervals(act[i], tm) for i, n in enumerate(names)},
           "switches": {n: int(np.sum(np.diff(act[i].astype(int)) != 0)) for i, n in enumerate(names)}}
    env = names[n_fingers:]
    out["env_impulse_total"] = float(sum(out["impulse"][e] for e in env))
    out["finger_impulse_total"] = float(sum(out["impulse"][n] for n in names[:n_fingers]))
    # slip while in contact (the no-sliding claim), per contact
    out["max_slip_in_contact"] = {n: float(np.abs(tr["slip"][i][act[i]]).max()) if act[i].any() else 0.0
                                  for i, n in enumerate(names)}
    return out
