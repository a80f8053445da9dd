"""Each model's critical crowd side by side (analytic.bridge.models): the synchrony closed forms
against the Monte Carlo half's own, their limits, and the table of models a mode carries."""

import math
from dataclasses import replace
from pathlib import Path

import pytest

import sdesim
from analytic.bridge import read_bridge_file
from analytic.bridge.crowd import CrowdMode
from analytic.bridge.macdonald import DEFAULT_POPULATION
from analytic.bridge.macdonald_crowd import MacdonaldMode
from analytic.bridge.models import (
    MODELS,
    critical_pedestrians_by_model,
    synchrony_critical_pedestrians,
    synchrony_damped_critical_pedestrians,
    synchrony_gain,
)
from sdesim.bridge.synchrony import SynchronyModel, critical_pedestrians_theory

EXAMPLES = Path(sdesim.__file__).parent / "examples"
NORTH = EXAMPLES / "bridges" / "millennium_north.toml"


def _north():
    bf = read_bridge_file(NORTH)
    return bf, bf.modes[0], bf.synchrony


def test_eq_s1_is_the_synchrony_models_own_closed_form():
    bf, b, s = _north()
    model = SynchronyModel.for_mode(s, b)  # the table's SynchronyLaw on the mode
    theirs = critical_pedestrians_theory(model)  # sdesim's eq. (2)
    assert synchrony_critical_pedestrians(b.crowd_mode(), s) == pytest.approx(theirs, rel=1e-12)
    # the model is the law itself: eq. (S1) takes it as it takes the table
    assert synchrony_critical_pedestrians(b.crowd_mode(), model) == (
        synchrony_critical_pedestrians(b.crowd_mode(), s)
    )
    # a lag with sin(alpha) <= 0 pulls the walkers out of phase: no critical crowd
    assert synchrony_critical_pedestrians(b.crowd_mode(), replace(s, alpha_rad=-0.5)) == math.inf


def test_eq_s2_joins_the_two_mechanisms_and_reduces_to_each():
    bf, b, s = _north()
    cm = b.crowd_mode()
    sync, arup = synchrony_critical_pedestrians(cm, s), cm.arup_critical_pedestrians
    both = synchrony_damped_critical_pedestrians(cm, s)
    # the two per-walker rates add: 1/N = 1/N_sync + 1/N_arup
    assert 1 / both == pytest.approx(1 / sync + 1 / arup, rel=1e-12)
    assert synchrony_damped_critical_pedestrians(replace(cm, k=0.0), s) == pytest.approx(sync)
    far = replace(s, mean_rad_s=cm.omega + 20 * s.sigma_rad_s)  # walkers far off the mode
    assert synchrony_damped_critical_pedestrians(cm, far) == pytest.approx(arup, rel=1e-9)


def test_eq_s2_under_macdonalds_walkers_is_a_root_of_the_balance():
    bf, b, s = _north()
    cm = replace(b, walker_model="macdonald").crowd_mode()
    n = synchrony_damped_critical_pedestrians(cm, s)
    w4 = MacdonaldMode(cm.frequency_hz, cm.damping_ratio, cm.modal_mass_kg, 0.5, DEFAULT_POPULATION)

    def margin(k):
        w = 2 * math.pi * w4.effective_frequency_hz(k)
        return w4.damping_n_s_m(k) - synchrony_gain(s, w, cm.omega) * k

    assert abs(margin(n)) < 1e-6 * w4.damping_n_s_m(0.0)
    assert margin(0.9 * n) > 0 > margin(1.1 * n)
    # below both the synchrony crowd and Macdonald's own
    assert n < min(synchrony_critical_pedestrians(cm, s), w4.critical_crowd().critical_pedestrians)


def test_a_mode_carries_every_model_and_the_file_picks_kappa():
    bf, b, s = _north()
    by = critical_pedestrians_by_model(b, s)
    assert tuple(by) == MODELS
    assert by["macdonald"] == by["macdonald_relative"] != by["macdonald_absolute"]
    kappa1 = critical_pedestrians_by_model(
        replace(b, walkers=replace(b.walkers, absolute_share=1.0)), s
    )
    assert kappa1["macdonald"] == pytest.approx(by["macdonald_absolute"], rel=1e-12)
    # no [synchrony] table: the synchrony models do not apply (nan, null in the JSON)
    none = critical_pedestrians_by_model(b, None, models=("arup", "synchrony"))
    assert tuple(none) == ("arup", "synchrony") and math.isnan(none["synchrony"])


def test_a_crowd_mode_built_by_hand_gives_the_published_149():
    m = CrowdMode(6.4698, 1.10e4 / 1.13e5, 1.13e5, 0.5, 0.0, 6.4698)
    _, _, s = _north()
    assert synchrony_critical_pedestrians(m, s) == pytest.approx(149, abs=0.5)
