"""Judges of the cross-checks that are not in the paper: the Monte Carlo against the
hierarchy's charts, the plain average against cloning at a heavy tail, and the stochastic
stability beyond the mean square."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from sdesim.claims.contract import (
    count,
    first,
    floats,
    interval,
    not_judged,
    number,
    numbers,
    same_size,
)
from sdesim.claims.verdict import FAILS, HOLDS, NOT_JUDGED, PART, Claim

#: The one-sided chance that a correct 95 % interval lies wholly on the wrong side of a rate
#: of the other sign: at most 2.5 % (the rate at the boundary itself), less away from it.
WRONG_SIGN_CHANCE = 0.025
#: The binomial bounds are read at this quantile: correct intervals exceed either count with
#: a chance below 5 % (each), so the judge's false alarm is below 10 %.
BOUND_QUANTILE = 0.95
#: A 95 % interval's half-width in standard errors: the runs' intervals are normal (or t with
#: many groups) at 95 %, so one standard error is the half-width / 1.96.
Z95 = 1.96
#: A point is "far" from the hierarchy beyond this many standard errors: a correct interval
#: puts its estimate there with a chance of 0.27 % (two-sided normal), one point in 370, so
#: that the count of far points has a binomial bound that 90 correct points rarely exceed.
Z_LIMIT = 3.0

OVERLAY = "The hierarchy's charts are what a simulation sees, at the boundaries too."


def _z(est: np.ndarray, lo: np.ndarray, hi: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Each estimate's distance from the hierarchy's rate in its own standard errors, read
    off its own interval on the side where the rate lies (an interval with no width on that
    side puts any other rate infinitely far)."""
    d = est - a
    se = np.where(d > 0, est - lo, hi - est) / Z95
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(d == 0, 0.0, np.where(se > 0, d / se, np.inf))


def _overlay_refusal(
    est: Sequence[float],
    lo: Sequence[float],
    hi: Sequence[float],
    a: Sequence[float],
    gammas: Sequence[float],
    z_limit: float,
) -> str:
    why = first(
        numbers("Monte Carlo estimates", est),
        numbers("intervals' lows", lo),
        numbers("intervals' highs", hi),
        numbers("hierarchy's rates", a),
        same_size("estimates, intervals and rates", est, lo, hi, a),
        numbers("gammas", gammas),
        number("z_limit", z_limit, low=Z95, strict=True),
    )
    if why:
        return why
    e, lo_, hi_ = floats(est), floats(lo), floats(hi)
    assert e is not None and lo_ is not None and hi_ is not None  # checked above
    bad = np.flatnonzero(~((lo_ <= e) & (e <= hi_) & (lo_ < hi_)))
    if bad.size:
        first_bad = f"the first at point {bad[0]}"
        return f"{bad.size} intervals ({first_bad}) have no width or miss their estimate"
    return ""


