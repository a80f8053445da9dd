"""The settings of an ensemble run: built once from the public keywords, validated, frozen.

Three small records, each checked once by its own ``make`` and then passed whole:

- :class:`TimeGrid`: the step and the save grid, in whole steps (what a chunk program scans);
- :class:`Sampling`: which paths, from which state, in which precision, in what chunks and
  over which devices;
- :class:`Method`: the scheme, the noise law and the estimator asked for (each resolved per
  point later) and the fitting window.

:class:`EnsembleConfig` holds the three: the chunk programs take their grid from it (a
:class:`~sdesim.driver.programs.ProgramSpec` holds the :class:`TimeGrid` itself), the chunk
loop its sizes, the results keep it as their ``config``.  When a run stops is its fourth
part, one :class:`~sdesim.driver.sequential.StoppingRule` a point
(:func:`~sdesim.driver.sequential.make_rules`).  :func:`make_config` is the one place where the
public keywords become these records, with messages that name the parameter and its allowed
range, and where a run too large to be done is refused before anything is compiled
(:func:`check_feasible`).
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass, field, replace
from typing import Any, TypeVar, cast

import numpy as np

from analytic._validate import (
    ParameterError,
    check_choice,
    check_int,
    check_positive,
    check_real,
)
from sdesim.driver.points import Points
from sdesim.estimators import PopulationLayout, population_layout, window_mask
from sdesim.schemes import NOISE_CHOICES, SCHEME_CHOICES, Scheme

__all__ = [
    "EnsembleConfig",
    "TimeGrid",
    "Sampling",
    "Method",
    "make_config",
    "check_feasible",
    "planned_bytes",
    "MAX_PHASE_STEP",
    "MAX_PATH_STEPS",
]

#: ``max(omega, Omega) dt`` may not exceed this: a coarser step does not resolve the oscillation.
MAX_PHASE_STEP = 0.5
#: A run of more path-steps than this (paths x steps x points) is refused: about 14 hours at
#: 2e8 path-steps/s, the default scheme's speed on two CPU cores (benchmarks/RESULTS.md).
MAX_PATH_STEPS = 1e13
#: Share of the machine's memory a run may plan to use.
MEMORY_SHARE = 0.5
ESTIMATORS = ("auto", "plain", "robust")
DTYPES = ("float64", "float32")


_R = TypeVar("_R")


class _Record:
    """What the settings records share: a copy with some fields changed."""

    def replace(self: _R, **changes: Any) -> _R:
        """A copy with some fields changed (not validated again: for the driver's own use)."""
        return replace(cast(Any, self), **changes)


@dataclass(frozen=True)
class TimeGrid(_Record):
    """The time grid of a run, in whole steps: the paths advance by ``dt`` and are saved (and
    renormalised) every ``steps_per_save`` steps, ``n_save`` times.

    :meth:`make` builds it from the public keywords, checked; the constructor takes a grid
    already in whole steps as it is (the driver's own :meth:`finer` and :meth:`longer` ones).

    Attributes
    ----------
    dt : time step [model time].
    steps_per_save, n_save : the save grid is ``k steps_per_save dt``, ``k = 0 .. n_save``.
    """

    dt: float
    steps_per_save: int
    n_save: int

    @classmethod
    def make(cls, fastest: np.ndarray, t_end: Any, dt: Any, save_every: Any) -> TimeGrid:
        """The grid of the public ``t_end``, ``dt`` and ``save_every`` [model time], checked
        (``dt < t_end``, ``max(fastest) dt <= MAX_PHASE_STEP`` with ``fastest`` the points'
        fastest angular frequencies [rad/time], shape ``(P,)``; ``dt <= save_every <=
        t_end``) and rounded: ``save_every`` to whole steps, ``t_end`` to whole saves."""
        t_end = float(check_positive("t_end", t_end))
        dt = float(check_positive("dt", dt))
        if not dt < t_end:
            raise ParameterError(
                f"dt = {dt:g} is outside the allowed range: must be < t_end = {t_end:g}"
            )
        top = float(np.max(fastest))
        limit = MAX_PHASE_STEP / top
        if dt > limit:
            raise ParameterError(
                f"dt = {dt:g} is too coarse to resolve max(omega, Omega) = {top:g}: must be "
                f"<= {limit:g} (max(omega, Omega) dt <= {MAX_PHASE_STEP:g})"
            )
        if t_end / dt > MAX_PATH_STEPS:  # before any count is formed (1e-308 steps overflow)
            raise ParameterError(
                f"dt = {dt:g} with t_end = {t_end:g} asks for {t_end / dt:.3g} steps a path, "
                f"more than the {MAX_PATH_STEPS:.0e} path-steps a run may take: raise dt or "
                "lower t_end"
            )
        save_every = float(check_real("save_every", save_every, lo=dt, hi=t_end))
        steps = max(1, round(save_every / dt))
        return cls(dt, steps, max(1, round(t_end / (steps * dt))))

    @property
    def save_every(self) -> float:
        """The save interval [model time]."""
        return self.steps_per_save * self.dt

    @property
    def t_end(self) -> float:
        """The end time [model time], on the save grid."""
        return self.n_save * self.save_every

    @property
    def steps(self) -> int:
        """Steps per path."""
        return self.n_save * self.steps_per_save

    @functools.cached_property
    def times(self) -> np.ndarray:
        """The save grid, shape ``(n_save + 1,)`` (made once: every layer and result reads it)."""
        return np.arange(self.n_save + 1) * self.save_every

    def finer(self, f: float) -> TimeGrid:
        """The same save grid with the step ``f dt`` (``f = 1/2, 1/4``: whole steps a save)."""
        return TimeGrid(f * self.dt, round(self.steps_per_save / f), self.n_save)

    def longer(self) -> TimeGrid:
        """The grid of twice the saves: ``t_end`` doubled, the step and the saves' spacing kept."""
        return TimeGrid(self.dt, self.steps_per_save, 2 * self.n_save)


@dataclass(frozen=True)
class Sampling(_Record):
    """Which paths a run draws and how it computes them.

    Attributes
    ----------
    paths : paths per point.
    seed : the seed of every path's key (the first point's when each has its own: every
        result carries its own).
    x0 : the initial state of every path (eq. 8: ``(th, th')``; a system: ``x(0)``).
    dtype : ``'float64'`` or ``'float32'``.
    chunk : paths per compiled chunk, over all devices (a memory bound; no effect on results).
    devices : the jax devices the paths are split over (no effect on results either).
    """

    paths: int
    seed: int = 0
    x0: tuple[float, ...] = (1.0, 0.0)
    dtype: str = "float64"
    chunk: int = 8192
    devices: tuple[Any, ...] = field(default=(), repr=False)

    @classmethod
    def make(
        cls, paths: Any, chunk: Any, dtype: Any, x0: Any, devices: tuple[Any, ...], seed: int
    ) -> Sampling:
        """The public ``paths`` (``>= 2``), ``chunk`` (``>= 1``) and ``dtype``, checked; ``x0``
        (checked by the caller: eq. 8's and a system's differ), the devices (resolved,
        :func:`~sdesim.driver.mesh.resolve_devices`) and the seed (the points') as given."""
        return cls(
            paths=check_int("paths", paths, lo=2),
            chunk=check_int("chunk", chunk, lo=1),
            dtype=check_choice("dtype", dtype, DTYPES),
            x0=tuple(float(v) for v in x0),
            devices=devices,
            seed=seed,
        )


@dataclass(frozen=True)
class Method(_Record):
    """How the paths are stepped and their rate read: what was asked for, each choice
    resolved per point later (the scheme and noise law by the point's gamma,
    :func:`~sdesim.driver.runs.variants`; ``'auto'`` estimator by the plain run's tail
    diagnostic, :func:`~sdesim.driver.runs.choose_estimator`).

    Attributes
    ----------
    scheme : ``'default'``, a variant's name (:mod:`sdesim.schemes`) or a :class:`Scheme`;
        each point's result names the variant that ran.
    noise : the noise law (``'auto'``, ``'gaussian'``, ``'three-point'``).
    estimator : ``'auto'``, ``'plain'`` or ``'robust'``.
    replicas : groups of the cloning estimator (each a population of ``4 m`` paths and one of
        ``m``), or ``None`` for :func:`sdesim.estimators.population_layout`'s choice.
    window : the fitting window ``(t0, t1)`` [model time], or ``None`` for the second half of
        the grid.  Here, not in the :class:`TimeGrid`: the chunk programs, whose cache key
        holds the grid, never read it.
    """

    scheme: str | Scheme = "default"
    noise: str = "auto"
    estimator: str = "auto"
    replicas: int | None = None
    window: tuple[float, float] | None = None

    @classmethod
    def make(cls, scheme: Any, noise: Any, estimator: Any, replicas: Any, window: Any) -> Method:
        """The public ``scheme``, ``noise``, ``estimator`` (one of their names; a
        :class:`Scheme` as given) and ``replicas`` (``None`` or ``>= 2``), checked; ``window``
        as two floats (its range is checked against the grid, :func:`make_config`)."""
        if not isinstance(scheme, Scheme):
            scheme = check_choice("scheme", scheme, SCHEME_CHOICES)
        return cls(
            scheme=scheme,
            noise=check_choice("noise", noise, NOISE_CHOICES),
            estimator=check_choice("estimator", estimator, ESTIMATORS),
            replicas=None if replicas is None else check_int("replicas", replicas, lo=2),
            window=None if window is None else (float(window[0]), float(window[1])),
        )

    @property
    def scheme_name(self) -> str:
        """The scheme asked for, by name (``'default'`` or a variant's)."""
        return self.scheme.name if isinstance(self.scheme, Scheme) else self.scheme


@dataclass(frozen=True)
class EnsembleConfig(_Record):
    """How an ensemble is run (not where: the parameter points travel apart).

    Attributes
    ----------
    grid : the step and the save grid (:class:`TimeGrid`).
    sampling : the paths and how they are computed (:class:`Sampling`).
    method : the scheme, noise law, estimator and window asked for (:class:`Method`).
    """

    grid: TimeGrid
    sampling: Sampling
    method: Method

    @property
    def layout(self) -> PopulationLayout:
        """The cloning estimator's groups for these paths."""
        return population_layout(self.sampling.paths, self.method.replicas)

    def as_dict(self) -> dict[str, Any]:
        """The settings as plain values (devices as their count), for JSON and saved runs."""
        g, s, m = self.grid, self.sampling, self.method
        return {
            "scheme": m.scheme_name,
            "noise": m.noise,
            "dt": g.dt,
            "steps_per_save": g.steps_per_save,
            "n_save": g.n_save,
            "paths": s.paths,
            "chunk": s.chunk,
            "dtype": s.dtype,
            "seed": s.seed,
            "estimator": m.estimator,
            "replicas": m.replicas,
            "x0": list(s.x0),
            "window": None if m.window is None else list(m.window),
            "devices": len(s.devices),
            "t_end": g.t_end,
            "save_every": g.save_every,
        }


def make_config(
    points: Points,
    *,
    paths: Any,
    t_end: Any,
    dt: Any,
    devices: tuple[Any, ...],
    scheme: str | Scheme = "default",
    noise: str = "auto",
    estimator: str = "auto",
    dtype: str = "float64",
    save_every: Any = 1.0,
    chunk: Any = 8192,
    replicas: Any = None,
    x0: Any = (1.0, 0.0),
    window: Any = None,
    homogeneous: bool = True,
) -> EnsembleConfig:
    """The public keywords (for ``points`` already checked) as one :class:`EnsembleConfig`:
    each record checked by its ``make``, then what they must satisfy together (the cloning
    groups, :func:`check_feasible`, the window on the grid). The defaults are
    :func:`sdesim.simulate`'s; ``devices`` are resolved
    (:func:`~sdesim.driver.mesh.resolve_devices`).

    ``x0`` is the initial state, one number per state variable. ``homogeneous=False`` is for
    forced runs alone (eq. 6): they may start at rest and fit no growth rate. The seed is the
    points' (the first point's, when each has its own: every result carries its own).
    """
    grid = TimeGrid.make(points.fastest, t_end, dt, save_every)
    method = Method.make(scheme, noise, estimator, replicas, window)
    sampling = Sampling.make(paths, chunk, dtype, x0, devices, seed=int(points.seed[0]))
    cfg = EnsembleConfig(grid, sampling, method)
    if method.estimator == "robust":
        cfg.layout  # noqa: B018 - raises when the paths cannot make the cloning groups
    check_feasible(cfg, len(points))  # first: the window's check builds the save grid
    if homogeneous:
        if not any(sampling.x0):
            shown = ", ".join(f"{v:g}" for v in sampling.x0)
            raise ParameterError(f"x0 = ({shown}): the zero solution has no growth rate")
        window_mask(grid.times, method.window)  # the window must hold enough of the grid
    return cfg


def _memory_bytes() -> float:
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return 8e9


def planned_bytes(cfg: EnsembleConfig, n_points: int) -> float:
    """Memory a run plans to hold at once: the chunk's state and increments on the devices,
    the per-block statistics of one chunk and the host's accumulators (8 bytes a number)."""
    s = cfg.sampling
    chunk = min(s.chunk, s.paths) * n_points
    state = 12 * chunk  # state, coefficients and the loop's temporaries
    draws = 256 * 2 * chunk  # at most one Gaussian draw of 256 steps x 2 sub-intervals
    blocks = max(1, min(s.chunk, s.paths) // 128) * n_points
    groups = 2 * (cfg.method.replicas or 8)
    per_save = 3 * max(blocks, groups * n_points) + 3 * 32 * n_points
    return 8.0 * (state + draws + 2 * (cfg.grid.n_save + 1) * per_save)


def check_feasible(cfg: EnsembleConfig, n_points: int) -> None:
    """Refuse, before compiling, a run whose step count or memory cannot be met here."""
    g, paths = cfg.grid, cfg.sampling.paths
    path_steps = float(paths) * g.steps * n_points
    if path_steps > MAX_PATH_STEPS:
        hours = path_steps / 2e8 / 3600
        raise ParameterError(
            f"dt = {g.dt:g} with t_end = {g.t_end:g} and paths = {paths} asks for "
            f"{path_steps:.3g} path-steps ({g.steps:.3g} steps a path), more than the "
            f"{MAX_PATH_STEPS:.0e} allowed (about {hours:.3g} h at 2e8 path-steps/s, an "
            "extrapolation): raise dt or lower t_end or paths"
        )
    need, have = planned_bytes(cfg, n_points), MEMORY_SHARE * _memory_bytes()
    if need > have:
        raise ParameterError(
            f"save_every = {g.save_every:g} over t_end = {g.t_end:g} ({g.n_save} save "
            f"points) needs about {need / 1e9:.3g} GB, more than the {have / 1e9:.3g} GB this "
            "machine allows a run: raise save_every or lower t_end, chunk or the points"
        )
