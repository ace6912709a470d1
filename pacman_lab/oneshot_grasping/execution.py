"""From a test object to an executed grasp (A.3 Sec. 5.2): views, generation, pruning, SAPIEN.

One *trial* (``object_pose_trial``, run through :func:`pacman_lab.sim.batch.run_batch`) is one
object-pose under one viewing condition:

1. the object is placed on the table (upright or turned over) and seen from 1 or 7 views
   (:mod:`.views`);
2. surface features (``features.surface_features``) and grasp generation over the five learned
   types (``inference.generate``, Table 1 settings);
3. the ranked candidates are walked from the top; a candidate is executed only if the KUKA LWR
   can reach it (Pinocchio IK of the LWR with the hand on its flange, :func:`lwr_reachable`) -
   the paper prunes "kinematically infeasible" grasps (Sec. 5.2); table collisions are pruned by
   ``generate`` itself;
4. the first-ranked reachable grasp is executed by the floating, wrist-driven hand in SAPIEN
   (:func:`pacman_lab.sim.dexterous.grasp_trial`): the LWR decides reachability, the floating
   hand executes (an arm would add its own dynamics to every trial for no change in the contact
   physics the test measures);
5. 7 views only: when the first choice fails, the best reachable grasp of the next-best grasp
   type is executed as well (Sec. 5.2: "the first ranked grasp of the next best grasp type").

Hand configurations: the generator works in ``models.HandKinematics.joint_names`` order, the
simulator in :data:`pacman_lab.sim.dexterous.HAND_JOINTS` order; :func:`to_sim_q` and
:func:`to_model_q` convert by joint name.
"""
from __future__ import annotations

import functools
import pickle
import time
import warnings

import numpy as np

from pacman_lab.core.seeds import rng as seeded_rng
from pacman_lab.sim.dexterous import HAND_JOINTS, LWR_BASE, HandPhysics, grasp_trial, lwr_hand_urdf

__all__ = ["cloud_features", "to_sim_q", "to_model_q", "lwr_reachable", "object_pose", "test_object_poses", "object_pose_trial",
           "transfer_approach", "collision_parts", "load_models_file"]


@functools.lru_cache(maxsize=1)
def _hand():
    from .models import HandKinematics

    return HandKinematics()


def _perm():
    names = _hand().joint_names
    return np.array([names.index(n) for n in HAND_JOINTS])


def to_sim_q(q_model) -> np.ndarray:
    """HandKinematics order -> HAND_JOINTS order."""
    return np.asarray(q_model, float)[..., _perm()]


def to_model_q(q_sim) -> np.ndarray:
    """HAND_JOINTS order -> HandKinematics order."""
    q_sim = np.asarray(q_sim, float)
    out = np.empty_like(q_sim)
    out[..., _perm()] = q_sim
    return out


# ----------------------------------------------------------------------------- reachability
@functools.lru_cache(maxsize=2)
def _lwr_kin(table_z: float):
    from pacman_lab.robots.kinematics import build_kinematics

    base = np.eye(4)
    base[:3, 3] = np.asarray(LWR_BASE) + np.array([0.0, 0.0, table_z])
    return build_kinematics(lwr_hand_urdf(), root_pose=base)


def lwr_reachable(wrist_T, table_z: float = 0.0, tol_position: float = 0.005, tol_rotation: float = 0.05,
                  restarts: int = 3, seed: int = 0) -> bool:
    """Can the LWR (base at :data:`LWR_BASE`, hand on its flange) put the palm at ``wrist_T``?
    Pinocchio damped-least-squares IK over the 7 arm joints with random restarts."""
    from pacman_lab.robots.kinematics import solve_ik

    kin = _lwr_kin(float(table_z))
    arm = [n for n in kin.joint_names if n.startswith("arm_")]
    q0 = np.zeros(kin.nq)
    q0[[kin.joint_index(n) for n in arm]] = [0.0, 0.6, 0.0, -1.2, 0.0, 0.6, 0.0]
    r = solve_ik(kin, "dlr_palm_link", np.asarray(wrist_T, float), q0, joints=arm, restarts=restarts, seed=seed,
                 tol_position=tol_position, tol_rotation=tol_rotation, max_iters=150)
    return bool(r.success)


