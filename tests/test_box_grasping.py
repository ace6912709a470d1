"""Tests of annex A.2: MVBB fit-and-split (Alg. 1-2), box-aligned hand poses (Sec. III),
the 6-box hand collision check and the chapter's invariants."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pacman_lab.box_grasping import mvbb
from pacman_lab.box_grasping.mvbb import decompose, find_bounding_box


def solid_box(rng, lo, hi, n):
    return rng.uniform(lo, hi, (n, 3))


def surface_box(rng, lo, hi, n):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    p = rng.uniform(lo, hi, (n, 3))
    ax = rng.integers(0, 3, n)
    side = rng.integers(0, 2, n).astype(bool)
    p[np.arange(n), ax] = np.where(side, hi[ax], lo[ax])
    return p


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def leaf_aabbs(tree):
    """Axis-aligned bounds of each leaf's points, sorted by volume (largest first)."""
    out = []
    for nd in tree.leaves():
        p = tree.points[nd.indices]
        out.append((p.min(0), p.max(0)))
    return sorted(out, key=lambda b: -np.prod(b[1] - b[0]))


# ----------------------------------------------------------------------------- decomposition
@pytest.mark.parametrize("sampler", [solid_box, surface_box])
def test_L_of_two_boxes_splits_into_them(sampler):
    """An L made of a 0.20 x 0.05 x 0.04 bar and a 0.05 x 0.10 x 0.04 bar: the true MVBB
    (Huebner's FindBoundingBox) splits it exactly into the two bars and stops there."""
    rng = np.random.default_rng(1)
    a = sampler(rng, [0, 0, 0], [0.20, 0.05, 0.04], 1200)
    b = sampler(rng, [0, 0.05, 0], [0.05, 0.15, 0.04], 600)
    tree = decompose(np.vstack([a, b]), t=0.9, method="minimum", min_points=20)
    assert len(tree.leaves()) == 2
    (lo1, hi1), (lo2, hi2) = leaf_aabbs(tree)
    cell = 0.15 / tree.n_grid  # split lines lie on the grid
    np.testing.assert_allclose(lo1, [0, 0, 0], atol=1e-3)
    np.testing.assert_allclose(hi1, [0.20, 0.05, 0.04], atol=cell + 1e-3)
    np.testing.assert_allclose(lo2, [0, 0.05, 0], atol=cell + 1e-3)
    np.testing.assert_allclose(hi2, [0.05, 0.15, 0.04], atol=1e-3)
    assert tree.root.ratio == pytest.approx(0.5, abs=0.05)


def test_T_of_two_boxes_splits_with_pca_axes():
    """With the paper's PCA axes a T (whose principal axes are the bars' axes) splits into its
    two bars; the L is where PCA and the true minimum box differ (next test)."""
    rng = np.random.default_rng(2)
    a = solid_box(rng, [0, 0, 0], [0.30, 0.05, 0.04], 4000)
    b = solid_box(rng, [0.125, 0.05, 0], [0.175, 0.15, 0.04], 1500)
    tree = decompose(np.vstack([a, b]), t=0.9, method="pca", min_points=20)
    assert len(tree.leaves()) == 2
    (lo1, hi1), (lo2, hi2) = leaf_aabbs(tree)
    tol = 0.15 / tree.n_grid + 2e-3
    np.testing.assert_allclose(hi1 - lo1, [0.30, 0.05, 0.04], atol=tol)
    np.testing.assert_allclose(hi2 - lo2, [0.05, 0.10, 0.04], atol=tol)


def test_pca_box_is_larger_than_minimum_box_on_an_L():
    rng = np.random.default_rng(3)
    p = np.vstack([solid_box(rng, [0, 0, 0], [0.2, 0.05, 0.04], 2000),
                   solid_box(rng, [0, 0.05, 0], [0.05, 0.15, 0.04], 1000)])
    cmp = mvbb.pca_vs_minimum(p)
    assert cmp["min_volume"] == pytest.approx(0.2 * 0.15 * 0.04, rel=0.02)
    assert cmp["ratio"] > 1.1  # PCA tilts the box towards the L's diagonal


@pytest.mark.parametrize("sampler", [solid_box, surface_box])
@pytest.mark.parametrize("method", ["pca", "minimum"])
def test_single_box_never_splits(sampler, method):
    rng = np.random.default_rng(4)
    p = sampler(rng, [0, 0, 0], [0.2, 0.1, 0.05], 4000) @ random_rotation(rng).T
    tree = decompose(p, t=0.9, method=method)
    assert len(tree.leaves()) == 1
    assert tree.root.ratio is not None and tree.root.ratio >= 0.9
    # PCA axes carry sampling noise (a few degrees): 5 %; trimesh's box is near-exact: 2 %
    np.testing.assert_allclose(sorted(tree.root.box.extents), [0.05, 0.1, 0.2],
                               rtol=0.05 if method == "pca" else 0.02)


