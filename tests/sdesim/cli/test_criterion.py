"""chart / bmin --criterion: the almost-sure boundary beside the mean-square one, every
mean-square key kept; n > 2 refused in one line, exit 2."""

from pathlib import Path

import sdesim
from sdesim.cli import main

SYSTEMS = Path(sdesim.__file__).parent / "examples" / "systems"
WINDOW = ("--eta", "0.005", "--Omega", "1.0", "--gamma", "0.5")


def test_chart_both_keeps_the_mean_square_keys(run_json, tmp_path):
    png = tmp_path / "c.png"
    plain = run_json("chart", *WINDOW, "--omega-range", "0.4", "0.6", "--out", str(png), "--json")
    both = run_json(
        "chart", *WINDOW, "--omega-range", "0.4", "0.6", "--criterion", "both",
        "--out", str(png), "--json",
    )  # fmt: skip
    assert set(plain) - {"created"} <= set(both) and both["criterion"] == "both"
    assert plain["criterion"] == "mean-square" and "almost_sure" not in plain
    a = both["almost_sure"]
    assert a["b_min"] >= both["b_min"]  # lambda <= Lambda(2) / 2
    ys = [y for y in a["curve"]["y_crit"] if y is not None]
    assert ys and all(a["curve"]["confirmed"]) and png.stat().st_size > 1000


def test_bmin_almost_sure(run_json):
    d = run_json(
        "bmin", *WINDOW, "--omega-min", "0.4", "--omega-max", "0.6",
        "--criterion", "almost-sure", "--json",
    )  # fmt: skip
    assert d["criterion"] == "almost-sure" and 0.09 < d["b_min"] < 0.11
    assert d["almost_sure"]["b_min"] > d["b_min"]


def test_general_two_by_two_system(run_json, tmp_path):
    plane = ("--x", "w", "--y", "b2", "--x-range", "0.9", "1.1", "--y-range", "0", "0.5")
    d = run_json(
        "chart", "--system", str(SYSTEMS / "mathieu_hill.toml"), *plane, "--criterion",
        "almost-sure", "--out", str(tmp_path / "h.png"), "--json",
    )  # fmt: skip
    ms = [y for y in d["curve"]["y_crit"] if y is not None] if "curve" in d else None
    a = d["almost_sure"]["curve"]
    assert a["method"] == "angular" and a["curve_points"] > 0, (ms, a)


def test_n_above_2_refused_in_one_line(capsys, tmp_path):
    plane = ("--x", "w1", "--y", "b", "--x-range", "0.5", "0.7", "--y-range", "0", "0.5")
    argv = ["bmin", "--system", str(SYSTEMS / "coupled_oscillators.toml"), *plane]
    assert main([*argv, "--criterion", "almost-sure"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--criterion almost-sure" in err and "n = 4" in err
