r"""The cross-check of the almost-sure exponent: the Monte Carlo's :math:`\lambda` against the
angle-phase eigenproblem's, with the mean-square check's verdicts and blame.

:math:`\lambda = \lim_t (2t)^{-1} E[\log Q(t)]` [1/time] is measured by half the slope of the
path average of :math:`\log Q` with its jackknife interval
(:func:`sdesim.estimators.lyapunov_estimate`), from one fixed ensemble a point (``paths``
paths; :math:`\log Q` has no heavy tail, so the first look's interval is already narrow).  The
analytic side is :func:`analytic.lyapunov_exponent` (Khasminskii's :math:`\int h\,d\mu` from
the Galerkin problem on the angle-phase torus) for a two-dimensional point at gamma > 0, and
half Floquet's mean-square rate at gamma = 0 (every path then grows like the top Floquet
exponent).  n > 2 has no analytic :math:`\lambda`: its point is *not judged*.

The verdict is :func:`~sdesim.validate.verdicts.verdict_of`'s (agree / undecided / disagree,
z in half-widths, the family-wise stretch over the points), except that a missing or NaN
analytic value is never compared: the verdict is ``undecided`` with the diagnosis
``not judged``.  A disagreement is tested on both sides as the mean-square one is
(:mod:`~sdesim.validate.checks`): Monte Carlo -- a rerun at ``dt / 2``, four times ``t_end``,
four times the paths with a new seed; analytic -- the truncation's own convergence, the
eigenproblem at twice the settled truncation, continuity in gamma (``gamma (1 +- 2 %)``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import jax
import numpy as np

from sdesim.validate.subjects import AnalyticRate, Eq8Subject, SystemSubject
from sdesim.validate.verdicts import verdict_of

__all__ = ["AlmostSureRate", "almost_sure_check", "analytic_lyapunov", "mc_lyapunov"]

#: A check moves "towards" the analytic value when it comes nearer by more than its noise, and
#: a larger truncation "differs" when by more than half the interval's half-width (the
#: mean-square check's thresholds, :mod:`sdesim.validate.checks`).
TRUNCATION_SHARE = 0.5


@dataclass(frozen=True)
class AlmostSureRate:
    """The analytic :math:`\\lambda` at a point: ``lyapunov`` [1/time] (None: none computed),
    ``method`` (``'angular'``, ``'floquet'`` or None), ``converged``, and the eigenproblem's
    settled truncation (J, M) where it gave the value."""

    lyapunov: float | None
    method: str | None
    converged: bool
    truncation: tuple[int, int] | None = None


def _system_of(s: Eq8Subject | SystemSubject, gamma: float | None = None) -> Any:
    from analytic.systems import mathieu

    system = mathieu(*s.point) if isinstance(s, Eq8Subject) else s.system
    return system if gamma is None else system.with_values(gamma=gamma)


def analytic_lyapunov(s: Eq8Subject | SystemSubject, a: AnalyticRate) -> AlmostSureRate:
    """The analytic :math:`\\lambda` of a subject whose mean-square rate is ``a``: half
    Floquet's at gamma = 0, :func:`analytic.lyapunov_exponent` for n = 2, none for n > 2."""
    from analytic import lyapunov_exponent

    if a.method == "floquet":
        return AlmostSureRate(0.5 * a.growth_rate, "floquet", bool(a.converged))
    system = _system_of(s)
    if system.n != 2:
        return AlmostSureRate(None, None, False)
    r = lyapunov_exponent(system)
    return AlmostSureRate(r.lyapunov, "angular", r.converged, r.convergence.truncation)


@dataclass(frozen=True)
class _Interval:
    """A Lyapunov estimate as :func:`verdict_of` reads it (a fixed ensemble)."""

    growth_rate: float
    ci95: tuple[float, float]
    stderr: float
    stopped_because: str = "paths"


def mc_lyapunov(
    subjects: Sequence[Eq8Subject | SystemSubject],
    *,
    paths: int,
    t_end: float,
    dt: float,
    seed: int,
    scheme: str = "default",
    noise: str = "auto",
    progress: bool = False,
) -> list[_Interval]:
    """The Monte Carlo :math:`\\lambda` of ``subjects`` (all of one kind, one dimension), one
    program per scheme variant: ``sum log Q`` per batch (:class:`~sdesim.driver.loops.PowerSums`
    with no powers), then :func:`~sdesim.estimators.lyapunov_estimate`."""
    from sdesim.driver.config import make_config
    from sdesim.driver.loops import Meter, PowerSums, run_chunks
    from sdesim.driver.mesh import resolve_devices
    from sdesim.driver.runs import variants
    from sdesim.driver.subject import subject_of
    from sdesim.estimators import lyapunov_estimate

    items = [s.system if isinstance(s, SystemSubject) else s.point for s in subjects]
    subject = subject_of(items, seed, None, scheme=scheme)
    pts = subject.points
    cfg = make_config(
        pts, paths=paths, t_end=t_end, dt=dt, scheme=scheme, noise=noise, estimator="plain",
        x0=subject.x0, devices=resolve_devices(None),
    )  # fmt: skip
    out: list[Any] = [None] * len(pts)
    with jax.enable_x64(True):
        for (sch, law), idx in variants(pts, cfg).items():
            sub = pts.take(idx)
            acc = PowerSums(cfg, sub.log_q0(cfg.sampling.x0), ())
            stats, counts = run_chunks(acc, sub, cfg, sch, law, Meter(), progress=progress)
            for j, k in enumerate(idx):
                e = lyapunov_estimate(cfg.grid.times, stats[j, :, :, 0], counts, cfg.method.window)
                ci = (float(e.ci95[0]), float(e.ci95[1]))
                out[k] = _Interval(float(e.growth_rate), ci, float(e.stderr))
    return out


