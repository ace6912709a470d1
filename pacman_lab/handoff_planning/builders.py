"""Database builders: the example of A.6 Fig. 4, cylinder grasp geometry, random databases.

The experiment database (Sec. VI-B: a cylinder with top, side and bottom grasps for the left
hand, the right hand and the table, grasps validated in simulation) is built in
:mod:`pacman_lab.handoff_planning.experiment_db`, which needs the robot models.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence

import numpy as np
from scipy.spatial.transform import Rotation

from .database import Database, EndEffector, Grasp, ObjectRecord, Snapshot, Transition, Workspace, fill

# Workspace geometry of the original dual-manipulation database (CentroEPiaggio/grasp_db: x 0..-1.7 m,
# Left y -0.6..-0.15, Shared -0.15..0.15, Right 0.15..0.6; the Vito robot faces -x).
ORIGINAL_WORKSPACES = {
    1: ("Left", (-0.6, -0.15)),
    2: ("Middle", (-0.15, 0.15)),
    3: ("Right", (0.15, 0.6)),
}
ORIGINAL_X = (-1.7, 0.0)

TABLE, LEFT, RIGHT = 1, 2, 3  # end-effector ids of Fig. 4 (e1, e2, e3)
W_LEFT, W_MIDDLE, W_RIGHT = 1, 2, 3  # workspace ids of Fig. 4 (w1, w2, w3)

# Fig. 4, Grasp table: id -> (EE id, name, allowed transitions)
FIG4_GRASPS: dict[int, tuple[int, str, tuple[int, ...]]] = {
    1: (TABLE, "TopTable", (5, 6, 8, 9)),
    2: (TABLE, "SideTable", (5, 8)),
    3: (TABLE, "BottomTable", (4, 5, 7, 8)),
    4: (LEFT, "TopLeftArm", (3, 8, 9)),
    5: (LEFT, "SideLeftArm", (1, 2, 3, 7, 9)),
    6: (LEFT, "BottomLeftArm", (1, 7, 8)),
    7: (RIGHT, "TopRightArm", (3, 5, 6)),
    8: (RIGHT, "SideRightArm", (1, 2, 3, 4, 6)),
    9: (RIGHT, "BottomRightArm", (1, 4, 5)),
}
# Fig. 4, EndEffector table: id -> (name, movable, reachable workspaces)
FIG4_END_EFFECTORS = {
    TABLE: ("Table", False, (1, 2, 3)),
    LEFT: ("LeftArm", True, (1, 2)),
    RIGHT: ("RightArm", True, (2, 3)),
}
FIG4_ADJACENCY = ((1, 2), (2, 3))

# Cylinder of the experiments (Sec. VI-B gives no size; a 7 cm x 16 cm can, our choice).
CYLINDER_RADIUS = 0.035  # m
CYLINDER_HEIGHT = 0.16  # m

# SoftHand palm frame (CentroEPiaggio/pisa-iit-soft-hand): +z along the fingers, fingers curl towards +x (palm
# normal). The palm surface is PALM_SURFACE along +x from the palm origin (the robots helper's
# palm box, ``softhand.GRASP_FRAME_IN_PALM``).
PALM_SURFACE = 0.015  # m
PALM_DEPTH = 0.075  # m, object axis this far along the fingers from the palm origin (near the knuckles)
PALM_CLEARANCE = 0.005  # m, palm surface to object surface at the end of the approach (A.1: 5 mm)
APPROACH = 0.10  # m, first waypoint of the approach along -palm normal


def pose_vec(T: np.ndarray) -> tuple[float, ...]:
    """4x4 -> ``(x, y, z, qx, qy, qz, qw)``."""
    q = Rotation.from_matrix(T[:3, :3]).as_quat()
    return tuple(float(v) for v in (*T[:3, 3], *q))


def pose_mat(v: Sequence[float]) -> np.ndarray:
    """``(x, y, z, qx, qy, qz, qw)`` -> 4x4."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(np.asarray(v[3:7], float)).as_matrix()
    T[:3, 3] = v[:3]
    return T


