"""The moment Lyapunov function ``Lambda(p)`` and the almost-sure exponent of any linear system.

The estimators are eq. (8)'s (:mod:`sdesim.driver.spectrum`: one renormalised run keeps
``log sum Q^(p/2)`` per batch for every ``p``; cloning where the weights are carried by a few
paths), with ``Q = x^T S x`` and the system's split step; the analytic values beside them are
the p-th moment hierarchy's for even ``p`` (:func:`analytic.moment_exponent`) and ``p / 2``
times Floquet's mean-square rate at gamma = 0.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

from analytic import moment_exponent
from analytic.systems import LinearSystem, floquet
from analytic.systems.hierarchy import max_truncation_for
from sdesim.driver.config import make_config
from sdesim.driver.mesh import resolve_devices
from sdesim.driver.spectrum import (
    DEFAULT_P,
    SpectrumResult,
    analytic_values,
    check_p,
    spectrum_of,
)
from sdesim.systems.api import check_system, initial_state
from sdesim.systems.points import system_points

__all__ = ["system_spectrum", "system_analytic_spectrum"]


def system_analytic_spectrum(
    system: LinearSystem, p: tuple[float, ...]
) -> tuple[list[float | None], list[str | None]]:
    """A system's analytic ``Lambda(p)`` (:func:`sdesim.driver.spectrum.analytic_values`)."""
    rate = float(floquet(system).growth_rate) if system.gamma == 0.0 else None

    def moment(q: int) -> float | None:
        # start at the paper's n = 15, or lower where the p-th moment system would be too big
        top = max_truncation_for(system.n, q)
        if top < 1:
            return None  # no hierarchy of that size: the Monte Carlo alone
        return moment_exponent(system, q, truncation=min(15, top)).growth_rate

    return analytic_values(p, rate, moment)


def system_spectrum(
    system: LinearSystem,
    p: Any = DEFAULT_P,
    *,
    paths: int = 4096,
    t_end: float = 1000.0,
    dt: float = 0.05,
    scheme: str = "default",
    noise: str = "auto",
    estimator: str = "auto",
    seed: int = 0,
    window: tuple[float, float] | None = None,
    progress: bool = True,
    analytic: bool = True,
    x0: Sequence[float] | None = None,
    devices: Any = None,
) -> SpectrumResult:
    """Monte Carlo ``Lambda(p) = lim (1/t) log E[Q^(p/2)]`` of a linear system and its
    almost-sure exponent, with the analytic values beside them.

    The parameters are :func:`sdesim.moment_spectrum`'s, with the system in place of eq. (8)'s
    point (and ``x0`` its initial state, default ``(1, 0, ..., 0)``).

    Examples
    --------
    >>> from analytic import mathieu
    >>> r = system_spectrum(mathieu(0.005, 0.5, 0.1, 1.0, 0.5), p=(0.0, 2.0),
    ...                     paths=256, t_end=200.0, progress=False)
    >>> r.Lambda_mc[0], round(r.Lambda[1], 6), r.system["dimension"]
    (0.0, -0.000171, 2)
    """
    started = time.perf_counter()
    ps = check_p(p)
    pts = system_points(check_system(system), seed)
    cfg = make_config(
        pts,
        paths=paths,
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        noise=noise,
        estimator=estimator,
        x0=initial_state(x0, system.n),
        window=window,
        devices=resolve_devices(devices),
    )
    sch, law = pts.structure.resolve(scheme, cfg.method.noise, float(system.gamma))
    exact = (lambda: system_analytic_spectrum(system, ps)) if analytic else None
    return spectrum_of(ps, pts, cfg, sch, law, progress, exact, started, system.as_dict())
