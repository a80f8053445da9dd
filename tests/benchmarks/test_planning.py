"""The planner against closed forms: a cost model recovered from exact timings, a bias curve
exact at its anchors and of the right order beyond them, plans that are the optimum of their
own grid (checked by brute force) and that keep their promises."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from benchmarks.planning import (
    MARGIN,
    PATH_UNIT,
    BiasCurve,
    Cost,
    cost_from_runs,
    plan_in_budget,
    plan_to_target,
    step_grid,
)


@dataclass(frozen=True)
class _Timing:
    paths: int
    t_end: int
    dt: float
    save_every: float
    run_s: float


def _timing(cost: Cost, save_every: float, dt: float = 0.05) -> _Timing:
    return _Timing(1000, 100, dt, save_every, cost.seconds(1000, 100, dt, save_every))


def test_cost_from_runs_recovers_the_model():
    truth = Cost(step_s=2e-9, save_s=1.2e-7)  # a save of 60 steps
    got = cost_from_runs(_timing(truth, 1.0), _timing(truth, 5.0))
    assert got.step_s == pytest.approx(truth.step_s, rel=1e-9)
    assert got.save_s == pytest.approx(truth.save_s, rel=1e-9)
    assert got.save_in_steps == pytest.approx(60.0, rel=1e-9)


def test_cost_from_runs_clamps_a_noisy_negative_save_and_refuses_bad_pairs():
    # the sparse-save run came out slower (timing noise): the save is free, not negative
    a, b = _Timing(1000, 100, 0.05, 1.0, 1.0), _Timing(1000, 100, 0.05, 5.0, 1.1)
    assert cost_from_runs(a, b).save_s == 0.0
    with pytest.raises(ValueError):
        cost_from_runs(a, _Timing(1000, 100, 0.1, 5.0, 1.0))
    with pytest.raises(ValueError):
        cost_from_runs(a, a)


def test_bias_curve_exact_at_anchors_and_order_beyond():
    c = 1.1e-3
    steps = (0.05, 0.1, 0.2, 0.5)
    curve = BiasCurve(steps, tuple(-c * h * h for h in steps))  # second order, negative
    for h in steps:
        # at an anchor the log-log interpolation returns the value through log and exp: an ulp
        # of |log b| ~ 10 in the exponent, 2e-15 relative (5e-15 seen); rel = 1e-12 leaves room
        assert curve(h) == pytest.approx(c * h * h, rel=1e-12)
    # below the anchors the asymptotic order carries on: c h^2 exactly for a pure power law
    assert curve(1e-4) == pytest.approx(c * 1e-8, rel=1e-9)
    assert curve(0.15) == pytest.approx(c * 0.15**2, rel=1e-9)


def _brute_force_target(bias, sigma, cost, tol, t_end, save_every):
    best = None
    for h in step_grid(save_every):
        b = bias(h)
        if b >= tol:
            continue
        n = math.ceil((sigma * MARGIN / (tol - b)) ** 2 / PATH_UNIT) * PATH_UNIT
        t = cost.seconds(n, t_end, h, save_every)
        best = t if best is None else min(best, t)
    return best


def test_plan_to_target_is_the_grid_optimum_and_keeps_its_promise():
    def bias(h):
        return 1.2e-3 * h * h

    cost, sigma, tol = Cost(5e-9, 5e-8), 0.0265, 2e-4
    plan = plan_to_target(bias, sigma, cost, tol, 1000, 5.0)
    assert plan is not None
    assert plan.seconds == pytest.approx(_brute_force_target(bias, sigma, cost, tol, 1000, 5.0))
    assert plan.paths % PATH_UNIT == 0
    # the plan meets tol exactly in exact arithmetic at best; its few roundings are ~1e-15
    assert plan.bias + MARGIN * plan.half_width <= tol * (1 + 1e-12)
    assert 5.0 / plan.dt == pytest.approx(round(5.0 / plan.dt))  # whole steps a save


def test_dear_saves_push_the_plan_to_fewer_paths():
    # a save costs the same at any step, so when saves dominate a path's cost the plan buys
    # accuracy with shorter steps (less bias) rather than with paths
    def bias(h):
        return 1.2e-3 * h * h

    cheap = plan_to_target(bias, 0.0265, Cost(5e-9, 0.0), 2e-4, 1000, 5.0)
    dear = plan_to_target(bias, 0.0265, Cost(5e-9, 5e-9 * 500), 2e-4, 1000, 5.0)
    assert cheap is not None and dear is not None
    assert dear.dt < cheap.dt and dear.paths < cheap.paths


def test_plan_to_target_none_when_no_step_is_accurate_enough():
    assert plan_to_target(lambda h: 1.0, 0.02, Cost(1e-9, 0.0), 2e-4, 1000, 5.0) is None


def test_plan_in_budget_fits_and_is_the_most_accurate_on_the_grid():
    def bias(h):
        return 0.25 * h  # Euler-like: first order

    cost, sigma, budget = Cost(2e-8, 0.0), 0.0265, 10.0
    plan = plan_in_budget(bias, sigma, cost, budget, 1000, 5.0)
    assert plan is not None
    assert plan.seconds <= budget
    errs = []
    for h in step_grid(5.0):
        n = math.floor(budget / cost.seconds(1, 1000, h, 5.0) / PATH_UNIT) * PATH_UNIT
        if n >= PATH_UNIT:
            errs.append(bias(h) + sigma / math.sqrt(n))
    assert plan.err == pytest.approx(min(errs))
    # a budget that holds not one unit of paths has no plan
    assert plan_in_budget(bias, sigma, cost, 1e-9, 1000, 5.0) is None


def test_step_grid_whole_steps_within_bounds():
    hs = step_grid(5.0)
    assert hs.max() <= 0.5 and hs.min() >= 1e-5 * 0.99
    assert np.allclose(5.0 / hs, np.round(5.0 / hs))
    assert np.all(np.diff(hs) < 0)
