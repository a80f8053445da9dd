"""The chunk programs: one chunk of paths, for all the points of a batch, reduced on the fly.

A program is ``jax.jit`` of a ``lax.scan`` over the save grid; each save interval runs the
steps of a scheme (:mod:`sdesim.schemes`) on increments drawn from the noise law
(:mod:`sdesim.noise`) one save interval (at most 256 steps) at a time, and then reduces the state to what the run keeps. The paths
and the points are array axes (the step functions broadcast), so one program serves a whole
batch. Three reductions, one per kind of run:

``plain``
    eq. (8) is linear in ``(th, th')``: at every save time each path is renormalised by a
    power of two to ``Q`` in ``[1/2, 2)`` (:func:`sdesim.model.q_form`, :func:`split_octaves`)
    and the exponent is carried as an integer, so unstable runs of ``1e4`` time units neither
    overflow nor underflow; per block of consecutive global path indices the program keeps
    ``log sum Q``, ``log sum Q^2`` and ``log max Q``.
``robust``
    the same, with the cloning step of :func:`sdesim.estimators.cloning_step` per replica
    population: ``log mean(w)`` per population, then resampling.
``forced``
    eq. (6) is affine, so no renormalisation: per block, ``sum th^2``.
``powers``
    as ``plain``, but per block ``log sum Q^s`` for each exponent ``s`` of
    :attr:`ProgramSpec.powers` and ``sum log Q`` (the moment Lyapunov function and the
    almost-sure exponent, :mod:`sdesim.spectrum`).

Sums over paths are pairwise elementwise adds in a fixed order
(:func:`sdesim.estimators.tree_sum`), so a block's statistics do not depend on the chunk size
or the number of points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from jax import lax

from sdesim import noise as noise_mod
from sdesim.driver.config import TimeGrid
from sdesim.estimators import cloning_step, tree_sum
from sdesim.model import synchronised_gamma
from sdesim.noise import Noise
from sdesim.schemes import Scheme

__all__ = [
    "ProgramSpec", "PathAxis", "PROGRAMS", "block_stats", "block_logs", "pow2", "split_octaves",
]  # fmt: skip


@dataclass(frozen=True)
class ProgramSpec:
    """Static configuration of one compiled chunk program (a cache key).

    ``grid`` is the run's own :class:`~sdesim.driver.config.TimeGrid` (the step ``dt`` and the
    save grid the program scans); ``chunk`` is the chunk of *one* device; ``group`` is the paths per reduction block
    (``plain``, ``forced``) or per replica population (``robust``); ``independent``: the points
    have seeds of their own (:class:`sdesim.driver.points.Points`), so their random numbers
    carry a points axis; ``structure`` is the points' own (``None`` for eq. 8, a system's shape
    otherwise).
    """

    scheme: Scheme
    noise: Noise | None
    grid: TimeGrid
    chunk: int
    group: int
    points: int
    dtype: str
    reduction: str  # 'plain' | 'robust' | 'forced' | 'powers'
    x0: tuple[float, ...]  # the initial state
    independent: bool = False
    structure: Any = None
    sync_amplitude: float = 0.0  # forced runs: synchronised_gamma with this A_sync; 0 = off
    power: float = 1.0  # robust runs: the paths are weighted by Q^power (moment p = 2 power)
    powers: tuple[float, ...] = ()  # 'powers' runs: the exponents s of log sum Q^s per block

    @property
    def steps_per_draw(self) -> int:
        if self.noise is None:
            return self.grid.steps_per_save
        return self.noise.steps_per_draw(self.grid.steps_per_save)

    def build(self) -> Any:
        """The per-device body ``(params, seeds, indices, valid) -> output`` of this program."""
        return PROGRAMS[self.reduction](self)

    def out_layout(self) -> Any:
        """Where the blocks of paths lie in the output: ``(n_save, points, blocks, stats)``
        for ``powers``, that and the blocks' top octaves ``(n_save, points, blocks)`` for
        ``plain`` (:func:`block_stats`), ``(n_save, points, blocks)`` otherwise."""
        if self.reduction == "plain":
            return PathAxis(4, 2), PathAxis(3, 2)
        return PathAxis(4, 2) if self.reduction == "powers" else PathAxis(3, 2)


@dataclass(frozen=True)
class PathAxis:
    """An output of ``ndim`` axes whose axis ``at`` runs over the chunk's paths (or their
    blocks): the axis the devices split (:mod:`sdesim.driver.mesh`)."""

    ndim: int
    at: int


def per_seed(spec: ProgramSpec, fn: Any, seed: jax.Array) -> Any:
    """``fn(seed)`` for the chunk: once for points that share their seed (``seed[0]``), stacked
    over the points (a leading points axis) when each point has its own."""
    return jax.vmap(fn)(seed) if spec.independent else fn(seed[0])


def _lanes(params: Any) -> Any:
    """The points' coefficients with a lane axis for the paths after the points axis, so that
    the schemes' elementwise steps broadcast over ``(points, paths)``."""
    return jax.tree_util.tree_map(lambda a: jnp.expand_dims(a, 1), params)


