"""The PaCMan Object Database: where the scans are, sha256 checks, download, mesh loading (STL, OBJ, PLY).

Search order for a scan, first hit wins:

1. ``$PACMAN_OBJECT_DB/<path>`` (a checkout or copy of the database),
2. ``../shared/pacman-object-database/<path>`` beside the repository,
3. the user cache ``<cache>/objects/<commit>/<path>`` (``pacman_lab.core.paths.cache_dir()``:
   ``$PACMAN_LAB_CACHE`` or ``~/.cache/pacman-lab``), filled on demand by downloading the file
   from the pinned upstream commit (:data:`UPSTREAM_URL`), sha256-checked before it is stored.
   ``PACMAN_LAB_NO_DOWNLOAD=1`` skips the download (offline machines fail fast).
4. nothing: the caller falls back to a procedural stand-in and flags it.

A file that is found but does not match :data:`MANIFEST` is an error, not a fall-through:
silently using another mesh would change results.
"""
from __future__ import annotations

import hashlib
import os
import struct
import urllib.request
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = [
    "COMMIT", "UPSTREAM_URL", "MANIFEST", "ScanEntry", "find_scan", "download_scan",
    "sha256_file", "read_stl", "read_mesh", "MESH_FORMATS", "check_mesh_arrays", "ObjectDataError",
]

#: The upstream commit our MANIFEST hashes belong to (also the shared copy's SOURCE.md).
COMMIT = "4b15153db6deca70e5c2955400fbcc4a42acf226"
#: Raw-file URL template of that commit (path inside the repository = path in MANIFEST).
UPSTREAM_URL = "https://raw.githubusercontent.com/pacman-project/pacman-object-database/{commit}/{path}"


class ObjectDataError(ValueError):
    """Bad object data (corrupt file, hash mismatch, degenerate mesh); the message names the input."""


@dataclass(frozen=True)
class ScanEntry:
    path: str  # inside the database
    sha256: str
    faces: int
    units: str
    extent_mm: tuple[float, float, float]

    @property
    def stem(self) -> str:
        return Path(self.path).stem


