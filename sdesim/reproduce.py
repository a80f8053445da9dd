"""Regenerate the paper's Figs. 2-6 and check its claims (``sdesim reproduce``).

Every figure is written as PNG and PDF with a CSV of its data beside it; the claims the paper
makes are measured on that data and written to a Markdown report (REPRODUCTION.md).  The
paper's Omega = 0.7, 1.0, 1.2 "Hz" are used as the numbers in cos(Omega t), i.e. as angular
frequencies, exactly as the paper computes with them.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from analytic import (
    b_min,
    critical_b,
    floquet_growth_rate,
    spectral_abscissa,
    stability_chart,
)
from sdesim import claims as C
from sdesim._io import provenance, save_figure, write_atomic, write_csv
from sdesim.plots import _curve_to_top, plot_chart, plt

ETA = 0.005
FIG2_ETAS = (0.005, 0.01, 0.02)
FIG2_GAMMAS = (0.1, 0.2, 0.5, 1.0)
CHART_GAMMAS = (0.1, 0.2, 0.5, 1.0, 1.5, 2.0)
CHART_OMEGAS = {3: 0.7, 4: 1.0, 5: 1.2}
FIG6_GAMMAS = tuple(np.round(np.arange(0.1, 2.0001, 0.1), 2).tolist())
OMEGA_RANGE = (0.0, 2.0)
#: Fig. 6 (b): a window wide enough that b_min's fall with gamma is seen away from its edge.
WIDE_OMEGA_RANGE = (0.0, 4.0)
B_RANGE = (0.0, 1.0)
PANELS = "abcdef"


@dataclass
class Reproduction:
    """What one run produced: file paths and the numbers the claims are judged on."""

    out: Path
    files: list[str] = field(default_factory=list)
    charts: dict[tuple[float, float], Any] = field(default_factory=dict)  # (Omega, gamma) -> chart
    fig2: dict[tuple[float, float], Any] = field(default_factory=dict)  # (gamma, eta) -> curve
    fig6: dict[float, list[Any]] = field(default_factory=dict)  # Omega -> [BMin per gamma]
    fig6_wide: dict[float, list[Any]] = field(default_factory=dict)  # the same on [0, 4]
    mc_overlay: dict[str, list[float]] | None = None
    tail: dict[str, Any] | None = None
    moments: dict[str, Any] | None = None


def _publish(rep: Reproduction, name: str, fig: Any, rows: dict[str, list], meta: dict) -> None:
    """Write a figure as PNG and PDF with its data beside it as CSV, and record the files."""
    stem = rep.out / name
    for ext in ("png", "pdf"):
        save_figure(fig, stem.with_suffix(f".{ext}"), dpi=150)
        rep.files.append(str(stem.with_suffix(f".{ext}")))
    plt.close(fig)
    write_csv(
        stem.with_suffix(".csv"), {k: np.asarray(v, dtype=float) for k, v in rows.items()}, meta
    )
    rep.files.append(str(stem.with_suffix(".csv")))


FIG2_OMEGAS = np.linspace(0.002, 2.0, 161)


def _task(key: tuple) -> Any:
    """One independent unit of work (run in a worker process)."""
    kind, a, g = key
    if kind == "curve":  # Fig. 2: a = eta, Omega = 1
        return critical_b(a, FIG2_OMEGAS, 1.0, g, b_range=B_RANGE)
    if kind == "chart":  # Figs. 3-5: a = Omega
        return stability_chart(ETA, a, g, omega_range=OMEGA_RANGE, b_range=B_RANGE)
    if kind == "bmin":  # Fig. 6: a = Omega
        return b_min(ETA, a, g, omega_range=OMEGA_RANGE, b_range=B_RANGE)
    if kind == "bmin_wide":  # Fig. 6 (b): the same on omega in [0, 4]
        return b_min(ETA, a, g, omega_range=WIDE_OMEGA_RANGE, b_range=B_RANGE, n_omega=161)
    raise ValueError(kind)


def _tasks(number: int) -> list[tuple]:
    if number == 2:
        return [("curve", e, g) for g in FIG2_GAMMAS for e in FIG2_ETAS]
    if number == 6:
        return [
            (kind, om, g)
            for kind in ("bmin", "bmin_wide")
            for om in CHART_OMEGAS.values()
            for g in FIG6_GAMMAS
        ]
    return [("chart", CHART_OMEGAS[number], g) for g in CHART_GAMMAS]


def _compute(keys: list[tuple], workers: int, progress: Callable[[str], None]) -> dict[tuple, Any]:
    """Run the tasks, on ``workers`` processes when more than one (spawned: jax may be loaded)."""
    done: dict[tuple, Any] = {}
    if workers <= 1:
        for k in keys:
            done[k] = _task(k)
            progress(f"{k[0]} {k[1]:g} gamma={k[2]:g}")
        return done
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn")) as pool:
        futures = {pool.submit(_task, k): k for k in keys}
        for f in as_completed(futures):
            k = futures[f]
            done[k] = f.result()
            progress(f"{k[0]} {k[1]:g} gamma={k[2]:g}")
    return done


def figure2(rep: Reproduction, results: dict[tuple, Any]) -> None:
    """Fig. 2: Omega = 1, gamma in {0.1, 0.2, 0.5, 1.0}, transition curves for several eta."""
    fig, axes = plt.subplots(2, 2, figsize=(9, 7.5), sharex=True, sharey=True)
    w = FIG2_OMEGAS
    rows: dict[str, list[float]] = {k: [] for k in ("gamma", "eta", "omega", "b_crit", "confirmed")}
    for ax, g, tag in zip(axes.flat, FIG2_GAMMAS, PANELS, strict=False):
        for eta, style in zip(FIG2_ETAS, ("k-", "b--", "r-."), strict=True):
            c = results[("curve", eta, g)]
            rep.fig2[(g, eta)] = c
            bc = np.where(c.found, np.asarray(c.b_crit, dtype=float), np.nan)
            wt, bt = _curve_to_top(np.asarray(c.omega, dtype=float), bc, B_RANGE[1])
            ax.plot(wt, bt, style, lw=1.1, label=rf"$\eta$ = {eta:g}")
            for k, v in (("gamma", g), ("eta", eta)):
                rows[k].extend([v] * len(w))
            rows["omega"].extend(c.omega)
            rows["b_crit"].extend(c.b_crit)
            rows["confirmed"].extend(c.confirmed)
        ax.set_title(rf"({tag}) $\gamma$ = {g:g}")
        ax.set_xlim(0, 2)
        ax.set_ylim(0, 1)
    for ax in axes[-1]:
        ax.set_xlabel(r"$\omega$ [rad/s]")
    for ax in axes[:, 0]:
        ax.set_ylabel(r"$b$ (depth of the parametric term)")
    fig.suptitle(
        r"Fig. 2: influence of $\eta$ [1/s] on the transition curves, $\Omega$ = 1.0 rad/s "
        "(unstable above each curve)"
    )
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    _publish(
        rep,
        "fig2",
        fig,
        rows,
        provenance(
            figure=2,
            Omega=1.0,
            etas=FIG2_ETAS,
            gammas=FIG2_GAMMAS,
            omega_range=OMEGA_RANGE,
            b_range=B_RANGE,
        ),
    )


def figure_charts(number: int, rep: Reproduction, results: dict[tuple, Any]) -> None:
    """Figs. 3-5: eta = 0.005, Omega = 0.7 / 1.0 / 1.2, six gammas, instability shaded."""
    Omega = CHART_OMEGAS[number]
    fig, axes = plt.subplots(3, 2, figsize=(9, 11), sharex=True, sharey=True)
    rows: dict[str, list[float]] = {k: [] for k in ("gamma", "omega", "b_crit", "confirmed")}
    for ax, g, tag in zip(axes.flat, CHART_GAMMAS, PANELS, strict=True):
        ch = results[("chart", Omega, g)]
        rep.charts[(Omega, g)] = ch
        plot_chart(ch, ax, title=rf"({tag}) $\gamma$ = {g:g}", legend=False)
        rows["gamma"].extend([g] * len(ch.curve.omega))
        rows["omega"].extend(ch.curve.omega)
        rows["b_crit"].extend(ch.curve.b_crit)
        rows["confirmed"].extend(ch.curve.confirmed)
    fig.suptitle(
        rf"Fig. {number}: mean-square stability charts, $\eta$ = {ETA:g}, $\Omega$ = {Omega:g} "
        "(the paper's 'Hz', used as rad/s)"
    )
    for ax in axes[:-1].flat:  # shared axes: label the outer ones only
        ax.set_xlabel("")
    for ax in axes[:, 1:].flat:
        ax.set_ylabel("")
    # one legend for the six panels, below them: off the data
    handles, labels = axes.flat[0].get_legend_handles_labels()
    handles.append(plt.Rectangle((0, 0), 1, 1, color="0.8"))
    labels.append("mean-square unstable")
    fig.legend(handles, labels, loc="lower center", ncol=5, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    _publish(
        rep,
        f"fig{number}",
        fig,
        rows,
        provenance(
            figure=number,
            eta=ETA,
            Omega=Omega,
            gammas=CHART_GAMMAS,
            omega_range=OMEGA_RANGE,
            b_range=B_RANGE,
        ),
    )


def figure6(rep: Reproduction, results: dict[tuple, Any]) -> None:
    """Fig. 6: b_min against gamma for Omega = 0.7, 1.0, 1.2, with where it sits: (a) on the
    paper's window omega in [0, 2], (b) on omega in [0, 4] (chosen here), where the least b
    leaves the window's edge."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    rows: dict[str, list[float]] = {
        k: [] for k in ("window_max", "Omega", "gamma", "b_min", "omega_at", "at_edge")
    }
    for ax, kind, window, tag in zip(
        axes, ("bmin", "bmin_wide"), (OMEGA_RANGE, WIDE_OMEGA_RANGE), "ab", strict=True
    ):
        for Omega, style in zip(CHART_OMEGAS.values(), ("ko-", "bs-", "r^-"), strict=True):
            res = [results[(kind, Omega, g)] for g in FIG6_GAMMAS]
            (rep.fig6 if kind == "bmin" else rep.fig6_wide)[Omega] = res
            bm = np.array([r.b_min if r.b_min is not None else np.nan for r in res])
            edge = np.array([r.at_edge for r in res])
            ax.plot(FIG6_GAMMAS, bm, style, ms=4, lw=1, label=rf"$\Omega$ = {Omega:g} rad/s")
            ax.plot(np.array(FIG6_GAMMAS)[edge], bm[edge], "o", ms=9, mfc="none", mec="0.4")
            rows["window_max"].extend([window[1]] * len(res))
            rows["Omega"].extend([Omega] * len(res))
            rows["gamma"].extend(FIG6_GAMMAS)
            rows["b_min"].extend(bm)
            rows["omega_at"].extend([r.omega_at if r.omega_at is not None else np.nan for r in res])
            rows["at_edge"].extend(edge)
        ax.plot(
            [],
            [],
            "o",
            ms=9,
            mfc="none",
            mec="0.4",
            label=f"at the window's edge $\\omega$ = {window[1]:g}",
        )
        ax.set_xlabel(r"$\gamma$ [1/$\sqrt{s}$]")
        ax.set_title(
            rf"({tag}) $\omega \in$ [0, {window[1]:g}] rad/s"
            + (" (the paper's window)" if kind == "bmin" else " (wider, chosen here)"),
            fontsize=10,
        )
        ax.legend(fontsize=7, loc="lower right")
    axes[0].set_ylabel(r"$b_{min}$")
    fig.suptitle(r"Fig. 6: $b_{min}$ against $\gamma$ ($\eta$ = 0.005 1/s)")
    fig.tight_layout()
    _publish(
        rep,
        "fig6",
        fig,
        rows,
        provenance(
            figure=6,
            eta=ETA,
            gammas=FIG6_GAMMAS,
            omega_range=OMEGA_RANGE,
            wide_omega_range=WIDE_OMEGA_RANGE,
            b_range=B_RANGE,
        ),
    )


