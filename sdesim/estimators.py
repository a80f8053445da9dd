"""Growth-rate estimators for ``Lambda = lim (1/t) log E[Q(t)]``, ``Q = th^2 + th th' + th'^2``.

Two estimators, both a least-squares slope of a log-moment curve over a late window (default:
the second half of ``[0, t_end]``, where the transient from the initial state has died out):

``plain`` (:func:`plain_estimate`)
    ``log E[Q](t)`` is the log of the average of ``Q_i(t)`` over all paths, formed by
    log-sum-exp. Its 95% interval comes from a **delete-one-batch jackknife** over fixed batches
    of global path indices: the estimate is a smooth nonlinear function (log of a mean, then a
    slope) of per-batch sums, which the jackknife handles at the same cost as the sums
    themselves, with no per-path data kept and no dependence on how paths were chunked (a
    bootstrap over paths would need every path's whole curve in memory). The interval is
    ``estimate +- t_{0.975, B-1} se`` with ``B`` the number of non-empty batches.

    Tail bias: ``E[Q(t)]`` at long times is carried by rare paths whose ``log Q`` runs ahead of
    the crowd. When ``N`` paths no longer sample that tail the plain mean follows the largest
    sampled paths instead, and its slope falls below ``Lambda`` (towards the typical, almost
    sure, exponent). The jackknife does not see what was never sampled.
    :func:`tail_diagnostics` measures it: the effective sample size ``(sum Q_i)^2 / sum Q_i^2``
    at the end of the window, and the largest single path's share of ``sum Q_i``.

    Deterministic residual: all paths start from the same ``(th, th')``, so ``log E[Q](t)``
    carries an oscillation common to every batch (``Q`` is not constant along the oscillator's
    orbit), which no resampling interval sees. The least-squares slope damps it to at most
    ``12 A / (nu W^2)`` (amplitude ``A``, angular frequency ``nu``, window ``W``): ~1e-5 for
    the default window at ``T = 1000``. It matters only where the interval is narrower, i.e. at
    ``gamma = 0``, where paths differ only by ``phi``.

``robust`` (:func:`cloning_estimate`)
    Population dynamics (cloning / Feynman-Kac resampling; W.-C. Xie's moment-Lyapunov
    algorithms are of this family): a population of ``M`` paths is run; after each save
    interval every path is weighted by ``w_i = Q_i(t + s) / Q_i(t)``, the population
    accumulates ``log mean(w)``, and paths are resampled in proportion to ``w`` (systematic
    resampling) and renormalised. ``prod mean(w)`` is an unbiased estimate of
    ``E[Q(t)] / Q(0)`` whose variance grows only linearly in ``t``, so the tail is followed by
    cloning instead of by luck.

    Its *logarithm* is not unbiased: the slope of one population's ``log prod mean(w)`` is
    biased low by ``c / M + O(1/M^2)`` (Jensen's inequality on a variance that falls like
    ``1/M``; the finite-population scaling of Nemoto, Guevara Hidalgo & Lecomte, Phys. Rev. E
    95, 012102 (2017)). Measured here at heavy-tailed points, ``c`` is 0.03-0.1, i.e. 1.5-2 %
    of the rate at ``M = 256``, more than the interval's half-width. The estimator therefore
    runs *groups*, each one population of ``M = r m`` paths and one of ``m`` (``r =``
    :data:`POPULATION_RATIO`), and takes per group the Richardson extrapolation in ``1/M``,
    ``(r Lambda_M - Lambda_m) / (r - 1)``, which removes the ``1/M`` term. The groups are
    independent, so the interval is ``mean +- t_{0.975, K-1} sd / sqrt(K)`` over ``K``
    groups. The variance of one population's slope is close to ``s^2 / M`` (the same per path
    whatever ``M``), so at a fixed number of paths the bias falls as the groups get fewer
    and larger while the variance does not change: :func:`population_layout` uses the fewest
    groups that still give a t interval (8; down to 4 where that keeps the small populations
    at :data:`MIN_SMALL` paths, below which the ``1/M^2`` term survives the extrapolation),
    and puts ``r / (r + 1)`` of the paths into the
    large populations, the split that minimises the extrapolation's variance
    (``(r^2 / f + 1 / (1 - f)) s^2 / ((r - 1)^2 P)`` at ``f = r / (r + 1)``: 2.8 ``s^2 / P``
    for ``r = 4``, against ``s^2 / P`` for the uncorrected, biased mean).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from jax import lax
from scipy import stats

from analytic._blas import single_blas_thread
from analytic._validate import ParameterError
from sdesim.budget import ErrorBudget, window_budget
from sdesim.slopes import (
    WindowFit,
    dominant_frequencies,
    harmonics,
    least_squares_slope,
    window_mask,
    window_slopes,
)

__all__ = [
    "GrowthRateEstimate",
    "TailDiagnostics",
    "window_mask",
    "least_squares_slope",
    "harmonics",
    "dominant_frequencies",
    "plain_estimate",
    "cloning_estimate",
    "tail_diagnostics",
    "lyapunov_estimate",
    "needs_robust",
    "tree_sum",
    "cloning_step",
    "population_layout",
    "PopulationLayout",
    "POPULATION_RATIO",
    "ROBUST_GROUPS",
    "MIN_SMALL",
    "MIN_GROUPS",
    "ESS_MIN",
    "MAX_SHARE",
]

#: Size ratio of the two populations of a cloning group (see the module's docstring).
POPULATION_RATIO = 4
#: Groups of the cloning estimator when ``replicas`` is not given: the fewest for which the t
#: interval is usable (``t_{0.975, 7} = 2.36``); fewer, larger groups have less bias.
ROBUST_GROUPS = 8
#: Smallest population the default layout keeps by giving up groups (down to
#: :data:`MIN_GROUPS`): below 16 paths the ``1/M^2`` term survives the extrapolation
#: (docs/estimators.md, *Coverage*: -4e-4 at m = 8, 0 +- 1e-4 at m = 16, a heavy-tailed point).
MIN_SMALL = 16
#: Fewest groups the default layout gives up to (``t_{0.975, 3} = 3.18``).
MIN_GROUPS = 4

#: ``auto`` switches to the cloning estimator when the effective sample size of the final
#: weights ``exp(log Q_i - max)`` falls below this many paths ...
ESS_MIN = 100.0
#: ... or when one path carries more than this share of ``sum Q_i`` at the window's end.
MAX_SHARE = 0.05


@dataclass(frozen=True)
class GrowthRateEstimate:
    """A growth rate with its 95% interval and the error budget that makes it.

    Attributes
    ----------
    growth_rate : estimate of ``Lambda`` [1/time].
    ci95 : ``(low, high)``, ``growth_rate -+ budget.total``.
    stderr : standard error.
    method : ``'plain'`` (jackknife over batches) or ``'robust'`` (cloning, over replicas).
    groups : number of batches or replicas that enter the interval.
    window : the fitting window ``(t0, t1)``.
    budget : the interval's parts (:class:`sdesim.budget.ErrorBudget`): sampling, the
        window's transient, the step's bias (added by the driver), the fit's resolution.
    population_bias : ``robust`` only: the measured finite-population bias of the large
        populations' mean slope (``Lambda_M`` minus the extrapolated rate), which the
        extrapolation removed; ``None`` otherwise.
    dof : degrees of freedom of the interval's t quantile; ``None``: ``groups - 1``. A run to
        a precision takes its standard error from its first look
        (:func:`sdesim.driver.sequential.precision_estimate`), and with it that look's dof.
    """

    growth_rate: float
    ci95: tuple[float, float]
    stderr: float
    method: str
    groups: int
    window: tuple[float, float]
    budget: ErrorBudget
    population_bias: float | None = None
    dof: int | None = None

    @property
    def half_width(self) -> float:
        return 0.5 * (self.ci95[1] - self.ci95[0])

    @property
    def systematic(self) -> float:
        """The parts of the interval that more paths do not shrink (window, step, fit)."""
        return self.budget.systematic

    @property
    def t_dof(self) -> int:
        """The degrees of freedom of the interval's t quantile (``dof``, else ``groups - 1``)."""
        return max(1, self.groups - 1) if self.dof is None else self.dof

    def with_budget(self, budget: ErrorBudget) -> GrowthRateEstimate:
        """This estimate with ``budget``, its interval the rate -+ the budget's total."""
        rate, half = self.growth_rate, budget.total
        return replace(self, budget=budget, ci95=(float(rate - half), float(rate + half)))


