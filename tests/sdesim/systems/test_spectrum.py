"""Moment Lyapunov exponents of any linear system: eq. (8) through the general path equals the
built-in spectrum; a four-state system's Lambda(4) holds the p-th moment hierarchy's."""

from __future__ import annotations

import numpy as np

from analytic import moment_exponent
from analytic.systems import mathieu, read_family
from sdesim import moment_spectrum
from tests.conditioning import path_rounding, slope_rounding


def test_eq8_spectrum_through_the_general_path():
    p = (0.005, 0.5, 0.1, 1.0, 0.5)
    kw = dict(p=(-1.0, 0.5, 2.0), paths=512, t_end=100.0, progress=False)
    a = moment_spectrum(mathieu(*p), **kw)
    b = moment_spectrum(*p, **kw)
    # the same paths by the same step written twice: log E[Q^(p/2)] (|p / 2| <= 1) of the two
    # agree to path_rounding over 2000 steps, each exponent to the slope of that over the
    # default window, the second half (tests/conditioning.py: 2.5e-12; 5e-18 seen)
    tol = slope_rounding(path_rounding(round(100.0 / 0.05)), 50.0)
    np.testing.assert_allclose(a.Lambda_mc, b.Lambda_mc, rtol=0, atol=tol)
    assert a.Lambda[2] is not None and abs(a.Lambda[2] - b.Lambda[2]) < 1e-10
    assert a.system["dimension"] == 2 and a.as_dict()["system"]["name"]


def test_four_state_fourth_moment_holds_its_hierarchy():
    # the coupled oscillators at a stable, light-tailed point: Lambda(4) by Monte Carlo holds
    # the fourth-moment hierarchy's value within its interval plus the step's O(dt^2) bias
    # (about 1e-4 here, far below the interval's half-width)
    system = read_family("sdesim/examples/systems/coupled_oscillators.toml").system(
        Omega=1.2, gamma=0.3
    )
    r = moment_spectrum(system, p=(4.0,), paths=2048, t_end=300.0, seed=3, progress=False)
    ref = moment_exponent(system, 4, truncation=12).growth_rate
    assert r.Lambda[0] is not None and abs(r.Lambda[0] - ref) < 1e-10
    lo, hi = r.Lambda_mc_ci95[0]
    assert lo < ref < hi, (r.Lambda_mc, r.Lambda_mc_ci95, ref)
