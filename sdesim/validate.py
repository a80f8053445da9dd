"""Cross-check of the Monte Carlo half against the analytic half, point by point.

At each parameter point the Monte Carlo growth rate and its 95% interval are compared with the
analytic rate (Floquet at gamma = 0, the convergence-checked hierarchy otherwise), and eq. (16)
and the averaging boundary are reported beside them.  The verdict per point:

* ``agree``: the analytic rate lies inside the interval and the interval excludes zero;
* ``undecided``: the interval straddles zero (the simulation cannot tell stable from unstable);
* ``disagree``: the analytic rate lies outside, by ``gap`` half-widths.

A disagreement is then traced to the side that is wrong: the hierarchy (not converged, or an
edge mode), the scheme (its own exact discrete rate, :func:`sdesim.discrete.scheme_growth_rate`,
already differs from the analytic one: the step is too coarse), or the Monte Carlo sampling (a
tail effect: a rerun with four times the paths closes the gap).
"""

from __future__ import annotations

import csv
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from analytic import averaged_growth_rate, growth_rate, hierarchy_growth_rate, transition_curves
from analytic._validate import ParameterError
from sdesim.discrete import scheme_growth_rate
from sdesim.ensemble import PARAM_NAMES, SimulationResult, simulate_batch

#: Built-in points: stable, unstable and near-boundary cases, gamma from 0 to 2, the paper's
#: three Omega values; the reference points of docs/hierarchy.md and the two awkward cases among them.
DEFAULT_POINTS: tuple[tuple[float, float, float, float, float], ...] = (
    (0.005, 0.5, 0.1, 1.0, 0.0),  # principal tongue, deterministic phase (Floquet +0.019993)
    (0.005, 0.5, 0.1, 1.0, 0.1),  # reference +0.017616
    (0.005, 0.5, 0.1, 1.0, 0.5),  # reference -0.000171: on the boundary
    (0.005, 1.0, 0.3, 1.0, 1.0),  # reference +0.005775
    (0.005, 1.5, 0.8, 1.0, 0.1),  # hierarchy +0.0396: a point to settle (heavy tail)
    (0.005, 1.5, 0.8, 1.0, 0.0),  # hierarchy's spurious +0.057; Floquet -0.005
    (0.005, 0.35, 0.2, 0.7, 0.2),  # Omega = 0.7, principal tongue
    (0.005, 0.3, 0.05, 0.7, 0.0),  # Omega = 0.7, outside the tongue: stable
    (0.005, 0.6, 0.1, 1.2, 0.5),  # Omega = 1.2, near the boundary
    (0.02, 0.8, 0.3, 1.2, 1.0),  # Omega = 1.2, stable, near
    (0.005, 1.0, 0.2, 1.0, 2.0),  # gamma = 2, near the boundary
    (0.005, 2.0, 0.2, 1.0, 2.0),  # gamma = 2 at the window's edge: unstable
    (0.005, 0.5, 0.25, 1.0, 1.5),  # gamma = 1.5, stable
    (0.01, 0.7, 0.5, 0.7, 1.5),  # Omega = 0.7, gamma = 1.5, unstable
)


@dataclass(frozen=True)
class PointCheck:
    """The comparison at one point (rates in 1/time)."""

    point: tuple[float, float, float, float, float]
    mc_rate: float
    mc_ci95: tuple[float, float]
    mc_estimator: str
    analytic_rate: float
    analytic_method: str
    analytic_converged: bool
    eq16_unstable: bool | None  # inside eq. (16)'s tongue (gamma = 0 theory), None if no tongue
    averaged_rate: float | None  # first-order averaging (asymptotic), near omega = Omega/2 only
    verdict: str  # 'agree' | 'disagree' | 'undecided'
    gap: float  # |mc - analytic| in half-widths
    diagnosis: str
    scheme_rate: float | None = None
    rerun: dict[str, Any] | None = None
    result: SimulationResult | None = field(default=None, repr=False, compare=False)

    def as_dict(self) -> dict[str, Any]:
        d = {
            k: getattr(self, k)
            for k in (
                "mc_rate",
                "mc_ci95",
                "mc_estimator",
                "analytic_rate",
                "analytic_method",
                "analytic_converged",
                "eq16_unstable",
                "averaged_rate",
                "verdict",
                "gap",
                "diagnosis",
                "scheme_rate",
                "rerun",
            )
        }
        return {**dict(zip(PARAM_NAMES, self.point, strict=True)), **d}


