"""Chapter 1.2.7 (A.7): contact-implicit trajectory optimisation, Params / run / Results."""
from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

from ..core.interface import ChapterParams, param
from ..core.paper_values import A7
from ..core.report import Comparison, to_jsonable
from ..core.runcache import cached_run
from ..core.seeds import DEFAULT_SEED
from ..core.tables import markdown_table
from ..sim.batch import map_in_processes
from . import resim as rs
from . import tasks as tk
from .transcription import ACCEPTABLE_TOL, OK_STATUSES, TrajectoryOptimiser, interpolate_guess

ALL_TASKS = ("disk_env", "disk_env_lift", "capsule_gripper", "disk_three", "disk_three_ts")
F_ON = 0.1  # N, a penalty contact counts as active above this normal force
LAMBDA_ON_FRACTION = 0.1  # time stepping: active when lambda_N > 0.1 lambda_ref
AMPLIFIED = 1e3  # an open loop that grows the start shift (``resim.PERTURBATION``) more than this many times is unstable


# Where the fine stage's time goes (disk_env, N = 180, from the N = 40 solution; IPOPT timing
# statistics): 68 s for 595 iterations, 2.2 s of it in function evaluations, the rest in the
# KKT solves of the search direction (37 s) and of the adaptive barrier update (28 s). Measured
# on the fine stage and not kept (iterations, s, objective; 595, 68 s, f 2.70 as set):
# mumps_pivtol 1e-8 326 it but a worse optimum (f 4.92); max_soc 0 546 it, 68 s; monotone mu
# capped at 1,500 it; mu_oracle probing 1,148 it; quality_function_max_section_steps 2 632 it;
# adaptive_mu_globalization never-monotone-mode 443 it on disk_env but 1,277 (805 as set) on
# disk_env_lift, and capsule_gripper capped at 1,500 either way. Also not kept (disk_env fine stage
# unless said): MUMPS without its own scaling (mumps_scaling 0, mumps_permuting_scaling 0) keeps
# the 597 iterations at 2/3 of the cost each (disk_env_lift: 712 at 88 instead of 805 at 138 ms),
# but for every task in the whole paper run disk_three then stops at the cap (153 s) and
# capsule_gripper takes 184 s instead of 119 (disk_env 68 s, disk_env_lift 77, disk_three_ts 98):
# kept for three tasks' fine stage only (``Params.unscaled_fine``); mu_oracle loqo and a
# limited-memory Hessian stop at the cap; nlp_scaling_method none 608 it; a final funnel penalty
# of 1e3 or 1e4 instead of 1e5: 887 it (slack left, 7.7 mm/s) or 553 it; a 1e-2 sigma^2 cost
# (curvature for the friction of open contacts) 1,316 it; perturb_dec_fact 0.9 (fewer inertia
# trials) 684 it, and disk_env_lift capped; an intermediate level (40, 90, 180)
# 358 + 576 it. The interpolated guess is far from feasible (eq. 6 rows up to 15 scaled): eq. 7
# made consistent with the interpolated gaps raises the dynamics' residual to 279. The whole
# homotopy at the fine N: capsule_gripper stops at the cap in its first stage (rho = 1),
# disk_three_ts succeeds in 1,286 + 78 + 206 iterations (170 s). capsule_gripper's last stage at
# N = 160 also stops at the cap from an N = 40 solution (1,267 it there) and through N = 80.
# Why it stalls (print_level 5): its interpolated guess is infeasible (5.5 scaled, eq. 8b rows)
# and far from optimal (f 192, the N = 20 optimum 0.74); IPOPT spends ~330 iterations in its
# restoration phase, leaves it at f 1.6e5 and then stays at mu 1e-4 (monotone) with a Hessian
# regularisation of 1e2-1e4 (the complementarity penalty rho a b is a saddle), creeping down to
# f 3e4 at the cap; mu_init 0.1 or 0.01 there ends at the cap too, at f 17 or 31. Also capped at
# N = 160 (f at the cap): a dynamically consistent fine guess (q by monotone cubic interpolation,
# v by eq. 8a differences, impulses by non-negative least squares on eq. 8b, gamma = |slip|;
# rows violated by more than 1 scaled: 9 instead of 30) f 610, and the whole homotopy from it
# f 124; a cost 1e-3 (gamma / v_ref)^2 that fixes gamma where no contact does, f 1.0e4 (1e-2
# already breaks the N = 20 solve); the adaptive barrier update, f 1.1e3 with or without that
# cost. A Fischer-Burmeister smoothing of 9a-c (a + b - sqrt(a^2 + b^2 + 2 eps) = 0, eps 0.1 ->
# 1e-3) fails at N = 20 already (Infeasible_Problem_Detected): away from contact the smoothed 9c
# asks gamma ~ 10 g_N / mu m/s, beyond the bounds, and from the penalty solution it stops at the cap.
# Uncapped, the fine stage converges (Solve_Succeeded, 5,480 iterations, 385 s, f 16.5) to a point
# that is not complementary (9a residual 0.72) and has lost the gait (P2P3 only, no wall); further
# stages at rho 1e3 and 1e4 (441 and 1,767 iterations) leave 0.68 and 0.61: a stationary point of
# the penalised problem, not a solution of 9a-c, so a higher cap would not help. The Scholtes
# bound (a b <= eps) tightened from it: eps 1 and 0.3 solve (1,408 + 1,784 iterations, f 15.2),
# eps 0.1 ends Infeasible_Problem_Detected (complementarity residual 0.32 there). With MUMPS
# unscaled (``UNSCALED_KKT``) and no cap, the fine stage ends Solved_To_Acceptable_Level after
# 3,247 iterations (266 s, f 31), again not complementary (9a residual 1.4, 9b 0.18).
# Also measured on the fine stage from the same coarse solution, and not kept: the coarse
# multipliers interpolated to the fine N as IPOPT's warm start (as they are, or times h_f / h_c):
# disk_three to the cap. The inertia-free curvature test (neg_curv_test_tol 1e-12): 32 instead of
# 45 ms per iteration, but disk_three to the cap. A first solve that projects the interpolated
# guess onto the constraints, min |v - v_guess|^2 / 2 + m f(v) (scaled v), then the fine stage
# from there: disk_three with m = 0, 152 + 224 iterations (18 s) to a worse optimum (f 7.9, 0.17 as
# set); m = 1e-3: 512 + 1,350 iterations (91 s, f 3.8); m = 0.1: the cap. capsule_gripper with
# m = 1e-2: 924 + 1,434 iterations (152 s), Solved_To_Acceptable_Level at f 3.0, complementary except at one step (a
# 4.8 mm hop on P2P3 carried by a floor impulse of 1.5 lambda_ref, 9a residual 0.48), which a
# further stage at rho = 1e3 keeps (f 23); with m = 0, 1 or 10, or the projection capped at 200
# iterations: the cap; the distance on q alone: 1,139 + 1,470 iterations (168 s) to f 26.7, 9a
# residual 0.59 (on q and v: the cap); IPOPT's own restoration kept nearer the guess
# (resto_proximity_weight 100 or 1e4): the cap at f 170 or 6,818; IPOPT's default bound push
# (1e-2) with mu_init 0.1 or 0.01: the cap. disk_three from a coarse N of 20 (its homotopy stops at the cap) or 30
# (33 + 49 s, f 21.5). fatrop (CasADi's structure-exploiting interior point) on a stage-wise copy
# of the NLP: disk_env's fine stage to the cap at 91 ms per iteration (IPOPT: ~50). On a second
# machine (AMD EPYC, AVX2) capsule_gripper's fine stage stopped at the cap as well with: the contact
# modes of the N = 20 solution (open, sticking, sliding either way) imposed by bounds in a first
# solve (Infeasible_Problem_Detected: that schedule of 250 ms steps is not feasible at 31 ms; with the
# steps around each mode switch left free, the cap), the contacts the N = 20 solution never comes
# within 4.5 cm of (P4P5, P5P6, P6P1) held open, and a coarse N of 40 (its homotopy converges).
FINE_STAGE_IPOPT = {"ipopt.mu_init": 1e-4, "ipopt.bound_push": 1e-6, "ipopt.bound_frac": 1e-6,
                    "ipopt.slack_bound_push": 1e-6, "ipopt.slack_bound_frac": 1e-6}
