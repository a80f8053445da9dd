r"""The moment hierarchy of eq. (21) (Bobryk and Chrzyszczuk): mean-square stability for any gamma.

With :math:`X = (\dot\theta^2, \theta\dot\theta, \theta^2)` eq. (8) reads
:math:`\dot X = A X + b\cos\psi\, B X` (eqs. 19-20).  The Fourier moments
:math:`m_k(t) = E[e^{ik\psi} X(t)]` obey, by Ito's formula for :math:`e^{ik\psi}`,

.. math::
    \dot m_k = \left(A - \tfrac{k^2\gamma^2}{2} + ik\Omega\right) m_k
               + \tfrac{b}{2} B\,(m_{k+1} + m_{k-1}),\qquad m_{-k} = \overline{m_k},

which is eq. (21) in the paper's scaling :math:`u_k = m_k / 2^k` (a similarity transform: the
same eigenvalues).  Truncating at :math:`|k| = n` leaves a linear system of size
:math:`3(2n+1)`; its spectral abscissa approximates the growth rate :math:`\Lambda` of
:math:`E[Q]`.  The hierarchy is the Fourier (Galerkin) expansion in psi of the conditional second
moments, so at gamma = 0 it is Hill's method and can hold spurious eigenvalues whose eigenvectors
live at the truncation edge; :func:`hierarchy_growth_rate` checks for those and for convergence
in n.

The matrix is assembled here in a real form: :math:`m_0 = p_0` is real and :math:`m_k = p_k + i q_k`
for k = 1..n, ordered :math:`(p_0, p_1, q_1, \ldots, p_n, q_n)`.  It is the restriction of the
complex system to its invariant real subspace, so the spectrum is the same, and real LAPACK
routines are about three times faster.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._blas import single_blas_thread
from analytic._validate import check_coefficients, check_int

DEFAULT_TRUNCATION = 15
# An eigenvector with more than this share of its norm in the |k| = n block is taken to live at
# the truncation edge (a true mode's Fourier coefficients decay with k).
EDGE_WEIGHT_LIMIT = 1e-3
# Converged: the top eigenvalue moves by less than this between n and the check truncation.
CONVERGENCE_ATOL = 1e-6
CONVERGENCE_RTOL = 1e-4
MAX_TRUNCATION = 160


def moment_matrices(eta, omega) -> tuple[np.ndarray, np.ndarray]:
    r"""The matrices A and B of eq. (20) for :math:`X = (\dot\theta^2, \theta\dot\theta, \theta^2)`.

    .. math::
        A = \begin{pmatrix} -2\eta & -2\omega^2 & 0\\ 1 & -\eta & -\omega^2\\ 0 & 2 & 0\end{pmatrix},
        \quad
        B = \begin{pmatrix} 0 & -2\omega^2 & 0\\ 0 & 0 & -\omega^2\\ 0 & 0 & 0\end{pmatrix}.

    Vectorised: inputs broadcast to a shape ``S``; returns two arrays of shape ``S + (3, 3)``.
    """
    eta, omega = np.broadcast_arrays(np.asarray(eta, dtype=float), np.asarray(omega, dtype=float))
    w2 = omega**2
    A = np.zeros(eta.shape + (3, 3))
    A[..., 0, 0], A[..., 0, 1] = -2.0 * eta, -2.0 * w2
    A[..., 1, 0], A[..., 1, 1], A[..., 1, 2] = 1.0, -eta, -w2
    A[..., 2, 1] = 2.0
    B = np.zeros(eta.shape + (3, 3))
    B[..., 0, 1], B[..., 1, 2] = -2.0 * w2, -w2
    return A, B


def _flat(eta, omega, b, Omega, gamma):
    """Broadcast the coefficients, flatten them, and build the stacks of A and B."""
    arrs = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (eta, omega, b, Omega, gamma)))
    flat = [a.reshape(-1) for a in arrs]
    A, B = moment_matrices(flat[0], flat[1])
    return arrs[0].shape, flat, A, B


def hierarchy_matrix(
    eta, omega, b, Omega, gamma, truncation: int = DEFAULT_TRUNCATION, *, form: str = "real"
) -> np.ndarray:
    r"""Coefficient matrix of the hierarchy (21) truncated at :math:`|k| = n`.

    Parameters
    ----------
    eta, omega, b, Omega, gamma : float or array_like
        Coefficients of eq. (8); arrays broadcast to a shape ``S`` and give a stack of matrices.
    truncation : int
        The truncation index n >= 1 (the paper uses 15).
    form : {"real", "complex"}
        ``"real"``: the real form described in the module docstring (fast).  ``"complex"``: the
        paper's own variables :math:`(v_n, \ldots, v_1, E[X], u_1, \ldots, u_n)` with
        :math:`u_k = m_k/2^k`, exactly as printed in eq. (21).

    Returns
    -------
    ndarray, shape ``S + (3(2n+1), 3(2n+1))``
    """
    n = check_int("truncation", truncation, lo=1, hi=MAX_TRUNCATION)
    shape, (eta_, omega_, b_, Om_, g_), A, B = _flat(eta, omega, b, Omega, gamma)
    P = eta_.size
    eye = np.eye(3)
    if form == "real":
        N = 3 * (2 * n + 1)
        M = np.zeros((P, N, N))

        def p(k):  # slice of p_k
            s = 0 if k == 0 else 3 + 6 * (k - 1)
            return slice(s, s + 3)

        def q(k):
            s = 6 + 6 * (k - 1)
            return slice(s, s + 3)

        hb = 0.5 * b_[:, None, None] * B
        M[:, p(0), p(0)] = A
        if n >= 1:
            M[:, p(0), p(1)] = 2.0 * hb  # m_1 + m_{-1} = 2 p_1
        for k in range(1, n + 1):
            diag = A - (0.5 * k**2 * g_**2)[:, None, None] * eye
            rot = (k * Om_)[:, None, None] * eye
            M[:, p(k), p(k)] = diag
            M[:, q(k), q(k)] = diag
            M[:, p(k), q(k)] = -rot
            M[:, q(k), p(k)] = rot
            M[:, p(k), p(k - 1)] = hb
            if k > 1:
                M[:, q(k), q(k - 1)] = hb  # q_0 = 0
            if k < n:
                M[:, p(k), p(k + 1)] = hb
                M[:, q(k), q(k + 1)] = hb
        return M.reshape(shape + (N, N))
    if form == "complex":
        N = 3 * (2 * n + 1)
        M = np.zeros((P, N, N), dtype=complex)

        def blk(k):  # k in -n..n; negative k are the paper's v_|k|
            s = 3 * (k + n)
            return slice(s, s + 3)

        for k in range(-n, n + 1):
            decay = (-0.5 * k**2 * g_**2 + 1j * k * Om_)[:, None, None]
            M[:, blk(k), blk(k)] = A + decay * eye
            bb = b_[:, None, None] * B
            if k == 0:
                if n >= 1:
                    M[:, blk(0), blk(1)] = bb
                    M[:, blk(0), blk(-1)] = bb
                continue
            out = 1 if k > 0 else -1  # away from 0: coefficient b; towards 0: b/4
            if abs(k) < n:
                M[:, blk(k), blk(k + out)] = bb
            M[:, blk(k), blk(k - out)] = 0.25 * bb
        return M.reshape(shape + (N, N))
    raise ValueError(f"form = {form!r} is not allowed: must be 'real' or 'complex'")


@single_blas_thread
def spectral_abscissa(
    eta, omega, b, Omega, gamma, truncation: int = DEFAULT_TRUNCATION
) -> np.ndarray:
    """Largest real part of the truncated hierarchy's eigenvalues, vectorised, unchecked.

    The raw quantity behind :func:`hierarchy_growth_rate`; use that function unless you check
    convergence yourself (charts do so on the curves they find).  Shape of the broadcast inputs.
    """
    M = hierarchy_matrix(eta, omega, b, Omega, gamma, truncation)
    return np.max(np.linalg.eigvals(M).real, axis=-1)


@single_blas_thread
def determinant_sign(
    eta, omega, b, Omega, gamma, truncation: int = DEFAULT_TRUNCATION
) -> np.ndarray:
    """Sign of det of the truncated hierarchy matrix (vectorised): a cheap stability probe.

    See :func:`block_slogdet` for why the sign flips exactly where stability is lost.
    """
    return block_slogdet(eta, omega, b, Omega, gamma, truncation)[0]


def block_slogdet(
    eta, omega, b, Omega, gamma, truncation: int = DEFAULT_TRUNCATION
) -> tuple[np.ndarray, np.ndarray]:
    """(sign, log|det|) of the truncated hierarchy matrix, vectorised over the inputs.

    The second-moment flow preserves the cone of positive semidefinite moment functions, so by
    Krein-Rutman the growth rate is attained by a real eigenvalue.  Instability therefore begins
    where a real eigenvalue crosses zero, which flips the sign of the determinant.  The matrix is
    block tridiagonal in k, so the determinant is the product of the block Schur complements
    :math:`S_n = D_n`, :math:`S_k = D_k - U_k S_{k+1}^{-1} L_{k+1}` (6x6 blocks, 3x3 at k = 0):
    O(n) small solves per point instead of a dense factorisation.  Shape of the broadcast inputs.
    """
    n = check_int("truncation", truncation, lo=1, hi=MAX_TRUNCATION)
    shape, (eta_, omega_, b_, Om_, g_), A, B = _flat(eta, omega, b, Omega, gamma)
    P = eta_.size
    hb = 0.5 * b_[:, None, None] * B  # (b/2) B
    eye = np.eye(3)
    H = np.zeros((P, 6, 6))  # diag(hb, hb): coupling between neighbouring orders k >= 1
    H[:, :3, :3] = hb
    H[:, 3:, 3:] = hb
    sign = np.ones(P)
    logdet = np.zeros(P)
    S = None
    for k in range(n, 0, -1):
        D = np.zeros((P, 6, 6))
        diag = A - (0.5 * k**2 * g_**2)[:, None, None] * eye
        rot = (k * Om_)[:, None, None] * eye
        D[:, :3, :3] = diag
        D[:, 3:, 3:] = diag
        D[:, :3, 3:] = -rot
        D[:, 3:, :3] = rot
        if S is not None:
            D = D - H @ np.linalg.solve(S, H)
        S = D
        sk, lk = np.linalg.slogdet(S)
        sign *= sk
        logdet += lk
    if S is None:
        S0 = A
    else:
        # k = 0 couples to p_1 only: U_0 = [2 hb, 0] (3x6), L_1 = [hb; 0] (6x3).
        L1 = np.concatenate([hb, np.zeros((P, 3, 3))], axis=1)
        U0 = np.concatenate([2.0 * hb, np.zeros((P, 3, 3))], axis=2)
        S0 = A - U0 @ np.linalg.solve(S, L1)
    s0, l0 = np.linalg.slogdet(S0)
    return (sign * s0).reshape(shape), (logdet + l0).reshape(shape)


def _block_weights(vec: np.ndarray, n: int) -> np.ndarray:
    """Share of an eigenvector's norm in each Fourier order k = 0..n (real form)."""
    w = np.abs(vec) ** 2
    out = np.empty(n + 1)
    out[0] = w[:3].sum()
    for k in range(1, n + 1):
        s = 3 + 6 * (k - 1)
        out[k] = w[s : s + 6].sum()
    return out / out.sum()


