"""Cartesian <-> semantic conversions (A.6 Sec. IV-B and IV-D).

Cartesian-to-semantic (Sec. IV-B): the workspace whose polygon contains the object's x-y
position; the non-movable end-effectors reaching it; the grasp of those whose stored object
pose matches the observed one *up to translations and rotations about the end-effector's
normal* (for the table: the world z axis). Two object poses differ only by such a motion iff
they see the normal ``n`` in the same direction in the object frame, so the test compares
``R_obs^T n`` with the grasp's ``R_g^T n`` (and, for an object with a symmetry axis ``a``,
only the angle of the normal to ``a``).

Semantic-to-Cartesian (Sec. IV-D): (1) the plan is simplified (a run of type-1 arcs
``S(e,g,w_1) ... S(e,g,w_n)`` becomes one move to ``w_n``); (2) every grasp transition gets an
object pose: the given initial/target poses where the object has not moved, else an exchange
pose at the centroid of the transition's workspace polygon, ``EXCHANGE_Z_HANDOFF`` above the
table for a hand-to-hand transition (orientation: initial guess aligning each hand's approach
with its preferred direction, then a local search) or resting on the table for a table
transition (only rotations about the table normal are searched); (3) a local inverse
kinematics search (Pinocchio, :func:`pacman_lab.robots.kinematics.solve_ik`) on the arms
involved must find every grasp's approach and final palm pose; (4) the arc whose IK fails is
reported, removed from the graph and Dijkstra runs again (:func:`plan_and_convert`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import networkx as nx
import numpy as np
from scipy.spatial.transform import Rotation

from .builders import pose_mat
from .database import Snapshot
from .graph import State
from .planner import NoPathError, Plan, plan

EXCHANGE_Z_HANDOFF = 0.35  # m above the table top (the original planner, CentroEPiaggio/planning_dm)
FLIP = np.diag([1.0, -1.0, -1.0, 1.0])  # half turn about the object's x axis (experiment_db.FLIP)
PLACE_LIFT = 0.08  # m, straight vertical lift before a put-down (execution.LIFT)
EXCHANGE_Z_TABLE = 0.06  # m (original planner, object frame height of their cylinder on the table)


class ConversionError(RuntimeError):
    pass


# ------------------------------------------------------------------------------------------
# Sec. IV-B
# ------------------------------------------------------------------------------------------
def normal_mismatch(R_obs: np.ndarray, R_grasp: np.ndarray, normal=(0.0, 0.0, 1.0), symmetry_axis=None) -> float:
    """Angle (rad) between two object orientations modulo rotations about ``normal`` (world).

    ``R_obs``: observed object rotation in the world; ``R_grasp``: the object rotation the
    grasp implies (in the end-effector frame, whose z is ``normal``). With a ``symmetry_axis``
    (object frame) rotations of the object about it are also ignored.
    """
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    a = R_obs.T @ n
    b = R_grasp.T @ np.array([0.0, 0.0, 1.0])
    if symmetry_axis is None:
        return float(np.arccos(np.clip(a @ b, -1.0, 1.0)))
    s = np.asarray(symmetry_axis, float) / np.linalg.norm(symmetry_axis)
    return float(abs(np.arccos(np.clip(a @ s, -1, 1)) - np.arccos(np.clip(b @ s, -1, 1))))


def workspace_of(db: Snapshot, xy) -> int:
    for w in sorted(db.workspaces):
        if db.workspaces[w].contains(xy):
            return w
    raise ConversionError(f"object position ({xy[0]:.3f}, {xy[1]:.3f}) lies in no workspace")


def cartesian_to_semantic(db: Snapshot, T_obj: np.ndarray, object_id: int = 1, tol: float = np.deg2rad(20.0)) -> State:
    """``S(e, g, w)`` of an object resting at world pose ``T_obj`` (Sec. IV-B steps 1-3)."""
    w = workspace_of(db, T_obj[:2, 3])
    sym = db.objects[object_id].symmetry_axis if object_id in db.objects else None
    best = (np.inf, None)
    for g in db.grasps.values():
        ee = db.end_effectors[g.end_effector_id]
        if g.object_id != object_id or ee.movable or w not in db.reachability[ee.id]:
            continue
        R_g = pose_mat(g.object_in_hand)[:3, :3]  # object in the EE (table) frame
        d = normal_mismatch(T_obj[:3, :3], R_g, symmetry_axis=sym)
        if d < best[0]:
            best = (d, State(ee.id, g.id, w))
    if best[1] is None:
        raise ConversionError(f"no non-movable end-effector with grasps of object {object_id} reaches workspace {w}")
    if best[0] > tol:
        raise ConversionError(
            f"no table grasp matches the object pose in workspace {w}: best {np.rad2deg(best[0]):.1f} deg "
            f"(grasp {best[1].g}) > {np.rad2deg(tol):.1f} deg"
        )
    return best[1]


# ------------------------------------------------------------------------------------------
# Sec. IV-D
# ------------------------------------------------------------------------------------------
# Before an arc is removed (``plan_and_convert``), the conversion backtracks: a transition that
# finds no exchange pose asks the one before for its next solution, at most BACKTRACKS times in
# all (``semantic_to_cartesian``); then it runs once more with WIDER_IK more IK seeds per arm.
# Measured, exp2 (paper database): with the robot's 600 seeds per arm, seeds 3 and 4 lost their
# only route (the left put-down at the target; the right put-down in Shared). 1,400 more seeds
# converted seed 3 but not seed 4, nor did 3,400 or 6,000: its put-down failed on the straight
# carry from the IK branch of the pick before it, and backtracking to another pick converts it.
# With backtracking, every seed 0-4 of both experiments converts without the wider seeds (measured);
# they stay as the last try before an arc is removed. Seed 0 never fails, so neither search changes it.
WIDER_IK = 1400
BACKTRACKS = 6


@dataclass
class Step:
    """One command of the simplified plan. ``kind``: ``move`` or ``transition``."""

    kind: str
    src: State
    dst: State
    moves: list[State] = field(default_factory=list)  # the collapsed workspace sequence of a move

    def __str__(self):
        return f"{self.kind}: {self.src} -> {self.dst}"


def simplify(states: list[State]) -> list[Step]:
    """Collapse runs of same-grasp workspace changes into one move (Sec. IV-D)."""
    steps: list[Step] = []
    for a, b in zip(states[:-1], states[1:]):
        if a.g == b.g:  # type 1
            if steps and steps[-1].kind == "move" and steps[-1].dst == a:
                steps[-1].dst = b
                steps[-1].moves.append(b)
            else:
                steps.append(Step("move", a, b, [a, b]))
        else:
            steps.append(Step("transition", a, b))
    return steps


class DualArm(Protocol):
    """What the conversion needs from the robot (see :mod:`.robot`)."""

    table_z: float

    def movable(self, ee: int) -> bool: ...
    def ik(self, ee: int, T_palm: np.ndarray, q_seed: np.ndarray) -> tuple[np.ndarray, bool]: ...
    def preferred_direction(self, ee: int, point: np.ndarray) -> np.ndarray: ...
    def home(self) -> np.ndarray: ...
    arm_index: dict
    def collision_free(self, q: np.ndarray, T_obj: np.ndarray | None = None, holding=None) -> bool: ...


@dataclass
class Exchange:
    """The Cartesian data of one transition: where the object is and how each arm holds it."""

    step: Step
    T_obj: np.ndarray
    q: np.ndarray  # whole-robot configuration with the involved arms at their final grasp poses
    q_approach: dict[int, np.ndarray]  # per involved hand: configuration at the approach start
    tries: int
    lines: dict = field(default_factory=dict)  # per hand: straight palm-line paths from q (see _hand_ik)

    def to_dict(self):
        return {"step": str(self.step), "T_obj": self.T_obj.tolist(), "tries": self.tries}


@dataclass
class CartesianPlan:
    plan: Plan
    steps: list[Step]
    exchanges: list[Exchange]
    T_start: np.ndarray
    T_goal: np.ndarray

    def to_dict(self):
        return {"plan": self.plan.to_dict(), "steps": [str(s) for s in self.steps],
                "exchanges": [e.to_dict() for e in self.exchanges]}


def palm_pose(db: Snapshot, grasp_id: int, T_obj: np.ndarray, waypoint: int = -1) -> np.ndarray:
    """World palm pose of a grasp's stored trajectory waypoint (Sec. IV-E: object frame -> world)."""
    return T_obj @ pose_mat(db.grasps[grasp_id].ee_trajectory[waypoint])


