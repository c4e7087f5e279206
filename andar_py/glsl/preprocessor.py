"""The GLSL ES 1.00 preprocessor (§3.4), as a device's compiler runs it.

:func:`preprocess` takes one stage's text and the device's predefined macros and returns the
token stream the compiler proper sees (§3.3 phases 3-4), every preprocessing diagnostic, and
what the directives declared (``#version``, ``#extension``, ``#pragma STDGL invariant(all)``).
The validator hands this token stream — not the raw text — to glslang, so that the verdict on
macros, conditionals and directives is the specification's, checked by the dEQP
``preprocessor`` cases, and the project's own rules see exactly the tokens the device compiles.

What the specification says and this implements:

* directives (§3.4): ``#`` preceded on its line only by white space; the null directive; an
  unknown directive is an error. In a skipped ``#if`` group only the conditional directives
  are looked at (C++ rules).
* ``#define`` / ``#undef`` as C++, without ``#`` and ``##``: object- and function-like
  macros, redefinition only when identical (same parameters, same tokens, same white-space
  separation); names starting ``GL_`` are reserved (an error), names containing ``__`` are
  reserved for future use (a warning); the predefined ``__LINE__``, ``__FILE__``,
  ``__VERSION__``, ``GL_ES`` and extension macros cannot be undefined or redefined.
* macro expansion with C++ "hide sets" (so ``#define A A`` stops), arguments fully expanded
  before substitution, invocations spanning lines.
* ``#if`` / ``#elif`` expressions on integer literals and ``defined``, with the §3.4 operator
  table (no ``++``, ``?:`` or floats); an undefined identifier is an error unless it sits in
  the unevaluated operand of ``&&`` / ``||``.
* ``#version 100`` only, and only before anything but comments and white space; without it
  the shader is GLSL ES 1.00.
* ``#extension name : behavior`` (no macro expansion) before any non-preprocessor token;
  ``require`` or ``enable`` of ``all`` is an error (whether the device has a named extension
  is :func:`andar_py.glsl.checks.check_extensions`'s question).
* ``#line line [source-string]`` after macro expansion: the *next* line gets ``line``.
* ``#error`` makes the shader ill-formed; ``#pragma`` is not macro-expanded and an unknown
  pragma is ignored; ``#pragma STDGL invariant(all)`` is recorded.

Deep or long inputs are handled iteratively; what cannot be bounded that way (the expansion
of exponential macro definitions, nesting of macro invocations in arguments) is capped by
the documented limits :data:`~andar_py.limits.MAX_PREPROCESSED_TOKENS` and
:data:`~andar_py.limits.MAX_MACRO_NESTING`, enforced with a :class:`~andar_py.errors.ShaderError`.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from ..errors import ShaderError
from ..limits import MAX_MACRO_NESTING, MAX_PREPROCESSED_TOKENS
from ..profiles.rules import Rule
from .lexer import Token, TokenKind, describe_char, lex
from .ppexpr import ExprError, Poison, evaluate, int_literal

__all__ = [
    "EXTENSION_BEHAVIORS",
    "ExtensionDirective",
    "Message",
    "Preprocessed",
    "preprocess",
]

EXTENSION_BEHAVIORS = ("require", "enable", "warn", "disable")
VERSION = 100  # the only version a GLSL ES 1.00 compiler accepts (§3.4)

_DYNAMIC = ("__LINE__", "__FILE__")
_CONDITIONALS = frozenset({"if", "ifdef", "ifndef", "elif", "else", "endif"})
_DIRECTIVES = _CONDITIONALS | {"define", "undef", "error", "pragma", "extension", "version", "line"}


@dataclass(frozen=True)
class Message:
    """One preprocessing diagnostic at (source string, line)."""

    string: int
    line: int
    severity: str  # "error", "warning" or "info"
    rule: Rule
    message: str


@dataclass(frozen=True)
class ExtensionDirective:
    """An ``#extension`` line in an active group."""

    name: str
    behavior: str
    string: int
    line: int
    physical: int  # physical line in the stage text


