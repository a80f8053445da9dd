"""The paper's section model applied to a real bridge: the mean-square verdict and the
critical crowd per gamma (eq. 8 with the crowd's depth b(N), eq. 9), and the danger map of
lateral frequencies over the walkers' step band (paper, section 6)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._validate import check_positive
from analytic.bridge.crowd import arup_critical_pedestrians
from analytic.bridge.site import STEP_BAND_HZ, Bridge
from analytic.mathieu_chart import critical_b
from analytic.rate import growth_rate

__all__ = ["Assessment", "DangerMap", "GammaVerdict", "assess", "danger_map"]


@dataclass(frozen=True)
class GammaVerdict:
    """The bridge's mean-square verdict at one phase-noise intensity."""

    gamma: float
    growth_rate: float
    stable: bool
    method: str
    converged: bool
    b_crit: float | None
    critical_pedestrians: float | None


@dataclass(frozen=True)
class Assessment:
    """Everything a first assessment of a bridge gives (analytic side)."""

    bridge: Bridge
    coefficients: dict[str, float]
    verdicts: tuple[GammaVerdict, ...]
    arup_critical_pedestrians: float
    dangerous_band_hz: tuple[float, float]
    lateral_frequency_hz: float
    in_dangerous_band: bool

    def as_dict(self) -> dict[str, Any]:
        b = self.bridge
        return {
            "name": b.name,
            "coefficients": self.coefficients,
            "lateral_frequency_hz": self.lateral_frequency_hz,
            "step_frequency_hz": b.step_frequency_hz,
            "Omega": b.Omega,
            "damping_ratio": b.damping_ratio,
            "pedestrians": b.model.N_p,
            "calibrated": list(b.calibrated),
            "verdicts": [
                {**v.__dict__, "gamma_at_unit_Omega": v.gamma / math.sqrt(b.Omega)}
                for v in self.verdicts
            ],
            "stable": all(v.stable for v in self.verdicts),
            "critical_pedestrians": {str(v.gamma): v.critical_pedestrians for v in self.verdicts},
            "dangerous_band_hz": list(self.dangerous_band_hz),
            "in_dangerous_band": self.in_dangerous_band,
            "arup_critical_pedestrians": self.arup_critical_pedestrians,
            "arup_note": "outside estimate: N = 8 pi f zeta M / k, k = 300 N s/m (Dallard et al. 2001)",
        }


def assess(bridge: Bridge, *, b_max: float = 1.0) -> Assessment:
    """Mean-square verdict per gamma, critical crowd size per gamma, and the dangerous band.

    The critical crowd N_p(gamma) is the crowd at which b reaches b_crit(omega) of the chart at
    this bridge's (eta, omega, Omega, gamma) (None if no b <= ``b_max`` destabilises it).  The
    dangerous band is the paper's argument: the principal resonance omega = Omega/2 with the
    lateral step band 0.7-1.2 Hz gives lateral modes of 0.35-0.6 Hz.
    """
    m = bridge.model
    verdicts = []
    for g in bridge.gammas:
        r = growth_rate(m.eta, m.omega, m.b, bridge.Omega, g)
        c = critical_b(m.eta, [m.omega], bridge.Omega, g, b_range=(0.0, b_max))
        bc = float(c.b_crit[0]) if c.found[0] else None
        n_crit = m.crowd_size_for_b(bc) if bc is not None else None
        verdicts.append(
            GammaVerdict(
                gamma=g,
                growth_rate=float(r.growth_rate),
                stable=bool(r.stable),
                method=r.method,
                converged=bool(r.converged),
                b_crit=bc,
                critical_pedestrians=n_crit,
            )
        )
    f_lat = m.omega / (2 * math.pi)
    band = (STEP_BAND_HZ[0] / 2, STEP_BAND_HZ[1] / 2)
    return Assessment(
        bridge=bridge,
        coefficients=m.coefficients(),
        verdicts=tuple(verdicts),
        arup_critical_pedestrians=arup_critical_pedestrians(
            f_lat, bridge.damping_ratio, bridge.modal_mass_kg
        ),
        dangerous_band_hz=band,
        lateral_frequency_hz=f_lat,
        in_dangerous_band=bool(band[0] <= f_lat <= band[1]),
    )


