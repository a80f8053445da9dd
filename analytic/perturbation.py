"""Asymptotic stability boundaries: eq. (16) at gamma = 0 and first-order averaging for gamma > 0.

Both are approximations for small b and eta against Omega; the exact answers come from
:mod:`analytic.mathieu_floquet` (gamma = 0) and :mod:`analytic.mathieu_hierarchy` (any gamma), which the tests
compare them with.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analytic._blas import single_blas_thread
from analytic._validate import check_positive


@dataclass(frozen=True)
class TransitionCurves:
    """The two frequencies bounding the principal tongue, from eq. (16).

    Attributes
    ----------
    b : ndarray
        Parametric depths where the curves were evaluated, shape ``S``.
    omega_lower, omega_upper : ndarray
        The bounding natural frequencies [rad/s], shape ``S``; NaN where ``b`` lies below the
        tongue's tip (no instability there at first order), see ``exists``.
    exists : ndarray of bool
        Whether the tongue reaches depth ``b`` (``b >= b_tip``), shape ``S``.
    b_tip : float
        The tongue's tip, ``4 eta / Omega``.
    """

    b: np.ndarray
    omega_lower: np.ndarray
    omega_upper: np.ndarray
    exists: np.ndarray
    b_tip: float


def transition_curves(eta: float, b, Omega: float) -> TransitionCurves:
    r"""Principal-tongue transition curves of eq. (16) (first-order perturbation, gamma = 0).

    With :math:`\beta_2 = \omega^2/\Omega^2` and :math:`\beta_1 = \eta / (2\Omega b)` (eq. 11),

    .. math:: \beta_2 = \tfrac14 \pm b\sqrt{\tfrac1{64} - \beta_1^2},

    so the tongue exists for :math:`b \ge 4\eta/\Omega` (its tip) and
    :math:`\omega = \Omega\sqrt{\beta_2}`.

    Parameters
    ----------
    eta : float
        Damping coefficient [1/s], >= 0.
    b : float or array_like
        Parametric depth(s), >= 0, any shape ``S``.
    Omega : float
        Mean angular frequency of the crowd force [rad/s], > 0.

    Returns
    -------
    TransitionCurves

    Examples
    --------
    >>> tc = transition_curves(0.005, [0.01, 0.1], 1.0)
    >>> tc.b_tip, bool(tc.exists[0]), round(float(tc.omega_upper[1]), 4)
    (0.02, False, 0.5121)
    """
    eta = float(check_positive("eta", eta, allow_zero=True))
    Omega = float(check_positive("Omega", Omega))
    b_arr = np.asarray(check_positive("b", b, allow_zero=True), dtype=float)
    b_tip = 4.0 * eta / Omega
    exists = b_arr >= b_tip
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        beta1 = np.where(b_arr > 0, eta / (2.0 * Omega * np.where(b_arr > 0, b_arr, 1.0)), np.inf)
        half = b_arr * np.sqrt(np.clip(1.0 / 64.0 - beta1**2, 0.0, None))
    lo = Omega * np.sqrt(np.clip(0.25 - half, 0.0, None))
    hi = Omega * np.sqrt(0.25 + half)
    lo = np.where(exists, lo, np.nan)
    hi = np.where(exists, hi, np.nan)
    return TransitionCurves(b=b_arr, omega_lower=lo, omega_upper=hi, exists=exists, b_tip=b_tip)


def averaged_matrix(eta: float, omega: float, b: float, Omega: float, gamma: float) -> np.ndarray:
    r"""The 3x3 mean-square matrix of first-order averaging near the principal resonance.

    In a frame turning with half the random phase, :math:`\psi/2`, the slow amplitudes obey a
    linear Ito SDE with drift :math:`-(\eta/2 + \gamma^2/8) I + \Delta R + \kappa S` and
    diffusion :math:`-(\gamma/2) R\,dW` (``R`` the rotation generator, ``S`` the reflection,
    :math:`\Delta = \omega - \Omega/2`, :math:`\kappa = b\Omega/8`).  The trace ``s``, the
    off-diagonal ``p`` and the difference ``d`` of their second moments then obey
    :math:`\dot s = -\eta s + 4\kappa p`,
    :math:`\dot p = \kappa s - (\eta + g_2) p - \Delta d`,
    :math:`\dot d = 4\Delta p - (\eta + g_2) d`, with :math:`g_2 = \gamma^2/2`.
    Asymptotic: valid for b, eta and gamma^2 small against Omega, and omega near Omega/2.
    """
    g2 = 0.5 * gamma**2
    kappa = b * Omega / 8.0
    delta = omega - 0.5 * Omega
    return np.array(
        [
            [-eta, 4.0 * kappa, 0.0],
            [kappa, -(eta + g2), -delta],
            [0.0, 4.0 * delta, -(eta + g2)],
        ]
    )


@single_blas_thread
def averaged_growth_rate(eta: float, omega: float, b: float, Omega: float, gamma: float) -> float:
    r"""Mean-square growth rate by first-order averaging (asymptotic, see :func:`averaged_matrix`).

    At exact tuning :math:`\omega = \Omega/2` it reduces to
    :math:`\tfrac12[-(2\eta + g_2) + \sqrt{g_2^2 + 16 (b\Omega/8)^2}]` [1/s].

    Examples
    --------
    >>> round(averaged_growth_rate(0.005, 0.5, 0.1, 1.0, 0.0), 6)   # -eta + b Omega / 4
    0.02
    """
    eta = float(check_positive("eta", eta, allow_zero=True))
    omega = float(check_positive("omega", omega))
    b = float(check_positive("b", b, allow_zero=True))
    Omega = float(check_positive("Omega", Omega))
    gamma = float(check_positive("gamma", gamma, allow_zero=True))
    return float(np.max(np.linalg.eigvals(averaged_matrix(eta, omega, b, Omega, gamma)).real))


def averaged_boundary(eta: float, omega, Omega: float, gamma: float) -> np.ndarray:
    r"""Critical depth b_crit(omega) of the principal tongue by first-order averaging.

    .. math::
        b_{crit}(\omega) = \frac{8}{\Omega}
        \sqrt{\frac{\eta\,[(\eta + g_2)^2 + 4\Delta^2]}{4(\eta + g_2)}},\qquad
        g_2 = \gamma^2/2,\ \Delta = \omega - \Omega/2 .

    Asymptotic (b, eta, gamma^2 small against Omega); at gamma = 0 and Delta = 0 it is the
    tip 4 eta/Omega of eq. (16).  Shape of ``omega`` is kept.

    Examples
    --------
    >>> float(averaged_boundary(0.005, 0.5, 1.0, 0.0))
    0.02
    """
    eta = float(check_positive("eta", eta, allow_zero=True))
    Omega = float(check_positive("Omega", Omega))
    gamma = float(check_positive("gamma", gamma, allow_zero=True))
    w = np.asarray(check_positive("omega", omega), dtype=float)
    g2 = 0.5 * gamma**2
    if eta + g2 == 0.0:
        return np.zeros_like(w)
    delta = w - 0.5 * Omega
    return (8.0 / Omega) * np.sqrt(eta * ((eta + g2) ** 2 + 4.0 * delta**2) / (4.0 * (eta + g2)))


def averaged_b_min(eta: float, Omega: float, gamma: float) -> float:
    r"""Least critical depth by averaging, :math:`(4/\Omega)\sqrt{\eta(\eta + \gamma^2/2)}`."""
    return float(averaged_boundary(eta, 0.5 * float(check_positive("Omega", Omega)), Omega, gamma))
