"""A lateral mode under a crowd of Macdonald's balancing walkers (eq. W4 of
:mod:`analytic.bridge.macdonald`; docs/walkers.md): its frequency and damping under N walkers,
its critical crowd, and the walker laws of a bridge file's table.

    (M + p N m_p) q'' + (2 zeta w0 M + p N c_p) q' + M w0^2 q = 0                        (W4)

``c_p`` and ``m_p`` are the population's means at the mode's frequency under the crowd, so the
frequency is solved for first (the added mass shifts it) and the damping taken there.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import brentq

from analytic._validate import ParameterError, check_positive, check_real
from analytic.bridge.macdonald import (
    DEFAULT_POPULATION,
    Normal,
    PopulationForce,
    WalkerPopulation,
    population_force,
)
from analytic.bridge.shape import SINE_PARTICIPATION
from analytic.bridge.sources import SourceLog

__all__ = [
    "MAX_CROWD_MASS_RATIO",
    "MacdonaldCrowd",
    "MacdonaldMode",
    "WALKER_LAWS",
    "crowd_coefficients",
    "macdonald_critical_pedestrians",
    "population_from_table",
]

#: How far a crowd is searched for a critical size: until the walkers' mass on the mode,
#: p N m, is half the modal mass.  A crowd at standing density on a 4 m deck (about 6 walkers
#: a metre, 450 kg/m) weighs a fifth of a 2000 kg/m deck such as the Millennium Bridge's; half
#: leaves room for lighter decks while the walkers stay a perturbation of the mode, as eq.
#: (W4)'s averaging over many cycles, walker by walker, assumes.
MAX_CROWD_MASS_RATIO = 0.5


@dataclass(frozen=True)
class MacdonaldCrowd:
    """A mode's critical crowd under balancing walkers (eq. W4).

    Attributes
    ----------
    critical_pedestrians : float
        The least crowd at which the mode's damping in (W4) vanishes [walkers]; ``inf`` where
        there is none (``reason`` says why).
    frequency_hz : float
        The mode's frequency under that crowd (the added mass shifts it) [Hz]; at the
        largest crowd searched when there is none.
    force : PopulationForce
        The walkers' c_p and m_p at that frequency.
    reason : str
        Empty when a critical crowd exists.
    """

    critical_pedestrians: float
    frequency_hz: float
    force: PopulationForce
    reason: str = ""

    def as_dict(self) -> dict[str, Any]:
        n = self.critical_pedestrians
        return {
            "critical_pedestrians": n if math.isfinite(n) else None,
            "frequency_hz": self.frequency_hz,
            "walker": self.force.as_dict(),
            "reason": self.reason,
        }

    def format(self) -> str:
        if not math.isfinite(self.critical_pedestrians):
            return f"no critical crowd: {self.reason}"
        return (
            f"critical crowd {self.critical_pedestrians:.0f} walkers, the mode at "
            f"{self.frequency_hz:.3f} Hz, {self.force.format()}"
        )


@dataclass(frozen=True)
class MacdonaldMode:
    """One lateral mode under a crowd of balancing walkers (eq. W4).

    Attributes
    ----------
    frequency_hz : float
        The bare mode's natural frequency f0 [Hz].
    damping_ratio : float
        zeta of the bare mode.
    modal_mass_kg : float
        M [kg] (mode shape 1 at its peak).
    participation : float
        p = <phi^2> over the walkers' positions (1/2: a sine mode under a uniform crowd).
    population : WalkerPopulation
    """

    frequency_hz: float
    damping_ratio: float
    modal_mass_kg: float
    participation: float = SINE_PARTICIPATION
    population: WalkerPopulation = field(default=DEFAULT_POPULATION)

    def __post_init__(self) -> None:
        check_real("frequency_hz", self.frequency_hz, lo=0.0, hi=20.0, lo_open=True)
        check_real("damping_ratio", self.damping_ratio, lo=0.0, hi=1.0)
        check_positive("modal_mass_kg", self.modal_mass_kg)
        check_real("participation", self.participation, lo=0.0, hi=1.0, lo_open=True)

    @property
    def max_pedestrians(self) -> float:
        """The largest crowd searched: p N m = M / 2 (:data:`MAX_CROWD_MASS_RATIO`)."""
        m = self.population.mass_kg.mean
        return MAX_CROWD_MASS_RATIO * self.modal_mass_kg / (self.participation * m)

    def effective_frequency_hz(self, pedestrians: float) -> float:
        """The mode's frequency [Hz] under ``pedestrians`` walkers: the fixed point of
        f = G(f) = f0 sqrt(M / (M + p N m_p(f))), m_p taken at the mode's own frequency.

        G contracts by p N |dm_p/df| f / (2 M), a few per cent for any crowd below
        :attr:`max_pedestrians` (|dm_p/df| is of order m / f_w), so plain iteration gains two
        digits a step; the secant on f - G(f) from two such steps gains digits
        superlinearly, to 1e-12 of f0 in three or four evaluations of m_p where plain
        iteration took seven."""
        n = float(check_positive("pedestrians", pedestrians, allow_zero=True))
        f0 = self.frequency_hz
        if n == 0.0:
            return f0

        def residual(f: float) -> float:  # f - G(f)
            total = self.modal_mass_kg + self.participation * n * self._added_mass(f)
            if total <= 0:
                raise ParameterError(
                    f"pedestrians = {n:g}: the walkers' added mass leaves the mode no "
                    "frequency (the crowd is too heavy for this mode)"
                )
            return f - f0 * math.sqrt(self.modal_mass_kg / total)

        a, ra = f0, residual(f0)
        b = a - ra  # one plain step
        for _ in range(50):
            rb = residual(b)
            if abs(rb) <= 1e-12 * f0 or rb == ra:
                return b
            a, b, ra = b, b - rb * (b - a) / (rb - ra), rb
        raise ParameterError(  # pragma: no cover - a contraction of a few per cent converges
            f"pedestrians = {n:g}: the mode's frequency under the crowd did not settle"
        )

    def _added_mass(self, f: float) -> float:
        return float(population_force(f, self.population).added_mass_kg)

    def damping_n_s_m(self, pedestrians: float) -> float:
        """The damping coefficient of eq. (W4), 2 zeta w0 M + p N c_p [N s/m]."""
        n = float(check_positive("pedestrians", pedestrians, allow_zero=True))
        f = self.effective_frequency_hz(n)
        c = population_force(f, self.population).damping_n_s_m
        w0 = 2.0 * math.pi * self.frequency_hz
        return 2.0 * self.damping_ratio * w0 * self.modal_mass_kg + self.participation * n * c

    def effective_eta(self, pedestrians: float) -> float:
        """The damping rate of eq. (W4) under ``pedestrians`` walkers [1/s]:
        (2 zeta w0 M + p N c_p) / (M + p N m_p), the package's eta_eff for this walker law."""
        n = float(check_positive("pedestrians", pedestrians, allow_zero=True))
        f = self.effective_frequency_hz(n)
        mp = population_force(f, self.population).added_mass_kg
        return self.damping_n_s_m(n) / (self.modal_mass_kg + self.participation * n * mp)

    def critical_crowd(self) -> MacdonaldCrowd:
        """The least crowd at which eq. (W4)'s damping vanishes (:class:`MacdonaldCrowd`)."""
        n_max = self.max_pedestrians
        # 32 crowds a factor 1.3 apart: the least root is bracketed unless the damping dips
        # below zero and back within one such factor, which c_p(f) at a frequency the crowd
        # shifts by a few per cent at most does not do
        grid = np.geomspace(1.0, n_max, 32)
        prev = 0.0
        for n in grid:
            if self.damping_n_s_m(float(n)) < 0:
                root = float(brentq(self.damping_n_s_m, prev, float(n), xtol=1e-9 * n))
                f = self.effective_frequency_hz(root)
                return MacdonaldCrowd(root, f, population_force(f, self.population))
            prev = float(n)
        f = self.effective_frequency_hz(n_max)
        force = population_force(f, self.population)
        if population_force(self.frequency_hz, self.population).damping_n_s_m >= 0:
            why = "the walkers add damping to this mode (c_p >= 0 at its frequency)"
        else:
            why = "the damping outlasts a crowd whose mass on the mode is half the modal mass"
        return MacdonaldCrowd(math.inf, f, force, why)


