"""Kitchen objects: PaCMan Object Database scans and procedural stand-ins in the A.2 Sec. III frame.

``load_object(name)`` is the entry point; see ``catalog`` for the name -> asset mapping and the
declared masses, ``database`` for the search order and hashes, ``frames`` for how the object
frame is found on a scan, ``mass`` for the mass-property routes, ``decomposition`` for the
cached convex decompositions, ``sapien_actor`` for building SAPIEN actors.
"""
from .catalog import (
    OBJECTS,
    KitchenObject,
    StandInWarning,
    UnknownObjectError,
    known_names,
    load_object,
    load_object_quietly,
    load_scan_file,
    procedural_object,
)
from .database import MANIFEST, ObjectDataError
from .decomposition import DEFAULT_PARAMS, CoacdParams, DecompositionCacheWarning
from .frames import BaseFrameWarning

__all__ = [
    "OBJECTS", "KitchenObject", "StandInWarning", "UnknownObjectError", "known_names", "load_object", "load_object_quietly",
    "load_scan_file", "procedural_object", "MANIFEST", "ObjectDataError", "DEFAULT_PARAMS", "CoacdParams",
    "DecompositionCacheWarning", "BaseFrameWarning",
]
