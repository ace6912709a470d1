"""Grasp inference for a new object (annex A.3, Sec. 4): query densities (Sec. 4.1, Eqs 17-21,
Algorithm 1) and grasp optimisation and selection (Sec. 4.2, Eqs 22-26, Algorithm 2).

- :func:`query_density`: ``Q_i(s) = iiint T(s|u,v) O(v,r) M_i(u|r) M_i(r) dv du dr`` (Eq. 20b)
  as K_Q weighted kernels (Eq. 21) from Algorithm 1: ``(v, r) ~ O``, ``u ~ M_i(u | r)``,
  weight ``M_i(r)``, ``s = v o u``.
- :func:`generate`: Algorithm 2. Initial candidates per grasp type (a link i of the type at
  random, ``s_i ~ Q_i``, ``h_c ~ C``, the wrist ``h_w = s_i o k_i^for(I, h_c)^-1``); K steps of
  simulated annealing on all candidates at once, temperature falling linearly from T_1 to T_K,
  objective ``log C(h_c) + sum_i log Q_i(k_i^for(h_w, h_c))`` (Eq. 23); selection steps that rank
  by Eq. (26) (collision expert W included, Eqs 24-25) and keep the top p%; the final ranking
  by Eq. (26), pruning table collisions and (caller-given) unreachable poses.

Everything runs in log space: ``log ||L|| = log W + log C + (N_Q^max / N_Q^g) sum_i log Q_i``.
The parameters the annex leaves open are the fields of :class:`GenerationSettings`, each with
its source.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from pacman_lab.core.interface import ChapterParams, param

from .features import SurfaceFeatures
from .kernels import ProductKDE, matrix_to_quat, qconj, qexp, qmul, qrot, quat_to_matrix, sample_theta
from .models import ContactModel, GraspModel, HandKinematics

__all__ = ["GenerationSettings", "QueryDensity", "query_density", "Candidate", "generate",
           "score_grasps", "collision_depth"]


def _steps_ok(v) -> bool:
    try:
        return all(int(k) == k and k >= 1 for k in v)
    except TypeError:
        return False


@dataclass(frozen=True)
class GenerationSettings(ChapterParams):
    """Algorithm 2's parameters: Table 1's fields, and the ones the annex does not give.

    Sources: "Table 1"; "2015 cfg" = pacman-project/pacman-demo ``DR51/resources/Bham/Grasp.xml``
    (commit 79787de, the Birmingham configuration of early 2015); "Golem" = RobotsLab/Golem
    (``packages/Core/Contact/src/OptimisationSA.cpp``, ``Collision.cpp`` and
    ``packages/Plugin/Data/ContactQuery/resources/GolemDataContactQuery.xml``, 2018-2020, later
    than the paper); "ours" with the reason.
    """

    # ---- Table 1
    n_kernels: int = param(5000, lo=1, doc="K_Q, kernels per query density (Table 1 'Kernels', our reading)")
    n_initial: int = param(50000, lo=1, doc="initial candidates over all grasp types, split evenly (Table 1; 'total' is our reading)")
    n_steps: int = param(500, lo=0, doc="K, simulated-annealing steps (Table 1)")
    selection_steps: tuple = param((1, 50), check=_steps_ok, text="a tuple of integers >= 1",
                                   doc="K_selection, steps at which the top p% are kept (Table 1)")
    selected_fraction: float = param(0.1, lo=0.0, hi=1.0, lo_open=True, doc="p, share kept at a selection step (Table 1)")
    T1: float = param(1.0, lo=0.0, lo_open=True, doc="initial SA temperature (Table 1)")
    TK: float = param(0.1, lo=0.0, lo_open=True, doc="final SA temperature (Table 1)")
    # ---- object model O (Eq. 9) and query densities (Eq. 21): not given
    object_sigma_p: float = param(0.002, lo=0.0, lo_open=True, unit="m",
                                  doc="sigma_v position part of O (ours: about the 1.5 mm down-sampling leaf of RobotsLab/Golem's image plugin, well below the 5 mm contact bandwidth)")
    object_kappa: float = param(1000.0, lo=0.0, lo_open=True,
                                doc="sigma_v orientation part of O (ours: ~3.6 deg, a small blur against the contact kernels' ~8 deg)")
    object_sigma_r: float = param(2.0, lo=0.0, lo_open=True, unit="1/m",
                                  doc="sigma_r of O (ours: a small blur against the contact models' sigma_r = 10 1/m)")
    query_bandwidth_scale: float = param(1.0, lo=0.0, lo_open=True,
                                         doc="sigma_p_i, sigma_q_i of Eq. 21 = the contact model's, times this (ours)")
    truncation: float = param(4.0, lo=1.0, doc="kernel-sum truncation radius in kernel stds (ours; Sec. 4.2's k-NN speed-up)")
    k_nn: int = param(16, lo=1, doc="at most this many nearest kernels per evaluation (ours; on the benchmark's query densities the log error is 0.004 median, 0.3 at the 95th percentile, the broad palm densities losing most)")
    # cKDTree's eps > 0 prunes the bounded search at radius / (1 + eps): it then misses a lone kernel
    # between those radii and drops the density to its far-field value, so exact search it is
    kd_eps: float = param(0.0, lo=0.0, doc="approximate neighbour search (cKDTree eps; 0 = exact, ours)")
    # ---- simulated annealing proposal and acceptance: not given
    sa_energy: float = param(0.1, lo=0.0, lo_open=True,
                             doc="accept a worse step with prob exp(dlogL / (sa_energy T)) (2015 cfg sa_energy 0.1; Golem 0.05)")
    sa_lin: float = param(0.005, lo=0.0, unit="m", doc="wrist translation step std at T = 1, scaled by T (ours; = the contact sigma_p, Golem scales by T)")
    sa_ang: float = param(0.05, lo=0.0, unit="rad", doc="wrist rotation step std at T = 1, scaled by T (ours: ~the contact kernels' 8 deg / 3)")
    sa_gamma: float = param(0.1, lo=0.0, doc="step std of gamma (Eq. 14) at T = 1, scaled by T (ours)")
    sa_joint: float = param(0.015708, lo=0.0, unit="rad", doc="per-joint step std at T = 1, scaled by T (ours: = sigma_hc)")
    # ---- collision expert W (Eqs 24-25): functional form and constants not given
    collision_form: str = param("max", choices=("max", "sum"),
                                doc="'max': the greatest penetration (the annex's words); 'sum': over penetrating points (Golem Collision.cpp)")
    collision_weight: float = param(10.0, lo=0.0, doc="w_W in log W = -w_W (exp(c_W depth) - 1) (ours: 1 cm costs ~17 nats, ~one link's log Q)")
    collision_exp: float = param(100.0, lo=0.0, unit="1/m", doc="c_W (Golem Collision.cpp exponent 100)")
    collision_points: int = param(3000, lo=1, doc="cloud points used by W (ours; 2015 cfg uses 5000)")
    table_clearance: float = param(0.0, lo=0.0, unit="m", doc="final candidates penetrating the table deeper than this are pruned (Sec. 5.2)")

    @classmethod
    def table1_1view(cls, **kw) -> "GenerationSettings":
        """Table 1, 1 view: 5,000 kernels, 50,000 candidates, 500 steps, selection at 1 and 50, 10%."""
        return cls(**kw)

    @classmethod
    def table1_7views(cls, **kw) -> "GenerationSettings":
        """Table 1, 7 views: 2,000 kernels, 2,500 candidates, 500 steps, no selection (100%)."""
        base = dict(n_kernels=2000, n_initial=2500, n_steps=500, selection_steps=(), selected_fraction=1.0)
        base.update(kw)
        return cls(**base)

    @classmethod
    def fast(cls) -> "GenerationSettings":
        return cls(n_kernels=1000, n_initial=2000, n_steps=60, selection_steps=(1, 10))

    def temperature(self, k: int) -> float:
        """T_k, linear from T_1 (k = 1) to T_K (k = K) (Sec. 4.2; Golem OptimisationSA.cpp)."""
        if self.n_steps <= 1:
            return self.TK
        return self.T1 + (self.TK - self.T1) * (k - 1) / (self.n_steps - 1)


# ----------------------------------------------------------------------------- Sec. 4.1
@dataclass
class QueryDensity:
    """``Q_i(s)`` of Eq. (21) for link ``link``: kernels at the sampled link poses (position,
    quaternion) with weights ``w_ij`` (normalised)."""

    link: str
    kde: ProductKDE
    seconds: float = 0.0

    def __len__(self) -> int:
        return len(self.kde)

    def log_pdf(self, S) -> np.ndarray:
        """``log Q_i`` at link poses ``S`` (M, 4, 4)."""
        S = np.asarray(S, float).reshape(-1, 4, 4)
        return self.kde.log_pdf(p=S[:, :3, 3], q=matrix_to_quat(S[:, :3, :3]))

    def log_pdf_pq(self, p, q) -> np.ndarray:
        """``log Q_i`` at link positions (M, 3) and quaternions (M, 4)."""
        return self.kde.log_pdf(p=p, q=q)

    def sample(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` link poses (n, 4, 4) drawn from Q_i."""
        p, q, _ = self.kde.sample(n, rng)
        T = np.zeros((int(n), 4, 4))
        T[:, :3, :3] = quat_to_matrix(q)
        T[:, :3, 3] = p
        T[:, 3, 3] = 1.0
        return T


