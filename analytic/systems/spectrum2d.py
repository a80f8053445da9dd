r"""The whole moment Lyapunov function of a 2-D system: :math:`\Lambda(p)` for every real p, the
almost-sure exponent :math:`\lambda = \Lambda'(0)` and the stability index :math:`\delta`.

:math:`\Lambda(p)` is the principal eigenvalue of
:math:`\mathcal{L}_p = g\partial_a + \Omega\partial_\psi + \tfrac{\gamma^2}{2}\partial_\psi^2 + p h`
on the angle-phase torus (:mod:`analytic.systems.angular`: the operator and its Fourier-Galerkin
matrix :math:`L_p = L_0 + pH`).  Its known properties (Arnold, Kliemann & Oeljeklaus 1986) are
the tests': convex and analytic, :math:`\Lambda(0) = 0`, :math:`\Lambda'(0) = \lambda`,
:math:`\Lambda(2)` the mean-square rate, and for even p the p-th moment hierarchy's value.

* **The principal eigenvalue** is the one whose eigenfunction is positive (Krein-Rutman; every
  other eigenfunction is orthogonal to a positive left eigenfunction, so it changes sign).  A
  value starts from a dense solve at a small truncation (``COARSE_TRUNCATION``); every larger
  truncation is solved by shift-invert Arnoldi near the value of the previous one; the one
  taken is the largest real part among the modes whose eigenfunction's Fejer mean, evaluated
  on a grid, is positive (:func:`positivity`).  Never the largest real part as such: a
  truncated first-order operator in a has spurious modes at its edge.
* **Convergence**: the value at (J, M) is compared with J raised and with M raised; each
  direction that moved by more than ``ATOL + RTOL |value|`` is raised, up to ``MAX_UNKNOWNS``.
* :math:`\lambda` is the derivative at p = 0 of the truncated principal eigenvalue, by
  Hellmann-Feynman: at p = 0 the right eigenvector is the constant (exactly, in the truncation)
  and the left one the stationary density l of (a, psi), so
  :math:`\lambda = \langle l, H1\rangle / \langle l, 1\rangle` (Khasminskii's formula), from one
  sparse solve; no finite difference.
* :math:`\delta \ne 0` solves :math:`\Lambda(\delta) = 0` on the side of 0 opposite to the sign
  of :math:`\lambda`: bracketed by doubling p, then Brent's method at the bracket's truncation,
  and :math:`\Lambda(\delta)` settled in the truncation at :math:`\delta` itself (Brent again
  if that moved it).  gamma = 0 and n != 2 are refused (:func:`~analytic.systems.angular.angular_operator`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
import scipy.linalg as sl
import scipy.sparse as sp
import scipy.sparse.linalg as spl
from scipy.optimize import brentq

from analytic._blas import single_blas_thread
from analytic._validate import ParameterError, check_int, check_real
from analytic.systems.angular import AngularOperator, angular_operator
from analytic.systems.mathieu import mathieu
from analytic.systems.spectrum2d_results import (
    AngularTruncation,
    LyapunovResult,
    MomentLyapunovResult,
    StabilityIndexResult,
)
from analytic.systems.system import LinearSystem

__all__ = [
    "DEFAULT_TRUNCATION",
    "MAX_ABS_P",
    "lyapunov_exponent",
    "moment_lyapunov",
    "stability_index",
]

#: The starting (J, M): eq. (8) at gamma = 0.5 has settled there to 1e-12.
DEFAULT_TRUNCATION = (4, 16)
#: The dense eigen-solve that starts a value, at most (3, 8): 119 unknowns, 10 ms on one core
#: (a dense solve at (4, 16) took 100 ms, the rest of a settled value 30 ms).
COARSE_TRUNCATION = (3, 8)
#: The largest matrix formed: a sparse LU of the banded matrix stays well under a second.
MAX_UNKNOWNS = 40_000
#: A value has settled when both checks moved it by at most ATOL + RTOL |value|: tight enough
#: that even p meets the hierarchies to 1e-10 and the almost-sure verdict near lambda = 0 holds.
ATOL = 1e-11
RTOL = 1e-8
#: The eigenfunction counts as positive when the least value of its Fejer mean is above this
#: share of its largest (where a sharp positive one is nearly 0, its truncated coefficients'
#: errors may dip it a little; a second mode dips by O(1)).
POSITIVITY_FLOOR = -1e-3
#: The stability index is searched for up to this |p|.
MAX_ABS_P = 64.0

Truncation = tuple[int, int]


def _as_system(system: Any) -> LinearSystem:
    """A LinearSystem, or eq. (8)'s point (eta, omega, b, Omega, gamma) as one."""
    if isinstance(system, LinearSystem):
        return system
    if isinstance(system, (tuple, list)) and len(system) == 5:
        return mathieu(*system)
    raise ParameterError(
        "system must be a LinearSystem or eq. (8)'s point (eta, omega, b, Omega, gamma)"
    )


