"""The look loop of a sequential ensemble: run, judge each point by its rule, grow the rest.

The rules (when a point stops) are :mod:`sdesim.driver.sequential`'s; the paths are a
:class:`~sdesim.driver.runs.Run`'s.  :class:`LookLoop` owns the loop between them: at every
look it runs the paths not yet run, asks each active point's rule whether it stops, and grows
the others to the next look of the doubling schedule, unless the budget of paths or seconds
says no.  Each point ends with one :class:`Look`.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from sdesim.driver.loops import Meter
from sdesim.driver.points import Points
from sdesim.driver.runs import Found, Run
from sdesim.driver.sequential import (
    StoppingRule,
    decision_interval,
    next_look,
    paths_to_decide,
    precision_estimate,
    schedule,
    stop_reason,
)
from sdesim.driver.steps import StepPart, with_step
from sdesim.estimators import GrowthRateEstimate
from sdesim.noise import Noise
from sdesim.schemes import Scheme

__all__ = ["Look", "LookLoop", "decision"]


@dataclass(frozen=True)
class Look:
    """Where one point's run stopped.

    Attributes
    ----------
    found : its last look's estimate (with the step bias in the interval) and curves.
    paths : the paths it used.
    stopped_because : why (:data:`sdesim.driver.sequential.REASONS`).
    looks : the looks it took.
    decision : for a ``decide`` rule, the sign verdict (:func:`decision`); else ``None``.
    """

    found: Found
    paths: int
    stopped_because: str
    looks: int
    decision: dict[str, Any] | None = None


def decision(
    est: GrowthRateEstimate, rule: StoppingRule, looks: int, paths: int
) -> dict[str, Any] | None:
    """The sign verdict of a ``decide`` run, read from its Bonferroni-level interval."""
    if not rule.decide:
        return None
    lo, hi = decision_interval(est, looks, rule.alpha)
    verdict = "stable" if hi < 0 else ("unstable" if lo > 0 else "undecided")
    need = None if verdict != "undecided" else paths_to_decide(est, paths, looks, rule.alpha)
    return {
        "verdict": verdict,
        "level": 1.0 - rule.alpha / looks,
        "interval": [float(lo), float(hi)],
        "looks_planned": looks,
        "paths_needed": None if need is None else float(math.ceil(need)),
    }


@dataclass(frozen=True)
class LookLoop:
    """The loop over looks for the points of one scheme variant.

    Attributes
    ----------
    rules : one stopping rule a point (the budget, ``max_paths`` and ``max_seconds``, is
        common to them; the targets are not).
    steps : each point's step part (:mod:`sdesim.driver.steps`), added to its intervals.
    clock : when the public call started (``time.perf_counter()``), for ``max_seconds``.
    meter : what the runs cost.
    progress : show the chunk bars.
    """

    rules: tuple[StoppingRule, ...]
    steps: tuple[StepPart, ...]
    clock: float
    meter: Meter
    progress: bool

    def select(self, keep: list[int]) -> LookLoop:
        """The loop of the points ``keep`` alone."""
        return dataclasses.replace(
            self,
            rules=tuple(self.rules[k] for k in keep),
            steps=tuple(self.steps[k] for k in keep),
        )

    def run(
        self,
        run: Run,
        points: Points,
        sch: Scheme,
        law: Noise | None,
        first: list[Found] | None = None,
    ) -> list[Look]:
        """Run ``run``'s points look by look until each one's rule stops it.

        ``first``: the first look's estimates, when ``run`` has run them already.
        """
        rule = self.rules[0]
        planned = len(schedule(run.paths, rule.max_paths, run.unit)) if rule.sequential else 1
        active = np.arange(len(points))
        ends: list[Any] = [None] * len(points)
        look, before = 0, 0
        pilots: dict[int, tuple[GrowthRateEstimate, int]] = {}
        while True:
            look += 1
            found = (
                first
                if first is not None
                else run.run(points.take(active), sch, law, self.meter, self.progress)
            )
            first = None
            per_path = run.last_s / max(1, run.paths - before)  # seconds per path added
            keep = []
            for k, p in enumerate(int(a) for a in active):
                est = with_step(found[k].estimate, self.steps[p])
                if self.rules[p].target_halfwidth is not None:
                    if look == 1:
                        pilots[p] = (est, run.paths)
                    est = precision_estimate(est, pilots[p][0], run.paths, pilots[p][1])
                why = stop_reason(est, self.rules[p], planned, self.steps[p].value)
                ends[p] = (dataclasses.replace(found[k], estimate=est), run.paths, why, look)
                if why is None:
                    keep.append(k)
            if not keep:
                break
            nxt = next_look(run.paths, rule.max_paths, run.unit)
            elapsed = time.perf_counter() - self.clock
            if nxt is None or elapsed + per_path * (nxt - run.paths) > rule.max_seconds:
                for k in keep:
                    f, n, _, lk = ends[active[k]]
                    ends[active[k]] = (f, n, "max_paths" if nxt is None else "max_seconds", lk)
                break
            before = run.paths
            run = run.select(np.asarray(keep))
            run.grow(nxt)
            active = active[keep]
        return [
            Look(f, n, why, lk, decision(f.estimate, r, planned, n))
            for (f, n, why, lk), r in zip(ends, self.rules, strict=True)
        ]
