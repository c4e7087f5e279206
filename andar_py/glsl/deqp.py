"""dEQP shader-library ``.test`` files: parse them and build each case's program as dEQP does.

The drawElements Quality Program (the conformance suite the Android CTS runs) keeps its GLSL
ES 1.00 compile/link cases in ``data/gles2/shaders/*.test``. A file is a sequence of ``group``
and ``case`` blocks; a case names its expected result (``expect pass`` — the default —,
``compile_fail``, ``link_fail``, ``build_successful``, ...), optional ``values { ... }`` (the
run-time inputs, outputs and uniforms) and its sources: a ``both ""...""`` block (one source
run once as the vertex and once as the fragment stage, the other stage generated), or explicit
``vertex`` and ``fragment`` blocks. Sources are templates: ``${DECLARATIONS}``, ``${SETUP}``,
``${OUTPUT}``, ``${POSITION_FRAG_COLOR}``, ``${VERTEX_DECLARATIONS}``, ... are filled from
the values block.

:func:`parse_text` reads the format the way dEQP's shader-library parser reads it (its tokens,
string escapes, the indentation taken off each source, a ``both`` case becoming two cases named
``<case>_vertex`` and ``<case>_fragment``), and :meth:`DeqpCase.program` expands the templates
the way dEQP's ``ShaderLibraryCase`` specialises them for GLSL ES 1.00: the generated companion
stage, the ``dEQP_Position`` attribute, the ``a_`` / ``v_`` prefixed attributes and varyings of
non-float values, the ``ref_`` uniforms and ``isOk`` comparison functions of the outputs.
(Behaviour described from VK-GL-CTS ``framework/opengl/gluShaderLibrary.cpp`` and
``modules/glshared/glsShaderLibraryCase.cpp``; written here from that description.)

Only what a static validator needs is modelled: a case's verdict is compile + link, so value
elements are parsed (and checked) but not kept.
"""

from __future__ import annotations

import os
import re
from collections import Counter
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from .._io import brief, read_limited
from ..errors import FormatError
from ..limits import MAX_DEQP_FILE_BYTES

__all__ = [
    "EXPECTATIONS",
    "SKIP_DRAW_BUFFERS",
    "SKIP_FULL_SUPPORT",
    "SKIP_ONLY_ES100",
    "Agreement",
    "DeqpCase",
    "DeqpValue",
    "Judgement",
    "agreement",
    "judge",
    "parse_file",
    "parse_text",
]

#: The ``expect`` results of the format and what a compile + link verdict must be for each.
EXPECTATIONS = {
    "pass": "pass",
    "build_successful": "pass",
    "validation_fail": "pass",  # compiles and links; fails only glValidateProgram at draw time
    "compile_fail": "compile_fail",
    "link_fail": "link_fail",
    "compile_or_link_fail": "compile_or_link_fail",
}
_REQUIREMENTS = ("full_glsl_es_100_support", "only_glsl_es_100_support", "exactly_one_draw_buffer")

# value type -> (scalar type, float type of the same shape, scalar count)
_TYPES: dict[str, tuple[str, str, int]] = {
    "float": ("float", "float", 1),
    "vec2": ("float", "vec2", 2),
    "vec3": ("float", "vec3", 3),
    "vec4": ("float", "vec4", 4),
    "mat2": ("float", "mat2", 4),
    "mat2x3": ("float", "mat2x3", 6),
    "mat2x4": ("float", "mat2x4", 8),
    "mat3x2": ("float", "mat3x2", 6),
    "mat3": ("float", "mat3", 9),
    "mat3x4": ("float", "mat3x4", 12),
    "mat4x2": ("float", "mat4x2", 8),
    "mat4x3": ("float", "mat4x3", 12),
    "mat4": ("float", "mat4", 16),
    "int": ("int", "float", 1),
    "ivec2": ("int", "vec2", 2),
    "ivec3": ("int", "vec3", 3),
    "ivec4": ("int", "vec4", 4),
    "uint": ("uint", "float", 1),
    "uvec2": ("uint", "vec2", 2),
    "uvec3": ("uint", "vec3", 3),
    "uvec4": ("uint", "vec4", 4),
    "bool": ("bool", "float", 1),
    "bvec2": ("bool", "vec2", 2),
    "bvec3": ("bool", "vec3", 3),
    "bvec4": ("bool", "vec4", 4),
}


