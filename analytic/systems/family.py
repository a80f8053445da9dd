"""A family of systems over named parameters, and the system file that describes one.

The file format is a contract (the command line and other tools rely on it)::

    name = "damped Mathieu oscillator"
    [parameters]                 # defaults; every command's --set NAME=VALUE overrides one
    Omega = 1.0                  # the phase's frequency (required name)
    gamma = 0.5                  # the phase's noise intensity (required name)
    w1 = 0.5
    eta = 0.005
    b = 0.1
    [system]
    A0 = [["0", "1"], ["-w1**2", "-eta"]]   # n x n; strings are expressions, numbers allowed
    S  = [[1, 0.5], [0.5, 1]]               # optional; identity if absent
    [[system.harmonics]]
    k = 1
    cos = [["0", "0"], ["-w1**2 * b", "0"]] # A_k, optional (zero if absent)
    sin = [["0", "0"], ["0", "0"]]          # B_k, optional (zero if absent)

Those keys and no others: an unknown key is an error naming it (a typo is never ignored).  A
harmonic gives ``cos`` or ``sin`` or both (one alone: the other is zero; neither is an error
naming it), and ``k`` from 1 to :data:`MAX_HARMONIC`.  Entries are numbers or expressions
(:mod:`analytic.systems.expressions`); a number too large for a float, as an entry or a
parameter, is an error naming its key.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from analytic._toml import load_toml
from analytic._validate import ParameterError, check_int, check_real, quoted
from analytic.systems.expressions import CONSTANTS, FUNCTIONS, Expression, parse
from analytic.systems.system import Harmonic, LinearSystem, SystemStack, check_phase

__all__ = ["MAX_HARMONIC", "REQUIRED_PARAMETERS", "SystemFamily", "make_family", "read_family"]

#: The phase's parameters every family names.
REQUIRED_PARAMETERS = ("Omega", "gamma")
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_TOP_KEYS = ("name", "parameters", "system")
_SYSTEM_KEYS = ("A0", "S", "harmonics")
_HARMONIC_KEYS = ("k", "cos", "sin")
#: The highest harmonic order a file may give: k turns k times per phase period, and every
#: solver resolves k Omega (Floquet's steps per period and the range checks' grid of phases
#: grow with k), so an order beyond a thousand is a typo, not a system.
MAX_HARMONIC = 1000

Matrix = tuple[tuple[Expression, ...], ...]


def _evaluate(matrix: Matrix, values: Mapping[str, Any], shape: tuple[int, ...]) -> np.ndarray:
    """A matrix of expressions at ``values`` (arrays of one ``shape``): shape + (n, n)."""
    rows = [[np.broadcast_to(e(values), shape) for e in row] for row in matrix]
    return np.moveaxis(np.array(rows, dtype=float), (0, 1), (-2, -1))


@dataclass(frozen=True)
class SystemFamily:
    """Systems over named parameters: matrices of expressions and default values.

    Attributes
    ----------
    name : str
    defaults : mapping of str to float
        Every parameter's default value, ``Omega`` and ``gamma`` among them.
    A0 : tuple of tuples of Expression, n x n
    harmonics : tuple of (int, Matrix or None, Matrix or None)
        ``(k, A_k, B_k)`` per harmonic (None: a zero matrix, the file did not give it).
    S : Matrix or None
        The quadratic form (None: the identity).
    source : str
        The file it was read from ("" if built in Python).
    """

    name: str
    defaults: Mapping[str, float]
    A0: Matrix
    harmonics: tuple[tuple[int, Matrix | None, Matrix | None], ...] = ()
    S: Matrix | None = None
    source: str = field(default="", compare=False)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """The parameters' names, in the file's order."""
        return tuple(self.defaults)

    @property
    def n(self) -> int:
        return len(self.A0)

    def values(self, **overrides: Any) -> dict[str, float]:
        """The defaults with ``overrides`` applied, each checked to be a known name and a
        finite number."""
        for key in overrides:
            if key not in self.defaults:
                raise ParameterError(
                    f"{key!r} is not a parameter of {self.name!r}: allowed names are "
                    + ", ".join(self.parameter_names)
                )
        out = dict(self.defaults)
        for key, value in overrides.items():
            out[key] = float(check_real(key, value))
        return out

    def system(self, **overrides: float) -> LinearSystem:
        """The system at the defaults with ``overrides`` (``family.system(b=0.2)``)."""
        v = self.values(**overrides)
        n = self.n
        hs = tuple(
            Harmonic(
                k,
                np.zeros((n, n)) if c is None else _evaluate(c, v, ()),
                np.zeros((n, n)) if s is None else _evaluate(s, v, ()),
            )
            for k, c, s in self.harmonics
        )
        S = np.eye(n) if self.S is None else _evaluate(self.S, v, ())
        return LinearSystem(_evaluate(self.A0, v, ()), hs, v["Omega"], v["gamma"], S, self.name, v)

    def stack(self, points: Mapping[str, Any]) -> SystemStack:
        """Many systems at once: ``points`` maps parameter names to arrays of one shape (P,)
        (the others keep their defaults).  S is not evaluated (it does not change a rate)."""
        arrays = {k: np.atleast_1d(np.asarray(v, dtype=float)) for k, v in points.items()}
        shape = np.broadcast_shapes(*(a.shape for a in arrays.values())) if arrays else (1,)
        if len(shape) != 1:
            raise ParameterError("chart points must be one-dimensional arrays")
        self.values(**{key: 0.0 for key in arrays})  # known names only
        v: dict[str, Any] = self.values()
        for key, a in arrays.items():
            v[key] = np.broadcast_to(check_real(key, a), shape)
        K, n = len(self.harmonics), self.n
        cos = np.zeros(shape + (K, n, n))
        sin = np.zeros(shape + (K, n, n))
        for j, (_, c, s) in enumerate(self.harmonics):
            if c is not None:
                cos[:, j] = _evaluate(c, v, shape)
            if s is not None:
                sin[:, j] = _evaluate(s, v, shape)
        big, g = check_phase(np.broadcast_to(v["Omega"], shape), np.broadcast_to(v["gamma"], shape))
        ks = tuple(k for k, _, _ in self.harmonics)
        return SystemStack(_evaluate(self.A0, v, shape), ks, cos, sin, big, g)

    def as_dict(self) -> dict[str, Any]:
        """``name``, ``dimension``, the default ``parameters`` and the harmonics' orders."""
        return {
            "name": self.name,
            "dimension": self.n,
            "parameters": dict(self.defaults),
            "harmonics": [k for k, _, _ in self.harmonics],
        }

    def format(self) -> str:
        params = ", ".join(f"{k} = {v:g}" for k, v in self.defaults.items())
        ks = ", ".join(str(k) for k, _, _ in self.harmonics) or "none"
        src = f" ({self.source})" if self.source else ""
        return f"{self.name}{src}: n = {self.n}, harmonics k = {ks}; defaults {params}"


