"""Each point's growth rate, with the estimator its run asks for, look by look.

``plain`` and ``robust`` run their own :class:`~sdesim.driver.runs.Run`; ``auto`` runs the
plain paths first and sends the points whose tail diagnostic fails
(:func:`~sdesim.driver.runs.choose_estimator`) to the cloning groups, keeping their plain
estimate for comparison.  Both go through the same :class:`~sdesim.driver.looks.LookLoop`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sdesim.driver.config import EnsembleConfig
from sdesim.driver.looks import Look, LookLoop
from sdesim.driver.points import Points
from sdesim.driver.runs import CloningRun, PlainRun, choose_estimator
from sdesim.driver.steps import with_step
from sdesim.estimators import GrowthRateEstimate, TailDiagnostics
from sdesim.noise import Noise
from sdesim.schemes import Scheme

__all__ = ["PointEstimate", "estimate_points"]


@dataclass(frozen=True)
class PointEstimate:
    """One point's growth rate and how it was found.

    Attributes
    ----------
    look : where its run stopped (estimate, curves, paths, why, looks, decision).
    estimator : ``'plain'`` or ``'robust'``, the one used.
    reason : why that one (the tail diagnostic, or ``'requested'``).
    plain : the plain estimate (also when cloning was used, for comparison; ``None`` when the
        cloning groups were asked for outright).
    diagnostics : the plain run's tail diagnostics (``None`` likewise).
    """

    look: Look
    estimator: str
    reason: str
    plain: GrowthRateEstimate | None
    diagnostics: TailDiagnostics | None

    @property
    def estimate(self) -> GrowthRateEstimate:
        return self.look.found.estimate


def estimate_points(
    points: Points, cfg: EnsembleConfig, sch: Scheme, law: Noise | None, loop: LookLoop
) -> list[PointEstimate]:
    """Each point's estimate with the estimator ``cfg.method`` asks for (module docstring)."""
    asked = cfg.method.estimator
    out: list[PointEstimate | None] = [None] * len(points)
    # point -> (plain estimate, diagnostics, why) of the points the cloning groups run
    cloned: dict[int, tuple[GrowthRateEstimate | None, TailDiagnostics | None, str]] = {}
    if asked == "robust":
        cloned = {p: (None, None, "requested") for p in range(len(points))}
    else:
        pilot = PlainRun(cfg, points)
        first = pilot.run(points, sch, law, loop.meter, loop.progress)
        plain, why = [], {}
        for p, f in enumerate(first):
            exact = f.estimate.budget.fit > 0  # the Floquet form held
            use, why[p] = choose_estimator(asked, f.diagnostics, cfg, exact)
            if use:
                cloned[p] = (with_step(f.estimate, loop.steps[p]), f.diagnostics, why[p])
            else:
                plain.append(p)
        if plain:
            run = pilot.select(np.asarray(plain)) if len(plain) < len(points) else pilot
            looks = loop.select(plain).run(
                run, points.take(plain), sch, law, first=[first[p] for p in plain]
            )
            for p, lk in zip(plain, looks, strict=True):
                est = lk.found.estimate
                out[p] = PointEstimate(lk, "plain", why[p], est, lk.found.diagnostics)
    if cloned:
        idx = list(cloned)
        sub = points.take(idx)
        looks = loop.select(idx).run(CloningRun(cfg, sub), sub, sch, law)
        for p, lk in zip(idx, looks, strict=True):
            first_est, diag, why_p = cloned[p]
            out[p] = PointEstimate(lk, "robust", why_p, first_est, diag)
    return [o for o in out if o is not None]