def held_palm_pose(db: Snapshot, grasp_id: int, T_obj: np.ndarray, waypoint: int = -1) -> np.ndarray:
    """World palm pose of a hand that *holds* the object by ``grasp_id`` with the object at
    ``T_obj``: through the grasp's stored final in-hand object pose (Sec. III-B), not the
    approach's nominal one. A closing SoftHand pulls the can up to 2.5 cm off the nominal pose
    (A.1 trials); placing or handing over by the nominal pose put it that far off the planned
    spot (measured: 1.5-1.7 cm in every carried segment). ``waypoint`` 0: the approach start
    in the same relation (the retreat after a release)."""
    g = db.grasps[grasp_id]
    T_fin = T_obj @ np.linalg.inv(pose_mat(g.object_in_hand))
    if waypoint in (-1, len(g.ee_trajectory) - 1):
        return T_fin
    return T_fin @ np.linalg.inv(pose_mat(g.ee_trajectory[-1])) @ pose_mat(g.ee_trajectory[waypoint])


def resting_pose(db: Snapshot, table_grasp: int, xy, yaw: float, table_z: float) -> np.ndarray:
    """Object pose on the table for a table grasp, at ``xy`` rotated by ``yaw`` about the normal."""
    T_table = np.eye(4)
    T_table[:3, :3] = Rotation.from_euler("z", yaw).as_matrix()
    T_table[:3, 3] = (xy[0], xy[1], table_z)
    return T_table @ pose_mat(db.grasps[table_grasp].object_in_hand)


