"""Procedural kitchenware: unions of convex parts by construction, in the A.2 Sec. III frame.

Every object is a list of closed convex meshes (thin wall tiles, discs, boxes), so the collision
shapes need no decomposition and the visual mesh (their concatenation) is watertight. Walls are
rings of tiles (the convex hull of an annular sector between two heights); tiles share faces,
so the sum of part volumes is the union's volume up to the small overlaps of handles with walls.
Frame: z up, the base on z = 0, the middle axis on z, x towards the handle (cup, kettle: the
spout), pot and colander handles on +-x. Sizes follow the scans (MANIFEST extents, mm):
cup ~ cyl_w_closed_handle (88 mm diameter, 101 mm high), pot ~ pot (133 mm body, 84 mm high),
plate ~ plain_ceramic_plate (229 mm, 30 mm high), kettle ~ kettle (195 mm body, 234 mm high).
"""
from __future__ import annotations

import numpy as np

__all__ = ["BUILDERS", "build", "wall_ring", "box", "disc"]


def _hull(points) -> "trimesh.Trimesh":  # noqa: F821
    import trimesh

    return trimesh.convex.convex_hull(np.asarray(points, dtype=float))


def box(extents, center, yaw: float = 0.0, pitch: float = 0.0):
    """A box part; ``pitch`` rotates about y before ``yaw`` about z."""
    import trimesh

    m = trimesh.creation.box(extents=extents)
    cy, sy, cp, sp = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch)
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    T = np.eye(4)
    T[:3, :3] = Rz @ Ry
    T[:3, 3] = center
    m.apply_transform(T)
    return m


def disc(radius: float, z0: float, z1: float, sections: int = 32, center=(0.0, 0.0)):
    th = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    ring = np.c_[center[0] + radius * np.cos(th), center[1] + radius * np.sin(th)]
    return _hull(np.r_[np.c_[ring, np.full(sections, z0)], np.c_[ring, np.full(sections, z1)]])


def frustum(r0: float, r1: float, z0: float, z1: float, sections: int = 32):
    th = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    c, s = np.cos(th), np.sin(th)
    return _hull(np.r_[np.c_[r0 * c, r0 * s, np.full(sections, z0)], np.c_[r1 * c, r1 * s, np.full(sections, z1)]])


def wall_ring(r_bottom: float, r_top: float, z0: float, z1: float, thickness: float,
              sections: int = 24, rows: int = 1, skip=None) -> list:
    """Tiles of a conical wall (outer radius r(z) linear from r_bottom to r_top).

    ``skip(row, col) -> bool`` leaves tiles out: the holes of a colander.
    """
    parts = []
    zs = np.linspace(z0, z1, rows + 1)
    th = np.linspace(0, 2 * np.pi, sections + 1)
    for i in range(rows):
        za, zb = zs[i], zs[i + 1]
        ra = r_bottom + (r_top - r_bottom) * (za - z0) / (z1 - z0)
        rb = r_bottom + (r_top - r_bottom) * (zb - z0) / (z1 - z0)
        for j in range(sections):
            if skip is not None and skip(i, j):
                continue
            pts = []
            for t in (th[j], th[j + 1]):
                c, s = np.cos(t), np.sin(t)
                for r, z in ((ra, za), (rb, zb)):
                    pts += [(r * c, r * s, z), ((r - thickness) * c, (r - thickness) * s, z)]
            parts.append(_hull(pts))
    return parts


def _loop_handle(x_root: float, reach: float, z_low: float, z_high: float, bar: float, width: float, sign: float = 1.0):
    """A closed D-shaped handle of three boxes on the +x (or -x) side."""
    xo = x_root + reach - bar / 2
    zc = (z_low + z_high) / 2
    return [
        box((reach + bar / 2, width, bar), (sign * (x_root + reach / 2), 0, z_high)),
        box((reach + bar / 2, width, bar), (sign * (x_root + reach / 2), 0, z_low)),
        box((bar, width, z_high - z_low + bar), (sign * xo, 0, zc)),
    ]


def cylinder(radius: float = 0.035, height: float = 0.12, sections: int = 32) -> list:
    """A solid cylinder (a can), base on z = 0."""
    return [disc(radius, 0.0, height, sections)]


def cup(radius: float = 0.044, height: float = 0.100, wall: float = 0.004, bottom: float = 0.006) -> list:
    """Mug like ``cyl_w_closed_handle``: open-top thin wall, closed bottom, D handle on +x."""
    parts = wall_ring(radius, radius, bottom, height, wall, sections=20)
    parts.append(disc(radius, 0.0, bottom, 20))
    parts += _loop_handle(radius - wall, 0.031, 0.022, 0.080, 0.008, 0.012)
    return parts


