"""The default step written by hand in numba: the peer that runs sdesim's own algorithm.

sdesim's default at gamma > 0 is ``strang-3pt`` (:class:`sdesim.schemes.StrangRotor`,
:mod:`sdesim.rotor`): per step of ``h``::

    th' -= kick th x                           kick = (h/2) b omega^2, x = Re z = cos psi
    (th, th') = E(h) (th, th')                 the exact damped flow
    th' -= kick th x
    z  *= e^{i Omega h} (1 + xi^2 (cos(g s) - 1) + i xi sin(g s))    the rotor's turn

with the three-point increment ``xi in {-1, 0, 1}`` (``P(+-1) = 10923 / 2^16`` each, the
spread ``s = a sqrt(h)``, :mod:`sdesim.noise`), and at every save ``Q`` renormalised to
``[1/2, 2)`` by a power of two (the exponent kept as an integer) and ``|z|`` reset to 1.

Here it is as a compiled loop would write it: the paths in blocks of :data:`LANES`, each
block's state (``th, th', x, y`` and one xorshift64* generator per lane) held in small arrays,
time outer and lanes inner so that LLVM vectorises the lane loop, the increment decoded from
the generator's top 16 bits by two comparisons; ``prange`` over the blocks, one thread per
core, each thread summing ``Q`` into its own batch sums.

What it leaves out, and so what the ratio to it prices: sdesim's noise is counter-based,
Threefry-2x32 keyed by the seed and the save interval with the *global path index* as the
counter (:class:`sdesim.noise.ThreePointNoise`), so a path's numbers, and every result to the
last bit, are the same for any chunk size, device count and process count; and a run can
grow look by look.  xorshift64* per lane is a sequential generator: its streams follow the
block layout, and the results change with it.  The statistics are the same (the law of
``xi`` is the same), so its rate agrees with sdesim's within the interval
(tests/benchmarks/test_numba_peer.py).
"""

from __future__ import annotations

import math
import time
from functools import cache

import numpy as np

from benchmarks.baselines import Prepared, save_grid
from benchmarks.problem import BATCHES, POINT

__all__ = [
    "LANES", "NUMBA_DEFAULT", "coefficients", "numba_default", "step_float_types", "threads",
]  # fmt: skip

#: The peer's label in the benchmark tables (its rows' ``tool`` starts so): the default's ratio
#: to it is the headline figure (:func:`benchmarks.summary.headline`).
NUMBA_DEFAULT = "numba default step, 64 lanes"

#: Paths per block: the lane loop's trip count (a multiple of :data:`BATCHES`, so lane ``l`` of
#: every block feeds batch ``l mod 32``, path ``i`` batch ``i mod 32`` as for every peer).
LANES = 64
_THRESHOLD = 10923  # sdesim.noise's: P(xi = +-1) = 10923 / 2^16


def coefficients(dt: float, dtype: str) -> np.ndarray:
    """The step's constants at the benchmark point, in ``dtype``: ``e11, e12, e21, e22``
    (the damped flow), ``kick``, ``e^{i Omega h}`` as ``(dc, ds)``, the turn for ``xi = +-1``
    as ``(cos(g s) - 1, sin(g s))``."""
    from sdesim.model import damped_flow
    from sdesim.noise import three_point_spread

    p = POINT
    e = damped_flow(np.float64(p["eta"]), np.float64(p["omega"]), dt, xp=np)
    gs = p["gamma"] * three_point_spread(dt)
    half = math.sin(0.5 * gs)
    vals = [*(float(x) for x in e), 0.5 * dt * p["b"] * p["omega"] ** 2]
    vals += [math.cos(p["Omega"] * dt), math.sin(p["Omega"] * dt), -2.0 * half * half]
    return np.asarray([*vals, math.sin(gs)], dtype=dtype)


#: xorshift64*'s multiplier (Vigna 2016) and splitmix64's increment.
_MUL = np.uint64(0x2545F4914F6CDD1D)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)


def _seeding(nb):
    """A path's generator state and start (numba passed in: the module loads without it)."""
    golden = _GOLDEN

    @nb.njit(inline="always")
    def splitmix(z):
        # a path's generator state from its index: xorshift needs a state that is not 0
        z = (z + golden) * np.uint64(0xBF58476D1CE4E5B9)
        z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        return (z ^ (z >> np.uint64(31))) | np.uint64(1)

    @nb.njit(inline="always")
    def start(block, seed, s, th, v, x, y):
        for lane in range(LANES):
            z = splitmix(np.uint64(seed) * golden + np.uint64(block * LANES + lane))
            s[lane] = z
            phi = float(z >> np.uint64(11)) * (2.0 * math.pi / 9007199254740992.0)
            th[lane], v[lane] = 1.0, 0.0
            x[lane], y[lane] = math.cos(phi), math.sin(phi)

    return start


