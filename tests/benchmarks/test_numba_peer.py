"""The numba peer runs the default's algorithm: its constants are the default step's, and its
rate is the default's exact discrete rate (:func:`sdesim.scheme_growth_rate`) within its own
interval."""

from __future__ import annotations

import jax
import numpy as np
import pytest

from benchmarks import numba_peer
from benchmarks.problem import PT, estimate
from sdesim import scheme_growth_rate
from sdesim.schemes import Params, strang_3pt


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_the_peers_constants_are_the_default_steps(dtype):
    # the same formulas in numpy and in jax: equal but for the last bit of cos and sin
    with jax.enable_x64(True):
        c = strang_3pt.prepare(Params(*(np.float64(x) for x in (*PT, 0.0))), 0.05)
        s = c.split
        want = [s.e11, s.e12, s.e21, s.e22, s.kick, c.drift_c, c.drift_s, c.jump_c, c.jump_s]
    got = numba_peer.coefficients(0.05, dtype)
    assert got.dtype == np.dtype(dtype)
    tol = 4 * np.finfo(dtype).eps
    np.testing.assert_allclose(got, np.asarray(want, dtype=float), rtol=tol, atol=0.0)


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_the_peers_rate_is_the_defaults_exact_discrete_rate(dtype):
    pytest.importorskip("numba")
    # 4096 paths to T = 400: a half-width of 2.5e-4 [1/time].  A step with the kick left out
    # has the rate -eta = -0.005 (the damped oscillator's), over 4 half-widths away, so the
    # interval tells the default's step from a broken one (the test has the power to fail).
    paths, h, save = 4096, 0.05, 5.0
    prep = numba_peer.numba_default(paths, 400, h, dtype, seed=3, save_every=save)
    prep.compile()
    rate, hw = estimate(prep.run(), paths, save)
    exact = scheme_growth_rate("default", *PT, h)
    assert abs(-PT[0] - exact) > 4 * hw
    assert abs(rate - exact) <= hw


def test_a_partial_block_counts_only_the_runs_paths():
    pytest.importorskip("numba")
    prep = numba_peer.numba_default(100, 10, 0.05, save_every=5.0)
    sums = prep.run()
    assert sums.shape == (32, 3)
    # Q(0) = 1 for each of the 100 paths, path i in batch i mod 32
    np.testing.assert_array_equal(sums[:, 0], [4.0] * 4 + [3.0] * 28)
