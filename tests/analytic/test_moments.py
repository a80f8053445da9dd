"""The p-th moment hierarchy: p = 2 is eq. (21), gamma = 0 is Floquet, and Lambda(p) has the
shape every moment Lyapunov function has (convex, monotone chord)."""

import numpy as np
import pytest

from analytic import ParameterError, floquet_growth_rate, hierarchy_growth_rate
from analytic.moments import moment_lyapunov_exponent, pth_moment_matrix

POINTS = [
    (0.005, 0.5, 0.1, 1.0, 0.1),
    (0.005, 0.5, 0.1, 1.0, 0.5),
    (0.005, 1.5, 0.8, 1.0, 0.1),
    (0.005, 1.0, 0.3, 1.0, 1.0),
    (0.02, 0.3, 0.9, 0.8, 1.8),
    (0.01, 0.7, 0.5, 0.7, 1.5),
]


@pytest.mark.parametrize("point", POINTS)
def test_p2_is_the_mean_square_hierarchy(point):
    assert moment_lyapunov_exponent(*point, 2).growth_rate == pytest.approx(
        hierarchy_growth_rate(*point).growth_rate, abs=1e-8
    )


@pytest.mark.parametrize("point", POINTS)
def test_higher_moments_converge_and_are_convex(point):
    lam = {p: moment_lyapunov_exponent(*point, p) for p in (2, 4, 6)}
    assert all(r.converged for r in lam.values())
    l2, l4, l6 = (lam[p].growth_rate for p in (2, 4, 6))
    # convex through Lambda(0) = 0: the chord slopes Lambda(p) / p do not fall ...
    assert l2 / 2 <= l4 / 4 + 1e-12 <= l6 / 6 + 2e-12
    # ... and the second differences are non-negative
    assert (l4 - l2) >= l2 - 0.0 - 1e-12 and (l6 - l4) >= (l4 - l2) - 1e-12


def test_fourth_moment_grows_where_the_second_decays():
    point = (0.005, 0.5, 0.1, 1.0, 0.5)
    assert moment_lyapunov_exponent(*point, 2).growth_rate < 0
    assert moment_lyapunov_exponent(*point, 4).growth_rate > 0


@pytest.mark.parametrize("point", [(0.005, 0.5, 0.1, 1.0, 0.0), (0.005, 0.3, 0.05, 0.7, 0.0)])
def test_gamma_zero_is_p_times_the_floquet_exponent(point):
    fl = floquet_growth_rate(*point[:4]).growth_rate  # the mean-square rate, 2 mu
    for p in (2, 4, 6):
        assert moment_lyapunov_exponent(*point, p).growth_rate == pytest.approx(
            0.5 * p * fl, abs=1e-7
        )


def test_matrix_shape_and_the_undamped_free_oscillator():
    # b = 0, gamma = 0: E[Q^(p/2)] of a damped oscillator decays at p eta / 2 exactly
    M = pth_moment_matrix(0.01, 0.7, 0.0, 1.0, 0.0, 4, 3)
    assert M.shape == (5 * 7, 5 * 7)
    r = moment_lyapunov_exponent(0.01, 0.7, 0.0, 1.0, 0.3, 4)
    assert r.growth_rate == pytest.approx(-2 * 0.01, abs=1e-10)


@pytest.mark.parametrize("p", [3, 0, -2, 14])
def test_bad_p_names_itself(p):
    with pytest.raises(ParameterError, match=f"p = {p}"):
        moment_lyapunov_exponent(0.005, 0.5, 0.1, 1.0, 0.5, p)


def test_truncation_convergence_of_p4_with_n():
    point = (0.005, 1.5, 0.8, 1.0, 0.1)
    rates = [
        moment_lyapunov_exponent(*point, 4, n, adaptive=False).growth_rate for n in (15, 30, 60)
    ]
    assert np.ptp(rates) < 1e-6
