r"""The split step for any linear system with a randomly phased parametric term.

.. math::
    \dot x = [A_0 + K(\psi)]\,x,\qquad K(\psi) = \sum_k (A_k\cos k\psi + B_k\sin k\psi),
    \qquad \psi = \Omega t + \phi + \gamma W(t)

(:class:`analytic.systems.LinearSystem`).  One step of length ``h`` is the Strang composition
of eq. (8)'s default scheme (:class:`sdesim.schemes.StrangRotor`), written for ``n`` states::

    x <- H x,   x <- exp(h A0) x,   x <- H x,   H = I + (h/2) K(psi) + (h/2)^2 K(psi)^2 / 2,
    z <- z exp(i (Omega h + gamma dW))                    (z = exp(i psi), the midpoint phase)

``exp(h A0)`` is the exact flow of the mean matrix (computed once per run on the host,
:meth:`SystemSplit.host_params`); the kick ``H`` is the second-order Taylor polynomial of
``exp((h/2) K)`` with the phase frozen at the step's midpoint.  The composition's local error is
O(h^3) for each frozen phase (``H`` matches ``exp((h/2) K)`` through ``h^2``, the symmetric
product then matches ``exp(h (A0 + K))`` through ``h^2``), and the midpoint phase is exact in
law, so the step is of weak order 2, as eq. (8)'s default is; for eq. (8) itself ``K^2 = 0``
(the kick only changes ``th'``) and the step *is* eq. (8)'s default step.  ``cos k psi`` and
``sin k psi`` are the real and imaginary parts of ``z^k``, formed by complex products, so with
three-point increments the step computes no cosine at all.  The step is linear in ``x`` given
the phase, so :mod:`sdesim.discrete` derives its exact growth rate from ``step`` itself.

Zeros cost nothing: the entries of ``K`` (and of ``K^2``) that vanish at every point of a run
are structural zeros (:class:`SystemShape`), skipped when the step is compiled.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar, NamedTuple

import jax.numpy as jnp
import numpy as np
from jax import Array, lax
from scipy.linalg import expm

from analytic._validate import ParameterError, check_choice
from sdesim import rotor
from sdesim.noise import Noise, get_noise, three_point_spread
from sdesim.schemes import NOISE_CHOICES, Scheme

__all__ = [
    "SystemParams",
    "SystemShape",
    "SystemState",
    "SystemSplit",
    "SystemSplit3pt",
    "SystemSplitGauss",
    "SystemSplitDet",
    "SYSTEM_SCHEMES",
    "resolve_system",
]


class SystemParams(NamedTuple):
    """A run's systems, stacked: the points on the leading axis (host or device arrays).

    Attributes
    ----------
    A0 : shape ``(P, n, n)``, the mean matrix [1/time].
    cos, sin : shape ``(P, K, n, n)``, ``A_k`` and ``B_k`` of the harmonics ``shape.ks``.
    S : shape ``(P, n, n)``, the form of ``Q = x^T S x``.
    Omega : shape ``(P,)``, the phase's mean frequency [rad/time].
    gamma : shape ``(P,)``, its noise intensity [rad/sqrt(time)].
    flow : shape ``(P, n, n)``, ``exp(dt A0)`` (filled in for a run's step,
        :meth:`SystemSplit.host_params`; zeros before).
    """

    A0: Any
    cos: Any
    sin: Any
    S: Any
    Omega: Any
    gamma: Any
    flow: Any


@dataclass(frozen=True)
class SystemShape:
    """What a run's step is compiled for besides the array sizes: the state's dimension, the
    harmonics' orders, and where ``K`` and ``K^2`` can be non-zero (a hashable cache key).

    ``kick[(i, j)]`` lists the harmonics ``(h, part)`` (``part`` 0: cos, 1: sin) whose matrix
    has a non-zero ``(i, j)`` entry at some point; ``square`` is the pattern of ``K^2``.
    """

    n: int
    ks: tuple[int, ...]
    kick: tuple[tuple[tuple[int, int], tuple[tuple[int, int], ...]], ...]
    square: tuple[tuple[int, int], ...]

    @classmethod
    def of(cls, n: int, ks: tuple[int, ...], cos: np.ndarray, sin: np.ndarray) -> SystemShape:
        """The shape of the stacked harmonics ``cos``, ``sin`` (``(P, K, n, n)``)."""
        kick = []
        for i in range(n):
            for j in range(n):
                terms = tuple(
                    (h, part)
                    for h in range(len(ks))
                    for part, mats in enumerate((cos, sin))
                    if np.any(mats[:, h, i, j] != 0.0)
                )
                if terms:
                    kick.append(((i, j), terms))
        on = np.zeros((n, n), dtype=bool)
        for (i, j), _ in kick:
            on[i, j] = True
        sq = (on.astype(int) @ on.astype(int)) > 0
        square = tuple((int(i), int(j)) for i, j in zip(*np.nonzero(sq), strict=True))
        return cls(n, tuple(ks), tuple(kick), square)

    def resolve(self, scheme: Any, noise: str, gamma: float) -> tuple[SystemSplit, Noise | None]:
        """The variant and noise law that run a system of this shape (:func:`resolve_system`;
        the driver asks the points' ``structure`` for it)."""
        return resolve_system(scheme, noise, gamma, self)


class SystemState(NamedTuple):
    """``x`` (a tuple of ``n`` arrays over ``(points, paths)``) and the midpoint phase as the
    rotor ``z = zx + i zy = exp(i psi)``."""

    x: tuple[Array, ...]
    zx: Array
    zy: Array


class SystemCoeffs(NamedTuple):
    flow: Array  # (P, 1, n, n): exp(h A0)
    kick_cos: Array  # (P, 1, K, n, n): (h/2) A_k
    kick_sin: Array  # (P, 1, K, n, n): (h/2) B_k
    form: Array  # (P, 1, n, n): S
    drift_c: Array  # e^{i Omega h}
    drift_s: Array
    gamma: Array
    spread: Array  # a sqrt(h), the three-point increment's magnitude
    inv_spread: Array
    jump_c: Array  # cos(gamma spread) - 1: the rotor's extra turn for xi = +-1
    jump_s: Array  # sin(gamma spread)


def _matvec(m: Any, x: tuple[Array, ...], pattern: Any) -> tuple[Array, ...]:
    """``m x`` over the non-zero entries ``pattern`` (pairs ``(i, j)``); ``m[(i, j)]`` is an
    array over ``(points, paths)`` or ``(points, 1)``."""
    out: list[Any] = [None] * len(x)
    for i, j in pattern:
        term = m[(i, j)] * x[j]
        out[i] = term if out[i] is None else out[i] + term
    return tuple(jnp.zeros_like(x[i]) if v is None else v for i, v in enumerate(out))


@dataclass(frozen=True)
class SystemSplit(Scheme):
    """The split step of the module docstring for a linear system of shape ``shape``.

    Three variants, by the noise law: :class:`SystemSplit3pt` (the default: three-point
    increments, the rotor turns by one of three precomputed rotations), :class:`SystemSplitGauss`
    (Gaussian increments, ``cos`` and ``sin`` of each: the variant for paths compared one by
    one) and :class:`SystemSplitDet` (gamma = 0: no noise, the phase turns by ``Omega h``).
    """

    shape: SystemShape = field(default=SystemShape(1, (), (), ()))

    law: ClassVar[str | None]
    strong_order: ClassVar[float] = 0.0
    weak_order: ClassVar[float] = 2.0
    state_form: ClassVar[str] = "(x_1, ..., x_n, zx, zy), z = exp(i psi) at the step's midpoint"
    noise_fractions: ClassVar[tuple[float, ...]] = (1.0,)
    eval_fraction: ClassVar[float | None] = 0.0

    @property
    def phase_degree(self) -> int:  # type: ignore[override]
        """Degree of the step's map in ``exp(i psi)``: two kicks, each of degree ``2 k_max``."""
        return 4 * max(self.shape.ks, default=0)

    def host_params(self, params: SystemParams, dt: float) -> SystemParams:
        flow = np.stack([expm(np.asarray(a, dtype=float) * dt) for a in params.A0])
        return params._replace(flow=flow)

    def prepare(self, params: SystemParams, h: float) -> SystemCoeffs:
        drift = jnp.asarray(params.Omega) * h
        gamma = jnp.asarray(params.gamma)
        spread = jnp.asarray(three_point_spread(h), dtype=drift.dtype)
        jump_c, jump_s = rotor.jump(gamma, spread)
        return SystemCoeffs(
            flow=jnp.asarray(params.flow),
            kick_cos=0.5 * h * jnp.asarray(params.cos),
            kick_sin=0.5 * h * jnp.asarray(params.sin),
            form=jnp.asarray(params.S),
            drift_c=jnp.cos(drift),
            drift_s=jnp.sin(drift),
            gamma=gamma,
            spread=spread,
            inv_spread=1.0 / spread,
            jump_c=jump_c,
            jump_s=jump_s,
        )

    def with_gamma(self, coeffs: SystemCoeffs, gamma: Array) -> SystemCoeffs:
        jump_c, jump_s = rotor.jump(gamma, coeffs.spread)
        return coeffs._replace(gamma=gamma, jump_c=jump_c, jump_s=jump_s)

    def initial_state(self, x0: tuple[Array, ...], phi: Array) -> SystemState:
        return SystemState(tuple(x0), jnp.cos(phi), jnp.sin(phi))

    def init(self, theta: Array, dtheta: Array, phi: Array) -> SystemState:
        return self.initial_state((theta, dtheta), phi)

    def observe(self, state: SystemState) -> tuple[Array, ...]:  # type: ignore[override]
        return state.x

    def q(self, state: SystemState, coeffs: SystemCoeffs) -> Array:
        """``Q = x^T S x``."""
        x, s, n = state.x, coeffs.form, self.shape.n
        out: Any = 0.0
        for i in range(n):
            for j in range(i, n):
                w = s[..., i, j] if i == j else 2.0 * s[..., i, j]
                out = out + w * x[i] * x[j]
        return jnp.asarray(out)

    def rescale(self, state: SystemState, factor: Array) -> SystemState:
        return state._replace(x=tuple(v * factor for v in state.x))

    def wrap(self, state: SystemState) -> SystemState:
        r = lax.rsqrt(state.zx * state.zx + state.zy * state.zy)
        return state._replace(zx=state.zx * r, zy=state.zy * r)

    def _kick_matrix(self, state: SystemState, coeffs: SystemCoeffs) -> dict[Any, Array]:
        """``(h/2) K(psi)`` at the midpoint phase, by its non-zero entries."""
        powers = {1: (state.zx, state.zy)}
        for k in range(2, max(self.shape.ks, default=1) + 1):
            c, s = powers[k - 1]
            powers[k] = (c * state.zx - s * state.zy, c * state.zy + s * state.zx)
        parts = (coeffs.kick_cos, coeffs.kick_sin)
        m: dict[Any, Array] = {}
        for (i, j), terms in self.shape.kick:  # each entry has at least one term
            h, part = terms[0]
            acc = powers[self.shape.ks[h]][part] * parts[part][..., h, i, j]
            for h, part in terms[1:]:
                acc = acc + powers[self.shape.ks[h]][part] * parts[part][..., h, i, j]
            m[(i, j)] = acc
        return m

    def _half_kick(
        self, m: dict[Any, Array], m2: tuple[Any, ...], x: tuple[Array, ...]
    ) -> tuple[Array, ...]:
        kx = _matvec(m, x, m)
        if not m2:
            return tuple(a + b for a, b in zip(x, kx, strict=True))
        k2x = _matvec(m, kx, m)
        return tuple(a + b + 0.5 * c for a, b, c in zip(x, kx, k2x, strict=True))

    def step(self, state: SystemState, coeffs: SystemCoeffs, dw: Any, h: float) -> SystemState:
        m = self._kick_matrix(state, coeffs)
        m2 = self.shape.square
        flow = {
            (i, j): coeffs.flow[..., i, j] for i in range(self.shape.n) for j in range(self.shape.n)
        }
        x = self._half_kick(m, m2, state.x)
        x = _matvec(flow, x, flow)
        x = self._half_kick(m, m2, x)
        rc, rs = self._turn(coeffs, dw)
        zx, zy = state.zx, state.zy
        return SystemState(x, zx * rc - zy * rs, zx * rs + zy * rc)

    def _turn(self, coeffs: SystemCoeffs, dw: Any) -> tuple[Array, Array]:
        """``exp(i (Omega h + gamma dW))`` of this step."""
        if self.law is None:
            return coeffs.drift_c, coeffs.drift_s
        if self.law == "three-point":
            return rotor.turn(coeffs, dw[0] * coeffs.inv_spread)  # xi = -1, 0, +1
        re, im = jnp.cos(coeffs.gamma * dw[0]), jnp.sin(coeffs.gamma * dw[0])
        return coeffs.drift_c * re - coeffs.drift_s * im, coeffs.drift_s * re + coeffs.drift_c * im


@dataclass(frozen=True)
class SystemSplit3pt(SystemSplit):
    """:class:`SystemSplit` with three-point increments: ``strang-3pt``."""

    name: ClassVar[str] = "strang-3pt"
    law: ClassVar[str | None] = "three-point"
    noise_law: ClassVar[str | None] = "three-point"


@dataclass(frozen=True)
class SystemSplitGauss(SystemSplit):
    """:class:`SystemSplit` with Gaussian increments: ``strang`` (strong order 1)."""

    name: ClassVar[str] = "strang"
    law: ClassVar[str | None] = "gaussian"
    strong_order: ClassVar[float] = 1.0
    noise_law: ClassVar[str | None] = "gaussian"


@dataclass(frozen=True)
class SystemSplitDet(SystemSplit):
    """:class:`SystemSplit` at gamma = 0: no noise, weak (and strong) order 2: ``strang-det``."""

    name: ClassVar[str] = "strang-det"
    law: ClassVar[str | None] = None
    strong_order: ClassVar[float] = 2.0
    noise_fractions: ClassVar[tuple[float, ...]] = ()


#: The variants by name.
SYSTEM_SCHEMES: dict[str, type[SystemSplit]] = {
    c.name: c for c in (SystemSplit3pt, SystemSplitGauss, SystemSplitDet)
}


#: The schemes a system takes, whichever step runs it (eq. 8's form runs on eq. 8's own).
SYSTEM_SCHEME_NAMES = ("default", "strang-3pt", "strang")


def check_system_scheme(scheme: Any) -> str:
    """``scheme`` if a system takes it (``SYSTEM_SCHEME_NAMES``)."""
    if scheme not in SYSTEM_SCHEME_NAMES:
        raise ParameterError(
            f"scheme = {scheme!r} is not allowed for a system: must be one of "
            f"{', '.join(SYSTEM_SCHEME_NAMES)} (euler, milstein and yoshida4 are eq. (8)'s alone)"
        )
    return str(scheme)


def resolve_system(
    scheme: str, noise: str, gamma: float, shape: SystemShape
) -> tuple[SystemSplit, Noise | None]:
    """The variant and noise law that run a system with phase noise ``gamma``.

    ``'default'`` (or ``'strang-3pt'``): three-point noise (``'gaussian'`` with
    ``noise='gaussian'``); ``'strang'``: Gaussian noise; gamma = 0: no noise.  Eq. (8)'s other
    variants (``euler``, ``milstein``, ``yoshida4``) are written for eq. (8) alone.
    """
    check_system_scheme(scheme)
    noise = check_choice("noise", noise, NOISE_CHOICES)
    if gamma == 0.0:
        return SystemSplitDet(shape), None
    law = "gaussian" if scheme == "strang" or noise == "gaussian" else "three-point"
    if scheme == "strang-3pt" and noise == "gaussian":
        raise ParameterError(
            "noise = 'gaussian' is not allowed with scheme = 'strang-3pt': it is written for "
            "'three-point' noise"
        )
    if scheme == "strang" and noise == "three-point":
        raise ParameterError(
            "noise = 'three-point' is not allowed with scheme = 'strang': it is written for "
            "'gaussian' noise"
        )
    cls = SystemSplitGauss if law == "gaussian" else SystemSplit3pt
    return cls(shape), get_noise(law)
