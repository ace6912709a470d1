"""Every physical parameter of the A.1 grasp trial, in one place, with its justification.

A.1 Sec. V: "Design parameters like object inertia, contact parameters and joint stiffness and
friction, were properly chosen to mimic the real hand as closely as possible, they do not need
to be modified during the simulation campaign." The paper does not list them; ours are below.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

import numpy as np

from pacman_lab.core.paper_values import A1

__all__ = ["PhysicsParams"]

_P = A1["protocol"]


@dataclass(frozen=True)
class PhysicsParams:
    """Physics of one grasp trial (A.1 Sec. V).

    Time and solver (chosen by measurement, fidelity before speed)
      dt = 1/500 s, solver_position_iterations = 20, velocity 2 (TGS). Why not coarser
      (benchmarks/bench_softhand_fidelity.py, second session): the squeeze the drives
      put through the contacts is a solver-convergence quantity. On one cup posture at the
      end of phase 1 the hand-object contact force sums to 141 N at dt 1/1000-30 it, 99 N
      at 1/500-20, 90 N at 1/250-30 and 11 N at 1/250-10, with the same drive torques and a
      steady state (std < 1 N): the drive torque of the 2.5-10 g links does not reach a
      0.3-1 kg object within few iterations. Fewer iterations therefore mean a weaker
      grip and lost grasps, worst on the heavy pot (benchmarks/results/softhand_fidelity.json,
      24 postures each, stable at 1/1000-30 / 1/500-20 / 1/250-10 / 1/250-10 with fingers x4:
      cup 11 / 5 / 0 / 7, pot 5 / 0 / 0 / 2). The 10x settings (1/250-10: 11-12x per core)
      change the physics more than ours does, so we stay at 1/500-20 (3.7-4.3x per core)
      and report the issue's 10x target as not met (benchmarks/results/).
      Explored and rejected: fixed tendons for the twin joints (NaN at stiffness >= 5
      without damping; 1.6 rad residual under load with it), joint armature 1e-6..1e-4
      (ejections, forces 3-10x the reference), convex parts capped at 32-64 vertices (no
      speed-up: the cost is the 33-DoF articulation, 6.5x real time per core with no
      contact at all at 1/500-20), and the PhysX scene flags (third session, 4 cup postures,
      simulated over CPU time: 3.6x as set, 4.3x without enhanced determinism, which
      ``sim.scene`` keeps for bit-identical reruns, 4.0x without PCM, which changed one outcome,
      3.3x with friction only in the last iterations).
      contact_offset = 2 mm: contacts are generated within this gap; a small value keeps
        the number of near-miss pairs (Python-side cost, STACK-NOTES) low.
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
    Hand (MODEL-FACTS)
      joint elasticity E = 1 Nm/rad and synergy R from MODEL-FACTS (``SoftHand``);
      joint_damping = 0.05 Nm s/rad stands for the joint friction that A.1 models with the
        damping of its springs (time constant d/E = 50 ms, well below the 1.5 s ramp);
      twin_coupling = 20 Nm/rad: spring on q_b - q_a of each SR joint (the ADAMS gear-wheel
        constraint, A.1 Fig. 5c), 10x the half-joint spring 2E; its targets are refreshed
        every ``coupling_every`` = 1 step: refreshing every 2nd step halves the Python cost
        but flipped marginal grasps on the test cylinder (stable -> dropped), so we pay it;
      finger_mass_scale = 1, joint_armature = 0: the finger links keep the MODEL-FACTS
        masses (2.5-10 g) and no joint armature is added. Both are knobs of the fidelity
        study (benchmarks/bench_softhand_fidelity.py): with the hand fixed and gravity off
        they change no quasi-static equilibrium, only how well PhysX conditions the light
        links, yet they change outcomes even at dt 1/1000 (pot: 5/24 stable at scale 1,
        11/24 at scale 4), so they are not a free speed-up and stay at the model's values;
      hand_gravity = False: the hand is carried by a robot; its 5-10 g links would bend the
        fingers by < 1 % of their range under E = 1 Nm/rad (and would bias the q* check).
    Contact
      friction = 1.0 (static = dynamic) for hand and object: rubber-like finger pads on
        ceramic/steel (0.6-1.2). The Gazebo model's mu = 500 is a simulator trick, not a
        material value. restitution = 0.
    Stability criterion (A.1 Sec. V: "velocity of the object ... smaller than a tolerance")
      speed_tol = 0.02 m/s for the object's centre-of-mass speed at the end of phase 2 (a
        falling object passes 0.02 m/s after 2 ms of free fall), and the object must still
        be in the hand: at least ``min_hand_links`` hand links touching it and its centre
        within ``in_hand_radius`` of the palm centre.
      penetration_tol = 1 mm: a start configuration whose hand-object overlap is deeper is
        "interpenetrating" and skipped (A.1 Sec. V).
      eject_displacement = 2 cm: an untouched object that moved more than this in phase 1
        was ejected (first strategy's failure mode).
    """

    dt: float = 1.0 / 500.0  # s
    solver_position_iterations: int = 20
    solver_velocity_iterations: int = 2
    contact_offset: float = 0.002  # m
    phase1: float = _P["phase1_duration"].value  # s (3 s)
    phase2: float = _P["phase2_duration"].value  # s (2 s)
    eta_max: float = 3.0  # Nm
    ramp: float = 1.5  # s
    joint_damping: float = 0.05  # Nm s/rad
    twin_coupling: float = 20.0  # Nm/rad, spring between the two halves of an SR joint
    coupling_every: int = 1  # steps between updates of the coupling targets
    finger_mass_scale: float = 1.0  # x MODEL-FACTS masses of the finger links (fidelity study knob)
    finger_inertia_floor: float = 0.0  # kg m^2, lower bound on finger link moments (study knob)
    joint_armature: float = 0.0  # kg m^2 per finger joint (study knob)
    hand_gravity: bool = False
    friction: float = 1.0
    restitution: float = 0.0
    object_mass: float | None = None  # kg; None: the object's declared mass
    speed_tol: float = 0.02  # m/s
    min_hand_links: int = 2
    in_hand_radius: float = 0.25  # m
    penetration_tol: float = 0.001  # m
    eject_displacement: float = 0.02  # m
    net_force_steps: int = 10  # steps averaged for eq. 5 at the end

    def eta(self, t: float) -> float:
        """Motor torque eta(t) in Nm (the one torque-time curve of every trial)."""
        return float(self.eta_max * min(max(t, 0.0) / self.ramp, 1.0)) if self.ramp > 0 else float(self.eta_max)

    @property
    def duration(self) -> float:
        return self.phase1 + self.phase2

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict | None) -> "PhysicsParams":
        return cls(**(d or {}))

    def with_(self, **kw) -> "PhysicsParams":
        return replace(self, **kw)

    def torque_curve(self, n: int = 101) -> tuple[np.ndarray, np.ndarray]:
        t = np.linspace(0.0, self.duration, n)
        return t, np.array([self.eta(x) for x in t])
