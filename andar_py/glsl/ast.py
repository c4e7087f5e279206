"""Reading glslang's AST dump (``glslangValidator -i``): the tree and the linker objects.

``-i`` prints one node per line as ``<string>:<line><2 spaces per depth><text>``; the
last top-level child, ``Linker Objects``, lists every global variable the stage declares
with its storage, precision, array size and type, e.g.::

    0:?     'u_nm' ( uniform 2-element array of highp 3X3 matrix of float)
    0:?     'v_uv' ( smooth out mediump 2-component vector of float)

That is all the declaration information the packing count and the cost model need, so
no GLSL parser is written here; the types are read from glslang's own spelling.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

from ..errors import ShaderError

__all__ = [
    "AstNode",
    "GlslType",
    "StageAst",
    "Variable",
    "callee",
    "parse_stage_dump",
    "parse_type",
]

Storage = Literal["uniform", "attribute", "varying_out", "varying_in", "other"]

_LOC = re.compile(r"^(-?\d+|[^:\s]+):(\d+|\?)( ?)( *)(.*)$")
_SYMBOL = re.compile(r"^'([^']+)' \((.*)\)$")
_OP = re.compile(r"^(.*?) \((.*)\)$")
_ARRAY_LEN = re.compile(r"(\d+)-element")
_VEC = re.compile(r"^(\d)-component vector of (float|int|bool)\b")
_MAT = re.compile(r"^(\d)X(\d) matrix of float\b")
_PRECISIONS = ("lowp", "mediump", "highp")
_QUALIFIER_WORDS = {
    "uniform",
    "in",
    "out",
    "smooth",
    "flat",
    "noperspective",
    "invariant",
    "temp",
    "global",
    "const",
    "centroid",
}


@dataclass(frozen=True)
class GlslType:
    """A GLSL ES 1.00 type as glslang spells it.

    Attributes
    ----------
    base : str
        ``"float"``, ``"int"``, ``"bool"``, ``"sampler2D"``, ``"samplerCube"`` (or another
        sampler), ``"struct"`` or ``"void"``.
    rows, cols : int
        Vector size in ``rows`` (cols 1), or matrix columns × rows for ``matNxM`` (glslang's
        ``NXM``); scalars are 1 × 1.
    array : int
        Array length, 0 when not an array.
    precision : str
        ``"lowp"``, ``"mediump"``, ``"highp"`` or ``""``.
    fields : tuple of (str, GlslType)
        Struct members, in order.
    """

    base: str
    rows: int = 1
    cols: int = 1
    array: int = 0
    precision: str = ""
    fields: tuple[tuple[str, GlslType], ...] = ()

    @property
    def is_sampler(self) -> bool:
        return self.base.startswith("sampler")

    @property
    def is_matrix(self) -> bool:
        return self.cols > 1

    @property
    def components(self) -> int:
        """Scalar components of one element (a mat3 has 9)."""
        if self.base == "struct":
            return sum(t.components * max(t.array, 1) for _, t in self.fields)
        return self.rows * self.cols

    @property
    def glsl_name(self) -> str:
        """The ESSL spelling (``vec3``, ``mat4``, ``bvec2``, ``sampler2D``, ``struct``)."""
        if self.base == "struct" or self.is_sampler or self.base == "void":
            return self.base
        if self.cols > 1:
            return f"mat{self.cols}" if self.cols == self.rows else f"mat{self.cols}x{self.rows}"
        if self.rows == 1:
            return self.base
        prefix = {"float": "", "int": "i", "bool": "b"}[self.base]
        return f"{prefix}vec{self.rows}"

    def describe(self) -> str:
        """Human-readable spelling, e.g. ``highp vec3[4]``."""
        text = f"{self.precision} {self.glsl_name}".strip()
        return f"{text}[{self.array}]" if self.array else text


def _split_top(text: str, sep: str = ",") -> list[str]:
    out, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == sep and depth == 0:
            out.append(text[start:i])
            start = i + 1
    out.append(text[start:])
    return [p.strip() for p in out if p.strip()]


MAX_TYPE_NESTING = 64  # structures inside structures in one type (real shaders: under 4)


def _nesting(text: str) -> int:
    depth = worst = 0
    for ch in text:
        if ch == "{":
            depth += 1
            worst = max(worst, depth)
        elif ch == "}":
            depth -= 1
    return worst


def parse_type(text: str) -> tuple[GlslType, tuple[str, ...]]:
    """Parse glslang's type text (what is inside the parentheses) into (type, qualifiers).

    Examples: ``"uniform 2-element array of highp 3X3 matrix of float"``,
    ``"smooth in highp 3-component vector of float"``, ``"uniform lowp sampler2D"``,
    ``"uniform structure{ global highp 3-component vector of float dir,  global highp float k}"``.

    Raises
    ------
    ShaderError
        Structures nest deeper than :data:`MAX_TYPE_NESTING` levels in one type.
    """
    text = text.split(", operation at ")[0].strip()
    if "{" in text and _nesting(text) > MAX_TYPE_NESTING:
        raise ShaderError(
            f"a structure type nests {_nesting(text)} structures deep, beyond "
            f"andar_py.glsl.ast.MAX_TYPE_NESTING = {MAX_TYPE_NESTING}"
        )
    struct_fields: tuple[tuple[str, GlslType], ...] = ()
    brace = text.find("structure{")
    if brace >= 0:
        end = text.rfind("}")
        inner = text[brace + len("structure{") : end]
        members = []
        for member in _split_top(inner):
            mtype_text, _, mname = member.rpartition(" ")
            mtype, _ = parse_type(mtype_text)
            members.append((mname, mtype))
        struct_fields = tuple(members)
        text = text[:brace] + "structure" + text[end + 1 :]
    words = text.split()
    qualifiers: list[str] = []
    precision = ""
    array = 0
    rest: list[str] = []
    i = 0
    while i < len(words):
        w = words[i]
        if not rest and w in _QUALIFIER_WORDS:
            qualifiers.append(w)
        elif w in _PRECISIONS:
            precision = w
        elif m := _ARRAY_LEN.fullmatch(w):
            array = int(m.group(1))
            # skip "array of"
            while i < len(words) and words[i] != "of":
                i += 1
        elif not rest and w not in ("structure",) and _looks_builtin_qualifier(w, words, i):
            qualifiers.append(w)
        else:
            rest.append(w)
        i += 1
    body = " ".join(rest)
    if body.startswith("structure") or struct_fields:
        return GlslType("struct", array=array, precision=precision, fields=struct_fields), tuple(
            qualifiers
        )
    m = _VEC.match(body)
    if m:
        return GlslType(m.group(2), rows=int(m.group(1)), array=array, precision=precision), tuple(
            qualifiers
        )
    m = _MAT.match(body)
    if m:
        cols, rows = int(m.group(1)), int(m.group(2))
        return GlslType("float", rows=rows, cols=cols, array=array, precision=precision), tuple(
            qualifiers
        )
    base = body.split()[0] if body else "void"
    return GlslType(base, array=array, precision=precision), tuple(qualifiers)


_TYPE_HEADS = {"float", "int", "bool", "void", "structure"}


def _looks_builtin_qualifier(word: str, words: list[str], i: int) -> bool:
    # Built-ins print their own storage name first, e.g. "gl_Position highp 4-component ..."
    # or "fragColor mediump 4-component ...": any word before the precision / type that is
    # not itself a type head is a qualifier.
    if word in _TYPE_HEADS or word.startswith("sampler") or word[0].isdigit():
        return False
    return any(w in _PRECISIONS or w in _TYPE_HEADS or w[0].isdigit() for w in words[i + 1 :])


@dataclass
class AstNode:
    """One line of the ``-i`` dump: location, depth, text, parsed type and children."""

    string: int
    line: int  # 0 when glslang printed "?"
    depth: int
    text: str
    children: list[AstNode] = field(default_factory=list)

    @cached_property
    def symbol(self) -> str | None:
        """The variable name for a symbol node (``'name' ( ... )``), else None."""
        m = _SYMBOL.match(self.text)
        return m.group(1) if m else None

    @cached_property
    def op(self) -> str:
        """The operation text without its type, e.g. ``"add"``, ``"texture"``."""
        if self.text.startswith("'"):
            return "symbol"
        m = _OP.match(self.text)
        return m.group(1) if m else self.text

    @cached_property
    def type(self) -> GlslType | None:
        m = _SYMBOL.match(self.text) or _OP.match(self.text)
        if not m:
            return None
        return parse_type(m.group(2))[0]

    def walk(self) -> Iterator[AstNode]:
        """This node and every node below it, depth first (iterative: any depth is safe)."""
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children))


@dataclass(frozen=True)
class Variable:
    """A global variable of one stage, from the ``Linker Objects`` list.

    Attributes
    ----------
    name : str
    type : GlslType
    storage : {"uniform", "attribute", "varying_out", "varying_in", "other"}
    used : bool
        Statically used: referenced anywhere in the stage's code (GLSL ES 1.00 Appendix A
        §7 counts only those).
    first_line : (int, int)
        (source string, line) of the first reference in the code, (0, 0) if unused.
    """

    name: str
    type: GlslType
    storage: Storage
    used: bool
    first_line: tuple[int, int] = (0, 0)


@dataclass
class StageAst:
    """A parsed ``-i`` dump of one stage: the code tree and its global variables."""

    root: AstNode
    variables: tuple[Variable, ...]
    references: dict[str, tuple[int, int]]
    version: str = "100"

    def functions(self) -> dict[str, AstNode]:
        """Function definitions by glslang's mangled name (``main(``, ``f(f1;``)."""
        out = {}
        for node in self.root.children:
            if node.text.startswith("Function Definition: "):
                name = node.text[len("Function Definition: ") :]
                name = name.rsplit(" (", 1)[0].strip()
                out[name] = node
        return out

    @cached_property
    def call_graph(self) -> dict[str, tuple[str, ...]]:
        """The static call graph: for each function defined here (mangled name), the functions
        defined here that its body calls, each once, in the order of their first call.

        Read by the recursion rule (:mod:`.language`) and the cost model (:mod:`.opcount`).
        """
        functions = self.functions()
        graph: dict[str, tuple[str, ...]] = {}
        for name, node in functions.items():
            called = (callee(n) for n in node.walk())
            graph[name] = tuple(dict.fromkeys(c for c in called if c in functions))
        return graph


