"""Bad input never runs silently: a catalogue of wrong arguments and broken files for the object
loaders, the batch runner and the command line, each with the exact error or warning it gets.

Meshes are small procedural ones written to tmp files; the PaCMan scans are used only where the
case is about them (skipped, with the reason, when the database is not on this machine).
"""
from __future__ import annotations

import json
import math
import types
import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh

from pacman_lab import cli
from pacman_lab.core import chapters, paths
from pacman_lab.objects import catalog
from pacman_lab.objects import database as db
from pacman_lab.objects import mass as mass_mod
from pacman_lab.objects.catalog import BaseFrameWarning, load_object, load_scan_file, procedural_object
from pacman_lab.objects.database import ObjectDataError
from pacman_lab.objects.frames import find_object_frame
from pacman_lab.objects.procedural import build
from pacman_lab.sim.batch import TrialCacheWarning, load_records, run_batch

SHARED_DB = paths.shared_dir() / "pacman-object-database"


def _scan(stem: str) -> Path:
    found = db.find_scan(db.MANIFEST[stem], download=False)
    if found is None:
        pytest.skip(f"PaCMan scan {db.MANIFEST[stem].path} not found ($PACMAN_OBJECT_DB, {SHARED_DB}, user cache)")
    return found[0]


def _cup_mm() -> trimesh.Trimesh:
    m = trimesh.util.concatenate(build("cup"))
    m.apply_scale(1000.0)  # a scan in millimetres, as the database's
    return m


@pytest.fixture
def cup_stl(tmp_path) -> Path:
    p = tmp_path / "cup.stl"
    _cup_mm().export(p)
    return p


@pytest.fixture
def box_stl(tmp_path) -> Path:
    """A 100 x 80 x 60 mm box (largest extent exactly 100 file units)."""
    p = tmp_path / "box.stl"
    trimesh.creation.box((100.0, 80.0, 60.0)).export(p)
    return p


def _no_heavy_steps(monkeypatch):
    """Fail loudly if the frame search or the voxel fill runs."""
    def boom(*a, **k):
        raise AssertionError("a heavy step ran before the input was checked")
    monkeypatch.setattr(catalog, "find_object_frame", boom)
    monkeypatch.setattr(catalog, "voxel_volume", boom)


# --- scale ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("scale, shown", [(0, "0"), (0.0, "0.0"), (float("nan"), "nan"), (-1e-3, "-0.001"),
                                          (float("inf"), "inf"), ("mm", "'mm'"), (None, "None"), (True, "True")])
def test_bad_scale_is_refused_naming_file_and_scale(cup_stl, monkeypatch, scale, shown):
    _no_heavy_steps(monkeypatch)
    with pytest.raises(ValueError) as e:
        load_scan_file(cup_stl, scale=scale)
    assert str(e.value) == (f"scale for {cup_stl} must be a positive finite number (file units to metres, "
                            f"1e-3 for millimetres), got {shown}")


def test_millimetre_file_at_scale_1_is_refused_before_the_voxel_fill(box_stl, monkeypatch):
    _no_heavy_steps(monkeypatch)
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(box_stl, scale=1)
    assert str(e.value) == (
        f"{box_stl} would be 100 m across at scale=1 (largest extent 100 in file units); a kitchen object is "
        "0.01 to 1 m: pass scale=1e-3 if the file is in millimetres (0.1 m) or scale=1e-2 if the file is in "
        "centimetres (1 m), or size_range=(lo, hi) to load it anyway")


def test_metre_file_at_the_default_millimetre_scale_is_too_small(tmp_path, monkeypatch):
    p = tmp_path / "box_m.stl"
    trimesh.creation.box((0.3, 0.2, 0.1)).export(p)
    _no_heavy_steps(monkeypatch)
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == (
        f"{p} would be 0.0003 m across at scale=0.001 (largest extent 0.3 in file units); a kitchen object is "
        "0.01 to 1 m: pass scale=1 if the file is in metres (0.3 m), or size_range=(lo, hi) to load it anyway")


