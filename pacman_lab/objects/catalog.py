"""The deliverable's objects: name -> asset, loading, the ``KitchenObject`` record.

Mapping of the deliverable's object names (A.1 Table 1, A.2 Table I and Fig. 7-9) to assets
(chosen by looking at the scans in their object frames; MANIFEST paths under laser_scanner_db/):

==========  ======================================================  =========================
name        asset                                                   notes
==========  ======================================================  =========================
cup         9_Mug/9_a_Ceramic_mugs/cyl_w_closed_handle.stl          ceramic mug, closed handle
pot         11_Pot_with_lid/pot.stl                                 saucepan: ONE long handle
plate       14_Plates/plain_ceramic_plate.stl                       scan tilted ~21 deg
kettle      15_Kettle/kettle.stl                                    scan lies base at -z
colander    procedural ``colander`` (the database has none)         always a stand-in
cylinder    procedural ``cylinder`` (a primitive, no scan meant)    not a stand-in
<stem>      every scan by its file stem, e.g. ``funnel_big``        base assumed at -y
==========  ======================================================  =========================

When a scan cannot be found (see ``database`` for the search order), cup, pot, plate and kettle
fall back to their procedural stand-ins: ``KitchenObject.is_stand_in`` is True, ``source`` says
``procedural:<name> (stand-in for <scan>)`` and a :class:`StandInWarning` is issued.

Declared masses (kg, empty kitchenware; plausible values, the deliverable gives none):
mug 0.30 (ceramic mugs 0.25-0.40), saucepan 0.80 (steel 0.6-1.2), dinner plate 0.55 (ceramic
23 cm: 0.45-0.65), kettle 0.90 (empty steel 0.8-1.3), colander 0.35 (steel 0.25-0.5), cylinder
0.40 (a full 7 x 12 cm can). Other scans: areal density 4.8 kg/m^2 times scanned area (2 mm of
ceramic at 2.4 g/cm^3).
"""
from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import database as db
from .decomposition import DEFAULT_PARAMS, CoacdParams, decompose, hull_parts, scan_key
from .frames import find_object_frame
from .mass import MassProperties, shell_mass_properties, solid_mass_properties, voxel_volume
from .procedural import BUILDERS

__all__ = [
    "KitchenObject", "load_object", "load_scan_file", "known_names", "OBJECTS", "StandInWarning",
    "UnknownObjectError", "procedural_object",
]

AREAL_DENSITY = 4.8  # kg/m^2, default for scans without a declared mass


class StandInWarning(UserWarning):
    """A procedural stand-in replaces a scan that could not be found."""


class UnknownObjectError(ValueError):
    pass


@dataclass(frozen=True)
class Asset:
    scan: str | None  # MANIFEST stem
    procedural: str | None  # BUILDERS name
    mass: float  # kg
    down_hint: tuple[float, float, float] = (0.0, -1.0, 0.0)  # nominal base normal in the scan
    stand_in: bool = True  # the procedural version replaces a scan (False: it is the asset)
    note: str = ""


#: The deliverable's names (see the module docstring).
OBJECTS: dict[str, Asset] = {
    "cup": Asset("cyl_w_closed_handle", "cup", 0.30, note="ceramic mug with a closed handle"),
    "pot": Asset("pot", "pot", 0.80, note="the scan is a saucepan with one long handle"),
    "plate": Asset("plain_ceramic_plate", "plate", 0.55),
    "kettle": Asset("kettle", "kettle", 0.90, down_hint=(0.0, 0.0, -1.0), note="x points at the spout"),
    "colander": Asset(None, "colander", 0.35, note="no colander in the database: procedural stand-in"),
    "cylinder": Asset(None, "cylinder", 0.40, stand_in=False, note="primitive"),
}


def known_names() -> list[str]:
    """Deliverable names, then scan stems (sorted)."""
    return list(OBJECTS) + sorted(s for s in db.MANIFEST if s not in OBJECTS)


