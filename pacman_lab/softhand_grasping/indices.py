"""The A.1 quality indices (Sec. VI, Table II): cloud quality (eq. 3), closure (eq. 4), net
force (eq. 5)."""

from __future__ import annotations

from typing import Iterable

import numpy as np

__all__ = ["cq_index", "closure_index", "net_force"]


def cq_index(g_b: int, c_b: int) -> float:
    """CQ = g_b / c_b * 100 (eq. 3): stable grasps ``g_b`` over postures tested ``c_b`` in the
    best cloud, in %."""
    if c_b <= 0:
        raise ValueError(f"cq_index: c_b (postures tested in the best cloud) must be positive, got {c_b}")
    if not 0 <= g_b <= c_b:
        raise ValueError(f"cq_index: g_b must lie in [0, c_b={c_b}], got {g_b}")
    return 100.0 * g_b / c_b


def closure_index(q_f, q_c) -> float:
    """CI = 100 / n_qc * sum_i q_f,i / q_c,i (eq. 4) over the n_qc flex-extension joints:
    final angles ``q_f`` against the mechanical maxima ``q_c``, in %."""
    q_f = np.asarray(q_f, float)
    q_c = np.asarray(q_c, float)
    if q_f.shape != q_c.shape or q_f.ndim != 1 or q_f.size == 0:
        raise ValueError(f"closure_index: q_f and q_c must be equal-length vectors, got {q_f.shape} and {q_c.shape}")
    if np.any(q_c <= 0):
        raise ValueError("closure_index: every q_c (maximum reachable angle) must be positive")
    return float(100.0 * np.mean(q_f / q_c))


def net_force(forces: Iterable, weight) -> float:
    """NF = (sum_i f_ci^T f_ci - w_o^T w_o)^(1/2) (eq. 5), in N.

    ``forces``: the contact forces f_ci (3-vectors) on the object, ``weight``: w_o (3-vector or
    its magnitude). When the squared contact forces sum to less than the squared weight (an
    object held mostly by a surface we do not count, e.g. the palm in the paper) the
    difference is negative and NF is reported as 0.
    """
    f = np.asarray(list(forces), float).reshape(-1, 3)
    w = np.asarray(weight, float)
    w2 = float(w @ w) if w.ndim else float(w) ** 2
    return float(np.sqrt(max(float(np.sum(f * f)) - w2, 0.0)))
