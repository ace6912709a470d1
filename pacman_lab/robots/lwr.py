"""KUKA LWR 4+ (7 DoF) written from the numbers of CentroEPiaggio/kuka-lwr (lwr_description/model/kuka_lwr.urdf.xacro).

Kinematics: all joint origins lie on the base z axis at the zero configuration (rpy 0), with
offsets a1 0.11, a2 0.2005, e1 0.20, a3 0.20, a4 0.20, a5 0.19, a6 0.078 m, i.e. shoulder at
0.3105 m, elbow +0.40, wrist +0.39 and flange +0.078. Axes z, -y, z, +y, z, -y, z.
Names follow the source: links ``{prefix}base_link``, ``{prefix}1_link`` ... ``{prefix}7_link``
(``7_link`` is the flange the hands attach to), joints ``{prefix}0_joint`` ... ``{prefix}6_joint``
(KUKA axes A1 A2 E1 A3 A4 A5 A6).

Dynamics: masses base 2.0, links 1-5 2.35, link 6 1.1, link 7 0.25 kg; inertia of a solid
cylinder of radius 0.07 m over each link's length (the source's inertias are placeholders).
Joint damping 1 N m s/rad from the source. The source's Coulomb friction of 10 N m has no PhysX
equivalent (PhysX joint friction is a dimensionless coefficient of the constraint force), so
it is left out unless ``joint_friction`` is given.

Collision: spheres r 0.07 at the joints, cylinders r 0.07 along the links, a wrist sphere
r 0.08 and a flange cylinder r 0.04, length 0.05.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

from pacman_lab.robots.urdf import (
    Cylinder,
    Sphere,
    URDFBuilder,
    cylinder_inertia,
    robot_xml,
    write_if_changed,
)

__all__ = ["LWR_JOINTS", "LWR_KUKA_AXES", "lwr_urdf_fragment", "lwr_urdf", "write_lwr_urdf", "lwr_joint_names", "lwr_link_names"]

DEG = math.pi / 180.0

#: (origin z of the joint in its parent link [m], axis, limit [deg], effort [N m], velocity [deg/s])
LWR_JOINTS: tuple[tuple[float, tuple[float, float, float], float, float, float], ...] = (
    (0.11, (0.0, 0.0, 1.0), 170.0, 176.0, 110.0),  # A1
    (0.2005, (0.0, -1.0, 0.0), 120.0, 176.0, 110.0),  # A2
    (0.20, (0.0, 0.0, 1.0), 170.0, 100.0, 128.0),  # E1
    (0.20, (0.0, 1.0, 0.0), 120.0, 100.0, 128.0),  # A3
    (0.20, (0.0, 0.0, 1.0), 170.0, 100.0, 204.0),  # A4
    (0.19, (0.0, -1.0, 0.0), 120.0, 38.0, 184.0),  # A5
    (0.078, (0.0, 0.0, 1.0), 170.0, 38.0, 184.0),  # A6
)
LWR_KUKA_AXES = ("A1", "A2", "E1", "A3", "A4", "A5", "A6")
#: link masses [kg]: base, 1..7
LWR_MASSES = (2.0, 2.35, 2.35, 2.35, 2.35, 2.35, 1.1, 0.25)
LWR_RADIUS = 0.07  # m, collision radius of the links
WRIST_RADIUS = 0.08  # m
FLANGE_RADIUS, FLANGE_LENGTH = 0.04, 0.05  # m
JOINT_DAMPING = 1.0  # N m s / rad


def lwr_joint_names(prefix: str = "arm_") -> list[str]:
    return [f"{prefix}{i}_joint" for i in range(7)]


def lwr_link_names(prefix: str = "arm_") -> list[str]:
    return [f"{prefix}base_link"] + [f"{prefix}{i}_link" for i in range(1, 8)]


def lwr_urdf_fragment(
    prefix: str = "arm_",
    parent_link: str | None = None,
    origin_xyz: Sequence[float] = (0.0, 0.0, 0.0),
    origin_rpy: Sequence[float] = (0.0, 0.0, 0.0),
    joint_friction: float | None = None,
) -> str:
    """Links and joints of one LWR; with ``parent_link`` a fixed joint ``{prefix}mount_joint``
    places ``{prefix}base_link`` at ``origin_xyz``/``origin_rpy`` in that link."""
    b = URDFBuilder(prefix=prefix, external_links={parent_link} if parent_link else set())
    # link lengths: distance from a link's own joint to the next joint along local z
    lengths = [LWR_JOINTS[i + 1][0] for i in range(6)]  # links 1..6
    # base: 0..0.11
    base_len = LWR_JOINTS[0][0]
    b.link(
        "base_link",
        mass=LWR_MASSES[0],
        com=(0.0, 0.0, base_len / 2),
        inertia=cylinder_inertia(LWR_MASSES[0], LWR_RADIUS, base_len),
        collisions=[Cylinder(LWR_RADIUS, base_len, xyz=(0.0, 0.0, base_len / 2))],
    )
    for i in range(1, 8):
        m = LWR_MASSES[i]
        if i <= 5:
            L = lengths[i - 1]
            cols = [Sphere(LWR_RADIUS), Cylinder(LWR_RADIUS, L, xyz=(0.0, 0.0, L / 2))]
            com, inertia = (0.0, 0.0, L / 2), cylinder_inertia(m, LWR_RADIUS, L)
        elif i == 6:  # wrist: sphere r 0.08 at A5
            L = lengths[5]
            cols = [Sphere(WRIST_RADIUS)]
            com, inertia = (0.0, 0.0, 0.0), cylinder_inertia(m, WRIST_RADIUS, L)
        else:  # flange: disc just below the flange face (link 7's origin is the flange)
            cols = [Cylinder(FLANGE_RADIUS, FLANGE_LENGTH, xyz=(0.0, 0.0, -FLANGE_LENGTH / 2))]
            com, inertia = (0.0, 0.0, -FLANGE_LENGTH / 2), cylinder_inertia(m, FLANGE_RADIUS, FLANGE_LENGTH)
        b.link(f"{i}_link", mass=m, com=com, inertia=inertia, collisions=cols)
    if parent_link is not None:
        b.fixed("mount_joint", parent_link, "base_link", xyz=origin_xyz, rpy=origin_rpy)
    parent = "base_link"
    for i, (z, axis, lim, effort, vel) in enumerate(LWR_JOINTS):
        child = f"{i + 1}_link"
        b.revolute(
            f"{i}_joint",
            parent,
            child,
            xyz=(0.0, 0.0, z),
            axis=axis,
            lower=-lim * DEG,
            upper=lim * DEG,
            effort=effort,
            velocity=vel * DEG,
            damping=JOINT_DAMPING,
            friction=joint_friction if joint_friction is not None else 0.0,
        )
        parent = child
    return b.fragment()


def lwr_urdf(prefix: str = "arm_") -> str:
    """A standalone LWR 4+ whose root is ``{prefix}base_link``."""
    return robot_xml("kuka_lwr", lwr_urdf_fragment(prefix))


def write_lwr_urdf(path: str | Path | None = None) -> Path:
    """Write ``assets/urdf/lwr.urdf`` (or ``path``); same bytes every time."""
    if path is None:
        from pacman_lab.core.paths import ASSETS

        path = ASSETS / "urdf" / "lwr.urdf"
    return write_if_changed(Path(path), lwr_urdf())
