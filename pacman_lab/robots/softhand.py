"""Pisa/IIT SoftHand: our URDF writer (right and left) and the adaptive-synergy handle.

Built from the numbers of CentroEPiaggio/pisa-iit-soft-hand (soft_hand_description/model/*.xacro); no file of the consortium's
repositories is used. Collision geometry is primitive (boxes and spheres; PhysX primitives are
the cheapest shapes to collide and Pinocchio's URDF parser reads them without complaint).

Kinematics (right hand; the left hand mirrors y and the rpy signs, and its abduction axes flip)
-------------------------------------------------------------------------------------------
* Mount from the LWR flange (``arm_7_link``): coupler cylinder r 0.033 h 0.023, clamp box
  0.066 x 0.0725 x 0.0256 (+0.010 z above the coupler), base box 0.066 x 0.066 x 0.062 (+0.004 z
  above the clamp); palm fixed at (0.002, +-0.00695, 0.0535) from the base frame, i.e. about
  (0.002, +-0.00695, 0.0905) from the flange.
* Palm frame: +z along the fingers, fingers curl towards +x (palm side), thumb on +y.
* Five fingers; abduction joint at the origins/rpy of that description, axis local z (right thumb
  -z). A long finger: abduction -> knuckle link -> inner, middle, outer soft-rolling (SR)
  joints; the thumb has inner and outer only. Flex axes local (0, -1, 0), links along local +x.
* Each SR joint is two revolute joints 13 mm apart (``*_a`` on the proximal side, ``*_b``
  distal), each with half the range (0..45 deg) and the same synergy multiplier; the short link
  between them is the "virtual link" of A.1 Fig. 5; 9 mm more to the next pair (pitch 22 mm).
  The knuckle-to-inner offset (17 mm, half the 34 mm knuckle) is our estimate: the description
  gives the knuckle's size but not that offset.
* 19 primary joints (5 abduction + 14 flex) -> 33 finger joints in the articulation.
  ``sr_joints="single"`` (``SoftHand``, the URDF writers) makes each SR joint one revolute
  joint of 0..90 deg midway between the two axes instead: 19 joints, no virtual links (the
  A.1 trial's default, see ``softhand_grasping.physics.PhysicsParams``; Vito keeps the twins).
* Masses: palm 0.228 kg, knuckle 0.009, phalanx 0.005 (split evenly between the virtual link
  and the real one), fingertip 0.010 (the real values, a tenth of the source's).

Actuation (A.1 eq. 1-2)
-----------------------
``s = R q`` (eq. 1) and ``tau = R^T eta - E q`` (eq. 2; the paper's ``K_q`` is the description's
elasticity ``E``), with ``q`` the 19 primary angles, ``R`` the 1 x 19 adaptive synergy matrix
and ``eta`` the motor torque expressed at the synergy coordinate (Nm; the 4.5 actuator
reduction is already inside it).

How the twin joints are kept equal. The primary angle of an SR joint is the sum of its halves,
``q_p = q_a + q_b``. Each half gets the *same* synergy torque ``R_p eta`` and its own spring
``2 E_p`` (two springs of ``2E`` in series are one spring of ``E``), i.e.
``tau_a = R_p eta - 2 E_p q_a`` and ``tau_b = R_p eta - 2 E_p q_b``. Each half therefore has
the same equilibrium ``R_p eta / (2 E_p)``, so in free motion they move alike; under contact
a load on the distal link bends the halves differently (measured: up to 0.8 rad apart on a
cylinder without coupling), so :class:`SynergyDrive` adds a coupling spring ``k_c (q_b - q_a)``
(default 20 Nm/rad) standing in for the gear-wheel constraint of A.1 Fig. 5c. PhysX fixed
tendons (SAPIEN's translation of ``<mimic>``) were tried and diverged with these light links
at every stiffness tried (0.5-1e5), so the URDF's ``<mimic>`` tags are optional (off).
In simulation the whole of eq. 2 is a PhysX joint drive (stiffness ``2E`` or ``E``, target
``R eta / k``: implicit, so stable at any ``dt`` with 2.5 g links; ``R eta`` as an explicit
joint force spun a 5 g link past its limit at 2 ms, measured). :meth:`SoftHand.twin_residual`
measures ``max |q_a - q_b|``; the chapter and the tests report it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Sequence

import numpy as np

from pacman_lab.robots.urdf import (
    Box,
    Cylinder,
    Sphere,
    URDFBuilder,
    box_inertia,
    cylinder_inertia,
    robot_xml,
    sphere_inertia,
)

__all__ = [
    "FINGERS",
    "softhand_urdf_fragment",
    "softhand_urdf",
    "write_softhand_urdf",
    "SoftHand",
    "PALM_FROM_FLANGE",
    "GRASP_FRAME_IN_PALM",
]

FINGERS = ("thumb", "index", "middle", "ring", "little")

# --- numbers from CentroEPiaggio/pisa-iit-soft-hand (soft_hand_description/model) ---------------------------------------------
_ABD_ORIGIN = {  # right hand, in the palm frame
    "thumb": ((0.00567, 0.02962, 0.05531), (0.0, -0.38397, np.pi / 2)),
    "index": ((-0.0033, 0.0195, 0.0937), (np.pi / 2, -1.48353, np.pi / 2)),
    "middle": ((-0.0033, 0.0, 0.1007), (np.pi, -np.pi / 2, 0.0)),
    "ring": ((-0.0033, -0.0195, 0.0937), (-np.pi / 2, -1.51844, -np.pi / 2)),
    "little": ((-0.0033, -0.039, 0.0837), (-np.pi / 2, -1.48353, -np.pi / 2)),
}
_R_ABD = {"thumb": 1.3, "index": -0.2, "middle": 0.0, "ring": 0.2, "little": 0.4}
_R_THUMB = {"inner": 1.3, "outer": 1.0}
_E = 1.0  # Nm/rad, every primary joint
ACTUATOR_REDUCTION = 4.5
_SR_HALF_GAP = 0.013  # m between the two halves of an SR joint
_SR_TO_NEXT = 0.009  # m from the distal half to the next pair
_KNUCKLE_TO_INNER = 0.017  # m (estimate, see module docstring)
_THUMB_INNER = ((0.0225, 0.0033, 0.0), (0.42663, 0.0, 0.0))
_FINGER_W = 0.014  # m (width along the flex axis)
_PHALANX_T = 0.0185  # m (thickness, palm-normal direction of the finger)
_TIP_LEN = 0.032
_M_PALM, _M_KNUCKLE, _M_PHALANX, _M_TIP = 0.228, 0.009, 0.005, 0.010
_M_MOUNT = 0.12  # kg, coupler + clamp + base (not in the description; brings the hand to ~0.5 kg)
_PALM_BOX = (0.0365, 0.0911, 0.0848)
_PALM_BOX_CENTRE = (-0.0033, 0.0, 0.0455)  # finger axes lie at x = -0.0033
_GRASP_Z = 0.08  # m, palm contact frame height: near the knuckles, where the fingers wrap an object
_ABD_LIM = np.deg2rad(30.0)
_THUMB_ABD_LIM = np.deg2rad(90.0)
_HALF_LIM = np.deg2rad(45.0)
_EFFORT, _VEL = 10.0, 10.0

#: Palm frame relative to the flange (``arm_7_link``) for the right hand (left: y negated).
PALM_FROM_FLANGE = (0.002, 0.00695, 0.0905)

#: The palm contact frame used by the grasp samplers (A.1 Sec. V), as a 4x4 in the palm frame:
#: origin at the centre of the palm surface, z = outward palm normal (+x of the palm frame),
#: x along the fingers (+z of the palm frame).
GRASP_FRAME_IN_PALM = np.array(
    [
        [0.0, 0.0, 1.0, _PALM_BOX_CENTRE[0] + _PALM_BOX[0] / 2],
        [0.0, -1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, _GRASP_Z],
        [0.0, 0.0, 0.0, 1.0],
    ]
)


def _side_sign(side: str) -> float:
    if side not in ("right", "left"):
        raise ValueError(f"SoftHand side must be 'right' or 'left', got {side!r}")
    return 1.0 if side == "right" else -1.0


def _mirror(xyz, rpy, sgn):
    """Mirror a frame across the palm's xz plane (left hand): y -> -y, roll and yaw negated."""
    x, y, z = xyz
    r, p, yw = rpy
    return (x, sgn * y, z), (sgn * r, p, sgn * yw)


