"""Planar contact models of A.7 Sec. III: penalty model (eq. 2-7) and velocity-based time stepping (eq. 8-9).

Everything here is written with CasADi operators so that the same expressions can be built on
``SX`` (scalar graphs, the "low-level functions" of Sec. V-D) or on ``MX`` symbols (benchmark).

Conventions (planar, world frame, y up):

* object pose ``q_O = (x, y, theta)``, twist ``v_O = (vx, vy, omega)``;
* for every contact ``i`` the geometry gives the normal gap ``g_N`` (positive = separated), the
  unit normal ``n`` pointing *out of the object* towards the other body, the contact point ``p``
  on the object and the velocity of the other body's material point at the contact;
* the force the contact applies on the object is ``-f_N n + f_T t`` with ``t = perp(n)``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import casadi as ca
import numpy as np


# ----------------------------------------------------------------------------- small helpers
def perp(v):
    """90 deg counter-clockwise rotation of a planar vector."""
    return ca.vertcat(-v[1], v[0])


def cross2(a, b):
    """z-component of the planar cross product a x b."""
    return a[0] * b[1] - a[1] * b[0]


def smooth_norm(v, eps=1e-9):
    """|v| made differentiable at 0 (the gap of a finger sitting on the centre is never used)."""
    return ca.sqrt(ca.dot(v, v) + eps)


def smooth_min(a, b, beta):
    """Soft minimum -(1/beta) log(exp(-beta a) + exp(-beta b)), shifted for overflow safety."""
    m = ca.fmin(a, b)
    return m - ca.log(ca.exp(-beta * (a - m)) + ca.exp(-beta * (b - m))) / beta


def softplus(z):
    """log(1 + exp(z)) without overflow."""
    return ca.fmax(z, 0) + ca.log1p(ca.exp(-ca.fabs(z)))


# ----------------------------------------------------------------------------- geometry
@dataclass(frozen=True)
class Edge:
    """Environment edge as a line through ``point`` with unit normal ``normal`` into the free space."""

    name: str
    point: tuple[float, float]
    normal: tuple[float, float]

    def signed_distance(self, p):
        return (p[0] - self.point[0]) * self.normal[0] + (p[1] - self.point[1]) * self.normal[1]


def edge_from_points(name: str, a, b) -> Edge:
    """Edge P_a P_b of a polygon traversed counter-clockwise: the free side is on the left."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    d = (b - a) / np.linalg.norm(b - a)
    return Edge(name, (float(a[0]), float(a[1])), (float(-d[1]), float(d[0])))


@dataclass(frozen=True)
class Disk:
    radius: float  # m
    mass: float  # kg

    @property
    def inertia(self) -> float:  # kg m^2, solid disk
        return 0.5 * self.mass * self.radius**2

    def point_contact(self, qo, p, r_tip):
        """Gap, outward normal and contact point between the disk and a round tip at ``p``."""
        c = qo[0:2]
        d = p - c
        dist = smooth_norm(d)
        n = d / dist
        return dist - self.radius - r_tip, n, c + self.radius * n

    def edge_contact(self, qo, edge: Edge):
        c = qo[0:2]
        ne = ca.DM(edge.normal)
        g = edge.signed_distance(c) - self.radius
        n = -ne  # out of the object towards the wall
        return g, n, c + self.radius * n

    def outline(self, qo, n=64):
        t = np.linspace(0, 2 * np.pi, n)
        return np.c_[qo[0] + self.radius * np.cos(t), qo[1] + self.radius * np.sin(t)]


