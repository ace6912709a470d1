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
from dataclasses import dataclass, field, replace

import numpy as np

from pacman_lab.core.interface import ParamGroup, param

from . import builders
from .builders import pose_mat
from .conversion import CartesianPlan, held_palm_pose, palm_pose
from .database import Snapshot
from .robot import SIDES, TABLE_CENTRE, TABLE_THICKNESS, VitoPlanner
from .trajectory import densify, time_scale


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
    leg: int | None = None  # index of the plan's exchange (grasp transition) this segment serves

    def to_dict(self):
        return {"kind": self.kind, "arm": self.arm, "n": 0 if self.path is None else len(self.path),
                "holder": self.holder, "plan_time": self.plan_time, "leg": self.leg}


LIFT = 0.08  # m, straight vertical lift after a pick from the table and before a put-down


def rrt_connect(robot: VitoPlanner, q_from: np.ndarray, q_to: np.ndarray, arm: int, valid_full, time_limit: float = 5.0,
                seed: int = 0, resolution: float = 0.01) -> np.ndarray:
    """OMPL RRT-Connect in the 7-D joint space of ``arm`` (others fixed at ``q_from``).

    ``resolution`` (rad): joint-space distance between two validity checks along an edge.
    OMPL's own setting is a fraction of the space's extent (about 14 rad for an LWR): its
    earlier value 0.005 meant 0.07 rad between checks, 7 cm at the hand, and paths swept the
    hand through the 7 cm can between two checks (measured, exp1: the left arm knocked the
    can 37 cm away on its way to the approach)."""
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
    ss.getSpaceInformation().setStateValidityCheckingResolution(resolution / space.getMaximumExtent())
    st, gl = space.allocState(), space.allocState()
    for i in range(n):
        st[i] = float(np.clip(q_from[idx][i], lo[i], hi[i]))
        gl[i] = float(np.clip(q_to[idx][i], lo[i], hi[i]))
    ss.setStartAndGoalStates(st, gl)
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    solved = ss.solve(time_limit)
    if not solved or "Exact" not in str(solved):
        raise MotionPlanningError(f"RRT-Connect found no path for the {SIDES[arm]} arm in {time_limit} s ({solved})")
    # simplified to convergence, not for a wall-clock second: a time limit made the path (and
    # so exp1's outcome: 10.1 cm vs 0.7 cm, two paper runs of the same commit) depend on the load
    path = ss.getSolutionPath()
    og.PathSimplifier(ss.getSpaceInformation()).simplifyMax(path)
    out = []
    for k in range(path.getStateCount()):
        out.append(full(path.getState(k)))
    return densify(np.array(out), max_step=0.05)


def _carry_fn(robot: VitoPlanner, holder: int, q_grasp: np.ndarray, T_obj_grasp: np.ndarray, T_rel=None):
    """Object pose as a function of q when ``holder`` holds it rigidly (for collision checks and
    the expected poses). ``T_rel``: the object in the palm frame (default: as at ``q_grasp``)."""
    if T_rel is None:
        T_rel = np.linalg.inv(robot.kin.frame_pose(q_grasp, robot.palm_frame(holder))) @ T_obj_grasp
    return lambda q: robot.kin.frame_pose(q, robot.palm_frame(holder)) @ T_rel


@dataclass
class Script:
    segments: list[Segment]
    q0: np.ndarray
    T_start: np.ndarray
    T_goal: np.ndarray
    plan_time: float
    legs: list = field(default_factory=list)  # per exchange: its step, as text

    def to_dict(self):
        return {"segments": [s.to_dict() for s in self.segments], "plan_time": self.plan_time, "legs": self.legs}


