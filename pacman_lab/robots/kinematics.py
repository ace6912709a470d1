"""Pinocchio kinematics built from the same URDF text SAPIEN loads.

:func:`build_kinematics` parses the URDF with ``pin.buildModelFromXML`` after removing visual
and collision elements (kinematics only; Pinocchio's urdfdom does not know SAPIEN's
``<capsule>``), so inertials, joint origins, axes and limits are exactly those SAPIEN uses.

Joint order. Pinocchio's parser numbers joints depth-first (siblings by joint name); SAPIEN's
articulation (PhysX) numbers links breadth-first (by depth). For a chain they agree, for a hand
they do not. :func:`build_kinematics` therefore renumbers the parsed model's joints into SAPIEN's
order (:func:`pacman_lab.robots.urdf.canonical_joint_order`; parents still precede children, so
it is a valid Pinocchio model), copying joint models, placements, inertias (fixed links already
merged by the parser), limits and every frame. Then ``model.names[1:]`` equals
``[j.name for j in articulation.get_active_joints()]`` (:func:`assert_same_joint_order` checks
it). Every joint here is 1-DoF (revolute / prismatic), so ``nq == nv == len(joint_names)`` and
a configuration vector means the same thing in both libraries.

Mimic (coupled) joints are kept as ordinary joints in the model (``mimic=False``), again to
match SAPIEN's active joints; the coupling ``q_j = m q_master + b`` is exposed as an affine map
``q = E q_act + b`` (:attr:`KinematicModel.E`, :meth:`KinematicModel.expand`). IK with
``coupled=True`` (default) works in the actuated coordinates (Jacobian ``J E``), so the coupling
holds exactly in the solution.

IK (:func:`solve_ik`): damped least squares on the SE(3) log error (Pinocchio's CLIK scheme),
``dq = J^T (J J^T + lambda^2 I)^-1 e`` with ``e = log6(T(q)^-1 T*)`` expressed in the frame,
clipped to the joint limits after every step, with optional random restarts.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from pacman_lab.robots.urdf import (
    URDFError,
    canonical_joint_order,
    parse_urdf_xml,
    sort_joints_by_name,
    validate_urdf_tree,
)

__all__ = ["KinematicModel", "build_kinematics", "assert_same_joint_order", "solve_ik", "IKResult"]


def _kinematic_xml(urdf: str | Path, name: str | None = None) -> tuple[str, ET.Element, str]:
    from pacman_lab.sim.scene import read_urdf  # no sapien import at module level there

    text, source, _ = read_urdf(urdf, name)
    root = parse_urdf_xml(text, source=source)
    validate_urdf_tree(root, source=source)
    for link in root.findall("link"):
        for tag in ("visual", "collision"):
            for e in link.findall(tag):
                link.remove(e)
    sort_joints_by_name(root)
    return ET.tostring(root, encoding="unicode"), root, source


@dataclass
class KinematicModel:
    """A Pinocchio model + data with names and coupling, in SAPIEN's active-joint order."""

    model: object  # pin.Model
    data: object  # pin.Data
    joint_names: list[str]
    link_names: list[str]
    lower: np.ndarray
    upper: np.ndarray
    source: str = "<URDF string>"
    #: (joint, master, multiplier, offset) for every <mimic>
    mimics: list[tuple[str, str, float, float]] = field(default_factory=list)
    #: 4x4 pose of the root link in the world (SAPIEN's root_pose); FK results include it
    root_pose: np.ndarray = field(default_factory=lambda: np.eye(4))

    # ------------------------------------------------------------------ names and coupling
    @property
    def nq(self) -> int:
        return int(self.model.nq)

    def joint_index(self, name: str) -> int:
        try:
            return self.joint_names.index(name)
        except ValueError:
            raise KeyError(f"{self.source}: no joint named '{name}'") from None

    def frame_id(self, frame: str) -> int:
        if not self.model.existFrame(frame):
            raise KeyError(f"{self.source}: no frame (link or joint) named '{frame}'")
        return int(self.model.getFrameId(frame))

    @property
    def actuated_names(self) -> list[str]:
        """Joints that are not mimics, in model order."""
        coupled = {m[0] for m in self.mimics}
        return [n for n in self.joint_names if n not in coupled]

    @property
    def E(self) -> np.ndarray:
        """``nq x n_act`` matrix with ``q = E q_act + b`` (mimic chains resolved)."""
        return self._affine()[0]

    @property
    def b(self) -> np.ndarray:
        return self._affine()[1]

    def _affine(self):
        act = self.actuated_names
        E = np.zeros((self.nq, len(act)))
        b = np.zeros(self.nq)
        rule = {m[0]: m[1:] for m in self.mimics}

        def row(n, depth=0):
            if depth > len(self.joint_names):
                raise URDFError(f"URDF {self.source}: mimic loop at joint '{n}'")
            if n not in rule:
                r = np.zeros(len(act))
                r[act.index(n)] = 1.0
                return r, 0.0
            master, mult, off = rule[n]
            r, c = row(master, depth + 1)
            return mult * r, mult * c + off

        for i, n in enumerate(self.joint_names):
            E[i], b[i] = row(n)
        return E, b

    def expand(self, q_act: Sequence[float]) -> np.ndarray:
        """Full configuration from the actuated one (coupling exact)."""
        return self.E @ np.asarray(q_act, float) + self.b

    def reduce(self, q: Sequence[float]) -> np.ndarray:
        """Actuated part of a full configuration."""
        q = np.asarray(q, float)
        return q[[self.joint_index(n) for n in self.actuated_names]]

    def coupling_residual(self, q: Sequence[float]) -> float:
        """max |q_j - (m q_master + b)| over the mimic joints (rad)."""
        q = np.asarray(q, float)
        if not self.mimics:
            return 0.0
        return float(max(abs(q[self.joint_index(j)] - (m * q[self.joint_index(mj)] + o)) for j, mj, m, o in self.mimics))

    def set_root_pose(self, pose) -> None:
        """Set the world pose of the root link: a 4x4 matrix or anything with
        ``to_transformation_matrix()`` (e.g. ``articulation.get_root_pose()`` of a free hand)."""
        T = pose.to_transformation_matrix() if hasattr(pose, "to_transformation_matrix") else pose
        T = np.asarray(T, float)
        if T.shape != (4, 4):
            raise ValueError(f"root pose must be 4x4, got shape {T.shape}")
        self.root_pose = T

    # ------------------------------------------------------------------ kinematics
    def _fk(self, q) -> None:
        import pinocchio as pin

        q = np.asarray(q, float).reshape(self.nq)
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)

    def frame_pose(self, q: Sequence[float], frame: str) -> np.ndarray:
        """4x4 world pose of a link or joint frame at configuration ``q``."""
        self._fk(q)
        return self.root_pose @ self.data.oMf[self.frame_id(frame)].homogeneous

    def link_poses(self, q: Sequence[float]) -> dict[str, np.ndarray]:
        """Forward kinematics of every link: name -> 4x4 world pose."""
        self._fk(q)
        return {n: self.root_pose @ self.data.oMf[self.frame_id(n)].homogeneous for n in self.link_names}

    def jacobian(self, q: Sequence[float], frame: str, reference: str = "world") -> np.ndarray:
        """6 x nq frame Jacobian (linear rows first).

        ``reference``: ``"world"`` (LOCAL_WORLD_ALIGNED: velocity of the frame origin and angular
        velocity, both in world axes), ``"local"`` (frame axes) or ``"spatial"`` (pin.WORLD).
        The root pose's rotation is applied for the world-axis variants.
        """
        import pinocchio as pin

        rf = {"world": pin.LOCAL_WORLD_ALIGNED, "local": pin.LOCAL, "spatial": pin.WORLD}[reference]
        q = np.asarray(q, float).reshape(self.nq)
        J = pin.computeFrameJacobian(self.model, self.data, q, self.frame_id(frame), rf)
        if reference != "local" and not np.allclose(self.root_pose, np.eye(4)):
            R = self.root_pose[:3, :3]
            J = np.vstack([R @ J[:3], R @ J[3:]])
            if reference == "spatial":
                J[:3] += np.cross(self.root_pose[:3, 3], J[3:].T).T
        return J

    def random_configuration(self, rng: np.random.Generator, coupled: bool = True) -> np.ndarray:
        """Uniform inside the limits; with ``coupled`` the mimic joints follow their masters."""
        q = rng.uniform(self.lower, self.upper)
        if coupled and self.mimics:
            q = self.expand(self.reduce(q))
            q = np.clip(q, self.lower, self.upper)
        return q


