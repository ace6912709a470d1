"""Chapter 1.2.3 (A.3): one-shot learning and generation of dexterous grasps, the experiment.

Pipeline (A.3 Sec. 5):

1. **Training** (Sec. 5.1): the five grasps of Fig. 8 are authored on four PaCMan scans in SAPIEN
   (:mod:`.demos`: no human demonstrator here) and each must hold in the lift test; seven views
   of each training object give its cloud and features; ``models.learn_grasp`` turns each
   demonstration into a grasp model (contact models + hand-configuration model).
2. **Testing** (Sec. 5.2): every scan not used in training (ten also turned over: 42
   object-poses), under 1 and 7 views, through :func:`.execution.object_pose_trial` via
   ``sim.batch.run_batch`` (resumable): generation with Table 1's settings, ranking by Eq. (26),
   pruning (table collisions, LWR reachability), the first-ranked grasp executed in SAPIEN, and
   in the 7-view condition the best grasp of the next-best type when the first fails.
3. **Results** beside Tables 2 and 3, Fig. 6 (weighted PCA of the training configurations with
   the transferred grasps) and Fig. 7 (two query densities on one object), with a meshcat
   gallery of successes and failures.
"""
from __future__ import annotations

import pickle
import time
import warnings
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pacman_lab.core.interface import ChapterParams, param
from pacman_lab.core.runcache import cached_run
from pacman_lab.core.seeds import DEFAULT_SEED
from pacman_lab.core.seeds import rng as seeded_rng

from .demos import DEMO_SPECS, GRASP_TYPES, Demonstration, author_demo, training_objects

NAME = "oneshot_grasping"
FIRST_TYPES = ("pinch", "pinch_with_support")  # the paper's dominant first choices (Table 3)

__all__ = ["NAME", "Params", "Results", "run", "train", "FIRST_TYPES"]


def _known_object(name) -> bool:
    from pacman_lab.objects import known_names

    return isinstance(name, str) and name in known_names()


def _pose_list_ok(v) -> bool:
    try:
        return all(_known_object(n) and isinstance(f, bool) for n, f in v)
    except (TypeError, ValueError):
        return False


