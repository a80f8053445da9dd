"""Observed onsets against each model (analytic.bridge.onsets): the table is the models' own
functions applied to the file, and a bad bracket is refused naming its key."""

import math
from pathlib import Path

import pytest

import sdesim
from analytic import ParameterError
from analytic.bridge import read_bridge
from analytic.bridge.crowd import arup_critical_pedestrians
from analytic.bridge.macdonald_crowd import macdonald_critical_pedestrians, population_from_table
from analytic.bridge.onsets import MODELS, main, observed_onsets, onset_table
from analytic.bridge.reader import read_toml_table

NORTH = Path(sdesim.__file__).parent / "examples" / "bridges" / "millennium_north.toml"


def test_the_table_is_each_models_own_crowd():
    (row,) = onset_table([NORTH]).rows
    b = read_bridge(NORTH, "north span L1")
    assert (row.observed.stable, row.observed.unstable) == (156.0, 166.0)
    arup = 8 * math.pi * 1.03 * b.damping_ratio * b.modal_mass_kg / 300.0  # p = 1/2
    assert row.predicted["arup"] == pytest.approx(arup, rel=1e-12)
    own = arup_critical_pedestrians(1.03, b.damping_ratio, 113000.0)
    assert row.predicted["arup"] == pytest.approx(own, rel=1e-12)
    # the paper's parametric depth is tiny here: the combined crowd is Arup's to 1e-3
    assert row.predicted["combined"] == pytest.approx(arup, rel=1e-3)
    pop = population_from_table(read_toml_table(NORTH, "walkers"))
    direct = macdonald_critical_pedestrians(1.03, b.damping_ratio, 113000.0, 0.5, pop)
    assert row.predicted["macdonald"] == pytest.approx(direct, rel=1e-12)
    assert row.ratio("arup") == pytest.approx(arup / 161.0, rel=1e-12)
    assert set(row.as_dict()["critical_pedestrians_by_model"]) == set(MODELS)
    # the synchrony model's closed form, with Strogatz et al.'s walkers: the published 149 (at
    # 1.03 Hz here, their sqrt(K / M) = 1.0297 Hz giving 149.06)
    assert row.predicted["synchrony"] == pytest.approx(149.06 * 1.03 / 1.0297, rel=1e-3)
    assert "synchrony_damped" in onset_table([NORTH]).format()


def _file(tmp_path, extra):
    text = NORTH.read_text().replace("onset_stable_pedestrians = 156\n", extra)
    p = tmp_path / "bridge.toml"
    p.write_text(text)
    return p


def test_a_half_bracket_or_an_upside_down_one_is_refused(tmp_path):
    with pytest.raises(ParameterError, match=r"modes\[0\]\.onset_stable_pedestrians"):
        observed_onsets(_file(tmp_path, ""))
    with pytest.raises(ParameterError, match="onset_unstable_pedestrians = 166"):
        observed_onsets(_file(tmp_path, "onset_stable_pedestrians = 200\n"))
    assert main([str(_file(tmp_path, ""))]) == 2


def test_a_file_without_observed_onsets_has_no_rows():
    other = NORTH.parent.parent / "millennium.toml"
    assert observed_onsets(other) == {}
    assert onset_table([other]).rows == ()


@pytest.mark.parametrize("value", ["1" * 401, "inf", "nan"])
def test_an_onset_too_large_or_not_finite_is_refused(tmp_path, value):
    f = _file(tmp_path, f"onset_stable_pedestrians = {value}\n")
    with pytest.raises(ParameterError, match=r"modes\[0\]\.onset_stable_pedestrians") as err:
        observed_onsets(f)
    assert "\n" not in str(err.value) and len(str(err.value)) < 300
    assert main([str(f)]) == 2
