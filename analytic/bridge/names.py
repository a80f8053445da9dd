"""What an engineer reads for a model's or an input's key (the report's pages and text): one
name per thing, with its unit, in one place."""

from __future__ import annotations

import math
import re
from typing import Any

__all__ = [
    "MODEL_NAMES",
    "TRAFFIC_CLASSES",
    "crowd_text",
    "input_name",
    "model_name",
    "value_text",
]

#: Each model of :data:`analytic.bridge.models.MODELS` by name.
MODEL_NAMES = {
    "arup": "Arup's formula (constant k)",
    "combined": "eq. (8) + walkers' damping",
    "synchrony": "synchrony (Strogatz et al. 2005)",
    "synchrony_damped": "synchrony + walkers' damping",
    "macdonald": "Macdonald, the file's kappa",
    "macdonald_relative": "Macdonald, relative (kappa 0)",
    "macdonald_absolute": "Macdonald, absolute (kappa 1)",
}

#: HiVoSS (2008), "Design of footbridges: guideline", table 4.1, traffic classes by crowd
#: density [pedestrians per m^2] (TC1, a group of 15, has no density).
TRAFFIC_CLASSES = (("TC2", 0.2), ("TC3", 0.5), ("TC4", 1.0), ("TC5", 1.5))

#: An input key's last part, by name and unit.
_INPUTS = {
    "damping_ratio": "damping ratio zeta [-]",
    "modal_mass_kg": "modal mass M [kg]",
    "frequency_hz": "frequency f [Hz]",
    "span_m": "span [m]",
    "pedestrian_k_n_s_m": "walkers' damping k [N s/m]",
    "pedestrian_mass_kg": "walker's mass [kg]",
    "alpha": "lateral force share alpha [-]",
    "lambda": "coherent share lambda [-]",
    "step_frequency_hz": "lateral step frequency [Hz]",
    "absolute_share": "Hof's law reading kappa [-]",
    "walker_model": "walkers' damping law",
    "G_n": "walker's force G [N]",
    "C_per_m_s": "phase-locking gain C [1/(m s)]",
    "sigma_rad_s": "walkers' frequency spread sigma [rad/s]",
    "mean_rad_s": "walkers' mean frequency [rad/s]",
    "alpha_rad": "phase lag alpha [rad]",
    "gamma": "phase noise gamma [1/sqrt(s)]",
    "width_m": "deck width [m]",
    "rotary_inertia_kg_m2_per_m": "deck rotary inertia [kg m^2/m]",
    "inclination_deg": "cable inclination [deg]",
    "g_m_per_s2": "gravity g [m/s^2]",
    "mass_kg": "walker's mass [kg]",
    "gait_frequency_hz": "walker's gait frequency [Hz]",
    "pendulum_length_m": "walker's pendulum length [m]",
}


def model_name(model: str) -> str:
    """A model's name (its key where it has none)."""
    return MODEL_NAMES.get(model, model)


def input_name(key: str) -> str:
    """An input key as an engineer reads it: ``modes[0].damping_ratio`` is "damping ratio
    zeta [-] (mode 1)"; the key itself where it has no name."""
    table, _, last = key.rpartition(".")
    name = _INPUTS.get(last)
    if name is None:
        return key
    m = re.fullmatch(r"modes\[(\d+)\]", table)
    where = (
        f" (mode {int(m.group(1)) + 1})" if m else (f" ({table})" if table == "synchrony" else "")
    )
    return name + where


def crowd_text(x: float) -> str:
    """A crowd in text: walkers, ``none`` (no critical crowd: inf) or ``n/a`` (nan)."""
    return "n/a" if math.isnan(x) else ("none" if math.isinf(x) else f"{x:.0f}")


def value_text(x: Any) -> str:
    """An input's value in text: four digits for a number, the value itself otherwise."""
    return f"{x:.4g}" if isinstance(x, int | float) and not isinstance(x, bool) else str(x)
