"""Ensemble driver: validation, chunk invariance, precision, forced runs, reference rates."""

from __future__ import annotations

import numpy as np
import pytest

from analytic._validate import ParameterError
from sdesim import (
    SimulationOverflowError,
    forced_response,
    lateral_displacement_mm,
    scheme_growth_rate,
    simulate,
    simulate_batch,
)

ETA = 0.005
# Hierarchy values, docs/hierarchy.md (eta = 0.005, Omega = 1; n = 15 and 30 agree to 6 digits)
TABLE = {
    (0.0, 0.5, 0.1): 0.019994,
    (0.1, 0.5, 0.1): 0.017616,
    (0.5, 0.5, 0.1): -0.000171,
    (1.0, 1.0, 0.3): 0.005775,
}


def hierarchy_rate(gamma: float, omega: float, b: float) -> float:
    """The analytic package's rate when it exists, else the table above."""
    try:
        from analytic import growth_rate  # type: ignore[attr-defined]
    except ImportError:
        return TABLE[(gamma, omega, b)]
    return float(growth_rate(ETA, omega, b, 1.0, gamma).growth_rate)


QUICK = dict(progress=False, t_end=20.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(paths=1), "paths = 1"),
        (dict(t_end=0.0), "t_end = 0"),
        (dict(t_end=0.04), "dt = 0.05 is outside"),
        (dict(dt=1.0), "dt = 1 is too coarse .* <= 0.5"),
        (dict(scheme="rk4"), "scheme = 'rk4'"),
        (dict(estimator="median"), "estimator = 'median'"),
        (dict(dtype="float16"), "dtype = 'float16'"),
        (dict(forced=True), "eps3 = None"),
        (dict(window=(15.0, 15.5)), "window"),
        (dict(paths=20, estimator="robust", replicas=16), "replicas = 16"),
        (dict(paths=19, estimator="robust"), "paths = 19 is too few for replicas = 2"),
        (dict(target_halfwidth=0.0), "target_halfwidth = 0"),
        (dict(target_halfwidth=1e-3, max_paths=10), "max_paths = 10"),
        (dict(max_seconds=5.0), "give target_halfwidth or decide"),
        (dict(forced=True, eps3=1.0, decide=True), "fixed ensemble"),
    ],
)
def test_bad_input_is_a_parameter_error(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        simulate(ETA, 0.5, 0.1, 1.0, 0.5, **{**QUICK, **kwargs})


def test_bad_parameter_names_itself():
    with pytest.raises(ParameterError, match=r"gamma = -1.0 is outside .* \[0, inf\)"):
        simulate(ETA, 0.5, 0.1, 1.0, -1.0, **QUICK)
    with pytest.raises(ParameterError, match="Omega"):
        simulate(ETA, 0.5, 0.1, float("nan"), 0.5, **QUICK)


@pytest.mark.parametrize("estimator", ["plain", "robust"])
def test_chunk_size_does_not_change_the_result(estimator):
    kw = dict(paths=4096, t_end=20.0, estimator=estimator, seed=3, progress=False)
    a = simulate(ETA, 1.0, 0.3, 1.0, 1.0, chunk=512, **kw)
    b = simulate(ETA, 1.0, 0.3, 1.0, 1.0, chunk=4096, **kw)
    # exact by construction: the same paths by the same operations, and the sums over paths
    # are pairwise adds in a fixed order whatever the chunk (sdesim.driver.programs)
    np.testing.assert_array_equal(a.log_mean_q, b.log_mean_q)
    np.testing.assert_array_equal(a.group_log_mean_q, b.group_log_mean_q)
    assert a.growth_rate == b.growth_rate and a.ci95 == b.ci95


def test_batch_of_points_matches_single_runs():
    pts = [(ETA, 0.5, 0.1, 1.0, 0.5), (ETA, 1.0, 0.3, 1.0, 1.0), (ETA, 0.8, 0.2, 1.2, 0.3)]
    batch = simulate_batch(pts, paths=256, estimator="plain", **QUICK)
    one = simulate(*pts[1], paths=256, estimator="plain", **QUICK)
    # equal bit for bit by construction (a point's paths and fixed-order sums do not see the
    # other points; 0 seen), so any tolerance holds; rtol = 1e-12 merely tolerates less
    np.testing.assert_allclose(batch[1].log_mean_q, one.log_mean_q, rtol=1e-12)
    assert [r.params["omega"] for r in batch] == [0.5, 1.0, 0.8]


@pytest.mark.parametrize(
    ("estimator", "extra"),
    [("plain", {}), ("robust", {}), ("plain", dict(target_halfwidth=3e-3, max_paths=2560))],
)
def test_points_with_their_own_seeds_are_independent_single_runs(estimator, extra):
    # replications as one batch: point k with seed s_k is, bit for bit, the run of that point
    # alone with seed s_k (and a sequential rule grows each replication on its own): exact by
    # construction, the same per-path operations and fixed-order sums
    p = (ETA, 0.5, 0.1, 1.0, 0.5)
    kw = dict(paths=640, t_end=40.0, estimator=estimator, progress=False, **extra)
    batch = simulate_batch([p] * 3, seed=[5, 6, 7], **kw)
    for k, r in enumerate(batch):
        one = simulate(*p, seed=5 + k, **kw)
        assert r.seed == 5 + k and r.paths == one.paths
        np.testing.assert_array_equal(r.log_mean_q, one.log_mean_q)
        assert r.ci95 == one.ci95
    assert batch[0].growth_rate != batch[1].growth_rate  # independent paths


def test_float32_unstable_run_of_1e4_time_units_stays_finite():
    # Lambda = 0.02 here: E[Q(1e4)] ~ exp(200) overflows float32 (exp(88)) and float64 is only
    # saved by the renormalisation and the log-scale.
    r = simulate(
        ETA,
        0.5,
        0.1,
        1.0,
        0.0,
        paths=64,
        t_end=1e4,
        dtype="float32",
        estimator="plain",
        progress=False,
    )
    assert np.all(np.isfinite(r.log_mean_q)) and r.log_mean_q[-1] > 150
    assert r.dtype == "float32" and r.stable is False
    # float32 rounding over 2e5 steps: still the gamma = 0 Floquet rate to 1e-4
    assert abs(r.growth_rate - hierarchy_rate(0.0, 0.5, 0.1)) < 1e-4


def test_forced_response_finite_and_growing_at_an_unstable_point():
    fr = forced_response(ETA, 0.5, 0.1, 1.0, 0.1, eps3=0.01, paths=256, t_end=300.0, progress=False)
    assert np.all(np.isfinite(fr.rms_theta))
    late = fr.times >= 150
    slope = np.polyfit(fr.times[late], 2 * np.log(fr.rms_theta[late]), 1)[0]
    assert slope > 0.5 * hierarchy_rate(0.1, 0.5, 0.1)
    mm = fr.displacement_mm(2.0)
    np.testing.assert_allclose(mm, 2000.0 * fr.rms_theta)


def test_forced_response_bounded_at_a_stable_point():
    fr = forced_response(
        ETA, 1.5, 0.05, 1.0, 0.5, eps3=0.01, paths=256, t_end=300.0, progress=False
    )
    assert np.all(np.isfinite(fr.rms_theta)) and fr.rms_theta[-1] < 1.0


def test_forced_overflow_is_a_clear_error():
    with pytest.raises(SimulationOverflowError, match="overflowed at t = "):
        forced_response(
            ETA, 0.5, 0.1, 1.0, 0.0, eps3=0.01, paths=8, t_end=1e4, dtype="float32", progress=False
        )


def test_simulate_forced_attaches_the_response():
    r = simulate(
        ETA, 0.5, 0.1, 1.0, 0.5, paths=128, forced=True, eps3=0.02, estimator="plain", **QUICK
    )
    assert r.forced is not None and r.forced.rms_theta.shape == r.times.shape


def test_lateral_displacement_mm():
    np.testing.assert_allclose(lateral_displacement_mm([0.001, -0.002], 3.0), [3.0, -6.0])
    with pytest.raises(ParameterError, match="l1_sin_theta0"):
        lateral_displacement_mm(0.1, -1.0)


def test_tail_bias_plain_underestimates_and_robust_does_not():
    # Strong path-to-path variation (gamma = 1, b = 0.6 at omega = Omega): with 256 paths over
    # T = 1000 the plain mean follows the largest sampled paths, its slope falls far below the
    # rate and even its jackknife interval misses it; the diagnostic flags it and the cloning
    # estimator recovers the scheme's exact rate (sdesim.discrete) within its interval.
    p = (ETA, 1.0, 0.6, 1.0, 1.0)
    exact = scheme_growth_rate("default", *p, 0.05)
    plain = simulate(*p, paths=256, t_end=1000.0, estimator="plain", seed=1, progress=False)
    assert plain.ci95[1] < exact  # the documented failure
    auto = simulate(*p, paths=4096, t_end=200.0, estimator="auto", seed=1, progress=False)
    assert auto.estimator == "robust" and "effective sample size" in auto.estimator_reason
    assert auto.ci95[0] < exact < auto.ci95[1]


@pytest.mark.slow
def test_reference_points_default_scheme():
    # The acceptance check of issue 3: default scheme, dt = 0.05, 4096 paths, T = 1000, the four
    # reference points in one compiled program; the analytic rate (Floquet at gamma = 0, the
    # checked hierarchy otherwise) must lie inside each 95% interval, which must be narrower
    # than 1e-3.  At gamma = 0 the paths differ only by phi, the interval is ~1e-8 wide, and it
    # holds the exact rate only because the step is fourth order there and the fit removes the
    # Floquet oscillation of log E[Q] (harmonic regressors) and adds the residual drift.
    pts = [(ETA, om, b, 1.0, g) for (g, om, b) in TABLE]
    res = simulate_batch(pts, paths=4096, t_end=1000.0, dt=0.05, progress=False)
    for (g, om, b), r in zip(TABLE, res, strict=True):
        ref = hierarchy_rate(g, om, b)
        assert r.ci95[0] < ref < r.ci95[1], (g, r.estimator, r.growth_rate, r.ci95, ref)
        assert r.half_width < 1e-3
        if g > 0:
            # and the scheme's own exact discrete rate, which differs by its bias (< 3e-5)
            exact = scheme_growth_rate("default", ETA, om, b, 1.0, g, 0.05)
            assert r.ci95[0] < exact < r.ci95[1]


def test_euler_ensemble_bias_is_omega_squared_h_against_the_hierarchy():
    # The ensemble sees Euler-Maruyama's spurious energy growth: at h = 0.05 and 0.025 its rate
    # sits near hierarchy + omega^2 h, and matches the scheme's exact discrete rate within the
    # interval (sdesim.discrete), whose bias over omega^2 h is tested to 3 % in test_discrete.
    p = (ETA, 0.5, 0.1, 1.0, 0.5)
    ref = hierarchy_rate(0.5, 0.5, 0.1)
    for h in (0.05, 0.025):
        r = simulate(
            *p,
            paths=2048,
            t_end=600.0,
            dt=h,
            scheme="euler",
            estimator="plain",
            seed=7,
            progress=False,
        )
        exact = scheme_growth_rate("euler", *p, h)
        assert r.ci95[0] < exact < r.ci95[1], (h, r.ci95, exact)
        assert r.ci95[0] - ref < 0.5**2 * h < r.ci95[1] - ref + 0.05 * 0.5**2 * h


def test_result_carries_its_settings_and_the_variant_that_ran():
    pts = [(ETA, 0.5, 0.1, 1.0, 0.5), (ETA, 0.5, 0.1, 1.0, 0.0)]
    a, b = simulate_batch(pts, paths=64, estimator="plain", seed=4, **QUICK)
    assert a.config is b.config and a.config.sampling.paths == 64 and a.paths == 64
    assert a.seed == 4
    assert (a.scheme, a.variant, a.noise) == ("default", "strang-3pt", "three-point")
    assert (b.scheme, b.variant, b.noise) == ("default", "yoshida4", "none")
    assert a.path_steps > 0 and a.runtime_s > a.compile_s >= 0.0
    assert a.path_steps_per_s > 0


def test_gaussian_noise_runs_the_strang_variant_at_its_exact_rate():
    # noise='gaussian': two normals and a cos per step (the variant for strong-order work); its
    # ensemble must hold its own exact discrete rate, as the three-point default does.
    p = (ETA, 1.0, 0.3, 1.0, 1.0)
    r = simulate(
        *p, paths=2048, t_end=400.0, noise="gaussian", estimator="plain", seed=2, progress=False
    )
    assert (r.variant, r.noise) == ("strang", "gaussian")
    exact = scheme_growth_rate("strang", *p, 0.05)
    assert r.ci95[0] < exact < r.ci95[1], (r.ci95, exact)


def test_three_point_ensemble_holds_its_exact_discrete_rate_at_gamma_2():
    # gamma = 2: the largest turn of the rotor per step (gamma a sqrt(h) = 0.77 rad), near the
    # stability boundary; the interval must hold the three-point scheme's own exact rate
    # (sdesim.discrete with the three-point characteristic function).
    p = (ETA, 1.0, 0.2, 1.0, 2.0)
    r = simulate(*p, paths=4096, t_end=600.0, seed=2, progress=False)
    exact = scheme_growth_rate("default", *p, 0.05)
    assert r.ci95[0] < exact < r.ci95[1], (r.estimator, r.ci95, exact)


def test_noise_must_suit_the_scheme():
    with pytest.raises(ParameterError, match="noise = 'gaussian' is not allowed with scheme"):
        simulate(ETA, 0.5, 0.1, 1.0, 0.5, scheme="strang-3pt", noise="gaussian", **QUICK)