def test_size_no_unit_explains(tmp_path, monkeypatch):
    p = tmp_path / "huge.stl"
    trimesh.creation.box((1e7, 1e7, 1e7)).export(p)
    _no_heavy_steps(monkeypatch)
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == (f"{p} would be 1e+04 m across at scale=0.001 (largest extent 1e+07 in file units); a "
                            "kitchen object is 0.01 to 1 m: no usual unit (m, cm, mm, in) gives a plausible size, "
                            "or size_range=(lo, hi) to load it anyway")


def test_size_range_lets_a_small_object_through(tmp_path):
    p = tmp_path / "bead.stl"
    trimesh.creation.icosphere(subdivisions=2, radius=2.5).export(p)  # 5 mm
    with pytest.raises(ObjectDataError, match=r"would be 0\.005 m across at scale=0\.001"):
        load_scan_file(p)
    o = load_scan_file(p, size_range=(0.001, 1.0), mass=0.001)
    assert abs(o.extents.max() - 0.005) < 1e-4 and o.mass_source == "given"


@pytest.mark.parametrize("size_range", [(1.0, 0.01), (0, 1), (0.01, float("inf")), (0.01,), "big"])
def test_bad_size_range_is_refused(cup_stl, monkeypatch, size_range):
    _no_heavy_steps(monkeypatch)
    with pytest.raises(ValueError) as e:
        load_scan_file(cup_stl, size_range=size_range)
    assert str(e.value) == (f"size_range for {cup_stl} must be (lo, hi) in metres with 0 < lo < hi, "
                            f"got {size_range!r}")


def test_voxel_fill_refuses_a_grid_it_cannot_allocate():
    plate = trimesh.creation.box((200.0, 200.0, 30.0))  # a millimetre plate read as metres
    with pytest.raises(ValueError) as e:
        mass_mod.voxel_volume(plate, pitch=0.002)
    assert str(e.value) == ("voxel_volume: a 200 x 200 x 30 m mesh at pitch 0.002 m needs 1.5e+14 voxels "
                            "(limit 2e+08); is the mesh in metres?")
    with pytest.raises(ValueError, match=r"^voxel_volume: pitch must be a positive length in m, got 0$"):
        mass_mod.voxel_volume(plate, pitch=0)


# --- formats ------------------------------------------------------------------------------------------
def test_ply_and_obj_load_through_trimesh(tmp_path, cup_stl):
    ref = load_scan_file(cup_stl)
    for suffix in ("ply", "obj"):
        p = tmp_path / f"cup.{suffix}"
        _cup_mm().export(p)
        o = load_scan_file(p)
        assert np.allclose(o.extents, ref.extents, atol=1e-6) and math.isclose(o.mass, ref.mass, rel_tol=1e-6)


def test_ply_named_stl_is_reported_as_ply(tmp_path):
    p = tmp_path / "mug.stl"
    _cup_mm().export(p, file_type="ply")
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == f"corrupt STL {p}: the file is a PLY file (rename it to mug.ply)"


def test_obj_named_ply_is_reported_as_obj(tmp_path):
    p = tmp_path / "mug.ply"
    _cup_mm().export(p, file_type="obj")
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == f"corrupt PLY {p}: the file is a OBJ file (rename it to mug.obj)"


def test_truncated_ply_names_its_format(tmp_path):
    p = tmp_path / "cut.ply"
    p.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n")
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == f"corrupt PLY {p}: IndexError: list index out of range"


def test_garbage_obj(tmp_path):
    p = tmp_path / "junk.obj"
    p.write_text("this is not a mesh\n")
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == f"corrupt OBJ {p}: no triangles read; a point cloud or not a mesh file"


def test_obj_face_index_out_of_range(tmp_path):
    p = tmp_path / "bad_index.obj"
    p.write_text("v 0 0 0\nv 10 0 0\nv 0 10 0\nf 1 2 3\nf 1 2 9\n")
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == f"corrupt OBJ {p}: IndexError: index 8 is out of bounds for axis 0 with size 3"


def test_ply_point_cloud_has_no_triangles(tmp_path):
    p = tmp_path / "cloud.ply"
    trimesh.PointCloud(np.random.default_rng(0).random((50, 3)) * 100).export(p)
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == f"corrupt PLY {p}: no triangles read; a point cloud or not a mesh file"


