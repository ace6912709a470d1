"""Chapter A.4 end to end: the planner on the manipulator, a trial in SAPIEN, bad inputs, Results.

The target grasp here is a hand-placed rim grasp (the chapter itself takes A.3's generator):
a test needs a grasp that does not depend on another chapter's slow pipeline.
"""
from dataclasses import asdict

import numpy as np
import pytest

from pacman_lab.infogain_replanning import Params
from pacman_lab.infogain_replanning.chapter import Results
from pacman_lab.infogain_replanning.collision import CloudCollider
from pacman_lab.infogain_replanning.costs import CostParams
from pacman_lab.infogain_replanning.prm import Planner, PlanningError, PRMParams
from pacman_lab.infogain_replanning.robot import default_manipulator
from pacman_lab.infogain_replanning.trial import TargetGrasp, TrialConfig, model_views, observe, run_trial


def _rim_grasp() -> TargetGrasp:
    """Fingers down over the rim on the arm's side, palm normal towards the jug's axis."""
    R = np.column_stack([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])
    W = np.eye(4)
    W[:3, :3] = R
    W[:3, 3] = np.array([-0.046, 0.0, 0.175]) - R @ [0.045, 0.18, -0.01]
    pre = W.copy()
    pre[:3, 3] -= 0.08 * R[:, 1]
    pre_hand = np.tile([0.0, 0.15, 0.05], 5)
    pre_hand[:3] = 0.0
    return TargetGrasp(W, np.tile([0.0, 1.3, 1.0], 5), pre, pre_hand, "test: hand-placed rim grasp")


def _small_cfg(**kw) -> dict:
    prm = asdict(PRMParams(n_global=150, n_local=60))
    return asdict(TrialConfig(n_fits=6, n_particles=12, max_iterations=2, prm=prm, grasp=_rim_grasp().to_dict(), **kw))


@pytest.fixture(scope="module")
def robot():
    return default_manipulator()


def test_planner_path_is_collision_free_and_ends_at_the_goal(robot):
    _, _, model = model_views(0)
    col = CloudCollider(model.world(np.eye(4)), table_z=0.0)
    g = _rim_grasp()
    x0 = np.zeros(robot.n)
    x0[1], x0[3], x0[5] = 0.3, 1.2, -0.9
    x_goal, ok, _, _ = robot.ik_palm(g.pre_palm, x0, hand=g.pre_hand, restarts=8)
    home = g.pre_palm.copy()
    home[:3, 3] += [-0.25, 0.0, 0.15]
    x_root, ok2, _, _ = robot.ik_palm(home, x_goal, hand=g.pre_hand, restarts=8)
    assert ok and ok2
    pl = Planner(robot, col, CostParams(), PRMParams(n_global=200, n_local=80), np.random.default_rng(0))
    res = pl.plan(x_root, x_goal)
    assert np.allclose(res.path[0], x_root) and np.allclose(res.path[-1], x_goal)
    assert all(pl.valid(x) for x in res.path)
    assert all(pl.edge_valid(a, b) for a, b in zip(res.path[:-1], res.path[1:]))
    assert res.global_nodes + res.local_nodes <= 200 + 80 + len(res.path) + 200
    # a goal whose palm straddles the jug's wall is refused with a clear error
    T_wall = g.pre_palm.copy()
    T_wall[:3, 3] = np.array([-0.055, 0.0, 0.12]) - T_wall[:3, :3] @ [-0.005, 0.046, 0.0]
    bad, _, _, _ = robot.ik_palm(T_wall, x_goal, hand=g.pre_hand, restarts=4)
    assert not pl.valid(bad)
    with pytest.raises(PlanningError, match="goal configuration collides"):
        pl.plan(x_root, bad)


def _shift(x, y, z):
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


def _strip(m):
    """A trial record without its wall-clock timings."""
    out = {k: v for k, v in m.items() if k != "t_fit"}
    out["strategies"] = {s: {k: v for k, v in d.items() if not k.startswith("t_")} for s, d in m["strategies"].items()}
    return out


def test_same_seed_same_trial():
    inp = {"config": _small_cfg(), "seed": 7, "index": 0, "n_views": 1, "strategies": ["ELEMENTARY"]}
    a = run_trial(dict(inp))["metrics"]
    b = run_trial(dict(inp))["metrics"]
    assert _strip(a) == _strip(b)
    assert a["coverage"] < 1.0 and a["strategies"]["ELEMENTARY"]["iterations"] == 1