def read_points(path: str | Path) -> list[tuple[float, float, float, float, float]]:
    """Read a CSV with a header naming eta, omega, b, Omega, gamma (any order, extra columns ok)."""
    p = Path(path)
    try:
        with p.open(newline="") as fh:
            rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    except OSError as exc:
        raise ParameterError(f"points file {str(p)!r} cannot be read: {exc.strerror}") from None
    if not rows:
        raise ParameterError(f"points file {str(p)!r} holds no points")
    missing = [n for n in PARAM_NAMES if n not in rows[0]]
    if missing:
        raise ParameterError(
            f"points file {str(p)!r} lacks the column(s) {', '.join(missing)}: "
            f"needs {', '.join(PARAM_NAMES)}"
        )
    out = []
    for i, r in enumerate(rows):
        try:
            out.append(tuple(float(r[n]) for n in PARAM_NAMES))
        except ValueError:
            raise ParameterError(
                f"points file {str(p)!r}, row {i + 1}: a value is not a number"
            ) from None
    return out  # type: ignore[return-value]


def _eq16(point) -> bool | None:
    eta, omega, b, Omega, _ = point
    tc = transition_curves(eta, b, Omega)
    if not bool(tc.exists):
        return None
    return bool(tc.omega_lower <= omega <= tc.omega_upper)


def _averaged(point) -> float | None:
    eta, omega, b, Omega, gamma = point
    if abs(omega - 0.5 * Omega) > 0.25 * Omega:
        return None
    return averaged_growth_rate(eta, omega, b, Omega, gamma)


def _verdict(rate: float, ci: tuple[float, float], ref: float) -> tuple[str, float]:
    half = 0.5 * (ci[1] - ci[0])
    gap = abs(rate - ref) / half if half > 0 else float("inf")
    if ci[0] <= 0.0 <= ci[1]:
        return "undecided", gap
    return ("agree" if ci[0] <= ref <= ci[1] else "disagree"), gap


def validate(
    points: Sequence[Sequence[float]] | None = None,
    *,
    paths: int = 4096,
    t_end: float = 1000.0,
    dt: float = 0.05,
    scheme: str = "default",
    seed: int = 0,
    progress: bool = True,
    say: Callable[[str], None] | None = None,
    noise: str = "auto",
) -> list[PointCheck]:
    """Compare the Monte Carlo rate with the analytic one at each point; explain disagreements.

    Parameters
    ----------
    points : sequence of ``(eta, omega, b, Omega, gamma)``; default :data:`DEFAULT_POINTS`.
    paths, t_end, dt, scheme, seed, noise : passed to :func:`sdesim.simulate_batch` (all points
        run in one compiled program per scheme variant).

    Returns
    -------
    list of :class:`PointCheck`, one per point, in order.
    """
    pts = [tuple(float(x) for x in p) for p in (points if points is not None else DEFAULT_POINTS)]
    note = say or (lambda _m: None)
    note(f"Monte Carlo: {len(pts)} points x {paths} paths, T = {t_end:g}, dt = {dt:g}")
    results = simulate_batch(
        pts,
        paths=paths,
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        noise=noise,
        seed=seed,
        progress=progress,
    )
    checks = []
    for p, r in zip(pts, results, strict=True):
        note(f"analytic at {p}")
        a = growth_rate(*p)
        verdict, gap = _verdict(r.growth_rate, r.ci95, a.growth_rate)
        check: dict[str, Any] = dict(
            point=p,
            mc_rate=r.growth_rate,
            mc_ci95=r.ci95,
            mc_estimator=r.estimator,
            analytic_rate=float(a.growth_rate),
            analytic_method=a.method,
            analytic_converged=bool(a.converged),
            eq16_unstable=_eq16(p),
            averaged_rate=_averaged(p),
            verdict=verdict,
            gap=gap,
            result=r,
        )
        diagnosis, extra = _diagnose(
            p, r, a, verdict, paths, t_end, dt, scheme, noise, seed, progress, note
        )
        checks.append(PointCheck(diagnosis=diagnosis, **check, **extra))
    return checks


