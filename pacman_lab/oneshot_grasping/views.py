"""Virtual depth views of an object on the table, stitched in the world frame (A.3 Sec. 2, 3.2, 5).

The paper's robot takes "one to seven images captured from viewpoints spanning up to
approximately 200 degrees around the object" with a wrist-mounted PrimeSense Carmine 1.09 (Sec. 2,
5.1); stitching is "trivial, since we know the exact pose of the camera at each frame from the
robot's forward kinematics" (Sec. 5.1). Here each view is a ray-cast depth image of the object's
scan (``pacman_lab.geometry.pointclouds.depth_view``) with Gaussian depth noise; the views are
merged in the world frame and voxel-downsampled. Only the object is ray cast: the table plane,
which the real pipeline removes by segmentation, never enters the cloud.

Coverage (the share of the model surface the cloud recovers; the paper's Sec. 2 says one view
recovers "as little as 20 %") is measured on area-uniform samples of the scan: a sample counts
as seen when a cloud point lies within ``coverage_radius``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pacman_lab.geometry.pointclouds import depth_view, sample_surface, voxel_downsample
from pacman_lab.geometry.poses import look_at

__all__ = ["ViewSettings", "Cloud", "camera_poses", "capture", "coverage"]


@dataclass(frozen=True)
class ViewSettings:
    """Camera and cloud-processing constants (ours; A.3 gives only the sensor and the arc)."""

    span_deg: float = 200.0  # A.3 Sec. 2: views spanning "up to approximately 200 degrees"
    distance: float = 0.55  # m, camera to the object's centre (a Carmine's near range is ~0.35 m)
    elevation_deg: float = 40.0  # above the table plane: a wrist camera looking down at the object
    azimuth0_deg: float = 180.0  # centre of the arc about the world z axis, from +x: the robot's side (-x)
    width: int = 320  # pixels (half the Carmine's 640 x 480: ~1.6 mm per pixel at 0.55 m)
    height: int = 240
    fov_y_deg: float = 45.0  # Carmine 1.09: 45 deg vertical field of view
    noise_std: float = 0.001  # m, depth noise (structured-light sensors: ~1 mm at 0.5 m)
    voxel: float = 0.0015  # m, downsampling of the stitched cloud (RobotsLab/Golem GolemDataImage.xml: 1.5 mm leaf)
    coverage_radius: float = 0.005  # m
    coverage_samples: int = 4000


@dataclass
class Cloud:
    """A stitched partial point cloud in the world frame."""

    points: np.ndarray  # (n, 3)
    normals: np.ndarray  # (n, 3), facing the cameras
    n_views: int
    n_raw: int  # points before downsampling
    coverage: float  # share of the model surface within coverage_radius of a point
    camera_poses: list  # 4x4 each

    def __len__(self) -> int:
        return len(self.points)


def camera_poses(n_views: int, center, vs: ViewSettings = ViewSettings()) -> list[np.ndarray]:
    """``n_views`` camera poses on an arc of ``span_deg`` about the vertical through ``center``,
    all at ``elevation_deg`` and ``distance``, looking at ``center``; one view sits mid-arc."""
    c = np.asarray(center, float)
    if n_views == 1:
        az = np.array([vs.azimuth0_deg])
    else:
        az = vs.azimuth0_deg + np.linspace(-vs.span_deg / 2, vs.span_deg / 2, n_views)
    el = np.radians(vs.elevation_deg)
    out = []
    for a in np.radians(az):
        eye = c + vs.distance * np.array([np.cos(el) * np.cos(a), np.cos(el) * np.sin(a), np.sin(el)])
        out.append(look_at(eye, c))
    return out


def coverage(mesh, points: np.ndarray, radius: float, n_samples: int, seed: int = 0) -> float:
    """Share of ``n_samples`` area-uniform samples of ``mesh`` within ``radius`` of ``points``."""
    from scipy.spatial import cKDTree

    if len(points) == 0:
        return 0.0
    S, _ = sample_surface(mesh, n_samples, seed=seed)
    d, _ = cKDTree(points).query(S, distance_upper_bound=radius)
    return float(np.mean(np.isfinite(d)))


def capture(mesh_world, n_views: int, rng: np.random.Generator, vs: ViewSettings = ViewSettings(),
            center=None) -> Cloud:
    """Take ``n_views`` noisy depth views of ``mesh_world`` (a trimesh already in the world
    frame), stitch them, downsample to ``vs.voxel`` and measure the coverage."""
    if n_views < 1:
        raise ValueError(f"capture: n_views must be >= 1, got {n_views}")
    c = mesh_world.bounds.mean(axis=0) if center is None else np.asarray(center, float)
    poses = camera_poses(n_views, c, vs)
    P, N = [], []
    for T in poses:
        v = depth_view(mesh_world, T, vs.width, vs.height, vs.fov_y_deg, noise_std=vs.noise_std, rng=rng)
        P.append(v.points_world)
        N.append(v.normals_world)
    P = np.concatenate(P) if P else np.zeros((0, 3))
    N = np.concatenate(N) if N else np.zeros((0, 3))
    n_raw = len(P)
    if n_raw:
        P, N = voxel_downsample(P, vs.voxel, N)
        # a voxel straddling a thin wall seen from both sides averages its normals to ~0: drop it
        keep = np.linalg.norm(N, axis=1) > 0.5
        P, N = P[keep], N[keep]
    cov = coverage(mesh_world, P, vs.coverage_radius, vs.coverage_samples)
    return Cloud(P, N, n_views, n_raw, cov, poses)
