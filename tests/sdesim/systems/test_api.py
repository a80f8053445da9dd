"""Monte Carlo of any linear system: eq. (8) through the general path equals the built-in
one; the coupled oscillators' and the footbridge's rates within their intervals; chunk
invariance; bad input."""

from __future__ import annotations

import numpy as np
import pytest

from analytic import growth_rate
from analytic._validate import ParameterError
from analytic.systems import mathieu, read_family
from sdesim import simulate, simulate_batch
from sdesim.discrete import system_scheme_growth_rate
from tests.conditioning import path_rounding, slope_rounding

QUICK = dict(progress=False, estimator="plain")


def test_eq8_through_the_general_path_is_the_built_in_run():
    # the same paths (same seed, same three-point noise), the same step written twice (the
    # system's expm flow, the rotor's closed form): the curves agree to the steps' rounding
    # carried over 2000 steps, path_rounding = 4e-11 (9e-16 seen), the rates to the slope of
    # that over the window (tests/conditioning.py), and the intervals coincide
    p = (0.005, 0.5, 0.1, 1.0, 0.5)
    r = simulate(mathieu(*p), paths=512, t_end=100.0, seed=3, form="general", **QUICK)
    q = simulate(*p, paths=512, t_end=100.0, seed=3, **QUICK)
    assert r.system["form"] == "general"
    curve = path_rounding(round(100.0 / 0.05))
    window = r.estimate.window[1] - r.estimate.window[0]
    np.testing.assert_allclose(r.log_mean_q, q.log_mean_q, rtol=0, atol=curve)
    assert abs(r.growth_rate - q.growth_rate) <= slope_rounding(curve, window)
    assert r.variant == q.variant == "strang-3pt"
    assert r.system["dimension"] == 2 and r.params["omega"] == 0.5


def test_eq8s_form_runs_on_eq8s_own_step_bit_for_bit():
    # the structure picks the rotor step: the run is simulate's own, every saved value equal;
    # a system of the same form but another Q (S) keeps the general step, whose log E[Q]
    # differs from eq. (8)'s by the forms' ratio
    p = (0.005, 0.5, 0.1, 1.0, 0.5)
    r = simulate(mathieu(*p), paths=256, t_end=50.0, seed=3, **QUICK)
    q = simulate(*p, paths=256, t_end=50.0, seed=3, **QUICK)
    assert r.system["form"] == "mathieu" and np.array_equal(r.log_mean_q, q.log_mean_q)
    assert r.growth_rate == q.growth_rate and r.params == dict(
        zip("eta omega b Omega gamma".split(), p, strict=True)
    )
    other = simulate(mathieu(*p).with_values(S=np.eye(2)), paths=256, t_end=50.0, **QUICK)
    assert other.system["form"] == "general"
    assert not np.allclose(other.log_mean_q, q.log_mean_q, atol=1e-3)


@pytest.mark.parametrize(
    ("omega_big", "r", "gamma"), [(1.7, 1.0, 0.1), (0.5, -1.0, 0.1), (1.7, -1.0, 0.3)]
)
def test_coupled_oscillators_hold_their_exact_discrete_rate(omega_big, r, gamma):
    # sum (Omega = w1 + w2, b12 b21 > 0) and difference (Omega = w2 - w1, b12 b21 < 0)
    # combination resonances, and a stable case: the interval holds the scheme's own exact
    # rate (1 - 0.05 chance to miss each), which lies within 2e-4 of the hierarchy's
    fam = read_family("sdesim/examples/systems/coupled_oscillators.toml")
    system = fam.system(Omega=omega_big, r=r, gamma=gamma)
    res = simulate(system, paths=2048, t_end=300.0, seed=1, **QUICK)
    exact = system_scheme_growth_rate(system, 0.05, modes=20)
    assert res.ci95[0] < exact < res.ci95[1], (res.ci95, exact)
    assert abs(exact - growth_rate(system, truncation=20).growth_rate) < 2e-4


def test_the_four_state_footbridge_holds_its_exact_rate():
    fam = read_family("sdesim/examples/systems/footbridge_two_modes.toml")
    system = fam.system(N=60.0)
    res = simulate(system, paths=1024, t_end=150.0, dt=0.02, seed=2, **QUICK)
    exact = system_scheme_growth_rate(system, 0.02, modes=16)
    assert res.ci95[0] < exact < res.ci95[1], (res.ci95, exact)


def test_chunks_do_not_change_a_systems_run():
    system = read_family("sdesim/examples/systems/coupled_oscillators.toml").system()
    kw = dict(paths=1024, t_end=20.0, seed=5, **QUICK)
    a = simulate(system, chunk=256, **kw)
    b = simulate(system, chunk=1024, **kw)
    # exact by construction: the same paths by the same operations, and the sums over paths
    # are pairwise adds in a fixed order whatever the chunk (sdesim.driver.programs)
    np.testing.assert_array_equal(a.log_mean_q, b.log_mean_q)


def test_systems_with_their_own_seeds_are_their_single_runs():
    system = mathieu(0.005, 0.5, 0.1, 1.0, 0.5)
    kw = dict(paths=256, t_end=30.0, **QUICK)
    batch = simulate_batch([system, system], seed=[4, 9], **kw)
    one = simulate(system, seed=9, **kw)
    # exact by construction: a point's paths and their fixed-order sums do not see the others
    np.testing.assert_array_equal(batch[1].log_mean_q, one.log_mean_q)


def test_gamma_zero_runs_without_noise_and_holds_floquet():
    from analytic.systems import floquet

    system = read_family("sdesim/examples/systems/coupled_oscillators.toml").system(gamma=0.0)
    res = simulate(system, paths=64, t_end=200.0, **QUICK)
    assert res.variant == "strang-det" and res.noise == "none"
    ref = float(floquet(system).growth_rate)
    assert res.ci95[0] < ref < res.ci95[1], (res.ci95, ref)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        (dict(x0=(1.0, 0.0, 0.0)), "x0 has 3 values"),
        (dict(x0=(0.0, 0.0)), "x0 = 0"),
        (dict(scheme="yoshida4"), "scheme = 'yoshida4' is not allowed for a system"),
        (dict(dt=2.0), "dt = 2 is too coarse"),
    ],
)
def test_bad_input_names_itself(kw, match):
    with pytest.raises(ParameterError, match=match):
        simulate(mathieu(), paths=64, t_end=10.0, **{**QUICK, **kw})


def test_a_system_or_eq8s_five_numbers_and_nothing_else():
    with pytest.raises(ParameterError, match="must be a LinearSystem"):
        simulate((0.005, 0.5, 0.1, 1.0, 0.5), paths=64, t_end=10.0)
    with pytest.raises(ParameterError, match="not both"):
        simulate(mathieu(), 0.5, paths=64, t_end=10.0)
    with pytest.raises(ParameterError, match="eq. \\(8\\)'s; a system's run is homogeneous"):
        simulate(mathieu(), forced=True, eps3=1.0, paths=64, t_end=10.0)
    with pytest.raises(ParameterError, match="x0 = 0"):
        simulate(0.005, 0.5, 0.1, 1.0, 0.5, x0=(0.0, 0.0), paths=64, t_end=10.0)
