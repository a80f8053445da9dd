"""Benchmarks of sdesim against its peers: ``python benchmarks/run.py [--quick]``.

Writes ``benchmarks/results.json`` (every number) and ``benchmarks/RESULTS.md`` (the tables).
Every figure is a ratio of two timings made in the same run on the same machine; compilation
is timed apart from the runs, and every timed jax call ends in ``block_until_ready`` (sdesim's
API returns numpy, which has waited). The problem is the same for every tool: eq. (8) at
(eta, omega, b, Omega, gamma) = (0.005, 0.5, 0.1, 1.0, 0.5), th(0) = 1, th'(0) = 0, E[Q]
saved every time unit. Needs ``pip install .[bench]``.
"""

from __future__ import annotations

import os
import sys

# Two host devices, before jax starts: sdesim splits its paths over them (devices=None).
import jax

jax.config.update("jax_num_cpu_devices", max(2, os.cpu_count() or 1))

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import resource  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

import analytic  # noqa: E402
from benchmarks import baselines as B  # noqa: E402
from sdesim import scheme_growth_rate, simulate_batch  # noqa: E402
from sdesim.driver import clear_cache  # noqa: E402
from sdesim.estimators import harmonics, plain_estimate  # noqa: E402

PT = (0.005, 0.5, 0.1, 1.0, 0.5)
TOL = 2e-4
RESULTS: dict = {
    "throughput": [],
    "work_precision": [],
    "hierarchy": [],
    "ideas": [],
    "headline": {},
}


def cpu() -> float:
    ch = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + ch.ru_utime + ch.ru_stime


def timed(fn):
    """(result, wall s, cpu s) of one call."""
    c, t = cpu(), time.perf_counter()
    out = jax.block_until_ready(fn())
    return out, time.perf_counter() - t, cpu() - c


def machine() -> dict:
    model = platform.processor()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import numba  # noqa: F401

    vers = {"python": platform.python_version(), "jax": jax.__version__, "numpy": np.__version__}
    for mod in ("numba", "diffrax", "scipy"):
        try:
            vers[mod] = __import__(mod).__version__
        except ImportError:
            vers[mod] = None
    return {
        "cpu": model,
        "cores": os.cpu_count(),
        "affinity": len(os.sched_getaffinity(0)),
        "jax_devices": [str(d) for d in jax.devices()],
        **vers,
    }


