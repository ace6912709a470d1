"""Box selection, the alignment rules and the pose variations of annex A.2, Sec. III.

Frames
------
* Object frame O (Sec. III): z normal to the object's base, origin where the middle axis meets
  the base plane (``pacman_lab.objects`` delivers meshes in this frame); the reference "z axis"
  of the rules below is O's z.
* Hand frame H: A.1's palm contact frame (``GRASP_FRAME_IN_PALM``, so both chapters use one
  hand frame): origin on the palm surface near the knuckles, z_H the approach direction (the
  outward palm normal, pointing into the box), x_H along the fingers, y_H = z_H x x_H. In the
  SoftHand palm frame (+x palm normal, +y thumb, +z fingers) this is ``H_IN_PALM``.
  ``H_IN_PALM_ACROSS`` (x_H across the palm, the fingers wrapping the box's longest side as
  around a handle) is the alternative, via the ``H_in_palm`` argument; on the chapter's
  objects it gave fewer stable grasps (see the chapter report).

Alignment (Sec. III, rules 1-3)
-------------------------------
1. x_H parallel to the longest side of the box.
2. z_H along the box axis with the smallest angle to the reference approach direction. The
   text reads "with respect to the z axis of the hand"; we take the hand's nominal approach
   from above, ``-z_O`` (the object stands on a table), as that reference, and sign the axis
   so that z_H . (-z_O) > 0: the hand comes from above.
   Tie rule: when rules 1 and 2 pick the same box axis, x_H stays on the longest side and z_H
   is the remaining box axis with the smallest angle to the vector from the box centroid to
   the object centroid, signed to point towards the object centroid (the hand comes from
   outside the object).
3. y_H = z_H x x_H (right-handed).
The frame H is placed 5 mm outside the box along -z_H: o_H = c_box - (e_z / 2 + 5 mm) z_H.

Variations (Sec. III-A): a translation x_t along and a rotation alpha_t about the box's
longest axis (the line through the box centre along x_H); the ranges are the collision-free
intervals around (0, 0) found by scanning each variable alone; poses are drawn uniformly from
the rectangle and kept when collision-free, until ``n_per_box`` are found.

Box selection: leaves of the decomposition ordered "outermost first" = by decreasing distance
from the box centre to the object centroid (the mean of the cloud); or ``"largest"`` = by
decreasing box volume.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .collision import HandBoxes
from .mvbb import BoxTree, OrientedBox

def _h_in_palm(x_along_fingers: bool) -> np.ndarray:
    """H in the SoftHand palm frame. Origin and z_H are those of A.1's palm contact frame
    (``GRASP_FRAME_IN_PALM``: on the palm surface, near the knuckles where the fingers wrap an
    object; z = outward palm normal), so both chapters put the hand at the same place relative
    to its target. x_H: across the palm (+y_palm, y_H = +z_palm along the fingers), or, with
    ``x_along_fingers``, A.1's x (+z_palm)."""
    from pacman_lab.robots.softhand import GRASP_FRAME_IN_PALM

    T = np.array(GRASP_FRAME_IN_PALM, float)
    if not x_along_fingers:
        z = T[:3, 2]
        x = np.array([0.0, 1.0, 0.0])
        T[:3, :3] = np.c_[x, np.cross(z, x), z]
    return T


#: H in the palm frame, A.1's convention (= ``GRASP_FRAME_IN_PALM``): x_H = +z_palm along the
#: fingers, y_H = -y_palm, z_H = +x_palm the outward palm normal. The default.
H_IN_PALM = _h_in_palm(True)
#: The alternative: x_H = +y_palm across the palm, y_H = +z_palm, z_H = +x_palm.
H_IN_PALM_ACROSS = _h_in_palm(False)


def order_boxes(tree: BoxTree, selection: str = "outermost", centroid: np.ndarray | None = None) -> list[int]:
    """Indices into ``tree.leaves()``: ``"outermost"`` (distance of the box centre from the
    object centroid, decreasing) or ``"largest"`` (volume, decreasing)."""
    leaves = tree.leaves()
    c = tree.points.mean(axis=0) if centroid is None else np.asarray(centroid, float)
    if selection == "outermost":
        key = [-float(np.linalg.norm(nd.box.center - c)) for nd in leaves]
    elif selection == "largest":
        key = [-nd.box.volume for nd in leaves]
    else:
        raise ValueError(f"selection must be 'outermost' or 'largest', got {selection!r}")
    return [int(i) for i in np.argsort(key, kind="stable")]


