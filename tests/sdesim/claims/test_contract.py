"""The contract of every judge (sdesim.claims.contract), as properties: from a call that holds,
any one input made degenerate (empty, NaN, infinite, out of order, a count of nothing) gives
"not judged" with a reason, and never "holds"; arbitrary lists of floats never raise.

Each judge is listed once with a call that holds and the kind of each of its inputs; the kind
says which degenerations apply and which outcome they must give:

- ``list``: numbers with no NaN meaning (every degeneration: not judged);
- ``axis``: the abscissa of a monotonicity claim (also reversed: not judged);
- ``marker``: NaN means something here ("none in the window"): all-NaN may be judged, but
  never "holds"; empty and infinite: not judged;
- ``table`` / ``marker_table``: the same for tables (one row per gamma or Omega);
- ``rows``: lists of different lengths (the tongues' dips);
- ``scalar``: a number (NaN, inf: not judged); ``marker_scalar``: a number whose NaN has a
  meaning (judged, never "holds"); ``inf_only``: one whose NaN may even hold (no second
  tongue, say);
- ``count`` (at least 1) and ``count0`` (at least 0): integers;
- ``flags``: booleans, one per abscissa (empty: not judged).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sdesim import claims as C
from sdesim.claims import Claim

GAMMAS = [round(0.1 * k, 2) for k in range(1, 21)]
G = np.asarray(GAMMAS)
EDGE = [False] * len(GAMMAS)
FALL = list(np.where(G <= 1.0, G / 5, 0.2 - 0.1 * (G - 1.0)))
FALL_12 = list(np.where(G <= 1.2, G / 5, 0.24 - 0.1 * (G - 1.2)))
HALF_FALLS = list(np.where(G <= 1.2, G, 2.4 - G))
ACROSS = np.where(np.arange(90) % 2 == 0, 0.01, -0.01)
WIDE = [0.501, 1.001, 1.527, 2.052, 2.576, 3.126, 3.65]


def _falls_beyond_one(Omega, gammas, bmin, at_edge):
    return C.bmin_falls_beyond_one(Omega, C.bmin_trend(gammas, bmin, at_edge))


def _restriction(Omega, gammas, bmin, at_edge, b_at_half, omega_at_beyond):
    trend = C.bmin_trend(gammas, bmin, at_edge)
    return C.gamma_restriction(Omega, trend, gammas, b_at_half, omega_at_beyond)


def _tail(point, analytic, pr, plo, phi, ess, rr, rlo, rhi, n_plain, n_cloning):
    plain, cloning = (pr, (plo, phi), ess), (rr, (rlo, rhi))
    return C.plain_average_tail(point, analytic, plain, cloning, (n_plain, n_cloning))


@dataclass(frozen=True)
class Case:
    judge: Callable[..., Claim]
    args: dict[str, Any]
    kinds: dict[str, str]


S, L = "scalar", "list"
CASES = [
    Case(C.eps3_erratum, dict(eps1=0.0153, eps3=0.0153, source="x"), dict(eps1=S, eps3=S)),
    Case(
        C.eq16_precision,
        dict(b=[0.05, 0.1, 0.2, 0.3], error=[0.012, 0.022, 0.045, 0.067], limit=0.05),
        dict(b="axis", error=L, limit=S),
    ),
    Case(
        C.secondary_resonance,
        dict(
            rate_small_b=-0.004,
            small_b=0.05,
            b_second=0.14,
            omega_second=1.0,
            b_principal=0.02,
            omega_principal=0.5,
        ),
        dict(
            rate_small_b=S,
            small_b=S,
            b_second="inf_only",
            omega_second=S,
            b_principal=S,
            omega_principal=S,
        ),  # fmt: skip
    ),
    Case(
        C.hierarchy_truncation,
        dict(gamma0=(-0.005, -0.005, -0.005), worst_gamma_positive=1e-12, grid=60, tol=1e-6),
        dict(gamma0=L, worst_gamma_positive=S, grid="count", tol=S),
    ),
    Case(
        C.eta_moves_curves,
        dict(
            etas=[0.005, 0.01, 0.02],
            gammas=[0.1, 0.5],
            bmin=[[0.03, 0.05, 0.09], [0.1, 0.12, 0.15]],
            width=[[0.2, 0.2, 0.21], [0.3, 0.29, 0.3]],
            area=[[0.3, 0.28, 0.25], [0.2, 0.19, 0.17]],
        ),
        dict(etas="axis", gammas=L, bmin="marker_table", width="marker_table", area="table"),
    ),
    Case(
        C.less_stable_below_one,
        dict(Omega=1.0, gammas=GAMMAS, b_at_half=list(0.02 + G / 5)),
        dict(Omega=S, gammas="axis", b_at_half="marker"),
    ),
    Case(
        C.tongue_positions,
        dict(gammas=[0.1, 0.2, 0.5, 1.0], dips=[WIDE, WIDE[:4], [0.503], [0.628]], window=4.0),
        dict(gammas=L, dips="rows", window=S),
    ),
    Case(
        C.stability_returns,
        dict(checked=5000, stable=0, where=[], charts=18),
        dict(checked="count", stable="count0", charts="count"),
    ),
    Case(
        _falls_beyond_one,
        dict(Omega=0.7, gammas=GAMMAS, bmin=FALL, at_edge=EDGE),
        dict(Omega=S, gammas="axis", bmin="marker", at_edge="flags"),
    ),
    Case(
        C.worst_case_drift,
        dict(
            Omega=1.0,
            gammas=GAMMAS,
            omega_at=list(np.where(G <= 0.5, 0.5, 0.55 + 0.3 * (G - 0.5))),
            at_edge=EDGE,
        ),
        dict(Omega=S, gammas=L, omega_at="marker", at_edge="flags"),
    ),
    Case(
        C.worst_case_at_half,
        dict(
            Omegas=[0.7, 1.0],
            gammas=GAMMAS,
            omega_at=[list(np.where(G <= 0.5, 0.5, 0.6) * om) for om in (0.7, 1.0)],
            tol=0.03,
        ),
        dict(Omegas=L, gammas=L, omega_at="marker_table", tol=S),
    ),
    Case(
        C.bmin_falls_with_Omega,
        dict(Omegas=[0.7, 1.0, 1.2], gammas=GAMMAS, bmin=np.outer([3.0, 2.0, 1.0], G).tolist()),
        dict(Omegas="axis", gammas=L, bmin="marker_table"),
    ),
    Case(
        C.bmin_rises_below_one,
        dict(Omega=1.0, gammas=GAMMAS, bmin=GAMMAS, at_edge=EDGE),
        dict(Omega=S, gammas="axis", bmin="marker", at_edge="flags"),
    ),
    Case(
        _restriction,
        dict(
            Omega=1.0,
            gammas=GAMMAS,
            bmin=FALL_12,
            at_edge=EDGE,
            b_at_half=HALF_FALLS,
            omega_at_beyond=0.5,
        ),  # fmt: skip
        dict(
            Omega=S,
            gammas="axis",
            bmin="marker",
            at_edge="flags",
            b_at_half="marker",
            omega_at_beyond="inf_only",
        ),  # fmt: skip
    ),
    Case(
        C.millennium_inevitable,
        dict(
            name="x",
            f_lateral_hz=0.48,
            band_hz=(0.35, 0.6),
            crowd=850,
            gammas=[0.1, 0.5, 1.0],
            critical_crowd=[100.0, 200.0, 300.0],
        ),
        dict(f_lateral_hz=S, band_hz="axis", crowd="count0", gammas=L, critical_crowd="marker"),
    ),
    Case(
        C.millennium_with_walkers,
        dict(
            name="x",
            f_lateral_hz=0.48,
            band_hz=(0.35, 0.6),
            crowd=850,
            gamma=0.1,
            critical_crowd=40.5,
            arup_crowd=40.5,
        ),
        dict(
            f_lateral_hz=S,
            band_hz="axis",
            crowd="count0",
            gamma=S,
            critical_crowd="marker_scalar",
            arup_crowd=S,
        ),  # fmt: skip
    ),
    Case(
        C.mc_overlay,
        dict(
            estimate=list(ACROSS),
            ci_low=list(ACROSS - 0.001),
            ci_high=list(ACROSS + 0.001),
            analytic_rate=list(ACROSS),
            gammas=[0.2, 1.0],
            z_limit=3.0,
        ),
        dict(estimate=L, ci_low=L, ci_high=L, analytic_rate=L, gammas=L, z_limit=S),
    ),
    Case(
        _tail,
        dict(
            point=(0.005, 1.5, 0.8, 1.0, 0.1),
            analytic=0.03,
            pr=0.03,
            plo=0.025,
            phi=0.035,
            ess=900.0,
            rr=0.031,
            rlo=0.028,
            rhi=0.034,
            n_plain=4096,
            n_cloning=16384,
        ),  # fmt: skip
        dict(
            point=L,
            analytic=S,
            pr=S,
            plo=S,
            phi=S,
            ess=S,
            rr=S,
            rlo=S,
            rhi=S,
            n_plain="count",
            n_cloning="count",
        ),  # fmt: skip
    ),
    Case(
        C.beyond_mean_square,
        dict(
            point=(0.005, 0.5, 0.1, 1.0, 0.5),
            Lambda2=-0.0002,
            Lambda4=0.0037,
            Lambda4_mc=(0.0038, 0.0029, 0.0047),
            lyapunov=(-0.001, -0.0012, -0.0008),
            fourth_below=5,
            as_above=3,
        ),
        dict(
            point=L,
            Lambda2=S,
            Lambda4=S,
            Lambda4_mc=L,
            lyapunov=L,
            fourth_below="count0",
            as_above="count0",
        ),  # fmt: skip
    ),
]

#: The degenerations of each kind of input.
DEGENERATE = {
    "list": ("empty", "all_nan", "one_nan", "one_inf"),
    "axis": ("empty", "all_nan", "one_nan", "one_inf", "reversed"),
    "marker": ("empty", "all_nan", "one_inf"),
    "table": ("empty", "all_nan", "one_nan", "one_inf"),
    "marker_table": ("empty", "all_nan", "one_inf"),
    "rows": ("empty", "all_nan", "one_inf"),
    "scalar": ("nan", "inf"),
    "marker_scalar": ("nan", "inf"),
    "inf_only": ("inf",),
    "count": ("zero", "negative"),
    "count0": ("negative",),
    "flags": ("empty",),
}


def degrade(value: Any, how: str, sign: float, k: int) -> Any:
    """``value`` made degenerate by ``how`` (``k`` picks an entry, ``sign`` the infinity's)."""
    if how in ("nan", "inf"):
        return float("nan") if how == "nan" else sign * float("inf")
    if how in ("zero", "negative"):
        return 0 if how == "zero" else -1
    if how == "empty":
        return []
    if how == "reversed":
        return list(value)[::-1]
    rows = [list(r) for r in value] if isinstance(value[0], (list, tuple)) else None
    flat = [x for r in rows for x in r] if rows is not None else list(value)
    if how == "all_nan":
        flat = [float("nan")] * len(flat)
    else:
        flat[k % len(flat)] = float("nan") if how == "one_nan" else sign * float("inf")
    if rows is None:
        return flat
    out, i = [], 0
    for r in rows:
        out.append(flat[i : i + len(r)])
        i += len(r)
    return out


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.judge.__name__)
def test_each_judge_holds_on_its_call(case):
    # the property below starts from these calls: each must hold, or it would prove nothing
    assert case.judge(**case.args).outcome == C.HOLDS