@dataclass(frozen=True)
class TailDiagnostics:
    """How well the paths sample ``E[Q]`` at the end of the window.

    Attributes
    ----------
    ess : effective sample size ``(sum Q_i)^2 / sum Q_i^2`` (between 1 and ``N``).
    max_share : ``max_i Q_i / sum Q_i``.
    paths : ``N``.
    """

    ess: float
    max_share: float
    paths: int


def _lse(x: np.ndarray, axis: int) -> np.ndarray:
    m = np.max(x, axis=axis, keepdims=True)
    m = np.where(np.isfinite(m), m, 0.0)
    with np.errstate(divide="ignore"):
        out = np.log(np.sum(np.exp(x - m), axis=axis, keepdims=True)) + m
    return np.squeeze(out, axis=axis)


def plain_estimate(
    times: np.ndarray,
    batch_log_sum: np.ndarray,
    batch_counts: np.ndarray,
    window: tuple[float, float] | None = None,
    frequencies: tuple[float, ...] = (),
    floquet: bool = True,
    trace: float | None = None,
) -> GrowthRateEstimate:
    """Slope of ``log E[Q](t)`` with a delete-one-batch jackknife interval.

    Parameters
    ----------
    times : shape ``(T,)``, the save grid.
    batch_log_sum : shape ``(B, T)``, ``log sum_{i in batch} Q_i(t)``.
    batch_counts : shape ``(B,)``, paths per batch (empty batches are ignored).
    window : fitting window; default the second half of ``[0, times[-1]]``.
    frequencies : nuisance harmonics for the fit (see :func:`least_squares_slope`).
    floquet : at gamma = 0, try the Floquet form of ``E[Q]`` (:mod:`sdesim.periodic_fit`);
        False for sums of another power of Q, which that form does not describe.
    trace : ``tr A0`` of a system of two state components (eq. 8: ``-eta``), which gives the
        form inside a tongue (:mod:`sdesim.periodic_fit`, (P2)); None: not tried.
    """

    def mean_curve(ls: np.ndarray, n: np.ndarray) -> np.ndarray:
        return _lse(ls, axis=0) - math.log(n.sum())

    return _batch_jackknife(
        times, batch_log_sum, batch_counts, window, mean_curve, "plain", frequencies, 1.0,
        floquet, trace,
    )  # fmt: skip


