"""Eq. (16) against Floquet as b -> 0, and the averaging boundary against the hierarchy."""

import numpy as np
import pytest
from scipy.optimize import brentq

from analytic import (
    averaged_b_min,
    averaged_boundary,
    averaged_growth_rate,
    critical_b,
    floquet_growth_rate,
    hierarchy_growth_rate,
    transition_curves,
)


def test_tip_and_existence():
    tc = transition_curves(0.005, np.array([0.0, 0.019, 0.02, 0.5]), 1.0)
    assert tc.b_tip == pytest.approx(0.02)
    assert tc.exists.tolist() == [False, False, True, True]
    # at the tip both curves meet at omega = Omega/2
    assert tc.omega_lower[2] == pytest.approx(0.5) and tc.omega_upper[2] == pytest.approx(0.5)


def _floquet_upper_boundary(eta, b, Omega, guess):
    """The tongue's upper edge by Floquet: Lambda(omega) = 0 between the centre and beyond."""
    f = lambda w: float(floquet_growth_rate(eta, w, b, Omega).growth_rate)  # noqa: E731
    return brentq(f, 0.5 * Omega + 1e-9, guess * (1 + 2 * b), xtol=1e-13)


def test_eq16_error_against_floquet_shrinks_like_b_squared():
    # Eq. (16) is first order in b with eta = 2 b beta1 Omega (eq. 11): hold beta1 fixed and
    # shrink b; the neglected terms are O(b^2) in beta2, hence in omega.
    Omega, beta1 = 1.0, 0.05
    bs = np.array([0.01, 0.02, 0.04, 0.08])
    errs = []
    for b in bs:
        eta = 2 * b * beta1 * Omega
        tc = transition_curves(eta, b, Omega)
        w_up = _floquet_upper_boundary(eta, b, Omega, float(tc.omega_upper))
        errs.append(abs(w_up - float(tc.omega_upper)))
    slope = np.polyfit(np.log(bs), np.log(errs), 1)[0]
    # order 2 expected; the band allows the O(b^3) term's pull over a factor-8 range of b
    assert 1.8 < slope < 2.2, (slope, errs)


def test_averaged_rate_at_tuning_is_the_closed_form():
    eta, b, Omega, gamma = 0.005, 0.1, 1.0, 0.3
    g2 = gamma**2 / 2
    closed = 0.5 * (-(2 * eta + g2) + np.sqrt(g2**2 + 16 * (b * Omega / 8) ** 2))
    # a few operations, the sum cancelling 0.055 against 0.067 (condition ~10): both sides
    # within ~1e-14 relative of exact, so rel = 1e-12 is rounding with a wide margin
    assert averaged_growth_rate(eta, 0.5, b, Omega, gamma) == pytest.approx(closed, rel=1e-12)
    assert averaged_b_min(eta, Omega, 0.0) == pytest.approx(4 * eta / Omega)


def test_averaging_boundary_approaches_the_hierarchy_as_gamma_shrinks():
    # docs/hierarchy.md: at omega = Omega/2 the asymptotic b_crit is within 0.2 % of the hierarchy
    # for gamma <= 0.5, 3 % high at gamma = 1 and 23 % high at gamma = 2.
    eta, Omega, w = 0.005, 1.0, 0.5
    rel = []
    for gamma in (0.1, 0.5, 1.0, 2.0):
        exact = float(critical_b(eta, [w], Omega, gamma, xtol=1e-9).b_crit[0])
        approx = float(averaged_boundary(eta, w, Omega, gamma))
        rel.append((approx - exact) / exact)
    assert abs(rel[0]) < 2e-3 and abs(rel[1]) < 2e-3
    assert 0.02 < rel[2] < 0.04
    assert 0.20 < rel[3] < 0.26
    # and the small-gamma rate itself: averaging against the hierarchy at tuning
    h = hierarchy_growth_rate(eta, w, 0.1, Omega, 0.1).growth_rate
    a = averaged_growth_rate(eta, w, 0.1, Omega, 0.1)
    assert abs(a - h) < 0.02 * abs(h)
