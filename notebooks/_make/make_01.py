"""Write notebooks/01_softhand_grasping.ipynb (output-free). Run: python notebooks/_make/make_01.py"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from nbtools import closing_cells, code, md, parameter_cells, write_notebook  # noqa: E402

CELLS = [
    md("""
# 1.2.1 (A.1) Grasping with soft hands: batch simulation of the Pisa/IIT SoftHand

Reproduces annex **A.1** of PaCMan DR 4.2 (Sec. V-VI): the batch grasp simulation of the
Pisa/IIT SoftHand on kitchenware, with

* the first sampling strategy (spherical coordinates) and the reasons the paper abandoned it,
* the paper's strategy: 50 random mesh points x 8 rotations, palm 5 mm out along the normal,
  then neighbourhood "clouds" (10 of the 40 nearest points x 8 rotations),
* **Table I** (successful postures, points, clouds, best cloud) and **Table II** (CQ index eq. 3,
  closure index eq. 4, net force eq. 5) beside the paper's values,
* **Fig. 7** (free closure), **Fig. 9** (cup: palm frames green/red), a gallery of stable grasps
  (Fig. 8/12), and a friction x motor-torque sensitivity study.

Run time: fast mode (cup only, a handful of postures) about 1-2 minutes on 2 cores; paper mode
(four objects, 1,600 + cloud trials, resumable) about 15 minutes on 2 cores (13 min measured).
"""),
    code("""
from IPython.display import Markdown, display

from pacman_lab.core import modes
from pacman_lab.core.report import provenance, provenance_markdown
from pacman_lab.softhand_grasping import Params, PhysicsParams, run
from pacman_lab.viz import notebook_figures, show_html
"""),
    *parameter_cells(),
    md("""
## The trial and its physics (A.1 Sec. V)

One trial: the object rests on a support plane (hand-table contact disabled), the hand is fixed in
space at the palm pose, the motor torque follows **one** torque-time curve for every trial. After
3 s the plane is removed; 2 s later the grasp is *stable* if the object is slower than a tolerance
and still in the hand. Every physical parameter lives in `PhysicsParams`, with its justification:
"""),
    code("""
print(PhysicsParams.__doc__)
"""),
    md("""
## Run the protocol

Batches run over both cores through the resumable batch runner (`out` keeps the caches: a rerun
skips finished trials).
"""),
    code("""
out = modes.output_dir("softhand_grasping", MODE)
results = run(params, out=out, progress=True)
"""),
    md("""
## The hand: free closure under the adaptive synergy (A.1 Fig. 7, eq. 1-2)

With no object, the joints settle at q* = E^-1 R^T eta, clipped at the mechanical limits.
Left: the 19 primary joint angles against time (dotted: q*); right: the final posture.
"""),
    code("""
figs = notebook_figures(results)
figs["torque_curve"]
"""),
    code("""
figs["fig7_free_closure"]
"""),
    md("""
## The objects

The deliverable's names mapped to assets (PaCMan scans where they exist, procedural stand-ins
otherwise; the colander is always procedural):
"""),
    code("""
tables = results.tables()
display(Markdown(tables["Objects (deliverable name -> asset)"]))
"""),
    md("""
## First strategy: spherical coordinates (A.1 Sec. V)

Palm origin on spheres around the object frame origin, palm normal through the centre. The paper
abandoned it because most starts interpenetrated, were out of reach, or ejected the object:
"""),
    code("""
display(Markdown(tables["First strategy (spherical coordinates)"]))
"""),
    md("""
## Mesh points, rotations and clouds: Table I
"""),
    code("""
display(Markdown(tables["Table I (ours, paper in brackets)"]))
"""),
    md("""
## Fig. 9 analogue: palm frames on the cup (green stable, red not)
"""),
    code("""
figs["fig9_palm_frames"]
"""),
    md("""
## Quality indices: Table II

CQ (eq. 3) is the stable share of the best cloud; the closure index (eq. 4) and the net force
(eq. 5) are min-max over the stable grasps. Our net force includes the palm's contact forces
(the paper's simulator did not measure them); the fingers-only column follows the paper.
"""),
    code("""
display(Markdown(tables["Table II (ours, paper in brackets)"]))
"""),
    md("""
## Gallery of stable grasps (A.1 Fig. 8/12)
"""),
    code("""
for name, html in results.scenes().items():
    display(show_html(html))
"""),
    md("""
## Sensitivity: friction x motor torque

The paper attributes over-closure on the plate and the colander to one torque curve for all
objects; here the stable share on one object against friction and the peak motor torque:
"""),
    code("""
display(Markdown(tables[f"Sensitivity on the {params.sens_object}"]))
figs.get("sensitivity")
"""),
    md("""
## Ours beside the paper's, and why they differ
"""),
    code("""
from pacman_lab.core.tables import comparison_table
display(Markdown(comparison_table(results.comparisons())))
display(Markdown(results.discussion()))
"""),
    md("""
## Results check

Invariants in fast mode (trials finished, free closure at q*, stable grasps slow and touched,
every table entry recomputed from the trial records); the paper's claims in paper mode.
"""),
    *closing_cells(),
]

if __name__ == "__main__":
    here = Path(__file__).resolve().parents[1]
    print(write_notebook(here / "01_softhand_grasping.ipynb", CELLS))
