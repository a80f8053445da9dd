"""The analytic half's commands: ``rate`` (one point), ``bmin`` (Fig. 6) and ``chart``
(Figs. 2-5)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from analytic._validate import ParameterError
from sdesim.cli import criterion as C
from sdesim.cli.flags import add_common, add_physics, number
from sdesim.cli.output import Printed, echo, wrote


def _truncation(p: argparse.ArgumentParser, text: str | None = None) -> None:
    from analytic.mathieu_hierarchy import DEFAULT_TRUNCATION

    p.add_argument("--truncation", type=int, default=DEFAULT_TRUNCATION, help=text)


def add_rate(sub: Any) -> None:
    p = sub.add_parser("rate", help="growth rate of E[th^2 + th th' + th'^2] at one point")
    add_physics(p)
    p.add_argument("--method", choices=("auto", "hierarchy", "floquet", "averaged"), default="auto")
    _truncation(p, "hierarchy truncation n >= 1 (15)")
    add_common(p)
    p.set_defaults(handler=rate)


def rate(a: argparse.Namespace) -> Printed:
    from analytic import growth_rate

    if a.family is not None:
        if a.method == "averaged":
            raise ParameterError("--method = 'averaged' is eq. (8)'s: not with --system")
        rs = growth_rate(a.family.system(), method=a.method, truncation=a.truncation)
        return Printed(rs)
    r = growth_rate(a.eta, a.omega, a.b, a.Omega, a.gamma, method=a.method, truncation=a.truncation)
    return Printed(r, before=echo(a, "eta", "omega", "b", "Omega", "gamma"))


def _axes(p: argparse.ArgumentParser) -> None:
    """With ``--system``: the two parameters of the plane and their windows."""
    p.add_argument(
        "--x", default=None, metavar="NAME", help="with --system: the abscissa's parameter"
    )
    p.add_argument(
        "--y", default=None, metavar="NAME", help="with --system: the searched parameter"
    )
    p.add_argument("--x-range", nargs=2, type=number("x-range"), default=None, metavar=("LO", "HI"))
    p.add_argument("--y-range", nargs=2, type=number("y-range"), default=None, metavar=("LO", "HI"))


def _plane(a: argparse.Namespace) -> dict[str, Any]:
    """``--x``, ``--y`` and their windows, checked to be given with ``--system``."""
    for flag in ("x", "y", "x_range", "y_range"):
        if getattr(a, flag) is None:
            raise ParameterError(
                f"--{flag.replace('_', '-')} is required with --system: the plane is two of "
                f"the system's parameters ({', '.join(a.family.parameter_names)})"
            )
    return dict(x=a.x, x_range=tuple(a.x_range), y=a.y, y_range=tuple(a.y_range))


def add_bmin(sub: Any) -> None:
    p = sub.add_parser("bmin", help="least critical b over a window of omega (Fig. 6)")
    add_physics(p, omega=False, b=False)
    p.add_argument("--omega-min", type=number("omega-min"), default=0.0)
    p.add_argument("--omega-max", type=number("omega-max"), default=2.0)
    p.add_argument("--b-max", type=number("b-max"), default=1.0)
    _axes(p)
    _truncation(p)
    C.add_criterion(p, "mean-square", "the boundary whose least value is sought")
    add_common(p)
    p.set_defaults(handler=bmin)


def bmin(a: argparse.Namespace) -> Printed:
    from analytic import b_min, least_critical

    C.refuse(a)
    if a.family is not None:
        least = least_critical(a.family, **_plane(a), truncation=a.truncation)
        extra = C.almost_sure_system(a, least.curve) if C.wanted(a) else None
        after = {"system": _family_info(a.family), **C.keys(a, extra)}
        return Printed(least, after=after, notes=C.notes(extra))

    r = b_min(
        a.eta,
        a.Omega,
        a.gamma,
        omega_range=(a.omega_min, a.omega_max),
        b_range=(0.0, a.b_max),
        truncation=a.truncation,
    )
    extra = C.almost_sure_eq8(a, r.curve) if C.wanted(a) else None
    before = echo(a, "eta", "Omega", "gamma")
    return Printed(r, before=before, after=C.keys(a, extra), notes=C.notes(extra))


#: The default chart draws the mean-square boundary alone: on the paper's grid (161 omegas,
#: b in [0, 1], eta = 0.005, Omega = 1) the almost-sure one makes the chart 1.7-1.9 times as
#: slow at gamma = 0.2-2, but 2.8-3.7 times at gamma = 0.1 (measured in three sittings on 2
#: shared cores; small gamma needs more harmonics of psi), at or past the 3x a default may
#: cost (issue 28): ``--criterion both`` draws the two.
CHART_DEFAULT = "mean-square"


def add_chart(sub: Any) -> None:
    p = sub.add_parser("chart", help="stability chart on the (omega, b) plane (Figs. 2-5)")
    add_physics(p, omega=False, b=False)
    p.add_argument(
        "--omega-range",
        nargs=2,
        type=number("omega-range"),
        default=[0.0, 2.0],
        metavar=("LO", "HI"),
    )
    p.add_argument(
        "--b-range", nargs=2, type=number("b-range"), default=[0.0, 1.0], metavar=("LO", "HI")
    )
    p.add_argument(
        "--out", type=Path, default=Path("chart.png"), help="figure file (png, pdf, svg)"
    )
    p.add_argument("--data", type=Path, default=None, help="CSV of the transition curve")
    p.add_argument(
        "--rates", action="store_true", help="shade by the growth rate on the grid (slower)"
    )
    _axes(p)
    _truncation(p)
    C.add_criterion(p, CHART_DEFAULT, "the boundary drawn")
    add_common(p)
    p.set_defaults(handler=chart)


def _family_info(family: Any) -> dict[str, Any]:
    """The JSON's ``system`` for a family's chart: its name, dimension and parameter values."""
    return {"name": family.name, "dimension": family.n, "parameters": dict(family.defaults)}


def _system_chart(a: argparse.Namespace) -> Printed:
    from analytic import system_chart
    from sdesim._io import provenance, save_figure, write_csv
    from sdesim.plots import plot_almost_sure, plot_system_chart, plt

    plane = _plane(a)
    C.refuse(a)
    c = system_chart(a.family, **plane, rates=a.rates, truncation=a.truncation)
    extra = C.almost_sure_system(a, c.curve) if C.wanted(a) else None
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    plot_system_chart(c, ax, title=a.family.name)
    if extra is not None:
        plot_almost_sure(ax, extra, float(c.grid_y[-1]))
    fig.tight_layout()
    save_figure(fig, a.out, dpi=150)
    plt.close(fig)
    meta = provenance(**plane, method=c.curve.method, truncation=c.curve.truncation)
    if a.data:
        columns = {a.x: c.curve.x_values, f"{a.y}_crit": c.curve.y_crit, "found": c.curve.found}
        write_csv(a.data, columns, meta)
    files = {"out": str(a.out), "data": str(a.data) if a.data else None}
    after = {**meta, "system": _family_info(a.family), **C.keys(a, extra)}
    return Printed(c, before=files, after=after, notes=C.notes(extra) + wrote(files))


def chart(a: argparse.Namespace) -> Printed:
    from analytic import stability_chart
    from sdesim._io import provenance, write_csv

    if a.family is not None:
        return _system_chart(a)

    c = stability_chart(
        a.eta,
        a.Omega,
        a.gamma,
        omega_range=tuple(a.omega_range),
        b_range=tuple(a.b_range),
        truncation=a.truncation,
        rates=a.rates,
    )
    extra = C.almost_sure_eq8(a, c.curve) if C.wanted(a) else None
    _draw(c, a.out, extra)
    meta = provenance(
        **echo(a, "eta", "Omega", "gamma", "omega_range", "b_range"),
        method=c.curve.method,
        truncation=c.curve.truncation,
    )
    if a.data:
        columns = ("omega", "b_crit", "found", "confirmed")
        write_csv(a.data, {k: getattr(c.curve, k) for k in columns}, meta)
    files = {"out": str(a.out), "data": str(a.data) if a.data else None}
    after = {**meta, **C.keys(a, extra)}
    return Printed(c, before=files, after=after, notes=C.notes(extra) + wrote(files))


def _draw(c: Any, path: Path, extra: Any = None) -> None:
    """The chart as a figure file (:func:`sdesim.plots.plot_chart` on one panel, the
    almost-sure boundary over it where ``extra`` holds it)."""
    from sdesim._io import save_figure
    from sdesim.plots import plot_almost_sure, plot_chart, plt

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    plot_chart(c, ax)
    if extra is not None:
        plot_almost_sure(ax, extra, float(c.grid_b[-1]))
    fig.tight_layout()
    save_figure(fig, path, dpi=150)
    plt.close(fig)
