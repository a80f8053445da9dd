"""Eq. (8) as a system, and the test of structure that picks eq. (8)'s solvers: the file and
the constructor reach the same numbers bit for bit; every departure from the form (a sine
term, a second harmonic, a third state, a changed entry, eq. 8's ranges) goes to the general
solvers, and says so."""

from pathlib import Path

import numpy as np
import pytest

from analytic import ParameterError, growth_rate
from analytic.systems import Harmonic, LinearSystem, mathieu, mathieu_form, read_family
from analytic.systems.mathieu import solver_form

EXAMPLES = Path(__file__).parents[3] / "sdesim" / "examples" / "systems"
POINT = (0.005, 0.5, 0.1, 1.0, 0.5)


def test_the_constructor_keeps_its_five_numbers_exactly():
    form = mathieu_form(mathieu(*POINT))
    assert form is not None and form.coefficients == POINT


@pytest.mark.parametrize("gamma", [0.5, 0.0])
def test_the_file_reaches_eq8s_solvers_and_numbers_bit_for_bit(gamma):
    system = read_family(EXAMPLES / "mathieu.toml").system(gamma=gamma)
    form = mathieu_form(system)
    assert form is not None and form.coefficients == (*POINT[:4], gamma)
    r = growth_rate(system)
    eq8 = growth_rate(*POINT[:4], gamma)
    assert r.form == "mathieu" and r.growth_rate == eq8.growth_rate
    assert r.as_dict()["form"] == "mathieu" and "form" not in eq8.as_dict()


def _with(system: LinearSystem, **changes) -> LinearSystem:
    return system.with_values(**changes)


def _departures() -> list[LinearSystem]:
    s = mathieu(*POINT)
    h = s.harmonics[0]
    a0 = s.A0.copy()
    a0[0, 0] = -1e-3
    return [
        _with(s, harmonics=(Harmonic(1, h.cos, [[0, 0], [1e-3, 0]]),)),  # a sine term
        _with(s, harmonics=(Harmonic(2, h.cos),)),  # the harmonic k = 2
        _with(s, harmonics=(h, Harmonic(2, h.cos))),  # two harmonics
        _with(s, A0=a0),  # damping on th too
        _with(s, A0=np.eye(3) * -0.01, harmonics=(), S=np.eye(3)),  # three states
        _with(s, A0=[[0.0, 1.0], [-0.25, -0.005]], harmonics=(Harmonic(1, [[0, 0], [-60, 0]]),)),
    ]


@pytest.mark.parametrize("i", range(6))
def test_every_departure_from_the_form_takes_the_general_solvers(i):
    system = _departures()[i]
    assert mathieu_form(system) is None
    assert growth_rate(system).form == "general"


def test_a_forced_general_variant_and_a_bad_variant():
    s = mathieu(*POINT)
    assert solver_form(s, "general") is None
    general, fast = growth_rate(s, form="general"), growth_rate(s)
    assert (general.form, fast.form) == ("general", "mathieu")
    assert general.growth_rate == pytest.approx(fast.growth_rate, abs=1e-12)
    with pytest.raises(ParameterError, match="form"):
        growth_rate(s, form="fast")
    with pytest.raises(ParameterError, match="not both"):
        growth_rate(s, 0.5)


@pytest.mark.parametrize("p", [2, 4, 6])
def test_moment_exponents_of_eq8s_form_are_eq8s_and_agree_with_the_general_hierarchy(p):
    from analytic import moment_exponent, moment_lyapunov_exponent

    s = mathieu(*POINT)
    fast, general = moment_exponent(s, p), moment_exponent(s, p, form="general")
    assert fast.growth_rate == moment_lyapunov_exponent(*POINT, p).growth_rate
    # two hierarchies built independently (eq. 8's banded one, the general Kronecker one)
    assert general.growth_rate == pytest.approx(fast.growth_rate, abs=1e-10)
    assert fast.converged and general.converged


def test_eq8s_family_builds_eq8s_systems_and_its_plane_is_eq8s():
    from analytic import critical_b, critical_curve, mathieu_family

    family = mathieu_family(gamma=0.3)
    assert family.system(omega=0.7, b=0.4) == mathieu(0.005, 0.7, 0.4, 1.0, 0.3)
    w = np.array([0.45, 0.5, 0.55])
    curve = critical_curve(family, "omega", w, "b", (0.0, 1.0))
    assert curve.form == "mathieu"
    np.testing.assert_array_equal(curve.y_crit, critical_b(0.005, w, 1.0, 0.3).b_crit)
    # the same family on another plane (Omega, b) is the general chart's
    assert critical_curve(family, "Omega", [1.0], "b", (0.0, 1.0)).form == "general"
