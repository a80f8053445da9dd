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


def _dense_reference_rate(scheme, eta, omega, b, Omega, gamma, dt, k_max=30):
    """The rate the slow way: the recursion's matrix block by block in a double loop, and the
    spectral radius from the complex solver on that matrix itself."""
    from sdesim.discrete import second_moment_map, step_maps
    from sdesim.schemes import Params, resolve

    sch, law = resolve(scheme, "auto", gamma)
    params = Params(*(np.array([float(p)]) for p in (eta, omega, b, Omega, gamma, 0.0)))
    degree = 2 * sch.phase_degree
    samples = 1 << (2 * degree + 1).bit_length()
    angles = 2 * np.pi * np.arange(samples) / samples
    s = second_moment_map(step_maps(sch, params, 2, dt, np.array([Omega]), angles))[0]
    js = np.arange(-degree, degree + 1)
    s_j = np.einsum("js,sab->jab", np.exp(-1j * np.outer(js, angles)), s) / samples
    a, phi = sch.eval_fraction, law.characteristic

    def f(m, tau):
        return np.exp(1j * m * Omega * tau) * phi(m * gamma * np.sqrt(tau))

    big = np.zeros((3 * (2 * k_max + 1),) * 2, dtype=complex)
    for row, k in enumerate(range(-k_max, k_max + 1)):
        for j, sj in zip(js, s_j, strict=True):
            if abs(k + j) <= k_max:
                col = k + j + k_max
                big[3 * row : 3 * row + 3, 3 * col : 3 * col + 3] += (
                    f(k, (1 - a) * dt) * f(k + j, a * dt) * sj
                )
    return float(np.log(np.max(np.abs(np.linalg.eigvals(big)))) / dt)


@pytest.mark.parametrize("scheme", ["default", "strang", "euler"])
@pytest.mark.parametrize(("gamma", "omega", "b"), [(0.1, 0.5, 0.1), (1.0, 1.0, 0.3)])
def test_the_real_form_gives_the_dense_complex_radius(scheme, gamma, omega, b):
    # the matrix built at once, its eigenvalues from its real similar form: the same radius
    # to rounding (log rho within 1e-13; 1e-14 seen), against the matrix built block by block
    # and solved as it stands
    dt = 0.05
    want = _dense_reference_rate(scheme, ETA, omega, b, 1.0, gamma, dt)
    got = scheme_growth_rate(scheme, ETA, omega, b, 1.0, gamma, dt)
    assert abs(got - want) * dt < 1e-13


def test_the_recursion_matrix_is_built_block_by_block():
    from sdesim.discrete import real_form, recursion_matrix
    from sdesim.schemes import resolve

    sch, law = resolve("default", "auto", 0.5)
    rng = np.random.default_rng(3)
    js = np.arange(-2, 3)
    s_j = rng.standard_normal((5, 3, 3)) + 1j * rng.standard_normal((5, 3, 3))
    s_j = (s_j + np.conj(s_j[::-1])) / 2  # the coefficients of a real map: S_-j = conj(S_j)
    big = recursion_matrix(s_j, js, sch, law, 0.9, 0.5, 0.05, 4)
    a, k = sch.eval_fraction, np.arange(-4, 5)

    def f(tau):
        return np.exp(1j * k * 0.9 * tau) * law.characteristic(k * 0.5 * np.sqrt(tau))

    # block (k, k + j) = f_k((1 - a) h) f_{k+j}(a h) S_j: here k = -3, j = 2
    want = f((1 - a) * 0.05)[1] * f(a * 0.05)[3] * s_j[4]
    np.testing.assert_allclose(big[3:6, 9:12], want, rtol=1e-14)
    assert np.all(big[0:3, 12:15] == 0)  # j = 4 is beyond the degree
    rho = np.max(np.abs(np.linalg.eigvals(big)))
    real = real_form(big, 3, 4)
    assert real.dtype == float and real.shape == big.shape
    assert np.max(np.abs(np.linalg.eigvals(real))) == pytest.approx(rho, rel=1e-13)
