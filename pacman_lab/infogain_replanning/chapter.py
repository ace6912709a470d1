"""Chapter 1.2.4 (annex A.4): tactile information-gain re-planning (IR3ne) - Params, run, Results.

Story (the annex's order): the jug's model cloud from 7 depth views and the target grasp on it
(chapter A.3's generator); per trial, 1, 3 or 7 of the views of the displaced jug, the
stochastic model fit and the particle belief (Sec. 1, 5); the three strategies from the same
belief, executed in SAPIEN until the grasp or the iteration cap (Sec. 3.3-3.4, 4); Fig. 5's four
charts against model coverage; Fig. 4's sequence as a meshcat animation; the annex's claims
checked, not assumed.

Fig. 5's image is lost. Its caption and the text disagree on which chart is which (the text puts
success top left and rotation bottom left, the caption iterations top left, success top right,
linear error bottom left, rotational error bottom right); our figure follows the caption.
"""
from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from pacman_lab.core.interface import ChapterParams, param
from pacman_lab.core.runcache import cached_run

from .trial import STRATEGIES, TrialConfig

CHAPTER = "infogain_replanning"
#: tolerances of the verdicts (ours): differences within them are "not comparable"
TOL_ITERATIONS = 0.25  # mean iterations
TOL_LIN_MM = 0.5  # mm, final linear error
TOL_ANG_DEG = 0.5  # deg, rotational error reduction
COLOURS = {"ELEMENTARY": "tab:green", "MYCROFT": "tab:blue", "IR3NE": "tab:red"}  # Fig. 5's colours


def _default_seed():
    from pacman_lab.core.seeds import DEFAULT_SEED

    return DEFAULT_SEED


@dataclass(frozen=True)
class Params(ChapterParams):
    """Every knob of the chapter; "ours" marks the values the annex does not give."""

    seed: int = param(default_factory=_default_seed, lo=0, integer=True, doc="master seed")
    n_trials: int = param(45, lo=1, doc="trials (Sec. 5: 45), spread round-robin over the view conditions")
    view_conditions: tuple = param((1, 3, 7), each=True, nonempty=True, choices=(1, 2, 3, 4, 5, 6, 7),
                                   doc="views of the 7 per condition (Sec. 5: 1, 3 or 7)")
    n_fits: int = param(40, lo=2, doc="stochastic model fits per trial (ours)")
    n_particles: int = param(60, lo=2, doc="particles N of the belief (ours; public code 25-250)")
    fit_subsample: int = param(100, lo=3, doc="observed points per stochastic ICP fit (ours: with fit_iters, fits "
                               "err by the 'few millimetres' of the annex's Fig. 4, more with fewer views)")
    fit_iters: int = param(20, lo=1, doc="ICP iterations per fit (ours, see fit_subsample)")
    k: int = param(5, lo=2, doc="hypotheses k of Eq. (7) (public code: num_hypotheses 5)")
    lam: float = param(100.0, lo=0.0, lo_open=True, unit="1/m", doc="lambda of the Sec. 4.1 observation model (ours)")
    d_max: float = param(0.10, lo=0.0, lo_open=True, unit="m", doc="d_max of Sec. 4.1 (public code 0.10)")
    sigma_contact: float = param(0.01, lo=0.0, lo_open=True, unit="m", doc="filter likelihood width (public code 0.01)")
    max_iterations: int = param(8, lo=1, doc="iteration cap of the re-planners (ours)")
    success_lin: float = param(0.02, lo=0.0, lo_open=True, unit="m",
                               doc="Sec. 3.4 threshold: mean fingertip displacement of the grasp (ours: a finger pad)")
    stop_force: float = param(1.0, lo=0.0, lo_open=True, unit="N", doc="contact force that stops a guarded motion (ours)")
    joint_speed: float = param(0.8, lo=0.01, unit="rad/s", doc="largest joint speed of the executed motions (ours)")
    n_global: int = param(750, lo=10, doc="global (arm) roadmap nodes; with n_local Sec. 4.4's 1,000")
    n_local: int = param(250, lo=0, doc="local (arm + hand) nodes around the global path (public code 250)")
    k_neighbours: int = param(10, lo=2, doc="roadmap neighbours per node (ours; public code 100)")
    workers: int = param(2, lo=1, doc="processes running trials side by side")
    grasp_settings: str = param("paper", choices=("paper", "fast"), doc="A.3 generator scale for the target grasp")

    @classmethod
    def fast(cls) -> "Params":
        """Same code path: 3 trials (one per condition), fewer fits, particles and nodes."""
        return cls(n_trials=3, n_fits=16, n_particles=30, n_global=300, n_local=100, max_iterations=4,
                   grasp_settings="fast")

    def trial_config(self, grasp: dict | None) -> TrialConfig:
        from .prm import PRMParams

        prm = asdict(PRMParams(n_global=self.n_global, n_local=self.n_local, k=self.k_neighbours))
        return TrialConfig(n_fits=self.n_fits, n_particles=self.n_particles, fit_subsample=self.fit_subsample,
                           fit_iters=self.fit_iters, k=self.k, lam=self.lam,
                           d_max=self.d_max, sigma_contact=self.sigma_contact, max_iterations=self.max_iterations,
                           success_lin=self.success_lin, joint_speed=self.joint_speed, stop_force=self.stop_force,
                           prm=prm, grasp=grasp)

    def trial_inputs(self, grasp: dict | None) -> list[dict]:
        import hashlib
        import json

        from pacman_lab.core.report import to_jsonable

        cfg = asdict(self.trial_config(grasp))
        # the key carries a digest of the trial's configuration (target grasp included), so a
        # resumed batch never reuses trials computed for other settings
        tag = hashlib.sha256(json.dumps(to_jsonable(cfg), sort_keys=True).encode()).hexdigest()[:10]
        nv = self.view_conditions
        return [{"key": f"trial{i:03d}_{nv[i % len(nv)]}views_seed{self.seed}_{tag}", "config": cfg,
                 "seed": self.seed, "index": i, "n_views": int(nv[i % len(nv)])} for i in range(self.n_trials)]


