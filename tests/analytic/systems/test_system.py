"""LinearSystem and Harmonic: validation naming the entry, A(psi), replacement, reports."""

import numpy as np
import pytest

from analytic import ParameterError
from analytic.systems import Harmonic, LinearSystem, mathieu
from analytic.systems.system import MAX_ENTRY_RATIO, MAX_SPEED_RATIO

A0 = [[0.0, 1.0], [-0.25, -0.005]]
A1 = [[0.0, 0.0], [-0.025, 0.0]]


def make(**kw):
    args = dict(A0=A0, harmonics=(Harmonic(1, A1),), Omega=1.0, gamma=0.5)
    args.update(kw)
    return LinearSystem(**args)


def test_matrix_broadcasts_over_psi_and_matches_the_definition():
    s = make(harmonics=(Harmonic(1, A1), Harmonic(3, np.eye(2), [[0, 2], [0, 0]])))
    psi = np.array([[0.0, 0.3], [1.0, 2.0]])
    A = s.matrix(psi)
    assert A.shape == (2, 2, 2, 2)
    want = np.array(A0) + np.cos(1.0) * np.array(A1) + np.cos(3.0) * np.eye(2)
    want[0, 1] += 2 * np.sin(3.0)
    # nearly exact by construction: the same cos/sin of the same angles times the same
    # coefficients, summed in the same order (0 seen); rtol = 1e-15 (4.5 eps) allows a libm
    # that rounds the other way between the broadcast and the scalar call
    np.testing.assert_allclose(A[1, 0], want, rtol=1e-15)
    np.testing.assert_allclose(s.stack().matrix(psi.ravel())[0], A.reshape(4, 2, 2))


def test_defaults_and_read_only_arrays():
    s = make()
    assert s.n == 2 and s.ks == (1,)
    np.testing.assert_array_equal(s.S, np.eye(2))
    np.testing.assert_array_equal(s.harmonics[0].sin, np.zeros((2, 2)))
    with pytest.raises(ValueError):
        s.A0[0, 0] = 1.0


def test_mathieu_system_is_eq8():
    s = mathieu(0.02, 0.3, 0.9, 0.8, 1.8)
    np.testing.assert_array_equal(s.A0, [[0, 1], [-0.09, -0.02]])
    # -(0.3 * 0.3) is -0.09 exactly in float64, and -(0.3 * 0.3 * 0.9) the same single rounding
    # as -0.09 * 0.9: exact by construction (rtol = 1e-15 is slack)
    np.testing.assert_allclose(s.harmonics[0].cos, [[0, 0], [-0.09 * 0.9, 0]], rtol=1e-15)
    np.testing.assert_array_equal(s.S, [[1, 0.5], [0.5, 1]])
    assert (s.Omega, s.gamma) == (0.8, 1.8)
    x = np.array([0.7, -1.3])  # Q = th^2 + th th' + th'^2
    assert x @ s.S @ x == pytest.approx(0.49 - 0.91 + 1.69)
    with pytest.raises(ParameterError, match="omega"):
        mathieu(omega=-1.0)


def test_with_values_revalidates_and_keeps_parameters_in_step():
    s = mathieu()
    t = s.with_values(Omega=2.0)
    assert t.Omega == 2.0 and t.parameters["Omega"] == 2.0 and t.parameters["eta"] == 0.005
    u = s.with_values(A0=np.zeros((2, 2)))
    assert set(u.parameters) == {"Omega", "gamma"}  # the old values describe another system
    with pytest.raises(ParameterError, match="gamma"):
        s.with_values(gamma=-1.0)
    with pytest.raises(ParameterError, match="omega is not a field"):
        s.with_values(omega=1.0)


def test_as_dict_and_format():
    d = mathieu().as_dict()
    assert d == {
        "name": "damped Mathieu oscillator",
        "dimension": 2,
        "parameters": {"eta": 0.005, "omega": 0.5, "b": 0.1, "Omega": 1.0, "gamma": 0.5},
    }
    assert make().as_dict()["parameters"] == {"Omega": 1.0, "gamma": 0.5}
    assert "n = 2, harmonics k = 1" in mathieu().format()


