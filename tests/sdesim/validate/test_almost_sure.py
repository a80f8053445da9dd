"""The almost-sure exponent's cross-check: the Monte Carlo lambda against the angle-phase
eigenproblem's, a made-up analytic value far outside the interval blamed on the analytic side,
and a missing or NaN analytic value never judged."""

import dataclasses
import math

import pytest

from analytic import lyapunov_exponent
from analytic.systems import read_family
from sdesim.validate import run as R
from sdesim.validate import validate
from sdesim.validate.almost_sure import (
    AlmostSureRate,
    _Interval,
    almost_sure_check,
    analytic_lyapunov,
)
from sdesim.validate.report import Validation
from sdesim.validate.subjects import AnalyticRate, subject_of

QUICK = dict(paths=512, t_end=300.0, progress=False, adaptive=False)
BENCHMARK = (0.005, 0.5, 0.1, 1.0, 0.5)


def test_benchmark_lambda_agrees_and_a_made_up_one_is_blamed(monkeypatch):
    (c,) = validate([BENCHMARK], **QUICK)
    a = c.almost_sure
    exact = lyapunov_exponent(BENCHMARK).lyapunov  # the independent reference
    assert a["analytic_lyapunov"] == pytest.approx(exact, rel=1e-12)
    lo, hi = a["mc_ci95"]
    assert a["verdict"] == "agree" and lo <= exact <= hi, a
    assert abs(a["z"]) <= 1.96 * 1.0 + 1e-12  # one point: no family-wise stretch
    d = Validation((c,), 512, 300.0, 0.05, "default", "auto", 0, False).as_dict()
    assert d["verdicts_almost_sure"]["agree"] == 1 and "verdicts" in d
    # the contrary: an analytic value 20 half-widths above the interval must come out
    # 'disagree', and the eigenproblem's own checks (twice the truncation, gamma +- 2 %), which
    # recompute the true value, blame the analytic side
    half = 0.5 * (hi - lo)
    real = R.analytic_lyapunov

    def shifted(s, ref):
        r = real(s, ref)
        return dataclasses.replace(r, lyapunov=r.lyapunov + 20 * half)

    monkeypatch.setattr(R, "analytic_lyapunov", shifted)
    (w,) = validate([BENCHMARK], **QUICK)
    b = w.almost_sure
    assert b["verdict"] == "disagree" and b["z"] < -1.96 * 10, b
    assert b["suspect"] == "analytic", b["diagnosis"]
    assert "truncation" in " ".join(b["checks"]["analytic"]["failed"])
    assert w.as_dict()["almost_sure"]["verdict"] == "disagree"


@pytest.mark.parametrize("value", [None, math.nan])
def test_missing_or_nan_analytic_is_not_judged(value):
    # an interval that would hold any finite value near 0: the verdict must still not be
    # 'agree' (a NaN compared with the interval would otherwise read as 'disagree')
    r = _Interval(-1e-3, (-1.0, 1.0), 0.5)
    s = subject_of(BENCHMARK)
    a = AlmostSureRate(value, None if value is None else "angular", False)
    out = almost_sure_check(s, r, a, {"paths": 512}, 0, 1.0)
    assert out["verdict"] == "undecided" and out["verdict"] != "agree"
    assert out["diagnosis"].startswith("not judged") and out["z"] is None


def test_n_above_2_has_no_analytic_lambda():
    fam = read_family("sdesim/examples/systems/coupled_oscillators.toml")
    system = fam.system(gamma=0.3)
    assert system.n > 2
    a = analytic_lyapunov(subject_of(system), AnalyticRate(0.0, "hierarchy", True, None))
    assert a.lyapunov is None and a.method is None


def test_gamma_zero_is_half_floquets_rate():
    # every path grows like the top Floquet exponent: lambda = (mean-square rate) / 2
    a = analytic_lyapunov(
        subject_of((0.005, 0.5, 0.1, 1.0, 0.0)), AnalyticRate(4e-3, "floquet", True, None)
    )
    assert a.lyapunov == pytest.approx(2e-3) and a.method == "floquet"
