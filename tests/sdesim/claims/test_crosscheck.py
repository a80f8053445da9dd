"""The cross-checks' judges (not in the paper)."""

import inspect

import numpy as np

from sdesim.claims import crosscheck as X

N = 90
G = (0.2, 1.0)


def points(a, z, half=0.001):
    """Monte Carlo points at the hierarchy's rates ``a``, each ``z`` standard errors from it
    (a 95 % interval of half-width ``half`` around its estimate): (estimate, low, high, a)."""
    a = np.broadcast_to(np.asarray(a, dtype=float), (N,))
    est = a + np.broadcast_to(z, (N,)) * half / 1.96
    return list(est), list(est - half), list(est + half), list(a)


#: a line across a boundary: half the points at +0.01, half at -0.01, each decided
ACROSS = np.where(np.arange(N) % 2 == 0, 0.01, -0.01)


def test_mc_overlay_holds_on_correct_intervals_across_a_boundary():
    c = X.mc_overlay(*points(ACROSS, 0.5), G)
    assert c.outcome == "holds" and c.text.startswith("(not in the paper)")
    assert "the largest |z| is 0.5" in c.evidence and "0 are undecided" in c.evidence


def test_mc_overlay_fails_when_more_points_lie_beyond_three_than_allowed():
    # contrary input (issue 18): every point at |z| = 5; main said "holds in part"
    assert X.mc_overlay(*points(ACROSS, 5.0), G).outcome == "does not hold"
    # five at |z| = 4 where at most 1 of 90 is expected of correct intervals
    c = X.mc_overlay(*points(ACROSS, [4.0] * 5 + [0.5] * (N - 5)), G)
    assert c.verdict.startswith("does not hold: 5 points beyond |z| = 3")
    # one at |z| = 4 is within the bound
    assert X.mc_overlay(*points(ACROSS, [4.0] + [0.5] * (N - 1)), G).outcome == "holds"


def test_mc_overlay_wrong_signs_against_their_bound():
    # the hierarchy's rates at -1e-4 (within 1.04 standard errors of 0) at 80 points: a wrong
    # sign is possible there without |z| > 3; one is within the bound, ten are not
    a = np.where(np.arange(N) < 80, -1e-4, ACROSS)
    est, lo, hi, a = points(a, 0.0, half=0.004)

    def wrong(k):
        e, lo_, hi_ = list(est), list(lo), list(hi)
        for i in range(k):  # decided positive at z = 2.5 from -1e-4
            e[i], lo_[i], hi_[i] = 0.005, 0.001, 0.009
        return e, lo_, hi_, a

    assert X.mc_overlay(*wrong(1), G).outcome == "holds"
    c = X.mc_overlay(*wrong(10), G)
    assert c.verdict == "does not hold: 10 points settle the sign against the hierarchy"


def test_mc_overlay_judges_each_interval_not_a_z_beside_it():
    # loophole (issue 24): intervals [0.01, 0.02] around 0.015 against a rate of 0, with a
    # z of 0.5 passed beside them: main said "holds"; the judge takes no z any more
    assert "z" not in inspect.signature(X.mc_overlay).parameters
    est, lo, hi = [0.015] * N, [0.01] * N, [0.02] * N
    c = X.mc_overlay(est, lo, hi, [0.0] * N, G)
    assert c.outcome == "does not hold" and "the largest |z| is 5.9" in c.evidence


def test_mc_overlay_does_not_hold_on_nothing():
    # loopholes (issue 24): 90 NaN points, 90 undecided points, no points
    nan = [float("nan")] * N
    c = X.mc_overlay(nan, nan, nan, nan, G)
    assert c.outcome == "not judged" and "NaN" in c.reason
    und = X.mc_overlay(*points(0.0, 0.5, half=0.01), G)
    assert und.outcome == "not judged"
    assert und.reason == "the Monte Carlo settles the sign at no point"
    assert "90 are undecided" in und.evidence
    one_side = X.mc_overlay(*points(0.01, 0.5), G)
    assert one_side.reason == "the Monte Carlo settles the sign on one side of the boundary only"
    empty = X.mc_overlay([], [], [], [], G)
    assert empty.outcome == "not judged" and empty.reason == "no Monte Carlo estimates"


