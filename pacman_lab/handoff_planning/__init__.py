"""A.6: high-level planning for dual-arm object passing (handoffs) on a semantic graph.

Modules: :mod:`.database` (SQLite tables of Sec. III), :mod:`.builders` (Fig. 4 and random
databases), :mod:`.experiment_db` (the Sec. VI-B cylinder database), :mod:`.graph` (states and
arcs, Fig. 5), :mod:`.planner` (Dijkstra, re-planning), :mod:`.reference_search` (independent
checks), :mod:`.conversion` (Sec. IV-B and IV-D), :mod:`.robot` (Vito IK and collisions),
:mod:`.execution` (OMPL + SAPIEN, Sec. IV-E and VI), :mod:`.chapter` (Params / run / Results).
"""
from .chapter import Params, Results, run

__all__ = ["Params", "Results", "run"]
