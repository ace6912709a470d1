"""The dual-manipulation database of A.6 Sec. III (Fig. 4), as a real SQLite file.

Tables (names and columns as in the original ``grasp_db`` of the dual-manipulation software):

* ``Objects(Id, Name, MeshPath, ObjectCenter, SymmetryAxis)`` - Sec. III-A. ``SymmetryAxis``
  (an axis in the object frame, or NULL) is ours: it lets the Cartesian-to-semantic grasp
  matching of Sec. IV-B treat a cylinder lying on any generatrix as the same table grasp.
* ``EndEffectors(Id, Name, Movable)`` - Sec. III-C; the table is an end-effector with
  ``Movable = 0``.
* ``Workspaces(Id, Name)``, ``WorkspaceGeometry(Workspace_id, Polygon)`` (x-y polygon in the
  world frame, JSON list of ``[x, y]``) and ``WorkspacesAdjacency(Workspace_id_1, Workspace_id_2)``
  (unordered, stored with id_1 < id_2) - Sec. III-C.
* ``Reachability(EndEffector_id, Workspace_id)`` - Sec. III-C.
* ``Grasps(Grasp_id, Object_id, EndEffector_id, Grasp_name, Grasp_info, Quality)`` - Sec. III-B.
  ``Grasp_info`` is JSON: ``ee_trajectory`` (the Cartesian end-effector trajectory expressed in
  the object frame, approach to final, each pose ``[x, y, z, qx, qy, qz, qw]``),
  ``hand_trajectory`` (the hand joint trajectory; for the SoftHand one synergy value per
  waypoint, empty for the table) and ``object_in_hand`` (the final object pose in the
  end-effector frame). ``Quality`` (in [0, 1]) is ours, for the quality-based arc costs the
  paper names as future work (Sec. VII).
* ``Grasp_transitions(Source_id, Target_id, Transition_type, Cost)`` - Sec. III-D: the grasp
  ``Source_id`` may hand the object over to ``Target_id``; ``Transition_type`` is ``pick``
  (table -> hand), ``place`` (hand -> table) or ``handoff`` (hand -> hand).

Every insert is validated (unknown ids, a transition naming a missing grasp, an end-effector
reaching an unknown workspace raise :class:`DatabaseError` with a message naming the culprit)
and runs inside a savepoint, so a failed insert leaves no row behind. :meth:`Database.build`
writes to a temporary file beside the target and renames it atomically on success, so a crash
or an invalid insert never leaves a half-written database file.
"""
from __future__ import annotations

import json
import os
import sqlite3
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator, Sequence

import numpy as np

SCHEMA = """
CREATE TABLE Objects(
    Id INTEGER PRIMARY KEY,
    Name TEXT NOT NULL UNIQUE,
    MeshPath TEXT,
    ObjectCenter TEXT NOT NULL,
    SymmetryAxis TEXT
);
CREATE TABLE EndEffectors(
    Id INTEGER PRIMARY KEY,
    Name TEXT NOT NULL UNIQUE,
    Movable INTEGER NOT NULL CHECK (Movable IN (0, 1))
);
CREATE TABLE Workspaces(
    Id INTEGER PRIMARY KEY,
    Name TEXT NOT NULL UNIQUE
);
CREATE TABLE WorkspaceGeometry(
    Workspace_id INTEGER PRIMARY KEY REFERENCES Workspaces(Id),
    Polygon TEXT NOT NULL
);
CREATE TABLE WorkspacesAdjacency(
    Workspace_id_1 INTEGER NOT NULL REFERENCES Workspaces(Id),
    Workspace_id_2 INTEGER NOT NULL REFERENCES Workspaces(Id),
    PRIMARY KEY (Workspace_id_1, Workspace_id_2),
    CHECK (Workspace_id_1 < Workspace_id_2)
);
CREATE TABLE Reachability(
    EndEffector_id INTEGER NOT NULL REFERENCES EndEffectors(Id),
    Workspace_id INTEGER NOT NULL REFERENCES Workspaces(Id),
    PRIMARY KEY (EndEffector_id, Workspace_id)
);
CREATE TABLE Grasps(
    Grasp_id INTEGER PRIMARY KEY,
    Object_id INTEGER NOT NULL REFERENCES Objects(Id),
    EndEffector_id INTEGER NOT NULL REFERENCES EndEffectors(Id),
    Grasp_name TEXT NOT NULL,
    Grasp_info TEXT NOT NULL,
    Quality REAL NOT NULL DEFAULT 1.0
);
CREATE TABLE Grasp_transitions(
    Source_id INTEGER NOT NULL REFERENCES Grasps(Grasp_id),
    Target_id INTEGER NOT NULL REFERENCES Grasps(Grasp_id),
    Transition_type TEXT NOT NULL CHECK (Transition_type IN ('pick', 'place', 'handoff')),
    Cost REAL NOT NULL,
    PRIMARY KEY (Source_id, Target_id)
);
"""

