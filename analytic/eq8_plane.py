"""Where a chart's plane is eq. (8)'s (omega, b) plane, eq. (8)'s chart solvers draw it.

:func:`eq8_plane` is the test of structure: the family's system, at the corners and the middle
of the chart's window, has eq. (8)'s form (:func:`analytic.systems.mathieu.mathieu_form`) with
omega equal to x and b equal to y, and the same damping, Omega and gamma throughout.  Then
:func:`analytic.critical_curve`, :func:`analytic.least_critical` and
:func:`analytic.system_chart` hand the work to :func:`analytic.critical_b`,
:func:`analytic.b_min` and :func:`analytic.stability_chart` (eq. 21's banded hierarchy, eq. 8's
own scan) and return their numbers in the family's names, ``form = "mathieu"``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import Any

import numpy as np

from analytic._validate import ParameterError
from analytic.chart_results import LeastCritical, SystemChart, SystemCurve
from analytic.mathieu_chart import BMin, CriticalCurve, b_min, critical_b, stability_chart
from analytic.systems.family import SystemFamily
from analytic.systems.mathieu import mathieu_form

__all__ = ["Eq8Plane", "eq8_chart", "eq8_curve", "eq8_least", "eq8_plane"]

#: x and y read back from the matrices agree with the values put in to a few ulps (omega =
#: sqrt(omega^2) is exact; b = (omega^2 b) / omega^2 is good to one rounding of each step).
_READ_BACK_RTOL = 1e-13


class Eq8Plane:
    """Eq. (8)'s fixed coefficients on a plane, and the names and values that go with it."""

    def __init__(self, x: str, y: str, eta: float, Omega: float, gamma: float, values: dict):
        self.x, self.y = x, y
        self.eta, self.Omega, self.gamma = eta, Omega, gamma
        self.values = values

    def curve(self, c: CriticalCurve) -> SystemCurve:
        """Eq. (8)'s curve in the family's names."""
        return SystemCurve(
            self.x, self.y, c.omega, c.b_crit, c.found, c.confirmed, c.method, c.b_range,
            c.truncation, self.values, "mathieu",
        )  # fmt: skip

    def least(self, m: BMin) -> LeastCritical:
        """Eq. (8)'s b_min in the family's names."""
        return LeastCritical(
            m.b_min, m.omega_at, m.at_edge, m.converged, m.method, self.curve(m.curve)
        )


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= _READ_BACK_RTOL * max(abs(a), abs(b), 1e-300) or a == b


def eq8_plane(
    family: SystemFamily,
    x: str,
    y: str,
    values: Mapping[str, float] | None,
    x_window: tuple[float, float],
    y_window: tuple[float, float],
) -> Eq8Plane | None:
    """The plane's eq. (8) coefficients if (x, y) is eq. (8)'s (omega, b) plane over the window,
    else None (the general solvers take it; so does any probe the family refuses)."""
    base = dict(values or {})
    (x0, x1), (y0, y1) = x_window, y_window
    probes = [(x0, y0), (x0, y1), (x1, y0), (x1, y1), (0.5 * (x0 + x1), 0.5 * (y0 + y1))]
    fixed = None
    for xv, yv in probes:
        try:
            form = mathieu_form(family.system(**{**base, x: xv, y: yv}))
        except ParameterError:
            return None
        if form is None or not (_close(form.omega, xv) and _close(form.b, yv)):
            return None
        here = (form.eta, form.Omega, form.gamma)
        if fixed is not None and here != fixed:
            return None
        fixed = here
    assert fixed is not None
    vals = {**family.defaults, **base}
    vals = {k: float(v) for k, v in vals.items() if k not in (x, y)}
    return Eq8Plane(x, y, *fixed, vals)


def eq8_curve(p: Eq8Plane, xs: np.ndarray, y_window: tuple[float, float], **kw: Any) -> SystemCurve:
    """:func:`analytic.critical_b` on the plane (``kw``: its keywords)."""
    return p.curve(critical_b(p.eta, xs, p.Omega, p.gamma, b_range=y_window, **kw))


def _as_eq8(curve: SystemCurve) -> CriticalCurve:
    return CriticalCurve(
        curve.x_values, curve.y_crit, curve.found, curve.confirmed, curve.method, curve.y_range,
        curve.truncation,
    )  # fmt: skip


def eq8_least(
    p: Eq8Plane,
    x_window: tuple[float, float],
    y_window: tuple[float, float],
    curve: SystemCurve | None,
    **kw: Any,
) -> LeastCritical:
    """:func:`analytic.b_min` on the plane, from ``curve`` where one was scanned already."""
    given = None if curve is None else _as_eq8(curve)
    m = b_min(p.eta, p.Omega, p.gamma, omega_range=x_window, b_range=y_window, curve=given, **kw)
    out = p.least(m)
    return out if curve is None else replace(out, curve=curve)


def eq8_chart(
    p: Eq8Plane, x_window: tuple[float, float], y_window: tuple[float, float], **kw: Any
) -> SystemChart:
    """:func:`analytic.stability_chart` on the plane, in the family's names."""
    chart = stability_chart(p.eta, p.Omega, p.gamma, omega_range=x_window, b_range=y_window, **kw)
    return SystemChart(
        p.curve(chart.curve), p.least(chart.bmin), chart.grid_omega, chart.grid_b,
        chart.unstable, chart.rates,
    )  # fmt: skip
