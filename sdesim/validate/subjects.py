"""What the cross-check compares at a point: a model of the class with both halves.

A *subject* is one point of eq. (8) (:class:`Eq8Subject`) or one linear system
(:class:`SystemSubject`).  It gives the analytic side's numbers (the rate and how it was found,
the hierarchy at another truncation or another gamma, Floquet at gamma = 0), the scheme's own
exact discrete rate, and its named parameter values; :func:`simulate_subjects` runs the Monte
Carlo of many subjects of one kind as one batch.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from analytic import (
    averaged_growth_rate,
    growth_rate,
    hierarchy_growth_rate,
    transition_curves,
)
from analytic.mathieu_hierarchy import HierarchyResult
from analytic.systems import LinearSystem
from sdesim.discrete import scheme_growth_rate, system_scheme_growth_rate
from sdesim.driver import PARAM_NAMES, SimulationResult, simulate_batch
from sdesim.schemes import get_scheme

__all__ = ["AnalyticRate", "Eq8Subject", "SystemSubject", "subject_of", "simulate_subjects"]


@dataclass(frozen=True)
class AnalyticRate:
    """The analytic side's rate at a point: ``growth_rate`` [1/time], ``method``
    (``'floquet'`` or ``'hierarchy'``), ``converged``, and the hierarchy's own result (its
    truncation, edge-mode check and note) where the hierarchy gave it."""

    growth_rate: float
    method: str
    converged: bool
    hierarchy: HierarchyResult | None


@dataclass(frozen=True)
class Eq8Subject:
    """One point ``(eta, omega, b, Omega, gamma)`` of eq. (8)."""

    point: tuple[float, float, float, float, float]

    @property
    def gamma(self) -> float:
        return self.point[4]

    @property
    def params(self) -> dict[str, float]:
        return dict(zip(PARAM_NAMES, self.point, strict=True))

    def analytic(self) -> AnalyticRate:
        a = growth_rate(*self.point)
        h = a.details[0] if a.method == "hierarchy" else None
        return AnalyticRate(float(a.growth_rate), a.method, bool(a.converged), h)

    def hierarchy(self, truncation: int) -> HierarchyResult:
        """The hierarchy at a fixed ``truncation`` (no raise, no check)."""
        return hierarchy_growth_rate(*self.point, truncation, adaptive=False)

    def rate_at_gamma(self, gamma: float) -> float:
        """The (checked) hierarchy's rate at another phase noise."""
        return hierarchy_growth_rate(*self.point[:4], gamma).growth_rate

    def floquet_rate(self) -> float:
        """The rate at gamma = 0 (Floquet)."""
        return float(growth_rate(*self.point[:4], 0.0).growth_rate)

    def scheme_rate(self, variant: str, dt: float, noise: str) -> float | None:
        """The scheme's own exact discrete rate (:mod:`sdesim.discrete`), where the variant
        has one (Milstein's state does not carry the exact phase)."""
        if variant == "milstein" or (variant == "yoshida4" and self.gamma != 0.0):
            return None
        return float(scheme_growth_rate(variant, *self.point, dt, noise=noise))

    def weak_order(self, variant: str) -> float:
        return float(get_scheme(variant).weak_order)

    def extras(self) -> dict[str, Any]:
        """Eq. (16)'s tongue (gamma = 0 theory) and the averaging rate near Omega/2."""
        eta, omega, b, Omega, gamma = self.point
        tc = transition_curves(eta, b, Omega)
        inside = bool(tc.omega_lower <= omega <= tc.omega_upper) if bool(tc.exists) else None
        near = abs(omega - 0.5 * Omega) <= 0.25 * Omega
        averaged = averaged_growth_rate(eta, omega, b, Omega, gamma) if near else None
        return {"eq16_unstable": inside, "averaged_rate": averaged}


@dataclass(frozen=True)
class SystemSubject:
    """One linear system (:class:`analytic.LinearSystem`)."""

    system: LinearSystem

    @property
    def gamma(self) -> float:
        return self.system.gamma

    @property
    def params(self) -> dict[str, float]:
        return dict(self.system.as_dict()["parameters"])

    def analytic(self) -> AnalyticRate:
        a = growth_rate(self.system)
        h = a.details[0] if a.method == "hierarchy" else None
        return AnalyticRate(float(a.growth_rate), a.method, bool(a.converged), h)

    def hierarchy(self, truncation: int) -> HierarchyResult:
        from analytic import moment_exponent

        return moment_exponent(self.system, 2, truncation, adaptive=False)

    def rate_at_gamma(self, gamma: float) -> float:
        return float(growth_rate(self.system.with_values(gamma=gamma)).growth_rate)

    def floquet_rate(self) -> float:
        return float(growth_rate(self.system.with_values(gamma=0.0)).growth_rate)

    def scheme_rate(self, variant: str, dt: float, noise: str) -> float | None:
        scheme = "default" if variant == "strang-det" else variant  # gamma = 0: no noise
        law = "auto" if noise == "none" else noise
        return float(system_scheme_growth_rate(self.system, dt, scheme=scheme, noise=law))

    def weak_order(self, variant: str) -> float:
        return 2.0  # every variant of the system's split step (sdesim.systems.scheme)

    def extras(self) -> dict[str, Any]:
        return {"eq16_unstable": None, "averaged_rate": None}


def subject_of(point: Any) -> Eq8Subject | SystemSubject:
    """A point as a subject: a :class:`analytic.LinearSystem`, or eq. (8)'s five numbers."""
    if isinstance(point, LinearSystem):
        return SystemSubject(point)
    return Eq8Subject(tuple(float(x) for x in point))  # type: ignore[arg-type]


def simulate_subjects(
    subjects: Sequence[Eq8Subject | SystemSubject], **kw: Any
) -> tuple[SimulationResult, ...]:
    """The Monte Carlo of ``subjects`` (all of one kind) as one batch: eq. (8)'s points by
    :func:`sdesim.simulate_batch`, systems (of one dimension) by
    :func:`sdesim.simulate_batch`; ``kw`` are their keywords."""
    if all(isinstance(s, Eq8Subject) for s in subjects):
        return simulate_batch([s.point for s in subjects], **kw)  # type: ignore[union-attr]

    return simulate_batch([s.system for s in subjects], **kw)  # type: ignore[union-attr]
