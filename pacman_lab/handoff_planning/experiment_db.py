"""The experiment database of A.6 Sec. VI-B: a cylinder, top/side/bottom grasps for the left
hand, the right hand and the table, transitions where both grasps fit at once.

* Hand grasps are *synthesised in simulation* (Sec. III-B: "we use simulated synthesis of the
  grasps as in [12]"), with the SoftHand trial harness of A.1
  (:func:`pacman_lab.softhand_grasping.trial.simulate_grasp`: the hand closes by its synergy on
  the object resting on a support, then the support is removed; stable = the object stays).
  A candidate is a palm pose of :func:`builders.hand_grasp_pose`: ``top`` (palm on the top
  face), ``side`` (palm on the side, fingers round the circumference), ``bottom`` (palm on the
  bottom face), at a few azimuths about the axis. The harness simulates a right hand; a left
  grasp is the same palm pose for the mirrored hand (the cylinder is symmetric).
  The database stores the approach trajectory, the synergy trajectory, the measured final
  in-hand object pose and a quality in [0, 1] (ours: from the object's drift during the
  hold phase).
* Table grasps are the three resting poses (upright = ``bottom``, upside down = ``top``,
  lying = ``side``).
* Transitions (Sec. III-D): kept only if the two end-effectors do not collide while both hold
  the object: two closed hands (finger angles from the simulation) against each other, or a
  hand against the table half-space, checked with coal on the hands' collision primitives.
"""
from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from pacman_lab.core.interface import ParamGroup, param

from . import builders
from .builders import CYLINDER_HEIGHT, CYLINDER_RADIUS, LEFT, RIGHT, TABLE, make_grasp
from .database import Database, EndEffector, ObjectRecord, Snapshot, Transition, Workspace, fill

KINDS = ("top", "side", "bottom")
CYLINDER_MASS = 0.25  # kg (ours; Sec. VI-B gives no mass)
TABLE_PENETRATION_TOL = 0.002  # m a hand may press into the table plane
HAND_HAND_CLEARANCE = 0.0  # m


def cylinder_object_model(radius: float = CYLINDER_RADIUS, height: float = CYLINDER_HEIGHT, mass: float = CYLINDER_MASS,
                          sections: int = 24):
    """The cylinder as the A.1 trial harness wants it (one convex part, frame at the centre)."""
    from pacman_lab.softhand_grasping.trial import ObjectModel

    a = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    ring = np.column_stack([radius * np.cos(a), radius * np.sin(a)])
    # the harness's support plane is z = 0 of the object frame: base at z = 0 (as A.1's objects)
    v = np.vstack([np.column_stack([ring, np.zeros(sections)]),
                   np.column_stack([ring, np.full(sections, height)])]).astype(np.float32)
    Ixx = mass * (3 * radius**2 + height**2) / 12
    return ObjectModel("cylinder", [v], mass, np.array([0.0, 0.0, height / 2]), np.diag([Ixx, Ixx, mass * radius**2 / 2]))


def _translate_z(dz: float) -> np.ndarray:
    T = np.eye(4)
    T[2, 3] = dz
    return T


# Object axis distance along the fingers from the palm origin (palm frame z) for a hand grasp.
# builders.PALM_DEPTH (7.5 cm, "near the knuckles") puts the axis 2 cm *behind* the finger
# bases (z 9.4-10.1 cm in the SoftHand description, CentroEPiaggio/pisa-iit-soft-hand): closing fingers then meet the can with their tips
# only and push it over. Measured with the A.1 harness (7 x 16 cm, 0.25 kg cylinder, palm
# 5 mm off, synthesis_physics()), status at depth d:
#   side: 7.5 ejected (tipped), 9.0 ejected, 10.5 ejected, 11.0-13.0 stable (drift 3.6-5.8
#         cm while the fingers settle, synergy 10.9-11.6, 5 links touching), 14.0 dropped;
#   top:  7.5 dropped, 10.0 dropped, 12.0 and 14.0 stable (drift 0.4-1.2 cm, 4-5 links).
# So the can sits in front of the proximal phalanges, as in a human power grasp; we take the
# middle of each stable band.
# A finer side scan (third session; drift over the 5 s trial, az 90, palm offset along the can's
# axis, right hand, negative = away from the thumb): at axial 0, depth 12.0 / 13.0 / 13.5 cm
# 3.8 / 2.4 / 2.5 cm; at -1 to -3 cm, depth 12.5-13.5 cm 1.2-2.1 cm; +2 cm 4-6.5 cm; depth 14
# cm mostly dropped. Synthesising the least-drift side grasps (0.95-1.21 cm) made Exp 2 worse
# (the right pick pushed the lying can 2.9 instead of 2.3 cm and the first put-down lost it:
# 29.6 cm final against 3.7 cm): the harness holds the can upright with the hand-support
# contact disabled, so its drift does not rank grasps of a can lying on a table. Kept at 12 cm.
GRASP_DEPTH = {"side": 0.12, "top": 0.13}  # m