def test_decomposition_is_invariant_to_rigid_transforms():
    rng = np.random.default_rng(5)
    p = np.vstack([surface_box(rng, [0, 0, 0], [0.30, 0.05, 0.04], 3000),
                   surface_box(rng, [0.125, 0.05, 0], [0.175, 0.15, 0.04], 1500),
                   surface_box(rng, [0.0, -0.03, 0], [0.04, 0.0, 0.03], 600)])
    ref = decompose(p, t=0.95, min_points=20)
    assert len(ref.leaves()) >= 2
    for _ in range(3):
        T = np.eye(4)
        T[:3, :3] = random_rotation(rng)
        T[:3, 3] = rng.uniform(-1, 1, 3)
        q = p @ T[:3, :3].T + T[:3, 3]
        tr = decompose(q, t=0.95, min_points=20)
        assert sorted(map(lambda nd: tuple(sorted(nd.indices)), tr.leaves())) == \
            sorted(map(lambda nd: tuple(sorted(nd.indices)), ref.leaves()))
        for a in ref.leaves():
            b = next(nd for nd in tr.leaves() if np.array_equal(np.sort(nd.indices), np.sort(a.indices)))
            moved = a.box.transformed(T)
            np.testing.assert_allclose(b.box.center, moved.center, atol=1e-9)
            np.testing.assert_allclose(np.sort(b.box.extents), np.sort(moved.extents), atol=1e-9)


clouds = st.builds(
    lambda seed, n, k: np.vstack([
        np.random.default_rng(seed + i).uniform(-1, 1, 3) * 0.2
        + np.random.default_rng(seed + i).uniform(0.01, 0.2, 3)
        * np.random.default_rng(seed + 100 + i).normal(size=(n, 3))
        for i in range(k)]),
    st.integers(0, 10_000), st.integers(4, 300), st.integers(1, 4))


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(clouds, st.floats(0.05, 1.0), st.sampled_from(["pca", "minimum"]), st.integers(2, 40))
def test_property_random_clouds(points, t, method, n_grid):
    tree = decompose(points, t=t, method=method, n_grid=n_grid)
    leaves = tree.leaves()
    # every point belongs to exactly one leaf
    assert np.array_equal(np.sort(np.concatenate([nd.indices for nd in leaves])), np.arange(len(points)))
    for nd in tree.nodes():
        assert nd.box.contains(points[nd.indices], tol=1e-9).all()
        if nd.children:
            vol = sum(c.box.volume for c in nd.children)
            assert vol < t * nd.box.volume + 1e-15
            assert vol < nd.box.volume
            assert len(nd.children[0].indices) + len(nd.children[1].indices) == len(nd.indices)


@pytest.mark.parametrize("bad, msg", [
    (np.zeros((3, 3)) + np.arange(3)[:, None], "need at least 4 points to fit a box, got 3"),
    (np.c_[np.linspace(0, 1, 10), 2 * np.linspace(0, 1, 10), np.zeros(10)],
     "degenerate point cloud: the points are collinear"),
    (np.c_[np.random.default_rng(0).uniform(size=(10, 2)), np.zeros(10)],
     "degenerate point cloud: the points are coplanar"),
    (np.ones((10, 3)), "degenerate point cloud: the points are coincident"),
    (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, np.nan]]),
     "points contain NaN or infinite coordinates"),
    (np.zeros((5, 2)), "points must be an (N, 3) array, got shape (5, 2)"),
])
def test_bad_clouds_raise_clear_errors(bad, msg):
    with pytest.raises(ValueError) as e:
        decompose(bad, t=0.5)
    assert str(e.value) == msg


@pytest.mark.parametrize("t", [0.0, -0.1, 1.5, float("nan"), "x"])
def test_t_outside_unit_interval(t):
    p = np.random.default_rng(0).uniform(size=(20, 3))
    with pytest.raises(ValueError) as e:
        decompose(p, t=t)
    assert str(e.value) == f"t must be in (0, 1], got {t!r}"


