"""The A.4 manipulator: a KUKA LWR 4+ with the DLR-HIT-II-like hand, for planning (Pinocchio).

A.4 Sec. 4 plans for "a robotic manipulator with 21 DoF" (20 in Sec. 1 and 6): Boris's right arm
(7-DoF KUKA LWR) and the DLR-HIT II hand. Our model: the 7 arm joints and the hand's 15
actuated joints (20 joints, distal = middle, 1:1), i.e. a 22-D planning space; the robot models
are ``pacman_lab.robots.lwr`` and ``pacman_lab.robots.dlr_hit``.

The URDF and the arm's base pose are those of the SAPIEN scene the plans are executed in
(``pacman_lab.sim.dexterous``: ``lwr_hand_urdf``, ``LWR_BASE``), so a configuration means the same
in planning and execution.

Collision geometry (Sec. 4.2: "the robot's bodies are represented by an open chain of convex
polyhedra") is read from the same URDF's collision elements: cylinders and capsules become
capsules (a cylinder is covered by the capsule of the same axis and radius), spheres are
zero-length capsules, the palm stays a box.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from pacman_lab.geometry.poses import rpy_matrix
from pacman_lab.robots.dlr_hit import DLR_FINGERS, dlr_actuated_joint_names
from pacman_lab.robots.lwr import lwr_joint_names

__all__ = ["Manipulator", "manipulator_urdf", "pad_normal_local", "default_manipulator"]

#: Fingertip pad normal in the tip-link frame: the fingers flex about -x, which moves the tip
#: towards -z (``dlr_hit``'s TIP_POINT is 7 mm on that side), so the inner surface faces -z.
pad_normal_local = np.array([0.0, 0.0, -1.0])


def manipulator_urdf() -> str:
    """URDF text of the LWR with the hand on its flange, as loaded into SAPIEN."""
    from pacman_lab.sim.dexterous import lwr_hand_urdf

    return lwr_hand_urdf()


def base_pose(table_z: float = 0.0) -> np.ndarray:
    """World pose of ``arm_base_link`` in the execution scene."""
    from pacman_lab.sim.dexterous import LWR_BASE

    T = np.eye(4)
    T[:3, 3] = np.asarray(LWR_BASE, float) + [0.0, 0.0, table_z]
    return T


def _origin(el) -> np.ndarray:
    T = np.eye(4)
    o = el.find("origin")
    if o is not None:
        T[:3, 3] = [float(v) for v in o.get("xyz", "0 0 0").split()]
        T[:3, :3] = rpy_matrix(*[float(v) for v in o.get("rpy", "0 0 0").split()])
    return T


@dataclass
class Capsules:
    """Segments ``a``-``b`` of radius ``r`` (one row per capsule) in their links' frames."""

    link: list
    a: np.ndarray
    b: np.ndarray
    r: np.ndarray


@dataclass
class Boxes:
    link: list
    T: np.ndarray  # (n, 4, 4) box frame in the link frame
    half: np.ndarray  # (n, 3)


def _collision_geometry(urdf: str) -> tuple[Capsules, Boxes]:
    root = ET.fromstring(urdf)
    cl, ca, cb, cr, bl, bT, bh = [], [], [], [], [], [], []
    for link in root.findall("link"):
        name = link.get("name")
        for col in link.findall("collision"):
            T = _origin(col)
            g = col.find("geometry")[0]
            if g.tag in ("capsule", "cylinder"):
                r, L = float(g.get("radius")), float(g.get("length"))
                ca.append((T @ [0, 0, -L / 2, 1])[:3])
                cb.append((T @ [0, 0, L / 2, 1])[:3])
                cr.append(r)
                cl.append(name)
            elif g.tag == "sphere":
                ca.append(T[:3, 3])
                cb.append(T[:3, 3])
                cr.append(float(g.get("radius")))
                cl.append(name)
            elif g.tag == "box":
                bl.append(name)
                bT.append(T)
                bh.append(np.array([float(v) for v in g.get("size").split()]) / 2)
    return (Capsules(cl, np.array(ca), np.array(cb), np.array(cr)),
            Boxes(bl, np.array(bT), np.array(bh)))