def _segment(b: URDFBuilder, name: str, length: float, mass: float, thickness: float = _PHALANX_T,
             tip_sphere: bool = False) -> str:
    """A finger link spanning local x in [0, length] with a box collision (and a pad sphere)."""
    size = (length, _FINGER_W, thickness)
    cols = [Box(size, xyz=(length / 2, 0.0, 0.0))]
    if tip_sphere:
        cols.append(Sphere(_FINGER_W / 2, xyz=(length, 0.0, 0.0)))
    # inertia of the box, floored so PhysX is not handed sub-1e-8 moments
    inert = tuple(max(i, 2e-8) for i in box_inertia(mass, size))
    return b.link(name, mass=mass, inertia=inert, com=(length / 2, 0.0, 0.0), collisions=cols)


def _primary_specs(side: str):
    """List of (primary_name, finger, kind, R, lower, upper) in articulation (DFS) order."""
    out = []
    for f in FINGERS:
        lo, hi = (0.0, _THUMB_ABD_LIM) if f == "thumb" else (-_ABD_LIM, _ABD_LIM)
        out.append((f"{f}_abd", f, "abd", _R_ABD[f], lo, hi))
        flex = ("inner", "outer") if f == "thumb" else ("inner", "middle", "outer")
        for k in flex:
            r = _R_THUMB[k] if f == "thumb" else 1.0
            out.append((f"{f}_{k}", f, k, r, 0.0, 2 * _HALF_LIM))
    return out


