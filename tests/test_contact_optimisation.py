"""Tests of chapter 07 (A.7): contact models, transcription, derivatives, solver failures, resim."""
from __future__ import annotations

import os
import re

os.environ.setdefault("OMP_NUM_THREADS", "1")

import casadi as ca
import numpy as np
import pytest

from pacman_lab.contact_optimisation import SolveFailed, tasks
from pacman_lab.contact_optimisation import resim as rs
from pacman_lab.contact_optimisation.models import (Capsule, Disk, Edge, PenaltyParams, funnel_bound,
                                                    normal_force)
from pacman_lab.contact_optimisation.transcription import TrajectoryOptimiser, jacobian_check, stage_function
from pacman_lab.core.paper_values import A7


def test_spring_calibration_eq2():
    """eq. 2 passes through (0, f_N0) and (hat g_N, hat f_N) and is monotone decreasing in the gap."""
    pp = PenaltyParams()
    f = lambda g: float(normal_force(g, pp.f_n0, pp.f_hat, pp.g_hat))
    assert f(0.0) == pytest.approx(pp.f_n0, rel=1e-9)
    assert f(pp.g_hat) == pytest.approx(pp.f_hat, rel=1e-9)
    g = np.linspace(-0.01, 0.02, 50)
    vals = np.array([f(x) for x in g])
    assert np.all(np.diff(vals) < 0)


def test_funnel_eq5_narrow_at_contact_wide_when_far():
    pp = PenaltyParams()
    b = lambda g: float(funnel_bound(g, pp.c1, pp.c2, pp.c3))
    assert b(0.0) == pytest.approx(np.exp(pp.c1 * pp.c2) + pp.c3, rel=1e-6)
    g1 = tasks.spring_gap(1.0, pp)  # penetration under a 1 N load
    assert b(g1) < 0.01  # m/s: (nearly) no sliding in a loaded contact
    assert b(0.05) > 10.0  # far fingers may move freely
    assert np.isfinite(b(10.0))  # saturated, no overflow


def test_normal_through_centre_gives_no_torque():
    """A frictionless contact on a disk acts through its centre (column of N has zero torque)."""
    model, prob = tasks.build("disk_three_ts", 3)
    q = np.r_[0.001, -0.002, 0.3, prob.meta["q0"][3:]]
    N, T = (np.array(x) for x in model.grasp_matrix(ca.DM(q), ca.DM(np.zeros(model.nq))))
    assert np.allclose(N[2], 0.0, atol=1e-12)
    assert np.allclose(np.abs(T[2]), model.shape.radius, atol=1e-6)  # tangential impulses do turn it


def test_capsule_edge_contact_is_flat_midpoint():
    cap = Capsule(half_length=0.04, radius=0.02, mass=0.1)
    floor = Edge("floor", (0.0, 0.0), (0.0, 1.0))
    g, n, p = cap.edge_contact(ca.DM([0.1, 0.02, 0.0]), floor)
    assert float(g) == pytest.approx(-np.log(2) / cap.beta, abs=1e-9)  # soft minimum of two equal ends
    assert np.allclose(np.array(p).ravel(), [0.1, 0.0], atol=1e-9)


def test_problem_size_counts():
    """n = N x (per-interval variables) - fixed terminal entries; the capsule's stage matches the paper's."""
    model, prob = tasks.build("capsule_gripper", 10)
    assert model.stage_sizes() == A7["task2"]["stage_dims"].value
    s = prob.size()
    assert s["n_total"] == 10 * 46 and s["n"] == 10 * 46 - 6
    m1, p1 = tasks.build("disk_env", 10)
    assert p1.size()["n_total"] == 10 * (2 * m1.nx + m1.nu)


@pytest.mark.parametrize("task", ["disk_env", "capsule_gripper", "disk_three"])
def test_jacobian_matches_finite_differences(task):
    model, prob = tasks.build(task, 3)
    rng = np.random.default_rng(1)
    W = prob.guess + 1e-3 * rng.standard_normal(prob.guess.shape) * prob.w_scale[:, None]
    err, mag = jacobian_check(prob, W, prob.homotopy[-1], eps=1e-6, n_cols=25)
    assert mag > 0
    assert err < 1e-5 * max(1.0, mag)


