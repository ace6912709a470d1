"""Figures of chapter A.2: Fig. 2 (decompositions for three t), Fig. 8 ((x_t, alpha_t) plane of
the kettle), Table I as bars, and Fig. 9 as a meshcat static scene."""
from __future__ import annotations

import numpy as np

from .mvbb import OrientedBox

_EDGES = [(0, 1), (0, 2), (0, 4), (1, 3), (1, 5), (2, 3), (2, 6), (3, 7), (4, 5), (4, 6), (5, 7), (6, 7)]


def _plt():
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
        try:
            matplotlib.use("Agg")
        except Exception:
            pass
    import matplotlib.pyplot as plt

    return plt


def _box(d: dict) -> OrientedBox:
    return OrientedBox(np.asarray(d["center"]), np.asarray(d["axes"]), np.asarray(d["extents"]))


def draw_box(ax, box: OrientedBox, color, lw=1.0):
    c = box.corners()
    for i, j in _EDGES:
        ax.plot(*zip(c[i], c[j]), color=color, lw=lw)


def fig2(results):
    """Decompositions of the Fig. 2 objects for the three values of t (boxes over the cloud)."""
    plt = _plt()
    objs = list(results.fig2)
    ts = list(results.params.fig2_t)
    fig = plt.figure(figsize=(3.2 * len(ts), 3.0 * len(objs)))
    cmap = plt.get_cmap("tab10")
    for r, obj in enumerate(objs):
        pts = np.asarray(results.fig2[obj]["points"])
        for c, t in enumerate(ts):
            ax = fig.add_subplot(len(objs), len(ts), r * len(ts) + c + 1, projection="3d")
            ax.scatter(*pts.T, s=0.3, c="0.6", alpha=0.5)
            leaves = results.fig2[obj][str(t)]["leaves"]
            for k, lf in enumerate(leaves):
                draw_box(ax, _box(lf), cmap(k % 10))
            ax.set_title(f"{obj}, t = {t}: {len(leaves)} boxes", fontsize=9)
            lo, hi = pts.min(0), pts.max(0)
            m = (hi - lo).max() / 2
            mid = (hi + lo) / 2
            ax.set_xlim(mid[0] - m, mid[0] + m)
            ax.set_ylim(mid[1] - m, mid[1] + m)
            ax.set_zlim(mid[2] - m, mid[2] + m)
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_zticks([])
    fig.suptitle("A.2 Fig. 2 analogue: MVBB decompositions for three values of t")
    fig.tight_layout()
    return fig


def fig8(results, obj: str = "kettle"):
    """The (x_t, alpha_t) plane of each box of ``obj``: stable green, failed red (A.2 Fig. 8)."""
    plt = _plt()
    recs = [r for r in results.records if r["inputs"]["object"] == obj and r["inputs"]["method"] == "mvbb"
            and r["inputs"]["cloud"] == "full"]
    ranks = sorted({r["inputs"]["rank"] for r in recs})
    n = max(1, len(ranks))
    fig, axes = plt.subplots(1, n, figsize=(3.2 * n, 3.0), squeeze=False)
    cands = results.objects[obj]["candidates"]
    for ax, rank in zip(axes[0], ranks or [0]):
        rs = [r for r in recs if r["inputs"]["rank"] == rank]
        for ok, col in ((True, "tab:green"), (False, "tab:red")):
            sel = [r for r in rs if (r.get("outcome") == "stable") == ok]
            ax.scatter([1000 * r["inputs"]["x_t"] for r in sel], [np.degrees(r["inputs"]["alpha_t"]) for r in sel],
                       c=col, s=18, label="stable" if ok else "failed")
        if rank < len(cands):
            c = cands[rank]
            x0, x1 = (1000 * v for v in c["x_range"])
            a0, a1 = (np.degrees(v) for v in c["alpha_range"])
            ax.add_patch(plt.Rectangle((x0, a0), x1 - x0, a1 - a0, fill=False, ls="--", color="0.5"))
            ax.set_title(f"{obj}, box {rank + 1} (leaf {c['box_index']})", fontsize=9)
        ax.set_xlabel("x_t (mm)")
        ax.set_ylabel("alpha_t (deg)")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("A.2 Fig. 8 analogue: pose variations, stable (green) and failed (red)")
    fig.tight_layout()
    return fig


