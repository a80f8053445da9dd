"""The system file's expression parser: arithmetic in the parameters, and nothing else."""

import numpy as np
import pytest

from analytic import ParameterError
from analytic.systems.expressions import MAX_DEPTH, MAX_LENGTH, parse

NAMES = ("w1", "eta", "b")
VALUES = {"w1": 0.5, "eta": 0.005, "b": 0.1}


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("-w1**2 * b", -0.025),
        ("(1 + b) / 2", 0.55),
        ("-(-eta)", 0.005),
        ("+w1 - 1", -0.5),
        ("sqrt(w1) * sqrt(w1)", 0.5),
        ("sin(pi / 2) + cos(0) + exp(0)", 3.0),
        ("2 ** -1", 0.5),
        ("1e-3 * 1000", 1.0),
        (3, 3.0),
        (-0.25, -0.25),
    ],
)
def test_arithmetic_in_the_parameters(text, expected):
    # at most a few correctly rounded operations (sqrt, and sin, cos, exp at 0 and pi / 2, within
    # an ulp): within 2 ulp of the value; rel = 1e-15 is 4.5 eps, and pytest.approx's default
    # abs = 1e-12 beside it makes the check 1e-12 for these O(1) values
    assert float(parse("system.A0[0][0]", text, NAMES)(VALUES)) == pytest.approx(
        expected, rel=1e-15
    )


def test_parentheses_alone_add_no_depth():
    # Python's parser caps nesting near 200; within the length limit parentheses are harmless
    assert float(parse("k", "(" * 190 + "b" + ")" * 190, NAMES)(VALUES)) == 0.1


def test_names_used_and_array_values():
    e = parse("k", "-w1**2 * (1 + b * cos(pi))", NAMES)
    assert e.names == ("b", "w1")
    out = e({"w1": np.array([1.0, 2.0]), "b": 0.5})
    np.testing.assert_allclose(out, [-0.5, -2.0])


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("__import__('os')", "calls other than"),
        ("__import__('os').system('true')", "calls other than"),
        ("w1.real", "Attribute"),
        ("().__class__.__bases__", "Attribute"),
        ("[w1][0]", "Subscript"),
        ("(lambda: 1)()", "calls other than"),
        ("lambda: 1", "Lambda"),
        ("[x for x in (1, 2)]", "ListComp"),
        ("sum(x for x in (1, 2))", "calls other than"),
        ("{1: 2}", "Dict"),
        ("'abc'", "not a real number"),
        ("1j", "not a real number"),
        ("True", "not a real number"),
        ("w1 if b else eta", "IfExp"),
        ("w1 < b", "Compare"),
        ("w1 and b", "BoolOp"),
        ("w1 % 2", "the operator Mod"),
        ("w1 // 2", "the operator FloorDiv"),
        ("~1", "UnaryOp"),
        ("open('/etc/passwd')", "calls other than"),
        ("eval('1')", "calls other than"),
        ("sqrt(w1, b)", "exactly one positional argument"),
        ("sqrt(x=w1)", "exactly one positional argument"),
        ("sqrt(*[w1])", "exactly one positional argument"),
        ("omega * 2", "'omega' is not a parameter"),
        ("x := 1", "not an expression"),
        ("1 +", "not an expression"),
        ("import os", "not an expression"),
        ("w1; b", "not an expression"),
        ("sqrt(" * 60 + "1" + ")" * 60, f"nested deeper than {MAX_DEPTH}"),
        ("-" * 60 + "1", f"nested deeper than {MAX_DEPTH}"),
        ("1+" * 100 + "1", f"nested deeper than {MAX_DEPTH}"),
        ("1" * (MAX_LENGTH + 1), f"longer than {MAX_LENGTH}"),
    ],
)
def test_injection_and_non_arithmetic_are_refused_naming_the_key(text, problem):
    with pytest.raises(ParameterError) as err:
        parse("system.A0[1][0]", text, NAMES)
    msg = str(err.value)
    assert msg.startswith("system.A0[1][0] = ")
    assert problem in msg
    assert "allowed: a number or an arithmetic expression" in msg
    assert "parameters: w1, eta, b" in msg


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("10**10**10", "cannot be evaluated"),  # float overflow, not a big-integer hang
        ("9" * 300 + " ** 2", "cannot be evaluated"),
        ("1 / (b - 0.1)", "cannot be evaluated"),  # division by zero
        ("sqrt(-w1)", "cannot be evaluated"),
        ("exp(1000)", "cannot be evaluated"),
        ("1e308 * 10", "cannot be evaluated"),
        ("1e999", "not finite"),
    ],
)
def test_bad_arithmetic_is_a_clean_error(text, problem):
    e = parse("system.harmonics[0].cos[1][0]", text, NAMES)
    with pytest.raises(ParameterError, match=problem) as err:
        e(VALUES)
    assert str(err.value).startswith("system.harmonics[0].cos[1][0] = ")


@pytest.mark.parametrize("entry", [None, True, [1.0], {"a": 1}, float("nan"), float("inf")])
def test_entries_that_are_neither_numbers_nor_strings(entry):
    with pytest.raises(ParameterError, match=r"system\.S\[0\]\[1\]"):
        parse("system.S[0][1]", entry, NAMES)


@pytest.mark.parametrize(
    "entry",
    [
        10**400,
        -(10**400),
        "9" * 309,
        "-" + "9" * 309,
        "w1 * " + "1" * 320,
        "sqrt(" + "7" * 390 + ")",
    ],
)
def test_a_number_too_large_for_a_float_is_refused_before_evaluation(entry):
    # a TOML integer or a literal inside a formula beyond 1.8e308: a ParameterError naming
    # the entry, not an OverflowError
    with pytest.raises(ParameterError, match="too large for a float") as err:
        parse("system.A0[1][0]", entry, NAMES)
    msg = str(err.value)
    assert msg.startswith("system.A0[1][0] = ") and "\n" not in msg and len(msg) < 400


@pytest.mark.parametrize("entry", [10**300, "9" * 300, "1" + "0" * 308])
def test_a_large_number_a_float_holds_is_an_entry(entry):
    assert float(parse("system.A0[1][0]", entry, NAMES)(VALUES)) == pytest.approx(float(entry))