@dataclass(frozen=True)
class Params(ChapterParams):
    """Every knob of the A.3 experiment (Sec. 5 unless stated)."""

    object_poses: tuple = param((), check=_pose_list_ok, text="a tuple of (known object name, turned over) pairs",
                                doc="test object-poses; empty: every scan not used in training, plus the "
                                    "second poses (42, execution.test_object_poses)")
    views: tuple = param((1, 7), each=True, choices=(1, 7), nonempty=True, doc="viewing conditions (Sec. 5.2)")
    training_views: int = param(7, lo=1, hi=7, doc="views of each training object (Sec. 5.1: seven)")
    count_scale: float = param(1.0, lo=0.0, hi=1.0, lo_open=True,
                               doc="multiplies Table 1's kernel and candidate counts (fast mode only shrinks them)")
    n_steps: int = param(500, lo=1, doc="simulated-annealing steps K (Table 1: 500)")
    selection_steps_1view: tuple = param((1, 50), each=True, lo=1, doc="Table 1, 1 view: selection at steps 1 and 50")
    max_features: int = param(4000, lo=100, doc="object features kept per cloud (ours: bounds the query-density cost)")
    hold_time: float = param(10.0, lo=0.0, unit="s", doc="Sec. 5.2: 'raise the object and hold it for 10 seconds'")
    demo_hold_time: float = param(2.0, lo=0.0, unit="s",
                                  doc="hold time of the demonstrations' lift test (ours: 2 s; the power-box grasp "
                                      "on the 0.46 kg container slips out before 10 s, the other four hold 10 s)")
    second_choice: bool = param(True, choices=(True, False), doc="7 views: try the next-best type when the first fails")
    max_reach_checks: int = param(200, lo=1, doc="ranked candidates checked for LWR reachability before giving up")
    fig7_object: str = param("kettle", check=_known_object, text="a name known to pacman_lab.objects", doc="the query object of Fig. 7 (the paper's 'query kettle')")
    fig7_type: str = param("pinch_with_support", choices=GRASP_TYPES, doc="Fig. 7: a pinch-with-support grasp")
    gallery_size: int = param(3, lo=0, doc="successes and failures each in the meshcat gallery")
    workers: int = param(2, lo=1, hi=16, doc="processes for the trials")
    seed: int = param(DEFAULT_SEED, lo=0, doc="root of every random stream")

    @classmethod
    def paper(cls) -> "Params":
        """Table 1's counts, 42 object-poses, 1 and 7 views, 10 s hold."""
        return cls()

    @classmethod
    def fast(cls) -> "Params":
        """Same code path: three object-poses (one turned over), ~1/25 of Table 1's counts,
        60 SA steps, a 2 s hold."""
        return cls(object_poses=(("kettle", False), ("funnel_small", False), ("funnel_small", True)),
                   count_scale=0.04, n_steps=60, selection_steps_1view=(1, 10), max_features=2500,
                   hold_time=2.0, max_reach_checks=60, gallery_size=1)

    def generation_settings(self, views: int):
        """``GenerationSettings.table1_1view()`` / ``table1_7views()`` with the counts scaled."""
        from .inference import GenerationSettings

        base = GenerationSettings.table1_1view() if views == 1 else GenerationSettings.table1_7views()
        kw = dict(n_kernels=max(50, int(round(base.n_kernels * self.count_scale))),
                  n_initial=max(25, int(round(base.n_initial * self.count_scale))), n_steps=self.n_steps)
        if views == 1:
            kw["selection_steps"] = tuple(s for s in self.selection_steps_1view if s <= self.n_steps)
        return base.replace(**kw)

    def physics(self, hold_time: float | None = None):
        from pacman_lab.sim.dexterous import HandPhysics

        return HandPhysics(hold_time=self.hold_time if hold_time is None else hold_time)


# ----------------------------------------------------------------------------- training
def _author(args):
    spec_name, hold, seed = args
    from pacman_lab.sim.dexterous import HandPhysics

    spec = next(s for s in DEMO_SPECS if s.name == spec_name)
    return author_demo(spec, HandPhysics(hold_time=hold), seed=seed)


def train(params: Params, progress: bool = False) -> dict:
    """Author the five demonstrations, take the training views, learn the grasp models.

    Returns ``{"demos": [Demonstration], "models": [GraspModel], "clouds": {object: Cloud},
    "features": {object: SurfaceFeatures}, "seconds": {...}}``. Raises
    :class:`.demos.DemonstrationError` naming a grasp that does not hold.
    """
    from pacman_lab.sim.batch import map_in_processes

    from .execution import _hand, cloud_features, to_model_q
    from .models import learn_grasp
    from .views import ViewSettings, capture

    t0 = time.perf_counter()
    jobs = [(s.name, params.demo_hold_time, params.seed) for s in DEMO_SPECS]
    demos: list[Demonstration] = list(map_in_processes(_author, jobs, params.workers))
    t_demo = time.perf_counter() - t0
    hand = _hand()
    clouds, feats, models = {}, {}, []
    for d in demos:
        key = (d.object, bool(np.allclose(d.object_pose[:3, :3], np.eye(3))))
        if key not in clouds:
            from .execution import _load

            obj = _load(d.object)
            mesh_w = obj.mesh.copy()
            mesh_w.apply_transform(d.object_pose)
            rng = seeded_rng(params.seed, "training", d.object)
            # the training views are taken around the side the demonstration grasps (Fig. 8's clouds
            # cover the grasped side): the arc is centred on the wrist's azimuth about the object
            c = mesh_w.bounds.mean(axis=0)
            az = np.degrees(np.arctan2(d.wrist[1, 3] - c[1], d.wrist[0, 3] - c[0]))
            clouds[key] = capture(mesh_w, params.training_views, rng, ViewSettings(azimuth0_deg=float(az)))
            feats[key] = cloud_features(clouds[key], rng)  # all of them: Eq. (11) counts features near a link
        approach = [(T, to_model_q(q)) for T, q in d.approach[:-1]]  # pre-grasp ... just before the grasp
        models.append(learn_grasp(d.name, hand, d.wrist, to_model_q(d.q), feats[key], approach=approach,
                                  rng=seeded_rng(params.seed, "learn", d.name)))
    return {"demos": demos, "models": models, "clouds": {k[0]: v for k, v in clouds.items()},
            "features": {k[0]: v for k, v in feats.items()},
            "seconds": {"demonstrations": t_demo, "learning": time.perf_counter() - t0 - t_demo}}


