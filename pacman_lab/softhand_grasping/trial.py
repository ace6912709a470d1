"""One A.1 grasp trial in SAPIEN (A.1 Sec. V) and its batch-runner wrapper.

Protocol
--------
* Scene: the object in its A.2 Sec. III frame (base on z = 0) resting on a static support box
  whose top is z = 0; the SoftHand fixed in space at the requested palm pose; gravity -z.
* Hand-table contact is disabled with PhysX collision groups (hand: type 1 / affinity 2,
  object: 2 / 1|4, support: 4 / 2), which also disables hand self-collision (the finger
  links overlap at their joints, like the ADAMS CAD parts).
* The hand is ``hand_model(physics.sr_joints)``: one joint per soft-rolling joint (19) by
  default, or the twin model (33) of Vito's hands; see ``PhysicsParams``.
* t = 0: one step, then the hand-object contacts are read: any overlap deeper than
  ``penetration_tol`` marks the start as interpenetrating; the trial stops there (A.1: "the
  simulation was skipped").
* Phase 1 (``phase1`` s): motor torque eta(t) (``PhysicsParams.eta``) through the synergy.
* Phase 2 (``phase2`` s): the support is removed from the scene, the torque kept.
* Outcome: ``stable`` when the object's centre-of-mass speed is below ``speed_tol`` at the end
  and it is still in the hand (>= ``min_hand_links`` links touching it, centre within
  ``in_hand_radius`` of the palm); otherwise ``dropped`` (touched at the end of phase 1),
  ``ejected`` (untouched but pushed more than ``eject_displacement``) or ``out_of_reach``.

Speed. Contacts are read three times (t = 0, end of phase 1, last ``net_force_steps``
steps), never in the stepping loop; per step Python touches the drives only when eta
changes (and, for the twin model, updates the 28 coupling targets; ``SynergyDrive.apply``).

Palm forces. The paper's ADAMS set-up did not measure the palm force (A.1 Sec. VI); ours
does: ``net_force`` (eq. 5) sums every hand link's contact forces including the palm,
``net_force_fingers`` omits the palm link, like the paper; ``palm_force_share`` says how much
of the total contact force the palm carries.

API for other chapters (A.2 reuses it unchanged)::

    from pacman_lab.softhand_grasping.trial import simulate_grasp, grasp_trial
    out = simulate_grasp("cup", palm_pose_4x4, PhysicsParams())   # -> TrialOutcome
    run_batch(grasp_trial, [{"object": "cup", "palm_pose": T.tolist(), "physics": {...}}], cache)

``palm_pose`` is the pose in the object (= world) frame of the palm contact frame
(``GRASP_FRAME_IN_PALM``): origin at the palm surface centre, z the outward palm normal
(pointing at the object), x along the fingers.
"""

from __future__ import annotations

import functools
import time
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from pacman_lab.robots.softhand import GRASP_FRAME_IN_PALM, SR_JOINTS, SoftHand, SynergyDrive, softhand_urdf
from pacman_lab.sim.contacts import ContactPoint, body_speed, contacts_between, pose_matrix
from pacman_lab.softhand_grasping.indices import net_force

from .physics import PhysicsParams

__all__ = [
    "ObjectModel",
    "TrialOutcome",
    "simulate_grasp",
    "grasp_trial",
    "root_pose_from_palm",
    "palm_from_root",
    "HAND",
    "hand_model",
    "free_closure",
]

HAND = SoftHand("right", prefix="hand_")


@functools.lru_cache(maxsize=None)
def hand_model(sr_joints: str = "twin") -> SoftHand:
    """The trial's right SoftHand with the SR-joint model ``PhysicsParams.sr_joints``
    (``HAND`` is the twin one)."""
    return HAND if sr_joints == HAND.sr_joints else SoftHand("right", prefix=HAND.prefix, sr_joints=sr_joints)


