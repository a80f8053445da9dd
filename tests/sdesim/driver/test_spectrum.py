"""Lambda(p) by Monte Carlo against the p-th moment hierarchies, and its shape."""

import numpy as np
import pytest

from analytic.moments import moment_lyapunov_exponent
from sdesim.driver.spectrum import moment_spectrum

HEAVY = (0.005, 0.5, 0.1, 1.0, 0.5)  # Lambda(2) < 0 < Lambda(4)


@pytest.fixture(scope="module")
def heavy():
    return moment_spectrum(
        *HEAVY, p=(-1.0, -0.25, 0.0, 0.25, 1.0, 2.0, 4.0), paths=4096, progress=False
    )


def test_lambda_at_zero_is_zero(heavy):
    k = heavy.p.index(0.0)
    assert heavy.Lambda_mc[k] == 0.0 and heavy.Lambda_mc_ci95[k] == (0.0, 0.0)


def test_even_moments_inside_the_monte_carlo_interval(heavy):
    for p in (2.0, 4.0):
        k = heavy.p.index(p)
        lo, hi = heavy.Lambda_mc_ci95[k]
        assert heavy.analytic_method[k] == "hierarchy"
        assert lo <= heavy.Lambda[k] <= hi, (p, heavy.Lambda[k], (lo, hi))


def test_every_p_inside_the_monte_carlo_interval(heavy):
    """Issue 28: the analytic column for every p (the angle-phase eigenproblem off the even
    integers), and lambda analytically, each inside the Monte Carlo's interval."""
    for p in (-1.0, -0.25, 0.25, 1.0):
        k = heavy.p.index(p)
        lo, hi = heavy.Lambda_mc_ci95[k]
        assert heavy.analytic_method[k] == "angular"
        assert lo <= heavy.Lambda[k] <= hi, (p, heavy.Lambda[k], (lo, hi))
    lo, hi = heavy.lyapunov_ci95
    assert lo <= heavy.lyapunov_analytic <= hi
    assert 2.0 < heavy.stability_index < 4.0  # Lambda(2) < 0 < Lambda(4)


def test_the_slope_at_zero_is_the_almost_sure_exponent(heavy):
    # central difference of Lambda over p = +-0.25 against lambda, each with its interval
    (i, j) = heavy.p.index(-0.25), heavy.p.index(0.25)
    fd = (heavy.Lambda_mc[j] - heavy.Lambda_mc[i]) / 0.5
    half = lambda k: 0.5 * (heavy.Lambda_mc_ci95[k][1] - heavy.Lambda_mc_ci95[k][0])  # noqa: E731
    lo, hi = heavy.lyapunov_ci95
    assert abs(fd - heavy.lyapunov) <= (half(i) + half(j)) / 0.5 + 0.5 * (hi - lo)
    assert hi < 0  # almost every path decays here, while the fourth moment grows


def test_monte_carlo_lambda_is_convex_with_a_rising_chord(heavy):
    p = np.asarray(heavy.p)
    lam = np.asarray(heavy.Lambda_mc)
    half = np.asarray([0.5 * (b - a) for a, b in heavy.Lambda_mc_ci95])
    for k in range(1, len(p) - 1):
        # the value at p_k lies below the chord of its neighbours, within the intervals
        w = (p[k] - p[k - 1]) / (p[k + 1] - p[k - 1])
        chord = (1 - w) * lam[k - 1] + w * lam[k + 1]
        assert lam[k] <= chord + half[k] + (1 - w) * half[k - 1] + w * half[k + 1]
    nz = p != 0
    ratio = lam[nz] / p[nz]
    slack = half[nz] / np.abs(p[nz])
    assert np.all(np.diff(ratio) >= -(slack[1:] + slack[:-1]))


@pytest.mark.slow
@pytest.mark.parametrize(
    "point", [(0.005, 1.5, 0.8, 1.0, 0.1), (0.005, 1.0, 0.3, 1.0, 1.0), (0.02, 0.3, 0.9, 0.8, 1.8)]
)
def test_fourth_and_sixth_moment_hierarchies_within_the_interval(point):
    r = moment_spectrum(*point, p=(4.0, 6.0), paths=4096, progress=False)
    for k, p in enumerate(r.p):
        h = moment_lyapunov_exponent(*point, int(p))
        assert h.converged
        lo, hi = r.Lambda_mc_ci95[k]
        assert lo <= h.growth_rate <= hi, (p, h.growth_rate, (lo, hi), r.estimators[k])
