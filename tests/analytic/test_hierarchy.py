"""The moment hierarchy (21): against Floquet, the reference numbers of docs/hierarchy.md, convergence, invariance."""

import numpy as np
import pytest
from scipy.optimize import linear_sum_assignment

from analytic import (
    ParameterError,
    determinant_sign,
    floquet_growth_rate,
    hierarchy_growth_rate,
    hierarchy_matrix,
    spectral_abscissa,
)
from tests.conditioning import EPS, eigenvalue_rounding

# docs/hierarchy.md, checked by an independent script (eta = 0.005, Omega = 1, n = 15).
REFERENCE = [
    (0.0, 0.5, 0.1, +0.019994),  # the raw n = 15 abscissa; Floquet gives +0.019993
    (0.1, 0.5, 0.1, +0.017616),
    (0.5, 0.5, 0.1, -0.000171),
    (1.0, 1.0, 0.3, +0.005775),
]


@pytest.mark.parametrize("gamma,omega,b,expected", REFERENCE)
def test_design_reference_values(gamma, omega, b, expected):
    raw = float(spectral_abscissa(0.005, omega, b, 1.0, gamma, 15))
    assert raw == pytest.approx(expected, abs=6e-7)
    if gamma > 0:
        r = hierarchy_growth_rate(0.005, omega, b, 1.0, gamma)
        assert r.converged and r.growth_rate == pytest.approx(expected, abs=6e-7)


@pytest.mark.parametrize("omega", [0.3, 0.5, 0.8, 1.0, 1.3, 1.7])
@pytest.mark.parametrize("b", [0.05, 0.2, 0.5, 0.9])
def test_hierarchy_equals_floquet_at_gamma_zero(omega, b):
    h = hierarchy_growth_rate(0.005, omega, b, 1.0, 0.0)
    f = float(floquet_growth_rate(0.005, omega, b, 1.0).growth_rate)
    assert h.converged
    assert h.growth_rate == pytest.approx(f, abs=1e-7)


def test_spurious_edge_mode_is_detected_and_set_aside():
    # docs/hierarchy.md: every n gives +0.0574 here while Floquet gives -0.0050 (stable).
    for n in (4, 15, 30):
        assert float(spectral_abscissa(0.005, 1.5, 0.8, 1.0, 0.0, n)) == pytest.approx(
            0.0574, abs=2e-4
        )
    r = hierarchy_growth_rate(0.005, 1.5, 0.8, 1.0, 0.0)
    assert r.spurious and r.raw_growth_rate == pytest.approx(0.0574, abs=2e-4)
    f = float(floquet_growth_rate(0.005, 1.5, 0.8, 1.0).growth_rate)
    assert r.growth_rate == pytest.approx(f, abs=1e-8) and r.stable
    assert "truncation mode" in r.note


def test_small_gamma_spurious_mode_is_not_reported():
    # gamma = 0.01: the raw abscissa is +0.05 at n = 15; it settles at -0.004 (n = 60)
    assert float(spectral_abscissa(0.005, 1.5, 0.8, 1.0, 0.01, 15)) > 0.04
    r = hierarchy_growth_rate(0.005, 1.5, 0.8, 1.0, 0.01)
    big = hierarchy_growth_rate(0.005, 1.5, 0.8, 1.0, 0.01, truncation=60, adaptive=False)
    assert r.stable and r.converged
    assert r.growth_rate == pytest.approx(big.growth_rate, abs=1e-9)
    assert -0.0045 < r.growth_rate < -0.004