@dataclass(frozen=True)
class Preprocessed:
    """One stage after preprocessing.

    Attributes
    ----------
    tokens : tuple of Token
        What the compiler proper sees, each at the (string, line) it came from.
    messages : tuple of Message
    version : int or None
        The ``#version`` number, None when the shader has none (GLSL ES 1.00, §3.4).
    version_at : (int, int) or None
        (string, line) of the ``#version`` directive.
    extensions : tuple of ExtensionDirective
    invariant_all : (int, int) or None
        Where ``#pragma STDGL invariant(all)`` appeared.
    """

    tokens: tuple[Token, ...]
    messages: tuple[Message, ...]
    version: int | None
    version_at: tuple[int, int] | None
    extensions: tuple[ExtensionDirective, ...]
    invariant_all: tuple[int, int] | None

    @property
    def ok(self) -> bool:
        return not any(m.severity == "error" for m in self.messages)


@dataclass(frozen=True)
class _Macro:
    name: str
    params: tuple[str, ...] | None  # None: object-like
    body: tuple[Token, ...]
    predefined: bool = False

    def same_as(self, other: _Macro) -> bool:
        """C++ rule: identical parameters and replacement list, white-space separation too."""
        if self.params != other.params or len(self.body) != len(other.body):
            return False
        return all(
            a.text == b.text and (i == 0 or a.space == b.space)
            for i, (a, b) in enumerate(zip(self.body, other.body))
        )


@dataclass
class _Cond:
    active: bool  # this group's lines are processed
    taken: bool  # some branch of this #if chain was taken
    parent_active: bool
    seen_else: bool
    string: int
    line: int


@dataclass
class _State:
    name: str  # the stage's name for limit messages
    macros: dict[str, _Macro]
    messages: list[Message] = field(default_factory=list)
    out: list[Token] = field(default_factory=list)
    pending: list[Token] = field(default_factory=list)  # text lines not yet expanded
    string: int = 0
    delta: int = 0  # reported line = physical line + delta (changed by #line)
    version: int | None = None
    version_at: tuple[int, int] | None = None
    extensions: list[ExtensionDirective] = field(default_factory=list)
    invariant_all: tuple[int, int] | None = None
    seen_anything: bool = False  # a directive or token before #version
    conds: list[_Cond] = field(default_factory=list)

    def error(self, at: tuple[int, int], message: str, rule: Rule = Rule.PREPROCESSOR) -> None:
        self.messages.append(Message(at[0], at[1], "error", rule, message))

    def warn(self, at: tuple[int, int], message: str, rule: Rule = Rule.PREPROCESSOR) -> None:
        self.messages.append(Message(at[0], at[1], "warning", rule, message))

    @property
    def active(self) -> bool:
        return not self.conds or self.conds[-1].active


def _loc(tok: Token) -> tuple[int, int]:
    return tok.string, tok.line


def _texts(tokens: Iterable[Token]) -> str:
    return " ".join(t.text for t in tokens)


# --------------------------------------------------------------------------- expansion


def _collect_args(
    queue: deque[Token],
) -> tuple[list[list[Token]], Token] | None:
    """Pop ``( a, b, ... )`` off ``queue``; None (queue untouched) when it is unbalanced."""
    taken: list[Token] = []
    args: list[list[Token]] = [[]]
    depth = 0
    while queue:
        tok = queue.popleft()
        taken.append(tok)
        if tok.kind is TokenKind.OP and tok.text == "(":
            depth += 1
            if depth == 1:
                continue
        elif tok.kind is TokenKind.OP and tok.text == ")":
            depth -= 1
            if depth == 0:
                return args, tok
        elif tok.kind is TokenKind.OP and tok.text == "," and depth == 1:
            args.append([])
            continue
        args[-1].append(tok)
    queue.extendleft(reversed(taken))
    return None


