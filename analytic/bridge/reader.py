"""A bridge file (TOML) read whole: every lateral mode's :class:`~analytic.bridge.site.Bridge`,
the ``[synchrony]`` and ``[response]`` inputs, and the source of every input key.

Every quantity carries its unit in its key name (``_kg_per_m``, ``_deg``, ``_hz``), so a file
cannot silently mix degrees and radians or Hz and rad/s (docs/bridge.md, the bridge file).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from analytic._toml import load_toml
from analytic._validate import ParameterError
from analytic.bridge.modes import mode_bridge
from analytic.bridge.run_inputs import (
    ResponseInputs,
    SynchronyInputs,
    read_response,
    read_synchrony,
)
from analytic.bridge.site import Bridge
from analytic.bridge.sources import (
    SourceLog,
    Table,
    in_table_order,
    is_unsourced,
    source_texts,
    stale_sources,
)

__all__ = [
    "BridgeFile",
    "bridge_file_from_dict",
    "read_bridge",
    "read_bridge_file",
    "read_modes",
    "read_toml_table",
]


@dataclass(frozen=True)
class BridgeFile:
    """Everything a bridge file says.

    Attributes
    ----------
    name : str
    modes : tuple of Bridge
        One per ``[[modes]]`` entry, in order (one for a file without ``[[modes]]``).
    synchrony : SynchronyInputs or None
        The ``[synchrony]`` table, if the file has one.
    response : ResponseInputs
        The ``[response]`` table (defaults where absent).
    sources : dict[str, str]
        Every input key of the file with its source (:mod:`analytic.bridge.sources`); the
        keys without one are :attr:`unsourced`, the source entries for keys the file does not
        give :attr:`stale_sources`.
    path : str
        The file it was read from.
    defaults : dict[str, Any]
        The value of every default the reader filled in, by key.
    data : dict[str, Any]
        The file's tables as parsed (what a sensitivity study perturbs and reads again).
    """

    name: str
    modes: tuple[Bridge, ...]
    synchrony: SynchronyInputs | None
    response: ResponseInputs
    sources: dict[str, str]
    path: str = ""
    defaults: dict[str, Any] = field(default_factory=dict, repr=False)
    data: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    @property
    def unsourced(self) -> tuple[str, ...]:
        """Every input key of the file without a source: no entry, an UNSOURCED one, or a
        default the reader filled in."""
        return tuple(k for k, v in self.sources.items() if is_unsourced(v))

    @property
    def stale_sources(self) -> tuple[str, ...]:
        """The keys of the file's source entries for which the file gives no value (renamed
        or removed: the entry describes nothing the reader reads)."""
        return stale_sources(self.data)

    @property
    def mode_names(self) -> tuple[str, ...]:
        return tuple(b.mode for b in self.modes)

    def mode(self, name: str | None = None) -> Bridge:
        """The mode called ``name`` (None: the first)."""
        if name is None:
            return self.modes[0]
        if name not in self.mode_names:
            raise ParameterError(
                f"mode = {name!r} is not in {self.path!r}: its modes are "
                + ", ".join(repr(n) for n in self.mode_names)
            )
        return self.modes[self.mode_names.index(name)]


def _modes(data: dict[str, Any], name: str) -> tuple[Bridge, ...]:
    modes = data.get("modes")
    if modes is None:
        return (mode_bridge(data, None, name),)
    if not isinstance(modes, list) or not modes or not all(isinstance(m, dict) for m in modes):
        raise ParameterError("modes must be a non-empty list of tables ([[modes]])")
    out: list[Bridge] = []
    for i in range(len(modes)):
        b = mode_bridge(data, i, name)
        if b.mode in (o.mode for o in out):
            raise ParameterError(f"modes[{i}].name = {b.mode!r} is used twice")
        out.append(b)
    return tuple(out)


def read_bridge_file(path: str | Path) -> BridgeFile:
    """Read a bridge file: its modes, its ``[synchrony]`` and ``[response]`` inputs, and the
    source of every input (a :class:`BridgeFile`).

    Raises :class:`~analytic._validate.ParameterError` naming the key for unreadable files,
    missing keys and values outside their range.
    """
    data = load_toml(path, "bridge file")
    return bridge_file_from_dict(data, str(data.get("name", Path(path).stem)), str(path))


def bridge_file_from_dict(data: dict[str, Any], name: str = "bridge", path: str = "") -> BridgeFile:
    """A :class:`BridgeFile` from a bridge file's parsed tables ``data`` (as
    :func:`read_bridge_file` reads them; ``name`` where ``data`` has none)."""
    name = str(data.get("name", name))
    modes = _modes(data, name)
    log = SourceLog(source_texts(data))
    sync = None
    if "synchrony" in data:
        names = tuple(b.mode for b in modes)
        sync = read_synchrony(Table(data["synchrony"], "synchrony", log), names)
    response = read_response(Table(data.get("response", {}), "response", log))
    sources: dict[str, str] = {}
    defaults: dict[str, Any] = {}
    for b in modes:
        sources.update(b.sources)
        defaults.update(b.defaults)
    sources.update(log.sources())
    defaults.update(log.defaults())
    return BridgeFile(
        name, modes, sync, response, in_table_order(sources), path, defaults, dict(data)
    )


def read_modes(path: str | Path) -> tuple[Bridge, ...]:
    """One :class:`Bridge` per lateral mode of a bridge file (``[[modes]]``), each with the
    section model calibrated to that mode's frequency, span, damping and mass; a file without
    ``[[modes]]`` describes one mode in ``[deck]``."""
    return read_bridge_file(path).modes


def read_bridge(path: str | Path, mode: str | None = None) -> Bridge:
    """Read a bridge description (TOML) and build the section model of one lateral mode
    (``mode`` by name; default the first of ``[[modes]]``, or the deck's one mode).

    Its ``unsourced`` lists the keys that mode's numbers use without a source; the file's
    whole list (``[synchrony]`` and ``[response]`` included) is
    ``read_bridge_file(path).unsourced``.
    """
    return read_bridge_file(path).mode(mode)


def read_toml_table(path: str | Path, table: str) -> dict[str, Any]:
    """One optional table of a bridge file (empty if absent)."""
    value = load_toml(path, "bridge file").get(table, {})
    if not isinstance(value, dict):
        raise ParameterError(f"[{table}] in {str(path)!r} must be a table")
    return value
