"""Macdonald's balancing walker: a lateral damping and an added mass that depend on the bridge's
frequency and on the walker's gait (Macdonald 2009, Proc. R. Soc. A 465, 1055-1073;
docs/walkers.md has the derivation).

The walker is an inverted pendulum of length ``L`` whose centre of mass ``y`` (relative to the
deck) obeys, while one foot stands at ``u`` on the deck,

    y'' = w^2 (y - u) - x''(t),      w = sqrt(g / L),                                   (W1)

with the deck moving as ``x(t)``.  Every step, at fixed times ``t_j = j T`` (``T = 1 / (2 f_w)``,
``f_w`` the lateral gait frequency: one left-right cycle is two steps), the next foot is put a
margin ``b_min`` outside the extrapolated centre of mass (Hof et al. 2005):

    u_{j+1} = y + (y' + kappa x') / w  +- b_min,                                         (W2)

``kappa = 0`` taking the centre of mass's velocity relative to the deck (the code supplement of
Belykh et al. 2021, which carries this model), ``kappa = 1`` its absolute velocity.  The walker
pushes the deck with ``F = -m w^2 (y - u)``.  Averaged over many cycles (or over the phase
between gait and deck), the part of ``F`` at the deck's own frequency is

    F = -c_p x' - m_p x''                                                                (W3)

per walker: ``c_p`` [N s/m] is the walker's damping (negative: it feeds the mode, Arup's
``k = -c_p``) and ``m_p`` [kg] its added mass.  The model is linear with fixed step times, so
``c_p`` and ``m_p`` are exact closed forms in ``f``, ``w`` and ``T`` (:func:`walker_force`),
proportional to ``m`` and independent of ``b_min``, which shapes only the gait's own force.

A mode of frequency ``f0``, damping ratio ``zeta`` and modal mass ``M`` carrying ``N`` such
walkers spread over the span (``p = <phi^2>``, 1/2 for a sine mode) obeys

    (M + p N m_p) q'' + (2 zeta w0 M + p N c_p) q' + M w0^2 q = 0,                       (W4)

with ``c_p``, ``m_p`` the population's means at the mode's own frequency under the crowd.  Its
critical crowd is where the damping in (W4) vanishes
(:func:`analytic.bridge.macdonald_crowd.macdonald_critical_pedestrians`);
where the walkers damp the mode (``c_p > 0``) there is none.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from scipy.optimize import brentq

from analytic._validate import ParameterError, check_positive, check_real
from analytic.model import G_STANDARD

__all__ = [
    "DEFAULT_POPULATION",
    "Normal",
    "PopulationForce",
    "Walker",
    "WalkerForce",
    "WalkerPopulation",
    "damping_sign_changes_hz",
    "population_force",
    "walker_force",
]

#: Quadrature nodes per random gait parameter (Gauss-Hermite): 16 nodes integrate the
#: population's mean exactly for polynomials of degree 31, far beyond the smoothness scale of
#: c_p in f_w and L (checked against sampling in tests/analytic/bridge/test_macdonald.py).
QUADRATURE_NODES = 16
#: A normal law stands for a positive quantity only while its mean is this many standard
#: deviations above zero (the quadrature's outer node sits at 4.7 sd for 16 nodes).
MIN_MEAN_IN_SD = 5.0


@dataclass(frozen=True)
class Walker:
    """One balancing walker (eqs. W1-W2).

    Attributes
    ----------
    mass_kg : float
        Body mass m [kg].
    pendulum_length_m : float
        Effective pendulum length L [m] (Hof et al.: 1.34 times the leg length).
    gait_frequency_hz : float
        Lateral gait frequency f_w [Hz]: one full left-right cycle, half the step frequency.
    margin_m : float
        Hof's margin b_min [m] between the foot and the extrapolated centre of mass.
    absolute_share : float
        kappa in eq. (W2): 0 uses the velocity relative to the deck, 1 the absolute one.
    g_m_s2 : float
        Gravity [m/s^2].
    """

    mass_kg: float = 76.9
    pendulum_length_m: float = 1.17
    gait_frequency_hz: float = 0.9
    margin_m: float = 0.0157
    absolute_share: float = 0.0
    g_m_s2: float = G_STANDARD

    def __post_init__(self) -> None:
        check_positive("mass_kg", self.mass_kg)
        check_real("pendulum_length_m", self.pendulum_length_m, lo=0.1, hi=10.0)
        check_real("gait_frequency_hz", self.gait_frequency_hz, lo=0.1, hi=10.0)
        check_positive("margin_m", self.margin_m, allow_zero=True)
        check_real("absolute_share", self.absolute_share, lo=0.0, hi=1.0)
        check_positive("g_m_s2", self.g_m_s2)

    @property
    def pendulum_rad_s(self) -> float:
        """w = sqrt(g / L) [rad/s]."""
        return math.sqrt(self.g_m_s2 / self.pendulum_length_m)

    @property
    def step_time_s(self) -> float:
        """T = 1 / (2 f_w) [s], one step."""
        return 0.5 / self.gait_frequency_hz

    @property
    def half_step_width_m(self) -> float:
        """The foot's distance from the gait's centre line on a still deck [m]:
        b_min / (1 - tanh(w T / 2)), the periodic orbit of eqs. (W1-W2) with x = 0."""
        return self.margin_m / (1.0 - math.tanh(self.pendulum_rad_s * self.step_time_s / 2))


def _mean_force(frequency_hz: Any, w: Any, T: Any, kappa: float) -> np.ndarray:
    """H / (m X): the complex amplitude of the walker's force at the deck's frequency, per unit
    body mass and deck amplitude, for x = X exp(i Omega t) (docs/walkers.md, eqs. D1-D6).

    Broadcasts ``frequency_hz`` [Hz], ``w`` [rad/s] and ``T`` [s] against each other.
    """
    s = 2j * np.pi * np.asarray(frequency_hz, dtype=float)
    w = np.asarray(w, dtype=float)
    T = np.asarray(T, dtype=float)
    a0 = s**2 / w  # x''/w per unit X
    z = w - s

    def phi(q: Any) -> Any:  # (e^{qT} - 1) / (qT)
        return np.expm1(q * T) / (q * T)

    # e = xi - u over a step (xi = y + y'/w): grows as e^{w tau}, starts at -kappa x'/w
    e_mean = -kappa * (s / w) * phi(z) + (a0 / z) * (1.0 - phi(z))
    e_end = -kappa * (s / w) * np.exp(w * T) - a0 * (np.exp(w * T) - np.exp(s * T)) / z
    # g = (y - y'/w) - u decays as e^{-w tau} and jumps by the foot's move at each step
    h0 = -(e_end + kappa * (s / w) * np.exp(s * T)) / (np.exp(s * T) - np.exp(-w * T))
    g_mean = a0 / (s + w) + h0 * phi(-(s + w))
    return -(w**2) / 2.0 * (e_mean + g_mean)


@dataclass(frozen=True)
class WalkerForce:
    """The averaged force of one walker at a deck frequency (eq. W3).

    Attributes
    ----------
    frequency_hz : float
    damping_n_s_m : float
        c_p [N s/m]; negative feeds the mode (Arup's k = -c_p).
    added_mass_kg : float
        m_p [kg].
    """

    frequency_hz: float
    damping_n_s_m: float
    added_mass_kg: float

    def as_dict(self) -> dict[str, float]:
        return {
            "frequency_hz": self.frequency_hz,
            "damping_n_s_m": self.damping_n_s_m,
            "added_mass_kg": self.added_mass_kg,
        }

    def format(self) -> str:
        return (
            f"at {self.frequency_hz:.3g} Hz: c_p = {self.damping_n_s_m:+.1f} N s/m, "
            f"m_p = {self.added_mass_kg:+.1f} kg"
        )


def _check_frequency(frequency_hz: Any) -> np.ndarray:
    return check_real("frequency_hz", frequency_hz, lo=0.0, hi=20.0, lo_open=True)


def walker_force(frequency_hz: float, walker: Walker = Walker()) -> WalkerForce:
    """One walker's damping c_p [N s/m] and added mass m_p [kg] at the deck frequency
    ``frequency_hz`` [Hz] (eq. W3), in closed form.

    ``c_p = -Im(H) / Omega`` and ``m_p = Re(H) / Omega^2`` with ``H = m X`` times
    :func:`_mean_force`.  At a deck frequency that is a multiple of f_w the force also holds a
    part that depends on the phase between gait and deck; this is its average over that phase.

    Examples
    --------
    >>> f = walker_force(1e-3)  # a slow deck carries the walker along: m_p -> m, c_p -> 0
    >>> round(f.added_mass_kg, 1), abs(f.damping_n_s_m) < 0.1
    (76.9, True)
    """
    f = float(_check_frequency(frequency_hz))
    h = walker.mass_kg * complex(
        _mean_force(f, walker.pendulum_rad_s, walker.step_time_s, walker.absolute_share)
    )
    omega = 2.0 * math.pi * f
    return WalkerForce(f, -h.imag / omega, h.real / omega**2)


@functools.lru_cache(maxsize=8)
def _hermite(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Hermite nodes and weights for the standard normal law (weights sum to 1)."""
    x, wt = np.polynomial.hermite_e.hermegauss(n)
    return x, wt / wt.sum()


@dataclass(frozen=True)
class Normal:
    """A normal law with its source: ``mean``, ``sd`` (0: every walker alike), ``source``."""

    mean: float
    sd: float = 0.0
    source: str = ""

    def check(self, name: str) -> None:
        check_positive(f"{name}.mean", self.mean)
        check_positive(f"{name}.sd", self.sd, allow_zero=True)
        if self.sd * MIN_MEAN_IN_SD > self.mean:
            raise ParameterError(
                f"{name}.sd = {self.sd:g} is outside the allowed range: must be at most "
                f"mean / {MIN_MEAN_IN_SD:g} = {self.mean / MIN_MEAN_IN_SD:g} for a normal law "
                "of a positive quantity"
            )

    def nodes(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Gauss-Hermite nodes and weights of the law (one node when sd = 0)."""
        if self.sd == 0.0:
            return np.array([self.mean]), np.array([1.0])
        x, wt = _hermite(n)
        return self.mean + self.sd * x, wt


_SUPPLEMENT = "Belykh et al. 2021 code supplement (KevinMichaelDaley/MillenniumBridge)"


@dataclass(frozen=True)
class WalkerPopulation:
    """The walkers on a bridge: each gait parameter a normal law with its source.

    The defaults are those of the code supplement of Belykh et al. (2021), which carries
    Macdonald's model (``negative_damping.py``: masses N(76.9, 10) kg, pendulum lengths
    N(1.17, 0.092) m, margins N(0.0157, 0.002) m, lateral gait 0.9 Hz), with the spread of the
    gait frequency from MacDougall & Moore (2005): step frequency 2 +- 0.13 Hz over a day of
    free walking, so f_w has sd 0.065 Hz.  ``b_min`` does not enter c_p or m_p (module doc).
    """

    mass_kg: Normal = Normal(76.9, 10.0, f"{_SUPPLEMENT}, negative_damping.py")
    pendulum_length_m: Normal = Normal(1.17, 0.092, f"{_SUPPLEMENT}, negative_damping.py")
    gait_frequency_hz: Normal = Normal(
        0.9,
        0.065,
        f"mean: {_SUPPLEMENT}, negative_damping.py; sd: half the 0.13 Hz spread of step "
        "frequency in MacDougall & Moore 2005, J. Appl. Physiol. 99, abstract",
    )
    margin_m: Normal = Normal(0.0157, 0.002, f"{_SUPPLEMENT}, negative_damping.py")
    absolute_share: float = 0.0
    g_m_s2: float = G_STANDARD

    def __post_init__(self) -> None:
        for name in ("mass_kg", "pendulum_length_m", "gait_frequency_hz", "margin_m"):
            getattr(self, name).check(name)
        check_real("absolute_share", self.absolute_share, lo=0.0, hi=1.0)
        check_positive("g_m_s2", self.g_m_s2)

    def as_dict(self) -> dict[str, Any]:
        laws = ("mass_kg", "pendulum_length_m", "gait_frequency_hz", "margin_m")
        out: dict[str, Any] = {
            k: {"mean": getattr(self, k).mean, "sd": getattr(self, k).sd} for k in laws
        }
        for k in laws:
            out[k]["source"] = getattr(self, k).source
        out["absolute_share"] = self.absolute_share
        return out


DEFAULT_POPULATION = WalkerPopulation()


@dataclass(frozen=True)
class PopulationForce:
    """The population's c_p and m_p at a deck frequency: mean over walkers and their spread.

    Attributes
    ----------
    frequency_hz : float
    damping_n_s_m, damping_sd_n_s_m : float
        Mean and standard deviation of c_p over walkers [N s/m].
    added_mass_kg, added_mass_sd_kg : float
        Mean and standard deviation of m_p over walkers [kg].
    """

    frequency_hz: float
    damping_n_s_m: float
    damping_sd_n_s_m: float
    added_mass_kg: float
    added_mass_sd_kg: float

    def as_dict(self) -> dict[str, float]:
        return dict(self.__dict__)

    def format(self) -> str:
        return (
            f"at {self.frequency_hz:.3g} Hz per walker: c_p = {self.damping_n_s_m:+.1f} "
            f"(sd {self.damping_sd_n_s_m:.1f}) N s/m, m_p = {self.added_mass_kg:+.1f} "
            f"(sd {self.added_mass_sd_kg:.1f}) kg"
        )


def _per_mass(frequency_hz: Any, population: WalkerPopulation) -> tuple[np.ndarray, ...]:
    """c_p / m and m_p / m on the (f_w, L) quadrature grid, with the grid's weights."""
    n = QUADRATURE_NODES
    fw, wf = population.gait_frequency_hz.nodes(n)
    L, wl = population.pendulum_length_m.nodes(n)
    f = np.asarray(frequency_hz, dtype=float)[..., None, None]
    w, T = np.sqrt(population.g_m_s2 / L)[None, :], 0.5 / fw[:, None]
    h = _mean_force(f, w, T, population.absolute_share)
    omega = 2.0 * np.pi * f
    return -h.imag / omega, h.real / omega**2, wf[:, None] * wl[None, :]


# a pure function of (f, population), evaluated again and again at the same frequency by a
# critical crowd's root (the crowd's frequency, then its damping there) and by the studies
@functools.lru_cache(maxsize=4096)
def population_force(
    frequency_hz: float, population: WalkerPopulation = DEFAULT_POPULATION
) -> PopulationForce:
    """The mean and spread over walkers of c_p [N s/m] and m_p [kg] at ``frequency_hz`` [Hz].

    c_p and m_p are proportional to the body mass, so with independent laws
    E[c_p] = E[m] E[c_p / m] and E[c_p^2] = E[m^2] E[(c_p / m)^2]; the expectations over the
    gait frequency and the pendulum length are Gauss-Hermite sums (:data:`QUADRATURE_NODES`).
    """
    f = float(_check_frequency(frequency_hz))
    c, mp, wt = _per_mass(f, population)
    m = population.mass_kg
    m2 = m.mean**2 + m.sd**2

    def moments(v: np.ndarray) -> tuple[float, float]:
        mean = float(np.sum(wt * v)) * m.mean
        second = float(np.sum(wt * v**2)) * m2
        return mean, math.sqrt(max(second - mean**2, 0.0))

    (c_mean, c_sd), (m_mean, m_sd) = moments(c), moments(mp)
    return PopulationForce(f, c_mean, c_sd, m_mean, m_sd)


def damping_sign_changes_hz(
    population: WalkerPopulation = DEFAULT_POPULATION, lo_hz: float = 0.1, hi_hz: float = 3.0
) -> tuple[float, ...]:
    """The deck frequencies [Hz] in [lo_hz, hi_hz] where the population's mean c_p changes
    sign, ascending: a scan every 5 mHz (finer than any zero spacing of c_p, whose scale is
    f_w), each crossing refined by Brent's method."""
    lo = float(_check_frequency(lo_hz))
    hi = float(check_real("hi_hz", hi_hz, lo=lo, hi=20.0, lo_open=True))
    grid = np.linspace(lo, hi, max(int((hi - lo) / 0.005), 2) + 1)
    m = population.mass_kg.mean
    c, _, wt = _per_mass(grid, population)
    mean = np.sum(wt * c, axis=(-2, -1)) * m

    def cp(f: float) -> float:
        c1, _, w1 = _per_mass(f, population)
        return float(np.sum(w1 * c1)) * m

    flips = np.nonzero(np.sign(mean[:-1]) * np.sign(mean[1:]) < 0)[0]
    return tuple(float(brentq(cp, grid[i], grid[i + 1], xtol=1e-10)) for i in flips)


#: The deck frequencies of :func:`law_table` [Hz]: the band where bridges have misbehaved and
#: either side of it.
LAW_TABLE_HZ = (0.3, 0.5, 0.53, 0.7, 0.74, 0.89, 1.0, 1.03, 1.2, 1.5, 2.0)


def law_table(
    population: WalkerPopulation = DEFAULT_POPULATION,
    frequencies_hz: tuple[float, ...] = LAW_TABLE_HZ,
) -> str:
    """The population's c_p and m_p (mean and sd over walkers) at each deck frequency, with
    Hof's law on the relative and on the absolute velocity, and where the mean c_p changes
    sign: the Markdown of docs/walkers.md (``python -m analytic.bridge.macdonald``)."""
    laws = {"relative": population, "absolute": replace(population, absolute_share=1.0)}
    lines = [
        "| f [Hz] | c_p relative [N s/m] | m_p relative [kg] | c_p absolute [N s/m] "
        "| m_p absolute [kg] |",
        "|---|---|---|---|---|",
    ]
    for f in frequencies_hz:
        cells = []
        for pop in laws.values():
            r = population_force(f, pop)
            cells += [
                f"{r.damping_n_s_m:+.0f} (sd {r.damping_sd_n_s_m:.0f})",
                f"{r.added_mass_kg:+.0f} (sd {r.added_mass_sd_kg:.0f})",
            ]
        lines.append(f"| {f:g} | " + " | ".join(cells) + " |")
    lines.append("")
    for name, pop in laws.items():
        changes = ", ".join(f"{x:.3f}" for x in damping_sign_changes_hz(pop, 0.1, 3.0))
        lines.append(f"- mean c_p changes sign ({name} velocity) at {changes} Hz")
    one = walker_force(1.0, Walker())
    lines.append(f"- one default walker (f_w = 0.9 Hz, L = 1.17 m, 76.9 kg), {one.format()}")
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover
    print(law_table())
