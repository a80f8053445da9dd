"""One lateral mode's :class:`~analytic.bridge.site.Bridge` from a bridge file's parsed tables
(``[deck]``, ``[cables]``, ``[crowd]``, the mode's ``[[modes]]`` entry, ``[analysis]``), every
input logged with its source (:mod:`analytic.bridge.sources`).

A one-mode file gives the mode in ``[deck]`` (``span_m``, ``lateral_frequency_hz``,
``damping_ratio``, ``modal_mass_kg``); a file with ``[[modes]]`` gives them per mode, and the
mode's ``pedestrians`` and ``step_frequency_hz`` replace the crowd's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from scipy.optimize import brentq

from analytic._validate import ParameterError, check_positive, check_real
from analytic.bridge.crowd import ARUP_K
from analytic.bridge.macdonald import WalkerPopulation
from analytic.bridge.macdonald_crowd import population_from_table
from analytic.bridge.shape import SINE_FORCE_SHARE, SINE_PARTICIPATION
from analytic.bridge.site import DEFAULT_GAMMAS, WALKER_MODELS, Bridge
from analytic.bridge.sources import SourceLog, Table, source_texts
from analytic.model import G_STANDARD, SectionModel

__all__ = ["MODE_SHAPES", "bridge_from_dict", "mode_bridge"]

MODE_SHAPES = {"sine": (SINE_PARTICIPATION, SINE_FORCE_SHARE)}
#: A mode's observed onset, the bracket of a crowd test (analytic.bridge.onsets).
ONSET_KEYS = ("onset_stable_pedestrians", "onset_unstable_pedestrians")
#: The key naming the models whose inputs were fitted to the mode's onset (which the onset is
#: then no evidence for: :mod:`analytic.bridge.headline`).
FITTED_KEY = "onset_fitted_models"


@dataclass(frozen=True)
class _Mode:
    """What a mode fixes: its name, span [m], frequency [Hz] (None: from the cables),
    damping (``("ratio", zeta)`` or ``("C_L", c)``), modal mass [kg] (None: M L), shape."""

    name: str
    span: float
    frequency_hz: float | None
    damping: tuple[str, float]
    modal_mass_kg: float | None
    participation: float
    force_share: float
    own_table: bool = False  # a [[modes]] entry, whose modal mass implies the mass per metre
    shape: str | None = "sine"  # None: participation or force_share given, phi unknown


def _positive(t: Table, key: str, value: Any, **kw: Any) -> float:
    return float(check_positive(t.key(key), value, **kw))


def _deck_mode(deck: Table) -> _Mode:
    """A one-mode file's mode, from ``[deck]`` (a uniform sine mode by default)."""
    span = _positive(deck, "span_m", deck.need("span_m"))
    f = None
    if deck.has("lateral_frequency_hz"):
        f = _positive(deck, "lateral_frequency_hz", deck.need("lateral_frequency_hz"))
    if deck.has("damping_C_L"):
        damping = ("C_L", _positive(deck, "damping_C_L", deck.need("damping_C_L"), allow_zero=True))
    elif deck.has("damping_ratio"):
        z = check_real("deck.damping_ratio", deck.need("damping_ratio"), lo=0.0, hi=1.0)
        damping = ("ratio", float(z))
    else:
        raise ParameterError(
            "deck.damping_ratio (or deck.damping_C_L) is missing from the bridge file"
        )
    modal = None
    if deck.has("modal_mass_kg"):
        modal = _positive(deck, "modal_mass_kg", deck.need("modal_mass_kg"))
    return _Mode("lateral mode", span, f, damping, modal, SINE_PARTICIPATION, SINE_FORCE_SHARE)


