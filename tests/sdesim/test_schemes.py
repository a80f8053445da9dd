"""Schemes: exact pieces, strong order on nested grids, weak order from exact discrete rates."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest
import scipy.linalg

from sdesim import noise, scheme_growth_rate
from sdesim.schemes import (
    Params,
    damped_flow,
    default,
    default_deterministic,
    euler,
    get_scheme,
    milstein,
    resolve,
    strang,
    strang_3pt,
)

ETA = 0.005


@pytest.mark.parametrize(
    ("eta", "omega"), [(0.005, 0.5), (0.3, 1.7), (3.0, 1.0), (2.0, 1.0), (0.0, 0.0), (0.1, 0.0)]
)
def test_damped_flow_is_the_matrix_exponential(eta, omega):
    with jax.enable_x64(True):
        got = np.array(damped_flow(jnp.float64(eta), jnp.float64(omega), 0.37)).reshape(2, 2)
    want = scipy.linalg.expm(0.37 * np.array([[0.0, 1.0], [-(omega**2), -eta]]))
    # entries O(1), ||0.37 A|| <= 1.2: expm (Pade with scaling, backward error <= eps) and the
    # closed form (a few roundings; its critical-damping limit at eta = 2 omega included) are
    # each within ~10 eps of exact; 1e-14 + 1e-13 |want| leaves >= 20x (3e-16 seen)
    np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-14)


def test_unknown_scheme_is_a_parameter_error():
    with pytest.raises(ValueError, match="scheme = 'rk4' is not allowed"):
        get_scheme("rk4")


def _solve(scheme, params, dw, h, t_end_steps):
    """th(T) of one path for ``t_end_steps`` steps of size h driven by ``dw`` (steps, dim)."""
    coeffs = scheme.prepare(params, h)
    state = scheme.init(jnp.float64(1.0), jnp.float64(0.0), jnp.float64(0.3))

    def body(s, w):
        return scheme.step(s, coeffs, w, h), None

    out, _ = jax.lax.scan(body, state, dw[:t_end_steps])
    return scheme.observe(out)[0]


def _brownian_for(db, delta, h, dim):
    """Increments a scheme with ``dim`` equal sub-intervals of a step h needs, from a fine path."""
    per = round(h / (dim * delta))
    return noise.coarsen(db[:, None], per, (1.0,)).reshape(-1, dim)


@pytest.mark.parametrize("scheme", [euler, milstein, strang], ids=lambda s: s.name)
def test_strong_order_on_nested_grids(scheme):
    # One Brownian path per sample on a fine grid delta; every coarse grid sums its increments.
    # Reference: the Gaussian split step at the fine step (its strong error there is ~16x below the
    # finest tested h). Error: mean |th_h(T) - th_ref(T)| over 64 paths at T = 10.
    t_end, delta = 10.0, 0.1 / 128
    hs = np.array([0.1, 0.05, 0.025, 0.0125])
    paths = 64
    with jax.enable_x64(True):
        params = Params(*(jnp.float64(x) for x in (ETA, 1.0, 0.3, 1.0, 1.0, 0.0)))
        keys = jax.vmap(lambda i: noise.path_key(7, i))(jnp.arange(paths))
        n_fine = round(t_end / delta)
        db = jax.vmap(lambda k: noise.increments(k, 0, n_fine, delta, (1.0,), jnp.float64)[:, 0])(
            keys
        )
        ref_h = 2 * delta
        ref = jax.vmap(
            lambda b: _solve(
                strang, params, _brownian_for(b, delta, ref_h, 2), ref_h, round(t_end / ref_h)
            )
        )(db)
        errs = []
        for h in hs:
            th = jax.vmap(
                lambda b, h=h: _solve(
                    scheme,
                    params,
                    _brownian_for(b, delta, h, scheme.noise_dim),
                    h,
                    round(t_end / h),
                )
            )(db)
            errs.append(float(jnp.mean(jnp.abs(th - ref))))
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    # Band: 64 paths give a ~10% scatter of each mean error; over a factor 8 in h that moves the
    # fitted slope by ~0.1, and pre-asymptotic terms (the O(h^2) deterministic part of the
    # default scheme) by as much again: +-0.25 around the stated order.
    assert abs(slope - scheme.strong_order) < 0.25, (slope, errs)


@pytest.mark.parametrize(
    ("scheme", "gamma", "omega", "b"),
    [
        (default, 0.5, 0.5, 0.1),
        (default, 1.0, 1.0, 0.3),
        (default, 1.8, 0.3, 0.9),
        (strang, 1.0, 1.0, 0.3),
        (euler, 0.5, 0.5, 0.1),
        (euler, 1.0, 1.0, 0.3),
    ],
    ids=[
        "strang3pt-tongue",
        "strang3pt-bench",
        "strang3pt-heavy",
        "strang-bench",
        "euler-tongue",
        "euler-bench",
    ],
)
def test_weak_order_from_exact_discrete_rates(scheme, gamma, omega, b):
    # The scheme's own growth rate (sdesim.discrete, no Monte Carlo noise) converges to the true
    # rate at the weak order; successive differences r(h) - r(h/2) ~ C h^p need no reference.
    # The band +-0.15 covers the next-order term over h in [0.025, 0.2].
    hs = np.array([0.2, 0.1, 0.05, 0.025])
    rates = np.array([scheme_growth_rate(scheme, ETA, omega, b, 1.0, gamma, h) for h in hs])
    diffs = np.abs(rates[:-1] - rates[1:])
    slope = np.polyfit(np.log(hs[:-1]), np.log(diffs), 1)[0]
    assert abs(slope - scheme.weak_order) < 0.15, (slope, rates)


@pytest.mark.parametrize("scheme", [euler, milstein], ids=lambda s: s.name)
def test_weak_order_of_mean_q_by_common_noise(scheme):
    # E[Q(T)] at T = 5 with 4000 paths; every h sees the same Brownian paths, so the Monte Carlo
    # noise of the *difference* to the reference (default scheme at a fine step, weak error
    # ~1e-5 here) is ~strong error / sqrt(4000), far below the O(h) weak error. Band +-0.2 for the
    # pre-asymptotic term over a factor 8 in h.
    t_end, delta = 5.0, 0.1 / 64
    hs = np.array([0.1, 0.05, 0.025, 0.0125])
    paths = 4000
    with jax.enable_x64(True):
        params = Params(*(jnp.float64(x) for x in (ETA, 0.5, 0.1, 1.0, 0.5, 0.0)))

        def mean_q(sch, h, db):
            def one(b):
                dw = _brownian_for(b, delta, h, sch.noise_dim)
                coeffs = sch.prepare(params, h)
                s = sch.init(jnp.float64(1.0), jnp.float64(0.0), jnp.float64(0.0))
                s, _ = jax.lax.scan(lambda s, w: (sch.step(s, coeffs, w, h), None), s, dw)
                th, v = sch.observe(s)
                return th * th + th * v + v * v

            return float(jnp.mean(jax.vmap(one)(db)))

        keys = jax.vmap(lambda i: noise.path_key(3, i))(jnp.arange(paths))
        db = jax.vmap(
            lambda k: noise.increments(k, 0, round(t_end / delta), delta, (1.0,), jnp.float64)[:, 0]
        )(keys)
        ref = mean_q(strang, 2 * delta, db)
        errs = [abs(mean_q(scheme, h, db) - ref) for h in hs]
    slope = np.polyfit(np.log(hs), np.log(errs), 1)[0]
    assert abs(slope - scheme.weak_order) < 0.2, (slope, errs)


def test_milstein_differs_from_euler_on_the_circle_form():
    # On z = exp(i psi) the noise is multiplicative: one Milstein step keeps E|z|^2 - 1 at
    # O(h^2) where Euler-Maruyama on z would give gamma^2 h; checked on one step, exactly.
    h, gamma = 0.05, 1.0
    with jax.enable_x64(True):
        params = Params(*(jnp.float64(x) for x in (ETA, 1.0, 0.3, 1.0, gamma, 0.0)))
        coeffs = milstein.prepare(params, h)
        z = jnp.linspace(-4, 4, 20001)
        dens = jnp.exp(-0.5 * z**2) / jnp.sqrt(2 * jnp.pi) * (z[1] - z[0])
        s0 = milstein.init(jnp.float64(1.0), jnp.float64(0.0), jnp.float64(0.0))
        step = jax.vmap(lambda w: milstein.step(s0, coeffs, jnp.array([w]), h))(z * np.sqrt(h))
        m2 = float(jnp.sum(dens * (step.x**2 + step.y**2)))
    em = 1 + gamma**2 * h + h**2  # |1 + (i Omega - g^2/2) h + i g dW|^2 averaged, to O(h^2)
    assert abs(m2 - 1) < 0.1 * (em - 1)


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_milstein_stays_bounded_over_long_runs(dtype):
    # Milstein's z = exp(i psi) drifts off the unit circle (|z|^2 grows ~h^2 Omega^2 per step);
    # without the projection at save times the kick b omega^2 Re z blew up by T = 1000.  It
    # shares Euler's (th, th') update, so its rate must match Euler's exact discrete rate within
    # the interval (its phase error is far smaller than the omega^2 h energy bias they share).
    from sdesim import scheme_growth_rate, simulate

    r = simulate(
        0.005,
        0.5,
        0.1,
        1.0,
        0.5,
        paths=1024,
        t_end=1000.0,
        dt=0.05,
        scheme="milstein",
        dtype=dtype,
        progress=False,
        estimator="plain",
    )
    assert np.all(np.isfinite(r.log_mean_q))
    exact_euler = scheme_growth_rate("euler", 0.005, 0.5, 0.1, 1.0, 0.5, 0.05)
    assert r.ci95[0] < exact_euler < r.ci95[1]


def test_rotor_is_the_split_step_on_the_midpoint_phase():
    # StrangRotor carries the midpoint phase as exp(i psi) and turns it by one increment per
    # step; StrangSplit carries psi at the step's start and adds two half-increments.  Fed the
    # same increments (a three-point path; the split step gets them as (0, dW) halves, from a
    # start shifted by -Omega h / 2), the two give the same (th, th') to rounding.
    h, steps = 0.05, 400
    with jax.enable_x64(True):
        params = Params(*(jnp.float64(x) for x in (ETA, 0.8, 0.4, 1.1, 0.7, 0.02)))
        law = noise.ThreePointNoise()
        stream = law.stream(jnp.uint32(1), jnp.arange(8, dtype=jnp.uint32))
        # compiled once and called per draw / scanned over the steps (op by op it took ~15 s)
        draw = jax.jit(lambda w: law.draw(stream, jnp.uint32(0), w, 4, 1, 1, jnp.float64))
        raw = jnp.concatenate([draw(jnp.uint32(w)) for w in range(100)])
        dw = jax.vmap(lambda r: law.decode(r, h, (1.0,), jnp.float64)[0])(raw)[:, None]
        assert dw.shape == (steps, 1, 8)
        phi = jnp.linspace(0.0, 6.0, 8)
        cr, cs = strang_3pt.prepare(params, h), strang.prepare(params, h)
        r = strang_3pt.init(jnp.ones(8), jnp.zeros(8), phi)
        s = strang.init(jnp.ones(8), jnp.zeros(8), phi - 0.5 * h * 1.1)

        def both(carry, d):
            r, s = carry
            r = strang_3pt.step(r, cr, d, h)
            s = strang.step(s, cs, jnp.stack([jnp.zeros(8), d[0]]), h)
            return (r, s), None

        (r, s), _ = jax.jit(lambda c: jax.lax.scan(both, c, dw))((r, s))
        np.testing.assert_allclose(np.asarray(r.theta), np.asarray(s.theta), rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(
            np.asarray(r.dtheta), np.asarray(s.dtheta), rtol=1e-9, atol=1e-12
        )


def test_rotor_turn_with_a_path_dependent_gamma():
    # with_gamma recomputes the three turns: gamma = 0 gives the pure drift exp(i Omega h)
    h = 0.05
    with jax.enable_x64(True):
        params = Params(*(jnp.float64(x) for x in (ETA, 0.8, 0.0, 1.1, 0.7, 0.0)))
        c = strang_3pt.with_gamma(strang_3pt.prepare(params, h), jnp.float64(0.0))
        s0 = strang_3pt.init(jnp.float64(1.0), jnp.float64(0.0), jnp.float64(0.4))
        s1 = strang_3pt.step(s0, c, jnp.array([1.0]), h)
    # cos and sin of 0.4 and of Omega h (an ulp each), one complex product, arctan2 and the sum
    # 0.4 + 1.1 h: within ~1e-15 of each other; 1e-14 leaves 10x
    assert abs(np.arctan2(float(s1.y), float(s1.x)) - (0.4 + 1.1 * h)) < 1e-14


@pytest.mark.parametrize(
    ("scheme", "noise_name", "gamma", "want"),
    [
        ("default", "auto", 0.5, ("strang-3pt", "three-point")),
        ("default", "gaussian", 0.5, ("strang", "gaussian")),
        ("default", "auto", 0.0, ("yoshida4", None)),
        ("euler", "auto", 0.5, ("euler", "gaussian")),
        ("euler", "three-point", 0.5, ("euler", "three-point")),
        ("strang", "auto", 0.5, ("strang", "gaussian")),
    ],
)
def test_resolve_names_every_variant(scheme, noise_name, gamma, want):
    sch, law = resolve(scheme, noise_name, gamma)
    assert (sch.name, None if law is None else law.name) == want


def test_resolve_refuses_what_a_variant_cannot_do():
    with pytest.raises(
        ValueError, match="noise = 'gaussian' is not allowed with scheme = 'strang-3pt'"
    ):
        resolve("strang-3pt", "gaussian", 0.5)
    with pytest.raises(ValueError, match="'yoshida4' is for gamma = 0 only"):
        resolve("yoshida4", "auto", 0.5)
    assert default_deterministic.noise_dim == 0
