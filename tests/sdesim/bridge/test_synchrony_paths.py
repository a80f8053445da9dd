"""The synchrony model's paths: the incoherent level, the noise, and numbers that do not depend
on the chunk or the devices."""

import math
from dataclasses import asdict, replace

import numpy as np
import pytest

from analytic import ParameterError
from sdesim.bridge.synchrony_paths import simulate_crowd
from tests.sdesim.bridge.north_span import FAST


def test_an_uncoupled_crowd_stays_at_the_incoherent_order():
    m = replace(FAST, G_n=30.0, C_per_m_s=1e-9)
    r = simulate_crowd(m, 50, paths=64, t_end_s=60.0)
    late = r.order[:, -10:].mean(axis=1)
    # |mean of 50 uniform phasors|: mean sqrt(pi / (4 N)) (Rayleigh), sd ~ 0.52 / sqrt(N)
    se = 0.52 / math.sqrt(50) / math.sqrt(64)
    assert abs(late.mean() - math.sqrt(math.pi / 200)) < 4 * se


def test_paths_do_not_depend_on_the_chunk():
    a = simulate_crowd(FAST, 30, paths=6, t_end_s=20.0, chunk=6)
    b = simulate_crowd(FAST, 30, paths=6, t_end_s=20.0, chunk=4)
    # exact on any one CPU: a path's operations depend on its index alone (its sum over the
    # walkers runs over the same length whatever the chunk)
    np.testing.assert_array_equal(a.amplitude, b.amplitude)
    np.testing.assert_array_equal(a.order, b.order)


def test_phase_noise_delays_the_onset():
    noisy = replace(FAST, gamma=0.8)
    calm = simulate_crowd(FAST, 45, paths=8, t_end_s=200.0)
    hot = simulate_crowd(noisy, 45, paths=8, t_end_s=200.0)
    assert hot.order[:, -20:].mean() < calm.order[:, -20:].mean()


def test_bad_settings_name_the_parameter():
    with pytest.raises(ParameterError, match="dt_s"):
        simulate_crowd(FAST, 10, dt_s=0.5)
    with pytest.raises(ParameterError, match="walker-steps"):
        simulate_crowd(FAST, 100_000, paths=10_000, t_end_s=1e4)


def test_two_host_devices_give_the_same_paths(tmp_path):
    import os
    import subprocess
    import sys

    code = (
        "import jax, sys, numpy as np\n"
        "jax.config.update('jax_num_cpu_devices', 2)\n"
        "from sdesim.bridge.synchrony import SynchronyModel\n"
        "from sdesim.bridge.synchrony_paths import simulate_crowd\n"
        f"m = SynchronyModel(**{asdict(FAST)!r})\n"  # FAST, field by field
        "assert len(jax.devices()) == 2\n"
        "r = simulate_crowd(m, 30, paths=6, t_end_s=20.0, chunk=4)\n"
        "np.savez(sys.argv[1], a=r.amplitude, o=r.order)\n"
    )
    out = tmp_path / "two.npz"
    env = {k: v for k, v in os.environ.items() if k != "XLA_FLAGS"}
    subprocess.run([sys.executable, "-c", code, str(out)], env=env, check=True, timeout=300)
    two = np.load(out)
    one = simulate_crowd(FAST, 30, paths=6, t_end_s=20.0, chunk=4)
    np.testing.assert_array_equal(one.amplitude, two["a"])
    np.testing.assert_array_equal(one.order, two["o"])