def test_every_judge_is_listed():
    listed = {c.judge.__name__ for c in CASES}
    wrapped = {"bmin_falls_beyond_one", "gamma_restriction", "plain_average_tail"}
    judges = {n for n in C.__all__ if n[0].islower() and n not in ("by_section", "rises", "steps")}
    assert judges - {"bmin_trend"} <= listed | wrapped
    assert {"_falls_beyond_one", "_restriction", "_tail"} <= listed


@st.composite
def degenerate_calls(draw):
    case = draw(st.sampled_from(CASES))
    arg = draw(st.sampled_from(sorted(case.kinds)))
    kind = case.kinds[arg]
    how = draw(st.sampled_from(DEGENERATE[kind]))
    sign = draw(st.sampled_from((1.0, -1.0)))
    k = draw(st.integers(0, 200))
    return case, arg, kind, how, degrade(case.args[arg], how, sign, k)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(degenerate_calls())
def test_no_judge_holds_on_degenerate_input(call):
    case, arg, kind, how, value = call
    c = case.judge(**{**case.args, arg: value})
    assert c.outcome != C.HOLDS, (arg, how)
    if not (how in ("all_nan", "nan") and kind.startswith("marker")):
        assert c.outcome == C.NOT_JUDGED, (arg, how, c.verdict)
    if c.outcome == C.NOT_JUDGED:
        assert c.reason and c.row()


