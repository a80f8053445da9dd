"""Sequential ensembles: the stopping rules on their own, and the runs they drive."""

import math

import numpy as np
import pytest
from scipy import stats

from sdesim import simulate
from sdesim.budget import ErrorBudget
from sdesim.driver.sequential import (
    decision_interval,
    make_rules,
    paths_to_decide,
    schedule,
    stop_reason,
)
from sdesim.estimators import GrowthRateEstimate
from tests.conditioning import EPS

ETA = 0.005
LIGHT = (ETA, 0.5, 0.1, 1.0, 0.1)  # a light-tailed point: the plain estimator's own


def _est(rate, se, groups=32, systematic=0.0, window=0.0):
    """An estimate whose budget is sampling, ``systematic`` of step and ``window``."""
    q = stats.t.ppf(0.975, groups - 1)
    budget = ErrorBudget(q * se, window=window, step=systematic)
    est = GrowthRateEstimate(rate, (0.0, 0.0), se, "plain", groups, (500.0, 1000.0), budget)
    return est.with_budget(budget)


def test_schedule_doubles_and_ends_on_the_budget():
    assert schedule(4096, 4096) == [4096]
    assert schedule(100, 1000) == [100, 200, 400, 800, 1000]


def test_decision_interval_is_bonferroni_over_the_looks():
    est = _est(1e-3, 1e-4, groups=8)
    lo, hi = decision_interval(est, looks=5)
    q = stats.t.ppf(1 - 0.05 / 10, 7)
    assert hi - 1e-3 == pytest.approx(q * 1e-4) and lo == pytest.approx(1e-3 - q * 1e-4)
    # one look is the ordinary 95% interval
    assert decision_interval(est, looks=1) == pytest.approx(est.ci95)


def test_stop_reasons():
    (rule,) = make_rules(1, 1000, 1e-4, False, None, None)
    assert rule.max_paths == 64_000
    assert stop_reason(_est(0.0, 4e-5), rule, 7) == "target_halfwidth"
    assert stop_reason(_est(0.0, 6e-5), rule, 7) is None  # half-width 1.2e-4: go on
    # a step bias wider than the target: paths cannot help
    assert stop_reason(_est(0.0, 6e-5, systematic=2e-4), rule, 7, fixed=2e-4) == "systematic"
    # a step part that paths could still outgrow does not stop the run
    assert stop_reason(_est(0.0, 6e-5, systematic=2e-4), rule, 7) is None
    # the window's transient beyond the target: paths cannot help, a longer t_end may
    assert stop_reason(_est(0.0, 6e-5, window=1.1e-4), rule, 7) == "window"
    assert stop_reason(_est(0.0, 6e-5, window=0.9e-4), rule, 7) is None  # the contrary
    (decide,) = make_rules(1, 1000, None, True, 8000, None)
    assert stop_reason(_est(1e-3, 1e-4), decide, 4) == "decided"
    assert stop_reason(_est(1e-4, 1e-4), decide, 4) is None
    # a rate within its window's transient: no number of paths settles its sign
    assert stop_reason(_est(1e-4, 1e-5, window=2e-4), decide, 4) == "window"
    assert stop_reason(_est(3e-4, 1e-4, window=2e-4), decide, 4) is None  # the contrary
    (fixed,) = make_rules(1, 1000, None, False, None, None)
    assert stop_reason(_est(1e-4, 1e-4), fixed, 1) == "paths"


def test_paths_to_decide_extrapolates_the_standard_error():
    est = _est(1e-4, 1e-4)
    need = paths_to_decide(est, 1000, looks=1)
    q = stats.t.ppf(0.975, 31)
    assert need == pytest.approx(1000 * q**2)
    assert paths_to_decide(_est(1e-4, 1e-4, systematic=2e-4), 1000, 1) is None


def test_targets_per_point_are_checked():
    with pytest.raises(ValueError, match="2 values for 3 points"):
        make_rules(3, 100, [1e-3, 1e-3], False, None, None)


@pytest.fixture
def no_window_part(monkeypatch):
    """The paths' bookkeeping alone: the window's part held at zero, so that a short run's
    transient does not stop the looks (its own rule is tested above and in test_api)."""
    import sdesim.budget

    monkeypatch.setattr(sdesim.budget, "window_part", lambda drifts, t: (0.0, "held at 0"))


