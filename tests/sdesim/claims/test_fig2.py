"""Fig. 2's judge: eta moves the curves without changing their shape."""

from sdesim.claims import fig2 as F

ETAS, GAMMAS = (0.005, 0.01, 0.02), (0.1, 0.5)
BM = [[0.03, 0.05, 0.09], [0.1, 0.12, 0.15]]
AREA = [[0.3, 0.28, 0.25], [0.2, 0.19, 0.17]]


def test_eta_moves_curves_holds_on_a_shift():
    width = [[0.2, 0.2, 0.21], [0.3, 0.29, 0.3]]
    c = F.eta_moves_curves(ETAS, GAMMAS, BM, width, AREA)
    assert c.outcome == "holds" and "+5%" in c.evidence


def test_a_monotone_30_percent_narrowing_is_a_change_of_shape():
    # contrary input (issue 18): the widths of the report at gamma = 0.5 and 1, falling by 30 %
    # with eta; the judge of main said "the tongue's width barely changes"
    width = [[0.250, 0.212, 0.175], [float("nan"), 1.523, 1.049]]
    c = F.eta_moves_curves(ETAS, GAMMAS, BM, width, AREA)
    assert c.outcome == "holds in part"
    assert "the shape holds (width within 10%) at 0" in c.verdict
    assert "-30%" in c.evidence


def test_a_single_measurable_width_cannot_show_the_shape():
    width = [[0.2, 0.2, 0.2], [float("nan"), float("nan"), 1.0]]
    c = F.eta_moves_curves(ETAS, GAMMAS, BM, width, AREA)
    assert c.outcome == "holds in part" and "shape not measured" in c.evidence


def test_a_larger_eta_with_a_lower_threshold_and_larger_area_does_not_hold():
    width = [[0.2, 0.2, 0.21], [0.3, 0.29, 0.3]]
    rev = [r[::-1] for r in BM], [r[::-1] for r in AREA]
    assert F.eta_moves_curves(ETAS, GAMMAS, rev[0], width, rev[1]).outcome == "does not hold"
    # a rise of 1e-9 is no rise
    flat = [[0.03, 0.03 + 1e-9, 0.03 + 2e-9], [0.1, 0.1 + 1e-9, 0.1 + 2e-9]]
    c = F.eta_moves_curves(ETAS, GAMMAS, flat, width, AREA)
    assert "b_min rises at 0 of 2" in c.verdict


WIDTH = [[0.2, 0.2, 0.21], [0.3, 0.29, 0.3]]


def test_no_gammas_is_not_judged():
    # loophole (issue 24): np.all of nothing made it "holds"
    c = F.eta_moves_curves(ETAS, (), [], [], [])
    assert c.outcome == "not judged" and c.reason == "no gammas"


def test_etas_in_falling_order_are_refused():
    # loophole (issue 24): the etas given falling with rows that fall along them: read from
    # left to right b_min "rises" and the area "shrinks" as eta falls, and main said "holds"
    rev = lambda t: [r[::-1] for r in t]  # noqa: E731
    c = F.eta_moves_curves(ETAS[::-1], GAMMAS, rev(BM), rev(WIDTH), rev(AREA))
    assert c.outcome == "not judged" and "rising order" in c.reason
    # the same numbers in rising order are judged
    assert F.eta_moves_curves(ETAS, GAMMAS, BM, WIDTH, AREA).outcome == "holds"


def test_an_area_shrinking_by_1e12_does_not_shrink():
    # loophole (issue 24): np.diff < 0 counted a step of -1e-12 as a shrinking region
    flat = [[0.3, 0.3 - 1e-12, 0.3 - 2e-12], [0.2, 0.2 - 1e-12, 0.2 - 2e-12]]
    c = F.eta_moves_curves(ETAS, GAMMAS, BM, WIDTH, flat)
    assert c.outcome == "holds in part" and "the area shrinks at 0" in c.verdict
    # a step of 2 AREA_TOL counts
    small = [[0.3, 0.3 - 2 * F.AREA_TOL, 0.3 - 4 * F.AREA_TOL]] * 2
    assert F.eta_moves_curves(ETAS, GAMMAS, BM, WIDTH, small).outcome == "holds"


def test_broken_tables_are_not_judged():
    nan = float("nan")
    c = F.eta_moves_curves(ETAS, GAMMAS, BM, WIDTH, [[nan] * 3, [0.2, 0.19, 0.17]])
    assert c.outcome == "not judged" and "area table hold NaN" in c.reason
    c = F.eta_moves_curves(ETAS, GAMMAS, [[nan] * 3, BM[1]], WIDTH, AREA)
    assert c.reason == "no b_min at any eta for gamma = 0.1"
    assert F.eta_moves_curves(ETAS, GAMMAS, BM, WIDTH, AREA[:1]).outcome == "not judged"
    assert F.eta_moves_curves(ETAS[:1], GAMMAS, BM, WIDTH, AREA).outcome == "not judged"
    inf = [[0.2, float("inf"), 0.2], WIDTH[1]]
    assert F.eta_moves_curves(ETAS, GAMMAS, BM, inf, AREA).outcome == "not judged"