def build_script(db: Snapshot, robot: VitoPlanner, cp: CartesianPlan, eta_close: float | None = None,
                 time_limit: float = 5.0, seed: int = 0) -> Script:
    """Segments executing ``cp``; raises :class:`MotionPlanningError` if a motion is not found.

    ``eta_close`` (Nm at the synergy coordinate, A.1 eq. 2): None takes the A.1 trial's
    ``PhysicsParams.eta_max`` (3 Nm), the torque the database grasps were synthesised with; at
    1.5 Nm the wrapped fingers keep almost no squeeze (A.1 physics notes) and the can slipped."""
    if eta_close is None:
        from pacman_lab.softhand_grasping.physics import PhysicsParams

        eta_close = PhysicsParams().eta_max
    t0 = time.perf_counter()
    home = robot.home()
    q = home.copy()
    T_obj = cp.T_start.copy()
    holder: int | None = None
    carry = None
    segs: list[Segment] = []

    floor_z = robot.table_z + robot.object_radius - 0.01  # lowest centre of a carried object

    def valid(q_, holding=(), moving=None):
        T = carry(q_) if carry is not None else T_obj
        # a carried object stays above the table plane: beside the table the planner's scene
        # has no floor, and RRT-Connect swung the can down to the floor (measured, exp2)
        if carry is not None and T[2, 3] < floor_z:
            return False
        return robot.collision_free(q_, T, holding=holding, moving=moving)

    def move(arm, q_goal, holding, kind="move"):
        nonlocal q
        t = time.perf_counter()
        if not valid(q, holding):
            raise MotionPlanningError(f"{kind} of the {SIDES[arm]} arm starts in collision")
        # the joint-space line first (checked every 0.01 rad), RRT-Connect only if it collides:
        # a carried RRT path swung the can 1.2 m out to the side, and the wrist's turn there
        # flung it off the hand (measured, exp1 left hand, before this)
        line = densify(np.array([q, q_goal]), 0.01)
        if all(valid(qq, holding, arm) for qq in line[1:]):
            path = densify(line, 0.05)
        else:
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

    def cartesian(arm, q_a, T_b, holding, n=11, max_jump=0.3):
        return robot.straight_line(arm, q_a, T_b, lambda x: valid(x, holding, arm), n, max_jump)

    def stored(ex, ee, key):
        """A straight palm line of the conversion (``Exchange.lines``), the other arm where it is now."""
        p = ex.lines.get(ee, {}).get(key)
        if p is None:
            return None
        p = np.array(p, float)
        o = others(robot.arm_index[ee])
        p[:, o] = q[o]
        return p

    def others(idx):
        return np.array([i for i in range(len(home)) if i not in set(np.asarray(idx).tolist())])

    def up(T, dz=LIFT):
        T = T.copy()
        T[2, 3] += dz
        return T

    legs = []
    for li, ex in enumerate(cp.exchanges):
        for sg in segs:  # the previous leg's segments
            if sg.leg is None:
                sg.leg = li - 1
        a, b = db.grasps[ex.step.src.g], db.grasps[ex.step.dst.g]
        legs.append(f"{b.name} takes it from {a.name} in {db.workspaces[ex.step.dst.w].name}")
        giver = ex.step.src.e if robot.movable(ex.step.src.e) else None
        recv = ex.step.dst.e if robot.movable(ex.step.dst.e) else None
        # 1. the holder carries the object to the exchange configuration; onto the table it
        #    comes from LIFT above and goes straight down (a free RRT path slid the can along
        #    the tabletop, and the table's friction pulled it out of the fingers: measured, exp2)
        if giver is not None:
            idx = robot.arm_index[giver]
            down = None
            carry_line = stored(ex, giver, "carry")
            if carry_line is not None and carry is not None and np.max(np.abs(carry_line[0] - q)) < 1e-6:
                # the conversion's straight palm lines (``conversion._carry_ik``), on this IK branch
                segs.append(Segment("carry", giver, carry_line, holder=holder, T_obj_expected=carry(carry_line[-1])))
                q = carry_line[-1].copy()
                dn = stored(ex, giver, "down")
                if dn is not None:
                    segs.append(Segment("descend", giver, dn, holder=holder, T_obj_expected=carry(dn[-1])))
                    q = dn[-1].copy()
                down = True
            if down is None and np.max(np.abs(q[idx] - ex.q[idx])) > 1e-6 and recv is None and carry is not None:
                # a put-down: carried on a straight palm line at the lift height to above the
                # place, then straight down, on the current IK branch. Moving to the
                # conversion's configuration instead meant an IK branch change with the can in
                # hand, and the arm's reconfiguration flung it off (measured, exp1 left hand)
                T_place = robot.kin.frame_pose(ex.q, robot.palm_frame(giver))
                T_now = robot.kin.frame_pose(q, robot.palm_frame(giver))
                T_top = up(T_place, max(LIFT, T_now[2, 3] - T_place[2, 3]))
                across = cartesian(giver, q, T_top, (giver,), n=61)
                down = cartesian(giver, across[-1], T_place, (giver,)) if across is not None else None
                if down is not None:
                    segs.append(Segment("carry", giver, across, holder=holder, T_obj_expected=carry(across[-1])))
                    segs.append(Segment("descend", giver, down, holder=holder, T_obj_expected=carry(down[-1])))
                    q = down[-1].copy()
            elif down is None and np.max(np.abs(q[idx] - ex.q[idx])) > 1e-6 and carry is not None:
                # to an aerial handoff: a straight palm line as well (same reason)
                across = cartesian(giver, q, robot.kin.frame_pose(ex.q, robot.palm_frame(giver)), (giver,), n=31)
                if across is not None:
                    segs.append(Segment("carry", giver, across, holder=holder, T_obj_expected=carry(across[-1])))
                    q = across[-1].copy()
                    down = True
            if np.max(np.abs(q[idx] - ex.q[idx])) > 1e-6 and down is None:
                down = None
                if recv is None:
                    # planned upwards from the exchange configuration and reversed, so that it
                    # ends exactly there on the same IK branch
                    T_place = robot.kin.frame_pose(ex.q, robot.palm_frame(giver))
                    path_up = stored(ex, giver, "lift")
                    if path_up is None:
                        path_up = cartesian(giver, ex.q, up(T_place), (giver,))
                    if path_up is not None:
                        down = (path_up[-1], path_up[::-1].copy())
                q_goal = q.copy()
                q_goal[idx] = ex.q[idx] if down is None else down[0][idx]
                move(giver, q_goal, holding=(giver,))
                if down is not None:
                    path = down[1].copy()
                    path[:, [i for i in range(len(q)) if i not in set(idx)]] = q[[i for i in range(len(q)) if i not in set(idx)]]
                    segs.append(Segment("descend", giver, path, holder=holder, T_obj_expected=carry(path[-1])))
                    q = path[-1].copy()
        T_obj = ex.T_obj.copy() if carry is None else carry(q)
        # 2. the receiving hand: free motion to the approach start, straight approach, close
        if recv is not None:
            idx = robot.arm_index[recv]
            q_goal = q.copy()
            q_goal[idx] = ex.q_approach[recv][idx]
            carry_saved, carry = carry, None  # the object is held still during the approach
            hold = (giver,) if giver is not None else ()
            q_fin = q.copy()
            q_fin[idx] = ex.q[idx]
            # the approach is a straight palm line (the grasp's stored trajectory), planned
            # backwards from the grasp configuration so that it ends there exactly: a
            # joint-space line between two IK solutions on different branches swept the
            # fingers through the can (measured, exp1 left hand: can knocked 39 cm away)
            T_app = palm_pose(db, ex.step.dst.g, T_obj, 0)
            back = stored(ex, recv, "approach")
            if back is None:
                back = cartesian(recv, q_fin, T_app, (recv,) + hold)
            if back is not None:
                q_goal[idx] = back[-1][idx]
            move(recv, q_goal, holding=hold)
            if back is not None:
                path = back[::-1].copy()
                path[:, others(idx)] = q[others(idx)]
                segs.append(Segment("approach", recv, path, holder=holder, T_obj_expected=T_obj))
                q = path[-1].copy()
            else:
                straight(recv, q_fin, "approach")
            segs.append(Segment("close", recv, eta=eta_close, holder=giver, T_obj_expected=T_obj))
            carry = carry_saved
        # 3. the giving hand lets go (after the receiver closed) and retreats along its approach
        if giver is not None:
            segs.append(Segment("open", giver, eta=0.0, holder=recv, T_obj_expected=T_obj))
            gid = ex.step.src.g
            carry = None
            holder = recv
            # straight Cartesian retreat to the grasp's approach start (IK waypoints): a
            # joint-space line between the ends bowed the open fingers through the can
            hold_r = (giver,) + ((recv,) if recv is not None else ())  # the open fingers still touch it
            T_b = held_palm_pose(db, gid, T_obj, 0)
            path = stored(ex, giver, "approach")
            if path is None or np.max(np.abs(path[0] - q)) > 1e-6:
                path = cartesian(giver, q, T_b, hold_r)
            ok = path is not None
            if not ok:  # fall back to the joint-space line to an IK solution of the end
                qq, ok = robot.ik(giver, T_b, q, valid=lambda x: valid(x, hold_r, giver))
                path = densify(np.array([q.copy(), qq.copy()]), 0.02)
            if ok:
                segs.append(Segment("retreat", giver, path, holder=holder, T_obj_expected=T_obj))
                q = path[-1].copy()
            q_goal = q.copy()
            q_goal[robot.arm_index[giver]] = home[robot.arm_index[giver]]
            try:
                move(giver, q_goal, holding=(recv,) if recv is not None else ())
            except MotionPlanningError:
                # the empty hand first rises straight up, clear of the object, then goes home
                # (measured, exp2: RRT-Connect found no way home from beside the lying can in 5 s)
                rise = cartesian(giver, q, up(robot.kin.frame_pose(q, robot.palm_frame(giver)), 0.15),
                                 (recv,) if recv is not None else ())
                if rise is None:
                    raise
                segs.append(Segment("retreat", giver, rise, holder=holder, T_obj_expected=T_obj))
                q = rise[-1].copy()
                move(giver, q_goal, holding=(recv,) if recv is not None else ())
        holder = recv
        # held: where the database's final in-hand pose puts it (Sec. III-B; see conversion.held_palm_pose)
        carry = (_carry_fn(robot, recv, q, T_obj, pose_mat(db.grasps[ex.step.dst.g].object_in_hand))
                 if recv is not None else None)
        # 4. picked up from the table: lift straight up before any free motion
        if giver is None and recv is not None:
            path = stored(ex, recv, "lift")
            if path is None or np.max(np.abs(path[0] - q)) > 1e-6:
                path = cartesian(recv, q, up(robot.kin.frame_pose(q, robot.palm_frame(recv))), (recv,))
            if path is not None:
                segs.append(Segment("lift", recv, path, holder=holder, T_obj_expected=carry(path[-1])))
                q = path[-1].copy()
    for sg in segs:
        if sg.leg is None:
            sg.leg = len(legs) - 1
    return Script(segs, home, cp.T_start, cp.T_goal, time.perf_counter() - t0, legs)