def _renumber(src, order: list[str]):
    """Copy of the Pinocchio model ``src`` with its joints numbered in ``order`` (topological)."""
    import pinocchio as pin

    new = pin.Model()
    new.name = src.name
    idmap = {0: 0}
    for name in order:
        old = src.getJointId(name)
        jm = src.joints[old]
        iq, nq, iv, nv = jm.idx_q, jm.nq, jm.idx_v, jm.nv
        parent = src.parents[old]
        if parent not in idmap:
            raise URDFError(f"joint '{name}' comes before its parent joint in the requested order")
        nid = new.addJoint(
            idmap[parent], jm, src.jointPlacements[old], name,
            src.effortLimit[iv:iv + nv], src.velocityLimit[iv:iv + nv],
            src.lowerPositionLimit[iq:iq + nq], src.upperPositionLimit[iq:iq + nq],
        )
        new.appendBodyToJoint(nid, src.inertias[old], pin.SE3.Identity())
        new.damping[new.joints[nid].idx_v:new.joints[nid].idx_v + nv] = src.damping[iv:iv + nv]
        idmap[old] = nid
    for f in list(src.frames)[1:]:  # frame ids are kept: same insertion order
        new.addFrame(pin.Frame(f.name, idmap[f.parentJoint], f.parentFrame, f.placement, f.type, f.inertia), False)
    return new


