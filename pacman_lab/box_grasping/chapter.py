"""Chapter 1.2.2 (A.2): grasp poses from minimum-volume bounding-box decomposition.

Pipeline per object (A.2 Sec. II-IV):

1. a point cloud of the object: ``n_points`` area-uniform samples of the mesh (full cloud) or
   the hits of one virtual depth view (partial cloud, beyond the paper);
2. Algorithm 1 with stop parameter ``t`` (``mvbb.decompose``);
3. boxes ordered outermost first, the first ``n_boxes`` kept; on each, rules 1-3 and the
   (x_t, alpha_t) variations give collision-free candidates (6-box hand check against the
   cloud), ``n_candidates`` per object (5 x 40 = 200 in the paper);
4. every candidate goes through the A.1 trial unchanged (``softhand_grasping.trial``, the same
   ``PhysicsParams``); the stable share is Table I's number.

The A.1 column of Table I is measured here too, with A.1's own sampler
(``softhand_grasping.sampling.mesh_point_poses``: random mesh points, palm 5 mm out along the
normal, 8 rotations) and the same trial and physics, so both columns see identical simulation.
"""
from __future__ import annotations

import math
import time
from collections import Counter
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from pacman_lab.objects import load_object_quietly
from pacman_lab.core.interface import ChapterParams, param
from pacman_lab.core.runcache import cached_run
from pacman_lab.core.seeds import DEFAULT_SEED
from pacman_lab.sim.grasp_trials import NONEMPTY_OBJECT_NAMES, OBJECT_NAMES, is_known_object, run_trials
from pacman_lab.sim.grasp_trials import is_stable as _stable
from pacman_lab.sim.grasp_trials import trial_input as _trial_input
from pacman_lab.softhand_grasping.physics import PhysicsParams


def _a1_physics() -> PhysicsParams:
    """The A.1 chapter's physics, unchanged (so both columns of Table I see the same simulation)."""
    from pacman_lab.softhand_grasping import Params as A1Params

    return A1Params().physics

from . import mvbb, poses
from .collision import HandBoxes

NAME = "box_grasping"
PAPER_OBJECTS = ("colander", "cup", "plate", "pot")  # the rows of A.2 Table I


def _names(default: tuple, doc: str, nonempty: bool = False):
    return param(default, each=True, nonempty=nonempty, check=is_known_object,
                 text=NONEMPTY_OBJECT_NAMES if nonempty else OBJECT_NAMES, doc=doc)


def _flag(default: bool, doc: str):
    return param(default, choices=(False, True), doc=doc)


