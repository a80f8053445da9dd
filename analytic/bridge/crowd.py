"""The walkers' own damping, and the crowd a lateral mode can carry (docs/bridge.md).

Arup's measurements on the Millennium Bridge (Dallard et al. 2001) give a walker's lateral
force in phase with the deck's lateral velocity, ``F = k v`` with ``k ~ 300 N s/m``: negative
damping.  A walker at ``x`` on a mode ``phi(x)`` (``phi`` = 1 at its peak) feeds the modal
equation ``M q'' + c q' + K q = 0`` with ``-k phi(x)^2 q'``, so ``N`` walkers spread over the
span lower the mode's damping rate by ``k N p / M`` with ``p = <phi^2>`` (1/2 for a sine mode
and a uniform crowd):

    eta_eff(N) = eta - k p N / M,        eta = 2 zeta omega.                          (1)

With the parametric term of eq. (8) switched off the mode loses stability at eta_eff = 0, i.e.
at Arup's critical crowd ``N = 2 zeta omega M / (k p)`` = ``8 pi f zeta M / k`` for p = 1/2.
With it, the critical crowd is the least ``N`` at which eq. (8) with ``eta_eff(N)`` and the
crowd's depth ``b(N)`` (eq. 9, proportional to N) loses mean-square stability: the combined
model of :func:`combined_critical_pedestrians`.

Under Macdonald's balancing walkers (``CrowdMode.walkers``, docs/walkers.md) the walker's
damping c_p(f) and added mass m_p(f) depend on the mode's frequency, and eq. (1) becomes
eq. (W4) of :mod:`analytic.bridge.macdonald`:

    eta_eff(N) = (eta M + p N c_p(f_N)) / (M + p N m_p(f_N)),
    omega_eff(N) = omega sqrt(M / (M + p N m_p(f_N))),                                (2)

f_N = omega_eff(N) / (2 pi) the mode's frequency under the crowd; eq. (8) then runs with
eta_eff(N) and omega_eff(N).  With m_p = 0 and c_p = -k it is eq. (1).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import numpy as np
from scipy.optimize import brentq

from analytic._validate import ParameterError, check_positive, check_real
from analytic.bridge.macdonald_crowd import MacdonaldMode
from analytic.bridge.shape import SINE_PARTICIPATION
from analytic.rate import growth_rate

__all__ = [
    "ARUP_K",
    "CrowdMode",
    "arup_critical_pedestrians",
    "combined_critical_pedestrians",
    "effective_eta",
    "required_damping_ratio",
]

#: Arup's pedestrian damping coefficient, Dallard et al. (2001): k = 300 N s/m per walker.
ARUP_K = 300.0


@dataclass(frozen=True)
class CrowdMode:
    """One lateral mode as the crowd sees it, with the parametric depth per walker.

    Attributes
    ----------
    omega : float
        Natural circular frequency [rad/s].
    eta : float
        Structural damping rate 2 zeta omega [1/s].
    modal_mass_kg : float
        Modal mass M [kg] (mode shape 1 at its peak).
    participation : float
        p = <phi^2> over the walkers' positions (1/2 for a sine mode and a uniform crowd).
    b_per_walker : float
        The depth b of eq. (9) per walker on the span (b = b_per_walker N).
    Omega : float
        The crowd's step circular frequency [rad/s].
    k : float
        Pedestrian damping coefficient [N s/m] per walker (Arup: 300).
    walkers : WalkerPopulation or None
        Macdonald's walkers (:class:`analytic.bridge.macdonald.WalkerPopulation`): the
        damping and frequency under a crowd follow eq. (2); None: Arup's constant ``k``.
    """

    omega: float
    eta: float
    modal_mass_kg: float
    participation: float
    b_per_walker: float
    Omega: float
    k: float = ARUP_K
    walkers: Any = None

    def __post_init__(self) -> None:
        check_positive("omega", self.omega)
        check_positive("eta", self.eta, allow_zero=True)
        check_positive("modal_mass_kg", self.modal_mass_kg)
        check_real("participation", self.participation, lo=0.0, hi=1.0, lo_open=True)
        check_positive("b_per_walker", self.b_per_walker, allow_zero=True)
        check_positive("Omega", self.Omega)
        check_positive("pedestrian_k_n_s_m", self.k, allow_zero=True)

    @property
    def damping_ratio(self) -> float:
        return self.eta / (2.0 * self.omega)

    @property
    def frequency_hz(self) -> float:
        return self.omega / (2.0 * math.pi)

    @property
    def arup_critical_pedestrians(self) -> float:
        """Arup's critical crowd for this mode [walkers] (:func:`arup_critical_pedestrians`)."""
        return arup_critical_pedestrians(
            self.frequency_hz, self.damping_ratio, self.modal_mass_kg, self.k, self.participation
        )

    @cached_property
    def _macdonald(self) -> Any:
        """The mode under Macdonald's walkers (eq. W4), None under a constant k."""
        if self.walkers is None:
            return None
        return MacdonaldMode(
            self.frequency_hz,
            self.damping_ratio,
            self.modal_mass_kg,
            self.participation,
            self.walkers,
        )

    @property
    def walker_model(self) -> str:
        """``"macdonald"`` under Macdonald's walkers, else ``"constant-k"``."""
        return "constant-k" if self.walkers is None else "macdonald"

    def eta_eff(self, pedestrians: float) -> float:
        """Eq. (1) (or eq. 2 under Macdonald's walkers): the damping rate left with
        ``pedestrians`` walkers [1/s] (negative past the walkers' critical crowd)."""
        if self._macdonald is not None:
            return float(self._macdonald.effective_eta(pedestrians))
        return effective_eta(self.eta, pedestrians, self.k, self.participation, self.modal_mass_kg)

    def omega_eff(self, pedestrians: float) -> float:
        """The mode's circular frequency under ``pedestrians`` walkers [rad/s]: omega under a
        constant k (no added mass), eq. (2) under Macdonald's walkers."""
        if self._macdonald is None:
            check_positive("pedestrians", pedestrians, allow_zero=True)
            return self.omega
        return 2.0 * math.pi * float(self._macdonald.effective_frequency_hz(pedestrians))

    def damping_taken(self, pedestrians: float) -> float:
        """The damping rate the walkers take from the structure [1/s]: k p N / M, or
        -p N c_p(f_N) / M under Macdonald's walkers, so that eta_eff = 0 where the
        structure's eta equals it (the retrofit's lower bracket)."""
        n = float(check_positive("pedestrians", pedestrians, allow_zero=True))
        if self._macdonald is None:
            return self.k * self.participation * n / self.modal_mass_kg
        m = self._macdonald
        own = m.damping_n_s_m(n) - 2.0 * self.damping_ratio * self.omega * self.modal_mass_kg
        return -own / self.modal_mass_kg

    @property
    def walker_critical_pedestrians(self) -> float:
        """The crowd at which the walkers' damping alone cancels the structure's [walkers]:
        Arup's formula under a constant k, eq. (W4)'s root under Macdonald's walkers
        (``inf``: none)."""
        if self._macdonald is None:
            return self.arup_critical_pedestrians
        return float(self._macdonald.critical_crowd().critical_pedestrians)

    def growth_rate(self, pedestrians: float, gamma: float) -> float:
        """Mean-square growth rate of eq. (8) with eta_eff(N), omega_eff(N) and b(N) [1/s],
        N the crowd.

        Past the walkers' crowd (eta_eff < 0) the mode is unstable whatever the parametric
        term does; the rate returned there is -eta_eff, a lower bound."""
        e = self.eta_eff(pedestrians)
        if e < 0:
            return -e
        b = self.b_per_walker * pedestrians
        w = self.omega_eff(pedestrians)
        return float(growth_rate(e, w, b, self.Omega, gamma).growth_rate)


