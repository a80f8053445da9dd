"""Judges of the paper's claims about Fig. 6 (b_min against gamma): the worst case sits at
omega = Omega/2 (and, a claim the paper's text does not make, drifts to 0.54-0.79 Omega for
0.5 < gamma < 1); b_min falls as Omega rises;
it rises with gamma below 1 and falls beyond; and the paper's restriction to 0 < gamma < 1.

The b_min values are judged by their steps (:func:`~sdesim.claims.verdict.steps`, beyond
:data:`~sdesim.claims.verdict.STEP_TOL`); a step with an end where the least b sits on the
window's edge (``at_edge``) measures the window, not the tongue, and is counted apart.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sdesim.claims.contract import (
    check,
    first,
    floats,
    not_judged,
    number,
    numbers,
    rising,
    same_size,
)
from sdesim.claims.verdict import (
    FAILS,
    FIG6,
    HOLDS,
    NOT_JUDGED,
    PART,
    STEP_TOL,
    Claim,
    rises,
    steps,
)

#: The worst case "is at" Omega/2 when omega_at / Omega is within this of 1/2.  The least b is
#: located by minimisation to 1e-6 in omega, so the tolerance is the model's, not the grid's:
#: it is about the principal tongue's half-width at b = 0.2 (eq. 16: 0.474-0.524), the size
#: of Fig. 6's largest b_min; a least b that close to 1/2 lies in the principal tongue.
HALF_TOL = 0.03
#: The band the worst case drifts into for 0.5 < gamma < 1, its ends as quoted for the paper.
DRIFT_BAND = (0.54, 0.79)
#: A gamma counts as "from ``start`` on" down to this below it: the grids are built as
#: ``np.round(np.arange(...), 2)``, exact to rounding (1e-16), and 1e-12 is far below the
#: grid's 0.1 spacing, so it admits ``start`` itself and nothing else.
GAMMA_TOL = 1e-12


@dataclass(frozen=True)
class BMinTrend:
    """b_min's course along gamma from ``start`` on (one Omega, one window).

    Attributes
    ----------
    gammas, bmin : ndarray, shape (n,)
        The gammas >= ``start`` [1/sqrt(s)] and their b_min (NaN: none in the window).
    at_edge : ndarray of bool, shape (n,)
    step : ndarray of int, shape (n - 1,)
        Each step as +1 (rise), -1 (fall) or 0 (within the tolerance).
    edge_step : ndarray of bool, shape (n - 1,)
        The step has an end on the window's edge.
    peak : float
        The gamma of the largest b_min from ``start`` on.
    rise : float
        b_min(peak) - b_min(start): how far b_min rises first.
    """

    start: float
    gammas: np.ndarray
    bmin: np.ndarray
    at_edge: np.ndarray
    step: np.ndarray
    edge_step: np.ndarray
    peak: float
    rise: float
    reason: str = ""
    """Why the course cannot be judged ("" when it can): :func:`bmin_trend`'s refusal."""

    @property
    def falls_inside(self) -> int:
        """Falls with both ends inside the window (the tongue's own fall)."""
        return int(np.sum((self.step < 0) & ~self.edge_step))

    @property
    def falls_at_edge(self) -> int:
        return int(np.sum((self.step < 0) & self.edge_step))

    @property
    def rises(self) -> int:
        return int(np.sum(self.step > 0))


def _trend_refusal(gammas: Sequence[float], bmin: Sequence[float], at_edge: Sequence[bool]) -> str:
    return first(
        numbers("gammas", gammas),
        rising("gammas", gammas),
        numbers("b_min values", bmin, all_nan=True),
        same_size("gammas, b_min values and edge flags", gammas, bmin, at_edge),
    )


