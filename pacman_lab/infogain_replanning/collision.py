"""Collision detection between the robot and an object point cloud (A.4 Sec. 4.2, Fig. 3).

The object is "a 2-level structure": its cloud's axis-aligned bounding box (level 1: skip links
whose own boxes do not overlap it) and the cloud in a KD-tree (level 2: the cloud points near a
link, each tested for inclusion in the link's convex body). The paper's KD-tree is FLANN; ours
is ``scipy.spatial.cKDTree``. Robot bodies are capsules (segment + radius) and oriented boxes
(:mod:`.robot`). The table is the half-space z < ``table_z``.

``brute_force_collides`` tests every point against every body, the reference the tests and the
benchmark compare against.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["CloudCollider", "segment_distances", "brute_force_collides", "points_in_boxes"]


def segment_distances(P: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances of points ``P`` (n, 3) to the segment ``a``-``b`` (3,)."""
    ab = b - a
    L2 = float(ab @ ab)
    t = np.zeros(len(P)) if L2 < 1e-18 else np.clip((P - a) @ ab / L2, 0.0, 1.0)
    return np.linalg.norm(P - (a + t[:, None] * ab), axis=1)


def points_in_boxes(P: np.ndarray, T: np.ndarray, half: np.ndarray) -> np.ndarray:
    """(n_boxes, n_points) bool: point inside the oriented box (frame ``T``, half sizes)."""
    if len(T) == 0:
        return np.zeros((0, len(P)), bool)
    local = np.einsum("bji,bnj->bni", T[:, :3, :3], P[None, :, :] - T[:, None, :3, 3])
    return np.all(np.abs(local) <= half[:, None, :], axis=2)


def brute_force_collides(points: np.ndarray, a, b, r, Tb, half) -> np.ndarray:
    """Per body (capsules first, then boxes): does any cloud point lie inside it?"""
    P = np.asarray(points, float)
    caps = np.array([bool(np.any(segment_distances(P, a[i], b[i]) <= r[i])) for i in range(len(r))], bool)
    boxes = points_in_boxes(P, np.asarray(Tb), np.asarray(half)).any(axis=1) if len(Tb) else np.zeros(0, bool)
    return np.concatenate([caps, boxes])


class CloudCollider:
    """Level 1 (bounding box) + level 2 (KD-tree) collision checker for one cloud in the world.

    ``points``: the object's cloud at the pose used for planning (Sec. 4.2: the expected pose).
    """

    def __init__(self, points: np.ndarray, table_z: float | None = 0.0):
        P = np.asarray(points, float)
        if P.ndim != 2 or P.shape[1] != 3 or len(P) == 0:
            raise ValueError(f"CloudCollider: points must be a non-empty (n, 3) array, got shape {P.shape}")
        self.points = P
        self.lo, self.hi = P.min(axis=0), P.max(axis=0)
        self.tree = cKDTree(P)
        self.table_z = table_z
        self.queries = 0

    def body_hits(self, a, b, r, Tb, half) -> np.ndarray:
        """Per body (capsules, then boxes): collides with the cloud."""
        self.queries += 1
        a, b, r = np.asarray(a), np.asarray(b), np.asarray(r)
        out = np.zeros(len(r) + len(Tb), bool)
        # level 1: the capsule's box against the cloud's box
        clo = np.minimum(a, b) - r[:, None]
        chi = np.maximum(a, b) + r[:, None]
        near = np.nonzero(np.all((clo <= self.hi) & (chi >= self.lo), axis=1))[0]
        if len(near):
            # level 2: the cloud points within the capsule's bounding sphere, then exact
            c = 0.5 * (a[near] + b[near])
            rad = 0.5 * np.linalg.norm(b[near] - a[near], axis=1) + r[near]
            for i, idx in zip(near, self.tree.query_ball_point(c, rad)):
                if idx and np.any(segment_distances(self.points[idx], a[i], b[i]) <= r[i]):
                    out[i] = True
        for j in range(len(Tb)):
            hw = np.abs(Tb[j, :3, :3]) @ half[j]  # the oriented box's world-axis half extents
            blo, bhi = Tb[j, :3, 3] - hw, Tb[j, :3, 3] + hw
            if np.all((blo <= self.hi) & (bhi >= self.lo)):
                idx = self.tree.query_ball_point(Tb[j, :3, 3], float(np.linalg.norm(half[j])))
                if idx:
                    out[len(r) + j] = bool(points_in_boxes(self.points[idx], Tb[j:j + 1], half[j:j + 1]).any())
        return out

    def collides(self, a, b, r, Tb, half, skip_table: np.ndarray | None = None) -> bool:
        """Robot geometry in collision with the cloud or below the table (``skip_table``:
        capsules exempt from the table test, e.g. the base standing on it)."""
        if self.table_z is not None:
            low = np.minimum(a[:, 2], b[:, 2]) - r < self.table_z
            if skip_table is not None:
                low &= ~skip_table
            if low.any():
                return True
            if len(Tb):
                hz = np.einsum("bj,bj->b", np.abs(Tb[:, 2, :3]), half)  # boxes' vertical half extents
                if np.any(Tb[:, 2, 3] - hz < self.table_z):
                    return True
        return bool(self.body_hits(a, b, r, Tb, half).any())

    def nearest(self, P: np.ndarray):
        """(distance, index) of the closest cloud point to each of ``P``."""
        return self.tree.query(np.asarray(P, float))
