r"""A linear system with a randomly phased parametric term, validated (docs/systems.md).

.. math::
    \dot x = A(\psi)\,x,\qquad A(\psi) = A_0 + \sum_k \left(A_k\cos k\psi + B_k\sin k\psi\right),
    \qquad \psi = \Omega t + \phi + \gamma W(t),

with :math:`x \in \mathbb{R}^n`, integer harmonics :math:`k \ge 1` and the quadratic form
:math:`Q = x^T S x` (S symmetric positive definite) whose mean growth rate is the mean-square
rate.  Eq. (8) is the case n = 2 (:func:`analytic.systems.mathieu.mathieu`).

:class:`SystemStack` is the same data for many points at once (a chart's grid), the form the
solvers compute with; :class:`LinearSystem` is one point, with its name and parameter values.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from analytic._validate import (
    MAX_NOISE_RATIO,
    OMEGA_RANGE,
    ParameterError,
    check_int,
    check_real,
)

__all__ = [
    "MAX_ENTRY_RATIO",
    "MAX_SPEED_RATIO",
    "Harmonic",
    "LinearSystem",
    "SystemStack",
]

#: By the time-rescaling invariance (t -> s t multiplies A0, every A_k and B_k, Omega and
#: gamma^2 by s, and the rate too) stability depends on A / Omega and gamma^2 / Omega only, so
#: the ranges are stated in those (Omega itself in ``OMEGA_RANGE``, gamma^2 / Omega up to
#: ``MAX_NOISE_RATIO``, as for eq. 8).
#:
#: The fastest motion per forcing period, max over psi of the spectral radius of A(psi) over
#: Omega.  Eq. (8)'s own ranges (omega / Omega <= 1e3, b <= 100, eta / Omega <= 1e3) reach about
#: 1.05e4 at their corner; Floquet takes 400 RK4 steps per unit of it a period (8e6 at the
#: limit, minutes), and the hierarchy needs Fourier orders of its size to resolve such motion.
MAX_SPEED_RATIO = 2e4
#: The largest matrix entry over Omega: eq. (8)'s corner (omega^2 b / Omega at omega / Omega =
#: 1e3, Omega = 1e4, b = 100) is 1e12; up to 1e15 no product the solvers form (entries times
#: steps, moment degrees, Fourier orders) leaves float64's range.
MAX_ENTRY_RATIO = 1e15
#: S is taken as symmetric when |S - S^T| <= this times max|S| (then symmetrised exactly):
#: a few rounding errors of a matrix typed with decimals, nothing a modelling error could be.
SYMMETRY_RTOL = 1e-12


def check_matrix(name: str, value: Any, n: int | None = None) -> np.ndarray:
    """A finite real square matrix (n x n when ``n`` is given), as a read-only float array."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} is not a matrix of real numbers") from None
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] < 1:
        raise ParameterError(f"{name} has shape {arr.shape}: must be a square n x n matrix")
    if n is not None and arr.shape[0] != n:
        raise ParameterError(
            f"{name} is {arr.shape[0]} x {arr.shape[0]}: must be {n} x {n} like system.A0"
        )
    if not np.all(np.isfinite(arr)):
        i, j = np.argwhere(~np.isfinite(arr))[0]
        raise ParameterError(f"{name}[{i}][{j}] = {float(arr[i, j])}: entries must be finite")
    arr.setflags(write=False)
    return arr


def check_spd(name: str, value: np.ndarray) -> np.ndarray:
    """Symmetric (to ``SYMMETRY_RTOL``) and positive definite (a Cholesky factor exists)."""
    scale = float(np.max(np.abs(value)))
    if np.max(np.abs(value - value.T)) > SYMMETRY_RTOL * scale:
        i, j = np.unravel_index(np.argmax(np.abs(value - value.T)), value.shape)
        raise ParameterError(
            f"{name} is not symmetric ({name}[{i}][{j}] = {value[i, j]:g} but "
            f"{name}[{j}][{i}] = {value[j, i]:g}): Q = x^T S x needs S symmetric positive definite"
        )
    sym = 0.5 * (value + value.T)
    try:
        np.linalg.cholesky(sym)
    except np.linalg.LinAlgError:
        low = float(np.min(np.linalg.eigvalsh(sym)))
        raise ParameterError(
            f"{name} is not positive definite (least eigenvalue {low:g}): Q = x^T S x needs S "
            "symmetric positive definite"
        ) from None
    sym.setflags(write=False)
    return np.asarray(sym)


