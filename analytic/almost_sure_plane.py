r"""The almost-sure boundary :math:`\lambda = 0` on eq. (8)'s (omega, b) plane and on a 2-D
family's (x, y) plane, and its least critical value (``sdesim chart`` / ``bmin`` with
``--criterion almost-sure``).

Each starts from the mean-square curve (:func:`analytic.critical_b`,
:func:`analytic.critical_curve`), the bracket's lower end by :math:`\lambda \le \Lambda(2)/2`
(:mod:`analytic.almost_sure_chart`), so the almost-sure critical depth is never below the
mean-square one.  The least critical value is the least of the sampled curve, refined between
the best sample's neighbours by a bounded minimisation of the root at one x
(:func:`analytic._roots.refine_minimum`, as :func:`analytic.b_min` does).  At gamma = 0 both
boundaries are Floquet's, the same curve.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._blas import single_blas_thread
from analytic._roots import refine_minimum
from analytic._validate import ParameterError
from analytic.almost_sure_chart import AlmostSureCurve, almost_sure_curve
from analytic.systems.family import SystemFamily
from analytic.systems.mathieu import mathieu
from analytic.systems.system import LinearSystem

__all__ = [
    "AlmostSureLeast",
    "eq8_almost_sure",
    "eq8_almost_sure_least",
    "system_almost_sure",
    "system_almost_sure_least",
]

#: Brent's tolerance in y of the refined minimum (b_min's, eq. 8: 1e-9).
LEAST_XTOL = 1e-9


@dataclass(frozen=True)
class AlmostSureLeast:
    """The least almost-sure critical y over the window, where it sits, and the curve.

    Attributes
    ----------
    y_min : float or None
        The least y with :math:`\\lambda > 0` (eq. 8: b_min) [the y's unit]; None where the
        window holds no almost-sure instability.
    x_at : float or None
    at_edge : bool
        The minimum is the window's first or last sample (not refined).
    curve : AlmostSureCurve
    """

    y_min: float | None
    x_at: float | None
    at_edge: bool
    curve: AlmostSureCurve

    def as_dict(self) -> dict[str, Any]:
        """``criterion``, ``b_min``, ``omega_at`` (the plane's y and x: eq. 8's names), the
        edge flag and the curve."""
        return {
            "criterion": "almost-sure",
            "b_min": self.y_min,
            "omega_at": self.x_at,
            "at_edge": bool(self.at_edge),
            "curve": self.curve.as_dict(),
        }

    def format(self) -> str:
        if self.y_min is None:
            return "almost-sure: no instability in the window"
        edge = " (window edge)" if self.at_edge else ""
        return f"almost-sure: least critical {self.y_min:.6g} at {self.x_at:.6g}{edge}"


def _same(ms: Any, xs: np.ndarray, y_ms: np.ndarray) -> AlmostSureCurve:
    """gamma = 0: the almost-sure curve is the mean-square (Floquet) one."""
    found = np.isfinite(y_ms)
    y_range = tuple(float(v) for v in ms)
    return AlmostSureCurve(xs, y_ms, found, found.copy(), y_range, (0, 0), "floquet")  # type: ignore[arg-type]


def _curve(
    system_at: Callable[[float, float], LinearSystem],
    xs: np.ndarray,
    y_range: tuple[float, float],
    y_ms: np.ndarray,
    method: str,
    **kw: Any,
) -> AlmostSureCurve:
    if method == "floquet":
        return _same(y_range, xs, y_ms)
    return almost_sure_curve(system_at, xs, y_range, y_ms, **kw)


def _least(curve: AlmostSureCurve, root: Callable[[float], float]) -> AlmostSureLeast:
    if not curve.found.any():
        return AlmostSureLeast(None, None, False, curve)
    vals = np.where(curve.found, curve.y_crit, np.inf)
    xs = curve.x_values

    def f(x: float) -> float:
        y = root(x)
        return y if math.isfinite(y) else 2.0 * curve.y_range[1]

    x, y, edge = refine_minimum(xs, vals, f, 1e-6 * max(1.0, float(xs[-1])))
    return AlmostSureLeast(y, x, edge, curve)


def _eq8_at(eta: float, Omega: float, gamma: float) -> Callable[[float, float], LinearSystem]:
    return lambda w, b: mathieu(eta, w, b, Omega, gamma)


@single_blas_thread
def eq8_almost_sure(
    eta: float, Omega: float, gamma: float, ms_curve: Any, **kw: Any
) -> AlmostSureCurve:
    """The almost-sure critical b at each omega of eq. (8)'s mean-square curve ``ms_curve``
    (:class:`analytic.mathieu_chart.CriticalCurve`: its ``omega``, ``b_crit``, ``found``,
    ``b_range``, ``method``); ``kw``: :func:`analytic.almost_sure_chart.almost_sure_curve`'s.

    Examples
    --------
    >>> from analytic import critical_b
    >>> ms = critical_b(0.005, [0.5], 1.0, 0.5)
    >>> a = eq8_almost_sure(0.005, 1.0, 0.5, ms)
    >>> bool(a.y_crit[0] >= ms.b_crit[0])      # lambda <= Lambda(2) / 2
    True
    """
    xs = np.asarray(ms_curve.omega, dtype=float)
    y_ms = np.where(ms_curve.found, ms_curve.b_crit, np.nan)
    rng = tuple(ms_curve.b_range)
    return _curve(_eq8_at(eta, Omega, gamma), xs, rng, y_ms, ms_curve.method, **kw)  # type: ignore[arg-type]


@single_blas_thread
def eq8_almost_sure_least(
    eta: float, Omega: float, gamma: float, ms_curve: Any, curve: AlmostSureCurve | None = None
) -> AlmostSureLeast:
    """The least almost-sure critical b over ``ms_curve``'s omegas (b_min of the almost-sure
    criterion), from ``curve`` where it was found already."""
    from analytic.mathieu_chart import critical_b

    a = curve if curve is not None else eq8_almost_sure(eta, Omega, gamma, ms_curve)

    def root(w: float) -> float:
        ms = critical_b(
            eta, [w], Omega, gamma, b_range=ms_curve.b_range, method=ms_curve.method,
            truncation=ms_curve.truncation, xtol=LEAST_XTOL, confirm=False,
        )  # fmt: skip
        one = eq8_almost_sure(eta, Omega, gamma, ms, truncation=_trunc(a), xtol=LEAST_XTOL)
        return float(one.y_crit[0])

    return _least(a, root)


def _trunc(a: AlmostSureCurve) -> tuple[int, int] | None:
    return None if a.method == "floquet" else a.truncation


def _system_at(
    family: SystemFamily, x: str, y: str, values: Mapping[str, float] | None
) -> Callable[[float, float], LinearSystem]:
    if family.n != 2:
        raise ParameterError(
            f"--criterion almost-sure: {family.name} has n = {family.n}; the almost-sure "
            "exponent is computed analytically for two-dimensional systems only (for n > 2 the "
            "mean-square chart and the Monte Carlo remain)"
        )
    base = dict(values or {})
    return lambda xv, yv: family.system(**{**base, x: xv, y: yv})


@single_blas_thread
def system_almost_sure(
    family: SystemFamily, ms_curve: Any, *, values: Mapping[str, float] | None = None, **kw: Any
) -> AlmostSureCurve:
    """The almost-sure critical y at each x of a 2-D family's mean-square curve ``ms_curve``
    (:class:`analytic.chart_results.SystemCurve`).

    Raises
    ------
    ParameterError
        For n != 2.
    """
    at = _system_at(family, ms_curve.x, ms_curve.y, values)
    xs = np.asarray(ms_curve.x_values, dtype=float)
    y_ms = np.where(ms_curve.found, ms_curve.y_crit, np.nan)
    return _curve(at, xs, tuple(ms_curve.y_range), y_ms, ms_curve.method, **kw)


@single_blas_thread
def system_almost_sure_least(
    family: SystemFamily,
    ms_curve: Any,
    *,
    values: Mapping[str, float] | None = None,
    curve: AlmostSureCurve | None = None,
) -> AlmostSureLeast:
    """The least almost-sure critical y of a 2-D family over ``ms_curve``'s x values."""
    from analytic.chart import critical_curve

    a = curve if curve is not None else system_almost_sure(family, ms_curve, values=values)
    c = ms_curve

    def root(xv: float) -> float:
        ms = critical_curve(
            family, c.x, [xv], c.y, c.y_range, values=values, method=c.method,
            truncation=c.truncation, xtol=LEAST_XTOL, confirm=False,
        )  # fmt: skip
        one = system_almost_sure(family, ms, values=values, truncation=_trunc(a), xtol=LEAST_XTOL)
        return float(one.y_crit[0])

    return _least(a, root)