def test_point_cloud_file_is_not_a_mesh(tmp_path):
    p = tmp_path / "funnel_big.pcd"
    p.write_text("# .PCD v0.7\n")
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == (f"unsupported mesh format '.pcd' for {p}: use STL, OBJ, PLY; a point cloud has no "
                            "surface: load the mesh beside it")
    q = tmp_path / "README"
    q.write_text("hello")
    with pytest.raises(ObjectDataError) as e:
        db.read_mesh(q)
    assert str(e.value) == f"unsupported mesh format '(no suffix)' for {q}: use STL, OBJ, PLY"


def test_obj_with_nan_and_flat_obj(tmp_path):
    p = tmp_path / "nan.obj"
    p.write_text("v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 nan\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n")
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(p)
    assert str(e.value) == f"mesh {p} has 1 vertices with NaN or infinite coordinates"
    q = tmp_path / "flat.obj"
    q.write_text("v 0 0 0\nv 10 0 0\nv 0 10 0\nv 10 10 0\nf 1 2 3\nf 2 4 3\n")
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(q)
    assert str(e.value) == f"mesh {q} has zero volume: its vertices span only 2 dimensions"


# --- other arguments of the loaders -------------------------------------------------------------------
@pytest.mark.parametrize("mass, shown", [(0, "0"), (-0.3, "-0.3"), (float("nan"), "nan"), ("heavy", "'heavy'")])
def test_bad_mass_is_refused(cup_stl, mass, shown):
    with pytest.raises(ValueError) as e:
        load_scan_file(cup_stl, "mug", mass=mass)
    assert str(e.value) == f"mass of mug ({cup_stl}) must be a positive number in kg, got {shown}"


def test_bad_down_hint_is_refused(cup_stl):
    with pytest.raises(ValueError) as e:
        load_scan_file(cup_stl, down_hint=(0, 0, 0))
    assert str(e.value) == f"down_hint must be a finite non-zero 3-vector, got (0, 0, 0) (loading {cup_stl})"
    with pytest.raises(ValueError) as e:
        load_scan_file(cup_stl, down_hint=(0, -1))
    assert str(e.value) == f"down_hint must be a 3-vector, got (0, -1) (loading {cup_stl})"


def test_frame_finder_refuses_too_few_or_nan_vertices():
    with pytest.raises(ValueError) as e:
        find_object_frame(np.eye(3))
    assert str(e.value) == "find_object_frame: need an (N, 3) array of N >= 4 vertices, got shape (3, 3)"
    v = np.r_[np.eye(3), [[np.nan, 0, 0], [1, 1, 1]]]
    with pytest.raises(ValueError) as e:
        find_object_frame(v)
    assert str(e.value) == "find_object_frame: 1 vertices are NaN or infinite"


def test_procedural_object_bad_builder_and_mass():
    with pytest.raises(ValueError) as e:
        procedural_object("teapot")
    assert str(e.value) == "unknown procedural object 'teapot'; known: cylinder, cup, pot, colander, plate, kettle"
    with pytest.raises(ValueError) as e:
        build("teapot")
    assert str(e.value) == "unknown procedural object 'teapot'; known: cylinder, cup, pot, colander, plate, kettle"
    # a mass of 0 used to become 0.3 kg without a word
    with pytest.raises(ValueError) as e:
        procedural_object("cup", mass=0)
    assert str(e.value) == "mass of procedural cup must be a positive number in kg, got 0"
    assert procedural_object("cylinder").mass == 0.40


def test_mass_properties_refuse_bad_mass():
    s = trimesh.creation.icosphere(subdivisions=1, radius=0.05)
    with pytest.raises(ValueError, match=r"^mass of the shell must be a positive number in kg, got -1\.0$"):
        mass_mod.shell_mass_properties(s.vertices, s.faces, -1.0)
    with pytest.raises(ValueError, match=r"^mass of the solid must be a positive number in kg, got nan$"):
        mass_mod.solid_mass_properties([s], float("nan"))
    with pytest.raises(ValueError, match=r"^solid_mass_properties: no parts$"):
        mass_mod.solid_mass_properties([], 1.0)


