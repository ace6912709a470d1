"""Objects: the A.2 Sec. III frame on the scans, search order and hashes,
procedural kitchenware, mass properties, the decomposition cache, SAPIEN actors, bad input."""
from __future__ import annotations

import shutil
import struct
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import trimesh

from pacman_lab.core import paths
from pacman_lab.geometry.poses import make_pose, random_rotation
from pacman_lab.objects import catalog, database as db
from pacman_lab.objects import (
    ObjectDataError, StandInWarning, UnknownObjectError, known_names, load_object, load_scan_file,
)
from pacman_lab.objects.decomposition import CoacdParams, decompose
from pacman_lab.objects.frames import find_object_frame
from pacman_lab.objects.mass import shell_mass_properties, solid_mass_properties, voxel_volume
from pacman_lab.objects.procedural import BUILDERS, build

SHARED_DB = paths.shared_dir() / "pacman-object-database"
HAVE_DB = (SHARED_DB / db.MANIFEST["kettle"].path).is_file()
needs_db = pytest.mark.skipif(not HAVE_DB, reason="../shared/pacman-object-database not present")


@pytest.fixture
def no_sources(tmp_path, monkeypatch):
    """No database anywhere: empty shared dir, empty cache, no download."""
    monkeypatch.delenv("PACMAN_OBJECT_DB", raising=False)
    monkeypatch.setenv("PACMAN_LAB_CACHE", str(tmp_path / "cache"))
    monkeypatch.setenv("PACMAN_LAB_NO_DOWNLOAD", "1")
    monkeypatch.setattr(paths, "shared_dir", lambda: tmp_path / "noshared")
    catalog._load_cached.cache_clear()
    yield tmp_path
    catalog._load_cached.cache_clear()


def _write_binary_stl(path: Path, tris: np.ndarray, count: int | None = None) -> None:
    tris = np.asarray(tris, dtype=np.float32)
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(tris) if count is None else count))
        for t in tris:
            f.write(struct.pack("<3f", 0, 0, 0) + t.tobytes() + b"\0\0")


# --- the object frame on the scans ------------------------------------------------------------
@needs_db
@pytest.mark.parametrize("name", ["cup", "pot", "plate", "kettle"])
def test_scan_frames(name):
    o = load_object(name)
    assert not o.is_stand_in and o.source.startswith("scan:laser_scanner_db/")
    v = o.mesh.vertices
    T = o.scan_to_object
    assert np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-9) and np.linalg.det(T[:3, :3]) > 0
    assert abs(v[:, 2].min()) < 1e-9  # base plane is z = 0, nothing below
    r = np.linalg.norm(v[:, :2], axis=1)
    ex = o.extents
    if name == "cup":  # mug: 88 mm body, 101 mm high, handle on +x
        assert np.allclose(ex, [0.118, 0.087, 0.101], atol=0.004)
        handle = v[r > 0.05]
        assert handle[:, 0].mean() > 0.055 and abs(handle[:, 1].mean()) < 0.005
    if name == "pot":  # saucepan: body centred on the axis, long handle along +x
        assert abs(v[:, 1].max() + v[:, 1].min()) < 0.01 and -0.075 < v[:, 0].min() < -0.06
        assert v[:, 0].max() > 0.2
    if name == "plate":  # the scan is tilted ~21 deg: once on its base it is 30 mm high
        assert ex[2] < 0.035 and np.all(ex[:2] > 0.22)
        assert db.MANIFEST["plain_ceramic_plate"].extent_mm[1] > 90
    if name == "kettle":  # the scan lies on its side; the base is found; x at the spout
        assert 0.22 < ex[2] < 0.245 and v[:, 0].max() > 1.35 * -v[:, 0].min()
        top = v[v[:, 2] > 0.2]  # the arched handle is above the body, centred
        assert abs(top[:, 0].mean()) < 0.03


def test_frame_finder_recovers_a_known_frame():
    parts = build("cup")
    mesh = trimesh.util.concatenate(parts)
    rng = np.random.default_rng(3)
    R = random_rotation(rng)
    G = make_pose(R, [0.3, -0.1, 0.2])  # object -> arbitrary scan coordinates
    moved = trimesh.transform_points(mesh.vertices, G)
    hint = R @ np.array([0.3, 0.1, -1.0])  # "down", 18 deg off
    f = find_object_frame(moved, hint)
    E = f.T @ G  # should be identity
    assert np.allclose(E[:3, :3], np.eye(3), atol=2e-3), E
    assert np.allclose(E[:3, 3], 0, atol=1e-3), E
    assert f.feature == "protrusion"


