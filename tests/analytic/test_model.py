"""The section model: eqs. (7), (9), the eps3 erratum, units and the designer's inverse."""

import math

import pytest

from analytic import ParameterError, SectionModel

BASE = dict(
    M=2000.0,
    I=800.0,
    L1=1.2,
    L2=2.0,
    theta0=1.1,
    C_L=50.0,
    N_p=500,
    m_ps=70.0,
    L=144.0,
    alpha=0.04,
    lam=0.5,
)


# The identities below are scalar Python float arithmetic, a dozen correctly rounded (or
# sub-ulp libm) operations of well-conditioned products and quotients: each side within ~10 eps
# (2e-15) relative of exact, on any CPU. The rel = 1e-14 and 1e-13 tolerances leave >= 5x over
# that worst case (and pytest.approx keeps its default abs = 1e-12 beside a rel, which decides
# for the small b and eps's here).


def test_b_is_eps2_over_eps1_and_omega_is_sqrt_eps1():
    m = SectionModel(**BASE)
    assert m.b == pytest.approx(m.eps2 / m.eps1, rel=1e-14)
    assert m.omega**2 == pytest.approx(m.eps1, rel=1e-14)


def test_eps3_erratum_is_the_forcing_amplitude_not_eps1():
    # Dividing eq. (5) by J: the forcing is lambda alpha g m_p L1 sin(theta0) / J, and the
    # parametric term is the same times c.  The printed eq. (7) repeats eps1 instead.
    m = SectionModel(**BASE)
    J = m.M * m.L1**2 * math.sin(m.theta0) ** 2 + m.I * (m.L1 / m.L2) ** 2 * math.cos(m.theta0) ** 2
    assert m.eps3 == pytest.approx(
        m.lam * m.alpha * m.g * m.m_p * m.L1 * math.sin(m.theta0) / J, rel=1e-14
    )
    assert m.eps2 == pytest.approx(m.eps3 * m.c, rel=1e-14)
    assert abs(m.eps3 - m.eps1) > 0.5 * m.eps1


def test_vertical_cables_are_a_simple_pendulum_with_no_parametric_term():
    m = SectionModel(**{**BASE, "theta0": math.pi / 2})
    assert m.omega**2 == pytest.approx(m.g / m.L1, rel=1e-12)
    assert m.b == pytest.approx(0.0, abs=1e-15)  # cos(pi / 2) = 6e-17 times O(1) factors


def test_b_eta_omega_do_not_change_when_every_mass_is_scaled():
    # b is dimensionless and eta, omega are rates: scaling all masses (M, I, C_L, m_ps) by k
    # leaves them unchanged; scaling all lengths by s scales omega by 1/sqrt(s) (pendulum).
    m = SectionModel(**BASE)
    k = 3.7
    mk = SectionModel(
        **{
            **BASE,
            "M": k * BASE["M"],
            "I": k * BASE["I"],
            "C_L": k * BASE["C_L"],
            "m_ps": k * BASE["m_ps"],
        }
    )
    for name in ("b", "eta", "omega", "eps3"):
        assert getattr(mk, name) == pytest.approx(getattr(m, name), rel=1e-13)
    s = 2.5
    ms = SectionModel(
        **{
            **BASE,
            "L1": s * BASE["L1"],
            "L2": s * BASE["L2"],
            "I": s**2 * BASE["I"],
            "L": s * BASE["L"],
            "C_L": BASE["C_L"] / s,
            "m_ps": s * BASE["m_ps"],
        }
    )
    assert ms.omega == pytest.approx(m.omega / math.sqrt(s), rel=1e-13)
    assert ms.b == pytest.approx(m.b, rel=1e-13)


def test_crowd_size_inverts_b_and_b_is_linear_in_the_crowd():
    m = SectionModel(**BASE)
    assert m.with_crowd(1000).b == pytest.approx(2 * m.b, rel=1e-13)
    n = m.crowd_size_for_b(0.05)
    assert m.with_crowd(n).b == pytest.approx(0.05, rel=1e-12)


@pytest.mark.parametrize(
    "field,value",
    [
        ("M", -1.0),
        ("theta0", 0.0),
        ("theta0", 2.0),
        ("lam", 1.5),
        ("L1", float("nan")),
        ("m_ps", 0.0),
    ],
)
def test_bad_inputs_name_the_parameter(field, value):
    with pytest.raises(ParameterError, match=field):
        SectionModel(**{**BASE, field: value})