def hand_for_q(q_full) -> SoftHand:
    """The trial hand whose articulation has ``len(q_full)`` joints (33 twin, 19 single)."""
    n = len(q_full)
    for sr in SR_JOINTS:
        if hand_model(sr).n_full == n:
            return hand_model(sr)
    known = ", ".join(f"{hand_model(sr).n_full} {sr}" for sr in SR_JOINTS)
    raise ValueError(f"hand_for_q: no SoftHand model has {n} joints ({known})")


HAND_GROUPS = [1, 2, 0, 0]
OBJECT_GROUPS = [2, 1 | 4, 0, 0]
TABLE_GROUPS = [4, 2, 0, 0]

#: palm contact frame in the hand's root (= flange) frame
_T_ROOT_PALM = np.eye(4)
_T_ROOT_PALM[:3, 3] = (0.002, 0.00695, 0.037 + 0.0535)
T_ROOT_GRASP = _T_ROOT_PALM @ GRASP_FRAME_IN_PALM


def root_pose_from_palm(palm_pose) -> np.ndarray:
    """Hand root (flange) pose for a palm contact frame pose (4x4)."""
    return np.asarray(palm_pose, float) @ np.linalg.inv(T_ROOT_GRASP)


def palm_from_root(root_pose) -> np.ndarray:
    return np.asarray(root_pose, float) @ T_ROOT_GRASP


@dataclass
class ObjectModel:
    """What the trial needs of an object: convex parts (object frame), mass properties."""

    name: str
    parts: list  # list of (n, 3) float32 vertex arrays
    mass: float
    com: np.ndarray
    inertia: np.ndarray  # 3x3 about the COM
    is_stand_in: bool = False
    source: str = ""

    @classmethod
    def from_object(cls, obj) -> "ObjectModel":
        parts = [np.asarray(p.vertices, np.float32) for p in obj.collision_parts()]
        return cls(getattr(obj, "name", "object"), parts, float(obj.mass), np.asarray(obj.com, float),
                   np.asarray(obj.inertia, float), bool(getattr(obj, "is_stand_in", False)),
                   str(getattr(obj, "source", "")))


@functools.lru_cache(maxsize=16)
def _object_by_name(name: str) -> ObjectModel:
    import warnings

    from pacman_lab.objects import StandInWarning, load_object

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StandInWarning)  # flagged in ObjectModel.is_stand_in
        return ObjectModel.from_object(load_object(name))


def resolve_object(obj) -> ObjectModel:
    if isinstance(obj, ObjectModel):
        return obj
    if isinstance(obj, str):
        return _object_by_name(obj)
    return ObjectModel.from_object(obj)


@dataclass
class TrialOutcome:
    """Everything one trial produced (JSON-friendly via :meth:`to_dict`)."""

    status: str  # stable | dropped | ejected | out_of_reach | interpenetration
    stable: bool
    penetration: float  # m, deepest hand-object overlap at t = 0 (>= 0)
    object_speed: float = float("nan")  # m/s, centre-of-mass displacement over the last speed_window
    object_speed_physx: float = float("nan")  # m/s, the solver's body velocity at the end (see PhysicsParams)
    object_displacement: float = float("nan")  # m, end - start
    phase1_touching: list = field(default_factory=list)  # hand links touching at the end of phase 1
    touching: list = field(default_factory=list)  # hand links touching at the end
    closure_index: float = float("nan")  # % (eq. 4)
    net_force: float = float("nan")  # N (eq. 5), palm included
    net_force_fingers: float = float("nan")  # N (eq. 5), palm omitted as in the paper
    palm_force_share: float = float("nan")  # palm |f| / all |f|
    n_contacts: int = 0
    synergy: float = float("nan")  # s = R q at the end (eq. 1)
    twin_residual: float = float("nan")  # rad, max |q_a - q_b| at the end
    q_final: list = field(default_factory=list)  # 19 (33 twin) angles, SoftHand.joint_names order
    object_pose_final: list = field(default_factory=list)  # 4x4
    root_pose: list = field(default_factory=list)  # 4x4 hand flange pose
    sim_time: float = 0.0  # s simulated
    wall_time: float = 0.0  # s total
    cpu_time: float = 0.0  # s of this process's CPU (PhysX steps on the calling thread)
    step_time: float = 0.0  # s inside scene.step()
    build_time: float = 0.0  # s to build the scene

    def to_dict(self) -> dict:
        """As a dict, with NaN (a metric a skipped trial has not got) written as None so the
        batch runner's finiteness check does not mistake it for a blow-up."""
        d = asdict(self)
        return {k: (None if isinstance(v, float) and not np.isfinite(v) else v) for k, v in d.items()}