def test_failed_solve_reports_ipopt_status():
    model, prob = tasks.build("disk_env", 4)
    opt = TrajectoryOptimiser(prob, max_iter=2)
    with pytest.raises(SolveFailed) as ei:
        opt.solve()
    assert str(ei.value) == ("IPOPT failed on task 'disk_env' (homotopy stage 0): "
                             "return_status=Maximum_Iterations_Exceeded, iterations=2")
    sol = opt.solve(require_success=False)
    assert not sol.success and sol.status == "Maximum_Iterations_Exceeded"


def test_unknown_task_message():
    with pytest.raises(KeyError, match="unknown task 'spin'"):
        tasks.build("spin", 10)


def test_short_horizon_time_stepping_converges():
    """A short in-hand rotation with time stepping: converges, eq. 8 holds, 9a-c nearly complementary."""
    model, prob = tasks.build("disk_three_ts", 6)
    sol = TrajectoryOptimiser(prob, max_iter=1500).solve()
    assert sol.success
    p = prob.homotopy[-1]
    q_final = sol.W[prob.layout.slice("q"), -1]
    assert q_final[2] == pytest.approx(2 * np.pi, abs=1e-8)  # the terminal rotation
    res = rs.ts_residuals(model, prob, sol.W, p, prob.meta["lam_ref"])
    assert res["dynamics_eq8_max"] < 1e-6
    assert res["complementarity_natural_max"] < 0.05
    assert res["gap_min"] >= -1e-9  # no interpenetration at the optimum (9a)
    # the replay of its hand velocities follows the optimised path all along; moved by 1 um at the
    # start, it is measured as a perturbed run (no one-step defect: that is the nominal run's)
    sim = rs.resimulate_ts(model, prob, sol.W, p, prob.meta["lam_ref"])
    assert sim.t_track == pytest.approx(prob.N * prob.h) and sim.drift_pos < rs.TRACK_TOL
    pert = rs.resimulate_ts(model, prob, sol.W, p, prob.meta["lam_ref"], x0_shift=rs.PERTURBATION)
    assert pert.q_sim[0, 0] - sim.q_sim[0, 0] == pytest.approx(rs.PERTURBATION)
    assert pert.drift_pos >= rs.PERTURBATION * (1 - 1e-9) and np.isnan(pert.one_step_pos)


def test_tracking_horizon_is_the_last_time_within_tolerance():
    t = np.linspace(0.0, 1.0, 11)
    q = np.zeros((11, 3))
    off = q.copy()
    off[6:, 0] = 2 * rs.TRACK_TOL  # leaves the path between t = 0.5 and 0.6
    assert rs._drift(t, q, off, 0.0).t_track == pytest.approx(0.5)
    assert rs._drift(t, q, q, 0.0).t_track == pytest.approx(1.0)  # never leaves: T


def test_coarse_to_fine_guess_interpolates_the_coarse_solution():
    """interpolate_guess: at the shared instants the fine guess equals the coarse columns; impulses scale with h."""
    from pacman_lab.contact_optimisation.transcription import interpolate_guess

    _, pc = tasks.build("disk_env", 5)
    _, pf = tasks.build("disk_env", 10)
    Wc = pc.guess.copy()
    G = interpolate_guess(pc, Wc, pf)
    sx = pc.layout.slice("x")
    assert G.shape == pf.guess.shape
    assert np.allclose(G[sx][:, 1::2], np.clip(Wc[sx], pf.lbw[sx][:, 1::2], pf.ubw[sx][:, 1::2]))
    assert np.all(G >= pf.lbw) and np.all(G <= pf.ubw)
    _, tc = tasks.build("capsule_gripper", 4)
    _, tf = tasks.build("capsule_gripper", 8)
    Wt = tc.guess.copy()
    Wt[tc.layout.slice("lam_n")] = 0.02
    Gt = interpolate_guess(tc, Wt, tf)
    assert np.allclose(Gt[tf.layout.slice("lam_n")][:, 2:], 0.01)  # lambda ~ f h: half the step, half the impulse
    with pytest.raises(ValueError, match="same stage layout"):
        interpolate_guess(pc, Wc, tf)


