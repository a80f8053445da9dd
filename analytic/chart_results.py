"""The results of a stability chart over two parameters of a family (:mod:`analytic.chart`):
the critical curve, the least critical value and the shaded chart, each with ``as_dict()`` and
``format()``."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["LeastCritical", "SystemChart", "SystemCurve"]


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
    form : str
        ``"mathieu"``: the plane is eq. (8)'s (omega, b) plane and eq. (8)'s chart solvers
        (:mod:`analytic.mathieu_chart`) drew it; ``"general"`` otherwise.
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
    form: str = "general"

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
            "form": self.form,
        }

    def format(self) -> str:
        n, found = len(self.x_values), int(self.found.sum())
        confirmed = int(self.confirmed[self.found].sum())
        return (
            f"critical {self.y} over {self.x} ({self.method}): found at {found} of {n} values of "
            f"{self.x} in [{self.x_values[0]:g}, {self.x_values[-1]:g}], {confirmed} confirmed"
        )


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
            "form": c.form,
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
