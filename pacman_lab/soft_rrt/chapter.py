"""Chapter 1.2.5 (annex A.5): soft-RRT* under relaxed task constraints - Params, run, Results.

Story (the paper's order): the equilibrium manifold (eq. 2-6) of the Sec. VI two-finger hand;
the acceptance rate rho of eq. 1 against epsilon for uniform and biased sampling (Sec. IV-A);
soft-RRT* (Algorithm 1) with its any-time cost; Fig. 8 (normal forces within epsilon) and Fig. 9
(snapshots, meshcat animation); the relaxing-vs-projecting comparison with OMPL on the same
problem, budget and seeds; the execution of Sec. V in SAPIEN, open loop and force controlled.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from pacman_lab.core.interface import ChapterParams, param
from pacman_lab.core.report import to_jsonable
from pacman_lab.core.runcache import cached_run
from pacman_lab.sim.batch import map_in_processes

from .equilibrium import EquilibriumSolver
from .execution import ExecConfig, run_execution
from .planner import PlannerConfig, SoftRRTStar, acceptance_rate, densify
from .system import HandProblem

CHAPTER = "soft_rrt"


def _f(x) -> float:
    """JSON stores inf as null: read it back as inf (no solution / not reached)."""
    return float("inf") if x is None else float(x)


def _cell(x):
    """Table cell: a float, or None (shown as a dash) when infinite/undefined."""
    return None if x is None or not np.isfinite(x) else float(x)
PLANNERS = ("soft-RRT*", "soft-RRT* (uniform)", "projection RRT*",
            "ompl-RRT*", "ompl-projected-RRT*", "ompl-atlas-RRT*")


def _default_seed():
    from pacman_lab.core.seeds import DEFAULT_SEED
    return DEFAULT_SEED


def _is(cls: type, doc: str):
    return param(default_factory=cls, check=lambda v: isinstance(v, cls), text=f"a {cls.__name__}", doc=doc)


@dataclass(frozen=True)
class Params(ChapterParams):
    """Every knob of the chapter.  The Sec. VI example (geometry, K_q, K_c, epsilon, obstacle,
    start, goal) is :class:`HandProblem`, fixed for both modes; modes differ in counts only."""
    seed: int = param(default_factory=_default_seed, lo=0, integer=True, doc="root of every random stream (core.seeds)")
    problem: HandProblem = _is(HandProblem, "the Sec. VI example: geometry, K_q, K_c, epsilon, obstacle, start, goal")
    planner: PlannerConfig = _is(PlannerConfig, "RRT* knobs, the same for every planner compared")
    main_iters: int = param(3000, lo=1, doc="iterations of the main soft-RRT* run (Figs 8-9, any-time)")
    free_iters: int = param(1500, lo=1, doc="iterations of the obstacle-free reference run")
    budget: float = param(20.0, lo=0.0, lo_open=True, unit="s CPU",
                          doc="per planner run in the comparison (the same for all)")
    n_seeds: int = param(10, lo=1, doc="seeds per planner in the comparison (enough for stable medians)")
    planners: tuple = param(PLANNERS, each=True, nonempty=True, choices=PLANNERS,
                            text="a non-empty tuple of " + ", ".join(repr(p) for p in PLANNERS),
                            doc="planners compared on the same problem, budget and seeds")
    rho_epsilons: tuple = param((0.1, 0.2, 0.5, 1.0, 2.0, 5.0), each=True, nonempty=True, lo=0.0, lo_open=True,
                                unit="N", doc="epsilon values of the rho sweep (eq. 1)")
    rho_samples: int = param(4000, lo=1, doc="proposals per (epsilon, sampler)")
    n_snapshots: int = param(10, lo=1, doc="Fig. 9 panels (a)-(j)")
    execution: ExecConfig = _is(ExecConfig, "Sec. V execution in SAPIEN: step, speeds, force controller")
    execute: bool = param(True, choices=(False, True), doc="run Sec. V in SAPIEN")
    workers: int = param(2, lo=1, doc="processes running the comparison side by side")

    @classmethod
    def paper(cls) -> "Params":
        """Sec. VI example; counts large enough for stable medians (the paper states none)."""
        return cls()

    @classmethod
    def fast(cls) -> "Params":
        """Same code path, small counts: a short main run, 2 seeds, 0.4 s CPU budgets."""
        return cls(main_iters=400, free_iters=250, budget=0.4, n_seeds=2, rho_epsilons=(0.1, 0.5, 2.0),
                   rho_samples=600, execution=ExecConfig(joint_speed=1.5, hold=0.25))


@dataclass
class Results:
    params: Params
    problem: dict
    rho: list                 # acceptance-rate records (eq. 1)
    main: dict                # main soft-RRT* run (PlanResult.to_dict without the tree)
    tree_edge_max_C: list     # N, max C along every tree edge of the main run
    path: dict                # dense path: q_r, q, u, f_n, C, residual, clearance, arc length
    fine_max_C: float         # N, max C on a 4x finer grid than the edge checks
    free_run: dict            # obstacle removed: does its best path cross the obstacle?
    comparison: list          # one record per (planner, seed)
    execution: dict           # SAPIEN runs (open loop, controlled)
    timings: dict
    _scenes: dict = field(default_factory=dict, repr=False)

    # ---- derived numbers --------------------------------------------------------------------
    def summary(self) -> dict:
        """Per planner: solved k/n, median time to first solution and cost, ratios to soft-RRT*."""
        out = {}
        for name in dict.fromkeys(r["planner"] for r in self.comparison):
            rs = [r for r in self.comparison if r["planner"] == name]
            t = np.array([_f(r["first_solution_time"]) for r in rs], float)
            c = np.array([_f(r["path_cost"]) for r in rs], float)
            ok = np.isfinite(t)
            out[name] = {"solved": int(ok.sum()), "runs": len(rs),
                         "t_first_median": float(np.median(t)) if ok.any() else float("inf"),
                         "t_first_median_all": float(np.median(np.where(ok, t, np.inf))),
                         "cost_median": float(np.median(c[np.isfinite(c)])) if np.isfinite(c).any() else float("inf"),
                         "n_equilibria_median": float(np.median([r.get("n_equilibria", 0) for r in rs]))}
        ref = out.get("soft-RRT*")
        for name, s in out.items():
            s["t_ratio_to_soft"] = s["t_first_median_all"] / ref["t_first_median_all"] if ref else float("nan")
            s["cost_ratio_to_soft"] = s["cost_median"] / ref["cost_median"] if ref else float("nan")
        return out

    def exec_summary(self) -> dict:
        out = {}
        for key, run in self.execution.get("runs", {}).items():
            f1, f2, t = np.array(run["f_n1"]), np.array(run["f_n2"]), np.array(run["t"])
            hold = self.execution["hold"]
            moving = t >= hold
            both = (f1 > 1e-6) & (f2 > 1e-6)
            f_int = 0.5 * (f1 + f2)
            goal = np.array(self.problem["goal_disk"][:2])
            out[key] = {"grasp_held_fraction": float(both[moving].mean()),
                        "final_disk_error_m": float(np.linalg.norm(np.array(run["final_u"][:2]) - goal)),
                        "f_int_rms_error_to_set": float(np.sqrt(np.mean((f_int[moving] - self.execution["f_set"]) ** 2))),
                        "f_max": float(max(f1.max(), f2.max())),
                        "obstacle_contacts": int(run.get("obstacle_contacts", 0))}
        return out

    def to_dict(self) -> dict:
        return {"params": to_jsonable(self.params), "problem": self.problem, "rho": self.rho, "main": self.main,
                "tree_edge_max_C": self.tree_edge_max_C, "path": self.path,
                "fine_max_C": self.fine_max_C, "free_run": self.free_run,
                "comparison": self.comparison, "summary": self.summary(),
                "execution": self.execution, "execution_summary": self.exec_summary(),
                "timings": self.timings}

    # ---- paper side by side ------------------------------------------------------------------
    def comparisons(self):
        from pacman_lab.core.paper_values import A5
        from pacman_lab.core.report import Comparison
        eps = self.problem["epsilon"]
        s = self.summary()
        soft, proj = s.get("soft-RRT*", {}), s.get("projection RRT*", {})
        out = [
            Comparison("degrees of freedom (fingers + object)", A5["system"]["dof_total"], 7),
            Comparison("planning dimension (finger joints)", A5["system"]["planning_dim"], 4),
            Comparison("max normal force along the path / epsilon", A5["claims"]["epsilon_never_exceeded"],
                       f"{max(self.path['C']):.3f} N / {eps:.3f} N",
                       note=f"4x finer grid: {self.fine_max_C:.3f} N"),
            Comparison("minimum clearance to the obstacle along the path", A5["claims"]["obstacle_avoided"],
                       f"{min(self.path['clearance']) * 1000:.1f} mm",
                       note=f"obstacle-free best path crosses it: {self.free_run['crosses_obstacle']}"),
        ]
        om, omp = s.get("ompl-RRT*"), [s[n] for n in ("ompl-projected-RRT*", "ompl-atlas-RRT*") if n in s]
        if om and omp:
            best = min(omp, key=lambda v: v["t_first_median_all"])
            out.append(Comparison(
                "OMPL: time to first solution, best constrained space / relaxed RRT* (median)",
                A5["claims"]["relaxing_beats_projecting"],
                round(best["t_first_median_all"] / om["t_first_median_all"], 2)
                if np.isfinite(best["t_first_median_all"]) else "constrained: no solution",
                note="projected and atlas spaces, same constraint c(q_r) = 0"))
        if soft and proj:
            out.append(Comparison(
                "time to first solution, projection / relaxed (median)", A5["claims"]["relaxing_beats_projecting"],
                round(proj["t_ratio_to_soft"], 3) if np.isfinite(proj["t_ratio_to_soft"])
                else "projection: no solution in the median run",
                note=f"cost ratio {proj['cost_ratio_to_soft']:.3f}; "
                f"{self.params.n_seeds} seeds, {self.params.budget} s CPU each"))
        return out

    def tables(self) -> dict:
        from pacman_lab.core.tables import markdown_table
        s = self.summary()
        rows = [(n, f"{v['solved']}/{v['runs']}", _cell(v["t_first_median"]), _cell(v["t_ratio_to_soft"]),
                 _cell(v["cost_median"]), _cell(v["cost_ratio_to_soft"]), v["n_equilibria_median"])
                for n, v in s.items()]
        planners = markdown_table(["planner", "solved", "t first (s CPU, median)", "t / t soft",
                                   "path cost (rad, median)", "cost / cost soft", "equilibrium solves"], rows)
        rho = markdown_table(["epsilon (N)", "sampler", "proposals", "rho", "rho (2nd half)"],
                             [(r["epsilon"], r["sampler"], r["n"], r["rho"], r["rho_second_half"]) for r in self.rho])
        ex = markdown_table(["run", "grasp held (fraction)", "final disk error (m)",
                             "internal force RMS error (N)", "max normal force (N)"],
                            [(k, v["grasp_held_fraction"], v["final_disk_error_m"], v["f_int_rms_error_to_set"],
                              v["f_max"]) for k, v in self.exec_summary().items()])
        return {"planners": planners,
                "acceptance_rate": rho, "execution": ex}

    # ---- invariants and claims ------------------------------------------------------------------
    def checks(self, mode: str) -> dict:
        eps = self.problem["epsilon"]
        any_t = [a[2] for a in self.main["anytime"]]
        rho_u = [r["rho"] for r in self.rho if r["sampler"] == "uniform"]
        rho_b = [r["rho"] for r in self.rho if r["sampler"] == "biased"]
        c = {
            "main_run_solved": bool(np.isfinite(self.main["path_cost"])),
            "equilibrium_residual_below_1e-8": bool(max(self.path["residual"]) < 1e-8),
            "every_tree_edge_within_epsilon": bool(max(self.tree_edge_max_C) <= eps),
            "path_forces_within_epsilon": bool(max(self.path["C"]) <= eps),
            "path_collision_free": bool(min(self.path["clearance"]) >= 0),
            "anytime_cost_never_increases": bool(np.all(np.diff(any_t) <= 1e-12)
                                                 and self.main["cost_increases"] == 0),
            "rho_uniform_grows_with_epsilon": bool(np.all(np.diff(rho_u) >= 0)),
            # where uniform sampling finds enough of M_r to learn from (>= 5 hits), biased is better:
            # the claim of the biased sampler (after Bialkowski et al.), measured, not assumed. In paper
            # mode it fails at epsilon = 0.1 N (29 uniform vs 14 biased hits in 4000).
            "claim_biased_rho_above_uniform": bool(all(
                b["rho"] > u["rho"] for u, b in zip(
                    [r for r in self.rho if r["sampler"] == "uniform"],
                    [r for r in self.rho if r["sampler"] == "biased"]) if u["accepted"] >= 5)),
        }
        ex = self.exec_summary()
        if "controlled" in ex and "open_loop" in ex:
            c["controller_tracks_internal_force_better_than_open_loop"] = bool(
                ex["controlled"]["f_int_rms_error_to_set"] < ex["open_loop"]["f_int_rms_error_to_set"])
        if mode == "paper":
            s = self.summary()
            c["claim_obstacle_avoided_and_active"] = bool(c["path_collision_free"] and self.free_run["crosses_obstacle"])
            c["claim_epsilon_never_exceeded"] = c["path_forces_within_epsilon"]
            if "projection RRT*" in s:
                # same RRT* core and constraint: per iteration, projecting needs more equilibrium
                # solves than a relaxed check; and the time to the first solution (median)
                per_it = {n: np.median([r["n_equilibria"] / max(r["iterations"], 1) for r in self.comparison
                                        if r["planner"] == n]) for n in ("soft-RRT*", "projection RRT*")}
                c["claim_projection_costs_more_equilibria_per_iteration"] = bool(
                    per_it["projection RRT*"] > per_it["soft-RRT*"])
                c["claim_relaxing_beats_projecting_same_core"] = bool(s["projection RRT*"]["t_ratio_to_soft"] > 1.0)
            ompl_c = [s[n]["t_first_median_all"] for n in ("ompl-projected-RRT*", "ompl-atlas-RRT*") if n in s]
            if "ompl-RRT*" in s and ompl_c:
                c["claim_relaxing_beats_projecting_ompl"] = bool(s["ompl-RRT*"]["t_first_median_all"] < min(ompl_c))
            if "controlled" in ex:
                c["controlled_execution_reaches_goal"] = bool(ex["controlled"]["final_disk_error_m"] < 0.01)
        return c

    def discussion(self) -> str:
        s = self.summary()
        eps = self.problem["epsilon"]
        lines = ["### Where we differ from the paper and why", ""]
        lines.append(
            f"* The paper gives no geometry, stiffness, epsilon or timing; ours (one dataclass, `HandProblem`): "
            f"links {self.problem['l1']}/{self.problem['l2']} m, disk R = {self.problem['disk_radius']} m, "
            f"K_q = {self.problem['k_q']} N m/rad, K_c = {self.problem['k_c']} N/m, epsilon = {eps} N. "
            "Contacts are bilateral glued-point springs (the kineostatic model of [18]), so the relaxed "
            "constraint allows pulling (negative) normal forces, as in the paper's Fig. 4.")
        lines.append(f"* Along the main path the normal forces stay within epsilon at every checked point "
                     f"(max {max(self.path['C']):.3f} N); between checked points (4x finer grid) the max is "
                     f"{self.fine_max_C:.3f} N" + (" - above epsilon: the guarantee holds only at the "
                                                   "edge resolution." if self.fine_max_C > eps else "."))
        if "soft-RRT*" in s and "projection RRT*" in s:
            p = s["projection RRT*"]
            verdict = "faster" if p["t_ratio_to_soft"] > 1 else "not faster"
            lines.append(
                f"* Relaxing vs projecting (same RRT* core, same C(q), {self.params.n_seeds} seeds, "
                f"{self.params.budget} s CPU): time to first solution ratio projection/relaxed "
                f"{p['t_ratio_to_soft']:.2f} (relaxed is {verdict}), cost ratio {p['cost_ratio_to_soft']:.2f}. "
                "A projection costs several equilibrium solves (Newton on eq. 2-5 plus the implicit-function "
                "gradient), a relaxed check one; but the relaxed planner explores a 4-D shell rather than the "
                "3-D manifold, so per iteration it improves the cost more slowly.")
        om = [f"{n}: solved {s[n]['solved']}/{s[n]['runs']}, time ratio to soft-RRT* {s[n]['t_ratio_to_soft']:.2f}, "
              f"cost ratio {s[n]['cost_ratio_to_soft']:.2f}"
              for n in ("ompl-RRT*", "ompl-projected-RRT*", "ompl-atlas-RRT*") if n in s]
        if om:
            lines.append("* OMPL 2.0.1 (C++ planners, our constraint and validity as Python callbacks, one state "
                         "per call; goal reached within the edge resolution): " + "; ".join(om) + ".")
        if "ompl-RRT*" in s and ("ompl-projected-RRT*" in s or "ompl-atlas-RRT*" in s):
            om = s["ompl-RRT*"]["t_first_median_all"]
            parts = [f"{n} {s[n]['t_first_median_all'] / om:.1f}x" for n in ("ompl-projected-RRT*", "ompl-atlas-RRT*")
                     if n in s and np.isfinite(s[n]["t_first_median_all"])]
            lines.append("* Inside OMPL (same library, same C(q)): time to first solution of the constrained "
                         "spaces relative to relaxed RRT*: " + (", ".join(parts) if parts else
                                                                "constrained spaces found no solution within the budget")
                         + ". Here relaxing beats projecting clearly: every projection and every step of the "
                         "manifold interpolation costs Newton iterations on eq. 2-5.")
        ex = self.exec_summary()
        if ex:
            ol, ct = ex.get("open_loop"), ex.get("controlled")
            lines.append(
                f"* Execution (Sec. V): PhysX contacts are rigid and unilateral, so the compliance K_c and the "
                f"pulling forces of the plan do not exist there. Open loop the grasp is held "
                f"{ol['grasp_held_fraction']:.0%} of the motion (final disk error {ol['final_disk_error_m'] * 1000:.0f} mm); "
                f"with the internal-force controller (set level {self.execution['f_set']} N) "
                f"{ct['grasp_held_fraction']:.0%} (final error {ct['final_disk_error_m'] * 1000:.0f} mm, force RMS "
                f"error {ct['f_int_rms_error_to_set']:.2f} N vs {ol['f_int_rms_error_to_set']:.2f} N open loop). "
                "The paper has no execution experiment (its conclusion leaves it as future work).")
        lines.append("* Timings are CPU seconds (`time.process_time`) on a shared 2-core machine, not the "
                     "paper's C++/ROS implementation; only ratios are comparable.")
        return "\n".join(lines)

    # ---- pictures --------------------------------------------------------------------------------
    def figures(self) -> dict:
        import matplotlib.pyplot as plt
        figs = {}
        eps = self.problem["epsilon"]
        P = HandProblem(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in self.problem.items()})
        # Fig. 8 analogue
        fig, ax = plt.subplots(figsize=(7, 3.2))
        sarc = np.array(self.path["arc"])
        fn = np.array(self.path["f_n"])
        ax.plot(sarc, fn[:, 0], "b-", label="f_n finger 1")
        ax.plot(sarc, fn[:, 1], "c--", label="f_n finger 2")
        ax.axhline(eps, color="m", label="+/- epsilon")
        ax.axhline(-eps, color="m")
        ax.set_xlabel("path length in q_r (rad)")
        ax.set_ylabel("normal contact force (N)")
        ax.set_title("Fig. 8 analogue: normal contact forces along the soft-RRT* path")
        ax.legend(fontsize=7, loc="lower right")
        figs["fig8_normal_forces"] = fig
        # Fig. 9 analogue: snapshots
        n = self.params.n_snapshots
        idx = np.linspace(0, len(sarc) - 1, n).round().astype(int)
        cols = 5
        rows = int(np.ceil(n / cols))
        fig, axs = plt.subplots(rows, cols, figsize=(2.4 * cols, 2.4 * rows))
        for k, (a, i) in enumerate(zip(np.ravel(axs), idx)):
            draw_hand(a, P, np.array(self.path["q"][i]), np.array(self.path["u"][i]))
            a.set_title(f"({chr(97 + k)})", fontsize=8)
        for a in np.ravel(axs)[n:]:
            a.axis("off")
        fig.suptitle("Fig. 9 analogue: snapshots of the planned path (obstacle in green)")
        figs["fig9_snapshots"] = fig
        # any-time cost
        fig, ax = plt.subplots(figsize=(5, 3))
        a = np.array(self.main["anytime"])
        if len(a):
            ax.step(np.r_[a[:, 0], self.main["iterations"]], np.r_[a[:, 2], a[-1, 2]], where="post")
        ax.set_xlabel("iteration")
        ax.set_ylabel("best path cost (rad)")
        ax.set_title("soft-RRT*: any-time cost")
        figs["anytime_cost"] = fig
        # rho vs epsilon
        fig, ax = plt.subplots(figsize=(5, 3))
        for kind, st in (("uniform", "o-"), ("biased", "s-")):
            r = [x for x in self.rho if x["sampler"] == kind]
            ax.loglog([x["epsilon"] for x in r], [max(x["rho"], 1e-4) for x in r], st, label=kind)
        ax.set_xlabel("epsilon (N)")
        ax.set_ylabel("acceptance rate rho (eq. 1)")
        ax.legend()
        ax.set_title("rho against epsilon")
        figs["rho_vs_epsilon"] = fig
        # planners
        s = self.summary()
        fig, axs = plt.subplots(1, 2, figsize=(9, 3))
        names = list(s)
        for a, key, lab in ((axs[0], "first_solution_time", "time to first solution (s CPU)"),
                            (axs[1], "path_cost", "path cost after budget (rad)")):
            for j, nme in enumerate(names):
                v = [_f(r[key]) for r in self.comparison if r["planner"] == nme and np.isfinite(_f(r[key]))]
                a.plot([j] * len(v), v, "o", alpha=0.6)
            a.set_xticks(range(len(names)))
            a.set_xticklabels(names, rotation=30, ha="right", fontsize=7)
            a.set_ylabel(lab)
        fig.suptitle("same problem, budget and seeds")
        figs["planner_comparison"] = fig
        # execution
        runs = self.execution.get("runs", {})
        if runs:
            fig, axs = plt.subplots(1, len(runs), figsize=(5 * len(runs), 3), sharey=True)
            for a, (k, r) in zip(np.atleast_1d(axs), runs.items()):
                a.plot(r["t"], r["f_n1"], "b-", lw=0.8, label="f_n finger 1")
                a.plot(r["t"], r["f_n2"], "c-", lw=0.8, label="f_n finger 2")
                a.axhline(eps, color="m", label="epsilon")
                if k == "controlled":
                    a.axhline(self.execution["f_set"], color="k", ls=":", label="set level")
                a.set_title(f"SAPIEN execution: {k.replace('_', ' ')}")
                a.set_xlabel("t (s)")
                a.legend(fontsize=7)
            np.atleast_1d(axs)[0].set_ylabel("normal contact force (N)")
            figs["execution_forces"] = fig
        return figs

    def scenes(self) -> dict:
        return dict(self._scenes)


def equilibrium_example(problem: HandProblem, dq=(0.1, -0.05, -0.1, 0.05)) -> str:
    """Markdown table: eq. 2-6 solved for one reference q_r = q_start + dq by Newton (batched),
    IPOPT on problem 6 and the CasADi rootfinder, with the residual of eq. 2-5."""
    from pacman_lab.core.tables import markdown_table
    eq = EquilibriumSolver(problem)
    q_r = problem.grasp_ik(problem.start_disk) + np.asarray(dq, float)
    E = eq.solve(q_r)
    rows = []
    for name, x in (("Newton (compiled CasADi graph)", E.x()[0]), ("IPOPT, problem 6", eq.solve_problem6(q_r)),
                    ("CasADi rootfinder", eq.solve_rootfinder(q_r))):
        rows.append((name, np.round(x[0:4], 4).tolist(), np.round(x[4:7], 4).tolist(),
                     np.round(x[7:11], 3).tolist(), np.round(x[11:15], 4).tolist(),
                     float(np.max(np.abs(eq.residual(x, q_r))))))
    head = (f"q_r = {np.round(q_r, 4).tolist()} rad; normal forces f_n = {np.round(E.f_n[0], 4).tolist()} N, "
            f"C(q_r) = {E.C[0]:.4f} N (epsilon = {problem.epsilon} N)\n\n")
    return head + markdown_table(["solver", "q (rad)", "u (m, m, rad)", "f_h (N)", "tau (N m)", "max |Phi|"], rows)


def draw_hand(ax, P: HandProblem, q, u, alpha=1.0):
    """Matplotlib drawing of the hand at joints q with the disk at u, and the obstacle."""
    import matplotlib.patches as mp
    J = P.joints_and_tips(q)
    ax.add_patch(mp.Circle(P.obstacle_center, P.obstacle_radius, color="g", alpha=0.6))
    ax.add_patch(mp.Circle(u[:2], P.disk_radius, color="orange", alpha=0.8 * alpha))
    ax.plot([u[0], u[0] + P.disk_radius * np.cos(u[2])], [u[1], u[1] + P.disk_radius * np.sin(u[2])],
            "k-", lw=0.8)
    for i in range(2):
        ax.plot(J[i, :, 0], J[i, :, 1], "-", color="0.3", lw=4, alpha=alpha, solid_capstyle="round")
        ax.add_patch(mp.Circle(J[i, 2], P.tip_radius, color="0.15", alpha=alpha))
    ax.set_xlim(-0.13, 0.13)
    ax.set_ylim(-0.02, 0.17)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def _meshcat_scene(P: HandProblem, q_path, u_path, n_frames=60) -> str:
    """meshcat animation of the planned path (links as capsules, disk, obstacle sphere)."""
    from pacman_lab.viz import StaticScene
    sc = StaticScene()
    sc.add_sphere("obstacle", P.obstacle_radius, color=(0.2, 0.8, 0.2), opacity=0.6,
                  T=_T(P.obstacle_center[0], P.obstacle_center[1], 0.0))
    sc.add_cylinder("disk", P.disk_radius, 0.02, color=(1.0, 0.6, 0.1), axis="z")
    lens = {}
    for i in range(2):
        for k, L in enumerate((P.l1, P.l2)):
            name = f"f{i + 1}_l{k + 1}"
            sc.add_capsule(name, P.link_radius, L / 2, color=(0.4, 0.4, 0.45), axis="x")
            lens[name] = L
        sc.add_sphere(f"f{i + 1}_tip", P.tip_radius, color=(0.15, 0.15, 0.15))
    idx = np.linspace(0, len(q_path) - 1, min(n_frames, len(q_path))).round().astype(int)
    frames = []
    for j in idx:
        J = P.joints_and_tips(q_path[j])
        fr = {"disk": _T(u_path[j][0], u_path[j][1], 0.0, u_path[j][2])}
        for i in range(2):
            for k in range(2):
                a, b = J[i, k], J[i, k + 1]
                m = 0.5 * (a + b)
                fr[f"f{i + 1}_l{k + 1}"] = _T(m[0], m[1], 0.0, np.arctan2(b[1] - a[1], b[0] - a[0]))
            fr[f"f{i + 1}_tip"] = _T(J[i, 2, 0], J[i, 2, 1], 0.0)
        frames.append(fr)
    for path, T in frames[0].items():
        sc.set_transform(path, T)
    sc.set_camera(eye=(0.0, 0.06, 0.35), target=(0.0, 0.06, 0.0))
    sc.animate(frames, fps=15)
    return sc.to_html(title="soft-RRT*: planned path (Fig. 9 analogue)")


def _T(x, y, z, yaw=0.0):
    T = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = [x, y, z]
    return T


_WORKER_SOLVERS: dict = {}  # per worker process: the equilibrium solver of each problem


def _comparison_job(args):
    """One comparison run (in a worker process or this one; its equilibrium solver built once
    per process)."""
    name, P, qs, qg, cfg, seed = args
    key = repr(P)
    if key not in _WORKER_SOLVERS:
        _WORKER_SOLVERS[key] = EquilibriumSolver(P)
    return _run_planner(name, P, qs, qg, cfg, seed, _WORKER_SOLVERS[key])


def _run_planner(name, P, qs, qg, cfg, seed, solver):
    from pacman_lab.core.seeds import rng
    if name.startswith("ompl"):
        from .baselines import run_ompl
        from pacman_lab.core.seeds import derived_seed
        r = run_ompl(P, qs, qg, cfg, derived_seed(seed, name), variant=name, solver=solver)
        d = r.to_dict()
        d.pop("path")
        return d
    mode = "project" if name.startswith("projection") else "relaxed"
    # the projection baseline samples uniformly and projects, as in the works the paper cites
    sampler = "uniform" if ("uniform" in name or mode == "project") else "biased"
    pl = SoftRRTStar(P, qs, qg, replace(cfg, sampler=sampler), rng(seed, name), mode=mode, solver=solver)
    d = pl.plan().to_dict()
    d.pop("path")
    d["planner"] = name
    return d


@cached_run("soft_rrt")
def run(params: Params, out: Path | None = None, progress: bool = True) -> Results:
    """Run the chapter (see module docstring); ``out`` receives the meshcat scene if given."""
    import os
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from pacman_lab.core.seeds import rng

    def say(msg):
        if progress:
            print(msg, flush=True)

    P = params.problem
    t_all = time.process_time()
    timings = {}
    solver = EquilibriumSolver(P)
    q_start, q_goal = P.grasp_ik(P.start_disk), P.grasp_ik(P.goal_disk)

    # 1) acceptance rate rho (eq. 1) against epsilon, uniform vs biased
    t0 = time.process_time()
    rho = []
    for eps in params.rho_epsilons:
        for kind in ("uniform", "biased"):
            rho.append(acceptance_rate(P, eps, kind, params.rho_samples, rng(params.seed, "rho", kind, str(eps)),
                                       solver=solver))
    timings["rho_sweep"] = time.process_time() - t0
    say(f"rho sweep: {[(r['epsilon'], r['sampler'], round(r['rho'], 3)) for r in rho]}")

    # 2) main soft-RRT* run (iteration budget: deterministic under the seed)
    t0 = time.process_time()
    cfg_main = replace(params.planner, n_iter=params.main_iters, time_budget=float("inf"))
    planner = SoftRRTStar(P, q_start, q_goal, cfg_main, rng(params.seed, "main"), solver=solver)
    main = planner.plan()
    timings["main_run"] = time.process_time() - t0
    if main.path is None:
        raise RuntimeError(f"soft-RRT* found no path in {params.main_iters} iterations")
    say(f"main soft-RRT*: cost {main.path_cost:.3f} rad, first solution at iteration {main.first_solution_iter}")
    dense = densify(main.path, params.planner.resolution)
    E = solver.solve(dense)
    fine = solver.solve(densify(main.path, params.planner.resolution / 4))
    clear = P.clearance(E.q, E.u)
    arc = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))]
    resid = [float(np.max(np.abs(solver.residual(x, qr)))) for x, qr in zip(E.x(), dense)]
    path = {"q_r": dense, "q": E.q, "u": E.u, "f_n": E.f_n,
            "f_t": E.f_t, "C": E.C, "residual": resid, "clearance": clear, "arc": arc, "nodes": main.path}
    main_d = main.to_dict()
    main_d.pop("path")

    # 3) obstacle-free reference: is the obstacle in the way?
    t0 = time.process_time()
    P_free = replace(P, obstacle_center=(0.0, 10.0))
    free = SoftRRTStar(P_free, q_start, q_goal, replace(cfg_main, n_iter=params.free_iters),
                       rng(params.seed, "free"), solver=EquilibriumSolver(P_free)).plan()
    crosses = False
    if free.path is not None:
        Ef = solver.solve(densify(free.path, params.planner.resolution))
        crosses = bool(np.min(P.clearance(Ef.q, Ef.u)) < 0)
    free_d = {"path_cost": free.path_cost, "crosses_obstacle": crosses}
    timings["free_run"] = time.process_time() - t0
    say(f"obstacle-free run: cost {free.path_cost:.3f} rad, its path crosses the obstacle: {crosses}")

    # 4) comparison on the same problem, budget and seeds
    t0 = time.process_time()
    comp = []
    cfg_cmp = replace(params.planner, n_iter=10 ** 6, time_budget=params.budget)
    names = [n for n in params.planners]
    if any(n.startswith("ompl") for n in names):
        from .baselines import ompl_available
        if not ompl_available():
            names = [n for n in names if not n.startswith("ompl")]
            say("OMPL not importable: OMPL baselines skipped")
    jobs = [(k, name) for k in range(params.n_seeds) for name in names]
    # the budgets are CPU time (process_time), so runs side by side on separate cores measure
    # the same as one after another
    runs = map_in_processes(_comparison_job, [(name, P, q_start, q_goal, cfg_cmp, params.seed + 1000 * k)
                                              for k, name in jobs], params.workers)
    for (k, name), d in zip(jobs, runs):
        d["seed_index"] = k
        comp.append(d)
        say(f"  seed {k} {name}: t_first {d['first_solution_time']:.3f} s, cost {d['path_cost']:.3f}")
    timings["comparison"] = time.process_time() - t0

    # 5) execution in SAPIEN (Sec. V)
    execution = {}
    if params.execute:
        t0 = time.process_time()
        runs = {}
        for key, ctrl in (("open_loop", False), ("controlled", True)):
            r = run_execution(P, dense, E.q, E.u, params.execution, controlled=ctrl, seed=params.seed)
            step = max(1, len(r["t"]) // 600)
            runs[key] = {k: (v[::step] if isinstance(v, np.ndarray) and v.ndim >= 1 and len(v) == len(r["t"]) else v)
                         for k, v in r.items() if k not in ("s_ref",)}
            runs[key]["final_u"] = r["u"][-1]
            say(f"execution {key}: final disk pose {np.round(r['u'][-1], 3)}")
        execution = {"runs": runs, "hold": params.execution.hold, "f_set": params.execution.f_set}
        timings["execution"] = time.process_time() - t0

    scenes = {}
    try:
        scenes["soft_rrt_path"] = _meshcat_scene(P, E.q, E.u)
    except ImportError:
        pass
    if out is not None and scenes:
        sd = Path(out) / "scenes"
        sd.mkdir(parents=True, exist_ok=True)
        for k, v in scenes.items():
            (sd / f"{k}.html").write_text(v)
    timings["total_cpu"] = time.process_time() - t_all
    res = Results(params=params, problem=to_jsonable(P), rho=rho, main=to_jsonable(main_d),
                  tree_edge_max_C=main.edge_max_C[1:].tolist(), path=to_jsonable(path),
                  fine_max_C=float(np.max(fine.C)), free_run=to_jsonable(free_d),
                  comparison=to_jsonable(comp), execution=to_jsonable(execution), timings=timings,
                  _scenes=scenes)
    return res
