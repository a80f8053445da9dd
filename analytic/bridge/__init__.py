"""A real bridge in physical units (docs/bridge.md): read its file, build the paper's section
model for each lateral mode, and assess it.

* :mod:`~analytic.bridge.reader` -- the file read whole (:func:`read_bridge_file`,
  :func:`read_modes`, :func:`read_bridge`);
* :mod:`~analytic.bridge.sources` -- where each input comes from, and what is unsourced;
* :mod:`~analytic.bridge.site` -- :class:`Bridge`, one lateral mode in physical units;
* :mod:`~analytic.bridge.modes` -- one mode's section model from the file's tables;
* :mod:`~analytic.bridge.run_inputs` -- the ``[synchrony]`` and ``[response]`` inputs;
* :mod:`~analytic.bridge.section` -- the paper's model alone: verdicts, critical crowds per
  gamma, the danger map;
* :mod:`~analytic.bridge.crowd` -- the walkers' own damping and the combined critical crowd;
* :mod:`~analytic.bridge.comfort` -- stationary accelerations against comfort classes;
* :mod:`~analytic.bridge.modal` -- one mode's assessment under the file's crowd.
"""

from analytic.bridge.comfort import (
    COMFORT_CLASSES,
    LOCK_IN_ACCELERATION,
    ComfortClass,
    StationaryResponse,
    comfort_class,
    stationary_response,
)
from analytic.bridge.crowd import (
    ARUP_K,
    CrowdMode,
    arup_critical_pedestrians,
    combined_critical_pedestrians,
    effective_eta,
    required_damping_ratio,
)
from analytic.bridge.modal import ComfortCurve, ModeAssessment, assess_mode
from analytic.bridge.modes import MODE_SHAPES, bridge_from_dict
from analytic.bridge.reader import (
    BridgeFile,
    read_bridge,
    read_bridge_file,
    read_modes,
    read_toml_table,
)
from analytic.bridge.run_inputs import SYNC_MM, ResponseInputs, SynchronyInputs
from analytic.bridge.section import Assessment, DangerMap, GammaVerdict, assess, danger_map
from analytic.bridge.shape import SINE_FORCE_SHARE, SINE_PARTICIPATION
from analytic.bridge.site import DEFAULT_GAMMAS, STEP_BAND_HZ, Bridge

__all__ = [
    "ARUP_K",
    "COMFORT_CLASSES",
    "DEFAULT_GAMMAS",
    "LOCK_IN_ACCELERATION",
    "MODE_SHAPES",
    "SINE_FORCE_SHARE",
    "SINE_PARTICIPATION",
    "STEP_BAND_HZ",
    "SYNC_MM",
    "Assessment",
    "Bridge",
    "BridgeFile",
    "ComfortClass",
    "ComfortCurve",
    "CrowdMode",
    "DangerMap",
    "GammaVerdict",
    "ModeAssessment",
    "ResponseInputs",
    "StationaryResponse",
    "SynchronyInputs",
    "arup_critical_pedestrians",
    "assess",
    "assess_mode",
    "bridge_from_dict",
    "combined_critical_pedestrians",
    "comfort_class",
    "danger_map",
    "effective_eta",
    "read_bridge",
    "read_bridge_file",
    "read_modes",
    "read_toml_table",
    "required_damping_ratio",
    "stationary_response",
]
