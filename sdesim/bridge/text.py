"""The text report of a bridge assessment (``sdesim bridge``): the selected mode under the
paper's model alone, then every mode's three critical crowds, comfort and checks."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from analytic.bridge import LOCK_IN_ACCELERATION, Bridge, ModeAssessment
from sdesim.bridge.crowd import CriticalCrowdCheck
from sdesim.bridge.onset import CrowdSweep
from sdesim.bridge.walkers import WalkerCheck

if TYPE_CHECKING:
    from sdesim.bridge.report import BridgeReport

__all__ = ["report_text"]


def _selected(r: BridgeReport) -> list[str]:
    """The selected mode under the paper's model alone, and its danger map."""
    b, a = r.bridge, r.assessment
    co = a.coefficients
    lines = [
        f"{b.name}, mode {b.mode!r}: lateral mode {a.lateral_frequency_hz:.3f} Hz "
        f"(omega = {co['omega']:.4g} rad/s), eta = {co['eta']:.4g} 1/s, b = {co['b']:.4g}, "
        f"eps3 = {co['eps3']:.4g} rad/s^2",
        f"crowd: {b.pedestrians:g} pedestrians stepping at {b.step_frequency_hz:g} Hz "
        f"(Omega = {b.Omega:.4g} rad/s)",
        "the paper's model alone (no pedestrian damping):",
        f"{'gamma':>6} {'growth rate':>12} {'verdict':>9} {'b_crit':>9} {'critical N_p':>13}",
    ]
    for v in a.verdicts:
        bc = "-" if v.b_crit is None else f"{v.b_crit:.4g}"
        nc = "-" if v.critical_pedestrians is None else f"{v.critical_pedestrians:.0f}"
        verdict = "stable" if v.stable else "UNSTABLE"
        lines.append(f"{v.gamma:6g} {v.growth_rate:+12.4e} {verdict:>9} {bc:>9} {nc:>13}")
    lo, hi = a.dangerous_band_hz
    inside = "inside" if a.in_dangerous_band else "outside"
    lines.append(
        f"dangerous lateral band {lo:.2f}-{hi:.2f} Hz (omega = Omega/2 for 0.7-1.2 Hz steps): "
        f"this mode is {inside} it"
    )
    lines.append(r.danger.format(0))
    return lines


def _by_model(b: Bridge, by: dict[str, float]) -> str:
    """One mode's critical crowd under each model, in one line."""

    def n(x: float) -> str:
        return "n/a" if math.isnan(x) else ("none" if math.isinf(x) else f"{x:.0f}")

    cells = ", ".join(f"{k} {n(v)}" for k, v in by.items())
    kappa = b.walkers.absolute_share
    return (
        f"    critical crowd by model: {cells} (walker_model = {b.walker_model!r}; "
        f"macdonald: kappa = {kappa:g})"
    )


def _mode(
    m: ModeAssessment,
    check: CriticalCrowdCheck | None,
    walkers: WalkerCheck | None,
    sweep: CrowdSweep | None,
) -> list[str]:
    """One mode's three critical crowds, its check, and the file's crowd on it."""
    b, crit = m.bridge, m.critical_pedestrians
    g0 = next(iter(crit))
    lo_g, hi_g = min(crit.values()), max(crit.values())
    gammas = ", ".join(f"{g:g}" for g in crit)
    lines = [
        f"  {b.mode}: {b.model.omega / (2 * math.pi):.3f} Hz, M = {b.modal_mass_kg:.4g} kg, "
        f"zeta = {b.damping_ratio:.4g}, k = {b.pedestrian_k:g} N s/m",
        f"    Arup (8 pi f zeta M / k, p = {b.participation:g}): {m.arup_critical_pedestrians:.1f}",
        f"    this model with the walkers' damping: {lo_g:.2f}-{hi_g:.2f} over gamma = {gammas} "
        f"({crit[g0]:.2f} at gamma = {g0:g})" + ("" if check is None else f"; {check.format()}"),
    ]
    if walkers is not None:
        lines.append(f"    {walkers.format()}")
    if sweep is not None:
        lines.append(f"    {sweep.format()}")
    acc = m.peak_acceleration
    stable = all(x < 0 for x in m.growth_rate.values())
    acc_txt = (
        "no stationary response (unstable)"
        if not math.isfinite(acc)
        else f"peak acceleration {acc:.3g} m/s^2 ({m.comfort_class}; lock-in trigger "
        f"{LOCK_IN_ACCELERATION:g} m/s^2 {'reached' if m.lock_in else 'not reached'}), "
        f"peak displacement {m.peak_displacement_mm[m.worst_gamma]:.3g} mm"
    )
    lines.append(
        f"    with {m.pedestrians:g} walkers: {'stable' if stable else 'UNSTABLE'}; {acc_txt}; "
        f"damping ratio needed {max(m.required_damping_ratio.values()):.4g}"
    )
    if b.unsourced:
        lines.append(f"    UNSOURCED inputs: {', '.join(b.unsourced)}")
    return lines


def report_text(r: BridgeReport) -> str:
    """The whole text report of :class:`~sdesim.bridge.report.BridgeReport`."""
    lines = [
        *_selected(r),
        "",
        "every mode: critical crowds (walkers) of three models, and the file's crowd",
    ]
    by_model = r.by_model or tuple({} for _ in r.modes)
    for m, check, walkers, by in zip(r.modes, r.checks, r.walkers, by_model, strict=True):
        on_it = r.sweep is not None and r.sweep.mode == m.bridge.mode
        lines += _mode(m, check, walkers, r.sweep if on_it else None)
        if by:
            lines.append(_by_model(m.bridge, by))
    rest = [k for k in r.file.unsourced if not any(k in m.bridge.unsourced for m in r.modes)]
    if rest:
        lines.append(f"UNSOURCED inputs of the synchrony model and the response: {', '.join(rest)}")
    if r.file.stale_sources:
        lines.append(
            "STALE source entries (for keys the file does not give): "
            + ", ".join(r.file.stale_sources)
        )
    if r.response is not None:
        lines.append(r.response.format())
    return "\n".join(lines + _studies(r))


def _studies(r: BridgeReport) -> list[str]:
    """The observed onsets against each model, the fragility curves and the sensitivity."""
    lines = []
    if r.onsets is not None:
        lines += ["", "observed onsets against each model:", r.onsets.format()]
    if r.fragility is not None:
        lines += ["", r.fragility.format()]
    if r.sensitivity is not None:
        lines += ["", r.sensitivity.format()]
    for s in r.sobol or ():
        if s.inputs:
            pairs = sorted(zip(s.inputs, s.total_order, strict=True), key=lambda x: -x[1])
            cells = ", ".join(f"{k} {t:.2f}" for k, t in pairs)
            lines.append(f"  Sobol total indices of 1/N ({s.model}): {cells}")
        else:
            lines.append(f"  Sobol ({s.model}): {s.reason}")
    return lines