def mc_overlay(
    estimate: Sequence[float],
    ci_low: Sequence[float],
    ci_high: Sequence[float],
    analytic_rate: Sequence[float],
    gammas: Sequence[float],
    z_limit: float = Z_LIMIT,
) -> Claim:
    """(cross-check) Monte Carlo points (``estimate`` with its 95 % interval ``ci_low``,
    ``ci_high``) against the hierarchy's rate: how many lie more than ``z_limit``
    (:data:`Z_LIMIT`) standard errors from it (each point's standard error read off its own
    interval, :func:`_z`), and how many settle the sign the other way.

    A wrong sign has a chance of at most :data:`WRONG_SIGN_CHANCE` a point where that can
    happen within |z| <= ``z_limit`` (the hierarchy's rate within ``z_limit - 1.96`` standard
    errors of 0; elsewhere a wrong sign is also a point beyond ``z_limit``).  Does not hold
    when either count exceeds its binomial bound (:data:`BOUND_QUANTILE`); otherwise holds
    when the Monte Carlo settles the sign both ways somewhere (a boundary is a change of sign:
    points that settle no sign, or one only, do not see one) and is not judged when it does
    not.  Not judged either on no points, NaN or infinite numbers, intervals without width or
    that miss their own estimate (:mod:`~sdesim.claims.contract`)."""
    from scipy import stats

    why = _overlay_refusal(estimate, ci_low, ci_high, analytic_rate, gammas, z_limit)
    if why:
        return not_judged(OVERLAY, why, in_paper=False)
    e, lo, hi, a = (np.asarray(x, dtype=float) for x in (estimate, ci_low, ci_high, analytic_rate))
    z = _z(e, lo, hi, a)
    n, far = len(z), int(np.sum(np.abs(z) > z_limit))
    wrong = int(np.sum(((lo > 0) & (a < 0)) | ((hi < 0) & (a > 0))))
    und = int(np.sum((lo <= 0) & (0 <= hi)))
    # a wrong sign needs |mc - a| >= |a| + 1.96 se; within |z| <= z_limit that is possible only
    # where |a| <= (z_limit - 1.96) se (se = half-width / 1.96)
    near = int(np.sum(np.abs(a) <= (z_limit - Z95) * (hi - lo) / (2 * Z95)))
    allowed = int(stats.binom.ppf(BOUND_QUANTILE, n, 2 * stats.norm.sf(z_limit)))
    allowed_wrong = int(stats.binom.ppf(BOUND_QUANTILE, near, WRONG_SIGN_CHANCE))
    sides = int(np.any(lo > 0)) + int(np.any(hi < 0))
    if far > allowed:
        outcome = FAILS
        qualifier = f": {far} points beyond |z| = {z_limit:g}, more than correct intervals allow"
    elif wrong > allowed_wrong:
        outcome, qualifier = FAILS, f": {wrong} points settle the sign against the hierarchy"
    elif sides < 2:
        side = "on one side of the boundary only" if sides else "at no point"
        outcome, qualifier = NOT_JUDGED, f": the Monte Carlo settles the sign {side}"
    else:
        outcome, qualifier = HOLDS, ""
    return Claim(
        OVERLAY,
        outcome,
        f"On {n} Monte Carlo points along lines that cross the principal tongue (Figs. 3-5, "
        f"gamma = {', '.join(f'{g:g}' for g in gammas)}; fig3_mc-fig5_mc): {far} lie "
        f"more than |z| = {z_limit:g} from the hierarchy's rate (at most {allowed} expected of "
        f"correct intervals), the largest |z| is {float(np.max(np.abs(z))):.1f}; {wrong} settle "
        f"the sign against it (at most {allowed_wrong} expected of the {near} points near the "
        f"boundary) and {und} are undecided (interval holds 0).",
        qualifier,
        in_paper=False,
    )


TAIL = "A plain Monte Carlo average of E[Q] finds the growth rate."


def plain_average_tail(
    point: tuple[float, ...],
    analytic: float,
    plain: tuple[float, tuple[float, float], float | None],
    cloning: tuple[float, tuple[float, float]],
    paths: tuple[int, int],
) -> Claim:
    """'A plain Monte Carlo average of E[Q] finds the growth rate': the plain average's
    interval (``plain`` = estimate, interval, effective sample size) and cloning's
    (``cloning``) judged against the hierarchy's rate ``analytic`` (a miss is the interval
    not holding it).  Not judged on a rate or an interval that is not finite, an interval
    that misses its own estimate, an effective sample size that is not positive, or path
    counts below 1."""
    why = _tail_refusal(point, analytic, plain, cloning, paths)
    if why:
        return not_judged(TAIL, why, in_paper=False)
    (pr, pci, ess), (rr, rci) = plain, cloning
    plain_ok, robust_ok = pci[0] <= analytic <= pci[1], rci[0] <= analytic <= rci[1]
    outcome, qualifier = {
        (False, True): (
            FAILS,
            " at small gamma with strong forcing: rare paths carry E[Q], cloning finds it",
        ),
        (True, True): (HOLDS, " here, and so does cloning"),
        (False, False): (FAILS, ", and cloning misses the hierarchy's rate too"),
        (True, False): (HOLDS, "; cloning misses the rate"),
    }[(plain_ok, robust_ok)]
    ess_text = "" if ess is None else f" (effective sample size {ess:.1f})"
    return Claim(
        TAIL,
        outcome,
        f"At (eta, omega, b, Omega, gamma) = {point} the hierarchy gives {analytic:+.4f}; the "
        f"plain average of {paths[0]} paths gives {pr:+.4f} [{pci[0]:+.4f}, {pci[1]:+.4f}]"
        f"{ess_text}, its interval {'holding' if plain_ok else 'missing'} the rate; cloning "
        f"(extrapolated in the population size) with {paths[1]} paths gives {rr:+.4f} "
        f"[{rci[0]:+.4f}, {rci[1]:+.4f}], {'holding' if robust_ok else 'missing'} it.",
        qualifier,
        in_paper=False,
    )


def _tail_refusal(
    point: tuple[float, ...],
    analytic: float,
    plain: tuple[float, tuple[float, float], float | None],
    cloning: tuple[float, tuple[float, float]],
    paths: tuple[int, int],
) -> str:
    try:
        (pr, (plo, phi), ess), (rr, (rlo, rhi)), (n_plain, n_cloning) = plain, cloning, paths
    except (TypeError, ValueError):
        return "the estimates are not (estimate, (low, high)) with two path counts"
    return first(
        numbers("point", point),
        number("hierarchy's rate", analytic),
        interval("plain average", (pr, plo, phi)),
        interval("cloning estimate", (rr, rlo, rhi)),
        "" if ess is None else number("effective sample size", ess, low=0.0, strict=True),
        count("plain paths", n_plain, 1),
        count("cloning paths", n_cloning, 1),
    )


