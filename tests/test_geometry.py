"""Geometry helpers: quaternions and SE(3), look-at frames, random rotations, point clouds."""
from __future__ import annotations

import numpy as np
import pytest
import trimesh

from pacman_lab.geometry import pointclouds as pc
from pacman_lab.geometry import poses as P


def test_quaternion_matrix_round_trip_and_product():
    rng = np.random.default_rng(0)
    qs = P.random_quaternion(rng, 200)
    for q in qs:
        R = P.quat_to_matrix(q)
        assert np.allclose(R @ R.T, np.eye(3), atol=1e-12) and abs(np.linalg.det(R) - 1) < 1e-12
        assert np.allclose(P.matrix_to_quat(R), q, atol=1e-10)
    a, b = qs[0], qs[1]
    assert np.allclose(P.quat_to_matrix(P.quat_multiply(a, b)), P.quat_to_matrix(a) @ P.quat_to_matrix(b))
    assert np.allclose(P.quat_to_matrix(P.quat_conjugate(a)), P.quat_to_matrix(a).T)
    # 180 deg turns (trace = -1), where naive formulas divide by zero
    for axis in np.eye(3):
        R = P.axis_angle_to_matrix(axis, np.pi)
        assert np.allclose(P.quat_to_matrix(P.matrix_to_quat(R)), R, atol=1e-12)
    with pytest.raises(ValueError, match=r"^quaternion \[0. 0. 0. 0.\] has zero or non-finite norm$"):
        P.quat_to_matrix([0, 0, 0, 0])


def test_se3_compose_invert_and_angle():
    rng = np.random.default_rng(1)
    A = P.make_pose(P.random_rotation(rng), rng.normal(size=3))
    B = P.make_pose(P.random_quaternion(rng), rng.normal(size=3))
    assert np.allclose(P.compose(A, P.invert(A)), np.eye(4), atol=1e-12)
    assert np.allclose(P.invert(P.compose(A, B)), P.compose(P.invert(B), P.invert(A)), atol=1e-12)
    x = rng.normal(size=(5, 3))
    assert np.allclose(P.transform_points(P.compose(A, B), x), P.transform_points(A, P.transform_points(B, x)))
    assert abs(P.rotation_angle(P.axis_angle_to_matrix([1, 2, 3], 0.7)) - 0.7) < 1e-12


def test_look_at_frames():
    T = P.look_at([1.0, 0.5, 0.8], [0, 0, 0.1])
    f = np.array([0, 0, 0.1]) - [1.0, 0.5, 0.8]
    assert np.allclose(T[:3, 2], f / np.linalg.norm(f))  # optical axis at the target
    assert T[:3, 1] @ [0, 0, 1] < 0  # image y points down
    assert abs(np.linalg.det(T[:3, :3]) - 1) < 1e-12
    Tx = P.look_at([0, 0, 0], [2, 0, 0], forward_axis="x")
    assert np.allclose(Tx[:3, :3], np.eye(3))
    with pytest.raises(ValueError, match="^look_at: viewing direction is parallel to the up vector$"):
        P.look_at([0, 0, 1], [0, 0, 0])


def test_random_rotations_are_uniform():
    R = P.random_rotation(np.random.default_rng(2), 4000)
    assert np.abs(R.mean(axis=0)).max() < 0.04  # E[R] = 0 for the Haar measure
    ang = np.array([P.rotation_angle(r) for r in R])
    # angle density (1 - cos t)/pi: P(t < pi/2) = (pi/2 - 1)/pi = 0.182
    assert abs((ang < np.pi / 2).mean() - 0.182) < 0.02


def test_sampling_normals_curvature():
    s = trimesh.creation.icosphere(subdivisions=4, radius=0.05)
    pts, nrm = pc.sample_surface(s, 4000, seed=0)
    assert np.allclose(np.linalg.norm(pts, axis=1), 0.05, atol=5e-4)
    n, curv = pc.estimate_normals(pts, radius=0.01, viewpoint=[0, 0, 0])
    radial = pts / np.linalg.norm(pts, axis=1, keepdims=True)
    assert np.median(np.einsum("ij,ij->i", n, -radial)) > 0.995  # oriented to the inside viewpoint
    n2, _ = pc.estimate_normals(pts, radius=0.01, reference_normals=nrm)
    assert (np.einsum("ij,ij->i", n2, radial) > 0.95).mean() > 0.98
    # a box: flat faces have ~0 surface variation, edges and corners much more
    b = trimesh.creation.box((0.1, 0.1, 0.1))
    bp, _ = pc.sample_surface(b, 6000, seed=1)
    _, bc = pc.estimate_normals(bp, radius=0.01)
    d_edge = 0.05 - np.sort(np.abs(bp), axis=1)[:, 1]  # distance to the nearest edge
    assert np.nanmedian(bc[d_edge > 0.015]) < 1e-3 and np.nanmedian(bc[d_edge < 0.002]) > 0.02
    assert 0 < np.nanmedian(curv) < 0.01
    lone, lc = pc.estimate_normals(np.array([[0, 0, 0.0], [1, 1, 1], [2, 2, 2], [3, 3, 3], [4, 4, 4.0]]), 0.1)
    assert np.isnan(lone).all() and np.isnan(lc).all()


def test_voxel_downsample():
    rng = np.random.default_rng(3)
    pts = rng.random((5000, 3)) * 0.1
    down, nn = pc.voxel_downsample(pts, 0.02, normals=np.tile([0, 0, 2.0], (5000, 1)))
    assert len(down) == 125 and np.allclose(nn, [0, 0, 1])
    keys = np.floor(down / 0.02)
    assert len(np.unique(keys, axis=0)) == 125


def test_depth_view_of_a_sphere():
    s = trimesh.creation.icosphere(subdivisions=5, radius=0.05)
    T = P.look_at([0.5, 0, 0.0], [0, 0, 0])
    v = pc.depth_view(s, T, width=64, height=48, fov_y_deg=30)
    c = v.depth[23:25, 31:33]
    assert np.allclose(c, 0.45, atol=5e-4)  # centre pixels see the nearest point
    assert np.allclose(np.linalg.norm(v.points_world, axis=1), 0.05, atol=2e-4)
    assert (v.points_world[:, 0] > 0).all()  # a partial cloud: only the near side is seen
    to_cam = T[:3, 3] - v.points_world
    assert (np.einsum("ij,ij->i", v.normals_world, to_cam) > 0).all()
    assert np.isnan(v.depth[0, 0])  # corners miss the sphere
    noisy = pc.depth_view(s, T, 64, 48, 30, noise_std=0.001, rng=np.random.default_rng(0))
    err = noisy.depth[~np.isnan(noisy.depth)] - v.depth[~np.isnan(v.depth)]
    assert 0.0007 < err.std() < 0.0013
    with pytest.raises(ValueError, match="^depth_view: noise_std > 0 needs an rng$"):
        pc.depth_view(s, T, 8, 6, noise_std=0.01)