@dataclass(frozen=True)
class Capsule:
    half_length: float  # m, half distance between the two hemisphere centres
    radius: float  # m
    mass: float  # kg
    beta: float = 400.0  # 1/m, sharpness of the soft minimum between the two ends (Sec. III-B geometry)

    @property
    def inertia(self) -> float:  # kg m^2: rectangle + two half disks approximated as a slender body
        L = 2 * self.half_length
        return self.mass * (L**2 + 3 * self.radius**2) / 12.0 + self.mass * self.radius**2 / 4

    def ends(self, qo):
        a = ca.vertcat(ca.cos(qo[2]), ca.sin(qo[2]))
        c = qo[0:2]
        return c + self.half_length * a, c - self.half_length * a, a

    def point_contact(self, qo, p, r_tip):
        c = qo[0:2]
        _, _, a = self.ends(qo)
        s = ca.dot(p - c, a)
        # smooth clamp of the axial coordinate to [-L, L] (distance to a segment is C1 anyway)
        L = self.half_length
        k = self.beta
        s = -L + softplus(k * (s + L)) / k
        s = L - softplus(k * (L - s)) / k
        o = c + s * a
        d = p - o
        dist = smooth_norm(d)
        n = d / dist
        return dist - self.radius - r_tip, n, o + self.radius * n

    def edge_contact(self, qo, edge: Edge):
        e1, e2, _ = self.ends(qo)
        d1, d2 = edge.signed_distance(e1), edge.signed_distance(e2)
        g = smooth_min(d1, d2, self.beta) - self.radius
        # the contact point is the soft-min weighted end: the middle when the capsule lies flat
        w1 = 1.0 / (1.0 + ca.exp(-self.beta * (d2 - d1)))
        ne = ca.DM(edge.normal)
        n = -ne
        return g, n, w1 * e1 + (1 - w1) * e2 + self.radius * n

    def outline(self, qo, n=32):
        x, y, th = qo
        a = np.array([np.cos(th), np.sin(th)])
        b = np.array([-a[1], a[0]])
        c = np.array([x, y])
        t1 = np.linspace(-np.pi / 2, np.pi / 2, n)
        t2 = np.linspace(np.pi / 2, 3 * np.pi / 2, n)
        p1 = [c + self.half_length * a + self.radius * (np.cos(t) * a + np.sin(t) * b) for t in t1]
        p2 = [c - self.half_length * a + self.radius * (np.cos(t) * a + np.sin(t) * b) for t in t2]
        return np.array(p1 + p2 + [p1[0]])


# ----------------------------------------------------------------------------- contact kinematics
def contact_frame_quantities(shape, qo, vo, other_pos, other_vel, r_tip=None, edge=None):
    """(g_N, n, t, p, slip) for one contact.

    ``slip`` is the tangential velocity of the object's material point relative to the other body
    along ``t`` (the time derivative of the tangential gap, g_T dot in eq. 4 and 9b).
    """
    if edge is not None:
        g, n, p = shape.edge_contact(qo, edge)
        v_other = ca.DM.zeros(2)
    else:
        g, n, p = shape.point_contact(qo, other_pos, r_tip)
        v_other = other_vel
    t = perp(n)
    c = qo[0:2]
    v_point = vo[0:2] + vo[2] * perp(p - c)
    slip = ca.dot(t, v_point - v_other)
    return g, n, t, p, slip


def object_wrench(qo, n, t, p, f_n, f_t):
    """Planar wrench (fx, fy, tau) on the object of the contact force -f_N n + f_T t applied at p."""
    f = -f_n * n + f_t * t
    return ca.vertcat(f, cross2(p - qo[0:2], f))


# ----------------------------------------------------------------------------- penalty model
@dataclass(frozen=True)
class PenaltyParams:
    """Calibration of eq. 2 and eq. 5 (defaults are the final homotopy stage)."""

    f_n0: float = 0.05  # N, normal force at zero gap f_N0
    f_hat: float = 5.0  # N, calibration force hat f_N
    g_hat: float = -8e-3  # m, penetration at hat f_N (negative gap, hat g_N): a soft fingertip/pad
    c1: float = 400.0  # 1/m, funnel growth rate (eq. 5)
    c2: float = -0.02  # m, funnel shift (eq. 5)
    c3: float = 1e-3  # m/s, residual admissible sliding velocity in contact (eq. 5)


def normal_force(g_n, f_n0, f_hat, g_hat, z_cap=12.0):
    """Exponential spring, eq. 2: f_N = f_N0 (hat f_N / f_N0)^(g_N / hat g_N).

    The exponent is smoothly saturated at ``z_cap`` (f_N <= f_N0 e^12 ~ 8000 N for f_N0 = 0.05 N,
    far above every force bound) so that deep penetrations of a poor initial guess do not
    overflow; inside the force bounds the model is eq. 2 to machine precision.
    """
    z = ca.log(f_hat / f_n0) * g_n / g_hat
    z = z - softplus(4.0 * (z - z_cap)) / 4.0  # sharp soft-min(z, z_cap): error < 1e-20 for z < 1.5
    return f_n0 * ca.exp(z)


def log_normal_force(g_n, f_n0, f_hat, g_hat):
    """ln of eq. 2: ln f_N = ln f_N0 + (g_N / hat g_N) ln(hat f_N / f_N0) -- affine in the gap."""
    return ca.log(f_n0) + ca.log(f_hat / f_n0) * g_n / g_hat