# path, sha256, faces, extents (mm) of the laser scans, from MANIFEST.tsv of the database at COMMIT
# (kept in the code so that the loader can verify files wherever they come from).
_MANIFEST_TSV = """\
laser_scanner_db/10_Funnel/funnel_big.stl	4e8c5472ad54bc21a8e0fa717daeb20445330e59bac1ee71c1727db6f05bee2e	14999	133.8	110.2	145.2
laser_scanner_db/10_Funnel/funnel_small.stl	a163498da7c783bcda4c49b48d3180a546015f460f257a9233efb04d71af9ec3	10000	91.99	114.3	100.1
laser_scanner_db/11_Pot_with_lid/pot.stl	65bf9d781af5c249859d2a217cfff2915febd05c4566cfd79cda74a6a5343307	9999	249.2	91.55	202
laser_scanner_db/11_Pot_with_lid/pot_lid.stl	4d2adedb380dcec272c1ecf8599b41cafdd6d4f41e8656f20ded93c3048e04c3	10000	138.7	95.51	94.89
laser_scanner_db/13_Citrus_juicer/citrus_juicer.stl	93b53402035427c955851913b44067be93c67b838a95c15e6b799856b4ac61bc	9999	88.18	80.25	77.83
laser_scanner_db/13_Citrus_juicer/citrus_juicer_metal.stl	3e923398b890f1883ec5c3f0f6c61f57319a2424609002728e6f93e151174d88	10000	147.2	117.9	148.9
laser_scanner_db/14_Plates/plain_ceramic_plate.stl	e4a9168285d06664b92b3c165fdc8d407c264cd09bdef6301d2d640cb45b37dd	14999	228.9	92.47	213.9
laser_scanner_db/14_Plates/small_plastic_plate.stl	20ffc49b864044231a86733b368632828a4a51fd13ba66e34e9e71e0f08b78cd	14999	183.6	90.18	173
laser_scanner_db/14_Plates/soup_ceramic_plate.stl	621cf8c38876bcae1335c3a3a4d6954e939915ec21c020413814ff35bcdc1cdb	14999	222.3	99.14	214.4
laser_scanner_db/14_Plates/soup_plastic_plate.stl	9d510b3a12615be97fd6eeab228234e45388e63a65180511d172732bee5afcad	10000	117.3	50.5	117
laser_scanner_db/15_Kettle/kettle.stl	5037d9aaf521b7910d580c275155dfee05979eb5061c2b057940faf536c1b68a	15000	236.8	200.8	249.5
laser_scanner_db/1_Kitchen_utensils/cooking_spoon.stl	d9df5872ea0e3d0a38427212ee28b58657a2b1044bf0b7c4ccc4eef5e2d10621	10000	58.03	165	286.2
laser_scanner_db/1_Kitchen_utensils/pads.stl	e26ad12352ac4c8e2ea573576c41e8cfeeb81e0c359b1f2556b6e3252041784f	9999	41.81	277.9	65.44
laser_scanner_db/1_Kitchen_utensils/pasta_palette.stl	19414f56f23ced22507e0650ea25f546973bb96a384a99026f692e88b271faeb	9999	81.51	70.91	312.6
laser_scanner_db/1_Kitchen_utensils/plain_palette.stl	b5282fc60eeeeac578ffee9ebfce68fb8b5699c2402aacd8a1f2f456b00ff3a9	9999	190.3	276.4	99.06
laser_scanner_db/1_Kitchen_utensils/plain_spoon.stl	3031a75442fa73a388216568ba16b438dadd48a1f69daed9c3d9ef80fd3aaecf	9999	95.93	68.28	322.8
laser_scanner_db/1_Kitchen_utensils/soup_spoon.stl	decec330c8a3039d5af33f9814536f9250bc98ef1743904a0654d23a8493b333	10000	89.66	81.96	300.7
laser_scanner_db/3_Container/container_for_pasta.stl	5dd0210cedc425f04ac2fe54a7eabe11c9510975607ebf056795a3fda52e120d	15000	276.6	150.9	235.5
laser_scanner_db/3_Container/container_matruska_big.stl	2c13b69e33044884336edb6221b2256eb2f9dfdea8414072a16736c29b27b8fc	10000	188.6	89.25	191.1
laser_scanner_db/3_Container/container_with_handle.stl	64be1851a31bde81939d1137e93767d85d8e93ad38a3b9117fdf6396930b87e1	9999	193.5	137	150.7
laser_scanner_db/3_Container/small_container.stl	a561f9d9d4c5f69633a6a0405447b052de7de0a2664e673aa1c2a367a7ee932a	9999	133.7	41.37	133.3
laser_scanner_db/4_Jug_with_lid/jug.stl	bd2ab34016a9d432fb401e8c25a60211bf948f2bcd3ecf8dc56c8756f9dcfbef	9999	131	192	147
laser_scanner_db/4_Jug_with_lid/lid.stl	131fe4a18874d5eb16bece4ad66b7eec573085e382c1b77d6dbf09bede9abc4b	10000	124.6	119.2	87.91
laser_scanner_db/5_Bowl/ceramic_bowl.stl	22f7f8d9b42a1bd3a713a9fe999547559711335db1c7d23cab44d34110dbdd8e	15000	140.8	98.33	128
laser_scanner_db/5_Bowl/plastic_bowl_size_2.stl	71190c9291bdc5aec4b1f3c6e97ae1d54bf5f012705e7e35d3606ab7457f637c	9999	227	83.06	230.3
laser_scanner_db/6_Frying_pan/frying_pan_big.stl	c82f798ae2d7352f4f01276677dc0132400c17611c0737bd2fcdcedf3ea117ff	9999	253.3	56.61	359.4
laser_scanner_db/6_Frying_pan/frying_pan_small.stl	70615cc3d75aa3eb475f2f72f893e8f49093cfc80a600b24a6e483efc383d239	10000	196.3	65.48	232.4
laser_scanner_db/7_Pan/pan_big.stl	c3f3e60857612e601c4138ba709495b122efcd2ef16139ca0d6b4b6347c71a03	9999	260.1	117.1	229.1
laser_scanner_db/8_Tray/squared_tray.stl	138f23d7c9d08062df43bc0e89b8659c7c79b2e6b3f77b710ecc5ba04caef674	9999	351	23.3	347
laser_scanner_db/9_Mug/9_a_Ceramic_mugs/conic_with_closed_handle.stl	e6b272de1f738da82c8d89c96de15c28e6ad6455cc8fac46de5042007ff946f8	14999	125.2	100.2	97.25
laser_scanner_db/9_Mug/9_a_Ceramic_mugs/conic_with_open_handle.stl	63788ebc8b40b4c6ae90393c007b8ef79836aaf95ca7634c5dccb9a3cde0b754	9999	116.1	94.56	88.43
laser_scanner_db/9_Mug/9_a_Ceramic_mugs/cyl_w_closed_handle.stl	bd64604fcb9915e6700ab9af8002b7defb79e1de4d493102896198b3af195a20	14999	110.9	100.7	88.09
laser_scanner_db/9_Mug/9_a_Ceramic_mugs/ellipsoidal_with_closed_handle.stl	9d7eaa5cbf9f3b243f0580315148b195e79b9a2d8e208f3ee183067d8350802a	10000	102	104.8	85.8
laser_scanner_db/9_Mug/9_b_Plastic_mugs/matte_without_handle.stl	0ee8e8ff13fc98ee73f33bd2f8ff5d52a6bb024c2f864b163b7281308887c551	9999	80.82	89.75	80.7
laser_scanner_db/9_Mug/9_b_Plastic_mugs/semi_transparent_without_handle.stl	bad66c7b0bc45cb4872093f0fe7d575799e6937735cd859f46766851ea0e2da6	10000	76.03	86.16	76.8
laser_scanner_db/9_Mug/9_b_Plastic_mugs/special_with_two_handles.stl	9522bfc382a57526a9b81cc6ea7a0eb3e19db9da846de316dcadfee6d6b4a4df	10000	85.76	69.11	95.54
"""


