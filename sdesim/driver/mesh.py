"""Scale-out: a chunk program split over a 1-D mesh of devices, by path.

Every device runs the very program a one-device run with its chunk size would run, on its own
contiguous slice of whole blocks of global path indices (``shard_map``: no communication
inside), and its blocks land in order along the output's block axis, so the split changes no
number.  Under ``jax.distributed`` the mesh spans the processes; every process feeds only the
slices of its own devices, and the (small) per-block output is gathered to every process.
"""

from __future__ import annotations

import functools
import time
from typing import Any

import jax
import numpy as np
from jax.experimental import multihost_utils
from jax.sharding import Mesh, NamedSharding
from jax.sharding import PartitionSpec as P

from analytic._validate import ParameterError, check_int
from sdesim.cores import vector_bits

__all__ = [
    "resolve_devices",
    "Runner",
    "clear_cache",
    "compiler_options",
    "CPU_OPTIONS",
    "CPU_FLOAT64_OPTIONS",
]

AXIS = "paths"  # the mesh axis the chunk's paths (and the reduction blocks) are split over
_IN_SPECS = (P(), P(), P(AXIS), P(AXIS))  # params, seeds, path indices, valid


def out_specs(spec: Any) -> Any:
    """The output's partition over the mesh: each leaf of ``spec.out_layout()`` (a
    :class:`~sdesim.driver.programs.PathAxis`) names the axis the paths (or their blocks) lie
    on."""
    return jax.tree_util.tree_map(
        lambda a: P(*(AXIS if i == a.at else None for i in range(a.ndim))), spec.out_layout()
    )


def resolve_devices(devices: Any) -> tuple[Any, ...]:
    """``None``: every device of every process (``jax.devices()``); an int ``n``: the first ``n``
    of them; else a sequence of ``jax.Device``."""
    if devices is None:
        return tuple(jax.devices())
    if isinstance(devices, (int, np.integer)) and not isinstance(devices, bool):
        avail = jax.devices()
        n = check_int("devices", int(devices), lo=1, hi=len(avail))
        return tuple(avail[:n])
    try:
        devs = tuple(devices)
    except TypeError:
        devs = ()
    if not devs or not all(isinstance(d, jax.Device) for d in devs):
        raise ParameterError(
            f"devices = {devices!r} is not allowed: give None, a positive int, "
            "or a non-empty sequence of jax.Device"
        )
    return devs


def _abstract(args: tuple[Any, ...], mesh: Mesh) -> tuple[Any, ...]:
    """The shapes, dtypes and shardings of a chunk's inputs (what the program compiles for)."""
    out = []
    for arg, pspec in zip(args, _IN_SPECS, strict=True):
        sharding = NamedSharding(mesh, pspec)
        out.append(
            jax.tree_util.tree_map(
                lambda a, sh=sharding: jax.ShapeDtypeStruct(np.shape(a), _dtype(a), sharding=sh),
                arg,
            )
        )
    return tuple(out)


def _dtype(a: Any) -> Any:
    return a.dtype if hasattr(a, "dtype") else np.asarray(a).dtype


@functools.lru_cache(maxsize=64)
def _compiled(spec: Any, devices: tuple[Any, ...], shapes: Any) -> tuple[Any, Mesh, float]:
    """The program for ``spec`` split over ``devices``, compiled ahead of time for inputs of
    the ``shapes`` (a hashable :func:`_signature`), and the seconds the compilation took (the
    cache makes later calls free)."""
    treedef, leaves = shapes
    mesh = Mesh(np.asarray(devices, dtype=object), (AXIS,))
    body = jax.shard_map(
        spec.build(), mesh=mesh, in_specs=_IN_SPECS, out_specs=out_specs(spec), check_vma=False
    )
    example = jax.tree_util.tree_unflatten(
        treedef, [np.zeros(shape, dtype) for shape, dtype in leaves]
    )
    started = time.perf_counter()
    exe = (
        jax.jit(body)
        .lower(*_abstract(example, mesh))
        .compile(compiler_options(devices, spec.dtype))
    )
    return exe, mesh, time.perf_counter() - started


