"""The p-th moment hierarchy of any system: eq. (8) through the general path equals the
built-in hierarchies, the real form equals the complex one, and E[Q(t)] grows at its rate."""

import numpy as np
import pytest

import analytic
from analytic import ParameterError
from analytic.systems import (
    Harmonic,
    LinearSystem,
    expected_Q,
    hierarchy_exponent,
    mathieu,
    moment_matrix,
)

# (eta, omega, b, Omega, gamma): docs/hierarchy.md's table and docs/systems.md's three points,
# with the rate to the digits quoted there; the last one holds a spurious edge mode at gamma = 0
REFERENCE = [
    (
        (0.005, 0.5, 0.1, 1.0, 0.0),
        0.019993,
    ),  # the table's Floquet value: its edge mode is set aside
    ((0.005, 0.5, 0.1, 1.0, 0.1), 0.017616),
    ((0.005, 0.5, 0.1, 1.0, 0.5), -0.000171),
    ((0.005, 1.0, 0.3, 1.0, 1.0), 0.005775),
    ((0.005, 0.5, 0.1, 1.0, 0.5), -0.000171403),
    ((0.005, 1.5, 0.8, 1.0, 0.1), 0.0396099),
    ((0.02, 0.3, 0.9, 0.8, 1.8), -0.0023560),
    ((0.005, 1.5, 0.8, 1.0, 0.0), -0.0050),
]


def coupled(Omega=1.7, gamma=0.1, b12=0.2, b21=0.2):
    w1, w2, eta = 0.6, 1.1, 0.01
    A0 = [[0, 0, 1, 0], [0, 0, 0, 1], [-(w1**2), 0, -eta, 0], [0, -(w2**2), 0, -eta]]
    A1 = np.zeros((4, 4))
    A1[2, 1], A1[3, 0] = -b12, -b21
    return LinearSystem(np.array(A0, float), (Harmonic(1, A1),), Omega, gamma)


@pytest.mark.parametrize(("point", "quoted"), REFERENCE)
def test_eq8_through_the_general_path_equals_eq21(point, quoted):
    general = hierarchy_exponent(mathieu(*point))
    builtin = analytic.hierarchy_growth_rate(*point)
    assert general.growth_rate == pytest.approx(builtin.growth_rate, abs=1e-10)
    assert (general.converged, general.spurious, general.truncation) == (
        builtin.converged,
        builtin.spurious,
        builtin.truncation,
    )
    digits = len(str(quoted).split(".")[1])
    assert round(general.growth_rate, digits) == pytest.approx(quoted, abs=10.0**-digits)


@pytest.mark.parametrize(
    ("point", "p"),
    [(REFERENCE[2][0], 4), (REFERENCE[5][0], 4), (REFERENCE[6][0], 4), (REFERENCE[5][0], 6)],
)
def test_pth_moment_of_eq8_equals_the_builtin_one(point, p):
    general = hierarchy_exponent(mathieu(*point), p)
    builtin = analytic.moment_lyapunov_exponent(*point, p)
    assert general.growth_rate == pytest.approx(builtin.growth_rate, abs=1e-10)
    assert general.converged and builtin.converged


def _complex_hierarchy(system, N):
    """DESIGN's vec form, built independently: n^2 unknowns a Fourier mode, M_m complex,
    L_A = I (x) A + A (x) I, couplings (L_Ak (M_{m+k} + M_{m-k}) / 2 + L_Bk (...) / 2i)."""
    n = system.n
    eye = np.eye(n)

    def L(A):
        return np.kron(eye, A) + np.kron(A, eye)

    size = n * n
    M = np.zeros(((2 * N + 1) * size,) * 2, dtype=complex)
    blk = lambda m: slice((m + N) * size, (m + N + 1) * size)  # noqa: E731
    for m in range(-N, N + 1):
        d = 1j * m * system.Omega - 0.5 * m * m * system.gamma**2
        M[blk(m), blk(m)] = L(system.A0) + d * np.eye(size)
        for h in system.harmonics:
            for j, sj in ((m + h.k, 1), (m - h.k, -1)):
                if -N <= j <= N:
                    M[blk(m), blk(j)] += L(h.cos) / 2 + sj * L(h.sin) / 2j
    return M


def test_real_form_spectrum_is_in_the_complex_vec_forms():
    s = coupled().with_values(
        harmonics=(Harmonic(1, coupled().harmonics[0].cos, np.diag([0, 0, 0.05, -0.03])),)
    )
    N = 4
    real = np.linalg.eigvals(moment_matrix(s, N))
    full = np.linalg.eigvals(_complex_hierarchy(s, N))
    gaps = np.min(np.abs(real[:, None] - full[None, :]), axis=1)
    assert gaps.max() < 1e-9
    assert real.size == 10 * (2 * N + 1)  # symmetric tensors: 10 of the 16 entries a mode


def test_expected_Q_grows_at_the_rate_whatever_S():
    s = mathieu(0.005, 0.5, 0.1, 1.0, 0.3)
    rate = hierarchy_exponent(s).growth_rate
    x0 = np.array([1.0, -0.3])
    S2 = np.array([[2.0, -0.7], [-0.7, 0.5]])
    t = np.array([0.0, 1500.0, 3000.0])
    q1 = expected_Q(s, t, x0)
    q2 = expected_Q(s.with_values(S=S2), t, x0)
    assert q1[0] == pytest.approx(x0 @ s.S @ x0) and q2[0] == pytest.approx(x0 @ S2 @ x0)
    for q in (q1, q2):  # the log-slope over [1500, 3000] is the rate (the gap decays by then)
        assert np.log(q[2] / q[1]) / 1500.0 == pytest.approx(rate, abs=2e-6)
    assert np.log(q1[2] / q2[2]) == pytest.approx(np.log(q1[1] / q2[1]), abs=1e-3)


def test_time_derivative_of_expected_Q_at_zero_is_the_generator():
    # d/dt E[Q] at t = 0 (uniform phase) = x0^T (A0^T S + S A0) x0: the harmonics average out
    s = coupled()
    x0 = np.array([0.3, -1.0, 0.5, 0.2])
    h = 1e-5
    q = expected_Q(s, [0.0, h], x0)
    want = x0 @ (s.A0.T @ s.S + s.S @ s.A0) @ x0
    assert (q[1] - q[0]) / h == pytest.approx(want, rel=1e-4)


def test_coupled_oscillators_hierarchy_numbers():
    # docs/systems.md: gamma = 0.1, sum type (b12 b21 > 0) at Omega = w1 + w2
    r = hierarchy_exponent(coupled(1.7, 0.1, 0.2, 0.2))
    assert r.converged and round(r.growth_rate, 5) == pytest.approx(0.11013, abs=1e-5)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        (dict(p=3), "even p only"),
        (dict(p=14), "p = 14 is outside"),
        (dict(p=0), "p = 0 is outside"),
        (dict(truncation=0), "truncation = 0"),
        (dict(truncation=400), "truncation = 400 is outside"),
    ],
)
def test_bad_arguments(kw, match):
    with pytest.raises(ParameterError, match=match):
        hierarchy_exponent(mathieu(), **kw)


def test_a_hierarchy_too_large_is_refused():
    big = LinearSystem(-np.eye(6), (), 1.0, 0.1)
    with pytest.raises(ParameterError, match="too large for n = 6"):
        hierarchy_exponent(big, 12)
    with pytest.raises(ParameterError, match="must be a LinearSystem"):
        hierarchy_exponent((0.005, 0.5, 0.1, 1.0, 0.5))
    with pytest.raises(ParameterError, match="x0"):
        expected_Q(mathieu(), [1.0], [1.0])
