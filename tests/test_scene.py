"""Headless SAPIEN scene factory and URDF loading."""

from __future__ import annotations

import numpy as np
import pytest

sapien = pytest.importorskip("sapien")

from pacman_lab.robots.urdf import (  # noqa: E402
    Box,
    Cylinder,
    Sphere,
    URDFBuilder,
    URDFError,
    box_inertia,
    cylinder_inertia,
    robot_xml,
)
from pacman_lab.sim.scene import add_box, add_table, load_urdf, make_scene  # noqa: E402


def _pendulum_xml(with_visuals: bool = True, mesh_visual: str | None = None) -> str:
    b = URDFBuilder()
    vis = [Box((0.1, 0.1, 0.1))] if with_visuals else []
    b.link("base", mass=1.0, inertia=box_inertia(1.0, (0.1, 0.1, 0.1)), collisions=[Box((0.1, 0.1, 0.1))], visuals=vis)
    b.link("rod", mass=0.5, com=(0, 0, -0.15), inertia=cylinder_inertia(0.5, 0.02, 0.3),
           collisions=[Cylinder(0.02, 0.3, xyz=(0, 0, -0.15)), Sphere(0.04, xyz=(0, 0, -0.3))],
           visuals=[Sphere(0.04, xyz=(0, 0, -0.3))] if with_visuals else [])
    b.revolute("hinge", "base", "rod", xyz=(0, 0, -0.06), axis=(0, 1, 0), lower=-3.0, upper=3.0,
               effort=10.0, velocity=10.0)
    xml = robot_xml("pendulum", b.fragment())
    if mesh_visual:  # a visual naming a mesh that does not even exist: must be ignored
        xml = xml.replace(
            "</link>",
            f'<visual><geometry><mesh filename="{mesh_visual}"/></geometry>'
            '<material name="red"><color rgba="1 0 0 1"/></material></visual></link>',
            1,
        )
    return xml


def _trajectory(seed: int, steps: int = 300) -> np.ndarray:
    scene = make_scene(seed=seed)
    art = load_urdf(scene, _pendulum_xml(), root_pose=(0.0, 0.0, 1.0))
    art.set_qpos(np.array([1.0]))
    # a box released above the ground with a random (seeded) tilt: contact-rich
    rng = scene.pacman_rng
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    box = add_box(scene, (0.03, 0.04, 0.05), sapien.Pose([0.5, 0.0, 0.3], q), static=False, mass=0.2)
    rec = []
    for _ in range(steps):
        scene.step()
        p = box.pose
        rec.append(np.concatenate([art.get_qpos(), art.get_qvel(), p.p, p.q]))
    return np.array(rec)


def test_same_seed_same_trajectory_bitwise():
    a = _trajectory(3)
    b = _trajectory(3)
    assert np.array_equal(a, b)
    # and the run is not trivially static: the pendulum swings, the box falls and lands
    assert np.ptp(a[:, 0]) > 0.5
    assert a[0, 4] > 0.25 and a[-1, 4] < 0.06