def test_disk_env_guess_rolls_on_e1_and_keeps_fingers_in_their_workspace():
    """Task (i) guess: the disk rolls without slip on e1 (theta = -s/R), fingers inside their x limits."""
    model, prob = tasks.build("disk_env", 40)
    G = tasks.GEOMETRY["disk_env"]
    X = prob.guess[prob.layout.slice("x")]
    s = X[0] / np.cos(np.radians(G["slope_deg"]))
    assert np.allclose(X[2], -s / G["disk"]["radius"], atol=1e-9)
    for j, name in enumerate(("H0", "H1")):
        lo, hi = G["workspace_x"][name]
        assert np.all(X[6 + 2 * j] >= lo - 1e-12) and np.all(X[6 + 2 * j] <= hi + 1e-12)
    assert prob.homotopy[0][5] < 1.0  # the wide-open funnel stage is skipped for this guess


def test_handover_and_lift_measurement_on_synthetic_forces():
    """The handover is measured from the force series: H0 in contact first, H1 last; lift = no edge force."""
    from pacman_lab.contact_optimisation import chapter as ch

    model, prob = tasks.build("disk_env", 10)
    tm = (np.arange(10) + 0.5) * 0.8
    fN = np.zeros((4, 10))
    fN[0, 1:4], fN[1, 4:10], fN[3, :] = 1.0, 1.0, 2.0
    X = np.zeros((model.nx, 11))
    X[1] = 0.05
    tr = {"names": model.contact_names(), "fN": fN, "tm": tm, "slip": np.zeros((4, 10)), "Xbar": X[:, 1:], "X": X}
    e = ch._penalty_claims("disk_env", tr, model, prob)
    assert e["handover"] and e["handover_time"] == pytest.approx(tm[3])
    assert e["first_contact"] == {"H0": pytest.approx(tm[1]), "H1": pytest.approx(tm[4])}
    assert e["both_fingers_in_contact_s"] == 0.0 and e["lifted_fraction"] == 0.0
    fN[3, 5:] = 0.0
    X[1, 6:] = 0.1
    e = ch._penalty_claims("disk_env", tr, model, prob)
    assert e["lifted_fraction"] == pytest.approx(0.5)
    fN[0, 9], fN[1, 9] = 1.0, 0.0  # H0 has the object at the end: not a handover any more
    assert not ch._penalty_claims("disk_env", tr, model, prob)["handover"]


def test_capsule_gait_measurement_on_synthetic_impulses():
    """Task (ii): wall hit, corner P3, one-finger rotation on the environment and the final slide are
    measured from the impulse and state series."""
    from pacman_lab.contact_optimisation import chapter as ch

    model, prob = tasks.build("capsule_gripper", 10)
    names, c, nt = model.contact_names(), model.n_contacts, model.n_tips
    lam_ref = prob.meta["lam_ref"]
    lam = np.zeros((c, 10))
    lam[names.index("P2P3")] = lam_ref
    lam[names.index("P3P4"), 3:5] = lam_ref  # wall and floor together: the corner, 2 steps
    lam[names.index("H1"), 2:6] = lam_ref  # one finger rotates
    Q = np.zeros((model.nq, 11))
    Q[2] = np.linspace(np.pi / 2, -np.pi / 2, 11)  # 18 deg per step
    Q[0, 4] = 0.03
    slip = np.zeros((c, 10))
    slip[names.index("P2P3"), 3] = 0.1
    tr = {"names": names, "lamN": lam, "lamT": np.zeros((c, 10)), "slip": slip, "Q": Q, "h": prob.h,
          "t": np.arange(11) * prob.h}
    e = ch._ts_emergent("capsule_gripper", tr, model, lam_ref)
    assert e["edges_used"] == ["P2P3", "P3P4"] and e["wall_P3P4_steps"] == 2
    assert e["corner_P3_s"] == pytest.approx(2 * prob.h)
    assert e["rotation_in_corner_deg"] == pytest.approx(36.0)
    assert e["rotation_one_finger_on_env_deg"] == pytest.approx(72.0)
    assert e["rotation_total_deg"] == pytest.approx(180.0)
    assert e["slid_on_edges_cm"]["P2P3"] == pytest.approx(10 * prob.h) and e["slid_on_edges_cm"]["P3P4"] == 0.0
    assert e["max_x_towards_P3_cm"] == pytest.approx(3.0)
    assert e["fingers_in_contact_final_slide"] == 0
    lam[:nt, 8:] = lam_ref
    assert ch._ts_emergent("capsule_gripper", tr, model, lam_ref)["fingers_in_contact_final_slide"] == 2