SR_JOINTS = ("twin", "single")


def _check_sr_joints(sr_joints: str) -> None:
    if sr_joints not in SR_JOINTS:
        raise ValueError(f"SoftHand sr_joints must be one of {SR_JOINTS}, got {sr_joints!r}")


def _single_sr(b: URDFBuilder, f: str, k: str, parent: str, jxyz, jrpy, last: bool) -> str:
    """One SR joint as a single revolute joint (``sr_joints="single"``) and its link.

    The joint sits midway between where the twin model's two halves are (6.5 mm past the first)
    and takes the whole range (0..90 deg). Its link spans the twin's virtual link, real link
    and offset to the next pair (the 22 mm phalanx pitch, or the virtual link plus the 32 mm
    tip) and carries both masses. Closed by q, the distal link lies r q^2 / 8 (r = 13 mm) from
    the twin's to second order, 3.8 mm at full flexion of one joint; the fingertips of the
    fully closed hand lie 3.8 mm (the thumb 5.4 mm) from the twin's. The chain has 19 joints
    instead of 33. ``jxyz``/``jrpy``: the twin's first-half joint origin in ``parent``, with
    ``parent`` a twin-model link (knuckle) or, after the first joint, a single-model link whose
    frame is at its own joint (then ``jxyz`` is replaced by the 22 mm pitch)."""
    import scipy.spatial.transform as sst

    h = _SR_HALF_GAP / 2
    if parent.endswith("knuckle_link"):
        xyz = np.asarray(jxyz, float) + sst.Rotation.from_euler("xyz", jrpy).apply([h, 0.0, 0.0])
        xyz, rpy = tuple(float(v) for v in xyz), jrpy
    else:
        xyz, rpy = (_SR_HALF_GAP + _SR_TO_NEXT, 0.0, 0.0), (0.0, 0.0, 0.0)
    real = f"{f}_{'distal' if last else k}_link"
    if last:
        length, thick, mass = _SR_HALF_GAP + _TIP_LEN, 0.019, _M_TIP + _M_PHALANX / 2
    else:
        length, thick, mass = _SR_HALF_GAP + _SR_TO_NEXT, _PHALANX_T, _M_PHALANX
    size = (length, _FINGER_W, thick)
    cx = length / 2 - h  # the link starts half a gap behind its joint
    cols = [Box(size, xyz=(cx, 0.0, 0.0))]
    if last:
        cols.append(Sphere(_FINGER_W / 2, xyz=(length - h, 0.0, 0.0)))
    inert = tuple(max(i, 2e-8) for i in box_inertia(mass, size))
    b.link(real, mass=mass, inertia=inert, com=(cx, 0.0, 0.0), collisions=cols)
    b.revolute(f"{f}_{k}_joint", parent, real, xyz=xyz, rpy=rpy, axis=(0, -1, 0),
               lower=0.0, upper=2 * _HALF_LIM, effort=_EFFORT, velocity=_VEL)
    return real


