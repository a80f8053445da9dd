"""The almost-sure boundary lambda = 0 on the (omega, b) plane: never below the mean-square
one (lambda <= Lambda(2) / 2, Lambda convex with Lambda(0) = 0), a true sign change of the
settled eigenproblem's lambda, Floquet's curve at gamma = 0, and a 2-D system file's plane
the same as eq. (8)'s."""

import numpy as np
import pytest

from analytic import critical_b, critical_curve, lyapunov_exponent
from analytic._validate import ParameterError
from analytic.almost_sure_plane import (
    eq8_almost_sure,
    eq8_almost_sure_least,
    system_almost_sure,
)
from analytic.systems import read_family

ETA, OMEGA = 0.005, 1.0
W = np.array([0.3, 0.45, 0.5, 0.55, 0.8, 1.2, 1.9])


@pytest.mark.parametrize("gamma", [0.5, 0.2])
def test_almost_sure_boundary_at_or_above_the_mean_square_one(gamma):
    ms = critical_b(ETA, W, OMEGA, gamma)
    a = eq8_almost_sure(ETA, OMEGA, gamma, ms)
    # wherever the window holds an almost-sure loss it holds a mean-square one below it
    assert np.all(ms.found[a.found])
    assert np.all(a.y_crit[a.found] >= ms.b_crit[a.found]), (a.y_crit, ms.b_crit)
    assert a.confirmed.all() and a.found.any()


def test_root_is_a_sign_change_of_the_settled_lambda():
    # the independent reference: analytic.lyapunov_exponent, settled in the truncation on its
    # own, just below and just above each root (1e-4 relative: the chart's xtol is 1e-6 of b)
    ms = critical_b(ETA, W[[0, 2, 5]], OMEGA, 0.5)
    a = eq8_almost_sure(ETA, OMEGA, 0.5, ms)
    for w, b in zip(a.x_values, a.y_crit, strict=True):
        lo = lyapunov_exponent((ETA, w, b * (1 - 1e-4), OMEGA, 0.5)).lyapunov
        hi = lyapunov_exponent((ETA, w, b * (1 + 1e-4), OMEGA, 0.5)).lyapunov
        assert lo < 0.0 < hi, (w, b, lo, hi)


def test_gamma_zero_both_criteria_are_floquets():
    ms = critical_b(ETA, W[:3], OMEGA, 0.0)
    a = eq8_almost_sure(ETA, OMEGA, 0.0, ms)
    assert a.method == "floquet"
    np.testing.assert_array_equal(a.y_crit[a.found], ms.b_crit[ms.found])


def test_least_almost_sure_depth_is_at_or_above_b_min():
    ms = critical_b(ETA, np.linspace(0.4, 0.6, 21), OMEGA, 0.5)
    least = eq8_almost_sure_least(ETA, OMEGA, 0.5, ms)
    assert least.y_min is not None and not least.at_edge
    assert least.y_min >= float(np.nanmin(ms.b_crit))
    lo = lyapunov_exponent((ETA, least.x_at, least.y_min * (1 - 1e-4), OMEGA, 0.5)).lyapunov
    hi = lyapunov_exponent((ETA, least.x_at, least.y_min * (1 + 1e-4), OMEGA, 0.5)).lyapunov
    assert lo < 0.0 < hi


def test_system_file_plane_matches_eq8():
    fam = read_family("sdesim/examples/systems/mathieu.toml")
    ms = critical_curve(fam, "w1", W[[1, 4]], "b", (0.0, 1.0))
    a = system_almost_sure(fam, ms)
    ref = eq8_almost_sure(ETA, OMEGA, 0.5, critical_b(ETA, W[[1, 4]], OMEGA, 0.5))
    np.testing.assert_allclose(a.y_crit, ref.y_crit, rtol=1e-5)


def test_n_above_2_is_refused():
    fam = read_family("sdesim/examples/systems/coupled_oscillators.toml")
    with pytest.raises(ParameterError, match="two-dimensional"):
        system_almost_sure(fam, type("C", (), {"x": "w1", "y": "b"})())
