"""Baselines on the same problem, budget and seeds as soft-RRT* (annex A.5, Sec. I/III claim).

* projection-based constrained RRT* (our own core, ``SoftRRTStar(mode="project")``),
* OMPL 2.0.1: ``RRTstar`` in the joint box with the relaxed validity C(q_r) <= epsilon
  (OMPL's version of the relaxed planner, uniform sampling), and ``RRTstar`` on OMPL's
  ``ProjectedStateSpace`` and ``AtlasStateSpace`` with the constraint c(q_r) = 0 (signed normal
  contact force from eq. 2-5, its Jacobian from the implicit function theorem).

All OMPL runs stop on a CPU-time condition (``time.process_time``, like our planners), so that a
loaded machine does not change the budget.  Time to the first solution is measured by a first
``solve`` whose cost threshold is +inf (it returns at the first exact solution); the run then
continues under the same tree with threshold 0 until the budget is spent.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .equilibrium import EquilibriumSolver
from .planner import PlannerConfig
from .system import HandProblem

OMPL_PLANNERS = ("ompl-RRT*", "ompl-projected-RRT*", "ompl-atlas-RRT*")


@dataclass
class OmplResult:
    planner: str
    solved: bool
    first_solution_time: float     # s CPU (inf if none)
    first_solution_cost: float     # rad
    path_cost: float               # rad, best after the budget
    path: np.ndarray | None        # (m, 4) interpolated path states
    cpu_time: float
    n_validity_checks: int
    n_equilibria: int
    max_path_C: float              # N, max C over the interpolated path (relaxed check)
    anytime: list

    def to_dict(self) -> dict:
        return {"planner": self.planner, "solved": self.solved,
                "first_solution_time": float(self.first_solution_time),
                "first_solution_cost": float(self.first_solution_cost),
                "path_cost": float(self.path_cost), "cpu_time": float(self.cpu_time),
                "n_validity_checks": int(self.n_validity_checks),
                "n_equilibria": int(self.n_equilibria), "max_path_C": float(self.max_path_C),
                "anytime": [[float(t), float(c)] for t, c in self.anytime],
                "path": None if self.path is None else self.path.tolist()}


_SEEDED = []


def ompl_available() -> bool:
    try:
        import ompl.base  # noqa: F401
        return True
    except ImportError:
        return False


def run_ompl(problem: HandProblem, q_start, q_goal, config: PlannerConfig, seed: int,
             variant: str = "ompl-RRT*", solver: EquilibriumSolver | None = None,
             chunk: float = 0.25) -> OmplResult:
    """One OMPL run on the Sec. VI problem; ``variant`` one of ``OMPL_PLANNERS``."""
    from ompl import base as ob, geometric as og, util as ou

    if variant not in OMPL_PLANNERS:
        raise ValueError(f"unknown OMPL variant {variant!r}: expected one of {OMPL_PLANNERS}")
    ou.setLogLevel(ou.LogLevel.LOG_ERROR)
    if not _SEEDED:
        # OMPL seeds its generators once per process; later runs continue the stream
        ou.RNG.setSeed(int(seed) % (2 ** 31))
        _SEEDED.append(int(seed))
    P = problem
    eq = solver or EquilibriumSolver(P)
    n_eq0 = eq.n_solves
    counter = [0]
    cache = {}

    def equilibrium(x):
        """Equilibrium at x, memoised: OMPL asks for function, Jacobian and validity of the
        same state in a row."""
        x = np.asarray(x, float)
        key = x.tobytes()
        e = cache.get(key)
        if e is None:
            if len(cache) > 64:
                cache.clear()
            e = cache[key] = eq.solve_single(x)
        return e
    space = ob.RealVectorStateSpace(4)
    bounds = ob.RealVectorBounds(4)
    for i in range(4):
        bounds.setLow(i, float(P.lo[i]))
        bounds.setHigh(i, float(P.hi[i]))
    space.setBounds(bounds)
    constrained = variant != "ompl-RRT*"

    def state_vec(s):
        return np.array([s[i] for i in range(4)])

    if constrained:
        class ForceConstraint(ob.Constraint):
            """c(q_r) = mean signed normal contact force (N) of the equilibrium (eq. 2-5)."""

            def __init__(self):
                super().__init__(4, 1)

            def function(self, x, out):
                _, fn, _, conv = equilibrium(x)
                out[0] = float(fn.mean()) if conv else 1e3

            def jacobian(self, x, out):
                _, _, dfn, _ = equilibrium(x)
                out[0, :] = dfn.mean(0)

        con = ForceConstraint()
        con.setTolerance(config.proj_tol)
        con.setMaxIterations(config.proj_iter)
        css = ob.ProjectedStateSpace(space, con) if variant == "ompl-projected-RRT*" \
            else ob.AtlasStateSpace(space, con)
        css.setDelta(config.resolution)
        si = ob.ConstrainedSpaceInformation(css)
        cs = css
    else:
        si = ob.SpaceInformation(space)
        cs = space

    def valid(s):
        counter[0] += 1
        q = state_vec(s)
        if not (np.all(q >= P.lo) and np.all(q <= P.hi)):
            return False
        x, fn, _, conv = equilibrium(q)
        if not conv:
            return False
        if not constrained and np.max(np.abs(fn)) > P.epsilon:
            return False
        return P.clearance_single(x[0:4], x[4:7]) >= 0

    ss = og.SimpleSetup(si)
    ss.setStateValidityChecker(valid)
    if not constrained:
        si.setStateValidityCheckingResolution(config.resolution / space.getMaximumExtent())
    st, gl = cs.allocState(), cs.allocState()
    if constrained:
        st.copy([float(v) for v in q_start])
        gl.copy([float(v) for v in q_goal])
        if variant == "ompl-atlas-RRT*":
            css.anchorChart(st)
            css.anchorChart(gl)
    else:
        for i in range(4):
            st[i] = float(q_start[i])
            gl[i] = float(q_goal[i])
    # goal reached within the edge resolution (our planners connect to q_goal exactly)
    ss.setStartAndGoalStates(st, gl, config.resolution)
    planner = og.RRTstar(si)
    planner.setRange(config.step)
    planner.setGoalBias(config.goal_bias)
    ss.setPlanner(planner)
    obj = ob.PathLengthOptimizationObjective(si)
    obj.setCostThreshold(ob.Cost(float("inf")))
    ss.setOptimizationObjective(obj)
    ss.setup()

    t0 = time.process_time()
    budget = config.time_budget
    first_t, first_c = np.inf, np.inf
    anytime = []
    # phase 1: until the first exact solution (threshold +inf) or the budget
    ptc = ob.PlannerTerminationCondition(lambda: time.process_time() - t0 > budget)
    ss.solve(ptc)
    if ss.haveExactSolutionPath():
        first_t = time.process_time() - t0
        first_c = float(ss.getSolutionPath().length())
        anytime.append((first_t, first_c))
        if not config.stop_at_first:
            obj.setCostThreshold(ob.Cost(0.0))
            while time.process_time() - t0 < budget:
                t_end = min(budget, time.process_time() - t0 + chunk)
                ss.solve(ob.PlannerTerminationCondition(
                    lambda: time.process_time() - t0 > t_end))
                c = float(planner.bestCost().value())
                if c < anytime[-1][1] - 1e-12:
                    anytime.append((time.process_time() - t0, c))
    cpu = time.process_time() - t0
    path = None
    best = np.inf
    max_c = np.nan
    if ss.haveExactSolutionPath():
        sp = ss.getSolutionPath()
        best = float(sp.length())
        sp.interpolate()
        path = np.array([state_vec(sp.getState(k)) for k in range(sp.getStateCount())])
        e = eq.solve(path)
        max_c = float(np.max(e.C))
    return OmplResult(variant, path is not None, float(first_t), float(first_c), best, path,
                      cpu, counter[0], eq.n_solves - n_eq0, max_c, anytime)
