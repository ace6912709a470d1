"""The learned experts of a grasp type (annex A.3, Secs 3.3-3.4, Eqs 10-16) and the hand they use.

- :class:`HandKinematics`: the DLR-HIT-II-like hand of :mod:`pacman_lab.robots.dlr_hit` with
  forward kinematics ``s_{1:N_L} = k^for(h_w, h_c)`` (Eq. 22) for thousands of hand poses at
  once (numpy over the Pinocchio model's kinematic tree; checked against Pinocchio in the
  tests), and the links' surfaces: the URDF collision shapes (a palm box, capsules on the
  phalanges), so closest points (Eq. 11) and penetration depths (the collision expert W,
  Sec. 4.2) are exact and vectorised.
- :class:`ContactModel` ``M_i(u, r)`` (Eqs 10-13): a :class:`~.kernels.ProductKDE` over the pose
  ``u_ij = v_j^-1 o s_i`` of link ``L_i`` relative to the frames of the training cloud's features
  near it (Eq. 12), weighted by ``w_ij = exp(-lambda ||p_j - a_ij||^2)`` within ``delta_i`` (Eq. 11).
- :class:`HandConfigModel` ``C(h_c)`` (Eqs 14-16): a KDE on the line through the grasp
  configuration ``h_c^g`` and the approach configuration ``h_c^t``.
- :class:`GraspModel` and :func:`learn_grasp`: one grasp type from one demonstration.

Joint vectors ``h_c`` (D = 20, Fig. 6) are in :attr:`HandKinematics.joint_names` order, which is
the Pinocchio model's and SAPIEN's active-joint order (:mod:`pacman_lab.robots.kinematics`).
Poses are 4x4 matrices; quaternions (w, x, y, z).
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, fields

import numpy as np

from pacman_lab.geometry.poses import rpy_matrix

from .features import SurfaceFeatures
from .kernels import LOG_2PI, ProductKDE, matrix_to_quat, qmul, qrot

__all__ = ["LinkShape", "HandKinematics", "LearningSettings", "ContactModel", "HandConfigModel",
           "GraspModel", "learn_grasp", "rigid_inverse", "close_fingers"]


def rigid_inverse(T) -> np.ndarray:
    """Inverse of rigid transforms (..., 4, 4)."""
    T = np.asarray(T, float)
    out = np.zeros_like(T)
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    out[..., :3, :3] = Rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", Rt, T[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


# ----------------------------------------------------------------------------- link surfaces
@dataclass(frozen=True)
class LinkShape:
    """One collision shape of a link, in the link frame: a capsule (segment ``a``-``b``,
    ``radius``) or a box (``centre``, rotation ``R`` (3x3, box axes as columns), ``half`` extents)."""

    kind: str
    a: tuple = (0.0, 0.0, 0.0)
    b: tuple = (0.0, 0.0, 0.0)
    radius: float = 0.0
    centre: tuple = (0.0, 0.0, 0.0)
    R: tuple = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    half: tuple = (0.0, 0.0, 0.0)

    def area(self) -> float:
        if self.kind == "capsule":
            L = float(np.linalg.norm(np.subtract(self.b, self.a)))
            return 2 * math.pi * self.radius * L + 4 * math.pi * self.radius ** 2
        hx, hy, hz = self.half
        return 8 * (hx * hy + hy * hz + hx * hz)

    def signed_distance(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Signed distance (m, negative inside) of points ``x`` (..., 3) and their closest
        surface points (..., 3)."""
        x = np.asarray(x, float)
        if self.kind == "capsule":
            a, b = np.asarray(self.a), np.asarray(self.b)
            ab = b - a
            L2 = float(ab @ ab)
            t = np.clip(((x - a) @ ab) / L2, 0.0, 1.0) if L2 > 0 else np.zeros(x.shape[:-1])
            c = a + t[..., None] * ab
            d = x - c
            n = np.linalg.norm(d, axis=-1)
            u = d / np.maximum(n, 1e-12)[..., None]
            return n - self.radius, c + self.radius * u
        R, c, h = np.asarray(self.R), np.asarray(self.centre), np.asarray(self.half)
        loc = (x - c) @ R
        qd = np.abs(loc) - h
        outside = np.linalg.norm(np.maximum(qd, 0.0), axis=-1)
        inside = np.minimum(qd.max(axis=-1), 0.0)
        cl = np.clip(loc, -h, h)
        ins = np.all(qd < 0, axis=-1)
        if np.any(ins):  # inside: push the nearest face's coordinate onto that face
            k = np.argmax(qd, axis=-1)
            face = np.take_along_axis(np.sign(loc) * h, k[..., None], -1)[..., 0]
            cl_in = cl.copy()
            np.put_along_axis(cl_in, k[..., None], face[..., None], -1)
            cl = np.where(ins[..., None], cl_in, cl)
        return outside + inside, cl @ R.T + c

    def lowest_z(self, T: np.ndarray) -> np.ndarray:
        """Lowest world z of the shape under link poses ``T`` (..., 4, 4)."""
        if self.kind == "capsule":
            za = T[..., 2, :3] @ np.asarray(self.a) + T[..., 2, 3]
            zb = T[..., 2, :3] @ np.asarray(self.b) + T[..., 2, 3]
            return np.minimum(za, zb) - self.radius
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * np.asarray(self.half)
        pts = corners @ np.asarray(self.R).T + np.asarray(self.centre)
        z = np.einsum("...j,kj->...k", T[..., 2, :3], pts) + T[..., 2, 3][..., None]
        return z.min(axis=-1)

    def bounding_radius(self) -> tuple[np.ndarray, float]:
        """Centre and radius of a ball containing the shape (link frame)."""
        if self.kind == "capsule":
            a, b = np.asarray(self.a), np.asarray(self.b)
            return (a + b) / 2, float(np.linalg.norm(b - a) / 2 + self.radius)
        return np.asarray(self.centre), float(np.linalg.norm(self.half))

    def sample(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` area-uniform points on the shape's surface (link frame)."""
        if self.kind == "capsule":
            a, b = np.asarray(self.a), np.asarray(self.b)
            ab = b - a
            L = float(np.linalg.norm(ab))
            d = rng.normal(size=(n, 3))
            d /= np.linalg.norm(d, axis=1, keepdims=True)
            axis = ab / L if L > 0 else np.array([0.0, 0.0, 1.0])
            side = rng.random(n) < (2 * math.pi * self.radius * L) / self.area()
            d_side = d - (d @ axis)[:, None] * axis
            d_side /= np.maximum(np.linalg.norm(d_side, axis=1, keepdims=True), 1e-12)
            t = rng.random(n)
            p_side = a + t[:, None] * ab + self.radius * d_side
            cap = np.where(((d @ axis) > 0)[:, None], b, a)
            p_cap = cap + self.radius * d
            return np.where(side[:, None], p_side, p_cap)
        h = np.asarray(self.half)
        areas = np.array([h[1] * h[2], h[0] * h[2], h[0] * h[1]]).repeat(2)
        face = rng.choice(6, size=n, p=areas / areas.sum())
        loc = rng.uniform(-1, 1, size=(n, 3)) * h
        ax = face // 2
        loc[np.arange(n), ax] = np.where(face % 2 == 0, -1.0, 1.0) * h[ax]
        return loc @ np.asarray(self.R).T + np.asarray(self.centre)


def _link_shapes(urdf: str) -> dict[str, list[LinkShape]]:
    root = ET.fromstring(urdf)
    out: dict[str, list[LinkShape]] = {}
    for link in root.findall("link"):
        shapes = []
        for col in link.findall("collision"):
            o = col.find("origin")
            xyz = np.array([float(v) for v in (o.get("xyz", "0 0 0").split() if o is not None else "0 0 0".split())])
            rpy = [float(v) for v in (o.get("rpy", "0 0 0").split() if o is not None else "0 0 0".split())]
            R = rpy_matrix(*rpy)
            g = col.find("geometry")[0]
            if g.tag == "capsule":
                L, r = float(g.get("length")), float(g.get("radius"))
                a, b = xyz - R[:, 2] * L / 2, xyz + R[:, 2] * L / 2
                shapes.append(LinkShape("capsule", a=tuple(a), b=tuple(b), radius=r))
            elif g.tag == "box":
                size = np.array([float(v) for v in g.get("size").split()])
                shapes.append(LinkShape("box", centre=tuple(xyz), R=tuple(map(tuple, R)), half=tuple(size / 2)))
            else:
                raise ValueError(f"hand URDF: link '{link.get('name')}' has an unsupported collision shape <{g.tag}>")
        if shapes:
            out[link.get("name")] = shapes
    return out


def _rodrigues(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3)[None] + s * K[None] + (1 - c) * (K @ K)[None]


class HandKinematics:
    """The DLR-HIT-II-like hand (:mod:`pacman_lab.robots.dlr_hit`) for A.3.

    The wrist pose ``h_w`` is the world pose of the hand frame ``dlr_palm_link`` (y wrist to
    knuckles, x the palm normal). ``links``: the N_L = 16 links with a surface (palm, and the
    proximal, middle and distal phalanx of each finger). ``joint_names`` (D = 20): the order of
    every ``q``. :meth:`fk` is batched numpy forward kinematics over the Pinocchio model's tree;
    :meth:`fk_pinocchio` the per-pose Pinocchio reference.
    """

    def __init__(self, prefix: str = "dlr_"):
        from pacman_lab.robots.dlr_hit import dlr_hit_urdf
        from pacman_lab.robots.kinematics import build_kinematics

        urdf = dlr_hit_urdf(prefix)
        self.kin = build_kinematics(urdf)
        self.prefix = prefix
        self.palm = f"{prefix}palm_link"
        self.joint_names = list(self.kin.joint_names)
        self.D = len(self.joint_names)
        self.lower = np.array(self.kin.lower, float)
        self.upper = np.array(self.kin.upper, float)
        self.E, self.b = self.kin.E, self.kin.b
        self.actuated_index = np.array([self.kin.joint_index(n) for n in self.kin.actuated_names])
        shapes = _link_shapes(urdf)
        self.links = [n for n in self.kin.link_names if n in shapes]
        self.shapes = {n: shapes[n] for n in self.links}
        self._build_tree()

    def _build_tree(self) -> None:
        import pinocchio as pin

        m, d = self.kin.model, self.kin.data
        pin.forwardKinematics(m, d, np.zeros(m.nq))
        self._parents = [int(m.parents[i]) for i in range(m.njoints)]
        self._M = [np.asarray(m.jointPlacements[i].homogeneous) for i in range(m.njoints)]
        self._axis = [None] + [np.asarray(d.joints[i].S).reshape(-1)[3:6].copy() for i in range(1, m.njoints)]
        self._iq = [None] + [int(m.joints[i].idx_q) for i in range(1, m.njoints)]
        self._frame = {}
        for n in self.kin.link_names:
            f = m.frames[m.getFrameId(n)]
            self._frame[n] = (int(f.parentJoint), np.asarray(f.placement.homogeneous))

    # ---------------------------------------------------------------- configurations
    def check_q(self, q, name: str = "q") -> np.ndarray:
        q = np.asarray(q, float)
        if q.shape[-1] != self.D:
            raise ValueError(f"{name}: a hand configuration has D = {self.D} joint angles, got shape {q.shape}")
        if not np.isfinite(q).all():
            raise ValueError(f"{name}: contains NaN or inf")
        return q

    def project(self, q) -> np.ndarray:
        """The nearest coupled configuration inside the joint limits: actuated angles kept,
        distal = middle (``q = E q_act + b``, :mod:`pacman_lab.robots.kinematics`), then clipped."""
        q = np.asarray(q, float)
        return np.clip(q[..., self.actuated_index] @ self.E.T + self.b, self.lower, self.upper)

    # ---------------------------------------------------------------- forward kinematics (Eq. 22)
    def fk(self, wrist, q, links=None) -> np.ndarray:
        """World poses (B, L, 4, 4) of ``links`` (default :attr:`links`) for wrist poses
        ``wrist`` (4, 4) or (B, 4, 4) and configurations ``q`` (D,) or (B, D)."""
        q = np.atleast_2d(np.asarray(q, float))
        W = np.asarray(wrist, float)
        B = max(len(q), 1 if W.ndim == 2 else len(W))
        W = np.broadcast_to(W, (B, 4, 4))
        q = np.broadcast_to(q, (B, self.D))
        links = self.links if links is None else list(links)
        need = set()
        for n in links:
            j = self._frame[n][0]
            while j > 0 and j not in need:
                need.add(j)
                j = self._parents[j]
        T = {0: W}
        for j in sorted(need):  # parents precede children in a Pinocchio model
            PM = T[self._parents[j]] @ self._M[j]
            R = _rodrigues(self._axis[j], q[:, self._iq[j]])
            Tj = PM.copy()
            Tj[:, :3, :3] = PM[:, :3, :3] @ R
            T[j] = Tj
        return np.stack([T[self._frame[n][0]] @ self._frame[n][1] for n in links], axis=1)

    def fk_pq(self, wrist_p, wrist_q, q, links=None) -> tuple[np.ndarray, np.ndarray]:
        """The same forward kinematics on (position, quaternion) pairs: wrist ``(B, 3)``,
        ``(B, 4)`` (or one), configurations (B, D); returns link positions (B, L, 3) and
        quaternions (B, L, 4). This is the SA's inner loop, so it works level by level of the
        tree (the five fingers' joints at one depth in one step), and a joint's local rotation
        ``q_M (cos t/2, sin t/2 a)`` is ``cos(t/2) q_M + sin(t/2) (q_M (0, a))`` with constants
        ``q_M`` (placement) and ``q_M (0, a)``."""
        q = np.atleast_2d(np.asarray(q, float))
        wp, wq = np.atleast_2d(np.asarray(wrist_p, float)), np.atleast_2d(np.asarray(wrist_q, float))
        B = max(len(q), len(wp), len(wq))
        links = self.links if links is None else list(links)
        key = tuple(links)
        if not hasattr(self, "_pq_cache"):
            self._pq_cache = {}
        if key not in self._pq_cache:
            need = set()
            for n in links:
                j = self._frame[n][0]
                while j > 0 and j not in need:
                    need.add(j)
                    j = self._parents[j]
            depth = {0: 0}
            for j in sorted(need):
                depth[j] = depth[self._parents[j]] + 1
            levels = []
            for d in range(1, max(depth.values(), default=0) + 1):
                js = np.array(sorted(j for j in need if depth[j] == d), int)
                qM = matrix_to_quat(np.stack([self._M[j][:3, :3] for j in js]))
                bM = qmul(qM, np.column_stack([np.zeros(len(js)), np.stack([self._axis[j] for j in js])]))
                levels.append((js, np.array([self._parents[j] for j in js]), np.array([self._iq[j] for j in js]),
                               np.stack([self._M[j][:3, 3] for j in js]), qM, bM))
            fj = np.array([self._frame[n][0] for n in links], int)
            pF = np.stack([self._frame[n][1][:3, 3] for n in links])
            qF = matrix_to_quat(np.stack([self._frame[n][1][:3, :3] for n in links]))
            self._pq_cache[key] = (levels, fj, pF, qF)
        levels, fj, pF, qF = self._pq_cache[key]
        nj = len(self._M)
        P = np.empty((B, nj, 3))
        Q = np.empty((B, nj, 4))
        P[:, 0] = wp
        Q[:, 0] = wq
        for js, par, iq, pM, qM, bM in levels:
            Qp, Pp = Q[:, par], P[:, par]
            half = 0.5 * q[:, iq]
            local = np.cos(half)[..., None] * qM + np.sin(half)[..., None] * bM
            P[:, js] = Pp + qrot(Qp, pM)
            Q[:, js] = qmul(Qp, local)
        Qf = Q[:, fj]
        return P[:, fj] + qrot(Qf, pF), qmul(Qf, qF)

    def fk_pinocchio(self, wrist, q) -> dict[str, np.ndarray]:
        """Pinocchio forward kinematics of one pose: link name -> 4x4 world pose."""
        self.kin.set_root_pose(np.asarray(wrist, float))
        try:
            return self.kin.link_poses(self.check_q(q))
        finally:
            self.kin.set_root_pose(np.eye(4))

    # ---------------------------------------------------------------- surfaces
    def signed_distance(self, link: str, x_link) -> tuple[np.ndarray, np.ndarray]:
        """Signed distance (m) of points (link frame) to ``link``'s surface and the closest
        surface points ``a_ij`` of Eq. (11) (link frame)."""
        best_d, best_a = None, None
        for s in self.shapes[link]:
            d, a = s.signed_distance(x_link)
            if best_d is None:
                best_d, best_a = d, a
            else:
                take = d < best_d
                best_d = np.where(take, d, best_d)
                best_a = np.where(take[..., None], a, best_a)
        return best_d, best_a

    def surface_points(self, link: str, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` area-uniform samples of ``link``'s surface in the link frame."""
        sh = self.shapes[link]
        areas = np.array([s.area() for s in sh])
        k = rng.choice(len(sh), size=n, p=areas / areas.sum())
        out = np.empty((n, 3))
        for i, s in enumerate(sh):
            m = k == i
            if m.any():
                out[m] = s.sample(int(m.sum()), rng)
        return out


# ----------------------------------------------------------------------------- settings
@dataclass(frozen=True)
class LearningSettings:
    """The constants of Eqs (11), (13) and (16) the annex does not give ("chosen empirically",
    Sec. 3.3; "hand tuned", Sec. 3.4), with the source of each value.

    "2015 cfg" is the Birmingham grasp configuration of early 2015 in the authors' public
    repository pacman-project/pacman-demo (``DR51/resources/Bham/Grasp.xml``, commit 79787de);
    "Golem" is RobotsLab/Golem (``packages/Plugin/Data/ContactModel/resources/GolemDataContactModel.xml``,
    a 2018-2020 snapshot, so later than the 2015 experiments).
    """

    finger_delta: float = 0.01  # m, cut-off delta_i of Eq. (11) for phalanges (2015 cfg and Golem)
    finger_lambda: float = 50.0  # 1/m^2, decay lambda of Eq. (11) for phalanges (2015 cfg and Golem)
    palm_delta: float = 0.05  # m, for the palm ("base_contact", 2015 cfg)
    palm_lambda: float = 20.0  # 1/m^2, for the palm (2015 cfg)
    min_features: int = 50  # K_Mi below which M_i is not instantiated (Sec. 3.3; "feature_min_num", 2015 cfg)
    finger_max_kernels: int = 2000  # kernels kept per phalanx model (2015 cfg: 2000)
    palm_max_kernels: int = 10000  # kernels kept for the palm model (2015 cfg: subsample 10000)
    finger_sigma_p: float = 0.005  # m, sigma_p of Eq. (13) (2015 cfg: kernel pose std 0.005)
    finger_kappa: float = 200.0  # sigma_q of Eq. (13), a concentration (2015 cfg: 200; ~8 deg)
    palm_sigma_p: float = 0.02  # m (2015 cfg: 0.02)
    palm_kappa: float = 20.0  # (2015 cfg: 20)
    # our choice: about a third of the 29 1/m of a 3.5 cm-radius cylinder, so curvature prefers
    # similar surfaces but still lets a grasp move to a cylinder of another radius or a flat face
    sigma_r: float = 10.0  # 1/m, sigma_r of Eq. (13)
    finger_normal_slope: float = math.pi / 2  # rad: features whose normal points away from the link are dropped (Golem Model.cpp, 2015 cfg)
    palm_normal_slope: float = math.pi  # rad: no such test for the palm (2015 cfg)
    # configuration model, Eqs (14)-(16)
    sigma_hc: float = 0.015708  # rad, sigma_hc of Eq. (16) (2015 cfg and Golem: hand-joint std 0.015708)
    beta: float = 1.0  # gamma in [-beta, beta] (our choice: from h_c^t to as far beyond h_c^g)
    alpha: float = 2.0  # 1/rad^2 (our choice: weight exp(-0.5) at 0.5 rad from h_c^g)
    # our choice: 101 values keep the spacing of the kernels along the gamma line below sigma_hc
    # for approach-to-grasp differences up to 0.8 rad, so C has no gaps between kernels
    K_C: int = 101
    open_by: float = 0.2  # rad: without approach configurations, h_c^t = h_c^g opened by this (our choice)
    pregrasp_offset: float = 0.10  # m: without an approach, the pre-grasp backs off along -x, the palm normal (our choice)

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and (v > 0 or (f.name == "alpha" and v == 0))):
                raise ValueError(f"LearningSettings.{f.name} = {v!r}: must be a positive number")
        if self.K_C < 2:
            raise ValueError(f"LearningSettings.K_C = {self.K_C}: need at least 2 values of gamma")

    def replace(self, **kw) -> "LearningSettings":
        import dataclasses

        names = {f.name for f in fields(self)}
        bad = set(kw) - names
        if bad:
            raise ValueError(f"learn_grasp: unknown settings {sorted(bad)} (known: {sorted(names)})")
        return dataclasses.replace(self, **kw)


