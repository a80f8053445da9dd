"""benchmarks/gpu.sh refuses to run its suites where jax sees no GPU (they would run on the
CPU under a GPU's name): exit 2 and one line saying so, nothing written."""

import os
import subprocess
from pathlib import Path

import jax
import pytest

SCRIPT = Path(__file__).parents[2] / "benchmarks" / "gpu.sh"


@pytest.mark.skipif(
    any(d.platform == "gpu" for d in jax.devices()), reason="a GPU is here: the script would run"
)
def test_without_a_gpu_the_script_exits_2_with_one_line(tmp_path):
    env = {**os.environ, "SDESIM_GPU_NO_INSTALL": "1"}
    out = tmp_path / "gpu"
    r = subprocess.run([str(SCRIPT), str(out)], env=env, capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "jax sees no GPU" in r.stderr
    assert not out.exists()
