"""Write notebooks/00_models.ipynb (run: python notebooks/_make/make_00.py)."""
from pathlib import Path

from nbtools import code, md, write_notebook

CELLS = [
    md("""
# 00 · The models

Every chapter stands on the same models: the PaCMan kitchenware scans (and the procedural
stand-ins where the database has no object), our Pisa/IIT SoftHand with its adaptive synergy,
the KUKA LWR 4+, the Vito dual-arm robot and a DLR-HIT-II-like hand. This notebook loads each
one, checks the two invariants the chapters rely on, and draws them.

* **Objects**: the deliverable's names (cup, pot, colander, plate, kettle) mapped to assets, in
  the object frame of A.2 Sec. III (z normal to the base, origin on the base plane), with mass,
  volume route and convex collision parts.
* **SoftHand free closure** (analogue of A.1 Fig. 7): the 19 primary joints under the motor
  torque of A.1 eq. 1-2, and the steady state q* = E^-1 R^T eta.
* **SAPIEN vs Pinocchio**: every link of every robot at random configurations.

Run time: about 1-2 minutes in either mode (the first run also builds the convex
decompositions of the scans, which are then cached).
"""),
    code("""
from IPython.display import Markdown, display

from pacman_lab import tour
from pacman_lab.core import modes
from pacman_lab.core.report import provenance, provenance_markdown
from pacman_lab.viz import notebook_figures, show_html
"""),
    code("""
MODE = modes.current_mode()
""", "parameters"),
    code("""
params = modes.params_for(tour.Params, MODE)
results = tour.run(params, out=modes.output_dir("models", MODE))
params
"""),
    md("""
## Objects

The mapping from the deliverable's names to assets, and what each asset is made of. Scans are
open surfaces: their volume comes from a voxel fill and their mass is declared (kitchenware
weights), their collision shapes from a cached convex decomposition (coacd). Procedural
objects are unions of convex parts by construction.
"""),
    code("""
tables = results.tables()
display(Markdown(tables["Objects (the deliverable's names -> assets)"]))
show_html(results.scenes()["objects"])
"""),
    md("""
## The SoftHand and its adaptive synergy (A.1 Fig. 7)

One motor drives all 19 primary joints through the synergy R (eq. 1, s = R q); each joint is
pulled back by its elasticity E (eq. 2, tau = R^T eta - E q). Without an object the hand closes
to q* = E^-1 R^T eta, clipped at the joint limits. The closure below is the grasp trials'
hand, one revolute joint per soft-rolling joint. Vito's hands (chapter 1.2.6) keep the
two-joint model of the paper's ADAMS hand, each soft-rolling joint as two revolute joints
with the same multiplier; their difference in its free closure is the twin residual
(`PhysicsParams.sr_joints` explains the choice).
"""),
    code("""
figs = notebook_figures(results)
figs["fig7_free_closure"]
"""),
    code("""
c = results.closure
display(Markdown(f"settled (all flex joints within 2 % of q*) after **{c['settle_time_s']:.2f} s**; "
                 f"final largest relative error **{100 * c['max_rel_error']:.2f} %**; "
                 f"twin residual **{c['twin_residual']:.1e} rad**"))
show_html(results.scenes()["softhand_closed"])
"""),
    md("""
## Arms and hands: SAPIEN and Pinocchio agree on every link

The same URDF string feeds both; joint order is SAPIEN's (breadth-first) and Pinocchio's model is
renumbered to it. Poses of every link are compared at random configurations.
"""),
    code("""
display(Markdown(tables["SAPIEN vs Pinocchio, every link"]))
show_html(results.scenes()["lwr"])
"""),
    md("### Vito: two LWRs and two SoftHands on a torso, with its work table"),
    code("""
show_html(results.scenes()["vito"])
"""),
    md("### The DLR-HIT-II-like hand (distal joints coupled 1:1 to the middle ones)"),
    code("""
show_html(results.scenes()["dlr_hit"])
"""),
    md("## Beside the paper, and the checks"),
    code("""
from pacman_lab.core.report import assert_checks
from pacman_lab.core.tables import comparison_table

display(Markdown(comparison_table(results.comparisons())))
display(Markdown(results.discussion()))
display(Markdown(assert_checks(results.checks(MODE))))
"""),
    md("## Provenance"),
    code("""
display(Markdown(provenance_markdown(provenance(mode=MODE, seed=params.seed))))
"""),
]

if __name__ == "__main__":
    write_notebook(Path(__file__).resolve().parents[1] / "00_models.ipynb", CELLS)