def effective_eta(
    eta: float, pedestrians: float, k: float, participation: float, modal_mass_kg: float
) -> float:
    """Eq. (1): eta - k p N / M [1/s], the mode's damping rate with N = ``pedestrians`` walkers.

    Examples
    --------
    >>> effective_eta(0.1, 0.0, 300.0, 0.5, 1e5)
    0.1
    >>> round(effective_eta(0.1, 100.0, 300.0, 0.5, 1e5), 12)
    -0.05
    """
    check_positive("pedestrians", pedestrians, allow_zero=True)
    return float(eta - k * participation * pedestrians / modal_mass_kg)


def arup_critical_pedestrians(
    frequency_hz: float,
    damping_ratio: float,
    modal_mass_kg: float,
    k: float = ARUP_K,
    participation: float = SINE_PARTICIPATION,
) -> float:
    """Arup's critical crowd 2 zeta omega M / (k p) = 8 pi f zeta M / k for p = 1/2
    (Dallard et al. 2001): where eq. (1) reaches eta_eff = 0.

    Examples
    --------
    >>> round(arup_critical_pedestrians(1.0, 0.01, 300.0 / (8 * math.pi) * 100), 6)
    1.0
    """
    if k <= 0:
        return math.inf
    return 4.0 * math.pi * frequency_hz * damping_ratio * modal_mass_kg / (k * participation)


