"""The public Monte Carlo functions: keywords in, one :class:`EnsembleConfig`, results out.

Precision: jax computes in float32 unless ``jax_enable_x64`` is set. The driver never flips it
globally; each call is traced and executed inside ``with jax.enable_x64(dtype == "float64"):``
(a context manager that restores the caller's setting on exit), and its results leave the
context as numpy arrays. Other jax code in the process is unaffected.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any, NamedTuple

import jax
import numpy as np

from analytic._validate import ParameterError, check_positive, check_real
from sdesim.driver.config import PARAM_NAMES, EnsembleConfig, check_points, make_config
from sdesim.driver.loops import Meter, PlainSums, PopulationCurves, SquareSums, run_chunks
from sdesim.driver.mesh import resolve_devices
from sdesim.driver.results import ForcedResponse, SimulationResult, forced, stable
from sdesim.driver.sequential import (
    StoppingRule,
    decision_interval,
    make_rules,
    next_look,
    paths_to_decide,
    schedule,
    stop_reason,
)
from sdesim.estimators import (
    GrowthRateEstimate,
    TailDiagnostics,
    cloning_estimate,
    harmonics,
    needs_robust,
    plain_estimate,
    tail_diagnostics,
    window_mask,
)
from sdesim.noise import Noise
from sdesim.schemes import Scheme, resolve

__all__ = ["simulate", "simulate_batch", "forced_response"]

#: Paths of the two short runs that measure the fourth-order step's bias at gamma = 0.
BIAS_PATHS = 64


class _PointEstimate(NamedTuple):
    estimate: GrowthRateEstimate
    plain: GrowthRateEstimate | None
    diagnostics: TailDiagnostics | None
    estimator: str
    reason: str
    log_mean_q: np.ndarray
    groups: np.ndarray
    paths: int = 0
    stopped_because: str = "paths"
    looks: int = 1
    decision: dict[str, Any] | None = None


def _variants(pts: np.ndarray, cfg: EnsembleConfig, scheme: str | Scheme) -> dict[Any, list[int]]:
    """Points grouped by the (variant, noise law) that runs them: one program per group."""
    groups: dict[Any, list[int]] = {}
    for k, p in enumerate(pts):
        groups.setdefault(resolve(scheme, cfg.noise, float(p[4])), []).append(k)
    return groups


class _Found(NamedTuple):
    """One point's estimate at one look, with what the result keeps of it."""

    estimate: GrowthRateEstimate
    diagnostics: TailDiagnostics | None
    log_mean_q: np.ndarray
    groups: np.ndarray


class _PlainRun:
    """The plain estimator's paths for a set of points, grown look by look."""

    estimator = "plain"
    last_s = 0.0  # wall time of the last run

    def __init__(self, cfg: EnsembleConfig, n_points: int):
        self.cfg, self.acc = cfg, PlainSums(cfg, n_points)

    @property
    def paths(self) -> int:
        return self.acc.total

    unit = 1  # looks at any number of paths

    def grow(self, paths: int) -> None:
        self.acc.grow(paths)

    def select(self, keep: np.ndarray) -> _PlainRun:
        out = object.__new__(_PlainRun)
        out.cfg, out.acc, out.last_s = self.cfg, self.acc.select(keep), self.last_s
        return out

    def run(self, pts, sch, law, meter, progress) -> list[_Found]:
        cfg, started = self.cfg, time.perf_counter()
        stats, counts = run_chunks(self.acc, pts, cfg, sch, law, meter, progress=progress)
        self.last_s = time.perf_counter() - started
        end = int(np.nonzero(window_mask(cfg.times, cfg.window))[0][-1])
        out = []
        for p in range(len(pts)):
            log_sum = stats[p, :, :, 0]
            est = plain_estimate(
                cfg.times, log_sum, counts, cfg.window, harmonics(pts[p, 3], pts[p, 4])
            )
            tot = np.logaddexp.reduce(stats[p, :, end, :2], axis=0)
            diag = tail_diagnostics(tot[0], tot[1], float(stats[p, :, end, 2].max()), self.paths)
            with np.errstate(divide="ignore", invalid="ignore"):  # empty batches: -inf
                curves = (log_sum - np.log(counts)[:, None])[counts > 0]
            mean = np.logaddexp.reduce(log_sum[counts > 0], axis=0) - math.log(self.paths)
            out.append(_Found(est, diag, mean, curves))
        return out


