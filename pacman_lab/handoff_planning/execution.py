"""Execution of a Cartesian plan (A.6 Sec. IV-E, VI): joint trajectories and SAPIEN physics.

1. :func:`build_script` turns the exchanges of a :class:`conversion.CartesianPlan` into
   segments: collision-free arm motions from OMPL's RRT-Connect (joint space of the arm that
   moves; validity = coal checks against the other arm, the torso, the table and the object,
   the object riding with the hand that holds it), straight approaches along the stored grasp
   trajectory, hand closures (SoftHand synergy ``eta``, A.1 eq. 2) and openings. A handoff
   closes the receiving hand *before* the giving hand opens.
2. :func:`execute` runs the script in SAPIEN: the arms are position-driven joint by joint
   (stiff PD drives, as the LWR's joint position controller), the hands by
   :class:`pacman_lab.robots.softhand.SynergyDrive`, and the cylinder is a free rigid body:
   it moves only by contact and friction (no attachment, no teleport). The outcome is
   measured: the final object pose against the target (position error, axis angle error).
3. :class:`Monitor` (beyond the paper, its Sec. VII): after each segment, compare the object's
   observed pose with the one the plan expects; a drop or slip beyond tolerance stops the
   script and reports the observed state for re-planning.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from . import builders
from .conversion import CartesianPlan, palm_pose
from .database import Snapshot
from .robot import SIDES, TABLE_CENTRE, TABLE_THICKNESS, VitoPlanner


class MotionPlanningError(RuntimeError):
    pass


@dataclass
class Segment:
    kind: str  # move | approach | retreat | close | open
    arm: int  # end-effector id of the arm/hand acting
    path: np.ndarray | None = None  # (K, nq) whole-robot configurations
    eta: float | None = None  # synergy torque for close/open
    holder: int | None = None  # hand carrying the object during the segment (None: object still)
    T_obj_expected: np.ndarray | None = None  # object pose expected at the end of the segment
    plan_time: float = 0.0

    def to_dict(self):
        return {"kind": self.kind, "arm": self.arm, "n": 0 if self.path is None else len(self.path),
                "holder": self.holder, "plan_time": self.plan_time}


def rrt_connect(robot: VitoPlanner, q_from: np.ndarray, q_to: np.ndarray, arm: int, valid_full, time_limit: float = 5.0,
                seed: int = 0, resolution: float = 0.005) -> np.ndarray:
    """OMPL RRT-Connect in the 7-D joint space of ``arm`` (others fixed at ``q_from``)."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(int(seed) + 1)  # effective only for the first query of a process (OMPL's rule)
    idx = robot.arm_index[arm]
    lo, hi = robot.kin.lower[idx], robot.kin.upper[idx]
    n = len(idx)
    space = ob.RealVectorStateSpace(n)
    b = ob.RealVectorBounds(n)
    for i in range(n):
        b.setLow(i, float(lo[i]))
        b.setHigh(i, float(hi[i]))
    space.setBounds(b)
    ss = og.SimpleSetup(space)
    base = np.asarray(q_from, float).copy()

    def full(s):
        q = base.copy()
        q[idx] = [s[i] for i in range(n)]
        return q

    ss.setStateValidityChecker(lambda s: bool(valid_full(full(s))))
    ss.getSpaceInformation().setStateValidityCheckingResolution(resolution)
    st, gl = space.allocState(), space.allocState()
    for i in range(n):
        st[i] = float(np.clip(q_from[idx][i], lo[i], hi[i]))
        gl[i] = float(np.clip(q_to[idx][i], lo[i], hi[i]))
    ss.setStartAndGoalStates(st, gl)
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    solved = ss.solve(time_limit)
    if not solved or "Exact" not in str(solved):
        raise MotionPlanningError(f"RRT-Connect found no path for the {SIDES[arm]} arm in {time_limit} s ({solved})")
    ss.simplifySolution(1.0)
    path = ss.getSolutionPath()
    out = []
    for k in range(path.getStateCount()):
        out.append(full(path.getState(k)))
    return densify(np.array(out), max_step=0.05)


def densify(path: np.ndarray, max_step: float = 0.05) -> np.ndarray:
    """Insert waypoints so that no joint moves more than ``max_step`` rad between two."""
    out = [path[0]]
    for a, b in zip(path[:-1], path[1:]):
        k = max(1, int(np.ceil(np.max(np.abs(b - a)) / max_step)))
        for j in range(1, k + 1):
            out.append(a + (b - a) * j / k)
    return np.array(out)


