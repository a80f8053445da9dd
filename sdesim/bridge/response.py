"""A bridge's forced response in millimetres: eq. (6) ensembles for constant and falling gamma,
with the walkers' own damping, marked where the linear model's range ends (docs/bridge.md)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from analytic._validate import ParameterError, check_int, check_positive
from analytic.bridge.comfort import COMFORT_CLASSES
from analytic.bridge.run_inputs import SYNC_MM
from sdesim.driver import forced_response
from sdesim.model import lateral_displacement_mm

__all__ = ["SYNC_MM", "BridgeResponse", "bridge_response", "linear_limit_mm"]
#: The linear model's range (docs/bridge.md): cable rotations up to 0.1 rad (sin th = th to
#: 0.2 %), and peak accelerations below the comfort classes' "unacceptable" limit, beyond which
#: people stop walking normally and the paper's force law no longer describes them.
LINEAR_THETA_RAD = 0.1
LINEAR_ACCELERATION_M_S2 = COMFORT_CLASSES[-2].upper  # where "unacceptable" begins


@dataclass(frozen=True)
class BridgeResponse:
    """RMS lateral deck displacement over time for one crowd.

    Attributes
    ----------
    times_s : ndarray, shape (T,)
    rms_mm : dict[str, ndarray]
        ``"constant gamma"`` and ``"synchronising gamma"`` (when run), each shape (T,);
        NaN from the first time the run leaves the linear model's range.
    pedestrians, gamma, sync_mm, growth_rate : float
        The crowd, the phase noise at small amplitude, the law's scale, and the analytic
        mean-square growth rate at this crowd and gamma [1/s].
    linear_until_s : dict[str, float | None]
        Per run, the time [s] it left the linear range (:func:`linear_limit_mm`), or None.
    linear_limit_mm : float
        The RMS displacement [mm] at which the linear model stops meaning anything.
    """

    times_s: np.ndarray
    rms_mm: dict[str, np.ndarray]
    pedestrians: float
    gamma: float
    sync_mm: float | None
    growth_rate: float
    linear_until_s: dict[str, float | None]
    linear_limit_mm: float

    def as_dict(self) -> dict[str, Any]:
        last = {k: v[np.isfinite(v)] for k, v in self.rms_mm.items()}
        return {
            "pedestrians": self.pedestrians,
            "gamma": self.gamma,
            "sync_mm": self.sync_mm,
            "growth_rate": self.growth_rate,
            "t_end_s": float(self.times_s[-1]),
            "final_rms_mm": {k: float(v[-1]) if v.size else None for k, v in last.items()},
            "linear_limit_mm": self.linear_limit_mm,
            "linear_until_s": self.linear_until_s,
            "beyond_linear": any(t is not None for t in self.linear_until_s.values()),
            "linear_criterion": (
                f"RMS cable rotation <= {LINEAR_THETA_RAD:g} rad and peak acceleration "
                f"(sqrt(2) omega^2 x_rms) <= {LINEAR_ACCELERATION_M_S2:g} m/s^2"
            ),
        }

    def format(self) -> str:
        """The runs' RMS displacement at the end, and where they left the linear range."""
        d = self.as_dict()
        finals = ", ".join(f"{k} {v:.3g} mm" for k, v in d["final_rms_mm"].items() if v is not None)
        beyond = {k: t for k, t in self.linear_until_s.items() if t is not None}
        tail = (
            ""
            if not beyond
            else f"; LEFT THE LINEAR MODEL'S RANGE ({d['linear_criterion']}, RMS "
            f"{self.linear_limit_mm:.3g} mm) at "
            + ", ".join(f"{k} t = {t:g} s" for k, t in beyond.items())
            + ": later values are not shown"
        )
        return (
            "forced response, eq. (6) with the walkers' damping, from rest: "
            f"{self.pedestrians:.0f} pedestrians, gamma = {self.gamma:g} (growth rate "
            f"{self.growth_rate:+.3g} 1/s); RMS lateral displacement at the end of the "
            f"linear range or of {d['t_end_s']:g} s: {finals}{tail}"
        )