# The coarse-to-fine stage of the tasks of ``Params.consistent_fine``: its guess made consistent
# (``tasks.ts_consistent_guess``) is feasible but for eq. 8b, yet far from the fine optimum, and
# IPOPT starts it as it starts a cold solve (a barrier parameter of 0.1, its default bound push)
FAR_START_IPOPT = {"ipopt.mu_init": 0.1, "ipopt.bound_push": 1e-2, "ipopt.bound_frac": 1e-2,
                   "ipopt.slack_bound_push": 1e-2, "ipopt.slack_bound_frac": 1e-2}
# MUMPS without its own scaling of the KKT matrix; for the tasks of ``Params.unscaled_fine``
UNSCALED_KKT = {"ipopt.mumps_scaling": 0, "ipopt.mumps_permuting_scaling": 0}


#: The tasks of the time-stepping model (eq. 8-9); the others use the penalty model (eq. 4-7).
TIME_STEPPING = tuple(t for t in ALL_TASKS if tk.TASKS[t].model == "time-stepping")


def _task_list_text(nonempty: bool) -> str:
    return ("a non-empty" if nonempty else "a") + " tuple of " + ", ".join(repr(t) for t in ALL_TASKS)


def _tasks(default: tuple, doc: str, nonempty: bool = False):
    return param(default, each=True, nonempty=nonempty, choices=ALL_TASKS, text=_task_list_text(nonempty), doc=doc)


def _per_task(default: tuple, lo: int, doc: str):
    """A tuple of (task, integer >= ``lo``) pairs, each task at most once."""
    def ok(v) -> bool:
        try:
            pairs = [(t, n) for t, n in v]
        except (TypeError, ValueError):
            return False
        return (len({t for t, _ in pairs}) == len(pairs)
                and all(t in ALL_TASKS and isinstance(n, int) and not isinstance(n, bool) and n >= lo
                        for t, n in pairs))

    return param(default, check=ok, text=f"a tuple of (task, integer >= {lo}) pairs, each task of "
                 + ", ".join(repr(t) for t in ALL_TASKS) + " at most once", doc=doc)


@dataclass(frozen=True)
class Params(ChapterParams):
    """Every knob of the chapter; geometry and weights live in ``tasks.GEOMETRY`` (fixed)."""

    seed: int = param(DEFAULT_SEED, lo=0, doc="no randomness in the solves; kept for the common interface")
    tasks: tuple[str, ...] = _tasks(ALL_TASKS, "the A.7 tasks solved (Sec. VI)", nonempty=True)
    N: tuple[tuple[str, int], ...] = _per_task(
        (("disk_env", 180), ("disk_env_lift", 180), ("capsule_gripper", 160), ("disk_three", 200),
         ("disk_three_ts", 200)), 1, "intervals per task (Sec. VI: h = T/N)")
    max_iter: int = param(3000, lo=1, doc="IPOPT iterations per homotopy stage")
    tol: float = param(1e-6, lo=0.0, lo_open=True, doc="IPOPT tolerance")
    linear_solver: str = param("mumps", choices=("mumps", "ma27", "ma57", "ma77", "ma86", "ma97", "pardiso", "spral"),
                               doc="IPOPT's linear solver (no HSL here: MA57 of Sec. V-C unavailable)")
    graph: str = param("expand", choices=("sx", "expand", "mx"),
                       doc="'sx': SX stage functions in an MX graph (Sec. V-D); 'expand': one SX graph, "
                           "the same functions with 2x faster derivatives here (benchmark)")
    resimulate: bool = param(True, choices=(False, True), doc="re-simulate the optimised inputs open loop")
    animation_frames: int = param(40, lo=2, doc="frames of each task's meshcat animation")
    coarse_N: tuple[tuple[str, int], ...] = _per_task(
        (), 1, "coarse-to-fine warm start: the whole homotopy at this N, interpolated to the task's N, "
               "where the last stage is solved (empty: solve directly)")
    max_wall_time: float | None = param(None, lo=0.0, lo_open=True, none_ok=True, unit="s",
                                        doc="per IPOPT call (None: unlimited); a capped solve reports its status")
    workers: int = param(2, lo=1, doc="processes solving tasks side by side (the tasks are independent)")
    # The fine-stage options below were each chosen by measuring IPOPT's path per task (iterations,
    # time, optimum; on two machines): that path changes with any of them, so each applies only to
    # the tasks where it converged, or converged faster (``benchmarks/bench_contact_optimisation.py``).
    condense_midpoints: tuple[str, ...] = _tasks(
        ("disk_three",), "penalty tasks whose fine stage takes x_bar_k of eq. 6 as (x_k + x_k+1)/2, not a "
                         "variable (a smaller KKT system; disk_three converges only so)")
    unscaled_fine: tuple[str, ...] = _tasks(
        ("disk_env", "disk_env_lift", "disk_three_ts"),
        "tasks whose fine stage runs MUMPS unscaled (UNSCALED_KKT: 1.5-1.8x faster there, the same optimum)")
    fine_mumps_workspace: int = param(100, lo=0, unit="%",
                                      doc="MUMPS workspace over its estimate in the fine stage (IPOPT's 1000 % "
                                          "costs page faults; 0 makes MUMPS refactorise)")
    fine_weight_steps: tuple[tuple[str, int], ...] = _per_task(
        (("disk_env", 1), ("disk_env_lift", 1)), 0,
        "earlier exact-penalty weights the fine stage solves first (fine_homotopy): the slack absorbs "
        "the interpolated guess's infeasibility (0: the final weight only)")
    consistent_fine: tuple[str, ...] = param(
        ("capsule_gripper",), each=True, choices=TIME_STEPPING,
        text="a tuple of time-stepping tasks: " + ", ".join(repr(t) for t in TIME_STEPPING),
        doc="time-stepping tasks whose fine stage starts from the interpolated guess made consistent "
            "(tasks.ts_consistent_guess, FAR_START_IPOPT); capsule_gripper converges only so")

    @classmethod
    def paper(cls) -> "Params":
        """The paper's N (and so h = T/N): 180, 160, 200 (Sec. VI-A.1, VI-A.2, VI-B), each
        warm-started by interpolation from the coarse N of fast mode (40), capsule_gripper from N = 40
        too (twice its fast-mode coarse N; 4x coarser, as the others are 4.5-5x). From N = 20 its paper-N stage converged in
        1,427 iterations to another gait (corner P2, not the wall P3P4 and corner P3 the paper
        describes); from N = 40 in 2,084 to one that uses P3P4 and corner P3, at a lower cost (f 1.06
        against 1.26; ``consistent_fine``). At most 2,500 IPOPT iterations per stage, so that a
        paper run ends; a capped solve reports ``Maximum_Iterations_Exceeded`` and the chapter says so."""
        return cls(coarse_N=tuple({**dict(cls.fast().coarse_N), "capsule_gripper": 40}.items()), max_iter=2500)

    @classmethod
    def fast(cls) -> "Params":
        """Same tasks, horizons T and code path as ``paper``, fewer intervals N (larger h): the
        whole homotopy at the coarse N (that of ``paper`` but capsule_gripper's, 20), then the
        last stage at the fast N (2-2.5x finer than the coarse N, 2-2.25x coarser than the paper's;
        capsule_gripper's 40 is its paper-mode coarse N, 4x coarser than the paper's)."""
        # Measured (fast N from the coarse N, iterations at each level, s): disk_env 40 -> 80, 437
        # + 226, 25 s; disk_env_lift 40 -> 80, 702 + 156, 24 s; capsule_gripper 20 -> 40, 726 +
        # 1,054, 52 s; disk_three 40 -> 100, 1,353 + 546, 63 s; disk_three_ts 40 -> 80, 1,422 +
        # 926, 51 s. Nearer levels failed: disk_three 40 -> 80 (Restoration_Failed), 30 -> 40
        # (Infeasible_Problem_Detected), disk_env 30 -> 40 and disk_three_ts 20 -> 40 (the cap);
        # disk_env and disk_three do not converge at a coarse N of 20. disk_three_ts at 40 (not
        # 20): its paper-N stage then starts from a 5x coarser solution, as disk_three's does; from
        # N = 20 (10x) it needed rho 1 -> 10 -> 100 again at N = 200 on the second machine (109 s;
        # from 40, the final stage alone: 842 iterations, 58 s, benchmark)
        return cls(N=(("disk_env", 80), ("disk_env_lift", 80), ("capsule_gripper", 40), ("disk_three", 100),
                      ("disk_three_ts", 80)),
                   coarse_N=(("disk_env", 40), ("disk_env_lift", 40), ("capsule_gripper", 20), ("disk_three", 40),
                             ("disk_three_ts", 40)), max_iter=1500, animation_frames=16)

    def n_of(self, task: str) -> int:
        return dict(self.N)[task]