@dataclass(frozen=True)
class HierarchyResult:
    """Growth rate from the truncated hierarchy and what was checked.

    Attributes
    ----------
    growth_rate : float
        The accepted growth rate Lambda [1/s].
    stable : bool
        ``growth_rate < 0``.
    truncation : int
        The truncation n whose eigenvalue is reported.
    check_truncation : int
        The larger truncation it was compared with.
    difference : float
        |Lambda(n) - Lambda(check_truncation)|.
    converged : bool
        The two agree to tolerance and the accepted eigenvector is not at the truncation edge.
    edge_weight : float
        Share of the accepted eigenvector's norm in the |k| = n block.
    spurious : bool
        The truncated matrix's top eigenvalue had an eigenvector at the truncation edge and was
        set aside (Hill's-method artefact, typical at gamma = 0).
    raw_growth_rate : float
        The matrix's spectral abscissa before any such mode was set aside.
    note : str
        What was done, in words.
    """

    growth_rate: float
    stable: bool
    truncation: int
    check_truncation: int
    difference: float
    converged: bool
    edge_weight: float
    spurious: bool
    raw_growth_rate: float
    note: str

    def as_dict(self) -> dict[str, Any]:
        """Every field, JSON-ready."""
        return {
            "growth_rate": float(self.growth_rate),
            "stable": bool(self.stable),
            "truncation": int(self.truncation),
            "check_truncation": int(self.check_truncation),
            "difference": float(self.difference),
            "converged": bool(self.converged),
            "edge_weight": float(self.edge_weight),
            "spurious": bool(self.spurious),
            "raw_growth_rate": float(self.raw_growth_rate),
            "note": self.note,
        }

    def format(self) -> str:
        """The rate, the truncations compared, and the note."""
        verdict = "stable" if self.stable else "UNSTABLE"
        return (
            f"hierarchy growth rate {self.growth_rate:+.6g} 1/s ({verdict}) at truncation "
            f"{self.truncation} (against {self.check_truncation}: difference "
            f"{self.difference:.2g}; converged {self.converged})\n  {self.note}"
        )


