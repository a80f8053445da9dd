"""The combined model's critical crowd and accelerations, checked by Monte Carlo."""

import math
from pathlib import Path

import numpy as np

import sdesim
from analytic import growth_rate
from analytic.bridge import read_bridge
from analytic.bridge.comfort import stationary_response
from sdesim import simulate
from sdesim.bridge.crowd import critical_pedestrians_mc
from sdesim.driver import forced_response

MODES = Path(sdesim.__file__).parent / "examples" / "millennium.toml"


def test_the_monte_carlo_interval_holds_the_analytic_critical_crowd():
    for name in ("north span L1", "centre span L1"):
        mode = read_bridge(MODES, name).crowd_mode()
        # 80 damping times, not the default 40: at the critical crowd the walkers cancel the
        # damping (eta_eff = 0), E[Q]'s oscillation does not decay, and the window's part of
        # each rate's budget (its drift between halves, falling as 1 / W^2) is what sets the
        # crowd's interval; twice the window makes it a seventh of the bound below
        c = critical_pedestrians_mc(mode, 0.1, paths=1024, t_end_s=80.0 / mode.eta)
        assert c.holds, (name, c.analytic, c.ci95)
        assert c.ci95[1] - c.ci95[0] < 0.1 * c.analytic  # and it is tight enough to mean it
        # each crowd's rate interval holds the analytic rate too
        for (lo, hi), a in zip(c.rates_ci95, c.analytic_rates, strict=True):
            assert lo <= a <= hi


def test_negative_damping_by_the_reflection_eta_to_minus_eta():
    # past Arup's crowd eta_eff < 0.  th = exp(-eta t / 2) u turns eq. (8) into an undamped
    # equation that depends on eta^2 only, so Lambda(-eta) = Lambda(eta) + 2 eta: the Monte
    # Carlo at -eta against the hierarchy at +eta
    point = (0.02, 0.5, 0.1, 1.0, 0.5)
    ref = growth_rate(*point).growth_rate + 2 * point[0]
    r = simulate(-point[0], *point[1:], paths=4096, t_end=1000.0, progress=False)
    lo, hi = r.ci95
    assert lo <= ref <= hi, (ref, r.ci95)
    assert hi - lo < 0.2 * ref


def test_stationary_response_matches_the_simulated_forced_response():
    eta, omega, Omega, gamma, eps3 = 0.2, 1.0, 1.5, 0.5, 1.0
    paths = 16384
    fr = forced_response(
        eta,
        omega,
        0.0,
        Omega,
        gamma,
        eps3,
        paths=paths,
        t_end=300.0,
        dt=0.02,
        x0=(0.0, 0.0),
        progress=False,
    )
    late = np.asarray(fr.times) > 150.0  # the transient e^{-eta t / 2} is gone (< 1e-6)
    ms = float(np.mean(np.asarray(fr.rms_theta)[late] ** 2))
    ref = (stationary_response(eps3, 1.0, omega, eta, Omega, gamma).rms_displacement_mm / 1e3) ** 2
    # Var(th^2) <= 2 E[th^2]^2 (the Gaussian value; a wandering sinusoid has less), and an
    # average over times has no more variance than one time: a 4-sigma bound
    assert abs(ms - ref) <= 4 * math.sqrt(2.0 / paths) * ref
