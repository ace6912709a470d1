"""Robot URDFs: SAPIEN and Pinocchio agree, facts are honoured, IK works."""

from __future__ import annotations

import math

import numpy as np
import pytest

sapien = pytest.importorskip("sapien")
pin = pytest.importorskip("pinocchio")

from pacman_lab.robots import dlr_hit, lwr, vito  # noqa: E402
from pacman_lab.robots.kinematics import assert_same_joint_order, build_kinematics, solve_ik  # noqa: E402
from pacman_lab.robots.urdf import Box, URDFBuilder, URDFError, box_inertia, robot_xml  # noqa: E402
from pacman_lab.sim.scene import load_urdf, make_scene, set_self_collisions  # noqa: E402

try:
    from pacman_lab.robots import softhand as _softhand
except ImportError:  # the SoftHand module is written by another helper
    _softhand = None


def _placeholder_hand(side: str, prefix: str, parent_link: str) -> str:
    """A box on the flange, standing in for a SoftHand when that module is absent."""
    b = URDFBuilder(prefix=prefix, external_links={parent_link})
    b.link("palm_link", mass=0.5, inertia=box_inertia(0.5, (0.07, 0.09, 0.1)), com=(0, 0, 0.05),
           collisions=[Box((0.07, 0.09, 0.1), xyz=(0, 0, 0.05))])
    b.fixed("mount_joint", parent_link, "palm_link", xyz=(0, 0, 0.005))
    return b.fragment()


def _robots() -> dict:
    r = {
        "lwr": lwr.lwr_urdf,
        "vito_placeholder_hands": lambda: vito.vito_urdf(hands=_placeholder_hand),
        "dlr_hit": dlr_hit.dlr_hit_urdf,
    }
    if _softhand is not None:
        r["vito"] = vito.vito_urdf
        r["softhand_right"] = lambda: _softhand.softhand_urdf("right")
        r["softhand_left"] = lambda: _softhand.softhand_urdf("left")
    return r


ROBOTS = _robots()


@pytest.fixture(scope="module")
def scene():
    return make_scene(ground_z=None)


def _rot_err(A, B) -> float:
    """Rotation angle between A and B (rad), well conditioned near zero (unlike acos of the trace)."""
    W = A.T @ B - B.T @ A  # = 2 sin(theta) [axis]_x
    return float(math.asin(min(1.0, np.linalg.norm([W[2, 1], W[0, 2], W[1, 0]]) / 2.0)))


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_sapien_and_pinocchio_agree_on_every_link(scene, name):
    xml = ROBOTS[name]()
    root = np.eye(4)
    root[:3, 3] = (0.3, -0.2, 0.1)  # a non-trivial root pose, given to both
    art = load_urdf(scene, xml, root_pose=root, name=name)
    kin = build_kinematics(xml, root_pose=root, name=name)
    assert_same_joint_order(kin, art)
    assert len(art.get_active_joints()) == kin.nq
    links = art.get_links()
    assert sorted(l.name for l in links) == sorted(kin.link_names)
    # SAPIEN's limits are Pinocchio's limits
    lim = np.array([j.get_limits()[0] for j in art.get_active_joints()])
    assert np.allclose(lim[:, 0], kin.lower, atol=1e-6) and np.allclose(lim[:, 1], kin.upper, atol=1e-6)
    rng = np.random.default_rng(0)
    worst_p = worst_r = 0.0
    for _ in range(8):
        q = kin.random_configuration(rng, coupled=False)
        art.set_qpos(q.astype(np.float32))
        q32 = art.get_qpos().astype(float)  # what SAPIEN holds (float32)
        assert np.allclose(q32, q, atol=1e-6)
        poses = kin.link_poses(q32)
        for l in links:
            T = l.entity_pose.to_transformation_matrix()
            worst_p = max(worst_p, float(np.abs(T[:3, 3] - poses[l.name][:3, 3]).max()))
            worst_r = max(worst_r, _rot_err(T[:3, :3], poses[l.name][:3, :3]))
    assert worst_p < 1e-6, f"{name}: worst link position disagreement {worst_p:.2e} m"
    assert worst_r < 1e-5, f"{name}: worst link rotation disagreement {worst_r:.2e} rad"


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_sapien_and_pinocchio_agree_on_gravity_torques(name):
    """Masses, centres of mass and joint axes seen by both: gravity compensation g(q) matches."""
    xml = ROBOTS[name]()
    scene = make_scene(ground_z=None)  # gravity (0, 0, -9.81), Pinocchio's default
    art = load_urdf(scene, xml, name=name)
    kin = build_kinematics(xml, name=name)
    rng = np.random.default_rng(7)
    for _ in range(3):
        q = kin.random_configuration(rng, coupled=False)
        art.set_qpos(q.astype(np.float32))
        q32 = art.get_qpos().astype(float)
        g_sapien = art.compute_passive_force(gravity=True, coriolis_and_centrifugal=False)
        g_pin = pin.computeGeneralizedGravity(kin.model, kin.data, q32)
        scale = max(np.abs(g_pin).max(), 1e-3)
        assert np.abs(g_sapien - g_pin).max() <= 1e-5 * scale, (name, np.abs(g_sapien - g_pin).max(), scale)


