"""One A.4 trial: the scene, the initial belief and the three strategies (Sec. 3.3-3.4, 4.5, 5).

Per trial (Sec. 5): the same jug, moved by a random rigid transform inside the dexterous
workspace (the ground truth), is observed through 1, 3 or 7 of the 7 model views; the model is
fitted to that partial cloud repeatedly (:func:`.belief.fit_belief`) and the fits form the
initial belief. ELEMENTARY, MYCROFT and IR3NE then each run from that same belief, in a fresh
SAPIEN scene (:class:`pacman_lab.sim.dexterous.DexterousSim`, the LWR + hand with compliant
joint drives; the object is a free body on the table).

One iteration of a strategy (the loop of Sec. 3.3): plan (:mod:`.prm`) from the current
configuration to the pre-grasp of the target grasp mapped by the estimate p^1; execute the
approach as guarded motions; an object contact on a hand link before the pre-grasp is an
*unexpected observation*: stop (the compliant drives hold the contact), update the belief with
the contact and no-contact evidence of the motion (:mod:`.observation`), resample, re-plan
from the current configuration. A contact with the table is not evidence about the object
(Sec. 4.5): withdraw to the previous waypoint and re-plan without an update. After the
pre-grasp, the grasping trajectory moves the palm to the grasp (guarded: a contact while the
palm is still more than ``cage_margin`` from the grasp is unexpected too) and closes the fingers.
At the closed hand the observation is compared with the one expected under p^1 (Sec. 3.3: plans
assume the most likely observation): fewer than two touching fingers (thumb included, Sec. 3.2:
"an insufficient number of contacts to create a force closure") or a touching link more than
``cage_margin`` from the estimated surface (a contact where the estimate has no object) is an
unexpected observation as well. The loop ends when the grasp closes with
enough contacts, or after ``max_iterations``. Success (Sec. 3.4): the grasp was reached and
the fingertips of the grasp placed by the final estimate lie within ``success_lin`` (mean) of
where the object's actual pose (when the hand closed) puts them. The linear and rotational
errors of the estimate p^1 are measured against the object's pose at the time of the latest
evidence (the ground truth, unless a contact nudged the object).

ELEMENTARY runs one iteration and has no recovery: an unexpected contact ends it as a failure.
"""
from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from functools import lru_cache

import numpy as np

from .belief import Belief, BeliefError, fit_belief, pose_errors
from .collision import CloudCollider
from .costs import CostParams
from .observation import Evidence, ObjectModel, evidence_loglik
from .prm import InfoTerm, Planner, PlanningError, PRMParams

__all__ = ["TrialConfig", "TargetGrasp", "STRATEGIES", "model_views", "run_trial", "trial_fn", "sample_placement"]

STRATEGIES = ("ELEMENTARY", "MYCROFT", "IR3NE")
FINGERS = ("thumb", "index", "middle", "ring", "little")


@dataclass(frozen=True)
class TrialConfig:
    """Everything a trial needs besides its seed and view count (JSON-friendly)."""

    n_fits: int = 40
    n_particles: int = 60
    k: int = 5
    lam: float = 100.0
    d_max: float = 0.10
    sigma_contact: float = 0.01
    fit_subsample: int = 300
    fit_iters: int = 40
    max_iterations: int = 8
    success_lin: float = 0.01
    joint_speed: float = 0.8
    stop_force: float = 1.0
    grasp_steps: int = 8  # guarded segments of the pre-grasp -> grasp motion
    cage_margin: float = 0.015  # m: a contact farther than this from the grasp / the estimated surface is unexpected (ours)
    place_x: tuple = (-0.06, 0.06)
    place_y: tuple = (-0.10, 0.10)
    place_yaw: tuple = (-0.5, 0.5)
    yaw0: float = 0.0
    resample_pos: float = 0.001
    resample_ang: float = 0.005
    prm: dict = field(default_factory=lambda: asdict(PRMParams()))
    cost: dict = field(default_factory=lambda: asdict(CostParams()))
    grasp: dict | None = None  # TargetGrasp.to_dict()
    record: bool = False  # keep the executed configurations (Fig. 4 animation)


