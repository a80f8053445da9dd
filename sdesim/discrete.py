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

import functools
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from analytic._blas import single_blas_thread
from analytic._validate import ParameterError, check_int, check_positive, check_real
from sdesim.noise import GaussianNoise, Noise
from sdesim.schemes import Params, Scheme, resolve

__all__ = [
    "step_matrix",
    "step_maps",
    "recursion_rates",
    "scheme_growth_rate",
    "system_scheme_growth_rate",
    "second_moment_map",
]


def step_maps(
    sch: Scheme, params: Any, n: int, dt: float, Omega: np.ndarray, psi_e: Any
) -> np.ndarray:
    """``M(psi_e)`` of every point: the ``n x n`` map of one homogeneous step of ``sch`` that
    sees the phase ``psi_e``, from ``sch.step`` applied to the unit vectors with zero noise.

    ``params``: the points' coefficients (leading axis ``P``), ``Omega`` shape ``(P,)``,
    ``psi_e`` shape ``(G,)``. Returns shape ``(P, G, n, n)``. All points go through the step
    at once, compiled once per scheme, dimension and step (op by op the step's primitives
    would each compile on first use: seconds in a fresh process).
    """
    with jax.enable_x64(True):
        host = jax.tree_util.tree_map(
            lambda a: jnp.asarray(a, dtype=jnp.float64), sch.host_params(params, dt)
        )
        psi = jnp.asarray(psi_e, dtype=jnp.float64).ravel()
        out = _compiled_maps(sch, n, float(dt))(host, jnp.asarray(Omega, dtype=jnp.float64), psi)
        return np.asarray(out)  # (P, G, n, n): column j is e_j's image


@functools.lru_cache(maxsize=64)
def _compiled_maps(sch: Scheme, n: int, dt: float) -> Any:
    """The jitted body of :func:`step_maps` for one scheme, dimension and step (the step is
    static: the noise law's spread is a Python number of it)."""

    def maps(host: Any, Omega: Any, psi: Any) -> Any:
        coeffs = sch.prepare(jax.tree_util.tree_map(lambda a: a[:, None], host), dt)
        psi0 = psi[None, :] - Omega[:, None] * (sch.eval_fraction or 0.0) * dt
        dw = jnp.zeros((sch.noise_dim,) + psi0.shape, dtype=psi0.dtype)
        shape = psi0.shape
        cols = []
        for j in range(n):
            x0 = tuple(jnp.full(shape, float(i == j)) for i in range(n))
            out = sch.observe(sch.step(sch.initial_state(x0, psi0), coeffs, dw, dt))
            cols.append(jnp.stack([jnp.broadcast_to(v, shape) for v in out], axis=-1))
        return jnp.stack(cols, axis=-1)

    return jax.jit(maps)


def _exact_scheme(sch: Scheme) -> Scheme:
    if sch.eval_fraction is None:
        raise ParameterError(
            f"scheme = {sch.name!r} has no exact discrete rate: its state "
            "does not carry the exact phase (use 'default', 'strang', 'strang-3pt' or 'euler')"
        )
    return sch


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
    """``M(psi_e)``: the 2x2 map of one homogeneous step of eq. (8) that sees the phase
    ``psi_e``.

    Obtained by applying ``scheme.step`` to the unit vectors with zero noise and the phase at
    the step start set so that the phase the step sees is ``psi_e``.

    Returns
    -------
    ndarray, shape ``psi_e.shape + (2, 2)``.
    """
    sch, _ = resolve(scheme, "auto", gamma)
    params = Params(*(np.array([float(p)]) for p in (eta, omega, b, Omega, gamma, 0.0)))
    maps = step_maps(_exact_scheme(sch), params, 2, dt, np.array([Omega]), psi_e)
    return maps[0].reshape(np.shape(psi_e) + (2, 2))


def _pairs(n: int) -> list[tuple[int, int]]:
    return [(i, j) for i in range(n) for j in range(i, n)]


