"""Chapter 1.2.6 (A.6): database, semantic graph, Dijkstra, conversions and execution.

``run(params)`` does, in the paper's order:

1. the example database of Fig. 4 (SQLite file), its graph (Fig. 5), two Dijkstra plans that
   show the captions of Fig. 7 (table avoided) and Fig. 8 (table used), each verified step by
   step against an independent uniform-cost search, and random databases against an
   independent breadth-first search;
2. the experiment database (Sec. VI-B): cylinder grasps from the A.1 trial harness,
   transitions from hand/hand and hand/table collision checks;
3. Experiments 1 and 2 (Sec. VI-B): Cartesian-to-semantic conversion of the start and goal
   poses, Dijkstra with IK-driven re-planning, exchange poses, OMPL RRT-Connect trajectories,
   and SAPIEN execution with the object carried by contact only; the outcome is measured;
4. beyond the paper: quality-aware arc costs and the execution monitor: a drop, or a run that
   ends with the object off its target, is seen; the plan is recomputed from the observed
   object pose and executed on in the same scene (``Params.recoveries`` re-places).
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pacman_lab.core.interface import ChapterParams, param
from pacman_lab.core.paper_values import A6
from pacman_lab.core.report import Comparison, to_jsonable
from pacman_lab.core.runcache import cached_run

from . import builders, conversion, database, graph, planner
from . import reference_search as rs
from .graph import ArcCosts, State

FIG7 = (State(builders.TABLE, 3, 3), State(builders.TABLE, 3, 1))  # upright, right -> left workspace
FIG8 = (State(builders.TABLE, 2, 3), State(builders.TABLE, 2, 1))  # lying, right -> left workspace

# Sec. VI-B: start in the right arm's workspace, goal in the left arm's "with a similar orientation"
EXPERIMENTS = {
    "exp1": {"kind": "bottom", "start": (-0.85, 0.33, 45.0), "goal": (-0.85, -0.33, 45.0),
             "paper": "A.6 Sec. VI-B, Fig. 12 (standing cylinder)"},
    "exp2": {"kind": "side", "start": (-0.85, 0.33, 90.0), "goal": (-0.85, -0.33, 90.0),
             "paper": "A.6 Sec. VI-B, Fig. 13 (cylinder lying on its side)"},
}


TOL_POSITION = 0.02  # m, our success tolerance on the final object position (the paper shows videos only)
TOL_ANGLE_DEG = 10.0  # deg, the same for the axis direction


def _open_loop(ex: dict) -> dict:
    """The run as the plan alone left it (the paper's open-loop execution), before any re-place:
    ``{"error_m", "angle_deg", "dropped", "success"}``."""
    recs = ex.get("recoveries") or []
    if not recs:
        return {"error_m": ex["position_error_m"], "angle_deg": ex["angle_error_deg"], "dropped": bool(ex.get("monitor_events")),
                "success": bool(ex["success"])}
    r = recs[0]
    return {"error_m": r["position_error_m"], "angle_deg": r["angle_error_deg"], "dropped": bool(r.get("after_drop")),
            "success": False}


def _replaces(ex: dict) -> str:
    """The monitor's re-places of a run, as text ("-" for none)."""
    recs = ex.get("recoveries") or []
    if not recs:
        return "-"
    start = ", ".join(f"{100 * r['position_error_m']:.1f}{' (dropped)' if r.get('after_drop') else ''}" for r in recs)
    failed = [r for r in recs if not isinstance(r.get("script"), dict)]
    return f"{len(recs)} (from {start} cm){'; ' + str(len(failed)) + ' not planned' if failed else ''}"


def _close_before_open(segments: list[dict]) -> bool:
    """Every hand-to-hand leg closes the receiving hand before the giving hand opens (Sec. IV-D)."""
    by_leg: dict = {}
    for k, sg in enumerate(segments):
        by_leg.setdefault(sg.get("leg"), []).append((k, sg))
    for segs in by_leg.values():
        closes = {sg["arm"]: k for k, sg in segs if sg["kind"] == "close"}
        for k, sg in segs:
            if sg["kind"] == "open" and sg.get("holder") is not None:  # another hand takes over
                if closes.get(sg["holder"], np.inf) > k:
                    return False
    return True


_EXPERIMENT_NAMES = "a tuple of " + ", ".join(repr(k) for k in EXPERIMENTS)


def _experiments(default: tuple, doc: str):
    return param(default, each=True, choices=tuple(EXPERIMENTS), text=_EXPERIMENT_NAMES, doc=doc)


def _flag(default: bool, doc: str):
    return param(default, choices=(False, True), doc=doc)


@dataclass(frozen=True)
class Params(ChapterParams):
    """Every knob of the chapter (A.6 Sec. IV-VI unless stated)."""

    seed: int = param(0, lo=0, doc="IK seed table, exchange poses and RRT-Connect (core.seeds)")
    type1_weight: float = param(1.0, lo=0.0, lo_open=True,
                                doc="arc weight, same grasp / adjacent workspaces (Sec. IV-A: 1)")
    type2_weight: float = param(2.0, lo=0.0, lo_open=True, doc="arc weight, grasp transition (Sec. IV-A: 2)")
    random_databases: int = param(200, lo=1, doc="random databases checked against breadth-first search")
    random_queries: int = param(10, lo=1, doc="start/target pairs per random database")
    azimuths_deg: tuple[float, ...] = param((90.0, 270.0, 0.0, 180.0), each=True, nonempty=True, lo=-360.0,
                                            hi=360.0, unit="deg", doc="hand grasp candidates about the cylinder's axis")
    plan_experiments: tuple[str, ...] = _experiments(("exp1", "exp2"), "Sec. VI-B experiments planned")
    execute_experiments: tuple[str, ...] = _experiments(("exp1", "exp2"), "of them, those executed in SAPIEN")
    ompl_time_limit: float = param(10.0, lo=0.0, lo_open=True, unit="s", doc="per RRT-Connect query")
    exec_dt: float = param(1.0 / 250.0, lo=0.0, lo_open=True, unit="s", doc="control period of the execution")
    joint_speed: float = param(0.8, lo=0.0, lo_open=True, unit="rad/s", doc="arm joint speed along planned paths")
    quality_weight: float = param(2.0, lo=0.0, doc="beyond the paper: extra cost (1 - Q) on entering a grasp")
    monitor_replan: bool = _flag(True, "with recoveries 0: still plan (only) from the observed pose after a drop")
    # beyond the paper: a run that ends off its target (TOL_POSITION, TOL_ANGLE_DEG) or stopped at
    # a drop is re-planned from the observed pose (``planner.plan(move_object=True)``) and executed
    recoveries: int = param(2, lo=0, doc="re-places in the same scene after an off-target end or a drop (0: off)")
    record_animation: bool = _flag(True, "record the meshcat animation of the executions")
    # The grasps and releases were tuned on the twin hand; A.1's single-joint hand changes the
    # synthesised grasps and fails both experiments (measured: Exp 1 31 cm, Exp 2 38 cm off)
    hand_sr_joints: str = param("twin", choices=("single", "twin"),
                                doc="Vito's SoftHands: twin SR joints (33) or single (19, A.1's model)")
    hand_joint_armature: float = param(0.0, lo=0.0, unit="kg m^2",
                                       doc="finger armature of the execution (ExecParams; tuned without)")
    # beyond the paper: the executions rerun with these seeds (IK seeds, exchange poses and
    # RRT-Connect change; the database does not), to show how often each ends within tolerance
    robustness_seeds: tuple[int, ...] = param((1, 2, 3, 4), each=True, lo=0,
                                              doc="seeds of the reruns (Results.robustness); (): none")
    robustness_experiments: tuple[str, ...] = _experiments(("exp1", "exp2"), "experiments rerun with those seeds")
    robustness_workers: int = param(2, lo=1, doc="processes running those reruns side by side")

    @classmethod
    def paper(cls) -> "Params":
        """Sec. IV-A weights 1/2; Sec. VI-B experiments 1 and 2, both executed."""
        return cls()

    @classmethod
    def fast(cls) -> "Params":
        """Same code path; fewer random databases and grasp azimuths (arm speeds as in paper mode)."""
        return cls(random_databases=25, azimuths_deg=(90.0, 270.0), ompl_time_limit=5.0, robustness_seeds=(1,),
                   robustness_experiments=("exp1",))


def resting(kind: str, x: float, y: float, yaw_deg: float, table_z: float) -> np.ndarray:
    """Object pose resting on the table in a table grasp ``kind`` at (x, y), yawed about z."""
    yaw = np.deg2rad(yaw_deg)
    T_tab = builders.frame([np.cos(yaw), np.sin(yaw), 0.0], [0, 0, 1.0], [x, y, table_z])
    return T_tab @ np.linalg.inv(builders.table_grasp_pose(kind))


@dataclass
class Results:
    params: Params
    fig4: dict = field(default_factory=dict)
    random_check: dict = field(default_factory=dict)
    experiment_db: dict = field(default_factory=dict)
    experiments: dict = field(default_factory=dict)
    quality: dict = field(default_factory=dict)
    robustness: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)
    _figs: dict = field(default_factory=dict, repr=False)
    _scenes: dict = field(default_factory=dict, repr=False)

    # ------------------------------------------------------------------ interface
    def to_dict(self) -> dict:
        return to_jsonable({"params": self.params, "fig4": self.fig4, "random_check": self.random_check,
                            "experiment_db": self.experiment_db, "experiments": self.experiments,
                            "quality": self.quality, "robustness": self.robustness, "timings": self.timings},
                           nonfinite="keep", drop_private=True)

    def comparisons(self) -> list[Comparison]:
        f4 = self.fig4
        rows = [
            Comparison("type-1 arc weight", A6["arc_weights"]["type1"], self.params.type1_weight),
            Comparison("type-2 arc weight", A6["arc_weights"]["type2"], self.params.type2_weight),
            Comparison("Fig. 4 graph: states / arcs", "21 states (Fig. 5)", f"{f4['nodes']} / {f4['arcs']}"),
            Comparison("Fig. 7: table avoided", "yes (caption)",
                       f"{'yes' if not f4['fig7']['uses_table'] else 'no'}: cost {f4['fig7']['cost']:g} vs "
                       f"{f4['fig7']['best_via_table']:g} through the table", ref="A.6 Fig. 7"),
            Comparison("Fig. 8: table used as the shortest", "yes (caption)",
                       f"{'yes' if f4['fig8']['uses_table'] else 'no'}: cost {f4['fig8']['cost']:g} vs "
                       f"{f4['fig8']['best_avoiding_table']:g} avoiding it", ref="A.6 Fig. 8"),
            Comparison("hand-to-hand exchange height", A6["exchange_height"]["hand_to_hand"],
                       conversion.EXCHANGE_Z_HANDOFF, note="above the table top"),
        ]
        for name, paper_key in (("exp1", "experiment1"), ("exp2", "experiment2")):
            e = self.experiments.get(name)
            if not e:
                continue
            ours = "; ".join(e.get("behaviour", [])) or e.get("error", "not planned")
            rows.append(Comparison(f"{name}: behaviour", "; ".join(A6[paper_key].value), ours, ref=A6[paper_key].ref))
            ex = e.get("execution")
            if ex:
                ol = _open_loop(ex)
                rows.append(Comparison(f"{name}: final object error, the plan alone (open loop, as in the paper)",
                                       "task achieved (videos)",
                                       f"{100 * ol['error_m']:.1f} cm, {ol['angle_deg']:.0f} deg"
                                       f"{', dropped' if ol['dropped'] else ''} ({'success' if ol['success'] else 'failed'})",
                                       note="tolerance 2 cm / 10 deg", ref=A6[paper_key].ref))
                if ex.get("recoveries"):
                    rows.append(Comparison(f"{name}: final object error after the monitor's re-places (beyond the paper)",
                                           "-", f"{100 * ex['position_error_m']:.1f} cm, {ex['angle_error_deg']:.0f} deg "
                                           f"({'success' if ex['success'] else 'failed'})",
                                           note=f"re-places: {_replaces(ex)}", ref=A6[paper_key].ref))
        return rows

    def tables(self) -> dict[str, str]:
        from pacman_lab.core.tables import markdown_table

        out = {}
        rows = []
        for name, e in self.experiments.items():
            rows.append([name, " -> ".join(e.get("plan_names", [])) or "-", e.get("replans", "-"),
                         f"{e.get('convert_time_s', float('nan')):.1f}", f"{e.get('script_time_s', float('nan')):.1f}",
                         (f"{100 * e['execution']['position_error_m']:.1f} cm / {e['execution']['angle_error_deg']:.0f} deg"
                          if e.get("execution") else "-"), _replaces(e["execution"]) if e.get("execution") else "-"])
        out["experiments"] = markdown_table(["experiment", "plan", "IK re-plans", "IK s", "OMPL s", "final error",
                                             "re-places (monitor)"], rows)
        leg_rows = [[name, l["leg"] + 1, l["step"], f"{100 * l['end_deviation_m']:.1f}", f"{100 * l['max_deviation_m']:.1f}",
                     "yes" if l["end_deviation_m"] <= TOL_POSITION else "no"]
                    for name, e in self.experiments.items() for l in (e.get("execution") or {}).get("legs", [])]
        out["legs"] = markdown_table(["experiment", "leg", "step", "object deviation at the end (cm)", "worst (cm)",
                                      f"<= {100 * TOL_POSITION:.0f} cm"], leg_rows)
        out["robustness"] = robustness_table(self.robustness)
        out["fig4_plans"] = markdown_table(
            ["figure", "start", "target", "plan", "cost", "independent check"],
            [[k, self.fig4[k]["start"], self.fig4[k]["target"], " -> ".join(self.fig4[k]["states"]), self.fig4[k]["cost"],
              "verified" if not self.fig4[k]["problems"] else "; ".join(self.fig4[k]["problems"])] for k in ("fig7", "fig8")])
        return out

    def figures(self) -> dict:
        return dict(self._figs)

    def scenes(self) -> dict[str, str]:
        return dict(self._scenes)

    def checks(self, mode: str) -> dict[str, bool]:
        f4 = self.fig4
        c = {
            "fig4 graph has 21 states": f4["nodes"] == 21,
            "fig7 plan verified step by step": not f4["fig7"]["problems"],
            "fig8 plan verified step by step": not f4["fig8"]["problems"],
            "fig7 avoids the table": not f4["fig7"]["uses_table"] and f4["fig7"]["best_via_table"] > f4["fig7"]["cost"],
            "fig8 uses the table as the shortest": f4["fig8"]["uses_table"] and f4["fig8"]["best_avoiding_table"] > f4["fig8"]["cost"],
            "random databases match BFS": self.random_check["mismatches"] == 0 and self.random_check["queries"] > 0,
            "validation errors raised": all(self.fig4["validation"].values()),
            "quality costs avoid the poor grasp": self.quality.get("avoided", False),
        }
        for name in self.params.plan_experiments:
            e = self.experiments.get(name, {})
            c[f"{name}: IK-feasible plan found"] = bool(e.get("plan_names"))
        if "exp1" in self.params.plan_experiments:
            # Sec. VI-B: right top grasp, aerial handoff in the shared workspace to a left bottom grasp
            names = self.experiments.get("exp1", {}).get("plan_names", [])
            c["exp1 plans the paper's aerial handoff (right top -> left bottom, shared workspace)"] = any(
                a.startswith("TopRightHand") and b.startswith("BottomLeftHand") and b.endswith("/Shared")
                for a, b in zip(names[:-1], names[1:]))
        if "exp2" in self.params.plan_experiments:
            c["exp2 uses the table as temporary support (Sec. VI-B)"] = self.experiments.get("exp2", {}).get("uses_table", False)
        for name in self.params.execute_experiments:
            e = self.experiments.get(name, {})
            ex = e.get("execution")
            c[f"{name}: executed in SAPIEN, outcome measured"] = bool(ex) and np.isfinite(ex["position_error_m"])
            if e.get("segments"):
                c[f"{name}: each handoff closes the second hand before the first opens"] = _close_before_open(e["segments"])
            if ex:
                # whether the physics carries the can is measured and reported, not assumed
                for leg in ex.get("legs", []):
                    c[f"measured: {name} leg {leg['leg'] + 1} ({leg['step']}): object {100 * leg['end_deviation_m']:.1f} cm "
                      f"off the planned pose (<= {100 * TOL_POSITION:.0f} cm)"] = leg["end_deviation_m"] <= TOL_POSITION
                c[f"measured: {name} final error {100 * ex['position_error_m']:.1f} cm, {ex['angle_error_deg']:.1f} deg "
                  f"(<= {100 * TOL_POSITION:.0f} cm, {TOL_ANGLE_DEG:.0f} deg)"] = bool(ex.get("success"))
        for name, sm in self.robustness.get("summary", {}).items():
            c[f"measured: {name} ends within {100 * TOL_POSITION:.0f} cm / {TOL_ANGLE_DEG:.0f} deg with every seed "
              f"({sm['within_tolerance']} of {sm['runs']})"] = sm["runs"] > 0 and sm["within_tolerance"] == sm["runs"]
        return c

    def discussion(self) -> str:
        f4, lines = self.fig4, []
        lines.append(
            f"**Fig. 4-8.** The Fig. 4 database gives {f4['nodes']} states and {f4['arcs']} arcs. Moving an upright "
            f"cylinder from the right to the left workspace costs {f4['fig7']['cost']:g} without the table and "
            f"{f4['fig7']['best_via_table']:g} through it, so Dijkstra avoids it (Fig. 7); moving a lying cylinder "
            f"costs {f4['fig8']['cost']:g} through the table and {f4['fig8']['best_avoiding_table']:g} without it "
            f"(Fig. 8), because Fig. 4 lists no transition between the two side grasps. Both plans were replayed "
            f"against an independent uniform-cost search, and {self.random_check['queries']} queries on "
            f"{self.random_check['databases']} random databases matched a breadth-first search "
            f"({self.random_check['mismatches']} mismatches).")
        d = self.experiment_db
        if d:
            n_stable = sum(1 for s in d["synthesis"] if s["status"] == "stable")
            lines.append(
                f"**Experiment database.** {d['grasps']} grasps, {d['transitions']} transitions "
                f"({d['hand_hand_kept']} hand-hand and {d['hand_table_kept']} hand-table pairs kept of "
                f"{d['pairs_checked']} checked). The A.1 trial harness held the cylinder in {n_stable} of "
                f"{len(d['synthesis'])} simulated trials; "
                + ("the grasps are the geometric candidates, with the trial's verdict as their quality (not the "
                   "paper's simulated synthesis, which kept only stable grasps)." if n_stable < len(d["synthesis"])
                   else "all candidates held."))
        for name, e in self.experiments.items():
            if "error" in e:
                lines.append(f"**{name}.** Not planned: {e['error']}")
                continue
            s = (f"**{name}.** Plan: {' -> '.join(e['plan_names'])} ({e['replans']} IK re-plans). "
                 f"{'The table is used as temporary support' if e['uses_table'] else 'No intermediate table'}.")
            if name == "exp1":
                s += (" The paper performed an aerial handoff here (right top grasp, left bottom grasp). As in "
                      "Fig. 4 (g6 has transitions to g1 but not to g3), a hand holding the cylinder by its bottom "
                      "face can put it down only on its top face; the cylinder being symmetric end over end, that "
                      "is the same physical target, so the goal is the cheaper of the two table states"
                      + (" and the plan is the paper's aerial handoff." if not e["uses_table"] else
                         "; the planner still went through the table."))
            ex = e.get("execution")
            if ex:
                ol = _open_loop(ex)
                if ex.get("recoveries"):
                    s += (f" In SAPIEN the plan alone left the cylinder {100 * ol['error_m']:.1f} cm and "
                          f"{ol['angle_deg']:.0f} deg from the target{' (dropped: the monitor stopped it)' if ol['dropped'] else ''}. "
                          f"The monitor then re-planned from the observed pose and re-placed it: "
                          + "; ".join(f"{k + 1}) from {100 * r['position_error_m']:.1f} cm"
                                      f"{' after a drop' if r.get('after_drop') else ''}, "
                                      + (" -> ".join(r["script"]["legs"]) if isinstance(r.get("script"), dict)
                                         else f"not planned ({r.get('script') or (e.get('recovery_plans') or ['-'])[-1]})")
                                      for k, r in enumerate(ex["recoveries"]))
                          + f". It ended {100 * ex['position_error_m']:.1f} cm and {ex['angle_error_deg']:.0f} deg "
                          f"from the target after {ex['segments_done']} of {ex['segments_total']} segments "
                          f"({'success' if ex['success'] else 'failure'}).")
                else:
                    s += (f" In SAPIEN the cylinder ended {100 * ex['position_error_m']:.1f} cm and "
                          f"{ex['angle_error_deg']:.0f} deg from the target after {ex['segments_done']} of "
                          f"{ex['segments_total']} segments ({'success' if ex['success'] else 'failure'}).")
                legs = ex.get("legs", [])
                if legs:
                    s += " Object deviation from the planned pose at the end of each leg: " + "; ".join(
                        f"{l['leg'] + 1}) {l['step']}: {100 * l['end_deviation_m']:.1f} cm (worst {100 * l['max_deviation_m']:.1f})"
                        for l in legs) + "."
                if ex["monitor_events"]:
                    ev = ex["monitor_events"][0]
                    s += (f" The monitor saw the object {100 * ev['deviation_m']:.0f} cm off the expected pose after "
                          f"segment {ev['segment']} ({ev['kind']}).")
                    rp = e.get("replan_from_observed")
                    if rp:
                        s += f" Re-planning from the observed pose: {rp}."
            lines.append(s)
        rb = self.robustness.get("summary", {})
        if rb:
            lines.append(
                "**Other seeds.** The seed sets the IK seed table, the exchange poses and RRT-Connect; the database "
                "stays. Over the seeds " + ", ".join(str(x) for x in sorted({r["seed"] for r in self.robustness["runs"]}))
                + ": " + "; ".join(f"{n} ends within tolerance in {sm['within_tolerance']} of {sm['runs']} runs "
                                   f"(median error {100 * sm['median_error_m']:.1f} cm; the plan alone, before the "
                                   f"monitor's re-places: {sm.get('open_loop_within', 0)} of {sm['runs']})"
                                   for n, sm in rb.items())
                + "; the robustness table lists each run.")
        lines.append(
            "**Differences.** Our table is centred in front of the robot (the table centre of the original database, CentroEPiaggio/grasp_db, leaves the "
            "original Left workspace off the table); the workspaces are narrowed to where both arms are dexterous. "
            "Object size and mass are ours (the paper gives none). Physical carrying depends on the SoftHand "
            "grasps holding the cylinder; where they do not, the execution fails and this is reported, not hidden. "
            "What made the left-hand legs fail before, found with probes: the planner had no floor (RRT swung the "
            "left forearm below the ground, where SAPIEN's ground stopped it); OMPL checked edges every 0.07 rad "
            "(7 cm at the hand); approaches were joint-space lines between IK branches; and exchange configurations "
            "on another IK branch than the carry's start, or on a joint limit, left no straight carry, lift or "
            "retreat, so the arm reconfigured with the can in hand and flung it. Now approaches, lifts, carries, "
            "put-downs and retreats are straight palm lines on one IK branch, found during the conversion, and a "
            "holding hand is placed through the database's measured in-hand pose; a hand that takes the can from "
            "the table shifts its approach onto the observed can, and a put-down goes on down until the can touches "
            "the table; before it goes down it is shifted by the can's observed offset in the hand (up to 2 cm off the "
            "database's in-hand pose), so that the can lands on the target. What moved the can most was the release "
            "on the table. The position-controlled arm ends the descent pressing the can onto the table (26 N, exp1), "
            "and as the synergy goes down the free index and little fingers swing in and pinch the can's sides with "
            "their abduction springs (about 4 N each, more than the can's weight at friction 1), so the retreat "
            "lifted or tipped it (traced, exp1; exp2: the right thumb pushes the lying can down and sideways). The "
            "opening of a put-down therefore yields: the palm first eases up until the table carries only the can's "
            f"weight, then moves a few mm along the opening fingers' horizontal push whenever it exceeds "
            f"{_release_yield_force()} N, the "
            "synergy ramp waiting meanwhile (exp1: 1.0 cm instead of 9.0 cm, with the fixed scripts). A retreat that "
            "sees the can come up with the hand still goes back down, shakes and tries again. The release stays "
            "sensitive: a 0.1 s longer settling after the carry brings the can tilted 18 deg in the hand and the "
            "opening tips it (10.6 cm). "
            "In Exp 2 the first put-down leaves the lying can yawed by about 12 deg, and the left side grasp (a "
            "grasp the A.1 trial rated 0.05: it drifted 3-6 cm there too), approached with a shift only, pushed it "
            "off while closing and lost it on the lift (34.9 cm final). The approach now turns with the can's "
            "observed yaw, and a put-down's descent turns the held lying can back onto the plan; Exp 2 then "
            "completes. What remains is the last release: opening on the lying can pushes it about 3.6 cm and "
            "turns it 10 deg. "
            f"Beyond the paper, the monitor closes the loop on the outcome (up to {self.params.recoveries} "
            "times per run): a run that ends off the target, or that it stopped at a drop (the robot then opens its "
            "hands and goes home), is re-planned from the observed pose and the re-place runs on in the same scene. "
            "The semantic state does not see where in its workspace the object lies, so a re-place onto the target "
            "from a few cm away is the cheapest cycle through a hand. Each re-place ends with a release again; for the "
            "lying can that release's push repeats in the palm frame (exp2, measured: 3.7 cm along +y and, with the "
            "palm turned round, 3.5 cm along -y, the same vector in the palm), so a hand that has put the can down "
            "before aims its next put-down short by the push it saw (`ExecParams.release_learning`). Measured in paper "
            "mode while building it: without that aim Exp 2's re-places ended 3.4-5.4 cm off; applied to the standing "
            "can as well, it tipped two of Exp 1's re-places, so it is used for the lying can only.")
        return "\n\n".join(lines)


