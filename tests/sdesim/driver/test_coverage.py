"""Coverage of the 95% intervals at points drawn by a stated design, and the sign verdict's
error rates; the reference is always the analytic half (Floquet, the hierarchy), never the
step code the run uses, so the window's transient, the step's bias and the fit are all in
what the interval must hold.

The design (:func:`design`, drawn once from :data:`DESIGN_SEED`; nobody picked a point):
``interior``
    8 points uniform over the box: ``log eta ~ U[log 0.005, log 0.05]``, ``omega ~ U[0.3, 1.2]``,
    ``Omega ~ U[0.6, 2.2]``, ``b ~ U[0.02, 0.4]``, ``log gamma ~ U[log 0.05, log 0.8]``.
``edge``
    10 points within 2 % of a tongue's edge: ``(eta, Omega)`` as above, the tongue ``j`` = 1
    or 2 at ``omega = j Omega / 2 (1 + U[-0.05, 0.05])``, gamma = 0 for the first four and as
    above for the other six, and ``b = b_crit (1 + U[-0.02, 0.02])`` with ``b_crit`` the
    analytic critical depth (:func:`analytic.critical_b`); a draw whose tongue is not reached
    below b = 1 is drawn again. At gamma = 0 the paths differ only by their phases and the
    run is slow (the fourth-order step), so those points run 16 replications of 64 paths, the
    others 160 of 128: 1024 pooled.
``heavy``
    8 heavy-tailed points: ``eta ~ U[0.005, 0.02]``, ``omega ~ U[0.8, 1.6]``,
    ``Omega ~ U[0.8, 1.2]``, ``b ~ U[0.5, 0.9]``, ``log gamma ~ U[log 0.05, log 0.3]``; 320
    paths (the least that keeps the cloning groups' populations at 16), and the default
    ``auto`` sends most of them to the cloning groups.
``systems``
    the coupled-oscillator example (sdesim/examples/systems) at its five points, any system's
    path at its default step.

Every point runs its replications (seeds ``0 .. R-1``) in ONE batch call of the class, each
replication bit for bit its own run; T = 400 (window [200, 400]), dt = 0.05, the default
scheme and estimator, 128 paths unless said. Each class pools at least 1000 replications
(8 x 128, 4 x 16 + 6 x 160, 5 x 205): 31 points, 10 of them at an edge.

Acceptance (:func:`band`): the pooled hits must reach ``LOW``: for ``Binomial(n, 0.95)`` a
correct interval falls below it with probability at most 0.5 % (the false alarm), an interval
that holds the reference 92 % of the time with probability >= 90 % (the power;
:func:`test_the_band_has_its_size_and_power` recomputes both). The band is one-sided: the
window's and the step's parts are bounds, not estimates of a signed error, and at gamma = 0
the Floquet form's interval is its resolution, so an honest class may hold its reference more
often than 95 %; each class prints its count and its share of systematic parts (``pytest -s``).
"""

from __future__ import annotations

import functools
import math
from importlib.resources import files

import numpy as np
import pytest
from scipy import stats

from analytic import critical_b, growth_rate, read_family
from sdesim import simulate_batch
from sdesim.budget import ErrorBudget
from sdesim.driver.sequential import make_rules, precision_estimate, stop_reason
from sdesim.estimators import GrowthRateEstimate
from sdesim.validate.points import read_points

LEVEL = 0.95
TAIL = 0.005  # the band's one side: a correct interval fails < TAIL of the time
#: Power of a coverage band: against an interval that holds the reference this often ...
UNDER = 0.92
#: ... the band must fail at least this often.
POWER = 0.90
#: The seed the design is drawn from (the test's own: changing it changes the points).
DESIGN_SEED = 20261222
#: Points a class and replications a point (8 x 128 = 1024 replications pooled).
POINTS, REPLICATIONS = 8, 128
RUN = dict(t_end=400.0, paths=128, progress=False)
#: The edge class: its points, the first of them at gamma = 0, and their replications.
EDGE_POINTS, EDGE_GAMMA_ZERO, EDGE_REPLICATIONS = 10, 4, (16, 160)

pytestmark = pytest.mark.slow


def band(n: int, level: float = LEVEL, tail: float = TAIL) -> int:
    """The least count ``lo`` with ``P(X < lo) <= tail`` for ``X ~ Binomial(n, level)``."""
    return int(stats.binom(n, level).ppf(tail))


def fails(n: int, p: float, lo: int) -> float:
    """Probability that ``Binomial(n, p)`` falls below ``lo``."""
    return float(stats.binom(n, p).cdf(lo - 1))


@pytest.mark.parametrize("n", [1024, 1025, 4096])
def test_the_band_has_its_size_and_power(n):
    lo = band(n)
    assert fails(n, LEVEL, lo) <= TAIL and fails(n, UNDER, lo) >= POWER
    assert stats.binom(n, LEVEL).cdf(lo) > TAIL  # the lowest such: one more breaks its size