@dataclass
class TaskResult:
    task: str
    spec: tk.TaskSpec
    N: int
    h: float
    size: dict
    stats: list
    success: bool
    build_time: float
    residuals: dict
    resim: dict
    emergent: dict
    series: dict  # time series for the figures (physical units)
    geometry: dict

    @property
    def status(self) -> str:
        return self.stats[-1]["status"] if self.stats else "not run"

    @property
    def iterations(self) -> int:
        return int(sum(s["iterations"] for s in self.stats))

    @property
    def solve_time(self) -> float:
        return float(sum(s["time"] for s in self.stats))

    def record(self) -> dict:
        return {"task": self.task, "title": self.spec.title, "model": self.spec.model, "N": self.N, "h": self.h,
                "T": self.spec.T, "size": self.size, "stats": self.stats, "success": self.success,
                "status": self.status, "iterations": self.iterations, "solve_time": self.solve_time,
                "build_time": self.build_time, "residuals": self.residuals, "resim": self.resim,
                "emergent": self.emergent}


EXACT_PENALTY_WEIGHTS = ("rho_funnel", "rho")  # the last homotopy parameter of each model (tasks.py)


def fine_homotopy(prob, steps: int) -> list[np.ndarray]:
    """The parameter vectors of the coarse-to-fine stage: the final homotopy stage, preceded by
    ``steps`` earlier values of its exact-penalty weight (the last parameter: the funnel slack's
    weight, or rho of 9a-c), with every other parameter at its final value."""
    if prob.p_names[-1] not in EXACT_PENALTY_WEIGHTS:
        raise ValueError(f"{prob.name}: the last homotopy parameter is {prob.p_names[-1]!r}, not an exact-penalty "
                         f"weight {EXACT_PENALTY_WEIGHTS}")
    final = np.asarray(prob.homotopy[-1], float)
    earlier = list(dict.fromkeys(float(p[-1]) for p in prob.homotopy[:-1] if float(p[-1]) != final[-1]))
    if isinstance(steps, bool) or not isinstance(steps, int) or not 0 <= steps <= len(earlier):
        raise ValueError(f"Params.fine_weight_steps for {prob.name} must be an int in 0..{len(earlier)} (its earlier "
                         f"{prob.p_names[-1]} values {earlier}), got {steps!r}")
    return [np.r_[final[:-1], w] for w in earlier[len(earlier) - steps:]] + [final]


def solve_task(task: str, N: int, params: Params, require_success: bool = False):
    """Build and solve one task; returns (model, problem, optimiser, solution).

    With ``params.coarse_N`` set for the task (and smaller than N), the full homotopy is solved at
    the coarse N, its solution interpolated to N (``interpolate_guess``) and the last homotopy
    stage solved at N, after the earlier exact-penalty weights ``params.fine_weight_steps`` asks for
    (``fine_homotopy``); the coarse stages are kept in ``solution.stats`` (marked ``"N"``).
    """
    Nc = dict(params.coarse_N).get(task, 0)
    kw = dict(graph=params.graph, linear_solver=params.linear_solver, max_iter=params.max_iter, tol=params.tol)
    cap = {} if params.max_wall_time is None else {"ipopt.max_wall_time": float(params.max_wall_time)}
    model, prob = tk.build(task, N)
    if 0 < Nc < N:
        _, cprob = tk.build(task, Nc)
        csol = TrajectoryOptimiser(cprob, **kw, extra_opts=cap).solve(require_success=require_success)
        if csol.success:
            # the interpolated guess is close to the optimum: start IPOPT with a small barrier
            # parameter and a tight bound push so that it is not pushed away from it (but for the
            # tasks whose guess is made consistent first: see ``FAR_START_IPOPT``)
            consistent = task in params.consistent_fine
            fine = {**(FAR_START_IPOPT if consistent else FINE_STAGE_IPOPT),
                    **(UNSCALED_KKT if task in params.unscaled_fine else {}), **cap}
            if params.linear_solver == "mumps":
                fine["ipopt.mumps_mem_percent"] = params.fine_mumps_workspace
            opt = TrajectoryOptimiser(prob, **kw, condense=task in params.condense_midpoints, extra_opts=fine)
            stages = fine_homotopy(prob, dict(params.fine_weight_steps).get(task, 0))
            guess = interpolate_guess(cprob, csol.W, prob)
            if consistent:
                guess = tk.ts_consistent_guess(model, prob, guess)
            sol = opt.solve(require_success=require_success, homotopy=stages, guess=guess)
            sol.stats = [dict(s, N=Nc) for s in csol.stats] + [dict(s, N=N, stage=len(prob.homotopy) - 1) for s in sol.stats]
            sol.success = sol.success and csol.success
            return model, prob, opt, sol
    opt = TrajectoryOptimiser(prob, **kw, extra_opts=cap)
    sol = opt.solve(require_success=require_success)
    for s in sol.stats:
        s["N"] = N
    if 0 < Nc < N:
        # the coarse homotopy failed: the task was solved directly at N; its failed stages stay in
        # the record (and the chapter names them), their iterations and time counted
        sol.stats = [dict(s, N=Nc, coarse_failed=True) for s in csol.stats] + sol.stats
    return model, prob, opt, sol