def _expand(
    st: _State, tokens: Sequence[Token], depth: int = 0, *, in_if: bool = False
) -> list[Token]:
    """Macro-expand ``tokens`` (C++ rescanning with hide sets).

    In an ``#if`` line (``in_if``), ``defined X`` / ``defined ( X )`` are left alone.
    """
    if depth > MAX_MACRO_NESTING:
        raise ShaderError(
            f"{st.name}: macro invocations nest deeper than {MAX_MACRO_NESTING} levels in macro "
            f"arguments (andar_py.limits.MAX_MACRO_NESTING)",
            path=st.name,
        )
    out: list[Token] = []
    queue = deque(tokens)
    produced = 0
    while queue:
        tok = queue.popleft()
        if in_if and tok.kind is TokenKind.IDENT and tok.text == "defined":
            out.append(tok)
            # keep the operand unexpanded
            if queue and queue[0].text == "(":
                for _ in range(3):
                    if queue:
                        out.append(queue.popleft())
            elif queue:
                out.append(queue.popleft())
            continue
        macro = st.macros.get(tok.text) if tok.kind is TokenKind.IDENT else None
        if macro is None or tok.text in tok.hide:
            out.append(tok)
            continue
        if tok.text in _DYNAMIC:
            value = str(tok.line) if tok.text == "__LINE__" else str(tok.string)
            out.append(Token(TokenKind.NUMBER, value, tok.string, tok.line, tok.space))
            continue
        if macro.params is None:
            hide = tok.hide | {macro.name}
            body = [b.at(tok.string, tok.line, hide) for b in macro.body]
            if body:
                body[0] = Token(body[0].kind, body[0].text, tok.string, tok.line, tok.space, hide)
            queue.extendleft(reversed(body))
        else:
            if not queue or queue[0].text != "(":
                out.append(tok)  # a function-like macro's name alone is not an invocation
                continue
            collected = _collect_args(queue)
            if collected is None:
                st.error(_loc(tok), f"unterminated argument list invoking macro {macro.name!r}")
                return out
            args, rparen = collected
            if macro.params == () and args == [[]]:
                args = []
            if len(args) != len(macro.params):
                st.error(
                    _loc(tok),
                    f"macro {macro.name!r} takes {len(macro.params)} argument(s), "
                    f"{len(args)} given",
                )
                continue
            hide = (tok.hide & rparen.hide) | {macro.name}
            expanded = [_expand(st, arg, depth + 1, in_if=in_if) for arg in args]
            index = {p: i for i, p in enumerate(macro.params)}
            body = []
            for b in macro.body:
                if b.kind is TokenKind.IDENT and b.text in index:
                    body.extend(
                        a.at(tok.string, tok.line, a.hide | hide) for a in expanded[index[b.text]]
                    )
                else:
                    body.append(b.at(tok.string, tok.line, hide))
            queue.extendleft(reversed(body))
        produced += 1
        if len(out) + len(queue) > MAX_PREPROCESSED_TOKENS or produced > MAX_PREPROCESSED_TOKENS:
            raise ShaderError(
                f"{st.name}: macro expansion produces more than {MAX_PREPROCESSED_TOKENS} "
                f"tokens (andar_py.limits.MAX_PREPROCESSED_TOKENS)",
                path=st.name,
            )
    return out


def _flush(st: _State) -> None:
    """Expand the pending text lines into the output stream."""
    if st.pending:
        tokens, st.pending = st.pending, []
        st.out.extend(_expand(st, tokens))
        if len(st.out) > MAX_PREPROCESSED_TOKENS:
            raise ShaderError(
                f"{st.name}: more than {MAX_PREPROCESSED_TOKENS} tokens after preprocessing "
                f"(andar_py.limits.MAX_PREPROCESSED_TOKENS)",
                path=st.name,
            )


def _outside_character_set(
    st: _State, at: tuple[int, int], where: str, tokens: Sequence[Token]
) -> bool:
    """Report the first of ``tokens`` outside the §3.1 character set; True if there is one."""
    for tok in tokens:
        if tok.kind is TokenKind.OTHER:
            st.error(
                at,
                f"{where}: {describe_char(tok.text)} is not a GLSL ES character (§3.1)",
                Rule.CHARACTER_SET,
            )
            return True
    return False


def _condition(st: _State, hash_tok: Token, tokens: list[Token], directive: str) -> bool:
    at = _loc(hash_tok)
    if not tokens:
        st.error(at, f"#{directive} without an expression")
        return False
    expanded = _expand(st, tokens, in_if=True)
    if _outside_character_set(st, at, f"#{directive}", expanded):
        return False
    try:
        value, used = evaluate(expanded, st.macros)
    except ExprError as exc:
        st.error(at, f"#{directive}: {exc}")
        return False
    if used != len(expanded):
        st.error(at, f"#{directive}: unexpected {expanded[used].text!r} after the expression")
        return False
    if isinstance(value, Poison):
        st.error(at, f"#{directive}: {value}")
        return False
    return value != 0


# --------------------------------------------------------------------------- directives