@dataclass(frozen=True)
class DeqpValue:
    """One entry of a ``values`` block: ``input vec3 in0 = [ ... ];``."""

    storage: str  # "input", "output" or "uniform"
    type: str
    name: str
    count: int  # sub-cases (array elements)

    @property
    def scalar(self) -> str:
        return _TYPES[self.type][0]

    @property
    def float_type(self) -> str:
        return _TYPES[self.type][1]


@dataclass(frozen=True)
class DeqpCase:
    """One dEQP test case (a ``both`` block gives two of these).

    Attributes
    ----------
    file : str
        The ``.test`` file.
    line : int
        1-based line of the ``case`` keyword.
    groups : tuple of str
        Enclosing group names, outermost first.
    name : str
        The case name as dEQP reports it (``<case>_vertex`` / ``<case>_fragment`` for ``both``).
    expect : str
        One of :data:`EXPECTATIONS`.
    kind : {"vertex_only", "fragment_only", "complete"}
    requirements : tuple of str
        ``require`` lines (``full_glsl_es_100_support``, ``only_glsl_es_100_support``,
        ``exactly_one_draw_buffer``).
    values : tuple of DeqpValue
    vertex_template, fragment_template : str or None
        The sources as written (after dEQP's indentation removal), templates unexpanded.
    """

    file: str
    line: int
    groups: tuple[str, ...]
    name: str
    expect: str
    kind: str
    requirements: tuple[str, ...]
    values: tuple[DeqpValue, ...]
    vertex_template: str | None
    fragment_template: str | None
    description: str = ""

    @property
    def full_name(self) -> str:
        """``dEQP-GLES2.functional.shaders.<file>.<groups...>.<name>``."""
        parts = ["dEQP-GLES2.functional.shaders", Path(self.file).stem, *self.groups, self.name]
        return ".".join(parts)

    @property
    def expected(self) -> str:
        """What the compile + link verdict must be: ``pass``, ``compile_fail``, ``link_fail``
        or ``compile_or_link_fail``."""
        return EXPECTATIONS[self.expect]

    def of(self, storage: str) -> list[DeqpValue]:
        """The values of one storage class (``input``, ``output``, ``uniform``), in order."""
        return [v for v in self.values if v.storage == storage]

    def program(self) -> tuple[str, str]:
        """(vertex, fragment) sources, specialised for GLSL ES 1.00 as dEQP's harness does.

        Raises
        ------
        FormatError
            A template names a parameter the harness does not fill for that stage.
        """
        from .deqp_templates import specialize

        return specialize(self)


# --------------------------------------------------------------------------- the parser

_WORD_CHARS = re.compile(r"[A-Za-z][A-Za-z0-9_.\-]*")
_NUMBER = re.compile(r"[0-9]+(\.[0-9]*([eE][+-]?[0-9]+)?)?")
_SYMBOLS = "=+-,|;()[]{}>"


@dataclass
class _Tok:
    kind: str  # word, int, float, source, string, sym, eof
    text: str
    line: int


