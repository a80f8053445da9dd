"""The generators of the docs' generated blocks (docs/generate.py), registered by name.

Each generator returns its block's text from a committed artifact that CI checks (the claims
of REPRODUCTION.md, compared with a fresh run by ``sdesim reproduce --check``;
benchmarks/results.json, written by ``python benchmarks/run.py``) or from a cheap computation
(an analytic rate, an exact discrete rate: seconds).  A generator that cannot find what it
reads raises ``LookupError``, and ``generate.py --check`` fails with its message.
"""

from __future__ import annotations

import functools
import json
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
GENERATORS: dict[str, Callable[[], str]] = {}


def generator(name: str) -> Callable[[Callable[[], str]], Callable[[], str]]:
    """Register a block's generator under ``name`` (lower case, digits and dashes)."""

    def register(f: Callable[[], str]) -> Callable[[], str]:
        if name in GENERATORS:
            raise ValueError(f"generator {name!r} registered twice")
        GENERATORS[name] = functools.cache(f)
        return f

    return register


# -- from REPRODUCTION.md ------------------------------------------------------------------
@functools.cache
def _report() -> tuple[str, list[Any]]:
    from sdesim.reproduce.report import read_claims

    text = (ROOT / "REPRODUCTION.md").read_text()
    return text, read_claims(text)


def _row(starts: str) -> Any:
    rows = [r for r in _report()[1] if r.claim.startswith(starts)]
    if len(rows) != 1:
        raise LookupError(f"REPRODUCTION.md: {len(rows)} claims start with {starts!r}")
    return rows[0]


def _number(text: str, before: str) -> str:
    """The number printed right after ``before`` in ``text``."""
    m = re.search(re.escape(before) + r"\s*([+-]?\d[\d,.]*(?:e[+-]?\d+)?)", text)
    if m is None:
        raise LookupError(f"REPRODUCTION.md: no number after {before!r}")
    return m.group(1).rstrip(".,")


@generator("reproduction-count")
def reproduction_count() -> str:
    """The report's summary line ("30 claims: 17 hold, ...")."""
    lines = [ln for ln in _report()[0].splitlines() if re.match(r"\d+ claims?: ", ln)]
    if len(lines) != 1:
        raise LookupError("REPRODUCTION.md: no summary line")
    return lines[0].rstrip(".")


def _outcome(verdict: str) -> str:
    from sdesim.claims import OUTCOMES

    return next(o for o in sorted(OUTCOMES, key=len, reverse=True) if verdict.startswith(o))


@generator("reproduction-in-short")
def reproduction_in_short() -> str:
    """The paper's claims and their outcomes, one line a claim (the Omegas of one claim
    together), in the report's order; the evidence is in REPRODUCTION.md."""
    lines: dict[str, list[str]] = {}
    for r in _report()[1]:
        if r.claim.startswith("(not in the paper)"):
            continue
        m = re.match(r"Omega = ([\d.]+): (.*)", r.claim)
        claim, who = (m.group(2), f"Omega = {m.group(1)}") if m else (r.claim, "")
        out = _outcome(r.verdict)
        lines.setdefault(claim, []).append(f"{out} ({who})" if who else out)
    return "\n".join(f"- {c.rstrip('.')}: {'; '.join(v)}." for c, v in lines.items())


@generator("tail-plain-average")
def tail_plain_average() -> str:
    """The plain average against the hierarchy at the heavy-tailed point."""
    ev = _row("(not in the paper) A plain Monte Carlo average").evidence
    return (
        f"{_number(ev, 'paths gives')} against the hierarchy's {_number(ev, 'the hierarchy gives')}"
    )


@generator("moments-point")
def moments_point() -> str:
    """Lambda(2), Lambda(4) and lambda at the spectrum point."""
    ev = _row("(not in the paper) The mean-square verdict").evidence
    return (
        f"the mean square decays (Lambda(2) = {_number(ev, 'Lambda(2) =')}) while the fourth "
        f"moment grows (Lambda(4) = {_number(ev, 'Lambda(4) =')}) and almost every path decays "
        f"(lambda = {_number(ev, 'lambda =')})"
    )


@generator("truncation-edge")
def truncation_edge() -> str:
    """The n = 15 edge mode at gamma = 0 against Floquet."""
    ev = _row("n = 15 is enough").evidence
    return (
        f"{_number(ev, 'largest real part is')}, where Floquet gives {_number(ev, 'Floquet gives')}"
    )


# -- from benchmarks/results.json ----------------------------------------------------------
@functools.cache
def _bench() -> dict[str, Any]:
    return dict(json.loads((ROOT / "benchmarks" / "results.json").read_text()))