def _make_object_entity(scene, om: ObjectModel, physics: PhysicsParams, pose=None):
    import sapien

    mat = sapien.physx.PhysxMaterial(physics.friction, physics.friction, physics.restitution)
    rb = sapien.physx.PhysxRigidDynamicComponent()
    one = np.ones(3, np.float32)
    for v in om.parts:
        sh = sapien.physx.PhysxCollisionShapeConvexMesh(v, one, mat)
        sh.set_collision_groups(OBJECT_GROUPS)
        sh.set_contact_offset(physics.contact_offset)
        sh.set_rest_offset(0.0)
        rb.attach(sh)
    if len(rb.get_collision_shapes()) != len(om.parts):
        raise RuntimeError(f"object {om.name}: {len(om.parts)} parts but "
                           f"{len(rb.get_collision_shapes())} collision shapes were built")
    mass = float(physics.object_mass if physics.object_mass is not None else om.mass)
    evals, evecs = np.linalg.eigh(om.inertia * (mass / om.mass))
    if np.linalg.det(evecs) < 0:
        evecs[:, 0] *= -1
    rb.set_mass(mass)
    rb.set_cmass_local_pose(sapien.Pose(om.com.astype(np.float32), _mat_to_quat(evecs)))
    rb.set_inertia(np.maximum(evals, 1e-7).astype(np.float32))
    ent = sapien.Entity()
    ent.set_name("object")
    ent.add_component(rb)
    ent.set_pose(sapien.Pose() if pose is None else sapien.Pose(np.asarray(pose, float)))
    scene.add_entity(ent)
    return ent, rb


def _mat_to_quat(R):
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(R).as_quat()
    return np.array([w, x, y, z], np.float32)


def _build(om: ObjectModel, root_pose, physics: PhysicsParams, with_table: bool = True):
    from pacman_lab.sim.scene import add_box, make_scene

    scene = make_scene(
        dt=physics.dt, ground_z=None, solver_position_iterations=physics.solver_position_iterations,
        solver_velocity_iterations=physics.solver_velocity_iterations, contact_offset=physics.contact_offset,
        static_friction=physics.friction, dynamic_friction=physics.friction, restitution=physics.restitution,
    )
    hand = hand_model(physics.sr_joints)
    art = _build_hand(scene, root_pose, physics.friction, physics.restitution, hand.sr_joints)
    _condition_fingers(art, physics)
    for link in art.get_links():
        for s in link.get_collision_shapes():
            s.set_collision_groups(HAND_GROUPS)
        if not physics.hand_gravity:
            link.disable_gravity = True
    drive = SynergyDrive(hand, art, damping=physics.joint_damping, coupling_stiffness=physics.twin_coupling,
                         coupling_every=physics.coupling_every)
    table = None
    if with_table:
        import sapien

        table = add_box(scene, (0.6, 0.6, 0.01), (0.0, 0.0, -0.01), static=True, name="support")
        for s in table.find_component_by_type(sapien.physx.PhysxRigidStaticComponent).get_collision_shapes():
            s.set_collision_groups(TABLE_GROUPS)
    obj_ent, obj_rb = (None, None) if om is None else _make_object_entity(scene, om, physics)
    return scene, art, drive, table, obj_ent, obj_rb


