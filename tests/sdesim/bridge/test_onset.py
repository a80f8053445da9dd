"""The onset of synchrony in a crowd sweep, and its interval: a bootstrap over paths whose
coverage is measured on a sweep whose onset is known."""

import math

import numpy as np
import pytest
from scipy import stats

from analytic import ParameterError
from sdesim.bridge.onset import crossings, crowd_sweep, onset_interval
from tests.sdesim.bridge.north_span import FAST


def test_crossings_interpolate_and_mark_the_ends():
    x = np.array([10.0, 20.0, 30.0])
    y = np.array([[0.0, 0.2, 0.4], [0.3, 0.4, 0.5], [0.0, 0.05, 0.08], [0.0, 0.3, 0.0]])
    np.testing.assert_array_equal(crossings(x, y, 0.1), [15.0, -np.inf, np.inf, 10 + 10 / 3])


def _synthetic_sweep(rng, paths):
    """The Strogatz sweep's crowds, a sigmoid mean order excess rising through 0.1 near 128,
    and skewed per-path scatter (a gamma law), widest mid-transition as in the real sweep."""
    x = np.round(149 * np.linspace(0.5, 1.5, 11))
    mean = 0.45 / (1 + np.exp(-(x - 140) / 8))
    sd = 0.02 + 0.25 * mean * (0.45 - mean) / 0.45 * 2
    z = (rng.standard_gamma(2.0, size=(11, paths)) - 2.0) / math.sqrt(2.0)
    return x, mean, mean[:, None] + sd[:, None] * z


def _hits(scaled: bool, replications: int = 1000) -> int:
    """How many of ``replications`` synthetic sweeps (16 paths a crowd) have their known onset
    (the crossing of the mean curve, linear between the crowds: the estimand) inside the
    interval; ``scaled=False`` undoes the t scaling (the plain percentile bootstrap)."""
    rng = np.random.default_rng(20240607)
    undo = math.sqrt(16 / 15) * stats.t.ppf(0.975, 15) / stats.norm.ppf(0.975)
    hits = 0
    for k in range(replications):
        x, mean, late = _synthetic_sweep(rng, 16)
        if not scaled:
            m = late.mean(axis=1, keepdims=True)
            late = m + (late - m) / undo
        lo, hi = onset_interval(x, late, 0.1, resamples=1000, seed=k)
        hits += lo <= float(crossings(x, mean, 0.1)) <= hi
    return hits


#: The acceptance band of 1000 replications: a true 95 % interval falls outside it with
#: probability 0.5 % (binomial), a 92 % one with probability 91 %, a 99 % one (too wide) with
#: probability above 99.99 %.
BAND = (932, 975)


def test_the_onset_interval_covers_the_onset_95_times_in_100():
    hits = _hits(scaled=True)
    assert BAND[0] <= hits <= BAND[1], hits


def test_without_the_t_scaling_the_bootstrap_undercovers():
    # the contrary case: the plain percentile bootstrap, its deviations unscaled, fails the
    # band (about 91 % coverage with 16 paths): the scaling is what brings it to 95 %
    assert _hits(scaled=False) < BAND[0]


def test_an_interval_beyond_the_sweep_is_open():
    x = np.array([10.0, 20.0, 30.0])
    below = np.full((3, 8), 0.01) + np.linspace(0, 0.001, 8)
    assert onset_interval(x, below, 0.1) is None
    near = below.copy()
    near[2] += 0.09 + np.linspace(-0.05, 0.05, 8)  # the last crowd straddles the threshold
    lo, hi = onset_interval(x, near, 0.1)
    assert 20 < lo < 30 and hi == math.inf


def test_a_sweep_of_the_synchrony_model_finds_its_onset_near_the_closed_form():
    s = crowd_sweep(FAST, [20, 28, 36, 44, 52, 60], paths=16, t_end_s=300.0)
    assert s.onset is not None and s.onset_ci95 is not None
    lo, hi = s.onset_ci95
    assert lo <= s.onset <= hi
    # the threshold's crossing sits a little below the N -> infinity closed form (docs/bridge.md)
    assert 0.8 * s.theory < s.onset < 1.1 * s.theory
    # well below the threshold the crowd stays incoherent; well above, it locks
    assert s.excess_ci95[0][1] < s.threshold < s.excess_ci95[-1][0]
    d = s.as_dict()
    assert d["t_end_s"] == 300.0 and d["critical_pedestrians_simulated"] == s.onset
    assert d["ci95"] == [lo, hi]


def test_a_sweep_must_rise():
    with pytest.raises(ParameterError, match="pedestrians"):
        crowd_sweep(FAST, [30, 20])
