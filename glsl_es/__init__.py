"""The GLSL ES 1.00 shaders of andar_py, shipped as package data.

The shaders are files (``*.vert``, ``*.frag``, ``include/*.glsl``) valid as GLSL ES
on disk; this module only tells where they are. Load them through
:mod:`andar_py.render.programs`.
"""

from pathlib import Path

__all__ = ["SHADER_DIR"]

SHADER_DIR = Path(__file__).resolve().parent
