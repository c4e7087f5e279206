"""GLSL ES 1.00 shader validation against 2010-era Android GPU profiles, with a real driver's
second opinion.

``source``        load ``glsl_es/`` shaders with ``#include`` and ``#define`` variants
                  (:class:`ShaderSource`, line mapping through ``#line``);
``lexer``,
``preprocessor``  the GLSL ES 1.00 character set, comments, tokens and preprocessor (§3.1-§3.5);
``glslang``       glslang on the preprocessed stages, batched, with each profile's limits;
``language``      the GLSL ES 1.00 rules glslang misses or gets wrong (cross-stage linkage,
                  invariance, uniforms, structures in signatures, fragment outputs, ...);
``checks``        the device limits (Appendix A §7 packing, attributes, samplers, highp, ...);
``validate``      the pipeline and the entry points → :class:`ProgramReport` /
                  :class:`ValidationReport` of :class:`Diagnostic` s;
``driver``        a real OpenGL ES context (EGL + libGLESv2 through ctypes) compiling and
                  linking the same programs; ``verdicts`` says which checks each source owns and
                  where the driver disagrees;
``deqp``          dEQP's shader-library ``.test`` format, to measure agreement with the
                  conformance suite;
``packing``, ``opcount``, ``ast``  the §7 packing algorithm, the static cost, glslang's AST dump.

Example::

    from andar_py.glsl import validate_shader
    report = validate_shader("reflection.frag", device="droid", defines={"FRESNEL": 1})
    for d in report.diagnostics:
        print(d.format())

Nothing here imports moderngl: validation runs on machines without GL, and the driver check
uses its own EGL context on a thread of its own.
"""

from __future__ import annotations

from .driver import DriverUnavailable, DriverVerdict, get_driver
from .packing import PackResult, pack
from .report import Diagnostic, ProgramReport, Severity, ValidationReport
from .source import ShaderSource, load_manifest, load_source
from .validate import (
    Rule,
    analyze_program,
    program_results,
    validate_programs,
    validate_shader,
    validate_sources,
)

__all__ = [
    "Diagnostic",
    "DriverUnavailable",
    "DriverVerdict",
    "PackResult",
    "ProgramReport",
    "Rule",
    "Severity",
    "ShaderSource",
    "ValidationReport",
    "analyze_program",
    "get_driver",
    "load_manifest",
    "load_source",
    "pack",
    "program_results",
    "validate_programs",
    "validate_shader",
    "validate_sources",
]