def funnel_bound(g_n, c1, c2, c3, z_max=6.0):
    """Sliding-velocity funnel upper bound, eq. 5: exp(c1 (g_N + c2)) + c3.

    The exponent is smoothly saturated at ``z_max`` (bound ~ 400 m/s, i.e. inactive) so that far
    fingers do not overflow the exponential.
    """
    z = c1 * (g_n + c2)
    z = z - softplus(4.0 * (z - z_max)) / 4.0
    return ca.exp(z) + c3


@dataclass
class Finger:
    """A round fingertip (point finger of radius ``radius``) driven by its acceleration."""

    name: str
    radius: float = 0.01  # m


@dataclass
class PenaltyModel:
    """State x = [q_O, v_O, p_1..p_F, v_1..v_F]; control u = [a_1..a_F, f_N(c), f_T(c)].

    Contacts: every finger with the object, then every environment edge with the object.
    Continuous dynamics F(x, u) of eq. 1 (the fingers are acceleration-driven point masses that are
    not affected by the contact reactions, i.e. stiff position-controlled actuators).
    """

    shape: Disk | Capsule
    fingers: Sequence[Finger]
    edges: Sequence[Edge]
    gravity: tuple[float, float] = (0.0, -9.81)  # m/s^2
    env_funnel: tuple[float, float, float] | None = None  # (c1, c2, c3) fixed for environment contacts
    # the normal-force controls are z = ln f_N (eq. 7 then reads z = ln f_N(g_N), affine in g_N):
    # the same model, but open contacts (f_N ~ 1e-20 N) and loaded ones (~10 N) get the same scale
    log_force: bool = True

    @property
    def n_fingers(self) -> int:
        return len(self.fingers)

    @property
    def n_contacts(self) -> int:
        return len(self.fingers) + len(self.edges)

    @property
    def nx(self) -> int:
        return 6 + 4 * self.n_fingers

    @property
    def nu(self) -> int:
        return 2 * self.n_fingers + 3 * self.n_contacts

    def contact_names(self) -> list[str]:
        return [f.name for f in self.fingers] + [e.name for e in self.edges]

    def split_x(self, x):
        F = self.n_fingers
        return x[0:3], x[3:6], x[6 : 6 + 2 * F], x[6 + 2 * F : 6 + 4 * F]

    def split_u(self, u):
        F, c = self.n_fingers, self.n_contacts
        return u[0 : 2 * F], u[2 * F : 2 * F + c], u[2 * F + c : 2 * F + 2 * c]

    def funnel_slack(self, u):
        """Elastic slack s >= 0 of the funnel rows (penalised in the cost, driven to ~0 by the homotopy)."""
        F, c = self.n_fingers, self.n_contacts
        return u[2 * F + 2 * c : 2 * F + 3 * c]

    def contacts(self, x):
        """List of (g_N, n, t, p, slip) for all contacts at state x."""
        qo, vo, pf, vf = self.split_x(x)
        out = []
        for i, f in enumerate(self.fingers):
            out.append(contact_frame_quantities(self.shape, qo, vo, pf[2 * i : 2 * i + 2], vf[2 * i : 2 * i + 2], r_tip=f.radius))
        for e in self.edges:
            out.append(contact_frame_quantities(self.shape, qo, vo, None, None, edge=e))
        return out

    def forces(self, u, mu):
        """(a, f_N, f_T) from u = [a, f_N (or ln f_N), sigma]: f_T = mu sigma f_N with |sigma| <= 1 (eq. 3).

        Writing the tangential force through the friction utilisation sigma makes eq. 3 a simple bound
        and avoids the degenerate sliver |f_T| <= mu f_N ~ 0 of contacts that are open, which stalls
        an interior-point method (its barrier would need slacks of ~1e-10).
        """
        a, fn, sig = self.split_u(u)
        if self.log_force:
            fn = ca.exp(fn)
        return a, fn, mu * sig * fn

    def dynamics(self, x, u, mu):
        """F(x, u) of eq. 1 for the penalty model (contact forces enter through u)."""
        qo, vo, pf, vf = self.split_x(x)
        a, fn, ft = self.forces(u, mu)
        w = ca.vertcat(self.shape.mass * self.gravity[0], self.shape.mass * self.gravity[1], 0)
        for i, (g, n, t, p, _) in enumerate(self.contacts(x)):
            w = w + object_wrench(qo, n, t, p, fn[i], ft[i])
        acc = ca.vertcat(w[0] / self.shape.mass, w[1] / self.shape.mass, w[2] / self.shape.inertia)
        return ca.vertcat(vo, acc, vf, a)

    def finger_env_gaps(self, x):
        """Fingertips must stay in the free space of every edge (non-penetration with the environment)."""
        _, _, pf, _ = self.split_x(x)
        out = []
        for i, f in enumerate(self.fingers):
            for e in self.edges:
                out.append(e.signed_distance(pf[2 * i : 2 * i + 2]) - f.radius)
        return ca.vertcat(*out) if out else ca.DM.zeros(0)

    def interval_constraints(self, xk, xbar, u, xk1, h, pp):
        """Residuals of one interval [t_k, t_k+1] of the penalty transcription.

        Returns (equalities, inequalities >= 0):
          * eq. 6 implicit midpoint: x_k+1 - x_k - h F(x_bar_k, u_k) = 0, with x_bar_k = (x_k + x_k+1)/2;
          * eq. 7: f_N,k - f_N(g_N(x_bar_k)) = 0 (forces at the midpoint, no "causality violation"),
            written ln f_N,k - ln f_N(g_N(x_bar_k)) = 0 when ``log_force``;
          * eq. 3: |f_T| <= mu f_N holds through the bound |sigma| <= 1 (see ``forces``);
          * eq. 4-5: b(g_N) + s -/+ g_T dot >= 0 at the midpoint, s >= 0 an elastic slack (exact L1
            penalty in the cost): the funnel is always feasible and its residual max(s) is reported.
        ``pp`` is the symbolic vector (f_N0, hat f_N, hat g_N, c1, c2, c3, mu).
        """
        f_n0, f_hat, g_hat, c1, c2, c3, mu = [pp[i] for i in range(7)]
        _, fn, _ = self.split_u(u)
        eq = [xk1 - xk - h * self.dynamics(xbar, u, mu), xbar - 0.5 * (xk + xk1)]
        ineq = []
        for i, (g, n, t, p, slip) in enumerate(self.contacts(xbar)):
            if self.log_force:
                eq.append(fn[i] - log_normal_force(g, f_n0, f_hat, g_hat))
            else:
                eq.append(fn[i] - normal_force(g, f_n0, f_hat, g_hat))
            if i >= self.n_fingers and self.env_funnel is not None:
                # environment contacts: the calibrated funnel from the first homotopy stage, so that
                # the environment's (free) friction can never act as an actuator through slip
                b = funnel_bound(g, *self.env_funnel) + self.funnel_slack(u)[i]
            else:
                b = funnel_bound(g, c1, c2, c3) + self.funnel_slack(u)[i]
            ineq += [b - slip, b + slip]
        return ca.vertcat(*eq), ca.vertcat(*ineq)


