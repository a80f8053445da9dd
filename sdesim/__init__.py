"""Monte Carlo half: jax ensembles of linear systems with a randomly phased parametric term,
eq. (8) first among them, and the tools built on them.

The user's API is re-exported here (``__all__``):

* ensembles: :func:`simulate` and :func:`simulate_batch` (any linear system,
  :mod:`analytic.systems`, or eq. 8 spelled with its five numbers: eq. 8's form runs on eq.
  8's own step), :func:`forced_response` (eq. 6); results :class:`SimulationResult`,
  :class:`ForcedResponse`;
* moment Lyapunov exponents: :func:`moment_spectrum` (a system or eq. 8's point);
* a scheme's exact discrete rate: :func:`scheme_growth_rate`, :func:`system_scheme_growth_rate`;
* the cross-check against the analytic half: :func:`validate`;
* a real bridge: :func:`assess_bridge` (:class:`BridgeReport`), the synchrony model
  (:class:`SynchronyModel`, :func:`crowd_sweep`, :func:`simulate_crowd`), the critical crowd's
  Monte Carlo checks, the forced response in mm;
* saved runs: :func:`save_run`, :func:`load_run`, :func:`plot_run`.

Importing the package gives jax one CPU device per core, where jax has not started and the
user has not chosen a count (:func:`sdesim.cores.use_every_core`; a warning where it has).

The rooms behind them: :mod:`sdesim.driver` (the chunked, sharded driver), :mod:`sdesim.schemes`
and :mod:`sdesim.systems` (the steps), :mod:`sdesim.noise`, :mod:`sdesim.estimators`,
:mod:`sdesim.discrete`, :mod:`sdesim.validate`, :mod:`sdesim.bridge`, :mod:`sdesim.reproduce`
(the paper's report; not imported here, it loads matplotlib) and the command line
:mod:`sdesim.cli`.
"""

from sdesim.bridge import (
    BridgeReport,
    BridgeResponse,
    CriticalCrowdCheck,
    CrowdSweep,
    SynchronyModel,
    assess_bridge,
    bridge_response,
    critical_pedestrians_mc,
    critical_pedestrians_theory,
    crowd_sweep,
    simulate_crowd,
)
from sdesim.cores import use_every_core
from sdesim.discrete import scheme_growth_rate, system_scheme_growth_rate
from sdesim.driver import (
    MAX_PHASE_STEP,
    EnsembleConfig,
    ForcedResponse,
    SimulationOverflowError,
    SimulationResult,
    forced_response,
    simulate,
    simulate_batch,
)
from sdesim.driver.spectrum import SpectrumResult, moment_spectrum
from sdesim.estimators import GrowthRateEstimate
from sdesim.model import lateral_displacement_mm
from sdesim.saved import load_run, plot_run, save_run
from sdesim.validate import DEFAULT_POINTS, PointCheck, Validation, validate

__all__ = [
    "BridgeReport",
    "BridgeResponse",
    "CriticalCrowdCheck",
    "CrowdSweep",
    "DEFAULT_POINTS",
    "EnsembleConfig",
    "ForcedResponse",
    "GrowthRateEstimate",
    "MAX_PHASE_STEP",
    "PointCheck",
    "SimulationOverflowError",
    "SimulationResult",
    "SpectrumResult",
    "SynchronyModel",
    "Validation",
    "assess_bridge",
    "bridge_response",
    "critical_pedestrians_mc",
    "critical_pedestrians_theory",
    "crowd_sweep",
    "forced_response",
    "lateral_displacement_mm",
    "load_run",
    "moment_spectrum",
    "plot_run",
    "save_run",
    "scheme_growth_rate",
    "simulate",
    "simulate_batch",
    "simulate_crowd",
    "system_scheme_growth_rate",
    "validate",
]

# the imports above start no jax backend, so the device count can still be set here
use_every_core()
