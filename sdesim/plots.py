"""Matplotlib drawings of the analytic and Monte Carlo results (no numerics here)."""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")  # files only: the tool runs headless on servers and in CI
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

__all__ = [
    "B_LABEL",
    "bmin_text",
    "plot_almost_sure",
    "plot_chart",
    "plot_spectrum",
    "plot_system_chart",
    "plt",
    "spectrum_panel",
]

#: The averaging boundary is drawn up to this gamma: within 3 % of the hierarchy there (0.2 %
#: for gamma <= 0.5), 20-25 % off at gamma = 1.5-2 (docs/hierarchy.md); and only near the
#: principal resonance, |omega - Omega/2| <= AVERAGING_HALF_SPAN Omega, where first-order
#: averaging holds (its ends are marked, so the stop is seen to be a choice).
AVERAGING_MAX_GAMMA = 1.0
AVERAGING_HALF_SPAN = 0.25
#: Eq. (16) is the gamma = 0 perturbation curve: drawn where the charted tongue still follows
#: it (gamma <= 0.2; at gamma = 0.5 b_min is already five times its tip 4 eta / Omega) and up
#: to b = 0.3, where its edges are within 7 % of the tongue's width (REPRODUCTION.md, eq. 16).
EQ16_MAX_GAMMA = 0.2
EQ16_MAX_B = 0.3


def bmin_text(bm: Any) -> str:
    """b_min and where it sits, in words for a title ("at the window's edge" where it does)."""
    if bm.b_min is None:
        return "no instability in the window"
    if bm.at_edge:
        return rf"$b_{{min}}$ = {bm.b_min:.4f} at the window's edge $\omega$ = {bm.omega_at:g}"
    return rf"$b_{{min}}$ = {bm.b_min:.4f} at $\omega$ = {bm.omega_at:.3f}"


def _curve_to_top(w: np.ndarray, b: np.ndarray, top: float) -> tuple[np.ndarray, np.ndarray]:
    """The transition curve with each branch carried to the window's top ``b = top``: where the
    curve leaves the window between two omegas, the crossing is put in by linear extrapolation
    of the branch's last two points (clipped to that omega interval)."""
    found = np.isfinite(b)
    ws, bs = [], []
    for k in range(len(w)):
        if found[k] and k > 0 and not found[k - 1] and k + 1 < len(w) and found[k + 1]:
            slope = (b[k + 1] - b[k]) / (w[k + 1] - w[k])
            x = w[k] + (top - b[k]) / slope if slope != 0 else w[k - 1]
            ws.append(float(np.clip(x, w[k - 1], w[k])))
            bs.append(top)
        ws.append(float(w[k]))
        bs.append(float(b[k]))
        if found[k] and k + 1 < len(w) and not found[k + 1] and k > 0 and found[k - 1]:
            slope = (b[k] - b[k - 1]) / (w[k] - w[k - 1])
            x = w[k] + (top - b[k]) / slope if slope != 0 else w[k + 1]
            ws.append(float(np.clip(x, w[k], w[k + 1])))
            bs.append(top)
    return np.asarray(ws), np.asarray(bs)