def _check_truncation(truncation: Any) -> Truncation:
    try:
        J, M = truncation
    except (TypeError, ValueError):
        raise ParameterError(
            f"truncation = {truncation!r} must be two integers (J, M): the Fourier orders in "
            "2a and psi"
        ) from None
    return check_int("truncation[0] (J)", J, lo=1), check_int("truncation[1] (M)", M, lo=1)


def _unknowns(t: Truncation) -> int:
    return (2 * t[0] + 1) * (2 * t[1] + 1)


def positivity(vec: np.ndarray, t: Truncation) -> float:
    """min f / max |f| of the Fejer mean of the function with coefficients ``vec`` at
    truncation t, on a grid of twice its resolution, after turning it so that its mean (the
    (0, 0) coefficient) is real positive; -inf for a function of zero mean (never positive).

    The Fejer mean (weights (1 - |j|/(J+1))(1 - |m|/(M+1))) is the truncated series averaged
    with a positive kernel, so it is positive wherever the function is: the plain truncated
    series of a sharp positive eigenfunction dips below zero by its Gibbs ripples, which would
    read as a sign change; a second mode's O(1) sign change survives the averaging."""
    J, M = t
    c = vec.reshape(2 * M + 1, 2 * J + 1)
    mean = c[M, J]
    if abs(mean) <= 1e-14 * np.max(np.abs(c)):
        return -math.inf
    m, j = np.meshgrid(np.arange(-M, M + 1), np.arange(-J, J + 1), indexing="ij")
    fejer = (1.0 - np.abs(j) / (J + 1)) * (1.0 - np.abs(m) / (M + 1))
    grid = np.zeros((4 * M + 4, 4 * J + 4), dtype=complex)
    grid[m % grid.shape[0], j % grid.shape[1]] = fejer * c * (abs(mean) / mean)
    f = np.fft.ifft2(grid) * grid.size
    return float(np.min(f.real) / np.max(np.abs(f)))


def _eigenpairs(L: sp.csc_array, shift: float | None, k: int) -> tuple[np.ndarray, np.ndarray]:
    """All eigenpairs (dense) or the k nearest ``shift`` (shift-invert Arnoldi; ARPACK raises
    rather than return unconverged ones)."""
    if shift is None:
        return sl.eig(L.toarray(), check_finite=False)  # type: ignore[no-any-return]
    # off the previous value by a little, so that the factor stays regular if it is exact
    sigma = shift + 1e-7 * (1.0 + abs(shift))
    vals, vecs = spl.eigs(L, k=k, sigma=sigma, which="LM", tol=1e-13)
    return vals, vecs


