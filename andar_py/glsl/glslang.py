"""Running glslang on preprocessed stages: its input, its resource table, batches, its output.

glslang is the Khronos reference front end; the validator uses it for the grammar and the
semantic rules of GLSL ES 1.00 (types, overloads, l-values, constant expressions, built-ins) and
for the AST that the packing count and the cost model read. It is given the token stream of
:mod:`andar_py.glsl.preprocessor` — written out as text with ``#line`` directives, so every
message keeps the shader's own (source string, line) — and three things in that text differ
from the shader, each because glslang's rule is not GLSL ES 1.00's:

* identifiers that GLSL ES 1.00 does not reserve but glslang reserves for later GLSL versions
  (:data:`GLSLANG_RESERVED`: ``case``, ``active``, ``filter``, ``samplerCubeArray``, ...) are
  renamed (§3.7 lists every ES 1.00 keyword and reserved word; these are not among them), and
  renamed back in glslang's messages;
* a ``for`` header whose loop expression is ``++i`` / ``--i`` is given to glslang as ``i++`` /
  ``i--``: glslang's Appendix A §4 check accepts only the postfix spelling, while the prefix one
  steps the index identically and is accepted by drivers, ANGLE and the conformance tests;
* a unary ``+`` is given as ``- -``: glslang accepts ``+s`` on a structure (or a ``bool``),
  which §5.7 / §5.9 forbid; ``- -x`` has the operand rules and the value of ``+x``;
* in a constant expression (a ``const`` or global initializer, an array size), a sequence
  ``(a, b)`` whose left operands are constant is given as ``(b)``: §5.10 makes "an expression
  formed by an operator on operands that are constant expressions" constant, the sequence
  operator included (GLSL ES 3.00 later excluded it, and glslang applies that to 1.00 too).
  The value of a sequence is its right-most operand (§5.9).

Stages are compiled in batches — one ``glslangValidator -i <profile>.conf a.vert b.frag ...``
per profile and batch, without ``-l``, because glslang links every file it is given into one
program — and the results are cached by (input text, resource table). What glslang's linker
would add (static recursion, a missing ``main``, varying types) the validator checks itself
(:mod:`andar_py.glsl.language`).
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import tempfile
import threading
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._atomic import commit_section
from .._io import write_text_atomic
from ..errors import ShaderError
from ..limits import MAX_EXPRESSION_DEPTH
from ..profiles.rules import Rule
from .ast import StageAst, parse_stage_dump
from .checks import limit
from .lexer import Token, TokenKind
from .preprocessor import Preprocessed

__all__ = [
    "APPENDIX_A_SWITCHES",
    "ES2_DRAW_BUFFERS",
    "GLSLANG_RESERVED",
    "GlslangInput",
    "RawDiagnostic",
    "StageResult",
    "classify",
    "clear_cache",
    "compile_stages",
    "explain",
    "glslang_config",
    "glslang_input",
]

APPENDIX_A_SWITCHES = (
    "nonInductiveForLoops",
    "whileLoops",
    "doWhileLoops",
    "generalUniformIndexing",
    "generalAttributeMatrixVectorIndexing",
    "generalVaryingIndexing",
    "generalSamplerIndexing",
    "generalVariableIndexing",
    "generalConstantMatrixVectorIndexing",
)

#: Words glslang (13.x) rejects as identifiers in an ES 1.00 shader although GLSL ES 1.00
#: §3.7 neither makes them keywords nor reserves them: later-GLSL keywords and glslang's
#: own reserved set. Found by compiling ``float <word> = 1.0;`` for every keyword glslang
#: knows; ``tests/glsl/test_glslang_input.py`` re-checks the list against the installed
#: glslang.
GLSLANG_RESERVED = frozenset(
    {
        "active", "case", "common", "filter", "partition", "tileImageEXT",
        "samplerCubeArray", "samplerCubeArrayShadow", "isamplerCubeArray", "usamplerCubeArray",
    }
)  # fmt: skip

# glslang resource key -> profile limit key (ES 2.0 names without GL_)
_CONF_FROM_LIMITS = {
    "MaxVertexAttribs": "MAX_VERTEX_ATTRIBS",
    "MaxVertexUniformVectors": "MAX_VERTEX_UNIFORM_VECTORS",
    "MaxFragmentUniformVectors": "MAX_FRAGMENT_UNIFORM_VECTORS",
    "MaxVaryingVectors": "MAX_VARYING_VECTORS",
    "MaxVertexTextureImageUnits": "MAX_VERTEX_TEXTURE_IMAGE_UNITS",
    "MaxTextureImageUnits": "MAX_TEXTURE_IMAGE_UNITS",
    "MaxCombinedTextureImageUnits": "MAX_COMBINED_TEXTURE_IMAGE_UNITS",
}
_CONF_COMPONENTS = {
    "MaxVertexUniformComponents": "MAX_VERTEX_UNIFORM_VECTORS",
    "MaxFragmentUniformComponents": "MAX_FRAGMENT_UNIFORM_VECTORS",
    "MaxVaryingFloats": "MAX_VARYING_VECTORS",
    "MaxVaryingComponents": "MAX_VARYING_VECTORS",
}
ES2_DRAW_BUFFERS = 1  # gl_MaxDrawBuffers without GL_EXT_draw_buffers
_BATCH_STAGES = 400  # stages per glslangValidator run (one process, one resource table)
_PARALLEL_RUNS = max(2, min(4, os.cpu_count() or 2))  # glslang processes at once


def profile_key(profile: Any) -> tuple[Any, ...]:
    """What of a profile changes a verdict (name, limits, extensions, fragment highp)."""
    return (
        profile.name,
        tuple(sorted((str(k), int(v)) for k, v in profile.limits.items())),
        tuple(sorted(profile.extensions)),
        bool(profile.fragment_highp),
        str(getattr(profile, "gpu_name", "")),
    )


# --------------------------------------------------------------------------- resource table

_workdir_lock = threading.Lock()
_workdir: tempfile.TemporaryDirectory[str] | None = None


def scratch() -> Path:
    """The process's scratch folder for glslang input files (removed at exit)."""
    global _workdir
    with _workdir_lock:
        if _workdir is None:
            # A stop signal between making the folder and registering its removal would leak
            # it: the pair runs as one step (the signal is raised right after).
            with commit_section():
                _workdir = tempfile.TemporaryDirectory(prefix="andar-glslang-")
        return Path(_workdir.name)


