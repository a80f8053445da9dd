"""The split step for any linear system: eq. (8)'s default step when the system is eq. (8),
weak order 2 where the kick does not square to zero, structural zeros that change nothing."""

from __future__ import annotations

import numpy as np
import pytest

from analytic import growth_rate, hierarchy_growth_rate
from analytic._validate import ParameterError
from analytic.systems import Harmonic, LinearSystem, mathieu
from sdesim.discrete import scheme_growth_rate, system_scheme_growth_rate
from sdesim.systems import resolve_system, system_points
from tests.conditioning import recursion_rate_rounding


@pytest.mark.parametrize(
    "point", [(0.005, 0.5, 0.1, 1.0, 0.5), (0.005, 1.5, 0.8, 1.0, 0.1), (0.02, 0.3, 0.9, 0.8, 1.8)]
)
def test_eq8_as_a_system_has_the_default_steps_exact_rate(point):
    # K^2 = 0 for eq. (8), so the system's step is the rotor step of sdesim.schemes; their exact
    # discrete rates (independent constructions: closed-form flow vs expm, 2x2 vs n-dim
    # recursion) agree to rounding: to the sum of the two rates' rounding bounds, each from the
    # condition of its recursion matrix's spectral radius (tests/conditioning.py; 4e-12 to
    # 1e-11 at these points, against differences of 4e-15 to 1e-13 seen)
    general = lambda: system_scheme_growth_rate(mathieu(*point), 0.05, form="general")  # noqa: E731
    a, da = recursion_rate_rounding(general, 0.05)
    b, db = recursion_rate_rounding(lambda: scheme_growth_rate("default", *point, 0.05), 0.05)
    assert abs(a - b) <= da + db, (a - b, da + db)


def _parametric_damping(gamma: float) -> LinearSystem:
    """An oscillator whose stiffness and damping both pulse with the phase: A_1 acts on th' as
    well, so K^2 != 0 (a mechanical system's stiffness kick alone squares to zero)."""
    w2, eta, b, c = 0.25, 0.005, 0.2, 0.1
    a1 = np.array([[0.0, 0.0], [-w2 * b, -c]])
    return LinearSystem([[0.0, 1.0], [-w2, -eta]], (Harmonic(1, a1),), Omega=1.0, gamma=gamma)


def test_weak_order_two_where_the_kick_squares_to_non_zero():
    # the Taylor kick I + (h/2) K + (h/2)^2 K^2 / 2 must leave an O(h^2) bias against the
    # hierarchy where K^2 != 0 (slope of log|bias| in log h near 2; 1.8-2.3 allows the next
    # order's share at h = 0.1); without the K^2 term the slope would be 1
    system = _parametric_damping(0.3)
    assert system_points(system).structure.square  # K^2 has non-zero entries here
    exact = growth_rate(system, truncation=20).growth_rate
    hs = np.array([0.1, 0.05, 0.025])
    bias = np.array([system_scheme_growth_rate(system, h, modes=20) for h in hs]) - exact
    slope = np.polyfit(np.log(hs), np.log(np.abs(bias)), 1)[0]
    assert 1.8 < slope < 2.3, (slope, bias)


def test_a_zero_harmonic_changes_nothing():
    # a harmonic that is zero everywhere is a structural zero: same shape of step, same rate
    base = mathieu(0.005, 0.5, 0.1, 1.0, 0.5)
    padded = base.with_values(
        harmonics=base.harmonics + (Harmonic(3, np.zeros((2, 2))),), parameters={}
    )
    a, b = system_points(base).structure, system_points(padded).structure
    assert a.kick == b.kick and a.square == b.square == ()
    # Not bit for bit: the zero harmonic raises the phase degree, so S(psi) is sampled on 64
    # angles instead of 32 and its Fourier coefficients (the spurious ones rounding-sized) come
    # from other operations; the recursion matrices differ by ~20 eps in norm. The spectral
    # radius rho moves by at most kappa ||dM|| (kappa = 2.1, the condition of the top eigenvalue
    # of the 183 x 183 recursion matrix, separated from the next by 1.3e-4), and the rate
    # log(rho) / dt by that over rho dt: each rate is within N eps kappa ||M|| / (rho dt) = 1.8e-12
    # of exact (tests/conditioning.py). Seen: under 1e-13 on AVX-512, 1.42e-13 on AVX2.
    ra, da = recursion_rate_rounding(lambda: system_scheme_growth_rate(base, 0.05), 0.05)
    rb, db = recursion_rate_rounding(lambda: system_scheme_growth_rate(padded, 0.05), 0.05)
    assert abs(ra - rb) <= da + db, (ra - rb, da + db)


def test_the_recursion_approaches_the_hierarchy_for_eq8():
    p = (0.005, 0.5, 0.1, 1.0, 0.5)
    ref = hierarchy_growth_rate(*p).growth_rate
    assert abs(system_scheme_growth_rate(mathieu(*p), 0.05, form="general") - ref) < 3e-5


@pytest.mark.parametrize(
    ("scheme", "noise", "gamma", "variant"),
    [
        ("default", "auto", 0.5, "strang-3pt"),
        ("default", "gaussian", 0.5, "strang"),
        ("strang", "auto", 0.5, "strang"),
        ("default", "auto", 0.0, "strang-det"),
    ],
)
def test_variants(scheme, noise, gamma, variant):
    shape = system_points(mathieu()).structure
    sch, law = resolve_system(scheme, noise, gamma, shape)
    assert sch.name == variant and (law is None) == (gamma == 0.0)


@pytest.mark.parametrize(
    ("scheme", "noise", "match"),
    [
        ("euler", "auto", "scheme = 'euler' is not allowed for a system"),
        ("strang-3pt", "gaussian", "noise = 'gaussian' is not allowed"),
        ("strang", "three-point", "noise = 'three-point' is not allowed"),
        ("default", "pink", "noise = 'pink'"),
    ],
)
def test_bad_variants_name_themselves(scheme, noise, match):
    shape = system_points(mathieu()).structure
    with pytest.raises(ParameterError, match=match):
        resolve_system(scheme, noise, 0.5, shape)


def test_systems_of_different_dimensions_do_not_share_a_run():
    two = mathieu()
    four = LinearSystem(np.diag([-0.1, -0.2, -0.3, -0.4]), (), Omega=1.0, gamma=0.1)
    with pytest.raises(ParameterError, match="systems\\[1\\] has n = 4"):
        system_points([two, four])
