"""The global declarations of a preprocessed stage, read from its tokens.

glslang's AST dump says which variables a stage declares and uses, but not everything the
GLSL ES 1.00 linkage rules compare: structure *names*, the precision a declaration got from a
``precision`` statement, ``invariant`` re-declarations of built-ins, or a ``struct`` written
inside a function's parameter list. This module reads those from the token stream of
:mod:`andar_py.glsl.preprocessor` — the global scope only, one statement at a time, with no
recursion (function bodies are skipped by counting braces).

The reading follows the grammar of §9 for global declarations::

    [invariant] [storage] [precision] type declarator [, declarator ...] ;
    invariant name [, name ...] ;                  (§4.6.1)
    precision precision-qualifier type ;           (§4.5.3)
    struct [name] { members } [declarators] ;      (§4.1.8)
    return-type name ( parameters ) { body } | ;   (§6.1)

It is a reader, not a checker: a statement it cannot read is skipped (glslang reports the
syntax error).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from .lexer import Token, TokenKind

__all__ = [
    "Declaration",
    "HiddenParameter",
    "Member",
    "SignatureStruct",
    "StageDeclarations",
    "StructType",
    "read_declarations",
]

_STORAGE = frozenset({"attribute", "uniform", "varying", "const"})
_PRECISIONS = frozenset({"lowp", "mediump", "highp"})
_FLOAT_TYPES = frozenset({"float", "vec2", "vec3", "vec4", "mat2", "mat3", "mat4"})
_INT_TYPES = frozenset({"int", "ivec2", "ivec3", "ivec4"})
_SAMPLER_TYPES = frozenset({"sampler2D", "samplerCube", "samplerExternalOES", "sampler3D"})
_BASIC = _FLOAT_TYPES | _INT_TYPES | _SAMPLER_TYPES | {"bool", "bvec2", "bvec3", "bvec4", "void"}


@dataclass(frozen=True)
class Member:
    """A structure member: name, type name, precision (resolved from defaults), array size."""

    name: str
    type_name: str
    precision: str
    array: str


@dataclass(frozen=True)
class StructType:
    """A structure definition (§4.1.8) at global scope."""

    name: str
    members: tuple[Member, ...]
    string: int
    line: int


@dataclass(frozen=True)
class Declaration:
    """One declared global variable.

    ``precision`` is the qualifier written or, for a float / int / sampler type without one,
    the default precision in force at that point (§4.5.3); ``""`` when none applies
    (``bool``, structures, or a fragment ``float`` with no default — glslang reports that).
    """

    name: str
    storage: str  # "", "attribute", "uniform", "varying" or "const"
    invariant: bool
    precision: str
    type_name: str
    array: str
    string: int
    line: int


@dataclass(frozen=True)
class SignatureStruct:
    """A ``struct`` keyword in a function's return type or parameter list (§6.1.1)."""

    function: str
    where: str  # "parameter list" or "return type"
    string: int
    line: int


@dataclass(frozen=True)
class HiddenParameter:
    """A declaration in the outermost scope of a function body named like a parameter."""

    function: str
    name: str
    string: int
    line: int


@dataclass
class StageDeclarations:
    """What one stage declares at global scope (and which function bodies hide a parameter)."""

    stage: str
    structs: dict[str, StructType] = field(default_factory=dict)
    declarations: list[Declaration] = field(default_factory=list)
    invariant_names: dict[str, tuple[int, int]] = field(default_factory=dict)
    signature_structs: list[SignatureStruct] = field(default_factory=list)
    hidden_parameters: list[HiddenParameter] = field(default_factory=list)

    def find(self, name: str, storage: str | None = None) -> Declaration | None:
        for d in self.declarations:
            if d.name == name and (storage is None or d.storage == storage):
                return d
        return None


