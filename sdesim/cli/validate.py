"""``sdesim validate``: the Monte Carlo against the analytic half at many points."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from sdesim.cli.flags import add_common, add_mc, add_sequential, add_system
from sdesim.cli.output import Printed


def add_validate(sub: Any) -> None:
    p = sub.add_parser("validate", help="Monte Carlo against the hierarchy/Floquet at many points")
    p.add_argument(
        "--points",
        type=Path,
        default=None,
        help="CSV with columns eta,omega,b,Omega,gamma (with --system: columns named by the "
        "system's parameters; default its --set values)",
    )
    add_system(p)
    add_mc(p)
    add_sequential(p, decide=False, budget="32 x --paths")
    p.add_argument(
        "--fixed",
        action="store_true",
        help="run exactly --paths a point (no looks); default: run each point until its "
        "interval is at most half the analytic rate's size, within the budget",
    )
    p.add_argument(
        "--no-almost-sure",
        action="store_true",
        help="skip the almost-sure exponent's check (default: lambda by Monte Carlo, one more "
        "fixed ensemble of --paths a point, against analytic.lyapunov_exponent for 2-D points)",
    )
    p.add_argument("--plot", type=Path, default=None)
    add_common(p)
    p.set_defaults(handler=validate)


def validate(a: argparse.Namespace) -> Printed:
    from sdesim.validate import DEFAULT_POINTS, Validation, plot_validation, read_points
    from sdesim.validate import validate as check_points

    if a.family is not None:
        pts = read_points(a.points, a.family) if a.points else [a.family.system()]
    else:
        pts = read_points(a.points) if a.points else list(DEFAULT_POINTS)
    quiet = a.quiet or a.json
    settings = dict(
        paths=a.paths, t_end=a.t_end, dt=a.dt, scheme=a.scheme, noise=a.noise, seed=a.seed
    )
    checks = check_points(
        pts,
        **settings,
        progress=not quiet,
        say=None if quiet else (lambda m: print(m, file=sys.stderr)),
        target_halfwidth=a.target_halfwidth,
        max_paths=a.max_paths,
        max_seconds=a.max_seconds,
        adaptive=not a.fixed,
        almost_sure=not a.no_almost_sure,
    )
    result = Validation(tuple(checks), **settings, adaptive=not a.fixed)
    after = {"plot": str(plot_validation(checks, a.plot))} if a.plot else {}
    return Printed(result, after=after)