# --- the base finder's confidence ---------------------------------------------------------------------
def test_good_base_has_a_confident_frame_and_no_warning(cup_stl):
    with warnings.catch_warnings():
        warnings.simplefilter("error", BaseFrameWarning)
        o = load_scan_file(cup_stl, down_hint=(0, 0, -1))
    f = o.frame
    assert f is not None and f.problem() is None
    assert f.base_tilt_deg < 1 and 0.8 < f.support_ratio <= 1.0
    assert np.allclose(f.T, o.scan_to_object)


def _barely_based_mug(tmp_path) -> Path:
    """A mug scanned from above and one side: a slanted cut 50 deg off horizontal, no base."""
    cup = _cup_mm()
    n = np.array([np.sin(np.radians(50)), 0, np.cos(np.radians(50))])
    keep = (cup.vertices - [0, 0, 60.0]) @ n > 0
    m = cup.submesh([np.flatnonzero(keep[cup.faces].all(axis=1))], append=True)
    p = tmp_path / "mug_top.stl"
    m.export(p)
    return p


def test_mug_laid_on_a_cut_warns_with_the_tilt(tmp_path):
    p = _barely_based_mug(tmp_path)
    with pytest.warns(BaseFrameWarning) as rec:
        o = load_scan_file(p, down_hint=(0, 0, -1))
    f = o.frame
    assert 50 < f.base_tilt_deg < 55 and f.support_ratio > 0.1  # the cut is flat: only the tilt tells
    assert [str(w.message) for w in rec] == [
        f"object 'mug_top' (scan:mug_top.stl): the base found may be wrong: base normal {f.base_tilt_deg:.0f} deg "
        f"from the down hint (> 45 deg) (support ratio {f.support_ratio:.2f}, tilt {f.base_tilt_deg:.0f} deg; see "
        "KitchenObject.frame or give another down_hint)"]


def test_rocking_base_warns_with_the_support_ratio(tmp_path):
    s = trimesh.creation.icosphere(subdivisions=4, radius=150.0)
    keep = s.vertices[:, 2] < -110.0  # a wok: a shallow cap of a 15 cm sphere ...
    m = s.submesh([np.flatnonzero(keep[s.faces].all(axis=1))], append=True)
    m.vertices[:, 2] = np.maximum(m.vertices[:, 2], -148.0)  # ... on a 5 cm flat foot
    p = tmp_path / "wok.stl"
    m.export(p)
    with pytest.warns(BaseFrameWarning) as rec:
        o = load_scan_file(p, down_hint=(0, 0, -1))
    f = o.frame
    assert f.base_tilt_deg < 1 and f.support_ratio < 0.1
    assert str(rec[0].message) == (
        f"object 'wok' (scan:wok.stl): the base found may be wrong: support polygon {f.support_area * 1e4:.1f} cm^2 "
        f"is {f.support_ratio:.0%} of the {f.footprint_area * 1e4:.1f} cm^2 footprint (< 10%) (support ratio "
        f"{f.support_ratio:.2f}, tilt {f.base_tilt_deg:.0f} deg; see KitchenObject.frame or give another down_hint)")
    with warnings.catch_warnings():
        warnings.simplefilter("error", BaseFrameWarning)
        load_scan_file(p, down_hint=(0, 0, -1), warn=False)


def test_database_scan_with_a_partial_bottom_warns_on_every_load():
    _scan("frying_pan_big")
    catalog._load_cached.cache_clear()
    for _ in range(2):  # the load is cached: the warning must not be
        with pytest.warns(BaseFrameWarning, match=r"^object 'frying_pan_big' \(scan:laser_scanner_db/6_Frying_pan/"
                                                   r"frying_pan_big\.stl \(.*\)\): the base found may be wrong: "
                                                   r"support polygon .* is 3% of the"):
            o = load_object("frying_pan_big")
    assert o.frame.support_ratio < 0.1


def test_chapter_scans_load_without_a_frame_warning():
    for name in ("cup", "pot", "plate", "kettle"):
        _scan(catalog.OBJECTS[name].scan)
        with warnings.catch_warnings():
            warnings.simplefilter("error", BaseFrameWarning)
            o = load_object(name)
        assert o.frame.problem() is None and o.mass_source == "declared"