def test_lwr_facts():
    kin = build_kinematics(lwr.lwr_urdf())
    assert kin.joint_names == [f"arm_{i}_joint" for i in range(7)]
    T = kin.frame_pose(np.zeros(7), "arm_7_link")
    # shoulder 0.3105, elbow +0.40, wrist +0.39, flange +0.078
    assert np.allclose(T[:3, 3], [0, 0, 0.3105 + 0.40 + 0.39 + 0.078], atol=1e-12)
    assert kin.frame_pose(np.zeros(7), "arm_2_link")[2, 3] == pytest.approx(0.3105)
    deg = np.degrees(kin.upper)
    assert np.allclose(deg, [170, 120, 170, 120, 170, 120, 170])
    assert np.allclose(kin.lower, -kin.upper)
    assert np.allclose(kin.model.effortLimit, [176, 176, 100, 100, 100, 38, 38])
    assert np.allclose(np.degrees(kin.model.velocityLimit), [110, 110, 128, 128, 204, 184, 184])
    # moving links 1-5 2.35, 6 1.1, 7 0.25 kg; the fixed base (2.0 kg) sits on Pinocchio's universe
    assert pin.computeTotalMass(kin.model) == pytest.approx(5 * 2.35 + 1.1 + 0.25)
    assert kin.model.frames[kin.frame_id("arm_base_link")].inertia.mass == pytest.approx(2.0)
    # axes z, -y, z, +y, z, -y, z: a +0.1 rad step of A2 moves the flange towards -x
    q = np.zeros(7)
    q[1] = 0.1
    assert kin.frame_pose(q, "arm_7_link")[0, 3] < -0.05
    q = np.zeros(7)
    q[3] = 0.1  # elbow-to-flange 0.468 m: dx = 0.468 sin(0.1)
    assert kin.frame_pose(q, "arm_7_link")[0, 3] == pytest.approx(0.468 * math.sin(0.1), abs=1e-3)


def test_vito_arm_bases_and_hands():
    kin = build_kinematics(vito.vito_urdf(hands=_placeholder_hand))
    q = np.zeros(kin.nq)
    for side, (xyz, rpy) in vito.ARM_BASES.items():
        T = kin.frame_pose(q, f"{side}_arm_base_link")
        assert np.allclose(T[:3, 3], xyz, atol=1e-12)
        assert np.allclose(T[:3, :3], pin.rpy.rpyToMatrix(*rpy), atol=1e-12)
        # the arm's axis points outwards: the left flange is at -y, the right at +y
        y = kin.frame_pose(q, vito.flange_link(side))[1, 3]
        assert (y < -0.5) if side == "left" else (y > 0.5)
    assert len(kin.joint_names) == 14


@pytest.mark.skipif(_softhand is None, reason="SoftHand module not written yet")
def test_vito_with_softhands_has_no_initial_penetration():
    scene, robot, table = vito.make_vito_scene()
    assert robot.get_links()[0].name == "vito_anchor"
    kin = build_kinematics(vito.vito_urdf())
    assert_same_joint_order(kin, robot)
    scene.step()
    pen = [(c.bodies[0].entity.name, c.bodies[1].entity.name) for c in scene.get_contacts()
           if any(p.separation < -1e-4 for p in c.points)]
    assert pen == []
    names = {l.name for l in robot.get_links()}

    def self_pairs():
        return [c for c in scene.get_contacts() if c.bodies[0].entity.name in names and c.bodies[1].entity.name in names]

    assert len(self_pairs()) > 0  # near-contacts between fingers exist (within the contact offset)
    set_self_collisions(robot, False)
    scene.step()
    assert self_pairs() == []


