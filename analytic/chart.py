"""Stability charts of a family over any two of its parameters, and the least critical value.

At each x the critical y is the least y in a window at which the system loses mean-square
stability, found by root-finding as for eq. (8) (:mod:`analytic.mathieu_chart`), with the same shared
pieces (:mod:`analytic._roots`): a scan in y brackets the first loss of stability, Illinois
regula falsi narrows it, and the two ends are confirmed with full eigenvalues.  For gamma > 0
the probe is the sign of the second-moment hierarchy's determinant: the moment flow preserves
the cone of positive semidefinite moments, so (Krein-Rutman) stability is lost where a real
eigenvalue crosses zero, which flips that sign.  At gamma = 0 the probe is the Floquet rate.
Unlike eq. (8)'s b = 0, the bottom of a general window need not be stable, so the reference
sign at each x is the bottom's, with its stability read from the full spectrum there.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from analytic._blas import single_blas_thread
from analytic._roots import first_unstable, refine_minimum
from analytic._validate import ParameterError, check_choice, check_int
from analytic.chart_results import LeastCritical, SystemChart, SystemCurve
from analytic.eq8_plane import eq8_chart, eq8_curve, eq8_least, eq8_plane
from analytic.mathieu_hierarchy import DEFAULT_TRUNCATION
from analytic.rate import growth_rate
from analytic.systems.family import SystemFamily
from analytic.systems.mathieu import FORMS
from analytic.systems.probe import Plane, check_window, make_plane, narrow, unstable_flags

__all__ = ["critical_curve", "least_critical", "system_chart"]

#: A confirmed bracket's ends are within |dLambda/dy| xtol of the root, so the raw rates there
#: must have the right signs up to this [1/s] (chart.py's slack).
_SLACK = 1e-9


def _curve(
    plane: Plane,
    xs: np.ndarray,
    y_range: tuple[float, float],
    n_scan: int,
    xtol: float,
    confirm: bool,
) -> SystemCurve:
    ys = np.linspace(y_range[0], y_range[1], n_scan)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    found, lo, hi, at_floor, todo = first_unstable(unstable_flags(plane, X, Y), ys)
    lo, hi = narrow(plane, xs, lo, hi, todo, xtol)
    y_crit = np.where(found, np.where(at_floor, y_range[0], hi), np.nan)
    confirmed = np.zeros_like(found)
    if confirm and todo.any():
        r_lo = plane.rate(xs[todo], lo[todo])
        r_hi = plane.rate(xs[todo], hi[todo])
        confirmed[todo] = (r_lo <= _SLACK) & (r_hi >= -_SLACK)
    confirmed |= at_floor & confirm
    values = {**plane.family.defaults, **plane.values}
    values = {k: float(v) for k, v in values.items() if k not in (plane.x, plane.y)}
    return SystemCurve(
        plane.x,
        plane.y,
        xs,
        y_crit,
        found,
        confirmed,
        plane.method,
        y_range,
        plane.truncation,
        values,
    )


@single_blas_thread
def critical_curve(
    family: SystemFamily,
    x: str,
    x_values: Any,
    y: str,
    y_range: tuple[float, float],
    *,
    values: Mapping[str, float] | None = None,
    method: str = "auto",
    truncation: int = DEFAULT_TRUNCATION,
    n_scan: int = 41,
    xtol: float | None = None,
    confirm: bool = True,
    form: str = "auto",
) -> SystemCurve:
    """The critical y at each x: the least y in ``y_range`` at which the family's system is
    mean-square unstable (what :func:`analytic.critical_b` is for eq. 8, on any two axes).

    Parameters
    ----------
    family : SystemFamily
    x, y : str
        Parameter names of the family (x on the abscissa, y searched).
    x_values : array_like, shape (m,)
    y_range : (float, float)
        The window searched in y.
    values : mapping, optional
        Values of the other parameters (default: the family's).
    method : {"auto", "hierarchy", "floquet"}
        ``auto``: Floquet if gamma is 0 on the whole chart, the hierarchy if it is > 0.
    truncation : int
        The hierarchy's truncation for the probes.
    n_scan : int
        Points of the bracketing scan in y; an instability thinner than the scan's step can
        be missed.
    xtol : float, optional
        Width of the final bracket in y (default 1e-6 of the window).
    confirm : bool
        Confirm each bracket with full eigen-solves at both ends.

    Returns
    -------
    SystemCurve
    """
    xs = np.atleast_1d(np.asarray(x_values, dtype=float))
    if xs.ndim != 1 or not np.all(np.isfinite(xs)):
        raise ParameterError(f"{x} values must be a one-dimensional array of finite numbers")
    y_rng = check_window("y", y_range)
    plane = make_plane(family, x, y, values, method, truncation, xs, np.array(y_rng))
    n_scan = check_int("n_scan", n_scan, lo=3)
    tol = 1e-6 * (y_rng[1] - y_rng[0]) if xtol is None else float(xtol)
    eq8 = _eq8(family, x, y, values, (float(xs.min()), float(xs.max())), y_rng, form)
    if eq8 is not None:
        kw = dict(method=method, truncation=truncation, n_scan=n_scan, xtol=tol, confirm=confirm)
        return eq8_curve(eq8, xs, y_rng, **kw)
    return _curve(plane, xs, y_rng, n_scan, tol, confirm)


def _eq8(family, x, y, values, x_window, y_window, form: str):
    """Eq. (8)'s plane where ``form`` is ``auto`` and the plane is eq. (8)'s (omega, b) one
    (:func:`analytic.eq8_plane.eq8_plane`), else None: the general solvers."""
    if check_choice("form", form, FORMS) == "general":
        return None
    return eq8_plane(family, x, y, values, x_window, y_window)


def _sign_change(plane: Plane, x: float, y: float, span: float) -> bool:
    """The checked rate is < 0 just below y and > 0 just above (both converged)."""
    dy = 1e-5 * max(abs(y), 1e-3 * span)
    out = []
    for yy in (y - dy, y + dy):
        s = plane.family.system(**{**plane.values, plane.x: x, plane.y: yy})
        out.append(growth_rate(s, method=plane.method, truncation=plane.truncation))
    return bool(
        out[0].converged and out[1].converged and out[0].growth_rate < 0 < out[1].growth_rate
    )


@single_blas_thread
def least_critical(
    family: SystemFamily,
    x: str,
    x_range: tuple[float, float],
    y: str,
    y_range: tuple[float, float],
    *,
    values: Mapping[str, float] | None = None,
    method: str = "auto",
    truncation: int = DEFAULT_TRUNCATION,
    n_x: int = 41,
    curve: SystemCurve | None = None,
    form: str = "auto",
) -> LeastCritical:
    """The least critical y over a window of x, located by minimisation (b_min for eq. 8).

    The critical curve is scanned on ``n_x`` values of x, then the minimum is refined by a
    bounded scalar minimisation between the best sample's neighbours
    (:func:`analytic._roots.refine_minimum`).  A minimum on the first or last sample is
    reported with ``at_edge=True``.

    Returns
    -------
    LeastCritical
    """
    x_rng = check_window("x", x_range)
    y_rng = check_window("y", y_range)
    n_x = check_int("n_x", n_x, lo=3)
    eq8 = _eq8(family, x, y, values, x_rng, y_rng, form)
    if eq8 is not None:
        return eq8_least(
            eq8, x_rng, y_rng, curve, method=method, truncation=truncation, n_omega=n_x
        )
    if curve is None:
        curve = critical_curve(
            family,
            x,
            np.linspace(*x_rng, n_x),
            y,
            y_rng,
            values=values,
            method=method,
            truncation=truncation,
            confirm=False,
            form=form,
        )
    plane = make_plane(
        family,
        x,
        y,
        values,
        curve.method,
        curve.truncation,
        curve.x_values,
        np.array(curve.y_range),
    )
    if not curve.found.any():
        return LeastCritical(None, None, False, True, curve.method, curve)
    span = curve.y_range[1] - curve.y_range[0]
    vals = np.where(curve.found, curve.y_crit, np.inf)
    xs = curve.x_values
    i = int(np.argmin(vals))
    # The minimum is at most vals[i]: between the neighbours only critical values below the
    # larger neighbour's matter, so the refinement searches [y_lo, cap] (a penalty above).
    near = vals[max(i - 1, 0) : i + 2]
    cap = float(min(np.max(near), curve.y_range[1]))
    window = (curve.y_range[0], cap if cap > curve.y_range[0] else curve.y_range[1])

    def f(xx: float) -> float:
        c = _curve(plane, np.array([xx]), window, 21, 1e-9 * span, False)
        return float(c.y_crit[0]) if c.found[0] else curve.y_range[1] + span

    x_at, y_min, edge = refine_minimum(xs, vals, f, 1e-6 * max(1.0, abs(xs[-1])))
    ok = _sign_change(plane, x_at, y_min, span)
    return LeastCritical(y_min, x_at, edge, ok, curve.method, curve)


@single_blas_thread
def system_chart(
    family: SystemFamily,
    x: str,
    x_range: tuple[float, float],
    y: str,
    y_range: tuple[float, float],
    *,
    values: Mapping[str, float] | None = None,
    n_x: int = 41,
    grid: tuple[int, int] = (41, 21),
    rates: bool = False,
    method: str = "auto",
    truncation: int = DEFAULT_TRUNCATION,
    form: str = "auto",
) -> SystemChart:
    """Mean-square stability chart of a family over two of its parameters: the critical
    curve (``n_x`` values of x), the least critical y, and a shaded grid.

    Examples
    --------
    >>> from analytic.systems import make_family
    >>> f = make_family("eq. 8", {"Omega": 1.0, "gamma": 0.0, "w": 0.5, "b": 0.1},
    ...                 [["0", "1"], ["-w**2", "-0.005"]], [{"k": 1, "cos": [[0, 0], ["-w**2*b", 0]]}])
    >>> c = system_chart(f, "w", (0.3, 0.7), "b", (0.0, 0.1), n_x=21, grid=(5, 3))
    >>> round(c.least.y_min, 4), round(c.least.x_at, 3)       # eq. (16)'s tip 4 eta / Omega
    (0.02, 0.5)
    """
    x_rng, y_rng = check_window("x", x_range), check_window("y", y_range)
    gx = check_int("grid[0]", grid[0], lo=2)
    gy = check_int("grid[1]", grid[1], lo=2)
    eq8 = _eq8(family, x, y, values, x_rng, y_rng, form)
    if eq8 is not None:
        kw = dict(n_omega=n_x, grid=(gx, gy), rates=rates, method=method, truncation=truncation)
        return eq8_chart(eq8, x_rng, y_rng, **kw)
    curve = critical_curve(
        family,
        x,
        np.linspace(*x_rng, n_x),
        y,
        y_rng,
        values=values,
        method=method,
        truncation=truncation,
        form=form,
    )
    least = least_critical(family, x, x_rng, y, y_rng, values=values, curve=curve, form=form)
    plane = make_plane(
        family, x, y, values, curve.method, curve.truncation, np.array(x_rng), np.array(y_rng)
    )
    grid_x, grid_y = np.linspace(*x_rng, gx), np.linspace(*y_rng, gy)
    X, Y = np.meshgrid(grid_x, grid_y, indexing="ij")
    rate_grid = plane.rate(X.ravel(), Y.ravel()).reshape(X.shape) if rates else None
    unstable = rate_grid > 0 if rate_grid is not None else unstable_flags(plane, X, Y)
    return SystemChart(curve, least, grid_x, grid_y, unstable, rate_grid)