# --- names, search order, hashes ----------------------------------------------------------------
def test_unknown_name_lists_known_ones():
    with pytest.raises(UnknownObjectError) as e:
        load_object("teapot")
    msg = str(e.value)
    assert msg.startswith("unknown object name 'teapot'; known names: cup, pot, plate, kettle, colander, cylinder; "
                          "scans by file stem: ceramic_bowl, citrus_juicer,")
    assert set(known_names()) >= {"cup", "colander", "funnel_big", "special_with_two_handles"}
    assert len(known_names()) == 6 + 36 - 2  # "pot" and "kettle" are names and stems


def test_procedural_fallback_is_flagged(no_sources):
    with pytest.warns(StandInWarning, match=r"object 'cup' is a procedural stand-in: procedural:cup \(stand-in for "
                                            r"laser_scanner_db/9_Mug/9_a_Ceramic_mugs/cyl_w_closed_handle.stl: scan not found"):
        o = load_object("cup")
    assert o.is_stand_in and o.source.startswith("procedural:cup")
    with pytest.raises(FileNotFoundError, match=r"^scan laser_scanner_db/14_Plates/soup_ceramic_plate.stl for object "
                                                r"'soup_ceramic_plate' not found \(searched \.\./shared, user cache, "
                                                r"download\); no procedural stand-in exists$"):
        load_object("soup_ceramic_plate")
    with pytest.warns(StandInWarning):
        assert load_object("colander").is_stand_in
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c = load_object("cylinder")  # a primitive is the asset itself: no warning
    assert not c.is_stand_in


@needs_db
def test_env_database_first_and_sha_mismatch(tmp_path, monkeypatch):
    entry = db.MANIFEST["soup_plastic_plate"]
    bad = tmp_path / "db" / entry.path
    bad.parent.mkdir(parents=True)
    data = bytearray((SHARED_DB / entry.path).read_bytes())
    data[100] ^= 0xFF  # one flipped byte
    bad.write_bytes(bytes(data))
    monkeypatch.setenv("PACMAN_OBJECT_DB", str(tmp_path / "db"))
    got = db.sha256_file(bad)
    with pytest.raises(ObjectDataError) as e:
        db.find_scan(entry)
    assert str(e.value) == f"sha256 mismatch for {entry.path} at {bad}: expected {entry.sha256}, got {got}"
    with pytest.raises(ObjectDataError, match=r"^sha256 mismatch for x at "):
        load_scan_file(bad, "x", expected_sha256=entry.sha256)
    bad.write_bytes((SHARED_DB / entry.path).read_bytes())
    assert db.find_scan(entry) == (bad, "$PACMAN_OBJECT_DB")


@needs_db
def test_download_into_user_cache(no_sources, monkeypatch):
    entry = db.MANIFEST["soup_plastic_plate"]
    # the upstream layout served from a local copy (no network here)
    mirror = no_sources / "mirror" / db.COMMIT
    (mirror / entry.path).parent.mkdir(parents=True)
    shutil.copy(SHARED_DB / entry.path, mirror / entry.path)
    template = (no_sources / "mirror").as_uri() + "/{commit}/{path}"
    assert db.UPSTREAM_URL == ("https://raw.githubusercontent.com/pacman-project/pacman-object-database/"
                               "{commit}/{path}")
    p = db.download_scan(entry, url_template=template)
    assert p == db.user_cache_root() / entry.path and db.sha256_file(p) == entry.sha256
    assert db.find_scan(entry, download=False) == (p, "user cache")
    # a corrupt download is refused and not stored
    p.unlink()
    (mirror / entry.path).write_bytes(b"not an stl")
    with pytest.raises(ObjectDataError, match=r"^sha256 mismatch for laser_scanner_db/14_Plates/soup_plastic_plate.stl at file:"):
        db.download_scan(entry, url_template=template)
    assert not p.exists()
    # find_scan downloads through _fetch when allowed (monkeypatched fetch = the real bytes)
    monkeypatch.setattr(db, "_fetch", lambda url, timeout=30.0: (SHARED_DB / entry.path).read_bytes())
    assert db.find_scan(entry, download=True) == (p, "download")


