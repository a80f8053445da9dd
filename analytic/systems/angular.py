r"""The generator of :math:`r^p` on the angle-phase torus of a 2-D system, as a Galerkin matrix.

For :math:`\dot x = A(\psi)x`, :math:`x \in \mathbb{R}^2`, write :math:`x = r\,u(a)`,
:math:`u = (\cos a, \sin a)`, :math:`u_\perp = (-\sin a, \cos a)`.  Then

.. math::
    \frac{d\log r}{dt} = h(a, \psi) = u^T A(\psi)\,u, \qquad
    \frac{da}{dt} = g(a, \psi) = u_\perp^T A(\psi)\,u,

and :math:`E[r^p f(a, \psi)]` evolves under
:math:`\mathcal{L}_p f = g f_a + \Omega f_\psi + \tfrac{\gamma^2}{2} f_{\psi\psi} + p\,h f`
on the torus (a mod pi, psi mod 2 pi): :math:`\Lambda(p)` is its principal eigenvalue
(Wedig 1988; Xie, *Dynamic Stability of Structures*, 2006, the chapters on moment Lyapunov
exponents; Arnold, Kliemann & Oeljeklaus 1986).

With :math:`A(\psi) = \sum_k F_k e^{ik\psi}` (:math:`F_0 = A_0`,
:math:`F_{\pm k} = (A_k \mp iB_k)/2`) both h and g are trigonometric polynomials of degree 1 in
2a, since :math:`u^T F u = \tfrac{F_{11}+F_{22}}{2} + \tfrac{F_{11}-F_{22}}{2}\cos 2a +
\tfrac{F_{12}+F_{21}}{2}\sin 2a` and :math:`u_\perp^T F u = \tfrac{F_{21}-F_{12}}{2} +
\tfrac{F_{21}+F_{12}}{2}\cos 2a + \tfrac{F_{22}-F_{11}}{2}\sin 2a`.  In the basis
:math:`e^{2ija}e^{im\psi}`, :math:`|j| \le J`, :math:`|m| \le M`, the operator is a sparse
banded matrix: multiplication by :math:`c_{q,k} e^{2iqa}e^{ik\psi}` moves (j, m) to
(j + q, m + k), the derivative :math:`\partial_a` is :math:`2ij`, and
:math:`\Omega\partial_\psi + \tfrac{\gamma^2}{2}\partial_\psi^2` is diagonal,
:math:`im\Omega - m^2\gamma^2/2`.

The exponent does not depend on the coordinates (every norm grows alike), so the angle is
taken in coordinates :math:`y = V^{-1}x` where :math:`V^{-1}A_0V` is the real normal form
:math:`\begin{pmatrix}\alpha & \beta\\ -\beta & \alpha\end{pmatrix}` whenever :math:`A_0` has
complex eigenvalues :math:`\alpha \pm i\beta` (an oscillator): there the angle turns at the
nearly uniform rate :math:`-\beta`, and the eigenfunction's harmonics in a decay at the rate of
the parametric term, not at that of the oscillator's ellipse (for eq. 8 at omega = 0.5 in
:math:`(\theta, \dot\theta)` the ellipse alone costs a factor 3 per harmonic).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from analytic._validate import ParameterError
from analytic.systems.system import LinearSystem

__all__ = ["AngularOperator", "angular_operator", "normal_coordinates"]

#: The normal-form coordinates are used when their matrix V is this well conditioned; beyond
#: it (a nearly repeated eigenvalue of A0) the plain coordinates are as good and safer.
MAX_COORDINATE_CONDITION = 1e6


def normal_coordinates(A0: np.ndarray) -> np.ndarray:
    r"""V with :math:`V^{-1}A_0V = \begin{pmatrix}\alpha & \beta\\ -\beta & \alpha\end{pmatrix}`
    for complex eigenvalues :math:`\alpha \pm i\beta` of the 2 x 2 matrix A0, else the identity.

    Examples
    --------
    >>> A0 = np.array([[0.0, 1.0], [-0.25, 0.0]])
    >>> V = normal_coordinates(A0)
    >>> np.round(np.linalg.solve(V, A0 @ V), 12).tolist()
    [[0.0, 0.5], [-0.5, 0.0]]
    """
    w, v = np.linalg.eig(A0)
    i = int(np.argmax(w.imag))
    if w[i].imag <= 0:
        return np.eye(2)
    V = np.column_stack([v[:, i].real, v[:, i].imag])
    if np.linalg.cond(V) > MAX_COORDINATE_CONDITION:
        return np.eye(2)
    return np.asarray(V / np.sqrt(abs(np.linalg.det(V))))


def _harmonic_matrices(system: LinearSystem, V: np.ndarray) -> dict[int, np.ndarray]:
    """:math:`F_k` of :math:`V^{-1}A(\\psi)V = \\sum_k F_k e^{ik\\psi}`, k = -K..K."""
    Vi = np.linalg.inv(V)
    out = {0: (Vi @ system.A0 @ V).astype(complex)}
    for h in system.harmonics:
        C, S = Vi @ h.cos @ V, Vi @ h.sin @ V
        out[h.k] = 0.5 * (C - 1j * S)
        out[-h.k] = 0.5 * (C + 1j * S)
    return out


def _in_2a(c0: complex, cc: complex, cs: complex) -> dict[int, complex]:
    """c0 + cc cos 2a + cs sin 2a as coefficients of e^{2iqa}, q = -1, 0, 1."""
    return {0: c0, 1: 0.5 * (cc - 1j * cs), -1: 0.5 * (cc + 1j * cs)}


@dataclass(frozen=True)
class AngularOperator:
    """The Fourier coefficients of h and g, and the phase's law: all the Galerkin matrix needs.

    Attributes
    ----------
    h, g : dict of (q, k) to complex
        Coefficients of :math:`e^{2iqa}e^{ik\\psi}` in h and g [1/s], q in -1..1, |k| <= K.
    Omega : float
        [rad/s].
    gamma : float
        [1/sqrt(s)].
    coordinates : ndarray, shape (2, 2)
        V, the angle's coordinates :math:`y = V^{-1}x` (see :func:`normal_coordinates`).
    """

    h: dict[tuple[int, int], complex]
    g: dict[tuple[int, int], complex]
    Omega: float
    gamma: float
    coordinates: np.ndarray

    def index(self, J: int, M: int, j: np.ndarray, m: np.ndarray) -> np.ndarray:
        """The unknown of (j, m) at truncation (J, M): m-major, j fastest (the band is then
        (2J + 1) K wide, J being the smaller truncation)."""
        return np.asarray((m + M) * (2 * J + 1) + (j + J))

    def matrices(self, J: int, M: int) -> tuple[sp.csc_array, sp.csc_array]:
        """:math:`\\mathcal{L}_0` and the multiplication by h at truncation (J, M), so that
        :math:`\\mathcal{L}_p = \\mathcal{L}_0 + pH`; sparse, size (2J + 1)(2M + 1) squared.

        The column of (j, m) = (0, 0) (the constant) is zero in :math:`\\mathcal{L}_0`: the
        truncation keeps :math:`\\mathcal{L}_0 1 = 0` exactly.
        """
        grid_j, grid_m = np.meshgrid(np.arange(-J, J + 1), np.arange(-M, M + 1))
        jj, mm = grid_j.ravel(), grid_m.ravel()
        col = self.index(J, M, jj, mm)
        rows: list[np.ndarray] = [col]
        cols: list[np.ndarray] = [col]
        l0: list[np.ndarray] = [(1j * self.Omega) * mm - 0.5 * (self.gamma * mm) ** 2]
        hv: list[np.ndarray] = [np.zeros(col.size, dtype=complex)]
        for (q, k), hc in self.h.items():
            j2, m2 = jj + q, mm + k
            keep = (np.abs(j2) <= J) & (np.abs(m2) <= M)
            rows.append(self.index(J, M, j2[keep], m2[keep]))
            cols.append(col[keep])
            l0.append(self.g[(q, k)] * 2j * jj[keep])
            hv.append(np.full(int(keep.sum()), hc, dtype=complex))
        r, c = np.concatenate(rows), np.concatenate(cols)
        N = (2 * J + 1) * (2 * M + 1)
        L0 = sp.csc_array((np.concatenate(l0).astype(complex), (r, c)), shape=(N, N))
        H = sp.csc_array((np.concatenate(hv), (r, c)), shape=(N, N))
        L0.sum_duplicates()
        H.sum_duplicates()
        return L0, H


def angular_operator(system: LinearSystem) -> AngularOperator:
    """The :class:`AngularOperator` of a 2-D system, in its normal-form coordinates.

    Raises
    ------
    ParameterError
        For n != 2 (the angle is a point of the projective line only in the plane; for n > 2
        the even-p hierarchies and the Monte Carlo remain) and for gamma = 0, where
        :math:`\\mathcal{L}_p` is first order: with no diffusion at all its principal
        eigenfunction is in general a measure on the Floquet directions, not a smooth function,
        and no Fourier truncation converges to it (a small artificial viscosity would converge,
        but to a system that is not the one asked about, by an amount nobody has bounded).
    """
    if not isinstance(system, LinearSystem):
        raise ParameterError("system must be a LinearSystem (analytic.systems)")
    if system.n != 2:
        raise ParameterError(
            f"system has n = {system.n}: Lambda(p) for real p is computed analytically for "
            "two-dimensional systems only; for n > 2 the even-p hierarchies "
            "(analytic.moment_exponent) and the Monte Carlo (sdesim spectrum) remain"
        )
    if system.gamma == 0.0:
        raise ParameterError(
            "gamma = 0: the angle-phase operator has no diffusion and its Galerkin problem does "
            "not converge; at gamma = 0 use Floquet (analytic.system_floquet), whose exponent "
            "is the almost-sure one"
        )
    V = normal_coordinates(system.A0)
    h: dict[tuple[int, int], complex] = {}
    g: dict[tuple[int, int], complex] = {}
    for k, F in _harmonic_matrices(system, V).items():
        a11, a12, a21, a22 = F[0, 0], F[0, 1], F[1, 0], F[1, 1]
        hq = _in_2a((a11 + a22) / 2, (a11 - a22) / 2, (a12 + a21) / 2)
        gq = _in_2a((a21 - a12) / 2, (a21 + a12) / 2, (a22 - a11) / 2)
        for q in (-1, 0, 1):
            h[(q, k)], g[(q, k)] = complex(hq[q]), complex(gq[q])
    return AngularOperator(h, g, system.Omega, system.gamma, V)
