"""Where things live: the repository, its assets, the shared reference folder, caches.

Every path is derived from the location of this file or from an environment variable, so
nothing in the repository names a machine path.
"""
from __future__ import annotations

import os
from pathlib import Path

#: The checkout this package runs from (an editable install; see the README).
REPO_ROOT = Path(__file__).resolve().parents[2]
#: Small fixed data and generated models (URDFs, cached decompositions).
ASSETS = REPO_ROOT / "assets"
#: Notebooks, one per chapter.
NOTEBOOKS = REPO_ROOT / "notebooks"


def shared_dir() -> Path:
    """The read-only ``shared`` folder beside the checkout (``../shared``), if any."""
    return REPO_ROOT.parent / "shared"


def cache_dir() -> Path:
    """User cache for downloads and convex decompositions.

    ``$PACMAN_LAB_CACHE`` if set, else ``$XDG_CACHE_HOME/pacman-lab`` or ``~/.cache/pacman-lab``.
    """
    env = os.environ.get("PACMAN_LAB_CACHE")
    if env:
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg).expanduser() if xdg else Path.home() / ".cache"
    return base / "pacman-lab"