def softhand_urdf_fragment(side: str, prefix: str, parent_link: str, origin_xyz=(0.0, 0.0, 0.0),
                           origin_rpy=(0.0, 0.0, 0.0), mimic: bool = False, sr_joints: str = "twin") -> str:
    """``<link>``/``<joint>`` elements of one SoftHand hanging from ``parent_link``.

    The mount (coupler, clamp, base) is the link ``{prefix}mount_link``, attached by the fixed
    joint ``{prefix}mount_joint`` at ``origin_xyz``/``origin_rpy`` in ``parent_link`` (use the
    identity for an LWR ``arm_7_link``: the mount's z is the flange axis). The palm is
    ``{prefix}palm_link``; finger joints are ``{prefix}{finger}_abd_joint`` and, for each SR
    joint ``k`` in (inner, middle, outer), ``{prefix}{finger}_{k}_a_joint`` and ``..._b_joint``.
    With ``mimic=True`` each ``_b`` joint carries ``<mimic joint="..._a_joint" multiplier="1"/>``
    (for tools that read it); SAPIEN turns it into a 1e5 fixed tendon that diverges with these
    light links, so the default is off and :class:`SynergyDrive` couples the halves instead.
    """
    sgn = _side_sign(side)
    _check_sr_joints(sr_joints)
    b = URDFBuilder(prefix=prefix, external_links={parent_link})
    # mount: coupler + clamp + base in one link (frame = flange)
    b.link(
        "mount_link",
        mass=_M_MOUNT,
        inertia=cylinder_inertia(_M_MOUNT, 0.033, 0.099),
        com=(0.0, 0.0, 0.05),
        collisions=[
            Cylinder(0.033, 0.023, xyz=(0.0, 0.0, 0.0115)),
            Box((0.066, 0.0725, 0.0256), xyz=(0.0, 0.0, 0.023 + 0.010)),
            Box((0.066, 0.066, 0.062), xyz=(0.0, 0.0, 0.037 + 0.031)),
        ],
    )
    b.fixed("mount_joint", parent_link, "mount_link", xyz=origin_xyz, rpy=origin_rpy)
    b.link("palm_link", mass=_M_PALM, inertia=box_inertia(_M_PALM, _PALM_BOX), com=_PALM_BOX_CENTRE,
           collisions=[Box(_PALM_BOX, xyz=_PALM_BOX_CENTRE)])
    b.fixed("palm_joint", "mount_link", "palm_link", xyz=(0.002, sgn * 0.00695, 0.037 + 0.0535))

    for f in FINGERS:
        xyz, rpy = _mirror(*_ABD_ORIGIN[f], sgn)
        # abduction axis local z; the right thumb's is -z; all flip for the left hand
        az = (-1.0 if f == "thumb" else 1.0) * sgn
        lo, hi = (0.0, _THUMB_ABD_LIM) if f == "thumb" else (-_ABD_LIM, _ABD_LIM)
        if f == "thumb":
            knuckle_len = _THUMB_INNER[0][0]
        else:
            knuckle_len = _KNUCKLE_TO_INNER
        _segment(b, f"{f}_knuckle_link", knuckle_len, _M_KNUCKLE, thickness=0.025 if f != "thumb" else _PHALANX_T)
        b.revolute(f"{f}_abd_joint", "palm_link", f"{f}_knuckle_link", xyz=xyz, rpy=rpy, axis=(0, 0, az),
                   lower=lo, upper=hi, effort=_EFFORT, velocity=_VEL)
        parent = f"{f}_knuckle_link"
        flex = ("inner", "outer") if f == "thumb" else ("inner", "middle", "outer")
        for i, k in enumerate(flex):
            if f == "thumb" and k == "inner":
                jxyz, jrpy = _mirror(*_THUMB_INNER, sgn)
            elif k == "inner":
                jxyz, jrpy = (knuckle_len, 0.0, 0.0), (0.0, 0.0, 0.0)
            else:
                jxyz, jrpy = (_SR_TO_NEXT, 0.0, 0.0), (0.0, 0.0, 0.0)
            if sr_joints == "single":
                parent = _single_sr(b, f, k, parent, jxyz, jrpy, last=i == len(flex) - 1)
                continue
            virt = f"{f}_{k}_virtual_link"
            _segment(b, virt, _SR_HALF_GAP, _M_PHALANX / 2)
            b.revolute(f"{f}_{k}_a_joint", parent, virt, xyz=jxyz, rpy=jrpy, axis=(0, -1, 0),
                       lower=0.0, upper=_HALF_LIM, effort=_EFFORT, velocity=_VEL)
            last = i == len(flex) - 1
            real = f"{f}_{'distal' if last else k}_link"
            if last:
                _segment(b, real, _TIP_LEN, _M_TIP, thickness=0.019, tip_sphere=True)
            else:
                _segment(b, real, _SR_TO_NEXT, _M_PHALANX / 2)
            b.revolute(f"{f}_{k}_b_joint", virt, real, xyz=(_SR_HALF_GAP, 0.0, 0.0), axis=(0, -1, 0),
                       lower=0.0, upper=_HALF_LIM, effort=_EFFORT, velocity=_VEL,
                       mimic=(f"{f}_{k}_a_joint", 1.0, 0.0) if mimic else None)
            parent = real
    return b.fragment()


