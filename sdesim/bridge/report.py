"""The bridge assessment as one report (docs/bridge.md): :func:`assess_bridge` reads a bridge
file and runs every piece, :class:`BridgeReport` holds the results with its ``as_dict()``
(what ``sdesim bridge --json`` prints) and ``format()`` (the text report: the selected mode
under the paper's model alone, then every mode's three critical crowds, comfort and checks)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from analytic.bridge import (
    LOCK_IN_ACCELERATION,
    Assessment,
    Bridge,
    BridgeFile,
    ComfortCurve,
    DangerMap,
    ModeAssessment,
    assess,
    assess_mode,
    danger_map,
    read_bridge_file,
)
from analytic.bridge.headline import Headline, choose_headline
from analytic.bridge.models import CLOSED_FORM_MODELS, MODELS, critical_pedestrians_by_model
from analytic.bridge.onsets import OnsetTable, observed_onsets, onset_rows
from analytic.bridge.sensitivity import Sensitivity, one_at_a_time
from analytic.bridge.sobol import (
    SAMPLES,
    SOBOL_MODELS,
    SobolIndices,
    check_samples,
    sobol_study,
)
from analytic.bridge.verdict import BridgeVerdict, mode_verdict
from sdesim.bridge.crowd import CriticalCrowdCheck, critical_pedestrians_mc
from sdesim.bridge.evidence import evidence
from sdesim.bridge.fragility import Fragility, crowds_to_pass, fragility_curves
from sdesim.bridge.onset import CrowdSweep, crowd_sweep
from sdesim.bridge.response import BridgeResponse, bridge_response
from sdesim.bridge.synchrony import SynchronyModel
from sdesim.bridge.walkers import WalkerCheck, critical_pedestrians_walkers

__all__ = ["BridgeReport", "Studies", "assess_bridge"]


@dataclass(frozen=True)
class BridgeReport:
    """Everything ``sdesim bridge`` finds for one bridge file.

    Attributes
    ----------
    file : BridgeFile
        The file as read, with the source of every input.
    bridge : Bridge
        The selected mode (``mode``, or the first): the top-level keys are for it.
    assessment : Assessment
        The paper's model alone on the selected mode: verdicts and critical crowds per gamma.
    danger : DangerMap
        The selected mode's danger map over lateral frequencies, at its first gamma.
    modes : tuple of ModeAssessment
        Every mode under the file's crowd: the three models' critical crowds, comfort.
    checks : tuple of (CriticalCrowdCheck or None)
        Per mode, the Monte Carlo check of the combined critical crowd on eq. (8) with
        eta_eff (None: not run).
    walkers : tuple of (WalkerCheck or None)
        Per mode, the check walker by walker, independent of eta_eff (None: not run, or a mode
        whose shape phi(x) the file does not name).
    sweep : CrowdSweep or None
        The synchrony model's crowd sweep on ``sweep.mode`` (None: not run, or no table).
    response : BridgeResponse or None
        The selected mode's forced response (None: not run).
    comfort : ComfortCurve
        The selected mode's peak acceleration as the crowd grows (the PDF's panel b).
    by_model : tuple of dict
        Per mode, each model's critical crowd (:mod:`analytic.bridge.models`; ``inf`` none,
        ``nan`` does not apply).
    onsets : OnsetTable or None
        The observed onsets against each model (None: the file records none).
    fragility : Fragility or None
        The selected mode's fragility curves (None: not run, ``--fragility``).
    sensitivity : Sensitivity or None
        The selected mode's one-at-a-time study (None: not run, ``--sensitivity``).
    other_sensitivity : tuple of Sensitivity
        Every other mode's, over its own estimated inputs, for the headline model alone
        (what its verdict reads).
    sobol : tuple of SobolIndices or None
        Its variance-based indices per model (None: not run).
    verdict : BridgeVerdict or None
        Per mode and for the bridge, at the file's crowd, under the headline model
        (:mod:`analytic.bridge.verdict`): the report's first line.
    """

    file: BridgeFile
    bridge: Bridge
    assessment: Assessment
    danger: DangerMap
    modes: tuple[ModeAssessment, ...]
    checks: tuple[CriticalCrowdCheck | None, ...]
    walkers: tuple[WalkerCheck | None, ...]
    sweep: CrowdSweep | None
    response: BridgeResponse | None
    comfort: ComfortCurve
    by_model: tuple[dict[str, float], ...] = ()
    onsets: OnsetTable | None = None
    fragility: Fragility | None = None
    sensitivity: Sensitivity | None = None
    other_sensitivity: tuple[Sensitivity, ...] = ()
    sobol: tuple[SobolIndices, ...] | None = None
    verdict: BridgeVerdict | None = None

    @property
    def selected(self) -> ModeAssessment:
        """The selected mode's assessment."""
        return self.modes[self.file.mode_names.index(self.bridge.mode)]

    def as_dict(self) -> dict[str, Any]:
        """The JSON of ``sdesim bridge``: the paper's model on the selected mode, its danger
        map, every mode's row (with its check and, on its mode, the synchrony sweep), the
        forced response."""
        out = self.assessment.as_dict()
        # the top-level verdict is the bridge's under the headline model; the paper's model
        # alone on the selected mode keeps its own key (docs/changelog.md)
        out["parametric_model_stable"] = out["stable"]
        if self.verdict is not None:
            out["stable"] = self.verdict.stable
            out["verdict"] = self.verdict.as_dict()
        out["mode"] = self.bridge.mode
        out["unsourced"] = list(self.file.unsourced)
        out["stale_sources"] = list(self.file.stale_sources)
        out["danger_map"] = self.danger.as_dict(0)
        rows = [m.as_dict() for m in self.modes]
        for row, m, by in zip(rows, self.modes, self.by_model or [{}] * len(rows), strict=True):
            row["walker_model"] = m.bridge.walker_model
            row["critical_pedestrians_by_model"] = {
                k: (v if math.isfinite(v) else None) for k, v in by.items()
            }
        for row, check, walkers in zip(rows, self.checks, self.walkers, strict=True):
            if check is not None:
                row["critical_pedestrians_mc"] = check.as_dict()
            if walkers is not None:
                row["critical_pedestrians_walkers"] = walkers.as_dict()
        if self.sweep is not None:
            rows[self.file.mode_names.index(self.sweep.mode)]["synchrony"] = self.sweep.as_dict()
        out["modes"] = rows
        if self.response is not None:
            out["response"] = self.response.as_dict()
        return {**out, **self._studies()}

    def _studies(self) -> dict[str, Any]:
        """The JSON of the optional studies: onsets, fragility, sensitivity, Sobol."""
        out: dict[str, Any] = {}
        if self.onsets is not None:
            out["onsets"] = self.onsets.as_dict()
        if self.fragility is not None:
            out["fragility"] = self.fragility.as_dict()
        if self.sensitivity is not None:
            out["sensitivity"] = self.sensitivity.as_dict()
            out["sensitivity_summary"] = self.sensitivity.summary()
            out["sensitivity_other_modes"] = {
                o.mode: {"rows": o.as_dict(), "summary": o.summary()}
                for o in self.other_sensitivity
            }
        if self.sobol is not None:
            out["sobol"] = [s.as_dict() for s in self.sobol]
        return out

    def format(self) -> str:
        """The text report: the selected mode under the paper's model, then every mode."""
        return _report_text(self)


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


