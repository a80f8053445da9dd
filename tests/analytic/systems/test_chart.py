"""Charts over any two parameters of a family: eq. (8)'s chart through the general path, the
Mathieu-Hill tongues, the combination tongues, the footbridge's critical crowd."""

import math
from pathlib import Path

import numpy as np
import pytest

import analytic
from analytic import ParameterError, growth_rate
from analytic.chart import critical_curve, least_critical, system_chart
from analytic.systems import read_family

ROOT = Path(__file__).parents[3]
EXAMPLES = ROOT / "sdesim" / "examples" / "systems"
MATHIEU = read_family(EXAMPLES / "mathieu.toml")
HILL = read_family(EXAMPLES / "mathieu_hill.toml")
COUPLED = read_family(EXAMPLES / "coupled_oscillators.toml")
ETA = 0.005  # the Mathieu-Hill file's damping (Omega = 1)


@pytest.mark.parametrize(("gamma", "w"), [(0.5, [0.45, 0.5, 0.55, 1.0]), (0.0, [0.5, 1.0])])
def test_eq8_curve_through_the_general_path_equals_critical_b(gamma, w):
    w = np.array(w)
    kw = dict(values={"gamma": gamma}, xtol=1e-8)
    ours = critical_curve(MATHIEU, "w1", w, "b", (0.0, 1.0), form="general", **kw)
    ref = analytic.critical_b(0.005, w, 1.0, gamma, xtol=1e-8)
    assert ours.method == ref.method and ours.form == "general"
    np.testing.assert_array_equal(ours.found, ref.found)
    np.testing.assert_allclose(ours.y_crit, ref.b_crit, atol=1e-9, equal_nan=True)
    assert ours.confirmed[ours.found].all()


def test_eq8_least_critical_equals_b_min():
    ours = least_critical(MATHIEU, "w1", (0.45, 0.55), "b", (0.0, 1.0), n_x=3, form="general")
    ref = analytic.b_min(0.005, 1.0, 0.5, omega_range=(0.45, 0.55), b_range=(0.0, 1.0), n_omega=3)
    # both minimise a root-found curve to xatol 1e-6 in omega: the least b agrees far closer
    assert ours.y_min == pytest.approx(ref.b_min, abs=1e-9)
    assert ours.x_at == pytest.approx(ref.omega_at, abs=2e-5)
    assert (ours.at_edge, ours.converged) == (ref.at_edge, ref.converged) == (False, True)


def test_eq8s_plane_is_drawn_by_eq8s_solvers_bit_for_bit():
    # the (w1, b) plane of the eq. (8) file is eq. (8)'s (omega, b) plane: the one entry hands
    # it to critical_b, b_min and stability_chart, whose numbers come back unchanged
    w = np.linspace(0.3, 1.1, 9)
    curve = critical_curve(MATHIEU, "w1", w, "b", (0.0, 1.0))
    ref = analytic.critical_b(0.005, w, 1.0, 0.5)
    assert curve.form == "mathieu" and curve.as_dict()["form"] == "mathieu"
    np.testing.assert_array_equal(curve.y_crit, ref.b_crit)
    least = least_critical(MATHIEU, "w1", (0.45, 0.55), "b", (0.0, 1.0), n_x=5)
    bmin = analytic.b_min(0.005, 1.0, 0.5, omega_range=(0.45, 0.55), n_omega=5)
    assert (least.y_min, least.x_at) == (bmin.b_min, bmin.omega_at)
    chart = analytic.system_chart(MATHIEU, "w1", (0.3, 0.7), "b", (0.0, 0.2), n_x=9, grid=(5, 3))
    eq8 = analytic.stability_chart(
        0.005, 1.0, 0.5, omega_range=(0.3, 0.7), b_range=(0.0, 0.2), n_omega=9, grid=(5, 3)
    )
    np.testing.assert_array_equal(chart.unstable, eq8.unstable)
    assert chart.least.y_min == eq8.bmin.b_min and chart.curve.form == "mathieu"


