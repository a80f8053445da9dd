"""Measurements on root-found transition curves that the figures and the claims share: the
curve's dips (the tongues' tips), the principal tongue's least b, its width at a depth, and a
second scan above the curve for stability that returns.

Each works on :class:`analytic.mathieu_chart.CriticalCurve` / :class:`analytic.mathieu_chart.StabilityChart`
objects and refines what the curve's samples locate with the analytic half's own root-finding
(``critical_b``, ``b_min``) or the checked growth rate (``growth_rate``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq

from analytic import b_min, critical_b, growth_rate

#: The principal tongue's tip is the dip nearest omega = Omega/2 below this omega/Omega (the
#: next tongue's tip sits at omega/Omega = 1, and the principal one drifts up to about 0.8 as
#: gamma grows: 0.787 at Omega = 0.7, gamma = 1).
PRINCIPAL_MAX = 0.9


def curve_dips(curve: Any) -> np.ndarray:
    """Indices of the curve's interior local minima (each a tongue's tip on the grid); the
    window's ends are not dips, and omegas without an instability rank above every number."""
    b = np.where(curve.found, np.asarray(curve.b_crit, dtype=float), np.inf)
    return np.flatnonzero((b[1:-1] < b[:-2]) & (b[1:-1] <= b[2:])) + 1


def principal_tip(bm: Any, eta: float, Omega: float, gamma: float) -> tuple[float, float]:
    """The principal tongue's least b and its omega [rad/s], ``(nan, nan)`` where the tongue
    has no tip of its own in the window (it has merged into the edge).  ``bm`` is a
    :class:`analytic.mathieu_chart.BMin` whose curve is searched; where its b_min is the principal
    tip it is returned, else the dip is refined between its grid neighbours by ``b_min``'s
    own bounded minimisation."""
    c = bm.curve
    w = np.asarray(c.omega, dtype=float)
    dips = [int(i) for i in curve_dips(c) if w[i] / Omega < PRINCIPAL_MAX]
    if not dips:
        return float("nan"), float("nan")
    i = min(dips, key=lambda k: abs(w[k] / Omega - 0.5))
    if bm.b_min is not None and not bm.at_edge and abs(bm.omega_at - w[i]) <= w[1] - w[0]:
        return float(bm.b_min), float(bm.omega_at)  # b_min is the principal tip
    part = slice(i - 1, i + 2)
    sub = dataclasses.replace(
        c, omega=w[part], b_crit=c.b_crit[part], found=c.found[part], confirmed=c.confirmed[part]
    )
    r = b_min(eta, Omega, gamma, curve=sub)
    if r.b_min is None or r.omega_at is None:  # pragma: no cover - the dip is an instability
        return float("nan"), float("nan")
    return float(r.b_min), float(r.omega_at)


def _rate(eta: float, omega: float, b: float, Omega: float, gamma: float) -> float:
    return float(growth_rate(eta, omega, b, Omega, gamma).growth_rate)


def tongue_width(
    curve: Any, bm: Any, eta: float, Omega: float, gamma: float, depth: float = 0.1
) -> float:
    """Width in omega [rad/s] of the tongue around ``bm.omega_at`` at ``b = b_min + depth``:
    the two omegas where the transition curve crosses that depth, each bracketed by the
    curve's samples and root-found (to 1e-9) on the checked growth rate at that depth.  NaN
    where the tongue leaves the window at that depth or a crossing is not bracketed."""
    if bm.b_min is None:
        return float("nan")
    level = bm.b_min + depth
    w = np.asarray(curve.omega, dtype=float)
    b = np.where(curve.found, np.asarray(curve.b_crit, dtype=float), np.inf)
    i = int(np.argmin(np.abs(w - bm.omega_at)))
    left, right = i, i
    while left > 0 and b[left] < level:
        left -= 1
    while right < len(w) - 1 and b[right] < level:
        right += 1
    if b[left] < level or b[right] < level:
        return float("nan")
    ends = []
    for stable, unstable in ((left, left + 1), (right, right - 1)):
        fs, fu = (_rate(eta, w[k], level, Omega, gamma) for k in (stable, unstable))
        if not fs < 0 < fu:
            return float("nan")
        lo, hi = sorted((float(w[stable]), float(w[unstable])))
        ends.append(_root(eta, lo, hi, level, Omega, gamma))
    return float(ends[1] - ends[0])


def _root(eta: float, a: float, c: float, b: float, Omega: float, gamma: float) -> float:
    return float(brentq(lambda x: _rate(eta, x, b, Omega, gamma), a, c, xtol=1e-9))


@dataclass(frozen=True)
class AboveScan:
    """A second scan of a chart above its transition curve.

    ``checked`` grid points of the chart's shading grid lie above the curve; ``stable`` are
    those among them where the checked growth rate is negative, as ``(omega, b)``: stability
    that returns above the first crossing (empty: the shading from the curve to the window's
    top is all unstable)."""

    checked: int
    stable: tuple[tuple[float, float], ...]


def scan_above(chart: Any) -> AboveScan:
    """:class:`AboveScan` of a chart: on its shading grid, a point above the curve that the
    chart's own indicator calls unstable is unstable (for the hierarchy the determinant's
    sign differs from b = 0's, so an odd number of real eigenvalues crossed zero; at
    gamma = 0 Floquet's rate is positive); every other point above the curve is checked with
    the curve found exactly at its omega (``critical_b``; the interpolated curve can put a
    point above that is not) and, if truly above it, with the checked growth rate."""
    c = chart.curve
    top = float(chart.grid_b[-1])
    bc = np.interp(
        chart.grid_omega, c.omega, np.where(c.found, np.asarray(c.b_crit, dtype=float), 2 * top)
    )
    above = chart.grid_b[None, :] > bc[:, None]
    todo = np.argwhere(above & ~np.asarray(chart.unstable, dtype=bool))
    stable = []
    for i, j in todo:
        w, b = float(chart.grid_omega[i]), float(chart.grid_b[j])
        exact = critical_b(chart.eta, [w], chart.Omega, chart.gamma, b_range=c.b_range)
        if not exact.found[0] or b <= float(exact.b_crit[0]):
            continue  # below the curve at this omega: the interpolation put it above
        if _rate(chart.eta, w, b, chart.Omega, chart.gamma) < 0:
            stable.append((w, b))
    return AboveScan(int(above.sum()), tuple(stable))