def _define(st: _State, hash_tok: Token, args: list[Token]) -> None:
    at = _loc(hash_tok)
    if not args or args[0].kind is not TokenKind.IDENT:
        st.error(at, "#define needs a macro name (an identifier)")
        return
    name_tok = args[0]
    name = name_tok.text
    rest = args[1:]
    params: tuple[str, ...] | None = None
    if rest and rest[0].text == "(" and not rest[0].space:
        names: list[str] = []
        i = 1
        closed = False
        while i < len(rest):
            tok = rest[i]
            if tok.text == ")" and not names and i == 1:
                closed, i = True, i + 1
                break
            if tok.kind is not TokenKind.IDENT:
                st.error(at, f"#define {name}: expected a parameter name, found {tok.text!r}")
                return
            if tok.text in names:
                st.error(at, f"#define {name}: parameter {tok.text!r} appears twice")
                return
            names.append(tok.text)
            nxt = rest[i + 1].text if i + 1 < len(rest) else None
            if nxt == ")":
                closed, i = True, i + 2
                break
            if nxt != ",":
                found = repr(nxt) if nxt is not None else "the end of the line"
                st.error(
                    at, f"#define {name}: expected ',' or ')' in the parameters, found {found}"
                )
                return
            i += 2
        if not closed:
            st.error(at, f"#define {name}: the parameter list has no ')'")
            return
        params = tuple(names)
        rest = rest[i:]
    macro = _Macro(name, params, tuple(rest))
    old = st.macros.get(name)
    if old is not None and old.predefined:
        st.error(
            at,
            f"#define {name}: {name} is a predefined macro and cannot be redefined",
            Rule.RESERVED_MACRO,
        )
        return
    if name.startswith("GL_"):
        st.error(
            at,
            f"#define {name}: macro names starting with GL_ are reserved (§3.4)",
            Rule.RESERVED_MACRO,
        )
        return
    if "__" in name:
        st.warn(
            at,
            f"#define {name}: macro names containing '__' are reserved for future use (§3.4)",
            Rule.RESERVED_MACRO,
        )
    if old is not None and not old.same_as(macro):
        st.error(at, f"#define {name}: redefines {name!r} differently (§3.4, as C++)")
        return
    st.macros[name] = macro


def _undef(st: _State, hash_tok: Token, args: list[Token]) -> None:
    at = _loc(hash_tok)
    if len(args) != 1 or args[0].kind is not TokenKind.IDENT:
        st.error(at, "#undef needs exactly one macro name")
        return
    name = args[0].text
    old = st.macros.get(name)
    if (old is not None and old.predefined) or name in _DYNAMIC:
        st.error(at, f"#undef {name}: {name} is a predefined macro (§3.4)", Rule.RESERVED_MACRO)
        return
    if name.startswith("GL_"):
        st.error(
            at,
            f"#undef {name}: macro names starting with GL_ are reserved (§3.4)",
            Rule.RESERVED_MACRO,
        )
        return
    st.macros.pop(name, None)


def _version(st: _State, hash_tok: Token, args: list[Token]) -> None:
    at = _loc(hash_tok)
    if st.seen_anything:
        st.error(
            at,
            "#version must come before anything else except comments and white space (§3.4)",
            Rule.VERSION,
        )
        return
    if not args or args[0].kind is not TokenKind.NUMBER or int_literal(args[0].text) is None:
        found = args[0].text if args else "nothing"
        st.error(at, f"#version needs the number 100, found {found!r}", Rule.VERSION)
        return
    number = int_literal(args[0].text)
    assert number is not None
    if len(args) > 1:
        st.error(
            at,
            f"unexpected {args[1].text!r} after '#version {args[0].text}' (GLSL ES 1.00 is "
            f"'#version 100', with no profile)",
            Rule.VERSION,
        )
        return
    if number != VERSION:
        st.error(
            at,
            f"#version {number}: a GLSL ES 1.00 (OpenGL ES 2.0) compiler accepts only "
            f"'#version 100' (§3.4)",
            Rule.VERSION,
        )
        return
    st.version, st.version_at = number, at