def _stepping(nb):
    """The step loop over a block's lanes and the save (numba passed in)."""
    mul = _MUL
    lo, hi = np.uint64(_THRESHOLD), np.uint64(65536 - _THRESHOLD)

    @nb.njit(inline="always")
    def steps(n, c, s, th, v, x, y):
        f = th.dtype.type
        one, zero = f(1.0), f(0.0)
        e11, e12, e21, e22, kick = c[0], c[1], c[2], c[3], c[4]
        dc, ds, jc, js = c[5], c[6], c[7], c[8]
        for _ in range(n):
            for lane in range(LANES):
                z = s[lane]
                z ^= z >> np.uint64(12)
                z ^= z << np.uint64(25)
                z ^= z >> np.uint64(27)
                s[lane] = z
                u = (z * mul) >> np.uint64(48)  # the top 16 bits: the best of xorshift64*
                xi = -one if u < lo else (one if u >= hi else zero)
                a, b, cx, cy = th[lane], v[lane], x[lane], y[lane]
                b = b - kick * a * cx
                a, b = e11 * a + e12 * b, e21 * a + e22 * b
                b = b - kick * a * cx
                re = one + xi * xi * jc
                im = xi * js
                rc, rs = dc * re - ds * im, ds * re + dc * im
                th[lane], v[lane] = a, b
                x[lane], y[lane] = cx * rc - cy * rs, cx * rs + cy * rc

    @nb.njit(inline="always")
    def save(th, v, x, y, octaves, valid, out):
        for lane in range(LANES):
            a, b = th[lane], v[lane]
            _, e = math.frexp(a * a + a * b + b * b)
            k = e // 2  # Q = r 4^k, r in [1/2, 2): exact rescaling, log Q never formed
            a, b = math.ldexp(a, -k), math.ldexp(b, -k)
            th[lane], v[lane] = a, b
            octaves[lane] += 2 * k
            if lane < valid:  # the last block's lanes past the run's paths run, uncounted
                out[lane % BATCHES] += math.ldexp(float(a * a + a * b + b * b), octaves[lane])
            r = 1.0 / math.sqrt(x[lane] * x[lane] + y[lane] * y[lane])
            x[lane], y[lane] = x[lane] * r, y[lane] * r

    return steps, save


@cache
def _kernel():
    """The compiled loop and its step loop (numba imported here: the module loads without
    it)."""
    import numba as nb

    start = _seeding(nb)
    steps, save = _stepping(nb)

    @nb.njit(parallel=True, fastmath=False)
    def run(paths, threads, saves, per_save, c, seed, acc):
        blocks = -(-paths // LANES)
        for t in nb.prange(threads):
            s = np.empty(LANES, np.uint64)
            th, v = np.empty(LANES, c.dtype), np.empty(LANES, c.dtype)
            x, y = np.empty(LANES, c.dtype), np.empty(LANES, c.dtype)
            octaves = np.zeros(LANES, np.int64)
            for block in range(t, blocks, threads):
                start(block, seed, s, th, v, x, y)
                octaves[:] = 0
                valid = paths - block * LANES
                for lane in range(min(LANES, valid)):
                    acc[t, 0, lane % BATCHES] += 1.0  # Q(0) = 1
                for j in range(saves):
                    steps(per_save, c, s, th, v, x, y)
                    save(th, v, x, y, octaves, valid, acc[t, j + 1])

    return run, steps


_COMPILE_S: dict[str, float] = {}


def _compiled(dtype: str):
    """The kernel, compiled for ``dtype`` (its first compilation in this process timed)."""
    kern = _kernel()[0]
    if dtype not in _COMPILE_S:
        started = time.perf_counter()
        kern(1, 1, 1, 1, coefficients(0.05, dtype), 0, np.zeros((1, 2, BATCHES)))
        _COMPILE_S[dtype] = time.perf_counter() - started
    return kern


def step_float_types(dtype: str) -> set[str]:
    """The floating types numba gave the step loop's arithmetic (every binary operation) for
    ``dtype``: ``{'float32'}`` for a float32 loop that really is one (the save's
    renormalisation and sums are float64 in both)."""
    from numba.core import types

    steps = _kernel()[1]
    state = [np.ones(LANES, dtype) for _ in range(4)]
    steps(1, coefficients(0.05, dtype), np.ones(LANES, np.uint64), *state)
    found: set[str] = set()
    for sig, res in steps.overloads.items():
        if str(sig[1].dtype) != dtype:  # (n, coefficients, generators, th, th', x, y)
            continue
        for name, ty in res.type_annotation.typemap.items():
            if "binop" in name and isinstance(ty, types.Float):
                found.add(str(ty))
    return found


def threads() -> int:
    """numba's threads (one per core unless ``NUMBA_NUM_THREADS`` says otherwise)."""
    import numba as nb

    return int(nb.get_num_threads())


def numba_default(
    paths: int,
    t_end: int,
    dt: float,
    dtype: str = "float64",
    seed: int = 0,
    save_every: float = 1.0,
) -> Prepared:
    """The peer's run: ``(32, saves + 1)`` batch sums of ``Q`` on the save grid, summed over
    the threads in thread order (the paths in whole blocks, the last one's extra lanes not
    counted)."""
    saves, per_save = save_grid(t_end, dt, save_every)
    c = coefficients(dt, dtype)

    def run() -> np.ndarray:
        n = min(threads(), -(-paths // LANES))
        acc = np.zeros((n, saves + 1, BATCHES))
        _compiled(dtype)(paths, n, saves, per_save, c, seed, acc)
        return acc.sum(axis=0).T

    def compile_() -> float:
        _compiled(dtype)
        return _COMPILE_S[dtype]

    return Prepared(compile_, run)
