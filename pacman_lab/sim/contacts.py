"""Cheap contact and body-state queries on a headless SAPIEN scene.

``scene.get_contacts()`` lists every shape pair within the contact offset, near misses with
zero impulse included; Python-side processing of a few hundred points costs about a
millisecond (SAPIEN 3.0.3, 2-core machine), more than a physics step of a small scene. So: query only when a
trial needs it (the A.1 trial queries once, at the end), keep the filtering to one pass over
the pairs, and select bodies by entity name (PhysX component wrappers are not guaranteed to be
the same Python objects between calls; names are).

Sign conventions (checked in the tests with a box resting on the ground): SAPIEN reports for
each point the impulse *on the first body* of the pair and a normal pointing from the second
body to the first. :func:`contacts_between` reorders every pair so that body ``a`` is in the
first selection and returns the force ``impulse / dt`` acting on ``a`` and the normal pointing
into ``a`` (from ``b`` towards ``a``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, Iterable

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    import sapien

__all__ = [
    "ContactPoint",
    "contacts_between",
    "forces_by_link",
    "total_force",
    "touching_links",
    "pose_matrix",
    "body_velocity",
    "body_speed",
]


@dataclass(frozen=True)
class ContactPoint:
    """One contact point between body ``a`` (first selection) and body ``b``.

    ``force`` (N, world frame) acts on ``a``; ``normal`` points from ``b`` into ``a``;
    ``separation`` (m) is negative when the shapes overlap.
    """

    a: str
    b: str
    position: np.ndarray
    normal: np.ndarray
    force: np.ndarray
    separation: float


def _selector(sel) -> Callable[[str], bool]:
    if sel is None:
        return lambda n: True
    if callable(sel):
        return sel
    if isinstance(sel, str):
        return lambda n: n == sel
    names = set(sel)
    return lambda n: n in names


def contacts_between(scene: "sapien.Scene", a, b=None, dt: float | None = None,
                     min_impulse: float = 0.0) -> list[ContactPoint]:
    """Contact points between bodies selected by ``a`` and by ``b``.

    ``a``/``b``: an entity name, an iterable of names, a predicate ``name -> bool`` or ``None``
    (any body). Points with ``|impulse| <= min_impulse`` (default: zero impulse, i.e. near
    misses) are dropped. ``dt`` defaults to the scene's timestep.
    """
    dt = float(dt if dt is not None else scene.get_timestep())
    sa, sb = _selector(a), _selector(b)
    out: list[ContactPoint] = []
    for c in scene.get_contacts():
        b0, b1 = c.bodies
        n0, n1 = b0.entity.name, b1.entity.name
        if sa(n0) and sb(n1):
            flip = False
        elif sa(n1) and sb(n0):
            flip = True
        else:
            continue
        for p in c.points:
            imp = np.asarray(p.impulse, float)
            if not np.linalg.norm(imp) > min_impulse:
                continue
            nrm = np.asarray(p.normal, float)
            f = imp / dt
            if flip:  # the impulse is on body 0, the normal points into body 0
                out.append(ContactPoint(n1, n0, np.asarray(p.position, float), -nrm, -f, float(p.separation)))
            else:
                out.append(ContactPoint(n0, n1, np.asarray(p.position, float), nrm, f, float(p.separation)))
    return out


def forces_by_link(points: Iterable[ContactPoint], key: str = "a") -> dict[str, np.ndarray]:
    """Sum of contact forces per body name (``key="a"``: on the first selection's bodies)."""
    out: dict[str, np.ndarray] = {}
    for p in points:
        n = p.a if key == "a" else p.b
        out[n] = out.get(n, np.zeros(3)) + (p.force if key == "a" else -p.force)
    return out


def total_force(points: Iterable[ContactPoint]) -> np.ndarray:
    """Net force on the first selection's bodies (N)."""
    f = np.zeros(3)
    for p in points:
        f += p.force
    return f


def touching_links(points: Iterable[ContactPoint]) -> list[str]:
    """Sorted names of the ``a`` bodies that carry at least one contact point."""
    return sorted({p.a for p in points})


def pose_matrix(body) -> np.ndarray:
    """4x4 world pose of an entity or a physx component."""
    ent = getattr(body, "entity", None) or body
    return np.asarray(ent.get_pose().to_transformation_matrix(), float)


def _rigid(body):
    import sapien

    if isinstance(body, sapien.physx.PhysxRigidBodyComponent):
        return body
    comp = body.find_component_by_type(sapien.physx.PhysxRigidBodyComponent)
    if comp is None:
        raise ValueError(f"body {getattr(body, 'name', body)!r} has no dynamic rigid-body component")
    return comp


def body_velocity(body) -> tuple[np.ndarray, np.ndarray]:
    """(linear, angular) world velocity of a dynamic body (m/s, rad/s)."""
    r = _rigid(body)
    return np.asarray(r.get_linear_velocity(), float), np.asarray(r.get_angular_velocity(), float)


def body_speed(body, radius: float = 0.0) -> float:
    """|v| + radius |w|: an upper bound of the speed of any point within ``radius`` of the
    centre of mass (m/s); ``radius=0`` gives the centre-of-mass speed."""
    v, w = body_velocity(body)
    return float(np.linalg.norm(v) + radius * np.linalg.norm(w))
