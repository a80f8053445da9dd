"""What a validation reports: each point's check, the run's settings, a table and a figure."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from sdesim.driver import SimulationResult
from sdesim.validate.verdicts import VERDICTS

__all__ = ["PointCheck", "Validation", "format_table", "plot_validation"]


@dataclass(frozen=True)
class PointCheck:
    """The comparison at one point (rates in 1/time)."""

    params: dict[str, float]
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
    z: float = 0.0  # 1.96 (mc - analytic) / half-width: |z| <= 1.96 inside the interval
    mc_stable: bool | None = None
    analytic_stable: bool = False
    paths: int = 0
    stopped_because: str = "paths"
    suspect: str | None = None  # 'monte carlo' | 'analytic' | 'both' | 'neither' (disagree only)
    checks: dict[str, Any] | None = None
    result: SimulationResult | None = field(default=None, repr=False, compare=False)
    system: dict[str, Any] | None = None  # a system's name, dimension, parameters
    # the almost-sure exponent's check (sdesim.validate.almost_sure.almost_sure_check)
    almost_sure: dict[str, Any] | None = None

    @property
    def point(self) -> tuple[float, ...]:
        """Eq. (8)'s ``(eta, omega, b, Omega, gamma)`` (a system's parameter values)."""
        return tuple(self.params.values())

    @property
    def label(self) -> str:
        """The point in words."""
        if self.system is None:
            return f"(eta, omega, b, Omega, gamma) = {self.point}"
        values = ", ".join(f"{k} = {v:g}" for k, v in self.params.items())
        return f"{self.system['name']}: {values}"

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
                "z",
                "mc_stable",
                "analytic_stable",
                "paths",
                "stopped_because",
                "suspect",
                "checks",
            )
        }
        out = {**self.params, **d}
        if self.result is not None:
            out["error_budget"] = self.result.estimate.budget.as_dict()
        if self.system is not None:
            out["system"] = self.system
        out["almost_sure"] = self.almost_sure
        return out

    def format(self) -> str:
        """The point, both rates and the verdict on one line, the diagnosis on the next."""
        lo, hi = self.mc_ci95
        return (
            f"{self.label}: Monte Carlo {self.mc_rate:+.6f} "
            f"[{lo:+.6f}, {hi:+.6f}] ({self.mc_estimator}, {self.paths} paths), analytic "
            f"{self.analytic_rate:+.6f} ({self.analytic_method}): {self.verdict}, z = "
            f"{self.z:+.2f}\n  {self.diagnosis}{_almost_sure_line(self.almost_sure)}"
        )


def _almost_sure_line(a: dict[str, Any] | None) -> str:
    """The almost-sure check in one line (after a newline), or nothing."""
    if a is None:
        return ""
    lo, hi = a["mc_ci95"]
    exact = a["analytic_lyapunov"]
    ref = "none" if exact is None else f"{exact:+.6f} ({a['analytic_method']})"
    z = "" if a["z"] is None else f", z = {a['z']:+.2f}"
    head = f"\n  almost-sure lambda: Monte Carlo {a['mc_lyapunov']:+.6f} [{lo:+.6f}, {hi:+.6f}]"
    return f"{head}, analytic {ref}: {a['diagnosis']}{z}"


@dataclass(frozen=True)
class Validation:
    """A validation run (``sdesim validate``): each point's check and the settings asked for."""

    checks: tuple[PointCheck, ...]
    paths: int
    t_end: float
    dt: float
    scheme: str
    noise: str
    seed: int
    adaptive: bool

    @property
    def verdicts(self) -> dict[str, int]:
        """How many points agree, are undecided, disagree."""
        return {v: sum(c.verdict == v for c in self.checks) for v in VERDICTS}

    @property
    def verdicts_almost_sure(self) -> dict[str, int]:
        """The same count for the almost-sure exponent's checks (those run)."""
        ran = [c.almost_sure for c in self.checks if c.almost_sure is not None]
        return {v: sum(a["verdict"] == v for a in ran) for v in VERDICTS}

    def as_dict(self) -> dict[str, Any]:
        return {
            "points": [c.as_dict() for c in self.checks],
            "paths": self.paths,
            "t_end": self.t_end,
            "dt": self.dt,
            "scheme": self.scheme,
            "noise": self.noise,
            "seed": self.seed,
            "verdicts": self.verdicts,
            "verdicts_almost_sure": self.verdicts_almost_sure,
            "adaptive": self.adaptive,
            "paths_used": [c.paths for c in self.checks],
        }

    def format(self) -> str:
        counts = ", ".join(f"{k}: {v}" for k, v in self.verdicts.items())
        lam = ", ".join(f"{k}: {v}" for k, v in self.verdicts_almost_sure.items())
        return f"{format_table(self.checks)}\n{counts}\nalmost-sure lambda: {lam}"