def test_same_trajectory_in_a_fresh_process():
    """The batch runner uses worker processes: a trial must replay bit-identically there too."""
    import hashlib
    import subprocess
    import sys
    from pathlib import Path

    code = (
        "import sys, hashlib; sys.path.insert(0, %r); from test_scene import _trajectory; "
        "print(hashlib.sha256(_trajectory(3, 200).tobytes()).hexdigest())" % str(Path(__file__).parent)
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    assert out.stdout.strip().splitlines()[-1] == hashlib.sha256(_trajectory(3, 200).tobytes()).hexdigest()


def test_different_seed_changes_the_random_start():
    a = _trajectory(3, steps=5)
    b = _trajectory(4, steps=5)
    assert not np.array_equal(a[:, 5:], b[:, 5:])


def test_gravity_and_dt_are_applied():
    scene = make_scene(dt=1 / 250, gravity=(0, 0, -5.0), ground_z=None)
    assert scene.get_timestep() == pytest.approx(1 / 250)
    box = add_box(scene, (0.05, 0.05, 0.05), (0, 0, 1.0), static=False, mass=1.0)
    for _ in range(250):  # 1 s of free fall
        scene.step()
    # semi-implicit Euler: z(1 s) = 1 - g dt^2 n(n+1)/2
    n, dt = 250, 1 / 250
    assert box.pose.p[2] == pytest.approx(1.0 - 5.0 * dt * dt * n * (n + 1) / 2, abs=2e-3)


def test_ground_and_table_hold_a_box():
    scene = make_scene()
    add_table(scene, size=(0.725, 1.05), top_z=0.07, center_xy=(-1.25, 0.55))
    box = add_box(scene, (0.05, 0.05, 0.05), (-1.25, 0.55, 0.2), static=False, mass=0.5)
    for _ in range(500):
        scene.step()
    assert box.pose.p[2] == pytest.approx(0.07 + 0.05, abs=2e-3)


def test_visual_tagged_urdf_loads_without_renderer(tmp_path):
    xml = _pendulum_xml(with_visuals=True, mesh_visual="meshes/does_not_exist.dae")
    assert xml.count("<visual>") == 3
    path = tmp_path / "pendulum.urdf"
    path.write_text(xml)
    scene = make_scene()
    for src in (path, str(path), xml):
        art = load_urdf(scene, src)
        assert [j.name for j in art.get_active_joints()] == ["hinge"]
        # collision shapes were kept, no render component was made
        assert [len(l.get_collision_shapes()) for l in art.get_links()] == [1, 2]
        for l in art.get_links():
            assert all("Render" not in type(c).__name__ for c in l.entity.components)
    # the original file is untouched (no in-place stripping)
    assert path.read_text() == xml


def test_relative_collision_mesh_resolves_beside_the_file(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    (tmp_path / "meshes").mkdir()
    trimesh.creation.box((0.1, 0.2, 0.3)).export(tmp_path / "meshes" / "block.stl")
    b = URDFBuilder()
    b.link("base", mass=1.0, inertia=(0.01, 0.01, 0.01))
    b.link("block", mass=1.0, inertia=(0.01, 0.01, 0.01))
    b.revolute("j", "base", "block", axis=(0, 0, 1), lower=-1, upper=1, effort=1, velocity=1)
    xml = robot_xml("m", b.fragment()).replace(
        '<link name="block">',
        '<link name="block"><collision><geometry><mesh filename="meshes/block.stl"/></geometry></collision>'
        '<visual><geometry><mesh filename="meshes/block.stl"/></geometry></visual>',
    )
    (tmp_path / "m.urdf").write_text(xml)
    scene = make_scene()
    art = load_urdf(scene, tmp_path / "m.urdf")
    shapes = art.get_links()[1].get_collision_shapes()
    assert len(shapes) == 1
    v = shapes[0].get_vertices()
    assert np.allclose(np.ptp(v, axis=0), [0.1, 0.2, 0.3], atol=1e-6)
    # the same text as a string resolves through base_dir
    art2 = load_urdf(scene, xml, base_dir=tmp_path)
    assert len(art2.get_links()[1].get_collision_shapes()) == 1
    # a missing collision mesh is named
    (tmp_path / "meshes" / "block.stl").unlink()
    with pytest.raises(URDFError) as e:
        load_urdf(scene, tmp_path / "m.urdf")
    assert str(e.value) == (
        f"URDF {tmp_path / 'm.urdf'}: link 'block' collision mesh not found: {tmp_path / 'meshes' / 'block.stl'}"
    )


def test_bad_urdf_inputs_raise_clear_errors(tmp_path):
    scene = make_scene()
    missing = tmp_path / "nope.urdf"
    with pytest.raises(URDFError, match=r"^URDF file not found: .*nope\.urdf$"):
        load_urdf(scene, missing)
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(URDFError, match=r"^malformed URDF XML in .*bad\.urdf: mismatched tag"):
        load_urdf(scene, bad)
    dangling = _pendulum_xml().replace('<child link="rod"/>', '<child link="rood"/>')
    with pytest.raises(URDFError) as e:
        load_urdf(scene, dangling, name="pendulum.urdf")
    assert str(e.value) == "URDF pendulum.urdf: joint 'hinge' names missing child link 'rood'"


def test_root_pose_and_fixed_root():
    scene = make_scene()
    art = load_urdf(scene, _pendulum_xml(), root_pose=(0.1, 0.2, 0.9))
    for _ in range(50):
        scene.step()
    assert np.allclose(art.get_links()[0].entity_pose.p, [0.1, 0.2, 0.9], atol=1e-6)
