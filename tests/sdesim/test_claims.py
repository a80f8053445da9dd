"""Each claim judge on the numbers that make it hold, and on contrary ones that must not."""

import numpy as np

from sdesim import claims as C

GAMMAS = np.round(np.arange(0.1, 2.0001, 0.1), 2)


def test_secondary_resonance():
    assert C.secondary_resonance(-0.004, 0.05, 0.14, 1.0, 0.02).verdict.startswith("holds")
    # a growing rate at small b, or a second tongue as low as the first: does not hold
    assert C.secondary_resonance(+0.001, 0.05, 0.14, 1.0, 0.02).verdict == "does not hold"
    assert C.secondary_resonance(-0.004, 0.05, 0.03, 1.0, 0.02).verdict == "does not hold"


def test_hierarchy_truncation():
    good = C.hierarchy_truncation((-0.005, -0.005, -0.005), 1e-12, 60, 1e-6)
    assert good.verdict == "holds"
    edge = C.hierarchy_truncation((0.057, 0.057, -0.005), 1e-12, 60, 1e-6)
    assert edge.verdict.startswith("holds in part")
    assert C.hierarchy_truncation((0.057, 0.057, -0.005), 1e-3, 60, 1e-6).verdict == "does not hold"


def test_eq16_precision():
    b = [0.05, 0.1, 0.2, 0.3]
    assert C.eq16_precision(b, [0.012, 0.022, 0.045, 0.067]).verdict.startswith("holds")
    assert C.eq16_precision(b, [0.02, 0.04, 0.08, 0.12], limit=0.01).verdict == "does not hold"
    # an error that does not vanish as b falls is not a first-order theory's
    assert C.eq16_precision(b, [0.009, 0.008, 0.007, 0.006]).verdict == "does not hold"


def test_bmin_falls_beyond_one():
    rise = np.minimum(GAMMAS, 1.2) / 5
    fall = np.where(GAMMAS <= 1.2, rise, 0.24 - 0.1 * (GAMMAS - 1.2))
    inside = C.bmin_falls_beyond_one(0.7, GAMMAS, fall, [False] * len(GAMMAS))
    assert inside.verdict.startswith("holds:")
    # the fall only where the least b sits on the window's edge
    edge = GAMMAS > 1.2
    assert C.bmin_falls_beyond_one(0.7, GAMMAS, fall, edge).verdict.startswith("holds in part")
    # no fall at all
    assert C.bmin_falls_beyond_one(0.7, GAMMAS, GAMMAS, [False] * len(GAMMAS)).verdict == (
        "does not hold"
    )


def test_worst_case_drift():
    at = np.where(GAMMAS <= 0.5, 0.5, 0.5 + 0.3 * (GAMMAS - 0.5))
    edge = [False] * len(GAMMAS)
    assert C.worst_case_drift(1.0, GAMMAS, at, edge).verdict == "holds"
    # stays at Omega / 2
    assert C.worst_case_drift(1.0, GAMMAS, np.full(len(GAMMAS), 0.5), edge).verdict == (
        "does not hold"
    )
    # moves far past the band
    far = np.where(GAMMAS <= 0.5, 0.5, 1.5)
    assert C.worst_case_drift(1.0, GAMMAS, far, edge).verdict.startswith("holds in part")


def test_tongue_positions():
    assert C.tongue_positions([0.5, 1.0, 1.5, 2.0]).verdict.startswith("holds")
    assert C.tongue_positions([0.5, 1.0]).verdict == "holds in part"
    assert C.tongue_positions([0.3, 0.7]).verdict == "does not hold"
