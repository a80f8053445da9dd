"""The observed onsets the package holds (the example bridge files of
``sdesim/examples/bridges``), the evidence the headline model is chosen on
(:mod:`analytic.bridge.headline`), with the assessed file's own."""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache
from pathlib import Path

from analytic.bridge import read_bridge_file
from analytic.bridge.onsets import OnsetRow, onset_rows

__all__ = ["HELD", "evidence", "held_onsets"]

#: The bridge files whose onsets the package holds.
HELD = Path(__file__).resolve().parents[1] / "examples" / "bridges"


@cache
def held_onsets(skip: frozenset[str] = frozenset()) -> tuple[OnsetRow, ...]:
    """Every observed onset of the files in :data:`HELD` with each model's prediction, the
    files named ``skip`` (their ``name``) left out."""
    rows: list[OnsetRow] = []
    for path in sorted(HELD.glob("*.toml")):
        bf = read_bridge_file(path)
        if bf.name not in skip:
            rows.extend(onset_rows(bf))
    return tuple(rows)


def evidence(own: Sequence[OnsetRow], name: str) -> tuple[OnsetRow, ...]:
    """The assessed file's onsets ``own`` (its ``name``), then the package's held ones of
    other bridges: a held file of the same name is the file itself, read once."""
    return (*own, *held_onsets(frozenset({name})))
