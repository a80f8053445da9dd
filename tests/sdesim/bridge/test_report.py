"""The bridge assessment as one report: what its JSON holds, mode by mode."""

import json

import pytest

from analytic import ParameterError, read_bridge_file
from sdesim._io import to_json
from sdesim.bridge.report import assess_bridge


def test_the_json_holds_every_piece_under_its_mode(short_report, short_strogatz):
    d = json.loads(to_json(short_report.as_dict()))
    assert d["mode"] == "north span L1" and d["name"].startswith("Millennium Bridge north span")
    assert d["unsourced"] == list(read_bridge_file(short_strogatz).unsourced)
    assert set(d["danger_map"]) == {
        "gamma",
        "f_lat_hz",
        "critical_pedestrians",
        "most_dangerous_hz",
        "least_critical_pedestrians",
        "unstable_band_at_crowd_hz",
    }
    (mode,) = d["modes"]
    assert mode["arup_critical_pedestrians"] == pytest.approx(73.3, abs=0.1)
    mc = mode["critical_pedestrians_mc"]
    assert mc["gamma"] == 0.1 and mc["paths"] == 64 and len(mc["ci95"]) == 2
    w = mode["critical_pedestrians_walkers"]
    assert w["crowds"] == 4 and w["shape"] == "sine" and w["analytic"] == mc["analytic"]
    s = mode["synchrony"]
    assert s["pedestrians"] == [100, 200] and s["paths"] == 4 and s["t_end_s"] == 20.0
    assert s["critical_pedestrians_theory"] == pytest.approx(149.1, abs=0.1)
    assert d["response"]["pedestrians"] == 161 and d["response"]["t_end_s"] <= 20.0


def test_the_text_says_what_the_json_holds(short_report):
    text = short_report.format()
    for part in (
        "mode 'north span L1'",
        "Arup (8 pi f zeta M / k, p = 0.5): 73.3",
        "this model with the walkers' damping",
        "Monte Carlo at gamma = 0.1",
        "walker by walker (4 random crowds a size",
        "synchrony (Strogatz et al. 2005): closed form 149.1",
        "UNSOURCED inputs:",
        "synchrony.G_n",
        "forced response, eq. (6)",
    ):
        assert part in text, part
    assert short_report.selected.bridge is short_report.bridge


def test_the_pieces_can_be_left_out(short_strogatz, cheap_grids):
    r = assess_bridge(short_strogatz, check=False, synchrony=False, response=False)
    assert r.checks == (None,) and r.walkers == (None,)
    assert r.sweep is None and r.response is None
    d = r.as_dict()
    assert "response" not in d and "synchrony" not in d["modes"][0]
    assert "critical_pedestrians_mc" not in d["modes"][0]
    with pytest.raises(ParameterError, match="mode = 'west span' is not in"):
        assess_bridge(short_strogatz, mode="west span")


def test_the_verdict_comes_first_and_the_top_level_stable_is_the_bridges(short_report):
    text = short_report.format()
    assert text.splitlines()[0].startswith(f"VERDICT {short_report.file.name}: ")
    d = json.loads(to_json(short_report.as_dict()))
    v = d["verdict"]
    assert d["stable"] is v["stable"] and v["verdict"] in text.splitlines()[0]
    # the paper's model alone keeps its answer under its own key
    assert d["parametric_model_stable"] is all(x["stable"] for x in d["verdicts"])
    (mode,) = v["modes"]
    assert mode["model"] == v["headline"]["model"] == v["headline"]["ranking"][0]
    crowd = mode["critical_pedestrians"]
    assert mode["stable"] is (crowd is None or mode["pedestrians"] < crowd)
    assert v["headline"]["rule"] and v["headline"]["evidence"]


def test_the_sensitivity_covers_every_modes_inputs_for_its_verdict(
    cheap_grids, monkeypatch, tmp_path
):
    import re

    import sdesim.bridge.report as report
    from tests.sdesim.bridge.conftest import EXAMPLES

    # the four-mode file at one gamma (the assessment per gamma is not what is tested)
    text = (EXAMPLES / "millennium.toml").read_text()
    path = tmp_path / "millennium.toml"
    path.write_text(re.sub(r"(?m)^gammas = .*$", "gammas = [0.1]", text))

    from analytic.bridge.sensitivity import Sensitivity, SensitivityRow, input_ranges

    calls = []

    def recorded(f, mode, **kw):  # the study's wiring, not its numbers (test_sensitivity.py)
        calls.append((mode, kw.get("models")))
        rows = tuple(SensitivityRow(x) for x in input_ranges(f, mode))
        return Sensitivity(f.mode(mode).mode, {"macdonald_relative": 100.0}, rows)

    monkeypatch.setattr(report, "one_at_a_time", recorded)
    monkeypatch.setattr(report, "sobol_study", lambda *a, **k: ())
    r = assess_bridge(
        path,
        check=False,
        synchrony=False,
        response=False,
        studies=report.Studies(sensitivity=True),
    )
    modes = r.file.mode_names
    assert [c[0] for c in calls] == [modes[0], *modes[1:]]
    head = r.verdict.headline.model
    assert all(c[1] == (head,) for c in calls[1:])
    # each mode's verdict reads its own inputs: modes[1]'s damping ratio moves modes[1] only
    keys = {o.mode: {row.range.key for row in o.rows} for o in r.other_sensitivity}
    assert (
        "modes[1].damping_ratio" in keys[modes[1]]
        and "modes[1].damping_ratio" not in keys[modes[2]]
    )
    assert set(json.loads(to_json(r.as_dict()))["sensitivity_other_modes"]) == set(modes[1:])