def test_capsule_guess_lays_on_floor_against_wall_then_pivots_in_corner():
    """Task (ii) guess: on the suggested q_O, flat on P2P3 touching P3P4, then pivoting about the end
    in corner P3 (gaps to both edges ~0), back at the start at T."""
    model, prob = tasks.build("capsule_gripper", 40)
    Q = prob.guess[prob.layout.slice("q")]
    assert np.allclose(Q[2], prob.ref[2])
    gap_slip = tasks.gap_slip_function(model)
    names = model.contact_names()
    G = np.array([np.array(gap_slip(Q[:, k], np.zeros(model.nq))[0]).ravel() for k in range(40)]).T
    pivot = (Q[2] < 0) & (prob.ref[2] > -1.4)  # pivoting, before the slide back
    assert pivot.sum() > 5
    assert np.abs(G[names.index("P2P3"), pivot]).max() < 2e-3
    assert np.abs(G[names.index("P3P4"), pivot]).max() < 2e-3
    assert np.all(G[2:] > -2e-3)  # no edge penetrated by the guess
    assert np.allclose(Q[:3, -1], tasks.GEOMETRY["capsule_gripper"]["object_final"])


def test_scholtes_rows_only_with_a_finite_eps(monkeypatch):
    """9a-c's Scholtes bound (a/a_s)(b/b_s) <= eps: one row per complementarity pair when a stage of
    ``TS_HOMOTOPY`` has a finite eps, left out of the NLP with eps = inf."""
    monkeypatch.setattr(tasks, "TS_HOMOTOPY", [(np.inf, 1.0), (np.inf, 10.0)])
    _, prob = tasks.build("capsule_gripper", 4)
    monkeypatch.setattr(tasks, "TS_HOMOTOPY", [(1.0, 1.0), (0.1, 10.0)])
    model, relaxed = tasks.build("capsule_gripper", 4)
    npair = 4 * model.n_contacts
    assert relaxed.ng == prob.ng + npair
    extra = slice(model.nq + 3 + npair, model.nq + 3 + 2 * npair)  # after eq. 8 and the b >= 0 rows
    assert np.all(np.isinf(relaxed.lbg[extra])) and np.all(relaxed.ubg[extra] == 0)
    F = stage_function(relaxed)
    wp, w = relaxed.w_init / relaxed.w_scale, relaxed.guess[:, 0] / relaxed.w_scale
    g1, g2 = (np.array(F(wp, w, relaxed.ref[:, 0], p)[0]).ravel() for p in relaxed.homotopy)
    assert np.allclose(g1[extra] - g2[extra], -0.9)  # the products minus eps: eps 1 -> 0.1
    assert np.array_equal(np.delete(g1, np.r_[extra]), np.delete(g2, np.r_[extra]))
    monkeypatch.setattr(tasks, "TS_HOMOTOPY", [(np.inf, 1.0), (0.1, 10.0)])
    with pytest.raises(ValueError, match=re.escape("tasks.TS_HOMOTOPY: eps must be finite in every stage or inf in "
                                                   "every stage (no Scholtes rows), got [inf, 0.1]")):
        tasks.build("capsule_gripper", 4)


