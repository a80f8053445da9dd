"""The bridge report's first page (docs/bridge.md), read in a minute: the verdict box, (a) every
model's critical crowd against the observed onset and the file's crowd, (b) the response as
the crowd grows under the headline model with the crowd at each comfort limit and the design
guide's traffic classes, (c) the inputs to check first, (d) the synchrony sweep, and every
mode's numbers.  Drawing only: every number is the report's (its ``verdict`` above all).

Colours are Okabe and Ito's palette (safe under the common colour-vision deficiencies), each
model with a marker of its own; no text is smaller than 7 pt."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.ticker import FixedLocator, NullFormatter, ScalarFormatter

from analytic.bridge import COMFORT_CLASSES
from analytic.bridge.models import MODELS
from analytic.bridge.names import (
    TRAFFIC_CLASSES,
    crowd_text,
    input_name,
    model_name,
    value_text,
)
from analytic.bridge.sensitivity import file_value
from analytic.bridge.verdict import peak_acceleration
from sdesim.plots import plt

if TYPE_CHECKING:
    from sdesim.bridge.report import BridgeReport

__all__ = [
    "MARKERS",
    "PALETTE",
    "check_panel",
    "comfort_panel",
    "forest_panel",
    "plot_bridge",
    "synchrony_panel",
    "table_panel",
    "verdict_panel",
]

#: Okabe & Ito (2008), "Color universal design": one colour a model.
PALETTE = dict(
    zip(
        MODELS,
        ("#E69F00", "#56B4E9", "#009E73", "#D55E00", "#0072B2", "#CC79A7", "#000000"),
        strict=True,
    )
)
#: One marker a model, so that the models part in grey too.
MARKERS = dict(zip(MODELS, ("o", "s", "^", "v", "D", "P", "X"), strict=True))
#: The smallest text on the page [pt].
SMALL = 7.0


def _selected_index(r: BridgeReport) -> int:
    return r.file.mode_names.index(r.bridge.mode)


def verdict_panel(ax: Any, r: BridgeReport) -> None:
    """The verdict box: the bridge's verdict, each mode's in a line, the headline's rule."""
    ax.axis("off")
    v = r.verdict
    assert v is not None
    colour = {True: "#009E73", False: "#D55E00"}.get(v.stable, "0.4")  # type: ignore[arg-type]
    ax.add_patch(plt.Rectangle((0, 0), 1, 1, transform=ax.transAxes, fill=False, lw=2, ec=colour))
    head = textwrap.fill(v.first_line(), 88)
    ax.text(0.02, 0.95, head, fontsize=10, weight="bold", va="top", transform=ax.transAxes)
    lines = []
    for m in v.modes:
        lo, hi = m.models_range
        lines.append(
            f"{m.mode}: {'not judged' if m.stable is None else ('stable' if m.stable else 'UNSTABLE')}"
            f" with {m.pedestrians:.0f} walkers; critical crowd {crowd_text(m.critical_pedestrians)}"
            f" (all models {crowd_text(lo)}-{crowd_text(hi)}); comfort {m.comfort}; damping ratio needed "
            f"{m.required_damping_ratio:.3g} (has {m.damping_ratio:.3g})"
            + ("; Hof's two readings disagree" if m.laws_disagree else "")
        )
    h = v.headline
    lines.append(f"headline model: {model_name(h.model)}, {h.reason}.")
    body = "\n".join(textwrap.fill(x, 120, subsequent_indent="    ") for x in lines)
    ax.text(0.02, 0.5, body, fontsize=SMALL + 0.5, va="top", transform=ax.transAxes)


def _interval(r: BridgeReport, model: str) -> tuple[float, float] | None:
    """A model's critical crowd over each estimated input's range, one at a time (None: the
    sensitivity study did not run on the selected mode)."""
    s = r.sensitivity
    if s is None or s.mode != r.bridge.mode:
        return None
    ends = [c for c in s.crowds(model) if math.isfinite(c)]
    return (min(ends), max(ends)) if ends else None