def _check_features(f, name: str) -> SurfaceFeatures:
    if not isinstance(f, SurfaceFeatures):
        raise ValueError(f"{name}: must be SurfaceFeatures (features.surface_features), got {type(f).__name__}")
    if len(f) == 0:
        raise ValueError(f"{name}: has no features")
    return f


def query_density(contact_model: ContactModel, object_features: SurfaceFeatures, n_kernels: int,
                  rng: np.random.Generator, settings: GenerationSettings | None = None) -> QueryDensity:
    """Algorithm 1 (Sec. 4.1) with K_Q = ``n_kernels``: for j = 1..K_Q, ``(v_j, r_j) ~ O`` (a
    feature of the new object with O's kernel noise, Eq. 9), ``u_ij ~ M_i(u | r_j)`` (Eq. 7),
    ``w_ij = M_i(r_j)`` (Eq. 6), ``s_ij = v_j o u_ij``; returns the density of Eq. (21)."""
    t0 = time.perf_counter()
    of = _check_features(object_features, "object_features")
    if int(n_kernels) != n_kernels or n_kernels < 1:
        raise ValueError(f"n_kernels = {n_kernels!r}: must be an integer >= 1")
    st = settings or GenerationSettings()
    n = int(n_kernels)
    j = rng.integers(len(of), size=n)  # O's weights are equal, 1/K_O (Eq. 9)
    pv = of.p[j] + rng.normal(scale=st.object_sigma_p, size=(n, 3))
    qv = sample_theta(of.q[j], st.object_kappa, None, rng)
    rv = of.r[j] + rng.normal(scale=st.object_sigma_r, size=(n, 2))
    pu, qu = contact_model.sample_conditional(rv, None, rng)
    logw = contact_model.log_marginal_r(rv)
    w = np.exp(logw - logw.max())
    ps, qs = pv + qrot(qv, pu), qmul(qv, qu)  # s = v o u
    m = contact_model.kde
    kde = ProductKDE(p=ps, q=qs, r=None, w=w, sigma_p=m.sigma_p * st.query_bandwidth_scale,
                     kappa=m.kappa / st.query_bandwidth_scale ** 2, truncation=st.truncation, k_nn=st.k_nn,
                     eps=st.kd_eps)
    return QueryDensity(link=contact_model.link, kde=kde, seconds=time.perf_counter() - t0)


