"""The step's part of each interval's error budget: the time step's bias, measured per point
before its paths run (docs/estimators.md, "The error budget").

The ensemble estimates its discrete scheme's growth rate, not the equation's: the difference,
``r_h - Lambda``, is the step's bias, and more paths do not shrink it. It is measured without
sampling wherever the scheme allows:

- gamma > 0, a scheme with an exact discrete rate (every scheme that carries the exact phase:
  the default rotor and split steps of eq. (8) and of any system, ``strang``, ``euler``): the
  scheme's own second-moment recursion (:func:`sdesim.discrete.recursion_rates`) at ``h``,
  ``h / 2`` and ``h / 4``, Richardson's estimate with ``p`` the scheme's weak order
  (:func:`richardson_bias`). No random numbers enter: it is the bias of the very step and noise law
  the paths use, to the recursion's rounding.
- gamma = 0 (no noise): the same estimate from three short plain runs on the same phases at
  ``h``, ``h / 2`` and ``h / 4`` (:data:`BIAS_PATHS` paths; common phases cancel the rest), since the
  recursion's truncation can hold spurious modes without phase noise (docs/hierarchy.md).
- Milstein (its state leaves the unit circle: no closed recursion): not measured, and the
  budget says so.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sdesim.driver.config import EnsembleConfig
from sdesim.driver.loops import Meter, PlainSums, run_chunks
from sdesim.driver.points import Points
from sdesim.estimators import GrowthRateEstimate
from sdesim.noise import Noise
from sdesim.schemes import Scheme
from sdesim.slopes import harmonics, least_squares_slope, window_mask

__all__ = [
    "StepPart", "step_parts", "with_step", "richardson_bias", "BIAS_PATHS", "RECURSION_MODES",
    "HALVINGS",
]  # fmt: skip

#: Paths of the two short runs that measure the step's bias at gamma = 0.
BIAS_PATHS = 64
#: Fourier modes of the recursion behind the step part (as :func:`sdesim.scheme_growth_rate`'s
#: default; the two steps' truncations share their error, which the difference cancels).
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
    points: Points, cfg: EnsembleConfig, sch: Scheme, law: Noise | None
) -> tuple[StepPart, ...]:
    from sdesim.discrete import recursion_rates

    n = 2 if points.structure is None else points.structure.n
    rates = [
        recursion_rates(sch, law, points.params, n, f * cfg.dt, RECURSION_MODES) for f in HALVINGS
    ]
    bias = richardson_bias(np.array(rates), sch.weak_order)
    how = (
        f"Richardson on the scheme's exact discrete rates at dt = {cfg.dt:g}, dt/2 and dt/4 "
        f"(weak order {sch.weak_order:g}; its own second-moment recursion, no sampling)"
    )
    return tuple(StepPart(float(b), how) for b in bias)


def _halving_parts(
    points: Points, cfg: EnsembleConfig, sch: Scheme, meter: Meter
) -> tuple[StepPart, ...]:
    small = cfg.replace(paths=min(cfg.paths, BIAS_PATHS), estimator="plain")
    rates = []
    for f in HALVINGS:
        level = small.replace(dt=f * cfg.dt, steps_per_save=round(cfg.steps_per_save / f))
        rates.append(_window_slopes(points, level, sch, meter))
    bias = richardson_bias(np.array(rates), sch.weak_order)
    how = (
        f"step halving at gamma = 0: {small.paths}-path runs on the same phases at "
        f"dt = {cfg.dt:g}, dt/2 and dt/4, Richardson at weak order {sch.weak_order:g}"
    )
    return tuple(StepPart(float(b), how) for b in bias)


def _window_slopes(points: Points, cfg: EnsembleConfig, sch: Scheme, meter: Meter) -> np.ndarray:
    """Each point's slope of ``log E[Q]`` over the window with Omega's harmonics regressed
    out: one linear operator for every step, so that the steps' difference is the curves'
    difference alone (the fit's own error, common to the steps, cancels in it), at the cost of
    a least-squares solve rather than the estimators' nonlinear fits."""
    acc = PlainSums(cfg, points.log_q0(cfg.x0))
    stats, counts = run_chunks(acc, points, cfg, sch, None, meter, progress=False)
    mask, full = window_mask(cfg.times, cfg.window), counts > 0
    out = []
    for p in range(len(points)):
        mean = np.logaddexp.reduce(stats[p][full, :, 0], axis=0)
        out.append(least_squares_slope(cfg.times, mean, mask, harmonics(points.Omega[p], 0.0)))
    return np.array(out, dtype=float)


def step_parts(
    points: Points, cfg: EnsembleConfig, sch: Scheme, law: Noise | None, meter: Meter
) -> tuple[StepPart, ...]:
    """Each point's step part (module docstring); the points share ``sch`` and ``law``."""
    if sch.noise_dim == 0:
        return _halving_parts(points, cfg, sch, meter)
    if sch.eval_fraction is None:
        how = f"not measured: scheme {sch.name!r} has no exact discrete rate (no closed recursion)"
        return tuple(StepPart(0.0, how) for _ in range(len(points)))
    return _recursion_parts(points, cfg, sch, law)
