"""The synchrony model's paths (eq. 1 of :mod:`sdesim.bridge.synchrony`) with jax: walkers and
paths as array axes, one key per path from its global index, run by the driver's mesh and chunk
loop (:func:`sdesim.driver.loops.drive`: blocks of paths split over the devices and the
processes, the output gathered to every process), so that a path's numbers depend on the seed
and its index only (not on the chunk, the number of devices or of processes).

The step is Heun's predictor-corrector on the drift; the additive phase noise is exact.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from analytic._validate import ParameterError, check_int, check_positive
from sdesim.bridge.synchrony import SynchronyModel
from sdesim.driver.loops import Meter, drive
from sdesim.driver.mesh import resolve_devices
from sdesim.driver.programs import PathAxis
from sdesim.noise import path_key

__all__ = ["BLOCK", "CrowdProgram", "CrowdRun", "simulate_crowd"]

Array = Any  # a jax array (jax ships no precise types for them)


def _amplitude(m: SynchronyModel, x: Array, v: Array) -> Array:
    """A of X = A sin(Psi), X' = A Omega_0 cos(Psi)."""
    return jnp.sqrt(x * x + (v / m.omega_rad_s) ** 2)


def _rhs(m: SynchronyModel, x: Array, v: Array, th: Array, om: Array) -> tuple[Array, Array, Array]:
    """Drift of eq. (1) for one path: (X', V', Theta')."""
    amp = _amplitude(m, x, v)
    psi = jnp.arctan2(x, v / m.omega_rad_s)
    force = m.G_n * jnp.sum(jnp.sin(th))
    dv = (force - m.damping_n_s_m * v - m.stiffness_n_m * x) / m.modal_mass_kg
    dth = om + m.C_per_m_s * amp * jnp.sin(psi - th + m.alpha_rad)
    return v, dv, dth


#: Paths per block: the unit of work whose compiled body is the same on any number of devices,
#: so that the numbers do not depend on them (as in :mod:`sdesim.driver.mesh`).
BLOCK = 4


@dataclass(frozen=True)
class CrowdProgram:
    """The chunk program of eq. (1) for the driver's mesh and chunk loop
    (:func:`sdesim.driver.loops.drive`): a chunk of paths, whole blocks of :data:`BLOCK` on
    every device, each path's amplitude and order parameter every ``save_every`` steps."""

    model: SynchronyModel
    pedestrians: int
    dt: float
    steps: int
    save_every: int
    dtype: str

    def out_layout(self) -> tuple[PathAxis, PathAxis]:
        """(amplitude, order), each ``(paths, saves)``."""
        return PathAxis(2, 0), PathAxis(2, 0)

    def build(self) -> Callable[..., tuple[Array, Array]]:
        one = _path(self.model, self.pedestrians, self.dt, self.steps, self.save_every, self.dtype)
        block = jax.vmap(one, in_axes=(None, 0))

        def body(params: Any, seeds: Array, idx: Array, valid: Array) -> tuple[Array, Array]:
            # blocks of BLOCK paths: one compiled block body for every device and chunk
            rows = idx.reshape(-1, BLOCK)
            amp, order = jax.lax.map(lambda row: block(seeds[0], row), rows)
            return amp.reshape(idx.shape[0], -1), order.reshape(idx.shape[0], -1)

        return body


def _path(
    m: SynchronyModel, n: int, dt: float, steps: int, save_every: int, dtype: str
) -> Callable[[Array, Array], tuple[Array, Array]]:
    """One path of eq. (1): amplitude and order parameter every ``save_every`` steps."""
    dt_ = jnp.asarray(dt, dtype)
    sq = jnp.asarray(math.sqrt(dt) * m.gamma, dtype)
    n_save = steps // save_every

    def one(seed: Array, index: Array) -> tuple[Array, Array]:
        key = path_key(seed, index)
        k_om, k_th, k_w = jax.random.split(jax.random.fold_in(key, 7), 3)
        om = m.centre_rad_s + m.sigma_rad_s * jax.random.normal(k_om, (n,), dtype)
        th = jax.random.uniform(k_th, (n,), dtype, maxval=2 * math.pi)
        x = jnp.zeros((), dtype)
        v = jnp.zeros((), dtype)

        def step(state: tuple[Array, Array, Array], j: Array) -> tuple[Any, None]:
            x, v, th = state
            # Heun's predictor-corrector on the drift; the phase noise is additive (exact)
            a1, b1, c1 = _rhs(m, x, v, th, om)
            xp, vp, tp = x + dt_ * a1, v + dt_ * b1, th + dt_ * c1
            a2, b2, c2 = _rhs(m, xp, vp, tp, om)
            x = x + 0.5 * dt_ * (a1 + a2)
            v = v + 0.5 * dt_ * (b1 + b2)
            th = th + 0.5 * dt_ * (c1 + c2)
            if m.gamma > 0:
                th = th + sq * jax.random.normal(jax.random.fold_in(k_w, j), (n,), dtype)
            return (x, v, th), None

        def save(state: tuple[Array, Array, Array], s: Array) -> tuple[Any, Any]:
            state, _ = jax.lax.scan(step, state, s * save_every + jnp.arange(save_every))
            x, v, th = state
            amp = _amplitude(m, x, v)
            order = jnp.abs(jnp.mean(jnp.exp(1j * th)))
            return state, (amp, order)

        _, (amp, order) = jax.lax.scan(save, (x, v, th), jnp.arange(n_save))
        return amp, order

    return one


