"""Every parameter of every chapter has a valid range, checked at construction.

The walk covers each registered chapter's ``Params``, the parameter sets nested in its fields'
defaults (A.1's ``PhysicsParams``) and those a chapter builds from its own (A.6's ``ExecParams``):
every field is set out of its range in turn and must raise ``ValueError`` with the text
``"<Class>.<field> = <value>: must be <range>"``. A field declared without a range fails here.
"""
from __future__ import annotations

import dataclasses

import pytest

from pacman_lab.core.chapters import CHAPTERS
from pacman_lab.core.interface import ChapterParams, ParamGroup, Range, check_range, param_groups

#: Parameter sets a chapter constructs from its Params rather than holding as a field.
BUILT_FROM_PARAMS = {"handoff_planning": ("pacman_lab.handoff_planning.execution", "ExecParams")}


def _groups(chapter) -> list[type]:
    import importlib

    groups = param_groups(chapter.load().Params)
    if chapter.name in BUILT_FROM_PARAMS:
        mod, name = BUILT_FROM_PARAMS[chapter.name]
        groups.append(getattr(importlib.import_module(mod), name))
    return groups


def _fields():
    seen, out = set(), []
    for ch in CHAPTERS:
        for g in _groups(ch):
            for f in dataclasses.fields(g):
                if (g, f.name) not in seen:
                    seen.add((g, f.name))
                    out.append(pytest.param(g, f, id=f"{ch.name}:{g.__name__}.{f.name}"))
    return out


def _bad_value(rng: Range):
    """A value outside ``rng``: past a bound, off the choices, or what a predicate rejects."""
    if rng.each:
        return (_bad_value(dataclasses.replace(rng, each=False, nonempty=False)),)
    if rng.choices is not None or rng.check is not None:
        return "__not_a_valid_value__"
    if rng.lo is not None:
        return int(rng.lo) - 1 if rng.integer else rng.lo - 1.0
    if rng.hi is not None:
        return int(rng.hi) + 1 if rng.integer else rng.hi + 1.0
    if rng.integer:
        return 0.5
    raise AssertionError(f"{rng} admits every value: give the field a range")


FIELDS = _fields()


@pytest.mark.parametrize("group, f", FIELDS)
def test_every_field_has_a_range_and_a_meaning(group, f):
    rng = f.metadata.get("range")
    assert isinstance(rng, Range), f"{group.__name__}.{f.name} is declared without param(...)"
    assert f.metadata.get("doc"), f"{group.__name__}.{f.name} has no one-line meaning (doc=...)"
    # a range that admits anything is no range
    assert rng.lo is not None or rng.hi is not None or rng.choices is not None or rng.check is not None


@pytest.mark.parametrize("group, f", FIELDS)
def test_out_of_range_value_is_named_with_its_range(group, f):
    rng = f.metadata["range"]
    default = group()
    assert rng.ok(getattr(default, f.name)), "the default itself must be in range"
    bad = _bad_value(rng)
    want = f"{group.__name__}.{f.name} = {bad!r}: must be {rng.describe()}"
    with pytest.raises(ValueError) as err:
        dataclasses.replace(default, **{f.name: bad})
    assert str(err.value) == want


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda c: c.name)
def test_paper_and_fast_construct_in_range(chapter):
    P = chapter.load().Params
    for p in (P.paper(), P.fast()):
        assert isinstance(p, ChapterParams)
        p.validate()  # the scales themselves pass every rule
    nested = [type(getattr(P.fast(), f.name)) for f in dataclasses.fields(P)
              if isinstance(getattr(P.fast(), f.name), ParamGroup)]
    assert set(nested) <= set(param_groups(P))


