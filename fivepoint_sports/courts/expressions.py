"""Safe arithmetic for court files: a number, or an expression of the court's parameters
(numbers, names, ``+ - * /``, unary minus, parentheses and ``sqrt()``), evaluated by walking the
:mod:`ast` tree (never ``eval``).
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Callable, Mapping
from typing import Any

from .model import did_you_mean

_BINOPS: dict[type, Callable[[float, float], float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
}
_UNOPS: dict[type, Callable[[float], float]] = {ast.UAdd: operator.pos, ast.USub: operator.neg}
FUNCTIONS: dict[str, Callable[[float], float]] = {"sqrt": math.sqrt}


def evaluate(expr: float | str, names: Mapping[str, float]) -> float:
    """Value of a number, or of an arithmetic expression of ``names``.

    Allowed: numbers, names, ``+ - * /``, unary ``-``/``+``, parentheses and ``sqrt(...)``.

    Raises
    ------
    ValueError
        Saying what is wrong: unknown name, forbidden syntax, division by zero, ...
    """
    if isinstance(expr, bool) or not isinstance(expr, (int, float, str)):
        raise ValueError(f"expected a number or an expression, got {show_value(expr)}")
    if isinstance(expr, str):
        if len(expr) > 500:
            raise ValueError("expression longer than 500 characters")
        try:
            tree = ast.parse(expr.strip(), mode="eval")
        except SyntaxError:
            raise ValueError(f"cannot parse {expr!r} as an arithmetic expression") from None
        value = _eval_node(tree.body, names)
    else:
        value = float(expr)
    if not math.isfinite(value):
        raise ValueError(f"{expr!r} is not a finite number")
    return value


def _eval_node(node: ast.AST, names: Mapping[str, float]) -> float:
    if isinstance(node, ast.Constant) and type(node.value) in (int, float):
        return float(node.value)
    if isinstance(node, ast.Name):
        if node.id in names:
            return float(names[node.id])
        raise ValueError(f"unknown name `{node.id}`{did_you_mean(node.id, names)}")
    if isinstance(node, ast.BinOp) and type(node.op) in _BINOPS:
        left, right = _eval_node(node.left, names), _eval_node(node.right, names)
        if isinstance(node.op, ast.Div) and right == 0:
            raise ValueError("division by zero")
        return _BINOPS[type(node.op)](left, right)
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNOPS:
        return _UNOPS[type(node.op)](_eval_node(node.operand, names))
    if (
        isinstance(node, ast.Call)
        and isinstance(node.func, ast.Name)
        and node.func.id in FUNCTIONS
        and len(node.args) == 1
        and not node.keywords
    ):
        arg = _eval_node(node.args[0], names)
        if arg < 0:
            raise ValueError(f"sqrt of a negative number ({arg:g})")
        return FUNCTIONS[node.func.id](arg)
    raise ValueError(
        f"`{ast.unparse(node)}` is not allowed (only numbers, names, + - * /, parentheses, sqrt())"
    )


def show_value(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