def forest_panel(ax: Any, r: BridgeReport) -> None:
    """(a) Every model's critical crowd on the selected mode, with its range over the
    estimated inputs, the observed onset's band and the file's crowd."""
    i = _selected_index(r)
    by, v = r.by_model[i], r.verdict
    assert v is not None
    models = [m for m in MODELS if not math.isnan(by.get(m, math.nan))]
    models.sort(key=lambda m: by[m])
    finite = [by[m] for m in models if math.isfinite(by[m])]
    top = 3.0 * max([*finite, r.bridge.pedestrians])
    for y, m in enumerate(models):
        x = by[m] if math.isfinite(by[m]) else top
        span = _interval(r, m)
        if span is not None:
            ax.plot(span, [y, y], color=PALETTE[m], lw=2.5, alpha=0.6, solid_capstyle="butt")
        ax.plot([x], [y], MARKERS[m], color=PALETTE[m], ms=7, mec="k", mew=0.5)
        if not math.isfinite(by[m]):
            ax.annotate("none", (x, y), xytext=(4, 0), textcoords="offset points", fontsize=SMALL)
    check = r.checks[i]
    if check is not None and "combined" in models:
        y = models.index("combined")
        ax.errorbar(
            [check.estimate],
            [y - 0.25],
            xerr=[[check.estimate - check.ci95[0]], [check.ci95[1] - check.estimate]],
            fmt="|",
            color="k",
            ms=6,
            capsize=2,
            label="eq. (8), Monte Carlo 95%",
        )
    obs = v.modes[i].observed
    if obs is not None:
        ax.axvspan(obs.stable, obs.unstable, color="0.55", alpha=0.6, lw=0, label="observed onset")
    ax.axvline(r.bridge.pedestrians, color="k", ls="--", lw=1, label="crowd in the file")
    labels = [model_name(m) + ("\n(headline)" if m == v.headline.model else "") for m in models]
    ax.set_yticks(range(len(models)), labels, fontsize=SMALL)
    for t, m in zip(ax.get_yticklabels(), models, strict=True):
        if m == v.headline.model:
            t.set_weight("bold")
    _crowd_axis(ax, 0.5 * min([*finite, r.bridge.pedestrians]), 1.3 * top)
    ax.tick_params(labelsize=SMALL)
    ax.set_title(
        f"(a) {r.bridge.mode}: every model's critical crowd", fontsize=9, loc="right", pad=12
    )
    ax.legend(
        fontsize=SMALL, loc="upper center", bbox_to_anchor=(0.0, -0.13), ncol=3, framealpha=0.9
    )
    if r.sensitivity is not None:
        ax.text(
            0.01,
            1.0,
            "bars: each estimated input over its range, one at a time",
            fontsize=SMALL,
            transform=ax.transAxes,
            va="bottom",
        )


def _crowd_axis(ax: Any, left: float, right: float) -> None:
    """A log axis of crowds from ``left`` to ``right`` with round numbers for ticks."""
    ax.set_xscale("log")
    ax.set_xlim(left, right)
    ticks = [t for t in (10, 20, 50, 100, 200, 500, 1000, 2000, 5000) if left <= t <= right]
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.xaxis.set_major_formatter(ScalarFormatter())
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("critical crowd [walkers on the span], log scale", fontsize=SMALL)


def _crowd_at(n: np.ndarray, a: np.ndarray, level: float) -> float | None:
    """The least crowd of the curve ``a(n)`` at ``level`` (linear between points)."""
    up = np.nonzero(a >= level)[0]
    if up.size == 0 or up[0] == 0:
        return None
    j = int(up[0])
    if not np.isfinite(a[j]):
        return float(n[j - 1])
    return float(n[j - 1] + (n[j] - n[j - 1]) * (level - a[j - 1]) / (a[j] - a[j - 1]))


def comfort_panel(ax: Any, r: BridgeReport, points: int = 120) -> None:
    """(b) The selected mode's stationary peak acceleration under the headline model as the
    crowd grows past the file's, the crowd at each comfort limit labelled, the crowds past
    the critical one shaded (no stationary state), and the design guide's traffic classes on
    a second axis (pedestrians per square metre of deck)."""
    i = _selected_index(r)
    v = r.verdict
    assert v is not None
    mv, b = v.modes[i], r.bridge
    crit = mv.critical_pedestrians
    right = 1.4 * max(b.pedestrians, crit if math.isfinite(crit) else 0.0)
    n = np.linspace(0.0, right, points)
    force = r.modes[i].force_per_walker_n
    s = r.file.synchrony
    a = np.array([peak_acceleration(b, mv.model, s, float(x), force) for x in n])
    lo = 0.0
    for c, col in zip(COMFORT_CLASSES, ("#f2f2f2", "#e0e0e0", "#cccccc", "#b8b8b8"), strict=True):
        ax.axhspan(lo, min(c.upper, 1.0), color=col, lw=0)
        lo = c.upper
    ax.plot(
        n,
        np.where(np.isfinite(a), a, np.nan),
        color=PALETTE.get(mv.model, "k"),
        lw=1.6,
        label=f"peak acceleration, {model_name(mv.model)}",
    )
    if math.isfinite(crit) and crit < right:
        ax.axvspan(
            crit,
            right,
            color="#D55E00",
            alpha=0.15,
            lw=0,
            label="beyond the linear range (unstable)",
        )
    _class_limits(ax, n, a)
    ax.axvline(
        b.pedestrians, color="k", ls="--", lw=1, label=f"crowd in the file, {b.pedestrians:.0f}"
    )
    _fragility_medians(ax, r, right)
    ax.set_xlim(0, right)
    ax.set_ylim(0, 1.0)
    ax.set_xlabel("walkers on the span", fontsize=SMALL)
    ax.set_ylabel("peak lateral acceleration [m/s$^2$]", fontsize=SMALL)
    ax.tick_params(labelsize=SMALL)
    ax.set_title(f"(b) {b.mode}: response as the crowd grows", fontsize=9, loc="left", pad=18)
    ax.legend(fontsize=SMALL, loc="center right", framealpha=0.9)
    _traffic_axis(ax, r, right)