def _diagnose(p, r, a, verdict, paths, t_end, dt, scheme, noise, seed, progress, note):
    """Which side is wrong where the two halves disagree (and a note where they agree)."""
    extra: dict[str, Any] = {}
    if a.method == "hierarchy":
        h = a.details[0]
        if h.spurious:
            note_h = f"hierarchy set aside a truncation mode at {h.raw_growth_rate:+.4g}"
        else:
            note_h = ""
    else:
        note_h = "gamma = 0: Floquet is exact"
        if p[4] == 0.0:
            raw = hierarchy_growth_rate(*p, adaptive=False)
            if raw.spurious and abs(raw.raw_growth_rate - a.growth_rate) > 1e-4:
                note_h += (
                    f"; the raw n = 15 hierarchy would say {raw.raw_growth_rate:+.4g} "
                    "(spurious edge mode)"
                )
    if verdict != "disagree":
        base = {"agree": "both halves agree", "undecided": "the interval straddles 0"}[verdict]
        return "; ".join(x for x in (base, note_h) if x), extra
    # 1. the hierarchy itself
    if a.method == "hierarchy" and not a.converged:
        return f"hierarchy not converged ({a.details[0].note}): the analytic side is suspect", extra
    # 2. the scheme's own exact rate
    if r.variant in ("strang", "strang-3pt", "euler") and p[4] > 0.0:
        s = scheme_growth_rate(r.variant, *p, dt, noise=r.noise)
        extra["scheme_rate"] = s
        half = 0.5 * (r.ci95[1] - r.ci95[0])
        if abs(s - a.growth_rate) > half and r.ci95[0] - half <= s <= r.ci95[1] + half:
            return (
                f"scheme bias: the {r.variant} step's own exact rate at dt = {dt:g} is {s:+.5g}, "
                f"{s - a.growth_rate:+.2g} from the analytic rate; refine dt"
            ), extra
    # 3. the sampling: four times the paths (and the cloning estimator)
    note(f"rerun at {p} with {4 * paths} paths")
    (big,) = simulate_batch(
        [p],
        paths=4 * paths,
        t_end=t_end,
        dt=dt,
        scheme=scheme,
        noise=noise,
        seed=seed + 1,
        estimator="robust",
        replicas=16,
        progress=progress,
    )
    v2, g2 = _verdict(big.growth_rate, big.ci95, a.growth_rate)
    extra["rerun"] = {
        "paths": 4 * paths,
        "growth_rate": big.growth_rate,
        "ci95": list(big.ci95),
        "estimator": big.estimator,
        "verdict": v2,
        "gap": g2,
    }
    if v2 != "disagree" or g2 < 0.5 * _verdict(r.growth_rate, r.ci95, a.growth_rate)[1]:
        side = f"Monte Carlo tail bias at {paths} paths ({r.estimator} estimator"
        if r.diagnostics is not None:
            side += f"; effective sample size {r.diagnostics.ess:.1f}"
        return (
            f"{side}): with {4 * paths} paths the rate is {big.growth_rate:+.5g} "
            f"[{big.ci95[0]:+.5g}, {big.ci95[1]:+.5g}], {v2} with the analytic "
            f"{a.growth_rate:+.5g}; the analytic side stands"
        ), extra
    return ("unexplained: the rerun with 4x paths still disagrees; check dt and the window"), extra


def format_table(checks: Sequence[PointCheck]) -> str:
    """A fixed-width table for the terminal."""
    head = (
        f"{'eta':>6} {'omega':>6} {'b':>5} {'Omega':>5} {'gamma':>5} | {'MC rate':>10} "
        f"{'+-95%':>8} {'est':>6} | {'analytic':>10} {'method':>9} | {'verdict':>9} {'gap':>5}"
    )
    lines = [head, "-" * len(head)]
    for c in checks:
        e, w, b, O, g = c.point  # noqa: E741
        half = 0.5 * (c.mc_ci95[1] - c.mc_ci95[0])
        lines.append(
            f"{e:6g} {w:6g} {b:5g} {O:5g} {g:5g} | {c.mc_rate:+10.6f} {half:8.2g} "
            f"{c.mc_estimator:>6} | {c.analytic_rate:+10.6f} {c.analytic_method:>9} | "
            f"{c.verdict:>9} {c.gap:5.1f}"
        )
        lines.append(f"{'':>33}{c.diagnosis}")
    return "\n".join(lines)


