"""Transition curves by root-finding, b_min by minimisation, chart shading."""

import numpy as np
import pytest

from analytic import b_min, critical_b, growth_rate, stability_chart


def test_critical_b_is_a_root_of_the_growth_rate():
    w = np.array([0.45, 0.5, 0.55, 1.0])
    c = critical_b(0.005, w, 1.0, 0.5, xtol=1e-8)
    assert c.found.all() and c.confirmed.all()
    for wi, bi in zip(w, c.b_crit, strict=True):
        assert growth_rate(0.005, wi, bi * (1 - 1e-4), 1.0, 0.5).growth_rate < 0
        assert growth_rate(0.005, wi, bi * (1 + 1e-4), 1.0, 0.5).growth_rate > 0


def test_bmin_at_gamma_zero_is_the_tip_of_eq16():
    # exact tip = 4 eta / Omega (1 + O(b)); the O(b) correction is below b_tip relative
    r = b_min(0.005, 1.0, 0.0, omega_range=(0.2, 1.0), n_omega=81)
    assert not r.at_edge
    assert r.b_min == pytest.approx(0.02, rel=0.02)
    assert r.omega_at == pytest.approx(0.5, abs=1e-3)


def test_bmin_is_a_minimum_of_the_curve():
    r = b_min(0.005, 1.0, 0.5)
    assert not r.at_edge and r.converged
    near = critical_b(0.005, r.omega_at + np.array([-0.01, 0.01]), 1.0, 0.5).b_crit
    assert (near >= r.b_min - 1e-7).all()
    assert r.b_min <= np.nanmin(r.curve.b_crit) + 1e-7


def test_bmin_moves_to_the_window_edge_for_large_gamma():
    # docs/hierarchy.md: for large gamma the least b is at omega = 2, not near Omega/2
    r = b_min(0.005, 1.0, 2.0)
    assert r.at_edge and r.omega_at == pytest.approx(2.0)


def test_parity_shading_agrees_with_growth_rate_shading():
    a = stability_chart(0.005, 1.0, 0.5, grid=(25, 13), n_omega=21)
    b = stability_chart(0.005, 1.0, 0.5, grid=(25, 13), n_omega=21, rates=True)
    assert np.mean(a.unstable == b.unstable) > 0.99
    assert b.rates is not None and np.isfinite(b.rates).all()


def test_chart_is_invariant_under_time_rescaling():
    # stability depends on (omega/Omega, b, eta/Omega, gamma^2/Omega) only
    s = 1.2
    w = np.array([0.4, 0.5, 0.7])
    c1 = critical_b(0.005, w, 1.0, 0.5, xtol=1e-9)
    c2 = critical_b(0.005 * s, w * s, s, 0.5 * np.sqrt(s), xtol=1e-9)
    np.testing.assert_allclose(c1.b_crit, c2.b_crit, atol=1e-8)
