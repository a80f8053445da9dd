"""The synchrony model of Strogatz et al. (2005): its parameters and the closed form."""

import math
from dataclasses import replace
from pathlib import Path

import pytest

import sdesim
from analytic import ParameterError, read_bridge_file
from analytic.bridge.run_inputs import SynchronyLaw
from sdesim.bridge.synchrony import SynchronyModel, critical_pedestrians_theory
from tests.sdesim.bridge.north_span import NORTH


def test_closed_form_of_the_published_parameters():
    m = NORTH
    p = 1 / (0.63 * math.sqrt(2 * math.pi))
    # a dozen correctly rounded scalar operations a side: within ~1e-15 relative (0 seen)
    assert critical_pedestrians_theory(m) == pytest.approx(
        2 * 1.10e4 * math.sqrt(4.73e6 / 1.13e5) / (math.pi * 30 * 16 * p), rel=1e-12
    )
    assert 140 < critical_pedestrians_theory(m) < 160  # near Arup's measured 156-166


def test_the_closed_form_needs_its_assumptions():
    with pytest.raises(ParameterError, match="synchrony.mean_rad_s"):
        critical_pedestrians_theory(replace(NORTH, mean_rad_s=1.5))
    with pytest.raises(ParameterError, match="synchrony.alpha_rad"):
        critical_pedestrians_theory(replace(NORTH, alpha_rad=1.0))
    for name in ("G_n", "C_per_m_s", "modal_mass_kg", "damping_n_s_m", "stiffness_n_m"):
        with pytest.raises(ParameterError, match=f"synchrony.{name}"):
            replace(NORTH, **{name: -1.0})


def test_the_model_of_a_bridge_file_takes_the_modes_mass_frequency_and_damping():
    f = read_bridge_file(Path(sdesim.__file__).parent / "examples" / "strogatz2005.toml")
    b = f.mode(f.synchrony.mode)
    m = SynchronyModel.for_mode(f.synchrony, b)
    # the published M, B, K (the file's frequency and damping ratio are sqrt(K/M), B/2sqrt(KM))
    mode = (m.modal_mass_kg, m.damping_n_s_m, m.stiffness_n_m)
    assert mode == pytest.approx((1.13e5, 1.10e4, 4.73e6), rel=1e-9)
    # the law is the table's, field for field: the model is a SynchronyLaw on the mode
    assert isinstance(m, SynchronyLaw)
    assert m.law_as_dict() == f.synchrony.law_as_dict()
    assert (m.G_n, m.C_per_m_s, m.sigma_rad_s, m.gamma) == (30.0, 16.0, 0.63, 0.0)
