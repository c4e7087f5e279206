"""Validate GLSL ES 1.00 shaders for a device profile: glslang plus the checks it lacks.

For each program (vertex + fragment) and profile:

1. The stage texts are prepared as that device's compiler would see them: in ``#if`` /
   ``#ifdef`` lines, ``GL_FRAGMENT_PRECISION_HIGH`` (on a profile without fragment highp)
   and the macro of every extension the profile lacks are renamed to undefined names,
   since glslang defines them for every ES fragment shader (and ``#undef`` of a ``GL_``
   name is an error).
2. ``glslangValidator -l -i <profile>.conf vs fs`` compiles, links and dumps the AST. The
   ``.conf`` is glslang's full ``-c`` table (a key left out of a custom table becomes 0)
   with the ``Max*`` values from the profile and all nine Appendix A switches set to 0, so
   glslang enforces the loop (§4) and indexing (§5) rules; ``-l`` finds recursion and
   varying type mismatches.
3. The checks glslang does not do are run on the AST's ``Linker Objects`` and code:
   Appendix A §7 packing of uniforms (per stage) and varyings, attribute and sampler
   counts, vertex texture fetch with 0 vertex texture units, fragment ``highp`` on a
   device without it, ``#extension`` of an extension the device lacks, varyings the
   fragment stage reads but the vertex stage does not declare. Only statically used
   variables count; samplers count as scalars in the uniform packing, as in ANGLE.
4. Every message becomes a :class:`Diagnostic` whose (file, line) is mapped back through
   ``#include`` and the injected ``#define`` s (see :mod:`andar_py.glsl.source`).

Results are cached by (stage texts, profile); :func:`validate_many` runs jobs on a thread
pool (glslang runs as a subprocess, so threads overlap).
"""

from __future__ import annotations

import enum
import hashlib
import os
import re
import shutil
import tempfile
import threading
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._io import write_text_atomic
from ..errors import ConfigError, ProfileError, ShaderError
from ..profiles.rules import Rule
from . import opcount
from .ast import StageAst, Variable, parse_stage_dump
from .packing import PackItem, PackResult, expand, pack
from .source import ShaderSource, load_source

__all__ = [
    "APPENDIX_A_SWITCHES",
    "Diagnostic",
    "ProgramReport",
    "Rule",
    "Severity",
    "ValidationReport",
    "analyze_program",
    "clear_cache",
    "glslang_config",
    "program_results",
    "resolve_profile",
    "validate_many",
    "validate_shader",
    "validate_sources",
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

# glslang resource key → profile limit key (ES 2.0 names without GL_).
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

# Built-in fragment inputs that Appendix A §7 counts as varyings when used.
_BUILTIN_VARYINGS = {
    "gl_FragCoord": (4, 1),
    "gl_FrontFacing": (1, 1),
    "gl_PointCoord": (2, 1),
}
_VERTEX_ONLY_LOOKUPS = {"texture2DLod", "texture2DProjLod", "textureCubeLod"}
_FRAGMENT_ONLY_LOOKUPS = {"dFdx", "dFdy", "fwidth"}
_BIAS_LOOKUPS = {"texture2D", "texture2DProj", "textureCube"}
_EXTENSION_LOOKUPS = {
    "texture2DLodEXT": "GL_EXT_shader_texture_lod",
    "texture2DProjLodEXT": "GL_EXT_shader_texture_lod",
    "textureCubeLodEXT": "GL_EXT_shader_texture_lod",
    "texture2DGradEXT": "GL_EXT_shader_texture_lod",
    "texture2DProjGradEXT": "GL_EXT_shader_texture_lod",
    "textureCubeGradEXT": "GL_EXT_shader_texture_lod",
}
_PARALLEL_JOBS = max(2, min(8, (os.cpu_count() or 2) * 2))  # glslang processes at once


class Severity(str, enum.Enum):
    """How bad a diagnostic is: an error fails validation, a warning does not."""

    ERROR = "error"
    WARNING = "warning"
    INFO = "info"


@dataclass(frozen=True)
class Diagnostic:
    """One finding, located in the shader's own file and line.

    Attributes
    ----------
    file : str
        The file the line belongs to (an ``include/`` file for code that came from there).
    line : int
        1-based line in ``file``; 0 when the finding has no single line.
    severity : {"error", "warning"}
    rule : str
        A :class:`Rule` value, e.g. ``"varying_packing"``.
    message : str
    """

    file: str
    line: int
    severity: str
    rule: str
    message: str

    def to_json(self) -> dict[str, Any]:
        """The ``andar validate --json`` form (file is given by the enclosing result)."""
        return {
            "file": self.file,
            "line": self.line,
            "severity": self.severity,
            "rule": self.rule,
            "message": self.message,
        }

    def format(self) -> str:
        """``file:line: severity rule: message``."""
        return f"{self.file}:{self.line}: {self.severity} {self.rule}: {self.message}"


@dataclass(frozen=True)
class StageReport:
    """Per-stage numbers of a checked program."""

    stage: str
    file: str
    uniform_vectors: int
    samplers: int
    cost: opcount.StageCost | None


@dataclass(frozen=True)
class ProgramReport:
    """Result of checking one vertex + fragment pair on one profile.

    Attributes
    ----------
    ok : bool
        No error-severity diagnostic.
    diagnostics : tuple of Diagnostic
    uniform_vectors : dict
        ``{"vertex": rows, "fragment": rows}`` used by the Appendix A §7 packing.
    varying_vectors : int
        Rows the varyings pack into.
    attributes : int
        Attribute slots (a ``mat4`` takes 4).
    samplers : dict
        ``{"vertex": n, "fragment": n, "combined": n}``.
    cycles_per_fragment, cycles_per_vertex : float
        Estimated cycles per pipe (:mod:`andar_py.glsl.opcount`).
    texture_lookups_per_fragment : float
    profile : str
    vertex, fragment : StageReport
    """

    ok: bool
    diagnostics: tuple[Diagnostic, ...]
    uniform_vectors: dict[str, int]
    varying_vectors: int
    attributes: int
    samplers: dict[str, int]
    cycles_per_fragment: float
    cycles_per_vertex: float
    texture_lookups_per_fragment: float
    profile: str
    vertex: StageReport | None = None
    fragment: StageReport | None = None
    limits: dict[str, int] = field(default_factory=dict)

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.severity == Severity.ERROR.value)


