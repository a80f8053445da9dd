"""Each model's critical crowd for one lateral mode, side by side (docs/walkers.md, docs/bridge.md).

* ``arup``: Arup's formula 2 zeta omega M / (k p), the file's constant k
  (:func:`analytic.bridge.crowd.arup_critical_pedestrians`);
* ``combined``: eq. (8) with the walkers' damping under the file's ``walker_model``, at the
  file's first gamma (:func:`analytic.bridge.crowd.combined_critical_pedestrians`);
* ``synchrony``: the closed form of Strogatz et al. (2005) for the file's ``[synchrony]``
  walkers on this mode (eq. S1 below);
* ``synchrony_damped``: the same walkers with the walkers' damping of ``walker_model`` as
  well (eq. S2): the fragility curves' model (:mod:`sdesim.bridge.fragility`);
* ``macdonald``: Macdonald's balancing walkers alone, eq. (W4), with the file's kappa
  (``walkers.absolute_share``); ``macdonald_relative`` and ``macdonald_absolute`` the two
  readings of Hof's law, kappa = 0 and 1, side by side.

The synchrony model linearised about the incoherent crowd (docs/bridge.md) loses stability
where the deck's damping equals the walkers' phase-locking gain,

    B = pi G C P(Omega_0) sin(alpha) N / (2 Omega_0),                                   (S1)

P the density of the walkers' own frequencies [s] at the mode's Omega_0 (exact for a law
symmetric about Omega_0; elsewhere the principal-value part, which only pulls the frequency,
is left out).  With the walkers' damping too, B becomes B + p N c (c = -k, or Macdonald's mean
c_p at the crowd-shifted frequency, whose added mass moves Omega_0 to Omega_N):

    B + p N c(Omega_N) = pi G C P(Omega_N) sin(alpha) N / (2 Omega_N).                    (S2)

A crowd is ``inf`` where a model has none and ``nan`` where it does not apply (no
``[synchrony]`` table); the JSON gives both as null.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy.optimize import brentq

from analytic._validate import ParameterError
from analytic.bridge.crowd import (
    CrowdMode,
    arup_critical_pedestrians,
    combined_critical_pedestrians,
)
from analytic.bridge.macdonald import population_force
from analytic.bridge.macdonald_crowd import MacdonaldMode, macdonald_critical_pedestrians
from analytic.bridge.run_inputs import SynchronyInputs, SynchronyLaw
from analytic.bridge.site import Bridge

__all__ = [
    "CLOSED_FORM_MODELS",
    "MODELS",
    "critical_pedestrians_by_model",
    "model_bridge",
    "moving_mass",
    "net_damping_rate",
    "synchrony_critical_pedestrians",
    "synchrony_damped_critical_pedestrians",
    "synchrony_gain",
]

#: The models, in the order the report lists them.
MODELS = (
    "arup",
    "combined",
    "synchrony",
    "synchrony_damped",
    "macdonald",
    "macdonald_relative",
    "macdonald_absolute",
)
#: The models whose crowd is a closed form or a scalar root (milliseconds): the ones a
#: variance-based sensitivity index can afford thousands of evaluations of.  ``combined``
#: needs a root of eq. (8)'s growth rate (a tenth of a second and more each).
CLOSED_FORM_MODELS = tuple(m for m in MODELS if m != "combined")


def _density(omega: float, mean: float, sigma: float) -> float:
    """The normal density of the walkers' own frequencies at ``omega`` [s]."""
    z = (omega - mean) / sigma
    return math.exp(-0.5 * z * z) / (sigma * math.sqrt(2.0 * math.pi))


