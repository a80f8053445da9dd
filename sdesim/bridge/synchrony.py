"""The crowd-synchrony model of Strogatz et al. (2005) beside the paper's (docs/bridge.md):
its parameters and its closed-form threshold.

One lateral mode driven by N walkers whose step phases lock to the deck's motion:

    M X'' + B X' + K X = G sum_i sin(Theta_i),
    dTheta_i = [Omega_i + C A sin(Psi - Theta_i + alpha)] dt + gamma dW_i,              (1)

with X = A sin(Psi), X' = A Omega_0 cos(Psi), Omega_0 = sqrt(K / M), the walkers' own
frequencies Omega_i drawn from a normal law (mean ``mean``, standard deviation ``sigma``,
rad/s), and, as an option, a Wiener phase noise per walker (the paper's gamma W(t), one per
walker).  The incoherent crowd loses stability at the closed-form crowd
(:func:`critical_pedestrians_theory`; derived in docs/bridge.md by linearising the walkers'
density about the incoherent state)

    N_c = 2 B Omega_0 / (pi G C P(Omega_0)),        P the density of the Omega_i [s],       (2)

for alpha = pi/2 and walkers' frequencies centred on Omega_0.  The simulation is
:mod:`sdesim.bridge.synchrony_paths`, the crowd sweep and its onset :mod:`sdesim.bridge.onset`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from analytic._validate import ParameterError, check_positive, check_real
from analytic.bridge import Bridge, SynchronyInputs

__all__ = [
    "SynchronyModel",
    "critical_pedestrians_theory",
]


@dataclass(frozen=True)
class SynchronyModel:
    """Eq. (1)'s parameters, SI units.

    Attributes
    ----------
    M, B, K : float
        Modal mass [kg], damping [kg/s], stiffness [kg/s^2] of the lateral mode.
    G : float
        Lateral force amplitude per walker [N].
    C : float
        Sensitivity of a walker's phase to the deck's amplitude [1/(m s)].
    alpha : float
        Phase lag [rad] (pi/2 in Strogatz et al. 2005).
    mean, sigma : float
        The walkers' own step frequencies: normal, mean and standard deviation [rad/s].
    gamma : float
        Phase noise per walker [1/sqrt(s)] (0: the published model).
    """

    M: float
    B: float
    K: float
    G: float
    C: float
    alpha: float = math.pi / 2
    mean: float | None = None
    sigma: float = 0.63
    gamma: float = 0.0

    def __post_init__(self) -> None:
        for name in ("M", "B", "K", "G", "C"):
            check_positive(f"synchrony.{name}", getattr(self, name))
        check_real("synchrony.alpha", self.alpha, lo=-math.pi, hi=math.pi)
        check_positive("synchrony.sigma", self.sigma)
        check_positive("synchrony.gamma", self.gamma, allow_zero=True)
        if self.mean is not None:
            check_positive("synchrony.mean", self.mean)

    @classmethod
    def for_mode(cls, inputs: SynchronyInputs, bridge: Bridge) -> SynchronyModel:
        """The model of a bridge file's ``[synchrony]`` table on its mode: M the modal mass,
        K = M omega^2 and B = 2 zeta omega M from the mode, the walkers from the table."""
        w, M = bridge.model.omega, bridge.modal_mass_kg
        return cls(
            M=M,
            B=2 * bridge.damping_ratio * w * M,
            K=M * w * w,
            G=inputs.G_n,
            C=inputs.C_per_m_s,
            alpha=inputs.alpha_rad,
            mean=inputs.mean_rad_s,
            sigma=inputs.sigma_rad_s,
            gamma=inputs.gamma,
        )

    @property
    def Omega0(self) -> float:
        """The mode's circular frequency sqrt(K / M) [rad/s]."""
        return math.sqrt(self.K / self.M)

    @property
    def mean_frequency(self) -> float:
        """The walkers' mean frequency [rad/s] (default: the mode's, the case of eq. 2)."""
        return self.Omega0 if self.mean is None else float(self.mean)

    def density_at_Omega0(self) -> float:
        """P(Omega_0) of the walkers' normal law [s]."""
        z = (self.Omega0 - self.mean_frequency) / self.sigma
        return math.exp(-0.5 * z * z) / (self.sigma * math.sqrt(2 * math.pi))


def critical_pedestrians_theory(m: SynchronyModel) -> float:
    """Eq. (2): N_c = 2 B Omega_0 / (pi G C P(Omega_0)) [walkers].

    The incoherent crowd's linear stability (docs/bridge.md); for alpha = pi/2 it is the
    threshold of Strogatz et al. (2005).  Valid when the walkers' law is symmetric about
    Omega_0 (``mean`` None or Omega_0).

    Examples
    --------
    >>> m = SynchronyModel(M=1.0, B=1.0, K=1.0, G=1.0, C=1.0, sigma=1 / math.sqrt(2 * math.pi))
    >>> round(critical_pedestrians_theory(m), 12) == round(2 / math.pi, 12)
    True
    """
    if abs(m.mean_frequency - m.Omega0) > 1e-9 * m.Omega0:
        raise ParameterError(
            "synchrony.mean must equal the mode's sqrt(K/M) for the closed form (eq. 2)"
        )
    if abs(m.alpha - math.pi / 2) > 1e-9:
        raise ParameterError("synchrony.alpha must be pi/2 for the closed form (eq. 2)")
    return 2.0 * m.B * m.Omega0 / (math.pi * m.G * m.C * m.density_at_Omega0())
