"""A scheme's exact discrete growth rate: the step matrix, the hierarchy limit, EM's bias."""

from __future__ import annotations

import numpy as np
import pytest

from analytic._validate import ParameterError
from sdesim.discrete import scheme_growth_rate, step_matrix

ETA = 0.005
# Hierarchy values, docs/hierarchy.md (n = 15 and n = 30 agree to 6 digits).
REFERENCE = [
    (0.0, 0.5, 0.1, 0.019994),
    (0.1, 0.5, 0.1, 0.017616),
    (0.5, 0.5, 0.1, -0.000171),
    (1.0, 1.0, 0.3, 0.005775),
]


def test_euler_step_matrix_is_the_closed_form():
    h, omega, b = 0.05, 0.7, 0.4
    psi = np.array([0.0, 1.0, 2.5])
    got = step_matrix("euler", ETA, omega, b, 1.0, 0.3, h, psi)
    want = np.array([[[1.0, h], [-h * omega**2 * (1 + b * np.cos(p)), 1 - ETA * h]] for p in psi])
    # the same few operations in a possibly other order: entries within ~4 eps relative (0 seen);
    # rtol = 1e-14 with atol = 1e-15 for the zero entries
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize(("gamma", "omega", "b", "ref"), REFERENCE)
def test_default_scheme_bias_is_far_below_eta(gamma, omega, b, ref):
    # The default step's own bias on Lambda at the default dt = 0.05: < 3e-5 (about 200x below
    # eta); the table's 6-digit rounding adds 5e-7.
    assert abs(scheme_growth_rate("default", ETA, omega, b, 1.0, gamma, 0.05) - ref) < 3e-5


@pytest.mark.parametrize(("gamma", "omega", "b", "ref"), REFERENCE)
def test_euler_bias_is_omega_squared_h(gamma, omega, b, ref):
    # EM multiplies the oscillator energy by 1 + omega^2 h^2 per step: a spurious rate
    # log(1 + omega^2 h^2) / h ~ omega^2 h (docs/schemes.md), proportional to h.
    hs = np.array([0.1, 0.05, 0.025])
    bias = np.array([scheme_growth_rate("euler", ETA, omega, b, 1.0, gamma, h) for h in hs]) - ref
    np.testing.assert_allclose(bias / (omega**2 * hs), 1.0, atol=0.03)
    slope = np.polyfit(np.log(hs), np.log(bias), 1)[0]
    assert abs(slope - 1.0) < 0.03


def test_milstein_has_no_discrete_recursion():
    with pytest.raises(ParameterError, match="milstein"):
        scheme_growth_rate("milstein", ETA, 0.5, 0.1, 1.0, 0.5, 0.05)


def test_truncation_converged():
    a = scheme_growth_rate("default", ETA, 1.0, 0.3, 1.0, 1.0, 0.05, modes=30)
    b = scheme_growth_rate("default", ETA, 1.0, 0.3, 1.0, 1.0, 0.05, modes=60)
    assert abs(a - b) < 1e-10


def test_yoshida4_recursion_at_gamma_0_is_floquet():
    # The fourth-order step's own rate at dt = 0.05 lies within 1e-8 of Floquet's exact rate.
    from analytic import floquet_growth_rate

    exact = floquet_growth_rate(ETA, 0.5, 0.1, 1.0).growth_rate
    assert abs(scheme_growth_rate("yoshida4", ETA, 0.5, 0.1, 1.0, 0.0, 0.05) - exact) < 1e-8
    assert scheme_growth_rate("default", ETA, 0.5, 0.1, 1.0, 0.0, 0.05) == scheme_growth_rate(
        "yoshida4", ETA, 0.5, 0.1, 1.0, 0.0, 0.05
    )


@pytest.mark.parametrize(
    ("gamma", "omega", "b"), [(1.0, 1.0, 0.3), (1.8, 0.3, 0.9), (2.0, 2.0, 0.2)]
)
def test_three_point_and_gaussian_noise_share_the_limit_at_order_two(gamma, omega, b):
    # The cheap noise changes the step's law, not its limit: the two exact rates differ by
    # O(h^2) (the three-point law matches the normal's moments through the fifth).
    hs = np.array([0.1, 0.05, 0.025])
    gap = np.array(
        [
            scheme_growth_rate("strang-3pt", ETA, omega, b, 0.8, gamma, h)
            - scheme_growth_rate("strang", ETA, omega, b, 0.8, gamma, h)
            for h in hs
        ]
    )
    slope = np.polyfit(np.log(hs), np.log(np.abs(gap)), 1)[0]
    assert slope > 1.8, (slope, gap)


def test_noise_law_enters_the_recursion():
    # Euler with three-point increments: its own rate differs from Euler with Gaussian ones
    # (the characteristic function replaces the Gaussian one), but only through the moments
    # beyond the fifth, an O(h^2) effect (3e-6 of the rate here; bound 1e-4),
    # and the rate itself is dominated by Euler's omega^2 h = 0.05.
    p = (ETA, 1.0, 0.3, 1.0, 1.0, 0.05)
    g = scheme_growth_rate("euler", *p, noise="gaussian")
    t = scheme_growth_rate("euler", *p, noise="three-point")
    assert g != t and abs(g - t) < 1e-4 * abs(g)