TABLES = (
    "Objects",
    "EndEffectors",
    "Workspaces",
    "WorkspaceGeometry",
    "WorkspacesAdjacency",
    "Reachability",
    "Grasps",
    "Grasp_transitions",
)


class DatabaseError(ValueError):
    """An insert or query that would make the database inconsistent."""


# ------------------------------------------------------------------------------------------
# Plain records (what the graph builder and the converters read)
# ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ObjectRecord:
    id: int
    name: str
    mesh_path: str | None
    center: tuple[float, float, float]
    symmetry_axis: tuple[float, float, float] | None


@dataclass(frozen=True)
class EndEffector:
    id: int
    name: str
    movable: bool


@dataclass(frozen=True)
class Workspace:
    id: int
    name: str
    polygon: tuple[tuple[float, float], ...]

    def centroid(self) -> np.ndarray:
        """Area centroid of the x-y polygon (shoelace formula); the exchange point of Sec. IV-D."""
        p = np.asarray(self.polygon, float)
        q = np.roll(p, -1, axis=0)
        cross = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
        area = cross.sum() / 2.0
        if abs(area) < 1e-12:  # degenerate polygon: fall back to the vertex mean
            return p.mean(axis=0)
        return ((p + q) * cross[:, None]).sum(axis=0) / (6.0 * area)

    def contains(self, xy: Sequence[float]) -> bool:
        """Point-in-polygon test (even-odd rule); points on an edge count as inside."""
        x, y = float(xy[0]), float(xy[1])
        p = np.asarray(self.polygon, float)
        inside = False
        n = len(p)
        for i in range(n):
            (x1, y1), (x2, y2) = p[i], p[(i + 1) % n]
            # on-edge check, so that shared borders belong to both neighbours
            if min(x1, x2) - 1e-12 <= x <= max(x1, x2) + 1e-12 and min(y1, y2) - 1e-12 <= y <= max(y1, y2) + 1e-12:
                if abs((x2 - x1) * (y - y1) - (y2 - y1) * (x - x1)) < 1e-12:
                    return True
            if (y1 > y) != (y2 > y):
                xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
                if x < xc:
                    inside = not inside
        return inside


@dataclass(frozen=True)
class Grasp:
    """A grasp (Sec. III-B). Poses are ``[x, y, z, qx, qy, qz, qw]``."""

    id: int
    object_id: int
    end_effector_id: int
    name: str
    ee_trajectory: tuple[tuple[float, ...], ...]  # EE pose in the object frame, approach -> final
    hand_trajectory: tuple[tuple[float, ...], ...]  # hand joint (synergy) trajectory
    object_in_hand: tuple[float, ...]  # final object pose in the EE frame
    quality: float = 1.0

    def info_json(self) -> str:
        return json.dumps(
            {
                "ee_trajectory": [list(map(float, p)) for p in self.ee_trajectory],
                "hand_trajectory": [list(map(float, q)) for q in self.hand_trajectory],
                "object_in_hand": list(map(float, self.object_in_hand)),
            }
        )


@dataclass(frozen=True)
class Transition:
    source: int
    target: int
    type: str
    cost: float


@dataclass
class Snapshot:
    """The whole database in memory (what :func:`graph.build_graph` consumes)."""

    objects: dict[int, ObjectRecord] = field(default_factory=dict)
    end_effectors: dict[int, EndEffector] = field(default_factory=dict)
    workspaces: dict[int, Workspace] = field(default_factory=dict)
    adjacency: set[tuple[int, int]] = field(default_factory=set)
    reachability: dict[int, set[int]] = field(default_factory=dict)
    grasps: dict[int, Grasp] = field(default_factory=dict)
    transitions: list[Transition] = field(default_factory=list)

    def adjacent(self, w1: int, w2: int) -> bool:
        return (min(w1, w2), max(w1, w2)) in self.adjacency