@dataclass(frozen=True)
class ValidationReport:
    """Result of checking one shader file (one stage) on one profile.

    The ``--json`` result of ``andar validate`` is :meth:`to_json`.
    """

    file: str
    stage: str
    device: str
    defines: dict[str, str]
    ok: bool
    diagnostics: tuple[Diagnostic, ...]
    uniform_vectors: int
    varying_vectors: int
    attributes: int
    samplers: int
    cycles_per_fragment: float | None
    cycles_per_vertex: float | None = None
    applicable: bool = True
    program: str | None = None

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.severity == Severity.ERROR.value)

    def to_json(self) -> dict[str, Any]:
        return {
            "file": self.file,
            "stage": self.stage,
            "device": self.device,
            "defines": dict(self.defines),
            "ok": self.ok,
            "diagnostics": [
                {
                    "line": d.line,
                    "severity": d.severity,
                    "rule": d.rule,
                    # the JSON form has no per-diagnostic file: name an included file here
                    "message": d.message
                    if d.file == self.file
                    else f"in {Path(d.file).name}: {d.message}",
                }
                for d in self.diagnostics
            ],
            "uniform_vectors": self.uniform_vectors,
            "varying_vectors": self.varying_vectors,
            "attributes": self.attributes,
            "samplers": self.samplers,
            "cycles_per_fragment": self.cycles_per_fragment,
        }


# --------------------------------------------------------------------------- profiles


def resolve_profile(device: Any) -> Any:
    """A :class:`~andar_py.device.DeviceProfile` from a name, a path or a profile."""
    if hasattr(device, "limits") and hasattr(device, "extensions"):
        return device
    if not isinstance(device, str | os.PathLike):
        raise ConfigError(f"device must be a profile name or DeviceProfile, got {device!r}")
    from ..profiles import load_profile

    return load_profile(device if isinstance(device, str) else Path(device))


def _limit(profile: Any, key: str) -> int:
    try:
        return int(profile.limits[key])
    except (KeyError, TypeError, ValueError):
        raise ProfileError(
            f"device profile {getattr(profile, 'name', profile)!r} has no limit {key!r}"
        ) from None


def _profile_key(profile: Any) -> tuple[Any, ...]:
    return (
        profile.name,
        tuple(sorted((str(k), int(v)) for k, v in profile.limits.items())),
        tuple(sorted(profile.extensions)),
        bool(profile.fragment_highp),
        str(getattr(profile, "gpu_name", "")),
    )


# --------------------------------------------------------------------------- glslang config

_workdir_lock = threading.Lock()
_workdir: tempfile.TemporaryDirectory[str] | None = None


def _scratch() -> Path:
    global _workdir
    with _workdir_lock:
        if _workdir is None:
            _workdir = tempfile.TemporaryDirectory(prefix="andar-glslang-")
        return Path(_workdir.name)


def glslang_config(profile: Any) -> str:
    """The glslang resource table (``.conf`` text) for ``profile``.

    Starts from glslang's complete ``-c`` table, so every key is present, overrides the
    ``Max*`` values with the profile's limits and sets the nine Appendix A switches to 0.
    """
    from ._tool import default_config

    values = dict(default_config())
    for conf_key, limit_key in _CONF_FROM_LIMITS.items():
        values[conf_key] = _limit(profile, limit_key)
    for conf_key, limit_key in _CONF_COMPONENTS.items():
        values[conf_key] = 4 * _limit(profile, limit_key)
    values["MaxDrawBuffers"] = ES2_DRAW_BUFFERS
    for switch in APPENDIX_A_SWITCHES:
        values[switch] = 0
    return "".join(f"{k} {v}\n" for k, v in values.items())


_conf_lock = threading.Lock()
_conf_paths: dict[tuple[Any, ...], Path] = {}


def _conf_path(profile: Any) -> Path:
    key = _profile_key(profile)
    with _conf_lock:
        path = _conf_paths.get(key)
        if path is None or not path.exists():
            text = glslang_config(profile)
            digest = hashlib.sha1(text.encode()).hexdigest()[:12]
            path = _scratch() / f"{re.sub(r'[^A-Za-z0-9_-]', '_', profile.name)}-{digest}.conf"
            write_text_atomic(path, text)
            _conf_paths[key] = path
        return path