# ----------------------------------------------------------------------------- Eqs (10)-(13)
@dataclass
class ContactModel:
    """``M_i(u, r)`` of Eq. (13) for link ``link``: kernels at ``u_ij = v_j^-1 o s_i`` (Eq. 12),
    the relative pose of the link to feature j's frame, and ``r_j``, weighted by Eq. (11).
    ``n_features`` is K_Mi; ``delta`` and ``lam`` the Eq. (11) constants used."""

    link: str
    kde: ProductKDE
    n_features: int
    delta: float
    lam: float

    def log_pdf(self, u_p, u_q, r) -> np.ndarray:
        return self.kde.log_pdf(p=u_p, q=u_q, r=r)

    def log_marginal_r(self, r) -> np.ndarray:
        """``log M_i(r)`` (Eq. 6)."""
        return self.kde.log_marginal_r(r)

    def sample_conditional(self, r, n, rng):
        """``u ~ M_i(u | r)`` (Eq. 7)."""
        return self.kde.sample_conditional(r, n, rng)


def learn_contact_model(link: str, hand: HandKinematics, S: np.ndarray, features: SurfaceFeatures,
                        settings: LearningSettings, rng: np.random.Generator) -> ContactModel | None:
    """Eqs (11)-(13) for one link at world pose ``S`` (4x4); None if fewer than
    ``min_features`` features lie within ``delta_i`` (the model is not instantiated, Sec. 3.3)."""
    palm = link == hand.palm
    delta = settings.palm_delta if palm else settings.finger_delta
    lam = settings.palm_lambda if palm else settings.finger_lambda
    slope = settings.palm_normal_slope if palm else settings.finger_normal_slope
    Sinv = rigid_inverse(S)
    x = features.p @ Sinv[:3, :3].T + Sinv[:3, 3]
    sd, a = hand.signed_distance(link, x)
    dist = np.abs(sd)  # ||p_j - a_ij||
    near = dist < delta
    if slope < math.pi:  # the surface must face the link: angle(normal, p_j -> a_ij) <= slope
        n_link = features.normals @ Sinv[:3, :3].T
        to_link = (a - x) * np.sign(sd)[:, None]
        cosang = np.einsum("ij,ij->i", n_link, to_link) / np.maximum(np.linalg.norm(to_link, axis=1), 1e-12)
        near &= (cosang >= math.cos(slope)) | (dist < 1e-9)
    j = np.flatnonzero(near)
    if len(j) < settings.min_features:
        return None
    cap = settings.palm_max_kernels if palm else settings.finger_max_kernels
    if len(j) > cap:
        j = np.sort(rng.choice(j, size=cap, replace=False))
    w = np.exp(-lam * dist[j] ** 2)  # Eq. (11)
    V = np.zeros((len(j), 4, 4))
    V[:, :3, :3] = features.R[j]
    V[:, :3, 3] = features.p[j]
    V[:, 3, 3] = 1.0
    U = rigid_inverse(V) @ S  # Eq. (12)
    kde = ProductKDE(p=U[:, :3, 3], q=matrix_to_quat(U[:, :3, :3]), r=features.r[j], w=w,
                     sigma_p=settings.palm_sigma_p if palm else settings.finger_sigma_p,
                     kappa=settings.palm_kappa if palm else settings.finger_kappa, sigma_r=settings.sigma_r)
    kde.precompute_marginal_r()  # M_i(r) for Algorithm 1, tabulated once at learning time
    return ContactModel(link=link, kde=kde, n_features=int(near.sum()), delta=delta, lam=lam)


