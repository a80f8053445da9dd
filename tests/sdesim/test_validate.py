"""The cross-check: verdicts judged by the interval whatever the sign, diagnoses on both sides."""

import dataclasses
import importlib
from types import SimpleNamespace

import pytest

from sdesim.validate import _verdict, precision_targets, validate

V = importlib.import_module("sdesim.validate")  # the module (sdesim.validate is the function)

QUICK = dict(paths=512, t_end=200.0, progress=False, adaptive=False)


def _run(rate, lo, hi, stopped="paths"):
    return SimpleNamespace(growth_rate=rate, ci95=(lo, hi), stopped_because=stopped)


def test_agreement_is_judged_by_the_interval_whatever_the_sign():
    # an interval straddling 0 that holds the analytic rate agrees ...
    assert _verdict(_run(1e-4, -2e-4, 4e-4), 5e-5)[0] == "agree"
    # ... and one that misses it disagrees, near the boundary too (the old rule said undecided)
    v, gap, z = _verdict(_run(1e-4, -2e-4, 4e-4), -5e-4)
    assert v == "disagree" and gap == pytest.approx(2.0) and z == pytest.approx(3.92)
    # a sequential run that ran out of budget before it could tell the sign is undecided
    assert _verdict(_run(1e-4, -2e-4, 4e-4, "max_paths"), 5e-5)[0] == "undecided"


def test_precision_targets_decide_the_sign():
    assert precision_targets([0.02, -1e-3, 0.0]) == [0.01, 5e-4, V.FINEST_HALFWIDTH]


def test_euler_step_bias_is_a_disagreement_blamed_on_the_scheme():
    # Euler's growth of about omega^2 dt is hundreds of half-widths at dt = 0.05
    (c,) = validate([(0.005, 0.5, 0.1, 1.0, 0.0)], scheme="euler", **QUICK)
    assert c.verdict == "disagree" and c.suspect == "monte carlo"
    assert "step bias" in c.diagnosis and "dt / 2" in c.diagnosis
    assert c.checks["monte_carlo"]["scheme_bias"] > 10 * (c.mc_ci95[1] - c.mc_ci95[0])
    assert c.checks["analytic"]["failed"] == []


def test_a_wrong_analytic_rate_is_blamed_on_the_analytic_side(monkeypatch):
    # the analytic rate shifted by 3e-3 (many half-widths): the Monte Carlo checks hold (no
    # step bias, dt / 2 and 4x paths do not move towards it), the hierarchy's own checks fail
    real = V.growth_rate

    def shifted(*p, **kw):
        a = real(*p, **kw)
        return dataclasses.replace(a, growth_rate=a.growth_rate + 3e-3)

    monkeypatch.setattr(V, "growth_rate", shifted)
    (c,) = validate([(0.005, 0.5, 0.1, 1.0, 0.1)], **QUICK)
    assert c.verdict == "disagree" and c.suspect == "analytic", c.diagnosis
    failed = " ".join(c.checks["analytic"]["failed"])
    assert "truncation" in failed and "continuity" in failed
    assert c.checks["monte_carlo"]["failed"] == []


def test_agreeing_point_runs_to_its_precision():
    (c,) = validate([(0.005, 0.5, 0.1, 1.0, 0.1)], paths=256, t_end=500.0, progress=False)
    assert c.verdict == "agree" and c.stopped_because == "target_halfwidth"
    assert 0.5 * (c.mc_ci95[1] - c.mc_ci95[0]) <= 0.5 * abs(c.analytic_rate)
    assert c.mc_stable is False and c.analytic_stable is False