def _by_model_line(b: Bridge, by: dict[str, float]) -> str:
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


def _report_text(r: BridgeReport) -> str:
    """The whole text report of a :class:`BridgeReport`: the verdict first."""
    lines = [
        *([r.verdict.format(), ""] if r.verdict is not None else []),
        *_selected(r),
        "",
        "every mode: critical crowds (walkers) of three models, and the file's crowd",
    ]
    by_model = r.by_model or tuple({} for _ in r.modes)
    for m, check, walkers, by in zip(r.modes, r.checks, r.walkers, by_model, strict=True):
        on_it = r.sweep is not None and r.sweep.mode == m.bridge.mode
        lines += _mode(m, check, walkers, r.sweep if on_it else None)
        if by:
            lines.append(_by_model_line(m.bridge, by))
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
    return "\n".join(lines + _studies_lines(r))


def _studies_lines(r: BridgeReport) -> list[str]:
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


def _sweep(f: BridgeFile, progress: Callable[[str], None] | None) -> CrowdSweep | None:
    """The synchrony model's crowd sweep on the mode its table names."""
    s = f.synchrony
    if s is None:
        return None
    model = SynchronyModel.for_mode(s, f.mode(s.mode))
    sweep = crowd_sweep(
        model, s.pedestrians, paths=s.paths, t_end_s=s.t_end_s, dt_s=s.dt_s, progress=progress
    )
    return replace(sweep, mode=s.mode)


def _walkers(b: Bridge) -> WalkerCheck | None:
    """The walker-by-walker check at the mode's first gamma, where its shape is known."""
    if b.shape is None:
        return None
    return critical_pedestrians_walkers(b.crowd_mode(), b.gammas[0], shape=b.shape)


def _response(f: BridgeFile, bridge: Bridge, progress: bool) -> BridgeResponse:
    r = f.response
    return bridge_response(
        bridge,
        pedestrians=r.pedestrians,
        gamma=r.gamma,
        sync_mm=r.sync_amplitude_mm,
        t_end_s=r.t_end_s,
        paths=r.paths,
        progress=progress,
    )


def _by_model(f: BridgeFile, modes: tuple[ModeAssessment, ...]) -> tuple[dict[str, float], ...]:
    """Each mode's models' critical crowds, the combined one the assessment's own (at the
    mode's first gamma) rather than computed again."""
    out = []
    for b, m in zip(f.modes, modes, strict=True):
        by = critical_pedestrians_by_model(b, f.synchrony, models=CLOSED_FORM_MODELS)
        out.append({"combined": m.critical_pedestrians[b.gammas[0]], **by})
    return tuple({k: d[k] for k in MODELS} for d in out)


