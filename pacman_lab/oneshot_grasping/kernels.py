"""Kernel density estimation on SE(3) x R^2 (annex A.3, Sec. 3.1, Eqs 1-7).

A density is a weighted set of particles ``x_j = (p_j, q_j, r_j)`` (Eq. 1) with

    pdf(x) ~ sum_j w_j K(x | x_j, sigma),  sum_j w_j = 1                                    (2)
    K(x | mu, sigma) = N_3(p | mu_p, sigma_p) Theta(q | mu_q, sigma_q) N_2(r | mu_r, sigma_r) (4)
    Theta(q | mu_q, sigma_q) = C_4(sigma_q) [exp(sigma_q mu_q.q) + exp(-sigma_q mu_q.q)] / 2  (5)

Readings the paper leaves open (stated here once):

- ``N_n`` is isotropic with *standard deviation* ``sigma_p`` (m) or ``sigma_r`` (1/m); the
  annex does not say std or variance, and the authors' public code (RobotsLab/Golem, the
  ``std_dev`` entries of its contact-model files) uses standard deviations.
- ``sigma_q`` is a vMF *concentration* ``kappa`` and ``C_4(kappa) = kappa / (4 pi^2 I_1(kappa))``
  is the vMF normaliser on S^3 (the annex does not print it). For a rotation angle ``theta``,
  ``mu.q = cos(theta/2)``, so ``Theta ~ exp(-kappa theta^2 / 8)``: kappa = 200 is ~8 deg (1 std).
- Quaternions are ``(w, x, y, z)`` (the order of :mod:`pacman_lab.geometry.poses`).

Fast evaluation. For unit quaternions ``kappa mu.q = kappa - |sqrt(kappa) q - sqrt(kappa) mu|^2 / 2``,
so each antipodal half of a kernel is a unit-variance Gaussian of the embedded point
``z = (p / sigma_p, sqrt(kappa) q, r / sigma_r)``. A ``scipy.spatial.cKDTree`` over the embedded
centres (each kernel twice, at +mu_q and -mu_q, with half its weight) returns the ``k_nn``
nearest kernels within ``truncation`` standard deviations of a query: the k-nearest-neighbour
speed-up of Sec. 4.2 (Weber et al. 1998). A dropped term is below ``exp(-truncation^2 / 2)`` of
its peak. A query with no kernel within the bound gets the exact term of the kernel nearest to
it in position, so the log density stays finite and keeps decreasing away from the support,
which keeps the products of Eq. (23) comparable (and gives the annealing a slope out there).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.special import ive, logsumexp

__all__ = ["log_c4", "log_theta", "log_normal", "sample_theta", "ProductKDE", "qmul", "qconj",
           "qrot", "qexp", "quat_to_matrix", "matrix_to_quat"]

LOG_2PI = float(np.log(2.0 * np.pi))


# ----------------------------------------------------------------------------- quaternions
def qmul(a, b) -> np.ndarray:
    """Hamilton product ``a b`` of (w, x, y, z) quaternions, broadcast over leading axes."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    w1, x1, y1, z1 = np.moveaxis(a, -1, 0)
    w2, x2, y2, z2 = np.moveaxis(b, -1, 0)
    return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=-1)


def qconj(q) -> np.ndarray:
    return np.asarray(q, float) * np.array([1.0, -1.0, -1.0, -1.0])


def qrot(q, v) -> np.ndarray:
    """Rotate vectors ``v`` (..., 3) by unit quaternions ``q`` (..., 4): ``v + w t + u x t``,
    ``t = 2 u x v`` (explicit components: this runs once per joint and link in every SA step)."""
    q, v = np.asarray(q, float), np.asarray(v, float)
    w, a, b, c = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    tx, ty, tz = 2.0 * (b * z - c * y), 2.0 * (c * x - a * z), 2.0 * (a * y - b * x)
    return np.stack([x + w * tx + (b * tz - c * ty), y + w * ty + (c * tx - a * tz),
                     z + w * tz + (a * ty - b * tx)], axis=-1)


def qexp(rotvec) -> np.ndarray:
    """Unit quaternions of rotation vectors (axis times angle, rad)."""
    v = np.asarray(rotvec, float)
    a = np.linalg.norm(v, axis=-1, keepdims=True)
    k = np.where(a > 1e-12, np.sin(a / 2) / np.where(a > 1e-12, a, 1.0), 0.5)
    return np.concatenate([np.cos(a / 2), k * v], axis=-1)


