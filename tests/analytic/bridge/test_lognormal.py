"""The lognormal fragility fit (analytic.bridge.lognormal): the truth recovered from counts
drawn from a known curve, within the bootstrap intervals as often as they claim; the exact
maximum on expected counts; and counts that cannot identify a curve left unfitted."""

import math

import numpy as np
import pytest

from analytic import ParameterError
from analytic.bridge.lognormal import (
    EpistemicBand,
    _scoring,
    fit_lognormal,
    lognormal_fit,
    lognormal_probability,
)

THETA, BETA = 50.0, 0.3
SIZES = np.unique(np.round(np.geomspace(10, 100, 12))).astype(int)


def test_expected_counts_give_the_curve_itself():
    """The closed form: with k_j = m_j P(N_j) exactly, the score of eq. (L2) vanishes at the
    true (theta, beta), so the maximum is the truth (to the optimiser's tolerance)."""
    m = np.full(SIZES.size, 64.0)
    k = m * lognormal_probability(SIZES, THETA, BETA)
    theta, beta, why = fit_lognormal(SIZES, k, m)
    assert (
        why == ""
        and theta == pytest.approx(THETA, rel=1e-5)
        and beta == pytest.approx(BETA, rel=1e-4)
    )
    # Fisher scoring (the bootstrap's solver) finds the same maximum from elsewhere
    ab = _scoring(np.log(SIZES), k[None], m, np.array([[-math.log(30.0) / 0.6, 1 / 0.6]]))
    assert math.exp(-ab[0, 0] / ab[0, 1]) == pytest.approx(THETA, rel=1e-8)
    assert 1 / ab[0, 1] == pytest.approx(BETA, rel=1e-8)


def test_the_bootstrap_intervals_cover_the_truth_as_often_as_they_claim():
    """40 data sets of 64 binomial crowds at 12 sizes from the known curve.  The percentile
    bootstrap's 95 % intervals covered theta in 179 and beta in 184 of 200 such data sets
    (seeds 0-199: 0.90 and 0.92, a little under nominal, as percentile intervals are at this
    size); at a true coverage of 0.895 the chance that fewer than 31 of 40 cover is 0.7 %
    (binomial), the false-alarm rate of each assertion.  A fit that missed the truth (a wrong
    likelihood, a band from the wrong replicates) covers far fewer."""
    m = np.full(SIZES.size, 64)
    cover = np.zeros(2, int)
    for s in range(40):
        k = np.random.default_rng(s).binomial(m, lognormal_probability(SIZES, THETA, BETA))
        f = lognormal_fit(SIZES, k, m, seed=s)
        assert f.fitted and f.theta_ci95[0] < f.theta < f.theta_ci95[1]
        cover += [
            f.theta_ci95[0] <= THETA <= f.theta_ci95[1],
            f.beta_ci95[0] <= BETA <= f.beta_ci95[1],
        ]
        n5 = THETA * math.exp(BETA * -1.6448536269514722)
        assert f.n_5pct == pytest.approx(f.theta * math.exp(-1.6448536 * f.beta))
        assert 0.6 * n5 < f.n_5pct < 1.4 * n5
    assert cover[0] >= 31 and cover[1] >= 31, cover


def test_the_fit_comes_from_the_seed():
    m = np.full(SIZES.size, 32)
    k = np.random.default_rng(7).binomial(m, lognormal_probability(SIZES, THETA, BETA))
    a, b = lognormal_fit(SIZES, k, m, seed=3), lognormal_fit(SIZES, k, m, seed=3)
    assert a.as_dict() == b.as_dict()
    assert lognormal_fit(SIZES, k, m, seed=4).theta_ci95 != a.theta_ci95


@pytest.mark.parametrize(
    "k, says",
    [
        ([0] * 6, "no crowd passed"),
        ([32] * 6, "every crowd passed"),
        ([0, 0, 0, 32, 32, 32], "0 size(s) with some"),  # a step: beta -> 0
        ([0, 0, 5, 32, 32, 32], "1 size(s) with some"),
    ],
)
def test_counts_that_cannot_identify_a_curve_are_not_fitted(k, says):
    n, m = [10, 20, 30, 40, 50, 60], [32] * 6
    f = lognormal_fit(n, k, m)
    assert not f.fitted and says in f.reason and f.reason.startswith("not fitted")
    assert f.as_dict() == {"reason": f.reason}


def test_bad_counts_are_refused():
    with pytest.raises(ParameterError, match="0 <= k <= m"):
        fit_lognormal([10, 20], [3, 40], [32, 32])


def test_the_epistemic_band_is_the_range_over_fitted_samples():
    fits = [
        (40.0, 0.2, ""),
        (60.0, 0.3, ""),
        (math.nan, math.nan, "not fitted: x"),
        (50.0, 0.25, ""),
    ]
    e = EpistemicBand.of(fits, ("modes[0].damping_ratio",), 32)
    assert (e.samples, e.fitted) == (4, 3) and e.theta_range == (40.0, 60.0)
    assert e.beta_range == (0.2, 0.3) and e.n_50pct_range == e.theta_range
    lo, hi = e.n_5pct_range
    assert lo == pytest.approx(40 * math.exp(-1.6448536 * 0.2)) and hi == pytest.approx(
        60 * math.exp(-1.6448536 * 0.3)
    )
    d = e.as_dict()
    assert d["theta_samples"][2] is None and d["theta_range"] == [40.0, 60.0]
    lo_p, hi_p = e.envelope(np.array([50.0]))
    assert lo_p[0] < 0.5 < hi_p[0]
    none = EpistemicBand.of(fits[2:3], (), 32)
    assert none.reason.startswith("not fitted: 0 of 1") and "theta_range" not in none.as_dict()