def _carry_fn(robot: VitoPlanner, holder: int, q_grasp: np.ndarray, T_obj_grasp: np.ndarray):
    """Object pose as a function of q when ``holder`` holds it rigidly (for collision checks)."""
    T_rel = np.linalg.inv(robot.kin.frame_pose(q_grasp, robot.palm_frame(holder))) @ T_obj_grasp
    return lambda q: robot.kin.frame_pose(q, robot.palm_frame(holder)) @ T_rel


@dataclass
class Script:
    segments: list[Segment]
    q0: np.ndarray
    T_start: np.ndarray
    T_goal: np.ndarray
    plan_time: float

    def to_dict(self):
        return {"segments": [s.to_dict() for s in self.segments], "plan_time": self.plan_time}


def build_script(db: Snapshot, robot: VitoPlanner, cp: CartesianPlan, eta_close: float = 1.5, time_limit: float = 5.0,
                 seed: int = 0) -> Script:
    """Segments executing ``cp``; raises :class:`MotionPlanningError` if a motion is not found."""
    t0 = time.perf_counter()
    home = robot.home()
    q = home.copy()
    T_obj = cp.T_start.copy()
    holder: int | None = None
    carry = None
    segs: list[Segment] = []

    def valid(q_, holding=(), moving=None):
        T = carry(q_) if carry is not None else T_obj
        return robot.collision_free(q_, T, holding=holding, moving=moving)

    def move(arm, q_goal, holding, kind="move"):
        nonlocal q
        t = time.perf_counter()
        if not valid(q, holding):
            raise MotionPlanningError(f"{kind} of the {SIDES[arm]} arm starts in collision")
        path = rrt_connect(robot, q, q_goal, arm, lambda qq: valid(qq, holding, arm), time_limit, seed + len(segs))
        Texp = carry(path[-1]) if carry is not None else T_obj
        segs.append(Segment(kind, arm, path, holder=holder, T_obj_expected=Texp, plan_time=time.perf_counter() - t))
        q = path[-1].copy()

    def straight(arm, q_goal, kind):
        nonlocal q
        path = densify(np.array([q, q_goal]), 0.02)
        Texp = carry(path[-1]) if carry is not None else T_obj
        segs.append(Segment(kind, arm, path, holder=holder, T_obj_expected=Texp))
        q = path[-1].copy()

    for ex in cp.exchanges:
        giver = ex.step.src.e if robot.movable(ex.step.src.e) else None
        recv = ex.step.dst.e if robot.movable(ex.step.dst.e) else None
        # 1. the holder carries the object to the exchange configuration
        if giver is not None:
            idx = robot.arm_index[giver]
            if np.max(np.abs(q[idx] - ex.q[idx])) > 1e-6:
                q_goal = q.copy()
                q_goal[idx] = ex.q[idx]
                move(giver, q_goal, holding=(giver,))
        T_obj = ex.T_obj.copy() if carry is None else carry(q)
        # 2. the receiving hand: free motion to the approach start, straight approach, close
        if recv is not None:
            idx = robot.arm_index[recv]
            q_goal = q.copy()
            q_goal[idx] = ex.q_approach[recv][idx]
            carry_saved, carry = carry, None  # the object is held still during the approach
            hold = (giver,) if giver is not None else ()
            move(recv, q_goal, holding=hold)
            q_fin = q.copy()
            q_fin[idx] = ex.q[idx]
            straight(recv, q_fin, "approach")
            segs.append(Segment("close", recv, eta=eta_close, holder=giver, T_obj_expected=T_obj))
            carry = carry_saved
        # 3. the giving hand lets go (after the receiver closed) and retreats along its approach
        if giver is not None:
            segs.append(Segment("open", giver, eta=0.0, holder=recv, T_obj_expected=T_obj))
            gid = ex.step.src.g
            q_back, ok = robot.ik(giver, palm_pose(db, gid, T_obj, 0), q)
            carry = None
            holder = recv
            if ok:
                straight(giver, q_back, "retreat")
            q_goal = q.copy()
            q_goal[robot.arm_index[giver]] = home[robot.arm_index[giver]]
            move(giver, q_goal, holding=(recv,) if recv is not None else ())
        holder = recv
        carry = _carry_fn(robot, recv, q, T_obj) if recv is not None else None
    return Script(segs, home, cp.T_start, cp.T_goal, time.perf_counter() - t0)


