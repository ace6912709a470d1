"""A DLR-HIT-II-like hand for chapters A.3-A.4, written from the numbers of RobotsLab/Golem
(GolemCtrlDLRHitHandII.xml, DLRHitHandII.cpp).

Hand frame: y from the wrist to the knuckles, x the palm normal (the fingers curl towards +x).
Five identical fingers (thumb included); a finger extends along its local +y and has 4 joints,
3 actuated:

=========  =====================  ==============  ==========================
joint      axis (finger frame)    position        range
=========  =====================  ==============  ==========================
``abd``    +z, at the base        y 0             -15..15 deg
``prox``   -x, at the base        y 0             0..85 deg
``mid``    -x                     y 0.055         0..65 deg
``dist``   -x                     y 0.080         0..65 deg, q_dist = q_mid
=========  =====================  ==============  ==========================

fingertip point (0, 0.025, -0.007) from the ``dist`` axis (link ``{f}_tip_link``). Finger bases
and rotations (matrix rows, projected onto the nearest rotation) as in RobotsLab/Golem.

Coupling q_dist = q_mid (1:1). In the URDF it is a ``<mimic>`` element. In SAPIEN, the loader
turns a mimic into a PhysX fixed tendon (``create_fixed_tendon`` on proximal -> middle -> distal
with coefficients (0, -1, 1) and stiffness 1e5): a stiff spring on ``q_dist - q_mid``, so it
holds approximately (residual measured in ``tests/test_robots.py``); controllers should command
only the 15 actuated joints (:func:`dlr_actuated_joint_names`) and leave the distal drives at
zero stiffness. In Pinocchio the distal joints stay in the model (same joint order as SAPIEN)
and the coupling is the affine map ``q = E q_act`` of
:class:`pacman_lab.robots.kinematics.KinematicModel` (``expand``/``reduce``); ``solve_ik`` with
``coupled=True`` optimises over the 15 actuated angles, so it holds exactly.

Masses (ours; the source gives only ~1.5 kg in total): palm 0.9 kg, per finger base 0.03,
proximal 0.05, middle 0.02, distal 0.02 kg. Collision: palm box, capsules of radius 0.01 m.
Efforts (ours, from the ~10 N fingertip force at ~0.1 m): 1 N m at ``prox``, 0.5 N m elsewhere.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Sequence

import numpy as np

from pacman_lab.robots.urdf import (
    Box,
    Capsule,
    URDFBuilder,
    box_inertia,
    cylinder_inertia,
    robot_xml,
    sphere_inertia,
    write_if_changed,
)

__all__ = [
    "DLR_FINGERS",
    "FINGER_BASES",
    "FINGER_ROTATIONS",
    "dlr_hit_urdf_fragment",
    "dlr_hit_urdf",
    "write_dlr_hit_urdf",
    "dlr_joint_names",
    "dlr_actuated_joint_names",
    "dlr_tip_links",
    "finger_rpy",
]

DEG = math.pi / 180.0
DLR_FINGERS = ("thumb", "index", "middle", "ring", "little")
#: finger base positions in the hand frame (m)
FINGER_BASES = {
    "thumb": (0.06257, 0.08004, -0.04454),
    "index": (-0.00253, 0.10874, -0.03680),
    "middle": (-0.0037, 0.11904, -0.0100),
    "ring": (-0.00253, 0.11404, 0.01680),
    "little": (0.00097, 0.09504, 0.04340),
}
#: finger base rotations (rows), finger frame -> hand frame
FINGER_ROTATIONS = {
    "thumb": ((-0.4291, 0.5710, 0.6999), (0.1872, 0.8142, -0.5496), (-0.8837, -0.1048, -0.4562)),
    "index": ((0.0, 0.0872, -0.9962), (0.0, 0.9962, 0.0872), (1.0, 0.0, 0.0)),
    "middle": ((0.0, 0.0, -1.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0)),
    "ring": ((0.0, -0.0872, -0.9962), (0.0, 0.9962, -0.0872), (1.0, 0.0, 0.0)),
    "little": ((0.0, -0.1736, -0.9848), (0.0, 0.9848, -0.1736), (1.0, 0.0, 0.0)),
}
PROX_LEN, MID_LEN, DIST_LEN = 0.055, 0.025, 0.025  # m, from the axis positions y 0.055 and 0.080
TIP_POINT = (0.0, 0.025, -0.007)  # m, from the distal axis
LIMITS = {"abd": (-15.0, 15.0), "prox": (0.0, 85.0), "mid": (0.0, 65.0), "dist": (0.0, 65.0)}  # deg
EFFORT = {"abd": 0.5, "prox": 1.0, "mid": 0.5, "dist": 0.5}  # N m (ours)
VELOCITY = 2.0  # rad/s (ours)
DAMPING = 0.01  # N m s/rad (ours)
MASS = {"palm": 0.9, "base": 0.03, "proximal": 0.05, "middle": 0.02, "distal": 0.02, "tip": 1e-3}  # kg
RADIUS = 0.01  # m, finger capsules
PALM_BOX = ((0.03, 0.0925, 0.10), (-0.005, 0.04625, 0.0))  # size, centre (m)
# capsule axes along finger +y: rotate the URDF capsule's z onto y
_ALONG_Y = (-math.pi / 2, 0.0, 0.0)


def finger_rpy(finger: str) -> tuple[float, float, float]:
    """URDF rpy of a finger base rotation (nearest rotation to the 4-decimal matrix)."""
    from scipy.spatial.transform import Rotation

    M = np.array(FINGER_ROTATIONS[finger], float)
    # scipy projects a slightly non-orthogonal matrix onto the closest rotation
    with warnings.catch_warnings():  # the middle finger's pitch is -pi/2 (gimbal lock): harmless
        warnings.simplefilter("ignore")
        rpy = Rotation.from_matrix(M).as_euler("xyz")  # extrinsic xyz = URDF's Rz Ry Rx
    return tuple(float(round(a, 12)) for a in rpy)


def dlr_joint_names(prefix: str = "dlr_") -> list[str]:
    return [f"{prefix}{f}_{j}_joint" for f in DLR_FINGERS for j in ("abd", "prox", "mid", "dist")]


def dlr_actuated_joint_names(prefix: str = "dlr_") -> list[str]:
    return [f"{prefix}{f}_{j}_joint" for f in DLR_FINGERS for j in ("abd", "prox", "mid")]


def dlr_tip_links(prefix: str = "dlr_") -> dict[str, str]:
    return {f: f"{prefix}{f}_tip_link" for f in DLR_FINGERS}


def _capsule_along_y(length: float, start: float = 0.0) -> Capsule:
    """Capsule covering y in [start, start + length] (caps included)."""
    seg = max(length - 2 * RADIUS, 1e-4)
    return Capsule(RADIUS, seg, xyz=(0.0, start + length / 2, 0.0), rpy=_ALONG_Y)


def dlr_hit_urdf_fragment(
    prefix: str = "dlr_",
    parent_link: str | None = None,
    origin_xyz: Sequence[float] = (0.0, 0.0, 0.0),
    origin_rpy: Sequence[float] = (0.0, 0.0, 0.0),
) -> str:
    """Links and joints of the hand; the hand frame is ``{prefix}palm_link``, attached by the fixed
    joint ``{prefix}mount_joint`` to ``parent_link`` when given."""
    b = URDFBuilder(prefix=prefix, external_links={parent_link} if parent_link else set())
    size, centre = PALM_BOX
    b.link("palm_link", mass=MASS["palm"], com=centre, inertia=box_inertia(MASS["palm"], size),
           collisions=[Box(size, xyz=centre)])
    if parent_link is not None:
        b.fixed("mount_joint", parent_link, "palm_link", xyz=origin_xyz, rpy=origin_rpy)
    for f in DLR_FINGERS:
        b.link(f"{f}_base_link", mass=MASS["base"], inertia=sphere_inertia(MASS["base"], 0.012))
        # a slightly shorter proximal capsule so it clears the palm and the middle link's cap
        b.link(f"{f}_proximal_link", mass=MASS["proximal"], com=(0.0, PROX_LEN / 2, 0.0),
               inertia=cylinder_inertia(MASS["proximal"], RADIUS, PROX_LEN, axis="y"),
               collisions=[_capsule_along_y(PROX_LEN - 0.004, 0.002)])
        b.link(f"{f}_middle_link", mass=MASS["middle"], com=(0.0, MID_LEN / 2, 0.0),
               inertia=cylinder_inertia(MASS["middle"], RADIUS, MID_LEN, axis="y"),
               collisions=[_capsule_along_y(MID_LEN - 0.004, 0.002)])
        b.link(f"{f}_distal_link", mass=MASS["distal"], com=(0.0, DIST_LEN / 2, 0.0),
               inertia=cylinder_inertia(MASS["distal"], RADIUS, DIST_LEN, axis="y"),
               collisions=[_capsule_along_y(DIST_LEN + 0.002, 0.002)])
        # fingertip frame; a token mass because PhysX needs one on every link
        b.link(f"{f}_tip_link", mass=MASS["tip"], inertia=sphere_inertia(MASS["tip"], 0.002))
        lo, hi = LIMITS["abd"]
        b.revolute(f"{f}_abd_joint", "palm_link", f"{f}_base_link", xyz=FINGER_BASES[f], rpy=finger_rpy(f),
                   axis=(0, 0, 1), lower=lo * DEG, upper=hi * DEG, effort=EFFORT["abd"], velocity=VELOCITY,
                   damping=DAMPING)
        lo, hi = LIMITS["prox"]
        b.revolute(f"{f}_prox_joint", f"{f}_base_link", f"{f}_proximal_link", axis=(-1, 0, 0),
                   lower=lo * DEG, upper=hi * DEG, effort=EFFORT["prox"], velocity=VELOCITY, damping=DAMPING)
        lo, hi = LIMITS["mid"]
        b.revolute(f"{f}_mid_joint", f"{f}_proximal_link", f"{f}_middle_link", xyz=(0.0, PROX_LEN, 0.0),
                   axis=(-1, 0, 0), lower=lo * DEG, upper=hi * DEG, effort=EFFORT["mid"], velocity=VELOCITY,
                   damping=DAMPING)
        lo, hi = LIMITS["dist"]
        b.revolute(f"{f}_dist_joint", f"{f}_middle_link", f"{f}_distal_link", xyz=(0.0, MID_LEN, 0.0),
                   axis=(-1, 0, 0), lower=lo * DEG, upper=hi * DEG, effort=EFFORT["dist"], velocity=VELOCITY,
                   damping=DAMPING, mimic=(f"{f}_mid_joint", 1.0, 0.0))
        b.fixed(f"{f}_tip_joint", f"{f}_distal_link", f"{f}_tip_link", xyz=TIP_POINT)
    return b.fragment()


def dlr_hit_urdf(prefix: str = "dlr_") -> str:
    """A standalone hand whose root is ``{prefix}palm_link`` (the hand frame)."""
    return robot_xml("dlr_hit_ii", dlr_hit_urdf_fragment(prefix))


def write_dlr_hit_urdf(path: str | Path | None = None) -> Path:
    """Write ``assets/urdf/dlr_hit.urdf`` (or ``path``); same bytes every time."""
    if path is None:
        from pacman_lab.core.paths import ASSETS

        path = ASSETS / "urdf" / "dlr_hit.urdf"
    return write_if_changed(Path(path), dlr_hit_urdf())
