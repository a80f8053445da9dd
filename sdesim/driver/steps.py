"""The step's part of each interval's error budget: the time step's bias, measured per point
before its paths run (docs/estimators.md, "The error budget").

The ensemble estimates its discrete scheme's growth rate, not the equation's: the difference,
``r_h - Lambda``, is the step's bias, and more paths do not shrink it. It is measured without
sampling wherever the scheme allows:

- gamma > 0, a scheme with an exact discrete rate (every scheme that carries the exact phase:
  the default rotor and split steps of eq. (8) and of any system, ``strang``, ``euler``): the
  scheme's own second-moment recursion (:func:`sdesim.discrete.recursion_rates`) at ``h``,
  ``h / 2`` and ``h / 4``, Richardson's estimate with ``p`` the scheme's weak order
  (:func:`richardson_bias`). No random numbers enter: it is the bias of the very step and
  noise law the paths use, to the recursion's rounding.
- gamma = 0 (whatever the scheme): the same estimate from three short plain runs on the same phases at
  ``h``, ``h / 2`` and ``h / 4`` (:data:`BIAS_PATHS` paths; common phases cancel the rest),
  since the recursion's truncation can hold spurious modes without phase noise
  (docs/hierarchy.md).
- Milstein (its state leaves the unit circle: no closed recursion): not measured, and the
  budget says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import jax
import numpy as np

from sdesim.driver.config import EnsembleConfig
from sdesim.driver.loops import Meter
from sdesim.driver.points import Points
from sdesim.driver.runs import PlainRun
from sdesim.estimators import GrowthRateEstimate
from sdesim.noise import Noise
from sdesim.schemes import Scheme

__all__ = [
    "StepPart", "step_parts", "with_step", "richardson_bias", "BIAS_PATHS", "RECURSION_MODES",
    "HALVINGS",
]  # fmt: skip

#: Paths of the short runs that measure the step's bias at gamma = 0.
BIAS_PATHS = 64
#: Fourier modes of the recursion behind the step part (as :func:`sdesim.scheme_growth_rate`'s
#: default; the steps' truncations share their error, which the differences cancel).
RECURSION_MODES = 30


@dataclass(frozen=True)
class StepPart:
    """One point's step bias [1/time] and how it was measured."""

    value: float
    how: str


def with_step(est: GrowthRateEstimate, part: StepPart) -> GrowthRateEstimate:
    """The estimate with the step's part in its budget and interval."""
    return est.with_budget(est.budget.with_part("step", part.value, part.how))


def richardson_bias(rates: np.ndarray, order: float) -> np.ndarray:
    """The step's bias at ``h`` from the rates at ``h``, ``h/2``, ``h/4`` (``rates`` shape
    ``(3, P)``), where the error is ``c h^p + O(h^{p+1})``.

    Each pair extrapolates the limit, ``A = r_{h/2} - (r_h - r_{h/2}) / (2^p - 1)`` and ``A'``
    from the finer pair; the bias is ``|r_h - A'|`` plus ``|A - A'|``, what the finer
    extrapolation changed: the ``O(h^{p+1})`` term that one pair alone cannot see, so that the
    part covers the bias also where the step is not yet in its asymptotic range.
    """
    r = np.asarray(rates, dtype=float)
    gain = 2.0**order - 1.0
    coarse = r[1] - (r[0] - r[1]) / gain
    fine = r[2] - (r[1] - r[2]) / gain
    return np.abs(r[0] - fine) + np.abs(coarse - fine)


#: The steps the step part compares, as fractions of ``dt``.
HALVINGS = (1.0, 0.5, 0.25)


def _recursion_parts(
    points: Points, cfg: EnsembleConfig, sch: Scheme, law: Noise | None, meter: Meter
) -> tuple[StepPart, ...]:
    from sdesim.discrete import recursion_rates

    n = 2 if points.structure is None else points.structure.n
    first, back = _distinct(points)  # replications of one point share its recursion
    sub = points.take(first)
    dt = cfg.grid.dt
    rates = [recursion_rates(sch, law, sub.params, n, f * dt, RECURSION_MODES) for f in HALVINGS]
    bias = richardson_bias(np.array(rates), sch.weak_order)[back]
    how = (
        f"Richardson on the scheme's exact discrete rates at dt = {dt:g}, dt/2 and dt/4 "
        f"(weak order {sch.weak_order:g}; its own second-moment recursion, no sampling)"
    )
    return tuple(StepPart(float(b), how) for b in bias)


def _distinct(points: Points) -> tuple[list[int], np.ndarray]:
    """The first index of each distinct point (by its coefficients, bit for bit) and, per
    point, the position of its own among them."""
    leaves = [np.asarray(a) for a in jax.tree_util.tree_leaves(points.params)]
    seen: dict[bytes, int] = {}
    first: list[int] = []
    back: list[int] = []
    for p in range(len(points)):
        key = b"".join(np.ascontiguousarray(a[p]).tobytes() for a in leaves)
        if key not in seen:
            seen[key] = len(first)
            first.append(p)
        back.append(seen[key])
    return first, np.asarray(back, dtype=int)


def _halving_parts(
    points: Points, cfg: EnsembleConfig, sch: Scheme, law: Noise | None, meter: Meter
) -> tuple[StepPart, ...]:
    paths = min(cfg.sampling.paths, BIAS_PATHS)
    small = cfg.replace(
        sampling=cfg.sampling.replace(paths=paths), method=cfg.method.replace(estimator="plain")
    )
    first, back = _distinct(points)
    points, rates = points.take(first), []
    for f in HALVINGS:
        # each level's own estimate (the Floquet form's exponent where it holds): a linear
        # slope would carry the window's oscillation, whose frequencies move with the step
        level = small.replace(grid=cfg.grid.finer(f))
        found = PlainRun(level, points).run(points, sch, law, meter, False)
        rates.append([x.estimate.growth_rate for x in found])
    bias = richardson_bias(np.array(rates), sch.weak_order)[back]
    how = (
        f"step halving at gamma = 0: {paths}-path runs on the same phases at "
        f"dt = {cfg.grid.dt:g}, dt/2 and dt/4, Richardson at weak order {sch.weak_order:g}"
    )
    return tuple(StepPart(float(b), how) for b in bias)


def step_parts(
    points: Points, cfg: EnsembleConfig, sch: Scheme, law: Noise | None, meter: Meter
) -> tuple[StepPart, ...]:
    """Each point's step part (module docstring); the points share ``sch`` and ``law``, not
    always gamma (a scheme may run both), so the points at gamma = 0 are measured apart."""
    if sch.noise_dim != 0 and sch.eval_fraction is None:
        how = f"not measured: scheme {sch.name!r} has no exact discrete rate (no closed recursion)"
        return tuple(StepPart(0.0, how) for _ in range(len(points)))
    flat = points.gamma == 0.0
    out: list[StepPart | None] = [None] * len(points)
    for sel, measure in ((flat, _halving_parts), (~flat, _recursion_parts)):
        idx = [int(k) for k in np.flatnonzero(sel)]
        if idx:
            for k, part in zip(idx, measure(points.take(idx), cfg, sch, law, meter), strict=True):
                out[k] = part
    return tuple(p for p in out if p is not None)
