"""Section 6's two judges: the paper's model, and the model with the walkers' own damping."""

import numpy as np

from sdesim.claims import bridge as B

G = (0.1, 0.5, 1.0)
BAND = (0.35, 0.6)


def test_millennium_in_the_papers_model():
    assert B.millennium_inevitable("x", 0.48, BAND, 850, G, [100, 200, 300]).verdict == "holds"
    part = B.millennium_inevitable("x", 0.48, BAND, 850, G, [100, 2000, np.nan])
    assert part.verdict.startswith("holds in part")
    far = B.millennium_inevitable("x", 0.48, BAND, 850, G, [18316, 34470, 62044])
    assert far.verdict.startswith("does not hold with these inputs")
    out = B.millennium_inevitable("x", 0.9, BAND, 850, G, [100, 200, 300])
    assert out.verdict.startswith("does not hold: the mode lies outside")
    assert far.in_paper and "walkers" not in far.evidence


def test_millennium_with_the_walkers_damping_is_its_own_row():
    # contrary input (issue 18): main folded the walkers' damping into the paper's row, whose
    # one verdict ("does not hold ... the crowd is above it") contradicted its own evidence
    c = B.millennium_with_walkers("x", 0.48, BAND, 850, 0.1, 40.5, 40.5)
    assert c.outcome == "holds" and not c.in_paper
    assert c.text.startswith("(not in the paper)")
    assert B.millennium_with_walkers("x", 0.48, BAND, 30, 0.1, 40.5, 40.5).outcome == (
        "does not hold"
    )
    assert B.millennium_with_walkers("x", 0.9, BAND, 850, 0.1, 40.5, 40.5).verdict.endswith(
        "outside the band"
    )


def test_millennium_is_not_inevitable_at_no_gammas():
    # loophole (issue 24): .all() of nothing made it "holds"
    c = B.millennium_inevitable("x", 0.48, BAND, 850, (), [])
    assert c.outcome == "not judged" and c.reason == "no gammas"


def test_a_negative_critical_crowd_is_no_crowd():
    # loophole (issue 24): a critical crowd of -5 (or -3 with the walkers) held
    c = B.millennium_inevitable("x", 0.48, BAND, 850, G, [100, -5, 300])
    assert c.outcome == "not judged" and "-5 is no crowd" in c.reason
    w = B.millennium_with_walkers("x", 0.48, BAND, 850, 0.1, -3, 40.5)
    assert w.outcome == "not judged" and "-3 is no crowd" in w.reason and not w.in_paper
    assert B.millennium_with_walkers("x", 0.48, BAND, 850, 0.1, 0.0, 40.5).outcome == ("not judged")


def test_the_millennium_judges_refuse_broken_numbers():
    inf = B.millennium_inevitable("x", 0.48, BAND, 850, G, [100, np.inf, 300])
    assert inf.outcome == "not judged" and "infinite" in inf.reason
    assert B.millennium_inevitable("x", np.nan, BAND, 850, G, [100, 200, 300]).outcome == (
        "not judged"
    )
    assert B.millennium_inevitable("x", 0.48, (0.6, 0.35), 850, G, [1, 2, 3]).outcome == (
        "not judged"
    )
    assert B.millennium_inevitable("x", 0.48, BAND, 850, G, [100, 200]).outcome == "not judged"
    # NaN everywhere is "no crowd destabilises it": judged, and it does not hold
    none = B.millennium_inevitable("x", 0.48, BAND, 850, G, [np.nan] * 3)
    assert none.outcome == "does not hold" and "0.1: none" in none.evidence
    assert B.millennium_with_walkers("x", 0.48, BAND, 850, np.nan, 40.5, 40.5).outcome == (
        "not judged"
    )