def frame(x_axis, z_axis, origin) -> np.ndarray:
    """Right-handed frame from its x and z axes (expressed in the parent frame) and origin."""
    x = np.asarray(x_axis, float) / np.linalg.norm(x_axis)
    z = np.asarray(z_axis, float) / np.linalg.norm(z_axis)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, y, z])
    T[:3, 3] = origin
    return T


def hand_grasp_pose(kind: str, azimuth: float = 0.0, radius: float = CYLINDER_RADIUS, height: float = CYLINDER_HEIGHT) -> np.ndarray:
    """Final palm pose in the cylinder frame (centre, z along the axis) for a top/side/bottom grasp.

    ``azimuth`` rotates the grasp about the cylinder axis (the object is symmetric, so the
    database stores a few azimuths: Sec. III-D transitions depend on the pair).
    """
    c, s = np.cos(azimuth), np.sin(azimuth)
    radial = np.array([c, s, 0.0])  # from the axis towards the palm side
    tangent = np.array([-s, c, 0.0])
    ez = np.array([0.0, 0.0, 1.0])
    if kind == "top":  # palm above the top face facing down, fingers across the top
        normal, fingers = -ez, -radial
        centre = (height / 2 + PALM_CLEARANCE) * ez
    elif kind == "bottom":  # palm under the bottom face facing up
        normal, fingers = ez, -radial
        centre = -(height / 2 + PALM_CLEARANCE) * ez
    elif kind == "side":  # palm against the side, fingers wrapping round the circumference
        normal, fingers = -radial, tangent
        centre = (radius + PALM_CLEARANCE) * radial
    else:
        raise ValueError(f"unknown grasp kind {kind!r}: choose top, side or bottom")
    return frame(normal, fingers, centre - PALM_DEPTH * fingers - PALM_SURFACE * normal)


def table_grasp_pose(kind: str, radius: float = CYLINDER_RADIUS, height: float = CYLINDER_HEIGHT) -> np.ndarray:
    """Table frame (z = table normal, origin on the surface) in the cylinder frame.

    ``bottom``: standing on its bottom face; ``top``: upside down; ``side``: lying on its side.
    """
    if kind == "bottom":
        return frame([1, 0, 0], [0, 0, 1], [0, 0, -height / 2])
    if kind == "top":
        return frame([1, 0, 0], [0, 0, -1], [0, 0, height / 2])
    if kind == "side":
        return frame([1, 0, 0], [0, 1, 0], [0, -radius, 0])
    raise ValueError(f"unknown grasp kind {kind!r}: choose top, side or bottom")


def approach_trajectory(final: np.ndarray, distance: float = APPROACH, n: int = 5) -> tuple[tuple[float, ...], ...]:
    """Straight approach along the palm normal (+x of the palm frame), ending at ``final``."""
    out = []
    for k in range(n):
        T = final.copy()
        T[:3, 3] = final[:3, 3] - (1 - k / (n - 1)) * distance * final[:3, 0]
        out.append(pose_vec(T))
    return tuple(out)


def make_grasp(gid: int, ee: int, name: str, final: np.ndarray, movable: bool, object_id: int = 1,
               synergy: Sequence[float] | None = None, quality: float = 1.0) -> Grasp:
    """A :class:`Grasp` record from a final EE pose in the object frame."""
    if movable:
        traj = approach_trajectory(final)
        hand = tuple((float(s),) for s in (synergy if synergy is not None else np.linspace(0.0, 1.0, len(traj))))
    else:
        traj, hand = (pose_vec(final),), ()
    return Grasp(gid, object_id, ee, name, traj, hand, pose_vec(np.linalg.inv(final)), quality)


def workspace_polygon(y_range: tuple[float, float], x_range: tuple[float, float] = ORIGINAL_X):
    (x0, x1), (y0, y1) = x_range, y_range
    return ((x0, y0), (x1, y0), (x1, y1), (x0, y1))


