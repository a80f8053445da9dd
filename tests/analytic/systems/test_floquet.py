"""Floquet at gamma = 0 for any system: eq. (8)'s own, DOP853, Liouville, RK4's order."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import analytic
from analytic import ParameterError
from analytic.systems import Harmonic, LinearSystem, floquet, mathieu
from tests.analytic.systems.test_hierarchy import coupled


@pytest.mark.parametrize(
    "point",
    [(0.005, 0.5, 0.1, 1.0), (0.005, 1.5, 0.8, 1.0), (0.02, 0.3, 0.9, 0.8), (0.01, 2.7, 0.4, 1.3)],
)
def test_eq8_through_the_general_path_equals_the_builtin_floquet(point):
    general = floquet(mathieu(*point, 0.0))
    builtin = analytic.floquet_growth_rate(*point, steps=general.steps)
    assert general.growth_rate == pytest.approx(float(builtin.growth_rate), abs=1e-10)
    np.testing.assert_allclose(
        np.sort(np.abs(general.multipliers)), np.sort(np.abs(builtin.multipliers)), rtol=1e-10
    )


def _dop853_monodromy(system):
    n = system.n
    T = 2 * np.pi / system.Omega

    def rhs(t, y):
        return (system.matrix(system.Omega * t) @ y.reshape(n, n)).ravel()

    sol = solve_ivp(rhs, (0.0, T), np.eye(n).ravel(), method="DOP853", rtol=1e-12, atol=1e-14)
    return sol.y[:, -1].reshape(n, n), T


@pytest.mark.parametrize(("Omega", "r"), [(1.7, 1.0), (0.5, -1.0), (1.1, 0.5)])
def test_coupled_oscillators_against_dop853(Omega, r):
    s = coupled(Omega, 0.0, 0.2, 0.2 * r)
    Phi, T = _dop853_monodromy(s)
    mu = np.linalg.eigvals(Phi)
    ours = floquet(s)
    assert ours.growth_rate == pytest.approx(2 * np.log(np.max(np.abs(mu))) / T, abs=1e-9)
    np.testing.assert_allclose(np.sort(np.abs(ours.multipliers)), np.sort(np.abs(mu)), rtol=1e-9)


def test_liouville_product_of_multipliers():
    # det Phi(T) = exp(int_0^T tr A) = exp(tr(A0) T): the harmonics' traces average out
    s = coupled(1.3, 0.0).with_values(
        harmonics=(Harmonic(2, np.diag([0.1, 0.0, -0.05, 0.02]), np.eye(4) * 0.03),)
    )
    r = floquet(s)
    T = 2 * np.pi / s.Omega
    log_det = np.sum(np.log(np.abs(r.multipliers))) + s.n * r.log_scale
    assert log_det == pytest.approx(np.trace(s.A0) * T, abs=1e-9)


def test_rk4_converges_at_fourth_order():
    s = coupled(1.7, 0.0)
    exact = floquet(s, steps=3200).growth_rate
    errors = [abs(floquet(s, steps=k).growth_rate - exact) for k in (100, 200)]
    # RK4: the error falls 16-fold per doubling; the band allows the next order's share
    assert 12.0 < errors[0] / errors[1] < 20.0


def test_renormalisation_keeps_a_huge_multiplier_finite():
    # x' = 130 x: the multiplier exp(260 pi) overflows float64.  RK4's own growth a step is
    # R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 (z = h 130 / Omega), so its rate is known exactly
    s = LinearSystem([[130.0]], (), 1.0, 0.0)
    steps = 2000
    r = floquet(s, steps=steps)
    z = 2 * np.pi / steps * 130.0
    R = 1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24
    assert r.log_scale > 700 and np.all(np.isfinite(r.multipliers))
    # 2000 renormalised steps, each rounding log|x| by ~eps: the rate is within ~2000 eps / 2 pi
    # absolute, 3e-16 relative, of steps log(R) / (2 pi / 2); rel = 1e-12 is rounding's, with room
    assert r.growth_rate == pytest.approx(steps * np.log(R) / np.pi, rel=1e-12)
    assert r.growth_rate == pytest.approx(260.0, rel=5e-4)  # 2 x 130, to RK4 error z^4 / 120


def test_floquet_needs_gamma_zero_and_sane_steps():
    with pytest.raises(ParameterError, match="Floquet needs gamma = 0"):
        floquet(mathieu(gamma=0.1))
    with pytest.raises(ParameterError, match="steps = 4 is outside"):
        floquet(mathieu(gamma=0.0), steps=4)
    with pytest.raises(ParameterError, match="must be a LinearSystem"):
        floquet("mathieu")
