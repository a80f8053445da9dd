"""Eqs. (6) and (8), written once: the parameters, the vector field, ``Q`` and the deck's motion.

The pendulum angle ``th`` [rad] of the section model obeys::

    th'' + eta th' + omega^2 [1 + b cos(psi)] th = eps3 cos(psi),   psi = Omega t + phi + gamma W(t)

(``eps3 = 0``: the homogeneous eq. 8; the paper's eq. 6 has ``eps1 = omega^2``, ``eps2 = b
omega^2``).  Time is in the model's units and ``Omega`` is an angular frequency
(docs/model.md).  Every scheme (:mod:`sdesim.schemes`), the discrete recursion
(:mod:`sdesim.discrete`), the chunk programs (:mod:`sdesim.driver`) and the bridge response
(:mod:`sdesim.bridge.response`) take the pieces of the equation from here; the functions act
elementwise on numpy or jax arrays alike.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

__all__ = [
    "Params",
    "SplitCoeffs",
    "acceleration",
    "parametric_kick",
    "damped_flow",
    "q_form",
    "amplitude_squared",
    "synchronised_gamma",
    "lateral_displacement_mm",
]


class Params(NamedTuple):
    """Parameters of eq. (6)/(8), each a scalar (or an array of one shape, for a batch).

    Attributes
    ----------
    eta : damping rate [1/time], ``>= 0``.
    omega : natural angular frequency [rad/time], ``>= 0``; ``eps1 = omega^2``.
    b : relative depth of the parametric excitation, ``eps2 = b omega^2``.
    Omega : mean angular frequency of the phase [rad/time].
    gamma : noise intensity of the phase [rad/sqrt(time)].
    eps3 : forcing amplitude of eq. (6) [rad/time^2]; 0 for eq. (8).
    """

    eta: Any
    omega: Any
    b: Any
    Omega: Any
    gamma: Any
    eps3: Any


class SplitCoeffs(NamedTuple):
    """The split step's constants over a step ``h``, shared by its two forms
    (:class:`sdesim.schemes.StrangSplit` and :class:`sdesim.schemes.StrangRotor`): the exact
    flow ``E(h)`` of :func:`damped_flow` and the factors of half a :func:`parametric_kick`."""

    e11: Any  # exact flow of th'' + eta th' + omega^2 th = 0 over h
    e12: Any
    e21: Any
    e22: Any
    kick: Any  # (h/2) b omega^2
    force: Any  # (h/2) eps3


def parametric_kick(theta: Any, cos_psi: Any, stiffness: Any, forcing: Any) -> Any:
    """The phase-dependent part of ``th''``: ``(forcing - stiffness th) cos psi``.

    With ``stiffness = b omega^2`` and ``forcing = eps3`` this is what is left of eq. (6) once
    the constant-coefficient oscillator ``th'' + eta th' + omega^2 th = 0``
    (:func:`damped_flow`) is split off; a split step passes both times its substep.
    """
    return (forcing - stiffness * theta) * cos_psi


def acceleration(theta: Any, dtheta: Any, cos_psi: Any, p: Params) -> Any:
    """``th''`` of eq. (6): ``-eta th' - omega^2 (1 + b cos psi) th + eps3 cos psi``."""
    w2 = p.omega * p.omega
    return -p.eta * dtheta - w2 * theta + parametric_kick(theta, cos_psi, w2 * p.b, p.eps3)


def damped_flow(eta: Any, omega: Any, h: Any, xp: Any = None) -> tuple[Any, Any, Any, Any]:
    """Exact flow matrix of ``th'' + eta th' + omega^2 th = 0`` over a time ``h`` (may be < 0).

    ``exp(h A)`` with ``A = [[0, 1], [-omega^2, -eta]]``. Writing ``A = -eta/2 I + N``,
    ``N^2 = -(omega^2 - eta^2/4) I``, so ``exp(h A) = exp(-eta h/2) [C I + S N]`` with
    ``C = cos(wd h)``, ``S = sin(wd h)/wd`` for ``wd^2 = omega^2 - eta^2/4 > 0``, the
    hyperbolic functions for ``wd^2 < 0`` and ``C = 1, S = h`` at ``wd = 0``.

    Parameters
    ----------
    eta, omega : arrays of one shape (or scalars).
    h : the time step.
    xp : the array module (``jax.numpy`` or ``numpy``); default ``jax.numpy``.

    Returns
    -------
    (e11, e12, e21, e22) : the matrix entries, of the shape of ``eta`` and ``omega``.
    """
    if xp is None:
        import jax.numpy as xp
    wd2 = omega**2 - 0.25 * eta**2
    k = xp.sqrt(xp.abs(wd2))
    safe = xp.where(k > 0, k, 1.0)
    osc = wd2 > 0
    c = xp.where(osc, xp.cos(k * h), xp.cosh(k * h))
    s = xp.where(k > 0, xp.where(osc, xp.sin(k * h), xp.sinh(k * h)) / safe, h)
    d = xp.exp(-0.5 * eta * h)
    return d * (c + 0.5 * eta * s), d * s, -d * omega**2 * s, d * (c - 0.5 * eta * s)


def q_form(theta: Any, dtheta: Any) -> Any:
    """``Q = th^2 + th th' + th'^2``, the positive-definite form whose mean decides stability.

    Mean-square stability (the paper's eq. 18) is ``E[Q(t)] -> 0``; the growth rate is
    ``lim (1/t) log E[Q(t)]`` (docs/model.md).
    """
    return theta * theta + theta * dtheta + dtheta * dtheta


def amplitude_squared(theta: Any, dtheta: Any, omega: Any) -> Any:
    """Squared amplitude envelope ``A^2 = th^2 + th'^2 / omega^2`` of a path [rad^2]."""
    return theta * theta + dtheta * dtheta / (omega * omega + 1e-30)  # omega = 0: no envelope


def synchronised_gamma(gamma: Any, theta: Any, dtheta: Any, omega: Any, a_sync: float) -> Any:
    """Phase noise of a crowd that locks onto the deck: ``gamma / (1 + A^2 / A_sync^2)``.

    A model extension (not the paper's): free walking (``gamma``) while the path's amplitude
    ``A`` (:func:`amplitude_squared`) is small, lock-in (``gamma -> 0``) well above
    ``A_sync`` [rad].  Used by :func:`sdesim.forced_response` with ``sync_amplitude``.
    """
    return gamma / (1.0 + amplitude_squared(theta, dtheta, omega) / (a_sync * a_sync))


def lateral_displacement_mm(theta: Any, l1_sin_theta0: float) -> np.ndarray:
    """Lateral displacement of the deck centre [mm] from the string angle ``th`` [rad].

    To first order the centre moves by ``L1 sin(theta0) th`` (the paper's eq. 3;
    docs/model.md), so ``x [mm] = 1000 L1 sin(theta0) th`` with ``L1`` in metres.
    """
    from analytic._validate import check_positive

    lever = float(check_positive("l1_sin_theta0", l1_sin_theta0))
    return 1000.0 * lever * np.asarray(theta, dtype=float)
