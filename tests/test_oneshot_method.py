"""The A.3 method (Kopicki et al.): kernels (Eqs 2-7), surface features (Eq. 8), contact and
configuration models (Eqs 10-16), query densities (Alg. 1) and grasp generation (Alg. 2)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats
from scipy.integrate import cumulative_trapezoid, quad

from pacman_lab.oneshot_grasping.features import surface_features
from pacman_lab.oneshot_grasping.inference import (GenerationSettings, _Cloud, _select, _TypeState, collision_depth,
                                                   generate, query_density, score_grasps)
from pacman_lab.oneshot_grasping.kernels import (ProductKDE, log_c4, log_theta, matrix_to_quat, qmul, quat_to_matrix,
                                                 sample_theta)
from pacman_lab.oneshot_grasping.models import (HandConfigModel, HandKinematics, close_fingers, learn_grasp,
                                                rigid_inverse)

E0 = np.array([1.0, 0.0, 0.0, 0.0])
RADIUS, HEIGHT = 0.035, 0.16  # the procedural cylinder (m), axis z, centred at the origin


def _theta_radial(kappa):
    """Theta (Eq. 5, mu = identity) integrated over the 2-spheres of points at angle t from mu:
    4 pi sin^2(t) Theta(cos t), t in [0, pi] (the area element of S^3 about mu)."""
    return lambda t: 4 * np.pi * np.sin(t) ** 2 * np.exp(
        log_theta(np.stack([np.cos(t), np.sin(t), 0 * t, 0 * t], -1), E0, kappa))


# ----------------------------------------------------------------------------- Eq. (5)
@pytest.mark.parametrize("kappa", [0.0, 0.5, 20.0, 200.0, 1000.0, 5000.0])
def test_vmf_integrates_to_one_on_s3(kappa):
    total = quad(_theta_radial(kappa), 0, np.pi, points=[0.01, 0.05, 0.2, np.pi - 0.2], limit=400)[0]
    assert total == pytest.approx(1.0, abs=1e-6)


def test_vmf_monte_carlo_mass_and_antipodal_symmetry():
    rng = np.random.default_rng(3)
    q = rng.normal(size=(400_000, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)  # uniform on S^3, area 2 pi^2
    mu = np.array([0.3, -0.5, 0.1, 0.8]) / np.linalg.norm([0.3, -0.5, 0.1, 0.8])
    mass = 2 * np.pi ** 2 * np.exp(log_theta(q, mu, 3.0)).mean()
    assert mass == pytest.approx(1.0, abs=0.02)
    assert np.allclose(log_theta(q[:1000], mu, 200.0), log_theta(-q[:1000], mu, 200.0))
    assert np.allclose(log_theta(q[:1000], mu, 200.0), log_theta(q[:1000], -mu, 200.0))
    assert np.isfinite(log_c4(1e5)) and log_c4(0.0) == pytest.approx(-math.log(2 * math.pi ** 2))
    with pytest.raises(ValueError, match="kappa"):
        log_c4(-1.0)


@pytest.mark.parametrize("kappa", [5.0, 200.0])
def test_sample_theta_matches_eq5(kappa):
    rng = np.random.default_rng(7)
    mu = qmul(np.array([np.cos(0.4), 0, np.sin(0.4), 0]), np.array([np.cos(1.0), np.sin(1.0), 0, 0]))
    s = sample_theta(mu, kappa, 20_000, rng)
    assert np.allclose(np.linalg.norm(s, axis=1), 1.0)
    assert 0.4 < (s @ mu > 0).mean() < 0.6  # both antipodal halves are drawn
    t = np.arccos(np.clip(np.abs(s @ mu), 0, 1))
    grid = np.linspace(0, np.pi / 2, 20_001)
    pdf = 2 * _theta_radial(kappa)(grid)  # folded onto [0, pi/2] by the antipodal symmetry
    cdf = cumulative_trapezoid(pdf, grid, initial=0.0)
    assert cdf[-1] == pytest.approx(1.0, abs=1e-4)
    assert stats.kstest(t, lambda x: np.interp(x, grid, cdf)).pvalue > 1e-3


# ----------------------------------------------------------------------------- Eqs (2), (6), (7)
def _toy_kde(rng, K=4):
    return ProductKDE(p=rng.normal(scale=0.05, size=(K, 3)),
                      q=sample_theta(E0, 1.0, K, rng),
                      r=np.array([[0.0, 0.0], [30.0, 0.0], [30.0, 30.0], [-20.0, 5.0]])[:K],
                      w=np.array([0.1, 0.2, 0.3, 0.4])[:K], sigma_p=0.01, kappa=100.0, sigma_r=4.0)


def test_kde_samples_match_density():
    rng = np.random.default_rng(11)
    kde = _toy_kde(rng)
    n = 60_000
    p, q, r = kde.sample(n, rng)
    # mixture moments of the position and descriptor parts (Eq. 2)
    for x, mu, s in ((p, kde.p, kde.sigma_p), (r, kde.r, kde.sigma_r)):
        mean = kde.w @ mu
        cov = (kde.w[:, None, None] * (mu[:, :, None] * mu[:, None, :])).sum(0) + s ** 2 * np.eye(mu.shape[1]) \
            - np.outer(mean, mean)
        assert np.allclose(x.mean(0), mean, atol=4 * np.sqrt(np.diag(cov).max() / n))
        assert np.allclose(np.cov(x.T), cov, rtol=0.05, atol=0.05 * np.diag(cov).max())
    # KS of the first position coordinate against the mixture CDF
    cdf = lambda x: (kde.w[None] * stats.norm.cdf((np.asarray(x)[:, None] - kde.p[None, :, 0]) / kde.sigma_p)).sum(1)
    assert stats.kstest(p[:, 0], cdf).pvalue > 1e-3
    # orientation: each sample sits near its kernel's mu (Theta spread ~ 2/sqrt(kappa) rad)
    ang = 2 * np.arccos(np.clip(np.abs(q @ kde.q.T).max(1), 0, 1))
    assert np.median(ang) < 4 / np.sqrt(kde.kappa)


def test_truncated_log_pdf_matches_exact_sum():
    rng = np.random.default_rng(5)
    K = 3000
    kde = ProductKDE(p=rng.normal(scale=0.05, size=(K, 3)), q=sample_theta(E0, 2.0, K, rng), r=None,
                     w=rng.random(K), sigma_p=0.005, kappa=200.0, truncation=4.0, k_nn=16)
    p, q, _ = kde.sample(3000, rng)
    fast, exact = kde.log_pdf(p=p, q=q), kde.log_pdf(p=p, q=q, exact=True)
    kde.prefilter = True  # the 3-D position pre-filter changes nothing but the cost
    assert np.array_equal(kde.log_pdf(p=p, q=q), fast)
    kde.prefilter = False
    err = exact - fast
    assert np.all(err > -1e-9)  # a truncated sum never exceeds the full one
    assert np.median(err) < 1e-3
    dense = exact > np.median(exact)
    assert err[dense].max() < 0.05
    far = kde.log_pdf(p=p[:5] + 1.0, q=q[:5])  # far from every kernel: finite, and decreasing with distance
    farther = kde.log_pdf(p=p[:5] + 2.0, q=q[:5])
    assert np.all(np.isfinite(far)) and np.all(farther < far)


def test_marginal_and_conditional_sampling_eq6_eq7():
    rng = np.random.default_rng(13)
    kde = _toy_kde(rng)
    kde.p = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)  # far apart: a sample names its kernel
    r = np.array([25.0, 10.0])
    logits = np.log(kde.w) + stats.multivariate_normal(mean=[0, 0], cov=kde.sigma_r ** 2).logpdf(r - kde.r)
    assert kde.log_marginal_r(r)[0] == pytest.approx(np.log(np.exp(logits).sum()), rel=1e-10)  # Eq. (6)
    assert kde.log_pdf(r=r[None], exact=True)[0] == pytest.approx(kde.log_marginal_r(r)[0], abs=1e-9)
    kde.precompute_marginal_r()  # the tabulated Eq. (6) agrees with the exact sum
    rr = rng.uniform(-40, 60, size=(2000, 2))
    err = np.abs(kde.log_marginal_r(rr) - kde.log_marginal_r(rr, exact=True))
    ex = kde.log_marginal_r(rr, exact=True)
    assert err[ex > ex.max() - 5].max() < 0.015 and err.max() < 0.2  # the far tails interpolate worse
    assert kde.log_marginal_r(r)[0] == pytest.approx(np.log(np.exp(logits).sum()), abs=0.02)
    assert kde.log_pdf(r=r[None])[0] == pytest.approx(kde.log_marginal_r(r, exact=True)[0], abs=1e-3)  # truncated at 4 std
    n = 40_000
    p, q = kde.sample_conditional(r, n, rng)
    which = np.argmin(((p[:, None, :] - kde.p[None]) ** 2).sum(-1), axis=1)
    expected = np.exp(logits - logits.max())
    expected /= expected.sum()
    freq = np.bincount(which, minlength=4) / n
    assert np.all(np.abs(freq - expected) < 4 * np.sqrt(expected * (1 - expected) / n) + 1e-4)
    # and the pose noise about the chosen kernel is the kernel's own (Eq. 7's N_3 Theta)
    k = int(np.argmax(expected))
    assert np.std(p[which == k] - kde.p[k]) == pytest.approx(kde.sigma_p, rel=0.05)
    pr, _ = kde.sample_conditional(np.tile(r, (5, 1)), None, rng)  # one sample per row
    assert pr.shape == (5, 3)


# ----------------------------------------------------------------------------- Eq. (8)
def _cylinder_cloud(n=6000, seed=0):
    import trimesh

    m = trimesh.creation.cylinder(radius=RADIUS, height=HEIGHT, sections=128)
    pts, fi = trimesh.sample.sample_surface(m, n, seed=seed)
    return np.asarray(pts), np.asarray(m.face_normals[fi])


def test_surface_features_cylinder_and_sphere():
    import trimesh

    pts, nrm = _cylinder_cloud()
    f = surface_features(pts, radius=0.012, rng=np.random.default_rng(0))  # PCA normals, outward
    side = np.abs(nrm[f.index, 2]) < 0.5
    away = np.abs(pts[f.index][:, 2]) < HEIGHT / 2 - 0.015
    s = side & away
    assert np.median(f.r[s, 0]) == pytest.approx(1 / RADIUS, rel=0.1)
    assert np.median(np.abs(f.r[s, 1])) < 0.1 / RADIUS
    assert np.median(np.abs(f.k2[s, 2])) > 0.99  # k2 along the axis, k1 around it
    radial = pts[f.index][s, :2] / np.linalg.norm(pts[f.index][s, :2], axis=1, keepdims=True)
    assert np.median(np.einsum("ij,ij->i", f.normals[s, :2], radial)) > 0.99  # outward normals
    R = f.R
    assert np.allclose(np.einsum("nji,njk->nik", R, R), np.eye(3), atol=1e-9) and np.all(np.linalg.det(R) > 0)
    assert np.allclose(quat_to_matrix(f.q), R, atol=1e-9)
    assert np.allclose(np.cross(f.normals, f.k1), f.k2)
    ephi = np.column_stack([-radial[:, 1], radial[:, 0], np.zeros(len(radial))])  # around the axis
    assert 0.4 < (np.einsum("ij,ij->i", f.k1[s], ephi) > 0).mean() < 0.6  # the sign of (k1, k2) is drawn
    sph = trimesh.creation.icosphere(4, radius=0.05)
    P, _ = trimesh.sample.sample_surface(sph, 5000, seed=1)
    g = surface_features(np.asarray(P), radius=0.015, rng=np.random.default_rng(1))
    assert np.median(g.r, axis=0) == pytest.approx([20.0, 20.0], rel=0.1)
    a = surface_features(pts, radius=0.012, rng=np.random.default_rng(4))
    b = surface_features(pts, radius=0.012, rng=np.random.default_rng(4))
    assert np.array_equal(a.q, b.q)


def test_surface_features_bad_inputs():
    pts, nrm = _cylinder_cloud(500)
    with pytest.raises(ValueError, match=r"^points: is empty"):
        surface_features(np.zeros((0, 3)))
    bad = pts.copy()
    bad[7, 1] = np.nan
    with pytest.raises(ValueError, match=r"^points: contains NaN or inf in 1 rows \(first: row 7\)"):
        surface_features(bad)
    with pytest.raises(ValueError, match=r"^points: must be an \(n, 3\) array"):
        surface_features(pts[:, :2])
    with pytest.raises(ValueError, match=r"^points: 5 points are too few for curvature"):
        surface_features(pts[:5])
    with pytest.raises(ValueError, match=r"^points: no point has min_neighbours = 10 neighbours"):
        surface_features(pts[::10], radius=1e-4)
    with pytest.raises(ValueError, match=r"^normals: shape"):
        surface_features(pts, normals=nrm[:10])
    with pytest.raises(ValueError, match=r"^radius = -0.01"):
        surface_features(pts, radius=-0.01)


# ----------------------------------------------------------------------------- the hand (Eq. 22)
@pytest.fixture(scope="module")
def hand():
    return HandKinematics()


def test_batched_fk_matches_pinocchio(hand):
    rng = np.random.default_rng(2)
    Q = rng.uniform(hand.lower, hand.upper, size=(8, hand.D))
    W = np.eye(4)
    W[:3, :3] = quat_to_matrix(sample_theta(E0, 0.0, 1, rng)[0])
    W[:3, 3] = [0.3, -0.2, 0.9]
    S = hand.fk(W, Q)
    P, Qq = hand.fk_pq(W[:3, 3], matrix_to_quat(W[:3, :3]), Q)
    assert len(hand.links) == 16 and hand.D == 20
    for b in range(len(Q)):
        ref = hand.fk_pinocchio(W, Q[b])
        for i, link in enumerate(hand.links):
            assert np.abs(S[b, i] - ref[link]).max() < 1e-12
            assert np.abs(P[b, i] - ref[link][:3, 3]).max() < 1e-12
            assert np.abs(quat_to_matrix(Qq[b, i]) - ref[link][:3, :3]).max() < 1e-12
    qp = hand.project(Q)
    assert hand.kin.coupling_residual(qp[0]) == 0.0 and np.all(qp >= hand.lower) and np.all(qp <= hand.upper)


def test_link_surfaces_signed_distance(hand):
    rng = np.random.default_rng(4)
    for link in (hand.palm, "dlr_index_distal_link"):
        on = hand.surface_points(link, 500, rng)
        d, a = hand.signed_distance(link, on)
        assert np.abs(d).max() < 1e-9 and np.allclose(a, on, atol=1e-9)
        n = rng.normal(size=(500, 3))
        x = on + 0.004 * n / np.linalg.norm(n, axis=1, keepdims=True)
        d, a = hand.signed_distance(link, x)
        assert np.all(np.abs(d) <= 0.004 + 1e-9)
        assert np.allclose(np.abs(d), np.linalg.norm(x - a, axis=1), atol=1e-9)
        assert np.abs(hand.signed_distance(link, a)[0]).max() < 1e-9


# ----------------------------------------------------------------------------- a demonstration
@pytest.fixture(scope="module")
def demo(hand):
    """A wrap grasp demonstrated on a cylinder's sampled surface: the palm faces the axis 2 cm
    off the surface, fingers curl horizontally and are closed until a link touches the cloud."""
    pts, nrm = _cylinder_cloud()
    f = surface_features(pts, normals=nrm, radius=0.012, rng=np.random.default_rng(0))
    c = np.array([0.01 + RADIUS + 0.02, 0.04, 0.0])  # the axis in the hand frame
    Rw = np.column_stack([[-1.0, 0, 0], [0, 1.0, 0], [0, 0, -1.0]])  # palm normal -x, fingers +y
    W = np.eye(4)
    W[:3, :3] = Rw
    W[:3, 3] = -Rw @ c
    q = close_fingers(hand, W, np.zeros(hand.D), pts)
    g = learn_grasp("wrap", hand, W, q, f)
    return dict(points=pts, features=f, wrist=W, q=q, grasp=g)


def test_contact_models_follow_eq11_eq12(hand, demo):
    g, f, W, q = demo["grasp"], demo["features"], demo["wrist"], demo["q"]
    assert hand.palm in g.contacts and g.n_q >= 4
    S = dict(zip(hand.links, hand.fk(W, q)[0]))
    for link, cm in g.contacts.items():
        Sinv = rigid_inverse(S[link])
        d = np.abs(hand.signed_distance(link, f.p @ Sinv[:3, :3].T + Sinv[:3, 3])[0])
        assert cm.n_features <= int((d < cm.delta).sum()) and cm.n_features >= g.settings.min_features
        # Eq. (12): every kernel u_ij composed with some feature frame v_j gives back s_i
        kde = cm.kde
        U = np.zeros((len(kde), 4, 4))
        U[:, :3, :3], U[:, :3, 3], U[:, 3, 3] = quat_to_matrix(kde.q), kde.p, 1.0
        dist_link = np.linalg.norm(kde.p, axis=1)  # |p_ij| is the link origin's distance to p_j
        V = S[link] @ rigid_inverse(U)  # = v_j
        assert np.allclose(V[:, :3, :3].transpose(0, 2, 1) @ V[:, :3, :3], np.eye(3), atol=1e-9)
        Vd = np.abs(hand.signed_distance(link, np.einsum("ij,nj->ni", Sinv[:3, :3], V[:, :3, 3]) + Sinv[:3, 3])[0])
        assert Vd.max() < cm.delta and dist_link.max() < 0.2
        # Eq. (11) weights: exp(-lambda d^2), normalised
        w = np.exp(-cm.lam * Vd ** 2)
        assert np.allclose(kde.w, w / w.sum(), rtol=1e-9)


def test_config_model_eq14_16():
    rng = np.random.default_rng(0)
    hg, ht = rng.uniform(0, 1, 20), rng.uniform(0, 1, 20)
    C = HandConfigModel(h_g=hg, h_t=ht, alpha=2.0, beta=1.0, K_C=101, sigma=0.0157)
    h = np.vstack([C.sample(500, rng), hg, ht, 2 * hg - ht, 3 * hg - 2 * ht])
    assert np.allclose(C.log_pdf(h), C.log_pdf(h, window=None), atol=1e-9)
    lp = C.log_pdf(np.vstack([hg, ht, 2 * hg - ht]))
    assert lp[0] > lp[1] and lp[1] == pytest.approx(lp[2], abs=1e-6)  # w peaks at h_g, symmetric in gamma
    assert C.log_pdf(3 * hg - 2 * ht)[0] < lp[1] - 100  # beyond beta: no support


def test_learn_grasp_bad_inputs(hand, demo):
    f, W, q = demo["features"], demo["wrist"], demo["q"]
    with pytest.raises(ValueError, match=r"^q_hand: a hand configuration has D = 20"):
        learn_grasp("x", hand, W, q[:5], f)
    with pytest.raises(ValueError, match=r"^wrist_T: is not a rigid transform"):
        learn_grasp("x", hand, 2 * W, q, f)
    with pytest.raises(ValueError, match=r"^learn_grasp: unknown settings \['lamda'\]"):
        learn_grasp("x", hand, W, q, f, lamda=3.0)
    with pytest.raises(ValueError, match=r"^LearningSettings.finger_delta = -0.01: must be a positive number"):
        learn_grasp("x", hand, W, q, f, finger_delta=-0.01)
    far = W.copy()
    far[:3, 3] += [1.0, 0, 0]
    with pytest.raises(ValueError, match=r"^learn_grasp\('x'\): no hand link has 50 features"):
        learn_grasp("x", hand, far, q, f)


# ----------------------------------------------------------------------------- Alg. 1, Alg. 2
def test_query_density_places_links_where_the_demo_had_them(hand, demo):
    g, f, W, q = demo["grasp"], demo["features"], demo["wrist"], demo["q"]
    rng = np.random.default_rng(1)
    S = dict(zip(hand.links, hand.fk(W, q)[0]))
    for link, cm in g.contacts.items():
        qd = query_density(cm, f, 1000, rng)
        assert len(qd) == 1000 and qd.link == link
        # on the same cloud the demonstrated link pose lies in the density's support (the cylinder
        # spreads it around the axis), and moving the link 8 kernel stds off the surface loses it
        here = qd.log_pdf(S[link][None])[0]
        assert here > np.percentile(qd.log_pdf(qd.sample(500, rng)), 10)
        off = S[link].copy()
        off[:2, 3] += 8 * qd.kde.sigma_p * off[:2, 3] / np.linalg.norm(off[:2, 3])
        assert here > qd.log_pdf(off[None])[0] + 5.0


def _canonical_errors(Wc, W):
    """Errors of wrist Wc against W modulo the cylinder's symmetries (rotation about and
    translation along its axis z, and the half turn about a horizontal line through its centre):
    (radial m, dz m, angle deg)."""
    best = None
    for flip in (np.eye(3), np.diag([1.0, -1.0, -1.0])):  # half turn about the world x axis
        R0, p0 = flip @ Wc[:3, :3], flip @ Wc[:3, 3]
        phi = np.arctan2(p0[1], p0[0]) - np.arctan2(W[1, 3], W[0, 3])
        c, s = np.cos(-phi), np.sin(-phi)
        Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
        R, p = Rz @ R0, Rz @ p0
        ang = np.degrees(np.arccos(np.clip((np.trace(W[:3, :3].T @ R) - 1) / 2, -1, 1)))
        err = (abs(np.hypot(*p[:2]) - np.hypot(*W[:2, 3])), abs(p[2] - W[2, 3]), ang)
        if best is None or err[2] < best[2]:
            best = err
    return best


def test_generate_recovers_the_demonstration_on_the_training_cloud(hand, demo):
    g, f, W, q = demo["grasp"], demo["features"], demo["wrist"], demo["q"]
    st = GenerationSettings(n_kernels=1000, n_initial=2000, n_steps=100, selection_steps=(1, 10))
    stats_ = {}
    cands = generate([g], f, hand, st, np.random.default_rng(1), stats=stats_)
    assert len(cands) == 20 and stats_["n_query_densities"] == g.n_q
    ll = [c.log_likelihood for c in cands]
    assert ll == sorted(ll, reverse=True)
    best = cands[0]
    radial, dz, ang = _canonical_errors(best.wrist, W)
    # the demonstrated wrist pose, within two kernel stds (sigma_p 5 mm; kappa 200 ~ 8 deg), anywhere
    # along the axis where the hand fits
    assert radial < 0.01 and ang < 16.0 and dz < HEIGHT / 2
    assert np.abs(best.q - q).max() < 0.1  # rad: the demonstrated configuration
    assert np.allclose(best.pregrasp_wrist, best.wrist @ g.pregrasp_rel)
    # and it scores at least as well as the demonstration itself under the same densities
    demo_score = score_grasps(g, [query_density(cm, f, 1000, np.random.default_rng(2)) for cm in g.contacts.values()],
                              hand, W, q, cloud=f.p)["normalised"][0]
    assert best.log_likelihood > demo_score - 10.0
    assert best.log_likelihood == pytest.approx(best.log_W + best.log_C + best.log_Q, abs=1e-9)


def test_same_seed_same_candidates(hand, demo):
    g, f = demo["grasp"], demo["features"]
    st = GenerationSettings(n_kernels=300, n_initial=300, n_steps=20, selection_steps=(1,))
    a = generate([g], f, hand, st, np.random.default_rng(9))
    b = generate([g], f, hand, st, np.random.default_rng(9))
    c = generate([g], f, hand, st, np.random.default_rng(10))
    assert len(a) == len(b) == 30
    assert all(np.array_equal(x.wrist, y.wrist) and np.array_equal(x.q, y.q) and x.log_likelihood == y.log_likelihood
               for x, y in zip(a, b))
    assert not np.array_equal(a[0].wrist, c[0].wrist)


def test_generate_bad_inputs(hand, demo):
    g, f = demo["grasp"], demo["features"]
    st = GenerationSettings(n_kernels=50, n_initial=20, n_steps=1, selection_steps=())
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match=r"^grasp_types: unknown grasp type\(s\) \['pinch'\] \(known: \['wrap'\]\)"):
        generate([g], f, hand, st, rng, grasp_types=["pinch"])
    with pytest.raises(ValueError, match=r"^grasp_models: need a non-empty list"):
        generate([], f, hand, st, rng)
    with pytest.raises(ValueError, match=r"^cloud: must be a finite \(n, 3\) array"):
        generate([g], f, hand, st, rng, cloud=np.full((10, 3), np.nan))
    with pytest.raises(ValueError, match=r"^object_features: has no features"):
        generate([g], f.subset(np.arange(0)), hand, st, rng)
    with pytest.raises(ValueError, match=r"^settings: must be GenerationSettings"):
        generate([g], f, hand, {"n_steps": 3}, rng)
    with pytest.raises(ValueError, match=r"GenerationSettings.selected_fraction = 0.0"):
        GenerationSettings(selected_fraction=0.0)


def test_table1_settings():
    one, seven = GenerationSettings.table1_1view(), GenerationSettings.table1_7views()
    assert (one.n_kernels, one.n_initial, one.n_steps, one.selection_steps, one.selected_fraction) == \
        (5000, 50000, 500, (1, 50), 0.1)
    assert one.n_initial * one.selected_fraction ** len(one.selection_steps) == pytest.approx(500)  # Table 1: final 500
    assert (seven.n_kernels, seven.n_initial, seven.n_steps, seven.selection_steps, seven.selected_fraction) == \
        (2000, 2500, 500, (), 1.0)
    assert one.temperature(1) == 1.0 and one.temperature(500) == pytest.approx(0.1)
    assert one.temperature(250) == pytest.approx(1.0 - 0.9 * 249 / 499)


def test_collision_expert_and_exact_selection(hand, demo):
    g, f, W, q = demo["grasp"], demo["features"], demo["wrist"], demo["q"]
    rng = np.random.default_rng(3)
    cloud = _Cloud(f.p, table_z=-HEIGHT / 2, n_max=100_000, rng=rng)
    # m towards the axis (-x of the world); the palm is 2 cm off and 3 cm thick (depth saturates at 1.5 cm)
    pushes = np.array([0.0, 0.025, 0.03, 0.033])
    Ws = np.repeat(W[None], len(pushes), 0)
    Ws[:, 0, 3] -= pushes
    depth, table, _ = collision_depth(hand, Ws, np.repeat(q[None], len(pushes), 0), cloud)
    assert depth[0] < 0.003 and np.all(table == 0)
    assert np.allclose(depth[1:], pushes[1:] - 0.02, atol=0.002)  # the palm face enters the cloud
    low = W.copy()
    low[2, 3] = -HEIGHT / 2 + 0.02  # the lowest finger now dips below the table plane
    assert collision_depth(hand, low, q, cloud)[1][0] > 0.0
    # the bounded selection keeps exactly the top p% a full ranking would keep
    st = GenerationSettings(n_kernels=200, collision_points=100_000)
    qds = [query_density(cm, f, 200, rng, st) for cm in g.contacts.values()]
    s = _TypeState(g, qds, hand)
    n = 600
    Wn = np.repeat(W[None], n, 0)
    Wn[:, :3, 3] += rng.normal(scale=0.01, size=(n, 3))
    s.set(Wn[:, :3, 3].copy(), matrix_to_quat(Wn[:, :3, :3]), np.repeat(q[None], n, 0))
    d, t, _ = collision_depth(hand, s.wrist, s.hc, cloud)
    full = -st.collision_weight * np.expm1(st.collision_exp * np.maximum(d, t)) + s.objective
    expect = np.sort(np.argsort(-full, kind="stable")[:60])
    wp = s.wp.copy()
    _select([s], 60, g.n_q, hand, cloud, st)
    assert np.array_equal(s.wp, wp[expect])


def test_types_ranked_together_by_eq26(hand, demo):
    f, W = demo["features"], demo["wrist"]
    q2 = close_fingers(hand, W, np.zeros(hand.D), demo["points"], fingers=["thumb", "index"])
    pinch = learn_grasp("pinch", hand, W, q2, f)
    wrap = demo["grasp"]
    assert pinch.n_q < wrap.n_q
    st = GenerationSettings(n_kernels=300, n_initial=600, n_steps=10, selection_steps=(1,), selected_fraction=0.5)
    stats_ = {}
    cands = generate([wrap, pinch], f, hand, st, np.random.default_rng(4), stats=stats_)
    assert len(cands) == 300 and stats_["n_query_densities"] == wrap.n_q + pinch.n_q
    assert {c.grasp_type for c in cands} <= {"wrap", "pinch"}
    for c in cands:  # Eq. (26): the query-density product raised to N_Q^max / N_Q^g
        assert c.n_q_max == wrap.n_q and c.n_q == (wrap if c.grasp_type == "wrap" else pinch).n_q
        assert c.log_likelihood == pytest.approx(c.log_W + c.log_C + c.n_q_max / c.n_q * c.log_Q, abs=1e-9)
    only = generate([wrap, pinch], f, hand, st, np.random.default_rng(4), grasp_types=["pinch"])
    assert {c.grasp_type for c in only} == {"pinch"} and all(c.n_q_max == pinch.n_q for c in only)
