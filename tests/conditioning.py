"""Rounding budgets from conditioning, for tests that compare floating results of different
computations (a tolerance near rounding must come from the quantity's condition, not from the
last digits one CPU happened to give: vector width and BLAS kernels change those digits).

An eigenvalue: LAPACK's nonsymmetric eigen-solve (``np.linalg.eigvals``) is backward stable,
the computed eigenvalues are exact for ``M + E`` with ``||E||_2 <= p(N) eps ||M||_2``, and the
rounding in assembling ``M`` (each entry a short sum of products of rounded terms) is a
perturbation of the same kind. To first order a simple eigenvalue moves by at most
``kappa ||E||_2`` with ``kappa = ||x|| ||y|| / |y^H x|`` (right and left eigenvectors;
Wilkinson; LAPACK Users' Guide, section 4.8). With ``p(N) = N``, the conservative choice for a
size ``N``, one computation of the eigenvalue is within ``N eps kappa ||M||_2`` of the exact one.
A maximum over the spectrum (spectral radius, abscissa) moves no more than its eigenvalue,
provided the top eigenvalue is separated from the next by more than that (checked).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any
from unittest import mock

import numpy as np
import scipy.linalg

EPS = float(np.finfo(np.float64).eps)


def eigenvalue_rounding(m: np.ndarray, which: str = "abs") -> tuple[complex, float]:
    """The top eigenvalue of ``m`` (largest ``|lambda|`` for ``which = "abs"``, largest real
    part for ``"real"``) and a bound on its rounding error in float64, ``N eps kappa ||M||_2``
    (module docstring)."""
    m = np.asarray(m)
    w, left, right = scipy.linalg.eig(m, left=True, right=True)
    key = np.abs(w) if which == "abs" else w.real
    order = np.argsort(key)
    top = order[-1]
    x, y = right[:, top], left[:, top]
    kappa = np.linalg.norm(x) * np.linalg.norm(y) / abs(np.vdot(y, x))
    bound = m.shape[0] * EPS * kappa * np.linalg.norm(m, 2)
    # the top is its own eigenvalue (a conjugate twin has the same |lambda|, real part and
    # kappa): the next distinct one lies beyond the rounding, so the maximum follows the top
    rest = key[order[:-1]]
    rest = rest[np.abs(w[order[:-1]] - np.conj(w[top])) > bound]
    assert rest.size == 0 or key[top] - rest.max() > 2 * bound, (key[top], rest.max(), bound)
    return complex(w[top]), float(bound)


@contextmanager
def eigen_solves() -> Iterator[list[tuple[np.ndarray, np.ndarray]]]:
    """Record each ``np.linalg.eigvals`` call made inside: ``(matrix, eigenvalues)``."""
    seen: list[tuple[np.ndarray, np.ndarray]] = []
    real = np.linalg.eigvals

    def spy(m: Any) -> np.ndarray:
        w = real(m)
        seen.append((np.array(m), w))
        return w

    with mock.patch.object(np.linalg, "eigvals", spy):
        yield seen


def recursion_rate_rounding(rate: Callable[[], float], dt: float) -> tuple[float, float]:
    """``rate()`` (a :mod:`sdesim.discrete` rate, ``log(rho) / dt`` of its recursion matrix)
    and a bound on its rounding error: the spectral radius's ``N eps kappa ||M||_2`` over
    ``rho dt`` (``d log(rho) = d rho / rho``), plus the rounding of ``log`` and of the division.
    The matrix is the one whose eigen-solve gives the rate bit for bit."""
    with eigen_solves() as seen:
        r = rate()
    for m, w in seen:
        if m.ndim == 2 and float(np.log(np.max(np.abs(w))) / dt) == r:
            rho, bound = eigenvalue_rounding(m, "abs")
            return r, bound / (abs(rho) * dt) + 2 * EPS * abs(r)
    raise AssertionError("no eigen-solve gave the rate")


def path_rounding(steps: int, per_step: float = 8.0, spread: float = 3.0) -> float:
    """A bound on how far ``log E[Q](t)`` of two runs of the same paths may drift apart when
    their steps agree to rounding only (different but equivalent formulas, or the same formulas
    compiled for other shapes), after ``steps`` steps.

    Each step rounds the state by about ``per_step`` eps relative to its size (a handful of
    operations on terms no larger than the state, its coefficients' own rounding included).
    A nearly norm-preserving linear map (``|rate| t`` small, as at the points the tests use)
    carries each of these to the end without growth beyond ``spread``, the condition of
    ``Q``'s form (3 for ``th^2 + th th' + th'^2``), so they add up at most linearly; ``Q``
    is quadratic (2x) and two runs each carry theirs (2x): ``4 spread steps per_step eps``.
    The paths' errors partly cancel in the mean, so the differences seen are far smaller.
    """
    return 4.0 * spread * steps * per_step * EPS


def slope_rounding(curve_rounding: float, window: float) -> float:
    """A bound on a least-squares slope's change over a window of length ``window`` on a uniform
    grid when the curve moves by at most ``curve_rounding`` at each point: the slope's weights
    ``(t - mean t) / sum (t - mean t)^2`` sum in absolute value to ``3 / window``."""
    return 3.0 * curve_rounding / window
