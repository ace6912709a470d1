"""Figures of chapter 07: scenario drawing, force plots and object trajectory (Fig. 3-8), animations."""
from __future__ import annotations

import numpy as np

from pacman_lab.viz.plots import offline_jshtml

from . import tasks as tk
from .models import Capsule, Disk


def _shape(task: str):
    if task == "capsule_gripper":
        return Capsule(**tk.GEOMETRY["capsule_gripper"]["capsule"])
    key = "disk_three" if task.startswith("disk_three") else "disk_env"
    return Disk(**tk.GEOMETRY[key]["disk"])


def _tip_radius(task: str) -> float:
    if task == "capsule_gripper":
        return tk.GEOMETRY["capsule_gripper"]["tip_radius"]
    return tk.GEOMETRY["disk_three" if task.startswith("disk_three") else "disk_env"]["finger_radius"]


def draw_environment(ax, task: str):
    """Edges (as drawn segments), workspace limits and boxes of the task."""
    if task.startswith("disk_env"):
        G = tk.GEOMETRY["disk_env"]
        s = np.linspace(0, 0.45, 2)
        a = np.radians(20)
        ax.plot(-s * np.cos(a), s * np.sin(a), "k-", lw=2)
        ax.plot(s * np.cos(a), s * np.sin(a), "k-", lw=2)
        ax.text(-0.2, 0.05, "e0")
        ax.text(0.2, 0.045, "e1")
        if task == "disk_env":
            for name, (lo, hi) in G["workspace_x"].items():
                c = "C0" if name == "H0" else "C1"
                for x in (lo, hi):
                    ax.axvline(x, color=c, ls=":", lw=1)
        ax.axvline(G["x_final"], color="0.5", ls="--", lw=0.8)
    elif task == "capsule_gripper":
        P = tk.GEOMETRY["capsule_gripper"]["polygon"]
        pts = np.array(list(P.values()) + [list(P.values())[0]])
        ax.plot(pts[:, 0], pts[:, 1], "k-", lw=2)
        for k, v in P.items():
            ax.text(v[0], v[1], k, fontsize=8)
    else:
        G = tk.GEOMETRY["disk_three"]
        home, _ = tk._three_finger_home(G, tk.PENALTY_HOMOTOPY[-1])
        hw = G["workspace_half"]
        for i in range(3):
            cx, cy = home[2 * i], home[2 * i + 1]
            ax.add_patch(__import__("matplotlib.patches", fromlist=["Rectangle"]).Rectangle(
                (cx - hw, cy - hw), 2 * hw, 2 * hw, fill=False, ls=":", color=f"C{i}"))
        b = G["centre_box"]
        ax.add_patch(__import__("matplotlib.patches", fromlist=["Rectangle"]).Rectangle((-b, -b), 2 * b, 2 * b, fill=False, color="k"))


def draw_state(ax, t, k: int, alpha=1.0, label=True):
    shape = _shape(t.task)
    q = t.series["q"][k]
    o = shape.outline(q)
    ax.plot(o[:, 0], o[:, 1], "-", color="C2", alpha=alpha)
    # a radius line shows the orientation
    r = shape.radius if isinstance(shape, Disk) else shape.half_length + shape.radius
    ax.plot([q[0], q[0] + r * np.cos(q[2])], [q[1], q[1] + r * np.sin(q[2])], "-", color="C2", alpha=alpha)
    f = t.series["fingers"][k].reshape(-1, 2)
    rt = _tip_radius(t.task)
    for i, p in enumerate(f):
        c = __import__("matplotlib.patches", fromlist=["Circle"]).Circle(p, rt, color=f"C{i}", alpha=alpha)
        ax.add_patch(c)
    if t.task == "capsule_gripper":
        ax.plot(f[:, 0], f[:, 1], "-", color="0.4", alpha=alpha, lw=1)


def task_figure(t):
    """Scenario (initial/final states), finger forces, environment forces, object trajectory."""
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(2, 2, figsize=(11, 7))
    ax = axs[0, 0]
    draw_environment(ax, t.task)
    draw_state(ax, t, 0, alpha=0.4)
    draw_state(ax, t, len(t.series["q"]) - 1, alpha=1.0)
    q = t.series["q"]
    ax.plot(q[:, 0], q[:, 1], "C2--", lw=0.8)
    for i, f in enumerate(t.series["fingers"].reshape(len(q), -1, 2).transpose(1, 0, 2)):
        ax.plot(f[:, 0], f[:, 1], f"C{i}-", lw=0.6, alpha=0.6)
    ax.set_aspect("equal")
    ax.set_title(f"{t.spec.title}: initial (faint) and final state")
    nf = t.series["n_fingers"]
    names = t.series["names"]
    unit = "N" if t.spec.model == "penalty" else "N (impulse / h)"
    tm = t.series["tm"]
    for i in range(nf):
        axs[0, 1].plot(tm, t.series["fN"][i], label=f"f_N {names[i]}")
    axs[0, 1].set_title("finger normal forces")
    axs[0, 1].set_ylabel(unit)
    axs[0, 1].legend(fontsize=7)
    for i in range(nf, len(names)):
        axs[1, 0].plot(tm, t.series["fN"][i], label=f"f_N {names[i]}")
    axs[1, 0].set_title("environment normal forces" if len(names) > nf else "finger tangential forces")
    if len(names) == nf:
        for i in range(nf):
            axs[1, 0].plot(tm, t.series["fT"][i], label=f"f_T {names[i]}")
    axs[1, 0].set_ylabel(unit)
    axs[1, 0].set_xlabel("t [s]")
    axs[1, 0].legend(fontsize=7)
    tt = t.series["t"]
    comp = 0 if t.task.startswith("disk_env") else 2
    lab = "x [m]" if comp == 0 else "q_O [deg]"
    conv = (lambda v: v) if comp == 0 else np.degrees
    axs[1, 1].plot(tt, conv(q[:, comp]), label="optimised")
    axs[1, 1].plot(tt[1:], conv(t.series["ref"][comp]), "--", label="suggested")
    if "q_resim" in t.series:
        axs[1, 1].plot(tt, conv(t.series["q_resim"][:, comp]), ":", label="re-simulated")
    axs[1, 1].set_ylabel(lab)
    axs[1, 1].set_xlabel("t [s]")
    axs[1, 1].legend(fontsize=7)
    axs[1, 1].set_title("object trajectory")
    fig.tight_layout()
    return fig


def animation_html(t, n_frames: int = 40) -> str:
    """Self-contained HTML animation (matplotlib, JavaScript player) of the optimised motion."""
    import matplotlib

    import matplotlib.pyplot as plt
    from matplotlib import animation

    fig, ax = plt.subplots(figsize=(5, 4))
    q = t.series["q"]
    idx = np.unique(np.linspace(0, len(q) - 1, n_frames).astype(int))
    pts = np.r_[q[:, :2], t.series["fingers"].reshape(-1, 2)]
    lo, hi = pts.min(axis=0) - 0.06, pts.max(axis=0) + 0.06

    def frame(j):
        ax.clear()
        draw_environment(ax, t.task)
        draw_state(ax, t, idx[j])
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_title(f"{t.task}  t = {t.series['t'][idx[j]]:.2f} s")

    anim = animation.FuncAnimation(fig, frame, frames=len(idx), interval=150)
    html = offline_jshtml(anim.to_jshtml(default_mode="loop"))
    plt.close(fig)
    return html