def _tracked(t: "TaskResult") -> str:
    """When the open-loop re-simulation left the optimised path (``resim.Resim.t_track``), as text."""
    v = t.resim.get("t_track", float("nan")) if t.resim else float("nan")
    return "-" if not np.isfinite(v) else f"{v:.2f}"


def _growth(v: float) -> str:
    """The start shift's growth in mm, as text ("diverged" for a replay that overflowed)."""
    return "diverged" if v == np.inf else f"{v * 1000:.3g}"


def _instability_text(tasks: list["TaskResult"]) -> str:
    """How much each open loop amplifies ``resim.PERTURBATION``, from the measured perturbed runs."""
    um = f"{rs.PERTURBATION * 1e6:g} um"
    gain = {t.task: t.resim["shift_growth_pos"] / rs.PERTURBATION for t in tasks
            if t.resim and not np.isnan(t.resim.get("shift_growth_pos", np.nan))}
    bad = [k for k, g in gain.items() if g > AMPLIFIED]
    good = [k for k in gain if k not in bad]
    out = ""
    if bad:
        by = {t.task: t for t in tasks}
        res = ", ".join(f"{k} {by[k].residuals.get('dynamics_eq6_max', by[k].residuals.get('dynamics_eq8_max', np.nan)):.1e}"
                        for k in bad)
        far = [gain[k] * rs.PERTURBATION for k in bad if np.isfinite(gain[k])]
        gone = [k for k in bad if not np.isfinite(gain[k])]
        ends = sorted({f"{min(far):.2g}", f"{max(far):.2g}"}, key=float) if far else []
        how = " and ".join(([f"take it {'-'.join(ends)} m away from the unshifted replay"] if far else [])
                           + ([f"make the replay of {', '.join(gone)} diverge"] if gone else []))
        out += (f" The open loop of {', '.join(bad)} is unstable: started with the object moved by {um}, the same "
                f"controls {how} (the start-shift column), so the "
                f"solution's own dynamics residual ({res}) can be enough to make the replay leave the path: a "
                "drift there is the open loop's, not a wrong solution (the residuals measure the solution).")
    if good:
        out += f" {', '.join(good)}: the {um} shift grows less than {AMPLIFIED:g}-fold."
    return out


def _analyse(task: str, model, prob, sol, params: Params) -> tuple[dict, dict, dict, dict]:
    p = np.asarray(prob.homotopy[sol.stats[-1]["stage"]])
    spec = tk.TASKS[task]
    if spec.model == "penalty":
        tr = rs.penalty_trajectories(model, prob, sol.W, p)
        res = rs.penalty_residuals(model, prob, sol.W, p)
        em = rs.emergent_penalty(tr, F_ON, model.n_fingers)
        X = tr["X"]
        series = {"t": tr["t"], "tm": tr["tm"], "q": X[0:3].T, "fingers": X[6 : 6 + 2 * model.n_fingers].T,
                  "fN": tr["fN"], "fT": tr["fT"], "slip": tr["slip"], "names": tr["names"], "ref": prob.ref,
                  "n_fingers": model.n_fingers}
        em.update(_penalty_claims(task, tr, model, prob))
        resim = partial(rs.resimulate_penalty, model, prob, sol.W, p)
    else:
        lam_ref = prob.meta["lam_ref"]
        tr = rs.ts_trajectories(model, prob, sol.W, p)
        res = rs.ts_residuals(model, prob, sol.W, p, lam_ref)
        em = _ts_emergent(task, tr, model, lam_ref)
        Q = tr["Q"]
        tips = np.array([np.concatenate([np.asarray(x).ravel() for x in model.hand.tip_positions(Q[3:, k])])
                         for k in range(Q.shape[1])]) if task == "capsule_gripper" else Q[3:].T
        series = {"t": tr["t"], "tm": tr["t"][1:], "q": Q[0:3].T, "fingers": tips, "fN": tr["lamN"] / prob.h,
                  "fT": tr["lamT"] / prob.h, "slip": tr["slip"], "names": tr["names"], "ref": prob.ref,
                  "n_fingers": model.n_tips, "hand_q": Q[3:].T}
        resim = partial(rs.resimulate_ts, model, prob, sol.W, p, lam_ref)
    sim_d = {}
    if params.resimulate and sol.success:
        sim = resim()
        series["q_resim"] = sim.q_sim
        pert = resim(x0_shift=rs.PERTURBATION)  # the same open loop from 1 um off: its own stability
        # how far apart the two replays get: the growth of the shift itself (not the nominal drift)
        spread = np.linalg.norm(pert.q_sim[:, :2] - sim.q_sim[:, :2], axis=1)
        # a replay that overflows has diverged: an infinite growth, not a missing number
        sim_d = dict(sim.to_dict(), shift_growth_pos=float(np.max(np.where(np.isfinite(spread), spread, np.inf))))
    return res, sim_d, em, series


def _penalty_claims(task, tr, model, prob) -> dict:
    """Task-specific measurements: handover and rolling on e1 (i), lift (i'), gait (iii)."""
    names, fn, tm = tr["names"], tr["fN"], tr["tm"]
    act = fn > F_ON
    out = {}
    if task.startswith("disk_env"):
        i0, i1, ie0, ie1 = names.index("H0"), names.index("H1"), names.index("e0"), names.index("e1")
        t0 = tm[act[i0]] if act[i0].any() else np.array([np.inf])
        t1 = tm[act[i1]] if act[i1].any() else np.array([np.inf])
        out["first_contact"] = {"H0": float(t0.min()), "H1": float(t1.min())}
        out["last_contact"] = {"H0": float(t0.max()) if np.isfinite(t0).all() else None,
                               "H1": float(t1.max()) if np.isfinite(t1).all() else None}
        out["handover"] = bool(np.isfinite(t0.min()) and np.isfinite(t1.min()) and t0.min() < t1.min() and t1.max() > t0.max())
        h = tm[1] - tm[0]
        out["both_fingers_in_contact_s"] = float(np.sum(act[i0] & act[i1]) * h)  # overlap at the handover
        out["finger_contact_s"] = {"H0": float(act[i0].sum() * h), "H1": float(act[i1].sum() * h)}
        out["finger_max_force"] = {"H0": float(fn[i0].max()), "H1": float(fn[i1].max())}
        # the handover instant: H0's last contact before H1 carries the object alone to the end
        out["handover_time"] = float(t0.max()) if out["handover"] else None
        # rolling on e1: while e1 carries the object (and e0 does not), no slip and theta follows -s/R
        roll = act[ie1] & ~act[ie0]
        out["e1_only_fraction"] = float(roll.mean())
        out["e1_rolling_max_slip"] = float(np.abs(tr["slip"][ie1][roll]).max()) if roll.any() else None
        Xb = tr["Xbar"]
        if roll.sum() > 1:
            ds = np.diff(Xb[0][roll]) / np.cos(np.radians(20))
            dth = np.diff(Xb[2][roll])
            out["e1_rolling_distance"] = float(np.abs(ds).sum())
        out["env_share_of_support"] = float(fn[[ie0, ie1]].sum() / max(fn.sum(), 1e-12))
        y0 = tr["X"][1, 0]
        lifted = (~act[ie0]) & (~act[ie1]) & (Xb[1] > y0 + 0.01)
        out["lifted_fraction"] = float(lifted.mean())
        out["e1_impulse"] = float(fn[ie1].sum() * (tm[1] - tm[0]))
    if task == "disk_three":
        F = model.n_fingers
        out["gait_switches"] = {names[i]: int(np.sum(np.diff(act[i].astype(int)) != 0)) for i in range(F)}
        out["min_pair_force"] = float(min((fn[i] + fn[(i + 1) % F]).min() for i in range(F)))
        out["final_rotation_deg"] = float(np.degrees(tr["X"][2, -1]))
        out["max_finger_slip_in_contact"] = float(max(np.abs(tr["slip"][i][act[i]]).max() if act[i].any() else 0.0
                                                      for i in range(F)))
    return out


