"""The chapters: one per annex of DR 4.2 that pacman-lab rebuilds, in the deliverable's order.

``pacman-lab list`` prints this table; ``pacman-lab run NAME`` imports ``module`` and calls its
``run(Params.<mode>(), out)``.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from types import ModuleType


@dataclass(frozen=True)
class Chapter:
    name: str
    section: str
    annex: str
    title: str
    reproduces: str
    notebook: str

    @property
    def module_name(self) -> str:
        return f"pacman_lab.{self.name}"

    def load(self) -> ModuleType:
        """Import the chapter's subpackage (its ``Params``, ``run`` and ``Results``)."""
        return importlib.import_module(self.module_name)


CHAPTERS: tuple[Chapter, ...] = (
    Chapter("softhand_grasping", "1.2.1", "A.1", "Grasping with soft hands",
            "batch SoftHand grasp simulation on kitchenware: Tables I-II, Figs 7, 9",
            "01_softhand_grasping.md"),
    Chapter("box_grasping", "1.2.2", "A.2", "Grasp planning via bounding-box decomposition",
            "MVBB grasp poses, old vs new method: Table I, Figs 2, 8, 9", "02_box_grasping.md"),
    Chapter("oneshot_grasping", "1.2.3", "A.3", "One-shot learning and generation of dexterous grasps",
            "five authored grasps transferred to 40 unseen scans, 1 vs 7 views, in SAPIEN: Tables 2-3, Figs 6-7",
            "03_oneshot_grasping.md"),
    Chapter("infogain_replanning", "1.2.4", "A.4", "Tactile information-gain re-planning under object-pose uncertainty",
            "ELEMENTARY, MYCROFT and IR3NE on the jug, 45 trials in SAPIEN: Figs 4-5",
            "04_infogain_replanning.md"),
    Chapter("soft_rrt", "1.2.5", "A.5", "Sample-based planning for soft manipulators under task constraints",
            "soft-RRT* under relaxed contact-force constraints: Figs 8-9", "05_soft_rrt.md"),
    Chapter("handoff_planning", "1.2.6", "A.6", "High-level planning for dual-arm goal-oriented tasks",
            "semantic-graph Dijkstra handoff plans on Vito: Figs 4-8, Experiments 1-2",
            "06_handoff_planning.md"),
    Chapter("contact_optimisation", "1.2.7", "A.7", "Environment-aware manipulation planning",
            "contact-implicit trajectory optimisation, three planar tasks: Figs 3-8",
            "07_contact_optimisation.md"),
)

#: Annexes of the deliverable not yet rebuilt (wave 2): listed so nobody thinks them forgotten.
PLANNED: tuple[tuple[str, str, str], ...] = ()


def by_name(name: str) -> Chapter:
    """The chapter called ``name`` (or by its section/annex, e.g. ``1.2.1`` or ``A.1``)."""
    for ch in CHAPTERS:
        if name in (ch.name, ch.section, ch.annex, ch.annex.replace(".", "")):
            return ch
    known = ", ".join(ch.name for ch in CHAPTERS)
    raise KeyError(f"unknown chapter {name!r}: known chapters are {known}")
