"""Fig. 4 as a meshcat animation: the jug, the point clouds of the belief and the robot's motion.

Colours as in the annex's Fig. 4: the red cloud is the ground truth (the observed partial cloud
at the true pose), blue clouds the hypotheses of the belief, yellow the estimate p^1. The robot
is drawn as its collision capsules and palm box, moving through the executed configurations.
"""
from __future__ import annotations

import numpy as np

__all__ = ["fig4_scene"]


def _capsule_T(a, b):
    """Pose of a capsule node (axis along local y, meshcat's cylinder axis) from a to b."""
    T = np.eye(4)
    T[:3, 3] = 0.5 * (a + b)
    d = b - a
    n = np.linalg.norm(d)
    y = d / n if n > 1e-9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(y, [0.0, 0.0, 1.0]) if abs(y[2]) < 0.9 else np.cross(y, [1.0, 0.0, 0.0])
    x /= np.linalg.norm(x)
    T[:3, :3] = np.stack([x, y, np.cross(x, y)], axis=1)
    return T


def fig4_scene(robot, model, record: dict, T_true: np.ndarray, obs: np.ndarray | None = None,
               steps_per_move: int = 6, title: str = "A.4 Fig. 4: IR3NE plan execution") -> str:
    """Static HTML of one recorded strategy run (``record``: a ``run_strategy`` output with
    ``cfg.record``)."""
    from pacman_lab.viz import StaticScene

    from .trial import _obj

    sc = StaticScene()
    mesh = _obj().mesh
    sc.add_mesh("jug", mesh.vertices, mesh.faces, color=(0.85, 0.85, 0.85), opacity=0.5, T=np.asarray(T_true))
    if obs is not None:
        sc.add_points("clouds/ground_truth", obs[::3], color=(0.9, 0.1, 0.1), size=0.003)
    for i, e in enumerate(record.get("log", [])):
        p1 = np.asarray(e["p1"])
        sc.add_points(f"clouds/estimate_{i + 1}", model.world(p1)[::4], color=(0.95, 0.8, 0.1), size=0.003)
    for j, P in enumerate(record.get("belief_final", [])[:5]):
        sc.add_points(f"clouds/hypothesis_{j}", model.world(np.asarray(P))[::8], color=(0.2, 0.3, 0.95), size=0.002)
    xs = [np.asarray(f["x"]) for f in record.get("frames", [])]
    if len(xs) == 1:
        xs = xs * 2
    if not xs:
        return sc.to_html(title=title)
    a, b, r, Tb, half = robot.geometry(xs[0])
    for k in range(len(r)):
        sc.add_capsule(f"robot/c{k}", float(r[k]), max(float(np.linalg.norm(b[k] - a[k])) / 2, 1e-4),
                       color=(0.55, 0.55, 0.6), axis="y")
    for k in range(len(Tb)):
        sc.add_box(f"robot/b{k}", 2 * half[k], color=(0.4, 0.4, 0.45))
    frames = []
    for x0, x1 in zip(xs[:-1], xs[1:]):
        for s in np.linspace(0, 1, steps_per_move, endpoint=False):
            a, b, r, Tb, half = robot.geometry((1 - s) * x0 + s * x1)
            fr = {f"robot/c{k}": _capsule_T(a[k], b[k]) for k in range(len(r))}
            fr.update({f"robot/b{k}": Tb[k] for k in range(len(Tb))})
            frames.append(fr)
    for path, T in frames[0].items():
        sc.set_transform(path, T)
    sc.set_camera(eye=(-0.9, -0.9, 0.8), target=tuple(np.asarray(T_true)[:3, 3] + [0, 0, 0.1]))
    sc.animate(frames, fps=12)
    return sc.to_html(title=title)