def test_dlr_hit_facts_and_coupling_map():
    kin = build_kinematics(dlr_hit.dlr_hit_urdf())
    assert kin.nq == 20 and len(kin.actuated_names) == 15
    assert sorted(kin.actuated_names) == sorted(dlr_hit.dlr_actuated_joint_names())
    q0 = np.zeros(20)
    for f in dlr_hit.DLR_FINGERS:
        T = kin.frame_pose(q0, f"dlr_{f}_base_link")
        assert np.allclose(T[:3, 3], dlr_hit.FINGER_BASES[f], atol=1e-12)
        assert np.abs(T[:3, :3] - np.array(dlr_hit.FINGER_ROTATIONS[f])).max() < 1e-4
        # axis 3 at y 0.055, axis 4 at y 0.080, tip (0, 0.025, -0.007) from axis 4, in the finger frame
        Tm = np.linalg.inv(T) @ kin.frame_pose(q0, f"dlr_{f}_middle_link")
        Td = np.linalg.inv(T) @ kin.frame_pose(q0, f"dlr_{f}_distal_link")
        Tt = np.linalg.inv(T) @ kin.frame_pose(q0, f"dlr_{f}_tip_link")
        assert np.allclose(Tm[:3, 3], [0, 0.055, 0], atol=1e-12)
        assert np.allclose(Td[:3, 3], [0, 0.080, 0], atol=1e-12)
        assert np.allclose(Tt[:3, 3], [0, 0.105, -0.007], atol=1e-12)
    # E maps actuated angles to all 20 with q_dist = q_mid exactly
    rng = np.random.default_rng(1)
    qa = rng.uniform(0, 1, 15)
    q = kin.expand(qa)
    assert kin.coupling_residual(q) == 0.0
    assert np.array_equal(kin.reduce(q), qa)
    # the fingers curl towards +x (the palm normal, the thumb's side)
    qq = np.zeros(20)
    qq[kin.joint_index("dlr_index_prox_joint")] = 0.5
    assert kin.frame_pose(qq, "dlr_index_tip_link")[0, 3] > kin.frame_pose(q0, "dlr_index_tip_link")[0, 3] + 0.03


def test_dlr_hit_coupling_holds_in_sapien():
    """The mimic tendon keeps q_dist = q_mid while the fingers close under PD drives."""
    xml = dlr_hit.dlr_hit_urdf()
    scene = make_scene(ground_z=None)
    art = load_urdf(scene, xml, root_pose=(0, 0, 0.5))
    kin = build_kinematics(xml)
    for j, n in zip(art.get_active_joints(), kin.joint_names):
        if n.endswith("dist_joint"):
            j.set_drive_property(0.0, 0.0)  # driven only through the coupling
        else:
            j.set_drive_property(20.0, 0.5)
            finger = n.split("_")[1]
            closing = finger not in ("thumb", "middle")  # these two stay open: no finger contact
            j.set_drive_target((0.8 if "mid" in n else 0.3) if closing and "abd" not in n else 0.0)
    res = []
    for _ in range(600):
        scene.step()
        q = art.get_qpos()
        assert np.isfinite(q).all()
        res.append(kin.coupling_residual(q))
    q = art.get_qpos()
    assert q[kin.joint_index("dlr_index_mid_joint")] == pytest.approx(0.8, abs=0.01)
    assert q[kin.joint_index("dlr_index_dist_joint")] == pytest.approx(0.8, abs=0.01)
    assert res[-1] < 1e-3, res[-1]
    assert max(res) < 0.05, max(res)  # transient while closing at full speed


