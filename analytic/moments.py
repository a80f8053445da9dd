r"""Moment Lyapunov exponents of eq. (8) for even p: the p-th moment hierarchy.

The moment Lyapunov function :math:`\Lambda(p) = \lim_t t^{-1} \log E[|x(t)|^p]`,
:math:`x = (\theta, \dot\theta)`, carries the whole stochastic stability of eq. (8):
:math:`\Lambda(2)` is the mean-square rate of eq. (21), its slope at 0 is the almost-sure
(top Lyapunov) exponent, and it is convex with :math:`\Lambda(0) = 0` (Arnold, Oeljeklaus &
Pardoux 1986; Xie, *Dynamic Stability of Structures*, 2006).  ``docs/moments.md`` explains it.

For an even p the moments of degree p close under the generator, as eq. (21) does for p = 2.
With :math:`m_{a,k}(t) = E[\theta^a \dot\theta^{p-a} e^{ik\psi}]`, ``a = 0..p``, Ito's formula
for :math:`\psi = \Omega t + \phi + \gamma W` gives

.. math::
    \dot m_{a,k} = a\, m_{a-1,k} - (p-a)\,\eta\, m_{a,k} - (p-a)\,\omega^2 m_{a+1,k}
      - (p-a)\,\tfrac{\omega^2 b}{2}\,(m_{a+1,k+1} + m_{a+1,k-1})
      + (ik\Omega - \tfrac{k^2\gamma^2}{2})\, m_{a,k},

(:math:`\cos\psi\, e^{ik\psi} = (e^{i(k+1)\psi} + e^{i(k-1)\psi})/2`).  Truncated at
:math:`|k| \le n` it is a linear system of size :math:`(p+1)(2n+1)`, and :math:`\Lambda(p)` is
its top real eigenvalue, accepted and checked for convergence in n exactly as for eq. (21)
(:func:`analytic.mathieu_hierarchy.accept_top`, :func:`analytic.mathieu_hierarchy.converge`).  Every norm of
``x`` gives the same exponent, so :math:`E[Q^{p/2}]`, ``Q = th^2 + th th' + th'^2``, grows at
the same rate.  At p = 2 the system is eq. (21) written in the monomials
:math:`(\dot\theta^2, \theta\dot\theta, \theta^2)`: the same spectrum.
"""

from __future__ import annotations

import numpy as np

from analytic._blas import single_blas_thread
from analytic._validate import ParameterError, check_coefficients, check_int
from analytic.mathieu_hierarchy import (
    DEFAULT_TRUNCATION,
    MAX_TRUNCATION,
    HierarchyResult,
    accept_top,
    converge,
)

__all__ = [
    "pth_moment_matrix",
    "moment_lyapunov_exponent",
    "moment_boundary",
    "check_moment_order",
    "MAX_MOMENT",
]

#: The largest even p offered (the system grows as p n).
MAX_MOMENT = 12


def check_moment_order(p: int) -> int:
    """``p``, checked: an even moment order from 2 to :data:`MAX_MOMENT` (the hierarchy closes
    for even p only), for eq. (8)'s hierarchy and any system's."""
    p = check_int("p", p, lo=2, hi=MAX_MOMENT)
    if p % 2:
        raise ParameterError(
            f"p = {p} is not allowed: the moment hierarchy closes for even p only (2, 4, ..., "
            f"{MAX_MOMENT}); odd and fractional p come from the Monte Carlo (sdesim spectrum)"
        )
    return p


def pth_moment_matrix(
    eta: float, omega: float, b: float, Omega: float, gamma: float, p: int, truncation: int
) -> np.ndarray:
    """The truncated p-th moment hierarchy, a complex matrix of size ``(p+1)(2n+1)``.

    Unknowns ordered by Fourier order ``k = -n..n``, and within an order by the power ``a`` of
    theta (``m_{a,k} = E[th^a th'^(p-a) e^{ik psi}]``, ``a = 0..p``).
    """
    n = truncation
    size = p + 1
    M = np.zeros(((2 * n + 1) * size, (2 * n + 1) * size), dtype=complex)
    w2 = omega * omega

    def at(k: int, a: int) -> int:
        return (k + n) * size + a

    for k in range(-n, n + 1):
        diag = 1j * k * Omega - 0.5 * k * k * gamma * gamma
        for a in range(size):
            c = p - a
            row = at(k, a)
            M[row, row] += diag - c * eta
            if a > 0:
                M[row, at(k, a - 1)] += a
            if c > 0:
                M[row, at(k, a + 1)] += -c * w2
                for kk in (k - 1, k + 1):
                    if -n <= kk <= n:
                        M[row, at(kk, a + 1)] += -c * w2 * b / 2
    return M