def second_moment_map(m: np.ndarray) -> np.ndarray:
    """The map of the second moments ``X_ij = x_i x_j`` (``i <= j``) for ``x -> m x``.

    ``m`` has shape ``(..., n, n)``; the result ``(..., s, s)`` with ``s = n (n + 1) / 2``, the
    pairs in the order ``(0, 0), (0, 1), ..., (1, 1), ...`` (eq. 8: ``(th^2, th th', th'^2)``):
    ``X'_ab = sum_{i <= j} (m_ai m_bj + m_aj m_bi [i != j]) X_ij``.
    """
    pairs = _pairs(m.shape[-1])
    rows = []
    for a, b in pairs:
        row = []
        for i, j in pairs:
            v = m[..., a, i] * m[..., b, j]
            if i != j:
                v = v + m[..., a, j] * m[..., b, i]
            row.append(v)
        rows.append(np.stack(row, axis=-1))
    return np.stack(rows, axis=-2)


@single_blas_thread  # eigenvalues of a few hundred wide: one thread is faster
def recursion_rates(
    sch: Scheme,
    law: Noise | None,
    params: Any,
    n: int,
    dt: float,
    k_max: int,
) -> np.ndarray:
    """``log(spectral radius) / dt`` of the truncated Fourier-mode recursion (module docstring)
    of every point of ``params`` (leading axis ``P``), shape ``(P,)``."""
    degree = 2 * sch.phase_degree  # of S(psi_e) in exp(i psi_e)
    samples = 1 << (2 * degree + 1).bit_length()  # > 2 degree + 1 angles: exact coefficients
    angles = 2 * np.pi * np.arange(samples) / samples
    Omega = np.atleast_1d(np.asarray(params.Omega, dtype=float))
    gamma = np.atleast_1d(np.asarray(params.gamma, dtype=float))
    s = second_moment_map(step_maps(sch, params, n, dt, Omega, angles))
    # S_j = (1/N) sum_s S(psi_s) exp(-i j psi_s): exact for |j| <= degree since N > 2 degree + 1
    js = np.arange(-degree, degree + 1)
    s_j = np.einsum("js,psab->pjab", np.exp(-1j * np.outer(js, angles)), s) / samples
    return np.array(
        [
            _rate_of(s_j[p], js, sch, law, float(Omega[p]), float(gamma[p]), dt, k_max)
            for p in range(len(Omega))
        ]
    )


def _rate_of(
    s_j: np.ndarray,
    js: np.ndarray,
    sch: Scheme,
    law: Noise | None,
    Omega: float,
    gamma: float,
    dt: float,
    k_max: int,
) -> float:
    """One point's rate from its map's Fourier coefficients ``s_j`` (shape ``(J, s, s)``):
    ``log(rho) / dt``, rho the largest modulus of the eigenvalues of the recursion's matrix,
    taken in its real form (:func:`real_form`), all of them by LAPACK's dense solver."""
    big = recursion_matrix(s_j, js, sch, law, Omega, gamma, dt, k_max)
    rho = np.max(np.abs(np.linalg.eigvals(real_form(big, s_j.shape[-1], k_max))))
    return float(np.log(rho) / dt)


def recursion_matrix(
    s_j: np.ndarray,
    js: np.ndarray,
    sch: Scheme,
    law: Noise | None,
    Omega: float,
    gamma: float,
    dt: float,
    k_max: int,
) -> np.ndarray:
    """The truncated recursion's matrix (module docstring), ``(s (2K + 1))`` square, modes
    ``k = -K ... K`` in blocks of ``s``: block ``(k, k + j)`` is
    ``f_k((1 - a) h) f_{k+j}(a h) S_j``.  Each block is one product, set once (no two ``j``
    share a block), so the numbers are those of a sum over ``j`` block by block."""
    phi = (law or GaussianNoise()).characteristic
    a = sch.eval_fraction
    assert a is not None
    ks = np.arange(-k_max, k_max + 1)

    def f(tau: float) -> np.ndarray:
        return np.exp(1j * ks * Omega * tau) * phi(ks * gamma * np.sqrt(tau))

    size, modes = s_j.shape[-1], 2 * k_max + 1
    row, which = np.meshgrid(np.arange(modes), np.arange(len(js)), indexing="ij")
    col = row + np.asarray(js)[which]  # the block of mode m = k + j
    inside = (col >= 0) & (col < modes)
    row, which, col = row[inside], which[inside], col[inside]
    blocks = np.zeros((modes, size, modes, size), dtype=complex)
    blocks[row, :, col, :] = (f((1 - a) * dt)[row] * f(a * dt)[col])[:, None, None] * s_j[which]
    return blocks.reshape(size * modes, size * modes)