def _principal(
    L: sp.csc_array, t: Truncation, shift: float | None
) -> tuple[float, float, np.ndarray]:
    """(principal eigenvalue, its eigenfunction's positivity, its coefficients) of the
    truncated matrix: the
    largest real part among the modes with a positive eigenfunction (looking further from the
    shift once if none of the nearest is).

    Not only real eigenvalues: near p = -1 an unstable system's principal eigenvalue has a
    nearly equal second one (eigenfunctions peaked at the stable and at the unstable Floquet
    direction, the mirror images of Lambda(-2 - p) = Lambda(p) + ...), and the truncation turns
    the pair into a complex one whose imaginary part, the square root of the truncation error,
    vanishes only slowly while its real part settles like any other value."""
    best, best_pos, best_vec = math.nan, -math.inf, np.zeros(L.shape[0], dtype=complex)
    for k in (8, 24):
        vals, vecs = _eigenpairs(L, shift, k)
        for i in np.argsort(-vals.real):
            pos = positivity(vecs[:, i], t)
            if pos > POSITIVITY_FLOOR:
                return float(vals.real[i]), pos, vecs[:, i]
            if pos > best_pos:
                best, best_pos, best_vec = float(vals.real[i]), pos, vecs[:, i]
        if shift is None:
            break
    return best, best_pos, best_vec  # no positive eigenfunction: the caller reports it


def edge_shares(vec: np.ndarray, t: Truncation) -> tuple[float, float]:
    """The shares of the coefficients' squared norm at |j| = J and at |m| = M: which
    direction an unresolved eigenfunction needs more of."""
    J, M = t
    w = np.abs(vec.reshape(2 * M + 1, 2 * J + 1)) ** 2
    total = float(w.sum())
    return float(w[:, [0, -1]].sum()) / total, float(w[[0, -1], :].sum()) / total


class _Solver:
    """The matrices of one system, cached by truncation, and the principal solves on them."""

    def __init__(self, op: AngularOperator) -> None:
        self.op = op
        self._cache: dict[Truncation, tuple[sp.csc_array, sp.csc_array]] = {}
        self.positive = True
        self.last: dict[Truncation, float] = {}
        self.edges: dict[Truncation, tuple[float, float]] = {}

    def matrices(self, t: Truncation) -> tuple[sp.csc_array, sp.csc_array]:
        if t not in self._cache:
            self._cache[t] = self.op.matrices(*t)
        return self._cache[t]

    def moment(self, p: float, t: Truncation, shift: float | None = None) -> float:
        """The principal eigenvalue at (p, t): shift-invert near ``shift``, or near the last
        value found at t, or near a dense solve's at t shrunk to ``COARSE_TRUNCATION`` (dense
        at t itself when t is no larger)."""
        if shift is None:
            shift = self.last.get(t)
        coarse = (min(t[0], COARSE_TRUNCATION[0]), min(t[1], COARSE_TRUNCATION[1]))
        if shift is None and coarse != t:
            shift = self.moment(p, coarse)
        L0, H = self.matrices(t)
        value, pos, vec = _principal(sp.csc_array(L0 + p * H), t, shift)
        self.positive = self.positive and pos > POSITIVITY_FLOOR
        self.last[t] = value
        self.edges[t] = edge_shares(vec, t)
        return value

    def lyapunov(self, t: Truncation, shift: float | None = None) -> float:
        """Khasminskii's :math:`\\int h\\,d\\mu` of the truncation: the left null vector l of
        L0 with l_00 = 1 (the constant's row of L0^H is zero, since L0 1 = 0 exactly, so it
        carries the normalisation instead), then :math:`\\lambda = l^H H e_{00}`."""
        L0, H = self.matrices(t)
        J, M = t
        i0 = int(self.op.index(J, M, np.array(0), np.array(0)))
        B = sp.lil_array(L0.conj().T)
        B[i0, :] = 0.0
        B[i0, i0] = 1.0
        rhs = np.zeros(L0.shape[0], dtype=complex)
        rhs[i0] = 1.0
        left = spl.splu(sp.csc_array(B)).solve(rhs)
        # l holds the density's own Fourier coefficients (<l, c> = int rho f for real rho):
        # a density, so positive once resolved, as a principal eigenfunction is
        self.positive = self.positive and positivity(left, t) > POSITIVITY_FLOOR
        self.edges[t] = edge_shares(left, t)
        return float(np.real(np.vdot(left, H[:, [i0]].toarray().ravel())))


