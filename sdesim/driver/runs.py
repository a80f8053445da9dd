"""How an estimator spends its paths: the plain run and the cloning groups, behind one protocol.

A *run* (:class:`Run`) holds one estimator's paths for a set of points and grows look by look
(the loop is :func:`sdesim.driver.looks.run_looks`):

- ``estimator``: ``'plain'`` or ``'robust'``;
- ``paths``: the paths per point run so far (or asked for, before the next run);
- ``unit``: what a look's path count must be a multiple of (1, or a whole cloning group);
- ``grow(paths)``: ask for that many paths per point at the next run;
- ``select(keep)``: the run of the points ``keep`` alone, their statistics kept;
- ``run(points, scheme, law, meter, progress)``: run the paths not yet run and return each
  point's :class:`Found` at this look.

:func:`choose_estimator` is the ``auto`` rule (plain unless its tail diagnostic fails), shared
by :func:`sdesim.simulate` and :func:`sdesim.moment_spectrum` (the step's bias that the
intervals carry is :mod:`sdesim.driver.steps`').
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from analytic._validate import ParameterError
from sdesim.driver.config import EnsembleConfig
from sdesim.driver.loops import Meter, PlainSums, PopulationCurves, run_chunks
from sdesim.driver.points import Points
from sdesim.estimators import (
    GrowthRateEstimate,
    TailDiagnostics,
    cloning_estimate,
    harmonics,
    needs_robust,
    plain_estimate,
    tail_diagnostics,
    window_mask,
)
from sdesim.noise import Noise
from sdesim.schemes import Scheme

__all__ = [
    "Found",
    "Run",
    "PlainRun",
    "CloningRun",
    "choose_estimator",
    "can_clone",
    "variants",
    "SMALL_POPULATIONS_OFFSET",
]

#: Global path index where the small populations of the cloning groups start (the large ones
#: start at 0), so the two sizes see independent noise.
SMALL_POPULATIONS_OFFSET = 1 << 31


@dataclass(frozen=True)
class Found:
    """One point's estimate at one look, with what its result keeps.

    Attributes
    ----------
    estimate : the growth rate and its interval.
    diagnostics : the plain run's tail diagnostics at the window's end (``None`` for cloning).
    log_mean_q : shape ``(T,)``, the estimator's ``log E[Q](t)``.
    groups : shape ``(G, T)``, per batch (plain) or per cloning group (extrapolated) curves.
    """

    estimate: GrowthRateEstimate
    diagnostics: TailDiagnostics | None
    log_mean_q: np.ndarray
    groups: np.ndarray


class Run(Protocol):
    """What the look loop needs of an estimator's paths (the module docstring)."""

    estimator: str
    last_s: float  # wall time of the last run [s]

    @property
    def paths(self) -> int: ...

    @property
    def unit(self) -> int: ...

    def grow(self, paths: int) -> None: ...

    def select(self, keep: np.ndarray) -> Run: ...

    def run(
        self, points: Points, sch: Scheme, law: Noise | None, meter: Meter, progress: bool
    ) -> list[Found]: ...


def _frequencies(points: Points, k: int) -> tuple[float, ...]:
    return harmonics(float(points.Omega[k]), float(points.gamma[k]))


class PlainRun:
    """The plain estimator's paths for a set of points, grown look by look."""

    estimator = "plain"
    unit = 1  # looks at any number of paths

    def __init__(self, cfg: EnsembleConfig, points: Points):
        self.cfg, self.acc = cfg, PlainSums(cfg, points.log_q0(cfg.sampling.x0))
        self.last_s = 0.0

    @property
    def paths(self) -> int:
        return self.acc.total

    def grow(self, paths: int) -> None:
        self.acc.grow(paths)

    def select(self, keep: np.ndarray) -> PlainRun:
        out = object.__new__(PlainRun)
        out.cfg, out.acc, out.last_s = self.cfg, self.acc.select(keep), self.last_s
        return out

    def run(
        self, points: Points, sch: Scheme, law: Noise | None, meter: Meter, progress: bool
    ) -> list[Found]:
        cfg, started = self.cfg, time.perf_counter()
        stats, counts = run_chunks(self.acc, points, cfg, sch, law, meter, progress=progress)
        self.last_s = time.perf_counter() - started
        end = int(np.nonzero(window_mask(cfg.grid.times, cfg.method.window))[0][-1])
        trace = points.trace
        return [
            self._found(stats[p], counts, end, _frequencies(points, p), float(trace[p]))
            for p in range(len(points))
        ]

    def _found(
        self,
        stats: np.ndarray,
        counts: np.ndarray,
        end: int,
        freqs: tuple[float, ...],
        trace: float,
    ) -> Found:
        """One point's estimate from its per-batch statistics ``(B, T, 3)`` (``trace``: the
        point's ``tr A0``, :attr:`~sdesim.driver.points.Points.trace`)."""
        cfg = self.cfg
        log_sum = stats[:, :, 0]
        times, window = cfg.grid.times, cfg.method.window
        est = plain_estimate(times, log_sum, counts, window, freqs, trace=trace)
        tot = np.logaddexp.reduce(stats[:, end, :2], axis=0)
        diag = tail_diagnostics(tot[0], tot[1], float(stats[:, end, 2].max()), self.paths)
        with np.errstate(divide="ignore", invalid="ignore"):  # empty batches: -inf
            curves = (log_sum - np.log(counts)[:, None])[counts > 0]
        mean = np.logaddexp.reduce(log_sum[counts > 0], axis=0) - math.log(self.paths)
        return Found(est, diag, mean, curves)