def bmin_trend(
    gammas: Sequence[float],
    bmin: Sequence[float],
    at_edge: Sequence[bool],
    start: float = 1.0,
) -> BMinTrend:
    """:class:`BMinTrend` of b_min from gamma = ``start`` on (gammas rising).  Numbers that
    cannot be judged (:mod:`~sdesim.claims.contract`: no gammas, gammas not rising, an
    infinite b_min, lengths that differ, no b_min in the window from ``start`` on) give an
    empty course with its ``reason``."""
    nan = float("nan")
    empty = np.zeros(0, dtype=int)
    why = _trend_refusal(gammas, bmin, at_edge)
    if why:
        z = np.zeros(0)
        return BMinTrend(start, z, z, empty.astype(bool), empty, empty.astype(bool), nan, nan, why)
    g = np.asarray(gammas, dtype=float)
    sel = g >= start - GAMMA_TOL
    gs, bm = g[sel], np.asarray(bmin, dtype=float)[sel]
    edge = np.asarray(at_edge, dtype=bool)[sel]
    if gs.size == 0 or not np.isfinite(bm).any():
        why = f"no {'gamma' if gs.size == 0 else 'b_min in the window'} from gamma = {start:g} on"
        return BMinTrend(start, gs, bm, edge, empty, empty.astype(bool), nan, nan, why)
    k = int(np.nanargmax(bm))
    return BMinTrend(
        start, gs, bm, edge, steps(bm), edge[:-1] | edge[1:], float(gs[k]), float(bm[k] - bm[0])
    )


def bmin_falls_beyond_one(Omega: float, trend: BMinTrend) -> Claim:
    """'When gamma > 1, b_min decreases as gamma increases' (Fig. 6), on the steps of
    ``trend`` (:func:`bmin_trend` from gamma = 1).  Holds when b_min falls at every step
    beyond gamma = 1 and at least one fall lies inside the window; in part when it first rises
    beyond gamma = 1 (a peak above 1) and then falls, or falls only where the least b sits on
    the window's edge; does not hold when it never falls.  Not judged on the trend's own
    refusal (:attr:`BMinTrend.reason`) or fewer than two gammas from 1 on."""
    t = trend
    claim = f"Omega = {Omega:g}: b_min falls for gamma > 1 (Fig. 6)."
    why = first(number("Omega", Omega, low=0.0, strict=True), t.reason)
    if why:
        return not_judged(claim, why, FIG6)
    if t.gammas.size < 2:
        return Claim(claim, NOT_JUDGED, "fewer than two gammas >= 1.", ": no gamma > 1", FIG6)
    shown = [
        f"{x:g}: {y:.4f}{' (edge)' if e else ''}"
        for x, y, e in zip(t.gammas, t.bmin, t.at_edge, strict=True)
    ]
    if t.falls_inside + t.falls_at_edge == 0:
        outcome, qualifier = FAILS, ": b_min does not fall beyond gamma = 1"
    elif t.rises == 0 and t.falls_inside > 0:
        outcome = HOLDS
        qualifier = (
            f": b_min does not rise beyond gamma = 1 and falls ({t.falls_inside} steps inside "
            f"the window, {t.falls_at_edge} at its edge)"
        )
    elif t.falls_inside == 0:
        outcome, qualifier = PART, ": it falls only where the least b sits on the window's edge"
    else:
        outcome = PART
        qualifier = (
            f": b_min first rises, by {t.rise:.4f} to its peak at gamma = {t.peak:g}, then "
            f"falls ({t.falls_inside} steps inside the window, {t.falls_at_edge} at its edge)"
        )
    return Claim(claim, outcome, "b_min by gamma: " + ", ".join(shown) + ".", qualifier, FIG6)