def accept_top(
    vals: np.ndarray, vecs: np.ndarray, edge_of: Any
) -> tuple[float, float, float, float]:
    """(accepted rate, its edge weight, raw abscissa, raw top's edge weight) of a truncated
    moment system with eigenpairs ``vals``, ``vecs``; ``edge_of(vec)`` is the share of an
    eigenvector's norm at the truncation edge.

    Accepted: the largest *real* eigenvalue whose eigenvector is not at the truncation edge.
    Real, because the exact moment flow preserves a cone (Krein-Rutman), so its growth rate is
    a real eigenvalue; at gamma = 0 this also picks, among Hill's copies lambda + i k Omega,
    the centred one, whose eigenvector is the least disturbed by truncation.
    """
    order = np.argsort(-vals.real)
    raw, raw_edge = float(vals.real[order[0]]), float(edge_of(vecs[:, order[0]]))
    for i in order:
        if abs(vals.imag[i]) > 1e-10 * (1.0 + abs(vals[i])):
            continue
        edge = float(edge_of(vecs[:, i]))
        if edge <= EDGE_WEIGHT_LIMIT:
            return float(vals.real[i]), edge, raw, raw_edge
    return raw, raw_edge, raw, raw_edge


def _top_mode(eta, omega, b, Omega, gamma, n) -> tuple[float, float, float, float]:
    """:func:`accept_top` of the eq. (21) hierarchy at truncation n."""
    vals, vecs = np.linalg.eig(hierarchy_matrix(eta, omega, b, Omega, gamma, n))
    return accept_top(vals, vecs, lambda v: _block_weights(v, n)[n])