# --------------------------------------------------------------------------- preparing text

_IF_LINE = re.compile(r"^\s*#\s*(if|ifdef|ifndef|elif)\b")
_GL_TOKEN = re.compile(r"\bGL_[A-Za-z0-9_]+\b")
_UNDEFINED_PREFIX = "ANDAR_NOT_ON_DEVICE_"
_ALWAYS_DEFINED = {"GL_ES"}


def _device_text(source: ShaderSource, profile: Any) -> str:
    """Rename, in #if lines, the GL_ macros the device would not define (same line count)."""
    exts = set(profile.extensions)
    highp = bool(profile.fragment_highp)

    def rename(m: re.Match[str]) -> str:
        tok = m.group(0)
        if tok in _ALWAYS_DEFINED or (tok == "GL_FRAGMENT_PRECISION_HIGH" and highp):
            return tok
        if tok != "GL_FRAGMENT_PRECISION_HIGH" and tok in exts:
            return tok
        return _UNDEFINED_PREFIX + tok

    out = []
    for line in source.text.split("\n"):
        out.append(_GL_TOKEN.sub(rename, line) if _IF_LINE.match(line) else line)
    return "\n".join(out)


# --------------------------------------------------------------------------- glslang output

_DIAG = re.compile(r"^(ERROR|WARNING): (.+?):(\d+): '(.*?)' : ?(.*)$")
_LINK = re.compile(r"^(ERROR|WARNING): Linking (.+?) stages?: (.*)$")
_SKIP = (
    re.compile(r"^ERROR: \d+ compilation errors?\."),
    re.compile(r"^ERROR: node is still EOpNull!"),
    re.compile(r"^ERROR: Linking .* stages?: Missing entry point.*"),
)


@dataclass
class _RawDiag:
    severity: str
    string: int | None  # None: link message
    line: int
    token: str
    message: str
    stage: str


@dataclass
class _Output:
    compile_diags: list[_RawDiag]
    link_diags: list[_RawDiag]
    asts: dict[str, StageAst | None]  # stage → AST, None when it did not compile
    rc: int


def _parse_output(text: str, names: Mapping[str, str], rc: int) -> _Output:
    """Split glslang's output per file (header line = file name) and the link section."""
    lines = text.splitlines()
    stage_of_name = {name: stage for stage, name in names.items()}
    sections: dict[str, list[str]] = {}
    link: list[str] = []
    current: list[str] | None = None
    in_link = False
    for line in lines:
        if line in stage_of_name and not in_link:
            current = sections.setdefault(stage_of_name[line], [])
            continue
        if line.startswith("Linked ") and line.endswith(" stage:"):
            in_link = True
            current = link
            continue
        if current is not None:
            current.append(line)
    compile_diags: list[_RawDiag] = []
    asts: dict[str, StageAst | None] = {}
    for stage, body in sections.items():
        failed = False
        ast_start = None
        for i, line in enumerate(body):
            if line.startswith("Shader version:") and ast_start is None:
                ast_start = i
            m = _DIAG.match(line)
            if m and not any(p.match(line) for p in _SKIP):
                sev, where, lno, token, message = m.groups()
                if message.strip() == "compilation terminated":
                    continue
                string = int(where) if where.lstrip("-").isdigit() else 0
                if sev == "ERROR":
                    failed = True
                compile_diags.append(
                    _RawDiag(sev.lower(), string, int(lno), token, message.strip(), stage)
                )
            elif line.startswith("ERROR:") and not any(p.match(line) for p in _SKIP):
                failed = True
                compile_diags.append(
                    _RawDiag("error", 0, 0, "", line[len("ERROR:") :].strip(), stage)
                )
        if ast_start is not None and not failed:
            version = body[ast_start].split(":", 1)[1].strip()
            ast = parse_stage_dump(body[ast_start + 1 :], stage)
            ast.version = version  # type: ignore[attr-defined]
            ast.requested = [  # type: ignore[attr-defined]
                ln.split()[1] for ln in body if ln.startswith("Requested ")
            ]
            asts[stage] = ast
        else:
            asts[stage] = None
    link_diags: list[_RawDiag] = []
    i = 0
    while i < len(link):
        line = link[i]
        m = _LINK.match(line)
        if m:
            sev, stages, message = m.groups()
            extra = []
            while i + 1 < len(link) and link[i + 1].startswith("    "):
                i += 1
                extra.append(link[i].strip())
            full = " ".join([message.strip(), *extra]).strip()
            stage = "fragment" if "fragment" in stages else "vertex"
            link_diags.append(_RawDiag(sev.lower(), None, 0, "", full, stage))
        i += 1
    return _Output(compile_diags, link_diags, asts, rc)


