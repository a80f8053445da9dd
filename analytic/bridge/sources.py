"""Where each input of a bridge file comes from, key by key (docs/bridge.md).

Every input the reader uses is logged: given in the file, or a default the reader filled in.
A key is **unsourced** when it has no source entry, when its entry starts with ``UNSOURCED``,
when its entry is a placeholder (:func:`is_placeholder`: blank, punctuation, a number, a
boolean, ``TBD``, ...), or when the reader filled it in (a default is an assumption about this
bridge, whatever its origin elsewhere).  Run settings (paths, durations, steps, names) are not
inputs and carry no source.  Values the reader derives from other inputs (a cable length
calibrated to a frequency, a mass per metre implied by a modal mass) carry their inputs'
sources and are listed in ``Bridge.calibrated``.

A source entry for a key the file does not give is **stale** (:func:`stale_sources`): the key
was renamed or its value removed, and the entry describes nothing the reader uses (where the
reader fills in a default for it, the default is unsourced whatever the entry says).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

from analytic._validate import ParameterError, quoted

__all__ = [
    "NO_ENTRY",
    "TABLE_ORDER",
    "SourceLog",
    "Table",
    "given_keys",
    "in_table_order",
    "is_placeholder",
    "is_unsourced",
    "source_texts",
    "stale_sources",
]

#: The mark of an estimate, at the start of a source text.
UNSOURCED = "UNSOURCED"
#: The source text of a key the file gives without a source entry.
NO_ENTRY = "UNSOURCED: no source entry in the file"


#: Source texts that stand in for a source without being one (compared in lower case, with
#: the punctuation around them stripped).
PLACEHOLDER_WORDS = frozenset(
    {"tbd", "tba", "todo", "n/a", "na", "none", "null", "nil", "unknown", "true", "false"}
)


def is_placeholder(entry: Any) -> bool:
    """Whether a source entry says nothing: not a string (a number, a boolean, a date, an
    array), or a string without a letter (``""``, whitespace, ``"-"``, ``"0"``, ``"?"``), or
    a placeholder word (:data:`PLACEHOLDER_WORDS`)."""
    if not isinstance(entry, str):
        return True
    text = entry.strip().strip(".,;:!?-_*'\"()[]").lower()
    return not any(c.isalpha() for c in entry) or text in PLACEHOLDER_WORDS


def is_unsourced(text: Any) -> bool:
    """Whether a source text marks an estimate: it starts with UNSOURCED (any case), or it is
    a placeholder (:func:`is_placeholder`)."""
    return is_placeholder(text) or str(text).strip().upper().startswith(UNSOURCED)


def _placeholder_text(entry: Any) -> str:
    return f"UNSOURCED: the source entry {quoted(entry)} is a placeholder, not a source"


def _entries(table: Any, where: str, prefix: str = "") -> Iterator[tuple[str, Any]]:
    """A sources table's entries by full key; a sub-table (``deck.width_m = ...`` written
    without quotes) gives its entries under its name."""
    if not isinstance(table, Mapping):
        raise ParameterError(f"[{where}] in the bridge file must be a table of key = source")
    for key, value in table.items():
        if isinstance(value, Mapping):
            yield from _entries(value, where, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def _raw_entries(data: Mapping[str, Any]) -> dict[str, Any]:
    """The file's source entries by full key, as written: ``[sources]``, and each mode's
    ``[modes.sources]`` under ``modes[i].``."""
    out = dict(_entries(data.get("sources", {}), "sources"))
    modes = data.get("modes")
    if isinstance(modes, list):
        for i, m in enumerate(modes):
            if isinstance(m, Mapping):
                own = _entries(m.get("sources", {}), f"modes[{i}].sources", f"modes[{i}].")
                out.update(own)
    return out


def source_texts(data: Mapping[str, Any]) -> dict[str, str]:
    """The file's source entries by full key: ``[sources]`` as written, and each mode's
    ``[modes.sources]`` under ``modes[i].``; a placeholder entry (:func:`is_placeholder`) is
    given an UNSOURCED text that quotes it."""
    return {
        key: _placeholder_text(v) if is_placeholder(v) else v
        for key, v in _raw_entries(data).items()
    }


def given_keys(data: Mapping[str, Any]) -> set[str]:
    """Every key the file gives a value to, named as sources name it (``crowd.alpha``,
    ``modes[1].span_m``, ``g_m_per_s2``); the sources tables are not counted."""

    def walk(table: Mapping[str, Any], prefix: str, top: bool) -> Iterator[str]:
        for key, value in table.items():
            if key == "sources" and (top or prefix.startswith("modes[")):
                continue
            full = f"{prefix}{key}"
            if isinstance(value, Mapping):
                yield from walk(value, f"{full}.", False)
            elif isinstance(value, list) and value and all(isinstance(v, Mapping) for v in value):
                for i, v in enumerate(value):
                    yield from walk(v, f"{full}[{i}].", False)
            else:
                yield full

    return set(walk(data, "", True))


def stale_sources(data: Mapping[str, Any]) -> tuple[str, ...]:
    """The keys of the file's source entries for which the file gives no value (renamed or
    removed; a default the reader fills in for one is unsourced all the same), in table
    order (:data:`TABLE_ORDER`)."""
    given = given_keys(data)
    return tuple(in_table_order({k: "" for k in _raw_entries(data) if k not in given}))


class SourceLog:
    """The input keys one reading used, each with its source text (mutable while reading)."""

    def __init__(self, texts: Mapping[str, str]) -> None:
        self._texts = dict(texts)
        self._sources: dict[str, str] = {}
        self._defaults: dict[str, Any] = {}

    def given(self, key: str) -> None:
        """``key`` was read from the file: its source entry, or :data:`NO_ENTRY`."""
        self._sources[key] = self._texts.get(key, NO_ENTRY)

    def default(self, key: str, value: Any, why: str) -> None:
        """``key`` was filled in with ``value``; ``why`` says where the default comes from."""
        self._sources[key] = f"UNSOURCED: not in the file; the reader's default {value} ({why})"
        self._defaults[key] = value

    def source(self, key: str) -> str:
        """The source text logged for ``key`` (KeyError if it was not logged)."""
        return self._sources[key]

    def defaults(self) -> dict[str, Any]:
        """The value of every default filled in so far, by key (what a sensitivity study
        varies for a key the file does not give)."""
        return dict(self._defaults)

    def sources(self) -> dict[str, str]:
        """Every input key used so far with its source text, table by table in the order of
        :data:`TABLE_ORDER` (and as read within a table)."""
        return in_table_order(self._sources)


#: The order keys are listed in: the file's tables as docs/bridge.md describes them.
TABLE_ORDER = (
    "deck",
    "cables",
    "crowd",
    "walkers",
    "modes",
    "analysis",
    "synchrony",
    "fragility",
    "response",
)


def in_table_order(sources: Mapping[str, str]) -> dict[str, str]:
    """``sources`` with its keys grouped by table (:data:`TABLE_ORDER`, then the rest)."""

    def rank(item: tuple[int, str]) -> tuple[int, int]:
        i, key = item
        table = key.split(".")[0].split("[")[0]
        return (TABLE_ORDER.index(table) if table in TABLE_ORDER else len(TABLE_ORDER), i)

    keys = [k for _, k in sorted(enumerate(sources), key=rank)]
    return {k: sources[k] for k in keys}


class Table:
    """One TOML table of a bridge file, read key by key into a :class:`SourceLog`.

    ``prefix`` is the table's name in messages and source keys (``deck``, ``modes[1]``).
    """

    def __init__(self, data: Any, prefix: str, log: SourceLog) -> None:
        if not isinstance(data, dict):
            raise ParameterError(f"[{prefix}] in the bridge file must be a table")
        self.data, self.prefix, self.log = data, prefix, log

    def key(self, key: str) -> str:
        """The full key, as messages and sources name it."""
        return f"{self.prefix}.{key}"

    def has(self, key: str) -> bool:
        return key in self.data

    def need(self, key: str) -> Any:
        """An input the file must give."""
        if key not in self.data:
            raise ParameterError(f"{self.key(key)} is missing from the bridge file")
        self.log.given(self.key(key))
        return self.data[key]

    def get(self, key: str, default: Any, why: str) -> Any:
        """An input with a default: logged as given, or as filled in (and so unsourced)."""
        if key in self.data:
            self.log.given(self.key(key))
            return self.data[key]
        self.log.default(self.key(key), default, why)
        return default

    def setting(self, key: str, default: Any = None) -> Any:
        """A run setting (paths, a duration, a name): no source needed, nothing logged."""
        return self.data.get(key, default)