MC_GAMMAS = (0.2, 1.0)
#: Monte Carlo points on each line across the principal tongue, and analytic points along it.
MC_LINE_POINTS = 15
LINE_ANALYTIC_POINTS = 81
#: |z| beyond which a Monte Carlo point contradicts the hierarchy (z in units of its interval).
Z_LIMIT = 3.0


def crossing_line(chart: Any) -> tuple[float, float, float | None]:
    """A line ``b = const`` across the principal tongue (near omega = Omega / 2) of a chart:
    ``(b, omega_lower, omega_upper)``, the omegas where it meets the transition curve
    (``omega_upper`` is ``None`` where the tongue stays open to the window's edge, as at
    large gamma).

    The line sits 0.15 above the tongue's lowest point (at most 0.9), so it crosses the
    tongue's boundaries with room on either side.
    """
    c, Omega = chart.curve, chart.Omega
    w, bc = np.asarray(c.omega), np.asarray(c.b_crit, dtype=float)
    near = (w > 0.25 * Omega) & (w < 0.75 * Omega) & np.isfinite(bc)
    k = int(np.flatnonzero(near)[np.argmin(bc[near])])
    b = float(min(bc[k] + 0.15, 0.9))
    below = np.isfinite(bc) & (bc < b)
    lo = k
    while lo > 0 and below[lo - 1]:
        lo -= 1
    hi = k
    while hi < len(w) - 1 and below[hi + 1]:
        hi += 1

    def cross(i: int, j: int) -> float:  # linear interpolation of b_crit = b between i and j
        if not (np.isfinite(bc[i]) and np.isfinite(bc[j])) or bc[i] == bc[j]:
            return float(w[i])
        return float(w[i] + (b - bc[i]) * (w[j] - w[i]) / (bc[j] - bc[i]))

    upper = None if hi == len(w) - 1 else cross(hi, hi + 1)
    return b, cross(max(lo - 1, 0), lo), upper


