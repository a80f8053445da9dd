"""A mode under balancing walkers (analytic.bridge.macdonald_crowd): eq. (W4) against a deck
and its walkers simulated together, the critical crowd as the root of the damping, and the
contrary cases where there is none."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from analytic import ParameterError
from analytic.bridge.crowd import arup_critical_pedestrians
from analytic.bridge.macdonald import Normal, Walker, WalkerPopulation, population_force
from analytic.bridge.macdonald_crowd import (
    MacdonaldMode,
    macdonald_critical_pedestrians,
    population_from_table,
)

ALIKE = WalkerPopulation(
    mass_kg=Normal(76.9), pendulum_length_m=Normal(1.17), gait_frequency_hz=Normal(0.9)
)


def _coupled_growth_rate(f0, zeta, M, n, walker, t_end, per_step=50, seed=1):
    """The deck's growth rate [1/s] with ``n`` walkers standing at its antinode, deck and
    walkers integrated together (eqs. W1-W2 with b_min = 0, feet moved at each walker's own
    step times, spread at random over a step): the exact flow of the linear system between
    foot moves, expm of its matrix, with the feet as constant states."""
    w, T, m = walker.pendulum_rad_s, walker.step_time_s, walker.mass_kg
    K, c = M * (2 * math.pi * f0) ** 2, 2 * zeta * 2 * math.pi * f0 * M
    A = np.zeros((2 + 3 * n, 2 + 3 * n))  # x, x', y_i, y_i', u_i
    A[0, 1] = 1.0
    A[1, :2] = -K / M, -c / M
    A[1, 2 : 2 + n], A[1, 2 + 2 * n :] = -m * w**2 / M, m * w**2 / M  # the feet's push
    for i in range(n):
        A[2 + i, 2 + n + i] = 1.0
        A[2 + n + i] = -A[1]  # y'' = w^2 (y - u) - x''
        A[2 + n + i, 2 + i] += w**2
        A[2 + n + i, 2 + 2 * n + i] -= w**2
    dt = T / per_step
    flow = expm(A * dt)
    z = np.zeros(2 + 3 * n)
    z[0] = 0.01
    offsets = np.random.default_rng(seed).integers(0, per_step, n)
    xs = np.empty(int(t_end / dt))
    for k in range(xs.size):
        z = flow @ z
        due = np.nonzero((k + 1 - offsets) % per_step == 0)[0]
        z[2 + 2 * n + due] = z[2 + due] + z[2 + n + due] / w  # Hof's law, relative velocity
        xs[k] = z[0]
    t = dt * np.arange(1, xs.size + 1)
    peak = np.nonzero((xs[1:-1] > xs[:-2]) & (xs[1:-1] >= xs[2:]))[0] + 1
    late = peak[t[peak] > t_end / 3]
    return float(np.polyfit(t[late], np.log(xs[late]), 1)[0])


@pytest.mark.parametrize("zeta", [0.0005, 0.003])
def test_eq_w4_is_the_deck_simulated_with_its_walkers(zeta):
    # 20 walkers on a 200 t mode: the walkers' mass is 0.8 % of the mode's, and eq. (W4),
    # averaged and first order in that ratio, should hold to about 1 % of the rate
    mode = MacdonaldMode(1.03, zeta, 200000.0, participation=1.0, population=ALIKE)
    got = _coupled_growth_rate(1.03, zeta, 200000.0, 20, Walker(), t_end=600.0)
    predicted = -mode.effective_eta(20) / 2
    assert got == pytest.approx(predicted, rel=0.02)
    assert np.sign(got) == (1 if zeta == 0.0005 else -1)  # one grows, one decays


def test_the_critical_crowd_is_where_the_damping_of_w4_vanishes():
    mode = MacdonaldMode(1.0297, 0.00752, 113000.0)
    crowd = mode.critical_crowd()
    n = crowd.critical_pedestrians
    assert mode.damping_n_s_m(n) == pytest.approx(0.0, abs=1e-6 * 2 * 0.00752 * 6.47 * 113000)
    assert mode.effective_eta(n) == pytest.approx(0.0, abs=1e-9)
    assert mode.effective_eta(0.9 * n) > 0 > mode.effective_eta(1.1 * n)
    # it is Arup's formula with k = -c_p taken at the mode's frequency under that crowd
    k = -crowd.force.damping_n_s_m
    assert n == pytest.approx(arup_critical_pedestrians(1.0297, 0.00752, 113000.0, k), rel=1e-6)
    assert crowd.frequency_hz == pytest.approx(mode.effective_frequency_hz(n), rel=1e-12)
    # exact by construction: the function returns this mode's critical_crowd() root
    assert macdonald_critical_pedestrians(1.0297, 0.00752, 113000.0) == n


def test_the_added_mass_moves_the_frequency_it_is_taken_at():
    mode = MacdonaldMode(1.0, 0.01, 50000.0)
    n = 300.0
    f = mode.effective_frequency_hz(n)
    mp = population_force(f).added_mass_kg
    assert f == pytest.approx(1.0 * math.sqrt(50000.0 / (50000.0 + 0.5 * n * mp)), rel=1e-10)
    assert mp < 0 and f > 1.0  # at 1 Hz the walkers lighten the mode


def test_where_the_walkers_damp_the_mode_there_is_no_critical_crowd():
    stiff = MacdonaldMode(2.5, 0.005, 100000.0).critical_crowd()
    assert stiff.critical_pedestrians == math.inf
    assert "add damping" in stiff.reason
    assert stiff.as_dict()["critical_pedestrians"] is None
    heavy = MacdonaldMode(1.03, 0.5, 100000.0).critical_crowd()  # a damped mode
    assert heavy.critical_pedestrians == math.inf and "outlasts" in heavy.reason


def test_walker_laws_from_a_file_table():
    pop = population_from_table({"gait_frequency_hz": 1.0, "gait_frequency_sd_hz": 0.08})
    assert (pop.gait_frequency_hz.mean, pop.gait_frequency_hz.sd) == (1.0, 0.08)
    assert "walkers.gait_frequency_hz" in pop.gait_frequency_hz.source
    assert pop.mass_kg.mean == 76.9  # a default, with its own source
    with pytest.raises(ParameterError, match=r"walkers\.mass_kg"):
        population_from_table({"mass_kg": -70.0})
    with pytest.raises(ParameterError, match="pedestrians"):
        MacdonaldMode(1.0, 0.01, 1e5).damping_n_s_m(-1.0)


def test_crowd_coefficients_of_identical_walkers_are_eq_w4s():
    from analytic.bridge.macdonald import walker_force
    from analytic.bridge.macdonald_crowd import crowd_coefficients

    # 3 crowds of 40 identical walkers, each at phi^2 = 1/2: the sums are eq. (W4)'s p N c_p
    n, walker = 40, Walker()
    phi2 = np.full((3, n), 0.5)
    same = np.full((3, n), 1.0)
    c, mp, f = crowd_coefficients(
        1.03, 113e3, phi2, 76.9 * same, 1.17 * same, 0.9 * same, 0.0, walker.g_m_s2
    )
    mode = MacdonaldMode(1.03, 0.0075, 113e3, 0.5, ALIKE)
    assert f == pytest.approx(mode.effective_frequency_hz(n), rel=1e-10)
    one = walker_force(float(f[0]), walker)
    assert c[0, 0] == pytest.approx(one.damping_n_s_m, rel=1e-10)
    assert mp[0, 0] == pytest.approx(one.added_mass_kg, rel=1e-10)


def test_a_walkers_table_with_an_unknown_key_is_refused():
    with pytest.raises(ParameterError, match="walkers.mass"):
        population_from_table({"mass": 70.0})
    with pytest.raises(ParameterError, match="walkers.absolute_share"):
        population_from_table({"absolute_share": 2.0})