def _plan_and_execute(name: str, snap, G, robot, params: Params, seed: int, execute: bool, record: bool, log):
    """One experiment of Sec. VI-B: Cartesian start/target to a Dijkstra plan (IK re-planning),
    RRT-Connect scripts and, if ``execute``, the SAPIEN run. Returns (record, ExecResult or None)."""
    from . import execution

    spec = EXPERIMENTS[name]
    e: dict = {}
    T_s = resting(spec["kind"], *spec["start"], robot.table_z)
    T_g = resting(spec["kind"], *spec["goal"], robot.table_z)
    try:
        s, g = conversion.cartesian_to_semantic(snap, T_s), conversion.cartesian_to_semantic(snap, T_g)
        # the cylinder is symmetric end over end: standing on its top face is the same
        # physical target as standing on its bottom face (Sec. VI-B, Exp. 1: the left
        # hand takes it from the bottom and puts it down "with a similar orientation",
        # which Fig. 4's transitions allow only onto the face the hand does not cover)
        g, T_g = _nearest_symmetric_goal(G, snap, s, g, T_g)
        t = time.perf_counter()
        cp = conversion.plan_and_convert(G, snap, robot, s, g, T_s, T_g, seed=seed, end_over_end=True)
    except (conversion.ConversionError, planner.NoPathError) as err:
        e["error"] = str(err)
        log(f"[A.6] {name}: {err}")
        return e, None
    e.update({"start": str(s), "goal": str(g), "convert_time_s": time.perf_counter() - t,
              "plan_states": [list(x) for x in cp.plan.states],
              "plan_names": [f"{snap.grasps[x.g].name}/{snap.workspaces[x.w].name}" for x in cp.plan.states],
              "cost": cp.plan.cost, "replans": cp.plan.replans,
              "removed_arcs": [[str(a), str(b)] for a, b in cp.plan.removed_arcs],
              "uses_table": cp.plan.uses_intermediate(builders.TABLE),
              "behaviour": _behaviour(snap, cp.plan.states),
              "exchanges": [ex.to_dict() for ex in cp.exchanges], "_cp": cp})
    log(f"[A.6] {name}: {' -> '.join(e['plan_names'])} ({cp.plan.replans} re-plans, {e['convert_time_s']:.1f} s)")
    if not execute:
        return e, None
    t = time.perf_counter()
    try:
        script = execution.build_script(snap, robot, cp, time_limit=params.ompl_time_limit, seed=seed)
    except execution.MotionPlanningError as err:
        e["script_error"] = str(err)
        log(f"[A.6] {name}: {err}")
        return e, None
    e["script_time_s"] = time.perf_counter() - t
    e["segments"] = [sg.to_dict() for sg in script.segments]
    log(f"[A.6] {name}: {len(script.segments)} segments from RRT-Connect in {e['script_time_s']:.1f} s")
    xp = execution.ExecParams(dt=params.exec_dt, joint_speed=params.joint_speed,
                              hand_joint_armature=params.hand_joint_armature, goal_tol=TOL_POSITION,
                              goal_tol_deg=TOL_ANGLE_DEG, recoveries=params.recoveries)

    def recover(T_obs):
        """A re-place from the observed pose onto the target (``Params.recoveries``)."""
        n = len(e.setdefault("recovery_plans", []))
        try:
            s2 = conversion.cartesian_to_semantic(snap, T_obs)
            cp2 = conversion.plan_and_convert(G, snap, robot, s2, g, T_obs, T_g, seed=seed + 1000 * (n + 1),
                                              end_over_end=True, move_object=True)
            sc = execution.build_script(snap, robot, cp2, time_limit=params.ompl_time_limit, seed=seed + 1000 * (n + 1))
        except (conversion.ConversionError, planner.NoPathError, execution.MotionPlanningError) as err:
            e["recovery_plans"].append(f"no re-place from the observed pose ({err})")
            log(f"[A.6] {name}: {e['recovery_plans'][-1]}")
            return None
        e["recovery_plans"].append(" -> ".join(f"{snap.grasps[x.g].name}/{snap.workspaces[x.w].name}"
                                               for x in cp2.plan.states))
        log(f"[A.6] {name}: re-place {n + 1} from {100 * np.linalg.norm(T_obs[:3, 3] - T_g[:3, 3]):.1f} cm off: "
            f"{e['recovery_plans'][-1]}")
        return sc

    r = execution.execute(script, robot, xp, record=record, recover=recover)
    e["execution"] = r.to_dict()
    e["_track"] = r.object_track
    return e, r