def test_three_finger_time_stepping_keeps_pairwise_contact_rows():
    """Task (iii'): the pairwise two-finger inequalities (Sec. IV-A) are rows of the NLP, in impulse form,
    and the guess (squeeze held, disk turning under the fingers) satisfies them."""
    model, prob = tasks.build("disk_three_ts", 10)
    G = tasks.GEOMETRY["disk_three"]
    nq, c = model.nq, model.n_contacts
    # eq. 8, the b >= 0 and Scholtes rows of 9a-c (4 + 4 per contact), the hand's accelerations,
    # no tip-edge gaps (no edges), the three pairs
    n_rows = nq + 3 + 8 * c + model.hand.nq + 0 + 3
    assert prob.lbg.size == n_rows and np.all(prob.lbg[-3:] == 0) and np.all(np.isinf(prob.ubg[-3:]))
    lam = prob.guess[prob.layout.slice("lam_n")]
    h = prob.h
    for i, j in [(0, 1), (1, 2), (2, 0)]:
        assert np.all(lam[i] + lam[j] >= G["eps_pair"] * h)
    Q = prob.guess[prob.layout.slice("q")]
    assert np.allclose(Q[2], prob.ref[2]) and np.allclose(Q[3:], Q[3:, :1])  # fingers still, disk turning


def test_tasks_in_worker_processes_match_in_process():
    """``Params.workers``: tasks solved side by side in spawned processes give the same solutions."""
    from dataclasses import replace

    from pacman_lab.contact_optimisation import Params, run

    p = replace(Params.fast(), tasks=("disk_env", "disk_three_ts"), N=(("disk_env", 10), ("disk_three_ts", 6)),
                resimulate=False)
    a = run(replace(p, workers=1), out=None, progress=False)
    b = run(replace(p, workers=2), out=None, progress=False)
    assert [t.task for t in b.tasks] == list(p.tasks)
    for x, y in zip(a.tasks, b.tasks):
        assert x.status == y.status
        np.testing.assert_array_equal(np.asarray(x.series["q"]), np.asarray(y.series["q"]))


def test_capped_paper_solve_is_reported_not_required():
    """A solve stopped by the iteration cap: an invariant failure in fast mode, a measured one in paper mode."""
    from dataclasses import replace

    from pacman_lab.contact_optimisation import Params, run
    from pacman_lab.core.report import split_checks

    p = replace(Params.fast(), tasks=("disk_env",), N=(("disk_env", 10),), resimulate=False, max_iter=3, workers=1)
    r = run(p, out=None, progress=False)
    assert not r.tasks[0].success and r.tasks[0].status == "Maximum_Iterations_Exceeded"
    inv_fast, _ = split_checks(r.checks("fast"))
    assert inv_fast["disk_env: IPOPT converged (Maximum_Iterations_Exceeded)"] is False
    inv_paper, reported = split_checks(r.checks("paper"))
    assert not any(k.startswith("disk_env:") for k in inv_paper)
    assert reported["measured: (not converged) disk_env: IPOPT converged (Maximum_Iterations_Exceeded)"] is False


def test_both_modes_take_the_coarse_to_fine_path():
    """Fast mode runs the code paper mode runs: every task is solved at a coarser N first, then at its
    own N from that solution; fast mode only has fewer intervals at both levels."""
    from pacman_lab.contact_optimisation import Params
    from pacman_lab.contact_optimisation.chapter import ALL_TASKS

    fast, paper = Params.fast(), Params.paper()
    for p in (fast, paper):
        assert set(dict(p.coarse_N)) == set(ALL_TASKS)
        assert all(0 < dict(p.coarse_N)[t] < p.n_of(t) for t in ALL_TASKS)
    assert all(fast.n_of(t) < paper.n_of(t) and dict(fast.coarse_N)[t] <= dict(paper.coarse_N)[t] for t in ALL_TASKS)
    same = ("consistent_fine", "condense_midpoints", "unscaled_fine", "fine_weight_steps", "fine_mumps_workspace", "graph")
    assert all(getattr(fast, f) == getattr(paper, f) for f in same)


