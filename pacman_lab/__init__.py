"""pacman-lab: the runnable edition of PaCMan deliverable DR 4.2 (2015).

"Methodologies for grasp acquisition and planning": seven annexes, one chapter each.
The package is organised like the deliverable: a small core (run modes, seeds, paths,
the paper's numbers, reports), shared models (geometry, objects, robots, sim, viz) and one
subpackage per chapter. See ``pacman_lab.core.chapters`` for the list.
"""

__version__ = "0.1.0"
