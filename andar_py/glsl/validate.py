"""Validate GLSL ES 1.00 programs for a device profile: the pipeline and the public entry points.

For each program (vertex + fragment, or one stage) and profile:

1. each stage is lexed and preprocessed as the device's compiler would (:mod:`.lexer`,
   :mod:`.preprocessor`): the device's predefined macros are ``GL_ES``, ``__VERSION__``, one per
   extension it has, and ``GL_FRAGMENT_PRECISION_HIGH`` where it has fragment ``highp``;
2. glslang compiles the preprocessed stages (:mod:`.glslang`), batched, with the profile's
   limits and the nine Appendix A switches off;
3. the project's own rules run on glslang's AST and the tokens: the GLSL ES 1.00 rules glslang
   misses or gets wrong (:mod:`.language`) and the device's resource limits (:mod:`.checks`);
4. optionally, a real OpenGL ES driver compiles and links the same program
   (:mod:`.driver`), and :func:`andar_py.glsl.verdicts.compare` flags where it disagrees.

Every message becomes a :class:`Diagnostic` whose (file, line) is mapped back through
``#include`` and the injected ``#define`` s (:mod:`andar_py.glsl.source`). Results are cached by
(stage texts, profile, driver); :func:`validate_programs` validates many programs in one
pass, which is how ``andar validate`` and the dEQP agreement test run.
"""

from __future__ import annotations

import os
import re
import threading
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from .._io import brief
from ..errors import ConfigError, ShaderError
from ..profiles.rules import Rule
from . import checks, language, opcount
from . import glslang as gl
from .ast import StageAst
from .declarations import StageDeclarations, read_declarations
from .preprocessor import Preprocessed, preprocess
from .report import (
    Collector,
    Diagnostic,
    ProgramReport,
    Severity,
    StageReport,
    ValidationReport,
)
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
    "device_macros",
    "driver_text",
    "glslang_config",
    "program_results",
    "resolve_profile",
    "validate_programs",
    "validate_shader",
    "validate_sources",
]

APPENDIX_A_SWITCHES = gl.APPENDIX_A_SWITCHES
glslang_config = gl.glslang_config


def resolve_profile(device: Any) -> Any:
    """A :class:`~andar_py.profiles.DeviceProfile` from a name, a path or a profile."""
    if hasattr(device, "limits") and hasattr(device, "extensions"):
        return device
    if not isinstance(device, str | os.PathLike):
        raise ConfigError(
            f"device must be a profile name or DeviceProfile, got {type(device).__name__} "
            f"{brief(device)}",
            key="device",
        )
    from ..profiles import load_profile

    return load_profile(device if isinstance(device, str) else Path(device))


def device_macros(profile: Any) -> dict[str, str]:
    """The macros a device's compiler predefines beyond ``GL_ES`` and ``__VERSION__``."""
    macros = {name: "1" for name in sorted(profile.extensions)}
    if profile.fragment_highp:
        macros["GL_FRAGMENT_PRECISION_HIGH"] = "1"  # §4.5.4: in both stages
    macros.pop("GL_OES_fragment_precision_high", None)  # not a shading-language macro
    return macros


_IF_LINE = re.compile(r"^\s*#\s*(if|ifdef|ifndef|elif)\b")
_GL_TOKEN = re.compile(r"\bGL_[A-Za-z0-9_]+\b")


def driver_text(source: ShaderSource, profile: Any) -> str:
    """The stage text for the real driver, with the *device's* predefined macros.

    The driver defines the macros of its own extensions and fragment precision; so that its
    verdict is on the language and not on another device, every ``GL_`` macro the device does
    not define is renamed to an undefined name in ``#if`` lines (same line count).
    """
    defined = set(device_macros(profile)) | {"GL_ES"}

    def rename(m: re.Match[str]) -> str:
        token = m.group(0)
        return token if token in defined else "ANDAR_NOT_ON_DEVICE_" + token

    return "\n".join(
        _GL_TOKEN.sub(rename, line) if _IF_LINE.match(line) else line
        for line in source.text.split("\n")
    )


# --------------------------------------------------------------------------- one program


