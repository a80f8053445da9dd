"""Slopes over a window: exact on lines, harmonics regressed out, the window and its halves."""

from __future__ import annotations

import numpy as np
import pytest

from analytic import ParameterError
from sdesim.slopes import dominant_frequencies, halves, harmonics, least_squares_slope, window_mask

T = np.arange(401.0)


def test_slopes_of_many_curves_at_once_are_each_curves_own():
    y = np.stack([0.01 * T, -0.02 * T + 3.0, 0.005 * T + np.sin(0.3 * T)])
    mask = window_mask(T, None)
    both = least_squares_slope(T, y, mask, (0.3,))
    one = [least_squares_slope(T, row, mask, (0.3,)) for row in y]
    # the same pseudo-inverse (the same X) times a matrix or a vector: only the BLAS sum over
    # the 201 window points differs, within N eps sum |p_j y_j| = 2e-13 relative here; and a
    # zero-residual fit is exact to ~sqrt(N) kappa(X) eps |coef| = 8e-13 (kappa = 83, t centred)
    np.testing.assert_allclose(both, one, rtol=1e-12)
    assert both[:2] == pytest.approx([0.01, -0.02], abs=1e-12)


def test_an_oscillation_is_regressed_out_not_fitted_as_slope():
    # a window that is not a whole number of periods: without the regressor the sine leaks
    y = 0.004 * T + 0.5 * np.sin(0.7 * T + 0.3)
    mask = window_mask(T, (130.0, 400.0))
    assert abs(least_squares_slope(T, y, mask) - 0.004) > 1e-5
    # a zero-residual fit: exact to ~sqrt(N) kappa(X) eps |coef| (kappa(X) ~ 1e2 with t centred),
    # under 1e-12; 3e-17 seen
    assert least_squares_slope(T, y, mask, (0.7,)) == pytest.approx(0.004, abs=1e-12)
    # found from the residual when it is not given
    found = dominant_frequencies(T, y, mask, count=1)
    assert found[0] == pytest.approx(0.7, rel=1e-4)  # the periodogram peak, refined


def test_harmonics_only_at_gamma_zero():
    assert harmonics(1.5, 0.0) == (1.5, 3.0, 4.5) and harmonics(1.5, 0.1) == ()


def test_halves_share_the_middle_and_cover_the_window():
    mask = window_mask(T, None)
    first, second = halves(mask)
    assert (first | second).tolist() == mask.tolist() and (first & second).sum() == 1


def test_a_window_without_three_points_is_refused():
    with pytest.raises(ParameterError, match="window = .* holds 1 grid points"):
        window_mask(T, (10.2, 11.0))
