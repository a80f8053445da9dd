"""Shared timing for the suites: wall and CPU seconds of one call, and the machine they ran on.

Every timed call ends in ``jax.block_until_ready`` (sdesim's API returns numpy, which has
waited already), so a timing never stops before the work does.  CPU time counts the children
too (numba's and XLA's threads are this process's, ``RUSAGE_CHILDREN`` adds any subprocess), so
``cpu_s / wall_s`` is the cores a call kept busy: about 2 on 2 cores for a well split run.
"""

from __future__ import annotations

import os
import platform
import resource
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jax
import numpy as np

from sdesim.cores import vector_bits

__all__ = ["Timed", "best_of", "cpu_seconds", "machine", "timed", "vector_bits"]


@dataclass(frozen=True)
class Timed:
    """One call's output, its wall time [s] and the CPU time it used [s]."""

    out: Any
    wall_s: float
    cpu_s: float

    @property
    def cpu_over_wall(self) -> float:
        return self.cpu_s / self.wall_s if self.wall_s > 0 else float("nan")


def cpu_seconds() -> float:
    """CPU seconds used so far by this process and its children."""
    ch = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + ch.ru_utime + ch.ru_stime


def timed(fn: Callable[[], Any]) -> Timed:
    """``fn()`` timed, its output waited for."""
    c, t = cpu_seconds(), time.perf_counter()
    out = jax.block_until_ready(fn())
    return Timed(out, time.perf_counter() - t, cpu_seconds() - c)


def best_of(fn: Callable[[], Any], k: int = 5) -> tuple[Any, float]:
    """``fn()``'s output and the least wall time of ``k`` calls [s] (for calls of milliseconds,
    where one call's time is mostly the machine's noise)."""
    out, least = None, float("inf")
    for _ in range(k):
        t = timed(fn)
        out, least = t.out, min(least, t.wall_s)
    return out, least


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def machine() -> dict[str, Any]:
    """The machine and the versions that ran the benchmarks (``results.json['machine']``)."""
    vers: dict[str, Any] = {
        "python": platform.python_version(),
        "jax": jax.__version__,
        "numpy": np.__version__,
    }
    for mod in ("numba", "diffrax", "scipy"):
        try:
            vers[mod] = __import__(mod).__version__
        except ImportError:
            vers[mod] = None
    return {
        "cpu": _cpu_model(),
        "vector_bits": vector_bits(),
        "cores": os.cpu_count(),
        "affinity": len(os.sched_getaffinity(0)),
        "jax_devices": [str(d) for d in jax.devices()],
        **vers,
    }