@dataclass(frozen=True)
class Params(ChapterParams):
    """Every knob of the chapter (A.2 Sec. II-IV unless stated)."""

    objects: tuple = _names(("colander", "cup", "plate", "pot", "kettle"), "A.2 Sec. IV, Fig. 7", nonempty=True)
    n_points: int = param(5000, lo=4, doc="surface samples of the full cloud (not stated in the paper; a box needs 4)")
    t: float = param(0.9, lo=0.0, hi=1.0, lo_open=True,
                     doc="Alg. 1 stop parameter: split if children's volume < t x parent's (Fig. 2 shows several)")
    box_method: str = param("pca", choices=("pca", "minimum"),
                            doc="FindBoundingBox: PCA axes (Sec. III) or minimum volume")
    n_grid: int = param(50, lo=2, doc="split lines per face axis: n_grid - 1 (our choice)")
    min_points_fraction: float = param(0.02, lo=0.0, hi=0.5,
                                       doc="smallest half of a split, share of the cloud (our choice)")
    split_criterion: str = param("relative", choices=("relative", "absolute"), doc="see mvbb.find_best_split")
    n_boxes: int = param(5, lo=1, doc='Sec. III-A: "the first 5 boxes"')
    n_candidates: int = param(200, lo=1, doc="Sec. III-A: 5 x 40 per object; spread evenly over the boxes found")
    selection: str = param("outermost", choices=("outermost", "largest"), doc="Sec. III: outermost box first")
    hand_offset: float = param(0.005, lo=0.0, unit="m", doc="Sec. III: H 5 mm outside the box along -z")
    hand_mount_box: bool = _flag(True, "collision check: the paper's 6 boxes + our hand's flange mount (collision.py)")
    x_across_palm: bool = _flag(False, "hand frame: x_H along the fingers (A.1's frame) or across the palm")
    alpha_max_deg: float = param(90.0, lo=0.0, hi=180.0, lo_open=True, unit="deg",
                                 doc="scan limit of alpha_t (our choice)")
    n_scan: int = param(20, lo=1, doc="scan steps for the collision-free ranges of x_t and alpha_t")
    max_draws_per_box: int = param(4000, lo=1,
                                   doc="draws before a box counts as unreachable (plate: ~1.4 % of draws are free)")
    # Fig. 2 analogue
    fig2_objects: tuple = _names(("cup", "pot", "kettle"), "Fig. 2 analogue: objects decomposed")
    fig2_t: tuple = param((0.8, 0.9, 0.95), each=True, lo=0.0, hi=1.0, lo_open=True,
                          doc="Fig. 2 analogue: stop parameters t")
    # A.1 method (Table I, first column), same trial and physics
    a1_points: int = param(25, lo=1, doc="A.1 method: random mesh points ...")
    a1_rot: int = param(8, lo=1, doc="... x 8 rotations about the palm normal = 200 per object")
    # beyond the paper: single-view partial cloud from a virtual depth camera
    partial_objects: tuple = _names(("colander", "cup", "plate", "pot", "kettle"),
                                    "beyond the paper: objects planned on a single-view partial cloud")
    partial_candidates: int = param(200, lo=1, doc="MVBB candidates per object on the partial cloud")
    camera_distance: float = param(0.6, lo=0.0, lo_open=True, unit="m",
                                   doc="depth camera from the object's bounding-box centre")
    camera_elevation_deg: float = param(35.0, lo=-90.0, hi=90.0, unit="deg", doc="depth camera elevation")
    camera_azimuth_deg: float = param(45.0, lo=-360.0, hi=360.0, unit="deg",
                                      doc="depth camera azimuth from the object's +x (its handle or spout)")
    camera_width: int = param(160, lo=1, unit="px", doc="depth image width")
    camera_height: int = param(120, lo=1, unit="px", doc="depth image height")
    # cross-check of the 6-box check against SAPIEN's exact contact at t = 0
    crosscheck_rejected: int = param(20, lo=0, doc="6-box-colliding draws per object checked in SAPIEN at t = 0")
    physics: PhysicsParams = param(default_factory=_a1_physics, check=lambda v: isinstance(v, PhysicsParams),
                                   text="a PhysicsParams", doc="A.1's physics, unchanged (both columns alike)")
    workers: int = param(2, lo=1, doc="trial processes (the machine's 2 cores)")
    seed: int = param(DEFAULT_SEED, lo=0, doc="root of every random stream (core.seeds)")

    @classmethod
    def paper(cls) -> "Params":
        """A.2 Sec. III-A: 5 boxes x 40 poses = 200 candidates on each of the five objects;
        A.1's protocol for the first column with 25 points x 8 rotations = 200 trials."""
        return cls()

    @classmethod
    def fast(cls) -> "Params":
        """Same code path, a handful of trials per object (<= 2 minutes on 2 cores)."""
        return cls(n_points=2000, n_candidates=2, n_boxes=2, a1_points=1, a1_rot=2,
                   partial_objects=("kettle",), partial_candidates=2, crosscheck_rejected=1)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["physics"] = self.physics.to_dict() if hasattr(self.physics, "to_dict") else asdict(self.physics)
        return d


# --------------------------------------------------------------------------- helpers
def to_grasp_frame(palm_link_pose: np.ndarray) -> np.ndarray:
    """A.1's trial takes the palm *contact* frame (``GRASP_FRAME_IN_PALM``); ours are palm-link poses."""
    from pacman_lab.robots.softhand import GRASP_FRAME_IN_PALM

    return np.asarray(palm_link_pose, float) @ GRASP_FRAME_IN_PALM


def camera_pose(obj_mesh, distance: float, elevation_deg: float, azimuth_deg: float) -> np.ndarray:
    """OpenCV-convention camera (z optical axis) looking at the centre of the object's bounds."""
    from pacman_lab.geometry.poses import look_at

    c = obj_mesh.bounds.mean(axis=0)
    el, az = np.radians(elevation_deg), np.radians(azimuth_deg)
    eye = c + distance * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    return look_at(eye, c)


