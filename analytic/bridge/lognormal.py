"""The lognormal fragility curve of one comfort class, fitted to binomial counts by maximum
likelihood, with bootstrap intervals (docs/bridge.md, fragility).

The published form of a fragility curve (e.g. Baker 2015, Earthquake Spectra 31, 579) is

    P(exceed | N) = Phi(ln(N / theta) / beta),                                          (L1)

theta the median crowd [walkers] (P = 1/2) and beta the dispersion (the standard deviation of
ln N at the limit).  With ``k_j`` of ``m_j`` random crowds of size ``N_j`` past the limit, the
log-likelihood is

    l(theta, beta) = sum_j k_j ln Phi(z_j) + (m_j - k_j) ln Phi(-z_j),
    z_j = (ln N_j - ln theta) / beta,                                                    (L2)

a probit regression on x = ln N with slope 1/beta and intercept -ln(theta)/beta, whose
maximum is found by ``scipy.optimize.minimize`` (the gradient in closed form).  The crowd at
probability P is N_P = theta exp(beta Phi^-1(P)): N_5% = theta e^{-1.645 beta}, N_50% = theta.

The 95 % intervals are the percentile bootstrap's: each replicate draws, at each size, m_j
crowds with replacement from the m_j run (for one class the count past the limit is then
k*_j ~ Binomial(m_j, k_j / m_j), which is how it is drawn), and is refitted by Fisher
scoring on all replicates at once (numpy, 2 x 2 solves: 200 replicates in milliseconds).

A class whose counts cannot identify (L1) is "not fitted", with the reason: no crowd past the
limit, every crowd past it, or fewer than :data:`INFORMATIVE` sizes with some but not all
crowds past it (a step between two sizes leaves beta at zero: the maximum is not attained).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy import optimize, special, stats

from analytic._validate import ParameterError, check_int

__all__ = [
    "BETA_BOUNDS",
    "EpistemicBand",
    "INFORMATIVE",
    "REPLICATES",
    "LognormalFit",
    "fit_lognormal",
    "lognormal_fit",
    "lognormal_probability",
]

#: Bootstrap replicates: the 2.5 and 97.5 % points of 200 are each the mean of order
#: statistics 5 and 6 (195 and 196), whose own spread is some 10 % of the interval's width.
REPLICATES = 200
#: Sizes with some but not all crowds past the limit that a fit needs: two points of (L1)
#: strictly between 0 and 1 fix its two parameters; with one (or none) the likelihood is
#: maximal at beta -> 0 whenever the zeros all lie below the ones.
INFORMATIVE = 2
#: The dispersion a fit may take: below 0.005 a curve is a step at any grid of crowd sizes
#: (1 % in N between P = 0.16 and 0.84, less than one walker below 100), above 5 it spans a
#: factor e^10 in N, no transition at all; a fit that reaches either bound is not fitted.
BETA_BOUNDS = (0.005, 5.0)
_Z05 = float(stats.norm.ppf(0.05))


def lognormal_probability(n: Any, theta: Any, beta: Any) -> np.ndarray:
    """Eq. (L1): P(exceed | N) for crowds ``n`` [walkers], median ``theta`` [walkers] and
    dispersion ``beta`` (any shapes that broadcast).

    Examples
    --------
    >>> float(lognormal_probability(50.0, 50.0, 0.3))
    0.5
    """
    return special.ndtr(np.log(np.asarray(n, float) / theta) / beta)


@dataclass(frozen=True)
class LognormalFit:
    """One class's fit of eq. (L1): ``theta`` [walkers], ``beta``, the crowds at P = 5 % and
    50 % [walkers], each with its bootstrap 95 % interval (``*_ci95``); ``reason`` non-empty
    (and every number NaN) where the counts cannot identify a fit.  ``at_bound`` is the share
    of replicates whose beta reached :data:`BETA_BOUNDS` (a replicate that drew a step)."""

    theta: float = math.nan
    beta: float = math.nan
    theta_ci95: tuple[float, float] = (math.nan, math.nan)
    beta_ci95: tuple[float, float] = (math.nan, math.nan)
    n_5pct_ci95: tuple[float, float] = (math.nan, math.nan)
    replicates: int = 0
    at_bound: float = 0.0
    reason: str = ""
    boot: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)), repr=False, compare=False)

    @property
    def fitted(self) -> bool:
        return not self.reason

    @property
    def n_5pct(self) -> float:
        return self.theta * math.exp(self.beta * _Z05)

    @property
    def n_50pct(self) -> float:
        return self.theta

    @property
    def n_50pct_ci95(self) -> tuple[float, float]:
        return self.theta_ci95

    def probability(self, n: Any) -> np.ndarray:
        """Eq. (L1) at crowds ``n``."""
        return lognormal_probability(n, self.theta, self.beta)

    def band(self, n: Any) -> tuple[np.ndarray, np.ndarray]:
        """The sampling band of eq. (L1) at crowds ``n`` (shape ``(s,)``): the 2.5 and 97.5 %
        points over the bootstrap replicates' curves (``boot``: theta, beta a row)."""
        p = lognormal_probability(np.asarray(n, float)[None, :], self.boot[:, :1], self.boot[:, 1:])
        lo, hi = np.percentile(p, [2.5, 97.5], axis=0)
        return lo, hi

    def as_dict(self) -> dict[str, Any]:
        """The JSON ``lognormal`` of a class: the numbers, or ``{reason}``."""
        if not self.fitted:
            return {"reason": self.reason}
        return {
            "theta": self.theta,
            "theta_ci95": list(self.theta_ci95),
            "beta": self.beta,
            "beta_ci95": list(self.beta_ci95),
            "n_5pct": self.n_5pct,
            "n_5pct_ci95": list(self.n_5pct_ci95),
            "n_50pct": self.n_50pct,
            "n_50pct_ci95": list(self.n_50pct_ci95),
            "replicates": self.replicates,
            "replicates_at_beta_bound": self.at_bound,
        }