def _hand_ik(robot: DualArm, db: Snapshot, ee: int, gid: int, T_obj, q_seed, holding=(), lift: float = 0.0):
    """IK of the final grasp pose and the approach start of hand ``ee``: (q_final, q_approach,
    lines) or None. ``lines`` holds the joint paths of the straight palm lines the execution
    follows, each starting at q_final: ``"approach"`` (to the approach start, the grasp's stored
    trajectory; executed backwards to grasp and forwards to retreat) and, with ``lift`` > 0 (a
    hand that puts the object on the table), ``"lift"`` (straight up by ``lift`` m).

    Solutions must be collision-free (robot, table, object; the hands in ``holding`` may touch
    it), and the straight lines must exist on the final configuration's IK branch: a final
    configuration from which the approach needs an IK branch change was executed as a
    joint-space line that swept the hand through the can (measured, exp1)."""
    hold = tuple(holding) + (ee,)
    T_fin, T_app = palm_pose(db, gid, T_obj, -1), palm_pose(db, gid, T_obj, 0)
    line_fn = getattr(robot, "straight_line", None)
    found: dict = {}

    def valid(q):
        if not robot.collision_free(q, T_obj, holding=hold):
            return False
        if line_fn is None:
            return True
        lines = {"approach": line_fn(ee, q, T_app, lambda x: robot.collision_free(x, T_obj, holding=hold))}
        if lift > 0:
            T_up = T_fin.copy()
            T_up[2, 3] += lift
            lines["lift"] = line_fn(ee, q, T_up, lambda x: robot.collision_free(x, T_obj, holding=hold))
        if any(v is None for v in lines.values()) or not robot.collision_free(lines["approach"][-1], T_obj, holding=tuple(holding)):
            return False
        found[np.asarray(q, float).tobytes()] = lines
        return True

    q_fin, ok = robot.ik(ee, T_fin, q_seed, valid=valid)
    if not ok:
        return None
    if line_fn is not None:
        lines = found[np.asarray(q_fin, float).tobytes()]
        return q_fin, lines["approach"][-1].copy(), lines
    q_app, ok = robot.ik(ee, T_app, q_fin, valid=lambda q: robot.collision_free(q, T_obj, holding=tuple(holding)))
    if not ok:
        return None
    return q_fin, q_app, {}