def test_renumbered_model_matches_pinocchio_parser():
    """Renumbering into SAPIEN's order keeps kinematics and dynamics (gravity torques)."""
    for xml in (dlr_hit.dlr_hit_urdf(), vito.vito_urdf(hands=_placeholder_hand)):
        kin = build_kinematics(xml)
        from pacman_lab.robots.kinematics import _kinematic_xml

        ref = pin.buildModelFromXML(_kinematic_xml(xml)[0])
        rd = ref.createData()
        perm = [ref.getJointId(n) - 1 for n in kin.joint_names]  # our index -> ref index
        rng = np.random.default_rng(2)
        for _ in range(3):
            q = kin.random_configuration(rng, coupled=False)
            qr = np.zeros(ref.nq)
            qr[perm] = q
            g_ours = pin.computeGeneralizedGravity(kin.model, kin.data, q)
            g_ref = pin.computeGeneralizedGravity(ref, rd, qr)
            assert np.allclose(g_ours, g_ref[perm], atol=1e-10)
            pin.framesForwardKinematics(ref, rd, qr)
            for n in kin.link_names:
                assert np.allclose(kin.frame_pose(q, n), rd.oMf[ref.getFrameId(n)].homogeneous, atol=1e-12)


def test_jacobian_matches_finite_differences():
    kin = build_kinematics(lwr.lwr_urdf(), root_pose=pin.SE3(pin.rpy.rpyToMatrix(0.3, -0.2, 1.0), np.array([0.1, 0.2, 0.3])).homogeneous)
    q = np.random.default_rng(3).uniform(-1, 1, 7)
    J = kin.jacobian(q, "arm_7_link", "world")
    h = 1e-6
    for i in range(7):
        dq = np.zeros(7)
        dq[i] = h
        T1, T0 = kin.frame_pose(q + dq, "arm_7_link"), kin.frame_pose(q - dq, "arm_7_link")
        v = (T1[:3, 3] - T0[:3, 3]) / (2 * h)
        W = (T1[:3, :3] - T0[:3, :3]) / (2 * h) @ kin.frame_pose(q, "arm_7_link")[:3, :3].T
        w = np.array([W[2, 1], W[0, 2], W[1, 0]])
        assert np.allclose(J[:3, i], v, atol=1e-6) and np.allclose(J[3:, i], w, atol=1e-6)


def test_ik_round_trip_lwr():
    kin = build_kinematics(lwr.lwr_urdf())
    rng = np.random.default_rng(4)
    ok, worst = 0, 0.0
    for _ in range(30):
        qt = kin.random_configuration(rng) * 0.8  # stay clear of the limits
        T = kin.frame_pose(qt, "arm_7_link")
        q0 = np.clip(qt + rng.normal(0, 0.4, 7), kin.lower, kin.upper)
        q, success, err = solve_ik(kin, "arm_7_link", T, q0)
        if success:
            ok += 1
            worst = max(worst, err)
            assert np.all(q >= kin.lower) and np.all(q <= kin.upper)
            Tq = kin.frame_pose(q, "arm_7_link")
            assert np.allclose(Tq[:3, 3], T[:3, 3], atol=1e-5)
            assert _rot_err(Tq[:3, :3], T[:3, :3]) <= 1e-4
    assert ok >= 28, ok
    assert worst < 1e-4


def test_ik_unreachable_reports_failure():
    kin = build_kinematics(lwr.lwr_urdf())
    T = np.eye(4)
    T[:3, 3] = (2.0, 0.0, 0.5)  # beyond the 1.18 m reach
    r = solve_ik(kin, "arm_7_link", T, np.zeros(7), max_iters=100)
    assert not r.success and r.position_error > 0.5


def test_ik_round_trip_vito_left_arm_only():
    kin = build_kinematics(vito.vito_urdf(hands=_placeholder_hand))
    left = vito.arm_joint_names("left")
    rng = np.random.default_rng(5)
    q_start = np.zeros(kin.nq)
    right = [kin.joint_index(n) for n in vito.arm_joint_names("right")]
    q_start[right] = rng.uniform(-0.5, 0.5, 7)
    ok = 0
    for _ in range(10):
        qt = q_start.copy()
        for n in left:
            i = kin.joint_index(n)
            qt[i] = rng.uniform(kin.lower[i], kin.upper[i]) * 0.7
        T = kin.frame_pose(qt, "left_hand_palm_link")
        q, success, err = vito.solve_arm_ik(kin, "left", T, q_start, restarts=3)
        ok += success
        assert np.array_equal(q[right], q_start[right])  # the other arm did not move
        if success:
            Tq = kin.frame_pose(q, "left_hand_palm_link")
            assert np.allclose(Tq[:3, 3], T[:3, 3], atol=1e-5)
            assert _rot_err(Tq[:3, :3], T[:3, :3]) <= 1e-4
    assert ok >= 9, ok


