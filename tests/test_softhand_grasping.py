"""A.1 chapter: indices, sampling, contact queries, the grasp trial and the chapter pipeline."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pacman_lab.softhand_grasping import Params, Results, run
from pacman_lab.softhand_grasping.indices import closure_index, cq_index, net_force
from pacman_lab.softhand_grasping.physics import PhysicsParams
from pacman_lab.softhand_grasping.sampling import mesh_point_poses, neighbourhood, spherical_poses


# ----------------------------------------------------------------------------- indices
def test_cq_index_eq3():
    assert cq_index(10, 80) == pytest.approx(12.5)
    assert cq_index(0, 8) == 0.0
    with pytest.raises(ValueError, match="c_b .* must be positive, got 0"):
        cq_index(0, 0)
    with pytest.raises(ValueError, match=r"g_b must lie in \[0, c_b=8\], got 9"):
        cq_index(9, 8)


def test_closure_index_eq4():
    assert closure_index([0.5, 1.0], [1.0, 2.0]) == pytest.approx(50.0)
    assert closure_index([np.pi / 2] * 14, [np.pi / 2] * 14) == pytest.approx(100.0)
    with pytest.raises(ValueError, match="equal-length"):
        closure_index([1.0], [1.0, 2.0])
    with pytest.raises(ValueError, match="must be positive"):
        closure_index([1.0], [0.0])


def test_net_force_eq5():
    # two opposing 5 N squeezes on a 3 N object: sqrt(25 + 25 - 9)
    f = [np.array([5.0, 0, 0]), np.array([-5.0, 0, 0])]
    assert net_force(f, [0, 0, -3.0]) == pytest.approx(np.sqrt(41.0))
    assert net_force(f, 3.0) == pytest.approx(np.sqrt(41.0))
    # contact forces weaker than the weight (the rest carried elsewhere): reported as 0
    assert net_force([np.array([0, 0, 1.0])], 3.0) == 0.0
    assert net_force([], 0.0) == 0.0


# ----------------------------------------------------------------------------- sampling
def test_mesh_point_poses_follow_the_paper():
    p, n = np.array([0.1, 0.0, 0.05]), np.array([1.0, 0.0, 0.0])
    poses = mesh_point_poses(p, n, n_rot=8, offset=0.005)
    assert len(poses) == 8
    for T in poses:
        R = T[:3, :3]
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        np.testing.assert_allclose(T[:3, 2], -n)  # palm faces the object
        np.testing.assert_allclose(T[:3, 3], p + 0.005 * n)  # 5 mm out along the normal
    xs = np.array([T[:3, 0] for T in poses])
    ang = np.degrees(np.arccos(np.clip(xs @ xs[0], -1, 1)))
    np.testing.assert_allclose(sorted(ang)[:3], [0.0, 45.0, 45.0], atol=1e-9)


def test_spherical_poses_point_at_the_centre():
    out = spherical_poses(np.zeros(3), [0.1], [0.0, np.pi / 2], [0.0], n_rot=2)
    assert len(out) == 4
    for lab, T in out:
        assert np.linalg.norm(T[:3, 3]) == pytest.approx(0.1)
        np.testing.assert_allclose(T[:3, 2], -T[:3, 3] / 0.1, atol=1e-12)


def test_neighbourhood_is_10_of_the_40_nearest():
    rng = np.random.default_rng(0)
    pts = rng.uniform(-1, 1, (500, 3))
    idx = neighbourhood(pts, 7, np.random.default_rng(1), k=40, choose=10)
    d = np.linalg.norm(pts - pts[7], axis=1)
    nearest40 = set(np.argsort(d)[1:41])
    assert len(idx) == 10 and len(set(idx)) == 10 and 7 not in idx and set(idx) <= nearest40
    np.testing.assert_array_equal(idx, neighbourhood(pts, 7, np.random.default_rng(1)))
    with pytest.raises(IndexError, match="index 600 outside 0..499"):
        neighbourhood(pts, 600, rng)


# ----------------------------------------------------------------------------- contacts
def test_contact_forces_box_on_ground():
    from pacman_lab.sim.contacts import body_speed, contacts_between, forces_by_link, total_force
    from pacman_lab.sim.scene import add_box, make_scene

    sc = make_scene(dt=0.005, seed=0)
    box = add_box(sc, (0.05, 0.05, 0.05), (0, 0, 0.05), static=False, mass=2.0, name="cube")
    for _ in range(100):
        sc.step()
    pts = contacts_between(sc, "cube", "ground")
    assert pts and all(p.a == "cube" and p.b == "ground" for p in pts)
    np.testing.assert_allclose(total_force(pts), [0, 0, 2.0 * 9.81], atol=0.05)
    assert all(p.normal[2] > 0.99 for p in pts)  # from the ground into the cube
    # the reversed selection gives the reaction on the ground
    np.testing.assert_allclose(total_force(contacts_between(sc, "ground", "cube")), [0, 0, -2.0 * 9.81], atol=0.05)
    assert set(forces_by_link(pts)) == {"cube"}
    assert body_speed(box) < 1e-3


# ----------------------------------------------------------------------------- trial
@pytest.fixture(scope="module")
def cylinder():
    from pacman_lab.objects import procedural_object
    from pacman_lab.softhand_grasping.trial import ObjectModel

    return ObjectModel.from_object(procedural_object("cylinder"))  # r 35 mm, h 120 mm, 0.4 kg


def _side_pose(z=0.04, gap=0.005, r=0.035):
    """Palm facing the cylinder's side at height z, fingers up (rotation 0 of the sampler)."""
    return mesh_point_poses([r, 0.0, z], [1.0, 0.0, 0.0], n_rot=8, offset=gap)[0]


