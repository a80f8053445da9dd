"""Slopes of log-moment curves over a window: the least-squares fit every estimator shares.

A growth rate here is the least-squares slope of a curve ``y(t)`` (``log E[Q](t)``, or the path
average of ``log Q``) over a late window of the save grid. At gamma = 0 the curve also carries
the Floquet oscillation, fitted by nuisance regressors (:func:`harmonics`, and the dominant
frequencies left in the residual, :func:`dominant_frequencies`); where the curve is ``log
E[Q]`` and the Floquet form of ``E[Q]`` holds, that form is fitted instead
(:mod:`sdesim.periodic_fit`, :func:`window_slopes`). The intervals built on these slopes are
:mod:`sdesim.estimators`'.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analytic._validate import ParameterError
from sdesim.periodic_fit import periodic_slopes

__all__ = [
    "window_mask",
    "least_squares_slope",
    "window_slopes",
    "dominant_frequencies",
    "harmonics",
    "halves",
    "thirds",
    "WindowFit",
]


def window_mask(times: np.ndarray, window: tuple[float, float] | None) -> np.ndarray:
    """Boolean mask of the grid points inside ``window`` (default: second half of the grid)."""
    t = np.asarray(times, dtype=float)
    if window is None:
        window = (0.5 * t[-1], t[-1])
    mask = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    if mask.sum() < 3:
        raise ParameterError(
            f"window = {tuple(window)} holds {int(mask.sum())} grid points: needs at least 3 "
            f"points of the save grid [0, {t[-1]:g}]"
        )
    return mask


def least_squares_slope(
    times: np.ndarray, y: np.ndarray, mask: np.ndarray, frequencies: tuple[float, ...] = ()
) -> np.ndarray:
    """Least-squares slope of ``y`` against ``times`` over the masked points (last axis).

    ``frequencies`` adds ``cos(f t)``, ``sin(f t)`` nuisance regressors for each angular
    frequency ``f``: ``log E[Q](t) - Lambda t`` tends to a periodic function of period
    ``2 pi / Omega`` at gamma = 0 (Floquet), and fitting its harmonics removes the slope bias it
    would otherwise leave over a window that is not a whole number of periods.  Collinear
    regressors (a harmonic aliased onto another by the save grid) are handled by the
    pseudo-inverse.
    """
    t = np.asarray(times, dtype=float)[mask]
    yy = np.asarray(y, dtype=float)[..., mask]
    tc = t - t.mean()
    if not frequencies:
        return (yy - yy.mean(axis=-1, keepdims=True)) @ tc / (tc @ tc)
    cols = [np.ones_like(tc), tc]
    for f in frequencies:
        cols += [np.cos(f * t), np.sin(f * t)]
    X = np.column_stack(cols)
    coef = np.linalg.pinv(X, rcond=1e-10) @ np.moveaxis(yy, -1, 0).reshape(len(t), -1)
    return coef[1].reshape(yy.shape[:-1])


def dominant_frequencies(
    times: np.ndarray, y: np.ndarray, mask: np.ndarray, base: tuple[float, ...] = (), count: int = 4
) -> tuple[float, ...]:
    """``base`` plus up to ``count`` angular frequencies of the oscillation left in ``y``.

    At gamma = 0 and away from resonance the Floquet multipliers are complex, and
    ``log E[Q](t) + eta t`` is quasi-periodic with a rotation frequency that is not a harmonic of
    Omega.  Each round fits the line and the frequencies found so far, takes the residual's
    periodogram on the (uniform) save grid, and refines its highest peak by a bounded search of
    the continuous periodogram.  The slope fit then regresses these out.
    """
    from scipy.optimize import minimize_scalar

    t = np.asarray(times, dtype=float)[mask]
    yy = np.asarray(y, dtype=float)[mask]
    dt = t[1] - t[0]
    freqs = list(base)
    n = len(t)
    grid = 2 * np.pi * np.fft.rfftfreq(4 * n, dt)[1:]  # zero-padded: 4x finer than 2 pi / W
    for _ in range(count):
        cols = [np.ones_like(t), t - t.mean()]
        for f in freqs:
            cols += [np.cos(f * t), np.sin(f * t)]
        X = np.column_stack(cols)
        resid = yy - X @ (np.linalg.pinv(X, rcond=1e-10) @ yy)
        if np.max(np.abs(resid)) < 1e-13 * max(1.0, np.max(np.abs(yy))):
            break
        power = np.abs(np.fft.rfft(resid, 4 * n)[1:]) ** 2
        k = int(np.argmax(power))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]

        def neg(f: float, resid: np.ndarray = resid) -> float:
            return -float(np.abs(np.sum(resid * np.exp(-1j * f * t))) ** 2)

        f = float(
            minimize_scalar(neg, bounds=(lo, hi), method="bounded", options={"xatol": 1e-9 * hi}).x
        )
        # a frequency below one cycle per window is a trend, not an oscillation: stop there
        if f * (t[-1] - t[0]) < 2 * np.pi:
            break
        freqs.append(f)
    return tuple(freqs)


def harmonics(Omega: float, gamma: float, count: int = 3) -> tuple[float, ...]:
    """Nuisance frequencies for the slope fit: the first ``count`` harmonics of Omega at gamma = 0.

    For gamma > 0 the phase diffuses and the periodic part of ``log E[Q]`` decays like
    ``exp(-k^2 gamma^2 t / 2)``, so no regressors are needed (none are used).
    """
    return tuple(k * Omega for k in range(1, count + 1)) if gamma == 0.0 else ()


def halves(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The window's two halves, sharing its middle point (for the drift of the slope)."""
    idx = np.flatnonzero(mask)
    mid = idx[len(idx) // 2]
    first, second = mask.copy(), mask.copy()
    first[idx[idx > mid]] = False
    second[idx[idx < mid]] = False
    return first, second


#: Fewest window points whose thirds (sharing their ends) have three points each; below it the
#: thirds' differences are NaN and the window's part takes its slowest ratio.
MIN_THIRDS = 7


def thirds(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The window's three thirds, each sharing its end points with its neighbours (for the
    transient's decay, :func:`sdesim.budget.window_part`)."""
    idx = np.flatnonzero(mask)
    cuts = [idx[0], idx[len(idx) // 3], idx[(2 * len(idx)) // 3], idx[-1]]
    out = []
    for lo, hi in zip(cuts[:-1], cuts[1:], strict=True):
        m = mask.copy()
        m[idx[(idx < lo) | (idx > hi)]] = False
        out.append(m)
    return out[0], out[1], out[2]


@dataclass(frozen=True)
class WindowFit:
    """Each curve's slope over the window and its sub-windows' differences.

    Attributes
    ----------
    slopes : shape ``(C,)``, the slope of each curve over the window.
    halves : shape ``(C,)``, the first half's slope less the second's (the drift).
    thirds : shape ``(C, 2)``, ``(s1 - s2, s2 - s3)`` of the window's thirds.
    periodic : whether the slopes are the Floquet form's (:mod:`sdesim.periodic_fit`); its
        differences are then zero by that form.
    """

    slopes: np.ndarray
    halves: np.ndarray
    thirds: np.ndarray
    periodic: bool = False

    def scaled(self, scale: float) -> WindowFit:
        """Every slope times ``scale`` (half the slope of ``log Q`` is the Lyapunov rate)."""
        return WindowFit(
            scale * self.slopes, scale * self.halves, scale * self.thirds, self.periodic
        )


def window_slopes(
    times: np.ndarray,
    curves: np.ndarray,
    mask: np.ndarray,
    frequencies: tuple[float, ...] = (),
    floquet: bool = False,
    trace: float | None = None,
) -> WindowFit:
    """Slopes of each curve (rows of ``curves``) over the window ``mask``, with their halves'
    and thirds' differences (:class:`WindowFit`).

    ``floquet`` (the curves are ``log E[Q]``) at gamma = 0 (``frequencies``: Omega's harmonics
    first, then those found): the slopes of the exact Floquet form of ``E[Q]``
    (:func:`sdesim.periodic_fit.periodic_slopes`) where it holds, whose drift is zero by that
    form (``trace``: inside a tongue, of two state components, the form's (P2)); else, and
    otherwise, least-squares slopes with ``frequencies`` as nuisance
    regressors."""
    if floquet and frequencies:
        start = float(least_squares_slope(times, curves[0], mask, frequencies))
        fits = periodic_slopes(times, curves, mask, frequencies[0], frequencies, start, trace)
        if fits is not None:
            return WindowFit(fits, np.zeros_like(fits), np.zeros((len(fits), 2)), True)

    def slope(m: np.ndarray) -> np.ndarray:
        return np.atleast_1d(least_squares_slope(times, curves, m, frequencies))

    first, second = halves(mask)
    full = slope(mask)
    if mask.sum() < MIN_THIRDS:  # thirds of two points or fewer: no decay to read
        return WindowFit(full, slope(first) - slope(second), np.full(full.shape + (2,), np.nan))
    s1, s2, s3 = (slope(m) for m in thirds(mask))
    return WindowFit(full, slope(first) - slope(second), np.stack([s1 - s2, s2 - s3], axis=-1))
