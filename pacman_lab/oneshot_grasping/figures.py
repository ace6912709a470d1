"""Figures of the A.3 chapter: Table 2 bars, Fig. 6 (configuration PCA), Fig. 7 (query
densities) and the meshcat gallery of executed grasps."""
from __future__ import annotations

import numpy as np


__all__ = ["table2_bars", "fig6", "fig7", "gallery", "config_kernels", "weighted_pca"]

#: Fig. 6 caption: red handle, green pinch, blue pinch with support, magenta power, cyan power-tube
TYPE_COLOURS = {"handle": "red", "pinch": "green", "pinch_with_support": "blue", "power_box": "magenta",
                "power_tube": "cyan"}


def table2_bars(res):
    """First-choice success (%) per viewing condition, ours beside the paper's (Table 2)."""
    from pacman_lab.core.paper_values import A3
    from pacman_lab.viz.plots import bar_comparison

    t2 = res.table2()
    labels = [f"{v} view{'s' if v > 1 else ''}" for v in res.params.views]
    ours = [t2[v]["first_rate"] or 0.0 for v in res.params.views]
    paper = [100.0 * A3["table2"][v]["first_success"].value / A3["table2"][v]["objects"].value for v in res.params.views]
    return bar_comparison(labels, ours, paper, ylabel="first-choice success %", title="A.3 Table 2")


def config_kernels(model, n: int = 41):
    """The hand configurations h_c(gamma) of Eq. (14) on a gamma grid over [-beta, beta] and their
    weights w = exp(-alpha ||h_c(gamma) - h_c^g||^2) (Eq. 16)."""
    c = model.config
    g = np.linspace(-c.beta, c.beta, n)
    H = (1 - g)[:, None] * np.asarray(c.h_g)[None] + g[:, None] * np.asarray(c.h_t)[None]
    w = np.exp(-c.alpha * np.sum((H - np.asarray(c.h_g)) ** 2, axis=1))
    return H, w


def weighted_pca(X: np.ndarray, w: np.ndarray, k: int = 2):
    """Mean, the first ``k`` principal axes (rows) and variances of weighted data."""
    w = np.asarray(w, float) / np.sum(w)
    mu = w @ X
    C = (X - mu).T @ ((X - mu) * w[:, None])
    ev, V = np.linalg.eigh(C)
    order = np.argsort(ev)[::-1][:k]
    return mu, V[:, order].T, ev[order]


def fig6(res):
    """Weighted PCA of the five training grasps' configuration kernels, a KDE of the first two
    components (black contours), and the first-choice transferred grasps as coloured crosses."""
    import matplotlib.pyplot as plt
    from scipy.stats import gaussian_kde

    from .execution import to_model_q

    Hs, Ws = [], []
    for m in res.models:
        H, w = config_kernels(m)
        Hs.append(H)
        Ws.append(w / w.sum())
    X, w = np.concatenate(Hs), np.concatenate(Ws)
    mu, A, ev = weighted_pca(X, w)
    Z = (X - mu) @ A.T
    fig, ax = plt.subplots(figsize=(6, 4.5))
    kde = gaussian_kde(Z.T, weights=w, bw_method=0.15)
    pad = 0.3 * (Z.max(0) - Z.min(0) + 1e-6)
    xs = np.linspace(Z[:, 0].min() - pad[0], Z[:, 0].max() + pad[0], 120)
    ys = np.linspace(Z[:, 1].min() - pad[1], Z[:, 1].max() + pad[1], 120)
    GX, GY = np.meshgrid(xs, ys)
    ax.contour(GX, GY, kde(np.vstack([GX.ravel(), GY.ravel()])).reshape(GX.shape), levels=8, colors="k",
               linewidths=0.7)
    seen = set()
    for m in res.ok():
        for k in ("first", "second"):
            c = m.get(k)
            if not c:
                continue
            z = (to_model_q(np.asarray(c["q"])) - mu) @ A.T
            lab = c["type"] if c["type"] not in seen else None
            seen.add(c["type"])
            ax.plot(z[0], z[1], "x", color=TYPE_COLOURS.get(c["type"], "k"), ms=7, mew=1.6, label=lab)
    for m, H in zip(res.models, Hs):
        zg = (np.asarray(m.config.h_g) - mu) @ A.T
        ax.annotate(m.name, zg, fontsize=7, alpha=0.7)
    ax.set_xlabel(f"PC 1 ({100 * ev[0] / max(ev.sum(), 1e-12):.0f} % of the top-2 variance)")
    ax.set_ylabel("PC 2")
    ax.set_title("Fig. 6: configuration models (weighted PCA) and transferred grasps")
    if seen:
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig


