"""The judges of eq. (7), eq. (16), eq. (17) and n = 15, on numbers that make each hold and on
contrary ones."""

from sdesim.claims import method as M


def test_secondary_resonance():
    holds = M.secondary_resonance(-0.004, 0.05, 0.14, 1.0, 0.02, 0.5)
    assert holds.outcome == "holds" and "0.0200 (at omega = 0.5000)" in holds.evidence
    # a growing rate at small b, or a second tongue as low as twice the first: does not hold
    assert M.secondary_resonance(+0.001, 0.05, 0.14, 1.0, 0.02, 0.5).outcome == "does not hold"
    assert M.secondary_resonance(-0.004, 0.05, 0.039, 1.0, 0.02, 0.5).outcome == "does not hold"
    # no second tongue at all in the window holds
    assert M.secondary_resonance(-0.004, 0.05, float("nan"), 1.0, 0.02, 0.5).outcome == "holds"


def test_hierarchy_truncation():
    good = M.hierarchy_truncation((-0.005, -0.005, -0.005), 1e-12, 60, 1e-6)
    assert good.verdict == "holds"
    edge = M.hierarchy_truncation((0.057, 0.057, -0.005), 1e-12, 60, 1e-6)
    assert edge.verdict.startswith("holds in part")
    assert M.hierarchy_truncation((0.057, 0.057, -0.005), 1e-3, 60, 1e-6).outcome == (
        "does not hold"
    )


def test_eq16_precision():
    b = [0.05, 0.1, 0.2, 0.3]
    assert M.eq16_precision(b, [0.012, 0.022, 0.045, 0.067]).outcome == "holds"
    assert M.eq16_precision(b, [0.02, 0.04, 0.08, 0.12], limit=0.01).outcome == "does not hold"
    # an error that does not vanish as b falls is not a first-order theory's
    assert M.eq16_precision(b, [0.009, 0.008, 0.007, 0.006]).outcome == "does not hold"
    # 6 % at b = 0.1 is above the 5 % a chart can hide
    assert M.eq16_precision(b, [0.03, 0.06, 0.08, 0.12]).outcome == "does not hold"


def test_eps3_erratum():
    assert M.eps3_erratum(9.1, 0.0153, "x").verdict.startswith("does not hold (erratum)")
    assert M.eps3_erratum(0.0153, 0.0153, "x").verdict == "holds"
    assert M.eps3_erratum(0.0153, 0.0153 * (1 + 1e-6), "x").outcome == "does not hold"


NAN = float("nan")


def test_secondary_resonance_needs_the_principal_tongue():
    # NaN compares False: with no principal tongue "not b_second <= 2 NaN" held on main
    c = M.secondary_resonance(-0.004, 0.05, 0.14, 1.0, NAN, NAN)
    assert c.outcome == "not judged" and "b_principal" in c.reason
    assert M.secondary_resonance(NAN, 0.05, 0.14, 1.0, 0.02, 0.5).outcome == "not judged"
    inf = M.secondary_resonance(-0.004, 0.05, float("inf"), 1.0, 0.02, 0.5)
    assert inf.outcome == "not judged"
    # a second tongue without a place
    assert M.secondary_resonance(-0.004, 0.05, 0.14, NAN, 0.02, 0.5).outcome == "not judged"


def test_eq16_precision_refuses_unsorted_and_empty_depths():
    b, err = [0.05, 0.1, 0.2, 0.3], [0.012, 0.022, 0.045, 0.067]
    # falling depths with falling errors: the error "grows" along the list
    c = M.eq16_precision(b[::-1], err[::-1])
    assert c.outcome == "not judged" and "rising order" in c.reason
    assert M.eq16_precision([], []).reason == "no depths b"
    assert M.eq16_precision([0.2, 0.3], [0.045, 0.067]).reason == "no depth b <= 0.1"
    assert M.eq16_precision(b, [NAN] * 4).outcome == "not judged"
    assert M.eq16_precision(b, err[:3]).outcome == "not judged"
    # a fall below GROWTH_TOL is rounding, not a fall
    wobble = [0.012, 0.022, 0.022 - M.GROWTH_TOL / 2, 0.03]
    assert M.eq16_precision(b, wobble).outcome == "holds"


def test_eps3_erratum_and_truncation_refuse_broken_numbers():
    # eps3 = 0 raised ZeroDivisionError on main
    assert M.eps3_erratum(9.1, 0.0, "x").outcome == "not judged"
    assert M.eps3_erratum(NAN, 0.0153, "x").outcome == "not judged"
    assert M.hierarchy_truncation((NAN, 0.0, 0.0), 1e-12, 60, 1e-6).outcome == "not judged"
    assert M.hierarchy_truncation((0.0, 0.0, 0.0), NAN, 60, 1e-6).outcome == "not judged"
    assert M.hierarchy_truncation((0.0, 0.0, 0.0), 1e-12, 0, 1e-6).outcome == "not judged"
    assert M.hierarchy_truncation((0.0, 0.0, 0.0), 1e-12, 60, 0.0).outcome == "not judged"
