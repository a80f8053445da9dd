"""The step of ``strang-3pt`` (:class:`sdesim.schemes.StrangRotor`) on two complex arrays.

The state is ``w = th + i th'`` and the rotor ``z = x + i y = exp(i psi)`` at the step's
midpoint (:class:`RotorState`); one step is::

    th' += (h/2) (eps3 - b omega^2 th) x                  (x = Re z)
    (th, th') = E(h) (th, th')                            (the exact damped flow)
    th' += (h/2) (eps3 - b omega^2 th) x
    z   *= exp(i Omega h) (1 + xi^2 (cos(gamma s) - 1) + i xi sin(gamma s))

with ``xi in {-1, 0, 1}`` (the three-point increment over its spread ``s = a sqrt(h)``) and
the turn's three values fixed per point (:class:`RotorCoeffs`).

Why complex arrays: XLA on the CPU compiles an elementwise step into one loop per output
array and updates the arrays a loop carries in place where it can prove that safe.  With the
four real arrays ``(th, th', x, y)`` the new ``x`` and the new ``y`` each read both old ones,
so a step took four loops and three copies; with ``w`` and ``z`` it takes two loops, and with
copy insertion's region analysis (:func:`sdesim.driver.mesh.compiler_options`) no copy.  Every
real operation is the one of the real form, so the numbers are the same to the last bit
(benchmarks/step_parts.py measures the difference).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import jax.numpy as jnp
from jax import Array, lax

from sdesim.model import SplitCoeffs, parametric_kick
from sdesim.noise import three_point_spread

__all__ = [
    "RotorState",
    "RotorCoeffs",
    "jump",
    "coefficients",
    "init",
    "turn",
    "step",
    "rescale",
    "wrap",
]


class RotorState(NamedTuple):
    """``w = th + i th'`` and ``z = exp(i psi)``: complex arrays of one shape."""

    w: Array
    z: Array

    @property
    def theta(self) -> Array:
        return jnp.real(self.w)

    @property
    def dtheta(self) -> Array:
        return jnp.imag(self.w)

    @property
    def x(self) -> Array:
        """``cos psi``."""
        return jnp.real(self.z)

    @property
    def y(self) -> Array:
        """``sin psi``."""
        return jnp.imag(self.z)


class RotorCoeffs(NamedTuple):
    split: SplitCoeffs  # the flow and the half kicks
    drift_c: Array  # e^{i Omega h}
    drift_s: Array
    jump_c: Array  # cos(gamma s) - 1, s = a sqrt(h): the rotor's turn for xi = +-1
    jump_s: Array  # sin(gamma s)
    spread: Array  # s
    inv_spread: Array  # 1 / s


def jump(gamma: Array, spread: Array) -> tuple[Array, Array]:
    """``(cos(g s) - 1, sin(g s))`` for ``g s = gamma spread``, without cancellation."""
    half = jnp.sin(0.5 * gamma * spread)
    return -2.0 * half * half, jnp.sin(gamma * spread)


def coefficients(split: SplitCoeffs, Omega: Array, gamma: Array, h: float) -> RotorCoeffs:
    """The step's constants for the step ``h``: ``split`` the split step's flow and half kicks;
    ``Omega``, ``gamma`` are arrays that broadcast over the points."""
    drift = jnp.asarray(Omega) * h
    spread = jnp.asarray(three_point_spread(h), dtype=drift.dtype)
    jump_c, jump_s = jump(jnp.asarray(gamma), spread)
    return RotorCoeffs(
        split,
        drift_c=jnp.cos(drift),
        drift_s=jnp.sin(drift),
        jump_c=jump_c,
        jump_s=jump_s,
        spread=spread,
        inv_spread=1.0 / spread,
    )


def _complex(re: Array, im: Array) -> Array:
    return lax.complex(*jnp.broadcast_arrays(re, im))


def init(theta: Array, dtheta: Array, phi: Array) -> RotorState:
    """The state at ``(th, th')`` with the rotor at the phase ``phi``."""
    return RotorState(_complex(theta, dtheta), _complex(jnp.cos(phi), jnp.sin(phi)))


def turn(c: Any, xi: Array) -> tuple[Array, Array]:
    """``exp(i (Omega h + gamma s xi))`` as ``(real, imaginary)``, for ``xi in {-1, 0, 1}``;
    ``c`` holds ``drift_c, drift_s, jump_c, jump_s`` (:class:`RotorCoeffs`, or a system
    scheme's coefficients, :mod:`sdesim.systems.scheme`)."""
    re = 1.0 + xi * xi * c.jump_c  # exp(i xi gamma s)
    im = xi * c.jump_s
    return c.drift_c * re - c.drift_s * im, c.drift_s * re + c.drift_c * im  # times e^{i Omega h}


def step(state: RotorState, c: RotorCoeffs, xi: Array) -> RotorState:
    """One step (module docstring) with the unit increment ``xi``."""
    th, v = jnp.real(state.w), jnp.imag(state.w)
    x, y = jnp.real(state.z), jnp.imag(state.z)
    s = c.split
    v = v + parametric_kick(th, x, s.kick, s.force)
    th, v = s.e11 * th + s.e12 * v, s.e21 * th + s.e22 * v
    v = v + parametric_kick(th, x, s.kick, s.force)
    rc, rs = turn(c, xi)
    return RotorState(lax.complex(th, v), lax.complex(x * rc - y * rs, x * rs + y * rc))


def rescale(state: RotorState, factor: Array) -> RotorState:
    """``(th, th')`` times the real ``factor``."""
    w = state.w
    return state._replace(w=lax.complex(jnp.real(w) * factor, jnp.imag(w) * factor))


def wrap(state: RotorState) -> RotorState:
    """The rotor back on the unit circle (``|z|`` drifts by rounding, 1e-16 a step)."""
    x, y = jnp.real(state.z), jnp.imag(state.z)
    r = lax.rsqrt(x * x + y * y)
    return state._replace(z=lax.complex(x * r, y * r))