def worst_case_drift(
    Omega: float,
    gammas: Sequence[float],
    omega_at: Sequence[float],
    at_edge: Sequence[bool],
    band: tuple[float, float] = DRIFT_BAND,
) -> Claim:
    """'For 0.5 < gamma < 1 the worst case drifts from Omega/2 to 0.54-0.79 Omega': each
    omega_at / Omega at the gammas strictly between 0.5 and 1 against ``band``
    (:data:`DRIFT_BAND`, its ends as quoted, no widening).  Holds when every one lies in the
    band (inside the window); in part when some do; does not hold when none does (a least b on
    the window's edge is not in the band).  The band is not in the paper's text (an earlier
    reading of Fig. 6 attributed it to the paper), so the claim is marked not in the paper.

    A NaN omega_at (no least b in the window) is not in the band; not judged when no gamma
    lies in 0.5 < gamma < 1, when none of them has a least b, or on an infinite number or
    lengths that differ."""
    claim = (
        f"Omega = {Omega:g}: for 0.5 < gamma < 1 the worst case lies at "
        f"{band[0]:.2f}-{band[1]:.2f} Omega."
    )
    why = first(
        number("Omega", Omega, low=0.0, strict=True),
        numbers("band", band, size=2),
        numbers("gammas", gammas),
        numbers("omega_at values", omega_at, all_nan=True),
        same_size("gammas, omega_at values and edge flags", gammas, omega_at, at_edge),
    )
    if why:
        return not_judged(claim, why, FIG6, in_paper=False)
    g, w = np.asarray(gammas, dtype=float), np.asarray(omega_at, dtype=float)
    edge = np.asarray(at_edge, dtype=bool)
    sel = (g > 0.5) & (g < 1.0)
    if not sel.any():
        reason = ": no gamma with 0.5 < gamma < 1"
        return Claim(claim, NOT_JUDGED, "no gamma with 0.5 < gamma < 1.", reason, FIG6, False)
    if np.isnan(w[sel]).all():
        return not_judged(claim, "no least b in the window at 0.5 < gamma < 1", FIG6, False)
    r = w[sel] / Omega
    inside = (r >= band[0]) & (r <= band[1]) & ~edge[sel]
    n, k = int(inside.sum()), int(sel.sum())
    outcome = HOLDS if n == k else (PART if n else FAILS)
    qualifier = "" if n == k else f": at {n} of the {k} gammas"
    shown = ", ".join(
        f"{x:g}: {v:.2f}{' (edge)' if e else ''}"
        for x, v, e in zip(g[sel], r, edge[sel], strict=True)
    )
    return Claim(
        claim,
        outcome,
        f"omega_at / Omega by gamma: {shown} (Fig. 6 data).",
        qualifier,
        FIG6,
        in_paper=False,
    )


def _at_half_refusal(
    Omegas: Sequence[float],
    gammas: Sequence[float],
    omega_at: Sequence[Sequence[float]],
    tol: float,
) -> str:
    why = first(
        numbers("Omegas", Omegas),
        check(Omegas, lambda v: v > 0, "an Omega is not above 0"),
        numbers("gammas", gammas),
        check(gammas, lambda v: np.any(v <= 0.5), "no gamma <= 0.5"),
        number("tol", tol, low=0.0, strict=True),
        numbers("omega_at table", omega_at, all_nan=True, ndim=2),
    )
    at = floats(omega_at)
    if why or at is None or at.shape != (len(Omegas), len(gammas)):
        return why or "the omega_at table is not one row an Omega, one column a gamma"
    small = at[:, np.asarray(gammas, dtype=float) <= 0.5]
    return "" if np.isfinite(small).all() else "an omega_at at gamma <= 0.5 is not a number"


def worst_case_at_half(
    Omegas: Sequence[float],
    gammas: Sequence[float],
    omega_at: Sequence[Sequence[float]],
    tol: float = HALF_TOL,
) -> Claim:
    """'The worst case is omega = Omega/2': ``omega_at[i][j]`` is where the least b lies at
    ``Omegas[i]``, ``gammas[j]``.  Holds when omega_at / Omega is within ``tol``
    (:data:`HALF_TOL`) of 1/2 for every gamma <= 0.5 (the paper's regime of small phase noise)
    at every Omega; in part when it is so at some Omegas only.  Not judged with no Omega, no
    gamma <= 0.5, a table that is not one row an Omega and one column a gamma, an omega_at
    at gamma <= 0.5 that is not a number (the least b located nowhere), or a tolerance that
    is not positive."""
    claim = "The worst case (least b_min) is at omega = Omega/2."
    why = _at_half_refusal(Omegas, gammas, omega_at, tol)
    if why:
        return not_judged(claim, why, FIG6)
    g = np.asarray(gammas, dtype=float)
    small = g <= 0.5
    lines, ok = [], []
    j1 = int(np.argmin(np.abs(g - 1.0)))
    for Om, row in zip(Omegas, omega_at, strict=True):
        r = np.asarray(row, dtype=float) / Om
        rs = r[small]
        ok.append(bool(np.all(np.abs(rs - 0.5) < tol)))
        lines.append(
            f"Omega = {Om:g}: omega_at/Omega in [{np.nanmin(rs):.3f}, {np.nanmax(rs):.3f}] for "
            f"gamma <= 0.5; {r[j1]:.3f} at gamma = {g[j1]:g}"
        )
    if all(ok):
        outcome = HOLDS
        qualifier = " for gamma <= 0.5; the least b moves away from Omega/2 as gamma grows"
    else:
        outcome = PART if any(ok) else FAILS
        qualifier = f": at {sum(ok)} of {len(ok)} Omegas" if any(ok) else ""
    return Claim(
        claim,
        outcome,
        "; ".join(lines) + " (Fig. 6 data).",
        qualifier,
        FIG6,
    )