def test_ik_dlr_fingertip_respects_coupling():
    kin = build_kinematics(dlr_hit.dlr_hit_urdf())
    rng = np.random.default_rng(6)
    fingers = [n for n in kin.joint_names if "_index_" in n]
    for _ in range(5):
        qt = kin.random_configuration(rng, coupled=True)
        T = kin.frame_pose(qt, "dlr_index_tip_link")
        r = solve_ik(kin, "dlr_index_tip_link", T, np.zeros(20), joints=fingers, position_only=True)
        assert r.success and r.position_error < 1e-5
        assert kin.coupling_residual(r.q) < 1e-12


def test_dangling_joint_error_is_exact(scene):
    xml = lwr.lwr_urdf().replace('<child link="arm_4_link"/>', '<child link="arm_4_lnk"/>')
    msg = "URDF lwr.urdf: joint 'arm_3_joint' names missing child link 'arm_4_lnk'"
    with pytest.raises(URDFError) as e:
        load_urdf(scene, xml, name="lwr.urdf")
    assert str(e.value) == msg
    with pytest.raises(URDFError) as e:
        build_kinematics(xml, name="lwr.urdf")
    assert str(e.value) == msg
    xml2 = lwr.lwr_urdf().replace('<parent link="arm_base_link"/>', '<parent link="arm_bse_link"/>')
    with pytest.raises(URDFError, match=r"^URDF <URDF string>: joint 'arm_0_joint' names missing parent link 'arm_bse_link'$"):
        load_urdf(scene, xml2)


def test_tree_errors_name_the_problem():
    b = URDFBuilder()
    b.link("a", mass=1.0, inertia=(1, 1, 1))
    b.link("b", mass=1.0, inertia=(1, 1, 1))
    with pytest.raises(URDFError, match=r"^URDF robot 't': expected exactly one root link, found 2: \['a', 'b'\]$"):
        robot_xml("t", b.fragment())
    b.link("a", mass=1.0, inertia=(1, 1, 1))
    with pytest.raises(URDFError, match=r"^URDF robot 't': duplicate link name 'a'$"):
        robot_xml("t", b.fragment())


@pytest.mark.parametrize("module,writer,fname", [
    (lwr, "write_lwr_urdf", "lwr.urdf"),
    (dlr_hit, "write_dlr_hit_urdf", "dlr_hit.urdf"),
    (vito, "write_vito_urdf", "vito.urdf"),
])
def test_written_assets_are_deterministic_and_load(tmp_path, module, writer, fname):
    p1 = getattr(module, writer)(tmp_path / "a" / fname)
    p2 = getattr(module, writer)(tmp_path / "b" / fname)
    assert p1.read_bytes() == p2.read_bytes()
    from pacman_lab.core.paths import ASSETS

    committed = ASSETS / "urdf" / fname
    assert committed.is_file() and committed.read_bytes() == p1.read_bytes(), (
        f"{committed} is stale: run pacman_lab.robots.write_all_urdfs()"
    )
    scene = make_scene(ground_z=None)
    art = load_urdf(scene, committed)
    assert len(art.get_active_joints()) == build_kinematics(committed).nq


def test_capsules_become_pinocchio_geometry():
    from pacman_lab.robots.urdf import capsules_to_cylinders

    xml = dlr_hit.dlr_hit_urdf()
    kin = build_kinematics(xml)
    gm = pin.buildGeomFromUrdfString(kin.model, capsules_to_cylinders(xml), pin.COLLISION)
    # palm box + 15 finger capsules as cylinder + 2 spheres each
    assert gm.ngeoms == 1 + 15 * 3
    # the sphere caps sit at the capsule's ends, on the finger's y axis
    q = np.zeros(kin.nq)
    gd = pin.GeometryData(gm)
    pin.updateGeometryPlacements(kin.model, kin.data, gm, gd, q)
    T = kin.frame_pose(q, "dlr_index_proximal_link")
    ends = [np.linalg.inv(T) @ np.append(gd.oMg[i].translation, 1.0) for i, g in enumerate(gm.geometryObjects)
            if g.parentFrame == kin.frame_id("dlr_index_proximal_link") and "Sphere" in type(g.geometry).__name__]
    ys = sorted(round(float(e[1]), 9) for e in ends)
    assert np.allclose(ys, [0.002 + 0.01, 0.002 + 0.051 - 0.01], atol=1e-9)