def _log_uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def _interior(rng: np.random.Generator) -> tuple[float, ...]:
    return (
        _log_uniform(rng, 0.005, 0.05), rng.uniform(0.3, 1.2), rng.uniform(0.02, 0.4),
        rng.uniform(0.6, 2.2), _log_uniform(rng, 0.05, 0.8),
    )  # fmt: skip


def _edge(rng: np.random.Generator, gamma_zero: bool) -> tuple[float, ...]:
    while True:
        eta, Omega = _log_uniform(rng, 0.005, 0.05), rng.uniform(0.6, 2.2)
        omega = int(rng.integers(1, 3)) * Omega / 2 * (1 + rng.uniform(-0.05, 0.05))
        gamma = 0.0 if gamma_zero else _log_uniform(rng, 0.05, 0.8)
        b_crit = float(critical_b(eta, omega, Omega, gamma).b_crit[0])
        if np.isfinite(b_crit):
            return (eta, omega, b_crit * (1 + rng.uniform(-0.02, 0.02)), Omega, gamma)


def _heavy(rng: np.random.Generator) -> tuple[float, ...]:
    return (
        rng.uniform(0.005, 0.02), rng.uniform(0.8, 1.6), rng.uniform(0.5, 0.9),
        rng.uniform(0.8, 1.2), _log_uniform(rng, 0.05, 0.3),
    )  # fmt: skip


@functools.cache
def design() -> dict[str, tuple[tuple[float, ...], ...]]:
    """The drawn points of the eq. (8) classes (module docstring)."""
    rng = np.random.default_rng(DESIGN_SEED)
    return {
        "interior": tuple(_interior(rng) for _ in range(POINTS)),
        "edge": tuple(_edge(rng, k < EDGE_GAMMA_ZERO) for k in range(EDGE_POINTS)),
        "heavy": tuple(_heavy(rng) for _ in range(POINTS)),
    }


def _count(results, references, label: str) -> int:
    """Hits of the intervals on their references, printed with the systematic share."""
    hits = sum(r.ci95[0] <= ref <= r.ci95[1] for r, ref in zip(results, references, strict=True))
    share = np.mean([r.estimate.systematic / max(r.half_width, 1e-300) for r in results])
    print(f"{label}: held the analytic rate in {hits} of {len(results)} (systematic parts "
          f"{share:.0%} of the half-width on average)")  # fmt: skip
    return hits


def _replicate(points, replications: int, **options):
    """Each point ``replications`` times (seeds ``0 ..``) in one batch, and the references."""
    batch = [p for p in points for _ in range(replications)]
    seeds = [s for _ in points for s in range(replications)]
    res = simulate_batch(batch, seed=seeds, **{**RUN, **options})
    refs = [growth_rate(*p).growth_rate for p in points]
    return res, [r for r in refs for _ in range(replications)]


@pytest.mark.parametrize("name", ["interior", "heavy"])
def test_the_intervals_of_a_drawn_class_hold_the_analytic_rate(name):
    paths = 320 if name == "heavy" else 128
    res, refs = _replicate(design()[name], REPLICATIONS, paths=paths)
    hits = _count(res, refs, name)
    assert hits >= band(len(res)), hits


def test_the_intervals_at_the_drawn_edges_hold_the_analytic_rate():
    points = design()["edge"]
    flat, flat_refs = _replicate(points[:EDGE_GAMMA_ZERO], EDGE_REPLICATIONS[0], paths=64)
    noisy, noisy_refs = _replicate(points[EDGE_GAMMA_ZERO:], EDGE_REPLICATIONS[1])
    _count(flat, flat_refs, "edge, gamma = 0")
    hits = _count(flat + noisy, flat_refs + noisy_refs, "edge")
    assert hits >= band(len(flat) + len(noisy)), hits


