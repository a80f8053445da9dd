"""Analytic half: mean-square stability of eq. (8) without simulation.

    th'' + eta th' + omega^2 [1 + b cos(Omega t + phi + gamma W(t))] th = 0        (eq. 8)

* :class:`SectionModel` -- the section model's coefficients from physical inputs (eqs. 7, 9);
* :func:`transition_curves` -- eq. (16); :func:`averaged_boundary` -- its gamma > 0 analogue;
* :func:`floquet_growth_rate` -- exact rate at gamma = 0;
* :func:`hierarchy_growth_rate`, :func:`hierarchy_matrix` -- the moment hierarchy, eq. (21);
* :func:`growth_rate` -- the one entry for any system's mean-square rate (a
  :class:`LinearSystem`, or eq. 8's five numbers): the solver chosen by structure and gamma;
* :func:`moment_lyapunov_exponent` -- Lambda(p) for even p, the p-th moment hierarchy;
* :func:`moment_lyapunov`, :func:`lyapunov_exponent`, :func:`stability_index` -- Lambda(p) for
  every real p, the almost-sure exponent Lambda'(0) and the stability index delta of any 2-D
  system (eq. 8 among them), from the angle-phase eigenproblem (docs/moments.md);
* :func:`critical_b`, :func:`b_min`, :func:`stability_chart` -- Figs. 2-6;
* :func:`read_modes`, :func:`assess_mode`, :func:`combined_critical_pedestrians`,
  :func:`stationary_response` -- a real bridge's modes with the walkers' own damping
  (docs/bridge.md).

* :mod:`analytic.systems` -- any linear system with a randomly phased parametric term:
  :class:`LinearSystem`, :func:`mathieu` (eq. 8 as one), :func:`read_family` (system files),
  :func:`moment_exponent`, :func:`system_floquet`, :func:`system_chart`,
  :func:`least_critical` (docs/systems.md).

``analytic`` never imports ``sdesim``.
"""

from analytic._validate import ParameterError
from analytic.bridge import (
    Assessment,
    Bridge,
    BridgeFile,
    CrowdMode,
    ModeAssessment,
    StationaryResponse,
    arup_critical_pedestrians,
    assess,
    assess_mode,
    combined_critical_pedestrians,
    comfort_class,
    effective_eta,
    read_bridge,
    read_bridge_file,
    read_modes,
    required_damping_ratio,
    stationary_response,
)
from analytic.chart import critical_curve, least_critical, system_chart
from analytic.chart_results import LeastCritical, SystemChart, SystemCurve
from analytic.mathieu_chart import (
    BMin,
    CriticalCurve,
    StabilityChart,
    b_min,
    critical_b,
    stability_chart,
)
from analytic.mathieu_floquet import FloquetResult, floquet_growth_rate, monodromy
from analytic.mathieu_hierarchy import (
    HierarchyResult,
    determinant_sign,
    hierarchy_growth_rate,
    hierarchy_matrix,
    moment_matrices,
    spectral_abscissa,
)
from analytic.model import SectionModel
from analytic.moments import moment_lyapunov_exponent, pth_moment_matrix
from analytic.perturbation import (
    TransitionCurves,
    averaged_b_min,
    averaged_boundary,
    averaged_growth_rate,
    transition_curves,
)
from analytic.rate import GrowthRate, growth_rate, moment_exponent
from analytic.systems import (
    Harmonic,
    LinearSystem,
    MathieuForm,
    SystemFamily,
    SystemFloquet,
    expected_Q,
    make_family,
    mathieu,
    mathieu_family,
    mathieu_form,
    read_family,
)
from analytic.systems import floquet as system_floquet
from analytic.systems.spectrum2d import lyapunov_exponent, moment_lyapunov, stability_index
from analytic.systems.spectrum2d_results import (
    AngularTruncation,
    LyapunovResult,
    MomentLyapunovResult,
    StabilityIndexResult,
)

__all__ = [
    "AngularTruncation",
    "LyapunovResult",
    "MomentLyapunovResult",
    "StabilityIndexResult",
    "lyapunov_exponent",
    "moment_lyapunov",
    "stability_index",
    "Harmonic",
    "LeastCritical",
    "LinearSystem",
    "SystemChart",
    "SystemCurve",
    "SystemFamily",
    "SystemFloquet",
    "critical_curve",
    "expected_Q",
    "least_critical",
    "make_family",
    "MathieuForm",
    "mathieu",
    "mathieu_family",
    "mathieu_form",
    "moment_exponent",
    "read_family",
    "system_chart",
    "system_floquet",
    "Assessment",
    "BMin",
    "Bridge",
    "BridgeFile",
    "CriticalCurve",
    "FloquetResult",
    "GrowthRate",
    "HierarchyResult",
    "ParameterError",
    "SectionModel",
    "StabilityChart",
    "TransitionCurves",
    "arup_critical_pedestrians",
    "assess",
    "averaged_b_min",
    "averaged_boundary",
    "averaged_growth_rate",
    "b_min",
    "critical_b",
    "determinant_sign",
    "floquet_growth_rate",
    "growth_rate",
    "hierarchy_growth_rate",
    "hierarchy_matrix",
    "moment_lyapunov_exponent",
    "pth_moment_matrix",
    "moment_matrices",
    "monodromy",
    "read_bridge",
    "read_bridge_file",
    "read_modes",
    "CrowdMode",
    "ModeAssessment",
    "StationaryResponse",
    "assess_mode",
    "combined_critical_pedestrians",
    "comfort_class",
    "effective_eta",
    "required_damping_ratio",
    "stationary_response",
    "spectral_abscissa",
    "stability_chart",
    "transition_curves",
]