@dataclass
class TargetGrasp:
    """The target grasp in the object (model cloud) frame: palm poses of the grasp and the
    pre-grasp and the 15 actuated hand angles of each (finger-major: abd, prox, mid)."""

    palm: np.ndarray
    hand: np.ndarray
    pre_palm: np.ndarray
    pre_hand: np.ndarray
    source: str = ""

    def to_dict(self) -> dict:
        return {k: (np.asarray(v).tolist() if not isinstance(v, str) else v) for k, v in asdict(self).items()}

    @classmethod
    def from_dict(cls, d: dict) -> "TargetGrasp":
        return cls(np.asarray(d["palm"], float), np.asarray(d["hand"], float), np.asarray(d["pre_palm"], float),
                   np.asarray(d["pre_hand"], float), d.get("source", ""))


# ----------------------------------------------------------------------------- scene pieces
def _obj():
    import warnings

    from pacman_lab.objects import StandInWarning, load_object

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StandInWarning)
        return load_object("jug")


@lru_cache(maxsize=4)
def model_views(seed: int):
    """The 7 depth views of the jug (object frame) and the model cloud stitched from them.

    Cameras as in chapter A.3 (``oneshot_grasping.views``: 7 views over 200 deg, 0.55 m,
    40 deg elevation, 1 mm depth noise, 3 mm voxels). Returns (camera poses, [(points,
    normals)] per view, ObjectModel)."""
    from pacman_lab.geometry.pointclouds import depth_view, voxel_downsample
    from pacman_lab.oneshot_grasping.views import ViewSettings, camera_poses

    from pacman_lab.core.seeds import rng as make_rng

    obj = _obj()
    vs = ViewSettings()
    r = make_rng(seed, "model_views")
    cams = camera_poses(7, obj.mesh.bounds.mean(axis=0), vs)
    views = []
    for T in cams:
        v = depth_view(obj.mesh, T, vs.width, vs.height, vs.fov_y_deg, noise_std=vs.noise_std, rng=r)
        views.append(voxel_downsample(v.points_world, vs.voxel, v.normals_world))
    P, N = voxel_downsample(np.concatenate([v[0] for v in views]), vs.voxel, np.concatenate([v[1] for v in views]))
    # a voxel seen from both sides of a thin wall averages its normals towards zero: such points
    # have no usable normal, so the model drops them
    n_raw = np.linalg.norm(_mean_normals(np.concatenate([v[0] for v in views]), np.concatenate([v[1] for v in views]),
                                         vs.voxel), axis=1)
    keep = n_raw > 0.5
    return cams, views, ObjectModel(P[keep], N[keep])


def _mean_normals(P, N, voxel):
    """Length of the mean normal per occupied voxel (the order of ``voxel_downsample``)."""
    keys = np.floor(P / voxel).astype(np.int64)
    _, inv = np.unique(keys, axis=0, return_inverse=True)
    inv = inv.ravel()
    out = np.zeros((inv.max() + 1, 3))
    np.add.at(out, inv, N)
    cnt = np.bincount(inv)
    return out / cnt[:, None]


def observe(T_true: np.ndarray, view_ids, rng: np.random.Generator):
    """The partial cloud of the jug at ``T_true`` seen from the chosen model cameras moved with
    it (Sec. 5: "applying a rigid body transformation to the single-view point cloud"), taken
    afresh (new depth noise) so it is not the model's own points."""
    from pacman_lab.geometry.pointclouds import depth_view, voxel_downsample
    from pacman_lab.oneshot_grasping.views import ViewSettings

    cams, _, _ = model_views(0)
    vs = ViewSettings()
    mesh = _obj().mesh.copy()
    mesh.apply_transform(T_true)
    P = []
    for i in view_ids:
        v = depth_view(mesh, T_true @ cams[i], vs.width, vs.height, vs.fov_y_deg, noise_std=vs.noise_std, rng=rng)
        P.append(v.points_world)
    P = np.concatenate(P) if P else np.zeros((0, 3))
    if len(P) == 0:
        raise ValueError(f"observe: views {list(view_ids)} see no point of the object")
    return voxel_downsample(P, vs.voxel)


