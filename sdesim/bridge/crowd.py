"""The combined model's critical crowd checked by Monte Carlo on eq. (8) (docs/bridge.md).

The analytic half (:func:`analytic.bridge.crowd.combined_critical_pedestrians`) finds the least crowd N* at
which eq. (8), with the walkers' damping eta_eff(N) = eta - k p N / M (or Macdonald's walkers'
eta_eff and omega_eff, eq. 2 of analytic.bridge.crowd) and the depth
b(N) = b_1 N, loses mean-square stability.  Here the Monte Carlo estimates the growth rate
Lambda(N) on crowds just below N* (where eta_eff >= 0, the range eq. 8 is simulated in), fits
Lambda = a + s N by weighted least squares, and gives the crowd where the fit crosses zero
with its 95% interval (Fieller's, for the ratio -a / s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._validate import ParameterError
from analytic.bridge.crowd import CrowdMode, combined_critical_pedestrians

__all__ = [
    "CriticalCrowdCheck",
    "crossing_record",
    "critical_pedestrians_mc",
    "rate_zero_crossing",
]

#: Crowds simulated, as shares of the analytic critical crowd (eta_eff >= 0 at every one).
SHARES = (0.6, 0.75, 0.9, 1.0)
Z95 = 1.959964  # the normal 97.5 % point: half-widths to standard errors and back


@dataclass(frozen=True)
class CriticalCrowdCheck:
    """The Monte Carlo's critical crowd beside the analytic one, for one mode and gamma."""

    gamma: float
    analytic: float
    pedestrians: tuple[float, ...]
    rates: tuple[float, ...]
    rates_ci95: tuple[tuple[float, float], ...]
    analytic_rates: tuple[float, ...]
    estimate: float
    ci95: tuple[float, float]
    paths: int
    t_end_s: float
    runtime_s: float

    @property
    def holds(self) -> bool:
        """Whether the Monte Carlo interval holds the analytic critical crowd."""
        return self.ci95[0] <= self.analytic <= self.ci95[1]

    def format(self) -> str:
        """The check's estimate and interval against the analytic value, in words."""
        lo, hi = self.ci95
        return (
            f"Monte Carlo at gamma = {self.gamma:g}: {self.estimate:.1f} [{lo:.1f}, {hi:.1f}] "
            f"({'holds' if self.holds else 'MISSES'} the analytic value)"
        )

    def as_dict(self) -> dict[str, Any]:
        return {
            **crossing_record(self),
            "analytic_growth_rate": list(self.analytic_rates),
            "paths": self.paths,
            "t_end_s": self.t_end_s,
            "runtime_s": self.runtime_s,
        }


def crossing_record(check: Any) -> dict[str, Any]:
    """The JSON keys a Monte Carlo critical crowd shares with every other (this module's check
    on eq. 8 and :class:`sdesim.bridge.walkers.WalkerCheck`): the crossing and its interval
    against the analytic crowd, the crowds run and their rates."""
    return {
        "gamma": check.gamma,
        "analytic": check.analytic,
        "estimate": check.estimate,
        "ci95": list(check.ci95),
        "holds": check.holds,
        "pedestrians": list(check.pedestrians),
        "growth_rate": list(check.rates),
        "growth_rate_ci95": [list(c) for c in check.rates_ci95],
    }


def _fieller(a: float, s: float, va: float, vs: float, cas: float, z: float) -> tuple[float, float]:
    """95% interval of x = -a / s from the fit's (co)variances (Fieller 1954)."""
    # {x : (a + s x)^2 <= z^2 (va + 2 x cas + x^2 vs)}
    A = s * s - z * z * vs
    B = 2 * (a * s - z * z * cas)
    C = a * a - z * z * va
    disc = B * B - 4 * A * C
    if A <= 0 or disc < 0:
        return (-math.inf, math.inf)  # the slope is not distinct from zero
    r = math.sqrt(disc)
    return ((-B - r) / (2 * A), (-B + r) / (2 * A))


def rate_zero_crossing(pedestrians: Any, rates: Any, sd: Any) -> tuple[float, tuple[float, float]]:
    """Where the weighted least-squares line Lambda = a + s N through the rates (standard
    errors ``sd``) crosses zero, -a / s, with its 95% interval (Fieller's)."""
    X = np.column_stack([np.ones(len(pedestrians)), np.asarray(pedestrians, dtype=float)])
    W = np.diag(1.0 / np.maximum(np.asarray(sd, dtype=float), 1e-300) ** 2)
    cov = np.linalg.inv(X.T @ W @ X)
    a, s = cov @ X.T @ W @ np.asarray(rates, dtype=float)
    lo, hi = _fieller(float(a), float(s), cov[0, 0], cov[1, 1], cov[0, 1], Z95)
    return float(-a / s), (float(lo), float(hi))


def critical_pedestrians_mc(
    mode: CrowdMode,
    gamma: float,
    *,
    paths: int = 2048,
    t_end_s: float | None = None,
    dt_s: float | None = None,
    seed: int = 0,
    progress: bool = False,
) -> CriticalCrowdCheck:
    """Monte Carlo estimate of the combined model's critical crowd with its 95% interval.

    ``t_end_s`` [s] defaults to 40 damping times 1/eta, ``dt_s`` [s] to 1/40 of the crowd's
    period.
    """
    from analytic import growth_rate
    from sdesim.driver import simulate

    n_star = combined_critical_pedestrians(mode, gamma)
    if not math.isfinite(n_star):
        raise ParameterError("no crowd destabilises this mode: nothing to check")
    t_end = 40.0 / mode.eta if t_end_s is None else float(t_end_s)
    dt = 2 * math.pi / mode.Omega / 40 if dt_s is None else float(dt_s)
    crowds = tuple(float(f * n_star) for f in SHARES)
    pts = [
        (max(mode.eta_eff(n), 0.0), mode.omega_eff(n), mode.b_per_walker * n, mode.Omega, gamma)
        for n in crowds
    ]
    # one seed per crowd: independent errors, as the weighted fit below assumes
    res = [
        simulate(*p, paths=paths, t_end=t_end, dt=dt, seed=seed + k, progress=progress)
        for k, p in enumerate(pts)
    ]
    lam = np.array([r.growth_rate for r in res])
    ci = [tuple(map(float, r.ci95)) for r in res]
    sd = np.array([(hi - lo) / (2 * Z95) for lo, hi in ci])
    est, (lo, hi) = rate_zero_crossing(crowds, lam, sd)
    analytic_rates = tuple(float(growth_rate(*p).growth_rate) for p in pts)
    return CriticalCrowdCheck(
        gamma=float(gamma),
        analytic=float(n_star),
        pedestrians=crowds,
        rates=tuple(float(x) for x in lam),
        rates_ci95=tuple(ci),  # type: ignore[arg-type]
        analytic_rates=analytic_rates,
        estimate=est,
        ci95=(lo, hi),
        paths=paths,
        t_end_s=t_end,
        runtime_s=float(sum(r.runtime_s for r in res)),
    )
