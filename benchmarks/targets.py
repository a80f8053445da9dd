"""Issue 20's speed targets, measured in one run (2 CPU devices, float64, h = 0.05):

- the built-in default at 16384 paths: >= 3e8 path-steps/s;
- eq. (8) through the general-system path (``sdesim.simulate`` on
  ``analytic.mathieu``) within 3x of the built-in default's path-steps/s, same run;
- the four-state example (``sdesim/examples/systems/*.toml`` with n = 4): >= 2e7 path-steps/s;
- the general hierarchy for n = 4 at truncation 20 (``analytic.growth_rate``):
  < 1 s a point, its convergence check included.

The general-system API is probed, not assumed: a row whose API is not there is "skipped" with
the missing name; one whose call fails is "failed" with the error.  A target is a figure to
read, never an assertion.
"""

from __future__ import annotations

import importlib
import math
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.problem import PT
from benchmarks.timing import best_of, timed
from benchmarks.tools import sdesim_call

__all__ = ["SYSTEMS", "run"]

SYSTEMS = Path(__file__).resolve().parent.parent / "sdesim" / "examples" / "systems"
DT = 0.05


def _row(target: str, goal: float, unit: str, value: float | None = None, **kw: Any) -> dict:
    """One ``results.json['targets']`` row; ``meets`` compares ``value`` with the goal (at
    least, or below for seconds)."""
    meets = None
    if value is not None and math.isfinite(value):
        meets = bool(value < goal) if unit == "s" else bool(value >= goal)
    row = dict(target=target, goal=goal, unit=unit, value=value, meets=meets)
    row.update(status=kw.pop("status", "measured"), note=kw.pop("note", ""), **kw)
    print(f"  {target}: {row['status']} {value if value is not None else ''} {row['note']}")
    return row


def _find(module: str, name: str) -> Any:
    """``module.name`` or ``None`` when the module or the name is not there (yet)."""
    try:
        return getattr(importlib.import_module(module), name, None)
    except ImportError:
        return None


#: Where each planned name may live, the brief's place first (the first one found is used).
PLACES = {
    "mathieu": ("analytic", "analytic.systems"),
    "read_family": ("analytic", "analytic.systems"),
    "growth_rate": ("analytic",),
    "simulate": ("sdesim",),
}


def _api(name: str) -> Any:
    """The planned function ``name`` from the first of its places that has it, or ``None``."""
    for module in PLACES[name]:
        found = _find(module, name)
        if found is not None:
            return found
    return None


def _absent(*names: str) -> str:
    """The note of a skipped row: the planned names (in their first place) not there yet."""
    missing = [f"{PLACES[n][0]}.{n}" for n in names if _api(n) is None]
    return f"not there yet: {missing}"


def _speed(call, paths: int, t_end: int) -> tuple[float, Any]:
    """Path-steps/s of a user's second call (the first compiles), compilation apart."""
    call()
    t = timed(call)
    compile_s = float(getattr(t.out, "compile_s", 0.0) or 0.0)
    return paths * round(t_end / DT) / (t.wall_s - compile_s), t.out


def builtin(paths: int, t_end: int) -> tuple[dict, float]:
    speed, _ = _speed(lambda: sdesim_call(paths, t_end, DT, "float64"), paths, t_end)
    goal = 3e8
    return _row(
        f"built-in default, {paths} paths, path-steps/s", goal, "path-steps/s", speed
    ), speed


def _general_call(system: Any, paths: int, t_end: int):
    simulate = _api("simulate")
    # the plain estimator, as the built-in row's: the same work (auto might add a cloning run);
    # form "general": the general split step even for eq. (8), which auto would run on its own
    return lambda: simulate(
        system,
        paths=paths,
        t_end=float(t_end),
        dt=DT,
        seed=0,
        progress=False,
        estimator="plain",
        form="general",
    )


def mathieu(paths: int, t_end: int, builtin_speed: float) -> dict:
    """Eq. (8) through the general path, over the built-in default's path-steps/s."""
    name = "eq. (8) through the general path / built-in default"
    make = _api("mathieu")
    if make is None or _api("simulate") is None:
        note = _absent("mathieu", "simulate")
        return _row(name, 1 / 3, "ratio", status="skipped", note=note)
    try:
        speed, r = _speed(_general_call(make(*PT), paths, t_end), paths, t_end)
    except Exception as e:  # a planned API: report, never crash the run
        return _row(name, 1 / 3, "ratio", status="failed", note=f"{type(e).__name__}: {e}")
    note = f"general {speed:.3g} path-steps/s, rate {getattr(r, 'growth_rate', float('nan')):.3g}"
    return _row(name, 1 / 3, "ratio", speed / builtin_speed, note=note, path_steps_per_s=speed)


def four_state() -> tuple[Any, str]:
    """The four-state footbridge example (issue 20's "four-state example"; else the first
    example with four states), and its file name (or None and why)."""
    read = _api("read_family")
    if read is None:
        return None, _absent("read_family")
    for path in sorted(SYSTEMS.glob("*.toml"), key=lambda p: ("footbridge" not in p.name, p.name)):
        try:
            system = read(str(path)).system()
        except Exception:  # another example's trouble is not this row's
            continue
        a0 = getattr(system, "A0", None)
        n = getattr(system, "n", None) or getattr(system, "dimension", None)
        n = n or (np.shape(a0)[0] if a0 is not None else 0)
        if n == 4:
            return system, path.name
    return None, f"no four-state example in {SYSTEMS.relative_to(SYSTEMS.parents[2])}"


def four_state_speed(system: Any, where: str, paths: int, t_end: int) -> dict:
    name = "four-state example, path-steps/s"
    if system is None or _api("simulate") is None:
        why = where if system is None else _absent("simulate")
        return _row(name, 2e7, "path-steps/s", status="skipped", note=why)
    try:
        speed, _ = _speed(_general_call(system, paths, t_end), paths, t_end)
    except Exception as e:
        return _row(name, 2e7, "path-steps/s", status="failed", note=f"{type(e).__name__}: {e}")
    return _row(name, 2e7, "path-steps/s", speed, note=f"{where}, {paths} paths")


def four_state_hierarchy(system: Any, where: str) -> dict:
    name = "general hierarchy, n = 4, truncation 20, s a point"
    rate = _api("growth_rate")
    if system is None or rate is None:
        why = where if system is None else _absent("growth_rate")
        return _row(name, 1.0, "s", status="skipped", note=why)
    try:
        r, secs = best_of(lambda: rate(system, truncation=20), k=3)
    except Exception as e:
        return _row(name, 1.0, "s", status="failed", note=f"{type(e).__name__}: {e}")
    used = getattr(r, "truncation", None)
    note = f"{where}, least of 3 calls" + (f", converged at truncation {used}" if used else "")
    return _row(name, 1.0, "s", secs, note=note)


def run(results: dict, quick: bool) -> None:
    """The suite: ``results['targets']``."""
    print("targets (issue 20)", flush=True)
    paths, t_end = 16384, 100 if quick else 250
    row, speed = builtin(paths, t_end)
    system, where = four_state()
    results["targets"] = [
        row,
        mathieu(paths, t_end, speed),
        four_state_speed(system, where, 4096 if quick else 16384, 100),
        four_state_hierarchy(system, where),
    ]