def test_t_one_is_allowed_and_smaller_t_gives_fewer_boxes():
    rng = np.random.default_rng(6)
    p = np.vstack([surface_box(rng, [0, 0, 0], [0.30, 0.05, 0.04], 3000),
                   surface_box(rng, [0.125, 0.05, 0], [0.175, 0.15, 0.04], 1500)])
    n = [len(decompose(p, t=t, min_points=30).leaves()) for t in (0.3, 0.8, 1.0)]
    assert n[0] <= n[1] <= n[2] and n[0] == 1 and n[1] >= 2


# ----------------------------------------------------------------------------- hand poses
from pacman_lab.box_grasping import poses as hp  # noqa: E402
from pacman_lab.box_grasping.collision import HandBoxes, brute_force_collides  # noqa: E402
from pacman_lab.box_grasping.mvbb import OrientedBox  # noqa: E402


def test_six_box_check_matches_brute_force_reference():
    rng = np.random.default_rng(7)
    hand = HandBoxes.softhand()
    assert hand.names == ("palm", "thumb", "index", "middle", "ring", "little")
    total_hits = 0
    for _ in range(5):
        T = np.eye(4)
        T[:3, :3] = random_rotation(rng)
        T[:3, 3] = rng.uniform(-0.1, 0.1, 3)
        pts = T[:3, 3] + rng.uniform(-0.2, 0.2, (1500, 3))
        fast = hand.colliding_points(pts, T)
        ref = brute_force_collides(pts, hand.in_frame(T))
        assert np.array_equal(fast, ref)
        # the batched check agrees pose by pose (one pose per point subset)
        Ts = np.stack([T, np.linalg.inv(T), np.eye(4)])
        assert list(hand.collides_many(pts, Ts)) == [hand.collides(pts, X) for X in Ts]
        total_hits += int(fast.sum())
    assert total_hits > 50  # the comparison saw both inside and outside points