@pytest.mark.parametrize(
    ("x", "y", "values"),
    [("b", "w1", {}), ("Omega", "b", {}), ("w1", "eta", {"b": 0.1}), ("w1", "b", {"Omega": 1.5})],
)
def test_other_planes_of_the_eq8_file_take_the_general_solvers(x, y, values):
    # only omega on x and b on y make eq. (8)'s plane; a moved Omega is still eq. (8)'s
    lo, hi = (0.4, 0.6) if x != "b" else (0.05, 0.1)
    ylo, yhi = (0.0, 0.2) if y != "w1" else (0.4, 0.6)
    c = critical_curve(MATHIEU, x, np.linspace(lo, hi, 3), y, (ylo, yhi), values=values)
    assert c.form == ("mathieu" if (x, y) == ("w1", "b") else "general")


# First tongue of harmonic k (docs/systems.md): w = k Omega / 2, tip b_k = 4 eta / (k Omega)
# (eq. 16 with the forcing frequency k Omega).  Second tongue: w = k Omega (1 + b_k^2 / 12),
# where Mathieu's second-order boundaries delta = 1 - eps^2/12, 1 + 5 eps^2/12 put its centre,
# tip 2 sqrt(eta / (k Omega)) (growth eps^2 / 8 a radian of k psi against the damping eta / 2).
@pytest.mark.parametrize(
    ("y", "other", "window", "w_at", "tip"),
    [
        ("b1", "b2", (0.48, 0.52), 0.5, 4 * ETA),  # harmonic 1, first tongue
        ("b2", "b1", (0.98, 1.02), 1.0, 2 * ETA),  # harmonic 2, first tongue
        ("b1", "b2", (0.99, 1.02), 1.0 * (1 + 4 * ETA / 12), 2 * math.sqrt(ETA)),
        ("b2", "b1", (1.99, 2.02), 2.0 * (1 + 4 * ETA / 2 / 12), 2 * math.sqrt(ETA / 2)),
    ],
)
def test_each_harmonic_opens_its_tongues(y, other, window, w_at, tip):
    r = least_critical(HILL, "w", window, y, (0.0, 0.2), values={"gamma": 0.0, other: 0.0}, n_x=7)
    assert not r.at_edge and r.converged
    assert r.y_min == pytest.approx(tip, rel=3e-3)  # first-order theory: O(b) relative
    assert r.x_at == pytest.approx(w_at, abs=2e-4)


def test_harmonic_two_alone_opens_no_tongue_at_a_quarter_of_its_frequency():
    # w = 0.5 is j k Omega / 2 for k = 1 only: with b1 = 0, no instability up to b2 = 0.6
    c = critical_curve(HILL, "w", [0.5], "b2", (0.0, 0.6), values={"gamma": 0.0, "b1": 0.0})
    assert not c.found[0]


def test_harmonic_one_at_second_order_against_harmonic_two_at_first():
    # at w = Omega both act: b2 at first order (coupling eps2 / 2) and b1 at second order
    # (eps1^2 / 4, opposite in sign for b1, b2 > 0), so the tip moves to 2 (eta + b1^2 / 4)
    # for b2 > 0 and to 2 (eta - b1^2 / 4) for b2 < 0
    r = least_critical(HILL, "w", (0.98, 1.02), "b2", (0.0, 0.2), values={"gamma": 0.0}, n_x=7)
    assert r.y_min == pytest.approx(2 * (ETA + 0.05**2 / 4), rel=3e-3)
    rate = [growth_rate(HILL.system(gamma=0.0, b2=b2)).growth_rate for b2 in (-0.0090, -0.0086)]
    assert rate[0] > 0 > rate[1]  # |b2| tip near 2 (eta - b1^2 / 4) = 0.00875


def test_combination_tongues_sit_where_first_order_theory_puts_them():
    # sum type at w1 + w2 = 1.7, unstable for b12 b21 > 0 (r = +1): least critical coupling
    # 2 eta sqrt(w1 w2) (docs/systems.md); with r = -1 no tongue there
    s = least_critical(COUPLED, "Omega", (1.6, 1.8), "b", (0.0, 0.1), values={"gamma": 0.0}, n_x=7)
    assert s.x_at == pytest.approx(1.7, abs=1e-3) and not s.at_edge
    assert s.y_min == pytest.approx(2 * 0.01 * math.sqrt(0.66), rel=1e-3)
    none = least_critical(
        COUPLED, "Omega", (1.6, 1.8), "b", (0.0, 0.1), values={"gamma": 0.0, "r": -1.0}, n_x=7
    )
    assert none.y_min is None and "no instability" in none.format()


