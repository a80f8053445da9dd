"""Peer implementations of the same Monte Carlo job, for the benchmarks (not part of sdesim).

Every baseline integrates eq. (8)

    th'' + eta th' + omega^2 [1 + b cos(psi)] th = 0,   psi = Omega t + phi + gamma W(t)

from ``th = 1, th' = 0``, ``phi ~ U[0, 2 pi)``, and returns the per-batch sums of
``Q = th^2 + th th' + th'^2`` at every whole time unit, shape ``(32, T + 1)``, so that all of
them go through the same estimator (:func:`sdesim.estimators.plain_estimate`). No
renormalisation: at the benchmark point ``E[Q]`` stays far from overflow over T = 1000.

Each one is written the way a user of that tool would write it first: Euler-Maruyama with
per-step normals (jax ``lax.scan`` on the same devices as sdesim, numba ``prange``, numpy),
diffrax's ``diffeqsolve`` (Euler and ShARK, with a virtual Brownian tree or an unsafe Brownian
path), and a numba Strang-split loop (the Gaussian split step, for a like-for-like
compiled-loop comparison).  One more is the figure for sdesim to approach: the plain-jax
Euler loop with three-point increments from raw bits and a polynomial cosine.
Extra dependencies: ``pip install .[bench]`` (numba, diffrax).
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np

BATCHES = 32
POINT = dict(eta=0.005, omega=0.5, b=0.1, Omega=1.0, gamma=0.5)


def _batch_sum(q: np.ndarray) -> np.ndarray:
    """``(T + 1, paths)`` -> ``(32, T + 1)``; path ``i`` goes to batch ``i mod 32``."""
    q = np.asarray(q, dtype=np.float64)
    out = np.zeros((BATCHES, q.shape[0]))
    for g in range(BATCHES):
        out[g] = q[:, g::BATCHES].sum(axis=1)
    return out


# --------------------------------------------------------------------------- plain jax


def _on_devices(per_device, paths: int, devices: int):
    """``per_device(key, n) -> (T + 1, n)`` run on ``devices`` CPU devices by ``shard_map``,
    each on its own ``paths / devices`` paths (a user's first scale-out)."""
    from jax.sharding import Mesh
    from jax.sharding import PartitionSpec as P

    devs = jax.devices()[:devices]
    n = paths // len(devs)
    mesh = Mesh(np.asarray(devs), ("p",))

    def body(ids):
        return per_device(jax.random.fold_in(jax.random.key(0), ids[0]), n)

    run = jax.jit(
        jax.shard_map(body, mesh=mesh, in_specs=P("p"), out_specs=P(None, "p"), check_vma=False)
    )
    ids = jnp.arange(len(devs), dtype=jnp.uint32)
    return lambda: run(ids)


def jax_scan_em(paths: int, t_end: int, dt: float, dtype: str = "float64", devices: int = 1):
    """A plain ``lax.scan`` Euler-Maruyama loop with one ``jax.random.normal`` per step, its paths
    split over ``devices`` CPU devices.

    Returns ``run() -> (T + 1, paths)`` array of Q (call it once to compile, then time it).
    """
    p = POINT
    steps = round(1.0 / dt)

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

        _, qs = jax.lax.scan(save, (th, v, psi), jnp.arange(t_end))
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
    paths: int, t_end: int, dt: float, dtype: str = "float64", devices: int = 1
):
    """The plain-jax loop at its cheapest: Euler-Maruyama on ``(th, th', psi)`` with three-point
    increments from ``jax.random.bits`` (16 bits a step, one draw per save interval) and a
    polynomial cosine, its paths split over ``devices`` CPU devices.  ``run() -> (T + 1, paths)``.
    """
    p = POINT
    steps = round(1.0 / dt)
    a = math.sqrt(3.0)
    thr = 10923  # P(+-a) = thr / 2^16, ~1/6

    def per_device(key, n):
        k0, k1 = jax.random.split(key)
        dty = jnp.dtype(dtype)
        psi = jax.random.uniform(k0, (n,), dtype=dty, maxval=2 * math.pi)
        th = jnp.ones((n,), dty)
        v = jnp.zeros((n,), dty)
        sd = p["gamma"] * math.sqrt(dt) * a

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

        _, qs = jax.lax.scan(save, (th, v, psi), jnp.arange(t_end))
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
    seed: int = 0,
):
    """``diffeqsolve`` vmapped over paths; ``solver`` 'euler' or 'shark' (additive-noise SRK,
    needs space-time Levy area), ``brownian`` 'unsafe' (UnsafeBrownianPath) or 'vbt'
    (VirtualBrownianTree, tol = dt / 2). Returns a compiled ``run() -> (T + 1, paths)``."""
    import diffrax as dfx

    p = POINT
    dty = jnp.dtype(dtype)
    levy = dfx.SpaceTimeLevyArea if solver == "shark" else dfx.BrownianIncrement

    def drift(t, y, args):
        th, v, psi = y[0], y[1], y[2]
        acc = -p["eta"] * v - p["omega"] ** 2 * (1 + p["b"] * jnp.cos(psi)) * th
        return jnp.stack([v, acc, jnp.asarray(p["Omega"], dty)])

    def diffusion(t, y, args):
        return jnp.asarray([[0.0], [0.0], [p["gamma"]]], dty)

    def one(key):
        k0, k1 = jax.random.split(key)
        phi = jax.random.uniform(k0, (), dtype=dty, maxval=2 * math.pi)
        if brownian == "vbt":
            bm = dfx.VirtualBrownianTree(
                0.0, float(t_end), tol=dt / 2, shape=(1,), key=k1, levy_area=levy
            )
        else:
            bm = dfx.UnsafeBrownianPath(shape=(1,), key=k1, levy_area=levy)
        terms = dfx.MultiTerm(dfx.ODETerm(drift), dfx.ControlTerm(diffusion, bm))
        sol = dfx.diffeqsolve(
            terms,
            dfx.Euler() if solver == "euler" else dfx.ShARK(),
            0.0,
            float(t_end),
            dt0=dt,
            y0=jnp.asarray([1.0, 0.0, phi], dty),
            saveat=dfx.SaveAt(ts=jnp.arange(t_end + 1.0, dtype=dty)),
            max_steps=int(round(t_end / dt)) + 16,
            adjoint=dfx.ForwardMode() if brownian != "vbt" else dfx.RecursiveCheckpointAdjoint(),
        )
        th, v = sol.ys[:, 0], sol.ys[:, 1]
        return th * th + th * v + v * v

    keys = jax.random.split(jax.random.key(seed), paths)
    return jax.jit(lambda: jax.vmap(one)(keys).T)


