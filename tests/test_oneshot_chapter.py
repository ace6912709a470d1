"""Chapter A.3 (pacman_lab.oneshot_grasping): the experiment around the method - demonstrations,
views, Params, determinism of a trial, and the fast run end to end."""
from __future__ import annotations

import dataclasses
import pickle
import warnings

import numpy as np
import pytest

from pacman_lab.oneshot_grasping import Params
from pacman_lab.oneshot_grasping import demos as D
from pacman_lab.sim.dexterous import HandPhysics

FAST = HandPhysics(hold_time=1.0)


def test_every_param_has_a_range_and_is_checked():
    for f in dataclasses.fields(Params):
        assert f.metadata.get("range") is not None, f"Params.{f.name} has no range"
    with pytest.raises(ValueError, match=r"Params\.count_scale = 0: must be a number in \(0\.0, 1\.0\]"):
        Params(count_scale=0)
    with pytest.raises(ValueError, match=r"Params\.views = \(3,\): must be a non-empty sequence, each one of 1, 7"):
        Params(views=(3,))
    with pytest.raises(ValueError, match=r"Params\.object_poses = \('kettle',\)"):
        Params(object_poses=("kettle",))
    with pytest.raises(ValueError, match=r"Params\.n_steps = 0"):
        Params(n_steps=0)


def test_fast_uses_table1_settings_scaled():
    from pacman_lab.oneshot_grasping.inference import GenerationSettings

    p = Params.paper()
    assert p.generation_settings(1) == GenerationSettings.table1_1view()
    assert p.generation_settings(7) == GenerationSettings.table1_7views()
    f = Params.fast()
    g1, g7 = f.generation_settings(1), f.generation_settings(7)
    assert g1.n_initial < GenerationSettings.table1_1view().n_initial and g7.selected_fraction == 1.0
    assert g1.selection_steps == (1, 10) and g7.selection_steps == ()


def test_views_cover_more_with_seven():
    from pacman_lab.oneshot_grasping.execution import _load
    from pacman_lab.oneshot_grasping.views import camera_poses, capture

    obj = _load("kettle")
    c1 = capture(obj.mesh, 1, np.random.default_rng(0))
    c7 = capture(obj.mesh, 7, np.random.default_rng(0))
    assert 0.1 < c1.coverage < c7.coverage <= 1.0
    assert len(c7) > len(c1) > 100
    P = camera_poses(7, (0, 0, 0.1))
    az = np.unwrap(np.arctan2([T[1, 3] for T in P], [T[0, 3] for T in P]))
    assert abs(np.degrees(az.max() - az.min()) - 200.0) < 1e-6  # A.3 Sec. 2: ~200 degrees
    for T in P:  # every camera looks at the centre
        d = np.array([0, 0, 0.1]) - T[:3, 3]
        assert np.dot(T[:3, 2], d / np.linalg.norm(d)) > 0.999


def test_a_demonstration_that_does_not_hold_is_named():
    spec = next(s for s in D.DEMO_SPECS if s.name == "pinch")
    bad = dataclasses.replace(spec, search=((0.0, -0.25, 0.0),))  # the hand 25 cm above the rim: no contact
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(D.DemonstrationError, match=r"demonstration 'pinch' on 'matte_without_handle' does not "
                                                      r"hold in the lift test for any of its 1 placements"):
            D.author_demo(bad, FAST)


def test_five_types_on_four_training_objects_none_tested():
    from pacman_lab.oneshot_grasping.execution import test_object_poses

    assert tuple(s.name for s in D.DEMO_SPECS) == D.GRASP_TYPES
    train = D.training_objects()
    assert len(train) == 4
    poses = test_object_poses(train)
    assert len(poses) >= 40
    names = {n for n, _ in poses}
    assert not names & set(train)
    assert "cup" not in names and "plate" not in names  # the same scans as a training object / a stem


@pytest.fixture(scope="module")
def one_model(tmp_path_factory):
    """The power-tube grasp authored and learned (one type keeps the fixture quick)."""
    from pacman_lab.oneshot_grasping.execution import _hand, _load, cloud_features, to_model_q
    from pacman_lab.oneshot_grasping.models import learn_grasp
    from pacman_lab.oneshot_grasping.views import ViewSettings, capture

    spec = next(s for s in D.DEMO_SPECS if s.name == "power_tube")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        d = D.author_demo(spec, FAST)
    obj = _load(d.object)
    mesh = obj.mesh.copy()
    mesh.apply_transform(d.object_pose)
    rng = np.random.default_rng(0)
    c = mesh.bounds.mean(0)
    az = np.degrees(np.arctan2(d.wrist[1, 3] - c[1], d.wrist[0, 3] - c[0]))
    cl = capture(mesh, 7, rng, ViewSettings(azimuth0_deg=float(az)))
    fe = cloud_features(cl, rng)
    g = learn_grasp(d.name, _hand(), d.wrist, to_model_q(d.q), fe,
                    approach=[(T, to_model_q(q)) for T, q in d.approach[:-1]])
    path = tmp_path_factory.mktemp("a3") / "models.pkl"
    with open(path, "wb") as f:
        pickle.dump([g], f)
    return str(path)


def test_same_seed_same_trial_record(one_model):
    from pacman_lab.oneshot_grasping.execution import object_pose_trial

    p = Params.fast().replace(count_scale=0.02, n_steps=15)
    st = p.generation_settings(7)
    inp = {"object": "semi_transparent_without_handle", "flip": False, "views": 7, "seed": 5, "models": one_model,
           "settings": {k: (list(v) if isinstance(v, tuple) else v) for k, v in st.to_dict().items()},
           "physics": FAST.to_dict(), "max_reach_checks": 20, "max_features": 1500}
    a, b = object_pose_trial(dict(inp)), object_pose_trial(dict(inp))
    for r in (a, b):
        r.pop("timing")
        r.pop("duration_s")
    assert a == b
    assert a["n_candidates"] > 0 and a["type_rank"] == ["power_tube"]


@pytest.mark.slow
def test_fast_run_end_to_end(tmp_path):
    """The notebook's call: ``run(Params.fast())`` (about 3 minutes on 2 cores)."""
    from pacman_lab.core.report import split_checks
    from pacman_lab.oneshot_grasping import run

    res = run(Params.fast(), out=tmp_path, progress=False)
    inv, _ = split_checks(res.checks("fast"))
    assert all(inv.values()), {k: v for k, v in inv.items() if not v}
    assert {"Table 2: grasp success rates (ours beside the paper's)", "Table 3: first-choice grasp types"} <= set(res.tables())
    assert {"fig6_config_pca", "fig7_query_densities", "table2_bars"} <= set(res.figures())
    assert res.comparisons()
    assert len(res.records) == 2 * len(Params.fast().object_poses)
