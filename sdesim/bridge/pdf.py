"""The bridge report's one page (docs/bridge.md): a table of the numbers and four panels, one
function each, drawn from a :class:`~sdesim.bridge.report.BridgeReport` (drawing only; every
number is the report's)."""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from analytic.bridge import COMFORT_CLASSES, LOCK_IN_ACCELERATION, ModeAssessment
from sdesim.plots import plt

if TYPE_CHECKING:
    from sdesim.bridge.report import BridgeReport

__all__ = [
    "comfort_panel",
    "crowds_panel",
    "plot_bridge",
    "response_panel",
    "synchrony_panel",
    "table_panel",
]

_HEAD = (
    "mode",
    "f [Hz]",
    "zeta",
    "crowd",
    "Arup",
    "this\nmodel",
    "synchrony\n(simulated)",
    "zeta\nneeded",
    "peak a\n[m/s$^2$]",
    "comfort",
)


def _row(m: ModeAssessment, r: BridgeReport) -> list[str]:
    """One mode's cells of the table."""
    crit = list(m.critical_pedestrians.values())
    s = r.sweep if r.sweep is not None and r.sweep.mode == m.bridge.mode else None
    sync = "-" if s is None else f"{s.theory:.0f}" + (f" ({s.onset:.0f})" if s.onset else "")
    acc = m.peak_acceleration
    return [
        m.bridge.mode,
        f"{m.bridge.model.omega / (2 * np.pi):.3f}",
        f"{m.bridge.damping_ratio:.4f}",
        f"{m.pedestrians:.0f}",
        f"{m.arup_critical_pedestrians:.1f}",
        f"{min(crit):.1f}" if max(crit) - min(crit) < 0.05 else f"{min(crit):.1f}-{max(crit):.1f}",
        sync,
        f"{max(m.required_damping_ratio.values()):.3f}",
        "unstable" if not np.isfinite(acc) else f"{acc:.3g}",
        m.comfort_class.split(" (")[0].split(":")[0],
    ]


def table_panel(ax: Any, r: BridgeReport) -> None:
    """Every mode's numbers, and the unsourced inputs."""
    ax.axis("off")
    widths = [0.17] + [0.092] * (len(_HEAD) - 1)
    cells = [_row(m, r) for m in r.modes]
    t = ax.table(
        cellText=cells, colLabels=_HEAD, loc="upper center", cellLoc="center", colWidths=widths
    )
    t.auto_set_font_size(False)
    t.set_fontsize(6.5)
    t.scale(1.0, 1.7)
    for (row, _c), cell in t.get_celld().items():
        if row == 0:
            cell.set_height(cell.get_height() * 1.6)
    ax.set_title(f"{r.bridge.name}: lateral stability under the crowd (sdesim bridge)", fontsize=10)
    note = (
        "crowd N: walkers on the mode's span; this model: eq. (8) with the walkers' damping "
        "k p N / M, over the file's gammas; comfort: HiVoSS (2008) lateral classes."
    )
    if r.file.unsourced:
        listed = "UNSOURCED inputs (estimates, defaults): " + ", ".join(r.file.unsourced)
        # matplotlib's wrap=True wraps at the figure's edge only when the text starts there;
        # wrapped here at a width that fits the page at this size
        note += "\n" + "\n".join(textwrap.wrap(listed, 190))
    if r.file.stale_sources:
        stale = "STALE source entries (keys the file does not give): "
        note += "\n" + "\n".join(textwrap.wrap(stale + ", ".join(r.file.stale_sources), 190))
    ax.text(0.0, 0.02, note, fontsize=5, transform=ax.transAxes, va="bottom")