def _initial(spec: ProgramSpec, params: Any, seed: jax.Array, indices: jax.Array):
    dt = jnp.dtype(spec.dtype)
    sch = spec.scheme
    coeffs = sch.prepare(_lanes(params), spec.grid.dt)

    def phases(s):
        return jax.vmap(lambda i: noise_mod.initial_phase(noise_mod.path_key(s, i), dt))(indices)

    shape = (spec.points, spec.chunk)
    phi = jnp.broadcast_to(per_seed(spec, phases, seed), shape)
    x0 = tuple(jnp.full(shape, c, dtype=dt) for c in spec.x0)
    state = sch.initial_state(x0, phi)
    stream = None
    if spec.noise is not None:
        stream = per_seed(spec, lambda s: spec.noise.stream(s, indices), seed)
    return coeffs, stream, state


def _steps(spec: ProgramSpec, coeffs: Any, state: Any, raw: Any, n: int, gamma_of: Any) -> Any:
    """``n`` steps on the raw numbers ``raw`` of one draw (``(n, dim, chunk)``, or ``None``
    when the scheme takes no noise), each step's increments decoded inside the loop body.

    Always a rolled scan: unrolling the steps of a save interval (by hand or with
    ``scan(unroll=k)``) measured 1.2-1.8x slower on the CPU.
    """
    sch, dtype = spec.scheme, jnp.dtype(spec.dtype)

    def one(s, r):
        c = coeffs if gamma_of is None else sch.with_gamma(coeffs, gamma_of(s))
        dw = None
        if r is not None:  # (dim, [points,] chunk): the law decodes (dim, lanes)
            flat = r.reshape(r.shape[:1] + (-1,))
            dw = spec.noise.decode(flat, spec.grid.dt, sch.noise_fractions, dtype).reshape(r.shape)
        return sch.step(s, c, dw, spec.grid.dt)

    xs = jnp.zeros((n,), dtype) if raw is None else raw
    state, _ = lax.scan(lambda s, r: (one(s, None if raw is None else r), None), state, xs)
    return state


def _advance(spec: ProgramSpec, coeffs: Any, stream: Any, state: Any, j: Any, gamma_of=None):
    """Run the ``steps_per_save`` steps of save interval ``j`` for the whole chunk.

    The interval is cut into draws of :attr:`ProgramSpec.steps_per_draw` steps (and a
    shorter last one); ``gamma_of(state)``, when given, sets each path's phase noise at every
    step (the synchronisation law of :func:`sdesim.forced_response`).
    """
    per, total = spec.steps_per_draw, spec.grid.steps_per_save
    full, rest = divmod(total, per)
    draws = full + (rest > 0)
    dim, dtype = spec.scheme.noise_dim, jnp.dtype(spec.dtype)

    def draw(w, n):
        if spec.noise is None:
            return None
        if not spec.independent:
            return spec.noise.draw(stream, j, w, n, dim, draws, dtype)
        raw = jax.vmap(lambda st: spec.noise.draw(st, j, w, n, dim, draws, dtype))(stream)
        return jnp.moveaxis(raw, 0, 2)  # (n, dim, points, chunk)

    def body(s, w):
        return _steps(spec, coeffs, s, draw(w, per), per, gamma_of), None

    if full == 1:
        state, _ = body(state, jnp.uint32(0))
    elif full > 1:
        state, _ = lax.scan(body, state, jnp.arange(full, dtype=jnp.uint32))
    if rest:
        state = _steps(spec, coeffs, state, draw(jnp.uint32(full), rest), rest, gamma_of)
    return state


_FLOAT_BITS = {  # dtype: (integer type of the same width, mantissa bits, exponent bias)
    jnp.dtype("float64"): (jnp.int64, 52, 1023),
    jnp.dtype("float32"): (jnp.int32, 23, 127),
}