def build_kinematics(urdf: str | Path, root_pose: np.ndarray | None = None, name: str | None = None) -> KinematicModel:
    """Pinocchio handle for a URDF path or XML string (the same input given to ``load_urdf``)."""
    import pinocchio as pin

    xml, root, source = _kinematic_xml(urdf, name)
    parsed = pin.buildModelFromXML(xml)
    order = canonical_joint_order(root)
    if sorted(order) != sorted(list(parsed.names)[1:]):
        raise URDFError(f"URDF {source}: Pinocchio joints {list(parsed.names)[1:]} differ from the URDF's {order}")
    model = _renumber(parsed, order)
    names = list(model.names)[1:]
    for j in model.joints[1:]:
        if j.nq != 1 or j.nv != 1:
            raise URDFError(f"URDF {source}: joint '{names[j.id - 1]}' is not 1-DoF ({j.shortname()})")
    links = [f.name for f in model.frames if f.type == pin.FrameType.BODY]
    mimics = []
    for j in root.findall("joint"):
        m = j.find("mimic")
        if m is not None:
            mimics.append((j.get("name"), m.get("joint"), float(m.get("multiplier", 1.0)), float(m.get("offset", 0.0))))
    return KinematicModel(
        model=model,
        data=model.createData(),
        joint_names=names,
        link_names=links,
        lower=np.array(model.lowerPositionLimit, float),
        upper=np.array(model.upperPositionLimit, float),
        source=source,
        mimics=mimics,
        root_pose=np.eye(4) if root_pose is None else np.asarray(root_pose, float),
    )


def assert_same_joint_order(kin: KinematicModel, articulation) -> None:
    """Raise ``AssertionError`` unless SAPIEN's active joints are the model's joints, in order."""
    sapien_names = [j.get_name() for j in articulation.get_active_joints()]
    assert sapien_names == kin.joint_names, (
        f"{kin.source}: SAPIEN active joints {sapien_names} != Pinocchio joints {kin.joint_names}"
    )


@dataclass
class IKResult:
    q: np.ndarray
    success: bool
    error: float  # norm of the 6-D log error at the solution (m and rad mixed, weighted)
    position_error: float  # m
    rotation_error: float  # rad
    iterations: int

    def __iter__(self):  # (q, success, error) unpacking
        return iter((self.q, self.success, self.error))