def glslang_config(profile: Any) -> str:
    """The glslang resource table (``.conf`` text) for ``profile``.

    Starts from glslang's complete ``-c`` table, so every key is present (a key left out of a
    custom table becomes 0), overrides the ``Max*`` values with the profile's limits and sets
    the nine Appendix A switches to 0, so that glslang enforces the loop (§4) and indexing (§5)
    limitations.
    """
    overrides = {conf_key: limit(profile, key) for conf_key, key in _CONF_FROM_LIMITS.items()}
    for conf_key, limit_key in _CONF_COMPONENTS.items():
        overrides[conf_key] = 4 * limit(profile, limit_key)
    return _resource_table(overrides)


def _resource_table(overrides: Mapping[str, int]) -> str:
    """glslang's complete ``-c`` table with ``overrides``, one draw buffer and the nine
    Appendix A switches at 0 (the ``.conf`` text)."""
    from ._tool import default_config

    values = dict(default_config())
    values.update(overrides)
    values["MaxDrawBuffers"] = ES2_DRAW_BUFFERS
    for switch in APPENDIX_A_SWITCHES:
        values[switch] = 0
    return "".join(f"{k} {v}\n" for k, v in values.items())


_conf_lock = threading.Lock()
_conf_paths: dict[tuple[Any, ...], Path] = {}


def conf_path(profile: Any) -> Path:
    """A file holding :func:`glslang_config` of ``profile`` (written once per process)."""
    key = profile_key(profile)
    with _conf_lock:
        path = _conf_paths.get(key)
        if path is None or not path.exists():
            text = glslang_config(profile)
            digest = hashlib.sha1(text.encode()).hexdigest()[:12]
            path = scratch() / f"{re.sub(r'[^A-Za-z0-9_-]', '_', profile.name)}-{digest}.conf"
            write_text_atomic(path, text)
            _conf_paths[key] = path
        return path


# --------------------------------------------------------------------------- the input