def _ts_emergent(task, tr, model, lam_ref) -> dict:
    names, lam, h = tr["names"], tr["lamN"], tr["h"]
    act = lam > LAMBDA_ON_FRACTION * lam_ref
    nt = model.n_tips
    out = {"impulse": {n: float(lam[i].sum()) for i, n in enumerate(names)},
           "contact_fraction": {n: float(act[i].mean()) for i, n in enumerate(names)},
           "switches": {n: int(np.sum(np.diff(act[i].astype(int)) != 0)) for i, n in enumerate(names)}}
    out["env_impulse_total"] = float(lam[nt:].sum())
    out["finger_impulse_total"] = float(lam[:nt].sum())
    out["edges_used"] = [n for i, n in enumerate(names[nt:], nt) if act[i].any()]
    # sliding while in contact: distance slid at each contact (sum |slip| h over active steps)
    out["slid_distance"] = {n: float(np.abs(tr["slip"][i][act[i]]).sum() * h) for i, n in enumerate(names)}
    out["max_slip_in_contact"] = {n: float(np.abs(tr["slip"][i][act[i]]).max()) if act[i].any() else 0.0
                                  for i, n in enumerate(names)}
    out["final_rotation_deg"] = float(np.degrees(tr["Q"][2, -1]))
    if task == "capsule_gripper":
        out.update(_capsule_gait(tr, act, names, nt))
    return out


def _capsule_gait(tr, act, names, nt) -> dict:
    """Task (ii), the gait of Sec. VI-A.2 measured: the hit on wall P3P4, the corner P3 (P2P3 and
    P3P4 both carrying impulse), the rotation done with one finger while the object rests on the
    environment, sliding on P2P3/P3P4, and the fingers in contact during the final slide back."""
    i23, i34 = names.index("P2P3"), names.index("P3P4")
    Q, h = tr["Q"], tr["h"]
    dth = np.abs(np.diff(Q[2]))  # rotation over interval k (impulses of column k act in it)
    n_f = act[:nt].sum(axis=0)
    on_env = act[nt:].any(axis=0)
    corner = act[i23] & act[i34]
    last = tr["t"][1:] > 0.8 * tr["t"][-1]
    slid = {n: float(np.abs(tr["slip"][i][act[i]]).sum() * h) for i, n in ((i23, "P2P3"), (i34, "P3P4"))}
    return {"wall_P3P4_steps": int(act[i34].sum()),
            "wall_P3P4_impulse": float(tr["lamN"][i34].sum()),
            "corner_P3_s": float(corner.sum() * h),
            "rotation_in_corner_deg": float(np.degrees(dth[corner].sum())),
            "rotation_one_finger_on_env_deg": float(np.degrees(dth[(n_f == 1) & on_env].sum())),
            "rotation_total_deg": float(np.degrees(dth.sum())),
            "slid_on_edges_cm": {k: 100 * v for k, v in slid.items()},
            "max_x_towards_P3_cm": float(100 * (Q[0].max() - Q[0, 0])),
            "fingers_in_contact_final_slide": int(act[:nt, last].any(axis=1).sum())}


# ============================================================================ run
def solve_and_analyse(task: str, params: Params, progress: bool = True) -> TaskResult:
    """One task: solve (homotopy, IPOPT), re-simulate and measure; top level so that a worker
    process can run it."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    N = params.n_of(task)
    if progress:
        print(f"[A.7] {task}: N={N} ...", flush=True)
    model, prob, opt, sol = solve_task(task, N, params)
    res, sim, em, series = _analyse(task, model, prob, sol, params)
    G = tk.GEOMETRY.get("disk_three" if task.startswith("disk_three") else
                        "disk_env" if task.startswith("disk_env") else task)
    size = dict(sol.size, blocks=[list(b) for b in prob.layout.blocks], condensed=bool(opt.condensed))
    if tk.TASKS[task].model == "penalty":
        size["u_blocks"] = {"a": 2 * model.n_fingers, "ln f_N": model.n_contacts, "sigma": model.n_contacts,
                            "funnel_slack": model.n_contacts}
    if progress:
        print(f"[A.7] {task}: {sol.status} after {sol.iterations} iterations, {sol.solve_time:.1f} s; "
              f"n = {sol.size['n']}", flush=True)
    return TaskResult(task, tk.TASKS[task], N, prob.h, size, sol.stats, sol.success,
                      opt.build_time, res, sim, em, series, G)


@cached_run("contact_optimisation")
def run(params: Params, out: Path | None = None, progress: bool = True) -> "Results":
    """Solve every task of ``params.tasks`` (homotopy, IPOPT), re-simulate and measure.

    The tasks are independent: with ``params.workers`` > 1 they run in that many processes
    (IPOPT and MUMPS use one core each here), largest N first, results in ``params.tasks`` order."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    order = sorted(params.tasks, key=lambda t: -params.n_of(t))
    done = dict(zip(order, map_in_processes(partial(solve_and_analyse, params=params, progress=progress),
                                            order, params.workers)))
    results = [done[t] for t in params.tasks]
    r = Results(params, results)
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "contact_optimisation_records.json").write_text(json.dumps(to_jsonable(r.to_dict()), indent=1))
    return r


