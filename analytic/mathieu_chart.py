"""Stability charts on the (omega, b) plane and the least critical depth b_min (Figs. 2-6).

The transition curve is found by root-finding in b at each omega, not read off a shaded grid: a
scan in b brackets the first loss of stability and bisection narrows it, on the sign of the
hierarchy's determinant for gamma > 0 (:func:`analytic.mathieu_hierarchy.determinant_sign`; the ends
confirmed with full eigenvalues) and on the Floquet rate at gamma = 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._blas import single_blas_thread
from analytic._roots import first_unstable, illinois, refine_minimum
from analytic._validate import (
    MAX_DEPTH,
    ParameterError,
    check_coefficients,
    check_int,
    check_interval,
    check_positive,
)
from analytic.mathieu_floquet import floquet_growth_rate
from analytic.mathieu_hierarchy import (
    DEFAULT_TRUNCATION,
    block_slogdet,
    determinant_sign,
    hierarchy_growth_rate,
    spectral_abscissa,
)
from analytic.perturbation import averaged_boundary, transition_curves
from analytic.rate import choose_method


@dataclass(frozen=True)
class CriticalCurve:
    """The lowest depth b at which eq. (8) loses mean-square stability, as a function of omega.

    Attributes
    ----------
    omega : ndarray, shape (n,)
        Natural frequencies [rad/s].
    b_crit : ndarray, shape (n,)
        Least unstable b in the window at each omega; NaN where the window holds no instability
        (see ``found``).
    found : ndarray of bool, shape (n,)
    confirmed : ndarray of bool, shape (n,)
        The full eigen-solve agrees: stable just below ``b_crit`` and unstable just above.
    method : str
        ``"hierarchy"`` or ``"floquet"``.
    b_range : tuple of float
    truncation : int
    """

    omega: np.ndarray
    b_crit: np.ndarray
    found: np.ndarray
    confirmed: np.ndarray
    method: str
    b_range: tuple[float, float]
    truncation: int

    def as_dict(self) -> dict[str, Any]:
        """The curve as JSON-ready lists (``b_crit`` null where nothing was found)."""
        return {
            "omega": self.omega.tolist(),
            "b_crit": [
                float(b) if f else None for b, f in zip(self.b_crit, self.found, strict=True)
            ],
            "found": self.found.tolist(),
            "confirmed": self.confirmed.tolist(),
            "method": self.method,
            "b_range": list(self.b_range),
            "truncation": self.truncation,
        }

    def format(self) -> str:
        """How much of the curve was found and confirmed, in words."""
        n, found = len(self.omega), int(self.found.sum())
        confirmed = int(self.confirmed[self.found].sum())
        return (
            f"transition curve ({self.method}, truncation {self.truncation}): found at {found} "
            f"of {n} omegas in [{self.omega[0]:g}, {self.omega[-1]:g}], {confirmed} confirmed "
            "by the full eigen-solve"
        )


def _scalars(
    eta: Any, omega: Any, Omega: Any, gamma: Any, omega_name: str = "omega"
) -> tuple[float, float, float]:
    """``(eta, Omega, gamma)`` as floats, checked with :func:`check_coefficients` against the
    omegas the chart will use (their largest sets the upper ratio bound)."""
    try:
        e, _, _, big, g = check_coefficients(eta, np.max(omega), 0.0, Omega, gamma)
    except ParameterError as exc:
        text = str(exc)
        if text.startswith("omega = "):
            text = omega_name + text[len("omega") :]
        raise ParameterError(text) from None
    return float(e), float(big), float(g)


def _omega_grid(omega_range: tuple[float, float], n: int) -> np.ndarray:
    lo, hi = omega_range
    # omega = 0 is a free particle (Lambda = 0 exactly): start just inside the window.
    if lo == 0.0:
        lo = 1e-3 * hi
    return np.linspace(lo, hi, n)


def _unstable_probe(method, eta, omega, b, Omega, gamma, truncation):
    """Vectorised instability indicator that flips where stability is lost."""
    if method == "floquet":
        return floquet_growth_rate(eta, omega, b, Omega).growth_rate > 0.0
    # The sign at b = 0 (all modes damped) is the stable reference at each omega.
    ref = determinant_sign(eta, omega, 0.0, Omega, gamma, truncation)
    return determinant_sign(eta, omega, b, Omega, gamma, truncation) != ref


def _signed_probe(method, eta, omega, b, Omega, gamma, truncation, ref_logdet=None):
    """A continuous function of b that changes sign where stability is lost (for regula falsi).

    Floquet: the rate itself.  Hierarchy: det(M(b)) scaled by |det| at the bracket's start, so
    that the values stay in range; det is a polynomial in b, smooth through its root.
    """
    if method == "floquet":
        return floquet_growth_rate(eta, omega, b, Omega).growth_rate, None
    s, ld = block_slogdet(eta, omega, b, Omega, gamma, truncation)
    s0 = determinant_sign(eta, omega, 0.0, Omega, gamma, truncation)
    if ref_logdet is None:
        ref_logdet = ld
    # stable side (same sign as at b = 0) negative, unstable side positive
    return -s * s0 * np.exp(np.clip(ld - ref_logdet, -700.0, 700.0)), ref_logdet


def _illinois(method, eta, w, Omega, gamma, truncation, lo, hi, todo, xtol):
    """:func:`analytic._roots.illinois` on the brackets [lo, hi] (stable at lo, unstable at hi)
    with eq. (8)'s signed probe, scaled by |det| at the brackets' stable ends."""
    if not todo.any():
        return lo.copy(), hi.copy()
    idx = np.flatnonzero(todo)
    fa, ref = _signed_probe(method, eta, w[idx], lo[idx], Omega, gamma, truncation)

    def f(b: np.ndarray) -> np.ndarray:
        return _signed_probe(method, eta, w[idx], b, Omega, gamma, truncation, ref)[0]

    return illinois(f, lo, hi, todo, xtol, fa=fa)


def _rate(method, eta, omega, b, Omega, gamma, truncation):
    if method == "floquet":
        return floquet_growth_rate(eta, omega, b, Omega).growth_rate
    return spectral_abscissa(eta, omega, b, Omega, gamma, truncation)


@single_blas_thread
def critical_b(
    eta: float,
    omega,
    Omega: float,
    gamma: float,
    *,
    b_range=(0.0, 1.0),
    method: str = "auto",
    truncation: int = DEFAULT_TRUNCATION,
    n_scan: int = 41,
    xtol: float = 1e-6,
    confirm: bool = True,
) -> CriticalCurve:
    r"""Transition curve b_crit(omega): the least b in ``b_range`` with :math:`\Lambda > 0`.

    Parameters
    ----------
    eta : float
        Damping [1/s], >= 0.
    omega : float or array_like, shape (n,)
        Natural frequencies [rad/s], > 0.
    Omega : float
        Crowd frequency [rad/s], > 0.
    gamma : float
        Phase-noise intensity, >= 0.
    b_range : (float, float)
        Window of depths searched, within [0, inf).
    method : {"auto", "hierarchy", "floquet"}
    n_scan : int
        Points of the bracketing scan in b; an instability thinner than
        ``(b_range[1] - b_range[0]) / (n_scan - 1)`` in b can be missed.
    xtol : float
        Width of the final bracket in b.
    confirm : bool
        Confirm each bracket with full eigen-solves at both ends (``confirmed``); without it,
        ``confirmed`` is all False.

    Returns
    -------
    CriticalCurve

    Examples
    --------
    >>> c = critical_b(0.005, [0.5], 1.0, 0.0)
    >>> round(float(c.b_crit[0]), 4)                  # the tip 4 eta / Omega of eq. (16)
    0.02
    """
    w = np.atleast_1d(np.asarray(check_positive("omega", omega), dtype=float))
    eta, Omega, gamma = _scalars(eta, w, Omega, gamma)
    blo, bhi = check_interval("b_range", *b_range, within=(0.0, MAX_DEPTH))
    n_scan = check_int("n_scan", n_scan, lo=3)
    method = choose_method(gamma, method)
    if method not in ("hierarchy", "floquet"):
        raise ParameterError(
            f"method = {method!r} is not allowed here: must be auto, hierarchy or floquet"
        )
    if method == "floquet" and gamma != 0.0:
        raise ParameterError("gamma must be 0 for method 'floquet'")

    bs = np.linspace(blo, bhi, n_scan)
    W, Bs = np.meshgrid(w, bs, indexing="ij")
    flags = _unstable_probe(method, eta, W, Bs, Omega, gamma, truncation)
    found, lo, hi, at_floor, todo = first_unstable(flags, bs)
    lo, hi = _illinois(method, eta, w, Omega, gamma, truncation, lo, hi, todo, xtol)
    b_crit = np.where(found, np.where(at_floor, blo, hi), np.nan)
    confirmed = np.zeros_like(found)
    if confirm and todo.any():
        r_lo = _rate(method, eta, w[todo], lo[todo], Omega, gamma, truncation)
        r_hi = _rate(method, eta, w[todo], hi[todo], Omega, gamma, truncation)
        # The two ends are xtol apart, so the rate there is within |dLambda/db| xtol of zero.
        slack = 1e-9
        confirmed[todo] = (r_lo <= slack) & (r_hi >= -slack)
    confirmed |= at_floor & confirm
    return CriticalCurve(
        omega=w,
        b_crit=b_crit,
        found=found,
        confirmed=confirmed,
        method=method,
        b_range=(blo, bhi),
        truncation=truncation,
    )


@dataclass(frozen=True)
class BMin:
    """The least critical depth on a chart window and where it sits.

    Attributes
    ----------
    b_min : float or None
        Least b on the transition curves in the window (None: no instability in the window).
    omega_at : float or None
        The natural frequency where it is reached [rad/s].
    at_edge : bool
        The minimum sits on the window's edge in omega (not at a tongue's bottom).
    converged : bool
        The hierarchy at (omega_at, b_min) agrees with a larger truncation (always True for
        Floquet).
    method : str
    curve : CriticalCurve
        The scanned curve the minimum was refined from.
    """

    b_min: float | None
    omega_at: float | None
    at_edge: bool
    converged: bool
    method: str
    curve: CriticalCurve

    def as_dict(self) -> dict:
        return {
            "b_min": self.b_min,
            "omega_at": self.omega_at,
            "at_edge": self.at_edge,
            "converged": self.converged,
            "method": self.method,
            "omega_range": [float(self.curve.omega[0]), float(self.curve.omega[-1])],
            "b_range": list(self.curve.b_range),
        }

    def format(self) -> str:
        """Where the least critical depth sits, in words (``sdesim bmin``)."""
        if self.b_min is None:
            lo, hi = float(self.curve.omega[0]), float(self.curve.omega[-1])
            return (
                f"no instability for b <= {self.curve.b_range[1]:g} and omega in "
                f"[{lo:g}, {hi:g}] (method {self.method})"
            )
        where = "at the window's edge" if self.at_edge else "inside the window"
        return (
            f"b_min = {self.b_min:.6g} at omega = {self.omega_at:.6g} ({where}; method "
            f"{self.method}, converged {self.converged})"
        )


@single_blas_thread
def b_min(
    eta: float,
    Omega: float,
    gamma: float,
    *,
    omega_range=(0.0, 2.0),
    b_range=(0.0, 1.0),
    method: str = "auto",
    truncation: int = DEFAULT_TRUNCATION,
    n_omega: int = 161,
    curve: CriticalCurve | None = None,
) -> BMin:
    """Least critical depth b_min over a window of omega (Fig. 6), located by minimisation.

    The transition curve is scanned on ``n_omega`` frequencies, then the minimum is refined by
    a bounded scalar minimisation of b_crit(omega) between the neighbours of the best sample.
    A minimum on the first or last sample is reported with ``at_edge=True`` (for large gamma the
    least b sits at the window's end omega = 2, not in the tongue near Omega/2).

    Examples
    --------
    >>> r = b_min(0.005, 1.0, 0.0, omega_range=(0.3, 0.7), n_omega=41)
    >>> round(r.b_min, 4), round(r.omega_at, 3), r.at_edge
    (0.02, 0.5, False)
    """
    w_range = check_interval("omega_range", *omega_range, within=(0.0, np.inf))
    eta, Omega, gamma = _scalars(eta, w_range[1], Omega, gamma, "omega_range[1]")
    n_omega = check_int("n_omega", n_omega, lo=3)
    if curve is None:
        # the scan only has to find the neighbourhood of the minimum; the minimum itself is
        # checked below with the full, convergence-checked growth rate
        curve = critical_b(
            eta,
            _omega_grid(w_range, n_omega),
            Omega,
            gamma,
            b_range=b_range,
            method=method,
            truncation=truncation,
            confirm=False,
        )
    if not curve.found.any():
        return BMin(None, None, False, True, curve.method, curve)
    vals = np.where(curve.found, curve.b_crit, np.inf)
    w = curve.omega

    def f(x: float) -> float:
        c = critical_b(
            eta,
            [x],
            Omega,
            gamma,
            b_range=curve.b_range,
            method=curve.method,
            truncation=curve.truncation,
            xtol=1e-9,
            confirm=False,
        )
        return float(c.b_crit[0]) if c.found[0] else float(curve.b_range[1]) * 2

    best_w, best_b, at_edge = refine_minimum(w, vals, f, 1e-6 * max(1.0, w[-1]))
    return BMin(
        best_b,
        best_w,
        at_edge,
        _converged(eta, best_w, best_b, Omega, gamma, curve),
        curve.method,
        curve,
    )


def _converged(eta, w, b, Omega, gamma, curve: CriticalCurve) -> bool:
    """The minimum is a true boundary point: the checked growth rate changes sign across it."""
    if curve.method == "floquet":
        lo = floquet_growth_rate(eta, w, b * (1 - 1e-5), Omega).growth_rate
        hi = floquet_growth_rate(eta, w, b * (1 + 1e-5), Omega).growth_rate
        return bool(lo < 0 < hi)
    r = hierarchy_growth_rate(
        eta, float(w), float(b), Omega, gamma, curve.truncation, adaptive=False
    )
    return bool(r.converged and abs(r.growth_rate) < 1e-6)


@dataclass(frozen=True)
class StabilityChart:
    """A mean-square stability chart on the (omega, b) plane.

    Attributes
    ----------
    eta, Omega, gamma : float
    curve : CriticalCurve
        The transition curve found by root-finding in b.
    bmin : BMin
    grid_omega : ndarray, shape (n,)
    grid_b : ndarray, shape (m,)
    unstable : ndarray of bool, shape (n, m)
        Shading: from the growth rate's sign when ``rates`` is computed, else from the parity
        of the hierarchy's real eigenvalues (determinant sign), which equals it wherever at most
        one real eigenvalue is positive.
    rates : ndarray or None, shape (n, m)
        Growth rate on the grid, when asked for.
    eq16 : TransitionCurves
        The perturbation curves of eq. (16) (exact for gamma = 0, small b).
    averaged_b : ndarray, shape (n,)
        The averaging boundary of docs/hierarchy.md on ``grid_omega`` (asymptotic).
    """

    eta: float
    Omega: float
    gamma: float
    curve: CriticalCurve
    bmin: BMin
    grid_omega: np.ndarray
    grid_b: np.ndarray
    unstable: np.ndarray
    rates: np.ndarray | None
    eq16: object
    averaged_b: np.ndarray

    def as_dict(self) -> dict[str, Any]:
        """b_min and how much of the window the curve and the shading cover (``sdesim chart``)."""
        found = self.curve.found
        return {
            **self.bmin.as_dict(),
            "curve_points": int(found.sum()),
            "confirmed_fraction": (
                float(np.mean(self.curve.confirmed[found])) if found.any() else None
            ),
            "unstable_fraction": float(np.mean(self.unstable)),
        }

    def format(self) -> str:
        """The chart's b_min, in words."""
        head = f"chart at eta = {self.eta:g}, Omega = {self.Omega:g}, gamma = {self.gamma:g}"
        if self.bmin.b_min is None:
            return f"{head}: no instability in the window"
        edge = " (window edge)" if self.bmin.at_edge else ""
        return f"{head}\nb_min = {self.bmin.b_min:.6g} at omega = {self.bmin.omega_at:.6g}{edge}"


@single_blas_thread
def stability_chart(
    eta: float,
    Omega: float,
    gamma: float,
    *,
    omega_range=(0.0, 2.0),
    b_range=(0.0, 1.0),
    n_omega: int = 161,
    grid: tuple[int, int] = (101, 51),
    rates: bool = False,
    method: str = "auto",
    truncation: int = DEFAULT_TRUNCATION,
) -> StabilityChart:
    """Mean-square stability chart of eq. (8) on the (omega, b) plane (Figs. 2-5).

    Parameters
    ----------
    eta, Omega, gamma : float
        Damping [1/s], crowd frequency [rad/s], phase noise.
    omega_range, b_range : (float, float)
        The window; the paper's is omega in [0, 2], b in [0, 1].
    n_omega : int
        Frequencies on which the transition curve is found by root-finding.
    grid : (int, int)
        Shading grid (omega points, b points).
    rates : bool
        Compute the growth rate on the grid (full eigen-solves; slower) and shade by its sign.

    Returns
    -------
    StabilityChart
    """
    w_range = check_interval("omega_range", *omega_range, within=(0.0, np.inf))
    eta, Omega, gamma = _scalars(eta, w_range[1], Omega, gamma, "omega_range[1]")
    b_rng = check_interval("b_range", *b_range, within=(0.0, MAX_DEPTH))
    gw = check_int("grid[0]", grid[0], lo=2)
    gb = check_int("grid[1]", grid[1], lo=2)
    method = choose_method(gamma, method)
    curve = critical_b(
        eta,
        _omega_grid(w_range, n_omega),
        Omega,
        gamma,
        b_range=b_rng,
        method=method,
        truncation=truncation,
    )
    bm = b_min(eta, Omega, gamma, curve=curve)
    grid_w = _omega_grid(w_range, gw)
    grid_b = np.linspace(*b_rng, gb)
    W, Bs = np.meshgrid(grid_w, grid_b, indexing="ij")
    rate_grid = None
    if rates:
        rate_grid = _rate(method, eta, W, Bs, Omega, gamma, truncation)
        unstable = rate_grid > 0
    else:
        unstable = _unstable_probe(method, eta, W, Bs, Omega, gamma, truncation)
    eq16 = transition_curves(eta, grid_b, Omega)
    avg = averaged_boundary(eta, grid_w, Omega, gamma)
    return StabilityChart(
        eta, Omega, gamma, curve, bm, grid_w, grid_b, unstable, rate_grid, eq16, avg
    )