def test_failed_coarse_homotopy_is_recorded_and_named():
    """A coarse homotopy that fails: the task is solved at N directly, the failed coarse stage stays
    in the record (its iterations counted) and the discussion names it."""
    from dataclasses import replace

    from pacman_lab.contact_optimisation import Params, chapter, run

    p = replace(Params.fast(), tasks=("disk_env",), N=(("disk_env", 10),), coarse_N=(("disk_env", 5),),
                resimulate=False, max_iter=3, workers=1)
    t = run(p, out=None, progress=False).tasks[0]
    coarse = [s for s in t.stats if s.get("coarse_failed")]
    assert [(s["N"], s["status"]) for s in coarse] == [(5, "Maximum_Iterations_Exceeded")]
    assert t.stats[-1]["N"] == 10 and "coarse_failed" not in t.stats[-1]
    assert t.iterations == sum(s["iterations"] for s in t.stats) == 3 + t.stats[-1]["iterations"]
    assert ("(the coarse homotopy at N = 5 ended Maximum_Iterations_Exceeded in stage 0, so N = 10 was solved "
            "directly from the task's guess; both counted)") in chapter._fallback_text(t)


def test_condensed_midpoints_are_the_same_nlp():
    """x_bar_k substituted by (x_k + x_k+1)/2 (eq. 6): the same f and the same kept constraints at a
    trajectory whose midpoints hold, 2 nx fewer variables and rows per interval, and a solution whose
    midpoint rows hold exactly."""
    model, prob = tasks.build("disk_env", 6)
    lifted, condensed = TrajectoryOptimiser(prob), TrajectoryOptimiser(prob, condense=True)
    nx, N = prob.nx, prob.N
    W = prob.guess.copy()
    X = np.c_[prob.w_init[prob.layout.slice("x")], W[prob.layout.slice("x")]]
    W[prob.layout.slice("xbar")] = 0.5 * (X[:, :-1] + X[:, 1:])
    p = prob.homotopy[-1]
    f1, g1 = (np.array(a).ravel() for a in lifted.fg(lifted.variables(W), p))
    f2, g2 = (np.array(a).ravel() for a in condensed.fg(condensed.variables(W), p))
    assert condensed.variables(W).size == lifted.variables(W).size - nx * N
    assert g2.size == g1.size - nx * N
    G1 = g1.reshape(prob.ng, N, order="F")
    mid = np.arange(nx, 2 * nx)
    assert np.allclose(G1[mid], 0.0, atol=1e-12)
    assert np.allclose(np.delete(G1, mid, axis=0).ravel(order="F"), g2, rtol=1e-9, atol=1e-9)
    assert np.isclose(f1[0], f2[0], rtol=1e-12)
    assert prob.size()["n_condensed"] == prob.size()["n"] - nx * N
    sol = condensed.solve(require_success=False, homotopy=prob.homotopy[:1])
    Xs = np.c_[prob.w_init[prob.layout.slice("x")], sol.W[prob.layout.slice("x")]]
    assert np.allclose(sol.W[prob.layout.slice("xbar")], 0.5 * (Xs[:, :-1] + Xs[:, 1:]), atol=1e-12)


def test_condense_midpoints_unknown_task_message():
    from dataclasses import replace

    from pacman_lab.contact_optimisation import chapter

    with pytest.raises(ValueError, match=re.escape(
            "Params.condense_midpoints = ('disk_thre',): must be a tuple of 'disk_env', 'disk_env_lift', 'capsule_gripper', 'disk_three', 'disk_three_ts'")):
        replace(chapter.Params.fast(), condense_midpoints=("disk_thre",))