def solve_ik(
    model: KinematicModel,
    frame: str,
    target_4x4: np.ndarray,
    q0: Sequence[float],
    *,
    joints: Iterable[str] | None = None,
    coupled: bool = True,
    position_only: bool = False,
    max_iters: int = 300,
    tol_position: float = 1e-5,
    tol_rotation: float = 1e-4,
    damping: float = 1e-3,
    step: float = 1.0,
    max_step: float = 0.3,
    restarts: int = 0,
    seed: int = 0,
) -> IKResult:
    """Damped-least-squares IK for one frame, respecting joint limits.

    ``target_4x4``: desired world pose of ``frame`` (the model's ``root_pose`` is accounted for).
    ``joints``: names of the joints allowed to move (default all; e.g. one Vito arm), the others
    keep their ``q0`` values. ``position_only``: ignore the orientation. ``restarts``: further
    attempts from uniform random configurations (seeded) if the first does not converge.
    Returns an :class:`IKResult` that unpacks as ``(q, success, error)``; ``success`` means
    position error <= ``tol_position`` (m) and rotation error <= ``tol_rotation`` (rad).
    """
    import pinocchio as pin

    q0 = np.asarray(q0, float).reshape(model.nq)
    fid = model.frame_id(frame)
    T_world = np.asarray(target_4x4, float)
    target = pin.SE3(np.linalg.inv(model.root_pose) @ T_world)

    if coupled and model.mimics:
        E, b = model.E, model.b
        act = model.actuated_names
    else:
        E, b = np.eye(model.nq), np.zeros(model.nq)
        act = list(model.joint_names)
    movable = set(model.joint_names if joints is None else joints)
    unknown = movable - set(model.joint_names)
    if unknown:
        raise KeyError(f"{model.source}: no joints named {sorted(unknown)}")
    cols = [k for k, n in enumerate(act) if n in movable]
    Em = E[:, cols]
    lo, hi = model.lower, model.upper
    rng = np.random.default_rng(seed)

    def attempt(q_start):
        q = np.clip(q_start, lo, hi)
        if coupled and model.mimics:
            # impose the coupling from the start: q = E z + b with z the actuated values
            z = np.linalg.lstsq(E, q - b, rcond=None)[0]
            q = np.clip(E @ z + b, lo, hi)
        best = None
        for it in range(max_iters + 1):
            pin.forwardKinematics(model.model, model.data, q)
            pin.updateFramePlacements(model.model, model.data)
            cur = model.data.oMf[fid]
            dM = cur.actInv(target)
            err = pin.log6(dM).vector  # in the frame: [v, w]
            perr = float(np.linalg.norm(target.translation - cur.translation))
            rerr = float(np.linalg.norm(err[3:]))
            if best is None or perr + rerr < best[1] + best[2]:
                best = (q.copy(), perr, rerr, it)
            if perr <= tol_position and (position_only or rerr <= tol_rotation):
                return q, perr, rerr, it, True
            if it == max_iters:
                break
            J = pin.computeFrameJacobian(model.model, model.data, q, fid, pin.LOCAL)
            J = -pin.Jlog6(dM.inverse()) @ J  # d(err)/dq
            if position_only:
                # position error in world axes; LOCAL_WORLD_ALIGNED linear rows
                Jw = pin.computeFrameJacobian(model.model, model.data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
                A = Jw @ Em
                e = target.translation - cur.translation
                dz = A.T @ np.linalg.solve(A @ A.T + damping**2 * np.eye(3), e)
            else:
                A = -J @ Em
                dz = A.T @ np.linalg.solve(A @ A.T + damping**2 * np.eye(6), err)
            n = np.linalg.norm(dz)
            if n > max_step:
                dz *= max_step / n
            q = np.clip(q + step * (Em @ dz), lo, hi)
        q, perr, rerr, it = best
        return q, perr, rerr, it, False

    starts = [q0] + [np.where(np.isin(model.joint_names, list(movable)), rng.uniform(lo, hi), q0) for _ in range(restarts)]
    best = None
    for qs in starts:
        q, perr, rerr, it, ok = attempt(qs)
        if ok:
            best = (q, perr, rerr, it, ok)
            break
        if best is None or perr + (0 if position_only else rerr) < best[1] + (0 if position_only else best[2]):
            best = (q, perr, rerr, it, ok)
    q, perr, rerr, it, ok = best
    return IKResult(
        q=q,
        success=bool(ok),
        error=float(perr if position_only else np.hypot(perr, rerr)),
        position_error=perr,
        rotation_error=rerr,
        iterations=int(it),
    )
