"""The one entry for the mean-square growth rate of any system of the class, eq. (8) among
them: the solver chosen by the system's structure (:func:`analytic.systems.mathieu.solver_form`)
and by gamma (Floquet at gamma = 0, the moment hierarchy otherwise)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from analytic._blas import single_blas_thread
from analytic._validate import ParameterError, check_choice, check_coefficients, check_int
from analytic.mathieu_floquet import floquet_growth_rate
from analytic.mathieu_hierarchy import (
    DEFAULT_TRUNCATION,
    MAX_TRUNCATION,
    HierarchyResult,
    hierarchy_growth_rate,
)
from analytic.moments import moment_lyapunov_exponent
from analytic.perturbation import averaged_growth_rate
from analytic.systems.floquet import FLOQUET_ATOL, floquet
from analytic.systems.hierarchy import hierarchy_exponent
from analytic.systems.mathieu import solver_form
from analytic.systems.system import LinearSystem

__all__ = ["METHODS", "GrowthRate", "growth_rate", "moment_exponent"]

METHODS = ("auto", "hierarchy", "floquet", "averaged")


@dataclass(frozen=True)
class GrowthRate:
    """Mean-square growth rate and how it was obtained.

    Attributes
    ----------
    growth_rate : float or ndarray
        Lambda = lim (1/t) log E[x^T S x] [1/s] (for eq. 8, S gives Q = th^2 + th th' + th'^2).
    stable : bool or ndarray
        ``growth_rate < 0`` (mean-square asymptotic stability, eq. 18).
    method : str
        ``"floquet"``, ``"hierarchy"`` or ``"averaged"`` (the method actually used).
    truncation : int or None
        Hierarchy truncation used (largest over an array), None for other methods.
    converged : bool or ndarray
        Hierarchy: agreed with a larger truncation and no edge mode; Floquet: agreed with
        doubled RK4 steps to ``FLOQUET_ATOL``; averaging: always False (asymptotic).
    details : tuple
        The per-point result objects (:class:`~analytic.mathieu_hierarchy.HierarchyResult`, ...).
    note : str or None
        What was done, in words (one point).
    system : LinearSystem or None
        The system asked about; None where eq. (8)'s coefficients were given as numbers.
    form : str
        ``"mathieu"`` (eq. 8's solvers: eq. 21's hierarchy, eq. 8's Floquet) or ``"general"``.
    """

    growth_rate: Any
    stable: Any
    method: str
    truncation: int | None
    converged: Any
    details: tuple = field(default=(), repr=False)
    note: str | None = None
    system: LinearSystem | None = field(default=None, repr=False)
    form: str = "mathieu"

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready summary (scalars as floats, arrays as lists); a system's name, dimension
        and parameter values, and the solvers' ``form``, where a system was given."""

        def conv(x):
            return x.tolist() if isinstance(x, np.ndarray) else x

        out = {
            "growth_rate": conv(self.growth_rate),
            "stable": conv(self.stable),
            "method": self.method,
            "truncation": self.truncation,
            "converged": conv(self.converged),
        }
        if self.note is not None:
            out["note"] = self.note
        if self.system is not None:
            out["system"] = self.system.as_dict()
            out["form"] = self.form
        return out

    def format(self) -> str:
        """The verdict in words (``sdesim rate``), and what the solver checked."""
        if self.system is not None:
            verdict = "stable" if self.stable else "UNSTABLE"
            how = self.method + (f", truncation {self.truncation}" if self.truncation else "")
            return (
                f"{self.system.name}: growth rate {self.growth_rate:+.6g} 1/s ({verdict}; {how}; "
                f"{self.note})"
            )
        if isinstance(self.growth_rate, np.ndarray):
            rates = np.array2string(self.growth_rate, precision=6, separator=", ")
            head = f"growth rates {rates} 1/s (method {self.method}, truncation {self.truncation})"
        else:
            verdict = "stable" if self.stable else "UNSTABLE"
            head = (
                f"growth rate {self.growth_rate:+.6g} 1/s: mean-square {verdict} "
                f"(method {self.method}, truncation {self.truncation}, converged {self.converged})"
            )
        return head if self.note is None else f"{head}\n  {self.note}"


def choose_method(gamma: Any, method: str = "auto") -> str:
    """``auto`` means Floquet at gamma = 0 (exact) and the hierarchy otherwise; ``floquet``
    needs gamma = 0 (every value, for arrays)."""
    method = check_choice("method", method, METHODS)
    g = np.asarray(gamma)
    if method == "auto":
        if np.all(g == 0):
            return "floquet"
        if np.all(g > 0):
            return "hierarchy"
        raise ParameterError(
            "gamma mixes zero and positive values: with method 'auto' "
            "it must be all 0 or all > 0; call per group or name the method"
        )
    if method == "floquet" and np.any(g != 0):
        raise ParameterError(
            f"gamma = {float(np.max(g)):g}: method 'floquet' needs gamma = 0 (a periodic "
            "phase); use 'hierarchy' or 'auto'"
        )
    return method


def _floquet_note(coarse_steps: int, fine_steps: int, diff: float, ok: bool) -> str:
    return f"RK4 with {coarse_steps} vs {fine_steps} steps a period: difference {diff:.2g}; " + (
        "converged" if ok else "NOT converged: treat the verdict with caution"
    )


def _mathieu_rates(
    arrs: list[np.ndarray], method: str, truncation: int, *, floquet_note: bool = False
) -> GrowthRate:
    """Eq. (8)'s solvers over checked coefficient arrays of one shape (``method`` chosen);
    ``floquet_note``: say in words what Floquet checked (a system's result does; eq. 8's
    spelling has kept its JSON without it)."""
    shape = arrs[0].shape
    flat = [a.reshape(-1) for a in arrs]
    note = None
    if method == "floquet":
        coarse = floquet_growth_rate(*flat[:4])
        fine = floquet_growth_rate(*flat[:4], steps=2 * coarse.steps)
        rate = fine.growth_rate
        diff = np.abs(rate - coarse.growth_rate)
        conv = diff <= FLOQUET_ATOL
        if shape == () and floquet_note:
            note = _floquet_note(coarse.steps, fine.steps, float(diff[0]), bool(conv[0]))
        details: tuple = (fine,)
        trunc = None
    elif method == "averaged":
        rate = np.array([averaged_growth_rate(*p) for p in zip(*flat, strict=True)])
        conv = np.zeros(rate.shape, dtype=bool)
        details, trunc = (), None
    else:
        res = tuple(
            hierarchy_growth_rate(e, w, bb, om, gg, truncation=truncation)
            for e, w, bb, om, gg in zip(*flat, strict=True)
        )
        rate = np.array([r.growth_rate for r in res])
        conv = np.array([r.converged for r in res])
        details, trunc = res, max(r.truncation for r in res)
        note = res[0].note if len(res) == 1 else None
    rate = rate.reshape(shape)
    conv = conv.reshape(shape)
    if shape == ():
        return GrowthRate(float(rate), bool(rate < 0), method, trunc, bool(conv), details, note)
    return GrowthRate(rate, rate < 0, method, trunc, conv, details)


def _general_rate(system: LinearSystem, method: str, truncation: int) -> GrowthRate:
    """The general solvers: Floquet of the RK4 monodromy at gamma = 0, the second-moment
    hierarchy of any n otherwise."""
    if method == "averaged":
        raise ParameterError(
            "method = 'averaged' is eq. (8)'s first-order averaging: this system does not "
            "have eq. (8)'s form; use 'auto', 'hierarchy' or 'floquet'"
        )
    if method == "floquet":
        coarse = floquet(system)
        fine = floquet(system, steps=2 * coarse.steps)
        diff = abs(fine.growth_rate - coarse.growth_rate)
        ok = bool(diff <= FLOQUET_ATOL)
        note = _floquet_note(coarse.steps, fine.steps, diff, ok)
        rate = fine.growth_rate
        return GrowthRate(rate, rate < 0, "floquet", None, ok, (fine,), note, system, "general")
    r = hierarchy_exponent(system, 2, truncation)
    return GrowthRate(
        r.growth_rate,
        r.stable,
        "hierarchy",
        r.truncation,
        r.converged,
        (r,),
        r.note,
        system,
        "general",
    )


@single_blas_thread
def growth_rate(
    system: Any = None,
    omega: Any = None,
    b: Any = None,
    Omega: Any = None,
    gamma: Any = None,
    *,
    eta: Any = None,
    method: str = "auto",
    truncation: int = DEFAULT_TRUNCATION,
    form: str = "auto",
) -> GrowthRate:
    r"""Mean-square growth rate of a system :math:`\dot x = A(\psi)x`,
    :math:`\Lambda = \lim_{t\to\infty} t^{-1}\log E[x^T S x]`; stable iff :math:`\Lambda < 0`.

    ``growth_rate(system)`` takes a :class:`LinearSystem`; ``growth_rate(eta, omega, b, Omega,
    gamma)`` is eq. (8)'s spelling, :math:`\ddot\theta + \eta\dot\theta + \omega^2[1 +
    b\cos(\Omega t + \phi + \gamma W_t)]\theta = 0`, over numbers or arrays of one broadcast
    shape (the same solvers as ``growth_rate(mathieu(...))``, without building the systems).

    Parameters
    ----------
    system : LinearSystem, or eta (float or array_like)
        The system; or eq. (8)'s damping eta [1/s], >= 0 (also as ``eta=``).
    omega, b, Omega, gamma : float or array_like
        Eq. (8)'s natural frequency [rad/s] > 0, depth >= 0, the phase's frequency [rad/s] > 0
        and noise intensity [1/sqrt(s)] >= 0; only with eq. (8)'s spelling.  With arrays,
        ``method="auto"`` needs gamma all zero or all positive.
    method : {"auto", "hierarchy", "floquet", "averaged"}
        ``auto``: Floquet at gamma = 0 (exact), else the second-moment hierarchy (checked for
        convergence and edge modes).  ``floquet`` requires gamma = 0.  ``averaged``: eq. (8)'s
        first-order averaging, an asymptotic formula for omega near Omega/2.
    truncation : int
        Starting hierarchy truncation (default 15, as in the paper; raised until converged).
    form : {"auto", "general"}
        ``auto``: eq. (8)'s solvers (eq. 21's hierarchy, eq. 8's Floquet) where the system has
        eq. (8)'s form (:func:`~analytic.systems.mathieu.solver_form`); ``general`` forces the
        general ones (cross-checks).

    Returns
    -------
    GrowthRate
        Scalar fields for one point, arrays of the broadcast shape for eq. (8)'s arrays.

    Examples
    --------
    >>> r = growth_rate(0.005, 0.5, 0.1, 1.0, 0.5)       # docs/hierarchy.md: -0.000171
    >>> round(r.growth_rate, 6), r.stable, r.method
    (-0.000171, True, 'hierarchy')
    >>> from analytic.systems import mathieu
    >>> growth_rate(mathieu(0.005, 0.5, 0.1, 1.0, 0.5)).growth_rate == r.growth_rate
    True
    >>> growth_rate(mathieu(gamma=0.0), form="general").method
    'floquet'
    """
    truncation = check_int("truncation", truncation, lo=1, hi=MAX_TRUNCATION)
    check_choice("method", method, METHODS)
    if isinstance(system, LinearSystem):
        if any(v is not None for v in (omega, b, Omega, gamma, eta)):
            raise ParameterError("give a LinearSystem or eq. (8)'s five coefficients, not both")
        method = choose_method(system.gamma, method)
        eq8 = solver_form(system, form)
        if eq8 is None:
            return _general_rate(system, method, truncation)
        arrs = [np.asarray(x, dtype=float) for x in eq8.coefficients]
        rates = _mathieu_rates(arrs, method, truncation, floquet_note=True)
        return replace(rates, system=system)
    if eta is not None and system is not None:
        raise ParameterError("eta is given twice (first argument and eta=)")
    eta = system if eta is None else eta
    if any(v is None for v in (eta, omega, b, Omega, gamma)):
        raise ParameterError(
            "system must be a LinearSystem, or eq. (8)'s eta, omega, b, Omega and gamma must "
            "all be given"
        )
    arrs = check_coefficients(eta, omega, b, Omega, gamma)
    return _mathieu_rates(arrs, choose_method(arrs[4], method), truncation)


@single_blas_thread
def moment_exponent(
    system: LinearSystem,
    p: int = 2,
    truncation: int = DEFAULT_TRUNCATION,
    *,
    adaptive: bool = True,
    max_truncation: int = 120,
    form: str = "auto",
) -> HierarchyResult:
    r"""The p-th moment Lyapunov exponent :math:`\Lambda(p) = \lim_t t^{-1}\log E[Q^{p/2}]` of
    a system, even p, from the p-th moment hierarchy (real top eigenvalue, no edge mode,
    converged in the truncation); p = 2 is the mean-square rate of :math:`E[Q]`.

    Eq. (8)'s form (``form="auto"``) is solved by eq. (8)'s banded p-th moment hierarchy
    (:func:`analytic.moments.moment_lyapunov_exponent`), any other system by the general one
    (:func:`analytic.systems.hierarchy.hierarchy_exponent`); ``form="general"`` forces the
    general one.

    Parameters
    ----------
    system : LinearSystem
    p : int
        Even moment degree, 2..``MAX_MOMENT``.
    truncation : int
        Starting truncation N in the Fourier order of psi.
    adaptive : bool
        Double N until converged (up to ``max_truncation``).
    max_truncation : int
    form : {"auto", "general"}

    Returns
    -------
    HierarchyResult
        ``growth_rate`` :math:`\Lambda(p)` [1/s].

    Examples
    --------
    >>> from analytic.systems import mathieu
    >>> r = moment_exponent(mathieu(0.005, 0.5, 0.1, 1.0, 0.5), 4)   # eq. 8's hierarchy
    >>> g = moment_exponent(mathieu(0.005, 0.5, 0.1, 1.0, 0.5), 4, form="general")
    >>> round(r.growth_rate, 6), abs(r.growth_rate - g.growth_rate) < 1e-10
    (0.003688, True)
    """
    eq8 = solver_form(system, form)
    if eq8 is None:
        return hierarchy_exponent(
            system, p, truncation, adaptive=adaptive, max_truncation=max_truncation
        )
    return moment_lyapunov_exponent(
        *eq8.coefficients, p, truncation, adaptive=adaptive, max_truncation=max_truncation
    )
