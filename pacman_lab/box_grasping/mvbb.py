"""Fit-and-split decomposition of a point cloud into oriented boxes (annex A.2, Sec. II).

Implements Algorithm 1 (``BoxApproximate``) and Algorithm 2 (``FindBestSplit``) of
Bonilla et al., "Grasp Planning with Soft Hands using Bounding Box Object Decomposition",
after Huebner et al. (ICRA 2008):

* ``FindBoundingBox``: an oriented box of the points. The paper takes the box axes from a
  Principal Component Analysis (Sec. III: "the orientation of the boxes come from the
  principal axis defined by the PCA performed inside the FindBoundingBox function"),
  ``method="pca"``. For comparison ``method="minimum"`` gives a true minimum-volume oriented
  box (``trimesh.bounds.oriented_bounds``, exact on the convex hull).
* ``nonOppositeFaces``: the three faces with normals along the three box axes.
* ``FindBestSplit``: the points are projected on each face; on each face a split line is
  searched along both in-face axes over a regular grid of ``n_grid`` cells (the ``n_grid - 1``
  interior lines, the paper's ``width(faces[i])`` / ``height(faces[i])`` loops); the cost of a
  split is ``a1 + a2``, the areas of the 2D bounding rectangles (in the face's axes) of the two
  halves; the minimum over the 3 faces x 2 axes x (n_grid - 1) lines wins.
* The best split is applied to the 3D points, both halves get their own ``FindBoundingBox``
  and the split is kept when ``percentualVolume = (V(p) + V(q)) / V(box) < t`` (Alg. 1, line 5);
  accepted halves are decomposed again.

The result is a :class:`BoxTree`: every node holds its box and the indices of its points;
the leaves are the decomposition.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

# Relative singular-value threshold under which a cloud counts as collinear or coplanar.
DEGENERATE_RTOL = 1e-9


# --------------------------------------------------------------------------- validation
def validate_points(points) -> np.ndarray:
    """Return ``points`` as a float (N, 3) array or raise ``ValueError`` with a clear message.

    Errors (messages are part of the interface and tested):
    ``points must be an (N, 3) array, got shape (...)``;
    ``points contain NaN or infinite coordinates``;
    ``need at least 4 points to fit a box, got N``;
    ``degenerate point cloud: the points are coincident|collinear|coplanar``.
    """
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points must be an (N, 3) array, got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError("points contain NaN or infinite coordinates")
    if len(p) < 4:
        raise ValueError(f"need at least 4 points to fit a box, got {len(p)}")
    rank = _rank(p)
    if rank < 3:
        kind = {0: "coincident", 1: "collinear", 2: "coplanar"}[rank]
        raise ValueError(f"degenerate point cloud: the points are {kind}")
    return p


def validate_t(t) -> float:
    """The stop parameter t of Algorithm 1 must lie in (0, 1]."""
    try:
        tf = float(t)
    except (TypeError, ValueError):
        raise ValueError(f"t must be in (0, 1], got {t!r}") from None
    if not (0.0 < tf <= 1.0):  # also rejects NaN
        raise ValueError(f"t must be in (0, 1], got {t!r}")
    return tf


def _rank(p: np.ndarray) -> int:
    q = p - p.mean(axis=0)
    s = np.linalg.svd(q, compute_uv=False)
    scale = max(float(np.abs(p).max()), 1.0) if len(p) else 1.0
    if s[0] <= DEGENERATE_RTOL * scale:
        return 0
    return int(np.sum(s > DEGENERATE_RTOL * s[0]))


# --------------------------------------------------------------------------- boxes
@dataclass(frozen=True)
class OrientedBox:
    """An oriented box: ``center`` (3,), ``axes`` (3, 3) with the unit box axes as columns
    (right-handed), ``extents`` (3,) full side lengths along those axes [m]."""

    center: np.ndarray
    axes: np.ndarray
    extents: np.ndarray

    @property
    def volume(self) -> float:
        return float(np.prod(self.extents))

    @property
    def transform(self) -> np.ndarray:
        """4x4 pose of the box frame in the cloud frame."""
        T = np.eye(4)
        T[:3, :3] = self.axes
        T[:3, 3] = self.center
        return T

    def to_local(self, points: np.ndarray) -> np.ndarray:
        return (np.asarray(points, float) - self.center) @ self.axes

    def contains(self, points: np.ndarray, tol: float = 1e-9) -> np.ndarray:
        """Boolean mask of the points inside the box (inclusive, with tolerance ``tol`` [m])."""
        loc = self.to_local(points)
        return np.all(np.abs(loc) <= self.extents / 2 + tol, axis=1)

    def corners(self) -> np.ndarray:
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
        return self.center + (signs * self.extents / 2) @ self.axes.T

    def transformed(self, T: np.ndarray) -> "OrientedBox":
        """The same box after the rigid transform ``T`` (4x4) of its cloud."""
        R, d = T[:3, :3], T[:3, 3]
        return OrientedBox(R @ self.center + d, R @ self.axes, self.extents.copy())

    def to_dict(self) -> dict:
        return {"center": self.center.tolist(), "axes": self.axes.tolist(),
                "extents": self.extents.tolist(), "volume": self.volume}


def _box_in_frame(points: np.ndarray, axes: np.ndarray) -> OrientedBox:
    loc = points @ axes
    lo, hi = loc.min(axis=0), loc.max(axis=0)
    return OrientedBox(axes @ ((lo + hi) / 2), axes, hi - lo)


def pca_axes(points: np.ndarray) -> np.ndarray:
    """Principal axes (columns, decreasing variance, right-handed) of the points."""
    q = points - points.mean(axis=0)
    cov = q.T @ q / max(len(points), 1)
    w, v = np.linalg.eigh(cov)
    v = v[:, ::-1]
    # A deterministic sign (largest component positive) keeps results reproducible.
    for k in range(3):
        if v[np.argmax(np.abs(v[:, k])), k] < 0:
            v[:, k] = -v[:, k]
    if np.linalg.det(v) < 0:
        v[:, 2] = -v[:, 2]
    return v


def find_bounding_box(points, method: str = "pca", validate: bool = True) -> OrientedBox:
    """``FindBoundingBox`` of Algorithm 1.

    ``method="pca"``: box aligned with the principal axes of the points (the paper's choice);
    ``method="minimum"``: the true minimum-volume oriented box of the convex hull
    (``trimesh.bounds.oriented_bounds``). With ``validate=False`` small or degenerate clouds
    still get a (possibly flat) PCA box; used for the halves inside the recursion.
    """
    p = validate_points(points) if validate else np.asarray(points, float)
    if method == "pca":
        return _box_in_frame(p, pca_axes(p))
    if method == "minimum":
        if len(p) < 4 or _rank(p) < 3:
            return _box_in_frame(p, pca_axes(p))
        import trimesh

        to_origin, extents = trimesh.bounds.oriented_bounds(p)
        T = np.linalg.inv(to_origin)
        axes = T[:3, :3].copy()
        if np.linalg.det(axes) < 0:
            axes[:, 2] = -axes[:, 2]
        # Re-derive centre/extents from the points in these axes (robust to trimesh padding).
        return _box_in_frame(p, axes)
    raise ValueError(f"method must be 'pca' or 'minimum', got {method!r}")


# --------------------------------------------------------------------------- split search
@dataclass(frozen=True)
class Split:
    """Best split of Algorithm 2: the points with local coordinate ``axis`` < ``offset`` go to
    the first half. ``face`` is the normal axis of the face the points were projected on."""

    face: int
    axis: int
    offset: float
    area: float  # a1 + a2 [m^2], or (a1 + a2) / A_face with the relative criterion


def find_best_split(points: np.ndarray, box: OrientedBox, n_grid: int = 50,
                    min_points: int = 4, criterion: str = "relative") -> Split | None:
    """``FindBestSplit`` (Algorithm 2) over the three non-opposite faces of ``box``.

    For face ``k`` (normal = box axis k) the projected 2D points have the two other local
    coordinates; the split lines are the ``n_grid - 1`` interior lines of a regular grid along
    each of these two axes; a split's cost is the sum of the areas of the axis-aligned 2D
    bounding rectangles of the two halves. Splits leaving fewer than ``min_points`` points on a
    side are not considered. Returns ``None`` when no split is admissible.

    ``criterion="absolute"`` compares ``a1 + a2`` across faces literally as Algorithm 2 is
    printed; this favours the smallest face, whose projection is often a filled rectangle on
    which every split ties (an L of two boxes seen along its long side). ``"relative"``
    (default, our choice) compares ``(a1 + a2) / A_face``, the fraction of the face's own 2D
    bounding area the two halves keep, so faces of different size compete fairly.
    """
    if criterion not in ("relative", "absolute"):
        raise ValueError(f"criterion must be 'relative' or 'absolute', got {criterion!r}")
    loc = box.to_local(points)
    n = len(loc)
    best: Split | None = None
    for face in range(3):
        in_face = [a for a in range(3) if a != face]
        for axis in in_face:
            other = in_face[0] if in_face[1] == axis else in_face[1]
            ext = box.extents[axis]
            if ext <= 0:
                continue
            u, v = loc[:, axis], loc[:, other]
            b = np.clip(((u + ext / 2) / ext * n_grid).astype(int), 0, n_grid - 1)
            cnt = np.bincount(b, minlength=n_grid)
            stats = []
            for arr in (u, v):
                mn = np.full(n_grid, np.inf)
                mx = np.full(n_grid, -np.inf)
                np.minimum.at(mn, b, arr)
                np.maximum.at(mx, b, arr)
                stats.append((mn, mx))
            (umin, umax), (vmin, vmax) = stats
            # Left half = bins [0, j), right half = bins [j, n_grid), j = 1..n_grid-1.
            lcnt = np.cumsum(cnt)[:-1]
            rcnt = n - lcnt

            def pre(a, f):
                return f.accumulate(a)[:-1]

            def suf(a, f):
                return f.accumulate(a[::-1])[::-1][1:]

            with np.errstate(invalid="ignore"):
                a1 = (pre(umax, np.maximum) - pre(umin, np.minimum)) * \
                     (pre(vmax, np.maximum) - pre(vmin, np.minimum))
                a2 = (suf(umax, np.maximum) - suf(umin, np.minimum)) * \
                     (suf(vmax, np.maximum) - suf(vmin, np.minimum))
            ok = (lcnt >= min_points) & (rcnt >= min_points)
            if not ok.any():
                continue
            face_area = (u.max() - u.min()) * (v.max() - v.min())
            scale = face_area if (criterion == "relative" and face_area > 0) else 1.0
            cost = np.where(ok, (a1 + a2) / scale, np.inf)
            j = int(np.argmin(cost))
            if best is None or cost[j] < best.area:
                best = Split(face, axis, float(-ext / 2 + (j + 1) * ext / n_grid), float(cost[j]))
    return best


# --------------------------------------------------------------------------- tree
@dataclass
class BoxNode:
    """A node of the decomposition tree: its box, the indices of its points in the input
    cloud, and, when the split was kept, its two children and the volume ratio."""

    box: OrientedBox
    indices: np.ndarray
    depth: int
    children: list["BoxNode"] = field(default_factory=list)
    split: Split | None = None
    ratio: float | None = None  # percentualVolume of the best split (kept or not)

    @property
    def is_leaf(self) -> bool:
        return not self.children


@dataclass
class BoxTree:
    """Result of Algorithm 1 on ``points`` with stop parameter ``t``."""

    points: np.ndarray
    root: BoxNode
    t: float
    method: str
    n_grid: int

    def nodes(self) -> list[BoxNode]:
        out, stack = [], [self.root]
        while stack:
            nd = stack.pop()
            out.append(nd)
            stack.extend(reversed(nd.children))
        return out

    def leaves(self) -> list[BoxNode]:
        return [nd for nd in self.nodes() if nd.is_leaf]

    @property
    def boxes(self) -> list[OrientedBox]:
        return [nd.box for nd in self.leaves()]

    def labels(self) -> np.ndarray:
        """Leaf index (in :meth:`leaves` order) of every input point."""
        lab = np.full(len(self.points), -1, int)
        for k, nd in enumerate(self.leaves()):
            lab[nd.indices] = k
        return lab

    def to_dict(self) -> dict:
        return {"t": self.t, "method": self.method, "n_grid": self.n_grid,
                "n_points": int(len(self.points)),
                "leaves": [{**nd.box.to_dict(), "n_points": int(len(nd.indices)), "depth": nd.depth}
                           for nd in self.leaves()]}


def decompose(points, t: float, method: str = "pca", n_grid: int = 50, min_points: int = 4,
              max_depth: int = 12, criterion: str = "relative") -> BoxTree:
    """Algorithm 1 (``BoxApproximate``) on a point cloud.

    points : (N, 3) array [m]; t : stop parameter in (0, 1] (a split is kept when the two
    halves' volume over the parent's is < t); method : ``FindBoundingBox`` ("pca" as in the
    paper, or "minimum"); n_grid : split lines per face axis are the n_grid - 1 interior
    lines of a regular grid; min_points : smallest half a split may leave (also: nodes with
    fewer than 2 * min_points are not split); max_depth : a guard against runaway recursion.
    """
    p = validate_points(points)
    t = validate_t(t)
    if n_grid < 2:
        raise ValueError(f"n_grid must be >= 2, got {n_grid}")
    if min_points < 1:
        raise ValueError(f"min_points must be >= 1, got {min_points}")
    root = BoxNode(find_bounding_box(p, method), np.arange(len(p)), 0)
    stack = [root]
    while stack:  # iterative recursion: deep trees on 1e5 points stay cheap
        nd = stack.pop()
        if nd.depth >= max_depth or len(nd.indices) < 2 * min_points or nd.box.volume <= 0:
            continue
        pts = p[nd.indices]
        sp = find_best_split(pts, nd.box, n_grid, min_points, criterion)
        if sp is None:
            continue
        left = nd.box.to_local(pts)[:, sp.axis] < sp.offset
        halves = [nd.indices[left], nd.indices[~left]]
        boxes = [find_bounding_box(p[h], method, validate=False) for h in halves]
        ratio = (boxes[0].volume + boxes[1].volume) / nd.box.volume
        nd.split, nd.ratio = sp, float(ratio)
        if ratio < t:
            nd.children = [BoxNode(bx, h, nd.depth + 1) for bx, h in zip(boxes, halves)]
            stack.extend(reversed(nd.children))
    return BoxTree(p, root, t, method, n_grid)


def pca_vs_minimum(points) -> dict:
    """FindBoundingBox with PCA axes against the true minimum-volume box on the same points."""
    p = validate_points(points)
    a = find_bounding_box(p, "pca")
    b = find_bounding_box(p, "minimum")
    return {"pca_volume": a.volume, "min_volume": b.volume, "ratio": a.volume / b.volume,
            "pca_extents": sorted(a.extents.tolist(), reverse=True),
            "min_extents": sorted(b.extents.tolist(), reverse=True)}
