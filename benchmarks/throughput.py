"""Throughput: path-steps per second of every tool at h = 0.05, E[Q] saved every time unit,
compilation apart, in float64 and (full run) float32, on the same CPU devices or cores.

sdesim's rows are a user's second call (the first compiles; its program cache keeps the
chunk program); a peer's run is compiled ahead of time and run once.  A numba float32 row is
kept only if numba typed the kernel's arithmetic float32 (:func:`baselines.kernel_float_types`,
:func:`numba_peer.step_float_types`).
"""

from __future__ import annotations

import dataclasses

from benchmarks import baselines as B
from benchmarks import numba_peer
from benchmarks.numba_peer import NUMBA_DEFAULT
from benchmarks.tools import Run, Tool, tools

__all__ = ["DT", "run", "sizes"]

DT = 0.05


def sizes(tool: Tool, quick: bool) -> list[tuple[int, int]]:
    """(paths, T) of a tool's rows: the slow loops get shorter runs, one size."""
    if tool.name.startswith("numpy"):
        return [(4096, 20 if quick else 200)]
    if tool.name.startswith("diffrax"):
        t = 5 if quick else 50
        return [(4096, t if "unsafe" in tool.name else max(2, t // 5))]
    if tool.name == "sdesim default (1 device)":
        return [(4096, 100 if quick else 1000)]
    return [(4096, 100)] if quick else [(4096, 1000), (16384, 250)]


def in_quick(tool: Tool) -> bool:
    """``--quick`` keeps one diffrax row (Euler, unsafe path): the slow variants' compilation
    alone would take the quick run's minute."""
    return not tool.name.startswith(("diffrax euler vbt", "diffrax shark"))


def measure(tool: Tool, paths: int, t_end: int, dtype: str) -> Run:
    """One row's run; sdesim's twice (the second is timed, the first's compilation kept)."""
    first = tool.measure(paths, t_end, DT, dtype, 1.0)
    if not tool.is_sdesim:
        return first
    again = tool.measure(paths, t_end, DT, dtype, 1.0)
    return dataclasses.replace(again, compile_s=first.compile_s)


def row(tool: Tool, r: Run, note: str = "") -> dict:
    """One ``results.json['throughput']`` row."""
    out = dict(
        tool=tool.name,
        hardware=tool.hardware,
        paths=r.paths,
        t_end=r.t_end,
        dt=r.dt,
        save_every=r.save_every,
        dtype=r.dtype,
        wall_s=r.run_s,
        compile_s=r.compile_s,
        cpu_over_wall=r.cpu_over_wall,
        path_steps_per_s=r.path_steps_per_s,
        rate=r.rate,
        half_width=r.half_width,
        note=note,
    )
    print(
        f"  {tool.name:44s} {r.dtype} N={r.paths:6d} T={r.t_end:5g} "
        f"{r.path_steps_per_s:.3g} path-steps/s cpu/wall {r.cpu_over_wall:.2f} "
        f"compile {r.compile_s:.1f}s",
        flush=True,
    )
    return out


def float32_check(tool: Tool, dtype: str) -> str | None:
    """Why a numba row cannot stand as ``dtype`` (its arithmetic is typed otherwise), or None."""
    if tool.needs != "numba":
        return None
    if tool.name.startswith(NUMBA_DEFAULT):
        found = numba_peer.step_float_types(dtype)
    else:
        found = B.kernel_float_types("strang" if "Strang" in tool.name else "euler", dtype)
    return None if found == {dtype} else f"arithmetic typed {sorted(found)}, not {dtype}"


def run(results: dict, quick: bool) -> None:
    """The suite: ``results['throughput']``; ``results['throughput_dropped']`` says what was
    left out and why."""
    print("throughput", flush=True)
    rows, dropped = [], []
    for dtype in ["float64"] if quick else ["float64", "float32"]:
        for tool in tools():
            if quick and not in_quick(tool):
                continue
            why = tool.missing() or float32_check(tool, dtype)
            if why:
                dropped.append(dict(tool=tool.name, dtype=dtype, why=why))
                print(f"  {tool.name} ({dtype}): dropped, {why}")
                continue
            for paths, t_end in sizes(tool, quick):
                rows.append(row(tool, measure(tool, paths, t_end, dtype)))
    results["throughput"] = rows
    results["throughput_dropped"] = dropped
