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
0.40 (a full 7 x 12 cm can).

Other scans: an areal density times the scanned area (:data:`AREAL_DENSITY`), by the material
the database path names. The scans cover outer and (part of) inner surfaces, so the density is
per scanned m^2, not per wall: ceramic 6.0 kg/m^2 is what the two declared ceramic items give
(mug 0.30 kg / 0.0488 m^2 = 6.1, plate 0.55 kg / 0.0909 m^2 = 6.05), and puts the other
ceramic mugs at 0.24-0.30 kg; plastic 1.8 kg/m^2 (2 mm of polypropylene, 0.9 g/cm^3) puts the
plastic mugs at 0.04-0.05 kg, where the old single 4.8 kg/m^2 made them 0.11-0.14 kg, about
3x; a path naming no material keeps 4.8 kg/m^2 (2 mm at 2.4 g/cm^3, or 0.6 mm of steel), an
assumption ``KitchenObject.mass_source`` states.
"""
from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import database as db
from .decomposition import DEFAULT_PARAMS, CoacdParams, decompose, hull_parts, scan_key
from .frames import BaseFrameWarning, ObjectFrame, _check_hint, find_object_frame
from .mass import MassProperties, check_mass, shell_mass_properties, solid_mass_properties, voxel_volume
from .procedural import BUILDERS

__all__ = [
    "KitchenObject", "load_object", "load_scan_file", "known_names", "OBJECTS", "StandInWarning",
    "UnknownObjectError", "procedural_object", "BaseFrameWarning", "AREAL_DENSITY", "SIZE_RANGE",
    "default_mass", "load_object_quietly",
]

#: kg per scanned m^2 for scans without a declared mass, by the material word in the database path
#: (see the module docstring for where the numbers come from); None: no material named.
AREAL_DENSITY: dict[str | None, tuple[float, str]] = {
    "ceramic": (6.0, "ceramic, calibrated on the declared mug and plate"),
    "plastic": (1.8, "plastic: 2 mm of polypropylene at 0.9 g/cm^3"),
    "metal": (4.8, "metal: 0.6 mm of steel at 7.9 g/cm^3"),
    None: (4.8, "material unknown: assumed 2 mm of ceramic at 2.4 g/cm^3"),
}

#: Largest extent (m) a loaded scan may have: kitchenware is 1 cm to 1 m. Outside it the scale is
#: almost surely wrong (a millimetre file read as metres is a 200 m plate and a 2 TB voxel fill).
SIZE_RANGE = (0.01, 1.0)

#: Usual file units, for the hint when a size is implausible.
_UNITS = (("1e-3", "millimetres"), ("1e-2", "centimetres"), ("1", "metres"), ("0.0254", "inches"))


class StandInWarning(UserWarning):
    """A procedural stand-in replaces a scan that could not be found."""


class UnknownObjectError(ValueError):
    pass


def default_mass(path: Path, area: float) -> tuple[float, str]:
    """Mass (kg) of a scan without a declared mass and a sentence saying how it was estimated."""
    where = "/".join(Path(path).parts[-2:]).lower()  # database folder and file name
    material = next((m for m in ("ceramic", "plastic", "metal") if m in where), None)
    rho, why = AREAL_DENSITY[material]
    return rho * area, f"estimated: {rho:g} kg/m^2 ({why}) x scanned area {area:.4f} m^2"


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
    frame: ObjectFrame | None = None  # scans: the frame found, with its support ratio and tilt (frames)
    mass_source: str = "declared"  # "declared", "given" or how the mass was estimated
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


def _check_scale(scale, path: Path) -> float:
    try:
        f = float(scale)
    except (TypeError, ValueError):
        f = float("nan")
    if isinstance(scale, bool) or not np.isfinite(f) or f <= 0:
        raise ValueError(f"scale for {path} must be a positive finite number (file units to metres, "
                         f"1e-3 for millimetres), got {scale!r}")
    return f


def _check_size_range(size_range, path: Path) -> None:
    try:
        lo, hi = (float(x) for x in size_range)
        ok = 0 < lo < hi < math.inf
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ValueError(f"size_range for {path} must be (lo, hi) in metres with 0 < lo < hi, got {size_range!r}")


def _check_size(raw, path: Path, scale: float, size_range) -> None:
    lo, hi = size_range
    raw_ext = float(raw.extents.max())
    size = raw_ext * scale
    if lo <= size <= hi:
        return
    fits = [f"scale={s} if the file is in {unit} ({raw_ext * float(s):.3g} m)" for s, unit in _UNITS
            if lo <= raw_ext * float(s) <= hi and float(s) != scale]
    fix = ("pass " + " or ".join(fits)) if fits else "no usual unit (m, cm, mm, in) gives a plausible size"
    raise db.ObjectDataError(
        f"{path} would be {size:.3g} m across at scale={scale:g} (largest extent {raw_ext:.4g} in file "
        f"units); a kitchen object is {lo:g} to {hi:g} m: {fix}, or size_range=(lo, hi) to load it anyway"
    )


def frame_warning(obj: "KitchenObject", stacklevel: int = 2) -> None:
    """Issue a :class:`BaseFrameWarning` if the frame found on ``obj``'s scan is doubtful."""
    problem = obj.frame.problem() if obj.frame is not None else None
    if problem:
        T = obj.frame
        warnings.warn(f"object {obj.name!r} ({obj.source}): the base found may be wrong: {problem} "
                      f"(support ratio {T.support_ratio:.2f}, tilt {T.base_tilt_deg:.0f} deg; see KitchenObject.frame "
                      f"or give another down_hint)",
                      BaseFrameWarning, stacklevel=stacklevel + 1)