# ----------------------------------------------------------------------------- results
@dataclass
class Results:
    params: Params
    records: list  # run_batch records of object_pose_trial
    demos: list  # summaries of the demonstrations
    models: list = field(default_factory=list)  # GraspModel (not serialised)
    fig7: dict = field(default_factory=dict)  # query-density samples for Fig. 7
    training: dict = field(default_factory=dict)  # training clouds' summaries
    seconds: dict = field(default_factory=dict)

    # ---------------------------------------------------------------- derived
    def ok(self, views: int | None = None) -> list[dict]:
        """The finished trials' results (``run_batch`` keeps ``outcome`` beside ``metrics``)."""
        return [dict(r["metrics"], outcome=r["outcome"]) for r in self.records if r["status"] == "ok"
                and (views is None or r["metrics"]["views"] == views)]

    def failed_records(self) -> list[dict]:
        return [r for r in self.records if r["status"] != "ok"]

    def table2(self) -> dict:
        out = {}
        for v in self.params.views:
            ms = self.ok(v)
            n = len(ms)
            s1 = sum(bool(m["success_first"]) for m in ms)
            second = [m for m in ms if m.get("second") is not None]
            rescued = sum(bool(m["success_second"]) for m in second)
            either = sum(bool(m["success_first"]) or bool(m.get("success_second")) for m in ms)
            out[v] = {"n": n, "first_success": s1, "first_fail": n - s1,
                      "first_rate": 100.0 * s1 / n if n else None,
                      "second_tried": len(second), "second_success": rescued,
                      "either": either, "either_rate": 100.0 * either / n if n else None,
                      "no_reachable": sum(m.get("first") is None for m in ms)}
        return out

    def table3(self) -> dict:
        out = {}
        for v in self.params.views:
            c = Counter(m["first"]["type"] for m in self.ok(v) if m.get("first"))
            out[v] = {t: c.get(t, 0) for t in GRASP_TYPES}
        return out

    def timing(self) -> dict:
        out = {}
        for v in self.params.views:
            ms = self.ok(v)
            g = [m["timing"]["generation_s"] for m in ms]
            q = [m["timing"]["query_density_s"] for m in ms if m["timing"]["query_density_s"] is not None]
            out[v] = {"generation_s": float(np.mean(g)) if g else None, "query_density_s": float(np.mean(q)) if q else None,
                      "coverage": float(np.mean([m["coverage"] for m in ms])) if ms else None,
                      "n_points": float(np.mean([m["n_points"] for m in ms])) if ms else None}
        return out

    def variety(self) -> dict:
        """Distinct grasp types among each object-pose's five best candidates (7 views, else 1)."""
        v = 7 if 7 in self.params.views else self.params.views[0]
        return {f"{m['object']}{' (turned over)' if m['flip'] else ''}": len({c["type"] for c in m["top"]})
                for m in self.ok(v)}

    def reorientation(self) -> list[dict]:
        """Objects presented in two poses: their first-choice types per condition."""
        out = []
        for v in self.params.views:
            ms = {(m["object"], m["flip"]): m for m in self.ok(v)}
            for (name, flip), m in ms.items():
                if flip and (name, False) in ms:
                    a, b = ms[(name, False)], m
                    out.append({"object": name, "views": v,
                                "upright": a["first"]["type"] if a.get("first") else None,
                                "turned_over": b["first"]["type"] if b.get("first") else None,
                                "success": (a["success_first"], b["success_first"])})
        return out

    # ---------------------------------------------------------------- interface
    def to_dict(self) -> dict:
        from pacman_lab.core.report import to_jsonable

        recs = []
        for r in self.records:  # meshcat frames stay in the trial cache, not in the summary
            r = dict(r)
            m = dict(r.get("metrics", {}))
            for k in ("first", "second"):
                if m.get(k):
                    m[k] = dict(m[k], trial={kk: vv for kk, vv in m[k]["trial"].items() if kk != "frames"})
            r["metrics"] = m
            recs.append(r)
        return to_jsonable({"params": self.params.to_dict(), "table2": self.table2(), "table3": self.table3(),
                            "timing": self.timing(), "variety": self.variety(), "reorientation": self.reorientation(),
                            "demos": self.demos, "training": self.training, "seconds": self.seconds,
                            "records": recs})

    def comparisons(self) -> list:
        from pacman_lab.core.paper_values import A3
        from pacman_lab.core.report import Comparison

        t2, t3, tm = self.table2(), self.table3(), self.timing()
        out = []
        P2 = A3["table2"]
        for v in self.params.views:
            row, p = t2[v], P2[v]
            if not row["n"]:
                continue
            rate = row["first_rate"]
            prate = 100.0 * p["first_success"].value / p["objects"].value
            out.append(Comparison(f"{v} view{'s' if v > 1 else ''}: first-choice successes", p["first_success"],
                                  row["first_success"], note=f"of {row['n']} object-poses ({rate:.1f} %; paper "
                                  f"{prate:.1f} % of {p['objects'].value}); verdict: "
                                  + _verdict_rate(rate, prate, row["n"])))
        if 7 in t2 and t2[7]["n"]:
            row, p = t2[7], P2[7]
            out.append(Comparison("7 views: 2nd/3rd-choice successes (of those tried)", p["second_third_success"],
                                  f"{row['second_success']} of {row['second_tried']}",
                                  note="verdict: " + ("not comparable: no second choice was needed or reachable"
                                                      if not row["second_tried"] else
                                                      "trend only: the paper's 8 of 8 includes 3 retries of grasps "
                                                      "that had already succeeded; ours retries failures only")))
            out.append(Comparison("7 views: first or second choice succeeded", p["first_or_second_success"],
                                  row["either"], note=f"of {row['n']} ({row['either_rate']:.1f} %; paper 95.6 %); "
                                  "verdict: " + _verdict_rate(row["either_rate"], 95.6, row["n"])))
        P3 = A3["table3"]
        for v in self.params.views:
            n = sum(t3[v].values())
            if not n:
                continue
            for t in GRASP_TYPES:
                share, pshare = 100.0 * t3[v][t] / n, 100.0 * P3[t][v].value / 45
                out.append(Comparison(f"{v} view{'s' if v > 1 else ''}: first choices of type {t}", P3[t][v], t3[v][t],
                                      note=f"{share:.0f} % of {n} (paper {pshare:.0f} % of 45); verdict: "
                                      + _verdict_share(share, pshare, n)))
        T = A3["timing"]
        for v, kg, kq in ((1, "generation_1_view", "query_density_1_view"), (7, "generation_7_views", "query_density_7_views")):
            if v in tm and tm[v]["generation_s"] is not None:
                out.append(Comparison(f"{v} view{'s' if v > 1 else ''}: grasp generation time", T[kg],
                                      round(tm[v]["generation_s"], 2),
                                      note=f"count_scale {self.params.count_scale:g}; verdict: not comparable in "
                                      "absolute terms (C++ on a 4-core i7 vs numpy on 2 shared cores); the 1-vs-7 "
                                      "ratio is a claim check"))
                if tm[v]["query_density_s"] is not None:
                    out.append(Comparison(f"{v} view{'s' if v > 1 else ''}: query-density time (all types)", T[kq],
                                          round(tm[v]["query_density_s"], 3),
                                          note="verdict: not comparable in absolute terms (same reason)"))
        return out

    def tables(self) -> dict:
        from pacman_lab.core.paper_values import A3
        from pacman_lab.core.tables import markdown_table

        t2, t3, tm = self.table2(), self.table3(), self.timing()
        f = lambda x: "-" if x is None else f"{x:.1f}"  # noqa: E731
        rows = []
        for v in self.params.views:
            r, p = t2[v], A3["table2"][v]
            rows.append([v, r["n"], f"{r['first_success']} ({f(r['first_rate'])} %)", p["first_success"].value,
                         r["first_fail"], p["first_fail"].value,
                         f"{r['second_success']} of {r['second_tried']}" if v == 7 else "n/a",
                         p["second_third_success"].value if v == 7 else "n/a",
                         f"{r['either']} ({f(r['either_rate'])} %)" if v == 7 else "n/a",
                         p["first_or_second_success"].value if v == 7 else "n/a", r["no_reachable"]])
        T2 = markdown_table(["views", "object-poses", "1st ok (ours)", "1st ok (paper)", "1st fail (ours)",
                             "1st fail (paper)", "2nd/3rd ok (ours)", "(paper)", "1st or 2nd ok (ours)", "(paper)",
                             "no reachable grasp"], rows)
        T3 = markdown_table(["grasp type"] + [f"{v} view{'s' if v > 1 else ''} ours" for v in self.params.views]
                            + [f"{v} view{'s' if v > 1 else ''} paper" for v in self.params.views],
                            [[t] + [t3[v][t] for v in self.params.views] + [A3["table3"][t][v].value for v in self.params.views]
                             for t in GRASP_TYPES])
        orows = []
        for r in self.records:
            m = dict(r["metrics"], outcome=r["outcome"]) if r["status"] == "ok" else r["inputs"]
            if r["status"] != "ok":
                orows.append([m["object"], "over" if m["flip"] else "up", m["views"], "-", "-", "-", "-",
                              f"failed: {r['reason']}"])
                continue
            fi, se = m.get("first"), m.get("second")
            orows.append([m["object"], "over" if m["flip"] else "up", m["views"], m["n_points"], f"{100 * m['coverage']:.0f}",
                          (fi["type"] + f" (rank {fi['rank']})") if fi else "-",
                          m["outcome"], (se["type"] + ": " + se["trial"]["outcome"]) if se else ""])
        T4 = markdown_table(["object", "pose", "views", "cloud points", "coverage %", "1st choice", "outcome",
                             "2nd choice"], orows)
        drows = [[d["name"], d["object"], d["offset"], len(d["tried"]), ", ".join(l.replace("dlr_", "") for l in d["contact_links"]),
                  d["n_contact_models"], f"{d['rise'] * 100:.1f}"] for d in self.demos]
        T5 = markdown_table(["grasp type", "training object", "placement offset (m)", "placements rejected",
                             "links touching after the hold", "contact models N_M", "object rise cm"], drows)
        trows = [[v, f(tm[v]["n_points"]), f(100 * tm[v]["coverage"]) if tm[v]["coverage"] is not None else "-",
                  f"{tm[v]['generation_s']:.2f}" if tm[v]["generation_s"] is not None else "-",
                  f"{tm[v]['query_density_s']:.3f}" if tm[v]["query_density_s"] is not None else "-"]
                 for v in self.params.views]
        T6 = markdown_table(["views", "mean cloud points", "mean coverage %", "generation s", "query densities s"], trows)
        return {"Table 2: grasp success rates (ours beside the paper's)": T2,
                "Table 3: first-choice grasp types": T3,
                "Training grasps (authored demonstrations)": T5,
                "Clouds and timings": T6,
                "Every object-pose": T4}

    def figures(self) -> dict:
        from . import figures as F

        figs = {"table2_bars": F.table2_bars(self)}
        if self.models:
            figs["fig6_config_pca"] = F.fig6(self)
        if self.fig7:
            figs["fig7_query_densities"] = F.fig7(self)
        return figs

    def scenes(self) -> dict:
        from . import figures as F

        return F.gallery(self)

    def checks(self, mode: str) -> dict:
        t2, t3, tm = self.table2(), self.table3(), self.timing()
        ms = self.ok()
        firsts = [m["first"] for m in ms if m.get("first")]
        c = {
            "every object-pose trial finished (none failed)": not self.failed_records(),
            "every demonstration held in the lift test": all(d["held"] for d in self.demos),
            "five grasp types were learned": len(self.demos) == 5 and len({d["name"] for d in self.demos}) == 5,
            "every first choice is one of the five learned types": all(f["type"] in GRASP_TYPES for f in firsts),
            "a second choice is only tried with 7 views after a failed first choice": all(
                m.get("second") is None or (m["views"] == 7 and not m["success_first"]) for m in ms),
            "a second choice is of another type than the first": all(
                m.get("second") is None or m["second"]["type"] != m["first"]["type"] for m in ms),
            "7 views recover more of the surface than 1 view": (
                tm.get(7, {}).get("coverage") is None or tm.get(1, {}).get("coverage") is None
                or tm[7]["coverage"] > tm[1]["coverage"]),
        }
        if mode == "paper":
            c["measured: at least 40 object-poses under each condition"] = all(t2[v]["n"] >= 40 for v in self.params.views)
        if 1 in t2 and 7 in t2 and t2[1]["n"] and t2[7]["n"]:
            c["claim: 7 views give at least the first-choice success rate of 1 view (Table 2)"] = (
                t2[7]["first_rate"] >= t2[1]["first_rate"])
            if tm[1]["generation_s"] is not None and tm[7]["generation_s"] is not None:
                c["claim: generation is slower with 1 view than with 7 views (Sec. 5.2: 23 s vs 12 s)"] = (
                    tm[1]["generation_s"] > tm[7]["generation_s"])
        for v in self.params.views:
            n = sum(t3[v].values())
            if n:
                c[f"claim: first choices are dominated by pinch and pinch-with-support, {v} view(s) (Table 3: 40 of 45)"] = (
                    sum(t3[v][t] for t in FIRST_TYPES) > n / 2)
        var = self.variety()
        if var:
            c["claim: several distinct grasp types among an object's best candidates (Sec. 6, Fig. 11), "
              "for most object-poses"] = sum(k >= 2 for k in var.values()) > len(var) / 2
        ro = self.reorientation()
        if ro:
            c["claim: the same grasp type adapts to a re-oriented object (Sec. 6: the funnel), for some object"] = any(
                r["upright"] is not None and r["upright"] == r["turned_over"] for r in ro)
        if 7 in t2 and t2[7]["second_tried"]:
            c["claim: in the 7-view condition a second choice rescues failed first choices (Table 2)"] = (
                t2[7]["second_success"] > 0)
        return c

    def discussion(self) -> str:
        from pacman_lab.core.paper_values import A3

        t2, t3, tm = self.table2(), self.table3(), self.timing()
        L = []
        for v in self.params.views:
            r = t2[v]
            if not r["n"]:
                continue
            outs = Counter(m["outcome"] for m in self.ok(v))
            L.append(f"- **{v} view{'s' if v > 1 else ''}.** {r['first_success']} of {r['n']} first choices held "
                     f"({r['first_rate']:.1f} %; paper {A3['table2'][v]['first_success'].value} of 45); outcomes: "
                     + ", ".join(f"{k} {n}" for k, n in outs.most_common())
                     + f". Mean cloud {tm[v]['n_points']:.0f} points, coverage {100 * tm[v]['coverage']:.0f} % "
                     f"of the scan's surface.")
        if 7 in t2 and t2[7]["n"]:
            r = t2[7]
            L.append(f"- **Second choices (7 views).** {r['second_tried']} tried after a failed first choice, "
                     f"{r['second_success']} held; first or second choice held for {r['either']} of {r['n']}.")
        for v in self.params.views:
            n = sum(t3[v].values())
            if n:
                top = ", ".join(f"{t} {k}" for t, k in sorted(t3[v].items(), key=lambda kv: -kv[1]) if k)
                L.append(f"- **First-choice types, {v} view{'s' if v > 1 else ''}:** {top}.")
        ro = self.reorientation()
        if ro:
            L.append("- **Re-oriented objects:** " + "; ".join(
                f"{r['object']} ({r['views']} views): {r['upright']} upright, {r['turned_over']} turned over"
                for r in ro) + ".")
        if tm.get(1, {}).get("generation_s") and tm.get(7, {}).get("generation_s"):
            L.append(f"- **Timing.** Generation {tm[1]['generation_s']:.1f} s (1 view) and {tm[7]['generation_s']:.1f} s "
                     f"(7 views) at count_scale {self.params.count_scale:g}, ratio "
                     f"{tm[1]['generation_s'] / tm[7]['generation_s']:.2f} (paper 23 / 12 = 1.92).")
        L.append("- **Where we differ from the paper.** The demonstrations are authored in SAPIEN (demos.py), "
                 f"not kinesthetic, and checked with a {self.params.demo_hold_time:g} s hold (the test grasps: "
                 f"{self.params.hold_time:g} s); the four training objects are PaCMan scans chosen for the grasp types; the test "
                 "objects are the remaining scans, some also turned over (the paper: 43 real objects, two in two "
                 "poses); the hand is a floating, impedance-driven DLR-HIT-II-like model whose reachability is "
                 "checked by LWR inverse kinematics; objects collide through surface-patch hulls; masses follow "
                 "the object catalogue (scans: areal density), friction "
                 f"{self.params.physics().friction:g}. Absolute success rates depend on these choices and on the "
                 "stand-in physics, so Table 2 is compared by trend, not value.")
        fr = self.failed_records()
        if fr:
            L.append(f"- **Failed trials:** {len(fr)} (" + "; ".join(f"{r['inputs']['object']}: {r['reason']}"
                                                                      for r in fr[:5]) + ").")
        return "\n".join(L)