@dataclass(frozen=True)
class CrowdRun:
    """Paths of eq. (1) for one crowd: ``amplitude`` [m] and ``order`` (|<e^{i Theta}>|) at
    ``times`` [s], shape (paths, len(times))."""

    pedestrians: int
    times: np.ndarray
    amplitude: np.ndarray
    order: np.ndarray


def _save_grid(
    m: SynchronyModel, n: int, paths: int, t_end_s: float, dt_s: float, save_every_s: float
) -> tuple[int, int]:
    """(steps per save, steps) of a run, its step and size checked first."""
    if dt_s * m.omega_rad_s > 0.5:
        raise ParameterError(
            f"dt_s = {dt_s:g} is outside the allowed range: must be below 0.5 / Omega_0 = "
            f"{0.5 / m.omega_rad_s:.3g} s to resolve the mode"
        )
    every = max(1, round(save_every_s / dt_s))
    steps = every * max(1, round(t_end_s / (every * dt_s)))
    if steps * n * paths > 1e12:
        raise ParameterError(
            f"pedestrians = {n}, paths = {paths}, t_end_s = {t_end_s:g}: "
            f"{steps * n * paths:.2g} walker-steps, more than the 1e12 allowed"
        )
    return every, steps


def simulate_crowd(
    m: SynchronyModel,
    pedestrians: int,
    *,
    paths: int = 64,
    t_end_s: float | None = None,
    dt_s: float | None = None,
    save_every_s: float = 2.0,
    seed: int = 0,
    chunk: int = 64,
    dtype: str = "float64",
    devices: Any = None,
) -> CrowdRun:
    """Simulate eq. (1) from rest (deck still, phases uniform, frequencies drawn per path).

    ``t_end_s`` [s] (default 600) and ``dt_s`` [s] (default 0.02) are the run's length and step.
    """
    n = check_int("pedestrians", pedestrians, lo=1, hi=100_000)
    paths = check_int("paths", paths, lo=1)
    t_end_s = float(check_positive("t_end_s", 600.0 if t_end_s is None else t_end_s))
    dt_s = float(check_positive("dt_s", 0.02 if dt_s is None else dt_s))
    every, steps = _save_grid(m, n, paths, t_end_s, dt_s, save_every_s)
    devs = resolve_devices(devices)
    unit = BLOCK * len(devs)  # whole blocks on every device
    chunk = unit * max(1, -(-min(chunk, paths) // unit))
    acc = _CrowdPaths(paths)
    program = CrowdProgram(m, n, dt_s, steps, every, dtype)
    with jax.enable_x64(dtype == "float64"):
        drive(acc, program, devs, (), np.array([seed], np.uint32), chunk, Meter(), progress=False)
    times = dt_s * every * np.arange(1, steps // every + 1)
    return CrowdRun(n, times, np.concatenate(acc.amplitude), np.concatenate(acc.order))


class _CrowdPaths:
    """The paths' amplitude and order parameter, chunk by chunk (the tail's extra paths,
    beyond ``paths``, dropped): what :func:`sdesim.driver.loops.drive` fills."""

    label, unit, offset = "sdesim crowd", "crowd chunk", 0

    def __init__(self, paths: int):
        self.done, self.total = 0, paths
        self.amplitude: list[np.ndarray] = []
        self.order: list[np.ndarray] = []

    def absorb(self, first: int, out: tuple[np.ndarray, np.ndarray], valid: np.ndarray) -> None:
        amp, order = out
        self.amplitude.append(np.asarray(amp)[valid])
        self.order.append(np.asarray(order)[valid])