@dataclass
class _Parser:
    text: str
    path: str
    pos: int = 0
    line: int = 1
    tok: _Tok = field(default_factory=lambda: _Tok("eof", "", 0))

    def error(self, what: str, line: int | None = None) -> FormatError:
        near = brief(self.text[self.pos : self.pos + 40])
        at = self.tok.line if line is None else line
        return FormatError(f"{self.path}:{at}: {what} (near {near})", path=self.path)

    def _skip(self) -> None:
        text, n = self.text, len(self.text)
        while self.pos < n:
            ch = text[self.pos]
            if ch in " \t\r\n":
                if ch == "\n":
                    self.line += 1
                self.pos += 1
            elif ch == "#":  # comment to end of line (outside shader sources)
                end = text.find("\n", self.pos)
                self.pos = n if end < 0 else end
            else:
                break

    def advance(self) -> _Tok:
        self._skip()
        text, start, line = self.text, self.pos, self.line
        if start >= len(text):
            self.tok = _Tok("eof", "", line)
            return self.tok
        ch = text[start]
        if ch.isascii() and ch.isalpha():
            m = _WORD_CHARS.match(text, start)
            assert m is not None
            self.tok = _Tok("word", m.group(0), line)
        elif ch.isdigit():
            m = _NUMBER.match(text, start)
            assert m is not None
            self.tok = _Tok("float" if "." in m.group(0) else "int", m.group(0), line)
        elif text.startswith('""', start):
            end = start + 2
            while not text.startswith('""', end):
                if end >= len(text):
                    raise self.error('unterminated shader source (no closing "")')
                end += 2 if text[end] == "\\" else 1
            self.tok = _Tok("source", text[start : end + 2], line)
        elif ch in "\"'":
            end = start + 1
            while end < len(text) and text[end] != ch:
                end += 2 if text[end] == "\\" else 1
            if end >= len(text):
                raise self.error("unterminated string")
            self.tok = _Tok("string", text[start : end + 1], line)
        elif ch in _SYMBOLS:
            self.tok = _Tok("sym", ch, line)
        else:
            raise self.error(f"unexpected character {ch!r}")
        self.pos = start + len(self.tok.text)
        self.line += self.tok.text.count("\n")
        return self.tok

    def expect(self, kind: str, text: str | None = None) -> _Tok:
        tok = self.tok
        if tok.kind != kind or (text is not None and tok.text != text):
            want = text if text is not None else kind
            raise self.error(f"expected {want!r}, found {tok.text or 'end of file'!r}")
        self.advance()
        return tok


def _unescape(body: str) -> str:
    out, i = [], 0
    while i < len(body):
        ch = body[i]
        if ch == "\\" and i + 1 < len(body):
            nxt = body[i + 1]
            out.append({"n": "\n", "t": "\t"}.get(nxt, nxt))
            i += 2
        else:
            out.append(ch)
            i += 1
    return "".join(out)


def _string_literal(tok: _Tok) -> str:
    return _unescape(tok.text[1:-1])


def _remove_indentation(source: str) -> str:
    """dEQP's rule: the first line's indentation (tab = 4) is taken off every line."""
    indent = 0
    for ch in source:
        if ch not in " \t\r\n":
            break
        indent += 4 if ch == "\t" else 1
    out: list[str] = []
    at_start, omitted, i = True, 0, 0
    while i < len(source):
        ch = source[i]
        if at_start and omitted < indent and ch in " \t":
            omitted += 4 if ch == "\t" else 1
        elif ch in "\r\n":
            if ch == "\r" and source[i + 1 : i + 2] == "\n":
                i += 1
            out.append("\n" if ch == "\r" else ch)
            at_start, omitted = True, 0
        else:
            out.append(ch)
            at_start = False
        i += 1
    return "".join(out)


def _shader_source(tok: _Tok) -> str:
    body = tok.text[2:-2]
    i = 0
    while i < len(body) and body[i] == " ":
        i += 1
    if body[i : i + 1] == "\r":
        i += 1
    if body[i : i + 1] == "\n":
        i += 1
    return _remove_indentation(_unescape(body[i:]))


def _parse_element(p: _Parser, type_name: str) -> None:
    scalar, _, count = _TYPES[type_name]
    if count > 1:
        p.expect("word", type_name)
        p.expect("sym", "(")
    for k in range(count):
        if scalar == "bool":
            if p.tok.kind != "word" or p.tok.text not in ("true", "false"):
                raise p.error(f"expected true or false in a {type_name} value")
            p.advance()
        else:
            if p.tok.kind == "sym" and p.tok.text == "-":
                p.advance()
            p.expect("float" if scalar == "float" else "int")
        if k != count - 1:
            p.expect("sym", ",")
    if count > 1:
        p.expect("sym", ")")


def _parse_values(p: _Parser) -> list[DeqpValue]:
    p.expect("word", "values")
    p.expect("sym", "{")
    values = []
    while not (p.tok.kind == "sym" and p.tok.text == "}"):
        storage = p.tok.text
        if p.tok.kind != "word" or storage not in ("input", "output", "uniform"):
            raise p.error("expected input, output or uniform in a values block")
        p.advance()
        type_name = p.tok.text
        if p.tok.kind != "word" or type_name not in _TYPES:
            raise p.error(f"unknown value type {type_name!r}")
        p.advance()
        if p.tok.kind == "word":
            name = p.tok.text
        elif p.tok.kind == "string":
            name = _string_literal(p.tok)
        else:
            raise p.error("expected a value name")
        p.advance()
        p.expect("sym", "=")
        count = 1
        if p.tok.kind == "sym" and p.tok.text == "[":
            p.advance()
            _parse_element(p, type_name)
            while p.tok.kind == "sym" and p.tok.text == "|":
                p.advance()
                _parse_element(p, type_name)
                count += 1
            p.expect("sym", "]")
        else:
            _parse_element(p, type_name)
        p.expect("sym", ";")
        values.append(DeqpValue(storage, type_name, name, count))
    p.expect("sym", "}")
    return values