def converge(
    top_mode: Callable[[int], tuple[float, float, float, float]],
    n: int,
    *,
    adaptive: bool,
    max_truncation: int,
) -> HierarchyResult:
    """The convergence check of a truncated moment hierarchy: ``top_mode(n)`` (see
    :func:`accept_top`) against a larger truncation ``max(2n, n + 10)``; with ``adaptive``, n
    is doubled until the two agree to ``CONVERGENCE_ATOL + CONVERGENCE_RTOL |Lambda|`` (up to
    ``max_truncation``)."""
    while True:
        m = min(max(2 * n, n + 10), MAX_TRUNCATION)
        rate, edge, raw, raw_edge = top_mode(n)
        rate_m, _, _, _ = top_mode(m)
        diff = abs(rate - rate_m)
        ok = diff <= CONVERGENCE_ATOL + CONVERGENCE_RTOL * abs(rate) and edge <= EDGE_WEIGHT_LIMIT
        if ok or not adaptive or 2 * n > max_truncation:
            break
        n = min(2 * n, max_truncation)
    spurious = raw > rate + CONVERGENCE_ATOL
    notes = []
    if spurious:
        notes.append(
            f"set aside a truncation mode at {raw:+.6g} (eigenvector {raw_edge:.1%} at |k| = n)"
        )
    notes.append(f"n = {n} vs n = {m}: difference {diff:.2g}")
    notes.append("converged" if ok else "NOT converged: treat the verdict with caution")
    return HierarchyResult(
        growth_rate=rate,
        stable=rate < 0.0,
        truncation=n,
        check_truncation=m,
        difference=diff,
        converged=bool(ok),
        edge_weight=edge,
        spurious=bool(spurious),
        raw_growth_rate=raw,
        note="; ".join(notes),
    )


