"""Chapter 1.2.7 (A.7): environment-aware manipulation planning by contact-implicit trajectory optimisation.

Penalty contact model (eq. 2-7) and velocity-based time stepping (eq. 8-9) transcribed into the NLP
of eq. 13, solved by IPOPT through CasADi (SX stage functions inside an MX graph, Sec. V-D), on the
three planar tasks of Sec. VI and two variants.
"""
from .chapter import ALL_TASKS, Params, Results, TaskResult, run, solve_task
from .transcription import SolveFailed

__all__ = ["ALL_TASKS", "Params", "Results", "TaskResult", "run", "solve_task", "SolveFailed"]
