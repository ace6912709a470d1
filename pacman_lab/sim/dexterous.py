"""The DLR-HIT-II-like hand in SAPIEN: a table, an object, compliant control, per-link contacts.

Used by chapter A.3 (grasp execution, ``grasp_trial``) and A.4 (the hand on the KUKA LWR,
contact as the tactile signal). Two mounts:

* ``mount="floating"``: the hand's wrist is driven through six virtual joints (prismatic x, y, z
  then revolute about x, y, z, all in a root frame placed at a reference wrist pose), each a PD
  drive (``HandPhysics.wrist_*``). This is an impedance-controlled wrist: a contact stops the
  motion with a force bounded by stiffness x error, it does not shove the object.
* ``mount="lwr"``: the hand on the flange of the LWR (``pacman_lab.robots.lwr``), joint-space
  PD on the 7 arm joints; wrist targets go through Pinocchio IK (:meth:`DexterousSim.arm_ik`).

Fingers: PD drives on the 15 actuated joints with force limits equal to the joint efforts of
``pacman_lab.robots.dlr_hit`` (about 10 N at the fingertip, the DLR-HIT II figure); the distal
joints follow through the mimic tendon. The real hand's "active compliant control based on motor
current sensing at 1 kHz" (A.3 Sec. 5.2) is modelled by this finite stiffness plus the force
limit: a finger that meets the object stops and presses with a bounded torque.
Gravity is switched off on the robot's links (perfect gravity compensation); the object feels it.

Hand configurations are exchanged as 20-vectors in :func:`pacman_lab.robots.dlr_hit.dlr_joint_names`
order (finger-major: thumb, index, middle, ring, little; abd, prox, mid, dist), whatever order
PhysX gives the articulation's joints.

Tactile signal (A.4): :meth:`DexterousSim.link_contact_forces` returns the norm of the summed
contact force (N) on every hand link for the current step, from ``scene.get_contacts()``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pacman_lab.core.interface import ChapterParams, param
from pacman_lab.robots.dlr_hit import (
    EFFORT,
    dlr_actuated_joint_names,
    dlr_hit_urdf_fragment,
    dlr_joint_names,
)
from pacman_lab.robots.urdf import URDFBuilder, robot_xml, sphere_inertia

__all__ = [
    "HandPhysics",
    "DexterousSim",
    "floating_hand_urdf",
    "lwr_hand_urdf",
    "grasp_trial",
    "hand_limits",
    "surface_patch_parts",
    "HAND_JOINTS",
    "HAND_LINK_SUFFIXES",
    "LWR_BASE",
    "FLANGE_TO_PALM_RPY",
]

HAND_PREFIX = "dlr_"
HAND_JOINTS: list[str] = dlr_joint_names(HAND_PREFIX)  # the 20-vector order used everywhere
ACTUATED = dlr_actuated_joint_names(HAND_PREFIX)
FLOAT_JOINTS = ("float_0_x", "float_1_y", "float_2_z", "float_3_rx", "float_4_ry", "float_5_rz")
HAND_LINK_SUFFIXES = ("palm_link", "proximal_link", "middle_link", "distal_link")
#: LWR base in the world (m), facing +x towards the table's centre: a Boris-like arm on the
#: table's edge (our placement; the paper gives none).
LWR_BASE = (-0.55, 0.0, 0.0)
#: the palm's y (wrist -> knuckles) along the flange's z: Rx(+90 deg)
FLANGE_TO_PALM_RPY = (math.pi / 2, 0.0, 0.0)


@dataclass(frozen=True)
class HandPhysics(ChapterParams):
    """Simulation and control constants of the hand trials (ours unless stated)."""

    dt: float = param(1.0 / 500.0, lo=1e-4, hi=0.01, unit="s", doc="physics step (every chapter: 1/500)")
    friction: float = param(1.0, lo=0.0, hi=3.0, doc="Coulomb coefficient, hand-object and table-object "
                            "(rubber-coated fingertips on ceramic/plastic; the scene default)")
    wrist_stiffness: float = param(1500.0, lo=1.0, unit="N/m", doc="wrist translational PD stiffness")
    wrist_damping: float = param(120.0, lo=0.0, unit="N s/m", doc="wrist translational PD damping")
    wrist_force_limit: float = param(60.0, lo=1.0, unit="N", doc="force limit of each wrist axis")
    wrist_rot_stiffness: float = param(60.0, lo=0.1, unit="N m/rad", doc="wrist rotational PD stiffness")
    wrist_rot_damping: float = param(4.0, lo=0.0, unit="N m s/rad", doc="wrist rotational PD damping")
    finger_stiffness: float = param(20.0, lo=0.01, unit="N m/rad", doc="finger joint PD stiffness")
    finger_damping: float = param(0.3, lo=0.0, unit="N m s/rad", doc="finger joint PD damping")
    arm_stiffness: float = param(3000.0, lo=1.0, unit="N m/rad", doc="LWR joint PD stiffness (mount='lwr')")
    arm_damping: float = param(150.0, lo=0.0, unit="N m s/rad", doc="LWR joint PD damping")
    contact_stop_force: float = param(2.0, lo=0.0, lo_open=True, unit="N",
                                      doc="a hand-link contact above this stops a guarded motion")
    squeeze: float = param(0.25, lo=0.0, hi=1.5, unit="rad", doc="closing targets beyond the contact configuration")
    approach_time: float = param(1.0, lo=0.05, unit="s", doc="pre-grasp -> grasp along the approach waypoints")
    close_time: float = param(0.8, lo=0.05, unit="s", doc="closing the fingers onto the grasp")
    lift_height: float = param(0.10, lo=0.01, hi=0.5, unit="m", doc="raise after closing")
    lift_time: float = param(1.5, lo=0.1, unit="s", doc="duration of the lift")
    hold_time: float = param(10.0, lo=0.0, unit="s", doc="A.3 Sec. 5.2: 'raise the object and hold it for 10 seconds'")
    settle_time: float = param(0.3, lo=0.0, unit="s", doc="object settling on the table before the hand moves")
    held_fraction: float = param(0.5, lo=0.05, hi=1.0, doc="success: object still above table_z + this x lift_height")
    max_start_penetration: float = param(0.004, lo=0.0, unit="m", doc="hand-object overlap tolerated at the pre-grasp")
    pregrasp_backoff: tuple = param((1.0, 1.5, 2.0, 3.0), each=True, lo=1.0, nonempty=True,
                                    doc="pre-grasp distances tried, in units of the learned one, until the hand is clear")

    @classmethod
    def fast(cls) -> "HandPhysics":
        return cls(hold_time=2.0)


# ----------------------------------------------------------------------------- URDFs
def floating_hand_urdf() -> str:
    """The hand behind six virtual joints (x, y, z, rx, ry, rz) on a fixed ``float_root`` link.

    The virtual links carry token masses (PhysX needs one); the joint names sort in chain order
    so the articulation's joint order is the chain's.
    """
    b = URDFBuilder()
    tiny = 0.05
    b.link("float_root", mass=tiny, inertia=sphere_inertia(tiny, 0.01))
    parent = "float_root"
    for i, jn in enumerate(FLOAT_JOINTS):
        child = f"float_l{i}"
        b.link(child, mass=tiny, inertia=sphere_inertia(tiny, 0.01))
        kind = "prismatic" if i < 3 else "revolute"
        axis = np.eye(3)[i % 3]
        lim = 2.0 if i < 3 else math.pi
        b.joint(jn, kind, parent, child, axis=axis, lower=-lim, upper=lim, effort=1e3, velocity=10.0)
        parent = child
    hand = dlr_hit_urdf_fragment(HAND_PREFIX, parent_link=parent)
    return robot_xml("floating_dlr_hit", b.fragment(), hand)


def lwr_hand_urdf() -> str:
    """KUKA LWR 4+ with the hand on its flange (palm y along the flange z)."""
    from pacman_lab.robots.lwr import lwr_urdf_fragment

    arm = lwr_urdf_fragment("arm_")
    hand = dlr_hit_urdf_fragment(HAND_PREFIX, parent_link="arm_7_link", origin_rpy=FLANGE_TO_PALM_RPY)
    return robot_xml("lwr_dlr_hit", arm, hand)


def _euler_xyz(R: np.ndarray) -> np.ndarray:
    """Angles (a, b, c) with R = Rx(a) Ry(b) Rz(c) (the virtual joints' order)."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(R).as_euler("XYZ")


def _rot_xyz(a: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_euler("XYZ", a).as_matrix()


# ----------------------------------------------------------------------------- the simulator
class DexterousSim:
    """A headless scene: table (top at ``table_z``), optionally an object, the hand.

    Parameters
    ----------
    obj : a ``KitchenObject`` or ``None``; ``obj_pose``: its 4x4 pose in the world.
    ref_wrist : 4x4 wrist pose the floating mount's root frame is placed at (the virtual joints
        then stay near zero); default: identity at 0.3 m above the table.
    mount : ``"floating"`` or ``"lwr"``.
    parts : collision parts of the object (default ``obj.collision_parts()``).
    """

    def __init__(self, obj=None, obj_pose=None, physics: HandPhysics | None = None, *, table_z: float = 0.0,
                 ref_wrist=None, mount: str = "floating", parts=None, seed: int = 0,
                 table_size=(0.8, 0.8)):
        from pacman_lab.sim.scene import add_table, load_urdf, make_scene

        if mount not in ("floating", "lwr"):
            raise ValueError(f"DexterousSim: mount must be 'floating' or 'lwr', got {mount!r}")
        self.physics = physics or HandPhysics()
        self.mount = mount
        self.table_z = float(table_z)
        ph = self.physics
        self.scene = make_scene(dt=ph.dt, ground_z=None, seed=seed, static_friction=ph.friction,
                                dynamic_friction=ph.friction)
        self.table = add_table(self.scene, size=table_size, top_z=self.table_z)
        self.obj = None
        if obj is not None:
            from pacman_lab.objects.sapien_actor import build_object_actor

            self.obj = build_object_actor(self.scene, obj, np.asarray(obj_pose, float), ph.friction,
                                          name="object", parts=parts)
        if mount == "floating":
            self.ref_wrist = np.eye(4) if ref_wrist is None else np.asarray(ref_wrist, float).copy()
            if ref_wrist is None:
                self.ref_wrist[2, 3] = self.table_z + 0.3
            self.urdf = floating_hand_urdf()
            self.robot = load_urdf(self.scene, self.urdf, fix_root_link=True, root_pose=self.ref_wrist)
        else:
            from pacman_lab.robots.kinematics import build_kinematics

            base = np.eye(4)
            base[:3, 3] = np.asarray(LWR_BASE) + np.array([0.0, 0.0, self.table_z])
            self.ref_wrist = base
            self.urdf = lwr_hand_urdf()
            self.robot = load_urdf(self.scene, self.urdf, fix_root_link=True, root_pose=base)
            self.kin = build_kinematics(self.urdf, root_pose=base)
        self.joints = {j.get_name(): j for j in self.robot.get_active_joints()}
        self._jidx = {n: i for i, n in enumerate(self.joints)}
        self.hand_idx = np.array([self._jidx[n] for n in HAND_JOINTS])
        self.links = {l.get_name(): l for l in self.robot.get_links()}
        self.hand_links = [n for n in self.links if n.startswith(HAND_PREFIX) and n.endswith(HAND_LINK_SUFFIXES)]
        for l in self.robot.get_links():
            l.set_disable_gravity(True)  # perfect gravity compensation of the robot
        from pacman_lab.sim.scene import set_self_collisions

        set_self_collisions(self.robot, False)  # finger-finger and finger-palm contacts are not modelled
        self._setup_drives()
        self.time = 0.0

    # ------------------------------------------------------------------ drives
    def _setup_drives(self) -> None:
        ph = self.physics
        for n, j in self.joints.items():
            if n in FLOAT_JOINTS:
                lin = n in FLOAT_JOINTS[:3]
                j.set_drive_properties(ph.wrist_stiffness if lin else ph.wrist_rot_stiffness,
                                       ph.wrist_damping if lin else ph.wrist_rot_damping,
                                       ph.wrist_force_limit if lin else ph.wrist_force_limit / 5, "force")
            elif n.startswith("arm_"):
                j.set_drive_properties(ph.arm_stiffness, ph.arm_damping, 500.0, "force")
            elif n in ACTUATED:
                kind = n.split("_")[-2]
                j.set_drive_properties(ph.finger_stiffness, ph.finger_damping, EFFORT[kind], "force")
            else:  # distal joints: the mimic tendon drives them; no drive stiffness
                j.set_drive_properties(0.0, ph.finger_damping, 0.0, "force")

    def _wrist_joint_values(self, wrist_T: np.ndarray) -> np.ndarray:
        L = np.linalg.inv(self.ref_wrist) @ np.asarray(wrist_T, float)
        return np.r_[L[:3, 3], _euler_xyz(L[:3, :3])]

    def arm_ik(self, wrist_T: np.ndarray, q0: np.ndarray | None = None, restarts: int = 4):
        """LWR joint angles putting the palm frame at ``wrist_T`` (Pinocchio IK, mount='lwr');
        returns an ``IKResult`` (``success`` False when the pose is out of reach)."""
        from pacman_lab.robots.kinematics import solve_ik

        if self.mount != "lwr":
            raise ValueError("arm_ik needs mount='lwr'")
        q0 = self.robot.get_qpos() if q0 is None else q0
        arm = [n for n in self.kin.joint_names if n.startswith("arm_")]
        return solve_ik(self.kin, HAND_PREFIX + "palm_link", wrist_T, q0, joints=arm, restarts=restarts,
                        tol_position=1e-3, tol_rotation=1e-2, max_iters=200)

    def set_targets(self, wrist=None, hand=None, arm=None) -> None:
        """Drive targets: ``wrist`` a 4x4 pose (floating mount), ``arm`` 7 joint angles (lwr),
        ``hand`` a 20-vector (HAND_JOINTS order; distal entries ignored: the tendon couples them)."""
        if wrist is not None:
            if self.mount != "floating":
                raise ValueError("set_targets(wrist=...) needs mount='floating'; use arm_ik for the LWR")
            for n, v in zip(FLOAT_JOINTS, self._wrist_joint_values(wrist)):
                self.joints[n].set_drive_target(float(v))
        if arm is not None:
            for k, v in enumerate(arm):
                self.joints[f"arm_{k}_joint"].set_drive_target(float(v))
        if hand is not None:
            for n, v in zip(HAND_JOINTS, np.asarray(hand, float)):
                if n in ACTUATED:
                    self.joints[n].set_drive_target(float(v))

    def teleport(self, wrist=None, hand=None, arm=None) -> None:
        """Set the configuration (and the matching drive targets) at once, velocities zero."""
        q = np.asarray(self.robot.get_qpos(), float).copy()
        if wrist is not None:
            for n, v in zip(FLOAT_JOINTS, self._wrist_joint_values(wrist)):
                q[self._jidx[n]] = v
        if arm is not None:
            for k, v in enumerate(arm):
                q[self._jidx[f"arm_{k}_joint"]] = v
        if hand is not None:
            q[self.hand_idx] = np.asarray(hand, float)
        self.robot.set_qpos(q.astype(np.float32))
        self.robot.set_qvel(np.zeros_like(q, dtype=np.float32))
        self.set_targets(wrist=wrist, hand=hand, arm=arm)

    # ------------------------------------------------------------------ state
    def step(self, n: int = 1) -> None:
        for _ in range(int(n)):
            self.scene.step()
        self.time += n * self.physics.dt

    def hand_q(self) -> np.ndarray:
        """Current 20-vector of hand joint angles (HAND_JOINTS order)."""
        return np.asarray(self.robot.get_qpos(), float)[self.hand_idx]

    def wrist_pose(self) -> np.ndarray:
        """World pose (4x4) of the palm frame."""
        return np.asarray(self.links[HAND_PREFIX + "palm_link"].get_entity_pose().to_transformation_matrix(), float)

    def object_pose(self) -> np.ndarray:
        return np.asarray(self.obj.get_pose().to_transformation_matrix(), float)

    def link_contact_forces(self, other: str | None = None) -> dict[str, float]:
        """|sum of contact forces| (N) on every hand link this step, against ``other`` (an entity
        name: ``"object"``, ``"table"``) or anything but the robot itself; links without contact
        get 0. This is A.4's tactile signal."""
        from pacman_lab.sim.contacts import contacts_between, forces_by_link

        hand = set(self.hand_links)
        sel = (lambda n: n not in hand and not n.startswith(("float_", "arm_"))) if other is None else other
        pts = contacts_between(self.scene, hand, sel)
        f = forces_by_link(pts)
        return {n: float(np.linalg.norm(f[n])) if n in f else 0.0 for n in self.hand_links}

    def max_penetration(self, other: str = "object") -> float:
        """Deepest overlap (m, >= 0) between a hand link and ``other`` (near misses included)."""
        hand = set(self.hand_links)
        deepest = 0.0
        for c in self.scene.get_contacts():
            n0, n1 = (b.entity.name for b in c.bodies)
            if (n0 in hand and n1 == other) or (n1 in hand and n0 == other):
                for p in c.points:
                    deepest = max(deepest, -float(p.separation))
        return deepest

    # ------------------------------------------------------------------ motions
    def move(self, wrist=None, hand=None, arm=None, duration: float = 1.0, *, stop_on_contact: bool = False,
             stop_force: float | None = None, check_every: int = 5) -> dict:
        """Linear interpolation of the drive targets from the current targets to the given ones
        over ``duration`` (s; wrist: position lerp, rotation slerp).

        ``stop_on_contact``: a guarded move; when any hand link's contact force exceeds
        ``stop_force`` (default ``HandPhysics.contact_stop_force``) the targets freeze at the
        current configuration and the move returns. Returns ``{"stopped": bool, "time": s,
        "forces": {link: N} at the stop or the end}``.
        """
        from scipy.spatial.transform import Rotation, Slerp

        n = max(1, int(round(duration / self.physics.dt)))
        thr = self.physics.contact_stop_force if stop_force is None else float(stop_force)
        tgt0 = np.array([j.get_drive_target()[0] if np.ndim(j.get_drive_target()) else j.get_drive_target()
                         for j in self.joints.values()], float)
        if wrist is not None:
            w0 = self.ref_wrist @ _pose_from_joint_values(tgt0[[self._jidx[n_] for n_ in FLOAT_JOINTS]])
            slerp = Slerp([0, 1], Rotation.from_matrix(np.stack([w0[:3, :3], np.asarray(wrist)[:3, :3]])))
        h0 = tgt0[self.hand_idx]
        a0 = tgt0[[self._jidx[f"arm_{k}_joint"] for k in range(7)]] if arm is not None else None
        forces = {}
        for i in range(1, n + 1):
            s = i / n
            kw = {}
            if wrist is not None:
                T = np.eye(4)
                T[:3, :3] = slerp(s).as_matrix()
                T[:3, 3] = (1 - s) * w0[:3, 3] + s * np.asarray(wrist)[:3, 3]
                kw["wrist"] = T
            if hand is not None:
                kw["hand"] = (1 - s) * h0 + s * np.asarray(hand, float)
            if arm is not None:
                kw["arm"] = (1 - s) * a0 + s * np.asarray(arm, float)
            self.set_targets(**kw)
            self.step()
            if stop_on_contact and i % check_every == 0:
                forces = self.link_contact_forces()
                if max(forces.values(), default=0.0) > thr:
                    self.hold_here(wrist=wrist is not None, arm=arm is not None)
                    return {"stopped": True, "time": i * self.physics.dt, "forces": forces}
        return {"stopped": False, "time": n * self.physics.dt, "forces": forces or self.link_contact_forces()}

    def hold_here(self, wrist: bool = True, arm: bool = True) -> None:
        """Freeze the wrist (or arm) targets at the current configuration."""
        q = np.asarray(self.robot.get_qpos(), float)
        for n, j in self.joints.items():
            if (wrist and n in FLOAT_JOINTS) or (arm and n.startswith("arm_")):
                j.set_drive_target(float(q[self._jidx[n]]))

    def close_fingers(self, q_target: np.ndarray, duration: float, stop_on_contact: bool = True,
                      stop_force: float | None = None) -> np.ndarray:
        """Move every finger towards ``q_target`` (20-vector); with ``stop_on_contact`` a finger
        whose links touch the object with more than ``stop_force`` stops advancing (its target is
        frozen at its current angles). Returns the final 20-vector."""
        n = max(1, int(round(duration / self.physics.dt)))
        thr = self.physics.contact_stop_force if stop_force is None else float(stop_force)
        q0 = self.hand_q()
        q_target = np.asarray(q_target, float)
        frozen = {}
        fingers = ("thumb", "index", "middle", "ring", "little")
        for i in range(1, n + 1):
            s = i / n
            tgt = (1 - s) * q0 + s * q_target
            if stop_on_contact and i % 5 == 0:
                forces = self.link_contact_forces("object")
                qn = self.hand_q()
                for fi, f in enumerate(fingers):
                    if f not in frozen and max(forces.get(f"{HAND_PREFIX}{f}_{s_}", 0.0) for s_ in HAND_LINK_SUFFIXES[1:]) > thr:
                        frozen[f] = qn[4 * fi:4 * fi + 4].copy()
            for fi, f in enumerate(fingers):
                if f in frozen:
                    tgt[4 * fi:4 * fi + 4] = frozen[f]
            self.set_targets(hand=tgt)
            self.step()
            if len(frozen) == 5:
                break
        return self.hand_q()


def _pose_from_joint_values(v: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = _rot_xyz(np.asarray(v[3:], float))
    T[:3, 3] = v[:3]
    return T


# ----------------------------------------------------------------------------- the trial
def grasp_trial(obj, obj_pose, wrist_T, q, pregrasp_wrist, pregrasp_q=None, approach=None,
                physics: HandPhysics | None = None, table_z: float = 0.0, parts=None, seed: int = 0,
                record: bool = False) -> dict:
    """Execute one grasp on ``obj`` at ``obj_pose`` (A.3 Sec. 5.2) and report whether it holds.

    Phases: (1) the object settles on the table; (2) the hand is placed at the pre-grasp
    (``pregrasp_wrist``, ``pregrasp_q``), or further back along the approach line
    (``pregrasp_backoff``) if it overlaps the object by more than ``max_start_penetration``
    (no clear start: outcome "pregrasp_collision"); (3) the approach trajectory through
    ``approach`` = [(wrist 4x4, q 20-vector), ...] (the learned one, from the training
    demonstration), then to ``wrist_T``, guarded: the wrist stops on contact; (4) closing onto
    ``q``, every flexion joint that closes then driven ``squeeze`` rad beyond it, so that the
    compliant drives press with their force limits;
    (5) lift by ``lift_height``; (6) hold ``hold_time`` s. Success: the object is still above
    ``table_z + held_fraction * lift_height`` and touches the hand.

    Returns a JSON-friendly dict: ``outcome`` ("held", "dropped", "pregrasp_collision"),
    ``success``, object rise (m), contact links at the end, per-phase timings and, with
    ``record``, a list of meshcat frames (``{"t", "wrist", "q", "object"}``).
    """
    ph = physics or HandPhysics()
    wrist_T = np.asarray(wrist_T, float)
    q = np.asarray(q, float)
    pre_w = np.asarray(pregrasp_wrist, float)
    pre_q = np.asarray(pregrasp_q if pregrasp_q is not None else (approach[0][1] if approach else np.zeros(20)), float)
    sim = DexterousSim(obj, obj_pose, ph, table_z=table_z, ref_wrist=wrist_T, parts=parts, seed=seed)
    frames = []

    def snap():
        if record:
            frames.append({"t": sim.time, "wrist": sim.wrist_pose().tolist(), "q": sim.hand_q().tolist(),
                           "object": sim.object_pose().tolist()})

    # the hand waits far above while the object settles, then appears at the pre-grasp
    far = pre_w.copy()
    far[2, 3] += 1.0
    sim.teleport(wrist=far, hand=pre_q)
    sim.step(int(round(ph.settle_time / ph.dt)))
    z0 = sim.object_pose()[2, 3]
    # the pre-grasp, or further back along the same line when it overlaps the object (a stand-in
    # for the paper's path planner to a collision-free pre-grasp, Sec. 5.2)
    back = pre_w[:3, 3] - wrist_T[:3, 3]
    for k in ph.pregrasp_backoff:
        start = pre_w.copy()
        start[:3, 3] += (k - 1.0) * back
        sim.teleport(wrist=start, hand=pre_q)
        sim.step(1)
        pen = sim.max_penetration("object")
        if pen <= ph.max_start_penetration:
            break
    snap()
    out = {"outcome": None, "success": False, "start_penetration": pen, "pregrasp_backoff": float(k)}
    if pen > ph.max_start_penetration:
        out.update(outcome="pregrasp_collision", rise=0.0, contact_links=[])
        if record:
            out["frames"] = frames
        return out
    # approach: through the learned waypoints, wrist guarded
    way = ([(pre_w, None)] if k != 1.0 else []) + list(approach or []) + [(wrist_T, None)]
    per = ph.approach_time / max(1, len(way))
    stopped = False
    for w, qa in way:
        hq = pre_q if qa is None and w is pre_w else (None if qa is None else np.minimum(np.asarray(qa, float), q))
        r = sim.move(wrist=w, hand=hq, duration=per, stop_on_contact=True)
        snap()
        if r["stopped"]:
            stopped = True
            break
    # close: onto q, then squeeze beyond it along the closing direction
    # every flexion joint that closed on the way to q is driven ``squeeze`` rad beyond it: with the
    # stiff finger drives the PD torque saturates at the joint's force limit (the hand's ~10 N
    # fingertip force) until a finger has moved most of that angle; abduction and the fingers
    # left open hold where they are
    lo, hi = _hand_limits()
    flex = np.array([not n.endswith("abd_joint") for n in HAND_JOINTS])
    closing = flex & (q - pre_q > 1e-3)
    q_close = np.clip(np.where(closing, q + ph.squeeze, q), lo, hi)
    sim.move(hand=q_close, duration=ph.close_time)
    sim.step(int(round(0.3 / ph.dt)))
    snap()
    touching_before = [n for n, f in sim.link_contact_forces("object").items() if f > 0]
    # lift, then hold
    up = sim.wrist_pose()
    sim.hold_here(wrist=True, arm=False)
    up_t = up.copy()
    up_t[2, 3] += ph.lift_height
    sim.move(wrist=up_t, duration=ph.lift_time)
    snap()
    n_hold = int(round(ph.hold_time / ph.dt))
    chunk = max(1, int(round(0.5 / ph.dt)))
    done = 0
    while done < n_hold:
        k = min(chunk, n_hold - done)
        sim.step(k)
        done += k
        snap()
    rise = float(sim.object_pose()[2, 3] - z0)
    forces = sim.link_contact_forces("object")
    links = sorted(n for n, f in forces.items() if f > 0)
    held = rise > ph.held_fraction * ph.lift_height and bool(links)
    out.update(outcome="held" if held else "dropped", success=bool(held), rise=rise, contact_links=links,
               contact_links_closed=sorted(touching_before), approach_stopped=stopped,
               final_q=sim.hand_q().tolist(), sim_time=sim.time)
    if record:
        out["frames"] = frames
    return out


def _hand_limits() -> tuple[np.ndarray, np.ndarray]:
    from pacman_lab.robots.dlr_hit import LIMITS

    lo = np.array([math.radians(LIMITS[n.split("_")[-2]][0]) for n in HAND_JOINTS])
    hi = np.array([math.radians(LIMITS[n.split("_")[-2]][1]) for n in HAND_JOINTS])
    return lo, hi


def hand_limits() -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of the 20 hand joints (rad, HAND_JOINTS order)."""
    return _hand_limits()


def surface_patch_parts(mesh, n_patches: int = 96, thickness: float = 0.004, seed: int = 0) -> list:
    """Convex collision parts for a thin-shelled scan: the surface cut into ``n_patches`` patches
    (k-means on the face centroids), each patch thickened by ``thickness`` (m) against its
    normals and replaced by its convex hull.

    Why not coacd here: the kitchenware scans are open, thin shells. At the chapter-scale budget
    (~40 scans in minutes) coacd must run coarse, and its coarse remeshing fills cavities (a
    24 cm bowl at threshold 0.08: 13 parts holding 42 % of the points sampled inside its
    cavity, so a thumb inside the rim hits a wall that is not there). A patch hull errs by the
    patch's sagitta, L^2 / (8 R) for a patch of size L on a radius R: ~1.5 mm for 96 patches on a
    mug. Returns ``trimesh.Trimesh`` hulls in the mesh's frame.
    """
    import trimesh
    from scipy.cluster.vq import kmeans2

    C = np.asarray(mesh.triangles_center)
    k = int(min(n_patches, len(C)))
    rng = np.random.default_rng(seed)
    init = C[rng.choice(len(C), k, replace=False)]
    _, lab = kmeans2(C, init, minit="matrix", iter=20, seed=seed)
    F = np.asarray(mesh.faces)
    V = np.asarray(mesh.vertices)
    N = np.asarray(mesh.vertex_normals)
    parts = []
    for i in range(k):
        vid = np.unique(F[lab == i])
        if len(vid) < 3:
            continue
        P = np.concatenate([V[vid], V[vid] - thickness * N[vid]])
        try:
            h = trimesh.convex.convex_hull(P)
        except Exception:  # a degenerate (flat, collinear) patch
            continue
        if h.volume > 1e-9:
            parts.append(h)
    return parts