def synchrony_gain(s: SynchronyLaw, omega: float, centre: float) -> float:
    """The walkers' phase-locking gain per walker at the mode's ``omega`` [N s/m]: the right
    side of eq. (S1) over N, pi G C P(omega) sin(alpha) / (2 omega), the walkers' law centred
    on ``centre`` [rad/s] unless the table gives its mean."""
    mean = centre if s.mean_rad_s is None else s.mean_rad_s
    p = _density(omega, mean, s.sigma_rad_s)
    return math.pi * s.G_n * s.C_per_m_s * p * math.sin(s.alpha_rad) / (2.0 * omega)


def synchrony_critical_pedestrians(mode: CrowdMode, s: SynchronyLaw) -> float:
    """Eq. (S1): the synchrony model's critical crowd on ``mode`` [walkers], its walkers
    centred on the mode unless ``s`` gives their mean; ``inf`` for a lag with sin(alpha) <= 0.

    Examples
    --------
    Strogatz et al.'s published north span (B = 1.10e4 kg/s, Omega_0 = 6.47 rad/s, G = 30 N,
    C = 16 1/(m s), sigma = 0.63 rad/s): 149 walkers.

    >>> m = CrowdMode(6.4698, 1.10e4 / 1.13e5, 1.13e5, 0.5, 0.0, 6.4698)
    >>> s = SynchronyLaw(30.0, 16.0, math.pi / 2, 0.63, None, 0.0)
    >>> round(synchrony_critical_pedestrians(m, s))
    149
    """
    gain = synchrony_gain(s, mode.omega, mode.omega)
    if gain <= 0:
        return math.inf
    return mode.eta * mode.modal_mass_kg / gain


def synchrony_damped_critical_pedestrians(mode: CrowdMode, s: SynchronyLaw) -> float:
    """Eq. (S2): the synchrony model with the walkers' damping too [walkers] (``inf``: none
    within a crowd whose mass on the mode is half the modal mass, as in eq. W4's search).

    Under a constant k it is B / (gain + p k); under Macdonald's walkers the least root of
    eq. (S2) on a scan of 32 crowds a factor 1.3 apart, refined by Brent's method."""
    B = mode.eta * mode.modal_mass_kg
    if mode.walkers is None:
        total = synchrony_gain(s, mode.omega, mode.omega) + mode.k * mode.participation
        return B / total if total > 0 else math.inf
    law = MacdonaldMode(
        mode.frequency_hz, mode.damping_ratio, mode.modal_mass_kg, mode.participation, mode.walkers
    )

    def margin(n: float) -> float:  # left side minus right side of eq. (S2) [N s/m]
        w = 2.0 * math.pi * law.effective_frequency_hz(n)
        return float(law.damping_n_s_m(n) - synchrony_gain(s, w, mode.omega) * n)

    prev = 0.0
    for n in np.geomspace(1.0, law.max_pedestrians, 32):
        if margin(float(n)) < 0:
            return float(brentq(margin, prev, float(n), xtol=1e-9 * n))
        prev = float(n)
    return math.inf


#: Each model's reading of Hof's law, kappa (None: the file's ``walkers.absolute_share``).
_KAPPA = {"macdonald": None, "macdonald_relative": 0.0, "macdonald_absolute": 1.0}


def model_bridge(bridge: Bridge, model: str) -> Bridge:
    """``bridge`` with the walkers' damping law of ``model`` (one of :data:`MODELS`): Arup's
    constant k for ``arup``, ``combined`` and ``synchrony_damped`` under a constant-k file,
    Macdonald's walkers with the model's kappa for the three Macdonald models, no damping
    (k = 0, constant) for ``synchrony`` alone; the file's own law for the others."""
    if model not in MODELS:
        raise ParameterError(f"model = {model!r} is not allowed: must be one of {MODELS}")
    if model == "synchrony":
        return replace(bridge, walker_model="constant-k", pedestrian_k=0.0)
    if model in _KAPPA:
        kappa = _KAPPA[model]
        kappa = bridge.walkers.absolute_share if kappa is None else kappa
        return replace(
            bridge,
            walker_model="macdonald",
            walkers=replace(bridge.walkers, absolute_share=kappa),
        )
    if model == "arup":
        return replace(bridge, walker_model="constant-k")
    return bridge