def pow2(n: jax.Array, dtype: Any) -> jax.Array:
    """``2^n`` for integers ``n``, written into the float's exponent bits; ``0`` where ``n`` is
    below the normal range (``n < -1022`` in float64, ``-126`` in float32).

    ``jnp.ldexp`` goes through ``2.0 ** n``, a scalar ``exp2`` call per element on the CPU
    that took a fifth of the default step's time; this is two integer operations.
    ``n`` must not exceed the largest exponent (1023, 127): callers pass ``n <= 537``.
    """
    itype, mant, bias = _FLOAT_BITS[jnp.dtype(dtype)]
    biased = jnp.asarray(n).astype(itype) + bias
    bits = jnp.where(biased > 0, biased, 0) << mant
    return lax.bitcast_convert_type(bits, jnp.dtype(dtype))


def split_octaves(q: jax.Array) -> tuple[jax.Array, jax.Array]:
    """``q = r 4^k`` with ``r`` in ``[1/2, 2)``: ``(k, r)`` from the float's exponent bits.

    Renormalising a path by the exact power of two ``2^-k`` and keeping ``k`` as an integer
    costs no ``log`` and no rounding, and a path's ``log Q`` is never formed.  ``r = (q 2^-k)
    2^-k``: two exact products (``|k| <= 537`` for any float64, so ``2^-k`` is normal), the
    same number as ``ldexp(q, -2k)``.
    """
    _, e = jnp.frexp(q)  # q = m 2^e, m in [1/2, 1)
    k = jnp.floor_divide(e, 2)
    half = pow2(-k, q.dtype)
    return k, (q * half) * half


_LN2 = math.log(2.0)


def block_stats(
    octaves: jax.Array, r: jax.Array, valid: jax.Array, block: int
) -> tuple[jax.Array, jax.Array]:
    """Per block of ``block`` paths, with ``Q_i = 2^octaves_i r_i``: ``(sums, top)``, where
    ``top`` is the block's largest octave and ``sums`` holds ``sum w``, ``sum w^2``, ``max w``
    for ``w_i = Q_i 2^-top`` (:func:`block_logs` makes the logs of the sums of ``Q``).

    The paths are summed as ``r_i 2^(octaves_i - top)``, so the sums neither overflow nor
    underflow where it matters.  The logs are left to the host: XLA's CPU backend contracts a
    product and a sum into one fused multiply-add where the two land in one loop, and whether
    they do depends on the fusion the shapes (the chunk per device) lead it to, so ``log s +
    top ln 2`` computed here differed in the last bit between chunk sizes, and so between
    device counts (1.8e-15 in ``log_mean_q`` at T = 600).  The sums are exact products by
    powers of two and pairwise adds, the same in any fusion; ``max w`` as well.
    """
    lowest = jnp.iinfo(octaves.dtype).min // 4
    e = jnp.where(valid, octaves, lowest).reshape(octaves.shape[:-1] + (-1, block))
    x = jnp.where(valid, r, 0.0).reshape(e.shape)
    top = jnp.max(e, axis=-1, keepdims=True)
    # <= 2, exact but for paths below 2^-1022 of the block's largest, which count as 0: a
    # sum that holds the largest (>= 1/2) does not see them (they are below its half-ulp)
    w = x * pow2(e - top, r.dtype)
    # the squares as their own values before the adds: the barrier keeps the product apart
    # from the first add, where a fused multiply-add could form in one fusion and not another
    sq = lax.optimization_barrier(w * w)
    sums = jnp.stack([tree_sum(w), tree_sum(sq), jnp.max(w, axis=-1)], axis=-1)
    return sums, top[..., 0]


def block_logs(sums: np.ndarray, top: np.ndarray) -> np.ndarray:
    """``log sum Q``, ``log sum Q^2``, ``log max Q`` per block from :func:`block_stats`'
    ``(sums, top)`` (``-inf`` for a block without valid paths), on the host in the sums'
    dtype: numpy rounds the product ``top ln 2`` before the sum, on any layout."""
    dt = sums.dtype.type
    shift = top.astype(sums.dtype) * dt(_LN2)
    with np.errstate(divide="ignore"):
        logs = np.log(sums)
    return np.stack([logs[..., 0] + shift, logs[..., 1] + 2 * shift, logs[..., 2] + shift], -1)