@dataclass(frozen=True)
class GlslangInput:
    """One stage as glslang is given it.

    Attributes
    ----------
    stage : {"vertex", "fragment"}
    text : str
    name : str
        The shader file (for messages).
    renames : dict
        glslang spelling -> the shader's identifier (see :data:`GLSLANG_RESERVED`).
    prefix_loops : tuple of (int, int)
        (string, line) of each ``for`` header whose ``++i`` / ``--i`` was given as postfix.
    unary_plus : frozenset of (int, int)
        (string, line) of each unary ``+`` given as ``- -``.
    """

    stage: str
    text: str
    renames: Mapping[str, str] = field(default_factory=dict)
    prefix_loops: tuple[tuple[int, int], ...] = ()
    unary_plus: frozenset[tuple[int, int]] = frozenset()
    name: str = ""  # the shader's file, for messages


_OPERAND_END = frozenset({")", "]"})


def _rename_prefix(tokens: Sequence[Token]) -> str:
    prefix = "andar_es100_"
    names = {t.text for t in tokens if t.kind is TokenKind.IDENT}
    while any(n.startswith(prefix) for n in names):
        prefix = prefix + "x_"
    return prefix


def _prefix_loop_rewrites(tokens: Sequence[Token]) -> dict[int, tuple[int, int]]:
    """{index of the '++'/'--' token: index of its identifier} for ``for (...; ...; ++i)``."""
    swaps: dict[int, tuple[int, int]] = {}
    n = len(tokens)
    for i, tok in enumerate(tokens):
        if tok.kind is not TokenKind.IDENT or tok.text != "for":
            continue
        if i + 1 >= n or tokens[i + 1].text != "(":
            continue
        depth, semis, j = 0, [], i + 1
        while j < n:
            text = tokens[j].text
            if text in ("(", "[", "{"):
                depth += 1
            elif text in (")", "]", "}"):
                depth -= 1
                if depth == 0:
                    break
            elif text == ";" and depth == 1:
                semis.append(j)
            j += 1
        if j >= n or len(semis) != 2:
            continue
        clause = list(range(semis[1] + 1, j))
        if (
            len(clause) == 2
            and tokens[clause[0]].text in ("++", "--")
            and tokens[clause[1]].kind is TokenKind.IDENT
        ):
            swaps[clause[0]] = (clause[1], i)
    return swaps


# what may appear in a constant expression besides literals and const variables (§5.10):
# constructors and the built-in functions other than the texture lookups
_CONSTANT_CALLS = frozenset(
    """float int bool vec2 vec3 vec4 ivec2 ivec3 ivec4 bvec2 bvec3 bvec4 mat2 mat3 mat4
    radians degrees sin cos tan asin acos atan pow exp log exp2 log2 sqrt inversesqrt abs sign
    floor ceil fract mod min max clamp mix step smoothstep length distance dot cross normalize
    faceforward reflect refract matrixCompMult lessThan lessThanEqual greaterThan
    greaterThanEqual equal notEqual any all not true false""".split()
)
_TYPE_WORDS = frozenset(
    "float int bool void vec2 vec3 vec4 ivec2 ivec3 ivec4 bvec2 bvec3 bvec4 mat2 mat3 mat4 "
    "sampler2D samplerCube".split()
)
_SIDE_EFFECTS = frozenset(
    {"=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=", "^=", "|=", "++", "--"}
)


def _const_names(tokens: Sequence[Token]) -> tuple[set[str], set[str]]:
    """Names declared ``const`` anywhere, and structure names (their constructors)."""
    consts: set[str] = set()
    structs: set[str] = set()
    for i, tok in enumerate(tokens):
        if tok.text == "struct" and i + 1 < len(tokens) and tokens[i + 1].kind is TokenKind.IDENT:
            structs.add(tokens[i + 1].text)
        if tok.text != "const":
            continue
        depth = 0
        expect_name = False
        for j in range(i + 1, len(tokens)):
            text = tokens[j].text
            if text in ("(", "[", "{"):
                depth += 1
            elif text in (")", "]", "}"):
                depth -= 1
            if depth < 0 or (depth == 0 and text == ";"):
                break
            if depth == 0 and text == ",":
                expect_name = True
            elif depth == 0 and tokens[j].kind is TokenKind.IDENT:
                nxt = tokens[j + 1].text if j + 1 < len(tokens) else ""
                if expect_name or nxt in ("=", "[", ";", ","):
                    consts.add(text)
                    expect_name = False
    return consts, structs


def _is_constant(part: Sequence[Token], known: set[str]) -> bool:
    for k, tok in enumerate(part):
        if tok.text in _SIDE_EFFECTS:
            return False
        if tok.kind is TokenKind.IDENT and tok.text not in known:
            if not (k > 0 and part[k - 1].text == "."):  # a field or swizzle name
                return False
    return bool(part)


