"""The synchrony model of Strogatz et al. (2005): its parameters and the closed form."""

import math
from pathlib import Path

import pytest

import sdesim
from analytic import ParameterError, read_bridge_file
from sdesim.bridge.synchrony import SynchronyModel, critical_pedestrians_theory


def test_closed_form_of_the_published_parameters():
    m = SynchronyModel(M=1.13e5, B=1.10e4, K=4.73e6, G=30.0, C=16.0, sigma=0.63)
    p = 1 / (0.63 * math.sqrt(2 * math.pi))
    # a dozen correctly rounded scalar operations a side: within ~1e-15 relative (0 seen)
    assert critical_pedestrians_theory(m) == pytest.approx(
        2 * 1.10e4 * math.sqrt(4.73e6 / 1.13e5) / (math.pi * 30 * 16 * p), rel=1e-12
    )
    assert 140 < critical_pedestrians_theory(m) < 160  # near Arup's measured 156-166


def test_the_closed_form_needs_its_assumptions():
    base = dict(M=1.0, B=1.0, K=1.0, G=1.0, C=1.0)
    with pytest.raises(ParameterError, match="synchrony.mean"):
        critical_pedestrians_theory(SynchronyModel(**base, mean=1.5))
    with pytest.raises(ParameterError, match="synchrony.alpha"):
        critical_pedestrians_theory(SynchronyModel(**base, alpha=1.0))
    with pytest.raises(ParameterError, match="synchrony.G"):
        SynchronyModel(**{**base, "G": -1.0})


def test_the_model_of_a_bridge_file_takes_the_modes_mass_frequency_and_damping():
    f = read_bridge_file(Path(sdesim.__file__).parent / "examples" / "strogatz2005.toml")
    b = f.mode(f.synchrony.mode)
    m = SynchronyModel.for_mode(f.synchrony, b)
    # the published M, B, K (the file's frequency and damping ratio are sqrt(K/M), B/2sqrt(KM))
    assert (m.M, m.B, m.K) == pytest.approx((1.13e5, 1.10e4, 4.73e6), rel=1e-9)
    assert (m.G, m.C, m.sigma, m.gamma) == (30.0, 16.0, 0.63, 0.0)