MIN_N = 10  # fewer object-poses than this: a rate or share is not compared (fast mode)


def _verdict_rate(ours: float | None, paper: float, n: int) -> str:
    """Reproduced when within two binomial standard errors of the paper's rate at our n."""
    if ours is None or n < MIN_N:
        return f"not comparable (n = {n} object-poses, fewer than {MIN_N})"
    se = 100.0 * np.sqrt(max(paper / 100 * (1 - paper / 100), 1e-4) / n)
    d = ours - paper
    if abs(d) <= 2 * se:
        return f"reproduced within 2 standard errors ({2 * se:.1f} points at n = {n})"
    return f"contradicted: {d:+.1f} points, beyond 2 standard errors ({2 * se:.1f} at n = {n})"


def _verdict_share(ours: float, paper: float, n: int) -> str:
    if n < MIN_N:
        return f"not comparable (n = {n} first choices, fewer than {MIN_N})"
    se = 100.0 * np.sqrt(max(paper / 100 * (1 - paper / 100), 0.02 * 0.98) / n)
    d = ours - paper
    if abs(d) <= 2 * se:
        return f"reproduced within 2 standard errors ({2 * se:.0f} points at n = {n})"
    return (("trend only" if (ours > 0) == (paper > 0) else "contradicted")
            + f": {d:+.0f} points (2 standard errors {2 * se:.0f} at n = {n})")