@dataclass(frozen=True)
class Studies:
    """The optional studies of :func:`assess_bridge`: ``fragility`` curves, the
    ``sensitivity`` study (one at a time, then Sobol with ``sobol_samples`` base samples)."""

    fragility: bool = False
    sensitivity: bool = False
    sobol_samples: int = SAMPLES

    def __post_init__(self) -> None:
        check_samples(self.sobol_samples)  # refused before any work


def _studies(
    f: BridgeFile,
    bridge: Bridge,
    by: dict[str, float],
    studies: Studies,
    headline: str,
    progress: Callable[[str], None] | None,
) -> dict[str, Any]:
    """The fragility curves and the sensitivity study of the selected mode, as asked, the
    ``headline`` model's Sobol indices among them."""
    out: dict[str, Any] = {}
    if studies.fragility:
        out["fragility"] = fragility_curves(
            f,
            bridge.mode,
            model=headline,
            critical=crowds_to_pass(f, bridge.mode, by),
            progress=progress is not None,
        )
    if studies.sensitivity:
        oat = one_at_a_time(f, bridge.mode, progress=progress)
        out["sensitivity"] = oat
        out["other_sensitivity"] = tuple(
            one_at_a_time(f, b.mode, models=(headline,), progress=progress)
            for b in f.modes
            if b.mode != bridge.mode
        )
        models = SOBOL_MODELS + ((headline,) if headline not in SOBOL_MODELS else ())
        out["sobol"] = sobol_study(
            f, oat, models=models, n=studies.sobol_samples, progress=progress
        )
    return out


def assess_bridge(
    path: str | Path,
    *,
    mode: str | None = None,
    check: bool = True,
    synchrony: bool = True,
    response: bool = True,
    progress: Callable[[str], None] | None = None,
    studies: Studies = Studies(),
) -> BridgeReport:
    """Assess a bridge file (docs/bridge.md): the paper's model on ``mode`` (None: the first)
    with its danger map, every mode under the file's crowd (each model's critical crowd,
    comfort), the Monte Carlo check of each mode's critical crowd (``check``: on eq. 8 with
    eta_eff, and walker by walker), the synchrony model's crowd sweep (``synchrony``, where the
    file has a ``[synchrony]`` table), the forced response of ``mode`` (``response``), the
    observed onsets against each model (where the file records any), and the ``studies``
    asked for (fragility curves, sensitivity).

    ``progress`` receives a line per step of the sweep and the studies (and switches the
    progress bars on).  Raises :class:`~analytic.ParameterError` naming the key for a bad file.
    """
    f = read_bridge_file(path)
    bridge = f.mode(mode)
    modes = tuple(assess_mode(m) for m in f.modes)
    checks = tuple(
        critical_pedestrians_mc(m.crowd_mode(), m.gammas[0]) if check else None for m in f.modes
    )
    by = _by_model(f, modes)
    rows = onset_rows(f, dict(zip(f.mode_names, by, strict=True)))
    i = f.mode_names.index(bridge.mode)
    headline = choose_headline(evidence(rows, f.name), by[i])
    extra = _studies(f, bridge, by[i], studies, headline.model, progress)
    return BridgeReport(
        file=f,
        bridge=bridge,
        assessment=assess(bridge),
        danger=danger_map(bridge, gammas=bridge.gammas[:1]),
        modes=modes,
        checks=checks,
        walkers=tuple(_walkers(m) if check else None for m in f.modes),
        sweep=_sweep(f, progress) if synchrony else None,
        response=_response(f, bridge, progress is not None) if response else None,
        comfort=modes[i].comfort_curve(),
        by_model=by,
        onsets=OnsetTable(rows) if rows else None,
        verdict=_verdict(f, bridge.mode, modes, by, headline, extra),
        **extra,
    )


def _verdict(
    f: BridgeFile,
    selected: str,
    modes: tuple[ModeAssessment, ...],
    by: tuple[dict[str, float], ...],
    headline: Headline,
    studies: dict[str, Any],
) -> BridgeVerdict:
    """Every mode's verdict under the ``headline`` model (chosen on the onsets held and the
    file's), each with its one-at-a-time study where it ran, the selected mode's with the
    Sobol indices too."""
    onsets = observed_onsets(f.path, f.data)
    studied = {o.mode: o for o in studies.get("other_sensitivity", ())}
    if "sensitivity" in studies:
        studied[selected] = studies["sensitivity"]
    verdicts = []
    for b, m, crowds in zip(f.modes, modes, by, strict=True):
        own = b.mode == selected
        verdicts.append(
            mode_verdict(
                b,
                headline,
                crowds,
                f.synchrony,
                m.force_per_walker_n,
                observed=onsets.get(b.mode),
                sensitivity=studied.get(b.mode),
                sobol=studies.get("sobol") if own else None,
            )
        )
    return BridgeVerdict(f.name, headline, tuple(verdicts))