@dataclass
class _Stage:
    source: ShaderSource
    pp: Preprocessed
    decls: StageDeclarations
    inp: gl.GlslangInput | None  # None when preprocessing failed
    result: gl.StageResult | None = None


def _prepare(source: ShaderSource, profile: Any) -> _Stage:
    name = str(source.path)
    pp = preprocess(source.text, name=name, macros=device_macros(profile))
    decls = read_declarations(pp.tokens, source.stage)
    inp = gl.glslang_input(pp, source.stage, profile, name=name) if pp.ok else None
    return _Stage(source, pp, decls, inp)


_REQUIRED_EXTENSION = re.compile(r"required extension not requested: (\S+)")


def _record_front_end(out: Collector, stage: str, st: _Stage) -> None:
    for m in st.pp.messages:
        out.add(stage, (m.string, m.line), m.rule, m.message, Severity(m.severity))
    if st.result is None or st.inp is None:
        return
    enabled = {e.name for e in st.pp.extensions if e.behavior != "disable"}
    for raw in st.result.diagnostics:
        rule = gl.classify(raw)
        severity = Severity.ERROR if raw.severity == "error" else Severity.WARNING
        message = gl.explain(raw, rule, st.inp)
        needed = _REQUIRED_EXTENSION.search(raw.message)
        if rule is Rule.EXTENSION_NOT_ENABLED and needed and needed.group(1) in enabled:
            # the shader enabled it; the device does not have it (a device limit, §3.4)
            rule = Rule.EXTENSION_UNSUPPORTED
            message = (
                f"'{raw.token}' needs {needed.group(1)}, which the shader enables but "
                f"{out.profile.name!r} does not have ({message})"
            )
        out.add(stage, (raw.string, raw.line), rule, message, severity)
    language.note_prefix_loops(out, stage, st.inp)


def _stage_checks(out: Collector, stage: str, st: _Stage, arch: Any) -> dict[str, Any]:
    """Single-stage rules and numbers (uniform rows, samplers, attributes, cost)."""
    language.check_version(out, stage, st.pp)
    language.check_signatures(out, stage, st.decls)
    language.warn_hidden_parameters(out, stage, st.decls)
    checks.check_extensions(out, stage, st.pp)
    if stage == "fragment":
        checks.check_highp(out, st.pp)
    ast = st.result.ast if st.result is not None else None
    numbers: dict[str, Any] = {"rows": 0, "units": 0, "attributes": 0, "cost": None}
    if ast is None:
        return numbers
    language.check_entry_point(out, stage, ast)
    language.check_recursion(out, stage, ast)
    if stage == "fragment":
        language.check_fragment_outputs(out, ast)
    numbers["rows"], numbers["units"] = checks.check_stage_limits(out, stage, ast, st.decls)
    if stage == "vertex":
        numbers["attributes"] = checks.check_vertex(out, ast, st.decls)
    numbers["cost"] = opcount.stage_cost(opcount.count_ops(ast, stage), arch, stage)
    return numbers


