"""Estimators: slopes and jackknife on known curves, interval coverage over seeds."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from sdesim.estimators import (
    cloning_estimate,
    least_squares_slope,
    needs_robust,
    plain_estimate,
    tail_diagnostics,
    window_mask,
)

ETA = 0.005


def test_slope_of_a_line_is_exact():
    t = np.linspace(0, 10, 11)
    assert least_squares_slope(t, 3.0 - 0.25 * t, window_mask(t, None)) == pytest.approx(-0.25)


def test_jackknife_on_identical_batches_has_zero_width():
    t = np.linspace(0, 100, 101)
    ls = np.log(10.0) + 0.01 * t
    est = plain_estimate(t, np.tile(ls, (8, 1)), np.full(8, 10))
    # identical batches: each group's slope is the same operations on the same numbers, bit for
    # bit; only the jackknife's means of equal values round, by an ulp or two of the rate
    # (ulp(0.01) = 1.7e-18), times t(7) sqrt(n - 1) ~ 6: ~2e-17 (1e-17 seen); abs = 1e-15 is 50x
    assert est.growth_rate == pytest.approx(0.01) and est.half_width == pytest.approx(
        0.0, abs=1e-15
    )
    assert est.groups == 8 and est.window == (50.0, 100.0)


def test_cloning_interval_is_a_t_interval_over_replicas():
    t = np.linspace(0, 100, 101)
    slopes = np.array([0.01, 0.012, 0.011, 0.009])
    est = cloning_estimate(t, slopes[:, None] * t)
    half = stats.t.ppf(0.975, 3) * slopes.std(ddof=1) / 2
    assert est.growth_rate == pytest.approx(slopes.mean()) and est.half_width == pytest.approx(half)


def test_tail_diagnostic():
    q = np.array([1.0, 1.0, 1.0, 97.0])
    d = tail_diagnostics(np.log(q.sum()), np.log((q**2).sum()), np.log(q.max()), 4)
    assert d.ess == pytest.approx(100.0**2 / (97.0**2 + 3)) and d.max_share == pytest.approx(0.97)
    assert needs_robust(d)[0]
