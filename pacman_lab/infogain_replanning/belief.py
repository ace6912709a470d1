"""The belief over the object pose: stochastic model fitting and the particle filter (A.4 Sec. 3.2, 4.5).

Initial belief (Sec. 1, 5). The annex fits the model cloud to the observed partial cloud with
"a model fitting procedure similar to the sampling from surflet pairs" (Hillenbrand & Fuchs
2011) and repeats the stochastic fit: the resulting poses are the particles. Ours: random-restart
point-to-point ICP (Kabsch steps, ``scipy.spatial.cKDTree`` correspondences), each restart from
a random yaw about the vertical and a random offset of the centroids, on a random subsample of
the observed points. Each fit is scored on one common set of observed points by the mean
truncated residual ``mean(min(d, inlier))`` (a robust fit score in the spirit of pose voting);
fits scoring worse than ``keep_factor`` times the best are dropped (stuck in a wrong basin), the
rest are the particles, equally weighted.

Belief update (Eq. 3, Sec. 4.5): ``w_z <- w_z p(y | x, b^z)`` with ``p(y | x, b^z) = prod_j
p(y(j) | x(j), b^z)`` (:mod:`.observation` gives the log-likelihoods), then systematic
resampling and a small Gaussian roughening of the copies (ours; the public code adds Gaussian
noise from the belief covariance after its "resampling wheel").

Poses are 4x4 matrices: the object frame (the model cloud's frame) in the world.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

__all__ = ["Belief", "kabsch", "icp", "fit_belief", "pose_errors", "BeliefError"]


class BeliefError(ValueError):
    """A belief that cannot be used (no particles, weights that sum to zero or are not finite)."""


def kabsch(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Rigid 4x4 ``T`` minimising ``sum |T a_i - b_i|^2`` (SVD, reflection-safe)."""
    ca, cb = A.mean(axis=0), B.mean(axis=0)
    H = (A - ca).T @ (B - cb)
    U, _, Vt = np.linalg.svd(H)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = cb - R @ ca
    return T


def icp(model_tree: cKDTree, model_pts: np.ndarray, obs: np.ndarray, T0: np.ndarray, iters: int = 30,
        tol: float = 1e-6, trim: float = 0.9) -> tuple[np.ndarray, float]:
    """Trimmed point-to-point ICP of the observed points onto the model.

    Returns ``T_obj`` (the model frame in the world: ``obs ~ T_obj @ model``) and the RMS
    residual (m) of the kept correspondences. ``trim``: fraction of the closest pairs used per
    step (robust to the parts of the view the model lacks).
    """
    Tinv = np.linalg.inv(T0)  # maps observed points into the model frame
    prev = np.inf
    rms = np.inf
    n_keep = max(3, int(trim * len(obs)))
    for _ in range(iters):
        P = obs @ Tinv[:3, :3].T + Tinv[:3, 3]
        d, idx = model_tree.query(P)
        keep = np.argpartition(d, n_keep - 1)[:n_keep]
        step = kabsch(P[keep], model_pts[idx[keep]])
        Tinv = step @ Tinv
        rms = float(np.sqrt(np.mean(d[keep] ** 2)))
        if abs(prev - rms) < tol:
            break
        prev = rms
    return np.linalg.inv(Tinv), rms


def pose_errors(T_est: np.ndarray, T_true: np.ndarray) -> tuple[float, float]:
    """(linear error m, rotational error rad) of an estimate (Sec. 5: Euclidean distance of the
    positions; the angle of the relative rotation, from quaternions)."""
    lin = float(np.linalg.norm(T_est[:3, 3] - T_true[:3, 3]))
    q1 = Rotation.from_matrix(T_est[:3, :3]).as_quat()
    q2 = Rotation.from_matrix(T_true[:3, :3]).as_quat()
    ang = float(2.0 * np.arccos(np.clip(abs(q1 @ q2), 0.0, 1.0)))
    return lin, ang


