"""Chapter 1.2.3 (A.3): one-shot learning and generation of dexterous grasps for novel objects.

Reproduces annex A.3 (Kopicki, Detry, Adjigble, Stolkin, Leonardis, Wyatt): surface features of
partial clouds (Sec. 3.2; ``features``), contact and hand-configuration models learned from one
demonstration each (Secs 3.3-3.4; ``models``), query densities and grasp optimisation and
selection (Sec. 4, Algorithms 1-2; ``inference``), and the experiment of Sec. 5 (``chapter``):
five grasps authored in SAPIEN on four PaCMan scans (``demos``), 1 or 7 virtual depth views
(``views``), generation, pruning and execution in SAPIEN with the DLR-HIT-II-like hand
(``execution``, ``pacman_lab.sim.dexterous``), Tables 2-3 and Figs 6-7 beside the paper's
(``figures``).
"""
from .chapter import NAME, Params, Results, run, train

__all__ = ["NAME", "Params", "Results", "run", "train"]
