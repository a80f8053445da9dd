"""The Monte Carlo commands: ``simulate`` (one ensemble, saved with ``--out``) and ``show``
(a saved run read back)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from analytic._validate import ParameterError
from sdesim.cli.flags import add_common, add_mc, add_physics, add_sequential, number
from sdesim.cli.output import Printed, Record


def add_simulate(sub: Any) -> None:
    p = sub.add_parser("simulate", help="Monte Carlo ensemble of eq. (8) (and eq. 6 with --forced)")
    add_physics(p)
    add_mc(p)
    p.add_argument("--estimator", choices=("auto", "plain", "robust"), default="auto")
    add_sequential(p)
    p.add_argument("--forced", action="store_true", help="also integrate the forced eq. (6)")
    p.add_argument(
        "--eps3",
        type=number("eps3"),
        default=1.0,
        help="forcing amplitude of eq. (6) [rad/s^2]; the response is linear in it (1.0)",
    )
    p.add_argument("--dtype", choices=("float64", "float32"), default="float64")
    p.add_argument("--out", type=Path, default=None, help="save the run (npz, with its parameters)")
    p.add_argument("--plot", type=Path, default=None, help="E[Q](t) on a log scale (png, pdf)")
    add_common(p)
    p.set_defaults(handler=simulate)


def simulate(a: argparse.Namespace) -> Printed:
    from analytic import growth_rate
    from sdesim import driver

    kw: dict[str, Any] = dict(
        paths=a.paths,
        t_end=a.t_end,
        dt=a.dt,
        scheme=a.scheme,
        noise=a.noise,
        estimator=a.estimator,
        seed=a.seed,
        dtype=a.dtype,
        progress=not (a.quiet or a.json),
        target_halfwidth=a.target_halfwidth,
        decide=a.decide,
        max_paths=a.max_paths,
        max_seconds=a.max_seconds,
    )
    if a.family is not None:
        return _simulate_system(a, kw)
    # eq. (8) is the same under b -> -b (psi -> psi + pi): the analytic rate of |b|, checked
    # before the ensemble runs
    ref = growth_rate(a.eta, a.omega, abs(a.b), a.Omega, a.gamma)
    r = driver.simulate(
        a.eta,
        a.omega,
        a.b,
        a.Omega,
        a.gamma,
        forced=a.forced,
        eps3=a.eps3 if a.forced else None,
        **kw,
    )
    return _printed(a, r, ref)


def _simulate_system(a: argparse.Namespace, kw: dict[str, Any]) -> Printed:
    from analytic import growth_rate
    from sdesim import simulate

    if a.forced:
        raise ParameterError(
            "--forced is eq. (6)'s (the bridge's forced response): not with --system"
        )
    system = a.family.system()
    ref = growth_rate(system)  # checked before the ensemble runs
    return _printed(a, simulate(system, **kw), ref)


def _printed(a: argparse.Namespace, r: Any, ref: Any) -> Printed:
    """The run's result with the analytic rate beside it, and the files asked for."""
    from sdesim.saved import plot_run, save_run

    analytic = {k: ref.as_dict()[k] for k in ("growth_rate", "method", "converged")}
    after: dict[str, Any] = {"analytic": analytic}
    if a.out:
        after["out"] = str(save_run(a.out, r, analytic=analytic))
    if a.plot:
        after["plot"] = str(plot_run(a.plot, r, analytic_rate=ref.growth_rate))
    note = f"  analytic ({ref.method}): {ref.growth_rate:+.6g}"
    return Printed(r, after=after, notes=(note,))


def add_show(sub: Any) -> None:
    p = sub.add_parser("show", help="read a saved run (simulate --out) back, print and re-plot it")
    p.add_argument("file", type=Path)
    p.add_argument("--plot", type=Path, default=None)
    add_common(p)
    p.set_defaults(handler=show)


def show(a: argparse.Namespace) -> Printed:
    from sdesim.saved import load_run, plot_run

    try:
        run = load_run(a.file)
    except (OSError, ValueError, KeyError) as exc:
        raise ParameterError(
            f"run file {str(a.file)!r} cannot be read: it must be an .npz written by "
            f"'sdesim simulate --out' ({type(exc).__name__})"
        ) from None
    meta = run["meta"]
    p, r = meta["parameters"], meta["result"]
    saved = {**r, **p, "version": meta["version"], "created": meta["created"], "file": str(a.file)}
    text = (
        f"{a.file}: growth rate {r['growth_rate']:+.6g}  95% [{r['ci95'][0]:+.6g}, "
        f"{r['ci95'][1]:+.6g}] ({p['scheme']}, {p['estimator']}, {p['paths']} paths, "
        f"T = {p['t_end']:g}, dt = {p['dt']:g}, seed {p['seed']}; sdesim {meta['version']}, "
        f"{meta['created']})"
    )
    after = {"plot": str(plot_run(a.plot, run))} if a.plot else {}
    return Printed(Record(saved, text), after=after)
