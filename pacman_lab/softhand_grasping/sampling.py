"""Palm-pose sampling strategies of A.1 Sec. V.

* :func:`spherical_poses`: the first strategy (abandoned by the paper): palm origin in
  spherical coordinates (radius, azimuth, elevation) around the object frame origin, palm
  normal through the centre, rotation about the normal.
* :func:`mesh_point_poses`: the paper's strategy: a mesh point ``p`` with outward normal ``n``;
  palm origin ``p + offset n`` (offset 5 mm), palm normal ``-n`` (the palm faces the object),
  ``n_rot`` rotations about it.
* :func:`neighbourhood`: ``choose`` of the ``k`` mesh points closest to a successful one, at
  random (10 of 40 in the paper); their postures form a "cloud".

Poses are 4x4 matrices of the palm contact frame (see ``trial``): z = palm normal towards the
object, x = along the fingers.
"""

from __future__ import annotations

import numpy as np

__all__ = ["mesh_points", "frame_from_normal", "mesh_point_poses", "spherical_poses", "neighbourhood"]


def mesh_points(mesh, n: int = 3000, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """The "points of the object mesh" and their normals (A.1 Sec. V).

    ``n`` points drawn on the surface with probability proportional to area (seeded, so the
    set is fixed for a mesh), each with its face's normal as the mesh's winding gives it (not
    re-oriented: A.1 Sec. VI notes that CAD normals are not always orthogonal to the surface;
    scans share the problem). Area sampling rather than the raw vertices because procedural
    meshes have few vertices, all on edges where the normal is undefined, and scans have
    vertex densities that follow the scanner, not the surface.
    """
    import trimesh

    pts, fidx = trimesh.sample.sample_surface(mesh, int(n), seed=int(seed))
    nrm = np.asarray(mesh.face_normals, float)[fidx]
    return np.asarray(pts, float), nrm / np.linalg.norm(nrm, axis=1, keepdims=True)


def frame_from_normal(z: np.ndarray, angle: float, origin: np.ndarray) -> np.ndarray:
    """4x4 with z axis ``z``, origin ``origin`` and x axis rotated by ``angle`` about z from a
    reference direction (the projection of world +z, or of world +x when z is vertical)."""
    z = np.asarray(z, float)
    z = z / np.linalg.norm(z)
    ref = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x0 = ref - (ref @ z) * z
    x0 /= np.linalg.norm(x0)
    y0 = np.cross(z, x0)
    x = np.cos(angle) * x0 + np.sin(angle) * y0
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, np.cross(z, x), z, origin
    return T


def mesh_point_poses(point, normal, n_rot: int = 8, offset: float = 0.005) -> list[np.ndarray]:
    """The ``n_rot`` palm poses of one mesh point (A.1 Sec. V): origin ``offset`` m out along
    the outward normal, palm normal opposite to it, rotations ``2 pi k / n_rot``."""
    p, n = np.asarray(point, float), np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    return [frame_from_normal(-n, 2 * np.pi * k / n_rot, p + offset * n) for k in range(n_rot)]


def spherical_poses(centre, radii, azimuths, elevations, n_rot: int) -> list[tuple[dict, np.ndarray]]:
    """The first strategy: for each (radius, azimuth, elevation, rotation) a palm pose whose
    origin lies on the sphere around ``centre`` and whose normal points at ``centre``.
    Returns (labels, pose) pairs."""
    c = np.asarray(centre, float)
    out = []
    for r in radii:
        for az in azimuths:
            for el in elevations:
                d = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
                for k in range(n_rot):
                    T = frame_from_normal(-d, 2 * np.pi * k / n_rot, c + r * d)
                    out.append(({"radius": float(r), "azimuth": float(az), "elevation": float(el), "rot": k}, T))
    return out


def neighbourhood(points: np.ndarray, index: int, rng: np.random.Generator, k: int = 40,
                  choose: int = 10) -> np.ndarray:
    """Indices of ``choose`` points drawn at random among the ``k`` points closest to
    ``points[index]`` (the point itself excluded), A.1 Sec. V."""
    from scipy.spatial import cKDTree

    pts = np.asarray(points, float)
    if not 0 <= index < len(pts):
        raise IndexError(f"neighbourhood: index {index} outside 0..{len(pts) - 1}")
    kk = min(k + 1, len(pts))
    _, idx = cKDTree(pts).query(pts[index], k=kk)
    idx = [int(i) for i in np.atleast_1d(idx) if int(i) != index][:k]
    return np.sort(rng.choice(idx, size=min(choose, len(idx)), replace=False))
