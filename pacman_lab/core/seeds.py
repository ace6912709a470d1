"""Fixed seeds and derived random streams.

Every random choice in pacman-lab flows from one integer seed per chapter run. Independent
streams for sub-tasks (one per object, per trial, per worker) are derived with numpy's
``SeedSequence`` from the seed plus string or integer keys, so results do not depend on the
order in which work is scheduled across processes.
"""
from __future__ import annotations

import hashlib

import numpy as np

#: The seed used when none is given (the deliverable's year and month).
DEFAULT_SEED = 201502


def _key_to_int(key: object) -> int:
    if isinstance(key, (int, np.integer)) and not isinstance(key, bool):
        if key < 0:
            raise ValueError(f"seed keys must be non-negative integers or strings, got {key!r}")
        return int(key)
    if isinstance(key, str):
        return int.from_bytes(hashlib.sha256(key.encode()).digest()[:8], "little")
    raise TypeError(f"seed keys must be non-negative integers or strings, got {type(key).__name__}")


def seed_sequence(seed: int, *keys: object) -> np.random.SeedSequence:
    """A ``SeedSequence`` for ``seed`` and a path of keys (e.g. ``(seed, "cup", 17)``)."""
    return np.random.SeedSequence([_key_to_int(seed), *(_key_to_int(k) for k in keys)])


def rng(seed: int = DEFAULT_SEED, *keys: object) -> np.random.Generator:
    """A ``numpy`` generator for ``seed`` and keys: the same arguments give the same stream."""
    return np.random.default_rng(seed_sequence(seed, *keys))


def derived_seed(seed: int, *keys: object) -> int:
    """A 32-bit integer seed for libraries that want an ``int`` (PhysX, OMPL)."""
    return int(seed_sequence(seed, *keys).generate_state(1, dtype=np.uint32)[0])