@single_blas_thread
def hierarchy_growth_rate(
    eta: float,
    omega: float,
    b: float,
    Omega: float,
    gamma: float,
    truncation: int = DEFAULT_TRUNCATION,
    *,
    adaptive: bool = True,
    max_truncation: int = 120,
) -> HierarchyResult:
    r"""Mean-square growth rate from the hierarchy (21), with its convergence checked.

    The rate is the largest real part of the truncated matrix's eigenvalues (Routh-Hurwitz: the
    hierarchy, hence eq. 8, is mean-square stable iff it is negative).  Two checks guard it:

    * real, interior modes: the exact rate is a real eigenvalue (Krein-Rutman, see
      :func:`determinant_sign`); complex eigenvalues above it, and any eigenvector with more than
      ``EDGE_WEIGHT_LIMIT`` of its norm at |k| = n, are artefacts of the truncation and are set
      aside (``spurious``: Hill's method's edge modes, typical at gamma = 0);
    * convergence: the accepted eigenvalue is recomputed at a larger truncation
      (``max(2n, n + 10)``); if the two differ by more than
      ``CONVERGENCE_ATOL + CONVERGENCE_RTOL |Lambda|`` and ``adaptive``, n is doubled and the
      check repeated up to ``max_truncation``.

    Parameters
    ----------
    eta, omega, b, Omega, gamma : float
        Coefficients of eq. (8): eta >= 0 [1/s], omega > 0 [rad/s], b >= 0, Omega > 0 [rad/s],
        gamma >= 0 [1/sqrt(s)].
    truncation : int
        Starting truncation n (the paper's 15).
    adaptive : bool
        Raise n until converged (up to ``max_truncation``).

    Returns
    -------
    HierarchyResult

    Examples
    --------
    >>> r = hierarchy_growth_rate(0.005, 0.5, 0.1, 1.0, 0.1)     # docs/hierarchy.md: +0.017616
    >>> round(r.growth_rate, 6), r.converged, r.truncation
    (0.017616, True, 15)
    """
    eta, omega, b, Omega, gamma = map(float, check_coefficients(eta, omega, b, Omega, gamma))
    n = check_int("truncation", truncation, lo=1, hi=MAX_TRUNCATION)
    max_truncation = check_int("max_truncation", max_truncation, lo=n, hi=MAX_TRUNCATION)

    return converge(
        lambda k: _top_mode(eta, omega, b, Omega, gamma, k),
        n,
        adaptive=adaptive,
        max_truncation=max_truncation,
    )
