"""The bridge wing of the Monte Carlo half (docs/bridge.md): :func:`assess_bridge` runs every
piece of a bridge file's assessment into one :class:`BridgeReport`.

* :mod:`~sdesim.bridge.report` -- :func:`assess_bridge` and :class:`BridgeReport` (its JSON and
  its text); :mod:`~sdesim.bridge.pdf` -- the report on one page;
* :mod:`~sdesim.bridge.crowd` -- the Monte Carlo check of the combined critical crowd (eq. 8);
* :mod:`~sdesim.bridge.synchrony` -- the synchrony model of Strogatz et al. (2005), its closed
  form; :mod:`~sdesim.bridge.synchrony_paths` -- its paths with jax;
  :mod:`~sdesim.bridge.onset` -- the crowd sweep and the onset;
* :mod:`~sdesim.bridge.response` -- the forced response in millimetres.

The analytic pieces (the file, the section model, the walkers' damping, comfort) are
:mod:`analytic.bridge`.
"""

from typing import Any

from sdesim.bridge.crowd import CriticalCrowdCheck, critical_pedestrians_mc
from sdesim.bridge.onset import CrowdSweep, crowd_sweep
from sdesim.bridge.report import BridgeReport, assess_bridge
from sdesim.bridge.response import BridgeResponse, bridge_response
from sdesim.bridge.synchrony import SynchronyModel, critical_pedestrians_theory
from sdesim.bridge.synchrony_paths import CrowdRun, simulate_crowd


def __getattr__(name: str) -> Any:
    # the PDF loads matplotlib: only on first use, so that importing sdesim stays light
    if name == "plot_bridge":
        from sdesim.bridge.pdf import plot_bridge

        return plot_bridge
    raise AttributeError(f"module 'sdesim.bridge' has no attribute {name!r}")


__all__ = [
    "BridgeReport",
    "BridgeResponse",
    "CriticalCrowdCheck",
    "CrowdRun",
    "CrowdSweep",
    "SynchronyModel",
    "assess_bridge",
    "bridge_response",
    "critical_pedestrians_mc",
    "critical_pedestrians_theory",
    "crowd_sweep",
    "plot_bridge",
    "simulate_crowd",
]