def _carry_ik(robot: DualArm, db: Snapshot, ee: int, gid: int, T_obj, q_from, onto_table: bool):
    """The holding hand ``ee`` carries the object from configuration ``q_from`` (the start of its
    carry) to the exchange pose ``T_obj`` on straight palm lines of the current IK branch (the
    local IK search of Sec. IV-D, continued along the motion): across at the carrying height
    and, onto the table, straight down. Returns (q_final, q_approach, lines) as
    :func:`_hand_ik`, with ``lines["carry"]`` (and ``lines["down"]``), or None.

    An exchange configuration chosen by IK alone was often on another branch than the one the
    can was picked up on; the arm then had to reconfigure with the can in hand, and every such
    joint-space or RRT motion flung or dropped it (measured: exp1 left put-down, exp2 right
    put-down)."""
    line_fn = robot.straight_line
    T_fin, T_app = held_palm_pose(db, gid, T_obj, -1), held_palm_pose(db, gid, T_obj, 0)
    rel = np.linalg.inv(T_fin) @ T_obj  # the object in the palm frame, constant while carried
    palm = robot.palm_frame(ee)
    floor = robot.table_z + min(robot.object_radius, robot.object_height / 2) - 0.01

    def carried(x):
        T = robot.kin.frame_pose(x, palm) @ rel
        return T[2, 3] >= floor and robot.collision_free(x, T, holding=(ee,), moving=ee)

    T_from = robot.kin.frame_pose(q_from, palm)
    lines = {}
    if onto_table:
        T_top = T_fin.copy()
        T_top[2, 3] += max(PLACE_LIFT, T_from[2, 3] - T_fin[2, 3])
        lines["carry"] = line_fn(ee, q_from, T_top, carried, n=31)
        if lines["carry"] is None:
            return None
        lines["down"] = line_fn(ee, lines["carry"][-1], T_fin, carried)
        if lines["down"] is None:
            return None
        q_fin = lines["down"][-1].copy()
    else:
        lines["carry"] = line_fn(ee, q_from, T_fin, carried, n=31)
        if lines["carry"] is None:
            return None
        q_fin = lines["carry"][-1].copy()
    # the retreat after the release: back along the grasp's approach (the hand may touch the object)
    lines["approach"] = line_fn(ee, q_fin, T_app, lambda x: robot.collision_free(x, T_obj, holding=(ee,), moving=ee))
    if lines["approach"] is None:
        return None
    return q_fin, lines["approach"][-1].copy(), lines


def candidate_orientations(db: Snapshot, robot: DualArm, hands: list[tuple[int, int]], point, rng, n: int):
    """Object rotations for a hand-to-hand exchange, best aligned first (Sec. IV-D).

    Score: sum over the hands of the cosine between the palm's approach direction (palm
    normal, +x of the palm frame, mapped to the world) and the hand's preferred direction.
    """
    cands = Rotation.random(n, random_state=int(rng.integers(2**31))).as_matrix()
    score = np.zeros(n)
    for ee, gid in hands:
        approach_obj = pose_mat(db.grasps[gid].ee_trajectory[-1])[:3, 0]
        pref = robot.preferred_direction(ee, point)
        score += np.einsum("kij,j,i->k", cands, approach_obj, pref)
    return cands[np.argsort(-score)]


def _symmetry_axis(db: Snapshot):
    axes = [o.symmetry_axis for o in db.objects.values()]
    return None if not axes or axes[0] is None else np.asarray(axes[0], float)