# ----------------------------------------------------------------------------- Eqs (14)-(16)
@dataclass
class HandConfigModel:
    """``C(h_c) = sum_gamma w(h_c(gamma)) N_D(h_c | h_c(gamma), sigma_hc)`` (Eq. 16) over the
    K_C configurations ``h_c(gamma) = (1 - gamma) h_c^g + gamma h_c^t``, ``gamma in [-beta, beta]``
    (Eqs 14-15), ``w = exp(-alpha ||h_c(gamma) - h_c^g||^2)`` (normalised)."""

    h_g: np.ndarray
    h_t: np.ndarray
    alpha: float
    beta: float
    K_C: int
    sigma: float
    gammas: np.ndarray = field(init=False)
    centres: np.ndarray = field(init=False)
    log_w: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.h_g = np.asarray(self.h_g, float)
        self.h_t = np.asarray(self.h_t, float)
        self.gammas = np.linspace(-self.beta, self.beta, int(self.K_C))
        self.centres = (1 - self.gammas)[:, None] * self.h_g + self.gammas[:, None] * self.h_t  # Eq. (14)
        lw = -self.alpha * ((self.centres - self.h_g) ** 2).sum(axis=1)
        self.log_w = lw - np.log(np.exp(lw - lw.max()).sum()) - lw.max()
        self._c2 = (self.centres ** 2).sum(axis=1)

    @property
    def D(self) -> int:
        return len(self.h_g)

    def log_pdf(self, hc, window: int | None = 8) -> np.ndarray:
        """``log C(h_c)`` (Eq. 16) for rows of ``hc`` (M, D).

        With ``e = h_c - h_c^g`` and ``d = h_c^t - h_c^g``, ``||h_c - h_c(gamma_k)||^2 =
        ||e||^2 - 2 gamma_k e.d + gamma_k^2 ||d||^2``: two dot products per row instead of K_C
        D-vectors (the Omega(d_h K_C) of Sec. 3.4 becomes O(d_h + K_C)); with ``window``, only the
        ``2 window + 1`` kernels nearest the row's projection on the line are summed (the rest
        are below exp(-window^2 spacing^2 / 2 sigma^2) of the nearest; None sums all)."""
        hc = np.atleast_2d(np.asarray(hc, float))
        e = hc - self.h_g
        d = self.h_t - self.h_g
        dd = float(d @ d)
        ee = np.einsum("ij,ij->i", e, e)
        ed = e @ d
        g = self.gammas
        if window is not None and len(g) > 2 * window + 1 and dd > 0:
            step = g[1] - g[0]
            k0 = np.clip(np.rint((ed / dd - g[0]) / step).astype(int) - window, 0, len(g) - 2 * window - 1)
            idx = k0[:, None] + np.arange(2 * window + 1)[None]
            gk, lw = g[idx], self.log_w[idx]
        else:
            gk, lw = g[None], self.log_w[None]
        d2 = np.maximum(ee[:, None] - 2 * gk * ed[:, None] + gk ** 2 * dd, 0.0)
        L = lw - 0.5 * d2 / self.sigma ** 2
        m = L.max(axis=1)
        return m + np.log(np.exp(L - m[:, None]).sum(axis=1)) - self.D * (np.log(self.sigma) + 0.5 * LOG_2PI)

    def sample(self, n: int, rng: np.random.Generator) -> np.ndarray:
        k = rng.choice(len(self.gammas), size=int(n), p=np.exp(self.log_w))
        return self.centres[k] + rng.normal(scale=self.sigma, size=(int(n), self.D))


