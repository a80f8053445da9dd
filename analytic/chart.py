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
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._blas import single_blas_thread
from analytic._roots import first_unstable, refine_minimum
from analytic._validate import ParameterError, check_int
from analytic.hierarchy import DEFAULT_TRUNCATION
from analytic.rate import growth_rate
from analytic.systems.family import SystemFamily
from analytic.systems.probe import Plane, check_window, make_plane, narrow, unstable_flags

__all__ = ["LeastCritical", "SystemChart", "SystemCurve", "critical_curve", "least_critical"]

#: A confirmed bracket's ends are within |dLambda/dy| xtol of the root, so the raw rates there
#: must have the right signs up to this [1/s] (chart.py's slack).
_SLACK = 1e-9


@dataclass(frozen=True)
class SystemCurve:
    """The least y in a window at which a family loses mean-square stability, at each x.

    Attributes
    ----------
    x, y : str
        The parameters on the axes.
    x_values : ndarray, shape (m,)
    y_crit : ndarray, shape (m,)
        Critical y (NaN where the window holds no instability; see ``found``).
    found, confirmed : ndarray of bool, shape (m,)
        Instability in the window; the full eigen-solve agrees at the bracket's ends.
    method : str
    y_range : tuple of float
    truncation : int
    values : dict
        The other parameters' values (the family's defaults with the chart's overrides).
    """

    x: str
    y: str
    x_values: np.ndarray
    y_crit: np.ndarray
    found: np.ndarray
    confirmed: np.ndarray
    method: str
    y_range: tuple[float, float]
    truncation: int
    values: Mapping[str, float]

    def as_dict(self) -> dict[str, Any]:
        return {
            "x": self.x,
            "y": self.y,
            "x_values": self.x_values.tolist(),
            "y_crit": [
                float(v) if f else None for v, f in zip(self.y_crit, self.found, strict=True)
            ],
            "found": self.found.tolist(),
            "confirmed": self.confirmed.tolist(),
            "method": self.method,
            "y_range": list(self.y_range),
            "truncation": self.truncation,
            "parameters": dict(self.values),
        }

    def format(self) -> str:
        n, found = len(self.x_values), int(self.found.sum())
        confirmed = int(self.confirmed[self.found].sum())
        return (
            f"critical {self.y} over {self.x} ({self.method}): found at {found} of {n} values of "
            f"{self.x} in [{self.x_values[0]:g}, {self.x_values[-1]:g}], {confirmed} confirmed"
        )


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
    return _curve(plane, xs, y_rng, n_scan, tol, confirm)


@dataclass(frozen=True)
class LeastCritical:
    """The least critical y over a window of x, and where it sits (b_min for eq. 8).

    Attributes
    ----------
    y_min : float or None
        The least critical y (None: no instability in the window).
    x_at : float or None
        The x where it is reached.
    at_edge : bool
        It sits on the window's edge in x (not at a tongue's bottom).
    converged : bool
        The checked growth rate changes sign across (x_at, y_min) (converged on both sides).
    method : str
    curve : SystemCurve
        The scanned curve the minimum was refined from.
    """

    y_min: float | None
    x_at: float | None
    at_edge: bool
    converged: bool
    method: str
    curve: SystemCurve

    def as_dict(self) -> dict[str, Any]:
        c = self.curve
        return {
            "x": c.x,
            "y": c.y,
            "y_min": self.y_min,
            "x_at": self.x_at,
            "at_edge": self.at_edge,
            "converged": self.converged,
            "method": self.method,
            "x_range": [float(c.x_values[0]), float(c.x_values[-1])],
            "y_range": list(c.y_range),
            "parameters": dict(c.values),
        }

    def format(self) -> str:
        c = self.curve
        if self.y_min is None:
            return (
                f"no instability for {c.y} in [{c.y_range[0]:g}, {c.y_range[1]:g}] and {c.x} in "
                f"[{c.x_values[0]:g}, {c.x_values[-1]:g}] ({self.method})"
            )
        where = "at the window's edge" if self.at_edge else "inside the window"
        return (
            f"least critical {c.y} = {self.y_min:.6g} at {c.x} = {self.x_at:.6g} ({where}; "
            f"{self.method}, converged {self.converged})"
        )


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


@dataclass(frozen=True)
class SystemChart:
    """A mean-square stability chart of a family on the (x, y) plane.

    Attributes
    ----------
    curve : SystemCurve
        The critical y at each x, by root-finding.
    least : LeastCritical
        The least critical y and where it sits.
    grid_x : ndarray, shape (m,)
    grid_y : ndarray, shape (k,)
    unstable : ndarray of bool, shape (m, k)
        Shading: from the growth rate's sign when ``rates`` is computed, else from the probe
        (the hierarchy determinant's sign against the window's bottom; Floquet's rate).
    rates : ndarray or None, shape (m, k)
        The raw growth rate on the grid, when asked for.
    """

    curve: SystemCurve
    least: LeastCritical
    grid_x: np.ndarray
    grid_y: np.ndarray
    unstable: np.ndarray
    rates: np.ndarray | None

    def as_dict(self) -> dict[str, Any]:
        return {
            "curve": self.curve.as_dict(),
            "least_critical": self.least.as_dict(),
            "grid_x": self.grid_x.tolist(),
            "grid_y": self.grid_y.tolist(),
            "unstable": self.unstable.tolist(),
            "rates": None if self.rates is None else self.rates.tolist(),
        }

    def format(self) -> str:
        share = float(np.mean(self.unstable))
        return "\n".join(
            [self.curve.format(), self.least.format(), f"unstable on {share:.0%} of the grid"]
        )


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
    curve = critical_curve(
        family,
        x,
        np.linspace(*x_rng, n_x),
        y,
        y_rng,
        values=values,
        method=method,
        truncation=truncation,
    )
    least = least_critical(family, x, x_rng, y, y_rng, values=values, curve=curve)
    plane = make_plane(
        family, x, y, values, curve.method, curve.truncation, np.array(x_rng), np.array(y_rng)
    )
    grid_x, grid_y = np.linspace(*x_rng, gx), np.linspace(*y_rng, gy)
    X, Y = np.meshgrid(grid_x, grid_y, indexing="ij")
    rate_grid = plane.rate(X.ravel(), Y.ravel()).reshape(X.shape) if rates else None
    unstable = rate_grid > 0 if rate_grid is not None else unstable_flags(plane, X, Y)
    return SystemChart(curve, least, grid_x, grid_y, unstable, rate_grid)