def _parse_case(p: _Parser, groups: tuple[str, ...]) -> Iterator[DeqpCase]:
    line = p.tok.line
    p.expect("word", "case")
    name = p.tok.text
    p.advance()
    expect, description = "pass", ""
    requirements: list[str] = []
    values: list[DeqpValue] = []
    sources: dict[str, str] = {}
    while not (p.tok.kind == "word" and p.tok.text == "end"):
        word = p.tok.text if p.tok.kind == "word" else ""
        if word == "desc":
            p.advance()
            description = _string_literal(p.expect("string"))
        elif word == "expect":
            p.advance()
            tok = p.expect("word")
            expect = tok.text
            if expect not in EXPECTATIONS:
                raise p.error(f"case {name!r}: unknown expected result {expect!r}", tok.line)
        elif word == "values":
            if values:
                raise p.error(f"case {name!r}: more than one values block")
            values = _parse_values(p)
        elif word in ("both", "vertex", "fragment"):
            p.advance()
            if word in sources:
                raise p.error(f"case {name!r}: more than one {word!r} source")
            sources[word] = _shader_source(p.expect("source"))
        elif word == "version":
            p.advance()
            number = p.expect("int").text
            profile = p.expect("word").text if p.tok.kind == "word" else ""
            if (number, profile) != ("100", "es"):
                raise p.error(
                    f"case {name!r}: version {number} {profile} is not GLSL ES 1.00 "
                    "(only 'version 100 es' cases are GLES2 cases)"
                )
        elif word == "require":
            p.advance()
            req = p.expect("word").text
            if req not in _REQUIREMENTS:
                raise p.error(f"case {name!r}: unsupported requirement {req!r}")
            requirements.append(req)
        else:
            raise p.error(f"case {name!r}: unexpected {p.tok.text!r}")
    p.expect("word", "end")

    def case(suffix: str, kind: str, vertex: str | None, fragment: str | None) -> DeqpCase:
        return DeqpCase(
            file=p.path,
            line=line,
            groups=groups,
            name=name + suffix,
            expect=expect,
            kind=kind,
            requirements=tuple(requirements),
            values=tuple(values),
            vertex_template=vertex,
            fragment_template=fragment,
            description=description,
        )

    if "both" in sources:
        if "vertex" in sources or "fragment" in sources:
            raise p.error(f"case {name!r}: 'both' cannot be mixed with other stages")
        yield case("_vertex", "vertex_only", sources["both"], None)
        yield case("_fragment", "fragment_only", None, sources["both"])
    elif "vertex" in sources and "fragment" in sources:
        yield case("", "complete", sources["vertex"], sources["fragment"])
    else:
        raise p.error(f"case {name!r}: needs a 'both' source or 'vertex' and 'fragment' sources")


def parse_text(text: str, path: str = "<text>") -> list[DeqpCase]:
    """Every case of a ``.test`` file's text, in file order.

    Raises
    ------
    FormatError
        ``text`` is not a str, or on anything the format does not allow; the message names
        the file and line.
    """
    if not isinstance(text, str):
        raise FormatError(
            f"{path}: a .test file's text must be a str (parse_file reads and decodes a file), "
            f"got {type(text).__name__}",
            path=path,
        )
    p = _Parser(text, path)
    p.advance()
    cases: list[DeqpCase] = []
    # groups nest; an explicit stack instead of recursion keeps any nesting depth safe
    stack: list[str] = []
    while True:
        if p.tok.kind == "eof":
            if stack:
                raise p.error(f"group {stack[-1]!r} has no 'end'")
            return cases
        word = p.tok.text if p.tok.kind == "word" else ""
        if word == "case":
            cases.extend(_parse_case(p, tuple(stack)))
        elif word == "group":
            p.advance()
            name = p.tok.text
            p.advance()
            _string_literal(p.expect("string"))
            stack.append(name)
        elif word == "end" and stack:
            p.advance()
            stack.pop()
        elif word == "import":
            raise p.error("'import' of another .test file is not supported")
        else:
            raise p.error(f"unexpected {p.tok.text!r} at the top level")


