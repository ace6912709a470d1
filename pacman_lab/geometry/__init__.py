"""Geometry helpers shared by the chapters: rigid poses (``poses``) and point clouds
(``pointclouds``: sampling, PCA normals/curvature, voxel down-sampling, virtual depth views)."""
from . import pointclouds, poses

__all__ = ["poses", "pointclouds"]
