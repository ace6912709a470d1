"""Chapter 1.2.5 (annex A.5): sample-based motion planning for soft manipulators under relaxed
task constraints (soft-RRT*), on the planar two-finger hand of Sec. VI.

Modules: ``system`` (hand, disk, obstacle, start, goal: the one dataclass ``HandProblem``),
``equilibrium`` (eq. 2-6 with CasADi), ``planner`` (Algorithm 1, biased sampling, projection
variant), ``baselines`` (OMPL), ``execution`` (Sec. V in SAPIEN), ``chapter`` (Params/run/Results).
"""
from .chapter import Params, Results, run
from .system import HandProblem

__all__ = ["Params", "Results", "run", "HandProblem"]