# ----------------------------------------------------------------------------- results
def _mean(v):
    v = [x for x in v if x is not None and np.isfinite(x)]
    return float(np.mean(v)) if v else float("nan")


@dataclass
class Results:
    params: Params
    records: list  # run_batch records, one per trial
    grasp: dict  # the target grasp (object frame) and where it came from
    example: dict  # the recorded Fig. 4 run
    timings: dict
    _scenes: dict = field(default_factory=dict, repr=False)

    # ---- per-trial rows -------------------------------------------------------------------
    def ok_records(self) -> list:
        return [r for r in self.records if r["status"] == "ok"]

    def rows(self) -> list[dict]:
        out = []
        for r in self.ok_records():
            m = r["metrics"]
            for s, v in m["strategies"].items():
                out.append({"trial": r["key"], "n_views": m["n_views"], "coverage": m["coverage"], "strategy": s,
                            "success": v["success"], "reached": v["reached"], "iterations": v["iterations"],
                            "lin_red": v["lin_error_initial"] - v["lin_error_final"],
                            "ang_red": v["ang_error_initial"] - v["ang_error_final"],
                            "lin_final": v["lin_error_final"], "ang_final": v["ang_error_final"],
                            "lin_initial": v["lin_error_initial"], "ang_initial": v["ang_error_initial"],
                            "failure": v["failure"], "moved": v["object_moved"],
                            "contacts": v["unexpected_contacts"]})
        return out

    def summary(self) -> dict:
        """Per strategy and per view condition: means of Fig. 5's four quantities."""
        rows = self.rows()
        out = {}
        for s in STRATEGIES:
            rs = [r for r in rows if r["strategy"] == s]
            per = {}
            for nv in self.params.view_conditions:
                q = [r for r in rs if r["n_views"] == nv]
                per[nv] = {"n": len(q), "coverage": _mean([r["coverage"] for r in q]),
                           "success": _mean([float(r["success"]) for r in q]),
                           "iterations": _mean([r["iterations"] for r in q]),
                           "lin_red_mm": 1000 * _mean([r["lin_red"] for r in q]),
                           "ang_red_deg": float(np.degrees(_mean([r["ang_red"] for r in q])))}
            out[s] = {"n": len(rs), "success": _mean([float(r["success"]) for r in rs]),
                      "reached": _mean([float(r["reached"]) for r in rs]),
                      "iterations": _mean([r["iterations"] for r in rs]),
                      "iterations_success": _mean([r["iterations"] for r in rs if r["success"]]),
                      "lin_final_mm": 1000 * _mean([r["lin_final"] for r in rs]),
                      "ang_final_deg": float(np.degrees(_mean([r["ang_final"] for r in rs]))),
                      "lin_red_mm": 1000 * _mean([r["lin_red"] for r in rs]),
                      "ang_red_deg": float(np.degrees(_mean([r["ang_red"] for r in rs]))),
                      "moved_mm": 1000 * _mean([r["moved"] for r in rs]),
                      "per_condition": per}
        return out

    def to_dict(self) -> dict:
        return {"params": asdict(self.params), "grasp": self.grasp, "summary": self.summary(), "rows": self.rows(),
                "failed_trials": [{"key": r["key"], "reason": r["reason"]} for r in self.records
                                  if r["status"] != "ok"],
                "example": {k: v for k, v in self.example.items() if k not in ("frames",)},
                "timings": self.timings}

    # ---- the paper side by side ----------------------------------------------------------
    def verdicts(self) -> list[tuple]:
        """(quantity, paper claim key, ours, verdict, note) for every comparison row."""
        from pacman_lab.core.paper_values import A4

        s = self.summary()
        E, M, I = s["ELEMENTARY"], s["MYCROFT"], s["IR3NE"]
        n_ok = len(self.ok_records())
        rows = []

        def fmt(x, nd=2):
            return "n/a" if not np.isfinite(x) else f"{x:.{nd}f}"

        always = M["success"] == 1.0 and I["success"] == 1.0
        rows.append(("success rate MYCROFT / IR3NE (re-planning always grasps)", A4["claims"]["replanning_always_grasps"],
                     f"{fmt(M['success'])} / {fmt(I['success'])}",
                     "reproduced" if always else ("trend only" if min(M["success"], I["success"]) > E["success"]
                                                  else "contradicted"),
                     "tolerance: exactly 1.0 for 'always'"))
        rows.append(("success rate ELEMENTARY (single attempt often fails)", A4["claims"]["elementary_often_fails"],
                     fmt(E["success"]),
                     "reproduced" if E["success"] < min(M["success"], I["success"]) and E["success"] <= 0.8
                     else ("trend only" if E["success"] < max(M["success"], I["success"]) else "contradicted"),
                     "'often': at most 0.8 and below both re-planners"))
        # the re-planners differ only after an unexpected contact: without one they never re-plan
        replans = sum(r["contacts"] for r in self.rows() if r["strategy"] in ("MYCROFT", "IR3NE"))
        idle = "not comparable" if replans == 0 else None
        why = "; no unexpected contact in any re-planner run" if replans == 0 else f"; {replans} unexpected contacts"
        def versus(diff, tol, unit):
            """Claimed direction: ``diff > 0``; within ``tol`` the measurement cannot tell."""
            if not np.isfinite(diff):
                return "not comparable"
            if abs(diff) <= tol:
                return "not comparable"
            return "reproduced" if diff > 0 else "contradicted"

        d_it = M["iterations"] - I["iterations"]
        rows.append(("mean iterations MYCROFT - IR3NE", A4["claims"]["ir3ne_fewer_iterations"], fmt(d_it),
                     idle or versus(d_it, TOL_ITERATIONS, ""),
                     f"MYCROFT {fmt(M['iterations'])}, IR3NE {fmt(I['iterations'])} over {n_ok} trials; "
                     f"tolerance +/- {TOL_ITERATIONS:g} iterations" + why))
        d_lin = M["lin_final_mm"] - I["lin_final_mm"]
        rows.append(("final linear error MYCROFT - IR3NE (mm)", A4["claims"]["ir3ne_better_localisation"], fmt(d_lin),
                     idle or ("reproduced" if d_lin >= -TOL_LIN_MM else "contradicted"),
                     f"tolerance {TOL_LIN_MM:g} mm: 'no worse than MYCROFT'" + why))
        worst = min(M["ang_red_deg"], I["ang_red_deg"])
        rows.append(("mean rotational error reduction MYCROFT / IR3NE (deg)", A4["claims"]["rotational_error_may_grow"],
                     f"{fmt(M['ang_red_deg'])} / {fmt(I['ang_red_deg'])}",
                     idle or versus(-worst, TOL_ANG_DEG, "deg"),
                     f"negative = the error grew; tolerance +/- {TOL_ANG_DEG:g} deg" + why))
        d_rot = M["ang_red_deg"] - I["ang_red_deg"]
        rows.append(("rotational reduction MYCROFT - IR3NE (deg)", A4["claims"]["mycroft_better_rotation"], fmt(d_rot),
                     idle or versus(d_rot, TOL_ANG_DEG, "deg"),
                     f"the caption's claim (the text calls the two similar); tolerance +/- {TOL_ANG_DEG:g} deg" + why))
        return rows

    def comparisons(self):
        from pacman_lab.core.paper_values import A4
        from pacman_lab.core.report import Comparison

        out = [Comparison("trials", A4["trials"], len(self.records),
                          note=f"{len(self.ok_records())} ran to the end; conditions {self.params.view_conditions} "
                               "round-robin"),
               Comparison("planner samples (global + local)", A4["planner_samples"],
                          self.params.n_global + self.params.n_local)]
        for q, pv, ours, verdict, note in self.verdicts():
            out.append(Comparison(q, pv, ours, note=f"verdict: {verdict}; {note}"))
        return out

    def tables(self) -> dict:
        from pacman_lab.core.tables import markdown_table

        s = self.summary()
        rows = []
        for st in STRATEGIES:
            for nv, v in s[st]["per_condition"].items():
                rows.append((st, nv, v["n"], v["coverage"], v["success"], v["iterations"], v["lin_red_mm"],
                             v["ang_red_deg"]))
        fig5 = markdown_table(["strategy", "views", "trials", "model coverage", "success rate", "iterations",
                               "linear error reduction (mm)", "rotational error reduction (deg)"], rows)
        tot = markdown_table(["strategy", "success", "grasp reached", "iterations", "final linear error (mm)",
                              "final rotational error (deg)", "object moved (mm)"],
                             [(st, s[st]["success"], s[st]["reached"], s[st]["iterations"], s[st]["lin_final_mm"],
                               s[st]["ang_final_deg"], s[st]["moved_mm"]) for st in STRATEGIES])
        ver = markdown_table(["quantity", "paper", "ours", "verdict"],
                             [(q, str(pv), o, v) for q, pv, o, v, _ in self.verdicts()])
        fails = {}
        for r in self.rows():
            if r["failure"]:
                key = (r["strategy"], r["failure"].split(":")[0])
                fails[key] = fails.get(key, 0) + 1
        ftab = markdown_table(["strategy", "why it ended without success", "runs"],
                              [(k[0], k[1], n) for k, n in sorted(fails.items())]) if fails else "(none)"
        return {"fig5_by_condition": fig5, "strategies": tot, "verdicts": ver, "failures": ftab}

    def checks(self, mode: str) -> dict:
        rows = self.rows()
        ok = self.ok_records()
        same = all(len({round(v["lin_error_initial"], 12) for v in r["metrics"]["strategies"].values()}) == 1
                   for r in ok)
        cov = {nv: _mean([r["metrics"]["coverage"] for r in ok if r["metrics"]["n_views"] == nv])
               for nv in self.params.view_conditions}
        c = {
            "every trial recorded (ok or failed with a reason)": len(self.records) == self.params.n_trials
            and all(r["status"] == "ok" or r["reason"] for r in self.records),
            "all three strategies start from the same initial belief in each trial": same,
            "ELEMENTARY runs exactly one iteration": all(r["iterations"] == 1 for r in rows
                                                         if r["strategy"] == "ELEMENTARY"),
            "no strategy exceeds the iteration cap": all(r["iterations"] <= self.params.max_iterations for r in rows),
            "7 views cover the whole model": all(abs(cov[7] - 1.0) < 1e-9 for _ in [0]) if 7 in cov and
            np.isfinite(cov[7]) else True,
            "model coverage grows with the number of views": bool(np.all(np.diff(
                [cov[nv] for nv in sorted(cov) if np.isfinite(cov[nv])]) >= 0)),
            "a success means the grasp was reached": all(r["reached"] for r in rows if r["success"]),
        }
        for q, _pv, ours, verdict, _ in self.verdicts():
            c[f"claim: {q} ({verdict})"] = verdict == "reproduced"
        return c

    def discussion(self) -> str:
        s = self.summary()
        p = self.params
        E, M, I = s["ELEMENTARY"], s["MYCROFT"], s["IR3NE"]
        n_ok = len(self.ok_records())
        lines = ["### Where we differ from the paper and why", ""]
        lines.append(f"* Fig. 5 has no numbers in the deliverable (the image is lost), so only its claims can be "
                     f"checked. Its caption and text disagree on the chart layout; ours follows the caption "
                     f"(top left iterations, top right success, bottom left linear and bottom right rotational "
                     f"error reduction).")
        lines.append(f"* {n_ok} of {len(self.records)} trials ran to the end, conditions "
                     f"{', '.join(str(v) for v in p.view_conditions)} views round-robin. Success rates: ELEMENTARY "
                     f"{E['success']:.2f}, MYCROFT {M['success']:.2f}, IR3NE {I['success']:.2f}; mean iterations "
                     f"{E['iterations']:.2f}, {M['iterations']:.2f}, {I['iterations']:.2f}.")
        lines.append(f"* Target grasp: {self.grasp.get('source', 'unknown')}.")
        rows = self.rows()
        hit = {st: sum(1 for r in rows if r["strategy"] == st and r["contacts"] > 0) for st in STRATEGIES}
        n_run = {st: sum(1 for r in rows if r["strategy"] == st) for st in STRATEGIES}
        lines.append("* Runs that met at least one unexpected observation (and so, for the re-planners, re-planned): "
                     + ", ".join(f"{st} {hit[st]}/{n_run[st]}" for st in STRATEGIES)
                     + ". The three strategies differ only after one: until then they follow plans to the same "
                     "goal from the same belief, and IR3NE's information term J changes an edge's cost only "
                     f"where the hypotheses predict different fingertip contacts (within d_max = {p.d_max:g} m of "
                     "the hypothesised surfaces). An unexpected observation needs a pose error comparable to the "
                     "grasp's clearances: the learned pre-grasp of A.3 stands 8 cm off the object, and the jug's "
                     "body is nearly rotationally symmetric, so a yaw error mostly moves only the handle.")
        phases = {"approach": 0, "grasping trajectory": 0, "at the grasp": 0}
        for r in self.ok_records():
            for st in ("MYCROFT", "IR3NE"):
                for e in r["metrics"]["strategies"].get(st, {}).get("log", []):
                    ev = e.get("event") or ""
                    for k in phases:
                        if k in ev:
                            phases[k] += 1
        lines.append("* Where the re-planners' unexpected observations happened: "
                     + ", ".join(f"{k} {v}" for k, v in phases.items())
                     + ". IR3NE's information term shapes only the planned approach to the pre-grasp (the "
                     "PRM path); the grasping trajectory from the pre-grasp to the grasp is the same straight "
                     "motion for both re-planners, so when the observations come from there, MYCROFT and IR3NE "
                     "can only differ through their random streams (resampling), not through their plans.")
        lines.append("* The pose belief comes from random-restart ICP (a global yaw search, then perturbed "
                     "stochastic fits scored on common points), not the surflet-pair pose clustering of "
                     "Hillenbrand & Fuchs that the annex cites; its spread, not the annex's, sets how often "
                     "an approach meets an unexpected contact.")
        lines.append(f"* Success (Sec. 3.4's 'user-defined threshold'): the grasp closed with the thumb and one "
                     f"more finger touching, and the five fingertips of the grasp placed by the final estimate lie on "
                     f"average within {p.success_lin * 1000:.0f} mm of where the object's actual pose puts them.")
        lines.append(f"* The object is a free body: the compliant drives stop on a {p.stop_force:g} N contact, "
                     f"yet the jug moved {M['moved_mm']:.1f} mm (MYCROFT) and {I['moved_mm']:.1f} mm (IR3NE) "
                     "on average; the annex reports the same effect ('small changes in the configuration of the "
                     "object') in its simulation.")
        lines.append(f"* Rotational error: mean reduction MYCROFT {M['ang_red_deg']:.2f} deg, IR3NE "
                     f"{I['ang_red_deg']:.2f} deg (negative: it grew). The annex's explanation - a first contact "
                     "is usually on one finger, which fixes position better than rotation - applies to our "
                     "filter too: one touching link constrains the pose along its contact normal only.")
        t = {k: (float("nan") if v is None else v) for k, v in self.timings.items()}
        upd = t.get("update_mean_s", float("nan"))
        lines.append(f"* Timings on this machine: a plan (PRM build + A* query + smoothing) took "
                     f"{t.get('plan_mean_s', float('nan')):.2f} s on average, an executed iteration "
                     f"{t.get('exec_mean_s', float('nan')):.2f} s, "
                     + (f"a belief update {upd * 1000:.0f} ms" if np.isfinite(upd) else "no belief update happened")
                     + f", the initial model fits {t.get('fit_mean_s', float('nan')):.1f} s per trial; the paper "
                     "gives no timings.")
        return "\n".join(lines)

    # ---- pictures -----------------------------------------------------------------------------
    def figures(self) -> dict:
        import matplotlib.pyplot as plt

        rows = self.rows()
        fig, axs = plt.subplots(2, 2, figsize=(10, 7))
        panels = [("iterations", "iterations to converge", 1.0), ("success", "success rate", 1.0),
                  ("lin_red", "linear error reduction (mm)", 1000.0), ("ang_red", "rotational error reduction (deg)",
                                                                      float(np.degrees(1.0)))]
        for ax, (key, label, scale) in zip(axs.ravel(), panels):
            for k, st in enumerate(STRATEGIES):
                rs = [r for r in rows if r["strategy"] == st]
                conds = sorted({r["n_views"] for r in rs})
                xs, ys = [], []
                for nv in conds:
                    q = [r for r in rs if r["n_views"] == nv]
                    xs.append(100 * _mean([r["coverage"] for r in q]))
                    ys.append(scale * _mean([float(r[key]) for r in q]))
                if key != "success":
                    ax.scatter([100 * r["coverage"] + (k - 1) * 0.6 for r in rs], [scale * float(r[key]) for r in rs],
                               s=8, alpha=0.35, color=COLOURS[st])
                # strategies side by side (0.6 % apart) so equal values stay visible
                ax.plot(np.asarray(xs) + (k - 1) * 0.6, ys, ("o-", "s--", "^:")[k], color=COLOURS[st], label=st,
                        ms=6 - k)
            ax.set_xlabel("initial model coverage (%)")
            ax.set_ylabel(label)
            if key in ("lin_red", "ang_red"):
                ax.axhline(0.0, color="0.6", lw=0.8)
        axs[0, 0].legend(fontsize=8)
        fig.suptitle(f"Fig. 5 analogue ({len(self.ok_records())} trials; layout per the caption)")
        fig.tight_layout()
        figs = {"fig5": fig}
        ex = self.example
        if ex.get("log"):
            fig, ax = plt.subplots(figsize=(5, 3))
            it = [e["iteration"] for e in ex["log"]]
            ax.plot(it, [e.get("lin_error", np.nan) * 1000 for e in ex["log"]], "o-", label="linear (mm)")
            ax.plot(it, [np.degrees(e.get("ang_error", np.nan)) for e in ex["log"]], "s-", label="rotational (deg)")
            ax.set_xlabel("iteration")
            ax.set_ylabel("error of p^1 at planning time")
            ax.set_title("Fig. 4 run: the estimate before each plan")
            ax.legend(fontsize=8)
            figs["fig4_errors"] = fig
        return figs

    def scenes(self) -> dict:
        return dict(self._scenes)


