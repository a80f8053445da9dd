"""Fig. 6's judges, on the numbers that make each hold and on contrary ones (issue 18's among
them)."""

import numpy as np

from sdesim.claims import fig6 as F

GAMMAS = np.round(np.arange(0.1, 2.0001, 0.1), 2)
INSIDE = [False] * len(GAMMAS)


def _falls(bm, edge=INSIDE, Omega=0.7):
    return F.bmin_falls_beyond_one(Omega, F.bmin_trend(GAMMAS, bm, edge))


def test_bmin_falls_beyond_one_holds_on_a_fall_from_gamma_one():
    fall = np.where(GAMMAS <= 1.0, GAMMAS / 5, 0.2 - 0.1 * (GAMMAS - 1.0))
    assert _falls(fall).verdict == (
        "holds: b_min does not rise beyond gamma = 1 and falls (10 steps inside the window, 0 at "
        "its edge)"
    )
    # the fall only where the least b sits on the window's edge
    assert _falls(fall, GAMMAS > 1.0).verdict.startswith("holds in part: it falls only where")
    # no fall at all
    assert _falls(GAMMAS).outcome == "does not hold"


def test_bmin_falls_beyond_one_a_peak_at_03_then_a_rise_is_no_fall():
    # contrary input (issue 18): the peak at gamma = 0.3; main compared the first value beyond
    # the peak with the peak (true by construction) and said "holds"
    bm = np.where(GAMMAS <= 0.3, GAMMAS, 0.1 + 0.01 * (GAMMAS - 0.4))
    assert _falls(bm).outcome == "does not hold"


def test_bmin_falls_beyond_one_a_1e9_dip_is_no_fall():
    # contrary input (issue 18): b_min rises to gamma = 1.9 and dips by 1e-9 at 2
    bm = GAMMAS / 5
    bm[-1] = bm[-2] - 1e-9
    assert _falls(bm).outcome == "does not hold"


def test_bmin_falls_beyond_one_a_rise_to_13_first_is_in_part():
    # contrary input (issue 18): Omega = 1's b_min rises from gamma = 1 to 1.3, then falls
    bm = np.where(GAMMAS <= 1.3, GAMMAS / 5, 0.26 - 0.05 * (GAMMAS - 1.3))
    c = _falls(bm, Omega=1.0)
    assert c.outcome == "holds in part"
    assert "first rises, by 0.0600 to its peak at gamma = 1.3" in c.verdict


def test_bmin_falls_beyond_one_without_gammas_beyond_one():
    g = GAMMAS[GAMMAS < 1.0]
    t = F.bmin_trend(g, g / 5, [False] * len(g))
    assert F.bmin_falls_beyond_one(1.0, t).outcome == "not judged"


def test_worst_case_drift():
    at = np.where(GAMMAS <= 0.5, 0.5, 0.55 + 0.3 * (GAMMAS - 0.5))
    assert F.worst_case_drift(1.0, GAMMAS, at, INSIDE).verdict == "holds"
    # stays at Omega / 2
    stay = F.worst_case_drift(1.0, GAMMAS, np.full(len(GAMMAS), 0.5), INSIDE)
    assert stay.outcome == "does not hold"
    # moves far past the band
    far = np.where(GAMMAS <= 0.5, 0.5, 1.5)
    assert F.worst_case_drift(1.0, GAMMAS, far, INSIDE).outcome == "does not hold"
    # in the band only where the least b sits on the window's edge
    edge = GAMMAS > 0.5
    assert F.worst_case_drift(1.0, GAMMAS, at, edge).outcome == "does not hold"


def test_worst_case_drift_does_not_widen_the_band():
    # contrary input (issue 18): Omega = 0.7's omega_at / Omega from 0.536 (below 0.54) to
    # 0.683 at gamma = 0.6-0.9; main widened the band by 0.02 and said "holds"
    ratios = {0.6: 0.536, 0.7: 0.59, 0.8: 0.64, 0.9: 0.683}
    at = np.array([0.7 * ratios.get(float(g), 0.5) for g in GAMMAS])
    c = F.worst_case_drift(0.7, GAMMAS, at, INSIDE)
    assert c.verdict == "holds in part: at 3 of the 4 gammas"
    # gamma = 1 is outside 0.5 < gamma < 1: its 0.787 is not judged
    assert "1: " not in c.evidence


