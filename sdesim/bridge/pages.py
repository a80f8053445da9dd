"""The bridge report's further pages (docs/bridge.md): the fragility curves and the sensitivity
study (tornado charts and Sobol indices), one function a panel, drawn from a
:class:`~sdesim.bridge.report.BridgeReport` (drawing only; every number is the report's), and
:func:`write_bridge_pages`, which writes the report's first page (:func:`plot_bridge`) and
these after it."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from analytic.bridge.names import input_name, model_name
from sdesim.bridge.pdf import PALETTE
from sdesim.plots import plt

if TYPE_CHECKING:
    from sdesim.bridge.report import BridgeReport

__all__ = [
    "fragility_page",
    "fragility_panel",
    "peaks_panel",
    "sensitivity_page",
    "sobol_panel",
    "tornado_panel",
    "write_bridge_pages",
]

#: The models a tornado is drawn for (the others are in the JSON).
TORNADO_MODELS = ("arup", "combined", "synchrony", "synchrony_damped", "macdonald")


#: The fragility page's classes: Okabe and Ito's colour-blind-safe palette (bluish green,
#: orange, vermillion: apart under deuteranopia and protanopia), a marker each.
_FRAGILITY_STYLE = (("#009E73", "o"), ("#E69F00", "s"), ("#D55E00", "^"))
#: The page's smallest type [pt].
_SMALL = 7


def _onset(r: BridgeReport) -> Any:
    """The selected mode's observed onset (stable and unstable crowds), or None."""
    for row in r.onsets.rows if r.onsets is not None else ():
        if row.mode == r.bridge.mode:
            return row.observed
    return None


def _fragility_top(r: BridgeReport) -> float:
    """The fragility page's last crowd: past the fine grid and the observed onset."""
    fr, onset = r.fragility, _onset(r)
    assert fr is not None
    last = float(fr.grid.get("fine", fr.pedestrians)[-1])
    return max(last * 1.15, onset.unstable * 1.1 if onset is not None else 0.0)


def fragility_panel(ax: Any, r: BridgeReport) -> None:
    """P(peak > each comfort limit | N): the counts with their exact 95 % intervals, the
    lognormal fit drawn smooth, its sampling band (bootstrap) and its epistemic band (the
    estimated inputs redrawn) apart, the closed form and the observed onset."""
    fr = r.fragility
    assert fr is not None
    n = np.asarray(fr.pedestrians, float)
    onset, top = _onset(r), _fragility_top(r)
    x = np.linspace(1.0, top, 400)
    for i, ((name, limit, _), (colour, marker)) in enumerate(
        zip(fr.limits, _FRAGILITY_STYLE, strict=True)
    ):
        p, ci = fr.probability(i), np.array(fr.ci95(i))
        tag = name.split("(")[-1].rstrip(")")
        f = fr.fits[i] if fr.fits else None
        if fr.epistemic and not fr.epistemic[i].reason:
            lo, hi = fr.epistemic[i].envelope(x)
            ax.fill_between(x, lo, hi, color=colour, alpha=0.12, lw=0)
        if f is not None and f.fitted:
            lo, hi = f.band(x)
            ax.fill_between(x, lo, hi, color=colour, alpha=0.35, lw=0)
            ax.plot(x, f.probability(x), "-", color=colour, lw=1.4)
            fit = f"theta {f.theta:.0f}, beta {f.beta:.2f}"
        else:
            fit = "not fitted" if f is not None else "no fit"
        ax.errorbar(
            n, p, yerr=[p - ci[:, 0], ci[:, 1] - p], fmt=marker, ms=3.5, color=colour,
            mfc="white", capsize=1.5, elinewidth=0.7, lw=0,
            label=f"a > {limit:g} m/s$^2$ (worse than {tag}): {fit}",
        )  # fmt: skip
    ax.fill_between([], [], color="0.5", alpha=0.35, lw=0, label="sampling band (bootstrap 95 %)")
    ax.fill_between([], [], color="0.5", alpha=0.12, lw=0, label="inputs band (estimates redrawn)")
    n_star = fr.critical_pedestrians_theory
    if math.isfinite(n_star) and n_star <= top:
        ax.axvline(n_star, color="k", ls="--", lw=0.9, label=f"closed form, eq. S2 ({n_star:.0f})")
    if onset is not None:
        ax.axvspan(onset.stable, onset.unstable, color="#56B4E9", alpha=0.35, lw=0,
                   label=f"observed onset ({onset.stable:g}-{onset.unstable:g})")  # fmt: skip
    ax.set_xlim(0, top)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("walkers on the span, N", fontsize=8)
    ax.set_ylabel("P(peak lateral acceleration > limit | N)", fontsize=8)
    ax.tick_params(labelsize=_SMALL)
    ax.set_title(
        f"(e) {fr.mode}: fragility under the headline model, {fr.model_key}\n"
        "points: share of random crowds, exact 95 % intervals; lines: lognormal fits",
        fontsize=9,
    )
    ax.legend(fontsize=_SMALL, loc="lower right", framealpha=0.9)


