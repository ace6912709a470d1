"""Pictures: server-less meshcat static HTML (messages, sharing the viewer script, SAPIEN mirroring,
animations), an offline headless-browser render when Chromium is installed, matplotlib helpers."""
from __future__ import annotations

import base64
import re
import os
import shutil
import subprocess

import numpy as np
import pytest
import trimesh
import umsgpack

from pacman_lab.geometry.poses import make_pose, axis_angle_to_matrix
from pacman_lab.viz import StaticScene, share_viewer_script, show_html, viewer_script
from pacman_lab.viz import plots

FETCH = re.compile(r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]+)"\)')


def messages(html: str) -> list[dict]:
    return [umsgpack.unpackb(base64.b64decode(m)) for m in FETCH.findall(html)]


def _demo_scene() -> StaticScene:
    s = StaticScene()
    box = trimesh.creation.box((0.1, 0.2, 0.3))
    s.add_mesh("objects/box", box.vertices, box.faces, color=(1.0, 0.0, 0.0))
    s.add_box("prims/box", (0.1, 0.05, 0.02), T=make_pose(p=[0, 0.2, 0]))
    s.add_sphere("prims/sphere", 0.03)
    s.add_cylinder("prims/cyl", 0.02, 0.1, axis="x")
    s.add_capsule("prims/caps", 0.02, 0.05)
    s.add_points("cloud", np.random.default_rng(0).random((50, 3)), size=0.004)
    s.add_frame("frames/world", length=0.1)
    s.set_property("objects/box", "opacity", 0.5)
    return s


def test_static_html_messages():
    s = _demo_scene()
    T = make_pose(axis_angle_to_matrix([0, 0, 1], 0.3), [0.1, 0.2, 0.3])
    s.set_transform("objects/box", T)
    s.set_transform("objects/box", T)  # the last transform per path is kept, like the server
    html = s.to_html()
    assert html.count("<script data-pacman-meshcat-viewer>") == 1
    assert viewer_script()[:2000] in html and len(viewer_script()) > 500_000
    msgs = messages(html)
    kinds = [m["type"] for m in msgs]
    assert kinds.count("set_object") == 7 and kinds.count("set_transform") == 2 and kinds.count("set_property") == 1
    by_path = {(m["type"], m["path"]): m for m in msgs}
    mesh = by_path[("set_object", "/meshcat/objects/box")]["object"]
    pos = mesh["geometries"][0]["data"]["attributes"]["position"]
    assert pos["itemSize"] == 3 and len(pos["array"].data) == 8 * 3 * 4  # 8 float32 corners
    assert mesh["materials"][0]["color"] == 0xFF0000
    tr = by_path[("set_transform", "/meshcat/objects/box")]["matrix"]
    assert np.allclose(np.array(tr).reshape(4, 4).T, T, atol=1e-7)  # column-major, as three.js
    assert by_path[("set_property", "/meshcat/objects/box")]["value"] == 0.5
    assert _demo_scene().to_html() == _demo_scene().to_html()  # deterministic uuids: same bytes
    with pytest.raises(ValueError, match=r"^set_transform 'x': need a finite 4x4 matrix, got shape \(3, 3\)$"):
        s.set_transform("x", np.eye(3))


def test_share_viewer_script_and_show_html():
    html = _demo_scene().to_html()
    shared = share_viewer_script(html, "../_static/meshcat.js")
    assert '<script data-pacman-meshcat-viewer src="../_static/meshcat.js"></script>' in shared
    assert len(html) - len(shared) > 500_000 and len(shared) < 60_000
    assert messages(shared) == messages(html)
    assert share_viewer_script(shared, "other.js").count("other.js") == 1  # idempotent on shared pages
    with pytest.raises(ValueError, match=r"^share_viewer_script: no <script data-pacman-meshcat-viewer> in this page$"):
        share_viewer_script("<html></html>", "x.js")
    h = show_html(shared, height=300).data
    assert h.startswith('<div style="height: 300px;') and 'srcdoc="<!DOCTYPE html>' in h and "&quot;" in h


