"""Any linear system with a randomly phased parametric term (docs/systems.md).

    x' = [A0 + sum_k (A_k cos k psi + B_k sin k psi)] x,   psi = Omega t + phi + gamma W(t)

* :class:`LinearSystem`, :class:`Harmonic` -- one system, validated;
* :class:`SystemFamily`, :func:`read_family`, :func:`make_family` -- systems over named
  parameters, from a system file (TOML; entries are arithmetic expressions);
* :func:`mathieu`, :func:`mathieu_family`, :func:`mathieu_form` -- eq. (8) as a system and as a
  family over its five names, and the test of structure that
  picks eq. (8)'s fast solvers (``analytic.growth_rate`` takes any of these systems);
* :func:`hierarchy_exponent`, :func:`moment_matrix`, :func:`expected_Q` -- the p-th moment
  hierarchy for even p (p = 2: second moments);
* :func:`floquet` -- the monodromy matrix's multipliers at gamma = 0;

The stability charts over any two parameters of a family are :mod:`analytic.chart`'s (they
call ``analytic.growth_rate``, the one entry, which sits above this package).
"""

from analytic.systems.family import SystemFamily, make_family, read_family
from analytic.systems.floquet import SystemFloquet, floquet
from analytic.systems.hierarchy import expected_Q, hierarchy_exponent, moment_matrix
from analytic.systems.mathieu import MathieuForm, mathieu, mathieu_family, mathieu_form
from analytic.systems.system import Harmonic, LinearSystem, SystemStack

__all__ = [
    "Harmonic",
    "MathieuForm",
    "LinearSystem",
    "SystemFamily",
    "SystemFloquet",
    "SystemStack",
    "expected_Q",
    "floquet",
    "make_family",
    "mathieu",
    "mathieu_family",
    "mathieu_form",
    "hierarchy_exponent",
    "moment_matrix",
    "read_family",
]
