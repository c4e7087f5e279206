"""Shader loading for the renderer: ``glsl_es/`` files by name, with ``#define`` variants.

The loader itself lives in :mod:`andar_py.glsl.source` so that shader validation works
without importing anything GL-related; this module is the renderer-facing name of it.
See that module for the ``#include`` / ``#define`` / ``#line`` rules and the cache.

Examples
--------
>>> from andar_py.render.programs import load_source
>>> src = load_source("reflection.frag", {"FRESNEL": 1}, profile="droid")  # doctest: +SKIP
>>> src.stage, src.origin(0, 12)  # doctest: +SKIP
('fragment', (PosixPath('.../glsl_es/reflection.frag'), 12))
"""

from __future__ import annotations

from ..glsl.source import (
    INCLUDE_DIR,
    MANIFEST_PATH,
    MAX_INCLUDE_DEPTH,
    ShaderSource,
    Stage,
    clear_cache,
    load_manifest,
    load_source,
    normalize_defines,
    stage_of,
)

__all__ = [
    "INCLUDE_DIR",
    "MANIFEST_PATH",
    "MAX_INCLUDE_DEPTH",
    "ShaderSource",
    "Stage",
    "clear_cache",
    "load_manifest",
    "load_source",
    "normalize_defines",
    "stage_of",
]
