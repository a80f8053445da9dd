"""The public Monte Carlo functions: keywords in, one :class:`EnsembleConfig`, results out.

Each public function turns its keywords into the run's records once
(:func:`~sdesim.driver.config.make_config`: the grid, the sampling and the method;
:func:`~sdesim.driver.sequential.make_rules`: the stopping rules) and hands them whole to
:func:`run_points`; no layer below sees a keyword.

Precision: jax computes in float32 unless ``jax_enable_x64`` is set. The driver never flips it
globally; each call is traced and executed inside ``with jax.enable_x64(dtype == "float64"):``
(a context manager that restores the caller's setting on exit), and its results leave the
context as numpy arrays. Other jax code in the process is unaffected.

The walk of a point from the keywords to the step: ``simulate(eta, ..., gamma)`` makes one
:class:`~sdesim.driver.points.Points` (a :class:`sdesim.model.Params` of host arrays, one entry
a point, and the points' seeds); the chunk programs receive the same ``Params`` as device
arrays, and each scheme's ``prepare`` turns them into its step's coefficients (for the default
scheme: the damped flow over ``dt``, the kick ``(dt/2) b omega^2`` and the rotor's turns
``exp(i (Omega dt +- gamma a sqrt(dt)))``); a result reads its point back by name.  The step
``dt`` travels in the run's :class:`~sdesim.driver.config.TimeGrid`, which the chunk
program's :class:`~sdesim.driver.programs.ProgramSpec` holds as it is.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import jax

from analytic._validate import ParameterError, check_real
from sdesim.driver.config import EnsembleConfig, check_feasible, make_config
from sdesim.driver.estimate import PointEstimate, estimate_points
from sdesim.driver.looks import LookLoop
from sdesim.driver.loops import Meter, SquareSums, run_chunks
from sdesim.driver.mesh import resolve_devices
from sdesim.driver.points import Points
from sdesim.driver.results import ForcedResponse, SimulationResult, forced, stable
from sdesim.driver.runs import variants
from sdesim.driver.sequential import StoppingRule, make_rules
from sdesim.driver.steps import StepPart, step_parts
from sdesim.driver.subject import one_subject, subject_of
from sdesim.noise import Noise
from sdesim.schemes import Scheme

__all__ = ["simulate", "simulate_batch", "run_points"]


#: How many times a point whose window's transient holds its target or its verdict (stopped
#: ``'window'``) runs again with ``t_end`` doubled: up to 8 times the time asked for, which
#: shrinks a transient of gap ``g`` by ``e^{-7 g t_end / 2}`` more (docs/estimators.md).
T_DOUBLINGS = 3


def run_points(
    points: Points,
    cfg: EnsembleConfig,
    rules: tuple[StoppingRule, ...],
    *,
    progress: bool,
    forced_eps3: float | None = None,
) -> tuple[SimulationResult, ...]:
    """Every point's result (:func:`_run_once`), and the points whose window's transient
    stopped them run again over twice the time, up to :data:`T_DOUBLINGS` times, while the
    window is the default one, the run fits and its time budget allows.

    ``rules``: one a point; ``forced_eps3``: also the forced response of eq. (6) with this
    amplitude (of a fixed ensemble: refused with a sequential rule)."""
    if forced_eps3 is not None and rules[0].sequential:
        raise ParameterError(
            "forced = True runs a fixed ensemble: drop target_halfwidth / decide for it"
        )
    clock = time.perf_counter()
    out = list(_run_once(points, cfg, rules, progress, forced_eps3, clock))
    asked = cfg.grid.t_end
    for _ in range(T_DOUBLINGS):
        todo = [p for p, r in enumerate(out) if r.stopped_because == "window"]
        if not todo or cfg.method.window is not None:
            break
        longer = cfg.replace(grid=cfg.grid.longer())
        try:
            check_feasible(longer, len(todo))
        except ParameterError:
            break
        elapsed = time.perf_counter() - clock
        if elapsed + 2 * max(out[p].runtime_s for p in todo) > rules[todo[0]].max_seconds:
            break
        again = _run_once(
            points.take(todo), longer, tuple(rules[p] for p in todo), progress, None, clock
        )
        for p, r in zip(todo, again, strict=True):
            out[p] = dataclasses.replace(r, t_end_asked=asked)
        cfg = longer
    return tuple(out)


def _run_once(
    points: Points,
    cfg: EnsembleConfig,
    rules: tuple[StoppingRule, ...],
    progress: bool,
    forced_eps3: float | None,
    clock: float,
) -> tuple[SimulationResult, ...]:
    """Every point's result at ``cfg``'s time: one program per scheme variant, each point's
    estimate look by look, and for ``forced_eps3`` the forced response of eq. (6) too
    (``clock``: when the public call started, for its time budget)."""
    started, meter = clock, Meter()
    runs: list[Any] = [None] * len(points)
    with jax.enable_x64(cfg.sampling.dtype == "float64"):
        for (sch, law), idx in variants(points, cfg).items():
            sub, own = points.take(idx), tuple(rules[k] for k in idx)
            at, steps = _step_for_targets(sub, cfg, sch, law, own, meter)
            loop = LookLoop(own, steps, started, meter, progress)
            found = estimate_points(sub, at, sch, law, loop)
            responses: list[ForcedResponse | None] = [None] * len(idx)
            if forced_eps3 is not None:
                sq = run_chunks(
                    SquareSums(at, len(idx)), sub, at, sch, law, meter, progress=progress
                )
                responses = [forced(at.grid.times, s, forced_eps3, at.sampling.paths) for s in sq]
            for k, p in enumerate(idx):
                runs[p] = (at, found[k], sch, law, responses[k])
    runtime = time.perf_counter() - started
    return tuple(
        _result(points, p, *runs[p], runtime=runtime, meter=meter) for p in range(len(points))
    )


#: A run to a precision keeps its step's part below this share of the half-width asked for
#: (a fifth: then the step adds at most 20 % to the interval it must reach) ...
STEP_SHARE = 0.2
#: ... halving ``dt`` at most this many times (16 times the steps) to get there.
DT_HALVINGS = 4


def _step_for_targets(
    points: Points,
    cfg: EnsembleConfig,
    sch: Scheme,
    law: Noise | None,
    rules: tuple[StoppingRule, ...],
    meter: Meter,
) -> tuple[EnsembleConfig, tuple[StepPart, ...]]:
    """The settings the points run with, and their step parts: ``cfg``, or for a run to a
    precision whose step's part exceeds :data:`STEP_SHARE` of its target, ``dt`` halved
    until it does not (:data:`DT_HALVINGS` times at most, while the run fits)."""
    steps = step_parts(points, cfg, sch, law, meter)
    targets = [r.target_halfwidth for r in rules if r.target_halfwidth is not None]
    for _ in range(DT_HALVINGS):
        if not targets or max(s.value for s in steps) <= STEP_SHARE * min(targets):
            break
        finer = cfg.replace(grid=cfg.grid.finer(0.5))
        try:
            check_feasible(finer, len(points))
        except ParameterError:
            break
        cfg, steps = finer, step_parts(points, finer, sch, law, meter)
    return cfg, steps


def _result(
    points: Points,
    k: int,
    cfg: EnsembleConfig,
    r: PointEstimate,
    sch: Scheme,
    law: Noise | None,
    fr: ForcedResponse | None,
    *,
    runtime: float,
    meter: Meter,
) -> SimulationResult:
    look, seed, s = r.look, int(points.seed[k]), cfg.sampling
    if (look.paths and look.paths != s.paths) or seed != s.seed:
        cfg = cfg.replace(sampling=s.replace(paths=look.paths or s.paths, seed=seed))
    est = r.estimate
    return SimulationResult(
        growth_rate=est.growth_rate,
        ci95=est.ci95,
        stable=stable(est.ci95),
        estimator=r.estimator,
        estimator_reason=r.reason,
        params=dict(points.labels[k]),
        config=cfg,
        variant=sch.name,
        noise="none" if law is None else law.name,
        times=cfg.grid.times,
        log_mean_q=look.found.log_mean_q,
        group_log_mean_q=look.found.groups,
        estimate=est,
        plain=r.plain,
        diagnostics=r.diagnostics,
        forced=fr,
        runtime_s=runtime,
        compile_s=meter.compile_s,
        path_steps=meter.path_steps,
        stopped_because=look.stopped_because,
        looks=look.looks,
        decision=look.decision,
    )


def _forcing(forced: bool, eps3: Any) -> float | None:
    """The forcing amplitude of eq. (6) a run asks for: ``eps3`` checked when ``forced``, else
    ``None`` (the homogeneous eq. 8 alone)."""
    if not forced:
        return None
    if eps3 is None:
        raise ParameterError("eps3 = None: a forced run (eq. 6) needs the forcing amplitude")
    return float(check_real("eps3", eps3))


def simulate_batch(
    points: Any,
    *,
    paths: int = 4096,
    t_end: float = 1000.0,
    dt: float = 0.05,
    scheme: str | Scheme = "default",
    noise: str = "auto",
    estimator: str = "auto",
    seed: Any = 0,
    forced: bool = False,
    eps3: float | None = None,
    dtype: str = "float64",
    save_every: float = 1.0,
    progress: bool = True,
    window: tuple[float, float] | None = None,
    chunk: int = 8192,
    replicas: int | None = None,
    x0: Any = None,
    devices: Any = None,
    target_halfwidth: Any = None,
    decide: bool = False,
    max_paths: int | None = None,
    max_seconds: float | None = None,
    form: str = "auto",
) -> tuple[SimulationResult, ...]:
    """Growth rate of ``E[Q]`` for many systems of one dimension, or many points of eq. (8),
    one program per variant.

    ``points``: a sequence of :class:`analytic.LinearSystem` (or one), or eq. (8)'s points: a
    sequence of ``(eta, omega, b, Omega, gamma)`` tuples, an array of shape ``(n, 5)``, or a
    sequence of mappings with those keys.  All points share the step, the grid and the random
    paths (path ``i`` sees the same noise at every point: common random numbers), unless
    ``seed`` gives one seed a point.  See :func:`simulate` for the parameters.  Memory grows as
    ``n x chunk``: lower ``chunk`` for large charts. ``target_halfwidth`` may also be one value
    (or ``None``) per point; a sequential batch grows the points that need it, the others stop.

    Returns
    -------
    tuple of :class:`SimulationResult`, one per point, in order.
    """
    amplitude = _forcing(forced, eps3)
    subject = subject_of(points, seed, x0, scheme=scheme, form=form, eps3=amplitude)
    pts = subject.points
    cfg = make_config(
        pts, paths=paths, t_end=t_end, dt=dt, scheme=scheme, noise=noise, estimator=estimator,
        dtype=dtype, save_every=save_every, chunk=chunk, replicas=replicas, x0=subject.x0,
        window=window, devices=resolve_devices(devices),
    )  # fmt: skip
    rules = make_rules(
        len(pts), cfg.sampling.paths, target_halfwidth, decide, max_paths, max_seconds
    )
    return subject.named(run_points(pts, cfg, rules, progress=progress, forced_eps3=amplitude))


def simulate(
    system: Any = None,
    omega: float | None = None,
    b: float | None = None,
    Omega: float | None = None,
    gamma: float | None = None,
    *,
    eta: float | None = None,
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
    x0: Any = None,
    devices: Any = None,
    target_halfwidth: float | None = None,
    decide: bool = False,
    max_paths: int | None = None,
    max_seconds: float | None = None,
    form: str = "auto",
) -> SimulationResult:
    """Monte Carlo growth rate of ``E[Q]`` for one linear system, or for eq. (8) at one point.

    ``x' = [A0 + sum_k (A_k cos k psi + B_k sin k psi)] x``, ``psi = Omega t + phi + gamma W``,
    ``phi ~ U[0, 2 pi]``; ``Lambda = lim (1/t) log E[Q(t)]``, ``Q = x^T S x``: mean-square
    stable iff ``Lambda < 0`` (whatever S: every norm grows alike).  Eq. (8),
    ``th'' + eta th' + omega^2 [1 + b cos(psi)] th = 0`` with ``Q = th^2 + th th' + th'^2``, is
    ``simulate(mathieu(eta, omega, b, Omega, gamma))`` or, spelled with its five numbers,
    ``simulate(eta, omega, b, Omega, gamma)``: the same run, bit for bit.

    Parameters
    ----------
    system : :class:`analytic.LinearSystem`, or eq. (8)'s ``eta`` (then ``omega, b, Omega,
        gamma`` follow; ``eta=`` also works).
    paths : number of paths, ``>= 2`` (4096).
    t_end : end time; realised as a whole number of save intervals (1000).
    dt : time step, ``< t_end``, resolving the fastest motion: ``max(rho(A0), k_max Omega) dt
        <= 0.5`` (eq. 8: ``max(omega, Omega) dt``) (0.05).
    scheme : ``'default'`` (eq. 8's form: ``strang-3pt`` for gamma > 0, bias < 5e-5 at dt =
        0.05, ``yoshida4`` at gamma = 0; another system: the split step with three-point noise,
        :mod:`sdesim.systems.scheme`), or a variant: ``'strang'``, ``'strang-3pt'``, and for eq.
        (8)'s spelling also ``'euler'``, ``'milstein'``, ``'yoshida4'`` (docs/schemes.md).
    noise : ``'auto'`` (the variant's own: three-point for ``default``), ``'gaussian'`` or
        ``'three-point'`` (:mod:`sdesim.noise`).
    estimator : ``'plain'`` (log of the path average, jackknife interval), ``'robust'``
        (cloning groups, extrapolated in the population size), or ``'auto'``: plain unless its
        tail diagnostic fails (:func:`sdesim.estimators.needs_robust`), then robust.
    seed : non-negative integer; path ``i`` uses ``fold_in(key(seed), i)``.  For
        :func:`simulate_batch`, one seed a point may be given instead: the points then run
        independent paths, each point's those of a run of it alone with its seed (so
        replications of one ensemble run as one batch).
    forced : eq. (8) only: also integrate the forced eq. (6) with amplitude ``eps3`` and return
        the RMS response in ``result.forced`` (no renormalisation there; overflow raises
        :class:`SimulationOverflowError`).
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
    x0 : the initial state, n numbers (default ``(1, 0, ..., 0)``: eq. 8's ``th = 1, th' = 0``).
    devices : jax devices the paths are split over: ``None`` (default) for all of them, i.e.
        ``jax.devices()`` (every GPU; on CPU as many as ``jax_num_cpu_devices`` or
        ``XLA_FLAGS=--xla_force_host_platform_device_count=N`` made, set before jax starts;
        under ``jax.distributed``, the devices of every process), an int ``n`` for the first
        ``n``, or a sequence of ``jax.Device``. Results are bit-identical for every choice;
        under ``jax.distributed`` every process must make the same call and gets the result.
    target_halfwidth : run to a precision: add paths (doubling, look by look) until the 95%
        half-width is at most this (:mod:`sdesim.driver.sequential`), or a budget runs out.
    decide : run to a verdict: stop once the sign of the rate is settled at 95% over all the
        looks (``result.decision``).
    max_paths : budget of a sequential run, in paths per point (64 x ``paths``).
    max_seconds : budget of a sequential run, in wall-clock seconds (none).
    form : ``'auto'``: eq. (8)'s rotor step where the system has eq. (8)'s form and Q
        (:func:`sdesim.systems.points.ensemble_points`), the general split step otherwise;
        ``'general'`` forces the general step (cross-checks).

    A run of more than :data:`sdesim.driver.config.MAX_PATH_STEPS` path-steps, or one whose
    save grid would not fit in memory, is refused before anything is compiled.

    Returns
    -------
    SimulationResult
        For a system, ``params`` are its parameter values and ``system`` its name, dimension,
        parameters and the step's ``form`` (``"mathieu"`` or ``"general"``).

    Examples
    --------
    >>> r = simulate(0.005, 0.5, 0.1, 1.0, 0.5, paths=256, t_end=100.0, progress=False)
    >>> r.estimator, r.variant, r.ci95[0] < r.growth_rate < r.ci95[1]
    ('plain', 'strang-3pt', True)
    >>> from analytic import mathieu
    >>> s = simulate(mathieu(0.005, 0.5, 0.1, 1.0, 0.5), paths=256, t_end=100.0, progress=False)
    >>> s.growth_rate == r.growth_rate, s.system["form"]
    (True, 'mathieu')
    """
    subject = one_subject(system, eta, omega, b, Omega, gamma)
    (res,) = simulate_batch(
        [subject], paths=paths, t_end=t_end, dt=dt, scheme=scheme, noise=noise,
        estimator=estimator, seed=seed, forced=forced, eps3=eps3, dtype=dtype,
        save_every=save_every, progress=progress, window=window, chunk=chunk,
        replicas=replicas, x0=x0, devices=devices, target_halfwidth=target_halfwidth,
        decide=decide, max_paths=max_paths, max_seconds=max_seconds, form=form,
    )  # fmt: skip
    return res
