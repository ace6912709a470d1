"""Tests of chapter 1.2.5 (annex A.5): equilibrium (eq. 2-6), soft-RRT* (Algorithm 1), baselines."""
import os
import re
from dataclasses import replace

import numpy as np
import pytest

os.environ.setdefault("OMP_NUM_THREADS", "1")

from pacman_lab.soft_rrt.equilibrium import EquilibriumSolver  # noqa: E402
from pacman_lab.soft_rrt.planner import (  # noqa: E402
    START_ERROR, PlannerConfig, SoftRRTStar, acceptance_rate, densify)
from pacman_lab.soft_rrt.system import HandProblem  # noqa: E402

P = HandProblem()


@pytest.fixture(scope="module")
def solver():
    return EquilibriumSolver(P)


@pytest.fixture(scope="module")
def ends():
    return P.grasp_ik(P.start_disk), P.grasp_ik(P.goal_disk)


def _eq_2_5_residuals(x, q_r):
    """Eq. 2-5 evaluated independently of the CasADi graph (plain numpy, analytic Jacobians)."""
    q, u, f, tau = x[0:4], x[4:7], x[7:11], x[11:15]
    th = u[2]
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    dR = np.array([[-np.sin(th), -np.cos(th)], [np.cos(th), -np.sin(th)]])
    G = np.zeros((3, 4))
    J = np.zeros((4, 4))
    p_h = np.zeros(4)
    tips = P.tips(q)
    for i in range(2):
        Q = u[:2] + R @ P.rho[i]
        p_h[2 * i:2 * i + 2] = tips[i] - Q
        G[:2, 2 * i:2 * i + 2] = np.eye(2)
        G[2, 2 * i:2 * i + 2] = dR @ P.rho[i]
        a1 = np.pi / 2 + q[2 * i]
        a2 = a1 + q[2 * i + 1]
        J[2 * i:2 * i + 2, 2 * i:2 * i + 2] = [[-P.l1 * np.sin(a1) - P.l2 * np.sin(a2), -P.l2 * np.sin(a2)],
                                             [P.l1 * np.cos(a1) + P.l2 * np.cos(a2), P.l2 * np.cos(a2)]]
    return (np.asarray(P.w) + G @ f,            # (2)
            tau - J.T @ f,                       # (3)
            f - P.k_c * p_h,                     # (4)
            tau - P.k_q * (q_r - q))             # (5)


def test_equilibrium_satisfies_eq_2_to_5(solver, ends):
    rng = np.random.default_rng(0)
    Q = np.concatenate([ends[0] + rng.normal(0, 0.15, (40, 4)), rng.uniform(P.lo, P.hi, (40, 4))])
    E = solver.solve(Q)
    assert E.converged.mean() > 0.95
    for x, qr in zip(E.x()[E.converged], Q[E.converged]):
        for r in _eq_2_5_residuals(x, qr):
            assert np.max(np.abs(r)) < 1e-8
    # with w = 0 the two normal forces are equal and the tangential ones vanish (Sec. VI)
    ok = E.converged
    assert np.allclose(E.f_n[ok, 0], E.f_n[ok, 1], atol=1e-8)
    assert np.max(np.abs(E.f_t[ok])) < 1e-8


def test_problem6_ipopt_and_rootfinder_agree_with_newton(solver, ends):
    q_r = ends[0] + np.array([0.05, -0.04, 0.03, 0.02])
    x_newton = solver.solve(q_r).x()[0]
    x_ipopt = solver.solve_problem6(q_r)
    x_root = solver.solve_rootfinder(q_r)
    assert np.max(np.abs(x_ipopt - x_newton)) < 1e-7
    assert np.max(np.abs(x_root - x_newton)) < 1e-9