def _report(stages: dict[str, _Stage], profile: Any) -> ProgramReport:
    out = Collector({s: st.source for s, st in stages.items()}, profile)
    arch = opcount.architecture_for(profile)
    for stage, st in stages.items():
        _record_front_end(out, stage, st)
    numbers = {stage: _stage_checks(out, stage, st, arch) for stage, st in stages.items()}
    asts: dict[str, StageAst] = {
        s: st.result.ast for s, st in stages.items() if st.result is not None and st.result.ast
    }
    decls = {s: st.decls for s, st in stages.items() if st.inp is not None}
    vs, fs = asts.get("vertex"), asts.get("fragment")
    language.check_invariance(out, decls, {s: st.pp for s, st in stages.items()})
    if vs is not None and fs is not None:
        language.check_varyings(out, vs, fs)
        language.check_uniforms(out, decls, asts)
    varying_rows = 0
    if fs is not None or vs is not None:
        stage = "fragment" if fs is not None else "vertex"
        ast = fs if fs is not None else vs
        assert ast is not None
        varying_rows = checks.check_varying_packing(out, stage, ast, decls.get(stage))
    samplers = {
        "vertex": numbers.get("vertex", {}).get("units", 0),
        "fragment": numbers.get("fragment", {}).get("units", 0),
    }
    samplers["combined"] = checks.check_combined_samplers(out, samplers, vs, fs, decls)
    diags = out.result()
    costs = {s: n["cost"] for s, n in numbers.items()}
    fcost, vcost = costs.get("fragment"), costs.get("vertex")
    stage_reports = {
        stage: StageReport(
            stage,
            str(st.source.path),
            numbers[stage]["rows"],
            numbers[stage]["units"],
            costs[stage],
        )
        for stage, st in stages.items()
    }
    return ProgramReport(
        ok=not any(d.severity == Severity.ERROR.value for d in diags),
        diagnostics=diags,
        uniform_vectors={s: numbers.get(s, {}).get("rows", 0) for s in ("vertex", "fragment")},
        varying_vectors=varying_rows,
        attributes=numbers.get("vertex", {}).get("attributes", 0),
        samplers=samplers,
        cycles_per_fragment=fcost.cycles if fcost else 0.0,
        cycles_per_vertex=vcost.cycles if vcost else 0.0,
        texture_lookups_per_fragment=fcost.counts.texture if fcost else 0.0,
        profile=profile.name,
        vertex=stage_reports.get("vertex"),
        fragment=stage_reports.get("fragment"),
        limits={k: int(v) for k, v in profile.limits.items()},
    )


# --------------------------------------------------------------------------- many programs

_report_lock = threading.Lock()
_report_cache: dict[tuple[Any, ...], ProgramReport] = {}
Program = tuple[ShaderSource | None, ShaderSource | None, Any]


def clear_cache() -> None:
    """Forget cached validation results (glslang's and the driver's too)."""
    with _report_lock:
        _report_cache.clear()
    gl.clear_cache()
    from .driver import clear_driver_cache

    clear_driver_cache()


def _source_key(src: ShaderSource | None) -> tuple[Any, ...] | None:
    if src is None:
        return None
    return (str(src.path), src.stage, src.text, src.files)


def _check_program(program: Any) -> Program:
    """``program`` as a (vertex, fragment, profile) triple whose stages are in their slots."""
    try:
        vertex, fragment, profile = program
    except (TypeError, ValueError):
        raise ShaderError(
            f"a program must be a (vertex, fragment, profile) triple, got "
            f"{type(program).__name__} {brief(program)}"
        ) from None
    if vertex is None and fragment is None:
        raise ShaderError("validate_sources needs a vertex or a fragment shader")
    for src, stage in ((vertex, "vertex"), (fragment, "fragment")):
        if src is not None and not isinstance(src, ShaderSource):
            raise ShaderError(
                f"the {stage} stage must be a ShaderSource (load_source or "
                f"ShaderSource.from_text) or None, got {type(src).__name__} {brief(src)}",
                key=stage,
            )
        if src is not None and src.stage != stage:
            raise ShaderError(
                f"{src.path.name!r} is a {src.stage} shader, given as the {stage} stage",
                path=src.path,
            )
    return vertex, fragment, profile


def validate_programs(programs: Sequence[Program], *, driver: bool = False) -> list[ProgramReport]:
    """Validate many programs in one pass (glslang and the driver batched); cached.

    Parameters
    ----------
    programs : sequence of (vertex, fragment, profile)
        Either stage may be None (the other is then checked alone, without link checks);
        ``profile`` is a :class:`~andar_py.profiles.DeviceProfile` or its name.
    driver : bool
        Also compile and link each program in the real OpenGL ES driver and compare
        (:mod:`andar_py.glsl.driver`, :func:`andar_py.glsl.verdicts.compare`).

    Raises
    ------
    ShaderError
        A program is not a (vertex, fragment, profile) triple, a stage is not a
        :class:`ShaderSource` or is in the wrong slot, glslang is missing, or an input exceeds
        a documented limit (:mod:`andar_py.limits`); ``DriverUnavailable`` (a ShaderError)
        when ``driver`` is asked for and there is none.
    """
    resolved = []
    for program in programs:
        vertex, fragment, profile = _check_program(program)
        resolved.append((vertex, fragment, resolve_profile(profile)))
    profile_keys: dict[int, tuple[Any, ...]] = {}  # by profile object: a batch shares a few
    keys = []
    for v, f, p in resolved:
        if id(p) not in profile_keys:
            profile_keys[id(p)] = gl.profile_key(p)
        keys.append((_source_key(v), _source_key(f), profile_keys[id(p)], driver))
    with _report_lock:
        missing = {k: prog for k, prog in zip(keys, resolved) if k not in _report_cache}
    if missing:
        for key, report in zip(missing, _validate_uncached(list(missing.values()), driver)):
            with _report_lock:
                _report_cache[key] = report
    with _report_lock:
        return [_report_cache[k] for k in keys]


