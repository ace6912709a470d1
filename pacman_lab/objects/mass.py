"""Mass, centre of mass and inertia from a declared mass.

The scans are open (holes, missing bottoms), so a closed-surface volume integral is wrong for
them. Two routes, both valid on open meshes:

* ``shell`` (scans): kitchenware is a thin wall (ceramic, steel, plastic), so the declared mass
  is spread uniformly over the surface area. Exact per-triangle second moments:
  ``int_T x x^T dA = A/12 (sum_i v_i v_i^T + s s^T)``, ``s = v_0 + v_1 + v_2``. A hole only
  removes its own area.
* ``solid`` (procedural objects): uniform density over the convex parts, which tile the body
  without overlaps (up to handle roots), using trimesh's exact closed-mesh integrals per part.

The volume reported for scans is the voxel-filled volume (surface voxels at ``pitch`` plus the
cavities they enclose, scipy's binary hole filling); it closes holes smaller than a voxel and
leaves open cavities (a mug's inside) empty, which is what a collision-volume check needs.

Declared masses (plausible empty kitchenware, kg) and the areal densities used for scans without
one: see ``catalog``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["MassProperties", "shell_mass_properties", "solid_mass_properties", "voxel_volume", "check_mass",
           "MAX_VOXELS"]

#: The voxel fill allocates one byte per cell (and scipy a few more): 2e8 cells is ~1 GB at most.
#: A 30 cm object at 2 mm needs 3.4e6; a wrong unit (a millimetre scan read as metres) needs 1e15.
MAX_VOXELS = 200_000_000


def check_mass(mass, what: str) -> float:
    """``mass`` as a float if it is a finite positive number, else a ValueError naming ``what``."""
    try:
        m = float(mass)
    except (TypeError, ValueError):
        raise ValueError(f"mass of {what} must be a positive number in kg, got {mass!r}") from None
    if not np.isfinite(m) or m <= 0:
        raise ValueError(f"mass of {what} must be a positive number in kg, got {mass!r}")
    return m


@dataclass(frozen=True)
class MassProperties:
    mass: float  # kg
    com: np.ndarray  # (3,) m, object frame
    inertia: np.ndarray  # (3, 3) kg m^2 about the COM, object axes
    model: str  # "shell" | "solid"

    @property
    def principal(self) -> tuple[np.ndarray, np.ndarray]:
        """Principal moments (ascending) and axes (columns)."""
        return np.linalg.eigh(self.inertia)


def _about_com(mass: float, second: np.ndarray, com: np.ndarray) -> np.ndarray:
    # second = int x x^T dm about the origin -> inertia about the COM
    S = second - mass * np.outer(com, com)
    return np.trace(S) * np.eye(3) - S


def shell_mass_properties(vertices: np.ndarray, faces: np.ndarray, mass: float) -> MassProperties:
    """Thin-shell mass properties of a (possibly open) triangle mesh."""
    mass = check_mass(mass, "the shell")
    tri = np.asarray(vertices, float)[np.asarray(faces)]
    A = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    total = A.sum()
    if total <= 0:
        raise ValueError("shell_mass_properties: mesh has zero surface area")
    sigma = mass / total
    s = tri.sum(axis=1)
    com = (A[:, None] * s / 3).sum(axis=0) / total
    vv = np.einsum("fij,fik->jk", tri * A[:, None, None], tri)
    ss = np.einsum("f,fj,fk->jk", A, s, s)
    second = sigma * (vv + ss) / 12
    return MassProperties(mass, com, _about_com(mass, second, com), "shell")


def solid_mass_properties(parts: list, mass: float) -> MassProperties:
    """Uniform-density mass properties of a union of closed convex parts (no overlaps assumed)."""
    mass = check_mass(mass, "the solid")
    if not parts:
        raise ValueError("solid_mass_properties: no parts")
    vols = np.array([p.volume for p in parts])
    if (vols <= 0).any():
        raise ValueError("solid_mass_properties: a part has non-positive volume (not closed or inverted)")
    rho = mass / vols.sum()
    com = sum(v * p.center_mass for v, p in zip(vols, parts)) / vols.sum()
    second = np.zeros((3, 3))
    for v, p in zip(vols, parts):
        m = rho * v
        I_c = p.moment_inertia * (m / p.mass)  # trimesh uses density 1: scale to our mass
        S_c = 0.5 * np.trace(I_c) * np.eye(3) - I_c  # second moment about the part's COM
        second += S_c + m * np.outer(p.center_mass, p.center_mass)
    return MassProperties(mass, com, _about_com(mass, second, com), "solid")


def voxel_volume(mesh, pitch: float = 0.002, seed: int = 0) -> float:
    """Volume of the voxel-filled mesh (m^3): surface voxels plus the cavities they enclose.

    Surface voxels are marked by dense area-uniform surface samples (16 per voxel face area,
    much faster than trimesh's subdivision voxeliser on 15k-face scans), then enclosed
    cavities are filled with scipy's ``binary_fill_holes``.
    """
    from scipy import ndimage

    if not (isinstance(pitch, (int, float, np.floating)) and np.isfinite(pitch) and pitch > 0):
        raise ValueError(f"voxel_volume: pitch must be a positive length in m, got {pitch!r}")
    cells = np.prod(np.ceil(np.asarray(mesh.extents, dtype=float) / pitch) + 3)
    if not np.isfinite(cells) or cells > MAX_VOXELS:
        ext = " x ".join(f"{e:.3g}" for e in mesh.extents)
        raise ValueError(f"voxel_volume: a {ext} m mesh at pitch {pitch:g} m needs {cells:.3g} voxels "
                         f"(limit {MAX_VOXELS:.0e}); is the mesh in metres?")
    n = int(16 * mesh.area / pitch**2) + 1000
    rng = np.random.default_rng(seed)
    tri = np.asarray(mesh.triangles)
    A = np.asarray(mesh.area_faces)
    f = rng.choice(len(tri), size=n, p=A / A.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    pts = tri[f, 0] + u[:, None] * (tri[f, 1] - tri[f, 0]) + v[:, None] * (tri[f, 2] - tri[f, 0])
    pts = np.r_[pts, np.asarray(mesh.vertices)]
    lo = pts.min(axis=0) - pitch
    idx = np.floor((pts - lo) / pitch).astype(int)
    grid = np.zeros(idx.max(axis=0) + 2, dtype=bool)
    grid[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    filled = ndimage.binary_fill_holes(grid)
    return float(filled.sum() * pitch**3)
