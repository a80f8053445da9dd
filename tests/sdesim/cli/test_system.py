"""Every command takes a system: ``--system FILE [--set NAME=VALUE ...]``; the JSON as for eq.
(8) plus ``system``; a bad file, a bad expression or a bad ``--set`` exit 2 with one line."""

import pytest

from analytic import growth_rate
from analytic.systems import read_family
from sdesim.cli import main

SYSTEM = "sdesim/examples/systems/coupled_oscillators.toml"
MATHIEU = "sdesim/examples/systems/mathieu.toml"


def test_rate_of_a_system_is_the_analytic_halfs(run_json):
    d = run_json("rate", "--system", SYSTEM, "--set", "Omega=0.5", "--set", "r=-1", "--json")
    want = growth_rate(read_family(SYSTEM).system(Omega=0.5, r=-1.0)).growth_rate
    assert d["growth_rate"] == want and d["method"] == "hierarchy"
    assert d["system"]["dimension"] == 4 and d["system"]["parameters"]["r"] == -1.0


def test_mathieu_file_rate_equals_the_built_in_rate(run_json):
    a = run_json("rate", "--system", MATHIEU, "--json")
    b = run_json("rate", "--eta", "0.005", "--omega", "0.5", "--b", "0.1", "--json")
    assert abs(a["growth_rate"] - b["growth_rate"]) < 1e-10


def test_simulate_spectrum_and_validate_take_a_system(run_json, tmp_path):
    kw = ("--paths", "256", "--t-end", "60", "--json")
    d = run_json("simulate", "--system", SYSTEM, *kw)
    assert d["system"]["name"].startswith("two coupled") and d["scheme_variant"] == "strang-3pt"
    assert d["analytic"]["method"] == "hierarchy" and d["w1"] == 0.6
    s = run_json("spectrum", "--system", SYSTEM, "--p", "2", *kw)
    assert s["system"]["dimension"] == 4 and s["Lambda"][0] == pytest.approx(
        d["analytic"]["growth_rate"]
    )
    pts = tmp_path / "p.csv"
    pts.write_text("Omega,r\n1.7,1\n1.2,1\n")
    v = run_json("validate", "--system", SYSTEM, "--points", str(pts), "--fixed", *kw)
    assert [p["Omega"] for p in v["points"]] == [1.7, 1.2]
    assert all(p["system"]["dimension"] == 4 for p in v["points"])


def test_chart_and_bmin_on_two_named_parameters(run_json, tmp_path):
    # eq. (8) from its file, on the plane (w1, b): the least b is eq. (8)'s own b_min
    from analytic import b_min

    plane = ("--x", "w1", "--y", "b", "--x-range", "0.3", "0.7", "--y-range", "0", "0.5")
    c = run_json("chart", "--system", MATHIEU, *plane, "--out", str(tmp_path / "c.png"), "--json")
    b = run_json("bmin", "--system", MATHIEU, *plane, "--json")
    ref = b_min(0.005, 1.0, 0.5, omega_range=(0.3, 0.7), b_range=(0.0, 0.5))
    assert b["y_min"] == pytest.approx(ref.b_min, rel=1e-6) and not b["at_edge"]
    assert b["x_at"] == pytest.approx(ref.omega_at, abs=1e-4)
    assert c["least_critical"]["y_min"] == pytest.approx(b["y_min"], rel=1e-6)
    assert c["system"]["name"] == "damped Mathieu oscillator" and (tmp_path / "c.png").exists()


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("name = 'x'\n[parameters]\nOmega = 1.0\ngamma = 0.1\n[system]\nA0 = [['0', 'q']]\n", "q"),
        (
            "name = 'x'\n[parameters]\nOmega = 1.0\ngamma = 0.1\n[system]\n"
            "A0 = [['0', '1'], ['-1', '0']]\nS = [[1, 1], [1, 1]]\n",
            "positive definite",
        ),
        (
            "name = 'x'\n[parameters]\nOmega = 1.0\ngamma = 0.1\n[system]\n"
            "A0 = [['0', '__import__(1)'], ['-1', '0']]\n",
            "A0",
        ),
        ("name = 'x'\n[parameters\n", "TOML"),
        pytest.param(
            f"name = 'x'\n[parameters]\nOmega = 1.0\ngamma = 0.1\nw = {'1' * 401}\n[system]\n"
            "A0 = [['0', '1'], ['-1', '0']]\n",
            "parameters.w = 111111111111... (an integer of 401 digits) is too large for a float",
            id="parameter-beyond-a-float",
        ),
        pytest.param(
            "name = 'x'\n[parameters]\nOmega = 1.0\ngamma = 0.1\n[system]\n"
            f"A0 = [['0', '1'], [{'1' * 401}, '0']]\n",
            "system.A0[1][0] = '111111111111... (an integer of 401 digits)': is too large",
            id="entry-beyond-a-float",
        ),
        pytest.param(
            "name = 'x'\n[parameters]\nOmega = 1.0\ngamma = 0.1\n[system]\n"
            "A0 = [['0', '1'], ['-1', '0']]\n[[system.harmonics]]\nk = 2\n",
            "system.harmonics[0] (k = 2) gives neither cos (A_k) nor sin (B_k)",
            id="harmonic-without-cos-or-sin",
        ),
    ],
)
def test_bad_system_files_exit_2_with_one_line(tmp_path, capsys, text, match):
    f = tmp_path / "s.toml"
    f.write_text(text)
    assert main(["rate", "--system", str(f)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and match in err, err


@pytest.mark.parametrize(
    ("argv", "match"),
    [
        (["--set", "zeta=1"], "'zeta' is not a parameter"),
        (["--set", "b"], "NAME=VALUE"),
        (["--set", "b=big"], "'big' is not a number"),
        (["--omega", "0.5"], "--omega is eq. (8)'s"),
    ],
)
def test_bad_sets_exit_2(capsys, argv, match):
    assert main(["rate", "--system", SYSTEM, *argv]) == 2
    assert match in capsys.readouterr().err


def test_eq8_flags_are_required_without_a_system(capsys):
    assert main(["rate", "--b", "0.1"]) == 2
    assert "--omega is required" in capsys.readouterr().err
