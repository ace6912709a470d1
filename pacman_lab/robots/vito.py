"""A Vito-like dual-arm robot: torso, two KUKA LWR 4+ and two Pisa/IIT SoftHands (CentroEPiaggio/vito-robot, vito_description/robot/vito.urdf.xacro,
CentroEPiaggio/vito-robot numbers), plus its work table. Used by A.6 (hand-off planning).

Frames. The root link ``vito_anchor`` sits on the tabletop the robot stands on; the robot faces
-x and its left is -y. Arm bases (fixed joints from the torso):

* left  ``left_arm_base_link``  at (-0.165, -0.1085854, 0.390), rpy (pi/2, pi/6, -pi/6)
* right ``right_arm_base_link`` at (-0.165, +0.10858, 0.390),   rpy (-pi/2, pi/6, pi/6)

(both base z axes are horizontal, pointing outwards and 30 deg forwards). Hands attach at
``{side}_arm_7_link`` with the identity (the hand's mount z is the flange axis); their links and
joints carry the prefix ``{side}_hand_`` (see :mod:`pacman_lab.robots.softhand`).

The torso is our stand-in (the source's torso is a mesh): a box 0.20 x 0.12 x 0.50 m centred at
(-0.10, 0, 0.25), clear of both arm bases at the zero configuration.

The work table (0.725 x 1.05 m, top 0.07 above the anchor, centred near (-1.25, 0.55)) is not
part of the articulation (a static body collides more cheaply than a robot link, and hand-table
contacts are then ordinary contacts, not self-collisions): :func:`add_vito_table` adds it to a
scene, :func:`make_vito_scene` builds scene + robot + table.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Callable

from pacman_lab.robots.lwr import lwr_joint_names, lwr_urdf_fragment
from pacman_lab.robots.urdf import Box, URDFBuilder, box_inertia, robot_xml, write_if_changed

__all__ = [
    "ARM_BASES",
    "TABLE_SIZE",
    "TABLE_TOP_Z",
    "TABLE_CENTER_XY",
    "TORSO_BOX",
    "vito_urdf",
    "write_vito_urdf",
    "arm_joint_names",
    "hand_prefix",
    "flange_link",
    "add_vito_table",
    "make_vito_scene",
    "vito_srdf",
    "solve_arm_ik",
    "vito_collision_exceptions",
]

PI = math.pi
#: side -> (xyz, rpy) of the arm base in ``vito_anchor``
ARM_BASES = {
    "left": ((-0.165, -0.1085854, 0.390), (PI / 2, PI / 6, -PI / 6)),
    "right": ((-0.165, 0.10858, 0.390), (-PI / 2, PI / 6, PI / 6)),
}
TABLE_SIZE = (0.725, 1.05)  # m (x, y)
TABLE_TOP_Z = 0.07  # m above the anchor
TABLE_CENTER_XY = (-1.25, 0.55)  # m
TORSO_BOX = ((0.20, 0.12, 0.50), (-0.10, 0.0, 0.25))  # size, centre (m)
TORSO_MASS = 20.0  # kg (fixed base: only matters for Pinocchio dynamics)


def arm_joint_names(side: str) -> list[str]:
    """The 7 joint names of one arm, in kinematic order (use as ``solve_ik(joints=...)``)."""
    return lwr_joint_names(f"{side}_arm_")


def hand_prefix(side: str) -> str:
    return f"{side}_hand_"


def flange_link(side: str) -> str:
    return f"{side}_arm_7_link"


def _default_hand(side: str, prefix: str, parent_link: str) -> str:
    from pacman_lab.robots.softhand import softhand_urdf_fragment

    return softhand_urdf_fragment(side, prefix, parent_link)


def vito_urdf(hands: bool | Callable[[str, str, str], str] = True) -> str:
    """URDF of the torso, both arms and (by default) both SoftHands.

    ``hands``: ``True`` (SoftHands), ``False`` (bare flanges) or a callable
    ``(side, prefix, parent_link) -> fragment`` for another end effector.
    """
    b = URDFBuilder()
    b.link("vito_anchor", mass=1.0, inertia=box_inertia(1.0, (0.1, 0.1, 0.01)))
    size, centre = TORSO_BOX
    b.link("vito_torso", mass=TORSO_MASS, com=centre, inertia=box_inertia(TORSO_MASS, size),
           collisions=[Box(size, xyz=centre)])
    b.fixed("vito_torso_joint", "vito_anchor", "vito_torso")
    frags = [b.fragment()]
    for side in ("left", "right"):
        xyz, rpy = ARM_BASES[side]
        frags.append(lwr_urdf_fragment(f"{side}_arm_", "vito_torso", xyz, rpy))
        if hands:
            make = _default_hand if hands is True else hands
            frags.append(make(side, hand_prefix(side), flange_link(side)))
    return robot_xml("vito", *frags)


#: link pairs that overlap by construction and must not collide: the LWR wrist sphere (r 0.08
#: at 0.078 m below the flange) reaches 2 mm past the flange into the hand's coupler.
def vito_collision_exceptions(hands: bool = True) -> list[tuple[str, str]]:
    if not hands:
        return []
    return [(f"{side}_arm_6_link", f"{hand_prefix(side)}mount_link") for side in ("left", "right")]


def vito_srdf(hands: bool = True) -> str:
    """SRDF disabling :func:`vito_collision_exceptions` (``load_urdf`` reads ``vito.srdf`` beside
    ``vito.urdf`` automatically)."""
    from pacman_lab.sim.scene import srdf_disable_collisions

    return srdf_disable_collisions(vito_collision_exceptions(hands))


def write_vito_urdf(path: str | Path | None = None) -> Path:
    """Write ``assets/urdf/vito.urdf`` (with SoftHands) and ``vito.srdf`` beside it; same bytes
    every time."""
    if path is None:
        from pacman_lab.core.paths import ASSETS

        path = ASSETS / "urdf" / "vito.urdf"
    path = write_if_changed(Path(path), vito_urdf())
    write_if_changed(path.with_suffix(".srdf"), vito_srdf())
    return path


def solve_arm_ik(kin, side: str, target_4x4, q0, frame: str | None = None, **kwargs):
    """IK for one Vito arm (only its 7 joints move; the other arm and the hands keep ``q0``).

    ``kin``: :func:`pacman_lab.robots.kinematics.build_kinematics` of :func:`vito_urdf`;
    ``frame`` defaults to the hand's palm (``{side}_hand_palm_link``) when the model has it,
    else the flange. Further keywords go to :func:`pacman_lab.robots.kinematics.solve_ik`.
    """
    from pacman_lab.robots.kinematics import solve_ik

    if frame is None:
        palm = f"{hand_prefix(side)}palm_link"
        frame = palm if kin.model.existFrame(palm) else flange_link(side)
    return solve_ik(kin, frame, target_4x4, q0, joints=arm_joint_names(side), **kwargs)


def add_vito_table(scene, anchor_xyz=(0.0, 0.0, 0.0), thickness: float | None = None):
    """Add the work table as a static box whose top is ``TABLE_TOP_Z`` above the anchor; by
    default it reaches down to the anchor's height (a solid block standing on the same surface)."""
    from pacman_lab.sim.scene import add_table

    ax, ay, az = anchor_xyz
    th = TABLE_TOP_Z if thickness is None else thickness
    return add_table(
        scene,
        size=TABLE_SIZE,
        top_z=az + TABLE_TOP_Z,
        center_xy=(ax + TABLE_CENTER_XY[0], ay + TABLE_CENTER_XY[1]),
        thickness=th,
        name="vito_table",
    )


def make_vito_scene(hands: bool | Callable = True, seed: int | None = None, self_collisions: bool = True,
                    **scene_kwargs):
    """(scene, robot articulation, table entity): ground at z 0, anchor at the origin.

    ``self_collisions=False`` drops every robot-robot contact (arms, torso and fingers; contacts
    with the table and objects stay). Measured on 2 busy cores: with the SoftHands the finger
    links' near-contacts (~100 pairs within the contact offset) dominate the step: 40-65 steps/s
    with, 220-250 without.
    """
    from pacman_lab.sim.scene import load_urdf, make_scene, set_self_collisions

    scene = make_scene(seed=seed, **scene_kwargs)
    srdf = vito_srdf(bool(hands)) if hands is True else None
    robot = load_urdf(scene, vito_urdf(hands), name="vito", srdf=srdf)
    if not self_collisions:
        set_self_collisions(robot, False)
    table = add_vito_table(scene)
    return scene, robot, table
