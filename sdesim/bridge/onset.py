"""The onset of synchrony in a crowd sweep of the synchrony model (docs/bridge.md): the least
crowd whose late-time order parameter rises above the incoherent crowd's by a threshold.

The statistic per path is the late-time order parameter |<e^{i Theta}>| (the last third of
the run) minus the incoherent crowd's sqrt(pi / (4 N)); per crowd it is averaged over paths,
and the onset is where these means first rise through the threshold, linearly between crowds.

Its 95% interval (:func:`onset_interval`) is a percentile bootstrap over paths: each crowd's
paths are resampled on their own (the crowds are independent runs), the crossing is recomputed
from the resampled means, and the 2.5 % and 97.5 % points of those crossings are the interval.
The resampled deviations are scaled by sqrt(p / (p - 1)) t_{p-1} / z (p paths a crowd), so that
each crowd's bootstrap spread is its mean's t interval: without it the interval undercovers
with 16 paths (tests/sdesim/bridge/test_onset.py measures both on a sweep of known onset).  The interval is for the crossing of the sweep's mean curve (interpolated linearly
between its crowds), the estimand of the point estimate; an end beyond the sweep is infinite.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from analytic._validate import ParameterError, check_int
from sdesim.bridge.synchrony import SynchronyModel, critical_pedestrians_theory
from sdesim.bridge.synchrony_paths import CrowdRun, simulate_crowds

__all__ = [
    "RESAMPLES",
    "CrowdSweep",
    "crossings",
    "crowd_sweep",
    "late_excess",
    "onset_interval",
]


@dataclass(frozen=True)
class CrowdSweep:
    """A crowd sweep of eq. (1) and the onset it shows.

    Attributes
    ----------
    pedestrians : tuple of int
        The crowds simulated.
    excess, excess_ci95 : tuple
        Per crowd, the late-time order parameter's mean over paths above the incoherent
        level, and its pointwise 95% t interval.
    threshold : float
        The level whose first crossing (linear between crowds) is the onset.
    onset, onset_ci95 : float or None, (float, float) or None
        The simulated onset [walkers] and its 95% interval (:func:`onset_interval`; an end
        beyond the sweep is infinite; None when every resample stays on one side).
    theory : float
        The closed form N_c (:func:`~sdesim.bridge.synchrony.critical_pedestrians_theory`).
    paths, t_end_s, runtime_s : int, float, float
        Paths per crowd, the run's length [s], the sweep's wall time [s].
    runs : list of CrowdRun
        The paths themselves.
    mode : str
        The bridge mode it ran on.
    """

    pedestrians: tuple[int, ...]
    excess: tuple[float, ...]
    excess_ci95: tuple[tuple[float, float], ...]
    threshold: float
    onset: float | None
    onset_ci95: tuple[float, float] | None
    theory: float
    paths: int
    t_end_s: float
    runtime_s: float
    runs: list[CrowdRun] = field(default_factory=list, repr=False)
    mode: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {
            "critical_pedestrians_theory": self.theory,
            "critical_pedestrians_simulated": self.onset,
            "ci95": None if self.onset_ci95 is None else list(self.onset_ci95),
            "pedestrians": list(self.pedestrians),
            "order_excess": list(self.excess),
            "order_excess_ci95": [list(c) for c in self.excess_ci95],
            "threshold": self.threshold,
            "paths": self.paths,
            "t_end_s": self.t_end_s,
            "runtime_s": self.runtime_s,
        }

    def format(self) -> str:
        """The closed form and the simulated onset, in words."""
        if self.onset is None:
            sim = "no onset in the sweep"
        elif self.onset_ci95 is None:
            sim = f"simulated onset {self.onset:.0f}"
        else:
            lo, hi = (
                f"{x:.0f}" if math.isfinite(x) else "beyond the sweep" for x in self.onset_ci95
            )
            sim = f"simulated onset {self.onset:.0f} (95% interval {lo} to {hi}, bootstrap)"
        return (
            f"synchrony (Strogatz et al. 2005): closed form {self.theory:.1f}; {sim}; "
            f"{self.paths} paths, T = {self.t_end_s:g} s, {self.runtime_s:.0f} s"
        )


#: Bootstrap resamples for the onset's interval: its ends move by about 1 % of its width from
#: one bootstrap seed to another at this count (the Monte Carlo error of a 2.5 % quantile).
RESAMPLES = 4000


def crossings(x: np.ndarray, y: np.ndarray, level: float) -> np.ndarray:
    """Where each row of ``y`` (shape ``(..., len(x))``) first rises through ``level``,
    linearly between the ``x``; -inf for a row already above it at ``x[0]`` that never crosses,
    +inf for a row that never rises above it."""
    x = np.asarray(x, dtype=float)
    up = (y[..., :-1] <= level) & (y[..., 1:] > level)
    i = np.argmax(up, axis=-1)
    y0 = np.take_along_axis(y, i[..., None], -1)[..., 0]
    y1 = np.take_along_axis(y, i[..., None] + 1, -1)[..., 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        at = x[i] + (x[i + 1] - x[i]) * (level - y0) / (y1 - y0)
    return np.where(up.any(axis=-1), at, np.where(y[..., 0] > level, -np.inf, np.inf))


def onset_interval(
    x: Any,
    late: np.ndarray,
    level: float,
    *,
    resamples: int = RESAMPLES,
    seed: int = 0,
    confidence: float = 0.95,
) -> tuple[float, float] | None:
    """The onset's percentile-bootstrap interval (module docstring) from ``late``, shape
    ``(crowds, paths)``: each path's statistic at each crowd ``x``.  Ends beyond the sweep are
    infinite; None when every resample stays on one side of ``level``."""
    from scipy import stats

    late = np.asarray(late, dtype=float)
    p = late.shape[1]
    mean = late.mean(axis=1)
    scale = math.sqrt(p / (p - 1)) * stats.t.ppf(0.5 + confidence / 2, p - 1)
    scale /= stats.norm.ppf(0.5 + confidence / 2)
    dev = (late - mean[:, None]) * scale
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, p, size=(resamples, *late.shape))
    boot = mean + np.take_along_axis(np.broadcast_to(dev, idx.shape), idx, axis=-1).mean(axis=-1)
    c = np.sort(crossings(np.asarray(x), boot, level))
    tail = (1 - confidence) / 2
    lo, hi = c[int(math.floor(tail * resamples))], c[int(math.ceil((1 - tail) * resamples)) - 1]
    if lo == hi and not math.isfinite(lo):
        return None
    return float(lo), float(hi)


def late_excess(run: CrowdRun) -> np.ndarray:
    """Per path, the mean order parameter over the run's last third minus the incoherent
    crowd's sqrt(pi / (4 N)) (the mean modulus of N uniform phasors, Rayleigh), shape (paths,)."""
    n = run.pedestrians
    tail = run.order[:, -max(1, run.order.shape[1] // 3) :]
    return np.asarray(tail.mean(axis=1) - math.sqrt(math.pi / (4 * n)))


def _sweep_crowds(m: SynchronyModel, pedestrians: Any) -> tuple[int, ...]:
    """The crowds of a sweep: as given (rising strictly), or 0.5-1.5 N_c in 11 crowds."""
    if pedestrians is None:
        nc = critical_pedestrians_theory(m)
        pedestrians = np.unique(np.round(nc * np.linspace(0.5, 1.5, 11)).astype(int))
    crowd = tuple(int(check_int("pedestrians", int(n), lo=1)) for n in np.atleast_1d(pedestrians))
    if list(crowd) != sorted(set(crowd)):
        raise ParameterError("pedestrians must rise strictly along the sweep")
    return crowd


def crowd_sweep(
    m: SynchronyModel,
    pedestrians: Any | None = None,
    *,
    paths: int = 32,
    t_end_s: float | None = None,
    dt_s: float | None = None,
    seed: int = 0,
    threshold: float = 0.1,
    progress: Callable[[str], None] | None = None,
) -> CrowdSweep:
    """Simulate eq. (1) over a crowd sweep (default 0.5-1.5 N_c, 11 crowds) and locate the
    onset of synchrony: where the late-time order parameter (:func:`late_excess`, averaged
    over paths) rises above the incoherent level by ``threshold``.

    ``t_end_s`` [s] (default 600) and ``dt_s`` [s] (default 0.02): the runs' length and step.
    One seed per crowd (``seed + k``); every crowd runs at the largest one's width
    (:func:`~sdesim.bridge.synchrony_paths.simulate_crowds`).
    """
    from scipy import stats

    t_end_s = 600.0 if t_end_s is None else t_end_s
    crowd = _sweep_crowds(m, pedestrians)
    t0 = time.perf_counter()
    # every crowd in one compiled program, at the largest crowd's width (the others padded
    # with walkers that neither push nor listen): one compilation for the whole sweep
    seeds = [seed + k for k in range(len(crowd))]
    runs = simulate_crowds(m, crowd, seeds=seeds, paths=paths, t_end_s=t_end_s, dt_s=dt_s)
    if progress is not None:
        progress(f"synchrony: {len(crowd)} crowds, {crowd[0]}-{crowd[-1]} walkers")
    late = np.stack([late_excess(r) for r in runs])  # (crowds, paths)
    ex = [float(v.mean()) for v in late]
    t = stats.t.ppf(0.975, max(1, paths - 1))
    half = [float(t * v.std(ddof=1) / math.sqrt(paths)) for v in late]
    ci = [(e - h, e + h) for e, h in zip(ex, half, strict=True)]
    first = float(crossings(np.asarray(crowd), np.asarray(ex), threshold))
    onset = first if math.isfinite(first) else None
    onset_ci = onset_interval(crowd, late, threshold, seed=seed)
    return CrowdSweep(
        crowd,
        tuple(ex),
        tuple(ci),
        threshold,
        onset,
        onset_ci,
        critical_pedestrians_theory(m),
        paths,
        float(t_end_s),
        time.perf_counter() - t0,
        runs,
    )
