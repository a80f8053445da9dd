"""Root-finding pieces shared by the stability charts: eq. (8)'s (:mod:`analytic.mathieu_chart`) and any
system's (:mod:`analytic.chart`).

A transition curve is the least y in a window at which a system loses stability, at each x.  It
is found in three steps that do not depend on the system, only on a probe of it:

1. :func:`first_unstable`: a scan in y flags the unstable points; the first flag brackets the
   crossing between two scan points;
2. :func:`illinois`: vectorised regula falsi (the Illinois variant) narrows every bracket at
   once with a continuous probe that changes sign there;
3. :func:`refine_minimum`: the least critical y over x (``b_min`` for eq. 8) is refined by a
   bounded scalar minimisation between the neighbours of the best sample.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.optimize import minimize_scalar

__all__ = ["BISECTIONS", "first_unstable", "illinois", "refine_minimum"]

#: Regula falsi steps per bracket.  Illinois converges superlinearly and falls back to
#: bisection when it stalls, so 30 steps narrow any scan bracket to ``xtol`` in practice.
BISECTIONS = 30


def first_unstable(
    flags: np.ndarray, ys: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Bracket the first unstable point of each row of a scan.

    Parameters
    ----------
    flags : ndarray of bool, shape (nx, ny)
        Unstable at ``(x_i, ys[j])``.
    ys : ndarray, shape (ny,)
        The scanned values, increasing.

    Returns
    -------
    found, lo, hi, at_floor, todo : ndarrays, shape (nx,)
        ``found``: some point of the row is unstable; ``[lo, hi]`` the bracket of the first
        crossing; ``at_floor``: unstable already at ``ys[0]``; ``todo``: a bracket to narrow.
    """
    found = np.asarray(flags.any(axis=1))
    first = np.argmax(flags, axis=1)
    lo = np.where(first > 0, ys[np.maximum(first - 1, 0)], ys[0])
    hi = ys[first]
    at_floor = found & (first == 0)
    todo = found & ~at_floor
    return found, lo, hi, at_floor, todo


def illinois(
    f: Callable[[np.ndarray], np.ndarray],
    lo: np.ndarray,
    hi: np.ndarray,
    todo: np.ndarray,
    xtol: float,
    *,
    fa: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised Illinois regula falsi on the brackets ``[lo, hi]`` where ``todo``.

    Parameters
    ----------
    f : callable
        ``f(y)`` for one y per bracket of ``todo`` (shape ``(todo.sum(),)``): a continuous
        function, negative on the stable side (``lo``) and positive on the unstable side.
    lo, hi : ndarray, shape (nx,)
        Brackets: stable at ``lo``, unstable at ``hi``.
    todo : ndarray of bool, shape (nx,)
        The brackets to narrow (the others are returned as given).
    xtol : float
        Stop a bracket once it is narrower than this.
    fa : ndarray, optional
        ``f(lo[todo])`` when the caller has it already.

    Returns
    -------
    lo, hi : ndarray, shape (nx,)
        The narrowed brackets.
    """
    lo, hi = lo.copy(), hi.copy()
    if not todo.any():
        return lo, hi
    idx = np.flatnonzero(todo)
    a, c = lo[idx], hi[idx]
    fa = f(a) if fa is None else fa
    fc = f(c)
    side = np.zeros(idx.size)
    for _ in range(BISECTIONS):
        live = (c - a) > xtol
        if not live.any():
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.where(fc != fa, c - fc * (c - a) / (fc - fa), 0.5 * (a + c))
        # stay strictly inside, and fall back to bisection when the secant stalls at an end
        bad = ~np.isfinite(x) | (x <= a) | (x >= c)
        x = np.where(bad, 0.5 * (a + c), x)
        fx = f(x)
        up = fx > 0  # unstable: new right end
        a_new = np.where(live & ~up, x, a)
        c_new = np.where(live & up, x, c)
        fa_new = np.where(live & ~up, fx, fa)
        fc_new = np.where(live & up, fx, fc)
        # Illinois: halve the value kept at an end retained twice in a row
        fa_new = np.where(live & up & (side == 1), 0.5 * fa_new, fa_new)
        fc_new = np.where(live & ~up & (side == -1), 0.5 * fc_new, fc_new)
        side = np.where(live, np.where(up, 1, -1), side)
        # a bracket whose width no longer shrinks fast enough is bisected next time
        a, c, fa, fc = a_new, c_new, fa_new, fc_new
        mid = 0.5 * (a + c)
        stuck = live & ((c - a) > 0.5 * (hi[idx] - lo[idx]))
        if stuck.any():
            fm = f(mid)
            upm = fm > 0
            a = np.where(stuck & ~upm, mid, a)
            fa = np.where(stuck & ~upm, fm, fa)
            c = np.where(stuck & upm, mid, c)
            fc = np.where(stuck & upm, fm, fc)
        lo[idx], hi[idx] = a, c
    lo[idx], hi[idx] = a, c
    return lo, hi


def refine_minimum(
    xs: np.ndarray, vals: np.ndarray, f: Callable[[float], float], xatol: float
) -> tuple[float, float, bool]:
    """The least value of a sampled curve, refined between the best sample's neighbours.

    Parameters
    ----------
    xs : ndarray, shape (n,)
        Sample points, increasing.
    vals : ndarray, shape (n,)
        The curve there (``inf`` where it has no value); at least one finite.
    f : callable
        The curve at any x between two samples (for ``scipy.optimize.minimize_scalar``).
    xatol : float
        Absolute tolerance in x of the bounded minimisation.

    Returns
    -------
    x, value, at_edge : float, float, bool
        Where the minimum sits, its value, and whether it is the first or last sample (the
        window's edge, not an interior minimum; it is then not refined).
    """
    i = int(np.argmin(vals))
    if i == 0 or i == len(xs) - 1:
        return float(xs[i]), float(vals[i]), True
    opt = minimize_scalar(
        f, bounds=(xs[i - 1], xs[i + 1]), method="bounded", options={"xatol": xatol}
    )
    if opt.fun <= vals[i]:
        return float(opt.x), float(opt.fun), False
    return float(xs[i]), float(vals[i]), False