#: Any float, NaN and the infinities included; finite ones within 1e12 (no number a judge
#: reads comes near it, and beyond it the judges' differences and ratios may overflow, which
#: numpy warns of, and the suite's warnings are errors).
FLOATS = st.one_of(
    st.floats(-1e12, 1e12),
    st.sampled_from((float("nan"), float("inf"), -float("inf"))),
)


@st.composite
def arbitrary_lists(draw):
    case = draw(st.sampled_from(CASES))
    lists = sorted(a for a, k in case.kinds.items() if k in ("list", "axis", "marker"))
    if not lists:
        return case, None, None, []
    arg = draw(st.sampled_from(lists))
    return case, arg, case.kinds[arg], draw(st.lists(FLOATS, max_size=25))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(arbitrary_lists())
def test_judges_never_raise_and_never_hold_on_infinite_or_empty_lists(call):
    case, arg, kind, value = call
    if arg is None:
        return
    c = case.judge(**{**case.args, arg: value})  # no exception, no warning (they are errors)
    assert c.outcome in C.OUTCOMES and c.row()
    bad = not value or any(np.isinf(value)) or (kind != "marker" and any(np.isnan(value)))
    if bad:
        assert c.outcome == C.NOT_JUDGED and c.reason, (arg, value, c.verdict)
