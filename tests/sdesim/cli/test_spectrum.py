"""spectrum: the JSON contract."""

from pathlib import Path

import pytest

import sdesim
from analytic import lyapunov_exponent, moment_lyapunov

EXAMPLES = Path(sdesim.__file__).parent / "examples"
EXAMPLE = EXAMPLES / "millennium_central.toml"


def test_spectrum_json(run_json, capsys, tmp_path):
    png = tmp_path / "s.png"
    d = run_json(
        "spectrum",
        "--omega",
        "0.5",
        "--b",
        "0.1",
        "--gamma",
        "0.5",
        "--p",
        "-0.5",
        "2",
        "4",
        "--paths",
        "512",
        "--t-end",
        "200",
        "--plot",
        str(png),
        "--json",
    )
    for k in ("p", "Lambda", "Lambda_mc", "Lambda_mc_ci95", "lyapunov", "lyapunov_ci95", "method"):
        assert k in d
    assert d["p"] == [-0.5, 2.0, 4.0]
    # every p analytically (issue 28): p = -0.5 from the angle-phase eigenproblem
    point = (0.005, 0.5, 0.1, 1.0, 0.5)
    assert d["method"][0]["analytic"] == "angular"
    assert d["Lambda"][0] == pytest.approx(moment_lyapunov(point, -0.5).moment_exponent, abs=1e-12)
    assert d["lyapunov_analytic"] == pytest.approx(lyapunov_exponent(point).lyapunov, abs=1e-12)
    assert 2.0 < d["stability_index"] < 4.0  # Lambda(2) < 0 < Lambda(4)
    assert d["Lambda"][1] == pytest.approx(-0.000171, abs=1e-6) and d["Lambda"][2] > 0
    assert len(d["Lambda_mc_ci95"]) == 3 and len(d["lyapunov_ci95"]) == 2
    assert png.stat().st_size > 1000