# ----------------------------------------------------------------------------- run
def _example_run(params: Params, grasp: dict, records: list) -> tuple[dict, str | None]:
    """Fig. 4: re-run one trial's IR3NE with the executed configurations recorded; the trial
    with the most IR3NE iterations (ties: the first)."""
    from pacman_lab.core.seeds import rng as make_rng

    from .belief import fit_belief, pose_errors
    from .robot import default_manipulator
    from .scene import fig4_scene
    from .trial import model_views, observe, run_strategy, sample_placement

    ok = [r for r in records if r["status"] == "ok"]
    if not ok:
        return {}, None
    best = max(ok, key=lambda r: r["metrics"]["strategies"].get("IR3NE", {}).get("iterations", 0))
    idx, nv = int(best["inputs"]["index"]), int(best["inputs"]["n_views"])
    cfg = params.trial_config(grasp)
    cfg = TrialConfig(**{**asdict(cfg), "record": True})
    r = make_rng(params.seed, "trial", idx)
    robot = default_manipulator()
    _, _, model = model_views(params.seed)
    T_true = sample_placement(cfg, r)
    view_ids = sorted(r.choice(7, size=nv, replace=False).tolist())
    obs = observe(T_true, view_ids, r)
    fits, _ = fit_belief(model.points, obs, cfg.n_fits, r, subsample=cfg.fit_subsample, iters=cfg.fit_iters,
                         model_tree=model.tree)
    belief0 = fits.expanded(cfg.n_particles, r, cfg.resample_pos, cfg.resample_ang)
    from .trial import TargetGrasp

    rec = run_strategy("IR3NE", cfg, robot, model, TargetGrasp.from_dict(grasp), T_true, belief0,
                       make_rng(params.seed, "trial", idx, "IR3NE"))
    for e in rec["log"]:
        e["lin_error"], e["ang_error"] = pose_errors(np.asarray(e["p1"]), T_true)
    rec["trial"] = best["key"]
    html = fig4_scene(robot, model, rec, T_true, obs)
    return rec, html