def _throughput(tool: str, paths: int, dtype: str = "float64") -> float:
    rows = [
        r
        for r in _bench()["throughput"]
        if r["tool"] == tool and r["paths"] == paths and r["dtype"] == dtype
    ]
    if len(rows) != 1:
        raise LookupError(f"benchmarks/results.json: no throughput row {tool!r}, {paths} paths")
    return float(rows[0]["path_steps_per_s"])


@generator("cpu-devices-speedup")
def cpu_devices_speedup() -> str:
    """The default scheme on every CPU device against one device (float64): the headline's
    ratio where the run records it, else from the throughput rows at 4096 paths."""
    b = _bench()
    cores = b["machine"]["cores"]
    ratio = b["headline"].get("devices_speedup")
    if ratio is None:
        two = _throughput(f"sdesim default ({cores} devices)", 4096)
        ratio = two / _throughput("sdesim default (1 device)", 4096)
    return f"{ratio:.2f}x on {cores} cores in float64 (benchmarks/RESULTS.md)"


@generator("benchmarks-headline")
def benchmarks_headline() -> str:
    """The README's benchmark bullets, from the headline of benchmarks/results.json."""
    b, h = _bench(), _bench()["headline"]
    cores = b["machine"]["cores"]
    one = h.get("one_device") or _throughput("sdesim default (1 device)", 4096)
    rows = {r["task"]: r for r in b["hierarchy"]}
    figs = next(r for t, r in rows.items() if t.startswith("Figs. 2-6"))
    chart = next(r for t, r in rows.items() if t.startswith("stability chart"))
    runs = h["work_precision_runs"]
    return "\n".join(
        [
            f"* the default scheme: {_sci(h['default'])} path-steps/s at {h['paths']} paths on "
            f"{cores} CPU devices ({_sci(one)} on one device); numba's `prange` Euler "
            f"loop {_sci(h['numba'])} (the default is {h['vs_numba']:.1f}x faster); the "
            f"plain-jax three-point Euler loop with a polynomial cosine {_sci(h['jax_3pt'])} (the "
            f"default is {h['vs_jax_3pt']:.2f}x of it).",
            f"* work-precision at the benchmark point, measured: {runs} real "
            f"run{'' if runs == 1 else 's'} reached an error of {_sci(h['work_precision_err'])} "
            f"<= 2e-4 in {h['work_precision_s']:.1f} s, compilation included; "
            "benchmarks/RESULTS.md says which of its other rows were run and which extrapolated.",
            f"* Figs. 2-6 take {figs['ours_s']:.0f} s, a full chart {chart['ours_s']:.1f} s "
            f"({chart['speedup']:.0f}x a plain eigvals loop).",
            f"* the whole benchmark took {b['total_s'] / 60:.0f} minutes on {cores} cores.",
        ]
    )


def _sci(x: float) -> str:
    """``2.1e8``, ``-7.8e-6``: two digits, no padded exponent."""
    mant, exp = f"{x:.1e}".split("e")
    return f"{mant}e{int(exp)}"


# -- cheap computations --------------------------------------------------------------------
ETA, OMEGA = 0.005, 1.0
REFERENCE_POINTS = ((0.0, 0.5, 0.1), (0.1, 0.5, 0.1), (0.5, 0.5, 0.1), (1.0, 1.0, 0.3))


@generator("hierarchy-reference")
def hierarchy_reference() -> str:
    """docs/hierarchy.md's reference values: the hierarchy at n = 15 (checked against
    n = 30), Floquet beside it at gamma = 0."""
    from analytic import floquet_growth_rate, hierarchy_growth_rate

    rows = ["| gamma | omega | b | Lambda |", "|---|---|---|---|"]
    for g, w, b in REFERENCE_POINTS:
        r15 = hierarchy_growth_rate(ETA, w, b, OMEGA, g, 15, adaptive=False).growth_rate
        r30 = hierarchy_growth_rate(ETA, w, b, OMEGA, g, 30, adaptive=False).growth_rate
        if abs(r15 - r30) > 5e-7:
            raise LookupError(f"n = 15 and 30 differ at {(g, w, b)}: {r15} against {r30}")
        extra = ""
        if g == 0.0:
            extra = f" (Floquet {floquet_growth_rate(ETA, w, b, OMEGA).growth_rate:+.6f})"
        rows.append(f"| {g:.1f} | {w:.1f} | {b:.1f} | {r15:+.6f}{extra} |")
    return "\n".join(rows)


@generator("edge-mode")
def edge_mode() -> str:
    """The truncation's edge mode at gamma = 0: the raw abscissa for every n from 4 to 60."""
    from analytic import floquet_growth_rate, spectral_abscissa

    w, b = 1.5, 0.8
    raw = [float(spectral_abscissa(ETA, w, b, OMEGA, 0.0, n)) for n in range(4, 61)]
    fl = float(floquet_growth_rate(ETA, w, b, OMEGA).growth_rate)
    lo, hi = f"{min(raw):+.4f}", f"{max(raw):+.4f}"
    gives = f"`{lo}`" if lo == hi else f"`{lo}` to `{hi}`"
    return f"every `n` from 4 to 60 gives {gives} while Floquet gives `{fl:+.4f}`"


