"""Point clouds: surface sampling, PCA normals and curvature, voxel down-sampling, virtual depth views.

The deliverable's methods work on point clouds of the objects: A.2 decomposes the cloud into
minimum-volume bounding boxes (its Sec. II) and checks hand-box collisions against cloud points
(Sec. III); A.3/A.4 use partial views. Normals and curvature are the usual PCA estimates:
for the neighbours within ``radius`` the covariance C has eigenvalues l0 <= l1 <= l2; the normal
is the eigenvector of l0, the surface variation (curvature) ``l0 / (l0 + l1 + l2)``.
Virtual depth views cast one ray per pixel (trimesh, with embreex when installed: ~ms per view).
Camera convention (OpenCV): z along the optical axis, x right, y down; build the pose with
``poses.look_at(eye, target)``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["sample_surface", "estimate_normals", "voxel_downsample", "DepthView", "depth_view"]


def sample_surface(mesh, n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """``n`` area-uniform points on a mesh and their (face) normals."""
    import trimesh

    pts, fi = trimesh.sample.sample_surface(mesh, n, seed=seed)
    return np.asarray(pts), np.asarray(mesh.face_normals[fi])


def estimate_normals(points: np.ndarray, radius: float, min_neighbours: int = 5,
                     viewpoint=None, reference_normals: np.ndarray | None = None
                     ) -> tuple[np.ndarray, np.ndarray]:
    """PCA normals and surface variation in a ball of ``radius`` (scipy cKDTree).

    Orientation: towards ``viewpoint`` if given, else consistent with ``reference_normals``
    if given, else unoriented. Points with fewer than ``min_neighbours`` neighbours get NaN.
    """
    from scipy.spatial import cKDTree

    P = np.asarray(points, dtype=float)
    tree = cKDTree(P)
    nbrs = tree.query_ball_point(P, r=radius)
    counts = np.fromiter((len(x) for x in nbrs), dtype=int, count=len(P))
    idx = np.concatenate([np.asarray(x, dtype=int) for x in nbrs])
    starts = np.r_[0, np.cumsum(counts)[:-1]]
    Q = P[idx]
    S1 = np.add.reduceat(Q, starts, axis=0)
    S2 = np.add.reduceat(Q[:, :, None] * Q[:, None, :], starts, axis=0)
    mean = S1 / counts[:, None]
    C = S2 / counts[:, None, None] - mean[:, :, None] * mean[:, None, :]
    w, V = np.linalg.eigh(C)
    normals = V[:, :, 0]
    w = np.clip(w, 0, None)
    curvature = w[:, 0] / np.maximum(w.sum(axis=1), 1e-300)
    if viewpoint is not None:
        flip = np.einsum("ij,ij->i", normals, np.asarray(viewpoint, float) - P) < 0
        normals[flip] *= -1
    elif reference_normals is not None:
        flip = np.einsum("ij,ij->i", normals, reference_normals) < 0
        normals[flip] *= -1
    few = counts < min_neighbours
    normals[few] = np.nan
    curvature[few] = np.nan
    return normals, curvature


def voxel_downsample(points: np.ndarray, voxel: float, normals: np.ndarray | None = None):
    """Centroid of the points in each occupied voxel (and the normalised mean normal)."""
    P = np.asarray(points, dtype=float)
    keys = np.floor(P / voxel).astype(np.int64)
    _, inv, cnt = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inv = inv.ravel()
    out = np.zeros((len(cnt), 3))
    np.add.at(out, inv, P)
    out /= cnt[:, None]
    if normals is None:
        return out
    nn = np.zeros_like(out)
    np.add.at(nn, inv, np.asarray(normals, dtype=float))
    nn /= np.maximum(np.linalg.norm(nn, axis=1, keepdims=True), 1e-300)
    return out, nn


@dataclass
class DepthView:
    depth: np.ndarray  # (H, W) metres along the optical axis, NaN where no hit
    points_world: np.ndarray  # (N, 3) visible surface points
    normals_world: np.ndarray  # (N, 3) face normals at the hits, facing the camera
    pixels: np.ndarray  # (N, 2) (row, col) of each point
    T_world_cam: np.ndarray
    K: np.ndarray  # 3x3 intrinsics


def depth_view(mesh, T_world_cam: np.ndarray, width: int = 160, height: int = 120,
               fov_y_deg: float = 45.0, max_range: float = 10.0, noise_std: float = 0.0,
               rng: np.random.Generator | None = None) -> DepthView:
    """Virtual depth camera: one ray per pixel centre, first hit only (a partial point cloud).

    ``noise_std``: Gaussian depth noise (m) added along each ray (needs ``rng``).
    """
    T = np.asarray(T_world_cam, dtype=float)
    f = 0.5 * height / np.tan(np.radians(fov_y_deg) / 2)
    K = np.array([[f, 0, (width - 1) / 2], [0, f, (height - 1) / 2], [0, 0, 1.0]])
    rows, cols = np.mgrid[0:height, 0:width]
    d_cam = np.stack([(cols - K[0, 2]) / f, (rows - K[1, 2]) / f, np.ones_like(rows, dtype=float)], -1).reshape(-1, 3)
    d_world = d_cam @ T[:3, :3].T
    d_world /= np.linalg.norm(d_world, axis=1, keepdims=True)
    origins = np.broadcast_to(T[:3, 3], d_world.shape)
    loc, iray, itri = mesh.ray.intersects_location(origins, d_world, multiple_hits=False)
    z = (loc - T[:3, 3]) @ T[:3, 2]  # depth along the optical axis
    keep = (z > 0) & (np.linalg.norm(loc - T[:3, 3], axis=1) < max_range)
    loc, iray, itri, z = loc[keep], iray[keep], itri[keep], z[keep]
    if noise_std > 0:
        if rng is None:
            raise ValueError("depth_view: noise_std > 0 needs an rng")
        dz = rng.normal(0.0, noise_std, len(z))
        loc = loc + d_world[iray] * (dz / (d_world[iray] @ T[:3, 2]))[:, None]
        z = z + dz
    depth = np.full(height * width, np.nan)
    depth[iray] = z
    n = np.asarray(mesh.face_normals[itri])
    n[np.einsum("ij,ij->i", n, d_world[iray]) > 0] *= -1  # face the camera
    pix = np.stack([iray // width, iray % width], axis=1)
    return DepthView(depth.reshape(height, width), loc, n, pix, T, K)