@dataclass
class KitchenObject:
    """An object in its A.2 Sec. III frame (metres, z up, base on z = 0)."""

    name: str
    mesh: "trimesh.Trimesh"  # noqa: F821 - visual/reference surface, object frame
    mass_properties: MassProperties
    source: str
    is_stand_in: bool
    volume: float  # m^3: voxel fill (scans) or sum of convex parts (procedural)
    volume_method: str
    sha256: str | None = None  # of the scan file
    scan_to_object: np.ndarray | None = None  # 4x4: scan coordinates in metres -> object frame
    feature: str | None = None  # what x points at, if anything
    note: str = ""
    convex_parts: list | None = None  # procedural: convex parts by construction
    decomposition_key: str | None = None  # scans: file sha256 + load settings (decomposition.scan_key)
    _scan_mesh_m: object = field(default=None, repr=False)

    @property
    def mass(self) -> float:
        return self.mass_properties.mass

    @property
    def com(self) -> np.ndarray:
        return self.mass_properties.com

    @property
    def inertia(self) -> np.ndarray:
        return self.mass_properties.inertia

    @property
    def extents(self) -> np.ndarray:
        return self.mesh.extents

    def collision_parts(self, params: CoacdParams = DEFAULT_PARAMS) -> list:
        """Closed convex meshes for collision, object frame.

        Procedural: the parts by construction. Scans: coacd (cached on disk, see
        ``decomposition``) run on the scan in its own coordinates and moved into the object frame.
        """
        if self.convex_parts is not None:
            return [p.copy() for p in self.convex_parts]  # callers may move them in place
        m = self._scan_mesh_m
        parts, _ = decompose(m.vertices, m.faces, params, key=self.decomposition_key)
        hulls = hull_parts(parts)
        for h in hulls:
            h.apply_transform(self.scan_to_object)
        return hulls

    def decomposition_info(self, params: CoacdParams = DEFAULT_PARAMS) -> dict:
        if self.convex_parts is not None:
            return {"n_parts": len(self.convex_parts), "cached": True, "by_construction": True}
        m = self._scan_mesh_m
        return decompose(m.vertices, m.faces, params, key=self.decomposition_key)[1]


def load_scan_file(path: Path, name: str | None = None, *, mass: float | None = None,
                   down_hint=(0.0, -1.0, 0.0), expected_sha256: str | None = None,
                   scale: float = 1e-3, source: str | None = None, note: str = "") -> KitchenObject:
    """Load a scan (STL, millimetres by default) into its object frame.

    Raises FileNotFoundError (missing file), ``ObjectDataError`` (corrupt STL, NaN vertices,
    zero volume, sha256 mismatch) with messages naming the file.
    """
    path = Path(path)
    name = name or path.stem
    if not path.is_file():
        raise FileNotFoundError(f"mesh file not found: {path}")
    sha = db.sha256_file(path)
    if expected_sha256 is not None and sha != expected_sha256:
        raise db.ObjectDataError(f"sha256 mismatch for {name} at {path}: expected {expected_sha256}, got {sha}")
    raw = db.read_stl(path)
    raw.apply_scale(scale)  # scan units -> metres (scan axes kept; the frame fixes y up)
    frame = find_object_frame(raw.vertices, down_hint)
    mesh = raw.copy()
    mesh.apply_transform(frame.T)
    if mass is None:
        mass = AREAL_DENSITY * float(mesh.area)
    mp = shell_mass_properties(mesh.vertices, mesh.faces, mass)
    vol = voxel_volume(mesh, pitch=0.002)
    if vol <= 0:
        raise db.ObjectDataError(f"mesh {path} has zero volume after voxel filling")
    return KitchenObject(
        name=name, mesh=mesh, mass_properties=mp, source=source or f"scan:{path.name}",
        is_stand_in=False, volume=vol, volume_method="voxel fill (surface voxels + enclosed cavities)",
        sha256=sha, scan_to_object=frame.T, feature=frame.feature, note=note,
        decomposition_key=scan_key(sha, scale), _scan_mesh_m=raw,
    )


