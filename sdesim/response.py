"""A bridge's forced response in millimetres: eq. (6) ensembles for constant and falling gamma."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._validate import check_int, check_positive
from sdesim.driver import forced_response
from sdesim.model import lateral_displacement_mm

#: Default amplitude scale of the synchronisation law (model extension): the phase noise halves
#: at 10 mm of lateral deck amplitude.  Dallard et al. (2001) report pedestrians locking in at
#: amplitudes of a few to tens of mm; the value is a choice, to be set per bridge.
SYNC_MM = 10.0


@dataclass(frozen=True)
class BridgeResponse:
    """RMS lateral deck displacement over time for one crowd.

    Attributes
    ----------
    times_s : ndarray, shape (T,)
    rms_mm : dict[str, ndarray]
        ``"constant gamma"`` and ``"synchronising gamma"`` (when run), each shape (T,).
    pedestrians, gamma, sync_mm, growth_rate : float
        The crowd, the phase noise at small amplitude, the law's scale, and the analytic
        mean-square growth rate at this crowd and gamma [1/s].
    """

    times_s: np.ndarray
    rms_mm: dict[str, np.ndarray]
    pedestrians: float
    gamma: float
    sync_mm: float | None
    growth_rate: float

    def as_dict(self) -> dict[str, Any]:
        return {
            "pedestrians": self.pedestrians,
            "gamma": self.gamma,
            "sync_mm": self.sync_mm,
            "growth_rate": self.growth_rate,
            "t_end_s": float(self.times_s[-1]),
            "final_rms_mm": {k: float(v[-1]) for k, v in self.rms_mm.items()},
        }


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
    """RMS lateral displacement [mm] of the deck under eq. (6), from rest.

    ``x_C = L1 sin(theta0) th`` (eq. 3).  ``pedestrians`` defaults to the bridge file's crowd;
    ``gamma`` to the first assessed gamma.  With ``sync_mm`` the phase noise falls with each
    path's amplitude (:func:`sdesim.forced_response`, model extension); ``None`` skips that run.
    """
    from analytic import growth_rate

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
    runs = {"constant gamma": forced_response(m.eta, m.omega, m.b, bridge.Omega, g, m.eps3, **kw)}
    if sync_mm is not None:
        a_theta = float(check_positive("sync_mm", sync_mm)) / scale_mm
        runs["synchronising gamma"] = forced_response(
            m.eta, m.omega, m.b, bridge.Omega, g, m.eps3, sync_amplitude=a_theta, **kw
        )
    times = runs["constant gamma"].times
    rate = float(growth_rate(m.eta, m.omega, m.b, bridge.Omega, g).growth_rate)
    return BridgeResponse(
        times,
        {k: r.displacement_mm(m.lever_arm) for k, r in runs.items()},
        float(m.N_p),
        g,
        sync_mm,
        rate,
    )