def _depth_shift(kind: str) -> np.ndarray:
    """Palm-frame translation that moves the object axis from PALM_DEPTH to GRASP_DEPTH."""
    S = np.eye(4)
    S[2, 3] = -(GRASP_DEPTH[kind] - builders.PALM_DEPTH)
    return S


FLIP = builders.frame([1, 0, 0], [0, 0, -1], [0, 0, 0])  # the cylinder's end-over-end symmetry


@dataclass
class SynthesisResult:
    kind: str
    azimuth: float
    T_palm: np.ndarray  # palm link pose in the object frame (start of the trial)
    stable: bool
    status: str
    q_final: np.ndarray  # 33 finger angles (SoftHand.joint_names order)
    synergy: float
    T_obj_in_palm: np.ndarray  # measured final object pose in the palm frame
    drift: float  # m the object moved in the hand over the trial
    wall_time: float


def synthesis_physics(sr_joints: str = "twin"):
    """The A.1 harness settings the experiment database's grasps are synthesised with.

    Vito's hands are by default the twin SR-joint SoftHand (33 joints), so a grasp is
    synthesised on that model, with the settings the handoff experiments were tuned on: no
    armature, dt 1/500 s, 20 iterations and the solver's body velocity for the stability test.
    A.1's own defaults (single SR joints, armature, 1/250 s) changed after that; see
    ``PhysicsParams``. ``sr_joints="single"`` gives A.1's defaults."""
    from pacman_lab.softhand_grasping.physics import PhysicsParams

    if sr_joints == "single":
        return PhysicsParams(sr_joints="single")
    return PhysicsParams(sr_joints="twin", joint_armature=0.0, dt=1.0 / 500.0, solver_position_iterations=20,
                         speed_window=0.0)


def synthesise_grasp(kind: str, azimuth: float, physics=None) -> SynthesisResult:
    """One simulated grasp trial (A.1 harness) for a candidate palm pose (``physics``: a
    ``PhysicsParams``, default :func:`synthesis_physics`).

    The harness's object rests on a support at its base; a ``bottom`` grasp (palm under the
    bottom face) is therefore simulated as the ``top`` grasp of the cylinder turned end over
    end (the cylinder is symmetric under that flip) and mapped back."""
    from pacman_lab.robots.softhand import GRASP_FRAME_IN_PALM
    from pacman_lab.softhand_grasping.trial import simulate_grasp

    sim_kind = "top" if kind == "bottom" else kind
    T_palm = builders.hand_grasp_pose(sim_kind, azimuth) @ _depth_shift(sim_kind)  # object-centre frame
    base = _translate_z(CYLINDER_HEIGHT / 2)  # centre frame in the harness's base frame
    out = simulate_grasp(cylinder_object_model(), base @ T_palm @ GRASP_FRAME_IN_PALM, physics or synthesis_physics())
    T_obj = (np.asarray(out.object_pose_final, float) if out.object_pose_final else np.eye(4)) @ base
    T_obj_in_palm = np.linalg.inv(base @ T_palm) @ T_obj
    if kind == "bottom":
        T_palm = FLIP @ T_palm
        T_obj_in_palm = T_obj_in_palm @ np.linalg.inv(FLIP)
    return SynthesisResult(kind, azimuth, T_palm, bool(out.stable), out.status, np.asarray(out.q_final, float),
                           float(out.synergy), T_obj_in_palm, float(out.object_displacement), float(out.wall_time))


class HandGeometry:
    """Collision primitives of a SoftHand at a given finger configuration (coal)."""

    def __init__(self, side: str, sr_joints: str = "twin"):
        import pinocchio as pin

        from pacman_lab.robots.kinematics import build_kinematics
        from pacman_lab.robots.softhand import SoftHand, softhand_urdf

        self.side = side
        self.hand = SoftHand(side, sr_joints=sr_joints)
        urdf = softhand_urdf(side, sr_joints=sr_joints)
        self.kin = build_kinematics(urdf)
        self.gm = pin.buildGeomFromUrdfString(self.kin.model, urdf, pin.COLLISION)
        self.gd = pin.GeometryData(self.gm)
        self.palm = f"{self.hand.prefix}palm_link"

    def shapes(self, T_palm_world: np.ndarray, q_by_name: dict[str, float] | None = None):
        """[(coal geometry, coal.Transform3s)] with the palm at ``T_palm_world``."""
        import coal
        import pinocchio as pin

        q = np.zeros(self.kin.nq)
        for n, v in (q_by_name or {}).items():
            if n in self.kin.joint_names:
                q[self.kin.joint_index(n)] = v
        T_root = T_palm_world @ np.linalg.inv(self.kin.frame_pose(q, self.palm))
        pin.updateGeometryPlacements(self.kin.model, self.kin.data, self.gm, self.gd, q)
        out = []
        for g, M in zip(self.gm.geometryObjects, self.gd.oMg):
            T = T_root @ M.homogeneous
            out.append((g.geometry, coal.Transform3s(T[:3, :3].copy(), T[:3, 3].copy())))
        return out

    def finger_q(self, q_full_right_order: np.ndarray) -> dict[str, float]:
        """Map a right-hand trial's angles (33 or 19, ``hand_`` prefix order) to this hand's joint names."""
        from pacman_lab.robots.softhand import SoftHand

        src = SoftHand("right", prefix="hand_", sr_joints=self.hand.sr_joints)
        return {n.replace("hand_", self.hand.prefix, 1): float(v) for n, v in zip(src.joint_names, q_full_right_order)}