def _columns(checks: Sequence[PointCheck]) -> list[str]:
    """The parameters a table shows: eq. (8)'s five, or a system's that vary over the points
    (all of them when none does)."""
    names = list(checks[0].params)
    if checks[0].system is None:
        return names
    varying = [n for n in names if len({c.params.get(n) for c in checks}) > 1]
    return varying or names


def format_table(checks: Sequence[PointCheck]) -> str:
    """A fixed-width table for the terminal."""
    cols = _columns(checks) if checks else []
    width = {n: max(5, len(n)) for n in cols}
    head = (
        " ".join(f"{n:>{width[n]}}" for n in cols)
        + f" | {'MC rate':>10} {'+-95%':>8} {'est':>6} {'paths':>7} | {'analytic':>10} "
        f"{'method':>9} | {'verdict':>9} {'z':>5} {'MC':>8}"
    )
    lines = [head, "-" * len(head)]
    for c in checks:
        half = 0.5 * (c.mc_ci95[1] - c.mc_ci95[0])
        sign = {True: "stable", False: "unstable", None: "?"}[c.mc_stable]
        z = f"{c.z:+5.1f}" if abs(c.z) < 1e3 else (">+999" if c.z > 0 else "<-999")
        lines.append(
            " ".join(f"{c.params[n]:{width[n]}g}" for n in cols)
            + f" | {c.mc_rate:+10.6f} {half:8.2g} "
            f"{c.mc_estimator:>6} {c.paths:7d} | {c.analytic_rate:+10.6f} "
            f"{c.analytic_method:>9} | {c.verdict:>9} {z:>5} {sign:>8}"
        )
        lines.append(f"{'':>33}{c.diagnosis}")
        if c.almost_sure is not None:
            lines.append(f"{'':>33}{_almost_sure_line(c.almost_sure).strip()}")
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

    eq8 = all(c.system is None for c in checks)  # the chart of eq. (8) is for its points only
    fig, axes = plt.subplots(1, 3 if eq8 else 2, figsize=(16 if eq8 else 11, 4.5))
    ax1, ax2 = axes[0], axes[1]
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
    # z in units of each interval (1.96 (mc - analytic) / half-width), so that points of every
    # size are read on one scale: inside the 95% interval within +-1.96
    idx = np.arange(1, len(checks) + 1)
    z = np.clip([c.z for c in checks], -10, 10)
    ax2.axhspan(-1.96, 1.96, color="0.9", lw=0)
    ax2.axhline(3.0, color="0.6", ls=":", lw=0.8)
    ax2.axhline(-3.0, color="0.6", ls=":", lw=0.8)
    for i, c in enumerate(checks):
        ax2.plot(idx[i], z[i], "o", ms=5, color=colors[c.verdict])
    for v, col in colors.items():
        ax2.plot([], [], "o", color=col, label=v)
    ax2.legend(fontsize=8, loc="upper right")
    ax2.set_xticks(idx)
    ax2.set_xlim(0.5, len(checks) + 0.5)
    ax2.set_ylim(min(-4.0, float(np.min(z)) - 0.5), max(4.0, float(np.max(z)) + 0.5))
    ax2.set_xlabel("point")
    ax2.set_ylabel(r"z = 1.96 (MC $-$ analytic) / half-width")
    ax2.set_title("z per point (grey: inside the 95% interval)")
    if eq8:
        _chart_panel(axes[2], checks, colors)
    fig.tight_layout()
    out = save_figure(fig, path, dpi=150)
    plt.close(fig)
    return out
