"""One-step maps for the pendulum equation with a randomly drifting phase.

Eq. (6)/(8) of the paper (its pieces in :mod:`sdesim.model`)::

    th'' + eta th' + omega^2 [1 + b cos(psi)] th = eps3 cos(psi)
    psi(t) = Omega t + phi + gamma W(t)

Each scheme is a frozen dataclass with pure functions and no loop and no random numbers in it
(the driver in :mod:`sdesim.driver` loops, :mod:`sdesim.noise` draws):

- ``prepare(params, h) -> coeffs``: the per-step constants (``cos(omega h)``, ``exp(-eta h)``,
  ...), computed once per parameter point, outside the time loop;
- ``step(state, coeffs, dw, h) -> state``: one step of length ``h``; ``dw`` holds the
  increments over the sub-intervals ``noise_fractions`` of the step (``dw[j]`` of variance
  ``noise_fractions[j] h``);
- ``init``, ``observe``, ``rescale``, ``wrap``: build a state from ``(th, th', phi)``, read
  ``(th, th')`` back, multiply ``(th, th')`` by a factor (the equation is linear in them when
  ``eps3 = 0``), and bring the phase back to its range at save times;
- ``with_gamma(coeffs, gamma)``: the coefficients for another phase noise (per path, for the
  synchronisation law of :func:`sdesim.model.synchronised_gamma`).

The variants, each under its own name (docs/schemes.md):

============  ==========================================================  ======  ====
name          step                                                        strong  weak
============  ==========================================================  ======  ====
euler         Euler-Maruyama on (th, th', psi)                            1       1
milstein      Milstein on (th, th', e^{i psi})                            1       1
strang        split step, phase at the step's midpoint, Gaussian noise    1       2
strang-3pt    the same split step, three-point noise, phase as a rotor    -       2
yoshida4      strang composed to fourth order, gamma = 0 only             4       4
============  ==========================================================  ======  ====

``default`` is not a scheme but a choice (:func:`resolve`): ``yoshida4`` where gamma = 0,
else ``strang-3pt`` (or ``strang`` with Gaussian noise).  All functions act on scalars or
arrays that broadcast; the driver passes ``(points, paths)`` arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, NamedTuple

import jax.numpy as jnp
from jax import Array, lax

from sdesim import model, rotor
from sdesim.model import Params, SplitCoeffs, damped_flow
from sdesim.noise import Noise, get_noise

__all__ = [
    "Params", "Scheme", "EulerMaruyama", "Milstein", "StrangSplit", "StrangRotor",
    "DeterministicPhaseSplit", "damped_flow", "euler", "milstein", "default", "strang",
    "strang_3pt", "default_deterministic", "SCHEMES", "SCHEME_CHOICES", "get_scheme", "resolve",
]  # fmt: skip

TWO_PI = 2.0 * math.pi


class EulerCoeffs(NamedTuple):
    params: Params
    drift_psi: Array  # Omega h
    gamma: Array


class StrangCoeffs(NamedTuple):
    split: SplitCoeffs  # the flow and the half kicks
    half_drift: Array  # Omega h / 2
    gamma: Array


class PhaseState(NamedTuple):
    """State ``(th, th', psi)``: the angle, its rate, the phase in radians."""

    theta: Array
    dtheta: Array
    psi: Array


class CircleState(NamedTuple):
    """State ``(th, th', x, y)`` with ``z = x + i y = exp(i psi)`` carried instead of ``psi``."""

    theta: Array
    dtheta: Array
    x: Array
    y: Array


@dataclass(frozen=True)
class Scheme:
    """Common interface; see the module docstring. Subclasses fill in the class attributes.

    Attributes
    ----------
    name : the variant's name (in results and JSON).
    strong_order, weak_order : orders of convergence in ``h`` (strong: mean error of the path
        at a fixed time; weak: error of expectations such as ``E[Q(t)]``), for ``gamma > 0``.
    state_form : which variables the state holds.
    noise_fractions : sub-intervals of one step on which increments are needed (empty: none).
    eval_fraction : the phase seen by the ``th`` update is the phase of the state advanced by
        ``Omega eval_fraction h`` plus the increment of the first sub-interval (used by
        :mod:`sdesim.discrete`); ``None`` when the state does not carry the exact phase.
    noise_law : the only noise law the step is written for, or ``None`` for any.
    phase_degree : degree of the step's linear map in ``exp(i psi_e)`` (used by
        :mod:`sdesim.discrete`).
    """

    name: ClassVar[str]
    strong_order: ClassVar[float]
    weak_order: ClassVar[float]
    state_form: ClassVar[str]
    noise_fractions: ClassVar[tuple[float, ...]]
    eval_fraction: ClassVar[float | None]
    noise_law: ClassVar[str | None] = None
    phase_degree: ClassVar[int] = 2

    @property
    def noise_dim(self) -> int:
        return len(self.noise_fractions)

    def prepare(self, params: Any, h: float) -> Any:  # pragma: no cover - interface
        raise NotImplementedError

    def init(self, theta: Array, dtheta: Array, phi: Array) -> Any:  # pragma: no cover
        raise NotImplementedError

    def step(self, state: Any, coeffs: Any, dw: Array, h: float) -> Any:  # pragma: no cover
        raise NotImplementedError

    def with_gamma(self, coeffs: Any, gamma: Array) -> Any:
        """The coefficients with the phase noise ``gamma`` (an array over paths)."""
        return coeffs._replace(gamma=gamma)

    def host_params(self, params: Any, dt: float) -> Any:
        """The points' coefficients with what the step needs computed once on the host, for a
        step ``dt`` (nothing here; a system's scheme adds its mean flow ``exp(dt A0)``)."""
        return params

    def initial_state(self, x0: tuple[Array, ...], phi: Array) -> Any:
        """The state at ``x0`` (here ``(th, th')``) with the phase ``phi``."""
        theta, dtheta = x0
        return self.init(theta, dtheta, phi)

    def observe(self, state: Any) -> tuple[Array, Array]:
        """``(th, th')`` of a state."""
        return state.theta, state.dtheta

    def q(self, state: Any, coeffs: Any) -> Array:
        """``Q`` of a state, whose mean the growth rate follows (:func:`sdesim.model.q_form`)."""
        return model.q_form(*self.observe(state))

    def rescale(self, state: Any, factor: Array) -> Any:
        """Multiply ``(th, th')`` by ``factor`` (valid for the homogeneous eq. 8 only)."""
        return state._replace(theta=state.theta * factor, dtheta=state.dtheta * factor)

    def wrap(self, state: Any) -> Any:
        """Bring the phase back to its range; identity for states that need none."""
        return state


def _phase_wrap(state: PhaseState) -> PhaseState:
    # keeps cos(psi) accurate in float32 over long runs
    return state._replace(psi=jnp.mod(state.psi, TWO_PI))


def _circle_wrap(state: CircleState) -> CircleState:
    r = lax.rsqrt(state.x * state.x + state.y * state.y)
    return state._replace(x=state.x * r, y=state.y * r)


@dataclass(frozen=True)
class EulerMaruyama(Scheme):
    """Euler-Maruyama on ``(th, th', psi)``.

    ``th_{n+1} = th_n + h th'_n``, ``th'_{n+1} = th'_n + h a(th_n, th'_n, cos psi_n)``
    (:func:`sdesim.model.acceleration`), ``psi_{n+1} = psi_n + Omega h + gamma dW_n``.

    In this form the noise is additive (it enters ``d psi`` only, with a constant coefficient),
    so Milstein's correction vanishes and the phase is exact in law. Strong order 1, weak
    order 1. On the oscillator it multiplies the energy by ``1 + omega^2 h^2`` per step: a
    spurious growth rate of about ``omega^2 h`` in ``E[Q]`` (docs/schemes.md).
    """

    name: ClassVar[str] = "euler"
    strong_order: ClassVar[float] = 1.0
    weak_order: ClassVar[float] = 1.0
    state_form: ClassVar[str] = "(th, th', psi)"
    noise_fractions: ClassVar[tuple[float, ...]] = (1.0,)
    eval_fraction: ClassVar[float | None] = 0.0
    phase_degree: ClassVar[int] = 1

    def prepare(self, params: Params, h: float) -> EulerCoeffs:
        p = Params(*(jnp.asarray(x) for x in params))
        return EulerCoeffs(params=p, drift_psi=p.Omega * h, gamma=p.gamma)

    def init(self, theta: Array, dtheta: Array, phi: Array) -> PhaseState:
        return PhaseState(theta, dtheta, phi)

    def step(self, state: PhaseState, coeffs: EulerCoeffs, dw: Array, h: float) -> PhaseState:
        th, v, psi = state
        acc = model.acceleration(th, v, jnp.cos(psi), coeffs.params)
        return PhaseState(th + h * v, v + h * acc, psi + coeffs.drift_psi + coeffs.gamma * dw[0])

    def wrap(self, state: PhaseState) -> PhaseState:
        return _phase_wrap(state)


@dataclass(frozen=True)
class Milstein(Scheme):
    """Milstein on ``(th, th', x, y)`` with ``z = x + i y = exp(i psi)``.

    The phase is carried on the unit circle: by Ito, ``dz = (i Omega - gamma^2/2) z dt +
    i gamma z dW``, a multiplicative noise, and ``cos psi = Re z``. Milstein adds
    ``-(gamma^2/2) z (dW^2 - h)`` (the derivative of the diffusion ``i gamma z`` along itself,
    times ``(dW^2 - h)/2``), so that ``z_{n+1} = z_n [1 - gamma^2 dW^2 / 2 + i (Omega h +
    gamma dW)]``. ``(th, th')`` are updated as in Euler-Maruyama with ``cos psi_n = x_n / |z_n|``
    (their equation has no noise of its own).  The step does not keep ``|z| = 1``: ``|z|^2``
    grows by about ``h^2 (Omega^2 + 3 gamma^4 / 4)`` per step, so the phase is read as
    ``arg z`` and ``z`` is projected back onto the circle at every save time (:meth:`wrap`), a
    projection of order h per unit time, within the scheme's own order.  Strong order 1, weak
    order 1; the ``omega^2 h`` energy bias of Euler-Maruyama stays.
    """

    name: ClassVar[str] = "milstein"
    strong_order: ClassVar[float] = 1.0
    weak_order: ClassVar[float] = 1.0
    state_form: ClassVar[str] = "(th, th', x, y), z = x + i y = exp(i psi)"
    noise_fractions: ClassVar[tuple[float, ...]] = (1.0,)
    eval_fraction: ClassVar[float | None] = None

    def prepare(self, params: Params, h: float) -> EulerCoeffs:
        return EulerMaruyama().prepare(params, h)

    def init(self, theta: Array, dtheta: Array, phi: Array) -> CircleState:
        return CircleState(theta, dtheta, jnp.cos(phi), jnp.sin(phi))

    def step(self, state: CircleState, coeffs: EulerCoeffs, dw: Array, h: float) -> CircleState:
        th, v, x, y = state
        c = x * lax.rsqrt(x * x + y * y)  # cos(arg z)
        acc = model.acceleration(th, v, c, coeffs.params)
        gdw = coeffs.gamma * dw[0]
        re = 1.0 - 0.5 * gdw * gdw
        im = coeffs.drift_psi + gdw
        return CircleState(th + h * v, v + h * acc, x * re - y * im, x * im + y * re)

    def wrap(self, state: CircleState) -> CircleState:
        return _circle_wrap(state)


def _split_half(th: Array, v: Array, c: Array, kick: Array, force: Array) -> Array:
    """Half a kick: ``th'`` after ``h/2`` of :func:`sdesim.model.parametric_kick`."""
    return v + model.parametric_kick(th, c, kick, force)


def _flow(c: SplitCoeffs, th: Array, v: Array) -> tuple[Array, Array]:
    return c.e11 * th + c.e12 * v, c.e21 * th + c.e22 * v


def _split_coeffs(params: Params, h: float) -> SplitCoeffs:
    e11, e12, e21, e22 = damped_flow(jnp.asarray(params.eta), jnp.asarray(params.omega), h)
    return SplitCoeffs(
        e11=e11,
        e12=e12,
        e21=e21,
        e22=e22,
        kick=0.5 * h * params.b * params.omega**2,
        force=0.5 * h * jnp.asarray(params.eps3),
    )


@dataclass(frozen=True)
class StrangSplit(Scheme):
    """Structure-preserving split step on ``(th, th', psi)``, Gaussian noise: ``strang``.

    Split eq. (6) into the constant-coefficient damped oscillator ``th'' + eta th' + omega^2 th
    = 0`` (flow ``E(h)``, exact, see :func:`sdesim.model.damped_flow`) and the kick ``th'' =
    (eps3 - b omega^2 th) cos(psi)``; compose symmetrically::

        psi_mid  = psi_n + Omega h/2 + gamma dW_1          (exact in law)
        th'     += (h/2) (eps3 - b omega^2 th) cos(psi_mid)
        (th, th') = E(h) (th, th')
        th'     += (h/2) (eps3 - b omega^2 th) cos(psi_mid)
        psi_{n+1} = psi_mid + Omega h/2 + gamma dW_2

    with ``dW_1, dW_2`` the increments over the two halves of the step. One ``cos`` per step.
    For ``b = 0`` the step is exact; otherwise its error comes from the commutator of the kick
    with the flow and from freezing ``cos(psi)`` at the midpoint: weak order 2 (bias ~1e-5 at
    ``h = 0.05`` on the reference points, :func:`sdesim.discrete.scheme_growth_rate`); strong
    order 1 for ``gamma > 0`` (the midpoint rule does not see the Brownian path inside the
    step; order 2 at ``gamma = 0``). The variant for paths compared one by one.
    """

    name: ClassVar[str] = "strang"
    strong_order: ClassVar[float] = 1.0
    weak_order: ClassVar[float] = 2.0
    state_form: ClassVar[str] = "(th, th', psi)"
    noise_fractions: ClassVar[tuple[float, ...]] = (0.5, 0.5)
    eval_fraction: ClassVar[float | None] = 0.5

    def prepare(self, params: Params, h: float) -> StrangCoeffs:
        return StrangCoeffs(
            _split_coeffs(params, h),
            half_drift=0.5 * h * params.Omega,
            gamma=jnp.asarray(params.gamma),
        )

    def init(self, theta: Array, dtheta: Array, phi: Array) -> PhaseState:
        return PhaseState(theta, dtheta, phi)

    def step(self, state: PhaseState, coeffs: StrangCoeffs, dw: Array, h: float) -> PhaseState:
        th, v, psi = state
        s = coeffs.split
        psi_mid = psi + coeffs.half_drift + coeffs.gamma * dw[0]
        c = jnp.cos(psi_mid)
        v = _split_half(th, v, c, s.kick, s.force)
        th, v = _flow(s, th, v)
        v = _split_half(th, v, c, s.kick, s.force)
        return PhaseState(th, v, psi_mid + coeffs.half_drift + coeffs.gamma * dw[1])

    def wrap(self, state: PhaseState) -> PhaseState:
        return _phase_wrap(state)


@dataclass(frozen=True)
class StrangRotor(Scheme):
    """The split step of :class:`StrangSplit` with three-point noise and no ``cos``: ``strang-3pt``.

    Only the phases at the steps' midpoints enter the kicks, and they form a random walk
    ``psi_{n+1} = psi_n + Omega h + gamma dW_n`` (the two half-increments of
    :class:`StrangSplit` add up to one increment of variance ``h``). The state therefore
    carries the midpoint phase, started at ``phi`` (uniform, so ``phi`` and ``phi + Omega h/2 +
    gamma W(h/2)`` have the same law): in law the scheme is :class:`StrangSplit` with one
    variable per step instead of two.  With three-point increments ``dW = sqrt(h) xi``,
    ``xi in {-a, 0, a}``, the turn ``exp(i (Omega h + gamma dW))`` takes three values, computed
    once per point, so the phase is carried as the rotor ``z = exp(i psi)`` and advanced by one
    complex product per step; ``cos psi = Re z``.  ``|z|`` drifts by rounding only (1e-16 per
    step) and is reset at save times.  The state is two complex arrays, ``th + i th'`` and
    ``z`` (:mod:`sdesim.rotor`: the layout XLA runs fastest).  Weak order 2 (the three-point
    law matches the normal's moments through the fifth, to 3e-5 in the fourth;
    :mod:`sdesim.noise`); there is no strong order, since the increments are not those of a
    Brownian path.
    """

    name: ClassVar[str] = "strang-3pt"
    strong_order: ClassVar[float] = 0.0
    weak_order: ClassVar[float] = 2.0
    state_form: ClassVar[str] = "w = th + i th', z = exp(i psi) at the step's midpoint (complex)"
    noise_fractions: ClassVar[tuple[float, ...]] = (1.0,)
    eval_fraction: ClassVar[float | None] = 0.0
    noise_law: ClassVar[str | None] = "three-point"

    def prepare(self, params: Params, h: float) -> rotor.RotorCoeffs:
        return rotor.coefficients(_split_coeffs(params, h), params.Omega, params.gamma, h)

    def with_gamma(self, coeffs: rotor.RotorCoeffs, gamma: Array) -> rotor.RotorCoeffs:
        jump_c, jump_s = rotor.jump(gamma, coeffs.spread)
        return coeffs._replace(jump_c=jump_c, jump_s=jump_s)

    def init(self, theta: Array, dtheta: Array, phi: Array) -> rotor.RotorState:
        return rotor.init(theta, dtheta, phi)

    def step(self, state: Any, coeffs: rotor.RotorCoeffs, dw: Array, h: float) -> Any:
        return rotor.step(state, coeffs, dw[0] * coeffs.inv_spread)  # xi: cheaper than sign()

    def rescale(self, state: rotor.RotorState, factor: Array) -> rotor.RotorState:
        return rotor.rescale(state, factor)

    def wrap(self, state: rotor.RotorState) -> rotor.RotorState:
        return rotor.wrap(state)


# Yoshida's triple jump: S(a h) S(c h) S(a h) with a = 1/(2 - 2^(1/3)), c = 1 - 2a < 0 raises a
# symmetric second-order step to fourth order when the coefficients are smooth in time.
_YOSHIDA_A = 1.0 / (2.0 - 2.0 ** (1.0 / 3.0))
_YOSHIDA_C = 1.0 - 2.0 * _YOSHIDA_A


class ComposedCoeffs(NamedTuple):
    outer: StrangCoeffs  # the substeps of length a h
    inner: StrangCoeffs  # the middle substep of length c h (negative: an exact backward flow)


@dataclass(frozen=True)
class DeterministicPhaseSplit(Scheme):
    """The split step at gamma = 0 raised to fourth order: ``yoshida4``.

    With ``gamma = 0`` the phase ``psi = Omega t + phi`` is smooth, so Yoshida's composition
    ``S(a h) S(c h) S(a h)`` of the symmetric split step (``a = 1/(2 - 2^(1/3))``,
    ``c = 1 - 2a``; the middle substep runs backward in time, which is exact for the damped flow
    and harmless for a deterministic phase) cancels the step's h^2 error: the bias on the growth
    rate at h = 0.05 falls from ~8e-6 to ~2e-9 (checked against Floquet), far below the
    interval, which at gamma = 0 is only as wide as the spread over phi.  Three ``cos`` per step
    and no noise.  Not usable for gamma > 0 (a Brownian path cannot be run backwards):
    ``default`` picks it for the points of a batch with gamma = 0 only.
    """

    name: ClassVar[str] = "yoshida4"
    strong_order: ClassVar[float] = 4.0
    weak_order: ClassVar[float] = 4.0
    state_form: ClassVar[str] = "(th, th', psi), gamma = 0 only"
    noise_fractions: ClassVar[tuple[float, ...]] = ()
    eval_fraction: ClassVar[float | None] = 0.0  # gamma = 0: the map is M(psi_n)
    phase_degree: ClassVar[int] = 6  # two kicks in each of three substeps

    def prepare(self, params: Params, h: float) -> ComposedCoeffs:
        return ComposedCoeffs(
            StrangSplit().prepare(params, _YOSHIDA_A * h),
            StrangSplit().prepare(params, _YOSHIDA_C * h),
        )

    def with_gamma(self, coeffs: ComposedCoeffs, gamma: Array) -> ComposedCoeffs:
        return coeffs  # gamma = 0 throughout

    def init(self, theta: Array, dtheta: Array, phi: Array) -> PhaseState:
        return PhaseState(theta, dtheta, phi)

    def step(self, state: PhaseState, coeffs: ComposedCoeffs, dw: Any, h: float) -> PhaseState:
        quiet = jnp.zeros((2,), dtype=jnp.result_type(state[0]))  # gamma = 0: no noise enters
        inner = StrangSplit()
        state = inner.step(state, coeffs.outer, quiet, _YOSHIDA_A * h)
        state = inner.step(state, coeffs.inner, quiet, _YOSHIDA_C * h)
        return inner.step(state, coeffs.outer, quiet, _YOSHIDA_A * h)

    def wrap(self, state: PhaseState) -> PhaseState:
        return _phase_wrap(state)


euler = EulerMaruyama()
milstein = Milstein()
strang = StrangSplit()
strang_3pt = StrangRotor()
default_deterministic = DeterministicPhaseSplit()
#: What ``'default'`` is for gamma > 0 with the default noise.
default = strang_3pt

SCHEMES: dict[str, Scheme] = {
    s.name: s for s in (euler, milstein, strang, strang_3pt, default_deterministic)
}
#: Names a user may ask for: the variants and ``'default'``.
SCHEME_CHOICES: tuple[str, ...] = ("default", *SCHEMES)
NOISE_CHOICES: tuple[str, ...] = ("auto", "gaussian", "three-point")


def get_scheme(scheme: str | Scheme) -> Scheme:
    """Look a variant up by name or pass one through; ``'default'`` gives :data:`default`."""
    if isinstance(scheme, Scheme):
        return scheme
    from analytic._validate import check_choice

    name = check_choice("scheme", scheme, SCHEME_CHOICES)
    return default if name == "default" else SCHEMES[name]


def resolve(scheme: str | Scheme, noise: str | Noise, gamma: float) -> tuple[Scheme, Noise | None]:
    """The variant and noise law that run a point with phase noise ``gamma``.

    ``'default'``: ``yoshida4`` at gamma = 0 (no noise), else ``strang-3pt`` with three-point
    noise, or ``strang`` when ``noise = 'gaussian'``.  A named variant runs as asked, with
    ``noise = 'auto'`` meaning the law it is written for (Gaussian for the others).
    """
    from analytic._validate import ParameterError, check_choice

    if not isinstance(noise, Noise):
        noise = check_choice("noise", noise, NOISE_CHOICES)
    asked = noise if isinstance(noise, str) else noise.name
    if isinstance(scheme, str) and check_choice("scheme", scheme, SCHEME_CHOICES) == "default":
        if gamma == 0.0:
            return default_deterministic, None
        scheme = strang if asked == "gaussian" else strang_3pt
    sch = get_scheme(scheme)
    if sch.noise_dim == 0:
        if gamma != 0.0:
            raise ParameterError(
                f"scheme = {sch.name!r} is for gamma = 0 only: got gamma = {gamma:g}"
            )
        return sch, None
    law = sch.noise_law or ("gaussian" if asked == "auto" else asked)
    if asked not in ("auto", law):
        raise ParameterError(
            f"noise = {asked!r} is not allowed with scheme = {sch.name!r}: it is written for "
            f"{law!r} noise"
        )
    return sch, get_noise(law)
