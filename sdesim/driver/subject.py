"""What a Monte Carlo run is about: eq. (8)'s points or linear systems, as the driver's
:class:`~sdesim.driver.points.Points`, with the initial state and the names its results carry.

One function, :func:`subject_of`, reads what the caller gave (a :class:`analytic.LinearSystem`,
a sequence of them, or eq. 8's points in any form :func:`~sdesim.driver.points.check_points`
takes) and picks the step by structure (:func:`sdesim.systems.points.ensemble_points`: eq. 8's
rotor step where every system has eq. 8's form and Q, the general split step otherwise).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._validate import ParameterError, check_real
from analytic.systems import LinearSystem
from sdesim.driver.points import Points, eq8_points
from sdesim.driver.results import SimulationResult
from sdesim.systems.points import ensemble_points, run_form
from sdesim.systems.scheme import check_system_scheme

__all__ = ["Subject", "initial_state", "is_systems", "one_subject", "subject_of"]


def initial_state(x0: Any, n: int, *, zero: bool = False) -> tuple[float, ...]:
    """The initial state: ``x0`` checked (n finite numbers, not all 0 unless ``zero``), or
    ``e_1 = (1, 0, ..., 0)`` (``x0`` None)."""
    if x0 is None:
        return (1.0,) + (0.0,) * (n - 1)
    values = [float(check_real(f"x0[{i}]", v)) for i, v in enumerate(np.ravel(x0))]
    if len(values) != n:
        raise ParameterError(f"x0 has {len(values)} values: the system has n = {n} states")
    if not any(values) and not zero:
        raise ParameterError("x0 = 0: the zero solution has no growth rate")
    return tuple(values)


def is_systems(items: Any) -> bool:
    """``items`` is a :class:`analytic.LinearSystem` or a non-empty sequence of them."""
    if isinstance(items, LinearSystem):
        return True
    return (
        isinstance(items, Sequence)
        and len(items) > 0
        and all(isinstance(s, LinearSystem) for s in items)
    )


@dataclass(frozen=True)
class Subject:
    """A run's points, its initial state, and its systems (None: eq. 8's points).

    Attributes
    ----------
    points : Points
    x0 : tuple of float, length n
    systems : tuple of LinearSystem or None
    """

    points: Points
    x0: tuple[float, ...]
    systems: tuple[LinearSystem, ...] | None

    def named(self, out: tuple[SimulationResult, ...]) -> tuple[SimulationResult, ...]:
        """The results, each with its system's name, dimension, parameters and the step's
        ``form`` (``"mathieu"`` or ``"general"``) where the run was of systems."""
        if self.systems is None:
            return out
        solvers = run_form(self.points)
        return tuple(
            dataclasses.replace(r, system={**s.as_dict(), "form": solvers})
            for r, s in zip(out, self.systems, strict=True)
        )


def subject_of(
    items: Any,
    seed: Any,
    x0: Any,
    *,
    scheme: Any = "default",
    form: str = "auto",
    eps3: float | None = None,
) -> Subject:
    """The :class:`Subject` of ``items``: systems (one, or a sequence of one dimension) or eq.
    (8)'s points; ``eps3`` the forcing amplitude of eq. (6), eq. (8)'s alone."""
    if not is_systems(items):
        pts = eq8_points(items, seed, 0.0 if eps3 is None else eps3)
        return Subject(pts, initial_state(x0, 2), None)
    systems = (items,) if isinstance(items, LinearSystem) else tuple(items)
    if eps3 is not None:
        raise ParameterError(
            "forced = True: the forced eq. (6) is eq. (8)'s; a system's run is homogeneous"
        )
    if not isinstance(scheme, str):
        raise ParameterError("scheme must be a name for a system: default, strang-3pt, strang")
    check_system_scheme(scheme)
    pts = ensemble_points(systems, seed, form)
    return Subject(pts, initial_state(x0, systems[0].n), systems)


def one_subject(system: Any, eta: Any, omega: Any, b: Any, Omega: Any, gamma: Any) -> Any:
    """One run's subject (``simulate``, ``moment_spectrum``): a system, or eq. (8)'s five numbers (positional or ``eta=``)."""
    if isinstance(system, LinearSystem):
        if any(v is not None for v in (omega, b, Omega, gamma, eta)):
            raise ParameterError("give a LinearSystem or eq. (8)'s five coefficients, not both")
        return system
    if eta is not None and system is not None:
        raise ParameterError("eta is given twice (first argument and eta=)")
    point = (system if eta is None else eta, omega, b, Omega, gamma)
    if any(v is None for v in point):
        raise ParameterError(
            "system must be a LinearSystem, or eq. (8)'s eta, omega, b, Omega and gamma must "
            "all be given"
        )
    return point