# --- bad input -------------------------------------------------------------------------------------
def test_bad_mesh_files(tmp_path):
    missing = tmp_path / "nope.stl"
    with pytest.raises(FileNotFoundError) as e:
        load_scan_file(missing)
    assert str(e.value) == f"mesh file not found: {missing}"
    with pytest.raises(FileNotFoundError, match=r"^mesh file not found: "):
        db.read_stl(missing)

    tet = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 0], [0, 0, 1], [1, 0, 0]],
                    [[0, 0, 0], [0, 1, 0], [0, 0, 1]], [[1, 0, 0], [0, 0, 1], [0, 1, 0]]], float) * 50
    corrupt = tmp_path / "corrupt.stl"
    _write_binary_stl(corrupt, tet, count=7)
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(corrupt)
    assert str(e.value) == f"corrupt STL {corrupt}: header announces 7 triangles (434 bytes), file has 284 bytes"
    short = tmp_path / "short.stl"
    short.write_bytes(b"\x01\x02")
    with pytest.raises(ObjectDataError, match=r"is shorter than the 84-byte header$"):
        db.read_stl(short)

    nan = tmp_path / "nan.stl"
    t2 = tet.copy()
    t2[1, 1, 2] = np.nan
    _write_binary_stl(nan, t2)
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(nan)
    assert str(e.value) == f"mesh {nan} has 1 vertices with NaN or infinite coordinates"

    flat = tmp_path / "flat.stl"
    t3 = tet.copy()
    t3[(t3 == [0, 0, 50]).all(axis=-1)] = [50, 50, 0]  # four distinct corners, all in z = 0
    _write_binary_stl(flat, t3)
    with pytest.raises(ObjectDataError) as e:
        load_scan_file(flat)
    assert str(e.value) == f"mesh {flat} has zero volume: its vertices span only 2 dimensions"

    ok = tmp_path / "tet.stl"
    _write_binary_stl(ok, tet)
    m = db.read_stl(ok)
    assert len(m.vertices) == 4 and len(m.faces) == 4


# --- procedural kitchenware ------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(BUILDERS))
def test_procedural_objects(name):
    o = load_object(name, source="procedural") if name != "cylinder" else load_object(name)
    assert o.mesh.is_watertight
    assert all(p.is_convex and p.is_watertight and p.volume > 0 for p in o.convex_parts)
    assert abs(o.mesh.bounds[0, 2]) < 1e-12  # base on z = 0
    w = np.linalg.eigvalsh(o.inertia)
    assert np.all(w > 0) and w[2] <= w[0] + w[1] + 1e-12  # triangle inequality of inertia
    assert abs(o.mass - catalog.OBJECTS[name].mass) < 1e-12
    assert o.is_stand_in == (name != "cylinder")


def test_procedural_sized_like_scans():
    scan_ext = {"cup": (0.118, 0.087, 0.101), "plate": (0.229, 0.229, 0.030), "kettle": (0.240, 0.195, 0.234)}
    for name, ex in scan_ext.items():
        o = load_object(name, source="procedural")
        assert np.allclose(o.extents, ex, rtol=0.08), (name, o.extents)


def test_colander_has_holes():
    from pacman_lab.objects import procedural as pr

    o = load_object("colander", source="procedural")
    rows, secs = pr.COLANDER_ROWS, pr.COLANDER_SECTIONS
    assert len(o.convex_parts) == rows * secs - secs + 3
    ori, dirs, expect = [], [], []
    for row in (1, 2):
        z = pr.COLANDER_FOOT + (0.105 - pr.COLANDER_FOOT) * (row + 0.5) / rows
        for col in (3, 4, 13, 14):  # off the handle axis
            th = 2 * np.pi * (col + 0.5) / secs
            ori.append([0, 0, z])
            dirs.append([np.cos(th), np.sin(th), 0])
            expect.append(not pr.colander_is_hole(row, col))
    hits = o.mesh.ray.intersects_any(np.array(ori), np.array(dirs))
    assert hits.tolist() == expect and expect.count(False) == 4  # rays leave through the holes


# --- mass properties ------------------------------------------------------------------------
def test_shell_and_solid_mass_properties():
    s = trimesh.creation.icosphere(subdivisions=4, radius=0.05)
    mp = shell_mass_properties(s.vertices, s.faces, 2.0)
    assert np.allclose(mp.com, 0, atol=1e-9)
    assert np.allclose(mp.inertia, np.eye(3) * 2 / 3 * 2.0 * 0.05**2, rtol=0.01)  # thin spherical shell
    # removing a cap (an open scan) moves the COM away from the hole
    keep = s.triangles_center[:, 2] < 0.04
    mp2 = shell_mass_properties(s.vertices, s.faces[keep], 2.0)
    assert mp2.com[2] < -1e-3
    # two half boxes = one box
    a = trimesh.creation.box((0.1, 0.2, 0.3))
    h1 = trimesh.creation.box((0.05, 0.2, 0.3))
    h1.apply_translation((-0.025, 0, 0))
    h2 = trimesh.creation.box((0.05, 0.2, 0.3))
    h2.apply_translation((0.025, 0, 0))
    mp3 = solid_mass_properties([h1, h2], 3.0)
    assert np.allclose(mp3.inertia, a.moment_inertia * 3.0 / a.mass, rtol=1e-9)
    assert abs(voxel_volume(s, 0.002) / (4 / 3 * np.pi * 0.05**3) - 1) < 0.12