def crowds_panel(ax: Any, r: BridgeReport) -> None:
    """(a) Each mode's critical crowds (Arup, this model, synchrony) and the file's crowd."""
    x = np.arange(len(r.modes))
    arup = [m.arup_critical_pedestrians for m in r.modes]
    comb = [min(m.critical_pedestrians.values()) for m in r.modes]
    crowd = [m.pedestrians for m in r.modes]
    ax.bar(x - 0.2, arup, 0.4, color="tab:purple", label="Arup, 8 pi f zeta M / k")
    ax.bar(x + 0.2, comb, 0.4, color="tab:blue", label="this model (least over gamma)")
    ax.scatter(x, crowd, marker="_", s=300, color="tab:green", zorder=3, label="crowd in the file")
    have = [(i, w) for i, w in enumerate(r.walkers) if w is not None]
    if have:
        i, w = zip(*have, strict=True)
        lo = [c.estimate - c.ci95[0] for c in w]
        hi = [c.ci95[1] - c.estimate for c in w]
        ax.errorbar(
            np.array(i) + 0.2,
            [c.estimate for c in w],
            yerr=[lo, hi],
            fmt="o",
            ms=3,
            color="k",
            capsize=2,
            label="walker by walker (Monte Carlo, 95%)",
        )
    s = r.sweep
    if s is not None:
        k = r.file.mode_names.index(s.mode) + 0.2
        ax.scatter(
            [k],
            [s.theory],
            marker="*",
            s=80,
            color="tab:orange",
            zorder=4,
            label="synchrony, closed form",
        )
        if s.onset is not None:
            ax.scatter(
                [k],
                [s.onset],
                marker="x",
                s=40,
                color="tab:orange",
                zorder=4,
                label="synchrony, simulated onset",
            )
    ax.set_xticks(x, [m.bridge.mode for m in r.modes], rotation=20, fontsize=7)
    ax.set_yscale("log")
    tops = [*arup, *comb, *crowd]
    ax.set_ylim(0.7 * min(tops), 2.0 * max(tops))
    ax.set_ylabel("critical crowd [walkers]")
    ax.set_title("(a) critical crowd per mode", fontsize=9)
    ax.legend(fontsize=5.5, loc="upper left", framealpha=0.9)


def _comfort_bands(ax: Any, top: float) -> None:
    """The comfort classes as shaded bands up to ``top``, named at the right."""
    lo = 0.0
    shades = ("#e8f5e9", "#fffde7", "#fff3e0", "#ffebee")
    for c, col in zip(COMFORT_CLASSES, shades, strict=True):
        hi = min(c.upper, top)
        ax.axhspan(lo, hi, color=col, lw=0)
        ax.text(
            1.0,
            min((lo + hi) / 2, top),
            c.name,
            fontsize=5.5,
            transform=ax.get_yaxis_transform(),
            ha="right",
            va="center",
        )
        lo = c.upper
        if lo >= top:
            break


def comfort_panel(ax: Any, r: BridgeReport) -> None:
    """(b) The selected mode's peak acceleration against the comfort classes as the crowd
    grows (the report's :class:`~analytic.bridge.ComfortCurve`)."""
    c, sel = r.comfort, r.selected
    top = 1.2  # the classes up to "unacceptable"; the curve leaves the window near N*
    _comfort_bands(ax, top)
    ax.plot(
        c.pedestrians,
        c.peak_acceleration_m_s2,
        "k-",
        lw=1.2,
        label=rf"peak acceleration, $\gamma$ = {c.gamma:g}",
    )
    ax.axhline(LOCK_IN_ACCELERATION, color="tab:red", ls="--", lw=0.8, label="lock-in trigger")
    ax.axvline(c.critical_pedestrians, color="tab:blue", ls=":", lw=1, label="critical crowd")
    right = 1.6 * c.critical_pedestrians  # the approach to N*; a larger crowd is pointed at
    if sel.pedestrians <= right:
        ax.axvline(sel.pedestrians, color="tab:green", lw=1, label="crowd in the file")
    else:
        ax.annotate(
            f"crowd in the file: {sel.pedestrians:.0f}",
            xy=(right, 0.7),
            xytext=(0.62 * right, 0.7),
            fontsize=6,
            color="tab:green",
            va="center",
            arrowprops=dict(arrowstyle="->", color="tab:green"),
        )
    ax.set_xlim(0, right)
    ax.set_ylim(0, top)
    ax.set_xlabel("walkers on the span")
    ax.set_ylabel("peak lateral acceleration [m/s$^2$]")
    ax.set_title(f"(b) {r.bridge.mode}: comfort as the crowd grows", fontsize=9)
    ax.legend(fontsize=5.5, loc="upper left", framealpha=0.9)


