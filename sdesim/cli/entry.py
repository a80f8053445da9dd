"""``sdesim``'s entry point: parse, run the command's handler, print its result, exit.

Exit status: 0; 2 for bad input (one line on stderr naming the flag as typed and its allowed
range); 130 on Ctrl-C (nothing half-written is left); 1 when ``reproduce --check`` finds a
difference.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from analytic._validate import ParameterError
from sdesim.cli.flags import EXIT_BAD_INPUT, as_typed, resolve_model
from sdesim.cli.output import Printed
from sdesim.cli.parser import build_parser
from sdesim.cores import use_every_core

EXIT_INTERRUPTED = 130


def _check_files(a: argparse.Namespace) -> None:
    """Every file a command writes, checked before the work it would end."""
    from sdesim._io import check_figure_path, check_output_path

    figures = {"plot": "--plot", **({"out": "--out"} if a.command == "chart" else {})}
    for attr, flag in figures.items():
        if getattr(a, attr, None) is not None:
            check_figure_path(flag, getattr(a, attr))
    others = {"data": "--data", "report": "--report"}
    if a.command == "simulate":
        others["out"] = "--out"
    for attr, flag in others.items():
        if getattr(a, attr, None) is not None:
            check_output_path(flag, getattr(a, attr))


def _emit(out: Printed, as_json: bool) -> None:
    """The result's text, or exactly one JSON object carrying the version and time of run."""
    if not as_json:
        print(out.format())
        return
    from sdesim._io import provenance, to_json

    d = out.as_dict()
    stamp = provenance()
    d.setdefault("version", stamp["version"])
    d.setdefault("created", stamp["created"])
    print(to_json(d))


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``sdesim ARGV``; return the exit status."""
    if argv is None:  # the command itself, not a test: one CPU device per core (2x on 2 cores)
        use_every_core()
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        _check_files(args)
        resolve_model(args)
        out: Printed = args.handler(args)
    except ParameterError as exc:
        print(
            f"sdesim {args.command}: error: {as_typed(str(exc), parser, args.command)}",
            file=sys.stderr,
        )
        return EXIT_BAD_INPUT
    except KeyboardInterrupt as exc:
        where = f" ({exc})" if str(exc) else ""
        print(
            f"sdesim {args.command}: interrupted{where}; no output file was written (results are "
            "written under a temporary name and renamed only when complete)",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    _emit(out, args.json)
    return out.status