def _constant_contexts(tokens: Sequence[Token], structs: set[str]) -> list[tuple[int, int]]:
    """[start, end) token ranges that must be constant: global and const initializers, and
    array sizes in declarations."""
    ranges: list[tuple[int, int]] = []
    braces = 0
    statement_const = False
    n = len(tokens)
    for i, tok in enumerate(tokens):
        text = tok.text
        if text == "{":
            braces += 1
        elif text == "}":
            braces -= 1
        elif text == ";":
            statement_const = False
        elif text == "const":
            statement_const = True
        if text == "=" and (braces == 0 or statement_const):
            depth, j = 0, i + 1
            while j < n:
                t = tokens[j].text
                if t in ("(", "[", "{"):
                    depth += 1
                elif t in (")", "]", "}"):
                    depth -= 1
                if depth < 0 or (depth == 0 and t in (";", ",")):
                    break
                j += 1
            ranges.append((i + 1, j))
        elif (
            text == "["
            and i >= 2
            and tokens[i - 1].kind is TokenKind.IDENT
            and (tokens[i - 2].text in _TYPE_WORDS or tokens[i - 2].text in structs)
        ):
            depth, j = 1, i + 1
            while j < n and depth:
                depth += {"[": 1, "]": -1}.get(tokens[j].text, 0)
                j += 1
            ranges.append((i + 1, j - 1))
    return ranges


def _constant_sequences(tokens: Sequence[Token]) -> set[int]:
    """Indices of the tokens to leave out so that ``(a, b)`` reads ``(b)`` in constant
    expressions whose left operands are constant."""
    consts, structs = _const_names(tokens)
    known = consts | structs | _CONSTANT_CALLS
    drop: set[int] = set()
    for start, end in _constant_contexts(tokens, structs):
        for i in range(start, end):
            if tokens[i].text != "(" or (
                i > 0
                and (tokens[i - 1].kind is TokenKind.IDENT or tokens[i - 1].text in _TYPE_WORDS)
            ):
                continue  # a call's or a constructor's argument list, not a sequence
            depth, j, commas = 1, i + 1, []
            while j < end and depth:
                t = tokens[j].text
                if t in ("(", "["):
                    depth += 1
                elif t in (")", "]"):
                    depth -= 1
                elif t == "," and depth == 1:
                    commas.append(j)
                j += 1
            if not commas:
                continue
            bounds = [i, *commas]
            parts = [tokens[a + 1 : b] for a, b in zip(bounds, commas)]
            if all(_is_constant(part, known) for part in parts):
                drop.update(range(i + 1, commas[-1] + 1))
    return drop


def _depth_bound(tokens: Sequence[Token]) -> tuple[int, Token | None]:
    """An upper bound on glslang's parse and AST depth: open blocks, plus, in one statement, its
    operators and its deepest bracket nesting."""
    worst, where = 0, None
    blocks = ops = brackets = deepest = 0
    for tok in tokens:
        text = tok.text
        if text == "{":
            blocks, ops, brackets, deepest = blocks + 1, 0, 0, 0
        elif text == "}":
            blocks, ops, brackets, deepest = max(blocks - 1, 0), 0, 0, 0
        elif text == ";":
            ops = brackets = deepest = 0
        elif text in ("(", "["):
            brackets += 1
            deepest = max(deepest, brackets)
        elif text in (")", "]"):
            brackets = max(brackets - 1, 0)
        elif tok.kind is TokenKind.OP and text != ",":
            ops += 1
        if blocks + ops + deepest > worst:
            worst, where = blocks + ops + deepest, tok
    return worst, where


