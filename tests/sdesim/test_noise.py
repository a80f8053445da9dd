"""Noise source: distribution of the increments, independence of grouping, coarsening."""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy import stats

from sdesim import noise


def test_increments_are_gaussian_with_the_fraction_variance():
    with jax.enable_x64(True):
        keys = jax.vmap(lambda i: noise.path_key(11, i))(jnp.arange(2000))
        dw = np.asarray(
            jax.vmap(lambda k: noise.increments(k, 3, 20, 0.05, (0.5, 0.5), jnp.float64))(keys)
        )
    z = dw.reshape(-1, 2) / math.sqrt(0.025)  # 40000 pairs
    assert stats.kstest(z[:, 0], "norm").pvalue > 1e-3
    assert stats.kstest(z[:, 1], "norm").pvalue > 1e-3
    # correlation of the two halves: |r| < 4 / sqrt(n)
    assert abs(np.corrcoef(z[:, 0], z[:, 1])[0, 1]) < 4 / math.sqrt(len(z))


def test_phase_is_uniform():
    with jax.enable_x64(True):
        keys = jax.vmap(lambda i: noise.path_key(5, i))(jnp.arange(20000))
        phi = np.asarray(jax.vmap(lambda k: noise.initial_phase(k, jnp.float64))(keys))
    assert stats.kstest(phi / (2 * math.pi), "uniform").pvalue > 1e-3


def test_a_path_depends_on_its_global_index_only():
    with jax.enable_x64(True):
        idx = jnp.arange(100, 164)
        a = jax.vmap(
            lambda i: noise.increments(noise.path_key(0, i), 2, 8, 0.1, (1.0,), jnp.float64)
        )(idx)
        b = noise.increments(noise.path_key(0, 130), 2, 8, 0.1, (1.0,), jnp.float64)
    # exact by construction: a path's increments are the same elementwise operations on the
    # bits of its own key; vmap over paths only adds lanes
    np.testing.assert_array_equal(np.asarray(a[30]), np.asarray(b))


def test_coarsen_sums_the_fine_increments_in_time_order():
    fine = jnp.arange(16.0).reshape(8, 2)  # 8 steps, 2 halves each
    coarse = np.asarray(noise.coarsen(fine, 2, (0.5, 0.5)))
    flat = np.arange(16.0)
    want = flat.reshape(-1, 2).sum(axis=1).reshape(-1, 2)
    np.testing.assert_array_equal(coarse, want)  # sums of small integers: exact
    assert coarse.shape == (4, 2)


def test_fused_threefry_is_jax_threefry_bit_for_bit():
    from jax.extend.random import threefry_2x32

    rng = np.random.default_rng(0)
    k = rng.integers(0, 2**32, size=2, dtype=np.uint32)
    count = rng.integers(0, 2**32, size=2 * 512, dtype=np.uint32)
    want = np.asarray(threefry_2x32((jnp.uint32(k[0]), jnp.uint32(k[1])), jnp.asarray(count)))
    x0, x1 = noise.threefry2x32(
        jnp.uint32(k[0]), jnp.uint32(k[1]), jnp.asarray(count[:512]), jnp.asarray(count[512:])
    )
    np.testing.assert_array_equal(np.concatenate([np.asarray(x0), np.asarray(x1)]), want)


def _three_point_draws(paths: int, draws: int, dim: int = 1, seed: int = 9) -> np.ndarray:
    """Unit three-point variables (h = 1) of ``paths`` paths over ``draws`` draws of 4 steps in
    each of two save intervals: shape ``(steps, dim, paths)``."""
    law = noise.ThreePointNoise()
    fr = (1.0 / dim,) * dim
    with jax.enable_x64(True):
        stream = law.stream(jnp.uint32(seed), jnp.arange(paths, dtype=jnp.uint32))
        raw = jnp.concatenate(
            [
                law.draw(stream, jnp.uint32(j), jnp.uint32(w), 4, dim, draws, jnp.float64)
                for j in range(2)
                for w in range(draws)
            ]
        )
        steps = [jnp.stack(law.decode(r, float(dim), fr, jnp.float64)) for r in raw]
    return np.asarray(jnp.stack(steps))


def test_three_point_law_has_the_normal_moments_to_the_fifth():
    a, p = noise.THREE_POINT_A, noise.THREE_POINT_P
    # exact: variance 1, odd moments 0, fourth 3 to 3e-5 (the 16-bit threshold nearest 1/6)
    # p is dyadic and 2 p exact; a = 1 / sqrt(2 p) is within 2 u of exact (two correctly
    # rounded operations, u = eps / 2), a^2 within 5 u, times 2 p 6 u: 6.7e-16 of 1 (0.0 seen)
    assert abs(2 * p * a**2 - 1.0) < 1e-15
    assert abs(2 * p * a**4 - 3.0) < 1e-4
    xi = _three_point_draws(4096, 16).ravel()  # 262144 draws
    assert set(np.unique(xi)) == {-a, 0.0, a}
    n = xi.size
    # sample moments within 5 standard errors: var(xi^k) = E xi^2k - (E xi^k)^2
    for k, exact in [(1, 0.0), (2, 1.0), (3, 0.0), (4, 3.0)]:
        se = math.sqrt((2 * p * a ** (2 * k) - exact**2) / n)
        assert abs(np.mean(xi**k) - exact) < 5 * se, (k, np.mean(xi**k))
    # the characteristic function used by the discrete recursion is this law's
    u = np.array([0.3, 1.0, 2.5])
    emp = np.mean(np.cos(np.outer(u, xi)), axis=1)
    np.testing.assert_allclose(
        emp, noise.ThreePointNoise().characteristic(u), atol=5 / math.sqrt(n)
    )