def _parameters(table: Any) -> dict[str, float]:
    if not isinstance(table, Mapping):
        raise ParameterError("[parameters] must be a table of name = number")
    out: dict[str, float] = {}
    for key, value in table.items():
        if not _NAME.match(key) or key in FUNCTIONS or key in CONSTANTS:
            raise ParameterError(
                f"parameters.{key}: a parameter's name must be an identifier (letters, digits, "
                "_) and not one of " + ", ".join((*FUNCTIONS, *CONSTANTS))
            )
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"parameters.{key} = {value!r}: must be a number")
        out[key] = float(check_real(f"parameters.{key}", value))
    for key in REQUIRED_PARAMETERS:
        if key not in out:
            raise ParameterError(
                f"parameters.{key} is missing: [parameters] must give Omega (the phase's "
                "frequency) and gamma (its noise intensity)"
            )
    return out


def _matrix(key: str, value: Any, names: tuple[str, ...], n: int | None = None) -> Matrix:
    """A square matrix of entries (numbers or expression strings), n x n if given."""
    form = "a square matrix, a list of n rows of n entries"
    if not isinstance(value, Sequence) or isinstance(value, str) or not value:
        raise ParameterError(f"{key} must be {form}")
    size = len(value) if n is None else n
    if len(value) != size:
        raise ParameterError(f"{key} has {len(value)} rows: must be {size} x {size} like system.A0")
    rows = []
    for i, row in enumerate(value):
        if not isinstance(row, Sequence) or isinstance(row, str) or len(row) != size:
            raise ParameterError(f"{key}[{i}] must be a row of {size} entries ({form})")
        rows.append(tuple(parse(f"{key}[{i}][{j}]", e, names) for j, e in enumerate(row)))
    return tuple(rows)


