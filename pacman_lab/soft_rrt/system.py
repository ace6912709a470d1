"""The planar two-finger hand holding a disk of annex A.5, Sec. VI (Fig. 7).

Two fingers with two revolute joints each (d = 4 joints q) hold a disk whose planar pose
u = (x, y, theta) is free: 7 degrees of freedom in total, of which only the 4 joint references
q_r are sampled by the planner.  Contacts are the compliant "glued point" contacts of the
kineostatic model the annex recalls ([18]): a fingertip point P_i(q) is tied to a material point
Q_i(u) of the disk by a spring, p_h = P(q) - Q(u), f_h = K_c p_h (eq. 4).

Every number of the example is in :class:`HandProblem` (one place).  The paper gives none of
them; ours are chosen so that the Sec. VI task exists: carry the disk from left to right past a
spherical obstacle (a circle in the plane) that blocks the direct way, with the normal contact
forces bounded by epsilon.
"""
from __future__ import annotations

from dataclasses import dataclass, field, asdict

import numpy as np

from pacman_lab.core.interface import ParamGroup, param

from ._cbuild import compile_c


def _finite(n: int):
    """A check for a tuple field: ``n`` finite numbers."""
    return lambda v: (isinstance(v, (tuple, list)) and len(v) == n
                      and all(isinstance(x, (int, float)) and not isinstance(x, bool) and np.isfinite(x) for x in v))


