"""Chapter 1.2.1 (A.1): batch grasp simulation of the Pisa/IIT SoftHand on kitchenware (Params, run, Results).

Reproduces A.1 Sec. V-VI: the first (spherical) sampling strategy and why it was abandoned,
the paper's 50 mesh points x 8 rotations, the neighbourhood clouds, Table I (successful
postures, points, clouds, best cloud), Table II (CQ eq. 3, closure index eq. 4, net force eq. 5),
Fig. 7 (free closure), Fig. 9 (cup: palm frames green/red) and a sensitivity study of the
stable share against friction and motor torque.

Trial: :func:`pacman_lab.softhand_grasping.trial.simulate_grasp` (physics in
:class:`PhysicsParams`); batches go through :mod:`pacman_lab.sim.grasp_trials` (shared with
A.2) to :func:`pacman_lab.sim.batch.run_batch` (two workers, resumable). Every number of the
tables is recomputed from the trial records kept in ``Results.records`` (:meth:`Results.trace`
names the records behind a metric).
"""

from __future__ import annotations

from collections import Counter, defaultdict
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from pacman_lab.core.interface import ChapterParams, param
from pacman_lab.core.paper_values import A1
from pacman_lab.core.runcache import cached_run
from pacman_lab.sim.grasp_trials import (NONEMPTY_OBJECT_NAMES, OBJECT_NAME, OBJECT_NAMES, is_known_object,
                                         run_trials)
from pacman_lab.sim.grasp_trials import is_stable as _stable
from pacman_lab.sim.grasp_trials import trial_input as _trial_input

from .indices import closure_index, cq_index, net_force
from .physics import PhysicsParams

_P = {k: v.value for k, v in A1["protocol"].items()}

__all__ = ["Params", "Results", "run", "PhysicsParams", "cq_index", "closure_index", "net_force", "NAME"]

NAME = "softhand_grasping"


@dataclass(frozen=True)
class Params(ChapterParams):
    """Every knob of the chapter (A.1 Sec. V unless stated)."""

    objects: tuple = param(tuple(A1["objects"]), each=True, nonempty=True, check=is_known_object,
                           text=NONEMPTY_OBJECT_NAMES, doc="A.1 Sec. VI: cup, pot, colander, plate")
    n_points: int = param(_P["random_points"], lo=1, doc="random mesh points per object (A.1 Sec. V: 50)")
    n_rot: int = param(_P["rotations"], lo=1, doc="rotations about the palm normal per point (8)")
    mesh_points: int = param(3000, lo=1, doc="surface points the n_points are drawn from (and neighbours searched in)")
    palm_offset: float = param(_P["palm_offset"], lo=0.0, unit="m",
                               doc="palm out along the outward normal (A.1 Sec. V: 5 mm)")
    neighbours_k: int = param(_P["neighbours_considered"], lo=1, doc="closest mesh points considered (40)")
    neighbours_choose: int = param(_P["neighbours_chosen"], lo=1, doc="of them, drawn at random (10)")
    max_clouds: int = param(1000, lo=0, doc="clouds per object (1000: every successful point, as the paper)")
    # first strategy (spherical coordinates around the object frame origin)
    sph_radii: tuple = param((0.08, 0.12, 0.16), each=True, lo=0.0, lo_open=True, unit="m",
                             doc="first strategy: sphere radii around the object frame origin")
    sph_n_az: int = param(8, lo=1, doc="first strategy: azimuths")
    sph_n_el: int = param(3, lo=1, doc="first strategy: elevations in 0-60 deg")
    sph_n_rot: int = param(2, lo=1, doc="first strategy: rotations about the palm normal")
    sph_objects: tuple = param(tuple(A1["objects"]), each=True, check=is_known_object, text=OBJECT_NAMES,
                               doc="first strategy's objects (empty: skipped)")
    # sensitivity study: friction x motor torque on one object's first postures. On our plate no
    # posture held at any cell (0/11 per cell, first paper-scale run), so it runs on the colander
    sens_object: str = param("colander", check=is_known_object, text=OBJECT_NAME,
                             doc="sensitivity study's object (the paper: over-closure on it)")
    sens_friction: tuple = param((0.5, 1.0, 1.5), each=True, lo=0.0, doc="sensitivity: friction values")
    sens_eta: tuple = param((1.5, 3.0, 4.5), each=True, lo=0.0, lo_open=True, unit="Nm",
                            doc="sensitivity: eta_max values, around our 3 Nm")
    sens_postures: int = param(96, lo=0, doc="sensitivity: first stage-1 postures per cell (0: no study)")
    physics: PhysicsParams = param(default_factory=PhysicsParams, check=lambda v: isinstance(v, PhysicsParams),
                                   text="a PhysicsParams", doc="the trial's physics (A.1 Sec. V)")
    workers: int = param(2, lo=1, doc="trial processes (the machine's 2 cores)")
    seed: int = param(0, lo=0, doc="root of every random stream (core.seeds)")

    def validate(self) -> None:
        super().validate()
        if self.neighbours_choose > self.neighbours_k:
            raise ValueError(f"Params.neighbours_choose = {self.neighbours_choose}: must be at most "
                             f"neighbours_k = {self.neighbours_k} (drawn among them)")
        if self.n_points > self.mesh_points:
            raise ValueError(f"Params.n_points = {self.n_points}: must be at most mesh_points = "
                             f"{self.mesh_points} (drawn among them)")

    @classmethod
    def paper(cls) -> "Params":
        """A.1 Sec. V: 50 points x 8 rotations = 400 postures per object, every successful
        point's neighbourhood (10 of 40 x 8)."""
        return cls()

    @classmethod
    def fast(cls) -> "Params":
        """The same code path on the cup only, with small counts and shorter phases
        (2.5 s + 1 s, ramp 1.2 s), to stay within 2 minutes on 2 cores."""
        return cls(objects=("cup",), n_points=3, n_rot=4, max_clouds=1, neighbours_choose=2,
                   sph_radii=(0.10,), sph_n_az=4, sph_n_el=1, sph_n_rot=1, sph_objects=("cup",),
                   sens_object="cup", sens_friction=(0.5, 1.0), sens_eta=(3.0,), sens_postures=2,
                   physics=PhysicsParams(phase1=2.5, phase2=1.0, ramp=1.2))