def peaks_panel(ax: Any, r: BridgeReport) -> None:
    """The crowds' peak accelerations (5, 50 and 95 % points) against the comfort limits;
    past the largest limit (the linear model's range) shaded, not drawn as numbers."""
    fr = r.fragility
    assert fr is not None
    n = np.asarray(fr.pedestrians, float)
    q = np.nanpercentile(fr.peaks, [5, 50, 95], axis=1)
    edge = max(lim for _, lim, _ in fr.limits)
    shown = np.where(q <= edge, q, np.nan)  # beyond the linear range: no number
    ax.fill_between(n, q[0], np.minimum(q[2], edge), where=q[0] <= edge, color="0.75", lw=0,
                    label="5-95 % of crowds")  # fmt: skip
    ax.semilogy(n, shown[1], "k-", marker=".", lw=1.2, label="median crowd")
    floor = 0.5 * float(max(np.nanmin(q[0]), 1e-4))
    ax.axhspan(edge, 3.0 * edge, color="0.35", alpha=0.25, lw=0)
    ax.text(0.02 * _fragility_top(r), edge * 1.6, f"beyond the linear range (> {edge:g} m/s$^2$): shaded, not a number",
            fontsize=8, va="center")  # fmt: skip
    for (name, limit, _), (colour, _) in zip(fr.limits, _FRAGILITY_STYLE, strict=True):
        tag = name.split("(")[-1].rstrip(")")
        ax.axhline(limit, color=colour, lw=1.0, ls="--", label=f"{limit:g} m/s$^2$ (end of {tag})")
    ax.set_xlim(0, _fragility_top(r))
    ax.set_ylim(floor, 3.0 * edge)
    ax.set_xlabel("walkers on the span, N", fontsize=8)
    ax.set_ylabel("peak lateral acceleration [m/s$^2$]", fontsize=8)
    ax.tick_params(labelsize=_SMALL)
    ax.set_title(f"(f) peak over {fr.inputs.t_end_s:g} s from rest, {fr.model_key}", fontsize=9)
    ax.legend(fontsize=_SMALL, loc="lower right", framealpha=0.9)


def _fragility_note(r: BridgeReport) -> str:
    fr = r.fragility
    assert fr is not None
    w, s = fr.walkers, fr.walkers["synchrony"]
    n = fr.critical_pedestrians_theory
    onset = _onset(r)

    def law(k: str, unit: str) -> str:
        return f"N({w[k]['mean']:g}, {w[k]['sd']:g}) {unit}"

    lines = [
        f"Headline model: {fr.model}; its closed form (eq. S2) is "
        + (f"{n:.0f} walkers." if math.isfinite(n) else "none."),
        f"Walkers: mass {law('mass_kg', 'kg')}, gait {law('gait_frequency_hz', 'Hz')}, "
        f"pendulum {law('pendulum_length_m', 'm')}, uniform on the span; G = {s['G_n']:g} N, "
        f"C = {s['C_per_m_s']:g} 1/(m s), sigma = {s['sigma_rad_s'] / (2 * math.pi):.3g} Hz.",
    ]
    if onset is not None and fr.fits:
        at = [
            f"{nm.split('(')[-1].rstrip(')')} {float(f.probability(onset.stable)):.2f}"
            for (nm, _, _), f in zip(fr.limits, fr.fits, strict=True)
            if f.fitted
        ]
        lines.append(
            f"At the observed stable crowd ({onset.stable:g}) the fits give P(exceed) = "
            + ", ".join(at)
            + ": a curve far left of the onset band is this model's pessimism, not the bridge's."
        )
    lines += [
        "Lognormal fit per class by maximum likelihood; sampling band: 200 bootstrap replicates "
        "(crowds resampled within each size); inputs band: the",
        f"estimated inputs redrawn over their sensitivity ranges "
        f"({fr.epistemic[0].samples if fr.epistemic else 0} draws, "
        f"{fr.epistemic[0].crowds if fr.epistemic else 0} crowds a size; the range, not a 95 % "
        "interval). Limits: Setra (2006) and HiVoSS (2008), as quoted.",
        f"{len(fr.pedestrians)} sizes (adaptive), {int(fr.trials.sum())} crowds x "
        f"{fr.inputs.t_end_s:g} s, {fr.runtime_s:.0f} s of computing. Sources: the JSON's "
        "fragility.walkers.",
    ]
    return textwrap.fill(" ".join(lines), 140)