def _table_mode(m: Table) -> _Mode:
    """A ``[[modes]]`` entry: name, span, frequency, damping ratio, modal mass and shape."""
    if not m.has("name"):
        raise ParameterError(f"{m.key('name')} is missing from the bridge file")
    name = str(m.setting("name"))
    shape = m.get("shape", "sine", "a sine mode shape under a uniform crowd")
    if shape not in MODE_SHAPES:
        raise ParameterError(
            f"{m.key('shape')} = {shape!r} is not allowed: must be one of {sorted(MODE_SHAPES)} "
            "(or give participation and force_share)"
        )
    p0, f0 = MODE_SHAPES[shape]
    p = p0 if not m.has("participation") else m.need("participation")
    p = float(check_real(m.key("participation"), p, lo=0.0, hi=1.0, lo_open=True))
    share = f0 if not m.has("force_share") else m.need("force_share")
    share = float(check_real(m.key("force_share"), share, lo=0.0, hi=1.0))
    span = _positive(m, "span_m", m.need("span_m"))
    modal = _positive(m, "modal_mass_kg", m.need("modal_mass_kg"))
    f = _positive(m, "frequency_hz", m.need("frequency_hz"))
    zeta = float(check_real(m.key("damping_ratio"), m.need("damping_ratio"), lo=0.0, hi=1.0))
    known = None if m.has("participation") or m.has("force_share") else str(shape)
    for key in (*ONSET_KEYS, FITTED_KEY):  # an observation (analytic.bridge.onsets): sourced
        if m.has(key):
            m.need(key)
    return _Mode(name, span, f, ("ratio", zeta), modal, p, share, own_table=True, shape=known)


def _crowd(crowd: Table, mode: Table | None) -> tuple[dict[str, float], float, float]:
    """The section model's crowd keywords, the step frequency [Hz] and k [N s/m]; a mode's
    own ``pedestrians`` and ``step_frequency_hz`` replace the crowd's."""

    def own(key: str) -> Table:
        return mode if mode is not None and mode.has(key) else crowd

    n = own("pedestrians")
    kw = dict(
        N_p=_positive(n, "pedestrians", n.need("pedestrians"), allow_zero=True),
        m_ps=_positive(
            crowd,
            "pedestrian_mass_kg",
            crowd.get("pedestrian_mass_kg", 70.0, "a conventional design value"),
        ),
        alpha=_positive(crowd, "alpha", crowd.need("alpha"), allow_zero=True),
        lam=float(check_real("crowd.lambda", crowd.need("lambda"), lo=0.0, hi=1.0)),
    )
    s = own("step_frequency_hz")
    f_step = _positive(s, "step_frequency_hz", s.need("step_frequency_hz"))
    k = crowd.get(
        "pedestrian_k_n_s_m", ARUP_K, "Arup's k from the Millennium Bridge, Dallard et al. 2001"
    )
    return kw, f_step, _positive(crowd, "pedestrian_k_n_s_m", k, allow_zero=True)


def _section(
    deck: Table, cables: Table, mode: _Mode, crowd_kw: dict[str, float], g: float
) -> tuple[SectionModel, float, list[str]]:
    """The section model calibrated to the mode, its damping ratio, what was derived."""
    derived: list[str] = []
    if deck.has("mass_kg_per_m") or not mode.own_table or mode.modal_mass_kg is None:
        M = _positive(deck, "mass_kg_per_m", deck.need("mass_kg_per_m"))
    else:  # the mass per metre the modal mass implies: M_modal = p M L
        M = mode.modal_mass_kg / (mode.participation * mode.span)
    I_ = _positive(
        deck,
        "rotary_inertia_kg_m2_per_m",
        deck.get("rotary_inertia_kg_m2_per_m", 0.0, "no rotary inertia"),
        allow_zero=True,
    )
    width = _positive(deck, "width_m", deck.need("width_m"))
    incl = check_real(
        "cables.inclination_deg", cables.need("inclination_deg"), lo=0.0, hi=90.0, lo_open=True
    )
    theta0 = math.radians(float(incl))
    if cables.has("length_m"):
        L1 = _positive(cables, "length_m", cables.need("length_m"))
    elif mode.frequency_hz is not None:
        L1 = _calibrate_cable_length(M, I_, width / 2, theta0, g, 2 * math.pi * mode.frequency_hz)
        derived.append("cables.length_m")
    else:
        raise ParameterError(
            "cables.length_m is missing (or give deck.lateral_frequency_hz to solve for it)"
        )
    base = SectionModel(
        M=M, I=I_, L1=L1, L2=width / 2, theta0=theta0, C_L=0.0, L=mode.span, g=g, **crowd_kw
    )
    kind, value = mode.damping
    if kind == "C_L":
        model = SectionModel(**{**base.__dict__, "C_L": value})
        return model, model.eta / (2 * model.omega), derived
    # eta = 2 zeta omega and eta = C_L L1^2 sin^2(theta0) / (2 J)
    C_L = 4.0 * value * base.omega * base.J / (L1**2 * math.sin(theta0) ** 2)
    return SectionModel(**{**base.__dict__, "C_L": C_L}), value, derived