@dataclass
class Belief:
    """N weighted pose particles ``b_t = {b_t^z}`` (Sec. 4.5)."""

    poses: np.ndarray  # (N, 4, 4)
    weights: np.ndarray  # (N,), sum 1

    def __post_init__(self):
        self.poses = np.asarray(self.poses, float)
        w = np.asarray(self.weights, float)
        if self.poses.ndim != 3 or self.poses.shape[1:] != (4, 4) or len(self.poses) == 0:
            raise BeliefError(f"Belief: poses must be a non-empty (N, 4, 4) array, got shape {self.poses.shape}")
        if w.shape != (len(self.poses),):
            raise BeliefError(f"Belief: {len(w)} weights for {len(self.poses)} particles")
        s = w.sum()
        if not np.all(np.isfinite(w)) or np.any(w < 0) or not s > 0:
            raise BeliefError(f"Belief: weights must be finite, non-negative and sum to > 0 (sum {s!r})")
        self.weights = w / s

    @property
    def n(self) -> int:
        return len(self.poses)

    def positions(self) -> np.ndarray:
        return self.poses[:, :3, 3]

    def mean(self) -> np.ndarray:
        """Weighted mean pose (positions averaged, rotations by the quaternion mean)."""
        T = np.eye(4)
        T[:3, 3] = self.weights @ self.positions()
        T[:3, :3] = Rotation.from_matrix(self.poses[:, :3, :3]).mean(self.weights).as_matrix()
        return T

    def mode(self, bandwidth: float = 0.005, ang_bandwidth: float = 0.05) -> np.ndarray:
        """p^1 = argmax b (Sec. 3.1): the particle of highest kernel density over the set."""
        P = self.positions()
        d2 = ((P[:, None] - P[None]) ** 2).sum(-1) / bandwidth ** 2
        q = Rotation.from_matrix(self.poses[:, :3, :3]).as_quat()
        ang = 2 * np.arccos(np.clip(np.abs(q @ q.T), 0, 1))
        dens = (np.exp(-0.5 * (d2 + (ang / ang_bandwidth) ** 2)) * self.weights[None]).sum(1)
        return self.poses[int(np.argmax(dens))].copy()

    def covariance(self) -> np.ndarray:
        """Diagonal covariance of the positions (m^2): the matrix A of Eq. (6)."""
        P = self.positions()
        mu = self.weights @ P
        return np.diag(self.weights @ (P - mu) ** 2)

    def hypotheses(self, k: int, rng: np.random.Generator) -> np.ndarray:
        """``p^1 = argmax b`` and ``p^2..p^k ~ b`` (Sec. 3.1): (k, 4, 4)."""
        if k < 2:
            raise ValueError(f"hypotheses: k = {k}: the information term needs k >= 2")
        rest = self.poses[rng.choice(self.n, size=k - 1, p=self.weights)]
        return np.concatenate([self.mode()[None], rest])

    def updated(self, loglik: np.ndarray) -> "Belief":
        """Bayes' rule (Eq. 3) with per-particle log-likelihoods; raises :class:`BeliefError`
        naming the observation if every particle gets zero weight."""
        loglik = np.asarray(loglik, float)
        if loglik.shape != (self.n,):
            raise BeliefError(f"Belief.updated: {loglik.shape} log-likelihoods for {self.n} particles")
        lw = np.log(np.maximum(self.weights, 1e-300)) + loglik
        if not np.any(np.isfinite(lw)):
            raise BeliefError("Belief.updated: the observation has zero likelihood under every particle "
                              "(total weight 0)")
        lw = np.where(np.isfinite(lw), lw, -np.inf)
        w = np.exp(lw - lw.max())
        return Belief(self.poses.copy(), w)

    def effective_size(self) -> float:
        return float(1.0 / np.sum(self.weights ** 2))

    def resampled(self, rng: np.random.Generator, pos_noise: float = 0.002, ang_noise: float = 0.01) -> "Belief":
        """Systematic resampling to N equally weighted particles, copies roughened by Gaussian
        noise (``pos_noise`` m, ``ang_noise`` rad about a random axis)."""
        c = np.cumsum(self.weights)
        c[-1] = 1.0
        u = (rng.random() + np.arange(self.n)) / self.n
        idx = np.searchsorted(c, u)
        P = self.poses[idx].copy()
        dup = np.r_[False, idx[1:] == idx[:-1]]  # keep one exact copy of each survivor
        m = int(dup.sum())
        if m:
            P[dup, :3, 3] += rng.normal(0.0, pos_noise, (m, 3))
            rot = Rotation.from_rotvec(rng.normal(0.0, ang_noise, (m, 3)))
            P[dup, :3, :3] = (rot * Rotation.from_matrix(P[dup, :3, :3])).as_matrix()
        return Belief(P, np.full(self.n, 1.0 / self.n))

    def expanded(self, n: int, rng: np.random.Generator, pos_noise: float = 0.002,
                 ang_noise: float = 0.01) -> "Belief":
        """``n`` equally weighted particles drawn from the weights; every particle but one copy of
        each drawn source is roughened (a kernel density over the fits, sampled)."""
        idx = np.sort(rng.choice(self.n, size=n, p=self.weights))
        P = self.poses[idx].copy()
        dup = np.r_[False, idx[1:] == idx[:-1]]
        m = int(dup.sum())
        if m:
            P[dup, :3, 3] += rng.normal(0.0, pos_noise, (m, 3))
            rot = Rotation.from_rotvec(rng.normal(0.0, ang_noise, (m, 3)))
            P[dup, :3, :3] = (rot * Rotation.from_matrix(P[dup, :3, :3])).as_matrix()
        return Belief(P, np.full(n, 1.0 / n))

    def errors(self, T_true: np.ndarray) -> tuple[float, float]:
        """Linear and rotational error of the estimate p^1 against the ground truth."""
        return pose_errors(self.mode(), T_true)

    def to_dict(self) -> dict:
        return {"poses": self.poses.tolist(), "weights": self.weights.tolist()}