class CloningRun:
    """The cloning groups of a set of points (:func:`sdesim.estimators.population_layout`):
    ``K`` populations of ``M = r m`` paths and ``K`` of ``m``, grown by whole groups; the
    paths are weighted by ``Q^power`` (``power = 1``: the mean-square rate)."""

    estimator = "robust"

    def __init__(self, cfg: EnsembleConfig, points: Points, power: float = 1.0):
        lay, log_q0 = cfg.layout, points.log_q0(cfg.sampling.x0)
        self.cfg, self.layout, self.last_s = cfg, lay, 0.0
        self.large = PopulationCurves(cfg, log_q0, lay.large, lay.groups, 0, power)
        self.small = PopulationCurves(
            cfg, log_q0, lay.small, lay.groups, SMALL_POPULATIONS_OFFSET, power
        )

    @property
    def per_group(self) -> int:
        return self.layout.large + self.layout.small

    @property
    def paths(self) -> int:
        return self.large.count * self.per_group

    @property
    def unit(self) -> int:
        """Looks fall on whole groups."""
        return self.per_group

    def grow(self, paths: int) -> None:
        self.large.grow(paths // self.per_group)
        self.small.grow(paths // self.per_group)

    def select(self, keep: np.ndarray) -> CloningRun:
        out = object.__new__(CloningRun)
        out.cfg, out.layout, out.last_s = self.cfg, self.layout, self.last_s
        out.large, out.small = self.large.select(keep), self.small.select(keep)
        return out

    def run(
        self, points: Points, sch: Scheme, law: Noise | None, meter: Meter, progress: bool
    ) -> list[Found]:
        cfg, r, started = self.cfg, self.layout.ratio, time.perf_counter()
        big = run_chunks(self.large, points, cfg, sch, law, meter, progress=progress)
        small = run_chunks(self.small, points, cfg, sch, law, meter, progress=progress)
        self.last_s = time.perf_counter() - started
        out = []
        for k in range(len(points)):
            est = cloning_estimate(
                cfg.grid.times,
                big[k],
                cfg.method.window,
                _frequencies(points, k),
                small=small[k],
                ratio=r,
            )
            curves = (r * big[k] - small[k]) / (r - 1)  # each group's extrapolated log E[Q]
            out.append(Found(est, None, curves.mean(axis=0), curves))
        return out


def can_clone(cfg: EnsembleConfig) -> bool:
    """Whether the paths can make the cloning groups (``auto`` keeps the plain estimate else)."""
    try:
        cfg.layout  # noqa: B018
    except ParameterError:
        return False
    return True


def choose_estimator(
    asked: str, diagnostics: TailDiagnostics | None, cfg: EnsembleConfig, exact_form: bool = False
) -> tuple[bool, str]:
    """Whether a point's rate comes from the cloning groups, and why (a sentence).

    ``asked`` is the estimator asked for: ``'robust'`` always clones, ``'plain'`` never;
    ``'auto'`` clones when the plain run's tail diagnostic fails
    (:func:`sdesim.estimators.needs_robust`) and the paths can make the cloning groups, unless
    ``exact_form``: the plain estimate fitted the Floquet form of ``E[Q]`` at gamma = 0
    (:mod:`sdesim.periodic_fit`), whose exponent is every phase's, so that any sample of
    phases has the rate exactly and the tail the diagnostic measures does not bias it.
    """
    if asked != "auto" or diagnostics is None:
        return asked == "robust", "requested"
    use, why = needs_robust(diagnostics)
    if use and exact_form:
        return False, why + "; the Floquet form of E[Q] held (exact for any phases): plain kept"
    if use and not can_clone(cfg):
        return False, why + "; too few paths for the cloning groups: plain kept"
    return use, why


def variants(points: Points, cfg: EnsembleConfig) -> dict[Any, list[int]]:
    """The points grouped by the (variant, noise law) that runs them, from the scheme and
    noise law ``cfg.method`` asks for: one program per group (``'default'`` runs gamma = 0 and
    gamma > 0 with different variants).  Eq. (8)'s points resolve with
    :func:`sdesim.schemes.resolve`, a system's with its shape's own."""
    from sdesim.schemes import resolve

    pick = resolve if points.structure is None else points.structure.resolve
    asked = cfg.method
    groups: dict[Any, list[int]] = {}
    for k, gamma in enumerate(points.gamma):
        groups.setdefault(pick(asked.scheme, asked.noise, float(gamma)), []).append(k)
    return groups
