"""The chunk loop: one Python loop over chunks of paths, whatever the program reduces.

A compiled program (:mod:`sdesim.driver.programs`) runs one chunk; the loop feeds it chunk
after chunk of global path indices and hands each output to an *accumulator* that knows the
reduction: :class:`PlainSums` (per-batch log-sums), :class:`PopulationCurves` (per-replica
``log E[Q]``) or :class:`SquareSums` (``E[th^2]``).  Memory is bounded by the chunk size,
never by the number of paths or steps.

Plain blocks are merged on the host into fixed batches (block ``j`` goes to batch ``j mod
B``) in increasing ``j``, so results are bit-identical for every chunk size and device count.

An accumulator can be *grown* (:meth:`PlainSums.grow`, :meth:`PopulationCurves.grow`): the
next :func:`run_chunks` runs only the paths it has not seen, so a sequential ensemble
(:mod:`sdesim.driver.sequential`) adds paths look by look. Looks fall on whole blocks or
populations, so a run grown to ``N`` paths simulates exactly the paths of one run of ``N``
(cloning groups: bit for bit; plain batches keep the first look's block size, and a first
look of a number of paths that is not a whole number of blocks shifts the later blocks).
"""

from __future__ import annotations

import copy
import math
import time
from dataclasses import dataclass
from typing import Any

import jax
import numpy as np
from tqdm.auto import tqdm

from sdesim._io import Stage
from sdesim.driver.config import EnsembleConfig
from sdesim.driver.mesh import Runner
from sdesim.driver.points import Points
from sdesim.driver.programs import ProgramSpec, block_logs
from sdesim.noise import Noise
from sdesim.schemes import Scheme

__all__ = [
    "BATCHES",
    "Meter",
    "PlainSums",
    "PopulationCurves",
    "PowerSums",
    "SquareSums",
    "run_chunks",
    "drive",
]

BATCHES = 32  # fixed groups of global path indices for the jackknife
_MAX_BLOCK = 128  # paths per in-program reduction block


@dataclass
class Meter:
    """What the runs of one public call cost: compilation, wall time and path-steps."""

    compile_s: float = 0.0
    run_s: float = 0.0
    path_steps: float = 0.0

    @property
    def path_steps_per_s(self) -> float:
        return self.path_steps / self.run_s if self.run_s > 0 else float("nan")


def block_size(paths: int) -> int:
    """Paths per reduction block: a power of two, at most 128, giving ~32 batches."""
    per = max(1, math.ceil(paths / BATCHES))
    return min(_MAX_BLOCK, 1 << (per - 1).bit_length())


class PlainSums:
    """Per-batch ``log sum Q``, ``log sum Q^2``, ``log max Q`` on the save grid, per point."""

    reduction, label, unit = "plain", "sdesim chunks", "chunk"

    offset = 0

    def __init__(self, cfg: EnsembleConfig, log_q0: np.ndarray, block: int | None = None):
        paths = cfg.sampling.paths
        self.cfg, self.group = cfg, block or block_size(paths)
        self.log_q0 = np.asarray(log_q0, dtype=float)  # log Q(0) per point
        self.acc = np.full((len(self.log_q0), BATCHES, cfg.grid.n_save, 3), -np.inf)
        self.counts = np.zeros(BATCHES, dtype=np.int64)
        self.total, self.done = paths, 0

    def grow(self, paths: int) -> None:
        """Ask for ``paths`` paths in all (the next run adds the missing ones).

        The next run's blocks start where this one stopped; from a partial block they lie
        across the old block grid, each still counted once, in the batch of the block it
        starts in.
        """
        self.total = max(self.total, paths)

    def select(self, keep: np.ndarray) -> PlainSums:
        """The accumulator of the points ``keep`` (an index array) alone."""
        out = copy.copy(self)
        out.acc, out.counts = self.acc[keep].copy(), self.counts.copy()
        out.log_q0 = self.log_q0[keep]
        return out

    def chunk_paths(self, ndev: int) -> int:
        s = self.cfg.sampling
        return _round_chunk(s.chunk, self.group * ndev, s.paths)

    def absorb(self, first: int, out: tuple[np.ndarray, np.ndarray], valid: np.ndarray) -> None:
        merge_blocks(self, first, block_logs(*out), valid)

    @staticmethod
    def merge(a: np.ndarray, block: np.ndarray) -> None:
        """Add one block's ``(log sum Q, log sum Q^2, log max Q)`` to a batch's."""
        a[..., :2] = np.logaddexp(a[..., :2], block[..., :2])
        a[..., 2] = np.maximum(a[..., 2], block[..., 2])

    def result(self) -> tuple[np.ndarray, np.ndarray]:
        """``(stats, counts)``: stats ``(points, B, T, 3)`` with the initial state at ``t = 0``."""
        lq0 = self.log_q0[:, None, None]
        with np.errstate(divide="ignore"):
            log_n = np.log(self.counts)[None, :, None]  # -inf for an empty batch
        start = np.concatenate(
            np.broadcast_arrays(
                log_n + lq0, log_n + 2 * lq0, np.where(log_n > -np.inf, lq0, log_n)
            ),
            -1,
        )
        start = np.broadcast_to(start[:, :, None, :], self.acc.shape[:2] + (1, 3))
        return np.concatenate([start, self.acc], axis=2), self.counts