def coverage_of(view_ids, seed: int = 0, radius: float = 0.005) -> float:
    """Share of the model cloud within ``radius`` of the chosen views' points (Sec. 5: "how
    much the combination of the single views covered the model surface"); 7 views give 1."""
    from scipy.spatial import cKDTree

    _, views, model = model_views(seed)
    P = np.concatenate([views[i][0] for i in view_ids])
    d, _ = cKDTree(P).query(model.points, distance_upper_bound=radius)
    return float(np.mean(np.isfinite(d)))


def sample_placement(cfg: TrialConfig, rng: np.random.Generator) -> np.ndarray:
    """A rigid transform of the jug on the table within the dexterous workspace (ours: a box
    of positions in front of the arm and a yaw range, the jug upright)."""
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", cfg.yaw0 + rng.uniform(*cfg.place_yaw)).as_matrix()
    T[:3, 3] = [rng.uniform(*cfg.place_x), rng.uniform(*cfg.place_y), 0.0]
    return T


# ----------------------------------------------------------------------------- execution
def _home(robot, grasp_world_pre: np.ndarray):
    """A start configuration 25 cm behind and 15 cm above the pre-grasp, same orientation."""
    T = grasp_world_pre.copy()
    T[:3, 3] = [T[0, 3] - 0.25, T[1, 3], T[2, 3] + 0.15]
    x0 = np.zeros(robot.n)
    x0[1], x0[3], x0[5] = 0.3, 1.2, -0.9
    x, ok, _, _ = robot.ik_palm(T, x0, restarts=8)
    return x


class _Runner:
    """One strategy in one SAPIEN scene."""

    def __init__(self, strategy, cfg: TrialConfig, robot, model: ObjectModel, grasp: TargetGrasp, T_true, rng):
        from pacman_lab.sim.dexterous import DexterousSim, HandPhysics

        self.s, self.cfg, self.robot, self.model, self.grasp, self.rng = strategy, cfg, robot, model, grasp, rng
        self.cp, self.pp = CostParams(**cfg.cost), PRMParams(**cfg.prm)
        self.physics = HandPhysics(contact_stop_force=cfg.stop_force)
        self.sim = DexterousSim(_obj(), T_true, self.physics, mount="lwr", seed=0)
        self.sim.step(int(0.2 / self.physics.dt))  # the jug settles on the table
        self.record = [] if cfg.record else None
        self.history = []  # every configuration reached, for re-planning roots

    def x_now(self) -> np.ndarray:
        return self.robot.clip(self.robot.reduce(np.asarray(self.sim.robot.get_qpos(), float)))

    def teleport(self, x):
        self.sim.teleport(arm=x[:7], hand=self.robot.hand20(x))
        self.sim.step(20)

    def _forces(self, other):
        return {n: f for n, f in self.sim.link_contact_forces(other).items() if f > self.cfg.stop_force}

    def move(self, x_to, guarded: bool = True) -> dict:
        """Guarded motion to ``x_to``; returns the contacts (object, table) at a stop."""
        x_from = self.x_now()
        dur = max(0.05, float(np.max(np.abs(x_to - x_from))) / self.cfg.joint_speed)
        r = self.sim.move(arm=x_to[:7], hand=self.robot.hand20(x_to), duration=dur, stop_on_contact=guarded,
                          stop_force=self.cfg.stop_force)
        self.history.append(self.x_now())
        self.snap()
        if not r["stopped"]:
            return {"stopped": False}
        self.sim.step(10)
        return {"stopped": True, "object": self._forces("object"), "table": self._forces("table")}

    def snap(self) -> None:
        """Keep the current configuration and object pose (the Fig. 4 animation's key frames)."""
        if self.record is not None:
            self.record.append({"x": self.x_now().tolist(), "object": self.sim.object_pose().tolist()})

    def hand_caps(self, x, links=None):
        a, b, r, _, _ = self.robot.geometry(x)
        sel = self.robot.is_hand_cap.copy()
        if links is not None:
            sel &= np.isin(self.robot.caps.link, list(links))
        return a[sel], b[sel], r[sel]

    def evidence(self, free_xs, x_stop, touched) -> Evidence:
        free = [self.hand_caps(x) for x in free_xs[-10:]]
        quiet_links = [n for n in self.robot.hand_links if n not in touched]
        return Evidence(free=free, touch=self.hand_caps(x_stop, touched) if touched else None,
                        quiet=self.hand_caps(x_stop, quiet_links))


