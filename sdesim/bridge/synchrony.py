"""The crowd-synchrony model of Strogatz et al. (2005) beside the paper's (docs/bridge.md):
its parameters and its closed-form threshold.

One lateral mode driven by N walkers whose step phases lock to the deck's motion:

    M X'' + B X' + K X = G sum_i sin(Theta_i),
    dTheta_i = [Omega_i + C A sin(Psi - Theta_i + alpha)] dt + gamma dW_i,              (1)

with X = A sin(Psi), X' = A Omega_0 cos(Psi), Omega_0 = sqrt(K / M), the walkers' own
frequencies Omega_i drawn from a normal law (mean ``mean_rad_s``, standard deviation
``sigma_rad_s``), and, as an option, a Wiener phase noise per walker (the paper's gamma W(t), one
per walker).  G, C, alpha, the walkers' law and gamma are the synchrony law
(:class:`analytic.bridge.run_inputs.SynchronyLaw`, a bridge file's ``[synchrony]`` table); M, B and K
the mode.  The incoherent crowd loses stability at the closed-form crowd
(:func:`critical_pedestrians_theory`; derived in docs/bridge.md by linearising the walkers'
density about the incoherent state)

    N_c = 2 B Omega_0 / (pi G C P(Omega_0)),        P the density of the Omega_i [s],       (2)

for alpha = pi/2 and walkers' frequencies centred on Omega_0.  The simulation is
:mod:`sdesim.bridge.synchrony_paths`, the crowd sweep and its onset :mod:`sdesim.bridge.onset`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from analytic._validate import ParameterError, check_positive, check_real
from analytic.bridge import Bridge, SynchronyInputs
from analytic.bridge.run_inputs import SynchronyLaw

__all__ = [
    "SynchronyModel",
    "critical_pedestrians_theory",
]


@dataclass(frozen=True)
class SynchronyModel(SynchronyLaw):
    """Eq. (1)'s parameters, SI units: the synchrony law on one lateral mode.

    The law's fields are :class:`~analytic.bridge.run_inputs.SynchronyLaw`'s (``G_n``, ``C_per_m_s``,
    ``alpha_rad``, ``sigma_rad_s``, ``mean_rad_s``, ``gamma``; ``mean_rad_s`` None: the walkers
    centred on the mode's Omega_0, the case of eq. 2); the mode's are added after them.

    Attributes
    ----------
    modal_mass_kg, damping_n_s_m, stiffness_n_m : float
        M [kg], B [N s/m] and K [N/m] of the lateral mode.
    """

    modal_mass_kg: float
    damping_n_s_m: float
    stiffness_n_m: float

    def __post_init__(self) -> None:
        for name in ("modal_mass_kg", "damping_n_s_m", "stiffness_n_m", "G_n", "C_per_m_s"):
            check_positive(f"synchrony.{name}", getattr(self, name))
        check_real("synchrony.alpha_rad", self.alpha_rad, lo=-math.pi, hi=math.pi)
        check_positive("synchrony.sigma_rad_s", self.sigma_rad_s)
        check_positive("synchrony.gamma", self.gamma, allow_zero=True)
        if self.mean_rad_s is not None:
            check_positive("synchrony.mean_rad_s", self.mean_rad_s)

    @classmethod
    def for_mode(cls, inputs: SynchronyInputs, bridge: Bridge) -> SynchronyModel:
        """The model of a bridge file's ``[synchrony]`` table on its mode: M the modal mass,
        K = M omega^2 and B = 2 zeta omega M from the mode, the law from the table."""
        w, M = bridge.model.omega, bridge.modal_mass_kg
        law: dict[str, Any] = inputs.law_as_dict()  # the table's SynchronyLaw, field by field
        return cls(
            **law,
            modal_mass_kg=M,
            damping_n_s_m=2 * bridge.damping_ratio * w * M,
            stiffness_n_m=M * w * w,
        )

    @property
    def omega_rad_s(self) -> float:
        """The mode's circular frequency Omega_0 = sqrt(K / M) [rad/s]."""
        return math.sqrt(self.stiffness_n_m / self.modal_mass_kg)

    @property
    def centre_rad_s(self) -> float:
        """The walkers' mean frequency [rad/s]: ``mean_rad_s``, or the mode's Omega_0 where
        that is None (the case of eq. 2)."""
        return self.omega_rad_s if self.mean_rad_s is None else float(self.mean_rad_s)

    def density_at_omega_s(self) -> float:
        """P(Omega_0), the walkers' normal law's density at the mode's frequency [s]."""
        z = (self.omega_rad_s - self.centre_rad_s) / self.sigma_rad_s
        return math.exp(-0.5 * z * z) / (self.sigma_rad_s * math.sqrt(2 * math.pi))


def critical_pedestrians_theory(m: SynchronyModel) -> float:
    """Eq. (2): N_c = 2 B Omega_0 / (pi G C P(Omega_0)) [walkers].

    The incoherent crowd's linear stability (docs/bridge.md); for alpha = pi/2 it is the
    threshold of Strogatz et al. (2005).  Valid when the walkers' law is symmetric about
    Omega_0 (``mean_rad_s`` None or Omega_0).

    Examples
    --------
    >>> m = SynchronyModel(
    ...     G_n=1.0, C_per_m_s=1.0, alpha_rad=math.pi / 2, sigma_rad_s=1 / math.sqrt(2 * math.pi),
    ...     mean_rad_s=None, gamma=0.0, modal_mass_kg=1.0, damping_n_s_m=1.0, stiffness_n_m=1.0,
    ... )
    >>> round(critical_pedestrians_theory(m), 12) == round(2 / math.pi, 12)
    True
    """
    if abs(m.centre_rad_s - m.omega_rad_s) > 1e-9 * m.omega_rad_s:
        raise ParameterError(
            "synchrony.mean_rad_s must equal the mode's sqrt(K/M) for the closed form (eq. 2)"
        )
    if abs(m.alpha_rad - math.pi / 2) > 1e-9:
        raise ParameterError("synchrony.alpha_rad must be pi/2 for the closed form (eq. 2)")
    return (
        2.0
        * m.damping_n_s_m
        * m.omega_rad_s
        / (math.pi * m.G_n * m.C_per_m_s * m.density_at_omega_s())
    )