def quat_to_matrix(q) -> np.ndarray:
    """Rotation matrices (..., 3, 3) of (w, x, y, z) quaternions (normalised first)."""
    from scipy.spatial.transform import Rotation

    q = np.asarray(q, float)
    shape = q.shape[:-1]
    R = Rotation.from_quat(np.roll(q.reshape(-1, 4), -1, axis=1)).as_matrix()
    return R.reshape(shape + (3, 3))


def matrix_to_quat(R) -> np.ndarray:
    """(w, x, y, z) quaternions with w >= 0 of rotation matrices (..., 3, 3).

    Branch-free: each component's magnitude from the diagonal, its sign from the antisymmetric
    part (the method is accurate to ~1e-8 near zero components, plenty for kernel evaluation,
    and several times faster than a per-branch Shepperd on large batches)."""
    R = np.asarray(R, float)
    r00, r11, r22 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    w = 0.5 * np.sqrt(np.maximum(1.0 + r00 + r11 + r22, 0.0))
    x = 0.5 * np.sqrt(np.maximum(1.0 + r00 - r11 - r22, 0.0))
    y = 0.5 * np.sqrt(np.maximum(1.0 - r00 + r11 - r22, 0.0))
    z = 0.5 * np.sqrt(np.maximum(1.0 - r00 - r11 + r22, 0.0))
    x = np.copysign(x, R[..., 2, 1] - R[..., 1, 2])
    y = np.copysign(y, R[..., 0, 2] - R[..., 2, 0])
    z = np.copysign(z, R[..., 1, 0] - R[..., 0, 1])
    q = np.stack([w, x, y, z], axis=-1)
    # where w ~ 0 the signs from the antisymmetric part are unreliable: fall back to Shepperd
    bad = w < 1e-3
    if np.any(bad):
        from scipy.spatial.transform import Rotation

        qb = np.roll(Rotation.from_matrix(R[bad].reshape(-1, 3, 3)).as_quat(), 1, axis=1)
        q[bad] = qb
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def _lse(v: np.ndarray) -> np.ndarray:
    """log-sum-exp over the last axis (-inf rows stay -inf); cheaper than scipy's for small rows."""
    m = v.max(axis=-1)
    fin = np.isfinite(m)
    ms = np.where(fin, m, 0.0)
    with np.errstate(divide="ignore"):
        return np.where(fin, ms + np.log(np.exp(v - ms[..., None]).sum(axis=-1)), -np.inf)


# ----------------------------------------------------------------------------- Eq. (5)
def log_c4(kappa) -> np.ndarray | float:
    """``log C_4(kappa)``, the log vMF normaliser on S^3, ``log kappa - log 4 pi^2 - log I_1(kappa)``,
    computed with the exponentially scaled Bessel function ``ive`` (stable for kappa ~ 1e4).
    ``kappa = 0`` is the uniform density ``1 / (2 pi^2)``."""
    k = np.asarray(kappa, float)
    if np.any(k < 0) or not np.all(np.isfinite(k)):
        raise ValueError(f"kappa = {kappa!r}: the vMF concentration must be finite and >= 0")
    safe = np.where(k > 0, k, 1.0)
    out = np.where(k > 0, np.log(safe) - np.log(4 * np.pi ** 2) - np.log(ive(1, safe)) - safe,
                   -np.log(2 * np.pi ** 2))
    return float(out) if out.ndim == 0 else out


def log_theta(q, mu, kappa) -> np.ndarray:
    """``log Theta(q | mu, kappa)`` of Eq. (5), a pair of antipodal vMF densities on S^3
    (q and -q give the same value), broadcast over leading axes. ``log((e^x + e^-x)/2)`` is
    computed as ``|x| + log1p(e^{-2|x|}) - log 2``."""
    x = np.asarray(kappa, float) * np.sum(np.asarray(q, float) * np.asarray(mu, float), axis=-1)
    a = np.abs(x)
    return log_c4(kappa) + a + np.log1p(np.exp(-2.0 * a)) - np.log(2.0)


def log_normal(x, mu, sigma: float) -> np.ndarray:
    """log of the isotropic Gaussian ``N_n(x | mu, sigma)`` (std ``sigma``, n from the last axis)."""
    d = np.asarray(x, float) - np.asarray(mu, float)
    n = d.shape[-1]
    return -0.5 * np.sum(d * d, axis=-1) / sigma ** 2 - n * (np.log(sigma) + 0.5 * LOG_2PI)