# ============================================================================ results
@dataclass
class Results:
    params: Params
    tasks: list[TaskResult]

    def by_task(self, task: str) -> TaskResult:
        for t in self.tasks:
            if t.task == task:
                return t
        raise KeyError(f"task {task!r} was not run (ran: {[t.task for t in self.tasks]})")

    def to_dict(self) -> dict:
        return {"params": to_jsonable(self.params), "tasks": [to_jsonable(t.record()) for t in self.tasks]}

    def comparisons(self) -> list[Comparison]:
        rows = []
        for t in self.tasks:
            key = t.spec.paper_key
            if key is None:
                continue
            pv = A7[key]
            rows.append(Comparison(f"{t.task}: problem size n", pv["n"], t.size["n"],
                                   note=f"ours at N={t.N}; {_count_note(t)}"))
            rows.append(Comparison(f"{t.task}: intervals N", pv["N"], t.N))
            rows.append(Comparison(f"{t.task}: time step h", pv["h"], round(t.h, 4)))
            rows.append(Comparison(f"{t.task}: horizon T", pv["T"], t.spec.T))
            rows.append(Comparison(f"{t.task}: model", pv["model"], t.spec.model))
        return rows

    def tables(self) -> dict[str, str]:
        rows = []
        for t in self.tasks:
            rows.append([t.task, t.spec.model, t.N, f"{t.h * 1000:.0f}", t.size["n"],
                         _paper_n(t), t.status, t.iterations, f"{t.solve_time:.1f}"])
        solve = markdown_table(["task", "model", "N", "h [ms]", "n (ours)", "n (paper)", "IPOPT status",
                                "iterations", "solve time [s]"], rows)
        chk = []
        for t in self.tasks:
            r, s = t.residuals, t.resim
            if t.spec.model == "penalty":
                resid = f"eq6 {r['dynamics_eq6_max']:.1e}, eq7 {r['normal_force_eq7_max']:.1e} N, funnel excess {r['funnel_eq4_max_excess']:.1e} m/s"
            else:
                resid = (f"eq8 {r['dynamics_eq8_max']:.1e}, min(a,b) 9a {r['complementarity_9a_natural_max']:.1e}, "
                         f"9b {r['complementarity_9b_natural_max']:.1e}, 9c {r['complementarity_9c_natural_max']:.1e}")
            chk.append([t.task, resid, f"{s.get('one_step_pos', float('nan')) * 1000:.3f}",
                        f"{s.get('drift_pos', float('nan')) * 1000:.2f}", _tracked(t),
                        _growth(s.get('shift_growth_pos', float('nan'))),
                        f"{np.degrees(s.get('drift_angle', float('nan'))):.2f}", f"{s.get('step_residual', float('nan')):.1e}"])
        resim = markdown_table(["task", "residuals of the optimised solution", "one-step defect [mm] (off-branch start)",
                                "open-loop re-sim drift pos [mm] (on-branch start)",
                                f"open loop within {rs.TRACK_TOL * 100:g} cm until [s]",
                                f"a {rs.PERTURBATION * 1e6:g} um start shift grows to [mm]",
                                "re-sim drift angle [deg]", "forward-step residual"], chk)
        em = []
        for t in self.tasks:
            e = t.emergent
            em.append([t.task, f"{e['env_impulse_total']:.3g}", f"{e['finger_impulse_total']:.3g}", _claim_text(t)])
        emerg = markdown_table(["task", "environment impulse [N s]", "finger impulse [N s]", "measured behaviour"], em)
        return {"solves": solve, "checks": resim, "emergent": emerg}

    def figures(self) -> dict:
        from . import plots

        figs = {}
        for t in self.tasks:
            figs[f"{t.task}"] = plots.task_figure(t)
        return figs

    def scenes(self) -> dict[str, str]:
        from . import plots

        return {f"{t.task}_animation": plots.animation_html(t, self.params.animation_frames) for t in self.tasks}

    def checks(self, mode: str) -> dict[str, bool]:
        """Invariants and the paper's claims. In paper mode a solve may stop at the iteration cap
        (``Params.paper``); that task's invariants are then reported as measured, not required:
        they describe an unconverged iterate."""
        c = {}
        for t in self.tasks:
            task_c = self._task_checks(t)
            if mode == "paper" and not t.success:
                task_c = {(k if k.startswith(("claim", "measured")) else f"measured: (not converged) {k}"): v
                          for k, v in task_c.items()}
            c.update(task_c)
        return {**c, **self._claims()}

    def _task_checks(self, t: TaskResult) -> dict[str, bool]:
        c = {}
        c[f"{t.task}: IPOPT converged ({t.status})"] = bool(t.success)
        # the residual bound is the tolerance IPOPT certified: tol for Solve_Succeeded, its
        # acceptable tolerance for Solved_To_Acceptable_Level (``transcription.ACCEPTABLE_TOL``)
        eps = self.params.tol if t.status == "Solve_Succeeded" else ACCEPTABLE_TOL
        if t.spec.model == "penalty":
            c[f"{t.task}: eq. 6 residual < {eps:g}"] = t.residuals["dynamics_eq6_max"] < eps
            c[f"{t.task}: eq. 3 friction holds (|sigma| <= 1)"] = t.residuals["friction_eq3_max_ratio"] <= 1 + 1e-6
            # The funnel (eq. 4-5) is enforced through a penalised slack; whether the optimum is
            # truly slip-free is the paper's claim for these tasks, measured here.
            c[f"claim: {t.task}: no slip (funnel excess < 1 cm/s)"] = t.residuals["funnel_eq4_max_excess"] < 0.01
        else:
            c[f"{t.task}: eq. 8 residual < {eps:g}"] = t.residuals["dynamics_eq8_max"] < eps
            c[f"{t.task}: complementarity min(a,b) < 0.05 (scaled, penalised 9a-c)"] = (
                t.residuals["complementarity_natural_max"] < 0.05)
        if t.resim:
            # Re-simulation is run and its drift reported; agreement is measured, not assumed.
            c[f"measured: {t.task}: forward re-simulation steps solved (residual < 1e-3)"] = t.resim["step_residual"] < 1e-3
            # penalty: Newton started off the optimised branch (extrapolation) -- the implicit step's
            # roots are not unique at large h; time stepping: the step's NCP re-solved from the optimum
            c[f"measured: {t.task}: one forward step from the optimised state lands on the optimised step (< 1 mm)"] = t.resim["one_step_pos"] < 1e-3
            c[f"measured: {t.task}: open-loop re-simulation stays within {rs.TRACK_TOL * 100:g} cm of the optimised path"] = (
                t.resim["drift_pos"] < rs.TRACK_TOL)
            if "shift_growth_pos" in t.resim:
                c[f"measured: {t.task}: open loop stable to a {rs.PERTURBATION * 1e6:g} um start shift "
                  f"(grows < {AMPLIFIED:g}-fold)"] = t.resim["shift_growth_pos"] < AMPLIFIED * rs.PERTURBATION
        fin = t.series["q"][-1]
        if t.task.startswith("disk_env"):
            c[f"{t.task}: terminal x reached"] = abs(fin[0] - tk.GEOMETRY["disk_env"]["x_final"]) < 1e-6
        if t.task.startswith("disk_three"):
            c[f"{t.task}: rotated by 360 deg"] = abs(np.degrees(fin[2]) - 360) < 1e-3
        if t.task == "capsule_gripper":
            c[f"{t.task}: rotated by 180 deg"] = abs(np.degrees(fin[2]) + 90) < 1e-3
        return c

    def _claims(self) -> dict[str, bool]:
        """The paper's claims about emergent behaviour: measured in both modes, required in neither."""
        c = {}
        for t in self.tasks:
            e = t.emergent
            if t.task == "disk_env":
                c["claim: (i) environment carries the object (e0/e1 impulse > finger impulse)"] = e["env_impulse_total"] > e["finger_impulse_total"]
                c["measured: (i) both fingers touch the disk (f_N > 0.1 N)"] = all(np.isfinite(v) for v in e["first_contact"].values())
                c["claim: (i) handover H0 -> H1 emerges"] = bool(e["handover"])
                c["claim: (i) rolling on e1 without slip (< 5 mm/s while e1 alone carries the disk)"] = (
                    e["e1_rolling_max_slip"] is not None and e["e1_rolling_max_slip"] < 5e-3)
            if t.task == "disk_env_lift":
                c["claim: (i') object lifted off the edges for >= 10 % of T"] = e["lifted_fraction"] >= 0.1
                c["measured: (i') e1 impulse below 10 % of the weight's impulse"] = (
                    e["e1_impulse"] < 0.1 * tk.GEOMETRY["disk_env"]["disk"]["mass"] * tk.G0 * t.spec.T)
            if t.task == "capsule_gripper":
                # Sec. VI-A.2: "lays on P2P3 after hitting P3P4 (bumps in lambda_N^23 and lambda_N^34). Then,
                # with the circular part pushed to corner P3, the object is rotated with only one finger by
                # sliding it on edges P2P3 and P3P4. Finally both fingers grasp the object and [...] slide it
                # on edge P2P3 to the initial position."
                c["claim: (ii) the capsule hits wall P3P4 (lambda_N^34 > 0.1 lambda_ref at some step)"] = e["wall_P3P4_steps"] >= 1
                c["claim: (ii) corner P3 used (P2P3 and P3P4 carry impulse at the same step)"] = e["corner_P3_s"] > 0
                c["claim: (ii) >= 45 deg of the rotation done with one finger, the object on the environment"] = (
                    e["rotation_one_finger_on_env_deg"] >= 45)
                c["claim: (ii) the capsule slides on P2P3 (> 1 cm) and on P3P4 (> 1 mm)"] = (
                    e["slid_on_edges_cm"]["P2P3"] > 1 and e["slid_on_edges_cm"]["P3P4"] > 0.1)
                c["claim: (ii) both fingers in contact during the final slide back (last 20 % of T)"] = (
                    e["fingers_in_contact_final_slide"] == 2)
            if t.task == "disk_three":
                c["claim: (iii) a gait emerges (every finger breaks contact at least once)"] = all(v >= 2 for v in e["gait_switches"].values())
            if t.task == "disk_three_ts":
                c["claim: (iii') sliding is used (slip in contact > 1 cm/s)"] = max(e["max_slip_in_contact"].values()) > 0.01
        return c

    def discussion(self) -> str:
        lines = ["### Where we differ from the paper, and why", ""]
        for t in self.tasks:
            pn = _paper_n(t)
            lines.append(f"- **{t.task}** ({t.spec.model}, N = {t.N}, h = {t.h * 1000:.0f} ms): n = {t.size['n']}"
                         + (f" vs the paper's {pn} ({_count_note(t)})" if pn != "-" else "")
                         + f"; IPOPT {t.status} after {t.iterations} iterations in {t.solve_time:.1f} s over "
                         f"{len(t.stats)} homotopy stages{_fallback_text(t)}. {_claim_text(t)}.")
        rs_lines = []
        for t in self.tasks:
            if t.resim:
                rs_lines.append(f"{t.task} {t.resim['drift_pos'] * 1000:.1f} mm (within {rs.TRACK_TOL * 100:g} cm until "
                                f"{_tracked(t)} of {t.spec.T:g} s; a {rs.PERTURBATION * 1e6:g} um start shift "
                                + ("makes it diverge" if t.resim.get("shift_growth_pos") == np.inf else
                                   f"grows to {_growth(t.resim.get('shift_growth_pos', float('nan')))} mm")
                                + f"; off-branch one-step defect "
                                f"{t.resim['one_step_pos'] * 1000:.1f} mm, worst step residual {t.resim['step_residual']:.1e})")
        if rs_lines:
            lines += ["", "- Forward re-simulation (controls replayed, each implicit step solved on its own, started at the "
                      "optimised step shifted to the re-simulated state): drift of the object's position " + "; ".join(rs_lines)
                      + ". At these h the implicit step of the stiff spring (penalty) or the step's complementarity "
                      "problem (time stepping) has several solutions; a start off the optimised branch lands on another "
                      "one (the one-step defect), and once the open loop leaves the branch the drift grows."
                      + _instability_text(self.tasks)]
        lines += ["",
                  "- The figures' geometry (edges, sizes, masses, limits, weights) is not in the text; ours is in "
                  "`tasks.GEOMETRY`, fixed for all modes.",
                  "- Linear solver: MUMPS (the paper used MA57 from HSL, unavailable here)"
                  + (f"; the paper-N stage of {', '.join(t for t in self.params.unscaled_fine if t in self.params.tasks)} "
                     "runs it without its own scaling of the KKT matrix (`Params.unscaled_fine`: the same iterations "
                     "at 2/3 of the cost each, measured)" if self.params.coarse_N and self.params.unscaled_fine else "")
                  + (f"; the paper-N stage asks it for {self.params.fine_mumps_workspace} % over its workspace estimate "
                     "(IPOPT's default: 1000 %, allocated afresh at each factorisation; `Params.fine_mumps_workspace`: "
                     "the same iterations in less time, measured in the benchmark)" if self.params.coarse_N else "")
                  + ".",
                  "- Penalty model: the tangential force is written f_T = mu sigma f_N with |sigma| <= 1 (eq. 3 exact) and "
                  "the funnel (eq. 4-5) carries an elastic slack with an exact L1 penalty; the homotopy opens the funnel "
                  "first and closes it to c3 = 1 mm/s; the normal-force controls are ln f_N, so that eq. 7 is affine in the "
                  "gap. These are reformulations for the interior point method, the model is eq. 2-7. "
                  "With the paper's crude guess (x_0 at every stage) the fingers of task (i) start 10 cm away where the "
                  "exponential spring gives no gradient, and the optimiser then kept the funnel slack (the disk slid along the "
                  "edges under the environment's free friction) instead of using the fingers. Task (i) therefore starts from a "
                  "kinematically consistent guess (disk rolling on e1 along the suggested x; a finger carried over the disk "
                  "without slip while inside its workspace, the other engaging when it leaves it) and from the second funnel "
                  "stage; (i') from a squeeze-and-lift guess. Where and how long the fingers push, and whether the handover "
                  "and the lift survive, is the optimiser's and is measured above.",
                  "- Task (ii): the hexagon (our choice) has corner P3 6 cm right of the start, so the capsule cannot lie "
                  "down on P2P3 without meeting wall P3P4; the guess is the gait of Sec. VI-A.2 on the suggested rotation "
                  "(tipped onto P2P3 against P3P4, pivoted about its end in corner P3, slid back), impulses and timing free. "
                  "With the earlier, wider hexagon and the paper's kind of guess (hand closed on the capsule, rotating with "
                  "q_O) the optimum turned the capsule on P2P3 alone."
                  + (" At the task's N the interpolated coarser solution cuts into the edges (a capsule pivoting "
                     "between two coarse steps, interpolated linearly), and from it IPOPT did not converge; the fine "
                     "stage starts from it made consistent (`tasks.ts_consistent_guess`: no penetration, eq. 8a, the "
                     "cones and slip rates of 9a-c; `Params.consistent_fine`) with IPOPT's cold-start barrier and bound "
                     "push. Which gait that optimum uses is measured in the claims above: it need not be the coarse "
                     "one's (from N = 20 it went through corner P2, not P3, `Params.paper`)."
                     if self.params.coarse_N and "capsule_gripper" in self.params.consistent_fine else ""),
                  "- Task (iii'): 'the same problem' as (iii) with time stepping, so it keeps the pairwise two-finger "
                  "contact inequalities (lambda_N^i + lambda_N^j >= eps h); without them the optimum flicked the disk once "
                  "with tiny impulses and let it coast, no finger in contact and no sliding (0.0 cm/s). The guess holds "
                  "the squeeze while the disk turns under the fingers.",
                  "- Each task is solved at a coarser N first (whole homotopy; "
                  + ", ".join(f"{t} {n}" for t, n in (self.params.coarse_N or Params.paper().coarse_N))
                  + "; `Params.fast`, `Params.paper`), that solution interpolated to the task's N and the last "
                  "homotopy stage solved there (`interpolate_guess`)" + _weight_steps_text(self.params)
                  + "; the iterations and times of both levels are summed in the table.",
                  "- Time stepping: 9a-c are kept as a >= 0, b >= 0 and the products a b (scaled) are penalised in the "
                  "cost with a weight rho raised 1 -> 10 -> 100 over the homotopy (a Scholtes bound a b <= eps is in the "
                  "code but left inactive, eps = 1e3; left out, each iteration is a third cheaper, but IPOPT then "
                  "found the capsule a gait without the wall, `tasks.TS_HOMOTOPY`); IPOPT runs with the monotone barrier update. The residual "
                  "min(a, b) is reported, not assumed zero.",
                  f"- Fast mode keeps T and reduces N, so h is {_fast_h_ratio()} the paper's: the stiff spring is then "
                  "less resolved and the behaviours may differ from the paper-mode solution."]
        return "\n".join(lines)


