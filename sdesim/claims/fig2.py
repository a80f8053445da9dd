"""Judge of the paper's claim about Fig. 2: eta moves the transition curves without changing
their shape, and the larger eta, the smaller the unstable region."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sdesim.claims.contract import first, floats, not_judged, numbers, rising
from sdesim.claims.verdict import FAILS, FIG2, HOLDS, PART, STEP_TOL, Claim, steps

#: "Nearly does not change the shape": each tongue's width changes by less than this share
#: over the etas.  The widths are root-found (to 1e-6 in omega), so what is measured is the
#: model's change, not the grid's; over the same etas b_min changes by 100-200 %, and a tenth
#: of that scale is what "nearly" can mean: a tongue 30 % narrower has changed its shape.
SHAPE_TOL = 0.10
#: The unstable area counts as shrinking only by steps beyond this.  The area is the mean of
#: 1 - b_crit over the curve's omegas, in units of b, so a step counts by b's own rule
#: (:data:`~sdesim.claims.verdict.STEP_TOL`: 100 times the root-finder's error in b_crit,
#: and the report's resolution); the areas of Fig. 2 shrink by 0.06-0.11 a doubling of eta.
AREA_TOL = STEP_TOL

CLAIM = (
    "eta moves the transition curves without changing their shape; larger eta, smaller "
    "unstable region."
)


def _refusal(
    etas: Sequence[float],
    gammas: Sequence[float],
    bmin: Sequence[Sequence[float]],
    width: Sequence[Sequence[float]],
    area: Sequence[Sequence[float]],
    shape_tol: float,
) -> str:
    """Why the numbers cannot decide the claim: fewer than two etas or no gammas, etas not
    rising (the steps are read from eta to the next larger one), tables that are not one row
    per gamma and one column per eta, an infinite value, NaN in an area (always measured), a
    gamma whose b_min is NaN at every eta (no tongue in the window: nothing moved), or a
    tolerance that is not a positive number."""
    why = first(
        numbers("etas", etas, size=2),
        rising("etas", etas),
        numbers("gammas", gammas),
        numbers("b_min table", bmin, nan=True, ndim=2),
        numbers("width table", width, all_nan=True, ndim=2),
        numbers("area table", area, ndim=2),
        "" if np.isfinite(shape_tol) and shape_tol > 0 else f"shape_tol = {shape_tol!r}",
    )
    if why:
        return why
    shape = (len(gammas), len(etas))
    for name, t in (("b_min", bmin), ("width", width), ("area", area)):
        v = floats(t)
        if v is None or v.shape != shape:
            return f"the {name} table is not {shape[0]} gammas by {shape[1]} etas"
    bm = floats(bmin)
    assert bm is not None  # checked above
    empty = [f"{g:g}" for g, row in zip(gammas, bm, strict=True) if np.isnan(row).all()]
    return f"no b_min at any eta for gamma = {', '.join(empty)}" if empty else ""


def eta_moves_curves(
    etas: Sequence[float],
    gammas: Sequence[float],
    bmin: Sequence[Sequence[float]],
    width: Sequence[Sequence[float]],
    area: Sequence[Sequence[float]],
    shape_tol: float = SHAPE_TOL,
) -> Claim:
    """Fig. 2: 'eta moves the transition curves without changing their shape; the larger eta,
    the smaller the unstable region'.  Per gamma (rows) and eta (columns, rising): b_min must
    rise with eta (steps beyond :data:`~sdesim.claims.verdict.STEP_TOL`), the unstable area
    fall, and the tongue's width (in omega, 0.1 above its own b_min, root-found) stay within
    ``shape_tol`` (:data:`SHAPE_TOL`) of its width at the smallest eta.  A NaN width (the
    tongue leaves the window at that depth) is not judged, and a gamma with fewer than two
    widths cannot show the shape: it counts against the shape holding.  The area must fall
    by more than :data:`AREA_TOL` at every step.  Not judged on what :func:`_refusal` names
    (no gammas, etas not rising, NaN or infinite numbers, tables of the wrong shape)."""
    why = _refusal(etas, gammas, bmin, width, area, shape_tol)
    if why:
        return not_judged(CLAIM, why, FIG2)
    bm, w, a = (np.asarray(x, dtype=float) for x in (bmin, width, area))
    rises = np.array([bool(np.all(steps(r) > 0)) for r in bm])
    shrinks = np.array([bool(np.all(steps(r, AREA_TOL) < 0)) for r in a])
    change = np.array([_width_change(r) for r in w])
    same = np.abs(change) <= shape_tol  # NaN (not measurable) is False
    n = len(gammas)
    if rises.all() and shrinks.all() and same.all():
        outcome, qualifier = (
            HOLDS,
            ": b_min rises with eta, the tongue's width changes by less than "
            f"{shape_tol:.0%}, the unstable area shrinks",
        )
    elif rises.any() or shrinks.any():
        outcome, qualifier = (
            PART,
            f": b_min rises at {int(rises.sum())} of {n} gammas and the area shrinks at "
            f"{int(shrinks.sum())}; the shape holds (width within {shape_tol:.0%}) at "
            f"{int(same.sum())}",
        )
    else:
        outcome, qualifier = FAILS, ""
    lines = [
        f"gamma = {g:g}: b_min = {', '.join(f'{v:.4f}' for v in bm[i])}, width 0.1 above b_min "
        f"= {', '.join(f'{v:.3f}' for v in w[i])} ({_change_text(change[i])})"
        for i, g in enumerate(gammas)
    ]
    return Claim(
        CLAIM,
        outcome,
        "; ".join(lines)
        + f" for eta = {', '.join(f'{e:g}' for e in etas)} (Fig. 2 data; widths root-found).",
        qualifier,
        FIG2,
    )


def _width_change(row: np.ndarray) -> float:
    """The width's largest relative change from the first measurable one (NaN: fewer than
    two measurable)."""
    fin = row[np.isfinite(row)]
    if fin.size < 2:
        return float("nan")
    rel = fin[1:] / fin[0] - 1.0
    return float(rel[np.argmax(np.abs(rel))])


def _change_text(c: float) -> str:
    return "one width: shape not measured" if not np.isfinite(c) else f"{c:+.0%}"
