"""The results of the angle-phase eigenproblem (:mod:`analytic.systems.spectrum2d`): the moment
Lyapunov exponent at one real p, the almost-sure exponent and the stability index, each with
the truncation it settled at and the check that says so; ``as_dict()`` and ``format()``."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["AngularTruncation", "LyapunovResult", "MomentLyapunovResult", "StabilityIndexResult"]


@dataclass(frozen=True)
class AngularTruncation:
    """Where a Galerkin value settled: the truncation (J, M) in the Fourier orders of 2a and psi
    and the two checks, one order larger in each direction.

    Attributes
    ----------
    truncation : tuple of int
        (J, M): the basis :math:`e^{2ija}e^{im\\psi}`, |j| <= J, |m| <= M, of
        (2J + 1)(2M + 1) unknowns.
    check_a, check_psi : tuple of int
        The larger truncations compared with: J raised, and M raised.
    difference_a, difference_psi : float
        |value(truncation) - value(check)| for each, in the value's unit.
    tolerance : float
        What both differences had to stay within.
    converged : bool
        Both did, and the principal eigenfunction was positive at every truncation solved.
    """

    truncation: tuple[int, int]
    check_a: tuple[int, int]
    check_psi: tuple[int, int]
    difference_a: float
    difference_psi: float
    tolerance: float
    converged: bool

    @property
    def unknowns(self) -> int:
        """(2J + 1)(2M + 1), the size of the matrix at ``truncation``."""
        J, M = self.truncation
        return (2 * J + 1) * (2 * M + 1)

    def as_dict(self) -> dict[str, Any]:
        """Every field, JSON-ready (truncations as [J, M])."""
        return {
            "truncation": list(self.truncation),
            "check_truncation_a": list(self.check_a),
            "check_truncation_psi": list(self.check_psi),
            "difference_a": float(self.difference_a),
            "difference_psi": float(self.difference_psi),
            "tolerance": float(self.tolerance),
            "converged": bool(self.converged),
        }

    def format(self) -> str:
        """The truncation and its two checks in words."""
        (J, M), (Ja, _), (_, Mp) = self.truncation, self.check_a, self.check_psi
        verdict = "converged" if self.converged else "NOT converged: treat with caution"
        return (
            f"truncation J = {J}, M = {M} ({self.unknowns} unknowns); against J = {Ja}: "
            f"{self.difference_a:.2g}, against M = {Mp}: {self.difference_psi:.2g}; {verdict}"
        )


@dataclass(frozen=True)
class MomentLyapunovResult:
    """:math:`\\Lambda(p) = \\lim_t t^{-1}\\log E|x(t)|^p` at one real p, and how it was found.

    Attributes
    ----------
    p : float
        The moment degree.
    moment_exponent : float
        :math:`\\Lambda(p)` [1/s] (every norm of x gives the same; for eq. 8,
        :math:`E[Q^{p/2}]`).
    convergence : AngularTruncation
    note : str
        How the principal eigenvalue was picked, in words.
    """

    p: float
    moment_exponent: float
    convergence: AngularTruncation
    note: str

    @property
    def converged(self) -> bool:
        return self.convergence.converged

    def as_dict(self) -> dict[str, Any]:
        """``p``, ``moment_exponent``, the convergence's fields and the note."""
        return {
            "p": float(self.p),
            "moment_exponent": float(self.moment_exponent),
            **self.convergence.as_dict(),
            "note": self.note,
        }

    def format(self) -> str:
        return (
            f"Lambda({self.p:g}) = {self.moment_exponent:+.6g} 1/s\n  "
            f"{self.convergence.format()}\n  {self.note}"
        )


@dataclass(frozen=True)
class LyapunovResult:
    """The almost-sure (top Lyapunov) exponent :math:`\\lambda = \\Lambda'(0)`.

    Attributes
    ----------
    lyapunov : float
        :math:`\\lim_t t^{-1}\\log|x(t)|` [1/s], almost surely.
    stable : bool
        ``lyapunov < 0``: almost-sure asymptotic stability.
    convergence : AngularTruncation
    note : str
    """

    lyapunov: float
    stable: bool
    convergence: AngularTruncation
    note: str

    @property
    def converged(self) -> bool:
        return self.convergence.converged

    def as_dict(self) -> dict[str, Any]:
        """``lyapunov``, ``stable``, the convergence's fields and the note."""
        return {
            "lyapunov": float(self.lyapunov),
            "stable": bool(self.stable),
            **self.convergence.as_dict(),
            "note": self.note,
        }

    def format(self) -> str:
        verdict = "almost-surely stable" if self.stable else "almost-surely UNSTABLE"
        return (
            f"lyapunov = {self.lyapunov:+.6g} 1/s ({verdict})\n  "
            f"{self.convergence.format()}\n  {self.note}"
        )


@dataclass(frozen=True)
class StabilityIndexResult:
    """The stability index :math:`\\delta \\ne 0` with :math:`\\Lambda(\\delta) = 0`
    (Arnold, Kliemann & Oeljeklaus 1986): moments of order below it (same sign as it) decay
    when the system is almost-surely stable, grow when it is not.

    Attributes
    ----------
    stability_index : float or None
        :math:`\\delta` [1]; None where :math:`\\Lambda` keeps its sign up to ``|p| = p_limit``.
    bracket : tuple of float or None
        The p's between which :math:`\\Lambda` changed sign.
    p_limit : float
        How far in p the search went.
    lyapunov : float
        :math:`\\Lambda'(0)`: its sign gives the side of 0 searched.
    difference : float
        How far :math:`\\delta` moves between the truncation and its checks (the change in
        :math:`\\Lambda(\\delta)` over the bracket's secant slope) [1].
    convergence : AngularTruncation
        The truncation of :math:`\\Lambda` at :math:`\\delta` (its differences in 1/s).
    note : str
    """

    stability_index: float | None
    bracket: tuple[float, float] | None
    p_limit: float
    lyapunov: float
    difference: float
    convergence: AngularTruncation
    note: str

    @property
    def converged(self) -> bool:
        return self.convergence.converged

    def as_dict(self) -> dict[str, Any]:
        """``stability_index``, ``bracket``, ``lyapunov``, the difference, the convergence's
        fields and the note."""
        return {
            "stability_index": None
            if self.stability_index is None
            else float(self.stability_index),
            "bracket": None if self.bracket is None else [float(b) for b in self.bracket],
            "p_limit": float(self.p_limit),
            "lyapunov": float(self.lyapunov),
            "difference": float(self.difference),
            **self.convergence.as_dict(),
            "note": self.note,
        }

    def format(self) -> str:
        if self.stability_index is None:
            head = f"stability index: none for |p| <= {self.p_limit:g}"
        else:
            head = (
                f"stability index delta = {self.stability_index:+.6g} (moves {self.difference:.2g})"
            )
        return f"{head}\n  {self.convergence.format()}\n  {self.note}"
