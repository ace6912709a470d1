"""The planar tasks of A.7 Sec. VI, with ALL chosen geometry, masses, limits and weights in one place.

The paper states: T, N, h, mu_s, the model used, the object/hand types, the rotation to achieve and
the qualitative constraints (workspace limits, terminal conditions, the pairwise two-finger contact
inequalities of Sec. IV-A, a box on the object centre). The figures' geometry is not in the text:
the values in ``GEOMETRY`` below are our choices, made so that each task is the one described,
and they are fixed (never tuned per run or per mode).

Tasks:
  * ``disk_env``        (i)  disk, two independent fingers H0/H1, V-groove of edges e0/e1, penalty model;
  * ``disk_env_lift``   (i') the same without workspace limits and with e1's force penalised;
  * ``capsule_gripper`` (ii) capsule, symmetric two-jaw gripper, six-edge polygon, time stepping;
  * ``disk_three``      (iii) disk, three fingers with workspace boxes, in-hand rotation, penalty model;
  * ``disk_three_ts``   (iii') the same task with the time-stepping model (sliding allowed).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from .models import (Capsule, Disk, Edge, Finger, PenaltyModel, PenaltyParams, TimeSteppingModel,
                     edge_from_points, independent_fingers, log_normal_force, normal_force, parallel_gripper)
from .transcription import Layout, MultiStageProblem

G0 = 9.81

# ============================================================================ ALL chosen values
_S20, _C20 = np.sin(np.radians(20)), np.cos(np.radians(20))

GEOMETRY: dict = {
    # --- task (i): V-groove e0 (rising to the left) / e1 (rising to the right), 20 deg slopes
    "disk_env": {
        "disk": {"radius": 0.05, "mass": 0.2},  # m, kg
        "edges": {"e0": {"point": (0.0, 0.0), "normal": (_S20, _C20)},
                  "e1": {"point": (0.0, 0.0), "normal": (-_S20, _C20)}},
        "finger_radius": 0.01,  # m
        "slope_deg": 20.0,  # deg, slope of e0 and e1
        "approach_time": 1.0,  # s, fingers' approach in the initial guess
        "guess_push_force": 1.0,  # N, finger force of the initial guess (sets its gap by eq. 2)
        "finger_start": {"H0": (-0.16, 0.16), "H1": (0.22, 0.24)},  # m, away from the object
        "workspace_x": {"H0": (-0.30, 0.10), "H1": (0.12, 0.50)},  # m, horizontal limits (Fig. 3)
        "workspace_y": (-0.05, 0.40),  # m
        "x_final": 0.30,  # m, object centre x at T (y left free: set by the contact with e1)
        "v_max": 0.6,  # m/s finger speed bound
        "a_max": 4.0,  # m/s^2 finger acceleration bound
        "f_max": 30.0,  # N contact force bound
        "weights": {"x_ref": 2.0e2, "f": 1e-2, "df": 1e-1, "a": 1e-2, "e1_force": 0.0},
    },
    # --- task (ii): convex hexagon P1..P6 listed counter-clockwise, floor P2P3, wall P3P4. Corner P3 is
    # 6 cm right of the start (3 cm of free floor beside the standing capsule, which is 12 cm long):
    # the capsule cannot lie down on P2P3 where it stands without meeting P3P4, as in Fig. 5's scene
    # ("lays on P2P3 after hitting P3P4", Sec. VI-A.2)
    "capsule_gripper": {
        "capsule": {"half_length": 0.04, "radius": 0.02, "mass": 0.1},
        "polygon": {"P1": (-0.18, 0.12), "P2": (-0.10, 0.0), "P3": (0.06, 0.0), "P4": (0.10, 0.14),
                    "P5": (0.06, 0.30), "P6": (-0.12, 0.30)},
        "tip_radius": 0.008,
        "object_start": (0.0, 0.06, np.pi / 2),  # standing on P2P3 (gap 0)
        "object_final": (0.0, 0.06, -np.pi / 2),
        "hand_start": (0.0, 0.18, 0.0, 0.10),  # x, y, phi, w (jaw opening)
        "hand_v_max": (0.5, 0.5, 4.0, 0.4),
        "hand_a_max": (6.0, 6.0, 40.0, 4.0),
        "w_range": (0.0, 0.16),
        "mu": 0.6,
        "weights": {"q_ref": 5.0, "lam_fingers": 1.0, "lam_env": 1e-2, "v_hand": 1e-3, "dv_hand": 1e-2},
    },
    # --- task (iii): three fingers at 90/210/330 deg, boxes around their home positions
    "disk_three": {
        "disk": {"radius": 0.05, "mass": 0.1},
        "gravity": (0.0, 0.0),  # horizontal plane (in-hand rotation, Fig. 7)
        "finger_radius": 0.01,
        "finger_angles_deg": (90.0, 210.0, 330.0),
        "grasp_force": 1.0,  # N, initial force-closure squeeze per finger
        "workspace_half": 0.035,  # m, half side of each finger's workspace box
        "centre_box": 0.005,  # m, half side of the box on the object centre
        "eps_pair": 0.3,  # N, f_N^i + f_N^j >= eps (Sec. IV-A)
        "v_max": 0.6,
        "a_max": 8.0,
        "f_max": 20.0,
        "weights": {"th_ref": 2.0e1, "f": 1e-2, "df": 1e-1, "a": 1e-3},
    },
}

PENALTY_HOMOTOPY = [  # Sec. IV-C: a wide, elastic funnel first, then closed to the calibrated model
    PenaltyParams(c1=100.0, c2=-0.02, c3=10.0),  # funnel open: a first, frictionally unconstrained plan
    PenaltyParams(c1=200.0, c2=-0.015, c3=0.03),
    PenaltyParams(c1=400.0, c2=-0.01, c3=0.005),
    PenaltyParams(),  # final funnel: c2 = -2 cm, c3 = 1 mm/s
]
# exact-penalty weight of the funnel slack per stage: the slack makes every stage feasible, the
# final weight makes it (nearly) exact -- a cheap slack would turn the environment's friction into
# an actuator (slip inside the funnel + a free f_T)
FUNNEL_PENALTY = [0.0, 100.0, 1e3, 1e5]
# time stepping, 9a-c: (eps, rho) per homotopy stage: relaxation a b <= eps and penalty rho * sum(a b).
# The bound is kept, inactive (eps = 1e3). With eps = inf its rows are left out of the NLP, a third
# of the constraint rows, and an iteration of capsule_gripper's paper-N stage costs 100 instead of
# 152 ms; but IPOPT's paths change (measured in a paper run, commit 23d0782): capsule_gripper's
# paper-N stage converged in 2,211 iterations (213 s) to a gait without wall P3P4 or corner P3 (1
# of its 5 claims), and disk_three_ts's coarse homotopy ended Restoration_Failed (then solved
# directly at N = 200 in 3,099 iterations, 248 s, against 842 from its N = 40 solution)
TS_HOMOTOPY = [(1e3, 1.0), (1e3, 10.0), (1e3, 100.0)]


@dataclass(frozen=True)
class TaskSpec:
    key: str
    title: str
    model: str  # "penalty" | "time-stepping"
    T: float  # s
    N_paper: int
    paper_key: str | None  # key into pacman_lab.core.paper_values.A7


TASKS = {
    "disk_env": TaskSpec("disk_env", "(i) disk, two fingers, environment edges", "penalty", 8.0, 180, "task1"),
    "disk_env_lift": TaskSpec("disk_env_lift", "(i') no workspace limits, e1 force penalised", "penalty", 8.0, 180, None),
    "capsule_gripper": TaskSpec("capsule_gripper", "(ii) capsule, underactuated gripper, hexagon", "time-stepping", 5.0, 160, "task2"),
    "disk_three": TaskSpec("disk_three", "(iii) in-hand rotation, three fingers", "penalty", 6.0, 200, "task3"),
    "disk_three_ts": TaskSpec("disk_three_ts", "(iii') in-hand rotation, time stepping (sliding)", "time-stepping", 6.0, 200, None),
}


def smoothstep(s):
    """Third-order polynomial 3 s^2 - 2 s^3 (the "smooth (third-order) suggested" trajectory)."""
    s = np.clip(s, 0.0, 1.0)
    return 3 * s**2 - 2 * s**3


def pp_vector(pp: PenaltyParams, mu: float) -> np.ndarray:
    return np.array([pp.f_n0, pp.f_hat, pp.g_hat, pp.c1, pp.c2, pp.c3, mu])


def spring_gap(f, pp: PenaltyParams) -> float:
    """Inverse of eq. 2: the gap at which the spring gives force f."""
    return pp.g_hat * np.log(f / pp.f_n0) / np.log(pp.f_hat / pp.f_n0)


# ============================================================================ penalty tasks
def _penalty_problem(name: str, model: PenaltyModel, N: int, T: float, mu: float, x0: np.ndarray,
                     ref: np.ndarray, ref_w: np.ndarray, weights: dict, force_w: np.ndarray,
                     x_lb: np.ndarray, x_ub: np.ndarray, u_lb: np.ndarray, u_ub: np.ndarray,
                     terminal: dict[int, float], pairs: list[tuple[int, int]], eps_pair: float,
                     F_ref: float, meta: dict, guess_positions: np.ndarray | None = None,
                     homotopy: list[PenaltyParams] | None = None,
                     funnel_penalty: list[float] | None = None) -> MultiStageProblem:
    """NLP (13) for the penalty model: stage column w_k = [x_bar_k, u_k, x_k+1] (eq. 6-7).

    ``guess_positions`` (3 + 2F, N+1): optional configuration trajectory (object pose, fingertips)
    for the initial guess; velocities, accelerations and the eq. 2 forces are derived from it.
    Without it the guess is the paper's crude one: x_0 mapped to every stage (Sec. IV-C).
    """
    nx, nu, nc, F = model.nx, model.nu, model.n_contacts, model.n_fingers
    h = T / N
    layout = Layout([("xbar", nx), ("u", nu), ("x", nx)])

    def stage(wp, w, r, p):
        xk, uprev = wp[nx + nu :], wp[nx : nx + nu]
        xbar, u, x1 = w[:nx], w[nx : nx + nu], w[nx + nu :]
        eq, ineq = model.interval_constraints(xk, xbar, u, x1, h, p)
        extra = [model.finger_env_gaps(x1)]
        _, fn, ft = model.forces(u, p[6])
        for i, j in pairs:
            extra.append(fn[i] + fn[j] - eps_pair)
        g = ca.vertcat(eq, ineq, *extra)
        a, fn_prev, ft_prev = model.forces(uprev, p[6])
        fw = ca.DM(force_w)
        l = weights["f"] * ca.sumsqr(fw * ca.vertcat(fn, ft) / F_ref)
        l += weights["df"] * ca.sumsqr(fw * ca.vertcat(fn - fn_prev, ft - ft_prev) / F_ref)
        l += weights["a"] * ca.sumsqr(model.split_u(u)[0])
        l += ca.sumsqr(ca.DM(ref_w) * (x1[0:3] - r))
        l += weights.get("e1_force", 0.0) * ca.sumsqr(fn[-1] / F_ref)
        l += p[7] * ca.sum1(model.funnel_slack(u)) / 0.01  # exact penalty of the funnel slack (per cm/s)
        return g, h * l

    n_eq, n_in = 2 * nx + nc, 2 * nc
    n_extra = F * len(model.edges) + len(pairs)
    lbg = np.r_[np.zeros(n_eq), np.zeros(n_in + n_extra)]
    ubg = np.r_[np.zeros(n_eq), np.full(n_in + n_extra, np.inf)]
    xs = np.r_[0.05, 0.05, 1.0, 0.1, 0.1, 1.0, np.full(2 * F, 0.05), np.full(2 * F, 0.1)]
    f_s = 5.0 if model.log_force else F_ref  # scale of the force controls (ln f_N: a few e-folds)
    us = np.r_[np.ones(2 * F), np.full(nc, f_s), np.ones(nc), np.full(nc, 0.1)]
    w_scale = np.r_[xs, us, xs]
    gs_eq = np.r_[xs, xs, np.full(nc, 1.0 if model.log_force else F_ref)]
    if model.log_force:  # physical force bounds -> bounds on ln f_N
        u_lb, u_ub = u_lb.copy(), u_ub.copy()
        fsl = slice(2 * F, 2 * F + nc)
        u_ub[fsl] = np.log(u_ub[fsl])
        u_lb[fsl] = np.where(u_lb[fsl] > 0, np.log(np.maximum(u_lb[fsl], 1e-300)), -np.inf)
    g_scale = np.r_[gs_eq, np.full(2 * nc, 0.1), np.full(n_extra, 0.05 if n_extra else 1)]
    if pairs:
        g_scale[-len(pairs):] = F_ref
    lbw = np.tile(np.r_[x_lb, u_lb, x_lb][:, None], (1, N))
    ubw = np.tile(np.r_[x_ub, u_ub, x_ub][:, None], (1, N))
    for i, v in terminal.items():
        lbw[nx + nu + i, -1] = ubw[nx + nu + i, -1] = v
    homotopy = PENALTY_HOMOTOPY if homotopy is None else homotopy
    funnel_penalty = FUNNEL_PENALTY if funnel_penalty is None else funnel_penalty
    pp = homotopy[0]
    guess = np.zeros((layout.size, N))
    xsym = ca.SX.sym("x", nx)
    force_law = log_normal_force if model.log_force else normal_force
    fn_expr = ca.vertcat(*[force_law(c[0], pp.f_n0, pp.f_hat, pp.g_hat) for c in model.contacts(xsym)])
    fn_fun = ca.Function("fn", [xsym], [fn_expr])
    if guess_positions is None:
        X = np.repeat(x0[:, None], N + 1, axis=1)  # the paper's crude guess: x_0 at every stage (Sec. IV-C)
    else:
        # positions given; velocities by differences so that the guess satisfies eq. 6 for the
        # configuration rows (the object's velocity rows are left to the solver)
        P = np.asarray(guess_positions, float)
        V = np.zeros_like(P)
        V[:, 1:-1] = (P[:, 2:] - P[:, :-2]) / (2 * h)
        X = np.r_[P[:3], V[:3], P[3:], V[3:]]
        X[:, 0] = x0
    X = np.clip(X, x_lb[:, None], x_ub[:, None])
    X[:, 0] = x0
    for k in range(N):
        xb = 0.5 * (X[:, k] + X[:, k + 1])
        fng = np.minimum(np.array(fn_fun(xb)).ravel(), u_ub[2 * F : 2 * F + nc])
        a = np.clip((X[6 + 2 * F :, k + 1] - X[6 + 2 * F :, k]) / h, u_lb[: 2 * F], u_ub[: 2 * F])
        ug = np.r_[a, fng, np.zeros(nc), np.zeros(nc)]
        guess[:, k] = np.r_[xb, ug, X[:, k + 1]]
    w_init = np.r_[x0, np.r_[np.zeros(2 * F), np.array(fn_fun(x0)).ravel(), np.zeros(2 * nc)], x0]
    return MultiStageProblem(
        name=name, N=N, h=h, layout=layout, nx=nx, stage=stage, lbg=lbg, ubg=ubg, lbw=lbw, ubw=ubw,
        w_init=w_init, ref=ref, p_names=["f_N0", "f_hat", "g_hat", "c1", "c2", "c3", "mu", "rho_funnel"],
        homotopy=[np.r_[pp_vector(p, mu), r] for p, r in zip(homotopy, funnel_penalty)], w_scale=w_scale, g_scale=g_scale,
        guess=guess, meta=meta, midpoint=("xbar", "x", nx))


def build_disk_env(N: int, lift_variant: bool = False) -> tuple[PenaltyModel, MultiStageProblem]:
    """Task (i) (and its variant (i') when ``lift_variant``): Fig. 3-4."""
    G = GEOMETRY["disk_env"]
    spec = TASKS["disk_env_lift" if lift_variant else "disk_env"]
    disk = Disk(**G["disk"])
    edges = [Edge(k, v["point"], v["normal"]) for k, v in G["edges"].items()]
    fingers = [Finger("H0", G["finger_radius"]), Finger("H1", G["finger_radius"])]
    model = PenaltyModel(disk, fingers, edges, (0.0, -G0))
    mu = 2.0
    # initial static equilibrium in the groove with the final spring calibration
    weight = disk.mass * G0
    f_eq = weight / (2 * _C20)
    g_eq = spring_gap(f_eq, PENALTY_HOMOTOPY[-1])
    y0 = (disk.radius + g_eq) / _C20
    x0 = np.r_[0.0, y0, 0.0, 0, 0, 0, *G["finger_start"]["H0"], *G["finger_start"]["H1"], np.zeros(4)]
    nx, nu, nc = model.nx, model.nu, model.n_contacts
    t = np.arange(1, N + 1) * spec.T / N
    ref = np.zeros((3, N))
    ref[0] = G["x_final"] * smoothstep(t / spec.T)
    w = dict(G["weights"])
    ref_w = np.array([np.sqrt(w["x_ref"]), 0.0, 0.0])  # low-weight suggested x trajectory only
    wx = G["workspace_x"]
    big = 10.0
    x_lb = np.r_[-big, -big, -big, -big, -big, -big, -big, G["workspace_y"][0], -big, G["workspace_y"][0], np.full(4, -G["v_max"])]
    x_ub = np.r_[big, big, big, big, big, big, big, G["workspace_y"][1], big, G["workspace_y"][1], np.full(4, G["v_max"])]
    if not lift_variant:
        x_lb[6], x_ub[6] = wx["H0"]
        x_lb[8], x_ub[8] = wx["H1"]
    u_lb = np.r_[np.full(4, -G["a_max"]), np.full(nc, -np.inf), np.full(nc, -1.0), np.zeros(nc)]  # f_N >= 0 by eq. 2 itself
    u_ub = np.r_[np.full(4, G["a_max"]), np.full(nc, G["f_max"]), np.full(nc, 1.0), np.full(nc, np.inf)]
    force_w = np.r_[1.0, 1.0, 0.1, 0.1, 1.0, 1.0, 0.1, 0.1]  # fingers' forces cost more than the environment's
    if lift_variant:
        w["e1_force"] = 5.0
    # terminal: centre x, zero velocity; orientation free (and y, set by the contact with e1)
    terminal = {0: G["x_final"], 3: 0.0, 4: 0.0, 5: 0.0}
    # guess of the object height along the suggested path: resting in the groove / on e1
    ref[1] = (disk.radius + g_eq) / _C20 + np.abs(ref[0]) * _S20 / _C20
    ref_w = np.r_[ref_w[0], 0.0, 0.0]
    guess = _disk_env_guess(G, x0, t, ref[0], lift_variant, x_lb, x_ub)
    prob = _penalty_problem(spec.key, model, N, spec.T, mu, x0, ref, ref_w, w, force_w, x_lb, x_ub, u_lb, u_ub,
                            terminal, [], 0.0, weight, {"spec": spec, "x0": x0}, guess_positions=guess,
                            # with fingers at the disk in the guess, the wide-open first stage is not
                            # needed (and lets the environment's friction act as an actuator): start closed
                            homotopy=PENALTY_HOMOTOPY[1:], funnel_penalty=FUNNEL_PENALTY[1:])
    return model, prob


def _disk_env_guess(G: dict, x0: np.ndarray, t: np.ndarray, ref_x: np.ndarray, lift: bool,
                    x_lb: np.ndarray, x_ub: np.ndarray) -> np.ndarray:
    """Configuration guess (3 + 4, N+1) for task (i)/(i'): the object on its suggested x path.

    Task (i): the disk rolls on e1 (theta = -s/R at the resting gap of its weight). A round tip
    that neither slips nor separates travels around the disk at the rate R/(R + r) of the disk's
    rotation (eq. 4 with zero sliding velocity), so a pushing finger starts at the disk's rear
    (the up-slope push direction) and is carried over its top. The guess lets the pushing finger
    ride along until it would leave its workspace, then the other one engages at the rearmost point
    of the disk it can reach; a free finger waits at its workspace limit. Task (i'): the disk lifted
    2 cm and squeezed between the fingers on its left and right. The fingers approach from their
    start positions within ``approach_time``. Forces are not guessed: eq. 2 gives them.
    """
    R, r = G["disk"]["radius"], G["finger_radius"]
    pp = PENALTY_HOMOTOPY[-1]
    a = np.radians(G["slope_deg"])
    m = G["disk"]["mass"]
    g_e1 = spring_gap(m * G0 * np.cos(a), pp)
    xs = np.r_[0.0, ref_x]
    y = (R + g_e1 + np.abs(xs) * np.sin(a)) / np.cos(a)
    th = -xs / np.cos(a) / R  # rolling without slip on e1 (clockwise when moving right)
    tt = np.r_[0.0, t]
    ta = G["approach_time"]
    d = R + r + spring_gap(G["guess_push_force"], pp)  # centre-to-tip distance at the pushing force
    if lift:
        y = y + 0.02 * smoothstep((tt - ta) / ta)
        th = np.zeros_like(xs)
    y[0] = x0[1]
    kappa = R / (R + r)
    tips = np.zeros((4, tt.size))
    lo = [x_lb[6], x_lb[8]]
    hi = [x_ub[6], x_ub[8]]
    rear = np.radians(180.0 + G["slope_deg"])
    active, phi = 0, rear
    for k in range(tt.size):
        c = np.array([xs[k], y[k]])
        if lift:
            tips[:, k] = np.r_[c + d * np.array([-1.0, 0.0]), c + d * np.array([1.0, 0.0])]
            continue
        if k > 0:
            phi += kappa * (th[k] - th[k - 1])  # carried over the disk without slip
        p = c + d * np.array([np.cos(phi), np.sin(phi)])
        if not lo[active] <= p[0] <= hi[active]:
            # handover in the guess: the other finger takes the rearmost point it can reach
            active = 1 - active
            for ang in np.linspace(rear, np.radians(60.0), 80):
                q = c + d * np.array([np.cos(ang), np.sin(ang)])
                if lo[active] <= q[0] <= hi[active]:
                    phi = ang
                    break
            p = c + d * np.array([np.cos(phi), np.sin(phi)])
        tips[2 * active : 2 * active + 2, k] = p
        o = 1 - active
        tips[2 * o : 2 * o + 2, k] = [np.clip(c[0], lo[o], hi[o]), c[1] + d + 0.03]  # waiting above
    for j in range(2):
        s_app = smoothstep(tt / ta)
        start = x0[6 + 2 * j : 8 + 2 * j]
        tips[2 * j : 2 * j + 2] = start[:, None] + s_app * (tips[2 * j : 2 * j + 2] - start[:, None])
    return np.r_[xs[None], y[None], th[None], tips]


def build_disk_three(N: int) -> tuple[PenaltyModel, MultiStageProblem]:
    """Task (iii), penalty model: Fig. 7-8."""
    G = GEOMETRY["disk_three"]
    spec = TASKS["disk_three"]
    disk = Disk(**G["disk"])
    fingers = [Finger(f"H{i}", G["finger_radius"]) for i in range(3)]
    model = PenaltyModel(disk, fingers, [], G["gravity"])
    mu = 1.5
    home, x0f = _three_finger_home(G, PENALTY_HOMOTOPY[-1])
    x0 = np.r_[0, 0, 0, 0, 0, 0, x0f, np.zeros(6)]
    t = np.arange(1, N + 1) * spec.T / N
    ref = np.zeros((3, N))
    ref[2] = 2 * np.pi * smoothstep(t / spec.T)
    ref_w = np.array([0.0, 0.0, np.sqrt(G["weights"]["th_ref"])])
    b, hw, big = G["centre_box"], G["workspace_half"], 10.0
    x_lb = np.r_[-b, -b, -big, -big, -big, -big, (home - hw), np.full(6, -G["v_max"])]
    x_ub = np.r_[b, b, big, big, big, big, (home + hw), np.full(6, G["v_max"])]
    nc = 3
    u_lb = np.r_[np.full(6, -G["a_max"]), np.full(nc, -np.inf), np.full(nc, -1.0), np.zeros(nc)]  # f_N >= 0 by eq. 2
    u_ub = np.r_[np.full(6, G["a_max"]), np.full(nc, G["f_max"]), np.full(nc, 1.0), np.full(nc, np.inf)]
    terminal = {2: 2 * np.pi, 3: 0.0, 4: 0.0, 5: 0.0}
    pairs = [(0, 1), (1, 2), (2, 0)]
    # the gait's many make/break events stall the adaptive barrier update; monotone converges
    prob = _penalty_problem(spec.key, model, N, spec.T, mu, x0, ref, ref_w, G["weights"], np.ones(6), x_lb, x_ub,
                            u_lb, u_ub, terminal, pairs, G["eps_pair"], 1.0,
                            {"spec": spec, "x0": x0, "ipopt": {"ipopt.mu_strategy": "monotone"}})
    return model, prob


def _three_finger_home(G, pp):
    """Finger home positions (box centres) and the initial squeezing positions (force closure)."""
    R, r = G["disk"]["radius"], G["finger_radius"]
    ang = np.radians(G["finger_angles_deg"])
    dirs = np.c_[np.cos(ang), np.sin(ang)]
    g0 = spring_gap(G["grasp_force"], pp)
    home = (dirs * (R + r)).ravel()
    start = (dirs * (R + r + g0)).ravel()
    return home, start


# ============================================================================ time-stepping tasks
def _ts_problem(name: str, model: TimeSteppingModel, N: int, T: float, mu: float, q0, v0, q_ref: np.ndarray,
                ref_w: np.ndarray, weights: dict, q_lb, q_ub, vh_max, ah_max, terminal: dict[int, float],
                lam_ref: float, meta: dict, pairs: list[tuple[int, int]] = (), eps_pair: float = 0.0,
                guess_q: np.ndarray | None = None, guess_lam_n: np.ndarray | None = None) -> MultiStageProblem:
    """NLP (13) for the time-stepping model: w_k = [lambda_N, lambda_T, gamma, q_k+1, v_k+1] (eq. 8-9).

    ``pairs``: the two-finger contact inequalities of Sec. IV-A in impulse form,
    lambda_N^i + lambda_N^j >= eps_pair h. ``guess_q`` (nq, N): configuration guess (velocities by
    differences); ``guess_lam_n`` (c, N): normal-impulse guess. Without them the guess is q_0 with
    the suggested q_O components and small uniform impulses.

    Complementarity (9a-c): a >= 0, b >= 0, and the scaled products (a/a_s)(b/b_s) penalised in the
    cost with the weight rho that ``TS_HOMOTOPY`` raises stage by stage. A Scholtes bound
    (a/a_s)(b/b_s) <= eps is among the constraints when a stage of ``TS_HOMOTOPY`` has a finite
    eps; as set it is inactive (eps = 1e3), and with eps = inf it is left out.
    """
    c, nq = model.n_contacts, model.nq
    h = T / N
    layout = Layout([("lam_n", c), ("lam_t", 2 * c), ("gam", c), ("q", nq), ("v", nq)])
    finite = [bool(np.isfinite(e)) for e, _ in TS_HOMOTOPY]
    if any(finite) and not all(finite):
        # the rows are the NLP's structure, the same in every stage: eps = inf there would put -inf in g
        raise ValueError(f"tasks.TS_HOMOTOPY: eps must be finite in every stage or inf in every stage "
                         f"(no Scholtes rows), got {[e for e, _ in TS_HOMOTOPY]}")
    scholtes = all(finite)  # rows of the bound a b <= eps, or none
    L_ref, v_ref = 0.01, 0.1
    nt = model.n_tips

    def stage(wp, w, r, p):
        mu_p, eps, rho = p[0], p[1], p[2]
        d = layout.split(w)
        dp = layout.split(wp)
        qk, vk = dp["q"], dp["v"]
        eq8, cpairs = model.step_residuals(qk, vk, d["q"], d["v"], d["lam_n"], d["lam_t"], d["gam"], h, mu_p)
        scale = {"9a": (lam_ref, L_ref), "9b": (lam_ref, v_ref), "9c": (v_ref, lam_ref)}
        bs, prods = [], []
        for kind, a, b in cpairs:
            sa, sb = scale[kind]
            bs.append(b / sb)
            prods.append((a / sa) * (b / sb))
        bs, prods = ca.vertcat(*bs), ca.vertcat(*prods)
        dv_h = (d["v"][3:] - vk[3:]) / h
        pair_rows = [(d["lam_n"][i] + d["lam_n"][j] - eps_pair * h) / lam_ref for i, j in pairs]
        g = ca.vertcat(eq8, bs, *([prods - eps] if scholtes else []), dv_h, model.tip_env_gaps(d["q"]), *pair_rows)
        lam_f = ca.vertcat(d["lam_n"][:nt], d["lam_t"][: 2 * nt]) / lam_ref
        lam_e = ca.vertcat(d["lam_n"][nt:], d["lam_t"][2 * nt :]) / lam_ref
        l = weights["lam_fingers"] * ca.sumsqr(lam_f) + weights["lam_env"] * ca.sumsqr(lam_e)
        l += weights["v_hand"] * ca.sumsqr(d["v"][3:]) + weights["dv_hand"] * ca.sumsqr(dv_h) * h**2
        l += ca.sumsqr(ca.DM(ref_w) * (d["q"][0:3] - r))
        l += rho * ca.sum1(prods)
        return g, h * l

    npair = 4 * c
    n_tipenv = nt * len(model.edges)
    nh = model.hand.nq
    npr = len(pairs)
    nsch = npair if scholtes else 0
    lbg = np.r_[np.zeros(nq + 3), np.zeros(npair), np.full(nsch, -np.inf), -np.asarray(ah_max), np.zeros(n_tipenv), np.zeros(npr)]
    ubg = np.r_[np.zeros(nq + 3), np.full(npair, np.inf), np.zeros(nsch), np.asarray(ah_max), np.full(n_tipenv, np.inf),
                np.full(npr, np.inf)]
    qs = np.r_[0.05, 0.05, 1.0, np.full(nh, 0.05)]
    vs = np.r_[0.1, 0.1, 1.0, np.full(nh, 0.1)]
    w_scale = np.r_[np.full(c, lam_ref), np.full(2 * c, lam_ref), np.full(c, v_ref), qs, vs]
    g_scale = np.r_[qs * h * 10, np.full(3, lam_ref), np.ones(npair), np.ones(nsch), np.asarray(ah_max), np.full(n_tipenv, 0.05),
                    np.ones(npr)]
    big = 10.0
    lbw = np.tile(np.r_[np.zeros(4 * c), q_lb, -big, -big, -big, -np.asarray(vh_max)][:, None], (1, N))
    ubw = np.tile(np.r_[np.full(4 * c, 50 * lam_ref), q_ub, big, big, big, np.asarray(vh_max)][:, None], (1, N))
    for i, v in terminal.items():
        lbw[4 * c + i, -1] = ubw[4 * c + i, -1] = v
    guess = np.zeros((layout.size, N))
    if guess_q is not None:
        Qg = np.c_[np.asarray(q0, float), np.asarray(guess_q, float)]
        Vg = np.diff(Qg, axis=1) / h  # backward Euler, eq. 8a
        Vg[3:] = np.clip(Vg[3:], -np.asarray(vh_max)[:, None], np.asarray(vh_max)[:, None])
    for k in range(N):
        if guess_q is not None:
            qg, vg = Qg[:, k + 1], Vg[:, k]
        else:
            qg = np.array(q0, float).copy()
            qg[0:3] = np.where(ref_w > 0, q_ref[:, k], qg[0:3])
            vg = v0
        ln = np.full(c, 0.1 * lam_ref) if guess_lam_n is None else guess_lam_n[:, k]
        guess[:, k] = np.r_[ln, np.full(2 * c, 0.1 * lam_ref), np.full(c, 0.1 * v_ref), qg, vg]
    w_init = np.r_[np.zeros(4 * c), q0, v0]
    return MultiStageProblem(
        name=name, N=N, h=h, layout=layout, nx=2 * nq, stage=stage, lbg=lbg, ubg=ubg, lbw=lbw, ubw=ubw,
        w_init=w_init, ref=q_ref, p_names=["mu", "eps", "rho"],
        homotopy=[np.array([mu, e, r]) for e, r in TS_HOMOTOPY], w_scale=w_scale, g_scale=g_scale,
        guess=guess, meta={**meta, "lam_ref": lam_ref, "L_ref": L_ref, "v_ref": v_ref,
                           # the adaptive barrier update stalls on the degenerate complementarity tail
                           "ipopt": {"ipopt.mu_strategy": "monotone"}})


def build_capsule_gripper(N: int) -> tuple[TimeSteppingModel, MultiStageProblem]:
    """Task (ii): Fig. 5-6."""
    G = GEOMETRY["capsule_gripper"]
    spec = TASKS["capsule_gripper"]
    cap = Capsule(**G["capsule"])
    P = G["polygon"]
    names = list(P)
    edges = [edge_from_points(f"P{a[1:]}P{b[1:]}", P[a], P[b]) for a, b in zip(names, names[1:] + names[:1])]
    model = TimeSteppingModel(cap, parallel_gripper(G["tip_radius"]), edges, (0.0, -G0))
    q0 = np.r_[G["object_start"], G["hand_start"]]
    v0 = np.zeros(model.nq)
    t = np.arange(1, N + 1) * spec.T / N
    qref = np.zeros((3, N))
    qref[0], qref[1] = G["object_start"][0], G["object_start"][1]
    qref[2] = G["object_start"][2] + (G["object_final"][2] - G["object_start"][2]) * smoothstep(t / spec.T)
    ref_w = np.array([0.0, 0.0, np.sqrt(G["weights"]["q_ref"])])
    big = 10.0
    q_lb = np.r_[-big, -big, -big, -0.3, -0.1, -2 * np.pi, G["w_range"][0]]
    q_ub = np.r_[big, big, big, 0.3, 0.5, 2 * np.pi, G["w_range"][1]]
    terminal = {i: v for i, v in enumerate(G["object_final"])}
    terminal.update({model.nq + i: 0.0 for i in range(3)})
    lam_ref = cap.mass * G0 * spec.T / N
    q_g, lam_g = _capsule_guess(G, cap, model, t, qref[2], lam_ref)
    prob = _ts_problem(spec.key, model, N, spec.T, G["mu"], q0, v0, qref, ref_w, G["weights"], q_lb, q_ub,
                       G["hand_v_max"], G["hand_a_max"], terminal, lam_ref, {"spec": spec, "q0": q0},
                       guess_q=q_g, guess_lam_n=lam_g)
    return model, prob


def _capsule_guess(G: dict, cap: Capsule, model: TimeSteppingModel, t: np.ndarray, th: np.ndarray,
                   lam_ref: float) -> tuple[np.ndarray, np.ndarray]:
    """Configuration and normal-impulse guess (nq, N), (c, N) for task (ii), on the suggested q_O(t).

    The gait the text describes (Sec. VI-A.2, Fig. 6), kinematically: the capsule is lifted and
    moved right so that, tipped clockwise about its lower end, it lays on P2P3 with its upper end
    against P3P4 (q_O = 0); then, that end held in corner P3, it is pivoted about it to q_O = -pi/2
    (sliding on P2P3 and P3P4); finally it is slid back on P2P3 to the start position. The gripper's
    jaws are closed on the capsule's sides. Impulses: the weight on P2P3, a share on P3P4 while
    pivoting, the jaws' squeeze. The optimiser keeps all timing and impulses free.
    """
    L, r, rt = cap.half_length, cap.radius, G["tip_radius"]
    P = G["polygon"]
    p3, p4 = np.asarray(P["P3"], float), np.asarray(P["P4"], float)
    u = (p4 - p3) / np.linalg.norm(p4 - p3)
    nw = np.array([-u[1], u[0]])
    y_e = P["P2"][1] + r
    # end centre touching both the floor P2P3 (height y_e) and the wall P3P4 (distance r)
    x_e = p3[0] + (r - (y_e - p3[1]) * nw[1]) / nw[0]
    E = np.array([x_e, y_e])
    B = E - 2 * L * np.array([1.0, 0.0])  # lower end while tipping (flat: the other end at E)
    x0 = np.asarray(G["object_start"][:2], float)
    T = t[-1]
    a = np.c_[np.cos(th), np.sin(th)]
    c = np.zeros((t.size, 2))
    t_move, t_back = 0.2 * T, 0.85 * T
    for k, tk in enumerate(t):
        if th[k] >= 0:  # lift, move right, tip about the lower end
            s = smoothstep(tk / t_move)
            b = (x0 - L * np.array([0.0, 1.0])) + s * (B - (x0 - L * np.array([0.0, 1.0])))
            b = b + np.array([0.0, 0.01 * np.sin(np.pi * min(tk / t_move, 1.0))])
            c[k] = b + L * a[k]
        else:  # pivot about the end in corner P3
            c[k] = E - L * a[k]
        if tk > t_back:  # slide back on P2P3, slightly lifted
            s = smoothstep((tk - t_back) / (T - t_back))
            c[k] = (1 - s) * c[k] + s * x0 + np.array([0.0, 0.005 * np.sin(np.pi * s)])
    w = 2 * (r + rt)
    q = np.r_[c.T, th[None], c.T, (th + np.pi / 2)[None], np.full((1, t.size), w)]
    names = model.contact_names()
    lam = np.zeros((model.n_contacts, t.size))
    lam[names.index("H0")] = lam[names.index("H1")] = 0.5 * lam_ref
    lam[names.index("P2P3")] = lam_ref
    lam[names.index("P3P4"), th < 0] = 0.5 * lam_ref
    return q, lam


def build_disk_three_ts(N: int) -> tuple[TimeSteppingModel, MultiStageProblem]:
    """Task (iii'), the in-hand rotation with the time-stepping model (sliding allowed)."""
    G = GEOMETRY["disk_three"]
    spec = TASKS["disk_three_ts"]
    disk = Disk(**G["disk"])
    model = TimeSteppingModel(disk, independent_fingers(3, G["finger_radius"]), [], G["gravity"])
    home, _ = _three_finger_home(G, PENALTY_HOMOTOPY[-1])
    q0 = np.r_[0.0, 0.0, 0.0, home]  # fingers touching (gap 0)
    v0 = np.zeros(model.nq)
    t = np.arange(1, N + 1) * spec.T / N
    qref = np.zeros((3, N))
    qref[2] = 2 * np.pi * smoothstep(t / spec.T)
    ref_w = np.array([0.0, 0.0, np.sqrt(G["weights"]["th_ref"])])
    b, hw = G["centre_box"], G["workspace_half"]
    q_lb = np.r_[-b, -b, -10.0, home - hw]
    q_ub = np.r_[b, b, 10.0, home + hw]
    terminal = {2: 2 * np.pi, model.nq: 0.0, model.nq + 1: 0.0, model.nq + 2: 0.0}
    lam_ref = 1.0 * spec.T / N  # 1 N impulse scale
    w = {"q_ref": G["weights"]["th_ref"], "lam_fingers": 1e-1, "lam_env": 0.0, "v_hand": 1e-3, "dv_hand": 1e-3}
    # "the same problem" (Sec. VI-B): also the pairwise two-finger contact inequalities of Sec. IV-A
    # (else the optimum flicks the disk once with tiny impulses and lets it coast, no finger in
    # contact); guess: the fingers hold the initial squeeze at home while the disk turns on the
    # suggested rotation under them (i.e. sliding at every finger), forces and timing left free
    pairs = [(0, 1), (1, 2), (2, 0)]
    lam_g = np.full((3, N), G["grasp_force"] * spec.T / N)
    q_g = np.repeat(q0[:, None], N, axis=1)
    q_g[2] = qref[2]
    prob = _ts_problem(spec.key, model, N, spec.T, 1.5, q0, v0, qref, ref_w, w, q_lb, q_ub,
                       np.full(6, G["v_max"]), np.full(6, G["a_max"]), terminal, lam_ref, {"spec": spec, "q0": q0},
                       pairs=pairs, eps_pair=G["eps_pair"], guess_q=q_g, guess_lam_n=lam_g)
    return model, prob


BUILDERS = {
    "disk_env": lambda N: build_disk_env(N, False),
    "disk_env_lift": lambda N: build_disk_env(N, True),
    "capsule_gripper": build_capsule_gripper,
    "disk_three": build_disk_three,
    "disk_three_ts": build_disk_three_ts,
}


def build(task: str, N: int):
    """(model, MultiStageProblem) of ``task`` with N intervals over the task's fixed horizon T."""
    if task not in BUILDERS:
        raise KeyError(f"unknown task {task!r}: choose one of {', '.join(BUILDERS)}")
    if N < 2:
        raise ValueError(f"N must be >= 2 intervals, got {N}")
    return BUILDERS[task](N)


def gap_slip_function(model: TimeSteppingModel) -> ca.Function:
    """(q, v) -> (g_N, slip): every contact's normal gap (9a) and tangential slip rate (9b)."""
    qs, vs = ca.SX.sym("q", model.nq), ca.SX.sym("v", model.nq)
    cs = model.contacts(qs, vs)
    return ca.Function("gap_slip", [qs, vs], [ca.vertcat(*[x[0] for x in cs]), ca.vertcat(*[x[4] for x in cs])])


def ts_consistent_guess(model: TimeSteppingModel, prob: MultiStageProblem, G: np.ndarray) -> np.ndarray:
    """A time-stepping guess (nw, N) made consistent with eq. 8a and the inequalities of 9a-c.

    ``G`` is a guess for ``prob`` interpolated from a coarser solution (``interpolate_guess``): its
    object poses, interpolated linearly between coarse steps, cut into the edges (the capsule pivoting
    in corner P3: up to 2.4 cm at N = 160 from N = 20) and its slip rates and tangential impulses
    do not match. Here: the hand configuration is re-integrated from the guessed hand velocities by
    eq. 8a (q_H,k+1 = q_H,k + h v_H,k+1, so the hand accelerations stay those of the coarse
    solution); each object pose is moved to the nearest one that penetrates nothing (g_N >= 0 of 9a
    for every contact), within the bounds (the terminal pose stays), and the hand's too where that
    alone cannot do it; the velocities then follow by eq. 8a;
    each tangential impulse is clipped into the friction cone (9c) and gamma set to the slip speed
    (9b). Only eq. 8b is left unbalanced.
    """
    lay, N, h = prob.layout, prob.N, prob.h
    nq = model.nq
    sq, sv = lay.slice("q"), lay.slice("v")
    G = np.array(G, float, copy=True)
    q0 = prob.w_init[sq]
    vh = G[sv][3:]
    Q = G[sq].copy()
    Q[3:] = np.clip(q0[3:, None] + np.cumsum(h * vh, axis=1), prob.lbw[sq][3:], prob.ubw[sq][3:])
    gap_slip = gap_slip_function(model)
    # nearest penetration-free pose: the object's alone (distances scaled by 1 cm and 0.1 rad), or
    # where none exists with the hand where it is (the terminal pose is fixed), with the hand's too
    x, target = ca.SX.sym("x", nq), ca.SX.sym("target", nq)
    wx = np.r_[100.0, 100.0, 10.0, np.full(nq - 3, 1000.0)]  # the hand moves 10x less readily
    project = ca.nlpsol("project", "ipopt", {"x": x, "p": target, "f": ca.sumsqr(ca.DM(wx) * (x - target)),
                                             "g": gap_slip(x, ca.DM.zeros(nq))[0]},
                        {"ipopt.print_level": 0, "print_time": False})
    for k in range(N):
        lo, hi = prob.lbw[sq][:, k], prob.ubw[sq][:, k]
        for free in (3, nq):  # pose entries free to move
            lb, ub = np.r_[lo[:free], Q[free:, k]], np.r_[hi[:free], Q[free:, k]]
            r = project(x0=np.clip(Q[:, k], lb, ub), p=Q[:, k], lbx=lb, ubx=ub, lbg=0.0, ubg=np.inf)
            if project.stats()["success"]:
                break
        else:
            raise RuntimeError(f"{prob.name}: no penetration-free configuration near the guess at step {k + 1} "
                               f"({project.stats()['return_status']})")
        Q[:, k] = np.array(r["x"]).ravel()
    V = np.clip(np.diff(np.c_[q0, Q], axis=1) / h, prob.lbw[sv], prob.ubw[sv])
    lam_n, lam_t, gam = G[lay.slice("lam_n")], G[lay.slice("lam_t")], G[lay.slice("gam")]
    mu = float(prob.homotopy[-1][0])
    for k in range(N):
        slip = np.array(gap_slip(Q[:, k], V[:, k])[1]).ravel()
        f = np.clip(lam_t[0::2, k] - lam_t[1::2, k], -mu * lam_n[:, k], mu * lam_n[:, k])
        lam_t[0::2, k], lam_t[1::2, k] = np.maximum(f, 0.0), np.maximum(-f, 0.0)
        gam[:, k] = np.abs(slip)
    G[sq], G[sv] = Q, V
    G[lay.slice("lam_t")], G[lay.slice("gam")] = lam_t, gam
    return np.clip(G, prob.lbw, prob.ubw)