def _n_per_box(total: int, n_boxes: int) -> list[int]:
    base, extra = divmod(total, n_boxes)
    return [base + (1 if i < extra else 0) for i in range(n_boxes)]


def plan_object(points: np.ndarray, params: Params, rng: np.random.Generator, n_candidates: int):
    """Decompose ``points`` (Alg. 1) and generate the candidates (Sec. III) of one cloud.

    Returns (tree, [BoxCandidates]): ``n_candidates`` over the first ``n_boxes`` reachable
    boxes, outermost first (40 each for 200 over 5 boxes; see ``poses.generate_candidates``)."""
    min_pts = max(4, int(round(params.min_points_fraction * len(points))))
    tree = mvbb.decompose(points, params.t, method=params.box_method, n_grid=params.n_grid,
                          min_points=min_pts, criterion=params.split_criterion)
    cands = poses.generate_candidates(
        points, tree, rng, n_boxes=params.n_boxes, n_candidates=n_candidates, selection=params.selection,
        hand=_hand(params), offset=params.hand_offset, alpha_max=math.radians(params.alpha_max_deg),
        n_scan=params.n_scan, max_draws=params.max_draws_per_box,
        H_in_palm=poses.H_IN_PALM_ACROSS if params.x_across_palm else poses.H_IN_PALM)
    return tree, cands


def _hand(params: Params) -> HandBoxes:
    """The hand model of the collision check (A.2 Sec. III-A, plus the mount when asked)."""
    return HandBoxes.softhand(mount=params.hand_mount_box)


def _rejected_poses(points, cand: poses.BoxCandidates, rng, n: int, hand: HandBoxes,
                    H_in_palm: np.ndarray = poses.H_IN_PALM) -> list[np.ndarray]:
    """Up to ``n`` draws from the box's full variation rectangle that the 6-box check rejects."""
    half = float(cand.box.extents[cand.alignment.x_axis]) / 2
    out, tries = [], 0
    while len(out) < n and tries < 50 * max(n, 1):
        tries += 1
        T = poses.palm_pose(poses.vary(cand.alignment.T_OH, cand.box, rng.uniform(-half, half),
                                       rng.uniform(-np.pi / 2, np.pi / 2)), H_in_palm)
        if hand.collides(points, T):
            out.append(T)
    return out


