"""Ensembles run to a precision or to a verdict: the stopping rules, apart from the loop.

A sequential run looks at its estimate after ``P_0, 2 P_0, 4 P_0, ...`` paths (never more than
``max_paths``, and not past ``max_seconds``), and stops at the first look where its rule is met:

precision (``target_halfwidth = d``)
    the 95% interval's half-width is at most ``d``, with the interval of Stein's two-stage
    procedure (Ann. Math. Statist. 16, 243-258, 1945) on the doubling schedule: at the look of
    ``P`` paths, ``rate_P +- (t_{0.975, nu_1} se_1 sqrt(P_1 / P) + systematic_P)``, this
    look's rate and systematic part with the standard error and degrees of freedom of the
    FIRST look (``P_1`` paths), scaled (:func:`precision_estimate`). The fixed-width rule of
    Chow & Robbins (Ann. Math. Statist. 36, 457-462, 1965) reads each look's own standard
    error, so it stops most often at a look where that error is small by chance, and reports
    it: it undercovers (docs/estimators.md, *Coverage*; 92-93 % with 4-8 cloning groups under
    normal theory). Stein's standard error is fixed before the looks that use it and, under
    normality, independent of every look's rate (the first look's mean and variance are
    independent; later paths are new): an exact t interval whichever look stops. It costs no
    paths for the plain estimator (its 32 batches give every look the same degrees of
    freedom) and up to 1.4x (8 first groups) or 2.3x (4) for the cloning groups at tight
    targets, whose own degrees of freedom would grow with the looks. When the part of the
    interval that paths cannot shrink (the gamma = 0 step bias) is already wider than ``d``,
    no number of paths can reach it and the run stops saying so (``systematic``).
verdict (``decide``)
    the sign of the rate is settled at 95% *over all the looks*: with ``L`` looks planned, each
    look tests at level ``0.05 / L`` (the Bonferroni bound on the chance that any look errs,
    the simplest of the alpha-spending rules of group-sequential testing, Lan & DeMets,
    Biometrika 70, 659-663, 1983; conservative, and valid whatever the looks' correlation).
    A run that reaches its budget undecided reports the half-width reached and the paths a
    decision would need (an extrapolation: the standard error falls like ``1/sqrt(P)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy import stats

from analytic._validate import ParameterError, check_int, check_positive
from sdesim.estimators import GrowthRateEstimate

__all__ = [
    "StoppingRule",
    "make_rules",
    "schedule",
    "next_look",
    "decision_interval",
    "precision_estimate",
    "stop_reason",
    "paths_to_decide",
    "DEFAULT_BUDGET_FACTOR",
    "REASONS",
]

#: Without ``max_paths``, a sequential run may grow to this many times its first paths.
DEFAULT_BUDGET_FACTOR = 64
#: What ``stopped_because`` can say.
REASONS = (
    "paths",  # a fixed ensemble: no rule asked for
    "target_halfwidth",
    "decided",
    "systematic",
    "window",  # the window's transient alone holds the interval or the verdict: T must grow
    "max_paths",
    "max_seconds",
)


@dataclass(frozen=True)
class StoppingRule:
    """When a sequential ensemble stops (see the module docstring).

    Attributes
    ----------
    target_halfwidth : the 95% half-width to reach [1/time], or ``None``.
    decide : stop as soon as the sign of the rate is settled.
    max_paths : the most paths a point may use.
    max_seconds : wall-clock budget of the whole call [s] (``inf``: none).
    alpha : error rate of the sign verdict over all looks.
    """

    target_halfwidth: float | None = None
    decide: bool = False
    max_paths: int = 0
    max_seconds: float = math.inf
    alpha: float = 0.05

    @property
    def sequential(self) -> bool:
        return self.target_halfwidth is not None or self.decide


def make_rules(
    n_points: int,
    paths: int,
    target_halfwidth: Any,
    decide: bool,
    max_paths: int | None,
    max_seconds: float | None,
) -> tuple[StoppingRule, ...]:
    """Check the public keywords of a sequential run and freeze them, one rule a point.

    ``target_halfwidth`` is ``None``, one number, or one number (or ``None``) per point.
    """
    if target_halfwidth is None or np.ndim(target_halfwidth) == 0:
        targets = [target_halfwidth] * n_points
    else:
        targets = list(target_halfwidth)
        if len(targets) != n_points:
            raise ParameterError(
                f"target_halfwidth has {len(targets)} values for {n_points} points: give one "
                "number, or one a point"
            )
    checked = [None if t is None else float(check_positive("target_halfwidth", t)) for t in targets]
    wants = decide or any(t is not None for t in checked)
    if not wants and (max_paths is not None or max_seconds is not None):
        raise ParameterError(
            "max_paths / max_seconds bound a sequential run: give target_halfwidth or decide too"
        )
    if max_paths is None:
        top = paths * DEFAULT_BUDGET_FACTOR if wants else paths
    else:
        top = check_int("max_paths", max_paths, lo=paths)
    seconds = math.inf if max_seconds is None else float(check_positive("max_seconds", max_seconds))
    return tuple(
        StoppingRule(
            target_halfwidth=t, decide=bool(decide), max_paths=int(top), max_seconds=seconds
        )
        for t in checked
    )


def next_look(paths: int, max_paths: int, unit: int = 1) -> int | None:
    """The look after one at ``paths``: twice the paths, at most the whole ``unit``s (cloning
    groups; 1 for plain paths) that ``max_paths`` holds; ``None`` when no look is left."""
    nxt = min(2 * paths, max_paths // unit * unit)
    return nxt if nxt > paths else None


def schedule(paths: int, max_paths: int, unit: int = 1) -> list[int]:
    """Every look from ``paths`` on (:func:`next_look`): doubling, ending on the budget."""
    out = [paths]
    while (nxt := next_look(out[-1], max_paths, unit)) is not None:
        out.append(nxt)
    return out


def precision_estimate(
    est: GrowthRateEstimate, first: GrowthRateEstimate, paths: int, first_paths: int
) -> GrowthRateEstimate:
    """The estimate a run to a precision reports at a look of ``paths`` paths: Stein's
    two-stage interval (see the module docstring).

    ``rate_P +- (t_{0.975, nu_1} se_1 sqrt(P_1 / P) + systematic_P)``: the rate and systematic
    part of this look (``est``), the standard error ``se_1`` and degrees of freedom ``nu_1``
    of the first look (``first``, of ``first_paths = P_1`` paths) scaled to ``paths = P``.
    The variance of both estimators falls like ``1/P`` (the plain one's over paths, the
    cloning one's over whole groups), so ``se_1 sqrt(P_1 / P)`` estimates this look's
    standard error; at the first look the estimate is ``est`` itself.
    """
    se = first.stderr * math.sqrt(first_paths / paths)
    sampled = (
        f"Stein's two-stage: t_0.975,{first.t_dof} times the first look's standard error "
        f"scaled to {paths} paths"
    )
    budget = est.budget.with_part("sampling", stats.t.ppf(0.975, first.t_dof) * se, sampled)
    return replace(est, stderr=float(se), dof=first.t_dof).with_budget(budget)


def decision_interval(
    est: GrowthRateEstimate, looks: int, alpha: float = 0.05
) -> tuple[float, float]:
    """The interval a sign verdict is read from: level ``1 - alpha / looks`` (Bonferroni over
    the planned looks), t quantile on the estimator's degrees of freedom, plus the systematic
    part of its 95% interval."""
    q = stats.t.ppf(1.0 - alpha / (2 * looks), est.t_dof)
    half = q * est.stderr + est.systematic
    return (est.growth_rate - half, est.growth_rate + half)


def paths_to_decide(
    est: GrowthRateEstimate, paths: int, looks: int, alpha: float = 0.05
) -> float | None:
    """Paths at which the decision interval would exclude 0 if the rate stayed where it is
    (``None`` when no number of paths would: a zero rate, or a systematic part wider than it)."""
    q = stats.t.ppf(1.0 - alpha / (2 * looks), est.t_dof)
    room = abs(est.growth_rate) - est.systematic
    if room <= 0 or est.stderr <= 0:
        return None
    return paths * (q * est.stderr / room) ** 2


def stop_reason(
    est: GrowthRateEstimate, rule: StoppingRule, looks: int, fixed: float = 0.0
) -> str | None:
    """Why a point stops at this look (``None``: it goes on while the budget allows; the
    loop says ``max_paths`` or ``max_seconds`` when it does not).

    ``fixed`` is the step's part of the interval, which more paths cannot shrink; nor can
    they shrink the window's part, the drift beyond its sampling band
    (:func:`sdesim.budget.window_part`), which tends to the transient's own as the band
    narrows. Where that part alone keeps the interval above the target, or holds zero for a
    verdict, the point stops with ``'window'``, and the driver runs it again over a longer
    time (:func:`sdesim.driver.api.run_points`).
    """
    if not rule.sequential:
        return "paths"
    window = est.budget.window
    if rule.decide:
        lo, hi = decision_interval(est, looks, rule.alpha)
        if lo > 0 or hi < 0:
            return "decided"
        if window > 0 and abs(est.growth_rate) <= window + fixed:
            return "window" if window >= fixed else "systematic"
    if rule.target_halfwidth is not None:
        if est.half_width <= rule.target_halfwidth:
            return "target_halfwidth"
        if fixed >= rule.target_halfwidth:
            return "systematic"
        if window + fixed >= rule.target_halfwidth:
            return "window"
    return None