@dataclass(frozen=True)
class HandProblem(ParamGroup):
    """Geometry, stiffnesses, epsilon, obstacle, start and goal of the Sec. VI example (SI units).

    The hand lies in the horizontal plane (gravity normal to it), so the external wrench w of
    eq. 2 is zero unless set.  Finger i has its base at (x_base_i, 0) and points along +y at q = 0;
    link angles are absolute: phi_1 = pi/2 + q_i1, phi_2 = phi_1 + q_i2.
    """

    base_half_width: float = param(0.03, lo=0.0, lo_open=True, doc='m, finger bases at x = -/+ this')
    l1: float = param(0.08, lo=0.0, lo_open=True, doc='m, proximal link length')
    l2: float = param(0.06, lo=0.0, lo_open=True, doc='m, distal link length')
    link_radius: float = param(0.005, lo=0.0, lo_open=True, doc='m, links are capsules of this radius')
    tip_radius: float = param(0.006, lo=0.0, lo_open=True, doc='m, fingertip sphere radius')
    disk_radius: float = param(0.02, lo=0.0, lo_open=True, doc='m, the held disk (R)')
    k_q: float = param(1.0, lo=0.0, lo_open=True, doc='N m / rad, joint stiffness K_q = k_q I (eq. 5)')
    k_c: float = param(2000.0, lo=0.0, lo_open=True, doc='N / m, contact stiffness K_c = k_c I (eq. 4)')
    epsilon: float = param(1.0, lo=0.0, lo_open=True, doc='N, relaxed constraint C(q_r) = max |f_n| <= epsilon (Sec. III-B)')
    w: tuple = param((0.0, 0.0, 0.0), check=_finite(3), text="3 finite numbers", doc="N, N, N m: external wrench on the disk (eq. 2)")
    obstacle_center: tuple = param((0.0, 0.125), check=_finite(2), text="2 finite numbers",
                                   doc="m, the spherical obstacle (a circle in the plane)")
    obstacle_radius: float = param(0.025, lo=0.0, doc='m')
    start_disk: tuple = param((-0.05, 0.09, 0.0), check=_finite(3), text="3 finite numbers",
                              doc="m, m, rad: disk pose at the start (Fig. 9a)")
    goal_disk: tuple = param((0.05, 0.09, 0.0), check=_finite(3), text="3 finite numbers",
                             doc="m, m, rad: disk pose at the goal (Fig. 9j)")
    # joint limits: finger 1 (left) keeps its elbow out to the left, finger 2 to the right, so
    # that the grasp manifold C(q) = 0 is one connected sheet (no elbow flips through singularities)
    q_lo: tuple = param((-0.6, -2.6, -1.6, 0.05), check=_finite(4), text="4 finite numbers", doc="rad, lower joint limits")
    q_hi: tuple = param((1.6, -0.05, 0.6, 2.6), check=_finite(4), text="4 finite numbers", doc="rad, upper joint limits")

    def validate(self) -> None:
        super().validate()
        if not all(lo < hi for lo, hi in zip(self.q_lo, self.q_hi)):
            raise ValueError(f"HandProblem: q_lo = {self.q_lo!r} must be below q_hi = {self.q_hi!r} joint by joint")

    @property
    def d(self) -> int:
        return 4

    @property
    def contact_offset(self) -> float:
        """Distance of the glued contact points Q_i from the disk centre: R + r_tip."""
        return self.disk_radius + self.tip_radius

    @property
    def rho(self) -> np.ndarray:
        """Contact points in the disk frame: finger 1 on the left, finger 2 on the right."""
        a = self.contact_offset
        return np.array([[-a, 0.0], [a, 0.0]])

    @property
    def bases(self) -> np.ndarray:
        b = self.base_half_width
        return np.array([[-b, 0.0], [b, 0.0]])

    @property
    def lo(self) -> np.ndarray:
        return np.asarray(self.q_lo, float)

    @property
    def hi(self) -> np.ndarray:
        return np.asarray(self.q_hi, float)

    def to_dict(self) -> dict:
        return asdict(self)

    # ---- kinematics ---------------------------------------------------------------------
    def joints_and_tips(self, q) -> np.ndarray:
        """(..., 2 fingers, 3 points [base, elbow, tip], 2) positions for joint vector(s) q."""
        q = np.asarray(q, float)
        out = np.empty(q.shape[:-1] + (2, 3, 2))
        for i in range(2):
            a1 = np.pi / 2 + q[..., 2 * i]
            a2 = a1 + q[..., 2 * i + 1]
            base = self.bases[i]
            elbow = base + self.l1 * np.stack([np.cos(a1), np.sin(a1)], -1)
            tip = elbow + self.l2 * np.stack([np.cos(a2), np.sin(a2)], -1)
            out[..., i, 0, :] = base
            out[..., i, 1, :] = elbow
            out[..., i, 2, :] = tip
        return out

    def tips(self, q) -> np.ndarray:
        return self.joints_and_tips(q)[..., :, 2, :]

    def finger_ik(self, i: int, p) -> np.ndarray:
        """Joint angles of finger i placing its tip at p, on the elbow branch of the joint limits."""
        p = np.asarray(p, float) - self.bases[i]
        r2 = p @ p
        c2 = (r2 - self.l1 ** 2 - self.l2 ** 2) / (2 * self.l1 * self.l2)
        if abs(c2) > 1:
            raise ValueError(f"finger {i + 1} cannot reach {p + self.bases[i]}")
        s = -1.0 if i == 0 else 1.0    # finger 1: q12 < 0, finger 2: q22 > 0
        q2 = s * np.arccos(c2)
        a1 = np.arctan2(p[1], p[0]) - np.arctan2(self.l2 * np.sin(q2), self.l1 + self.l2 * np.cos(q2))
        return np.array([a1 - np.pi / 2, q2])

    def grasp_ik(self, disk_pose) -> np.ndarray:
        """Joint vector q with both fingertips on their contact points of a disk at u (C(q) = 0)."""
        x, y, th = disk_pose
        R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
        Q = np.array([x, y]) + self.rho @ R.T
        return np.concatenate([self.finger_ik(0, Q[0]), self.finger_ik(1, Q[1])])

    def closure_guess(self, q) -> np.ndarray:
        """Disk pose u for the rigid closure of fingertips at q: centre at the midpoint, theta from
        the fingertip line (a closed-form initial guess for the equilibrium problem 6)."""
        P = self.tips(q)
        c = 0.5 * (P[..., 0, :] + P[..., 1, :])
        v = P[..., 1, :] - P[..., 0, :]
        th = np.arctan2(v[..., 1], v[..., 0])
        return np.concatenate([c, th[..., None]], -1)

    def grasp_gap(self, q) -> np.ndarray:
        """Geometric closure residual |P_1 - P_2| - 2 (R + r_tip): zero on the rigid constraint."""
        P = self.tips(q)
        return np.linalg.norm(P[..., 1, :] - P[..., 0, :], axis=-1) - 2 * self.contact_offset

    def in_limits(self, q) -> np.ndarray:
        q = np.asarray(q)
        return np.all((q >= self.lo - 1e-12) & (q <= self.hi + 1e-12), axis=-1)

    # ---- collision ------------------------------------------------------------------------
    def clearance(self, q, u) -> np.ndarray:
        """Signed clearance (m) of (q, u), batched; compiled C when available (same formulas as
        :meth:`clearance_py`, exact segment distances)."""
        q = np.atleast_2d(np.asarray(q, float))
        u = np.atleast_2d(np.asarray(u, float))
        fn = _clearance_c()
        if fn is None:
            return self.clearance_py(q, u)
        import ctypes
        J = np.ascontiguousarray(self.joints_and_tips(q).reshape(len(q), 12))
        U = np.ascontiguousarray(u[:, :3])
        prm = np.array([*self.obstacle_center, self.obstacle_radius, self.link_radius,
                        self.tip_radius, self.disk_radius], float)
        out = np.empty(len(q))
        dp = ctypes.POINTER(ctypes.c_double)
        fn(ctypes.c_int(len(q)), J.ctypes.data_as(dp), U.ctypes.data_as(dp),
           prm.ctypes.data_as(dp), out.ctypes.data_as(dp))
        return out

    def clearance_single(self, q, u) -> float:
        """:meth:`clearance` of one configuration, lean path for per-state callbacks (OMPL)."""
        import ctypes
        import math
        fn = _clearance_c()
        if fn is None:
            return float(self.clearance_py(q, u)[0])
        prm = (*self.obstacle_center, self.obstacle_radius, self.link_radius, self.tip_radius,
               self.disk_radius)
        if prm not in _SINGLE_BUFS:       # buffers kept outside the (frozen, picklable) dataclass
            bufs = [np.empty(12), np.empty(3), np.array(prm, float), np.empty(1)]
            dp = ctypes.POINTER(ctypes.c_double)
            _SINGLE_BUFS[prm] = (bufs, [b.ctypes.data_as(dp) for b in bufs])
        bufs, ptrs = _SINGLE_BUFS[prm]
        J = bufs[0]
        for i in range(2):
            a1 = math.pi / 2 + q[2 * i]
            a2 = a1 + q[2 * i + 1]
            bx, by = self.bases[i]
            ex, ey = bx + self.l1 * math.cos(a1), by + self.l1 * math.sin(a1)
            J[6 * i:6 * i + 6] = (bx, by, ex, ey, ex + self.l2 * math.cos(a2), ey + self.l2 * math.sin(a2))
        bufs[1][:] = u[:3]
        fn(ctypes.c_int(1), *ptrs)
        return float(bufs[3][0])

    def clearance_py(self, q, u) -> np.ndarray:
        """Signed clearance (m) of the configuration (actual joints q, disk pose u), batched.

        Positive = free.  Minimum over: links, tips and disk against the obstacle; finger 1
        against finger 2; proximal links and the distal links (without their last part, which
        touches the disk by design) against the held disk.
        """
        q = np.atleast_2d(np.asarray(q, float))
        u = np.atleast_2d(np.asarray(u, float))
        J = self.joints_and_tips(q)                  # (n, 2, 3, 2)
        oc = np.asarray(self.obstacle_center)
        ro = self.obstacle_radius
        rl, rt, R = self.link_radius, self.tip_radius, self.disk_radius
        dc = u[:, :2]
        vals = []
        for i in range(2):
            for k in range(2):
                a, b = J[:, i, k], J[:, i, k + 1]
                vals.append(_pt_seg(oc, a, b) - ro - rl)
            vals.append(np.linalg.norm(J[:, i, 2] - oc, axis=-1) - ro - rt)
            # proximal link vs held disk
            vals.append(_pt_seg(dc, J[:, i, 0], J[:, i, 1]) - R - rl)
            # distal link up to 2 tip radii before the tip vs held disk
            a, b = J[:, i, 1], J[:, i, 2]
            L = np.linalg.norm(b - a, axis=-1, keepdims=True)
            b_short = a + (b - a) * np.clip(1 - 2.5 * rt / L, 0, 1)
            vals.append(_pt_seg(dc, a, b_short) - R - rl)
        vals.append(np.linalg.norm(dc - oc, axis=-1) - ro - R)
        for k in range(2):
            for m in range(2):
                vals.append(_seg_seg(J[:, 0, k], J[:, 0, k + 1], J[:, 1, m], J[:, 1, m + 1]) - 2 * rl)
        return np.min(np.stack(vals, -1), -1)


