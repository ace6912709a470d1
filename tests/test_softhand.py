"""SoftHand URDF writer and synergy handle (A.1 eq. 1-2)."""

from __future__ import annotations

import numpy as np
import pytest

from pacman_lab.robots.softhand import (
    SoftHand,
    SynergyDrive,
    softhand_urdf,
    softhand_urdf_fragment,
    write_softhand_urdf,
)
from pacman_lab.robots.urdf import URDFBuilder, parse_urdf_xml, robot_xml, validate_urdf_tree


@pytest.mark.parametrize("side", ["right", "left"])
def test_urdf_structure(side):
    h = SoftHand(side)
    root = parse_urdf_xml(softhand_urdf(side))
    assert validate_urdf_tree(root) == f"{side}_hand_root_link"
    revolute = [j.get("name") for j in root.findall("joint") if j.get("type") == "revolute"]
    assert len(revolute) == 33 and sorted(revolute) == sorted(h.joint_names)
    assert len(h.primary_names) == 19 and h.flex_mask.sum() == 14
    # every link has a primitive collision and no visual
    for link in root.findall("link"):
        assert link.find("visual") is None
        for c in link.findall("collision"):
            assert c.find("geometry")[0].tag in ("box", "sphere", "cylinder")
    # each SR half has half the range: 0..45 deg
    for j in root.findall("joint"):
        if j.get("name").endswith(("_a_joint", "_b_joint")):
            assert float(j.find("limit").get("upper")) == pytest.approx(np.deg2rad(45))


def test_single_sr_urdf_structure():
    """``sr_joints="single"``: 19 revolute joints, each SR joint one joint of 0..90 deg."""
    h = SoftHand("right", sr_joints="single")
    root = parse_urdf_xml(softhand_urdf("right", sr_joints="single"))
    revolute = [j for j in root.findall("joint") if j.get("type") == "revolute"]
    assert len(revolute) == 19 == h.n_full and sorted(j.get("name") for j in revolute) == sorted(h.joint_names)
    for j in revolute:
        if not j.get("name").endswith("_abd_joint"):
            assert float(j.find("limit").get("upper")) == pytest.approx(np.deg2rad(90))
    assert h.twin_pairs == [] and h.twin_residual(np.zeros(19)) == 0.0 and not h.is_half.any()
    np.testing.assert_allclose(h.collapse(h.expand(np.arange(19.0))), np.arange(19.0))
    with pytest.raises(ValueError, match="sr_joints must be one of \\('twin', 'single'\\), got 'double'"):
        SoftHand("right", sr_joints="double")
    with pytest.raises(ValueError, match="collapse: expected 19 joint values"):
        h.collapse(np.zeros(33))


def test_single_sr_fingertips_follow_the_twin_chain():
    """The single-joint chain's distal links lie within 4 mm of the twin chain's for the same
    primary angles (second-order error r q^2 / 8 per joint), and coincide when open."""
    from pacman_lab.robots.softhand import FINGERS, single_sr_fingertip_offsets

    err = np.array([[single_sr_fingertip_offsets(scale)[f] for f in FINGERS] for scale in (0.0, 0.5, 1.0)])
    assert np.max(err[0]) < 1e-9 and 0.002 < np.max(err[-1]) < 0.004 + 0.0015  # thumb: 5.4 mm measured
    assert np.all(err[1] < err[2] + 1e-12)