def _statements(tokens: Sequence[Token]) -> list[tuple[list[Token], list[Token] | None]]:
    """Global statements: (tokens, body); ``body`` is a function definition's body tokens (without
    its braces), None for any other statement."""
    out: list[tuple[list[Token], list[Token] | None]] = []
    current: list[Token] = []
    i, n = 0, len(tokens)
    while i < n:
        tok = tokens[i]
        text = tok.text
        if text == ";":
            if current:
                out.append((current, None))
            current = []
        elif text == "{":
            depth, j = 1, i + 1
            while j < n and depth:
                if tokens[j].text == "{":
                    depth += 1
                elif tokens[j].text == "}":
                    depth -= 1
                j += 1
            header_has_call = any(t.text == "(" for t in current)
            if header_has_call:
                out.append((current, list(tokens[i + 1 : j - 1])))  # a function definition
                current = []
            else:
                current.extend(tokens[i:j])  # a structure body stays in the statement
            i = j
            continue
        else:
            current.append(tok)
        i += 1
    if current:
        out.append((current, None))
    return out


def _split(tokens: Sequence[Token], sep: str) -> list[list[Token]]:
    parts: list[list[Token]] = [[]]
    depth = 0
    for tok in tokens:
        if tok.text in ("(", "[", "{"):
            depth += 1
        elif tok.text in (")", "]", "}"):
            depth -= 1
        if tok.text == sep and depth == 0:
            parts.append([])
        else:
            parts[-1].append(tok)
    return parts


def _body_statements(body: Sequence[Token]) -> list[list[Token]]:
    """The statements of a body's outermost scope: split at ``;`` and after a closing ``}``
    at depth 0 (nested blocks, ``for (...)`` headers and calls stay inside their statement)."""
    out: list[list[Token]] = []
    current: list[Token] = []
    depth = 0
    for tok in body:
        current.append(tok)
        if tok.text in ("(", "[", "{"):
            depth += 1
        elif tok.text in (")", "]", "}"):
            depth -= 1
            if tok.text == "}" and depth == 0:
                out.append(current)
                current = []
        elif tok.text == ";" and depth == 0:
            out.append(current)
            current = []
    if current:
        out.append(current)
    return out


def _parameter_names(header: Sequence[Token]) -> set[str]:
    """Names declared in a function header's parameter list (``float x``, ``in vec2 uv[2]``):
    per parameter, qualifiers aside, the identifier after the type (§6.1.1)."""
    paren = next(i for i, t in enumerate(header) if t.text == "(")
    close = max((i for i, t in enumerate(header) if t.text == ")"), default=len(header))
    names = set()
    for part in _split(header[paren + 1 : close], ","):
        words = [t for t in part if t.text not in ("in", "out", "inout", "const", *_PRECISIONS)]
        if len(words) >= 2 and words[1].kind is TokenKind.IDENT:
            names.add(words[1].text)
    return names


