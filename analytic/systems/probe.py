"""A family's stability probed on a plane of two of its parameters (for the charts).

The probes are vectorised over many points at once: the Floquet rate at gamma = 0, and for
gamma > 0 the truncated second-moment hierarchy's spectral abscissa and the sign and log of its
determinant.  The moment flow preserves the cone of positive semidefinite moments, so
(Krein-Rutman) stability is lost where a real eigenvalue crosses zero, which flips the
determinant's sign: a cheap probe that a scan and regula falsi can follow.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from math import comb
from typing import Any

import numpy as np

from analytic._roots import illinois
from analytic._validate import ParameterError, check_choice, check_int, check_interval
from analytic.systems.family import SystemFamily
from analytic.systems.floquet import stack_floquet_rate
from analytic.systems.hierarchy import max_truncation_for, stack_moment_matrix
from analytic.systems.system import SystemStack

__all__ = ["Plane", "check_window", "make_plane", "narrow", "unstable_flags"]

#: Hierarchy matrices are formed in blocks of at most this many bytes (a chart's grid of
#: 4-state systems at truncation 15 would otherwise hold gigabytes at once).
_BLOCK_BYTES = 64 * 2**20


@dataclass(frozen=True)
class Plane:
    """The chart's setting: a family, its two axes, the other values and the method."""

    family: SystemFamily
    x: str
    y: str
    values: Mapping[str, float]
    method: str
    truncation: int

    def stack(self, xs: np.ndarray, ys: np.ndarray) -> SystemStack:
        return self.family.stack({**self.values, self.x: xs, self.y: ys})

    def rate(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """Raw rate: Floquet's, or the truncated hierarchy's spectral abscissa."""
        stack = self.stack(xs, ys)
        if self.method == "floquet":
            return stack_floquet_rate(stack)[0]
        return self._blocks(stack, lambda M: np.max(np.linalg.eigvals(M).real, axis=-1))

    def slogdet(self, xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        both = self._blocks(self.stack(xs, ys), lambda M: np.stack(np.linalg.slogdet(M), axis=-1))
        return both[:, 0], both[:, 1]

    def _blocks(self, stack: SystemStack, f: Callable[[np.ndarray], np.ndarray]) -> np.ndarray:
        size = (2 * self.truncation + 1) * comb(stack.n + 1, 2)
        per = max(1, _BLOCK_BYTES // (8 * size * size))
        out = []
        for i in range(0, stack.size, per):
            part = stack.take(slice(i, i + per))
            out.append(f(stack_moment_matrix(part, self.truncation)))
        return np.concatenate(out)


def make_plane(
    family: SystemFamily,
    x: str,
    y: str,
    values: Mapping[str, float] | None,
    method: str,
    truncation: int,
    xs: Any = None,
    ys: Any = None,
) -> Plane:
    """Check the axes' names, the other values and the method (``auto``: Floquet where gamma
    is 0 on the whole chart, ``xs``/``ys`` being the axes' values when gamma is one of them)."""
    if not isinstance(family, SystemFamily):
        raise ParameterError("family must be a SystemFamily (analytic.systems.read_family)")
    values = dict(values or {})
    family.values(**{x: family.defaults.get(x, 0.0), y: family.defaults.get(y, 0.0), **values})
    if x == y:
        raise ParameterError(f"x = y = {x!r}: a chart needs two different parameters")
    method = check_choice("method", method, ("auto", "hierarchy", "floquet"))
    gam = np.atleast_1d(values.get("gamma", family.defaults["gamma"]))
    if "gamma" in (x, y):
        gam = np.concatenate([gam, np.ravel(xs if x == "gamma" else ys)])
    if method == "auto":
        if np.all(gam == 0) or np.all(gam > 0):
            method = "floquet" if np.all(gam == 0) else "hierarchy"
        else:
            raise ParameterError(
                "gamma mixes zero and positive values on this chart: name the method"
            )
    if method == "floquet" and np.any(gam != 0):
        raise ParameterError("method 'floquet' needs gamma = 0 on the whole chart")
    hi = max(1, max_truncation_for(family.n, 2))
    n = check_int("truncation", truncation, lo=1, hi=hi)
    return Plane(family, x, y, values, method, n)


def unstable_flags(plane: Plane, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """Unstable at the grid (X, Y) (shape (m, k), Y increasing along axis 1)."""
    if plane.method == "floquet":
        return plane.rate(X.ravel(), Y.ravel()).reshape(X.shape) > 0.0
    sign, _ = plane.slogdet(X.ravel(), Y.ravel())
    sign = sign.reshape(X.shape)
    floor_unstable = plane.rate(X[:, 0], Y[:, 0]) > 0.0
    return np.asarray((sign != sign[:, :1]) ^ floor_unstable[:, None])


def narrow(
    plane: Plane, xs: np.ndarray, lo: np.ndarray, hi: np.ndarray, todo: np.ndarray, xtol: float
) -> tuple[np.ndarray, np.ndarray]:
    """Illinois on the brackets with the signed probe (rate, or the scaled determinant)."""
    if not todo.any():
        return lo, hi
    idx = np.flatnonzero(todo)
    if plane.method == "floquet":
        return illinois(lambda y: plane.rate(xs[idx], y), lo, hi, todo, xtol)
    s_lo, ld_lo = plane.slogdet(xs[idx], lo[idx])

    def f(y: np.ndarray) -> np.ndarray:
        s, ld = plane.slogdet(xs[idx], y)
        # stable side (the sign at the bracket's stable end) negative, in range via ld_lo
        return np.asarray(-s * s_lo * np.exp(np.clip(ld - ld_lo, -700.0, 700.0)))

    return illinois(f, lo, hi, todo, xtol, fa=-np.ones(idx.size))


def check_window(name: str, rng: Any) -> tuple[float, float]:
    """A window ``(lo, hi)`` with lo < hi, both finite (``{name}_range`` in errors)."""
    try:
        lo, hi = rng
    except (TypeError, ValueError):
        raise ParameterError(f"{name}_range must be two numbers (lo, hi)") from None
    return check_interval(f"{name}_range", lo, hi)
