"""Chapter 1.2.4 (annex A.4): Zito & Wyatt's tactile information-gain re-planning (IR3ne).

``Params``, ``run`` and ``Results`` are in :mod:`.chapter`; the pieces: the pose belief and the
stochastic model fit (:mod:`.belief`), the observation models (:mod:`.observation`), the costs
of Eqs. (2), (5)-(7) (:mod:`.costs`), the point-cloud collision checker (:mod:`.collision`), the
hierarchical PRM + A* planner (:mod:`.prm`), the manipulator (:mod:`.robot`), a trial with the
three strategies in SAPIEN (:mod:`.trial`), the target grasp from chapter A.3 (:mod:`.grasp`)
and the Fig. 4 animation (:mod:`.scene`).
"""
from .chapter import Params, Results, run

__all__ = ["Params", "Results", "run"]
