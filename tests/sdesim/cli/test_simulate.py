"""simulate and show: the JSON contract, saved runs read back."""

from pathlib import Path

import sdesim
from sdesim.cli import main

EXAMPLES = Path(sdesim.__file__).parent / "examples"
EXAMPLE = EXAMPLES / "millennium_central.toml"


def test_simulate_json_and_saved_run_reads_back(run_json, capsys, tmp_path):
    from sdesim.saved import load_run, plot_run

    npz, png = tmp_path / "run.npz", tmp_path / "run.png"
    d = run_json(
        "simulate",
        "--eta",
        "0.005",
        "--omega",
        "0.5",
        "--b",
        "0.1",
        "--Omega",
        "1.0",
        "--gamma",
        "0.5",
        "--paths",
        "256",
        "--t-end",
        "100",
        "--out",
        str(npz),
        "--plot",
        str(png),
        "--json",
    )
    for k in (
        "growth_rate",
        "ci95",
        "paths",
        "t_end",
        "dt",
        "scheme",
        "estimator",
        "seed",
        "stable",
        "scheme_variant",
        "noise",
        "runtime_s",
        "compile_s",
        "path_steps_per_s",
    ):
        assert k in d
    assert len(d["ci95"]) == 2 and d["paths"] == 256 and d["stable"] in (True, False, None)
    assert (d["scheme"], d["scheme_variant"], d["noise"]) == (
        "default",
        "strang-3pt",
        "three-point",
    )
    assert d["path_steps_per_s"] > 0 and d["runtime_s"] >= d["compile_s"] >= 0
    run = load_run(npz)
    assert run["meta"]["parameters"]["gamma"] == 0.5 and run["meta"]["version"]
    assert run["meta"]["result"]["growth_rate"] == d["growth_rate"]
    assert plot_run(tmp_path / "again.png", run).stat().st_size > 1000
    assert not list(tmp_path.glob(".*"))  # no temporary files left behind


def test_simulate_to_a_precision_and_to_a_verdict_json(run_json, capsys):
    base = ["simulate", "--omega", "0.5", "--b", "0.1", "--gamma", "0.1", "--paths", "256"]
    d = run_json(*base, "--t-end", "500", "--target-halfwidth", "1e-4", "--json")
    assert d["stopped_because"] == "target_halfwidth" and d["half_width"] <= 1e-4
    assert d["paths"] > 256 and d["looks"] > 1 and d["decision"] is None
    d = run_json(*base, "--t-end", "200", "--decide", "--json")
    assert d["stopped_because"] == "decided" and d["decision"]["verdict"] == "unstable"
    for k in ("level", "interval", "looks_planned", "paths_needed"):
        assert k in d["decision"]


def test_show_reads_a_saved_run_and_every_json_carries_version(run_json, capsys, tmp_path):
    npz = tmp_path / "r.npz"
    run_json(
        "simulate",
        "--omega",
        "0.5",
        "--b",
        "0.1",
        "--paths",
        "64",
        "--t-end",
        "50",
        "--out",
        str(npz),
        "--json",
    )
    d = run_json("show", str(npz), "--plot", str(tmp_path / "p.png"), "--json")
    assert {"growth_rate", "ci95", "scheme", "seed", "version", "created"} <= set(d)
    assert (tmp_path / "p.png").exists()
    d = run_json("rate", "--omega", "0.5", "--b", "0.1", "--json")
    assert d["version"] and d["created"]
    bad = tmp_path / "bad.npz"
    bad.write_text("not a run")
    assert main(["show", str(bad), "--json"]) == 2
