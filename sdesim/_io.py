"""Writing results safely and with their provenance (parameters, version, time of run).

Files are written to a temporary name in the same folder and renamed into place, so an
interrupted run never leaves a partial or corrupt file under the name asked for.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import json
import os
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any, Literal

import numpy as np


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a long run; the message says where it stopped (nothing was written)."""


class Stage:
    """Context for a long loop: Ctrl-C inside it becomes :class:`Interrupted` saying where.

    ``with Stage("chunk", n) as stage: for c in stage.track(range(n)): ...``
    """

    def __init__(self, what: str, total: int) -> None:
        self.what, self.total, self.at = what, total, 0

    def __enter__(self) -> Stage:
        return self

    def __exit__(self, typ: Any, exc: Any, tb: Any) -> Literal[False]:
        if (
            typ is not None
            and issubclass(typ, KeyboardInterrupt)
            and not issubclass(typ, Interrupted)
        ):
            raise Interrupted(f"stopped in {self.what} {self.at + 1} of {self.total}") from None
        return False

    def track(self, iterable: Any) -> Iterator[Any]:
        for i, item in enumerate(iterable):
            self.at = i
            yield item


def package_version() -> str:
    try:
        from importlib.metadata import version

        return version("sdesim")
    except Exception:  # pragma: no cover - running from a source tree without install
        return "0+unknown"


def provenance(**params: Any) -> dict[str, Any]:
    """Parameters plus package version and UTC time of run, for every saved result."""
    return {
        "parameters": {k: _plain(v) for k, v in params.items()},
        "version": package_version(),
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    }


def _plain(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return _plain(v.tolist())
    if isinstance(v, (np.floating, np.integer, np.bool_)):
        return v.item()
    if isinstance(v, (tuple, list)):
        return [_plain(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, float) and not np.isfinite(v):
        return None
    return v


def to_json(obj: Any) -> str:
    """One JSON object; NaN and inf become null (JSON has neither)."""
    return json.dumps(_plain(obj), allow_nan=False, sort_keys=False)


def _umask() -> int:
    """The process's umask (read by setting it, and set back at once)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` only on success."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        # mkstemp makes the file 0600; an output file gets what open() would give it, the
        # user's umask applied to 0666
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_atomic(path: str | os.PathLike, writer: Callable[[Path], None]) -> Path:
    """Call ``writer(tmp_path)`` and move the file into place."""
    with atomic_path(path) as tmp:
        writer(tmp)
    return Path(path)


def write_csv(
    path: str | os.PathLike, columns: dict[str, np.ndarray], meta: dict[str, Any]
) -> Path:
    """CSV with a ``# key: value`` header carrying the provenance, then named columns."""
    names = list(columns)
    data = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    header = "\n".join(f"{k}: {to_json(v)}" for k, v in meta.items()) + "\n" + ",".join(names)

    def writer(tmp: Path) -> None:
        np.savetxt(tmp, data, delimiter=",", header=header, comments="# ", fmt="%.10g")

    return write_atomic(path, writer)


def read_csv(path: str | os.PathLike) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Read back what :func:`write_csv` wrote: (columns, metadata)."""
    meta: dict[str, Any] = {}
    lines = Path(path).read_text().splitlines()
    names: list[str] = []
    for line in lines:
        if not line.startswith("#"):
            break
        body = line[2:]
        if ": " in body and not body.startswith(","):
            k, v = body.split(": ", 1)
            meta[k] = json.loads(v)
        else:
            names = body.split(",")
    data = np.loadtxt(path, delimiter=",", comments="#", ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}, meta


def check_output_path(name: str, path: str | os.PathLike) -> None:
    """Refuse, before any work, an output file that cannot be written: a directory, or a
    file in a directory that does not exist or cannot be written to."""
    from analytic._validate import ParameterError

    p = Path(path)
    if str(path) == "" or p.is_dir():
        raise ParameterError(f"{name} = {str(path)!r} is a directory: give a file name")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.is_dir():
        raise ParameterError(
            f"{name} = {str(path)!r}: its directory {str(parent)!r} does not exist"
        )
    if not os.access(parent, os.W_OK):
        raise ParameterError(f"{name} = {str(path)!r}: its directory cannot be written to")


def check_figure_path(name: str, path: str | os.PathLike) -> None:
    """Refuse, before any work, a figure file whose suffix matplotlib cannot write (or that
    :func:`check_output_path` refuses)."""
    from matplotlib.backend_bases import FigureCanvasBase

    from analytic._validate import ParameterError

    check_output_path(name, path)
    formats = sorted(FigureCanvasBase.get_supported_filetypes())
    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    if fmt not in formats:
        raise ParameterError(
            f"{name} = {str(path)!r} is not a figure file matplotlib can write: its suffix must "
            f"be one of {', '.join('.' + f for f in formats)}"
        )


def save_figure(fig: Any, path: str | os.PathLike, **kw: Any) -> Path:
    """Save a matplotlib figure atomically (format from the suffix)."""
    fmt = Path(path).suffix.lstrip(".") or "png"
    return write_atomic(path, lambda tmp: fig.savefig(tmp, format=fmt, **kw))
