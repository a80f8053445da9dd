"""What a growth-rate interval is made of: its error budget, and the window's part measured
from the run (docs/estimators.md, "The error budget").

A Monte Carlo growth rate is the least-squares slope of a log-moment curve over a window
``[t1, t2]``. Its error has four parts, each a half-width [1/time], and the 95% interval is the
rate plus and minus their sum:

``sampling``
    The paths' own scatter: ``t_{0.975, dof} se`` (the jackknife over batches, or the spread
    over cloning groups).
``window``
    The transient left in the window (docs/estimators.md, "The window"): where ``E[Q](t) = sum_k c_k e^{l_k t} p_k(t)`` the window's slope is ``l_1 + d`` with
    ``d`` the slope of ``log(1 + sum_{k>1} ...)``, which more paths do not shrink.
    :func:`window_part` measures it from the run (below).
``step``
    The time step's bias (:mod:`sdesim.driver.steps`).
``fit``
    The resolution of the Floquet-form fit at gamma = 0 where that form holds
    (:data:`sdesim.periodic_fit.RESOLUTION`).

The window's part: the transient model
    Over the window the local slope of the curve is modelled as ``l_1 + a e^{-g (t - t1)}``:
    the slowest mode left, ``g`` its gap to the top. The slope of the window's first half less
    that of its second, the drift ``D``, is then ``a`` times a known function of ``x = g W``
    (``W = t2 - t1``), and so is the whole window's bias ``B``: their ratio ``R(x) = B / D``
    (:func:`transient_ratios`, computed with the very least-squares operator the estimate
    uses) falls from ``2.0`` at ``x = 1`` to ``0.26`` as ``x -> infinity``. ``x`` is read
    from the window's thirds: their slopes' successive differences have the ratio
    ``rho(x)``, which for a decaying mode lies in ``(0, 1)``.

    The part is ``R(x) * max(0, |D| - 2 se_D)``: the drift beyond its own sampling band (a
    drift within ``2 se_D`` cannot be told from the paths' scatter, which the sampling part
    carries), scaled to the bias it implies. ``x`` is taken at the upper end of ``rho``'s
    band (``rho + 2 se_rho``, the slower transient, the larger ``R``), and where the thirds do
    not show one decaying mode (the first difference within its band, or ``rho`` outside
    ``(0, 1)``: an oscillating or accelerating transient) at ``x = 1`` (:data:`SLOWEST`),
    the slowest transient a window can tell from the rate itself.

    What it cannot see: a transient much slower than the window (``x << 1``) bends the curve
    by too little to measure over it (``D ~ B x / 2``). Such a run's rate is the window's
    slope, not the limit; a longer run (``t_end``) is the cure, and precision runs grow it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "ErrorBudget",
    "STEP_NOT_MEASURED",
    "window_budget",
    "PARTS",
    "SLOWEST",
    "FASTEST",
    "SIGNIFICANCE",
    "Drifts",
    "transient_ratios",
    "window_part",
]

#: The budget's parts, in the order the JSON gives them.
PARTS = ("sampling", "window", "step", "fit")
#: ``x = g W`` of the slowest transient the window resolves: one e-fold over the window. Below
#: it the drift is less than half the bias it leaves (module docstring), and the ratio
#: ``R(1) = 2`` is the largest the window's part uses.
SLOWEST = 1.0
#: ``x`` of the fastest transient the ratios are tabulated to: at ``x = 50`` it has decayed by
#: ``e^-50`` within the window and ``R`` is at its limit (0.26) to three digits.
FASTEST = 50.0
#: How many standard errors of a drift count as sampling (two: the 95% band of a normal; the
#: sampling part already covers the scatter inside it).
SIGNIFICANCE = 2.0

#: The step part's description until the driver measures it (:mod:`sdesim.driver.steps`).
STEP_NOT_MEASURED = "not measured by the estimator (the run's driver adds the step's bias)"


@dataclass(frozen=True)
class ErrorBudget:
    """The parts of a growth rate's 95% half-width, each [1/time], and how each was measured.

    Attributes
    ----------
    sampling, window, step, fit : the parts (module docstring); each >= 0.
    how : per part, how it was measured (a sentence; a part not measured says why).
    """

    sampling: float
    window: float = 0.0
    step: float = 0.0
    fit: float = 0.0
    how: dict[str, str] = field(default_factory=dict, compare=False)

    @property
    def total(self) -> float:
        """The half-width they sum to."""
        return self.sampling + self.systematic

    @property
    def systematic(self) -> float:
        """The parts that more paths cannot shrink (the JSON's ``systematic``)."""
        return self.window + self.step + self.fit

    def largest(self) -> tuple[str, float]:
        """The largest part and its size."""
        return max(((p, float(getattr(self, p))) for p in PARTS), key=lambda kv: kv[1])

    def with_part(self, part: str, value: float, how: str) -> ErrorBudget:
        """This budget with ``part`` set to ``value`` (measured as ``how`` says)."""
        from dataclasses import replace

        return replace(self, **{part: float(value)}, how={**self.how, part: how})

    def as_dict(self) -> dict[str, Any]:
        """``{'sampling', 'window', 'step', 'fit'}`` and ``how`` (what the JSON carries)."""
        out: dict[str, Any] = {p: float(getattr(self, p)) for p in PARTS}
        out["how"] = {p: self.how[p] for p in PARTS if p in self.how}
        return out

    def format(self) -> str:
        """The largest part in words (what ``format()`` of a result prints)."""
        part, value = self.largest()
        share = value / self.total if self.total > 0 else float("nan")
        text = f"largest error part: {part} {value:.2g} ({share:.0%} of the half-width)"
        if part in self.how:
            text += f": {self.how[part]}"
        return text


@dataclass(frozen=True)
class Drifts:
    """A slope's sub-window differences, each with its standard error [1/time].

    Attributes
    ----------
    halves, halves_se : the first half's slope less the second's (``D``).
    thirds, thirds_se : ``(s1 - s2, s2 - s3)`` of the window's thirds, and their errors.
    """

    halves: float
    halves_se: float
    thirds: tuple[float, float]
    thirds_se: tuple[float, float]


def _ls_slopes(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The least-squares slope on ``t`` of every row of ``y`` (shape ``(rows, len(t))``)."""
    tc = t - t.mean()
    return ((y - y.mean(axis=1, keepdims=True)) @ tc) / (tc @ tc)


def transient_ratios(
    t: np.ndarray, xs: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(x, rho(x), R(x))`` of the transient model on the window's grid ``t`` (module
    docstring), ``x`` on a geometric grid from :data:`SLOWEST` to :data:`FASTEST`; ``rho``
    NaN on a window too short for thirds (:data:`sdesim.slopes.MIN_THIRDS`).

    The model's curve ``y(t) = (1 - e^{-x s}) / x``, ``s = (t - t1) / W``, has the local slope
    ``e^{-x s}``; its slopes over the window, its halves and its thirds (split as
    :func:`sdesim.slopes.halves` and :func:`sdesim.slopes.thirds` split the mask) give ``B``,
    ``D`` and the thirds' differences. ``R = B / D``, ``rho`` the ratio of the differences.
    Every ``x``'s curve is one row of a matrix, its slopes one product a sub-window.
    """
    from sdesim.slopes import MIN_THIRDS, halves, thirds

    t = np.asarray(t, dtype=float)
    xs = np.geomspace(SLOWEST, FASTEST, 64) if xs is None else np.asarray(xs, dtype=float)
    s = (t - t[0]) / (t[-1] - t[0])
    full = np.ones(t.size, dtype=bool)
    h1, h2 = halves(full)
    y = -np.expm1(-xs[:, None] * s) / xs[:, None]  # (x, t)
    bias = _ls_slopes(t, y)
    drift = _ls_slopes(t[h1], y[:, h1]) - _ls_slopes(t[h2], y[:, h2])
    ratio = bias / drift
    if t.size < MIN_THIRDS:  # thirds too short to hold a slope: no ratio to read
        return xs, np.full(xs.size, np.nan), ratio
    st = [_ls_slopes(t[m], y[:, m]) for m in thirds(full)]
    return xs, (st[1] - st[2]) / (st[0] - st[1]), ratio


def window_part(drifts: Drifts, t: np.ndarray) -> tuple[float, str]:
    """The window's part of the error budget and how it was measured (module docstring).

    ``drifts`` of the estimate's curve over the window whose grid points are ``t``. NaN drifts
    (a curve that could not be fitted) give NaN, so that no interval is narrower than its
    evidence.
    """
    d, d_se = drifts.halves, drifts.halves_se
    if not (np.isfinite(d) and np.isfinite(d_se)):
        return float("nan"), "not measured: the window's drift is not finite"
    excess = abs(d) - SIGNIFICANCE * d_se
    if excess <= 0:
        return 0.0, (
            f"drift between the window's halves {d:+.2g} within {SIGNIFICANCE:g} of its "
            f"standard errors ({d_se:.2g}): no transient beyond the sampling part"
        )
    xs, rho, ratio = transient_ratios(t)
    (d1, d2), (s1, s2) = drifts.thirds, drifts.thirds_se
    one_mode = abs(d1) > SIGNIFICANCE * s1 and np.isfinite(d2) and np.isfinite(s2)
    r_hi = (np.sign(d1) * d2 + SIGNIFICANCE * s2) / abs(d1) if one_mode else np.nan
    if one_mode and 0.0 < np.sign(d1) * d2 / abs(d1) < 1.0:
        # rho falls with x: the band's upper end is the slowest transient the thirds allow
        x = float(np.interp(-min(r_hi, rho[0]), -rho, xs))
        why = f"the thirds' ratio {d2 / d1:.2f} (+{SIGNIFICANCE:g} se: x = g W >= {x:.2g})"
    else:
        x = SLOWEST
        why = "the thirds show no single decaying mode: the slowest resolved, x = g W = 1"
    r = float(np.interp(x, xs, ratio))
    return r * excess, (
        f"drift between the window's halves {d:+.2g} (se {d_se:.2g}) beyond its "
        f"{SIGNIFICANCE:g}-se band, times R = {r:.2f}, the bias per drift of a transient "
        f"e^(-g t) with {why}"
    )


def window_budget(
    fit: Any,
    center: Any,
    spread: Any,
    q: float,
    t: np.ndarray,
    sampled: str,
) -> ErrorBudget:
    """The error budget of a window fit (:class:`sdesim.slopes.WindowFit`), but for the step's
    part, which the driver adds: ``center(v)`` is the estimate of a quantity ``v`` given per
    curve, ``spread(v)`` its standard error, ``q`` the t quantile, ``t`` the window's grid,
    ``sampled`` the sampling part's description."""
    se = float(spread(fit.slopes))
    budget = ErrorBudget(q * se, how={"sampling": sampled, "step": STEP_NOT_MEASURED})
    if fit.periodic:
        from sdesim.periodic_fit import RESOLUTION

        return budget.with_part(
            "fit", RESOLUTION, "resolution of the fit of the Floquet form of E[Q], which holds"
        ).with_part("window", 0.0, "the Floquet form of E[Q] holds: no transient is left")
    drifts = Drifts(
        float(center(fit.halves)),
        float(spread(fit.halves)),
        (float(center(fit.thirds[:, 0])), float(center(fit.thirds[:, 1]))),
        (float(spread(fit.thirds[:, 0])), float(spread(fit.thirds[:, 1]))),
    )
    part, how = window_part(drifts, t)
    return budget.with_part("window", part, how).with_part("fit", 0.0, "no form fitted")