def _extension(st: _State, hash_tok: Token, args: list[Token], physical: int) -> None:
    at = _loc(hash_tok)
    where = "#extension"
    if st.out or st.pending:
        st.error(
            at,
            "#extension must come before any non-preprocessor token (§3.4)",
            Rule.EXTENSION_DIRECTIVE,
        )
        return
    if _outside_character_set(st, at, where, args):
        return
    if not args or args[0].kind is not TokenKind.IDENT:
        st.error(at, f"{where} needs an extension name", Rule.EXTENSION_DIRECTIVE)
        return
    if len(args) < 2 or args[1].text != ":":
        st.error(
            at, f"{where} {args[0].text}: expected ':' after the name", Rule.EXTENSION_DIRECTIVE
        )
        return
    if len(args) < 3:
        st.error(
            at,
            f"{where} {args[0].text}: missing the behavior ({', '.join(EXTENSION_BEHAVIORS)})",
            Rule.EXTENSION_DIRECTIVE,
        )
        return
    name, behavior = args[0].text, args[2].text
    if behavior not in EXTENSION_BEHAVIORS or len(args) > 3:
        st.error(
            at,
            f"{where} {name}: behavior must be one of {', '.join(EXTENSION_BEHAVIORS)}, found "
            f"{_texts(args[2:])!r}",
            Rule.EXTENSION_DIRECTIVE,
        )
        return
    if name == "all" and behavior in ("require", "enable"):
        st.error(
            at,
            f"'#extension all : {behavior}' is an error: 'all' takes only warn or disable (§3.4)",
            Rule.EXTENSION_DIRECTIVE,
        )
        return
    st.extensions.append(ExtensionDirective(name, behavior, at[0], at[1], physical))


def _line(st: _State, hash_tok: Token, args: list[Token], physical: int) -> None:
    at = _loc(hash_tok)
    expanded = _expand(st, args)
    if not expanded:
        st.error(at, "#line needs a line number")
        return
    numbers: list[int] = []
    rest = expanded
    try:
        while rest and len(numbers) < 2:
            value, used = evaluate(rest, st.macros)
            if isinstance(value, Poison):
                st.error(at, f"#line: {value}")
                return
            numbers.append(value)
            rest = rest[used:]
    except ExprError as exc:
        st.error(at, f"#line: {exc}")
        return
    if rest:
        st.error(
            at,
            f"#line: unexpected {rest[0].text!r} (the forms are '#line line' and "
            "'#line line source-string-number')",
        )
        return
    line = numbers[0]
    if line < 0 or (len(numbers) > 1 and numbers[1] < 0):
        st.error(at, f"#line: negative numbers ({_texts(expanded)})")
        return
    if len(numbers) > 1:
        st.string = numbers[1]
    # §3.4: the line after the directive has number `line`
    st.delta = line - (physical + 1)


def _pragma(st: _State, hash_tok: Token, args: list[Token]) -> None:
    # §3.4: not macro-expanded; an unrecognised pragma is ignored
    texts = [t.text for t in args]
    if texts == ["STDGL", "invariant", "(", "all", ")"]:
        if st.out or st.pending:
            st.warn(
                _loc(hash_tok),
                "#pragma STDGL invariant(all) after declarations: which outputs are invariant "
                "is then undefined (§4.6.1)",
                Rule.INVARIANCE,
            )
        st.invariant_all = _loc(hash_tok)


def _conditional(st: _State, directive: str, hash_tok: Token, args: list[Token]) -> None:
    at = _loc(hash_tok)
    if directive in ("if", "ifdef", "ifndef"):
        if not st.active:
            st.conds.append(_Cond(False, True, False, False, *at))
            return
        if directive == "if":
            value = _condition(st, hash_tok, args, directive)
        else:
            if len(args) != 1 or args[0].kind is not TokenKind.IDENT:
                what = "nothing" if not args else repr(_texts(args))
                st.error(at, f"#{directive} needs exactly one macro name, found {what}")
                value = False
            else:
                value = (args[0].text in st.macros) == (directive == "ifdef")
        st.conds.append(_Cond(value, value, True, False, *at))
        return
    if not st.conds:
        st.error(at, f"#{directive} without #if")
        return
    top = st.conds[-1]
    if directive == "endif":
        if args:
            st.error(at, f"unexpected {args[0].text!r} after #endif")
        st.conds.pop()
        return
    if top.seen_else:
        st.error(at, f"#{directive} after #else")
        return
    if directive == "else":
        if args:
            st.error(at, f"unexpected {args[0].text!r} after #else")
        top.seen_else = True
        top.active = top.parent_active and not top.taken
        top.taken = True
        return
    # elif
    if not top.parent_active or top.taken:
        top.active = False
        return
    top.active = _condition(st, hash_tok, args, "elif")
    top.taken = top.active