def _class_limits(ax: Any, n: np.ndarray, a: np.ndarray) -> None:
    """Each comfort limit named on the axis, and the crowd where the curve ``a(n)`` meets it."""
    for c in COMFORT_CLASSES[:-1]:
        at = _crowd_at(n, a, c.upper)
        short = c.name[c.name.index("(") + 1 : -1]
        ax.text(
            0.005,
            c.upper,
            f" {short} limit {c.upper:g} m/s$^2$",
            fontsize=SMALL,
            va="bottom",
            transform=ax.get_yaxis_transform(),
        )
        if at is not None:
            ax.plot([at], [c.upper], "o", color="k", ms=3)
            ax.annotate(
                f"{at:.0f}",
                (at, c.upper),
                xytext=(3, -9),
                textcoords="offset points",
                fontsize=SMALL,
            )


def _fragility_medians(ax: Any, r: BridgeReport, right: float) -> None:
    """Each class's fragility median (random crowds, the lognormal fit's theta) on its limit.
    The two share the headline's damping law but not the forcing: the stationary curve is
    the mean crowd under the paper's coherent force (lambda alpha m g per walker), the medians
    are crowds drawn walker by walker under the synchrony model's phase-locking force, so
    they sit apart by the forcing model as well as by the walkers' spread."""
    fr = r.fragility
    if fr is None or fr.mode != r.bridge.mode or not fr.fits:
        return
    label = "fragility: crowd at P = 50 % (random crowds, synchrony forcing)"
    for (_, limit, _), fit in zip(fr.limits, fr.fits, strict=True):
        if fit.fitted and fit.n_50pct < right:
            ax.plot([fit.n_50pct], [limit], "|", ms=14, mew=2, color="#0072B2", label=label)
            label = "_nolegend_"


def _traffic_axis(ax: Any, r: BridgeReport, right: float) -> None:
    """The top axis: the crowd as pedestrians per square metre of deck, HiVoSS's classes."""
    width = r.file.data.get("deck", {}).get("width_m")
    area = r.bridge.model.L * float(width) if isinstance(width, int | float) else None
    if not area:
        return
    top = ax.twiny()
    top.set_xlim(0, right)
    marks = [(name, d * area) for name, d in TRAFFIC_CLASSES if d * area <= right]
    top.set_xticks(
        [x for _, x in marks], [f"{name}\n{x / area:g}/m$^2$" for name, x in marks], fontsize=SMALL
    )
    top.tick_params(length=3, pad=1)


def check_panel(ax: Any, r: BridgeReport) -> None:
    """(c) The estimated inputs to check first: the three that move the headline crowd most,
    each with its value, its range and the critical crowd over it."""
    ax.axis("off")
    ax.set_title("(c) check these first", fontsize=9, loc="left")
    v = r.verdict
    assert v is not None
    mv = v.modes[_selected_index(r)]
    if not mv.deciding:
        ax.text(
            0.0,
            0.9,
            "not studied: run with --sensitivity",
            fontsize=8,
            va="top",
            transform=ax.transAxes,
        )
        return
    y = 0.92
    for k, d in enumerate(mv.deciding, 1):
        t = "" if d.total_index is None else f", Sobol total index {d.total_index:.2f}"
        text = f"{k}. {input_name(d.key)} = {value_text(d.value)} (UNSOURCED)\n" + textwrap.fill(
            f"range {value_text(d.low)} to {value_text(d.high)}: critical crowd {crowd_text(d.crowds[0])} to "
            f"{crowd_text(d.crowds[1])}{t}",
            62,
            initial_indent="    ",
            subsequent_indent="    ",
        )
        ax.text(0.0, y, text, fontsize=SMALL + 0.5, va="top", transform=ax.transAxes)
        y -= 0.26
    ax.text(
        0.0,
        max(y, 0.0),
        f"key: {', '.join(d.key for d in mv.deciding)}",
        fontsize=SMALL,
        va="top",
        transform=ax.transAxes,
        color="0.3",
    )