def _classify(raw: _RawDiag) -> str:
    msg, token = raw.message, raw.token
    if raw.string is None:
        if "Recursion detected" in msg:
            return Rule.RECURSION.value
        if "Types must match" in msg:
            return Rule.VARYING_TYPE.value
        if "Missing entry point" in msg:
            return Rule.ENTRY_POINT.value
        return Rule.LINK.value
    if "loops not available" in msg or "inductive" in msg or "loop index" in msg:
        return Rule.LOOP.value
    if "Non-constant-index-expression" in msg:
        return Rule.INDEX.value
    if "default precision qualifier" in msg:
        return Rule.DEFAULT_PRECISION.value
    if "required extension not requested" in msg:
        return Rule.EXTENSION_NOT_ENABLED.value
    if "extension not supported" in msg:
        return Rule.EXTENSION_UNKNOWN.value
    if token == "#version" or ("version" in token.lower() and "not supported" in msg):
        return Rule.VERSION.value
    if "no matching overloaded function found" in msg:
        if raw.stage == "fragment" and token in _VERTEX_ONLY_LOOKUPS:
            return Rule.LOOKUP_STAGE.value
        if raw.stage == "vertex" and token in (_FRAGMENT_ONLY_LOOKUPS | _BIAS_LOOKUPS):
            return Rule.LOOKUP_STAGE.value
        if token in _EXTENSION_LOOKUPS:
            return Rule.EXTENSION_NOT_ENABLED.value
    if raw.stage == "vertex" and token in _FRAGMENT_ONLY_LOOKUPS:
        return Rule.LOOKUP_STAGE.value
    return Rule.GLSLANG.value


def _explain(raw: _RawDiag, rule: str) -> str:
    text = f"'{raw.token}': {raw.message}" if raw.token else raw.message
    if rule == Rule.LOOKUP_STAGE.value and raw.token in _VERTEX_ONLY_LOOKUPS:
        return f"{raw.token} exists only in vertex shaders in GLSL ES 1.00 ({text})"
    if rule == Rule.LOOKUP_STAGE.value and raw.token in _BIAS_LOOKUPS:
        return f"{raw.token} with a bias argument exists only in fragment shaders ({text})"
    if rule == Rule.LOOKUP_STAGE.value:
        return f"{raw.token} is not available in the {raw.stage} stage ({text})"
    if rule == Rule.EXTENSION_NOT_ENABLED.value and raw.token in _EXTENSION_LOOKUPS:
        ext = _EXTENSION_LOOKUPS[raw.token]
        return f"{raw.token} needs '#extension {ext} : enable' ({text})"
    return text


# --------------------------------------------------------------------------- the checks


class _Checker:
    """Accumulates diagnostics for one program on one profile."""

    def __init__(self, sources: Mapping[str, ShaderSource], texts: Mapping[str, str], profile: Any):
        self.sources = sources
        self.texts = texts
        self.profile = profile
        self.diags: list[Diagnostic] = []

    def add(
        self,
        stage: str,
        loc: tuple[int, int] | None,
        rule: Rule | str,
        message: str,
        severity: Severity = Severity.ERROR,
    ) -> None:
        src = self.sources[stage]
        if loc is None or loc == (0, 0):
            file, line = src.path, 0
        else:
            file, line = src.origin(*loc)
        value = rule.value if isinstance(rule, Rule) else rule
        self.diags.append(Diagnostic(str(file), int(line), severity.value, value, message))

    def add_physical(self, stage: str, physical: int, rule: Rule, message: str) -> None:
        src = self.sources[stage]
        origin = src.physical_origin(physical)
        file, line = origin if origin is not None else (src.path, 0)
        self.diags.append(
            Diagnostic(str(file), int(line), Severity.ERROR.value, rule.value, message)
        )

    def declaration(self, stage: str, var: Variable) -> tuple[str, int]:
        """(file, line) of the declaration of ``var`` (first line naming it with its keyword)."""
        keyword = {
            "uniform": "uniform",
            "attribute": "attribute",
            "varying_in": "varying",
            "varying_out": "varying",
        }.get(var.storage, "")
        pattern = re.compile(rf"\b{keyword}\b[^;]*\b{re.escape(var.name)}\b") if keyword else None
        src = self.sources[stage]
        if pattern is not None:
            for i, line in enumerate(self.texts[stage].split("\n"), start=1):
                if pattern.search(line.split("//")[0]):
                    origin = src.physical_origin(i)
                    if origin is not None:
                        return str(origin[0]), origin[1]
        if var.first_line != (0, 0):
            f, ln = src.origin(*var.first_line)
            return str(f), ln
        return str(src.path), 0

    def add_var(self, stage: str, var: Variable, rule: Rule, message: str) -> None:
        file, line = self.declaration(stage, var)
        self.diags.append(Diagnostic(file, line, Severity.ERROR.value, rule.value, message))


def _used(ast: StageAst, storage: str) -> list[Variable]:
    return [v for v in ast.variables if v.storage == storage and v.used]


def _pack_report(
    checker: _Checker,
    stage: str,
    items: Sequence[tuple[Variable | None, list[PackItem]]],
    limit: int,
    limit_name: str,
    rule: Rule,
    what: str,
) -> PackResult:
    flat = [it for _, group in items for it in group]
    result = pack(flat, limit)
    if not result.fits:
        owner = None
        for var, group in items:
            if any(it.name == result.failed for it in group):
                owner = var
        msg = (
            f"{what} need {result.rows_used} rows under the Appendix A §7 packing but "
            f"{limit_name} is {limit} on {checker.profile.name!r}"
            + (f" ({result.failed!r} does not fit)" if result.failed else "")
        )
        if owner is not None:
            checker.add_var(stage, owner, rule, msg)
        else:
            checker.add(stage, None, rule, msg)
    return result


