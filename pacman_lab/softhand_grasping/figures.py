"""Figures of chapter A.1: Fig. 7 (free closure), Fig. 9 (cup: palm frames green/red), the
torque curve, the sensitivity grid, and a meshcat gallery of stable grasps (Fig. 8/12)."""

from __future__ import annotations

import numpy as np

__all__ = ["free_closure_figure", "torque_curve_figure", "fig9", "sensitivity_figure", "gallery_html"]


def _plt():
    import matplotlib

    if matplotlib.get_backend().lower() not in ("agg",) and not matplotlib.is_interactive():
        pass
    import matplotlib.pyplot as plt

    return plt


def free_closure_figure(fc: dict, physics):
    """A.1 Fig. 7 analogue: the 19 primary joint angles against time and q* (dashed)."""
    plt = _plt()
    t, q, qs = np.asarray(fc["t"]), np.asarray(fc["q"]), np.asarray(fc["q_star"])
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for i, n in enumerate(fc["primary_names"]):
        ax[0].plot(t, np.rad2deg(q[:, i]), lw=1, label=n if i % 1 == 0 else None)
        ax[0].axhline(np.rad2deg(qs[i]), ls=":", lw=0.6, color="k")
    ax[0].set_xlabel("t (s)")
    ax[0].set_ylabel("joint angle (deg)")
    ax[0].set_title("Free closure (A.1 Fig. 7): q(t); dotted: q* = E^-1 R^T eta")
    ax[0].legend(fontsize=6, ncol=2)
    ax[1].bar(range(len(qs)), np.rad2deg(q[-1]), label="final")
    ax[1].plot(range(len(qs)), np.rad2deg(qs), "k_", ms=14, label="q*")
    ax[1].set_xticks(range(len(qs)))
    ax[1].set_xticklabels(fc["primary_names"], rotation=90, fontsize=7)
    ax[1].set_ylabel("deg")
    ax[1].set_title("final posture vs q*")
    ax[1].legend()
    fig.tight_layout()
    return fig


def torque_curve_figure(physics):
    plt = _plt()
    t, eta = physics.torque_curve()
    fig, ax = plt.subplots(figsize=(5, 3))
    ax.plot(t, eta)
    ax.axvline(physics.phase1, ls="--", color="gray")
    ax.text(physics.phase1, 0.1 * max(eta.max(), 1e-9), " support removed", fontsize=8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("motor torque eta (Nm)")
    ax.set_title("The one torque-time curve of every trial")
    fig.tight_layout()
    return fig


def fig9(results, obj: str):
    """A.1 Fig. 9 analogue: mesh points (grey), palm origins with their normals, green stable /
    red not, after the first n_points x n_rot trials and after all trials of ``obj``."""
    plt = _plt()
    m = results.meshes[obj]
    pts = np.asarray(m["points"])
    sub = pts[:: max(1, len(pts) // 3000)]
    stage1 = results._recs("points", obj)
    allr = stage1 + results._recs("cloud", obj)
    fig = plt.figure(figsize=(12, 4))
    for k, (title, recs) in enumerate([("mesh points", []), (f"after the first {len(stage1)} trials", stage1),
                                       (f"after all {len(allr)} trials", allr)]):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        ax.scatter(*sub.T, s=0.5, c="0.7")
        for r in recs:
            if r.get("outcome") == "interpenetration":
                continue
            T = np.asarray(r["inputs"]["palm_pose"])
            col = "g" if r.get("outcome") == "stable" else "r"
            o, z = T[:3, 3], T[:3, 2]
            ax.plot(*np.c_[o, o - 0.02 * z], color=col, lw=0.8)
            ax.scatter(*o, color=col, s=4)
        ax.set_title(title, fontsize=9)
        ax.set_box_aspect(np.ptp(pts, axis=0) + 1e-3)
        ax.set_axis_off()
    fig.suptitle(f"{obj}: palm frames, green = stable grasp, red = not (A.1 Fig. 9)")
    return fig


def sensitivity_figure(sens: dict, obj: str):
    plt = _plt()
    mus = sorted({v["friction"] for v in sens.values()})
    etas = sorted({v["eta"] for v in sens.values()})
    Z = np.full((len(mus), len(etas)), np.nan)
    for v in sens.values():
        if v["stable_share"] is not None:
            Z[mus.index(v["friction"]), etas.index(v["eta"])] = 100 * v["stable_share"]
    fig, ax = plt.subplots(figsize=(4.5, 3.5))
    im = ax.imshow(Z, origin="lower", cmap="viridis", vmin=0, vmax=max(1.0, np.nanmax(Z) if np.isfinite(Z).any() else 1))
    ax.set_xticks(range(len(etas)))
    ax.set_xticklabels([f"{e:g}" for e in etas])
    ax.set_yticks(range(len(mus)))
    ax.set_yticklabels([f"{m:g}" for m in mus])
    ax.set_xlabel("eta_max (Nm)")
    ax.set_ylabel("friction")
    for i in range(len(mus)):
        for j in range(len(etas)):
            if np.isfinite(Z[i, j]):
                ax.text(j, i, f"{Z[i, j]:.0f}%", ha="center", va="center", color="w")
    fig.colorbar(im, ax=ax, label="stable share (%)")
    ax.set_title(f"Sensitivity on the {obj}")
    fig.tight_layout()
    return fig


def gallery_html(results, max_grasps: int = 6) -> str | None:
    """Self-contained meshcat HTML: up to ``max_grasps`` stable grasps per object side by side
    (object mesh and the hand's collision boxes in the final posture)."""
    stable = [r for r in results.records if r.get("outcome") == "stable" and r["inputs"]["stage"] in ("points", "cloud")]
    if not stable:
        return None
    from pacman_lab.objects import load_object
    from pacman_lab.viz import StaticScene

    from .trial import hand_boxes

    picked: dict[str, list] = {}
    for r in stable:
        lst = picked.setdefault(r["inputs"]["object"], [])
        if len(lst) < max_grasps:
            lst.append(r)
    sc = StaticScene()
    for row, (obj, rs) in enumerate(picked.items()):
        mesh = load_object(obj).mesh
        for k, r in enumerate(rs):
            off = np.eye(4)
            off[:3, 3] = (0.35 * k, 0.35 * row, 0.0)
            name = f"{obj}_{k}"
            sc.add_mesh(f"{name}/object", mesh.vertices, mesh.faces, color=(0.55, 0.55, 0.8),
                        T=off @ np.asarray(r["metrics"]["object_pose_final"]))
            for i, (T, half) in enumerate(hand_boxes(np.asarray(r["metrics"]["root_pose"]), r["metrics"]["q_final"])):
                sc.add_box(f"{name}/hand/{i}", 2 * np.asarray(half), color=(0.85, 0.6, 0.35), T=off @ T)
    sc.set_camera(eye=(0.35 * max(len(v) for v in picked.values()) / 2, -0.8, 0.6),
                  target=(0.35 * max(len(v) for v in picked.values()) / 2 - 0.17, 0.35 * (len(picked) - 1) / 2, 0.05))
    return sc.to_html(title="A.1 stable grasps (Fig. 8/12 analogue)")