def plot_chart(chart: Any, ax: Any = None, *, title: str | None = None, legend: bool = True) -> Any:
    """Draw a :class:`~analytic.mathieu_chart.StabilityChart`: the unstable region shaded above the
    transition curve found by root-finding (``fill_between`` on the curve itself, carried to the
    window's top), eq. (16) (for gamma <= :data:`EQ16_MAX_GAMMA`, b <= :data:`EQ16_MAX_B`) and,
    where it is valid, the averaging boundary overlaid, b_min marked and named in the title
    (after ``title``, or after the chart's parameters)."""
    if ax is None:
        _, ax = plt.subplots(figsize=(5.0, 4.0))
    c = chart.curve
    top = float(chart.grid_b[-1])
    b = np.where(c.found, np.asarray(c.b_crit, dtype=float), np.nan)
    w, bb = _curve_to_top(np.asarray(c.omega, dtype=float), b, top)
    inside = np.isfinite(bb)
    ax.fill_between(w, np.where(inside, bb, top), top, where=inside, color="0.8", lw=0)
    ax.plot(
        w,
        bb,
        "k-",
        lw=1.2,
        label=f"{c.method} (n = {c.truncation})" if c.method == "hierarchy" else "Floquet",
    )
    _overlays(chart, ax)
    bm = chart.bmin
    if bm.b_min is not None:
        ax.plot(
            [bm.omega_at], [bm.b_min], "o", mfc="none", mec="k", clip_on=False, zorder=4,
            label="$b_{min}$",
        )  # fmt: skip
    ax.set_xlim(chart.grid_omega[0], chart.grid_omega[-1])
    ax.set_ylim(chart.grid_b[0], top)
    ax.set_xlabel(r"$\omega$ [rad/s]")
    ax.set_ylabel(B_LABEL)
    head = (
        title
        if title is not None
        else rf"$\eta$ = {chart.eta:g}, $\Omega$ = {chart.Omega:g}, $\gamma$ = {chart.gamma:g}"
    )
    ax.set_title(f"{head}: {bmin_text(bm)}", fontsize=9)
    if legend:
        ax.legend(loc="upper right", fontsize=7, framealpha=0.8)
    return ax


def plot_system_chart(chart: Any, ax: Any = None, *, title: str = "") -> Any:
    """Draw a system's :class:`~analytic.systems.SystemChart` on its (x, y) plane: the region
    above the critical curve (found by root-finding) shaded as unstable, as :func:`plot_chart`
    does, the least critical y marked and named in the title (with "at the window's edge"
    where it sits there)."""
    if ax is None:
        _, ax = plt.subplots(figsize=(5.0, 4.0))
    c, least = chart.curve, chart.least
    top = float(chart.grid_y[-1])
    y = np.where(c.found, np.asarray(c.y_crit, dtype=float), np.nan)
    xs, ys = _curve_to_top(np.asarray(c.x_values, dtype=float), y, top)
    inside = np.isfinite(ys)
    ax.fill_between(xs, np.where(inside, ys, top), top, where=inside, color="0.8", lw=0)
    ax.plot(xs, ys, "k-", lw=1.2, label=f"critical {c.y} ({c.method})")
    if least.y_min is not None:
        ax.plot([least.x_at], [least.y_min], "o", mfc="none", mec="k", label=f"least {c.y}")
        where = "at the window's edge " if least.at_edge else ""
        what = f"least {c.y} = {least.y_min:.4g} {where}at {c.x} = {least.x_at:.4g}"
    else:
        what = "no instability in the window"
    ax.set_xlim(chart.grid_x[0], chart.grid_x[-1])
    ax.set_ylim(chart.grid_y[0], chart.grid_y[-1])
    ax.set_xlabel(c.x)
    ax.set_ylabel(c.y)
    ax.set_title(f"{title}\n{what}" if title else what, fontsize=9)
    ax.legend(loc="upper right", fontsize=7, framealpha=0.8)
    return ax


#: The y label of every chart on the (omega, b) plane.
B_LABEL = r"$b$ (depth of the parametric term)"


def _overlays(chart: Any, ax: Any) -> None:
    """Eq. (16) and the averaging boundary on a chart, each only where it means something."""
    if chart.gamma <= EQ16_MAX_GAMMA:
        tc = chart.eq16
        keep = np.asarray(tc.b) <= EQ16_MAX_B
        ax.plot(
            np.asarray(tc.omega_lower)[keep], np.asarray(tc.b)[keep], "r--", lw=0.9,
            label=f"eq. (16), $\\gamma$ = 0 (b $\\leq$ {EQ16_MAX_B:g})",
        )  # fmt: skip
        ax.plot(np.asarray(tc.omega_upper)[keep], np.asarray(tc.b)[keep], "r--", lw=0.9)
    if 0 < chart.gamma <= AVERAGING_MAX_GAMMA:
        near = np.abs(chart.grid_omega - 0.5 * chart.Omega) <= AVERAGING_HALF_SPAN * chart.Omega
        x, y = chart.grid_omega[near], chart.averaged_b[near]
        ax.plot(x, y, "b:", lw=0.9, label="averaging (asymptotic, near $\\Omega$/2)")
        ax.plot(x[[0, -1]], y[[0, -1]], "b|", ms=6, mew=0.9)  # where it is stopped


