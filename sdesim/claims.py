"""The paper's claims as computations: each judge takes measured numbers and returns a
:class:`Claim` whose verdict and evidence are composed from them, so that contrary numbers
give a contrary verdict (tests/sdesim/test_claims.py feeds each one such numbers).

:mod:`sdesim.reproduce` measures the numbers (from the figures' data or a few direct
computations) and calls these.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Claim",
    "secondary_resonance",
    "hierarchy_truncation",
    "eq16_precision",
    "bmin_falls_beyond_one",
    "worst_case_drift",
    "tongue_positions",
]

HOLDS, PART, FAILS = "holds", "holds in part", "does not hold"


@dataclass(frozen=True)
class Claim:
    """One claim, its verdict (``holds`` / ``holds in part`` / ``does not hold``, with a
    qualifier) and the evidence, in words and numbers."""

    claim: str
    verdict: str
    evidence: str


def secondary_resonance(
    rate_small_b: float, small_b: float, b_second: float, omega_second: float, b_principal: float
) -> Claim:
    """Eq. (17): no tongue at omega = Omega for small b at gamma = 0.  Holds when the rate at
    ``small_b`` is negative and the second tongue opens only well above the principal one's tip
    (``b_second > 2 b_principal``)."""
    ok = rate_small_b < 0 and not b_second <= 2 * b_principal  # NaN: no second tongue at all
    verdict = HOLDS + " for small b" if ok else FAILS
    return Claim(
        "No secondary resonance at omega = Omega for small b when gamma = 0 (eq. 17).",
        verdict,
        f"Floquet: growth rate {rate_small_b:+.5f} at omega = Omega, b = {small_b:g}; the second "
        f"tongue opens only from b = {b_second:.4f} (at omega = {omega_second:.4f}), against "
        f"{b_principal:.3f} for the principal one.",
    )


def hierarchy_truncation(
    gamma0: tuple[float, float, float], worst_gamma_positive: float, grid: int, tol: float
) -> Claim:
    """'n = 15 is enough, the method converges quickly': judged at gamma = 0 (``gamma0`` =
    the raw n = 15 and n = 60 abscissae and Floquet's rate at one point) and over a grid of
    ``grid`` points with gamma > 0 (``worst_gamma_positive`` = the largest |rate(15) -
    rate(60)|)."""
    raw15, raw60, floquet = gamma0
    at_zero = abs(raw15 - floquet) <= tol
    above = worst_gamma_positive <= tol
    if at_zero and above:
        verdict = HOLDS
    elif above:
        verdict = PART + ": for gamma > 0; not at gamma = 0, where spurious modes appear"
    else:
        verdict = FAILS
    return Claim(
        "n = 15 is enough: the hierarchy converges quickly.",
        verdict,
        f"Over {grid} points with gamma > 0 the n = 15 and n = 60 rates differ by at most "
        f"{worst_gamma_positive:.2g} (tolerance {tol:.0e}). At gamma = 0, (0.005, 1.5, 0.8, 1), "
        f"the n = 15 matrix's largest real part is {raw15:+.4f} (n = 60: {raw60:+.4f}) while "
        f"Floquet gives {floquet:+.4f}: an eigenvector at the truncation edge, which the checked "
        "hierarchy sets aside.",
    )


def eq16_precision(b: Sequence[float], error: Sequence[float], limit: float = 0.05) -> Claim:
    """'Eq. (16) is precise enough for small b': ``error[i]`` is the larger error of eq. (16)'s
    two tongue edges in omega against Floquet's, as a share of the tongue's width, at depth
    ``b[i]``.  Holds when the error for b <= 0.1 is below ``limit`` and grows with b (it
    vanishes as b -> 0 for a first-order theory)."""
    b_, e_ = np.asarray(b, dtype=float), np.asarray(error, dtype=float)
    small = e_[b_ <= 0.1]
    falls = bool(np.all(np.diff(e_) >= -1e-12))  # error grows with b
    ok = small.size > 0 and float(np.max(small)) < limit and falls
    slope = float(np.polyfit(np.log(b_), np.log(np.maximum(e_, 1e-300)), 1)[0])
    verdict = HOLDS + f" for b <= 0.1 (error below {limit:.0%})" if ok else FAILS
    return Claim(
        "Eq. (16) is precise enough for small b.",
        verdict,
        "Largest error of the tongue's edges in omega against Floquet's, as a share of the "
        "tongue's width: "
        + ", ".join(f"{e:.2%} at b = {x:g}" for x, e in zip(b_, e_, strict=True))
        + f"; it grows like b^{slope:.1f} (the absolute error like b^{slope + 1:.1f}, as "
        "first-order theory leaves it).",
    )


def bmin_falls_beyond_one(
    Omega: float, gammas: Sequence[float], bmin: Sequence[float], at_edge: Sequence[bool]
) -> Claim:
    """'b_min falls for gamma > 1' (Fig. 6), judged apart from the window: a fall among the
    gammas > 1 whose least b lies inside the window (not at its edge) is the bridge's; a fall
    only where the least b sits on the window's edge is the window's."""
    g, bm, edge = np.asarray(gammas), np.asarray(bmin, dtype=float), np.asarray(at_edge, bool)
    peak = int(np.nanargmax(bm))
    beyond = (g > g[peak]) & ~edge
    inside_fall = bool(np.any(np.diff(bm[beyond]) < 0)) if beyond.sum() >= 2 else False
    if beyond.sum() >= 1:
        inside_fall |= bool(bm[beyond][0] < bm[peak])
    edge_fall = bool(np.any(edge & (g > g[peak])))
    if inside_fall:
        verdict = HOLDS + f": b_min peaks at gamma = {g[peak]:g} and falls inside the window"
    elif edge_fall:
        verdict = PART + ": the fall is the window's edge, not the tongue"
    else:
        verdict = FAILS
    shown = [f"{x:g}: {y:.4f}{' (edge)' if e else ''}" for x, y, e in zip(g, bm, edge, strict=True)]
    return Claim(
        f"Omega = {Omega:g}: b_min falls for gamma > 1 (Fig. 6).",
        verdict,
        "b_min by gamma: " + ", ".join(shown[peak:]) + ".",
    )


def worst_case_drift(
    Omega: float,
    gammas: Sequence[float],
    omega_at: Sequence[float],
    at_edge: Sequence[bool],
    band: tuple[float, float] = (0.54, 0.79),
) -> Claim:
    """'For 0.5 < gamma < 1 the worst case drifts from Omega/2 to 0.54-0.79 Omega': the range of
    omega_at / Omega over those gammas (inside the window) against ``band`` (+-0.02)."""
    g, w, edge = np.asarray(gammas), np.asarray(omega_at, dtype=float), np.asarray(at_edge, bool)
    sel = (g > 0.5) & (g < 1.0) & ~edge & np.isfinite(w)
    if not sel.any():
        return Claim(
            f"Omega = {Omega:g}: for 0.5 < gamma < 1 the worst case lies at 0.54-0.79 Omega.",
            FAILS,
            "no least b inside the window for 0.5 < gamma < 1",
        )
    r = w[sel] / Omega
    lo, hi = float(r.min()), float(r.max())
    inside = lo >= band[0] - 0.02 and hi <= band[1] + 0.02 and hi > 0.52
    moved = hi > 0.52
    verdict = (
        HOLDS
        if inside
        else (PART + ": it moves off Omega/2, not into that band" if moved else FAILS)
    )
    return Claim(
        f"Omega = {Omega:g}: for 0.5 < gamma < 1 the worst case lies at 0.54-0.79 Omega.",
        verdict,
        f"omega_at / Omega from {lo:.3f} to {hi:.3f} at gamma = "
        + ", ".join(f"{x:g}" for x in g[sel])
        + " (Fig. 6 data).",
    )


def tongue_positions(
    minima: Sequence[float], expected: Sequence[float] = (0.5, 1.0, 1.5, 2.0), tol: float = 0.05
) -> Claim:
    """'Tongues appear at omega / Omega = 1/2, 1, 2, ... as gamma falls': ``minima`` are the
    omega / Omega of the transition curve's local minima at the smallest gamma charted; each
    expected position must have a minimum within ``tol``.  The paper names 1/2, 1, 2; the
    charts show 3/2 (and 5/2) as well."""
    m = np.asarray(minima, dtype=float)
    found = [bool(np.any(np.abs(m - e) <= tol * e)) for e in expected]
    verdict = HOLDS if all(found) else (PART if any(found) else FAILS)
    if all(found):
        verdict += (
            ": at every half-integer omega / Omega inside the window (the paper names 1/2, 1, "
            "2; the charts show 3/2 as well)"
        )
    return Claim(
        "Tongues appear at omega / Omega = 1/2, 1, 2, ... as gamma falls.",
        verdict,
        "Local minima of the transition curve at omega / Omega = "
        + ", ".join(f"{x:.3f}" for x in m)
        + "; expected "
        + ", ".join(
            f"{e:g} ({'found' if f else 'missing'})" for e, f in zip(expected, found, strict=True)
        )
        + ".",
    )
