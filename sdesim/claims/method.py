"""Judges of the paper's claims about its equations and its method: eq. (7)'s eps3, eq. (16)'s
precision, eq. (17)'s missing secondary resonance, and the hierarchy's truncation n = 15."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sdesim.claims.contract import (
    check,
    count,
    first,
    floats,
    not_judged,
    number,
    numbers,
    rising,
    same_size,
)
from sdesim.claims.verdict import EQ7, EQ16, FAILS, HIERARCHY, HOLDS, PART, Claim

#: eps1 and eps3 "agree" to this relative difference: both come from the same closed-form
#: coefficients in float64 (rounding about 1e-16), so any larger gap is a different formula.
ERRATUM_RTOL = 1e-9
#: Eq. (16)'s error "grows with b" unless it falls by more than this from one depth to the
#: next.  The errors are shares of a tongue's width whose four edges are root-found to 1e-10
#: in omega (``measures._eq16_precision``), so each share is known to about 4e-10 / 0.012 (the
#: narrowest tongue measured, b = 0.05), 3e-8; 1e-6 is 30 times that and a hundredth of the
#: report's printed resolution (0.01 % = 1e-4).
GROWTH_TOL = 1e-6
#: eq. (16)'s error is "small enough" below this share of the tongue's width (see
#: :func:`eq16_precision` for the reason).
EQ16_LIMIT = 0.05


def eps3_erratum(eps1: float, eps3: float, source: str) -> Claim:
    """Eq. (7) prints eps3 with the expression of eps1.  ``eps1`` is eq. (7)'s eps1 and
    ``eps3`` the forcing amplitude derived by dividing eq. (5) by J, for one bridge; the
    printed formula holds only if they agree to :data:`ERRATUM_RTOL`.  Not judged unless
    both are positive numbers (eps1 = omega^2 and eps3, a forcing amplitude, are; a ratio
    needs eps3 != 0)."""
    claim = "eq. (7): eps3 has the same expression as eps1."
    why = first(
        number("eps1", eps1, low=0.0, strict=True), number("eps3", eps3, low=0.0, strict=True)
    )
    if why:
        return not_judged(claim, why, EQ7)
    ratio = eps1 / eps3
    same = abs(ratio - 1.0) <= ERRATUM_RTOL
    return Claim(
        claim,
        HOLDS if same else FAILS,
        f"For {source}, eq. (7)'s expression gives {eps1:.4g} rad/s^2 and eq. (5) divided by J "
        f"gives {eps3:.4g} rad/s^2 (ratio {ratio:.4g}).",
        "" if same else " (erratum): eps3 = lambda alpha g m_p L1 sin(theta0) / J, from eq. (5)",
        EQ7,
    )


def eq16_precision(b: Sequence[float], error: Sequence[float], limit: float = EQ16_LIMIT) -> Claim:
    """'Eq. (16) is precise enough for small b': ``error[i]`` is the larger error of eq. (16)'s
    two tongue edges in omega against Floquet's, as a share of the tongue's width, at depth
    ``b[i]`` (rising).  Holds when the error for b <= 0.1 is below ``limit`` and grows with b
    (never falls by more than :data:`GROWTH_TOL`: it vanishes as b -> 0 for a first-order
    theory).

    ``limit`` = 5 % (:data:`EQ16_LIMIT`): at b = 0.1 the principal tongue is 0.0245 wide
    (Omega = 1), so 5 % of it is 0.0012 in omega, a tenth of a cell of the charts (161 omegas
    over [0, 2], 0.0125): an error the paper's charts cannot show.

    Not judged on fewer than two depths (no growth to read), depths that are not positive and
    rising, errors that are not numbers of 0 or more, one error short of or beyond one a
    depth, no depth b <= 0.1, or a limit that is not a positive number."""
    claim = "Eq. (16) is precise enough for small b."
    why = first(
        numbers("depths b", b, size=2),
        rising("depths b", b),
        check(b, lambda v: v > 0, "a depth b is not above 0"),
        numbers("errors", error, size=2),
        same_size("depths and errors", b, error),
        check(error, lambda v: v >= 0, "an error is below 0"),
        check(b, lambda v: np.any(v <= 0.1), "no depth b <= 0.1"),
        number("limit", limit, low=0.0, strict=True),
    )
    if why:
        return not_judged(claim, why, EQ16)
    b_, e_ = np.asarray(b, dtype=float), np.asarray(error, dtype=float)
    small = e_[b_ <= 0.1]
    grows = bool(np.all(np.diff(e_) >= -GROWTH_TOL))
    ok = float(np.max(small)) < limit and grows
    slope = float(np.polyfit(np.log(b_), np.log(np.maximum(e_, 1e-300)), 1)[0])
    return Claim(
        claim,
        HOLDS if ok else FAILS,
        "Largest error of the tongue's edges in omega against Floquet's, as a share of the "
        "tongue's width: "
        + ", ".join(f"{e:.2%} at b = {x:g}" for x, e in zip(b_, e_, strict=True))
        + f"; it grows like b^{slope:.1f} (the absolute error like b^{slope + 1:.1f}, as "
        "first-order theory leaves it).",
        f" for b <= 0.1 (error below {limit:.0%})" if ok else "",
        EQ16,
    )


def secondary_resonance(
    rate_small_b: float,
    small_b: float,
    b_second: float,
    omega_second: float,
    b_principal: float,
    omega_principal: float,
) -> Claim:
    """Eq. (17): no tongue at omega = Omega for small b at gamma = 0.  ``b_principal`` and
    ``b_second`` are the least b of the principal tongue (near Omega/2) and of the second one
    (near Omega), both measured on Floquet's transition curve.  Holds when the rate at
    ``small_b`` (at omega = Omega) is negative and the second tongue opens only above twice
    the principal one's least b.

    Twice: the principal resonance opens at b of order eta (4 eta / Omega to first order) and
    the second at order sqrt(eta); were the second within a factor 2 of the first, there would
    be no range of "small b" where only the principal one is open.

    A ``b_second`` of NaN is no second tongue in the window (with ``omega_second`` NaN too);
    every other number must be finite, the depths and frequencies above 0, or the claim is
    not judged (no principal tongue, for one, leaves nothing to compare with)."""
    claim = "No secondary resonance at omega = Omega for small b when gamma = 0 (eq. 17)."
    none = floats(b_second)
    second = (
        ""
        if none is not None and none.ndim == 0 and np.isnan(none)
        else first(
            number("b_second", b_second, low=0.0, strict=True),
            number("omega_second", omega_second, low=0.0, strict=True),
        )
    )
    why = first(
        number("the rate at small b", rate_small_b),
        number("small b", small_b, low=0.0, strict=True),
        second,
        number("b_principal", b_principal, low=0.0, strict=True),
        number("omega_principal", omega_principal, low=0.0, strict=True),
    )
    if why:
        return not_judged(claim, why, EQ16)
    ok = rate_small_b < 0 and not b_second <= 2 * b_principal  # NaN: no second tongue at all
    return Claim(
        claim,
        HOLDS if ok else FAILS,
        f"Floquet: growth rate {rate_small_b:+.5f} at omega = Omega, b = {small_b:g}; the second "
        f"tongue opens only from b = {b_second:.4f} (at omega = {omega_second:.4f}), against "
        f"{b_principal:.4f} (at omega = {omega_principal:.4f}) for the principal one.",
        " for small b" if ok else "",
        EQ16,
    )


def hierarchy_truncation(
    gamma0: tuple[float, float, float], worst_gamma_positive: float, grid: int, tol: float
) -> Claim:
    """'n = 15 is enough, the method converges quickly': judged at gamma = 0 (``gamma0`` =
    the raw n = 15 and n = 60 abscissae and Floquet's rate at one point) and over a grid of
    ``grid`` points with gamma > 0 (``worst_gamma_positive`` = the largest |rate(15) -
    rate(60)|), each against ``tol`` (the caller's; the report uses 1e-6, the hierarchy's
    own convergence check).  Not judged on numbers that are not finite, a largest difference
    below 0 (it is an absolute value), no grid points, or a tolerance that is not positive."""
    claim = "n = 15 is enough: the hierarchy converges quickly."
    why = first(
        numbers("gamma = 0 abscissae", gamma0, size=3),
        check(gamma0, lambda v: v.shape == (3,), "gamma0 is not (n = 15, n = 60, Floquet)"),
        number("the largest difference", worst_gamma_positive, low=0.0),
        count("grid points", grid, 1),
        number("tol", tol, low=0.0, strict=True),
    )
    if why:
        return not_judged(claim, why, HIERARCHY)
    raw15, raw60, floquet = gamma0
    at_zero = abs(raw15 - floquet) <= tol
    above = worst_gamma_positive <= tol
    outcome, qualifier = (HOLDS, "") if at_zero and above else (FAILS, "")
    if above and not at_zero:
        outcome, qualifier = PART, ": for gamma > 0; not at gamma = 0, where spurious modes appear"
    return Claim(
        claim,
        outcome,
        f"Over {grid} points with gamma > 0 the n = 15 and n = 60 rates differ by "
        f"{_bound_text(worst_gamma_positive)} (tolerance {tol:.0e}). At gamma = 0, (0.005, 1.5, 0.8, 1), "
        f"the n = 15 matrix's largest real part is {raw15:+.4f} (n = 60: {raw60:+.4f}) while "
        f"Floquet gives {floquet:+.4f}: an eigenvector at the truncation edge, which the checked "
        "hierarchy sets aside.",
        qualifier,
        HIERARCHY,
    )


#: Differences below this are rounding: the eigen-solves' own error (a few hundred eps times
#: the matrices' norm, 1e-14 to 1e-13) depends on the CPU's vector width and summation order,
#: so the report says "below" it rather than a number that changes from machine to machine.
ROUNDING = 1e-12


def _bound_text(x: float) -> str:
    """``x`` in words: "less than 1e-12 (rounding)" below :data:`ROUNDING`, else its value."""
    return f"less than {ROUNDING:.0e} (rounding)" if x < ROUNDING else f"at most {x:.2g}"