def response_panel(ax: Any, r: BridgeReport) -> None:
    """(c) The selected mode's forced response up to the end of the linear range."""
    ax.set_title(f"(c) {r.bridge.mode}: forced response, eq. (6)", fontsize=9)
    resp = r.response
    if resp is None:
        ax.axis("off")
        ax.text(0.5, 0.5, "forced response not run (--no-response)", ha="center", fontsize=8)
        return
    for label, mm in resp.rms_mm.items():
        ax.semilogy(
            resp.times_s[1:], mm[1:], lw=1, label=f"{label}, {resp.pedestrians:.0f} pedestrians"
        )
    ax.axhline(
        resp.linear_limit_mm, color="k", ls="--", lw=0.8, label="end of the linear model's range"
    )
    ax.set_xlabel("t [s]")
    ax.set_ylabel("RMS lateral displacement [mm]")
    ax.legend(fontsize=5.5, loc="lower right", framealpha=0.9)


def synchrony_panel(ax: Any, r: BridgeReport) -> None:
    """(d) The synchrony model's crowd sweep, its threshold, closed form and onset."""
    ax.set_title("(d) synchrony model (Strogatz et al. 2005)", fontsize=9)
    s = r.sweep
    if s is None:
        ax.axis("off")
        ax.text(0.5, 0.5, "no [synchrony] section", ha="center", fontsize=8)
        return
    n, e, ci = np.array(s.pedestrians, float), np.array(s.excess), np.array(s.excess_ci95)
    ax.errorbar(
        n,
        e,
        yerr=[e - ci[:, 0], ci[:, 1] - e],
        fmt="o",
        ms=3,
        color="k",
        label="simulated, 95% interval",
    )
    ax.axhline(s.threshold, color="0.5", ls=":", lw=0.8, label="onset threshold")
    ax.axvline(s.theory, color="tab:orange", lw=1, label="closed form")
    if s.onset_ci95 is not None:
        lo, hi = (
            n[0] if not np.isfinite(s.onset_ci95[0]) else s.onset_ci95[0],
            n[-1] if not np.isfinite(s.onset_ci95[1]) else s.onset_ci95[1],
        )
        ax.axvspan(lo, hi, color="tab:orange", alpha=0.15, label="simulated onset, 95%")
    ax.set_xlabel("walkers")
    ax.set_ylabel("order parameter above the incoherent level")
    ax.legend(fontsize=5.5, loc="upper left", framealpha=0.9)


def plot_bridge(report: BridgeReport, path: str | Path | None = None) -> Any:
    """One page a designer can attach: the table, then (a) the critical crowds of every mode,
    (b) comfort, (c) the forced response and (d) the synchrony sweep of the selected mode.
    Written to ``path`` (PDF or PNG by suffix) when given; returns the figure."""
    fig = plt.figure(figsize=(8.27, 11.69))  # A4 portrait
    fig.subplots_adjust(top=0.95, bottom=0.05)
    gs = fig.add_gridspec(3, 2, height_ratios=[0.75, 1.0, 1.0], hspace=0.42, wspace=0.3)
    table_panel(fig.add_subplot(gs[0, :]), report)
    crowds_panel(fig.add_subplot(gs[1, 0]), report)
    comfort_panel(fig.add_subplot(gs[1, 1]), report)
    response_panel(fig.add_subplot(gs[2, 0]), report)
    synchrony_panel(fig.add_subplot(gs[2, 1]), report)
    if path is not None:
        from sdesim._io import save_figure

        save_figure(fig, path, dpi=150)
        plt.close(fig)
    return fig
