"""matplotlib helpers for the recurring plots of the chapters.

* ``pose_scatter``: hand poses (positions and frame axes) over a mesh projection, e.g. the
  candidate grasp poses around an object (A.2 Fig. 5-6, A.1 Fig. 9).
* ``time_series``: signals against time with bounds (joint angles and limits, A.1 Fig. 7).
* ``bar_comparison``: our numbers beside the paper's (A.2 Table I style).
* ``offline_jshtml``: a matplotlib animation's HTML player with no network access.

Every function takes an optional ``ax`` and returns the ``Figure``; nothing is shown or saved.
"""
from __future__ import annotations

import re

import numpy as np

__all__ = ["pose_scatter", "time_series", "bar_comparison", "mesh_projection", "offline_jshtml"]

_AX = {"x": 0, "y": 1, "z": 2}


def _fig_ax(ax, figsize=(5, 4)):
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    return ax.figure, ax


def mesh_projection(ax, mesh, plane: str = "xz", color="0.8", max_faces: int = 6000):
    """Fill the mesh's triangles projected on ``plane`` (e.g. ``"xz"``): its silhouette."""
    from matplotlib.collections import PolyCollection

    i, j = _AX[plane[0]], _AX[plane[1]]
    tri = np.asarray(mesh.triangles)
    if len(tri) > max_faces:
        tri = tri[np.random.default_rng(0).choice(len(tri), max_faces, replace=False)]
    ax.add_collection(PolyCollection(tri[:, :, [i, j]], facecolors=color, edgecolors="none", zorder=0))
    ax.autoscale_view()


def pose_scatter(mesh, poses, plane: str = "xz", ax=None, values=None, axis_length: float = 0.02,
                 title: str = "", cmap: str = "viridis", value_label: str = ""):
    """Poses (N, 4, 4) over a projection of ``mesh``: positions coloured by ``values`` (e.g.
    success), their x (red) and z (blue) axes as short segments."""
    from matplotlib.collections import LineCollection

    fig, ax = _fig_ax(ax)
    i, j = _AX[plane[0]], _AX[plane[1]]
    if mesh is not None:
        mesh_projection(ax, mesh, plane)
    T = np.asarray(poses, dtype=float).reshape(-1, 4, 4)
    p = T[:, :3, 3]
    for col, c in ((0, "tab:red"), (2, "tab:blue")):
        q = p + axis_length * T[:, :3, col]
        ax.add_collection(LineCollection(np.stack([p[:, [i, j]], q[:, [i, j]]], axis=1), colors=c, linewidths=0.8))
    sc = ax.scatter(p[:, i], p[:, j], c=values if values is not None else "k", s=12, cmap=cmap, zorder=3)
    if values is not None:
        fig.colorbar(sc, ax=ax, label=value_label)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{plane[0]} [m]")
    ax.set_ylabel(f"{plane[1]} [m]")
    if title:
        ax.set_title(title)
    ax.autoscale_view()
    return fig


def time_series(t, series: dict, bounds: dict | None = None, ax=None, ylabel: str = "", title: str = "",
                xlabel: str = "t [s]"):
    """Lines ``series[name]`` against ``t``; ``bounds[name] = (lo, hi)`` drawn dashed in the same colour."""
    fig, ax = _fig_ax(ax, (6, 3.5))
    t = np.asarray(t, dtype=float)
    for k, (name, y) in enumerate(series.items()):
        (line,) = ax.plot(t, np.asarray(y, dtype=float), label=name, lw=1.2)
        if bounds and name in bounds:
            for b in bounds[name]:
                if b is not None:
                    ax.axhline(b, color=line.get_color(), ls="--", lw=0.8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    if len(series) <= 12:
        ax.legend(fontsize=7, ncol=2 if len(series) > 6 else 1)
    ax.grid(alpha=0.3)
    return fig


def bar_comparison(labels, ours, paper, ax=None, ylabel: str = "", title: str = "", ours_err=None,
                   names=("ours", "paper")):
    """Grouped bars, ours beside the paper's, per label. ``None`` in ``paper`` leaves a gap."""
    fig, ax = _fig_ax(ax, (6, 3.5))
    x = np.arange(len(labels))
    w = 0.38
    ours = np.asarray(ours, dtype=float)
    pap = np.array([np.nan if v is None else float(v) for v in paper])
    ax.bar(x - w / 2, ours, w, yerr=ours_err, label=names[0], color="tab:blue", capsize=3)
    ax.bar(x + w / 2, pap, w, label=names[1], color="tab:gray")
    for xi, v in zip(x, ours):
        if np.isfinite(v):
            ax.text(xi - w / 2, v, f"{v:.3g}", ha="center", va="bottom", fontsize=7)
    for xi, v in zip(x, pap):
        if np.isfinite(v):
            ax.text(xi + w / 2, v, f"{v:.3g}", ha="center", va="bottom", fontsize=7)
    ax.set_xticks(x)
    ax.set_xticklabels(labels)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.legend(fontsize=8)
    return fig


def notebook_figures(results) -> dict:
    """``results.figures()`` detached from pyplot, for notebooks.

    Chapter figures are made with pyplot; in a notebook the inline backend would show every
    figure of a cell at its end, so a cell that builds them all and a later cell that shows one
    would show each twice. Closed figures still display as a cell's value or via ``display``.
    """
    import matplotlib.pyplot as plt

    figs = results.figures()
    for fig in figs.values():
        plt.close(fig)
    return figs


# matplotlib's player draws its buttons with Font Awesome from a CDN, which an offline reader
# cannot reach (the buttons come out blank): the same buttons with plain characters instead
_FA_LINK = re.compile(r'<link rel="stylesheet"\s+href="https://[^"]*font-awesome[^"]*">\s*')
_FA_ICONS = {"fa fa-minus": "\u2212", "fa fa-fast-backward": "|\u25c0\u25c0", "fa fa-step-backward": "|\u25c0",
             "fa fa-play fa-flip-horizontal": "\u25c0", "fa fa-pause": "||", "fa fa-play": "\u25b6",
             "fa fa-step-forward": "\u25b6|", "fa fa-fast-forward": "\u25b6\u25b6|", "fa fa-plus": "+"}


def offline_jshtml(html: str) -> str:
    """``Animation.to_jshtml`` output that needs no network: no CDN stylesheet, text buttons."""
    html = _FA_LINK.sub("", html)
    return re.sub(r'<i class="(fa [^"]+)"></i>', lambda m: _FA_ICONS.get(m.group(1), m.group(0)), html)