def test_force_sensitivity_matches_finite_differences(solver, ends):
    q_r = ends[1] + np.array([0.03, 0.02, -0.02, 0.01])
    E = solver.solve(q_r)
    h = 1e-6
    fd = np.stack([(solver.solve(q_r + h * e).f_n[0] - E.f_n[0]) / h for e in np.eye(4)], -1)
    assert np.allclose(fd, E.dfn_dqr[0], atol=1e-4)
    # the lean single-state path (OMPL callbacks) gives the same numbers
    x, fn, dfn, ok = solver.solve_single(q_r)
    assert ok and np.allclose(x, E.x()[0], atol=1e-12) and np.allclose(dfn, E.dfn_dqr[0], atol=1e-12)
    assert P.clearance_single(E.q[0], E.u[0]) == pytest.approx(P.clearance(E.q, E.u)[0], abs=1e-12)


def test_start_and_goal_lie_on_the_rigid_constraint(solver, ends):
    E = solver.solve(np.stack(ends))
    assert np.max(E.C) < 1e-9                       # C(q) = 0: zero contact force
    assert np.all(P.clearance(E.q, E.u) > 0)


@pytest.fixture(scope="module")
def tree(ends, solver):
    cfg = PlannerConfig(n_iter=250, time_budget=float("inf"))
    return SoftRRTStar(P, *ends, cfg, np.random.default_rng(3), solver=solver).plan()


def test_every_tree_edge_respects_epsilon(tree, solver):
    assert len(tree.nodes) > 50
    assert np.all(tree.edge_max_C[1:] <= P.epsilon)
    # re-check every edge independently at the edge resolution
    pts = []
    for k in range(1, len(tree.nodes)):
        pts.append(densify(np.stack([tree.nodes[tree.parent[k]], tree.nodes[k]]), 0.05)[1:])
    E = solver.solve(np.concatenate(pts))
    assert np.all(E.converged)
    assert np.max(E.C) <= P.epsilon
    assert np.min(P.clearance(E.q, E.u)) >= 0


def test_rrtstar_cost_never_increases_and_costs_are_consistent(tree):
    assert tree.solved
    costs = [c for _, _, c in tree.anytime]
    assert np.all(np.diff(costs) <= 0)
    assert tree.cost_increases == 0
    # cost-to-come = parent's cost + edge length everywhere (rewiring propagated)
    k = np.arange(1, len(tree.nodes))
    seg = np.linalg.norm(tree.nodes[k] - tree.nodes[tree.parent[k]], axis=1)
    assert np.allclose(tree.cost[k], tree.cost[tree.parent[k]] + seg, atol=1e-9)
    assert np.isclose(tree.path_cost, np.sum(np.linalg.norm(np.diff(tree.path, axis=0), axis=1)))


def test_planner_is_deterministic_under_a_seed(ends, solver):
    cfg = PlannerConfig(n_iter=80, time_budget=float("inf"))
    a = SoftRRTStar(P, *ends, cfg, np.random.default_rng(11), solver=solver).plan()
    b = SoftRRTStar(P, *ends, cfg, np.random.default_rng(11), solver=solver).plan()
    c = SoftRRTStar(P, *ends, cfg, np.random.default_rng(12), solver=solver).plan()
    assert np.array_equal(a.nodes, b.nodes) and np.array_equal(a.parent, b.parent)
    assert not np.array_equal(a.nodes[:20], c.nodes[:20])


def test_start_violating_epsilon_raises_clear_error(ends, solver):
    bad = ends[0] + np.array([0.3, 0.0, -0.3, 0.0])     # fingers pressed into the disk
    c = solver.solve(bad).C[0]
    assert c > P.epsilon
    msg = START_ERROR.format(c=c, eps=P.epsilon)
    assert msg.startswith("start configuration violates the relaxed constraint: C(q_start) = ")
    with pytest.raises(ValueError, match="^" + re.escape(msg) + "$"):
        SoftRRTStar(P, bad, ends[1], PlannerConfig(), np.random.default_rng(0), solver=solver)