def _fallback_text(t: "TaskResult") -> str:
    """Names a coarse homotopy that failed (``solve_task`` then solved at N directly), or ""."""
    bad = [s for s in t.stats if s.get("coarse_failed")]
    if not bad:
        return ""
    return (f" (the coarse homotopy at N = {bad[-1]['N']} ended {bad[-1]['status']} in stage {bad[-1]['stage']}, "
            f"so N = {t.N} was solved directly from the task's guess; both counted)")


def _fast_h_ratio() -> str:
    """How much longer fast mode's time steps are than the paper's, over the tasks ("2-4x")."""
    fast, paper = Params.fast(), Params.paper()
    r = [paper.n_of(t) / fast.n_of(t) for t in ALL_TASKS]
    return f"{min(r):.2g}-{max(r):.2g}x"


def _weight_steps_text(params: Params) -> str:
    """Which tasks' coarse-to-fine stage re-solves lower exact-penalty weights first, as text."""
    steps = {t: n for t, n in params.fine_weight_steps if n > 0 and t in params.tasks}
    if not steps or not params.coarse_N:
        return ""
    each = ", ".join(f"{t} {n}" for t, n in steps.items())
    return (f", after as many lower values of its exact-penalty weight (funnel slack or rho) as `Params.fine_weight_steps` "
            f"asks ({each}): the interpolated guess is infeasible there, and the lower weight lets the slack absorb that "
            "until the final weight makes the solution exact again")