def test_fine_mumps_workspace_reaches_the_fine_stage_and_keeps_its_solve():
    """The coarse-to-fine stage with MUMPS given 100 % over its workspace estimate: the same
    iterations and optimum as with IPOPT's default (1000 %); with none (0 %) the stage changes."""
    from dataclasses import replace

    from pacman_lab.contact_optimisation import chapter

    base = replace(chapter.Params.fast(), tasks=("disk_three_ts",), N=(("disk_three_ts", 16),),
                   coarse_N=(("disk_three_ts", 8),), max_iter=300, fine_weight_steps=())
    out = {}
    for pct in (1000, 100, 0):
        *_, sol = chapter.solve_task("disk_three_ts", 16, replace(base, fine_mumps_workspace=pct))
        assert [s["N"] for s in sol.stats] == [8, 8, 8, 16]  # the coarse homotopy ran whole, then the fine stage
        out[pct] = ([(s["status"], s["iterations"]) for s in sol.stats], sol.f)
    assert out[100] == out[1000]
    assert out[0] != out[1000]


def test_fine_weight_steps_solve_lower_weights_first_at_the_fine_N():
    """The coarse-to-fine stage re-solves rho = 1 and 10 before the final 100 (time stepping), the
    other parameters at their final values, each warm-started from the last; the result is judged
    at the final parameters."""
    from dataclasses import replace

    from pacman_lab.contact_optimisation import chapter

    p = replace(chapter.Params.fast(), tasks=("disk_three_ts",), N=(("disk_three_ts", 12),),
                coarse_N=(("disk_three_ts", 8),), max_iter=600, fine_weight_steps=(("disk_three_ts", 2),))
    _, prob, _, sol = chapter.solve_task("disk_three_ts", 12, p)
    assert sol.success, [s["status"] for s in sol.stats]
    fine = [s for s in sol.stats if s["N"] == 12]
    assert [s["p"]["rho"] for s in fine] == [1.0, 10.0, 100.0]
    final = dict(zip(prob.p_names, map(float, prob.homotopy[-1])))
    assert all({k: v for k, v in s["p"].items() if k != "rho"} == {k: v for k, v in final.items() if k != "rho"} for s in fine)
    assert fine[-1]["stage"] == len(prob.homotopy) - 1  # residuals and claims use the final parameters
    assert [len(chapter.fine_homotopy(prob, n)) for n in (0, 1, 2)] == [1, 2, 3]


def test_fine_weight_steps_messages():
    from dataclasses import replace

    from pacman_lab.contact_optimisation import chapter
    from pacman_lab.contact_optimisation import tasks as tk

    _, prob = tk.build("disk_three_ts", 4)
    with pytest.raises(ValueError, match=re.escape("Params.fine_weight_steps for disk_three_ts must be an int in 0..2 "
                                                   "(its earlier rho values [1.0, 10.0]), got 3")):
        chapter.fine_homotopy(prob, 3)
    with pytest.raises(ValueError, match=re.escape(
            "Params.fine_weight_steps = (('disk_thre', 1),): must be a tuple of (task, integer >= 0) pairs, "
            "each task of 'disk_env', 'disk_env_lift', 'capsule_gripper', 'disk_three', 'disk_three_ts' at most once")):
        replace(chapter.Params.fast(), fine_weight_steps=(("disk_thre", 1),))


def test_fine_mumps_workspace_message():
    from dataclasses import replace

    from pacman_lab.contact_optimisation import chapter

    with pytest.raises(ValueError, match=re.escape("Params.fine_mumps_workspace = -1: must be an integer in [0, inf)")):
        replace(chapter.Params.fast(), fine_mumps_workspace=-1)


def test_instability_text_names_unstable_and_diverged_open_loops():
    """A replay that overflowed counts as unstable (infinite growth), not as a missing number."""
    from types import SimpleNamespace

    from pacman_lab.contact_optimisation import chapter
    from pacman_lab.contact_optimisation import resim as rs

    def t(name, growth):
        return SimpleNamespace(task=name, resim={"shift_growth_pos": growth}, residuals={"dynamics_eq6_max": 1e-9})

    txt = chapter._instability_text([t("a", 57.0), t("b", np.inf), t("c", 10 * rs.PERTURBATION), t("d", np.nan)])
    assert "The open loop of a, b is unstable" in txt and "take it 57 m away" in txt
    assert "and make the replay of b diverge (the start-shift column)" in txt and txt.rstrip().endswith("c: the 1 um shift grows less than 1000-fold.")
    assert ", d" not in txt and "d:" not in txt  # no replay, no claim
    assert chapter._growth(np.inf) == "diverged" and chapter._growth(0.0123) == "12.3"


