"""The Vito-like robot as the planner sees it: Pinocchio IK per arm and coal collision checks.

Built on :mod:`pacman_lab.robots.vito` (two LWRs + two SoftHands) and
:mod:`pacman_lab.robots.kinematics`. End-effector ids follow Fig. 4: 1 table, 2 left hand,
3 right hand.

The work table: the original database (CentroEPiaggio/grasp_db, shared_dm) puts the table centre near (-1.25, 0.55), which leaves
the original ``Left`` workspace (y < -0.15) off the table and beyond the left arm's reach in our
model; we centre a table of the same size (0.725 x 1.05 m, top 0.07 m above the anchor) in front
of the robot at ``TABLE_CENTRE`` and put the three workspaces on it (:data:`WORKSPACES`).

IK (Sec. IV-D, "local IK search"): damped least squares (``solve_ik``) on the 7 joints of the
arm involved, seeded first by the current configuration and then by the nearest of a few
hundred sampled arm configurations (nearest palm pose), so that the search stays local and
cheap. Collision checks (Sec. IV-E): coal on the URDF collision primitives, plus the table box
and the object cylinder; pairs that touch by construction (adjacent links, a hand and the
object it holds, the object and the table it rests on) are not checked.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from contextlib import contextmanager
from functools import cached_property

import numpy as np

from . import builders
from .trajectory import densify

TABLE, LEFT, RIGHT = builders.TABLE, builders.LEFT, builders.RIGHT
SIDES = {LEFT: "left", RIGHT: "right"}
TABLE_CENTRE = (-0.875, 0.0)  # m (ours, see module docstring)
TABLE_THICKNESS = 0.07  # m: a block reaching down to the anchor's support
# workspaces on our table (x from -1.05 to -0.70 m, where both arms are dexterous; y strips as in CentroEPiaggio/grasp_db, narrowed to the table)
WS_X = (-1.05, -0.70)
IK_LIMIT_MARGIN = 0.15  # rad, preferred distance of an IK solution from every joint limit
WORKSPACES = {1: ("Left", (-0.50, -0.15)), 2: ("Shared", (-0.15, 0.15)), 3: ("Right", (0.15, 0.50))}


@dataclass
class VitoPlanner:
    """IK + collisions of the Vito model for the handoff planner."""

    seed: int = 0
    n_seed_samples: int = 600
    extra_seed_samples: int = 0  # IK seeds drawn after those (``wider_ik``), which stay unchanged
    ik_iters: int = 100
    n_ik_starts: int = 6
    object_radius: float = builders.CYLINDER_RADIUS
    object_height: float = builders.CYLINDER_HEIGHT
    limit_margin: float = IK_LIMIT_MARGIN  # rad, see ``ik`` and ``conversion.exchange_pose``
    sr_joints: str = "twin"  # the SoftHands' soft-rolling joint model (``robots.softhand.SoftHand``)
    stats: dict = field(default_factory=lambda: {"ik_calls": 0, "ik_success": 0, "collision_checks": 0})
    _masks: dict = field(default_factory=dict, repr=False)
    _active: tuple | None = field(default=None, repr=False)

    @cached_property
    def urdf(self) -> str:
        from pacman_lab.robots import vito

        if self.sr_joints == "twin":
            return vito.vito_urdf()
        from pacman_lab.robots.softhand import softhand_urdf_fragment

        return vito.vito_urdf(hands=lambda side, prefix, parent: softhand_urdf_fragment(
            side, prefix, parent, sr_joints=self.sr_joints))

    @cached_property
    def kin(self):
        from pacman_lab.robots.kinematics import build_kinematics

        return build_kinematics(self.urdf)

    @property
    def table_z(self) -> float:
        from pacman_lab.robots import vito

        return vito.TABLE_TOP_Z

    @cached_property
    def arm_joints(self) -> dict[int, list[str]]:
        from pacman_lab.robots import vito

        return {ee: vito.arm_joint_names(s) for ee, s in SIDES.items()}

    @cached_property
    def arm_index(self) -> dict[int, np.ndarray]:
        return {ee: np.array([self.kin.joint_index(j) for j in js]) for ee, js in self.arm_joints.items()}

    def palm_frame(self, ee: int) -> str:
        return f"{SIDES[ee]}_hand_palm_link"

    def movable(self, ee: int) -> bool:
        return ee in SIDES

    @cached_property
    def _home(self) -> np.ndarray:
        """Arms folded in front of the torso, palms down above the table (IK from fixed targets)."""
        q = np.zeros(self.kin.nq)
        for ee, s in ((LEFT, -1.0), (RIGHT, 1.0)):
            # palm normal down, fingers inwards, above the table beside the shared workspace
            T = builders.frame([0.0, 0.0, -1.0], [0.0, -s, 0.0], (-0.80, s * 0.30, 0.45))
            q, ok = self.ik(ee, T, q)
            if not ok:
                raise RuntimeError(f"no IK solution for the home pose of the {SIDES[ee]} arm")
        return q

    def home(self) -> np.ndarray:
        return self._home.copy()

    def shoulder(self, ee: int) -> np.ndarray:
        return self.kin.frame_pose(np.zeros(self.kin.nq), f"{SIDES[ee]}_arm_2_link")[:3, 3]

    def preferred_direction(self, ee: int, point) -> np.ndarray:
        """A hand approaches from its shoulder: unit vector shoulder -> point (Sec. IV-D)."""
        d = np.asarray(point, float) - self.shoulder(ee)
        return d / np.linalg.norm(d)

    # -------------------------------------------------------------------------------- IK
    @cached_property
    def kin_arms(self):
        """The arms without hands (14 joints): IK runs here, ~5x cheaper than on all 80 joints."""
        from pacman_lab.robots import vito
        from pacman_lab.robots.kinematics import build_kinematics

        return build_kinematics(vito.vito_urdf(hands=False))

    @cached_property
    def _flange_palm(self) -> dict[int, np.ndarray]:
        q = np.zeros(self.kin.nq)
        return {ee: np.linalg.inv(self.kin.frame_pose(q, f"{s}_arm_7_link")) @ self.kin.frame_pose(q, self.palm_frame(ee))
                for ee, s in SIDES.items()}

    @cached_property
    def _arm_index_ik(self) -> dict[int, np.ndarray]:
        return {ee: np.array([self.kin_arms.joint_index(j) for j in js]) for ee, js in self.arm_joints.items()}

    @cached_property
    def _seed_table(self) -> dict[int, tuple[np.ndarray, np.ndarray]]:
        rng = np.random.default_rng(self.seed)
        rng_extra = np.random.default_rng([self.seed, 1])  # its own stream: the first seeds stay
        out = {}
        for ee, idx in self.arm_index.items():
            lo, hi = self.kin.lower[idx], self.kin.upper[idx]
            Q = rng.uniform(lo, hi, size=(self.n_seed_samples, len(idx)))
            if self.extra_seed_samples:
                Q = np.vstack([Q, rng_extra.uniform(lo, hi, size=(self.extra_seed_samples, len(idx)))])
            P = np.empty((len(Q), 4, 4))
            q = np.zeros(self.kin.nq)
            for k, qa in enumerate(Q):
                q[idx] = qa
                P[k] = self.kin.frame_pose(q, self.palm_frame(ee))
            out[ee] = (Q, P)
        return out

    @contextmanager
    def wider_ik(self, extra: int):
        """Within the block, ``extra`` more IK seeds (``extra_seed_samples``); restored after."""
        old = self.extra_seed_samples
        self.extra_seed_samples = int(extra)
        self.__dict__.pop("_seed_table", None)
        try:
            yield self
        finally:
            self.extra_seed_samples = old
            self.__dict__.pop("_seed_table", None)

    def ik(self, ee: int, T_palm: np.ndarray, q_seed: np.ndarray, valid=None,
           limit_margin: float | None = None) -> tuple[np.ndarray, bool]:
        """Joint configuration putting hand ``ee``'s palm at ``T_palm`` (only that arm moves).

        ``valid(q) -> bool`` (e.g. a collision check) rejects a solution and tries the next seed:
        the arm is redundant, another seed often gives an elbow clear of the table.
        ``limit_margin`` (rad, default :data:`IK_LIMIT_MARGIN`): a solution closer than this to
        a joint limit is kept only if no seed gives one farther away. A grasp configuration on a
        limit leaves no room for the straight lift after it (measured, exp1: the left arm put the
        can down with joint 6 at -2.09 of -2.094 rad; lifting from there, IK had to change
        branch after 5 cm, a 2 rad jump, and the put-down became a free RRT slide)."""
        margin_req = self.limit_margin if limit_margin is None else limit_margin
        best = None
        from pacman_lab.robots.kinematics import solve_ik

        self.stats["ik_calls"] += 1
        idx = self.arm_index[ee]
        Q, P = self._seed_table[ee]
        dpos = np.linalg.norm(P[:, :3, 3] - T_palm[:3, 3], axis=1)
        drot = np.arccos(np.clip((np.einsum("kij,ij->k", P[:, :3, :3], T_palm[:3, :3]) - 1) / 2, -1, 1))
        order = np.argsort(dpos + 0.15 * drot)
        starts = [np.asarray(q_seed, float)]
        for k in order[: self.n_ik_starts]:
            qs = np.asarray(q_seed, float).copy()
            qs[idx] = Q[k]
            starts.append(qs)
        T_flange = T_palm @ np.linalg.inv(self._flange_palm[ee])
        ia = self._arm_index_ik[ee]
        for qs in starts:
            qa = np.zeros(self.kin_arms.nq)
            qa[ia] = qs[idx]
            r = solve_ik(self.kin_arms, f"{SIDES[ee]}_arm_7_link", T_flange, qa, joints=self.arm_joints[ee],
                         max_iters=self.ik_iters, tol_position=1e-4, tol_rotation=1e-3)
            if not r.success:
                continue
            q = np.asarray(qs, float).copy()
            q[idx] = r.q[ia]
            if valid is None or valid(q):
                margin = float(np.min(np.minimum(q[idx] - self.kin.lower[idx], self.kin.upper[idx] - q[idx])))
                if margin >= margin_req:
                    self.stats["ik_success"] += 1
                    return q, True
                if best is None or margin > best[1]:
                    best = (q, margin)
        if best is not None:
            self.stats["ik_success"] += 1
            return best[0], True
        return np.asarray(q_seed, float), False

    def straight_line(self, arm: int, q_a: np.ndarray, T_b: np.ndarray, valid=None, n: int = 11,
                      max_jump: float = 0.3, why: list | None = None) -> np.ndarray | None:
        """Joint path moving hand ``arm``'s palm on a straight line from its pose at ``q_a`` to
        ``T_b`` (orientation interpolated by slerp); None if IK fails.

        ``n`` IK waypoints, each seeded by the previous one and kept on its branch (no
        joint-limit preference); a jump above ``max_jump`` rad means a branch change, not a
        straight line. ``valid(q)`` rejects a waypoint; ``why`` receives the reason of a failure."""

        from scipy.spatial.transform import Rotation, Slerp

        T_a = self.kin.frame_pose(q_a, self.palm_frame(arm))
        slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([T_a[:3, :3], T_b[:3, :3]])))
        wps, qq = [np.asarray(q_a, float).copy()], np.asarray(q_a, float).copy()
        for u in np.linspace(0.0, 1.0, n)[1:]:
            T_u = T_b.copy()
            T_u[:3, :3] = slerp(u).as_matrix()
            T_u[:3, 3] = (1 - u) * T_a[:3, 3] + u * T_b[:3, 3]
            qq, ok = self.ik(arm, T_u, qq, valid=valid, limit_margin=0.0)
            if not ok or np.max(np.abs(qq - wps[-1])) > max_jump:
                if why is not None:
                    why.append(("ik failed" if not ok else f"jump {np.max(np.abs(qq - wps[-1])):.2f} rad", float(u)))
                return None
            wps.append(qq.copy())
        return densify(np.array(wps), 0.02)

    # -------------------------------------------------------------------------------- collisions
    @cached_property
    def _geom(self):
        import coal
        import pinocchio as pin

        gm = pin.buildGeomFromUrdfString(self.kin.model, self.urdf, pin.COLLISION)
        # the table block and the object cylinder, attached to the universe (object placement set per query)
        hx, hy = 0.725 / 2, 1.05 / 2
        tbl = pin.GeometryObject("table", 0, 0, pin.SE3(np.eye(3), np.array([TABLE_CENTRE[0], TABLE_CENTRE[1], self.table_z - TABLE_THICKNESS / 2])),
                                 coal.Box(2 * hx, 2 * hy, TABLE_THICKNESS))
        obj = pin.GeometryObject("object", 0, 0, pin.SE3.Identity(), coal.Cylinder(self.object_radius, self.object_height))
        # the floor the robot stands on (SAPIEN's ground plane at z = 0, under the table top by
        # TABLE_THICKNESS): without it RRT-Connect swung the left forearm down beside the table,
        # below the floor, and in SAPIEN the arm stuck on the ground (measured, exp1: joint
        # errors up to 1 rad, the left hand closed 0.77 m from the can)
        gnd = pin.GeometryObject("table_floor", 0, 0, pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.5])), coal.Box(6.0, 6.0, 1.0))
        self._table_gid = gm.addGeometryObject(tbl)
        self._floor_gid = gm.addGeometryObject(gnd)
        self._object_gid = gm.addGeometryObject(obj)
        names = [g.name for g in gm.geometryObjects]

        def group(n):
            for key in ("left_arm", "right_arm", "left_hand", "right_hand"):
                if n.startswith(key):
                    return key
            if n.startswith("table"):
                return "table"  # the table block and the floor
            return n.split("_")[0] if n != "object" else n

        joint_of = [self.kin.model.names[g.parentJoint] for g in gm.geometryObjects]
        parent_of = {self.kin.model.names[j]: self.kin.model.names[self.kin.model.parents[j]]
                     for j in range(1, self.kin.model.njoints)}

        def coarse(n):
            """The geometries worth checking: arm links, hand mount, palm, knuckles, fingertips."""
            if "_hand_" in n:
                return any(k in n for k in ("mount", "palm", "knuckle", "distal"))
            if "_arm_" in n:
                return not any(k in n for k in ("base_link", "_1_link"))
            return True

        pairs = {}
        for a in range(len(names)):
            for b in range(a + 1, len(names)):
                if not (coarse(names[a]) and coarse(names[b])):
                    continue
                ga, gb = group(names[a]), group(names[b])
                ja, jb = joint_of[a], joint_of[b]
                if ga == gb or ja == jb or parent_of.get(ja) == jb or parent_of.get(jb) == ja:
                    continue  # inside one arm or hand (joint limits keep them apart), or adjacent
                side_a, side_b = ga.split("_")[0], gb.split("_")[0]
                if {ga, gb} == {"table", "object"}:
                    continue
                if side_a == side_b and side_a in ("left", "right"):
                    continue  # a hand against its own arm: the mount keeps them apart
                if "vito" in (ga, gb) and "table" in (ga, gb):
                    continue
                if "vito" in (ga, gb) and not any(k in (names[a] + names[b]) for k in ("_hand_", "_5_link", "_6_link", "_7_link")):
                    continue  # the torso is touched only by forearms and hands
                pairs[(a, b)] = (ga, gb)
        for a, b in pairs:
            gm.addCollisionPair(pin.CollisionPair(a, b))
        gd = pin.GeometryData(gm)
        self._pair_groups = [pairs[(cp.first, cp.second)] for cp in gm.collisionPairs]
        self._names = names
        return gm, gd

    def _mask(self, has_obj: bool, holding: tuple, moving) -> tuple:
        hold = {f"{SIDES[e]}_hand" for e in holding}
        mov = None if moving is None else {f"{SIDES[moving]}_arm", f"{SIDES[moving]}_hand", "object"}
        out = []
        for ga, gb in self._pair_groups:
            on = True
            if "object" in (ga, gb):
                on = has_obj and not ({ga, gb} & hold)
            if on and mov is not None and not ({ga, gb} & mov):
                on = False  # neither body moves: its state was checked before
            out.append(on)
        return tuple(out)

    def collision_free(self, q: np.ndarray, T_obj: np.ndarray | None = None, holding: tuple[int, ...] | None = None,
                       return_pairs: bool = False, moving: int | None = None):
        """True if no checked pair is in contact. ``holding``: hands touching the object (not
        checked against it; default: both hands, the object being held or exchanged).
        ``moving``: only pairs involving this arm/hand (and the object) are checked, the rest of
        the robot being static during a single-arm motion."""
        import pinocchio as pin

        gm, gd = self._geom
        self.stats["collision_checks"] += 1
        q = np.asarray(q, float)
        pin.updateGeometryPlacements(self.kin.model, self.kin.data, gm, gd, q)
        if T_obj is not None:  # universe geometries are not moved by updateGeometryPlacements
            gd.oMg[self._object_gid] = pin.SE3(T_obj[:3, :3].copy(), T_obj[:3, 3].copy())
        key = (T_obj is not None, tuple(sorted(holding if holding is not None else SIDES)), moving)
        if key not in self._masks:
            self._masks[key] = self._mask(*key)
        mask = self._masks[key]
        if mask is not self._active:
            for k, on in enumerate(mask):
                if self._active is None or self._active[k] != on:
                    if on:
                        gd.activateCollisionPair(k)
                    else:
                        gd.deactivateCollisionPair(k)
            self._active = mask
        hit = pin.computeCollisions(gm, gd, not return_pairs)
        if not return_pairs:
            return not hit
        bad = [(self._names[gm.collisionPairs[k].first], self._names[gm.collisionPairs[k].second])
               for k, r in enumerate(gd.collisionResults) if mask[k] and r.isCollision()]
        return not bad, bad
