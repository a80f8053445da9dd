"""A run's linear systems as the driver's :class:`~sdesim.driver.points.Points`.

The systems of one run share their dimension; their harmonics are aligned by order ``k`` (a
harmonic one system lacks is a zero matrix there), so the stack has one ``(P, K, n, n)`` array
per part, and :class:`~sdesim.systems.scheme.SystemShape` records where the kicks can be
non-zero.  Each point's seed, name and parameter values travel with it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from analytic._validate import ParameterError
from analytic.systems import LinearSystem
from analytic.systems.mathieu import MATHIEU_S, MathieuForm, solver_form
from sdesim.driver.points import Points, check_seeds, eq8_points
from sdesim.systems.scheme import SystemParams, SystemShape

__all__ = ["ensemble_points", "fastest_frequency", "run_form", "step_form", "system_points"]


def _as_systems(systems: Any) -> list[LinearSystem]:
    items = [systems] if isinstance(systems, LinearSystem) else list(systems)
    if not items:
        raise ParameterError("systems is empty: give at least one LinearSystem")
    for k, s in enumerate(items):
        if not isinstance(s, LinearSystem):
            raise ParameterError(
                f"systems[{k}] is a {type(s).__name__}, not an analytic.LinearSystem "
                "(build one with analytic.read_family(path).system() or LinearSystem(...))"
            )
    n = items[0].n
    for k, s in enumerate(items):
        if s.n != n:
            raise ParameterError(
                f"systems[{k}] has n = {s.n} states, systems[0] has {n}: one run takes "
                "systems of one dimension"
            )
    return items


def fastest_frequency(system: LinearSystem) -> float:
    """The fastest angular frequency a step must resolve [rad/time]: the spectral radius of
    the mean matrix ``A0`` (eq. 8: ``omega``) or the phase's top harmonic ``k_max Omega``."""
    rho = float(np.max(np.abs(np.linalg.eigvals(system.A0))))
    return max(rho, max(system.ks, default=1) * system.Omega)


def system_points(systems: LinearSystem | Sequence[LinearSystem], seed: Any = 0) -> Points:
    """The systems (one, or a sequence of one dimension) with their seeds, as :class:`Points`."""
    items = _as_systems(systems)
    n = items[0].n
    ks = tuple(sorted({k for s in items for k in s.ks}))
    P, K = len(items), len(ks)
    cos, sin = np.zeros((P, K, n, n)), np.zeros((P, K, n, n))
    for p, s in enumerate(items):
        for h in s.harmonics:
            cos[p, ks.index(h.k)] = h.cos
            sin[p, ks.index(h.k)] = h.sin
    a0 = np.stack([s.A0 for s in items])
    params = SystemParams(
        A0=a0,
        cos=cos,
        sin=sin,
        S=np.stack([s.S for s in items]),
        Omega=np.array([s.Omega for s in items]),
        gamma=np.array([s.gamma for s in items]),
        flow=np.zeros_like(a0),
    )
    shape = SystemShape.of(n, ks, cos, sin)
    labels = tuple(dict(s.as_dict()["parameters"]) for s in items)
    fastest = np.array([fastest_frequency(s) for s in items])
    return Points(params, check_seeds(seed, P), labels, fastest, shape)


def step_form(system: LinearSystem, form: str = "auto") -> MathieuForm | None:
    """Eq. (8)'s coefficients where its step may run the system: the form of eq. (8)
    (:func:`analytic.systems.mathieu.solver_form`) and its Q, since the Monte Carlo's
    renormalisation and its estimate of ``log E[Q]`` use S."""
    eq8 = solver_form(system, form)
    return eq8 if eq8 is not None and np.array_equal(system.S, MATHIEU_S) else None


def ensemble_points(
    systems: LinearSystem | Sequence[LinearSystem], seed: Any = 0, form: str = "auto"
) -> Points:
    """The one choice of Monte Carlo step for a run's systems: eq. (8)'s points (its rotor
    step and its exact discrete rate) where every system has eq. (8)'s form and Q, the general
    split step's (:func:`system_points`) otherwise.  Each point's ``labels`` are its system's
    parameter values either way."""
    items = _as_systems(systems)
    forms = [step_form(s, form) for s in items]
    if not all(f is not None for f in forms):
        return system_points(items, seed)
    pts = eq8_points([f.coefficients for f in forms if f is not None], seed)
    labels = tuple(dict(s.as_dict()["parameters"]) for s in items)
    return dataclasses.replace(pts, labels=labels)


def run_form(points: Points) -> str:
    """``"mathieu"`` for eq. (8)'s step, ``"general"`` for the general split step."""
    return "mathieu" if points.structure is None else "general"