def test_sapien_mirror_and_animation():
    import sapien

    scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
    scene.set_timestep(1 / 250)
    scene.add_ground(0.0, render=False)
    b = scene.create_actor_builder()
    b.add_box_collision(half_size=[0.02, 0.03, 0.04])
    b.add_sphere_collision(sapien.Pose([0, 0, 0.06]), radius=0.02)
    b.add_capsule_collision(sapien.Pose([0.05, 0, 0]), radius=0.01, half_length=0.03)
    actor = b.build(name="prims")
    actor.set_pose(sapien.Pose([0, 0, 0.3]))
    ab = scene.create_articulation_builder()
    root = ab.create_link_builder()
    root.set_name("base")
    root.add_box_collision(half_size=[0.05, 0.05, 0.01])
    link = ab.create_link_builder(root)
    link.set_name("arm")
    link.add_capsule_collision(radius=0.01, half_length=0.05)
    link.set_joint_properties("revolute", [[-1.0, 1.0]], sapien.Pose([0, 0, 0.05]), sapien.Pose([-0.05, 0, 0]))
    art = ab.build(fix_root_link=True)
    s = StaticScene()
    nodes = s.add_sapien_shapes("sim/actor", actor) + s.add_sapien_shapes("sim/arm", art)
    assert nodes == ["sim/actor/00_prims", "sim/arm/00_base", "sim/arm/01_arm"]
    for _ in range(20):
        for _ in range(5):
            scene.step()
        fr = s.record_sapien_frame()
    z_end = actor.get_pose().p[2]
    assert np.isclose(fr["sim/actor/00_prims"][2, 3], z_end) and z_end < 0.3  # it fell
    s.animate(fps=25)
    msgs = messages(s.to_html())
    objs = {m["path"] for m in msgs if m["type"] == "set_object"}
    assert objs == {"/meshcat/sim/actor/00_prims/s00", "/meshcat/sim/actor/00_prims/s01",
                    "/meshcat/sim/actor/00_prims/s02", "/meshcat/sim/arm/00_base/s00", "/meshcat/sim/arm/01_arm/s00"}
    types = {m["path"]: m["object"]["geometries"][0]["type"] for m in msgs if m["type"] == "set_object"}
    assert types["/meshcat/sim/actor/00_prims/s00"] == "BoxGeometry"
    assert types["/meshcat/sim/actor/00_prims/s01"] == "SphereGeometry"
    assert types["/meshcat/sim/actor/00_prims/s02"] == "BufferGeometry"  # capsule as a mesh
    anim = [m for m in msgs if m["type"] == "set_animation"][0]
    clips = {a["path"]: a["clip"] for a in anim["animations"]}
    clip = clips["/meshcat/sim/actor/00_prims"]
    assert clip["fps"] == 25
    track = {t["name"]: t for t in clip["tracks"]}[".position"]
    assert len(track["keys"]) == 20 and np.isclose(track["keys"][-1]["value"][2], z_end)
    with pytest.raises(ValueError, match=r"^animate: no frames"):
        StaticScene().animate()
    with pytest.raises(TypeError, match=r"^add_sapien_shapes: need a sapien.Entity or PhysxArticulation, got int$"):
        s.add_sapien_shapes("x", 3)


def _browser():
    for name in ("chromium-headless-shell", "chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(name)
        if p:
            return p
    return None


def _no_browser(why: str):
    """Skip where a user's machine lacks what the test needs; fail in CI, which installs Chromium
    and sets PACMAN_LAB_REQUIRE_BROWSER=1 (.ci/run)."""
    if os.environ.get("PACMAN_LAB_REQUIRE_BROWSER") == "1":
        pytest.fail(why)
    pytest.skip(why)


def test_headless_browser_renders_offline(tmp_path):
    if _browser() is None:
        _no_browser("no headless Chromium installed (apt-get install chromium)")
    s = StaticScene()
    box = trimesh.creation.box((0.4, 0.4, 0.4))
    s.add_mesh("box", box.vertices, box.faces, color=(0.9, 0.1, 0.1))
    s.set_camera([1.2, -1.2, 0.9])
    page = s.save(tmp_path / "scene.html")
    png = tmp_path / "shot.png"
    cmd = [_browser(), "--headless", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader",
           "--enable-unsafe-swiftshader", "--window-size=320,240", "--virtual-time-budget=1500",
           f"--screenshot={png}", page.as_uri()]
    try:
        subprocess.run(cmd, check=False, capture_output=True, timeout=30)
    except subprocess.TimeoutExpired:
        _no_browser("the browser took longer than 30 s (a loaded machine)")
    if not png.exists():
        _no_browser("the browser produced no screenshot (no WebGL here)")
    import matplotlib.image as mpimg

    img = mpimg.imread(png)[..., :3]
    red = (img[..., 0] > 0.5) & (img[..., 1] < 0.35) & (img[..., 2] < 0.35)
    assert red.mean() > 0.01, "the red box is not in the picture"


def test_plots():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    box = trimesh.creation.box((0.1, 0.1, 0.1))
    poses = np.stack([make_pose(axis_angle_to_matrix([0, 1, 0], a), [0.1 * np.cos(a), 0, 0.1 * np.sin(a)])
                      for a in np.linspace(0, np.pi, 7)])
    f1 = plots.pose_scatter(box, poses, values=np.linspace(0, 1, 7), title="poses", value_label="success")
    ax = f1.axes[0]
    assert len(ax.collections) == 4  # mesh, x axes, z axes, points
    assert np.allclose(ax.collections[3].get_offsets()[:, 0], poses[:, 0, 3])
    t = np.linspace(0, 1, 50)
    f2 = plots.time_series(t, {"q1": np.sin(t), "q2": np.cos(t)}, bounds={"q1": (-0.5, 0.5)}, ylabel="rad")
    assert len(f2.axes[0].lines) == 4
    f3 = plots.bar_comparison(["cup", "pot"], [50.0, 90.0], [52.5, None], ylabel="%")
    assert len(f3.axes[0].patches) == 4
    assert np.isnan(f3.axes[0].patches[3].get_height())
    plt.close("all")


def test_animation_html_needs_no_network():
    """matplotlib's player links Font Awesome from a CDN; ours has no external link and text buttons."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation

    fig, ax = plt.subplots()
    anim = animation.FuncAnimation(fig, lambda j: ax.plot([0, j]), frames=3)
    raw = anim.to_jshtml()
    plt.close(fig)
    assert "font-awesome" in raw  # what the test guards against
    html = plots.offline_jshtml(raw)
    assert "https://" not in html and 'class="fa' not in html
    assert 'onclick="anim' in html and "\u25b6" in html  # the player and its play button stay