def _judged(value: float | None) -> bool:
    return value is not None and math.isfinite(value)


def _mc_checks(
    s: Any, r: _Interval, ref: float, run: dict[str, Any], seed: int
) -> tuple[list[str], dict[str, Any]]:
    """dt / 2, 4 x t_end (a quarter of the paths), 4 x paths with a new seed: which of them
    moves towards ``ref`` or holds it."""
    found: list[str] = []
    info: dict[str, Any] = {}
    half = 0.5 * (r.ci95[1] - r.ci95[0])
    paths = run["paths"]
    reruns = {
        "dt_half": dict(run, dt=0.5 * run["dt"]),
        "t_end_4x": dict(run, t_end=4 * run["t_end"], paths=max(256, paths // 4)),
        "rerun": dict(run, paths=4 * paths),
    }
    for name, kw in reruns.items():
        (o,) = mc_lyapunov([s], seed=seed + (name == "rerun"), **kw)
        noise = 2 * np.hypot(r.stderr, o.stderr)
        holds = o.ci95[0] <= ref <= o.ci95[1]
        towards = abs(o.growth_rate - ref) < abs(r.growth_rate - ref) - noise
        info[name] = {
            "lyapunov": o.growth_rate, "ci95": list(o.ci95), "paths": kw["paths"],
            "dt": kw["dt"], "t_end": kw["t_end"],
        }  # fmt: skip
        if holds or towards:
            found.append(
                f"{name}: the exponent moves to {o.growth_rate:+.5g} [{o.ci95[0]:+.5g}, "
                f"{o.ci95[1]:+.5g}] (half-width {half:.2g} before), towards the analytic value"
            )
    return found, info


def _an_checks(s: Any, a: AlmostSureRate, half: float) -> tuple[list[str], dict[str, Any]]:
    """The eigenproblem's convergence, twice its truncation, continuity in gamma."""
    from analytic import lyapunov_exponent

    found: list[str] = []
    assert a.lyapunov is not None
    if a.method != "angular" or a.truncation is None:
        return found, {"floquet": "exact at gamma = 0 (to its integration tolerance)"}
    if not a.converged:
        found.append("the eigenproblem did not settle in the truncation")
    big = (2 * a.truncation[0], 2 * a.truncation[1])
    value = lyapunov_exponent(_system_of(s), big, adaptive=False).lyapunov
    info: dict[str, Any] = {"truncation": {"at": list(a.truncation), "check": list(big)}}
    info["truncation"]["lyapunov"] = value
    if abs(value - a.lyapunov) > TRUNCATION_SHARE * half:
        found.append(f"truncation: at {big} the eigenproblem says {value:+.5g}")
    g = s.gamma
    near = [lyapunov_exponent(_system_of(s, g * (1 + e))).lyapunov for e in (-0.02, 0.02)]
    jump = abs(a.lyapunov - 0.5 * (near[0] + near[1]))
    info["continuity"] = {"gamma": [0.98 * g, 1.02 * g], "lyapunov": near, "jump": jump}
    if jump > max(half, 10 * abs(near[1] - near[0])):
        found.append(f"continuity: lambda is {jump:.2g} off its neighbours at gamma (1 +- 2%)")
    return found, info


def _blame(mc: list[str], an: list[str]) -> tuple[str, str]:
    """(suspect, diagnosis) from both sides' failed checks, as :func:`checks.diagnose`."""
    if mc and an:
        return "both", "both sides fail checks: Monte Carlo: " + "; ".join(mc) + ". Analytic: " + (
            "; ".join(an)
        )
    if mc:
        return "monte carlo", "the Monte Carlo side is suspect: " + "; ".join(mc)
    if an:
        return "analytic", "the analytic side is suspect: " + "; ".join(an)
    return "neither", "both sides pass their checks: the disagreement stands"


def almost_sure_check(
    s: Any, r: _Interval, a: AlmostSureRate, run: dict[str, Any], seed: int, scale: float
) -> dict[str, Any]:
    """One point's almost-sure comparison, JSON-ready: ``mc_lyapunov``, ``mc_ci95``,
    ``analytic_lyapunov``, ``analytic_method``, ``analytic_converged``, ``verdict``, ``gap``,
    ``z``, ``diagnosis``, ``suspect`` (disagree only) and ``checks``."""
    out: dict[str, Any] = {
        "mc_lyapunov": r.growth_rate,
        "mc_ci95": list(r.ci95),
        "paths": run["paths"],
        "analytic_lyapunov": a.lyapunov,
        "analytic_method": a.method,
        "analytic_converged": a.converged,
        "suspect": None,
        "checks": None,
    }
    if not _judged(a.lyapunov):
        why = "no analytic lambda for n > 2" if a.method is None else "the analytic value is NaN"
        return {**out, "verdict": "undecided", "gap": None, "z": None,
                "diagnosis": f"not judged: {why}"}  # fmt: skip
    assert a.lyapunov is not None
    verdict, gap, z = verdict_of(r, a.lyapunov, scale)
    out.update(verdict=verdict, gap=gap, z=z, diagnosis=verdict)
    if verdict == "disagree":
        mc, mc_info = _mc_checks(s, r, a.lyapunov, run, seed)
        an, an_info = _an_checks(s, a, 0.5 * (r.ci95[1] - r.ci95[0]))
        suspect, text = _blame(mc, an)
        out.update(
            suspect=suspect,
            diagnosis="disagree: " + text,
            checks={
                "monte_carlo": {**mc_info, "failed": mc},
                "analytic": {**an_info, "failed": an},
            },
        )
    return out
