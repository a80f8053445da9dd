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


def _variants(pts: np.ndarray, cfg: EnsembleConfig, scheme: str | Scheme) -> dict[Any, list[int]]:
    """Points grouped by the (variant, noise law) that runs them: one program per group."""
    groups: dict[Any, list[int]] = {}
    for k, p in enumerate(pts):
        groups.setdefault(resolve(scheme, cfg.noise, float(p[4])), []).append(k)
    return groups


def _plain_pass(pts, cfg, sch, law, meter, progress):
    """Plain estimates and tail diagnostics of every point, from one run."""
    stats, counts = run_chunks(
        PlainSums(cfg, len(pts)), pts, cfg, sch, law, meter, progress=progress
    )
    end = int(np.nonzero(window_mask(cfg.times, cfg.window))[0][-1])
    out = []
    for p in range(len(pts)):
        log_sum = stats[p, :, :, 0]
        est = plain_estimate(
            cfg.times, log_sum, counts, cfg.window, harmonics(pts[p, 3], pts[p, 4])
        )
        tot = np.logaddexp.reduce(stats[p, :, end, :2], axis=0)
        diag = tail_diagnostics(tot[0], tot[1], float(stats[p, :, end, 2].max()), cfg.paths)
        with np.errstate(divide="ignore", invalid="ignore"):  # empty batches: -inf
            curves = (log_sum - np.log(counts)[:, None])[counts > 0]
        mean = np.logaddexp.reduce(log_sum[counts > 0], axis=0) - math.log(cfg.paths)
        out.append((est, diag, mean, curves))
    return out


def _estimate(pts, cfg, sch, law, meter, progress) -> list[_PointEstimate]:
    """Each point's growth rate with the estimator ``cfg.estimator`` asks for (``auto``: the
    plain one unless its tail diagnostic fails, then a second, cloning run)."""
    res: dict[int, _PointEstimate] = {}
    # points for the cloning run: point -> (plain estimate, diagnostics, why), as far as known
    cloned: dict[int, tuple[Any, Any, str]] = {}
    if cfg.estimator == "robust":
        cloned = {p: (None, None, "requested") for p in range(len(pts))}
    else:
        for p, (est, diag, mean, curves) in enumerate(
            _plain_pass(pts, cfg, sch, law, meter, progress)
        ):
            use, why = needs_robust(diag) if cfg.estimator == "auto" else (False, "requested")
            if use:
                cloned[p] = (est, diag, why)
            else:
                res[p] = _PointEstimate(est, est, diag, "plain", why, mean, curves)
    if cloned:
        idx = list(cloned)
        acc = PopulationCurves(cfg, len(idx))
        curves = run_chunks(acc, pts[idx], cfg, sch, law, meter, progress=progress)
        for k, p in enumerate(idx):
            est = cloning_estimate(
                cfg.times, curves[k], cfg.window, harmonics(pts[p, 3], pts[p, 4])
            )
            first, diag, why = cloned[p]
            mean = curves[k].mean(axis=0)
            res[p] = _PointEstimate(est, first, diag, "robust", why, mean, curves[k])
    return [res[p] for p in range(len(pts))]


def _with_step_bias(res, pts, cfg, sch, meter) -> list[_PointEstimate]:
    """gamma = 0: the fourth-order step's own bias added to each interval.

    With a deterministic phase every path has the same growth rate and the paths differ only by
    phi, so the spread over paths says almost nothing about the error: what is left is the
    step's bias.  Two short plain runs on the same phases, at ``dt`` and ``dt / 2`` (common
    random numbers cancel the rest), estimate it by step halving:
    ``bias(h) ~ |r_h - r_{h/2}| 2^p / (2^p - 1)``, ``p`` the step's weak order.
    """
    small = cfg.replace(paths=min(cfg.paths, BIAS_PATHS), estimator="plain")
    fine = small.replace(dt=0.5 * cfg.dt, steps_per_save=2 * cfg.steps_per_save)
    coarse_r = _plain_pass(pts, small, sch, None, meter, False)
    fine_r = _plain_pass(pts, fine, sch, None, meter, False)
    gain = 2**sch.weak_order / (2**sch.weak_order - 1)
    out = []
    for r, c, f in zip(res, coarse_r, fine_r, strict=True):
        bias = abs(c[0].rate - f[0].rate) * gain
        lo, hi = r.estimate.ci95
        est = dataclasses.replace(
            r.estimate, ci95=(lo - bias, hi + bias), systematic=r.estimate.systematic + bias
        )
        out.append(r._replace(estimate=est))
    return out


def _run_variant(pts, cfg, sch, law, meter, progress, forced, eps3) -> list[tuple[Any, ...]]:
    """The points that one variant runs: estimates (with the step bias at gamma = 0) and, for
    ``forced``, the response of eq. (6); one ``(estimate, scheme, law, response)`` a point."""
    res = _estimate(pts, cfg, sch, law, meter, progress)
    if sch.noise_dim == 0:
        res = _with_step_bias(res, pts, cfg, sch, meter)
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
    replicas: int = 16,
    theta0: float = 1.0,
    dtheta0: float = 0.0,
    devices: Any = None,
) -> tuple[SimulationResult, ...]:
    """Growth rate of ``E[Q]`` for many parameter points of eq. (8), one program per variant.

    All points share the step, the grid and the random paths (path ``i`` sees the same noise at
    every point: common random numbers). See :func:`simulate` for the parameters; ``points`` is
    a sequence of ``(eta, omega, b, Omega, gamma)`` tuples, an array of shape ``(n, 5)``, or a
    sequence of mappings with those keys. Memory grows as ``n x chunk``: lower ``chunk`` for
    large charts.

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
    amplitude = 0.0
    if forced:
        if eps3 is None:
            raise ParameterError("eps3 = None: a forced run (eq. 6) needs the forcing amplitude")
        amplitude = float(check_real("eps3", eps3))
    started, meter = time.perf_counter(), Meter()
    runs: list[Any] = [None] * len(pts)
    with jax.enable_x64(cfg.dtype == "float64"):
        for (sch, law), idx in _variants(pts, cfg, scheme).items():
            one = _run_variant(pts[idx], cfg, sch, law, meter, progress, forced, amplitude)
            for p, run in zip(idx, one, strict=True):
                runs[p] = run
    runtime = time.perf_counter() - started
    return tuple(
        _result(pts[p], cfg, *runs[p], runtime=runtime, meter=meter) for p in range(len(pts))
    )


def _forced(cfg: EnsembleConfig, mean_sq: np.ndarray, eps3: Any) -> ForcedResponse:
    return forced(cfg.times, mean_sq, float(eps3), cfg.paths)


def _result(point, cfg, r: _PointEstimate, sch, law: Noise | None, fr, *, runtime, meter):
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
        (cloning over ``replicas`` populations), or ``'auto'``: plain unless its tail diagnostic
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
    replicas : replica populations of the cloning estimator (``paths // replicas`` each; 16).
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
