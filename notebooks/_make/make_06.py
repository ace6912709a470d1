"""Write notebooks/06_handoff_planning.ipynb (output-free). Run: python notebooks/_make/make_06.py"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from nbtools import closing_cells, code, md, parameter_cells, write_notebook  # noqa: E402

CELLS = [
    md("""
# 1.2.6 (A.6) High-level planning for dual-arm object passing

Reproduces annex **A.6** of PaCMan DR 4.2 (Marino et al.): moving a cylinder from a start to a
target pose with two KUKA LWR arms and two SoftHands (a Vito-like robot), possibly through an
aerial handoff or by using the table as a *non-movable end-effector*.

* **Sec. III, Fig. 4**: the grasp database as a real SQLite file (objects, end-effectors with the
  movable flag, workspaces with polygons and adjacency, reachability, grasps, grasp transitions);
* **Sec. IV-A, Fig. 5**: the semantic graph of states S(e, g, w), arcs of type 1 and 2;
* **Sec. IV-C, Figs 7-8**: Dijkstra plans that avoid or use the table, each checked step by step
  against an independent search; random databases against breadth-first search;
* **Sec. IV-B / IV-D**: Cartesian-to-semantic conversion, plan simplification, exchange poses,
  local inverse kinematics (Pinocchio) and re-planning without the arcs whose IK fails;
* **Sec. IV-E, VI-B**: Experiments 1 and 2, joint trajectories from OMPL RRT-Connect and
  execution in SAPIEN, the object moved by contact and friction only; the outcome is measured;
* beyond the paper (its Sec. VII): quality-aware arc costs and an execution monitor that
  re-plans from the observed object and executes the re-plan (a re-place onto the target).

Run time: fast mode about 2-3 minutes on 2 cores (25 random databases, two grasp azimuths per
grasp type, both experiments executed); paper mode about 2 minutes (200 random databases, four
azimuths).
"""),
    code("""
from IPython.display import Markdown, display

from pacman_lab.core import modes
from pacman_lab.core.report import provenance, provenance_markdown
from pacman_lab.core.tables import comparison_table
from pacman_lab.handoff_planning import Params, run
from pacman_lab.viz import notebook_figures, show_html
"""),
    *parameter_cells(),
    md("""
## Run the chapter

One call builds both databases, plans on the Fig. 4 graph, builds the experiment database
(grasps tried in simulation with the A.1 SoftHand harness, transitions kept where the two
end-effectors do not collide), plans Experiments 1 and 2 with IK, computes the joint
trajectories and runs them in SAPIEN.
"""),
    code("""
results = run(params, out=modes.output_dir("handoff_planning", MODE), progress=True)
figs = notebook_figures(results)
"""),
    md("""
## The example database and its graph (Sec. III-IV-A, Figs 4-5)

Fig. 4 lists 9 grasps (top, side, bottom for the table, the left arm and the right arm), the
table reaching all three workspaces and each arm two. The graph has a node per grasp and per
workspace its end-effector reaches: cyan = left hand, green = right hand, red = table; T/B/S
are the grasp types; dashed arcs change the workspace (type 1, weight 1), solid arcs change the
grasp inside one workspace (type 2, weight 2).
"""),
    code("""
results.fig4["db_counts"]
"""),
    code("""
figs["fig5_graph"]
"""),
    md("""
## Dijkstra on the Fig. 4 graph (Sec. IV-C, Figs 7-8)

The figures' images are missing from the text; their captions say what the plans show. An
upright cylinder moved from the right to the left workspace is passed in the air: going through
the table would need more grasp transitions (Fig. 7). A cylinder lying on its side is put down
on the table in the middle, since Fig. 4 has no transition between the two side grasps (Fig. 8).
Each plan is replayed against an independent uniform-cost search (every prefix optimal).
"""),
    code("""
display(Markdown(results.tables()["fig4_plans"]))
figs["fig7_plan"]
"""),
    code("""
figs["fig8_plan"]
"""),
    code("""
results.random_check
"""),
    md("""
## The experiment database (Sec. III-B/D, VI-B)

Grasps of the cylinder for the left hand, the right hand and the table; each hand grasp was
tried in the A.1 trial harness (the hand closes by its synergy, the support is removed), and a
transition is kept only if both end-effectors can hold the object at once without colliding.
"""),
    code("""
{k: v for k, v in results.experiment_db.items() if k not in ("rejected",)}
"""),
    md("""
## Experiments 1 and 2 (Sec. VI-B)

Start in the right arm's workspace, goal in the left arm's with a similar orientation.
Cartesian-to-semantic conversion gives the start and target states; Dijkstra plans; the plan
is simplified and every grasp transition gets an object pose reachable by the arms involved
(IK with Pinocchio; failing arcs are removed and Dijkstra runs again).
"""),
    code("""
display(Markdown(results.tables()["experiments"]))
"""),
    code("""
figs["exp1_plan"]
"""),
    code("""
figs["exp2_plan"]
"""),
    md("""
## Execution in SAPIEN (Sec. IV-E)

Free motions: the joint-space line if it is collision-free, else RRT-Connect (OMPL), checked
against the other arm, the torso, the table, the floor and the object. Approaches, lifts,
carries with the object in hand, put-downs and retreats follow straight palm lines on one IK
branch, found already during the conversion (Sec. IV-D's local IK search, continued along the
motion). The SoftHand closes by its synergy; a handoff closes the second hand before the first
opens; the object is a free rigid body. The table gives the object's deviation from the
planned pose at the end of each leg (one grasp transition each), then where it went over time.

Beyond the paper, the execution monitor closes the loop on the outcome, up to
`params.recoveries` times: when a run ends with the cylinder beyond 2 cm / 10 deg of the target,
or when the monitor stops it at a drop (the robot then opens its hands and goes home), it
re-plans from the observed pose and the re-place runs on in the same scene. The semantic state
does not see where in its workspace the object lies, so a re-place onto the target from a few
cm away is Dijkstra's cheapest cycle through a hand (`planner.plan(..., move_object=True)`);
its legs are listed as "re-place k" below. The comparison table gives the error of the plan
alone (the paper's open-loop execution) and after the re-places.
"""),
    code("""
display(Markdown(results.tables()["legs"]))
"""),
    code("""
for name in params.execute_experiments:
    if f"{name}_object_track" in figs:
        display(figs[f"{name}_object_track"])
"""),
    code("""
for name, html in results.scenes().items():
    display(show_html(html))
"""),
    md("""
## Other seeds (beyond the paper)

The seed sets the IK seed table, the exchange poses and RRT-Connect; the database stays. Each
experiment of `params.robustness_experiments` is rerun with each of `params.robustness_seeds`,
without animation: how often does the cylinder end within tolerance?
"""),
    code("""
display(Markdown(results.tables()["robustness"]))
"""),
    md("""
## Results beside the paper
"""),
    code("""
display(Markdown(comparison_table(results.comparisons())))
display(Markdown(results.discussion()))
"""),
    md("""
## Results check

Asserted: verified plans, BFS agreement, validation errors, IK-feasible experiment plans, the
paper's behaviours (Exp. 1 an aerial handoff, Exp. 2 the table as temporary support), a handoff
closing the second hand before the first opens, a measured execution. Reported, not asserted
(keys starting with "measured"): each leg's object deviation and the final error against the
2 cm / 10 deg tolerance.
"""),
    *closing_cells(),
]

if __name__ == "__main__":
    out = Path(__file__).resolve().parents[1] / "06_handoff_planning.ipynb"
    write_notebook(out, CELLS)
    print(out)