def robustness_table(robustness: dict) -> str:
    """Markdown table of ``Results.robustness``: one row per (experiment, seed) run."""
    from pacman_lab.core.tables import markdown_table

    return markdown_table(
        ["experiment", "seed", "plan", "final error", "segments", "re-places (monitor)",
         f"<= {100 * TOL_POSITION:.0f} cm / {TOL_ANGLE_DEG:.0f} deg"],
        [[r["experiment"], r["seed"], " -> ".join(r["plan_names"]) or r["error"] or "-",
          f"{100 * r['position_error_m']:.1f} cm / {r['angle_error_deg']:.0f} deg" if r["executed"]
          else f"not executed: {r['error']}" if r["error"] and r["plan_names"] else "-",
          f"{r['segments_done']} / {r['segments_total']}" if r["executed"] else "-", r.get("re_places", "-"),
          "yes" if r["success"] else "no"] for r in robustness.get("runs", [])])


def _robust_row(name: str, seed: int, e: dict) -> dict:
    ex = e.get("execution")
    return {"experiment": name, "seed": seed, "plan_names": e.get("plan_names", []),
            "error": e.get("error") or e.get("script_error"), "executed": bool(ex),
            "position_error_m": ex["position_error_m"] if ex else float("nan"),
            "angle_error_deg": ex["angle_error_deg"] if ex else float("nan"),
            "segments_done": ex["segments_done"] if ex else 0, "segments_total": ex["segments_total"] if ex else 0,
            "success": bool(ex and ex["success"]), "re_places": _replaces(ex) if ex else "-",
            "open_loop_success": bool(ex and _open_loop(ex)["success"])}


