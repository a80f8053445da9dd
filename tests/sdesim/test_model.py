"""Eqs. (6)/(8) written once: the vector field, its split, Q, the synchronisation law."""

from __future__ import annotations

import numpy as np
import pytest

from analytic._validate import ParameterError
from sdesim import model
from sdesim.model import Params


def test_acceleration_is_eq6_and_splits_into_oscillator_plus_kick():
    p = Params(0.02, 0.7, 0.4, 1.0, 0.3, 0.05)
    th, v, c = np.array([0.3, -1.2]), np.array([0.5, 0.1]), np.array([0.2, -0.9])
    want = -p.eta * v - p.omega**2 * (1 + p.b * c) * th + p.eps3 * c
    # both sides: ~8 roundings of three terms that cancel at most 1.3-fold here (|want| >=
    # sum |terms| / 1.3), so within ~1.2e-15 relative of exact; rtol = 1e-14 leaves 8x
    np.testing.assert_allclose(model.acceleration(th, v, c, p), want, rtol=1e-14)
    oscillator = -p.eta * v - p.omega**2 * th
    kick = model.parametric_kick(th, c, p.b * p.omega**2, p.eps3)
    np.testing.assert_allclose(oscillator + kick, want, rtol=1e-14)


def test_q_form_is_positive_definite():
    rng = np.random.default_rng(1)
    th, v = rng.normal(size=(2, 1000))
    q = model.q_form(th, v)
    # th^2 + th v + v^2 lies between (th^2 + v^2) / 2 and 3 (th^2 + v^2) / 2; the ends are
    # reached (th = -v, th = v), so the slack is rounding's: a few eps of r2 <= 30 is 1e-14
    r2 = th**2 + v**2
    assert np.all(q >= 0.5 * r2 - 1e-12) and np.all(q <= 1.5 * r2 + 1e-12)


def test_synchronised_gamma_halves_at_the_sync_amplitude():
    omega, a_sync = 2.0, 0.01
    g = model.synchronised_gamma(
        0.8, np.array([0.0, a_sync, 0.0]), np.array([0.0, 0.0, 2 * a_sync]), omega, a_sync
    )
    np.testing.assert_allclose(g, [0.8, 0.4, 0.4])


def test_lateral_displacement_mm():
    np.testing.assert_allclose(model.lateral_displacement_mm([0.001, -0.002], 3.0), [3.0, -6.0])
    with pytest.raises(ParameterError, match="l1_sin_theta0"):
        model.lateral_displacement_mm(0.1, -1.0)