def estimate(sums: np.ndarray, paths: int) -> tuple[float, float]:
    """Rate and CI half-width of batch sums of Q on the unit grid (same estimator for all)."""
    t_end = sums.shape[1] - 1
    if t_end < 8:
        return float("nan"), float("nan")
    times = np.arange(t_end + 1.0)
    counts = np.full(B.BATCHES, paths // B.BATCHES)
    with np.errstate(divide="ignore"):
        est = plain_estimate(times, np.log(sums), counts, None, harmonics(PT[3], PT[4]))
    return est.rate, 0.5 * (est.ci95[1] - est.ci95[0])


def record(tool, paths, t_end, dt, dtype, wall, cpu_s, compile_s, rate=None, hw=None, note=""):
    row = dict(
        tool=tool,
        paths=paths,
        t_end=t_end,
        dt=dt,
        dtype=dtype,
        wall_s=wall,
        compile_s=compile_s,
        cpu_over_wall=cpu_s / wall,
        path_steps_per_s=paths * round(t_end / dt) / wall,
        rate=rate,
        half_width=hw,
        note=note,
    )
    RESULTS["throughput"].append(row)
    print(
        f"  {tool:34s} {dtype} N={paths:6d} T={t_end:5g} {row['path_steps_per_s']:.3g} "
        f"path-steps/s cpu/wall {row['cpu_over_wall']:.2f} compile {compile_s:.1f}s",
        flush=True,
    )
    return row


def sdesim_run(scheme, paths, t_end, dt, dtype, devices, **kw):
    """A user's call: the package's defaults (chunk included) but for what is named here."""
    kw = {
        **dict(
            paths=paths,
            t_end=float(t_end),
            dt=dt,
            scheme=scheme,
            estimator="plain",
            dtype=dtype,
            progress=False,
            devices=devices,
        ),
        **kw,
    }
    return lambda: simulate_batch([PT], **kw)[0]


def bench_sdesim(scheme, sizes, dt, dtype, devices, label, **kw):
    rows = []
    for paths, t_end in sizes:
        fn = sdesim_run(scheme, paths, t_end, dt, dtype, devices, **kw)
        r0, w0, _ = timed(fn)  # first call compiles (the chunk program is cached by its spec)
        r, w, c = timed(fn)
        rows.append(
            record(label, paths, t_end, dt, dtype, w, c, r0.compile_s, r.growth_rate, r.half_width)
        )
    return rows


def bench_peer(label, make, sizes, dt, dtype, repeat=1):
    rows = []
    for paths, t_end in sizes:
        fn = make(paths, t_end, dt, dtype)
        _, w0, _ = timed(fn)
        out, w, c = timed(fn)
        rate, hw = estimate(B.batch_sums(out), paths)
        rows.append(record(label, paths, t_end, dt, dtype, w, c, max(0.0, w0 - w), rate, hw))
    return rows


def throughput(quick: bool):
    print("throughput", flush=True)
    dt = 0.05
    big = [(4096, 100)] if quick else [(4096, 1000), (16384, 250)]
    dtypes = ["float64"] if quick else ["float64", "float32"]
    ndev = len(jax.devices())
    for dtype in dtypes:
        with jax.enable_x64(dtype == "float64"):
            bench_sdesim("default", big, dt, dtype, None, f"sdesim default ({ndev} devices)")
            bench_sdesim("default", big[:1], dt, dtype, 1, "sdesim default (1 device)")
            bench_sdesim(
                "strang", big, dt, dtype, None, f"sdesim strang, gaussian ({ndev} devices)"
            )
            bench_sdesim("euler", big, dt, dtype, None, f"sdesim euler ({ndev} devices)")
            bench_sdesim("milstein", big, dt, dtype, None, f"sdesim milstein ({ndev} devices)")
            bench_peer(
                f"jax lax.scan EM ({ndev} devices)",
                lambda n, t, h, d: B.jax_scan_em(n, t, h, d, devices=ndev),
                big,
                dt,
                dtype,
            )
            bench_peer(
                f"jax lax.scan EM, three-point, poly cos ({ndev} devices)",
                lambda n, t, h, d: B.jax_scan_em_three_point(n, t, h, d, devices=ndev),
                big,
                dt,
                dtype,
            )
            bench_peer(
                "numba prange EM", lambda n, t, h, d: B.numba_loop(n, t, h, d), big, dt, dtype
            )
            bench_peer(
                "numba prange Strang split",
                lambda n, t, h, d: B.numba_loop(n, t, h, d, scheme="strang"),
                big,
                dt,
                dtype,
            )
            bench_peer(
                "numpy loop EM",
                lambda n, t, h, d: B.numpy_loop(n, t, h, d),
                [(4096, 20 if quick else 200)],
                dt,
                dtype,
            )
            t_dfx = 5 if quick else 50
            for solver, bm in [
                ("euler", "unsafe"),
                ("euler", "vbt"),
                ("shark", "unsafe"),
                ("shark", "vbt"),
            ]:
                tt = t_dfx if bm == "unsafe" else max(2, t_dfx // 5)
                bench_peer(
                    f"diffrax {solver} {bm}",
                    lambda n, t, h, d, s=solver, b=bm: B.diffrax_solver(n, t, h, s, b, d),
                    [(4096, tt)],
                    dt,
                    dtype,
                )


def ideas(quick: bool):
    """Other costs the profile showed: measured, not adopted (see the table's notes)."""
    print("ideas", flush=True)
    t_end = 100 if quick else 250
    n = 16384
    base = None
    for idea, kw in [
        ("default, as adopted (save every 1, chunk 8192)", {}),
        (
            "fewer saves: save every 5 (a choice of the user's: changes the grid)",
            {"save_every": 5.0},
        ),
        ("save every 0.25", {"save_every": 0.25}),
        ("chunk 4096", {"chunk": 4096}),
        ("chunk 16384", {"chunk": 16384}),
    ]:
        with jax.enable_x64(True):
            fn = sdesim_run("default", n, t_end, 0.05, "float64", None, **kw)
            timed(fn)
            r, w, c = timed(fn)
        speed = n * t_end * 20 / w
        base = base or speed
        RESULTS["ideas"].append(
            dict(
                idea=idea,
                path_steps_per_s=speed,
                ratio=speed / base,
                rate=r.growth_rate,
                half_width=r.half_width,
            )
        )
        print(f"  {idea}: {speed:.3g} path-steps/s ({speed / base:.2f}x), rate {r.growth_rate:.3g}")


def work_precision(quick: bool):
    """Time to |rate - hierarchy| + half-width <= 2e-4 at T = 1000, by extrapolation.

    bias(h): exact discrete rate of the scheme (sdesim.discrete) minus the hierarchy's, for the
    default and EM (Milstein and every EM peer share EM's omega^2 h energy bias; diffrax ShARK's
    bias is measured on one deterministic path at b = 0, where the exact rate is -eta: the
    oscillator part, a lower bound). Half-width: the default's at 4096 paths, T = 1000, scaled as
    1/sqrt(N). Time: N T / h / throughput (4096-path, float64 rows above).
    """
    print("work-precision", flush=True)
    hier = analytic.growth_rate(*PT).growth_rate
    rows = {
        r["tool"]: r
        for r in RESULTS["throughput"]
        if r["dtype"] == "float64" and r["paths"] == 4096
    }
    ref = next(r for t, r in rows.items() if t.startswith("sdesim default") and "1 device" not in t)
    hw_ref = ref["half_width"] * math.sqrt(ref["t_end"] / 1000.0)  # quick runs: short T
    hs = np.geomspace(1e-5, 0.5, 60)
    bias_cache: dict = {}

    def bias(kind, h):
        key = (kind, round(h, 12))
        if key not in bias_cache:
            if kind in ("default", "strang", "euler"):
                bias_cache[key] = scheme_growth_rate(kind, *PT, h) - hier
            else:  # shark, fitted power law from b = 0 runs
                bias_cache[key] = shark_bias(h)
        return bias_cache[key]

    shark_fit: dict[str, float] = {}

    def shark_bias(h, _fit=shark_fit):  # noqa: B006 - a deliberate cache
        if "c" not in _fit:
            import diffrax  # noqa: F401

            xs, ys = [], []
            for hh in (0.1, 0.2, 0.4):
                with jax.enable_x64(True):
                    q = _shark_b0(hh)
                xs.append(hh)
                ys.append(abs(q))
            p, c = np.polyfit(np.log(xs), np.log(ys), 1)
            _fit.update(c=math.exp(c), p=p)
        return _fit["c"] * h ** _fit["p"]

    kinds = {
        "sdesim default": "default",
        "sdesim strang": "strang",
        "sdesim euler": "euler",
        "sdesim milstein": "euler",
        "jax lax.scan EM": "euler",
        "numba prange EM": "euler",
        "numpy loop EM": "euler",
        "numba prange Strang split": "strang",
        "diffrax euler unsafe": "euler",
        "diffrax euler vbt": "euler",
        "diffrax shark unsafe": "shark",
        "diffrax shark vbt": "shark",
    }
    for tool, row in rows.items():
        kind = next((k for name, k in kinds.items() if tool.startswith(name)), None)
        if kind is None:
            continue
        best = None
        for h in hs:
            if h * max(PT[1], PT[3]) > 0.5:
                continue
            b = abs(bias(kind, h))
            if b >= TOL:
                continue
            n = max(64, math.ceil(4096 * (hw_ref / (TOL - b)) ** 2))
            t = n * 1000.0 / h / row["path_steps_per_s"]
            if best is None or t < best[0]:
                best = (t, h, n, b)
        t, h, n, b = best
        RESULTS["work_precision"].append(
            dict(
                tool=tool,
                time_s=t,
                dt=h,
                paths=n,
                bias=b,
                half_width=hw_ref * math.sqrt(4096 / n),
                how="extrapolated",
            )
        )
        print(f"  {tool:34s} {t:10.3g} s at h={h:.3g}, N={n}, |bias|={b:.2g}")
    measured_work_precision(next(r for r in RESULTS["work_precision"] if r["tool"] == ref["tool"]))


#: The measured run saves every 5 time units: at h = 0.2 a save every time unit would come
#: every 5 steps, and a save costs about as much as 60 steps on the CPU.
WP_SAVE_EVERY = 5.0


def measured_work_precision(plan: dict) -> None:
    """The headline, measured: a user's real runs of ``simulate`` at the extrapolation's step,
    from a cold cache (compilation counted).  The paths are planned so that the half-width is
    ``(TOL - bias) / 1.5`` (the extrapolation's ``TOL - bias`` leaves about even odds that the
    sampling error pushes the total past TOL), and doubled until ``|rate - hierarchy| +
    half-width <= TOL`` (at most four runs); the time is the sum of the runs."""
    hier = analytic.growth_rate(*PT).growth_rate
    clear_cache()
    paths = math.ceil(plan["paths"] * 1.5**2)
    total, tries, err, r = 0.0, 0, math.inf, None
    while err > TOL and tries < 4:
        with jax.enable_x64(True):
            r, w, c = timed(
                lambda n=paths: simulate_batch(
                    [PT],
                    paths=n,
                    t_end=1000.0,
                    dt=plan["dt"],
                    save_every=WP_SAVE_EVERY,
                    progress=False,
                )[0]
            )
        total, tries = total + w, tries + 1
        err = abs(r.growth_rate - hier) + r.half_width
        print(f"  measured: {paths} paths at h = {plan['dt']:.3g}: {w:.3g} s, error {err:.3g}")
        if err > TOL:
            paths *= 2
    assert r is not None
    RESULTS["work_precision"].append(
        dict(
            tool=f"sdesim default (direct runs, save every {WP_SAVE_EVERY:g})",
            time_s=total,
            dt=plan["dt"],
            paths=r.paths,
            bias=abs(r.growth_rate - hier),
            half_width=r.half_width,
            how="measured" if err <= TOL else f"measured, {TOL:g} not reached",
            err=err,
            runs=tries,
            compile_s=r.compile_s,
            estimator=r.estimator,
        )
    )


def _shark_b0(h):
    """diffrax ShARK on one deterministic path at b = 0: rate of Q minus the exact -eta."""
    import diffrax as dfx
    import jax.numpy as jnp

    eta, w = PT[0], PT[1]

    def f(t, y, args):
        return jnp.stack([y[1], -eta * y[1] - w * w * y[0], jnp.asarray(1.0)])

    bm = dfx.UnsafeBrownianPath(shape=(1,), key=jax.random.key(0), levy_area=dfx.SpaceTimeLevyArea)
    terms = dfx.MultiTerm(dfx.ODETerm(f), dfx.ControlTerm(lambda t, y, a: jnp.zeros((3, 1)), bm))
    t_end = 2000.0
    sol = dfx.diffeqsolve(
        terms,
        dfx.ShARK(),
        0.0,
        t_end,
        dt0=h,
        y0=jnp.asarray([1.0, 0.0, 0.0]),
        saveat=dfx.SaveAt(ts=jnp.linspace(1000.0, t_end, 2001)),
        max_steps=int(t_end / h) + 16,
        adjoint=dfx.ForwardMode(),
    )
    th, v = np.asarray(sol.ys[:, 0]), np.asarray(sol.ys[:, 1])
    logq = np.log(th * th + th * v + v * v)
    tt = np.linspace(1000.0, t_end, 2001)
    return np.polyfit(tt, logq, 1)[0] + eta


def hierarchy(quick: bool):
    print("hierarchy", flush=True)
    import scipy.linalg as sla

    from analytic.hierarchy import hierarchy_matrix

    def add(task, ours, ours_s, naive, naive_s, note=""):
        RESULTS["hierarchy"].append(
            dict(
                task=task,
                ours=ours,
                ours_s=ours_s,
                naive=naive,
                naive_s=naive_s,
                speedup=naive_s / ours_s,
                note=note,
            )
        )
        print(f"  {task:36s} ours {ours_s:8.3g} s  naive {naive_s:8.3g} s  x{naive_s / ours_s:.3g}")

    def best(fn, k=5):
        ts = []
        for _ in range(k):
            t = time.perf_counter()
            out = fn()
            ts.append(time.perf_counter() - t)
        return out, min(ts)

    def naive_rate(*p):
        return float(np.max(sla.eigvals(hierarchy_matrix(*p, 15)).real))

    _, t_ref = best(lambda: naive_rate(*PT))
    _, t1 = best(lambda: analytic.hierarchy_growth_rate(*PT))
    add(
        "one growth rate, n = 15 (hierarchy_growth_rate)",
        "analytic.hierarchy_growth_rate",
        t1,
        "scipy.linalg.eigvals",
        t_ref,
        "adaptive: also checks n = 30 convergence",
    )
    _, t2 = best(lambda: analytic.spectral_abscissa(*PT, 15))
    add(
        "one growth rate, n = 15 (spectral_abscissa)",
        "analytic.spectral_abscissa",
        t2,
        "scipy.linalg.eigvals",
        t_ref,
    )

    eta, Om, g = PT[0], PT[3], PT[4]
    omegas = np.linspace(0.0125, 2.0, 161)

    def naive_critical(ws, xtol=1e-6):
        out = []
        for w in ws:
            lo, hi = 0.0, 1.0
            if naive_rate(eta, w, hi, Om, g) < 0:
                out.append(np.nan)
                continue
            while hi - lo > xtol:
                mid = 0.5 * (lo + hi)
                if naive_rate(eta, w, mid, Om, g) > 0:
                    hi = mid
                else:
                    lo = mid
            out.append(hi)
        return np.asarray(out)

    t = time.perf_counter()
    analytic.critical_b(eta, omegas, Om, g)
    t3 = time.perf_counter() - t
    sub = omegas if not quick else omegas[::8]
    t = time.perf_counter()
    naive_critical(sub)
    tn = (time.perf_counter() - t) * len(omegas) / len(sub)
    add(
        "critical-b curve, 161 omegas",
        "analytic.critical_b",
        t3,
        "bisection on eigvals",
        tn,
        "" if len(sub) == len(omegas) else f"naive timed on {len(sub)} omegas, scaled",
    )

    c0 = cpu()
    t = time.perf_counter()
    analytic.stability_chart(eta, Om, g)
    t4 = time.perf_counter() - t
    c4 = cpu() - c0
    if quick:
        tn4 = tn + 101 * 51 * t_ref
        note = "naive: grid time = 5151 x one eigvals, curve as above"
    else:
        t = time.perf_counter()
        for w in np.linspace(0.0, 2.0, 101):
            for b in np.linspace(0.0, 1.0, 51):
                naive_rate(eta, max(w, 1e-3), b, Om, g)
        tn4 = time.perf_counter() - t + tn
        note = "naive: 101 x 51 grid of eigvals + per-omega bisection (161)"
    add(
        "stability chart (161 omegas, 101 x 51 grid)",
        "analytic.stability_chart",
        t4,
        "naive eigvals grid + bisection",
        tn4,
        note + f"; ours cpu/wall {c4 / t4:.2f}",
    )

    if not quick:
        from sdesim.reproduce import reproduce

        with tempfile.TemporaryDirectory() as d:
            c0 = cpu()
            t = time.perf_counter()
            reproduce(["all"], d)
            t5 = time.perf_counter() - t
            c5 = cpu() - c0
        RESULTS["hierarchy"].append(
            dict(
                task="Figs. 2-6 (sdesim.reproduce.reproduce(['all']))",
                ours="sdesim.reproduce",
                ours_s=t5,
                naive=None,
                naive_s=None,
                speedup=None,
                note=f"cpu/wall {c5 / t5:.2f}; target < 60 s",
            )
        )
        print(f"  Figs. 2-6: {t5:.3g} s, cpu/wall {c5 / t5:.2f}")


def headline() -> dict:
    """The issue's figures, from this run's rows: the default against its two baselines."""
    rows = [r for r in RESULTS["throughput"] if r["dtype"] == "float64"]
    if not rows:
        return {}
    n = max(r["paths"] for r in rows)

    def speed(prefix: str) -> float:
        hit = [
            r
            for r in rows
            if r["tool"].startswith(prefix) and r["paths"] == n and "1 device" not in r["tool"]
        ]
        return hit[0]["path_steps_per_s"] if hit else float("nan")

    h = dict(
        paths=n,
        default=speed("sdesim default"),
        numba=speed("numba prange EM"),
        jax_3pt=speed("jax lax.scan EM, three-point"),
    )
    h["vs_numba"] = h["default"] / h["numba"]
    h["vs_jax_3pt"] = h["default"] / h["jax_3pt"]
    wp = [r for r in RESULTS["work_precision"] if r["how"].startswith("measured")]
    if wp:
        h.update(
            work_precision_s=wp[-1]["time_s"],
            work_precision_err=wp[-1]["err"],
            work_precision_runs=wp[-1]["runs"],
        )
    RESULTS["headline"] = h
    return h


def write_md(path: Path, quick: bool):
    m = RESULTS["machine"]
    L = [
        f"# Benchmarks{' (quick)' if quick else ''}",
        "",
        f"Machine: {m['cpu']}, {m['cores']} cores ({m['affinity']} usable); python {m['python']}, "
        f"jax {m['jax']} ({len(m['jax_devices'])} CPU devices), numpy {m['numpy']}, numba "
        f"{m['numba']}, diffrax {m['diffrax']}, scipy {m['scipy']}. Total {RESULTS['total_s']:.0f} s.",
        "",
        "Problem: eq. (8) at (eta, omega, b, Omega, gamma) = (0.005, 0.5, 0.1, 1.0, 0.5), "
        "th(0) = 1, th'(0) = 0, E[Q] every time unit, h = 0.05. Throughput in path-steps/s "
        "(compilation apart); ratio = this row / `sdesim default` on all devices, same dtype "
        "and paths.",
        "",
    ]
    h = headline()
    if h:
        L += [
            "Headline (float64, all devices, the largest ensemble; every figure from this run):",
            "",
            f"- default scheme: {h['default']:.3g} path-steps/s; numba prange EM "
            f"{h['numba']:.3g} ({h['vs_numba']:.2f}x); plain-jax three-point EM with a "
            f"polynomial cos {h['jax_3pt']:.3g} ({h['vs_jax_3pt']:.2f}x)",
        ]
        if "work_precision_s" in h:
            L.append(
                f"- work-precision to {TOL:g} at the benchmark point, measured: "
                f"{h['work_precision_s']:.3g} s ({h['work_precision_runs']} run(s), compilation "
                f"included), error reached {h['work_precision_err']:.3g}"
            )
        L.append("")
    L += [
        "| tool | dtype | paths | T | path-steps/s | vs default | CPU/wall | compile s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    rows = RESULTS["throughput"]
    for r in rows:
        ref = (
            next(
                x
                for x in rows
                if x["tool"].startswith("sdesim default")
                and "1 device" not in x["tool"]
                and x["dtype"] == r["dtype"]
                and x["paths"] == r["paths"]
            )
            if any(
                x["tool"].startswith("sdesim default")
                and x["paths"] == r["paths"]
                and x["dtype"] == r["dtype"]
                for x in rows
            )
            else None
        )
        ratio = r["path_steps_per_s"] / ref["path_steps_per_s"] if ref else float("nan")
        L.append(
            f"| {r['tool']} | {r['dtype']} | {r['paths']} | {r['t_end']:g} | "
            f"{r['path_steps_per_s']:.3g} | {ratio:.3g} | {r['cpu_over_wall']:.2f} | "
            f"{r['compile_s']:.1f} |"
        )
    L += [
        "",
        "Work-precision: wall time to |rate - hierarchy| + CI half-width <= 2e-4 at T = 1000 "
        f"(hierarchy {analytic.growth_rate(*PT).growth_rate:.6g}); "
        "the rows marked extrapolated are computed from the throughput above and each scheme's "
        "exact discrete bias (see run.py), not run; the row marked measured is real runs, and its "
        "bias column is the error |rate - hierarchy| the run reached.",
        "",
        "| tool | time s | vs default | h | paths | bias | half-width | how |",
        "|---|---|---|---|---|---|---|---|",
    ]
    wp = RESULTS["work_precision"]
    dref = next(
        (
            x
            for x in wp
            if x["tool"].startswith("sdesim default")
            and x["how"] == "extrapolated"
            and "1 device" not in x["tool"]
        ),
        None,
    )
    for r in wp:
        ratio = r["time_s"] / dref["time_s"] if dref else float("nan")
        L.append(
            f"| {r['tool']} | {r['time_s']:.3g} | {ratio:.3g}x | {r['dt']:.3g} | "
            f"{r['paths']} | {r['bias']:.2g} | {r['half_width']:.2g} | {r['how']} |"
        )
    L += [
        "",
        "Hierarchy (analytic) against a naive per-point scipy.linalg.eigvals loop:",
        "",
        "| task | ours s | naive s | speed-up | note |",
        "|---|---|---|---|---|",
    ]
    for r in RESULTS["hierarchy"]:
        sp = f"{r['speedup']:.3g}x" if r["speedup"] else "-"
        ns = f"{r['naive_s']:.3g}" if r["naive_s"] else "-"
        L.append(f"| {r['task']} | {r['ours_s']:.3g} | {ns} | {sp} | {r['note']} |")
    if RESULTS["ideas"]:
        L += [
            "",
            "Ideas measured (16384 paths, float64, all devices; the first row is what was adopted):",
            "",
            "| idea | path-steps/s | vs adopted | rate |",
            "|---|---|---|---|",
        ]
        for r in RESULTS["ideas"]:
            L.append(
                f"| {r['idea']} | {r['path_steps_per_s']:.3g} | {r['ratio']:.2f} | "
                f"{r['rate']:.3g} |"
            )
    path.write_text("\n".join(L) + "\n")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smoke check, ~2 minutes")
    ap.add_argument("--skip", nargs="*", default=[], help="sections to skip")
    ap.add_argument("--out", type=Path, default=HERE, help="folder for results.json and RESULTS.md")
    a = ap.parse_args()
    t0 = time.perf_counter()
    RESULTS["machine"] = machine()
    RESULTS["quick"] = a.quick
    for name, fn in [
        ("throughput", throughput),
        ("work_precision", work_precision),
        ("hierarchy", hierarchy),
        ("ideas", ideas),
    ]:
        if name not in a.skip:
            fn(a.quick)
    RESULTS["total_s"] = time.perf_counter() - t0
    headline()
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "results.json").write_text(json.dumps(RESULTS, indent=1, default=float))
    write_md(a.out / "RESULTS.md", a.quick)
    print((a.out / "RESULTS.md").read_text())


if __name__ == "__main__":
    main()