def _sampler_units(var: Variable) -> int:
    return max(var.type.array, 1)


def _check_stage_limits(checker: _Checker, stage: str, ast: StageAst) -> tuple[int, int]:
    """Uniform packing and sampler count of one stage; returns (uniform rows, samplers)."""
    profile = checker.profile
    uniforms = _used(ast, "uniform")
    if any(r == "gl_DepthRange" for r in ast.references):
        from .ast import GlslType

        depth = GlslType(
            "struct",
            fields=(
                ("near", GlslType("float")),
                ("far", GlslType("float")),
                ("diff", GlslType("float")),
            ),
        )
        uniforms = [*uniforms, Variable("gl_DepthRange", depth, "uniform", True)]
    key = "MAX_VERTEX_UNIFORM_VECTORS" if stage == "vertex" else "MAX_FRAGMENT_UNIFORM_VECTORS"
    limit = _limit(profile, key)
    groups = [(v, expand(v.name, v.type)) for v in uniforms]
    result = _pack_report(
        checker, stage, groups, limit, key, Rule.UNIFORM_PACKING, f"{stage} uniforms"
    )
    samplers = [v for v in uniforms if v.type.is_sampler]
    units = sum(_sampler_units(v) for v in samplers)
    skey = "MAX_VERTEX_TEXTURE_IMAGE_UNITS" if stage == "vertex" else "MAX_TEXTURE_IMAGE_UNITS"
    slimit = _limit(profile, skey)
    if units > slimit and not (stage == "vertex" and slimit == 0):
        over = samplers[-1]
        running = 0
        for v in samplers:
            running += _sampler_units(v)
            if running > slimit:
                over = v
                break
        checker.add_var(
            stage,
            over,
            Rule.SAMPLER_COUNT,
            f"{stage} shader uses {units} sampler units but {skey} is {slimit} on {profile.name!r}",
        )
    return result.rows_used, units


def _check_vertex(checker: _Checker, ast: StageAst) -> int:
    profile = checker.profile
    attrs = _used(ast, "attribute")
    slots = 0
    limit = _limit(profile, "MAX_VERTEX_ATTRIBS")
    for v in attrs:
        slots += max(v.type.cols, 1) * max(v.type.array, 1)
        if slots > limit:
            checker.add_var(
                "vertex",
                v,
                Rule.ATTRIBUTE_COUNT,
                f"attribute {v.name!r} is slot {slots} but MAX_VERTEX_ATTRIBS is {limit} on "
                f"{profile.name!r}",
            )
            break
    if _limit(profile, "MAX_VERTEX_TEXTURE_IMAGE_UNITS") == 0:
        seen = set()
        for top in ast.root.children:
            for node in top.walk():
                if node.op.startswith("texture") and (node.string, node.line) not in seen:
                    seen.add((node.string, node.line))
                    checker.add(
                        "vertex",
                        (node.string, node.line),
                        Rule.VERTEX_TEXTURE_FETCH,
                        f"texture lookup in the vertex shader, but {profile.name!r} has "
                        f"MAX_VERTEX_TEXTURE_IMAGE_UNITS = 0 (no vertex texture fetch)",
                    )
    return slots


def _varying_items(ast: StageAst, storage: str) -> list[tuple[Variable | None, list[PackItem]]]:
    items: list[tuple[Variable | None, list[PackItem]]] = [
        (v, expand(v.name, v.type)) for v in _used(ast, storage)
    ]
    if storage == "varying_in":
        from .ast import GlslType

        for name, (rows, _) in _BUILTIN_VARYINGS.items():
            if name in ast.references:
                base = "bool" if name == "gl_FrontFacing" else "float"
                items.append((None, [PackItem(name, GlslType(base, rows=rows))]))
    return items


def _check_interface(checker: _Checker, vs: StageAst, fs: StageAst) -> None:
    declared = {v.name: v for v in vs.variables if v.storage == "varying_out"}
    for v in fs.variables:
        if v.storage != "varying_in" or not v.used:
            continue
        if v.name not in declared:
            checker.add(
                "fragment",
                v.first_line,
                Rule.VARYING_UNDECLARED,
                f"varying {v.name!r} ({v.type.describe()}) is read by the fragment shader but "
                f"not declared by the vertex shader {checker.sources['vertex'].name!r}",
            )
            continue
        vt = declared[v.name].type
        if any(d.rule == Rule.VARYING_TYPE.value for d in checker.diags):
            continue  # glslang's link step already reported it
        if (vt.base, vt.rows, vt.cols, vt.array) != (
            v.type.base,
            v.type.rows,
            v.type.cols,
            v.type.array,
        ):
            checker.add(
                "fragment",
                v.first_line,
                Rule.VARYING_TYPE,
                f"varying {v.name!r} is {v.type.glsl_name} here but {vt.glsl_name} in "
                f"{checker.sources['vertex'].name!r}",
            )


_EXTENSION_LINE = re.compile(r"^\s*#\s*extension\s+(\w+)\s*:\s*(\w+)")