def test_hand_boxes_match_the_softhand_model():
    """The 6 boxes use the same palm box as the SoftHand URDF, and the fingers are where the
    URDF puts them: the middle finger's box starts at its abduction joint and runs along +z."""
    from pacman_lab.robots import softhand as sh

    hand = HandBoxes.softhand()
    palm = hand.boxes[0]
    np.testing.assert_allclose(palm.extents, sh._PALM_BOX)
    np.testing.assert_allclose(palm.center, sh._PALM_BOX_CENTRE)
    mid = hand.boxes[hand.names.index("middle")]
    np.testing.assert_allclose(mid.axes[:, 0], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(mid.center - mid.axes[:, 0] * mid.extents[0] / 2, [-0.0033, 0, 0.1007], atol=1e-12)
    thumb = hand.boxes[hand.names.index("thumb")]
    np.testing.assert_allclose(thumb.axes[:, 0], [0, 0.927, 0.375], atol=2e-3)
    # H's origin sits on the palm surface, z_H is the outward palm normal
    np.testing.assert_allclose(hp.H_IN_PALM[:3, 3], sh.GRASP_FRAME_IN_PALM[:3, 3])
    np.testing.assert_allclose(hp.H_IN_PALM[:3, 2], sh.GRASP_FRAME_IN_PALM[:3, 2])


def _box(extents, R=np.eye(3), c=(0, 0, 0)):
    return OrientedBox(np.array(c, float), np.asarray(R, float), np.array(extents, float))


def test_alignment_rules_flat_box_from_above():
    """A lying box (long side along x_O): x_H along the long side, z_H along the box axis
    closest to -z_O (the hand comes from above), the palm 5 mm above the top face."""
    box = _box([0.12, 0.04, 0.02], c=(0.1, 0, 0.05))
    al = hp.align_hand(box, object_centroid=np.zeros(3))
    R = al.T_OH[:3, :3]
    assert not al.tie and al.x_axis == 0 and al.z_axis == 2
    np.testing.assert_allclose(np.abs(R[:, 0]), [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(R[:, 2], [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0)
    np.testing.assert_allclose(al.T_OH[:3, 3], [0.1, 0, 0.05 + 0.01 + 0.005])


def test_alignment_tie_rule_vertical_box():
    """A standing box (longest side vertical, e.g. a cup's handle): rules 1 and 2 pick the same
    axis, so z_H is the box axis closest to the box-to-object-centroid direction, pointing to it."""
    box = _box([0.02, 0.03, 0.10], c=(0.08, 0, 0.05))
    al = hp.align_hand(box, object_centroid=np.array([0.0, 0.0, 0.05]))
    R = al.T_OH[:3, :3]
    assert al.tie and al.x_axis == 2 and al.z_axis == 0
    np.testing.assert_allclose(np.abs(R[:, 0]), [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(R[:, 2], [-1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(al.T_OH[:3, 3], [0.08 + 0.01 + 0.005, 0, 0.05])


def test_alignment_is_equivariant_under_rotation_about_z():
    rng = np.random.default_rng(8)
    box = _box([0.12, 0.05, 0.03], R=random_rotation(rng), c=(0.05, 0.02, 0.06))
    cen = np.array([0.0, 0.0, 0.04])
    a = hp.align_hand(box, cen)
    th = 0.7
    Rz = np.array([[np.cos(th), -np.sin(th), 0], [np.sin(th), np.cos(th), 0], [0, 0, 1]])
    b = hp.align_hand(OrientedBox(Rz @ box.center, Rz @ box.axes, box.extents), Rz @ cen)
    np.testing.assert_allclose(b.T_OH[:3, 3], Rz @ a.T_OH[:3, 3], atol=1e-12)
    np.testing.assert_allclose(b.T_OH[:3, 2], Rz @ a.T_OH[:3, 2], atol=1e-12)
    np.testing.assert_allclose(np.abs(b.T_OH[:3, 0]), np.abs(Rz @ a.T_OH[:3, 0]), atol=1e-12)


def test_variation_moves_along_and_about_the_long_axis():
    box = _box([0.12, 0.04, 0.02], c=(0.1, 0, 0.05))
    al = hp.align_hand(box, np.zeros(3))
    T = hp.vary(al.T_OH, box, 0.03, np.pi / 2)
    a = al.T_OH[:3, 0]
    np.testing.assert_allclose(T[:3, 0], a, atol=1e-12)  # the long axis is kept
    d0 = al.T_OH[:3, 3] - box.center
    d1 = T[:3, 3] - box.center - 0.03 * a
    assert np.linalg.norm(d1) == pytest.approx(np.linalg.norm(d0))
    assert abs(d0 @ d1) < 1e-12  # quarter turn about the long axis
    # the palm still faces the box centre
    v = box.center - T[:3, 3] + 0.03 * a
    np.testing.assert_allclose(v / np.linalg.norm(v), T[:3, 2], atol=1e-12)


def test_candidates_are_collision_free_and_within_ranges():
    """A mug-like cloud: 40 poses per box, all collision-free (6-box check), inside the scanned
    (x_t, alpha_t) ranges, and the selection is outermost-first."""
    rng = np.random.default_rng(9)
    th = rng.uniform(0, 2 * np.pi, 4000)
    z = rng.uniform(0, 0.09, 4000)
    body = np.c_[0.04 * np.cos(th), 0.04 * np.sin(th), z]
    handle = surface_box(rng, [0.045, -0.006, 0.02], [0.075, 0.006, 0.08], 800)
    pts = np.vstack([body, handle])
    tree = decompose(pts, t=0.8, method="minimum", min_points=40)
    order = hp.order_boxes(tree, "outermost")
    leaves = tree.leaves()
    cen = pts.mean(0)
    dists = [np.linalg.norm(leaves[i].box.center - cen) for i in order]
    assert dists == sorted(dists, reverse=True)
    vols = [leaves[i].box.volume for i in hp.order_boxes(tree, "largest")]
    assert vols == sorted(vols, reverse=True)
    cands = hp.generate_candidates(pts, tree, np.random.default_rng(0), n_boxes=2, n_candidates=20)
    hand = HandBoxes.softhand()
    assert 1 <= len(cands) <= 2
    assert sum(len(c.palm_poses) for c in cands) == 20  # the quota moves to the boxes that work
    for c in cands:
        assert len(c.palm_poses) == len(c.x_t) == len(c.alpha_t) > 0
        assert np.all((c.x_t >= c.x_range[0]) & (c.x_t <= c.x_range[1]))
        assert np.all((c.alpha_t >= c.alpha_range[0]) & (c.alpha_t <= c.alpha_range[1]))
        for T in c.palm_poses:
            assert not hand.collides(pts, T)
            np.testing.assert_allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-12)


# ----------------------------------------------------------------------------- chapter
def test_chapter_mini_run_on_the_procedural_colander():
    """The whole chapter on one object (procedural: no convex decomposition to wait for) with one
    trial per stage: every candidate collision-free and simulated, the numbers recomputed from
    the records, tables/figures/discussion produced, the results JSON-serialisable."""
    import json
    from dataclasses import replace

    from pacman_lab.box_grasping import Params, run
    from pacman_lab.core.report import to_jsonable

    p = replace(Params.fast(), objects=("colander",), partial_objects=("colander",), fig2_objects=("colander",),
                fig2_t=(0.9,), n_points=1500, n_candidates=1, n_boxes=1, a1_points=1, a1_rot=1,
                partial_candidates=1, crosscheck_rejected=1, workers=1)
    r = run(p, out=None, progress=False)
    checks = r.checks("fast")
    assert all(checks.values()), checks
    sh = r.shares()["colander"]
    assert sh["mvbb"]["trials"] == 1 and sh["a1"]["trials"] == 1 and sh["mvbb_partial"]["trials"] == 1
    assert sh["mvbb"]["share"] == 100.0 * sh["mvbb"]["stable"]
    cc = r.crosscheck()
    assert cc["colliding_by_6box"] == 1 and cc["free_by_6box"] == 1
    assert "Table I: stable-grasp share (ours beside the paper's)" in r.tables()
    assert "5.25" in r.tables()["Table I: stable-grasp share (ours beside the paper's)"]
    assert {"fig2_decompositions", "table1_bars"} <= set(r.figures())
    assert "holds on" in r.discussion()
    json.dumps(to_jsonable(r.to_dict()), allow_nan=False)
    assert "claim: A.2 Table I: MVBB beats the A.1 method on every object" in r.checks("paper")


def test_literal_absolute_area_criterion_misses_the_L_split():
    """Why we compare a1 + a2 relative to each face: with the literal absolute sum the smallest
    face (a filled rectangle, every split ties) wins and the L is not cut at its corner."""
    rng = np.random.default_rng(1)
    p = np.vstack([solid_box(rng, [0, 0, 0], [0.20, 0.05, 0.04], 1200),
                   solid_box(rng, [0, 0.05, 0], [0.05, 0.15, 0.04], 600)])
    box = find_bounding_box(p, "minimum")
    rel = mvbb.find_best_split(p, box, criterion="relative")
    ab = mvbb.find_best_split(p, box, criterion="absolute")
    assert rel.face == int(np.argmin(box.extents))  # relative: the L's own face (normal = thin side)
    assert ab.face == int(np.argmax(box.extents))  # absolute: the smallest face (normal = long side)

    def ratio(sp):
        left = box.to_local(p)[:, sp.axis] < sp.offset
        return sum(find_bounding_box(q, "minimum").volume for q in (p[left], p[~left])) / box.volume

    assert ratio(rel) == pytest.approx(0.5, abs=0.05)
    assert ratio(ab) > 0.8
    with pytest.raises(ValueError, match="criterion must be 'relative' or 'absolute'"):
        mvbb.find_best_split(p, box, criterion="area")


def test_fast_params_only_shrink_counts():
    from dataclasses import fields

    from pacman_lab.box_grasping import Params

    fast, paper = Params.fast(), Params.paper()
    differ = {f.name for f in fields(Params) if getattr(fast, f.name) != getattr(paper, f.name)}
    assert differ <= {"n_points", "n_candidates", "n_boxes", "a1_points", "a1_rot", "partial_objects",
                      "partial_candidates", "crosscheck_rejected"}
    assert paper.n_candidates == 200 and paper.n_boxes == 5 and paper.hand_offset == 0.005
    assert paper.physics == fast.physics


def test_mount_box_encloses_the_mount_collision_shapes():
    """The 7th box (``mount=True``) contains every corner of the mount link's URDF collision
    boxes, placed by Pinocchio FK with the palm frame as reference; without it the mount is
    outside the 6 boxes (the interpenetration measured on the paper-scale run)."""
    from pacman_lab.softhand_grasping.trial import HAND, _pin_hand, hand_boxes

    model, boxes = _pin_hand()
    world = hand_boxes(np.eye(4), np.zeros(len(HAND.joint_names)))
    mount = [W for (link, _T, _h), W in zip(boxes, world) if link.endswith("mount_link")]
    palm = [W for (link, _T, _h), W in zip(boxes, world) if link.endswith("palm_link")]
    assert len(mount) == 2 and len(palm) == 1
    # the palm box's frame is the check's palm frame (its centre offset undone)
    T_palm = palm[0][0].copy()
    T_palm[:3, 3] -= T_palm[:3, :3] @ np.array(HandBoxes.softhand().boxes[0].center)
    corners = np.array([(W @ np.r_[s * h, 1.0])[:3] for W, h in mount
                        for s in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3)])
    shrink = corners + 1e-4 * (T_palm[:3, 3] - corners) / np.linalg.norm(T_palm[:3, 3] - corners, axis=1)[:, None]
    with_mount = HandBoxes.softhand(mount=True)
    assert with_mount.names[-1] == "mount"
    assert with_mount.colliding_points(shrink, T_palm).all()
    assert not HandBoxes.softhand().colliding_points(shrink, T_palm).all()