def load_scan_file(path: Path, name: str | None = None, *, mass: float | None = None,
                   down_hint=(0.0, -1.0, 0.0), expected_sha256: str | None = None,
                   scale: float = 1e-3, source: str | None = None, note: str = "",
                   size_range: tuple[float, float] = SIZE_RANGE, warn: bool = True) -> KitchenObject:
    """Load a scan (STL, OBJ or PLY; millimetres by default) into its object frame.

    Raises ValueError (bad ``scale``, ``mass`` or ``down_hint``), FileNotFoundError (missing
    file), ``ObjectDataError`` (unsupported format, corrupt file, NaN vertices, zero volume,
    sha256 mismatch, a size outside ``size_range`` in metres: a wrong ``scale``) with messages
    naming the file. Issues a :class:`BaseFrameWarning` (unless ``warn=False``) when the base
    found is poorly supported or far from ``down_hint`` (see ``frames``).
    """
    path = Path(path)
    name = name or path.stem
    scale = _check_scale(scale, path)
    _check_size_range(size_range, path)
    if mass is not None:
        mass = check_mass(mass, f"{name} ({path})")
    try:
        _check_hint(down_hint)
    except ValueError as exc:
        raise ValueError(f"{exc} (loading {path})") from None
    if not path.is_file():
        raise FileNotFoundError(f"mesh file not found: {path}")
    sha = db.sha256_file(path)
    if expected_sha256 is not None and sha != expected_sha256:
        raise db.ObjectDataError(f"sha256 mismatch for {name} at {path}: expected {expected_sha256}, got {sha}")
    raw = db.read_mesh(path)
    _check_size(raw, path, scale, size_range)  # before the frame search and the voxel fill
    raw.apply_scale(scale)  # scan units -> metres (scan axes kept; the frame fixes y up)
    frame = find_object_frame(raw.vertices, down_hint)
    mesh = raw.copy()
    mesh.apply_transform(frame.T)
    if mass is None:
        mass, mass_source = default_mass(path, float(mesh.area))
    else:
        mass_source = "given"
    mp = shell_mass_properties(mesh.vertices, mesh.faces, mass)
    vol = voxel_volume(mesh, pitch=0.002)
    if vol <= 0:
        raise db.ObjectDataError(f"mesh {path} has zero volume after voxel filling")
    obj = KitchenObject(
        name=name, mesh=mesh, mass_properties=mp, source=source or f"scan:{path.name}",
        is_stand_in=False, volume=vol, volume_method="voxel fill (surface voxels + enclosed cavities)",
        sha256=sha, scan_to_object=frame.T, feature=frame.feature, note=note,
        decomposition_key=scan_key(sha, scale), frame=frame, mass_source=mass_source, _scan_mesh_m=raw,
    )
    if warn:
        frame_warning(obj)
    return obj


def procedural_object(builder: str, name: str | None = None, mass: float | None = None,
                      stand_in_for: str | None = None, note: str = "") -> KitchenObject:
    """A procedural object (see ``procedural``); ``stand_in_for`` flags it as replacing a scan."""
    import trimesh

    if builder not in BUILDERS:
        raise ValueError(f"unknown procedural object {builder!r}; known: {', '.join(BUILDERS)}")
    parts = BUILDERS[builder]()
    if mass is None:
        mass = OBJECTS[builder].mass if builder in OBJECTS else 0.3
    mass = check_mass(mass, f"procedural {builder}")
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
    obj = load_scan_file(
        path, name, mass=asset.mass if asset else None,
        down_hint=asset.down_hint if asset else (0.0, -1.0, 0.0), expected_sha256=entry.sha256,
        source=f"scan:{entry.path} ({where})", note=asset.note if asset else "", warn=False,
    )
    if asset is not None:
        obj.mass_source = "declared"
    return obj


def load_object(name: str, source: str = "auto") -> KitchenObject:
    """Load an object by the deliverable's name or a scan's file stem.

    source: ``"auto"`` (scan if found, else procedural stand-in with a warning), ``"scan"``
    (error if not found), ``"procedural"`` (the procedural version, flagged as a stand-in when
    it replaces a scan). Returns a fresh copy (the mesh may be modified by the caller).
    """
    obj = _load_cached(str(name), source)
    if obj.is_stand_in:
        warnings.warn(f"object {name!r} is a procedural stand-in: {obj.source}", StandInWarning, stacklevel=2)
    frame_warning(obj)  # every call, like the stand-in warning (the load is cached)
    from dataclasses import replace

    return replace(obj, mesh=obj.mesh.copy())


def load_object_quietly(name: str, source: str = "auto") -> KitchenObject:
    """:func:`load_object` without the :class:`StandInWarning`, for callers that flag a stand-in
    themselves (through ``obj.is_stand_in``) in every result that uses it."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StandInWarning)
        return load_object(name, source)