def test_difference_tongue_follows_first_order_theory_in_its_width():
    # difference type at w2 - w1 = 0.5 for r = -1: b_crit(sigma) = 2 sqrt(w1 w2 (sigma^2 +
    # eta^2)) at first order; the sum type (r = +1) opens nothing there
    sigma = np.array([0.0, 0.02, 0.05])
    c = critical_curve(
        COUPLED, "Omega", 0.5 + sigma, "b", (0.0, 0.2), values={"gamma": 0.0, "r": -1.0}
    )
    first_order = 2 * np.sqrt(0.66 * (sigma**2 + 0.01**2))
    np.testing.assert_allclose(c.y_crit, first_order, rtol=0.03)
    plus = critical_curve(COUPLED, "Omega", [0.5], "b", (0.0, 0.2), values={"gamma": 0.0})
    assert not plus.found[0]


def test_no_principal_tongues_without_direct_terms():
    # b11 = b22 = 0: nothing at Omega = 2 w1 or 2 w2 (principal resonances) for b <= 0.3
    c = critical_curve(COUPLED, "Omega", [1.2, 2.2], "b", (0.0, 0.3), values={"gamma": 0.0})
    assert not c.found.any()


def test_footbridge_critical_crowd_is_the_lesser_of_the_two_modes_when_uncoupled():
    fam = read_family(EXAMPLES / "footbridge_two_modes.toml")
    c = critical_curve(
        fam,
        "Omega",
        [fam.defaults["Omega"]],
        "N",
        (0.0, 200.0),
        values={"rho": 0.0},
        truncation=10,
        n_scan=21,
        xtol=1e-7,
    )
    modes = {
        b.mode: b for b in analytic.read_modes(ROOT / "sdesim" / "examples" / "millennium.toml")
    }
    each = [
        analytic.combined_critical_pedestrians(modes[m].crowd_mode(), 0.5)
        for m in ("centre span L1", "centre span L2")
    ]
    assert c.confirmed[0]
    assert c.y_crit[0] == pytest.approx(min(each), rel=1e-7)


def test_system_chart_reports_and_its_shading():
    chart = system_chart(
        COUPLED,
        "Omega",
        (1.6, 1.8),
        "b",
        (0.0, 0.05),
        values={"gamma": 0.0},
        n_x=5,
        grid=(5, 4),
        rates=True,
    )
    d = chart.as_dict()
    assert set(d) == {"curve", "least_critical", "grid_x", "grid_y", "unstable", "rates"}
    assert d["least_critical"]["x"] == "Omega" and d["least_critical"]["y"] == "b"
    assert d["curve"]["parameters"]["r"] == 1.0 and "Omega" not in d["curve"]["parameters"]
    probe = critical_curve(COUPLED, "Omega", chart.grid_x, "b", (0.0, 0.05), values={"gamma": 0.0})
    # shading by the rate agrees with the curve: unstable exactly above the critical b
    above = chart.grid_y[None, :] > np.where(probe.found, probe.y_crit, np.inf)[:, None]
    np.testing.assert_array_equal(chart.unstable, above)
    assert "least critical b" in chart.format()


@pytest.mark.parametrize(
    ("args", "kw", "match"),
    [
        (("w", [0.5], "b2", (0.0, 0.1)), {}, None),
        (("omega", [0.5], "b2", (0.0, 0.1)), {}, "'omega' is not a parameter"),
        (("w", [0.5], "w", (0.0, 0.1)), {}, "two different parameters"),
        (("w", [0.5], "b2", (0.1, 0.0)), {}, "y_range = .* is empty"),
        (("w", [0.5], "b2", (0.0, 0.1)), {"method": "floquet"}, "needs gamma = 0"),
        (("w", [0.5], "gamma", (0.0, 0.1)), {}, "gamma mixes zero and positive"),
        (("w", [np.nan], "b2", (0.0, 0.1)), {}, "finite numbers"),
        (("w", [0.5], "b2", (0.0, 0.1)), {"values": {"q": 1.0}}, "'q' is not a parameter"),
    ],
)
def test_chart_arguments_are_checked(args, kw, match):
    if match is None:
        assert critical_curve(HILL, *args, **kw).method == "hierarchy"
        return
    with pytest.raises(ParameterError, match=match):
        critical_curve(HILL, *args, **kw)