#: Global path index where the small populations of the cloning groups start (the large ones
#: start at 0), so the two sizes see independent noise.
SMALL_POPULATIONS_OFFSET = 1 << 31


class _CloningRun:
    """The cloning groups of a set of points (:func:`sdesim.estimators.population_layout`):
    ``K`` populations of ``M = r m`` paths and ``K`` of ``m``, grown by whole groups; the
    paths are weighted by ``Q^power`` (``power = 1``: the mean-square rate)."""

    estimator = "robust"
    last_s = 0.0

    def __init__(self, cfg: EnsembleConfig, n_points: int, power: float = 1.0):
        lay = cfg.layout
        self.cfg, self.layout = cfg, lay
        self.large = PopulationCurves(cfg, n_points, lay.large, lay.groups, 0, power)
        self.small = PopulationCurves(
            cfg, n_points, lay.small, lay.groups, SMALL_POPULATIONS_OFFSET, power
        )

    @property
    def per_group(self) -> int:
        return self.layout.large + self.layout.small

    @property
    def paths(self) -> int:
        return self.large.count * self.per_group

    @property
    def unit(self) -> int:
        """Looks fall on whole groups."""
        return self.per_group

    def grow(self, paths: int) -> None:
        self.large.grow(paths // self.per_group)
        self.small.grow(paths // self.per_group)

    def select(self, keep: np.ndarray) -> _CloningRun:
        out = object.__new__(_CloningRun)
        out.cfg, out.layout, out.last_s = self.cfg, self.layout, self.last_s
        out.large, out.small = self.large.select(keep), self.small.select(keep)
        return out

    def run(self, pts, sch, law, meter, progress) -> list[_Found]:
        cfg, r, started = self.cfg, self.layout.ratio, time.perf_counter()
        big = run_chunks(self.large, pts, cfg, sch, law, meter, progress=progress)
        small = run_chunks(self.small, pts, cfg, sch, law, meter, progress=progress)
        self.last_s = time.perf_counter() - started
        out = []
        for k in range(len(pts)):
            est = cloning_estimate(
                cfg.times,
                big[k],
                cfg.window,
                harmonics(pts[k, 3], pts[k, 4]),
                small=small[k],
                ratio=r,
            )
            curves = (r * big[k] - small[k]) / (r - 1)  # each group's extrapolated log E[Q]
            out.append(_Found(est, None, curves.mean(axis=0), curves))
        return out


def _can_clone(cfg: EnsembleConfig) -> bool:
    """Whether the paths can make the cloning groups (``auto`` keeps the plain estimate else)."""
    try:
        cfg.layout  # noqa: B018
    except ParameterError:
        return False
    return True


def _step_bias(pts, cfg, sch, meter) -> np.ndarray:
    """gamma = 0: the fourth-order step's own bias, to be added to each interval.

    With a deterministic phase every path has the same growth rate and the paths differ only by
    phi, so the spread over paths says almost nothing about the error: what is left is the
    step's bias.  Two short plain runs on the same phases, at ``dt`` and ``dt / 2`` (common
    random numbers cancel the rest), estimate it by step halving:
    ``bias(h) ~ |r_h - r_{h/2}| 2^p / (2^p - 1)``, ``p`` the step's weak order.
    """
    if sch.noise_dim != 0:
        return np.zeros(len(pts))
    small = cfg.replace(paths=min(cfg.paths, BIAS_PATHS), estimator="plain")
    fine = small.replace(dt=0.5 * cfg.dt, steps_per_save=2 * cfg.steps_per_save)
    coarse_r = _PlainRun(small, len(pts)).run(pts, sch, None, meter, False)
    fine_r = _PlainRun(fine, len(pts)).run(pts, sch, None, meter, False)
    gain = 2**sch.weak_order / (2**sch.weak_order - 1)
    return np.array(
        [
            abs(c.estimate.rate - f.estimate.rate) * gain
            for c, f in zip(coarse_r, fine_r, strict=True)
        ]
    )


def _widen(est: GrowthRateEstimate, bias: float) -> GrowthRateEstimate:
    if bias == 0.0:
        return est
    lo, hi = est.ci95
    return dataclasses.replace(est, ci95=(lo - bias, hi + bias), systematic=est.systematic + bias)


def _decision(est, rule: StoppingRule, looks: int, paths: int) -> dict[str, Any] | None:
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


def _looks(run, pts, sch, law, meter, progress, rules, bias, clock, first=None):
    """Run ``run``'s points look by look until each one's rule stops it (the loop of
    :mod:`sdesim.driver.sequential`); per point its last look's estimate and why it stopped.
    ``first``: the first look's estimates when ``run`` has run them already."""
    rule = rules[0]  # the budget is common to the points; the targets are not
    planned = len(schedule(run.paths, rule.max_paths, run.unit)) if rule.sequential else 1
    active = np.arange(len(pts))
    out: list[dict[str, Any]] = [{} for _ in pts]
    look, before, per_path = 0, 0, 0.0
    while True:
        look += 1
        if first is None:
            found = run.run(pts[active], sch, law, meter, progress)
        else:
            found, first = first, None
        per_path = run.last_s / max(1, run.paths - before)  # seconds per path added
        keep = []
        for k, p in enumerate(active):
            est = _widen(found[k].estimate, float(bias[p]))
            why = stop_reason(est, rules[p], planned, float(bias[p]))
            out[p] = dict(
                found=found[k]._replace(estimate=est), paths=run.paths, why=why, look=look
            )
            if why is None:
                keep.append(k)
        if not keep:
            break
        nxt = next_look(run.paths, rule.max_paths, run.unit)
        elapsed = time.perf_counter() - clock
        if nxt is None or elapsed + per_path * (nxt - run.paths) > rule.max_seconds:
            for k in keep:
                out[active[k]]["why"] = "max_paths" if nxt is None else "max_seconds"
            break
        before = run.paths
        run = run.select(np.asarray(keep))
        run.grow(nxt)
        active = active[keep]
    for o, r in zip(out, rules, strict=True):
        o["decision"] = _decision(o["found"].estimate, r, planned, o["paths"])
    return out


def _estimate(pts, cfg, sch, law, meter, progress, rules, clock) -> list[_PointEstimate]:
    """Each point's growth rate with the estimator ``cfg.estimator`` asks for (``auto``: the
    plain one unless its tail diagnostic fails at the first look, then the cloning groups),
    run look by look as ``rule`` says."""
    bias = _step_bias(pts, cfg, sch, meter)
    res: list[Any] = [None] * len(pts)
    # point -> (plain estimate, diagnostics, why) for the cloning run
    cloned: dict[int, tuple[Any, Any, str]] = {}
    if cfg.estimator == "robust":
        cloned = {p: (None, None, "requested") for p in range(len(pts))}
    else:
        pilot = _PlainRun(cfg, len(pts))
        first = pilot.run(pts, sch, law, meter, progress)
        plain, why = [], {}
        for p, f in enumerate(first):
            use, why[p] = (
                needs_robust(f.diagnostics)
                if cfg.estimator == "auto" and f.diagnostics is not None
                else (False, "requested")
            )
            if use and not _can_clone(cfg):
                use, why[p] = False, why[p] + "; too few paths for the cloning groups: plain kept"
            if use:
                cloned[p] = (_widen(f.estimate, float(bias[p])), f.diagnostics, why[p])
            else:
                plain.append(p)
        if plain:
            keep = np.asarray(plain)
            looks = _looks(
                pilot.select(keep) if len(plain) < len(pts) else pilot,
                pts[keep],
                sch,
                law,
                meter,
                progress,
                [rules[p] for p in plain],
                bias[keep],
                clock,
                first=[first[p] for p in plain],
            )
            for p, o in zip(plain, looks, strict=True):
                f = o["found"]
                res[p] = _PointEstimate(
                    f.estimate,
                    f.estimate,
                    f.diagnostics,
                    "plain",
                    why[p],
                    f.log_mean_q,
                    f.groups,
                    o["paths"],
                    o["why"],
                    o["look"],
                    o["decision"],
                )
    if cloned:
        idx = list(cloned)
        looks = _looks(
            _CloningRun(cfg, len(idx)),
            pts[idx],
            sch,
            law,
            meter,
            progress,
            [rules[p] for p in idx],
            bias[idx],
            clock,
        )
        for p, o in zip(idx, looks, strict=True):
            first_est, diag, why_p = cloned[p]
            f = o["found"]
            res[p] = _PointEstimate(
                f.estimate,
                first_est,
                diag,
                "robust",
                why_p,
                f.log_mean_q,
                f.groups,
                o["paths"],
                o["why"],
                o["look"],
                o["decision"],
            )
    return res


def _run_variant(pts, cfg, sch, law, meter, progress, forced, eps3, rules, clock):
    """The points that one variant runs: estimates (with the step bias at gamma = 0) and, for
    ``forced``, the response of eq. (6); one ``(estimate, scheme, law, response)`` a point."""
    res = _estimate(pts, cfg, sch, law, meter, progress, rules, clock)
    responses: list[Any] = [None] * len(pts)
    if forced:
        acc = SquareSums(cfg, len(pts))
        sq = run_chunks(acc, pts, cfg, sch, law, meter, progress=progress, eps3=eps3)
        responses = [_forced(cfg, s, eps3) for s in sq]
    return [(r, sch, law, fr) for r, fr in zip(res, responses, strict=True)]


def simulate_batch(
    points: Any,
    *,
    paths: int = 4096,
    t_end: float = 1000.0,
    dt: float = 0.05,
    scheme: str | Scheme = "default",
    noise: str = "auto",
    estimator: str = "auto",
    seed: int = 0,
    forced: bool = False,
    eps3: float | None = None,
    dtype: str = "float64",
    save_every: float = 1.0,
    progress: bool = True,
    window: tuple[float, float] | None = None,
    chunk: int = 8192,
    replicas: int | None = None,
    theta0: float = 1.0,
    dtheta0: float = 0.0,
    devices: Any = None,
    target_halfwidth: Any = None,
    decide: bool = False,
    max_paths: int | None = None,
    max_seconds: float | None = None,
) -> tuple[SimulationResult, ...]:
    """Growth rate of ``E[Q]`` for many parameter points of eq. (8), one program per variant.

    All points share the step, the grid and the random paths (path ``i`` sees the same noise at
    every point: common random numbers). See :func:`simulate` for the parameters; ``points`` is
    a sequence of ``(eta, omega, b, Omega, gamma)`` tuples, an array of shape ``(n, 5)``, or a
    sequence of mappings with those keys. Memory grows as ``n x chunk``: lower ``chunk`` for
    large charts. ``target_halfwidth`` may also be one value (or ``None``) per point; a
    sequential batch grows the points that need it, the others stop.

    Returns
    -------
    tuple of :class:`SimulationResult`, one per point, in order.
    """
    pts = check_points(points)
    cfg = make_config(
        pts,
        paths=paths,
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        noise=noise,
        estimator=estimator,
        seed=seed,
        dtype=dtype,
        save_every=save_every,
        chunk=chunk,
        replicas=replicas,
        theta0=theta0,
        dtheta0=dtheta0,
        window=window,
        devices=resolve_devices(devices),
    )
    rules = make_rules(len(pts), cfg.paths, target_halfwidth, decide, max_paths, max_seconds)
    if forced and rules[0].sequential:
        raise ParameterError(
            "forced = True runs a fixed ensemble: drop target_halfwidth / decide for it"
        )
    amplitude = 0.0
    if forced:
        if eps3 is None:
            raise ParameterError("eps3 = None: a forced run (eq. 6) needs the forcing amplitude")
        amplitude = float(check_real("eps3", eps3))
    started, meter = time.perf_counter(), Meter()
    runs: list[Any] = [None] * len(pts)
    with jax.enable_x64(cfg.dtype == "float64"):
        for (sch, law), idx in _variants(pts, cfg, scheme).items():
            one = _run_variant(
                pts[idx],
                cfg,
                sch,
                law,
                meter,
                progress,
                forced,
                amplitude,
                [rules[k] for k in idx],
                started,
            )
            for p, run in zip(idx, one, strict=True):
                runs[p] = run
    runtime = time.perf_counter() - started
    return tuple(
        _result(pts[p], cfg, *runs[p], runtime=runtime, meter=meter) for p in range(len(pts))
    )


def _forced(cfg: EnsembleConfig, mean_sq: np.ndarray, eps3: Any) -> ForcedResponse:
    return forced(cfg.times, mean_sq, float(eps3), cfg.paths)


def _result(point, cfg, r: _PointEstimate, sch, law: Noise | None, fr, *, runtime, meter):
    if r.paths and r.paths != cfg.paths:
        cfg = cfg.replace(paths=r.paths)
    return SimulationResult(
        growth_rate=r.estimate.rate,
        ci95=r.estimate.ci95,
        stable=stable(r.estimate.ci95),
        estimator=r.estimator,
        estimator_reason=r.reason,
        params=dict(zip(PARAM_NAMES, map(float, point), strict=True)),
        config=cfg,
        variant=sch.name,
        noise="none" if law is None else law.name,
        times=cfg.times,
        log_mean_q=r.log_mean_q,
        group_log_mean_q=r.groups,
        estimate=r.estimate,
        plain=r.plain,
        diagnostics=r.diagnostics,
        forced=fr,
        runtime_s=runtime,
        compile_s=meter.compile_s,
        path_steps=meter.path_steps,
        stopped_because=r.stopped_because,
        looks=r.looks,
        decision=r.decision,
    )


def simulate(
    eta: float, omega: float, b: float, Omega: float, gamma: float, **options: Any
) -> SimulationResult:
    """Monte Carlo growth rate of ``E[Q]`` for eq. (8) at one parameter point.

    ``th'' + eta th' + omega^2 [1 + b cos(psi)] th = 0``, ``psi = Omega t + phi + gamma W(t)``,
    ``phi ~ U[0, 2 pi]``; ``Lambda = lim (1/t) log E[Q(t)]``, ``Q = th^2 + th th' + th'^2``;
    mean-square stable iff ``Lambda < 0``.

    Parameters
    ----------
    eta, omega, b, Omega, gamma : parameters (model units; ``Omega`` an angular frequency).
    paths : number of paths, ``>= 2`` (4096).
    t_end : end time; realised as a whole number of save intervals (1000).
    dt : time step, ``< t_end`` and ``max(omega, Omega) dt <= 0.5`` (0.05).
    scheme : ``'default'`` (``strang-3pt`` for gamma > 0, bias < 5e-5 at dt = 0.05;
        ``yoshida4`` at gamma = 0), or a variant: ``'strang'``, ``'strang-3pt'``,
        ``'euler'``, ``'milstein'``, ``'yoshida4'`` (docs/schemes.md).
    noise : ``'auto'`` (the variant's own: three-point for ``default``), ``'gaussian'`` or
        ``'three-point'`` (:mod:`sdesim.noise`).
    estimator : ``'plain'`` (log of the path average, jackknife interval), ``'robust'``
        (cloning groups, extrapolated in the population size), or ``'auto'``: plain unless its tail diagnostic
        fails (:func:`sdesim.estimators.needs_robust`), then robust (a second run).
    seed : non-negative integer; path ``i`` uses ``fold_in(key(seed), i)``.
    forced : also integrate the forced eq. (6) with amplitude ``eps3`` and return the RMS
        response in ``result.forced`` (no renormalisation there: for stable or moderately
        growing responses; overflow raises :class:`SimulationOverflowError`).
    eps3 : forcing amplitude of eq. (6), required when ``forced``.
    dtype : ``'float64'`` (default) or ``'float32'``; scoped with ``jax.enable_x64``.
    save_every : save interval (rounded to whole steps); renormalisation happens there too (1).
    progress : tqdm bar over chunks.
    window : fitting window ``(t0, t1)``; default the second half of ``[0, t_end]``.
    chunk : paths per compiled chunk, over all devices (a memory bound); results do not
        depend on it (8192).
    replicas : groups of the cloning estimator, each a population of ``4 m`` paths and one of
        ``m`` (Richardson-extrapolated in ``1/M``, :func:`sdesim.estimators.cloning_estimate`);
        ``None`` (default): :func:`sdesim.estimators.population_layout`'s choice, 8 groups.
    target_halfwidth : run to a precision: add paths (doubling, look by look) until the 95%
        half-width is at most this (:mod:`sdesim.driver.sequential`), or a budget runs out.
    decide : run to a verdict: stop once the sign of the rate is settled at 95% over all the
        looks (``result.decision``).
    max_paths : budget of a sequential run, in paths per point (64 x ``paths``).
    max_seconds : budget of a sequential run, in wall-clock seconds (none).
    theta0, dtheta0 : initial state (default ``th = 1, th' = 0``).
    devices : jax devices the paths are split over: ``None`` (default) for all of them, i.e.
        ``jax.devices()`` (every GPU; on CPU as many as ``jax_num_cpu_devices`` or
        ``XLA_FLAGS=--xla_force_host_platform_device_count=N`` made, set before jax starts;
        under ``jax.distributed``, the devices of every process), an int ``n`` for the first
        ``n``, or a sequence of ``jax.Device``. Results are bit-identical for every choice;
        under ``jax.distributed`` every process must make the same call and gets the result.

    Every keyword is :func:`simulate_batch`'s.  A run of more than
    :data:`sdesim.driver.config.MAX_PATH_STEPS` path-steps, or one whose save grid would not
    fit in memory, is refused before anything is compiled.

    Returns
    -------
    SimulationResult

    Examples
    --------
    >>> r = simulate(0.005, 0.5, 0.1, 1.0, 0.5, paths=256, t_end=100.0, progress=False)
    >>> r.estimator, r.variant, r.ci95[0] < r.growth_rate < r.ci95[1]
    ('plain', 'strang-3pt', True)
    """
    (res,) = simulate_batch([(eta, omega, b, Omega, gamma)], **options)
    return res


def forced_response(
    eta: float,
    omega: float,
    b: float,
    Omega: float,
    gamma: float,
    eps3: float,
    *,
    paths: int = 4096,
    t_end: float = 200.0,
    dt: float = 0.05,
    scheme: str | Scheme = "default",
    noise: str = "auto",
    seed: int = 0,
    dtype: str = "float64",
    save_every: float = 1.0,
    progress: bool = True,
    chunk: int = 8192,
    theta0: float = 0.0,
    dtheta0: float = 0.0,
    devices: Any = None,
    sync_amplitude: float | None = None,
) -> ForcedResponse:
    """RMS response ``sqrt(E[th^2](t))`` of the forced eq. (6) over paths.

    ``th'' + eta th' + omega^2 [1 + b cos(psi)] th = eps3 cos(psi)``. The equation is affine in
    ``(th, th')``, so no renormalisation: meant for stable points or moderate growth; an
    overflow raises :class:`SimulationOverflowError` with the time it happened. Default initial
    state is at rest. Parameters as in :func:`simulate`.

    ``sync_amplitude`` (model extension, off by default): the crowd synchronises with the deck
    as it moves, so the phase noise falls with each path's amplitude envelope as
    :func:`sdesim.model.synchronised_gamma` says, with ``A_sync = sync_amplitude`` [rad]: free
    walking (``gamma``) at small amplitude, near lock-in (``gamma -> 0``) well above
    ``A_sync``.  The law and its scale are this package's choice, not the paper's.

    Examples
    --------
    >>> r = forced_response(0.005, 0.5, 0.1, 1.0, 0.5, 1.0, paths=64, t_end=20.0, progress=False)
    >>> r.rms_theta.shape, bool(r.rms_theta[-1] > 0)
    ((21,), True)
    """
    pts = check_points([(eta, omega, b, Omega, gamma)])
    cfg = make_config(
        pts,
        paths=paths,
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        noise=noise,
        estimator="plain",
        seed=seed,
        dtype=dtype,
        save_every=save_every,
        chunk=chunk,
        replicas=2,
        theta0=theta0,
        dtheta0=dtheta0,
        window=None,
        devices=resolve_devices(devices),
        homogeneous=False,
    )
    eps3 = float(check_real("eps3", eps3))
    sync = (
        0.0 if sync_amplitude is None else float(check_positive("sync_amplitude", sync_amplitude))
    )
    sch, law = resolve(scheme, cfg.noise, float(gamma))
    with jax.enable_x64(cfg.dtype == "float64"):
        acc = SquareSums(cfg, 1)
        sq = run_chunks(
            acc, pts, cfg, sch, law, Meter(), progress=progress, eps3=eps3, sync_amplitude=sync
        )
    return _forced(cfg, sq[0], eps3)
