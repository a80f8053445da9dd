"""The generator on degree-p monomials, against the chain rule and the Lyapunov operator."""

from math import comb

import numpy as np
import pytest

from analytic.systems.generator import generator_matrix, monomials, quadratic_weights


def _values(x, p):
    return np.array([np.prod(x ** np.array(a)) for a in monomials(len(x), p)])


@pytest.mark.parametrize(("n", "p"), [(1, 2), (2, 2), (3, 4), (4, 2), (2, 6)])
def test_monomials_are_all_distinct_and_of_degree_p(n, p):
    mons = monomials(n, p)
    assert len(mons) == len(set(mons)) == comb(n + p - 1, p)
    assert all(sum(a) == p and min(a) >= 0 for a in mons)


@pytest.mark.parametrize(("n", "p"), [(2, 2), (3, 4), (4, 2), (2, 6)])
def test_generator_is_the_chain_rule(n, p):
    # d/dt x^alpha along x' = G x is sum_i alpha_i x^alpha / x_i (G x)_i
    rng = np.random.default_rng(n * 10 + p)
    G = rng.standard_normal((n, n))
    x = rng.uniform(0.5, 1.5, n)
    want = [
        sum(a[i] * np.prod(x ** np.array(a)) / x[i] * (G @ x)[i] for i in range(n))
        for a in monomials(n, p)
    ]
    # each side is a sum of n products of p + 3 rounded factors: within (p + 2 n + 3) eps of the
    # sum of |terms| (seen: ~1 eps), and the sums cancel at most 6-fold at these seeds (|want| >=
    # 0.16 sum |terms|), so both are within 1e-13 relative; rtol = 1e-12 is rounding's, with room
    np.testing.assert_allclose(generator_matrix(G, p) @ _values(x, p), want, rtol=1e-12)


def test_degree_two_is_the_lyapunov_operator_on_symmetric_matrices():
    rng = np.random.default_rng(1)
    G = rng.standard_normal((4, 4))
    X = rng.standard_normal((4, 4))
    X = X + X.T
    index = [tuple(i for i in range(4) for _ in range(a[i])) for a in monomials(4, 2)]
    vec = np.array([X[i, j] for i, j in index])
    Y = G @ X + X @ G.T  # sums of 8 products: ~10 eps of the sum of |terms| a side (rtol 1e-12)
    np.testing.assert_allclose(
        generator_matrix(G, 2) @ vec, [Y[i, j] for i, j in index], rtol=1e-12
    )


def test_linear_in_G_and_stacks():
    rng = np.random.default_rng(2)
    G, H = rng.standard_normal((2, 3, 3))
    D = generator_matrix(np.stack([G, H, 2 * G - 3 * H]), 4)
    assert D.shape == (3, 15, 15)
    # D is linear in G with integer coefficients (entries O(10)): the two sides differ by a few
    # eps of 10 (up to 4e-15 seen); atol = 1e-12 is rounding's, with room
    np.testing.assert_allclose(D[2], 2 * D[0] - 3 * D[1], atol=1e-12)


def test_quadratic_weights_give_Q():
    rng = np.random.default_rng(3)
    S = rng.standard_normal((3, 3))
    S = S @ S.T + np.eye(3)
    x = rng.standard_normal(3)
    # two 6- and 9-term sums of the same quadratic form; S is positive definite, so they cancel
    # at most cond(S) = 14-fold: ~9 u 14 = 1.4e-14 relative a side at worst; rel = 1e-13 holds
    assert quadratic_weights(S) @ _values(x, 2) == pytest.approx(x @ S @ x, rel=1e-13)
