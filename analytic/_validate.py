"""Input checks shared by every public function (``sdesim`` imports them too).

A bad parameter raises :class:`ParameterError`, a ``ValueError`` whose message names the
parameter, the value it got and the range it allows, so that the command line can print it as
one line and exit with status 2, and so that no NaN or deep jax traceback reaches the user.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


class ParameterError(ValueError):
    """A parameter is outside its allowed range (the message says which and why)."""


#: The longest value a message quotes in full [characters]; longer ones are abbreviated.
MAX_SHOWN = 60


def quoted(value: Any) -> str:
    """``repr(value)``, abbreviated past :data:`MAX_SHOWN` characters (an integer by its
    number of digits), so that a message stays one readable line."""
    if isinstance(value, int) and not isinstance(value, bool):
        digits = len(str(abs(value)))
        if digits > MAX_SHOWN:
            sign = "-" if value < 0 else ""
            return f"{sign}{str(abs(value))[:12]}... (an integer of {digits} digits)"
    text = repr(value)
    return text if len(text) <= MAX_SHOWN else text[: MAX_SHOWN - 3] + "..."


def _describe(value: Any) -> str:
    arr = np.asarray(value)
    if arr.ndim == 0:
        return quoted(arr.item()) if arr.dtype.kind in "biuf" else quoted(value)
    return f"array of shape {arr.shape}"


def _too_large(name: str, value: Any) -> ParameterError:
    """The error for a number (or an entry of ``value``) too large for a float."""
    limit = f"must be finite, at most {np.finfo(float).max:.4g} in size"
    if isinstance(value, int):
        return ParameterError(f"{name} = {quoted(value)} is too large for a float: {limit}")
    try:
        flat = list(np.asarray(value, dtype=object).ravel())
    except ValueError:  # ragged: name the value only
        flat = []
    big = next((v for v in flat if isinstance(v, int) and not fits_float(v)), None)
    entry = "" if big is None else f"its entry {quoted(big)} "
    return ParameterError(f"{name} = {_describe(value)}: {entry}is too large for a float: {limit}")


def fits_float(value: float) -> bool:
    """Whether a number converts to a float (a Python integer may be far beyond 1.8e308)."""
    try:
        float(value)
    except OverflowError:
        return False
    return True


def check_real(
    name: str,
    value: Any,
    *,
    lo: float = -math.inf,
    hi: float = math.inf,
    lo_open: bool = False,
    hi_open: bool = False,
) -> np.ndarray:
    """Return ``value`` as a float array after checking it is finite and inside the range.

    The range is ``[lo, hi]``; ``lo_open``/``hi_open`` exclude an end.
    """
    if type(value) is float or type(value) is int:  # the common scalar, checked without arrays
        try:
            v = float(value)
        except OverflowError:  # a Python integer beyond float's range (10**400)
            raise _too_large(name, value) from None
        above = v > lo if lo_open else v >= lo
        below = v < hi if hi_open else v <= hi
        if math.isfinite(v) and above and below:
            return np.asarray(v)
    try:
        arr = np.asarray(value, dtype=float)
    except OverflowError:  # a Python integer beyond float's range (10**400)
        raise _too_large(name, value) from None
    except (TypeError, ValueError):
        raise ParameterError(f"{name} = {quoted(value)} is not a number") from None
    left = "(" if lo_open or lo == -math.inf else "["
    right = ")" if hi_open or hi == math.inf else "]"
    allowed = f"{left}{lo:g}, {hi:g}{right}"
    bad = ~np.isfinite(arr)
    bad |= (arr <= lo) if lo_open else (arr < lo)
    bad |= (arr >= hi) if hi_open else (arr > hi)
    if np.any(bad):
        shown = arr if arr.ndim == 0 else arr[bad].flat[0]
        where = "" if arr.ndim == 0 else f" (e.g. {float(shown):g} in {_describe(value)})"
        got = _describe(value) if arr.ndim == 0 else ""
        raise ParameterError(
            f"{name} = {got}{where} is outside the allowed range: must be finite and in {allowed}"
        )
    return arr


def check_positive(name: str, value: Any, *, allow_zero: bool = False) -> np.ndarray:
    """Finite and > 0 (or >= 0 with ``allow_zero``)."""
    return check_real(name, value, lo=0.0, lo_open=not allow_zero)


#: Ranges of eq. (8)'s coefficients the solvers are built for.  By the time-rescaling
#: invariance (docs/model.md) stability depends only on omega/Omega, b, eta/Omega and
#: gamma^2/Omega, so the ranges are stated in those: outside them the hierarchy's matrix and
#: Floquet's period leave floating point's useful range (or take hours), not the physics'.
OMEGA_RANGE = (1e-4, 1e4)  # Omega itself [rad/s]
FREQUENCY_RATIO = (1e-4, 1e3)  # omega / Omega
MAX_DAMPING_RATIO = 1e3  # eta / Omega
MAX_NOISE_RATIO = 1e4  # gamma^2 / Omega
MAX_DEPTH = 100.0  # b


def check_coefficients(eta: Any, omega: Any, b: Any, Omega: Any, gamma: Any) -> list[np.ndarray]:
    """The coefficients of eq. (8), checked (finite, signs, and the ranges above), broadcast
    to one shape, as float arrays ``[eta, omega, b, Omega, gamma]``."""
    arrs = np.broadcast_arrays(
        *(
            check_real(n, v)
            for n, v in zip(
                "eta omega b Omega gamma".split(), (eta, omega, b, Omega, gamma), strict=True
            )
        )
    )
    e, w, bb, big, g = (np.asarray(a, dtype=float) for a in arrs)
    check_real("Omega", big, lo=OMEGA_RANGE[0], hi=OMEGA_RANGE[1])
    check_real("eta", e, lo=0.0, hi=MAX_DAMPING_RATIO * float(np.min(big)))
    lo, hi = FREQUENCY_RATIO
    if np.any(w <= 0) or np.any(~np.isfinite(w)):
        check_positive("omega", w)
    with np.errstate(over="ignore", under="ignore"):  # 1e308 / 0.5 is inf: out of range
        ratio = w / big
    if np.any(ratio < lo) or np.any(ratio > hi):
        k = np.flatnonzero(((ratio < lo) | (ratio > hi)).ravel())[0]
        raise ParameterError(
            f"omega = {float(w.ravel()[k]):g} is outside the allowed range for Omega = "
            f"{float(big.ravel()[k]):g}: omega / Omega must be in [{lo:g}, {hi:g}]"
        )
    check_real("b", bb, lo=0.0, hi=MAX_DEPTH)
    check_real("gamma", g, lo=0.0, hi=float(np.sqrt(MAX_NOISE_RATIO * np.min(big))))
    return [e, w, bb, big, g]


def check_int(name: str, value: Any, *, lo: int = 1, hi: int | None = None) -> int:
    """An integer in ``[lo, hi]``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise ParameterError(f"{name} = {quoted(value)} is not an integer")
    if not fits_float(int(value)):
        raise _too_large(name, int(value))
    top = "inf)" if hi is None else f"{hi}]"
    if value < lo or (hi is not None and value > hi):
        raise ParameterError(
            f"{name} = {quoted(int(value))} is outside the allowed range: must be an integer in "
            f"[{lo}, {top}"
        )
    return int(value)


def check_choice(name: str, value: Any, choices: tuple[str, ...]) -> str:
    """One of a fixed set of strings."""
    if value not in choices:
        raise ParameterError(
            f"{name} = {value!r} is not allowed: must be one of {', '.join(choices)}"
        )
    return str(value)


def check_interval(
    name: str, lo: Any, hi: Any, *, within: tuple[float, float] = (-math.inf, math.inf)
) -> tuple[float, float]:
    """A window ``lo < hi``, both finite and inside ``within``."""
    a = float(check_real(f"{name}[0]", lo, lo=within[0], hi=within[1]))
    b = float(check_real(f"{name}[1]", hi, lo=within[0], hi=within[1]))
    if not a < b:
        raise ParameterError(
            f"{name} = ({a:g}, {b:g}) is empty: the first value must be below the second"
        )
    return a, b
