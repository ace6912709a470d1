"""Batches of A.1 grasp trials, shared by the chapters that simulate SoftHand grasps (A.1, A.2).

A trial's input is a plain dict: the object's name, the palm contact frame's pose in the
object frame (``softhand_grasping.trial``), the physics (``PhysicsParams.to_dict()``) and the
caller's labels (stage, point, rotation, ...). Its ``key`` hashes all of that, so a resumed
batch (``sim.batch.run_batch``) recognises a trial whatever order the inputs come in.
"""
from __future__ import annotations

import hashlib
import json
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["trial_key", "trial_input", "run_trials", "is_stable", "is_known_object", "OBJECT_NAME", "OBJECT_NAMES",
           "NONEMPTY_OBJECT_NAMES"]

#: Range texts of the chapters' object-name parameters (``core.interface.param``).
OBJECT_NAME = "a known object name (pacman_lab.objects.known_names())"
OBJECT_NAMES = "a tuple of known object names (pacman_lab.objects.known_names())"
NONEMPTY_OBJECT_NAMES = "a non-empty " + OBJECT_NAMES[2:]


def is_known_object(name: Any) -> bool:
    """``name`` is one of ``pacman_lab.objects.known_names()`` (a Params range check)."""
    from pacman_lab.objects import known_names

    return isinstance(name, str) and name in known_names()


def trial_key(d: dict) -> str:
    """16 hex digits of sha256 over the canonical JSON of ``d`` (floats for numpy scalars)."""
    blob = json.dumps(d, sort_keys=True, separators=(",", ":"), default=float)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def trial_input(obj: str, palm_pose: np.ndarray, physics: Any, **labels) -> dict:
    """One trial's input: ``palm_pose`` (4x4, rounded to 1e-9 so reruns hash alike), ``physics``
    (a ``PhysicsParams``) and ``labels``, with its ``key``."""
    d = {"object": obj, "palm_pose": np.round(np.asarray(palm_pose, float), 9).tolist(),
         "physics": physics.to_dict(), **labels}
    d["key"] = trial_key(d)
    return d


def run_trials(inputs: list[dict], out: Path | None, name: str, workers: int, progress: bool) -> list[dict]:
    """Run ``inputs`` through the A.1 trial (``softhand_grasping.trial.grasp_trial``) in
    ``workers`` processes; the resumable cache is ``out/<name>.jsonl`` (a temporary one when
    ``out`` is None). Returns the batch runner's records, in input order."""
    from pacman_lab.sim.batch import run_batch
    from pacman_lab.softhand_grasping.trial import grasp_trial

    if not inputs:
        return []
    if out is None:
        with tempfile.TemporaryDirectory() as tmp:
            return run_batch(grasp_trial, inputs, Path(tmp) / f"{name}.jsonl", workers=workers, desc=name,
                             progress=progress)
    Path(out).mkdir(parents=True, exist_ok=True)
    return run_batch(grasp_trial, inputs, Path(out) / f"{name}.jsonl", workers=workers, desc=name, progress=progress)


def is_stable(r: dict) -> bool:
    """The trial ran and held the object (A.1 Sec. V's stability criterion)."""
    return r.get("status") == "ok" and r.get("outcome") == "stable"
