"""``--criterion`` of ``chart`` and ``bmin``: the mean-square boundary (the hierarchy's), the
almost-sure one (lambda = 0, :mod:`analytic.almost_sure_plane`), or both.

The JSON keeps every key of the mean-square result at the top level, whatever the criterion,
and adds ``criterion`` and, where the almost-sure boundary was found, ``almost_sure``
(``b_min``, ``omega_at``, ``at_edge`` and its ``curve``: ``x_values``, ``y_crit``, ``found``,
``confirmed``, ``truncation``, ``method``).  For n > 2 the almost-sure exponent is not computed
analytically: ``--criterion almost-sure`` (or ``both``) is refused there, exit 2.
"""

from __future__ import annotations

import argparse
from typing import Any

__all__ = ["CRITERIA", "add_criterion", "almost_sure_eq8", "almost_sure_system", "refuse", "wanted"]

CRITERIA = ("mean-square", "almost-sure", "both")


def add_criterion(p: argparse.ArgumentParser, default: str, what: str) -> None:
    p.add_argument(
        "--criterion",
        choices=CRITERIA,
        default=default,
        help=f"{what} ({default}); almost-sure: lambda = 0 from the angle-phase eigenproblem, "
        "two-dimensional systems only; both: the two boundaries with a legend",
    )


def wanted(a: argparse.Namespace) -> bool:
    """The almost-sure boundary is asked for."""
    return bool(a.criterion != "mean-square")


def refuse(a: argparse.Namespace) -> None:
    """Refuse the almost-sure criterion for a family with n != 2 before any work is done."""
    from analytic._validate import ParameterError

    if wanted(a) and a.family is not None and a.family.n != 2:
        raise ParameterError(
            f"--criterion {a.criterion}: {a.family.name} has n = {a.family.n}; the almost-sure "
            "exponent is computed analytically for two-dimensional systems only (for n > 2 the "
            "mean-square chart and the Monte Carlo remain)"
        )


def almost_sure_eq8(a: argparse.Namespace, ms_curve: Any) -> Any:
    """Eq. (8)'s almost-sure least critical b (with its curve) over ``ms_curve``'s omegas."""
    from analytic.almost_sure_plane import eq8_almost_sure_least

    return eq8_almost_sure_least(a.eta, a.Omega, a.gamma, ms_curve)


def almost_sure_system(a: argparse.Namespace, ms_curve: Any) -> Any:
    """A 2-D family's almost-sure least critical y over ``ms_curve``'s x values (refused, as a
    ParameterError naming the flag, for n > 2)."""
    from analytic.almost_sure_plane import system_almost_sure_least

    return system_almost_sure_least(a.family, ms_curve)


def keys(a: argparse.Namespace, least: Any) -> dict[str, Any]:
    """The JSON's added keys."""
    out: dict[str, Any] = {"criterion": a.criterion}
    if least is not None:
        out["almost_sure"] = least.as_dict()
    return out


def notes(least: Any) -> tuple[str, ...]:
    return () if least is None else (least.format(),)
