"""Fragility curves (docs/bridge.md, fragility): the probability that a crowd of N random
walkers drives the mode's peak lateral acceleration past each comfort class's limit, over an
adaptive grid of N, with exact 95 % intervals, a lognormal fit per class with bootstrap
intervals, and an epistemic band over the estimated inputs.

Per crowd size, random crowds (:func:`analytic.bridge.fragility.draw_crowds`: the walkers'
positions, masses, gaits and damping from the file's laws, the damping law the ``model``'s,
:func:`analytic.bridge.fragility.fragility_model`) each run once from rest for ``t_end_s``
(:func:`sdesim.bridge.fragility_paths.peak_accelerations`: the synchrony model with the
walkers' damping, on the driver's engine); the share of crowds whose peak exceeds a limit is
the probability, its interval Clopper-Pearson's.  The sizes and how many crowds each gets are
:mod:`sdesim.bridge.fragility_grid`'s (a coarse pass, then the transitions; a size stops once
settled); the crowds of one size are independent of every other size's (a seed each).

Each class's counts are fitted with P = Phi(ln(N / theta) / beta)
(:mod:`analytic.bridge.lognormal`); the epistemic band refits the curves at
:data:`EPISTEMIC_SAMPLES` draws of the estimated inputs over their sensitivity ranges, with
:data:`EPISTEMIC_CROWDS` crowds a size, and is reported apart from the bootstrap's band.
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
    MODEL_LAWS,
    FragilityInputs,
    clopper_pearson,
    comfort_limits,
    fragility_model,
    read_fragility,
)
from analytic.bridge.lognormal import REPLICATES, EpistemicBand, LognormalFit, lognormal_fit
from analytic.bridge.models import (
    critical_pedestrians_by_model,
    synchrony_damped_critical_pedestrians,
)
from analytic.bridge.onsets import observed_onsets
from analytic.bridge.site import Bridge
from sdesim.bridge.fragility_grid import (
    COARSE_CROWDS,
    Runner,
    coarse_sizes,
    epistemic_fits,
    exceedances,
    fine_sizes,
    medians,
)

__all__ = [
    "EPISTEMIC_CROWDS",
    "EPISTEMIC_SAMPLES",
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
#: Draws of the estimated inputs for the epistemic band: 8 Latin-hypercube draws put one in
#: each eighth of every input's range, and cost 8 fine passes of 16 crowds (about as much as
#: the main run); their range covers 7/9 of an input's spread on average.
EPISTEMIC_SAMPLES = 8
#: Crowds a size at each input draw: 16 put a fit's median within some 5 % (its sampling
#: spread with 4-6 informative sizes), a tenth of what the inputs' ranges move it.
EPISTEMIC_CROWDS = 16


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
        Each crowd's peak lateral acceleration [m/s^2], frozen past ``cap_m_s2``; NaN past a
        size's ``trials`` (a size stopped once settled).
    inputs : FragilityInputs
    walkers : dict
        The walkers' distributions with their sources (the JSON's ``walkers``).
    critical_pedestrians_theory : float
        The model's closed-form critical crowd (eq. S2 of analytic.bridge.models, the
        walkers' damping the model's).
    runtime_s : float
    model_key : str
        The model of :data:`analytic.bridge.models.MODELS` whose damping law the walkers carry.
    trials : ndarray of int, shape (len(pedestrians),)
        Crowds run at each size.
    fits : tuple of LognormalFit
        Each class's lognormal fit (:mod:`analytic.bridge.lognormal`).
    epistemic : tuple of EpistemicBand
        Each class's fit over draws of the estimated inputs (empty: not run).
    grid : dict
        How the sizes were chosen (the JSON's ``grid``).
    cap_m_s2 : float
        The peak past which a crowd is frozen (beyond the linear range).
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
    model_key: str = "synchrony_damped"
    trials: np.ndarray = field(default_factory=lambda: np.zeros(0, int), repr=False)
    fits: tuple[LognormalFit, ...] = ()
    epistemic: tuple[EpistemicBand, ...] = ()
    grid: dict[str, Any] = field(default_factory=dict, repr=False)
    cap_m_s2: float = math.inf

    @property
    def crowds(self) -> int:
        """The most crowds a size ran (the file's ``crowds``)."""
        return self.inputs.crowds

    @property
    def model(self) -> str:
        """The model in words: the synchrony forcing and the model's damping law."""
        law = MODEL_LAWS[self.model_key]
        return f"the synchrony model's walkers with {law} ({self.model_key}; docs/bridge.md)"

    def probability(self, i: int) -> np.ndarray:
        """P(peak > limit ``i`` | N) at each crowd size."""
        return self.exceedances[i] / self.trials

    def ci95(self, i: int) -> list[tuple[float, float]]:
        return [
            clopper_pearson(int(k), int(m))
            for k, m in zip(self.exceedances[i], self.trials, strict=True)
        ]

    def _class(self, i: int) -> dict[str, Any]:
        name, limit, source = self.limits[i]
        out = {
            "name": name,
            "limit_m_s2": limit,
            "source": source,
            "probability": [float(p) for p in self.probability(i)],
            "ci95": [list(c) for c in self.ci95(i)],
            "exceedances": [int(k) for k in self.exceedances[i]],
        }
        if self.fits:
            out["lognormal"] = self.fits[i].as_dict()
        if self.epistemic:
            out["epistemic"] = self.epistemic[i].as_dict()
        return out

    def as_dict(self) -> dict[str, Any]:
        """The JSON ``fragility``."""
        n = self.critical_pedestrians_theory
        q = np.nanpercentile(self.peaks, [5, 50, 95], axis=1)
        return {
            "mode": self.mode,
            "pedestrians": list(self.pedestrians),
            "trials": [int(m) for m in self.trials],
            "classes": [self._class(i) for i in range(len(self.limits))],
            "walkers": self.walkers,
            "model": self.model,
            "model_key": self.model_key,
            "critical_pedestrians_theory": n if math.isfinite(n) else None,
            "peak_acceleration_m_s2_percentiles": {
                "5": q[0].tolist(),
                "50": q[1].tolist(),
                "95": q[2].tolist(),
            },
            "peak_cap_m_s2": self.cap_m_s2 if math.isfinite(self.cap_m_s2) else None,
            "grid": self.grid,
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

    def table(self) -> list[str]:
        """The lognormal fit per class: theta, beta, N at 5 % and 50 %, each with its
        sampling (bootstrap 95 %) and epistemic (range over input draws) band."""

        def band(v: tuple[float, float], f: str) -> str:
            return "-" if not all(map(math.isfinite, v)) else f"{v[0]:{f}}-{v[1]:{f}}"

        heads = ("theta", "beta", "N(5 %)", "N(50 %)")
        rows = ["  class  " + "".join(f"{h + ' [sampling; inputs]':<28}" for h in heads).rstrip()]
        for i, (name, _, _) in enumerate(self.limits):
            f = self.fits[i]
            tag = name.split("(")[-1].rstrip(")")
            if not f.fitted:
                rows.append(f"  {tag:<5}  {f.reason}")
                continue
            e = self.epistemic[i] if self.epistemic else None

            def cell(v: float, ci: tuple[float, float], ep: Any, fmt: str) -> str:
                epi = "not run" if ep is None else band(ep, fmt)
                return f"{v:{fmt}} [{band(ci, fmt)}; {epi}]"

            rows.append(
                f"  {tag:<5}  "
                + "".join(
                    f"{c:<28}"
                    for c in [
                        cell(f.theta, f.theta_ci95, e and e.theta_range, ".0f"),
                        cell(f.beta, f.beta_ci95, e and e.beta_range, ".2f"),
                        cell(f.n_5pct, f.n_5pct_ci95, e and e.n_5pct_range, ".0f"),
                        cell(f.n_50pct, f.n_50pct_ci95, e and e.n_50pct_range, ".0f"),
                    ]
                ).rstrip()
            )
        return rows

    def format(self) -> str:
        parts = []
        for i, (name, limit, _) in enumerate(self.limits):
            at = self.crossing(i)
            where = "never within the grid" if at is None else f"at {at:.0f} walkers"
            parts.append(f"P(a > {limit:g} m/s^2, worse than {name}) reaches 1/2 {where}")
        n = self.critical_pedestrians_theory
        theory = f"{n:.0f}" if math.isfinite(n) else "none"
        head = (
            f"fragility of {self.mode!r} under {self.model} ({int(self.trials.sum())} random "
            f"crowds over {len(self.pedestrians)} sizes {self.pedestrians[0]}-"
            f"{self.pedestrians[-1]}, at most {self.crowds} a size, {self.inputs.t_end_s:g} s "
            f"each; closed-form critical crowd {theory}; {self.runtime_s:.0f} s): "
            + "; ".join(parts)
        )
        if not self.fits:
            return head
        epi = self.epistemic[0] if self.epistemic else None
        note = (
            f"lognormal fit P = Phi(ln(N/theta)/beta) per class, sampling band: bootstrap 95 % "
            f"({self.fits[0].replicates} replicates); inputs band: range over "
            + (f"{epi.samples} draws of {len(epi.inputs)} estimated inputs" if epi else "none")
        )
        return "\n".join([head, note, *self.table()])


def _walkers_record(bf: BridgeFile, b: Bridge, inputs: FragilityInputs) -> dict[str, Any]:
    """The walkers' distributions the runs drew from (on the model's mode ``b``), each with
    its source."""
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
            "absolute_share": b.walkers.absolute_share,
            "source": k_src if b.walker_model == "constant-k" else "Macdonald 2009 per walker",
        },
        "synchrony": {
            **inputs.law_as_dict(),
            "sources": {k: v for k, v in src.items() if k.startswith(("synchrony.", "fragility."))},
        },
    }