# --- default masses -------------------------------------------------------------------------------------
@pytest.mark.parametrize("folder, rho, why", [
    ("9_b_Plastic_mugs", 1.8, "plastic: 2 mm of polypropylene at 0.9 g/cm^3"),
    ("9_a_Ceramic_mugs", 6.0, "ceramic, calibrated on the declared mug and plate"),
    ("mugs", 4.8, "material unknown: assumed 2 mm of ceramic at 2.4 g/cm^3"),
])
def test_default_mass_states_its_assumption(tmp_path, folder, rho, why):
    p = tmp_path / folder / "mug.stl"
    p.parent.mkdir()
    _cup_mm().export(p)
    o = load_scan_file(p)
    area = float(o.mesh.area)
    assert math.isclose(o.mass, rho * area, rel_tol=1e-12)
    assert o.mass_source == f"estimated: {rho:g} kg/m^2 ({why}) x scanned area {area:.4f} m^2"


def test_database_mug_masses_are_plausible():
    for stem, lo, hi in (("matte_without_handle", 0.03, 0.08), ("special_with_two_handles", 0.03, 0.08),
                         ("conic_with_closed_handle", 0.25, 0.40)):
        _scan(stem)
        o = load_object(stem)
        assert lo < o.mass < hi, (stem, o.mass)
        assert o.mass_source.startswith("estimated: ")


# --- the batch runner's cache ----------------------------------------------------------------------------
def twice(inp: dict) -> dict:
    with open(inp["log"], "a") as f:
        f.write(f"{inp['key']}\n")
    return {"metrics": {"y": 2 * inp["x"]}}


def _cache_with_a_bad_line(tmp_path, bad: bytes, at: int = 1) -> tuple[Path, Path, list[dict]]:
    """A finished three-trial cache whose line ``at`` (0-based) is replaced by ``bad``."""
    cache, log = tmp_path / "trials.jsonl", tmp_path / "ran.txt"
    inputs = [{"key": f"k{i}", "x": i, "log": str(log)} for i in range(3)]
    run_batch(twice, inputs, cache, workers=1, progress=False)
    lines = cache.read_bytes().split(b"\n")[:-1]
    lines[at] = bad
    cache.write_bytes(b"\n".join(lines) + b"\n")
    log.write_text("")
    return cache, log, inputs


@pytest.mark.parametrize("bad, why", [
    (b'{"key": "k1", "inputs": {"x": 1}, "outco', "not JSON: Unterminated string starting at column 35"),
    (b"\x00\x00garbage\x00", "not JSON: Expecting value at column 1"),
    (b'{"key": "k1", "inputs": {"x": 1}, "outcome": null}', "record lacks metrics, status, reason, duration"),
    (b'["k1", "ok"]', "a JSON list, not a record"),
    (b'{"key": 1, "inputs": {}, "outcome": null, "metrics": {}, "status": "ok", "reason": null, "duration": 0}',
     "record field 'key' is a int, not a str"),
    (b'{"key": "k1", "inputs": {}, "outcome": null, "metrics": [], "status": "ok", "reason": null, "duration": 0}',
     "record field 'metrics' is a list, not a dict"),
    (b'{"key": "k1", "inputs": {}, "outcome": null, "metrics": {}, "status": "done", "reason": null, "duration": 0}',
     "record status 'done' is neither 'ok' nor 'failed'"),
    (b'\xff\xfe{"key": "k1"}', "not UTF-8 text: invalid start byte at byte 0"),
])
def test_bad_cache_line_is_named_moved_out_and_its_trial_rerun(tmp_path, bad, why):
    cache, log, inputs = _cache_with_a_bad_line(tmp_path, bad)
    with pytest.warns(TrialCacheWarning) as rec:
        recs = run_batch(twice, inputs, cache, workers=1, progress=False)
    rejected = cache.with_name("trials.jsonl.rejected")
    assert [str(w.message) for w in rec] == [
        f"trial cache {cache}: line 2 skipped ({why}); moved to {rejected}; its trial will be rerun"]
    assert log.read_text().split() == ["k1"]  # only the damaged trial ran again
    assert [r["metrics"]["y"] for r in recs] == [0, 2, 4]
    assert rejected.read_bytes() == bad + b"\n"  # kept, not lost
    assert sorted(json.loads(line)["key"] for line in cache.read_text().splitlines()) == ["k0", "k1", "k2"]
    with warnings.catch_warnings():  # reported once: the cache is clean now
        warnings.simplefilter("error", TrialCacheWarning)
        run_batch(twice, inputs, cache, workers=1, progress=False)


