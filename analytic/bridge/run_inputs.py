"""A bridge file's ``[synchrony]`` and ``[response]`` tables: the inputs of the synchrony
model of Strogatz et al. (2005) and of the forced response, read and checked here (numbers
only; the Monte Carlo that uses them is :mod:`sdesim.bridge`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from analytic._validate import ParameterError, check_int, check_positive, check_real
from analytic.bridge.sources import Table

__all__ = [
    "SYNC_MM",
    "ResponseInputs",
    "SynchronyInputs",
    "SynchronyLaw",
    "read_response",
    "read_synchrony",
]

#: The synchronisation law's amplitude scale when ``[response]`` does not give one (a model
#: extension: the phase noise halves at 10 mm of lateral deck amplitude).  Dallard et al. (2001)
#: report walkers locking in at amplitudes of a few to tens of mm; the value is a choice.
SYNC_MM = 10.0

_SYNCHRONY_KEYS = (
    "mode",
    "G_n",
    "C_per_m_s",
    "alpha_rad",
    "sigma_rad_s",
    "mean_rad_s",
    "gamma",
    "paths",
    "t_end_s",
    "pedestrians",
    "dt_s",
)


@dataclass(frozen=True)
class SynchronyLaw:
    """The walkers' synchrony law of Strogatz et al. (2005), SI units (docs/bridge.md, the
    synchrony model): the ``[synchrony]`` table's inputs, and the fragility runs' law.

    Attributes
    ----------
    G_n : float
        Lateral force amplitude per walker [N].
    C_per_m_s : float
        Sensitivity of a walker's phase to the deck's amplitude [1/(m s)].
    alpha_rad : float
        Phase lag [rad].
    sigma_rad_s, mean_rad_s : float, float or None
        The walkers' own step frequencies: normal, standard deviation and mean [rad/s]
        (mean None: the mode's own frequency).
    gamma : float
        Phase noise per walker [1/sqrt(s)] (0: the published model).
    """

    G_n: float
    C_per_m_s: float
    alpha_rad: float
    sigma_rad_s: float
    mean_rad_s: float | None
    gamma: float

    def law_as_dict(self) -> dict[str, float | None]:
        """The law's inputs by name, in the order above (the JSON's keys)."""
        return {f.name: getattr(self, f.name) for f in fields(SynchronyLaw)}


@dataclass(frozen=True)
class SynchronyInputs(SynchronyLaw):
    """The ``[synchrony]`` table (SI units; docs/bridge.md, the synchrony model): the
    :class:`SynchronyLaw`, its mode and the sweep's settings.

    Attributes
    ----------
    mode : str
        The ``[[modes]]`` entry whose modal mass, frequency and damping the model takes.
    paths, t_end_s, dt_s, pedestrians :
        The sweep's settings: paths per crowd, duration [s], step [s], crowds (None: the
        default sweep about the closed form).
    """

    mode: str
    paths: int
    t_end_s: float
    dt_s: float
    pedestrians: tuple[int, ...] | None


@dataclass(frozen=True)
class ResponseInputs:
    """The ``[response]`` table: the crowd (None: the file's), its phase noise (None: the first
    assessed gamma), the synchronisation law's scale [mm], the run's length [s] and paths."""

    pedestrians: float | None
    gamma: float | None
    sync_amplitude_mm: float
    t_end_s: float
    paths: int


def read_synchrony(t: Table, modes: tuple[str, ...]) -> SynchronyInputs:
    """The ``[synchrony]`` table, its inputs logged with their sources (``modes``: the file's
    mode names; the table's ``mode`` defaults to the first)."""
    extra = sorted(set(t.data) - set(_SYNCHRONY_KEYS))
    if extra:
        raise ParameterError(
            f"synchrony.{extra[0]} is not a known key: the keys are "
            + ", ".join(sorted(_SYNCHRONY_KEYS))
        )
    mode = str(t.setting("mode", modes[0]))
    if mode not in modes:
        raise ParameterError(
            f"synchrony.mode = {mode!r} is not one of the file's modes: "
            + ", ".join(repr(n) for n in modes)
        )
    mean = None
    if t.has("mean_rad_s"):
        mean = float(check_positive("synchrony.mean_rad_s", t.need("mean_rad_s")))
    else:
        t.log.default("synchrony.mean_rad_s", "Omega_0", "walkers centred on the mode's frequency")
    alpha = t.get("alpha_rad", math.pi / 2, "Strogatz et al. 2005's phase lag pi/2")
    crowds = t.setting("pedestrians")
    return SynchronyInputs(
        mode=mode,
        G_n=float(check_positive("synchrony.G_n", t.need("G_n"))),
        C_per_m_s=float(check_positive("synchrony.C_per_m_s", t.need("C_per_m_s"))),
        alpha_rad=float(check_real("synchrony.alpha_rad", alpha, lo=-math.pi, hi=math.pi)),
        sigma_rad_s=float(
            check_positive(
                "synchrony.sigma_rad_s",
                t.get("sigma_rad_s", 0.63, "Strogatz et al. 2005's spread, as quoted"),
            )
        ),
        mean_rad_s=mean,
        gamma=float(
            check_positive(
                "synchrony.gamma",
                t.get("gamma", 0.0, "no phase noise: the published model"),
                allow_zero=True,
            )
        ),
        paths=check_int("synchrony.paths", t.setting("paths", 32), lo=2, hi=100_000),
        t_end_s=float(check_positive("synchrony.t_end_s", t.setting("t_end_s", 600.0))),
        dt_s=float(check_positive("synchrony.dt_s", t.setting("dt_s", 0.02))),
        pedestrians=None if crowds is None else _crowds(crowds),
    )


def _crowds(value: object) -> tuple[int, ...]:
    """A sweep's crowds: whole walkers, rising strictly."""
    values = value if isinstance(value, (list, tuple)) else [value]
    crowd = tuple(check_int("synchrony.pedestrians", v, lo=1) for v in values)
    if list(crowd) != sorted(set(crowd)):
        raise ParameterError("synchrony.pedestrians must rise strictly along the sweep")
    return crowd


def read_response(t: Table) -> ResponseInputs:
    """The ``[response]`` table, its inputs logged with their sources."""
    n = None
    if t.has("pedestrians"):
        n = float(check_positive("response.pedestrians", t.need("pedestrians"), allow_zero=True))
    gamma = None
    if t.has("gamma"):
        gamma = float(check_positive("response.gamma", t.need("gamma"), allow_zero=True))
    sync = t.get("sync_amplitude_mm", SYNC_MM, "a choice: the phase noise halves at 10 mm")
    return ResponseInputs(
        pedestrians=n,
        gamma=gamma,
        sync_amplitude_mm=float(check_positive("response.sync_amplitude_mm", sync)),
        t_end_s=float(check_positive("response.t_end_s", t.setting("t_end_s", 600.0))),
        paths=check_int("response.paths", t.setting("paths", 1024), lo=2),
    )
