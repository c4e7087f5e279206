"""``#if`` / ``#elif`` / ``#line`` expressions of the GLSL ES 1.00 preprocessor (§3.4).

Integer literals (decimal, octal, hexadecimal, §4.1.3), ``defined``, and the §3.4 operator table
(no ``++``, ``?:`` or floating-point), with 32-bit signed arithmetic. An undefined identifier —
or a division by zero — is an error only if it is evaluated: ``&&`` and ``||`` do not evaluate
their right operand when the left decides (§3.4), so such operands are carried as a
:class:`Poison` value until then. Parsing uses explicit operator and value stacks, so the
nesting depth of an expression costs no recursion.
"""

from __future__ import annotations

import re
from collections.abc import Container, Sequence

from .lexer import Token, TokenKind

__all__ = ["ExprError", "Poison", "evaluate", "int_literal"]

# §3.4 operator table: precedence of each binary operator; higher binds tighter
_BINARY = {
    "*": 10, "/": 10, "%": 10,
    "+": 9, "-": 9,
    "<<": 8, ">>": 8,
    "<": 7, ">": 7, "<=": 7, ">=": 7,
    "==": 6, "!=": 6,
    "&": 5, "^": 4, "|": 3, "&&": 2, "||": 1,
}  # fmt: skip
_UNARY = frozenset({"+", "-", "~", "!"})
_INT_BITS = 32  # #if arithmetic: 32-bit signed, as a GLSL int


class Poison:
    """An operand that is an error only if it is evaluated (undefined name, x / 0)."""

    def __init__(self, reason: str) -> None:
        self.reason = reason

    def __str__(self) -> str:
        return self.reason


class ExprError(Exception):
    """A malformed expression (always an error, evaluated or not)."""


_HEX = re.compile(r"0[xX][0-9a-fA-F]+")
_OCTAL = re.compile(r"0[0-7]*")
_DECIMAL = re.compile(r"[1-9][0-9]*")


def int_literal(text: str) -> int | None:
    """Value of a decimal, octal (leading 0) or hexadecimal (0x) literal (§4.1.3), or None."""
    if _HEX.fullmatch(text):
        return int(text[2:], 16)
    if _OCTAL.fullmatch(text):
        return int(text, 8)
    if _DECIMAL.fullmatch(text):
        return int(text, 10)
    return None


def _wrap(value: int) -> int:
    value &= (1 << _INT_BITS) - 1
    return value - (1 << _INT_BITS) if value >> (_INT_BITS - 1) else value


def _apply(op: str, a: int | Poison, b: int | Poison) -> int | Poison:
    if op == "&&":
        if not isinstance(a, Poison) and a == 0:
            return 0
        if isinstance(a, Poison):
            return a
        return b if isinstance(b, Poison) else int(b != 0)
    if op == "||":
        if not isinstance(a, Poison) and a != 0:
            return 1
        if isinstance(a, Poison):
            return a
        return b if isinstance(b, Poison) else int(b != 0)
    if isinstance(a, Poison):
        return a
    if isinstance(b, Poison):
        return b
    if op in ("/", "%"):
        if b == 0:
            return Poison(f"division by zero ({op}) in the expression")
        q = abs(a) // abs(b) * (1 if (a < 0) == (b < 0) else -1)  # C: toward zero
        return _wrap(q if op == "/" else a - q * b)
    if op in ("<<", ">>"):
        if not 0 <= b < _INT_BITS:
            return Poison(f"shift count {b} out of range 0..{_INT_BITS - 1}")
        return _wrap(a << b if op == "<<" else a >> b)
    table = {
        "*": lambda: a * b, "+": lambda: a + b, "-": lambda: a - b,
        "<": lambda: int(a < b), ">": lambda: int(a > b), "<=": lambda: int(a <= b),
        ">=": lambda: int(a >= b), "==": lambda: int(a == b), "!=": lambda: int(a != b),
        "&": lambda: a & b, "^": lambda: a ^ b, "|": lambda: a | b,
    }  # fmt: skip
    return _wrap(table[op]())


def _unary(op: str, a: int | Poison) -> int | Poison:
    if isinstance(a, Poison):
        return a
    return _wrap({"+": a, "-": -a, "~": ~a, "!": int(a == 0)}[op])


def evaluate(tokens: Sequence[Token], defined: Container[str]) -> tuple[int | Poison, int]:
    """Evaluate an ``#if`` expression (already macro-expanded); returns (value, tokens used).

    Operator-precedence parsing with explicit stacks, so nesting depth costs no recursion.
    Stops before a token that cannot continue the expression (``#line 10 2`` has two).
    """
    values: list[int | Poison] = []
    ops: list[str] = []  # binary operators, "u" + unary, and "("
    expect_operand = True
    i = 0

    def reduce_top() -> None:
        op = ops.pop()
        if op.startswith("u"):
            values.append(_unary(op[1:], values.pop()))
        else:
            b, a = values.pop(), values.pop()
            values.append(_apply(op, a, b))

    while i < len(tokens):
        tok = tokens[i]
        text = tok.text
        if expect_operand:
            if tok.kind is TokenKind.OP and text in _UNARY:
                ops.append("u" + text)
            elif text == "(":
                ops.append("(")
            elif tok.kind is TokenKind.IDENT and text == "defined":
                paren = i + 1 < len(tokens) and tokens[i + 1].text == "("
                j = i + 2 if paren else i + 1
                if j >= len(tokens) or tokens[j].kind is not TokenKind.IDENT:
                    raise ExprError("'defined' needs an identifier")
                if paren and (j + 1 >= len(tokens) or tokens[j + 1].text != ")"):
                    raise ExprError("'defined (' without its ')'")
                values.append(int(tokens[j].text in defined))
                i = j + (1 if paren else 0)
                expect_operand = False
            elif tok.kind is TokenKind.NUMBER:
                value = int_literal(text)
                if value is None:
                    raise ExprError(f"{text!r} is not an integer constant")
                if value >= 1 << (_INT_BITS - 1):
                    raise ExprError(f"integer constant {text} does not fit in 32 bits")
                values.append(value)
                expect_operand = False
            elif tok.kind is TokenKind.IDENT:
                values.append(Poison(f"undefined identifier {text!r} (§3.4: not '0')"))
                expect_operand = False
            else:
                raise ExprError(f"unexpected {text!r} where an operand was expected")
        else:
            if text == ")":
                while ops and ops[-1] != "(":
                    reduce_top()
                if not ops:
                    break  # a ')' that closes nothing ends the expression (caller reports)
                ops.pop()
            elif tok.kind is TokenKind.OP and text in _BINARY:
                prec = _BINARY[text]
                while (
                    ops and ops[-1] != "(" and (ops[-1].startswith("u") or _BINARY[ops[-1]] >= prec)
                ):
                    reduce_top()
                ops.append(text)
                expect_operand = True
            else:
                break
        i += 1
    if expect_operand:
        raise ExprError("the expression ends where an operand was expected")
    while ops:
        if ops[-1] == "(":
            raise ExprError("'(' without its ')'")
        reduce_top()
    assert len(values) == 1
    return values[0], i
