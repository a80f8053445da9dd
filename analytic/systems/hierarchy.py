r"""The p-th moment hierarchy of any system (even p; p = 2 the mean-square rate), docs/systems.md.

With :math:`M_{\alpha,m} = E[x^\alpha e^{im\psi}]` over the degree-p monomials and Ito's rule
for :math:`e^{im\psi}` (:math:`x` itself carries no dW),

.. math::
    \dot M_m = \left(im\Omega - \tfrac{m^2\gamma^2}{2}\right) M_m + D_0 M_m
      + \sum_k \left[\tfrac{D_k}{2}(M_{m+k} + M_{m-k})
                     + \tfrac{E_k}{2i}(M_{m+k} - M_{m-k})\right],

:math:`D_0 = D_p(A_0)`, :math:`D_k = D_p(A_k)`, :math:`E_k = D_p(B_k)`
(:func:`~analytic.systems.generator.generator_matrix`), since
:math:`\cos k\psi\, e^{im\psi} = (e^{i(m+k)\psi} + e^{i(m-k)\psi})/2` and
:math:`\sin k\psi\, e^{im\psi} = (e^{i(m+k)\psi} - e^{i(m-k)\psi})/(2i)`.  Truncated at
:math:`|m| \le N` and written in the real form :math:`M_0 = P_0` real,
:math:`M_m = P_m + iQ_m` (:math:`M_{-m} = \overline{M_m}`), it is a real system of size
:math:`s(2N+1)` with the complex one's spectrum.  The growth rate of :math:`E[Q^{p/2}]` is its
top real eigenvalue, accepted and checked for convergence in N by eq. (21)'s own
:func:`analytic.mathieu_hierarchy.accept_top` and :func:`analytic.mathieu_hierarchy.converge`.
"""

from __future__ import annotations

import functools
from math import comb
from typing import Any, cast

import numpy as np
import scipy.linalg as sl
import scipy.sparse as sp
import scipy.sparse.linalg as spl

from analytic._blas import single_blas_thread
from analytic._validate import ParameterError, check_int
from analytic.mathieu_hierarchy import DEFAULT_TRUNCATION, HierarchyResult, accept_top, converge
from analytic.moments import check_moment_order
from analytic.systems.generator import generator_matrix, monomials, quadratic_weights
from analytic.systems.system import LinearSystem, SystemStack

__all__ = [
    "MAX_HIERARCHY_SIZE",
    "expected_Q",
    "hierarchy_exponent",
    "moment_matrix",
    "stack_moment_matrix",
]

#: The largest truncated matrix formed (the convergence check's, s (2 N_check + 1) rows): a
#: dense eigen-solve of this size takes about 10 s on one core; beyond it the check would run
#: for minutes.
MAX_HIERARCHY_SIZE = 2000