# ----------------------------------------------------------------------------- run
def _demo_summary(d: Demonstration, model) -> dict:
    return {"name": d.name, "object": d.object, "offset": list(d.offset), "tried": [[list(o), w] for o, w in d.tried],
            "held": bool(d.trial["success"]), "rise": d.trial["rise"], "contact_links": d.trial["contact_links"],
            "n_contact_models": model.n_q if model is not None else None,
            "contact_model_links": model.links if model is not None else [],
            "wrist": d.wrist.tolist(), "q": d.q.tolist(), "object_pose": d.object_pose.tolist()}


def _fig7_data(params: Params, tr: dict) -> dict:
    """Two query densities (Eq. 21) of ``fig7_type`` on the 7-view cloud of ``fig7_object``."""
    from .execution import _load, cloud_features, object_pose
    from .inference import query_density
    from .views import capture

    model = next(m for m in tr["models"] if m.name == params.fig7_type)
    links = sorted(model.contacts, key=lambda l: -model.contacts[l].n_features)[:2]
    obj = _load(params.fig7_object)
    T = object_pose(obj, False)
    mesh = obj.mesh.copy()
    mesh.apply_transform(T)
    rng = seeded_rng(params.seed, "fig7")
    cl = capture(mesh, 7, rng)
    feats = cloud_features(cl, rng, params.max_features)
    st = params.generation_settings(7)
    out = {"object": params.fig7_object, "type": params.fig7_type, "cloud": cl.points[::2].tolist(), "links": {}}
    for l in links:
        qd = query_density(model.contacts[l], feats, st.n_kernels, rng, st)
        S = qd.sample(min(600, st.n_kernels), rng)
        out["links"][l] = {"positions": S[:, :3, 3].tolist(), "n_features": model.contacts[l].n_features,
                           "seconds": qd.seconds}
    return out