@cached_run(CHAPTER)
def run(params: Params, out: Path | None = None, progress: bool = True) -> Results:
    """Run the chapter (module docstring). ``out`` holds the batch cache and the scene."""
    import os
    import tempfile

    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from pacman_lab.sim.batch import run_batch

    from .grasp import target_grasp
    from .trial import model_views, run_trial

    def say(msg):
        if progress:
            print(msg, flush=True)

    t_all = time.perf_counter()
    timings = {}
    base = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix="a4_"))
    t0 = time.perf_counter()
    _, _, model = model_views(params.seed)
    grasp = target_grasp(model, params, cache=base / f"a3_grasp_models_{params.grasp_settings}.pkl")
    timings["target_grasp_s"] = time.perf_counter() - t0
    say(f"target grasp: {grasp['source']}")
    t0 = time.perf_counter()
    records = run_batch(run_trial, params.trial_inputs(grasp), base / "trials.jsonl", workers=params.workers,
                        desc="A.4 trials", progress=progress)
    timings["trials_s"] = time.perf_counter() - t0
    ok = [r for r in records if r["status"] == "ok"]
    say(f"{len(ok)}/{len(records)} trials ran to the end")
    allv = [v for r in ok for v in r["metrics"]["strategies"].values()]
    timings["plan_mean_s"] = _mean([t for v in allv for t in v["t_plan"]])
    timings["exec_mean_s"] = _mean([t for v in allv for t in v["t_exec"]])
    timings["update_mean_s"] = _mean([t for v in allv for t in v["t_update"]])
    timings["fit_mean_s"] = _mean([r["metrics"]["t_fit"] for r in ok])
    t0 = time.perf_counter()
    example, html = _example_run(params, grasp, records)
    timings["example_s"] = time.perf_counter() - t0
    scenes = {"fig4_ir3ne_run": html} if html else {}
    if out is not None and scenes:
        sd = Path(out) / "scenes"
        sd.mkdir(parents=True, exist_ok=True)
        for k, v in scenes.items():
            (sd / f"{k}.html").write_text(v)
    timings["total_s"] = time.perf_counter() - t_all
    res = Results(params=params, records=records, grasp=grasp, example=example, timings=timings)
    res._scenes = scenes
    return res
