"""Work-precision: the wall time each tool takes to reach ``|rate - hierarchy| + half-width <=
2e-4`` at the benchmark point (T = 1000, E[Q] saved every 5), every row a measured run.

For each tool, in float64 on the same 2 CPU devices (or cores):

1. its cost model (:func:`calibrate`): two runs at h = 0.05 that differ only in their saves give
   the seconds of a step and of a save (the save's cost in steps is printed);
2. its bias model: the exact discrete rate of its scheme (:func:`sdesim.scheme_growth_rate`) at
   a few steps, minus the hierarchy's (diffrax ShARK: deterministic runs at b = 0, a lower
   bound);
3. a plan (:mod:`benchmarks.planning`): the quickest (h, paths) expected to reach the target,
   with the half-width of one path from a pilot run of the default;
4. the run, measured, from a cold compile; its rate and half-width are the tool's own (its own
   ensemble, the same estimator for every peer).  A missed target doubles the paths while the
   budget allows (the default, the reference, up to four runs); the time is the sum.

A peer whose plan needs more than ``TARGET_BUDGET_S`` runs instead at the best accuracy that
``REACH_BUDGET_S`` reaches, and says so; the time it would need for the target is then extrapolated
from its own measured cost and half-width, and labelled "extrapolated".  Ratios divide measured
times by the default's measured time.
"""

from __future__ import annotations

import functools
import math

from benchmarks import baselines as B
from benchmarks.planning import BiasCurve, Cost, Plan, cost_from_runs, plan_in_budget
from benchmarks.planning import plan_to_target as _plan_to_target
from benchmarks.problem import PT, TOL, WP_SAVE_EVERY, WP_T_END, hierarchy_rate
from benchmarks.tools import Run, Tool, tools

__all__ = ["REACH_BUDGET_S", "TARGET_BUDGET_S", "run"]

#: Seconds a peer's planned run (and each doubling of it) may take to reach the target (quick,
#: full): a peer that needs minutes is measured at the target itself, one that needs hours is
#: not.  The default, the reference, is never cut short.
TARGET_BUDGET_S = {True: 8.0, False: 150.0}
#: Seconds a peer that cannot reach the target in that time runs at the accuracy they reach.
REACH_BUDGET_S = {True: 2.0, False: 10.0}
#: The calibration's step, and its runs' wall time aimed at [s] (sized from the tool's pace).
CAL_DT, CAL_AIM_S = 0.05, 0.4


def plan_to_target(bias, sigma: float, cost: Cost) -> Plan | None:
    return _plan_to_target(bias, sigma, cost, TOL, WP_T_END, WP_SAVE_EVERY)


def calibrate(tool: Tool, quick: bool) -> Cost:
    """The tool's cost model from two runs at h = 0.05: saves every 1 and every 5."""
    paths = 2048 if quick else 4096
    t_end = int(5 * max(2, min(100, round(tool.pace * CAL_AIM_S / (paths * 20 * 5)))))
    runs = [tool.measure(paths, t_end, CAL_DT, "float64", s) for s in (1.0, 5.0)]
    return cost_from_runs(*runs)


@functools.cache
def bias_curve(kind: str, noise: str) -> BiasCurve:
    """|bias(h)| of a scheme at the benchmark point (exact at the anchors, see BiasCurve)."""
    if kind == "shark":
        steps = (0.1, 0.2, 0.4)
        return BiasCurve(steps, tuple(B.shark_b0_bias(h) for h in steps))
    from sdesim import scheme_growth_rate

    steps = (0.05, 0.1, 0.2, 0.5)
    law = "auto" if kind == "default" else noise
    vals = tuple(scheme_growth_rate(kind, *PT, h, noise=law) - hierarchy_rate() for h in steps)
    return BiasCurve(steps, vals)


def error(r: Run) -> float:
    """``|rate - hierarchy| + half-width`` of a run (NaN where the run has no estimate)."""
    return abs(r.rate - hierarchy_rate()) + r.half_width


def measure_plan(tool: Tool, plan: Plan, to_target: bool, budget_s: float) -> list[Run]:
    """The planned run from a cold compile, doubled while it misses the target and the next run
    fits in ``budget_s`` (a target plan only; the reference: up to four runs)."""
    if tool.is_sdesim:
        from sdesim.driver import clear_cache

        clear_cache()
    runs, paths = [], plan.paths
    while True:
        r = tool.measure(paths, WP_T_END, plan.dt, "float64", WP_SAVE_EVERY)
        runs.append(r)
        print(f"    {paths} paths at h = {plan.dt:.3g}: {r.run_s:.3g} s, error {error(r):.3g}")
        # the next run, twice this one, must fit the budget on its own
        again = len(runs) < 4 if tool.reference else 2 * r.run_s <= budget_s
        if not to_target or error(r) <= TOL or not again:
            return runs
        paths *= 2


