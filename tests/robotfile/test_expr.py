"""The expression parser: values, units, precedence and refusals (it never evaluates Python)."""

from __future__ import annotations

import math

import pytest

from app.robotfile import expr


@pytest.mark.parametrize(
    ("text", "value", "unit"),
    [
        ("pi/2", math.pi / 2, None),
        ("-pi/2.5", -math.pi / 2.5, None),
        ("180/180*pi", math.pi, None),
        ("pi/2 rad", math.pi / 2, "rad"),
        ("90 deg", 90.0, "deg"),
        ("90deg", 90.0, "deg"),
        ("90°", 90.0, "deg"),
        ("300 mm", 300.0, "mm"),
        ("0.3 m", 0.3, "m"),
        ("12 cm", 12.0, "cm"),
        ("1e-3", 1e-3, None),
        ("2.5E+2", 250.0, None),
        (".5", 0.5, None),
        ("1 + 2 * 3", 7.0, None),  # * binds tighter than +
        ("(1 + 2) * 3", 9.0, None),
        ("8 / 4 / 2", 1.0, None),  # left to right
        ("2 - 3 - 4", -5.0, None),
        ("--2", 2.0, None),
        ("-(1 + 1) mm", -2.0, "mm"),
        ("  42  ", 42.0, None),
    ],
)
def test_values(text: str, value: float, unit: str | None) -> None:
    got, got_unit = expr.value(text)
    assert got == value  # exact: the evaluation order is the one MATLAB uses
    assert got_unit == unit


def test_variables() -> None:
    p = expr.parse("60 + i")
    assert p.names == {"i"} and not p.uses_pi
    assert expr.evaluate(p, {"i": 1.5}) == 61.5
    with pytest.raises(expr.ExprError) as exc:
        expr.evaluate(p, {})
    assert exc.value.code == "unknown_variable" and exc.value.name == "i"


def test_uses_pi() -> None:
    assert expr.parse("pi/2").uses_pi
    assert not expr.parse("90").uses_pi


@pytest.mark.parametrize(
    "text",
    [
        "",
        "   ",
        "1 +",
        "(1 + 2",
        "1 + 2)",
        "2 ** 3",
        "__import__('os')",
        "1; 2",
        "sin(1)",
        "1 2",
        "deg",
        "90 deg rad",
        "1/0",
        "x" * 300,
        "(" * 60 + "1" + ")" * 60,
        "3 % 2",
        "pi[0]",
    ],
)
def test_refused(text: str) -> None:
    with pytest.raises(expr.ExprError):
        p = expr.parse(text)
        expr.evaluate(p, {})


@pytest.mark.parametrize("text", ["nan", "inf", "-inf", "Infinity", "NaN + 1"])
def test_not_finite_names(text: str) -> None:
    with pytest.raises(expr.ExprError) as exc:
        expr.parse(text)
    assert exc.value.code == "not_finite"


def test_unit_only_last() -> None:
    with pytest.raises(expr.ExprError, match="only come last"):
        expr.parse("90 deg + 1")
