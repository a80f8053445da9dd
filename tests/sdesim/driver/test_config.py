"""The run's settings: one validated, frozen object; runs that cannot be done are refused."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from analytic._validate import ParameterError
from sdesim import schemes
from sdesim.driver import EnsembleConfig, make_config
from sdesim.driver.config import MAX_PATH_STEPS, planned_bytes
from sdesim.driver.points import check_points, eq8_points
from sdesim.driver.programs import ProgramSpec

POINT = eq8_points(np.array([[0.005, 0.5, 0.1, 1.0, 0.5]]))
KW = dict(
    paths=4096,
    t_end=1000.0,
    dt=0.05,
    scheme="default",
    noise="auto",
    estimator="auto",
    dtype="float64",
    save_every=1.0,
    chunk=4096,
    replicas=16,
    x0=(1.0, 0.0),
    window=None,
    devices=(),
)


def test_config_is_frozen_and_realises_the_grid():
    cfg = make_config(POINT, **{**KW, "t_end": 10.3, "save_every": 0.52})
    assert isinstance(cfg, EnsembleConfig)
    g = cfg.grid
    assert g.steps_per_save == 10 and g.save_every == pytest.approx(0.5)
    assert g.n_save == 21 and g.t_end == pytest.approx(10.5)
    assert g.times.shape == (22,) and g.steps == 210
    for record, name in ((cfg, "grid"), (g, "dt"), (cfg.sampling, "paths"), (cfg.method, "noise")):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(record, name, 3)
    d = cfg.as_dict()
    assert d["devices"] == 0 and d["t_end"] == pytest.approx(10.5) and d["scheme"] == "default"


def test_the_records_derive_their_grids_and_keep_what_was_asked():
    cfg = make_config(POINT, **{**KW, "t_end": 10.3, "save_every": 0.52})
    g = cfg.grid
    half = g.finer(0.5)  # the dt halving of a run to a precision: the same save grid
    assert (half.dt, half.steps_per_save, half.n_save) == (0.025, 20, 21)
    assert half.save_every == g.save_every and g.longer().t_end == 2 * g.t_end
    sch = schemes.strang  # a Scheme itself is kept, and named by its variant
    m = make_config(POINT, **{**KW, "scheme": sch, "noise": "gaussian"}).method
    assert m.scheme is sch and m.scheme_name == "strang"
    # the chunk program holds the grid itself: no second copy of the step
    names = {f.name for f in dataclasses.fields(ProgramSpec)}
    assert "grid" in names and not names & {"dt", "steps_per_save", "n_save"}


def test_a_coarse_step_is_named_before_the_save_interval_it_exceeds():
    # dt = 2 > save_every = 1 (the default) too: the step's own limit is the message
    with pytest.raises(ParameterError, match="dt = 2 is too coarse to resolve"):
        make_config(POINT, **{**KW, "dt": 2.0})


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (dict(noise="pink"), "noise = 'pink' is not allowed"),
        (dict(scheme="rk4"), "scheme = 'rk4' is not allowed"),
        (dict(paths=10, estimator="robust"), "paths >= 10 \\* replicas = 160"),
        (dict(x0=(0.0, 0.0)), r"x0 = \(0, 0\): the zero solution"),
        (dict(window=(999.5, 1000.0)), "window"),
        (dict(save_every=0.01), "save_every = 0.01 is outside"),
    ],
)
def test_bad_settings_name_the_parameter(change, match):
    with pytest.raises(ParameterError, match=match):
        make_config(POINT, **{**KW, **change})


def test_a_run_of_too_many_steps_is_refused_before_compiling():
    # dt = 1e-9 over t_end = 10: 1e10 steps a path; at 4096 paths 4e13 path-steps
    with pytest.raises(
        ParameterError, match=r"dt = 1e-09 .* 4\.1e\+13 path-steps .* extrapolation"
    ):
        make_config(POINT, **{**KW, "dt": 1e-9, "t_end": 10.0})
    assert MAX_PATH_STEPS >= 1e12


def test_a_save_grid_too_large_for_memory_is_refused():
    # 1e8 save points of 32 batches x 3 statistics: ~1e11 bytes of accumulators
    cfg_kw = {**KW, "paths": 2, "estimator": "plain", "t_end": 1e7, "save_every": 0.1, "dt": 0.1}
    with pytest.raises(ParameterError, match="save_every = 0.1 over t_end = 1e\\+07 .* GB"):
        make_config(POINT, **cfg_kw)


def test_planned_memory_grows_with_the_save_grid_and_the_points():
    a = make_config(POINT, **KW)
    assert planned_bytes(a, 1) < planned_bytes(a, 10)
    b = make_config(POINT, **{**KW, "t_end": 4000.0})
    assert planned_bytes(b, 1) > planned_bytes(a, 1)


def test_points_in_every_form():
    pts = check_points(
        [{"eta": 0.0, "omega": 1, "b": 0.2, "Omega": 1, "gamma": 0}, (0, 1, 0, 1, 1)]
    )
    np.testing.assert_array_equal(pts, [[0, 1, 0.2, 1, 0], [0, 1, 0, 1, 1]])
    with pytest.raises(ParameterError, match="points\\[0\\] lacks gamma"):
        check_points([{"eta": 0.0, "omega": 1, "b": 0.2, "Omega": 1}])
    with pytest.raises(ParameterError, match="has 4 values"):
        check_points([(0, 1, 0, 1)])
