"""The inputs of a bridge's fragility curves (docs/bridge.md, fragility): random crowds of
walkers, the comfort limits with their sources, and the exact binomial interval.  The paths
themselves run on the Monte Carlo engine (:mod:`sdesim.bridge.fragility`).

A crowd of N walkers is drawn walker by walker:

* position x_i uniform on the span, phi_i = phi(x_i) on the mode's shape (a sine);
* body mass m_i, lateral gait frequency f_i and pendulum length L_i from the ``[walkers]``
  laws (normal, each with its source; :mod:`analytic.bridge.macdonald`);
* the walker's damping c_i [N s/m] at the antinode: -k (Arup, ``k`` the file's, with an
  optional spread ``[fragility] pedestrian_k_sd_n_s_m``) or Macdonald's c_p(f_N) with its
  added mass m_p(f_N) for this walker's gait (``walker_model = "macdonald"``), f_N the crowd's
  mode frequency, solved for crowd by crowd;
* its synchrony law (Strogatz et al. 2005): natural frequency Omega_i, lateral force
  G_i = G m_i / <m> and phase coupling C; the walker sees the deck's amplitude phi_i A and
  pushes the mode with phi_i G_i sin(Theta_i).

The synchrony terms are scaled by 1 / sqrt(p) (p = <phi^2> = 1/2): Strogatz et al.'s G and C
are modal values fitted with every walker at the modal amplitude, and with the scaling the
crowd's mean gain sum_i phi_i^2 G_i C / p is theirs, so the incoherent crowd's closed form
(eq. S1 of :mod:`analytic.bridge.models`) is unchanged while its walkers still sit at random
places.  One standard normal draw gives a walker both its gait f_i and its synchrony
frequency Omega_i (a faster walker is faster in both laws, each keeping its own mean and
spread).  The modal equation of one crowd is

    M_N q'' + (B + sum_i c_i phi_i^2) q' + K q = sum_i (phi_i / sqrt p) G_i sin(Theta_i),
    dTheta_i = [Omega_i + C (phi_i / sqrt p) A sin(Psi - Theta_i + alpha)] dt + gamma dW_i,

M_N = M + sum_i m_p,i phi_i^2, and its critical crowd is eq. (S2) of
:mod:`analytic.bridge.models` (``synchrony_damped``).

The walkers' damping law is the model's (:func:`fragility_model`): the forcing is always the
synchrony model's phase-locking walkers (no other model has a forcing), and each model of
:data:`analytic.bridge.models.MODELS` names the damping they carry beside it.  The
epistemic band redraws the curves over :func:`input_samples`, the estimated inputs drawn
over the sensitivity study's ranges (:func:`analytic.bridge.sensitivity.input_ranges`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from analytic._validate import ParameterError, check_int, check_positive, check_real
from analytic.bridge.comfort import COMFORT_CLASSES
from analytic.bridge.macdonald_crowd import crowd_coefficients
from analytic.bridge.models import model_bridge
from analytic.bridge.reader import BridgeFile, bridge_file_from_dict
from analytic.bridge.run_inputs import SynchronyLaw
from analytic.bridge.site import Bridge
from analytic.bridge.sources import SourceLog, Table, source_texts

__all__ = [
    "COMFORT_SOURCE",
    "CROWDS",
    "Crowds",
    "FragilityInputs",
    "MODEL_LAWS",
    "NOT_SAMPLED",
    "comfort_limits",
    "clopper_pearson",
    "draw_crowds",
    "input_samples",
    "fragility_model",
    "read_fragility",
]

#: Where the comfort classes' limits come from (analytic.bridge.comfort).
COMFORT_SOURCE = (
    "UNSOURCED: Setra (2006) and HiVoSS (2008) lateral comfort classes as these guides are "
    "quoted (docs/bridge.md); the primary documents were not read"
)
#: Random crowds per crowd size: 256 gives a 95 % interval no wider than +-6 % at any
#: probability (Clopper-Pearson at p = 1/2), and +-1.4 % where none of them exceeds a limit.
CROWDS = 256
#: The run's length [s]: the peak is taken over it.  Fifteen decay times of the bare north
#: span (2 M / B = 20 s), about the time a crowd takes to cross a 300 m bridge at 1.3 m/s.
T_END_S = 300.0
#: Strogatz et al.'s phase coupling, fitted to the Millennium Bridge's north span; the default
#: where a file has no [synchrony] table (and so UNSOURCED for any other bridge).
C_DEFAULT = 16.0
#: The walkers' damping law each model's fragility runs carry beside the synchrony forcing.
MODEL_LAWS = {
    "arup": "Arup's constant k",
    "combined": "Arup's constant k",
    "synchrony_damped": "Arup's constant k",
    "macdonald": "Macdonald's law with the file's kappa",
    "macdonald_relative": "Macdonald's law, relative velocity (kappa = 0)",
    "macdonald_absolute": "Macdonald's law, absolute velocity (kappa = 1)",
    "synchrony": "no walkers' damping",
}
#: Estimated inputs the epistemic band does not draw: the file's crowd is the curves' own
#: variable N, not an input of them.
NOT_SAMPLED = ("crowd.pedestrians",)


def fragility_model(
    b: Bridge, inputs: FragilityInputs, model: str
) -> tuple[Bridge, FragilityInputs]:
    """The mode ``b`` with the walkers' damping law of ``model``
    (:func:`analytic.bridge.models.model_bridge`) and the fragility inputs to match: the
    synchrony model alone has no walkers' damping, so no spread of k either.  Its closed form
    is eq. (S2) on the returned mode's ``crowd_mode()``."""
    out = model_bridge(b, model)
    return out, replace(inputs, k_sd_n_s_m=0.0) if model == "synchrony" else inputs


