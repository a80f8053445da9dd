"""The walkers' own damping and the combined model's critical crowd (analytic.bridge.crowd)."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import sdesim
from analytic import assess, growth_rate
from analytic.bridge import read_bridge, read_modes
from analytic.bridge.crowd import (
    CrowdMode,
    arup_critical_pedestrians,
    combined_critical_pedestrians,
    required_damping_ratio,
)

EXAMPLES = Path(sdesim.__file__).parent / "examples"
MODES = EXAMPLES / "millennium.toml"


def test_without_the_parametric_term_it_is_arups_formula_exactly():
    for b in read_modes(MODES):
        cm = replace(b.crowd_mode(), b_per_walker=0.0)
        f, zeta, M = cm.frequency_hz, cm.damping_ratio, cm.modal_mass_kg
        arup = 8 * math.pi * f * zeta * M / 300.0  # Dallard et al. (2001), p = 1/2
        # closed forms of a handful of scalar operations: within ~1e-15 relative; and eta_eff
        # there is eta minus the walkers' share of it, a cancellation to a few eps of eta
        assert combined_critical_pedestrians(cm, 0.1) == pytest.approx(arup, rel=1e-12)
        assert arup_critical_pedestrians(f, zeta, M) == pytest.approx(arup, rel=1e-12)
        # eta_eff vanishes there: the damping is all used up
        assert cm.eta_eff(arup) == pytest.approx(0.0, abs=1e-12 * cm.eta)


def test_the_combined_crowd_is_the_root_of_the_growth_rate():
    cm = read_bridge(MODES, "centre span L1").crowd_mode()
    for gamma in (0.0, 0.1, 1.0):
        n = combined_critical_pedestrians(cm, gamma)
        arup = arup_critical_pedestrians(
            cm.frequency_hz, cm.damping_ratio, cm.modal_mass_kg, cm.k, cm.participation
        )
        assert n <= arup  # the parametric term only adds instability
        assert cm.growth_rate(0.999 * n, gamma) < 0 < cm.growth_rate(1.001 * n, gamma)


def test_a_strong_parametric_term_lowers_the_crowd_below_arups():
    # a mode at omega = Omega/2 with a large depth per walker: the tongue is reached first
    cm = CrowdMode(
        omega=3.0,
        eta=0.06,
        modal_mass_kg=1e5,
        participation=0.5,
        b_per_walker=2e-4,
        Omega=6.0,
        k=300.0,
    )
    arup = cm.eta * cm.modal_mass_kg / (cm.k * cm.participation)
    n = combined_critical_pedestrians(cm, 0.0)
    assert n < 0.9 * arup
    # at that crowd, eq. (8) with eta_eff and b(N) sits on the Floquet boundary
    r = growth_rate(cm.eta_eff(n), cm.omega, cm.b_per_walker * n, cm.Omega, 0.0)
    assert r.method == "floquet" and abs(r.growth_rate) < 1e-7


def test_without_the_walkers_damping_it_is_the_papers_critical_crowd():
    b = read_bridge(EXAMPLES / "millennium_central.toml")
    cm = replace(b.crowd_mode(), k=0.0)
    a = assess(b)
    for v in a.verdicts[:3]:
        assert combined_critical_pedestrians(cm, v.gamma) == pytest.approx(
            v.critical_pedestrians, rel=1e-4
        )


def test_required_damping_makes_the_crowd_critical():
    b = read_bridge(MODES, "north span L1")
    cm = b.crowd_mode()
    n = 161.0
    zeta = required_damping_ratio(cm, n, 0.1)
    # a mode with that damping ratio has exactly this crowd as its critical one
    retrofit = replace(cm, eta=2 * zeta * cm.omega)
    assert combined_critical_pedestrians(retrofit, 0.1) == pytest.approx(n, rel=1e-6)
    assert zeta == pytest.approx(300 * 0.5 * n / (2 * cm.omega * cm.modal_mass_kg), rel=1e-3)


def test_the_combined_crowd_hardly_depends_on_gamma_for_the_millennium_modes():
    # the paper's parametric depth is tiny at these crowds: the walkers' damping decides
    for b in read_modes(MODES):
        cm = b.crowd_mode()
        n = [combined_critical_pedestrians(cm, g) for g in (0.1, 1.0)]
        assert np.ptp(n) < 1e-3 * n[0]


def _macdonald_mode():
    """The north span under Macdonald's walkers (the default population)."""
    from analytic.bridge.macdonald import DEFAULT_POPULATION

    b = read_bridge(EXAMPLES / "bridges" / "millennium_north.toml")
    return replace(b, walker_model="macdonald").crowd_mode(), DEFAULT_POPULATION


def test_under_macdonalds_walkers_eq_8_takes_eq_w4s_damping_and_frequency():
    from analytic.bridge.macdonald_crowd import MacdonaldMode

    cm, pop = _macdonald_mode()
    w4 = MacdonaldMode(cm.frequency_hz, cm.damping_ratio, cm.modal_mass_kg, 0.5, pop)
    for n in (0.0, 50.0, 120.0):
        assert cm.eta_eff(n) == pytest.approx(w4.effective_eta(n), rel=1e-12)
        assert cm.omega_eff(n) == pytest.approx(2 * math.pi * w4.effective_frequency_hz(n))
    # with no parametric term the combined crowd is eq. (W4)'s root; with it, no larger
    n_w4 = w4.critical_crowd().critical_pedestrians
    # exact by construction: with b = 0 the combined crowd is the walkers' own root, returned
    assert combined_critical_pedestrians(replace(cm, b_per_walker=0.0), 0.1) == n_w4
    assert combined_critical_pedestrians(cm, 0.1) <= n_w4 * (1 + 1e-9)
    # and not Arup's: the constant k of the same file gives another crowd (a contrary case)
    assert abs(n_w4 - cm.arup_critical_pedestrians) > 20


def test_the_damping_needed_under_macdonalds_walkers_makes_the_crowd_critical():
    cm, _ = _macdonald_mode()
    zeta = required_damping_ratio(cm, 161.0, 0.1)
    # at that damping the crowd of 161 is on the edge: eta_eff ~ 0 and the rate ~ 0
    at = replace(cm, eta=2 * zeta * cm.omega)
    assert abs(at.growth_rate(161.0, 0.1)) < 1e-6
    assert replace(cm, eta=2 * 0.98 * zeta * cm.omega).growth_rate(161.0, 0.1) > 0