# ------------------------------------------------------------------------------------------
# SAPIEN
# ------------------------------------------------------------------------------------------
@dataclass
class ExecParams:
    dt: float = 1.0 / 250.0  # s
    joint_speed: float = 0.8  # rad/s, arm joint speed along a path
    close_time: float = 1.5  # s of synergy ramp for a closure
    settle_time: float = 0.3  # s after each segment
    arm_stiffness: float = 3000.0  # N m / rad (position-controlled LWR)
    arm_damping: float = 150.0
    friction: float = 1.0
    object_mass: float = 0.25  # kg
    record_every: int = 25  # steps between animation frames
    slip_tol: float = 0.05  # m: monitor threshold on the object's deviation from the expected pose


@dataclass
class ExecResult:
    T_final: np.ndarray
    position_error: float  # m
    angle_error: float  # rad (axis direction, the cylinder being symmetric about it)
    success: bool
    segments_done: int
    segments_total: int
    sim_time: float
    wall_time: float
    monitor_events: list = field(default_factory=list)
    object_track: list = field(default_factory=list)  # (t, x, y, z) per recorded frame
    html: str = ""

    def to_dict(self):
        return {"T_final": self.T_final.tolist(), "position_error_m": self.position_error,
                "angle_error_deg": float(np.rad2deg(self.angle_error)), "success": self.success,
                "segments_done": self.segments_done, "segments_total": self.segments_total,
                "sim_time_s": self.sim_time, "wall_time_s": self.wall_time, "monitor_events": self.monitor_events}


def pose_error(T: np.ndarray, T_goal: np.ndarray, axis=(0.0, 0.0, 1.0)) -> tuple[float, float]:
    """(position error m, angle between the symmetry axes rad) of two object poses."""
    a = np.asarray(axis, float)
    c = np.clip((T[:3, :3] @ a) @ (T_goal[:3, :3] @ a), -1.0, 1.0)
    return float(np.linalg.norm(T[:3, 3] - T_goal[:3, 3])), float(np.arccos(c))


def _to_sapien_pose(T):
    import sapien
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat()
    return sapien.Pose(T[:3, 3].astype(np.float32), np.array([w, x, y, z], np.float32))


def _from_sapien_pose(p) -> np.ndarray:
    return np.asarray(p.to_transformation_matrix(), float)