def synchrony_panel(ax: Any, r: BridgeReport) -> None:
    """(d) The synchrony model's crowd sweep, its threshold, closed form and onset."""
    ax.set_title("(d) synchrony model (Strogatz et al. 2005), simulated", fontsize=9, loc="left")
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
    ax.axvline(s.theory, color=PALETTE["synchrony"], lw=1.2, label="closed form (eq. S1)")
    if s.onset_ci95 is not None:
        lo, hi = (
            n[0] if not np.isfinite(s.onset_ci95[0]) else s.onset_ci95[0],
            n[-1] if not np.isfinite(s.onset_ci95[1]) else s.onset_ci95[1],
        )
        ax.axvspan(lo, hi, color=PALETTE["synchrony"], alpha=0.15, label="simulated onset, 95%")
    ax.set_xlabel("walkers", fontsize=SMALL)
    ax.set_ylabel("order parameter above the incoherent level", fontsize=SMALL)
    ax.tick_params(labelsize=SMALL)
    ax.legend(fontsize=SMALL, loc="upper left", framealpha=0.9)


_HEAD = (
    "mode",
    "f [Hz]",
    "zeta",
    "crowd",
    "headline\nN*",
    "models\nN*",
    "zeta\nneeded",
    "peak a\n[m/s$^2$]",
    "comfort",
)


def table_panel(ax: Any, r: BridgeReport) -> None:
    """Every mode's numbers under the headline model, and the UNSOURCED inputs' values."""
    ax.axis("off")
    v = r.verdict
    assert v is not None
    cells = []
    for m, mv in zip(r.modes, v.modes, strict=True):
        lo, hi = mv.models_range
        a = mv.peak_acceleration_m_s2
        cells.append(
            [
                mv.mode,
                f"{m.bridge.model.omega / (2 * np.pi):.3f}",
                f"{mv.damping_ratio:.4f}",
                f"{mv.pedestrians:.0f}",
                crowd_text(mv.critical_pedestrians),
                f"{crowd_text(lo)}-{crowd_text(hi)}",
                f"{mv.required_damping_ratio:.4f}",
                "-" if mv.stable is False or not math.isfinite(a) else f"{a:.3g}",
                mv.comfort,
            ]
        )
    t = ax.table(
        cellText=cells,
        colLabels=_HEAD,
        loc="upper center",
        cellLoc="center",
        colWidths=[0.2] + [0.09] * 7 + [0.17],
    )
    t.auto_set_font_size(False)
    t.set_fontsize(SMALL)
    t.scale(1.0, 1.5)
    for (row, _c), cell in t.get_celld().items():
        if row == 0:
            cell.set_height(cell.get_height() * 1.7)
    values = ", ".join(f"{k} = {value_text(_value(r, k))}" for k in r.file.unsourced)
    note = textwrap.fill("UNSOURCED inputs (estimates, choices, defaults): " + values, 135)
    ax.text(0.0, 0.0, note, fontsize=SMALL, transform=ax.transAxes, va="bottom")


def _value(r: BridgeReport, key: str) -> Any:
    """An input's value in the file (the default the reader filled in where it has none)."""
    v = file_value(r.file.data, key)
    return r.bridge.defaults.get(key, "default") if v is None else v


def plot_bridge(report: BridgeReport, path: str | Path | None = None) -> Any:
    """The first page: the verdict box, (a)-(d) and the table (module docstring).  Written to
    ``path`` (PDF or PNG by suffix) when given; returns the figure."""
    fig = plt.figure(figsize=(8.27, 11.69))  # A4 portrait
    fig.subplots_adjust(top=0.97, bottom=0.04, left=0.06, right=0.97)
    gs = fig.add_gridspec(4, 2, height_ratios=[0.4, 1.0, 0.75, 0.55], hspace=0.5, wspace=0.25)
    verdict_panel(fig.add_subplot(gs[0, :]), report)
    # the forest's model names take the left part of its cell
    forest_panel(
        fig.add_subplot(gs[1, 0].subgridspec(1, 2, width_ratios=[0.55, 0.45])[0, 1]), report
    )
    comfort_panel(fig.add_subplot(gs[1, 1]), report)
    check_panel(fig.add_subplot(gs[2, 0]), report)
    synchrony_panel(fig.add_subplot(gs[2, 1]), report)
    table_panel(fig.add_subplot(gs[3, :]), report)
    if path is not None:
        from sdesim._io import save_figure

        save_figure(fig, path, dpi=150)
        plt.close(fig)
    return fig