def _renormalised(spec: ProgramSpec, reduce: Any):
    """The chunk program of the renormalised reductions: ``reduce(octaves, r, valid)`` of the
    paths' ``Q = 2^octaves r`` at every save time."""

    def run(params: Any, seed: jax.Array, indices: jax.Array, valid: jax.Array):
        sch = spec.scheme
        coeffs, stream, state = _initial(spec, params, seed, indices)
        octaves = jnp.zeros((spec.points, spec.chunk), jnp.int32)  # Q = 2^octaves Q(state)

        def outer(carry, j):
            state, octaves = carry
            state = _advance(spec, coeffs, stream, state, j)
            k, r = split_octaves(sch.q(state, coeffs))
            octaves = octaves + 2 * k
            state = sch.wrap(sch.rescale(state, pow2(-k, r.dtype)))
            return (state, octaves), reduce(octaves, r, valid)

        _, out = lax.scan(outer, (state, octaves), jnp.arange(spec.grid.n_save, dtype=jnp.uint32))
        return out  # (n_save, points, chunk // group, statistics), or a tuple of such

    return run


def _plain(spec: ProgramSpec):
    return _renormalised(spec, lambda o, r, v: block_stats(o, r, v, spec.group))


def _robust(spec: ProgramSpec):
    m = spec.group

    def run(params: Any, seed: jax.Array, indices: jax.Array, valid: jax.Array):
        sch = spec.scheme
        dt = jnp.dtype(spec.dtype)
        coeffs, stream, state = _initial(spec, params, seed, indices)

        # a population's resampling stream is keyed by its first global path index, unique
        # whatever the population sizes (the two sizes of a cloning group included)
        def keys_of(s):
            return jax.vmap(lambda p: noise_mod.population_key(s, p))(indices[::m])

        pkeys = per_seed(spec, keys_of, seed)  # ([points,] populations)
        state = sch.rescale(state, lax.rsqrt(sch.q(state, coeffs)))

        def uniform(k, j):
            return jax.random.uniform(jax.random.fold_in(k, j), (), dtype=dt)

        def outer(state, j):
            state = _advance(spec, coeffs, stream, state, j)
            q = sch.q(state, coeffs)
            draw = jax.vmap(lambda k: uniform(k, j))
            u = jax.vmap(draw)(pkeys) if spec.independent else draw(pkeys)
            log_mean_w, pick = cloning_step(q if spec.power == 1.0 else q**spec.power, u, m)
            state = jax.tree_util.tree_map(pick, sch.rescale(state, lax.rsqrt(q)))
            return sch.wrap(state), log_mean_w

        _, out = lax.scan(outer, state, jnp.arange(spec.grid.n_save, dtype=jnp.uint32))
        return out  # (n_save, points, chunk // group)

    return run


def _forced(spec: ProgramSpec):
    def run(params: Any, seed: jax.Array, indices: jax.Array, valid: jax.Array):
        sch = spec.scheme
        coeffs, stream, state = _initial(spec, params, seed, indices)
        gamma_of = None
        if spec.sync_amplitude > 0.0:
            gamma0, omega = params.gamma[:, None], params.omega[:, None]

            def gamma_of(s):
                return synchronised_gamma(gamma0, *sch.observe(s), omega, spec.sync_amplitude)

        def outer(state, j):
            state = _advance(spec, coeffs, stream, state, j, gamma_of)
            th = jnp.where(valid, sch.observe(state)[0], 0.0)
            sq = tree_sum((th * th).reshape(th.shape[:-1] + (-1, spec.group)))
            return sch.wrap(state), sq

        _, out = lax.scan(outer, state, jnp.arange(spec.grid.n_save, dtype=jnp.uint32))
        return out  # (n_save, points, chunk // group)

    return run


def power_stats(
    octaves: jax.Array, r: jax.Array, valid: jax.Array, block: int, powers: tuple[float, ...]
) -> jax.Array:
    """Per block of ``block`` paths, with ``Q_i = 2^octaves_i r_i``: ``log sum Q^s`` for each
    ``s`` in ``powers``, then ``sum log Q``; shape ``(..., blocks, len(powers) + 1)``."""
    log_q = octaves.astype(r.dtype) * _LN2 + jnp.log(r)
    log_q = log_q.reshape(log_q.shape[:-1] + (-1, block))
    ok = valid.reshape(-1, block)
    out = []
    for s in powers:
        x = jnp.where(ok, s * log_q, -jnp.inf)
        top = jnp.max(x, axis=-1, keepdims=True)
        top = jnp.where(jnp.isfinite(top), top, 0.0)
        out.append(jnp.log(tree_sum(jnp.exp(x - top))) + top[..., 0])
    out.append(tree_sum(jnp.where(ok, log_q, 0.0)))
    return jnp.stack(out, axis=-1)


def _powers(spec: ProgramSpec):
    return _renormalised(spec, lambda o, r, v: power_stats(o, r, v, spec.group, spec.powers))


PROGRAMS = {"plain": _plain, "robust": _robust, "forced": _forced, "powers": _powers}