def _edge_weight(vec: np.ndarray, n: int, size: int) -> float:
    w = np.abs(vec) ** 2
    edge = w[:size].sum() + w[-size:].sum()  # k = -n and k = n
    return float(edge / w.sum())


def _top_mode(p, eta, omega, b, Omega, gamma, n):
    vals, vecs = np.linalg.eig(pth_moment_matrix(eta, omega, b, Omega, gamma, p, n))
    return accept_top(vals, vecs, lambda v: _edge_weight(v, n, p + 1))


@single_blas_thread
def moment_lyapunov_exponent(
    eta: float,
    omega: float,
    b: float,
    Omega: float,
    gamma: float,
    p: int = 2,
    truncation: int = DEFAULT_TRUNCATION,
    *,
    adaptive: bool = True,
    max_truncation: int = 120,
) -> HierarchyResult:
    r"""The p-th moment Lyapunov exponent :math:`\Lambda(p)` of eq. (8), even p, by the p-th
    moment hierarchy, with the truncation and edge-mode checks of eq. (21)'s.

    Parameters
    ----------
    eta, omega, b, Omega, gamma : coefficients of eq. (8) (model units).
    p : even integer, 2..:data:`MAX_MOMENT`; p = 2 is the mean-square rate.
    truncation : starting truncation n in the Fourier order of psi.
    adaptive : raise n until converged (up to ``max_truncation``).

    Returns
    -------
    HierarchyResult, its ``growth_rate`` :math:`\Lambda(p)` [1/time].

    Examples
    --------
    >>> r = moment_lyapunov_exponent(0.005, 0.5, 0.1, 1.0, 0.1, 2)  # eq. (21): +0.017616
    >>> round(r.growth_rate, 6), r.converged
    (0.017616, True)
    >>> moment_lyapunov_exponent(0.005, 0.5, 0.1, 1.0, 0.5, 4).growth_rate > 0  # 2nd decays
    True
    """
    p = check_moment_order(p)
    eta, omega, b, Omega, gamma = map(float, check_coefficients(eta, omega, b, Omega, gamma))
    hi = MAX_TRUNCATION if p <= 4 else max(20, MAX_TRUNCATION * 4 // p)
    n = check_int("truncation", truncation, lo=1, hi=hi)
    max_truncation = check_int("max_truncation", min(max_truncation, hi), lo=n, hi=hi)
    return converge(
        lambda k: _top_mode(p, eta, omega, b, Omega, gamma, min(k, hi)),
        n,
        adaptive=adaptive,
        max_truncation=max_truncation,
    )


def _top_real(p, eta, omega, b, Omega, gamma, n) -> float:
    return _top_mode(p, eta, omega, b, Omega, gamma, n)[0]


@single_blas_thread
def moment_boundary(
    eta: float,
    omegas: np.ndarray,
    Omega: float,
    gamma: float,
    p: int,
    b_range: tuple[float, float] = (0.0, 1.0),
    truncation: int = DEFAULT_TRUNCATION,
) -> np.ndarray:
    """The least ``b`` at which ``Lambda(p)`` turns positive, for each omega (NaN where it stays
    negative over ``b_range``): the p-th moment stability boundary on the (omega, b) plane.

    ``Lambda(p)`` rises with ``b``; the boundary is found by a scan of 21 points and Brent's
    method on the first sign change, at a fixed truncation (check it with
    :func:`moment_lyapunov_exponent` where it matters, as the charts of eq. 21 do).
    """
    from scipy.optimize import brentq

    p = check_moment_order(p)
    lo, hi = float(b_range[0]), float(b_range[1])
    grid = np.linspace(lo, hi, 21)
    out = np.full(len(np.atleast_1d(omegas)), np.nan)
    for j, w in enumerate(np.atleast_1d(omegas)):
        w = float(w)
        vals = [_top_real(p, eta, w, b, Omega, gamma, truncation) for b in grid]
        for i in range(len(grid) - 1):
            if vals[i] < 0.0 <= vals[i + 1]:
                out[j] = brentq(
                    lambda b, w=w: _top_real(p, eta, w, b, Omega, gamma, truncation),
                    grid[i],
                    grid[i + 1],
                    xtol=1e-5,
                )
                break
            if vals[i] >= 0.0 and i == 0:
                out[j] = grid[0]
                break
    return out