def check_phase(Omega: Any, gamma: Any) -> tuple[np.ndarray, np.ndarray]:
    """Omega in ``OMEGA_RANGE`` and 0 <= gamma^2 / Omega <= ``MAX_NOISE_RATIO`` (arrays too)."""
    big = check_real("Omega", Omega, lo=OMEGA_RANGE[0], hi=OMEGA_RANGE[1])
    g = check_real("gamma", gamma, lo=0.0)
    ratio = g**2 / big
    if np.any(ratio > MAX_NOISE_RATIO):
        k = int(np.argmax(ratio))
        raise ParameterError(
            f"gamma = {float(np.ravel(g)[k]):g} is outside the allowed range for Omega = "
            f"{float(np.ravel(big)[k]):g}: gamma^2 / Omega must be in [0, {MAX_NOISE_RATIO:g}]"
        )
    return big, g


@dataclass(frozen=True, eq=False)
class Harmonic:
    """One harmonic of the parametric term: :math:`A_k \\cos k\\psi + B_k \\sin k\\psi`.

    Attributes
    ----------
    k : int
        The harmonic's order, >= 1 (it turns at k Omega).
    cos : ndarray, shape (n, n)
        A_k.
    sin : ndarray, shape (n, n)
        B_k (zeros when not given).
    """

    k: int
    cos: np.ndarray
    sin: np.ndarray = None  # type: ignore[assignment]

    def __post_init__(self) -> None:
        k = check_int("harmonic.k", self.k, lo=1)
        cos = check_matrix(f"harmonic(k={k}).cos", self.cos)
        sin = np.zeros_like(cos) if self.sin is None else self.sin
        sin = check_matrix(f"harmonic(k={k}).sin", sin, cos.shape[0])
        object.__setattr__(self, "k", k)
        object.__setattr__(self, "cos", cos)
        object.__setattr__(self, "sin", sin)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Harmonic):
            return NotImplemented
        return (
            self.k == other.k
            and np.array_equal(self.cos, other.cos)
            and np.array_equal(self.sin, other.sin)
        )

    __hash__ = None  # type: ignore[assignment]


@dataclass(frozen=True)
class SystemStack:
    """Many systems of one shape at once (P points, n states, K harmonics), checked.

    Attributes
    ----------
    A0 : ndarray, shape (P, n, n)
    ks : tuple of int, length K
        The harmonics' orders, distinct, >= 1.
    cos, sin : ndarray, shape (P, K, n, n)
        A_k and B_k.
    Omega, gamma : ndarray, shape (P,)
        The phase's frequency [rad/s] and noise intensity [1/sqrt(s)].
    """

    A0: np.ndarray
    ks: tuple[int, ...]
    cos: np.ndarray
    sin: np.ndarray
    Omega: np.ndarray
    gamma: np.ndarray

    def __post_init__(self) -> None:
        P, n = self.A0.shape[0], self.A0.shape[-1]
        if self.cos.shape != (P, len(self.ks), n, n) or self.sin.shape != self.cos.shape:
            raise ParameterError("the harmonics' matrices must match system.A0's shape")
        big, g = check_phase(self.Omega, self.gamma)
        object.__setattr__(self, "Omega", np.broadcast_to(big, (P,)).astype(float))
        object.__setattr__(self, "gamma", np.broadcast_to(g, (P,)).astype(float))
        _check_scales(self)

    @property
    def n(self) -> int:
        return int(self.A0.shape[-1])

    @property
    def size(self) -> int:
        """P, the number of systems."""
        return int(self.A0.shape[0])

    def take(self, sel: slice) -> SystemStack:
        """The systems ``sel`` of the stack (for work in blocks)."""
        return SystemStack(
            self.A0[sel], self.ks, self.cos[sel], self.sin[sel], self.Omega[sel], self.gamma[sel]
        )

    def matrix(self, psi: Any) -> np.ndarray:
        """A(psi) of every system at the same G phases, psi of shape (G,): (P, G, n, n)."""
        psi = np.asarray(psi, dtype=float)[:, None, None]
        out = np.repeat(self.A0[:, None], psi.shape[0], axis=1)
        for j, k in enumerate(self.ks):
            out += np.cos(k * psi) * self.cos[:, j, None] + np.sin(k * psi) * self.sin[:, j, None]
        return out


