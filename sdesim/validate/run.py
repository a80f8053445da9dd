"""The cross-check of the Monte Carlo half against the analytic half, point by point.

At each point (of eq. 8, or any linear system) the Monte Carlo growth rate and its 95%
interval are compared with the analytic rate (Floquet at gamma = 0, the convergence-checked
hierarchy otherwise).  Each point is run to a precision that can decide it
(:mod:`sdesim.driver.sequential`): paths are added until the half-width is at most half the
analytic rate's size (so an agreeing interval also settles the sign), within a budget of paths
and seconds.  The verdict is read from the interval alone, stretched to the family-wise level
over the points (:mod:`~sdesim.validate.verdicts`);
a disagreement is then tested on both sides (:mod:`~sdesim.validate.checks`), and the
diagnosis says which side failed its checks, or that both held and the disagreement stands.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from sdesim.validate.almost_sure import almost_sure_check, analytic_lyapunov, mc_lyapunov
from sdesim.validate.checks import diagnose
from sdesim.validate.points import DEFAULT_POINTS
from sdesim.validate.report import PointCheck
from sdesim.validate.subjects import AnalyticRate, simulate_subjects, subject_of
from sdesim.validate.verdicts import (
    BUDGET_FACTOR,
    BUDGET_SECONDS,
    family_scale,
    precision_targets,
    verdict_of,
)

__all__ = ["validate"]


def _analytic_note(s: Any, a: AnalyticRate) -> str:
    if a.hierarchy is not None:
        h = a.hierarchy
        if h.spurious:
            return f"hierarchy set aside a truncation mode at {h.raw_growth_rate:+.4g}"
        return ""
    out = "gamma = 0: Floquet is exact"
    if s.gamma == 0.0:
        raw = s.hierarchy(15)
        if raw.spurious and abs(raw.raw_growth_rate - a.growth_rate) > 1e-4:
            out += (
                f"; the raw n = 15 hierarchy would say {raw.raw_growth_rate:+.4g} "
                "(spurious edge mode)"
            )
    return out


def _note_agreement(s: Any, r: Any, a: AnalyticRate, verdict: str) -> str:
    if verdict == "agree":
        base = "agree"
    else:
        base = (
            f"undecided: the analytic rate is inside, but {r.paths} paths ({r.stopped_because}) "
            f"leave a half-width of {r.half_width:.2g}, too wide to tell the sign"
        )
    return "; ".join(x for x in (base, _analytic_note(s, a)) if x)


def _check(
    s: Any,
    r: Any,
    a: AnalyticRate,
    run: dict[str, Any],
    seed: int,
    scale: float,
    almost_sure: dict[str, Any] | None = None,
) -> PointCheck:
    """One point's :class:`PointCheck` (its disagreement diagnosed on both sides); ``scale``
    stretches its interval to the family-wise level (:func:`family_scale`)."""
    verdict, gap, z = verdict_of(r, a.growth_rate, scale)
    if verdict == "disagree":
        diagnosis, extra = diagnose(s, r, a, run, seed)
    else:
        diagnosis, extra = _note_agreement(s, r, a, verdict), {}
    return PointCheck(
        params=s.params,
        mc_rate=r.growth_rate,
        mc_ci95=r.ci95,
        mc_estimator=r.estimator,
        analytic_rate=a.growth_rate,
        analytic_method=a.method,
        analytic_converged=a.converged,
        **s.extras(),
        verdict=verdict,
        gap=gap,
        z=z,
        mc_stable=r.stable,
        analytic_stable=bool(a.growth_rate < 0),
        paths=r.paths,
        stopped_because=r.stopped_because,
        result=r,
        system=r.system,
        diagnosis=diagnosis,
        almost_sure=almost_sure,
        **extra,
    )


def validate(
    points: Sequence[Any] | None = None,
    *,
    paths: int = 4096,
    t_end: float = 1000.0,
    dt: float = 0.05,
    scheme: str = "default",
    seed: int = 0,
    progress: bool = True,
    say: Callable[[str], None] | None = None,
    noise: str = "auto",
    target_halfwidth: float | Sequence[float] | None = None,
    max_paths: int | None = None,
    max_seconds: float | None = None,
    adaptive: bool = True,
    almost_sure: bool = True,
) -> list[PointCheck]:
    """Compare the Monte Carlo rate with the analytic one at each point; test both sides where
    they disagree.

    Parameters
    ----------
    points : eq. (8)'s ``(eta, omega, b, Omega, gamma)`` tuples, or linear systems
        (:class:`analytic.LinearSystem`, of one dimension); default :data:`DEFAULT_POINTS`.
    paths, t_end, dt, scheme, seed, noise : passed to the Monte Carlo (all points run in one
        compiled program per scheme variant); ``paths`` is the first look.
    target_halfwidth : the precision to run each point to; default
        :func:`~sdesim.validate.verdicts.precision_targets` of the analytic rates.
    max_paths, max_seconds : the budget (default ``32 paths`` per point and 240 s).
    adaptive : ``False`` runs a fixed ensemble of ``paths`` (no looks).
    almost_sure : also check the almost-sure exponent (:mod:`~sdesim.validate.almost_sure`):
        one more fixed ensemble of ``paths`` a point, ``PointCheck.almost_sure``.

    Returns
    -------
    list of :class:`PointCheck`, one per point, in order.
    """
    subjects = [subject_of(p) for p in (points if points is not None else DEFAULT_POINTS)]
    note = say or (lambda _m: None)
    refs = []
    for s in subjects:
        note(f"analytic at {s.params}")
        refs.append(s.analytic())
    seq: dict[str, Any] = {}
    if adaptive:
        targets = precision_targets([a.growth_rate for a in refs])
        seq = dict(
            target_halfwidth=targets if target_halfwidth is None else target_halfwidth,
            max_paths=BUDGET_FACTOR * paths if max_paths is None else max_paths,
            max_seconds=BUDGET_SECONDS if max_seconds is None else max_seconds,
        )
        note(
            f"Monte Carlo: {len(subjects)} points from {paths} paths (up to {seq['max_paths']} "
            f"a point, {seq['max_seconds']:g} s), T = {t_end:g}, dt = {dt:g}"
        )
    else:
        note(f"Monte Carlo: {len(subjects)} points x {paths} paths, T = {t_end:g}, dt = {dt:g}")
    run: dict[str, Any] = dict(t_end=t_end, dt=dt, scheme=scheme, noise=noise, progress=progress)
    results = simulate_subjects(subjects, paths=paths, seed=seed, **run, **seq)
    checks = []
    scale = family_scale(len(subjects))
    lyap = (
        _almost_sure(subjects, refs, {**run, "paths": paths}, seed, scale, note)
        if almost_sure
        else None
    )
    for i, (s, r, a) in enumerate(zip(subjects, results, refs, strict=True)):
        checks.append(_check(s, r, a, run, seed, scale, None if lyap is None else lyap[i]))
        if checks[-1].verdict == "disagree":
            note(f"disagreement at {s.params}: tested both sides")
    return checks


def _almost_sure(
    subjects: Sequence[Any],
    refs: Sequence[AnalyticRate],
    run: dict[str, Any],
    seed: int,
    scale: float,
    note: Callable[[str], None],
) -> list[dict[str, Any]]:
    """Each point's almost-sure check (:func:`almost_sure_check`): the analytic lambda, one
    fixed ensemble of ``run['paths']`` paths for all points, the verdicts."""
    exact = [analytic_lyapunov(s, a) for s, a in zip(subjects, refs, strict=True)]
    note(f"almost-sure exponent: {len(subjects)} points x {run['paths']} paths")
    mc = mc_lyapunov(subjects, seed=seed, **run)
    quiet = {**run, "progress": False}
    return [
        almost_sure_check(s, r, a, quiet, seed, scale)
        for s, r, a in zip(subjects, mc, exact, strict=True)
    ]