def test_worst_case_at_half():
    half = [np.where(GAMMAS <= 0.5, 0.5, 0.6) * om for om in (0.7, 1.0)]
    assert F.worst_case_at_half((0.7, 1.0), GAMMAS, half).verdict.startswith("holds for")
    off = [half[0], np.full(len(GAMMAS), 0.7)]
    assert F.worst_case_at_half((0.7, 1.0), GAMMAS, off).verdict.startswith("holds in part")
    assert F.worst_case_at_half((1.0,), GAMMAS, [np.full(len(GAMMAS), 1.0)]).outcome == (
        "does not hold"
    )


def test_bmin_falls_with_Omega():
    bm = np.outer([3.0, 2.0, 1.0], GAMMAS)
    assert F.bmin_falls_with_Omega((0.7, 1.0, 1.2), GAMMAS, bm).verdict == "holds"
    crossed = bm.copy()
    crossed[2, :5] = 5.0
    assert F.bmin_falls_with_Omega((0.7, 1.0, 1.2), GAMMAS, crossed).verdict.startswith(
        "holds in part: at 15 of 20"
    )
    assert F.bmin_falls_with_Omega((0.7, 1.0, 1.2), GAMMAS, bm[::-1]).outcome == "does not hold"
    # a fall of 1e-9 is no fall
    tie = np.vstack([bm[0], bm[0] - 1e-9, bm[0] - 2e-9])
    assert F.bmin_falls_with_Omega((0.7, 1.0, 1.2), GAMMAS, tie).outcome == "does not hold"


def test_bmin_rises_below_one():
    assert F.bmin_rises_below_one(1.0, GAMMAS, GAMMAS, INSIDE).verdict == "holds"
    wobble = GAMMAS + np.where(GAMMAS == 0.5, 0.2, 0.0)
    assert F.bmin_rises_below_one(1.0, GAMMAS, wobble, INSIDE).verdict.startswith("holds in part")
    assert F.bmin_rises_below_one(1.0, GAMMAS, 3 - GAMMAS, INSIDE).outcome == "does not hold"
    flat = 0.1 + 1e-9 * GAMMAS
    assert F.bmin_rises_below_one(1.0, GAMMAS, flat, INSIDE).outcome == "does not hold"


def test_gamma_restriction_reads_numbers():
    fall = np.where(GAMMAS <= 1.2, GAMMAS / 5, 0.24 - 0.1 * (GAMMAS - 1.2))
    wide = F.bmin_trend(GAMMAS, fall, INSIDE)
    rising_half, falling_half = 0.02 + GAMMAS / 5, np.where(GAMMAS <= 1.2, GAMMAS, 2.4 - GAMMAS)
    assert F.gamma_restriction(1.0, wide, GAMMAS, falling_half, 0.5).verdict.startswith("holds:")
    part = F.gamma_restriction(1.0, wide, GAMMAS, rising_half, 2.5)
    assert part.verdict.startswith("holds in part")
    # contrary input (issue 18): the 1e-9 dip; main read "holds:" off the fall claim's verdict
    # string and called the fall real
    dip = GAMMAS / 5
    dip[-1] = dip[-2] - 1e-9
    none = F.bmin_trend(GAMMAS, dip, INSIDE)
    assert F.gamma_restriction(1.0, none, GAMMAS, rising_half, 0.5).outcome == "does not hold"


def test_gamma_restriction_refuses_unsorted_or_missing_numbers():
    fall = np.where(GAMMAS <= 1.2, GAMMAS / 5, 0.24 - 0.1 * (GAMMAS - 1.2))
    wide = F.bmin_trend(GAMMAS, fall, INSIDE)
    falling_half = np.where(GAMMAS <= 1.2, GAMMAS, 2.4 - GAMMAS)
    # b_crit at Omega/2 given in falling gamma order: its "fall" is the order's
    c = F.gamma_restriction(1.0, wide, GAMMAS[::-1], falling_half[::-1], 0.5)
    assert c.outcome == "not judged" and "rising order" in c.reason
    nan = np.full(len(GAMMAS), np.nan)
    assert F.gamma_restriction(1.0, wide, GAMMAS, nan, 0.5).outcome == "not judged"
    unsorted = F.bmin_trend(GAMMAS[::-1], fall[::-1], INSIDE)
    assert unsorted.reason and unsorted.step.size == 0
    assert F.gamma_restriction(1.0, unsorted, GAMMAS, falling_half, 0.5).outcome == "not judged"
    # NaN beyond the peak: every least b there on the window's edge
    c = F.gamma_restriction(1.0, wide, GAMMAS, falling_half, np.nan)
    assert c.outcome == "holds" and "none (only on the window's edge)" in c.evidence


