"""The few raw OpenGL calls moderngl cannot make (through ctypes and ``libOpenGL.so.0``).

moderngl cannot attach one face of a cube map to a framebuffer
(``ctx.framebuffer(color_attachments=[cube])`` fails with "invalid color attachment"), but the
Ropinski cube-map construction renders straight into each face. After ``fbo.use()`` on a
framebuffer of the face's size, ``glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0,
GL_TEXTURE_CUBE_MAP_POSITIVE_X + face, cube.glo, 0)`` does it. This is the only module of
andar_py that calls GL directly.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from functools import lru_cache
from typing import Any

from ..errors import RenderError

__all__ = [
    "DEPTH_COMPONENT",
    "GL_COLOR_ATTACHMENT0",
    "GL_FRAMEBUFFER",
    "GL_TEXTURE_CUBE_MAP_POSITIVE_X",
    "attach_cube_face",
    "renderbuffer_depth_bits",
    "set_depth_storage",
]

GL_FRAMEBUFFER = 0x8D40
GL_COLOR_ATTACHMENT0 = 0x8CE0
GL_TEXTURE_CUBE_MAP_POSITIVE_X = 0x8515  # +X, -X, +Y, -Y, +Z, -Z follow in that order
GL_RENDERBUFFER = 0x8D41
GL_RENDERBUFFER_DEPTH_SIZE = 0x8D54
#: Sized depth formats by bits (moderngl always allocates DEPTH_COMPONENT24).
DEPTH_COMPONENT = {16: 0x81A5, 24: 0x81A6, 32: 0x81A7}

_LIBS = ("libOpenGL.so.0", "libOpenGL.so", "libGL.so.1", "libGL.so")


@lru_cache(maxsize=1)
def _gl() -> Any:
    errors = []
    for name in _LIBS:
        try:
            lib = ctypes.CDLL(name)
        except OSError as exc:
            errors.append(f"{name}: {exc}")
            continue
        lib.glFramebufferTexture2D.argtypes = [
            ctypes.c_uint,
            ctypes.c_uint,
            ctypes.c_uint,
            ctypes.c_uint,
            ctypes.c_int,
        ]
        lib.glFramebufferTexture2D.restype = None
        lib.glBindRenderbuffer.argtypes = [ctypes.c_uint, ctypes.c_uint]
        lib.glBindRenderbuffer.restype = None
        lib.glRenderbufferStorage.argtypes = [
            ctypes.c_uint,
            ctypes.c_uint,
            ctypes.c_int,
            ctypes.c_int,
        ]
        lib.glRenderbufferStorage.restype = None
        lib.glGetRenderbufferParameteriv.argtypes = [
            ctypes.c_uint,
            ctypes.c_uint,
            ctypes.POINTER(ctypes.c_int),
        ]
        lib.glGetRenderbufferParameteriv.restype = None
        return lib
    raise RenderError(
        "cannot load the OpenGL library for cube-map face attachment "
        f"({'; '.join(errors)}); install libopengl0 (Debian/Ubuntu: 'apt-get install libopengl0')"
    )


def attach_cube_face(cube_glo: int, face: int, level: int = 0) -> None:
    """Attach ``face`` (0..5 = +X, -X, +Y, -Y, +Z, -Z) of cube map ``cube_glo`` to colour 0.

    The framebuffer to attach to must be bound (``fbo.use()``) just before the call.
    """
    _gl().glFramebufferTexture2D(
        GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_CUBE_MAP_POSITIVE_X + face, cube_glo, level
    )


def set_depth_storage(rb_glo: int, bits: int, size: tuple[int, int]) -> None:
    """Re-allocate depth renderbuffer ``rb_glo`` as DEPTH_COMPONENT{bits} of ``size``.

    The Tegra 2 has only 16-bit depth; moderngl allocates 24, which would hide its z-fighting.
    """
    gl = _gl()
    gl.glBindRenderbuffer(GL_RENDERBUFFER, rb_glo)
    gl.glRenderbufferStorage(GL_RENDERBUFFER, DEPTH_COMPONENT[bits], int(size[0]), int(size[1]))
    gl.glBindRenderbuffer(GL_RENDERBUFFER, 0)


def renderbuffer_depth_bits(rb_glo: int) -> int:
    """``GL_RENDERBUFFER_DEPTH_SIZE`` of renderbuffer ``rb_glo``."""
    gl = _gl()
    value = ctypes.c_int(0)
    gl.glBindRenderbuffer(GL_RENDERBUFFER, rb_glo)
    gl.glGetRenderbufferParameteriv(
        GL_RENDERBUFFER, GL_RENDERBUFFER_DEPTH_SIZE, ctypes.byref(value)
    )
    gl.glBindRenderbuffer(GL_RENDERBUFFER, 0)
    return int(value.value)
