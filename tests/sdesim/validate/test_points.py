"""Points files: eq. (8)'s five columns, or a system family's parameters by name."""

import pytest

from analytic._validate import ParameterError
from analytic.systems import read_family
from sdesim.validate import read_points

FAMILY = "sdesim/examples/systems/coupled_oscillators.toml"


def test_eq8_columns_in_any_order(tmp_path):
    f = tmp_path / "p.csv"
    f.write_text("# a comment\ngamma,eta,omega,b,Omega,extra\n0.1,0.005,0.5,0.1,1.0,x\n")
    assert read_points(f) == [(0.005, 0.5, 0.1, 1.0, 0.1)]


def test_a_family_takes_columns_named_by_its_parameters(tmp_path):
    fam = read_family(FAMILY)
    f = tmp_path / "p.csv"
    f.write_text("Omega,r\n1.7,1\n0.5,-1\n")
    a, b = read_points(f, fam)
    assert (a.Omega, b.Omega) == (1.7, 0.5) and b.parameters["r"] == -1.0
    assert a.parameters["w1"] == fam.defaults["w1"]  # the others keep the family's values


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("Omega,zeta\n1.7,1\n", "column 'zeta', not a parameter of"),
        ("Omega\nfast\n", "row 1, column 'Omega': 'fast' is not a number"),
        ("", "holds no points"),
    ],
)
def test_bad_files_name_the_column(tmp_path, text, match):
    f = tmp_path / "p.csv"
    f.write_text(text)
    with pytest.raises(ParameterError, match=match):
        read_points(f, read_family(FAMILY))