def _fragility_table(fr: Any) -> str:
    """The fit table as the text report prints it (:meth:`Fragility.table`)."""
    return "\n".join(fr.table()) if fr.fits else ""


def fragility_page(r: BridgeReport) -> Any:
    """The fragility page: the curves, the peaks, the fits' table and what they were drawn
    from."""
    fig = plt.figure(figsize=(8.27, 11.69))
    fig.subplots_adjust(top=0.95, bottom=0.24, left=0.11, right=0.95)
    gs = fig.add_gridspec(2, 1, height_ratios=[1.4, 1.0], hspace=0.28)
    fragility_panel(fig.add_subplot(gs[0]), r)
    peaks_panel(fig.add_subplot(gs[1]), r)
    fig.text(0.06, 0.125, _fragility_table(r.fragility), fontsize=_SMALL, va="bottom",
             family="monospace")  # fmt: skip
    fig.text(0.06, 0.015, _fragility_note(r), fontsize=_SMALL, va="bottom")
    return fig


def _ratio(v: float, base: float) -> float:
    """A crowd as a change from the base crowd [%], an end without a crowd drawn at +300 %."""
    return 100.0 * (v / base - 1.0) if math.isfinite(v) else _NONE_AT


_NONE_AT = 300.0


def _tornado_reach(r: BridgeReport, top: int = 8) -> float:
    """The largest change [%] any tornado draws: every panel shares the axis it sets."""
    s = r.sensitivity
    assert s is not None
    rows = {row.range.key: row for row in s.rows}
    reach = 10.0
    for m in _tornado_models(r):
        base = s.base.get(m, math.nan)
        if not math.isfinite(base):
            continue
        for key, _ in s.ranking(m)[:top]:
            reach = max(reach, *(abs(_ratio(e, base)) for e in rows[key].critical_pedestrians[m]))
    return 1.1 * reach


def tornado_panel(ax: Any, r: BridgeReport, model: str, top: int = 8) -> None:
    """One model's tornado: the critical crowd at each end of each estimated input's range,
    as a change from its value with every input at the file's, the largest swings on top;
    inputs by their names and units (:func:`analytic.bridge.names.input_name`)."""
    s = r.sensitivity
    assert s is not None
    base = s.base.get(model, math.nan)
    ranked = s.ranking(model)[:top]
    name = model_name(model)
    if math.isfinite(base):
        name += f": N* = {base:.0f} walkers at the file's values"
    ax.set_title(name, fontsize=8, loc="left")
    if not ranked or not math.isfinite(base):
        why = "no critical crowd at the file's values" if ranked else "no estimated input moves it"
        ax.text(0.5, 0.5, why, ha="center", va="center", fontsize=7, transform=ax.transAxes)
        ax.set_yticks([])
        return
    rows = {row.range.key: row for row in s.rows}
    labels = []
    for y, (key, _) in enumerate(reversed(ranked)):
        row = rows[key]
        lo, hi = row.critical_pedestrians[model]
        for end, colour in zip((lo, hi), ("#0072B2", "#D55E00"), strict=True):
            ax.barh(y, _ratio(end, base), color=colour, alpha=0.8, height=0.6)
            if not math.isfinite(end):
                ax.text(_NONE_AT, y, " none", va="center", fontsize=7)
        labels.append(f"{input_name(key)}\n{_end(row.range.low)} to {_end(row.range.high)}")
    ax.set_yticks(range(len(ranked)), labels, fontsize=7)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.tick_params(axis="x", labelsize=7)
    ax.grid(True, axis="x", lw=0.3, alpha=0.5)


def _end(v: Any) -> str:
    return f"{v:.3g}" if isinstance(v, int | float) else str(v)