def shapes_collide(A, B, clearance: float = 0.0) -> bool:
    import coal

    req = coal.CollisionRequest()
    req.security_margin = clearance
    for ga, ta in A:
        for gb, tb in B:
            res = coal.CollisionResult()
            if coal.collide(ga, ta, gb, tb, req, res):
                return True
    return False


def table_penetration(A, T_table: np.ndarray) -> float:
    """Deepest point of the shapes below the table plane (m; 0 if all above)."""
    import coal

    half = coal.Box(4.0, 4.0, 2.0)
    T = T_table.copy()
    T[:3, 3] = T_table[:3, 3] - T_table[:3, 2] * (1.0 + TABLE_PENETRATION_TOL)
    tf = coal.Transform3s(T[:3, :3].copy(), T[:3, 3].copy())
    req = coal.CollisionRequest()
    for g, t in A:
        res = coal.CollisionResult()
        if coal.collide(g, t, half, tf, req, res):
            return float(TABLE_PENETRATION_TOL + max(-c.penetration_depth for c in res.getContacts()) if res.getContacts() else TABLE_PENETRATION_TOL)
    return 0.0


@dataclass(frozen=True)
class ExperimentDBParams(ParamGroup):
    """The experiment database's grasp synthesis (Sec. VI-B)."""

    # pi/2 puts a side grasp opposite the table when the cylinder lies down
    azimuths: tuple[float, ...] = param((np.pi / 2, 3 * np.pi / 2, 0.0, np.pi), lo=-2 * np.pi, hi=2 * np.pi,
                                        each=True, nonempty=True, integer=False, unit="rad",
                                        doc="hand azimuths about the object axis, per grasp kind")
    kinds: tuple[str, ...] = param(KINDS, choices=KINDS, each=True, nonempty=True, doc="grasp kinds synthesised")
    # False keeps every geometric candidate with the trial's verdict in its quality (with
    # GRASP_DEPTH the A.1 harness holds every side and top candidate; at PALM_DEPTH none)
    require_stable: bool = param(False, choices=(False, True),
                                 doc="keep only grasps the simulated trial found stable (the paper's synthesis)")
    sr_joints: str = param("twin", choices=("twin", "single"),
                           doc="the SoftHand model the grasps are synthesised and checked with")