def _link_gaps(robot, model: ObjectModel, T_est: np.ndarray, x, links) -> dict:
    """Per named hand link: the smallest gap (m) between its capsules and the model surface at
    ``T_est`` (negative: inside)."""
    from .observation import _axis_distance

    links = list(links)
    if not links:
        return {}
    a, b, r, _, _ = robot.geometry(x)
    names = np.asarray(robot.caps.link)
    sel = np.isin(names, links)
    if not sel.any():
        return {}
    d = _axis_distance(model, T_est[None], a[sel], b[sel], r[sel], spacing=0.005)[0] - r[sel]
    out = {}
    for n, g in zip(names[sel], d):
        out[n] = min(out.get(n, np.inf), float(g))
    return out


def grasp_displacement(robot, grasp: TargetGrasp, T_est: np.ndarray, T_obj: np.ndarray) -> float:
    """Sec. 3.4's success measure: the displacement between the grasp configuration for the
    estimate and for the object's actual pose, as the mean distance (m) of the five fingertips
    of the grasp placed by either pose (ours: the annex names no point of the hand)."""
    x = np.zeros(robot.n)
    x[robot.n_arm:] = grasp.hand
    P = robot.palm_pose(x)
    tips = robot.fingertips(x)[0]
    local = (tips - P[:3, 3]) @ P[:3, :3]  # fingertips in the palm frame
    w = [local @ (T @ grasp.palm)[:3, :3].T + (T @ grasp.palm)[:3, 3] for T in (T_est, T_obj)]
    return float(np.mean(np.linalg.norm(w[0] - w[1], axis=1)))


