"""GLSL ES 1.00 shader validation against 2010-era Android GPU profiles (no GL needed).

``source``    load ``glsl_es/`` shaders with ``#include`` and ``#define`` variants
              (:class:`ShaderSource`, line mapping through ``#line``);
``validate``  glslang per device profile plus the checks it lacks → :class:`Diagnostic` s;
``packing``   the Appendix A §7 uniform / varying packing algorithm;
``opcount``   static operation counts → cycles per vertex / fragment per GPU family;
``ast``       reading glslang's ``-i`` AST dump and its linker objects.

Example::

    from andar_py.glsl import validate_shader
    report = validate_shader("reflection.frag", device="droid", defines={"FRESNEL": 1})
    for d in report.diagnostics:
        print(d.format())

Nothing here imports moderngl: validation runs on machines without GL.
"""

from __future__ import annotations

from .packing import PackResult, pack
from .source import ShaderSource, load_manifest, load_source
from .validate import (
    Diagnostic,
    ProgramReport,
    Rule,
    Severity,
    ValidationReport,
    analyze_program,
    program_results,
    validate_shader,
    validate_sources,
)

__all__ = [
    "Diagnostic",
    "PackResult",
    "ProgramReport",
    "Rule",
    "Severity",
    "ShaderSource",
    "ValidationReport",
    "analyze_program",
    "load_manifest",
    "load_source",
    "pack",
    "program_results",
    "validate_shader",
    "validate_sources",
]
