"""Chapter A.4 building blocks: belief, model fitting, observation model, costs, collision, PRM/A*.

Pure numpy/scipy/networkx (plus Pinocchio for the manipulator); no SAPIEN here.
"""
import itertools

import networkx as nx
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from pacman_lab.infogain_replanning.belief import Belief, BeliefError, fit_belief, icp, pose_errors
from pacman_lab.infogain_replanning.collision import CloudCollider, brute_force_collides
from pacman_lab.infogain_replanning.costs import CostParams, d_bound, information_J, mahalanobis
from pacman_lab.infogain_replanning.observation import (Evidence, ObjectModel, contact_probabilities,
                                                        evidence_loglik)
from pacman_lab.infogain_replanning.prm import astar


def _pose(p=(0, 0, 0), yaw=0.0):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", yaw).as_matrix()
    T[:3, 3] = p
    return T


def _box_cloud(n=3000, seed=0):
    """Points on an asymmetric box surface (10 x 6 x 4 cm) with outward normals."""
    r = np.random.default_rng(seed)
    half = np.array([0.05, 0.03, 0.02])
    P = r.uniform(-half, half, (n, 3))
    ax = r.integers(0, 3, n)
    sgn = r.choice([-1.0, 1.0], n)
    P[np.arange(n), ax] = sgn * half[ax]
    N = np.zeros((n, 3))
    N[np.arange(n), ax] = sgn
    return P, N


# ----------------------------------------------------------------------------- belief
def test_particle_filter_concentrates_on_the_true_pose():
    r = np.random.default_rng(1)
    true = np.array([0.1, -0.05, 0.0])
    poses = np.repeat(np.eye(4)[None], 3000, 0)
    poses[:, :3, 3] = r.uniform(-0.2, 0.2, (3000, 3))
    b = Belief(poses, np.ones(3000))
    spread0 = np.sqrt(np.trace(b.covariance()))
    for _ in range(5):  # a known Gaussian likelihood around the truth (sigma 3 cm)
        d = np.linalg.norm(b.positions() - true, axis=1)
        b = b.updated(-0.5 * (d / 0.03) ** 2).resampled(r, pos_noise=0.005, ang_noise=0.0)
    assert np.linalg.norm(b.mean()[:3, 3] - true) < 0.01
    assert np.sqrt(np.trace(b.covariance())) < 0.25 * spread0


def test_belief_with_zero_total_weight_is_a_clear_error():
    b = Belief(np.repeat(np.eye(4)[None], 3, 0), np.ones(3))
    with pytest.raises(BeliefError, match="zero likelihood under every particle"):
        b.updated(np.full(3, -np.inf))
    with pytest.raises(BeliefError, match="sum to > 0"):
        Belief(np.repeat(np.eye(4)[None], 3, 0), np.zeros(3))
    with pytest.raises(BeliefError, match="non-empty"):
        Belief(np.zeros((0, 4, 4)), np.zeros(0))


def test_icp_recovers_a_small_rigid_motion():
    P, _ = _box_cloud()
    from scipy.spatial import cKDTree

    T = _pose((0.01, -0.005, 0.003), 0.1)
    obs = P[:800] @ T[:3, :3].T + T[:3, 3]
    Test, rms = icp(cKDTree(P), P, obs, np.eye(4), iters=60, trim=1.0)
    lin, ang = pose_errors(Test, T)
    assert lin < 1e-4 and ang < 1e-3 and rms < 1e-4


def test_fit_belief_finds_the_pose_and_rejects_an_empty_view():
    P, _ = _box_cloud()
    T = _pose((0.3, 0.1, 0.0), 0.4)
    noise = np.random.default_rng(2).normal(0, 0.0005, P.shape)
    obs = (P + noise) @ T[:3, :3].T + T[:3, 3]  # a fresh, noisy look at the whole box
    b, rec = fit_belief(P, obs, 8, np.random.default_rng(0), n_coarse=8, subsample=300)
    lin, ang = pose_errors(b.mode(), T)
    assert lin < 0.003 and ang < 0.05
    assert rec["kept"] == b.n >= 2
    with pytest.raises(ValueError, match="observed cloud must be an"):
        fit_belief(P, np.zeros((0, 3)), 8, np.random.default_rng(0))


def test_pose_errors_are_distance_and_quaternion_angle():
    lin, ang = pose_errors(_pose((0.03, 0.04, 0), 0.3), _pose((0, 0, 0), 0.0))
    assert lin == pytest.approx(0.05) and ang == pytest.approx(0.3)


# ----------------------------------------------------------------------------- observation model
def test_contact_probability_follows_sec_4_1():
    P, N = _box_cloud()
    m = ObjectModel(P, N)
    hyp = np.eye(4)[None]
    # a pad 1 cm above the top face (z = 0.02) facing down: eta exp(-lambda d)
    tips = np.array([[0.0, 0.0, 0.03]])
    h = contact_probabilities(m, hyp, tips, np.array([[0.0, 0.0, -1.0]]), lam=100.0, d_max=0.1)
    assert h[0, 0] == pytest.approx(np.exp(-100.0 * 0.01), rel=0.05)
    # the back of the finger (pad facing away) and beyond d_max give 0
    assert contact_probabilities(m, hyp, tips, np.array([[0.0, 0.0, 1.0]]), 100.0, 0.1)[0, 0] == 0.0
    far = np.array([[0.0, 0.0, 0.5]])
    assert contact_probabilities(m, hyp, far, np.array([[0.0, 0.0, -1.0]]), 100.0, 0.1)[0, 0] == 0.0


