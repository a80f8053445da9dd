"""The cross-check's diagnoses: a disagreement blamed on the side that fails its checks, for
eq. (8) and for a linear system."""

import dataclasses

from analytic.systems import read_family
from sdesim.validate import subjects as S
from sdesim.validate import validate

QUICK = dict(paths=512, t_end=200.0, progress=False, adaptive=False)


def test_euler_step_bias_is_carried_by_the_interval():
    # Euler's growth of about omega^2 dt is hundreds of sampling half-widths at dt = 0.05; the
    # interval's step part (docs/estimators.md, the error budget) carries it, so the verdict
    # is "agree", with the step named as the interval's largest part
    (c,) = validate([(0.005, 0.5, 0.1, 1.0, 0.0)], scheme="euler", **QUICK)
    budget = c.result.estimate.budget
    assert c.verdict == "agree" and budget.largest()[0] == "step", c.diagnosis
    gap = abs(c.mc_rate - c.analytic_rate)
    assert gap > 10 * budget.sampling  # the contrary: sampling alone would say "disagree"
    assert budget.step >= gap - budget.sampling - budget.window


def test_a_wrong_analytic_rate_is_blamed_on_the_analytic_side(monkeypatch):
    # the analytic rate shifted by 3e-3 (many half-widths): the Monte Carlo checks hold (no
    # step bias, dt / 2 and 4x paths do not move towards it), the hierarchy's own checks fail
    real = S.growth_rate

    def shifted(*p, **kw):
        a = real(*p, **kw)
        return dataclasses.replace(a, growth_rate=a.growth_rate + 3e-3)

    monkeypatch.setattr(S, "growth_rate", shifted)
    (c,) = validate([(0.005, 0.5, 0.1, 1.0, 0.1)], **QUICK)
    assert c.verdict == "disagree" and c.suspect == "analytic", c.diagnosis
    failed = " ".join(c.checks["analytic"]["failed"])
    assert "truncation" in failed and "continuity" in failed
    assert c.checks["monte_carlo"]["failed"] == []


def test_a_systems_coarse_step_is_carried_by_the_interval():
    # the coupled oscillators at the sum resonance, dt = 0.25: the split step's own exact
    # rate lies 2.7e-3 below the hierarchy's (its O(dt^2) bias at a coarse step; 1.1e-4 at
    # dt = 0.05), several sampling half-widths; the step part holds it
    fam = read_family("sdesim/examples/systems/coupled_oscillators.toml")
    (c,) = validate([fam.system(gamma=0.3)], dt=0.25, **QUICK)
    assert c.system is not None and c.params["w1"] == 0.6
    budget = c.result.estimate.budget
    assert c.verdict == "agree" and budget.largest()[0] == "step", c.diagnosis
    assert budget.step > 2e-3 and budget.step > 2 * budget.sampling


def test_a_wrong_system_rate_is_blamed_on_the_analytic_side(monkeypatch):
    real = S.growth_rate

    def shifted(*p, **kw):
        a = real(*p, **kw)
        return dataclasses.replace(a, growth_rate=a.growth_rate + 5e-3)

    monkeypatch.setattr(S, "growth_rate", shifted)
    fam = read_family("sdesim/examples/systems/coupled_oscillators.toml")
    (c,) = validate([fam.system(Omega=1.2, gamma=0.3)], **QUICK)
    assert c.verdict == "disagree" and c.suspect == "analytic", c.diagnosis
    assert "truncation" in " ".join(c.checks["analytic"]["failed"])
