"""A TOML file read whole, every failure a :class:`~analytic._validate.ParameterError` naming
the file (the bridge file and the system file alike)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from analytic._validate import ParameterError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["load_toml"]


def load_toml(path: str | Path, kind: str) -> dict[str, Any]:
    """The tables of the TOML file ``path``; ``kind`` (``"bridge file"``, ``"system file"``)
    names it in the error for a file that does not exist, cannot be read or is not valid TOML."""
    p = Path(path)
    try:
        return tomllib.loads(p.read_text())
    except FileNotFoundError:
        raise ParameterError(f"{kind} {str(p)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{kind} {str(p)!r} cannot be read: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{kind} {str(p)!r} is not valid TOML: {exc}") from None
