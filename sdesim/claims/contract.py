"""The contract every judge of :mod:`sdesim.claims` keeps: numbers that cannot decide a claim
give a :data:`~sdesim.claims.verdict.NOT_JUDGED` claim whose qualifier is the reason, never
"holds".

- empty input, an infinite value, and NaN where the judge gives NaN no meaning (some do: a
  b_min of NaN is "none in the window", a threshold above every number) are refused;
- a Monte Carlo number comes with its own 95 % interval (estimate, low, high), which must be
  ordered and hold the estimate; the judge reads the interval, never a ``z`` computed
  elsewhere;
- a claim about monotonicity reads its values along a strictly rising abscissa; an unsorted
  or repeated abscissa is refused rather than sorted behind the caller's back;
- shapes must agree (one value per abscissa).

Each check returns ``""`` when it passes and the reason otherwise; :func:`first` takes the
first reason of several, and every check accepts anything (a ragged list, a string, None)
without raising, so that the checks can be listed in one call.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from sdesim.claims.verdict import CROSS_CHECKS, NOT_JUDGED, Claim


def floats(values: Any) -> np.ndarray | None:
    """``values`` as a float array, or None when they are not numbers."""
    try:
        return np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        return None


def numbers(
    name: str,
    values: Any,
    *,
    size: int = 1,
    nan: bool = False,
    all_nan: bool = False,
    ndim: int = 1,
) -> str:
    """Why ``values`` (an array of ``ndim`` dimensions, at least ``size`` entries) cannot be
    judged: not numbers, too few, an infinite entry, or NaN.  ``nan`` True: NaN has a meaning
    for this judge, and only all-NaN (nothing measured) is refused; ``all_nan`` True: not even
    that (every entry may be unmeasured)."""
    v = floats(values)
    if v is None or v.ndim != ndim:
        return f"the {name} are not {'a list' if ndim == 1 else 'a table'} of numbers"
    if v.size < max(size, 1):
        return f"no {name}" if v.size == 0 else f"fewer than {size} {name}"
    if np.isinf(v).any():
        return f"the {name} hold an infinite value"
    if all_nan:
        return ""
    if np.isnan(v).all() if nan else np.isnan(v).any():
        return f"the {name} are all NaN (nothing measured)" if nan else f"the {name} hold NaN"
    return ""


def number(name: str, x: Any, *, low: float = -np.inf, strict: bool = False) -> str:
    """Why the single number ``x`` cannot be judged: not a finite number, or below ``low``
    (at or below it when ``strict``)."""
    v = floats(x)
    if v is None or v.ndim != 0 or not np.isfinite(v):
        return f"{name} = {x!r} is not a finite number"
    if v < low or (strict and v == low):
        return f"{name} = {float(v):g} is {'not above' if strict else 'below'} {low:g}"
    return ""


def rising(name: str, values: Any) -> str:
    """Why ``values`` cannot serve as the abscissa of a monotonicity claim: not strictly
    rising (a step, a rise or a fall, is only defined between ordered, distinct points)."""
    v = floats(values)
    if v is None or v.ndim != 1 or np.isnan(v).any():
        return f"the {name} are not a list of numbers"
    if v.size > 1 and not bool(np.all(v[1:] > v[:-1])):
        return f"the {name} are not in rising order (monotonicity is read along a sorted axis)"
    return ""


def same_size(what: str, *arrays: Any) -> str:
    """Why arrays meant to pair up (one value per abscissa) cannot: their lengths differ."""
    sizes = []
    for a in arrays:
        v = floats(a)
        sizes.append(-1 if v is None or v.ndim == 0 else len(v))
    return "" if len(set(sizes)) == 1 else f"the {what} differ in length ({sizes})"


def interval(name: str, triple: Any) -> str:
    """Why ``triple`` = (estimate, low, high) is not a usable 95 % interval: not three finite
    numbers, or ``low <= estimate <= high`` fails (an interval that does not hold its own
    estimate)."""
    v = floats(triple)
    if v is None or v.shape != (3,) or not np.isfinite(v).all():
        return f"the {name} is not three finite numbers (estimate, low, high)"
    if not v[1] <= v[0] <= v[2]:
        return f"the {name} interval [{v[1]:+.5f}, {v[2]:+.5f}] does not hold its estimate"
    return ""


def check(values: Any, test: Callable[[np.ndarray], Any], reason: str) -> str:
    """``reason`` unless ``test`` holds for every entry of ``values`` (NaN compares False);
    "" for values that are not numbers, which :func:`numbers` refuses with its own reason."""
    v = floats(values)
    if v is None:
        return ""
    with np.errstate(invalid="ignore"):
        return "" if bool(np.all(test(v))) else reason


def first(*reasons: str) -> str:
    """The first non-empty reason ("" when every check passed)."""
    return next((r for r in reasons if r), "")


def not_judged(
    claim: str,
    reason: str,
    section: str = CROSS_CHECKS,
    in_paper: bool = True,
    evidence: str = "",
) -> Claim:
    """The claim "not judged", with ``reason`` as its qualifier and (without ``evidence``)
    the reason as the evidence too."""
    return Claim(
        claim,
        NOT_JUDGED,
        evidence or f"The numbers given cannot decide it: {reason}.",
        f": {reason}",
        section,
        in_paper,
    )


def count(name: str, n: Any, low: int = 0) -> str:
    """Why ``n`` is not a count of at least ``low`` (an integer, booleans refused)."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        return f"{name} = {n!r} is not a count"
    return "" if n >= low else f"{name} = {n} is below {low}"


def texts(name: str, values: Sequence[Any]) -> str:
    """Why ``values`` are not a list of strings."""
    ok = isinstance(values, Sequence) and all(isinstance(v, str) for v in values)
    return "" if ok else f"the {name} are not a list of texts"
