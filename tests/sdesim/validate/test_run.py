"""validate() end to end: a point runs to the precision that decides it; systems too."""

from analytic.systems import mathieu
from sdesim.validate import validate
from tests.conditioning import path_rounding, slope_rounding


def test_agreeing_point_runs_to_its_precision():
    (c,) = validate([(0.005, 0.5, 0.1, 1.0, 0.1)], paths=256, t_end=500.0, progress=False)
    assert c.verdict == "agree" and c.stopped_because == "target_halfwidth"
    assert 0.5 * (c.mc_ci95[1] - c.mc_ci95[0]) <= 0.5 * abs(c.analytic_rate)
    assert c.mc_stable is False and c.analytic_stable is False


def test_eq8_as_a_system_validates_like_the_built_in_point():
    p = (0.005, 0.5, 0.1, 1.0, 0.1)
    kw = dict(paths=256, t_end=300.0, progress=False, adaptive=False)
    (a,) = validate([p], **kw)
    (b,) = validate([mathieu(*p)], **kw)
    assert a.verdict == b.verdict == "agree"
    # the same paths by the same step written twice (tests/sdesim/systems/test_api.py): the
    # rates agree to the slope of path_rounding over 6000 steps on the window, the second half
    # (tests/conditioning.py: 2.5e-12; the plain estimator here, 0 seen)
    tol = slope_rounding(path_rounding(round(300.0 / 0.05)), 150.0)
    assert abs(a.mc_rate - b.mc_rate) <= tol and abs(a.analytic_rate - b.analytic_rate) < 1e-10
    assert b.as_dict()["system"]["dimension"] == 2 and "system" not in a.as_dict()