def mode_bridge(data: dict[str, Any], index: int | None, name: str = "bridge") -> Bridge:
    """The :class:`Bridge` of ``modes[index]`` (``None``: the one mode of ``[deck]``) from the
    parsed file ``data``, each input logged with its source."""
    log = SourceLog(source_texts(data))
    tables = {}
    for t in ("deck", "cables", "crowd"):
        if t not in data:
            raise ParameterError(f"bridge.{t} is missing from the bridge file")
        tables[t] = Table(data[t], t, log)
    deck, cables, crowd = tables["deck"], tables["cables"], tables["crowd"]
    entry = None if index is None else Table(data["modes"][index], f"modes[{index}]", log)
    mode = _deck_mode(deck) if entry is None else _table_mode(entry)
    if "g_m_per_s2" in data:
        log.given("g_m_per_s2")
    else:
        log.default("g_m_per_s2", G_STANDARD, "standard gravity")
    g = float(check_positive("g_m_per_s2", data.get("g_m_per_s2", G_STANDARD)))
    crowd_kw, f_step, k = _crowd(crowd, entry)
    law, walkers = _walkers(data, crowd, log)
    model, zeta, derived = _section(deck, cables, mode, crowd_kw, g)
    analysis = Table(data.get("analysis", {}), "analysis", log)
    gammas = check_positive(
        "analysis.gammas",
        analysis.get("gammas", list(DEFAULT_GAMMAS), "the paper's range of phase noise"),
        allow_zero=True,
    )
    modal = mode.modal_mass_kg
    if modal is None:
        modal = model.M * mode.span
        log.default("deck.modal_mass_kg", f"M L = {modal:g} kg", "a uniform mode shape")
    return Bridge(
        name=str(name),
        model=model,
        step_frequency_hz=f_step,
        gammas=tuple(float(x) for x in gammas.ravel()),
        damping_ratio=zeta,
        modal_mass_kg=float(modal),
        calibrated=tuple(derived),
        sources=log.sources(),
        mode=mode.name,
        participation=mode.participation,
        force_share=mode.force_share,
        pedestrian_k=k,
        shape=mode.shape,
        walker_model=law,
        walkers=walkers,
        defaults=log.defaults(),
    )


def _walkers(data: dict[str, Any], crowd: Table, log: SourceLog) -> tuple[str, WalkerPopulation]:
    """``[crowd] walker_model`` and the ``[walkers]`` laws, every key logged with its source
    (a default as UNSOURCED): the laws are read whatever the model, since Macdonald's
    critical crowd is reported beside the others."""
    law = crowd.get("walker_model", "constant-k", "Arup's constant k, the package's law so far")
    if law not in WALKER_MODELS:
        raise ParameterError(
            f"crowd.walker_model = {law!r} is not allowed: must be one of "
            + ", ".join(repr(m) for m in WALKER_MODELS)
        )
    table = data.get("walkers", {})
    if not isinstance(table, dict):
        raise ParameterError("[walkers] in the bridge file must be a table")
    return str(law), population_from_table(table, "walkers", log)


def bridge_from_dict(data: dict[str, Any], name: str = "bridge") -> Bridge:
    """Build a one-mode :class:`Bridge` from the parsed TOML tables ``deck``, ``cables``,
    ``crowd`` (and ``analysis``)."""
    return mode_bridge(data, None, name)


def _calibrate_cable_length(
    M: float, I_: float, L2: float, theta0: float, g: float, omega_target: float
) -> float:
    """Cable length L1 at which the section model's omega (eq. 9) equals the measured one."""

    def miss(L1: float) -> float:
        m = SectionModel(
            M=M,
            I=I_,
            L1=L1,
            L2=L2,
            theta0=theta0,
            C_L=0.0,
            N_p=0.0,
            m_ps=1.0,
            L=1.0,
            alpha=0.0,
            lam=0.0,
            g=g,
        )
        return math.log(m.omega / omega_target)

    lo, hi = 1e-3, 1e4
    if miss(lo) * miss(hi) > 0:
        raise ParameterError(
            f"deck.lateral_frequency_hz = {omega_target / 2 / math.pi:g} cannot be "
            "matched by any cable length in [1 mm, 10 km] with this geometry"
        )
    return float(brentq(miss, lo, hi, xtol=1e-12, rtol=1e-12))