def _adaptive(
    run: Runner, top: float, on_size: Callable[[int], None] | None
) -> tuple[tuple[int, ...], list[np.ndarray], dict[str, Any]]:
    """The coarse pass, then the fine pass over the transitions
    (:mod:`sdesim.bridge.fragility_grid`); a size in both keeps the crowds of both."""
    coarse = coarse_sizes(top)
    cp = run.sizes(coarse, COARSE_CROWDS, tag=0, first=COARSE_CROWDS, on_size=on_size)
    m = medians(coarse, exceedances(cp, run.limits) / COARSE_CROWDS)
    fine = fine_sizes(m, top)
    fp = run.sizes(fine, run.inputs.crowds, tag=1, on_size=on_size)
    by: dict[int, list[np.ndarray]] = {}
    for n, p in [*zip(coarse, cp, strict=True), *zip(fine, fp, strict=True)]:
        by.setdefault(n, []).append(p)
    sizes = tuple(sorted(by))
    grid = {
        "rule": "adaptive: a coarse pass locates each class's median, a fine pass spans "
        "0.2-2 times the most demanding class's median (docs/bridge.md, fragility)",
        "coarse": list(coarse),
        "coarse_crowds": COARSE_CROWDS,
        "coarse_medians": [float(v) if math.isfinite(v) else None for v in m],
        "fine": list(fine),
    }
    return sizes, [np.concatenate(by[n]) for n in sizes], grid


