"""What an ensemble run returns: its settings in one field, its statistics beside them."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sdesim.driver.config import EnsembleConfig
from sdesim.estimators import GrowthRateEstimate, TailDiagnostics
from sdesim.model import lateral_displacement_mm

__all__ = ["ForcedResponse", "SimulationResult", "SimulationOverflowError", "stable", "forced"]


class SimulationOverflowError(ArithmeticError):
    """A forced run (eq. 6, no renormalisation) overflowed: the message says when."""


@dataclass(frozen=True)
class ForcedResponse:
    """RMS response of the forced eq. (6) over paths, on the save grid.

    Attributes
    ----------
    times : shape ``(T,)`` [model time].
    rms_theta : shape ``(T,)``, ``sqrt(E[th(t)^2])`` [rad]; convert to lateral deck displacement
        with :meth:`displacement_mm`.
    eps3 : forcing amplitude used.
    paths : number of paths.
    """

    times: np.ndarray
    rms_theta: np.ndarray
    eps3: float
    paths: int

    def displacement_mm(self, l1_sin_theta0: float) -> np.ndarray:
        """RMS lateral displacement of the deck centre [mm]
        (:func:`sdesim.model.lateral_displacement_mm`)."""
        return lateral_displacement_mm(self.rms_theta, l1_sin_theta0)

    def as_dict(self) -> dict[str, Any]:
        """The curve as JSON-ready lists, and its last value."""
        return {
            "eps3": self.eps3,
            "paths": self.paths,
            "times": np.asarray(self.times).tolist(),
            "rms_theta": np.asarray(self.rms_theta).tolist(),
            "rms_theta_final": float(self.rms_theta[-1]),
        }

    def format(self) -> str:
        """The response at the end of the run, in words."""
        return (
            f"forced eq. (6), eps3 = {self.eps3:g}: RMS theta at t = {float(self.times[-1]):g} "
            f"is {float(self.rms_theta[-1]):.4g} rad ({self.paths} paths)"
        )


@dataclass(frozen=True)
class SimulationResult:
    """Monte Carlo estimate of the growth rate of ``E[Q]`` at one parameter point.

    Attributes
    ----------
    growth_rate : estimate of ``Lambda`` [1/time].
    ci95 : 95% interval ``(low, high)``.
    stable : ``True`` if the interval lies below 0, ``False`` above, ``None`` if it holds 0.
    estimator : ``'plain'`` or ``'robust'``, the one used.
    estimator_reason : why (for ``'auto'``: the tail diagnostic).
    params : ``{'eta', 'omega', 'b', 'Omega', 'gamma'}``.
    config : the run's settings (:class:`~sdesim.driver.EnsembleConfig`), shared by the
        points of a batch; ``paths``, ``t_end``, ``dt``, ``save_every``, ``scheme``,
        ``seed``, ``dtype`` read through to its grid, sampling and method.
    variant : the scheme variant that ran this point (``'strang-3pt'``, ``'yoshida4'``, ...).
    noise : the noise law it ran with (``'three-point'``, ``'gaussian'``, ``'none'``).
    times : shape ``(T,)``, the save grid ``0, save_every, ..., t_end``.
    log_mean_q : shape ``(T,)``, ``log E[Q](t)`` of the estimator used.
    group_log_mean_q : shape ``(G, T)``, per-batch (plain) or per-replica (robust) curves.
    estimate : the full :class:`~sdesim.estimators.GrowthRateEstimate` used.
    plain : the plain estimate (also when the robust one was used, for comparison).
    diagnostics : tail diagnostics of the plain run at the window's end.
    forced : the forced response when ``forced=True``, else ``None``.
    runtime_s : wall time of the call that made it (all its points; compilation included).
    compile_s : the part of ``runtime_s`` spent compiling.
    path_steps : path-steps that call simulated (all points and runs).
    stopped_because : why the ensemble stopped (:data:`sdesim.driver.sequential.REASONS`):
        ``'paths'`` for a fixed ensemble; for a sequential one ``'target_halfwidth'``,
        ``'decided'``, ``'systematic'`` (the step's part alone exceeds the target),
        ``'window'`` (the window's transient holds the target or the verdict, also after
        ``t_end`` grew: :data:`sdesim.driver.api.T_DOUBLINGS`), ``'max_paths'`` or ``'max_seconds'``. ``paths`` is then the paths it used.
    looks : looks the sequential rule took (1 for a fixed ensemble).
    system : a linear system's run (:func:`sdesim.simulate` of a system): its ``name``,
        ``dimension`` and ``parameters``; ``None`` for eq. (8)'s built-in path.
    t_end_asked : where the window's transient held a sequential run (``'window'``), the
        ``t_end`` asked for, which the run doubled (``t_end`` is the time it ran); else
        ``None``.
    decision : for ``decide``: ``verdict`` ('stable', 'unstable', 'undecided'), its ``level``
        and ``interval`` (Bonferroni over ``looks_planned``), and for an undecided run
        ``paths_needed`` (extrapolated); else ``None``.
    """

    growth_rate: float
    ci95: tuple[float, float]
    stable: bool | None
    estimator: str
    estimator_reason: str
    params: dict[str, float]
    config: EnsembleConfig = field(repr=False)
    variant: str
    noise: str
    times: np.ndarray = field(repr=False)
    log_mean_q: np.ndarray = field(repr=False)
    group_log_mean_q: np.ndarray = field(repr=False)
    estimate: GrowthRateEstimate = field(repr=False)
    plain: GrowthRateEstimate | None = field(repr=False)
    diagnostics: TailDiagnostics | None = field(repr=False)
    forced: ForcedResponse | None = field(repr=False, default=None)
    runtime_s: float = field(repr=False, default=float("nan"))
    compile_s: float = field(repr=False, default=0.0)
    path_steps: float = field(repr=False, default=0.0)
    stopped_because: str = "paths"
    looks: int = field(repr=False, default=1)
    decision: dict | None = field(repr=False, default=None)
    system: dict[str, Any] | None = field(repr=False, default=None)
    t_end_asked: float | None = field(repr=False, default=None)

    @property
    def half_width(self) -> float:
        return 0.5 * (self.ci95[1] - self.ci95[0])

    @property
    def path_steps_per_s(self) -> float:
        """Throughput of the call, compilation apart."""
        run = self.runtime_s - self.compile_s
        return self.path_steps / run if run > 0 else float("nan")

    paths = property(lambda self: self.config.sampling.paths, doc="paths per point")
    t_end = property(lambda self: self.config.grid.t_end, doc="end time, on the save grid")
    dt = property(lambda self: self.config.grid.dt, doc="time step")
    save_every = property(lambda self: self.config.grid.save_every, doc="save interval")
    scheme = property(lambda self: self.config.method.scheme_name, doc="the scheme asked for")
    seed = property(lambda self: self.config.sampling.seed, doc="seed")
    dtype = property(lambda self: self.config.sampling.dtype, doc="float64 or float32")

    def as_dict(self) -> dict[str, Any]:
        """What ``sdesim simulate --json`` prints: what the run found (the keys a saved run
        keeps as its ``result``), what it was asked to do (its ``parameters``), its timings."""
        e = self.estimate
        out: dict[str, Any] = {
            "growth_rate": self.growth_rate,
            "ci95": list(self.ci95),
            "stable": self.stable,
            "estimator_reason": self.estimator_reason,
            "window": list(e.window),
            "half_width": self.half_width,
            "systematic": e.systematic,
            "error_budget": e.budget.as_dict(),
            "stopped_because": self.stopped_because,
            "looks": self.looks,
            "decision": self.decision,
            "population_bias": e.population_bias,
            "t_end_asked": self.t_end_asked,
            **self.params,
            "paths": self.paths,
            "t_end": self.t_end,
            "dt": self.dt,
            "scheme": self.scheme,
            "estimator": self.estimator,
            "seed": self.seed,
            "dtype": self.dtype,
            "save_every": self.save_every,
            "scheme_variant": self.variant,
            "noise": self.noise,
            "devices": len(self.config.sampling.devices),
            "runtime_s": self.runtime_s,
            "compile_s": self.compile_s,
            "path_steps_per_s": self.path_steps_per_s,
        }
        if self.forced is not None:
            out["forced_rms_theta_final"] = float(self.forced.rms_theta[-1])
            out["eps3"] = self.forced.eps3
        if self.system is not None:
            out["system"] = self.system
        return out

    def format(self) -> str:
        """The rate, its interval and verdict, the run's settings and timings, in words."""
        verdict = {True: "stable", False: "UNSTABLE", None: "undecided (interval straddles 0)"}
        lines = [
            f"growth rate {self.growth_rate:+.6g}  95% [{self.ci95[0]:+.6g}, "
            f"{self.ci95[1]:+.6g}]  {verdict[self.stable]}",
            f"  {self.paths} paths, T = {self.t_end:g}, dt = {self.dt:g}, scheme {self.scheme} "
            f"({self.variant}, {self.noise} noise), estimator {self.estimator} "
            f"({self.estimator_reason}), seed {self.seed}",
            f"  {self.estimate.budget.format()}",
            f"  {self.runtime_s:.3g} s ({self.compile_s:.2g} s compiling), "
            f"{self.path_steps_per_s:.3g} path-steps/s",
        ]
        if self.t_end_asked is not None:
            lines.append(
                f"  t_end grown from {self.t_end_asked:g} to {self.t_end:g}: the window's "
                "transient held the interval"
            )
        if self.stopped_because != "paths":
            lines.append(f"  sequential: stopped after {self.looks} look(s): {self._why_stopped()}")
        if self.forced is not None:
            lines.append(f"  {self.forced.format()}")
        return "\n".join(lines)

    def _why_stopped(self) -> str:
        """Why a sequential run stopped, in words (and its verdict with ``decide``)."""
        hw = self.half_width
        text = {
            "target_halfwidth": f"half-width {hw:.3g} reached the target",
            "decided": "the sign is settled",
            "systematic": (
                f"the interval's systematic part {self.estimate.systematic:.3g} alone is wider "
                "than the target: more paths cannot help (refine dt or lengthen t_end)"
            ),
            "window": (
                f"the window's transient {self.estimate.budget.window:.3g} alone holds the "
                "interval: more paths cannot help, a longer t_end would"
            ),
            "max_paths": f"the budget of {self.paths} paths ran out at half-width {hw:.3g}",
            "max_seconds": f"the time budget ran out at {self.paths} paths, half-width {hw:.3g}",
        }[self.stopped_because]
        d = self.decision
        if d is not None:
            lo, hi = d["interval"]
            text += f"; verdict {d['verdict']} ({d['level']:.2%} interval [{lo:+.3g}, {hi:+.3g}])"
            if d["verdict"] == "undecided":
                need = d["paths_needed"]
                text += "; undecided within the budget" + (
                    f": about {need:.3g} paths would decide it if the rate stays (extrapolated)"
                    if need is not None
                    else ": no number of paths would (the rate is within its systematic part)"
                )
        return text


def stable(ci: tuple[float, float]) -> bool | None:
    """The verdict of an interval: below 0 stable, above 0 unstable, else ``None``."""
    if ci[1] < 0:
        return True
    if ci[0] > 0:
        return False
    return None


def forced(times: np.ndarray, mean_sq: np.ndarray, eps3: float, paths: int) -> ForcedResponse:
    """The :class:`ForcedResponse` of ``E[th^2]`` on the grid, or the overflow as an error."""
    bad = ~np.isfinite(mean_sq)
    if np.any(bad):
        t_bad = float(times[np.argmax(bad)])
        raise SimulationOverflowError(
            f"the forced response (eq. 6) overflowed at t = {t_bad:g}: forced runs are not "
            "renormalised (the equation is affine), so use them for stable points or moderate "
            "growth; shorten t_end, or use dtype='float64'"
        )
    return ForcedResponse(times=times, rms_theta=np.sqrt(mean_sq), eps3=eps3, paths=paths)