def pot(radius: float = 0.066, height: float = 0.084, wall: float = 0.003, bottom: float = 0.004) -> list:
    """Cooking pot with two loop handles on +-x near the rim."""
    parts = wall_ring(radius, radius, bottom, height, wall, sections=24)
    parts.append(disc(radius, 0.0, bottom, 24))
    for sgn in (1.0, -1.0):
        parts += _loop_handle(radius - wall, 0.035, height - 0.030, height - 0.008, 0.008, 0.040, sgn)
    return parts


#: Colander wall tiling: rows x sections tiles; in rows 1 and 2 every other tile is a hole,
#: offset between the rows (a checkerboard of ~28 x 25 mm holes); 63 convex parts in all.
COLANDER_ROWS, COLANDER_SECTIONS, COLANDER_FOOT = 4, 20, 0.006


def colander_is_hole(row: int, col: int) -> bool:
    return (row == 1 and col % 2 == 1) or (row == 2 and col % 2 == 0)


def colander(r_top: float = 0.115, r_bottom: float = 0.075, height: float = 0.105, wall: float = 0.003) -> list:
    """Colander: conical perforated wall (see :func:`colander_is_hole`), a foot disc, two tab
    handles on +-x. The database has no colander (A.2 Table I uses one)."""
    parts = wall_ring(r_bottom, r_top, COLANDER_FOOT, height, wall, sections=COLANDER_SECTIONS,
                      rows=COLANDER_ROWS, skip=colander_is_hole)
    parts.append(disc(r_bottom, 0.0, 0.006, 32))
    for sgn in (1.0, -1.0):
        parts.append(box((0.045, 0.05, 0.006), (sgn * (r_top + 0.0175), 0, height - 0.003)))
    return parts


def plate(radius: float = 0.1145, foot_radius: float = 0.07, height: float = 0.030, thickness: float = 0.005) -> list:
    """Plate like ``plain_ceramic_plate``: flat well, conical rim rising to ``height``."""
    parts = [disc(foot_radius, 0.0, thickness, 32)]
    # the rim: tiles of a cone from the well's edge up to the lip
    th = np.linspace(0, 2 * np.pi, 33)
    for j in range(32):
        pts = []
        for t in (th[j], th[j + 1]):
            c, s = np.cos(t), np.sin(t)
            pts += [(foot_radius * c, foot_radius * s, 0.0), (foot_radius * c, foot_radius * s, thickness),
                    (radius * c, radius * s, height - thickness), (radius * c, radius * s, height)]
        parts.append(_hull(pts))
    return parts


def kettle(r_bottom: float = 0.097, r_top: float = 0.065, body_height: float = 0.14) -> list:
    """Kettle like ``kettle``: solid frustum body, lid knob, arched handle over the top, spout
    towards +x (x points at the spout, as the scan's frame finder chooses)."""
    parts = [frustum(r_bottom, r_top, 0.0, body_height, 32)]
    parts.append(disc(0.012, body_height - 0.002, body_height + 0.018, 16))
    # handle: two posts and a bar, in the y = 0 plane across the top
    top = body_height + 0.085
    for x in (-0.045, 0.045):
        parts.append(box((0.014, 0.022, top - body_height + 0.01), (x, 0, (top + body_height) / 2 - 0.005)))
    parts.append(box((0.104, 0.022, 0.014), (0, 0, top)))
    # spout: a tilted frustum leaving the body at mid height
    L, ang = 0.075, np.radians(45)
    a = np.array([r_bottom - 0.02 - 0.3 * (r_bottom - r_top), 0, 0.05])
    d = np.array([np.cos(ang), 0, np.sin(ang)])
    e1, e2 = np.array([-np.sin(ang), 0, np.cos(ang)]), np.array([0, 1.0, 0])
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    ring = lambda c, r: [c + r * (np.cos(u) * e1 + np.sin(u) * e2) for u in t]  # noqa: E731
    parts.append(_hull(ring(a, 0.020) + ring(a + L * d, 0.009)))
    return parts


BUILDERS = {"cylinder": cylinder, "cup": cup, "pot": pot, "colander": colander, "plate": plate, "kettle": kettle}


def build(name: str) -> list:
    """Convex parts of a procedural object by name (see :data:`BUILDERS`)."""
    if name not in BUILDERS:
        raise ValueError(f"unknown procedural object {name!r}; known: {', '.join(BUILDERS)}")
    return BUILDERS[name]()