def parse_file(path: str | os.PathLike[str]) -> list[DeqpCase]:
    """:func:`parse_text` of a ``.test`` file (UTF-8).

    Raises
    ------
    FormatError
        Unreadable, not UTF-8, larger than :data:`~andar_py.limits.MAX_DEQP_FILE_BYTES`, or
        malformed.
    """
    data = read_limited(
        path, what="dEQP .test file", limit=MAX_DEQP_FILE_BYTES, limit_name="MAX_DEQP_FILE_BYTES"
    )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FormatError(f"{os.fspath(path)}: not UTF-8 ({exc})", path=path) from None
    return parse_text(text, os.fspath(path))


# --------------------------------------------------------------------------- judging

#: Why a case is not judged (dEQP's own harness would not count it as a pass or a fail).
SKIP_FULL_SUPPORT = (
    "requires full_glsl_es_100_support: the case uses GLSL ES 1.00 beyond Appendix A, and dEQP "
    "reports a build failure as 'not supported', so either verdict conforms"
)
SKIP_ONLY_ES100 = (
    "requires only_glsl_es_100_support: dEQP passes the case without building it on an "
    "OpenGL ES 3 context"
)
SKIP_DRAW_BUFFERS = (
    "requires exactly_one_draw_buffer: dEQP reports 'not supported' where GL_MAX_DRAW_BUFFERS > 1"
)


@dataclass(frozen=True)
class Judgement:
    """One case's verdict against its expectation.

    ``agrees`` is None when the case is skipped; ``skip`` then says why.
    """

    case: DeqpCase
    outcome: str
    agrees: bool | None
    skip: str = ""


def judge(
    case: DeqpCase, outcome: str, *, es3_context: bool = False, draw_buffers: int = 1
) -> Judgement:
    """Judge a compile + link ``outcome`` (``pass`` / ``compile_fail`` / ``link_fail``) as
    dEQP's harness does.

    Parameters
    ----------
    es3_context : bool
        The implementation is an OpenGL ES 3 context (a real driver here; the validator is
        a GLES2 implementation).
    draw_buffers : int
        Its ``GL_MAX_DRAW_BUFFERS`` (1 for the validator).
    """
    if "only_glsl_es_100_support" in case.requirements and es3_context:
        return Judgement(case, outcome, None, SKIP_ONLY_ES100)
    if "exactly_one_draw_buffer" in case.requirements and draw_buffers > 1:
        return Judgement(case, outcome, None, SKIP_DRAW_BUFFERS)
    expected = case.expected
    agrees = outcome == expected or (expected == "compile_or_link_fail" and outcome != "pass")
    if not agrees and "full_glsl_es_100_support" in case.requirements and outcome != "pass":
        return Judgement(case, outcome, None, SKIP_FULL_SUPPORT)
    return Judgement(case, outcome, agrees)


@dataclass(frozen=True)
class Agreement:
    """How many judged cases agree, and why the others were skipped."""

    judged: int
    agreed: int
    skipped: dict[str, int]
    disagreements: tuple[Judgement, ...]

    @property
    def rate(self) -> float:
        return self.agreed / self.judged if self.judged else 0.0

    def summary(self) -> str:
        """``2,787 of 2,787 judged cases agree (100.00 %); 6 skipped: ...``."""
        text = f"{self.agreed:,} of {self.judged:,} judged cases agree ({100 * self.rate:.2f} %)"
        if self.skipped:
            parts = "; ".join(f"{n} {reason.split(':')[0]}" for reason, n in self.skipped.items())
            text += f"; {sum(self.skipped.values())} skipped ({parts})"
        return text


def agreement(judgements: Iterable[Judgement]) -> Agreement:
    """Count :func:`judge` results."""
    judged = agreed = 0
    skipped: Counter[str] = Counter()
    wrong = []
    for j in judgements:
        if j.agrees is None:
            skipped[j.skip] += 1
            continue
        judged += 1
        if j.agrees:
            agreed += 1
        else:
            wrong.append(j)
    return Agreement(judged, agreed, dict(skipped), tuple(wrong))