def _first_crossing(f: Callable[[float], float], lo: float, hi: float, n: int = 9) -> float:
    """The least x in [lo, hi] with f(x) > 0 (f(lo) < 0 <= f(hi)), by a scan and Brent."""
    xs = np.linspace(lo, hi, n)
    prev = lo
    for x in xs[1:]:
        if f(float(x)) > 0:
            return float(brentq(f, prev, float(x), xtol=1e-9 * max(1.0, hi), rtol=1e-10))
        prev = float(x)
    return float(hi)


def combined_critical_pedestrians(mode: CrowdMode, gamma: float) -> float:
    """The least crowd N at which eq. (8) with eta_eff(N) (eq. 1) and b(N) = b_per_walker N
    loses mean-square stability [walkers].

    Never above the walkers' own critical crowd (at eta_eff = 0 the rate is >= 0): Arup's
    under a constant k, eq. (W4)'s under Macdonald's walkers
    (:attr:`CrowdMode.walker_critical_pedestrians`); equal to it when the parametric term is
    off (``b_per_walker = 0``).
    """
    check_positive("gamma", gamma, allow_zero=True)
    n_walk = mode.walker_critical_pedestrians
    if mode.b_per_walker == 0.0:
        return n_walk
    # without the walkers' damping, search up to the crowd of depth b = 1 (the charts' window)
    hi = n_walk if math.isfinite(n_walk) else 1.0 / mode.b_per_walker
    if mode.growth_rate(hi, gamma) <= 0:
        return math.inf if not math.isfinite(n_walk) else hi
    return _first_crossing(lambda N: mode.growth_rate(N, gamma), 0.0, hi)


def required_damping_ratio(mode: CrowdMode, pedestrians: float, gamma: float) -> float:
    """The least structural damping ratio zeta at which ``pedestrians`` walkers leave the mode
    stable (the retrofit question): the root of the rate of eq. (8) with
    eta = 2 zeta omega - k p N / M (eq. 2 under Macdonald's walkers).
    """
    n = float(check_positive("pedestrians", pedestrians, allow_zero=True))
    # the damping ratio the walkers take away: below it eta_eff < 0 and the mode is unstable
    base = max(mode.damping_taken(n), 0.0) / (2.0 * mode.omega)

    def rate(zeta: float) -> float:
        return replace(mode, eta=2.0 * zeta * mode.omega).growth_rate(n, gamma)

    hi = base + 0.5
    if rate(hi) > 0:
        raise ParameterError(
            f"pedestrians = {n:g}: no damping ratio below {hi:.3g} stabilises the mode"
        )
    # rate falls with zeta: the least zeta with rate < 0 is the root of -rate
    return _first_crossing(lambda z: -rate(z), base, hi, n=9)
