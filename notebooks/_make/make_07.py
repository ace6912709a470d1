"""Write notebooks/07_contact_optimisation.ipynb (output-free). Run: python notebooks/_make/make_07.py"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from nbtools import closing_cells, code, md, parameter_cells, write_notebook  # noqa: E402

CELLS = [
    md("""
# 1.2.7 (A.7) Environment-aware manipulation planning

Reproduces annex **A.7** of PaCMan DR 4.2 (Gabiccini, Artoni, Pannocchia, Gillis): planar
manipulation plans with a-priori unspecified contact sequences, by direct transcription and
IPOPT through CasADi.

* **Sec. III-A, eq. 2-7**: the penalty model (exponential spring with its calibration pair,
  static Coulomb friction, the sliding-velocity funnel, implicit midpoint with forces at the midpoints);
* **Sec. III-B, eq. 8-9**: velocity-based time stepping (backward Euler, G = [N T], the
  complementarity conditions 9a-c with the metric form H);
* **Sec. IV-V, eq. 13**: the NLP, SX stage functions mapped inside an MX graph, homotopy;
* **Sec. VI, Figs 3-8**: task (i) disk + two fingers + edges (and its grasp-and-lift variant),
  task (ii) capsule + gripper in a hexagon, task (iii) in-hand rotation with three fingers (and its
  time-stepping variant), each re-simulated forward and measured.

Run time: fast mode (N = 40-100 per task, same T, each warm-started from a solution at N = 20-40)
about 3-4 minutes on 2 cores (longer on a loaded machine); paper mode (N = 180, 160, 200, each
warm-started from a solution at N = 40; at most 2,500 IPOPT iterations per stage, tasks
in 2 workers) about 10 minutes (1-2 min per task on a quiet machine, capsule_gripper 5-6 min; see
`benchmarks/bench_contact_optimisation.py` and its results).
"""),
    code("""
from IPython.display import HTML, Markdown, display

from pacman_lab.contact_optimisation import Params, run
from pacman_lab.contact_optimisation import tasks as contact_tasks
from pacman_lab.core import modes
from pacman_lab.core.report import provenance, provenance_markdown
from pacman_lab.viz import notebook_figures
"""),
    *parameter_cells(),
    md("""
## Chosen geometry (one place, fixed)

The figures' images are not in the text. Edge positions, sizes, masses, workspace limits and
cost weights are our choices, stated in `tasks.GEOMETRY`; the homotopy stages of the penalty
model (the funnel opened, then closed to c3 = 1 mm/s, with a growing exact penalty on its slack)
and of the time-stepping complementarity penalty are listed beside them. Task (i) starts from a
kinematically consistent guess (the disk rolling on e1 along the suggested x, a finger carried
over the disk without slip while it stays in its workspace) and skips the wide-open first stage.
Task (ii) starts from the gait the text describes, on the suggested rotation: the capsule tipped
onto P2P3 against wall P3P4, pivoted about its end in corner P3, slid back; the hexagon puts P3
close enough to the start that the capsule cannot lie down without meeting P3P4. Task (iii') is
"the same problem" as (iii): it keeps the pairwise two-finger contact inequalities (in impulse
form) and starts from the squeeze held while the disk turns under the fingers. In every task the
optimiser keeps forces, contacts and timing free; what survives is measured below.
"""),
    code("""
contact_tasks.GEOMETRY
"""),
    code("""
contact_tasks.PENALTY_HOMOTOPY, contact_tasks.FUNNEL_PENALTY, contact_tasks.TS_HOMOTOPY
"""),
    md("""
## Solve all tasks

Each task is built as a multi-stage NLP (13), solved by IPOPT (MUMPS) over its homotopy stages,
warm-started stage to stage (in both modes first at a coarser N, then interpolated to the
task's N for the last stage: the same code at fewer intervals in fast mode); then the controls are replayed by an independent forward integration of the same
contact model, started on the optimised branch of each implicit step, and the use of the
environment (finger and edge forces over time, the handover, the lift, the gait) is measured.
"""),
    code("""
results = run(params, out=modes.output_dir("contact_optimisation", MODE), progress=True)
"""),
    md("""
## Problem sizes, IPOPT statistics (beside the paper's n)
"""),
    code("""
tables = results.tables()
display(Markdown(tables["solves"]))
from pacman_lab.core.tables import comparison_table

display(Markdown(comparison_table(results.comparisons())))
"""),
    md("""
## Task (i): disk, two fingers, environment edges (Figs 3-4)

Scenario (initial state faint, final state solid, workspace limits dotted), finger forces,
environment forces (e0, e1) and the object's x against the low-weight suggested trajectory.
"""),
    code("""
figs = notebook_figures(results)
figs["disk_env"]
"""),
    md("""
Variant without workspace limits and with the force of e1 penalised (the grasp-and-lift of the
accompanying video):
"""),
    code("""
figs["disk_env_lift"]
"""),
    md("""
## Task (ii): capsule, underactuated gripper, six-edge polygon (Figs 5-6)

Time-stepping model; impulses are shown divided by h (mean forces over a step). The text
(Sec. VI-A.2): the capsule is grasped and lifted, dropped so that it lays on P2P3 after hitting
P3P4 (bumps in lambda_N^23 and lambda_N^34), rotated with one finger with its end in corner P3,
sliding on P2P3 and P3P4, and finally slid back on P2P3 by both fingers. The Results measure each
of these (wall hit, corner contact time, rotation done with one finger on the environment, slid
distance per edge, fingers in contact in the final slide).
"""),
    code("""
figs["capsule_gripper"]
"""),
    md("""
## Task (iii): in-hand rotation with three fingers (Figs 7-8), and with time stepping

Penalty model (no slip) first; then the time-stepping variant, "where sliding between fingers and
object is allowed and exploited" (Sec. VI-B): its finger sliding speed at the contacts and the
distance slid per finger are measured in the Results.
"""),
    code("""
figs["disk_three"]
"""),
    code("""
figs["disk_three_ts"]
"""),
    md("""
## Animations (exported for the book)
"""),
    code("""
scenes = results.scenes()
for name, html in scenes.items():
    display(Markdown(f"**{name}**"))
    display(HTML(html))
"""),
    md("""
## Checks: re-simulation, residuals, emergent environment use

Each optimised control sequence is replayed open loop by a forward integration of the same
contact model, one implicit step at a time. The table gives how far the replay drifts, until when
it stays within 1 cm of the optimised path, and how far the same replay started with the object
moved by 1 um ends from the unshifted one. Where that shift grows to metres the open loop is
unstable, and a drift says nothing against the solution; the residuals of eq. 6-9 do.
"""),
    code("""
display(Markdown(tables["checks"]))
display(Markdown(tables["emergent"]))
display(Markdown(results.discussion()))
"""),
    *closing_cells(),
]

if __name__ == "__main__":
    out = Path(__file__).resolve().parents[1] / "07_contact_optimisation.ipynb"
    write_notebook(out, CELLS)
    print(out)