_NOT_FINGER = ("root_link", "mount_link", "palm_link")


def _condition_fingers(art, physics: PhysicsParams) -> None:
    """Apply the fidelity-study knobs (``finger_mass_scale``, ``finger_inertia_floor``,
    ``joint_armature``; see :class:`PhysicsParams`) to the finger links and joints. At their
    defaults (1, 0, 0) nothing is touched."""
    m, floor, arm = physics.finger_mass_scale, physics.finger_inertia_floor, physics.joint_armature
    if not (m > 0):
        raise ValueError(f"PhysicsParams.finger_mass_scale must be positive, got {m}")
    if m != 1.0 or floor > 0:
        for link in art.get_links():
            if link.get_name().endswith(_NOT_FINGER):
                continue
            link.set_mass(float(link.get_mass() * m))
            inertia = np.asarray(link.get_inertia(), float) * m
            link.set_inertia(np.maximum(inertia, floor).astype(np.float32))
    if arm > 0:
        for j in art.get_active_joints():
            j.set_armature(np.array([arm], np.float32))


@functools.lru_cache(maxsize=8)
def _hand_builder(friction: float, restitution: float, sr_joints: str = "twin"):
    """SAPIEN's parse of the hand URDF, once per process and material: the XML parse cost
    ~0.2 s per trial, a fifth of a whole trial. The articulation builder only records links,
    shapes and joints; every :func:`_build_hand` call makes new entities from it."""
    import sapien
    from sapien.wrapper.urdf_loader import URDFLoader

    from pacman_lab.robots.urdf import parse_urdf_xml, validate_urdf_tree

    text = _hand_urdf(sr_joints)
    validate_urdf_tree(parse_urdf_xml(text, "SoftHand"), "SoftHand")  # no <visual>: written without
    loader = URDFLoader()
    loader.set_scene(sapien.Scene([sapien.physx.PhysxCpuSystem()]))
    loader.fix_root_link = True
    loader.set_material(friction, friction, restitution)
    loader.package_dir, loader.urdf_dir, loader.ignore_pairs = None, ".", []
    arts, actors, _ = loader._parse_urdf(text)
    if len(arts) != 1 or actors:
        raise RuntimeError("SoftHand URDF did not parse into one articulation")
    return arts[0]


def _build_hand(scene, root_pose, friction: float, restitution: float, sr_joints: str = "twin"):
    import sapien

    b = _hand_builder(float(friction), float(restitution), sr_joints)
    b.set_scene(scene)
    b.initial_pose = sapien.Pose(np.asarray(root_pose, float))
    art = b.build(fix_root_link=True)
    n_shapes = sum(len(l.get_collision_shapes()) for l in art.get_links())
    if n_shapes < len(art.get_links()) - 1:  # every link but the root has a shape
        raise RuntimeError(f"SoftHand built with only {n_shapes} collision shapes")
    return art


@functools.lru_cache(maxsize=2)
def _hand_urdf(sr_joints: str = "twin") -> str:
    return softhand_urdf("right", prefix=HAND.prefix, sr_joints=sr_joints)


def _is_hand(name: str) -> bool:
    return name.startswith(HAND.prefix)


def _nf(points: list[ContactPoint], weight: float) -> tuple[float, float, float]:
    """(NF with palm, NF without palm, palm share) from contact points on the hand links."""
    forces = [p.force for p in points]
    fingers = [p.force for p in points if not p.a.endswith("palm_link")]
    tot = sum(float(np.linalg.norm(f)) for f in forces)
    palm = tot - sum(float(np.linalg.norm(f)) for f in fingers)
    return net_force(forces, weight), net_force(fingers, weight), (palm / tot if tot > 0 else 0.0)


