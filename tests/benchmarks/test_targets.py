"""Issue 20's rows probe the API: absent names give "skipped" with the names, a call that raises
gives "failed" with the error, a working one is measured; the goal is read the right way round
(at least for speeds and ratios, below for seconds)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

from benchmarks import targets as T


def test_goal_direction():
    assert T._row("a", 3e8, "path-steps/s", 3.1e8)["meets"] is True
    assert T._row("a", 3e8, "path-steps/s", 2.9e8)["meets"] is False
    assert T._row("b", 1.0, "s", 0.5)["meets"] is True
    assert T._row("b", 1.0, "s", 1.5)["meets"] is False
    assert T._row("c", 1.0, "s", None, status="skipped")["meets"] is None


def test_absent_api_is_skipped_with_its_names(monkeypatch):
    monkeypatch.setattr(T, "_find", lambda module, name: None)
    row = T.mathieu(64, 10, 1e8)
    assert row["status"] == "skipped" and row["value"] is None
    assert "analytic.mathieu" in row["note"] and "sdesim.simulate" in row["note"]
    system, why = T.four_state()
    assert system is None and "analytic.read_family" in why
    assert T.four_state_hierarchy(None, why)["status"] == "skipped"
    assert T.four_state_speed(None, why, 64, 10)["status"] == "skipped"


def _api(simulate, rate=None, read=None):
    table = {
        ("analytic", "mathieu"): lambda *p: SimpleNamespace(params=p),
        ("sdesim", "simulate"): simulate,
        ("analytic", "growth_rate"): rate,
        ("analytic", "read_family"): read,
    }
    return lambda module, name: table.get((module, name))


def test_failing_call_is_failed_with_the_error(monkeypatch):
    def boom(*a, **k):
        raise TypeError("simulate() got an unexpected keyword 'seed'")

    monkeypatch.setattr(T, "_find", _api(boom))
    row = T.mathieu(64, 10, 1e8)
    assert row["status"] == "failed" and "unexpected keyword 'seed'" in row["note"]


def test_working_api_is_measured_against_the_builtin(monkeypatch):
    calls = []

    def simulate(system, **kw):
        calls.append(kw)
        return SimpleNamespace(compile_s=0.0, growth_rate=-1.7e-4)

    def rate(system, truncation):
        return SimpleNamespace(growth_rate=0.0, truncation=truncation)

    monkeypatch.setattr(T, "_find", _api(simulate, rate))
    row = T.mathieu(64, 10, builtin_speed=1.0)
    assert row["status"] == "measured" and row["value"] == row["path_steps_per_s"]
    assert calls[0] == dict(
        paths=64, t_end=10.0, dt=T.DT, seed=0, progress=False, estimator="plain", form="general"
    )
    system = SimpleNamespace(dimension=4)
    assert T.four_state_hierarchy(system, "x.toml")["status"] == "measured"


def test_four_state_picks_the_four_dimensional_footbridge(monkeypatch, tmp_path):
    for name in ("a_two.toml", "b_four.toml", "c_four_footbridge.toml"):
        (tmp_path / name).write_text("")

    def read(path):
        n = 2 if Path(path).name == "a_two.toml" else 4
        return SimpleNamespace(system=lambda: SimpleNamespace(dimension=n))

    monkeypatch.setattr(T, "SYSTEMS", tmp_path)
    monkeypatch.setattr(T, "_find", _api(None, read=read))
    system, where = T.four_state()
    assert system.dimension == 4 and where == "c_four_footbridge.toml"
    (tmp_path / "c_four_footbridge.toml").unlink()
    assert T.four_state()[1] == "b_four.toml"  # no footbridge: the first with four states