def extrapolate(tool: Tool, last: Run, cost: Cost) -> Plan | None:
    """The target's plan from the tool's own last run: its half-width per path and its cost
    model rescaled to the run's measured time."""
    sigma = last.half_width * math.sqrt(last.paths)
    predicted = cost.seconds(last.paths, last.t_end, last.dt, last.save_every)
    scaled = cost.scaled(last.run_s / predicted) if predicted > 0 else cost
    return plan_to_target(bias_curve(tool.bias_kind, tool.noise), sigma, scaled)


def _how(reached: bool, to_target: bool) -> str:
    if reached:
        return "measured"
    if to_target:
        return f"measured, {TOL:g} not reached"
    return "measured at a reachable accuracy (the target needs more than the budget)"


def make_row(tool: Tool, runs: list[Run], cost: Cost, plan: Plan, to_target: bool) -> dict:
    """One ``results.json['work_precision']`` row (the old keys, and more)."""
    last, err = runs[-1], error(runs[-1])
    reached = err <= TOL
    row = dict(
        tool=tool.name,
        hardware=tool.hardware,
        reference=tool.reference,
        time_s=runs[0].compile_s + sum(r.run_s for r in runs),
        run_s=sum(r.run_s for r in runs),
        compile_s=runs[0].compile_s,
        dt=last.dt,
        paths=last.paths,
        bias=abs(last.rate - hierarchy_rate()),
        half_width=last.half_width,
        err=err,
        target_reached=reached,
        how=_how(reached, to_target),
        runs=len(runs),
        estimator=last.estimator,
        planned_bias=plan.bias,
        save_cost_steps=cost.save_in_steps,
        step_s=cost.step_s,
        save_s=cost.save_s,
        note=tool.note,
    )
    if not reached:
        x = extrapolate(tool, last, cost)
        row.update(
            extrapolated_time_s=None if x is None else x.seconds + runs[0].compile_s,
            extrapolated_dt=None if x is None else x.dt,
            extrapolated_paths=None if x is None else x.paths,
        )
    return row


def measure_tool(tool: Tool, sigma: float, quick: bool) -> dict:
    """Calibrate, plan, run: the tool's row."""
    cost = calibrate(tool, quick)
    bias = bias_curve(tool.bias_kind, tool.noise)
    plan = plan_to_target(bias, sigma, cost)
    budget = math.inf if tool.reference else TARGET_BUDGET_S[quick]
    to_target = plan is not None and plan.seconds <= budget
    if not to_target:
        reach = REACH_BUDGET_S[quick]
        plan = plan_in_budget(bias, sigma, cost, reach, WP_T_END, WP_SAVE_EVERY)
    if plan is None:
        raise RuntimeError(f"{tool.name}: not even 64 paths fit in {REACH_BUDGET_S[quick]} s")
    print(
        f"  {tool.name}: a save costs {cost.save_in_steps:.3g} steps; plan h = {plan.dt:.3g}, "
        f"{plan.paths} paths, {plan.seconds:.3g} s ({'target' if to_target else 'budget'})",
        flush=True,
    )
    return make_row(tool, measure_plan(tool, plan, to_target, budget), cost, plan, to_target)


def add_ratios(rows: list[dict]) -> None:
    """Measured time over the default's measured time (compilation included, and apart); for a
    row that did not reach the target, only its extrapolated time's ratio."""
    ref = next(r for r in rows if r["reference"])
    for r in rows:
        same = r["target_reached"] and ref["target_reached"]
        r["vs_default"] = r["time_s"] / ref["time_s"] if same else None
        r["vs_default_run"] = r["run_s"] / ref["run_s"] if same else None
        x = r.get("extrapolated_time_s")
        r["extrapolated_vs_default"] = x / ref["time_s"] if x else None


def pilot() -> float:
    """The 95% half-width of one path at T = 1000 (a default run of 4096 paths at h = 0.2),
    for planning only (every row reports its own)."""
    paths = 4096
    ref = next(t for t in tools() if t.reference)
    r = ref.measure(paths, WP_T_END, 0.2, "float64", WP_SAVE_EVERY)
    return r.half_width * math.sqrt(paths)


def run(results: dict, quick: bool) -> None:
    """The suite: ``results['work_precision']`` (rows) and ``['work_precision_setup']``."""
    print("work-precision", flush=True)
    # one device is the throughput suite's comparison of devices; here every tool gets all
    chosen = [t for t in tools() if (t.quick or not quick) and t.devices != 1]
    sigma = pilot()
    rows = []
    for tool in chosen:
        why = tool.missing()
        if why:
            print(f"  {tool.name}: skipped ({why})")
            continue
        rows.append(measure_tool(tool, sigma, quick))
    add_ratios(rows)
    results["work_precision"] = rows
    results["work_precision_setup"] = dict(
        tol=TOL,
        t_end=WP_T_END,
        save_every=WP_SAVE_EVERY,
        budget_s=TARGET_BUDGET_S[quick],
        reach_budget_s=REACH_BUDGET_S[quick],
        sigma_per_path=sigma,
        hierarchy=hierarchy_rate(),
        dtype="float64",
    )