def _pt_seg(p, a, b):
    """Distance of point(s) p to segments a-b (batched over the leading axis)."""
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, -1) / np.maximum(np.sum(ab * ab, -1), 1e-18), 0, 1)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


def _cross(a, b, c):
    return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])


def _seg_seg(a, b, c, d):
    """Exact distance between planar segments a-b and c-d (batched): 0 if they cross, else the
    smallest endpoint-to-segment distance."""
    o1, o2, o3, o4 = _cross(a, b, c), _cross(a, b, d), _cross(c, d, a), _cross(c, d, b)
    crossing = (o1 * o2 < 0) & (o3 * o4 < 0)
    m = np.minimum(np.minimum(_pt_seg(a, c, d), _pt_seg(b, c, d)),
                   np.minimum(_pt_seg(c, a, b), _pt_seg(d, a, b)))
    return np.where(crossing, 0.0, m)


_CLEARANCE_SRC = r"""
#include <math.h>
static double pt_seg(const double* p, const double* a, const double* b) {
  double abx = b[0] - a[0], aby = b[1] - a[1], L = abx * abx + aby * aby;
  double t = L > 1e-18 ? ((p[0] - a[0]) * abx + (p[1] - a[1]) * aby) / L : 0.0;
  if (t < 0) t = 0; if (t > 1) t = 1;
  double dx = p[0] - (a[0] + t * abx), dy = p[1] - (a[1] + t * aby);
  return sqrt(dx * dx + dy * dy);
}
static double cr(const double* a, const double* b, const double* c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}
static double seg_seg(const double* a, const double* b, const double* c, const double* d) {
  if (cr(a, b, c) * cr(a, b, d) < 0 && cr(c, d, a) * cr(c, d, b) < 0) return 0.0;
  double m = pt_seg(a, c, d), t;
  t = pt_seg(b, c, d); if (t < m) m = t;
  t = pt_seg(c, a, b); if (t < m) m = t;
  t = pt_seg(d, a, b); if (t < m) m = t;
  return m;
}
/* J: n x 12 (finger i, point k in base/elbow/tip, xy), U: n x 3, prm: ox oy ro rl rt R */
int clearance(int n, const double* J, const double* U, const double* prm, double* out) {
  const double* oc = prm; double ro = prm[2], rl = prm[3], rt = prm[4], R = prm[5];
  for (int s = 0; s < n; ++s) {
    const double* j = J + 12 * s; const double* dc = U + 3 * s;
    double m = 1e300, v;
#define PT(i, k) (j + 2 * (3 * (i) + (k)))
    for (int i = 0; i < 2; ++i) {
      for (int k = 0; k < 2; ++k) { v = pt_seg(oc, PT(i, k), PT(i, k + 1)) - ro - rl; if (v < m) m = v; }
      double dx = PT(i, 2)[0] - oc[0], dy = PT(i, 2)[1] - oc[1];
      v = sqrt(dx * dx + dy * dy) - ro - rt; if (v < m) m = v;
      v = pt_seg(dc, PT(i, 0), PT(i, 1)) - R - rl; if (v < m) m = v;
      const double* a = PT(i, 1); const double* b = PT(i, 2);
      double L = sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]));
      double f = 1 - 2.5 * rt / L; if (f < 0) f = 0; if (f > 1) f = 1;
      double bs[2] = {a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f};
      v = pt_seg(dc, a, bs) - R - rl; if (v < m) m = v;
    }
    double dx = dc[0] - oc[0], dy = dc[1] - oc[1];
    v = sqrt(dx * dx + dy * dy) - ro - R; if (v < m) m = v;
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < 2; ++l) { v = seg_seg(PT(0, k), PT(0, k + 1), PT(1, l), PT(1, l + 1)) - 2 * rl; if (v < m) m = v; }
    out[s] = m;
  }
  return 0;
}
"""

_CLEARANCE_FN = []
_SINGLE_BUFS = {}


def _clearance_c():
    if not _CLEARANCE_FN:
        lib = compile_c(_CLEARANCE_SRC, "clearance")
        _CLEARANCE_FN.append(None if lib is None else lib.clearance)
    return _CLEARANCE_FN[0]