@cached_run("softhand_grasping")
def run(params: Params, out: Path | None = None, progress: bool = True) -> "Results":
    """Run the A.1 protocol (see the module docstring); ``out`` keeps the resumable caches."""
    from pacman_lab.core.seeds import rng as make_rng

    from .sampling import mesh_point_poses, mesh_points, neighbourhood, spherical_poses
    from .trial import free_closure, resolve_object

    ph = params.physics
    meshes: dict[str, dict] = {}
    stage1_inputs = []
    for obj in params.objects:
        om = resolve_object(obj)
        from pacman_lab.objects import load_object
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ko = load_object(obj)
        pts, nrm = mesh_points(ko.mesh, params.mesh_points, seed=params.seed)
        g = make_rng(params.seed, "a1", obj, "points")
        chosen = np.sort(g.choice(len(pts), size=min(params.n_points, len(pts)), replace=False))
        meshes[obj] = {"points": pts, "normals": nrm, "chosen": chosen, "source": om.source,
                       "is_stand_in": om.is_stand_in, "mass": om.mass, "n_parts": len(om.parts)}
        for i in chosen:
            for k, T in enumerate(mesh_point_poses(pts[i], nrm[i], params.n_rot, params.palm_offset)):
                stage1_inputs.append(_trial_input(obj, T, ph, stage="points", point=int(i), rot=k, cloud=-1))
    # first strategy, and the sensitivity grid: independent of the stage-1 outcomes, so they go
    # into the same batch (one worker pool start-up instead of three)
    sph_inputs = []
    for obj in params.sph_objects:
        centre = np.zeros(3)  # the object frame origin (A.1 Sec. V)
        az = np.linspace(0, 2 * np.pi, params.sph_n_az, endpoint=False)
        el = np.linspace(0.0, np.deg2rad(60.0), params.sph_n_el)
        for lab, T in spherical_poses(centre, params.sph_radii, az, el, params.sph_n_rot):
            sph_inputs.append(_trial_input(obj, T, ph, stage="spherical", **lab))
    sens_inputs = _sensitivity_inputs(params, stage1_inputs)
    main = run_trials(stage1_inputs + sph_inputs + sens_inputs, out, "a1_main", params.workers, progress)
    stage1 = [r for r in main if r["inputs"]["stage"] == "points"]

    # neighbourhood clouds around every successful point
    cloud_inputs = []
    for obj in params.objects:
        good = sorted({r["inputs"]["point"] for r in stage1 if r["inputs"]["object"] == obj and _stable(r)})
        pts, nrm = meshes[obj]["points"], meshes[obj]["normals"]
        for c, i in enumerate(good[: params.max_clouds]):
            g = make_rng(params.seed, "a1", obj, "cloud", int(i))
            for j in neighbourhood(pts, i, g, params.neighbours_k, params.neighbours_choose):
                for k, T in enumerate(mesh_point_poses(pts[j], nrm[j], params.n_rot, params.palm_offset)):
                    cloud_inputs.append(_trial_input(obj, T, ph, stage="cloud", point=int(j), rot=k, cloud=int(i)))
    clouds = run_trials(cloud_inputs, out, "a1_clouds", params.workers, progress)

    t, q, q_full = free_closure(ph)
    from .trial import hand_model

    hand = hand_model(ph.sr_joints)
    fc = {"t": t.tolist(), "q": q.tolist(), "q_star": hand.steady_state(ph.eta_max).tolist(),
          "q_final_full": q_full.tolist(), "primary_names": hand.primary_names,
          "twin_residual": hand.twin_residual(q_full)}
    meshes_out = {o: {"points": m["points"].tolist(), "normals": m["normals"].tolist(), "chosen": m["chosen"].tolist(),
                      "source": m["source"], "is_stand_in": m["is_stand_in"], "mass": m["mass"],
                      "n_parts": m["n_parts"]} for o, m in meshes.items()}
    return Results(params=params, records=main + clouds, free_closure=fc, meshes=meshes_out)


