"""The numbers the paper's claims are judged on, measured from a run's figures
(:class:`~sdesim.reproduce.run.Reproduction`) and a few direct computations; the judges live
in :mod:`sdesim.claims`.  Each claim is built once; :func:`claims` returns them in the
paper's order (:data:`sdesim.claims.SECTIONS`)."""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

import numpy as np

from analytic import b_min, floquet_growth_rate, spectral_abscissa
from sdesim import claims as C
from sdesim.claims import Claim
from sdesim.reproduce.curves import curve_dips, tongue_width
from sdesim.reproduce.figdata import ChartsData, Fig2Data, Fig6Data
from sdesim.reproduce.inputs import (
    CHART_GAMMAS,
    ETA,
    FIG6_GAMMAS,
    MC_GAMMAS,
    SPECTRUM_POINT,
    WIDE_OMEGA_RANGE,
    Z_LIMIT,
)
from sdesim.reproduce.montecarlo import McFigureData, MomentsData, TailData
from sdesim.reproduce.run import Reproduction


def claims(rep: Reproduction) -> list[Claim]:
    """Judge each claim of the paper on the figures' data (and a few direct computations), in
    the paper's order."""
    out: list[Claim] = [_erratum(), _eq16_precision(), secondary_resonance_claim(), _truncation()]
    if rep.fig2 is not None:
        out.append(fig2_claim(rep.fig2))
    if rep.figs345:
        out.append(shading_claim(list(rep.figs345.values())))
    if rep.fig6 is not None:
        out += fig6_claims(rep.fig6)
    out += list(_millennium())
    if rep.mc:
        out.append(overlay_claim(rep.mc))
    if rep.tail is not None:
        out.append(tail_claim(rep.tail))
    if rep.moments is not None:
        out.append(moments_claim(rep.moments))
    order = {s: i for i, s in enumerate(C.SECTIONS)}
    return sorted(out, key=lambda c: order[c.section])  # stable: each section in the order above


def _num(x: Any) -> float:
    return float("nan") if x is None else float(x)


def fig2_claim(d: Fig2Data) -> Claim:
    """Fig. 2: per gamma and eta (those of ``d``), b_min, the principal tongue's width 0.1
    above it (root-found: :func:`~sdesim.reproduce.curves.tongue_width`) and the unstable
    area (the window's share above the curve, as a mean over the curve's omegas)."""
    gammas = sorted({g for g, _ in d.curves})
    etas = sorted({e for _, e in d.curves})
    rows_b, rows_w, rows_a = [], [], []
    for g in gammas:
        curves = [d.curves[(g, e)] for e in etas]
        mins = [b_min(e, 1.0, g, curve=c) for e, c in zip(etas, curves, strict=True)]
        rows_b.append([_num(m.b_min) for m in mins])
        rows_w.append(
            [tongue_width(c, m, e, 1.0, g) for c, m, e in zip(curves, mins, etas, strict=True)]
        )
        rows_a.append([float(np.nanmean(np.where(c.found, 1.0 - c.b_crit, 0.0))) for c in curves])
    return C.eta_moves_curves(etas, gammas, rows_b, rows_w, rows_a)


def shading_claim(figs: list[ChartsData]) -> Claim:
    """Figs. 3-5's shading: the second scan above each chart's curve, over all charts."""
    where = [
        f"Omega = {d.Omega:g}, gamma = {g:g}: ({w:.3f}, {b:.2f})"
        for d in figs
        for g, a in d.above.items()
        for w, b in a.stable
    ]
    charts = sum(len(d.above) for d in figs)
    return C.stability_returns(sum(d.checked for d in figs), len(where), where, charts)


def fig6_claims(d: Fig6Data) -> list[Claim]:
    """Fig. 6's claims (and Figs. 3-5's at omega = Omega/2 and on the tongues, which read the
    same runs): each once, on the paper's window, except the restriction to gamma < 1, which
    reads the wide window (Fig. 6 (b)) to tell the tongue's fall from the window's edge."""
    Omegas = sorted(d.paper)
    at = [[_num(r.omega_at) for r in d.paper[om]] for om in Omegas]
    bm = [[_num(r.b_min) for r in d.paper[om]] for om in Omegas]
    out = [
        C.worst_case_at_half(Omegas, FIG6_GAMMAS, at),
        C.bmin_falls_with_Omega(Omegas, FIG6_GAMMAS, bm),
    ]
    for i, Omega in enumerate(Omegas):
        edge = [bool(r.at_edge) for r in d.paper[Omega]]
        out.append(C.bmin_rises_below_one(Omega, FIG6_GAMMAS, bm[i], edge))
        out.append(C.bmin_falls_beyond_one(Omega, C.bmin_trend(FIG6_GAMMAS, bm[i], edge)))
        out.append(C.worst_case_drift(Omega, FIG6_GAMMAS, at[i], edge))
        out.append(C.less_stable_below_one(Omega, FIG6_GAMMAS, d.half[Omega]))
        out.append(_restriction(Omega, d.wide[Omega], d.half[Omega]))
    if 1.0 in d.wide:
        out.append(tongue_claim(d.wide[1.0]))
    return out