def _check_extensions(checker: _Checker, stage: str, ast: StageAst) -> None:
    requested = set(getattr(ast, "requested", []))
    exts = set(checker.profile.extensions)
    for i, line in enumerate(checker.texts[stage].split("\n"), start=1):
        m = _EXTENSION_LINE.match(line)
        if not m:
            continue
        name, behavior = m.groups()
        if name == "all" or behavior == "disable" or name in exts:
            continue
        unknown_to_glslang = any(
            d.rule == Rule.EXTENSION_UNKNOWN.value and name in d.message for d in checker.diags
        )
        if name not in requested and not unknown_to_glslang:
            continue  # in an #if branch that is inactive on this device
        checker.add_physical(
            stage,
            i,
            Rule.EXTENSION_UNSUPPORTED,
            f"#extension {name} : {behavior}, but {checker.profile.name!r} does not have "
            f"{name} (guard it with #ifdef {name})",
        )


def _check_version(checker: _Checker, stage: str, ast: StageAst | None) -> None:
    text = checker.texts[stage]
    first = text.split("\n", 1)[0].split("//")[0].strip()
    version = getattr(ast, "version", "100") if ast is not None else "100"
    if not re.fullmatch(r"#\s*version\s+100", first) or version != "100":
        checker.add_physical(
            stage,
            1,
            Rule.VERSION,
            f"line 1 must be '#version 100' (GLSL ES 1.00), found {first!r}",
        )


_LINE_DIRECTIVE = re.compile(r"^\s*#\s*line\s+(\d+)(?:\s+(\d+))?\s*$")


def _highp_lines(stage_text: str) -> list[tuple[int, int]]:
    """(source string, line) of each ``highp`` that survives preprocessing (``glslang -E``)."""
    from ._tool import run_glslang

    folder = Path(tempfile.mkdtemp(prefix="E-", dir=_scratch()))
    path = folder / "stage.frag"
    write_text_atomic(path, stage_text)
    _, out = run_glslang(["-E", path.name], cwd=folder)
    path.unlink(missing_ok=True)
    folder.rmdir()
    # -E keeps one output line per input line and re-emits the #line directives, so the
    # (string, line) of each output line follows the same rule as the compiler's.
    found = []
    string, line = 0, 1
    for text in out.split("\n"):
        m = _LINE_DIRECTIVE.match(text)
        if m:
            line = int(m.group(1))
            string = int(m.group(2) or string)
            continue
        code = text.split("//")[0]
        if re.search(r"\bhighp\b", code) and not code.lstrip().startswith("#"):
            found.append((string, line))
        line += 1
    return found


def _check_highp(checker: _Checker, ast: StageAst) -> None:
    if checker.profile.fragment_highp:
        return
    # Only what the shader declares counts: built-ins such as gl_DepthRange are highp in
    # glslang's fragment stage whatever the device, and operations inherit their operands'.
    uses = [
        v for v in ast.variables if v.type.precision == "highp" and not v.name.startswith("gl_")
    ]
    nodes = [
        n
        for top in ast.root.children
        for n in top.walk()
        if n.symbol is not None
        and not n.symbol.startswith("gl_")
        and n.type is not None
        and n.type.precision == "highp"
    ]
    if not uses and not nodes:
        return
    lines = _highp_lines(checker.texts["fragment"])
    msg = (
        f"highp in the fragment shader, but {checker.profile.name!r} has no fragment highp "
        f"(put it behind #ifdef GL_FRAGMENT_PRECISION_HIGH)"
    )
    if lines:
        for loc in lines[:8]:
            checker.add("fragment", loc, Rule.FRAGMENT_HIGHP, msg)
    elif nodes:
        checker.add("fragment", (nodes[0].string, nodes[0].line), Rule.FRAGMENT_HIGHP, msg)
    else:
        checker.add_var("fragment", uses[0], Rule.FRAGMENT_HIGHP, msg)


# --------------------------------------------------------------------------- running


def _run_glslang(
    sources: Mapping[str, ShaderSource], texts: Mapping[str, str], profile: Any
) -> _Output:
    from ._tool import run_glslang

    conf = _conf_path(profile)
    folder = Path(tempfile.mkdtemp(prefix="run-", dir=_scratch()))
    names: dict[str, str] = {}
    try:
        for stage in ("vertex", "fragment"):
            if stage not in sources:
                continue
            src = sources[stage]
            name = f"{stage[0]}_{src.path.name}"
            write_text_atomic(folder / name, texts[stage])
            names[stage] = name
        rc, out = run_glslang(["-l", "-i", str(conf), *names.values()], cwd=folder)
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return _parse_output(out, names, rc)


_report_lock = threading.Lock()
_report_cache: dict[tuple[Any, ...], ProgramReport] = {}


def clear_cache() -> None:
    """Forget cached validation results."""
    with _report_lock:
        _report_cache.clear()


def _source_key(src: ShaderSource | None) -> tuple[Any, ...] | None:
    if src is None:
        return None
    return (str(src.path), src.stage, src.text, src.files)