# ----------------------------------------------------------------------------- Sec. 4.2
@dataclass
class Candidate:
    """A generated grasp: type, wrist pose ``h_w`` (4x4 world), configuration ``h_c`` (D,), the
    pre-grasp wrist pose (the training grasp's, carried over, Sec. 4.2), and the terms of the
    normalised likelihood (Eq. 26): ``log_likelihood = log_W + log_C + (n_q_max / n_q) log_Q``,
    ``log_Q = sum_i log Q_i`` (per link in ``log_Q_links``)."""

    grasp_type: str
    wrist: np.ndarray
    q: np.ndarray
    pregrasp_wrist: np.ndarray
    log_likelihood: float
    log_W: float
    log_C: float
    log_Q: float
    log_Q_links: dict
    n_q: int
    n_q_max: int
    penetration: float = 0.0
    table_penetration: float = 0.0

    def to_dict(self) -> dict:
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.__dict__.items()}


class _Cloud:
    """The cloud and table the collision expert W checks (Sec. 4.2)."""

    def __init__(self, points: np.ndarray, table_z: float | None, n_max: int, rng: np.random.Generator):
        from scipy.spatial import cKDTree

        P = np.asarray(points, float)
        if len(P) > n_max:
            P = P[np.sort(rng.choice(len(P), size=n_max, replace=False))]
        self.P = P
        self.tree = cKDTree(P) if len(P) else None
        self.table_z = table_z