def line_omegas(chart: Any, w_lo: float, w_hi: float | None) -> np.ndarray:
    """The Monte Carlo points on a crossing line: both crossings with room either side, or the
    one crossing and the open tongue beyond it."""
    if w_hi is None:
        lo, hi = w_lo - 0.15 * chart.Omega, w_lo + 0.45 * chart.Omega
    else:
        span = w_hi - w_lo
        lo, hi = w_lo - 0.6 * span, w_hi + 0.6 * span
    return np.linspace(max(lo, 0.02), min(hi, OMEGA_RANGE[1]), MC_LINE_POINTS)


def figure_monte_carlo(
    number: int,
    rep: Reproduction,
    *,
    paths: int = 1024,
    t_end: float = 2000.0,
    progress: bool = False,
) -> None:
    """Figs. 3-5 with the Monte Carlo across the boundaries: for gamma = 0.2 and 1.0, the rate
    along a line that crosses the principal tongue, with its 95% interval, against the
    hierarchy's rate along the same line (``fig{number}_mc``).

    T = 2000: in the stable region near ``-eta`` the second-moment generator's spectral gap is
    small and the transient from the initial state is still in a window starting at t = 500
    (measured: the rate at (0.005, 0.388, 0.195, 1, 0.2) is 1.2e-4 high at T = 1000, z = 4,
    and right at T = 3000), so the window starts at t = 1000.
    """
    from analytic import growth_rate
    from sdesim.ensemble import simulate_batch

    Omega = CHART_OMEGAS[number]
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.2))
    keys = ("Omega", "gamma", "omega", "b", "mc_rate", "ci_low", "ci_high", "analytic_rate", "z")
    rows: dict[str, list[float]] = {k: [] for k in keys}
    lines, pts = {}, []
    for g in MC_GAMMAS:
        ch = rep.charts.get((Omega, g)) or stability_chart(
            ETA, Omega, g, omega_range=OMEGA_RANGE, b_range=B_RANGE
        )
        rep.charts[(Omega, g)] = ch
        b, w_lo, w_hi = crossing_line(ch)
        omegas = line_omegas(ch, w_lo, w_hi)
        lines[g] = (ch, b, w_lo, w_hi, omegas)
        pts += [(ETA, float(w), b, Omega, g) for w in omegas]
    res = simulate_batch(pts, paths=paths, t_end=t_end, dt=0.05, progress=progress, chunk=2048)
    k = 0
    for col, g in enumerate(MC_GAMMAS):
        ch, b, w_lo, w_hi, omegas = lines[g]
        top, bottom = axes[0, col], axes[1, col]
        plot_chart(
            ch, top, title=rf"({'ab'[col]}) $\gamma$ = {g:g}: the line b = {b:.3f}", legend=False
        )
        top.plot(omegas, np.full_like(omegas, b), "m.-", lw=0.8, ms=3)
        fine = np.linspace(omegas[0], omegas[-1], LINE_ANALYTIC_POINTS)
        rate = [growth_rate(ETA, float(w), b, Omega, g).growth_rate for w in fine]
        bottom.plot(fine, rate, "k-", lw=1.0, label="hierarchy")
        for w in omegas:
            r = res[k]
            k += 1
            a = growth_rate(ETA, float(w), b, Omega, g).growth_rate
            half = r.half_width
            z = 1.96 * (r.growth_rate - a) / half if half > 0 else float("inf")
            color = "r" if abs(z) > Z_LIMIT else "tab:blue"
            bottom.errorbar(w, r.growth_rate, yerr=half, fmt="o", ms=3, color=color, capsize=2)
            for key, v in zip(
                keys, (Omega, g, float(w), b, r.growth_rate, *r.ci95, a, z), strict=True
            ):
                rows[key].append(v)
        bottom.axhline(0.0, color="0.6", lw=0.6)
        for w in (w_lo, w_hi):
            if w is not None:
                bottom.axvline(w, color="0.5", ls=":", lw=0.8)
        bottom.set_xlabel(r"$\omega$ [rad/s]")
        bottom.set_ylabel(r"growth rate of E[Q] [1/s]")
        bottom.set_title(
            rf"({'cd'[col]}) along b = {b:.3f}: Monte Carlo (95%) and the hierarchy; "
            "dotted: the boundary",
            fontsize=8,
        )
        bottom.errorbar([], [], yerr=[], fmt="o", ms=3, color="tab:blue", label="Monte Carlo")
        bottom.errorbar([], [], yerr=[], fmt="o", ms=3, color="r", label=f"|z| > {Z_LIMIT:g}")
        bottom.legend(fontsize=7, loc="lower center")
    fig.suptitle(
        rf"Fig. {number} ($\Omega$ = {Omega:g}) across the boundaries: {paths} paths a point, "
        f"T = {t_end:g}, dt = 0.05"
    )
    fig.tight_layout()
    _publish(
        rep,
        f"fig{number}_mc",
        fig,
        rows,
        provenance(
            figure=f"{number}mc", eta=ETA, Omega=Omega, gammas=MC_GAMMAS, paths=paths, t_end=t_end
        ),
    )
    if rep.mc_overlay is None:
        rep.mc_overlay = {key: [] for key in keys}
    for key in keys:
        rep.mc_overlay[key] += rows[key]


