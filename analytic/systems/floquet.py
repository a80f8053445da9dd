r"""Floquet theory for any system at gamma = 0: the exact mean-square growth rate.

At gamma = 0 the phase is :math:`\psi = \Omega t + \phi` and :math:`\dot x = A(\psi)x` is
periodic with :math:`T = 2\pi/\Omega`.  Its monodromy matrix :math:`\Phi(T)` (the flow over one
period from :math:`\phi = 0`; another :math:`\phi` gives a similar matrix) has the multipliers
:math:`\mu_i`, and every solution's Q grows like :math:`\max|\mu|^{2t/T}` whatever :math:`\phi`,
so the growth rate of :math:`E[Q]` over a uniform phase is
:math:`\Lambda = 2\ln\max_i|\mu_i| / T`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analytic._blas import single_blas_thread
from analytic._validate import ParameterError, check_int
from analytic.systems.system import LinearSystem, SystemStack

__all__ = ["FLOQUET_ATOL", "SystemFloquet", "floquet", "stack_floquet_rate", "stack_monodromy"]

# RK4 steps per period and per cycle of the fastest motion.  RK4's relative error per period
# is ~ (h rho)^4 / 120 a step; at 400 steps a cycle that is ~5e-11 a period, far below any rate
# a chart resolves (checked by step doubling and against scipy's DOP853 in the tests).
_STEPS_PER_CYCLE = 400
# Step matrices are formed in blocks of systems of about this many bytes (8 arrays live).
_BLOCK_BYTES = 32 * 2**20
# ln of the largest float64 less a margin: multipliers below exp(this) are reported as they are.
_LOG_FLOAT_MAX = 700.0
#: A Floquet rate is accepted (``converged``) when doubling its RK4 steps moves it by less
#: than this [1/s]: RK4's error falls 16-fold per doubling, so the doubled rate is then good
#: to well below 1e-10, the agreement asked of the general path with eq. (8)'s.
FLOQUET_ATOL = 1e-9


@dataclass(frozen=True)
class SystemFloquet:
    """The Floquet rate of a system at gamma = 0 and how it was obtained.

    Attributes
    ----------
    growth_rate : float
        Lambda = 2 ln max|mu| / T [1/s].
    multipliers : ndarray, shape (n,), complex
        The monodromy matrix's eigenvalues, divided by ``exp(log_scale)``.
    log_scale : float
        0 unless the multipliers would overflow float64 (a strongly unstable system); then
        the monodromy matrix is ``exp(log_scale)`` times the one whose eigenvalues are
        ``multipliers``.
    steps : int
        RK4 steps over the period.
    """

    growth_rate: float
    multipliers: np.ndarray
    log_scale: float
    steps: int


def default_steps(stack: SystemStack) -> int:
    """RK4 steps a period: 400 per cycle of the fastest motion (spectral radius of A(psi)
    over Omega, sampled in psi) and per cycle of the highest harmonic, at least 400."""
    kmax = max(stack.ks, default=0)
    psi = np.linspace(0.0, 2 * np.pi, 8 * kmax + 1, endpoint=False)
    A = stack.matrix(psi)
    speed = float(np.max(np.abs(np.linalg.eigvals(A)) / stack.Omega[:, None, None]))
    return int(_STEPS_PER_CYCLE * max(1.0, np.ceil(max(speed, kmax))))


def _step_matrices(stack: SystemStack, steps: int) -> np.ndarray:
    """RK4's step matrices R_i (Y_{i+1} = R_i Y_i) for dY/dpsi = F(psi) Y, F = A / Omega, over
    psi in [0, 2 pi], for every system and step at once: shape (P, steps, n, n)."""
    h = 2.0 * np.pi / steps
    # F on the half-step grid once: step i uses F(i h), F((i + 1/2) h) and F((i + 1) h)
    F = stack.matrix(0.5 * h * np.arange(2 * steps + 1)) / stack.Omega[:, None, None, None]
    f0, fh, f1 = F[:, 0:-1:2], F[:, 1::2], F[:, 2::2]
    eye = np.eye(stack.n)
    # RK4 applied to Y = I: k1 = f0, k2 = fh (I + h k1 / 2), k3 = fh (I + h k2 / 2), ...
    k1 = f0
    k2 = fh @ (eye + 0.5 * h * k1)
    k3 = fh @ (eye + 0.5 * h * k2)
    k4 = f1 @ (eye + h * k3)
    return np.asarray(eye + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4))


def _product(R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R[:, -1] ... R[:, 1] R[:, 0] by pairwise products (log2(steps) vectorised levels), each
    level renormalised so that no product overflows: (matrix / exp(log_scale), log_scale)."""
    log_scale = np.zeros(R.shape[:2])
    while R.shape[1] > 1:
        if R.shape[1] % 2:  # pad with the identity at the end (it acts last)
            R = np.concatenate([R, np.broadcast_to(np.eye(R.shape[-1]), R[:, :1].shape)], axis=1)
            log_scale = np.concatenate([log_scale, np.zeros((R.shape[0], 1))], axis=1)
        R = R[:, 1::2] @ R[:, 0::2]
        norm = np.max(np.abs(R), axis=(-2, -1))
        R = R / norm[..., None, None]
        log_scale = log_scale[:, 1::2] + log_scale[:, 0::2] + np.log(norm)
    return R[:, 0], log_scale[:, 0]


