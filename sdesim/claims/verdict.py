"""A claim's record: what is claimed, where, the outcome its judge computed, and the evidence.

Judges (the other modules of :mod:`sdesim.claims`) take measured numbers and return a
:class:`Claim`; they never read another claim's verdict.  The outcomes are
:data:`HOLDS`, :data:`PART` (holds in part), :data:`FAILS` (does not hold) and
:data:`NOT_JUDGED` (the numbers given cannot decide it, e.g. no gamma > 1 among them: its
qualifier says why, :attr:`Claim.reason`; :mod:`~sdesim.claims.contract` has the checks).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

HOLDS, PART, FAILS, NOT_JUDGED = "holds", "holds in part", "does not hold", "not judged"
OUTCOMES = (HOLDS, PART, FAILS, NOT_JUDGED)

#: Where the paper makes a claim, in the paper's order; the report groups its rows by these.
EQ7 = "Section 4: the coefficients, eq. (7)"
EQ16 = "Section 5.1: the perturbation curves, eqs. (16) and (17)"
HIERARCHY = "Section 5.2: the hierarchy's truncation"
FIG2 = "Fig. 2"
FIGS345 = "Figs. 3-5"
FIG6 = "Fig. 6"
MILLENNIUM = "Section 6: the Millennium Bridge"
CROSS_CHECKS = "Cross-checks (not in the paper)"
SECTIONS = (EQ7, EQ16, HIERARCHY, FIG2, FIGS345, FIG6, MILLENNIUM, CROSS_CHECKS)

#: A step in b (b_min, or b_crit at one omega) counts as a rise or a fall only beyond this.
#: The root-finder brackets b to 1e-6 (``critical_b``'s ``xtol``) and b_min's minimisation in
#: omega moves b by less on a tongue's flat bottom, so 1e-4 is 100 times the numerical error;
#: and the report prints b to 4 decimals, so a smaller step is not one its reader could see.
STEP_TOL = 1e-4


@dataclass(frozen=True)
class Claim:
    """One claim with its outcome (one of :data:`OUTCOMES`), the qualifier that says what the
    outcome rests on, and the evidence in words and numbers.

    ``section`` is one of :data:`SECTIONS` (where the paper makes the claim, or where its
    cross-check belongs); ``in_paper`` False marks a claim the paper does not make (printed
    with "(not in the paper)" in front).
    """

    claim: str
    outcome: str
    evidence: str
    qualifier: str = ""
    section: str = CROSS_CHECKS
    in_paper: bool = True

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOMES:
            raise ValueError(f"outcome = {self.outcome!r}: must be one of {OUTCOMES}")
        if self.section not in SECTIONS:
            raise ValueError(f"section = {self.section!r}: must be one of {SECTIONS}")

    @property
    def verdict(self) -> str:
        """The outcome with its qualifier, as the report prints it."""
        return self.outcome + self.qualifier

    @property
    def text(self) -> str:
        """The claim as the report prints it ("(not in the paper)" in front where so)."""
        return self.claim if self.in_paper else f"(not in the paper) {self.claim}"

    @property
    def reason(self) -> str:
        """Why the claim is not judged (its qualifier without the leading ": "); "" for a
        judged claim."""
        return self.qualifier.removeprefix(": ") if self.outcome == NOT_JUDGED else ""

    def row(self) -> str:
        """The claim's row of the report's Markdown table (a "|" in a cell escaped)."""
        cells = (c.replace("|", "\\|") for c in (self.text, self.verdict, self.evidence))
        return "| " + " | ".join(cells) + " |"

    def as_dict(self) -> dict[str, Any]:
        return {
            "claim": self.text,
            "outcome": self.outcome,
            "verdict": self.verdict,
            "evidence": self.evidence,
            "section": self.section,
            "in_paper": self.in_paper,
            "reason": self.reason,
        }

    def format(self) -> str:
        return f"{self.text}\n  {self.verdict}\n  {self.evidence}"


def by_section(claims: Sequence[Claim]) -> list[tuple[str, list[Claim]]]:
    """The claims grouped by :data:`SECTIONS`, in the paper's order (each group in the order
    given); empty sections left out."""
    return [(s, [c for c in claims if c.section == s]) for s in SECTIONS if any(
        c.section == s for c in claims
    )]  # fmt: skip


def steps(values: Sequence[float] | np.ndarray, tol: float = STEP_TOL) -> np.ndarray:
    """Each step of ``values`` as +1 (a rise beyond ``tol``), -1 (a fall beyond it) or 0.
    NaN (no threshold inside the window) counts as above every number: a step from a number
    to NaN is a rise, from NaN to a number a fall, from NaN to NaN flat."""
    v = np.asarray(values, dtype=float)
    a, b = v[:-1], v[1:]
    fa, fb = np.isfinite(a), np.isfinite(b)
    with np.errstate(invalid="ignore", over="ignore"):
        d = np.where(fa & fb, b - a, 0.0)
    out = np.where(d > tol, 1, np.where(d < -tol, -1, 0))
    out = np.where(fa & ~fb, 1, out)
    return np.where(~fa & fb, -1, out)


def rises(values: Sequence[float] | np.ndarray, tol: float = STEP_TOL) -> bool:
    """Whether a threshold rises at every step (:func:`steps`); a step from NaN to NaN (no
    threshold inside the window at either end) counts, since the threshold stays above the
    window."""
    v = np.asarray(values, dtype=float)
    none = ~np.isfinite(v)
    return bool(np.all((steps(v, tol) > 0) | (none[:-1] & none[1:])))
