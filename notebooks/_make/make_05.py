"""Write notebooks/05_soft_rrt.ipynb (output-free). Run: python notebooks/_make/make_05.py"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from nbtools import closing_cells, code, md, parameter_cells, write_notebook  # noqa: E402

CELLS = [
    md("""
# 1.2.5 (A.5) Sample-based motion planning for soft manipulators under task constraints

Reproduces annex **A.5** of PaCMan DR 4.2 (Bonilla et al., soft-RRT*) on the example of Sec. VI:
a planar hand with two 2-DoF fingers holding a disk (7 DoF, planning in the 4 finger joints),

* the equilibrium manifold, **eq. 2-5**, solved for each sampled reference q_r as **problem 6** (CasADi),
* the acceptance rate **rho of eq. 1** against epsilon, uniform vs biased sampling (Sec. IV-A, [22]),
* **soft-RRT*** (Algorithm 1) with `Constraints` in line 6, BestParent and Rewire, and its any-time cost,
* **Fig. 8** (normal contact forces along the path against epsilon) and **Fig. 9** (snapshots, animation),
* the claim that relaxing beats projecting, checked against a projection-based constrained RRT*
  and OMPL (RRT*, projected and atlas constrained spaces) on the same problem, budget and seeds,
* the execution of **Sec. V** in SAPIEN: open loop and with an internal-force controller.

Run time: fast mode about 1-2 minutes on a loaded 2-core machine (15 s CPU: short runs, 2 seeds,
0.4 s budgets); paper mode about 18 minutes (10 seeds x 6 planners x 20 s CPU, in 2 workers).
"""),
    code("""
from IPython.display import Markdown, display

from pacman_lab.core import modes
from pacman_lab.core.report import provenance, provenance_markdown
from pacman_lab.soft_rrt import Params, run
from pacman_lab.soft_rrt.chapter import equilibrium_example
from pacman_lab.viz import notebook_figures, show_html
"""),
    *parameter_cells(),
    md("""
## The example of Sec. VI, in one place

The paper gives no geometry, stiffness, epsilon, obstacle, start or goal. Ours are fixed in one
dataclass, `HandProblem` (SI units): the disk has to be carried from left to right under a
spherical obstacle that blocks the direct way, with the normal contact forces within epsilon.
"""),
    code("""
params.problem
"""),
    md("""
## The equilibrium manifold (Sec. IV-B, eq. 2-6)

For a reference q_r the unknowns (q, u, f_h, tau) solve w + G(u) f_h = 0, tau - J^T f_h = 0,
f_h = K_c p_h, tau = K_q (q_r - q). The system is square, so problem 6 has isolated feasible points:
IPOPT on problem 6, the CasADi rootfinder and our batched Newton (the planner's workhorse) agree.
"""),
    code("""
display(Markdown(equilibrium_example(params.problem)))
"""),
    md("""
## Run the chapter

The rho sweep, the main soft-RRT* run, an obstacle-free reference run, the planner comparison and
the SAPIEN execution.
"""),
    code("""
out = modes.output_dir("soft_rrt", MODE)
results = run(params, out=out, progress=True)
figs = notebook_figures(results)
tables = results.tables()
"""),
    md("""
## Acceptance rate rho against epsilon (eq. 1, Sec. IV-A)

Uniform sampling estimates volume(M_r)/volume(M), which shrinks with epsilon. The biased sampler
(after Bialkowski et al. [22]) learns where M_r lies and proposes there.
"""),
    code("""
display(Markdown(tables["acceptance_rate"]))
figs["rho_vs_epsilon"]
"""),
    md("""
## soft-RRT*: the any-time cost (Algorithm 1, Karaman and Frazzoli [4])
"""),
    code("""
figs["anytime_cost"]
"""),
    md("""
## Fig. 8 analogue: normal contact forces along the path

The forces come from the relaxation (the references leave C(q) = 0); the bound epsilon is in magenta.
"""),
    code("""
figs["fig8_normal_forces"]
"""),
    md("""
## Fig. 9 analogue: the planned path around the obstacle
"""),
    code("""
figs["fig9_snapshots"]
"""),
    code("""
for name, html in results.scenes().items():
    display(show_html(html))
"""),
    md("""
## Relaxing against projecting: same problem, budget and seeds

Time to the first solution and path cost, medians and ratios to soft-RRT*.
"""),
    code("""
display(Markdown(tables["planners"]))
figs["planner_comparison"]
"""),
    md("""
## Execution of the path (Sec. V) in SAPIEN

Compliant joint drives (K_q); open loop the drive targets are the planned references, with the
controller they are shifted along the grasp line to hold the internal force at its set level.
"""),
    code("""
display(Markdown(tables["execution"]))
figs.get("execution_forces")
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

Invariants in fast mode (eq. 2-5 residuals, epsilon on every tree edge and on the path, collision-free
path, non-increasing RRT* cost, rho growing with epsilon, biased above uniform, controller better
than open loop); the paper's claims in paper mode.
"""),
    *closing_cells(),
]

if __name__ == "__main__":
    here = Path(__file__).resolve().parents[1]
    print(write_notebook(here / "05_soft_rrt.ipynb", CELLS))