def _robust_job(job: tuple) -> dict:
    """One rerun of ``_robustness`` (top level: it runs in a worker process)."""
    from .robot import VitoPlanner

    name, sd, db_path, params = job
    snap = database.load(db_path)
    G = graph.build_graph(snap, ArcCosts(params.type1_weight, params.type2_weight))
    robot = VitoPlanner(seed=sd, sr_joints=params.hand_sr_joints)
    e, _ = _plan_and_execute(name, snap, G, robot, params, sd, True, False, lambda *a, **k: None)
    return _robust_row(name, sd, e)


def _robustness(db_path: Path, params: Params, experiments: dict, progress: bool) -> dict:
    """Beyond the paper: the experiments of ``params.robustness_experiments`` rerun with each of
    ``params.robustness_seeds`` (see there) on the experiment database at ``db_path``, in up to
    ``params.robustness_workers`` processes; the main run counts as its seed's run."""
    from tqdm.auto import tqdm

    from pacman_lab.sim.batch import map_in_processes

    # the main run counts as its seed's run when it tried to execute the experiment (a plan or
    # script that failed there counts as a failed run, as for the other seeds); else it is rerun
    tried = [n for n in params.robustness_experiments if n in params.execute_experiments and n in experiments]
    runs = [_robust_row(name, params.seed, experiments[name]) for name in tried]
    jobs = [(name, sd, db_path, params) for name in params.robustness_experiments
            for sd in dict.fromkeys((params.seed, *params.robustness_seeds)) if not (sd == params.seed and name in tried)]
    for row in tqdm(map_in_processes(_robust_job, jobs, params.robustness_workers), total=len(jobs),
                    desc="[A.6] other seeds", disable=not progress or not jobs):
        runs.append(row)
    runs.sort(key=lambda r: (r["experiment"], r["seed"]))
    summary = {}
    for name in params.robustness_experiments:
        rows = [r for r in runs if r["experiment"] == name]
        errs = [r["position_error_m"] for r in rows if r["executed"]]
        summary[name] = {"runs": len(rows), "within_tolerance": sum(r["success"] for r in rows),
                         "open_loop_within": sum(r.get("open_loop_success", False) for r in rows),
                         "median_error_m": float(np.median(errs)) if errs else float("nan")}
    return {"runs": runs, "summary": summary}