def glslang_input(pp: Preprocessed, stage: str, profile: Any, *, name: str) -> GlslangInput:
    """The text glslang compiles for a preprocessed stage (see the module docstring).

    Raises
    ------
    ShaderError
        The stage nests deeper than :data:`~andar_py.limits.MAX_EXPRESSION_DEPTH` (glslang's
        AST dump grows with the square of the depth).
    """
    tokens = pp.tokens
    depth, where = _depth_bound(tokens)
    if depth > MAX_EXPRESSION_DEPTH:
        place = f"{name}:{where.line}" if where is not None else name
        raise ShaderError(
            f"{place}: blocks and operators nest up to {depth} deep in one statement, beyond "
            f"andar_py.limits.MAX_EXPRESSION_DEPTH = {MAX_EXPRESSION_DEPTH}",
            path=name,
        )
    prefix = _rename_prefix(tokens)
    swaps = _prefix_loop_rewrites(tokens)
    dropped = _constant_sequences(tokens)
    lines: list[str] = []
    if pp.version is not None:
        lines.append(f"#version {pp.version}")
    exts = set(profile.extensions)
    for ext in pp.extensions:
        if ext.name == "all" or ext.name in exts:
            lines.append(f"#extension {ext.name} : {ext.behavior}")
    renames: dict[str, str] = {}
    prefix_loops: list[tuple[int, int]] = []
    unary_plus: set[tuple[int, int]] = set()
    out: list[str] = []
    at: tuple[int, int] | None = None
    operand_before = False
    skip = -1
    for i, tok in enumerate(tokens):
        loc = (tok.string, tok.line)
        if loc != at:
            if out:
                lines.append(" ".join(out))
                out = []
            if at is None or loc != (at[0], at[1] + 1):
                lines.append(f"#line {loc[1]} {loc[0]}")
            at = loc
        text = tok.text
        if i == skip or i in dropped:
            operand_before = operand_before if i in dropped else True
            continue
        if i in swaps:
            ident, for_index = swaps[i]
            out.append(f"{_spelled(tokens[ident].text, prefix, renames)} {text}")
            prefix_loops.append((tokens[for_index].string, tokens[for_index].line))
            skip = ident
            continue
        if tok.kind is TokenKind.IDENT:
            out.append(_spelled(text, prefix, renames))
            operand_before = text not in ("return",)
        elif tok.kind is TokenKind.NUMBER:
            out.append(text)
            operand_before = True
        else:
            if text == "+" and not operand_before:
                out.append("- -")
                unary_plus.add(loc)
            else:
                out.append(text)
            if text in ("++", "--"):
                pass  # postfix keeps "operand before"; prefix keeps "no operand" -- unchanged
            else:
                operand_before = text in _OPERAND_END
    if out:
        lines.append(" ".join(out))
    return GlslangInput(
        stage, "\n".join(lines) + "\n", renames, tuple(prefix_loops), frozenset(unary_plus), name
    )


def _spelled(text: str, prefix: str, renames: dict[str, str]) -> str:
    if text in GLSLANG_RESERVED:
        renames[prefix + text] = text
        return prefix + text
    return text


# --------------------------------------------------------------------------- the output

_DIAG = re.compile(r"^(ERROR|WARNING): (.+?):(\d+): '(.*?)' : ?(.*)$")
_SKIP = (
    re.compile(r"^ERROR: \d+ compilation errors?\."),
    re.compile(r"^ERROR: node is still EOpNull!"),
)


@dataclass(frozen=True)
class RawDiagnostic:
    """One glslang message, located at the shader's (source string, line)."""

    severity: str  # "error" or "warning"
    string: int
    line: int
    token: str
    message: str
    stage: str


@dataclass(frozen=True)
class StageResult:
    """glslang's answer for one stage: its messages and, when it compiled, its AST."""

    diagnostics: tuple[RawDiagnostic, ...]
    ast: StageAst | None


def _restore(text: str, renames: Mapping[str, str]) -> str:
    for glslang_name, source_name in renames.items():
        text = text.replace(glslang_name, source_name)
    return text


def _parse_section(body: list[str], inp: GlslangInput) -> StageResult:
    diags: list[RawDiagnostic] = []
    failed = False
    ast_start = None
    for i, line in enumerate(body):
        if line.startswith("Shader version:") and ast_start is None:
            ast_start = i
            continue
        if ast_start is not None:
            continue
        m = _DIAG.match(line)
        if m and not any(p.match(line) for p in _SKIP):
            sev, where, lno, token, message = m.groups()
            message = message.strip()
            if message == "compilation terminated":
                continue
            if sev == "ERROR":
                failed = True
            if token == "#extension":
                continue  # the preprocessor and the device checks own #extension
            string = int(where) if where.lstrip("-").isdigit() else 0
            diags.append(
                RawDiagnostic(
                    sev.lower(),
                    string,
                    int(lno),
                    _restore(token, inp.renames),
                    _restore(message, inp.renames),
                    inp.stage,
                )
            )
        elif line.startswith("ERROR:") and not any(p.match(line) for p in _SKIP):
            failed = True
            text = _restore(line[len("ERROR:") :].strip(), inp.renames)
            diags.append(RawDiagnostic("error", 0, 0, "", text, inp.stage))
    ast = None
    if ast_start is not None and not failed:
        version = body[ast_start].split(":", 1)[1].strip()
        ast = parse_stage_dump(body[ast_start + 1 :], inp.stage, renames=inp.renames)
        ast.version = version
    return StageResult(tuple(diags), ast)


