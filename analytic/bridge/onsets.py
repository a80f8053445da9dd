"""Observed lateral onsets against each model's critical crowd (docs/walkers.md, the table).

A bridge file's mode may record an observed onset as the bracket of a crowd test:
``onset_stable_pedestrians`` (the largest crowd seen stable) and ``onset_unstable_pedestrians``
(the least seen unstable), each with its source in ``[modes.sources]``.  For every such mode
:func:`onset_table` sets the observed bracket beside each model of
:data:`analytic.bridge.models.MODELS` (Arup's formula; eq. 8 with the walkers' damping at the
file's first gamma; the synchrony model of Strogatz et al., alone and with the walkers'
damping; Macdonald's balancing walkers with the file's kappa and with either reading of
Hof's law), and the ratio of each prediction to the bracket's middle.  ``python -m
analytic.bridge.onsets FILE...`` prints it (docs/walkers.md carries it as a generated block);
``sdesim bridge FILE`` prints it for a file with observed onsets.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from analytic._validate import ParameterError, check_real, quoted
from analytic.bridge.models import MODELS, critical_pedestrians_by_model
from analytic.bridge.modes import FITTED_KEY, ONSET_KEYS
from analytic.bridge.reader import BridgeFile, read_bridge_file
from analytic.bridge.sources import NO_ENTRY, is_unsourced, source_texts

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = [
    "MODELS",
    "TABLE_MODELS",
    "ObservedOnset",
    "OnsetRow",
    "OnsetTable",
    "observed_onsets",
    "onset_rows",
    "onset_table",
]

#: The models of the printed table, in its column order (the rows' JSON has all of MODELS;
#: ``macdonald``, the file's kappa, is one of the two readings shown).
TABLE_MODELS = (
    "arup",
    "combined",
    "synchrony",
    "synchrony_damped",
    "macdonald_relative",
    "macdonald_absolute",
)


@dataclass(frozen=True)
class ObservedOnset:
    """An observed onset: stable at ``stable``, unstable at ``unstable`` walkers, with the
    bracket's two sources, and the ``fitted`` models (of :data:`MODELS`) whose inputs were
    fitted to it (the mode's ``onset_fitted_models``)."""

    stable: float
    unstable: float
    sources: tuple[str, str]
    fitted: tuple[str, ...] = ()

    @property
    def middle(self) -> float:
        return 0.5 * (self.stable + self.unstable)

    @property
    def sourced(self) -> bool:
        """Whether both ends of the bracket have a source (neither UNSOURCED)."""
        return not any(is_unsourced(s) for s in self.sources)


def observed_onsets(
    path: str | Path, data: dict[str, Any] | None = None
) -> dict[str, ObservedOnset]:
    """The observed onsets of a bridge file (its parsed tables ``data`` where given), by mode
    name (modes without one left out).

    Raises :class:`~analytic._validate.ParameterError` naming the key for a bracket that is
    half given, not a number, or upside down.
    """
    if data is None:
        try:
            data = tomllib.loads(Path(path).read_text())
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
            raise ParameterError(f"bridge file {str(path)!r} cannot be read: {exc}") from None
    if not isinstance(data.get("modes", []), list):
        raise ParameterError("modes must be a list of tables ([[modes]])")
    texts = source_texts(data)
    out: dict[str, ObservedOnset] = {}
    for i, mode in enumerate(data.get("modes", [])):
        given = [k for k in ONSET_KEYS if k in mode]
        if not given:
            continue
        if len(given) == 1:
            missing = (set(ONSET_KEYS) - set(given)).pop()
            raise ParameterError(f"modes[{i}].{missing} is missing (the onset is a bracket)")
        lo, hi = (_count(mode, f"modes[{i}]", k) for k in ONSET_KEYS)
        if hi < lo:
            raise ParameterError(
                f"modes[{i}].onset_unstable_pedestrians = {hi:g} is outside the allowed "
                f"range: must be at least onset_stable_pedestrians = {lo:g}"
            )
        srcs = tuple(texts.get(f"modes[{i}].{k}", NO_ENTRY) for k in ONSET_KEYS)
        fitted = _fitted(mode.get(FITTED_KEY, []), f"modes[{i}].{FITTED_KEY}")
        out[str(mode.get("name", f"mode {i}"))] = ObservedOnset(lo, hi, (srcs[0], srcs[1]), fitted)
    return out


def _fitted(value: Any, key: str) -> tuple[str, ...]:
    """The ``onset_fitted_models`` list, checked: names of :data:`MODELS`."""
    if not isinstance(value, list) or any(v not in MODELS for v in value):
        raise ParameterError(
            f"{key} = {quoted(value)} is not allowed: must be a list of model names from "
            f"{list(MODELS)}"
        )
    return tuple(str(v) for v in value)


def _count(table: dict[str, Any], prefix: str, key: str) -> float:
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
        raise ParameterError(
            f"{prefix}.{key} = {quoted(value)} is outside the allowed range: must be a crowd >= 0"
        )
    return float(check_real(f"{prefix}.{key}", value, lo=0.0))  # finite, a float


@dataclass(frozen=True)
class OnsetRow:
    """One mode: the observed bracket and each model's critical crowd (``inf``: none)."""

    bridge: str
    mode: str
    frequency_hz: float
    observed: ObservedOnset
    predicted: dict[str, float]

    def ratio(self, model: str) -> float:
        """Predicted / observed (the bracket's middle); nan where the model does not apply."""
        return self.predicted[model] / self.observed.middle

    def as_dict(self) -> dict[str, Any]:
        def num(x: float) -> float | None:
            return x if math.isfinite(x) else None  # inf: none; nan: does not apply

        return {
            "bridge": self.bridge,
            "mode": self.mode,
            "frequency_hz": self.frequency_hz,
            "observed_pedestrians": [self.observed.stable, self.observed.unstable],
            "observed_sources": list(self.observed.sources),
            "observed_sourced": self.observed.sourced,
            "fitted_models": list(self.observed.fitted),
            "critical_pedestrians_by_model": {m: num(v) for m, v in self.predicted.items()},
            "ratio_by_model": {m: num(self.ratio(m)) for m in self.predicted},
        }


@dataclass(frozen=True)
class OnsetTable:
    """The table of :func:`onset_table`, one row per mode with an observed onset."""

    rows: tuple[OnsetRow, ...]

    def as_dict(self) -> dict[str, Any]:
        return {"models": list(MODELS), "rows": [r.as_dict() for r in self.rows]}

    def format(self) -> str:
        """A Markdown table: the bracket, then each model's crowd and its ratio."""
        head = "| bridge, mode | f [Hz] | observed | " + " | ".join(TABLE_MODELS) + " |"
        lines = [head, "|" + "---|" * (3 + len(TABLE_MODELS))]
        for r in self.rows:
            cells = []
            for m in TABLE_MODELS:
                n = r.predicted[m]
                if math.isnan(n):
                    cells.append("-")
                else:
                    cells.append("none" if math.isinf(n) else f"{n:.0f} ({r.ratio(m):.2f})")
            obs = f"{r.observed.stable:.0f}-{r.observed.unstable:.0f}"
            lines.append(
                f"| {r.bridge}, {r.mode} | {r.frequency_hz:.3g} | {obs} | "
                + " | ".join(cells)
                + " |"
            )
        lines.append("")
        lines.append(
            "Each model's critical crowd [walkers], (its ratio to the observed middle); "
            "none: the model has no critical crowd; -: no [synchrony] table."
        )
        return "\n".join(lines)


def onset_rows(
    bf: BridgeFile, predicted: dict[str, dict[str, float]] | None = None
) -> tuple[OnsetRow, ...]:
    """The rows of the bridge file ``bf``'s observed onsets: each mode's bracket beside its
    models' critical crowds, ``predicted`` by mode name where already computed (else
    :func:`analytic.bridge.models.critical_pedestrians_by_model`)."""
    rows = []
    for name, onset in observed_onsets(bf.path, bf.data).items():
        b = bf.mode(name)
        f = b.model.omega / (2 * math.pi)
        have = (predicted or {}).get(name)
        by = have if have is not None else critical_pedestrians_by_model(b, bf.synchrony)
        rows.append(OnsetRow(bf.name, name, f, onset, dict(by)))
    return tuple(rows)


def onset_table(paths: Sequence[str | Path]) -> OnsetTable:
    """Every observed onset of the bridge files ``paths`` against each model (:data:`MODELS`),
    the walker laws from each file's ``[walkers]`` table (defaults where absent)."""
    rows: list[OnsetRow] = []
    for path in paths:
        rows.extend(onset_rows(read_bridge_file(path)))
    return OnsetTable(tuple(rows))


def main(argv: list[str] | None = None) -> int:
    """Print the table of the bridge files named on the command line (Markdown)."""
    args = sys.argv[1:] if argv is None else argv
    try:
        print(onset_table(args).format())
    except ParameterError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