def _release_yield_force() -> str:
    from .execution import ExecParams

    return f"{ExecParams().release_yield_force:g}"


# ------------------------------------------------------------------------------------------
def _fig4_part(costs: ArcCosts, tmpdir: Path) -> tuple[dict, object]:
    """Figs 4-8: the example database, its graph, the two Dijkstra plans (each verified step by
    step) and the database's validation errors. Returns (record, the database snapshot)."""
    path = builders.build_fig4(tmpdir / "fig4.sqlite")
    snap = database.load(path)
    G = graph.build_graph(snap, costs)
    f4 = {"nodes": G.number_of_nodes(), "arcs": G.number_of_edges(), "db_counts": database.Database.open(path).counts()}
    for key, (s, t) in (("fig7", FIG7), ("fig8", FIG8)):
        p = planner.plan(G, s, t)
        d0 = rs.uniform_cost(snap, s, costs)
        via = min([c + rs.uniform_cost(snap, x, costs).get(t, np.inf) for x, c in d0.items()
                   if x.e == builders.TABLE and x not in (s, t)] or [np.inf])
        H = G.copy()
        H.remove_nodes_from([x for x in G if x.e == builders.TABLE and x not in (s, t)])
        try:
            avoid = planner.plan(H, s, t).cost
        except planner.NoPathError:
            avoid = float("inf")
        f4[key] = {"start": str(s), "target": str(t), "states": [str(x) for x in p.states], "cost": p.cost,
                   "uses_table": p.uses_intermediate(builders.TABLE), "best_via_table": float(via),
                   "best_avoiding_table": float(avoid), "problems": rs.check_plan_stepwise(snap, p.states, p.cost, costs),
                   "_plan": p}
    # validation: the three error classes of the issue
    v = {}
    db = database.Database()
    db.add_object(1, "cylinder")
    db.add_end_effector(1, "Table", False)
    for label, fn in (("unknown id", lambda: db.add_grasp(database.Grasp(1, 1, 9, "x", (builders.pose_vec(np.eye(4)),), (), builders.pose_vec(np.eye(4))))),
                      ("missing grasp in transition", lambda: db.add_transition(1, 2)),
                      ("unknown workspace", lambda: db.add_reachability(1, [7]))):
        try:
            fn()
            v[label] = False
        except database.DatabaseError:
            v[label] = True
    db.close()
    f4["validation"] = v
    return f4, snap


