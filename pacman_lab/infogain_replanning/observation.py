"""Observation models (A.4 Sec. 3.1, 4.1 and 4.5).

Planning (Sec. 4.1): the probability of a contact on fingertip j if the object is at p^i,

    p(y(j) = 1 | x(j), p^i) = eta exp(-lambda d_ji)   if d_ji <= d_max and <n_xj, n_p^i> < 0,
                              0                       otherwise,

with d_ji the distance from the fingertip W(x(j)) to the closest surface point of the object at
p^i, n_xj the fingertip's inner (pad) normal and n_p^i the surface normal there; ``h(x, p^i)``
stacks it over the fingertips (:func:`contact_probabilities`).

Filtering (Sec. 3.2, 4.5: "an accurate, high-dimensional filter provided by the user"): the
executed motion gives, for every hand link, contact or no contact. A link that touched is
likely where the hypothesised surface is close to it: ``log p = -(gap / sigma)^2 / 2``; a link
that did not touch at a configuration is unlikely where the hypothesis would have it inside the
object: ``log p = -(penetration / sigma)^2 / 2`` (the public code's form, with sigma 0.01 m).
Distances are signed by the outward normal of the nearest model point within ``INSIDE_BAND``
of the surface, so a link the hypothesis puts through the object's wall counts as penetrating,
not as near the surface.
Both are evaluated on the model cloud moved to each particle; the product over links and
configurations is :func:`evidence_loglik`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

#: m: a point this close behind the surface (against the nearest normal) counts as inside
INSIDE_BAND = 0.01

__all__ = ["ObjectModel", "contact_probabilities", "Evidence", "evidence_loglik", "segment_samples"]


@dataclass
class ObjectModel:
    """The model cloud (object frame) with outward normals and its KD-tree."""

    points: np.ndarray
    normals: np.ndarray
    tree: cKDTree = field(init=False, repr=False)

    def __post_init__(self):
        self.points = np.asarray(self.points, float)
        self.normals = np.asarray(self.normals, float)
        if self.points.ndim != 2 or self.points.shape[1] != 3 or len(self.points) == 0:
            raise ValueError(f"ObjectModel: points must be a non-empty (n, 3) array, got shape {self.points.shape}")
        if self.normals.shape != self.points.shape:
            raise ValueError(f"ObjectModel: normals {self.normals.shape} do not match points {self.points.shape}")
        self.tree = cKDTree(self.points)

    def world(self, T: np.ndarray) -> np.ndarray:
        return self.points @ T[:3, :3].T + T[:3, 3]


def _to_local(T: np.ndarray, P: np.ndarray) -> np.ndarray:
    """Points ``P`` (..., 3) in the frames ``T`` (k, 4, 4): (k, ..., 3)."""
    R, t = T[:, :3, :3], T[:, :3, 3]
    return np.einsum("kji,k...j->k...i", R, P[None] - t.reshape(len(T), *([1] * (P.ndim - 1)), 3))


def contact_probabilities(model: ObjectModel, hyps: np.ndarray, tips: np.ndarray, tip_normals: np.ndarray,
                          lam: float, d_max: float, eta: float = 1.0) -> np.ndarray:
    """``h(x, p^i)`` of Sec. 4.1 for every hypothesis: (k, m) probabilities of a contact."""
    P = _to_local(hyps, np.asarray(tips, float))  # (k, m, 3)
    N = np.einsum("kji,mj->kmi", hyps[:, :3, :3], np.asarray(tip_normals, float))
    d, idx = model.tree.query(P.reshape(-1, 3), distance_upper_bound=d_max)
    d = d.reshape(P.shape[:2])
    ok = np.isfinite(d)
    n_obj = np.zeros_like(P)
    n_obj[ok] = model.normals[idx.reshape(P.shape[:2])[ok]]
    facing = np.einsum("kmi,kmi->km", N, n_obj) < 0.0  # the pad faces the surface
    return np.where(ok & facing, eta * np.exp(-lam * np.where(ok, d, 0.0)), 0.0)


def segment_samples(a: np.ndarray, b: np.ndarray, r: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Points along every capsule axis at most ``spacing`` apart: (points (n, 3), capsule index)."""
    L = np.linalg.norm(b - a, axis=1)
    counts = np.maximum(1, np.ceil(L / spacing).astype(int) + 1)
    idx = np.repeat(np.arange(len(a)), counts)
    t = np.concatenate([np.linspace(0, 1, c) if c > 1 else [0.5] for c in counts])
    return a[idx] + t[:, None] * (b - a)[idx], idx


@dataclass
class Evidence:
    """What one executed motion observed, for the belief update.

    ``free``: capsule axes (a, b, r) of the hand links at sampled configurations where no hand
    link touched the object; ``touch_a/b/r``: the capsules of the links that touched at the stop;
    ``quiet_a/b/r``: the other hand links at the stop (no contact there either).
    """

    free: list = field(default_factory=list)  # [(a, b, r), ...]
    touch: tuple | None = None
    quiet: tuple | None = None

    def empty(self) -> bool:
        return not self.free and self.touch is None and self.quiet is None


def _axis_distance(model: ObjectModel, poses: np.ndarray, a, b, r, spacing: float) -> np.ndarray:
    """(N, n_caps): signed distance from each capsule's axis to the model surface at each
    particle pose, negative inside (the side the nearest point's outward normal points away
    from), the smallest over the axis samples."""
    S, ci = segment_samples(a, b, r, spacing)
    P = _to_local(poses, S)  # (N, s, 3)
    flat = P.reshape(-1, 3)
    d, idx = model.tree.query(flat)
    side = np.einsum("ij,ij->i", flat - model.points[idx], model.normals[idx])
    # the normal's side is trusted only near the surface: kitchenware walls are a few mm thick,
    # and far from a partial cloud the nearest point's normal says nothing about inside/outside
    d = np.where((side < 0.0) & (d < INSIDE_BAND), -d, d).reshape(len(poses), len(S))
    out = np.full((len(poses), len(a)), np.inf)
    np.minimum.at(out.T, ci, d.T)
    return out


def evidence_loglik(model: ObjectModel, poses: np.ndarray, ev: Evidence, sigma: float) -> np.ndarray:
    """Per particle ``log p(y | x, b^z) = sum_j log p(y(j) | x(j), b^z)`` (Sec. 4.5)."""
    ll = np.zeros(len(poses))
    for caps, touched in [(c, False) for c in ev.free] + ([(ev.quiet, False)] if ev.quiet else []) + \
            ([(ev.touch, True)] if ev.touch else []):
        a, b, r = (np.asarray(v, float) for v in caps)
        if len(a) == 0:
            continue
        d = _axis_distance(model, poses, a, b, r, spacing=0.5 * float(r.min()))
        if touched:  # the link's surface should be on the hypothesised object surface
            gap = np.abs(d - r)
            ll += (-0.5 * (gap / sigma) ** 2).sum(axis=1)
        else:  # the link should not be inside the hypothesised object
            pen = np.maximum(0.0, r - d)
            ll += (-0.5 * (pen / sigma) ** 2).sum(axis=1)
    return ll