# ----------------------------------------------------------------------------- object-poses
def object_pose(obj, flip: bool, table_z: float = 0.0) -> np.ndarray:
    """The object on the table: upright (its base on the table) or turned over (a half turn
    about x, its top on the table)."""
    T = np.eye(4)
    if flip:
        T[:3, :3] = np.diag([1.0, -1.0, -1.0])
        T[2, 3] = table_z + float(obj.mesh.vertices[:, 2].max())
    else:
        T[2, 3] = table_z - float(min(0.0, obj.mesh.vertices[:, 2].min()))
    return T


#: Objects also presented turned over (the paper shows two objects in two poses, Sec. 5): the
#: bowl- and funnel-like scans, whose upside-down pose changes what a grasp can use.
SECOND_POSE = ("funnel_big", "funnel_small", "ceramic_bowl", "soup_plastic_plate", "semi_transparent_without_handle",
               "lid", "small_container", "conic_with_open_handle", "pot_lid", "jug")


def test_object_poses(training: tuple[str, ...]) -> list[tuple[str, bool]]:
    """Every PaCMan scan not used in training, upright, plus :data:`SECOND_POSE` turned over.

    Scans are named by their file stem except those the deliverable names (``pot``, ``kettle``;
    ``cup`` and ``plate`` are the same scans as ``cyl_w_closed_handle`` and ``plain_ceramic_plate``).
    """
    from pacman_lab.objects import OBJECTS, MANIFEST

    by_scan = {a.scan: n for n, a in OBJECTS.items() if a.scan}
    names = []
    for stem in sorted(MANIFEST):
        if stem in training:
            continue
        n = by_scan.get(stem, stem) if stem in ("pot", "kettle") else stem
        names.append(n)
    out = [(n, False) for n in names]
    out += [(n, True) for n in SECOND_POSE if n in names]
    return out


def cloud_features(cloud, rng: np.random.Generator, max_features: int | None = None):
    """Surface features (Sec. 3.2) of a stitched cloud, with the ray-cast normals (each faces the
    camera that saw the point, ``views.capture``), at most ``max_features`` of them kept at
    random (bounds the cost of the query densities and of W)."""
    from . import features as F

    f = F.surface_features(cloud.points, normals=cloud.normals, rng=rng)
    if max_features is not None and len(f) > max_features:
        f = f.subset(np.sort(rng.choice(len(f), int(max_features), replace=False)))
    return f


def _load(name: str):
    from pacman_lab.objects import StandInWarning, load_object

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StandInWarning)
        return load_object(name)


def collision_parts(obj, n_patches: int = 96) -> list:
    """The object's collision parts for this chapter: surface-patch hulls
    (:func:`pacman_lab.sim.dexterous.surface_patch_parts`; why not coacd is said there)."""
    from pacman_lab.sim.dexterous import surface_patch_parts

    return surface_patch_parts(obj.mesh, n_patches)


@functools.lru_cache(maxsize=64)
def _parts(name: str):
    return collision_parts(_load(name))


@functools.lru_cache(maxsize=4)
def load_models_file(path: str):
    """The pickled learned grasp models (a list of ``GraspModel``), cached per process."""
    with open(path, "rb") as f:
        return pickle.load(f)


def transfer_approach(model, wrist, q_model) -> list[tuple[np.ndarray, np.ndarray]]:
    """The learned approach trajectory carried over to a generated grasp: every recorded wrist
    pose keeps its pose relative to the demonstrated grasp wrist; the configurations interpolate
    from the demonstration's pre-grasp configuration to the generated one (HAND_JOINTS order)."""
    rel = [np.linalg.inv(model.wrist) @ np.asarray(T, float) for T, _ in model.approach]
    q_pre = to_sim_q(model.approach[0][1]) if model.approach else to_sim_q(model.q) * 0.0
    q_g = to_sim_q(q_model)
    n = len(rel)
    out = []
    for k, R in enumerate(rel):
        a = k / max(1, n)
        out.append((np.asarray(wrist, float) @ R, (1 - a) * q_pre + a * q_g))
    return out


def _execute(obj, T_obj, cand, model, physics: HandPhysics, table_z: float, parts, seed: int, record: bool):
    app = transfer_approach(model, cand.wrist, cand.q)
    pre_w, pre_q = (app[0] if app else (cand.pregrasp_wrist, np.zeros(20)))
    return grasp_trial(obj, T_obj, cand.wrist, to_sim_q(cand.q), pre_w, pre_q, app[1:], physics,
                       table_z=table_z, parts=parts, seed=seed, record=record)


def _cand_summary(c, rank: int) -> dict:
    return {"rank": rank, "type": c.grasp_type, "log_likelihood": c.log_likelihood, "log_W": c.log_W,
            "log_C": c.log_C, "log_Q": c.log_Q, "n_q": c.n_q, "wrist": c.wrist.tolist(), "q": to_sim_q(c.q).tolist(),
            "penetration": c.penetration}


