"""One estimated input at a time (analytic.bridge.sensitivity): the ranges and where they come
from, the models at either end against their closed forms, and the inputs that move nothing."""

import math
from pathlib import Path

import pytest

import sdesim
from analytic import ParameterError
from analytic.bridge import read_bridge_file
from analytic.bridge.reader import bridge_file_from_dict
from analytic.bridge.sensitivity import input_ranges, one_at_a_time, with_value

NORTH = Path(sdesim.__file__).parent / "examples" / "bridges" / "millennium_north.toml"
FAST = ("arup", "synchrony", "synchrony_damped")  # closed forms: milliseconds


def _ranges(bf):
    return {r.key: r for r in input_ranges(bf)}


def test_every_estimate_has_a_range_or_a_reason():
    bf = read_bridge_file(NORTH)
    r = _ranges(bf)
    assert set(r) == set(bf.unsourced)
    zeta = r["modes[0].damping_ratio"]
    assert (zeta.low, zeta.high) == pytest.approx((0.7 * zeta.value, 1.3 * zeta.value))
    assert (r["walkers.absolute_share"].low, r["walkers.absolute_share"].high) == (0.0, 1.0)
    assert r["g_m_per_s2"].high == pytest.approx(9.80665 * 1.005)  # a documented default
    assert (r["crowd.walker_model"].low, r["crowd.walker_model"].high) == (
        "constant-k",
        "macdonald",
    )
    assert "not a number" in r["modes[0].shape"].reason
    assert "observation" in r["modes[0].onset_fitted_models"].reason
    assert "zero" in r["synchrony.gamma"].reason
    # the file's own range wins
    own = bridge_file_from_dict(
        {**bf.data, "sensitivity": {"modes[0].damping_ratio": [0.005, 0.01]}}
    )
    assert (
        _ranges(own)["modes[0].damping_ratio"].low,
        _ranges(own)["modes[0].damping_ratio"].high,
    ) == (0.005, 0.01)
    with pytest.raises(ParameterError, match="sensitivity"):
        input_ranges(bridge_file_from_dict({**bf.data, "sensitivity": {"crowd.alpha": [2.0, 1.0]}}))


def test_the_ends_are_the_closed_forms_and_idle_inputs_move_nothing():
    bf = read_bridge_file(NORTH)
    s = one_at_a_time(bf, models=FAST)
    rows = {r.range.key: r for r in s.rows}
    lo, hi = rows["modes[0].damping_ratio"].critical_pedestrians["arup"]
    base = s.base["arup"]
    assert (lo / base, hi / base) == pytest.approx((0.7, 1.3), rel=1e-9)  # N_Arup is linear in zeta
    lo, hi = rows["crowd.pedestrian_k_n_s_m"].critical_pedestrians["arup"]
    assert (lo / base, hi / base) == pytest.approx((1 / 0.7, 1 / 1.3), rel=1e-9)
    # the crowd on the span and the response's scale enter no critical crowd: no swing
    assert rows["crowd.pedestrians"].swing("arup") < 1e-9
    assert rows["response.sync_amplitude_mm"].swing("synchrony") < 1e-9
    assert "crowd.pedestrians" not in dict(s.ranking("arup"))
    # G and C enter the synchrony model as a product: the same swing
    assert rows["synchrony.G_n"].swing("synchrony") == pytest.approx(
        rows["synchrony.C_per_m_s"].swing("synchrony")
    )
    assert s.most_influential("synchrony_damped") == "modes[0].damping_ratio"
    out = s.as_dict()
    assert {"input", "low", "high", "critical_pedestrians"} <= set(out[0])
    assert len(out) == len(bf.unsourced)


def test_with_value_changes_one_key_and_copies():
    bf = read_bridge_file(NORTH)
    data = with_value(bf.data, "modes[0].damping_ratio", 0.01)
    assert (
        data["modes"][0]["damping_ratio"] == 0.01 and bf.data["modes"][0]["damping_ratio"] != 0.01
    )
    assert with_value(bf.data, "g_m_per_s2", 9.8)["g_m_per_s2"] == 9.8
    assert math.isfinite(with_value(bf.data, "fragility.seed", 3)["fragility"]["seed"])


@pytest.mark.parametrize("pair", [[0.005, 10**400], [-(10**400), 0.01], [0.005, math.inf]])
def test_a_range_end_too_large_for_a_float_is_refused(pair):
    bf = read_bridge_file(NORTH)
    bad = bridge_file_from_dict({**bf.data, "sensitivity": {"modes[0].damping_ratio": pair}})
    with pytest.raises(ParameterError, match=r"sensitivity\.modes\[0\]\.damping_ratio") as err:
        input_ranges(bad)
    assert "\n" not in str(err.value) and len(str(err.value)) < 300
