"""Chapter 1.2.1 (A.1): batch grasp simulation of the Pisa/IIT SoftHand on kitchenware.

The chapter (``Params``, ``run``, ``Results``) is :mod:`.chapter`; the trial :mod:`.trial`, its
physics :mod:`.physics`, the samplers :mod:`.sampling`, the indices of eq. 3-5 :mod:`.indices`.
"""
from pacman_lab.sim.grasp_trials import trial_input as _trial_input  # noqa: F401 - benchmarks/bench_softhand_grasping.py

from .chapter import NAME, Params, Results, fidelity_summary, run
from .indices import closure_index, cq_index, net_force
from .physics import PhysicsParams

__all__ = ["NAME", "Params", "Results", "run", "PhysicsParams", "cq_index", "closure_index", "net_force",
           "fidelity_summary"]
