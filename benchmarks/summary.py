"""The figures other texts quote, computed from one run's ``results.json``: the headline and
the README's sentences (so that the README's numbers come from a run, not a keyboard).

``python -m benchmarks.summary [results.json]`` prints the README-ready sentences: the
generator a docs block can be filled from.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from benchmarks.numba_peer import NUMBA_DEFAULT

__all__ = [
    "blocks", "device_speedup", "headline", "headline_sentence", "readme_figures", "speed",
]  # fmt: skip

NAN = float("nan")


def speed(results: dict, prefix: str, paths: int | None = None, dtype="float64") -> float:
    """Path-steps/s of the first throughput row whose tool starts with ``prefix`` (at ``paths``:
    default the largest ensemble of the run; a 1-device row only if ``prefix`` says so), NaN
    if none."""
    rows = [r for r in results.get("throughput", []) if r["dtype"] == dtype]
    if not rows:
        return NAN
    n = paths or max(r["paths"] for r in rows)
    hit = [
        r
        for r in rows
        if r["tool"].startswith(prefix)
        and r["paths"] == n
        and ("1 device" in prefix or "1 device" not in r["tool"])
    ]
    return hit[0]["path_steps_per_s"] if hit else NAN


def device_speedup(results: dict) -> float:
    """The default on all devices over the default on one, float64, at the 1-device row's
    paths (the README's "x on 2 cores")."""
    one = [
        r
        for r in results.get("throughput", [])
        if r["tool"] == "sdesim default (1 device)" and r["dtype"] == "float64"
    ]
    if not one:
        return NAN
    n = one[0]["paths"]
    return speed(results, "sdesim default", n) / one[0]["path_steps_per_s"]


def _wp(results: dict, prefix: str) -> dict | None:
    hit = [r for r in results.get("work_precision", []) if r["tool"].startswith(prefix)]
    return hit[0] if hit else None


def headline(results: dict) -> dict:
    """``results.json['headline']``: the default against its baselines, from this run's rows."""
    h: dict = dict(
        paths=max((r["paths"] for r in results.get("throughput", [])), default=None),
        default=speed(results, "sdesim default"),
        numba=speed(results, "numba prange EM"),
        jax_3pt=speed(results, "jax lax.scan EM, three-point"),
        one_device=speed(results, "sdesim default (1 device)", 4096),
        devices_speedup=device_speedup(results),
    )
    h["vs_numba"] = h["default"] / h["numba"]
    # the headline: the default against its own algorithm compiled by hand, per dtype
    for dtype, tail in (("float64", ""), ("float32", "_float32")):
        d, n = (
            speed(results, "sdesim default", dtype=dtype),
            speed(results, NUMBA_DEFAULT, dtype=dtype),
        )
        h["default" + tail], h["numba_default" + tail] = d, n
        h["vs_numba_default" + tail] = d / n
    m = results.get("machine", {})
    h["cpu"], h["vector_bits"] = m.get("cpu"), m.get("vector_bits")
    h["vs_jax_3pt"] = h["default"] / h["jax_3pt"]
    ref = next((r for r in results.get("work_precision", []) if r.get("reference")), None)
    if ref is not None:
        h.update(
            work_precision_s=ref["time_s"],
            work_precision_err=ref["err"],
            work_precision_runs=ref["runs"],
            work_precision_paths=ref["paths"],
            work_precision_dt=ref["dt"],
        )
        strang = _wp(results, "numba prange Strang")
        if strang and strang.get("vs_default"):
            h["work_precision_numba_strang_vs_default"] = strang["vs_default"]
    return h


def _fmt(x: float | None, spec: str = ".2g") -> str:
    return "n/a" if x is None or not math.isfinite(x) else format(x, spec)


def _secs(x: float | None) -> str:
    """Seconds as people read them: 2.4, 46, 456, 8.5e+05."""
    if x is None or not math.isfinite(x):
        return "n/a"
    return f"{x:.0f}" if 100 <= x < 1e4 else f"{x:.2g}"


def _span(xs: list[float]) -> str:
    """``hi to lo`` of ``xs`` (one figure when they print the same)."""
    if not xs:
        return "n/a"
    hi, lo = _fmt(max(xs)), _fmt(min(xs))
    return hi if hi == lo else f"{hi} to {lo}"


def _throughput_sentence(results: dict) -> str:
    h = headline(results)
    dfx = [
        r["path_steps_per_s"]
        for r in results.get("throughput", [])
        if r["tool"].startswith("diffrax") and r["dtype"] == "float64"
    ]
    return (
        f"the default scheme: {_fmt(h['default'])} path-steps/s ({_fmt(h['one_device'])} on "
        f"one device); numba's `prange` Euler loop {_fmt(h['numba'])} (the default is "
        f"{_fmt(h['vs_numba'], '.2f')}x faster), plain jax Euler "
        f"{_fmt(speed(results, 'jax lax.scan EM ('))}, the plain-jax three-point Euler loop with "
        f"a polynomial cosine {_fmt(h['jax_3pt'])} (the default is {_fmt(h['vs_jax_3pt'], '.2f')}x "
        f"of it); the Gaussian split step `strang` {_fmt(speed(results, 'sdesim strang'))}, "
        f"diffrax {_span(dfx)} (on the same devices)."
    )


def _work_precision_sentence(results: dict) -> str | None:
    ref = next((r for r in results.get("work_precision", []) if r.get("reference")), None)
    if ref is None:
        return None
    out = (
        f"work-precision at the benchmark point, every row **measured** (save cost included, "
        f"each tool's own half-width): the default reached {_fmt(ref['err'])} <= 2e-4 in "
        f"{_secs(ref['time_s'])} s ({ref['paths']} paths, h = {_fmt(ref['dt'], '.2g')}, "
        f"compilation included)"
    )
    strang = _wp(results, "numba prange Strang")
    if strang and strang.get("vs_default"):
        out += f"; numba's Strang loop {strang['vs_default']:.2g}x that time"
    far = [
        r["extrapolated_time_s"] for r in results["work_precision"] if r.get("extrapolated_time_s")
    ]
    if far:
        lo, hi = _secs(min(far)), _secs(max(far))
        span = f"{lo} s" if lo == hi else f"{lo} s to {hi} s"
        out += (
            f"; {len(far)} tools did not reach 2e-4 within their budget (most ran at a reachable "
            f"accuracy instead): their time to 2e-4, **extrapolated**, is {span}"
        )
    return out + "."


def headline_sentence(results: dict) -> str:
    """The verdict: the default against the same step written by hand in numba
    (:mod:`benchmarks.numba_peer`), float64 and float32 (where the run had it), with the CPU
    and its vector width."""
    h = headline(results)
    bits = h.get("vector_bits")
    cpu = h.get("cpu") or "an unnamed CPU"
    f32 = ""
    if math.isfinite(h["vs_numba_default_float32"]):
        f32 = (
            f"; float32: {_fmt(h['default_float32'])} against "
            f"{_fmt(h['numba_default_float32'])}, {_fmt(h['vs_numba_default_float32'], '.2f')}x"
        )
    return (
        f"**The default step at {_fmt(h['vs_numba_default'], '.2f')}x the same algorithm "
        f"written by hand in numba** (float64: {_fmt(h['default'])} against "
        f"{_fmt(h['numba_default'])} path-steps/s{f32}), on {cpu}"
        f"{f' ({bits}-bit vectors)' if bits else ''}, "
        f"{results.get('machine', {}).get('cores', '?')} cores, {h['paths']} paths."
    )


def readme_figures(results: dict) -> list[str]:
    """The README's benchmark sentences, every number from ``results``: the headline first."""
    m = results.get("machine", {})
    lines = [
        "- " + headline_sentence(results),
        f"- CPU cores: with one CPU device per core the default runs "
        f"{_fmt(device_speedup(results), '.2f')}x as fast on {m.get('cores', '?')} cores as on "
        "one device (float64, 4096 paths, this run).",
        "- " + _throughput_sentence(results),
    ]
    wp = _work_precision_sentence(results)
    if wp:
        lines.append("- " + wp)
    figs = [r for r in results.get("hierarchy", []) if r["task"].startswith("Figs.")]
    chart = [r for r in results.get("hierarchy", []) if r["task"].startswith("stability chart")]
    if figs and chart:
        lines.append(
            f"- Figs. 2-6 take {_secs(figs[0]['ours_s'])} s, a full chart "
            f"{_secs(chart[0]['ours_s'])} s "
            f"({chart[0]['speedup']:.2g}x a plain eigvals loop)."
        )
    return lines


def blocks(results: dict) -> dict[str, str]:
    """Named blocks for generated docs (each a Markdown fragment, every number from
    ``results``): ``benchmark-figures`` (the README's bullets)."""
    return {"benchmark-figures": "\n".join(readme_figures(results))}


def main(argv: list[str] | None = None) -> None:
    args = sys.argv[1:] if argv is None else argv
    path = Path(args[0]) if args else Path(__file__).resolve().parent / "results.json"
    print("\n".join(readme_figures(json.loads(path.read_text()))))


if __name__ == "__main__":
    main()