def collision_depth(hand: HandKinematics, wrist, q, cloud: _Cloud, form: str = "max", c: float = 100.0):
    """Per candidate: (cloud penetration, table penetration, sum of exp(c d) - 1 over points).

    Penetration of a cloud point = minus its signed distance to a link's surface (URDF shapes);
    the table penetration is how far the lowest point of any link is below ``table_z``."""
    from scipy.spatial import cKDTree

    W = np.asarray(wrist, float).reshape(-1, 4, 4)
    S = hand.fk(W, q)
    n = len(W)
    depth = np.zeros(n)
    table = np.zeros(n)
    total = np.zeros(n)
    for li, link in enumerate(hand.links):
        T = S[:, li]
        for s in hand.shapes[link]:
            if cloud.table_z is not None:
                table = np.maximum(table, cloud.table_z - s.lowest_z(T))
            if cloud.tree is None:
                continue
            cen, rad = s.bounding_radius()
            cw = np.einsum("nij,j->ni", T[:, :3, :3], cen) + T[:, :3, 3]
            pairs = cKDTree(cw).sparse_distance_matrix(cloud.tree, rad, output_type="ndarray")
            if len(pairs) == 0:
                continue
            i, j = pairs["i"], pairs["j"]
            x = np.einsum("nji,nj->ni", T[i, :3, :3], cloud.P[j] - T[i, :3, 3])
            pen = np.maximum(-s.signed_distance(x)[0], 0.0)
            np.maximum.at(depth, i, pen)
            if form == "sum":
                np.add.at(total, i, np.expm1(c * pen))
    return depth, np.maximum(table, 0.0), total


def _to_matrix(p, q) -> np.ndarray:
    T = np.zeros(p.shape[:-1] + (4, 4))
    T[..., :3, :3] = quat_to_matrix(q)
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