def test_single_sr_fingertip_offsets_match_sapien_kinematics():
    """``single_sr_fingertip_offsets`` (Pinocchio) against the same fingertips read from SAPIEN's
    articulation: an independent forward kinematics of both hand models."""
    from pacman_lab.robots.softhand import _SR_HALF_GAP, _TIP_LEN, FINGERS, single_sr_fingertip_offsets
    from pacman_lab.sim.scene import load_urdf, make_scene

    scene = make_scene(ground_z=None)
    tips = {}
    for sr, tip_x in (("twin", _TIP_LEN), ("single", _TIP_LEN + _SR_HALF_GAP / 2)):
        h = SoftHand("right", prefix="h_", sr_joints=sr)
        art = load_urdf(scene, h.urdf(), name=f"hand_{sr}")
        qp = h.upper.copy()  # every flex joint at the end of its range, abductions at 0
        qp[~h.flex_mask] = 0.0
        by_name = dict(zip(h.joint_names, h.expand(qp)))
        art.set_qpos(np.array([by_name[j.get_name()] for j in art.get_active_joints()], np.float32))
        links = {l.get_name(): l.entity_pose.to_transformation_matrix() for l in art.get_links()}
        tips[sr] = {f: (links[f"h_{f}_distal_link"] @ np.r_[tip_x, 0.0, 0.0, 1.0])[:3] for f in FINGERS}
    sapien_err = [np.linalg.norm(tips["twin"][f] - tips["single"][f]) for f in FINGERS]
    offsets = single_sr_fingertip_offsets(1.0)
    np.testing.assert_allclose([offsets[f] for f in FINGERS], sapien_err, atol=2e-6)  # float32 poses


def test_write_is_deterministic(tmp_path):
    p = write_softhand_urdf("right")
    assert p.name == "softhand_right.urdf" and p.read_text() == softhand_urdf("right")
    assert softhand_urdf("left") != softhand_urdf("right")


def test_fragment_hangs_from_arm_7_link():
    b = URDFBuilder()
    b.link("arm_7_link", mass=0.25, inertia=(1e-3, 1e-3, 1e-3))
    xml = robot_xml("arm_and_hand", b.fragment(), softhand_urdf_fragment("left", "left_hand_", "arm_7_link"))
    root = parse_urdf_xml(xml)
    assert validate_urdf_tree(root) == "arm_7_link"
    mount = [j for j in root.findall("joint") if j.get("name") == "left_hand_mount_joint"][0]
    assert mount.find("parent").get("link") == "arm_7_link" and mount.get("type") == "fixed"


def test_bad_side():
    with pytest.raises(ValueError, match="side must be 'right' or 'left', got 'middle'"):
        SoftHand("middle")
    with pytest.raises(ValueError, match="got 'up'"):
        softhand_urdf("up")


def test_left_mirrors_right_pinocchio():
    """Same joint angles: every left link is the right one reflected in the palm's xz plane."""
    pin = pytest.importorskip("pinocchio")
    models = {s: pin.buildModelFromXML(softhand_urdf(s, prefix="h_")) for s in ("right", "left")}
    data = {s: m.createData() for s, m in models.items()}
    rng = np.random.default_rng(0)
    h = SoftHand("right", prefix="h_")
    M = np.diag([1.0, -1.0, 1.0])
    for _ in range(5):
        qc = rng.uniform(h.lower_full, h.upper_full)  # canonical order
        for s, m in models.items():
            q = np.zeros(m.nq)
            for name, v in zip(h.joint_names, qc):
                q[m.joints[m.getJointId(name)].idx_q] = v
            pin.framesForwardKinematics(m, data[s], q)
        mr, ml = models["right"], models["left"]
        for f in mr.frames:
            if f.type != pin.FrameType.BODY:
                continue
            pr = data["right"].oMf[mr.getFrameId(f.name)].translation
            pl = data["left"].oMf[ml.getFrameId(f.name)].translation
            np.testing.assert_allclose(pl, M @ pr, atol=1e-9)


def test_synergy_algebra():
    h = SoftHand()
    assert h.R.shape == (19,) and h.R_full.shape == (33,)
    eta = 1.0
    qs = h.steady_state(eta)
    # unclipped joints are at rest under eq. 2
    inside = (qs > h.lower + 1e-9) & (qs < h.upper - 1e-9)
    assert inside.sum() >= 15
    np.testing.assert_allclose(h.synergy_torques(eta, qs)[inside], 0.0, atol=1e-12)
    # the 33-joint form with per-half springs 2E has the same rest point
    np.testing.assert_allclose(h.synergy_torques(eta, h.expand(qs))[np.isin(h.primary_of, np.where(inside)[0])], 0.0,
                               atol=1e-12)
    assert h.synergy_value(qs) == pytest.approx(h.synergy_value(h.expand(qs)))
    assert h.synergy_value(qs) == pytest.approx(float(h.R @ qs))
    # a large torque clips at the mechanical limits: flex 90 deg, thumb abduction 90, others 30
    q_big = h.steady_state(100.0)
    np.testing.assert_allclose(q_big[h.flex_mask], np.pi / 2)
    assert h.closure_index(q_big) == pytest.approx(100.0)
    assert h.twin_residual(h.expand(qs)) == 0.0
    with pytest.raises(ValueError, match="19 or 33"):
        h.synergy_value(np.zeros(5))


