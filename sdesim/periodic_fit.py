"""gamma = 0: the growth rate of ``E[Q]`` by the Floquet form of the mean curve itself
(docs/estimators.md, "gamma = 0").

With a deterministic phase the state is ``x(t) = P(t) e^{B t} x(0)``, ``P`` of period
``2 pi / Omega`` (Floquet).  Where the leading Floquet exponents are one complex pair
``lambda / 2 +- i nu`` (outside the tongues), ``Q = x^T W x`` and so its average over any set of
paths is, exactly,

    E[Q](t) = e^{lambda t} [A(t) + B(t) cos(f t) + C(t) sin(f t)],   f = 2 nu,              (P1)

with ``A, B, C`` of period ``2 pi / Omega``: a trigonometric polynomial in the frequencies
``k Omega`` and ``f + k Omega`` times one exponential, whatever the paths' phases.  The slope of
``log E[Q]`` with nuisance sines (:func:`sdesim.slopes.least_squares_slope`) fits the log of
(P1), which has every combination frequency, and leaves a slope error common to every batch
that no resampling interval sees (docs/estimators.md).  Fitting (P1) itself does not: for each
``(lambda, f)`` the coefficients of the ``K`` harmonics are a linear least-squares problem, and
``(lambda, f)`` minimise what is left (variable projection, Golub & Pereyra 1973).

Inside a tongue (and at its edge) the leading multipliers are real, ``e^{mu_1 T}`` and
``e^{mu_2 T}``; with two state components ``mu_1 + mu_2 = tr A0 = s`` (the mean of
``tr A(t)``; eq. 8: ``-eta``), so with ``lambda = 2 mu_1``

    E[Q](t) = e^{lambda t} A(t) + e^{s t} B(t) + e^{(2 s - lambda) t} C(t),              (P2)

``A, B, C`` of period ``2 pi / Omega`` again, and one unknown exponent. Near a tongue's edge the
gap ``lambda - s`` is about ``eta``: the second term is still in the window and the log fit's
slope is off by its transient, which (P2) fits exactly (the ``trace`` of
:func:`periodic_slopes`).

The fit is used only where (P1) or (P2) holds, read from the curve: the relative residual after the
fit must be below :data:`MODEL_TOL`.  A curve with a second exponent (inside a tongue, a system
with other modes close behind), a moment of another order (``Q^{p/2}``), or noise in the phase
leaves a residual many orders above it, and the caller keeps the log fit.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.optimize import least_squares

__all__ = [
    "HARMONICS",
    "MODEL_TOL",
    "OFF_FORM",
    "POINTS_PER_COEFFICIENT",
    "RESOLUTION",
    "periodic_slopes",
]

#: Harmonics of Omega tried, fewest first: A, B, C of (P1) are smooth, and at b of a few
#: tenths six carry them to rounding.
HARMONICS = (3, 6, 9)
#: The relative residual below which (P1) is taken to hold: rounding in ``E[Q]`` computed in
#: float64 leaves about 1e-14; a second exponent, another moment order or phase noise leaves
#: 1e-6 and more.  Float32 runs (1e-7 of rounding) keep the log fit.  The harmonics are chosen
#: on the full curve with a thousandfold margin (1e-12), so that the leave-one-out curves,
#: fitted with the same harmonics, pass this bound for the same reason and not by luck.
MODEL_TOL = 1e-9
#: A relative residual above this at any number of harmonics ends the search: the harmonics'
#: truncation leaves far less (A, B, C are smooth: at b of a few tenths three harmonics leave
#: 1e-4 or less), so what is left is another form or noise (a cloning curve, phase noise),
#: which more harmonics cannot fit to MODEL_TOL.
OFF_FORM = 1e-2
#: Gauss-Newton steps at most for a leave-one-out curve (it converges quadratically from the
#: full curve's rate, in three or four).
NEWTON_STEPS = 20
#: A window must hold this many points per fitted coefficient: with fewer, a residual check
#: says little (with as many coefficients as points every curve fits).
POINTS_PER_COEFFICIENT = 2
#: The interval's floor where (P1) holds [1/time]: the fit then has no sampling error to speak
#: of (the phases' sample changes A, B, C, not lambda), and what is left is rounding, some
#: 1e-14.  An interval that narrow would call the analytic side's own numerical error (Floquet's
#: RK4 monodromy, ~5e-11 of relative error a period, analytic.mathieu_floquet; the hierarchy's
#: truncation) a disagreement; 1e-9 sits above both and far below any rate that decides
#: stability.
RESOLUTION = 1e-9


def _design(t: np.ndarray, Omega: float, f: float | None, k: int) -> np.ndarray:
    cols = [np.ones_like(t)]
    for j in range(1, k + 1):
        cols += [np.cos(j * Omega * t), np.sin(j * Omega * t)]
    if f is not None:
        for j in range(-k, k + 1):
            cols += [np.cos((f + j * Omega) * t), np.sin((f + j * Omega) * t)]
    return np.column_stack(cols)


def _tongue(t: np.ndarray, Omega: float, k: int, lam: float, trace: float) -> np.ndarray:
    """The design of (P2) divided by ``e^{lambda t}``: the harmonics times ``1``,
    ``e^{(s - lambda) t}`` and ``e^{2 (s - lambda) t}`` (from the window's start)."""
    base = _design(t, Omega, None, k)
    decay = np.exp((trace - lam) * (t - t[0]))[:, None]
    return np.column_stack([base, base * decay, base * decay**2])


def _fit(
    t: np.ndarray, y: np.ndarray, Omega: float, k: int, start: tuple[float, float | None]
) -> tuple[float, float | None, float]:
    """(lambda, f, relative residual) of (P1) on the points ``t`` of ``y = log E[Q]``."""
    tc = t - t.mean()
    rotating = start[1] is not None

    def residual(p: np.ndarray) -> np.ndarray:
        g = y - p[0] * tc
        z = np.exp(g - g.max())
        X = _design(t, Omega, float(p[1]) if rotating else None, k)
        coef, *_ = np.linalg.lstsq(X, z, rcond=None)
        return (z - X @ coef) / np.linalg.norm(z)

    x0 = np.array([start[0], start[1]] if rotating else [start[0]], dtype=float)
    sol = least_squares(residual, x0, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15)
    r = float(np.linalg.norm(residual(sol.x)))
    return float(sol.x[0]), (float(sol.x[1]) if rotating else None), r


def _refit(t: np.ndarray, y: np.ndarray, basis: np.ndarray, lam: float) -> tuple[float, float]:
    """(lambda, relative residual) of (P1) on ``y`` with the frequency held (``basis``: an
    orthonormal basis of its design): Gauss-Newton on the one parameter left, from ``lam``.
    A leave-one-out curve shares the full curve's rotation f (a property of the system, not of
    the phases drawn), so its design, and this basis, are the full curve's."""
    tc = t - t.mean()
    for _ in range(NEWTON_STEPS):
        g = y - lam * tc
        z = np.exp(g - g.max())
        r = z - basis @ (basis.T @ z)
        dz = -tc * z
        j = dz - basis @ (basis.T @ dz)
        step = -float(r @ j) / float(j @ j)
        lam += step
        if abs(step) < 1e-16:
            break
    return lam, float(np.linalg.norm(r) / np.linalg.norm(z))


def _rotation(frequencies: tuple[float, ...], Omega: float) -> float | None:
    """The first found frequency that is not a harmonic of Omega, reduced to (0, Omega): the
    start of f (None: no rotation was found)."""
    for f in frequencies:
        k = round(f / Omega)
        if abs(f - k * Omega) > 1e-3 * Omega:
            return float(f % Omega)
    return None


def periodic_slopes(
    times: np.ndarray,
    curves: np.ndarray,
    mask: np.ndarray,
    Omega: float,
    frequencies: tuple[float, ...],
    start: float,
    trace: float | None = None,
) -> np.ndarray | None:
    """Slopes of (P1), else of (P2) where ``trace`` (``s``) is given, for each curve (rows of
    ``curves``, ``log E[Q]`` on ``times``) over the window ``mask``, shape
    ``(len(curves),)``; None where neither holds (module docstring), so that the caller keeps
    the log fit.

    ``frequencies`` are those found in the log fit's residual
    (:func:`sdesim.slopes.dominant_frequencies`), ``start`` its slope."""
    t, y = np.asarray(times, dtype=float)[mask], np.asarray(curves, dtype=float)[:, mask]
    out = _rotating_slopes(t, y, Omega, frequencies, start)
    if out is None and trace is not None and np.isfinite(trace):
        out = _tongue_slopes(t, y, Omega, start, float(trace))
    return out


def _tongue_residual(
    t: np.ndarray, y: np.ndarray, Omega: float, k: int, lam: float, trace: float
) -> np.ndarray:
    """What (P2) with the exponent ``lam`` leaves of ``E[Q]`` (relative, variable projection:
    the harmonics' coefficients by least squares). QR, not an SVD: the design has full rank
    inside a tongue (``lambda > s``), and this is the inner loop."""
    g = y - lam * (t - t.mean())
    z = np.exp(g - g.max())
    q, _ = np.linalg.qr(_tongue(t, Omega, k, lam, trace))
    return (z - q @ (q.T @ z)) / np.linalg.norm(z)


def _tongue_fit(
    t: np.ndarray, y: np.ndarray, Omega: float, k: int, lam: float, trace: float
) -> tuple[float, float]:
    """(lambda, relative residual) of (P2) on ``y``: Gauss-Newton on the one exponent from
    ``lam``, its Jacobian by a forward difference (a step of 1e-7 of the gap ``lam - s``,
    where the residual's rounding, 1e-14, is far below the change it measures)."""
    for _ in range(NEWTON_STEPS):
        r = _tongue_residual(t, y, Omega, k, lam, trace)
        h = 1e-7 * max(abs(lam - trace), 1e-6)
        j = (_tongue_residual(t, y, Omega, k, lam + h, trace) - r) / h
        step = -float(r @ j) / float(j @ j)
        lam += step
        if abs(step) < 1e-15:
            break
    return lam, float(np.linalg.norm(_tongue_residual(t, y, Omega, k, lam, trace)))


def _fewest_harmonics(
    fit: Any,
) -> tuple[int, float, float | None] | None:
    """``(k, lambda, f)`` of the fewest harmonics of :data:`HARMONICS` whose fit of the full
    curve (``fit(k)``: ``(lambda, f, relative residual)``, None when the window is too short
    for them) leaves less than a thousandth of :data:`MODEL_TOL`; None when none does, or when
    one leaves more than :data:`OFF_FORM` (another form: more harmonics will not do)."""
    for k in HARMONICS:
        got = fit(k)
        if got is None:
            return None
        lam, f, r = got
        if r < 1e-3 * MODEL_TOL:
            return k, lam, f
        if r > OFF_FORM:
            return None
    return None


def _tongue_slopes(
    t: np.ndarray, y: np.ndarray, Omega: float, start: float, trace: float
) -> np.ndarray | None:
    """(P2)'s slopes of every curve, or None where it does not hold."""
    if not start > trace:  # (P2) has lambda = 2 mu_1 > mu_1 + mu_2 = s
        return None

    def fit(k: int) -> tuple[float, float | None, float] | None:
        if t.size < POINTS_PER_COEFFICIENT * 3 * (2 * k + 1):
            return None
        lam, r = _tongue_fit(t, y[0], Omega, k, start, trace)
        return lam, None, r

    found = _fewest_harmonics(fit)
    if found is None:
        return None
    k, lam, _ = found
    out = np.empty(len(y))
    out[0] = lam
    for j in range(1, len(y)):  # a leave-one-out curve: from the full curve's exponent
        out[j], r = _tongue_fit(t, y[j], Omega, k, lam, trace)
        if r >= MODEL_TOL:
            return None
    return out


def _rotating_slopes(
    t: np.ndarray, y: np.ndarray, Omega: float, frequencies: tuple[float, ...], start: float
) -> np.ndarray | None:
    """(P1)'s slopes of every curve, or None where it does not hold."""
    f0 = _rotation(frequencies, Omega)

    def fit(k: int) -> tuple[float, float | None, float] | None:
        if t.size < POINTS_PER_COEFFICIENT * _design(t[:1], Omega, f0, k).shape[1]:
            return None
        return _fit(t, y[0], Omega, k, (start, f0))

    found = _fewest_harmonics(fit)
    if found is None:
        return None
    k, lam, f = found
    basis, _ = np.linalg.qr(_design(t, Omega, f, k))
    out = np.empty(len(y))
    out[0] = lam
    for j in range(1, len(y)):
        out[j], r = _refit(t, y[j], basis, lam)
        if r >= MODEL_TOL:  # a leave-one-out curve the model does not carry
            return None
    return out
