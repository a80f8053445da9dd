"""Every core from the first call: jax's CPU backend given one device per core.

XLA runs a chunk program on one core per device, and jax's CPU backend starts with one device
unless told otherwise, so a Python user would run on one core of many (the command line always
made one device per core).  :func:`use_every_core` is the one place that decides it, run by
``import sdesim`` and by the ``sdesim`` command: it sets ``jax_num_cpu_devices`` to the core
count where the user has not chosen a count (``XLA_FLAGS=--xla_force_host_platform_device_count``
or ``jax_num_cpu_devices`` already set, ``JAX_NUM_CPU_DEVICES`` included) and jax's backend has
not started; where the backend has started with fewer devices than cores it warns, naming the
README's line (the count is fixed once the backend is up).  Results do not depend on the number
of devices (tests/sdesim/test_sharding.py), so the choice changes only the speed.
"""

from __future__ import annotations

import functools
import os
import warnings
from pathlib import Path

__all__ = ["README_LINE", "FewerDevicesThanCores", "use_every_core", "vector_bits"]

#: What the README tells a user to run first (``README.md``, "Many devices, GPUs and hosts").
README_LINE = 'jax.config.update("jax_num_cpu_devices", os.cpu_count())'
_FLAG = "xla_force_host_platform_device_count"
_UNSET = -1  # jax's default for jax_num_cpu_devices: one device


class FewerDevicesThanCores(RuntimeWarning):
    """jax's CPU backend started with fewer devices than cores, before sdesim could set them."""


def use_every_core() -> str:
    """One jax CPU device per core where the user has not chosen and jax has not started.

    Returns what it found: ``'set'`` (the count is now the core count), ``'chosen'`` (the user
    set a count: left alone), ``'started'`` (the backend was up with fewer devices than cores:
    warned, :class:`FewerDevicesThanCores`) or ``'enough'`` (it was up with a device per core).
    """
    import jax

    cores = os.cpu_count() or 1
    chosen = jax.config.jax_num_cpu_devices  # type: ignore[attr-defined]
    if _FLAG in os.environ.get("XLA_FLAGS", "") or chosen != _UNSET:
        return "chosen"
    try:
        jax.config.update("jax_num_cpu_devices", cores)  # type: ignore[no-untyped-call]
        return "set"
    except RuntimeError:  # the backend has started: its device count is fixed
        pass
    have = len(jax.devices("cpu"))
    if have >= cores:
        return "enough"
    warnings.warn(
        f"jax started before sdesim was imported, with {have} CPU device(s) for {cores} cores: "
        f"ensembles run on {have} core(s). To use every core, import sdesim before any jax "
        f"computation or run `{README_LINE}` first thing (README, 'Many devices, GPUs and "
        "hosts').",
        FewerDevicesThanCores,
        stacklevel=2,
    )
    return "started"


@functools.cache
def vector_bits() -> int | None:
    """The widest SIMD registers this CPU has for floats [bits]: 512 (AVX-512F), 256 (AVX),
    128 (SSE2), from ``/proc/cpuinfo``'s flags; ``None`` where it cannot tell (not Linux, not
    x86).  The chunk programs' vector width is chosen by it
    (:func:`sdesim.driver.mesh.compiler_options`)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return None
    for line in text.splitlines():
        if line.startswith("flags"):
            flags = set(line.split(":", 1)[1].split())
            for flag, bits in (("avx512f", 512), ("avx", 256), ("sse2", 128)):
                if flag in flags:
                    return bits
    return None
