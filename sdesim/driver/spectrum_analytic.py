"""The analytic half of ``sdesim spectrum``: ``Lambda(p)`` beside the Monte Carlo's for every
``p`` it can be computed at, the almost-sure exponent and the stability index.

* ``p = 0``: 0, exactly;
* gamma = 0: ``p / 2`` times Floquet's mean-square rate (every path grows like the top Floquet
  exponent), so ``lambda`` is half that rate and there is no stability index;
* even ``p >= 2``: the p-th moment hierarchy (:func:`analytic.moment_exponent`; eq. 8's own
  :func:`analytic.moment_lyapunov_exponent` for eq. 8's points);
* any other real ``p`` of a two-dimensional system (eq. 8 among them) at gamma > 0: the
  angle-phase eigenproblem (:func:`analytic.moment_lyapunov`), and from it ``lambda``
  (:func:`analytic.lyapunov_exponent`) and ``delta`` (:func:`analytic.stability_index`).
  Values that did not settle in the truncation are left out (``None``), as are n > 2's, where
  only the even-p hierarchies and the Monte Carlo remain.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from analytic.systems import LinearSystem, mathieu
from sdesim.driver.subject import Subject

__all__ = ["AnalyticSpectrum", "analytic_values", "subject_analytic"]

#: The analytic method's name for values from the angle-phase eigenproblem.
ANGULAR = "angular"


@dataclass(frozen=True)
class AnalyticSpectrum:
    """The analytic values beside a spectrum run.

    Attributes
    ----------
    values : list of float or None
        ``Lambda(p)`` per ``p`` [1/time], None where there is none.
    methods : list of str or None
        ``'exact'``, ``'floquet'``, ``'hierarchy'``, ``'angular'`` or None, per ``p``.
    lyapunov : float or None
        The almost-sure exponent ``Lambda'(0)`` [1/time].
    stability_index : float or None
        ``delta != 0`` with ``Lambda(delta) = 0``; None where there is none (or none found).
    """

    values: list[float | None]
    methods: list[str | None]
    lyapunov: float | None
    stability_index: float | None


def analytic_values(
    p: tuple[float, ...],
    floquet: float | None,
    moment: Callable[[int], float | None],
    real: Callable[[float], float | None] | None = None,
) -> tuple[list[float | None], list[str | None]]:
    """The analytic ``Lambda(p)`` where there is one: ``0`` at ``p = 0``, ``p / 2`` times
    Floquet's mean-square rate ``floquet`` at gamma = 0, ``moment(p)``, the p-th moment
    hierarchy's, for even ``p >= 2``, and ``real(p)`` (the angle-phase eigenproblem, where it
    applies) for any other ``p`` (``None`` where neither gives one)."""
    from analytic.moments import MAX_MOMENT

    values: list[float | None] = []
    methods: list[str | None] = []
    for q in p:
        if q == 0.0:
            values.append(0.0)
            methods.append("exact")
        elif floquet is not None:
            values.append(0.5 * q * float(floquet))
            methods.append("floquet")
        elif (
            q >= 2
            and q <= MAX_MOMENT
            and float(q).is_integer()
            and int(q) % 2 == 0
            and (value := moment(int(q))) is not None
        ):
            values.append(float(value))
            methods.append("hierarchy")
        elif real is not None and (value := real(q)) is not None:
            values.append(float(value))
            methods.append(ANGULAR)
        else:
            values.append(None)
            methods.append(None)
    return values, methods


def _angular(system: LinearSystem) -> Callable[[float], float | None] | None:
    """``Lambda(p)`` at any real p from :func:`analytic.moment_lyapunov` where it applies
    (n = 2, gamma > 0), None where it settled nowhere."""
    from analytic import moment_lyapunov

    if system.n != 2 or system.gamma == 0.0:
        return None

    def value(q: float) -> float | None:
        r = moment_lyapunov(system, q)
        return r.moment_exponent if r.converged else None

    return value


def _almost_sure(system: LinearSystem, floquet: float | None) -> tuple[float | None, float | None]:
    """(lambda, delta): half Floquet's rate and no delta at gamma = 0; the angle-phase
    eigenproblem's for n = 2 (None where unsettled); none for n > 2."""
    from analytic import lyapunov_exponent, stability_index

    if floquet is not None:
        return 0.5 * float(floquet), None
    if system.n != 2:
        return None, None
    lam = lyapunov_exponent(system)
    delta = stability_index(system)
    return (
        lam.lyapunov if lam.converged else None,
        delta.stability_index if delta.converged else None,
    )


def _eq8_analytic(point: tuple[float, ...], p: tuple[float, ...]) -> AnalyticSpectrum:
    """Eq. (8)'s: its own hierarchy for even p, Floquet at gamma = 0, the rest as a system's."""
    from analytic import floquet_growth_rate
    from analytic.moments import moment_lyapunov_exponent

    eta, omega, b, Omega, gamma = point
    floquet = float(floquet_growth_rate(eta, omega, b, Omega).growth_rate) if gamma == 0.0 else None
    system = mathieu(eta, omega, b, Omega, gamma)
    values, methods = analytic_values(
        p,
        floquet,
        lambda q: moment_lyapunov_exponent(eta, omega, b, Omega, gamma, q).growth_rate,
        _angular(system),
    )
    return AnalyticSpectrum(values, methods, *_almost_sure(system, floquet))


def _system_analytic(system: LinearSystem, p: tuple[float, ...]) -> AnalyticSpectrum:
    """A system's: Floquet at gamma = 0, the p-th moment exponent
    (:func:`analytic.moment_exponent`) for even p, the angle-phase eigenproblem for n = 2."""
    from analytic import moment_exponent
    from analytic.systems import floquet
    from analytic.systems.hierarchy import max_truncation_for

    rate = float(floquet(system).growth_rate) if system.gamma == 0.0 else None

    def moment(q: int) -> float | None:
        # start at the paper's n = 15, or lower where the p-th moment system would be too big
        top = max_truncation_for(system.n, q)
        if top < 1:
            return None  # no hierarchy of that size: the Monte Carlo alone
        return moment_exponent(system, q, truncation=min(15, top)).growth_rate

    values, methods = analytic_values(p, rate, moment, _angular(system))
    return AnalyticSpectrum(values, methods, *_almost_sure(system, rate))


def subject_analytic(subject: Subject, p: tuple[float, ...]) -> AnalyticSpectrum:
    """The analytic values beside a run: eq. (8)'s where eq. (8)'s step ran, the system's
    otherwise."""
    pts = subject.points
    if pts.structure is None:
        point = tuple(float(np.asarray(v)[0]) for v in pts.params[:5])
        return _eq8_analytic(point, p)
    assert subject.systems is not None
    return _system_analytic(subject.systems[0], p)