def test_consistent_fine_guess_penetrates_nothing_and_keeps_eq_8a_and_the_cones():
    """``tasks.ts_consistent_guess`` on capsule_gripper's guess interpolated from N = 8 to 24 and
    lowered by 1 cm into the floor: the consistent poses touch at most, follow eq. 8a
    (velocities within their bounds), keep every tangential impulse in its cone and gamma at the slip speed (9b, 9c)."""
    from pacman_lab.contact_optimisation import tasks as tk
    from pacman_lab.contact_optimisation.transcription import interpolate_guess

    _, coarse = tk.build("capsule_gripper", 8)
    model, prob = tk.build("capsule_gripper", 24)
    lay, h = prob.layout, prob.h
    gap_slip = tk.gap_slip_function(model)

    def gaps_slips(G):
        Q, V = G[lay.slice("q")], G[lay.slice("v")]
        out = [gap_slip(Q[:, k], V[:, k]) for k in range(prob.N)]
        return np.array([np.array(g).ravel() for g, _ in out]), np.array([np.array(s).ravel() for _, s in out])

    G0 = interpolate_guess(coarse, coarse.guess, prob)
    G0[lay.slice("q")][1, :-1] -= 0.01  # 1 cm lower (the terminal pose is fixed): into the floor P2P3
    assert gaps_slips(G0)[0].min() < -5e-3
    G = tk.ts_consistent_guess(model, prob, G0)
    gaps, slips = gaps_slips(G)
    assert gaps.min() > -1e-7
    Q = np.c_[prob.w_init[lay.slice("q")], G[lay.slice("q")]]
    V = G[lay.slice("v")]
    lo, hi = prob.lbw[lay.slice("v")], prob.ubw[lay.slice("v")]
    inside = (lo < V) & (V < hi)  # eq. 8a, but for velocities clipped to their bounds (or fixed at T)
    assert inside[:3, :-1].all() and inside.mean() > 0.95
    np.testing.assert_allclose(np.diff(Q, axis=1)[inside], h * V[inside], atol=1e-12)
    lam_n, lam_t, gam = G[lay.slice("lam_n")], G[lay.slice("lam_t")], G[lay.slice("gam")]
    mu = float(prob.homotopy[-1][0])
    assert np.all(np.abs(lam_t[0::2] - lam_t[1::2]) <= mu * lam_n + 1e-12)  # 9c
    np.testing.assert_allclose(gam, np.abs(slips.T), atol=1e-12)  # 9b: gamma >= |slip|
    np.testing.assert_array_equal(G[lay.slice("lam_n")], G0[lay.slice("lam_n")])  # normal impulses as guessed


def test_consistent_fine_message():
    from dataclasses import replace

    from pacman_lab.contact_optimisation import chapter

    for bad in (("disk_env",), ("capsule",)):  # a penalty-model task, an unknown one
        with pytest.raises(ValueError, match=re.escape(
                f"Params.consistent_fine = {bad!r}: must be a tuple of time-stepping tasks: "
                "'capsule_gripper', 'disk_three_ts'")):
            replace(chapter.Params.fast(), consistent_fine=bad)


def test_consistent_fine_guess_names_the_step_it_cannot_clear():
    """A terminal pose fixed inside the floor: no configuration there penetrates nothing, and the
    error names the problem and the step."""
    from pacman_lab.contact_optimisation import tasks as tk

    model, prob = tk.build("capsule_gripper", 6)
    sq = prob.layout.slice("q")
    y = sq.start + 1
    prob.lbw[y, -1] = prob.ubw[y, -1] = 0.03  # capsule centre 3 cm up: 3 cm into P2P3 standing
    with pytest.raises(RuntimeError, match=re.escape("capsule_gripper: no penetration-free configuration near the "
                                                     "guess at step 6 (Infeasible_Problem_Detected)")):
        tk.ts_consistent_guess(model, prob, prob.guess)