def _pose(v: Sequence[float], what: str) -> tuple[float, ...]:
    a = np.asarray(v, float).reshape(-1)
    if a.shape != (7,) or not np.all(np.isfinite(a)):
        raise DatabaseError(f"{what} must be a finite pose [x, y, z, qx, qy, qz, qw], got shape {a.shape}")
    n = np.linalg.norm(a[3:])
    if not 0.99 < n < 1.01:
        raise DatabaseError(f"{what} has a non-unit quaternion (norm {n:.3f})")
    a[3:] /= n
    return tuple(float(x) for x in a)


class Database:
    """A validated writer/reader over one SQLite connection.

    Use :meth:`build` to create a file atomically, :meth:`open` to read one, or
    ``Database()`` for an in-memory database.
    """

    def __init__(self, path: str | os.PathLike | None = None, *, create: bool = True):
        self.path = None if path is None else Path(path)
        self.conn = sqlite3.connect(":memory:" if path is None else str(path), isolation_level=None)
        self.conn.execute("PRAGMA foreign_keys = ON")
        if create:
            self.conn.executescript("BEGIN;" + SCHEMA + "COMMIT;")
        else:
            names = {r[0] for r in self.conn.execute("SELECT name FROM sqlite_master WHERE type='table'")}
            missing = [t for t in TABLES if t not in names]
            if missing:
                self.conn.close()
                raise DatabaseError(f"{path} is not a grasp database: missing tables {', '.join(missing)}")

    # -- lifecycle -------------------------------------------------------------------------
    @classmethod
    @contextmanager
    def build(cls, path: str | os.PathLike) -> Iterator["Database"]:
        """Create ``path`` atomically: write a temp file beside it, rename on success.

        If the block raises, the temp file is removed and any existing ``path`` is untouched.
        """
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        os.close(fd)
        os.unlink(tmp)  # sqlite creates the file itself
        db = cls(tmp, create=True)
        # the temp file is private until the rename: skip per-insert syncs, sync once at the end
        db.conn.execute("PRAGMA synchronous = OFF")
        db.conn.execute("PRAGMA journal_mode = MEMORY")
        try:
            yield db
            check = db.conn.execute("PRAGMA integrity_check").fetchone()[0]
            if check != "ok":
                raise DatabaseError(f"integrity check failed: {check}")
            db.conn.close()
            with open(tmp, "rb+") as fh:
                os.fsync(fh.fileno())
            os.replace(tmp, path)
            db.path = path
        except BaseException:
            db.conn.close()
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise

    @classmethod
    def open(cls, path: str | os.PathLike) -> "Database":
        if not Path(path).exists():
            raise DatabaseError(f"no database file at {path}")
        return cls(path, create=False)

    def close(self) -> None:
        self.conn.close()

    def __enter__(self) -> "Database":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    @contextmanager
    def _tx(self) -> Iterator[sqlite3.Connection]:
        """A savepoint: all-or-nothing for one validated insert (nestable)."""
        self.conn.execute("SAVEPOINT ins")
        try:
            yield self.conn
        except BaseException:
            self.conn.execute("ROLLBACK TO ins")
            self.conn.execute("RELEASE ins")
            raise
        self.conn.execute("RELEASE ins")

    # -- existence helpers -----------------------------------------------------------------
    def _exists(self, table: str, col: str, value: int) -> bool:
        return self.conn.execute(f"SELECT 1 FROM {table} WHERE {col} = ?", (int(value),)).fetchone() is not None

    def _require(self, table: str, col: str, value: int, what: str) -> None:
        if not self._exists(table, col, value):
            raise DatabaseError(f"unknown {what} id {value}")

    def _require_new(self, table: str, col: str, value: int, what: str) -> None:
        if self._exists(table, col, value):
            raise DatabaseError(f"duplicate {what} id {value}")

    # -- validated inserts -----------------------------------------------------------------
    def add_object(
        self,
        id: int,
        name: str,
        center: Sequence[float] = (0.0, 0.0, 0.0),
        mesh_path: str | None = None,
        symmetry_axis: Sequence[float] | None = None,
    ) -> None:
        with self._tx() as c:
            self._require_new("Objects", "Id", id, "object")
            axis = None
            if symmetry_axis is not None:
                a = np.asarray(symmetry_axis, float)
                if a.shape != (3,) or np.linalg.norm(a) < 1e-9:
                    raise DatabaseError(f"object {id} ({name}): symmetry axis must be a non-zero 3-vector")
                axis = json.dumps((a / np.linalg.norm(a)).tolist())
            c.execute(
                "INSERT INTO Objects VALUES (?, ?, ?, ?, ?)",
                (int(id), name, mesh_path, json.dumps([float(x) for x in center]), axis),
            )

    def add_end_effector(self, id: int, name: str, movable: bool) -> None:
        with self._tx() as c:
            self._require_new("EndEffectors", "Id", id, "end-effector")
            c.execute("INSERT INTO EndEffectors VALUES (?, ?, ?)", (int(id), name, int(bool(movable))))

    def add_workspace(self, id: int, name: str, polygon: Sequence[Sequence[float]]) -> None:
        poly = np.asarray(polygon, float)
        if poly.ndim != 2 or poly.shape[1] != 2 or len(poly) < 3 or not np.all(np.isfinite(poly)):
            raise DatabaseError(f"workspace {id} ({name}): polygon must be >= 3 finite [x, y] vertices")
        with self._tx() as c:
            self._require_new("Workspaces", "Id", id, "workspace")
            c.execute("INSERT INTO Workspaces VALUES (?, ?)", (int(id), name))
            c.execute("INSERT INTO WorkspaceGeometry VALUES (?, ?)", (int(id), json.dumps(poly.tolist())))

    def add_adjacency(self, w1: int, w2: int) -> None:
        if w1 == w2:
            raise DatabaseError(f"workspace {w1} cannot be adjacent to itself")
        with self._tx() as c:
            self._require("Workspaces", "Id", w1, "workspace")
            self._require("Workspaces", "Id", w2, "workspace")
            c.execute("INSERT OR IGNORE INTO WorkspacesAdjacency VALUES (?, ?)", (min(w1, w2), max(w1, w2)))

    def add_reachability(self, ee: int, workspaces: Sequence[int]) -> None:
        with self._tx() as c:
            self._require("EndEffectors", "Id", ee, "end-effector")
            name = c.execute("SELECT Name FROM EndEffectors WHERE Id = ?", (ee,)).fetchone()[0]
            for w in workspaces:
                if not self._exists("Workspaces", "Id", w):
                    raise DatabaseError(f"end-effector {ee} ({name}) cannot reach unknown workspace {w}")
                c.execute("INSERT OR IGNORE INTO Reachability VALUES (?, ?)", (int(ee), int(w)))

    def add_grasp(self, grasp: Grasp) -> None:
        with self._tx() as c:
            self._require_new("Grasps", "Grasp_id", grasp.id, "grasp")
            self._require("Objects", "Id", grasp.object_id, "object")
            self._require("EndEffectors", "Id", grasp.end_effector_id, "end-effector")
            if not grasp.ee_trajectory:
                raise DatabaseError(f"grasp {grasp.id} ({grasp.name}) has an empty end-effector trajectory")
            for k, p in enumerate(grasp.ee_trajectory):
                _pose(p, f"grasp {grasp.id} ee_trajectory[{k}]")
            _pose(grasp.object_in_hand, f"grasp {grasp.id} object_in_hand")
            if not 0.0 <= grasp.quality <= 1.0:
                raise DatabaseError(f"grasp {grasp.id} ({grasp.name}): quality {grasp.quality} is outside [0, 1]")
            c.execute(
                "INSERT INTO Grasps VALUES (?, ?, ?, ?, ?, ?)",
                (
                    int(grasp.id),
                    int(grasp.object_id),
                    int(grasp.end_effector_id),
                    grasp.name,
                    grasp.info_json(),
                    float(grasp.quality),
                ),
            )

    def add_transition(self, source: int, target: int, type: str | None = None, cost: float = 1.0) -> None:
        """Allow grasp ``source`` to pass the object to grasp ``target`` (Sec. III-D)."""
        with self._tx() as c:
            missing = [g for g in (source, target) if not self._exists("Grasps", "Grasp_id", g)]
            if missing:
                raise DatabaseError(
                    f"transition ({source} -> {target}) names a missing grasp: {', '.join(map(str, missing))}"
                )
            (os_, es, ms), (ot, et, mt) = (
                c.execute(
                    "SELECT g.Object_id, g.EndEffector_id, e.Movable FROM Grasps g "
                    "JOIN EndEffectors e ON e.Id = g.EndEffector_id WHERE g.Grasp_id = ?",
                    (g,),
                ).fetchone()
                for g in (source, target)
            )
            if os_ != ot:
                raise DatabaseError(f"transition ({source} -> {target}) joins grasps of different objects ({os_}, {ot})")
            if es == et:
                raise DatabaseError(f"transition ({source} -> {target}) stays on end-effector {es}: a transition changes end-effector")
            expected = "handoff" if ms and mt else ("pick" if mt else "place")
            if not ms and not mt:
                raise DatabaseError(f"transition ({source} -> {target}) joins two non-movable end-effectors")
            if type is None:
                type = expected
            if type != expected:
                raise DatabaseError(f"transition ({source} -> {target}) has type {type!r}, expected {expected!r}")
            if not (np.isfinite(cost) and cost > 0):
                raise DatabaseError(f"transition ({source} -> {target}) needs a positive cost, got {cost}")
            c.execute(
                "INSERT OR REPLACE INTO Grasp_transitions VALUES (?, ?, ?, ?)",
                (int(source), int(target), type, float(cost)),
            )

    def add_transitions(self, pairs: Sequence[tuple[int, int]], cost: float = 1.0) -> None:
        """Several transitions, all or none."""
        with self._tx():
            for s, t in pairs:
                self.add_transition(s, t, cost=cost)

    # -- reading ---------------------------------------------------------------------------
    def counts(self) -> dict[str, int]:
        return {t: self.conn.execute(f"SELECT COUNT(*) FROM {t}").fetchone()[0] for t in TABLES}

    def snapshot(self) -> Snapshot:
        s = Snapshot()
        c = self.conn
        for i, name, mesh, center, axis in c.execute("SELECT * FROM Objects"):
            s.objects[i] = ObjectRecord(i, name, mesh, tuple(json.loads(center)), None if axis is None else tuple(json.loads(axis)))
        for i, name, mov in c.execute("SELECT * FROM EndEffectors"):
            s.end_effectors[i] = EndEffector(i, name, bool(mov))
        for i, name, poly in c.execute(
            "SELECT w.Id, w.Name, g.Polygon FROM Workspaces w JOIN WorkspaceGeometry g ON g.Workspace_id = w.Id"
        ):
            s.workspaces[i] = Workspace(i, name, tuple(tuple(p) for p in json.loads(poly)))
        s.adjacency = {(a, b) for a, b in c.execute("SELECT * FROM WorkspacesAdjacency")}
        for e in s.end_effectors:
            s.reachability[e] = set()
        for e, w in c.execute("SELECT * FROM Reachability"):
            s.reachability[e].add(w)
        for gid, oid, eid, name, info, q in c.execute("SELECT * FROM Grasps"):
            d = json.loads(info)
            s.grasps[gid] = Grasp(
                gid,
                oid,
                eid,
                name,
                tuple(tuple(p) for p in d["ee_trajectory"]),
                tuple(tuple(p) for p in d["hand_trajectory"]),
                tuple(d["object_in_hand"]),
                q,
            )
        s.transitions = [Transition(a, b, t, cost) for a, b, t, cost in c.execute("SELECT * FROM Grasp_transitions ORDER BY Source_id, Target_id")]
        return s


def load(path: str | os.PathLike) -> Snapshot:
    """Read a database file into memory."""
    with Database.open(path) as db:
        return db.snapshot()


def snapshot_to_file(snap: Snapshot, path: str | os.PathLike) -> Path:
    """Write a :class:`Snapshot` (e.g. a random database) to ``path`` atomically, with validation."""
    with Database.build(path) as db:
        fill(db, snap)
    return Path(path)


def fill(db: Database, snap: Snapshot) -> None:
    """Insert a snapshot into ``db`` through the validated inserts."""
    for o in snap.objects.values():
        db.add_object(o.id, o.name, o.center, o.mesh_path, o.symmetry_axis)
    for e in snap.end_effectors.values():
        db.add_end_effector(e.id, e.name, e.movable)
    for w in snap.workspaces.values():
        db.add_workspace(w.id, w.name, w.polygon)
    for a, b in sorted(snap.adjacency):
        db.add_adjacency(a, b)
    for e, ws in snap.reachability.items():
        db.add_reachability(e, sorted(ws))
    for g in snap.grasps.values():
        db.add_grasp(g)
    for t in snap.transitions:
        db.add_transition(t.source, t.target, t.type, t.cost)