def max_truncation_for(n: int, p: int) -> int:
    """The largest truncation N whose convergence check (at max(2N, N + 10)) stays within
    ``MAX_HIERARCHY_SIZE``; 0 when even N = 1 does not."""
    s = comb(n + p - 1, p)
    top = (MAX_HIERARCHY_SIZE // s - 1) // 2  # the largest check truncation
    return max(0, min(top // 2, top - 10))


def _add(M: np.ndarray, s: int, m: int, j: int, R: np.ndarray, I: np.ndarray) -> None:  # noqa: E741
    """Add the coupling (R + iI) M_j to dM_m/dt in the real form (P_m, Q_m), in place.

    With Re M_j = P_|j| and Im M_j = sign(j) Q_|j| (Q_0 = 0):
    dP_m += R P_|j| - sign(j) I Q_|j|,  dQ_m += sign(j) R Q_|j| + I P_|j|  (m >= 1 only).
    """

    def p(k: int) -> slice:
        return slice(0, s) if k == 0 else slice((2 * k - 1) * s, 2 * k * s)

    def q(k: int) -> slice:
        return slice(2 * k * s, (2 * k + 1) * s)

    a, sg = abs(j), int(np.sign(j))
    M[:, p(m), p(a)] += R
    if sg:
        M[:, p(m), q(a)] -= sg * I
    if m >= 1:
        M[:, q(m), p(a)] += I
        if sg:
            M[:, q(m), q(a)] += sg * R


@functools.lru_cache(maxsize=256)
def _patterns(N: int, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Where harmonic k's cos and sin couplings sit in the real form, as (2N+1)-square
    patterns of scalar blocks (s = 1): the shifts m -> m + k and m -> m - k with
    (D_k - i s_j E_k) / 2 (see :func:`_add`)."""
    cos, sin = np.zeros((2, 1, 2 * N + 1, 2 * N + 1))
    one = np.ones((1, 1, 1))
    for m in range(N + 1):
        for j, sj in ((m + k, 1), (m - k, -1)):
            if abs(j) <= N:
                _add(cos, 1, m, j, 0.5 * one, 0.0 * one)
                _add(sin, 1, m, j, 0.0 * one, -0.5 * sj * one)
    return cos[0], sin[0]


@functools.lru_cache(maxsize=64)
def _diagonal_patterns(N: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The patterns of D_0 (each mode), -m^2/2 (times gamma^2) and m (times Omega)."""
    eye, decay, turn = np.zeros((3, 1, 1, 2 * N + 1, 2 * N + 1))
    one = np.ones((1, 1, 1))
    for m in range(N + 1):
        _add(eye[0], 1, m, m, one, 0.0 * one)
        _add(decay[0], 1, m, m, -0.5 * m * m * one, 0.0 * one)
        _add(turn[0], 1, m, m, 0.0 * one, m * one)
    return eye[0, 0], decay[0, 0], turn[0, 0]


def _kron(pattern: np.ndarray, blocks: np.ndarray) -> np.ndarray:
    """kron(pattern, blocks[p]) for each p: (P, a s, a s)."""
    a, (P, s) = pattern.shape[0], blocks.shape[:2]
    out = pattern[None, :, None, :, None] * blocks[:, None, :, None, :]
    return np.asarray(out.reshape(P, a * s, a * s))


def stack_moment_matrix(stack: SystemStack, truncation: int, p: int = 2) -> np.ndarray:
    """The truncated real-form p-th moment hierarchy of each system of a stack.

    Assembled as a sum of Kronecker products: patterns over the Fourier blocks (where each
    operator acts, from :func:`_add`) times the monomial operators D_0, D_k, E_k.

    Returns
    -------
    ndarray, shape (P, s (2N + 1), s (2N + 1))
        Unknowns ordered ``(P_0, P_1, Q_1, ..., P_N, Q_N)``, each a block of the s monomials
        of :func:`~analytic.systems.generator.monomials`.
    """
    N = truncation
    D0 = generator_matrix(stack.A0, p)
    P, s = D0.shape[0], D0.shape[-1]
    eye, decay, turn = _diagonal_patterns(N)
    ident = np.broadcast_to(np.eye(s), (P, s, s))
    M = _kron(eye, D0)
    M += _kron(decay, ident * (stack.gamma**2)[:, None, None])
    M += _kron(turn, ident * stack.Omega[:, None, None])
    if stack.ks:
        Dc = generator_matrix(stack.cos, p)  # (P, K, s, s)
        Ds = generator_matrix(stack.sin, p)
        for idx, k in enumerate(stack.ks):
            cos, sin = _patterns(N, k)
            M += _kron(cos, Dc[:, idx])
            if Ds[:, idx].any():
                M += _kron(sin, Ds[:, idx])
    return M


def moment_matrix(
    system: LinearSystem, truncation: int = DEFAULT_TRUNCATION, p: int = 2
) -> np.ndarray:
    """The truncated real-form p-th moment hierarchy of one system (see the module docstring).

    Parameters
    ----------
    system : LinearSystem
    truncation : int
        N >= 1: Fourier orders |m| <= N.
    p : int
        Even moment degree (2: second moments, the mean-square rate).

    Returns
    -------
    ndarray, shape (s (2N + 1), s (2N + 1)), s = C(n + p - 1, p)

    Examples
    --------
    >>> from analytic.systems import mathieu
    >>> moment_matrix(mathieu(), 15).shape     # eq. (21)'s size 3 (2n + 1)
    (93, 93)
    """
    p = check_moment_order(p)
    N = check_int("truncation", truncation, lo=1, hi=max(1, max_truncation_for(system.n, p)))
    return np.asarray(stack_moment_matrix(system.stack(), N, p)[0])


def _edge_weight(vec: np.ndarray, s: int) -> float:
    """Share of an eigenvector's norm in the |m| = N blocks (the last 2 s entries)."""
    w = np.abs(vec) ** 2
    return float(w[-2 * s :].sum() / w.sum())


class _LazyVectors:
    """Eigenvectors computed on demand by inverse iteration (``vecs[:, i]``), so that
    :func:`~analytic.mathieu_hierarchy.accept_top` pays for the few vectors it inspects, not for all:
    the hierarchy is banded, so a sparse LU of ``M - lambda`` costs little next to the dense
    eigenvalue solve (the largest part of a point's time)."""

    def __init__(self, M: np.ndarray, vals: np.ndarray) -> None:
        self.M, self.vals = sp.csc_array(M), vals

    def __getitem__(self, key: tuple[Any, int]) -> np.ndarray:
        lam = self.vals[key[1]]
        size = self.M.shape[0]
        # off the computed eigenvalue by a rounding-sized amount, so the factor is regular;
        # three solves then leave the eigenvector's direction to machine precision
        shift = lam + 1e-10 * (1.0 + abs(lam))
        lu = spl.splu((self.M - shift * sp.eye_array(size, format="csc")).tocsc())
        v = np.random.default_rng(0).standard_normal(size) + 0j
        for _ in range(3):
            v = lu.solve(v)
            v = v / np.linalg.norm(v)
        return np.asarray(v)


def top_mode(M: np.ndarray, s: int) -> tuple[float, float, float, float]:
    """:func:`analytic.mathieu_hierarchy.accept_top` of a real-form hierarchy matrix with blocks of s."""
    vals = sl.eigvals(M, check_finite=False, overwrite_a=False)
    # accept_top only reads vecs[:, i]: the lazy vectors stand in for the full matrix
    vecs = cast(np.ndarray, _LazyVectors(M, vals))
    return accept_top(vals, vecs, lambda v: _edge_weight(v, s))


@single_blas_thread
def hierarchy_exponent(
    system: LinearSystem,
    p: int = 2,
    truncation: int = DEFAULT_TRUNCATION,
    *,
    adaptive: bool = True,
    max_truncation: int = 120,
) -> HierarchyResult:
    r"""The general p-th moment hierarchy's :math:`\Lambda(p)` of any system, even p, with eq.
    (21)'s checks (a real top eigenvalue, no edge mode, converged in the truncation); the
    parameters and result are :func:`analytic.moment_exponent`'s, which calls this for systems
    without eq. (8)'s form.  ``max_truncation`` is capped so that the check's matrix stays
    within ``MAX_HIERARCHY_SIZE``.

    Examples
    --------
    >>> from analytic.systems import mathieu
    >>> r = hierarchy_exponent(mathieu(0.005, 0.5, 0.1, 1.0, 0.1))   # eq. (21): +0.017616
    >>> round(r.growth_rate, 6), r.converged
    (0.017616, True)
    """
    p = check_moment_order(p)
    if not isinstance(system, LinearSystem):
        raise ParameterError("system must be a LinearSystem (analytic.systems)")
    hi = max_truncation_for(system.n, p)
    if hi < 1:
        raise ParameterError(
            f"p = {p} is too large for n = {system.n}: the hierarchy would exceed "
            f"{MAX_HIERARCHY_SIZE} unknowns; use a smaller p"
        )
    n = check_int("truncation", truncation, lo=1, hi=hi)
    top = check_int("max_truncation", min(max_truncation, hi), lo=n, hi=hi)
    stack = system.stack()
    s = comb(system.n + p - 1, p)
    return converge(
        lambda k: top_mode(stack_moment_matrix(stack, k, p)[0], s),
        n,
        adaptive=adaptive,
        max_truncation=top,
    )


@single_blas_thread
def expected_Q(
    system: LinearSystem,
    times: Any,
    x0: Any,
    truncation: int = DEFAULT_TRUNCATION,
) -> np.ndarray:
    r""":math:`E[Q(t)] = E[x(t)^T S x(t)]` from the truncated second-moment hierarchy, for
    :math:`x(0) = x_0` and a uniform initial phase (:math:`M_m(0) = 0` for :math:`m \ne 0`).

    Parameters
    ----------
    system : LinearSystem
    times : array_like, shape (T,)
        Times [s], >= 0.
    x0 : array_like, shape (n,)
    truncation : int

    Returns
    -------
    ndarray, shape (T,)
    """
    x0 = np.asarray(x0, dtype=float)
    if x0.shape != (system.n,) or not np.all(np.isfinite(x0)):
        raise ParameterError(f"x0 must be {system.n} finite numbers")
    t = np.atleast_1d(np.asarray(times, dtype=float))
    if not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ParameterError("times must be finite and >= 0")
    M = moment_matrix(system, truncation, 2)
    s = M.shape[0] // (2 * truncation + 1)
    v0 = np.zeros(M.shape[0])
    v0[:s] = [np.prod(x0 ** np.array(alpha)) for alpha in monomials(system.n, 2)]  # x0^alpha
    w = quadratic_weights(system.S)
    return np.array([w @ (sl.expm(M * ti) @ v0)[:s] for ti in t])