def _sensitivity_inputs(params: Params, stage1_inputs: list) -> list:
    """Friction x eta_max grid on the first ``sens_postures`` stage-1 postures of one object."""
    from pacman_lab.core.seeds import rng as make_rng

    from .sampling import mesh_point_poses, mesh_points

    base = [d for d in stage1_inputs if d["object"] == params.sens_object][: params.sens_postures]
    if not base:  # the object is not in the main protocol: use its first mesh points
        from pacman_lab.objects import load_object

        pts, nrm = mesh_points(load_object(params.sens_object).mesh, params.mesh_points, seed=params.seed)
        g = make_rng(params.seed, "a1", params.sens_object, "points")
        for i in np.sort(g.choice(len(pts), size=params.sens_postures, replace=False)):
            T = mesh_point_poses(pts[i], nrm[i], 1, params.palm_offset)[0]
            base.append({"palm_pose": T.tolist(), "point": int(i), "rot": 0})
    out = []
    for mu in params.sens_friction:
        for eta in params.sens_eta:
            phx = params.physics.with_(friction=float(mu), eta_max=float(eta))
            for b in base:
                out.append(_trial_input(params.sens_object, np.asarray(b["palm_pose"]), phx, stage="sensitivity",
                                        point=b["point"], rot=b["rot"], friction=float(mu), eta=float(eta)))
    return out