@generator("averaging-precision")
def averaging_precision() -> str:
    """The averaging boundary against the hierarchy's curve at omega = Omega/2."""
    import numpy as np

    from analytic import critical_b
    from analytic.perturbation import averaged_boundary

    def off(g: float) -> float:
        h = float(critical_b(ETA, [OMEGA / 2], OMEGA, g).b_crit[0])
        return float(averaged_boundary(ETA, np.array([OMEGA / 2]), OMEGA, g)[0]) / h - 1

    small = max(abs(off(g)) for g in (0.1, 0.2, 0.5))
    e1, e2 = off(1.0), off(2.0)
    word = {True: "high", False: "low"}
    return (
        f"agrees to {small:.1%} for `gamma <= 0.5`, is {abs(e1):.0%} {word[e1 > 0]} at "
        f"`gamma = 1` and {abs(e2):.0%} {word[e2 > 0]} at `gamma = 2`"
    )


@generator("scheme-bias")
def scheme_bias() -> str:
    """The default scheme's exact discrete bias at h = 0.05 on the reference points (gamma = 0
    last), and the ratio of successive biases on halving h."""
    from analytic import growth_rate
    from sdesim.discrete import scheme_growth_rate

    pts = [p for p in REFERENCE_POINTS if p[0] > 0] + [p for p in REFERENCE_POINTS if p[0] == 0]

    def bias(g: float, w: float, b: float, h: float) -> float:
        exact = growth_rate(ETA, w, b, OMEGA, g).growth_rate
        return scheme_growth_rate("default", ETA, w, b, OMEGA, g, h) - exact

    biases = [bias(*p, 0.05) for p in pts]
    g, w, b = pts[0]
    ratio = biases[0] / bias(g, w, b, 0.025)
    shown = ", ".join(f"`{_sci(x)}`" for x in biases[:-1])
    return (
        f"{shown} and, at `gamma = 0` (where `yoshida4` runs), `{_sci(biases[-1])}`. It falls as "
        f"`h^2` (the ratio of successive biases on halving `h` is {ratio:.1f})"
    )


@generator("python-example")
def python_example() -> str:
    """The README's Python example, run: each printed line's output written beside it."""
    from analytic import b_min, growth_rate
    from sdesim import simulate

    r = growth_rate(eta=0.005, omega=0.5, b=0.1, Omega=1.0, gamma=0.1)
    mc = simulate(0.005, 0.5, 0.1, 1.0, 0.1, paths=4096, t_end=1000.0, progress=False)
    m = b_min(0.005, 1.0, 0.5)
    lo, hi = mc.ci95
    return "\n".join(
        [
            "```python",
            "from analytic import growth_rate, b_min, stability_chart",
            "from sdesim import simulate",
            "",
            "r = growth_rate(eta=0.005, omega=0.5, b=0.1, Omega=1.0, gamma=0.1)   # hierarchy, checked",
            f"print(r.growth_rate, r.stable, r.method, r.converged)  # {r.growth_rate:.6f} "
            f"{r.stable} {r.method} {r.converged}",
            "",
            "mc = simulate(0.005, 0.5, 0.1, 1.0, 0.1, paths=4096, t_end=1000.0)    # jax ensemble",
            f"print(mc.growth_rate, mc.ci95, mc.estimator, mc.variant)  # {mc.growth_rate:.5f} "
            f"({lo:.5f}, {hi:.5f}) {mc.estimator} {mc.variant}",
            "",
            "m = b_min(0.005, 1.0, 0.5)                     # least critical b on omega in [0, 2] (Fig. 6)",
            f"print(m.b_min, m.omega_at, m.at_edge)          # {m.b_min:.5f} {m.omega_at:.4f} "
            f"{m.at_edge}",
            "chart = stability_chart(0.005, 1.0, 0.5)       # curve by root-finding in b, shading, b_min",
            "```",
        ]
    )


# -- the example systems (docs/systems.md) -----------------------------------------------
SYSTEM_EXAMPLES = ("mathieu", "mathieu_hill", "coupled_oscillators", "footbridge_two_modes")