def stack_monodromy(stack: SystemStack, steps: int) -> tuple[np.ndarray, np.ndarray]:
    r"""Monodromy matrices of a stack of systems, renormalised.

    Classical RK4 for :math:`dY/d\psi = A(\psi) Y / \Omega`, :math:`Y(0) = I` over
    :math:`\psi \in [0, 2\pi]` (one period for every system, whatever its Omega).  The ODE is
    linear, so each RK4 step is a matrix R_i; they are formed for all steps at once and
    multiplied pairwise (no Python loop over steps), in blocks of systems.

    Returns
    -------
    Phi : ndarray, shape (P, n, n)
        The monodromy matrices divided by ``exp(log_scale)``.
    log_scale : ndarray, shape (P,)
    """
    per = max(1, _BLOCK_BYTES // (8 * steps * stack.n**2 * 8))
    out, logs = [], []
    for i in range(0, stack.size, per):
        sel = slice(i, i + per)
        part = stack.take(sel)
        Phi, log_scale = _product(_step_matrices(part, steps))
        out.append(Phi)
        logs.append(log_scale)
    return np.concatenate(out), np.concatenate(logs)


def stack_floquet_rate(stack: SystemStack, steps: int | None = None) -> tuple[np.ndarray, int]:
    """The Floquet rate 2 ln max|mu| / T of each system of a stack (gamma ignored), and the
    RK4 steps used: shape (P,)."""
    steps = default_steps(stack) if steps is None else steps
    Phi, log_scale = stack_monodromy(stack, steps)
    mu = np.linalg.eigvals(Phi)
    with np.errstate(divide="ignore"):  # a zero multiplier is -inf in the log, never the max
        top = np.log(np.max(np.abs(mu), axis=-1))
    return stack.Omega * (top + log_scale) / np.pi, steps


@single_blas_thread
def floquet(system: LinearSystem, *, steps: int | None = None) -> SystemFloquet:
    r"""Exact mean-square growth rate of a system at gamma = 0 from its monodromy matrix.

    .. math:: \Lambda = \frac{2}{T}\ln\max_i|\mu_i|,\qquad T = \frac{2\pi}{\Omega}.

    Parameters
    ----------
    system : LinearSystem
        Its gamma must be 0 (the phase is then periodic).
    steps : int, optional
        RK4 steps over the period (default :func:`default_steps`).

    Returns
    -------
    SystemFloquet

    Examples
    --------
    >>> from analytic.systems import mathieu
    >>> r = floquet(mathieu(0.005, 0.5, 0.1, 1.0, 0.0))   # docs/hierarchy.md: +0.019993
    >>> round(r.growth_rate, 5), r.steps
    (0.01999, 400)
    """
    if not isinstance(system, LinearSystem):
        raise ParameterError("system must be a LinearSystem (analytic.systems)")
    if system.gamma != 0.0:
        raise ParameterError(
            f"gamma = {system.gamma:g}: Floquet needs gamma = 0 (a periodic phase); use the "
            "hierarchy for gamma > 0"
        )
    stack = system.stack()
    steps = default_steps(stack) if steps is None else check_int("steps", steps, lo=8)
    Phi, log_scale = stack_monodromy(stack, steps)
    mu, scale = np.linalg.eigvals(Phi[0]), float(log_scale[0])
    top = float(np.log(np.max(np.abs(mu))))
    rate = system.Omega * (top + scale) / np.pi
    if top + scale < _LOG_FLOAT_MAX:  # representable: report the multipliers themselves
        mu, scale = mu * np.exp(scale), 0.0
    return SystemFloquet(float(rate), mu, scale, steps)
