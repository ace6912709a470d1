"""The convex-decomposition cache serves only the geometry it was computed for.

The same scan loaded at two scales is two geometries: two keys, never one entry; and an entry that
does not fit the mesh it is looked up for (here: the cup's millimetre-scale parts filed under the
key of the cup at twice the size) is passed over with a warning and recomputed.
"""
from __future__ import annotations

import shutil
import warnings

import numpy as np
import pytest

from pacman_lab.objects import database as db
from pacman_lab.objects import decomposition as dc
from pacman_lab.objects.catalog import OBJECTS, load_scan_file

# coacd settings that run in well under a second on the cup (one or two hulls): the test is about
# which entry is served, not about the parts' quality
CHEAP = dc.CoacdParams(threshold=1.0, preprocess_resolution=20, resolution=300, mcts_iterations=20,
                       mcts_nodes=5, max_convex_hull=2)


@pytest.fixture
def cup_path():
    entry = db.MANIFEST[OBJECTS["cup"].scan]
    found = db.find_scan(entry)
    if found is None:
        pytest.skip("the PaCMan cup scan is not reachable on this machine")
    return found[0]


@pytest.fixture
def user_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("PACMAN_LAB_CACHE", str(tmp_path / "cache"))
    return tmp_path / "cache" / "decomp"


def _bbox(parts):
    v = np.vstack([p for p, _ in parts])
    return v.min(axis=0), v.max(axis=0)


def test_scan_key_covers_the_load_scale(cup_path):
    a = load_scan_file(cup_path, "cup", scale=1e-3)
    b = load_scan_file(cup_path, "cup", scale=2e-3)
    assert a.sha256 == b.sha256  # the same file ...
    assert a.decomposition_key != b.decomposition_key  # ... is two geometries
    assert a.decomposition_key == dc.scan_key(a.sha256, 1e-3)


def test_committed_cup_entry_is_served_at_its_scale(cup_path):
    cup = load_scan_file(cup_path, "cup", scale=1e-3)
    info = cup.decomposition_info()
    assert info["cached"] is True and info["n_parts"] == 32
    m = cup._scan_mesh_m
    parts, _ = dc.decompose(m.vertices, m.faces, key=cup.decomposition_key)
    lo, hi = _bbox(parts)
    assert np.allclose(lo, m.vertices.min(axis=0), atol=3e-3)
    assert np.allclose(hi, m.vertices.max(axis=0), atol=3e-3)


def test_two_scales_get_parts_of_their_own_size(cup_path, user_cache):
    small = load_scan_file(cup_path, "cup", scale=1e-3)
    large = load_scan_file(cup_path, "cup", scale=2e-3)
    ps = small.collision_parts(CHEAP)
    pl = large.collision_parts(CHEAP)
    ext_s = np.ptp(np.vstack([p.vertices for p in ps]), axis=0)
    ext_l = np.ptp(np.vstack([p.vertices for p in pl]), axis=0)
    assert np.allclose(ext_l / ext_s, 2.0, rtol=0.05)
    assert len(list(user_cache.glob("*.npz"))) == 2  # one entry per geometry


def test_entry_that_does_not_fit_is_recomputed_with_a_warning(cup_path, user_cache):
    small = load_scan_file(cup_path, "cup", scale=1e-3)
    large = load_scan_file(cup_path, "cup", scale=2e-3)
    m_small, m_large = small._scan_mesh_m, large._scan_mesh_m
    _, meta = dc.decompose(m_small.vertices, m_small.faces, CHEAP, key=small.decomposition_key)
    # file the small cup's parts under the large cup's name: what the old file-hash key served
    wrong = user_cache / f"{large.decomposition_key[:24]}-{CHEAP.key()}.npz"
    shutil.copy(user_cache / meta["cache"], wrong)
    with pytest.warns(dc.DecompositionCacheWarning) as rec:
        parts, meta = dc.decompose(m_large.vertices, m_large.faces, CHEAP, key=large.decomposition_key)
    msg = str(rec[0].message)
    assert msg.startswith(f"cached decomposition {wrong} does not fit the mesh it was looked up for")
    assert msg.endswith("; recomputing it")
    assert meta["cached"] is False and meta["recomputed_over"] == [str(wrong)]
    lo, hi = _bbox(parts)
    assert np.allclose(hi - lo, m_large.extents, rtol=0.05)  # cheap hulls: a few mm larger
    # the recomputed entry replaced the wrong one: the next lookup is a silent hit
    with warnings.catch_warnings():
        warnings.simplefilter("error", dc.DecompositionCacheWarning)
        _, meta = dc.decompose(m_large.vertices, m_large.faces, CHEAP, key=large.decomposition_key)
    assert meta["cached"] is True


def test_bbox_mismatch_tolerance():
    box = np.array([[0, 0, 0], [0.1, 0.1, 0.1]], float)
    parts = [(box + 0.002, None)]
    assert dc.bbox_mismatch(parts, box) is None  # within 3 mm
    assert dc.bbox_mismatch([(box * 1.5, None)], box) == pytest.approx(0.05)