# --------------------------------------------------------------------------- numba


def _numba_kernels():
    import numba as nb

    @nb.njit(parallel=True, fastmath=False, cache=False)
    def em(paths, t_end, steps, dt, eta, w2, w2b, Om, gsq, seed, out):
        for g in nb.prange(BATCHES):
            np.random.seed(seed + g)  # per-thread generator state, reseeded per batch
            for _i in range(g, paths, BATCHES):
                th = out.dtype.type(1.0)
                v = out.dtype.type(0.0)
                psi = out.dtype.type(2 * np.pi * np.random.random())
                out[0, g] += th * th
                for j in range(t_end):
                    for _ in range(steps):
                        acc = -eta * v - (w2 + w2b * np.cos(psi)) * th
                        th, v = th + dt * v, v + dt * acc
                        psi = psi + Om * dt + gsq * np.random.standard_normal()
                    out[j + 1, g] += th * th + th * v + v * v

    @nb.njit(parallel=True, fastmath=False, cache=False)
    def strang(paths, t_end, steps, e11, e12, e21, e22, kick, half, gsq, seed, out):
        for g in nb.prange(BATCHES):
            np.random.seed(seed + g)
            for _i in range(g, paths, BATCHES):
                th = out.dtype.type(1.0)
                v = out.dtype.type(0.0)
                psi = out.dtype.type(2 * np.pi * np.random.random())
                out[0, g] += th * th
                for j in range(t_end):
                    for _ in range(steps):
                        psi = psi + half + gsq * np.random.standard_normal()
                        kc = kick * np.cos(psi)
                        v = v - kc * th
                        th, v = e11 * th + e12 * v, e21 * th + e22 * v
                        v = v - kc * th
                        psi = psi + half + gsq * np.random.standard_normal()
                    out[j + 1, g] += th * th + th * v + v * v

    return em, strang


_KERNELS = None


def numba_loop(
    paths: int, t_end: int, dt: float, dtype: str = "float64", seed: int = 0, scheme: str = "euler"
):
    """A numba ``prange`` loop over batches of paths (2 threads on 2 cores), per-step normals.

    Returns ``run() -> (32, T + 1)`` batch sums (first call compiles)."""
    global _KERNELS
    if _KERNELS is None:
        _KERNELS = _numba_kernels()
    em, strang = _KERNELS
    p = POINT
    steps = round(1.0 / dt)
    t = np.dtype(dtype).type

    def run():
        out = np.zeros((t_end + 1, BATCHES), dtype=dtype)
        if scheme == "euler":
            em(
                paths,
                t_end,
                steps,
                t(dt),
                t(p["eta"]),
                t(p["omega"] ** 2),
                t(p["omega"] ** 2 * p["b"]),
                t(p["Omega"]),
                t(p["gamma"] * math.sqrt(dt)),
                seed,
                out,
            )
        else:
            from sdesim.schemes import damped_flow

            with jax.enable_x64(True):
                e = [
                    t(float(x))
                    for x in damped_flow(jnp.float64(p["eta"]), jnp.float64(p["omega"]), dt)
                ]
            strang(
                paths,
                t_end,
                steps,
                *e,
                t(0.5 * dt * p["b"] * p["omega"] ** 2),
                t(0.5 * dt * p["Omega"]),
                t(p["gamma"] * math.sqrt(dt / 2)),
                seed,
                out,
            )
        return out.T.astype(np.float64)

    return run


# --------------------------------------------------------------------------- numpy


def numpy_loop(paths: int, t_end: int, dt: float, dtype: str = "float64", seed: int = 0):
    """Euler-Maruyama vectorised over paths, a Python loop over steps. ``run() -> (T+1, paths)``."""
    p = POINT
    steps = round(1.0 / dt)

    def run():
        rng = np.random.default_rng(seed)
        psi = rng.uniform(0, 2 * np.pi, paths).astype(dtype)
        th = np.ones(paths, dtype)
        v = np.zeros(paths, dtype)
        qs = np.empty((t_end + 1, paths), dtype)
        qs[0] = 1.0
        sq = p["gamma"] * math.sqrt(dt)
        for j in range(t_end):
            for _ in range(steps):
                acc = -p["eta"] * v - p["omega"] ** 2 * (1 + p["b"] * np.cos(psi)) * th
                th, v = th + dt * v, v + dt * acc
                psi += p["Omega"] * dt + sq * rng.standard_normal(paths, dtype=dtype)
            qs[j + 1] = th * th + th * v + v * v
        return qs

    return run


def batch_sums(q_or_sums: np.ndarray) -> np.ndarray:
    """Normalise a baseline's output to ``(32, T + 1)`` batch sums."""
    a = np.asarray(q_or_sums)
    return a if a.shape[0] == BATCHES else _batch_sum(a)