def _random_part(params: Params, costs: ArcCosts) -> dict:
    rng = np.random.default_rng(params.seed)
    q = mism = 0
    t0 = time.perf_counter()
    for _ in range(params.random_databases):
        snap = builders.random_snapshot(rng, n_workspaces=int(rng.integers(2, 7)), n_end_effectors=int(rng.integers(2, 5)))
        G = graph.build_graph(snap, costs)
        nodes = sorted(G.nodes)
        for _ in range(params.random_queries):
            s, t = (nodes[i] for i in rng.integers(0, len(nodes), 2))
            ref = rs.bfs_cost(snap, s, t, costs)
            try:
                got = planner.plan(G, s, t).cost
            except planner.NoPathError:
                got = None
            q += 1
            mism += int(got != ref)
    return {"databases": params.random_databases, "queries": q, "mismatches": mism,
            "time_s": time.perf_counter() - t0}


def _quality_part(snap) -> dict:
    """Beyond the paper: a poor-quality table top grasp (g1) of the Fig. 4 database ``snap`` is
    avoided in the Fig. 8 tie."""
    import dataclasses

    db = dataclasses.replace(snap, grasps=dict(snap.grasps))
    db.grasps[1] = dataclasses.replace(db.grasps[1], quality=0.1)
    costs = ArcCosts(quality=2.0)
    p = planner.plan(graph.build_graph(db, costs), *FIG8)
    return {"plan": [str(s) for s in p.states], "cost": p.cost,
            "avoided": all(s.g != 1 for s in p.states[1:-1]) and not rs.check_plan_stepwise(db, p.states, p.cost, costs)}