def plot_spectrum(r: Any, path: Any) -> Any:
    """Lambda(p) against p: the Monte Carlo with its 95% intervals, the analytic values, and
    the almost-sure exponent as the tangent at p = 0 (:mod:`sdesim.driver.spectrum`)."""
    from sdesim._io import save_figure

    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    spectrum_panel(r, ax)
    fig.tight_layout()
    out = save_figure(fig, path, dpi=150)
    plt.close(fig)
    return out


def spectrum_panel(r: Any, ax: Any) -> None:
    """Draw :func:`plot_spectrum`'s panel on ``ax``."""
    p = np.asarray(r.p)
    mc = np.asarray(r.Lambda_mc)
    lo = mc - np.asarray([c[0] for c in r.Lambda_mc_ci95])
    hi = np.asarray([c[1] for c in r.Lambda_mc_ci95]) - mc
    ax.errorbar(p, mc, yerr=[lo, hi], fmt="o", ms=4, capsize=2, label="Monte Carlo (95%)")
    have = [(q, v) for q, v in zip(r.p, r.Lambda, strict=True) if v is not None]
    if have:
        qa, va = zip(*have, strict=True)
        ax.plot(qa, va, "kx", ms=8, mew=1.5, label="analytic (moment hierarchy / Floquet)")
    span = np.linspace(min(p.min(), -0.5), max(p.max(), 0.5), 50)
    ax.plot(
        span,
        r.lyapunov * span,
        "g--",
        lw=0.9,
        label=rf"tangent at 0: $\lambda$ = {r.lyapunov:+.4g} (a.s. exponent)",
    )
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.axvline(0.0, color="0.6", lw=0.6)
    pr = r.params
    ax.set_title(
        rf"$\Lambda(p)$ at $\eta$ = {pr['eta']:g}, $\omega$ = {pr['omega']:g}, b = {pr['b']:g}, "
        rf"$\Omega$ = {pr['Omega']:g}, $\gamma$ = {pr['gamma']:g}",
        fontsize=9,
    )
    ax.set_xlabel("moment order p")
    ax.set_ylabel(r"$\Lambda(p)$ = growth rate of E|x|$^p$ [1/s]")
    ax.legend(fontsize=7, loc="upper left")


def plot_almost_sure(ax: Any, least: Any, top: float, *, shade: bool = True) -> Any:
    """The almost-sure boundary lambda = 0 over a chart drawn by :func:`plot_chart` or
    :func:`plot_system_chart` (``least``: :class:`analytic.almost_sure_plane.AlmostSureLeast`):
    the curve carried to the window's top, the region above it shaded darker (there both
    criteria say unstable; between the two curves the system is mean-square unstable but
    almost-surely stable), its least value marked, and the legend redrawn with both."""
    from matplotlib.patches import Patch

    c = least.curve
    y = np.where(c.found, np.asarray(c.y_crit, dtype=float), np.nan)
    xs, ys = _curve_to_top(np.asarray(c.x_values, dtype=float), y, top)
    inside = np.isfinite(ys)
    if shade:
        ax.fill_between(xs, np.where(inside, ys, top), top, where=inside, color="0.55", lw=0)
    what = (
        f"Galerkin J = {c.truncation[0]}, M = {c.truncation[1]}"
        if c.method == "angular"
        else c.method
    )
    ax.plot(xs, ys, "-", color="tab:blue", lw=1.4, label=rf"almost-sure, $\lambda$ = 0 ({what})")
    if least.y_min is not None:
        ax.plot(
            [least.x_at], [least.y_min], "s", mfc="none", mec="tab:blue", clip_on=False,
            zorder=4, label=f"least almost-sure {least.y_min:.4g}",
        )  # fmt: skip
    handles, labels = ax.get_legend_handles_labels()
    if shade:
        handles += [Patch(color="0.8"), Patch(color="0.55")]
        labels += ["mean-square unstable only", "unstable by both criteria"]
    ax.legend(handles, labels, loc="upper right", fontsize=6, framealpha=0.85)
    return ax
