"""Where the fragility curves' crowds are run (docs/bridge.md, fragility): an adaptive grid of
crowd sizes, a stopping rule per size, and the runs packed so that few programs compile.

1. A coarse pass, :data:`COARSE_POINTS` sizes from ``top / 25`` to ``top`` (:func:`coarse_sizes`) (``top`` the default grid's end: :data:`sdesim.bridge.fragility.GRID_REACH` times
   the largest critical crowd), :data:`COARSE_CROWDS` crowds each, locates each class's median
   crowd m (the share past its limit reaching 1/2, interpolated in ln N).
2. A fine pass, :data:`FINE_POINTS` sizes a constant factor apart over
   [:data:`TRANSITION`\\ [0] m_1, max(:data:`TRANSITION`\\ [1] m_1, 1.25 m_last)], m_1 the
   median of the most demanding class (the lowest limit) and m_last the least demanding's:
   the curves' transitions, where a lognormal fit takes its information.
3. Each size runs :data:`FIRST_BATCH` crowds first and stops there if every class is settled
   (:func:`settled`), else runs up to the file's ``crowds``.

The crowds of a size are drawn from a generator seeded by (seed, pass, size, batch), so the
numbers follow from the seed and the sizes alone.  The runs of a pass are grouped by their
padded walker count (:func:`sdesim.bridge.fragility_paths.padded_walkers`) and each group is
one call, the crowds of one size contiguous (a block of them stops as one,
:mod:`sdesim.bridge.fragility_paths`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._validate import ParameterError
from analytic.bridge.fragility import (
    Crowds,
    FragilityInputs,
    draw_crowds,
    fragility_model,
    input_samples,
    read_fragility,
)
from analytic.bridge.lognormal import EpistemicBand, fit_lognormal
from analytic.bridge.reader import BridgeFile
from analytic.bridge.site import Bridge
from sdesim.bridge.fragility_paths import padded_walkers, peak_accelerations, stack_crowds

__all__ = [
    "COARSE_CROWDS",
    "COARSE_POINTS",
    "DECIDED",
    "FINE_POINTS",
    "FIRST_BATCH",
    "TRANSITION",
    "Runner",
    "coarse_sizes",
    "exceedances",
    "run_parts",
    "epistemic_fits",
    "fine_sizes",
    "medians",
    "settled",
]

#: Sizes of the coarse pass: five rungs of the walker ladder over the factor 25 below the top
#: (a factor 2-2.5 apart), which locate a median to within the fine pass's span of 10.
COARSE_POINTS = 5
#: Crowds a coarse size: a median located to a step of the coarse grid needs only the side of
#: 1/2 the share falls on, which 16 crowds tell apart wherever P is outside 0.25-0.75.
COARSE_CROWDS = 16
#: Sizes of the fine pass: 12 sizes over the transitions (a factor 10 at least), 1.23 apart,
#: put 4-6 sizes strictly between P = 0.05 and 0.95 of a curve of dispersion 0.25-0.4.
FINE_POINTS = 12
#: The fine pass's span in multiples of the most demanding class's median (issue 26).
TRANSITION = (0.2, 2.0)
#: Crowds first run at a size.  If none of 32 crowds passes a limit, P < 0.089 with 95 %
#: confidence (1 - 0.05^(1/32), the exact binomial bound); if all 32 do, P > 0.911: the size
#: sits in a tail of that curve, where 224 more crowds would narrow a band the fit hardly
#: uses.  A stopped size keeps its counts in the likelihood as they are (a rule that stops on
#: the data seen leaves the likelihood, and so the maximum-likelihood fit, unchanged).
FIRST_BATCH = 32
#: A path is frozen once its peak passes this multiple of the largest comfort limit: it has
#: then passed every limit (the linear model's range ends at the last, 0.8 m/s^2), and
#: nothing past it is reported as a number.
DECIDED = 1.25


def settled(peaks: np.ndarray, limits: Sequence[float]) -> bool:
    """Whether every class is settled at a size whose crowds peaked at ``peaks`` [m/s^2]:
    at each limit, none or all of them past it (:data:`FIRST_BATCH`)."""
    past = np.asarray(peaks)[None, :] > np.asarray(limits, float)[:, None]
    return bool(np.all(past.all(axis=1) | ~past.any(axis=1)))


def coarse_sizes(top: float, points: int = COARSE_POINTS) -> tuple[int, ...]:
    """The coarse pass's sizes: ``points`` rungs of the padded-walker ladder
    (:func:`sdesim.bridge.fragility_paths.padded_walkers`) spread evenly from ``top / 25`` to
    the first rung at or past ``top`` [walkers]: a rung is a crowd with no idle walker, and
    its program is often one the fine pass compiles anyway.  The fine pass reaches down to a
    fifth of the median, so a median within the coarse span is found down to ``top / 125``."""
    rungs = [padded_walkers(1)]
    while rungs[-1] < top:
        rungs.append(padded_walkers(rungs[-1] + 1))
    usable = [r for r in rungs if r >= top / 25.0] or rungs[-1:]
    pick = np.unique(np.round(np.linspace(0, len(usable) - 1, min(points, len(usable)))))
    return tuple(usable[int(j)] for j in pick)


def medians(sizes: Sequence[int], shares: np.ndarray) -> np.ndarray:
    """Each class's median crowd from the shares past its limit (``shares`` of shape
    ``(classes, sizes)``): where the share first reaches 1/2, interpolated in ln N between
    the sizes about it; the first size where it starts there, ``inf`` where it never does."""
    x = np.log(np.asarray(sizes, float))
    out = np.full(shares.shape[0], math.inf)
    for i, p in enumerate(shares):
        up = np.nonzero(p >= 0.5)[0]
        if up.size == 0:
            continue
        j = int(up[0])
        if j == 0:
            out[i] = math.exp(x[0])
            continue
        t = (0.5 - p[j - 1]) / (p[j] - p[j - 1])
        out[i] = math.exp(x[j - 1] + t * (x[j] - x[j - 1]))
    return out


def fine_sizes(m: np.ndarray, top: float, points: int = FINE_POINTS) -> tuple[int, ...]:
    """The fine pass's sizes over the transitions (module docstring) from the classes'
    medians ``m`` (the most demanding first; ``inf``: not reached within ``top``)."""
    m1 = float(m[0]) if math.isfinite(m[0]) else top
    last = float(m[-1]) if math.isfinite(m[-1]) else top
    lo, hi = TRANSITION[0] * m1, max(TRANSITION[1] * m1, 1.25 * last)
    grid = np.unique(np.round(np.geomspace(max(lo, 1.0), max(hi, 2.0), points)).astype(int))
    return tuple(int(n) for n in grid if n >= 1)


@dataclass(frozen=True)
class Runner:
    """Runs random crowds of mode ``bridge`` under ``inputs``: each crowd's peak
    acceleration [m/s^2], frozen past ``cap`` (:data:`DECIDED` times the largest limit)."""

    bridge: Bridge
    inputs: FragilityInputs
    limits: tuple[float, ...]
    dtype: str = "float64"
    devices: Any = None

    @property
    def cap(self) -> float:
        return DECIDED * max(self.limits)

    def draw(self, n: int, crowds: int, tag: tuple[int, ...]) -> Crowds:
        from dataclasses import replace

        rng = np.random.default_rng([self.inputs.seed, *tag, n])
        return draw_crowds(self.bridge, replace(self.inputs, crowds=crowds), n, rng)

    def run(self, parts: list[Crowds], seed: int) -> list[np.ndarray]:
        """The peaks of each of ``parts`` (:func:`run_parts`)."""
        return run_parts([(self, c) for c in parts], seed)

    def sizes(
        self,
        sizes: Sequence[int],
        crowds: int,
        tag: int,
        first: int = FIRST_BATCH,
        on_size: Callable[[int], None] | None = None,
    ) -> list[np.ndarray]:
        """Each size's peaks: ``first`` crowds, then up to ``crowds`` where not
        :func:`settled` (``first >= crowds``: ``crowds`` at once)."""
        first = min(first, crowds)
        seed = self.inputs.seed + 4 * tag  # each pass and batch its own noise
        peaks = self.run([self.draw(n, first, (tag, 0)) for n in sizes], seed)
        more = [j for j, p in enumerate(peaks) if first < crowds and not settled(p, self.limits)]
        if more:
            rest = self.run([self.draw(sizes[j], crowds - first, (tag, 1)) for j in more], seed + 1)
            for j, p in zip(more, rest, strict=True):
                peaks[j] = np.concatenate([peaks[j], p])
        if on_size is not None:
            for n in sizes:
                on_size(n)
        return peaks


def run_parts(parts: list[tuple[Runner, Crowds]], seed: int) -> list[np.ndarray]:
    """The peaks of each ``(runner, crowds)`` of ``parts``, the parts grouped by padded
    walker count, one call a group: runners that differ in their mode's damping, walkers or
    phase lag (an input sample each) share a call, as long as their run's length, step,
    phase noise and cap are one (the compiled program's).  The phase noise's paths are keyed
    by ``seed`` and their place in the group."""
    (first, _), out = parts[0], [np.empty(0)] * len(parts)
    inp = first.inputs
    same = {(r.inputs.t_end_s, r.inputs.dt_s, r.inputs.gamma, r.cap, r.dtype) for r, _ in parts}
    if len(same) != 1:
        raise ParameterError("run_parts: the runs must share t_end_s, dt_s, gamma and the cap")
    width = [padded_walkers(c.force_n.shape[1]) for _, c in parts]
    for w in sorted(set(width)):
        group = [j for j, x in enumerate(width) if x == w]
        sizes = [parts[j][1].force_n.shape[0] for j in group]
        alpha = np.repeat([parts[j][0].inputs.alpha_rad for j in group], sizes)
        peak, _ = peak_accelerations(
            stack_crowds([parts[j][1] for j in group], w),
            t_end_s=inp.t_end_s,
            dt_s=inp.dt_s,
            alpha_rad=alpha,
            gamma=inp.gamma,
            seed=seed,
            dtype=first.dtype,
            devices=first.devices,
            cap_m_s2=first.cap,
            walkers=w,
        )
        ends = np.cumsum([0, *sizes])
        for j, a, b in zip(group, ends[:-1], ends[1:], strict=True):
            out[j] = peak[a:b]
    return out


def exceedances(peaks: list[np.ndarray], limits: Sequence[float]) -> np.ndarray:
    """Crowds past each limit at each size, shape ``(limits, sizes)``."""
    return np.array([[int(np.sum(p > lim)) for p in peaks] for lim in limits], dtype=int)


def epistemic_fits(
    bf: BridgeFile,
    mode: str,
    model: str,
    sizes: Sequence[int],
    *,
    samples: int,
    crowds: int,
    limits: tuple[float, ...],
    dtype: str = "float64",
    devices: Any = None,
) -> tuple[EpistemicBand, ...]:
    """Each class's spread of the lognormal fit over ``samples`` draws of the estimated inputs
    (:func:`analytic.bridge.fragility.input_samples`), ``crowds`` crowds at each of ``sizes``
    a draw (no second batch; all draws run together, :func:`run_parts`), the fit at its
    maximum (no bootstrap)."""
    seed = read_fragility(bf, mode).seed
    keys, _, files = input_samples(bf, mode, samples, seed)
    parts = []
    for s, f in enumerate(files):
        b, inputs = fragility_model(f.mode(mode), read_fragility(f, mode), model)
        run = Runner(b, inputs, limits, dtype, devices)
        parts += [(run, run.draw(n, crowds, (8 + s, 0))) for n in sizes]
    peaks = run_parts(parts, seed + 32)  # every draw's crowds in one call a walker count
    fits: list[list[tuple[float, float, str]]] = [[] for _ in limits]
    for s in range(len(files)):
        mine = peaks[s * len(sizes) : (s + 1) * len(sizes)]
        k, m = exceedances(mine, limits), np.array([p.size for p in mine])
        for i in range(len(limits)):
            fits[i].append(fit_lognormal(sizes, k[i], m))
    return tuple(EpistemicBand.of(f, keys, crowds) for f in fits)