@single_blas_thread  # the fits are small dense solves: threads cost more than they give
def _batch_jackknife(
    times: np.ndarray,
    data: np.ndarray,
    counts: np.ndarray,
    window: tuple[float, float] | None,
    curve_of: Any,
    method: str,
    frequencies: tuple[float, ...] = (),
    scale: float = 1.0,
    floquet: bool = False,
    trace: float | None = None,
) -> GrowthRateEstimate:
    """A slope with a delete-one-batch jackknife interval, shared by :func:`plain_estimate`
    and :func:`lyapunov_estimate`: ``curve_of(data[batches], counts[batches])`` is the curve
    of a set of batches, its slope over the window times ``scale`` the estimate, the slopes of
    the window's halves its drift (empty batches are ignored); ``floquet``: the curve is
    ``log E[Q]``, so at gamma = 0 its Floquet form may be fitted instead (:func:`window_slopes`)."""
    keep = np.asarray(counts) > 0
    d = np.asarray(data, dtype=float)[keep]
    n = np.asarray(counts, dtype=float)[keep]
    nb = d.shape[0]
    if nb < 2:
        raise ParameterError(f"paths = {int(n.sum())} give {nb} batch: the jackknife needs >= 2")
    mask = window_mask(times, window)
    full = curve_of(d, n)
    if frequencies:
        frequencies = dominant_frequencies(times, full, mask, frequencies)

    others = ~np.eye(nb, dtype=bool)
    # the full curve and the nb leave-one-out curves, fitted together
    curves = np.stack([full] + [curve_of(d[others[g]], n[others[g]]) for g in range(nb)])
    fit = window_slopes(times, curves, mask, frequencies, floquet, trace).scaled(scale)

    def jackknife(v: np.ndarray) -> float:
        return float(np.sqrt((nb - 1) / nb * np.sum((v[1:] - v[1:].mean()) ** 2)))

    t = np.asarray(times, dtype=float)[mask]
    sampled = f"t_0.975,{nb - 1} times the delete-one-batch jackknife over {nb} batches"
    budget = window_budget(fit, lambda v: v[0], jackknife, stats.t.ppf(0.975, nb - 1), t, sampled)
    est = GrowthRateEstimate(
        float(fit.slopes[0]), (0.0, 0.0), jackknife(fit.slopes), method, nb,
        (float(t[0]), float(t[-1])), budget,
    )  # fmt: skip
    return est.with_budget(budget)


@dataclass(frozen=True)
class PopulationLayout:
    """How the cloning estimator spends its paths: ``groups`` groups, each one population of
    ``large`` paths and one of ``small = large / ratio``."""

    groups: int
    small: int
    ratio: int = POPULATION_RATIO

    @property
    def large(self) -> int:
        return self.ratio * self.small

    @property
    def paths(self) -> int:
        """Paths the layout uses (at most the paths asked for)."""
        return self.groups * (self.ratio + 1) * self.small


