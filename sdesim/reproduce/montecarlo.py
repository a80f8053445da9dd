"""The Monte Carlo cross-checks' numbers (no drawing here): the ensembles along lines across
Figs. 3-5's principal tongue (``fig{n}_mc``), the almost-sure and fourth-moment boundaries with
Lambda(p) at one point (``moments``), and the plain average against cloning at a heavy-tailed
point.  None of them is in the paper.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic import stability_chart
from sdesim.reproduce.figdata import Rows
from sdesim.reproduce.inputs import (
    B_RANGE,
    CHART_OMEGAS,
    ETA,
    LINE_ANALYTIC_POINTS,
    LYAPUNOV_BS,
    MC_GAMMAS,
    MC_LINE_POINTS,
    MOMENT_GAMMAS,
    MOMENT_OMEGAS,
    OMEGA_RANGE,
    SPECTRUM_POINT,
    TAIL_PATHS,
)

#: The columns of a Monte Carlo figure's CSV (and of the overlay the claims judge).
MC_KEYS = ("Omega", "gamma", "omega", "b", "mc_rate", "ci_low", "ci_high", "analytic_rate", "z")


def chart_for(charts: dict[tuple[float, float], Any], Omega: float, gamma: float) -> Any:
    """The chart at ``(Omega, gamma)`` on the paper's window, from ``charts`` or computed (and
    kept there)."""
    ch = charts.get((Omega, gamma)) or stability_chart(
        ETA, Omega, gamma, omega_range=OMEGA_RANGE, b_range=B_RANGE
    )
    charts[(Omega, gamma)] = ch
    return ch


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


@dataclass(frozen=True)
class McLine:
    """One line ``b = const`` across a chart's principal tongue, with the Monte Carlo on it.

    ``omegas`` [rad/s] are the Monte Carlo points, ``runs`` their results (growth rate,
    ``half_width``, ``ci95``), ``analytic`` the hierarchy's rate there and ``z`` the distance
    ``1.96 (mc - analytic) / half_width``; ``fine`` / ``fine_rate`` the hierarchy's rate along
    the line for drawing; ``w_lo``, ``w_hi`` the crossings (``w_hi`` None: open tongue).
    """

    gamma: float
    chart: Any
    b: float
    w_lo: float
    w_hi: float | None
    omegas: np.ndarray
    runs: list[Any]
    analytic: list[float]
    z: list[float]
    fine: np.ndarray
    fine_rate: list[float]


@dataclass(frozen=True)
class McFigureData:
    """Fig. ``number`` with the Monte Carlo across its boundaries: one :class:`McLine` per
    gamma of :data:`MC_GAMMAS`."""

    number: int
    Omega: float
    lines: list[McLine]
    paths: int
    t_end: float
    dt: float


def mc_figure_data(
    number: int,
    charts: dict[tuple[float, float], Any],
    *,
    paths: int = 1024,
    t_end: float = 2000.0,
    progress: bool = False,
) -> McFigureData:
    """Figs. 3-5 with the Monte Carlo across the boundaries: for gamma = 0.2 and 1.0, the rate
    along a line that crosses the principal tongue, with its 95% interval, against the
    hierarchy's rate along the same line.

    T = 2000: in the stable region near ``-eta`` the second-moment generator's spectral gap is
    small and the transient from the initial state is still in a window starting at t = 500
    (measured: the rate at (0.005, 0.388, 0.195, 1, 0.2) is 1.2e-4 high at T = 1000, z = 4,
    and right at T = 3000), so the window starts at t = 1000.
    """
    from analytic import growth_rate
    from sdesim.driver import simulate_batch

    Omega, dt = CHART_OMEGAS[number], 0.05
    setup, pts = [], []
    for g in MC_GAMMAS:
        ch = chart_for(charts, Omega, g)
        b, w_lo, w_hi = crossing_line(ch)
        omegas = line_omegas(ch, w_lo, w_hi)
        setup.append((g, ch, b, w_lo, w_hi, omegas))
        pts += [(ETA, float(w), b, Omega, g) for w in omegas]
    res = simulate_batch(pts, paths=paths, t_end=t_end, dt=dt, progress=progress, chunk=2048)
    lines, k = [], 0
    for g, ch, b, w_lo, w_hi, omegas in setup:
        runs = list(res[k : k + len(omegas)])
        k += len(omegas)
        a = [float(growth_rate(ETA, float(w), b, Omega, g).growth_rate) for w in omegas]
        z = [
            1.96 * (r.growth_rate - ai) / r.half_width if r.half_width > 0 else float("inf")
            for r, ai in zip(runs, a, strict=True)
        ]
        fine = np.linspace(omegas[0], omegas[-1], LINE_ANALYTIC_POINTS)
        fine_rate = [growth_rate(ETA, float(w), b, Omega, g).growth_rate for w in fine]
        lines.append(McLine(g, ch, b, w_lo, w_hi, omegas, runs, a, z, fine, fine_rate))
    return McFigureData(number, Omega, lines, paths, t_end, dt)


def mc_rows(d: McFigureData) -> Rows:
    rows: Rows = {k: [] for k in MC_KEYS}
    for ln in d.lines:
        for w, r, a, z in zip(ln.omegas, ln.runs, ln.analytic, ln.z, strict=True):
            values = (d.Omega, ln.gamma, float(w), ln.b, r.growth_rate, *r.ci95, a, z)
            for key, v in zip(MC_KEYS, values, strict=True):
                rows[key].append(v)
    return rows


def mc_meta(d: McFigureData) -> dict[str, Any]:
    return dict(
        figure=f"{d.number}mc", eta=ETA, Omega=d.Omega, gammas=MC_GAMMAS, paths=d.paths,
        t_end=d.t_end,
    )  # fmt: skip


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


@dataclass(frozen=True)
class MomentPanel:
    """One gamma of the moments figure on :data:`MOMENT_OMEGAS`: the mean-square boundary
    ``b2`` (the chart's curve interpolated), the fourth-moment one ``b4`` (p = 4 hierarchy) and
    the almost-sure one ``bas`` (Monte Carlo lambda = 0) with its pointwise 95 % band
    ``bas_lo``-``bas_hi`` (where the interval's upper and lower ends cross 0); NaN: none in
    the window (``bas_hi`` NaN: the band reaches the window's top)."""

    gamma: float
    omega: np.ndarray
    b2: np.ndarray
    b4: np.ndarray
    bas: np.ndarray
    bas_lo: np.ndarray
    bas_hi: np.ndarray


@dataclass(frozen=True)
class MomentsData:
    """The moments figure: the panels, the spectrum at :data:`SPECTRUM_POINT`, the counts the
    claim reads (``summary`` per gamma) and the Monte Carlo's paths and T."""

    panels: list[MomentPanel]
    spectrum: Any
    summary: dict[float, dict[str, int]]
    paths: int
    t_end: float


def _moment_panel(
    charts: dict[tuple[float, float], Any], g: float, paths: int, t_end: float, progress: bool
) -> MomentPanel:
    from analytic.moments import moment_boundary
    from sdesim.driver.spectrum import lyapunov_batch

    ch = chart_for(charts, 1.0, g)
    w = MOMENT_OMEGAS
    b2 = np.interp(w, ch.curve.omega, np.where(ch.curve.found, ch.curve.b_crit, np.nan))
    b4 = moment_boundary(ETA, w, 1.0, g, 4, B_RANGE)
    pts = [(ETA, float(x), float(b), 1.0, g) for x in w for b in LYAPUNOV_BS]
    est = lyapunov_batch(pts, paths=paths, t_end=t_end, progress=progress)
    shape = (len(w), len(LYAPUNOV_BS))
    lam = np.array([e.growth_rate for e in est]).reshape(shape)
    lo = np.array([e.ci95[0] for e in est]).reshape(shape)
    hi = np.array([e.ci95[1] for e in est]).reshape(shape)
    bas = almost_sure_boundary(w, LYAPUNOV_BS, lam)
    # the band: below it lambda's whole interval is negative, above it positive
    band_lo = almost_sure_boundary(w, LYAPUNOV_BS, hi)
    band_hi = almost_sure_boundary(w, LYAPUNOV_BS, lo)
    return MomentPanel(g, w, b2, b4, bas, band_lo, band_hi)


def _summary(p: MomentPanel) -> dict[str, int]:
    """The counts the claim reads: omegas where the p = 4 boundary lies below the mean-square
    one by more than 1e-3 (``b2`` is the chart's curve interpolated linearly from its 161
    omegas, off by up to about that on a tongue's flank), and where the almost-sure band's
    lower end lies above the mean-square boundary (NaN: lambda's interval stays negative up to
    the window's top, which is above it)."""
    top = B_RANGE[1]
    ok = np.isfinite(p.b2) & np.isfinite(p.b4)
    above = np.isfinite(p.b2) & (np.where(np.isfinite(p.bas_lo), p.bas_lo, 2 * top) > p.b2)
    return {
        "fourth_below": int(np.sum(p.b4[ok] < p.b2[ok] - 1e-3)),
        "compared": int(ok.sum()),
        "as_above": int(np.sum(above)),
    }


def moments_data(
    charts: dict[tuple[float, float], Any],
    *,
    paths: int = 512,
    t_end: float = 500.0,
    progress: bool = False,
) -> MomentsData:
    """Beyond the mean square (docs/moments.md): on the (omega, b) plane for Fig. 4's
    parameters, the almost-sure boundary (Monte Carlo ``lambda = 0``) and the fourth-moment
    boundary (p = 4 hierarchy) beside the mean-square one, and ``Lambda(p)`` at one point by
    both methods."""
    from sdesim.driver.spectrum import moment_spectrum

    panels = [_moment_panel(charts, g, paths, t_end, progress) for g in MOMENT_GAMMAS]
    spec = moment_spectrum(
        *SPECTRUM_POINT, p=(-1.0, -0.5, 0.5, 1.0, 2.0, 4.0, 6.0), progress=progress
    )
    return MomentsData(panels, spec, {p.gamma: _summary(p) for p in panels}, paths, t_end)


def moments_rows(d: MomentsData) -> Rows:
    keys = (
        "gamma", "omega", "b_mean_square", "b_fourth_moment", "b_almost_sure",
        "b_almost_sure_low", "b_almost_sure_high",
    )  # fmt: skip
    rows: Rows = {k: [] for k in keys}
    for p in d.panels:
        cols = (np.full(len(p.omega), p.gamma), p.omega, p.b2, p.b4, p.bas, p.bas_lo, p.bas_hi)
        for k, v in zip(keys, cols, strict=True):
            rows[k].extend(np.asarray(v, dtype=float).tolist())
    return rows


def moments_meta(d: MomentsData) -> dict[str, Any]:
    return dict(
        figure="moments", eta=ETA, Omega=1.0, gammas=MOMENT_GAMMAS, paths=d.paths,
        t_end=d.t_end,
    )  # fmt: skip


@dataclass(frozen=True)
class TailData:
    """Plain against cloning at a heavy-tailed point: the hierarchy's rate (``analytic``),
    the plain average's estimate, interval and effective sample size (``plain``), cloning's
    estimate and interval (``cloning``), and the paths of each."""

    point: tuple[float, ...]
    analytic: float
    plain: tuple[float, tuple[float, float], float | None]
    cloning: tuple[float, tuple[float, float]]
    paths: tuple[int, int]


def tail_effect() -> TailData:
    """Plain against cloning estimates where E[Q] is carried by rare paths (small gamma)."""
    from analytic import growth_rate
    from sdesim.driver import simulate

    p = (ETA, 1.5, 0.8, 1.0, 0.1)
    kw: dict[str, Any] = dict(t_end=1000.0, dt=0.05, progress=False)
    plain = simulate(*p, paths=TAIL_PATHS[0], estimator="plain", **kw)
    robust = simulate(*p, paths=TAIL_PATHS[1], estimator="robust", **kw)
    ess = plain.diagnostics.ess if plain.diagnostics else None
    return TailData(
        p,
        float(growth_rate(*p).growth_rate),
        (plain.growth_rate, plain.ci95, ess),
        (robust.growth_rate, robust.ci95),
        TAIL_PATHS,
    )
