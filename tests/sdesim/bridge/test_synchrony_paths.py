"""The synchrony model's paths: the incoherent level, the noise, and numbers that do not depend
on the chunk or the devices."""

import math
from dataclasses import asdict, replace

import numpy as np
import pytest

from analytic import ParameterError
from sdesim.bridge.synchrony_paths import (
    CrowdProgram,
    initial_walkers,
    simulate_crowd,
    simulate_crowds,
)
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


def _angle_form(m, om, th, dt, steps):
    """Eq. (1) by Heun's step on the walkers' angles (the arctangent form): the amplitude and
    the order parameter after ``steps`` steps of ``dt`` from rest."""
    w = m.omega_rad_s
    x = v = 0.0

    def rhs(x, v, th):
        amp, psi = math.hypot(x, v / w), math.atan2(x, v / w)
        f = m.G_n * np.sum(np.sin(th)) - m.damping_n_s_m * v - m.stiffness_n_m * x
        return v, f / m.modal_mass_kg, om + m.C_per_m_s * amp * np.sin(psi - th + m.alpha_rad)

    for _ in range(steps):
        a1, b1, c1 = rhs(x, v, th)
        a2, b2, c2 = rhs(x + dt * a1, v + dt * b1, th + dt * c1)
        x, v, th = x + 0.5 * dt * (a1 + a2), v + 0.5 * dt * (b1 + b2), th + 0.5 * dt * (c1 + c2)
    return math.hypot(x, v / w), abs(np.mean(np.exp(1j * th)))


def test_the_phasor_step_agrees_with_the_angle_form_to_second_order():
    import jax

    n, t_end = 30, 20.0
    with jax.enable_x64(True):
        om, c, s, _ = initial_walkers(CrowdProgram(FAST, 32, 0.02, 1, 1, "float64"), 0, 0)
    om, th = np.asarray(om)[:n], np.arctan2(np.asarray(s), np.asarray(c))[:n]
    gaps = []
    for dt in (0.02, 0.01):
        r = simulate_crowd(FAST, n, paths=1, t_end_s=t_end, dt_s=dt, save_every_s=t_end)
        amp, order = _angle_form(FAST, om, th, dt, round(t_end / dt))
        assert r.order[0, -1] == pytest.approx(order, rel=1e-6)
        gaps.append(abs(r.amplitude[0, -1] - amp) / amp)
    # the Cayley rotor's delta^3 / 12 a step: the two forms part at second order in dt
    # (3.75 seen; the gap, 1e-8 of the amplitude, is far above the rounding's 1e-13)
    assert gaps[0] < 1e-7 and 3.0 < gaps[0] / gaps[1] < 5.3


def test_padding_walkers_neither_push_nor_listen():
    a = simulate_crowd(FAST, 30, paths=4, t_end_s=20.0)
    (b,) = simulate_crowds(FAST, [30], seeds=[0], paths=4, t_end_s=20.0, walkers=64)
    # the same walkers (each drawn from its own key), 34 idle ones beside them: the sums over
    # the walkers run over other lengths, so equal to rounding, not bit for bit
    np.testing.assert_allclose(a.amplitude, b.amplitude, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(a.order, b.order, rtol=1e-9)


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