def fig7(res):
    """Two query densities (Eq. 21, red) of one grasp type's contact models on the query
    object's 7-view cloud (grey), seen from the side (x-z) and from above (x-y)."""
    import matplotlib.pyplot as plt

    d = res.fig7
    cloud = np.asarray(d["cloud"])
    links = list(d["links"])
    fig, axes = plt.subplots(2, len(links), figsize=(4.2 * len(links), 7), squeeze=False)
    for j, l in enumerate(links):
        P = np.asarray(d["links"][l]["positions"])
        for i, (a, b, lab) in enumerate(((0, 2, "x-z"), (0, 1, "x-y"))):
            ax = axes[i, j]
            ax.scatter(cloud[:, a], cloud[:, b], s=1, c="0.6")
            ax.scatter(P[:, a], P[:, b], s=3, c="red", alpha=0.4)
            ax.set_aspect("equal")
            ax.set_title(f"{l.replace('dlr_', '')} ({lab})", fontsize=9)
    fig.suptitle(f"Fig. 7: query densities of two {d['type']} contact models on the {d['object']}")
    fig.tight_layout()
    return fig


# ----------------------------------------------------------------------------- meshcat
def _hand_shapes():
    """(link, kind, size, T_link_shape) for the hand's collision shapes, from the URDF."""
    import xml.etree.ElementTree as ET

    from pacman_lab.robots.dlr_hit import dlr_hit_urdf
    from pacman_lab.geometry.poses import make_pose
    from scipy.spatial.transform import Rotation

    out = []
    root = ET.fromstring(dlr_hit_urdf())
    for link in root.findall("link"):
        for col in link.findall("collision"):
            o = col.find("origin")
            xyz = np.array([float(v) for v in (o.get("xyz", "0 0 0").split() if o is not None else "0 0 0".split())])
            rpy = np.array([float(v) for v in (o.get("rpy", "0 0 0").split() if o is not None else "0 0 0".split())])
            T = make_pose(Rotation.from_euler("xyz", rpy).as_matrix(), xyz)
            g = col.find("geometry")[0]
            if g.tag == "box":
                out.append((link.get("name"), "box", [float(v) for v in g.get("size").split()], T))
            elif g.tag == "capsule":
                out.append((link.get("name"), "capsule", [float(g.get("radius")), float(g.get("length"))], T))
    return out


def scene_html(obj_name: str, frames: list, title: str, cloud=None) -> str:
    """A meshcat page replaying one executed grasp: the scan, the hand's collision shapes (from
    Pinocchio forward kinematics of the recorded wrist poses and configurations) and the cloud."""
    from pacman_lab.viz.meshcat_static import StaticScene

    from .execution import _hand, _load, to_model_q

    hand = _hand()
    obj = _load(obj_name)
    ms = StaticScene()
    ms.add_trimesh("object", obj.mesh, color=(0.8, 0.75, 0.65))  # moved by the recorded object poses
    ms.add_box("table", (0.6, 0.6, 0.02), color=(0.55, 0.45, 0.35), T=_tr((0, 0, -0.01)))
    if cloud is not None and len(cloud):
        ms.add_points("cloud", np.asarray(cloud), color=(0.9, 0.1, 0.1), size=0.003)
    shapes = _hand_shapes()
    for i, (link, kind, size, T) in enumerate(shapes):
        path = f"hand/{link}/s{i}"
        if kind == "box":
            ms.add_box(path, size, color=(0.95, 0.8, 0.2), T=T)
        else:
            ms.add_capsule(path, size[0], size[1] / 2, color=(0.95, 0.8, 0.2), T=T, axis="z")
    links = sorted({s[0] for s in shapes})
    anim = []
    for f in frames:
        P = hand.fk_pinocchio(np.asarray(f["wrist"]), to_model_q(np.asarray(f["q"])))
        fr = {f"hand/{l}": P[l] for l in links if l in P}
        fr["object"] = np.asarray(f["object"])
        anim.append(fr)
    if anim:
        for k, T in anim[0].items():
            ms.set_transform(k, T)
        ms.animate(anim, fps=2.0)
    ms.set_camera((0.5, -0.5, 0.45), (0.0, 0.0, 0.05))
    return ms.to_html(title)


def _tr(p):
    T = np.eye(4)
    T[:3, 3] = p
    return T


def gallery(res) -> dict:
    """Meshcat pages of a few successful and failed first choices (7 views first)."""
    n = res.params.gallery_size
    if n == 0:
        return {}
    ok = sorted(res.ok(), key=lambda m: (-m["views"], m["object"]))
    picks = [m for m in ok if m.get("first") and m["success_first"]][:n] + \
            [m for m in ok if m.get("first") and not m["success_first"]][:n]
    out = {}
    for m in picks:
        fr = m["first"]["trial"].get("frames")
        if not fr:
            continue
        tag = "success" if m["success_first"] else "failure"
        key = f"{tag}_{m['object']}{'_over' if m['flip'] else ''}_{m['views']}v"
        out[key] = scene_html(m["object"], fr, f"A.3 {tag}: {m['first']['type']} on {m['object']} ({m['views']} views)")
    return out
