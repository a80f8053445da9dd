"""The parameter points of a run: the equation's coefficients per point, and each point's seed.

A run's points travel through the driver as one :class:`Points` record: a small named pytree of
host arrays with the points on their leading axis (:class:`sdesim.model.Params` for eq. 8, a
stack of linear systems for the general split step), and one seed per point.  Picking a
subset of points is indexing that leading axis; the chunk programs receive the same pytree as
device arrays; a result reads its point's coefficients back by name.  Nothing is packed into
columns.

Seeds.  All points of a batch with one seed see the same paths (common random numbers: a chart
is smooth and a comparison between points is sharp).  Points with different seeds run
independent paths, and each point's paths are the ones a run of that point alone with its seed
would take: that is how replications of one ensemble run as one batch.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import jax
import numpy as np

from analytic._validate import (
    ParameterError,
    check_coefficients,
    check_int,
    check_positive,
    check_real,
)
from sdesim.model import Params, q_form

__all__ = ["Points", "PARAM_NAMES", "eq8_points", "check_points", "check_seeds"]

#: The coefficients of eq. (8), in the order a point is written as a tuple.
PARAM_NAMES = ("eta", "omega", "b", "Omega", "gamma")


@dataclass(frozen=True)
class Points:
    """The points of one run.

    Attributes
    ----------
    params : the coefficients, a pytree of numpy arrays with the points on the leading axis:
        :class:`sdesim.model.Params` (eq. 8; each field shape ``(P,)``) or
        :class:`sdesim.systems.SystemParams` (a linear system's matrices).
    seed : shape ``(P,)``, uint32, each point's seed.
    labels : per point, its named parameter values (what a result reports as ``params``).
    fastest : shape ``(P,)``, each point's fastest angular frequency [rad/time] (the largest
        of its natural frequencies and its phase's harmonics), which bounds the time step.
    structure : what the chunk programs specialise on besides the shapes: ``None`` for
        eq. (8), a system's dimension and harmonics otherwise (hashable).
    """

    params: Any
    seed: np.ndarray
    labels: tuple[dict[str, float], ...]
    fastest: np.ndarray
    structure: Any = None

    def __len__(self) -> int:
        return len(self.labels)

    @property
    def gamma(self) -> np.ndarray:
        """Each point's phase noise intensity, shape ``(P,)``."""
        return np.asarray(self.params.gamma, dtype=float)

    @property
    def Omega(self) -> np.ndarray:
        """Each point's mean phase frequency, shape ``(P,)``."""
        return np.asarray(self.params.Omega, dtype=float)

    @property
    def trace(self) -> np.ndarray:
        """Each point's ``tr A0`` where the state has two components, shape ``(P,)``, NaN
        otherwise: the sum of the two Floquet exponents (the mean of ``tr A(t)`` over a period),
        which fixes the form of ``E[Q]`` inside a tongue at gamma = 0
        (:mod:`sdesim.periodic_fit`). Eq. (8): ``-eta``."""
        if self.structure is None:
            return -np.asarray(self.params.eta, dtype=float)
        a0 = np.asarray(self.params.A0, dtype=float)
        if a0.shape[-1] != 2:
            return np.full(len(self), np.nan)
        return np.asarray(np.trace(a0, axis1=-2, axis2=-1), dtype=float)

    @property
    def independent(self) -> bool:
        """Whether the points run independent paths (their seeds differ)."""
        return bool(np.any(self.seed != self.seed[0]))

    def log_q0(self, x0: tuple[float, ...]) -> np.ndarray:
        """``log Q`` of the initial state ``x0`` at each point, shape ``(P,)`` (``Q = x^T S x``
        for a system, :func:`sdesim.model.q_form` for eq. 8)."""
        x = np.asarray(x0, dtype=float)
        form = getattr(self.params, "S", None)
        if form is None:
            q = np.full(len(self), float(q_form(x[0], x[1])))
        else:
            q = np.einsum("i,pij,j->p", x, np.asarray(form, dtype=float), x)
        return np.asarray(np.log(q), dtype=float)

    def take(self, idx: Any) -> Points:
        """The points ``idx`` (an index array or list) alone."""
        idx = np.asarray(idx, dtype=int)
        params = jax.tree_util.tree_map(lambda a: np.asarray(a)[idx], self.params)
        labels = tuple(self.labels[k] for k in idx)
        return Points(params, self.seed[idx], labels, self.fastest[idx], self.structure)


def check_seeds(seed: Any, n_points: int) -> np.ndarray:
    """One seed for every point (``seed`` an int), or one seed a point (a sequence)."""
    if np.ndim(seed) == 0:
        s = check_int("seed", seed, lo=0, hi=2**32 - 1)
        return np.full(n_points, s, dtype=np.uint32)
    seeds = list(np.asarray(seed, dtype=object).ravel())
    if len(seeds) != n_points:
        raise ParameterError(
            f"seed has {len(seeds)} values for {n_points} points: give one int, or one a point"
        )
    return np.asarray([check_int("seed", s, lo=0, hi=2**32 - 1) for s in seeds], dtype=np.uint32)


def check_points(points: Any) -> np.ndarray:
    """Eq. (8) points as an array ``(n, 5)`` of ``(eta, omega, b, Omega, gamma)``, checked.

    ``points`` is one mapping, a sequence of mappings with those keys, or a sequence of
    5-tuples (or an array ``(n, 5)``).
    """
    if isinstance(points, Mapping):
        points = [points]
    rows = [_point_row(k, p) for k, p in enumerate(list(points))]
    if not rows:
        raise ParameterError("points is empty: give at least one parameter point")
    arr = np.empty((len(rows), 5))
    for j, name in enumerate(PARAM_NAMES):
        col: Any = [r[j] for r in rows]
        label = name if len(rows) == 1 else f"{name} (points)"
        if len(rows) == 1:
            col = col[0]  # a scalar, so that the message shows the value itself
        if name == "Omega":
            arr[:, j] = check_positive(label, col)
        elif name in ("b", "eta"):  # a negative eta: walkers' damping past the structure's
            arr[:, j] = check_real(label, col)
        else:
            arr[:, j] = check_positive(label, col, allow_zero=True)
    # the solvers' ranges (analytic._validate): b's sign is a phase shift of pi, so |b| is
    # checked; eq. (8) is simulated with negative damping too (docs/bridge.md), so |eta| is
    cols = [arr[:, k] if len(arr) > 1 else float(arr[0, k]) for k in range(5)]
    check_coefficients(np.abs(cols[0]), cols[1], np.abs(cols[2]), cols[3], cols[4])
    return arr


def _point_row(k: int, p: Any) -> list[Any]:
    if isinstance(p, Mapping):
        missing = [n for n in PARAM_NAMES if n not in p]
        if missing:
            raise ParameterError(
                f"points[{k}] lacks {', '.join(missing)}: each point needs {', '.join(PARAM_NAMES)}"
            )
        return [p[n] for n in PARAM_NAMES]
    vals = list(np.ravel(np.asarray(p, dtype=object)))
    if len(vals) != 5:
        raise ParameterError(
            f"points[{k}] has {len(vals)} values: each point needs 5 ({', '.join(PARAM_NAMES)})"
        )
    return vals


def eq8_points(points: Any, seed: Any = 0, eps3: float = 0.0) -> Points:
    """Eq. (8) points (any form :func:`check_points` takes) with their seeds, as :class:`Points`.

    ``eps3`` is the forcing amplitude of eq. (6) (0: the homogeneous eq. 8), the same at every
    point.
    """
    arr = check_points(points)
    eta, omega, b, Omega, gamma = (arr[:, k].copy() for k in range(5))
    params = Params(eta, omega, b, Omega, gamma, np.full(len(arr), float(eps3)))
    labels = tuple(dict(zip(PARAM_NAMES, map(float, row), strict=True)) for row in arr)
    fastest = np.maximum(arr[:, 1], arr[:, 3])
    return Points(params, check_seeds(seed, len(arr)), labels, fastest)