def test_projection_lands_on_the_constraint(ends, solver):
    pl = SoftRRTStar(P, *ends, PlannerConfig(), np.random.default_rng(0), mode="project", solver=solver)
    Q = ends[0] + np.random.default_rng(1).normal(0, 0.2, (30, 4))
    proj, ok = pl.project(Q)
    assert ok.mean() > 0.5
    assert np.max(np.abs(solver.solve(proj[ok]).f_n.mean(-1))) <= pl.cfg.proj_tol


def test_acceptance_rate_grows_with_epsilon_and_bias_helps(solver):
    rng = np.random.default_rng(5)
    lo = acceptance_rate(P, 0.3, "uniform", 1500, rng, solver=solver)
    hi = acceptance_rate(P, 3.0, "uniform", 1500, rng, solver=solver)
    bi = acceptance_rate(P, 3.0, "biased", 1500, rng, solver=solver)
    assert lo["rho"] < hi["rho"] < bi["rho"]


def test_urdf_kinematics_match_the_model():
    pytest.importorskip("sapien")
    from pacman_lab.sim.scene import load_urdf, make_scene
    from pacman_lab.soft_rrt.execution import disk_urdf, hand_urdf
    scene = make_scene(ground_z=None)
    hand = load_urdf(scene, hand_urdf(P), name="planar_two_finger")
    disk = load_urdf(scene, disk_urdf(P), name="planar_disk")
    names = [j.get_name() for j in hand.get_active_joints()]
    assert sorted(names) == ["f1_j1", "f1_j2", "f2_j1", "f2_j2"]
    assert len(disk.get_active_joints()) == 3
    q = np.array([0.4, -1.2, -0.3, 1.0])
    qpos = np.zeros(4)
    qpos[[names.index(n) for n in ("f1_j1", "f1_j2", "f2_j1", "f2_j2")]] = q
    hand.set_qpos(qpos)
    links = {l.get_name(): l for l in hand.get_links()}
    for i in range(2):
        p = np.asarray(links[f"f{i + 1}_tip"].get_entity_pose().p)[:2]
        assert np.allclose(p, P.tips(q)[i], atol=1e-6)


def test_ompl_rrtstar_path_respects_epsilon(ends, solver):
    pytest.importorskip("ompl")
    from pacman_lab.soft_rrt.baselines import run_ompl
    cfg = PlannerConfig(time_budget=1.0, stop_at_first=True)
    r = run_ompl(P, *ends, cfg, seed=1, variant="ompl-RRT*", solver=solver)
    assert r.solved
    assert r.max_path_C <= P.epsilon
    with pytest.raises(ValueError, match="unknown OMPL variant 'x'"):
        run_ompl(P, *ends, cfg, seed=1, variant="x", solver=solver)


def test_comparisons_when_projection_never_solves_in_the_median_run():
    """A CPU budget too small for projection RRT* in most seeds: the time ratio is infinite and the
    side-by-side table says so in words instead of failing to format it."""
    from pacman_lab.core.tables import comparison_table
    from pacman_lab.soft_rrt.chapter import Params, Results

    recs = ([{"planner": "soft-RRT*", "first_solution_time": 0.5, "path_cost": 2.0}] * 3
            + [{"planner": "projection RRT*", "first_solution_time": None, "path_cost": None}] * 2
            + [{"planner": "projection RRT*", "first_solution_time": 1.0, "path_cost": 2.5}])
    r = Results(params=Params(n_seeds=3, budget=1.0), problem={"epsilon": 0.1}, rho=[], main={}, tree_edge_max_C=[],
                path={"C": [0.05], "clearance": [0.01]}, fine_max_C=0.06, free_run={"crosses_obstacle": True},
                comparison=recs, execution={}, timings={})
    assert r.summary()["projection RRT*"]["t_ratio_to_soft"] == float("inf")
    row = [c for c in r.comparisons() if c.quantity.startswith("time to first solution, projection")][0]
    assert row.ours == "projection: no solution in the median run"
    assert "projection: no solution in the median run" in comparison_table(r.comparisons())