@dataclass(frozen=True)
class Alignment:
    """Result of rules 1-3 for one box: T_O^H (4x4), the axes picked and whether the tie rule fired."""

    T_OH: np.ndarray
    x_axis: int
    z_axis: int
    tie: bool


def align_hand(box: OrientedBox, object_centroid: np.ndarray, offset: float = 0.005,
               reference_approach=(0.0, 0.0, -1.0)) -> Alignment:
    """Rules 1-3 of Sec. III and the 5 mm placement; see the module docstring."""
    A, e = box.axes, box.extents
    ix = int(np.argmax(e))  # rule 1: longest side
    a_ref = np.asarray(reference_approach, float)
    a_ref = a_ref / np.linalg.norm(a_ref)
    iz = int(np.argmax(np.abs(A.T @ a_ref)))  # rule 2
    tie = iz == ix
    if tie:
        d = np.asarray(object_centroid, float) - box.center
        cand = [k for k in range(3) if k != ix]
        if np.linalg.norm(d) < 1e-12:  # box centred on the centroid: fall back to the reference
            d = a_ref
        iz = max(cand, key=lambda k: abs(float(A[:, k] @ d)))
        z = A[:, iz] * (1.0 if A[:, iz] @ d >= 0 else -1.0)
    else:
        z = A[:, iz] * (1.0 if A[:, iz] @ a_ref >= 0 else -1.0)
    x = A[:, ix].copy()
    # x's sign is free (the hand turned by pi about z_H); fix it for reproducibility
    if x[np.argmax(np.abs(x))] < 0:
        x = -x
    y = np.cross(z, x)  # rule 3
    T = np.eye(4)
    T[:3, :3] = np.c_[x, y, z]
    T[:3, 3] = box.center - (e[iz] / 2 + offset) * z
    return Alignment(T, ix, iz, tie)


def vary(T_OH: np.ndarray, box: OrientedBox, x_t: float, alpha_t: float) -> np.ndarray:
    """The pose variation of Sec. III-A: rotate T_O^H by ``alpha_t`` [rad] about the box's
    longest axis (the line through the box centre along x_H) and translate by ``x_t`` [m]
    along it."""
    a = T_OH[:3, 0]
    c, s = np.cos(alpha_t), np.sin(alpha_t)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    R = np.eye(3) + s * K + (1 - c) * K @ K
    out = np.eye(4)
    out[:3, :3] = R @ T_OH[:3, :3]
    out[:3, 3] = box.center + R @ (T_OH[:3, 3] - box.center) + x_t * a
    return out


def palm_pose(T_OH: np.ndarray, H_in_palm: np.ndarray = H_IN_PALM) -> np.ndarray:
    """Palm-frame pose (what the simulator places) from the hand frame H: T_O^P = T_O^H (T_P^H)^-1."""
    return T_OH @ np.linalg.inv(H_in_palm)


@dataclass
class BoxCandidates:
    """Candidate poses of one box: the nominal alignment, the scanned ranges and the samples."""

    box_index: int
    box: OrientedBox
    alignment: Alignment
    nominal_free: bool
    x_range: tuple[float, float]
    alpha_range: tuple[float, float]
    x_t: np.ndarray
    alpha_t: np.ndarray
    palm_poses: list[np.ndarray] = field(default_factory=list)
    draws: int = 0  # random draws needed (rejected ones included)

    def to_dict(self) -> dict:
        return {"box_index": self.box_index, "box": self.box.to_dict(), "tie": self.alignment.tie,
                "x_axis": self.alignment.x_axis, "z_axis": self.alignment.z_axis,
                "nominal_free": self.nominal_free, "x_range": list(self.x_range),
                "alpha_range": list(self.alpha_range), "x_t": self.x_t.tolist(),
                "alpha_t": self.alpha_t.tolist(), "draws": self.draws}


def _scan(free, lo, hi, step):
    """Largest interval [a, b] around 0 within [lo, hi] whose grid points are all collision-free."""
    b = 0.0
    while b + step <= hi + 1e-12 and free(b + step):
        b += step
    a = 0.0
    while a - step >= lo - 1e-12 and free(a - step):
        a -= step
    return a, b