def validate_sources(
    vertex: ShaderSource | None, fragment: ShaderSource | None, profile: Any
) -> ProgramReport:
    """Check a vertex and/or fragment :class:`ShaderSource` on ``profile`` (cached).

    With both stages the pair is linked and the interface checked; with one, only that
    stage (no link-time varying checks).
    """
    profile = resolve_profile(profile)
    if vertex is None and fragment is None:
        raise ShaderError("validate_sources needs a vertex or a fragment shader")
    for src, stage in ((vertex, "vertex"), (fragment, "fragment")):
        if src is not None and src.stage != stage:
            raise ShaderError(
                f"{src.path.name!r} is a {src.stage} shader, given as the {stage} stage"
            )
    key = (_source_key(vertex), _source_key(fragment), _profile_key(profile))
    with _report_lock:
        hit = _report_cache.get(key)
    if hit is not None:
        return hit
    report = _analyze(vertex, fragment, profile)
    with _report_lock:
        _report_cache[key] = report
    return report


def _analyze(
    vertex: ShaderSource | None, fragment: ShaderSource | None, profile: Any
) -> ProgramReport:
    sources: dict[str, ShaderSource] = {}
    if vertex is not None:
        sources["vertex"] = vertex
    if fragment is not None:
        sources["fragment"] = fragment
    texts = {stage: _device_text(src, profile) for stage, src in sources.items()}
    out = _run_glslang(sources, texts, profile)
    checker = _Checker(sources, texts, profile)
    for raw in out.compile_diags:
        rule = _classify(raw)
        sev = Severity.ERROR if raw.severity == "error" else Severity.WARNING
        checker.add(raw.stage, (raw.string or 0, raw.line), rule, _explain(raw, rule), sev)
    compiled = all(out.asts.get(s) is not None for s in sources)
    for raw in out.link_diags:
        rule = _classify(raw)
        if not compiled and rule == Rule.ENTRY_POINT.value:
            continue  # a stage that failed to compile has no main() to find
        loc = _link_location(raw, out.asts)
        sev = Severity.ERROR if raw.severity == "error" else Severity.WARNING
        checker.add(raw.stage, loc, rule, raw.message, sev)

    uniform_rows = {"vertex": 0, "fragment": 0}
    samplers = {"vertex": 0, "fragment": 0, "combined": 0}
    sampler_names: dict[str, set[str]] = {"vertex": set(), "fragment": set()}
    attributes = 0
    varying_rows = 0
    costs: dict[str, opcount.StageCost] = {}
    arch = opcount.architecture_for(profile)
    for stage in sources:
        ast = out.asts.get(stage)
        _check_version(checker, stage, ast)
        if ast is None:
            continue
        rows, units = _check_stage_limits(checker, stage, ast)
        uniform_rows[stage] = rows
        samplers[stage] = units
        sampler_names[stage] = {v.name for v in _used(ast, "uniform") if v.type.is_sampler}
        _check_extensions(checker, stage, ast)
        if stage == "vertex":
            attributes = _check_vertex(checker, ast)
        else:
            _check_highp(checker, ast)
        costs[stage] = opcount.stage_cost(opcount.count_ops(ast, stage), arch, stage)

    vs, fs = out.asts.get("vertex"), out.asts.get("fragment")
    if vs is not None and fs is not None:
        _check_interface(checker, vs, fs)
    varying_stage = "fragment" if fs is not None else ("vertex" if vs is not None else None)
    if varying_stage is not None:
        ast = fs if fs is not None else vs
        assert ast is not None
        storage = "varying_in" if varying_stage == "fragment" else "varying_out"
        limit = _limit(profile, "MAX_VARYING_VECTORS")
        result = _pack_report(
            checker,
            varying_stage,
            _varying_items(ast, storage),
            limit,
            "MAX_VARYING_VECTORS",
            Rule.VARYING_PACKING,
            "varyings",
        )
        varying_rows = result.rows_used
    combined = samplers["vertex"] + samplers["fragment"]
    # a sampler uniform shared by both stages is one texture unit
    for name in sampler_names["vertex"] & sampler_names["fragment"]:
        for v in vs.variables if vs else ():
            if v.name == name:
                combined -= _sampler_units(v)
    samplers["combined"] = combined
    climit = _limit(profile, "MAX_COMBINED_TEXTURE_IMAGE_UNITS")
    if combined > climit and not any(d.rule == Rule.SAMPLER_COUNT.value for d in checker.diags):
        msg = (
            f"the program uses {combined} texture units but MAX_COMBINED_TEXTURE_IMAGE_UNITS "
            f"is {climit} on {profile.name!r}"
        )
        # locate the fragment sampler that crosses the limit (vertex units counted first)
        running = samplers["vertex"]
        culprit = None
        for v in _used(fs, "uniform") if fs is not None else []:
            if v.type.is_sampler and v.name not in sampler_names["vertex"]:
                running += _sampler_units(v)
                if running > climit:
                    culprit = v
                    break
        if culprit is not None:
            checker.add_var("fragment", culprit, Rule.COMBINED_SAMPLER_COUNT, msg)
        else:
            stage = "fragment" if fragment is not None else "vertex"
            checker.add(stage, None, Rule.COMBINED_SAMPLER_COUNT, msg)

    diags = _dedupe(checker.diags)
    ok = not any(d.severity == Severity.ERROR.value for d in diags)
    fcost, vcost = costs.get("fragment"), costs.get("vertex")
    stage_reports = {
        stage: StageReport(
            stage, str(src.path), uniform_rows[stage], samplers[stage], costs.get(stage)
        )
        for stage, src in sources.items()
    }
    return ProgramReport(
        ok=ok,
        diagnostics=diags,
        uniform_vectors=uniform_rows,
        varying_vectors=varying_rows,
        attributes=attributes,
        samplers=samplers,
        cycles_per_fragment=fcost.cycles if fcost else 0.0,
        cycles_per_vertex=vcost.cycles if vcost else 0.0,
        texture_lookups_per_fragment=fcost.counts.texture if fcost else 0.0,
        profile=profile.name,
        vertex=stage_reports.get("vertex"),
        fragment=stage_reports.get("fragment"),
        limits={k: int(v) for k, v in profile.limits.items()},
    )