# ----------------------------------------------------------------------------- a grasp type
@dataclass
class GraspModel:
    """One grasp type g: contact models ``M^g`` (link -> :class:`ContactModel`, N_M^g of them),
    the configuration model ``C^g``, the demonstrated wrist pose and configuration, the pre-grasp
    wrist pose relative to the grasp wrist pose (``T_pre = wrist @ pregrasp_rel``, Sec. 4.2 and
    Fig. 8), and the recorded approach ``[(wrist_T, q), ...]`` (Sec. 5.1)."""

    name: str
    contacts: dict
    config: HandConfigModel
    wrist: np.ndarray
    q: np.ndarray
    pregrasp_rel: np.ndarray
    approach: list = field(default_factory=list)
    settings: LearningSettings = field(default_factory=LearningSettings)

    @property
    def n_q(self) -> int:
        """N_Q^g = N_M^g, the number of contact (hence query) densities."""
        return len(self.contacts)

    @property
    def links(self) -> list[str]:
        return list(self.contacts)


def _check_pose(T, name: str) -> np.ndarray:
    T = np.asarray(T, float)
    if T.shape != (4, 4) or not np.isfinite(T).all():
        raise ValueError(f"{name}: must be a finite 4x4 pose, got shape {T.shape}")
    R = T[:3, :3]
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-6 or np.linalg.det(R) < 0 or np.abs(T[3] - [0, 0, 0, 1]).max() > 1e-9:
        raise ValueError(f"{name}: is not a rigid transform (rotation not orthonormal or bottom row not 0 0 0 1)")
    return T


