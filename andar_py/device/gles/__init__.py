"""DeviceContext: a moderngl (EGL) context that behaves like a 2010-era GLES 2.0 device.

The renderer creates every texture, cube map, depth texture, renderbuffer, framebuffer and
program through a :class:`DeviceContext`, and issues every clear, draw and readback through it.
Each call is checked against the :class:`~andar_py.device.DeviceProfile` and recorded in a
:class:`~andar_py.device.FrameTrace` (fragment counts from samples-passed queries).

The package holds one module per concern (:mod:`.context` lists them): ``resources`` (the
objects handed out), ``textures``, ``framebuffers``, ``programs``, ``draws`` and ``frames``
(a frame's lifecycle and its trace). moderngl is imported only by this package; the few raw
GL calls moderngl cannot make are in :mod:`andar_py.device._glraw`.

Modes
-----
``"strict"``
    A call the device could not do raises :class:`~andar_py.errors.ProfileViolation`
    ``(rule, call, profile, detail)``, ``rule`` a :class:`~andar_py.profiles.rules.Rule`.
``"emulate"``
    The call does what the device did, and a warning (rule, call, detail) is recorded in the
    trace. The rules and what the device did for each are listed below (generated from
    :class:`~andar_py.profiles.rules.Rule`, so this table and the code cannot disagree).

Conventions
-----------
- The "screen" is an offscreen RGBA8 framebuffer of ``size`` with a depth renderbuffer of the
  profile's depth bits (16 on Tegra 2, so its z-fighting shows). Headless: nothing is shown.
  Depth *textures* are 24-bit (only the desktop profile can sample them).
- Texture rows are uploaded in order: ``data[0]`` becomes texture row t = 0 (GL's bottom row).
  :meth:`DeviceContext.read` returns images with origin top-left (rows flipped from GL).
- Matrices passed as ``uniforms`` may be numpy (4, 4) / (3, 3) row-major (transposed to GL's
  column-major here) or flat (16,) / (9,) already column-major float32.
- Cube faces are numbered as GL: 0..5 = +X, -X, +Y, -Y, +Z, -Z.
"""

from __future__ import annotations

from ...profiles.rules import Scope, rules_table
from ._base import Mode
from .context import DeviceContext
from .resources import (
    CUBE_FACES,
    CubeMap,
    Framebuffer,
    Geometry,
    Program,
    Renderbuffer,
    Texture,
)

__all__ = [
    "CUBE_FACES",
    "CubeMap",
    "DeviceContext",
    "Framebuffer",
    "Geometry",
    "Mode",
    "Program",
    "Renderbuffer",
    "Texture",
    "rules_doc",
]


def rules_doc() -> str:
    """The Rules section of this module's docstring: every GL-call and shader-limit rule."""
    return "\n\n".join(
        [
            "Rules\n-----",
            "GL calls (textures, framebuffers, draws):",
            rules_table(Scope.GL),
            "Programs against the profile's limits (from the shader validator's report):",
            rules_table(Scope.SHADER),
        ]
    )


if __doc__ is not None:  # python -OO strips docstrings
    __doc__ += "\n" + rules_doc() + "\n"
