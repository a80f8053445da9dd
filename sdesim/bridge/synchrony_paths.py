"""The synchrony model's paths (eq. 1 of :mod:`sdesim.bridge.synchrony`) with jax: walkers and
paths as array axes, one key per path from its crowd's seed and its index in the crowd, run by
the driver's mesh and chunk loop (:func:`sdesim.driver.loops.drive`: blocks of paths split over
the devices and the processes, the output gathered to every process), so that a path's numbers
depend on its seed, its index and the walker width it runs at only (not on the chunk, the
number of devices or of processes).

The step is Heun's predictor-corrector on the drift, written (as in
:mod:`sdesim.bridge.fragility_paths`) on each walker's phasor (cos Theta_i, sin Theta_i)
instead of its angle: the free rotation by Omega_i dt is a fixed rotor per walker (exact, as
the angle form's is), the coupling's increment delta a Cayley rotor
((1 - delta^2/4) + i delta) / (1 + delta^2/4), exact in norm and within delta^3 / 12 of
e^{i delta}: a different discretisation of the same order (two in dt) as the angle form's.
The phase term A sin(Psi - Theta_i + alpha) is P cos Theta_i - Q sin Theta_i with
P = X cos(alpha) + (X' / Omega_0) sin(alpha), Q = (X' / Omega_0) cos(alpha) - X sin(alpha), so
no arctangent and no sine is evaluated in the loop.  The phase noise, where gamma > 0, is a
Cayley rotor of its Gaussian increment (its angle 2 arctan(xi / 2), within xi^3 / 12 of xi).

A crowd's walkers are padded to a multiple of :data:`PAD` with walkers that neither push nor
listen (a mask on the walker's index), and the crowd's size is an input, not a constant, so
that crowds of different sizes run in one compiled program: :func:`simulate_crowds` runs a
whole sweep's crowds at its largest crowd's width.  Every walker's draws come from its own key
(the path's, folded with the walker's index; the noise from one key per step and group of
:data:`PAD` walkers), so a walker's frequency, phase and noise do not depend on the width.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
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

__all__ = [
    "BLOCK",
    "PAD",
    "CrowdProgram",
    "CrowdRun",
    "initial_walkers",
    "padded_walkers",
    "simulate_crowd",
    "simulate_crowds",
]

Array = Any  # a jax array (jax ships no precise types for them)

#: Paths per block: the unit of work whose compiled body is the same on any number of devices,
#: so that the numbers do not depend on them (as in :mod:`sdesim.driver.mesh`); 32 paths of a
#: few hundred walkers are enough lanes a step to keep a CPU core's vectors busy.
BLOCK = 32
#: Walkers are padded to a multiple of this (the noise's group of walkers too).
PAD = 8


def padded_walkers(n: int) -> int:
    """The width a crowd of ``n`` walkers runs at: ``n`` rounded up to :data:`PAD`."""
    return PAD * max(1, -(-n // PAD))


@dataclass(frozen=True)
class CrowdProgram:
    """The chunk program of eq. (1) for the driver's mesh and chunk loop
    (:func:`sdesim.driver.loops.drive`): a chunk of paths, whole blocks of :data:`BLOCK` on
    every device, each path's amplitude and order parameter every ``save_every`` steps.  Its
    inputs are per path: ``seed`` and ``index`` (the path's key) and ``n``, the crowd's size
    (at most ``walkers``, the padded width)."""

    model: SynchronyModel
    walkers: int
    dt: float
    steps: int
    save_every: int
    dtype: str

    def out_layout(self) -> tuple[PathAxis, PathAxis]:
        """(amplitude, order), each ``(paths, saves)``."""
        return PathAxis(2, 0), PathAxis(2, 0)

    def build(self) -> Callable[..., tuple[Array, Array]]:
        one = _path(self)

        def body(params: Any, seeds: Array, idx: Array, valid: Array) -> tuple[Array, Array]:
            last = params["n"].shape[0] - 1

            def block(row: Array) -> tuple[Array, Array]:
                r = jnp.clip(row, 0, last)
                return jax.vmap(one)(params["seed"][r], params["index"][r], params["n"][r])

            # blocks of BLOCK paths: one compiled block body for every device and chunk
            amp, order = jax.lax.map(block, idx.reshape(-1, BLOCK))
            return amp.reshape(idx.shape[0], -1), order.reshape(idx.shape[0], -1)

        return body


def _cayley(c: Array, s: Array, d: Array) -> tuple[Array, Array]:
    """(c, s) turned by the Cayley rotor of angle ``d`` (module docstring)."""
    d2 = 0.25 * d * d
    inv = 1.0 / (1.0 + d2)
    cr, sr = (1.0 - d2) * inv, d * inv
    return c * cr - s * sr, s * cr + c * sr


def initial_walkers(p: CrowdProgram, seed: Array, index: Array) -> tuple[Array, ...]:
    """A path's walkers: each one's frequency Omega_i [rad/s] and initial phasor, each from
    its own key, and the key of the path's phase noise."""
    m, w, dtype = p.model, p.walkers, p.dtype
    k_init, k_w = jax.random.split(jax.random.fold_in(path_key(seed, index), 7))
    k_om, k_th = jax.random.split(k_init)
    ids = jnp.arange(w, dtype=jnp.uint32)
    z = jax.vmap(lambda i: jax.random.normal(jax.random.fold_in(k_om, i), (), dtype))(ids)
    u = jax.vmap(lambda i: jax.random.uniform(jax.random.fold_in(k_th, i), (), dtype))(ids)
    th = 2 * math.pi * u
    return m.centre_rad_s + m.sigma_rad_s * z, jnp.cos(th), jnp.sin(th), k_w


def _path(p: CrowdProgram) -> Callable[[Array, Array, Array], tuple[Array, Array]]:
    """One path of eq. (1) from rest: amplitude and order parameter every ``save_every``
    steps, the phasor step of the module docstring."""
    m, dt, w = p.model, p.dt, p.walkers
    W, M, B, K = m.omega_rad_s, m.modal_mass_kg, m.damping_n_s_m, m.stiffness_n_m
    ca, sa = math.cos(m.alpha_rad), math.sin(m.alpha_rad)
    noise = m.gamma * math.sqrt(dt)

    def one(seed: Array, index: Array, n: Array) -> tuple[Array, Array]:
        om, c, s, k_w = initial_walkers(p, seed, index)
        live = jnp.arange(w) < n  # the padding's walkers neither push nor listen
        g = jnp.where(live, m.G_n, 0.0).astype(p.dtype)
        kap = jnp.where(live, m.C_per_m_s, 0.0).astype(p.dtype)
        rc, rs = jnp.cos(om * dt), jnp.sin(om * dt)

        def acc(x: Array, v: Array, s: Array) -> Array:
            return (jnp.sum(g * s) - B * v - K * x) / M

        def rate(x: Array, v: Array, c: Array, s: Array) -> Array:
            u = v / W
            return kap * ((x * ca + u * sa) * c - (u * ca - x * sa) * s)

        def kicks(j: Array) -> Array:
            kj = jax.random.fold_in(k_w, j)

            def draw(q: Array) -> Array:
                return jax.random.normal(jax.random.fold_in(kj, q), (PAD,), p.dtype)

            return jax.vmap(draw)(jnp.arange(w // PAD, dtype=jnp.uint32)).reshape(w)

        def step(state: tuple[Array, ...], j: Array) -> tuple[tuple[Array, ...], None]:
            x, v, c, s = state
            a, r = acc(x, v, s), rate(x, v, c, s)
            c0, s0 = c * rc - s * rs, s * rc + c * rs  # the free rotation, exact
            cp, sp = _cayley(c0, s0, dt * r)
            xp, vp = x + dt * v, v + dt * a
            a2, r2 = acc(xp, vp, sp), rate(xp, vp, cp, sp)
            c1, s1 = _cayley(c0, s0, 0.5 * dt * (r + r2))
            if m.gamma > 0:
                c1, s1 = _cayley(c1, s1, noise * kicks(j))
            return (x + 0.5 * dt * (v + vp), v + 0.5 * dt * (a + a2), c1, s1), None

        def save(state: tuple[Array, ...], i: Array) -> tuple[Any, Any]:
            state, _ = jax.lax.scan(step, state, i * p.save_every + jnp.arange(p.save_every))
            x, v, c, s = state
            amp = jnp.sqrt(x * x + (v / W) ** 2)
            order = jnp.hypot(jnp.sum(jnp.where(live, c, 0.0)), jnp.sum(jnp.where(live, s, 0.0)))
            return state, (amp, order / n)

        zero = jnp.zeros((), p.dtype)
        _, (amp, order) = jax.lax.scan(
            save, (zero, zero, c, s), jnp.arange(p.steps // p.save_every)
        )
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
    walkers: int | None = None,
) -> CrowdRun:
    """Simulate eq. (1) from rest (deck still, phases uniform, frequencies drawn per path).

    ``t_end_s`` [s] (default 600) and ``dt_s`` [s] (default 0.02) are the run's length and step;
    ``walkers``: the width to run at (default :func:`padded_walkers` of the crowd).
    """
    (run,) = simulate_crowds(
        m, [pedestrians], seeds=[seed], paths=paths, t_end_s=t_end_s, dt_s=dt_s,
        save_every_s=save_every_s, chunk=chunk, dtype=dtype, devices=devices, walkers=walkers,
    )  # fmt: skip
    return run


def simulate_crowds(
    m: SynchronyModel,
    pedestrians: Sequence[int],
    *,
    seeds: Sequence[int],
    paths: int = 64,
    t_end_s: float | None = None,
    dt_s: float | None = None,
    save_every_s: float = 2.0,
    chunk: int = 64,
    dtype: str = "float64",
    devices: Any = None,
    walkers: int | None = None,
) -> list[CrowdRun]:
    """:func:`simulate_crowd` of each crowd of ``pedestrians`` with its seed of ``seeds``, all
    in one compiled program at the width ``walkers`` (default the largest crowd's, padded)."""
    crowd = [check_int("pedestrians", n, lo=1, hi=100_000) for n in pedestrians]
    paths = check_int("paths", paths, lo=1)
    if len(seeds) != len(crowd) or not crowd:
        raise ParameterError("seeds: one a crowd, and at least one crowd")
    t_end_s = float(check_positive("t_end_s", 600.0 if t_end_s is None else t_end_s))
    dt_s = float(check_positive("dt_s", 0.02 if dt_s is None else dt_s))
    every, steps = _save_grid(m, max(crowd), paths * len(crowd), t_end_s, dt_s, save_every_s)
    width = padded_walkers(max(crowd)) if walkers is None else walkers
    if width < max(crowd) or width % PAD:
        raise ParameterError(f"walkers = {width} must be a multiple of {PAD} and hold {crowd}")
    devs = resolve_devices(devices)
    unit = BLOCK * len(devs)  # whole blocks on every device
    chunk = unit * max(1, -(-min(chunk, paths * len(crowd)) // unit))
    program = CrowdProgram(m, width, dt_s, steps, every, dtype)
    amp, order = _run(program, devs, crowd, seeds, paths, chunk)
    times = dt_s * every * np.arange(1, steps // every + 1)
    return [
        CrowdRun(n, times, amp[k * paths : (k + 1) * paths], order[k * paths : (k + 1) * paths])
        for k, n in enumerate(crowd)
    ]


def _run(
    program: CrowdProgram,
    devs: Any,
    crowd: list[int],
    seeds: Sequence[int],
    paths: int,
    chunk: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Every crowd's paths one after the other, one chunk a call: each call's inputs have the
    chunk's shapes (the last chunk's tail repeats its last path), so one compiled program
    serves every crowd and every chunk."""
    params = {
        "seed": np.repeat(np.asarray(seeds, np.uint32), paths),
        "index": np.tile(np.arange(paths, dtype=np.uint32), len(crowd)),
        "n": np.repeat(np.asarray(crowd, np.int32), paths),
    }
    total = paths * len(crowd)
    acc = _CrowdPaths(total)
    with jax.enable_x64(program.dtype == "float64"):
        for first in range(0, total, chunk):
            rows = np.minimum(np.arange(first, first + chunk), total - 1)
            part = _CrowdPaths(min(chunk, total - first))
            sub = {name: a[rows] for name, a in params.items()}
            drive(part, program, devs, sub, np.zeros(1, np.uint32), chunk, Meter(), progress=False)
            acc.amplitude += part.amplitude
            acc.order += part.order
    return np.concatenate(acc.amplitude), np.concatenate(acc.order)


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
