"""Fragility curves: random crowds below the closed-form critical crowd stay comfortable and
crowds above it do not; the adaptive grid puts its sizes in the transitions; the model picks
the walkers' damping; the numbers come from the seed."""

import math
from pathlib import Path

import numpy as np
import pytest

import sdesim
from analytic.bridge import read_bridge_file
from analytic.bridge.models import critical_pedestrians_by_model
from sdesim.bridge.fragility import GRID_REACH, crowds_to_pass, default_grid, fragility_curves
from sdesim.bridge.fragility_grid import (
    FIRST_BATCH,
    TRANSITION,
    coarse_sizes,
    fine_sizes,
    medians,
    settled,
)

NORTH = Path(sdesim.__file__).parent / "examples" / "bridges" / "millennium_north.toml"


def _north(tmp_path, crowds=32, t_end_s=300.0, extra=""):
    text = NORTH.read_text().replace(
        "crowds = 256\nt_end_s = 300.0", f"crowds = {crowds}\nt_end_s = {t_end_s}\n{extra}"
    )
    f = tmp_path / "north.toml"
    f.write_text(text)
    return read_bridge_file(f)


@pytest.fixture(scope="module")
def around_critical(tmp_path_factory):
    """32 random crowds at half and at twice the closed-form critical crowd (eq. S2, 49
    walkers), 300 s each."""
    bf = _north(tmp_path_factory.mktemp("fragility"))
    probe = fragility_curves(bf, pedestrians=[1], epistemic=0)
    n = probe.critical_pedestrians_theory
    return n, fragility_curves(bf, pedestrians=[round(n / 2), round(2 * n)], epistemic=0)


def test_below_the_critical_crowd_the_worst_class_is_not_reached_and_above_it_is(around_critical):
    """Below N* the net damping is positive and the response stays that of a forced mode
    (about 0.1 m/s^2 at N* / 2); above it the mode grows at a rate (N / N* - 1) times its own
    damping, e^{0.9 x 0.05 x 300} ~ 1e6 in the run, past every limit.  The exact 95 % upper
    bound of 0 in 32 is 0.11, and the lower bound of 32 in 32 is 0.89."""
    n, frag = around_critical
    assert 45 < n < 55
    worst = [name for name, *_ in frag.limits].index("minimum comfort (CL3)")
    below, above = frag.probability(worst)
    assert below <= 0.1 and above == 1.0
    (lo_b, hi_b), (lo_a, hi_a) = frag.ci95(worst)
    assert lo_b <= below <= hi_b and lo_a <= above <= hi_a and lo_a > 0.85
    # the classes nest: a crowd past a stricter limit is past every looser one
    p = np.array([frag.probability(i) for i in range(len(frag.limits))])
    assert np.all(np.diff(p, axis=0) <= 0)


def test_a_stiffer_damping_moves_the_curve(tmp_path, around_critical):
    """The contrary case: with the mode's damping ratio doubled the closed form doubles
    (N* ~ zeta) and its twice-critical crowd of the file's damping is now at N*: fewer crowds
    pass the worst limit."""
    n, frag = around_critical
    bf = _north(tmp_path)
    stiff = read_bridge_file(_write_damped(tmp_path, 2.0))
    again = fragility_curves(stiff, pedestrians=[round(2 * n)], epistemic=0)
    assert again.critical_pedestrians_theory > 1.8 * n
    worst = [name for name, *_ in frag.limits].index("minimum comfort (CL3)")
    assert again.probability(worst)[0] < frag.probability(worst)[1]
    assert bf.mode(None).damping_ratio * 2 == pytest.approx(stiff.mode(None).damping_ratio)


def _write_damped(tmp_path, factor):
    text = NORTH.read_text().replace(
        "crowds = 256\nt_end_s = 300.0", "crowds = 32\nt_end_s = 300.0"
    )
    line = next(x for x in text.splitlines() if x.startswith("damping_ratio"))
    value = float(line.split("=")[1])
    f = tmp_path / "stiff.toml"
    f.write_text(text.replace(line, f"damping_ratio = {value * factor!r}"))
    return f


def test_the_curves_come_from_the_seed(tmp_path):
    bf = _north(tmp_path, crowds=8, t_end_s=30.0)
    a = fragility_curves(bf, pedestrians=[30, 60], epistemic=2)
    b = fragility_curves(bf, pedestrians=[30, 60], epistemic=2)
    np.testing.assert_array_equal(a.peaks, b.peaks)
    assert a.as_dict()["classes"] == b.as_dict()["classes"]  # fits and bands too
    other = fragility_curves(
        _north(tmp_path, 8, 30.0, "seed = 1"), pedestrians=[30, 60], epistemic=0
    )
    assert not np.array_equal(a.peaks, other.peaks)


def test_the_default_grid_runs_past_every_model():
    grid = default_grid([73.0, 149.0, 49.0, float("inf"), float("nan"), 166.0])
    assert len(grid) == 20 and grid[-1] == round(GRID_REACH * 166.0) and grid[0] >= 1


