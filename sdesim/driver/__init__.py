"""The Monte Carlo driver: many paths of eq. (8) (and eq. 6), in chunks, reduced on the fly.

One idea a module:

- :mod:`~sdesim.driver.points`: :class:`Points`, the parameter points and their seeds;
- :mod:`~sdesim.driver.config`: :class:`EnsembleConfig`, the validated, frozen settings (a
  :class:`TimeGrid`, a :class:`Sampling` and a :class:`Method`);
- :mod:`~sdesim.driver.programs`: the jit-compiled chunk programs and their reductions;
- :mod:`~sdesim.driver.mesh`: the split of a chunk over devices and processes;
- :mod:`~sdesim.driver.loops`: the one chunk loop and the host-side accumulators;
- :mod:`~sdesim.driver.runs`: the plain run and the cloning groups behind one protocol, the
  ``auto`` rule and the gamma = 0 step bias;
- :mod:`~sdesim.driver.sequential`: when a sequential ensemble stops (a precision, a verdict,
  a budget);
- :mod:`~sdesim.driver.looks`: the look loop between a run and its rules;
- :mod:`~sdesim.driver.estimate`: each point's rate with the estimator asked for;
- :mod:`~sdesim.driver.results`: :class:`SimulationResult` and :class:`ForcedResponse`;
- :mod:`~sdesim.driver.api`: :func:`simulate`, :func:`simulate_batch` (eq. 8's points or any
  linear systems; :mod:`~sdesim.driver.subject` reads which and picks the step);
- :mod:`~sdesim.driver.forced`: :func:`forced_response`, eq. (6);
- :mod:`~sdesim.driver.spectrum`: the moment Lyapunov function and the almost-sure exponent.

The schemes' steps live in :mod:`sdesim.schemes`, the noise in :mod:`sdesim.noise`, the
estimators in :mod:`sdesim.estimators` and the equation itself in :mod:`sdesim.model`.
"""

from sdesim.driver.api import simulate, simulate_batch
from sdesim.driver.config import (
    MAX_PATH_STEPS,
    MAX_PHASE_STEP,
    EnsembleConfig,
    Method,
    Sampling,
    TimeGrid,
    make_config,
)
from sdesim.driver.forced import forced_response
from sdesim.driver.mesh import clear_cache
from sdesim.driver.points import PARAM_NAMES, Points, eq8_points
from sdesim.driver.results import ForcedResponse, SimulationOverflowError, SimulationResult
from sdesim.driver.sequential import StoppingRule, decision_interval, make_rules

__all__ = [
    "EnsembleConfig",
    "ForcedResponse",
    "MAX_PATH_STEPS",
    "MAX_PHASE_STEP",
    "Method",
    "PARAM_NAMES",
    "Points",
    "eq8_points",
    "SimulationOverflowError",
    "Sampling",
    "SimulationResult",
    "StoppingRule",
    "TimeGrid",
    "clear_cache",
    "decision_interval",
    "forced_response",
    "make_config",
    "make_rules",
    "simulate",
    "simulate_batch",
]