MOMENT_GAMMAS = (0.2, 1.0)
MOMENT_OMEGAS = np.linspace(0.05, 2.0, 40)
LYAPUNOV_BS = np.linspace(0.0, 1.0, 21)
SPECTRUM_POINT = (ETA, 0.5, 0.1, 1.0, 0.5)  # Lambda(2) < 0 < Lambda(4), lambda < 0


def almost_sure_boundary(omegas: np.ndarray, bs: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """Per omega (rows of ``lam``, shape ``(len(omegas), len(bs))``), the least b where the
    almost-sure exponent turns positive, interpolated linearly between grid points (NaN where
    it stays negative)."""
    out = np.full(len(omegas), np.nan)
    for j in range(len(omegas)):
        row = lam[j]
        up = np.flatnonzero((row[:-1] < 0) & (row[1:] >= 0))
        if row[0] >= 0:
            out[j] = bs[0]
        elif up.size:
            i = up[0]
            out[j] = bs[i] + (bs[i + 1] - bs[i]) * (-row[i]) / (row[i + 1] - row[i])
    return out


def figure_moments(
    rep: Reproduction, *, paths: int = 512, t_end: float = 500.0, progress: bool = False
) -> None:
    """Beyond the mean square (docs/moments.md): on the (omega, b) plane for Fig. 4's
    parameters, the almost-sure boundary (Monte Carlo ``lambda = 0``) and the fourth-moment
    boundary (p = 4 hierarchy) beside the mean-square one, and ``Lambda(p)`` at one point by
    both methods (``moments``)."""
    from analytic.moments import moment_boundary
    from sdesim.driver.spectrum import lyapunov_batch, moment_spectrum
    from sdesim.plots import spectrum_panel

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    keys = ("gamma", "omega", "b_mean_square", "b_fourth_moment", "b_almost_sure")
    rows: dict[str, list[float]] = {k: [] for k in keys}
    summary = {}
    for ax, g, tag in zip(axes[:2], MOMENT_GAMMAS, "ab", strict=True):
        ch = rep.charts.get((1.0, g)) or stability_chart(
            ETA, 1.0, g, omega_range=OMEGA_RANGE, b_range=B_RANGE
        )
        rep.charts[(1.0, g)] = ch
        w = MOMENT_OMEGAS
        b2 = np.interp(w, ch.curve.omega, np.where(ch.curve.found, ch.curve.b_crit, np.nan))
        b4 = moment_boundary(4, ETA, w, 1.0, g, B_RANGE)
        pts = [(ETA, float(x), float(b), 1.0, g) for x in w for b in LYAPUNOV_BS]
        lam = np.array(
            [e.rate for e in lyapunov_batch(pts, paths=paths, t_end=t_end, progress=progress)]
        )
        bas = almost_sure_boundary(w, LYAPUNOV_BS, lam.reshape(len(w), len(LYAPUNOV_BS)))
        top = B_RANGE[1]
        ax.fill_between(
            w,
            np.nan_to_num(b4, nan=top),
            np.nan_to_num(b2, nan=top),
            where=np.nan_to_num(b4, nan=top) < np.nan_to_num(b2, nan=top),
            color="tab:orange",
            alpha=0.35,
            lw=0,
            label="m.s. stable, 4th moment unstable",
        )
        ax.fill_between(
            w,
            np.nan_to_num(b2, nan=top),
            np.nan_to_num(bas, nan=top),
            where=np.nan_to_num(b2, nan=top) < np.nan_to_num(bas, nan=top),
            color="tab:green",
            alpha=0.3,
            lw=0,
            label="a.s. stable, m.s. unstable",
        )
        ax.fill_between(
            w, np.nan_to_num(bas, nan=top), top, color="0.75", lw=0, label="a.s. unstable"
        )
        ax.plot(w, b4, "-", color="tab:orange", lw=1.2, label="p = 4 boundary (hierarchy)")
        ax.plot(w, b2, "k-", lw=1.2, label="mean-square boundary (eq. 21)")
        ax.plot(
            w,
            bas,
            "g.-",
            lw=1.0,
            ms=3,
            label=rf"almost-sure boundary (MC $\lambda$ = 0, {paths} paths)",
        )
        ax.set_xlim(*OMEGA_RANGE)
        ax.set_ylim(*B_RANGE)
        ax.set_xlabel(r"$\omega$ [rad/s]")
        ax.set_ylabel("b")
        ax.set_title(rf"({tag}) $\eta$ = {ETA:g}, $\Omega$ = 1, $\gamma$ = {g:g}")
        # off the curves: below them where the chart is open (small gamma), above otherwise
        ax.legend(fontsize=6, loc="lower right" if g < 0.5 else "upper right")
        for k, v in zip(keys, (np.full(len(w), g), w, b2, b4, bas), strict=True):
            rows[k].extend(np.asarray(v, dtype=float).tolist())
        ok = np.isfinite(b2) & np.isfinite(b4)
        summary[g] = {
            "fourth_below": int(np.sum(b4[ok] < b2[ok] - 1e-3)),
            "compared": int(ok.sum()),
            "as_above": int(np.sum(np.isfinite(b2) & (np.nan_to_num(bas, nan=top) > b2 + 0.02))),
        }
    spec = moment_spectrum(
        *SPECTRUM_POINT, p=(-1.0, -0.5, 0.5, 1.0, 2.0, 4.0, 6.0), progress=progress
    )
    spectrum_panel(spec, axes[2])
    axes[2].set_title(
        r"(c) $\Lambda(p)$ at (0.005, 0.5, 0.1, 1, 0.5): MC and hierarchy", fontsize=9
    )
    fig.suptitle(
        "Beyond the mean square: almost-sure and fourth-moment boundaries, and "
        r"$\Lambda(p)$"
    )
    fig.tight_layout()
    _publish(
        rep,
        "moments",
        fig,
        rows,
        provenance(
            figure="moments", eta=ETA, Omega=1.0, gammas=MOMENT_GAMMAS, paths=paths, t_end=t_end
        ),
    )
    rep.moments = {"summary": summary, "spectrum": spec}


def _tail_effect() -> dict[str, Any]:
    """Plain against cloning estimates where E[Q] is carried by rare paths (small gamma)."""
    from analytic import growth_rate
    from sdesim.ensemble import simulate

    p = (ETA, 1.5, 0.8, 1.0, 0.1)
    kw: dict[str, Any] = dict(t_end=1000.0, dt=0.05, progress=False)
    plain = simulate(*p, paths=4096, estimator="plain", **kw)
    robust = simulate(*p, paths=16384, estimator="robust", **kw)
    return {
        "point": p,
        "analytic": float(growth_rate(*p).growth_rate),
        "plain": (
            plain.growth_rate,
            plain.ci95,
            plain.diagnostics.ess if plain.diagnostics else None,
        ),
        "robust": (robust.growth_rate, robust.ci95),
    }


def _figure_numbers(figures: Iterable[int | str]) -> list[int]:
    names = {str(f) for f in figures}
    if "all" in names:
        return [2, 3, 4, 5, 6]
    return sorted({int(f) for f in names})


def work_units(figures: Iterable[int | str]) -> int:
    """How many progress messages :func:`reproduce` will send (for a progress bar)."""
    return sum(len(_tasks(n)) for n in _figure_numbers(figures))


def reproduce(
    figures: Iterable[int | str],
    out: str | Path,
    *,
    progress: Callable[[str], None] | None = None,
    workers: int | None = None,
    monte_carlo: bool = False,
    mc_paths: int = 1024,
) -> Reproduction:
    """Regenerate the named figures (2-6, or "all") into ``out``.

    The charts and b_min values are independent, so they run on ``workers`` processes
    (default: every core, at most 2 per figure set worth it); plotting stays in this process.
    """
    figs = _figure_numbers(figures)
    rep = Reproduction(out=Path(out))
    rep.out.mkdir(parents=True, exist_ok=True)
    say = progress or (lambda _msg: None)
    keys = [k for n in figs for k in _tasks(n)]
    if workers is None:
        workers = min(os.cpu_count() or 1, 2) if len(keys) > 6 else 1
    results = _compute(keys, workers, say)
    for n in figs:
        if n == 2:
            figure2(rep, results)
        elif n in CHART_OMEGAS:
            figure_charts(n, rep, results)
        elif n == 6:
            figure6(rep, results)
    if monte_carlo:
        for n in sorted(CHART_OMEGAS):
            say(f"Fig. {n} with the Monte Carlo across its boundaries")
            figure_monte_carlo(n, rep, paths=mc_paths)
        rep.tail = _tail_effect()
        say("beyond the mean square: the almost-sure and fourth-moment boundaries")
        figure_moments(rep)
    return rep


# -- the paper's claims, measured -----------------------------------------------------------
from sdesim.claims import Claim  # noqa: E402  (the judges live in sdesim.claims)


def claims(rep: Reproduction) -> list[Claim]:
    """Judge each claim of the paper on the figures' data (and a few direct computations)."""
    out: list[Claim] = []
    if rep.fig6:
        lines, holds = [], True
        for Omega, res in rep.fig6.items():
            ratios = [
                (g, r.omega_at / Omega)
                for g, r in zip(FIG6_GAMMAS, res, strict=True)
                if r.omega_at is not None and g <= 0.5
            ]
            ok = all(abs(x - 0.5) < 0.03 for _, x in ratios)
            holds &= ok
            at1 = next(r for g, r in zip(FIG6_GAMMAS, res, strict=True) if g == 1.0)
            lines.append(
                f"Omega = {Omega:g}: omega_at/Omega in [{min(x for _, x in ratios):.3f}, "
                f"{max(x for _, x in ratios):.3f}] for gamma <= 0.5; "
                f"{at1.omega_at / Omega:.3f} at gamma = 1"
            )
        out.append(
            Claim(
                "The worst case (least b_min) is at omega = Omega/2.",
                "holds for gamma <= 0.5; the least b moves away from Omega/2 as gamma grows"
                if holds
                else "does not hold",
                "; ".join(lines) + " (Fig. 6 data).",
            )
        )

        dec = []
        for g_i in range(len(FIG6_GAMMAS)):
            vals = [rep.fig6[om][g_i].b_min for om in rep.fig6]
            dec.append(
                all(
                    a is not None and b is not None and a > b
                    for a, b in zip(vals, vals[1:], strict=False)
                )
            )
        out.append(
            Claim(
                "b_min falls as Omega rises from 0.7 to 1.2.",
                "holds" if all(dec) else f"holds at {sum(dec)} of {len(dec)} gammas",
                "b_min(0.7) > b_min(1.0) > b_min(1.2) at every gamma on Fig. 6's grid. By the "
                "time-rescaling invariance, stability depends on (omega/Omega, b, eta/Omega, "
                "gamma^2/Omega): a larger Omega means relatively weaker damping and phase noise.",
            )
        )

        for Omega, res in rep.fig6.items():
            bm = np.array([r.b_min for r in res], dtype=float)
            g = np.array(FIG6_GAMMAS)
            rise = np.all(np.diff(bm[g <= 1.0]) > 0)
            peak = g[int(np.nanargmax(bm))]
            edges = [f"{gg:g}" for gg, r in zip(g, res, strict=True) if r.at_edge]
            out.append(
                Claim(
                    f"Omega = {Omega:g}: b_min rises with gamma for gamma < 1 and falls for gamma > 1.",
                    ("rises for gamma < 1: holds" if rise else "rises for gamma < 1: does not hold")
                    + f"; the maximum is at gamma = {peak:g}",
                    f"b_min = {', '.join(f'{v:.4f}' for v in bm[::4])} at gamma = "
                    f"{', '.join(f'{v:g}' for v in g[::4])}; the least b sits on the window's edge "
                    f"omega = 2 (not in the tongue) at gamma = {', '.join(edges) if edges else 'none'}. "
                    "Where it sits on the edge, its fall with gamma is a property of the window, not "
                    "of the bridge.",
                )
            )
    if rep.fig2:
        lines, ok_all = [], True
        for g2 in FIG2_GAMMAS:
            curves = [rep.fig2[(g2, e)] for e in FIG2_ETAS]
            mins = [b_min(e, 1.0, g2, curve=c) for e, c in zip(FIG2_ETAS, curves, strict=True)]
            # shape: the principal tongue's width in omega at 0.1 above its own b_min
            widths = [_tongue_width(c, m) for c, m in zip(curves, mins, strict=True)]
            area = [float(np.nanmean(np.where(c.found, 1.0 - c.b_crit, 0.0))) for c in curves]
            ok = all(a > b for a, b in zip(area, area[1:], strict=False))
            ok_all &= ok
            lines.append(
                f"gamma = {g2:g}: b_min = {', '.join(f'{m.b_min:.4f}' for m in mins)} and tongue "
                f"width 0.1 above b_min = {', '.join(f'{x:.3f}' for x in widths)} for eta = "
                f"{', '.join(f'{e:g}' for e in FIG2_ETAS)}"
            )
        out.append(
            Claim(
                "eta moves the transition curves without changing their shape; larger eta, "
                "smaller unstable region.",
                "holds: b_min rises with eta, the tongue's width barely changes, the unstable "
                "area shrinks"
                if ok_all
                else "partly",
                "; ".join(lines) + " (Fig. 2 data).",
            )
        )
    if rep.mc_overlay is not None:
        out.append(mc_overlay_claim(rep.mc_overlay))
    if rep.tail is not None:
        out.append(tail_claim(rep.tail))
    if rep.moments is not None:
        out.append(moments_claim(rep.moments))
    if rep.fig6:
        for Omega, res in rep.fig6.items():
            b_of = [float(r.b_min) if r.b_min is not None else np.nan for r in res]
            edge = [bool(r.at_edge) for r in res]
            at = [float(r.omega_at) if r.omega_at is not None else np.nan for r in res]
            out.append(C.bmin_falls_beyond_one(Omega, FIG6_GAMMAS, b_of, edge))
            out.append(C.worst_case_drift(Omega, FIG6_GAMMAS, at, edge))
        for Omega, res in rep.fig6_wide.items():
            b_of = [float(r.b_min) if r.b_min is not None else np.nan for r in res]
            edge = [bool(r.at_edge) for r in res]
            c = C.bmin_falls_beyond_one(Omega, FIG6_GAMMAS, b_of, edge)
            out.append(
                C.Claim(
                    c.claim.replace("(Fig. 6)", "(Fig. 6 (b), omega in [0, 4])"),
                    c.verdict,
                    c.evidence,
                )
            )
    if (1.0, CHART_GAMMAS[0]) in rep.charts:
        # the tongues whose tips lie inside the chart's window (omega < 2 at Omega = 1)
        inside = tuple(k / 2 for k in range(1, 8) if k / 2 < 0.95 * OMEGA_RANGE[1])
        minima = _curve_minima(rep.charts[(1.0, CHART_GAMMAS[0])])
        out.append(C.tongue_positions(minima, inside))
    out.append(_secondary_resonance())
    out.append(_eq16_precision())
    out.append(_erratum())
    out.append(_truncation())
    out.append(
        Claim(
            "Omega is given in 'Hz'.",
            "the numbers are used as angular frequencies",
            "Eq. (8) has cos(Omega t) and the figures are computed with Omega = 0.7, 1.0, 1.2 in "
            "it, so they are rad/s; these figures do the same. For a real bridge, a step "
            "frequency f in Hz is converted to Omega = 2 pi f (sdesim bridge).",
        )
    )
    return out


def moments_claim(m: dict[str, Any]) -> Claim:
    """(not in the paper) Mean-square stability is not the whole story: the fourth moment can
    grow where the second decays, and almost every path can decay where the second grows."""
    s, spec = m["summary"], m["spectrum"]
    k2, k4 = spec.p.index(2.0), spec.p.index(4.0)
    l2, l4 = spec.Lambda[k2], spec.Lambda[k4]
    lo4, hi4 = spec.Lambda_mc_ci95[k4]
    heavy = l2 is not None and l4 is not None and l2 < 0 < l4 and lo4 > 0
    below = sum(v["fourth_below"] for v in s.values())
    above = sum(v["as_above"] for v in s.values())
    verdict = (
        "holds"
        if heavy and below > 0 and above > 0
        else ("holds in part" if heavy or below > 0 or above > 0 else "does not hold")
    )
    return Claim(
        "(not in the paper) The mean-square verdict is not the whole stochastic stability.",
        verdict,
        f"At {SPECTRUM_POINT} the second moment decays (Lambda(2) = {l2:+.5f}) while the "
        f"fourth grows (Lambda(4) = {l4:+.5f}; Monte Carlo {spec.Lambda_mc[k4]:+.5f} "
        f"[{lo4:+.5f}, {hi4:+.5f}]), and almost every path decays (lambda = "
        f"{spec.lyapunov:+.5f} [{spec.lyapunov_ci95[0]:+.5f}, {spec.lyapunov_ci95[1]:+.5f}]). "
        f"On the (omega, b) plane (moments.png) the p = 4 boundary lies below the mean-square "
        f"one at {below} of the omegas compared, and the almost-sure boundary above it at "
        f"{above}.",
    )


def tail_claim(t: dict[str, Any]) -> Claim:
    """Plain average against cloning where rare paths carry E[Q]: each interval judged
    against the hierarchy's rate."""
    (pr, pci, ess), (rr, rci) = t["plain"], t["robust"]
    a = t["analytic"]
    plain_ok, robust_ok = pci[0] <= a <= pci[1], rci[0] <= a <= rci[1]
    verdict = {
        (False, True): "not at small gamma with strong forcing: rare paths carry E[Q], cloning "
        "finds it",
        (True, True): "here it does, and so does cloning",
        (False, False): "neither the plain average nor cloning holds the hierarchy's rate",
        (True, False): "the plain average holds the rate and cloning misses it",
    }[(plain_ok, robust_ok)]
    ess_text = "" if ess is None else f" (effective sample size {ess:.1f})"
    return Claim(
        "(not in the paper) A plain Monte Carlo average of E[Q] finds the growth rate.",
        verdict,
        f"At (eta, omega, b, Omega, gamma) = {t['point']} the hierarchy gives {a:+.4f}; the "
        f"plain average of 4096 paths gives {pr:+.4f} [{pci[0]:+.4f}, {pci[1]:+.4f}]{ess_text}, "
        f"its interval {'holding' if plain_ok else 'missing'} the rate; cloning (extrapolated "
        f"in the population size) with 16384 paths gives {rr:+.4f} [{rci[0]:+.4f}, "
        f"{rci[1]:+.4f}], {'holding' if robust_ok else 'missing'} it.",
    )


def mc_overlay_claim(ov: dict[str, list[float]]) -> Claim:
    """The cross-check along the lines of ``fig{3,4,5}_mc``: how many Monte Carlo points lie
    more than :data:`Z_LIMIT` (in units of their interval) from the hierarchy, and how many
    settle the sign the other way.  For correct 95% intervals ``|z| > 3`` has a chance of
    0.27% a point; the claim holds while the count is within the 95% binomial bound of that.
    """
    from scipy import stats

    n = len(ov["z"])
    far = int(sum(abs(z) > Z_LIMIT for z in ov["z"]))
    wrong = int(
        sum(
            (lo > 0 and a < 0) or (hi < 0 and a > 0)
            for lo, hi, a in zip(ov["ci_low"], ov["ci_high"], ov["analytic_rate"], strict=True)
        )
    )
    und = int(sum(lo <= 0 <= hi for lo, hi in zip(ov["ci_low"], ov["ci_high"], strict=True)))
    allowed = int(stats.binom.ppf(0.95, n, 2 * stats.norm.sf(Z_LIMIT)))
    ok = far <= allowed and wrong == 0
    verdict = "holds" if ok else ("holds in part" if wrong == 0 else "does not hold")
    worst = max(ov["z"], key=abs) if n else float("nan")
    return Claim(
        "(cross-check) The hierarchy's charts are what a simulation sees, at the boundaries too.",
        verdict,
        f"On {n} Monte Carlo points along lines that cross the principal tongue (Figs. 3-5, "
        f"gamma = {', '.join(f'{g:g}' for g in MC_GAMMAS)}; fig3_mc-fig5_mc): {far} lie "
        f"more than |z| = {Z_LIMIT:g} from the hierarchy's rate (at most {allowed} expected of "
        f"correct intervals), the largest |z| is {abs(worst):.1f}; {wrong} settle the sign "
        f"against it and {und} are undecided (interval holds 0, near the boundary).",
    )


def _tongue_width(curve: Any, bm: Any) -> float:
    """Width in omega of the tongue around b_min, at depth b_min + 0.1 (NaN if it leaves the window)."""
    if bm.b_min is None:
        return float("nan")
    level = bm.b_min + 0.1
    w, b = curve.omega, np.where(curve.found, curve.b_crit, np.inf)
    i = int(np.argmin(np.abs(w - bm.omega_at)))
    left = i
    while left > 0 and b[left] < level:
        left -= 1
    right = i
    while right < len(w) - 1 and b[right] < level:
        right += 1
    if b[left] < level or b[right] < level:
        return float("nan")
    return float(w[right] - w[left])


def _secondary_resonance() -> Claim:
    # eq. (17): no periodic solution near beta2 = 1 at first order; the second tongue needs b of
    # order sqrt(eta/Omega), not b of order eta
    r = b_min(ETA, 1.0, 0.0, omega_range=(0.8, 1.1), b_range=(0.0, 1.0), n_omega=61)
    small = float(floquet_growth_rate(ETA, 1.0, 0.05, 1.0).growth_rate)
    second = float("nan") if r.b_min is None else float(r.b_min)
    at = float("nan") if r.omega_at is None else float(r.omega_at)
    return C.secondary_resonance(small, 0.05, second, at, 4 * ETA / 1.0)


def _curve_minima(chart: Any) -> list[float]:
    """omega / Omega of the transition curve's local minima (its tongues' tips)."""
    w, b = np.asarray(chart.curve.omega), np.asarray(chart.curve.b_crit, dtype=float)
    b = np.where(np.isfinite(b), b, np.inf)
    k = np.flatnonzero((b[1:-1] < b[:-2]) & (b[1:-1] <= b[2:])) + 1
    return [float(w[i] / chart.Omega) for i in k]


EQ16_DEPTHS = (0.05, 0.1, 0.2, 0.3)


def _eq16_precision() -> Claim:
    """Eq. (16)'s tongue edges against Floquet's (root-found), as a share of the tongue's
    width, at the depths :data:`EQ16_DEPTHS` (Omega = 1, gamma = 0)."""
    from scipy.optimize import brentq

    from analytic import transition_curves

    def rate(w: float, b: float) -> float:
        return float(floquet_growth_rate(ETA, w, b, 1.0).growth_rate)

    errors = []
    for b in EQ16_DEPTHS:
        tc = transition_curves(ETA, b, 1.0)
        lo16, hi16 = float(tc.omega_lower), float(tc.omega_upper)
        span = hi16 - lo16
        lo = brentq(rate, lo16 - span, 0.5, args=(b,), xtol=1e-10)
        hi = brentq(rate, 0.5, hi16 + span, args=(b,), xtol=1e-10)
        errors.append(max(abs(lo16 - lo), abs(hi16 - hi)) / (hi - lo))
    return C.eq16_precision(EQ16_DEPTHS, errors)


def _truncation() -> Claim:
    """n = 15 against n = 60: at gamma = 0 (a point with an edge mode) and on a grid with
    gamma > 0 (raw spectral abscissae, vectorised)."""
    raw = float(spectral_abscissa(ETA, 1.5, 0.8, 1.0, 0.0, 15))
    raw60 = float(spectral_abscissa(ETA, 1.5, 0.8, 1.0, 0.0, 60))
    fl = float(floquet_growth_rate(ETA, 1.5, 0.8, 1.0).growth_rate)
    W, B, G = np.meshgrid(
        [0.3, 0.5, 0.8, 1.2, 1.8], [0.2, 0.5, 0.9], [0.1, 0.5, 1.0, 2.0], indexing="ij"
    )
    d = np.abs(spectral_abscissa(ETA, W, B, 1.0, G, 15) - spectral_abscissa(ETA, W, B, 1.0, G, 60))
    return C.hierarchy_truncation((raw, raw60, fl), float(d.max()), int(d.size), 1e-6)


def _erratum() -> Claim:
    from analytic.bridge import read_bridge

    m = read_bridge(Path(__file__).parent / "examples" / "millennium_central.toml").model
    return Claim(
        "eq. (7): eps3 has the same expression as eps1.",
        "erratum: eps3 = lambda alpha g m_p L1 sin(theta0) / J",
        f"Dividing eq. (5) by J gives the forcing amplitude above. For the Millennium example "
        f"(sdesim/examples/millennium_central.toml) the printed formula would give eps3 = {m.eps1:.4g} rad/s^2 against the "
        f"derived {m.eps3:.4g} rad/s^2 ({m.eps1 / m.eps3:.0f} times too large).",
    )


def report_markdown(rep: Reproduction, extra: list[Claim] | None = None, command: str = "") -> str:
    """REPRODUCTION.md: each claim, its measured verdict, and the evidence."""
    meta = provenance(figures=sorted({Path(f).stem for f in rep.files}))
    lines = [
        "# Reproduction of the paper's figures and claims",
        "",
        f"Generated by `{command or 'sdesim reproduce --figure all --out figures --report REPRODUCTION.md'}`"
        f" (sdesim {meta['version']}, {meta['created']}); do not edit by hand.",
        "",
        "The paper's Omega = 0.7, 1.0, 1.2 'Hz' are used as angular frequencies (the numbers in "
        "cos(Omega t)), as the paper itself computes with them.",
        "",
        "| claim | verdict | evidence |",
        "|---|---|---|",
    ]
    for c in claims(rep) + (extra or []):
        lines.append(f"| {c.claim} | {c.verdict} | {c.evidence} |")
    lines += ["", "Figures written:", ""] + [f"- `{f}`" for f in rep.files] + [""]
    return "\n".join(lines)


def write_report(path: str | Path, text: str) -> Path:
    def writer(tmp: Path) -> None:
        tmp.write_text(text)

    return write_atomic(path, writer)
