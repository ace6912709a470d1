"""Headless SAPIEN scene factory and URDF loading.

Only the PhysX CPU system is created: there is no render device on the target machines, so
``sapien.Scene()`` (which adds a render system) fails, and so does loading a URDF with
``<visual>`` elements (the loader builds render materials). :func:`load_urdf` therefore strips
visuals from a parsed copy of the URDF and hands the string to a loader subclass (no temporary
file); relative mesh paths resolve against the original file's directory.

PhysX settings that matter (all set by :func:`make_scene` before the system is created, because
SAPIEN reads them from global defaults at construction time):

* ``timestep`` (``dt``): fixed step; every chapter uses 1/500 s unless stated.
* ``enable_tgs`` (temporal Gauss-Seidel solver) and the per-body solver iterations
  (``solver_position_iterations``, ``solver_velocity_iterations``): stiffness and accuracy of
  contacts and joint limits. Body defaults apply to bodies created *after* the call, so the
  values (and the shape/material defaults) are re-applied by :func:`load_urdf`/:func:`add_box`
  from the scene's stored settings; code that builds bodies with
  ``scene.create_actor_builder()`` itself should call :func:`apply_scene_defaults` first when
  several scenes with different settings coexist in one process.
* ``cpu_workers=0`` (simulate on the calling thread) and ``enable_enhanced_determinism``:
  with the same build order and inputs, two runs give bit-identical trajectories.
* ``contact_offset`` / ``rest_offset``: the distance at which contacts are generated; contact
  queries (``scene.get_contacts()``) list pairs within the offset, with zero impulse.
* ``sleep_threshold``: bodies below this kinetic energy sleep; kept small so slow closures
  do not freeze.

PhysX itself has no random state; ``seed`` feeds ``scene.pacman_rng``, a numpy generator for
callers that randomise initial conditions, so a scene and everything drawn from it is
reproducible from the seed.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

import numpy as np

from pacman_lab.robots.urdf import (
    URDFError,
    parse_urdf_xml,
    sort_joints_by_name,
    strip_visuals,
    validate_urdf_tree,
)

if TYPE_CHECKING:  # pragma: no cover
    import sapien

__all__ = [
    "SceneSettings",
    "make_scene",
    "apply_scene_defaults",
    "load_urdf",
    "read_urdf",
    "to_pose",
    "add_box",
    "add_table",
    "set_self_collisions",
    "srdf_disable_collisions",
    "URDFError",
]


@dataclass(frozen=True)
class SceneSettings:
    """The physics settings of a scene made by :func:`make_scene` (stored as ``scene.pacman_settings``)."""

    dt: float
    gravity: tuple[float, float, float]
    ground_z: float | None
    solver_position_iterations: int
    solver_velocity_iterations: int
    sleep_threshold: float
    contact_offset: float
    rest_offset: float
    static_friction: float
    dynamic_friction: float
    restitution: float
    enable_tgs: bool
    enable_enhanced_determinism: bool
    seed: int | None


def make_scene(
    dt: float = 1.0 / 500.0,
    gravity: Sequence[float] = (0.0, 0.0, -9.81),
    ground_z: float | None = 0.0,
    solver_position_iterations: int = 20,
    solver_velocity_iterations: int = 2,
    seed: int | None = None,
    *,
    sleep_threshold: float = 1e-5,
    contact_offset: float = 0.005,
    rest_offset: float = 0.0,
    static_friction: float = 1.0,
    dynamic_friction: float = 1.0,
    restitution: float = 0.0,
    enable_tgs: bool = True,
    enable_enhanced_determinism: bool = True,
) -> "sapien.Scene":
    """Create a headless PhysX-CPU scene with a fixed step ``dt`` (s), ``gravity`` (m/s^2) and an
    optional ground plane at height ``ground_z`` (m; ``None``: no ground).

    Returns a ``sapien.Scene`` with two extra attributes: ``pacman_settings``
    (:class:`SceneSettings`) and ``pacman_rng`` (``np.random.Generator`` from ``seed``).
    The same arguments and the same sequence of calls afterwards give bit-identical states.
    """
    import sapien

    if not dt > 0:
        raise ValueError(f"make_scene: dt must be positive, got {dt}")
    g = np.asarray(gravity, dtype=np.float32).reshape(3)
    sapien.physx.set_scene_config(
        gravity=g,
        bounce_threshold=2.0,
        enable_pcm=True,
        enable_tgs=bool(enable_tgs),
        enable_ccd=False,
        enable_enhanced_determinism=bool(enable_enhanced_determinism),
        enable_friction_every_iteration=True,
        cpu_workers=0,
    )
    sapien.physx.set_body_config(
        solver_position_iterations=int(solver_position_iterations),
        solver_velocity_iterations=int(solver_velocity_iterations),
        sleep_threshold=float(sleep_threshold),
    )
    sapien.physx.set_shape_config(contact_offset=float(contact_offset), rest_offset=float(rest_offset))
    sapien.physx.set_default_material(float(static_friction), float(dynamic_friction), float(restitution))

    scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
    scene.set_timestep(float(dt))
    if ground_z is not None:
        scene.add_ground(float(ground_z), render=False)
    scene.pacman_settings = SceneSettings(
        dt=float(dt),
        gravity=tuple(float(x) for x in g),
        ground_z=None if ground_z is None else float(ground_z),
        solver_position_iterations=int(solver_position_iterations),
        solver_velocity_iterations=int(solver_velocity_iterations),
        sleep_threshold=float(sleep_threshold),
        contact_offset=float(contact_offset),
        rest_offset=float(rest_offset),
        static_friction=float(static_friction),
        dynamic_friction=float(dynamic_friction),
        restitution=float(restitution),
        enable_tgs=bool(enable_tgs),
        enable_enhanced_determinism=bool(enable_enhanced_determinism),
        seed=seed,
    )
    scene.pacman_rng = np.random.default_rng(seed)
    return scene


def apply_scene_defaults(scene) -> None:
    """Re-apply this scene's body, shape and material defaults globally before building bodies
    in it (SAPIEN keeps them as process-wide defaults; another ``make_scene`` call may have
    changed them since)."""
    import sapien

    s = getattr(scene, "pacman_settings", None)
    if s is not None:
        sapien.physx.set_body_config(
            solver_position_iterations=s.solver_position_iterations,
            solver_velocity_iterations=s.solver_velocity_iterations,
            sleep_threshold=s.sleep_threshold,
        )
        sapien.physx.set_shape_config(contact_offset=s.contact_offset, rest_offset=s.rest_offset)
        sapien.physx.set_default_material(s.static_friction, s.dynamic_friction, s.restitution)


def to_pose(pose) -> "sapien.Pose":
    """``None`` (identity), ``sapien.Pose``, a 4x4 matrix, an ``xyz`` triple, or
    ``(xyz, quat_wxyz)`` -> ``sapien.Pose``."""
    import sapien

    if pose is None:
        return sapien.Pose()
    if isinstance(pose, sapien.Pose):
        return pose
    if isinstance(pose, (tuple, list)) and len(pose) == 2 and np.size(pose[0]) == 3 and np.size(pose[1]) == 4:
        return sapien.Pose(np.asarray(pose[0], float), np.asarray(pose[1], float))
    a = np.asarray(pose, dtype=float)
    if a.shape == (4, 4):
        return sapien.Pose(a)
    if a.shape == (3,):
        return sapien.Pose(a)
    raise ValueError(f"cannot interpret {pose!r} as a pose (sapien.Pose, 4x4, xyz or (xyz, quat_wxyz))")


def _is_xml_text(urdf) -> bool:
    return isinstance(urdf, str) and urdf.lstrip().startswith("<")


def read_urdf(urdf: str | Path, name: str | None = None, base_dir: str | Path | None = None) -> tuple[str, str, Path]:
    """Return ``(xml_text, source_name, base_dir)`` for a URDF path or XML string.

    Relative mesh paths resolve against the file's directory, or ``base_dir`` (default: the
    current directory) for a string. Raises :class:`URDFError` ``"URDF file not found: {path}"``.
    """
    if _is_xml_text(urdf):
        return str(urdf), name or "<URDF string>", Path(base_dir) if base_dir is not None else Path.cwd()
    path = Path(urdf)
    if not path.is_file():
        raise URDFError(f"URDF file not found: {path}")
    return path.read_text(), name or str(path), path.resolve().parent


def _make_loader_class():
    from sapien.wrapper.urdf_loader import URDFLoader

    class HeadlessURDFLoader(URDFLoader):
        """A URDF loader that parses a string (already visual-free) relative to ``base_dir``."""

        def parse_string(self, urdf_string: str, base_dir: Path, srdf_string: str | None = None):
            self.package_dir = None
            self.urdf_dir = str(base_dir)
            self.ignore_pairs = self.parse_srdf(srdf_string) if srdf_string else []
            return self._parse_urdf(urdf_string)

    return HeadlessURDFLoader


def load_urdf(
    scene: "sapien.Scene",
    urdf: str | Path,
    fix_root_link: bool = True,
    root_pose=None,
    *,
    name: str | None = None,
    base_dir: str | Path | None = None,
    srdf: str | Path | None = None,
    static_friction: float | None = None,
    dynamic_friction: float | None = None,
    restitution: float | None = None,
    mimic_stiffness: float = 1e5,
    mimic_damping: float = 100.0,
) -> "sapien.physx.PhysxArticulation":
    """Load a URDF (path or XML string) as one articulation in a headless scene.

    ``<visual>`` elements are removed before SAPIEN sees the text. ``root_pose`` accepts what
    :func:`to_pose` accepts. Errors (all :class:`URDFError`, message naming the file or
    ``name``): missing file, malformed XML, dangling joint (``"URDF {source}: joint 'J' names
    missing child link 'L'"``), duplicate names, several roots, a URDF that is not a single
    articulation, and a link whose declared collision shapes failed to build (SAPIEN drops
    cooking failures silently).

    Joint order: ``<joint>`` elements are sorted by name before loading (so the order does not
    depend on how a URDF writer listed them); PhysX then numbers links breadth-first.
    ``pacman_lab.robots.urdf.canonical_joint_order`` predicts the resulting
    ``get_active_joints()`` order and ``pacman_lab.robots.kinematics.build_kinematics`` numbers
    its Pinocchio joints the same way.

    Mimic joints (``q_j = m q_master + b``) become PhysX fixed tendons on
    (grandparent, parent, child) with coefficients (0, -m, 1), as SAPIEN does, but with
    ``mimic_damping`` (N m s/rad): SAPIEN's undamped 1e5 N m/rad tendon sends the 20 g DLR-HIT
    phalanges to NaN within 25 steps at dt 1/500. Mimic joints stay active joints (no drive
    stiffness should be put on them).
    """
    import sapien

    text, source, base_dir = read_urdf(urdf, name, base_dir)
    root = parse_urdf_xml(text, source=source)
    validate_urdf_tree(root, source=source)
    strip_visuals(root)
    sort_joints_by_name(root)  # siblings by joint name: see canonical_joint_order
    declared = {l.get("name"): len(l.findall("collision")) for l in root.findall("link")}
    _check_collision_meshes(root, base_dir, source)
    stripped = ET.tostring(root, encoding="unicode")

    srdf_text = None
    if srdf is not None:
        srdf_text = Path(srdf).read_text() if not _is_xml_text(srdf) else str(srdf)
    elif not _is_xml_text(urdf):
        cand = Path(urdf).with_suffix(".srdf")
        if cand.is_file():
            srdf_text = cand.read_text()

    apply_scene_defaults(scene)
    loader = _make_loader_class()()
    loader.set_scene(scene)
    loader.fix_root_link = bool(fix_root_link)
    if static_friction is not None or dynamic_friction is not None or restitution is not None:
        s = getattr(scene, "pacman_settings", None)
        sf = static_friction if static_friction is not None else (s.static_friction if s else 1.0)
        df = dynamic_friction if dynamic_friction is not None else (s.dynamic_friction if s else sf)
        rs = restitution if restitution is not None else (s.restitution if s else 0.0)
        loader.set_material(sf, df, rs)
    try:
        art_builders, actor_builders, _cams = loader.parse_string(stripped, base_dir, srdf_text)
    except URDFError:
        raise
    except Exception as e:  # the loader raises bare Exceptions/AssertionErrors
        raise URDFError(f"URDF {source}: SAPIEN could not parse it: {type(e).__name__}: {e}") from e
    if len(art_builders) != 1 or actor_builders:
        raise URDFError(
            f"URDF {source}: expected one articulation, got {len(art_builders)} articulations "
            f"and {len(actor_builders)} free bodies"
        )
    builder = art_builders[0]
    builder.initial_pose = to_pose(root_pose)
    art = builder.build(build_mimic_joints=False)
    _build_mimic_tendons(art, builder.mimic_joint_records, mimic_stiffness, mimic_damping, source)
    art.set_name(root.get("name") or "robot")
    for link in art.get_links():
        want = declared.get(link.get_name(), 0)
        if want and len(link.get_collision_shapes()) == 0:
            raise URDFError(
                f"URDF {source}: link '{link.get_name()}' declares {want} collision shapes but none was built"
            )
    return art


def _check_collision_meshes(root: ET.Element, base_dir: Path, source: str) -> None:
    """SAPIEN would pass a missing mesh on to the cooker and fail obscurely: name it here."""
    for link in root.findall("link"):
        for mesh in link.findall("collision/geometry/mesh"):
            fn = mesh.get("filename", "")
            if fn.startswith("package://"):
                continue  # resolved by SAPIEN's own search up the directory tree
            p = Path(fn) if Path(fn).is_absolute() else Path(base_dir) / fn
            if not p.is_file():
                raise URDFError(f"URDF {source}: link '{link.get('name')}' collision mesh not found: {p}")


def _build_mimic_tendons(art, records, stiffness: float, damping: float, source: str) -> None:
    for rec in records:
        joint = art.find_joint_by_name(rec.joint)
        master = art.find_joint_by_name(rec.mimic)
        m, off = float(rec.multiplier), float(rec.offset)
        if joint.parent_link == master.child_link:  # the joint follows its parent joint
            if joint.parent_link.parent is None:
                raise URDFError(f"URDF {source}: mimic joint '{rec.joint}' needs a grandparent link for its tendon")
            chain = [joint.parent_link.parent, joint.parent_link, joint.child_link]
        elif joint.parent_link == master.parent_link:  # two sibling joints
            chain = [joint.parent_link, master.child_link, joint.child_link]
        else:
            raise URDFError(
                f"URDF {source}: mimic joint '{rec.joint}' must be the child or a sibling of '{rec.mimic}'"
            )
        if m == 0:
            raise URDFError(f"URDF {source}: mimic joint '{rec.joint}' has multiplier 0")
        art.create_fixed_tendon(chain, [0.0, -m, 1.0], [0.0, -1.0 / m, 1.0], rest_length=off,
                                stiffness=float(stiffness), damping=float(damping))


_NEXT_COLLISION_ID = [1]


def set_self_collisions(articulation, enabled: bool) -> None:
    """Switch collisions between the links of one articulation on or off (off: the ignore bit 31
    in group 2 and a fresh id in group 3 for all its shapes, see
    ``PhysxCollisionShape.set_collision_groups``; contacts with other bodies are unchanged).
    Pairs disabled by an SRDF stay disabled."""
    if enabled:
        for link in articulation.get_links():
            for sh in link.get_collision_shapes():
                g = list(sh.get_collision_groups())
                g[2] &= ~(1 << 31)
                sh.set_collision_groups(g)
        return
    cid = _NEXT_COLLISION_ID[0] & 0xFFFF
    _NEXT_COLLISION_ID[0] += 1
    for link in articulation.get_links():
        for sh in link.get_collision_shapes():
            g = list(sh.get_collision_groups())
            g[2] |= 1 << 31
            g[3] = (g[3] & ~0xFFFF) | cid
            sh.set_collision_groups(g)


def srdf_disable_collisions(pairs) -> str:
    """SRDF text disabling collisions between the given (link, link) pairs (for ``load_urdf``).

    SAPIEN honours only ``reason="Default"`` entries."""
    body = "".join(f'  <disable_collisions link1="{a}" link2="{b}" reason="Default"/>\n' for a, b in pairs)
    return f'<?xml version="1.0"?>\n<robot name="srdf">\n{body}</robot>\n'


def add_box(
    scene: "sapien.Scene",
    half_size: Sequence[float],
    pose=None,
    *,
    static: bool = True,
    mass: float | None = None,
    name: str = "box",
    static_friction: float | None = None,
    dynamic_friction: float | None = None,
    restitution: float = 0.0,
) -> "sapien.Entity":
    """Add a box (``half_size`` in m) as a static or dynamic body; a dynamic box gets ``mass``
    (kg) with the solid-box inertia."""
    import sapien

    apply_scene_defaults(scene)
    b = scene.create_actor_builder()
    mat = None
    if static_friction is not None:
        mat = sapien.physx.PhysxMaterial(
            static_friction, dynamic_friction if dynamic_friction is not None else static_friction, restitution
        )
    b.add_box_collision(half_size=list(map(float, half_size)), material=mat)
    if not static and mass is not None:
        from pacman_lab.robots.urdf import box_inertia

        full = [2 * float(h) for h in half_size]
        b.set_mass_and_inertia(float(mass), sapien.Pose(), list(box_inertia(mass, full)))
    b.set_initial_pose(to_pose(pose))
    ent = b.build_static(name=name) if static else b.build(name=name)
    return ent


def add_table(
    scene: "sapien.Scene",
    size: Sequence[float] = (0.725, 1.05),
    top_z: float = 0.0,
    center_xy: Sequence[float] = (0.0, 0.0),
    thickness: float = 0.04,
    name: str = "table",
    **material,
) -> "sapien.Entity":
    """Static table top of ``size`` (x, y; m) whose upper face is at ``top_z`` (m)."""
    hx, hy = float(size[0]) / 2, float(size[1]) / 2
    return add_box(
        scene,
        (hx, hy, thickness / 2),
        (float(center_xy[0]), float(center_xy[1]), float(top_z) - thickness / 2),
        static=True,
        name=name,
        **material,
    )
