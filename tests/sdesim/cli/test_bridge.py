"""sdesim bridge: the JSON contract (the report's own as_dict), the text, the mode picked."""

import json
import re
from pathlib import Path

import pytest

import sdesim
from sdesim._io import to_json
from sdesim.cli import main

EXAMPLES = Path(sdesim.__file__).parent / "examples"
EXAMPLE = EXAMPLES / "millennium_central.toml"

MODE_KEYS = {
    "name",
    "frequency_hz",
    "modal_mass_kg",
    "damping_ratio",
    "pedestrian_k_n_s_m",
    "arup_critical_pedestrians",
    "critical_pedestrians",
    "required_damping_ratio",
    "peak_acceleration_m_s2",
    "comfort_class",
    "unsourced",
}
TOP_KEYS = (
    "coefficients",
    "verdicts",
    "critical_pedestrians",
    "dangerous_band_hz",
    "danger_map",
    "arup_critical_pedestrians",
    "unsourced",
    "stale_sources",
    "mode",
    "modes",
)


@pytest.fixture
def short_strogatz(tmp_path):
    """The Strogatz example with a two-crowd sweep of 4 paths over 20 s (its own: minutes)."""
    text = (EXAMPLES / "strogatz2005.toml").read_text()
    text = text.replace("paths = 32", "paths = 4\npedestrians = [100, 200]")
    f = tmp_path / "s.toml"
    f.write_text(text.replace("t_end_s = 600.0", "t_end_s = 20.0"))
    return f


def test_bridge_json_is_the_reports_own(run_json, cheap_bridge, capsys, monkeypatch, tmp_path):
    import sdesim.bridge

    made = []

    def recording(*args, **kw):
        made.append(real(*args, **kw))
        return made[-1]

    real = sdesim.bridge.assess_bridge
    monkeypatch.setattr(sdesim.bridge, "assess_bridge", recording)
    f = tmp_path / "c.toml"  # the central span with a short forced response
    f.write_text(
        EXAMPLE.read_text().replace("t_end_s = 900.0\npaths = 1024", "t_end_s = 100.0\npaths = 64")
    )
    d = run_json("bridge", str(f), "--json")
    assert all(k in d for k in TOP_KEYS)
    assert {"eta", "omega", "b", "eps3"} <= set(d["coefficients"])
    (mode,) = d["modes"]
    assert mode["name"] == "lateral mode" and MODE_KEYS <= set(mode)  # a one-mode file: its deck
    assert {"estimate", "ci95", "holds"} <= set(mode["critical_pedestrians_mc"])
    assert d["response"]["linear_criterion"] and "crowd.pedestrian_k_n_s_m" in d["unsourced"]
    assert d["stale_sources"] == []  # the example's entries are all for keys it gives
    # what the handler prints is the report's own as_dict (and the version and time of run)
    (report,) = made
    assert {k: v for k, v in d.items() if k not in ("version", "created")} == json.loads(
        to_json(report.as_dict())
    )
    # and without --json, its format(): the same numbers in words
    monkeypatch.setattr(sdesim.bridge, "assess_bridge", lambda *a, **k: report)
    assert main(["bridge", str(f)]) == 0
    text = capsys.readouterr().out
    assert text == report.format() + "\n"
    assert f"Arup (8 pi f zeta M / k, p = 0.5): {mode['arup_critical_pedestrians']:.1f}" in text
    assert "UNSOURCED inputs: " in text and "crowd.pedestrian_k_n_s_m" in text


def test_bridge_modes_and_synchrony_json(run_json, cheap_bridge, short_strogatz, tmp_path):
    pdf = tmp_path / "report.pdf"
    argv = ("bridge", str(short_strogatz), "--json", "--no-response", "--no-check")
    d = run_json(*argv, "--plot", str(pdf))
    assert pdf.stat().st_size > 10_000 and d["plot"] == str(pdf)
    (mode,) = d["modes"]
    assert MODE_KEYS <= set(mode) and "critical_pedestrians_mc" not in mode
    assert mode["arup_critical_pedestrians"] == pytest.approx(73.3, abs=0.1)
    assert set(mode["critical_pedestrians"]) == {"0.1", "0.5", "1"}
    s = mode["synchrony"]
    assert {"critical_pedestrians_theory", "critical_pedestrians_simulated", "ci95"} <= set(s)
    assert s["critical_pedestrians_theory"] == pytest.approx(149.1, abs=0.1)
    assert "response" not in d and "synchrony.G_n" in d["unsourced"]


def test_bridge_picks_a_mode_by_name(run_json, cheap_bridge, capsys, tmp_path):
    f = tmp_path / "m.toml"  # one gamma: the modes' assessment in a second
    f.write_text(
        (EXAMPLES / "millennium.toml")
        .read_text()
        .replace("gammas = [0.1, 0.2, 0.5, 1.0, 1.5, 2.0]", "gammas = [0.1]")
    )
    argv = ["bridge", str(f), "--json", "--no-response", "--no-check", "--no-synchrony"]
    d = run_json(*argv, "--mode", "centre span L1")
    assert d["mode"] == "centre span L1"
    assert d["lateral_frequency_hz"] == pytest.approx(0.48)
    assert len(d["modes"]) == 4 and all(MODE_KEYS <= set(m) for m in d["modes"])
    assert "modes[1].damping_ratio" in d["unsourced"]
    assert "modes[1].damping_ratio" in d["modes"][1]["unsourced"]
    assert "modes[1].damping_ratio" not in d["modes"][0]["unsourced"]
    assert main([*argv[:2], "--mode", "west span"]) == 2
    assert "--mode = 'west span' is not in" in capsys.readouterr().err


