"""Headless SAPIEN harness: scene factory (``scene``), contact queries (``contacts``) and the
batch runner (``batch``). Importing this package does not import SAPIEN."""

from pacman_lab.sim.scene import add_box, add_table, load_urdf, make_scene, to_pose  # noqa: F401