def test_three_point_variables_are_independent_across_steps_and_halves():
    xi = _three_point_draws(8192, 4, dim=2)  # (steps, 2, paths)
    z = xi.reshape(-1, 2)
    assert abs(np.corrcoef(z[:, 0], z[:, 1])[0, 1]) < 4 / math.sqrt(len(z))
    s = xi[:, 0, :]
    lag = np.corrcoef(s[:-1].ravel(), s[1:].ravel())[0, 1]
    assert abs(lag) < 4 / math.sqrt(s[:-1].size)
    # the 0/+-a pattern too (xi^2 is what the rotor's turn depends on)
    lag2 = np.corrcoef(s[:-1].ravel() ** 2, s[1:].ravel() ** 2)[0, 1]
    assert abs(lag2) < 4 / math.sqrt(s[:-1].size)


@pytest.mark.parametrize("x64", [True, False])
def test_three_point_draw_is_the_quarter_words_of_the_cipher_blocks(x64):
    # The layout every Monte Carlo number rests on: variable c + f calls of a draw is 16-bit
    # field f (a low, a high, b low, b high) of the block (a, b) = E_{k_j}(path, w calls + c).
    # The draw computes each block once (one uint64 word with x64, two uint32 words without):
    # the same bits either way.
    law, n_steps, dim, calls = noise.ThreePointNoise(), 9, 2, 5  # 18 variables, 20 fields
    idx = np.array([0, 7, 2**31 + 5, 2**32 - 1], dtype=np.uint32)
    with jax.enable_x64(x64):
        stream = law.stream(jnp.uint32(4), jnp.asarray(idx))
        got = np.asarray(law.draw(stream, jnp.uint32(6), jnp.uint32(3), n_steps, dim, 4, None))
        k0, k1 = noise._side_key(stream[0], noise._THREE_POINT_SALT, jnp.uint32(6))
        c = 3 * calls + np.arange(calls, dtype=np.uint32)[:, None]
        a, b = (np.asarray(x) for x in noise.threefry2x32(k0, k1, jnp.asarray(idx), c))
    fields = np.concatenate([a & 0xFFFF, a >> 16, b & 0xFFFF, b >> 16])
    want = fields[: n_steps * dim].reshape(n_steps, dim, len(idx))
    np.testing.assert_array_equal(got, want, strict=True)


def test_three_point_raw_fields_are_uniform_and_a_block_s_fields_independent():
    # The 16-bit fields of one draw of 20 steps (5 Threefry blocks a path, field f of block c
    # is step c + 5 f): each byte uniform over 256 values (chi-square, 255 degrees of
    # freedom), and the four variables a block makes uncorrelated, signs and magnitudes.
    law = noise.ThreePointNoise()
    with jax.enable_x64(True):
        stream = law.stream(jnp.uint32(3), jnp.arange(8192, dtype=jnp.uint32))
        raw = np.asarray(law.draw(stream, jnp.uint32(1), jnp.uint32(0), 20, 1, 1, None))[:, 0]
    for byte in (raw & 0xFF, raw >> 8):
        counts = np.bincount(byte.ravel(), minlength=256)
        assert stats.chisquare(counts).pvalue > 1e-3
    xi = np.where(raw < noise._THRESHOLD, -1.0, np.where(raw >= 65536 - noise._THRESHOLD, 1, 0))
    blocks = xi.reshape(4, 5, -1)  # (field, block, path)
    n = blocks[0].size
    for f in range(1, 4):
        for u, v in ((blocks[0], blocks[f]), (blocks[0] ** 2, blocks[f] ** 2)):
            assert abs(np.corrcoef(u.ravel(), v.ravel())[0, 1]) < 4 / math.sqrt(n)


def test_three_point_draw_depends_on_the_seed_and_global_index_only():
    law = noise.ThreePointNoise()
    with jax.enable_x64(True):

        def draws(idx, seed=0):
            stream = law.stream(jnp.uint32(seed), jnp.asarray(idx, dtype=jnp.uint32))
            return np.asarray(law.draw(stream, jnp.uint32(5), jnp.uint32(2), 4, 1, 3, jnp.float64))

        many = draws(np.arange(100, 164))
        one = draws(np.array([130]))
        other = draws(np.array([130]), seed=1)
    np.testing.assert_array_equal(many[..., 30], one[..., 0])
    assert not np.array_equal(one, other)


def test_side_streams_cannot_share_a_key_with_a_path():
    # fold_in's counter has a zero first word; the three-point and population streams use a
    # non-zero one, so their keys differ from every path key (a bijection per root key)
    root = jax.random.key_data(jax.random.key(3))
    side = np.asarray(jnp.stack(noise._side_key(root, 0x5EED, 0x5EED)))
    path = np.asarray(jax.random.key_data(noise.path_key(3, 0x5EED)))
    assert not np.array_equal(side, path)


def test_get_noise_names_the_choices():
    import pytest

    with pytest.raises(ValueError, match="noise = 'uniform' is not allowed"):
        noise.get_noise("uniform")
    assert noise.get_noise("three-point").name == "three-point"
