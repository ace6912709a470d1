"""Joint-space trajectories: waypoint densification and a trapezoidal time scaling (a leaf module:
the planner and the executor both use it)."""
from __future__ import annotations

import numpy as np

__all__ = ["densify", "time_scale"]


def densify(path: np.ndarray, max_step: float = 0.05) -> np.ndarray:
    """Insert waypoints so that no joint moves more than ``max_step`` rad between two."""
    out = [path[0]]
    for a, b in zip(path[:-1], path[1:]):
        k = max(1, int(np.ceil(np.max(np.abs(b - a)) / max_step)))
        for j in range(1, k + 1):
            out.append(a + (b - a) * j / k)
    return np.array(out)


def time_scale(path: np.ndarray, v_max: float, a_max: float, dt: float):
    """Yield (q, qdot) every ``dt`` along the polyline ``path`` with a trapezoidal speed profile
    in the path parameter (the largest joint displacement): speed <= ``v_max`` rad/s and
    acceleration <= ``a_max`` rad/s^2, at rest at both ends. A carried object feels the hand's
    acceleration: a velocity step at the start of a move (the earlier constant-speed profile)
    shook a fingertip grasp loose."""
    path = np.asarray(path, float)
    d = np.max(np.abs(np.diff(path, axis=0)), axis=1) if len(path) > 1 else np.zeros(0)
    cum = np.concatenate([[0.0], np.cumsum(d)])
    L = float(cum[-1])
    if L <= 1e-12:
        return
    v = min(v_max, np.sqrt(a_max * L))  # triangular profile when the path is short
    ta = v / a_max
    T = L / v + ta
    n = max(1, int(np.ceil(T / dt)))
    for k in range(1, n + 1):
        t = min(k * dt, T)
        if t < ta:
            sv, sd = 0.5 * a_max * t * t, a_max * t
        elif t > T - ta:
            sv, sd = L - 0.5 * a_max * (T - t) ** 2, a_max * (T - t)
        else:
            sv, sd = v * (t - ta / 2), v
        j = int(np.clip(np.searchsorted(cum, sv, side="right") - 1, 0, len(d) - 1))
        u = (sv - cum[j]) / d[j] if d[j] > 0 else 0.0
        tangent = (path[j + 1] - path[j]) / d[j] if d[j] > 0 else np.zeros(path.shape[1])
        yield path[j] + (path[j + 1] - path[j]) * min(u, 1.0), tangent * sd