def test_palm_on_cylinder_grasps_and_is_deterministic(cylinder):
    from pacman_lab.softhand_grasping.trial import simulate_grasp

    ph = PhysicsParams()
    a = simulate_grasp(cylinder, _side_pose(), ph)
    assert a.status == "stable", a
    assert a.object_speed < ph.speed_tol and len(a.touching) >= 2
    assert 0 < a.closure_index < 100
    assert a.net_force >= 0 and a.net_force_fingers >= 0
    b = simulate_grasp(cylinder, _side_pose(), ph)
    assert a.q_final == b.q_final and a.object_pose_final == b.object_pose_final


def test_palm_10cm_away_does_not_grasp(cylinder):
    from pacman_lab.softhand_grasping.trial import simulate_grasp

    out = simulate_grasp(cylinder, _side_pose(gap=0.105), PhysicsParams())
    assert not out.stable and out.status == "out_of_reach"
    assert out.object_speed > 1.0  # it fell when the support went away


def test_start_interpenetration_is_detected(cylinder):
    from pacman_lab.softhand_grasping.trial import simulate_grasp

    inside = _side_pose(gap=-0.02)  # palm surface 2 cm inside the cylinder
    out = simulate_grasp(cylinder, inside, PhysicsParams())
    assert out.status == "interpenetration" and out.penetration > 0.005
    assert out.sim_time < 0.01  # skipped after the first step
    ok = simulate_grasp(cylinder, _side_pose(gap=0.02), PhysicsParams())
    assert ok.status != "interpenetration" and ok.penetration <= PhysicsParams().penetration_tol


# ----------------------------------------------------------------------------- chapter
def _tiny() -> Params:
    return Params(objects=("cylinder",), n_points=2, n_rot=2, max_clouds=1, neighbours_choose=1,
                  sph_radii=(0.09,), sph_n_az=2, sph_n_el=1, sph_n_rot=1, sph_objects=("cylinder",),
                  sens_object="cylinder", sens_friction=(1.0,), sens_eta=(3.0,), sens_postures=1, seed=3,
                  physics=PhysicsParams(phase1=2.0, phase2=0.5, ramp=1.0), workers=1)


def test_chapter_pipeline_traceable_and_resumable(tmp_path, monkeypatch):
    params = _tiny()
    res = run(params, out=tmp_path, progress=False)
    d = json.loads(json.dumps(res.to_dict()))  # JSON-serialisable
    t1 = d["table1"]["cylinder"]
    recs = res.records
    # every metric is traceable to trial records
    st = [r for r in recs if r["inputs"]["stage"] in ("points", "cloud") and r.get("outcome") == "stable"]
    assert t1["successful_postures"] == len(st) == len(res.trace("cylinder", "successful_postures"))
    assert t1["successful_points"] == len({r["inputs"]["point"] for r in st})
    assert t1["trials"] == len([r for r in recs if r["inputs"]["stage"] in ("points", "cloud")])
    if st:
        ci = [r["metrics"]["closure_index"] for r in st]
        assert d["table2"]["cylinder"]["closure_index"] == [min(ci), max(ci)]
    assert sum(v for k, v in d["spherical"]["cylinder"].items() if k != "trials") == d["spherical"]["cylinder"]["trials"]
    checks = res.checks("fast")
    assert all(checks.values()), checks
    assert set(res.tables()) and res.discussion()
    # resume: drop the last record of a cache (an interrupted batch) and rerun
    cache = tmp_path / "a1_main.jsonl"
    lines = cache.read_text().splitlines()
    cache.write_text("\n".join(lines[:-1]) + "\n")
    monkeypatch.setenv("PACMAN_LAB_REUSE", "0")  # past the whole-chapter cache, down to the trial cache
    res2 = run(params, out=tmp_path, progress=False)
    assert [r["key"] for r in res2.records] == [r["key"] for r in recs]
    assert res2.table1() == res.table1()
    assert len(cache.read_text().splitlines()) == len(lines)


