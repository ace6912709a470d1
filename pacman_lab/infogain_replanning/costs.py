"""The planner's costs (A.4 Sec. 3.1, 4.3: Eqs. 2 and 4-7).

* ``d(x, x')``: a workspace distance between the palm poses W(x), W(x'), a linear combination of
  the translational (m) and rotational (``1 - |<q, q'>|``) parts (footnote 1 of Sec. 4.3; the
  public code's weights 0.7 / 0.3).
* ``d_bound(x, x') = psi(x, x')`` if ``W(x) - W(x')`` lies in the SE(3) ball ``B(r_l, r_a)`` and
  ``x - x'`` in the ball ``B_n(r)``, else ``+inf``; ``psi = zeta d + (1 - zeta) |x - x'|_2``.
* ``J(x, x', p^{1:k})`` (Eq. 7): ``1/(k-1) sum_{i>=2} exp(-|h(x', p^i) - h(x', p^1)|_2)`` with
  ``h_t(x, x', p^i) = h(x', p^i)`` as in the annex's implementation. The Eq. (2) form
  (``1/k``, squared norm) is the ``"eq2"`` variant.
* ``d_A(a, mu) = sqrt((a - mu)^T A^-1 (a - mu))`` (Eq. 6): Mahalanobis distance of the palm
  position to the goal's, A the diagonal covariance of the hypotheses' positions (plus a floor so
  that a collapsed belief does not make it infinite, ours), plus the rotational part of ``d``.
* Eq. (5) (ELEMENTARY, MYCROFT): edge ``alpha d_bound + gamma d_cfg``, heuristic ``beta d``;
  Eq. (6) (IR3NE): edge ``alpha J d_bound + gamma d_cfg``, heuristic ``beta_A d_A``.
  ``c_1`` (the cost-to-reach of Eq. 4) is A*'s accumulated edge cost.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["CostParams", "rot_term", "workspace_distance", "d_bound", "information_J", "mahalanobis", "d_cfg"]


@dataclass(frozen=True)
class CostParams:
    alpha: float = 1.0  # weight of the edge length (Eq. 5, 6)
    beta: float = 3.0  # weight of the cost-to-go d (Eq. 5; ours: rad of joint travel per unit of d)
    beta_A: float = 0.05  # weight of d_A (Eq. 6); the public code's mahalanobis_fac (Boris config)
    gamma: float = 0.0  # weight of d_cfg; the public code switches it off (dist_limits_fac 0)
    zeta: float = 0.02  # psi's workspace share; the public code's 0.02 (0.98 on joint space)
    w_lin: float = 0.7  # d's translational weight (public code)
    w_ang: float = 0.3  # d's rotational weight (public code)
    r_l: float = 0.3  # m, linear radius of B(r_l, r_a) (public code)
    r_a: float = 0.4  # angular bound of B(r_l, r_a), on 1 - |<q, q'>| (public code)
    r: float = 3.0  # rad, radius of B_n(r) (public code's dist_max 3.0)
    A_floor: float = 0.01  # m, std added to A's diagonal (ours)
    j_form: str = "eq7"  # "eq7" or "eq2"


def quat(T: np.ndarray) -> np.ndarray:
    return Rotation.from_matrix(np.asarray(T)[..., :3, :3]).as_quat()


def rot_term(T1: np.ndarray, T2: np.ndarray) -> float:
    """``1 - |<q1, q2>|`` from the relative rotation's trace (``|<q1, q2>| = |cos(theta/2)|``)."""
    c = (np.einsum("ij,ij->", T1[:3, :3], T2[:3, :3]) - 1.0) / 2.0  # cos theta
    return 1.0 - float(np.sqrt(max(0.0, (1.0 + min(c, 1.0)) / 2.0)))


def workspace_distance(T1: np.ndarray, T2: np.ndarray, cp: CostParams) -> float:
    lin = float(np.linalg.norm(T1[:3, 3] - T2[:3, 3]))
    return cp.w_lin * lin + cp.w_ang * rot_term(T1, T2)


def d_bound(x1, x2, T1, T2, cp: CostParams) -> float:
    """Eq. (5)'s bounded distance: ``psi`` inside the balls, ``+inf`` outside."""
    dq = float(np.linalg.norm(np.asarray(x1) - np.asarray(x2)))
    lin = float(np.linalg.norm(T1[:3, 3] - T2[:3, 3]))
    ang = rot_term(T1, T2)
    if lin > cp.r_l or ang > cp.r_a ** 2 or dq > cp.r:
        return float("inf")
    return cp.zeta * (cp.w_lin * lin + cp.w_ang * ang) + (1.0 - cp.zeta) * dq


def information_J(h: np.ndarray, form: str = "eq7") -> float:
    """Eq. (7) (or Eq. 2): ``h`` is (k, m), row 0 the expected observation under p^1."""
    h = np.asarray(h, float)
    k = len(h)
    if k < 2:
        raise ValueError(f"information_J: needs k >= 2 hypotheses, got {k}")
    diff = h[1:] - h[0]
    if form == "eq7":
        return float(np.mean(np.exp(-np.linalg.norm(diff, axis=1))))
    if form == "eq2":
        return float(np.sum(np.exp(-np.sum(diff ** 2, axis=1))) / k)
    raise ValueError(f"information_J: form must be 'eq7' or 'eq2', got {form!r}")


def mahalanobis(p: np.ndarray, mu: np.ndarray, A_diag: np.ndarray) -> float:
    """``d_A(a, mu)`` of Eq. (6) for a diagonal A."""
    d = np.asarray(p, float) - np.asarray(mu, float)
    return float(np.sqrt(np.sum(d * d / A_diag)))


def d_cfg(x, lower, upper) -> float:
    """Penalty of configurations near the joint limits: ``sum (1 / margin_fraction - 2)`` over the
    joints, zero at mid-range (ours; the annex says only "close to joint limits")."""
    x, lo, hi = np.asarray(x), np.asarray(lower), np.asarray(upper)
    span = np.maximum(hi - lo, 1e-9)
    m = np.clip(np.minimum(x - lo, hi - x) / span, 1e-6, 0.5)
    return float(np.sum(0.5 / m - 1.0))
