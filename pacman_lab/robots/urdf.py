"""Small helpers to write and check URDF XML with primitive collision shapes.

Every robot of pacman-lab (LWR 4+, Vito, DLR-HIT-II, SoftHand) is written by Python code from
the numbers of the consortium's public descriptions (CentroEPiaggio/kuka-lwr, vito-robot,
pisa-iit-soft-hand; RobotsLab/Golem for the DLR-HIT II) rather than copied from the consortium's xacro files. The
helpers here keep that code short and the output deterministic (numbers are written with
``repr(float)``, i.e. the shortest string that round-trips, so the same inputs give the same
bytes).

Composition works with *fragments*: a fragment is a string of ``<link>``/``<joint>`` elements
without the ``<robot>`` wrapper (``URDFBuilder.fragment()``); :func:`robot_xml` wraps one or
more fragments into a full URDF and validates it with :func:`validate_urdf_tree`.

Example::

    b = URDFBuilder()
    b.link("base", mass=1.0, inertia=box_inertia(1.0, (0.1, 0.1, 0.1)),
           collisions=[Box((0.1, 0.1, 0.1))])
    b.link("arm", mass=0.5, inertia=cylinder_inertia(0.5, 0.02, 0.3),
           collisions=[Cylinder(0.02, 0.3, xyz=(0, 0, 0.15))])
    b.revolute("j1", "base", "arm", xyz=(0, 0, 0.05), axis=(0, 0, 1),
               lower=-1.0, upper=1.0, effort=10.0, velocity=2.0)
    xml = robot_xml("demo", b.fragment())
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

__all__ = [
    "URDFError",
    "Box",
    "Sphere",
    "Cylinder",
    "Capsule",
    "box_inertia",
    "cylinder_inertia",
    "sphere_inertia",
    "URDFBuilder",
    "robot_xml",
    "parse_urdf_xml",
    "validate_urdf_tree",
    "strip_visuals",
    "canonical_joint_order",
    "sort_joints_by_name",
    "capsules_to_cylinders",
    "write_if_changed",
    "num",
    "vec",
]


class URDFError(ValueError):
    """A URDF that cannot be used: missing file, malformed XML or an inconsistent tree.

    The message always names the input (file path or the name given for an XML string).
    """


# ----------------------------------------------------------------------------- formatting
def num(x: float) -> str:
    """Shortest round-tripping decimal string of ``x`` (deterministic; ``-0.0`` becomes ``0.0``)."""
    x = float(x)
    if not np.isfinite(x):
        raise URDFError(f"non-finite number {x!r} in URDF")
    if x == 0.0:
        x = 0.0
    return repr(x)


def vec(v: Iterable[float]) -> str:
    return " ".join(num(x) for x in v)


# ----------------------------------------------------------------------------- primitives
@dataclass(frozen=True)
class _Shape:
    xyz: Sequence[float] = (0.0, 0.0, 0.0)
    rpy: Sequence[float] = (0.0, 0.0, 0.0)

    def _origin(self) -> str:
        return f'<origin xyz="{vec(self.xyz)}" rpy="{vec(self.rpy)}"/>'


@dataclass(frozen=True)
class Box(_Shape):
    """Box with full edge lengths ``size`` (m)."""

    size: Sequence[float] = (0.1, 0.1, 0.1)

    def __init__(self, size, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)):
        object.__setattr__(self, "size", tuple(float(s) for s in size))
        object.__setattr__(self, "xyz", tuple(xyz))
        object.__setattr__(self, "rpy", tuple(rpy))

    def geometry(self) -> str:
        return f'<box size="{vec(self.size)}"/>'


@dataclass(frozen=True)
class Sphere(_Shape):
    radius: float = 0.05

    def __init__(self, radius, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)):
        object.__setattr__(self, "radius", float(radius))
        object.__setattr__(self, "xyz", tuple(xyz))
        object.__setattr__(self, "rpy", tuple(rpy))

    def geometry(self) -> str:
        return f'<sphere radius="{num(self.radius)}"/>'


@dataclass(frozen=True)
class Cylinder(_Shape):
    """Cylinder along the local z axis of its origin frame (URDF convention)."""

    radius: float = 0.05
    length: float = 0.1

    def __init__(self, radius, length, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)):
        object.__setattr__(self, "radius", float(radius))
        object.__setattr__(self, "length", float(length))
        object.__setattr__(self, "xyz", tuple(xyz))
        object.__setattr__(self, "rpy", tuple(rpy))

    def geometry(self) -> str:
        return f'<cylinder radius="{num(self.radius)}" length="{num(self.length)}"/>'


@dataclass(frozen=True)
class Capsule(_Shape):
    """Capsule along local z (``length`` = distance between the two hemisphere centres).

    SAPIEN's URDF loader reads ``<capsule>``; Pinocchio's urdfdom rejects it (it logs an error
    and drops the collision element), so ``pacman_lab.robots.kinematics`` strips collision
    elements before parsing: capsules are safe in both.
    """

    radius: float = 0.01
    length: float = 0.02

    def __init__(self, radius, length, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0)):
        object.__setattr__(self, "radius", float(radius))
        object.__setattr__(self, "length", float(length))
        object.__setattr__(self, "xyz", tuple(xyz))
        object.__setattr__(self, "rpy", tuple(rpy))

    def geometry(self) -> str:
        return f'<capsule radius="{num(self.radius)}" length="{num(self.length)}"/>'


# ----------------------------------------------------------------------------- inertia
def box_inertia(mass: float, size: Sequence[float]) -> tuple[float, float, float]:
    """Principal moments (ixx, iyy, izz) of a solid box of full edge lengths ``size``."""
    a, b, c = (float(s) for s in size)
    m = float(mass)
    return (m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0)


def cylinder_inertia(mass: float, radius: float, length: float, axis: str = "z") -> tuple[float, float, float]:
    """Principal moments of a solid cylinder whose symmetry axis is ``axis`` ('x', 'y' or 'z')."""
    m, r, h = float(mass), float(radius), float(length)
    ia = 0.5 * m * r * r
    it = m * (3.0 * r * r + h * h) / 12.0
    return {"x": (ia, it, it), "y": (it, ia, it), "z": (it, it, ia)}[axis]


def sphere_inertia(mass: float, radius: float) -> tuple[float, float, float]:
    i = 0.4 * float(mass) * float(radius) ** 2
    return (i, i, i)


# ----------------------------------------------------------------------------- builder
@dataclass
class URDFBuilder:
    """Accumulates links and joints (in insertion order) and prints them as a fragment.

    ``prefix`` is prepended to every link and joint name given to :meth:`link` and the joint
    methods, except names listed in ``external_links`` (e.g. the link a fragment attaches to),
    which are used verbatim.
    """

    prefix: str = ""
    external_links: set[str] = field(default_factory=set)
    _elements: list[str] = field(default_factory=list)
    _links: list[str] = field(default_factory=list)
    _joints: list[str] = field(default_factory=list)

    def name(self, n: str) -> str:
        return n if n in self.external_links else self.prefix + n

    @property
    def links(self) -> list[str]:
        return list(self._links)

    @property
    def joints(self) -> list[str]:
        return list(self._joints)

    def link(
        self,
        name: str,
        mass: float | None = None,
        inertia: Sequence[float] | None = None,
        com: Sequence[float] = (0.0, 0.0, 0.0),
        collisions: Sequence[_Shape] = (),
        visuals: Sequence[_Shape] = (),
    ) -> str:
        """Add a link; ``inertia`` is (ixx, iyy, izz) or (ixx, iyy, izz, ixy, ixz, iyz) about the COM.

        A link without ``mass`` gets no ``<inertial>`` (allowed only for massless frames: SAPIEN
        then derives the mass from its collision shapes, Pinocchio treats it as massless).
        """
        full = self.name(name)
        parts = [f'  <link name="{full}">']
        if mass is not None:
            if inertia is None:
                raise URDFError(f"link '{full}': mass given without inertia")
            if len(inertia) == 3:
                ixx, iyy, izz = inertia
                ixy = ixz = iyz = 0.0
            else:
                ixx, iyy, izz, ixy, ixz, iyz = inertia
            if mass <= 0 or min(ixx, iyy, izz) <= 0:
                raise URDFError(f"link '{full}': mass and principal inertia must be positive")
            parts.append(
                "    <inertial>"
                f'<origin xyz="{vec(com)}" rpy="0.0 0.0 0.0"/>'
                f'<mass value="{num(mass)}"/>'
                f'<inertia ixx="{num(ixx)}" ixy="{num(ixy)}" ixz="{num(ixz)}" '
                f'iyy="{num(iyy)}" iyz="{num(iyz)}" izz="{num(izz)}"/>'
                "</inertial>"
            )
        for s in visuals:
            parts.append(f"    <visual>{s._origin()}<geometry>{s.geometry()}</geometry></visual>")
        for s in collisions:
            parts.append(f"    <collision>{s._origin()}<geometry>{s.geometry()}</geometry></collision>")
        parts.append("  </link>")
        self._elements.append("\n".join(parts))
        self._links.append(full)
        return full

    def joint(
        self,
        name: str,
        jtype: str,
        parent: str,
        child: str,
        xyz: Sequence[float] = (0.0, 0.0, 0.0),
        rpy: Sequence[float] = (0.0, 0.0, 0.0),
        axis: Sequence[float] | None = None,
        lower: float | None = None,
        upper: float | None = None,
        effort: float | None = None,
        velocity: float | None = None,
        damping: float | None = None,
        friction: float | None = None,
        mimic: tuple[str, float, float] | None = None,
    ) -> str:
        """Add a joint. ``mimic=(joint, multiplier, offset)`` names a joint of this builder
        (prefixed like any other name) or an external one."""
        full = self.name(name)
        p, c = self.name(parent), self.name(child)
        parts = [f'  <joint name="{full}" type="{jtype}">', f'    <parent link="{p}"/>', f'    <child link="{c}"/>']
        parts.append(f'    <origin xyz="{vec(xyz)}" rpy="{vec(rpy)}"/>')
        if jtype != "fixed":
            if axis is None:
                raise URDFError(f"joint '{full}': a {jtype} joint needs an axis")
            a = np.asarray(axis, float)
            if np.linalg.norm(a) < 1e-9:
                raise URDFError(f"joint '{full}': zero axis")
            parts.append(f'    <axis xyz="{vec(a / np.linalg.norm(a))}"/>')
            if jtype in ("revolute", "prismatic"):
                if lower is None or upper is None or effort is None or velocity is None:
                    raise URDFError(f"joint '{full}': {jtype} needs lower, upper, effort and velocity")
                if not lower <= upper:
                    raise URDFError(f"joint '{full}': lower limit {lower} > upper limit {upper}")
                parts.append(
                    f'    <limit lower="{num(lower)}" upper="{num(upper)}" '
                    f'effort="{num(effort)}" velocity="{num(velocity)}"/>'
                )
            if damping is not None or friction is not None:
                parts.append(f'    <dynamics damping="{num(damping or 0.0)}" friction="{num(friction or 0.0)}"/>')
            if mimic is not None:
                mj, mult, off = mimic
                parts.append(
                    f'    <mimic joint="{self.name(mj)}" multiplier="{num(mult)}" offset="{num(off)}"/>'
                )
        parts.append("  </joint>")
        self._elements.append("\n".join(parts))
        self._joints.append(full)
        return full

    def revolute(self, name, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=(0, 0, 1), *,
                 lower, upper, effort, velocity, damping=None, friction=None, mimic=None) -> str:
        return self.joint(name, "revolute", parent, child, xyz, rpy, axis, lower, upper, effort,
                          velocity, damping, friction, mimic)

    def fixed(self, name, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0)) -> str:
        return self.joint(name, "fixed", parent, child, xyz, rpy)

    def raw(self, xml_fragment: str) -> None:
        """Append an already-written fragment (e.g. another robot part)."""
        self._elements.append(xml_fragment.rstrip("\n"))

    def fragment(self) -> str:
        return "\n".join(self._elements) + "\n"


def robot_xml(name: str, *fragments: str, validate: bool = True) -> str:
    """Wrap fragments into a complete ``<robot>`` document (validated unless ``validate=False``)."""
    body = "".join(f if f.endswith("\n") else f + "\n" for f in fragments)
    xml = f'<?xml version="1.0"?>\n<robot name="{name}">\n{body}</robot>\n'
    if validate:
        validate_urdf_tree(parse_urdf_xml(xml, source=f"robot '{name}'"), source=f"robot '{name}'")
    return xml


# ----------------------------------------------------------------------------- checks
def parse_urdf_xml(xml: str, source: str = "<string>") -> ET.Element:
    """Parse URDF text; malformed XML raises ``URDFError("malformed URDF XML in {source}: ...")``."""
    try:
        root = ET.fromstring(xml.encode("utf-8") if isinstance(xml, str) else xml)
    except ET.ParseError as e:
        raise URDFError(f"malformed URDF XML in {source}: {e}") from None
    if root.tag != "robot":
        raise URDFError(f"malformed URDF XML in {source}: root element is <{root.tag}>, expected <robot>")
    return root


def validate_urdf_tree(root: ET.Element, source: str = "<string>") -> str:
    """Check the kinematic tree and return the root link's name.

    Raises :class:`URDFError` naming ``source`` for: duplicate link or joint names, a joint
    without parent/child, a dangling joint (``URDF {source}: joint 'J' names missing parent link
    'L'`` / ``... missing child link 'L'``), a link with two parents, a mimic naming a missing
    joint, no root or several roots (cycles included).
    """
    links = [l.get("name") for l in root.findall("link")]
    if not links:
        raise URDFError(f"URDF {source}: no <link> elements")
    seen: set[str] = set()
    for n in links:
        if not n:
            raise URDFError(f"URDF {source}: a <link> has no name")
        if n in seen:
            raise URDFError(f"URDF {source}: duplicate link name '{n}'")
        seen.add(n)
    link_set = set(links)
    joint_names: set[str] = set()
    parent_of: dict[str, str] = {}
    mimics: list[tuple[str, str]] = []
    for j in root.findall("joint"):
        jn = j.get("name")
        if not jn:
            raise URDFError(f"URDF {source}: a <joint> has no name")
        if jn in joint_names:
            raise URDFError(f"URDF {source}: duplicate joint name '{jn}'")
        joint_names.add(jn)
        pe, ce = j.find("parent"), j.find("child")
        if pe is None or ce is None or not pe.get("link") or not ce.get("link"):
            raise URDFError(f"URDF {source}: joint '{jn}' lacks a parent or child link")
        p, c = pe.get("link"), ce.get("link")
        if p not in link_set:
            raise URDFError(f"URDF {source}: joint '{jn}' names missing parent link '{p}'")
        if c not in link_set:
            raise URDFError(f"URDF {source}: joint '{jn}' names missing child link '{c}'")
        if c in parent_of:
            raise URDFError(f"URDF {source}: link '{c}' has two parent joints")
        parent_of[c] = p
        m = j.find("mimic")
        if m is not None:
            mimics.append((jn, m.get("joint")))
    for jn, target in mimics:
        if target not in joint_names:
            raise URDFError(f"URDF {source}: joint '{jn}' mimics missing joint '{target}'")
    roots = [l for l in links if l not in parent_of]
    if len(roots) != 1:
        raise URDFError(f"URDF {source}: expected exactly one root link, found {len(roots)}: {roots}")
    # every link must reach the root (no cycles detached from it)
    for l in links:
        k, steps = l, 0
        while k in parent_of:
            k = parent_of[k]
            steps += 1
            if steps > len(links):
                raise URDFError(f"URDF {source}: kinematic loop through link '{l}'")
    return roots[0]


def strip_visuals(root: ET.Element) -> int:
    """Remove every ``<visual>`` element of every link in place (headless SAPIEN cannot build
    render materials); returns how many were removed."""
    n = 0
    for link in root.findall("link"):
        for v in link.findall("visual"):
            link.remove(v)
            n += 1
    return n


def sort_joints_by_name(root: ET.Element) -> None:
    """Reorder the ``<joint>`` elements by name, in place.

    Pinocchio's URDF parser visits the children of a link in joint-name order; SAPIEN's loader
    visits them in document order. :func:`pacman_lab.sim.scene.load_urdf` sorts before loading so
    that SAPIEN's order depends on the names only (see :func:`canonical_joint_order`).
    """
    joints = root.findall("joint")
    for j in joints:
        root.remove(j)
    for j in sorted(joints, key=lambda e: e.get("name")):
        root.append(j)


def canonical_joint_order(root: ET.Element) -> list[str]:
    """Movable joints in the order of SAPIEN's ``get_active_joints()``.

    SAPIEN builds links depth-first (siblings in document order, which
    :func:`pacman_lab.sim.scene.load_urdf` makes joint-name order with
    :func:`sort_joints_by_name`); PhysX then renumbers the links breadth-first, i.e. by depth
    (fixed-joint links count), keeping the build order among links of equal depth. Measured on
    the Vito tree (88 links): the two orders differ, this one matches. Pinocchio's parser gives
    the plain depth-first order, so ``pacman_lab.robots.kinematics`` renumbers its joints into
    this order.
    """
    children: dict[str, list[ET.Element]] = {}
    child_links = set()
    for j in sorted(root.findall("joint"), key=lambda e: e.get("name")):
        children.setdefault(j.find("parent").get("link"), []).append(j)
        child_links.add(j.find("child").get("link"))
    base = [l.get("name") for l in root.findall("link") if l.get("name") not in child_links][0]
    parent_joint = {j.find("child").get("link"): j for j in root.findall("joint")}
    dfs: list[tuple[int, str]] = []
    stack = [(base, 0)]
    while stack:
        l, depth = stack.pop()
        j = parent_joint.get(l)
        if j is not None and j.get("type") not in ("fixed", "floating"):
            dfs.append((depth, j.get("name")))
        for cj in reversed(children.get(l, [])):
            stack.append((cj.find("child").get("link"), depth + 1))
    return [n for _, n in sorted(dfs, key=lambda t: t[0])]  # sorted() is stable


def capsules_to_cylinders(xml: str, source: str = "<string>") -> str:
    """The same URDF with every ``<capsule>`` collision replaced by a cylinder and two end
    spheres (the same solid), for Pinocchio/coal geometry: urdfdom drops capsules."""
    from scipy.spatial.transform import Rotation

    root = parse_urdf_xml(xml, source=source)
    for link in root.findall("link"):
        for col in list(link.findall("collision")):
            cap = col.find("geometry/capsule")
            if cap is None:
                continue
            r, length = float(cap.get("radius")), float(cap.get("length"))
            o = col.find("origin")
            xyz = np.array([float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()])
            rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
            axis = Rotation.from_euler("xyz", rpy).as_matrix()[:, 2]
            idx = list(link).index(col)
            link.remove(col)
            new = [Cylinder(r, length, xyz=tuple(xyz), rpy=tuple(rpy)),
                   Sphere(r, xyz=tuple(xyz + axis * length / 2)), Sphere(r, xyz=tuple(xyz - axis * length / 2))]
            for k, shp in enumerate(new):
                e = ET.fromstring(f"<collision>{shp._origin()}<geometry>{shp.geometry()}</geometry></collision>")
                link.insert(idx + k, e)
    return ET.tostring(root, encoding="unicode")


def write_if_changed(path: Path, text: str) -> Path:
    """Write ``text`` to ``path`` unless it already holds exactly that (keeps mtimes stable)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)
    return path