def _free_closure(eta_max, side="right", T=2.5, dt=1 / 200, sr_joints="twin"):
    from pacman_lab.sim.scene import load_urdf, make_scene

    h = SoftHand(side, sr_joints=sr_joints)
    sc = make_scene(dt=dt, ground_z=None, solver_position_iterations=8, solver_velocity_iterations=1, seed=0)
    art = load_urdf(sc, softhand_urdf(side, sr_joints=sr_joints), fix_root_link=True)
    for link in art.get_links():
        for s in link.get_collision_shapes():
            s.set_collision_groups([1, 2, 0, 0])  # no self-collision
    drive = SynergyDrive(h, art, disable_gravity=True)
    names = [j.get_name() for j in art.get_active_joints()]
    assert names == h.joint_names  # "joint names in articulation order"
    traj = []
    for i in range(int(T / dt)):
        drive.apply(eta_max * min(i * dt / 1.5, 1.0))
        sc.step()
        traj.append(drive.q_full())
    return h, np.array(traj)


@pytest.mark.parametrize("eta,side,sr", [(1.0, "right", "twin"), (2.0, "left", "twin"), (1.0, "left", "single")])
def test_free_closure_reaches_steady_state(eta, side, sr):
    """q -> q* = E^-1 R^T eta clipped at the limits, within 2 %."""
    h, traj = _free_closure(eta, side, sr_joints=sr)
    q = h.collapse(traj[-1])
    qs = h.steady_state(eta)
    scale = np.maximum(np.abs(qs), 0.1)
    assert np.all(np.abs(q - qs) <= 0.02 * scale), np.abs(q - qs) / scale
    # twins equal at rest (identical torque and stiffness), and not wildly apart on the way
    assert h.twin_residual(traj[-1]) < 0.01  # rad; measured ~0.009 at 1 s after the ramp
    assert h.twin_residual(traj) < 0.15


def test_hold_abduction_opens_the_fingers_first():
    """``hold_abduction``: flexion follows ``apply``'s eta, abduction the held eta (ordered release)."""
    from pacman_lab.sim.scene import load_urdf, make_scene

    h = SoftHand("right")
    sc = make_scene(dt=1 / 200, ground_z=None, solver_position_iterations=8, solver_velocity_iterations=1, seed=0)
    art = load_urdf(sc, softhand_urdf("right"), fix_root_link=True)
    for link in art.get_links():
        for s in link.get_collision_shapes():
            s.set_collision_groups([1, 2, 0, 0])
    drive = SynergyDrive(h, art, disable_gravity=True)
    for _ in range(400):
        drive.apply(2.0)
        sc.step()
    closed = h.collapse(drive.q_full())
    drive.hold_abduction(2.0)
    for _ in range(400):
        drive.apply(0.0)
        sc.step()
    held = h.collapse(drive.q_full())
    abd = ~h.flex_mask
    assert np.max(np.abs(held[h.flex_mask])) < 0.1 * np.max(closed[h.flex_mask])  # uncurled
    np.testing.assert_allclose(held[abd], closed[abd], atol=0.02)  # still spread as when closed
    assert np.max(np.abs(closed[abd])) > 0.1  # (and spread it was)
    drive.hold_abduction(None)
    for _ in range(400):
        drive.apply(0.0)
        sc.step()
    assert np.max(np.abs(drive.q_full())) < 0.1 * np.max(np.abs(closed))  # all open
