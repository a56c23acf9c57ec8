"""A small, safe expression language for the numbers in robot files, so MATLAB tables paste in.

    expr   := term (("+" | "-") term)*
    term   := unary (("*" | "/") unary)*
    unary  := ("-" | "+") unary | atom
    atom   := NUMBER | "pi" | NAME | "(" expr ")"
    value  := expr [UNIT]          UNIT in deg ° rad m cm mm

Examples: "pi/2", "-pi/2.5", "180/180*pi", "pi/2 rad", "90 deg", "300 mm", "60 + i" (i a sweep variable).
A recursive-descent parser over a token list: nothing is ever handed to eval, and only +, -, *, / on floats exist.
Evaluation order is left to right, as in MATLAB and Python, so "pi/2" is exactly math.pi / 2.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

# Unit suffix -> (kind, scale to SI). "°" is read as deg.
UNITS: dict[str, tuple[str, float]] = {
    "deg": ("angle", math.pi / 180.0),
    "°": ("angle", math.pi / 180.0),
    "rad": ("angle", 1.0),
    "m": ("length", 1.0),
    "cm": ("length", 1e-2),
    "mm": ("length", 1e-3),
}

MAX_LENGTH = 200  # characters: "a short expression"; longer text is almost certainly a mistake
MAX_DEPTH = 40  # parentheses / unary nesting

_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z_0-9]*|°)|(?P<op>[-+*/()]))"
)
_NOT_FINITE_NAMES = {"nan", "inf", "infinity"}

# AST: ("num", x) | ("pi", pi) | ("var", name) | ("neg", node) | (op, left, right) with op in + - * /
Node = tuple[Any, ...]


class ExprError(ValueError):
    """An expression that cannot be read. code: "bad_expression" | "not_finite" | "unknown_variable";
    name: the offending name for unknown_variable."""

    def __init__(self, reason: str, code: str = "bad_expression", name: str | None = None) -> None:
        super().__init__(reason)
        self.reason = reason
        self.code = code
        self.name = name


@dataclass(frozen=True)
class Parsed:
    """A parsed expression. unit: the trailing unit or None; uses_pi: "pi" appears; names: variables used."""

    text: str
    node: Node
    unit: str | None
    uses_pi: bool
    names: frozenset[str]


def _tokenize(text: str) -> list[tuple[str, str]]:
    tokens: list[tuple[str, str]] = []
    pos = 0
    stripped = text.rstrip()
    while pos < len(stripped):
        m = _TOKEN.match(stripped, pos)
        if m is None or m.end() == pos:
            bad = stripped[pos:].lstrip()[:1]
            raise ExprError(f"unexpected character '{bad}'")
        kind = m.lastgroup
        assert kind is not None
        tokens.append((kind, m.group(kind)))
        pos = m.end()
    return tokens


class _Parser:
    def __init__(self, tokens: list[tuple[str, str]]) -> None:
        self.tokens = tokens
        self.i = 0
        self.depth = 0
        self.uses_pi = False
        self.names: set[str] = set()

    def peek(self) -> tuple[str, str] | None:
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def take(self) -> tuple[str, str]:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def expr(self) -> Node:
        node = self.term()
        while (tok := self.peek()) is not None and tok[1] in "+-" and tok[0] == "op":
            self.take()
            node = (tok[1], node, self.term())
        return node

    def term(self) -> Node:
        node = self.unary()
        while (tok := self.peek()) is not None and tok[0] == "op" and tok[1] in "*/":
            self.take()
            node = (tok[1], node, self.unary())
        return node

    def unary(self) -> Node:
        tok = self.peek()
        if tok is not None and tok[0] == "op" and tok[1] in "+-":
            self.take()
            self.depth += 1
            if self.depth > MAX_DEPTH:
                raise ExprError("too deeply nested")
            inner = self.unary()
            self.depth -= 1
            return ("neg", inner) if tok[1] == "-" else inner
        return self.atom()

    def atom(self) -> Node:
        tok = self.peek()
        if tok is None:
            raise ExprError("the expression ends too early")
        self.take()
        kind, val = tok
        if kind == "num":
            return ("num", float(val))
        if kind == "name":
            low = val.lower()
            if low in _NOT_FINITE_NAMES:
                raise ExprError(f"'{val}' is not a finite number", code="not_finite")
            if val == "pi":
                self.uses_pi = True
                return ("pi", math.pi)
            if val in UNITS:
                raise ExprError(f"the unit '{val}' may only come last")
            self.names.add(val)
            return ("var", val)
        if val == "(":
            self.depth += 1
            if self.depth > MAX_DEPTH:
                raise ExprError("too deeply nested")
            node = self.expr()
            self.depth -= 1
            close = self.peek()
            if close != ("op", ")"):
                raise ExprError("a '(' is not closed")
            self.take()
            return node
        raise ExprError(f"unexpected '{val}'")


def _ends_operand(tok: tuple[str, str]) -> bool:
    """True when tok can end an operand, so a unit may follow it ("2 rad", "pi/2 rad", "(1 + 2) mm")."""
    return tok[0] != "op" or tok[1] == ")"


def parse(text: str) -> Parsed:
    """Parse an expression with an optional trailing unit. Raises ExprError."""
    if len(text) > MAX_LENGTH:
        raise ExprError(f"longer than {MAX_LENGTH} characters")
    tokens = _tokenize(text)
    if not tokens:
        raise ExprError("it is empty")
    unit = None
    if len(tokens) >= 2 and tokens[-1][0] == "name" and tokens[-1][1] in UNITS and _ends_operand(tokens[-2]):
        unit = "deg" if tokens[-1][1] == "°" else tokens[-1][1]
        tokens = tokens[:-1]
    p = _Parser(tokens)
    node = p.expr()
    rest = p.peek()
    if rest is not None:
        if rest[0] == "name" and rest[1] in UNITS:
            raise ExprError(f"the unit '{rest[1]}' may only come last")
        raise ExprError(f"unexpected '{rest[1]}'")
    return Parsed(text=text.strip(), node=node, unit=unit, uses_pi=p.uses_pi, names=frozenset(p.names))


def evaluate(parsed: Parsed | Node, variables: Mapping[str, float] | None = None) -> float:
    """The value of a parsed expression (without its unit). variables: name -> value. Raises ExprError."""
    node = parsed.node if isinstance(parsed, Parsed) else parsed
    env = variables or {}

    def ev(n: Node) -> float:
        op = n[0]
        if op in ("num", "pi"):
            return float(n[1])
        if op == "var":
            name = str(n[1])
            if name not in env:
                raise ExprError(f"unknown name '{name}'", code="unknown_variable", name=name)
            return float(env[name])
        if op == "neg":
            return -ev(n[1])
        a, b = ev(n[1]), ev(n[2])
        if op == "+":
            return a + b
        if op == "-":
            return a - b
        if op == "*":
            return a * b
        if b == 0.0:
            raise ExprError("division by zero")
        return a / b

    return ev(node)


def value(text: str, variables: Mapping[str, float] | None = None) -> tuple[float, str | None]:
    """Parse and evaluate: (number, unit or None). A convenience for tests and the MATLAB importer."""
    p = parse(text)
    return evaluate(p, variables), p.unit