def run_strategy(strategy: str, cfg: TrialConfig, robot, model: ObjectModel, grasp: TargetGrasp,
                 T_true: np.ndarray, belief0: Belief, rng: np.random.Generator) -> dict:
    """Run one strategy to the end; returns its record (iterations, success, errors, timings)."""
    if strategy not in STRATEGIES:
        raise ValueError(f"strategy = {strategy!r}: must be one of {', '.join(STRATEGIES)}")
    R = _Runner(strategy, cfg, robot, model, grasp, T_true, rng)
    belief = belief0
    T_ref = np.asarray(T_true, float)  # the object's pose the latest evidence saw (it may be nudged)
    T_close = None  # the object's pose when the final grasp started closing
    x = _home(robot, belief.mode() @ grasp.pre_palm)
    R.teleport(x)
    R.history.append(x)
    R.snap()
    t_plan, t_update, t_exec, log = [], [], [], []
    reached, fail, contacts = False, None, 0
    iterations = 0
    for it in range(1 if strategy == "ELEMENTARY" else cfg.max_iterations):
        iterations = it + 1
        p1 = belief.mode()
        x = R.x_now()
        x_pre, ok1, _, _ = robot.ik_palm(p1 @ grasp.pre_palm, x, hand=grasp.pre_hand, restarts=6, seed=it)
        x_g, ok2, _, _ = robot.ik_palm(p1 @ grasp.palm, x_pre, hand=grasp.hand, restarts=6, seed=it)
        if not (ok1 and ok2):
            fail = "target grasp unreachable at the estimated pose"
            break
        col = CloudCollider(model.world(p1), table_z=0.0)
        info = None
        if strategy == "IR3NE":
            A = np.diag(belief.covariance()) + CostParams(**cfg.cost).A_floor ** 2
            info = InfoTerm(model, belief.hypotheses(cfg.k, rng), cfg.lam, cfg.d_max, A)
        planner = Planner(robot, col, R.cp, R.pp, rng, info=info)
        # re-plan from the current configuration; if it touches the new estimate, the plan
        # starts from the last executed waypoint that does not (the first move retraces)
        root, prefix = x, []
        if not planner.valid(root):
            root = next((v for v in R.history[::-1] if planner.valid(v)), None)
            if root is None:
                fail = "no collision-free configuration to re-plan from"
                break
            prefix = [root]
        t0 = time.perf_counter()
        try:
            plan = planner.plan(root, x_pre)
        except PlanningError as exc:
            fail = f"planning failed: {exc}"
            t_plan.append(time.perf_counter() - t0)
            break
        t_plan.append(time.perf_counter() - t0)
        path = prefix + list(plan.path[1:])
        entry = {"iteration": iterations, "p1": p1.tolist(), "plan_cost": plan.cost, "mean_J": plan.mean_J,
                 "waypoints": len(path), "executed": [x.tolist()], "event": None}
        log.append(entry)
        # approach: guarded, any object contact is unexpected
        t0 = time.perf_counter()
        stop = None
        for i, w in enumerate(path):
            r = R.move(np.asarray(w), guarded=not (prefix and i == 0))  # retracing out of a contact
            entry["executed"].append(R.x_now().tolist())
            if r["stopped"]:
                stop = r
                break
        phase = "approach"
        if stop is None:  # grasping trajectory: palm to the grasp (guarded), then close
            phase = "grasp"
            T_g = p1 @ grasp.palm
            early = None
            for s_ in np.linspace(0, 1, cfg.grasp_steps + 1)[1:]:
                w = np.r_[(1 - s_) * x_pre[:7] + s_ * x_g[:7], grasp.pre_hand]
                r = R.move(w)
                entry["executed"].append(R.x_now().tolist())
                if r["stopped"]:
                    left = float(np.linalg.norm(robot.palm_pose(R.x_now())[:3, 3] - T_g[:3, 3]))
                    if left > cfg.cage_margin and r["object"]:  # touched long before the grasp
                        early = r
                    break
            if early is not None:
                stop = early
                phase = "grasping trajectory"
            else:
                T_close = R.sim.object_pose()
                # close every finger towards full flexion (abduction as in the grasp); each stops at
                # its first contact, so a finger that finds no object within its travel touches none
                closed = robot.upper[7:].copy()
                closed[0::3] = grasp.hand[0::3]
                R.sim.close_fingers(robot.hand20(np.r_[R.x_now()[:7], closed]), duration=0.6,
                                    stop_force=cfg.stop_force)
                R.sim.step(50)
                R.snap()
                # a finger frozen at its first touch presses lightly: any force counts as touching
                touching = {n: f for n, f in R.sim.link_contact_forces("object").items() if f > 1e-3}
                fingers = {f for f in FINGERS if any(n.startswith(f"dlr_{f}_") for n in touching)}
                # the expected observation under p^1 (Sec. 3.3: plans assume the most likely
                # observation): the fingers the grasp puts on the estimated surface, and no
                # contact where the estimate has no object
                gaps = _link_gaps(robot, model, p1, R.x_now(), touching)
                stray = sorted(n for n, g in gaps.items() if g > cfg.cage_margin)
                if "thumb" in fingers and len(fingers) >= 2 and not stray:
                    reached = True
                    entry["event"] = "grasp closed: " + ", ".join(sorted(fingers))
                    t_exec.append(time.perf_counter() - t0)
                    break
                stop = {"stopped": True, "object": touching, "table": {}}
                entry["event"] = ("unexpected contacts at the grasp: touching " + (", ".join(sorted(fingers)) or "none")
                                  + (f"; off the estimated surface {', '.join(stray)}" if stray else ""))
        t_exec.append(time.perf_counter() - t0)
        if stop["object"]:
            contacts += 1
            entry["event"] = entry["event"] or f"unexpected contact ({phase}): " + ", ".join(sorted(stop["object"]))
            if strategy == "ELEMENTARY":
                fail = "unexpected contact: no re-planning"
                break
            t0 = time.perf_counter()
            xs = [np.asarray(v) for v in entry["executed"][:-1]]
            ev = R.evidence(xs, R.x_now(), set(stop["object"]))
            try:
                belief = belief.updated(evidence_loglik(model, belief.poses, ev, cfg.sigma_contact))
            except BeliefError as exc:
                fail = f"belief update failed: {exc}"
                break
            # resample only when the weights have degenerated (effective size below N/2): every
            # resampling roughens the copies, which would otherwise random-walk the estimate
            # along the directions one contact does not constrain
            if belief.effective_size() < 0.5 * belief.n:
                belief = belief.resampled(rng, cfg.resample_pos, cfg.resample_ang)
            T_ref = R.sim.object_pose()
            t_update.append(time.perf_counter() - t0)
            if phase == "grasp":  # open the hand again before re-planning (in contact: unguarded)
                R.move(np.r_[R.x_now()[:7], grasp.pre_hand], guarded=False)
        elif stop.get("table"):
            entry["event"] = entry["event"] or "table contact: withdraw, no update"
            if strategy == "ELEMENTARY":
                fail = "table contact: no re-planning"
                break
            R.move(np.asarray(entry["executed"][max(0, len(entry["executed"]) - 3)]))
        else:  # stopped by a contact the object/table query no longer sees: count as object-free
            entry["event"] = entry["event"] or "stopped without a lasting contact"
            if strategy == "ELEMENTARY":
                fail = "stopped: no re-planning"
                break
    else:
        if not reached and fail is None:
            fail = f"no grasp within {cfg.max_iterations} iterations"
    T_obj = R.sim.object_pose()
    p1 = belief.mode()
    T_grasped = T_close if T_close is not None else T_obj
    g_lin = grasp_displacement(robot, grasp, p1, T_grasped)
    _, g_ang = pose_errors(p1 @ grasp.palm, T_grasped @ grasp.palm)
    lin0, ang0 = pose_errors(belief0.mode(), T_true)
    lin1, ang1 = pose_errors(p1, T_ref)
    success = bool(reached and g_lin <= cfg.success_lin)
    if reached and not success and fail is None:
        fail = f"grasp reached but its fingertips are {g_lin * 1000:.1f} mm from where the true pose puts them"
    out = {"strategy": strategy, "success": success, "reached": bool(reached), "iterations": iterations,
           "unexpected_contacts": contacts, "failure": fail,
           "lin_error_initial": lin0, "ang_error_initial": ang0, "lin_error_final": lin1, "ang_error_final": ang1,
           "grasp_lin_error": g_lin, "grasp_ang_error": g_ang,
           "object_moved": float(np.linalg.norm(T_obj[:3, 3] - T_true[:3, 3])),
           "t_plan": t_plan, "t_update": t_update, "t_exec": t_exec,
           "log": [{k: v for k, v in e.items() if k != "executed" or cfg.record} for e in log]}
    if cfg.record:
        out["frames"] = R.record
        out["belief_final"] = belief.poses[:: max(1, belief.n // 10)].tolist()
    return out


def run_trial(inputs: dict) -> dict:
    """A whole trial (batch worker): belief from the chosen views, then the three strategies."""
    import os

    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from pacman_lab.core.seeds import rng as make_rng

    from .robot import default_manipulator

    cfg = TrialConfig(**{k: (tuple(v) if k.startswith("place_") else v) for k, v in inputs["config"].items()})
    if cfg.grasp is None:
        raise ValueError("run_trial: config.grasp is missing (the target grasp from chapter A.3)")
    grasp = TargetGrasp.from_dict(cfg.grasp)
    seed, idx, n_views = int(inputs["seed"]), int(inputs["index"]), int(inputs["n_views"])
    r = make_rng(seed, "trial", idx)
    robot = default_manipulator()
    _, _, model = model_views(seed)
    T_true = sample_placement(cfg, r)
    view_ids = sorted(r.choice(7, size=n_views, replace=False).tolist())
    t0 = time.perf_counter()
    obs = observe(T_true, view_ids, r)
    fits, rec = fit_belief(model.points, obs, cfg.n_fits, r, subsample=cfg.fit_subsample, iters=cfg.fit_iters,
                           model_tree=model.tree)
    belief0 = fits.expanded(cfg.n_particles, r, cfg.resample_pos, cfg.resample_ang)
    t_fit = time.perf_counter() - t0
    lin0, ang0 = pose_errors(belief0.mode(), T_true)
    out = {"n_views": n_views, "views": view_ids, "coverage": coverage_of(view_ids, seed),
           "T_true": T_true.tolist(), "fits_kept": rec["kept"], "t_fit": t_fit,
           "lin_error_initial": lin0, "ang_error_initial": ang0, "strategies": {}}
    for name in inputs.get("strategies", STRATEGIES):
        out["strategies"][name] = run_strategy(name, cfg, robot, model, grasp, T_true, belief0,
                                               make_rng(seed, "trial", idx, name))
    return {"outcome": {s: v["success"] for s, v in out["strategies"].items()}, "metrics": out}


trial_fn = run_trial