def _settle(
    solver: _Solver,
    value: Callable[[Truncation, float | None], float],
    start: Truncation,
    adaptive: bool,
) -> tuple[float, AngularTruncation]:
    """Raise (J, M) until ``value`` moves by at most ATOL + RTOL |value| when J, and when M,
    is raised (each by half, at least 2 and 4); each solve starts from the last value.
    Converged needs the principal eigenfunction positive at the last three solves (the
    smaller truncations before them may be too coarse to resolve it)."""
    t, shift = start, None
    while True:
        solver.positive = True
        v = value(t, shift)
        ta = (t[0] + max(2, t[0] // 2), t[1])
        tp = (t[0], t[1] + max(4, t[1] // 2))
        va, vp = value(ta, v), value(tp, v)
        tol = ATOL + RTOL * abs(v)
        da, dp = abs(va - v), abs(vp - v)
        done = da <= tol and dp <= tol and solver.positive
        # an eigenfunction not yet positive is not resolved: raise the direction where more
        # of it sits at the truncation's edge
        ea, ep = solver.edges.get(t, (1.0, 1.0))
        unresolved = not solver.positive
        raise_a = da > tol or (unresolved and ea >= ep)
        raise_psi = dp > tol or (unresolved and ep >= ea)
        nxt = (ta[0] if raise_a else t[0], tp[1] if raise_psi else t[1])
        big = _unknowns((nxt[0] + max(2, nxt[0] // 2), nxt[1] + max(4, nxt[1] // 2)))
        if done or not adaptive or big > MAX_UNKNOWNS or math.isnan(v):
            ok = done and not math.isnan(v)
            return v, AngularTruncation(t, ta, tp, da, dp, tol, bool(ok))
        t, shift = nxt, v


def _prepare(system: Any, truncation: Any) -> tuple[_Solver, Truncation]:
    t = _check_truncation(truncation)
    if _unknowns(t) > MAX_UNKNOWNS:
        raise ParameterError(
            f"truncation {t} has {_unknowns(t)} unknowns: at most {MAX_UNKNOWNS} are formed"
        )
    return _Solver(angular_operator(_as_system(system))), t


def _pick_note(solver: _Solver) -> str:
    if solver.positive:
        return "principal eigenvalue: the largest with a positive eigenfunction"
    return (
        "NO positive eigenfunction at some truncation: the value is the most nearly positive "
        "mode's; treat with caution"
    )


@single_blas_thread
def moment_lyapunov(
    system: Any,
    p: float,
    truncation: Any = DEFAULT_TRUNCATION,
    *,
    adaptive: bool = True,
) -> MomentLyapunovResult:
    r""":math:`\Lambda(p) = \lim_t t^{-1}\log E|x(t)|^p` of a 2-D system at any real p: the
    principal eigenvalue of :math:`\mathcal{L}_p` (module docstring), settled in the
    truncation.

    Parameters
    ----------
    system : LinearSystem (n = 2), or eq. (8)'s point (eta, omega, b, Omega, gamma)
    p : float
        The moment degree, any real number with |p| <= ``MAX_ABS_P``.
    truncation : (int, int)
        The starting (J, M), the Fourier orders in 2a and psi.
    adaptive : bool
        Raise (J, M) until settled (up to ``MAX_UNKNOWNS`` unknowns).

    Returns
    -------
    MomentLyapunovResult
        ``moment_exponent`` [1/s]; for even p the p-th moment hierarchy's value.

    Raises
    ------
    ParameterError
        n != 2 (the even-p hierarchies and the Monte Carlo remain), gamma = 0, p not finite.

    Examples
    --------
    >>> r = moment_lyapunov((0.005, 0.5, 0.1, 1.0, 0.5), 2.0)   # eq. (21): -0.000171
    >>> round(r.moment_exponent, 6), r.converged
    (-0.000171, True)
    """
    p = float(check_real("p", p, lo=-MAX_ABS_P, hi=MAX_ABS_P))
    solver, t = _prepare(system, truncation)
    value, conv = _settle(solver, lambda tt, s: solver.moment(p, tt, s), t, adaptive)
    return MomentLyapunovResult(p, value, conv, _pick_note(solver))


@single_blas_thread
def lyapunov_exponent(
    system: Any, truncation: Any = DEFAULT_TRUNCATION, *, adaptive: bool = True
) -> LyapunovResult:
    r"""The almost-sure exponent :math:`\lambda = \lim_t t^{-1}\log|x(t)| = \Lambda'(0)` of a
    2-D system, from the left and right principal eigenvectors at p = 0 (Hellmann-Feynman;
    Khasminskii's formula :math:`\lambda = \int h\,d\mu`), settled in the truncation.

    Parameters
    ----------
    system : LinearSystem (n = 2), or eq. (8)'s point (eta, omega, b, Omega, gamma)
    truncation : (int, int)
        The starting (J, M).
    adaptive : bool

    Returns
    -------
    LyapunovResult
        ``lyapunov`` [1/s]; ``stable`` is almost-sure stability.

    Examples
    --------
    >>> r = lyapunov_exponent((0.005, 0.5, 0.1, 1.0, 0.5))
    >>> round(r.lyapunov, 7), r.stable
    (-0.0012528, True)
    """
    solver, t = _prepare(system, truncation)
    value, conv = _settle(solver, lambda tt, s: solver.lyapunov(tt), t, adaptive)
    note = "Hellmann-Feynman at p = 0: <l, H 1> / <l, 1>, l the stationary density" + (
        "" if solver.positive else "; the density is NOT positive yet: treat with caution"
    )
    return LyapunovResult(value, value < 0.0, conv, note)


def _bracket(
    moment: Callable[[float], MomentLyapunovResult], direction: float
) -> tuple[MomentLyapunovResult, MomentLyapunovResult] | None:
    """Two results on the side ``direction`` of 0 with Lambda < 0 at the inner and > 0 at the
    outer p (doubling out from |p| = 1, or halving in where Lambda(direction) > 0 already)."""
    outer = moment(direction)
    inner = None
    while outer.moment_exponent <= 0.0:
        if abs(outer.p) * 2 > MAX_ABS_P:
            return None
        inner, outer = outer, moment(2 * outer.p)
    while inner is None:
        trial = moment(outer.p / 2)
        if trial.moment_exponent < 0.0:
            inner = trial
        elif abs(trial.p) < 1e-3:
            return None
        else:
            outer = trial
    return inner, outer


@single_blas_thread
def stability_index(
    system: Any, truncation: Any = DEFAULT_TRUNCATION, *, adaptive: bool = True
) -> StabilityIndexResult:
    r"""The stability index :math:`\delta \ne 0`, :math:`\Lambda(\delta) = 0`, of a 2-D system
    (Arnold, Kliemann & Oeljeklaus 1986): on the side of 0 opposite to :math:`\lambda`'s sign
    (convexity puts it there), by Brent's method on :math:`\Lambda` at the truncation where the
    bracket's ends settled, then checked at that truncation's two larger ones.

    Parameters
    ----------
    system : LinearSystem (n = 2), or eq. (8)'s point (eta, omega, b, Omega, gamma)
    truncation : (int, int)
    adaptive : bool

    Returns
    -------
    StabilityIndexResult
        ``stability_index`` (None where Lambda keeps its sign up to ``MAX_ABS_P``).

    Examples
    --------
    >>> r = stability_index((0.005, 0.5, 0.1, 1.0, 0.5))   # Lambda(2) < 0 < Lambda(4)
    >>> 2 < r.stability_index < 4, r.converged
    (True, True)
    """
    lam = lyapunov_exponent(system, truncation, adaptive=adaptive)
    solver, t = _prepare(system, truncation)

    def moment(p: float) -> MomentLyapunovResult:
        value, conv = _settle(solver, lambda tt, s: solver.moment(p, tt, s), t, adaptive)
        return MomentLyapunovResult(p, value, conv, "")

    if lam.lyapunov == 0.0:
        return StabilityIndexResult(
            None, None, MAX_ABS_P, 0.0, 0.0, lam.convergence, "lyapunov = 0: delta = 0"
        )
    ends = _bracket(moment, -math.copysign(1.0, lam.lyapunov))
    if ends is None:
        note = f"Lambda keeps its sign for 0 < |p| <= {MAX_ABS_P:g} on that side"
        return StabilityIndexResult(None, None, MAX_ABS_P, lam.lyapunov, 0.0, lam.convergence, note)
    return _root(solver, ends, lam, adaptive)


def _brent(solver: _Solver, t: Truncation, lo: float, hi: float) -> float:
    """The root of Lambda in [lo, hi] at the fixed truncation t; an end where Lambda is 0, or
    the end nearer 0 where t moved a root at an end just outside (the settling after it says
    whether that held)."""
    f_lo, f_hi = solver.moment(lo, t), solver.moment(hi, t)
    if f_lo * f_hi >= 0.0:
        return lo if abs(f_lo) <= abs(f_hi) else hi
    return float(brentq(lambda q: solver.moment(q, t), lo, hi, xtol=1e-12, rtol=1e-12))


def _settled_at(solver: _Solver, p: float, t: Truncation, adaptive: bool) -> AngularTruncation:
    """Lambda(p) settled in the truncation from t: its convergence record."""
    return _settle(solver, lambda tt, s: solver.moment(p, tt, s), t, adaptive)[1]


def _root(
    solver: _Solver,
    ends: tuple[MomentLyapunovResult, MomentLyapunovResult],
    lam: LyapunovResult,
    adaptive: bool,
) -> StabilityIndexResult:
    """Brent's method at the larger of the ends' truncations, then Lambda(delta) settled in the
    truncation from there (an even p's ends settle early, a fractional delta may need more),
    and Brent again at the settled truncation if it moved.  delta's own uncertainty is the
    change of Lambda(delta) between the truncations over the bracket's secant slope (positive:
    Lambda(inner) <= 0 < Lambda(outer); delta may be the inner end itself, as at a point on the
    mean-square boundary, where delta = 2)."""
    inner, outer = ends
    t = (
        max(inner.convergence.truncation[0], outer.convergence.truncation[0]),
        max(inner.convergence.truncation[1], outer.convergence.truncation[1]),
    )
    lo, hi = sorted((inner.p, outer.p))
    for _ in range(4):
        delta = _brent(solver, t, lo, hi)
        conv = _settled_at(solver, delta, t, adaptive)
        if conv.truncation == t:
            break
        t = conv.truncation
    slope = (outer.moment_exponent - inner.moment_exponent) / abs(outer.p - inner.p)
    # the side searched is lambda's sign's: an unsettled lambda leaves delta unsettled too
    ok = conv.converged and inner.converged and outer.converged and lam.converged
    conv = replace(conv, converged=bool(ok))
    note = f"Brent's method on Lambda between p = {lo:g} and {hi:g}; {_pick_note(solver)}"
    difference = max(conv.difference_a, conv.difference_psi) / slope
    return StabilityIndexResult(delta, (lo, hi), MAX_ABS_P, lam.lyapunov, difference, conv, note)