def homing_segments(robot: VitoPlanner, q: np.ndarray, closed: list[int], T_obj: np.ndarray,
                    time_limit: float = 5.0, seed: int = 0, rise: float = 0.1) -> list[Segment]:
    """Segments that bring the robot home from ``q`` after a drop (the monitor's recovery).

    The ``closed`` hands open, then each arm off its home pose rises ``rise`` straight up (its
    fingers may still touch the object or the table) and goes home on the joint-space line, or by
    RRT-Connect when that collides with the object at its observed pose ``T_obj``. No segment
    expects an object pose: the object is not moved on purpose here."""
    home = robot.home()
    q = np.asarray(q, float).copy()
    segs = [Segment("open", a, eta=0.0) for a in closed]
    for arm in SIDES:
        idx = robot.arm_index[arm]
        if np.max(np.abs(q[idx] - home[idx])) < 1e-6:
            continue
        T_up = robot.kin.frame_pose(q, robot.palm_frame(arm))
        T_up[2, 3] += rise
        # unchecked: the hand starts where it stopped, touching the object or the table (measured,
        # exp2 seed 1: opened at a put-down, no collision-free start for the way home)
        up_path = robot.straight_line(arm, q, T_up, None)
        if up_path is not None:
            segs.append(Segment("retreat", arm, up_path))
            q = up_path[-1].copy()
        goal = q.copy()
        goal[idx] = home[idx]

        def valid(x, arm=arm):
            return robot.collision_free(x, T_obj, holding=(), moving=arm)

        line = densify(np.array([q, goal]), 0.01)
        path = densify(line, 0.05) if all(valid(x) for x in line[1:]) else rrt_connect(robot, q, goal, arm, valid,
                                                                                         time_limit, seed + arm)
        segs.append(Segment("move", arm, path))
        q = path[-1].copy()
    return segs


# ------------------------------------------------------------------------------------------
# SAPIEN
# ------------------------------------------------------------------------------------------
def _axis_pair(v) -> bool:
    """Two distinct palm-frame axes (``ExecParams.release_shake_axes``)."""
    return isinstance(v, tuple) and len(v) == 2 and len(set(v)) == 2 and all(a in (0, 1, 2) for a in v)


@dataclass(frozen=True)
class ExecParams(ParamGroup):
    """Execution knobs. ``dt`` is the control period (arm targets); PhysX steps at
    ``dt / ceil(dt / max_physics_dt)`` with the A.1 trial's solver settings, because the grasp
    holds only there: the A.1 harness lost every cup grasp at 5 ms steps and kept them at 2 ms
    with 20 position iterations (``softhand_grasping.physics``), and a 4 ms step with 10
    iterations dropped the cylinder here on the first lift (measured, see ``execute``). The release
    knobs were tuned on Experiments 1 and 2 in paper mode, whose outcomes are chaotic in each of
    them (the measurements behind each default are in this file's history)."""

    dt: float = param(1.0 / 250.0, lo=0.0, lo_open=True, unit="s", doc="control period")
    max_physics_dt: float = param(1.0 / 500.0, lo=0.0, lo_open=True, unit="s",
                                  doc="largest PhysX step (the grasp holds at 2 ms, see above)")
    solver_position_iterations: int = param(20, lo=1, doc="TGS position iterations (the A.1 trial's)")
    solver_velocity_iterations: int = param(2, lo=0, doc="TGS velocity iterations (the A.1 trial's)")
    joint_speed: float = param(0.8, lo=0.0, lo_open=True, unit="rad/s", doc="arm joint speed along a path")
    joint_accel: float = param(0.4, lo=0.0, lo_open=True, unit="rad/s^2",
                              doc="arm joint acceleration (trapezoidal profile, ``time_scale``)")
    close_time: float = param(1.5, lo=0.0, lo_open=True, unit="s",
                             doc="synergy ramp of a closure (a slower one pushed the lying can as much: the push is "
                                 "geometric)")
    open_time: float = param(0.3, lo=0.0, lo_open=True, unit="s",
                            doc="synergy ramp down of an opening (the release is chaotic; 0.3 s left exp1 closest)")
    open_abduction_last: bool = param(False, choices=(False, True),
                                     doc="abduction joints follow the synergy down only once the flexion joints are "
                                         "open")
    open_wait_max: float = param(2.0, lo=0.0, unit="s",
                                doc="an opening may wait for the fingers to be open (``open_tol``)")
    open_tol: float = param(0.15, lo=0.0, lo_open=True, unit="rad",
                           doc="every finger joint below this: the hand is open")
    place_search: float = param(0.02, lo=0.0, unit="m",
                               doc="a put-down may go on below the planned pose until the object touches the table")
    place_step: float = param(0.002, lo=0.0, lo_open=True, unit="m", doc="per step of that search")
    place_correct_max: float = param(0.04, lo=0.0, unit="m",
                                    doc="a put-down's descent is shifted by the can's observed in-hand offset up to "
                                        "this")
    release_lift: float = param(0.0, lo=0.0, unit="m",
                               doc="palm rise before a put-down's opening (0: off; a rise let the fingers re-grip "
                                   "the can)")
    release_yield_force: float = param(1.5, lo=0.0, unit="N",
                                      doc="finger push on the can above which the opening palm yields sideways "
                                          "(yielding_open; 0: plain ramp)")
    release_yield_step: float = param(0.004, lo=0.0, lo_open=True, unit="m", doc="one yielding step of the palm")
    release_yield_every: int = param(5, lo=1, unit="control periods",
                                    doc="between two reads of the fingers' push (5: 20 ms)")
    release_yield_max: float = param(0.04, lo=0.0, unit="m", doc="the palm yields at most this far")
    release_ease_max: float = param(0.02, lo=0.0, unit="m",
                                   doc="palm rise allowed while easing the can's weight onto the table before "
                                       "opening (yielding_open)")
    release_ease_step: float = param(0.001, lo=0.0, lo_open=True, unit="m", doc="one easing step of the palm")
    release_yield_extra: float = param(0.3, lo=0.0, unit="s",
                                      doc="the palm goes on yielding after the ramp (the fingers still open)")
    retreat_speed: float = param(0.8, lo=0.0, lo_open=True, unit="rad/s",
                                doc="joint speed of a retreat (0.1 did not help: 18.9 cm, measured)")
    release_shake_axes: tuple = param((0, 1), check=_axis_pair, text="two distinct palm-frame axes out of 0, 1, 2",
                                     doc="palm-frame axes of the shake after an opening ((0, 1): normal and across)")
    release_shake: float = param(0.01, lo=0.0, unit="m",
                                doc="amplitude of the palm's shake after a put-down's opening (fingers still curled)")
    release_press: float = param(0.003, lo=0.0, unit="m", doc="the palm goes down onto the can during that shake")
    release_guard: float = param(0.01, lo=0.0, lo_open=True, unit="m",
                                doc="a put-down's retreat stops when the can rises or slides this much ...")
    release_guard_tilt_deg: float = param(5.0, lo=0.0, hi=180.0, lo_open=True, unit="deg",
                                         doc="... or tips this much with the hand, ...")
    release_retries: int = param(2, lo=0, doc="... goes back down, shakes and tries again this many times")
    regrasp_tol: float = param(0.003, lo=0.0, unit="m",
                              doc="an approach is shifted onto the observed object beyond this offset")
    regrasp_max: float = param(0.05, lo=0.0, unit="m", doc="... and up to this one (beyond: the monitor's business)")
    regrasp_yaw_max_deg: float = param(30.0, lo=0.0, hi=180.0, unit="deg",
                                      doc="largest turn of an approach onto a lying can by its observed yaw (0: off)")
    regrasp_yaw_min_deg: float = param(2.0, lo=0.0, hi=180.0, unit="deg", doc="smallest such turn")
    place_correct_yaw_max_deg: float = param(30.0, lo=0.0, hi=180.0, unit="deg",
                                            doc="largest turn of a put-down by the held can's observed yaw (0: off)")
    release_learning: str = param("lying", choices=("off", "lying", "all"),
                                 doc="aim a repeat put-down short by the last release's push: lying cans, all, or "
                                     "off")
    settle_time: float = param(0.3, lo=0.0, unit="s", doc="settling after each segment")
    arm_stiffness: float = param(3000.0, lo=0.0, lo_open=True, unit="N m/rad",
                                 doc="position-controlled LWR joint stiffness")
    arm_damping: float = param(150.0, lo=0.0, unit="N m s/rad", doc="position-controlled LWR joint damping")
    hand_joint_armature: float = param(0.0, lo=0.0, unit="kg m^2",
                                      doc="per finger joint (A.1 uses 1e-5; the scripts were tuned without and lose "
                                          "the can with it)")
    friction: float = param(1.0, lo=0.0, doc="hand and object")
    object_mass: float = param(0.25, lo=0.0, lo_open=True, unit="kg", doc="the experiments' cylinder")
    object_angular_damping: float = param(20.0, lo=0.0, unit="1/s", doc="rolling resistance (see ``_add_cylinder``)")
    record_every: int = param(25, lo=1, unit="steps", doc="steps between animation frames")
    slip_tol: float = param(0.05, lo=0.0, lo_open=True, unit="m",
                           doc="monitor threshold on the object's deviation from the expected pose")
    goal_tol: float = param(0.02, lo=0.0, lo_open=True, unit="m",
                           doc="the object ends within this of the target (success) ...")
    goal_tol_deg: float = param(10.0, lo=0.0, hi=180.0, lo_open=True, unit="deg",
                               doc="... and its axis within this angle")
    recoveries: int = param(0, lo=0,
                           doc="re-places (``execute``'s ``recover``) when a script ends with the object off its "
                               "target")
    recovery_plan_time: float = param(5.0, lo=0.0, lo_open=True, unit="s",
                                     doc="per RRT-Connect query of the way home after a drop (``homing_segments``)")

    def validate(self) -> None:
        super().validate()
        if self.regrasp_tol > self.regrasp_max:
            raise ValueError(f"ExecParams.regrasp_tol = {self.regrasp_tol!r}: must be at most regrasp_max = "
                             f"{self.regrasp_max!r} (the shifted approaches lie between them)")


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
    segment_log: list = field(default_factory=list)  # per segment: object position, deviation, touching links
    legs: list = field(default_factory=list)  # per exchange: object deviation at its end and its worst
    recoveries: list = field(default_factory=list)  # re-places after the script (``execute``'s ``recover``)

    def to_dict(self):
        return {"T_final": self.T_final.tolist(), "position_error_m": self.position_error,
                "angle_error_deg": float(np.rad2deg(self.angle_error)), "success": self.success,
                "segments_done": self.segments_done, "segments_total": self.segments_total,
                "sim_time_s": self.sim_time, "wall_time_s": self.wall_time, "monitor_events": self.monitor_events,
                "segment_log": self.segment_log, "legs": self.legs, "recoveries": self.recoveries}