@dataclass
class Results:
    params: Params
    records: list  # every trial record (batch runner layout)
    free_closure: dict
    meshes: dict

    # ------------------------------------------------------------------ derived numbers
    def _recs(self, stage: str, obj: str | None = None) -> list:
        return [r for r in self.records if r["inputs"]["stage"] == stage and (obj is None or r["inputs"]["object"] == obj)]

    def failures(self) -> dict:
        """Per object, the stage-1 postures that ran (not skipped) and did not hold: how they
        ended, and how many of the drops had >= 2 hand links on the object at the end of phase
        1 (on the support) but none at the end (the fingers reached it and it fell anyway)."""
        out = {}
        for obj in self.params.objects:
            ran = [r for r in self._recs("points", obj) if r.get("status") == "ok" and r.get("outcome") != "interpenetration"]
            bad = [r for r in ran if not _stable(r)]
            drops = [r for r in bad if r.get("outcome") == "dropped"]
            reached = [r for r in drops if len(r["metrics"].get("phase1_touching") or []) >= 2
                       and not r["metrics"].get("touching")]
            out[obj] = {"ran": len(ran), "not_stable": len(bad), "by_outcome": dict(Counter(r.get("outcome") for r in bad)),
                        "dropped_after_reaching": len(reached)}
        return out

    def table1(self) -> dict:
        """Per object: successful postures / points, clouds and best cloud (A.1 Table I), from
        the point and cloud stages."""
        out = {}
        for obj in self.params.objects:
            recs = self._recs("points", obj) + self._recs("cloud", obj)
            stable = [r for r in recs if _stable(r)]
            by_cloud = defaultdict(list)
            for r in self._recs("cloud", obj):
                by_cloud[r["inputs"]["cloud"]].append(r)
            cloud_stable = {c: sum(_stable(r) for r in rs) for c, rs in by_cloud.items()}
            best = max(cloud_stable, key=lambda c: (cloud_stable[c], -c)) if cloud_stable else None
            out[obj] = {
                "trials": len(recs),
                "skipped_interpenetration": sum(r.get("outcome") == "interpenetration" for r in recs),
                "failed": sum(r.get("status") != "ok" for r in recs),
                "successful_postures": len(stable),
                "successful_points": len({r["inputs"]["point"] for r in stable}),
                "clouds": len(by_cloud),
                "best_cloud": cloud_stable[best] if best is not None else 0,
                "best_cloud_id": best,
                "best_cloud_tested": len(by_cloud[best]) if best is not None else 0,
                "stage1_success_rate": (sum(_stable(r) for r in self._recs("points", obj))
                                        / max(1, len(self._recs("points", obj)))),
            }
        return out

    def table2(self) -> dict:
        """Per object: CQ (eq. 3, best cloud), CI (eq. 4) and NF (eq. 5) min-max over stable grasps."""
        t1 = self.table1()
        out = {}
        for obj in self.params.objects:
            stable = [r for r in self._recs("points", obj) + self._recs("cloud", obj) if _stable(r)]
            ci = [r["metrics"]["closure_index"] for r in stable]
            nf = [r["metrics"]["net_force"] for r in stable]
            nff = [r["metrics"]["net_force_fingers"] for r in stable]
            palm = [r["metrics"]["palm_force_share"] for r in stable]
            rng_ = lambda v: (float(min(v)), float(max(v))) if v else (None, None)
            tested = t1[obj]["best_cloud_tested"]
            out[obj] = {
                "cq_index": cq_index(t1[obj]["best_cloud"], tested) if tested else None,
                "closure_index": rng_(ci), "net_force": rng_(nf), "net_force_fingers": rng_(nff),
                "palm_force_share_mean": float(np.mean(palm)) if palm else None,
            }
        return out

    def spherical_counts(self) -> dict:
        out = {}
        for obj in self.params.sph_objects:
            recs = self._recs("spherical", obj)
            c = Counter(r.get("outcome") if r.get("status") == "ok" else "failed" for r in recs)
            out[obj] = {"trials": len(recs), **{k: c.get(k, 0) for k in
                                               ("interpenetration", "out_of_reach", "ejected", "dropped", "stable", "failed")}}
        return out

    def sensitivity(self) -> dict:
        cells = defaultdict(list)
        for r in self._recs("sensitivity"):
            cells[(r["inputs"]["friction"], r["inputs"]["eta"])].append(r)
        out = {}
        for (mu, eta), rs in sorted(cells.items()):
            run_ = [r for r in rs if r.get("outcome") != "interpenetration"]
            st = [r for r in run_ if _stable(r)]
            out[f"mu={mu:g}, eta={eta:g}"] = {
                "friction": mu, "eta": eta, "trials": len(run_), "stable": len(st),
                "stable_share": len(st) / len(run_) if run_ else None,
                "closure_index_mean": float(np.mean([r["metrics"]["closure_index"] for r in st])) if st else None,
            }
        return out

    def timing(self) -> dict:
        ok = [r for r in self.records if r.get("status") == "ok" and r["metrics"].get("sim_time", 0) > 1.0]
        sim = sum(r["metrics"]["sim_time"] for r in ok)
        wall = sum(r["metrics"]["wall_time"] for r in ok)
        step = sum(r["metrics"]["step_time"] for r in ok)
        return {"full_trials": len(ok), "sim_to_wall": sim / wall if wall else None,
                "physx_share": step / wall if wall else None}

    def trace(self, obj: str, metric: str) -> list[str]:
        """Keys of the trial records a Table I/II entry of ``obj`` is computed from."""
        recs = self._recs("points", obj) + self._recs("cloud", obj)
        if metric in ("successful_postures", "successful_points", "closure_index", "net_force"):
            return [r["key"] for r in recs if _stable(r)]
        if metric in ("best_cloud", "cq_index"):
            best = self.table1()[obj]["best_cloud_id"]
            return [r["key"] for r in recs if r["inputs"]["stage"] == "cloud" and r["inputs"]["cloud"] == best]
        if metric == "clouds":
            return [r["key"] for r in recs if r["inputs"]["stage"] == "cloud"]
        raise KeyError(f"unknown metric {metric!r}")

    # ------------------------------------------------------------------ chapter interface
    def to_dict(self) -> dict:
        return {"params": asdict(self.params), "table1": self.table1(), "table2": self.table2(),
                "spherical": self.spherical_counts(), "sensitivity": self.sensitivity(), "timing": self.timing(),
                "free_closure": self.free_closure,
                "objects": {o: {k: v for k, v in m.items() if k not in ("points", "normals")} for o, m in self.meshes.items()},
                "records": self.records}

    def comparisons(self) -> list:
        from pacman_lab.core.report import Comparison

        out = []
        t1, t2 = self.table1(), self.table2()
        for obj in self.params.objects:
            p1, p2 = A1["table1"].get(obj), A1["table2"].get(obj)
            if p1 is None:
                continue
            for k in ("successful_postures", "successful_points", "clouds", "best_cloud"):
                out.append(Comparison(f"{obj}: {k.replace('_', ' ')}", p1[k], t1[obj][k]))
            out.append(Comparison(f"{obj}: CQ index", p2["cq_index"], t2[obj]["cq_index"]))
            out.append(Comparison(f"{obj}: closure index min-max", p2["closure_index"], t2[obj]["closure_index"]))
            out.append(Comparison(f"{obj}: net force min-max", p2["net_force"], t2[obj]["net_force"],
                                  note="ours includes palm contacts; fingers only: "
                                       f"{_fmt_range(t2[obj]['net_force_fingers'])}"))
        return out

    def tables(self) -> dict:
        from pacman_lab.core.tables import markdown_table

        t1, t2 = self.table1(), self.table2()
        rows1, rows2 = [], []
        na = {"value": "n/a"}
        for obj in self.params.objects:
            p1 = A1["table1"].get(obj) or defaultdict(lambda: type("NA", (), na)())
            p2 = A1["table2"].get(obj) or defaultdict(lambda: type("NA", (), {"value": None})())
            rows1.append([obj] + [f"{t1[obj][k]} ({p1[k].value})" for k in
                                  ("successful_postures", "successful_points", "clouds", "best_cloud")]
                         + [t1[obj]["trials"], t1[obj]["skipped_interpenetration"]])
            cq = t2[obj]["cq_index"]
            rows2.append([obj, f"{'-' if cq is None else f'{cq:.1f}'} ({p2['cq_index'].value or 'n/a'})",
                          f"{_fmt_range(t2[obj]['closure_index'])} ({_fmt_range(p2['closure_index'].value)})",
                          f"{_fmt_range(t2[obj]['net_force'])} ({_fmt_range(p2['net_force'].value)})",
                          _fmt_range(t2[obj]["net_force_fingers"]),
                          "-" if t2[obj]["palm_force_share_mean"] is None else f"{t2[obj]['palm_force_share_mean']:.2f}"])
        sph = self.spherical_counts()
        rows3 = [[o] + [c[k] for k in ("trials", "interpenetration", "out_of_reach", "ejected", "dropped", "stable", "failed")]
                 for o, c in sph.items()]
        sens = self.sensitivity()
        rows4 = [[v["friction"], v["eta"], v["trials"], v["stable"],
                  "-" if v["stable_share"] is None else f"{100 * v['stable_share']:.0f} %",
                  "-" if v["closure_index_mean"] is None else f"{v['closure_index_mean']:.0f}"] for v in sens.values()]
        rows0 = [[o, m["source"], "yes" if m["is_stand_in"] else "no", m["n_parts"], f"{m['mass']:.2f}",
                  len(m["points"])] for o, m in self.meshes.items()]
        return {
            "Objects (deliverable name -> asset)": markdown_table(
                ["object", "asset", "stand-in", "convex parts", "mass (kg)", "mesh points"], rows0),
            "Table I (ours, paper in brackets)": markdown_table(
                ["object", "successful postures", "successful points", "clouds", "best cloud", "trials", "skipped (interpenetration)"], rows1),
            "Table II (ours, paper in brackets)": markdown_table(
                ["object", "CQ index %", "closure index % min-max", "net force N min-max (palm incl.)",
                 "net force N, fingers only", "palm share of |f|"], rows2),
            "First strategy (spherical coordinates)": markdown_table(
                ["object", "trials", "interpenetration", "out of reach", "ejected", "dropped", "stable", "failed"], rows3),
            f"Sensitivity on the {self.params.sens_object}": markdown_table(
                ["friction", "eta_max (Nm)", "trials run", "stable", "stable share", "mean CI % (stable)"], rows4),
        }

    def figures(self) -> dict:
        from . import figures as F

        figs = {"fig7_free_closure": F.free_closure_figure(self.free_closure, self.params.physics),
                "torque_curve": F.torque_curve_figure(self.params.physics)}
        obj = "cup" if "cup" in self.params.objects else self.params.objects[0]
        figs["fig9_palm_frames"] = F.fig9(self, obj)
        if self.sensitivity():
            figs["sensitivity"] = F.sensitivity_figure(self.sensitivity(), self.params.sens_object)
        return figs

    def scenes(self) -> dict:
        from . import figures as F

        html = F.gallery_html(self, max_grasps=6)
        return {"stable_grasps": html} if html else {}

    def checks(self, mode: str) -> dict:
        fc = self.free_closure
        q, qs = np.asarray(fc["q"][-1]), np.asarray(fc["q_star"])
        t1 = self.table1()
        ok = [r for r in self.records if r.get("status") == "ok"]
        stable = [r for r in ok if r["outcome"] == "stable"]
        c = {
            "every trial finished (none failed)": len(ok) == len(self.records),
            "free closure within 2 % of q* = E^-1 R^T eta (clipped)":
                bool(np.all(np.abs(q - qs) <= 0.02 * np.maximum(np.abs(qs), 0.1))),
            "stable grasps: object slower than the tolerance and touched by >= 2 links":
                all(r["metrics"]["object_speed"] < self.params.physics.speed_tol and len(r["metrics"]["touching"]) >= 2
                    for r in stable),
            # PhysX lets a joint pass its limit by a hair under load: in the paper-scale run 7 of
            # 683 stable grasps read 100.00002-100.018 % (measured); more than 0.05 % would be a bug
            "closure index within [0, 100] % (0.05 % joint-limit overshoot allowed)":
                all(0 <= r["metrics"]["closure_index"] <= 100.05 for r in stable),
            "Table I recomputed from the trial records": all(
                len(self.trace(o, "successful_postures")) == t1[o]["successful_postures"] for o in self.params.objects),
            "stage 1 ran n_points x n_rot postures per object": all(
                len(self._recs("points", o)) == len(self.meshes[o]["chosen"]) * self.params.n_rot for o in self.params.objects),
        }
        if mode == "paper":
            sph = self.spherical_counts()
            tot = sum(v["trials"] for v in sph.values())
            bad = sum(v["interpenetration"] + v["out_of_reach"] + v["ejected"] for v in sph.values())
            c["claim: A.1 Sec. V: most spherical-strategy starts interpenetrate, are out of reach or eject"] = tot > 0 and bad / tot > 0.5
            c["claim: A.1 Sec. V: the mesh-point strategy finds stable grasps on every object"] = all(
                t1[o]["successful_postures"] > 0 for o in self.params.objects)
            rate1 = sum(t1[o]["successful_postures"] for o in self.params.objects)
            c["claim: A.1 Sec. V: neighbourhoods of successful points are richer than random points"] = all(
                (t1[o]["best_cloud"] / max(1, t1[o]["best_cloud_tested"])) >= t1[o]["stage1_success_rate"]
                for o in self.params.objects if t1[o]["clouds"] > 0) and rate1 > 0
        return c

    def discussion(self) -> str:
        t1, t2, sph, tm = self.table1(), self.table2(), self.spherical_counts(), self.timing()
        lines = []
        for obj in self.params.objects:
            m = self.meshes[obj]
            p1 = A1["table1"].get(obj)
            paper = p1["successful_postures"].value if p1 else "n/a"
            lines.append(
                f"- **{obj}** ({m['source']}{', stand-in' if m['is_stand_in'] else ''}; {m['n_parts']} convex parts, "
                f"{m['mass']:.2f} kg): {t1[obj]['successful_postures']} stable postures out of {t1[obj]['trials']} trials "
                f"(paper {paper}); {t1[obj]['skipped_interpenetration']} starts skipped for "
                f"interpenetration; stage-1 success rate {100 * t1[obj]['stage1_success_rate']:.0f} %.")
        for obj, f in self.failures().items():
            if f["ran"] and t1[obj]["stage1_success_rate"] < 0.05:
                outs = ", ".join(f"{n} {k}" for k, n in sorted(f["by_outcome"].items(), key=lambda kv: -kv[1]))
                lines.append(
                    f"- **Why so few on the {obj}.** Of its {f['ran']} stage-1 postures that ran, {f['not_stable']} did "
                    f"not hold ({outs}); in {f['dropped_after_reaching']} of the drops two or more hand links touched "
                    "the object at the end of phase 1, on the support, and none at the end: the fingers reach it "
                    "but do not hold it once the support is removed (too little enclosure or too little grip; "
                    "see the solver sensitivity below).")
        share = [t2[o]["palm_force_share_mean"] for o in self.params.objects if t2[o]["palm_force_share_mean"] is not None]
        lines.append(
            "- **Net force and the palm.** The paper's simulator did not measure the palm force (A.1 Sec. VI). We do: "
            "the net force column (eq. 5) sums the contact forces of every hand link including the palm; the "
            "'fingers only' column omits the palm link, as the paper did"
            + (f"; on average the palm carries {100 * np.mean(share):.0f} % of the contact force magnitude in our stable grasps."
               if share else "."))
        ph = self.params.physics
        if ph.sr_joints == "single":
            from pacman_lab.robots.softhand import single_sr_fingertip_offsets

            off = single_sr_fingertip_offsets()
            long_ = max(v for f, v in off.items() if f != "thumb")
            lines.append(
                "- **Soft-rolling joints.** Our hand closes each soft-rolling joint of the SoftHand as one revolute "
                "joint of 0-90 deg midway between the two rolling axes (19 joints), where the paper's ADAMS model has "
                "two joints and a virtual link per SR joint, kept equal by a gear wheel (A.1 Fig. 5). The fingertips "
                f"lie within {1e3 * long_:.1f} mm (the thumb {1e3 * off['thumb']:.1f} mm) of the two-joint chain's at full "
                "flexion. The two-joint model is kept "
                "(`PhysicsParams(sr_joints='twin')`; Vito's hands in chapter 1.2.6 use it), but its 2.5 g virtual "
                "links under stiff drives let PhysX deliver only a fraction of the synergy's squeeze at a usable "
                f"step, and it costs 1.6x the stepping (`PhysicsParams` and `benchmarks/bench_softhand_fidelity.py`). "
                f"Each finger joint carries {ph.joint_armature:g} kg m^2 of armature for the actuation's reflected "
                "inertia; it lets the solver converge on the squeeze within the step.")
        tw = [r["metrics"]["twin_residual"] for r in self.records if r.get("outcome") == "stable"]
        if tw and ph.sr_joints == "twin":
            lines.append(
                f"- **Twin joints.** In the stable grasps max |q_a - q_b| over the 14 soft-rolling joints has median "
                f"{np.median(tw):.2f} rad and maximum {max(tw):.2f} rad (free closure: "
                f"{self.free_closure['twin_residual']:.3f} rad). The coupling spring "
                f"({self.params.physics.twin_coupling:g} Nm/rad) stands in for the ADAMS gear-wheel constraint but does "
                "not keep the halves equal under contact loads; a stiffer spring (100 Nm/rad) dropped every grasp we "
                "tried it on and PhysX fixed tendons diverged, so this stays an open difference from the paper's model.")
        tot = sum(v["trials"] for v in sph.values())
        if tot:
            bad = sum(v["interpenetration"] + v["out_of_reach"] + v["ejected"] for v in sph.values())
            lines.append(f"- **First strategy.** {bad} of {tot} spherical-coordinate starts ({100 * bad / tot:.0f} %) "
                         "interpenetrated, were out of reach or ejected the object, the paper's reason to abandon it.")
        sens = self.sensitivity()
        if sens:
            best = max(sens.values(), key=lambda v: v["stable_share"] or 0)
            lines.append(f"- **Sensitivity** ({self.params.sens_object}): the stable share ranges over "
                         + ", ".join(f"{k}: {_pct(v['stable_share'])}" for k, v in sens.items())
                         + f"; the best cell is friction {best['friction']:g}, eta {best['eta']:g} Nm.")
        lines.append(
            "- **Why the numbers differ.** Our hand is a primitive-shape model built from published dimensions "
            "(boxes for phalanges, 17 mm knuckle offset estimated), the objects are PaCMan scans decomposed into convex "
            "parts or procedural stand-ins (not the paper's CAD meshes), friction is 1.0 rather than ADAMS' tuned contact, "
            "and the torque curve is ours (linear ramp to "
            f"{self.params.physics.eta_max:g} Nm in {self.params.physics.ramp:g} s); the paper does not publish its curve.")
        more = [o for o in self.params.objects if A1["table1"].get(o)
                and t1[o]["successful_postures"] > A1["table1"][o]["successful_postures"].value]
        nf_hi = {o: t2[o]["net_force_fingers"][1] for o in self.params.objects
                 if A1["table2"].get(o) and t2[o]["net_force_fingers"][1] is not None}
        if more and nf_hi:
            paper_hi = max(A1["table2"][o]["net_force"].value[1] for o in nf_hi)
            lines.append(
                f"- **More stable grasps than the paper's** ({', '.join(more)}). Our grasps squeeze much harder: the "
                f"fingers-only net force (eq. 5) of our stable grasps reaches {max(nf_hi.values()):.0f} N where the "
                f"paper's stays at or below {paper_hi:g} N. The paper gives neither its motor torque nor its contact "
                f"model, so we keep eta_max = {self.params.physics.eta_max:g} Nm (the torque that closes the free hand to "
                "its limits, Fig. 7) rather than tune to its counts; a firmer grip and friction 1.0 hold postures an "
                "ADAMS hand with a weaker squeeze or softer contacts would lose. The sensitivity grid shows how the "
                "stable share moves with friction and torque.")
        fid = fidelity_summary()
        if fid:
            lines.append(f"- **Solver sensitivity** (`benchmarks/bench_softhand_fidelity.py`). {fid}")
        if tm["sim_to_wall"]:
            lines.append(f"- **Speed.** {tm['full_trials']} full trials ran at {tm['sim_to_wall']:.1f}x real time per "
                         f"worker; {100 * tm['physx_share']:.0f} % of the wall time was spent in PhysX stepping.")
        if self.params.n_points < 50:
            lines.append(f"- Fast mode: {self.params.n_points} points x {self.params.n_rot} rotations on "
                         f"{', '.join(self.params.objects)} only; the counts are not comparable with the paper's.")
        return "\n".join(lines)