def test_evidence_favours_consistent_hypotheses():
    P, N = _box_cloud()
    m = ObjectModel(P, N)
    poses = np.stack([_pose((dx, 0, 0)) for dx in (0.0, 0.015, -0.015)])
    # a finger capsule touching the +x face (x = 0.05) of the true pose, radius 1 cm
    a = np.array([[0.06, -0.01, 0.0]])
    b = np.array([[0.06, 0.01, 0.0]])
    ll = evidence_loglik(m, poses, Evidence(touch=(a, b, np.array([0.01]))), sigma=0.01)
    assert np.argmax(ll) == 0
    # no contact there: the hypothesis pushed into the finger (+1.5 cm: its axis 5 mm behind the
    # face) is the unlikely one
    ll = evidence_loglik(m, poses, Evidence(free=[(a, b, np.array([0.01]))]), sigma=0.01)
    assert np.argmin(ll) == 1 and ll[2] == 0.0


# ----------------------------------------------------------------------------- costs
def test_information_term_is_one_when_hypotheses_agree_and_falls_as_they_spread():
    h1 = np.full((5, 5), 0.3)
    assert information_J(h1) == pytest.approx(1.0)
    vals = []
    for s in (0.05, 0.2, 0.5):
        h = h1.copy()
        h[1:] += s * np.linspace(-1, 1, 5)[None, :] * np.arange(1, 5)[:, None]
        vals.append(information_J(h))
    assert vals[0] > vals[1] > vals[2] and all(0 < v < 1 for v in vals)
    assert information_J(h1, "eq2") == pytest.approx(4 / 5)  # Eq. (2): 1/k over k-1 terms
    with pytest.raises(ValueError, match="k >= 2"):
        information_J(h1[:1])


def test_d_bound_is_infinite_outside_the_balls():
    cp = CostParams()
    x0, x1 = np.zeros(3), np.full(3, 0.1)
    T0, T1 = np.eye(4), _pose((0.05, 0, 0))
    expect = cp.zeta * cp.w_lin * 0.05 + (1 - cp.zeta) * np.linalg.norm(x1 - x0)
    assert d_bound(x0, x1, T0, T1, cp) == pytest.approx(expect)
    assert d_bound(x0, x1, T0, _pose((1.0, 0, 0)), cp) == np.inf  # beyond r_l
    assert d_bound(x0, np.full(3, 5.0), T0, T1, cp) == np.inf  # beyond r
    assert mahalanobis([0.02, 0, 0], [0, 0, 0], np.array([1e-4, 1, 1])) == pytest.approx(2.0)


# ----------------------------------------------------------------------------- collision
def test_cloud_collider_agrees_with_brute_force():
    r = np.random.default_rng(3)
    P = r.uniform(-0.1, 0.1, (2000, 3)) + [0.5, 0, 0.2]
    col = CloudCollider(P, table_z=None)
    for _ in range(200):
        a = r.uniform([0.3, -0.2, 0.0], [0.7, 0.2, 0.4], (6, 3))
        b = a + r.normal(0, 0.05, (6, 3))
        rad = r.uniform(0.002, 0.03, 6)
        Tb = np.stack([_pose(r.uniform([0.35, -0.15, 0.05], [0.65, 0.15, 0.35]), r.uniform(-3, 3))
                       for _ in range(2)])
        half = r.uniform(0.005, 0.04, (2, 3))
        ref = brute_force_collides(P, a, b, rad, Tb, half)
        assert np.array_equal(col.body_hits(a, b, rad, Tb, half), ref)
        assert col.collides(a, b, rad, Tb, half) == bool(ref.any())


def test_collider_table_and_bad_input():
    col = CloudCollider(np.array([[1.0, 1.0, 1.0]]), table_z=0.0)
    a = np.array([[0.0, 0.0, 0.005]])
    assert col.collides(a, a, np.array([0.01]), np.zeros((0, 4, 4)), np.zeros((0, 3)))
    assert not col.collides(a + [0, 0, 0.1], a + [0, 0, 0.1], np.array([0.01]), np.zeros((0, 4, 4)), np.zeros((0, 3)))
    with pytest.raises(ValueError, match="non-empty \\(n, 3\\) array"):
        CloudCollider(np.zeros((0, 3)))


# ----------------------------------------------------------------------------- A*
def test_astar_agrees_with_exhaustive_search_on_a_small_roadmap():
    r = np.random.default_rng(5)
    X = r.uniform(0, 1, (9, 2))
    G = nx.Graph()
    for i, j in itertools.combinations(range(9), 2):
        if r.random() < 0.45:
            G.add_edge(i, j)
    G.add_edges_from([(0, 3), (3, 8)])
    hidden = {(1, 2), (2, 1)}

    def w(u, v, _d):  # Euclidean, one edge "in collision"
        return None if (u, v) in hidden else float(np.linalg.norm(X[u] - X[v]))

    path, cost = astar(G, 0, 8, w, heuristic=lambda u, t: float(np.linalg.norm(X[u] - X[t])))
    best = min(sum(w(a, b, None) for a, b in zip(p[:-1], p[1:]))
               for p in nx.all_simple_paths(G, 0, 8)
               if all(w(a, b, None) is not None for a, b in zip(p[:-1], p[1:])))
    assert cost == pytest.approx(best)
    Gd = G.copy()
    Gd.remove_edges_from([(1, 2)])
    for u, v in Gd.edges:
        Gd[u][v]["weight"] = w(u, v, None)
    assert cost == pytest.approx(nx.dijkstra_path_length(Gd, 0, 8))
