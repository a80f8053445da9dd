"""``sdesim spectrum``: the moment Lyapunov exponents Lambda(p) and the almost-sure exponent."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from sdesim.cli.flags import add_common, add_physics, number
from sdesim.cli.output import Printed


def add_spectrum(sub: Any) -> None:
    p = sub.add_parser(
        "spectrum",
        help="moment Lyapunov exponents Lambda(p) and the almost-sure exponent (MC and analytic)",
    )
    add_physics(p)
    p.add_argument(
        "--p",
        nargs="+",
        type=number("p"),
        default=None,
        metavar="P",
        help="moment orders, real, |p| <= 12 (-1 -0.5 0.5 1 2 4 6)",
    )
    p.add_argument("--paths", type=int, default=4096, help="sample paths >= 2 (4096)")
    p.add_argument("--t-end", type=number("t-end"), default=1000.0, help="end time > 0 (1000)")
    p.add_argument("--dt", type=number("dt"), default=0.05, help="time step (0.05)")
    p.add_argument("--seed", type=int, default=0, help="random seed >= 0 (0)")
    p.add_argument("--estimator", choices=("auto", "plain", "robust"), default="auto")
    p.add_argument("--plot", type=Path, default=None, help="Lambda(p) against p (png, pdf)")
    add_common(p)
    p.set_defaults(handler=spectrum)


def spectrum(a: argparse.Namespace) -> Printed:
    from sdesim.driver.spectrum import DEFAULT_P, moment_spectrum
    from sdesim.plots import plot_spectrum

    kw: dict[str, Any] = dict(
        p=DEFAULT_P if a.p is None else a.p,
        paths=a.paths,
        t_end=a.t_end,
        dt=a.dt,
        seed=a.seed,
        estimator=a.estimator,
        progress=not (a.quiet or a.json),
    )
    if a.family is not None:
        r = moment_spectrum(a.family.system(), **kw)
    else:
        r = moment_spectrum(a.eta, a.omega, a.b, a.Omega, a.gamma, **kw)
    after = {"plot": str(plot_spectrum(r, a.plot))} if a.plot else {}
    return Printed(r, after=after)