def _link_location(raw: _RawDiag, asts: Mapping[str, StageAst | None]) -> tuple[int, int] | None:
    ast = asts.get(raw.stage)
    if ast is None:
        return None
    m = re.search(r"Recursion detected:\s*(\S+)", raw.message)
    if m:
        fn = ast.functions().get(m.group(1))
        if fn is not None:
            return (fn.string, fn.line)
    m = re.search(r'" ?\w+ (\w+)"', raw.message)
    if m and m.group(1) in ast.references:
        return ast.references[m.group(1)]
    return None


def _dedupe(diags: Iterable[Diagnostic]) -> tuple[Diagnostic, ...]:
    seen: set[Diagnostic] = set()
    out = []
    for d in diags:
        if d not in seen:
            seen.add(d)
            out.append(d)
    return tuple(out)


def analyze_program(vertex: ShaderSource, fragment: ShaderSource, profile: Any) -> ProgramReport:
    """Check a vertex + fragment pair on ``profile`` and estimate its cost (cached).

    Parameters
    ----------
    vertex, fragment : ShaderSource
        From :func:`andar_py.render.programs.load_source`.
    profile : DeviceProfile or str
        A profile or its name (``"droid"``, ``"harmony"``, ``"xoom"``, ``"es2-minimum"``,
        ``"desktop"``).

    Returns
    -------
    ProgramReport
    """
    return validate_sources(vertex, fragment, profile)


def _stage_result(
    report: ProgramReport, src: ShaderSource, *, program: str | None = None
) -> ValidationReport:
    stage = src.stage
    own = {str(p) for p in src.files}
    diags = tuple(d for d in report.diagnostics if d.file in own)  # files[0] is src.path
    return ValidationReport(
        file=str(src.path),
        stage=stage,
        device=report.profile,
        defines=src.defines_dict,
        ok=not any(d.severity == Severity.ERROR.value for d in diags),
        diagnostics=diags,
        uniform_vectors=report.uniform_vectors.get(stage, 0),
        varying_vectors=report.varying_vectors,
        attributes=report.attributes if stage == "vertex" else 0,
        samplers=report.samplers.get(stage, 0),
        cycles_per_fragment=report.cycles_per_fragment if stage == "fragment" else None,
        cycles_per_vertex=report.cycles_per_vertex if stage == "vertex" else None,
        program=program,
    )


def program_results(
    vertex: ShaderSource, fragment: ShaderSource, profile: Any, *, program: str | None = None
) -> tuple[ValidationReport, ValidationReport]:
    """Check a program and split the result into one :class:`ValidationReport` per stage.

    A diagnostic goes to the stage whose files it names; the vertex result's ``ok`` is
    also False when the program fails only in a shared include (both list it).
    """
    report = validate_sources(vertex, fragment, profile)
    v = _stage_result(report, vertex, program=program)
    f = _stage_result(report, fragment, program=program)
    # a diagnostic in a file both stages include, or with no line, is listed by both
    return v, f


def validate_shader(
    path: str | os.PathLike[str],
    device: Any = "droid",
    defines: Mapping[str, str | int | float] | None = None,
) -> ValidationReport:
    """Validate one shader file (one stage) for ``device``.

    Parameters
    ----------
    path : str or path-like
        A ``.vert`` / ``.frag`` file, or a name inside ``glsl_es/``.
    device : str or DeviceProfile
        Profile name (default ``"droid"``).
    defines : mapping, optional
        ``#define`` s injected after ``#version``.

    Returns
    -------
    ValidationReport
        ``ok`` is False when any error was found; ``diagnostics`` locate each finding.
        A lone stage is compiled and linked on its own, so the fragment-reads-undeclared-
        varying check needs :func:`analyze_program`.
    """
    profile = resolve_profile(device)
    src = load_source(path, defines, profile=profile.name)
    pair = (src, None) if src.stage == "vertex" else (None, src)
    report = validate_sources(pair[0], pair[1], profile)
    return _stage_result(report, src)


def validate_many(
    jobs: Sequence[Callable[[], Any]], *, max_workers: int | None = None
) -> list[Any]:
    """Run validation callables on a thread pool; results in the order of ``jobs``."""
    if not jobs:
        return []
    workers = max_workers or _PARALLEL_JOBS
    if workers <= 1 or len(jobs) == 1:
        return [job() for job in jobs]
    with ThreadPoolExecutor(max_workers=min(workers, len(jobs))) as pool:
        futures = [pool.submit(job) for job in jobs]
        return [f.result() for f in futures]