def test_spectral_convergence_in_n():
    # modes of order k are damped like k^2 gamma^2 / 2: the error falls faster than geometrically
    # until it meets rounding. Rounding: each abscissa within N eps kappa ||M||_2 of its exact
    # value (tests/conditioning.py), 2.4e-11 at n = 40 (||M|| = 205, the k^2 gamma^2 / 2 of the
    # top modes), 1.5e-12 at n = 15; seen about 1e-15 (4e-7 at n = 2, 4e-11 at n = 3).
    p = (0.005, 0.5, 0.3, 1.0, 0.5)
    exact = float(spectral_abscissa(*p, 40))
    rounding = eigenvalue_rounding(hierarchy_matrix(*p, 40), "real")[1]
    ns = (2, 3, 4, 5, 6, 15)
    errs = [abs(float(spectral_abscissa(*p, n)) - exact) for n in ns]
    floors = [rounding + eigenvalue_rounding(hierarchy_matrix(*p, n), "real")[1] for n in ns]
    steps = zip(errs[:4], errs[1:5], floors[1:5], strict=True)  # n = 2 -> 3, ..., 5 -> 6
    assert all(e2 <= max(0.5 * e1, floor) for e1, e2, floor in steps), (errs, floors)
    assert errs[-1] <= floors[-1], (errs, floors)  # n = 15 is converged: to rounding


@pytest.mark.parametrize("s", [0.5, 3.0])
def test_time_rescaling_invariance(s):
    # t -> s t maps (eta, omega, Omega, gamma^2) -> s (eta, omega, Omega, gamma^2), Lambda -> s Lambda
    p = (0.005, 0.6, 0.35, 1.0, 0.4)
    q = (s * p[0], s * p[1], p[2], s * p[3], np.sqrt(s) * p[4])
    assert hierarchy_growth_rate(*q).growth_rate == pytest.approx(
        s * hierarchy_growth_rate(*p).growth_rate, rel=1e-9
    )
    f0 = float(floquet_growth_rate(*p[:4]).growth_rate)
    assert float(floquet_growth_rate(*q[:4]).growth_rate) == pytest.approx(s * f0, rel=1e-9)


def test_real_form_has_the_papers_spectrum():
    # The real assembly is the paper's complex eq. (21) (u_k = m_k / 2^k) restricted to its real
    # subspace: the same eigenvalues, matched one to one.
    for args in [
        (0.005, 0.5, 0.1, 1.0, 0.1),
        (0.01, 1.3, 0.6, 0.7, 0.0),
        (0.02, 0.8, 0.4, 1.2, 1.3),
    ]:
        a = np.linalg.eigvals(hierarchy_matrix(*args, 6))
        c = np.linalg.eigvals(hierarchy_matrix(*args, 6, form="complex"))
        d = np.abs(a[:, None] - c[None, :])
        i, j = linear_sum_assignment(d)
        # each eigenvalue within N eps kappa ||M||_2 of exact (tests/conditioning.py): N = 39,
        # kappa <= 2.1, ||M||_2 <= 32 here, so 3e-13 a side; 1.2e-13 seen
        assert d[i, j].max() < 1e-10


def test_block_determinant_sign_matches_dense():
    rng = np.random.default_rng(1)
    P = 300
    args = [
        rng.uniform(0, 0.05, P),
        rng.uniform(0.05, 2, P),
        rng.uniform(0, 1, P),
        rng.uniform(0.5, 1.5, P),
        rng.uniform(0, 2, P),
    ]
    for n in (1, 3, 15):
        m = hierarchy_matrix(*args, n)
        # a sign, so equal if rounding cannot reach it: each computed determinant is that of a
        # matrix within c N eps ||M||_2 of M (backward-stable factorisations), and the sign of
        # det is constant on a ball of radius sigma_min around M; at these points sigma_min /
        # (N eps ||M||_2) >= 1.4e7, so no point lies within rounding of a stability boundary
        sv = np.linalg.svd(m, compute_uv=False)
        assert np.all(sv[:, -1] > 1e4 * m.shape[-1] * EPS * sv[:, 0])
        dense = np.linalg.slogdet(m)[0]
        assert np.array_equal(determinant_sign(*args, n), dense)


def test_truncation_must_be_positive():
    with pytest.raises(ParameterError, match="truncation"):
        hierarchy_growth_rate(0.005, 0.5, 0.1, 1.0, 0.5, truncation=0)
