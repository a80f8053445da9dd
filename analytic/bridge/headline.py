"""The headline model of a bridge assessment, chosen by a stated rule from the observed onsets
(docs/bridge.md, the verdict).

The seven models of :data:`analytic.bridge.models.MODELS` predict critical crowds up to five
times apart on the same span.  The verdict reads one of them, the **headline model**, chosen
from the onsets the package holds (and those of the file assessed) by this rule:

1. *Evidence.*  An onset is evidence when both ends of its bracket have a source (neither is
   UNSOURCED).  An onset is no evidence for a model whose inputs were fitted to it (the
   mode's ``onset_fitted_models``: Strogatz et al.'s C was fitted to the Millennium Bridge's
   north span), and that model is scored on the other onsets only.
2. *Score.*  A model's miss at an onset is its log distance to the observed bracket,
   d = max(0, ln(N_s / N), ln(N / N_u)) for a prediction N against the bracket [N_s, N_u]
   (0 inside it, ``inf`` where the model predicts no onset); its score is the root mean
   square of d over its evidence.  A log distance because the models are wrong by factors,
   not by walkers.
3. *Choice.*  The candidate with the least score; a tie goes to the smaller critical crowd
   on the mode assessed (the more conservative).  ``macdonald`` (the file's own kappa) is
   not a candidate: it is one of the two readings of Hof's law, which are.  With no model
   scored (no evidence outside the models' own fits), the headline is the most
   conservative model on the mode assessed, and the choice says so.

Each model's **calibration factor** is the observed over the predicted crowd, the geometric
mean over the sourced onsets (those it was fitted to counted, and said), with the range of the brackets' ends (widened by a t-interval on the
mean for two onsets or more): reported beside the model, never applied.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from scipy.stats import t as student_t

from analytic.bridge.models import MODELS
from analytic.bridge.onsets import OnsetRow

__all__ = ["CANDIDATES", "RULE", "Calibration", "Headline", "choose_headline", "miss"]

#: The rule in three lines, as the JSON and the report print it.
RULE = (
    "evidence: sourced onsets (both ends of the bracket), less those a model's inputs were "
    "fitted to",
    "score: root mean square over the evidence of the log distance from the predicted crowd "
    "to the observed bracket (0 inside it)",
    "choice: the least score (ties: the smaller crowd); with no evidence, the most "
    "conservative model",
)
#: The models the rule chooses among (``macdonald`` is one of its two readings).
CANDIDATES = tuple(m for m in MODELS if m != "macdonald")


def miss(predicted: float, stable: float, unstable: float) -> float:
    """The log distance of a predicted critical crowd to an observed bracket (rule 2): 0
    inside it, ``inf`` for no prediction (``inf``), ``nan`` where the model does not apply."""
    if math.isnan(predicted):
        return math.nan
    if math.isinf(predicted) or predicted <= 0:
        return math.inf
    return max(0.0, math.log(stable / predicted), math.log(predicted / unstable))


@dataclass(frozen=True)
class Calibration:
    """A model's observed / predicted crowd over ``onsets`` sourced onsets (``fitted`` of them
    the model's inputs were fitted to): ``factor`` (geometric mean) and its range
    ``low``-``high`` (module docstring); not applied anywhere."""

    factor: float
    low: float
    high: float
    onsets: int
    fitted: int = 0

    def as_dict(self) -> dict[str, Any]:
        return {
            "factor": self.factor,
            "range": [self.low, self.high],
            "onsets": self.onsets,
            "fitted_onsets": self.fitted,
        }


def _calibration(rows: Sequence[OnsetRow], model: str) -> Calibration | None:
    pairs = [
        (r.observed, r.predicted[model])
        for r in rows
        if math.isfinite(r.predicted.get(model, math.nan)) and r.predicted[model] > 0
    ]
    if not pairs:
        return None
    logs = [math.log(o.middle / n) for o, n in pairs]
    lo = sum(math.log(o.stable / n) for o, n in pairs) / len(pairs)
    hi = sum(math.log(o.unstable / n) for o, n in pairs) / len(pairs)
    mean = sum(logs) / len(logs)
    if len(logs) > 1:
        sd = math.sqrt(sum((x - mean) ** 2 for x in logs) / (len(logs) - 1))
        half = float(student_t.ppf(0.975, len(logs) - 1)) * sd / math.sqrt(len(logs))
        lo, hi = min(lo, mean - half), max(hi, mean + half)
    fitted = sum(model in r.observed.fitted for r in rows)
    return Calibration(math.exp(mean), math.exp(lo), math.exp(hi), len(pairs), fitted)


@dataclass(frozen=True)
class Headline:
    """The headline model and why (module docstring).

    Attributes
    ----------
    model : str
        The model chosen (one of :data:`CANDIDATES`).
    reason : str
        The rule's outcome in a sentence.
    scores : dict
        Candidate -> its score (rule 2; ``nan``: no evidence for it).
    evidence : dict
        Candidate -> the onsets ("bridge, mode") scored.
    excluded : dict
        Candidate -> the onsets left out for it (fitted to them, or unsourced).
    calibration : dict
        Model -> :class:`Calibration` over its evidence (None: none).
    ranking : tuple of str
        Every candidate in the rule's order: scored ones by score, then the rest by crowd.
    """

    model: str
    reason: str
    scores: dict[str, float]
    evidence: dict[str, tuple[str, ...]]
    excluded: dict[str, tuple[str, ...]]
    calibration: dict[str, Calibration | None] = field(default_factory=dict)
    ranking: tuple[str, ...] = ()

    def as_dict(self) -> dict[str, Any]:
        """The JSON ``verdict.headline``."""
        return {
            "model": self.model,
            "reason": self.reason,
            "rule": list(RULE),
            "scores": {m: (s if math.isfinite(s) else None) for m, s in self.scores.items()},
            "evidence": {m: list(v) for m, v in self.evidence.items()},
            "excluded": {m: list(v) for m, v in self.excluded.items()},
            "calibration": {
                m: (c.as_dict() if c is not None else None) for m, c in self.calibration.items()
            },
            "ranking": list(self.ranking),
        }

    def format(self) -> str:
        cells = []
        for m in self.ranking:
            s = self.scores[m]
            c = self.calibration.get(m)
            cal = "" if c is None else f", calibration {c.factor:.2f} [{c.low:.2f}, {c.high:.2f}]"
            score = "no evidence" if math.isnan(s) else f"score {s:.2f}"
            cells.append(f"{m} ({score}{cal})")
        return f"headline model {self.model}: {self.reason}; " + ", ".join(cells)


def _label(r: OnsetRow) -> str:
    return f"{r.bridge}, {r.mode}"


def choose_headline(rows: Sequence[OnsetRow], crowds: dict[str, float]) -> Headline:
    """The headline model by the rule of the module docstring, from the observed onsets
    ``rows`` (each with every model's prediction) and the assessed mode's critical ``crowds``
    by model (for ties and the fallback; ``nan`` where a model does not apply)."""
    scores, evidence, excluded, calibration = {}, {}, {}, {}
    for m in CANDIDATES:
        usable = [r for r in rows if r.observed.sourced and m not in r.observed.fitted]
        usable = [r for r in usable if not math.isnan(r.predicted.get(m, math.nan))]
        evidence[m] = tuple(_label(r) for r in usable)
        excluded[m] = tuple(_label(r) for r in rows if r not in usable)
        d = [miss(r.predicted[m], r.observed.stable, r.observed.unstable) for r in usable]
        scores[m] = math.sqrt(sum(x * x for x in d) / len(d)) if d else math.nan
        calibration[m] = _calibration([r for r in rows if r.observed.sourced], m)
    applies = [m for m in CANDIDATES if not math.isnan(crowds.get(m, math.nan))]

    def crowd(m: str) -> float:
        return crowds.get(m, math.inf)

    scored = sorted(
        (m for m in applies if not math.isnan(scores[m])), key=lambda m: (scores[m], crowd(m))
    )
    rest = sorted((m for m in applies if m not in scored), key=crowd)
    ranking = tuple(scored + rest)
    if not ranking:
        raise ValueError("no model applies to the mode assessed")
    if scored:
        best = scored[0]
        n = len(evidence[best])
        reason = (
            f"closest to the observed onsets (root mean square log distance {scores[best]:.2f} "
            f"over {n} sourced onset{'s' if n != 1 else ''} its inputs were not fitted to)"
        )
    else:
        best = rest[0]
        reason = (
            "the most conservative model (no sourced onset outside the models' own fits "
            "scores any model)"
        )
    return Headline(best, reason, scores, evidence, excluded, calibration, ranking)