def test_cut_off_last_line_is_named_as_a_killed_write(tmp_path):
    cache, log, inputs = _cache_with_a_bad_line(tmp_path, b"", at=2)
    cache.write_bytes(cache.read_bytes()[:-1] + b'{"key": "k2", "inp')  # no newline: cut off
    with pytest.warns(TrialCacheWarning) as rec:
        assert set(load_records(cache)) == {"k0", "k1"}
    assert [str(w.message) for w in rec] == [
        f"trial cache {cache}: line 3 skipped (cut off, the last write of a killed run: not JSON: Unterminated "
        "string starting at column 15); its trial will be rerun"]
    assert not cache.with_name("trials.jsonl.rejected").exists()  # load_records alone changes nothing


def test_many_bad_lines_are_summarised(tmp_path):
    cache = tmp_path / "junk.jsonl"
    cache.write_text("".join(f"junk {i}\n" for i in range(25)))
    with pytest.warns(TrialCacheWarning) as rec:
        assert load_records(cache) == {}
    msgs = [str(w.message) for w in rec]
    assert len(msgs) == 11
    assert msgs[0] == (f"trial cache {cache}: line 1 skipped (not JSON: Expecting value at column 1); its trial "
                       "will be rerun")
    assert msgs[-1] == (f"trial cache {cache}: 15 more bad lines skipped (lines 11, 12, 13, 14, 15, 16, 17, 18, 19, "
                        "20, ...); their trials will be rerun")


def test_cache_path_that_is_a_folder(tmp_path):
    with pytest.raises(IsADirectoryError) as e:
        run_batch(twice, [{"x": 1}], tmp_path, workers=1, progress=False)
    assert str(e.value) == f"trial cache {tmp_path} is a directory, not a JSON-lines file"


@pytest.mark.parametrize("kwargs, exc, msg", [
    ({"workers": 0}, ValueError, "run_batch: workers must be an integer >= 1 (1: in this process), got 0"),
    ({"workers": "2"}, ValueError, "run_batch: workers must be an integer >= 1 (1: in this process), got '2'"),
    ({"max_abs": float("nan")}, ValueError, "run_batch: max_abs must be a positive number, got nan"),
    ({"trial_fn": "twice"}, TypeError, "run_batch: trial_fn must be a function dict -> dict, got str"),
    ({"inputs": [{"x": 1}, [("x", 2)]]}, TypeError, "run_batch: input 1 is a list, not a dict: [('x', 2)]"),
])
def test_bad_batch_arguments(tmp_path, kwargs, exc, msg):
    args = {"trial_fn": twice, "inputs": [{"x": 1}], "cache_path": tmp_path / "c.jsonl", "workers": 1,
            "progress": False, **kwargs}
    with pytest.raises(exc) as e:
        run_batch(**args)
    assert str(e.value) == msg
    assert not (tmp_path / "c.jsonl").exists()  # refused before anything was written


# --- the command line ------------------------------------------------------------------------------------
class FakeParams:
    @classmethod
    def fast(cls):
        return cls()

    paper = fast


@pytest.fixture
def fake_chapter(monkeypatch):
    """Make every chapter's module a stand-in whose ``run`` the test sets."""
    mod = types.SimpleNamespace(Params=FakeParams, run=None)
    monkeypatch.setattr(chapters.Chapter, "load", lambda self: mod)
    monkeypatch.setattr(cli, "write_report", lambda out, *a: Path(out) / "report.md")
    monkeypatch.delenv("PACMAN_LAB_OUT", raising=False)
    return mod


def test_keyerror_inside_a_run_is_not_an_unknown_chapter(fake_chapter, tmp_path, capsys):
    def run(params, out, progress):
        record = {"key": "k0"}  # a cache record lacking a field
        return record["inputs"]
    fake_chapter.run = run
    assert cli.main(["run", "softhand_grasping", "--out", str(tmp_path), "--quiet"]) == 1
    log = tmp_path / "fast" / "softhand_grasping" / "error.log"
    assert capsys.readouterr().err == (
        "pacman-lab: softhand_grasping (fast) failed: KeyError: 'inputs'\n"
        f"pacman-lab: full traceback in {log}\n")
    text = log.read_text()
    assert text.startswith("pacman-lab: softhand_grasping (fast) failed at ")
    assert 'return record["inputs"]' in text and text.rstrip().endswith("KeyError: 'inputs'")


