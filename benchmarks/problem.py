"""The one problem every tool solves, and the one estimator every peer's output goes through.

Eq. (8) at (eta, omega, b, Omega, gamma) = (0.005, 0.5, 0.1, 1.0, 0.5), th(0) = 1, th'(0) = 0,
phi ~ U[0, 2 pi); the quantity is the growth rate of E[Q], Q = th^2 + th th' + th'^2, fitted to
``log E[Q]`` on the save grid over the second half of [0, T] (sdesim's default window).
"""

from __future__ import annotations

import functools

import numpy as np

import analytic
from sdesim.estimators import harmonics, plain_estimate

__all__ = [
    "BATCHES",
    "POINT",
    "PT",
    "TOL",
    "WP_SAVE_EVERY",
    "WP_T_END",
    "batch_sums",
    "estimate",
    "hierarchy_rate",
]

#: The benchmark point, as a mapping and as sdesim's ``(eta, omega, b, Omega, gamma)`` tuple.
POINT = dict(eta=0.005, omega=0.5, b=0.1, Omega=1.0, gamma=0.5)
PT = tuple(POINT.values())

#: Work-precision target: ``|rate - hierarchy| + CI half-width <= TOL``.  At this point the
#: rate is -1.7e-4, so 2e-4 is the accuracy that tells its sign apart from zero's.
TOL = 2e-4
#: Work-precision horizon and save grid, the same for every tool.  A save every 5 time units:
#: the window holds 100 saves (enough for the slope's jackknife), and at the default's h = 0.2 a
#: save every time unit would come every 5 steps, where the save's cost (measured per tool,
#: ``work_precision``) would dominate.
WP_T_END = 1000
WP_SAVE_EVERY = 5.0

#: Peers' paths go to this many batches (path ``i`` to batch ``i mod 32``) for the jackknife.
BATCHES = 32


@functools.cache
def hierarchy_rate() -> float:
    """The reference: eq. (21)'s growth rate at the benchmark point [1/time]."""
    return float(analytic.growth_rate(*PT).growth_rate)


def batch_sums(q_or_sums: np.ndarray) -> np.ndarray:
    """A peer's output as ``(32, saves + 1)`` batch sums of Q: already so, or ``(saves + 1,
    paths)`` values of Q summed into batches (path ``i`` to batch ``i mod 32``)."""
    a = np.asarray(q_or_sums, dtype=np.float64)
    if a.shape[0] == BATCHES:
        return a
    out = np.zeros((BATCHES, a.shape[0]))
    for g in range(BATCHES):
        out[g] = a[:, g::BATCHES].sum(axis=1)
    return out


def estimate(sums: np.ndarray, paths: int, save_every: float = 1.0) -> tuple[float, float]:
    """Rate [1/time] and 95% half-width of ``(32, saves + 1)`` batch sums of Q on the grid
    ``0, save_every, ...``: :func:`sdesim.estimators.plain_estimate`, the estimator sdesim's
    plain runs use, so that every tool's interval is made the same way.  NaN for a grid too
    short to fit (fewer than 8 saves)."""
    saves = sums.shape[1] - 1
    if saves < 8:
        return float("nan"), float("nan")
    times = save_every * np.arange(saves + 1.0)
    counts = np.full(BATCHES, paths // BATCHES)
    counts[: paths % BATCHES] += 1
    with np.errstate(divide="ignore", invalid="ignore"):
        est = plain_estimate(times, np.log(sums), counts, None, harmonics(PT[3], PT[4]))
    return float(est.growth_rate), float(est.half_width)