def fit_belief(model_pts: np.ndarray, obs: np.ndarray, n_fits: int, rng: np.random.Generator, *,
               n_coarse: int = 12, yaw_std: float = 0.15, offset_std: float = 0.01, subsample: int = 400,
               iters: int = 60, keep_factor: float = 1.2, min_particles: int = 2,
               eval_points: int = 1500, inlier: float = 0.005,
               model_tree: cKDTree | None = None) -> tuple[Belief, dict]:
    """The initial belief from stochastic ICP fits of the model to the observed cloud.

    Stage 1 (global): ``n_coarse`` fits from yaws evenly spaced about the vertical (random
    phase), the model's centroid on the observed one; the best-scoring one is the coarse pose.
    Stage 2 (the stochastic fits): ``n_fits`` fits from the coarse pose perturbed by a Gaussian
    yaw (``yaw_std`` rad) and offset (``offset_std`` m), each on ``subsample`` random observed
    points. Every fit is scored on one common set of ``eval_points`` observed points by the mean
    truncated residual ``mean(min(d, inlier))``; stage-2 fits scoring worse than
    ``keep_factor`` x the best are dropped, the rest are the particles, equally weighted.
    Returns the belief and a record (scores, how many fits were kept).
    """
    obs = np.asarray(obs, float)
    if obs.ndim != 2 or obs.shape[1] != 3 or len(obs) < 3:
        raise ValueError(f"fit_belief: the observed cloud must be an (n >= 3, 3) array, got shape {obs.shape}")
    if n_fits < min_particles:
        raise ValueError(f"fit_belief: n_fits = {n_fits} < min_particles = {min_particles}")
    model_pts = np.asarray(model_pts, float)
    tree = model_tree or cKDTree(model_pts)
    cm, co = model_pts.mean(axis=0), obs.mean(axis=0)
    # every fit is scored on the same points, so scores compare across fits
    ev = obs[rng.choice(len(obs), size=min(eval_points, len(obs)), replace=False)]

    def fit(T0):
        sub = obs[rng.choice(len(obs), size=min(subsample, len(obs)), replace=False)]
        T, _ = icp(tree, model_pts, sub, T0, iters=iters)
        Ti = np.linalg.inv(T)
        d, _ = tree.query(ev @ Ti[:3, :3].T + Ti[:3, 3])
        return T, float(np.mean(np.minimum(d, inlier)))

    def start(yaw, centre_offset, about):
        T0 = np.eye(4)
        T0[:3, :3] = Rotation.from_euler("z", yaw).as_matrix() @ about[:3, :3]
        T0[:3, 3] = about[:3, 3] + centre_offset
        return T0

    phase = rng.uniform(0, 2 * np.pi / n_coarse)
    base = np.eye(4)
    coarse = []
    for yaw in phase + np.arange(n_coarse) * 2 * np.pi / n_coarse:
        T0 = start(yaw, np.zeros(3), base)
        T0[:3, 3] = co - T0[:3, :3] @ cm
        coarse.append(fit(T0))
    best = min(coarse, key=lambda c: c[1])[0]
    poses, score = [], []
    for _ in range(n_fits):
        # perturb about the coarse pose's model centroid, so a yaw does not swing the position
        c_w = best[:3, :3] @ cm + best[:3, 3]
        R = Rotation.from_euler("z", rng.normal(0.0, yaw_std)).as_matrix()
        T0 = np.eye(4)
        T0[:3, :3] = R @ best[:3, :3]
        T0[:3, 3] = c_w + rng.normal(0.0, offset_std, 3) - T0[:3, :3] @ cm
        T, sc = fit(T0)
        poses.append(T)
        score.append(sc)
    score = np.array(score)
    keep = np.nonzero(score <= keep_factor * score.min() + 1e-12)[0]
    if len(keep) < min_particles:
        keep = np.argsort(score)[:min_particles]
    belief = Belief(np.array(poses)[keep], np.ones(len(keep)))
    return belief, {"score": score.tolist(), "coarse_score": [c[1] for c in coarse], "kept": int(belief.n),
                    "fits": int(n_fits)}
