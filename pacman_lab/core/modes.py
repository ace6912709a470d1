"""Run modes: ``fast`` (tests, CI) and ``paper`` (the deliverable's parameters).

One code path serves both: a chapter's ``Params.fast()`` only shrinks counts and horizons of
``Params.paper()``. The mode comes from the ``PACMAN_LAB_MODE`` environment variable.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import TypeVar

from .paths import REPO_ROOT

MODES = ("fast", "paper")
ENV_VAR = "PACMAN_LAB_MODE"
OUT_VAR = "PACMAN_LAB_OUT"

P = TypeVar("P")


def check_mode(mode: str) -> str:
    """Return ``mode`` if it is a known mode, else raise a ``ValueError`` naming the choices."""
    if mode not in MODES:
        raise ValueError(f"unknown run mode {mode!r}: choose one of {', '.join(MODES)}")
    return mode


def current_mode(default: str = "fast") -> str:
    """The mode named by ``$PACMAN_LAB_MODE`` (``fast`` when unset)."""
    value = os.environ.get(ENV_VAR, "").strip().lower() or default
    if value not in MODES:
        raise ValueError(
            f"{ENV_VAR}={os.environ.get(ENV_VAR)!r} is not a run mode: choose one of {', '.join(MODES)}"
        )
    return value


def params_for(params_cls: type[P], mode: str | None = None) -> P:
    """``params_cls.fast()`` or ``params_cls.paper()`` for ``mode`` (default: the current mode)."""
    mode = check_mode(mode) if mode is not None else current_mode()
    return getattr(params_cls, mode)()


def output_dir(chapter: str, mode: str | None = None) -> Path:
    """Where a chapter's results, caches and exports go: ``$PACMAN_LAB_OUT/<mode>/<chapter>``.

    Defaults to ``results/`` in the repository. The folder is created.
    """
    mode = check_mode(mode) if mode is not None else current_mode()
    base = Path(os.environ[OUT_VAR]).expanduser() if os.environ.get(OUT_VAR) else REPO_ROOT / "results"
    out = base / mode / chapter
    out.mkdir(parents=True, exist_ok=True)
    return out