def fidelity_summary() -> str | None:
    """A few sentences from ``benchmarks/results/softhand_fidelity.json`` (the same postures
    under the chosen solver settings, fine-step references and the former twin setting), or
    None without it."""
    import json

    from pacman_lab.core.paths import REPO_ROOT

    path = REPO_ROOT / "benchmarks" / "results" / "softhand_fidelity.json"
    if not path.is_file():
        return None
    data = json.loads(path.read_text())
    if "references" not in data:  # a record of the benchmark before its settings were named
        return None
    ref, chosen = data["references"][0], data["settings"][1]
    former = next((s for s in data["settings"] if s.startswith("former")), None)
    parts = []
    for obj, d in data["objects"].items():
        r, c = d["rows"][ref], d["rows"][chosen]
        txt = (f"{obj}: {c['stable']}/{c['postures']} stable at our setting ({c['sim_to_cpu']:.1f}x real time per "
               f"core), {r['stable']}/{r['postures']} at 1/1000 s and 30 iterations (outcome agreement "
               f"{100 * c['agreement'][ref]:.0f} %)")
        if former:
            f = d["rows"][former]
            txt += f", {f['stable']}/{f['postures']} with the former twin-joint setting ({f['sim_to_cpu']:.1f}x)"
        parts.append(txt)
    return ("The same postures under other solver settings: "
            + "; ".join(parts) + ".")


def _pct(x) -> str:
    return "-" if x is None else f"{100 * x:.0f} %"


def _fmt_range(v) -> str:
    if v is None or v[0] is None:
        return "-"
    return f"{v[0]:.0f}-{v[1]:.0f}"