_CALL = "Function Call: "


def callee(node: AstNode) -> str | None:
    """The mangled name a ``Function Call:`` node calls (``"f(f1;"``), None for other nodes."""
    if not node.text.startswith(_CALL):
        return None
    return node.text[len(_CALL) :].rsplit(" (", 1)[0].strip()


def _parse_lines(lines: list[str], renames: Mapping[str, str]) -> AstNode:
    root = AstNode(0, 0, -1, "<root>")
    stack = [root]
    for raw in lines:
        for spelled, name in renames.items():
            raw = raw.replace(spelled, name)
        m = _LOC.match(raw)
        if not m:
            continue
        string_text, line_text, gap, spaces, text = m.groups()
        if not text:
            continue
        string = int(string_text) if string_text.lstrip("-").isdigit() else 0
        line = int(line_text) if line_text.isdigit() else 0
        # "0:?" is followed by one extra space before the indentation.
        depth = len(spaces) // 2 if line_text == "?" else (len(gap) + len(spaces)) // 2
        node = AstNode(string, line, depth, text)
        while stack and stack[-1].depth >= depth:
            stack.pop()
        stack[-1].children.append(node)
        stack.append(node)
    return root


def _storage(qualifiers: tuple[str, ...], stage: str) -> Storage:
    if "uniform" in qualifiers:
        return "uniform"
    if "in" in qualifiers:
        return "attribute" if stage == "vertex" else "varying_in"
    if "out" in qualifiers:
        return "varying_out"
    return "other"


def parse_stage_dump(
    lines: list[str], stage: str, *, renames: Mapping[str, str] | None = None
) -> StageAst:
    """Parse the ``-i`` lines of one stage (from ``Shader version:`` to its end).

    ``renames`` maps identifiers as glslang was given them back to the shader's own.
    """
    root = _parse_lines(lines, renames or {})
    seq = root.children[0] if root.children else AstNode(0, 0, 0, "Sequence")
    linker = None
    code: list[AstNode] = []
    for node in seq.children:
        if node.text == "Linker Objects":
            linker = node
        else:
            code.append(node)
    references: dict[str, tuple[int, int]] = {}
    for top in code:
        for node in top.walk():
            name = node.symbol
            if name and name not in references:
                references[name] = (node.string, node.line)
    variables = []
    for node in linker.children if linker else []:
        m = _SYMBOL.match(node.text)
        if not m:
            continue
        gtype, quals = parse_type(m.group(2))
        name = m.group(1)
        variables.append(
            Variable(
                name=name,
                type=gtype,
                storage=_storage(quals, stage),
                used=name in references,
                first_line=references.get(name, (0, 0)),
            )
        )
    return StageAst(AstNode(0, 0, 0, "Sequence", code), tuple(variables), references)