def test_unreachable_target_grasp_is_a_recorded_failure(tmp_path):
    g = _rim_grasp()
    far = _shift(3.0, 0.0, 0.0)
    bad = TargetGrasp(far @ g.palm, g.hand, far @ g.pre_palm, g.pre_hand, "test: out of reach")
    cfg = _small_cfg()
    cfg["grasp"] = bad.to_dict()
    from pacman_lab.sim.batch import run_batch

    recs = run_batch(run_trial, [{"key": "far", "config": cfg, "seed": 1, "index": 0, "n_views": 7,
                                  "strategies": ["MYCROFT"]},
                                 {"key": "nograsp", "config": {**cfg, "grasp": None}, "seed": 1, "index": 1,
                                  "n_views": 7}], tmp_path / "t.jsonl", workers=1, progress=False)
    m = recs[0]["metrics"]["strategies"]["MYCROFT"]
    assert recs[0]["status"] == "ok" and not m["success"]
    assert m["failure"] == "target grasp unreachable at the estimated pose"
    assert recs[1]["status"] == "failed" and "config.grasp is missing" in recs[1]["reason"]


def test_an_empty_view_is_a_clear_error():
    with pytest.raises(ValueError, match=r"views \[\] see no point of the object"):
        observe(np.eye(4), [], np.random.default_rng(0))


def test_params_ranges_and_fast_scale():
    with pytest.raises(ValueError, match=r"Params.view_conditions = \(1, 9\)"):
        Params(view_conditions=(1, 9))
    with pytest.raises(ValueError, match="Params.k = 1"):
        Params(k=1)
    f, p = Params.fast(), Params.paper()
    assert p.n_trials == 45 and p.view_conditions == (1, 3, 7) and p.n_global + p.n_local == 1000
    assert f.n_trials < p.n_trials and f.trial_config(None).lam == p.trial_config(None).lam
    keys = [i["key"] for i in p.trial_inputs(None)]
    assert len(set(keys)) == 45 and sum("_7views" in k for k in keys) == 15


def _fake_record(i, nv, cov, per):
    s = {}
    for name, (succ, it, l0, l1, a0, a1) in per.items():
        s[name] = {"success": succ, "reached": succ, "iterations": it, "lin_error_initial": l0,
                   "lin_error_final": l1, "ang_error_initial": a0, "ang_error_final": a1, "failure": None if succ
                   else "x", "object_moved": 0.0, "unexpected_contacts": it - 1, "t_plan": [], "t_exec": [],
                   "t_update": []}
    return {"key": f"t{i}", "status": "ok", "reason": None, "inputs": {"index": i, "n_views": nv},
            "metrics": {"n_views": nv, "coverage": cov, "strategies": s}}


def test_verdicts_follow_the_measurements():
    per_good = {"ELEMENTARY": (False, 1, 0.004, 0.004, 0.02, 0.02), "MYCROFT": (True, 3, 0.004, 0.002, 0.02, 0.01),
                "IR3NE": (True, 2, 0.004, 0.001, 0.02, 0.03)}
    p = Params.fast().replace(n_trials=3)
    recs = [_fake_record(i, nv, c, per_good) for i, (nv, c) in enumerate([(1, 0.6), (3, 0.9), (7, 1.0)])]
    res = Results(params=p, records=recs, grasp={"source": "test"}, example={}, timings={})
    v = {q: verdict for q, _, _, verdict, _ in res.verdicts()}
    assert v["success rate MYCROFT / IR3NE (re-planning always grasps)"] == "reproduced"
    assert v["mean iterations MYCROFT - IR3NE"] == "reproduced"
    assert v["rotational reduction MYCROFT - IR3NE (deg)"] == "reproduced"
    checks = res.checks("fast")
    assert all(val for k, val in checks.items() if not k.startswith("claim"))
    per_bad = dict(per_good, IR3NE=(True, 5, 0.004, 0.004, 0.02, 0.02))
    res2 = Results(params=p, records=[_fake_record(i, nv, c, per_bad) for i, (nv, c) in
                                      enumerate([(1, 0.6), (3, 0.9), (7, 1.0)])], grasp={}, example={}, timings={})
    v2 = {q: verdict for q, _, _, verdict, _ in res2.verdicts()}
    assert v2["mean iterations MYCROFT - IR3NE"] == "contradicted"
    assert v2["final linear error MYCROFT - IR3NE (mm)"] == "contradicted"
    assert set(res.figures()) >= {"fig5"}
