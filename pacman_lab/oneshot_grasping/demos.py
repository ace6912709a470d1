"""The five training grasps (A.3 Sec. 5.1, Fig. 8), authored in SAPIEN instead of demonstrated.

The paper's grasps were "demonstrated kinesthetically by a human operator" on four training
objects, the hand pose "recorded at five points along the trajectory on the final approach from
a pre-grasp position" (Sec. 5.1). We have no operator, so each grasp is *authored*:

1. the wrist is placed relative to a feature of the training object (a rim, a handle bar, the
   body of a tube): a site ``s`` on the scan, a closing axis ``x_h`` across the feature, the
   finger direction ``y_h``, and the hand-frame point ``c`` that should coincide with ``s``
   (between thumb and fingers); wrist = (R, s - R c) with R = [x_h, y_h, x_h x y_h];
2. in SAPIEN the hand starts at the pre-grasp (``standoff`` back along the approach axis, in the
   preshape), moves to the wrist pose under the guarded, compliant motion of
   :class:`pacman_lab.sim.dexterous.DexterousSim`, then closes each finger towards its target
   until it touches the object (the finger stops there): the final joint angles are the
   demonstrated configuration h_c^g;
3. the five recorded approach poses interpolate pre-grasp -> grasp (wrist) and preshape -> h_c^g
   (fingers); the first is the pre-grasp;
4. the grasp must hold in the same lift-and-hold trial as the test grasps
   (:func:`pacman_lab.sim.dexterous.grasp_trial`). A small, fixed list of offsets of the site
   (``search``) is tried in order and the first that holds is the demonstration: the analogue of
   an operator adjusting the hand (each list starts with the placement that held when the specs
   were written; the rest stay as fall-backs). If none holds, :class:`DemonstrationError` names
   the grasp.

Objects (the paper names a bowl for pinch-with-support and a vitamin tube for pinch, Sec. 6 and
Fig. 5; the other two objects are not named). Our four, all PaCMan scans; the three open
containers are turned over (``flip``) because their scans' object frames have the opening down:

- ``plastic_bowl_size_2`` (a 24 cm, 8 cm deep bowl: the 5 cm ceramic bowl is too shallow for the
  fingers of this hand to reach below its rim from above without touching the table): *pinch
  with support*, the thumb inside the rim, index and middle outside (the paper's bowl);
- ``cyl_w_closed_handle`` (the mug A.1/A.2 call "cup"): *handle*, the handle's outer bar between
  the thumb and the fingers, from above;
- ``matte_without_handle`` (an 8 cm plastic beaker, the closest scan to a tube): *pinch* (thumb
  and index on the rim; it stands in for the paper's vitamin tube) and *power-tube* (the whole
  hand around the body, slid in from the side), so one object carries two grasps as in the paper
  (4 objects, 5 grasps);
- ``container_with_handle`` (a 19 x 15 x 14 cm box-like container): *power-box*, the four
  fingers and the palm side on its outer wall, the thumb over the rim inside.

The fingers approach a rim along the wall (the wall's slope is measured on the scan), so a
sloped bowl wall is followed rather than hit.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from pacman_lab.sim.dexterous import DexterousSim, HandPhysics, grasp_trial

__all__ = ["GRASP_TYPES", "DemoSpec", "Demonstration", "DemonstrationError", "DEMO_SPECS", "author_demo",
           "training_objects", "wrist_from_site"]

#: A.3 Fig. 8 order
GRASP_TYPES = ("pinch_with_support", "power_box", "handle", "pinch", "power_tube")
FINGERS = ("thumb", "index", "middle", "ring", "little")


class DemonstrationError(RuntimeError):
    """An authored training grasp does not hold in the lift test."""


def _hand(**per_finger) -> np.ndarray:
    """20-vector from per-finger (abd, prox, mid) triples; the distal angle copies mid."""
    q = np.zeros(20)
    for i, f in enumerate(FINGERS):
        a, p, m = per_finger.get(f, (0.0, 0.0, 0.0))
        q[4 * i:4 * i + 4] = (a, p, m, m)
    return q


@dataclass(frozen=True)
class DemoSpec:
    """How one training grasp is placed (see the module docstring)."""

    name: str  # grasp type
    object: str
    site: str  # "rim", "handle", "body"
    closing_axis: str  # "inward" / "outward" (radially, hand x), "across_handle"
    finger_dir: str  # "down" or "tangent"
    c: tuple  # hand-frame point put on the site (m)
    q_pre: np.ndarray
    q_close: np.ndarray
    approach_axis: str  # hand axis the approach moves along: "x" (palm normal), "y" (fingers) or "z"
    depth: float = 0.015  # m below the rim top / along the feature
    standoff: float = 0.08  # m, pre-grasp distance back along the approach
    flip: bool = False  # the scan's object frame has the opening down: turn it over to stand it up
    search: tuple = ((0.0, 0.0, 0.0),)  # site offsets (hand frame, m) tried in order
    why: str = ""


_OPEN = _hand()
_CURL = (0.0, 1.45, 1.1)  # a finger kept out of the way, curled against the palm
_PRE = (0.0, 0.15, 0.05)  # a finger slightly flexed, so its tip clears the table
_SHUT = (0.0, 1.3, 1.0)  # closing target (a finger stops earlier, at contact)
_SEARCH = ((0, 0, 0), (0.01, 0, 0), (-0.01, 0, 0), (0, -0.01, 0), (0, 0.01, 0), (0.01, -0.01, 0),
           (-0.01, -0.01, 0), (0, 0, 0.01), (0, 0, -0.01))
DEMO_SPECS: tuple[DemoSpec, ...] = (
    DemoSpec("pinch_with_support", "plastic_bowl_size_2", "rim", "inward", "down", (0.065, 0.18, -0.03),
             _hand(thumb=(0.0, 0.2, 0.1), index=_PRE, middle=_PRE, ring=_CURL, little=_CURL),
             _hand(thumb=_SHUT, index=_SHUT, middle=_SHUT, ring=_CURL, little=_CURL),
             "y", depth=0.025, search=_SEARCH, flip=True,
             why="A.3 Sec. 6 adapts pinch-with-support 'from bowl': thumb inside the rim, index and middle "
                 "outside"),
    DemoSpec("power_box", "container_with_handle", "rim", "inward", "down", (0.045, 0.18, -0.01),
             _hand(index=_PRE, middle=_PRE, ring=_PRE, little=_PRE),
             _hand(thumb=_SHUT, index=_SHUT, middle=_SHUT, ring=_SHUT, little=_SHUT),
             "y", depth=0.025, search=_SEARCH, flip=True,
             why="the box-like container's wall in the whole hand: four fingers outside, the thumb inside"),
    DemoSpec("handle", "cyl_w_closed_handle", "handle", "across_handle", "down", (0.065, 0.18, -0.03),
             _hand(index=_PRE, middle=_PRE, ring=_CURL, little=_CURL),
             _hand(thumb=_SHUT, index=_SHUT, middle=_SHUT, ring=_CURL, little=_CURL),
             "y", depth=0.03, search=((-0.01, -0.01, 0),) + _SEARCH + ((0, -0.02, 0), (0.01, -0.02, 0)), flip=True,
             why="the mug's closed handle (the scan A.1/A.2 call 'cup'), its outer bar between thumb and fingers"),
    DemoSpec("pinch", "matte_without_handle", "rim", "inward", "down", (0.065, 0.18, -0.03),
             _hand(index=_PRE, middle=_CURL, ring=_CURL, little=_CURL),
             _hand(thumb=_SHUT, index=_SHUT, middle=_CURL, ring=_CURL, little=_CURL),
             "y", depth=0.01, search=((0.01, -0.01, 0),) + _SEARCH,
             why="thumb-index pinch of a tube's rim (the paper's vitamin tube; our closest scan is a beaker)"),
    DemoSpec("power_tube", "matte_without_handle", "body", "inward", "tangent", (0.065, 0.16, 0.0),
             _OPEN, _hand(thumb=_SHUT, index=_SHUT, middle=_SHUT, ring=_SHUT, little=_SHUT),
             "y", depth=0.025, search=((0, 0, 0), (0, 0.01, 0), (0.005, 0.01, 0), (0, 0, 0.005), (0.005, 0.015, 0),
                                       (-0.005, 0.01, 0), (0, 0.02, 0), (0.01, 0.01, 0)),
             why="the whole hand around the beaker's body, slid in from the side along the fingers: "
                 "fingers on the near side, the thumb on the far side"),
)


def training_objects() -> tuple[str, ...]:
    """The four training objects (in Fig. 8 order of first use)."""
    out = []
    for s in DEMO_SPECS:
        if s.object not in out:
            out.append(s.object)
    return tuple(out)


@dataclass
class Demonstration:
    """One authored grasp: wrist and hand at the grasp, the five approach poses, the trial."""

    name: str
    object: str
    object_pose: np.ndarray  # 4x4, on the table
    wrist: np.ndarray  # 4x4, world
    q: np.ndarray  # (20,) HAND_JOINTS order, at contact (h_c^g)
    approach: list  # [(wrist 4x4, q (20,)), ...] five poses, pre-grasp first, grasp last
    offset: tuple  # the search entry used
    trial: dict  # the lift-and-hold record
    tried: list = field(default_factory=list)  # (offset, outcome) of the entries tried before

    @property
    def pregrasp_wrist(self) -> np.ndarray:
        return self.approach[0][0]

    @property
    def pregrasp_q(self) -> np.ndarray:
        return self.approach[0][1]


def _load(name: str):
    from pacman_lab.objects import StandInWarning, load_object

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StandInWarning)
        return load_object(name)


def upright_pose(obj, table_z: float = 0.0, flip: bool = False) -> np.ndarray:
    """The object on the table, opening up (``flip``: the scan's frame has it upside down)."""
    from .execution import object_pose

    return object_pose(obj, flip, table_z)


def _site_frame(spec: DemoSpec, mesh_world, center_xy: np.ndarray, azimuth: float):
    """(site point, x_h, y_h) in the world for ``spec`` on a mesh already in the world frame."""
    V = np.asarray(mesh_world.vertices)
    top = V[:, 2].max()
    u = np.array([math.cos(azimuth), math.sin(azimuth), 0.0])  # horizontal direction of the site
    rad = (V[:, :2] - center_xy) @ u[:2]
    if spec.site == "rim":
        # the outer wall's profile in the vertical plane through the site: the fingers point down
        # along the wall (a sloped bowl wall is followed, not hit), x_h is the wall normal
        side = np.abs((V[:, :2] - center_xy) @ np.array([-u[1], u[0]])) < 0.01
        z1, z2 = top - 0.004, top - 0.004 - 0.03
        r1 = rad[side & (np.abs(V[:, 2] - z1) < 0.004)].max()
        r2 = rad[side & (np.abs(V[:, 2] - z2) < 0.004)].max()
        down = (r2 - r1) * u + (z2 - z1) * np.array([0.0, 0.0, 1.0])
        down /= np.linalg.norm(down)
        s = np.r_[center_xy + r1 * u[:2], z1] + (spec.depth - 0.004) * down
        x_h = -u - np.dot(-u, down) * down
        x_h /= np.linalg.norm(x_h)
        if spec.closing_axis != "inward":
            x_h = -x_h
        return s, x_h, down
    elif spec.site == "handle":  # the outermost bar of the handle (along +x of the object frame)
        band = np.abs(V[:, 1] - center_xy[1]) < 0.03
        i = np.argmax(V[band, 0])
        tip = V[band][i]
        # the bar's top: highest handle vertex within 2 cm of the tip's x
        near = band & (V[:, 0] > tip[0] - 0.02)
        s = np.array([V[near, 0].mean(), center_xy[1], V[near, 2].max() - spec.depth])
        x_h = np.array([0.0, 1.0, 0.0])
    else:  # body: a point of the tube's axis ``depth`` below its top
        s = np.r_[center_xy, top - spec.depth]  # the tube's axis below its top; c is the axis in the hand
        x_h = -u
    if spec.finger_dir == "down":
        y_h = np.array([0.0, 0.0, -1.0])
    else:  # fingers horizontal, tangent to the body, the thumb low (hand z = world z)
        y_h = np.cross(np.array([0.0, 0.0, 1.0]), x_h)
    return s, x_h, y_h


def wrist_from_site(s, x_h, y_h, c, offset=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Wrist pose (4x4) putting hand-frame point ``c + offset`` on the world point ``s``."""
    x_h = np.asarray(x_h, float) / np.linalg.norm(x_h)
    y_h = np.asarray(y_h, float) - np.dot(y_h, x_h) * x_h
    y_h /= np.linalg.norm(y_h)
    R = np.stack([x_h, y_h, np.cross(x_h, y_h)], axis=1)
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.asarray(s, float) - R @ (np.asarray(c, float) + np.asarray(offset, float))
    return T


def author_demo(spec: DemoSpec, physics: HandPhysics | None = None, parts=None, table_z: float = 0.0,
                azimuth: float = 0.0, seed: int = 0, obj=None) -> Demonstration:
    """Author ``spec`` in SAPIEN (module docstring); raises :class:`DemonstrationError` naming
    the grasp when no entry of ``spec.search`` holds."""
    ph = physics or HandPhysics()
    obj = obj if obj is not None else _load(spec.object)
    if parts is None:
        from .execution import collision_parts

        parts = collision_parts(obj)
    T_obj = upright_pose(obj, table_z, spec.flip)
    mesh_w = obj.mesh.copy()
    mesh_w.apply_transform(T_obj)
    center_xy = (T_obj @ np.r_[obj.com, 1.0])[:2]
    s, x_h, y_h = _site_frame(spec, mesh_w, np.asarray(center_xy, float), azimuth)
    tried = []
    for off in spec.search:
        W = wrist_from_site(s, x_h, y_h, spec.c, off)
        axis = W[:3, "xyz".index(spec.approach_axis)]
        pre = W.copy()
        pre[:3, 3] -= spec.standoff * axis
        sim = DexterousSim(obj, T_obj, ph, table_z=table_z, ref_wrist=W, parts=parts, seed=seed)
        far = pre.copy()
        far[2, 3] += 1.0
        sim.teleport(wrist=far, hand=spec.q_pre)
        sim.step(int(round(ph.settle_time / ph.dt)))
        sim.teleport(wrist=pre, hand=spec.q_pre)
        sim.step(1)
        if sim.max_penetration("object") > ph.max_start_penetration:
            tried.append((off, "pregrasp_collision"))
            continue
        r = sim.move(wrist=W, duration=ph.approach_time, stop_on_contact=True)
        if r["stopped"] and np.linalg.norm(sim.wrist_pose()[:3, 3] - W[:3, 3]) > 0.01:
            hit = sorted(n for n, f in r["forces"].items() if f > ph.contact_stop_force)
            tried.append((off, f"approach blocked by {', '.join(hit)}"))
            continue
        q_c = sim.close_fingers(spec.q_close, duration=ph.close_time * 2, stop_on_contact=True)
        forces = sim.link_contact_forces("object")
        touching = {n for n, f in forces.items() if f > 0}
        # a grasp needs the thumb against at least one other link (opposition)
        if not any("dlr_thumb_" in n for n in touching) or len(touching) < 2:
            tried.append((off, f"too few contacts ({sorted(touching)})"))
            continue
        W_actual = sim.wrist_pose()
        # the five recorded poses: pre-grasp -> grasp, preshape -> the contact configuration
        qs = [(1 - a) * spec.q_pre + a * q_c for a in np.linspace(0.0, 1.0, 5)]
        ws = []
        for a in np.linspace(0.0, 1.0, 5):
            T = W_actual.copy()
            T[:3, 3] = (1 - a) * pre[:3, 3] + a * W_actual[:3, 3]
            ws.append(T)
        approach = list(zip(ws, qs))
        trial = grasp_trial(obj, T_obj, W_actual, q_c, pre, spec.q_pre, approach[1:], ph, table_z=table_z,
                            parts=parts, seed=seed)
        if trial["success"]:
            return Demonstration(spec.name, spec.object, T_obj, W_actual, q_c, approach, tuple(off), trial, tried)
        tried.append((off, trial["outcome"]))
    raise DemonstrationError(
        f"demonstration {spec.name!r} on {spec.object!r} does not hold in the lift test for any of its "
        f"{len(spec.search)} placements: " + "; ".join(f"{o} -> {why}" for o, why in tried))