def simulate_grasp(obj, palm_pose, physics: PhysicsParams | None = None) -> TrialOutcome:
    """Run one A.1 trial (see the module docstring) and return its :class:`TrialOutcome`.

    obj: an object name for ``pacman_lab.objects.load_object``, a ``KitchenObject`` or an
    :class:`ObjectModel`; palm_pose: 4x4 pose of the palm contact frame in the object frame;
    physics: :class:`PhysicsParams` (default values if None).
    """
    physics = physics or PhysicsParams()
    t_start = time.perf_counter()
    c_start = time.process_time()
    om = resolve_object(obj)
    root = root_pose_from_palm(palm_pose)
    scene, art, drive, table, ent, rb = _build(om, root, physics)
    build_time = time.perf_counter() - t_start
    dt = physics.dt
    start = pose_matrix(ent)[:3, 3].copy()
    palm_centre = palm_from_root(root)[:3, 3]
    weight = np.array([0.0, 0.0, -9.81 * rb.get_mass()])
    step_time = 0.0

    def step():
        nonlocal step_time
        t0 = time.perf_counter()
        scene.step()
        step_time += time.perf_counter() - t0

    # t = 0: start interpenetration (contacts of the first step)
    drive.apply(physics.eta(0.0))
    step()
    pts0 = contacts_between(scene, _is_hand, "object", dt=dt, min_impulse=-1.0)
    pen = max([0.0] + [-p.separation for p in pts0])
    common = dict(root_pose=root.tolist(), build_time=build_time)
    if pen > physics.penetration_tol:
        return TrialOutcome("interpenetration", False, pen, sim_time=dt, step_time=step_time,
                            wall_time=time.perf_counter() - t_start, cpu_time=time.process_time() - c_start,
                            **common)
    n1 = int(round(physics.phase1 / dt))
    n2 = int(round(physics.phase2 / dt))
    for i in range(1, n1):
        drive.apply(physics.eta(i * dt))
        step()
    pts1 = contacts_between(scene, _is_hand, "object", dt=dt)
    touching1 = sorted({p.a for p in pts1})
    disp1 = float(np.linalg.norm(pose_matrix(ent)[:3, 3] - start))
    scene.remove_entity(table)
    rb.wake_up()
    k = max(1, min(physics.net_force_steps, n2))
    w = min(max(1, int(round(physics.speed_window / dt))), n2)  # 0 only when phase 2 is empty
    nfs = []
    pts = []
    com_w = _com(ent, rb) if w == n2 else None
    for i in range(n2):
        drive.apply(physics.eta((n1 + i) * dt))
        step()
        if i == n2 - w - 1:
            com_w = _com(ent, rb)
        if i >= n2 - k:
            pts = contacts_between(scene, _is_hand, "object", dt=dt)
            nfs.append(_nf(pts, weight))
    T_obj = pose_matrix(ent)
    speed_physx = body_speed(rb)
    if physics.speed_window <= 0:
        speed = speed_physx
    else:
        speed = float(np.linalg.norm(_com(ent, rb) - com_w) / (w * dt)) if w else float("nan")
    touching = sorted({p.a for p in pts})
    dist = float(np.linalg.norm(T_obj[:3, 3] - palm_centre))
    ok = (np.isfinite(speed) and speed < physics.speed_tol and len(touching) >= physics.min_hand_links
          and dist < physics.in_hand_radius)
    if ok:
        status = "stable"
    elif touching1:
        status = "dropped"
    else:
        status = "ejected" if disp1 > physics.eject_displacement else "out_of_reach"
    q = drive.q_full()
    hand = drive.hand
    nf = np.mean(np.array(nfs), axis=0) if nfs else np.full(3, np.nan)
    return TrialOutcome(
        status=status, stable=bool(ok), penetration=pen, object_speed=speed, object_speed_physx=speed_physx,
        object_displacement=float(np.linalg.norm(T_obj[:3, 3] - start)), phase1_touching=touching1,
        touching=touching, closure_index=hand.closure_index(hand.collapse(q)), net_force=float(nf[0]),
        net_force_fingers=float(nf[1]), palm_force_share=float(nf[2]), n_contacts=len(pts),
        synergy=float(hand.synergy_value(q)), twin_residual=hand.twin_residual(q), q_final=q.tolist(),
        object_pose_final=T_obj.tolist(), sim_time=(n1 + n2) * dt, step_time=step_time,
        wall_time=time.perf_counter() - t_start, cpu_time=time.process_time() - c_start, **common,
    )


