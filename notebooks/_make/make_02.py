"""Write notebooks/02_box_grasping.ipynb (output-free). Run: python notebooks/_make/make_02.py"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from nbtools import closing_cells, code, md, parameter_cells, write_notebook  # noqa: E402

CELLS = [
    md("""
# 1.2.2 (A.2) Grasp planning for the SoftHand via bounding-box decomposition

Reproduces annex **A.2** of PaCMan DR 4.2 (Bonilla, Resasco, Gabiccini, Bicchi):

* the fit-and-split decomposition of a point cloud into boxes (**Sec. II, Algorithms 1-2**),
  with the paper's PCA `FindBoundingBox` beside a true minimum-volume box,
* hand poses from the boxes (**Sec. III**): outermost box first, alignment rules 1-3 and the tie
  rule, the hand 5 mm outside the box, (x_t, alpha_t) variations, 6-box hand collision check,
* every candidate through the **A.1 trial, unchanged** (same simulator and physics), on the
  colander, cup, plate, pot and kettle: **Table I** (A.1 method vs MVBB method, beside the
  paper's), **Fig. 2** (decompositions for three t), **Fig. 8** ((x_t, alpha_t) plane of the
  kettle), **Fig. 9** (kettle in meshcat),
* beyond the paper (its stated future work): the same pipeline on a **single-view partial point
  cloud** from a virtual depth camera.

Run time: fast mode (2 candidates and 2 A.1 postures per object) about 1-2 minutes on 2 cores,
once the objects' convex decompositions are cached; paper mode (200 + 200 trials per object and
the partial view, resumable) about 10 minutes on 2 cores (9 min measured).
"""),
    code("""
from IPython.display import Markdown, display

from pacman_lab.box_grasping import Params, run
from pacman_lab.core import modes
from pacman_lab.core.report import provenance, provenance_markdown
from pacman_lab.core.tables import comparison_table
from pacman_lab.viz import notebook_figures, show_html
"""),
    *parameter_cells(),
    md("""
## Run the pipeline

For each object: a point cloud, Algorithm 1, the candidate poses, then the A.1 trials of the
MVBB candidates and of A.1's own sampler (same trial, same physics), and the partial-view
variant. Trials go through the resumable batch runner (`out` keeps the caches).
"""),
    code("""
out = modes.output_dir("box_grasping", MODE)
results = run(params, out=out, progress=True)
tables = results.tables()
figs = notebook_figures(results)
"""),
    md("""
## Sec. II: fit-and-split decomposition (Fig. 2 analogue)

`FindBoundingBox` fits a box on the PCA axes of the points; the points are projected on the
three non-opposite faces; on each face a split line is searched along both axes over a regular
grid, minimising the 2D bounding areas of the two halves; the split is kept when the halves'
boxes have less than `t` times the parent's volume. Smaller `t` keeps fewer splits:
"""),
    code("""
figs["fig2_decompositions"]
"""),
    md("""
The PCA box against the true minimum-volume box (trimesh) on each full cloud, with the number
of boxes and of candidate poses:
"""),
    code("""
display(Markdown(tables["Decomposition and candidates (full cloud)"]))
"""),
    md("""
## Sec. III: hand poses and the 6-box collision check

The outermost box first (largest distance of its centre from the object centroid); x_H along
its longest side, z_H along the box axis closest to the top-down approach (tie rule: closest to
the box-to-centroid direction), the palm 5 mm outside the box; x_t and alpha_t vary along and
about the longest axis within collision-free ranges. Every candidate is free by the paper's
6-box check; SAPIEN's exact contact at t = 0 cross-checks it:
"""),
    code("""
display(Markdown(tables["6-box check against SAPIEN contact at t = 0"]))
"""),
    md("""
## Sec. IV: simulations, Table I

Stable-grasp share per object, ours beside the paper's, for A.1's sampler and the MVBB method,
and for the MVBB method on a single depth view:
"""),
    code("""
display(Markdown(tables["Table I: stable-grasp share (ours beside the paper's)"]))
figs["table1_bars"]
"""),
    code("""
display(Markdown(tables["Trial outcomes"]))
"""),
    md("""
## Fig. 8 analogue: the (x_t, alpha_t) plane of the kettle's boxes

Green stable, red failed; the dashed rectangle is the scanned collision-free range.
"""),
    code("""
figs.get("fig8_kettle_variations")
"""),
    md("""
## Fig. 9 analogue: kettle decomposition, selected box (red), candidate frames and a final grasp
"""),
    code("""
for name, html in results.scenes().items():
    display(show_html(html))
"""),
    md("""
## Ours beside the paper's, and why they differ
"""),
    code("""
display(Markdown(comparison_table(results.comparisons())))
display(Markdown(results.discussion()))
"""),
    md("""
## Results check

Invariants in fast mode (every box holds its points, accepted splits shrink the volume below t,
every candidate collision-free and simulated, trials finished); the paper's claims in paper mode
(MVBB beats A.1 on every object, no MVBB start in collision, the kettle's outermost box is an
extremity).
"""),
    *closing_cells(),
]

if __name__ == "__main__":
    here = Path(__file__).resolve().parents[1]
    print(write_notebook(here / "02_box_grasping.ipynb", CELLS))
