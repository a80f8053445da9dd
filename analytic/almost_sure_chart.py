r"""The almost-sure stability boundary :math:`\lambda = 0` on a chart's plane, and its least
critical value.

:math:`\lambda(y)` at fixed x is Khasminskii's :math:`\int h\,d\mu` of the angle-phase
Galerkin problem (:mod:`analytic.systems.spectrum2d`) at one fixed truncation: the left null
vector l of :math:`\mathcal{L}_0` with :math:`l_{00} = 1`, then :math:`\lambda = l^H H e_{00}`
(one sparse LU of (2J + 1)(2M + 1) unknowns).  The critical y is found from the mean-square
one, :math:`y_{ms}`: :math:`\Lambda` is convex with :math:`\Lambda(0) = 0`, so
:math:`\lambda = \Lambda'(0) \le \Lambda(2)/2`, and wherever the system is mean-square stable
it is almost-surely stable.  Hence :math:`y_{as} \ge y_{ms}` (the first loss of almost-sure
stability lies at or above the first loss of mean-square stability), :math:`\lambda(y_{ms}) \le
0`, and where the window holds no mean-square loss it holds no almost-sure one either.  Above
:math:`y_{ms}` a scan at a coarse truncation finds the first sign change of :math:`\lambda`,
the secant method refines it at the chart's truncation (Brent's method on a bracket of one
scan step where the secant does not settle), and the root is confirmed at the truncation raised
in both directions (J by half, at least 2; M by half, at least 4): :math:`\lambda` there is
zero at the root to its slope times ``xtol``.

Each x's truncation comes from :func:`analytic.lyapunov_exponent`'s own adaptive settling at
a few points where the roots are expected (:func:`chart_truncations`); a root whose
confirmation fails is found again at the truncation settled at it.  The Galerkin matrix
:math:`L_0^H + e_0 e_0^T` is a fixed sparsity pattern per truncation, its values linear in the
operator's coefficients (:class:`_Assembly`: built once, filled per point by one
``bincount``).  Where the coefficients h, g are affine in y (eq. 8's b:
:math:`A(\psi) = A_0 + b\,A_1(\psi)` with :math:`A_0` free of b, so the normal coordinates
are too), the operator at y is interpolated from two built ones, checked at a third y to
rounding; otherwise it is built at each y.

At gamma = 0 every path grows like the top Floquet exponent, :math:`\lambda = \Lambda(2)/2`,
and the almost-sure boundary is the mean-square one exactly.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl
from scipy.optimize import brentq

from analytic.systems.angular import AngularOperator, angular_operator
from analytic.systems.system import LinearSystem

__all__ = ["AlmostSureCurve", "almost_sure_curve", "chart_truncations"]

Truncation = tuple[int, int]
Matrices = tuple[sp.csc_array, sp.csc_array]

#: The scan's truncation: half the chart's in each direction (at least (3, 8), the
#: eigenproblem's own coarse one), good enough to see the sign of lambda away from its root.
MIN_COARSE = (3, 8)
#: Matrices built at two y are affine in y to this relative size (rounding of the build).
AFFINE_RTOL = 1e-11
#: The truncations are settled at this many x's of the mean-square curve (each at its
#: almost-sure root, found on a scan of this many points): a root between them that needs more
#: fails its confirmation and is found again at its own settled truncation.
SETTLE_AT = 7
SETTLE_SCAN = 11
#: At most this many raises from (3, 8): (3, 8), (5, 12), (7, 18), (10, 27), (15, 40), (22, 60)
#: and (33, 90), 67 x 181 unknowns.
SETTLE_RAISES = 7
#: The secant's first step from the coarse root, as a share of the bracket (the coarse root is
#: within about that of the converged one), and its most steps (it converges superlinearly:
#: three or four from there).
SECANT_START = 1e-3
SECANT_STEPS = 8
#: lambda at a confirmed bracket's ends has the right sign up to this [1/s]: the ends are xtol
#: apart, so lambda there is within |dlambda/dy| xtol of 0, and the raised truncation moves it
#: by the settling tolerance (ATOL 1e-11 + RTOL 1e-8 |lambda|) at most.
CONFIRM_SLACK = 1e-9


@dataclass(frozen=True)
class AlmostSureCurve:
    """The critical y of almost-sure stability (:math:`\\lambda = 0`) at each x.

    Attributes
    ----------
    x_values : ndarray, shape (n,)
    y_crit : ndarray, shape (n,)
        The least y in the window with :math:`\\lambda > 0`, NaN where none.
    found, confirmed : ndarray of bool, shape (n,)
        A root was found; its bracket's ends have the right signs of lambda at the raised
        truncation.
    y_range : (float, float)
    truncation : (int, int)
        The largest (J, M) used along the curve (:mod:`analytic.systems.angular`; each x's
        own is :func:`chart_truncations`'); the scan's is half of each.
    method : str
        ``'angular'`` (the Galerkin problem), or ``'floquet'`` at gamma = 0 (the mean-square
        curve, exactly).
    """

    x_values: np.ndarray
    y_crit: np.ndarray
    found: np.ndarray
    confirmed: np.ndarray
    y_range: tuple[float, float]
    truncation: Truncation
    method: str

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: the curve as lists (None where not found)."""
        return {
            "criterion": "almost-sure",
            "x_values": [float(x) for x in self.x_values],
            "y_crit": [None if not math.isfinite(y) else float(y) for y in self.y_crit],
            "found": [bool(f) for f in self.found],
            "confirmed": [bool(c) for c in self.confirmed],
            "curve_points": int(np.sum(self.found)),
            "truncation": list(self.truncation),
            "method": self.method,
        }


class _Assembly:
    """The Galerkin matrix :math:`L_0^H + e_0 e_0^T` of one truncation and one set of
    harmonics, as a fixed sparsity pattern whose values are linear in the operator's
    coefficients: built once, then filled for any point by one ``bincount`` (the build of
    :meth:`AngularOperator.matrices` costs 20 ms at (J, M) = (28, 16); the fill 0.3 ms).

    The entries of :math:`\\mathcal{L}_0` are :math:`(i m \\Omega - m^2\\gamma^2/2)` on the
    diagonal and :math:`g_{qk}\\, 2ij` from (j, m) to (j + q, m + k); those of H are
    :math:`h_{qk}` on the same pattern (module :mod:`analytic.systems.angular`)."""

    def __init__(self, keys: tuple[tuple[int, int], ...], t: Truncation):
        J, M = t
        self.keys, self.n = keys, (2 * J + 1) * (2 * M + 1)
        grid_j, grid_m = np.meshgrid(np.arange(-J, J + 1), np.arange(-M, M + 1))
        jj, mm = grid_j.ravel(), grid_m.ravel()
        col = (mm + M) * (2 * J + 1) + (jj + J)
        self.i0 = int(M * (2 * J + 1) + J)
        rows, cols, mult, seg = [col], [col], [np.zeros(col.size, complex)], [np.zeros(col.size)]
        self.diag_omega, self.diag_gamma = 1j * mm.astype(complex), -0.5 * mm.astype(float) ** 2
        for s, (q, k) in enumerate(keys, start=1):
            j2, m2 = jj + q, mm + k
            keep = (np.abs(j2) <= J) & (np.abs(m2) <= M)
            rows.append((m2[keep] + M) * (2 * J + 1) + (j2[keep] + J))
            cols.append(col[keep])
            mult.append(2j * jj[keep])
            seg.append(np.full(int(keep.sum()), s))
        r, c = np.concatenate(rows), np.concatenate(cols)
        self.mult, self.seg = np.concatenate(mult), np.concatenate(seg).astype(int)
        self.n_diag = col.size
        # H's column of the constant (j, m) = (0, 0): its entries' rows and segments
        at0 = c == self.i0
        self.h_rows, self.h_seg = r[at0], self.seg[at0]
        # the conjugate transpose: entry (r, c) of L0 goes to (c, r); plus e0 e0^T
        rt, ct = np.append(c, self.i0), np.append(r, self.i0)
        key = ct * self.n + rt
        uniq, self.inverse = np.unique(key, return_inverse=True)
        self.indices = uniq % self.n
        self.indptr = np.searchsorted(uniq // self.n, np.arange(self.n + 1))

    def lyapunov(self, op: AngularOperator) -> float:
        """:math:`\\lambda` of ``op`` at this truncation: l solves
        :math:`(L_0^H + e_0 e_0^T) l = e_0` (row i0 of :math:`L_0^H` is zero, as
        :math:`L_0 1 = 0`, so it carries :math:`l_{00} = 1`), then
        :math:`\\lambda = \\mathrm{Re}\\, l^H H e_0` [1/s]."""
        g = np.array([0.0] + [op.g[k] for k in self.keys], dtype=complex)
        h = np.array([0.0] + [op.h[k] for k in self.keys], dtype=complex)
        raw = g[self.seg] * self.mult
        raw[: self.n_diag] = op.Omega * self.diag_omega + op.gamma**2 * self.diag_gamma
        raw = np.append(np.conj(raw), 1.0)
        w = self.inverse
        data = np.bincount(w, raw.real) + 1j * np.bincount(w, raw.imag)
        B = sp.csc_array((data, self.indices, self.indptr), shape=(self.n, self.n))
        rhs = np.zeros(self.n, dtype=complex)
        rhs[self.i0] = 1.0
        left = spl.splu(B, permc_spec="MMD_AT_PLUS_A").solve(rhs)
        return float(np.real(np.sum(np.conj(left[self.h_rows]) * h[self.h_seg])))


class _Line:
    """lambda(y) at fixed x, at any truncation (one :class:`_Assembly` per truncation, shared
    by every line of a chart).  Where h and g are affine in y (eq. 8's b), the operator at y is
    interpolated from two built ones (checked at a third y to :data:`AFFINE_RTOL`): the
    system and its normal coordinates are then built three times a line, not at every y."""

    def __init__(
        self,
        system_at: Callable[[float], LinearSystem],
        cache: dict[Any, _Assembly],
        ys: tuple[float, float],
    ):
        self.system_at, self.cache = system_at, cache
        y1, y2 = ys
        a, b = angular_operator(system_at(y1)), angular_operator(system_at(y2))
        c = angular_operator(system_at(0.5 * (y1 + y2)))
        self.base: AngularOperator | None = None
        if a.g.keys() == b.g.keys() == c.g.keys() and a.Omega == b.Omega and a.gamma == b.gamma:
            coef = [(a.h[k], b.h[k], c.h[k]) for k in a.h] + [(a.g[k], b.g[k], c.g[k]) for k in a.g]
            scale = max(max(abs(u), abs(v)) for u, v, _ in coef)
            if all(abs(0.5 * (u + v) - w) <= AFFINE_RTOL * scale for u, v, w in coef):
                self.base, self.other, self.ys = a, b, (y1, y2)

    def operator(self, y: float) -> AngularOperator:
        """The operator at (x, y): interpolated where affine, else built."""
        if self.base is None:
            return angular_operator(self.system_at(y))
        a, b, (y1, y2) = self.base, self.other, self.ys
        s = (y - y1) / (y2 - y1)
        h = {k: a.h[k] + s * (b.h[k] - a.h[k]) for k in a.h}
        g = {k: a.g[k] + s * (b.g[k] - a.g[k]) for k in a.g}
        return AngularOperator(h, g, a.Omega, a.gamma, a.coordinates)

    def value(self, y: float, t: Truncation) -> float:
        """lambda at (x, y) at truncation t [1/s]."""
        op = self.operator(y)
        keys = tuple(sorted(op.g))
        if (keys, t) not in self.cache:
            self.cache[(keys, t)] = _Assembly(keys, t)
        return self.cache[(keys, t)].lyapunov(op)


def chart_truncations(
    system_at: Callable[[float, float], LinearSystem],
    xs: np.ndarray,
    y_ms: np.ndarray,
    top: float,
) -> list[Truncation]:
    """The (J, M) of each x: :func:`analytic.lyapunov_exponent`'s settled truncation at
    :data:`SETTLE_AT` x's spread over the mean-square curve, each the least at which that x's
    root passes its confirmation (:func:`_chart_settle`), and at each x the
    larger, in each direction, of its two neighbouring settled ones.  The eigenfunction's
    harmonics grow with the depth and vary along the curve (eq. 8 at gamma = 0.5: (4, 16) in
    the principal tongue, (9, 16) at omega = 2, against (28, 16) at omega = 2, b = 1), so one
    truncation for the whole chart, the largest, would cost most x's several times more.  A
    root outside that reach fails its confirmation and is found again at its own settled
    truncation (:func:`almost_sure_curve`)."""

    have = np.flatnonzero(np.isfinite(y_ms))
    if have.size == 0:
        return [MIN_COARSE] * len(xs)
    at = np.unique(have[np.linspace(0, have.size - 1, SETTLE_AT).round().astype(int)])
    settled: list[Truncation] = []
    cache: dict[Any, _Assembly] = {}
    for i in at:
        line = _Line(functools.partial(system_at, float(xs[i])), cache, (0.5 * top, top))
        settled.append(_chart_settle(line, float(y_ms[i]), top, MIN_COARSE))
    out = []
    for i in range(len(xs)):
        k = int(np.searchsorted(at, i))
        near = [settled[j] for j in (k - 1, k) if 0 <= j < len(at)]
        out.append((max(t[0] for t in near), max(t[1] for t in near)))
    return out


def _chart_settle(line: _Line, y_ms: float, top: float, t: Truncation) -> Truncation:
    """The least truncation, raised from t in both directions by :func:`_raised`, at which the
    line's root passes its confirmation (lambda at the raised truncation zero at the root to
    its slope times the chart's tolerance): settled to what the chart needs, not to
    :func:`analytic.lyapunov_exponent`'s 1e-11, which asks several more harmonics for
    digits the root does not use."""
    xtol = 1e-6 * top
    for _ in range(SETTLE_RAISES):
        root, ok = _root_at(line, y_ms, top, t, SETTLE_SCAN, xtol)
        if ok or not math.isfinite(root):
            return t
        t = _raise_where_needed(line, root, t, xtol)
    return t


def _raise_where_needed(line: _Line, root: float, t: Truncation, xtol: float) -> Truncation:
    """t raised in the direction(s) whose one-sided raise moves lambda at the root by more than
    its slope times xtol (both where neither alone does)."""
    up = _raised(t)
    d = 100 * xtol
    slope = (line.value(root + d, t) - line.value(root - d, t)) / (2 * d)
    tol = abs(slope) * xtol + CONFIRM_SLACK
    here = line.value(root, t)
    need_a = abs(line.value(root, (up[0], t[1])) - here) > tol
    need_psi = abs(line.value(root, (t[0], up[1])) - here) > tol
    if not (need_a or need_psi):
        return up
    return (up[0] if need_a else t[0], up[1] if need_psi else t[1])


def _coarse(t: Truncation) -> Truncation:
    return max(MIN_COARSE[0], t[0] // 2), max(MIN_COARSE[1], t[1] // 2)


def _raised(t: Truncation) -> Truncation:
    """One step up in both directions, as the settling's checks (spectrum2d._settle)."""
    return t[0] + max(2, t[0] // 2), t[1] + max(4, t[1] // 2)


def _first_root(f: Callable[[float], float], ys: np.ndarray, xtol: float) -> float | None:
    """The first root of f over the scan ``ys`` (f(ys[0]) <= 0): the first sign change, then
    Brent's method on it; None where f stays <= 0."""
    prev = float(ys[0])
    for y in ys[1:]:
        if f(float(y)) > 0.0:
            return float(brentq(f, prev, float(y), xtol=xtol))
        prev = float(y)
    return None


def _root_at(
    line: _Line, y_ms: float, top: float, t: Truncation, n_scan: int, xtol: float
) -> tuple[float, bool]:
    """(y_crit, confirmed) on one line above the mean-square root ``y_ms`` (NaN: none).

    The first root at the coarse truncation, then at t within a bracket of one scan step about
    it (down to y_ms, where lambda <= Lambda(2)/2 = 0); confirmed where lambda at the raised
    truncation is zero at the root to the slope times xtol (its own root is that near)."""
    coarse, step = _coarse(t), (top - y_ms) / (n_scan - 1)
    ys = np.linspace(y_ms, top, n_scan)
    guess = _first_root(lambda y: line.value(y, coarse), ys, xtol)
    if guess is None:  # no sign change seen coarsely: ask the converged truncation at the top
        if line.value(top, t) <= 0.0:
            return math.nan, True
        guess = top
    f = lambda y: line.value(y, t)  # noqa: E731
    fast = _secant(f, guess, y_ms, top, xtol)
    if fast is not None:
        root, slope = fast
        up = line.value(root, _raised(t))
        return root, bool(abs(up) <= abs(slope) * xtol + CONFIRM_SLACK)
    lo, hi = max(y_ms, guess - step), min(top, guess + step)
    f_lo, f_hi = f(lo), f(hi)
    if f_lo > 0.0 and lo > y_ms:  # the root lies lower: the scan from y_ms at t
        return _first_or_nan(f, np.linspace(y_ms, lo, n_scan), xtol)
    while f_hi <= 0.0 and hi < top:
        lo, hi = hi, min(top, hi + step)
        f_hi = f(hi)
    if f_lo > 0.0 or f_hi <= 0.0:
        return (y_ms if f_lo > 0.0 else math.nan), False
    root = float(brentq(f, lo, hi, xtol=xtol))
    slope = (f_hi - f_lo) / (hi - lo)
    up = line.value(root, _raised(t))
    return root, bool(abs(up) <= abs(slope) * xtol + CONFIRM_SLACK)


def _secant(
    f: Callable[[float], float], guess: float, lo: float, hi: float, xtol: float
) -> tuple[float, float] | None:
    """The root of f near ``guess`` (the coarse truncation's) by the secant method, and the
    slope there; None where it does not settle within :data:`SECANT_STEPS` or leaves
    [lo, hi] (Brent's bracket then takes over)."""
    d = max(10 * xtol, SECANT_START * (hi - lo))
    y0, y1 = guess, guess - d if guess + d > hi else guess + d
    f0, f1 = f(y0), f(y1)
    for _ in range(SECANT_STEPS):
        if f1 == f0:
            return None
        y2 = y1 - f1 * (y1 - y0) / (f1 - f0)
        if not lo <= y2 <= hi:
            return None
        if abs(y2 - y1) <= xtol:
            return y2, (f1 - f0) / (y1 - y0)
        y0, f0, y1, f1 = y1, f1, y2, f(y2)
    return None


def _first_or_nan(f: Callable[[float], float], ys: np.ndarray, xtol: float) -> tuple[float, bool]:
    root = _first_root(f, ys, xtol)
    return (math.nan, False) if root is None else (root, True)


def almost_sure_curve(
    system_at: Callable[[float, float], LinearSystem],
    xs: np.ndarray,
    y_range: tuple[float, float],
    y_ms: np.ndarray,
    *,
    truncation: Truncation | None = None,
    n_scan: int = 21,
    xtol: float | None = None,
) -> AlmostSureCurve:
    """The almost-sure critical y at each x, above the mean-square one (module docstring).

    Parameters
    ----------
    system_at : callable (x, y) -> LinearSystem
        The 2-D system at a point of the plane (n = 2, gamma > 0).
    xs : ndarray, shape (n,)
    y_range : (float, float)
        The window in y.
    y_ms : ndarray, shape (n,)
        The mean-square critical y at each x (NaN where none in the window): the bracket's
        lower end, by :math:`\\lambda \\le \\Lambda(2)/2`.
    truncation : (int, int), optional
        The Galerkin (J, M) at every x; default each x's :func:`chart_truncations`.  A root that fails its
        confirmation is found again at the truncation settled at it.
    n_scan : int
        Points of the coarse scan from y_ms to the window's top.
    xtol : float, optional
        Brent's tolerance in y (default 1e-6 of the window).

    Returns
    -------
    AlmostSureCurve
    """
    xs = np.atleast_1d(np.asarray(xs, dtype=float))
    y0, top = float(y_range[0]), float(y_range[1])
    tol = 1e-6 * (top - y0) if xtol is None else float(xtol)
    y_ms = np.asarray(y_ms, dtype=float)
    ts = (
        [truncation] * len(xs)
        if truncation is not None
        else chart_truncations(system_at, xs, y_ms, top)
    )
    y_crit = np.full(xs.shape, np.nan)
    confirmed = np.zeros(xs.shape, dtype=bool)
    cache: dict[Any, _Assembly] = {}
    for i, x in enumerate(xs):
        if not math.isfinite(y_ms[i]):
            confirmed[i] = True  # mean-square stable on the whole window: so almost-surely
            continue
        at = functools.partial(system_at, float(x))
        line = _Line(at, cache, (0.5 * top, top))
        t = ts[i]
        y_crit[i], confirmed[i] = _root_at(line, float(y_ms[i]), top, t, n_scan, tol)
        if not confirmed[i] and math.isfinite(y_crit[i]):  # again at its own truncation
            own = _chart_settle(line, float(y_ms[i]), top, _raised(t))
            ts[i] = own
            y_crit[i], confirmed[i] = _root_at(line, float(y_ms[i]), top, own, n_scan, tol)
    found = np.isfinite(y_crit)
    largest = (max(t[0] for t in ts), max(t[1] for t in ts))
    return AlmostSureCurve(xs, y_crit, found, confirmed, (y0, top), largest, "angular")
