"""The shared estimator on batch sums of a known growth (a closed form), the batching, and the
refusal of a grid too short to fit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmarks.problem import BATCHES, batch_sums, estimate


def test_estimate_recovers_a_known_rate_within_its_interval():
    rng = np.random.default_rng(0)
    paths, rate, save_every = 4096, 3e-3, 5.0
    t = save_every * np.arange(201.0)
    # Q_i(t) = exp(rate t) * (1 + noise): E[Q] grows at `rate` exactly
    q = np.exp(rate * t)[:, None] * rng.gamma(4.0, 0.25, size=(t.size, paths))
    got, hw = estimate(batch_sums(q), paths, save_every)
    assert 0 < hw < 1e-3
    assert abs(got - rate) <= hw


def test_batch_sums_both_shapes():
    q = np.arange(3 * 64, dtype=float).reshape(3, 64)
    s = batch_sums(q)
    assert s.shape == (BATCHES, 3)
    assert s[0, 0] == q[0, 0] + q[0, 32]  # path i goes to batch i mod 32 (integers: exact)
    assert np.array_equal(batch_sums(s), s)  # already batch sums: unchanged


def test_estimate_short_grid_is_nan():
    rate, hw = estimate(np.ones((BATCHES, 5)), 64)
    assert math.isnan(rate) and math.isnan(hw)


@pytest.mark.parametrize("paths", [64, 100])
def test_estimate_counts_uneven_batches(paths):
    t = np.arange(41.0)
    q = np.exp(1e-2 * t)[:, None] * np.ones((t.size, paths))
    got, _ = estimate(batch_sums(q), paths, 1.0)
    assert got == pytest.approx(1e-2, rel=1e-9)