def _behaviour(db, plan_states) -> list[str]:
    out = []
    for st in conversion.simplify(plan_states):
        a, b = db.grasps[st.src.g], db.grasps[st.dst.g]
        if st.kind == "move":
            out.append(f"{db.end_effectors[st.src.e].name} carries to {db.workspaces[st.dst.w].name}")
        else:
            out.append(f"{b.name} takes it from {a.name} in {db.workspaces[st.dst.w].name}")
    return out


def _nearest_symmetric_goal(G, snap, s, g, T_g):
    """The goal state (and object frame) of least plan cost among the table grasps that give
    the same physical pose of the end-over-end symmetric cylinder (``experiment_db.FLIP``)."""
    from .experiment_db import FLIP

    T_alt = T_g @ np.linalg.inv(FLIP)
    try:
        g_alt = conversion.cartesian_to_semantic(snap, T_alt)
    except conversion.ConversionError:
        return g, T_g
    costs = []
    for cand, T in ((g, T_g), (g_alt, T_alt)):
        try:
            costs.append((planner.plan(G, s, cand).cost, cand.g != g.g, cand, T))
        except planner.NoPathError:
            pass
    if not costs:
        return g, T_g
    _, _, cand, T = min(costs, key=lambda c: c[:2])
    return cand, T


