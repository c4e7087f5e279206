"""GLSL ES 1.00 shader validation against 2010-era Android GPU profiles (no GL needed)."""

from __future__ import annotations

from .source import ShaderSource, load_manifest, load_source

__all__ = ["ShaderSource", "load_manifest", "load_source"]
