"""Small records for the reproduce tests: real analytic numbers on coarse grids (seconds),
or plain synthetic objects where a test needs contrary shapes."""

from __future__ import annotations

import functools
from types import SimpleNamespace

import numpy as np

from analytic import critical_b, stability_chart
from analytic.mathieu_chart import BMin, CriticalCurve


def curve(omega, b_crit) -> CriticalCurve:
    """A synthetic transition curve (NaN: no instability at that omega)."""
    b = np.asarray(b_crit, dtype=float)
    found = np.isfinite(b)
    return CriticalCurve(np.asarray(omega, float), b, found, found, "hierarchy", (0.0, 1.0), 15)


def bmin(b, omega_at, at_edge=False, c=None) -> BMin:
    return BMin(b, omega_at, at_edge, True, "hierarchy", c if c is not None else curve([0], [b]))


@functools.cache
def small_chart(gamma: float = 0.5, Omega: float = 1.0):
    """A real chart on a coarse grid (41 omegas, a 21 x 11 shading grid)."""
    return stability_chart(0.005, Omega, gamma, n_omega=41, grid=(21, 11))


@functools.cache
def principal_curve(eta: float = 0.005, gamma: float = 0.1):
    """The real transition curve across the principal tongue at Omega = 1 (21 omegas)."""
    return critical_b(eta, np.linspace(0.4, 0.6, 21), 1.0, gamma)


def run(rate: float, half: float) -> SimpleNamespace:
    """A Monte Carlo result's face: growth rate, half-width, interval."""
    return SimpleNamespace(growth_rate=rate, half_width=half, ci95=(rate - half, rate + half))
