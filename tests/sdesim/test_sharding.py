"""Scale-out: paths split over devices and processes give the single-device result bit for bit.

Each device runs the one-device chunk program on its own contiguous slice of global path
indices, and every random number derives from the global index, so the split is invisible:
``growth_rate``, ``ci95`` and the curves must be *equal*, not close. The device layout is fixed
when jax starts, so each layout runs in a fresh process (``_sharding_worker.py``).
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from analytic._validate import ParameterError
from sdesim import simulate

WORKER = Path(__file__).with_name("_sharding_worker.py")
ROOT = Path(__file__).resolve().parents[2]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    env.pop("XLA_FLAGS", None)  # the worker sets its own device count
    return env


@pytest.fixture(scope="module")
def single(tmp_path_factory) -> dict:
    """The reference: the same cases on one device, in this process."""
    sys.path.insert(0, str(WORKER.parent))
    try:
        from _sharding_worker import cases
    finally:
        sys.path.remove(str(WORKER.parent))
    return cases(devices=1)


def _assert_identical(ref: dict, got, layout: tuple[int, int]) -> None:
    # exact by construction, the claim under test: each path's operations depend on its index
    # alone, and its block's sums are pairwise adds in a fixed order (sdesim.driver.programs)
    assert tuple(got["layout"]) == layout
    assert set(ref) == set(got.files) - {"layout"}
    for name, value in ref.items():
        np.testing.assert_array_equal(got[name], value, err_msg=name, strict=True)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_two_processes_of_two_host_devices_match_one_device_bit_for_bit(single, tmp_path):
    # Both ways of splitting at once, in one distributed run (each layout costs a fresh
    # process's compilation, ~15 s): jax.distributed on localhost, 2 processes, each given two
    # host devices by XLA_FLAGS=--xla_force_host_platform_device_count=2 as a user would set
    # it. The mesh of 4 spans the processes (cross-process gather on CPU goes through gloo) and
    # each process feeds its own 2 devices their slices; the chunks are padded to a multiple of
    # 4 and the robust populations rounded up to one: every process gets the full result,
    # equal to the single device's.
    port = _free_port()
    env = _env()
    env["XLA_FLAGS"] = "--xla_force_host_platform_device_count=2"
    outs = [tmp_path / f"p{i}.npz" for i in range(2)]
    procs = [
        subprocess.Popen(
            [
                sys.executable,
                str(WORKER),
                str(outs[i]),
                "--devices",
                "-1",
                "--process",
                str(i),
                "--processes",
                "2",
                "--port",
                str(port),
            ],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
        )
        for i in range(2)
    ]
    logs = []
    try:
        for p in procs:
            logs.append(p.communicate(timeout=150)[0].decode(errors="replace"))
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    for p, log in zip(procs, logs, strict=True):
        assert p.returncode == 0, log[-3000:]
    for out in outs:
        with np.load(out) as got:
            _assert_identical(single, got, (2, 4))


def _long_run(devices: int, out: Path) -> np.lib.npyio.NpzFile:
    done = subprocess.run(
        [sys.executable, str(WORKER), str(out), "--devices", str(devices), "--long"],
        env=_env(),
        capture_output=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr.decode(errors="replace")[-3000:]
    return np.load(out)


def test_the_default_chunk_over_a_long_run_is_bit_for_bit_on_one_and_two_devices(tmp_path):
    # T = 600 with the default chunk: 4096 paths a device on one device, 2048 on each of two,
    # so the two programs differ in shape.  Long enough that the blocks' largest octaves leave
    # 0, where a product and a sum that XLA fused into one multiply-add in one of the shapes
    # alone once moved log_mean_q by 1.8e-15 (sdesim.driver.programs.block_stats).
    one = _long_run(1, tmp_path / "one.npz")
    two = _long_run(2, tmp_path / "two.npz")
    assert tuple(one["layout"]) == (1, 1) and tuple(two["layout"]) == (1, 2)
    for name in set(one.files) - {"layout"}:
        np.testing.assert_array_equal(two[name], one[name], err_msg=name, strict=True)


def test_devices_argument_is_checked():
    with pytest.raises(ParameterError, match="devices"):
        simulate(0.005, 0.5, 0.1, 1.0, 0.5, paths=64, t_end=5.0, devices=0, progress=False)
    with pytest.raises(ParameterError, match="devices"):
        simulate(0.005, 0.5, 0.1, 1.0, 0.5, paths=64, t_end=5.0, devices=["cpu"], progress=False)