def _check_scales(stack: SystemStack) -> None:
    """The ranges ``MAX_ENTRY_RATIO`` and ``MAX_SPEED_RATIO`` of A / Omega (see there)."""
    big = stack.Omega
    entries = np.max(np.abs(stack.A0), axis=(-2, -1))
    if stack.ks:
        entries = np.maximum(entries, np.max(np.abs(stack.cos), axis=(-3, -2, -1)))
        entries = np.maximum(entries, np.max(np.abs(stack.sin), axis=(-3, -2, -1)))
    with np.errstate(over="ignore"):
        ratio = entries / big
    if np.any(ratio > MAX_ENTRY_RATIO):
        k = int(np.argmax(ratio))
        raise ParameterError(
            f"system matrices' largest entry {entries[k]:g} is outside the allowed range for "
            f"Omega = {big[k]:g}: max |entry| / Omega must be <= {MAX_ENTRY_RATIO:g}"
        )
    kmax = max(stack.ks, default=0)
    psi = np.linspace(0.0, 2 * np.pi, 8 * kmax + 1, endpoint=False)
    A = stack.matrix(psi)
    speed = np.max(np.abs(np.linalg.eigvals(A)), axis=(-2, -1)) / big
    if np.any(speed > MAX_SPEED_RATIO):
        k = int(np.argmax(speed))
        raise ParameterError(
            f"system is too fast for Omega = {big[k]:g}: max over psi of the spectral radius "
            f"of A(psi), over Omega, is {speed[k]:g} and must be <= {MAX_SPEED_RATIO:g} "
            "(rescale time or raise Omega)"
        )


def _freeze_parameters(values: Mapping[str, Any]) -> Mapping[str, float]:
    out = {}
    for key, v in values.items():
        if not isinstance(key, str):
            raise ParameterError(f"system.parameters has a key {key!r} that is not a name")
        out[key] = float(check_real(f"system.parameters[{key!r}]", v))
    return MappingProxyType(out)