def sobol_panel(ax: Any, r: BridgeReport) -> None:
    """Each model's total Sobol indices of 1/N* with their 95 % bootstrap intervals."""
    ax.set_title("total Sobol indices of 1/N* (95% bootstrap intervals)", fontsize=8, loc="left")
    studies = [s for s in r.sobol or () if len(s.inputs) > 0]
    keys = sorted({k for s in studies for k in s.inputs})
    if not keys:
        ax.text(
            0.5, 0.5, "no model has inputs to vary", ha="center", fontsize=7, transform=ax.transAxes
        )
        return
    width = 0.8 / max(len(studies), 1)
    for j, s in enumerate(studies):
        y = np.array([keys.index(k) for k in s.inputs]) + j * width - 0.4 + width / 2
        t = np.array(s.total_order)
        ci = np.array(s.total_order_ci95).T
        err = np.clip(np.abs(ci - t), 0, None) if s.samples else None
        colour = PALETTE.get(s.model)
        ax.barh(
            y,
            t,
            height=width,
            xerr=err,
            label=model_name(s.model),
            color=colour,
            alpha=0.85,
            error_kw={"lw": 0.6},
        )
    ax.set_yticks(range(len(keys)), [input_name(k) for k in keys], fontsize=7)
    ax.set_xlim(0, 1.2)
    ax.set_xlabel(
        "share of the variance of 1/N* an input explains with its interactions", fontsize=7
    )
    ax.tick_params(axis="x", labelsize=7)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.3, -0.25), ncol=2)


def _tornado_models(r: BridgeReport) -> tuple[str, ...]:
    """The models a tornado is drawn for: :data:`TORNADO_MODELS` and the headline model."""
    head = r.verdict.headline.model if r.verdict is not None else None
    return TORNADO_MODELS + ((head,) if head and head not in TORNADO_MODELS else ())


def sensitivity_page(r: BridgeReport) -> Any:
    """The sensitivity page: a tornado per model (one input at a time) on one shared axis,
    then the Sobol indices (all inputs together), in one column."""
    s = r.sensitivity
    assert s is not None
    models = _tornado_models(r)
    sizes = [max(2, len(s.ranking(m)[:8])) for m in models]
    sizes.append(max(3, len({k for x in r.sobol or () for k in x.inputs})))
    fig = plt.figure(figsize=(8.27, 11.69))
    fig.subplots_adjust(top=0.92, bottom=0.08, left=0.34, right=0.95, hspace=0.9)
    gs = fig.add_gridspec(len(sizes), 1, height_ratios=sizes)
    reach = _tornado_reach(r)
    for k, m in enumerate(models):
        ax = fig.add_subplot(gs[k])
        tornado_panel(ax, r, m)
        ax.set_xlim(-reach, reach)
    ax.set_xlabel(
        "change of the critical crowd N* [%] (blue: input at its low end, vermilion: high)",
        fontsize=7,
    )
    sobol_panel(fig.add_subplot(gs[-1]), r)
    fig.suptitle(
        f"(g) {s.mode}: each estimated input over its range, one at a time (tornado, one axis "
        "for all),\nand all together (Sobol); ranges from the file's [sensitivity] table or "
        "the default +-30 %",
        fontsize=9,
    )
    return fig


def write_bridge_pages(report: BridgeReport, path: str | Path, design: Any = None) -> list[Path]:
    """The report's pages: the first (:func:`sdesim.bridge.pdf.plot_bridge`), then the
    fragility and sensitivity pages where the report has them, then the ``design`` chart
    (an :class:`analytic.bridge.design.DesignChart`) where given.  A PDF holds them all; a
    PNG (or any one-page format) gets one file a page, ``NAME-fragility.png``,
    ``NAME-sensitivity.png`` and ``NAME-design.png`` beside ``NAME.png``.  Returns the files
    written."""
    from matplotlib.backends.backend_pdf import PdfPages

    from sdesim._io import save_figure, write_atomic
    from sdesim.bridge.pdf import plot_bridge

    path = Path(path)
    figs = {"": plot_bridge(report)}
    if report.fragility is not None:
        figs["fragility"] = fragility_page(report)
    if report.sensitivity is not None:
        figs["sensitivity"] = sensitivity_page(report)
    if design is not None:
        from sdesim.bridge.design_chart import plot_design_chart

        figs["design"] = plot_design_chart(design)
    try:
        if path.suffix.lower() == ".pdf":

            def write(tmp: Any) -> None:
                with PdfPages(tmp) as pdf:
                    for fig in figs.values():
                        pdf.savefig(fig, dpi=150)

            write_atomic(path, write)
            return [path]
        out = []
        for name, fig in figs.items():
            p = path if not name else path.with_name(f"{path.stem}-{name}{path.suffix}")
            save_figure(fig, p, dpi=150)
            out.append(p)
        return out
    finally:
        for fig in figs.values():
            plt.close(fig)
