r"""Eq. (8) as a linear system, and the one test of structure that picks its fast solvers.

.. math::
    \ddot\theta + \eta\dot\theta + \omega^2[1 + b\cos\psi]\theta = 0
    \iff \dot x = [A_0 + A_1\cos\psi]\,x,\quad x = (\theta, \dot\theta),\quad
    A_0 = \begin{pmatrix}0 & 1\\ -\omega^2 & -\eta\end{pmatrix},\quad
    A_1 = \begin{pmatrix}0 & 0\\ -\omega^2 b & 0\end{pmatrix}.

Every entry (``analytic.growth_rate``, the charts, the moment exponents) takes a
:class:`~analytic.systems.system.LinearSystem`; :func:`solver_form` is where it learns whether
the system has eq. (8)'s form, so that eq. (21)'s hierarchy and eq. (8)'s Floquet solver (which
use that form's sparsity) answer instead of the general ones.  The result names the choice
(``form``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from analytic._validate import ParameterError, check_choice, check_coefficients
from analytic.systems.family import SystemFamily, make_family
from analytic.systems.system import Harmonic, LinearSystem

__all__ = [
    "FORMS",
    "MATHIEU_S",
    "MathieuForm",
    "mathieu",
    "mathieu_family",
    "mathieu_form",
    "solver_form",
]

#: Q = th^2 + th th' + th'^2, the paper's quadratic form for eq. (8).
MATHIEU_S = ((1.0, 0.5), (0.5, 1.0))
#: ``auto``: eq. (8)'s solvers where the structure allows, the general ones otherwise;
#: ``general`` forces the general ones (the cross-checks between the two use it).
FORMS = ("auto", "general")
_NAMES = ("eta", "omega", "b", "Omega", "gamma")


@dataclass(frozen=True)
class MathieuForm:
    """Eq. (8)'s five coefficients of a system that has its form.

    Attributes
    ----------
    eta : float
        Damping [1/s].
    omega : float
        Natural circular frequency [rad/s].
    b : float
        Parametric depth (dimensionless).
    Omega : float
        The phase's mean frequency [rad/s].
    gamma : float
        The phase's noise intensity [1/sqrt(s)].
    """

    eta: float
    omega: float
    b: float
    Omega: float
    gamma: float

    @property
    def coefficients(self) -> tuple[float, float, float, float, float]:
        """``(eta, omega, b, Omega, gamma)``, eq. (8)'s order."""
        return (self.eta, self.omega, self.b, self.Omega, self.gamma)


def mathieu(
    eta: float = 0.005,
    omega: float = 0.5,
    b: float = 0.1,
    Omega: float = 1.0,
    gamma: float = 0.5,
    *,
    name: str = "damped Mathieu oscillator",
) -> LinearSystem:
    r"""Eq. (8) as a :class:`LinearSystem` (the module's equation), with
    :math:`S = \begin{pmatrix}1 & 1/2\\ 1/2 & 1\end{pmatrix}` so that
    :math:`Q = \theta^2 + \theta\dot\theta + \dot\theta^2`.

    The coefficients are checked with eq. (8)'s own ranges and kept, exactly, in
    ``parameters``; the defaults are those of ``sdesim/examples/systems/mathieu.toml``.

    Examples
    --------
    >>> s = mathieu(0.005, 0.5, 0.1, 1.0, 0.5)
    >>> s.harmonics[0].cos.tolist(), mathieu_form(s).coefficients
    ([[0.0, 0.0], [-0.025, 0.0]], (0.005, 0.5, 0.1, 1.0, 0.5))
    """
    e, w, bb, big, g = (float(x) for x in check_coefficients(eta, omega, b, Omega, gamma))
    w2 = w * w
    return LinearSystem(
        A0=np.array([[0.0, 1.0], [-w2, -e]]),
        harmonics=(Harmonic(1, np.array([[0.0, 0.0], [-w2 * bb, 0.0]])),),
        Omega=big,
        gamma=g,
        S=np.array(MATHIEU_S),
        name=name,
        parameters=dict(zip(_NAMES, (e, w, bb, big, g), strict=True)),
    )


def mathieu_family(
    eta: float = 0.005,
    omega: float = 0.5,
    b: float = 0.1,
    Omega: float = 1.0,
    gamma: float = 0.5,
) -> SystemFamily:
    """Eq. (8) over its five names (``eta, omega, b, Omega, gamma``, defaults as given): the
    family whose ``system(**values)`` is :func:`mathieu` at those values, and whose (omega, b)
    plane the charts hand to eq. (8)'s own chart solvers.

    Examples
    --------
    >>> f = mathieu_family()
    >>> f.system(b=0.2) == mathieu(b=0.2), f.parameter_names
    (True, ('Omega', 'gamma', 'eta', 'omega', 'b'))
    """
    e, w, bb, big, g = (float(x) for x in check_coefficients(eta, omega, b, Omega, gamma))
    return make_family(
        "damped Mathieu oscillator",
        {"Omega": big, "gamma": g, "eta": e, "omega": w, "b": bb},
        [["0", "1"], ["-omega * omega", "-eta"]],
        [{"k": 1, "cos": [["0", "0"], ["-omega * omega * b", "0"]]}],
        [list(row) for row in MATHIEU_S],
    )


def _same_matrices(a: LinearSystem, b: LinearSystem) -> bool:
    return np.array_equal(a.A0, b.A0) and a.harmonics == b.harmonics


def mathieu_form(system: LinearSystem) -> MathieuForm | None:
    """Eq. (8)'s coefficients if ``system`` has its form (n = 2, one harmonic k = 1 of cosine
    only, the pattern of the module's equation, eq. 8's ranges), else None.

    The coefficients are the system's own ``parameters`` where they rebuild its matrices bit
    for bit (a system from :func:`mathieu`), so eq. (8)'s numbers are those of the five
    numbers themselves; otherwise they are read from the matrices (omega = sqrt(-A0[1,0]) is
    exact for a squared float, b to an ulp).  S is not looked at: it does not change a rate.
    """
    if system.n != 2 or system.ks != (1,):
        return None
    A0, h = system.A0, system.harmonics[0]
    pattern = (
        A0[0, 0] == 0.0
        and A0[0, 1] == 1.0
        and A0[1, 0] < 0.0
        and h.cos[0, 0] == h.cos[0, 1] == h.cos[1, 1] == 0.0
        and not np.any(h.sin)
    )
    if not pattern:
        return None
    p = system.parameters
    if all(k in p for k in _NAMES[:3]):
        try:
            own = mathieu(p["eta"], p["omega"], p["b"], system.Omega, system.gamma)
        except ParameterError:
            own = None
        if own is not None and _same_matrices(own, system):
            return MathieuForm(p["eta"], p["omega"], p["b"], system.Omega, system.gamma)
    w2 = -float(A0[1, 0])
    coeffs = (-float(A0[1, 1]), float(np.sqrt(w2)), -float(h.cos[1, 0]) / w2)
    try:
        check_coefficients(*coeffs, system.Omega, system.gamma)
    except ParameterError:
        return None  # outside eq. (8)'s ranges: the general solvers take it
    return MathieuForm(*coeffs, system.Omega, system.gamma)


def solver_form(system: LinearSystem, form: str = "auto") -> MathieuForm | None:
    """The one choice of solvers: eq. (8)'s form where ``form`` is ``auto`` and the system
    has it (:func:`mathieu_form`), None (the general solvers) otherwise."""
    if not isinstance(system, LinearSystem):
        raise ParameterError("system must be a LinearSystem (analytic.systems)")
    if check_choice("form", form, FORMS) == "general":
        return None
    return mathieu_form(system)