@dataclass
class Manipulator:
    """Kinematics and collision geometry of the arm + hand in the 22-D planning coordinates.

    A planning configuration ``x`` is (7 arm angles, 15 actuated hand angles); :meth:`full`
    expands it into the 27 joint angles (distal = middle) in SAPIEN's active-joint order.
    """

    kin: object = field(default=None)

    def __post_init__(self):
        from pacman_lab.robots.kinematics import build_kinematics

        self.urdf = manipulator_urdf()
        self.base = base_pose()
        if self.kin is None:
            self.kin = build_kinematics(self.urdf, root_pose=self.base, name="lwr_dlr_hit")
        k = self.kin
        self.arm_names = lwr_joint_names("arm_")
        self.hand_names = dlr_actuated_joint_names("dlr_")
        self.act_names = self.arm_names + self.hand_names
        act = k.actuated_names
        # planning coordinates -> model's actuated order -> full q
        self._perm = np.array([act.index(n) for n in self.act_names])
        self._E = k.E[:, self._perm]
        self._b = k.b
        self.n_arm, self.n = len(self.arm_names), len(self.act_names)
        full_lo, full_hi = k.lower, k.upper
        idx = [k.joint_index(n) for n in self.act_names]
        self.lower, self.upper = full_lo[idx].copy(), full_hi[idx].copy()
        self.caps, self.boxes = _collision_geometry(self.urdf)
        self.body_links = sorted(set(self.caps.link) | set(self.boxes.link))
        self._cap_li = np.array([self.body_links.index(n) for n in self.caps.link])
        self._box_li = np.array([self.body_links.index(n) for n in self.boxes.link], int)
        self._fids = [k.frame_id(n) for n in self.body_links]
        self.tip_links = [f"dlr_{f}_tip_link" for f in DLR_FINGERS]
        self.distal_links = [f"dlr_{f}_distal_link" for f in DLR_FINGERS]
        self._tip_fids = [k.frame_id(n) for n in self.tip_links]
        self.palm_link = "dlr_palm_link"
        self._palm_fid = k.frame_id(self.palm_link)
        #: links of the hand (tactile: Sec. 3.3 senses contacts on the hand's links)
        self.hand_links = [n for n in self.body_links if n.startswith("dlr_")]
        # the capsule of each hand link is the link's tactile surface for the belief update
        self.is_hand_cap = np.array([n.startswith("dlr_") for n in self.caps.link])
        self.is_arm_base = np.array([n == "arm_base_link" for n in self.caps.link])

    # ------------------------------------------------------------------ coordinates
    def full(self, x) -> np.ndarray:
        """27 joint angles (SAPIEN order) of the planning configuration(s) ``x`` (..., 22)."""
        x = np.asarray(x, float)
        return x @ self._E.T + self._b

    def reduce(self, q) -> np.ndarray:
        q = np.asarray(q, float)
        return q[..., [self.kin.joint_index(n) for n in self.act_names]]

    def clip(self, x) -> np.ndarray:
        return np.clip(x, self.lower, self.upper)

    # ------------------------------------------------------------------ kinematics
    def _fk(self, x):
        import pinocchio as pin

        pin.forwardKinematics(self.kin.model, self.kin.data, self.full(x))
        pin.updateFramePlacements(self.kin.model, self.kin.data)
        return self.kin.data.oMf

    def link_transforms(self, x) -> np.ndarray:
        """(n_links, 4, 4) world poses of :attr:`body_links` at ``x`` (robot base = world)."""
        oMf = self._fk(x)
        T = np.array([oMf[f].homogeneous for f in self._fids])
        T[:, :3, 3] += self.base[:3, 3]  # the base is only translated
        return T

    def palm_pose(self, x) -> np.ndarray:
        T = self._fk(x)[self._palm_fid].homogeneous.copy()
        T[:3, 3] += self.base[:3, 3]
        return T

    def fingertips(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Fingertip points W(x(j)) (5, 3) and inner (pad) normals n_xj (5, 3) of Sec. 4.1."""
        oMf = self._fk(x)
        T = np.array([oMf[f].homogeneous for f in self._tip_fids])
        return T[:, :3, 3] + self.base[:3, 3], T[:, :3, :3] @ pad_normal_local

    def hand20(self, x) -> np.ndarray:
        """The hand's 20 joint angles (``dlr_joint_names`` order, distal = middle) of ``x``."""
        h = np.asarray(x, float)[..., self.n_arm:].reshape(*np.shape(x)[:-1], 5, 3)
        return np.concatenate([h, h[..., 2:3]], axis=-1).reshape(*np.shape(x)[:-1], 20)

    def geometry(self, x):
        """World capsules (a, b, r) and boxes (T, half) of the whole robot at ``x``."""
        L = self.link_transforms(x)
        Tc = L[self._cap_li]
        a = np.einsum("nij,nj->ni", Tc[:, :3, :3], self.caps.a) + Tc[:, :3, 3]
        b = np.einsum("nij,nj->ni", Tc[:, :3, :3], self.caps.b) + Tc[:, :3, 3]
        Tb = L[self._box_li] @ self.boxes.T if len(self._box_li) else np.zeros((0, 4, 4))
        return a, b, self.caps.r, Tb, self.boxes.half

    def ik_palm(self, T_palm: np.ndarray, x_seed, hand=None, restarts: int = 4, seed: int = 0):
        """Arm angles putting the palm at ``T_palm`` (hand joints held at ``hand``): the
        reachable goal configuration x_goal of Sec. 4.3, by Pinocchio damped least squares.
        Returns (x, success, position error m, rotation error rad)."""
        from pacman_lab.robots.kinematics import solve_ik

        x_seed = np.asarray(x_seed, float).copy()
        if hand is not None:
            x_seed[self.n_arm:] = hand
        r = solve_ik(self.kin, self.palm_link, T_palm, self.full(x_seed), joints=self.arm_names,
                     max_iters=200, tol_position=1e-4, tol_rotation=1e-3, restarts=restarts, seed=seed)
        x = x_seed.copy()
        x[:self.n_arm] = self.reduce(r.q)[:self.n_arm]
        return x, bool(r.success), float(r.position_error), float(r.rotation_error)


@lru_cache(maxsize=1)
def default_manipulator() -> Manipulator:
    """One shared model per process (building it parses the URDF with Pinocchio)."""
    return Manipulator()