# --------------------------------------------------------------------------- run
@cached_run("box_grasping")
def run(params: Params, out: Path | None = None, progress: bool = True) -> "Results":
    """Run the A.2 pipeline and the A.1 baseline on ``params.objects`` (see the module docstring)."""
    from pacman_lab.core.seeds import rng as make_rng
    from pacman_lab.geometry.pointclouds import depth_view, sample_surface
    from pacman_lab.softhand_grasping.sampling import mesh_point_poses, mesh_points

    ph = params.physics
    ph_t0 = replace(ph, phase1=ph.dt, phase2=ph.dt)  # t = 0 contact check only
    hand = _hand(params)
    info: dict[str, dict] = {}
    inputs, t0_inputs = [], []
    clouds: dict[str, np.ndarray] = {}
    for obj in params.objects:
        ko = load_object_quietly(obj)
        pts, _ = sample_surface(ko.mesh, params.n_points, seed=int(make_rng(params.seed, "a2", obj).integers(2**31)))
        clouds[obj] = pts
        t0 = time.perf_counter()
        tree, cands = plan_object(pts, params, make_rng(params.seed, "a2", obj, "poses"), params.n_candidates)
        plan_s = time.perf_counter() - t0
        leaves = tree.leaves()
        info[obj] = {
            "source": ko.source, "is_stand_in": bool(ko.is_stand_in), "extents": ko.mesh.extents.tolist(),
            "n_leaves": len(leaves), "plan_seconds": plan_s, "tree": tree.to_dict(),
            "order": poses.order_boxes(tree, params.selection),
            "pca_vs_minimum": mvbb.pca_vs_minimum(pts),
            "candidates": [c.to_dict() for c in cands],
            "boxes_ok": bool(all(nd.box.contains(pts[nd.indices], 1e-9).all() for nd in tree.nodes())),
            "children_smaller": bool(all(sum(c.box.volume for c in nd.children) < params.t * nd.box.volume
                                         for nd in tree.nodes() if nd.children)),
            "candidates_free": bool(all(not hand.collides(pts, T) for c in cands for T in c.palm_poses)),
        }
        for c in cands:
            for k, T in enumerate(c.palm_poses):
                inputs.append(_trial_input(obj, to_grasp_frame(T), ph, method="mvbb", cloud="full", box=c.box_index,
                                           rank=cands.index(c), pose=k, x_t=float(c.x_t[k]),
                                           alpha_t=float(c.alpha_t[k])))
        # SAPIEN cross-check on poses the 6-box check rejects
        g = make_rng(params.seed, "a2", obj, "crosscheck")
        per = _n_per_box(params.crosscheck_rejected, max(1, len(cands)))
        for c, n in zip(cands, per):
            H = poses.H_IN_PALM_ACROSS if params.x_across_palm else poses.H_IN_PALM
            for k, T in enumerate(_rejected_poses(pts, c, g, n, hand, H)):
                t0_inputs.append(_trial_input(obj, to_grasp_frame(T), ph_t0, method="t0_rejected", cloud="full",
                                              box=c.box_index, pose=k))
        # A.1 baseline: its own sampler, same trial and physics
        mp, mn = mesh_points(ko.mesh)
        g = make_rng(params.seed, "a2", obj, "a1")
        chosen = np.sort(g.choice(len(mp), size=min(params.a1_points, len(mp)), replace=False))
        for i in chosen:
            for k, T in enumerate(mesh_point_poses(mp[i], mn[i], params.a1_rot, 0.005)):
                inputs.append(_trial_input(obj, T, ph, method="a1", cloud="mesh", point=int(i), rot=k))
        # beyond the paper: one depth view
        if obj in params.partial_objects:
            cam = camera_pose(ko.mesh, params.camera_distance, params.camera_elevation_deg, params.camera_azimuth_deg)
            view = depth_view(ko.mesh, cam, params.camera_width, params.camera_height)
            pp = view.points_world
            info[obj]["partial"] = {"n_points": int(len(pp)), "camera": cam.tolist()}
            try:
                ptree, pc = plan_object(pp, params, make_rng(params.seed, "a2", obj, "partial"),
                                        params.partial_candidates)
            except ValueError as e:  # too few or degenerate hits
                info[obj]["partial"]["error"] = str(e)
                pc, ptree = [], None
            if ptree is not None:
                info[obj]["partial"].update({"tree": ptree.to_dict(), "candidates": [c.to_dict() for c in pc],
                                             "order": poses.order_boxes(ptree, params.selection)})
                clouds[obj + ":partial"] = pp
            for c in pc:
                for k, T in enumerate(c.palm_poses):
                    inputs.append(_trial_input(obj, to_grasp_frame(T), ph, method="mvbb", cloud="partial",
                                               box=c.box_index, rank=pc.index(c), pose=k, x_t=float(c.x_t[k]),
                                               alpha_t=float(c.alpha_t[k])))
    records = run_trials(inputs, out, "a2_trials", params.workers, progress)
    t0_records = run_trials(t0_inputs, out, "a2_t0_crosscheck", params.workers, progress)

    # Fig. 2 analogue: decompositions for three t (no trials)
    fig2 = {}
    for obj in params.fig2_objects:
        pts = clouds.get(obj)
        if pts is None:
            pts, _ = sample_surface(load_object_quietly(obj).mesh, params.n_points, seed=0)
        min_pts = max(4, int(round(params.min_points_fraction * len(pts))))
        fig2[obj] = {str(t): mvbb.decompose(pts, t, method=params.box_method, n_grid=params.n_grid,
                                            min_points=min_pts, criterion=params.split_criterion).to_dict()
                     for t in params.fig2_t}
        sub = np.random.default_rng(0).choice(len(pts), size=min(1500, len(pts)), replace=False)
        fig2[obj]["points"] = pts[sub].tolist()
    return Results(params, records, t0_records, info, fig2)