def _chart_panel(ax: Any, checks: Sequence[PointCheck], colors: dict[str, str]) -> None:
    """The points on the (omega/Omega, b) plane over the eta = 0.005, Omega = 1 transition curves.

    Marker: the Monte Carlo verdict (+ unstable, o stable, x undecided); colour: agreement with
    the analytic rate.  Points of another (eta, Omega) sit on the rescaled plane (stability
    depends on omega/Omega, b, eta/Omega, gamma^2/Omega), so the curves are a guide for them.
    """
    from analytic import critical_b

    w = np.linspace(0.01, 2.0, 121)
    gammas = sorted({c.point[4] for c in checks})
    for g in gammas:
        curve = critical_b(0.005, w, 1.0, g, confirm=False)
        ax.plot(w, curve.b_crit, lw=0.9, label=rf"$\gamma$ = {g:g}")
    for i, c in enumerate(checks):
        lo, hi = c.mc_ci95
        marker = "+" if lo > 0 else ("o" if hi < 0 else "x")
        x = c.point[1] / c.point[3]
        ax.plot(x, c.point[2], marker=marker, ms=8, ls="none", color=colors[c.verdict], mfc="none")
        ax.annotate(
            str(i + 1), (x, c.point[2]), fontsize=7, xytext=(3, 3), textcoords="offset points"
        )
    ax.set_xlim(0, 2)
    ax.set_ylim(0, 1)
    ax.set_xlabel(r"$\omega / \Omega$")
    ax.set_ylabel("b")
    ax.set_title(r"chart ($\eta$ = 0.005, $\Omega$ = 1) with Monte Carlo verdicts")
    ax.legend(fontsize=6, loc="upper right")


def plot_validation(checks: Sequence[PointCheck], path: str | Path) -> Path:
    """E[Q](t) on a log scale against the analytic slope, and MC against analytic rates."""
    from sdesim._io import save_figure
    from sdesim.plots import plt

    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(16, 4.5))
    colors = {"agree": "tab:green", "undecided": "tab:orange", "disagree": "tab:red"}
    for i, c in enumerate(checks):
        r = c.result
        if r is None:
            continue
        y = r.log_mean_q / np.log(10)
        (line,) = ax1.plot(r.times, y, lw=0.8, label=f"{i + 1}")
        t0, t1 = r.estimate.window
        m = (r.times >= t0) & (r.times <= t1)
        tm = r.times[m]
        anchor = y[m].mean() - c.analytic_rate * tm.mean() / np.log(10)
        ax1.plot(tm, anchor + c.analytic_rate * tm / np.log(10), "k:", lw=0.8)
    ax1.set_xlabel("t")
    ax1.set_ylabel(r"$\log_{10} E[Q](t)$")
    ax1.set_title("Monte Carlo E[Q] (lines) and the analytic slope (dotted)")
    ax1.legend(fontsize=6, ncol=2, title="point", title_fontsize=7)
    for i, c in enumerate(checks):
        half = 0.5 * (c.mc_ci95[1] - c.mc_ci95[0])
        ax2.errorbar(c.analytic_rate, c.mc_rate, yerr=half, fmt="o", ms=4, color=colors[c.verdict])
        ax2.annotate(
            str(i + 1),
            (c.analytic_rate, c.mc_rate),
            fontsize=7,
            xytext=(3, 3),
            textcoords="offset points",
        )
    lim = [min(c.analytic_rate for c in checks), max(c.analytic_rate for c in checks)]
    ax2.plot(lim, lim, "k-", lw=0.6)
    ax2.axhline(0, color="0.6", lw=0.5)
    ax2.axvline(0, color="0.6", lw=0.5)
    for v, col in colors.items():
        ax2.plot([], [], "o", color=col, label=v)
    ax2.legend(fontsize=8)
    ax2.set_xlabel("analytic growth rate (Floquet / hierarchy)")
    ax2.set_ylabel("Monte Carlo growth rate, 95% interval")
    ax2.set_title("verdict per point")
    _chart_panel(ax3, checks, colors)
    fig.tight_layout()
    out = save_figure(fig, path, dpi=150)
    plt.close(fig)
    return out
