"""One lateral mode of a real bridge in physical units: its section model, the crowd on it,
and where each input comes from."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from analytic.bridge.crowd import ARUP_K, CrowdMode
from analytic.bridge.macdonald import DEFAULT_POPULATION, WalkerPopulation
from analytic.bridge.shape import SINE_FORCE_SHARE, SINE_PARTICIPATION
from analytic.bridge.sources import is_unsourced
from analytic.model import SectionModel

__all__ = ["DEFAULT_GAMMAS", "STEP_BAND_HZ", "WALKER_MODELS", "Bridge"]

DEFAULT_GAMMAS = (0.1, 0.2, 0.5, 1.0, 1.5, 2.0)
STEP_BAND_HZ = (0.7, 1.2)  # lateral step frequencies of walking pedestrians (paper, section 6)
#: The walkers' lateral force laws of ``[crowd] walker_model``: Arup's constant k, or
#: Macdonald's balancing walkers (c_p(f), m_p(f) of :mod:`analytic.bridge.macdonald`).
WALKER_MODELS = ("constant-k", "macdonald")


@dataclass(frozen=True)
class Bridge:
    """A bridge section in physical units, with the crowd's step frequency.

    Attributes
    ----------
    name : str
    model : SectionModel
        The section model (SI units, per unit length).
    step_frequency_hz : float
        Lateral step frequency f of the crowd [Hz]; the model's Omega = 2 pi f [rad/s].
    gammas : tuple of float
        Phase-noise intensities to assess [1/sqrt(s)].
    damping_ratio : float
        zeta = eta / (2 omega) of the lateral mode (given or derived).
    modal_mass_kg : float
        Mass of the lateral mode used in Arup's formula (default: M times the span, i.e. a
        uniform mode; give ``modal_mass_kg`` for a real mode shape).
    calibrated : tuple of str
        Inputs that were solved for or derived rather than given (e.g. the cable length matched
        to a measured lateral frequency).
    sources : dict[str, str]
        Every input key this mode's numbers use, with its source: the file's entry, or a text
        starting "UNSOURCED" for a key without one and for a default the reader filled in
        (:mod:`analytic.bridge.sources`).
    mode : str
        The lateral mode's name (``[[modes]]``; "lateral mode" for a one-mode file).
    participation : float
        p = <phi^2>, the mode shape's mean square over the walkers' positions (1/2: sine).
    force_share : float
        <|phi|>, the share of a coherent crowd force the mode sees (2/pi: sine).
    pedestrian_k : float
        The walkers' lateral damping coefficient k [N s/m] (Arup: 300; 0 switches it off).
    shape : str or None
        The mode shape's name (``"sine"``); None when the file gives ``participation`` or
        ``force_share`` instead, so that phi(x) itself is not known.
    walker_model : str
        ``[crowd] walker_model`` (:data:`WALKER_MODELS`): the law the walkers' damping of
        eq. (8) follows, Arup's constant k or Macdonald's c_p(f) and m_p(f).
    walkers : WalkerPopulation
        The ``[walkers]`` laws (defaults where absent): Macdonald's walkers, used by his
        model's critical crowd whatever ``walker_model`` says, and by eq. (8) under it.
    defaults : dict[str, Any]
        The value of every default the reader filled in, by key.
    """

    name: str
    model: SectionModel
    step_frequency_hz: float
    gammas: tuple[float, ...]
    damping_ratio: float
    modal_mass_kg: float
    calibrated: tuple[str, ...] = ()
    sources: dict[str, str] = field(default_factory=dict)
    mode: str = ""
    participation: float = SINE_PARTICIPATION
    force_share: float = SINE_FORCE_SHARE
    pedestrian_k: float = ARUP_K
    shape: str | None = "sine"
    walker_model: str = "constant-k"
    walkers: WalkerPopulation = DEFAULT_POPULATION
    defaults: dict[str, Any] = field(default_factory=dict)

    @property
    def unsourced(self) -> tuple[str, ...]:
        """The input keys without a source: no entry, an UNSOURCED one, or a default."""
        return tuple(k for k, v in self.sources.items() if is_unsourced(v))

    @property
    def pedestrians(self) -> float:
        """The crowd on the mode's span [walkers] (the section model's N_p)."""
        return float(self.model.N_p)

    def crowd_mode(self) -> CrowdMode:
        """The mode as the crowd sees it (:mod:`analytic.bridge.crowd`): damping, mass, depth
        per walker, and the walkers' law (Macdonald's population under ``walker_model =
        "macdonald"``, else None: Arup's constant k)."""
        m = self.model
        return CrowdMode(
            omega=m.omega,
            eta=m.eta,
            modal_mass_kg=self.modal_mass_kg,
            participation=self.participation,
            b_per_walker=m.with_crowd(1.0).b,
            Omega=self.Omega,
            k=self.pedestrian_k,
            walkers=self.walkers if self.walker_model == "macdonald" else None,
        )

    @property
    def Omega(self) -> float:
        """Crowd force circular frequency Omega = 2 pi f [rad/s] (eq. 8 uses it as angular)."""
        return 2.0 * math.pi * self.step_frequency_hz
