"""Every core from Python: ``import sdesim`` gives jax one CPU device per core, unless the user
chose a count or jax had started (then a warning naming the README's line).  The device count
is fixed when jax's backend starts, so each case runs in a fresh process."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from sdesim.cores import README_LINE

ROOT = Path(__file__).resolve().parents[2]
CORES = os.cpu_count() or 1


def _run(code: str, **env_extra: str) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("XLA_FLAGS", "JAX_NUM_CPU_DEVICES")}
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    env.update(env_extra)
    done = subprocess.run(
        [sys.executable, "-W", "error", "-c", code], env=env, capture_output=True, timeout=120
    )
    assert done.returncode == 0, done.stderr.decode(errors="replace")[-3000:]
    return json.loads(done.stdout.decode().splitlines()[-1])


_REPORT = "import json, jax; print(json.dumps(dict(devices=len(jax.devices()), found=found)))"


def test_import_sdesim_gives_one_device_per_core_and_the_run_uses_them():
    got = _run(
        "import sdesim\n"
        "from sdesim.cores import use_every_core\n"
        "found = use_every_core()  # a second call: the count is set, so it is a choice now\n"
        "r = sdesim.simulate(0.005, 0.5, 0.1, 1.0, 0.5, paths=64, t_end=5.0, progress=False)\n"
        "found = [found, r.as_dict()['devices']]\n" + _REPORT
    )
    assert got == dict(devices=CORES, found=["chosen", CORES])


@pytest.mark.parametrize(
    ("setup", "env"),
    [
        ("", {"XLA_FLAGS": "--xla_force_host_platform_device_count=1"}),
        ("import jax; jax.config.update('jax_num_cpu_devices', 1)\n", {}),
        ("", {"JAX_NUM_CPU_DEVICES": "1"}),
    ],
    ids=["XLA_FLAGS", "jax_num_cpu_devices", "JAX_NUM_CPU_DEVICES"],
)
def test_a_count_the_user_chose_is_left_alone(setup, env):
    got = _run(setup + "import sdesim\nfrom sdesim.cores import use_every_core\n"
               "found = use_every_core()\n" + _REPORT, **env)  # fmt: skip
    assert got == dict(devices=1, found="chosen")


@pytest.mark.skipif(CORES < 2, reason="one core: one device is every core")
def test_after_jax_started_it_warns_with_the_readmes_line():
    got = _run(
        "import warnings, jax, jax.numpy as jnp\n"
        "jnp.ones(1).block_until_ready()  # the backend starts with one device\n"
        "with warnings.catch_warnings(record=True) as seen:\n"
        "    warnings.simplefilter('always')\n"
        "    import sdesim\n"
        "found = [str(w.message) for w in seen if w.category.__name__ == 'FewerDevicesThanCores']\n"
        + _REPORT
    )
    assert got["devices"] == 1 and len(got["found"]) == 1
    assert README_LINE in got["found"][0]
    assert README_LINE in (ROOT / "README.md").read_text()