def box_candidates(points: np.ndarray, box: OrientedBox, box_index: int, object_centroid: np.ndarray,
                   rng: np.random.Generator, hand: HandBoxes | None = None, n_per_box: int = 40,
                   offset: float = 0.005, alpha_max: float = np.pi / 2, n_scan: int = 20,
                   max_draws: int = 400, H_in_palm: np.ndarray = H_IN_PALM, batch: int = 40) -> BoxCandidates:
    """Sec. III-A for one box: align (rules 1-3), scan the collision-free ranges of x_t
    (within +- half the longest side) and alpha_t (within +- ``alpha_max``) in ``n_scan``
    steps each, then draw (x_t, alpha_t) uniformly until ``n_per_box`` collision-free poses
    are found (at most ``max_draws`` draws, checked ``batch`` at a time; ``draws`` counts the
    draws checked). When the nominal pose itself collides the full ranges are sampled."""
    hand = HandBoxes.softhand() if hand is None else hand
    al = align_hand(box, object_centroid, offset)
    # only points near the hand matter: prefilter once with a generous sphere
    # the palm origin stays within |H - c| + |x_t| of the box centre: a sphere that holds every
    # hand box for every variation
    reach = hand.bounding_radius() + float(np.linalg.norm(box.extents)) + offset + 0.01
    near = points[np.linalg.norm(points - box.center, axis=1) < reach]

    def free_at(x, a):
        return not hand.collides(near, palm_pose(vary(al.T_OH, box, x, a), H_in_palm))

    half = float(box.extents[al.x_axis]) / 2
    nominal_free = free_at(0.0, 0.0)
    if nominal_free:
        xr = _scan(lambda x: free_at(x, 0.0), -half, half, max(half / n_scan, 1e-4))
        ar = _scan(lambda a: free_at(0.0, a), -alpha_max, alpha_max, alpha_max / n_scan)
    else:
        xr, ar = (-half, half), (-alpha_max, alpha_max)
    xs, als, poses, draws = [], [], [], 0
    while len(poses) < n_per_box and draws < max_draws:
        m = min(batch, max_draws - draws)  # draws are checked in batches; kept in draw order
        x, a = rng.uniform(*xr, m), rng.uniform(*ar, m)
        draws += m
        Ts = np.array([palm_pose(vary(al.T_OH, box, x[k], a[k]), H_in_palm) for k in range(m)])
        free = ~hand.collides_many(near, Ts)
        for k in np.flatnonzero(free)[: n_per_box - len(poses)]:
            xs.append(float(x[k]))
            als.append(float(a[k]))
            poses.append(Ts[k])
    return BoxCandidates(box_index, box, al, nominal_free, (float(xr[0]), float(xr[1])),
                         (float(ar[0]), float(ar[1])), np.array(xs), np.array(als), poses, draws)


def generate_candidates(points: np.ndarray, tree: BoxTree, rng: np.random.Generator, n_boxes: int = 5,
                        n_candidates: int = 200, selection: str = "outermost", **kw) -> list[BoxCandidates]:
    """Sec. III-A: ``n_candidates`` collision-free poses over the first ``n_boxes`` boxes (5 x 40
    = 200 per object). Boxes are visited in selection order; a box on which no collision-free
    pose is found (the hand cannot reach it) is skipped and the next box takes its place, and
    the quota of a box that yields fewer poses passes on to the following ones. ``points`` is
    the cloud the collision check uses."""
    leaves = tree.leaves()
    centroid = tree.points.mean(axis=0)
    out, remaining, slots = [], int(n_candidates), int(n_boxes)
    order = order_boxes(tree, selection, centroid)
    for k, i in enumerate(order):
        if slots == 0 or remaining <= 0:
            break
        quota = -(-remaining // min(slots, len(order) - k))  # fewer boxes than slots: larger quotas
        c = box_candidates(points, leaves[i].box, i, centroid, rng, n_per_box=quota, **kw)
        if not c.palm_poses:
            continue
        out.append(c)
        remaining -= len(c.palm_poses)
        slots -= 1
    for c in out:  # top up a shortfall (unreachable last boxes) from the boxes that worked
        if remaining <= 0:
            break
        extra = box_candidates(points, c.box, c.box_index, centroid, rng, n_per_box=remaining, **kw)
        c.x_t = np.r_[c.x_t, extra.x_t]
        c.alpha_t = np.r_[c.alpha_t, extra.alpha_t]
        c.palm_poses.extend(extra.palm_poses)
        c.draws += extra.draws
        remaining -= len(extra.palm_poses)
    return out
