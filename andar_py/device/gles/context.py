"""DeviceContext: the profile-guarded GLES 2.0 context, composed of one part per concern.

========================  ===========================================================
part                      what it does
========================  ===========================================================
``_base.DeviceBase``      shared state; rules (strict raises, emulate warns); labels
                          and owned GL objects; viewport clamp and framebuffer binds
``frames.FrameMixin``     begin_frame / trace / end_frame, make_current, release
``textures.TextureMixin`` texture, cube_map, depth_texture, renderbuffer, upload
``framebuffers``          framebuffer, attach_cube_face, bind_framebuffer, clear, read
``programs``              program (compile here, judge with the shader validator)
``draws.DrawMixin``       geometry, update_geometry, draw
========================  ===========================================================
"""

from __future__ import annotations

import os
from typing import Any

import moderngl

from ..._io import brief
from ...errors import ConfigError
from ...profiles import DeviceProfile, load_profile
from .. import _glraw
from ..trace import SCREEN, TraceBuilder
from ._base import Mode, check_size
from ._egl import create_context
from .draws import DrawMixin
from .framebuffers import FramebufferMixin
from .frames import FrameMixin
from .programs import ProgramMixin
from .resources import Framebuffer, Renderbuffer
from .textures import TextureMixin

__all__ = ["DeviceContext"]


def _check_profile_arg(profile: Any) -> DeviceProfile:
    if not isinstance(profile, (str, os.PathLike, DeviceProfile)):
        raise ConfigError(
            "profile must be a DeviceProfile, a bundled profile name ('droid', 'harmony', "
            f"'xoom', 'es2-minimum', 'desktop') or a YAML path, got {brief(profile)}",
            key="profile",
            value=profile,
        )
    return load_profile(profile)


class DeviceContext(FrameMixin, TextureMixin, FramebufferMixin, ProgramMixin, DrawMixin):
    """A profile-guarded GLES 2.0 context over moderngl, recording a :class:`FrameTrace`.

    Parameters
    ----------
    profile : DeviceProfile or str
        A profile or a bundled name (``"droid"``, ``"harmony"``, ``"xoom"``, ``"es2-minimum"``,
        ``"desktop"``) or a YAML path.
    mode : {"emulate", "strict"}
        See :mod:`andar_py.device.gles`.
    size : (int, int), optional
        Screen size in pixels; default the profile's display size.
    ctx : moderngl.Context, optional
        An existing context to share (tests pass one session context). Default: a new
        standalone EGL context, released by :meth:`release`.

    Raises
    ------
    ConfigError
        A wrong argument (type or value), naming it.
    RenderError
        No EGL context could be created (with what the driver said and an install hint).
    ProfileViolation
        strict mode and ``size`` exceeds MAX_VIEWPORT_DIMS.

    Examples
    --------
    >>> dc = DeviceContext("droid", "emulate", size=(854, 480))            # doctest: +SKIP
    >>> cam = dc.texture("camera", (640, 480), 3)                           # NPOT, clamp, linear
    >>> dc.upload(cam, frame_rgb)                                           # (480, 640, 3) uint8
    >>> dc.bind_framebuffer("screen"); dc.clear((0, 0, 0, 1))
    >>> dc.draw(prog, quad, textures={"u_camera": cam}, depth_test=False)
    >>> trace = dc.end_frame()
    """

    def __init__(
        self,
        profile: DeviceProfile | str,
        mode: Mode | str = "emulate",
        *,
        size: tuple[int, int] | None = None,
        ctx: moderngl.Context | None = None,
    ) -> None:
        self._released = False
        self._labels = set()
        self._owned = []
        self._pending = []
        self._black = {}
        self._programs_bound = None
        if ctx is not None and not isinstance(ctx, moderngl.Context):
            raise ConfigError(
                f"ctx must be a moderngl.Context or None, got {brief(ctx)}", key="ctx", value=ctx
            )
        self.profile = _check_profile_arg(profile)
        try:
            self.mode = Mode(mode)
        except ValueError:
            raise ConfigError(
                f"mode must be 'strict' or 'emulate', got {brief(mode)}", key="mode", value=mode
            ) from None
        self.size = check_size("size", self.profile.display.size if size is None else size)
        self._builder = TraceBuilder(self._meta())
        # the window may exceed MAX_VIEWPORT_DIMS (strict raises before any GL object exists)
        self._clamp_viewport((0, 0, *self.size), f"DeviceContext(size={self.size!r})")
        self._own_ctx = ctx is None
        self.ctx = create_context() if ctx is None else ctx
        self.ctx.__enter__()  # a shared ctx may not be the current one (see make_current)
        color = self._own(self.ctx.renderbuffer(self.size, 4))
        depth = self._own(self.ctx.depth_renderbuffer(self.size))
        if self.profile.depth_bits != 24:
            _glraw.set_depth_storage(depth.glo, self.profile.depth_bits, self.size)
        self.screen = Framebuffer(
            SCREEN,
            self.size,
            Renderbuffer("screen.color", self.size, False, 0, "rgba8", color),
            Renderbuffer("screen.depth", self.size, True, self.profile.depth_bits, "", depth),
            self._own(self.ctx.framebuffer([color], depth)),
        )
        self._bound = self.screen
        self._use(self.screen)  # GL's own binding must match: a standalone ctx has no window

    def __enter__(self) -> DeviceContext:
        return self

    def __repr__(self) -> str:
        state = "released" if self._released else f"{self.size[0]}x{self.size[1]}"
        return f"DeviceContext({self.profile.name!r}, {self.mode.value!r}, {state})"
