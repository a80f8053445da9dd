"""The flags the commands share: the parser class, one function a group of flags, and the
translation of a library message's parameter names into the flags as typed.

The flags and their defaults are a contract other tools call (add, never rename or drop);
each command's own flags are in its module (:mod:`sdesim.cli.parser` lists them).
"""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn

from analytic._validate import ParameterError
from sdesim.schemes import NOISE_CHOICES, SCHEME_CHOICES

EXIT_BAD_INPUT = 2


#: What argparse should take for a negative number, not an option: ``-1``, ``-.5``,
#: ``-1e-300``, ``-inf`` (argparse's own pattern misses the exponent forms).
_NEGATIVE_NUMBER = re.compile(
    r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE
)


class Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (and exit status 2), not a usage dump, and a
    negative number in any notation is a value."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def number(name: str) -> Callable[[str], float]:
    def conv(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} = {text!r} is not a number") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(
                f"{name} = {text} is outside the allowed range: must be finite"
            )
        return value

    conv.__name__ = name
    return conv


#: Eq. (8)'s defaults for the flags that have one (applied after parsing, so that a flag given
#: beside ``--system`` is seen and refused rather than silently ignored).
EQ8_DEFAULTS = {"eta": 0.005, "Omega": 1.0, "gamma": 0.5}


def add_physics(p: argparse.ArgumentParser, *, omega: bool = True, b: bool = True) -> None:
    """Eq. (8)'s coefficients (``--omega`` and ``--b`` required unless ``--system`` is given),
    and ``--system FILE [--set NAME=VALUE ...]`` for any linear system instead."""
    p.add_argument(
        "--eta", type=number("eta"), default=None, help="damping coefficient eta >= 0 [1/s] (0.005)"
    )
    if omega:
        p.add_argument(
            "--omega",
            type=number("omega"),
            default=None,
            help="natural frequency omega > 0 [rad/s]",
        )
    if b:
        p.add_argument("--b", type=number("b"), default=None, help="parametric depth b >= 0")
    p.add_argument(
        "--Omega",
        type=number("Omega"),
        default=None,
        help="crowd frequency Omega > 0 [rad/s] (1.0)",
    )
    p.add_argument(
        "--gamma", type=number("gamma"), default=None, help="phase noise gamma >= 0 (0.5)"
    )
    add_system(p)


def add_system(p: argparse.ArgumentParser) -> None:
    """``--system FILE [--set NAME=VALUE ...]``: any linear system instead of eq. (8)."""
    p.add_argument(
        "--system",
        type=Path,
        default=None,
        metavar="FILE",
        help="a linear system file (TOML, docs/systems.md) instead of eq. (8)'s flags",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="with --system: set one of the system's parameters (repeatable)",
    )


def resolve_model(a: argparse.Namespace) -> None:
    """After parsing: eq. (8)'s defaults filled in and its required flags checked, or, with
    ``--system``, the family read with the ``--set`` values as its defaults (``a.family``)
    and eq. (8)'s flags refused.  Errors are :class:`~analytic.ParameterError` naming the
    flag."""
    if not hasattr(a, "system"):
        return
    eq8 = [n for n in ("eta", "omega", "b", "Omega", "gamma") if hasattr(a, n)]
    if a.system is None:
        a.family = None
        if a.set:
            raise ParameterError(f"--set = {a.set[0]!r} is not allowed without --system FILE")
        for n in eq8:
            if getattr(a, n) is None:
                if n not in EQ8_DEFAULTS:
                    raise ParameterError(f"--{n} is required (or give --system FILE)")
                setattr(a, n, EQ8_DEFAULTS[n])
        return
    given = [n for n in eq8 if getattr(a, n) is not None]
    if given:
        raise ParameterError(
            f"--{given[0]} is eq. (8)'s: with --system FILE set the system's parameters with "
            f"--set NAME=VALUE"
        )
    a.family = read_family(a.system, a.set)


def read_family(path: Path, sets: list[str]) -> Any:
    """The system family of ``path`` with the ``NAME=VALUE`` texts ``sets`` as its values."""
    import dataclasses

    from analytic.systems import read_family

    family = read_family(path)
    values: dict[str, float] = {}
    for text in sets:
        name, eq, value = text.partition("=")
        if not eq or not name.strip():
            raise ParameterError(f"--set = {text!r} is not of the form NAME=VALUE")
        try:
            values[name.strip()] = float(value)
        except ValueError:
            raise ParameterError(f"--set = {text!r}: {value!r} is not a number") from None
    try:
        checked = family.values(**values)
    except ParameterError as exc:
        raise ParameterError(f"--set: {exc}") from None
    return dataclasses.replace(family, defaults=checked)


def add_mc(p: argparse.ArgumentParser) -> None:
    p.add_argument("--paths", type=int, default=4096, help="sample paths >= 2 (4096)")
    p.add_argument("--t-end", type=number("t-end"), default=1000.0, help="end time > 0 (1000)")
    p.add_argument("--dt", type=number("dt"), default=0.05, help="time step (0.05)")
    p.add_argument(
        "--scheme",
        choices=SCHEME_CHOICES,
        default="default",
        help="default: strang-3pt for gamma > 0, yoshida4 at gamma = 0 (docs/schemes.md)",
    )
    p.add_argument(
        "--noise",
        choices=NOISE_CHOICES,
        default="auto",
        help="law of the phase increments; auto: the scheme's own (three-point for default)",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed >= 0 (0)")


def add_sequential(p: argparse.ArgumentParser, *, decide: bool = True, budget: str = "") -> None:
    p.add_argument(
        "--target-halfwidth",
        type=number("target-halfwidth"),
        default=None,
        help="add paths (doubling) until the 95%% half-width is at most this [1/time]",
    )
    if decide:
        p.add_argument(
            "--decide",
            action="store_true",
            help="add paths until the sign of the rate is settled at 95%% over all looks",
        )
    p.add_argument(
        "--max-paths",
        type=int,
        default=None,
        help=f"most paths a point may use ({budget or '64 x --paths'})",
    )
    p.add_argument(
        "--max-seconds",
        type=number("max-seconds"),
        default=None,
        help=f"wall-clock budget of the sequential run [s] ({'240' if budget else 'none'})",
    )


def add_common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print exactly one JSON object on stdout")
    p.add_argument("--quiet", action="store_true", help="no progress bars")


def as_typed(message: str, parser: argparse.ArgumentParser, command: str) -> str:
    """A library message with its parameter names as the flags the user typed (``t_end`` ->
    ``--t-end``): the parameter it starts with, and every name with an underscore."""
    sub = next(
        a.choices[command] for a in parser._actions if isinstance(a, argparse._SubParsersAction)
    )
    for action in sub._actions:
        flags = [o for o in action.option_strings if o.startswith("--")]
        if not flags or action.dest in ("help", "json", "quiet"):
            continue
        dest, flag = action.dest, flags[0]
        if message.startswith(f"{dest} "):
            message = flag + message[len(dest) :]
        if "_" in dest:
            message = re.sub(rf"(?<![-\w]){re.escape(dest)}\b", flag, message)
    return message