def _why_not(k: np.ndarray, m: np.ndarray) -> str:
    if not np.any(k > 0):
        return "not fitted: no crowd passed the limit at any size"
    if np.all(k == m):
        return "not fitted: every crowd passed the limit at every size"
    inner = int(np.sum((k > 0) & (k < m)))
    if inner < INFORMATIVE:
        return (
            f"not fitted: {inner} size(s) with some but not all crowds past the limit, "
            f"{INFORMATIVE} needed (a step between sizes leaves beta unidentified)"
        )
    return ""


def _negloglik(ab: np.ndarray, x: np.ndarray, k: np.ndarray, m: np.ndarray) -> tuple[float, Any]:
    """Minus eq. (L2) in the probit form z = a + b x, and its gradient in (a, b)."""
    z = ab[0] + ab[1] * x
    lp, lq = special.log_ndtr(z), special.log_ndtr(-z)
    logphi = -0.5 * z * z - 0.5 * math.log(2 * math.pi)
    dz = k * np.exp(logphi - lp) - (m - k) * np.exp(logphi - lq)
    return -float(np.sum(k * lp + (m - k) * lq)), -np.array([dz.sum(), (dz * x).sum()])


def _scoring(x: np.ndarray, k: np.ndarray, m: np.ndarray, ab: np.ndarray) -> np.ndarray:
    """Fisher scoring of eq. (L2) on every row of ``k`` (shape ``(R, s)``) at once from
    ``ab`` (shape ``(R, 2)``), 30 steps, the slope kept within :data:`BETA_BOUNDS`."""
    lo, hi = 1.0 / BETA_BOUNDS[1], 1.0 / BETA_BOUNDS[0]
    X = np.stack([np.ones_like(x), x])  # (2, s)
    for _ in range(30):
        z = np.clip(ab[:, :1] + ab[:, 1:] * x, -30.0, 30.0)
        p = np.clip(special.ndtr(z), 1e-300, 1 - 1e-16)
        phi = np.exp(-0.5 * z * z) / math.sqrt(2 * math.pi)
        v = np.maximum(p * (1 - p), 1e-300)
        score = ((k - m * p) * phi / v) @ X.T  # (R, 2)
        w = m * phi * phi / v  # (R, s)
        info = np.einsum("rs,is,js->rij", w, X, X) + 1e-12 * np.eye(2)
        ab = ab + np.linalg.solve(info, score[..., None])[..., 0]
        ab[:, 1] = np.clip(ab[:, 1], lo, hi)
    return ab


