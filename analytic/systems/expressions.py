"""Arithmetic expressions in named parameters, for the matrix entries of a system file.

An entry such as ``"-w1**2 * b"`` is parsed with :func:`ast.parse` in ``"eval"`` mode and
walked with an allow-list: numbers, the parameters' names, ``pi``, ``+ - * / **``, unary minus
and plus, and the one-argument functions ``sqrt``, ``sin``, ``cos``, ``exp``.  Everything else
(attribute access, subscripts, other calls, keyword arguments, lambdas, comprehensions, strings,
comparisons, ...) is refused before anything is evaluated.  Python's ``eval`` is never called.

Evaluation is in float64 numpy arithmetic under ``np.errstate(all="raise")``, so an overflow
(``10**10**10``), a division by zero or the square root of a negative number is a clean
:class:`~analytic.ParameterError` naming the entry, not an ``inf``, a NaN or a hang; integer
literals are read as floats first, so no big-integer power is ever computed (an integer too
large for a float, a 401-digit number, is refused as such, naming the entry).  Inputs may be
arrays (one value per chart point): the result then has their broadcast shape.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from analytic._validate import ParameterError, fits_float, quoted

__all__ = ["ALLOWED_FORM", "FUNCTIONS", "MAX_DEPTH", "MAX_LENGTH", "Expression", "parse"]

#: The longest entry accepted [characters]: a matrix entry is a formula, not a program.
MAX_LENGTH = 400
#: The deepest expression tree accepted: far beyond any physical formula, far below Python's
#: recursion limit (the walker recurses once per level).
MAX_DEPTH = 40

FUNCTIONS: dict[str, Callable[[Any], Any]] = {
    "sqrt": np.sqrt,
    "sin": np.sin,
    "cos": np.cos,
    "exp": np.exp,
}
CONSTANTS = {"pi": math.pi}
_BINARY: dict[type, Callable[[Any, Any], Any]] = {
    ast.Add: np.add,
    ast.Sub: np.subtract,
    ast.Mult: np.multiply,
    ast.Div: np.divide,
    ast.Pow: np.power,
}
_UNARY: dict[type, Callable[[Any], Any]] = {ast.USub: np.negative, ast.UAdd: np.positive}
_SYMBOLS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}

#: What an entry may be, for error messages.
ALLOWED_FORM = (
    "a number or an arithmetic expression in the parameters (+ - * / **, parentheses, "
    "unary minus, sqrt(), sin(), cos(), exp(), pi)"
)


def _fail(key: str, text: str, problem: str, names: tuple[str, ...]) -> ParameterError:
    shown = text if len(text) <= 60 else text[:57] + "..."
    params = ", ".join(names) if names else "none"
    return ParameterError(
        f"{key} = {shown!r}: {problem}; allowed: {ALLOWED_FORM}; parameters: {params}"
    )


def _check(
    node: ast.AST, depth: int, names: frozenset[str], err: Callable[[str], Exception]
) -> None:
    """Refuse any node outside the allow-list (recursively), before anything is evaluated."""
    if depth > MAX_DEPTH:
        raise err(f"nested deeper than {MAX_DEPTH} levels")
    if isinstance(node, ast.Constant):
        v = node.value
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise err(f"the constant {v!r} is not a real number")
        if not fits_float(v):
            raise err(f"the constant {quoted(v)} is too large for a float")
        return
    if isinstance(node, ast.Name):
        if node.id not in names and node.id not in CONSTANTS:
            raise err(f"{node.id!r} is not a parameter")
        return
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        _check(node.left, depth + 1, names, err)
        _check(node.right, depth + 1, names, err)
        return
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        _check(node.operand, depth + 1, names, err)
        return
    if isinstance(node, ast.Call):
        fn = node.func.id if isinstance(node.func, ast.Name) else None
        if fn not in FUNCTIONS:
            raise err("calls other than sqrt(), sin(), cos(), exp() are not allowed")
        if node.keywords or len(node.args) != 1 or isinstance(node.args[0], ast.Starred):
            raise err(f"{fn}() takes exactly one positional argument")
        _check(node.args[0], depth + 1, names, err)
        return
    what = type(node).__name__
    if isinstance(node, ast.BinOp):
        what = f"the operator {type(node.op).__name__}"
    raise err(f"{what} is not allowed")


def _evaluate(node: ast.AST, values: Mapping[str, Any]) -> Any:
    """The value of an allow-listed tree (see :func:`_check`) in float64 arithmetic."""
    if isinstance(node, ast.Constant):
        assert isinstance(node.value, (int, float))  # _check allowed nothing else
        return np.float64(node.value)
    if isinstance(node, ast.Name):
        return CONSTANTS[node.id] if node.id in CONSTANTS else values[node.id]
    if isinstance(node, ast.BinOp):
        return _BINARY[type(node.op)](_evaluate(node.left, values), _evaluate(node.right, values))
    if isinstance(node, ast.UnaryOp):
        return _UNARY[type(node.op)](_evaluate(node.operand, values))
    assert isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
    return FUNCTIONS[node.func.id](_evaluate(node.args[0], values))


@dataclass(frozen=True)
class Expression:
    """A parsed, checked matrix entry: a constant or a formula in the parameters.

    Attributes
    ----------
    key : str
        Where it comes from (``system.A0[1][0]``), for error messages.
    text : str
        The formula as written (a number is kept as its ``repr``).
    names : tuple of str
        The parameters it uses, sorted.
    """

    key: str
    text: str
    names: tuple[str, ...]
    _tree: ast.AST
    _allowed: tuple[str, ...]

    def __call__(self, values: Mapping[str, Any]) -> np.ndarray:
        """Evaluate with ``values`` (floats or arrays broadcasting together).

        Raises
        ------
        ParameterError
            On overflow, division by zero, an invalid operation (sqrt of a negative number)
            or a non-finite result, naming :attr:`key`.
        """
        try:
            with np.errstate(all="raise"):
                out = np.asarray(_evaluate(self._tree, values), dtype=float)
        except FloatingPointError as exc:
            raise _fail(
                self.key, self.text, f"cannot be evaluated ({exc})", self._allowed
            ) from None
        if not np.all(np.isfinite(out)):
            raise _fail(self.key, self.text, "is not finite", self._allowed)
        return out


def parse(key: str, entry: Any, names: tuple[str, ...]) -> Expression:
    """Parse a matrix entry of a system file: a real number, or a formula in ``names``.

    Parameters
    ----------
    key : str
        The entry's key, e.g. ``system.A0[1][0]`` (named in every error).
    entry : int, float or str
        A TOML number or a string holding an expression (see the module docstring).
    names : tuple of str
        The parameters the formula may use.

    Returns
    -------
    Expression

    Raises
    ------
    ParameterError
        Naming ``key`` and the allowed form, for anything that is not a number or an
        allow-listed expression in ``names``.

    Examples
    --------
    >>> e = parse("system.A0[1][0]", "-w1**2 * b", ("b", "w1"))
    >>> float(e({"w1": 0.5, "b": 0.1})), e.names
    (-0.025, ('b', 'w1'))
    >>> parse("k", "__import__('os')", ())
    Traceback (most recent call last):
    ...
    analytic._validate.ParameterError: k = "__import__('os')": calls other than sqrt(), sin(), cos(), exp() are not allowed; allowed: a number or an arithmetic expression in the parameters (+ - * / **, parentheses, unary minus, sqrt(), sin(), cos(), exp(), pi); parameters: none
    """
    if isinstance(entry, bool) or not isinstance(entry, (int, float, str)):
        raise _fail(key, repr(entry), "is neither a number nor a string", names)
    if not isinstance(entry, str) and not fits_float(entry):
        raise _fail(key, quoted(entry), "is too large for a float", names)
    if not isinstance(entry, str) and not math.isfinite(entry):
        raise _fail(key, repr(entry), "is not finite", names)
    text = entry if isinstance(entry, str) else repr(float(entry))
    if len(text) > MAX_LENGTH:
        raise _fail(key, text, f"is longer than {MAX_LENGTH} characters", names)
    try:
        tree = ast.parse(text.strip(), mode="eval").body
    except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
        problem = getattr(exc, "msg", None) or type(exc).__name__
        raise _fail(key, text, f"is not an expression ({problem})", names) from None

    def err(problem: str) -> ParameterError:
        return _fail(key, text, problem, names)

    _check(tree, 0, frozenset(names), err)
    used = sorted({n.id for n in ast.walk(tree) if isinstance(n, ast.Name)} - set(CONSTANTS))
    used = [n for n in used if n not in FUNCTIONS]
    return Expression(key, text, tuple(used), tree, tuple(names))
