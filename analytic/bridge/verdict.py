"""The verdict of a bridge assessment: per mode and for the bridge, at the file's crowd, under
the headline model (:mod:`analytic.bridge.headline`), with the spread over every model
(docs/bridge.md, the verdict).

Per mode it reads numbers only: the crowd N against the headline model's critical crowd N*
(stable for N < N*), the stationary peak acceleration of eq. (1) of
:mod:`analytic.bridge.comfort` with the damping the model leaves
(:func:`analytic.bridge.models.net_damping_rate`) for the comfort class, the least damping
ratio at which N is stable under it, the two readings of Hof's law side by side, and the
estimated inputs that move N* most (the sensitivity study's, where it ran).  A mode no
candidate model applies to, or whose crowd is not a number, is "not judged"; the bridge is
stable when every mode is, and not judged when any mode is not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from analytic.bridge.comfort import COMFORT_CLASSES, stationary_response
from analytic.bridge.headline import Headline
from analytic.bridge.models import moving_mass, net_damping_rate
from analytic.bridge.names import crowd_text, value_text
from analytic.bridge.onsets import ObservedOnset
from analytic.bridge.run_inputs import SynchronyLaw
from analytic.bridge.sensitivity import Sensitivity
from analytic.bridge.site import Bridge
from analytic.bridge.sobol import SobolIndices

__all__ = [
    "BEYOND",
    "BridgeVerdict",
    "DecidingInput",
    "ModeVerdict",
    "mode_verdict",
    "peak_acceleration",
    "short_class",
]

#: The comfort class of a mode with no stationary state (the linear model has no amplitude).
BEYOND = "beyond the linear range"
#: The deciding inputs listed per mode: the three an engineer should check first.
DECIDING = 3


def short_class(peak_acceleration: float) -> str:
    """CL1-CL4 for a peak lateral acceleration [m/s^2] (:data:`COMFORT_CLASSES`), or
    :data:`BEYOND` for an infinite one."""
    if math.isinf(peak_acceleration):
        return BEYOND
    name = next(c.name for c in COMFORT_CLASSES if peak_acceleration <= c.upper)
    return name[name.index("(") + 1 : name.index(")")]


@dataclass(frozen=True)
class DecidingInput:
    """An estimated input that moves the headline crowd: its value, the range it was varied
    over, the headline crowd at the range's two ends, and its Sobol total index (None where
    the variance-based study did not run)."""

    key: str
    value: Any
    low: Any
    high: Any
    crowds: tuple[float, float]
    total_index: float | None

    def as_dict(self) -> dict[str, Any]:
        return {
            "input": self.key,
            "value": self.value,
            "range": [self.low, self.high],
            "critical_pedestrians_range": [_num(c) for c in self.crowds],
            "sobol_total_index": self.total_index,
        }


def _num(x: float) -> float | None:
    return x if math.isfinite(x) else None


@dataclass(frozen=True)
class ModeVerdict:
    """One mode at the file's crowd under the headline model.

    Attributes
    ----------
    mode : str
    model : str
        The model read (the headline; the next in the rule's ranking where it does not
        apply to this mode).
    pedestrians : float
        The file's crowd on the mode [walkers].
    critical_pedestrians : float
        The model's critical crowd [walkers] (``inf``: none).
    critical_range : tuple of float or None
        Its least and largest value over each estimated input's range, one at a time (None:
        the sensitivity study did not run on this mode).
    by_model : dict
        Every model's critical crowd (the spread).
    observed : ObservedOnset or None
    peak_acceleration_m_s2 : float
        The stationary peak under the model (``inf``: no stationary state).
    required_damping_ratio : float
        The least structural damping ratio at which the crowd is stable under the model.
    damping_ratio : float
        The file's.
    laws_disagree : bool
        Whether Hof's two readings (kappa = 0, 1) give opposite verdicts at the crowd.
    deciding : tuple of DecidingInput
    """

    mode: str
    model: str
    pedestrians: float
    critical_pedestrians: float
    critical_range: tuple[float, float] | None
    by_model: dict[str, float]
    observed: ObservedOnset | None
    peak_acceleration_m_s2: float
    required_damping_ratio: float
    damping_ratio: float
    laws_disagree: bool
    deciding: tuple[DecidingInput, ...] = ()

    @property
    def stable(self) -> bool | None:
        """N < N* under the model (None: not judged, a crowd or N* that is not a number)."""
        n, crit = self.pedestrians, self.critical_pedestrians
        if math.isnan(n) or math.isnan(crit):
            return None
        return n < crit

    @property
    def comfort(self) -> str:
        """CL1-CL4, :data:`BEYOND` where unstable, "not judged" where the verdict is not."""
        if self.stable is None or math.isnan(self.peak_acceleration_m_s2):
            return "not judged"
        return BEYOND if not self.stable else short_class(self.peak_acceleration_m_s2)

    @property
    def models_range(self) -> tuple[float, float]:
        """The least and largest critical crowd over the models that apply."""
        v = [x for x in self.by_model.values() if not math.isnan(x)]
        return (min(v), max(v)) if v else (math.nan, math.nan)

    def as_dict(self) -> dict[str, Any]:
        o = self.observed
        lo, hi = self.models_range
        return {
            "mode": self.mode,
            "model": self.model,
            "stable": self.stable,
            "verdict": _word(self.stable),
            "pedestrians": self.pedestrians,
            "critical_pedestrians": _num(self.critical_pedestrians),
            "critical_pedestrians_range": (
                None if self.critical_range is None else [_num(c) for c in self.critical_range]
            ),
            "critical_pedestrians_models_range": [_num(lo), _num(hi)],
            "observed_onset_pedestrians": None if o is None else [o.stable, o.unstable],
            "comfort_class": self.comfort,
            "peak_acceleration_m_s2": _num(self.peak_acceleration_m_s2),
            "required_damping_ratio": self.required_damping_ratio,
            "damping_ratio": self.damping_ratio,
            "hof_laws_disagree": self.laws_disagree,
            "deciding_inputs": [d.as_dict() for d in self.deciding],
        }

    def format(self) -> str:
        """Three to five lines: the verdict, the spread, comfort and damping, Hof's two
        readings where they disagree, the inputs to check first."""
        crit = crowd_text(self.critical_pedestrians)
        if self.critical_range is not None:
            a, b = (crowd_text(c) for c in self.critical_range)
            crit += f" ({a}-{b} over the estimated inputs, one at a time)"
        spread = ", ".join(
            f"{m} {crowd_text(v)}"
            for m, v in sorted(self.by_model.items(), key=lambda kv: kv[1])
            if not math.isnan(v)
        )
        obs = self.observed
        seen = "" if obs is None else f"; observed onset {obs.stable:.0f}-{obs.unstable:.0f}"
        lines = [
            f"  {self.mode}: {_word(self.stable)} with {self.pedestrians:.0f} walkers under "
            f"{self.model}, critical crowd {crit}{seen}",
            f"    every model's critical crowd: {spread}",
            f"    comfort: {self.comfort}; damping ratio needed {self.required_damping_ratio:.3g} "
            f"(the file's {self.damping_ratio:.3g})",
        ]
        if self.laws_disagree:
            rel, ab = (self.by_model[f"macdonald_{k}"] for k in ("relative", "absolute"))
            lines.append(
                f"    Hof's two readings DISAGREE: relative velocity (kappa = 0) {crowd_text(rel)}, "
                f"absolute (kappa = 1) {crowd_text(ab)} against {self.pedestrians:.0f} walkers"
            )
        lines.append(f"    check first: {_deciding_text(self.deciding)}")
        return "\n".join(lines)


def _deciding_text(deciding: tuple[DecidingInput, ...]) -> str:
    if not deciding:
        return "not studied (run with --sensitivity)"
    cells = []
    for d in deciding:
        t = "" if d.total_index is None else f", Sobol total {d.total_index:.2f}"
        cells.append(
            f"{d.key} = {value_text(d.value)} (range {value_text(d.low)}-{value_text(d.high)}: critical crowd "
            f"{crowd_text(d.crowds[0])}-{crowd_text(d.crowds[1])}{t})"
        )
    return "; ".join(cells)


def _word(stable: bool | None) -> str:
    return "not judged" if stable is None else ("stable" if stable else "UNSTABLE")


def peak_acceleration(
    b: Bridge, model: str, s: SynchronyLaw | None, n: float, force_per_walker: float
) -> float:
    """The stationary peak acceleration under ``model`` [m/s^2], the worst over the mode's
    gammas (``inf`` where the model leaves no damping)."""
    eta, w = net_damping_rate(b, model, s, n)
    if not eta > 0:
        return math.inf
    return max(
        stationary_response(
            force_per_walker * n, b.modal_mass_kg, w, eta, b.Omega, g
        ).peak_acceleration_m_s2
        for g in b.gammas
    )


def _needed(b: Bridge, model: str, s: SynchronyLaw | None, n: float) -> float:
    """The least damping ratio at which ``n`` walkers are stable under ``model``: eta_net is
    linear in zeta with slope 2 omega M / (M + p N m_p), so
    zeta_needed = zeta - eta_net (M + p N m_p) / (2 omega M), and 0 where the walkers damp."""
    eta, _ = net_damping_rate(b, model, s, n)
    cm = b.crowd_mode()
    share = moving_mass(b, model, n) / cm.modal_mass_kg
    return max(0.0, b.damping_ratio - eta * share / (2.0 * cm.omega))


def _deciding(
    model: str, sensitivity: Sensitivity | None, sobol: tuple[SobolIndices, ...] | None
) -> tuple[DecidingInput, ...]:
    """The inputs that move ``model`` most: by Sobol total index where it ran for the model,
    else by one-at-a-time swing."""
    if sensitivity is None or model not in sensitivity.base:
        return ()
    totals: dict[str, float] = next(
        (dict(zip(s.inputs, s.total_order, strict=True)) for s in sobol or () if s.model == model),
        {},
    )
    rows = {r.range.key: r for r in sensitivity.rows}
    order = (
        sorted(totals, key=lambda k: -totals[k])
        if totals
        else [k for k, _ in sensitivity.ranking(model)]
    )
    out = []
    for k in order[:DECIDING]:
        r = rows[k]
        ends = r.critical_pedestrians.get(model, (math.nan, math.nan))
        out.append(DecidingInput(k, r.range.value, r.range.low, r.range.high, ends, totals.get(k)))
    return tuple(out)


def _critical_range(model: str, sensitivity: Sensitivity | None) -> tuple[float, float] | None:
    crowds = [] if sensitivity is None else sensitivity.crowds(model)
    return (min(crowds), max(crowds)) if crowds else None


def mode_verdict(
    bridge: Bridge,
    headline: Headline,
    by_model: dict[str, float],
    synchrony: SynchronyLaw | None,
    force_per_walker_n: float,
    *,
    observed: ObservedOnset | None = None,
    sensitivity: Sensitivity | None = None,
    sobol: tuple[SobolIndices, ...] | None = None,
) -> ModeVerdict:
    """The verdict on one mode (module docstring): ``by_model`` its models' critical crowds,
    ``force_per_walker_n`` the coherent force per walker on it [N], ``sensitivity`` and
    ``sobol`` the studies of this mode where they ran."""
    n = bridge.pedestrians
    model = next((m for m in headline.ranking if not math.isnan(by_model.get(m, math.nan))), "")
    crit = by_model.get(model, math.nan)
    stable = {k: n < by_model.get(f"macdonald_{k}", math.nan) for k in ("relative", "absolute")}
    known = all(not math.isnan(by_model.get(f"macdonald_{k}", math.nan)) for k in stable)
    judged = bool(model) and not math.isnan(n)
    return ModeVerdict(
        mode=bridge.mode,
        model=model or "none",
        pedestrians=n,
        critical_pedestrians=crit,
        critical_range=_critical_range(model, sensitivity) if judged else None,
        by_model=dict(by_model),
        observed=observed,
        peak_acceleration_m_s2=peak_acceleration(bridge, model, synchrony, n, force_per_walker_n)
        if judged
        else math.nan,
        required_damping_ratio=_needed(bridge, model, synchrony, n) if judged else math.nan,
        damping_ratio=bridge.damping_ratio,
        laws_disagree=known and stable["relative"] != stable["absolute"],
        deciding=_deciding(model, sensitivity, sobol) if judged else (),
    )


@dataclass(frozen=True)
class BridgeVerdict:
    """The bridge's verdict: every mode's, and the headline model's choice."""

    bridge: str
    headline: Headline
    modes: tuple[ModeVerdict, ...]

    @property
    def stable(self) -> bool | None:
        """Every mode stable (None: a mode not judged, or no mode)."""
        v = [m.stable for m in self.modes]
        if not v or any(x is None for x in v):
            return None
        return all(v)

    @property
    def governing(self) -> ModeVerdict | None:
        """The mode with the least margin N* / N."""
        judged = [m for m in self.modes if m.stable is not None and m.pedestrians > 0]
        return min(judged, key=lambda m: m.critical_pedestrians / m.pedestrians, default=None)

    @property
    def comfort(self) -> str:
        """The worst comfort class over the modes."""
        order = ["CL1", "CL2", "CL3", "CL4", BEYOND]
        seen = [m.comfort for m in self.modes if m.comfort in order]
        return max(seen, key=order.index, default="not judged")

    def as_dict(self) -> dict[str, Any]:
        """The JSON ``verdict``."""
        g = self.governing
        return {
            "stable": self.stable,
            "verdict": _word(self.stable),
            "comfort_class": self.comfort,
            "governing_mode": None if g is None else g.mode,
            "headline": self.headline.as_dict(),
            "modes": [m.as_dict() for m in self.modes],
        }

    def first_line(self) -> str:
        g = self.governing
        if g is None:
            return f"VERDICT {self.bridge}: not judged (no mode has a model that applies)"
        lo, hi = g.models_range
        return (
            f"VERDICT {self.bridge}: {_word(self.stable)} with {g.pedestrians:.0f} walkers "
            f"(mode {g.mode!r}: critical crowd {crowd_text(g.critical_pedestrians)} under the headline "
            f"model {g.model}, {crowd_text(lo)}-{crowd_text(hi)} over all models); comfort: {self.comfort}"
        )

    def format(self) -> str:
        return "\n".join(
            [self.first_line(), *(m.format() for m in self.modes), self.headline.format()]
        )
