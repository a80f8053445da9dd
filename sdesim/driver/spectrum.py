"""The moment Lyapunov function ``Lambda(p)`` and the almost-sure exponent, by Monte Carlo.

``Lambda(p) = lim (1/t) log E[Q(t)^(p/2)]`` (``Q`` a squared norm of ``(th, th')``, so this is
the exponent of ``E|x|^p``) on a grid of real ``p``, and ``lambda = lim (1/2t) E[log Q(t)]``,
the almost-sure exponent (``Lambda'(0)``).  One renormalised run keeps, per batch of paths,
``log sum Q^(p/2)`` for every ``p`` (and ``log sum Q^p``, for the effective sample size of each
weight) and ``sum log Q`` (:class:`sdesim.driver.loops.PowerSums`); each ``Lambda(p)`` is the
plain estimator's slope of that curve, with its jackknife interval.  Where the weights
``Q^(p/2)`` are carried by a few paths (large ``|p|``, heavy tails; the same diagnostic as
``estimator='auto'``), ``Lambda(p)`` comes from the cloning groups with weights
``Q(t+s)^(p/2) / Q(t)^(p/2)`` instead, extrapolated in the population size like the
mean-square rate's (docs/estimators.md), with ``max(1, (p/2)^2)`` times the paths
(:func:`cloning_paths`).  The analytic values beside it, for every ``p`` of a 2-D system
and even ``p`` of any, with the almost-sure exponent and the stability index, are
:mod:`sdesim.driver.spectrum_analytic`'s.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import jax
import numpy as np

from analytic._validate import ParameterError, check_real
from sdesim.driver.config import EnsembleConfig, make_config
from sdesim.driver.loops import Meter, PowerSums, run_chunks
from sdesim.driver.mesh import resolve_devices
from sdesim.driver.points import Points, eq8_points
from sdesim.driver.runs import CloningRun, choose_estimator, variants
from sdesim.driver.spectrum_analytic import AnalyticSpectrum, subject_analytic
from sdesim.driver.steps import StepPart, step_parts, with_step
from sdesim.driver.subject import one_subject, subject_of
from sdesim.estimators import (
    GrowthRateEstimate,
    TailDiagnostics,
    harmonics,
    lyapunov_estimate,
    needs_robust,
    plain_estimate,
    window_mask,
)
from sdesim.noise import Noise
from sdesim.schemes import Scheme
from sdesim.systems.points import run_form

__all__ = [
    "SpectrumResult",
    "moment_spectrum",
    "lyapunov_batch",
    "cloning_paths",
    "spectrum_estimates",
    "spectrum_of",
    "check_p",
    "DEFAULT_P",
    "MAX_ABS_P",
]

#: The default grid of p: negative, fractional, the mean square, and two higher even moments.
DEFAULT_P = (-1.0, -0.5, 0.5, 1.0, 2.0, 4.0, 6.0)
#: |p| beyond this is refused: the weights Q^(p/2) overflow the ensemble's dynamic range.
MAX_ABS_P = 12.0


@dataclass(frozen=True)
class SpectrumResult:
    """``Lambda(p)`` by Monte Carlo (and analytically where it can be), and ``lambda``.

    Attributes
    ----------
    p : the moment orders.
    Lambda_mc, Lambda_mc_ci95 : the Monte Carlo ``Lambda(p)`` [1/time] and 95% intervals.
    estimators : per ``p``, ``'plain'`` or ``'robust'`` (cloning), and why in ``reasons``.
    Lambda : the analytic ``Lambda(p)`` (p-th moment hierarchy for even ``p``; ``p / 2`` times
        Floquet's mean-square rate at gamma = 0; the angle-phase eigenproblem for any other
        ``p`` of a 2-D system, :mod:`sdesim.driver.spectrum_analytic`), ``None`` where there is
        none.
    analytic_method : per ``p``, ``'exact'``, ``'hierarchy'``, ``'floquet'``, ``'angular'`` or
        ``None``.
    lyapunov, lyapunov_ci95 : the almost-sure exponent and its 95% interval.
    lyapunov_analytic : the almost-sure exponent ``Lambda'(0)`` analytically (2-D systems, or
        gamma = 0), ``None`` where there is none.
    stability_index : ``delta != 0`` with ``Lambda(delta) = 0`` analytically (2-D systems at
        gamma > 0), ``None`` where there is none.
    params : the point; ``paths``, ``t_end``, ``dt``, ``seed`` the ensemble.
    paths_per_p : the paths each ``Lambda(p)`` used (:func:`cloning_paths`).
    runtime_s : wall time of the call.
    system : a linear system's spectrum (:func:`sdesim.moment_spectrum` of a system): its name, dimension
        and parameters; ``None`` for eq. (8)'s.
    """

    p: tuple[float, ...]
    Lambda_mc: tuple[float, ...]
    Lambda_mc_ci95: tuple[tuple[float, float], ...]
    estimators: tuple[str, ...]
    reasons: tuple[str, ...]
    Lambda: tuple[float | None, ...]
    analytic_method: tuple[str | None, ...]
    lyapunov: float
    lyapunov_ci95: tuple[float, float]
    params: dict[str, float]
    paths: int
    paths_per_p: tuple[int, ...]
    t_end: float
    dt: float
    seed: int
    runtime_s: float
    estimates: tuple[GrowthRateEstimate, ...] = field(repr=False, default=())
    lyapunov_estimate: GrowthRateEstimate | None = field(repr=False, default=None)
    system: dict[str, Any] | None = field(repr=False, default=None)
    lyapunov_analytic: float | None = None
    stability_index: float | None = None

    def as_dict(self) -> dict[str, Any]:
        """What ``sdesim spectrum --json`` prints: the point, Lambda(p) both ways, lambda."""
        return {
            **self.params,
            "p": list(self.p),
            "Lambda": list(self.Lambda),
            "Lambda_mc": list(self.Lambda_mc),
            "Lambda_mc_ci95": [list(c) for c in self.Lambda_mc_ci95],
            "lyapunov": self.lyapunov,
            "lyapunov_ci95": list(self.lyapunov_ci95),
            "lyapunov_analytic": self.lyapunov_analytic,
            "stability_index": self.stability_index,
            "error_budget": [e.budget.as_dict() for e in self.estimates],
            "lyapunov_error_budget": (
                None if self.lyapunov_estimate is None else self.lyapunov_estimate.budget.as_dict()
            ),
            "method": [
                {"analytic": m, "monte_carlo": e, "reason": why}
                for m, e, why in zip(
                    self.analytic_method, self.estimators, self.reasons, strict=True
                )
            ],
            "paths": self.paths,
            "t_end": self.t_end,
            "dt": self.dt,
            "seed": self.seed,
            "runtime_s": self.runtime_s,
            **({} if self.system is None else {"system": self.system}),
        }

    def format(self) -> str:
        """A table of Lambda(p), Monte Carlo beside analytic, and the almost-sure exponent."""
        lines = [f"{'p':>6} | {'Lambda MC':>10} {'95% interval':>23} {'est':>6} | {'analytic':>10}"]
        rows = zip(
            self.p,
            self.Lambda_mc,
            self.Lambda_mc_ci95,
            self.estimators,
            self.Lambda,
            self.analytic_method,
            strict=True,
        )
        for q, m, ci, e, an, meth in rows:
            an_txt = "" if an is None else f"{an:+10.6f} ({meth})"
            lines.append(f"{q:6g} | {m:+10.6f} [{ci[0]:+10.6f}, {ci[1]:+10.6f}] {e:>6} | {an_txt}")
        lo, hi = self.lyapunov_ci95
        lines.append(
            f"almost-sure exponent lambda = Lambda'(0): {self.lyapunov:+.6f} [{lo:+.6f}, "
            f"{hi:+.6f}] ({self.paths} paths, T = {self.t_end:g}, {self.runtime_s:.3g} s)"
        )
        if self.lyapunov_analytic is not None:
            lines.append(f"  analytic: {self.lyapunov_analytic:+.6f}")
        if self.stability_index is not None:
            lines.append(f"stability index delta (Lambda(delta) = 0): {self.stability_index:+.6g}")
        return "\n".join(lines)


def check_p(p: Any) -> tuple[float, ...]:
    values = np.atleast_1d(np.asarray(p, dtype=object))
    if values.size == 0:
        raise ParameterError("p is empty: give at least one moment order")
    out = []
    for v in values:
        x = float(check_real("p", v, lo=-MAX_ABS_P, hi=MAX_ABS_P))
        out.append(x)
    return tuple(out)


def cloning_paths(paths: int, p: float) -> int:
    """Paths of the cloning run of order ``p``: ``max(1, (p/2)^2)`` times ``paths``.

    The weights ``Q^(p/2)`` spread faster with ``|p|``, and the cloning estimate stays biased
    low until its populations are large enough to follow them; the extrapolation in the
    population size removes the ``1/M`` part of that bias, not what comes before the ``1/M``
    regime.  Measured (T = 1000): from 4096 paths ``Lambda(6)`` fell outside its interval at
    four of seven points, 2-25 % low; ``Lambda(4)`` from 8192 paths was 5 % low at
    (0.005, 0.35, 0.2, 0.7, 0.2), and held from 16384. The populations therefore grow like
    the weights' exponent squared.
    """
    return int(paths * max(1.0, (0.5 * p) ** 2))


def moment_spectrum(
    system: Any = None,
    omega: float | None = None,
    b: float | None = None,
    Omega: float | None = None,
    gamma: float | None = None,
    p: Any = DEFAULT_P,
    *,
    eta: float | None = None,
    paths: int = 4096,
    t_end: float = 1000.0,
    dt: float = 0.05,
    scheme: str = "default",
    noise: str = "auto",
    estimator: str = "auto",
    seed: int = 0,
    window: tuple[float, float] | None = None,
    progress: bool = True,
    analytic: bool = True,
    x0: Any = None,
    devices: Any = None,
    form: str = "auto",
) -> SpectrumResult:
    """Monte Carlo moment Lyapunov function ``Lambda(p) = lim (1/t) log E[Q^(p/2)]`` of a
    linear system (or of eq. 8 at one point) and its almost-sure exponent, with the analytic
    values beside them.

    Parameters
    ----------
    system, omega, b, Omega, gamma, eta : the system, or eq. (8)'s point, as for
        :func:`sdesim.simulate` (``p`` then by keyword, or sixth after eq. 8's five numbers).
    p : moment orders, real, ``|p| <= 12`` (:data:`DEFAULT_P`).
    paths, t_end, dt, scheme, noise, seed, window, x0, devices, form : as :func:`sdesim.simulate`.
    estimator : ``'auto'`` (plain unless the weights ``Q^(p/2)`` have an effective sample
        size below 100, then cloning for that ``p``), ``'plain'`` or ``'robust'`` (cloning for
        every ``p != 0``).
    analytic : also compute the analytic ``Lambda(p)`` where there is one.

    Returns
    -------
    SpectrumResult
        For a system, ``system`` is its name, dimension, parameters and the step's ``form``.

    Examples
    --------
    >>> r = moment_spectrum(0.005, 0.5, 0.1, 1.0, 0.5, p=(0.0, 2.0), paths=256, t_end=200.0,
    ...                     progress=False)
    >>> r.Lambda_mc[0], r.Lambda[0], round(r.Lambda[1], 6)
    (0.0, 0.0, -0.000171)
    """
    started = time.perf_counter()
    ps = check_p(p)
    one = one_subject(system, eta, omega, b, Omega, gamma)
    subject = subject_of([one], seed, x0, scheme=scheme, form=form)
    pts = subject.points
    cfg = make_config(
        pts,
        paths=paths,
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        noise=noise,
        estimator=estimator,
        x0=subject.x0,
        window=window,
        devices=resolve_devices(devices),
    )
    ((sch, law),) = variants(pts, cfg)
    exact = (lambda: subject_analytic(subject, ps)) if analytic else None
    named = None
    if subject.systems is not None:
        named = {**subject.systems[0].as_dict(), "form": run_form(pts)}
    return spectrum_of(ps, pts, cfg, sch, law, progress, exact, started, named)


def spectrum_of(
    ps: tuple[float, ...],
    pts: Points,
    cfg: EnsembleConfig,
    sch: Scheme,
    law: Noise | None,
    progress: bool,
    exact: Any,
    started: float,
    system: dict[str, Any] | None = None,
) -> SpectrumResult:
    """The :class:`SpectrumResult` of one point's run: the Monte Carlo's ``Lambda(p)``
    (:func:`spectrum_estimates`), and ``exact()`` (the analytic values and methods) beside them
    where it is given."""
    with jax.enable_x64(True):
        ests, kinds, reasons, paths_of, lyap = spectrum_estimates(ps, pts, cfg, sch, law, progress)
        ests = _with_steps(ps, ests, pts, cfg, sch, law)
    none: list[Any] = [None] * len(ps)
    found = exact() if exact is not None else AnalyticSpectrum(none, none, None, None)
    return SpectrumResult(
        p=ps,
        Lambda_mc=tuple(float(e.growth_rate) for e in ests),
        Lambda_mc_ci95=tuple(e.ci95 for e in ests),
        estimators=tuple(kinds),
        reasons=tuple(reasons),
        Lambda=tuple(found.values),
        analytic_method=tuple(found.methods),
        lyapunov=float(lyap.growth_rate),
        lyapunov_ci95=lyap.ci95,
        params=dict(pts.labels[0]),
        paths=cfg.sampling.paths,
        paths_per_p=tuple(paths_of),
        t_end=cfg.grid.t_end,
        dt=cfg.grid.dt,
        seed=cfg.sampling.seed,
        runtime_s=time.perf_counter() - started,
        estimates=tuple(ests),
        lyapunov_estimate=lyap,
        system=system,
        lyapunov_analytic=found.lyapunov,
        stability_index=found.stability_index,
    )


#: The step part of a moment order other than 2: the schemes' exact discrete rates are of the
#: second moments (:mod:`sdesim.discrete`), so there is nothing to measure it with.
OTHER_ORDERS = "not measured: the scheme's exact discrete rate is the second moment's (p = 2) alone"


def _with_steps(
    ps: tuple[float, ...],
    ests: list[GrowthRateEstimate],
    pts: Points,
    cfg: EnsembleConfig,
    sch: Scheme,
    law: Noise | None,
) -> list[GrowthRateEstimate]:
    """The estimates with their step parts: the mean-square rate's measured
    (:mod:`sdesim.driver.steps`), the other orders' said to be unmeasured."""
    if 2.0 not in ps:
        return [with_step(e, StepPart(0.0, OTHER_ORDERS)) for e in ests]
    (part,) = step_parts(pts, cfg, sch, law, Meter())
    other = StepPart(0.0, OTHER_ORDERS)
    return [with_step(e, part if q == 2.0 else other) for q, e in zip(ps, ests, strict=True)]


def spectrum_estimates(
    ps: tuple[float, ...],
    pts: Points,
    cfg: EnsembleConfig,
    sch: Scheme,
    law: Noise | None,
    progress: bool,
) -> tuple[list[GrowthRateEstimate], list[str], list[str], list[int], GrowthRateEstimate]:
    """Each ``Lambda(p)`` (plain from one run of ``log sum Q^(p/2)``, or the cloning groups
    where the weights are carried by a few paths), and the almost-sure exponent."""
    meter, times, window = Meter(), cfg.grid.times, cfg.method.window
    powers = tuple(0.5 * q for q in ps) + tuple(q for q in ps)
    acc = PowerSums(cfg, pts.log_q0(cfg.sampling.x0), powers)
    stats, counts = run_chunks(acc, pts, cfg, sch, law, meter, progress=progress)
    end = int(np.nonzero(window_mask(times, window))[0][-1])
    freqs = harmonics(float(pts.Omega[0]), float(pts.gamma[0]))
    k = len(ps)
    ests, kinds, reasons, paths_of = [], [], [], []
    for j, q in enumerate(ps):
        tot = np.logaddexp.reduce(stats[0, :, end, [j, k + j]], axis=1)
        diag = TailDiagnostics(float(np.exp(2 * tot[0] - tot[1])), 0.0, cfg.sampling.paths)
        use, why = choose_estimator(cfg.method.estimator, diag, cfg)
        if q != 0.0 and use:
            used = cloning_paths(cfg.sampling.paths, q)
            sub = cfg.replace(sampling=cfg.sampling.replace(paths=used))
            est = (
                CloningRun(sub, pts, power=0.5 * q).run(pts, sch, law, meter, progress)[0].estimate
            )
            paths_of.append(used)
            kinds.append("robust")
            reasons.append(why if why == "requested" else f"weights Q^(p/2): {why}")
        else:
            est = plain_estimate(times, stats[0, :, :, j], counts, window, freqs, floquet=q == 2.0)
            paths_of.append(cfg.sampling.paths)
            kinds.append("plain")
            reasons.append(why if cfg.method.estimator != "robust" else needs_robust(diag)[1])
        ests.append(est)
    lyap = lyapunov_estimate(times, stats[0, :, :, 2 * k], counts, window)
    return ests, kinds, reasons, paths_of, lyap


def lyapunov_batch(
    points: Any,
    *,
    paths: int = 512,
    t_end: float = 500.0,
    dt: float = 0.05,
    seed: int = 0,
    progress: bool = True,
    chunk: int = 2048,
) -> list[GrowthRateEstimate]:
    """The almost-sure exponent ``lambda`` at many points of eq. (8), from one program per
    scheme variant (the points are an array axis, as in :func:`sdesim.simulate_batch`).

    ``points``: ``(eta, omega, b, Omega, gamma)`` rows. Returns one estimate a point, with its
    jackknife interval (:func:`sdesim.estimators.lyapunov_estimate`).
    """
    pts = eq8_points(points, seed)
    cfg = make_config(
        pts, paths=paths, t_end=t_end, dt=dt, estimator="plain", chunk=chunk,
        devices=resolve_devices(None),
    )  # fmt: skip
    out: list[Any] = [None] * len(pts)
    meter = Meter()
    with jax.enable_x64(True):
        for (sch, law), idx in variants(pts, cfg).items():
            sub = pts.take(idx)
            acc = PowerSums(cfg, sub.log_q0(cfg.sampling.x0), ())
            stats, counts = run_chunks(acc, sub, cfg, sch, law, meter, progress=progress)
            for j, k in enumerate(idx):
                out[k] = lyapunov_estimate(
                    cfg.grid.times, stats[j, :, :, 0], counts, cfg.method.window
                )
    return out
