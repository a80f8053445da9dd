"""Strogatz et al.'s (2005) north span as a synchrony model, shared by the bridge tests: NORTH
with their force per walker, FAST with four times it (the same dynamics at a quarter of the
crowd, N_c ~ 37, so that a run costs seconds)."""

import math
from dataclasses import replace

from sdesim.bridge.synchrony import SynchronyModel

NORTH = SynchronyModel(
    G_n=30.0,
    C_per_m_s=16.0,
    alpha_rad=math.pi / 2,
    sigma_rad_s=0.63,
    mean_rad_s=None,
    gamma=0.0,
    modal_mass_kg=1.13e5,
    damping_n_s_m=1.10e4,
    stiffness_n_m=4.73e6,
)
FAST = replace(NORTH, G_n=120.0)