def sample_theta(mu, kappa: float, n: int | None, rng: np.random.Generator) -> np.ndarray:
    """Samples of Theta(q | mu, kappa) (Eq. 5).

    ``mu`` (4,) with ``n`` samples, or (m, 4) with one sample per row (``n`` None or m). Wood's
    (1994) rejection sampler draws the component ``w = mu.q`` of a vMF on S^3 about
    (1, 0, 0, 0); the sample is ``mu * delta`` (quaternion product, an isometry of S^3 taking
    (1, 0, 0, 0) to ``mu``), then a random sign picks one of the two antipodal halves.
    """
    mu = np.asarray(mu, float)
    if mu.ndim == 1:
        if n is None:
            raise ValueError("sample_theta: give n when mu is a single quaternion")
        mu = np.broadcast_to(mu, (int(n), 4))
    elif n is not None and n != len(mu):
        raise ValueError(f"sample_theta: n = {n} but mu has {len(mu)} rows")
    mu = mu / np.linalg.norm(mu, axis=1, keepdims=True)
    m = len(mu)
    kappa = float(kappa)
    if kappa < 0:
        raise ValueError(f"kappa = {kappa}: must be >= 0")
    if kappa == 0:
        z = rng.normal(size=(m, 4))
        return z / np.linalg.norm(z, axis=1, keepdims=True)
    dim = 4
    b = (dim - 1) / (2 * kappa + np.sqrt(4 * kappa ** 2 + (dim - 1) ** 2))  # stable form of Wood's b
    x0 = (1 - b) / (1 + b)
    c = kappa * x0 + (dim - 1) * np.log(1 - x0 ** 2)
    w = np.empty(m)
    todo = np.arange(m)
    while len(todo):
        z = rng.beta((dim - 1) / 2, (dim - 1) / 2, len(todo))
        cand = (1 - (1 + b) * z) / (1 - (1 - b) * z)
        ok = kappa * cand + (dim - 1) * np.log(1 - x0 * cand) - c >= np.log(rng.random(len(todo)))
        w[todo[ok]] = cand[ok]
        todo = todo[~ok]
    v = rng.normal(size=(m, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    delta = np.column_stack([w, np.sqrt(np.clip(1 - w ** 2, 0, None))[:, None] * v])
    sign = np.where(rng.random(m) < 0.5, -1.0, 1.0)[:, None]
    return sign * qmul(mu, delta)


# ----------------------------------------------------------------------------- Eqs (2)-(7)
_COMPS = ("p", "q", "r")


@dataclass
class ProductKDE:
    """Weighted kernels ``x_j = (p_j, q_j, r_j)`` with the product kernel of Eq. (4).

    ``p`` (K, 3) m, ``q`` (K, 4) unit quaternions (w, x, y, z), ``r`` (K, 2) curvatures (1/m);
    any of them may be None (a query density, Eq. 21, has no ``r``). ``w`` (K,) is normalised on
    construction (Eq. 2). ``sigma_p`` (m) and ``sigma_r`` (1/m) are standard deviations, ``kappa``
    the concentration ``sigma_q``. ``truncation`` (kernel standard deviations) and ``k_nn`` bound
    the neighbour search of :meth:`log_pdf` (module docstring); ``eps`` makes it approximate
    (``cKDTree.query``: each neighbour within (1 + eps) of the true k-th distance); ``prefilter``
    first drops rows with no kernel within the truncation in position (a 3-D query).
    """

    p: np.ndarray | None
    q: np.ndarray | None
    r: np.ndarray | None
    w: np.ndarray | None = None
    sigma_p: float = 0.005
    kappa: float = 200.0
    sigma_r: float = 10.0
    truncation: float = 4.0
    k_nn: int = 16
    prefilter: bool = False
    eps: float = 0.0
    _trees: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        sizes = {}
        for name, dim in (("p", 3), ("q", 4), ("r", 2)):
            v = getattr(self, name)
            if v is None:
                continue
            v = np.asarray(v, float)
            if v.ndim != 2 or v.shape[1] != dim:
                raise ValueError(f"ProductKDE.{name}: must be a (K, {dim}) array, got shape {v.shape}")
            if not np.isfinite(v).all():
                raise ValueError(f"ProductKDE.{name}: contains NaN or inf")
            if name == "q":
                v = v / np.linalg.norm(v, axis=1, keepdims=True)
            setattr(self, name, v)
            sizes[name] = len(v)
        if not sizes:
            raise ValueError("ProductKDE: give at least one of p, q, r")
        if len(set(sizes.values())) != 1:
            raise ValueError(f"ProductKDE: components have different kernel counts {sizes}")
        K = next(iter(sizes.values()))
        if K == 0:
            raise ValueError("ProductKDE: no kernels (K = 0)")
        w = np.ones(K) if self.w is None else np.asarray(self.w, float).reshape(-1)
        if len(w) != K or not np.isfinite(w).all() or np.any(w < 0) or w.sum() <= 0:
            raise ValueError(f"ProductKDE.w: need {K} finite non-negative weights, not all zero")
        self.w = w / w.sum()
        for name in ("sigma_p", "kappa", "sigma_r", "truncation"):
            if not float(getattr(self, name)) > 0:
                raise ValueError(f"ProductKDE.{name} = {getattr(self, name)!r}: must be > 0")
        self._logw = np.log(np.maximum(self.w, 1e-300))

    def __len__(self) -> int:
        return len(self.w)

    # ---------------------------------------------------------------- sampling, Eq. (2)
    def sample_kernels(self, idx, rng: np.random.Generator):
        """One draw from each kernel in ``idx``: ``(p, q, r)`` (None where the KDE has none)."""
        idx = np.asarray(idx, int)
        m = len(idx)
        p = None if self.p is None else self.p[idx] + rng.normal(scale=self.sigma_p, size=(m, 3))
        q = None if self.q is None else sample_theta(self.q[idx], self.kappa, None, rng)
        r = None if self.r is None else self.r[idx] + rng.normal(scale=self.sigma_r, size=(m, 2))
        return p, q, r

    def sample(self, n: int, rng: np.random.Generator):
        """``n`` draws of Eq. (2): a kernel j with probability w_j, then its Gaussian/vMF noise."""
        return self.sample_kernels(rng.choice(len(self.w), size=int(n), p=self.w), rng)

    # ---------------------------------------------------------------- Eqs (6)-(7)
    def _r_logits(self, r: np.ndarray) -> np.ndarray:
        """``log w_j + log N_2(r_i | r_j, sigma_r)`` for every (row i, kernel j)."""
        # |r - r_j|^2 = |r|^2 - 2 r.r_j + |r_j|^2: one matrix product instead of an (n, K, 2) array
        if not hasattr(self, "_r2"):
            self._r2 = (self.r ** 2).sum(axis=1)
        d2 = np.maximum((r ** 2).sum(axis=1)[:, None] - 2.0 * r @ self.r.T + self._r2[None], 0.0)
        return (self._logw - 2 * (np.log(self.sigma_r) + 0.5 * LOG_2PI))[None] - (0.5 / self.sigma_r ** 2) * d2

    def log_marginal_r(self, r, chunk: int = 4096, exact: bool = False) -> np.ndarray:
        """``log pdf(r) = log sum_j w_j N_2(r | r_j, sigma_r)`` (Eq. 6) over all kernels; with a
        grid from :meth:`precompute_marginal_r` (and not ``exact``), bilinear interpolation of
        the log density inside the grid, the exact sum outside it."""
        if self.r is None:
            raise ValueError("ProductKDE.log_marginal_r: these kernels have no descriptors r")
        r = np.atleast_2d(np.asarray(r, float))
        out = np.empty(len(r))
        rows = np.arange(len(r))
        grid = self._trees.get("_rgrid")
        if grid is not None and not exact:
            lo, hi, interp = grid
            inside = np.all((r >= lo) & (r <= hi), axis=1)
            out[inside] = interp(r[inside])
            rows = rows[~inside]
        for s in range(0, len(rows), chunk):
            out[rows[s:s + chunk]] = _lse(self._r_logits(r[rows[s:s + chunk]]))
        return out

    def precompute_marginal_r(self, step: float | None = None, margin: float = 6.0, max_points: int = 20000) -> None:
        """Tabulate ``log pdf(r)`` (Eq. 6) on a grid over the kernels' descriptors +- ``margin``
        sigma_r, spacing ``step`` (default sigma_r / 8, coarser if the grid would exceed
        ``max_points``: interpolation error ~ step^2 / 8 sigma_r^2, ~0.2 %, more in the far tails). Done once per contact model at learning time, it makes Algorithm 1's weights
        ``M_i(r)`` a table look-up for every new object."""
        from scipy.interpolate import RegularGridInterpolator

        if self.r is None:
            raise ValueError("ProductKDE.precompute_marginal_r: these kernels have no descriptors r")
        # the bulk of the descriptors (sharp edges give rare outliers of hundreds of 1/m); rows
        # outside the grid get the exact sum
        lo = np.percentile(self.r, 0.5, axis=0) - margin * self.sigma_r
        hi = np.percentile(self.r, 99.5, axis=0) + margin * self.sigma_r
        if step is None:
            step = max(self.sigma_r / 8, float(np.sqrt(np.prod(hi - lo) / max_points)))
        axes = [np.arange(lo[d], hi[d] + step, step) for d in range(2)]
        hi = np.array([axes[0][-1], axes[1][-1]])
        G = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)
        vals = self.log_marginal_r(G, exact=True).reshape(len(axes[0]), len(axes[1]))
        self._trees["_rgrid"] = (lo, hi, RegularGridInterpolator(axes, vals, method="linear"))

    def sample_conditional(self, r, n: int | None, rng: np.random.Generator, chunk: int = 4096,
                           tries: int = 32):
        """Poses ``(p, q)`` from ``pdf(p, q | r)`` (Eq. 7): kernel j with probability proportional to
        ``w_j N_2(r | r_j, sigma_r)``, then its position and orientation noise. ``r`` (2,) with ``n``
        samples, or (m, 2) with one sample per row.

        The kernel is drawn exactly, by rejection: j ~ w_j, accepted with probability
        ``exp(-|r - r_j|^2 / 2 sigma_r^2)`` (the N_2 factor over its maximum), up to ``tries``
        rounds; rows still without a kernel then draw from the full categorical."""
        if self.r is None:
            raise ValueError("ProductKDE.sample_conditional: these kernels have no descriptors r")
        r = np.asarray(r, float)
        if r.ndim == 1:
            if n is None:
                raise ValueError("sample_conditional: give n when r is a single descriptor")
            r = np.broadcast_to(r, (int(n), 2))
        idx = np.full(len(r), -1)
        todo = np.arange(len(r))
        cdf = np.cumsum(self.w)
        for _ in range(tries):
            if not len(todo):
                break
            j = np.minimum(np.searchsorted(cdf, rng.random(len(todo)) * cdf[-1], side="right"), len(self.w) - 1)
            d2 = ((r[todo] - self.r[j]) ** 2).sum(axis=1)
            ok = rng.random(len(todo)) < np.exp(-0.5 * d2 / self.sigma_r ** 2)
            idx[todo[ok]] = j[ok]
            todo = todo[~ok]
        for s in range(0, len(todo), chunk):
            rows = todo[s:s + chunk]
            L = self._r_logits(r[rows])
            P = np.exp(L - L.max(axis=1, keepdims=True))
            cum = np.cumsum(P, axis=1)
            u = rng.random(len(P))[:, None] * cum[:, -1:]
            idx[rows] = np.minimum((cum < u).sum(axis=1), len(self.w) - 1)
        p, q, _ = self.sample_kernels(idx, rng)
        return p, q

    # ---------------------------------------------------------------- Eq. (2) evaluated
    def _embed(self, comps, p, q, r) -> np.ndarray:
        parts = []
        if "p" in comps:
            parts.append(p / self.sigma_p)
        if "q" in comps:
            parts.append(np.sqrt(self.kappa) * q)
        if "r" in comps:
            parts.append(r / self.sigma_r)
        return np.hstack(parts)

    def _log_peak(self, comps) -> float:
        """Log of one antipodal half's kernel value at its centre (normalisers included)."""
        c = 0.0
        if "p" in comps:
            c += -3 * (np.log(self.sigma_p) + 0.5 * LOG_2PI)
        if "q" in comps:
            c += log_c4(self.kappa) + self.kappa - np.log(2.0)
        if "r" in comps:
            c += -2 * (np.log(self.sigma_r) + 0.5 * LOG_2PI)
        return float(c)

    def _tree(self, comps):
        from scipy.spatial import cKDTree

        if comps not in self._trees:
            if "q" in comps:  # both antipodal halves, each with half the weight (Eq. 5)
                z = np.vstack([self._embed(comps, self.p, self.q, self.r),
                               self._embed(comps, self.p, -self.q, self.r)])
                logw = np.tile(self._logw, 2)
            else:
                z = self._embed(comps, self.p, self.q, self.r)
                logw = self._logw
            self._trees[comps] = (cKDTree(z), logw)
        return self._trees[comps]

    def log_pdf(self, p=None, q=None, r=None, exact: bool = False) -> np.ndarray:
        """``log pdf`` of Eq. (2) at each query row over the components given (components not
        given are marginalised out: ``log_pdf(r=r)`` is Eq. 6). Truncated neighbour sums unless
        ``exact`` (every kernel; for tests and small sets)."""
        given = {"p": p, "q": q, "r": r}
        comps = tuple(c for c in _COMPS if given[c] is not None)
        if not comps:
            raise ValueError("ProductKDE.log_pdf: give at least one of p, q, r")
        m = None
        for c in comps:
            if getattr(self, c) is None:
                raise ValueError(f"ProductKDE.log_pdf: these kernels have no component {c}")
            v = np.atleast_2d(np.asarray(given[c], float))
            if m is not None and len(v) != m:
                raise ValueError("ProductKDE.log_pdf: query components have different lengths")
            m = len(v)
            given[c] = v
        if exact:
            return self._log_pdf_exact(comps, given)
        from scipy.spatial import cKDTree

        tree, logw = self._tree(comps)
        z = self._embed(comps, given["p"], given["q"], given["r"])
        out = np.empty(m)
        near = np.ones(m, bool)
        jp = None
        if self.prefilter and "p" in comps and len(comps) > 1:
            # a 3-D nearest-position query first (cheap): a row with no kernel within the
            # truncation radius in position has none in the full space either
            if "_ptree" not in self._trees:
                self._trees["_ptree"] = cKDTree(self.p / self.sigma_p)
            dp, jp = self._trees["_ptree"].query(given["p"] / self.sigma_p, k=1)
            near = dp <= self.truncation
        rows = np.flatnonzero(near)
        if len(rows):
            k = int(min(self.k_nn, tree.n))
            d, j = tree.query(z[rows], k=k, distance_upper_bound=self.truncation, eps=self.eps)
            if k == 1:
                d, j = d[:, None], j[:, None]
            hit = np.isfinite(d)
            vals = np.where(hit, logw[np.where(hit, j, 0)] - 0.5 * np.where(hit, d, 0.0) ** 2, -np.inf)
            out[rows] = _lse(vals)
            near[rows[~hit[:, 0]]] = False
        far = ~near
        if np.any(far):  # far from every kernel: the exact term of the nearest kernel in position
            out[far] = self._far(comps, given, z, far, logw, None if jp is None else jp[far])
        return out + self._log_peak(comps)

    def _far(self, comps, given, z, rows, logw, j=None) -> np.ndarray:
        """Log term (without the peak constant) of the kernel nearest in position (a 3-D tree is
        cheap even far from the support; a 7-D unbounded search is not), else nearest in z."""
        from scipy.spatial import cKDTree

        if "p" in comps:
            if j is None:
                if "_ptree" not in self._trees:
                    self._trees["_ptree"] = cKDTree(self.p / self.sigma_p)
                _, j = self._trees["_ptree"].query(given["p"][rows] / self.sigma_p, k=1)
            zc = self._embed(comps, self.p[j], self.q[j] if self.q is not None else None,
                             self.r[j] if self.r is not None else None)
            zr = z[rows]
            if "q" in comps:  # the nearer antipodal half
                zc2 = self._embed(comps, self.p[j], -self.q[j], self.r[j] if self.r is not None else None)
                d2 = np.minimum(((zr - zc) ** 2).sum(1), ((zr - zc2) ** 2).sum(1))
            else:
                d2 = ((zr - zc) ** 2).sum(1)
            return self._logw[j] - 0.5 * d2
        tree, _ = self._tree(comps)
        d1, j1 = tree.query(z[rows], k=1)
        return logw[j1] - 0.5 * d1 ** 2

    def _log_pdf_exact(self, comps, given, chunk: int = 2048) -> np.ndarray:
        m = len(next(given[c] for c in comps))
        out = np.empty(m)
        for s in range(0, m, chunk):
            L = np.broadcast_to(self._logw[None], (min(chunk, m - s), len(self.w))).copy()
            if "p" in comps:
                L += log_normal(given["p"][s:s + chunk, None, :], self.p[None], self.sigma_p)
            if "q" in comps:
                L += log_theta(given["q"][s:s + chunk, None, :], self.q[None], self.kappa)
            if "r" in comps:
                L += log_normal(given["r"][s:s + chunk, None, :], self.r[None], self.sigma_r)
            out[s:s + chunk] = logsumexp(L, axis=1)
        return out