def pose_error(T: np.ndarray, T_goal: np.ndarray, axis=(0.0, 0.0, 1.0), end_over_end: bool = True) -> tuple[float, float]:
    """(position error m, angle between the symmetry axes rad) of two object poses.

    ``end_over_end``: the cylinder is also symmetric under a half turn about a diameter
    (``experiment_db.FLIP``), so an axis and its opposite are the same physical pose."""
    a = np.asarray(axis, float)
    c = np.clip((T[:3, :3] @ a) @ (T_goal[:3, :3] @ a), -1.0, 1.0)
    if end_over_end:
        c = abs(c)
    return float(np.linalg.norm(T[:3, 3] - T_goal[:3, 3])), float(np.arccos(c))


LYING = 0.7  # a can whose axis has a horizontal part above this lies (``lying_yaw``, ``release_learning``)


def _rz(yaw: float) -> np.ndarray:
    """Rotation about the vertical by ``yaw`` (rad)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _to_sapien_pose(T):
    import sapien
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat()
    return sapien.Pose(T[:3, 3].astype(np.float32), np.array([w, x, y, z], np.float32))


def _from_sapien_pose(p) -> np.ndarray:
    return np.asarray(p.to_transformation_matrix(), float)


CYLINDER_SECTIONS = 24  # sides of the prism that stands for the can (as the A.1 synthesis model)


def _add_cylinder(scene, robot: VitoPlanner, params: ExecParams, T):
    """The cylinder as a free rigid body moved by contact and friction only: a 24-sided convex
    prism (the object model the grasps were synthesised on, ``experiment_db.
    cylinder_object_model``), faces centred on the frame's +-x and +-y so that the lying can
    rests on a face. An exact PhysX cylinder lying on the table rolled away on its own at
    dt 2 ms / 20 iterations (measured: 1 cm in the first second, then 0.4 m/s; no rolling
    resistance in PhysX); a prism on a face is a stable rest."""
    import sapien

    r, h, m = robot.object_radius, robot.object_height, params.object_mass
    a = (np.arange(CYLINDER_SECTIONS) + 0.5) * 2 * np.pi / CYLINDER_SECTIONS
    rc = r / np.cos(np.pi / CYLINDER_SECTIONS)  # circumradius: the faces sit at the can's radius
    ring = np.column_stack([rc * np.cos(a), rc * np.sin(a)])
    v = np.vstack([np.column_stack([ring, np.full(len(a), -h / 2)]),
                   np.column_stack([ring, np.full(len(a), h / 2)])]).astype(np.float32)
    mat = sapien.physx.PhysxMaterial(params.friction, params.friction, 0.0)
    rb = sapien.physx.PhysxRigidDynamicComponent()
    rb.attach(sapien.physx.PhysxCollisionShapeConvexMesh(v, np.ones(3, np.float32), mat))
    Ixx = m * (3 * r**2 + h**2) / 12
    # PhysX has no rolling resistance: a can set down with a little spin rolled off the table
    # (measured, exp2: 0.6 m/s after the release). Angular damping 1/s stands for it; on the
    # carried can it costs I w ~ 1e-3 Nm, nothing against the grip.
    rb.set_angular_damping(params.object_angular_damping)
    rb.set_mass(m)
    rb.set_cmass_local_pose(sapien.Pose())
    rb.set_inertia(np.array([Ixx, Ixx, m * r**2 / 2], np.float32))
    ent = sapien.Entity()
    ent.set_name("cylinder")
    ent.add_component(rb)
    ent.set_pose(_to_sapien_pose(T))
    scene.add_entity(ent)
    return ent


def execute(script: Script, robot: VitoPlanner, params: ExecParams = ExecParams(), record: bool = True,
            monitor: bool = True, perturb=None, debug: bool = False, recover=None) -> ExecResult:
    """Run ``script`` in SAPIEN and measure where the cylinder ends.

    ``perturb(step_index, scene, object_entity)``: optional disturbance hook (the monitor test).
    ``recover(T_observed) -> Script | None`` (beyond the paper): when the script has run to its
    end but the object lies beyond ``params.goal_tol`` / ``goal_tol_deg`` of ``script.T_goal``,
    or the monitor stopped it (a drop), a new script from the observed pose (planned by the
    caller, from the robot's home, where every script ends) runs on in the same scene, up to
    ``params.recoveries`` times; after a drop the robot first opens its hands and goes home
    (:func:`homing_segments`). The run succeeds if the object ends on target and the last
    script ran to its end."""
    import sapien

    from pacman_lab.robots.softhand import SoftHand, SynergyDrive
    from pacman_lab.sim.contacts import contacts_between
    from pacman_lab.sim.scene import add_table, load_urdf, make_scene

    t_wall = time.perf_counter()
    n_sub = max(1, int(np.ceil(params.dt / params.max_physics_dt - 1e-9)))
    scene = make_scene(dt=params.dt / n_sub, ground_z=0.0, static_friction=params.friction,
                       dynamic_friction=params.friction, solver_position_iterations=params.solver_position_iterations,
                       solver_velocity_iterations=params.solver_velocity_iterations)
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
    hands = {e: SynergyDrive(SoftHand(SIDES[e], sr_joints=robot.sr_joints), art) for e in SIDES}
    if params.hand_joint_armature > 0:
        for h in hands.values():
            for j in h.joints:
                j.set_armature(np.array([params.hand_joint_armature], np.float32))
    for h in hands.values():
        h.apply(0.0)
    art.set_qpos(script.q0.astype(np.float32))
    for i in arm_idx:
        joints[i].set_drive_target(float(script.q0[i]))
    add_table(scene, size=(0.725, 1.05), top_z=robot.table_z, center_xy=TABLE_CENTRE, thickness=TABLE_THICKNESS,
              name="table")
    obj = _add_cylinder(scene, robot, params, script.T_start)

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
            for _ in range(n_sub):
                for h in hands.values():  # eta unchanged; refreshes the twin coupling (SynergyDrive.apply)
                    h.apply(h.eta)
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
    lowered_by: dict[int, float] = {}  # put-downs continued below the plan (segment -> m)
    shifted: dict[int, float] = {}  # approaches and put-downs moved onto the observed object (segment -> m)
    turned: dict[int, float] = {}  # approaches and put-downs turned about the vertical by the lying can's yaw (segment -> rad)
    yielded_by: dict[int, float] = {}  # put-down openings during which the palm yielded (segment -> m)
    released_retries: dict[int, int] = {}  # guarded retreats that had to go back down (segment -> times)
    last_cmd: dict = {}  # arm -> last commanded joint targets
    seg_log = []
    done = 0
    segments, leg_names = list(script.segments), list(script.legs)  # grows by the recoveries' scripts
    recoveries = []
    skipped = 0  # segments of a stopped script that were not run (a recovery took over)
    stopped = False  # the monitor stopped the current script (a drop)
    placed: dict = {}  # arm -> (object position, palm rotation) at the end of its put-down's descent
    released = None  # arm whose put-down completes with the current segment
    release_offset: dict = {}  # arm -> the push of its last release, palm frame (``release_learning``)
    aimed: dict = {}  # put-down descents aimed short by a learned release push (segment -> m)

    def idx_key(arm):
        return robot.arm_index[arm].tobytes()

    def run_arm(arm, path, speed=None, stop=None):
        """Drive ``arm`` along ``path``; False if ``stop()`` became true on the way (stopped there)."""
        idx = robot.arm_index[arm]
        # start from the configuration last commanded to this arm (a path corrected
        # against the observed object ends off the plan): no step in the targets
        if idx.tobytes() in last_cmd and np.max(np.abs(last_cmd[idx.tobytes()] - path[0][idx])) > 1e-6:
            p0 = path[0].copy()
            p0[idx] = last_cmd[idx.tobytes()]
            path = np.vstack([densify(np.array([p0, path[0]]), 0.02)[:-1], path])
        last_cmd[idx.tobytes()] = np.asarray(path[-1], float)[idx].copy()
        for qt, vel in time_scale(path, params.joint_speed if speed is None else speed, params.joint_accel, params.dt):
            for i in idx:  # position target + feed-forward velocity: no lag from the damping
                joints[i].set_drive_target(float(qt[i]))
                joints[i].set_drive_velocity_target(float(vel[i]))
            step()
            if debug and nstep % 50 == 0:
                qn = np.asarray(art.get_qpos(), float)
                print(nstep, "obj", np.round(obj.get_pose().p, 3), "arm err", np.round(np.max(np.abs(qn[idx] - qt[idx])), 3),
                      "hand q max", np.round(np.max(np.abs(qn[hands[arm].index])), 2),
                      "touching", sorted({c.a for c in contacts_between(scene, None, "cylinder")}))
            if stop is not None and stop():
                for i in idx:
                    joints[i].set_drive_velocity_target(0.0)
                last_cmd[idx.tobytes()] = np.asarray(qt, float)[idx].copy()
                return False
        return True

    def shake(arm, base):
        """The palm shaken in its own plane, pressed ``release_press`` onto the can (see the open)."""
        q_a = base.copy()
        q_a[robot.arm_index[arm]] = last_cmd[idx_key(arm)]
        T0 = robot.kin.frame_pose(q_a, robot.palm_frame(arm))
        T0[2, 3] -= params.release_press
        for off in [np.zeros(3)] + [sg * params.release_shake * T0[:3, ax] for ax in params.release_shake_axes
                                    for sg in (1, -1)] + [np.zeros(3)]:
            T_s = T0.copy()
            T_s[:3, 3] += off
            q_now = base.copy()
            q_now[robot.arm_index[arm]] = last_cmd[idx_key(arm)]
            mv = robot.straight_line(arm, q_now, T_s, None, n=2)
            if mv is None:
                break
            run_arm(arm, mv, params.retreat_speed)
            step(int(0.1 / params.dt))
        for i in robot.arm_index[arm]:
            joints[i].set_drive_velocity_target(0.0)

    def finger_push(arm) -> np.ndarray:
        """Horizontal sum of the normal forces the can exerts on ``arm``'s fingers (palm and
        knuckle links left out, friction left out)."""
        F = np.zeros(3)
        for c in contacts_between(scene, lambda nm: nm.startswith(SIDES[arm] + "_hand"), "cylinder"):
            if "palm" in c.a or "knuckle" in c.a:
                continue
            nn = np.asarray(c.normal, float)  # from the can into the finger
            F += max(0.0, float(np.asarray(c.force, float) @ nn)) * nn
        F[2] = 0.0
        return F

    def yielding_open(arm, base, ramp_to, n_open: int):
        """The synergy ramp of a put-down's opening (``ramp_to(j)`` sets step ``j`` of ``n_open``), the
        palm yielding to the fingers' push (``ExecParams.release_yield_force``). Returns the
        distance eased and yielded (m)."""
        def palm_step(d):
            q_now = base.copy()
            q_now[robot.arm_index[arm]] = last_cmd[idx_key(arm)]
            T_s = robot.kin.frame_pose(q_now, robot.palm_frame(arm))
            T_s[:3, 3] += d
            mv = robot.straight_line(arm, q_now, T_s, None, n=2)
            if mv is not None:
                run_arm(arm, mv, params.retreat_speed)
            return mv is not None

        # first the palm eases off until the table carries no more than the can's weight: the
        # descent goes to contact and the position-controlled arm presses the can down (26 N,
        # exp1; 73 N through the thumb, exp2 second put-down)
        eased, W = 0.0, params.object_mass * 9.81
        while eased < params.release_ease_max - 1e-9 and sum(
                np.linalg.norm(c.force) for c in contacts_between(scene, "cylinder", "table")) > W:
            if not palm_step(np.array([0.0, 0.0, params.release_ease_step])):
                break
            eased += params.release_ease_step
        yielded, j = 0.0, 0
        n_all = n_open + int(params.release_yield_extra / params.dt)
        while j < n_all:
            j += 1
            if j <= n_open:
                ramp_to(j)
            step()
            if nstep % params.release_yield_every or yielded >= params.release_yield_max - 1e-9:
                continue
            F = finger_push(arm)
            if np.linalg.norm(F) <= params.release_yield_force:
                continue
            if palm_step(params.release_yield_step * F / np.linalg.norm(F)):  # the ramp waits meanwhile
                yielded += params.release_yield_step
        for i in robot.arm_index[arm]:
            joints[i].set_drive_velocity_target(0.0)
        return eased + yielded

    def lying_yaw(a_from, a_to, max_deg: float) -> float:
        """Turn (rad) about the vertical taking the horizontal axis direction ``a_from`` onto
        ``a_to`` (the can is symmetric end over end: the smaller of the two angles), clipped to
        ``max_deg``; 0 when off (``max_deg`` 0), below ``regrasp_yaw_min_deg`` or when either
        axis is not lying (horizontal part below ``LYING``)."""
        if max_deg <= 0 or np.linalg.norm(a_from) < LYING or np.linalg.norm(a_to) < LYING:
            return 0.0
        yaw = float(np.arctan2(a_from[0] * a_to[1] - a_from[1] * a_to[0], a_from @ a_to))
        yaw = (yaw + np.pi / 2) % np.pi - np.pi / 2
        if abs(yaw) < np.deg2rad(params.regrasp_yaw_min_deg):
            return 0.0
        return float(np.clip(yaw, -np.deg2rad(max_deg), np.deg2rad(max_deg)))

    def shifted_path(seg, k: int, d, max_shift: float, n_shift: int, yaw: float = 0.0, pivot=None):
        """``seg.path`` moved by ``d`` (m, world) as straight palm lines (IK): a short shift
        of ``n_shift`` points, then the segment's own line shifted; the plain path when the
        offset is below ``regrasp_tol``, above ``max_shift`` or the IK fails. With ``yaw``
        (rad) the lines are also turned about the vertical through ``pivot``; if the IK fails
        the turn is tried at 3/4, 1/2 and 1/4 of it, then none. Records the shift of segment
        ``k`` in ``shifted`` (and the turn used in ``turned``)."""
        if np.linalg.norm(d) >= max_shift or not (np.linalg.norm(d) > params.regrasp_tol or abs(yaw) > 1e-6):
            return seg.path
        P_a = robot.kin.frame_pose(seg.path[0], robot.palm_frame(seg.arm))
        P_b = robot.kin.frame_pose(seg.path[-1], robot.palm_frame(seg.arm))
        for f in ((1.0, 0.75, 0.5, 0.25, 0.0) if abs(yaw) > 1e-6 else (0.0,)):
            if f == 0.0 and np.linalg.norm(d) <= params.regrasp_tol:
                break
            T_a, T_b = P_a.copy(), P_b.copy()
            if f > 0.0:  # about the vertical through ``pivot`` (the expected object centre)
                Rz = _rz(f * yaw)
                for T in (T_a, T_b):
                    T[:3, :3] = Rz @ T[:3, :3]
                    T[:3, 3] = pivot + Rz @ (T[:3, 3] - pivot)
            T_a[:3, 3] += d
            T_b[:3, 3] += d
            shift = robot.straight_line(seg.arm, seg.path[0], T_a, None, n=n_shift if f == 0.0 else max(n_shift, 9))
            line = robot.straight_line(seg.arm, shift[-1], T_b, None) if shift is not None else None
            if line is not None:
                shifted[k] = float(np.linalg.norm(d))
                turned[k] = float(f * yaw)
                return np.vstack([shift, line])
        return seg.path

    k = -1
    while True:
        k += 1
        if k == len(segments) or stopped:
            # the script is done or stopped by the monitor: put the object back onto the target
            # if it lies off it, from the observed pose
            if recover is None or len(recoveries) >= params.recoveries:
                break
            T_now = _from_sapien_pose(obj.get_pose())
            pe, ae = pose_error(T_now, script.T_goal)
            if not stopped and pe <= params.goal_tol and ae <= np.deg2rad(params.goal_tol_deg):
                break
            rec = {"after_segment": k - 1, "after_drop": stopped, "position_error_m": pe,
                   "angle_error_deg": float(np.rad2deg(ae))}
            recoveries.append(rec)
            q_now = script.q0.copy()
            for a in SIDES:
                if idx_key(a) in last_cmd:
                    q_now[robot.arm_index[a]] = last_cmd[idx_key(a)]
            prefix = []
            if stopped:
                closed = [a for a in SIDES if (hands[a].eta or 0.0) > 0.0]
                try:
                    prefix = homing_segments(robot, q_now, closed, T_now, params.recovery_plan_time, nstep)
                except MotionPlanningError as err:
                    rec["script"] = f"no way home ({err})"
                    break
                q_now = robot.home()
            new = recover(T_now)
            if new is None:
                rec["script"] = None
                break
            if np.max(np.abs(q_now[arm_idx] - new.q0[arm_idx])) > 1e-3:
                raise RuntimeError("a recovery script must start where the robot is (its home, the end of every script)")
            rec["script"] = {"segments": len(prefix) + len(new.segments), "legs": list(new.legs)}
            if stopped:
                skipped += len(segments) - k
                del segments[k:]
                stopped = False
            lid = len(leg_names)
            segments += [replace(sg, leg=lid) for sg in prefix]
            segments += [replace(sg, leg=None if sg.leg is None else sg.leg + lid) for sg in new.segments]
            leg_names += [f"re-place {len(recoveries)}: {x}" for x in new.legs] if new.legs else []
        seg = segments[k]
        if seg.path is not None:
            idx = robot.arm_index[seg.arm]

            put_down = (seg.kind == "retreat" and k >= 2 and segments[k - 1].kind == "open"
                        and segments[k - 2].kind == "descend" and segments[k - 1].arm == seg.arm)

            def run_path(path):
                if not (put_down and params.release_guard > 0):
                    run_arm(seg.arm, path, params.retreat_speed if seg.kind == "retreat" else None)
                    return
                # the first retreat after a put-down is guarded: if the can comes up with the hand
                # (still pinched by curled fingers, see the open) the hand goes back down, shakes
                # and tries again; without it the can was lifted 10 cm and flung up to 4 m (measured,
                # exp1 with a 5 mm shake: 418.9 cm final without the guard, 2.6 cm with it)
                T0 = _from_sapien_pose(obj.get_pose())

                def disturbed():
                    # the can rises with the hand, or is tipped or dragged by it (a tipped can
                    # barely rises: measured, exp1 left hand, 90 deg tipped with no 1 cm rise)
                    T = _from_sapien_pose(obj.get_pose())
                    tilt = np.arccos(np.clip(abs(T[:3, 2] @ T0[:3, 2]), -1.0, 1.0))
                    return (T[2, 3] > T0[2, 3] + params.release_guard
                            or np.linalg.norm(T[:2, 3] - T0[:2, 3]) > params.release_guard
                            or tilt > np.deg2rad(params.release_guard_tilt_deg))

                q_start = path[0].copy()
                q_start[idx] = last_cmd[idx_key(seg.arm)] if idx_key(seg.arm) in last_cmd else path[0][idx]
                for attempt in range(params.release_retries + 1):
                    last = attempt == params.release_retries
                    ok = run_arm(seg.arm, path, params.retreat_speed,
                                 None if last else disturbed)
                    if ok:
                        return
                    released_retries[k] = attempt + 1
                    q_now = path[0].copy()
                    q_now[idx] = last_cmd[idx_key(seg.arm)]
                    run_arm(seg.arm, densify(np.array([q_now, q_start]), 0.02), params.retreat_speed)
                    step(int(params.settle_time / params.dt))
                    if params.release_shake > 0:
                        shake(seg.arm, q_start)

            if seg.kind == "approach" and seg.T_obj_expected is not None and params.regrasp_tol > 0:
                # grasp the object where it is: after a release or in the other hand it lies a
                # few cm from the planned pose, and closing on the planned pose pushed it away
                # (measured, exp2 left hand: 2.5 cm off after the release, pushed 7 cm). The
                # approach line is shifted by the observed offset (straight palm lines, IK).
                d = np.asarray(obj.get_pose().p, float) - seg.T_obj_expected[:3, 3]
                # a lying can also turns about the vertical when released (measured, exp2: 12-14
                # deg after the first put-down); the approach turns with it
                yaw = lying_yaw(seg.T_obj_expected[:2, 2], _from_sapien_pose(obj.get_pose())[:2, 2],
                                params.regrasp_yaw_max_deg)
                run_path(shifted_path(seg, k, d, params.regrasp_max, 3, yaw, seg.T_obj_expected[:3, 3].copy()))
            elif seg.kind == "descend" and seg.holder == seg.arm and params.place_correct_max > 0:
                # put the can down where the plan wants it, not where the in-hand offset takes it:
                # it sits in the hand up to ~2 cm off the database's in-hand pose (measured, exp1
                # left hand: 2.2 cm off the target after the descent). The descent is shifted
                # horizontally by the observed offset (straight palm lines, IK).
                d = seg.T_obj_expected[:3, 3] - np.asarray(obj.get_pose().p, float)
                d[2] = 0.0
                yaw = lying_yaw(_from_sapien_pose(obj.get_pose())[:2, 2], seg.T_obj_expected[:2, 2],
                                params.place_correct_yaw_max_deg)  # the can's in-hand yaw off the plan
                lying = np.linalg.norm(_from_sapien_pose(obj.get_pose())[:2, 2]) > LYING
                if seg.arm in release_offset and (params.release_learning == "all" or
                                                  (params.release_learning == "lying" and lying)):
                    # this hand has put the can down before: aim short by what that release did
                    # (in the palm frame, turned with the descent: see ``release_learning``)
                    R = _rz(yaw) @ robot.kin.frame_pose(seg.path[-1], robot.palm_frame(seg.arm))[:3, :3]
                    aim = -(R @ release_offset[seg.arm])
                    aim[2] = 0.0
                    d = d + aim
                    if np.linalg.norm(d) >= params.place_correct_max:
                        d *= 0.95 * params.place_correct_max / np.linalg.norm(d)
                    aimed[k] = float(np.linalg.norm(aim))
                run_path(shifted_path(seg, k, d, params.place_correct_max, 5, yaw, np.asarray(obj.get_pose().p, float)))
            elif seg.kind in ("lift", "retreat") and idx.tobytes() in last_cmd and \
                    np.max(np.abs(last_cmd[idx.tobytes()] - seg.path[0][idx])) > 1e-6:
                # after a shifted approach: lift straight up from where the hand grasped (going
                # back to the planned grasp pose first dragged the can along the table and out)
                q_a = seg.path[0].copy()
                q_a[idx] = last_cmd[idx.tobytes()]
                T_a = robot.kin.frame_pose(q_a, robot.palm_frame(seg.arm))
                T_b = T_a.copy()
                T_b[:3, 3] += (robot.kin.frame_pose(seg.path[-1], robot.palm_frame(seg.arm))[:3, 3]
                               - robot.kin.frame_pose(seg.path[0], robot.palm_frame(seg.arm))[:3, 3])
                up_path = robot.straight_line(seg.arm, q_a, T_b, None)
                run_path(up_path if up_path is not None else seg.path)
            else:
                run_path(seg.path)
            if seg.kind == "descend" and params.place_search > 0:
                # put down against the observed object: the can sits in the hand up to ~1.5 cm
                # off the database's in-hand pose, so the planned descent may end with it still
                # in the air, wedged in the fingers, which then cannot open and drag it along on
                # the retreat (measured, exp1 left hand: 5 mm up, moved 11 cm by the retreat).
                # Go on down in small straight steps until it touches the table.
                q_cmd, lowered = seg.path[-1].copy(), 0.0
                q_cmd[idx] = last_cmd[idx_key(seg.arm)]  # the end of the descent as run (maybe shifted)
                while lowered < params.place_search - 1e-9 and not contacts_between(scene, "cylinder", "table"):
                    T_p = robot.kin.frame_pose(q_cmd, robot.palm_frame(seg.arm))
                    T_p[2, 3] -= params.place_step
                    ext = robot.straight_line(seg.arm, q_cmd, T_p, None, n=2)
                    if ext is None:
                        break
                    run_path(ext)
                    step(int(0.05 / params.dt))
                    q_cmd, lowered = ext[-1].copy(), lowered + params.place_step
                lowered_by[k] = lowered
            if seg.kind == "descend" and seg.holder == seg.arm:
                # where the can was put, and the palm then: the release's push is measured from here
                q_end = seg.path[-1].copy()
                q_end[idx] = last_cmd[idx_key(seg.arm)]
                placed[seg.arm] = (np.asarray(obj.get_pose().p, float),
                                   robot.kin.frame_pose(q_end, robot.palm_frame(seg.arm))[:3, :3])
            if put_down and seg.arm in placed:
                released = seg.arm  # the put-down is complete after this retreat's settling
        else:
            drive = hands[seg.arm]
            eta0 = float(drive.eta or 0.0)
            prev = segments[k - 1] if k > 0 else None
            if (seg.kind == "open" and params.release_lift > 0 and prev is not None and prev.kind == "descend"
                    and prev.arm == seg.arm and idx_key(seg.arm) in last_cmd):
                # a put-down ends with the arm pressing the can onto the table (the descent goes to
                # contact): ease the palm up a little before opening, so that the fingers are not
                # pinned between the can and the table
                q_a = prev.path[-1].copy()
                q_a[robot.arm_index[seg.arm]] = last_cmd[idx_key(seg.arm)]
                T_u = robot.kin.frame_pose(q_a, robot.palm_frame(seg.arm))
                T_u[2, 3] += params.release_lift
                ease = robot.straight_line(seg.arm, q_a, T_u, None, n=3)
                if ease is not None:
                    run_arm(seg.arm, ease)
            n = max(1, int((params.close_time if seg.kind == "close" else params.open_time) / params.dt))
            ordered = seg.kind == "open" and params.open_abduction_last
            if ordered:
                drive.hold_abduction(eta0)
            if (seg.kind == "open" and params.release_yield_force > 0 and prev is not None and prev.kind == "descend"
                    and prev.arm == seg.arm and idx_key(seg.arm) in last_cmd):
                # a put-down: the palm yields to the opening fingers' push (``release_yield_force``)
                yielded_by[k] = yielding_open(seg.arm, prev.path[-1],
                                              lambda j: drive.apply(eta0 + (seg.eta - eta0) * j / n), n)
                n_ramp = 0
            else:
                n_ramp = n
            for j in range(1, n_ramp + 1):
                drive.apply(eta0 + (seg.eta - eta0) * j / n)
                step()
                if debug and nstep % 25 == 0:
                    print(nstep, "hand", np.round(obj.get_pose().p, 3), np.round(obj.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent).get_angular_velocity(), 2),
                          sorted({c.a for c in contacts_between(scene, None, "cylinder")}))
            if seg.kind == "open":
                # the hand opens by its springs only; a finger still curled when the arm
                # retreats springs open on the way and flicks the can (measured, exp2: a joint
                # at 1.53 rad at the retreat's start, the can pushed 5.7 cm). Wait until open.
                qi = hands[seg.arm].index

                def wait_open(idx):
                    for _ in range(int(params.open_wait_max / params.dt)):
                        if np.max(np.abs(np.asarray(art.get_qpos(), float)[idx])) < params.open_tol:
                            break
                        step()

                if ordered:
                    # uncurl first, then un-spread: see ``ExecParams.open_abduction_last``
                    wait_open(qi[drive.hand.is_half])
                    for j in range(1, n + 1):
                        drive.hold_abduction(eta0 * (1.0 - j / n))
                        step()
                    drive.hold_abduction(None)
                wait_open(qi)
                if (params.release_shake > 0 and prev is not None and prev.kind == "descend" and prev.arm == seg.arm
                        and np.max(np.abs(np.asarray(art.get_qpos(), float)[qi])) >= params.open_tol):
                    # fingers still curled after a put-down: the index and little fingers, free
                    # (not touching) in the grasp, swing into the can's side as the synergy goes
                    # down (abduction returns while they are still curled) and pinch it with 7-8 N;
                    # friction then keeps them curled and the retreat lifts the can 10 cm (measured,
                    # exp1 left hand, traced). With the palm pressing the can onto the table (its
                    # friction holds the can), shake the palm in its own plane so that each stroke
                    # unloads a fingertip. Measured, exp1: 2.4 cm final with it (open_time 0.3),
                    # 3.7 cm without; fragile (42 cm at 15 mm amplitude, 30 cm at open_time 1.5).
                    shake(seg.arm, prev.path[-1])
        if seg.path is not None:
            for i in robot.arm_index[seg.arm]:
                joints[i].set_drive_velocity_target(0.0)
        step(int(params.settle_time / params.dt))
        if perturb is not None:
            perturb(k, scene, obj)
        done = k + 1
        T_now = _from_sapien_pose(obj.get_pose())
        if released is not None:
            p0, R0 = placed.pop(released)
            push = T_now[:3, 3] - p0
            push[2] = 0.0
            release_offset[released] = R0.T @ push  # in the palm frame of that put-down
            released = None
        touch = sorted({c.a for c in contacts_between(scene, lambda n: n.endswith("_link") and "hand" in n, "cylinder")})
        seg_log.append({"segment": k, "kind": seg.kind, "arm": SIDES[seg.arm], "t": nstep * params.dt,
                        "lowered_m": lowered_by.get(k, 0.0), "approach_shifted_m": shifted.get(k, 0.0),
                        "approach_turned_deg": float(np.rad2deg(turned.get(k, 0.0))),
                        "retreat_retries": released_retries.get(k, 0), "release_yield_m": yielded_by.get(k, 0.0),
                        "release_aim_m": aimed.get(k, 0.0),
                        "object_xyz": T_now[:3, 3].tolist(),
                        "deviation_m": (float(np.linalg.norm(T_now[:3, 3] - seg.T_obj_expected[:3, 3]))
                                        if seg.T_obj_expected is not None else None),
                        "hand_links_touching": touch})
        if debug:
            print(seg_log[-1])
        if monitor and seg.T_obj_expected is not None:
            dev = float(np.linalg.norm(T_now[:3, 3] - seg.T_obj_expected[:3, 3]))
            if dev > params.slip_tol:
                events.append({"segment": k, "kind": seg.kind, "deviation_m": dev, "observed": T_now.tolist()})
                stopped = True
    T_final = _from_sapien_pose(obj.get_pose())
    pe, ae = pose_error(T_final, script.T_goal)
    legs = []
    for li, name in enumerate(leg_names):
        logs = [l for l, sg in zip(seg_log, segments) if sg.leg == li and l["deviation_m"] is not None]
        if logs:
            legs.append({"leg": li, "step": name, "segments": len(logs), "end_deviation_m": logs[-1]["deviation_m"],
                         "max_deviation_m": max(l["deviation_m"] for l in logs), "object_xyz": logs[-1]["object_xyz"]})
    html = ""
    if record and frames:
        viz.animate(frames, fps=1.0 / (params.dt * params.record_every))
        html = viz.to_html("A.6 handoff execution")
    ok = bool(pe <= params.goal_tol and ae <= np.deg2rad(params.goal_tol_deg) and not stopped)
    return ExecResult(T_final, pe, ae, ok, done, len(segments) + skipped, nstep * params.dt, time.perf_counter() - t_wall,
                      events, track, html, seg_log, legs, recoveries)