def population_layout(paths: int, replicas: int | None = None) -> PopulationLayout:
    """The groups of the cloning estimator for ``paths`` paths (see the module docstring).

    ``replicas`` fixes the number of groups; ``None`` takes :data:`ROBUST_GROUPS`, fewer (down
    to :data:`MIN_GROUPS`) when the paths cannot give each small population :data:`MIN_SMALL`
    paths, and fewer still (down to 2) when they cannot give it 2. Each small population needs
    at least 2 paths.
    """
    per = POPULATION_RATIO + 1
    if replicas is None:
        replicas = min(ROBUST_GROUPS, max(MIN_GROUPS, paths // (per * MIN_SMALL)))
        replicas = max(2, min(replicas, paths // (2 * per)))
    small = paths // (replicas * per)
    if replicas < 2 or small < 2:
        raise ParameterError(
            f"paths = {paths} is too few for replicas = {replicas}: the cloning estimator needs "
            f"paths >= {2 * per} * replicas = {2 * per * replicas} (replicas >= 2 groups of a "
            f"population of {POPULATION_RATIO} m paths and one of m >= 2)"
        )
    return PopulationLayout(groups=replicas, small=small)


@single_blas_thread
def cloning_estimate(
    times: np.ndarray,
    replica_log_mean: np.ndarray,
    window: tuple[float, float] | None = None,
    frequencies: tuple[float, ...] = (),
    *,
    small: np.ndarray | None = None,
    ratio: int = POPULATION_RATIO,
) -> GrowthRateEstimate:
    """Growth rate from cloning populations, extrapolated in ``1/M`` when ``small`` is given.

    Parameters
    ----------
    times : shape ``(T,)``.
    replica_log_mean : shape ``(K, T)``, each (large) population's ``log E[Q](t)`` estimate
        (the running sum of its ``log mean(w)``).
    window : fitting window; default the second half of ``[0, times[-1]]``.
    frequencies : nuisance harmonics for the fit (see :func:`least_squares_slope`).
    small : shape ``(K, T)``, the same from the group's population ``ratio`` times smaller;
        then each group's rate is ``(ratio s_large - s_small) / (ratio - 1)``. Without it, the
        rate is the mean slope (biased by ``O(1/M)``).

    Returns
    -------
    GrowthRateEstimate with ``method = 'robust'``, a t interval over the ``K`` groups, and the
    removed bias in ``population_bias``.
    """
    curves = np.asarray(replica_log_mean, dtype=float)
    r = curves.shape[0]
    if r < 2:
        raise ParameterError(f"replicas = {r}: the cloning interval needs >= 2")
    mask = window_mask(times, window)
    if frequencies:
        frequencies = dominant_frequencies(times, curves.mean(axis=0), mask, frequencies)
    fit = window_slopes(times, curves, mask, frequencies)
    bias = None
    if small is not None:
        fine = window_slopes(times, np.asarray(small, dtype=float), mask, frequencies)
        large_mean = float(fit.slopes.mean())
        fit = WindowFit(
            *((ratio * a - b) / (ratio - 1) for a, b in zip(_parts(fit), _parts(fine), strict=True))
        )
        bias = large_mean - float(fit.slopes.mean())

    def spread(v: np.ndarray) -> float:
        return float(v.std(ddof=1) / math.sqrt(r))

    t = np.asarray(times, dtype=float)[mask]
    sampled = f"t_0.975,{r - 1} times the standard error over {r} independent cloning groups"
    budget = window_budget(fit, np.mean, spread, stats.t.ppf(0.975, r - 1), t, sampled)
    est = GrowthRateEstimate(
        float(fit.slopes.mean()), (0.0, 0.0), spread(fit.slopes), "robust", r,
        (float(t[0]), float(t[-1])), budget, population_bias=bias,
    )  # fmt: skip
    return est.with_budget(budget)


def _parts(fit: WindowFit) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return fit.slopes, fit.halves, fit.thirds


def lyapunov_estimate(
    times: np.ndarray,
    batch_sum_log_q: np.ndarray,
    batch_counts: np.ndarray,
    window: tuple[float, float] | None = None,
) -> GrowthRateEstimate:
    """The almost-sure (top Lyapunov) exponent ``lambda = lim (1/2t) E[log Q(t)]``: half the
    least-squares slope of the path average of ``log Q``, with a delete-one-batch jackknife
    interval (the statistic is linear in the batch sums, so this is the usual t interval).

    Parameters
    ----------
    times : shape ``(T,)``.
    batch_sum_log_q : shape ``(B, T)``, ``sum_{i in batch} log Q_i(t)``.
    batch_counts : shape ``(B,)``, paths per batch (empty batches are ignored).
    """

    def mean_log_q(sums: np.ndarray, n: np.ndarray) -> np.ndarray:
        return sums.sum(axis=0) / n.sum()

    return _batch_jackknife(
        times, batch_sum_log_q, batch_counts, window, mean_log_q, "lyapunov", scale=0.5
    )


def tail_diagnostics(
    log_sum: float, log_sum_sq: float, log_max: float, paths: int
) -> TailDiagnostics:
    """Effective sample size and largest share of ``E[Q]`` from log-sums at one time.

    Parameters
    ----------
    log_sum, log_sum_sq, log_max : ``log sum Q_i``, ``log sum Q_i^2``, ``log max Q_i``.
    paths : number of paths.
    """
    return TailDiagnostics(
        ess=float(np.exp(2 * log_sum - log_sum_sq)),
        max_share=float(np.exp(log_max - log_sum)),
        paths=int(paths),
    )


def needs_robust(
    diag: TailDiagnostics, *, ess_min: float = ESS_MIN, max_share: float = MAX_SHARE
) -> tuple[bool, str]:
    """Whether the plain average is untrustworthy, and why (a sentence for the result)."""
    if diag.ess < ess_min:
        return True, (
            f"effective sample size of the final weights {diag.ess:.1f} < {ess_min:g} "
            f"(of {diag.paths} paths)"
        )
    if diag.max_share > max_share:
        return True, f"one path carries {diag.max_share:.1%} > {max_share:.0%} of E[Q]"
    return False, (
        f"effective sample size {diag.ess:.0f} of {diag.paths} paths, largest share "
        f"{diag.max_share:.2%}"
    )


# --------------------------------------------------------------------------- device side
# What the chunk programs (sdesim.driver.programs) reduce with, inside jax.jit.


def tree_sum(x: jax.Array) -> jax.Array:
    """Sum over the last axis by pairwise elementwise adds.

    XLA's own reductions may change their summation order with the shape of the other axes
    (chunk size, number of points); elementwise adds do not, so results stay bit-identical.
    """
    n = x.shape[-1]
    width = 1 << (n - 1).bit_length()
    if width > n:
        x = jnp.concatenate([x, jnp.zeros(x.shape[:-1] + (width - n,), x.dtype)], axis=-1)
    while x.shape[-1] > 1:
        x = x[..., 0::2] + x[..., 1::2]
    return x[..., 0]


def cloning_step(weights: jax.Array, u: jax.Array, m: int) -> tuple[jax.Array, Any]:
    """One resampling step of the cloning estimator, per replica population of ``m`` paths.

    Parameters
    ----------
    weights : shape ``(points, npop m)``, ``w_i = Q_i(t + s) / Q_i(t)`` (the paths were
        renormalised to ``Q = 1`` at ``t``, so this is ``Q_i(t + s)``).
    u : shape ``(npop,)`` or ``(points, npop)``, one uniform on ``[0, 1)`` per population
        (systematic resampling).
    m : paths per population.

    Returns
    -------
    log_mean_w : shape ``(points, npop)``, ``log mean(w)`` over each population.
    pick : a function taking an array of shape ``(points, npop m)`` to the resampled one:
        path ``i`` of a population is replaced by the path whose cumulative weight first
        exceeds ``(u + i) / m``.
    """
    shape = weights.shape
    npop = shape[-1] // m
    logw = jnp.log(weights).reshape(shape[:-1] + (npop, m))
    top = jnp.max(logw, axis=-1, keepdims=True)
    w = jnp.exp(logw - top)
    log_mean_w = jnp.log(tree_sum(w) / m) + top[..., 0]
    cdf = lax.associative_scan(jnp.add, w, axis=-1)  # elementwise: shape-independent
    cdf = cdf / cdf[..., -1:]
    offsets = jnp.arange(m, dtype=w.dtype) / m
    pos = jnp.broadcast_to(u[..., None] / m + offsets, cdf.shape)
    search = jax.vmap(jax.vmap(lambda c, p: jnp.searchsorted(c, p, side="right")))
    idx = jnp.minimum(search(cdf, pos), m - 1)

    def pick(x: jax.Array) -> jax.Array:
        x = x.reshape(x.shape[:-1] + (npop, m))
        return jnp.take_along_axis(x, idx, axis=-1).reshape(shape)

    return log_mean_w, pick