def learn_grasp(name: str, hand: HandKinematics, wrist_T, q_hand, features: SurfaceFeatures,
                approach=None, rng: np.random.Generator | None = None, **settings) -> GraspModel:
    """Learn grasp type ``name`` from one demonstration (Secs 3.3-3.4, 5.1).

    ``wrist_T`` (4x4): the demonstrated wrist pose; ``q_hand`` (D,): the final configuration
    ``h_c^g``; ``features``: the training cloud's :class:`~.features.SurfaceFeatures` (world frame);
    ``approach``: the recorded approach ``[(wrist_T, q), ...]`` from the pre-grasp (first) to
    just before the grasp (last). The last approach configuration is ``h_c^t`` of Eq. (14) and the
    first approach pose the pre-grasp (our reading of Sec. 5.1: the paper does not say which
    configuration plays ``h_c^t``). ``settings``: :class:`LearningSettings` fields to override.
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"name = {name!r}: a grasp type needs a non-empty name")
    st = LearningSettings().replace(**settings)
    W = _check_pose(wrist_T, "wrist_T")
    q = hand.check_q(q_hand, "q_hand")
    if q.ndim != 1:
        raise ValueError(f"q_hand: must be one configuration (D,), got shape {q.shape}")
    if not isinstance(features, SurfaceFeatures) or len(features) == 0:
        raise ValueError("features: need a non-empty SurfaceFeatures of the training cloud")
    approach = [] if approach is None else list(approach)
    for k, item in enumerate(approach):
        try:
            Tk, qk = item
        except (TypeError, ValueError):
            raise ValueError(f"approach[{k}]: must be a (wrist_T, q) pair") from None
        _check_pose(Tk, f"approach[{k}] wrist_T")
        hand.check_q(qk, f"approach[{k}] q")
    if rng is None:
        from pacman_lab.core.seeds import rng as seeded

        rng = seeded(0, "learn_grasp", name)
    S = hand.fk(W, q)[0]
    contacts = {}
    for i, link in enumerate(hand.links):
        cm = learn_contact_model(link, hand, S[i], features, st, rng)
        if cm is not None:
            contacts[link] = cm
    if not contacts:
        raise ValueError(f"learn_grasp({name!r}): no hand link has {st.min_features} features within its "
                         f"cut-off (fingers {st.finger_delta} m, palm {st.palm_delta} m); the hand does not touch the cloud")
    if approach:
        h_t = np.asarray(approach[-1][1], float)
        pre = np.asarray(approach[0][0], float)
    else:
        flex = np.array([not n.endswith("abd_joint") for n in hand.joint_names])
        h_t = hand.project(q - st.open_by * flex)
        pre = W.copy()
        pre[:3, 3] -= st.pregrasp_offset * W[:3, 0]
    config = HandConfigModel(h_g=q.copy(), h_t=h_t, alpha=st.alpha, beta=st.beta, K_C=st.K_C, sigma=st.sigma_hc)
    return GraspModel(name=name, contacts=contacts, config=config, wrist=W.copy(), q=q.copy(),
                      pregrasp_rel=rigid_inverse(W) @ pre, approach=approach, settings=st)


# ----------------------------------------------------------------------------- demonstrations
def close_fingers(hand: HandKinematics, wrist, q_open, cloud, fingers=None, contact: float = 0.003,
                  steps: int = 120) -> np.ndarray:
    """A kinesthetic-demonstration stand-in: close each finger of ``fingers`` (default all) from
    ``q_open``, proximal and middle joints together towards their upper limits (distal coupled),
    and stop it at the first step where a cloud point comes within ``contact`` (m) of one of
    its links. Returns the configuration (D,)."""
    from scipy.spatial import cKDTree

    W = _check_pose(wrist, "wrist")
    q = hand.project(hand.check_q(q_open, "q_open")).copy()
    P = np.asarray(cloud, float)
    tree = cKDTree(P)
    names = hand.joint_names
    fingers = fingers or sorted({n[len(hand.prefix):].split("_")[0] for n in names})
    t = np.linspace(0.0, 1.0, steps)
    for f in fingers:
        jp = names.index(f"{hand.prefix}{f}_prox_joint")
        jm = names.index(f"{hand.prefix}{f}_mid_joint")
        Q = np.repeat(q[None], steps, axis=0)
        Q[:, jp] = q[jp] + t * (hand.upper[jp] - q[jp])
        Q[:, jm] = q[jm] + t * (hand.upper[jm] - q[jm])
        Q = hand.project(Q)
        links = [f"{hand.prefix}{f}_{s}_link" for s in ("proximal", "middle", "distal")]
        S = hand.fk(W, Q, links=links)
        gap = np.full(steps, np.inf)
        for li, link in enumerate(links):
            Sinv = rigid_inverse(S[:, li])
            for s in hand.shapes[link]:
                cen, rad = s.bounding_radius()
                cw = np.einsum("nij,j->ni", S[:, li, :3, :3], cen) + S[:, li, :3, 3]
                for k, idx in enumerate(tree.query_ball_point(cw, rad + contact)):
                    if idx:
                        x = P[idx] @ Sinv[k, :3, :3].T + Sinv[k, :3, 3]
                        gap[k] = min(gap[k], float(s.signed_distance(x)[0].min()))
        hit = np.flatnonzero(gap <= contact)
        q = Q[hit[0] if len(hit) else -1]
    return q
