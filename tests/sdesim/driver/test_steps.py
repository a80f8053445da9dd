"""The step's part of the budget: Richardson on a closed form, the part against the analytic
half (the hierarchy, not the step code), the run that refines its step for a target, and the
run that grows its time where the window's transient holds it."""

from __future__ import annotations

import numpy as np
import pytest

from analytic import growth_rate, read_family
from sdesim import simulate
from sdesim.discrete import scheme_growth_rate, system_scheme_growth_rate
from sdesim.driver.api import STEP_SHARE
from sdesim.driver.steps import HALVINGS, richardson_bias

H = 0.05


@pytest.mark.parametrize("order", [1.0, 2.0, 4.0])
def test_richardson_is_the_bias_of_a_power_of_the_step(order):
    limit, c = -1e-3, 0.7
    rates = np.array([[limit + c * (f * H) ** order] for f in HALVINGS])
    assert richardson_bias(rates, order)[0] == pytest.approx(c * H**order, rel=1e-9)
    # a next-order term the first pair cannot see is covered by the margin
    rates = rates + np.array([[3.0 * (f * H) ** (order + 1)] for f in HALVINGS])
    assert richardson_bias(rates, order)[0] >= abs(rates[0, 0] - limit)


def test_the_step_part_covers_the_bias_against_the_hierarchy():
    point = (0.005, 0.5, 0.1, 1.0, 0.5)
    r = simulate(*point, paths=256, t_end=200.0, progress=False)
    bias = abs(scheme_growth_rate("default", *point, H) - growth_rate(*point).growth_rate)
    step = r.estimate.budget.step
    assert bias <= step <= 3 * bias, (bias, step)
    assert "discrete rates" in r.estimate.budget.how["step"]


def test_the_step_part_of_the_coupled_example_covers_its_default_steps_bias():
    """The coupled oscillators at (Omega 1.7, r 1, gamma 0.1): the default step's bias is
    -1.1e-4 against the hierarchy, where the window's sampling part at 4096 paths is 1.3e-5."""
    from importlib.resources import files

    family = read_family(files("sdesim") / "examples" / "systems" / "coupled_oscillators.toml")
    system = family.system(Omega=1.7, r=1.0, gamma=0.1)
    bias = abs(system_scheme_growth_rate(system, H) - growth_rate(system).growth_rate)
    assert bias > 5e-5  # the contrary: a bias no sampling interval of this size holds
    from sdesim import simulate

    r = simulate(system, paths=64, t_end=100.0, progress=False)
    assert bias <= r.estimate.budget.step <= 3 * bias


def test_a_run_to_a_precision_refines_its_step_where_the_step_would_hold_it():
    point = (0.005, 0.5, 0.1, 1.0, 0.1)  # step part 7.8e-6 at dt = 0.05
    kw = dict(paths=128, t_end=100.0, max_paths=128, progress=False)
    r = simulate(*point, target_halfwidth=2e-5, **kw)
    assert r.dt == H / 2 and r.estimate.budget.step <= STEP_SHARE * 2e-5  # one halving
    # the contrary: a target five times the step part keeps dt
    assert simulate(*point, target_halfwidth=1e-4, **kw).dt == H


def test_a_run_held_by_its_window_grows_its_time():
    # (0.006, 0.7, 0.05, 1.45, 0.04): the window [100, 200] is off the rate by its transient
    point = (0.006, 0.7, 0.05, 1.45, 0.04)
    kw = dict(paths=512, t_end=200.0, target_halfwidth=3e-5, max_paths=512, progress=False)
    r = simulate(*point, **kw)
    assert r.t_end_asked == 200.0 and r.t_end > 200.0
    exact = growth_rate(*point).growth_rate
    assert r.ci95[0] <= exact <= r.ci95[1]
    # the contrary: a window the caller fixed is not moved, and the run says why it stopped
    fixed = simulate(*point, window=(100.0, 200.0), **kw)
    assert fixed.t_end == 200.0 and fixed.t_end_asked is None
    assert fixed.stopped_because in ("window", "max_paths")