def test_the_grid_passes_the_models_and_the_modes_own_onset():
    bf = read_bridge_file(NORTH)
    by = {"arup": 73.0, "synchrony": 149.0, "macdonald": float("nan"), "x": float("inf")}
    assert crowds_to_pass(bf, None, by) == [73.0, 149.0, float("inf"), 166.0]
    # a file whose mode records no onset: the models' crowds only
    other = read_bridge_file(NORTH.parent.parent / "millennium.toml")
    assert crowds_to_pass(other, "centre span L1", {"arup": 40.5}) == [40.5]


def test_a_size_is_settled_when_every_class_is_none_or_all():
    limits = (0.1, 0.3, 0.8)
    assert settled(np.array([0.01, 0.05]), limits)  # none past any
    assert settled(np.array([1.0, 2.0]), limits)  # all past all
    assert settled(np.array([0.35, 0.5]), limits)  # all past two, none past the third
    assert not settled(np.array([0.05, 0.2]), limits)  # CL1 split
    # the first batch's exact bound: none of 32 past a limit puts P below 0.089 (95 %)
    assert 1 - 0.05 ** (1 / FIRST_BATCH) == pytest.approx(0.089, abs=5e-4)


def test_the_grid_puts_most_sizes_between_a_fifth_and_twice_the_median():
    coarse = coarse_sizes(310.0)
    assert 310 / 25 <= coarse[0] <= 2 * 310 / 25 and coarse[-1] >= 310 and len(coarse) == 5
    shares = np.array([[0, 0.1, 0.9, 1, 1], [0, 0, 0.4, 1, 1], [0, 0, 0.2, 1, 1]])
    m = medians(coarse, shares)
    assert coarse[1] < m[0] < coarse[2] and m[0] < m[1] < m[2] < coarse[3]
    fine = fine_sizes(m, 310.0)
    lo, hi = TRANSITION[0] * m[0], max(TRANSITION[1] * m[0], 1.25 * m[-1])
    assert len(fine) >= 10 and all(lo - 1 <= n <= hi + 1 for n in fine)
    # a class never reached within the top: the fine pass runs up to it
    assert fine_sizes(np.array([np.inf, np.inf]), 100.0)[-1] == 200


def test_the_model_picks_the_walkers_damping_and_its_closed_form(tmp_path):
    """The forcing is the synchrony model's for every model; the damping law is the model's,
    and the closed form eq. (S2) with that law: 'synchrony' (no walkers' damping) is eq. (S1)
    itself, 'synchrony_damped' the file's constant k."""
    bf = _north(tmp_path, crowds=4, t_end_s=10.0)
    by = critical_pedestrians_by_model(bf.mode(None), bf.synchrony)
    got = {}
    for model in ("synchrony", "synchrony_damped", "macdonald", "macdonald_absolute"):
        f = fragility_curves(bf, pedestrians=[20], model=model, epistemic=0)
        d = f.as_dict()
        assert d["model_key"] == model and model in d["model"] and model in f.format()
        got[model] = f.critical_pedestrians_theory
        assert d["walkers"]["damping"]["walker_model"] == (
            "macdonald" if model.startswith("macdonald") else "constant-k"
        )
    assert got["synchrony"] == pytest.approx(by["synchrony"], rel=1e-12)
    assert got["synchrony_damped"] == pytest.approx(by["synchrony_damped"], rel=1e-12)
    # the walkers' damping (k = 300 N s/m) lowers the crowd; Macdonald's laws move it apart
    assert got["synchrony_damped"] < got["synchrony"]
    assert got["macdonald"] != got["macdonald_absolute"]


@pytest.fixture(scope="module")
def adaptive(tmp_path_factory):
    """The adaptive grid on the north span, 32 crowds at most a size, 300 s, no input band."""
    return fragility_curves(_north(tmp_path_factory.mktemp("adaptive")), epistemic=0)


def test_the_adaptive_grid_resolves_the_transition_and_fits_it(adaptive):
    """Most sizes fall between 0.2 and 2 times the most demanding class's median, and each
    class's lognormal fit puts its median where the counts cross 1/2 (within the grid's
    spacing, 1.23 x), inside the closed form's factor 2 either way (the fragility of the
    synchrony model with the walkers' damping has its CL1 median at about 38 walkers, N* = 49)."""
    f = adaptive
    d = f.as_dict()
    m1 = f.fits[0].theta
    inside = [n for n in f.pedestrians if TRANSITION[0] * m1 <= n <= TRANSITION[1] * m1 * 1.3]
    assert len(inside) > len(f.pedestrians) / 2
    assert set(d["grid"]["fine"]) <= set(f.pedestrians) and d["trials"] == list(f.trials)
    for i, c in enumerate(d["classes"]):
        assert {"probability", "ci95", "exceedances", "lognormal"} <= set(c)
        lg = c["lognormal"]
        assert lg["theta_ci95"][0] <= lg["theta"] <= lg["theta_ci95"][1]
        assert lg["n_5pct"] < lg["n_50pct"] == lg["theta"]
        crossing = f.crossing(i)
        assert crossing is not None and abs(math.log(lg["theta"] / crossing)) < math.log(1.3)
        assert 0.5 < lg["theta"] / f.critical_pedestrians_theory < 2
    # a settled size stops at its first batch; an unsettled one runs every crowd
    assert set(f.trials) <= {16, 32, 48}  # coarse 16, fine 32 (the file's crowds), both
    assert np.nanmax(f.peaks) <= 1.05 * d["peak_cap_m_s2"] + 1.0
