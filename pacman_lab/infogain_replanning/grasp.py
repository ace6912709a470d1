"""The target grasp (A.4 Sec. 1, 5): one grasp from chapter A.3's generator on the jug's model cloud.

A.4 "takes as input a target grasp configuration on the object ... and a pre-grasp
configuration" computed "using the procedure described in [Kopicki et al., 2014]" (Sec. 1, 5);
DR Sec. 1.2.4 names the A.3 work. Here: the five learned grasp types of chapter A.3
(``oneshot_grasping.demos`` authored in SAPIEN, ``models.learn_grasp``), ``inference.generate``
(Algorithm 2) on the surface features of the 7-view model cloud, and the best-ranked candidate
whose grasp and pre-grasp the LWR reaches with the jug anywhere in the placement box (its centre
and corners at the extreme yaws) and which closes on the jug when its pose is known (executed
by the trials' own code with the belief at the true pose: "we computed a possible grasp on the
model", Sec. 5; a candidate whose fingers find nothing to touch cannot show what uncertainty
does to a grasp). The
pre-grasp is the candidate's learned approach start (``execution.transfer_approach``).
"""
from __future__ import annotations

import numpy as np

__all__ = ["target_grasp", "A3Unavailable", "candidate_to_grasp", "MAX_EXECUTION_CHECKS"]

#: reachable candidates executed (at the known pose) before giving up
MAX_EXECUTION_CHECKS = 12


class A3Unavailable(RuntimeError):
    """Chapter A.3's generator (or its grasp models) cannot be used yet."""


def _h15(q20) -> np.ndarray:
    """15 actuated angles (finger-major abd, prox, mid) of a HAND_JOINTS 20-vector."""
    return np.asarray(q20, float).reshape(5, 4)[:, :3].reshape(-1)


def candidate_to_grasp(cand, model, source: str):
    """A.3 ``Candidate`` + its ``GraspModel`` -> :class:`.trial.TargetGrasp` (object frame)."""
    from pacman_lab.oneshot_grasping.execution import to_sim_q, transfer_approach

    from .trial import TargetGrasp

    app = transfer_approach(model, cand.wrist, cand.q)
    pre_w, pre_q = app[0] if app else (cand.pregrasp_wrist, np.zeros(20))
    return TargetGrasp(np.asarray(cand.wrist, float), _h15(to_sim_q(cand.q)), np.asarray(pre_w, float),
                       _h15(pre_q), source)


def _a3_params(params):
    """Chapter A.3's ``Params`` at the scale of ours (paper or fast), on our worker count."""
    try:
        from pacman_lab.oneshot_grasping import chapter as a3
    except ImportError as exc:
        raise A3Unavailable(f"chapter A.3 (pacman_lab.oneshot_grasping.chapter) is not importable: {exc}") from exc
    p = a3.Params.paper() if params.grasp_settings == "paper" else a3.Params.fast()
    return a3, p.replace(workers=params.workers, seed=params.seed)


def _grasp_models(params, cache=None):
    """The five learned A.3 grasp models: those chapter A.3's own run saved
    (``<output_dir(oneshot_grasping, mode)>/grasp_models.pkl``, written at every A.3 run) when
    present, else learned now with ``oneshot_grasping.chapter.train`` (and pickled to ``cache``
    for inspection)."""
    import pickle
    import warnings
    from pathlib import Path

    from pacman_lab.core.modes import output_dir

    a3, p3 = _a3_params(params)
    saved = output_dir(getattr(a3, "NAME", "oneshot_grasping"), params.grasp_settings) / "grasp_models.pkl"
    if saved.is_file():
        with open(saved, "rb") as f:
            return pickle.load(f), p3, f"the models of chapter A.3's {params.grasp_settings} run"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            models = a3.train(p3, progress=False)["models"]
    except Exception as exc:  # A.3's demonstrations must hold before its models exist
        raise A3Unavailable(f"chapter A.3 could not learn its grasp models: {type(exc).__name__}: {exc}") from exc
    if cache is not None:
        Path(cache).parent.mkdir(parents=True, exist_ok=True)
        with open(cache, "wb") as f:
            pickle.dump(models, f)
    return models, p3, "models learned now by chapter A.3's training"


