"""The verdict per mode and for the bridge (analytic.bridge.verdict), on the north span."""

import math
from dataclasses import replace
from pathlib import Path

import pytest

import sdesim
from analytic.bridge import read_bridge_file
from analytic.bridge.comfort import stationary_response
from analytic.bridge.headline import choose_headline
from analytic.bridge.macdonald_crowd import macdonald_critical_pedestrians
from analytic.bridge.models import MODELS, critical_pedestrians_by_model
from analytic.bridge.onsets import onset_rows
from analytic.bridge.verdict import BEYOND, BridgeVerdict, mode_verdict, short_class

NORTH = Path(sdesim.__file__).parent / "examples" / "bridges" / "millennium_north.toml"


@pytest.fixture(scope="module")
def north():
    bf = read_bridge_file(NORTH)
    b = bf.mode(None)
    by = critical_pedestrians_by_model(b, bf.synchrony)
    return bf, b, by, choose_headline(onset_rows(bf, {b.mode: by}), by)


def _force(b):
    m = b.model
    return m.lam * m.alpha * m.m_ps * m.g * b.force_share


def test_the_north_span_is_unstable_under_its_headline_and_hof_readings_disagree(north):
    bf, b, by, h = north
    assert h.model == "macdonald_relative"  # the synchrony models and Arup's k were fitted
    v = mode_verdict(b, h, by, bf.synchrony, _force(b))
    assert v.stable is False and v.comfort == BEYOND
    assert v.critical_pedestrians == by["macdonald_relative"] < b.pedestrians
    assert v.laws_disagree  # 109 < 161 < 248
    assert v.models_range == (min(by.values()), max(by.values()))


def test_a_smaller_crowd_is_stable_with_a_comfort_class_from_the_closed_form(north):
    bf, b, by, h = north
    small = replace(b, model=replace(b.model, N_p=40.0))
    v = mode_verdict(small, choose_headline([], {"arup": by["arup"]}), by, bf.synchrony, _force(b))
    assert v.model == "arup" and v.stable is True and not v.laws_disagree
    # Arup's constant k leaves eta - k p N / M (eq. 1), whatever the package's own functions
    eta = b.model.eta - b.pedestrian_k * b.participation * 40.0 / b.modal_mass_kg
    peak = max(
        stationary_response(
            _force(b) * 40.0, b.modal_mass_kg, b.model.omega, eta, b.Omega, g
        ).peak_acceleration_m_s2
        for g in b.gammas
    )
    assert v.peak_acceleration_m_s2 == pytest.approx(peak, rel=1e-12)
    assert v.comfort == short_class(peak)
    # Arup's formula N* = 2 zeta omega M / (k p) solved for zeta at N = 40
    need = b.pedestrian_k * b.participation * 40.0 / (2.0 * b.model.omega * b.modal_mass_kg)
    assert v.required_damping_ratio == pytest.approx(need, rel=1e-9)


def test_the_damping_needed_under_macdonald_puts_the_crowd_on_its_critical_crowd(north):
    bf, b, by, h = north
    v = mode_verdict(b, h, by, bf.synchrony, _force(b))
    f = b.model.omega / (2.0 * math.pi)
    pop = replace(b.walkers, absolute_share=0.0)
    n = macdonald_critical_pedestrians(
        f, v.required_damping_ratio, b.modal_mass_kg, b.participation, pop
    )
    assert n == pytest.approx(b.pedestrians, rel=1e-6)


def test_a_mode_no_model_applies_to_is_not_judged_and_so_is_the_bridge(north):
    bf, b, by, h = north
    nothing = {m: math.nan for m in MODELS}
    v = mode_verdict(b, h, nothing, bf.synchrony, _force(b))
    assert v.stable is None and v.model == "none" and v.comfort == "not judged"
    ok = mode_verdict(b, h, by, bf.synchrony, _force(b))
    assert BridgeVerdict("x", h, (ok, v)).stable is None
    assert BridgeVerdict("x", h, ()).stable is None
    assert "not judged" in BridgeVerdict("x", h, (v,)).first_line()


def test_the_bridge_is_stable_only_when_every_mode_is(north):
    bf, b, by, h = north
    unstable = mode_verdict(b, h, by, bf.synchrony, _force(b))
    small = replace(b, model=replace(b.model, N_p=40.0))
    stable = mode_verdict(small, h, by, bf.synchrony, _force(b))
    assert stable.stable is True
    assert BridgeVerdict("x", h, (stable,)).stable is True
    both = BridgeVerdict("x", h, (stable, unstable))
    assert both.stable is False and both.governing is unstable
    assert both.first_line().startswith("VERDICT x: UNSTABLE")
    assert both.as_dict()["comfort_class"] == BEYOND


def test_short_classes():
    assert [short_class(a) for a in (0.05, 0.2, 0.5, 1.0, math.inf)] == [
        "CL1",
        "CL2",
        "CL3",
        "CL4",
        BEYOND,
    ]
