"""GLSL ES 1.00 lexical rules: the character set (§3.1), lines, comments (§3.5) and tokens (§3.6).

The lexer turns a shader text into lines of *preprocessing tokens* (§3.3 phase 2): comments
become one space each (new-lines inside block comments are kept, so line numbers hold), and
every character is classified. It never raises on content: a character outside the §3.1 set
becomes an :attr:`TokenKind.OTHER` token (the preprocessor decides where that is an error —
in a ``#pragma`` or a skipped ``#if`` group it is not), and a non-ASCII character inside a
comment is reported as a :class:`CommentNote` (a warning: the character set is ASCII, but
compilers accept anything in comments). The scan is a single loop over the text — no
recursion, no backtracking regular expressions — so any input, however long, lexes in
linear time.
"""

from __future__ import annotations

import enum
import functools
import re
from dataclasses import dataclass
from typing import NamedTuple

__all__ = [
    "CommentNote",
    "Line",
    "Token",
    "TokenKind",
    "describe_char",
    "lex",
    "split_lines",
]


class TokenKind(str, enum.Enum):
    """What a preprocessing token is."""

    IDENT = "identifier"
    NUMBER = "number"  # a preprocessing number (checked when it becomes a token, §3.3 phase 4)
    OP = "operator"
    OTHER = "other"  # a character outside the §3.1 character set


class Token(NamedTuple):
    """One preprocessing token (a named tuple: cheap to make, immutable).

    Attributes
    ----------
    kind : TokenKind
    text : str
    string, line : int
        Source-string number and line as the compiler reports them (``#line`` applied).
    space : bool
        White space (or a comment) precedes the token on its line — it matters for
        ``#define NAME(`` and for comparing macro redefinitions (C++ rules, §3.4).
    hide : frozenset of str
        Macro names that must not expand this token again (the C++ "hide set").
    """

    kind: TokenKind
    text: str
    string: int
    line: int
    space: bool = False
    hide: frozenset[str] = frozenset()

    def at(self, string: int, line: int, hide: frozenset[str] | None = None) -> Token:
        """A copy placed at another location (macro expansion output)."""
        return Token(
            self.kind, self.text, string, line, self.space, self.hide if hide is None else hide
        )


@dataclass(frozen=True, slots=True)
class Line:
    """One logical line: its tokens, from physical line ``first`` to ``last``.

    A new-line ends a logical line unless it is inside a ``/* */`` comment: the comment is one
    space (§3.3 phase 2), so a directive continues after a comment that spans lines.
    """

    first: int
    last: int
    tokens: tuple[Token, ...]


@dataclass(frozen=True, slots=True)
class CommentNote:
    """A non-ASCII (or otherwise out-of-set) character inside a comment."""

    line: int
    char: str


# one alternative per token class (§3.6, §5.1 operators longest first, reserved ones included:
# the parser rejects them); a preprocessing number is a digit, or '.' and a digit, then digits,
# letters, '_', '.', and e+ e- E+ E- (so "1e+5", "0x1F" and the invalid "1.0f" are one token)
_SCAN = re.compile(
    r"(?P<ws>[ \t\v\f]+)"
    r"|(?P<line_comment>//)"
    r"|(?P<block_comment>/\*)"
    r"|(?P<id>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<num>\.?[0-9](?:[eE][+-]|[0-9A-Za-z_.])*)"
    r"|(?P<op><<=|>>=|\+\+|--|<<|>>|<=|>=|==|!=|&&|\|\||\^\^|\+=|-=|\*=|/=|%=|&=|\^=|\|="
    r"|[.+\-/*%<>\[\](){}^|&~=!:;,?#])"
    r"|(?P<other>.)",
    re.S,
)
_KINDS = {"id": TokenKind.IDENT, "num": TokenKind.NUMBER, "op": TokenKind.OP}


def split_lines(text: str) -> list[str]:
    """Lines of ``text``: CR, LF and CR LF each end one line (§3.1)."""
    return text.replace("\r\n", "\n").replace("\r", "\n").split("\n")


@functools.lru_cache(maxsize=256)
def lex(text: str) -> tuple[tuple[Line, ...], tuple[CommentNote, ...], int | None]:
    """Preprocessing tokens of ``text``, one :class:`Line` per logical line (cached by text).

    Returns
    -------
    lines : tuple of Line
        Tokens carry string 0 and their physical line; the preprocessor re-numbers them
        through ``#line``.
    notes : tuple of CommentNote
        Out-of-set characters met inside comments.
    unterminated : int or None
        The line where a ``/*`` comment starts that never ends (an error, §3.5), else None.
    """
    lines: list[Line] = []
    notes: list[CommentNote] = []
    in_block: int | None = None  # line where the open block comment started
    tokens: list[Token] = []
    first = 1
    space = False
    number = 0
    scan = _SCAN.match
    for number, raw in enumerate(split_lines(text), start=1):
        if in_block is None:
            tokens, first, space = [], number, False
        i, n = 0, len(raw)
        while i < n:
            if in_block is not None:
                end = raw.find("*/", i)
                stop = n if end < 0 else end
                if not raw[i:stop].isascii():
                    notes.extend(CommentNote(number, c) for c in raw[i:stop] if not c.isascii())
                if end < 0:
                    break
                i, in_block, space = end + 2, None, True
                continue
            m = scan(raw, i)
            assert m is not None  # "other" matches any character
            group = m.lastgroup
            if group == "ws":
                space = True
            elif group == "line_comment":
                rest = raw[i + 2 :]
                if not rest.isascii():
                    notes.extend(CommentNote(number, c) for c in rest if not c.isascii())
                break
            elif group == "block_comment":
                in_block, space = number, True
            else:
                kind = _KINDS.get(group or "", TokenKind.OTHER)
                tokens.append(Token(kind, m.group(), 0, number, space))
                space = False
            i = m.end()
        if in_block is None:
            lines.append(Line(first, number, tuple(tokens)))
        else:
            space = True  # the comment's new-line is part of one space
    if in_block is not None:
        lines.append(Line(first, number, tuple(tokens)))
    return tuple(lines), tuple(notes), in_block


def describe_char(ch: str) -> str:
    """A printable name for a character in a message: ``'$'``, ``U+00E9 'é'``, ``NUL``."""
    if ch == "\0":
        return "NUL (U+0000)"
    if "\udc80" <= ch <= "\udcff":  # a byte that was not UTF-8 (surrogateescape)
        return f"the byte 0x{ord(ch) - 0xDC00:02X} (not UTF-8)"
    if ch.isprintable() and ch.isascii():
        return repr(ch)
    name = f"U+{ord(ch):04X}"
    return f"{name} {ch!r}" if ch.isprintable() else name