def test_the_intervals_of_an_example_system_hold_the_hierarchy():
    path = files("sdesim") / "examples" / "systems"
    family = read_family(path / "coupled_oscillators.toml")
    points = read_points(path / "coupled_oscillators_points.csv", family)
    reps = -(-1000 // len(points))  # 205 a point: >= 1000 pooled
    systems = [s for s in points for _ in range(reps)]
    res = simulate_batch(systems, seed=[k for _ in points for k in range(reps)], **RUN)
    refs = [growth_rate(s).growth_rate for s in points]
    hits = _count(res, [r for r in refs for _ in range(reps)], "systems")
    assert hits >= band(len(res)), hits


#: A wrong-sign count above this fails the verdict's test: ``P(X > c) <= 1 %`` for
#: ``X ~ Binomial(1024, 0.05)``, the rate the rule promises at most.
WRONG_MAX = int(stats.binom(1024, 0.05).isf(0.01))
#: An undecided count above this share fails the verdict's power: at rates at least
#: :data:`FAR` half-widths from zero a rule that spends its looks well decides nearly always
#: (undecided ~ 0 for normal estimates); a rule that answered "undecided" a fifth of the time
#: exceeds it with probability > 99.99 %, and a correct one only with probability < 1e-6.
UNDECIDED_MAX = 0.1
#: How far from zero, in half-widths of the first look, the decided class's rates lie.
FAR = 4.0


def test_the_wrong_verdict_bound_has_its_size_and_power():
    b = stats.binom(1024, 0.05)
    assert WRONG_MAX == 68 and b.sf(WRONG_MAX) <= 0.01 < b.sf(WRONG_MAX - 1)
    assert stats.binom(1024, 0.08).sf(WRONG_MAX) >= POWER  # 94.2 %
    assert stats.binom(1024, 0.2).cdf(int(UNDECIDED_MAX * 1024)) < 1e-4


def test_decide_is_right_and_decides_where_the_rate_is_far_from_zero():
    """``decide`` on the interior class's points, 128 replications each (64 -> 256 paths, 3
    looks): the wrong-sign count over all of them is bounded by :data:`WRONG_MAX`; on the
    points whose analytic rate lies :data:`FAR` first-look half-widths or more from zero, the
    undecided share by :data:`UNDECIDED_MAX`. A rule that always said "undecided" passes the
    first bound and fails the second; one that guessed fails the first."""
    res, refs_list = _replicate(
        design()["interior"], REPLICATIONS, paths=64, decide=True, max_paths=256
    )
    refs = np.array(refs_list)
    verdicts = np.array([r.decision["verdict"] for r in res])
    wrong = int(np.sum((verdicts == "stable") & (refs > 0) | (verdicts == "unstable") & (refs < 0)))
    first_half = np.array([r.decision["interval"][1] - r.decision["interval"][0] for r in res]) / 2
    far = np.abs(refs) >= FAR * np.median(first_half)
    undecided = float(np.mean(verdicts[far] == "undecided")) if far.any() else float("nan")
    print(f"decide: {wrong} wrong of {len(res)}; undecided {undecided:.1%} of {far.sum()} far")
    assert wrong <= WRONG_MAX, wrong
    assert far.sum() >= 128 and undecided <= UNDECIDED_MAX, (far.sum(), undecided)


# ------------------------------------------------------------- the precision rule, exactly
# Under normal theory (groups of iid normal slopes, as the cloning groups' are: skewness and
# kurtosis 0 within 0.1 at the heavy-tailed point) the coverage after stopping is a property
# of the rule alone, so it is checked on normal draws through the rule's own functions, 4096
# runs in a second: Stein's interval must hold the mean 95 % of the time at every target, the
# rule on each look's own error (Chow & Robbins) must not (contrary input: 92-93 %).

GROUPS = 4  # the first look's groups (the default layout at 320 paths)
LOOKS = 4  # 4, 8, 16, 32 groups


def _own(x: np.ndarray) -> GrowthRateEstimate:
    """The cloning estimate of groups ``x``: mean, t interval over the groups."""
    k = len(x)
    se = float(x.std(ddof=1) / math.sqrt(k))
    budget = ErrorBudget(stats.t.ppf(0.975, k - 1) * se)
    m = float(x.mean())
    return GrowthRateEstimate(m, (0.0, 0.0), se, "robust", k, (0.0, 1.0), budget).with_budget(
        budget
    )


def _sequential_coverage(ratio: float, stein: bool, runs: int = 4096) -> float:
    """Coverage of a run to the target ``ratio x`` the first look's expected half-width."""
    rng = np.random.default_rng(12)
    q0 = stats.t.ppf(0.975, GROUPS - 1)
    (rule,) = make_rules(1, GROUPS, ratio * q0 / math.sqrt(GROUPS), False, None, None)
    hits = 0
    for _ in range(runs):
        x = rng.standard_normal(GROUPS << (LOOKS - 1))
        first = _own(x[:GROUPS])
        for j in range(LOOKS):
            k = GROUPS << j
            est = precision_estimate(_own(x[:k]), first, k, GROUPS) if stein else _own(x[:k])
            if stop_reason(est, rule, LOOKS) == "target_halfwidth" or j == LOOKS - 1:
                hits += est.ci95[0] <= 0.0 <= est.ci95[1]
                break
    return hits / runs


@pytest.mark.parametrize("ratio", [1.0, 0.6, 0.4])
def test_stein_precision_interval_covers_under_normal_theory(ratio):
    lo = band(4096)  # 3854: false alarm <= 0.5 %, power > 99.99 % against 92.5 %
    assert lo <= 4096 * _sequential_coverage(ratio, stein=True)


def test_own_error_stopping_undercovers_under_normal_theory():
    assert 4096 * _sequential_coverage(0.6, stein=False) < band(4096)
