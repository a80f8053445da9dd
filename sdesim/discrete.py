"""A scheme's own exact growth rate: the Fourier-mode recursion of its second moments.

Given the phase ``psi_e`` that a step sees, one step of the schemes with an ``eval_fraction``
(:class:`~sdesim.schemes.EulerMaruyama`, :class:`~sdesim.schemes.StrangSplit`,
:class:`~sdesim.schemes.StrangRotor`, and :class:`~sdesim.schemes.DeterministicPhaseSplit`
at gamma = 0) is a linear map ``(th, th') -> M(psi_e) (th, th')`` (for ``eps3 = 0``), so
``X = (th^2, th th', th'^2)`` maps by a 3x3 matrix ``S(psi_e)``, a trigonometric polynomial
in ``psi_e`` of degree ``2 phase_degree``: ``S = sum_j S_j exp(i j psi_e)``.  The phase moves
by ``psi_e = psi_n + Omega a h + gamma dW_1``, ``psi_{n+1} = psi_e + Omega (1 - a) h +
gamma dW_2`` with ``a`` the scheme's ``eval_fraction`` and ``dW`` drawn from the run's noise
law. Hence the modes ``U_k^n = E[exp(i k psi_n) X_n]`` obey exactly::

    U_k^{n+1} = f_k((1 - a) h) sum_j S_j f_{k+j}(a h) U_{k+j}^n,
    f_m(tau) = exp(i m Omega tau) phi(m gamma sqrt(tau)),

with ``phi`` the characteristic function of the unit increment (``exp(-u^2/2)`` for Gaussian
noise, ``1 - 2p + 2p cos(a u)`` for the three-point law of :mod:`sdesim.noise`): the discrete
twin of the moment hierarchy (docs/hierarchy.md). Truncated at ``|k| <= K``,
the scheme's growth rate of ``E[Q]`` is ``log(spectral radius) / h``. The Monte Carlo ensemble
of that scheme must match it within its interval, whatever the step's bias, and it must approach
the hierarchy's rate as ``h -> 0`` at the scheme's weak order: the tests use it for both.
Milstein's state carries ``z`` off the unit circle, so it has no such closed recursion here.
The three-point law enters only through ``phi``, so the recursion gives the exact bias of the
cheap noise, free of Monte Carlo error.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from analytic._validate import ParameterError, check_int, check_positive, check_real
from sdesim.noise import GaussianNoise, Noise
from sdesim.schemes import Params, Scheme, resolve

__all__ = ["step_matrix", "scheme_growth_rate"]


def step_matrix(
    scheme: Scheme | str,
    eta: float,
    omega: float,
    b: float,
    Omega: float,
    gamma: float,
    dt: float,
    psi_e: np.ndarray,
) -> np.ndarray:
    """``M(psi_e)``: the 2x2 map of one homogeneous step that sees the phase ``psi_e``.

    Obtained by applying ``scheme.step`` to the unit vectors with zero noise and the phase at
    the step start set so that the phase the step sees is ``psi_e``.

    Returns
    -------
    ndarray, shape ``psi_e.shape + (2, 2)``.
    """
    sch, _ = resolve(scheme, "auto", gamma)
    if sch.eval_fraction is None:
        raise ParameterError(
            f"scheme = {sch.name!r} has no exact discrete rate: its state "
            "does not carry the exact phase (use 'default', 'strang', 'strang-3pt' or 'euler')"
        )
    with jax.enable_x64(True):
        params = Params(*(jnp.float64(p) for p in (eta, omega, b, Omega, gamma, 0.0)))
        coeffs = sch.prepare(params, dt)
        psi0 = jnp.asarray(psi_e, dtype=jnp.float64) - Omega * sch.eval_fraction * dt
        dw = jnp.zeros(sch.noise_dim, dtype=jnp.float64)

        def column(th, v):
            out = jax.vmap(lambda p: sch.observe(sch.step(sch.init(th, v, p), coeffs, dw, dt)))(
                psi0.ravel()
            )
            return jnp.stack(out, axis=-1)

        one, zero = jnp.float64(1.0), jnp.float64(0.0)
        m = jnp.stack([column(one, zero), column(zero, one)], axis=-1)
        return np.asarray(m).reshape(np.shape(psi_e) + (2, 2))


def _second_moment_map(m: np.ndarray) -> np.ndarray:
    """3x3 map of ``X = (th^2, th th', th'^2)`` for ``(th, th') -> m (th, th')``."""
    a, b, c, d = m[..., 0, 0], m[..., 0, 1], m[..., 1, 0], m[..., 1, 1]
    rows = [
        [a * a, 2 * a * b, b * b],
        [a * c, a * d + b * c, b * d],
        [c * c, 2 * c * d, d * d],
    ]
    return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)


def scheme_growth_rate(
    scheme: Scheme | str,
    eta: float,
    omega: float,
    b: float,
    Omega: float,
    gamma: float,
    dt: float,
    *,
    modes: int = 30,
    noise: str | Noise = "auto",
) -> float:
    """Exact growth rate of ``E[Q]`` for the discrete scheme with step ``dt``.

    Parameters
    ----------
    scheme : ``'default'`` (resolved as the ensemble resolves it:
        :func:`sdesim.schemes.resolve`), ``'strang'``, ``'strang-3pt'``, ``'euler'``,
        ``'yoshida4'`` (gamma = 0), or the scheme object.
    eta, omega, b, Omega, gamma : parameters of eq. (8) (model units, see
        :class:`~sdesim.schemes.Params`).
    dt : time step.
    modes : truncation ``K`` of the Fourier modes, ``|k| <= K`` (matrix of size
        ``3 (2 K + 1)``). As for the hierarchy, convergence is fast for ``gamma > 0``; at
        ``gamma = 0`` the truncation can hold spurious modes (docs/hierarchy.md).
    noise : the noise law, as for :func:`sdesim.simulate` (``'auto'``: the scheme's own).

    Returns
    -------
    float : ``log(rho) / dt`` with ``rho`` the spectral radius of the truncated recursion
        [1/time].

    Examples
    --------
    >>> r = scheme_growth_rate("default", 0.005, 0.5, 0.1, 1.0, 0.5, 0.05)
    >>> abs(r - (-0.000171)) < 2e-5
    True
    """
    check_positive("eta", eta, allow_zero=True)
    check_positive("omega", omega, allow_zero=True)
    check_real("b", b)
    check_positive("Omega", Omega)
    check_positive("gamma", gamma, allow_zero=True)
    check_positive("dt", dt)
    k_max = check_int("modes", modes, lo=4, hi=400)
    sch, law = resolve(scheme, noise, gamma)
    phi = (law or GaussianNoise()).characteristic
    degree = 2 * sch.phase_degree  # of S(psi_e) in exp(i psi_e)
    samples = 1 << (2 * degree + 1).bit_length()  # > 2 degree + 1 angles: exact coefficients
    angles = 2 * np.pi * np.arange(samples) / samples
    s = _second_moment_map(step_matrix(sch, eta, omega, b, Omega, gamma, dt, angles))
    # S_j = (1/N) sum_s S(psi_s) exp(-i j psi_s): exact for |j| <= degree since N > 2 degree + 1
    js = np.arange(-degree, degree + 1)
    s_j = np.einsum("js,sab->jab", np.exp(-1j * np.outer(js, angles)), s) / samples
    a = sch.eval_fraction
    assert a is not None

    def f(m, tau):
        return np.exp(1j * m * Omega * tau) * phi(m * gamma * np.sqrt(tau))

    n = 2 * k_max + 1
    big = np.zeros((3 * n, 3 * n), dtype=complex)
    for row, k in enumerate(range(-k_max, k_max + 1)):
        for j, sj in zip(js, s_j, strict=True):
            m = k + j
            if abs(m) > k_max:
                continue
            col = m + k_max
            big[3 * row : 3 * row + 3, 3 * col : 3 * col + 3] += (
                f(k, (1 - a) * dt) * f(m, a * dt) * sj
            )
    rho = np.max(np.abs(np.linalg.eigvals(big)))
    return float(np.log(rho) / dt)
