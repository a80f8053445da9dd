"""Figs. 3-5's judges: gamma > 1 at Omega/2, the tongues' positions, the shading above the
curve."""

import numpy as np

from sdesim.claims import charts as C

GAMMAS = np.round(np.arange(0.1, 2.0001, 0.1), 2)


def test_less_stable_below_one():
    assert C.less_stable_below_one(1.0, GAMMAS, 0.02 + GAMMAS / 5).verdict == "holds"
    bumpy = 0.02 + GAMMAS / 5 + np.where(GAMMAS == 1.5, -0.05, 0.0)
    assert C.less_stable_below_one(1.0, GAMMAS, bumpy).verdict.startswith("holds in part")
    assert C.less_stable_below_one(1.0, GAMMAS, 1 - GAMMAS / 5).outcome == "does not hold"
    # stable in the whole window beyond gamma = 1 counts as less likely
    cut = np.where(GAMMAS > 1, np.nan, GAMMAS / 5)
    assert C.less_stable_below_one(1.0, GAMMAS, cut).verdict == "holds"


def test_less_stable_below_one_needs_gammas_beyond_one():
    # contrary input (issue 18): a falling b_crit and no gamma > 1; on main np.all of the empty
    # selection made it "holds"
    low = GAMMAS[GAMMAS <= 1.0]
    c = C.less_stable_below_one(1.0, low, 1 - low / 5)
    assert c.outcome == "not judged"
    high = GAMMAS[GAMMAS > 1.0]
    assert C.less_stable_below_one(1.0, high, high / 5).outcome == "not judged"


WIDE = [0.501, 1.001, 1.527, 2.052, 2.576, 3.126, 3.65]


def test_tongue_positions_holds_on_the_wide_chart():
    gammas = (0.1, 0.2, 0.5, 1.0)
    dips = [WIDE, WIDE[:4], [0.503], [0.628]]
    c = C.tongue_positions(gammas, dips, 4.0)
    assert c.outcome == "holds"
    assert "2 (at 2.052)" in c.evidence and "1 <- 1 <- 4 <- 7" in c.verdict


def test_tongue_positions_needs_the_named_position_two():
    # contrary input (issue 18): the dips inside omega < 2 only (0.5, 1, 1.5); main judged them
    # against a list that dropped the paper's omega/Omega = 2 and said "holds"
    gammas = (0.1, 0.5)
    c = C.tongue_positions(gammas, [[0.501, 1.001, 1.513], [0.5]], 4.0)
    assert c.outcome == "holds in part" and "2 (missing)" in c.evidence
    # a window that cannot show omega/Omega = 2 cannot judge it
    assert C.tongue_positions(gammas, [[0.501, 1.001, 1.513], [0.5]], 2.0).outcome == ("not judged")


def test_tongue_positions_need_the_tongues_to_appear_as_gamma_falls():
    gammas = (0.1, 0.5)
    # every position at both gammas: nothing appears as gamma falls
    assert C.tongue_positions(gammas, [WIDE, WIDE], 4.0).outcome == "holds in part"
    # dips away from every half-integer, and as many at large gamma as at small
    assert C.tongue_positions(gammas, [[0.7, 1.3], [0.7, 1.3]], 4.0).outcome == "does not hold"


def test_stability_returns():
    assert C.stability_returns(5000, 0, [], 18).outcome == "holds"
    c = C.stability_returns(5000, 2, ["(1.3, 0.8)", "(1.31, 0.8)"], 18)
    assert c.outcome == "does not hold" and "(1.3, 0.8)" in c.evidence
    assert c.text.startswith("(not in the paper)")


def test_less_stable_below_one_refuses_unsorted_and_unmeasured_numbers():
    # gammas given falling with b_crit falling along them: the rise with gamma is the order's
    c = C.less_stable_below_one(1.0, GAMMAS[::-1], (0.02 + GAMMAS / 5)[::-1])
    assert c.outcome == "not judged" and "rising order" in c.reason
    # stable in the whole window at every gamma: NaN rises to NaN, but nothing was compared
    nan = np.full(len(GAMMAS), np.nan)
    c = C.less_stable_below_one(1.0, GAMMAS, nan)
    assert c.outcome == "not judged"
    below = np.where(GAMMAS <= 1, np.nan, GAMMAS)
    assert C.less_stable_below_one(1.0, GAMMAS, below).outcome == "not judged"
    inf = np.where(GAMMAS > 1, np.inf, GAMMAS / 5)
    assert C.less_stable_below_one(1.0, GAMMAS, inf).outcome == "not judged"
    assert C.less_stable_below_one(1.0, GAMMAS, GAMMAS[:-1]).outcome == "not judged"


def test_tongue_positions_refuse_nothing_and_repeats():
    assert C.tongue_positions((), [], 4.0).reason == "no gammas"
    assert C.tongue_positions((0.1,), [WIDE], 4.0).reason == "fewer than 2 gammas"
    assert C.tongue_positions((0.1, 0.1), [WIDE, [0.5]], 4.0).reason == "a gamma is repeated"
    c = C.tongue_positions((0.1, 0.5), [WIDE, [np.nan]], 4.0)
    assert c.outcome == "not judged" and "dips hold NaN" in c.reason
    # a NaN window made "the window is too narrow" False, and the judge went on
    assert C.tongue_positions((0.1, 0.5), [WIDE, [0.5]], np.nan).outcome == "not judged"
    assert C.tongue_positions((0.1, 0.5), [WIDE], 4.0).outcome == "not judged"


def test_stability_returns_needs_points_checked():
    # no point checked showed no return of stability, and main said "holds"
    c = C.stability_returns(0, 0, [], 18)
    assert c.outcome == "not judged" and "points checked = 0" in c.reason
    assert C.stability_returns(5000, 0, [], 0).outcome == "not judged"
    assert C.stability_returns(10, 11, [], 1).outcome == "not judged"
    assert C.stability_returns(10, -1, [], 1).outcome == "not judged"
