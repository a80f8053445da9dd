"""Fragility curves (docs/bridge.md, fragility): the probability that a crowd of N random
walkers drives the mode's peak lateral acceleration past each comfort class's limit, over a
grid of N, with exact 95 % intervals.

Per crowd size, ``crowds`` random crowds (:func:`analytic.bridge.fragility.draw_crowds`: the
walkers' positions, masses, gaits and damping from the file's laws) each run once from rest
for ``t_end_s`` (:func:`sdesim.bridge.fragility_paths.peak_accelerations`: the synchrony model
with the walkers' damping, on the driver's engine); the share of crowds whose peak exceeds a
limit is the probability, its interval Clopper-Pearson's.  The crowds of one size are
independent of every other size's (a seed each), so the curves' points are independent.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from analytic.bridge import BridgeFile
from analytic.bridge.fragility import (
    FragilityInputs,
    clopper_pearson,
    comfort_limits,
    draw_crowds,
    read_fragility,
)
from analytic.bridge.models import (
    critical_pedestrians_by_model,
    synchrony_damped_critical_pedestrians,
)
from analytic.bridge.onsets import observed_onsets
from sdesim.bridge.fragility_paths import peak_accelerations

__all__ = [
    "GRID_POINTS",
    "GRID_REACH",
    "Fragility",
    "crowds_to_pass",
    "default_grid",
    "fragility_curves",
]

#: Crowd sizes of the default grid.
GRID_POINTS = 20
#: The default grid runs to this multiple of the largest critical crowd any model predicts
#: (and of an observed onset): past every model's, the most pessimistic's by far.
GRID_REACH = 1.25


def default_grid(critical: list[float], points: int = GRID_POINTS) -> tuple[int, ...]:
    """``points`` crowd sizes evenly from top / points to top, top = :data:`GRID_REACH` times
    the largest finite crowd of ``critical`` (the models' critical crowds, an observed onset)."""
    finite = [c for c in critical if math.isfinite(c) and c > 0]
    top = GRID_REACH * (max(finite) if finite else 100.0)
    grid = np.unique(np.round(np.linspace(top / points, top, points)).astype(int))
    return tuple(int(n) for n in grid if n >= 1)


def crowds_to_pass(
    bf: BridgeFile, mode: str | None, by: dict[str, float] | None = None
) -> list[float]:
    """The crowds :func:`default_grid` must run past on mode ``mode`` (None: the first):
    each model's critical crowd (``by``, where already computed) and the mode's observed
    onset, if the file records one."""
    b = bf.mode(mode)
    if by is None:
        by = critical_pedestrians_by_model(b, bf.synchrony)
    onset = observed_onsets(bf.path, bf.data).get(b.mode)
    return [v for v in by.values() if not math.isnan(v)] + ([onset.unstable] if onset else [])


@dataclass(frozen=True)
class Fragility:
    """Fragility curves of one mode.

    Attributes
    ----------
    mode : str
    pedestrians : tuple of int
        The crowd sizes.
    limits : tuple of (name, limit [m/s^2], source)
        The comfort classes' limits.
    exceedances : ndarray, shape (len(limits), len(pedestrians))
        Crowds whose peak passed each limit.
    peaks : ndarray, shape (len(pedestrians), crowds)
        Each crowd's peak lateral acceleration [m/s^2] (capped near 8 m/s^2).
    inputs : FragilityInputs
    walkers : dict
        The walkers' distributions with their sources (the JSON's ``walkers``).
    critical_pedestrians_theory : float
        The model's closed-form critical crowd (eq. S2 of analytic.bridge.models).
    runtime_s : float
    """

    mode: str
    pedestrians: tuple[int, ...]
    limits: tuple[tuple[str, float, str], ...]
    exceedances: np.ndarray
    peaks: np.ndarray = field(repr=False)
    inputs: FragilityInputs = field(repr=False)
    walkers: dict[str, Any] = field(default_factory=dict, repr=False)
    critical_pedestrians_theory: float = math.nan
    runtime_s: float = 0.0

    @property
    def crowds(self) -> int:
        return self.inputs.crowds

    def probability(self, i: int) -> np.ndarray:
        """P(peak > limit ``i`` | N) at each crowd size."""
        return self.exceedances[i] / self.crowds

    def ci95(self, i: int) -> list[tuple[float, float]]:
        return [clopper_pearson(int(k), self.crowds) for k in self.exceedances[i]]

    def as_dict(self) -> dict[str, Any]:
        """The JSON ``fragility``."""
        n = self.critical_pedestrians_theory
        q = np.percentile(self.peaks, [5, 50, 95], axis=1)
        return {
            "mode": self.mode,
            "pedestrians": list(self.pedestrians),
            "classes": [
                {
                    "name": name,
                    "limit_m_s2": limit,
                    "source": source,
                    "probability": [float(p) for p in self.probability(i)],
                    "ci95": [list(c) for c in self.ci95(i)],
                    "exceedances": [int(k) for k in self.exceedances[i]],
                }
                for i, (name, limit, source) in enumerate(self.limits)
            ],
            "walkers": self.walkers,
            "model": "the synchrony model with the walkers' damping (docs/bridge.md)",
            "critical_pedestrians_theory": n if math.isfinite(n) else None,
            "peak_acceleration_m_s2_percentiles": {
                "5": q[0].tolist(),
                "50": q[1].tolist(),
                "95": q[2].tolist(),
            },
            "crowds": self.crowds,
            "t_end_s": self.inputs.t_end_s,
            "dt_s": self.inputs.dt_s,
            "seed": self.inputs.seed,
            "runtime_s": self.runtime_s,
        }

    def crossing(self, i: int, level: float = 0.5) -> float | None:
        """The crowd at which P(peak > limit ``i``) first reaches ``level`` (linear between
        sizes; None if it never does)."""
        p, n = self.probability(i), np.asarray(self.pedestrians, float)
        up = np.nonzero(p >= level)[0]
        if up.size == 0:
            return None
        j = int(up[0])
        if j == 0:
            return float(n[0])
        return float(n[j - 1] + (n[j] - n[j - 1]) * (level - p[j - 1]) / (p[j] - p[j - 1]))

    def format(self) -> str:
        parts = []
        for i, (name, limit, _) in enumerate(self.limits):
            at = self.crossing(i)
            where = "never within the grid" if at is None else f"at {at:.0f} walkers"
            parts.append(f"P(a > {limit:g} m/s^2, worse than {name}) reaches 1/2 {where}")
        n = self.critical_pedestrians_theory
        theory = f"{n:.0f}" if math.isfinite(n) else "none"
        return (
            f"fragility of {self.mode!r} ({self.crowds} random crowds a size, "
            f"{len(self.pedestrians)} sizes {self.pedestrians[0]}-{self.pedestrians[-1]}, "
            f"{self.inputs.t_end_s:g} s each; closed-form critical crowd {theory}; "
            f"{self.runtime_s:.0f} s): " + "; ".join(parts)
        )


def _walkers_record(bf: BridgeFile, mode: str, inputs: FragilityInputs) -> dict[str, Any]:
    """The walkers' distributions the runs drew from, each with its source."""
    b = bf.mode(mode)
    src = {**bf.sources, **inputs.sources}
    laws = b.walkers.as_dict()
    k_src = src.get("crowd.pedestrian_k_n_s_m", "")
    return {
        **{k: v for k, v in laws.items() if k != "margin_m"},
        "position": {"law": "uniform on the span", "source": src.get("fragility.position", "")},
        "damping": {
            "walker_model": b.walker_model,
            "pedestrian_k_n_s_m": b.pedestrian_k,
            "pedestrian_k_sd_n_s_m": inputs.k_sd_n_s_m,
            "source": k_src if b.walker_model == "constant-k" else "Macdonald 2009 per walker",
        },
        "synchrony": {
            **inputs.law_as_dict(),
            "sources": {k: v for k, v in src.items() if k.startswith(("synchrony.", "fragility."))},
        },
    }


def _theory(bf: BridgeFile, mode: str, inputs: FragilityInputs) -> float:
    return synchrony_damped_critical_pedestrians(bf.mode(mode).crowd_mode(), inputs)


def fragility_curves(
    bf: BridgeFile,
    mode: str | None = None,
    *,
    pedestrians: Any = None,
    critical: list[float] | None = None,
    progress: bool = False,
    dtype: str = "float64",
    devices: Any = None,
    on_size: Callable[[int], None] | None = None,
) -> Fragility:
    """The fragility curves of mode ``mode`` (None: the first) of the bridge file ``bf``
    (module docstring).  The crowd sizes: ``pedestrians``, else the file's
    ``[fragility] pedestrians``, else :func:`default_grid` over ``critical`` (the models'
    critical crowds).  ``progress`` shows a bar (stderr) over the crowd sizes."""
    from tqdm.auto import tqdm

    inputs = read_fragility(bf, mode)
    b = bf.mode(mode)
    theory = _theory(bf, b.mode, inputs)
    grid = pedestrians if pedestrians is not None else inputs.pedestrians
    if grid is None:
        grid = default_grid([*(critical or []), theory])
    grid = tuple(int(n) for n in grid)
    limits = comfort_limits()
    started = time.perf_counter()
    peaks = []
    for k, n in enumerate(tqdm(grid, desc="sdesim fragility", disable=not progress, leave=False)):
        rng = np.random.default_rng([inputs.seed, k])
        crowds = draw_crowds(b, inputs, n, rng)
        peak, _ = peak_accelerations(
            crowds,
            t_end_s=inputs.t_end_s,
            dt_s=inputs.dt_s,
            alpha_rad=inputs.alpha_rad,
            gamma=inputs.gamma,
            seed=inputs.seed + k,
            dtype=dtype,
            devices=devices,
        )
        peaks.append(peak)
        if on_size is not None:
            on_size(n)
    peaks_arr = np.stack(peaks)
    exceed = np.array([(peaks_arr > lim).sum(axis=1) for _, lim, _ in limits])
    return Fragility(
        mode=b.mode,
        pedestrians=grid,
        limits=limits,
        exceedances=exceed,
        peaks=peaks_arr,
        inputs=inputs,
        walkers=_walkers_record(bf, b.mode, inputs),
        critical_pedestrians_theory=theory,
        runtime_s=time.perf_counter() - started,
    )