def procedural_object(builder: str, name: str | None = None, mass: float | None = None,
                      stand_in_for: str | None = None, note: str = "") -> KitchenObject:
    """A procedural object (see ``procedural``); ``stand_in_for`` flags it as replacing a scan."""
    import trimesh

    parts = BUILDERS[builder]()
    mass = OBJECTS[builder].mass if mass is None and builder in OBJECTS else (mass or 0.3)
    mesh = trimesh.util.concatenate(parts)
    mp = solid_mass_properties(parts, mass)
    src = f"procedural:{builder}" + (f" (stand-in for {stand_in_for})" if stand_in_for else "")
    return KitchenObject(
        name=name or builder, mesh=mesh, mass_properties=mp, source=src,
        is_stand_in=stand_in_for is not None, volume=float(sum(p.volume for p in parts)),
        volume_method="sum of convex parts", feature="handle" if builder in ("cup", "pot", "colander") else
        ("spout" if builder == "kettle" else None), note=note, convex_parts=parts,
    )


def _unknown(name: str) -> UnknownObjectError:
    stems = sorted(s for s in db.MANIFEST if s not in OBJECTS)
    return UnknownObjectError(
        f"unknown object name {name!r}; known names: {', '.join(OBJECTS)}; scans by file stem: {', '.join(stems)}"
    )


@functools.lru_cache(maxsize=64)
def _load_cached(name: str, source: str) -> KitchenObject:
    asset = OBJECTS.get(name)
    entry = db.MANIFEST.get(asset.scan if asset else name) if (asset is None or asset.scan) else None
    if asset is None and entry is None:
        raise _unknown(name)
    if source not in ("auto", "scan", "procedural"):
        raise ValueError(f"source must be 'auto', 'scan' or 'procedural', got {source!r}")
    if source == "procedural" or (asset is not None and asset.scan is None):
        if source == "scan":
            raise FileNotFoundError(f"object {name!r} has no scan in the database (procedural only)")
        if asset is None or asset.procedural is None:
            raise ValueError(f"object {name!r} has no procedural version")
        stand = None if not asset.stand_in else (entry.path if entry else "a missing database object")
        return procedural_object(asset.procedural, name, asset.mass, stand_in_for=stand, note=asset.note)
    found = db.find_scan(entry)
    if found is None:
        searched = ", ".join(lbl for lbl, _ in db._roots()) + ", user cache, download"
        if source == "scan" or asset is None or asset.procedural is None:
            raise FileNotFoundError(
                f"scan {entry.path} for object {name!r} not found (searched {searched})"
                + ("" if source == "scan" else "; no procedural stand-in exists")
            )
        return procedural_object(asset.procedural, name, asset.mass,
                                 stand_in_for=f"{entry.path}: scan not found, searched {searched}", note=asset.note)
    path, where = found
    return load_scan_file(
        path, name, mass=asset.mass if asset else None,
        down_hint=asset.down_hint if asset else (0.0, -1.0, 0.0), expected_sha256=entry.sha256,
        source=f"scan:{entry.path} ({where})", note=asset.note if asset else "",
    )


def load_object(name: str, source: str = "auto") -> KitchenObject:
    """Load an object by the deliverable's name or a scan's file stem.

    source: ``"auto"`` (scan if found, else procedural stand-in with a warning), ``"scan"``
    (error if not found), ``"procedural"`` (the procedural version, flagged as a stand-in when
    it replaces a scan). Returns a fresh copy (the mesh may be modified by the caller).
    """
    obj = _load_cached(str(name), source)
    if obj.is_stand_in:
        warnings.warn(f"object {name!r} is a procedural stand-in: {obj.source}", StandInWarning, stacklevel=2)
    from dataclasses import replace

    return replace(obj, mesh=obj.mesh.copy())
