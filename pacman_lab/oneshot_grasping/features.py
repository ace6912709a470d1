"""Surface features of a point cloud (annex A.3, Sec. 3.2, Eq. 8).

Every cloud point ``p`` gets a frame ``(normal, k_1, k_2)`` and a descriptor ``r = (r_1, r_2)``:
the normal from PCA over the neighbours within ``radius`` (Kanatani 2005), the principal
curvature directions ``k_1`` (largest curvature magnitude) and ``k_2 = normal x k_1`` in the
tangent plane, and the principal curvatures ``r_1``, ``r_2`` along them (Fig. 2). The feature is
``x = (v, r)`` with ``v = (p, q)`` (Eq. 8), ``q`` the quaternion of that frame.

Curvature: a local quadric ``h = a u^2 + b u v + c v^2 + d u + e v + f`` is fitted by least
squares to the neighbours' heights ``h`` over the tangent plane ``(u, v)``; the principal
curvatures are the eigenvalues of ``-[[2a, b], [b, 2c]]`` (sign: positive where the surface bends
away from the normal, e.g. ``+1/R`` on the outside of a sphere of radius R with outward normals),
the directions its eigenvectors.

Ambiguities (Sec. 3.2): ``(k_1, k_2)`` and ``(-k_1, -k_2)`` describe the same surface, so the sign
is drawn at random per point; where the two curvatures are nearly equal (spheres, planes, noisy
flat patches) the direction of ``k_1`` in the tangent plane is drawn uniformly. The ambiguity
then shows in the feature statistics, as the paper does it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kernels import matrix_to_quat

__all__ = ["SurfaceFeatures", "surface_features"]


@dataclass
class SurfaceFeatures:
    """Surface features ``x_j = (p_j, q_j, r_j)`` (Eq. 8) of ``n`` cloud points.

    ``p`` (n, 3) m; ``q`` (n, 4) unit quaternions (w, x, y, z) of the rotation matrix whose
    columns are (``normals``, ``k1``, ``k2``): column 0 (the frame's x axis) is the outward
    surface normal, column 1 (y) the first principal direction, column 2 (z) the second,
    ``k2 = normal x k1``; ``r`` (n, 2) principal curvatures (1/m) along ``k1`` and ``k2``,
    ``|r_1| >= |r_2|``; ``index`` (n,) the rows of the input cloud they came from.
    """

    p: np.ndarray
    q: np.ndarray
    r: np.ndarray
    normals: np.ndarray
    k1: np.ndarray
    k2: np.ndarray
    index: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.p)

    @property
    def R(self) -> np.ndarray:
        """(n, 3, 3) frames, columns (normal, k1, k2)."""
        return np.stack([self.normals, self.k1, self.k2], axis=2)

    def subset(self, idx) -> "SurfaceFeatures":
        idx = np.asarray(idx)
        return SurfaceFeatures(self.p[idx], self.q[idx], self.r[idx], self.normals[idx], self.k1[idx],
                               self.k2[idx], None if self.index is None else self.index[idx])

    def transformed(self, T) -> "SurfaceFeatures":
        """The same features after the rigid motion ``T`` (4x4); curvatures are invariant."""
        T = np.asarray(T, float)
        R, t = T[:3, :3], T[:3, 3]
        n, a, b = self.normals @ R.T, self.k1 @ R.T, self.k2 @ R.T
        return SurfaceFeatures(self.p @ R.T + t, matrix_to_quat(np.stack([n, a, b], axis=2)), self.r.copy(),
                               n, a, b, None if self.index is None else self.index.copy())


def _check_cloud(points, name: str) -> np.ndarray:
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3:
        raise ValueError(f"{name}: must be an (n, 3) array, got shape {P.shape}")
    if len(P) == 0:
        raise ValueError(f"{name}: is empty (0 points)")
    bad = ~np.isfinite(P).all(axis=1)
    if bad.any():
        raise ValueError(f"{name}: contains NaN or inf in {int(bad.sum())} rows (first: row {int(np.flatnonzero(bad)[0])})")
    return P


def _tangent_basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing each normal to a right-handed frame (n, t1, t2)."""
    e = np.zeros_like(n)
    e[np.arange(len(n)), np.argmin(np.abs(n), axis=1)] = 1.0
    t1 = np.cross(n, e)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(n, t1)


def surface_features(points, normals=None, radius: float = 0.01, rng: np.random.Generator | None = None, *,
                     viewpoint=None, min_neighbours: int = 10, umbilic_tol: float = 0.2,
                     flat_curvature: float = 5.0, voxel: float | None = None) -> SurfaceFeatures:
    """Surface features (Eq. 8) of a cloud.

    ``points`` (n, 3) m. ``normals``: given outward normals (e.g. of a sampled mesh), else PCA
    normals oriented towards ``viewpoint`` (a camera position) or, without one, away from the
    cloud's centroid. ``radius`` (m): the neighbourhood of the PCA and the quadric fit; points
    with fewer than ``min_neighbours`` neighbours are dropped (``index`` keeps the rows kept).
    ``rng``: the sign and tangent draws of the ambiguities (a fixed default stream if None).
    Ambiguous tangent direction where ``|r_1 - r_2| < umbilic_tol |r_1| + flat_curvature`` (1/m).
    ``voxel`` (m): first replace the cloud by its voxel centroids (RobotsLab/Golem's image
    plugin uses a 1.5 mm leaf); ``index`` then refers to the down-sampled cloud.
    Raises ``ValueError`` naming ``points``, ``normals`` or ``radius`` for bad input.
    """
    from scipy.spatial import cKDTree

    P = _check_cloud(points, "points")
    if not (np.isfinite(radius) and radius > 0):
        raise ValueError(f"radius = {radius!r}: must be a positive length (m)")
    if min_neighbours < 6:
        raise ValueError(f"min_neighbours = {min_neighbours}: the quadric fit needs at least 6")
    if len(P) < min_neighbours:
        raise ValueError(f"points: {len(P)} points are too few for curvature (need at least "
                         f"min_neighbours = {min_neighbours})")
    N_in = None
    if normals is not None:
        N_in = _check_cloud(normals, "normals")
        if N_in.shape != P.shape:
            raise ValueError(f"normals: shape {N_in.shape} differs from points {P.shape}")
        nn = np.linalg.norm(N_in, axis=1)
        if np.any(nn < 1e-12):
            raise ValueError("normals: contains zero vectors")
        N_in = N_in / nn[:, None]
    if voxel is not None:
        from pacman_lab.geometry.pointclouds import voxel_downsample

        if not (np.isfinite(voxel) and voxel > 0):
            raise ValueError(f"voxel = {voxel!r}: must be a positive length (m) or None")
        if N_in is None:
            P = voxel_downsample(P, voxel)
        else:
            P, N_in = voxel_downsample(P, voxel, N_in)
        if len(P) < min_neighbours:
            raise ValueError(f"points: {len(P)} voxels of {voxel} m are too few for curvature "
                             f"(need at least min_neighbours = {min_neighbours})")
    if rng is None:
        from pacman_lab.core.seeds import rng as seeded

        rng = seeded(0, "surface_features")

    tree = cKDTree(P)
    nbrs = tree.query_ball_point(P, r=radius, return_sorted=False)
    counts = np.fromiter((len(x) for x in nbrs), dtype=int, count=len(P))
    keep = np.flatnonzero(counts >= min_neighbours)
    if len(keep) == 0:
        raise ValueError(f"points: no point has min_neighbours = {min_neighbours} neighbours within "
                         f"radius = {radius} m; too few points for curvature (use a larger radius or a denser cloud)")
    counts = counts[keep]
    idx = np.concatenate([np.asarray(nbrs[i], dtype=int) for i in keep])
    owner = np.repeat(np.arange(len(keep)), counts)
    starts = np.r_[0, np.cumsum(counts)[:-1]]
    Pk = P[keep]

    if N_in is None:  # PCA normal: eigenvector of the smallest covariance eigenvalue
        D = P[idx] - np.add.reduceat(P[idx], starts, axis=0)[owner] / counts[owner, None]
        C = np.add.reduceat(D[:, :, None] * D[:, None, :], starts, axis=0)
        n = np.linalg.eigh(C)[1][:, :, 0]
        ref = (np.asarray(viewpoint, float)[None] - Pk) if viewpoint is not None else (Pk - P.mean(axis=0))
        n[np.einsum("ij,ij->i", n, ref) < 0] *= -1.0
    else:
        n = N_in[keep]

    # quadric fit in the tangent frame (t1, t2, n) of each point
    t1, t2 = _tangent_basis(n)
    d = P[idx] - Pk[owner]
    u = np.einsum("ij,ij->i", d, t1[owner])
    v = np.einsum("ij,ij->i", d, t2[owner])
    h = np.einsum("ij,ij->i", d, n[owner])
    s = 1.0 / radius  # scale to O(1) for conditioning
    u, v, h = u * s, v * s, h * s
    A = np.column_stack([u * u, u * v, v * v, u, v, np.ones_like(u)])
    AtA = np.add.reduceat(A[:, :, None] * A[:, None, :], starts, axis=0)
    Ath = np.add.reduceat(A * h[:, None], starts, axis=0)
    AtA += 1e-9 * np.eye(6)[None]
    coef = np.linalg.solve(AtA, Ath[:, :, None])[:, :, 0]
    a, b, c = coef[:, 0], coef[:, 1], coef[:, 2]
    II = -np.stack([np.stack([2 * a, b], 1), np.stack([b, 2 * c], 1)], 1) * s  # 1/m
    lam, vec = np.linalg.eigh(II)  # ascending
    order = np.argsort(-np.abs(lam), axis=1)
    rows = np.arange(len(lam))[:, None]
    lam = lam[rows, order]
    vec = vec[np.arange(len(lam))[:, None, None], np.arange(2)[None, :, None], order[:, None, :]]
    k1 = vec[:, 0, 0:1] * t1 + vec[:, 1, 0:1] * t2
    k1 /= np.linalg.norm(k1, axis=1, keepdims=True)

    # ambiguities (Sec. 3.2): random direction where r_1 ~ r_2, then a random sign of (k1, k2)
    amb = np.abs(lam[:, 0] - lam[:, 1]) < umbilic_tol * np.abs(lam[:, 0]) + flat_curvature
    phi = rng.uniform(0.0, 2 * np.pi, len(k1))
    k1 = np.where(amb[:, None], np.cos(phi)[:, None] * t1 + np.sin(phi)[:, None] * t2, k1)
    sign = np.where(rng.random(len(k1)) < 0.5, -1.0, 1.0)[:, None]
    k1 = sign * k1
    k2 = np.cross(n, k1)
    q = matrix_to_quat(np.stack([n, k1, k2], axis=2))
    return SurfaceFeatures(p=Pk.copy(), q=q, r=lam.copy(), normals=n.copy(), k1=k1, k2=k2, index=keep)