def net_damping_rate(
    bridge: Bridge, model: str, synchrony: SynchronyLaw | None, pedestrians: float
) -> tuple[float, float]:
    """The mode's damping rate left with ``pedestrians`` walkers under ``model`` [1/s], and
    its circular frequency there [rad/s]: the walkers' damping of :func:`model_bridge`
    (eta_eff of eq. 1 or eq. W4), less the phase-locking gain of eq. (S1) for the two
    synchrony models,

        eta_net = eta_eff(N) - gain(omega_N) N / (M + p N m_p).

    Zero at the model's critical crowd for every model but ``combined``, whose parametric
    term of eq. (8) is not a damping (its rate is eta_eff's).  ``nan`` for a synchrony model
    without a ``[synchrony]`` table."""
    cm = model_bridge(bridge, model).crowd_mode()
    n = float(pedestrians)
    eta, w = cm.eta_eff(n), cm.omega_eff(n)
    if model in ("synchrony", "synchrony_damped"):
        if synchrony is None:
            return math.nan, w
        eta -= synchrony_gain(synchrony, w, cm.omega) * n / _moving_mass(cm, n)
    return eta, w


def moving_mass(bridge: Bridge, model: str, pedestrians: float) -> float:
    """The mass moving with the mode under ``model`` with ``pedestrians`` walkers [kg]."""
    return _moving_mass(model_bridge(bridge, model).crowd_mode(), float(pedestrians))


def _moving_mass(cm: CrowdMode, n: float) -> float:
    """M + p N m_p(f_N), the modal mass with Macdonald's walkers' added mass [kg] (M under a
    constant k, whose walkers add none)."""
    if cm.walkers is None:
        return cm.modal_mass_kg
    f = cm.omega_eff(n) / (2.0 * math.pi)
    return cm.modal_mass_kg + cm.participation * n * population_force(f, cm.walkers).added_mass_kg


def _macdonald(b: Bridge, kappa: float) -> float:
    f = b.model.omega / (2.0 * math.pi)
    pop = replace(b.walkers, absolute_share=kappa)
    return macdonald_critical_pedestrians(f, b.damping_ratio, b.modal_mass_kg, b.participation, pop)


def critical_pedestrians_by_model(
    bridge: Bridge,
    synchrony: SynchronyInputs | None,
    gamma: float | None = None,
    models: tuple[str, ...] = MODELS,
) -> dict[str, float]:
    """Each model's critical crowd on ``bridge``'s mode [walkers] (module docstring), for the
    ``models`` asked (a subset of :data:`MODELS`, in that order); ``combined`` at ``gamma``
    (default the mode's first)."""
    cm = bridge.crowd_mode()
    f = bridge.model.omega / (2.0 * math.pi)
    kappa = bridge.walkers.absolute_share
    out: dict[str, float] = {}
    for m in (m for m in MODELS if m in models):
        if m == "arup":
            out[m] = arup_critical_pedestrians(
                f, bridge.damping_ratio, bridge.modal_mass_kg, bridge.pedestrian_k, cm.participation
            )
        elif m == "combined":
            out[m] = combined_critical_pedestrians(cm, bridge.gammas[0] if gamma is None else gamma)
        elif m in ("synchrony", "synchrony_damped"):
            fn = (
                synchrony_critical_pedestrians
                if m == "synchrony"
                else (synchrony_damped_critical_pedestrians)
            )
            out[m] = math.nan if synchrony is None else fn(cm, synchrony)
        else:
            k = {"macdonald": kappa, "macdonald_relative": 0.0, "macdonald_absolute": 1.0}[m]
            same = m != "macdonald" and k == kappa and "macdonald" in out
            out[m] = out["macdonald"] if same else _macdonald(bridge, k)
    return out