def comfort_limits() -> tuple[tuple[str, float, str], ...]:
    """The comfort classes' upper limits [m/s^2] with their source: P(peak > limit) is the
    probability of a worse class (the last class has none)."""
    return tuple(
        (c.name, c.upper, COMFORT_SOURCE) for c in COMFORT_CLASSES if math.isfinite(c.upper)
    )


def clopper_pearson(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """The exact binomial (Clopper-Pearson) interval of a probability seen ``k`` times in ``n``
    trials: the Beta quantiles that cover it at least ``confidence`` of the time.

    Examples
    --------
    >>> lo, hi = clopper_pearson(0, 256)
    >>> lo, round(hi, 4)  # (1 - 0.975 ** (1 / 256))
    (0.0, 0.0143)
    """
    from scipy import stats

    n = check_int("n", n, lo=1)
    k = check_int("k", k, lo=0, hi=n)
    tail = (1.0 - float(check_real("confidence", confidence, lo=0.0, hi=1.0, lo_open=True))) / 2
    lo = 0.0 if k == 0 else float(stats.beta.ppf(tail, k, n - k + 1))
    hi = 1.0 if k == n else float(stats.beta.ppf(1.0 - tail, k + 1, n - k))
    return lo, hi


@dataclass(frozen=True)
class FragilityInputs(SynchronyLaw):
    """The ``[fragility]`` table and the synchrony law the fragility runs use.

    The :class:`~analytic.bridge.run_inputs.SynchronyLaw` (``mean_rad_s`` None: centred on the mode)
    is the ``[synchrony]`` table's where the file has one.  ``pedestrians`` None: the default
    grid (:func:`sdesim.bridge.fragility.default_grid`); ``k_sd_n_s_m`` the spread of Arup's k
    between walkers.  ``sources`` the source of each input this adds to the file's.
    """

    pedestrians: tuple[int, ...] | None
    crowds: int
    t_end_s: float
    dt_s: float
    seed: int
    k_sd_n_s_m: float
    sources: dict[str, str] = field(default_factory=dict)


def _grid(value: Any) -> tuple[int, ...] | None:
    if value is None:
        return None
    crowd = tuple(check_int("fragility.pedestrians", v, lo=1) for v in np.atleast_1d(value))
    if list(crowd) != sorted(set(crowd)):
        raise ParameterError("fragility.pedestrians must rise strictly")
    return crowd


def _synchrony_law(bf: BridgeFile, b: Bridge, t: Table) -> dict[str, Any]:
    """The synchrony law: the file's ``[synchrony]`` table, else defaults logged as such."""
    s = bf.synchrony
    if s is not None:
        return s.law_as_dict()
    w = b.walkers
    G = b.model.alpha * w.mass_kg.mean * b.model.g
    alpha = t.get("alpha_rad", math.pi / 2, "Strogatz et al. 2005's phase lag pi/2")
    gamma = t.get("gamma", 0.0, "no phase noise, as the published model")
    return dict(
        G_n=float(
            check_positive(
                "fragility.G_n", t.get("G_n", G, "crowd.alpha x the walkers' mean mass x g")
            )
        ),
        C_per_m_s=float(
            check_positive(
                "fragility.C_per_m_s",
                t.get(
                    "C_per_m_s", C_DEFAULT, "Strogatz et al. 2005's C for the Millennium north span"
                ),
            )
        ),
        alpha_rad=float(check_real("fragility.alpha_rad", alpha, lo=-math.pi, hi=math.pi)),
        sigma_rad_s=2 * math.pi * w.gait_frequency_hz.sd,
        mean_rad_s=2 * math.pi * w.gait_frequency_hz.mean,
        gamma=float(check_positive("fragility.gamma", gamma, allow_zero=True)),
    )


def read_fragility(bf: BridgeFile, mode: str | None = None) -> FragilityInputs:
    """The fragility inputs of a bridge file for mode ``mode`` (None: the first): its
    ``[fragility]`` table (settings ``pedestrians``, ``crowds``, ``t_end_s``, ``dt_s``,
    ``seed``; inputs ``pedestrian_k_sd_n_s_m`` and, without a ``[synchrony]`` table, ``G_n``,
    ``C_per_m_s``, ``alpha_rad``, ``gamma``), each input logged with its source."""
    b = bf.mode(mode)
    if b.shape is None:
        i = bf.mode_names.index(b.mode)
        raise ParameterError(
            f"modes[{i}].shape is needed for fragility curves: walkers are placed on phi(x)"
        )
    log = SourceLog(source_texts(bf.data))
    t = Table(bf.data.get("fragility", {}), "fragility", log)
    law = _synchrony_law(bf, b, t)
    k_sd = float(
        check_positive(
            "fragility.pedestrian_k_sd_n_s_m",
            t.get("pedestrian_k_sd_n_s_m", 0.0, "every walker the file's k"),
            allow_zero=True,
        )
    )
    position = t.get("position", "uniform", "walkers spread evenly over the span")
    if position != "uniform":
        raise ParameterError(f"fragility.position = {position!r} is not allowed: must be 'uniform'")
    return FragilityInputs(
        pedestrians=_grid(t.setting("pedestrians")),
        crowds=check_int("fragility.crowds", t.setting("crowds", CROWDS), lo=2, hi=1_000_000),
        t_end_s=float(check_positive("fragility.t_end_s", t.setting("t_end_s", T_END_S))),
        dt_s=float(check_positive("fragility.dt_s", t.setting("dt_s", 0.02))),
        seed=check_int("fragility.seed", t.setting("seed", 0), lo=0),
        k_sd_n_s_m=k_sd,
        sources=log.sources(),
        **law,
    )


@dataclass(frozen=True)
class Crowds:
    """``crowds`` random crowds of ``n`` walkers (arrays of shape ``(crowds, n)``; per crowd,
    shape ``(crowds,)``), as the modal equation of the module docstring takes them.

    Attributes
    ----------
    force_n : the coefficient of sin(Theta_i) in the mode's force, phi_i G_i / sqrt(p) [N].
    coupling_per_m_s : C phi_i / sqrt(p) [1/(m s)].
    natural_rad_s : Omega_i [rad/s].
    phase0 : Theta_i at t = 0, uniform [rad].
    mass_kg, damping_n_s_m, stiffness_n_m, omega_rad_s : per crowd, M_N, B + sum c_i phi_i^2,
        K (one for all, or one a crowd) and sqrt(K / M_N).
    phi, walker_damping_n_s_m, gait_hz : phi_i, c_i and f_i (for the record and the tests).
    """

    force_n: np.ndarray
    coupling_per_m_s: np.ndarray
    natural_rad_s: np.ndarray
    phase0: np.ndarray
    mass_kg: np.ndarray
    damping_n_s_m: np.ndarray
    stiffness_n_m: float | np.ndarray
    omega_rad_s: np.ndarray
    phi: np.ndarray
    walker_damping_n_s_m: np.ndarray
    gait_hz: np.ndarray


def draw_crowds(
    b: Bridge, inputs: FragilityInputs, pedestrians: int, rng: np.random.Generator
) -> Crowds:
    """``inputs.crowds`` random crowds of ``pedestrians`` walkers on mode ``b`` (module
    docstring), drawn from ``rng``."""
    n, k = check_int("pedestrians", pedestrians, lo=1), inputs.crowds
    pop, p = b.walkers, b.participation
    phi = np.sin(np.pi * rng.uniform(size=(k, n)))
    z = rng.standard_normal((k, n))  # the walker's pace, shared by both laws
    m = pop.mass_kg.mean + pop.mass_kg.sd * rng.standard_normal((k, n))
    fw = pop.gait_frequency_hz.mean + pop.gait_frequency_hz.sd * z
    L = pop.pendulum_length_m.mean + pop.pendulum_length_m.sd * rng.standard_normal((k, n))
    theta0 = rng.uniform(0.0, 2 * np.pi, size=(k, n))
    M, w0 = b.modal_mass_kg, b.model.omega
    if b.walker_model == "macdonald":
        f0 = w0 / (2 * np.pi)
        c, mp, f = crowd_coefficients(f0, M, phi**2, m, L, fw, pop.absolute_share, pop.g_m_s2)
    else:
        c = -(b.pedestrian_k + inputs.k_sd_n_s_m * rng.standard_normal((k, n)))
        mp, f = np.zeros((k, n)), np.full(k, w0 / (2 * np.pi))
    mass = M + np.sum(mp * phi**2, axis=1)
    scale = phi / math.sqrt(p)
    centre = w0 if inputs.mean_rad_s is None else inputs.mean_rad_s
    return Crowds(
        force_n=scale * inputs.G_n * m / pop.mass_kg.mean,
        coupling_per_m_s=inputs.C_per_m_s * scale,
        natural_rad_s=centre + inputs.sigma_rad_s * z,
        phase0=theta0,
        mass_kg=mass,
        damping_n_s_m=2 * b.damping_ratio * w0 * M + np.sum(c * phi**2, axis=1),
        stiffness_n_m=M * w0 * w0,
        omega_rad_s=2 * np.pi * f,
        phi=phi,
        walker_damping_n_s_m=c,
        gait_hz=fw,
    )


def input_samples(
    bf: BridgeFile, mode: str | None, samples: int, seed: int
) -> tuple[tuple[str, ...], np.ndarray, list[BridgeFile]]:
    """``samples`` Latin-hypercube draws of mode ``mode``'s estimated inputs, each uniform over
    its sensitivity range (:func:`analytic.bridge.sensitivity.input_ranges`: the file's
    ``[sensitivity]``, a documented default, or +-30 %), the file read again at each: the
    keys drawn, the values (shape ``(samples, keys)``) and the files.  Inputs without a
    numeric range, and :data:`NOT_SAMPLED`, keep their value."""
    from scipy.stats import qmc

    from analytic.bridge.sensitivity import input_ranges, with_value

    ranges = [
        r
        for r in input_ranges(bf, mode)
        if r.numeric and r.high > r.low and r.key not in NOT_SAMPLED
    ]
    keys = tuple(r.key for r in ranges)
    u = qmc.LatinHypercube(d=max(len(ranges), 1), seed=np.random.default_rng([seed, 0xE9]))
    draws = u.random(check_int("samples", samples, lo=1))[:, : len(ranges)]
    lo, hi = (np.array([getattr(r, e) for r in ranges], float) for e in ("low", "high"))
    values = lo + (hi - lo) * draws
    files = []
    for row in values:
        data = bf.data
        for key, v in zip(keys, row, strict=True):
            data = with_value(data, key, float(v))
        files.append(bridge_file_from_dict(data, bf.name, bf.path))
    return keys, values.reshape(len(files), len(keys)), files
