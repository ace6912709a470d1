"""The DLR-HIT-II-like hand in SAPIEN (pacman_lab.sim.dexterous): compliant guarded motion,
per-link contact forces, the lift-and-hold trial, determinism, parameter ranges."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

from pacman_lab.sim.dexterous import (HAND_JOINTS, DexterousSim, HandPhysics, floating_hand_urdf, grasp_trial,
                                      lwr_hand_urdf, surface_patch_parts)

FAST = HandPhysics(hold_time=1.0)


@pytest.fixture(scope="module")
def demo():
    """The power-tube training grasp, authored once (also checks that it holds)."""
    from pacman_lab.oneshot_grasping.demos import DEMO_SPECS, author_demo

    spec = next(s for s in DEMO_SPECS if s.name == "power_tube")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return author_demo(spec, FAST)


def test_hand_physics_ranges():
    with pytest.raises(ValueError, match=r"HandPhysics\.dt = 0: must be a number in \[0\.0001, 0\.01\]"):
        HandPhysics(dt=0)
    with pytest.raises(ValueError, match=r"HandPhysics\.friction = -1\.0"):
        HandPhysics(friction=-1.0)


def test_joint_order_by_name():
    sim = DexterousSim(None, None, FAST)
    q = np.linspace(0.0, 0.5, 20)
    sim.teleport(hand=q)
    np.testing.assert_allclose(sim.hand_q(), q, atol=1e-6)
    assert len(HAND_JOINTS) == 20 and HAND_JOINTS[0] == "dlr_thumb_abd_joint"


def test_guarded_move_stops_on_the_table_and_reports_link_forces():
    """Fingers down, the wrist driven 10 cm into the table: the guarded motion stops at contact,
    short of the target, and the touching links carry the contact force."""
    W = np.eye(4)
    W[:3, :3] = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], float).T  # hand y (fingers) = world -z
    W[:3, 3] = (0.0, 0.0, 0.30)
    sim = DexterousSim(None, None, FAST, ref_wrist=W)
    sim.teleport(wrist=W, hand=np.zeros(20))
    target = W.copy()
    target[2, 3] = 0.12  # fingertips ~22 cm below the wrist: 10 cm into the table
    r = sim.move(wrist=target, duration=1.5, stop_on_contact=True)
    assert r["stopped"]
    assert sim.wrist_pose()[2, 3] > 0.2, "the wrist went on after the contact"
    touching = {k: v for k, v in r["forces"].items() if v > FAST.contact_stop_force}
    assert touching and all(("distal" in k or "middle" in k) for k in touching), touching
    assert set(sim.link_contact_forces()) == set(sim.hand_links)


def test_lwr_mount_and_ik():
    sim = DexterousSim(None, None, FAST, mount="lwr")
    assert sum(n.startswith("arm_") for n in sim.joints) == 7
    T = np.eye(4)
    T[:3, :3] = np.array([[0, 0, -1], [0, 1, 0], [1, 0, 0]], float)
    T[:3, 3] = (0.0, 0.0, 0.35)
    assert sim.arm_ik(T).success
    far = T.copy()
    far[:3, 3] = (1.5, 0.0, 0.35)  # beyond the arm's ~0.8 m reach
    assert not sim.arm_ik(far).success
    assert "arm_7_link" in lwr_hand_urdf() and "float_5_rz" in floating_hand_urdf()


def test_trial_holds_the_demonstration_and_drops_a_bad_grasp(demo):
    from pacman_lab.oneshot_grasping.execution import _load, collision_parts

    obj = _load(demo.object)
    parts = collision_parts(obj)
    good = grasp_trial(obj, demo.object_pose, demo.wrist, demo.q, demo.pregrasp_wrist, demo.pregrasp_q,
                       demo.approach[1:], FAST, parts=parts)
    assert good["success"] and good["outcome"] == "held" and good["rise"] > 0.05
    bad_w = demo.wrist.copy()
    bad_w[2, 3] += 0.15  # the same grasp 15 cm above the object: it closes on air
    bad_pre = demo.pregrasp_wrist.copy()
    bad_pre[2, 3] += 0.15
    bad = grasp_trial(obj, demo.object_pose, bad_w, demo.q, bad_pre, demo.pregrasp_q, None, FAST, parts=parts)
    assert not bad["success"] and bad["outcome"] == "dropped" and abs(bad["rise"]) < 0.01


def test_same_seed_same_trial(demo):
    from pacman_lab.oneshot_grasping.execution import _load, collision_parts

    obj = _load(demo.object)
    parts = collision_parts(obj)
    runs = [grasp_trial(obj, demo.object_pose, demo.wrist, demo.q, demo.pregrasp_wrist, demo.pregrasp_q,
                        demo.approach[1:], FAST, parts=parts, seed=3) for _ in range(2)]
    assert runs[0] == runs[1]


def test_surface_patch_parts_follow_the_scan():
    """Patch hulls lie on the scan (p95 distance < 4 mm) and leave a bowl's cavity mostly empty."""
    import trimesh

    from pacman_lab.oneshot_grasping.execution import _load

    obj = _load("matte_without_handle")
    parts = surface_patch_parts(obj.mesh)
    assert 50 <= len(parts) <= 96
    U = trimesh.util.concatenate(parts)
    S = obj.mesh.sample(300, seed=0) if "seed" in trimesh.sample.sample_surface.__code__.co_varnames else obj.mesh.sample(300)
    d = trimesh.proximity.closest_point(U, S)[1]
    assert np.percentile(d, 95) < 0.004
    axis = np.array([[obj.com[0], obj.com[1], z] for z in np.linspace(0.03, 0.08, 6)])  # inside the beaker
    assert not any(p.contains(axis).any() for p in parts)