def execute(script: Script, robot: VitoPlanner, params: ExecParams = ExecParams(), record: bool = True,
            monitor: bool = True, perturb=None, debug: bool = False) -> ExecResult:
    """Run ``script`` in SAPIEN and measure where the cylinder ends.

    ``perturb(step_index, scene, object_entity)``: optional disturbance hook (the monitor test)."""
    import sapien

    from pacman_lab.robots.softhand import SoftHand, SynergyDrive
    from pacman_lab.sim.scene import add_table, load_urdf, make_scene

    t_wall = time.perf_counter()
    scene = make_scene(dt=params.dt, ground_z=0.0, static_friction=params.friction, dynamic_friction=params.friction,
                       solver_position_iterations=10, solver_velocity_iterations=1)
    art = load_urdf(scene, robot.urdf, fix_root_link=True, name="vito")
    names = [j.get_name() for j in art.get_active_joints()]
    if names != robot.kin.joint_names:
        raise RuntimeError("SAPIEN and Pinocchio joint orders differ")
    for link in art.get_links():
        link.disable_gravity = True  # position-controlled arms; the hands' own weight is negligible
        # no self-collision inside one arm + hand chain (the wrist sphere and the hand mount
        # overlap by design; PhysX would push them apart violently); the torso ignores both
        n = link.get_name()
        bit = 1 if n.startswith("left") else 2 if n.startswith("right") else 3
        for sh in link.get_collision_shapes():
            g = sh.get_collision_groups()
            g[2] = g[2] | bit
            sh.set_collision_groups(g)
    joints = art.get_active_joints()
    arm_idx = np.concatenate([robot.arm_index[e] for e in SIDES])
    for i in arm_idx:
        joints[i].set_drive_properties(params.arm_stiffness, params.arm_damping, 1e4, "force")
    hands = {e: SynergyDrive(SoftHand(SIDES[e]), art) for e in SIDES}
    art.set_qpos(script.q0.astype(np.float32))
    for i in arm_idx:
        joints[i].set_drive_target(float(script.q0[i]))
    add_table(scene, size=(0.725, 1.05), top_z=robot.table_z, center_xy=TABLE_CENTRE, thickness=TABLE_THICKNESS,
              name="table")
    # the cylinder: a free body, friction only
    b = scene.create_actor_builder()
    mat = sapien.physx.PhysxMaterial(params.friction, params.friction, 0.0)
    b.add_cylinder_collision(sapien.Pose([0, 0, 0], [0.7071068, 0, 0.7071068, 0]), radius=robot.object_radius,
                             half_length=robot.object_height / 2, material=mat)  # SAPIEN cylinders lie along x
    Ixx = params.object_mass * (3 * robot.object_radius**2 + robot.object_height**2) / 12
    b.set_mass_and_inertia(params.object_mass, sapien.Pose(), [Ixx, Ixx, params.object_mass * robot.object_radius**2 / 2])
    b.set_initial_pose(_to_sapien_pose(script.T_start))
    obj = b.build(name="cylinder")

    viz = None
    if record:
        from pacman_lab.viz import StaticScene

        viz = StaticScene()
        viz.add_sapien_shapes("robot", art, color=(0.75, 0.75, 0.8))
        viz.add_sapien_shapes("cylinder", obj, color=(0.2, 0.4, 0.9))
        viz.add_box("table", (0.725, 1.05, TABLE_THICKNESS), color=(0.6, 0.45, 0.3),
                    T=builders.frame([1, 0, 0], [0, 0, 1], [TABLE_CENTRE[0], TABLE_CENTRE[1], robot.table_z - TABLE_THICKNESS / 2]))
    frames = []
    track = []
    nstep = 0

    def step(n=1):
        nonlocal nstep
        for _ in range(n):
            scene.step()
            nstep += 1
            if record and nstep % params.record_every == 0:
                frames.append(viz.record_sapien_frame())
                p = obj.get_pose().p
                track.append((nstep * params.dt, float(p[0]), float(p[1]), float(p[2])))

    step(int(0.3 / params.dt))  # settle the object on the table
    if debug:
        print("after settle", obj.get_pose().p, "start", script.T_start[:3, 3])
    events = []
    done = 0
    for k, seg in enumerate(script.segments):
        if seg.path is not None:
            for a, bq in zip(seg.path[:-1], seg.path[1:]):
                n = max(1, int(np.ceil(np.max(np.abs(bq - a)) / params.joint_speed / params.dt)))
                vel = (bq - a) / (n * params.dt)
                for i in robot.arm_index[seg.arm]:  # feed-forward velocity: no lag from the damping
                    joints[i].set_drive_velocity_target(float(vel[i]))
                for j in range(1, n + 1):
                    qt = a + (bq - a) * j / n
                    for i in robot.arm_index[seg.arm]:
                        joints[i].set_drive_target(float(qt[i]))
                    step()
                    if debug and nstep % 50 == 0:
                        qn = np.asarray(art.get_qpos(), float)
                        print(nstep, "obj", np.round(obj.get_pose().p, 3), "arm err", np.round(np.max(np.abs(qn[robot.arm_index[seg.arm]] - qt[robot.arm_index[seg.arm]])), 3),
                              "hand q max", np.round(np.max(np.abs(qn[hands[seg.arm].index])), 2))
        else:
            drive = hands[seg.arm]
            eta0 = float(drive.eta or 0.0)
            n = max(1, int(params.close_time / params.dt))
            for j in range(1, n + 1):
                drive.apply(eta0 + (seg.eta - eta0) * j / n)
                step()
        if seg.path is not None:
            for i in robot.arm_index[seg.arm]:
                joints[i].set_drive_velocity_target(0.0)
        step(int(params.settle_time / params.dt))
        if perturb is not None:
            perturb(k, scene, obj)
        done = k + 1
        if monitor and seg.T_obj_expected is not None:
            T_now = _from_sapien_pose(obj.get_pose())
            dev = float(np.linalg.norm(T_now[:3, 3] - seg.T_obj_expected[:3, 3]))
            if dev > params.slip_tol:
                events.append({"segment": k, "kind": seg.kind, "deviation_m": dev, "observed": T_now.tolist()})
                break
    T_final = _from_sapien_pose(obj.get_pose())
    pe, ae = pose_error(T_final, script.T_goal)
    html = ""
    if record and frames:
        viz.animate(frames, fps=1.0 / (params.dt * params.record_every))
        html = viz.to_html("A.6 handoff execution")
    return ExecResult(T_final, pe, ae, bool(pe <= 0.02 and ae <= np.deg2rad(10.0) and not events), done,
                      len(script.segments), nstep * params.dt, time.perf_counter() - t_wall, events, track, html)
