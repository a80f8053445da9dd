"""Coverage of the 95% intervals, counted over 200 independent replications per case.

Each case re-runs one small ensemble under 200 seeds and counts the intervals that hold the
reference: the scheme's exact discrete rate where there is one (so the step's bias is out of
the comparison), Floquet's at gamma = 0 (the interval there carries the step bias itself).
The check is two-sided: a 95% interval must hold it in 91-99% of the replications, so an
interval that is too wide fails as surely as one that is too narrow (for a correct interval
each bound is crossed about once in 250 runs of the suite).
"""

import pytest

from analytic import growth_rate
from sdesim import simulate
from sdesim.discrete import scheme_growth_rate

REPLICATIONS = 200
LOW, HIGH = 182, 198  # 91% and 99% of 200

pytestmark = pytest.mark.slow


def _coverage(point, reference, **kw):
    hits = 0
    for seed in range(REPLICATIONS):
        r = simulate(*point, seed=seed, progress=False, **kw)
        hits += r.ci95[0] <= reference <= r.ci95[1]
    return hits


def _exact(point):
    return scheme_growth_rate("default", *point, 0.05)


def test_plain_interval_covers_at_a_light_tailed_point():
    point = (0.005, 0.5, 0.1, 1.0, 0.1)
    hits = _coverage(point, _exact(point), paths=1024, estimator="plain")
    assert LOW <= hits <= HIGH, hits


@pytest.mark.parametrize(
    ("point", "estimator"),
    [
        # the two points where the uncorrected cloning mean missed (1.5-2% low at M = 256)
        ((0.005, 1.5, 0.8, 1.0, 0.1), "robust"),
        ((0.005, 0.35, 0.2, 0.7, 0.2), "auto"),
    ],
)
def test_cloning_interval_covers_at_heavy_tailed_points(point, estimator):
    hits = _coverage(point, _exact(point), paths=1280, t_end=400.0, estimator=estimator)
    assert LOW <= hits <= HIGH, hits


def test_gamma_zero_interval_covers_floquet():
    # outside the tongue the Floquet multipliers are complex, so log E[Q] depends on the paths'
    # phases and the interval has a sampling part as well as the step bias
    # (both multipliers have the same modulus there, so T = 500 leaves no transient)
    point = (0.005, 0.3, 0.05, 0.7, 0.0)
    hits = _coverage(point, growth_rate(*point).growth_rate, paths=64, t_end=500.0)
    assert LOW <= hits <= HIGH, hits


def test_sequential_interval_covers_after_stopping():
    point = (0.005, 0.5, 0.1, 1.0, 0.1)
    hits = _coverage(point, _exact(point), paths=256, estimator="plain", target_halfwidth=1.2e-4)
    assert LOW <= hits <= HIGH, hits
