"""Monte Carlo growth rates of any linear system with a randomly phased parametric term.

The same driver as eq. (8)'s (:mod:`sdesim.driver`: chunks, devices, processes, the plain and
cloning estimators, sequential runs to a precision or a verdict), with the split step of
:mod:`sdesim.systems.scheme`.  A system is an :class:`analytic.LinearSystem` (one point of a
family read from a system file: ``analytic.read_family(path).system(b=0.2)``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from analytic._validate import ParameterError, check_real
from analytic.systems import LinearSystem
from sdesim.driver.api import run_points
from sdesim.driver.config import make_config
from sdesim.driver.mesh import resolve_devices
from sdesim.driver.points import Points
from sdesim.driver.results import SimulationResult
from sdesim.driver.sequential import make_rules
from sdesim.systems.points import ensemble_points, run_form
from sdesim.systems.scheme import check_system_scheme

__all__ = ["simulate_system", "simulate_systems"]


def initial_state(x0: Any, n: int) -> tuple[float, ...]:
    """A system's initial state: ``x0`` checked (n finite numbers, not all 0), or ``e_1``."""
    if x0 is None:
        return (1.0,) + (0.0,) * (n - 1)
    values = [float(check_real(f"x0[{i}]", v)) for i, v in enumerate(np.ravel(x0))]
    if len(values) != n:
        raise ParameterError(f"x0 has {len(values)} values: the system has n = {n} states")
    if not any(values):
        raise ParameterError("x0 = 0: the zero solution has no growth rate")
    return tuple(values)


def check_system(system: Any) -> LinearSystem:
    """``system`` itself, if it is an :class:`analytic.LinearSystem`."""
    if not isinstance(system, LinearSystem):
        raise ParameterError(
            f"system is a {type(system).__name__}, not an analytic.LinearSystem "
            "(build one with analytic.read_family(path).system() or LinearSystem(...))"
        )
    return system


def simulate_systems(
    systems: Sequence[LinearSystem],
    *,
    paths: int = 4096,
    t_end: float = 1000.0,
    dt: float = 0.05,
    scheme: str = "default",
    noise: str = "auto",
    estimator: str = "auto",
    seed: Any = 0,
    dtype: str = "float64",
    save_every: float = 1.0,
    progress: bool = True,
    window: tuple[float, float] | None = None,
    chunk: int = 8192,
    replicas: int | None = None,
    x0: Any = None,
    devices: Any = None,
    target_halfwidth: Any = None,
    decide: bool = False,
    max_paths: int | None = None,
    max_seconds: float | None = None,
    form: str = "auto",
) -> tuple[SimulationResult, ...]:
    """Growth rate of ``E[Q]``, ``Q = x^T S x``, for many systems of one dimension.

    The keywords are :func:`simulate_system`'s; ``seed`` and ``target_halfwidth`` may give one
    value a system (independent paths, grown on their own), as for
    :func:`sdesim.simulate_batch`.
    """
    check_system_scheme(scheme)
    pts = ensemble_points(systems, seed, form)
    items = [systems] if isinstance(systems, LinearSystem) else list(systems)
    cfg = make_config(
        pts, paths=paths, t_end=t_end, dt=dt, scheme=scheme, noise=noise, estimator=estimator,
        dtype=dtype, save_every=save_every, chunk=chunk, replicas=replicas,
        x0=initial_state(x0, items[0].n), window=window, devices=resolve_devices(devices),
    )  # fmt: skip
    rules = make_rules(
        len(pts), cfg.sampling.paths, target_halfwidth, decide, max_paths, max_seconds
    )
    return _named(items, pts, run_points(pts, cfg, rules, progress=progress))


def _named(
    items: Sequence[LinearSystem], pts: Points, out: tuple[SimulationResult, ...]
) -> tuple[SimulationResult, ...]:
    """The results with their systems' names, dimensions, parameters and step's form."""
    solvers = run_form(pts)
    return tuple(
        dataclasses.replace(r, system={**s.as_dict(), "form": solvers})
        for r, s in zip(out, items, strict=True)
    )


def simulate_system(
    system: LinearSystem,
    *,
    paths: int = 4096,
    t_end: float = 1000.0,
    dt: float = 0.05,
    scheme: str = "default",
    noise: str = "auto",
    estimator: str = "auto",
    seed: int = 0,
    dtype: str = "float64",
    save_every: float = 1.0,
    progress: bool = True,
    window: tuple[float, float] | None = None,
    chunk: int = 8192,
    replicas: int | None = None,
    x0: Sequence[float] | None = None,
    devices: Any = None,
    target_halfwidth: float | None = None,
    decide: bool = False,
    max_paths: int | None = None,
    max_seconds: float | None = None,
    form: str = "auto",
) -> SimulationResult:
    """Monte Carlo growth rate of ``E[Q]`` for one linear system.

    ``x' = [A0 + sum_k (A_k cos k psi + B_k sin k psi)] x``, ``psi = Omega t + phi + gamma W``,
    ``Lambda = lim (1/t) log E[Q(t)]`` with ``Q = x^T S x``: mean-square stable iff
    ``Lambda < 0`` (whatever S: every norm grows alike).

    Parameters
    ----------
    system : the system (:class:`analytic.LinearSystem`).
    scheme : ``'default'`` (the split step with three-point noise, :mod:`sdesim.systems.scheme`;
        at gamma = 0 without noise, the step's bias then estimated by step halving and added to
        the interval), ``'strang-3pt'`` or ``'strang'`` (Gaussian increments).
    noise : ``'auto'``, ``'three-point'`` or ``'gaussian'``.
    x0 : the initial state, n numbers (default ``(1, 0, ..., 0)``).
    form : ``'auto'``: eq. (8)'s rotor step (:func:`sdesim.simulate`'s, bit for bit) where the
        system has eq. (8)'s form and Q (:func:`sdesim.systems.points.ensemble_points`), the
        general split step otherwise; ``'general'`` forces the general step (cross-checks).
    paths, t_end, dt, estimator, seed, dtype, save_every, progress, window, chunk, replicas,
    devices, target_halfwidth, decide, max_paths, max_seconds : as for :func:`sdesim.simulate`
        (``dt`` must resolve the fastest motion: ``max(rho(A0), k_max Omega) dt <= 0.5``).

    Returns
    -------
    SimulationResult, with ``params`` the system's parameter values and ``system`` its name,
    dimension, parameters and the step's ``form`` (``"mathieu"`` or ``"general"``).

    Examples
    --------
    >>> from analytic import mathieu
    >>> r = simulate_system(mathieu(0.005, 0.5, 0.1, 1.0, 0.5), paths=256, t_end=100.0,
    ...                     progress=False)
    >>> r.variant, r.system["dimension"], r.ci95[0] < r.growth_rate < r.ci95[1]
    ('strang-3pt', 2, True)
    """
    items = [check_system(system)]
    check_system_scheme(scheme)
    pts = ensemble_points(items, seed, form)
    cfg = make_config(
        pts, paths=paths, t_end=t_end, dt=dt, scheme=scheme, noise=noise, estimator=estimator,
        dtype=dtype, save_every=save_every, chunk=chunk, replicas=replicas,
        x0=initial_state(x0, system.n), window=window, devices=resolve_devices(devices),
    )  # fmt: skip
    rules = make_rules(1, cfg.sampling.paths, target_halfwidth, decide, max_paths, max_seconds)
    (res,) = _named(items, pts, run_points(pts, cfg, rules, progress=progress))
    return res
