"""The error budget: the transient model's ratios, the window's part on curves of known bias
(the model's own and the exact second-moment flow of the hierarchy, an independent method),
its contrary and degenerate inputs, and the budget's arithmetic."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sl

from analytic import mathieu
from analytic.systems.generator import monomials, quadratic_weights
from analytic.systems.hierarchy import moment_matrix
from sdesim.budget import (
    FASTEST,
    SLOWEST,
    Drifts,
    ErrorBudget,
    transient_ratios,
    window_part,
)
from sdesim.estimators import plain_estimate
from sdesim.slopes import window_mask, window_slopes

T = np.arange(1001.0)
MASK = window_mask(T, None)
RATE = -0.003


def _drifts(curve: np.ndarray, se: float = 0.0) -> Drifts:
    fit = window_slopes(T, curve[None], MASK)
    return Drifts(float(fit.halves[0]), se, tuple(fit.thirds[0]), (se, se))


def _transient(x: float, a: float = 1e-3) -> np.ndarray:
    """log E[Q] whose local slope is RATE + a e^{-g (t - 500)}, g = x / 500 (the model)."""
    g = x / 500.0
    return RATE * T - a * np.expm1(-g * (T - 500.0)) / g


def test_the_ratios_fall_from_two_to_their_limit():
    xs, rho, ratio = transient_ratios(T[MASK])
    assert xs[0] == SLOWEST and xs[-1] == FASTEST
    assert ratio[0] == pytest.approx(2.0, rel=0.02)  # R(1): derived in sdesim.budget
    assert ratio[-1] == pytest.approx(0.26, rel=0.02)  # R(inf) of the parabolic weights
    assert np.all(np.diff(ratio) < 0) and np.all(np.diff(rho) < 0)
    assert np.all((rho > 0) & (rho < 1))


def _one_slope(t: np.ndarray, y: np.ndarray) -> float:
    tc = t - t.mean()
    return float((y - y.mean()) @ tc / (tc @ tc))


@pytest.mark.parametrize("size", [5, 7, 8, 13, 200])
def test_the_ratios_are_those_of_each_curve_fitted_alone(size):
    # the reference: every x's model curve fitted on its own, sub-window by sub-window
    from sdesim.slopes import MIN_THIRDS, halves, thirds

    t = np.sort(np.random.default_rng(size).uniform(0.0, 100.0, size))
    xs, rho, ratio = transient_ratios(t)
    full = np.ones(size, dtype=bool)
    for x, r_got, q_got in zip(xs, rho, ratio, strict=True):
        y = -np.expm1(-x * (t - t[0]) / (t[-1] - t[0])) / x
        d = [_one_slope(t[m], y[m]) for m in halves(full)]
        # the same sums in another order: within a few eps of the difference's scale
        assert q_got == pytest.approx(_one_slope(t, y) / (d[0] - d[1]), rel=1e-12)
        if size < MIN_THIRDS:
            assert np.isnan(r_got)
            continue
        s = [_one_slope(t[m], y[m]) for m in thirds(full)]
        assert r_got == pytest.approx((s[1] - s[2]) / (s[0] - s[1]), rel=1e-12)


@pytest.mark.parametrize("x", [1.5, 3.0, 8.0, 20.0])
def test_the_window_part_is_the_bias_of_a_transient_of_the_model(x):
    curve = _transient(x)
    bias = float(window_slopes(T, curve[None], MASK).slopes[0]) - RATE
    part, how = window_part(_drifts(curve), T[MASK])
    assert part == pytest.approx(abs(bias), rel=0.02), how
    assert bias > 1e-5  # the contrary: a bias the sampling part alone would miss


def test_a_drift_within_its_sampling_band_is_left_to_the_sampling_part():
    curve = _transient(3.0, a=1e-6)
    d = _drifts(curve, se=1e-6)
    part, how = window_part(d, T[MASK])
    assert part == 0.0 and "within" in how
    # the contrary: the same drift measured ten times more precisely is charged
    assert window_part(_drifts(curve, se=1e-8), T[MASK])[0] > 0


def test_a_transient_that_is_not_one_decaying_mode_takes_the_slowest_ratio():
    d = Drifts(1e-4, 1e-6, (-1e-5, 6e-5), (1e-6, 1e-6))  # accelerating thirds
    part, how = window_part(d, T[MASK])
    r_slowest = transient_ratios(T[MASK])[2][0]
    assert part == pytest.approx(r_slowest * (1e-4 - 2e-6)) and "no single" in how


def test_a_drift_that_is_not_finite_is_not_measured():
    part, how = window_part(Drifts(float("nan"), 1e-6, (0.0, 0.0), (1.0, 1.0)), T[MASK])
    assert np.isnan(part) and "not measured" in how


def _exact_log_mean_q(point: tuple[float, ...]) -> tuple[np.ndarray, float]:
    """log E[Q] on T from the hierarchy's exact flow (truncation 30, x(0) = (1, 0)), and its
    top eigenvalue: the analytic half, no Monte Carlo and no step."""
    system = mathieu(*point)
    M = moment_matrix(system, 30, 2)
    s = M.shape[0] // 61
    v = np.zeros(M.shape[0])
    v[:s] = [np.prod(np.array([1.0, 0.0]) ** np.array(a)) for a in monomials(2, 2)]
    w, step = quadratic_weights(system.S), sl.expm(M)
    q = np.empty(T.size)
    for i in range(T.size):
        q[i] = w @ v[:s]
        v = step @ v
    return np.log(q), float(np.max(np.linalg.eigvals(M).real))


@pytest.mark.parametrize(
    "point",
    [(0.005, 0.5, 0.02, 1.0, 0.01), (0.005, 0.5, 0.02, 1.0, 0.05), (0.005, 0.5, 0.1, 1.0, 0.1)],
)
def test_the_interval_of_the_exact_flow_holds_its_top_eigenvalue(point):
    # docs/estimators.md's check values: the window's slope is off by 1.6e-5, 4.4e-5, 3e-6
    log_q, top = _exact_log_mean_q(point)
    batches = np.tile(log_q, (32, 1))  # every batch the exact curve: no sampling part at all
    est = plain_estimate(T, batches, np.ones(32), None, ())
    assert est.budget.sampling == pytest.approx(0.0, abs=1e-15)
    assert est.ci95[0] <= top <= est.ci95[1], (est.growth_rate, top, est.budget.how["window"])
    assert abs(est.growth_rate - top) > 1e-6  # the contrary: the slope alone misses it


def test_the_budget_sums_its_parts():
    b = ErrorBudget(1e-4, window=2e-4, step=3e-5, fit=1e-9, how={"window": "w"})
    assert b.total == pytest.approx(1e-4 + 2e-4 + 3e-5 + 1e-9)
    assert b.systematic == pytest.approx(b.total - 1e-4)
    assert b.largest() == ("window", 2e-4)
    d = b.as_dict()
    assert list(d) == ["sampling", "window", "step", "fit", "how"] and d["how"] == {"window": "w"}
    assert "window" in b.format()
    c = b.with_part("step", 5e-4, "s")
    assert c.step == 5e-4 and c.how["step"] == "s" and c.largest()[0] == "step"