def _run_batch(inputs: Sequence[GlslangInput], conf: Path) -> list[StageResult]:
    """One glslangValidator process for ``inputs`` (same resource table)."""
    from . import _tool

    names: list[str] = []
    folder: Path | None = None
    try:
        with commit_section():  # the folder is made and handed to the finally as one step
            folder = Path(tempfile.mkdtemp(prefix="run-", dir=scratch()))
        for i, inp in enumerate(inputs):
            name = f"s{i:04d}.{'vert' if inp.stage == 'vertex' else 'frag'}"
            write_text_atomic(folder / name, inp.text)
            names.append(name)
        rc, out = _tool.run_glslang(["-i", str(conf), *names], cwd=folder)
    finally:
        if folder is not None:
            shutil.rmtree(folder, ignore_errors=True)
    sections: dict[str, list[str]] = {}
    current: list[str] | None = None
    wanted = set(names)
    for line in out.splitlines():
        if line in wanted and line not in sections:
            current = sections.setdefault(line, [])
            continue
        if current is not None:
            current.append(line)
    missing = [n for n in names if n not in sections]
    if missing:
        if len(inputs) == 1:
            raise ShaderError(
                f"{inputs[0].name}: glslangValidator gave no result for this {inputs[0].stage} "
                f"stage (exit status {rc}; reinstall it with: {_tool.INSTALL_HINT}): "
                f"{out.strip()[-300:]!r}",
                path=inputs[0].name or None,
            )
        # a crash part-way: split the batch so the stage that crashes is reported alone
        half = len(inputs) // 2
        return _run_batch(inputs[:half], conf) + _run_batch(inputs[half:], conf)
    return [_parse_section(sections[n], inp) for n, inp in zip(names, inputs)]


_cache_lock = threading.Lock()
_cache: dict[tuple[str, str, Path], StageResult] = {}


def clear_cache() -> None:
    """Forget cached glslang results."""
    with _cache_lock:
        _cache.clear()


_NEUTRAL: list[Path] = []


def _neutral_conf() -> Path:
    """The resource table for stages that read no ``gl_Max*`` constant: glslang's defaults with
    the Appendix A switches off and one draw buffer. glslang's verdict on GLSL ES 1.00 depends
    on a profile's limits only through those built-in constants (the resource counts are the
    project's checks), so such a stage compiles once for every profile."""
    with _conf_lock:
        if not _NEUTRAL or not _NEUTRAL[0].exists():
            path = scratch() / "neutral.conf"
            write_text_atomic(path, _resource_table({}))
            _NEUTRAL[:] = [path]
        return _NEUTRAL[0]


def _conf_for(inp: GlslangInput, profile: Any) -> Path:
    return conf_path(profile) if "gl_Max" in inp.text else _neutral_conf()