# --- decomposition cache ------------------------------------------------------------------------
def test_decomposition_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("PACMAN_LAB_CACHE", str(tmp_path / "cache"))
    torus = trimesh.creation.torus(0.05, 0.015, major_sections=20, minor_sections=10)
    params = CoacdParams(threshold=0.1, preprocess_mode="off", preprocess_resolution=20, resolution=300,
                         mcts_iterations=15, mcts_nodes=8, mcts_max_depth=2, max_convex_hull=6)
    parts, meta = decompose(torus.vertices, torus.faces, params)
    assert not meta["cached"] and 2 <= meta["n_parts"] <= 6
    files = list((tmp_path / "cache" / "decomp").glob("*.npz"))
    assert len(files) == 1 and files[0].name.endswith(f"-{params.key()}.npz")
    parts2, meta2 = decompose(torus.vertices, torus.faces, params)
    assert meta2["cached"] and len(parts2) == len(parts)
    assert all(np.allclose(a[0], b[0], atol=1e-6) for a, b in zip(parts, parts2))
    assert replace(params, threshold=0.2).key() != params.key()  # parameters are part of the key


# --- SAPIEN actor --------------------------------------------------------------------------------
def test_sapien_actor_mass_and_rest():
    import sapien

    from pacman_lab.objects.sapien_actor import build_object_actor

    scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
    scene.set_timestep(1 / 500)
    scene.add_ground(0.0, render=False)
    o = load_object("cup", source="procedural")
    e = build_object_actor(scene, o, make_pose(p=[0.0, 0.0, 0.01]), friction=0.8)
    c = e.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent)
    assert len(c.get_collision_shapes()) == len(o.convex_parts)
    assert abs(c.get_mass() - 0.30) < 1e-6
    assert np.allclose(sorted(c.get_inertia()), np.linalg.eigvalsh(o.inertia), rtol=1e-5)
    for _ in range(500):
        scene.step()
    p = e.get_pose()
    assert abs(p.p[2]) < 2e-3 and abs(p.q[0]) > 0.9999  # comes to rest upright on its base
    bad = trimesh.Trimesh(np.zeros((3, 3)), [[0, 1, 2]], process=False)
    with pytest.raises(ValueError, match=r"^object 'cup': collision part 0 is degenerate \(3 vertices\)$"):
        build_object_actor(scene, o, np.eye(4), friction=0.5, parts=[bad])


@needs_db
@pytest.mark.parametrize("name", ["cup", "pot", "plate", "kettle"])
def test_cached_scan_decompositions(name):
    """The chapters' scans ship their coacd parts (assets/objects/decomp): no coacd in tests."""
    from pacman_lab.objects.decomposition import DEFAULT_PARAMS, cache_file

    o = load_object(name)
    hit = cache_file(o.decomposition_key, DEFAULT_PARAMS)
    # committed with the repository: a missing entry is a defect (coacd would run for minutes)
    assert hit is not None and hit.parent.name == "decomp" and "assets" in hit.parts, (
        f"no committed decomposition for {name} (run benchmarks/bench_objects.py --export)")
    parts = o.collision_parts()
    assert o.decomposition_info()["cached"] and len(parts) == o.decomposition_info()["n_parts"]
    assert all(p.is_convex for p in parts)
    lo = np.min([p.bounds[0] for p in parts], axis=0)
    hi = np.max([p.bounds[1] for p in parts], axis=0)
    assert np.allclose(lo, o.mesh.bounds[0], atol=0.006) and np.allclose(hi, o.mesh.bounds[1], atol=0.006)
    # the scan's actor rests upright on its base (frame, COM and parts agree)
    import sapien

    from pacman_lab.objects.sapien_actor import build_object_actor

    scene = sapien.Scene([sapien.physx.PhysxCpuSystem()])
    scene.set_timestep(1 / 500)
    scene.add_ground(0.0, render=False)
    e = build_object_actor(scene, o, make_pose(p=[0, 0, 0.005]), friction=0.8)
    assert len(e.find_component_by_type(sapien.physx.PhysxRigidDynamicComponent).get_collision_shapes()) == len(parts)
    for _ in range(400):
        scene.step()
    p = e.get_pose()
    assert abs(p.p[2]) < 0.006 and abs(p.q[0]) > 0.998, (p.p, p.q)