def experiment_snapshot(params: ExperimentDBParams = ExperimentDBParams(), synth: list[SynthesisResult] | None = None,
                        progress: bool = False):
    """Build the experiment database in memory; returns (snapshot, report dict)."""
    from .robot import WORKSPACES, WS_X

    s = Snapshot()
    s.objects[1] = ObjectRecord(1, "cylinder", None, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))
    s.end_effectors = {TABLE: EndEffector(TABLE, "Table", False), LEFT: EndEffector(LEFT, "LeftHand", True),
                       RIGHT: EndEffector(RIGHT, "RightHand", True)}
    for w, (name, yr) in WORKSPACES.items():
        s.workspaces[w] = Workspace(w, name, builders.workspace_polygon(yr, WS_X))
    s.adjacency = {(1, 2), (2, 3)}
    # as in the original database (CentroEPiaggio/grasp_db); not re-derived (no capability map): the workspaces were placed where the IK succeeds
    s.reachability = {TABLE: {1, 2, 3}, LEFT: {1, 2}, RIGHT: {2, 3}}

    if synth is None:
        synth = []
        done = {}
        for kind in params.kinds:
            for az in params.azimuths:
                key = ("top" if kind == "bottom" else kind, az)
                if kind == "bottom" and key in done:  # same trial as the top grasp (end-over-end symmetry)
                    r0 = done[key]
                    synth.append(dataclasses.replace(r0, kind="bottom", T_palm=FLIP @ r0.T_palm,
                                                     T_obj_in_palm=r0.T_obj_in_palm @ np.linalg.inv(FLIP), wall_time=0.0))
                else:
                    synth.append(synthesise_grasp(kind, az, synthesis_physics(params.sr_joints)))
                    done[key] = synth[-1]
                if progress:
                    r = synth[-1]
                    print(f"  synthesised {kind:6s} az {np.rad2deg(az):5.0f} deg: {r.status} ({r.wall_time:.1f} s)")
    gid = 1
    table_ids = {}
    for kind in KINDS:
        s.grasps[gid] = make_grasp(gid, TABLE, f"{kind.capitalize()}Table", builders.table_grasp_pose(kind), False)
        table_ids[gid] = kind
        gid += 1
    hand_ids: dict[int, SynthesisResult] = {}
    for ee, side in ((LEFT, "Left"), (RIGHT, "Right")):
        for r in synth:
            if params.require_stable and not r.stable:
                continue
            # quality: 1 - drift/2 cm for a stable trial, the floor 0.05 for a failed one
            quality = float(np.clip(1.0 - r.drift / 0.02, 0.05, 1.0)) if r.stable else 0.05
            syn = np.linspace(0.0, r.synergy, 5)
            g = make_grasp(gid, ee, f"{r.kind.capitalize()}{side}Hand@{np.rad2deg(r.azimuth):.0f}", r.T_palm, True,
                           synergy=syn, quality=quality)
            # the stored final in-hand object pose is the measured one (Sec. III-B)
            if r.stable:  # the measured final in-hand object pose (Sec. III-B); else the nominal one
                g = dataclasses.replace(g, object_in_hand=builders.pose_vec(r.T_obj_in_palm))
            s.grasps[gid] = g
            hand_ids[gid] = r
            gid += 1

    geo = {LEFT: HandGeometry("left", params.sr_joints), RIGHT: HandGeometry("right", params.sr_joints)}
    report = {"pairs_checked": 0, "hand_hand_kept": 0, "hand_table_kept": 0, "rejected": []}
    shapes = {}
    for g, r in hand_ids.items():
        ee = s.grasps[g].end_effector_id
        # closed: the fingers of the trial around the object where the trial left it (the
        # measured in-hand pose; a closing SoftHand pulls the can ~2.5 cm towards the palm, so
        # the nominal palm pose would put the closed fingers where the object no longer is)
        T_closed = np.linalg.inv(r.T_obj_in_palm) if r.stable else r.T_palm
        shapes[g] = (geo[ee].shapes(T_closed, geo[ee].finger_q(r.q_final)),  # closed, final
                     geo[ee].shapes(r.T_palm, None),  # open at the final pose (arriving, before closing)
                     geo[ee].shapes(builders.pose_mat(s.grasps[g].ee_trajectory[0]), None))  # open, approach start
    for a in s.grasps.values():
        for b in s.grasps.values():
            if a.id >= b.id or a.end_effector_id == b.end_effector_id:
                continue
            ea, eb = a.end_effector_id, b.end_effector_id
            report["pairs_checked"] += 1
            if TABLE in (ea, eb):
                t, h = (a, b) if ea == TABLE else (b, a)
                T_table = builders.pose_mat(t.ee_trajectory[-1])  # table frame in the object frame
                pen = max(table_penetration(sh, T_table) for sh in shapes[h.id])
                ok = pen == 0.0
                if ok:
                    s.transitions += [Transition(t.id, h.id, "pick", 1.0), Transition(h.id, t.id, "place", 1.0)]
                    report["hand_table_kept"] += 1
            else:
                # one hand closed while the other arrives open (approach and final pose), and both closed
                A, B = shapes[a.id], shapes[b.id]
                ok = not any(shapes_collide(x, y, HAND_HAND_CLEARANCE)
                             for x, y in ((A[0], B[0]), (A[0], B[1]), (A[0], B[2]), (B[0], A[1]), (B[0], A[2])))
                if ok:
                    s.transitions += [Transition(a.id, b.id, "handoff", 1.0), Transition(b.id, a.id, "handoff", 1.0)]
                    report["hand_hand_kept"] += 1
            if not ok:
                report["rejected"].append((a.name, b.name))
    report["synthesis"] = [
        {"kind": r.kind, "azimuth_deg": float(np.rad2deg(r.azimuth)), "status": r.status, "drift_m": r.drift,
         "synergy": r.synergy, "wall_time_s": r.wall_time} for r in synth]
    return s, report


def build_experiment_db(path: str | os.PathLike, params: ExperimentDBParams = ExperimentDBParams(), synth=None,
                        progress: bool = False) -> tuple[Path, dict]:
    snap, report = experiment_snapshot(params, synth, progress)
    with Database.build(path) as db:
        fill(db, snap)
    return Path(path), report
