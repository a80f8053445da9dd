"""The fragility curves' paths with jax: random crowds of the synchrony model with the walkers'
damping (the modal equation of :mod:`analytic.bridge.fragility`), one crowd a path, run by the
driver's mesh and chunk loop (:func:`sdesim.driver.loops.drive`), each path's peak lateral
acceleration kept on the fly.

Each crowd's walkers come in as arrays (drawn on the host by
:func:`analytic.bridge.fragility.draw_crowds`, padded with walkers that neither push nor
listen), gathered by the path's global index, so a path's numbers depend on its crowd and its
index only (not on the chunk or the number of devices).

The step is the synchrony paths' Heun predictor-corrector (:mod:`sdesim.bridge.synchrony_paths`)
written on each walker's phasor (cos Theta_i, sin Theta_i) instead of its angle: the free
rotation by Omega_i dt is a fixed rotor per walker (exact, as Heun is on a constant rate), the
coupling's increment delta a Cayley rotor ((1 - delta^2/4) + i delta) / (1 + delta^2/4), exact
in norm and within delta^3 / 12 of e^{i delta} (delta = C A dt, 3e-3 at 10 mm).  The phase
term A sin(Psi - Theta_i + alpha) is P cos Theta_i - Q sin Theta_i with
P = X cos(alpha) + (X' / Omega) sin(alpha) and Q = (X' / Omega) cos(alpha) - X sin(alpha),
so that no angle, no arctangent and no sine is evaluated in the loop: 5-10 times the walker
steps per second of the angle form on a CPU.

Two things keep the work down without changing a number.  The steps run in segments of
:data:`SEGMENT` inside a while loop that ends a block once every crowd of it is frozen (its
peak past the cap, so every comfort class is decided), and the walkers are padded to a short
ladder of sizes (:func:`padded_walkers`), with the chunk fixed at one block a device and the
phase lag an input rather than a constant, so that a handful of compiled programs serve every
crowd size and every input sample of a fragility run.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from analytic._validate import ParameterError
from analytic.bridge.fragility import Crowds
from sdesim.driver.loops import Meter, drive
from sdesim.driver.mesh import resolve_devices
from sdesim.driver.programs import PathAxis
from sdesim.noise import path_key

__all__ = [
    "BLOCK",
    "CAP_M_S2",
    "LADDER_RATIO",
    "LADDER_START",
    "PAD",
    "SEGMENT",
    "FragilityProgram",
    "padded_walkers",
    "peak_accelerations",
    "stack_crowds",
]

Array = Any  # a jax array

#: Paths per block: the unit of work whose compiled body is the same on any number of
#: devices (as in :mod:`sdesim.driver.mesh`); 64 crowds of a few hundred walkers are a few
#: ten thousand lanes a step, enough to keep a CPU core's vectors full.
BLOCK = 64
#: Walkers are padded to a multiple of this, so that crowd sizes close together share one
#: compiled program (at most 7 idle walkers a crowd).
PAD = 8
#: A path whose peak acceleration passes this [m/s^2] is frozen: ten times the largest comfort
#: limit (0.8 m/s^2), where every exceedance is decided, and long before a crowd past its
#: critical size (negative net damping) overflows.
CAP_M_S2 = 8.0
#: Steps a segment of the while loop runs before it asks whether a block is done: 250 steps
#: (5 s at dt = 0.02 s) make the check's cost nothing beside the steps, and lose at most 5 s of
#: a block's run once its last crowd froze.
SEGMENT = 250
#: The padded walker counts rise by this factor (rounded up to :data:`PAD`) from
#: :data:`LADDER_START`: 24, 40, 64, 96, 144, 216, 328, ...  A compiled program costs about a
#: second on a CPU, a padded walker a share of a step; at 1.5 a crowd carries 20 % idle
#: walkers on average and a run from 8 to 300 walkers compiles 6 programs (a factor 2 would
#: save one compilation for 30 % idle walkers).
LADDER_RATIO = 1.5
#: The least padded walker count: crowds of up to 24 walkers cost little however padded
#: (a tenth of a second for 32 crowds over 300 s), and two programs fewer compile.
LADDER_START = 24


@dataclass(frozen=True)
class FragilityProgram:
    """The chunk program: ``steps`` steps of ``dt`` [s] for a chunk of crowds of ``walkers``
    (padded) walkers each; per path its peak |q''| [m/s^2] and its final amplitude [m].
    ``gamma`` the phase noise per walker [1/sqrt(s)], ``cap`` the peak [m/s^2] past which a
    path is frozen (the phase lag is each crowd's input ``cos_alpha``, ``sin_alpha``)."""

    walkers: int
    steps: int
    dt: float
    gamma: float
    dtype: str
    cap: float = CAP_M_S2

    def out_layout(self) -> tuple[PathAxis, PathAxis]:
        """(peak acceleration, final amplitude), each ``(paths,)``."""
        return PathAxis(1, 0), PathAxis(1, 0)

    def build(self) -> Callable[..., tuple[Array, Array]]:
        one = _path(self)

        def body(params: Any, seeds: Array, idx: Array, valid: Array) -> tuple[Array, Array]:
            last = params["mass"].shape[0] - 1
            rows = idx.reshape(-1, BLOCK)

            def block(row: Array) -> tuple[Array, Array]:
                crowd = jax.tree_util.tree_map(lambda a: a[jnp.clip(row, 0, last)], params)
                return jax.vmap(one, in_axes=(0, None, 0))(crowd, seeds[0], crowd["path"])

            peak, amp = jax.lax.map(block, rows)
            return peak.reshape(-1), amp.reshape(-1)

        return body


def _cayley(c: Array, s: Array, d: Array) -> tuple[Array, Array]:
    """(c, s) turned by the Cayley rotor of angle ``d`` (module docstring)."""
    d2 = 0.25 * d * d
    inv = 1.0 / (1.0 + d2)
    cr, sr = (1.0 - d2) * inv, d * inv
    return c * cr - s * sr, s * cr + c * sr


def _path(p: FragilityProgram) -> Callable[[Any, Array, Array], tuple[Array, Array]]:
    """One crowd's path from rest: its peak acceleration and final amplitude.  The steps run
    :data:`SEGMENT` at a time while the crowd is not frozen (under ``vmap``, while any crowd
    of the block is not); a step past ``p.steps`` or of a frozen crowd keeps the state."""
    dt = p.dt
    noise = p.gamma * math.sqrt(dt)
    segments = -(-p.steps // SEGMENT)

    def one(crowd: Any, seed: Array, index: Array) -> tuple[Array, Array]:
        g, kap = crowd["force"], crowd["coupling"]
        rc, rs = crowd["rotor_c"], crowd["rotor_s"]
        ca, sa = crowd["cos_alpha"], crowd["sin_alpha"]
        M, B, K, W = crowd["mass"], crowd["damping"], crowd["stiffness"], crowd["omega"]
        key = path_key(seed, index)

        def acc(x: Array, v: Array, s: Array) -> Array:
            return (jnp.sum(g * s) - B * v - K * x) / M

        def rate(x: Array, v: Array, c: Array, s: Array) -> Array:
            u = v / W
            return kap * ((x * ca + u * sa) * c - (u * ca - x * sa) * s)

        def step(state: tuple[Array, ...], j: Array) -> tuple[tuple[Array, ...], None]:
            x, v, c, s, peak = state
            a, r = acc(x, v, s), rate(x, v, c, s)
            c0, s0 = c * rc - s * rs, s * rc + c * rs  # the free rotation, exact
            cp, sp = _cayley(c0, s0, dt * r)
            xp, vp = x + dt * v, v + dt * a
            a2, r2 = acc(xp, vp, sp), rate(xp, vp, cp, sp)
            c1, s1 = _cayley(c0, s0, 0.5 * dt * (r + r2))
            if p.gamma > 0:
                xi = jax.random.normal(jax.random.fold_in(key, j), c1.shape, c1.dtype)
                c1, s1 = _cayley(c1, s1, noise * xi)
            x1, v1 = x + 0.5 * dt * (v + vp), v + 0.5 * dt * (a + a2)
            peak1 = jnp.maximum(peak, jnp.abs(a))
            keep = (peak > p.cap) | (j >= p.steps)  # decided, or past the run: kept finite
            new = (x1, v1, c1, s1, peak1)
            return tuple(jnp.where(keep, o, n) for o, n in zip(state, new, strict=True)), None

        def segment(carry: tuple[Array, tuple[Array, ...]]) -> tuple[Array, tuple[Array, ...]]:
            i, state = carry
            state, _ = jax.lax.scan(step, state, i * SEGMENT + jnp.arange(SEGMENT))
            return i + 1, state

        def going(carry: tuple[Array, tuple[Array, ...]]) -> Array:
            i, state = carry
            return (i < segments) & (state[4] <= p.cap)

        zero = jnp.zeros((), g.dtype)
        start = (zero, zero, crowd["cos0"], crowd["sin0"], zero)
        _, (x, v, _, _, peak) = jax.lax.while_loop(going, segment, (jnp.int32(0), start))
        return peak, jnp.sqrt(x * x + (v / W) ** 2)

    return one


def padded_walkers(n: int) -> int:
    """The walkers a crowd of ``n`` is padded to: the least of the ladder
    :data:`LADDER_START`, then each :data:`LADDER_RATIO` times the last rounded up to
    :data:`PAD`, that holds ``n``."""
    w = LADDER_START
    while w < n:
        w = PAD * math.ceil(w * LADDER_RATIO / PAD)
    return w


def stack_crowds(parts: list[Crowds], walkers: int | None = None) -> Crowds:
    """The crowds of ``parts`` one after the other, each padded to ``walkers`` (default the
    largest crowd's) with idle walkers: no force, no coupling, phi 0, at rest."""
    n = max(c.force_n.shape[1] for c in parts) if walkers is None else walkers

    def cat(name: str) -> np.ndarray:
        arrays = [getattr(c, name) for c in parts]
        if arrays[0].ndim == 1:  # one a crowd
            return np.concatenate(arrays)
        # an idle walker: zero force, coupling, frequency, phase, shape, damping and gait
        return np.concatenate([np.pad(a, ((0, 0), (0, n - a.shape[1]))) for a in arrays])

    names = ("force_n", "coupling_per_m_s", "natural_rad_s", "phase0", "mass_kg",
             "damping_n_s_m", "omega_rad_s", "phi", "walker_damping_n_s_m", "gait_hz")  # fmt: skip
    stiff = np.concatenate(
        [np.broadcast_to(c.stiffness_n_m, c.mass_kg.shape) for c in parts]
    )  # one a crowd: input samples may move the mode's stiffness
    return Crowds(stiffness_n_m=stiff, **{k: cat(k) for k in names})


def _params(
    crowds: Crowds, dt: float, alpha: np.ndarray, width: int, dtype: str
) -> dict[str, np.ndarray]:
    """The program's inputs from a :class:`~analytic.bridge.fragility.Crowds`, the walkers
    padded to ``width`` with idle ones (no force, no coupling, at rest); ``alpha`` the phase
    lag of each crowd [rad], shape ``(crowds,)``."""
    k, n = crowds.force_n.shape
    pad = ((0, 0), (0, width - n))

    def walkers(a: np.ndarray, fill: float) -> np.ndarray:
        return np.pad(a, pad, constant_values=fill).astype(dtype)

    return {
        "force": walkers(crowds.force_n, 0.0),
        "coupling": walkers(crowds.coupling_per_m_s, 0.0),
        "rotor_c": walkers(np.cos(crowds.natural_rad_s * dt), 1.0),
        "rotor_s": walkers(np.sin(crowds.natural_rad_s * dt), 0.0),
        "cos0": walkers(np.cos(crowds.phase0), 1.0),
        "sin0": walkers(np.sin(crowds.phase0), 0.0),
        "mass": crowds.mass_kg.astype(dtype),
        "damping": crowds.damping_n_s_m.astype(dtype),
        "stiffness": np.broadcast_to(crowds.stiffness_n_m, (k,)).astype(dtype),
        "omega": crowds.omega_rad_s.astype(dtype),
        "path": np.arange(k, dtype=np.uint32),  # the noise's key: the crowd's own index
        "cos_alpha": np.cos(alpha).astype(dtype),
        "sin_alpha": np.sin(alpha).astype(dtype),
    }


class _Peaks:
    """The paths' peak accelerations and final amplitudes, chunk by chunk (the tail's extra
    paths dropped): what :func:`sdesim.driver.loops.drive` fills."""

    label, unit = "sdesim fragility", "fragility chunk"

    def __init__(self, paths: int):
        self.done, self.total, self.offset = 0, paths, 0
        self.peak: list[np.ndarray] = []
        self.amplitude: list[np.ndarray] = []

    def absorb(self, first: int, out: tuple[np.ndarray, np.ndarray], valid: np.ndarray) -> None:
        peak, amp = out
        self.peak.append(np.asarray(peak)[valid])
        self.amplitude.append(np.asarray(amp)[valid])


def peak_accelerations(
    crowds: Crowds,
    *,
    t_end_s: float,
    dt_s: float,
    alpha_rad: float | np.ndarray,
    gamma: float = 0.0,
    seed: int = 0,
    dtype: str = "float64",
    devices: Any = None,
    cap_m_s2: float = CAP_M_S2,
    walkers: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Each crowd's peak lateral acceleration at the antinode over ``t_end_s`` from rest
    [m/s^2] and its final amplitude [m], shape ``(crowds,)``.  A crowd whose peak passes
    ``cap_m_s2`` is frozen there (its peak is then the first step's past the cap).
    ``alpha_rad``: the phase lag [rad], one or one a crowd; ``walkers``: pad every crowd to
    this many walkers (default :func:`padded_walkers` of the crowd's size), so that runs of
    different sizes share one compiled program."""
    k, n = crowds.force_n.shape
    w = float(np.max(crowds.omega_rad_s))
    fastest = float(np.max(np.abs(crowds.natural_rad_s)))
    if dt_s * max(w, fastest) > 0.5:
        raise ParameterError(
            f"fragility.dt_s = {dt_s:g} is outside the allowed range: must be below "
            f"0.5 / Omega = {0.5 / max(w, fastest):.3g} s to resolve the mode and the walkers"
        )
    steps = max(1, round(t_end_s / dt_s))
    if steps * n * k > 1e12:
        raise ParameterError(f"{steps * n * k:.2g} walker-steps: more than the 1e12 allowed")
    width = padded_walkers(n) if walkers is None else walkers
    if width < n or width % PAD:
        raise ParameterError(f"walkers = {width} must be a multiple of {PAD} and hold {n}")
    devs = resolve_devices(devices)
    chunk = BLOCK * len(devs)
    program = FragilityProgram(width, steps, float(dt_s), gamma, dtype, float(cap_m_s2))
    alpha = np.broadcast_to(np.asarray(alpha_rad, float), (k,))
    peaks, amps = [], []
    with jax.enable_x64(dtype == "float64"):
        params = _params(crowds, dt_s, alpha, width, dtype)
        seeds = np.array([seed], np.uint32)
        # one chunk of crowds a call, the last padded by repeating its last crowd: every
        # call has the same shapes, so one compiled program serves every run of this width
        for first in range(0, k, chunk):
            rows = np.minimum(np.arange(first, first + chunk), k - 1)
            acc = _Peaks(min(chunk, k - first))
            part = {name: a[rows] for name, a in params.items()}
            drive(acc, program, devs, part, seeds, chunk, Meter(), progress=False)
            peaks.append(np.concatenate(acc.peak))
            amps.append(np.concatenate(acc.amplitude))
    return np.concatenate(peaks), np.concatenate(amps)
