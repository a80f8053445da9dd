"""Floquet theory for eq. (8) at gamma = 0: the exact mean-square growth rate.

With gamma = 0 the phase is psi = Omega t + phi and eq. (8) is a damped Mathieu equation with
period T = 2 pi / Omega.  Its monodromy matrix Phi(T) has multipliers mu_1, mu_2 with
mu_1 mu_2 = exp(-eta T) (Liouville), and every solution's Q = th^2 + th th' + th'^2 grows like
|mu|^(2t/T) whatever phi, so the growth rate of E[Q] is Lambda = 2 log max|mu| / T.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._blas import single_blas_thread
from analytic._validate import check_coefficients, check_int

# Steps per forcing period and per natural period for the fixed-step RK4 monodromy.  RK4's
# relative error per period is ~ (omega h)^4 / 120; at 400 steps per period of the fastest
# motion that is ~5e-11, far below any growth rate a chart resolves (checked against scipy's
# DOP853 at rtol 1e-12 in the tests).
_STEPS_PER_PERIOD = 400


@dataclass(frozen=True)
class FloquetResult:
    """Mean-square growth rate at gamma = 0 and how it was obtained.

    Attributes
    ----------
    growth_rate : ndarray
        Lambda = 2 log max|mu| / T [1/s], shape of the broadcast inputs.
    multipliers : ndarray
        The two Floquet multipliers, shape ``(..., 2)`` (complex).
    steps : int
        RK4 steps taken over one period.
    """

    growth_rate: np.ndarray
    multipliers: np.ndarray
    steps: int

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: the rate (a number or nested lists), the multipliers as [re, im] pairs."""
        mu = np.asarray(self.multipliers)
        rate = np.asarray(self.growth_rate)
        return {
            "growth_rate": rate.tolist(),
            "multipliers": np.stack([mu.real, mu.imag], axis=-1).tolist(),
            "steps": int(self.steps),
        }

    def format(self) -> str:
        """The rate and the multipliers' moduli, in words."""
        rate = np.asarray(self.growth_rate)
        mods = np.abs(np.asarray(self.multipliers)).reshape(-1)
        if rate.ndim == 0:
            return (
                f"Floquet growth rate {float(rate):+.6g} 1/s (|mu| = {mods[0]:.6g}, "
                f"{mods[1]:.6g}; {self.steps} RK4 steps a period)"
            )
        return f"Floquet growth rates over {rate.size} points ({self.steps} RK4 steps a period)"


def monodromy(eta, omega, b, Omega, steps: int | None = None) -> tuple[np.ndarray, int]:
    r"""Monodromy matrix of :math:`\ddot\theta + \eta\dot\theta + \omega^2(1 + b\cos\Omega t)\theta = 0`.

    Integrates :math:`Y' = [[0, 1], [-\omega^2(1 + b\cos\Omega t), -\eta]]\,Y`, :math:`Y(0) = I`
    over one period :math:`T = 2\pi/\Omega` with classical RK4, vectorised over the broadcast
    shape ``S`` of the inputs.

    Returns
    -------
    Phi : ndarray, shape ``S + (2, 2)``
    steps : int
    """
    eta, omega, b, Omega = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (eta, omega, b, Omega))
    )
    T = 2.0 * np.pi / Omega
    if steps is None:
        fastest = np.max(omega * np.sqrt(1.0 + np.abs(b)) * T / (2.0 * np.pi), initial=1.0)
        fastest = max(fastest, float(np.max(eta * T, initial=0.0)))
        steps = int(_STEPS_PER_PERIOD * max(1.0, np.ceil(fastest)))
    h = T / steps
    w2 = omega**2
    shape = eta.shape
    # Y holds the columns (th, th') of the two fundamental solutions: Y[..., 0, :] = th.
    th = np.zeros(shape + (2,))
    dth = np.zeros(shape + (2,))
    th[..., 0] = 1.0
    dth[..., 1] = 1.0
    eta_, w2_, b_, Om_, h_ = (x[..., None] for x in (eta, w2, b, Omega, h))

    def acc(t, x, v):
        return -w2_ * (1.0 + b_ * np.cos(Om_ * t)) * x - eta_ * v

    for i in range(steps):
        t = i * h_
        k1x, k1v = dth, acc(t, th, dth)
        k2x, k2v = (
            dth + 0.5 * h_ * k1v,
            acc(t + 0.5 * h_, th + 0.5 * h_ * k1x, dth + 0.5 * h_ * k1v),
        )
        k3x, k3v = (
            dth + 0.5 * h_ * k2v,
            acc(t + 0.5 * h_, th + 0.5 * h_ * k2x, dth + 0.5 * h_ * k2v),
        )
        k4x, k4v = dth + h_ * k3v, acc(t + h_, th + h_ * k3x, dth + h_ * k3v)
        th = th + h_ / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x)
        dth = dth + h_ / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
    Phi = np.stack([th, dth], axis=-2)
    return Phi, steps


@single_blas_thread
def floquet_growth_rate(eta, omega, b, Omega, *, steps: int | None = None) -> FloquetResult:
    r"""Exact mean-square growth rate of eq. (8) at gamma = 0, from the monodromy matrix.

    .. math:: \Lambda = \frac{2}{T}\log\max_i|\mu_i|,\qquad T = \frac{2\pi}{\Omega},

    where :math:`\mu_i` are the eigenvalues of the monodromy matrix of eq. (8) with
    :math:`\psi = \Omega t`.  Array-friendly: inputs broadcast to a shape ``S``.

    Parameters
    ----------
    eta : float or array_like
        Damping coefficient [1/s], >= 0.
    omega : float or array_like
        Natural frequency [rad/s], > 0.
    b : float or array_like
        Parametric depth, >= 0.
    Omega : float or array_like
        Angular frequency of the crowd force [rad/s], > 0.
    steps : int, optional
        RK4 steps per period (default: 400 per period of the fastest motion).

    Returns
    -------
    FloquetResult

    Examples
    --------
    >>> r = floquet_growth_rate(0.005, 0.5, 0.1, 1.0)     # docs/hierarchy.md: +0.019993
    >>> round(float(r.growth_rate), 5)
    0.01999
    >>> round(float(floquet_growth_rate(0.005, 0.5, 0.0, 1.0).growth_rate), 6)   # b = 0: -eta
    -0.005
    """
    check_coefficients(eta, omega, b, Omega, 0.0)
    if steps is not None:
        steps = check_int("steps", steps, lo=8)
    Phi, steps = monodromy(eta, omega, b, Omega, steps)
    mu = np.linalg.eigvals(Phi)
    T = 2.0 * np.pi / np.asarray(Omega, dtype=float)
    rate = 2.0 * np.log(np.max(np.abs(mu), axis=-1)) / T
    return FloquetResult(growth_rate=rate, multipliers=mu, steps=steps)