def bmin_falls_with_Omega(
    Omegas: Sequence[float], gammas: Sequence[float], bmin: Sequence[Sequence[float]]
) -> Claim:
    """'b_min falls as Omega rises from 0.7 to 1.2': ``bmin[i][j]`` at ``Omegas[i]`` (rising),
    ``gammas[j]``; counts the gammas at which b_min falls (beyond
    :data:`~sdesim.claims.verdict.STEP_TOL`) from each Omega to the next.  Not judged on
    fewer than two Omegas, Omegas not rising, no gammas, a table that is not one row an Omega
    and one column a gamma, an infinite b_min or none at all."""
    why = first(
        numbers("Omegas", Omegas, size=2),
        rising("Omegas", Omegas),
        numbers("gammas", gammas),
        numbers("b_min table", bmin, nan=True, ndim=2),
    )
    v = floats(bmin)
    if not why and (v is None or v.shape != (len(Omegas), len(gammas))):
        why = "the b_min table is not one row an Omega, one column a gamma"
    if why:
        return not_judged("b_min falls as Omega rises.", why, FIG6)
    bm = np.asarray(bmin, dtype=float)
    falls = np.array([bool(np.all(steps(bm[:, j]) < 0)) for j in range(bm.shape[1])])
    n, k = int(falls.sum()), falls.size
    outcome = HOLDS if n == k else (PART if n else FAILS)
    miss = [f"{x:g}" for x, f in zip(gammas, falls, strict=True) if not f]
    return Claim(
        f"b_min falls as Omega rises from {Omegas[0]:g} to {Omegas[-1]:g}.",
        outcome,
        f"b_min falls from each Omega to the next at {n} of the {k} gammas of Fig. 6's grid"
        + (f" (not at gamma = {', '.join(miss)})" if miss else "")
        + f"; at gamma = {gammas[0]:g}: "
        + " > ".join(f"{v:.4f}" for v in bm[:, 0])
        + ". By the time-rescaling invariance stability depends on (omega/Omega, b, "
        "eta/Omega, gamma^2/Omega): a larger Omega means relatively weaker damping and phase "
        "noise.",
        f": at {n} of {k} gammas" if 0 < n < k else "",
        FIG6,
    )


def bmin_rises_below_one(
    Omega: float, gammas: Sequence[float], bmin: Sequence[float], at_edge: Sequence[bool]
) -> Claim:
    """'b_min rises with gamma for gamma < 1' (Fig. 6): at every step of the grid up to
    gamma = 1 (beyond :data:`~sdesim.claims.verdict.STEP_TOL`); in part when it rises overall
    (first to last) but not at every step.  Not judged on gammas not rising, fewer than two
    gammas <= 1, an infinite b_min, no b_min in the window at gamma <= 1, or lengths that
    differ."""
    claim = f"Omega = {Omega:g}: b_min rises with gamma for gamma < 1 (Fig. 6)."
    why = first(
        number("Omega", Omega, low=0.0, strict=True),
        numbers("gammas", gammas),
        rising("gammas", gammas),
        check(gammas, lambda v: np.sum(v <= 1.0) >= 2, "fewer than two gammas <= 1"),
        numbers("b_min values", bmin, all_nan=True),
        same_size("gammas, b_min values and edge flags", gammas, bmin, at_edge),
    )
    if not why and np.isnan(np.asarray(bmin, dtype=float)[np.asarray(gammas) <= 1.0]).all():
        why = "no b_min in the window at gamma <= 1"
    if why:
        return not_judged(claim, why, FIG6)
    g, bm = np.asarray(gammas, dtype=float), np.asarray(bmin, dtype=float)
    edge = np.asarray(at_edge, dtype=bool)
    sel = g <= 1.0
    st = steps(bm[sel])
    if np.all(st > 0):
        outcome, qualifier = HOLDS, ""
    elif bm[sel][-1] - bm[sel][0] > STEP_TOL:
        outcome, qualifier = (
            PART,
            f": it does not rise at {int(np.sum(st <= 0))} of {st.size} steps",
        )
    else:
        outcome, qualifier = FAILS, ""
    peak = g[int(np.nanargmax(bm))]
    edges = [f"{x:g}" for x, e in zip(g, edge, strict=True) if e]
    return Claim(
        claim,
        outcome,
        f"b_min = {', '.join(f'{v:.4f}' for v in bm[::4])} at gamma = "
        f"{', '.join(f'{v:g}' for v in g[::4])}; its maximum is at gamma = {peak:g}; the least "
        f"b sits on the window's edge omega = 2 at gamma = {', '.join(edges) if edges else 'none'}.",
        qualifier,
        FIG6,
    )


