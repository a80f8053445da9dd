"""Judges of the paper's Section 6 claim, that large lateral oscillations of the Millennium
Bridge are inevitable with a lateral mode in 0.35-0.6 Hz: once in the paper's model, once with
the walkers' own damping (not in the paper; docs/bridge.md)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sdesim.claims.contract import first, floats, not_judged, number, numbers, same_size
from sdesim.claims.verdict import FAILS, HOLDS, MILLENNIUM, PART, Claim

CLAIM = (
    "Section 6: with a lateral mode in 0.35-0.6 Hz, large lateral oscillations of the "
    "Millennium Bridge are inevitable"
)


def _mode_text(name: str, f_lateral_hz: float, band_hz: tuple[float, float]) -> str:
    inside = band_hz[0] <= f_lateral_hz <= band_hz[1]
    return (
        f"{name}: lateral mode {f_lateral_hz:.3f} Hz (band {band_hz[0]:.2f}-{band_hz[1]:.2f} "
        f"Hz, {'in' if inside else 'outside'} it)"
    )


def _mode_refusal(f_lateral_hz: float, band_hz: tuple[float, float], crowd: int) -> str:
    """Why the mode, the band or the file's crowd cannot be judged: a frequency that is not a
    positive number, a band that is not two rising positive numbers, a crowd below 0."""
    band = floats(band_hz)
    return first(
        number("the lateral mode [Hz]", f_lateral_hz, low=0.0, strict=True),
        numbers("band's ends [Hz]", band_hz, size=2),
        ""
        if band is not None and band.shape == (2,) and 0 < band[0] <= band[1]
        else f"the band {band_hz!r} is not two rising positive frequencies",
        number("the file's crowd", crowd, low=0.0),
    )


def _crowd_refusal(critical: object) -> str:
    """Why critical crowds cannot be judged: a crowd of 0 or fewer walkers is no crowd (in
    the model a bridge with no walkers on it is damped, eta > 0, and stable), and an infinite
    one is no number (NaN, "no crowd destabilises it", is the marker for that)."""
    v = floats(critical)
    if v is None or v.ndim != 1:
        return "the critical crowds are not a list of numbers"
    if np.isinf(v).any():
        return "a critical crowd is infinite (NaN marks a crowd that never destabilises)"
    with np.errstate(invalid="ignore"):
        if (v <= 0).any():
            return f"a critical crowd of {float(np.nanmin(v)):g} is no crowd (must be above 0)"
    return ""


def millennium_inevitable(
    name: str,
    f_lateral_hz: float,
    band_hz: tuple[float, float],
    crowd: int,
    gammas: Sequence[float],
    critical_crowd: Sequence[float],
) -> Claim:
    """The claim in the paper's model (no walkers' damping), with the bridge file's inputs:
    holds when the mode is in the band and the file's ``crowd`` reaches the model's critical
    crowd at every gamma; in part at some gammas; does not hold when the crowd is below every
    critical crowd (NaN: no crowd destabilises it) or the mode lies outside the band.  Not
    judged with no gammas (nothing to be inevitable at), a critical crowd of 0 or fewer
    walkers or an infinite one (:func:`_crowd_refusal`), a gamma or a frequency that is not
    a number, or one critical crowd short of or beyond one a gamma."""
    why = first(
        _mode_refusal(f_lateral_hz, band_hz, crowd),
        numbers("gammas", gammas),
        same_size("gammas and critical crowds", gammas, critical_crowd),
        _crowd_refusal(critical_crowd),
    )
    if why:
        return not_judged(CLAIM + " (the paper's model).", why, MILLENNIUM)
    n = np.asarray(critical_crowd, dtype=float)
    unstable = np.isfinite(n) & (crowd >= n)
    in_band = band_hz[0] <= f_lateral_hz <= band_hz[1]
    if in_band and unstable.all():
        outcome, qualifier = HOLDS, ""
    elif in_band and unstable.any():
        outcome, qualifier = PART, f": unstable at {int(unstable.sum())} of {unstable.size} gammas"
    else:
        outcome = FAILS
        qualifier = (
            " with these inputs: the crowd is below the critical one at every gamma"
            if in_band
            else ": the mode lies outside the band"
        )
    shown = ", ".join(
        f"{g:g}: {v:,.0f}" if np.isfinite(v) else f"{g:g}: none"
        for g, v in zip(gammas, n, strict=True)
    )
    return Claim(
        CLAIM + " (the paper's model).",
        outcome,
        f"{_mode_text(name, f_lateral_hz, band_hz)}; the file's crowd of {crowd} against the "
        f"model's critical crowd by gamma: {shown}.",
        qualifier,
        MILLENNIUM,
    )


def millennium_with_walkers(
    name: str,
    f_lateral_hz: float,
    band_hz: tuple[float, float],
    crowd: int,
    gamma: float,
    critical_crowd: float,
    arup_crowd: float,
) -> Claim:
    """The same claim in the model with the walkers' own damping (Arup's k; docs/bridge.md),
    at one gamma: holds when the mode is in the band and the file's ``crowd`` reaches the
    combined model's ``critical_crowd``; does not hold otherwise.  ``arup_crowd`` (Arup's
    formula, the combined model without the parametric term) is printed beside it.  Not
    judged on a critical crowd (or Arup's) of 0 or fewer walkers, an infinite one, or a gamma
    or frequency that is not a number (:func:`_crowd_refusal`)."""
    why = first(
        _mode_refusal(f_lateral_hz, band_hz, crowd),
        number("gamma", gamma, low=0.0),
        _crowd_refusal([critical_crowd]),
        number("Arup's crowd", arup_crowd, low=0.0, strict=True),
    )
    if why:
        claim = CLAIM + ", with the walkers' own damping."
        return not_judged(claim, why, MILLENNIUM, in_paper=False)
    in_band = band_hz[0] <= f_lateral_hz <= band_hz[1]
    ok = in_band and np.isfinite(critical_crowd) and crowd >= critical_crowd
    if ok:
        qualifier = ": the crowd is above the critical one"
    elif in_band:
        qualifier = ": the crowd is below the critical one"
    else:
        qualifier = ": the mode lies outside the band"
    return Claim(
        CLAIM + ", with the walkers' own damping.",
        HOLDS if ok else FAILS,
        f"{_mode_text(name, f_lateral_hz, band_hz)}; the file's crowd of {crowd} against the "
        f"critical crowd with the walkers' damping (Arup's k) at gamma = {gamma:g}: "
        f"{critical_crowd:,.1f} (Arup's formula alone: {arup_crowd:,.1f}).",
        qualifier,
        MILLENNIUM,
        in_paper=False,
    )
