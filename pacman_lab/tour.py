"""Notebook 00, the models: the kitchenware, the SoftHand and its synergy, the arms, Vito and
the DLR-HIT-II-like hand, each checked and drawn.

Backs ``notebooks/00_models.md`` with the chapter interface (``Params``, ``run``,
``Results``) so the notebook stays thin. Nothing here is new physics: it calls the models of
``pacman_lab.objects`` and ``pacman_lab.robots`` and checks the two invariants every chapter
relies on: SAPIEN and Pinocchio agree on every link, and the free closure of
the SoftHand reaches q* = E^-1 R^T eta clipped at the limits (A.1 eq. 2, Fig. 7).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .core.report import Comparison
from .core.seeds import DEFAULT_SEED, rng
from .core.tables import markdown_table

NAME = "models"

#: The robots whose SAPIEN and Pinocchio models are compared link by link.
ROBOTS = ("lwr", "softhand_right", "softhand_left", "vito", "dlr_hit")


@dataclass(frozen=True)
class Params:
    objects: tuple = ("cup", "pot", "colander", "plate", "kettle", "cylinder")
    robots: tuple = ROBOTS
    fk_configs: int = 25  # random configurations per robot for the FK agreement
    free_closure_s: float = 3.0  # s, A.1 phase 1 (about one second longer than the closure)
    closure_tolerance: float = 0.02  # relative: the free closure must reach q* within 2 %
    fk_tolerance: float = 1e-6  # m
    seed: int = DEFAULT_SEED

    @classmethod
    def paper(cls) -> "Params":
        return cls()

    @classmethod
    def fast(cls) -> "Params":
        return cls(fk_configs=5)


def robot_urdf(name: str) -> Path:
    """Write (if changed) and return the URDF of one of :data:`ROBOTS`."""
    from .robots import dlr_hit, lwr, softhand, vito

    writers = {"lwr": lwr.write_lwr_urdf, "vito": vito.write_vito_urdf, "dlr_hit": dlr_hit.write_dlr_hit_urdf,
               "softhand_right": lambda: softhand.write_softhand_urdf("right"),
               "softhand_left": lambda: softhand.write_softhand_urdf("left")}
    if name not in writers:
        raise KeyError(f"unknown robot {name!r}: choose one of {', '.join(writers)}")
    return writers[name]()


def _rot_err(A: np.ndarray, B: np.ndarray) -> float:
    c = (np.trace(A.T @ B) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def fk_agreement(name: str, n_configs: int, seed: int = DEFAULT_SEED) -> dict:
    """Largest link-pose difference between SAPIEN and Pinocchio over random configurations."""
    from .robots.kinematics import assert_same_joint_order, build_kinematics
    from .sim.scene import load_urdf, make_scene

    path = robot_urdf(name)
    scene = make_scene(ground_z=None)
    art = load_urdf(scene, path, fix_root_link=True)
    kin = build_kinematics(path)
    assert_same_joint_order(kin, art)
    g = rng(seed, "fk", name)
    pos, rot = 0.0, 0.0
    for _ in range(n_configs):
        q = kin.random_configuration(g).astype(np.float32)
        art.set_qpos(q)
        poses = kin.link_poses(q.astype(float))
        for link in art.get_links():
            T = link.entity_pose.to_transformation_matrix()
            P = poses[link.name]
            pos = max(pos, float(np.linalg.norm(T[:3, 3] - P[:3, 3])))
            rot = max(rot, _rot_err(T[:3, :3], P[:3, :3]))
    return {"robot": name, "dof": int(kin.nq), "links": len(art.get_links()), "configs": n_configs,
            "max_position_error_m": pos, "max_rotation_error_rad": rot}


def _articulation_scene(name: str, q=None, title: str = "") -> str:
    from .sim.scene import load_urdf, make_scene
    from .viz import StaticScene

    scene = make_scene(ground_z=None)
    art = load_urdf(scene, robot_urdf(name), fix_root_link=True)
    if q is not None:
        art.set_qpos(np.asarray(q, np.float32))
    view = StaticScene()
    view.add_sapien_shapes(name, art)
    return view.to_html(title or name)


def vito_scene() -> str:
    """The Vito torso with two LWRs, two SoftHands and its work table."""
    from .robots.vito import make_vito_scene
    from .viz import StaticScene

    scene, robot, table = make_vito_scene(hands=True)
    view = StaticScene()
    view.add_sapien_shapes("vito", robot)
    view.add_sapien_shapes("table", table, color=(0.6, 0.5, 0.4))
    view.set_camera(eye=(-2.2, 1.6, 1.4), target=(-0.6, 0.0, 0.3))
    return view.to_html("Vito")


def dlr_posture() -> np.ndarray:
    """A power-grasp-like posture of the DLR-HIT-II hand: mid-range flexion, distal = middle."""
    from .robots.kinematics import build_kinematics

    kin = build_kinematics(robot_urdf("dlr_hit"))
    lo, hi = kin.lower, kin.upper
    q = 0.5 * (lo + hi)
    for i, n in enumerate(kin.joint_names):
        if n.endswith("_abd_joint"):
            q[i] = 0.0
    return kin.expand(kin.reduce(q))  # enforce the 1:1 coupling


@dataclass
class Results:
    params: Params
    objects: list[dict]
    fk: list[dict]
    closure: dict
    scenes_html: dict[str, str] = field(default_factory=dict, repr=False)
    seconds: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict:
        c = {k: v for k, v in self.closure.items() if k not in ("t", "q", "q_full", "q_twin")}
        return {"objects": self.objects, "fk": self.fk, "closure": c, "seconds": self.seconds}

    def comparisons(self) -> list[Comparison]:
        from .core import paper_values as pv

        return [Comparison("free closure time (joints within 2 % of q*)",
                           pv.A1["protocol"]["free_closure_time"], self.closure["settle_time_s"], "s",
                           "time after which every flex joint stays within 2 % of its steady state")]

    def tables(self) -> dict[str, str]:
        objs = markdown_table(
            ["name", "asset", "source", "stand-in", "extents (mm)", "mass (kg)", "volume route", "collision parts"],
            [(o["name"], o["asset"], o["source"], o["is_stand_in"], " x ".join(f"{1000 * e:.0f}" for e in o["extents"]),
              o["mass"], o["volume_method"], o["parts"]) for o in self.objects])
        fk = markdown_table(
            ["robot", "DoF", "links", "configs", "max position error (m)", "max rotation error (rad)"],
            [(f["robot"], f["dof"], f["links"], f["configs"], f"{f['max_position_error_m']:.1e}",
              f"{f['max_rotation_error_rad']:.1e}") for f in self.fk])
        return {"Objects (the deliverable's names -> assets)": objs,
                "SAPIEN vs Pinocchio, every link": fk}

    def figures(self) -> dict:
        from .softhand_grasping.figures import free_closure_figure

        return {"fig7_free_closure": free_closure_figure(self.closure, None)}

    def scenes(self) -> dict[str, str]:
        return dict(self.scenes_html)

    def checks(self, mode: str) -> dict[str, bool]:
        out = {f"fk agrees to {self.params.fk_tolerance:g} m: {f['robot']}":
               f["max_position_error_m"] <= self.params.fk_tolerance for f in self.fk}
        out["free closure reaches q* within 2 %"] = self.closure["max_rel_error"] <= self.params.closure_tolerance
        out["twin SR joints stay equal in the twin model's free closure (< 1e-3 rad)"] = self.closure["twin_residual"] < 1e-3
        out["every object has mass and collision parts"] = all(o["mass"] > 0 and o["parts"] > 0 for o in self.objects)
        return out

    def discussion(self) -> str:
        stand_ins = [o["name"] for o in self.objects if o["is_stand_in"]]
        text = [f"The free closure settles in {self.closure['settle_time_s']:.2f} s; the paper's phase 1 lasts 3 s, "
                "'about one second longer than the time of free closure' (A.1 Sec. V), which puts the ADAMS "
                "model's closure near 2 s. Our closure speed is set by the joint elasticity E and the torque "
                "ramp of `PhysicsParams` rather than by a tendon model, so it need not match closely."]
        if stand_ins:
            text.append("Procedural stand-ins in use: " + ", ".join(stand_ins) + " (the colander has no scan in the "
                        "database; any other stand-in means the scans were not found).")
        return "\n\n".join(text)


def _closure(params: Params) -> dict:
    from .softhand_grasping.physics import PhysicsParams
    from .softhand_grasping.trial import free_closure, hand_model

    physics = PhysicsParams()
    hand = hand_model(physics.sr_joints)
    t, q, q_full = free_closure(physics, duration=params.free_closure_s)
    # the twin SR-joint model (Vito's hands) closes too, for its halves' residual
    _, _, q_twin = free_closure(physics.with_(sr_joints="twin"), duration=params.free_closure_s)
    eta = physics.eta(params.free_closure_s)
    q_star = hand.steady_state(eta)
    flex = hand.flex_mask
    scale = np.maximum(np.abs(q_star[flex]), 1e-9)
    rel = np.abs(q[:, flex] - q_star[flex]) / scale
    bad = np.flatnonzero(~np.all(rel <= params.closure_tolerance, axis=1))
    if bad.size == 0:
        settle = float(t[0])
    elif bad[-1] == len(t) - 1:
        settle = float("nan")  # not settled within the horizon
    else:
        settle = float(t[bad[-1] + 1])
    return {"t": t, "q": q, "q_star": q_star, "primary_names": list(hand.primary_names), "eta": float(eta),
            "max_rel_error": float(rel[-1].max()), "settle_time_s": settle, "q_full": q_full,
            "twin_residual": hand_model("twin").twin_residual(q_twin), "q_twin": q_twin}


def run(params: Params, out: Path | None = None, progress: bool = True) -> Results:
    from .objects import OBJECTS, load_object
    from .viz import StaticScene

    secs = {}
    t0 = time.perf_counter()
    objects, view, x = [], StaticScene(), 0.0
    for name in params.objects:
        obj = load_object(name)
        parts = obj.collision_parts()
        asset = OBJECTS[name] if name in OBJECTS else None
        objects.append({"name": name, "asset": (asset.scan or asset.procedural) if asset else name,
                        "source": obj.source, "is_stand_in": bool(obj.is_stand_in),
                        "extents": [float(e) for e in obj.extents], "mass": float(obj.mass),
                        "volume_method": obj.volume_method, "parts": len(parts), "sha256": obj.sha256})
        T = np.eye(4)
        T[0, 3] = x + obj.extents[0] / 2
        view.add_object(f"objects/{name}", obj, T=T, parts=True)
        x += obj.extents[0] + 0.05
    view.set_camera(eye=(x / 2, -0.9, 0.5), target=(x / 2, 0.0, 0.05))
    scenes = {"objects": view.to_html("kitchenware")}
    secs["objects"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    fk = [fk_agreement(r, params.fk_configs, params.seed) for r in params.robots]
    secs["fk"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    closure = _closure(params)
    secs["free_closure"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    scenes["softhand_closed"] = _articulation_scene("softhand_right", closure["q_twin"], "SoftHand, closed")
    scenes["lwr"] = _articulation_scene("lwr", np.deg2rad([30, 45, 0, -60, 0, 45, 0]), "KUKA LWR 4+")
    scenes["vito"] = vito_scene()
    scenes["dlr_hit"] = _articulation_scene("dlr_hit", dlr_posture(), "DLR-HIT-II-like hand")
    secs["scenes"] = time.perf_counter() - t0
    res = Results(params, objects, fk, closure, scenes, secs)
    if out is not None:
        (Path(out) / "scenes").mkdir(parents=True, exist_ok=True)
    return res
