"""The fragility curves' paths: the phasor-and-Cayley Heun step against SciPy's DOP853 on the
angle form of the same equations, its second order, and numbers that depend on a crowd and its
index only."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from analytic import ParameterError
from analytic.bridge.fragility import Crowds
from sdesim.bridge.fragility_paths import PAD, peak_accelerations

# Strogatz et al.'s north span (M, K) with a strong coupling, so that the walkers' phases move
# within the run and the coupling's terms are tested, not only the free rotation.
M, K = 1.13e5, 4.73e6
W = math.sqrt(K / M)
ALPHA = math.pi / 2


def _crowds(k=3, n=12, seed=0):
    """``k`` crowds of ``n`` walkers drawn by hand (not from a file): forces of ~300 N, a
    coupling strong enough to pull the phases within the run, damping below the mode's own."""
    rng = np.random.default_rng(seed)
    shape = (k, n)
    mass = M * (1 + 0.02 * rng.standard_normal(k))
    return Crowds(
        force_n=300.0 * rng.uniform(0.5, 1.0, shape),
        coupling_per_m_s=16.0 * rng.uniform(0.5, 1.0, shape),
        natural_rad_s=W + 0.3 * rng.standard_normal(shape),
        phase0=rng.uniform(0, 2 * np.pi, shape),
        mass_kg=mass,
        damping_n_s_m=np.full(k, 4.0e3),
        stiffness_n_m=K,
        omega_rad_s=np.sqrt(K / mass),
        phi=np.ones(shape),
        walker_damping_n_s_m=np.zeros(shape),
        gait_hz=np.ones(shape),
    )


def _reference_peaks(c: Crowds, j: int, t_end: float, steps: tuple[float, ...]) -> list[float]:
    """Crowd ``j`` by DOP853 at rtol 1e-11 on the angle form (A, Psi from x and x' / Omega):
    its peak |q''| on the grid of each step in ``steps`` (the program's peak is over its grid)."""
    g, kap, nat = c.force_n[j], c.coupling_per_m_s[j], c.natural_rad_s[j]
    m, b, w = c.mass_kg[j], c.damping_n_s_m[j], c.omega_rad_s[j]

    def acc(x, v, th):
        return (g @ np.sin(th) - b * v - K * x) / m

    def rhs(t, y):
        x, v, th = y[0], y[1], y[2:]
        amp, psi = math.hypot(x, v / w), math.atan2(x, v / w)
        return np.concatenate(([v, acc(x, v, th)], nat + kap * amp * np.sin(psi - th + ALPHA)))

    y0 = np.concatenate(([0.0, 0.0], c.phase0[j]))
    sol = solve_ivp(rhs, (0, t_end), y0, "DOP853", dense_output=True, rtol=1e-11, atol=1e-13)
    peaks = []
    for dt in steps:
        y = sol.sol(np.arange(round(t_end / dt)) * dt)
        peaks.append(float(np.max(np.abs(acc(y[0], y[1], y[2:])))))
    return peaks


STEPS = (0.02, 0.01)


@pytest.fixture(scope="module")
def runs():
    c = _crowds()
    return c, {dt: peak_accelerations(c, t_end_s=40.0, dt_s=dt, alpha_rad=ALPHA)[0] for dt in STEPS}


def test_the_step_holds_an_independent_integrator_at_second_order(runs):
    c, out = runs
    ref = np.array([_reference_peaks(c, j, 40.0, STEPS) for j in range(c.mass_kg.size)])
    err = {dt: np.abs(out[dt] / ref[:, i] - 1) for i, dt in enumerate(STEPS)}
    # Heun is second order: at dt = 0.01 s the peaks are within ~1e-2 of their size (the
    # crowds' phases lock within the run, which amplifies a step's error); a first-order step,
    # a wrong coupling term or a lost walker is off by far more, and halves its error, not
    # quarters it, as dt halves
    assert err[0.01].max() < 1e-2, err
    assert err[0.02].sum() / err[0.01].sum() > 2.8, err  # 4 for order 2, 2 for order 1


def test_the_coupling_moves_the_paths(runs):
    """The contrary case: without coupling the same crowds peak elsewhere (the test above would
    not pass a step that dropped the coupling)."""
    c, out = runs
    loose = Crowds(**{**c.__dict__, "coupling_per_m_s": np.zeros_like(c.coupling_per_m_s)})
    peak, _ = peak_accelerations(loose, t_end_s=40.0, dt_s=0.02, alpha_rad=ALPHA)
    assert np.all(np.abs(out[0.02] / peak - 1) > 0.05), (out[0.02], peak)


def test_a_crowd_does_not_depend_on_the_others_or_the_padding():
    c = _crowds(k=3, n=PAD + 4)
    one = Crowds(**{k: v[1:2] if isinstance(v, np.ndarray) else v for k, v in c.__dict__.items()})
    peak3, amp3 = peak_accelerations(c, t_end_s=10.0, dt_s=0.02, alpha_rad=ALPHA)
    peak1, amp1 = peak_accelerations(one, t_end_s=10.0, dt_s=0.02, alpha_rad=ALPHA)
    # exact on any one CPU: a crowd is a lane of the same elementwise operations, and its sum
    # over walkers is XLA's row reduction over the same padded length, whose order follows that
    # length and the vector width, not the number of crowds
    assert peak1[0] == peak3[1] and amp1[0] == amp3[1]


def test_a_step_too_coarse_for_the_mode_is_refused():
    with pytest.raises(ParameterError, match="fragility.dt_s"):
        peak_accelerations(_crowds(), t_end_s=10.0, dt_s=0.5, alpha_rad=ALPHA)


def test_a_lower_cap_only_freezes_what_passed_it():
    """Frozen past the cap, a crowd keeps a peak past it; one that never reaches it runs the
    whole time, so its peak is the same to the bit as under the default cap (the while loop
    that stops a frozen block changes no number)."""
    c = _crowds(k=6, n=PAD)
    full, _ = peak_accelerations(c, t_end_s=40.0, dt_s=0.02, alpha_rad=ALPHA)
    cap = float(np.median(full))
    low, _ = peak_accelerations(c, t_end_s=40.0, dt_s=0.02, alpha_rad=ALPHA, cap_m_s2=cap)
    below = full <= cap
    assert below.any() and (~below).any()
    np.testing.assert_array_equal(low[below], full[below])
    assert np.all(low[~below] > cap) and np.all(low[~below] <= full[~below])


def test_a_crowd_padded_or_stacked_with_a_larger_one_keeps_its_peak():
    from sdesim.bridge.fragility_paths import padded_walkers, stack_crowds

    small, big = _crowds(k=2, n=5, seed=1), _crowds(k=2, n=20, seed=2)
    alone, _ = peak_accelerations(small, t_end_s=10.0, dt_s=0.02, alpha_rad=ALPHA)
    both, _ = peak_accelerations(
        stack_crowds([small, big]), t_end_s=10.0, dt_s=0.02, alpha_rad=ALPHA, walkers=40
    )
    # idle walkers add zeros to the sums: equal to the last bits of a longer reduction
    np.testing.assert_allclose(both[:2], alone, rtol=1e-12)
    assert [padded_walkers(n) for n in (1, 8, 24, 25, 41, 65)] == [24, 24, 24, 40, 64, 96]
    with pytest.raises(ParameterError, match="walkers = 12"):
        peak_accelerations(big, t_end_s=1.0, dt_s=0.02, alpha_rad=ALPHA, walkers=12)