def fragility_curves(
    bf: BridgeFile,
    mode: str | None = None,
    *,
    model: str = "synchrony_damped",
    pedestrians: Any = None,
    critical: list[float] | None = None,
    progress: bool = False,
    dtype: str = "float64",
    devices: Any = None,
    on_size: Callable[[int], None] | None = None,
    epistemic: int = EPISTEMIC_SAMPLES,
    replicates: int = REPLICATES,
) -> Fragility:
    """The fragility curves of mode ``mode`` (None: the first) of the bridge file ``bf``
    (module docstring), the walkers' damping law ``model``'s (one of
    :data:`analytic.bridge.models.MODELS`).  The crowd sizes: ``pedestrians``, else the
    file's ``[fragility] pedestrians``, else the adaptive grid up to :data:`GRID_REACH` times
    the largest of ``critical`` (the models' critical crowds) and the closed form.
    ``epistemic`` input draws for the epistemic band (0: none); ``replicates`` bootstrap
    replicates; ``progress`` shows a bar (stderr) over the crowd sizes."""
    from tqdm.auto import tqdm

    b, inputs = fragility_model(bf.mode(mode), read_fragility(bf, mode), model)
    theory = synchrony_damped_critical_pedestrians(b.crowd_mode(), inputs)
    limits = comfort_limits()
    started = time.perf_counter()
    run = Runner(b, inputs, tuple(lim for _, lim, _ in limits), dtype, devices)
    bar = tqdm(desc="sdesim fragility", disable=not progress, leave=False, unit="size")

    def done(n: int) -> None:
        bar.update()
        if on_size is not None:
            on_size(n)

    grid = pedestrians if pedestrians is not None else inputs.pedestrians
    if grid is None:
        finite = [c for c in [*(critical or []), theory] if math.isfinite(c) and c > 0]
        sizes, peaks, record = _adaptive(run, GRID_REACH * max(finite, default=80.0), done)
        fine = tuple(record["fine"])
    else:
        sizes = fine = tuple(int(n) for n in grid)
        peaks = run.sizes(sizes, inputs.crowds, tag=1, on_size=done)
        record = {"rule": "the sizes given", "fine": list(sizes)}
    trials = np.array([p.size for p in peaks])
    exceed = exceedances(peaks, run.limits)
    fits = tuple(
        lognormal_fit(sizes, k, trials, replicates=replicates, seed=inputs.seed) for k in exceed
    )
    band: tuple[EpistemicBand, ...] = ()
    if epistemic:
        band = epistemic_fits(
            bf, b.mode, model, fine, samples=epistemic, limits=run.limits, dtype=dtype,
            crowds=min(EPISTEMIC_CROWDS, inputs.crowds), devices=devices,
        )  # fmt: skip
    bar.close()
    table = np.full((len(sizes), int(trials.max())), np.nan)
    for j, p in enumerate(peaks):
        table[j, : p.size] = p
    return Fragility(
        mode=b.mode,
        pedestrians=sizes,
        limits=limits,
        exceedances=exceed,
        peaks=table,
        inputs=inputs,
        walkers=_walkers_record(bf, b, inputs),
        critical_pedestrians_theory=theory,
        runtime_s=time.perf_counter() - started,
        model_key=model,
        trials=trials,
        fits=fits,
        epistemic=band,
        grid=record,
        cap_m_s2=run.cap,
    )