# the inputs the chapters used to accept silently, with the exact message each now raises
KNOWN_BAD = [
    ("box_grasping", {"n_candidates": -5}, "Params.n_candidates = -5: must be an integer in [1, inf)"),
    ("box_grasping", {"n_boxes": -1}, "Params.n_boxes = -1: must be an integer in [1, inf)"),
    ("box_grasping", {"a1_rot": -2}, "Params.a1_rot = -2: must be an integer in [1, inf)"),
    ("box_grasping", {"n_points": -10}, "Params.n_points = -10: must be an integer in [4, inf)"),
    ("softhand_grasping", {"n_points": -10}, "Params.n_points = -10: must be an integer in [1, inf)"),
    ("softhand_grasping", {"objects": ("cup", "teapot")},
     "Params.objects = ('cup', 'teapot'): must be a non-empty tuple of known object names "
     "(pacman_lab.objects.known_names())"),
    ("softhand_grasping", {"neighbours_choose": 41},
     "Params.neighbours_choose = 41: must be at most neighbours_k = 40 (drawn among them)"),
    ("soft_rrt", {"planners": ("rrt",)},
     "Params.planners = ('rrt',): must be a non-empty tuple of 'soft-RRT*', 'soft-RRT* (uniform)', "
     "'projection RRT*', 'ompl-RRT*', 'ompl-projected-RRT*', 'ompl-atlas-RRT*'"),
    ("handoff_planning", {"robustness_experiments": ("exp9",)},
     "Params.robustness_experiments = ('exp9',): must be a tuple of 'exp1', 'exp2'"),
    ("contact_optimisation", {"max_wall_time": 0.0},
     "Params.max_wall_time = 0.0: must be a number in (0.0, inf) or None"),
]


@pytest.mark.parametrize("name, change, message", KNOWN_BAD, ids=[f"{n}:{next(iter(c))}" for n, c, _ in KNOWN_BAD])
def test_known_bad_inputs_raise(name, change, message):
    from pacman_lab.core.chapters import by_name

    P = by_name(name).load().Params
    with pytest.raises(ValueError) as err:
        P.fast().replace(**change)
    assert str(err.value) == message


@pytest.mark.parametrize("change, message", [
    ({"phase1": -1}, "PhysicsParams.phase1 = -1: must be a number in (0.0, inf)"),
    ({"object_mass": 0.0}, "PhysicsParams.object_mass = 0.0: must be a number in (0.0, inf) or None"),
    ({"object_mass": -0.3}, "PhysicsParams.object_mass = -0.3: must be a number in (0.0, inf) or None"),
    ({"finger_mass_scale": 0.0}, "PhysicsParams.finger_mass_scale = 0.0: must be a number in (0.0, inf)"),
    ({"friction": -0.1}, "PhysicsParams.friction = -0.1: must be a number in [0.0, inf)"),
    ({"speed_tol": -0.02}, "PhysicsParams.speed_tol = -0.02: must be a number in (0.0, inf)"),
    ({"sr_joints": "triple"}, "PhysicsParams.sr_joints = 'triple': must be one of 'single', 'twin'"),
])
def test_physics_params_reject_bad_values(change, message):
    from pacman_lab.softhand_grasping import PhysicsParams

    with pytest.raises(ValueError) as err:
        PhysicsParams(**change)
    assert str(err.value) == message
    assert PhysicsParams(object_mass=None).object_mass is None  # None: the object's declared mass


def test_physics_sr_joint_choices_are_the_hand_models():
    import dataclasses as dc

    from pacman_lab.robots.softhand import SR_JOINTS
    from pacman_lab.softhand_grasping import PhysicsParams

    f = next(f for f in dc.fields(PhysicsParams) if f.name == "sr_joints")
    assert set(f.metadata["range"].choices) == set(SR_JOINTS)


def test_exec_params_cross_rule():
    from pacman_lab.handoff_planning.execution import ExecParams

    with pytest.raises(ValueError) as err:
        ExecParams(regrasp_tol=0.06)
    assert str(err.value) == ("ExecParams.regrasp_tol = 0.06: must be at most regrasp_max = 0.05 "
                              "(the shifted approaches lie between them)")


def test_range_descriptions_and_checks():
    assert Range(lo=0.0, lo_open=True).describe() == "a number in (0.0, inf)"
    assert Range(lo=1, integer=True).describe() == "an integer in [1, inf)"
    assert Range(lo=0.0, hi=1.0, none_ok=True).describe() == "a number in [0.0, 1.0] or None"
    assert Range(lo=0.0, each=True, nonempty=True).describe() == "a non-empty sequence, each a number in [0.0, inf)"
    r = Range(lo=1, integer=True)
    assert r.ok(3) and not r.ok(2.5) and not r.ok(True) and not r.ok("3") and not r.ok(0)
    assert not Range(lo=0.0).ok(float("nan"))
    assert Range(lo=0.0, none_ok=True).ok(None) and not Range(lo=0.0).ok(None)
    e = Range(choices=("a", "b"), each=True, nonempty=True)
    assert e.ok(("a",)) and not e.ok(()) and not e.ok("ab") and not e.ok(("a", "c"))
    with pytest.raises(ValueError) as err:
        check_range("P", "x", -1, Range(lo=0.0))
    assert str(err.value) == "P.x = -1: must be a number in [0.0, inf)"
