"""The object frame of A.2 Sec. III, found on a scan.

A.2 Sec. III: "the frame attached to the point cloud of the object is defined always with the
z axis in the normal direction of its base. Then, the x axis is oriented to some features of
interest (a handle, for example) and parallel to the plane of the object base. The origin is
placed always in the intersection of the middle axis of the object and the base plane."

How we find it (all on the vertices, metres):

1. **Base plane.** The base is a planar face of the convex hull (the object rests on it). Hull
   triangles are clustered by normal (within ``cluster_deg``); among clusters whose normal lies
   within 75 deg of the asset's nominal "down" (``down_hint``; the database says y up, but the
   kettle scan lies with its base at -z and the plate is tilted by about 30 deg) the one with
   the largest area wins. Its area-weighted mean normal is -z; the plane touches the lowest
   vertex along it (a support plane, so nothing is below z = 0).
2. **Middle axis.** The vertical line through the centre of the body's silhouette circle in
   the base plane: the outermost vertex of each 5 deg azimuth bin, leaving out bins that stick
   out by > 25 % (handles, spouts), fitted by a least-squares circle, four times from the new
   centre. (The foot print does not work: the pan's bottom is scanned only in part and the tip
   of its sloping handle reaches the base plane.)
3. **x axis.** Radial extent r_max(theta) of the vertices about the middle axis in 5 deg bins;
   the body radius is the fitted circle's radius. If the largest protrusion exceeds ``feature_frac`` of the
   body radius, x points at it (the mean direction of the protruding vertices): the handle of
   a mug or pan, the spout of the kettle. Otherwise (plates, bowls) x is the major principal
   axis of the centred xy vertices, its sign chosen by positive third moment, so
   the frame is still deterministic.

**How sure we are.** A scan that barely covers its base can make a wall or a rim the largest
hull face, and a mug comes out lying on its side. Two numbers go with every frame: the
``support_ratio``, the area of the support polygon (convex hull of the vertices within
:data:`SUPPORT_TOL` of the base plane) over the footprint (convex hull of all vertices projected
on it), and ``base_tilt_deg``, the angle between the chosen base normal and the hint.
:meth:`ObjectFrame.problem` names what is poor (support ratio below :data:`MIN_SUPPORT_RATIO`,
tilt above :data:`MAX_TILT_DEG`); the loaders issue it as a :class:`BaseFrameWarning`. On the 36
database scans (y down hint, the kettle -z) the ratio is 0.26-0.99 for the four the chapters use,
0.03 and 0.07 for the two big pans whose bottoms are scanned in part; three (a lid, a palette and
a spoon) come out 48-79 deg from the hint.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ObjectFrame", "find_object_frame", "BaseFrameWarning", "SUPPORT_TOL", "MIN_SUPPORT_RATIO",
           "MAX_TILT_DEG"]

#: Vertices within this height (m) of the base plane touch the table: about the scans' noise
#: and the 2 mm voxel pitch of the volume check.
SUPPORT_TOL = 0.002
#: A support polygon below this share of the footprint is reported as poor.
MIN_SUPPORT_RATIO = 0.1
#: A base normal further than this from the hint is reported (the plate's scan is 21 deg off, the
#: kettle's 28 deg: the hint is nominal).
MAX_TILT_DEG = 45.0


class BaseFrameWarning(UserWarning):
    """The base found on a scan is poorly supported or far from the hint: the frame may be wrong."""


@dataclass(frozen=True)
class ObjectFrame:
    """``T`` maps input coordinates to the object frame: x_obj = T[:3,:3] x + T[:3,3]."""

    T: np.ndarray
    feature: str | None  # "protrusion" if x points at a feature, None if x is a principal axis
    feature_protrusion: float  # protrusion beyond the body radius / body radius
    body_radius: float  # median r_max (m)
    base_tilt_deg: float  # angle between the base normal and the down hint
    support_area: float = float("nan")  # m^2: hull of the vertices within SUPPORT_TOL of z = 0
    footprint_area: float = float("nan")  # m^2: hull of all vertices projected on the base plane

    @property
    def support_ratio(self) -> float:
        """Support polygon / footprint (1: a flat base as wide as the object; see the module docstring)."""
        if not self.footprint_area > 0:  # NaN: not measured (a frame built by hand)
            return float("nan") if np.isnan(self.footprint_area) else 0.0
        return self.support_area / self.footprint_area

    def problem(self) -> str | None:
        """What makes this frame doubtful, or None."""
        issues = []
        if self.support_ratio < MIN_SUPPORT_RATIO:
            issues.append(f"support polygon {self.support_area * 1e4:.1f} cm^2 is {self.support_ratio:.0%} of the "
                          f"{self.footprint_area * 1e4:.1f} cm^2 footprint (< {MIN_SUPPORT_RATIO:.0%})")
        if self.base_tilt_deg > MAX_TILT_DEG:
            issues.append(f"base normal {self.base_tilt_deg:.0f} deg from the down hint (> {MAX_TILT_DEG:.0f} deg)")
        return "; ".join(issues) or None


def _orthonormal_from_z(z: np.ndarray) -> np.ndarray:
    z = z / np.linalg.norm(z)
    a = np.array([1.0, 0, 0]) if abs(z[0]) < 0.9 else np.array([0, 1.0, 0])
    x = a - z * (a @ z)
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z], axis=1)


def _polygon_centroid(xy: np.ndarray) -> np.ndarray:
    from scipy.spatial import ConvexHull

    if len(xy) < 3:
        return xy.mean(axis=0)
    hull = ConvexHull(xy)
    p = xy[hull.vertices]
    q = np.roll(p, -1, axis=0)
    cross = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
    area = cross.sum() / 2
    if abs(area) < 1e-12:
        return p.mean(axis=0)
    return ((p + q) * cross[:, None]).sum(axis=0) / (6 * area)


_NB = 72  # azimuth bins of 5 deg


def _bins(xy: np.ndarray) -> np.ndarray:
    th = np.arctan2(xy[:, 1], xy[:, 0])
    return ((th + np.pi) / (2 * np.pi) * _NB).astype(int) % _NB


def _body_circle(xy: np.ndarray, iters: int = 4) -> tuple[np.ndarray, float]:
    """Centre and radius of the body's silhouette circle in the base plane.

    The outermost point of each azimuth bin lies on the silhouette; bins that stick out by more
    than 25 % of the median extent (handles, spouts) are left out and a circle is fitted to the
    rest by linear least squares (Kasa fit); repeated from the new centre.
    """
    c = _polygon_centroid(xy)
    R = 0.0
    for _ in range(iters):
        d = xy - c
        r = np.linalg.norm(d, axis=1)
        b = _bins(d)
        order = np.lexsort((r, b))  # by bin, then radius: last of each bin is its outermost point
        last = np.r_[np.flatnonzero(np.diff(b[order])), len(order) - 1]
        idx = order[last]
        rm = r[idx]
        keep = rm < 1.25 * np.median(rm)
        P = xy[idx[keep]]
        A = np.c_[2 * P, np.ones(len(P))]
        sol, *_ = np.linalg.lstsq(A, (P**2).sum(axis=1), rcond=None)
        c = sol[:2]
        R = float(np.sqrt(max(sol[2] + c @ c, 0.0)))
    return c, R


def find_object_frame(
    vertices: np.ndarray,
    down_hint=(0.0, -1.0, 0.0),
    *,
    cluster_deg: float = 8.0,
    feature_frac: float = 0.15,
) -> ObjectFrame:
    """Object frame of a scan given its vertices (metres). See the module docstring."""
    from scipy.spatial import ConvexHull

    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 3 or len(v) < 4:
        raise ValueError(f"find_object_frame: need an (N, 3) array of N >= 4 vertices, got shape {v.shape}")
    if not np.isfinite(v).all():
        raise ValueError(f"find_object_frame: {int((~np.isfinite(v)).any(axis=1).sum())} vertices are NaN or infinite")
    hint = _check_hint(down_hint)
    hull = ConvexHull(v)
    eq = hull.equations  # outward unit normals n and offsets: n.x + d <= 0 inside
    tri = v[hull.simplices]
    areas = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    normals = eq[:, :3]
    cos_c = np.cos(np.radians(cluster_deg))
    cand = np.flatnonzero(normals @ hint > np.cos(np.radians(75)))
    if len(cand) == 0:
        cand = np.arange(len(normals))
    # area of hull triangles whose normal is within cluster_deg of each candidate's normal
    sim = normals[cand] @ normals.T > cos_c
    score = sim.astype(float) @ areas
    best = cand[int(np.argmax(score))]
    members = normals @ normals[best] > cos_c
    n_down = (normals[members] * areas[members, None]).sum(axis=0)
    n_down /= np.linalg.norm(n_down)
    tilt = float(np.degrees(np.arccos(np.clip(n_down @ hint, -1, 1))))

    R0 = _orthonormal_from_z(-n_down)  # columns: provisional x, y, z(up) in input coordinates
    p = v @ R0  # coordinates in the provisional frame
    z0 = p[:, 2].min()
    c_xy, body = _body_circle(p[:, :2])
    xy = p[:, :2] - c_xy

    r = np.linalg.norm(xy, axis=1)
    b = _bins(xy)
    rmax = np.zeros(_NB)
    np.maximum.at(rmax, b, r)
    prot = rmax - body
    k = int(np.argmax(prot))
    rel = float(prot[k] / body) if body > 0 else 0.0
    if rel > feature_frac:
        near = (np.abs(((b - k + _NB // 2) % _NB) - _NB // 2) <= 2) & (r > body + 0.5 * prot[k])
        d = (xy[near] / r[near, None]).mean(axis=0)
        feature = "protrusion"
    else:
        w, vec = np.linalg.eigh(np.cov(xy.T))
        d = vec[:, -1]
        if np.mean((xy @ d) ** 3) < 0:
            d = -d
        feature = None
    ang = np.arctan2(d[1], d[0])
    c, s = np.cos(ang), np.sin(ang)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])  # provisional -> object axes
    R = R0 @ Rz  # columns: object x, y, z in input coordinates
    origin = R0 @ np.array([c_xy[0], c_xy[1], z0])
    T = np.eye(4)
    T[:3, :3] = R.T
    T[:3, 3] = -R.T @ origin
    return ObjectFrame(T=T, feature=feature, feature_protrusion=rel, body_radius=body,
                       base_tilt_deg=tilt, **_support(p, z0))


def _check_hint(down_hint) -> np.ndarray:
    try:
        hint = np.asarray(down_hint, dtype=float).reshape(3)
    except (TypeError, ValueError):
        raise ValueError(f"down_hint must be a 3-vector, got {down_hint!r}") from None
    n = np.linalg.norm(hint)
    if not np.isfinite(n) or n == 0:
        raise ValueError(f"down_hint must be a finite non-zero 3-vector, got {down_hint!r}")
    return hint / n


def _hull_area(xy: np.ndarray) -> float:
    from scipy.spatial import ConvexHull, QhullError

    if len(xy) < 3:
        return 0.0
    try:
        return float(ConvexHull(xy).volume)  # 2-D hull: volume is the area
    except QhullError:  # collinear points: a line contact
        return 0.0


def _support(p: np.ndarray, z0: float) -> dict:
    """Support polygon and footprint areas, ``p`` in the provisional frame (z up)."""
    low = p[p[:, 2] - z0 < SUPPORT_TOL, :2]
    return {"support_area": _hull_area(low), "footprint_area": _hull_area(p[:, :2])}
