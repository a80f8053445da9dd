"""The headline model's rule: evidence, score, choice, calibration (analytic.bridge.headline)."""

import math

import pytest

from analytic.bridge.headline import CANDIDATES, RULE, choose_headline, miss
from analytic.bridge.models import MODELS
from analytic.bridge.onsets import ObservedOnset, OnsetRow

SOURCED = ("a crowd test, page read", "the same page")


def _row(predicted, stable=150.0, unstable=170.0, fitted=(), sources=SOURCED, name="span"):
    onset = ObservedOnset(stable, unstable, sources, tuple(fitted))
    full = {m: predicted.get(m, math.nan) for m in MODELS}
    return OnsetRow("bridge", name, 1.0, onset, full)


def test_the_miss_is_the_log_distance_to_the_bracket():
    assert miss(160.0, 150.0, 170.0) == 0.0
    assert miss(75.0, 150.0, 170.0) == pytest.approx(math.log(2.0))
    assert miss(340.0, 150.0, 170.0) == pytest.approx(math.log(2.0))
    assert miss(math.inf, 150.0, 170.0) == math.inf
    assert math.isnan(miss(math.nan, 150.0, 170.0))


def test_the_closest_model_is_the_headline_and_a_contrary_onset_turns_it():
    pred = {"arup": 80.0, "synchrony": 200.0, "macdonald_relative": 120.0}
    h = choose_headline([_row(pred)], pred)
    assert h.model == "synchrony"  # ln(200/170) = 0.16 < ln(150/120) = 0.22 < ln(150/80)
    assert h.ranking[:3] == ("synchrony", "macdonald_relative", "arup")
    moved = choose_headline([_row(pred, stable=100.0, unstable=125.0)], pred)
    assert moved.model == "macdonald_relative" and moved.scores["macdonald_relative"] == 0.0


def test_an_onset_a_model_was_fitted_to_is_no_evidence_for_it():
    pred = {"arup": 80.0, "synchrony": 160.0, "macdonald_relative": 120.0}
    h = choose_headline([_row(pred, fitted=["synchrony"])], pred)
    assert h.model == "macdonald_relative"
    assert math.isnan(h.scores["synchrony"]) and h.excluded["synchrony"] == ("bridge, span",)
    # the calibration still reads the fitted onset, and says so
    assert h.calibration["synchrony"].fitted == 1
    assert h.calibration["synchrony"].factor == pytest.approx(1.0)


def test_with_no_evidence_the_most_conservative_model_heads_and_says_why():
    pred = {"arup": 80.0, "synchrony": 160.0, "macdonald_relative": 120.0}
    unsourced = ("UNSOURCED: as quoted", "UNSOURCED: as quoted")
    h = choose_headline([_row(pred, sources=unsourced)], pred)
    assert h.model == "arup" and "most conservative" in h.reason
    assert all(math.isnan(h.scores[m]) for m in CANDIDATES)
    assert h.calibration["arup"] is None


def test_the_score_is_a_root_mean_square_over_every_onset():
    a = _row({"arup": 75.0, "synchrony": 160.0}, name="one")  # arup ln 2 off, synchrony inside
    b = _row({"arup": 160.0, "synchrony": 600.0}, name="two")  # synchrony ln(600/170) off
    h = choose_headline([a, b], {"arup": 75.0, "synchrony": 160.0})
    assert h.scores["arup"] == pytest.approx(math.log(2.0) / math.sqrt(2.0))
    assert h.scores["synchrony"] == pytest.approx(math.log(600.0 / 170.0) / math.sqrt(2.0))
    assert h.model == "arup"
    # two onsets: the calibration's range holds the t-interval on the mean log ratio
    c = h.calibration["arup"]
    assert c.onsets == 2 and c.low < c.factor < c.high
    assert c.factor == pytest.approx(math.sqrt(160.0 / 75.0 * 160.0 / 160.0))


def test_the_json_states_the_rule():
    pred = {"arup": 80.0}
    d = choose_headline([_row(pred)], pred).as_dict()
    assert d["rule"] == list(RULE) and d["model"] == "arup"
    assert set(d["scores"]) == set(CANDIDATES) and "macdonald" not in d["scores"]


def test_no_model_that_applies_is_refused():
    with pytest.raises(ValueError, match="no model applies"):
        choose_headline([], {})