def test_params_paper_and_fast():
    from pacman_lab.core.paper_values import A1

    p, f = Params.paper(), Params.fast()
    pr = A1["protocol"]
    assert p.n_points * p.n_rot == pr["first_stage_trials"].value == 400
    assert (p.neighbours_k, p.neighbours_choose, p.palm_offset) == (
        pr["neighbours_considered"].value, pr["neighbours_chosen"].value, pr["palm_offset"].value)
    assert p.physics.phase1 == pr["phase1_duration"].value and p.physics.phase2 == pr["phase2_duration"].value
    assert set(p.objects) == set(A1["objects"])
    # fast: the same knobs, smaller counts and horizons
    assert f.n_points * f.n_rot < 400 and f.physics.duration < p.physics.duration
    assert type(f) is type(p) and f.seed == p.seed


# ----------------------------------------------------------------------------- fidelity knobs
def test_finger_conditioning_knobs():
    """The fidelity-study knobs touch only the finger links/joints, and only when set."""
    from pacman_lab.softhand_grasping.trial import _build

    def masses(physics):
        _scene, art, *_ = _build(None, np.eye(4), physics, with_table=False)
        return {l.get_name(): l.get_mass() for l in art.get_links()}, art

    base, _ = masses(PhysicsParams())
    heavy, art = masses(PhysicsParams(finger_mass_scale=4.0, finger_inertia_floor=1e-6, joint_armature=1e-6))
    for name, m in base.items():
        want = m if name.endswith(("root_link", "mount_link", "palm_link")) else 4.0 * m
        assert heavy[name] == pytest.approx(want, rel=1e-5), name
    assert all(np.min(l.get_inertia()) >= 1e-6 * (1 - 1e-5) for l in art.get_links()
               if not l.get_name().endswith(("root_link", "mount_link", "palm_link")))
    assert all(j.get_armature()[0] == pytest.approx(1e-6) for j in art.get_active_joints())
    with pytest.raises(ValueError, match=r"^PhysicsParams.finger_mass_scale = 0.0: must be a number in \(0.0, inf\)$"):
        PhysicsParams(finger_mass_scale=0.0)


def test_fidelity_summary_reads_the_benchmark(monkeypatch, tmp_path):
    from pacman_lab.core import paths
    from pacman_lab.softhand_grasping import fidelity_summary

    monkeypatch.setattr(paths, "REPO_ROOT", tmp_path)
    assert fidelity_summary() is None
    ref, chosen, former = "reference: a", "chosen: b", "former: c"
    rows = {ref: {"stable": 14, "postures": 24, "sim_to_cpu": 2.5, "agreement": {ref: 1.0}},
            chosen: {"stable": 15, "postures": 24, "sim_to_cpu": 12.5, "agreement": {ref: 0.875}},
            former: {"stable": 5, "postures": 24, "sim_to_cpu": 3.9, "agreement": {ref: 0.5}}}
    f = tmp_path / "benchmarks" / "results" / "softhand_fidelity.json"
    f.parent.mkdir(parents=True)
    f.write_text(json.dumps({"settings": list(rows), "references": [ref], "objects": {"cup": {"rows": rows}}}))
    s = fidelity_summary()
    assert ("cup: 15/24 stable at our setting (12.5x real time per core), 14/24 at 1/1000 s and 30 iterations "
            "(outcome agreement 88 %), 5/24 with the former twin-joint setting (3.9x)") in s


def test_physics_params_reject_bad_model_names():
    with pytest.raises(ValueError, match=r"^PhysicsParams.sr_joints = 'triple': must be one of 'single', 'twin'$"):
        PhysicsParams(sr_joints="triple")
    with pytest.raises(ValueError, match=r"^PhysicsParams.speed_window = -1: must be a number in \[0.0, inf\)$"):
        PhysicsParams(speed_window=-1)


def test_object_speed_is_measured_from_displacement(cylinder):
    """The stability test's speed is the centre of mass's displacement over ``speed_window``;
    ``speed_window = 0`` falls back to the solver's body velocity (kept for the handoff
    chapter), which TGS biases by its position correction on a pressed object."""
    from pacman_lab.softhand_grasping.trial import simulate_grasp

    ph = PhysicsParams(phase1=2.0, phase2=0.5, ramp=1.0)
    a = simulate_grasp(cylinder, _side_pose(), ph)
    b = simulate_grasp(cylinder, _side_pose(), ph.with_(speed_window=0.0))
    assert a.object_pose_final == b.object_pose_final  # the measurement does not touch the physics
    assert b.object_speed == b.object_speed_physx == a.object_speed_physx
    assert a.status == "stable" and a.object_speed < ph.speed_tol
    fell = simulate_grasp(cylinder, _side_pose(gap=0.105), ph)
    # free fall over the last 0.1 s of phase 2, from rest 0.5 s earlier: ~4.4 m/s
    assert fell.object_speed > 3.0


def test_hand_for_q_picks_the_model_by_joint_count():
    from pacman_lab.softhand_grasping.trial import hand_for_q

    assert hand_for_q(np.zeros(19)).sr_joints == "single" and hand_for_q(np.zeros(33)).sr_joints == "twin"
    with pytest.raises(ValueError, match=r"hand_for_q: no SoftHand model has 20 joints \(33 twin, 19 single\)"):
        hand_for_q(np.zeros(20))