def table1_bars(results):
    from pacman_lab.core.paper_values import A2

    plt = _plt()
    sh = results.shares()
    objs = list(results.params.objects)
    x = np.arange(len(objs))
    fig, ax = plt.subplots(figsize=(1.6 * len(objs) + 2, 3.2))
    series = [("A.1 ours", [sh[o]["a1"]["share"] for o in objs], "tab:orange", None),
              ("A.1 paper", [A2["table1"][o]["old_method"].value if o in A2["table1"] else np.nan for o in objs],
               "tab:orange", "//"),
              ("MVBB ours", [sh[o]["mvbb"]["share"] for o in objs], "tab:blue", None),
              ("MVBB paper", [A2["table1"][o]["mvbb_method"].value if o in A2["table1"] else np.nan for o in objs],
               "tab:blue", "//"),
              ("MVBB partial view", [sh[o]["mvbb_partial"]["share"] for o in objs], "tab:green", None)]
    w = 0.16
    for k, (lab, vals, col, hatch) in enumerate(series):
        v = [np.nan if a is None else a for a in vals]
        ax.bar(x + (k - 2) * w, v, w, label=lab, color=col, hatch=hatch, alpha=0.5 if hatch else 0.9)
    ax.set_xticks(x, objs)
    ax.set_ylabel("stable grasps (%)")
    ax.set_ylim(0, 105)
    ax.legend(fontsize=7, ncol=3)
    ax.set_title("A.2 Table I: stable-grasp share")
    fig.tight_layout()
    return fig


def fig9_html(results, obj: str = "kettle") -> str | None:
    """Fig. 9 analogue: the object, its decomposition (boxes), the selected (outermost) box in
    red, the candidate hand frames and one final grasp (the first stable candidate, hand
    collision boxes in their final posture, object at its final pose)."""
    from pacman_lab.viz import StaticScene

    from pacman_lab.objects import load_object_quietly

    o = results.objects[obj]
    ko = load_object_quietly(obj)
    sc = StaticScene()
    sc.add_trimesh("a_object/mesh", ko.mesh, color=(0.75, 0.72, 0.68), opacity=0.5)
    sel = o["order"][0] if o["order"] else None
    for k, lf in enumerate(o["tree"]["leaves"]):
        b = _box(lf)
        red = k == sel
        sc.add_box(f"b_boxes/box{k:02d}", b.extents, color=(0.9, 0.1, 0.1) if red else (0.3, 0.5, 0.9),
                   opacity=0.6 if red else 0.25, T=b.transform)
    for c in o["candidates"]:
        for r in [r for r in results.records if r["inputs"]["object"] == obj and r["inputs"]["method"] == "mvbb"
                  and r["inputs"]["cloud"] == "full" and r["inputs"]["box"] == c["box_index"]]:
            sc.add_frame(f"c_candidates/{r['key']}", np.asarray(r["inputs"]["palm_pose"]), length=0.03)
    stable = [r for r in results.records if r["inputs"]["object"] == obj and r["inputs"]["method"] == "mvbb"
              and r.get("outcome") == "stable"]
    if stable:
        r = stable[0]
        off = np.eye(4)
        off[0, 3] = 0.45  # the final grasp beside the planning scene
        sc.add_trimesh("d_final/object", ko.mesh, color=(0.55, 0.55, 0.8),
                       T=off @ np.asarray(r["metrics"]["object_pose_final"]))
        try:
            from pacman_lab.softhand_grasping.trial import hand_boxes

            for i, (T, half) in enumerate(hand_boxes(np.asarray(r["metrics"]["root_pose"]), r["metrics"]["q_final"])):
                sc.add_box(f"d_final/hand/{i:02d}", 2 * np.asarray(half), color=(0.87, 0.6, 0.33), T=off @ T)
        except ImportError:
            pass
    return sc.to_html(f"A.2 Fig. 9 analogue: {obj}")