def _paper_n(t: TaskResult):
    return A7[t.spec.paper_key]["n"].value if t.spec.paper_key else "-"


def _count_note(t: TaskResult) -> str:
    s = t.size
    nw = s["n_total"] // t.N
    blocks = " + ".join(f"{n} {b}" for b, n in s.get("blocks", []))
    ub = s.get("u_blocks")
    extra = f" (u = {' + '.join(f'{v} {k}' for k, v in ub.items())})" if ub else ""
    solved = (f"; solved condensed (x_bar = (x_k + x_k+1)/2 substituted, Params.condense_midpoints): "
              f"{s['n_condensed']} variables handed to IPOPT") if s.get("condensed") else ""
    return (f"{nw} per interval [{blocks}]{extra} x N = {s['n_total']}, minus {s['n_fixed']} fixed by the "
            f"terminal conditions; x_0 is a parameter, not a variable{solved}")


def _claim_text(t: TaskResult) -> str:
    e = t.emergent
    if t.task.startswith("disk_env"):
        fc = e["first_contact"]
        ho = f"handover at {e['handover_time']:.2f} s" if e["handover"] else "no handover"
        rs_ = e.get("e1_rolling_max_slip")
        roll = f", max slip on e1 while rolling on it {rs_ * 1000:.1f} mm/s" if rs_ is not None else ""
        return (f"first contact H0 {fc['H0']:.2f} s, H1 {fc['H1']:.2f} s, {ho} (both fingers on the disk for "
                f"{e['both_fingers_in_contact_s']:.2f} s), contact time H0 {e['finger_contact_s']['H0']:.2f} s / "
                f"H1 {e['finger_contact_s']['H1']:.2f} s, max finger force {max(e['finger_max_force'].values()):.1f} N{roll}, "
                f"environment share of the normal force {e['env_share_of_support']:.0%}, lifted {e['lifted_fraction']:.0%} of T")
    if t.task == "disk_three":
        return (f"contact switches {e['gait_switches']}, min pair force {e['min_pair_force']:.2f} N, "
                f"final rotation {e['final_rotation_deg']:.1f} deg")
    if t.task == "capsule_gripper":
        return (f"edges used {e['edges_used']}, environment impulse {e['env_impulse_total']:.3f} N s "
                f"(P3P4 {e['wall_P3P4_impulse']:.3f} N s over {e['wall_P3P4_steps']} steps), corner P3 (P2P3 and P3P4 "
                f"together) {e['corner_P3_s']:.2f} s, moved {e['max_x_towards_P3_cm']:.1f} cm towards P3, rotation with one "
                f"finger on the environment {e['rotation_one_finger_on_env_deg']:.0f} of {e['rotation_total_deg']:.0f} deg, "
                f"slid {e['slid_on_edges_cm']['P2P3']:.1f} cm on P2P3 / {e['slid_on_edges_cm']['P3P4']:.1f} cm on P3P4, "
                f"{e['fingers_in_contact_final_slide']} finger(s) in contact in the final slide, "
                f"final rotation {e['final_rotation_deg']:.1f} deg")
    if t.task == "disk_three_ts":
        ms = max(e["max_slip_in_contact"].values())
        per = ", ".join(f"{k} {v * 100:.1f}" for k, v in e["slid_distance"].items())
        fr = ", ".join(f"{k} {v:.0%}" for k, v in e["contact_fraction"].items())
        return (f"max finger slip in contact {ms * 100:.1f} cm/s, slid {sum(e['slid_distance'].values()) * 100:.1f} cm in "
                f"total ({per} cm) against a 2 pi R = {2 * np.pi * tk.GEOMETRY['disk_three']['disk']['radius'] * 100:.1f} cm "
                f"turn of the rim; in contact {fr} of T")
    return ""