def fit_lognormal(n: Any, k: Any, m: Any) -> tuple[float, float, str]:
    """The maximum of eq. (L2): ``(theta, beta, reason)`` for ``k[j]`` of ``m[j]`` crowds of
    ``n[j]`` walkers past a limit (shapes ``(s,)``); ``reason`` non-empty and the numbers NaN
    where the counts cannot identify a fit (module docstring)."""
    x = np.log(np.asarray(n, float))
    k, m = np.asarray(k, float), np.asarray(m, float)
    if x.shape != k.shape or k.shape != m.shape or np.any(k < 0) or np.any(k > m):
        raise ParameterError("fit_lognormal: n, k and m must be of one shape, 0 <= k <= m")
    why = _why_not(k, m)
    if why:
        return math.nan, math.nan, why
    inner = (k > 0) & (k < m)
    b0 = 1.0 / max(float(np.std(x[inner])), 0.1)
    a0 = -b0 * float(np.average(x[inner], weights=np.minimum(k, m - k)[inner]))
    lo, hi = 1.0 / BETA_BOUNDS[1], 1.0 / BETA_BOUNDS[0]
    res = optimize.minimize(
        _negloglik, [a0, b0], args=(x, k, m), jac=True, method="L-BFGS-B",
        bounds=[(None, None), (lo, hi)],
    )  # fmt: skip
    a, b = (float(v) for v in res.x)
    if not res.success or not (lo * 1.001 < b < hi * 0.999):
        return (
            math.nan,
            math.nan,
            f"not fitted: the likelihood's maximum is not inside the bounds ({res.message})",
        )
    return math.exp(-a / b), 1.0 / b, ""


def lognormal_fit(
    n: Any, k: Any, m: Any, *, replicates: int = REPLICATES, seed: int = 0
) -> LognormalFit:
    """Eq. (L1) fitted to ``k[j]`` of ``m[j]`` crowds of ``n[j]`` walkers past a limit, with
    percentile-bootstrap 95 % intervals over ``replicates`` resamplings drawn from ``seed``
    (module docstring).

    Examples
    --------
    The maximum of the binomial likelihood (46.44, 0.2460 by Nelder-Mead on the same counts,
    independently):

    >>> n = np.array([20, 30, 40, 50, 60, 80])
    >>> f = lognormal_fit(n, [0, 3, 20, 33, 56, 64], [64] * 6)
    >>> round(f.theta), round(f.beta, 2)
    (46, 0.25)
    >>> lognormal_fit(n, [0, 0, 0, 64, 64, 64], [64] * 6).reason[:11]
    'not fitted:'
    """
    replicates = check_int("replicates", replicates, lo=10)
    theta, beta, why = fit_lognormal(n, k, m)
    if why:
        return LognormalFit(reason=why)
    x = np.log(np.asarray(n, float))
    mm = np.asarray(m, int)
    rng = np.random.default_rng([seed, 0x109])
    draws = rng.binomial(mm, np.asarray(k, float) / mm, size=(replicates, mm.size)).astype(float)
    start = np.tile([-math.log(theta) / beta, 1.0 / beta], (replicates, 1))
    ab = _scoring(x, draws, mm.astype(float), start)
    th, be = np.exp(-ab[:, 0] / ab[:, 1]), 1.0 / ab[:, 1]
    n5 = th * np.exp(be * _Z05)
    at_bound = float(np.mean((be <= BETA_BOUNDS[0] * 1.001) | (be >= BETA_BOUNDS[1] * 0.999)))

    def ci(v: np.ndarray) -> tuple[float, float]:
        lo, hi = np.percentile(v, [2.5, 97.5])
        return float(lo), float(hi)

    boot = np.stack([th, be], axis=1)
    return LognormalFit(theta, beta, ci(th), ci(be), ci(n5), replicates, at_bound, "", boot)