def _restriction(Omega: float, wide: list[Any], half: list[float]) -> Claim:
    b_of = [_num(r.b_min) for r in wide]
    edge = [bool(r.at_edge) for r in wide]
    trend = C.bmin_trend(FIG6_GAMMAS, b_of, edge)
    beyond = [
        _num(r.omega_at) / Omega
        for r, g in zip(wide, FIG6_GAMMAS, strict=True)
        if g > trend.peak and not r.at_edge
    ]
    at_beyond = max(beyond) if beyond else float("nan")
    return C.gamma_restriction(Omega, trend, FIG6_GAMMAS, half, at_beyond)


def tongue_claim(wide: list[Any]) -> Claim:
    """The tongues' tips (the curve's dips, omega/Omega) on the wide window at Omega = 1, at
    the charts' gammas (Fig. 6 (b)'s runs, the same curves as Figs. 3-5's on [0, 2])."""
    by_gamma = dict(zip(FIG6_GAMMAS, wide, strict=True))
    dips = []
    for g in CHART_GAMMAS:
        c = by_gamma[g].curve
        dips.append([float(c.omega[i]) for i in curve_dips(c)])
    return C.tongue_positions(CHART_GAMMAS, dips, WIDE_OMEGA_RANGE[1])


def overlay_claim(mc: tuple[McFigureData, ...]) -> Claim:
    """Every Monte Carlo point of the figures ``fig3_mc``-``fig5_mc`` (its estimate and its own
    interval) against the hierarchy."""
    lines = [ln for d in mc for ln in d.lines]
    est = [r.growth_rate for ln in lines for r in ln.runs]
    lo = [r.ci95[0] for ln in lines for r in ln.runs]
    hi = [r.ci95[1] for ln in lines for r in ln.runs]
    a = [x for ln in lines for x in ln.analytic]
    return C.mc_overlay(est, lo, hi, a, MC_GAMMAS, Z_LIMIT)


def tail_claim(t: TailData) -> Claim:
    return C.plain_average_tail(t.point, t.analytic, t.plain, t.cloning, t.paths)


def moments_claim(m: MomentsData) -> Claim:
    spec = m.spectrum
    k2, k4 = spec.p.index(2.0), spec.p.index(4.0)
    return C.beyond_mean_square(
        SPECTRUM_POINT,
        _num(spec.Lambda[k2]),
        _num(spec.Lambda[k4]),
        (spec.Lambda_mc[k4], *spec.Lambda_mc_ci95[k4]),
        (spec.lyapunov, *spec.lyapunov_ci95),
        sum(v["fourth_below"] for v in m.summary.values()),
        sum(v["as_above"] for v in m.summary.values()),
    )


@functools.cache  # pure: one computation per process and arguments
def secondary_resonance_claim(eta: float = ETA, Omega: float = 1.0) -> Claim:
    """Eq. (17) at gamma = 0 (Floquet): the rate at omega = Omega for b = 0.05, and the least b
    of the second tongue (near omega = Omega) and of the principal one (near Omega/2), each
    measured on the transition curve by ``b_min``."""
    second = b_min(eta, Omega, 0.0, omega_range=(0.8 * Omega, 1.1 * Omega), n_omega=61)
    principal = b_min(eta, Omega, 0.0, omega_range=(0.4 * Omega, 0.6 * Omega), n_omega=11)
    small = float(floquet_growth_rate(eta, Omega, 0.05, Omega).growth_rate)
    return C.secondary_resonance(
        small,
        0.05,
        _num(second.b_min),
        _num(second.omega_at),
        _num(principal.b_min),
        _num(principal.omega_at),
    )


EQ16_DEPTHS = (0.05, 0.1, 0.2, 0.3)


@functools.cache  # pure and argument-free: one computation per process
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


#: n = 15 against n = 60 is judged to the hierarchy's own convergence check (1e-6).
TRUNCATION_TOL = 1e-6


@functools.cache  # pure and argument-free: one computation per process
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
    return C.hierarchy_truncation((raw, raw60, fl), float(d.max()), int(d.size), TRUNCATION_TOL)


MILLENNIUM = Path(__file__).parent.parent / "examples" / "millennium_central.toml"
MILLENNIUM_NAME = "the Millennium example (sdesim/examples/millennium_central.toml)"


@functools.cache  # pure and argument-free: one computation per process
def _erratum() -> Claim:
    from analytic import read_bridge

    m = read_bridge(MILLENNIUM).model
    return C.eps3_erratum(m.eps1, m.eps3, MILLENNIUM_NAME)


@functools.cache  # pure and argument-free: one computation per process
def _millennium() -> tuple[Claim, Claim]:
    """Section 6 twice: the paper's model (critical crowd per gamma, no walkers' damping) and
    the model with the walkers' own damping (the combined critical crowd at the file's first
    gamma)."""
    from analytic import assess, combined_critical_pedestrians, read_bridge

    a = assess(read_bridge(MILLENNIUM))
    mode, gamma = a.bridge.crowd_mode(), a.bridge.gammas[0]
    crowd = int(round(a.bridge.model.N_p))
    head = (a.bridge.name, a.lateral_frequency_hz, a.dangerous_band_hz, crowd)
    paper = C.millennium_inevitable(
        *head, [v.gamma for v in a.verdicts], [_num(v.critical_pedestrians) for v in a.verdicts]
    )
    walkers = C.millennium_with_walkers(
        *head,
        gamma,
        combined_critical_pedestrians(mode, gamma),
        float(mode.arup_critical_pedestrians),
    )
    return paper, walkers