@generator("systems-examples")
def systems_examples() -> str:
    """Each example system at its file's values: Floquet and the hierarchy at gamma = 0 (the
    hierarchy after setting aside edge modes), the hierarchy at the file's gamma; the
    points files' analytic rates are what ``sdesim validate --system`` compares with."""
    from analytic import growth_rate as rate
    from analytic import moment_exponent
    from analytic.systems import floquet, read_family

    rows = [
        "| file | n | gamma = 0: Floquet | gamma = 0: hierarchy | at the file's gamma |",
        "|---|---|---|---|---|",
    ]
    for name in SYSTEM_EXAMPLES:
        fam = read_family(ROOT / "sdesim" / "examples" / "systems" / f"{name}.toml")
        s = fam.system()
        s0 = s.with_values(gamma=0.0)
        fl = float(floquet(s0).growth_rate)
        h0 = moment_exponent(s0, 2, 20).growth_rate
        g = rate(s)
        rows.append(
            f"| `{name}.toml` | {s.n} | {fl:+.6f} | {h0:+.6f} | {g.growth_rate:+.6f} "
            f"(gamma = {s.gamma:g}, {g.method}) |"
        )
    return "\n".join(rows)


# -- the walkers and the bridges (docs/walkers.md, docs/bridge.md) -------------------------
BRIDGE_EXAMPLES = ROOT / "sdesim" / "examples"


@generator("walkers-law-table")
def walkers_law_table() -> str:
    """Macdonald's law for the default population (``python -m analytic.bridge.macdonald``)."""
    from analytic.bridge.macdonald import law_table

    return law_table()


@generator("walkers-hof-gait")
def walkers_hof_gait() -> str:
    """Where the mean c_p changes sign under Hof's normal gait (f_w = 0.8 Hz, no spread) on
    the absolute velocity: the crossover the paper is quoted with."""
    from analytic.bridge.macdonald import (
        Normal,
        WalkerPopulation,
        damping_sign_changes_hz,
        population_force,
    )

    hof = WalkerPopulation(gait_frequency_hz=Normal(0.8, 0.0), absolute_share=1.0)
    (cross, *_) = damping_sign_changes_hz(hof, 0.1, 2.0)
    low = population_force(0.3, hof).damping_n_s_m
    return (
        f"`c_p` is negative from the low frequencies ({low:+.0f} N s/m at 0.3 Hz) to {cross:.2f} Hz"
    )


@generator("onset-table")
def onset_table_block() -> str:
    """Every shipped bridge file with an observed onset against each model."""
    from analytic.bridge.onsets import onset_table

    return onset_table(sorted((BRIDGE_EXAMPLES / "bridges").glob("*.toml"))).format()


@generator("walkers-other-modes")
def walkers_other_modes() -> str:
    """The Millennium Bridge's modes without a measured onset under Macdonald's walkers (the
    file's walker laws: the defaults), on the relative and on the absolute velocity."""
    import math

    from analytic.bridge.models import critical_pedestrians_by_model
    from analytic.bridge.reader import read_bridge_file

    def crowd(n: float) -> str:
        return "none: the walkers damp it" if math.isinf(n) else f"{n:.0f} walkers"

    laws = ("macdonald_relative", "macdonald_absolute")
    f = read_bridge_file(BRIDGE_EXAMPLES / "millennium.toml")
    rows = ["| mode | relative law | absolute law |", "|---|---|---|"]
    for b in f.modes:
        if b.mode.startswith("north"):
            continue  # its onset was measured: the table above
        by = critical_pedestrians_by_model(b, None, models=laws)
        hz = b.model.omega / (2 * math.pi)
        rows.append(f"| {b.mode}, {hz:.2g} Hz | {crowd(by[laws[0]])} | {crowd(by[laws[1]])} |")
    return "\n".join(rows)


# -- the moment Lyapunov spectrum (docs/moments.md) ------------------------------------------
SPECTRUM_POINT = (0.005, 0.5, 0.1, 1.0, 0.5)


@generator("moment-spectrum")
def moment_spectrum_block() -> str:
    """Lambda(p) at the benchmark point by the angle-phase eigenproblem at the p's of
    docs/figures/moment-spectrum.png, lambda and delta, each with its truncation (seconds)."""
    from analytic import lyapunov_exponent, moment_lyapunov, stability_index

    rows = ["| p | Lambda(p) [1/s] | truncation (J, M) |", "|---|---|---|"]
    for p in (-2.0, -1.0, -0.5, 0.5, 1.0, 2.0, 4.0, 6.0):
        r = moment_lyapunov(SPECTRUM_POINT, p)
        rows.append(f"| {p:g} | {r.moment_exponent:+.5e} | {r.convergence.truncation} |")
    lam = lyapunov_exponent(SPECTRUM_POINT)
    delta = stability_index(SPECTRUM_POINT)
    rows.append(f"| lambda = Lambda'(0) | {lam.lyapunov:+.5e} | {lam.convergence.truncation} |")
    rows.append(f"| delta: Lambda(delta) = 0 | {delta.stability_index:.5f} | "
                f"{delta.convergence.truncation} |")  # fmt: skip
    return "\n".join(rows)