@dataclass(frozen=True, eq=False)
class LinearSystem:
    r"""One linear system :math:`\dot x = [A_0 + \sum_k (A_k\cos k\psi + B_k\sin k\psi)]\,x`,
    :math:`\psi = \Omega t + \phi + \gamma W(t)`, with :math:`Q = x^T S x`.

    Attributes
    ----------
    A0 : ndarray, shape (n, n)
        The mean matrix [1/s].
    harmonics : tuple of Harmonic
        The parametric term, distinct k (may be empty).
    Omega : float
        The phase's mean frequency [rad/s], in ``OMEGA_RANGE``.
    gamma : float
        The phase's noise intensity [1/sqrt(s)], >= 0.
    S : ndarray, shape (n, n)
        The quadratic form of Q, symmetric positive definite (default the identity).  It does
        not change the growth rate (every norm grows alike); it sets the Monte Carlo's
        renormalisation.
    name : str
    parameters : mapping of str to float
        The named values the system was built from (a family's, or eq. 8's); reported by
        :meth:`as_dict`.

    Raises
    ------
    ParameterError
        Naming the entry (``system.A0``, ``system.harmonics[1].cos``, ``system.S``,
        ``Omega``, ...) for matrices that are not square, of different sizes or not finite, a
        harmonic order that is not an integer >= 1 or is repeated, S not symmetric positive
        definite, and Omega, gamma or the matrices outside the ranges above.

    Examples
    --------
    >>> s = LinearSystem([[0, 1], [-0.25, -0.005]], (Harmonic(1, [[0, 0], [-0.025, 0]]),),
    ...                  Omega=1.0, gamma=0.5)
    >>> s.n, float(s.matrix(0.0)[1, 0])
    (2, -0.275)
    """

    A0: np.ndarray
    harmonics: tuple[Harmonic, ...]
    Omega: float
    gamma: float
    S: np.ndarray = None  # type: ignore[assignment]
    name: str = "system"
    parameters: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        A0 = check_matrix("system.A0", self.A0)
        n = A0.shape[0]
        hs = tuple(self.harmonics)
        seen: dict[int, int] = {}
        for i, h in enumerate(hs):
            if not isinstance(h, Harmonic):
                raise ParameterError(f"system.harmonics[{i}] is not a Harmonic(k, cos, sin)")
            check_matrix(f"system.harmonics[{i}].cos", h.cos, n)
            check_matrix(f"system.harmonics[{i}].sin", h.sin, n)
            if h.k in seen:
                raise ParameterError(
                    f"system.harmonics[{i}].k = {h.k} repeats system.harmonics[{seen[h.k]}].k: "
                    "each harmonic order k may appear once"
                )
            seen[h.k] = i
        S = np.eye(n) if self.S is None else self.S
        S = check_spd("system.S", check_matrix("system.S", S, n))
        big, g = check_phase(self.Omega, self.gamma)
        if np.ndim(big) or np.ndim(g):
            raise ParameterError("Omega and gamma of one system must be numbers")
        for key, value in (("A0", A0), ("harmonics", hs), ("S", S), ("name", str(self.name))):
            object.__setattr__(self, key, value)
        object.__setattr__(self, "Omega", float(big))
        object.__setattr__(self, "gamma", float(g))
        object.__setattr__(self, "parameters", _freeze_parameters(self.parameters))
        self.stack()  # the ranges of A / Omega

    @property
    def n(self) -> int:
        """The state's dimension."""
        return int(self.A0.shape[0])

    @property
    def ks(self) -> tuple[int, ...]:
        """The harmonics' orders."""
        return tuple(h.k for h in self.harmonics)

    def stack(self) -> SystemStack:
        """This system as a :class:`SystemStack` of one point."""
        n, K = self.n, len(self.harmonics)
        cos = np.array([h.cos for h in self.harmonics]).reshape(1, K, n, n)
        sin = np.array([h.sin for h in self.harmonics]).reshape(1, K, n, n)
        return SystemStack(
            self.A0[None], self.ks, cos, sin, np.array([self.Omega]), np.array([self.gamma])
        )

    def matrix(self, psi: Any) -> np.ndarray:
        """A(psi), shape ``np.shape(psi) + (n, n)``."""
        psi = np.asarray(psi, dtype=float)
        out = np.broadcast_to(self.A0, psi.shape + (self.n, self.n)).copy()
        for h in self.harmonics:
            out += np.cos(h.k * psi)[..., None, None] * h.cos
            out += np.sin(h.k * psi)[..., None, None] * h.sin
        return out

    def with_values(self, **changes: Any) -> LinearSystem:
        """A copy with some fields replaced (``Omega=2.0``, ``A0=...``), validated again.

        ``parameters`` follows Omega and gamma; a new matrix (A0, harmonics or S) given without
        new ``parameters`` leaves only Omega and gamma there, since the old values no longer
        describe it.
        """
        unknown = set(changes) - {"A0", "harmonics", "Omega", "gamma", "S", "name", "parameters"}
        if unknown:
            raise ParameterError(
                f"{sorted(unknown)[0]} is not a field of LinearSystem: A0, harmonics, Omega, "
                "gamma, S, name, parameters"
            )
        params = dict(self.parameters)
        if {"A0", "harmonics", "S"} & set(changes):
            params = {k: v for k, v in params.items() if k in ("Omega", "gamma")}
        for key in ("Omega", "gamma"):
            if key in changes and key in params:
                params[key] = changes[key]
        changes.setdefault("parameters", params)
        return replace(self, **changes)

    def as_dict(self) -> dict[str, Any]:
        """``name``, ``dimension`` and the ``parameters`` used (Omega and gamma always)."""
        params = {**self.parameters, "Omega": self.Omega, "gamma": self.gamma}
        return {"name": self.name, "dimension": self.n, "parameters": params}

    def format(self) -> str:
        """The system in words: name, size, harmonics and parameter values."""
        params = ", ".join(f"{k} = {v:g}" for k, v in self.as_dict()["parameters"].items())
        ks = ", ".join(str(k) for k in self.ks) or "none"
        return f"{self.name}: n = {self.n}, harmonics k = {ks}; {params}"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, LinearSystem):
            return NotImplemented
        return (
            np.array_equal(self.A0, other.A0)
            and self.harmonics == other.harmonics
            and np.array_equal(self.S, other.S)
            and (self.Omega, self.gamma, self.name) == (other.Omega, other.gamma, other.name)
            and dict(self.parameters) == dict(other.parameters)
        )

    __hash__ = None  # type: ignore[assignment]
