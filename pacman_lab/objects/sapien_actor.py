"""SAPIEN actor for a ``KitchenObject``: convex collision parts, explicit mass and inertia.

Why not ``ActorBuilder``: it swallows convex-cooking errors (SAPIEN 3.0.3: a part that fails to cook is dropped without an error) and derives mass from
part volumes, which for an open scan's decomposition is off by 2-4x. We attach one
``PhysxCollisionShapeConvexMesh`` per part ourselves, check that every part became a shape, and
set the declared mass, the COM and the principal inertia (the eigen-decomposition of the 3x3
inertia about the COM; its eigenvectors give the ``cmass_local_pose`` rotation).
"""
from __future__ import annotations

import numpy as np

from pacman_lab.geometry.poses import matrix_to_quat, pose_to_sapien

__all__ = ["build_object_actor", "principal_inertia"]


def principal_inertia(I: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Principal moments and a proper rotation (det +1) whose columns are the principal axes."""
    w, V = np.linalg.eigh(np.asarray(I, dtype=float))
    if np.linalg.det(V) < 0:
        V[:, 2] *= -1
    return np.maximum(w, 1e-12), V


def build_object_actor(scene, obj, pose_4x4, friction: float, restitution: float = 0.0,
                       kinematic: bool = False, name: str | None = None, parts: list | None = None,
                       density_check: bool = True):
    """Add ``obj`` (a ``KitchenObject``) to ``scene`` at ``pose_4x4`` (object frame in world).

    friction: static = dynamic Coulomb coefficient. kinematic: a kinematic dynamic body
    (moved by ``set_kinematic_target``), else a dynamic one. ``parts``: override the
    collision parts (default ``obj.collision_parts()``). Returns the ``sapien.Entity``.
    """
    import sapien

    if parts is None:
        parts = obj.collision_parts()
    label = name or obj.name
    if not parts:
        raise ValueError(f"object {label!r} has no collision parts")
    mat = sapien.physx.PhysxMaterial(float(friction), float(friction), float(restitution))
    comp = sapien.physx.PhysxRigidDynamicComponent()
    one = np.ones(3, dtype=np.float32)
    for i, part in enumerate(parts):
        v = np.asarray(part.vertices, dtype=np.float32)
        if len(v) < 4 or not np.isfinite(v).all():
            raise ValueError(f"object {label!r}: collision part {i} is degenerate ({len(v)} vertices)")
        try:
            shape = sapien.physx.PhysxCollisionShapeConvexMesh(vertices=v, scale=one, material=mat)
        except Exception as exc:
            raise ValueError(f"object {label!r}: convex cooking failed for part {i}: {exc}") from exc
        comp.attach(shape)
    n = len(comp.get_collision_shapes())
    if n != len(parts):
        raise RuntimeError(f"object {label!r}: {n} collision shapes were built from {len(parts)} parts")
    mp = obj.mass_properties
    moments, axes = principal_inertia(mp.inertia)
    comp.set_mass(float(mp.mass))
    comp.set_cmass_local_pose(sapien.Pose(p=np.asarray(mp.com, float), q=matrix_to_quat(axes)))
    comp.set_inertia(moments.astype(np.float32))
    if kinematic:
        comp.set_kinematic(True)
    entity = sapien.Entity()
    entity.set_name(label)
    entity.add_component(comp)
    entity.set_pose(pose_to_sapien(pose_4x4))
    scene.add_entity(entity)
    if abs(comp.get_mass() - mp.mass) > 1e-6 * max(1.0, mp.mass):
        raise RuntimeError(f"object {label!r}: mass {comp.get_mass()} was not applied ({mp.mass} declared)")
    return entity
