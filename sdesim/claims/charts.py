"""Judges of the paper's claims about Figs. 3-5: the bridge is less likely to lose stability at
omega = Omega/2 for gamma > 1; tongues appear at omega/Omega = 1/2, 1, 2, ... as gamma falls;
and (not in the paper) the shading above the transition curve is all unstable."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sdesim.claims.contract import (
    check,
    count,
    first,
    floats,
    not_judged,
    number,
    numbers,
    rising,
    same_size,
    texts,
)
from sdesim.claims.verdict import (
    FAILS,
    FIGS345,
    HOLDS,
    NOT_JUDGED,
    PART,
    STEP_TOL,
    Claim,
    rises,
)

#: The positions the paper names ("resonance points occur gradually at omega/Omega = 1/2, 1,
#: 2, ...").
NAMED_TONGUES = (0.5, 1.0, 2.0)
#: A dip "is at" k/2 when within this share of it.  The dips are read on a grid of 0.025 rad/s
#: (half a cell: 2.5 % of Omega/2 at Omega = 1), and a Mathieu tongue's centre moves up in
#: omega by O(b^2) as b grows (for k = 2 to (omega/Omega)^2 = 1 + b^2/6); the tips here open at
#: b = 0.03-0.75, so the higher tongues sit 2-5 % above k/2.
TONGUE_TOL = 0.05


def less_stable_below_one(
    Omega: float, gammas: Sequence[float], b_at_half: Sequence[float]
) -> Claim:
    """'When gamma > 1 the bridge is less likely to lose its stability near omega = Omega/2'
    (Figs. 3-5): ``b_at_half[j]`` is b_crit at omega = Omega/2 for ``gammas[j]`` (NaN: stable
    in the whole window, above every number).  Holds when b_crit there rises with gamma at
    every step (beyond :data:`~sdesim.claims.verdict.STEP_TOL`); in part when every gamma > 1
    needs more b than every gamma <= 1 (by more than the step tolerance) though not at every
    step; not judged without gammas on both sides of 1, on gammas not rising, on a b_crit
    that is infinite or NaN at every gamma <= 1 (stable in the whole window there: nothing
    to be less likely than), or one b_crit short of or beyond one a gamma."""
    claim = (
        f"Omega = {Omega:g}: for gamma > 1 the bridge is less likely to lose stability at "
        "omega = Omega/2."
    )
    why = first(
        number("Omega", Omega, low=0.0, strict=True),
        numbers("gammas", gammas),
        rising("gammas", gammas),
        numbers("b_crit values", b_at_half, all_nan=True),
        same_size("gammas and b_crit values", gammas, b_at_half),
    )
    if why:
        return not_judged(claim, why, FIGS345)
    g, b = np.asarray(gammas, dtype=float), np.asarray(b_at_half, dtype=float)
    b_ = np.where(np.isfinite(b), b, np.inf)
    above = g > 1.0
    shown = ", ".join(
        f"{x:g}: {v:.4f}" if np.isfinite(v) else f"{x:g}: > 1"
        for x, v in zip(g[::2], b[::2], strict=True)
    )
    evidence = f"b_crit at omega = Omega/2 by gamma: {shown}."
    if above.any() and not above.all() and np.isnan(b[~above]).all():
        reason = ": no gamma <= 1 loses stability at Omega/2 inside the window"
        return Claim(claim, NOT_JUDGED, evidence, reason, FIGS345)
    if not above.any() or above.all():
        return Claim(claim, NOT_JUDGED, evidence, ": no gammas on both sides of 1", FIGS345)
    if rises(b):
        outcome, qualifier = HOLDS, ""
    elif np.min(b_[above]) > np.max(b_[~above]) + STEP_TOL:
        outcome = PART
        qualifier = ": every gamma > 1 needs more b than every gamma <= 1, not monotonically"
    else:
        outcome, qualifier = FAILS, ""
    return Claim(claim, outcome, evidence, qualifier, FIGS345)


def _tongues_refusal(
    gammas: Sequence[float], dips: Sequence[Sequence[float]], window: float
) -> str:
    rows = [floats(r) for r in dips] if isinstance(dips, Sequence) else [None]
    return first(
        numbers("gammas", gammas, size=2),
        check(gammas, lambda v: np.unique(v).size == v.size, "a gamma is repeated"),
        "" if len(rows) == len(gammas) else "the dips are not one list a gamma",
        "" if all(r is not None and r.ndim == 1 for r in rows) else "the dips are not lists",
        first(*(numbers("dips", r) for r in rows if r is not None and r.ndim == 1 and r.size)),
        number("window", window, low=0.0, strict=True),
    )


def tongue_positions(
    gammas: Sequence[float], dips: Sequence[Sequence[float]], window: float
) -> Claim:
    """'Resonance points occur gradually at omega/Omega = 1/2, 1, 2, ... as gamma falls':
    ``dips[j]`` are the omega/Omega of the transition curve's local minima (the tongues'
    tips) at ``gammas[j]``, on a window reaching omega/Omega = ``window``.

    Holds when, at the smallest gamma, each of :data:`NAMED_TONGUES` has a dip within
    :data:`TONGUE_TOL` and the number of dips grows (never falls) as gamma falls; in part when
    some of them do; not judged when a named position lies beyond the window, on fewer than
    two distinct gammas (nothing can appear as gamma falls), or on dips or a window that are
    not finite numbers (the gammas are sorted here, their dips with them)."""
    claim = "Tongues appear at omega / Omega = 1/2, 1, 2, ... as gamma falls."
    why = _tongues_refusal(gammas, dips, window)
    if why:
        return not_judged(claim, why, FIGS345)
    order = np.argsort(gammas)
    g = np.asarray(gammas, dtype=float)[order]
    d = [np.asarray(dips[i], dtype=float) for i in order]
    shown = "; ".join(
        f"gamma = {x:g}: " + (", ".join(f"{v:.3f}" for v in row) if row.size else "none")
        for x, row in zip(g, d, strict=True)
    )
    evidence = f"Local minima of the transition curve at omega / Omega (window to {window:g}): "
    if max(NAMED_TONGUES) * (1 + TONGUE_TOL) > window:  # a dip needs room inside the window
        return Claim(
            claim, NOT_JUDGED, evidence + shown + ".", ": the window is too narrow", FIGS345
        )
    near = [d[0][np.abs(d[0] - e) <= TONGUE_TOL * e] for e in NAMED_TONGUES]
    found = [bool(m.size) for m in near]
    counts = [row.size for row in d]
    gradual = bool(np.all(np.diff(counts) <= 0)) and counts[0] > counts[-1]
    named = ", ".join(
        f"{e:g} ({f'at {m[0]:.3f}' if m.size else 'missing'})"
        for e, m in zip(NAMED_TONGUES, near, strict=True)
    )
    if all(found) and gradual:
        outcome = HOLDS
    elif any(found) or gradual:
        outcome = PART
    else:
        outcome = FAILS
    qualifier = (
        f": {sum(found)} of the {len(found)} named positions at gamma = {g[0]:g}; the number "
        f"of tongues {'grows' if gradual else 'does not grow'} as gamma falls "
        f"({' <- '.join(str(c) for c in counts[::-1])} from gamma = {g[-1]:g} to {g[0]:g})"
    )
    return Claim(
        claim,
        outcome,
        evidence + shown + f". Named positions at gamma = {g[0]:g}: {named} (within "
        f"{TONGUE_TOL:.0%}).",
        qualifier,
        FIGS345,
    )


def _returns_refusal(checked: int, stable: int, where: Sequence[str], charts: int) -> str:
    why = first(
        count("points checked", checked, 1),
        count("charts", charts, 1),
        count("stable points", stable, 0),
        texts("places", where),
    )
    if why:
        return why
    if stable > checked:
        return f"{stable} stable points of {checked} checked"
    return "more places than stable points" if len(where) > stable else ""


def stability_returns(checked: int, stable: int, where: Sequence[str], charts: int) -> Claim:
    """(not in the paper) 'The shaded region, from the transition curve up to b = 1, is all
    unstable': the charts shade from the first loss of stability in b to the window's top,
    which assumes that stability never returns above it.  ``checked`` grid points above the
    curves of ``charts`` charts were tested (:func:`sdesim.reproduce.curves.scan_above`) and
    ``stable`` of them were stable (at ``where``).  Holds when none was: one stable point
    is stability that returns, which the shading would hide.  Not judged on no point checked
    or no chart (nothing was looked at), or on counts that contradict each other (more
    stable points than checked ones, more places than stable points)."""
    claim = (
        "Above the transition curve stability does not return: the charts' shading from the "
        "curve to b = 1 is all unstable (Figs. 3-5)."
    )
    why = _returns_refusal(checked, stable, where, charts)
    if why:
        return not_judged(claim, why, FIGS345, in_paper=False)
    return Claim(
        claim,
        HOLDS if stable == 0 else FAILS,
        f"A second scan above the curve of the {charts} charts: of the {checked} points of the "
        "shading grid above the curve, those the determinant's sign does not prove unstable "
        f"were checked with the full growth rate; {stable} stable"
        + (f" (at {', '.join(where[:5])}{', ...' if len(where) > 5 else ''})" if where else "")
        + ".",
        "" if stable == 0 else f": stability returns at {stable} points",
        FIGS345,
        in_paper=False,
    )