def _validate_uncached(programs: Sequence[Program], driver: bool) -> list[ProgramReport]:
    prepared: list[dict[str, _Stage]] = []
    for vertex, fragment, profile in programs:
        stages = {}
        for stage, src in (("vertex", vertex), ("fragment", fragment)):
            if src is not None:
                stages[stage] = _prepare(src, profile)
        prepared.append(stages)
    jobs = [
        (st, profile)
        for stages, (_, _, profile) in zip(prepared, programs)
        for st in stages.values()
        if st.inp is not None
    ]
    results = gl.compile_stages([(st.inp, profile) for st, profile in jobs if st.inp])
    for (st, _), result in zip(jobs, results):
        st.result = result
    reports = [_report(stages, p) for stages, (_, _, p) in zip(prepared, programs)]
    if driver:
        reports = _with_driver(reports, programs)
    return reports


def _with_driver(reports: list[ProgramReport], programs: Sequence[Program]) -> list[ProgramReport]:
    from .driver import get_driver
    from .verdicts import compare

    gles = get_driver()
    texts = [
        (
            driver_text(v, p) if v is not None else None,
            driver_text(f, p) if f is not None else None,
        )
        for v, f, p in programs
    ]
    verdicts = gles.check_many(texts)
    return [
        replace(r, driver=verdict, disagreements=compare(r, verdict))
        for r, verdict in zip(reports, verdicts)
    ]


def validate_sources(
    vertex: ShaderSource | None,
    fragment: ShaderSource | None,
    profile: Any,
    *,
    driver: bool = False,
) -> ProgramReport:
    """Check a vertex and/or fragment :class:`ShaderSource` on ``profile`` (cached).

    With both stages the pair is linked and the interface checked; with one, only that
    stage (no link-time checks). ``driver`` adds the real driver's verdict.
    """
    return validate_programs([(vertex, fragment, profile)], driver=driver)[0]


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
        ``cycles_per_fragment``, ``texture_lookups_per_fragment`` and ``diagnostics[*].rule``
        are what the device layer reads.
    """
    return validate_sources(vertex, fragment, profile)


def stage_result(
    report: ProgramReport, src: ShaderSource, *, program: str | None = None
) -> ValidationReport:
    """The part of a program report that concerns one stage's files."""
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
        driver=report.driver,
        disagreements=report.disagreements,
    )


def program_results(
    vertex: ShaderSource,
    fragment: ShaderSource,
    profile: Any,
    *,
    program: str | None = None,
    driver: bool = False,
) -> tuple[ValidationReport, ValidationReport]:
    """Check a program and split the result into one :class:`ValidationReport` per stage.

    A diagnostic goes to the stage whose files it names; one in a file both stages include,
    or with no line, is listed by both.
    """
    report = validate_sources(vertex, fragment, profile, driver=driver)
    return stage_result(report, vertex, program=program), stage_result(
        report, fragment, program=program
    )


def validate_shader(
    path: str | os.PathLike[str],
    device: Any = "droid",
    defines: Mapping[str, str | int | float] | None = None,
    *,
    driver: bool = False,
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
    driver : bool
        Also compile the stage in the real OpenGL ES driver.

    Returns
    -------
    ValidationReport
        ``ok`` is False when any error was found; ``diagnostics`` locate each finding.
        A lone stage is not linked, so the cross-stage rules need :func:`analyze_program`.
    """
    profile = resolve_profile(device)
    src = load_source(path, defines, profile=profile.name)
    pair = (src, None) if src.stage == "vertex" else (None, src)
    report = validate_sources(pair[0], pair[1], profile, driver=driver)
    return stage_result(report, src)