def target_grasp(model_cloud, params, cache=None) -> dict:
    """The A.3 target grasp on ``model_cloud`` (an ``ObjectModel``) as a JSON-friendly dict."""
    from pacman_lab.core.seeds import rng as make_rng

    try:
        from pacman_lab.oneshot_grasping import features as F
        from pacman_lab.oneshot_grasping import inference as I
        from pacman_lab.oneshot_grasping.execution import _hand
    except ImportError as exc:
        raise A3Unavailable(f"chapter A.3's generator is not importable: {exc}") from exc
    from .robot import default_manipulator
    from .trial import TrialConfig

    models, p3, origin = _grasp_models(params, cache)
    r = make_rng(params.seed, "target_grasp")
    import inspect

    kw = {"max_features": p3.max_features} if "max_features" in inspect.signature(F.surface_features).parameters \
        else {}
    feats = F.surface_features(model_cloud.points, normals=model_cloud.normals, voxel=None, rng=r, **kw)
    cands = I.generate(models, feats, _hand(), p3.generation_settings(7), r, cloud=model_cloud.points, table_z=0.0)
    robot = default_manipulator()
    cfg = TrialConfig()
    # the grasp must be reachable wherever a trial may put the jug: the centre of the placement
    # box and its four corners at the extreme yaws
    from scipy.spatial.transform import Rotation

    places = []
    for (x, y, yaw) in [(np.mean(cfg.place_x), np.mean(cfg.place_y), 0.0)] + [
            (x, y, yaw) for x, y, yaw in zip([cfg.place_x[0], cfg.place_x[0], cfg.place_x[1], cfg.place_x[1]],
                                              [cfg.place_y[0], cfg.place_y[1], cfg.place_y[0], cfg.place_y[1]],
                                              [cfg.place_yaw[0], cfg.place_yaw[1], cfg.place_yaw[1], cfg.place_yaw[0]])]:
        T = np.eye(4)
        T[:3, :3] = Rotation.from_euler("z", cfg.yaw0 + yaw).as_matrix()
        T[:3, 3] = [x, y, 0.0]
        places.append(T)
    by_name = {m.name: m for m in models}
    x0 = np.zeros(robot.n)
    x0[1], x0[3], x0[5] = 0.3, 1.2, -0.9

    from .collision import CloudCollider

    def reachable(g, where):
        """IK for the grasp and the pre-grasp at every place, the pre-grasp free of the object
        (Sec. 3.2: at the pre-grasp the fingers cage the object without contact) and the table."""
        for T in where:
            x_pre, ok, _, _ = robot.ik_palm(T @ g.pre_palm, x0, hand=g.pre_hand, restarts=4)
            if not ok or not robot.ik_palm(T @ g.palm, x_pre, hand=g.hand, restarts=4)[1]:
                return False
            a, b, r, Tb, half = robot.geometry(x_pre)
            if CloudCollider(model_cloud.world(T), table_z=0.0).collides(a, b, r, Tb, half,
                                                                        skip_table=robot.is_arm_base):
                return False
        return True

    def closes(g, rank):
        """The grasp works when the pose is known: ELEMENTARY's execution (the same code as the
        trials) with the belief at the true pose reaches it, the thumb and a finger touching."""
        from dataclasses import asdict

        from .belief import Belief
        from .prm import PRMParams
        from .trial import run_strategy

        T = places[0]
        cfg_k = TrialConfig(prm=asdict(PRMParams(n_global=200, n_local=80)))
        rec = run_strategy("ELEMENTARY", cfg_k, robot, model_cloud, g, T, Belief(np.repeat(T[None], 2, 0), np.ones(2)),
                           make_rng(params.seed, "target_grasp_check", rank))
        return bool(rec["reached"])

    # first choice: reachable over the whole placement box; else at its centre (a trial whose
    # placement the grasp cannot reach is then recorded as such)
    checked, tried = 0, set()
    gs = [candidate_to_grasp(c, by_name[c.grasp_type], "") for c in cands[:p3.max_reach_checks]]
    for where, label in ((places, "at the centre and the corners of the placement box"),
                         (places[:1], "at the centre of the placement box")):
        for rank, (c, g) in enumerate(zip(cands, gs)):
            if rank in tried or checked >= MAX_EXECUTION_CHECKS or not reachable(g, where):
                continue
            tried.add(rank)
            checked += 1
            if not closes(g, rank):
                continue
            g.source = (f"chapter A.3's generator ({params.grasp_settings} scale, 7-view settings; {origin}) on "
                        f"the jug's 7-view model cloud: rank {rank + 1} of {len(cands)}, type {c.grasp_type}, "
                        f"log-likelihood {c.log_likelihood:.1f}: the first the LWR reaches, with a collision-free "
                        f"pre-grasp, {label}, and that closes on the jug (thumb and a finger touching) when its "
                        f"pose is known ({checked} candidates executed)")
            return g.to_dict()
    raise A3Unavailable(f"none of the first {min(p3.max_reach_checks, len(cands))} A.3 candidates on the jug is "
                        f"reachable by the LWR and closes on it at its known pose ({checked} executed)")