def _signature(args: tuple[Any, ...]) -> Any:
    leaves, treedef = jax.tree_util.tree_flatten(args)
    return treedef, tuple((tuple(np.shape(a)), np.dtype(_dtype(a)).str) for a in leaves)


#: XLA's CPU options for the chunk programs; each changes how the code is generated, not
#: what it computes (the results are the same to the last bit; benchmarks/step_parts.py).
CPU_OPTIONS: dict[str, Any] = {
    # lets a loop update its carried arrays in place where they do not alias (the rotor
    # step: no copy a step)
    "xla_cpu_copy_insertion_use_region_analysis": True,
}
#: For float64 programs on CPUs with 512-bit vectors (AVX-512) only: XLA's default is 256, and
#: 512 made the default run 1.3-1.5x shorter there.  On an AVX2 CPU the two widths ran the
#: default equally fast (benchmarks/step_parts.py, "XLA's 256-bit vectors": 1.00x wall, 1.03x
#: CPU on a 2-core AMD EPYC), so the width follows the CPU (:func:`sdesim.cores.vector_bits`).
#: Not for float32, whose results move in the last bit with the width (measured; float64's
#: do not).
CPU_FLOAT64_OPTIONS: dict[str, Any] = {"xla_cpu_prefer_vector_width": 512}


def compiler_options(devices: tuple[Any, ...], dtype: str) -> dict[str, Any] | None:
    """The options a chunk program of ``dtype`` compiles with: :data:`CPU_OPTIONS` (and
    :data:`CPU_FLOAT64_OPTIONS` for float64 where the CPU has 512-bit vectors) on CPU
    devices, none on others."""
    if not all(d.platform == "cpu" for d in devices):
        return None
    wide = dtype == "float64" and vector_bits() == 512
    return {**CPU_OPTIONS, **(CPU_FLOAT64_OPTIONS if wide else {})}


def clear_cache() -> None:
    """Forget the compiled programs (benchmarks time compilation with it)."""
    _compiled.cache_clear()


class Runner:
    """Places a chunk's inputs on the mesh, runs the program, returns its output as numpy.

    Every process of a ``jax.distributed`` run calls it with the same global inputs, in the
    same order; each process feeds only the slices of its own devices, and the output is
    gathered to every process, so every process merges the same blocks in the same order.
    ``spec`` is a chunk program's static description: hashable, with ``build()`` (the
    per-device body ``(params, seeds, indices, valid) -> output``), ``out_layout()`` (where the
    paths lie in the output) and ``dtype`` (:class:`~sdesim.driver.programs.ProgramSpec`, or
    another program, e.g. the synchrony model's paths).  ``example`` is a chunk's inputs ``(params, seed, indices, valid)``, whose shapes the
    program is compiled for; ``compile_s`` is the compilation this runner caused (0 when the
    program was cached).
    """

    def __init__(self, spec: Any, devices: tuple[Any, ...], example: tuple[Any, ...]):
        hits = _compiled.cache_info().hits
        self.run, self.mesh, seconds = _compiled(spec, devices, _signature(example))
        self.compile_s = 0.0 if _compiled.cache_info().hits > hits else seconds

    def __call__(self, *args: Any) -> Any:
        placed = []
        for arg, pspec in zip(args, _IN_SPECS, strict=True):
            sharding = NamedSharding(self.mesh, pspec)
            placed.append(
                jax.tree_util.tree_map(lambda a, sh=sharding: _place(np.asarray(a), sh), arg)
            )
        return jax.tree_util.tree_map(_gathered, self.run(*placed))


def _gathered(out: jax.Array) -> np.ndarray:
    """An output as numpy, gathered to every process when the mesh spans several."""
    if out.is_fully_addressable:
        return np.asarray(out)
    return np.asarray(multihost_utils.process_allgather(out, tiled=True))


def _place(x: np.ndarray, sharding: NamedSharding) -> jax.Array:
    return jax.make_array_from_callback(x.shape, sharding, lambda index: x[index])
