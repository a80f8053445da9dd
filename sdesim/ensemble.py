"""The names of the Monte Carlo driver under their earlier module (:mod:`sdesim.driver`)."""

from sdesim.driver import (
    MAX_PHASE_STEP,
    PARAM_NAMES,
    ForcedResponse,
    SimulationOverflowError,
    SimulationResult,
    forced_response,
    simulate,
    simulate_batch,
)
from sdesim.model import lateral_displacement_mm

__all__ = [
    "MAX_PHASE_STEP",
    "PARAM_NAMES",
    "ForcedResponse",
    "SimulationOverflowError",
    "SimulationResult",
    "forced_response",
    "lateral_displacement_mm",
    "simulate",
    "simulate_batch",
]