@dataclass(frozen=True)
class DangerMap:
    """Critical crowd against the lateral mode frequency, over the lateral step band.

    For each lateral mode frequency f (the bridge's stiffness changed, its damping ratio, masses
    and geometry kept) the least critical crowd over step frequencies in the band, per gamma.

    Attributes
    ----------
    f_lat_hz : ndarray, shape (n,)
    f_step_hz : ndarray, shape (m,)
    gammas : tuple of float
    critical_pedestrians : ndarray, shape (len(gammas), n)
        min over the step band of N_p(b_crit); inf where no b <= b_max destabilises.
    worst_step_hz : ndarray, shape (len(gammas), n)
    pedestrians : float
        The crowd of the bridge file.
    """

    f_lat_hz: np.ndarray
    f_step_hz: np.ndarray
    gammas: tuple[float, ...]
    critical_pedestrians: np.ndarray
    worst_step_hz: np.ndarray
    pedestrians: float

    def band_at_crowd(self, k: int = 0) -> tuple[float, float] | None:
        """Lateral frequencies where the file's crowd is unstable (for ``gammas[k]``)."""
        bad = self.critical_pedestrians[k] <= self.pedestrians
        if not bad.any():
            return None
        return float(self.f_lat_hz[bad].min()), float(self.f_lat_hz[bad].max())

    def least_critical(self, k: int = 0) -> tuple[float, float]:
        """(f_lat [Hz], N_p) of the most dangerous lateral frequency for ``gammas[k]``."""
        i = int(np.argmin(self.critical_pedestrians[k]))
        return float(self.f_lat_hz[i]), float(self.critical_pedestrians[k, i])

    def as_dict(self, k: int = 0) -> dict[str, Any]:
        """The map at ``gammas[k]`` (the JSON's ``danger_map``; inf, no critical crowd, as
        null)."""
        f_worst, n_worst = self.least_critical(k)
        return {
            "gamma": self.gammas[k],
            "f_lat_hz": self.f_lat_hz.tolist(),
            "critical_pedestrians": self.critical_pedestrians[k].tolist(),
            "most_dangerous_hz": f_worst,
            "least_critical_pedestrians": n_worst,
            "unstable_band_at_crowd_hz": self.band_at_crowd(k),
        }

    def format(self, k: int = 0) -> str:
        """The map's finding at ``gammas[k]``, in words."""
        band = self.band_at_crowd(k)
        f_worst, n_worst = self.least_critical(k)
        lo, hi = self.f_lat_hz[0], self.f_lat_hz[-1]
        return (
            f"over lateral modes of {lo:g}-{hi:g} Hz (same damping ratio, gamma = "
            f"{self.gammas[k]:g}): the least critical crowd is {n_worst:.0f} at {f_worst:.2f} "
            f"Hz; with {self.pedestrians:g} pedestrians "
            + (
                "no lateral frequency is unstable"
                if band is None
                else f"modes of {band[0]:.2f}-{band[1]:.2f} Hz are unstable"
            )
        )


def danger_map(
    bridge: Bridge,
    *,
    f_lat_hz: Any = None,
    f_step_hz: Any = None,
    gammas: Any = None,
    b_max: float = 1.0,
) -> DangerMap:
    """Which lateral mode frequencies are dangerous for the 0.7-1.2 Hz lateral step band.

    The paper's argument (principal resonance omega = Omega/2, hence 0.35-0.6 Hz) made
    quantitative: for each mode frequency f, with the bridge's damping ratio, the critical crowd
    N_p = N(b_crit(2 pi f; eta = 4 pi zeta f, Omega = 2 pi f_step, gamma)) minimised over f_step.
    """
    f_lat = np.linspace(0.2, 1.4, 25) if f_lat_hz is None else np.asarray(f_lat_hz, dtype=float)
    f_step = (
        np.linspace(*STEP_BAND_HZ, 11) if f_step_hz is None else np.asarray(f_step_hz, dtype=float)
    )
    check_positive("f_lat_hz", f_lat)
    check_positive("f_step_hz", f_step)
    gs = tuple(bridge.gammas[:3]) if gammas is None else tuple(float(g) for g in gammas)
    m = bridge.model
    crit = np.full((len(gs), len(f_lat)), np.inf)
    worst = np.full((len(gs), len(f_lat)), np.nan)
    for k, g in enumerate(gs):
        for i, f in enumerate(f_lat):
            w = 2 * math.pi * f
            eta = 2 * bridge.damping_ratio * w
            for fs in f_step:
                c = critical_b(eta, [w], 2 * math.pi * fs, g, b_range=(0.0, b_max), confirm=False)
                if c.found[0]:
                    n = m.crowd_size_for_b(float(c.b_crit[0]))
                    if n < crit[k, i]:
                        crit[k, i], worst[k, i] = n, fs
    return DangerMap(f_lat, f_step, gs, crit, worst, float(m.N_p))