def _parse_manifest() -> dict[str, ScanEntry]:
    out = {}
    for line in _MANIFEST_TSV.strip().splitlines():
        path, sha, faces, ex, ey, ez = line.split("\t")
        e = ScanEntry(path, sha, int(faces), "mm", (float(ex), float(ey), float(ez)))
        out[e.stem] = e
    return out


#: Scans by file stem (e.g. ``"kettle"``, ``"cyl_w_closed_handle"``).
MANIFEST: dict[str, ScanEntry] = _parse_manifest()


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _check_sha(entry: ScanEntry, path: Path) -> None:
    got = sha256_file(path)
    if got != entry.sha256:
        raise ObjectDataError(
            f"sha256 mismatch for {entry.path} at {path}: expected {entry.sha256}, got {got}"
        )


def _roots() -> list[tuple[str, Path]]:
    from pacman_lab.core import paths

    roots = []
    env = os.environ.get("PACMAN_OBJECT_DB")
    if env:
        roots.append(("$PACMAN_OBJECT_DB", Path(env).expanduser()))
    roots.append(("../shared", paths.shared_dir() / "pacman-object-database"))
    return roots


def user_cache_root() -> Path:
    from pacman_lab.core import paths

    return paths.cache_dir() / "objects" / COMMIT


def _fetch(url: str, timeout: float = 30.0) -> bytes:
    with urllib.request.urlopen(url, timeout=timeout) as r:  # noqa: S310 - fixed https/file URL
        return r.read()


def download_scan(entry: ScanEntry, dest_root: Path | None = None, url_template: str = UPSTREAM_URL) -> Path:
    """Download one scan from the pinned commit into the user cache; sha256-checked, atomic."""
    dest_root = Path(dest_root) if dest_root is not None else user_cache_root()
    dest = dest_root / entry.path
    url = url_template.format(commit=COMMIT, path=entry.path)
    data = _fetch(url)
    got = hashlib.sha256(data).hexdigest()
    if got != entry.sha256:
        raise ObjectDataError(f"sha256 mismatch for {entry.path} at {url}: expected {entry.sha256}, got {got}")
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_suffix(dest.suffix + f".part{os.getpid()}")
    tmp.write_bytes(data)
    os.replace(tmp, dest)
    return dest


def find_scan(entry: ScanEntry, download: bool | None = None) -> tuple[Path, str] | None:
    """(verified path, where it came from) for a scan, or None if no source has it."""
    for label, root in _roots():
        p = root / entry.path
        if p.is_file():
            _check_sha(entry, p)
            return p, label
    cached = user_cache_root() / entry.path
    if cached.is_file():
        _check_sha(entry, cached)
        return cached, "user cache"
    if download is None:
        download = os.environ.get("PACMAN_LAB_NO_DOWNLOAD", "") not in ("1", "true", "yes")
    if download:
        try:
            return download_scan(entry), "download"
        except ObjectDataError:
            raise
        except Exception:  # no network: fall back to the stand-in
            return None
    return None


def check_mesh_arrays(vertices: np.ndarray, faces: np.ndarray, name: str) -> None:
    """Reject meshes that would silently poison mass properties or collision cooking."""
    vertices = np.asarray(vertices)
    if len(faces) == 0 or len(vertices) < 4:
        raise ObjectDataError(f"mesh {name} has no faces or fewer than 4 vertices")
    bad = int((~np.isfinite(vertices)).any(axis=1).sum())
    if bad:
        raise ObjectDataError(f"mesh {name} has {bad} vertices with NaN or infinite coordinates")
    c = vertices - vertices.mean(axis=0)
    sv = np.linalg.svd(c, compute_uv=False)
    if sv[0] == 0 or sv[-1] <= 1e-9 * sv[0]:
        rank = int((sv > 1e-9 * max(sv[0], 1e-300)).sum())
        raise ObjectDataError(f"mesh {name} has zero volume: its vertices span only {rank} dimensions")


#: Mesh formats :func:`read_mesh` loads, by file suffix.
MESH_FORMATS = {".stl": "STL", ".obj": "OBJ", ".ply": "PLY"}


