"""The chunk programs' renormalisation: powers of two from the exponent bits, exact."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from sdesim.driver.programs import block_logs, block_stats, pow2, split_octaves
from sdesim.estimators import tree_sum


@pytest.mark.parametrize(("dtype", "lowest"), [("float64", -1022), ("float32", -126)])
def test_pow2_is_ldexp_of_one_over_the_normal_range_and_zero_below(dtype, lowest):
    n = np.arange(lowest - 40, 128 if dtype == "float32" else 600)
    with jax.enable_x64(dtype == "float64"):
        got = np.asarray(pow2(jnp.asarray(n, jnp.int32), dtype))
    want = np.where(n >= lowest, np.ldexp(np.ones((), dtype), n), 0.0).astype(dtype)
    np.testing.assert_array_equal(got, want, strict=True)


def test_split_octaves_is_exact_over_the_normal_range():
    # (XLA on the CPU treats subnormal inputs as zero, so the normal range is the whole range)
    rng = np.random.default_rng(2)
    tiny = np.finfo(np.float64).tiny
    q = np.concatenate(
        [
            np.ldexp(rng.uniform(0.5, 1.0, 400), rng.integers(-1021, 1024, 400)),
            [tiny, 1.0, 0.5, 2.0, np.finfo(np.float64).max],  # the ends, and those of [1/2, 2)
        ]
    )
    with jax.enable_x64(True):
        k, r = (np.asarray(x) for x in split_octaves(jnp.asarray(q)))
    assert np.all((r >= 0.5) & (r < 2.0))
    np.testing.assert_array_equal(np.ldexp(r, 2 * k), q)  # q = r 4^k exactly
    np.testing.assert_array_equal(r, np.ldexp(q, -2 * k))


def _block_stats_by_ldexp(octaves, r, valid, block):
    """The reduction as first written, with ``ldexp`` (subnormal weights kept)."""
    lowest = jnp.iinfo(octaves.dtype).min // 4
    e = jnp.where(valid, octaves, lowest).reshape(octaves.shape[:-1] + (-1, block))
    x = jnp.where(valid, r, 0.0).reshape(e.shape)
    top = jnp.max(e, axis=-1, keepdims=True)
    w = jnp.ldexp(x, e - top)
    shift = top[..., 0].astype(r.dtype) * np.log(2.0)
    return jnp.stack(
        [
            jnp.log(tree_sum(w)) + shift,
            jnp.log(tree_sum(w * w)) + 2 * shift,
            jnp.log(jnp.max(w, axis=-1)) + shift,
        ],
        axis=-1,
    )


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_block_stats_equal_the_ldexp_form_bit_for_bit(dtype):
    # Paths far below their block's largest (2^-1040 and 2^-1400 of it, where the power of
    # two is 0 and ldexp's weight a subnormal or 0) change no bit of the block's sums.
    rng = np.random.default_rng(8)
    octaves = rng.integers(-700, 700, size=(2, 256)).astype(np.int32)
    octaves[:, ::16] = 0  # every block of 16 holds paths near its top ...
    octaves[:, 1::16] = -1400  # ... and paths 2^-1400 below it
    octaves[:, 2::16] = -1040  # (where ldexp's weight would be subnormal)
    r = rng.uniform(0.5, 2.0, size=(2, 256)).astype(dtype)
    valid = rng.uniform(size=256) < 0.9
    with jax.enable_x64(dtype == "float64"):
        args = (jnp.asarray(octaves), jnp.asarray(r), jnp.asarray(valid), 16)
        sums, top = block_stats(*args)
        got = block_logs(np.asarray(sums), np.asarray(top))
        want = np.asarray(_block_stats_by_ldexp(*args))
    np.testing.assert_array_equal(got, want, strict=True)