# ----------------------------------------------------------------------------- time stepping model
@dataclass
class Hand:
    """Velocity-controlled hand: generalised coordinates q_H and fingertip positions p_j(q_H)."""

    name: str
    nq: int
    tip_positions: Callable  # q_H -> list of 2-vectors
    tip_radius: float = 0.01  # m
    finger_names: tuple[str, ...] = ()


def independent_fingers(n: int, radius: float = 0.01, names=None) -> Hand:
    names = tuple(names or [f"H{i}" for i in range(n)])
    return Hand("fingers", 2 * n, lambda q: [q[2 * i : 2 * i + 2] for i in range(n)], radius, names)


def parallel_gripper(radius: float = 0.01) -> Hand:
    """Underactuated two-finger gripper: q_H = (x, y, phi, w) with symmetric jaws at +-w/2 along phi."""

    def tips(q):
        d = ca.vertcat(ca.cos(q[2]), ca.sin(q[2]))
        c = q[0:2]
        return [c + 0.5 * q[3] * d, c - 0.5 * q[3] * d]

    return Hand("gripper", 4, tips, radius, ("H0", "H1"))


@dataclass
class TimeSteppingModel:
    """Velocity-based time stepping (Sec. III-B), planar: q = [q_O(3), q_H], v = [v_O(3), v_H].

    Friction cone: d = 2 directions per contact (t and -t positively span the tangent line), so
    E = BlockDiag(1_2) and H^(i) = [[1, -1], [-1, 1]] (metric form t_l . t_m).
    Contacts: the hand's fingertips with the object, then the environment edges with the object.
    """

    shape: Disk | Capsule
    hand: Hand
    edges: Sequence[Edge]
    gravity: tuple[float, float] = (0.0, -9.81)
    d: int = 2  # friction directions per contact (planar: +t, -t)

    @property
    def n_tips(self) -> int:
        return len(self.hand.finger_names)

    @property
    def n_contacts(self) -> int:
        return self.n_tips + len(self.edges)

    @property
    def nq(self) -> int:
        return 3 + self.hand.nq

    def contact_names(self) -> list[str]:
        return list(self.hand.finger_names) + [e.name for e in self.edges]

    def stage_sizes(self) -> dict[str, int]:
        c = self.n_contacts
        return {"q": self.nq, "v": self.nq, "lambda_N": c, "lambda_T": self.d * c, "gamma": c}

    def tip_kinematics(self, q, v):
        """Fingertip positions p_j(q_H) and velocities J_j(q_H) v_H (J by AD on fresh SX symbols)."""
        if not hasattr(self, "_tipfun"):
            qs, vs = ca.SX.sym("qh", self.hand.nq), ca.SX.sym("vh", self.hand.nq)
            outs = []
            for p in self.hand.tip_positions(qs):
                outs += [p, ca.mtimes(ca.jacobian(p, qs), vs)]
            self._tipfun = ca.Function("tips", [qs, vs], outs)
        res = self._tipfun(q[3:], v[3:])
        return [(res[2 * j], res[2 * j + 1]) for j in range(self.n_tips)]

    def contacts(self, q, v):
        qo, vo = q[0:3], v[0:3]
        out = []
        for p, pv in self.tip_kinematics(q, v):
            out.append(contact_frame_quantities(self.shape, qo, vo, p, pv, r_tip=self.hand.tip_radius))
        for e in self.edges:
            out.append(contact_frame_quantities(self.shape, qo, vo, None, None, edge=e))
        return out

    def mass_matrix(self, q):
        """M(q) of the object (planar rigid body in world coordinates: constant)."""
        return ca.diag(ca.vertcat(self.shape.mass, self.shape.mass, self.shape.inertia))

    def kappa(self, q, v):
        """Centrifugal, Coriolis and gravity forces of eq. 8b: for a planar body in world
        coordinates the velocity-product terms vanish, gravity remains."""
        return ca.vertcat(self.shape.mass * self.gravity[0], self.shape.mass * self.gravity[1], 0)

    def grasp_matrix(self, q, v):
        """Object rows of G = [N T] (eq. 8b), the columns of N and T as planar wrenches."""
        qo = q[0:3]
        cols_n, cols_t = [], []
        for g, n, t, p, _ in self.contacts(q, v):
            cols_n.append(object_wrench(qo, n, t, p, 1.0, 0.0))
            cols_t += [object_wrench(qo, n, t, p, 0.0, 1.0), object_wrench(qo, n, t, p, 0.0, -1.0)]
        return ca.horzcat(*cols_n), ca.horzcat(*cols_t)

    def step_residuals(self, qk, vk, qk1, vk1, lam_n, lam_t, gam, h, mu, delta=1e-6):
        """One backward-Euler step, eq. 8a-b and the pairs of eq. 9a-c.

        Returns (eq8, pairs) where ``pairs`` is a list of (a, b) with the meaning 0 <= a _|_ b >= 0:
          9a: (lambda_N, g_N(q_k+1)); 9b: (lambda_T,j, t_j . slip + gamma); 9c: (gamma, mu lambda_N -
          sqrt(lambda_T^T H lambda_T)). The square root is smoothed as sqrt(s + delta^2) - delta.
        The hand rows of eq. 8b are dropped: the hand is velocity-controlled (Sec. IV-B), its velocities
        v_H are control actions; B u therefore has no object rows (the object is passive).
        """
        eq8a = qk1 - qk - h * vk1
        N, T = self.grasp_matrix(qk1, vk1)
        M = self.mass_matrix(qk1)
        eq8b = ca.mtimes(M, vk1[0:3] - vk[0:3]) - h * self.kappa(qk1, vk) - ca.mtimes(N, lam_n) - ca.mtimes(T, lam_t)
        pairs = []
        for i, (g, n, t, p, slip) in enumerate(self.contacts(qk1, vk1)):
            l1, l2 = lam_t[2 * i], lam_t[2 * i + 1]
            pairs.append(("9a", lam_n[i], g))
            pairs.append(("9b", l1, slip + gam[i]))
            pairs.append(("9b", l2, -slip + gam[i]))
            ltHlt = (l1 - l2) ** 2  # lambda_T^T H lambda_T with H = [[1,-1],[-1,1]]
            pairs.append(("9c", gam[i], mu * lam_n[i] - (ca.sqrt(ltHlt + delta**2) - delta)))
        return ca.vertcat(eq8a, eq8b), pairs

    def tip_env_gaps(self, q):
        out = []
        for p in self.hand.tip_positions(q[3:]):
            for e in self.edges:
                out.append(e.signed_distance(p) - self.hand.tip_radius)
        return ca.vertcat(*out) if out else ca.DM.zeros(0)