@cached_run(NAME)
def run(params: Params | None = None, out: Path | None = None, progress: bool = True) -> Results:
    """Train, test every object-pose under every viewing condition, collect the results."""
    from pacman_lab.core.modes import output_dir
    from pacman_lab.sim.batch import run_batch

    from .execution import object_pose_trial, test_object_poses

    params = params or Params.paper()
    out = Path(out) if out is not None else output_dir(NAME, "fast" if params.count_scale < 1 else "paper")
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tr = train(params, progress)
    models_path = out / "grasp_models.pkl"
    with open(models_path, "wb") as f:
        pickle.dump(tr["models"], f)
    demos = [_demo_summary(d, m) for d, m in zip(tr["demos"], tr["models"])]
    poses = list(params.object_poses) or test_object_poses(training_objects())
    inputs = []
    for name, flip in poses:
        for v in params.views:
            st = params.generation_settings(v)
            inputs.append({"key": f"{name}|{'over' if flip else 'up'}|{v}", "object": name, "flip": bool(flip),
                           "views": int(v), "seed": int(params.seed), "models": str(models_path),
                           "settings": {k: (list(x) if isinstance(x, tuple) else x) for k, x in st.to_dict().items()},
                           "physics": params.physics().to_dict(), "max_reach_checks": params.max_reach_checks,
                           "second_choice": bool(params.second_choice), "max_features": params.max_features,
                           "record": True})
    t1 = time.perf_counter()
    records = run_batch(object_pose_trial, inputs, out / "trials.jsonl", workers=params.workers,
                        desc="A.3 object-poses", progress=progress)
    t2 = time.perf_counter()
    fig7 = _fig7_data(params, tr) if params.fig7_object else {}
    training = {o: {"n_points": len(c), "coverage": c.coverage, "n_features": len(tr["features"][o])}
                for o, c in tr["clouds"].items()}
    res = Results(params=params, records=records, demos=demos, models=tr["models"], fig7=fig7, training=training,
                  seconds={"training": t1 - t0, "trials": t2 - t1, "total": time.perf_counter() - t0, **tr["seconds"]})
    return res
