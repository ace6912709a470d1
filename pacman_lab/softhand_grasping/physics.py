"""Every physical parameter of the A.1 grasp trial, in one place, with its justification.

A.1 Sec. V: "Design parameters like object inertia, contact parameters and joint stiffness and
friction, were properly chosen to mimic the real hand as closely as possible, they do not need
to be modified during the simulation campaign." The paper does not list them; ours are below.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

import numpy as np

from pacman_lab.core.interface import ParamGroup, param
from pacman_lab.core.paper_values import A1

__all__ = ["PhysicsParams"]

_P = A1["protocol"]


@dataclass(frozen=True)
class PhysicsParams(ParamGroup):
    """Physics of one grasp trial (A.1 Sec. V).

    Hand model, time and solver (chosen by measurement; benchmarks/bench_softhand_fidelity.py,
    benchmarks/results/softhand_fidelity.json, cup and pot, 24 postures each)
      sr_joints = "single": each soft-rolling joint is one revolute joint of 0..90 deg midway
        between the twin model's two halves (``SoftHand.sr_joints``). The twin model (33
        joints, 2.5 g virtual links, a coupling spring for the gear wheels) is exact in its
        kinematics but costs 1.6x the stepping with no contact at all and grips weakly: its
        stiff (2E + 20 Nm/rad) drives on 2.5 g links converge too slowly for the squeeze to
        reach the object (median eq. 5 net force of the stable grasps 21 N on the cup at
        1/1000 s, 30 iterations; the single model 157 N). The single model's fingertips lie
        within 3.8 mm (the thumb 5.4 mm) of the twin's at full flexion.
      joint_armature = 1e-5 kg m^2 per finger joint: the reflected inertia of the tendon-driven
        actuation, about a 10 g mass at 3 cm. Without it, by our estimate of PhysX's soft
        drive constraint, a drive's impulse on a 5 g link closes only about I / (dt (E dt + d))
        of its gap per solver iteration (5e-4 at 1/250 s with I ~ 1e-7 kg m^2; 0.05 with it),
        so the grip depends on the step and the iteration count (measured at 1/250 s, 20
        iterations, on the cup: net force 71 N without, 173 N with it; stable 11 / 15 of 24).
      dt = 1/250 s, solver_position_iterations = 20, velocity 2 (TGS): 12.5-14.6x real time per
        core on the cup and pot, stable 15 / 13 of 24 against 14 / 15 at 1/1000 s, 30
        iterations (outcome agreement 0.88 / 0.83). The former setting (twin, no armature,
        1/500 s, 20 iterations) ran at 4x and agreed 0.75 / 0.79 with its own 1/1000 s run
        (stable 5 / 0 against 11 / 5). 1/250 s with 10 iterations (19-23x) kept 10 / 10 of 24.
        All of these are set here and can be changed per run.
      Explored and rejected (earlier sessions, twin model): fixed tendons for the twin joints
      (NaN at stiffness >= 5 without damping; 1.6 rad residual under load with it), convex
      parts capped at 32-64 vertices (no speed-up: the cost is the articulation), and the
      PhysX scene flags (4 cup postures, simulated over CPU time: 3.6x as set, 4.3x without
      enhanced determinism, which ``sim.scene`` keeps for bit-identical reruns, 4.0x without
      PCM, which changed one outcome, 3.3x with friction only in the last iterations).
      contact_offset = 2 mm: contacts are generated within this gap; a small value keeps
        the number of near-miss pairs (their Python-side processing costs about a millisecond per few hundred) low.
    Phases (A.1 Sec. V, PaperValue ``A1.protocol``)
      phase1 = 3 s with the support plane (free closure takes ~2 s), phase2 = 2 s without.
    Motor torque curve (the same for every trial)
      eta(t) = eta_max * min(t / ramp, 1): a linear ramp over ``ramp`` = 1.5 s, then held
        (free closure reaches the limits in about 1 s, A.1: phase 1 is ~1 s longer than it).
      eta_max = 3 Nm at the synergy coordinate: the joint torque left to squeeze an object
        is R eta - E q, so with E = 1 Nm/rad an eta near the 1.57 rad range leaves almost no
        grip once the fingers wrap (measured: 0.8 N total hand force on a cylinder at
        eta = 1.5 Nm, the object dropped); at 3 Nm the free closure ends at the mechanical
        limits (the fully closed hand of A.1 Fig. 7) and a wrapped finger still pushes with
        ~2 Nm per joint.
    Hand (numbers of CentroEPiaggio/pisa-iit-soft-hand)
      joint elasticity E = 1 Nm/rad and synergy R from the SoftHand description (``SoftHand``);
      joint_damping = 0.05 Nm s/rad stands for the joint friction that A.1 models with the
        damping of its springs (time constant d/E = 50 ms, well below the 1.5 s ramp);
      twin_coupling = 20 Nm/rad (twin model only): spring on q_b - q_a of each SR joint (the
        ADAMS gear-wheel constraint, A.1 Fig. 5c), 10x the half-joint spring 2E; its targets
        are refreshed every ``coupling_every`` = 1 step: refreshing every 2nd step halves the
        Python cost but flipped marginal grasps on the test cylinder, so we pay it;
      finger_mass_scale = 1: the finger links keep the description's masses (5-15 g). With the
        hand fixed and gravity off mass changes no quasi-static equilibrium, only how well
        PhysX conditions the links, yet it changed outcomes even at dt 1/1000 (twin model,
        pot: 5/24 stable at scale 1, 11/24 at scale 4), so it stays at the model's values;
      hand_gravity = False: the hand is carried by a robot; its 5-10 g links would bend the
        fingers by < 1 % of their range under E = 1 Nm/rad (and would bias the q* check).
    Contact
      friction = 1.0 (static = dynamic) for hand and object: rubber-like finger pads on
        ceramic/steel (0.6-1.2). The Gazebo model's mu = 500 is a simulator trick, not a
        material value. restitution = 0.
    Stability criterion (A.1 Sec. V: "velocity of the object ... smaller than a tolerance")
      speed_tol = 0.02 m/s for the object's centre-of-mass speed at the end of phase 2 (a
        falling object passes 0.02 m/s after 2 ms of free fall), measured as the displacement
        of the centre of mass over the last ``speed_window`` = 0.1 s. Not the solver's body
        velocity: TGS leaves the position-correction velocity of a pressed contact in it, so
        a pot held still (its height constant to 0.1 mm over phase 2) read 0.063 m/s at
        1/250 s (0.019 at 30 iterations, 0 at 1/1000 s). ``speed_window = 0`` uses the solver's
        velocity (the handoff chapter's grasp synthesis keeps it). The object must still
        be in the hand: at least ``min_hand_links`` hand links touching it and its centre
        within ``in_hand_radius`` of the palm centre.
      penetration_tol = 1 mm: a start configuration whose hand-object overlap is deeper is
        "interpenetrating" and skipped (A.1 Sec. V).
      eject_displacement = 2 cm: an untouched object that moved more than this in phase 1
        was ejected (first strategy's failure mode).
    """

    dt: float = param(1.0 / 250.0, lo=0.0, lo_open=True, unit="s",
                      doc="PhysX step (12.5-14.6x real time, outcomes as at 1/1000 s: see above)")
    solver_position_iterations: int = param(20, lo=1, doc="TGS position iterations per step")
    solver_velocity_iterations: int = param(2, lo=0, doc="TGS velocity iterations per step")
    contact_offset: float = param(0.002, lo=0.0, unit="m",
                                  doc="contacts generated within this gap; small: few near-miss pairs")
    phase1: float = param(_P["phase1_duration"].value, lo=0.0, lo_open=True, unit="s",
                          doc="closing on the support (A.1 Sec. V: 3 s; free closure takes ~2 s)")
    phase2: float = param(_P["phase2_duration"].value, lo=0.0, unit="s",
                          doc="holding without the support (A.1 Sec. V: 2 s)")
    eta_max: float = param(3.0, lo=0.0, lo_open=True, unit="Nm",
                           doc="synergy torque held after the ramp: closes the free hand to its limits")
    ramp: float = param(1.5, lo=0.0, unit="s", doc="linear torque ramp 0 -> eta_max (0: a step)")
    joint_damping: float = param(0.05, lo=0.0, unit="Nm s/rad",
                                 doc="joint friction as damping (d/E = 50 ms, well below the ramp)")
    twin_coupling: float = param(20.0, lo=0.0, unit="Nm/rad",
                                 doc="twin model: spring between the two halves of an SR joint (10x 2E)")
    coupling_every: int = param(1, lo=1, unit="steps",
                                doc="twin model: steps between coupling-target updates (2 flipped grasps)")
    finger_mass_scale: float = param(1.0, lo=0.0, lo_open=True,
                                     doc="x the SoftHand description's finger-link masses (fidelity study knob)")
    finger_inertia_floor: float = param(0.0, lo=0.0, unit="kg m^2",
                                        doc="lower bound on finger link moments (study knob; 0: none)")
    joint_armature: float = param(1e-5, lo=0.0, unit="kg m^2",
                                  doc="per finger joint: the actuation's reflected inertia (firm squeeze)")
    sr_joints: str = param("single", choices=("single", "twin"),
                           doc="soft-rolling joints: one revolute (19 joints) or the twin model (33)")
    hand_gravity: bool = param(False, choices=(False, True),
                               doc="gravity on the hand links (off: a robot carries the hand)")
    friction: float = param(1.0, lo=0.0, doc="static = dynamic, hand and object (rubber pads on ceramic/steel)")
    restitution: float = param(0.0, lo=0.0, hi=1.0, doc="hand and object: no bounce")
    object_mass: float | None = param(None, lo=0.0, lo_open=True, none_ok=True, unit="kg",
                                      doc="None: the object's declared mass")
    speed_tol: float = param(0.02, lo=0.0, lo_open=True, unit="m/s",
                             doc="stable below this final centre-of-mass speed (A.1 Sec. V's tolerance)")
    speed_window: float = param(0.1, lo=0.0, unit="s",
                                doc="final speed measured over this window (0: the solver's velocity)")
    min_hand_links: int = param(2, lo=1, doc="hand links that must touch a held object")
    in_hand_radius: float = param(0.25, lo=0.0, lo_open=True, unit="m",
                                  doc="a held object's centre lies within this of the palm centre")
    penetration_tol: float = param(0.001, lo=0.0, unit="m",
                                   doc="deeper start overlap: interpenetrating, skipped (A.1 Sec. V)")
    eject_displacement: float = param(0.02, lo=0.0, lo_open=True, unit="m",
                                      doc="an untouched object moved more than this in phase 1: ejected")
    net_force_steps: int = param(10, lo=1, unit="steps", doc="last steps averaged for eq. 5's net force")

    def eta(self, t: float) -> float:
        """Motor torque eta(t) in Nm (the one torque-time curve of every trial)."""
        return float(self.eta_max * min(max(t, 0.0) / self.ramp, 1.0)) if self.ramp > 0 else float(self.eta_max)

    @property
    def duration(self) -> float:
        return self.phase1 + self.phase2

    def to_dict(self) -> dict:
        # plain asdict (not the report's sanitiser): trial keys hash this dict
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict | None) -> "PhysicsParams":
        return cls(**(d or {}))

    def with_(self, **kw) -> "PhysicsParams":
        return replace(self, **kw)

    def torque_curve(self, n: int = 101) -> tuple[np.ndarray, np.ndarray]:
        t = np.linspace(0.0, self.duration, n)
        return t, np.array([self.eta(x) for x in t])