def _until_finite(
    eta: float, m: Any, Omega: float, gamma: float, sync: float | None, kw: dict[str, Any]
) -> Any:
    """The forced run, its span halved until it stays finite: a crowd far past the critical
    one leaves the linear range (and float64) within seconds, and only that part is wanted."""
    from sdesim.driver.results import SimulationOverflowError

    kw = dict(kw)
    for _ in range(12):
        try:
            return forced_response(
                eta, m.omega, m.b, Omega, gamma, m.eps3, sync_amplitude=sync, **kw
            )
        except SimulationOverflowError:
            kw["t_end"] = kw["t_end"] / 2
    raise ParameterError("the forced response overflows within the first seconds")


def linear_limit_mm(lever_arm_m: float, omega: float) -> float:
    """The RMS lateral displacement [mm] where the linear model's range ends: the smaller of
    :data:`LINEAR_THETA_RAD` of cable rotation and a peak acceleration sqrt(2) omega^2 x of
    :data:`LINEAR_ACCELERATION_M_S2`."""
    by_angle = lever_arm_m * LINEAR_THETA_RAD
    by_acceleration = LINEAR_ACCELERATION_M_S2 / (np.sqrt(2.0) * omega**2)
    return 1e3 * float(min(by_angle, by_acceleration))


def _mark_beyond(times: np.ndarray, x: np.ndarray, limit: float) -> tuple[np.ndarray, float | None]:
    over = np.flatnonzero(~(x <= limit))  # NaN and inf count as beyond
    if over.size == 0:
        return x, None
    k = int(over[0])
    out = x.astype(float).copy()
    out[k:] = np.nan
    return out, float(times[k])


def bridge_response(
    bridge: Any,
    *,
    pedestrians: float | None = None,
    gamma: float | None = None,
    sync_mm: float | None = SYNC_MM,
    t_end_s: float = 600.0,
    dt_s: float = 0.02,
    paths: int = 1024,
    seed: int = 0,
    progress: bool = False,
) -> BridgeResponse:
    """RMS lateral displacement [mm] of the deck under eq. (6), from rest, with the walkers'
    own damping (eta_eff = eta - k p N / M, :mod:`analytic.bridge.crowd`) and marked where it leaves the
    linear model's range (:func:`linear_limit_mm`).

    ``x_C = L1 sin(theta0) th`` (eq. 3).  ``pedestrians`` defaults to the bridge file's crowd;
    ``gamma`` to the first assessed gamma.  With ``sync_mm`` the phase noise falls with each
    path's amplitude (:func:`sdesim.forced_response`, model extension); ``None`` skips that run.
    """
    m = (
        bridge.model
        if pedestrians is None
        else bridge.model.with_crowd(
            float(check_positive("pedestrians", pedestrians, allow_zero=True))
        )
    )
    g = float(
        bridge.gammas[0] if gamma is None else check_positive("gamma", gamma, allow_zero=True)
    )
    paths = check_int("paths", paths, lo=2)
    scale_mm = float(lateral_displacement_mm(1.0, m.lever_arm))  # mm per radian of th
    kw: dict[str, Any] = dict(paths=paths, t_end=t_end_s, dt=dt_s, seed=seed, progress=progress)
    # the walkers' own damping lowers eta (analytic.bridge.crowd); past Arup's crowd it is negative
    cm = replace(bridge, model=m).crowd_mode()
    eta = cm.eta_eff(m.N_p)
    sync = None if sync_mm is None else float(check_positive("sync_mm", sync_mm)) / scale_mm
    runs = {
        "constant gamma": _until_finite(eta, m, bridge.Omega, g, None, kw),
        **(
            {}
            if sync is None
            else {"synchronising gamma": _until_finite(eta, m, bridge.Omega, g, sync, kw)}
        ),
    }
    times = min((r.times for r in runs.values()), key=len)
    runs = {
        k: replace(r, times=times, rms_theta=r.rms_theta[: len(times)]) for k, r in runs.items()
    }
    rate = cm.growth_rate(m.N_p, g)
    limit = linear_limit_mm(m.lever_arm, m.omega)
    rms, until = {}, {}
    for k, r in runs.items():
        rms[k], until[k] = _mark_beyond(times, r.displacement_mm(m.lever_arm), limit)
    return BridgeResponse(times, rms, float(m.N_p), g, sync_mm, rate, until, limit)
