"""Issue 21's fragility target and its step against the synchrony paths' angle form, in one run
(all devices, float64, dt = 0.02 s):

- the Millennium Bridge north span's fragility curves as ``sdesim bridge --fragility`` runs
  them (its file's grid: 20 crowd sizes x 256 random crowds x 300 s): < 5 minutes on 2 cores,
  compilation included (what a user waits for);
- walker-steps/s of those paths (the phasor-and-Cayley Heun step,
  :mod:`sdesim.bridge.fragility_paths`) against the synchrony model's angle-form Heun step
  (:func:`sdesim.bridge.synchrony_paths.simulate_crowd`) on the same mode, walkers and step,
  each timed on its second call (compilation apart).

A target is a figure to read, never an assertion.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from benchmarks.targets import _row
from benchmarks.timing import timed

__all__ = ["NORTH", "run"]

NORTH = (
    Path(__file__).resolve().parent.parent
    / "sdesim"
    / "examples"
    / "bridges"
    / "millennium_north.toml"
)


def _fragility(quick: bool) -> dict:
    """The north span's curves, as the command runs them: the models' critical crowds first
    (they set the grid), then every crowd size."""
    from analytic.bridge import read_bridge_file
    from analytic.bridge.fragility import read_fragility
    from sdesim.bridge.fragility import crowds_to_pass, default_grid, fragility_curves
    from sdesim.bridge.fragility_paths import padded_walkers

    bf = read_bridge_file(NORTH)
    grid = default_grid(crowds_to_pass(bf, None))
    if quick:
        grid = grid[::5]
    got = []
    # the curves alone (no epistemic band), so that the walker-steps are the grid's
    t = timed(lambda: got.append(fragility_curves(bf, pedestrians=grid, epistemic=0)))
    inputs = read_fragility(bf)
    steps = round(inputs.t_end_s / inputs.dt_s)
    fr = got[-1]
    walkers = sum(padded_walkers(n) * k for n, k in zip(fr.pedestrians, fr.trials, strict=True))
    return dict(
        seconds=t.wall_s,
        sizes=len(grid),
        crowds=inputs.crowds,
        t_end_s=inputs.t_end_s,
        walker_steps_per_s=walkers * steps / t.wall_s,
        cpu_over_wall=t.cpu_over_wall,
    )


def _step_ratio(quick: bool) -> dict:
    """Walker-steps/s of the fragility step and of the angle form, same walkers and step."""
    from analytic.bridge import read_bridge_file
    from analytic.bridge.fragility import draw_crowds, read_fragility
    from sdesim.bridge.fragility_paths import peak_accelerations
    from sdesim.bridge.synchrony import SynchronyModel
    from sdesim.bridge.synchrony_paths import simulate_crowd

    bf = read_bridge_file(NORTH)
    b, inputs = bf.mode(None), read_fragility(bf)
    n, paths, t_end = 160, 64 if quick else 256, 60.0
    crowds = draw_crowds(b, replace(inputs, crowds=paths), n, np.random.default_rng(0))
    args = dict(t_end_s=t_end, dt_s=inputs.dt_s, alpha_rad=inputs.alpha_rad)

    def phasor():
        return peak_accelerations(crowds, **args)[0]

    m = SynchronyModel.for_mode(bf.synchrony, b)

    def angle():
        return simulate_crowd(m, n, paths=paths, t_end_s=t_end, dt_s=inputs.dt_s).amplitude

    speeds = {}
    for name, call, lanes in (("phasor", phasor, crowds.mass_kg.size), ("angle", angle, paths)):
        call()  # compiles
        t = timed(call)
        speeds[name] = lanes * n * round(t_end / inputs.dt_s) / t.wall_s
    return speeds


def run(results: dict, quick: bool) -> None:
    print("bridge: the north span's fragility curves, and their step against the angle form")
    f = _fragility(quick)
    rows = [
        _row(
            "north span fragility (20 sizes x 256 crowds x 300 s)",
            300.0,
            "s",
            f["seconds"],
            note=f"{f['sizes']} sizes x {f['crowds']} crowds x {f['t_end_s']:g} s, compilation "
            f"included; {f['walker_steps_per_s']:.3g} walker-steps/s",
            **f,
        )
    ]
    s = _step_ratio(quick)
    rows.append(
        _row(
            "fragility step vs the angle form (walker-steps/s ratio)",
            1.0,
            "x",
            s["phasor"] / s["angle"],
            note=f"phasor {s['phasor']:.3g}, angle {s['angle']:.3g} walker-steps/s, 160 walkers",
            **s,
        )
    )
    results["bridge"] = rows