def compile_stages(jobs: Sequence[tuple[GlslangInput, Any]]) -> list[StageResult]:
    """glslang's result for each (input, profile): batched, run in parallel, cached."""
    keys = [(inp.stage, inp.text, _conf_for(inp, profile)) for inp, profile in jobs]
    with _cache_lock:
        todo: dict[Path, dict[tuple[str, str, Path], GlslangInput]] = {}
        for key, (inp, _) in zip(keys, jobs):
            if key not in _cache:
                todo.setdefault(key[2], {})[key] = inp
    batches = []
    for conf, group in todo.items():
        items = list(group.items())
        # at least two batches when there is work for two processes (two cores here)
        size = min(_BATCH_STAGES, max(8, -(-len(items) // _PARALLEL_RUNS)))
        for start in range(0, len(items), size):
            batches.append((conf, items[start : start + size]))
    if batches:
        # even split: a shipped-shader run has one small batch per profile
        def run(batch: tuple[Path, list[tuple[Any, GlslangInput]]]) -> None:
            conf, items = batch
            results = _run_batch([inp for _, inp in items], conf)
            with _cache_lock:
                for (key, _), result in zip(items, results):
                    _cache[key] = result

        if len(batches) == 1:
            run(batches[0])
        else:
            with ThreadPoolExecutor(max_workers=min(_PARALLEL_RUNS, len(batches))) as pool:
                list(pool.map(run, batches))
    with _cache_lock:
        return [_cache[key] for key in keys]


# --------------------------------------------------------------------------- classification

_VERTEX_ONLY_LOOKUPS = {"texture2DLod", "texture2DProjLod", "textureCubeLod"}
_FRAGMENT_ONLY_LOOKUPS = {"dFdx", "dFdy", "fwidth"}
_BIAS_LOOKUPS = {"texture2D", "texture2DProj", "textureCube"}
EXTENSION_LOOKUPS = {
    "texture2DLodEXT": "GL_EXT_shader_texture_lod",
    "texture2DProjLodEXT": "GL_EXT_shader_texture_lod",
    "textureCubeLodEXT": "GL_EXT_shader_texture_lod",
    "texture2DGradEXT": "GL_EXT_shader_texture_lod",
    "texture2DProjGradEXT": "GL_EXT_shader_texture_lod",
    "textureCubeGradEXT": "GL_EXT_shader_texture_lod",
}


def classify(raw: RawDiagnostic) -> Rule:
    """The :class:`Rule` a glslang message reports."""
    msg, token = raw.message, raw.token
    if "loops not available" in msg or "inductive" in msg or "loop index" in msg:
        return Rule.LOOP
    if "Non-constant-index-expression" in msg:
        return Rule.INDEX
    if "default precision qualifier" in msg:
        return Rule.DEFAULT_PRECISION
    if "required extension not requested" in msg:
        return Rule.EXTENSION_NOT_ENABLED
    if token == "#version" or ("version" in token.lower() and "not supported" in msg):
        return Rule.VERSION
    if token in ("-", "+", "++", "--") and "wrong operand type" in msg and "structure" in msg:
        return Rule.UNARY_OPERAND
    if "no matching overloaded function found" in msg:
        if raw.stage == "fragment" and token in _VERTEX_ONLY_LOOKUPS:
            return Rule.LOOKUP_STAGE
        if raw.stage == "vertex" and token in (_FRAGMENT_ONLY_LOOKUPS | _BIAS_LOOKUPS):
            return Rule.LOOKUP_STAGE
        if token in EXTENSION_LOOKUPS:
            return Rule.EXTENSION_NOT_ENABLED
    if raw.stage == "vertex" and token in _FRAGMENT_ONLY_LOOKUPS:
        return Rule.LOOKUP_STAGE
    return Rule.GLSLANG


def explain(raw: RawDiagnostic, rule: Rule, inp: GlslangInput | None = None) -> str:
    """glslang's message, with the specification's reason where glslang's is cryptic."""
    text = f"'{raw.token}': {raw.message}" if raw.token else raw.message
    if rule is Rule.LOOKUP_STAGE and raw.token in _VERTEX_ONLY_LOOKUPS:
        return f"{raw.token} exists only in vertex shaders in GLSL ES 1.00 ({text})"
    if rule is Rule.LOOKUP_STAGE and raw.token in _BIAS_LOOKUPS:
        return f"{raw.token} with a bias argument exists only in fragment shaders ({text})"
    if rule is Rule.LOOKUP_STAGE:
        return f"{raw.token} is not available in the {raw.stage} stage ({text})"
    if rule is Rule.EXTENSION_NOT_ENABLED and raw.token in EXTENSION_LOOKUPS:
        ext = EXTENSION_LOOKUPS[raw.token]
        return f"{raw.token} needs '#extension {ext} : enable' ({text})"
    if rule is Rule.UNARY_OPERAND:
        op = raw.token
        if inp is not None and op == "-" and (raw.string, raw.line) in inp.unary_plus:
            op = "+ or -"
            text = text.replace("'-'", "unary '+' / '-'")
        operand = raw.message.split("operand of type", 1)[-1].split("(or there")[0].strip()
        return (
            f"unary {op} applied to {operand}: §5.9 defines the arithmetic unary operators "
            f"on int and float values only, and §5.7 allows only field selection, == != "
            f"and = on a structure ({text})"
        )
    return text
