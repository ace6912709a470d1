"""Chapter 1.2.2 (A.2): grasp planning for the Pisa/IIT SoftHand via bounding-box decomposition.

Reproduces annex A.2 (Bonilla, Resasco, Gabiccini, Bicchi): the fit-and-split MVBB
decomposition (Sec. II, Algorithms 1-2; ``mvbb``), the box-aligned hand poses with alignment
rules 1-3, the tie rule and the (x_t, alpha_t) variations (Sec. III; ``poses``), the paper's
6-box hand collision check (Sec. III-A; ``collision``), and the simulation campaign of Sec. IV
(``chapter``): every candidate through the A.1 trial, Table I beside the paper's, Fig. 2, 8 and
9 analogues, and (beyond the paper) the same pipeline on a single-view partial point cloud.
"""
from .chapter import NAME, Params, Results, run
from .collision import HandBoxes, brute_force_collides
from .mvbb import BoxTree, OrientedBox, decompose, find_bounding_box, find_best_split, pca_vs_minimum
from .poses import align_hand, generate_candidates, order_boxes, vary

__all__ = ["NAME", "Params", "Results", "run", "HandBoxes", "brute_force_collides", "BoxTree", "OrientedBox",
           "decompose", "find_bounding_box", "find_best_split", "pca_vs_minimum", "align_hand",
           "generate_candidates", "order_boxes", "vary"]
