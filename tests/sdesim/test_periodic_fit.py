"""gamma = 0's fit of the Floquet form of E[Q]: exact on curves of that form, refused on
curves of any other (a second exponent, float32 rounding, too few points per coefficient), and
on a simulated ensemble the exact rate where the log fit leaves its bias."""

from __future__ import annotations

import numpy as np
import pytest

from analytic import growth_rate
from sdesim import simulate
from sdesim.periodic_fit import RESOLUTION, periodic_slopes
from sdesim.slopes import (
    dominant_frequencies,
    harmonics,
    least_squares_slope,
    window_mask,
    window_slopes,
)

OMEGA, F, RATE = 0.7, 0.6002, -0.005
T = np.arange(201.0)
MASK = window_mask(T, None)


def _curve(phase: float = 0.3, second: float = 0.0, noise: float = 0.0) -> np.ndarray:
    """log of (P1): e^{RATE t} [A(t) + B(t) cos(F t) + C(t) sin(F t)], A, B, C periodic in
    OMEGA with three harmonics (and optionally a second exponent, or relative noise)."""
    a = 2.0 + 0.3 * np.cos(OMEGA * T + phase) + 0.05 * np.sin(2 * OMEGA * T)
    b = 0.6 + 0.1 * np.sin(OMEGA * T - phase)
    c = 0.2 * np.cos(3 * OMEGA * T)
    q = np.exp(RATE * T) * (a + b * np.cos(F * T) + c * np.sin(F * T))
    q = q + second * np.exp((RATE - 0.01) * T)
    q = q * (1 + noise * np.random.default_rng(0).standard_normal(T.size))
    return np.log(q)


def _fit(curves: np.ndarray):
    y = np.atleast_2d(curves)
    freqs = dominant_frequencies(T, y[0], MASK, harmonics(OMEGA, 0.0))
    start = float(least_squares_slope(T, y[0], MASK, freqs))
    return periodic_slopes(T, y, MASK, OMEGA, freqs, start), start


def test_the_floquet_form_gives_its_rate_where_the_log_fit_is_biased():
    curves = np.stack([_curve(p) for p in (0.3, 1.1, 2.0)])
    slopes, start = _fit(curves)
    # exact on curves of the form: the rate is left with the fit's rounding, some 1e-14
    # (periodic_fit.RESOLUTION's note; 7e-18 seen), below atol = 1e-13 (and assert_allclose's
    # default rtol adds 1e-7 |RATE|)
    np.testing.assert_allclose(slopes, RATE, atol=1e-13)
    assert abs(start - RATE) > 1e3 * RESOLUTION  # the log fit's bias, the contrary


@pytest.mark.parametrize(
    "curve",
    [_curve(second=0.05), _curve(noise=1e-7)],
    ids=["a second exponent", "float32 rounding"],
)
def test_a_curve_of_another_form_is_left_to_the_log_fit(curve):
    slopes, _ = _fit(curve)
    assert slopes is None
    fit = window_slopes(T, np.atleast_2d(curve), MASK, harmonics(OMEGA, 0.0), True)
    assert not fit.periodic


def test_a_window_with_too_few_points_per_coefficient_is_refused():
    short = window_mask(T, (180.0, 200.0))
    y = _curve()
    freqs = dominant_frequencies(T, y, MASK, harmonics(OMEGA, 0.0))
    assert periodic_slopes(T, y[None], short, OMEGA, freqs, RATE) is None


def test_an_ensemble_at_gamma_zero_holds_floquets_rate_at_its_resolution():
    """32 paths at (0.005, 0.3, 0.05, 0.7, 0), outside the tongue: the estimate is Floquet's
    rate to rounding, its interval the fit's resolution; the log fit of the same curve is off
    by 5e-5 (docs/estimators.md, gamma = 0)."""
    point = (0.005, 0.3, 0.05, 0.7, 0.0)
    r = simulate(*point, paths=32, t_end=200.0, seed=3, progress=False, estimator="plain")
    exact = growth_rate(*point).growth_rate
    # outside the tongue the multipliers are a complex pair, |mu|^2 = det = exp(-eta T): the
    # rate is -eta for the flow and for the step (its damped flow has det exp(-eta h), its kick
    # det 1). Left over: RK4's error in Floquet's det, 2.5e-14 here (truncation, the same on any
    # CPU), and the fit's rounding, 1e-15: 1e-12 is both with room
    assert abs(r.growth_rate - exact) < 1e-12
    assert r.ci95[0] <= exact <= r.ci95[1] and r.half_width < 2 * RESOLUTION
    times, y = np.asarray(r.times), np.asarray(r.log_mean_q)
    freqs = dominant_frequencies(times, y, MASK, harmonics(0.7, 0.0))
    assert abs(least_squares_slope(times, y, MASK, freqs) - exact) > 1e-5


def _tongue_curve(lam: float, s: float) -> np.ndarray:
    """log of (P2): e^{lam t} A + e^{s t} B + e^{(2 s - lam) t} C, A, B, C of period 2 pi/OMEGA."""
    a = 2.0 + 0.3 * np.cos(OMEGA * T + 0.4)
    b = -0.8 + 0.2 * np.sin(2 * OMEGA * T)
    c = 0.3 + 0.1 * np.cos(OMEGA * T)
    return np.log(np.exp(lam * T) * a + np.exp(s * T) * b + np.exp((2 * s - lam) * T) * c)


def test_inside_a_tongue_the_form_with_the_trace_gives_the_rate():
    lam, s = -0.001, -0.005  # the gap lam - s is eta's size: the log fit's slope is off
    y = np.stack([_tongue_curve(lam, s), _tongue_curve(lam, s) + 0.01])
    freqs = dominant_frequencies(T, y[0], MASK, harmonics(OMEGA, 0.0))
    start = float(least_squares_slope(T, y[0], MASK, freqs))
    assert abs(start - lam) > 1e3 * RESOLUTION  # the contrary: the log fit's bias
    assert periodic_slopes(T, y, MASK, OMEGA, freqs, start) is None  # (P1) does not hold
    np.testing.assert_allclose(
        periodic_slopes(T, y, MASK, OMEGA, freqs, start, trace=s), lam, atol=1e-12
    )
    # a trace that is not the system's leaves a residual: the form is refused
    assert periodic_slopes(T, y, MASK, OMEGA, freqs, start, trace=s - 1e-3) is None


def test_at_a_tongue_edge_of_eq8_the_run_holds_floquet():
    # (0.005, 0.5, 0.019, 1.0) lies 5 % inside the first tongue's edge; its second exponent
    # decays only eta faster, and the window's slope is off by 9e-6 (docs/estimators.md)
    floquet = growth_rate(0.005, 0.5, 0.019, 1.0, 0.0).growth_rate
    r = simulate(0.005, 0.5, 0.019, 1.0, 0.0, paths=32, t_end=400.0, progress=False)
    assert r.ci95[0] <= floquet <= r.ci95[1] and r.estimate.budget.fit == RESOLUTION