def _unknown(table: Mapping[str, Any], allowed: tuple[str, ...], where: str) -> None:
    for key in table:
        if key not in allowed:
            raise ParameterError(
                f"{where}{key} is not a key of a system file: allowed are "
                + ", ".join(where + k for k in allowed)
            )


def _harmonic(
    where: str, h: Any, names: tuple[str, ...], n: int
) -> tuple[int, Matrix | None, Matrix | None]:
    """One ``[[system.harmonics]]`` table: its order k and its A_k (``cos``) and B_k (``sin``),
    each optional (None: zero) but not both absent."""
    if not isinstance(h, Mapping):
        raise ParameterError(f"{where} must be a table with k and cos (A_k) and/or sin (B_k)")
    _unknown(h, _HARMONIC_KEYS, where + ".")
    if "k" not in h:
        raise ParameterError(f"{where} must give k (an integer >= 1)")
    if "cos" not in h and "sin" not in h:
        raise ParameterError(
            f"{where} (k = {quoted(h['k'])}) gives neither cos (A_k) nor sin (B_k): a harmonic "
            "must give at least one (the other is zero)"
        )
    if isinstance(h["k"], bool):
        raise ParameterError(f"{where}.k = {h['k']!r} is not an integer")
    k = check_int(f"{where}.k", h["k"], lo=1, hi=MAX_HARMONIC)
    cos = _matrix(f"{where}.cos", h["cos"], names, n) if "cos" in h else None
    sin = _matrix(f"{where}.sin", h["sin"], names, n) if "sin" in h else None
    return k, cos, sin


def make_family(
    name: str,
    parameters: Mapping[str, float],
    A0: Sequence[Sequence[Any]],
    harmonics: Sequence[Mapping[str, Any]] = (),
    S: Sequence[Sequence[Any]] | None = None,
    *,
    source: str = "",
) -> SystemFamily:
    """A :class:`SystemFamily` from the file's tables (``harmonics``: mappings with ``k`` and
    ``cos`` or ``sin`` or both, the one left out zero), checked; the defaults must give a
    valid system.

    Examples
    --------
    >>> f = make_family("oscillator", {"Omega": 1.0, "gamma": 0.5, "w": 0.5, "b": 0.1},
    ...                 [["0", "1"], ["-w**2", "-0.005"]], [{"k": 1, "cos": [[0, 0], ["-w**2*b", 0]]}])
    >>> f.parameter_names, float(f.system(b=0.2).harmonics[0].cos[1, 0])
    (('Omega', 'gamma', 'w', 'b'), -0.05)
    """
    params = _parameters(parameters)
    names = tuple(params)
    a0 = _matrix("system.A0", A0, names)
    hs: list[tuple[int, Matrix | None, Matrix | None]] = []
    if not isinstance(harmonics, Sequence) or isinstance(harmonics, str):
        raise ParameterError("system.harmonics must be a list of tables ([[system.harmonics]])")
    for i, h in enumerate(harmonics):
        k, cos, sin = _harmonic(f"system.harmonics[{i}]", h, names, len(a0))
        if k in [kk for kk, _, _ in hs]:
            raise ParameterError(f"system.harmonics[{i}].k = {k} repeats an earlier harmonic's k")
        hs.append((k, cos, sin))
    s = None if S is None else _matrix("system.S", S, names, len(a0))
    family = SystemFamily(str(name), MappingProxyType(params), a0, tuple(hs), s, source)
    family.system()  # the defaults must make a valid system
    return family


def read_family(path: str | Path) -> SystemFamily:
    """Read a system file (the format of the module docstring) into a :class:`SystemFamily`.

    Raises
    ------
    ParameterError
        Naming the file for an unreadable or invalid TOML file, and the key (``system.A0[1][0]``,
        ``parameters.gamma``, ``system.harmonics[0].k``, ...) with its allowed form for
        everything else.
    """
    p = Path(path)
    data = load_toml(p, "system file")
    try:
        _unknown(data, _TOP_KEYS, "")
        system = data.get("system")
        if not isinstance(system, Mapping) or "A0" not in system:
            raise ParameterError("a system file needs a [system] table with A0")
        _unknown(system, _SYSTEM_KEYS, "system.")
        return make_family(
            str(data.get("name", p.stem)),
            data.get("parameters", {}),
            system["A0"],
            system.get("harmonics", []),
            system.get("S"),
            source=str(p),
        )
    except ParameterError as exc:
        raise ParameterError(f"{p.name}: {exc}") from None
