"""System files and families: the contract format, every error naming its key, the examples."""

import math
from pathlib import Path

import numpy as np
import pytest

import analytic
from analytic import ParameterError, growth_rate
from analytic.systems import make_family, mathieu, read_family

ROOT = Path(__file__).parents[3]
EXAMPLES = ROOT / "sdesim" / "examples" / "systems"

MATHIEU = """
name = "damped Mathieu oscillator"
[parameters]
Omega = 1.0
gamma = 0.5
w1 = 0.5
eta = 0.005
b = 0.1
[system]
A0 = [["0", "1"], ["-w1**2", "-eta"]]
S  = [[1, 0.5], [0.5, 1]]
[[system.harmonics]]
k = 1
cos = [["0", "0"], ["-w1**2 * b", "0"]]
sin = [["0", "0"], ["0", "0"]]
"""


def _write(tmp_path, text, name="sys.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_the_shipped_mathieu_file_is_mathieu_system_with_its_defaults():
    fam = read_family(EXAMPLES / "mathieu.toml")
    s, ref = fam.system(), mathieu()
    # exact by construction: the file's -w1**2 and -w1**2 * b are mathieu's -(w * w) and
    # -(w * w * b), the same correctly rounded operations (w1 = 0.5: w1**2 = 0.25 exactly)
    np.testing.assert_array_equal(s.A0, ref.A0)
    assert s.harmonics == ref.harmonics
    np.testing.assert_array_equal(s.S, ref.S)
    assert (s.Omega, s.gamma, s.name, s.n) == (ref.Omega, ref.gamma, ref.name, ref.n)
    # the file names omega w1, as in the issue's format; the values are the same
    assert {**s.parameters, "omega": s.parameters["w1"]} == {**ref.parameters, "w1": 0.5}


def test_the_issue_text_reads_to_the_shipped_file(tmp_path):
    a = read_family(_write(tmp_path, MATHIEU)).system()
    assert a == read_family(EXAMPLES / "mathieu.toml").system()


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.toml")), ids=lambda p: p.stem)
def test_every_example_reads_and_documents_its_parameters(path):
    fam = read_family(path)
    assert {"Omega", "gamma"} <= set(fam.parameter_names)
    text = path.read_text()
    for name in fam.parameter_names:  # each parameter's line carries a comment or a source
        line = next(ln for ln in text.splitlines() if ln.split("=")[0].strip() == name)
        assert "#" in line or name in text.split("[parameters]")[0], (path.name, name)
    assert fam.system().n == fam.n


def test_overrides_values_and_stack_agree_with_single_systems():
    fam = read_family(EXAMPLES / "coupled_oscillators.toml")
    s = fam.system(b=0.3, r=-1.0)
    assert s.harmonics[0].cos[2, 1] == -0.3 and s.harmonics[0].cos[3, 0] == 0.3
    assert s.parameters["b"] == 0.3 and s.as_dict()["parameters"]["r"] == -1.0
    # exact by construction: the file uses + - * ** alone, correctly rounded element by
    # element (IEEE 754), so an array of b gives each single system's entries bit for bit
    st = fam.stack({"b": np.array([0.1, 0.3]), "Omega": 0.5})
    np.testing.assert_array_equal(st.cos[1, 0], fam.system(b=0.3, Omega=0.5).harmonics[0].cos)
    assert st.Omega.tolist() == [0.5, 0.5]
    np.testing.assert_array_equal(st.A0[0], fam.system(b=0.1, Omega=0.5).A0)


def test_unknown_override_names_the_name_and_the_allowed_ones():
    fam = read_family(EXAMPLES / "mathieu.toml")
    with pytest.raises(ParameterError) as err:
        fam.system(omega=1.0)
    assert str(err.value) == (
        "'omega' is not a parameter of 'damped Mathieu oscillator': allowed names are "
        "Omega, gamma, w1, eta, b"
    )
    with pytest.raises(ParameterError, match="b = nan"):
        fam.system(b=math.nan)
    with pytest.raises(ParameterError, match="Omega = -1"):
        fam.system(Omega=-1.0)


def test_the_footbridge_numbers_come_from_the_bridge_file():
    fam = read_family(EXAMPLES / "footbridge_two_modes.toml")
    d = fam.defaults
    modes = {
        b.mode: b for b in analytic.read_modes(ROOT / "sdesim" / "examples" / "millennium.toml")
    }
    for i, name in ((1, "centre span L1"), (2, "centre span L2")):
        mode = modes[name].crowd_mode()
        # beta and Omega: the file holds their repr, so they read back to the digit (rel = 1e-12
        # is mere slack). omega (and eta = 2 zeta omega) are not 2 pi f to rounding: the bridge
        # reads omega back from the cable length L1 that brentq solves to xtol = rtol = 1e-12
        # (analytic.bridge.modes), and |d log omega / d log L1| <= 1/2 (0.45 and 0.49 here), so
        # they agree to 0.5 (1e-12 / L1 + 1e-12) (0.8e-12 and 1.8e-12; 1.6e-13 and 8e-14 seen)
        # plus rounding
        calibration = 0.5 * (1e-12 / modes[name].model.L1 + 1e-12) + 1e-14
        assert d[f"beta{i}"] == pytest.approx(mode.b_per_walker, rel=1e-12)
        assert 2 * math.pi * d[f"f{i}"] == pytest.approx(mode.omega, rel=calibration)
        assert 4 * math.pi * d[f"f{i}"] * d[f"zeta{i}"] == pytest.approx(mode.eta, rel=calibration)
        assert d[f"M{i}"] == mode.modal_mass_kg and d["k"] == mode.k
        assert d["p"] == mode.participation
        assert d["Omega"] == pytest.approx(mode.Omega, rel=1e-12)
        assert d["N"] == modes[name].model.N_p
    assert "UNSOURCED" in (EXAMPLES / "footbridge_two_modes.toml").read_text()


@pytest.mark.parametrize(
    ("old", "new", "match"),
    [
        (
            'name = "damped',
            'nmae = "damped',
            r"nmae is not a key of a system file: allowed are name, parameters, system",
        ),
        ("[system]", "[system]\nB0 = 1", r"system\.B0 is not a key"),
        ("k = 1", "k = 1\ntan = 1", r"system\.harmonics\[0\]\.tan is not a key"),
        ("Omega = 1.0", "", r"parameters\.Omega is missing"),
        ("gamma = 0.5", "", r"parameters\.gamma is missing"),
        ("b = 0.1", 'b = "0.1"', r"parameters\.b = '0\.1': must be a number"),
        ("b = 0.1", "b = true", r"parameters\.b = True: must be a number"),
        ("b = 0.1", "b = nan", r"parameters\.b = nan is outside"),
        ("b = 0.1", "sqrt = 0.1", r"parameters\.sqrt: a parameter's name must be"),
        (
            '"-w1**2"',
            '"-omega**2"',
            r"system\.A0\[1\]\[0\] = '-omega\*\*2': 'omega' is not a parameter",
        ),
        ('"-eta"]]', "\"__import__('os')\"]]", r"system\.A0\[1\]\[1\] = .*calls other than"),
        (
            '"-eta"]]',
            '"eta.real"]]',
            r"system\.A0\[1\]\[1\] = 'eta\.real': Attribute is not allowed",
        ),
        (
            '"-w1**2 * b"',
            '"sqrt(-b)"',
            r"system\.harmonics\[0\]\.cos\[1\]\[0\] = 'sqrt\(-b\)': cannot be evaluated",
        ),
        (
            '[["0", "1"], ["-w1**2", "-eta"]]',
            '[["0", "1"]]',
            r"system\.A0\[0\] must be a row of 1 entries",
        ),
        ('[["0", "1"], ["-w1**2", "-eta"]]', '"0"', r"system\.A0 must be a square matrix"),
        (
            'cos = [["0", "0"], ["-w1**2 * b", "0"]]',
            'cos = [["0"]]',
            r"system\.harmonics\[0\]\.cos has 1 rows: must be 2 x 2",
        ),
        (
            "S  = [[1, 0.5], [0.5, 1]]",
            "S = [[1, 2], [2, 1]]",
            r"system\.S is not positive definite",
        ),
        (
            "S  = [[1, 0.5], [0.5, 1]]",
            "S = [[1, 0], [0, 0]]",
            r"system\.S is not positive definite",
        ),
        ("S  = [[1, 0.5], [0.5, 1]]", "S = [[1, 0.4], [0.5, 1]]", r"system\.S is not symmetric"),
        ("k = 1", "k = 0", r"system\.harmonics\[0\]\.k = 0 is outside"),
        ("k = 1", "k = 1.5", r"system\.harmonics\[0\]\.k = 1\.5 is not an integer"),
        ("k = 1", "k = true", r"system\.harmonics\[0\]\.k = True is not an integer"),
        ("k = 1", "", r"system\.harmonics\[0\] must give k"),
        ("k = 1", f"k = {'1' * 401}", r"system\.harmonics\[0\]\.k = 1111.*too large for a float"),
        ("k = 1", "k = 1001", r"system\.harmonics\[0\]\.k = 1001 is outside .* \[1, 1000\]"),
        (
            "b = 0.1",
            f"b = {'1' * 401}",
            r"parameters\.b = 1111.* \(an integer of 401 digits\) is too",
        ),
        ("b = 0.1", f"b = -{'1' * 401}", r"parameters\.b = -1111.*too large for a float"),
        ('["-w1**2", "-eta"]]', f'["-w1**2", {"9" * 401}]]', r"system\.A0\[1\]\[1\] = .*too large"),
        (
            '["-w1**2", "-eta"]]',
            f'["-w1**2", "{"9" * 310}"]]',
            r"system\.A0\[1\]\[1\] = .*too large",
        ),
        (
            "S  = [[1, 0.5], [0.5, 1]]",
            f"S = [[1, 0.5], [0.5, {'1' * 401}]]",
            r"system\.S\[1\]\[1\] = .*too large for a float",
        ),
        (
            'sin = [["0", "0"], ["0", "0"]]',
            'sin = [["0", "0"], ["0", "0"]]\n[[system.harmonics]]\nk = 1\ncos = [[0, 0], [0, 0]]',
            r"system\.harmonics\[1\]\.k = 1 repeats",
        ),
        ("gamma = 0.5", "gamma = -0.5", r"gamma = -0\.5"),
        ("Omega = 1.0", "Omega = 0.0", r"Omega = 0"),
    ],
)
def test_every_file_error_names_the_file_and_the_key(tmp_path, old, new, match):
    assert old in MATHIEU
    with pytest.raises(ParameterError, match=match) as err:
        read_family(_write(tmp_path, MATHIEU.replace(old, new, 1)))
    assert "\n" not in str(err.value)


def test_bad_toml_and_missing_files_name_the_file(tmp_path):
    with pytest.raises(ParameterError, match=r"sys\.toml' is not valid TOML: .*line"):
        read_family(_write(tmp_path, MATHIEU.replace("b = 0.1", "b = = 0.1")))
    with pytest.raises(ParameterError, match=r"nothere\.toml' does not exist"):
        read_family(tmp_path / "nothere.toml")
    with pytest.raises(ParameterError, match=r"needs a \[system\] table with A0"):
        read_family(_write(tmp_path, 'name = "x"\n[parameters]\nOmega = 1.0\ngamma = 0.1\n'))


def test_make_family_in_python_and_its_reports():
    f = make_family(
        "one state", {"Omega": 2.0, "gamma": 0.1, "a": -0.3}, [["a"]], [{"k": 2, "cos": [[0.5]]}]
    )
    assert f.n == 1 and f.as_dict() == {
        "name": "one state",
        "dimension": 1,
        "parameters": {"Omega": 2.0, "gamma": 0.1, "a": -0.3},
        "harmonics": [2],
    }
    assert "n = 1, harmonics k = 2" in f.format()
    with pytest.raises(ParameterError, match="must be a list of tables"):
        make_family("x", {"Omega": 1.0, "gamma": 0.0}, [[1]], "k = 1")


def _one_harmonic(body):
    head = MATHIEU.split("[[system.harmonics]]")[0]
    return head + "[[system.harmonics]]\nk = 1\n" + body


def test_cos_and_sin_are_each_optional(tmp_path):
    A = '[["0", "0"], ["-w1**2 * b", "0"]]'
    both = read_family(_write(tmp_path, _one_harmonic(f"cos = {A}\nsin = {A}\n")))
    cos = read_family(_write(tmp_path, _one_harmonic(f"cos = {A}\n")))
    sin = read_family(_write(tmp_path, _one_harmonic(f"sin = {A}\n")))
    h = sin.system(b=0.2).harmonics[0]
    np.testing.assert_array_equal(h.cos, np.zeros((2, 2)))
    np.testing.assert_array_equal(h.sin, both.system(b=0.2).harmonics[0].sin)
    np.testing.assert_array_equal(cos.system().harmonics[0].sin, np.zeros((2, 2)))
    assert sin.harmonics[0][1] is None and cos.harmonics[0][2] is None
    st = sin.stack({"b": np.array([0.1, 0.2])})
    assert np.all(st.cos == 0) and st.sin[1, 0, 1, 0] == pytest.approx(-0.25 * 0.2)
    # sin k psi is cos k psi a quarter turn on: under a uniform phase the rate is the same
    rates = [growth_rate(f.system()).growth_rate for f in (cos, sin)]
    assert rates[0] == pytest.approx(rates[1], rel=1e-9, abs=1e-12)
    assert sin.as_dict()["harmonics"] == [1]


def test_a_harmonic_with_neither_cos_nor_sin_is_refused(tmp_path):
    with pytest.raises(ParameterError) as err:
        read_family(_write(tmp_path, _one_harmonic("")))
    msg = str(err.value)
    assert msg.startswith("sys.toml: system.harmonics[0] (k = 1) gives neither cos")
    assert "\n" not in msg
    with pytest.raises(ParameterError, match=r"system\.harmonics\[0\] .* neither"):
        make_family("x", {"Omega": 1.0, "gamma": 0.1}, [[-0.1]], [{"k": 1}])


def test_a_harmonic_of_the_highest_order_is_read(tmp_path):
    fam = read_family(_write(tmp_path, MATHIEU.replace("k = 1", "k = 1000")))
    assert fam.system().harmonics[0].k == 1000