class _TypeState:
    """The candidates of one grasp type: wrist positions ``wp`` (n, 3) and quaternions ``wq``
    (n, 4), configurations ``hc`` (n, D), their query densities and scores."""

    def __init__(self, g: GraspModel, qds: list[QueryDensity], hand: HandKinematics):
        self.g, self.qds, self.hand = g, qds, hand
        self.links = [qd.link for qd in qds]
        self.wp = np.zeros((0, 3))
        self.wq = np.zeros((0, 4))
        self.hc = np.zeros((0, hand.D))
        self.logC = np.zeros(0)
        self.logQ = np.zeros((0, len(qds)))
        self.dir = g.config.h_t - g.config.h_g

    def __len__(self) -> int:
        return len(self.wp)

    @property
    def wrist(self) -> np.ndarray:
        return _to_matrix(self.wp, self.wq)

    def score(self, wp, wq, hc):
        P, Q = self.hand.fk_pq(wp, wq, hc, links=self.links)
        logQ = np.column_stack([qd.log_pdf_pq(P[:, i], Q[:, i]) for i, qd in enumerate(self.qds)])
        return self.g.config.log_pdf(hc), logQ

    def set(self, wp, wq, hc):
        self.wp, self.wq, self.hc = wp, wq, hc
        if len(wp):
            self.logC, self.logQ = self.score(wp, wq, hc)
        else:
            self.logC, self.logQ = np.zeros(0), np.zeros((0, len(self.qds)))

    @property
    def objective(self) -> np.ndarray:
        """log of Eq. (23)."""
        return self.logC + self.logQ.sum(axis=1)

    def keep(self, idx):
        self.wp, self.wq, self.hc = self.wp[idx], self.wq[idx], self.hc[idx]
        self.logC, self.logQ = self.logC[idx], self.logQ[idx]

    def sa_step(self, T: float, st: GenerationSettings, rng: np.random.Generator) -> float:
        """One SA step on every candidate: a Gaussian proposal scaled by T (wrist translation and
        rotation in the wrist frame, a step along the configuration line of Eq. 14 plus per-joint
        noise), Metropolis acceptance ``exp(d log L / (sa_energy T))``."""
        n = len(self.wp)
        if n == 0:
            return 0.0
        wq = qmul(self.wq, qexp(rng.normal(scale=st.sa_ang * T, size=(n, 3))))
        wp = self.wp + qrot(self.wq, rng.normal(scale=st.sa_lin * T, size=(n, 3)))
        step = (st.sa_gamma * T) * rng.normal(size=(n, 1)) * self.dir[None] + \
            (st.sa_joint * T) * rng.normal(size=(n, self.hand.D))
        hc = self.hand.project(self.hc + step)
        logC, logQ = self.score(wp, wq, hc)
        d = (logC + logQ.sum(axis=1)) - self.objective
        acc = (d >= 0) | (np.log(rng.random(n)) < d / (st.sa_energy * T))
        self.wp[acc], self.wq[acc], self.hc[acc] = wp[acc], wq[acc], hc[acc]
        self.logC[acc], self.logQ[acc] = logC[acc], logQ[acc]
        return float(acc.mean())


def _normalised(states, n_q_max: int, logW_list) -> list[np.ndarray]:
    """Eq. (26) in log space for every type's candidates."""
    return [lw + s.logC + (n_q_max / len(s.qds)) * s.logQ.sum(axis=1) for s, lw in zip(states, logW_list)]


def _log_w(depth, total, st: GenerationSettings) -> np.ndarray:
    if st.collision_form == "sum":
        return -st.collision_weight * total
    return -st.collision_weight * np.expm1(st.collision_exp * depth)


