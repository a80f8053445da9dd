"""Property-based checks of the Monte Carlo half (hypothesis): finite, deterministic, invariant."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sdesim import simulate

SETTINGS = settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
point = st.tuples(
    st.floats(0.0, 0.1),
    st.floats(0.05, 2.0),
    st.floats(0.0, 1.0),
    st.floats(0.3, 2.0),
    st.floats(0.0, 3.0),
)


@SETTINGS
@given(point, st.integers(0, 2**32 - 1))
def test_finite_and_deterministic_for_a_seed(p, seed):
    kw = dict(paths=64, t_end=40.0, dt=0.02, seed=seed, progress=False, estimator="plain")
    r1 = simulate(*p, **kw)
    r2 = simulate(*p, **kw)
    assert np.isfinite(r1.growth_rate) and np.all(np.isfinite(r1.ci95))
    assert np.all(np.isfinite(r1.log_mean_q))
    # exact by construction: the same program on the same inputs, twice
    assert r1.growth_rate == r2.growth_rate and r1.ci95 == r2.ci95


# Time rescaling is checked on the analytic side (tests/analytic/test_properties.py): for the
# ensemble it holds only asymptotically, since Q = th^2 + th th' + th'^2 is not a scale-free
# quadratic form (th' scales with the clock), so finite-time slopes differ.