def test_equality_compares_every_field():
    assert mathieu() == mathieu()
    assert mathieu() != mathieu(b=0.2)
    assert mathieu() != mathieu(name="other")


@pytest.mark.parametrize(
    ("kw", "where"),
    [
        (dict(A0=[[0.0, 1.0]]), r"system\.A0 has shape \(1, 2\)"),
        (dict(A0=[[0.0, np.nan], [0.0, 0.0]]), r"system\.A0\[0\]\[1\] = nan"),
        (dict(A0=[[0.0, np.inf], [0.0, 0.0]]), r"system\.A0\[0\]\[1\] = inf"),
        (dict(A0="abc"), r"system\.A0 is not a matrix"),
        (dict(harmonics=(Harmonic(1, np.eye(3)),)), r"system\.harmonics\[0\]\.cos is 3 x 3"),
        (
            dict(harmonics=(Harmonic(1, A1), Harmonic(1, A1))),
            r"system\.harmonics\[1\]\.k = 1 repeats system\.harmonics\[0\]\.k",
        ),
        (dict(harmonics=((1, A1),)), r"system\.harmonics\[0\] is not a Harmonic"),
        (dict(S=[[1.0, 0.5], [0.4, 1.0]]), r"system\.S is not symmetric"),
        (dict(S=[[1.0, 2.0], [2.0, 1.0]]), r"system\.S is not positive definite"),
        (dict(S=np.zeros((2, 2))), r"system\.S is not positive definite"),
        (dict(S=np.eye(3)), r"system\.S is 3 x 3: must be 2 x 2"),
        (dict(Omega=0.0), r"Omega = 0"),
        (dict(Omega=np.inf), r"Omega = inf"),
        (dict(Omega=1e5), r"Omega = 100000.0 is outside"),
        (dict(gamma=-0.1), r"gamma = -0.1"),
        (dict(gamma=np.nan), r"gamma = nan"),
        (dict(gamma=200.0), r"gamma\^2 / Omega must be in"),
        (dict(A0=[[0.0, 1.0], [-1e10, 0.0]]), "too fast"),
        (dict(A0=[[0.0, 2e15], [0.0, 0.0]]), "largest entry"),
        (dict(parameters={"b": np.nan}), r"system\.parameters\['b'\]"),
    ],
)
def test_each_check_names_the_entry(kw, where):
    with pytest.raises(ParameterError, match=where):
        make(**kw)


@pytest.mark.parametrize(
    ("args", "where"),
    [
        ((0, A1), r"harmonic\.k = 0 is outside"),
        ((1.5, A1), r"harmonic\.k = 1\.5 is not an integer"),
        ((True, A1), r"harmonic\.k = True is not an integer"),
        ((1, [[0.0, np.nan], [0.0, 0.0]]), r"harmonic\(k=1\)\.cos\[0\]\[1\] = nan"),
        ((1, A1, np.eye(3)), r"harmonic\(k=1\)\.sin is 3 x 3"),
    ],
)
def test_harmonic_checks(args, where):
    with pytest.raises(ParameterError, match=where):
        Harmonic(*args)


def test_ranges_follow_the_time_rescaling_invariance():
    # the same system on a time scale s passes or fails alike: the ranges are on A / Omega
    s = 1e3
    fast = np.array([[0.0, 1.0], [-((0.9 * MAX_SPEED_RATIO) ** 2), 0.0]])
    make(A0=fast, harmonics=())  # spectral radius 0.9 MAX_SPEED_RATIO Omega: allowed
    make(A0=fast * s, harmonics=(), Omega=s)
    with pytest.raises(ParameterError, match="too fast"):
        make(A0=fast * 1.2**2, harmonics=())
    make(A0=[[0.0, 0.5 * MAX_ENTRY_RATIO], [0.0, 0.0]], harmonics=())