def crowd_coefficients(
    frequency_hz: float,
    modal_mass_kg: float,
    phi2: np.ndarray,
    mass_kg: np.ndarray,
    pendulum_length_m: np.ndarray,
    gait_frequency_hz: np.ndarray,
    absolute_share: float = 0.0,
    g_m_s2: float = DEFAULT_POPULATION.g_m_s2,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Walker by walker, the damping c_p and added mass m_p of crowds of given walkers at each
    crowd's own mode frequency f_N: the fixed point of f = f0 sqrt(M / (M + sum m_p phi^2))
    (eq. W4 summed walker by walker instead of averaged; it contracts by a few per cent a
    step, :meth:`MacdonaldMode.effective_frequency_hz`).

    Arrays of shape ``(crowds, n)``: ``phi2`` the walkers' phi(x_i)^2, their masses [kg],
    pendulum lengths [m] and lateral gaits [Hz].  Returns ``(c [N s/m], m_p [kg], f_N [Hz])``,
    the last of shape ``(crowds,)``.
    """
    from analytic.bridge.macdonald import _mean_force

    w, T = np.sqrt(g_m_s2 / pendulum_length_m), 0.5 / gait_frequency_hz
    f = np.full(phi2.shape[0], float(frequency_hz))
    for _ in range(100):
        h = mass_kg * _mean_force(f[:, None], w, T, absolute_share)
        om = 2 * np.pi * f[:, None]
        c, mp = -h.imag / om, h.real / om**2
        total = modal_mass_kg + np.sum(mp * phi2, axis=1)
        if np.any(total <= 0):
            raise ParameterError(
                "the walkers' added mass leaves the mode no frequency (the crowd is too heavy "
                "for this mode)"
            )
        f_new = frequency_hz * np.sqrt(modal_mass_kg / total)
        if np.max(np.abs(f_new - f)) <= 1e-12 * frequency_hz:
            return c, mp, f_new
        f = f_new
    raise ParameterError("the crowd's mode frequency did not settle")  # pragma: no cover


def macdonald_critical_pedestrians(
    frequency_hz: float,
    damping_ratio: float,
    modal_mass_kg: float,
    participation: float = SINE_PARTICIPATION,
    population: WalkerPopulation = DEFAULT_POPULATION,
) -> float:
    """The critical crowd of a mode under balancing walkers [walkers] (eq. W4); ``inf`` where
    the walkers damp it.

    Where m_p is negligible it is Arup's formula 2 zeta w0 M / (p k) with k = -c_p(f0).
    """
    mode = MacdonaldMode(frequency_hz, damping_ratio, modal_mass_kg, participation, population)
    return mode.critical_crowd().critical_pedestrians


#: The walker laws of a ``[walkers]`` table: each a mean and an ``_sd`` twin, with its unit.
WALKER_LAWS = (("mass", "kg"), ("pendulum_length", "m"), ("gait_frequency", "hz"), ("margin", "m"))
_OTHER_KEYS = {"absolute_share"}
#: Why kappa defaults to 0 (docs/walkers.md): the code supplement's choice.
KAPPA_DEFAULT_WHY = (
    "Hof's law on the velocity relative to the deck, the choice of the Belykh et al. 2021 code "
    "supplement and of Macdonald's own Matlab script (docs/walkers.md)"
)


def _law(
    table: Mapping[str, Any], prefix: str, name: str, unit: str, log: SourceLog | None
) -> Normal:
    """One walker law (mean and sd) of a ``[walkers]`` table, each key logged with its source:
    a key left out takes the default population's value (its sd 0 when only the mean is
    given: every walker alike)."""
    key, sd_key = f"{name}_{unit}", f"{name}_sd_{unit}"
    default: Normal = getattr(DEFAULT_POPULATION, key)
    given = key in table
    mean = float(check_positive(f"{prefix}.{key}", table.get(key, default.mean)))
    sd_default = default.sd if not given else 0.0
    sd = float(check_positive(f"{prefix}.{sd_key}", table.get(sd_key, sd_default), allow_zero=True))
    source = default.source
    if log is not None:
        for k, value, why in (
            (key, default.mean, default.source),
            (sd_key, sd_default, default.source if not given else "every walker alike"),
        ):
            if k in table:
                log.given(f"{prefix}.{k}")
            else:
                log.default(f"{prefix}.{k}", value, why)
        source = log.source(f"{prefix}.{key}")
        sd_source = log.source(f"{prefix}.{sd_key}")
        if sd_source != source:
            source = f"mean: {source}; sd: {sd_source}"
    elif given:
        source = f"the file's {prefix}.{key}"
    return Normal(mean, sd, source)


def population_from_table(
    table: Mapping[str, Any], prefix: str = "walkers", log: SourceLog | None = None
) -> WalkerPopulation:
    """A :class:`WalkerPopulation` from a bridge file's table of walker laws, each key a mean
    with an optional ``_sd`` twin (``gait_frequency_hz``, ``gait_frequency_sd_hz``, ...);
    a key left out takes the default (:data:`DEFAULT_POPULATION`).  With ``log`` every key
    is logged with its source, a default as UNSOURCED (:mod:`analytic.bridge.sources`)."""
    extra = sorted(set(table) - {f"{n}_{u}" for n, u in WALKER_LAWS} - _OTHER_KEYS)
    extra = [k for k in extra if k not in {f"{n}_sd_{u}" for n, u in WALKER_LAWS}]
    if extra:
        raise ParameterError(f"{prefix}.{extra[0]} is not a known key of [{prefix}]")
    mass, length, gait, margin = (_law(table, prefix, n, u, log) for n, u in WALKER_LAWS)
    key = f"{prefix}.absolute_share"
    kappa = float(check_real(key, table.get("absolute_share", 0.0), lo=0.0, hi=1.0))
    if log is not None:
        if "absolute_share" in table:
            log.given(key)
        else:
            log.default(key, 0.0, KAPPA_DEFAULT_WHY)
    return WalkerPopulation(mass, length, gait, margin, absolute_share=kappa)