def _reordered(log_mean_q: np.ndarray, paths: int) -> float:
    """How far log E[Q] of the same paths may move when only their summation order changes
    (other block sizes, blocks merged into their batch across looks): a sum of positive terms,
    so the total's relative error is bounded by the roundings on any one term's way into it.
    Here at most 20 (7 levels of a 128-path block's pairwise tree, 4 log-domain merges into a
    batch, 7 in numpy's sum of the 32 batches, exp, log and two shifts), each within eps
    relative or half an ulp of the log sums (|log sum Q| <= |log E[Q]| + log paths); two runs
    each carry theirs: 8e-14 here, against 7e-15 and 4e-15 seen on AVX2 (the former fixed
    1e-14 left 1.4x)."""
    ulp = float(np.spacing(np.max(np.abs(log_mean_q)) + math.log(paths)))
    return 2 * 20 * (EPS + ulp)


def test_a_grown_run_is_the_fixed_run_of_its_final_paths(no_window_part):
    # growing 256 -> 512 -> 1024 paths simulates the paths of one run of 1024 (its batches keep
    # the first look's block size, so only the summation order and the interval differ)
    kw = dict(t_end=200.0, estimator="plain", progress=False)
    grown = simulate(*LIGHT, paths=256, target_halfwidth=5e-5, max_paths=1024, **kw)
    assert grown.paths == 1024 and grown.looks == 3 and grown.stopped_because == "max_paths"
    fixed = simulate(*LIGHT, paths=1024, **kw)
    # the rate: the slope of curves within _reordered (~1e-13) over a 100-long window, 3 / 100 of
    # that (tests/conditioning.py), 1.5e-13 relative at most; rel = 1e-12 leaves room
    assert grown.growth_rate == pytest.approx(fixed.growth_rate, rel=1e-12, abs=0)
    atol = _reordered(fixed.log_mean_q, 1024)
    np.testing.assert_allclose(grown.log_mean_q, fixed.log_mean_q, rtol=0, atol=atol)


def test_a_run_grows_from_a_partial_block(no_window_part):
    # 1000 paths are 31.25 blocks of 32: the looks at 2000 and 4000 still add each path once
    kw = dict(t_end=100.0, estimator="plain", progress=False)
    grown = simulate(*LIGHT, paths=1000, target_halfwidth=5e-5, max_paths=4000, **kw)
    assert grown.paths == 4000 and grown.looks == 3
    fixed = simulate(*LIGHT, paths=4000, **kw)
    atol = _reordered(fixed.log_mean_q, 4000)
    np.testing.assert_allclose(grown.log_mean_q, fixed.log_mean_q, rtol=0, atol=atol)


def test_a_grown_cloning_run_adds_whole_groups(no_window_part):
    kw = dict(t_end=200.0, estimator="robust", progress=False)
    # 400 paths are 5 groups of 64 + 16 (population_layout keeps populations of 16); a target
    # five times the step's part (8e-6 here: dt stays, STEP_SHARE) and far below the
    # sampling part
    r = simulate(*LIGHT, paths=400, target_halfwidth=5e-5, max_paths=1600, **kw)
    assert r.estimate.groups == 20 and r.paths == 1600 and r.looks == 3
    fixed = simulate(*LIGHT, paths=1600, replicas=20, **kw)
    # exact by construction: whole populations, each the same operations on the same paths,
    # combined in the same order
    assert r.growth_rate == fixed.growth_rate


def test_target_is_reached_and_the_rate_reported_with_its_paths():
    r = simulate(*LIGHT, paths=256, target_halfwidth=1e-4, progress=False)
    assert r.stopped_because == "target_halfwidth" and r.half_width <= 1e-4
    assert r.paths > 256 and math.log2(r.paths / 256).is_integer()


def test_decide_reports_the_paths_a_decision_would_need():
    # a rate of 1e-4 at half-widths of ~1e-3: not decidable with 4x the paths
    r = simulate(
        ETA, 0.5, 0.1, 1.0, 0.5, paths=256, t_end=200.0, decide=True, max_paths=1024, progress=False
    )
    d = r.decision
    assert r.stopped_because == "max_paths" and d["verdict"] == "undecided"
    assert d["looks_planned"] == 3 and d["level"] == pytest.approx(1 - 0.05 / 3)
    assert d["paths_needed"] is None or d["paths_needed"] > 1024
    lo, hi = d["interval"]
    assert lo < r.ci95[0] and hi > r.ci95[1]  # wider than the 95% interval: it spends alpha


def test_decide_stops_at_the_first_settling_look():
    r = simulate(*LIGHT, paths=256, decide=True, progress=False)
    assert r.stopped_because == "decided" and r.looks == 1
    assert r.decision["verdict"] == "unstable" and np.isfinite(r.decision["level"])