def _com(ent, rb) -> np.ndarray:
    """World position of the body's centre of mass."""
    T = pose_matrix(ent)
    return T[:3, :3] @ np.asarray(rb.get_cmass_local_pose().p, float) + T[:3, 3]


def grasp_trial(inputs: dict) -> dict:
    """Batch-runner trial function (picklable, top level): ``inputs`` has ``object`` (name),
    ``palm_pose`` (4x4 nested list) and optionally ``physics`` (dict of PhysicsParams fields);
    any other keys (labels) are ignored. Returns ``{"outcome": status, "metrics": {...}}``."""
    physics = PhysicsParams.from_dict(inputs.get("physics"))
    out = simulate_grasp(inputs["object"], np.asarray(inputs["palm_pose"], float), physics)
    d = out.to_dict()
    return {"outcome": d.pop("status"), "metrics": d}


def free_closure(physics: PhysicsParams | None = None, duration: float | None = None, every: int = 2):
    """Free closure of the hand (no object, A.1 Fig. 7): returns (t, q19 trajectory, final joint
    angles of the articulation: 19 or, with ``sr_joints="twin"``, 33).

    Uses the trial's scene, drive and torque curve, without object and support."""
    physics = physics or PhysicsParams()
    scene, art, drive, *_ = _build(None, np.eye(4), physics, with_table=False)
    T = physics.phase1 if duration is None else duration
    n = int(round(T / physics.dt))
    ts, qs = [], []
    for i in range(n):
        drive.apply(physics.eta(i * physics.dt))
        scene.step()
        if i % every == 0 or i == n - 1:
            ts.append((i + 1) * physics.dt)
            qs.append(drive.q())
    return np.array(ts), np.array(qs), drive.q_full()


@functools.lru_cache(maxsize=2)
def _pin_hand(sr_joints: str = "twin"):
    import xml.etree.ElementTree as ET

    import pinocchio as pin

    xml = _hand_urdf(sr_joints)
    model = pin.buildModelFromXML(xml)
    boxes = []  # (link, 4x4 in link, half extents)
    from scipy.spatial.transform import Rotation

    for link in ET.fromstring(xml).findall("link"):
        for c in link.findall("collision"):
            geo = c.find("geometry")[0]
            if geo.tag != "box":
                continue
            o = c.find("origin")
            T = np.eye(4)
            if o is not None:
                T[:3, 3] = [float(x) for x in o.get("xyz", "0 0 0").split()]
                T[:3, :3] = Rotation.from_euler("xyz", [float(x) for x in o.get("rpy", "0 0 0").split()]).as_matrix()
            boxes.append((link.get("name"), T, 0.5 * np.array([float(x) for x in geo.get("size").split()])))
    return model, boxes


def hand_boxes(root_pose, q_full) -> list[tuple[np.ndarray, np.ndarray]]:
    """World pose (4x4) and half extents of every collision box of the hand at joint angles
    ``q_full`` (33 or 19, ``joint_names`` order of the hand model with that many joints) with
    the root at ``root_pose`` (Pinocchio FK)."""
    import pinocchio as pin

    hand = hand_for_q(q_full)
    model, boxes = _pin_hand(hand.sr_joints)
    data = model.createData()
    q = np.zeros(model.nq)
    for n, v in zip(hand.joint_names, q_full):
        q[model.joints[model.getJointId(n)].idx_q] = v
    pin.framesForwardKinematics(model, data, q)
    R = np.asarray(root_pose, float)
    out = []
    for link, T, half in boxes:
        M = data.oMf[model.getFrameId(link)]
        out.append((R @ M.homogeneous @ T, half))
    return out
