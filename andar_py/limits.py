"""The documented limits on what andar_py reads, each with its unit.

Every limit is enforced before the work it protects starts, and the error that enforces it
names the limit (``andar_py.limits.MAX_CONFIG_FILE_BYTES``), the file and the value found. The
numbers are far above anything a real file of that kind holds; they exist so that a hostile or
broken input (``/dev/zero``, a YAML alias bomb, a 1,000-level nesting) fails fast and small
instead of running the machine out of memory.
"""

from __future__ import annotations

__all__ = [
    "MAX_CONFIG_FILE_BYTES",
    "MAX_DEQP_FILE_BYTES",
    "MAX_EXPRESSION_DEPTH",
    "MAX_MACRO_NESTING",
    "MAX_NESTING_DEPTH",
    "MAX_PATTERN_FILE_BYTES",
    "MAX_PREPROCESSED_TOKENS",
    "MAX_SHADER_FILE_BYTES",
    "MAX_STRUCTURE_VALUES",
    "MAX_TRACE_FILE_BYTES",
]

#: Camera YAML/JSON, scene, device-profile, shader-manifest and bundle-manifest files.
MAX_CONFIG_FILE_BYTES = 4 * 2**20  # bytes (a real one is under 50 KB)
#: ARToolKit ``.patt`` files and ``camera_para.dat`` (a 64x64 pattern is about 200 KB).
MAX_PATTERN_FILE_BYTES = 2 * 2**20  # bytes
#: Recorded ``FrameTrace`` JSON files.
MAX_TRACE_FILE_BYTES = 256 * 2**20  # bytes
#: GLSL source files (each ``#include`` counted on its own).
MAX_SHADER_FILE_BYTES = 2**20  # bytes
#: dEQP shader-library ``.test`` files (the largest GLES2 one is about 190 KB).
MAX_DEQP_FILE_BYTES = 4 * 2**20  # bytes
#: Tokens of one shader stage after preprocessing (a real shader has a few thousand; the cap
#: stops exponential macro definitions such as ``#define B A A`` chains).
MAX_PREPROCESSED_TOKENS = 200_000  # tokens
#: Open blocks plus the operators of one statement in a shader stage: an upper bound on the
#: depth of glslang's syntax tree, whose text dump grows with the square of the depth (a
#: 500-term expression is 500 deep and dumps about 0.5 MB; 20,000 would dump 800 MB).
MAX_EXPRESSION_DEPTH = 2_000  # levels
#: Macro invocations nested inside macro arguments, ``F(F(F(...)))`` (real shaders: under 5).
MAX_MACRO_NESTING = 256  # levels
#: Levels of nested mappings and lists in a YAML or JSON file.
MAX_NESTING_DEPTH = 64  # levels (real files use at most 6)
#: Values (scalars, lists and mappings) a YAML file holds once its aliases are expanded.
MAX_STRUCTURE_VALUES = 200_000  # values (a 500-object scene holds about 15,000)
