"""The numbers of the paper's Figs. 2-6, gathered from the tasks' results (no drawing here).

Each figure is a frozen record built from :func:`~sdesim.reproduce.tasks.run_tasks`'s results;
``*_rows`` gives the CSV written beside the figure and ``*_meta`` its provenance parameters.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from sdesim.reproduce.curves import AboveScan, principal_tip
from sdesim.reproduce.inputs import (
    B_RANGE,
    CHART_GAMMAS,
    CHART_OMEGAS,
    ETA,
    FIG2_ETAS,
    FIG2_GAMMAS,
    FIG6_GAMMAS,
    OMEGA_RANGE,
    WIDE_OMEGA_RANGE,
)
from sdesim.reproduce.tasks import Task

Rows = dict[str, list[Any]]


@dataclass(frozen=True)
class Fig2Data:
    """Fig. 2: Omega = 1, the transition curve per ``(gamma, eta)``
    (:class:`analytic.mathieu_chart.CriticalCurve` on :data:`FIG2_OMEGAS`)."""

    curves: dict[tuple[float, float], Any]


@dataclass(frozen=True)
class ChartsData:
    """Figs. 3-5: the chart (:class:`analytic.mathieu_chart.StabilityChart`) per gamma at one Omega,
    and the second scan above each chart's curve (:class:`~sdesim.reproduce.curves.AboveScan`)."""

    number: int
    Omega: float
    charts: dict[float, Any]
    above: dict[float, AboveScan]

    @property
    def checked(self) -> int:
        """Grid points above the curves, over the six charts."""
        return sum(a.checked for a in self.above.values())

    @property
    def returns(self) -> int:
        """Points among them where stability returns."""
        return sum(len(a.stable) for a in self.above.values())


@dataclass(frozen=True)
class Fig6Data:
    """Fig. 6, per Omega and one entry per gamma of :data:`FIG6_GAMMAS`: b_min
    (:class:`analytic.mathieu_chart.BMin`) on the paper's window (``paper``) and on the wide one
    (``wide``); b_crit at omega = Omega/2 (``half``, NaN: stable up to b = 1); the principal
    tongue's least b and its omega (``tip``, from the wide window; NaN: no tip of its own)."""

    paper: dict[float, list[Any]]
    wide: dict[float, list[Any]]
    half: dict[float, list[float]]
    tip: dict[float, list[tuple[float, float]]]


def fig2_data(results: dict[Task, Any]) -> Fig2Data:
    return Fig2Data(
        {(g, e): results[("curve", e, g)] for g in FIG2_GAMMAS for e in FIG2_ETAS},
    )


def fig2_rows(d: Fig2Data) -> Rows:
    rows: Rows = {k: [] for k in ("gamma", "eta", "omega", "b_crit", "confirmed")}
    for g in FIG2_GAMMAS:
        for eta in FIG2_ETAS:
            c = d.curves[(g, eta)]
            for k, v in (("gamma", g), ("eta", eta)):
                rows[k].extend([v] * len(c.omega))
            rows["omega"].extend(c.omega)
            rows["b_crit"].extend(c.b_crit)
            rows["confirmed"].extend(c.confirmed)
    return rows


def fig2_meta() -> dict[str, Any]:
    return dict(
        figure=2, Omega=1.0, etas=FIG2_ETAS, gammas=FIG2_GAMMAS, omega_range=OMEGA_RANGE,
        b_range=B_RANGE,
    )  # fmt: skip


def charts_data(number: int, results: dict[Task, Any]) -> ChartsData:
    Omega = CHART_OMEGAS[number]
    pairs = {g: results[("chart", Omega, g)] for g in CHART_GAMMAS}
    return ChartsData(
        number, Omega, {g: p[0] for g, p in pairs.items()}, {g: p[1] for g, p in pairs.items()}
    )


def charts_rows(d: ChartsData) -> Rows:
    rows: Rows = {k: [] for k in ("gamma", "omega", "b_crit", "confirmed")}
    for g in CHART_GAMMAS:
        ch = d.charts[g]
        rows["gamma"].extend([g] * len(ch.curve.omega))
        rows["omega"].extend(ch.curve.omega)
        rows["b_crit"].extend(ch.curve.b_crit)
        rows["confirmed"].extend(ch.curve.confirmed)
    return rows


def charts_meta(d: ChartsData) -> dict[str, Any]:
    return dict(
        figure=d.number, eta=ETA, Omega=d.Omega, gammas=CHART_GAMMAS, omega_range=OMEGA_RANGE,
        b_range=B_RANGE,
    )  # fmt: skip


def fig6_data(results: dict[Task, Any]) -> Fig6Data:
    """Fig. 6's record; the principal tips are refined here (in this process: only where
    b_min is not the tip already, a few points)."""

    def side(kind: str) -> dict[float, list[Any]]:
        return {om: [results[(kind, om, g)] for g in FIG6_GAMMAS] for om in CHART_OMEGAS.values()}

    wide = side("bmin_wide")
    tip = {
        om: [principal_tip(r, ETA, om, g) for r, g in zip(res, FIG6_GAMMAS, strict=True)]
        for om, res in wide.items()
    }
    return Fig6Data(side("bmin"), wide, side("half"), tip)


def _num(x: float | None) -> float:
    return float("nan") if x is None else float(x)


def fig6_rows(d: Fig6Data) -> Rows:
    """One row per (window, Omega, gamma): b_min, where, at the edge or not; b_crit at
    Omega/2 and the principal tip (the same on both windows: they lie inside the paper's)."""
    keys = (
        "window_max", "Omega", "gamma", "b_min", "omega_at", "at_edge", "b_crit_half",
        "b_principal", "omega_principal",
    )  # fmt: skip
    rows: Rows = {k: [] for k in keys}
    for window, side in ((OMEGA_RANGE, d.paper), (WIDE_OMEGA_RANGE, d.wide)):
        for Omega, res in side.items():
            rows["window_max"].extend([window[1]] * len(res))
            rows["Omega"].extend([Omega] * len(res))
            rows["gamma"].extend(FIG6_GAMMAS)
            rows["b_min"].extend(np.array([_num(r.b_min) for r in res]))
            rows["omega_at"].extend([_num(r.omega_at) for r in res])
            rows["at_edge"].extend(np.array([r.at_edge for r in res]))
            rows["b_crit_half"].extend(d.half[Omega])
            rows["b_principal"].extend([t[0] for t in d.tip[Omega]])
            rows["omega_principal"].extend([t[1] for t in d.tip[Omega]])
    return rows


def fig6_meta() -> dict[str, Any]:
    return dict(
        figure=6, eta=ETA, gammas=FIG6_GAMMAS, omega_range=OMEGA_RANGE,
        wide_omega_range=WIDE_OMEGA_RANGE, b_range=B_RANGE,
    )  # fmt: skip