def gamma_restriction(
    Omega: float,
    wide: BMinTrend,
    gammas: Sequence[float],
    b_at_half: Sequence[float],
    omega_at_beyond: float,
) -> Claim:
    """The paper deletes gamma > 1 ('0 < gamma < 1') because b_min falls there, against the
    observation that freer phases are safer.  ``wide`` is b_min's course from gamma = 1 on the
    wide window omega in [0, 4] (Fig. 6 (b), chosen here so that the tongue's fall is seen
    away from the paper's edge omega = 2); ``b_at_half`` is b_crit at omega = Omega/2 at
    ``gammas`` (rising: the whole gamma grid); ``omega_at_beyond`` where the least b sits
    beyond b_min's peak (omega/Omega; NaN: only on the window's edge).

    Holds when b_min falls inside the wide window and b_crit at Omega/2 falls too (then the
    model contradicts the observation at the worst case itself); in part when b_min falls only
    because its least b leaves Omega/2 while b_crit at Omega/2 keeps rising at every step; does
    not hold when b_min does not fall inside the wide window.  Not judged on the trend's own
    refusal (:attr:`BMinTrend.reason`), gammas not rising, a b_crit that is infinite or NaN
    at every gamma, or lengths that differ."""
    claim = (
        f"Omega = {Omega:g}: gamma > 1 must be excluded (0 < gamma < 1) because b_min falls there."
    )
    why = first(
        number("Omega", Omega, low=0.0, strict=True),
        wide.reason,
        numbers("gammas", gammas, size=2),
        rising("gammas", gammas),
        numbers("b_crit values at Omega/2", b_at_half, nan=True),
        same_size("gammas and b_crit values", gammas, b_at_half),
        check(omega_at_beyond, lambda v: ~np.isinf(v), "omega_at beyond the peak is infinite"),
    )
    if why:
        return not_judged(claim, why, FIG6)
    falls = wide.falls_inside > 0
    rises_at_half = rises(b_at_half)
    if not falls:
        outcome, qualifier = FAILS, ": b_min does not fall for gamma > 1"
    elif not rises_at_half:
        outcome, qualifier = HOLDS, ": b_crit falls for gamma > 1 at omega = Omega/2 too"
    else:
        outcome = PART
        qualifier = (
            ": the fall is real but away from Omega/2; at Omega/2 the model behaves as observed"
        )
    return Claim(
        claim,
        outcome,
        f"On omega in [0, 4] (Fig. 6 (b)) b_min {'falls' if falls else 'does not fall'} beyond "
        f"its peak at gamma = {wide.peak:g} ({wide.falls_inside} falls inside the window); b_crit "
        f"at omega = Omega/2 {'keeps rising' if rises_at_half else 'falls'} with gamma; beyond "
        f"the peak the least b sits at omega / Omega = {_at_text(omega_at_beyond)}.",
        qualifier,
        FIG6,
    )


def _at_text(x: float) -> str:
    """A least b's omega / Omega, to the two digits that do not move with the CPU: the least
    b is a flat minimum in omega, located to about sqrt of the root-finder's tolerance (the
    third digit moved between an AVX2 and an AVX-512 machine)."""
    return f"{x:.2f}" if np.isfinite(x) else "none (only on the window's edge)"
