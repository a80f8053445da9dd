"""The sine mode shape's averages over a uniform crowd (any number of half-waves): what a
walker spread evenly on the span weighs on the mode, for :mod:`analytic.bridge.crowd`, the
mode tables and Macdonald's walkers alike."""

from __future__ import annotations

import math

__all__ = ["SINE_FORCE_SHARE", "SINE_PARTICIPATION"]

#: <phi^2> for a sine mode shape under a uniform crowd (any number of half-waves).
SINE_PARTICIPATION = 0.5
#: <|phi|> for a sine mode shape under a uniform crowd: the share of a coherent crowd force the
#: mode sees (walkers locked to the local deck motion push with its sign).
SINE_FORCE_SHARE = 2.0 / math.pi