class _Reader:
    def __init__(self, stage: str) -> None:
        self.out = StageDeclarations(stage)
        # §4.5.3 predeclared defaults
        if stage == "vertex":
            self.defaults = {"float": "highp", "int": "highp", "sampler": "lowp"}
        else:
            self.defaults = {"int": "mediump", "sampler": "lowp"}

    def precision_of(self, type_name: str, written: str) -> str:
        if written:
            return written
        if type_name in _FLOAT_TYPES:
            return self.defaults.get("float", "")
        if type_name in _INT_TYPES:
            return self.defaults.get("int", "")
        if type_name in _SAMPLER_TYPES:
            return self.defaults.get("sampler", "")
        return ""

    def struct_body(self, name: str, body: Sequence[Token], at: Token) -> StructType:
        members = []
        for part in _split(body, ";"):
            words = [t for t in part if t.text not in ("const",)]
            precision = next((t.text for t in words if t.text in _PRECISIONS), "")
            words = [t for t in words if t.text not in _PRECISIONS]
            if len(words) < 2 or words[0].kind is not TokenKind.IDENT:
                continue
            type_name = words[0].text
            for decl in _split(words[1:], ","):
                if not decl or decl[0].kind is not TokenKind.IDENT:
                    continue
                array = _array(decl)
                members.append(
                    Member(decl[0].text, type_name, self.precision_of(type_name, precision), array)
                )
        return StructType(name, tuple(members), at.string, at.line)

    def hidden_parameters(self, header: list[Token], body: Sequence[Token]) -> None:
        """Body declarations at the outermost scope that take a parameter's name (§4.2.2)."""
        params = _parameter_names(header)
        if not params:
            return
        paren = next(i for i, t in enumerate(header) if t.text == "(")
        function = header[paren - 1].text if paren > 0 else "?"
        types = _BASIC | set(self.out.structs)
        for statement in _body_statements(body):
            words = [t for t in statement if t.text not in ("const", *_PRECISIONS)]
            if len(words) < 2 or words[0].text not in types:
                continue
            if words[1].kind is not TokenKind.IDENT:
                continue  # a constructor call or an expression, not a declaration
            for declarator in _split(words[1:], ","):
                if declarator and declarator[0].text in params:
                    at = declarator[0]
                    self.out.hidden_parameters.append(
                        HiddenParameter(function, at.text, at.string, at.line)
                    )

    def function(self, tokens: list[Token]) -> None:
        paren = next(i for i, t in enumerate(tokens) if t.text == "(")
        name = tokens[paren - 1].text if paren > 0 else "?"
        for i, tok in enumerate(tokens):
            if tok.text == "struct":
                where = "parameter list" if i > paren else "return type"
                self.out.signature_structs.append(
                    SignatureStruct(name, where, tok.string, tok.line)
                )
                break

    def statement(self, tokens: list[Token]) -> None:
        if any(t.text == "(" for t in tokens) and not any(t.text == "=" for t in tokens):
            if tokens[0].text not in ("invariant", "precision"):
                self.function(tokens)  # a prototype
                return
        first = tokens[0].text
        if first == "precision" and len(tokens) >= 3:
            kind = tokens[-1].text
            key = "sampler" if kind.startswith("sampler") else kind
            if key in ("float", "int", "sampler") and tokens[1].text in _PRECISIONS:
                self.defaults[key] = tokens[1].text
            return
        invariant = first == "invariant"
        rest = tokens[1:] if invariant else tokens
        if (
            invariant
            and rest
            and rest[0].kind is TokenKind.IDENT
            and rest[0].text not in (_STORAGE | _PRECISIONS | _BASIC | {"struct"})
        ):
            for part in _split(rest, ","):
                if part and part[0].kind is TokenKind.IDENT:
                    self.out.invariant_names.setdefault(
                        part[0].text, (part[0].string, part[0].line)
                    )
            return
        storage = ""
        precision = ""
        i = 0
        while i < len(rest) and rest[i].text in (_STORAGE | _PRECISIONS):
            if rest[i].text in _STORAGE:
                storage = rest[i].text
            else:
                precision = rest[i].text
            i += 1
        if i >= len(rest):
            return
        type_tok = rest[i]
        type_name = type_tok.text
        i += 1
        if type_name == "struct":
            name = ""
            if i < len(rest) and rest[i].kind is TokenKind.IDENT and rest[i].text != "{":
                name = rest[i].text
                i += 1
            if i >= len(rest) or rest[i].text != "{":
                return
            depth, j = 0, i
            while j < len(rest):
                if rest[j].text == "{":
                    depth += 1
                elif rest[j].text == "}":
                    depth -= 1
                    if depth == 0:
                        break
                j += 1
            struct = self.struct_body(
                name or f"<anonymous {type_tok.line}>", rest[i + 1 : j], type_tok
            )
            if name:
                self.out.structs[name] = struct
            type_name = struct.name
            i = j + 1
        for decl in _split(rest[i:], ","):
            if not decl or decl[0].kind is not TokenKind.IDENT:
                continue
            self.out.declarations.append(
                Declaration(
                    name=decl[0].text,
                    storage=storage,
                    invariant=invariant,
                    precision=self.precision_of(type_name, precision),
                    type_name=type_name,
                    array=_array(decl),
                    string=decl[0].string,
                    line=decl[0].line,
                )
            )


def _array(declarator: Sequence[Token]) -> str:
    if len(declarator) > 1 and declarator[1].text == "[":
        size = []
        for tok in declarator[2:]:
            if tok.text == "]":
                break
            size.append(tok.text)
        return " ".join(size)
    return ""


def read_declarations(tokens: Sequence[Token], stage: str) -> StageDeclarations:
    """The global declarations of one stage's preprocessed tokens."""
    reader = _Reader(stage)
    for statement, body in _statements(tokens):
        if not statement:
            continue
        if body is not None:
            reader.function(statement)
            reader.hidden_parameters(statement, body)
            continue
        reader.statement(statement)
    return reader.out