@dataclass(frozen=True)
class EpistemicBand:
    """One class's fit over samples of the estimated inputs (the epistemic band): the fit at
    each sample (NaN where not fitted) and the range of theta, beta and the crowds at P = 5 %
    and 50 % over the fitted ones.  The range of ``samples`` draws is not a 95 % interval: of
    8 draws it covers 7/9 of the inputs' spread on average.  ``inputs`` the keys drawn;
    ``crowds`` the crowds a size at each sample (their sampling noise is in the range too)."""

    theta: tuple[float, ...]
    beta: tuple[float, ...]
    inputs: tuple[str, ...]
    crowds: int
    reasons: tuple[str, ...] = ()

    @classmethod
    def of(
        cls, fits: list[tuple[float, float, str]], inputs: tuple[str, ...], crowds: int
    ) -> EpistemicBand:
        """From each sample's :func:`fit_lognormal`."""
        return cls(
            tuple(f[0] for f in fits),
            tuple(f[1] for f in fits),
            inputs,
            crowds,
            tuple(f[2] for f in fits),
        )

    @property
    def samples(self) -> int:
        return len(self.theta)

    @property
    def fitted(self) -> int:
        return int(np.sum(np.isfinite(self.theta)))

    def _range(self, v: np.ndarray) -> tuple[float, float]:
        ok = v[np.isfinite(v)]
        return (float(ok.min()), float(ok.max())) if ok.size >= INFORMATIVE else (math.nan,) * 2

    @property
    def theta_range(self) -> tuple[float, float]:
        return self._range(np.array(self.theta))

    @property
    def beta_range(self) -> tuple[float, float]:
        return self._range(np.array(self.beta))

    @property
    def n_5pct_range(self) -> tuple[float, float]:
        return self._range(np.array(self.theta) * np.exp(np.array(self.beta) * _Z05))

    @property
    def n_50pct_range(self) -> tuple[float, float]:
        return self.theta_range

    def envelope(self, n: Any) -> tuple[np.ndarray, np.ndarray]:
        """The least and greatest of the fitted samples' curves (eq. L1) at crowds ``n``."""
        ok = np.isfinite(self.theta)
        th, be = np.array(self.theta)[ok, None], np.array(self.beta)[ok, None]
        p = lognormal_probability(np.asarray(n, float)[None, :], th, be)
        return p.min(axis=0), p.max(axis=0)

    @property
    def reason(self) -> str:
        """Why there is no band ("" where there is one)."""
        if self.fitted >= INFORMATIVE:
            return ""
        why = sorted({r for r in self.reasons if r})
        return f"not fitted: {self.fitted} of {self.samples} samples fitted" + (
            f" ({why[0]})" if why else ""
        )

    def as_dict(self) -> dict[str, Any]:
        """The JSON ``epistemic`` of a class."""

        def num(v: float) -> float | None:
            return v if math.isfinite(v) else None

        out: dict[str, Any] = {
            "samples": self.samples,
            "fitted": self.fitted,
            "crowds_a_size": self.crowds,
            "inputs": list(self.inputs),
            "theta_samples": [num(v) for v in self.theta],
            "beta_samples": [num(v) for v in self.beta],
        }
        if self.reason:
            return {**out, "reason": self.reason}
        return {
            **out,
            "theta_range": list(self.theta_range),
            "beta_range": list(self.beta_range),
            "n_5pct_range": list(self.n_5pct_range),
            "n_50pct_range": list(self.n_50pct_range),
        }