def _sniff(data: bytes) -> str | None:
    """The format a file's first bytes announce, when they announce one (PLY has a magic word;
    OBJ lines start with v/vn/f/#), so a mislabelled file is named for what it is."""
    if data[:4] in (b"ply\n", b"ply\r"):
        return "PLY"
    head = data[:512].lstrip()
    if head[:2] in (b"v ", b"# ", b"o ", b"g ") and b"\nf " in data[:1 << 16]:
        return "OBJ"
    return None


def read_mesh(path: Path):
    """Load an STL, OBJ or PLY file as a ``trimesh.Trimesh`` with errors naming the file and its
    format (missing, unsupported suffix, corrupt, NaN, no faces, flat)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"mesh file not found: {path}")
    fmt = MESH_FORMATS.get(path.suffix.lower())
    if fmt is None:
        cloud = path.suffix.lower() in (".pcd", ".xyz")
        hint = "; a point cloud has no surface: load the mesh beside it" if cloud else ""
        raise ObjectDataError(f"unsupported mesh format {path.suffix or '(no suffix)'!r} for {path}: "
                              f"use {', '.join(MESH_FORMATS.values())}{hint}")
    if fmt == "STL":
        return read_stl(path)
    import trimesh

    data = path.read_bytes()
    sniffed = _sniff(data)
    if sniffed is not None and sniffed != fmt:
        raise ObjectDataError(f"corrupt {fmt} {path}: the file is a {sniffed} file (rename it to "
                              f"{path.stem}.{sniffed.lower()})")
    try:
        mesh = trimesh.load(path, file_type=fmt.lower(), force="mesh", process=False)
        verts = np.asarray(mesh.vertices, dtype=float)
        faces = np.asarray(mesh.faces, dtype=np.int64)
    except Exception as exc:
        raise ObjectDataError(f"corrupt {fmt} {path}: {type(exc).__name__}: {exc}") from exc
    if len(faces) == 0:
        raise ObjectDataError(f"corrupt {fmt} {path}: no triangles read; a point cloud or not a mesh file")
    if np.isfinite(verts).all():  # merge coincident vertices as for STL: the same mesh in any format
        verts, inv = np.unique(verts, axis=0, return_inverse=True)
        faces = inv.reshape(-1)[faces]
    return _checked(verts, faces, path)


def _checked(verts: np.ndarray, faces: np.ndarray, path: Path):
    import trimesh

    bad = int((~np.isfinite(verts)).any(axis=1).sum())
    if bad:
        raise ObjectDataError(f"mesh {path} has {bad} vertices with NaN or infinite coordinates")
    faces = faces[(faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])]
    check_mesh_arrays(verts, faces, str(path))
    return trimesh.Trimesh(verts, faces, process=False)


def read_stl(path: Path):
    """Load an STL file as a ``trimesh.Trimesh`` with clear errors (missing, corrupt, NaN, flat).

    Binary STL is read with numpy (~100x faster than trimesh on the 15k-face scans); corners are
    merged exactly (``np.unique``): the mesh the committed decompositions were computed from."""
    import trimesh

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"mesh file not found: {path}")
    data = path.read_bytes()
    sniffed = _sniff(data)
    if sniffed is not None:
        raise ObjectDataError(f"corrupt STL {path}: the file is a {sniffed} file (rename it to "
                              f"{path.stem}.{sniffed.lower()})")
    is_ascii = data[:5].lower() == b"solid" and b"facet" in data[:2048]
    if not is_ascii:
        if len(data) < 84:
            raise ObjectDataError(f"corrupt STL {path}: {len(data)} bytes is shorter than the 84-byte header")
        (n,) = struct.unpack("<I", data[80:84])
        if len(data) != 84 + 50 * n:
            raise ObjectDataError(
                f"corrupt STL {path}: header announces {n} triangles ({84 + 50 * n} bytes), file has {len(data)} bytes"
            )
    try:
        if is_ascii:
            mesh = trimesh.load(path, file_type="stl", force="mesh", process=False)
            tri = np.asarray(mesh.triangles)
        else:  # binary: 50-byte records (normal, 3 vertices, attribute)
            rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
            tri = np.frombuffer(data, dtype=rec, count=n, offset=84)["v"].astype(float)
    except Exception as exc:
        raise ObjectDataError(f"corrupt STL {path}: {exc}") from exc
    flat = tri.reshape(-1, 3)
    bad = int((~np.isfinite(flat)).any(axis=1).sum())
    if bad:
        raise ObjectDataError(f"mesh {path} has {bad} vertices with NaN or infinite coordinates")
    # merge coincident corners (STL stores each triangle's corners separately)
    verts, inv = np.unique(flat, axis=0, return_inverse=True)
    return _checked(verts, inv.reshape(-1, 3), path)
