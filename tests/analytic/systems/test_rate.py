"""growth_rate for any system: eq. (8)'s numbers, hierarchy against Floquet for every example,
the coupled oscillators' combination resonances, and the invariances."""

from pathlib import Path

import numpy as np
import pytest

from analytic import ParameterError, growth_rate
from analytic.systems import Harmonic, LinearSystem, mathieu, read_family
from tests.analytic.systems.test_hierarchy import REFERENCE, coupled

EXAMPLES = Path(__file__).parents[3] / "sdesim" / "examples" / "systems"
NAMES = ["mathieu", "mathieu_hill", "coupled_oscillators", "footbridge_two_modes"]


@pytest.mark.parametrize(("point", "quoted"), REFERENCE)
def test_eq8_through_the_general_path_equals_the_builtin_rate(point, quoted):
    general = growth_rate(mathieu(*point), form="general")
    builtin = growth_rate(*point)
    assert (general.form, builtin.form) == ("general", "mathieu")
    assert general.method == builtin.method
    assert general.growth_rate == pytest.approx(builtin.growth_rate, abs=1e-10)
    assert general.converged and builtin.converged


def test_as_dict_carries_the_contract_keys_and_the_system():
    r = growth_rate(mathieu())
    d = r.as_dict()
    assert list(d) == [
        "growth_rate",
        "stable",
        "method",
        "truncation",
        "converged",
        "note",
        "system",
        "form",
    ]
    assert d["system"] == mathieu().as_dict()
    assert (d["method"], d["truncation"], d["stable"]) == ("hierarchy", 15, True)
    f = growth_rate(mathieu(gamma=0.0)).as_dict()
    assert (f["method"], f["truncation"], f["stable"]) == ("floquet", None, False)
    assert "UNSTABLE; floquet" in growth_rate(mathieu(gamma=0.0)).format()


def test_method_choice_and_errors():
    with pytest.raises(ParameterError, match="method 'floquet' needs gamma = 0"):
        growth_rate(mathieu(gamma=0.1), method="floquet")
    with pytest.raises(ParameterError, match="method = 'averaged' is eq. \\(8\\)'s"):
        growth_rate(mathieu(), method="averaged", form="general")
    with pytest.raises(ParameterError, match="must be a LinearSystem"):
        growth_rate(mathieu().as_dict())
    h = growth_rate(mathieu(gamma=0.0), method="hierarchy")
    assert h.method == "hierarchy" and h.converged


@pytest.mark.parametrize("name", NAMES)
def test_hierarchy_equals_floquet_at_gamma_zero_for_every_example(name):
    s = read_family(EXAMPLES / f"{name}.toml").system(gamma=0.0)
    fl, hi = growth_rate(s), growth_rate(s, method="hierarchy")
    assert fl.converged and hi.converged
    # Hill's method and the monodromy matrix: the same rate, RK4's error (~1e-11) apart
    assert hi.growth_rate == pytest.approx(fl.growth_rate, abs=1e-9)


@pytest.mark.parametrize("name", ["mathieu_hill", "coupled_oscillators"])
def test_hierarchy_is_continuous_as_gamma_goes_to_zero(name):
    family = read_family(EXAMPLES / f"{name}.toml")
    at0 = growth_rate(family.system(gamma=0.0)).growth_rate
    d = [abs(growth_rate(family.system(gamma=g)).growth_rate - at0) for g in (0.03, 0.01)]
    # the phase noise enters as gamma^2 (the m^2 gamma^2 / 2 damping of mode m): a third of
    # gamma, a ninth of the gap (the band allows the next order)
    assert 7.0 < d[0] / d[1] < 11.0
    assert d[1] < 1e-4


@pytest.mark.parametrize(
    ("Omega", "r", "rate"),
    [(1.7, 1.0, 0.1126), (1.7, -1.0, -0.0100), (0.5, -1.0, 0.1122), (0.5, 1.0, -0.0100)],
)
def test_coupled_oscillators_floquet_and_the_sign_rule(Omega, r, rate):
    g = growth_rate(coupled(Omega, 0.0, 0.2, 0.2 * r))
    assert g.method == "floquet" and g.converged
    assert round(g.growth_rate, 4) == pytest.approx(rate, abs=1e-4)
    # first-order averaging (docs/systems.md): at the tongue's centre, with b12 b21 of the
    # sign that opens it, Lambda = -eta + sqrt(|b12 b21| / (w1 w2)) / 2 = 0.1131; elsewhere
    # the parametric term acts only at second order and Lambda stays near -eta
    opens = (Omega == 1.7) == (r > 0)
    first_order = -0.01 + np.sqrt(0.04 / (0.6 * 1.1)) / 2 if opens else -0.01
    assert g.growth_rate == pytest.approx(first_order, abs=2e-3)


@pytest.mark.parametrize(("Omega", "r", "rate"), [(1.7, 1.0, 0.11013), (0.5, -1.0, 0.10986)])
def test_coupled_oscillators_hierarchy_at_gamma_01(Omega, r, rate):
    g = growth_rate(coupled(Omega, 0.1, 0.2, 0.2 * r))
    assert g.method == "hierarchy" and g.converged
    assert round(g.growth_rate, 5) == pytest.approx(rate, abs=1e-5)


def _rescaled(s: LinearSystem, k: float) -> LinearSystem:
    """t -> t / k: every matrix, Omega and gamma^2 times k."""
    hs = tuple(Harmonic(h.k, k * h.cos, k * h.sin) for h in s.harmonics)
    return s.with_values(A0=k * s.A0, harmonics=hs, Omega=k * s.Omega, gamma=np.sqrt(k) * s.gamma)


def _transformed(s: LinearSystem, T: np.ndarray) -> LinearSystem:
    """x -> T x: A -> T A T^-1, and S -> T^-T S T^-1 so that Q is the same function."""
    Ti = np.linalg.inv(T)
    hs = tuple(Harmonic(h.k, T @ h.cos @ Ti, T @ h.sin @ Ti) for h in s.harmonics)
    return s.with_values(A0=T @ s.A0 @ Ti, harmonics=hs, S=Ti.T @ s.S @ Ti)


@pytest.mark.parametrize(
    ("system", "k"),
    [
        (read_family(EXAMPLES / "mathieu_hill.toml").system(), 2.5),
        (read_family(EXAMPLES / "mathieu_hill.toml").system(), 0.3),
        (coupled(1.7, 0.0), 2.5),
    ],
)
def test_time_rescaling_scales_the_rate(system, k):
    a, b = growth_rate(system), growth_rate(_rescaled(system, k))
    assert a.method == b.method
    assert b.growth_rate == pytest.approx(k * a.growth_rate, rel=1e-9, abs=1e-11)


@pytest.mark.parametrize(
    "system",
    [
        read_family(EXAMPLES / "mathieu_hill.toml").system(),
        coupled(0.5, 0.0, 0.2, -0.2),
        mathieu(0.005, 1.5, 0.8, 1.0, 0.0),  # with an edge mode for the hierarchy
    ],
)
def test_a_change_of_coordinates_leaves_the_rate(system):
    T = np.random.default_rng(system.n).standard_normal((system.n, system.n)) + 2 * np.eye(system.n)
    a, b = growth_rate(system), growth_rate(_transformed(system, T))
    assert b.growth_rate == pytest.approx(a.growth_rate, abs=1e-9)
    if system.gamma == 0:
        h = growth_rate(_transformed(system, T), method="hierarchy")
        assert h.converged and h.growth_rate == pytest.approx(a.growth_rate, abs=1e-9)