@cached_run("handoff_planning")
def run(params: Params, out: Path | None = None, progress: bool = True) -> Results:
    import tempfile

    from . import experiment_db
    from .robot import VitoPlanner

    t_all = time.perf_counter()
    timings, experiments, scenes = {}, {}, {}
    costs = ArcCosts(params.type1_weight, params.type2_weight)
    log = print if progress else (lambda *a, **k: None)
    with tempfile.TemporaryDirectory() as td:
        tmp = Path(out) if out is not None else Path(td)
        tmp.mkdir(parents=True, exist_ok=True)
        t = time.perf_counter()
        fig4, snap4 = _fig4_part(costs, tmp)
        random_check = _random_part(params, costs)
        quality = _quality_part(snap4)
        timings["fig4_and_random_s"] = time.perf_counter() - t
        log(f"[A.6] Fig. 4-8 done; random databases: {random_check['mismatches']} mismatches "
            f"in {random_check['queries']} queries")

        # experiment database
        t = time.perf_counter()
        dbp = experiment_db.ExperimentDBParams(azimuths=tuple(np.deg2rad(a) for a in params.azimuths_deg),
                                               sr_joints=params.hand_sr_joints)
        db_path, rep = experiment_db.build_experiment_db(tmp / "experiment.sqlite", dbp, progress=progress)
        snap = database.load(db_path)
        experiment_db_rec = {"grasps": len(snap.grasps), "transitions": len(snap.transitions),
                             **{k: v for k, v in rep.items() if k != "rejected"},
                             "rejected": [list(r) for r in rep["rejected"]]}
        timings["experiment_db_s"] = time.perf_counter() - t
        log(f"[A.6] experiment database: {len(snap.grasps)} grasps, {len(snap.transitions)} transitions")

        robot = VitoPlanner(seed=params.seed, sr_joints=params.hand_sr_joints)
        G = graph.build_graph(snap, costs)
        for name in params.plan_experiments:
            e, r = _plan_and_execute(name, snap, G, robot, params, params.seed, name in params.execute_experiments,
                                     params.record_animation, log)
            experiments[name] = e
            if r is None:
                continue
            if r.html:
                scenes[name] = r.html
            log(f"[A.6] {name}: object {100 * r.position_error:.1f} cm / {np.rad2deg(r.angle_error):.0f} deg from target "
                f"({'success' if r.success else 'failure'}), {r.sim_time:.0f} s simulated in {r.wall_time:.0f} s")
            if r.monitor_events and params.monitor_replan and not r.recoveries:
                # plan only (re-places off): the re-plan from the first drop's observed pose
                T_obs = np.asarray(r.monitor_events[0]["observed"], float)
                cp = e["_cp"]
                try:
                    s2 = conversion.cartesian_to_semantic(snap, T_obs)
                    p2 = conversion.plan_and_convert(G, snap, robot, s2, cp.plan.states[-1], T_obs, cp.T_goal,
                                                     seed=params.seed, end_over_end=True)
                    e["replan_from_observed"] = f"{s2} -> " + " -> ".join(
                        f"{snap.grasps[x.g].name}/{snap.workspaces[x.w].name}" for x in p2.plan.states[1:])
                except (conversion.ConversionError, planner.NoPathError) as err:
                    e["replan_from_observed"] = f"no plan from the observed pose ({err})"
                log(f"[A.6] {name}: monitor re-plan: {e['replan_from_observed']}")
        t = time.perf_counter()
        robustness = _robustness(db_path, params, experiments, progress)
        timings["robustness_s"] = time.perf_counter() - t
    timings["total_s"] = time.perf_counter() - t_all
    res = Results(params=params, fig4=fig4, random_check=random_check, experiment_db=experiment_db_rec,
                  experiments=experiments, quality=quality, robustness=robustness, timings=timings,
                  _figs=_make_figures(snap4, fig4, snap, experiments), _scenes=scenes)
    if out is not None:
        # a record to read: whatever JSON cannot hold is written as its text
        Path(out, "handoff_results.json").write_text(json.dumps(res.to_dict(), indent=1, default=str))
    return res


def _make_figures(snap, fig4: dict, snapx, experiments: dict) -> dict:
    """The figures of a run: Fig. 5 (the Fig. 4 database ``snap``), Figs 7-8 (its plans in
    ``fig4``), each experiment's plan on the experiment database ``snapx`` and its object track."""
    import matplotlib.pyplot as plt

    figs = {}
    G = graph.build_graph(snap)
    fig, ax = plt.subplots(figsize=(9, 6))
    graph.draw_graph(G, snap, ax=ax, title="Fig. 5: graph of the Fig. 4 database")
    figs["fig5_graph"] = fig
    for key, cap in (("fig7", "Fig. 7: Dijkstra, the table avoided"), ("fig8", "Fig. 8: Dijkstra, the table used")):
        p = fig4[key]["_plan"]
        fig, ax = plt.subplots(figsize=(9, 6))
        graph.draw_graph(G, snap, ax=ax, path=p.states, endpoints=(p.states[0], p.states[-1]), title=cap)
        figs[f"{key}_plan"] = fig
    if snapx is not None:
        Gx = graph.build_graph(snapx)
        for name, e in experiments.items():
            if "_cp" not in e:
                continue
            p = e["_cp"].plan
            fig, ax = plt.subplots(figsize=(11, 8))
            graph.draw_graph(Gx, snapx, ax=ax, path=p.states, endpoints=(p.states[0], p.states[-1]),
                             title=f"{name}: semantic plan on the experiment database")
            figs[f"{name}_plan"] = fig
            tr = e.get("_track")
            if tr:
                a = np.array(tr)
                fig, ax = plt.subplots(figsize=(6, 3.5))
                for k, lab in ((1, "x"), (2, "y"), (3, "z")):
                    ax.plot(a[:, 0], a[:, k], label=lab)
                T_g = e["_cp"].T_goal
                for k, c in ((0, "C0"), (1, "C1"), (2, "C2")):
                    ax.axhline(T_g[k, 3], color=c, ls=":", lw=0.8)
                ax.set_xlabel("simulated time (s)")
                ax.set_ylabel("object position (m)")
                ax.set_title(f"{name}: cylinder in SAPIEN (dotted: target)")
                ax.legend()
                figs[f"{name}_object_track"] = fig
    return figs