def test_bmin_falls_beyond_one_is_not_judged_on_nothing():
    nan = np.full(len(GAMMAS), np.nan)
    t = F.bmin_trend(GAMMAS, nan, INSIDE)
    assert t.reason == "no b_min in the window from gamma = 1 on"
    assert F.bmin_falls_beyond_one(1.0, t).outcome == "not judged"
    fall = np.where(GAMMAS <= 1.0, GAMMAS / 5, 0.2 - 0.1 * (GAMMAS - 1.0))
    inf = fall.copy()
    inf[3] = np.inf
    assert F.bmin_falls_beyond_one(1.0, F.bmin_trend(GAMMAS, inf, INSIDE)).outcome == ("not judged")
    # b_min in falling gamma order rises along the list: refused, not read as a rise
    c = F.bmin_falls_beyond_one(1.0, F.bmin_trend(GAMMAS[::-1], fall[::-1], INSIDE))
    assert c.outcome == "not judged" and "rising order" in c.reason


def test_worst_case_at_half_needs_omegas_and_small_gammas():
    # on main np.all of nothing made both "holds"
    assert F.worst_case_at_half((), GAMMAS, []).outcome == "not judged"
    big = GAMMAS[GAMMAS > 0.5]
    c = F.worst_case_at_half((1.0,), big, [np.full(len(big), 0.5)])
    assert c.outcome == "not judged" and c.reason == "no gamma <= 0.5"
    lost = np.where(GAMMAS <= 0.5, np.nan, 0.6)
    assert F.worst_case_at_half((1.0,), GAMMAS, [lost]).outcome == "not judged"


def test_worst_case_drift_without_a_least_b_is_not_judged():
    nan = np.full(len(GAMMAS), np.nan)
    c = F.worst_case_drift(1.0, GAMMAS, nan, INSIDE)
    assert c.outcome == "not judged" and "no least b" in c.reason
    at = np.where(GAMMAS <= 0.5, 0.5, 0.6)
    at[(GAMMAS > 0.5) & (GAMMAS < 1.0)] = np.nan
    assert F.worst_case_drift(1.0, GAMMAS, at, INSIDE).outcome == "not judged"
    assert F.worst_case_drift(1.0, GAMMAS, at[:-1], INSIDE).outcome == "not judged"


def test_bmin_falls_with_Omega_needs_rising_omegas_and_gammas():
    bm = np.outer([3.0, 2.0, 1.0], GAMMAS)
    # on main: no gammas gave 0 of 0 falls, "holds"
    assert F.bmin_falls_with_Omega((0.7, 1.0, 1.2), [], np.zeros((3, 0))).outcome == ("not judged")
    # Omegas in falling order, b_min falling along the list: it rises with Omega, and on
    # main read as a fall ("holds")
    c = F.bmin_falls_with_Omega((1.2, 1.0, 0.7), GAMMAS, bm)
    assert c.outcome == "not judged" and "rising order" in c.reason
    assert F.bmin_falls_with_Omega((0.7, 1.0, 1.2), GAMMAS, bm[:2]).outcome == "not judged"


def test_bmin_rises_below_one_needs_two_gammas_below_one():
    big = GAMMAS[GAMMAS > 1.0]
    c = F.bmin_rises_below_one(1.0, big, big, [False] * len(big))
    assert c.outcome == "not judged" and c.reason == "fewer than two gammas <= 1"
    nan = np.full(len(GAMMAS), np.nan)
    assert F.bmin_rises_below_one(1.0, GAMMAS, nan, INSIDE).outcome == "not judged"
    c = F.bmin_rises_below_one(1.0, GAMMAS[::-1], 3 - GAMMAS[::-1], INSIDE)
    assert c.outcome == "not judged" and "rising order" in c.reason