def real_form(big: np.ndarray, size: int, k_max: int) -> np.ndarray:
    """The recursion's matrix in the real coordinates ``(U_0, Re U_k, Im U_k)``, ``k >= 1``:
    similar to ``big``, so with its eigenvalues, and real, so that LAPACK's real solver finds
    them (about half the time of the complex one at 183 wide).

    The moments are real, so ``U_{-k} = conj(U_k)``, and the matrix keeps that: block
    ``(-k, -m)`` is the conjugate of ``(k, m)`` (``S_{-j} = conj(S_j)``,
    ``f_{-m} = conj(f_m)``).  With ``U_{+-m} = a_m +- i b_m``,
    ``U'_k = A_k0 U_0 + sum_m (A_km + A_k,-m) a_m + i (A_km - A_k,-m) b_m``; its real and
    imaginary parts for ``k >= 0`` (the imaginary part of ``U'_0`` is 0) are the rows."""
    b = big.reshape(2 * k_max + 1, size, 2 * k_max + 1, size)
    up = k_max + np.arange(k_max + 1)  # the rows of k >= 0
    m_up, m_down = k_max + np.arange(1, k_max + 1), k_max - np.arange(1, k_max + 1)
    zero = b[up][:, :, k_max]  # (K + 1, s, s): the column of U_0
    plus = b[up][:, :, m_up] + b[up][:, :, m_down]  # (K + 1, s, K, s)
    minus = b[up][:, :, m_up] - b[up][:, :, m_down]
    n0, n1 = size * (k_max + 1), size * k_max
    top = np.concatenate(
        [zero.real.reshape(n0, size), plus.real.reshape(n0, n1), -minus.imag.reshape(n0, n1)],
        axis=1,
    )
    low = np.concatenate(
        [zero.imag[1:].reshape(n1, size), plus.imag[1:].reshape(n1, n1)]
        + [minus.real[1:].reshape(n1, n1)],
        axis=1,
    )
    return np.concatenate([top, low], axis=0)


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
    params = Params(*(np.array([float(p)]) for p in (eta, omega, b, Omega, gamma, 0.0)))
    return float(recursion_rates(_exact_scheme(sch), law, params, 2, dt, k_max)[0])


def system_scheme_growth_rate(
    system: Any,
    dt: float,
    *,
    scheme: str = "default",
    noise: str = "auto",
    modes: int = 30,
    form: str = "auto",
) -> float:
    """Exact growth rate of ``E[Q]`` for a linear system's discrete split step with step ``dt``
    (:mod:`sdesim.systems.scheme`), by the same Fourier-mode recursion as
    :func:`scheme_growth_rate`, on the ``n (n + 1) / 2`` second moments ``x_i x_j``.

    Parameters
    ----------
    system : an :class:`analytic.LinearSystem`.
    dt : the time step.
    scheme, noise : as for :func:`sdesim.simulate` of a system.
    modes : truncation ``K`` of the Fourier modes, ``|k| <= K``.
    form : ``'auto'``: where the system runs on eq. (8)'s own step
        (:func:`sdesim.systems.points.step_form`), that step's rate
        (:func:`scheme_growth_rate`, bit for bit); ``'general'``: the general split step's.

    Examples
    --------
    >>> from analytic import mathieu
    >>> s = mathieu(0.005, 0.5, 0.1, 1.0, 0.5)
    >>> a = system_scheme_growth_rate(s, 0.05, form="general")   # two steps written apart
    >>> b = scheme_growth_rate("default", 0.005, 0.5, 0.1, 1.0, 0.5, 0.05)
    >>> abs(a - b) < 1e-12, system_scheme_growth_rate(s, 0.05) == b
    (True, True)
    """
    from sdesim.systems.points import step_form, system_points
    from sdesim.systems.scheme import check_system_scheme

    check_positive("dt", dt)
    k_max = check_int("modes", modes, lo=4, hi=400)
    eq8 = step_form(system, form)
    if eq8 is not None:
        check_system_scheme(scheme)
        return scheme_growth_rate(scheme, *eq8.coefficients, dt, modes=k_max, noise=noise)
    pts = system_points(system)
    sch, law = pts.structure.resolve(scheme, noise, float(system.gamma))
    return float(recursion_rates(sch, law, pts.params, pts.structure.n, dt, k_max)[0])