def test_unexpected_error_shows_type_and_message(fake_chapter, tmp_path, capsys):
    def run(params, out, progress):
        raise RuntimeError("PhysX scene could not be created")
    fake_chapter.run = run
    assert cli.main(["run", "A.2", "--out", str(tmp_path)]) == 1
    log = tmp_path / "fast" / "box_grasping" / "error.log"
    assert capsys.readouterr().err == (
        "pacman-lab: box_grasping (fast) failed: RuntimeError: PhysX scene could not be created\n"
        f"pacman-lab: full traceback in {log}\n")
    # a later good run removes the log of the failed one
    fake_chapter.run = lambda params, out, progress: None
    assert cli.main(["run", "A.2", "--out", str(tmp_path)]) == 0
    assert not log.exists()
    assert capsys.readouterr().out == f"report: {log.parent / 'report.md'}\n"


def test_reproduce_unknown_only_name_runs_nothing(fake_chapter, tmp_path, capsys):
    ran = []
    fake_chapter.run = lambda params, out, progress: ran.append(out)
    assert cli.main(["reproduce", "--only", "soft_rrt", "nope", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pacman-lab: unknown chapter 'nope': known chapters are softhand_grasping, box_grasping")
    assert ran == []


def test_reproduce_keeps_going_and_logs_each_failure(fake_chapter, tmp_path, capsys):
    def run(params, out, progress):
        if out.name == "soft_rrt":
            raise ValueError("n_samples must be > 0, got 0")
    fake_chapter.run = run
    assert cli.main(["reproduce", "--only", "soft_rrt", "handoff_planning", "--out", str(tmp_path)]) == 1
    cap = capsys.readouterr()
    log = tmp_path / "fast" / "soft_rrt" / "error.log"
    assert cap.err == ("pacman-lab: FAILED soft_rrt (fast) failed: ValueError: n_samples must be > 0, got 0\n"
                       f"pacman-lab: full traceback in {log}\n"
                       "pacman-lab: 1 chapter(s) failed: soft_rrt\n")
    assert "report: " in cap.out and "handoff_planning" in cap.out


def test_out_is_a_file(fake_chapter, tmp_path, capsys):
    f = tmp_path / "results.txt"
    f.write_text("not a folder")
    assert cli.main(["run", "soft_rrt", "--out", str(f)]) == 2
    assert capsys.readouterr().err == (f"pacman-lab: results folder {f}/fast/soft_rrt (--out {f}): {f} is a file, "
                                       "not a folder; give a folder for the results\n")
    assert cli.main(["run", "soft_rrt", "--out", str(f / "sub")]) == 2
    assert capsys.readouterr().err == (f"pacman-lab: results folder {f}/sub/fast/soft_rrt (--out {f}/sub): {f} is "
                                       "a file, not a folder; give a folder for the results\n")


def test_results_env_var_is_a_file(fake_chapter, tmp_path, capsys, monkeypatch):
    f = tmp_path / "out"
    f.write_text("")
    monkeypatch.setenv("PACMAN_LAB_OUT", str(f))
    assert cli.main(["reproduce", "--only", "soft_rrt"]) == 2
    assert capsys.readouterr().err == (f"pacman-lab: results folder {f}/fast/soft_rrt ($PACMAN_LAB_OUT={f}): {f} is "
                                       "a file, not a folder; give a folder for the results\n")


def test_ctrl_c_prints_one_line_with_the_resume_command(fake_chapter, tmp_path, capsys):
    def run(params, out, progress):
        raise KeyboardInterrupt
    fake_chapter.run = run
    assert cli.main(["run", "softhand_grasping", "--mode", "paper", "--out", str(tmp_path), "--quiet"]) == 130
    folder = tmp_path / "paper" / "softhand_grasping"
    assert capsys.readouterr().err == (
        f"pacman-lab: softhand_grasping stopped (Ctrl-C); the cache in {folder} is intact (finished trials are "
        f"kept); resume with: pacman-lab run softhand_grasping --mode paper --out {tmp_path} --quiet\n")


def test_ctrl_c_in_reproduce_resumes_the_rest(fake_chapter, tmp_path, capsys):
    def run(params, out, progress):
        if out.name == "soft_rrt":
            raise KeyboardInterrupt
    fake_chapter.run = run
    out = tmp_path / "my results"
    assert cli.main(["reproduce", "--out", str(out)]) == 130
    err = capsys.readouterr().err
    assert err == (f"pacman-lab: soft_rrt stopped (Ctrl-C); the cache in {out}/fast/soft_rrt is intact (finished "
                   f"trials are kept); resume with: pacman-lab reproduce --only soft_rrt handoff_planning "
                   f"contact_optimisation --mode fast --out '{out}'\n")


def interrupted_at_2(inp: dict) -> dict:
    if inp["x"] == 2 and not Path(inp["flag"]).exists():
        raise KeyboardInterrupt  # what Ctrl-C raises in the middle of a trial
    with open(inp["log"], "a") as f:
        f.write(f"{inp['x']}\n")
    return {"metrics": {"y": inp["x"]}}


def test_ctrl_c_in_a_batch_keeps_the_cache_and_resume_finishes(fake_chapter, tmp_path, capsys):
    log, flag = tmp_path / "ran.txt", tmp_path / "resume"

    def run(params, out, progress):
        inputs = [{"key": f"t{i}", "x": i, "log": str(log), "flag": str(flag)} for i in range(4)]
        run_batch(interrupted_at_2, inputs, out / "trials.jsonl", workers=1, progress=False)
    fake_chapter.run = run
    assert cli.main(["run", "softhand_grasping", "--out", str(tmp_path)]) == 130
    assert "resume with: pacman-lab run softhand_grasping --mode fast --out" in capsys.readouterr().err
    cache = tmp_path / "fast" / "softhand_grasping" / "trials.jsonl"
    assert [json.loads(line)["key"] for line in cache.read_text().splitlines()] == ["t0", "t1"]
    flag.touch()
    assert cli.main(["run", "softhand_grasping", "--out", str(tmp_path)]) == 0
    assert log.read_text().split() == ["0", "1", "2", "3"]  # resumed: nothing ran twice


def test_cli_shows_which_cache_line_was_skipped(fake_chapter, tmp_path, capsys):
    folder = tmp_path / "fast" / "softhand_grasping"
    folder.mkdir(parents=True)
    cache, log = folder / "trials.jsonl", tmp_path / "ran.txt"
    cache.write_text('{"key": "k0", "inputs": {"x": 0}}\n')  # valid JSON, lacking fields

    def run(params, out, progress):
        recs = run_batch(twice, [{"key": "k0", "x": 0, "log": str(log)}], out / "trials.jsonl", workers=1,
                         progress=False)
        assert recs[0]["status"] == "ok"
    fake_chapter.run = run
    assert cli.main(["run", "softhand_grasping", "--out", str(tmp_path)]) == 0
    assert capsys.readouterr().err == (
        f"pacman-lab: warning: TrialCacheWarning: trial cache {cache}: line 1 skipped (record lacks outcome, "
        f"metrics, status, reason, duration); moved to {cache}.rejected; its trial will be rerun\n")
    assert log.read_text().split() == ["k0"]


# ----------------------------------------------------------------------------- A.6 experiment database
@pytest.mark.parametrize("field, value, message", [
    ("kinds", ("x",), "ExperimentDBParams.kinds = ('x',): must be a non-empty sequence, each one of 'top', 'side', 'bottom'"),
    ("azimuths", (), "ExperimentDBParams.azimuths = (): must be a non-empty sequence, each a number in "
                     "[-6.283185307179586, 6.283185307179586]"),
    ("sr_joints", "y", "ExperimentDBParams.sr_joints = 'y': must be one of 'twin', 'single'"),
    ("require_stable", "yes", "ExperimentDBParams.require_stable = 'yes': must be one of False, True"),
])
def test_experiment_db_params_out_of_range(field, value, message):
    from pacman_lab.handoff_planning.experiment_db import ExperimentDBParams

    with pytest.raises(ValueError) as e:
        ExperimentDBParams(**{field: value})
    assert str(e.value) == message