def softhand_urdf(side: str = "right", prefix: str | None = None, mimic: bool = False, sr_joints: str = "twin") -> str:
    """A complete ``<robot name="softhand_<side>">`` whose root link ``{prefix}root_link`` plays the
    role of the LWR flange (prefix defaults to ``"<side>_hand_"``)."""
    _side_sign(side)
    p = f"{side}_hand_" if prefix is None else prefix
    b = URDFBuilder(prefix=p)
    b.link("root_link", mass=0.01, inertia=sphere_inertia(0.01, 0.01))
    frag = softhand_urdf_fragment(side, p, f"{p}root_link", mimic=mimic, sr_joints=sr_joints)
    return robot_xml(f"softhand_{side}", b.fragment(), frag)


def write_softhand_urdf(side: str = "right") -> Path:
    """Write ``assets/urdf/softhand_<side>.urdf`` (deterministic bytes) and return its path."""
    from pacman_lab.core.paths import ASSETS

    path = Path(ASSETS) / "urdf" / f"softhand_{side}.urdf"
    path.parent.mkdir(parents=True, exist_ok=True)
    text = softhand_urdf(side)
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)
    return path


@dataclass(frozen=True)
class SoftHand:
    """Handle on one SoftHand: joint names, synergy ``R``, elasticity ``E`` (A.1 eq. 1-2).

    Vectors come in two sizes: *primary* (19: 5 abduction + 14 flex, the paper's ``q``) and
    *full* (33: the articulation's finger joints, each SR joint as two halves). Joint order is
    SAPIEN's active-joint order (breadth-first; see ``_joints``); primaries are finger by finger
    (thumb, index, middle, ring, little), abduction first.
    """

    side: str = "right"
    prefix: str | None = None
    sr_joints: str = "twin"

    def __post_init__(self):
        _side_sign(self.side)
        _check_sr_joints(self.sr_joints)
        if self.prefix is None:
            object.__setattr__(self, "prefix", f"{self.side}_hand_")

    # ---- names and maps
    @cached_property
    def _specs(self):
        return _primary_specs(self.side)

    @cached_property
    def primary_names(self) -> list[str]:
        return [s[0] for s in self._specs]

    @cached_property
    def _joints(self) -> list[tuple[str, int, int]]:
        """(name, primary index, depth along the finger) of the 33 joints, articulation order.

        SAPIEN orders an articulation's joints breadth-first, by depth in the tree and by name
        within a depth (observed with SAPIEN 3.0.3; ``pacman_lab.robots.urdf.
        canonical_joint_order`` gives the same), so the order is: the 5 abductions, the 5
        ``inner_a``, the 5 ``inner_b``, ... (the thumb's outer pair sits at the depth of the
        long fingers' middle pair). Code that talks to SAPIEN still matches joints by name."""
        rows = []
        single = self.sr_joints == "single"
        for i, (name, f, kind, *_) in enumerate(self._specs):
            depth0 = {"abd": 0, "inner": 1, "middle": 3, "outer": 5}[kind]
            if f == "thumb" and kind == "outer":
                depth0 = 3
            if single:  # one joint per SR: depth 0..3 (the thumb's outer at 2)
                rows.append((f"{self.prefix}{f}_{kind}_joint", i, (depth0 + 1) // 2, FINGERS.index(f)))
            elif kind == "abd":
                rows.append((f"{self.prefix}{f}_abd_joint", i, 0, FINGERS.index(f)))
            else:
                rows.append((f"{self.prefix}{f}_{kind}_a_joint", i, depth0, FINGERS.index(f)))
                rows.append((f"{self.prefix}{f}_{kind}_b_joint", i, depth0 + 1, FINGERS.index(f)))
        rows.sort(key=lambda r: (r[2], r[0]))
        return [(n, p, d) for n, p, d, _ in rows]

    @cached_property
    def joint_names(self) -> list[str]:
        """The 33 finger joints (19 with ``sr_joints="single"``), articulation order (checked
        against SAPIEN in the tests)."""
        return [r[0] for r in self._joints]

    @property
    def n_full(self) -> int:
        """Joints in the articulation: 33 (twin SR joints) or 19 (single)."""
        return len(self._joints)

    @cached_property
    def primary_of(self) -> np.ndarray:
        """Index into the 19 primaries of each of the 33 joints."""
        return np.array([r[1] for r in self._joints], dtype=int)

    @cached_property
    def _collapse_matrix(self) -> np.ndarray:
        P = np.zeros((self.n_full, 19))
        P[np.arange(self.n_full), self.primary_of] = 1.0
        return P

    @cached_property
    def is_half(self) -> np.ndarray:
        """True for the joints that are one half of an SR joint (33,)."""
        return np.array([n.endswith(("_a_joint", "_b_joint")) for n in self.joint_names])

    @cached_property
    def twin_pairs(self) -> list[tuple[int, int]]:
        """Index pairs (a, b) of the 14 SR joints in the 33-vector."""
        idx = {n: i for i, n in enumerate(self.joint_names)}
        return [(i, idx[n[: -len("_a_joint")] + "_b_joint"]) for i, n in enumerate(self.joint_names)
                if n.endswith("_a_joint")]

    @cached_property
    def flex_mask(self) -> np.ndarray:
        """True for the 14 flex-extension primaries (the ``n_qc`` joints of eq. 4)."""
        return np.array([s[2] != "abd" for s in self._specs])

    # ---- synergy data (primary)
    @cached_property
    def R(self) -> np.ndarray:
        """Adaptive synergy matrix R (19,) (eq. 1)."""
        return np.array([s[3] for s in self._specs], float)

    @cached_property
    def E(self) -> np.ndarray:
        """Joint elasticity E = diag K_q (19,) in Nm/rad (eq. 2)."""
        return np.full(19, _E)

    @cached_property
    def lower(self) -> np.ndarray:
        return np.array([s[4] for s in self._specs], float)

    @cached_property
    def upper(self) -> np.ndarray:
        return np.array([s[5] for s in self._specs], float)

    # ---- synergy data (full)
    @cached_property
    def R_full(self) -> np.ndarray:
        """Synergy multiplier of each of the 33 joints (a twin takes its primary's)."""
        return self.R[self.primary_of]

    @cached_property
    def stiffness_full(self) -> np.ndarray:
        """Spring of each of the 33 joints: E (abduction) or 2E (each SR half; series -> E)."""
        return self.E[self.primary_of] * np.where(self.is_half, 2.0, 1.0)

    @cached_property
    def lower_full(self) -> np.ndarray:
        return np.where(self.is_half, 0.5, 1.0) * self.lower[self.primary_of]

    @cached_property
    def upper_full(self) -> np.ndarray:
        return np.where(self.is_half, 0.5, 1.0) * self.upper[self.primary_of]

    # ---- conversions
    def collapse(self, q_full) -> np.ndarray:
        """33 joint angles -> 19 primary angles (an SR joint's angle is the sum of its halves)."""
        q = np.asarray(q_full, float)
        if q.shape[-1] != self.n_full:
            raise ValueError(f"collapse: expected {self.n_full} joint values, got shape {q.shape}")
        return q @ self._collapse_matrix

    def expand(self, q_primary) -> np.ndarray:
        """19 primary angles -> 33 joint angles (each half of an SR joint takes half)."""
        q = np.asarray(q_primary, float)
        if q.shape[-1] != 19:
            raise ValueError(f"expand: expected 19 primary values, got shape {q.shape}")
        return q[..., self.primary_of] * np.where(self.is_half, 0.5, 1.0)

    def twin_residual(self, q_full) -> float:
        """max |q_a - q_b| over the 14 SR joints (rad), for one or a stack of 33-vectors; 0 for
        the single-joint model, which has no halves."""
        q = np.asarray(q_full, float)
        if not self.twin_pairs:
            return 0.0
        a = [i for i, _ in self.twin_pairs]
        b = [j for _, j in self.twin_pairs]
        return float(np.max(np.abs(q[..., a] - q[..., b])))

    # ---- eq. 1-2
    def synergy_value(self, q) -> float | np.ndarray:
        """s = R q (eq. 1); ``q`` is 19 primary or 33 full angles (same result)."""
        q = np.asarray(q, float)
        if q.shape[-1] == self.n_full:
            return q @ self.R_full
        if q.shape[-1] == 19:
            return q @ self.R
        raise ValueError(f"synergy_value: q must have 19 or {self.n_full} entries, got shape {q.shape}")

    def synergy_torques(self, eta: float, q) -> np.ndarray:
        """tau = R^T eta - E q (eq. 2). For a 33-vector: tau_j = R_j eta - k_j q_j with the
        per-half spring k = 2E (see module docstring)."""
        q = np.asarray(q, float)
        if q.shape[-1] == 19:
            return self.R * float(eta) - self.E * q
        if q.shape[-1] == self.n_full:
            return self.R_full * float(eta) - self.stiffness_full * q
        raise ValueError(f"synergy_torques: q must have 19 or {self.n_full} entries, got shape {q.shape}")

    def steady_state(self, eta: float) -> np.ndarray:
        """q* = E^-1 R^T eta clipped to the joint limits (19 primaries), the free-closure rest."""
        return np.clip(self.R * float(eta) / self.E, self.lower, self.upper)

    def closure_index(self, q_primary) -> float:
        """CI = 100/n_qc sum q_f,i / q_c,i over the flex joints (A.1 eq. 4), in %."""
        q = np.asarray(q_primary, float)
        m = self.flex_mask
        return float(100.0 * np.mean(q[..., m] / self.upper[m], axis=-1))

    # ---- URDF
    def urdf(self) -> str:
        return softhand_urdf(self.side, self.prefix, sr_joints=self.sr_joints)

    def link_name(self, short: str) -> str:
        return f"{self.prefix}{short}"


class SynergyDrive:
    """Eq. 2 on a loaded articulation that contains this SoftHand (alone or on an arm).

    ``tau_j = R_j eta - k_j q_j - d qdot_j`` is realised as a PhysX joint drive of stiffness
    ``k_j`` (``SoftHand.stiffness_full``) and damping ``d`` with target ``R_j eta / k_j``:
    algebraically the same torque, but implicit. The explicit form (``set_qf(R eta)`` plus the
    spring as a force) diverged at dt = 4 ms with these 2.5 g links (measured), and the drive
    needs one Python call per joint only when ``eta`` changes. The damping stands for the
    joint friction that A.1 Sec. IV models by the damping of its ADAMS springs.

    Joints are matched by name, so the articulation's own order does not matter (SAPIEN's
    order was observed to vary between loads of the same URDF).
    """

    def __init__(self, hand: SoftHand, articulation, damping: float = 0.05, force_limit: float = 1e3,
                 disable_gravity: bool = False, coupling_stiffness: float = 20.0, coupling_every: int = 1):
        self.hand = hand
        self.articulation = articulation
        ajs = articulation.get_active_joints()
        names = [j.get_name() for j in ajs]
        missing = [n for n in hand.joint_names if n not in names]
        if missing:
            raise ValueError(f"SynergyDrive: articulation lacks SoftHand joints {missing[:3]}... ({len(missing)})")
        self.index = np.array([names.index(n) for n in hand.joint_names], dtype=int)
        self.joints = [ajs[i] for i in self.index]
        self._targets_per_eta = hand.R_full / hand.stiffness_full
        for j, k in zip(self.joints, hand.stiffness_full):
            j.set_drive_properties(float(k), float(damping), float(force_limit), "force")
            j.set_drive_target(0.0)
        self.eta = None
        self._abd_eta = None  # abduction held at this eta (``hold_abduction``); None: follows eta
        # the single-joint model has no halves to couple
        self.coupling = float(coupling_stiffness) if hand.twin_pairs else 0.0
        self._ia = np.array([i for i, _ in hand.twin_pairs], dtype=int)
        self._ib = np.array([j for _, j in hand.twin_pairs], dtype=int)
        self.coupling_every = max(1, int(coupling_every))
        self._calls = 0
        # precomputed pieces of the per-step update (it runs every step: keep it lean)
        k = hand.stiffness_full + self.coupling
        self._is_half = hand.is_half
        abd = np.flatnonzero(~self._is_half)
        self._abd_joints = [self.joints[i] for i in abd]
        self._abd_per_eta = self._targets_per_eta[abd]
        self._ja = [self.joints[i] for i in self._ia]
        self._jb = [self.joints[i] for i in self._ib]
        self._art_ia, self._art_ib = self.index[self._ia], self.index[self._ib]
        self._ca, self._cb = hand.R_full[self._ia] / k[self._ia], hand.R_full[self._ib] / k[self._ib]
        self._kca, self._kcb = self.coupling / k[self._ia], self.coupling / k[self._ib]
        if self.coupling > 0:
            for i in np.r_[self._ia, self._ib]:
                self.joints[i].set_drive_properties(float(hand.stiffness_full[i] + self.coupling), float(damping),
                                                    float(force_limit), "force")
        if disable_gravity:
            for link in self.links():
                link.disable_gravity = True

    def links(self):
        """The articulation links that belong to this hand (name starts with its prefix)."""
        return [l for l in self.articulation.get_links() if l.get_name().startswith(self.hand.prefix)]

    def apply(self, eta: float) -> None:
        """Set the motor torque ``eta`` (Nm at the synergy coordinate); call once per step.

        Without coupling only a change of ``eta`` touches the drives. With the twin coupling
        ``k_c`` each half's drive has stiffness ``2E + k_c`` and target
        ``(R eta + k_c q_twin) / (2E + k_c)`` where ``q_twin`` is the other half's angle at the
        previous update (every ``coupling_every`` steps): the torque is
        ``R eta - 2E q_a + k_c (q_b - q_a)``, i.e. eq. 2 plus a
        spring on the difference of the halves (implicit in the joint's own angle, one step
        lagged in its twin's). At rest with q_a = q_b it adds nothing, so q* is unchanged.
        """
        eta = float(eta)
        if self.coupling <= 0:
            if eta == self.eta:
                return
            self.eta = eta
            for i, (j, t) in enumerate(zip(self.joints, self._targets_per_eta * eta)):
                if self._abd_eta is None or self._is_half[i]:
                    j.set_drive_target(float(t))
            return
        if eta != self.eta:
            self.eta = eta
            if self._abd_eta is None:
                self._set_abduction(eta)
        self._calls += 1
        if (self._calls - 1) % self.coupling_every:
            return
        q = self.articulation.get_qpos()
        ta = self._ca * eta + self._kca * q[self._art_ib]
        tb = self._cb * eta + self._kcb * q[self._art_ia]
        for j, t in zip(self._ja, ta.tolist()):
            j.set_drive_target(t)
        for j, t in zip(self._jb, tb.tolist()):
            j.set_drive_target(t)

    def _set_abduction(self, eta: float) -> None:
        for j, t in zip(self._abd_joints, (self._abd_per_eta * eta).tolist()):
            j.set_drive_target(t)

    def hold_abduction(self, eta: float | None) -> None:
        """Drive the 5 abduction joints as if the synergy torque were ``eta`` while ``apply``
        moves the flexion joints; ``None`` hands them back to ``apply``'s ``eta``.

        For an ordered release (``handoff_planning.execution.ExecParams.open_abduction_last``):
        the fingers uncurl before they un-spread. A.1's closures never call it."""
        self._abd_eta = None if eta is None else float(eta)
        self._set_abduction(float(self.eta or 0.0) if eta is None else float(eta))

    def q_full(self) -> np.ndarray:
        """The 33 finger joint angles in ``SoftHand.joint_names`` order."""
        return np.asarray(self.articulation.get_qpos(), float)[self.index]

    def q(self) -> np.ndarray:
        """The 19 primary angles (eq. 1's q)."""
        return self.hand.collapse(self.q_full())

    def set_q_full(self, q_full) -> None:
        qpos = np.asarray(self.articulation.get_qpos(), float).copy()
        qpos[self.index] = q_full
        self.articulation.set_qpos(qpos.astype(np.float32))


def single_sr_fingertip_offsets(scale: float = 1.0) -> dict[str, float]:
    """Distance (m) per finger between the fingertips of the single-joint and the twin SR model
    (right hand, Pinocchio FK) with every flex joint at ``scale`` of its range and the
    abductions at 0: the kinematic price of ``sr_joints="single"`` (``_single_sr``)."""
    import pinocchio as pin

    tips = {}
    for sr, tip_x in (("twin", _TIP_LEN), ("single", _TIP_LEN + _SR_HALF_GAP / 2)):
        h = SoftHand("right", prefix="h_", sr_joints=sr)
        m = pin.buildModelFromXML(h.urdf())
        d = m.createData()
        qp = h.lower + scale * (h.upper - h.lower)
        qp[~h.flex_mask] = 0.0
        q = np.zeros(m.nq)
        for n, v in zip(h.joint_names, h.expand(qp)):
            q[m.joints[m.getJointId(n)].idx_q] = v
        pin.framesForwardKinematics(m, d, q)
        tips[sr] = {f: d.oMf[m.getFrameId(f"h_{f}_distal_link")].act(np.array([tip_x, 0.0, 0.0])) for f in FINGERS}
    return {f: float(np.linalg.norm(tips["twin"][f] - tips["single"][f])) for f in FINGERS}
