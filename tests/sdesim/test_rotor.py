"""The strang-3pt step on complex arrays: the real four-array step to the last bit."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from sdesim import rotor
from sdesim.model import Params
from sdesim.schemes import strang_3pt

ETA = 0.005


def _real_step(th, v, x, y, c, xi):
    """The step as it was written on (th, th', x, y) (schemes.StrangRotor until the complex
    layout), from the split step's formulas."""
    s = c.split
    v = v + (s.force - s.kick * th) * x
    th, v = s.e11 * th + s.e12 * v, s.e21 * th + s.e22 * v
    v = v + (s.force - s.kick * th) * x
    re = 1.0 + xi * xi * c.jump_c
    im = xi * c.jump_s
    rc = c.drift_c * re - c.drift_s * im
    rs = c.drift_s * re + c.drift_c * im
    return th, v, x * rc - y * rs, x * rs + y * rc


def test_complex_step_is_the_real_step_bit_for_bit():
    rng = np.random.default_rng(4)
    n, steps = 64, 300
    with jax.enable_x64(True):
        params = Params(*(jnp.float64(p) for p in (ETA, 0.8, 0.4, 1.1, 0.7, 0.02)))
        c = strang_3pt.prepare(params, 0.05)
        xi = jnp.asarray(rng.integers(-1, 2, size=(steps, n)), jnp.float64)
        phi = jnp.asarray(rng.uniform(0, 2 * np.pi, n))
        th, v = jnp.asarray(rng.normal(size=n)), jnp.asarray(rng.normal(size=n))
        x, y = jnp.cos(phi), jnp.sin(phi)

        def both(carry, k):
            real, cplx = carry
            return (_real_step(*real, c, k), rotor.step(cplx, c, k)), None

        start = ((th, v, x, y), rotor.init(th, v, phi))
        (real, cplx), _ = jax.jit(lambda s: jax.lax.scan(both, s, xi))(start)
    # exact by construction: rotor.step does these operations in this order on the real and
    # imaginary parts (the complex arrays only hold them), in the same jitted program
    for got, want in zip((cplx.theta, cplx.dtheta, cplx.x, cplx.y), real, strict=True):
        np.testing.assert_array_equal(np.asarray(got), np.asarray(want))


def test_state_parts_rescale_and_wrap():
    with jax.enable_x64(True):
        s = rotor.init(jnp.float64(3.0), jnp.float64(-2.0), jnp.float64(0.4))
        assert s.w.dtype == jnp.complex128 and s.z.dtype == jnp.complex128
        assert (float(s.theta), float(s.dtheta)) == (3.0, -2.0)
        assert (float(s.x), float(s.y)) == (float(np.cos(0.4)), float(np.sin(0.4)))
        half = rotor.rescale(s, jnp.float64(0.5))  # a power of two: exact
        assert (float(half.theta), float(half.dtheta)) == (1.5, -1.0) and half.z == s.z
        off = s._replace(z=s.z * (1 + 1e-9))
        back = rotor.wrap(off)
        # |z| after wrap: x^2 + y^2 (2 u relative, u = eps / 2 = 1.1e-16), its rsqrt (half of
        # that, and ~2 u of its own), the products (u) and abs (u): within ~6 u = 6.7e-16 of 1
        # (0 seen)
        assert abs(abs(complex(back.z)) - 1.0) < 1e-15 and back.w == s.w
    with jax.enable_x64(False):
        assert rotor.init(jnp.float32(1.0), jnp.float32(0.0), jnp.float32(0.0)).w.dtype == (
            jnp.complex64
        )


def test_turn_is_exp_i_of_the_drift_and_the_jump():
    h = 0.05
    with jax.enable_x64(True):
        params = Params(*(jnp.float64(p) for p in (ETA, 0.8, 0.4, 1.1, 0.7, 0.0)))
        c = strang_3pt.prepare(params, h)
        s = float(c.spread)
        for xi in (-1.0, 0.0, 1.0):
            re, im = (float(t) for t in rotor.turn(c, jnp.float64(xi)))
            want = np.exp(1j * (1.1 * h + 0.7 * s * xi))
            # worst case, u = eps / 2: each part of the turn carries its factors' cos and sin
            # (2 u each), their products (2 u), the sum (u) and 1 + xi^2 jump_c (u), 8 u, so
            # sqrt(2) 8 u = 1.3e-15 in modulus; want adds 2 u sqrt(2) and its angle's rounding:
            # 1.6e-15 in all, under 2e-15 (0 seen)
            assert abs(complex(re, im) - want) < 2e-15