def object_pose_trial(inputs: dict) -> dict:
    """One object-pose under one viewing condition (module docstring); a ``run_batch`` trial.

    inputs: ``object``, ``flip``, ``views`` (1 or 7), ``seed``, ``models`` (path of the pickled
    grasp models), ``settings`` (``GenerationSettings`` fields), ``physics`` (``HandPhysics``
    fields), ``view_settings`` (``ViewSettings`` fields), ``table_z``, ``max_reach_checks``,
    ``second_choice`` (bool), ``record`` (bool: keep meshcat frames of the executed grasps).
    """
    from . import inference as I
    from .views import ViewSettings, capture

    t0 = time.perf_counter()
    name, flip, views = inputs["object"], bool(inputs["flip"]), int(inputs["views"])
    table_z = float(inputs.get("table_z", 0.0))
    rng = seeded_rng(int(inputs["seed"]), name, int(flip), views)
    obj = _load(name)
    T_obj = object_pose(obj, flip, table_z)
    mesh_w = obj.mesh.copy()
    mesh_w.apply_transform(T_obj)
    vs = ViewSettings(**inputs.get("view_settings", {}))
    cloud = capture(mesh_w, views, rng, vs)
    t_view = time.perf_counter() - t0
    feats = cloud_features(cloud, rng, inputs.get("max_features"))
    models = load_models_file(inputs["models"])
    st = I.GenerationSettings(**inputs["settings"])
    stats: dict = {}
    t1 = time.perf_counter()
    cands = I.generate(models, feats, _hand(), st, rng, cloud=cloud.points, table_z=table_z, stats=stats)
    t_gen = time.perf_counter() - t1
    ph = HandPhysics(**inputs.get("physics", {}))
    by_name = {m.name: m for m in models}
    parts = _parts(name)
    # walk the ranking: first reachable candidate overall, then per type (for the second choice)
    max_checks = int(inputs.get("max_reach_checks", 200))
    reach_cache: dict[int, bool] = {}

    def reachable(i):
        if i not in reach_cache:
            reach_cache[i] = lwr_reachable(cands[i].wrist, table_z)
        return reach_cache[i]

    first = None
    checked = 0
    for i in range(len(cands)):
        if checked >= max_checks:
            break
        checked += 1
        if reachable(i):
            first = i
            break
    type_rank = []  # grasp types by their best candidate, best first
    for c in cands:
        if c.grasp_type not in type_rank:
            type_rank.append(c.grasp_type)
    out = {"object": name, "flip": flip, "views": views, "n_points": len(cloud), "coverage": cloud.coverage,
           "n_candidates": len(cands), "type_rank": type_rank, "reach_checked": len(reach_cache),
           "reach_pruned": sum(not v for v in reach_cache.values()),
           "timing": {"views_s": t_view, "generation_s": t_gen, "query_density_s": stats.get("query_density_s"),
                      "optimisation_s": stats.get("optimisation_s")},
           "top": [_cand_summary(c, k) for k, c in enumerate(cands[:5])],
           "first": None, "second": None}
    record = bool(inputs.get("record", False))
    if first is None:
        out["outcome"] = "no reachable grasp"
        out["success_first"] = False
        out["duration_s"] = time.perf_counter() - t0
        return out
    c = cands[first]
    tr = _execute(obj, T_obj, c, by_name[c.grasp_type], ph, table_z, parts, int(inputs["seed"]), record)
    out["first"] = dict(_cand_summary(c, first), trial=tr)
    out["success_first"] = bool(tr["success"])
    out["outcome"] = tr["outcome"]
    if views == 7 and inputs.get("second_choice", True) and not tr["success"]:
        nxt = [t for t in type_rank if t != c.grasp_type]
        for t in nxt:
            idx = [i for i, cc in enumerate(cands) if cc.grasp_type == t]
            j = next((i for i in idx[:max_checks] if reachable(i)), None)
            if j is None:
                continue
            c2 = cands[j]
            tr2 = _execute(obj, T_obj, c2, by_name[t], ph, table_z, parts, int(inputs["seed"]) + 1, record)
            out["second"] = dict(_cand_summary(c2, j), trial=tr2)
            break
    out["success_second"] = None if out["second"] is None else bool(out["second"]["trial"]["success"])
    out["duration_s"] = time.perf_counter() - t0
    return out
