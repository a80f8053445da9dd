"""How far each model's critical crowd moves with each estimated input (docs/bridge.md,
sensitivity): one input at a time over its range (a tornado chart), then variance-based
(Sobol) indices over all of them at once (:mod:`analytic.bridge.sobol`).

The estimated inputs are the file's UNSOURCED list (:attr:`analytic.bridge.BridgeFile.unsourced`)
for the mode assessed.  Each numeric one is varied over a range:

* the file's own, ``[sensitivity]`` ``"KEY" = [low, high]``;
* else a documented default (:data:`DEFAULT_RANGES`, :data:`DEFAULT_RELATIVE`);
* else +-30 % about its value (:data:`RELATIVE_RANGE`).

An input that is not a number (a mode shape, a walker law's name, a list of gammas), an
observation (an onset), or zero without a range of its own is listed with the reason it was
not varied.  Every model of :data:`analytic.bridge.models.MODELS` is evaluated at both ends,
the file read again with only that input changed.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from analytic._validate import ParameterError, check_real
from analytic.bridge.models import MODELS, critical_pedestrians_by_model
from analytic.bridge.modes import FITTED_KEY, ONSET_KEYS, mode_bridge
from analytic.bridge.reader import BridgeFile
from analytic.bridge.run_inputs import SynchronyInputs, read_synchrony
from analytic.bridge.site import Bridge
from analytic.bridge.sources import SourceLog, Table, source_texts

__all__ = [
    "DEFAULT_CHOICES",
    "DEFAULT_RANGES",
    "DEFAULT_RELATIVE",
    "NO_SWING",
    "RELATIVE_RANGE",
    "InputRange",
    "Sensitivity",
    "SensitivityRow",
    "evaluate",
    "file_value",
    "input_ranges",
    "one_at_a_time",
    "with_value",
]

#: The default range of an estimate, as a share of its value either side.  Thirty per cent
#: spans what the Millennium Bridge's sources quote for its least-known inputs: damping
#: ratios of 0.5-1 % about 0.75 %, walkers' force coefficients of 4-5 % of body weight, Arup's
#: k of 300 against the 137 N s/m that reproduces the test with the file's mass and damping
#: (docs/bridge.md) is further off, and is the point of the exercise.
RELATIVE_RANGE = 0.3
#: Documented relative ranges for inputs whose uncertainty is far from 30 %: gravity varies by
#: 0.5 % over the Earth's surface (9.78-9.83 m/s^2).
DEFAULT_RELATIVE = {"g_m_per_s2": 0.005}
#: Documented absolute ranges: Hof's law reads the relative (kappa = 0) or the absolute
#: (kappa = 1) velocity (docs/walkers.md); the range is the whole question.
DEFAULT_RANGES = {"walkers.absolute_share": (0.0, 1.0)}
#: Inputs that name a choice between laws, varied between the two: Arup's constant k and
#: Macdonald's walkers (the combined model's law).
DEFAULT_CHOICES = {"crowd.walker_model": ("constant-k", "macdonald")}
#: Keys that record an observation, not a model input.
OBSERVATIONS = (*ONSET_KEYS, FITTED_KEY)

#: A swing |log(N_high / N_low)| below this is no swing: the inputs that do not enter a model
#: still move it by the last digits of the mode's calibration (the cable length is solved to
#: 1e-12, and the frequency read back from it), some 1e-13; a real input moves it by 1e-3
#: and more over any range worth stating.
NO_SWING = 1e-9

_KEY = re.compile(r"^(?P<table>[A-Za-z_][\w]*)(?:\[(?P<index>\d+)\])?(?:\.(?P<name>\w+))?$")


def _path(key: str) -> tuple[str, int | None, str | None]:
    m = _KEY.match(key)
    if m is None:
        raise ParameterError(f"sensitivity key {key!r} is not a bridge file key")
    index = m.group("index")
    return m.group("table"), None if index is None else int(index), m.group("name")


def file_value(data: dict[str, Any], key: str) -> Any:
    """The value of ``key`` in the parsed file, or None where the file does not give it."""
    table, index, name = _path(key)
    node: Any = data.get(table)
    if index is not None:
        node = node[index] if isinstance(node, list) and index < len(node) else None
    if name is not None:
        node = node.get(name) if isinstance(node, dict) else None
    return node


def with_value(data: dict[str, Any], key: str, value: Any) -> dict[str, Any]:
    """A deep copy of the parsed file ``data`` with ``key`` set to ``value``."""
    out = copy.deepcopy(data)
    table, index, name = _path(key)
    if name is None:
        out[table] = value
        return out
    node = out.setdefault(table, {})
    if index is not None:
        node = node[index]
    node[name] = value
    return out


@dataclass(frozen=True)
class InputRange:
    """An estimated input and the range it is varied over (``low``, ``high`` None, with a
    ``reason``, where it is not varied)."""

    key: str
    value: Any
    low: Any
    high: Any
    range_source: str
    reason: str = ""

    @property
    def numeric(self) -> bool:
        """Whether the range is a numeric interval (a choice's ends are names)."""
        return isinstance(self.low, int | float) and isinstance(self.high, int | float)


def _range(key: str, value: Any, own: dict[str, Any]) -> InputRange:
    """The range of one estimated input (module docstring)."""
    if key.split(".")[-1] in OBSERVATIONS:
        return InputRange(key, value, None, None, "", "an observation, not a model input")
    if key in own:
        lo, hi = own[key]
        return InputRange(key, value, float(lo), float(hi), "the file's [sensitivity] table")
    if key in DEFAULT_CHOICES:
        lo, hi = DEFAULT_CHOICES[key]
        return InputRange(key, value, lo, hi, "the two laws")
    if isinstance(value, bool) or not isinstance(value, int | float):
        why = "not a number: a choice between laws, shapes or settings, not varied"
        return InputRange(key, value, None, None, "", why)
    if key in DEFAULT_RANGES:
        lo, hi = DEFAULT_RANGES[key]
        return InputRange(key, value, lo, hi, "the documented default range")
    r = DEFAULT_RELATIVE.get(key, RELATIVE_RANGE)
    if value == 0:
        why = "zero: a relative range is empty (give one in [sensitivity])"
        return InputRange(key, value, None, None, "", why)
    src = "the documented default" if key in DEFAULT_RELATIVE else "the default"
    return InputRange(key, value, value * (1 - r), value * (1 + r), f"{src} +-{100 * r:g} %")


def _own_ranges(data: dict[str, Any]) -> dict[str, Any]:
    own = data.get("sensitivity", {})
    if not isinstance(own, dict):
        raise ParameterError("[sensitivity] in the bridge file must be a table")
    for key, pair in own.items():
        ok = isinstance(pair, list) and len(pair) == 2
        if not ok or not all(isinstance(v, int | float) and not isinstance(v, bool) for v in pair):
            raise ParameterError(f"sensitivity.{key} must be a pair [low, high] of numbers")
        check_real(f"sensitivity.{key}", pair)  # finite, within a float's range
        if pair[1] < pair[0]:
            raise ParameterError(f"sensitivity.{key} = {pair}: low must not exceed high")
    return own


def _mode_index(bf: BridgeFile, mode: str | None) -> int:
    return bf.mode_names.index(bf.mode(mode).mode)


def input_ranges(bf: BridgeFile, mode: str | None = None) -> tuple[InputRange, ...]:
    """Every estimated input of the mode ``mode`` (None: the first) with its range: the file's
    UNSOURCED list, less the keys of the file's other modes."""
    i = _mode_index(bf, mode)
    own = _own_ranges(bf.data)
    other = re.compile(r"^modes\[(\d+)\]\.")
    out = []
    for key in bf.unsourced:
        m = other.match(key)
        if m is not None and int(m.group(1)) != i and len(bf.modes) > 1:
            continue
        value = file_value(bf.data, key)
        out.append(_range(key, bf.defaults.get(key) if value is None else value, own))
    return tuple(out)


def evaluate(
    data: dict[str, Any], index: int | None, models: tuple[str, ...] = MODELS
) -> dict[str, float]:
    """Each model's critical crowd for mode ``index`` of the parsed file ``data`` (None: a
    one-mode file), read afresh: what a changed input does."""
    b: Bridge = mode_bridge(data, index, str(data.get("name", "bridge")))
    sync: SynchronyInputs | None = None
    if "synchrony" in data:
        log = SourceLog(source_texts(data))
        names = tuple(str(m.get("name", "")) for m in data.get("modes", [])) or (b.mode,)
        sync = read_synchrony(Table(data["synchrony"], "synchrony", log), names)
    return critical_pedestrians_by_model(b, sync, models=models)


@dataclass(frozen=True)
class SensitivityRow:
    """One estimated input: its range and each model's critical crowd at either end."""

    range: InputRange
    critical_pedestrians: dict[str, tuple[float, float]] = field(default_factory=dict)

    def swing(self, model: str) -> float:
        """How far the model moves over the range, |log(N_high / N_low)| (``inf`` where one
        end has a crowd and the other none; 0 where neither has)."""
        if model not in self.critical_pedestrians:
            return 0.0
        lo, hi = self.critical_pedestrians[model]
        if math.isnan(lo) or math.isnan(hi) or (math.isinf(lo) and math.isinf(hi)):
            return 0.0
        if math.isinf(lo) or math.isinf(hi):
            return math.inf
        return abs(math.log(hi / lo))

    def as_dict(self) -> dict[str, Any]:
        r = self.range

        def num(x: float) -> float | None:
            return x if math.isfinite(x) else None

        return {
            "input": r.key,
            "value": r.value,
            "low": r.low,
            "high": r.high,
            "range_source": r.range_source,
            "reason": r.reason,
            "critical_pedestrians": {
                m: [num(a), num(b)] for m, (a, b) in self.critical_pedestrians.items()
            },
        }


@dataclass(frozen=True)
class Sensitivity:
    """The one-at-a-time study of a mode (:func:`one_at_a_time`)."""

    mode: str
    base: dict[str, float]
    rows: tuple[SensitivityRow, ...]

    def ranking(self, model: str) -> list[tuple[str, float]]:
        """The inputs that move ``model``, by their swing |log(N_high / N_low)|, largest
        first (ties in the order of the file)."""
        swings = [(r.range.key, r.swing(model)) for r in self.rows]
        return sorted((s for s in swings if s[1] > NO_SWING), key=lambda s: -s[1])

    def crowds(self, model: str) -> list[float]:
        """``model``'s critical crowd at the file's values and at both ends of every input's
        range (``inf``: none; where it does not apply, nothing)."""
        ends = [c for r in self.rows for c in r.critical_pedestrians.get(model, ())]
        return [c for c in (self.base.get(model, math.nan), *ends) if not math.isnan(c)]

    def most_influential(self, model: str) -> str | None:
        """The input whose range moves ``model`` furthest (None: none moves it)."""
        top = self.ranking(model)
        return top[0][0] if top else None

    def as_dict(self) -> list[dict[str, Any]]:
        """The JSON ``sensitivity``: one entry per estimated input."""
        return [r.as_dict() for r in self.rows]

    def summary(self) -> dict[str, Any]:
        """The JSON ``sensitivity_summary``: the base crowds and the most influential input
        of each model."""
        return {
            "mode": self.mode,
            "relative_range": RELATIVE_RANGE,
            "base": {m: (v if math.isfinite(v) else None) for m, v in self.base.items()},
            "most_influential": {m: self.most_influential(m) for m in self.base},
            "ranking": {
                m: [[k, s if math.isfinite(s) else None] for k, s in self.ranking(m)]
                for m in self.base
            },
        }

    def format(self) -> str:
        lines = [f"sensitivity of the critical crowds of {self.mode!r} to each estimate:"]
        for m in self.base:
            top = self.most_influential(m)
            lines.append(f"  {m}: moved most by {top}" if top else f"  {m}: moved by none")
        return "\n".join(lines)


def one_at_a_time(
    bf: BridgeFile,
    mode: str | None = None,
    *,
    models: tuple[str, ...] = MODELS,
    progress: Callable[[str], None] | None = None,
) -> Sensitivity:
    """Each estimated input of mode ``mode`` at the two ends of its range, the others at their
    values, and each model's critical crowd there (module docstring)."""
    i = _mode_index(bf, mode)
    index = i if "modes" in bf.data else None
    base = evaluate(bf.data, index, models)
    rows = []
    for r in input_ranges(bf, mode):
        if r.low is None or r.high is None:
            rows.append(SensitivityRow(r))
            continue
        ends: dict[str, list[float]] = {m: [] for m in base}
        reason = ""
        for v in (r.low, r.high):
            try:
                got = evaluate(with_value(bf.data, r.key, v), index, models)
            except ParameterError as exc:
                reason = f"the range leaves the input's allowed values: {exc}"
                break
            for m in base:
                ends[m].append(got[m])
        if reason:
            rows.append(SensitivityRow(InputRange(r.key, r.value, r.low, r.high, "", reason)))
            continue
        rows.append(SensitivityRow(r, {m: (e[0], e[1]) for m, e in ends.items()}))
        if progress is not None:
            progress(f"sensitivity: {r.key}")
    return Sensitivity(bf.modes[i].mode, base, tuple(rows))