def fig4_snapshot(workspaces: dict[int, tuple[str, tuple[float, float]]] | None = None,
                  x_range: tuple[float, float] = ORIGINAL_X) -> Snapshot:
    """Exactly the example database of Fig. 4 (9 grasps, 3 end-effectors, 3 workspaces)."""
    workspaces = workspaces or ORIGINAL_WORKSPACES
    s = Snapshot()
    s.objects[1] = ObjectRecord(1, "cylinder", None, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0))
    for e, (name, movable, reach) in FIG4_END_EFFECTORS.items():
        s.end_effectors[e] = EndEffector(e, name, movable)
        s.reachability[e] = set(reach)
    for w, (name, yr) in workspaces.items():
        s.workspaces[w] = Workspace(w, name, workspace_polygon(yr, x_range))
    s.adjacency = set(FIG4_ADJACENCY)
    for g, (e, name, _) in FIG4_GRASPS.items():
        kind = name.split("Table")[0].split("LeftArm")[0].split("RightArm")[0].lower()
        movable = FIG4_END_EFFECTORS[e][1]
        final = hand_grasp_pose(kind, azimuth=0.0 if e == LEFT else np.pi) if movable else table_grasp_pose(kind)
        s.grasps[g] = make_grasp(g, e, name, final, movable)
    for g, (e, _, allowed) in FIG4_GRASPS.items():
        for t in allowed:
            te = FIG4_GRASPS[t][0]
            ttype = "handoff" if e != TABLE and te != TABLE else ("place" if te == TABLE else "pick")
            s.transitions.append(Transition(g, t, ttype, 1.0))
    return s


def build_fig4(path: str | os.PathLike) -> Path:
    """Write the Fig. 4 database to ``path`` (atomic, validated)."""
    with Database.build(path) as db:
        fill(db, fig4_snapshot())
    return Path(path)


def random_snapshot(rng: np.random.Generator, n_workspaces: int = 6, n_end_effectors: int = 4,
                    grasps_per_ee: int = 3, p_transition: float = 0.3, p_reach: float = 0.5) -> Snapshot:
    """A random database: a chain of strip workspaces, random reachability and transitions.

    The first end-effector is a non-movable table reaching every workspace (as in Fig. 4);
    the grasp poses are placeholders (the graph ignores them).
    """
    s = Snapshot()
    s.objects[1] = ObjectRecord(1, "random", None, (0.0, 0.0, 0.0), None)
    for w in range(1, n_workspaces + 1):
        s.workspaces[w] = Workspace(w, f"W{w}", workspace_polygon((w - 1.0, float(w)), (0.0, 1.0)))
        if w > 1:
            s.adjacency.add((w - 1, w))
    for e in range(1, n_end_effectors + 1):
        movable = e != 1
        s.end_effectors[e] = EndEffector(e, "Table" if e == 1 else f"Hand{e}", movable)
        reach = set(range(1, n_workspaces + 1)) if not movable else {w for w in s.workspaces if rng.random() < p_reach}
        s.reachability[e] = reach or {int(rng.integers(1, n_workspaces + 1))}
    gid = 1
    ident = pose_vec(np.eye(4))
    for e in s.end_effectors:
        for _ in range(grasps_per_ee):
            s.grasps[gid] = Grasp(gid, 1, e, f"G{gid}", (ident,), (), ident, float(rng.uniform(0.2, 1.0)))
            gid += 1
    for a in s.grasps.values():
        for b in s.grasps.values():
            ea, eb = s.end_effectors[a.end_effector_id], s.end_effectors[b.end_effector_id]
            if ea.id == eb.id or not (ea.movable or eb.movable):
                continue
            if rng.random() < p_transition:
                t = "handoff" if ea.movable and eb.movable else ("place" if not eb.movable else "pick")
                s.transitions.append(Transition(a.id, b.id, t, float(rng.uniform(0.5, 2.0))))
    return s
