"""Every number DR 4.2 reports, in one place, each with its section/table reference.

The chapters set these beside their own results; no other module retypes a paper number.
Values are ``PaperValue`` records; ranges are ``(min, max)`` tuples. Annexes without numeric
tables (A.4, A.5, A.6) hold the qualitative claims and stated parameters their text gives.
Section references are to the annex of ``DR4.2-grasp-acquisition-and-planning.md``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class PaperValue:
    """One reported number: ``value`` (a number, a ``(min, max)`` range or a string claim)."""

    value: Any
    ref: str
    unit: str = ""
    note: str = ""

    def __str__(self) -> str:  # for tables
        v = self.value
        if isinstance(v, tuple) and len(v) == 2:
            return f"{v[0]:g}-{v[1]:g}"
        if isinstance(v, float):
            return f"{v:g}"
        return str(v)


def _pv(value: Any, ref: str, unit: str = "", note: str = "") -> PaperValue:
    return PaperValue(value, ref, unit, note)


# --------------------------------------------------------------------------------------------
# A.1 Grasping with soft hands (Tables I and II, Sec. V-VI)
# --------------------------------------------------------------------------------------------
_T1 = "A.1 Table I"
_T2 = "A.1 Table II"
A1: dict[str, Any] = {
    "objects": ("cup", "pot", "colander", "plate"),
    "table1": {
        obj: {
            "successful_postures": _pv(sp, _T1, "postures"),
            "successful_points": _pv(pt, _T1, "points"),
            "clouds": _pv(cl, _T1, "clouds"),
            "best_cloud": _pv(bc, _T1, "stable grasps in the best cloud"),
        }
        for obj, (sp, pt, cl, bc) in {
            "cup": (30, 13, 8, 10),
            "pot": (138, 41, 16, 35),
            "colander": (21, 6, 2, 14),
            "plate": (112, 29, 10, 37),
        }.items()
    },
    "table2": {
        obj: {
            "cq_index": _pv(cq, _T2 + " (eq. 3)", "%"),
            "closure_index": _pv(ci, _T2 + " (eq. 4)", "%", "min-max over stable grasps"),
            "net_force": _pv(nf, _T2 + " (eq. 5)", "N", "min-max over stable grasps; palm forces not measured"),
        }
        for obj, (cq, ci, nf) in {
            "cup": (11.3, (40, 73), (1, 57)),
            "pot": (39.7, (48, 68), (2, 36)),
            "colander": (15.9, (54, 67), (11, 52)),
            "plate": (42.1, (57, 69), (6, 28)),
        }.items()
    },
    "protocol": {
        "random_points": _pv(50, "A.1 Sec. V", "points per object"),
        "rotations": _pv(8, "A.1 Sec. V", "rotations about the palm normal"),
        "first_stage_trials": _pv(400, "A.1 Sec. V", "palm configurations per object"),
        "palm_offset": _pv(0.005, "A.1 Sec. V", "m", "outside the surface along the outward normal"),
        "phase1_duration": _pv(3.0, "A.1 Sec. V", "s", "object on a support plane"),
        "phase2_duration": _pv(2.0, "A.1 Sec. V", "s", "support plane removed"),
        "neighbours_considered": _pv(40, "A.1 Sec. V", "closest mesh points"),
        "neighbours_chosen": _pv(10, "A.1 Sec. V", "of the 40 closest, at random"),
        "free_closure_time": _pv(2.0, "A.1 Sec. V", "s", "phase 1 is 'about one second longer' than free closure"),
    },
    "claims": {
        "best_postures_and_points": _pv("pot", "A.1 Sec. VI", note="most successful postures and points"),
        "best_cloud": _pv("plate", "A.1 Sec. VI", note="largest best cloud"),
        "best_cq": _pv("plate", "A.1 Sec. VI", note="highest CQ index"),
        "largest_net_force": _pv("colander", "A.1 Sec. VI", note="excessive torque for a light object"),
        "first_strategy": _pv(
            "many starts interpenetrate or are out of reach / eject the object",
            "A.1 Sec. V",
        ),
    },
}

# --------------------------------------------------------------------------------------------
# A.2 Grasp planning via bounding-box decomposition (Table I, Sec. III-IV)
# --------------------------------------------------------------------------------------------
_A2T1 = "A.2 Table I"
A2: dict[str, Any] = {
    "objects": ("colander", "cup", "plate", "pot", "kettle"),
    "table1": {
        obj: {
            "old_method": _pv(old, _A2T1, "%", "A.1 method, stable-grasp share"),
            "mvbb_method": _pv(new, _A2T1, "%", "MVBB method, stable-grasp share"),
        }
        for obj, (old, new) in {
            "colander": (5.25, 61.66),
            "cup": (7.5, 52.5),
            "plate": (28.0, 80.0),
            "pot": (34.5, 97.5),
            "average": (18.81, 77.61),
        }.items()
    },
    # The old-method average is the mean of its four rows; the MVBB average (77.61) is not the
    # mean of its four rows (72.915): it matches five objects if the kettle, simulated in Sec. IV
    # but absent from the table, scored about 96.4 %. Our tables say so.
    "implied_kettle_mvbb": _pv(round(5 * 77.61 - (61.66 + 52.5 + 80 + 97.5), 2), "A.2 Table I (implied)", "%",
                               "kettle share implied by the 5-object average"),
    "protocol": {
        "poses_per_box": _pv(40, "A.2 Sec. III-A", "random poses per box"),
        "boxes": _pv(5, "A.2 Sec. III-A", "first boxes considered"),
        "candidates": _pv(200, "A.2 Sec. III-A", "candidate poses per object"),
        "hand_offset": _pv(0.005, "A.2 Sec. III", "m", "hand frame outside the box along -z"),
        "hand_boxes": _pv(6, "A.2 Sec. III-A", "boxes approximating the hand (palm + 5 fingers)"),
    },
    "claims": {
        "mvbb_beats_old": _pv("MVBB beats the A.1 method on every object", "A.2 Table I"),
        "no_initial_collision": _pv("simulations never fail by an initial collision", "A.2 Sec. IV"),
        "kettle_grasped_by_handle_or_spout": _pv("the outermost box of the kettle is the handle or spout", "A.2 Sec. IV"),
    },
}

# --------------------------------------------------------------------------------------------
# A.3 One-shot learning of dexterous grasps (Tables 1-3, Sec. 5)
# --------------------------------------------------------------------------------------------
A3: dict[str, Any] = {
    "table1": {
        views: {
            "kernels": _pv(k, "A.3 Table 1"),
            "initial_candidates": _pv(ic, "A.3 Table 1"),
            "steps_K": _pv(500, "A.3 Table 1"),
            "selected_share": _pv(sel, "A.3 Table 1", "%"),
            "final_candidates": _pv(fc, "A.3 Table 1"),
            "temperatures": _pv((1.0, 0.1), "A.3 Table 1", note="(T_1, T_K)"),
        }
        for views, (k, ic, sel, fc) in {1: (5000, 50000, 10, 500), 7: (2000, 2500, 100, 2500)}.items()
    },
    "table2": {
        1: {
            "objects": _pv(45, "A.3 Table 2"),
            "first_success": _pv(35, "A.3 Table 2", note="77.8%"),
            "first_fail": _pv(10, "A.3 Table 2", note="22.2%"),
        },
        7: {
            "objects": _pv(45, "A.3 Table 2"),
            "first_success": _pv(38, "A.3 Table 2", note="84.4%"),
            "first_fail": _pv(7, "A.3 Table 2", note="15.6%"),
            "second_third_success": _pv(8, "A.3 Table 2", note="100%"),
            "first_or_second_success": _pv(43, "A.3 Table 2", note="95.6%"),
        },
    },
    "table3": {
        gtype: {7: _pv(v7, "A.3 Table 3"), 1: _pv(v1, "A.3 Table 3")}
        for gtype, (v7, v1) in {
            "pinch": (20, 20),
            "pinch_with_support": (20, 20),
            "handle": (3, 4),
            "power_box": (2, 0),
            "power_tube": (0, 1),
        }.items()
    },
    "timing": {
        "generation_1_view": _pv(23, "A.3 Sec. 5.2", "s"),
        "generation_7_views": _pv(12, "A.3 Sec. 5.2", "s"),
        "query_density_1_view": _pv(0.7, "A.3 Sec. 5.2", "s"),
        "query_density_7_views": _pv(0.23, "A.3 Sec. 5.2", "s"),
    },
    "protocol": {
        "grasp_types": _pv(("pinch_with_support", "power_box", "handle", "pinch", "power_tube"), "A.3 Fig. 8"),
        "training_objects": _pv(4, "A.3 Fig. 1", "objects", "five grasps on four objects: one carries two"),
        "training_views": _pv(7, "A.3 Sec. 5.1", "views"),
        "approach_poses": _pv(5, "A.3 Sec. 5.1", "poses", "hand recorded at five points of the final approach"),
        "test_objects": _pv(43, "A.3 Sec. 5", "objects", "45 object-poses: two objects in two poses"),
        "view_span": _pv(200, "A.3 Sec. 2", "deg", "views spanning up to about 200 degrees"),
        "hold_time": _pv(10, "A.3 Sec. 5.2", "s", "raise the object and hold it for 10 seconds"),
        "grasps_executed": _pv(98, "A.3 Sec. 5.2", "grasps", "90 of them first choices"),
        "all_grasps_7_views": _pv((46, 53), "A.3 Sec. 5.3", note="46 of 53 executed grasps held (86.7 %)"),
    },
    "claims": {
        "more_views_better": _pv("84.4 % first-choice success with 7 views, 77.8 % with 1", "A.3 Table 2, Sec. 7"),
        "simple_grasps_preferred": _pv("first choices mostly pinch and pinch with support (40 of 45)",
                                       "A.3 Table 3, Sec. 6"),
        "variety": _pv("several different grasp types generated for one object", "A.3 Sec. 6, Fig. 11"),
        "robust_to_pose": _pv("the same base grasp adapts to a re-oriented object (the funnel)", "A.3 Sec. 6"),
        "second_choice_rescues": _pv("in the 7-view condition the second-choice type always succeeded when tried",
                                     "A.3 Sec. 6, Table 2"),
        "one_view_slower": _pv("generation took 23 s with 1 view and 12 s with 7 views", "A.3 Sec. 5.2"),
    },
}

# --------------------------------------------------------------------------------------------
# A.4 Information-gain re-planning (Fig. 5: curves only, 45 trials, three strategies)
# --------------------------------------------------------------------------------------------
A4: dict[str, Any] = {
    "trials": _pv(45, "A.4 Sec. 5, Fig. 5", "trials", "each with a different initial pose density"),
    "views_per_condition": _pv((1, 3, 7), "A.4 Sec. 5", "views", "randomly selected from the 7 model views"),
    "model_views": _pv(7, "A.4 Sec. 5", "views", "the jug's model cloud"),
    "strategies": _pv(("ELEMENTARY", "MYCROFT", "IR3NE"), "A.4 Sec. 5"),
    "planner_samples": _pv(1000, "A.4 Sec. 4.4", "configurations", "dexterous trajectories up to 21 DoF"),
    "dof": _pv((20, 21), "A.4 Sec. 1/6 (20), Sec. 4/4.4 (21)", "DoF"),
    "claims": {
        "replanning_always_grasps": _pv("the sequential re-planning approaches always led to a grasp",
                                        "A.4 Sec. 5, Fig. 5 (top right per the caption)"),
        "elementary_often_fails": _pv("a single grasp attempt often fails in the presence of uncertainty",
                                      "A.4 Sec. 5"),
        "ir3ne_fewer_iterations": _pv("IR3NE requires fewer re-planning iterations to achieve a grasp",
                                      "A.4 Abstract, Sec. 5, Fig. 5 (top left per the caption)"),
        "ir3ne_better_localisation": _pv("IR3NE localises the object with a better (linear) accuracy",
                                         "A.4 Fig. 5 caption (bottom left)"),
        "rotational_error_may_grow": _pv("the rotational error seems to increase during the trials",
                                         "A.4 Sec. 5", note="low initial rotational uncertainty; first contact "
                                         "usually on one finger"),
        "mycroft_better_rotation": _pv("simple re-planning (MYCROFT) shows better performance on rotation",
                                       "A.4 Fig. 5 caption (bottom right)"),
    },
}

# --------------------------------------------------------------------------------------------
# A.5 soft-RRT* (Sec. VI, Figs 8-9: no numeric table)
# --------------------------------------------------------------------------------------------
A5: dict[str, Any] = {
    "system": {
        "dof_total": _pv(7, "A.5 Sec. VI", note="two 2-DoF fingers + planar object"),
        "planning_dim": _pv(4, "A.5 Sec. VI", note="finger joints only"),
    },
    "claims": {
        "epsilon_never_exceeded": _pv("the relaxation parameter epsilon is never overtaken", "A.5 Sec. VI, Fig. 8"),
        "obstacle_avoided": _pv("the hand avoids the spherical obstacle", "A.5 Sec. VI, Fig. 9"),
        "relaxing_beats_projecting": _pv(
            "relaxing the constraint is faster than projecting on it", "A.5 Sec. I/III"
        ),
    },
}

# --------------------------------------------------------------------------------------------
# A.6 Dual-arm handoff planning (Sec. IV-VI: experiments, no numeric table)
# --------------------------------------------------------------------------------------------
A6: dict[str, Any] = {
    "arc_weights": {
        "type1": _pv(1, "A.6 Sec. IV / original planner", note="same grasp, adjacent workspaces"),
        "type2": _pv(2, "A.6 Sec. IV / original planner", note="grasp transition in one workspace"),
    },
    "exchange_height": {
        "hand_to_hand": _pv(0.35, "A.6 Sec. IV-D / original planner", "m"),
        "table": _pv(0.06, "A.6 Sec. IV-D / original planner", "m"),
    },
    "experiment1": _pv(
        ("right top grasp", "carry to shared workspace", "aerial handoff to left bottom grasp", "place in left workspace"),
        "A.6 Sec. VI-B, Fig. 12",
    ),
    "experiment2": _pv(
        ("right side grasp", "carry to shared workspace, table side grasp", "left side grasp", "place in left workspace"),
        "A.6 Sec. VI-B, Fig. 13",
    ),
}

# --------------------------------------------------------------------------------------------
# A.7 Contact-implicit trajectory optimisation (Sec. VI)
# --------------------------------------------------------------------------------------------
A7: dict[str, Any] = {
    "task1": {
        "n": _pv(8810, "A.7 Sec. VI-A.1", "decision variables"),
        "N": _pv(180, "A.7 Sec. VI-A.1", "intervals"),
        "h": _pv(0.045, "A.7 Sec. VI-A.1", "s"),
        "T": _pv(8.0, "A.7 Sec. VI-A.1", "s"),
        "mu_s": _pv(2.0, "A.7 Sec. VI-A.1"),
        "model": _pv("penalty", "A.7 Sec. VI-A.1"),
    },
    "task2": {
        "n": _pv(7375, "A.7 Sec. VI-A.2", "decision variables"),
        "N": _pv(160, "A.7 Sec. VI-A.2", "intervals"),
        "h": _pv(0.030, "A.7 Sec. VI-A.2", "s"),
        "T": _pv(5.0, "A.7 Sec. VI-A.2", "s"),
        "rotation": _pv(180.0, "A.7 Sec. VI-A.2", "deg", "q_O from pi/2 to -pi/2"),
        "stage_dims": _pv(
            {"q": 7, "v": 7, "lambda_N": 8, "lambda_T": 16, "gamma": 8}, "A.7 Sec. VI-A.2", note="per time step"
        ),
        "model": _pv("time-stepping", "A.7 Sec. VI-A.2"),
    },
    "task3": {
        "n": _pv(12585, "A.7 Sec. VI-B", "decision variables"),
        "N": _pv(200, "A.7 Sec. VI-B", "intervals"),
        "h": _pv(0.030, "A.7 Sec. VI-B", "s"),
        "T": _pv(6.0, "A.7 Sec. VI-B", "s"),
        "mu_s": _pv(1.5, "A.7 Sec. VI-B"),
        "rotation": _pv(360.0, "A.7 Sec. VI-B", "deg"),
        "model": _pv("penalty", "A.7 Sec. VI-B"),
    },
}

ANNEXES = {"A.1": A1, "A.2": A2, "A.3": A3, "A.4": A4, "A.5": A5, "A.6": A6, "A.7": A7}


def iter_values(tree: Any = None, prefix: str = ""):
    """Yield ``(dotted_key, PaperValue)`` for every value in ``tree`` (default: all annexes)."""
    tree = ANNEXES if tree is None else tree
    if isinstance(tree, PaperValue):
        yield prefix, tree
    elif isinstance(tree, dict):
        for k, v in tree.items():
            yield from iter_values(v, f"{prefix}.{k}" if prefix else str(k))
