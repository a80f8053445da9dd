"""The fragility curves' inputs (analytic.bridge.fragility): the exact binomial interval
against SciPy's own, the crowds drawn walker by walker, and the file's table read and checked."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

import sdesim
from analytic import ParameterError
from analytic.bridge import read_bridge_file
from analytic.bridge.fragility import clopper_pearson, comfort_limits, draw_crowds, read_fragility

NORTH = Path(sdesim.__file__).parent / "examples" / "bridges" / "millennium_north.toml"


@pytest.mark.parametrize("k,n", [(0, 256), (1, 256), (37, 256), (128, 256), (255, 256), (16, 16)])
def test_clopper_pearson_is_scipys_exact_interval(k, n):
    ref = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="exact")
    assert clopper_pearson(k, n) == pytest.approx((ref.low, ref.high), abs=1e-12)


def test_the_interval_covers_at_least_95_in_100():
    # exact: the coverage of a true p = 0.1 with 64 trials, summed over every outcome
    n, p = 64, 0.1
    cover = sum(
        stats.binom.pmf(k, n, p)
        for k in range(n + 1)
        if clopper_pearson(k, n)[0] <= p <= clopper_pearson(k, n)[1]
    )
    assert cover >= 0.95
    with pytest.raises(ParameterError, match="k"):
        clopper_pearson(5, 4)


def test_the_limits_are_the_comfort_classes_with_a_source():
    limits = comfort_limits()
    assert [lim for _, lim, _ in limits] == [0.10, 0.30, 0.80]
    assert all("Setra" in src for _, _, src in limits)


def test_the_table_is_read_with_its_defaults_listed():
    bf = read_bridge_file(NORTH)
    f = read_fragility(bf)
    assert (f.crowds, f.t_end_s, f.G_n, f.C_per_m_s) == (256, 300.0, 30.0, 16.0)
    assert f.sources["fragility.position"].startswith("UNSOURCED")
    # a file without [synchrony]: G from the crowd's alpha, the walkers' gait for the law
    data = {k: v for k, v in bf.data.items() if k != "synchrony"}
    from analytic.bridge.reader import bridge_file_from_dict

    g = read_fragility(bridge_file_from_dict(data))
    assert g.G_n == pytest.approx(0.04 * 76.9 * 9.80665)
    assert g.mean_rad_s == pytest.approx(2 * math.pi * 0.9)
    assert "fragility.C_per_m_s" in g.sources
    with pytest.raises(ParameterError, match="fragility.crowds"):
        read_fragility(bridge_file_from_dict({**bf.data, "fragility": {"crowds": 1}}))


def test_a_crowd_is_drawn_walker_by_walker():
    bf = read_bridge_file(NORTH)
    b, inp = bf.modes[0], replace(read_fragility(bf), crowds=400)
    c = draw_crowds(b, inp, 50, np.random.default_rng(1))
    # the synchrony gain is Strogatz et al.'s on average: sum phi^2 / p = N
    gain = (c.force_n * c.coupling_per_m_s).sum(axis=1) / (30.0 * 16.0)
    assert gain.mean() == pytest.approx(50, rel=0.02)
    # constant k: the damping is the structure's less k sum phi^2, no added mass
    B = 2 * b.damping_ratio * b.model.omega * b.modal_mass_kg
    assert c.damping_n_s_m == pytest.approx(B - 300.0 * (c.phi**2).sum(axis=1))
    assert np.all(c.mass_kg == b.modal_mass_kg)
    # one pace per walker: Omega_i and the gait are the same standard normal draw
    r = stats.pearsonr(c.natural_rad_s.ravel(), c.gait_hz.ravel())[0]
    assert r == pytest.approx(1.0, abs=1e-12)
    assert c.gait_hz.std() == pytest.approx(0.065, rel=0.05)  # each law keeps its own spread
    m = replace(b, walker_model="macdonald")
    cm = draw_crowds(m, inp, 50, np.random.default_rng(1))
    assert np.all(cm.mass_kg != b.modal_mass_kg) and np.all(cm.omega_rad_s > b.model.omega)


def test_a_mode_without_a_known_shape_is_refused():
    bf = read_bridge_file(NORTH)
    other = replace(bf, modes=(replace(bf.modes[0], shape=None),))
    with pytest.raises(ParameterError, match=r"modes\[0\]\.shape"):
        read_fragility(other)


@pytest.mark.parametrize(
    "key,value,match",
    [
        ("G_n", 10**400, "too large for a float"),
        ("G_n", -1.0, "outside the allowed range"),
        ("alpha_rad", "pi", "is not a number"),
        ("alpha_rad", 4.0, "outside the allowed range"),
        ("gamma", 10**400, "too large for a float"),
        ("pedestrian_k_sd_n_s_m", 10**400, "too large for a float"),
        ("seed", 10**400, "too large for a float"),
    ],
)
def test_the_synchrony_law_without_a_synchrony_table_is_checked(key, value, match):
    from analytic.bridge.reader import bridge_file_from_dict

    data = {k: v for k, v in read_bridge_file(NORTH).data.items() if k != "synchrony"}
    bf = bridge_file_from_dict({**data, "fragility": {**data["fragility"], key: value}})
    with pytest.raises(ParameterError, match=f"fragility.{key} = .*{match}") as err:
        read_fragility(bf)
    assert "\n" not in str(err.value) and len(str(err.value)) < 300


@pytest.mark.parametrize(
    "model, law, kappa, k",
    [
        ("arup", "constant-k", 0.0, 300.0),
        ("combined", "constant-k", 0.0, 300.0),
        ("synchrony_damped", "constant-k", 0.0, 300.0),
        ("synchrony", "constant-k", 0.0, 0.0),
        ("macdonald", "macdonald", 0.0, 300.0),
        ("macdonald_relative", "macdonald", 0.0, 300.0),
        ("macdonald_absolute", "macdonald", 1.0, 300.0),
    ],
)
def test_each_model_names_the_walkers_damping_law(model, law, kappa, k):
    from analytic.bridge.fragility import fragility_model
    from analytic.bridge.models import synchrony_damped_critical_pedestrians

    bf = read_bridge_file(NORTH)
    b, inp = fragility_model(bf.modes[0], replace(read_fragility(bf), k_sd_n_s_m=20.0), model)
    assert (b.walker_model, b.walkers.absolute_share, b.pedestrian_k) == (law, kappa, k)
    assert inp.k_sd_n_s_m == (0.0 if model == "synchrony" else 20.0)
    # everything else is the file's mode
    assert (b.modal_mass_kg, b.damping_ratio) == (
        bf.modes[0].modal_mass_kg,
        bf.modes[0].damping_ratio,
    )
    n = synchrony_damped_critical_pedestrians(b.crowd_mode(), inp)
    assert 10 < n < 400


def test_an_unknown_model_is_refused():
    from analytic.bridge.fragility import fragility_model

    bf = read_bridge_file(NORTH)
    with pytest.raises(ParameterError, match="model = 'hof'"):
        fragility_model(bf.modes[0], read_fragility(bf), "hof")


def test_the_input_samples_fill_each_range_once_per_stratum():
    from analytic.bridge.fragility import NOT_SAMPLED, input_samples
    from analytic.bridge.sensitivity import input_ranges

    bf = read_bridge_file(NORTH)
    keys, values, files = input_samples(bf, None, 8, seed=0)
    ranges = {r.key: r for r in input_ranges(bf)}
    assert "modes[0].damping_ratio" in keys and "crowd.pedestrian_k_n_s_m" in keys
    assert not set(NOT_SAMPLED) & set(keys) and values.shape == (8, len(keys)) == (
        len(files),
        len(keys),
    )
    for j, key in enumerate(keys):
        lo, hi = ranges[key].low, ranges[key].high
        # a Latin hypercube: one draw in each eighth of the range
        strata = np.floor((values[:, j] - lo) / (hi - lo) * 8).astype(int)
        assert sorted(strata) == list(range(8)), key
    i = keys.index("modes[0].damping_ratio")
    assert [f.modes[0].damping_ratio for f in files] == pytest.approx(values[:, i])
    again = input_samples(bf, None, 8, seed=0)[1]
    np.testing.assert_array_equal(values, again)