def merge_blocks(acc: Any, first: int, out: np.ndarray, valid: np.ndarray) -> None:
    """Fold a chunk's per-block statistics ``out`` (``(n_save, points, blocks, stats)``) into
    ``acc``'s fixed batches: block ``j`` of global index goes to batch ``j mod B``, in
    increasing ``j``, combined by ``acc.merge``; ``acc.counts`` counts the valid paths."""
    out = np.moveaxis(out, 0, -2)  # (points, blocks, n_save, stats)
    for b in range(out.shape[1]):
        n_in = int(valid[b * acc.group : (b + 1) * acc.group].sum())
        if n_in == 0:
            continue
        g = (first // acc.group + b) % BATCHES
        acc.counts[g] += n_in
        acc.merge(acc.acc[:, g], out[:, b])


class PopulationCurves:
    """Per-population ``log E[Q^power](t)`` by cloning, shape ``(points, populations, T)``.

    ``size`` paths a population; population ``k`` takes the global path indices
    ``offset + k size ...`` (the two population sizes of a cloning group use disjoint
    ranges, so they see independent noise).
    """

    reduction, label, unit = "robust", "sdesim populations", "population chunk"

    def __init__(
        self,
        cfg: EnsembleConfig,
        log_q0: np.ndarray,
        size: int,
        count: int,
        offset: int,
        power: float = 1.0,
    ):
        self.cfg, self.group, self.offset, self.power = cfg, size, offset, power
        self.log_q0 = np.asarray(log_q0, dtype=float)
        self.count, self.done = count, 0
        self.first_total = count * size  # fixes the chunk: growing compiles nothing new
        self.acc = np.empty((len(self.log_q0), 0, cfg.grid.n_save))

    @property
    def total(self) -> int:
        return self.count * self.group

    def grow(self, count: int) -> None:
        """Ask for ``count`` populations in all."""
        self.count = max(self.count, count)

    def select(self, keep: np.ndarray) -> PopulationCurves:
        out = copy.copy(self)
        out.acc, out.log_q0 = self.acc[keep].copy(), self.log_q0[keep]
        return out

    def chunk_paths(self, ndev: int) -> int:
        m = self.group
        npop = max(1, min(self.cfg.sampling.chunk, self.first_total) // m)
        return -(-npop // ndev) * ndev * m  # whole populations on every device; extras dropped

    def absorb(self, first: int, out: np.ndarray, valid: np.ndarray) -> None:
        pops = first // self.group + np.arange(out.shape[-1])
        keep = pops < self.count
        new = np.moveaxis(out, 0, -1)[:, keep]
        if pops[0] != self.acc.shape[1]:
            raise RuntimeError("populations absorbed out of order")  # pragma: no cover
        self.acc = np.concatenate([self.acc, new], axis=1)

    def result(self) -> np.ndarray:
        lq0 = self.log_q0[:, None, None] * self.power
        curves = lq0 + np.cumsum(self.acc, axis=-1)
        start = np.broadcast_to(lq0, curves.shape[:-1] + (1,))
        return np.concatenate([start, curves], axis=-1)


class PowerSums:
    """Per-batch ``log sum Q^s`` for each exponent ``s`` and ``sum log Q``, shape
    ``(points, B, T, len(powers) + 1)`` (the moment Lyapunov function, :mod:`sdesim.spectrum`)."""

    reduction, label, unit = "powers", "sdesim moments", "chunk"
    offset = 0

    def __init__(self, cfg: EnsembleConfig, log_q0: np.ndarray, powers: tuple[float, ...]):
        paths = cfg.sampling.paths
        self.cfg, self.group, self.powers = cfg, block_size(paths), tuple(powers)
        self.log_q0 = np.asarray(log_q0, dtype=float)
        k = len(self.powers)
        self.acc = np.zeros((len(self.log_q0), BATCHES, cfg.grid.n_save, k + 1))
        self.acc[..., :k] = -np.inf
        self.counts = np.zeros(BATCHES, dtype=np.int64)
        self.total, self.done = paths, 0

    chunk_paths = PlainSums.chunk_paths

    def absorb(self, first: int, out: np.ndarray, valid: np.ndarray) -> None:
        merge_blocks(self, first, out, valid)

    def merge(self, a: np.ndarray, block: np.ndarray) -> None:
        """Add one block's ``log sum Q^s`` (each ``s``) and ``sum log Q`` to a batch's."""
        k = len(self.powers)
        a[..., :k] = np.logaddexp(a[..., :k], block[..., :k])
        a[..., k] += block[..., k]

    def result(self) -> tuple[np.ndarray, np.ndarray]:
        """``(stats, counts)`` with the initial state at ``t = 0`` prepended."""
        lq0 = self.log_q0[:, None]
        with np.errstate(divide="ignore"):
            log_n = np.log(self.counts)  # -inf for an empty batch
        k = len(self.powers)
        start = np.empty(self.acc.shape[:2] + (1, k + 1))
        for j, s in enumerate(self.powers):
            start[:, :, 0, j] = log_n + s * lq0
        start[:, :, 0, k] = self.counts * lq0
        return np.concatenate([start, self.acc], axis=2), self.counts


class SquareSums:
    """``E[th^2](t)`` of eq. (6), shape ``(points, T)``."""

    reduction, label, unit = "forced", "sdesim forced", "forced chunk"

    offset = 0

    def __init__(self, cfg: EnsembleConfig, n_points: int):
        paths = cfg.sampling.paths
        self.cfg, self.group = cfg, block_size(paths)
        self.acc = np.zeros((n_points, cfg.grid.n_save))
        self.total, self.done = paths, 0

    chunk_paths = PlainSums.chunk_paths

    def absorb(self, first: int, out: np.ndarray, valid: np.ndarray) -> None:
        for b in range(out.shape[2]):
            self.acc += out[:, :, b].T

    def result(self) -> np.ndarray:
        s = self.cfg.sampling
        start = np.full((self.acc.shape[0], 1), s.x0[0] ** 2)
        return np.concatenate([start, self.acc / s.paths], axis=1)


def _round_chunk(chunk: int, group: int, paths: int) -> int:
    c = min(chunk, math.ceil(paths / group) * group)
    return max(group, (c // group) * group)


def run_chunks(
    acc: Any,
    points: Points,
    cfg: EnsembleConfig,
    scheme: Scheme,
    noise: Noise | None,
    meter: Meter,
    *,
    progress: bool,
    sync_amplitude: float = 0.0,
) -> Any:
    """Run the chunks of ``acc``'s paths not yet run for ``points``; return ``acc.result()``."""
    grid, sampling = cfg.grid, cfg.sampling
    ndev = len(sampling.devices)
    chunk = acc.chunk_paths(ndev)
    spec = ProgramSpec(
        scheme=scheme,
        noise=noise,
        grid=grid,
        chunk=chunk // ndev,
        group=acc.group,
        points=len(points),
        dtype=sampling.dtype,
        reduction=acc.reduction,
        x0=sampling.x0,
        independent=points.independent,
        structure=points.structure,
        sync_amplitude=sync_amplitude,
        power=getattr(acc, "power", 1.0),
        powers=getattr(acc, "powers", ()),
    )
    dtype = np.dtype(sampling.dtype)
    host = scheme.host_params(points.params, grid.dt)
    params = jax.tree_util.tree_map(lambda a: np.asarray(a, dtype=dtype), host)
    ran = drive(acc, spec, sampling.devices, params, points.seed, chunk, meter, progress=progress)
    meter.path_steps += float(ran) * grid.steps * len(points)
    return acc.result()


def drive(
    acc: Any,
    spec: Any,
    devices: tuple[Any, ...],
    params: Any,
    seeds: np.ndarray,
    chunk: int,
    meter: Meter,
    *,
    progress: bool,
) -> int:
    """The chunk loop: run the program ``spec`` (:class:`~sdesim.driver.mesh.Runner`) on
    ``acc``'s paths not yet run, ``chunk`` global path indices at a time, and hand each
    output to ``acc.absorb``.  ``acc`` has ``done``, ``total``, ``offset`` (added to the
    indices), ``label`` and ``unit`` (for the progress bar) and ``absorb(first, out, valid)``;
    ``spec`` is any chunk program (the schemes' or another, e.g. the synchrony model's).
    Returns the paths it ran."""
    start, stop = acc.done, acc.total

    def inputs(first: int) -> tuple[Any, ...]:
        idx = np.arange(first, first + chunk)
        return params, seeds, (acc.offset + idx).astype(np.uint32), idx < stop

    run = Runner(spec, devices, inputs(start))
    meter.compile_s += run.compile_s
    n_chunks = math.ceil((stop - start) / chunk)
    bar = tqdm(range(n_chunks), disable=not progress, desc=acc.label, leave=False)
    started = time.perf_counter()
    with Stage(acc.unit, n_chunks) as stage:
        for c in stage.track(bar):
            first = start + c * chunk
            args = inputs(first)
            acc.absorb(first, run(*args), args[3])
    acc.done = stop
    meter.run_s += time.perf_counter() - started
    return stop - start