def _axis_rotation(axis, angle: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(np.asarray(axis, float) * angle).as_matrix()
    return T


def _azimuths(n: int) -> np.ndarray:
    """0, +d, -d, +2d, ... : the nominal pose first, then its neighbours."""
    d = 2 * np.pi / n
    k = np.arange(n)
    return np.where(k % 2 == 1, 1, -1) * ((k + 1) // 2) * d


def exchange_pose(db: Snapshot, robot: DualArm, step: Step, q: np.ndarray, rng, fixed_T: np.ndarray | None = None,
                  extra_hands: list[tuple[int, int]] = (), max_tries: int = 12,
                  T_ref: np.ndarray | None = None, carry_from: np.ndarray | None = None,
                  end_over_end: bool = False, skip: int = 0) -> Exchange | None:
    """Object pose + IK for a transition ``step`` (None if the local IK search fails).

    ``skip``: pass over this many solutions (in the order they would be returned) and return the
    next one: the conversion's backtracking asks an earlier step for another solution.

    ``fixed_T``: the object does not move (initial or target pose, or resting where it was
    put): only the IK of the involved hands is solved. ``extra_hands``: further (ee, grasp)
    that must reach the same pose (e.g. the hand that picks up again after a table
    placement). ``T_ref``: the object's current pose; an aerial exchange then keeps its
    orientation up to a turn about the vertical (else: random orientations, best aligned first).
    ``carry_from``: the configuration where the giving hand starts carrying the object here
    (its arm solved by :func:`_carry_ik`, on straight lines from there). ``end_over_end``: the
    object is also symmetric under a half turn about a diameter (a cylinder): the same
    physical pose is tried with its frame turned over too, which takes the same grasp with the
    hand turned round (measured, exp2: every right-hand pick of the lying can had a joint
    within 0.03 rad of its limit, and no straight carry left from there)."""
    hands = [(s.e, s.g) for s in (step.src, step.dst) if robot.movable(s.e)]
    table = [s for s in (step.src, step.dst) if not robot.movable(s.e)]
    w = db.workspaces[step.dst.w]
    c = w.centroid()
    sym = _symmetry_axis(db)
    if fixed_T is not None:
        # the object does not move; for a symmetric object every rotation about its axis is
        # the same physical pose, so the grasp may be taken at any azimuth
        poses = [fixed_T] if sym is None else [fixed_T @ _axis_rotation(sym, a) for a in _azimuths(max_tries)]
        if end_over_end:
            poses += [P @ FLIP for P in poses]
    elif table:
        # put down: 2 x max_tries turns about the table normal (15 deg at the default); the
        # carry there and the next hand's grasp both have to exist (exp2: 2 of 12 turns had
        # the carry, none of them the left hand's grasp)
        poses = [resting_pose(db, table[0].g, c, y, robot.table_z) for y in _azimuths(2 * max_tries)]
        if end_over_end:
            poses += [P @ FLIP for P in poses]
    else:
        point = np.array([c[0], c[1], robot.table_z + EXCHANGE_Z_HANDOFF])
        poses = []
        if T_ref is not None:
            # the object keeps the orientation it is carried in, turned about the vertical only:
            # tilting a can held from the top while carrying it there flung it off the hand
            # (measured, exp1 with random orientations: 3.2 m)
            cands = np.array([_axis_rotation((0, 0, 1), y)[:3, :3] @ T_ref[:3, :3] for y in _azimuths(4 * max_tries)])
            score = np.zeros(len(cands))
            for ee, gid in hands:
                approach_obj = pose_mat(db.grasps[gid].ee_trajectory[-1])[:3, 0]
                score += np.einsum("kij,j,i->k", cands, approach_obj, robot.preferred_direction(ee, point))
            ordered = cands[np.argsort(-score)]
        else:
            ordered = candidate_orientations(db, robot, hands, point, rng, 4 * max_tries)
        for R in ordered[:max_tries]:
            T = np.eye(4)
            T[:3, :3], T[:3, 3] = R, point
            poses.append(T)
    best = None
    for k, T in enumerate(poses):
        qq = q.copy()
        q_app = {}
        ok = True
        done = []
        lines = {}
        for ee, gid in hands:
            placing = ee == step.src.e and table  # this hand puts the object on the table
            picking = ee == step.dst.e and table  # this hand picks it up from the table (then lifts)
            if ee == step.src.e and carry_from is not None and hasattr(robot, "straight_line"):
                q_from = qq.copy()
                q_from[robot.arm_index[ee]] = carry_from[robot.arm_index[ee]]
                r = _carry_ik(robot, db, ee, gid, T, q_from, bool(table))
                if r is not None:
                    qq = qq.copy()
                    qq[robot.arm_index[ee]] = r[0][robot.arm_index[ee]]
                    r = (qq, r[1], r[2])
            else:
                r = _hand_ik(robot, db, ee, gid, T, qq, holding=done, lift=PLACE_LIFT if (placing or picking) else 0.0)
            if r is None:
                ok = False
                break
            qq, q_app[ee], lines[ee] = r
            done.append(ee)
        if not ok or not robot.collision_free(qq, T, holding=tuple(done)):
            continue
        # hands that take the object from the table later must reach it too, once the
        # placing arm has gone back home (they act one after the other)
        for ee, gid in extra_hands:
            q_chk = qq.copy()
            for e2, _ in hands:
                q_chk[robot.arm_index[e2]] = robot.home()[robot.arm_index[e2]]
            if _hand_ik(robot, db, ee, gid, T, q_chk) is None:
                ok = False
                break
        if ok:
            ex = Exchange(step, T, qq, q_app, k + 1, lines)
            margin = _limit_margin(robot, qq, [ee for ee, _ in hands])
            if margin >= getattr(robot, "limit_margin", 0.0):
                if skip == 0:
                    return ex
                skip -= 1
                continue
            # a configuration at a joint limit leaves the next straight lines no room (measured,
            # exp2: the right hand picked the can with joint 4 at -2.06 of -2.09 rad, and no
            # carry line to the shared workspace existed): keep looking, keep the best
            if best is None or margin > best[0]:
                best = (margin, ex)
    return None if best is None or skip > 0 else best[1]


def _limit_margin(robot, q, arms) -> float:
    """Smallest distance (rad) of the ``arms``' joints from their limits (inf without a model)."""
    kin = getattr(robot, "kin", None)
    if kin is None or not arms:
        return np.inf
    idx = np.concatenate([robot.arm_index[e] for e in arms])
    return float(np.min(np.minimum(q[idx] - kin.lower[idx], kin.upper[idx] - q[idx])))


def semantic_to_cartesian(db: Snapshot, robot: DualArm, p: Plan, T_start: np.ndarray, T_goal: np.ndarray,
                          seed: int = 0, end_over_end: bool = False,
                          backtracks: int = BACKTRACKS) -> tuple[CartesianPlan | None, tuple[State, State] | None]:
    """Convert a plan; returns (plan, None) or (None, failing arc) for re-planning.

    ``backtracks``: when a transition finds no exchange pose, the transition before it takes its
    next solution (``exchange_pose(skip=...)``) and the conversion goes on from there, at most
    this many times in all; the failing arc reported is the first one that failed."""
    rng = np.random.default_rng(seed)
    steps = simplify(p.states)
    skips = [0] * len(steps)
    saved: dict[int, tuple] = {}
    q = robot.home()
    T_cur = T_start.copy()
    moved = False  # has the object left its last known resting pose?
    carry_from = None  # configuration where the holding hand starts its next carry
    exchanges = []
    first_bad = None
    i = 0
    while i < len(steps):
        st = steps[i]
        saved[i] = (q.copy(), T_cur.copy(), moved, None if carry_from is None else carry_from.copy(), len(exchanges),
                    rng.bit_generator.state)
        if st.kind == "move":
            moved = True
            i += 1
            continue
        last_into_goal = st.dst == p.states[-1]
        src_table, dst_table = not robot.movable(st.src.e), not robot.movable(st.dst.e)
        if last_into_goal:
            fixed = T_goal  # the user's target pose
        elif src_table:
            fixed = T_cur  # picked where it rests
        elif dst_table:
            fixed = None  # put down: a resting pose in this workspace
        else:
            fixed = None if moved else T_cur  # aerial handoff: where it is, or an exchange pose
        extra = []
        nxt = steps[i + 1] if i + 1 < len(steps) else None
        if fixed is None and dst_table and nxt is not None and nxt.kind == "transition":
            extra = [(nxt.dst.e, nxt.dst.g)] if robot.movable(nxt.dst.e) else []
        ex = exchange_pose(db, robot, st, q, rng, fixed_T=fixed, extra_hands=extra, T_ref=T_cur,
                           carry_from=carry_from if robot.movable(st.src.e) else None, end_over_end=end_over_end,
                           skip=skips[i])
        if ex is None:
            first_bad = first_bad or (st.src, st.dst)
            # the IK branch or pose chosen for an earlier transition may be what leaves this one
            # none (measured, exp2 seed 4: the right put-down in Shared had no straight carry from
            # the pick's branch): ask the transition before for its next solution
            j = next((k for k in range(i - 1, -1, -1) if steps[k].kind == "transition"), None)
            if j is None or backtracks <= 0:
                return None, first_bad
            backtracks -= 1
            skips[j] += 1
            for k in range(j + 1, len(steps)):
                skips[k] = 0
            q, T_cur, moved, carry_from, n_ex, rng_state = saved[j]
            q, T_cur = q.copy(), T_cur.copy()
            del exchanges[n_ex:]
            rng.bit_generator.state = rng_state
            i = j
            continue
        exchanges.append(ex)
        q, T_cur, moved = ex.q.copy(), ex.T_obj, False
        carry_from = None
        if robot.movable(st.dst.e):  # the new holder carries it on from here (after the lift, from the table)
            lift = ex.lines.get(st.dst.e, {}).get("lift")
            carry_from = lift[-1].copy() if lift is not None else ex.q.copy()
        if robot.movable(st.src.e):  # the giving hand lets go and its arm goes back home
            q[robot.arm_index[st.src.e]] = robot.home()[robot.arm_index[st.src.e]]
        i += 1
    return CartesianPlan(p, steps, exchanges, T_start, T_goal), None


def plan_and_convert(G: nx.DiGraph, db: Snapshot, robot: DualArm, start: State, target: State,
                     T_start: np.ndarray, T_goal: np.ndarray, seed: int = 0, max_replans: int = 30,
                     end_over_end: bool = False, move_object: bool = False, wider_ik: int = WIDER_IK) -> CartesianPlan:
    """Dijkstra, conversion, and re-planning without the arcs whose IK failed (Sec. IV-D).

    ``move_object``: see :func:`planner.plan` (a re-place onto the target pose). ``wider_ik``:
    before an arc counts as infeasible, the conversion runs again with this many more IK seeds
    (``robot.wider_ik``, where the robot has it); 0: off."""
    H = G.copy()
    removed = []
    for k in range(max_replans + 1):
        try:
            p = plan(H, start, target, move_object=move_object)
        except NoPathError as err:
            raise NoPathError(f"{err} after removing {len(removed)} arcs that failed IK") from None
        cp, bad = semantic_to_cartesian(db, robot, p, T_start, T_goal, seed=seed, end_over_end=end_over_end)
        if cp is None and wider_ik > 0 and hasattr(robot, "wider_ik"):
            # the local IK search (Sec. IV-D) is incomplete: a failure with the robot's own seeds
            # is not yet proof that the arc has no solution
            with robot.wider_ik(wider_ik):
                cp, bad = semantic_to_cartesian(db, robot, p, T_start, T_goal, seed=seed, end_over_end=end_over_end)
        if cp is not None:
            p.removed_arcs, p.replans = removed, k
            return cp
        H.remove_edge(*bad)
        removed.append(bad)
    raise NoPathError(f"no IK-feasible plan from {start} to {target} within {max_replans} re-plans")