def _select(states, n_keep: int, n_q_max: int, hand, cloud, st) -> None:
    """Keep the ``n_keep`` best candidates over all types by Eq. (26). W <= 1, so a candidate
    whose W-free score is below the current n_keep-th best full score cannot enter: W is
    evaluated in W-free order, in chunks, until that bound stops it (exact, and cheap)."""
    free = np.concatenate(_normalised(states, n_q_max, [0.0] * len(states)))
    wrists = [s.wrist for s in states]
    owner = np.concatenate([np.full(len(s), k) for k, s in enumerate(states)])
    local = np.concatenate([np.arange(len(s)) for s in states])
    order = np.argsort(-free, kind="stable")
    full = np.full(len(free), -np.inf)
    chunk = max(256, n_keep // 2)
    done = 0
    while done < len(order):
        kth = np.partition(full, len(full) - n_keep)[len(full) - n_keep] if done >= n_keep else -np.inf
        if free[order[done]] < kth:
            break
        sel = order[done:done + chunk]
        for k, s in enumerate(states):
            m = sel[owner[sel] == k]
            if len(m) == 0:
                continue
            depth, table, total = collision_depth(hand, wrists[k][local[m]], s.hc[local[m]], cloud, st.collision_form, st.collision_exp)
            full[m] = free[m] + _log_w(np.maximum(depth, table), total, st)
        done += len(sel)
    best = np.argsort(-full, kind="stable")[:n_keep]
    for k, s in enumerate(states):
        s.keep(np.sort(local[best[owner[best] == k]]))


def score_grasps(grasp_model: GraspModel, query_densities: list[QueryDensity], hand: HandKinematics, wrist, q,
                 n_q_max: int | None = None, cloud=None, table_z: float | None = None,
                 settings: GenerationSettings | None = None, rng: np.random.Generator | None = None) -> dict:
    """The terms of Eqs (23)-(26) for given grasps of one type (e.g. the demonstrated one)."""
    st = settings or GenerationSettings()
    s = _TypeState(grasp_model, query_densities, hand)
    W = np.asarray(wrist, float).reshape(-1, 4, 4)
    s.set(W[:, :3, 3].copy(), matrix_to_quat(W[:, :3, :3]), np.broadcast_to(np.atleast_2d(q), (len(W), hand.D)).copy())
    cl = _Cloud(np.zeros((0, 3)) if cloud is None else cloud, table_z, st.collision_points, rng or np.random.default_rng(0))
    depth, table, total = collision_depth(hand, W, s.hc, cl, st.collision_form, st.collision_exp)
    logW = _log_w(np.maximum(depth, table), total, st)
    nq = len(query_densities)
    return {"log_C": s.logC, "log_Q": s.logQ.sum(axis=1), "log_Q_links": s.logQ, "log_W": logW,
            "objective": s.objective, "normalised": logW + s.logC + ((n_q_max or nq) / nq) * s.logQ.sum(axis=1)}


def generate(grasp_models, object_features: SurfaceFeatures, hand: HandKinematics, settings: GenerationSettings,
             rng: np.random.Generator, cloud=None, table_z: float | None = None, reachable=None,
             stats: dict | None = None, query_densities: dict | None = None,
             grasp_types=None) -> list[Candidate]:
    """Algorithm 2 (Sec. 4.2) over grasp types ``grasp_models`` (list of :class:`GraspModel`)
    on the new object's ``object_features``.

    ``cloud`` (n, 3): the points the collision expert W checks (default the features' points);
    ``table_z``: the table plane's height (W and the final pruning, Sec. 5.2); ``reachable``:
    ``reachable(wrist_T, q) -> bool`` prunes final candidates (the caller's arm IK, Sec. 4.2).
    ``stats``, if a dict, receives timings (``query_density_s``, ``optimisation_s``,
    ``selection_s``) and counts; ``query_densities`` (type name -> list of
    :class:`QueryDensity`) reuses densities built before; ``grasp_types`` (names) restricts
    the search to those types. Returns the final candidates, best first by Eq. (26).
    """
    if isinstance(grasp_models, GraspModel):
        grasp_models = [grasp_models]
    grasp_models = list(grasp_models)
    if not grasp_models or not all(isinstance(g, GraspModel) for g in grasp_models):
        raise ValueError("grasp_models: need a non-empty list of GraspModel (models.learn_grasp)")
    names = [g.name for g in grasp_models]
    if len(set(names)) != len(names):
        raise ValueError(f"grasp_models: grasp type names must be unique, got {names}")
    if grasp_types is not None:
        wanted = [grasp_types] if isinstance(grasp_types, str) else list(grasp_types)
        unknown = [t for t in wanted if t not in names]
        if unknown or not wanted:
            raise ValueError(f"grasp_types: unknown grasp type(s) {unknown or wanted} (known: {names})")
        grasp_models = [g for g in grasp_models if g.name in wanted]
    of = _check_features(object_features, "object_features")
    if not isinstance(settings, GenerationSettings):
        raise ValueError(f"settings: must be GenerationSettings, got {type(settings).__name__}")
    st = settings
    if cloud is None:
        cloud = of.p
    cloud = np.asarray(cloud, float)
    if cloud.ndim != 2 or cloud.shape[1] != 3 or not np.isfinite(cloud).all():
        raise ValueError(f"cloud: must be a finite (n, 3) array, got shape {cloud.shape}")
    if table_z is not None and not np.isfinite(table_z):
        raise ValueError(f"table_z = {table_z!r}: must be finite or None")
    stats = {} if stats is None else stats

    t0 = time.perf_counter()
    states = []
    for g in grasp_models:
        if query_densities is not None and g.name in query_densities:
            qds = list(query_densities[g.name])
        else:
            qds = [query_density(cm, of, st.n_kernels, rng, st) for cm in g.contacts.values()]
        states.append(_TypeState(g, qds, hand))
    stats["query_density_s"] = time.perf_counter() - t0
    stats["n_query_densities"] = sum(len(s.qds) for s in states)
    n_q_max = max(len(s.qds) for s in states)
    col = _Cloud(cloud, table_z, st.collision_points, rng)

    # initial candidates (Algorithm 2, first loop): N per type, the total split evenly
    t1 = time.perf_counter()
    G = len(states)
    per = [st.n_initial // G + (1 if k < st.n_initial % G else 0) for k in range(G)]
    for s, n in zip(states, per):
        li = rng.integers(len(s.qds), size=n)
        wp, wq = np.zeros((n, 3)), np.zeros((n, 4))
        hc = hand.project(s.g.config.sample(n, rng))
        for i, qd in enumerate(s.qds):
            m = np.flatnonzero(li == i)
            if len(m) == 0:
                continue
            ps, qs, _ = qd.kde.sample(len(m), rng)
            pk, qk = hand.fk_pq(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]), hc[m], links=[qd.link])
            wq[m] = qmul(qs, qconj(qk[:, 0]))  # h_w = s_i o k_i(I, h_c)^-1
            wp[m] = ps - qrot(wq[m], pk[:, 0])
        s.set(wp, wq, hc)
    stats["initial_s"] = time.perf_counter() - t1

    t2 = time.perf_counter()
    sel_time = 0.0
    accept = []
    selection = set(int(k) for k in st.selection_steps)
    for k in range(1, st.n_steps + 1):
        if k in selection and st.selected_fraction < 1.0:
            ts = time.perf_counter()
            total = sum(len(s) for s in states)
            _select(states, max(1, int(round(st.selected_fraction * total))), n_q_max, hand, col, st)
            sel_time += time.perf_counter() - ts
        T = st.temperature(k)
        accept.append(float(np.mean([s.sa_step(T, st, rng) for s in states if len(s)])))
    stats["optimisation_s"] = time.perf_counter() - t2
    stats["selection_s"] = sel_time
    stats["acceptance"] = accept

    # final ranking by Eq. (26), table and reachability pruning (Secs 4.2, 5.2)
    t3 = time.perf_counter()
    out: list[Candidate] = []
    for s in states:
        if len(s) == 0:
            continue
        wrist = s.wrist
        depth, table, total = collision_depth(hand, wrist, s.hc, col, st.collision_form, st.collision_exp)
        logW = _log_w(np.maximum(depth, table), total, st)
        norm = logW + s.logC + (n_q_max / len(s.qds)) * s.logQ.sum(axis=1)
        for m in range(len(s)):
            if table_z is not None and table[m] > st.table_clearance:
                continue
            out.append(Candidate(
                grasp_type=s.g.name, wrist=wrist[m], q=s.hc[m].copy(),
                pregrasp_wrist=wrist[m] @ s.g.pregrasp_rel, log_likelihood=float(norm[m]),
                log_W=float(logW[m]), log_C=float(s.logC[m]), log_Q=float(s.logQ[m].sum()),
                log_Q_links={l: float(v) for l, v in zip(s.links, s.logQ[m])}, n_q=len(s.qds), n_q_max=n_q_max,
                penetration=float(depth[m]), table_penetration=float(table[m])))
    out.sort(key=lambda c: -c.log_likelihood)
    n_before = len(out)
    if reachable is not None:
        out = [c for c in out if reachable(c.wrist, c.q)]
    stats["final_s"] = time.perf_counter() - t3
    stats["total_s"] = time.perf_counter() - t0
    stats["n_final_before_pruning"] = int(sum(len(s) for s in states))
    stats["n_pruned_table"] = stats["n_final_before_pruning"] - n_before
    stats["n_pruned_unreachable"] = n_before - len(out)
    return out
