"""The bridge's forced response in mm, and the synchronisation law (model extension)."""

from pathlib import Path

import numpy as np

import sdesim
from analytic import read_bridge
from sdesim import forced_response
from sdesim.bridge.response import bridge_response

EXAMPLE = Path(sdesim.__file__).parent / "examples" / "millennium_central.toml"


def test_synchronisation_turns_a_stable_crowd_unstable():
    # Between the critical depth for free walking (gamma = 0.5: b_crit ~ 0.101) and for locked-in
    # walking (gamma -> 0: tip 4 eta / Omega = 0.02): bounded with constant gamma, runaway once
    # the phase noise falls with the amplitude.
    p = (0.005, 0.5, 0.06, 1.0, 0.5)
    kw = dict(paths=256, t_end=1500.0, progress=False)
    const = forced_response(*p, 0.01, **kw)
    sync = forced_response(*p, 0.01, sync_amplitude=0.05, **kw)
    late = slice(-300, None)
    assert const.rms_theta[late].max() < 3 * const.rms_theta[-600:-300].mean()  # stationary
    assert sync.rms_theta[-1] > 100 * const.rms_theta[-1]  # runaway


def test_bridge_response_is_the_ensemble_in_millimetres():
    br = read_bridge(EXAMPLE)
    n = 30  # below the critical crowd (~41 with the walkers' damping): stays bounded
    r = bridge_response(br, pedestrians=n, t_end_s=60.0, paths=128, sync_mm=None)
    mm = r.rms_mm["constant gamma"]
    assert np.all(np.isfinite(mm)) and mm[0] == 0.0 and 0 < mm[-1] < r.linear_limit_mm
    assert r.linear_until_s == {"constant gamma": None}
    # the millimetres are x_C = L1 sin(theta0) theta (eq. 3) of the same ensemble of eq. (6),
    # with eta lowered by the walkers' damping k p N / M
    m = br.model.with_crowd(n)
    eta = m.eta - 300.0 * 0.5 * n / br.modal_mass_kg
    direct = forced_response(
        eta,
        m.omega,
        m.b,
        br.Omega,
        br.gammas[0],
        m.eps3,
        paths=128,
        t_end=60.0,
        dt=0.02,
        progress=False,
    )
    # the same ensemble (same seed, same coefficients: 0 seen), only the lever arm's product
    # may round in another order, by an ulp or two: rtol = 1e-12 is that with room
    np.testing.assert_allclose(mm, 1000 * m.L1 * np.sin(m.theta0) * direct.rms_theta, rtol=1e-12)


def test_a_crowd_past_the_critical_one_is_stopped_at_the_linear_range():
    br = read_bridge(EXAMPLE)  # 850 walkers, twenty times the critical crowd
    r = bridge_response(br, t_end_s=600.0, paths=64, sync_mm=None)
    t = r.linear_until_s["constant gamma"]
    assert t is not None and t < 60.0
    mm = r.rms_mm["constant gamma"]
    k = int(np.searchsorted(r.times_s, t))
    assert np.all(np.isfinite(mm[:k])) and np.all(mm[:k] <= r.linear_limit_mm)
    assert np.all(np.isnan(mm[k:]))
    d = r.as_dict()
    assert d["beyond_linear"] and d["final_rms_mm"]["constant gamma"] <= r.linear_limit_mm
