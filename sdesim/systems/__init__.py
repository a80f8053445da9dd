"""The Monte Carlo half's pieces for any linear system with a randomly phased parametric term.

    x' = [A0 + sum_k (A_k cos k psi + B_k sin k psi)] x,   psi = Omega t + phi + gamma W(t)

* :mod:`~sdesim.systems.scheme` -- the general split step (weak order 2, three-point noise, no
  cosine);
* :mod:`~sdesim.systems.points` -- systems as the driver's points, and the one choice of step
  by structure (eq. 8's rotor step for eq. 8's form).

The entries that run them are the driver's (:func:`sdesim.simulate`, :func:`sdesim.simulate_batch`,
:func:`sdesim.moment_spectrum`): a system goes where eq. (8)'s point goes.  The systems
themselves, and their analytic half, are :mod:`analytic.systems`'; the step's exact discrete rate
is :mod:`sdesim.discrete`'s.
"""

from sdesim.systems.points import ensemble_points, system_points
from sdesim.systems.scheme import SystemParams, SystemShape, SystemSplit, resolve_system

__all__ = [
    "SystemParams",
    "SystemShape",
    "SystemSplit",
    "ensemble_points",
    "resolve_system",
    "system_points",
]