def _directive(st: _State, tokens: tuple[Token, ...], physical: int) -> None:
    hash_tok = tokens[0]
    # text before the directive is expanded with the macros as they are now (C++ order)
    _flush(st)
    if len(tokens) == 1:
        return  # the null directive
    name_tok = tokens[1]
    name = name_tok.text if name_tok.kind is TokenKind.IDENT else ""
    args = list(tokens[2:])
    if name in _CONDITIONALS:
        st.seen_anything = True
        _conditional(st, name, hash_tok, args)
        return
    if not st.active:
        return
    if name != "version":
        st.seen_anything = True
    if name not in _DIRECTIVES:
        st.error(_loc(hash_tok), f"unknown preprocessor directive {'#' + name_tok.text!r} (§3.4)")
        return
    # #pragma and #error take any text; #extension and #version check their own arguments
    if name not in ("pragma", "error", "extension", "version") and _outside_character_set(
        st, _loc(hash_tok), f"#{name}", args
    ):
        return
    if name == "define":
        _define(st, hash_tok, args)
    elif name == "undef":
        _undef(st, hash_tok, args)
    elif name == "version":
        _version(st, hash_tok, args)
        st.seen_anything = True
    elif name == "extension":
        _extension(st, hash_tok, args, physical)
    elif name == "line":
        _line(st, hash_tok, args, physical)
    elif name == "error":
        st.error(_loc(hash_tok), f"#error {_texts(args)}".rstrip())
    elif name == "pragma":
        _pragma(st, hash_tok, args)


def _predefined(macros: Mapping[str, str]) -> dict[str, _Macro]:
    out: dict[str, _Macro] = {}
    for name in _DYNAMIC:
        out[name] = _Macro(name, None, (), predefined=True)
    for name, value in {"__VERSION__": str(VERSION), "GL_ES": "1", **macros}.items():
        body = (Token(TokenKind.NUMBER, value, 0, 0),) if value else ()
        out[name] = _Macro(name, None, body, predefined=True)
    return out


def preprocess(
    text: str,
    *,
    name: str,
    macros: Mapping[str, str] | None = None,
) -> Preprocessed:
    """Preprocess one stage's text as a GLSL ES 1.00 compiler does.

    Parameters
    ----------
    text : str
        The stage text (includes resolved, defines injected).
    name : str
        The file it came from, for messages and limit errors.
    macros : mapping of str to str
        The device's predefined macros beyond ``GL_ES`` and ``__VERSION__``: one per supported
        extension (``"GL_OES_standard_derivatives": "1"``), ``GL_FRAGMENT_PRECISION_HIGH``
        where fragment ``highp`` exists.

    Raises
    ------
    ShaderError
        A documented limit is exceeded (:data:`~andar_py.limits.MAX_PREPROCESSED_TOKENS`,
        :data:`~andar_py.limits.MAX_MACRO_NESTING`).
    """
    lines, notes, unterminated = lex(text)
    st = _State(name, _predefined(macros or {}))
    for note in notes:
        st.messages.append(
            Message(
                0,
                note.line,
                "info",
                Rule.CHARACTER_SET,
                f"{describe_char(note.char)} in a comment: outside the GLSL ES character set "
                f"(section 3.1), which compilers accept inside comments",
            )
        )
    for line in lines:
        if not line.tokens:
            continue
        if st.string == 0 and st.delta == 0:
            located = line.tokens  # the lexer's tokens already sit at string 0, physical line
        else:
            located = tuple(t.at(st.string, t.line + st.delta) for t in line.tokens)
        if located[0].text == "#":
            _directive(st, located, line.last)
            continue
        if not st.active:
            continue
        st.seen_anything = True
        st.pending.extend(located)
    _flush(st)
    if unterminated is not None:
        st.error((0, unterminated), "a /* comment is never closed (§3.5)", Rule.COMMENT)
    for cond in reversed(st.conds):
        st.error((cond.string, cond.line), "#if, #ifdef or #ifndef without #endif")
    bad = next((t for t in st.out if t.kind is TokenKind.OTHER), None)
    if bad is not None:
        st.error(
            _loc(bad),
            f"{describe_char(bad.text)} is not in the GLSL ES character set (§3.1)",
            Rule.CHARACTER_SET,
        )
    return Preprocessed(
        tokens=tuple(st.out),
        messages=tuple(st.messages),
        version=st.version,
        version_at=st.version_at,
        extensions=tuple(st.extensions),
        invariant_all=st.invariant_all,
    )
