"""Execution of the planned path (annex A.5, Sec. V) in SAPIEN.

The two-finger hand has compliant joint drives (stiffness K_q of eq. 5, PD drives of PhysX);
the disk is its own planar articulation (prismatic x, prismatic y, revolute theta, no drives),
so the system has the 7 degrees of freedom of Sec. VI.  Two runs of the same reference path:

* open loop: the drive targets are the planned references q_r(t);
* force/position control (Sec. V-A, after the decoupling of [17, 21]): the targets are
  q_r(t) + dq(t), where dq moves the two fingertips along the grasp line (the direction of the
  controllable internal force, which does not move the disk to first order) by s(t)/2 each,
  s = k_p e + k_i int e dt with e = f_d - f_int, f_int the measured mean normal force.

Contact forces are measured from PhysX contact impulses between fingertips and disk.  PhysX
contacts are rigid, so the contact compliance K_c of eq. 4 is not in the simulation: the
open-loop forces are those of the model with K_c -> infinity (reported beside them).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pacman_lab.core.interface import ParamGroup, param

from .system import HandProblem

HAND_URDF = "planar_two_finger.urdf"
DISK_URDF = "planar_two_finger_disk.urdf"
TIP_LINKS = ("f1_tip", "f2_tip")
DISK_LINK = "disk"


def _inertia_box(m, a, b, c):
    return m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12


def hand_urdf(P: HandProblem, link_mass: float = 0.02, tip_mass: float = 0.005) -> str:
    """URDF of the planar hand: palm fixed to the world, two fingers of two revolute z-joints.

    A joint's zero points its link along +y (the system's q = 0); link frames have the link
    along their local +x (the first joint is yawed by +90 deg)."""
    h = 2 * P.link_radius
    parts = ['<?xml version="1.0"?>', '<robot name="planar_two_finger">',
             '  <link name="palm"><inertial><mass value="0.2"/><origin xyz="0 0 0"/>'
             '<inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>'
             f'<collision><origin xyz="0 -0.02 0"/><geometry><box size="{2 * P.base_half_width + 0.02} 0.02 {h}"/>'
             '</geometry></collision></link>']
    for i, x in enumerate((-P.base_half_width, P.base_half_width)):
        f = f"f{i + 1}"
        for k, (L, parent, origin, rpy) in enumerate((
                (P.l1, "palm", f"{x} 0 0", "0 0 1.5707963267948966"),
                (P.l2, f"{f}_l1", f"{P.l1} 0 0", "0 0 0"))):
            name = f"{f}_l{k + 1}"
            body = L - (P.tip_radius if k == 1 else 0.0)
            ixx, iyy, izz = _inertia_box(link_mass, body, h, h)
            parts.append(
                f'  <link name="{name}"><inertial><mass value="{link_mass}"/><origin xyz="{body / 2} 0 0"/>'
                f'<inertia ixx="{ixx:.3e}" iyy="{iyy:.3e}" izz="{izz:.3e}" ixy="0" ixz="0" iyz="0"/></inertial>'
                f'<collision><origin xyz="{body / 2} 0 0"/><geometry><box size="{body} {h} {h}"/></geometry>'
                '</collision></link>')
            parts.append(
                f'  <joint name="{f}_j{k + 1}" type="revolute"><parent link="{parent}"/><child link="{name}"/>'
                f'<origin xyz="{origin}" rpy="{rpy}"/><axis xyz="0 0 1"/>'
                f'<limit lower="{P.q_lo[2 * i + k]}" upper="{P.q_hi[2 * i + k]}" effort="10" velocity="10"/></joint>')
        r = P.tip_radius
        it = 0.4 * tip_mass * r * r
        parts.append(
            f'  <link name="{f}_tip"><inertial><mass value="{tip_mass}"/><origin xyz="0 0 0"/>'
            f'<inertia ixx="{it:.3e}" iyy="{it:.3e}" izz="{it:.3e}" ixy="0" ixz="0" iyz="0"/></inertial>'
            f'<collision><geometry><sphere radius="{r}"/></geometry></collision></link>')
        parts.append(
            f'  <joint name="{f}_tipfix" type="fixed"><parent link="{f}_l2"/><child link="{f}_tip"/>'
            f'<origin xyz="{P.l2} 0 0"/></joint>')
    parts.append("</robot>")
    return "\n".join(parts) + "\n"


def disk_urdf(P: HandProblem, mass: float = 0.05, height: float = 0.02) -> str:
    """URDF of the disk as a planar articulation u = (x, y, theta) (prismatic, prismatic, revolute)."""
    R = P.disk_radius
    izz = 0.5 * mass * R * R
    ixx = mass * (3 * R * R + height * height) / 12
    tiny = '<inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial>'
    return "\n".join([
        '<?xml version="1.0"?>', '<robot name="planar_disk">',
        '  <link name="world_anchor"/>',
        f'  <link name="disk_x">{tiny}</link>', f'  <link name="disk_y">{tiny}</link>',
        f'  <link name="{DISK_LINK}"><inertial><mass value="{mass}"/>'
        f'<inertia ixx="{ixx:.3e}" iyy="{ixx:.3e}" izz="{izz:.3e}" ixy="0" ixz="0" iyz="0"/></inertial>'
        f'<collision><geometry><cylinder radius="{R}" length="{height}"/></geometry></collision></link>',
        '  <joint name="u_x" type="prismatic"><parent link="world_anchor"/><child link="disk_x"/>'
        '<axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="100" velocity="10"/></joint>',
        '  <joint name="u_y" type="prismatic"><parent link="disk_x"/><child link="disk_y"/>'
        '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="100" velocity="10"/></joint>',
        f'  <joint name="u_z_theta" type="continuous"><parent link="disk_y"/><child link="{DISK_LINK}"/>'
        '<axis xyz="0 0 1"/></joint>',
        "</robot>", ""])


def write_urdfs(P: HandProblem, directory: Path | None = None) -> tuple[Path, Path]:
    """Write both URDFs to assets/urdf/ (or ``directory``); rewritten only when changed."""
    if directory is None:
        from pacman_lab.core.paths import ASSETS
        directory = Path(ASSETS) / "urdf"
    directory.mkdir(parents=True, exist_ok=True)
    out = []
    for name, text in ((HAND_URDF, hand_urdf(P)), (DISK_URDF, disk_urdf(P))):
        p = directory / name
        if not p.exists() or p.read_text() != text:
            p.write_text(text)
        out.append(p)
    return out[0], out[1]


@dataclass(frozen=True)
class ExecConfig(ParamGroup):
    """Simulation and controller settings of Sec. V (SI units)."""
    dt: float = param(1.0 / 500.0, lo=0.0, lo_open=True, doc='s, PhysX step')
    joint_speed: float = param(1.0, lo=0.0, lo_open=True, doc='rad/s, speed along the reference path (arc length in q_r)')
    hold: float = param(0.4, lo=0.0, doc='s, settling before and after the motion')
    drive_damping: float = param(0.02, lo=0.0, doc='N m s/rad, PD damping of the compliant joint drives')
    f_set: float = param(0.8, lo=0.0, doc='N, internal force set level of the controller (within epsilon)')
    k_p: float = param(0.004, lo=0.0, doc='m/N, proportional gain on the internal force error')
    k_i: float = param(0.15, lo=0.0, doc='m/(N s), integral gain')
    s_max: float = param(0.03, lo=0.0, lo_open=True, doc='m, bound of the squeeze offset (anti-windup)')
    friction: float = param(2.0, lo=0.0, doc='fingertip-disk friction (rubber tips; 1.0 lets the disk slip out)')
    disk_damping: float = param(0.002, lo=0.0, doc='N s/m, viscous damping of the disk joints (air, table)')


def _tip_jacobian(P: HandProblem, q, i):
    a1 = np.pi / 2 + q[2 * i]
    a2 = a1 + q[2 * i + 1]
    return np.array([[-P.l1 * np.sin(a1) - P.l2 * np.sin(a2), -P.l2 * np.sin(a2)],
                     [P.l1 * np.cos(a1) + P.l2 * np.cos(a2), P.l2 * np.cos(a2)]])


def run_execution(P: HandProblem, path_qr: np.ndarray, path_q: np.ndarray, path_u: np.ndarray,
                  cfg: ExecConfig, controlled: bool, seed: int = 0, debug: bool = False) -> dict:
    """Run the reference path in SAPIEN; returns time series (forces, disk pose, joints)."""
    from pacman_lab.sim.contacts import contacts_between
    from pacman_lab.sim.scene import load_urdf, make_scene

    hand_p, disk_p = write_urdfs(P)
    scene = make_scene(dt=cfg.dt, gravity=(0.0, 0.0, -9.81), ground_z=None, seed=seed,
                       static_friction=cfg.friction, dynamic_friction=cfg.friction)
    import sapien
    ob = scene.create_actor_builder()
    ob.add_sphere_collision(radius=P.obstacle_radius)
    ob.set_physx_body_type("static")
    ob.set_initial_pose(sapien.Pose([P.obstacle_center[0], P.obstacle_center[1], 0.0]))
    ob.build(name="obstacle")
    hand = load_urdf(scene, hand_p, fix_root_link=True)
    disk = load_urdf(scene, disk_p, fix_root_link=True)
    hj = hand.get_active_joints()
    names = [j.get_name() for j in hj]
    order = [names.index(n) for n in ("f1_j1", "f1_j2", "f2_j1", "f2_j2")]
    for j in hj:
        j.set_drive_property(stiffness=P.k_q, damping=cfg.drive_damping)
    dj = disk.get_active_joints()
    dnames = [j.get_name() for j in dj]
    dorder = [dnames.index(n) for n in ("u_x", "u_y", "u_z_theta")]
    for j in dj:
        j.set_drive_property(stiffness=0.0, damping=cfg.disk_damping)

    def set_target(q):
        for m, idx in enumerate(order):
            hj[idx].set_drive_target(float(q[m]))

    q0 = np.zeros(len(hj))
    q0[order] = path_q[0]
    hand.set_qpos(q0)
    u0 = np.zeros(len(dj))
    u0[dorder] = path_u[0]
    disk.set_qpos(u0)
    # reference timing: constant speed along the path
    seg = np.linalg.norm(np.diff(path_qr, axis=0), axis=1)
    s_ref = np.concatenate([[0.0], np.cumsum(seg)])
    T_move = max(s_ref[-1] / cfg.joint_speed, cfg.dt)
    n_steps = int(round((2 * cfg.hold + T_move) / cfg.dt))
    rec = {k: [] for k in ("t", "f_n1", "f_n2", "u", "q", "q_target", "s")}
    s_int = 0.0
    f_meas = 0.0
    n_obst = 0
    for k in range(n_steps):
        t = k * cfg.dt
        sp = np.clip((t - cfg.hold) * cfg.joint_speed, 0.0, s_ref[-1])
        qr = np.array([np.interp(sp, s_ref, path_qr[:, m]) for m in range(4)])
        qpos = hand.get_qpos()[order]
        target = qr.copy()
        s = 0.0
        if controlled:
            e = cfg.f_set - f_meas
            # anti-windup: the squeeze offset stays within s_max
            s_int = float(np.clip(s_int + cfg.k_i * e * cfg.dt, -cfg.s_max, cfg.s_max))
            s = float(np.clip(cfg.k_p * e + s_int, -cfg.s_max, cfg.s_max))
            tips = P.tips(qpos)
            d = tips[1] - tips[0]
            d = d / max(np.linalg.norm(d), 1e-9)      # grasp line, finger 1 -> finger 2
            for i, sign in ((0, 1.0), (1, -1.0)):
                dp = sign * 0.5 * s * d                # squeeze: both tips towards each other
                target[2 * i:2 * i + 2] += np.linalg.lstsq(_tip_jacobian(P, qpos, i), dp, rcond=None)[0]
        set_target(target)
        scene.step()
        pts = contacts_between(scene, TIP_LINKS, DISK_LINK)
        if k % 10 == 0 and contacts_between(scene, "obstacle", None):
            n_obst += 1
        if debug:
            other = contacts_between(scene, lambda n: n not in TIP_LINKS, DISK_LINK)
            if other:
                rec.setdefault("other", []).append((t, sorted({p.a for p in other})))
        fn = [0.0, 0.0]
        upos = disk.get_qpos()[dorder]
        for p in pts:
            i = TIP_LINKS.index(p.a)
            # normal force the tip exerts on the disk (force on tip is p.force, on disk -p.force)
            centre = np.array([upos[0], upos[1], 0.0])
            inward = centre - p.position
            inward[2] = 0.0
            inward /= max(np.linalg.norm(inward), 1e-12)
            fn[i] += float(np.dot(-p.force, inward))
        f_meas = 0.5 * (fn[0] + fn[1])
        rec["t"].append(t)
        rec["f_n1"].append(fn[0])
        rec["f_n2"].append(fn[1])
        rec["u"].append(upos.tolist())
        rec["q"].append(qpos.tolist())
        rec["q_target"].append(target.tolist())
        rec["s"].append(s)
    other = rec.pop("other", [])
    out = {k: np.asarray(v) for k, v in rec.items()}
    out["other_contacts"] = other
    out["controlled"] = controlled
    out["obstacle_contacts"] = n_obst     # sampled every 10 steps
    out["T_move"] = T_move
    out["s_ref"] = s_ref
    return out
