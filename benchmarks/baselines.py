"""Peer implementations of the same Monte Carlo job, for the benchmarks (not part of sdesim).

Every baseline integrates eq. (8)

    th'' + eta th' + omega^2 [1 + b cos(psi)] th = 0,   psi = Omega t + phi + gamma W(t)

from ``th = 1, th' = 0``, ``phi ~ U[0, 2 pi)``, and its run returns the per-batch sums of
``Q = th^2 + th th' + th'^2`` on the save grid ``0, S, 2 S, ..., T``, shape ``(32, T / S + 1)``,
so that all of them go through the same estimator (:func:`benchmarks.problem.estimate`).  No
renormalisation: at the benchmark point ``E[Q]`` stays far from overflow over T = 1000.

Each one is written the way a user of that tool would write it first: Euler-Maruyama with
per-step normals (jax ``lax.scan``, numba ``prange``, numpy), diffrax's ``diffeqsolve`` (Euler
and ShARK, with a virtual Brownian tree or an unsafe Brownian path), and a numba Strang-split
loop (the Gaussian split step, for a like-for-like compiled-loop comparison).  One more is the
figure for sdesim to approach: the plain-jax Euler loop with three-point increments from raw
bits and a polynomial cosine.  The jax ones (diffrax included) split their paths over the same
CPU devices as sdesim (``shard_map``); numba's ``prange`` runs one thread per core.

Every factory returns a :class:`Prepared`: ``compile()`` apart from ``run()``.  Call both inside
``jax.enable_x64(dtype == "float64")``.  Extra dependencies: ``pip install .[bench]``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import jax
import jax.numpy as jnp
import numpy as np

from benchmarks.problem import BATCHES, POINT, batch_sums

__all__ = [
    "Prepared",
    "diffrax_solver",
    "jax_scan_em",
    "jax_scan_em_three_point",
    "kernel_float_types",
    "numba_loop",
    "numpy_loop",
    "shark_b0_bias",
]


@dataclass(frozen=True)
class Prepared:
    """One peer run of one size.  ``compile()`` returns the seconds a cold process spends
    compiling it (numba: its first compilation in this process, recorded); ``run()`` returns
    the ``(32, saves + 1)`` batch sums of Q."""

    compile: Callable[[], float]
    run: Callable[[], np.ndarray]


def save_grid(t_end: int, dt: float, save_every: float) -> tuple[int, int]:
    """(saves, steps per save) of a run: whole steps between saves, whole saves to ``t_end``."""
    return round(t_end / save_every), round(save_every / dt)


# --------------------------------------------------------------------------- plain jax


def _on_devices(per_device, paths: int, devices: int) -> Prepared:
    """``per_device(key, n) -> (saves + 1, n)`` run on ``devices`` CPU devices by ``shard_map``,
    each on its own ``paths / devices`` paths (a user's first scale-out), compiled ahead of time."""
    from jax.sharding import Mesh
    from jax.sharding import PartitionSpec as P

    devs = jax.devices()[:devices]
    n = paths // len(devs)
    mesh = Mesh(np.asarray(devs), ("p",))

    def body(ids):
        return per_device(jax.random.fold_in(jax.random.key(0), ids[0]), n)

    fn = jax.jit(
        jax.shard_map(body, mesh=mesh, in_specs=P("p"), out_specs=P(None, "p"), check_vma=False)
    )
    ids = jnp.arange(len(devs), dtype=jnp.uint32)
    exe: list = []

    def compile_() -> float:
        started = time.perf_counter()
        exe[:] = [fn.lower(ids).compile()]
        return time.perf_counter() - started

    return Prepared(compile_, lambda: batch_sums(np.asarray(exe[0](ids))))


def jax_scan_em(
    paths: int,
    t_end: int,
    dt: float,
    dtype: str = "float64",
    devices: int = 1,
    save_every: float = 1.0,
) -> Prepared:
    """A plain ``lax.scan`` Euler-Maruyama loop with one ``jax.random.normal`` per step, its paths
    split over ``devices`` CPU devices."""
    p = POINT
    saves, steps = save_grid(t_end, dt, save_every)

    def per_device(key, n):
        k0, k1 = jax.random.split(key)
        dty = jnp.dtype(dtype)
        psi = jax.random.uniform(k0, (n,), dtype=dty, maxval=2 * math.pi)
        th = jnp.ones((n,), dty)
        v = jnp.zeros((n,), dty)

        def step(carry, i):
            th, v, psi = carry
            z = jax.random.normal(jax.random.fold_in(k1, i), (n,), dtype=dty)
            acc = -p["eta"] * v - p["omega"] ** 2 * (1 + p["b"] * jnp.cos(psi)) * th
            return (
                th + dt * v,
                v + dt * acc,
                psi + p["Omega"] * dt + p["gamma"] * math.sqrt(dt) * z,
            ), None

        def save(carry, j):
            carry, _ = jax.lax.scan(step, carry, j * steps + jnp.arange(steps))
            th, v, _ = carry
            return carry, th * th + th * v + v * v

        _, qs = jax.lax.scan(save, (th, v, psi), jnp.arange(saves))
        return jnp.concatenate([jnp.ones((1, n), dty), qs])

    return _on_devices(per_device, paths, devices)


def _poly_cos(x):
    """``cos x`` to float64 round-off: reduce to ``r`` in ``[-pi, pi]``, then the Taylor
    polynomial of degree 30 in ``r`` (remainder ``pi^32 / 32! < 1e-18``), by Horner in ``r^2``."""
    r = x - (2 * math.pi) * jnp.round(x / (2 * math.pi))
    u = r * r
    acc = jnp.ones_like(u) * ((-1) ** 15 / math.factorial(30))
    for k in range(14, -1, -1):
        acc = acc * u + (-1) ** k / math.factorial(2 * k)
    return acc


def jax_scan_em_three_point(
    paths: int,
    t_end: int,
    dt: float,
    dtype: str = "float64",
    devices: int = 1,
    save_every: float = 1.0,
) -> Prepared:
    """The plain-jax loop at its cheapest: Euler-Maruyama on ``(th, th', psi)`` with three-point
    increments from ``jax.random.bits`` (16 bits a step, one draw per save interval) and a
    polynomial cosine, its paths split over ``devices`` CPU devices."""
    p = POINT
    saves, steps = save_grid(t_end, dt, save_every)
    thr = 10923  # P(+-a) = thr / 2^16, ~1/6

    def per_device(key, n):
        k0, k1 = jax.random.split(key)
        dty = jnp.dtype(dtype)
        psi = jax.random.uniform(k0, (n,), dtype=dty, maxval=2 * math.pi)
        th = jnp.ones((n,), dty)
        v = jnp.zeros((n,), dty)
        sd = p["gamma"] * math.sqrt(dt) * math.sqrt(3.0)

        def step(carry, u):
            th, v, psi = carry
            xi = (u >= 65536 - thr).astype(dty) - (u < thr).astype(dty)
            acc = -p["eta"] * v - p["omega"] ** 2 * (1 + p["b"] * _poly_cos(psi)) * th
            return (th + dt * v, v + dt * acc, psi + p["Omega"] * dt + sd * xi), None

        def save(carry, j):
            bits = jax.random.bits(jax.random.fold_in(k1, j), ((steps + 1) // 2, n), jnp.uint32)
            u = jnp.concatenate([bits & 0xFFFF, bits >> 16])[:steps]
            carry, _ = jax.lax.scan(step, carry, u)
            th, v, _ = carry
            return carry, th * th + th * v + v * v

        _, qs = jax.lax.scan(save, (th, v, psi), jnp.arange(saves))
        return jnp.concatenate([jnp.ones((1, n), dty), qs])

    return _on_devices(per_device, paths, devices)


# --------------------------------------------------------------------------- diffrax


def diffrax_solver(
    paths: int,
    t_end: int,
    dt: float,
    solver: str = "euler",
    brownian: str = "unsafe",
    dtype: str = "float64",
    devices: int = 1,
    save_every: float = 1.0,
) -> Prepared:
    """``diffeqsolve`` vmapped over each device's paths, the paths split over ``devices`` CPU
    devices; ``solver`` 'euler' or 'shark' (additive-noise SRK, needs space-time Levy area),
    ``brownian`` 'unsafe' (UnsafeBrownianPath) or 'vbt' (VirtualBrownianTree, tol = dt / 2)."""
    import diffrax as dfx

    p = POINT
    saves, _ = save_grid(t_end, dt, save_every)
    levy = dfx.SpaceTimeLevyArea if solver == "shark" else dfx.BrownianIncrement

    def one(key):
        dty = jnp.dtype(dtype)

        def drift(t, y, args):
            th, v, psi = y[0], y[1], y[2]
            acc = -p["eta"] * v - p["omega"] ** 2 * (1 + p["b"] * jnp.cos(psi)) * th
            return jnp.stack([v, acc, jnp.asarray(p["Omega"], dty)])

        def diffusion(t, y, args):
            return jnp.asarray([[0.0], [0.0], [p["gamma"]]], dty)

        k0, k1 = jax.random.split(key)
        phi = jax.random.uniform(k0, (), dtype=dty, maxval=2 * math.pi)
        if brownian == "vbt":
            bm = dfx.VirtualBrownianTree(
                0.0, float(t_end), tol=dt / 2, shape=(1,), key=k1, levy_area=levy
            )
        else:
            bm = dfx.UnsafeBrownianPath(shape=(1,), key=k1, levy_area=levy)
        sol = dfx.diffeqsolve(
            dfx.MultiTerm(dfx.ODETerm(drift), dfx.ControlTerm(diffusion, bm)),
            dfx.Euler() if solver == "euler" else dfx.ShARK(),
            0.0,
            float(t_end),
            dt0=dt,
            y0=jnp.asarray([1.0, 0.0, phi], dty),
            saveat=dfx.SaveAt(ts=save_every * jnp.arange(saves + 1.0, dtype=dty)),
            max_steps=int(round(t_end / dt)) + 16,
            adjoint=dfx.ForwardMode() if brownian != "vbt" else dfx.RecursiveCheckpointAdjoint(),
        )
        th, v = sol.ys[:, 0], sol.ys[:, 1]
        return th * th + th * v + v * v

    return _on_devices(lambda key, n: jax.vmap(one)(jax.random.split(key, n)).T, paths, devices)


def shark_b0_bias(h: float) -> float:
    """diffrax ShARK on one deterministic path at b = 0: rate of Q minus the exact -eta
    [1/time].  Its oscillator part only (the phase's noise adds its own): a lower bound on the
    scheme's bias, for planning a run, never reported as the run's error."""
    import diffrax as dfx

    eta, w = POINT["eta"], POINT["omega"]

    def f(t, y, args):
        return jnp.stack([y[1], -eta * y[1] - w * w * y[0], jnp.asarray(1.0)])

    bm = dfx.UnsafeBrownianPath(shape=(1,), key=jax.random.key(0), levy_area=dfx.SpaceTimeLevyArea)
    terms = dfx.MultiTerm(dfx.ODETerm(f), dfx.ControlTerm(lambda t, y, a: jnp.zeros((3, 1)), bm))
    t_end, tt = 2000.0, np.linspace(1000.0, 2000.0, 2001)
    with jax.enable_x64(True):
        sol = dfx.diffeqsolve(
            terms,
            dfx.ShARK(),
            0.0,
            t_end,
            dt0=h,
            y0=jnp.asarray([1.0, 0.0, 0.0]),
            saveat=dfx.SaveAt(ts=jnp.asarray(tt)),
            max_steps=int(t_end / h) + 16,
            adjoint=dfx.ForwardMode(),
        )
        th, v = np.asarray(sol.ys[:, 0]), np.asarray(sol.ys[:, 1])
    return float(np.polyfit(tt, np.log(th * th + th * v + v * v), 1)[0] + eta)


# --------------------------------------------------------------------------- numba

_TWO_PI = 2 * math.pi  # a global: numba folds it into the kernel as a constant


def _numba_kernels():
    """The two loops; every variable holds the array's dtype: the draws (float64 from numba's
    ``np.random``) are cast as they are drawn, so a float32 run computes in float32
    (:func:`kernel_float_types` checks it)."""
    import numba as nb

    @nb.njit(parallel=True, fastmath=False, cache=False)
    def em(paths, saves, steps, dt, eta, w2, w2b, Om, gsq, seed, out):
        f = out.dtype.type
        for g in nb.prange(BATCHES):
            np.random.seed(seed + g)  # per-thread generator state, reseeded per batch
            for _i in range(g, paths, BATCHES):
                th, v = f(1.0), f(0.0)
                psi = f(np.random.random()) * f(_TWO_PI)
                out[0, g] += th * th
                for j in range(saves):
                    for _ in range(steps):
                        acc = -eta * v - (w2 + w2b * np.cos(psi)) * th
                        th, v = th + dt * v, v + dt * acc
                        psi = psi + Om * dt + gsq * f(np.random.standard_normal())
                    out[j + 1, g] += th * th + th * v + v * v

    @nb.njit(parallel=True, fastmath=False, cache=False)
    def strang(paths, saves, steps, e11, e12, e21, e22, kick, half, gsq, seed, out):
        f = out.dtype.type
        for g in nb.prange(BATCHES):
            np.random.seed(seed + g)
            for _i in range(g, paths, BATCHES):
                th, v = f(1.0), f(0.0)
                psi = f(np.random.random()) * f(_TWO_PI)
                out[0, g] += th * th
                for j in range(saves):
                    for _ in range(steps):
                        psi = psi + half + gsq * f(np.random.standard_normal())
                        kc = kick * np.cos(psi)
                        v = v - kc * th
                        th, v = e11 * th + e12 * v, e21 * th + e22 * v
                        v = v - kc * th
                        psi = psi + half + gsq * f(np.random.standard_normal())
                    out[j + 1, g] += th * th + th * v + v * v

    return {"euler": em, "strang": strang}


_KERNELS: dict = {}
_COMPILE_S: dict[tuple[str, str], float] = {}


def _numba_args(scheme: str, dt: float, dtype: str) -> tuple:
    """The kernel's floating arguments, in ``dtype``."""
    p, t = POINT, np.dtype(dtype).type
    if scheme == "euler":
        vals = [dt, p["eta"], p["omega"] ** 2, p["omega"] ** 2 * p["b"], p["Omega"]]
        return tuple(t(x) for x in [*vals, p["gamma"] * math.sqrt(dt)])
    from sdesim.schemes import damped_flow

    with jax.enable_x64(True):
        e = [float(x) for x in damped_flow(jnp.float64(p["eta"]), jnp.float64(p["omega"]), dt)]
    kick, half = 0.5 * dt * p["b"] * p["omega"] ** 2, 0.5 * dt * p["Omega"]
    return tuple(t(x) for x in [*e, kick, half, p["gamma"] * math.sqrt(dt / 2)])


def _numba_kernel(scheme: str, dtype: str):
    """The kernel for ``scheme``, compiled for ``dtype`` (its first compilation timed)."""
    if not _KERNELS:
        _KERNELS.update(_numba_kernels())
    kern = _KERNELS[scheme]
    if (scheme, dtype) not in _COMPILE_S:
        started = time.perf_counter()
        kern(BATCHES, 1, 1, *_numba_args(scheme, 0.05, dtype), 0, np.zeros((2, BATCHES), dtype))
        _COMPILE_S[scheme, dtype] = time.perf_counter() - started
    return kern


def kernel_float_types(scheme: str, dtype: str) -> set[str]:
    """The floating types numba gave the arithmetic (every binary operation) of the kernel for
    ``scheme`` compiled for ``dtype``: ``{'float32'}`` for a float32 loop that really is one."""
    from numba.core import types

    kern = _numba_kernel(scheme, dtype)
    found: set[str] = set()
    for sig, res in kern.overloads.items():
        if str(sig[-1].dtype) != dtype:
            continue
        for name, ty in res.type_annotation.typemap.items():
            if "binop" in name and isinstance(ty, types.Float):
                found.add(str(ty))
    return found


def numba_loop(
    paths: int,
    t_end: int,
    dt: float,
    dtype: str = "float64",
    seed: int = 0,
    scheme: str = "euler",
    save_every: float = 1.0,
) -> Prepared:
    """A numba ``prange`` loop over batches of paths (one thread per core), per-step normals;
    ``scheme`` 'euler' (Euler-Maruyama) or 'strang' (the Gaussian split step)."""
    saves, steps = save_grid(t_end, dt, save_every)

    def run() -> np.ndarray:
        out = np.zeros((saves + 1, BATCHES), dtype=dtype)
        kern = _numba_kernel(scheme, dtype)
        kern(paths, saves, steps, *_numba_args(scheme, dt, dtype), seed, out)
        return out.T.astype(np.float64)

    def compile_() -> float:
        _numba_kernel(scheme, dtype)
        return _COMPILE_S[scheme, dtype]

    return Prepared(compile_, run)


# --------------------------------------------------------------------------- numpy


def numpy_loop(
    paths: int,
    t_end: int,
    dt: float,
    dtype: str = "float64",
    seed: int = 0,
    save_every: float = 1.0,
) -> Prepared:
    """Euler-Maruyama vectorised over paths, a Python loop over steps (one core)."""
    p = POINT
    saves, steps = save_grid(t_end, dt, save_every)

    def run() -> np.ndarray:
        rng = np.random.default_rng(seed)
        psi = rng.uniform(0, 2 * np.pi, paths).astype(dtype)
        th = np.ones(paths, dtype)
        v = np.zeros(paths, dtype)
        qs = np.empty((saves + 1, paths), dtype)
        qs[0] = 1.0
        c = [np.dtype(dtype).type(x) for x in (p["eta"], p["omega"] ** 2, p["b"], p["Omega"])]
        sq, h = np.dtype(dtype).type(p["gamma"] * math.sqrt(dt)), np.dtype(dtype).type(dt)
        for j in range(saves):
            for _ in range(steps):
                acc = -c[0] * v - c[1] * (1 + c[2] * np.cos(psi)) * th
                th, v = th + h * v, v + h * acc
                psi += c[3] * h + sq * rng.standard_normal(paths, dtype=dtype)
            qs[j + 1] = th * th + th * v + v * v
        return batch_sums(qs)

    return Prepared(lambda: 0.0, run)