def test_mc_overlay_refuses_broken_intervals():
    est, lo, hi, a = points(ACROSS, 0.5)
    outside = X.mc_overlay([h + 1.0 for h in hi], lo, hi, a, G)  # estimate above its interval
    assert outside.outcome == "not judged" and "miss their estimate" in outside.reason
    assert X.mc_overlay(est, est, est, a, G).outcome == "not judged"  # no width
    assert X.mc_overlay(est, lo, hi, a[:-1], G).outcome == "not judged"  # lengths differ
    inf = X.mc_overlay(est, lo, hi, [float("inf")] + a[1:], G)
    assert inf.outcome == "not judged" and "infinite" in inf.reason


def test_plain_average_tail():
    p = (0.005, 1.5, 0.8, 1.0, 0.1)
    miss = (0.01, (0.005, 0.015), 3.0)
    hold = (0.03, (0.025, 0.035), 900.0)
    clone = (0.031, (0.028, 0.034))
    paths = (4096, 16384)
    assert X.plain_average_tail(p, 0.03, miss, clone, paths).outcome == "does not hold"
    assert X.plain_average_tail(p, 0.03, hold, clone, paths).verdict.startswith("holds here")
    off = (0.05, (0.045, 0.055))
    assert X.plain_average_tail(p, 0.03, hold, off, paths).verdict.startswith("holds;")
    # a NaN rate misses every interval: not a verdict on the plain average
    assert X.plain_average_tail(p, float("nan"), hold, clone, paths).outcome == "not judged"
    broken = (0.03, (0.035, 0.025), 900.0)
    assert X.plain_average_tail(p, 0.03, broken, clone, paths).outcome == "not judged"
    assert X.plain_average_tail(p, 0.03, hold, clone, (0, 16384)).outcome == "not judged"


P = (0.005, 0.5, 0.1, 1.0, 0.5)
HEAVY = (-0.0002, 0.0037, (0.0038, 0.0029, 0.0047))
DECAYS = (-0.001, -0.0012, -0.0008)


def test_beyond_mean_square():
    assert X.beyond_mean_square(P, *HEAVY, DECAYS, 5, 3).verdict == "holds"
    part = X.beyond_mean_square(P, *HEAVY, DECAYS, 0, 0)
    assert part.verdict.startswith("holds in part: the point shows it")
    light = (-0.0002, -0.0001, (-0.0001, -0.0003, 0.0001))
    c = X.beyond_mean_square(P, *light, DECAYS, 0, 0)
    assert c.outcome == "does not hold" and "and the fourth does not grow" in c.evidence


def test_beyond_mean_square_reads_the_lyapunov_interval():
    # loophole (issue 24): lambda = +0.002 [+0.001, +0.003] held and printed "almost every
    # path decays"; with Lambda(2) < 0 it cannot be (lambda <= Lambda(2) / 2 by Jensen)
    c = X.beyond_mean_square(P, *HEAVY, (0.002, 0.001, 0.003), 5, 3)
    assert c.outcome == "does not hold" and "Jensen" in c.verdict
    assert "almost every path grows" in c.evidence and "decays (lambda" not in c.evidence
    # an interval that holds 0 settles no sign: the point does not show it
    c = X.beyond_mean_square(P, *HEAVY, (0.0001, -0.0002, 0.0004), 5, 3)
    assert c.outcome == "holds in part" and "the paths' sign is not settled" in c.evidence


def test_beyond_mean_square_reads_the_monte_carlo_interval_against_the_hierarchy():
    # loophole (issue 24): a Monte Carlo Lambda(4) of 0.04 against the hierarchy's 0.0037
    far = (-0.0002, 0.0037, (0.04, 0.035, 0.045))
    c = X.beyond_mean_square(P, *far, DECAYS, 5, 3)
    assert c.outcome == "does not hold" and "misses the hierarchy's +0.00370" in c.verdict


def test_beyond_mean_square_is_not_judged_on_broken_numbers():
    nan = float("nan")
    assert X.beyond_mean_square(P, nan, *HEAVY[1:], DECAYS, 5, 3).outcome == "not judged"
    outside = (-0.0002, 0.0037, (0.0038, 0.0040, 0.0047))  # estimate below its interval
    c = X.beyond_mean_square(P, *outside, DECAYS, 5, 3)
    assert c.outcome == "not judged" and "does not hold its estimate" in c.reason
    assert X.beyond_mean_square(P, *HEAVY, DECAYS, -1, 3).outcome == "not judged"
