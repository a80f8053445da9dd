"""The paper's claims as computations: each judge takes measured numbers and returns a
:class:`Claim` whose outcome and evidence are composed from them, so that contrary numbers
give a contrary verdict (tests/sdesim/claims/ feeds each one such numbers).  Judges read
numbers, never another claim's verdict; every threshold says in its docstring why it is that
value.

- :mod:`~sdesim.claims.verdict`: the :class:`Claim` record, the outcomes, the report's
  sections and the step tolerance;
- :mod:`~sdesim.claims.contract`: the contract every judge keeps: empty, NaN, infinite or
  unsorted input, or an interval that misses its own estimate, is "not judged" with the
  reason (:attr:`Claim.reason`), never "holds" (tests/sdesim/claims/test_contract.py);
- :mod:`~sdesim.claims.method`: eq. (7)'s eps3, eq. (16)'s precision, eq. (17), n = 15;
- :mod:`~sdesim.claims.fig2`: eta moves the curves (Fig. 2);
- :mod:`~sdesim.claims.charts`: Figs. 3-5 (gamma > 1 at Omega/2, the tongues, the shading);
- :mod:`~sdesim.claims.fig6`: b_min against gamma (Fig. 6) and the restriction to gamma < 1;
- :mod:`~sdesim.claims.bridge`: the Millennium Bridge (Section 6);
- :mod:`~sdesim.claims.crosscheck`: the Monte Carlo cross-checks (not in the paper).

:mod:`sdesim.reproduce.measures` measures the numbers and calls these.
"""

from sdesim.claims.bridge import millennium_inevitable, millennium_with_walkers
from sdesim.claims.charts import less_stable_below_one, stability_returns, tongue_positions
from sdesim.claims.crosscheck import beyond_mean_square, mc_overlay, plain_average_tail
from sdesim.claims.fig2 import eta_moves_curves
from sdesim.claims.fig6 import (
    BMinTrend,
    bmin_falls_beyond_one,
    bmin_falls_with_Omega,
    bmin_rises_below_one,
    bmin_trend,
    gamma_restriction,
    worst_case_at_half,
    worst_case_drift,
)
from sdesim.claims.method import (
    eps3_erratum,
    eq16_precision,
    hierarchy_truncation,
    secondary_resonance,
)
from sdesim.claims.verdict import (
    CROSS_CHECKS,
    EQ7,
    EQ16,
    FAILS,
    FIG2,
    FIG6,
    FIGS345,
    HIERARCHY,
    HOLDS,
    MILLENNIUM,
    NOT_JUDGED,
    OUTCOMES,
    PART,
    SECTIONS,
    STEP_TOL,
    Claim,
    by_section,
    rises,
    steps,
)

__all__ = [
    "CROSS_CHECKS",
    "EQ7",
    "EQ16",
    "FIG2",
    "FIG6",
    "FIGS345",
    "HIERARCHY",
    "MILLENNIUM",
    "FAILS",
    "HOLDS",
    "NOT_JUDGED",
    "OUTCOMES",
    "PART",
    "SECTIONS",
    "STEP_TOL",
    "BMinTrend",
    "Claim",
    "beyond_mean_square",
    "bmin_falls_beyond_one",
    "bmin_falls_with_Omega",
    "bmin_rises_below_one",
    "bmin_trend",
    "by_section",
    "eps3_erratum",
    "eq16_precision",
    "eta_moves_curves",
    "gamma_restriction",
    "hierarchy_truncation",
    "less_stable_below_one",
    "mc_overlay",
    "millennium_inevitable",
    "millennium_with_walkers",
    "plain_average_tail",
    "rises",
    "secondary_resonance",
    "stability_returns",
    "steps",
    "tongue_positions",
    "worst_case_at_half",
    "worst_case_drift",
]