@pytest.fixture
def short_north(tmp_path):
    """The north span's file with a two-size fragility grid of 8 crowds over 60 s."""
    text = (EXAMPLES / "bridges" / "millennium_north.toml").read_text()
    text = text.replace("crowds = 256\nt_end_s = 300.0", "crowds = 8\nt_end_s = 60.0")
    f = tmp_path / "north.toml"
    f.write_text(text + "pedestrians = [20, 120]\n")
    return f


def test_bridge_fragility_sensitivity_and_design_chart(run_json, cheap_bridge, short_north):
    """The issue's contract: walker_model and critical_pedestrians_by_model per mode, the
    fragility, sensitivity and design chart keys (their numbers: tests/analytic/bridge,
    tests/sdesim/bridge)."""
    chart, pdf = short_north.with_name("design.png"), short_north.with_name("report.pdf")
    argv = ("bridge", str(short_north), "--json", "--no-response", "--no-check", "--no-synchrony")
    d = run_json(
        *argv, "--fragility", "--sensitivity", "--sobol-samples", "8",
        "--design-chart", str(chart), "--plot", str(pdf),
    )  # fmt: skip
    (mode,) = d["modes"]
    assert mode["walker_model"] == "constant-k"
    assert {"arup", "combined", "synchrony", "macdonald"} <= set(
        mode["critical_pedestrians_by_model"]
    )
    f = d["fragility"]
    assert f["mode"] == "north span L1" and f["pedestrians"] == [20, 120] and f["runtime_s"] > 0
    assert [c["limit_m_s2"] for c in f["classes"]] == [0.1, 0.3, 0.8]
    for c in f["classes"]:
        assert {"name", "probability", "ci95"} <= set(c) and len(c["probability"]) == 2
        assert all(lo <= p <= hi for p, (lo, hi) in zip(c["probability"], c["ci95"], strict=True))
    assert {"mass_kg", "gait_frequency_hz", "damping"} <= set(f["walkers"])
    rows = {r["input"]: r for r in d["sensitivity"]}
    assert set(rows) >= {"modes[0].damping_ratio", "crowd.pedestrian_k_n_s_m"}
    for r in rows.values():
        assert {"low", "high", "critical_pedestrians"} <= set(r)
        assert all(len(v) == 2 for v in r["critical_pedestrians"].values())
    # a lower damping ratio, a smaller critical crowd under Arup's formula (N ~ zeta)
    lo, hi = rows["modes[0].damping_ratio"]["critical_pedestrians"]["arup"]
    assert lo < mode["critical_pedestrians_by_model"]["arup"] < hi
    assert chart.stat().st_size > 10_000 and d["design_chart"] == str(chart)
    # the PDF's pages: the report, the fragility curves, the tornado and Sobol chart, the
    # design chart
    assert len(re.findall(rb"/Type /Page\b(?!s)", pdf.read_bytes())) == 4


@pytest.mark.parametrize(
    "flags, says",
    [
        (["--sobol-samples", "100"], "--sobol-samples = 100"),
        (["--design-chart", "chart.txt"], "--design-chart"),
    ],
)
def test_bridge_study_flags_refuse_bad_values(flags, says, short_north, capsys):
    assert main(["bridge", str(short_north), "--no-check", *flags]) == 2
    err = capsys.readouterr().err
    assert says in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_bridge_lists_stale_and_placeholder_sources(run_json, cheap_bridge, capsys, tmp_path):
    f = tmp_path / "c.toml"  # one gamma, no Monte Carlo: the file's reading in a second
    text = EXAMPLE.read_text().replace("gammas = [0.1, 0.2, 0.5, 1.0, 1.5, 2.0]", "gammas = [0.1]")
    old = '"crowd.alpha" = '
    assert old in text
    text = text.replace(old, '"crowd.alpah" = "Chao et al."\n"crowd.alpha" = "-"\n"old" = ', 1)
    f.write_text(text)
    argv = ["bridge", str(f), "--no-response", "--no-check", "--no-synchrony"]
    d = run_json(*argv, "--json")
    assert d["stale_sources"] == ["crowd.alpah", "old"]
    assert "crowd.alpha" in d["unsourced"] and "crowd.alpha" in d["modes"][0]["unsourced"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "STALE source entries (for keys the file does not give): crowd.alpah, old" in out
    big = tmp_path / "big.toml"
    big.write_text(text.replace("width_m = 4.0", "width_m = " + "1" * 401, 1))
    assert main(["bridge", str(big)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "deck.width_m = 111111111111" in err and "too large" in err