# --------------------------------------------------------------------------- results
@dataclass
class Results:
    params: Params
    records: list
    t0_records: list
    objects: dict
    fig2: dict

    # ---------------------------------------------------------------- derived numbers
    def _recs(self, method: str, obj: str | None = None, cloud: str | None = None) -> list:
        return [r for r in self.records if r["inputs"]["method"] == method
                and (obj is None or r["inputs"]["object"] == obj)
                and (cloud is None or r["inputs"]["cloud"] == cloud)]

    def shares(self) -> dict:
        """Per object: stable share (%) and counts for the A.1 method, MVBB (full) and MVBB (partial)."""
        out = {}
        for obj in self.params.objects:
            row = {}
            for label, (m, c) in {"a1": ("a1", None), "mvbb": ("mvbb", "full"),
                                  "mvbb_partial": ("mvbb", "partial")}.items():
                rs = self._recs(m, obj, c)
                st = sum(_stable(r) for r in rs)
                cnt = Counter(r.get("outcome") if r.get("status") == "ok" else "failed" for r in rs)
                row[label] = {"trials": len(rs), "stable": st, "share": 100.0 * st / len(rs) if rs else None,
                              "outcomes": dict(cnt)}
            out[obj] = row
        return out

    def averages(self) -> dict:
        sh = self.shares()
        out = {}
        for label in ("a1", "mvbb", "mvbb_partial"):
            for group, objs in (("paper_objects", [o for o in PAPER_OBJECTS if o in sh]),
                                ("all_objects", list(sh))):
                v = [sh[o][label]["share"] for o in objs if sh[o][label]["share"] is not None]
                out[f"{label}:{group}"] = float(np.mean(v)) if v else None
        return out

    def crosscheck(self) -> dict:
        """6-box check against SAPIEN's contacts at t = 0 (penetration > ``penetration_tol``)."""
        tol = self.params.physics.penetration_tol
        free = [r for r in self._recs("mvbb", cloud="full") if r.get("status") == "ok"]
        part = [r for r in self._recs("mvbb", cloud="partial") if r.get("status") == "ok"]
        rej = [r for r in self.t0_records if r.get("status") == "ok"]
        pen = lambda r: r["metrics"]["penetration"]  # noqa: E731
        return {
            "free_by_6box": len(free), "free_by_6box_but_sapien_penetrates": sum(pen(r) > tol for r in free),
            "colliding_by_6box": len(rej), "colliding_by_6box_and_sapien_penetrates": sum(pen(r) > tol for r in rej),
            "partial_free_by_6box": len(part), "partial_free_but_sapien_penetrates": sum(pen(r) > tol for r in part),
            "max_penetration_free_mm": 1000 * max([pen(r) for r in free], default=0.0),
            "median_penetration_rejected_mm": 1000 * float(np.median([pen(r) for r in rej])) if rej else None,
        }

    def kettle_outermost(self) -> dict | None:
        """Where the kettle's first (outermost) box lies: its centre height over the object's
        height and its horizontal distance from the z axis over the object's horizontal reach."""
        if "kettle" not in self.objects:
            return None
        o = self.objects["kettle"]
        leaf = o["tree"]["leaves"][o["order"][0]]
        c, ext = np.asarray(leaf["center"]), np.asarray(o["extents"])
        return {"center": c.tolist(), "extents": leaf["extents"], "height_ratio": float(c[2] / ext[2]),
                "radial_ratio": float(np.hypot(c[0], c[1]) / (0.5 * max(ext[0], ext[1])))}

    # ---------------------------------------------------------------- chapter interface
    def to_dict(self) -> dict:
        return {"params": self.params.to_dict(), "shares": self.shares(), "averages": self.averages(),
                "crosscheck": self.crosscheck(), "kettle_outermost": self.kettle_outermost(),
                "objects": self.objects, "fig2": {o: {t: v for t, v in d.items() if t != "points"}
                                                  for o, d in self.fig2.items()},
                "records": self.records, "t0_records": self.t0_records}

    def comparisons(self) -> list:
        from pacman_lab.core.paper_values import A2
        from pacman_lab.core.report import Comparison

        sh, av = self.shares(), self.averages()
        out = []
        for obj in self.params.objects:
            p = A2["table1"].get(obj)
            for label, key in (("A.1 method", "old_method"), ("MVBB method", "mvbb_method")):
                ours = sh[obj]["a1" if key == "old_method" else "mvbb"]
                out.append(Comparison(f"{obj}: stable share, {label}", p[key] if p else "n/a",
                                      None if ours["share"] is None else round(ours["share"], 1), unit="%",
                                      note=f"{ours['stable']}/{ours['trials']} trials"))
        pa = A2["table1"]["average"]
        out.append(Comparison("average (colander, cup, plate, pot): A.1 method", pa["old_method"],
                              None if av["a1:paper_objects"] is None else round(av["a1:paper_objects"], 1), unit="%"))
        out.append(Comparison("average (colander, cup, plate, pot): MVBB method", pa["mvbb_method"],
                              None if av["mvbb:paper_objects"] is None else round(av["mvbb:paper_objects"], 1), unit="%"))
        return out

    def tables(self) -> dict:
        from pacman_lab.core.paper_values import A2
        from pacman_lab.core.tables import markdown_table

        sh, av = self.shares(), self.averages()
        f = lambda v: "-" if v is None else f"{v:.1f}"  # noqa: E731
        rows = []
        for obj in self.params.objects:
            p = A2["table1"].get(obj)
            s = sh[obj]
            rows.append([obj, f(s["a1"]["share"]), p["old_method"].value if p else "n/a",
                         f(s["mvbb"]["share"]), p["mvbb_method"].value if p else "n/a",
                         f(s["mvbb_partial"]["share"]),
                         f"{s['a1']['trials']} / {s['mvbb']['trials']} / {s['mvbb_partial']['trials']}"])
        pa = A2["table1"]["average"]
        rows.append(["average (paper's 4 objects)", f(av["a1:paper_objects"]), pa["old_method"].value,
                     f(av["mvbb:paper_objects"]), pa["mvbb_method"].value, f(av["mvbb_partial:paper_objects"]), ""])
        rows.append(["average (all objects)", f(av["a1:all_objects"]), "", f(av["mvbb:all_objects"]), "",
                     f(av["mvbb_partial:all_objects"]), ""])
        t1 = markdown_table(["object", "A.1 ours %", "A.1 paper %", "MVBB ours %", "MVBB paper %",
                             "MVBB partial view ours %", "trials A.1 / MVBB / partial"], rows)
        drows = []
        for obj, o in self.objects.items():
            pv = o["pca_vs_minimum"]
            drows.append([obj, o["n_leaves"], len(o["candidates"]), sum(len(c["x_t"]) for c in o["candidates"]),
                          sum(c["draws"] for c in o["candidates"]), f"{pv['pca_volume'] * 1e3:.3f}",
                          f"{pv['min_volume'] * 1e3:.3f}", f"{pv['ratio']:.2f}", f"{o['plan_seconds']:.2f}"])
        t2 = markdown_table(["object", "boxes (leaves)", "boxes used", "candidates", "draws (incl. rejected)",
                             "PCA box volume (L)", "min box volume (L)", "PCA / min", "plan time s"], drows)
        cc = self.crosscheck()
        t3 = markdown_table(["", "SAPIEN penetrates (> tol)", "of"], [
            ["free by the 6-box check (every candidate)", cc["free_by_6box_but_sapien_penetrates"], cc["free_by_6box"]],
            ["colliding by the 6-box check", cc["colliding_by_6box_and_sapien_penetrates"], cc["colliding_by_6box"]],
            ["partial view: free by the 6-box check on the visible points", cc["partial_free_but_sapien_penetrates"],
             cc["partial_free_by_6box"]]])
        orows = []
        for obj, s in sh.items():
            for label in ("a1", "mvbb", "mvbb_partial"):
                if s[label]["trials"]:
                    orows.append([obj, label] + [s[label]["outcomes"].get(k, 0) for k in
                                                 ("stable", "dropped", "ejected", "out_of_reach", "interpenetration", "failed")])
        t4 = markdown_table(["object", "method", "stable", "dropped", "ejected", "out of reach", "interpenetration",
                             "failed"], orows)
        return {"Table I: stable-grasp share (ours beside the paper's)": t1,
                "Decomposition and candidates (full cloud)": t2,
                "6-box check against SAPIEN contact at t = 0": t3,
                "Trial outcomes": t4}

    def figures(self) -> dict:
        from . import figures as F

        figs = {"fig2_decompositions": F.fig2(self), "table1_bars": F.table1_bars(self)}
        if "kettle" in self.objects:
            figs["fig8_kettle_variations"] = F.fig8(self, "kettle")
        return figs

    def scenes(self) -> dict:
        try:
            from . import figures as F

            html = F.fig9_html(self, "kettle" if "kettle" in self.objects else self.params.objects[0])
        except ImportError:
            return {}
        obj = "kettle" if "kettle" in self.objects else self.params.objects[0]
        return {f"fig9_{obj}": html} if html else {}

    def checks(self, mode: str) -> dict:
        sh = self.shares()
        ok_all = all(r.get("status") == "ok" for r in self.records + self.t0_records)
        expected = {o: sum(len(c["x_t"]) for c in d["candidates"]) for o, d in self.objects.items()}
        c = {
            "every trial finished (none failed)": ok_all,
            "every box contains its points": all(d["boxes_ok"] for d in self.objects.values()),
            "accepted splits: children's volume < t x parent's": all(d["children_smaller"] for d in self.objects.values()),
            "every MVBB candidate is collision-free by the 6-box check": all(
                d["candidates_free"] for d in self.objects.values()),
            # reported, not asserted: with the mount box a flat approach (the plate) can run out of
            # collision-free draws (max_draws_per_box); the candidates table gives the counts
            "measured: every object got its n_candidates collision-free candidates": all(
                v == self.params.n_candidates for v in expected.values()),
            "no object got more than n_candidates candidates": all(
                v <= self.params.n_candidates for v in expected.values()),
            "every candidate went through the A.1 trial": all(
                sh[o]["mvbb"]["trials"] == expected[o] for o in self.params.objects),
            "candidate variations inside the scanned ranges": all(
                all(c_["x_range"][0] - 1e-12 <= x <= c_["x_range"][1] + 1e-12 for x in c_["x_t"])
                for d in self.objects.values() for c_ in d["candidates"]),
        }
        if mode == "paper":
            a1, mv = [sh[o]["a1"]["share"] for o in self.params.objects], [sh[o]["mvbb"]["share"] for o in self.params.objects]
            c["claim: A.2 Table I: MVBB beats the A.1 method on every object"] = all(
                m is not None and a is not None and m > a for a, m in zip(a1, mv))
            c["claim: A.2 Sec. IV: no MVBB trial starts in collision"] = sum(
                sh[o]["mvbb"]["outcomes"].get("interpenetration", 0) for o in self.params.objects) == 0
            ko = self.kettle_outermost()
            if ko is not None:
                c["claim: A.2 Sec. IV: the kettle's outermost box is an extremity (handle/spout: top 20 % or outer 20 %)"] = (
                    ko["height_ratio"] > 0.8 or ko["radial_ratio"] > 0.8)
        return c

    def discussion(self) -> str:
        from pacman_lab.core.paper_values import A2

        sh, av, cc = self.shares(), self.averages(), self.crosscheck()
        p = self.params
        L = []
        # share of (x_t, alpha_t) draws that the collision check let through, lowest object
        rates = {o: 100.0 * sum(len(c["x_t"]) for c in d["candidates"]) / max(1, sum(c["draws"] for c in d["candidates"]))
                 for o, d in self.objects.items()}
        tight = min(rates.items(), key=lambda kv: kv[1]) if rates else ("-", float("nan"))
        beats = [o for o in p.objects if sh[o]["mvbb"]["share"] is not None and sh[o]["a1"]["share"] is not None
                 and sh[o]["mvbb"]["share"] > sh[o]["a1"]["share"]]
        L.append(f"- **The claim 'MVBB beats the A.1 method on every object'** holds on {len(beats)} of "
                 f"{len(p.objects)} objects in this run ({', '.join(beats) or 'none'}).")
        pa = A2["table1"]
        s4o = sum(pa[o]["old_method"].value for o in PAPER_OBJECTS)
        s4m = sum(pa[o]["mvbb_method"].value for o in PAPER_OBJECTS)
        L.append(f"- **The paper's averages.** The mean of the four printed rows is {s4o / 4:.2f} % (A.1) and "
                 f"{s4m / 4:.2f} % (MVBB), while the table prints {pa['average']['old_method'].value} and "
                 f"{pa['average']['mvbb_method'].value}: a five-object mean would need a fifth row of "
                 f"{5 * pa['average']['old_method'].value - s4o:.1f} % / {5 * pa['average']['mvbb_method'].value - s4m:.1f} % "
                 "(presumably the kettle, which the text simulates but the extracted table does not list).")
        for obj in p.objects:
            o, s = self.objects[obj], sh[obj]
            pv = o["pca_vs_minimum"]
            first = o["tree"]["leaves"][o["order"][0]] if o["order"] else None
            L.append(f"- **{obj}** ({o['source']}{', stand-in' if o['is_stand_in'] else ''}): {o['n_leaves']} boxes at "
                     f"t = {p.t}; PCA box {pv['ratio']:.2f}x the minimum box's volume; "
                     + (f"outermost box {np.round(np.asarray(first['extents']) * 100, 1).tolist()} cm at "
                        f"{np.round(np.asarray(first['center']) * 100, 1).tolist()} cm; " if first else "")
                     + f"stable A.1 {s['a1']['stable']}/{s['a1']['trials']}, MVBB {s['mvbb']['stable']}/{s['mvbb']['trials']}"
                     + (f", partial view {s['mvbb_partial']['stable']}/{s['mvbb_partial']['trials']} "
                        f"({o['partial']['n_points']} depth points)" if "partial" in o else "") + ".")
        for label, name in (("a1", "A.1 sampler"), ("mvbb", "MVBB (full cloud)"), ("mvbb_partial", "MVBB (partial view)")):
            tot = Counter()
            for o in p.objects:
                tot.update(sh[o][label]["outcomes"])
            n = sum(tot.values())
            if n:
                L.append(f"- **Outcomes, {name}:** " + ", ".join(f"{k} {v} ({100 * v / n:.0f} %)" for k, v in tot.most_common())
                         + f" of {n} trials.")
        L.append(f"- **6-box check vs SAPIEN at t = 0.** {cc['free_by_6box_but_sapien_penetrates']} of "
                 f"{cc['free_by_6box']} candidates free by the 6-box check penetrate the object in SAPIEN by more than "
                 f"{1000 * p.physics.penetration_tol:.0f} mm (deepest {cc['max_penetration_free_mm']:.1f} mm); "
                 f"{cc['colliding_by_6box_and_sapien_penetrates']} of {cc['colliding_by_6box']} poses the 6-box check "
                 "rejects also penetrate in SAPIEN. "
                 + ("The check carries a 7th box for the flange mount behind the palm (``hand_mount_box``): with "
                    "the paper's 6 boxes alone, 504 of 1000 'free' candidates started interpenetrating, nearly all "
                    "through the mount, which is 66 mm thick against the palm's 36.5 mm (paper-scale run). The "
                    "rest comes from the object model: the cloud samples the scan's surface, SAPIEN collides with "
                    "its convex parts, which bulge past it by a few mm. With the mount a pose is rarely free "
                    f"({tight[1]:.1f} % of the draws on the {tight[0]}), hence ``max_draws_per_box`` = "
                    f"{p.max_draws_per_box}."
                    if p.hand_mount_box else
                    "The 6 boxes of the paper omit the flange mount behind the palm, which is thicker than the "
                    "palm (66 vs 36.5 mm), so many 'free' candidates start with the mount in the object."))
        L.append("- **Where we differ from the paper.** Algorithm 2 compares a1 + a2 across faces; we compare it "
                 "relative to each face's own bounding area (the literal version favours the smallest face, on "
                 "which every split of a filled projection ties). The hand frame H is A.1's palm contact frame "
                 "(x along the fingers, z the palm normal), "
                 + ("here with x across the palm (``x_across_palm``); " if p.x_across_palm else "")
                 + "rule 2's reference is the top-down approach -z_O. "
                 "The simulator is SAPIEN/PhysX with A.1's physics, not ADAMS.")
        if p.n_candidates < 200:
            L.append(f"- Reduced counts: {p.n_candidates} MVBB candidates and {p.a1_points * p.a1_rot} A.1 postures "
                     "per object (the paper: 200); the shares carry a large sampling error.")
        return "\n".join(L)