MOMENTS = "The mean-square verdict is not the whole stochastic stability."


def beyond_mean_square(
    point: tuple[float, ...],
    Lambda2: float,
    Lambda4: float,
    Lambda4_mc: tuple[float, float, float],
    lyapunov: tuple[float, float, float],
    fourth_below: int,
    as_above: int,
) -> Claim:
    """'The mean-square verdict is not the whole stochastic stability'.  At ``point`` the
    heavy tail is seen when Lambda(2) < 0 < Lambda(4), the Monte Carlo interval of Lambda(4)
    (estimate, low, high) lies above 0, and the Lyapunov exponent's interval (``lyapunov``)
    lies below 0 (almost every path decays); on the chart the p = 4 boundary lies below the
    mean-square one somewhere (``fourth_below`` omegas) and the almost-sure one above it
    somewhere (``as_above``).  Holds when all of it is seen, in part when some is.

    Does not hold when the numbers contradict each other: a Monte Carlo interval of Lambda(4)
    that misses the hierarchy's Lambda(4), or a Lyapunov interval above 0 while Lambda(2) < 0
    (lambda <= Lambda(2) / 2 < 0 by Jensen's inequality).  Not judged on numbers that are not
    finite, intervals that miss their own estimate, or counts that are not counts."""
    why = first(
        numbers("point", point),
        number("Lambda(2)", Lambda2),
        number("Lambda(4)", Lambda4),
        interval("Monte Carlo Lambda(4)", Lambda4_mc),
        interval("Lyapunov exponent", lyapunov),
        count("fourth_below", fourth_below),
        count("as_above", as_above),
    )
    if why:
        return not_judged(MOMENTS, why, in_paper=False)
    outcome, qualifier = _moments_outcome(
        Lambda2, Lambda4, Lambda4_mc, lyapunov, fourth_below, as_above
    )
    l4mc, lo4, hi4 = Lambda4_mc
    lam, llo, lhi = lyapunov
    if lhi < 0:
        paths = "almost every path decays"
    elif llo > 0:
        paths = "almost every path grows"
    else:
        paths = "the paths' sign is not settled"
    second = "the second moment " + ("decays" if Lambda2 < 0 else "does not decay")
    fourth = "while the fourth grows" if Lambda4 > 0 else "and the fourth does not grow"
    return Claim(
        MOMENTS,
        outcome,
        f"At {point} {second} (Lambda(2) = {Lambda2:+.5f}) {fourth} (Lambda(4) = "
        f"{Lambda4:+.5f}; Monte Carlo {l4mc:+.5f} [{lo4:+.5f}, {hi4:+.5f}]), and {paths} "
        f"(lambda = {lam:+.5f} [{llo:+.5f}, {lhi:+.5f}]). On the (omega, b) plane (moments.png) "
        f"the p = 4 boundary lies below the mean-square one at {fourth_below} of the omegas "
        f"compared, and the almost-sure boundary above it at {as_above}.",
        qualifier,
        in_paper=False,
    )


def _moments_outcome(
    Lambda2: float,
    Lambda4: float,
    Lambda4_mc: tuple[float, float, float],
    lyapunov: tuple[float, float, float],
    fourth_below: int,
    as_above: int,
) -> tuple[str, str]:
    """:func:`beyond_mean_square`'s outcome and qualifier on checked numbers."""
    _, lo4, hi4 = Lambda4_mc
    _, llo, lhi = lyapunov
    if not lo4 <= Lambda4 <= hi4:
        return FAILS, (
            f": the Monte Carlo Lambda(4) [{lo4:+.5f}, {hi4:+.5f}] misses the hierarchy's "
            f"{Lambda4:+.5f}"
        )
    if Lambda2 < 0 and llo > 0:
        return FAILS, ": the Lyapunov exponent lies above 0, which Lambda(2) < 0 rules out (Jensen)"
    heavy = Lambda2 < 0 < Lambda4 and lo4 > 0 and lhi < 0
    chart = fourth_below > 0 and as_above > 0
    if heavy and chart:
        return HOLDS, ""
    if heavy or fourth_below > 0 or as_above > 0:
        seen = "the point shows it" if heavy else "the point does not show it"
        return PART, f": {seen}; the chart at {fourth_below} and {as_above} omegas"
    return FAILS, ""
