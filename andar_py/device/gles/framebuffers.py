"""Framebuffers on a DeviceContext: creation, cube-face attachment, binding, clears, readback.

A framebuffer the device would report incomplete (an attachment without storage, or in a
format it cannot render to: ES 2.0 §4.4.5) is still made here, 1 x 1, so that the calls
that follow stay valid GL; its clears and draws are dropped with a warning naming the
attachment's rule (GL_INVALID_FRAMEBUFFER_OPERATION on the device).

Cube faces: moderngl cannot attach one face of a cube map, so :meth:`attach_cube_face` does
it with a raw ``glFramebufferTexture2D`` (:mod:`andar_py.device._glraw`). Faces are numbered
as GL: 0..5 = +X, -X, +Y, -Y, +Z, -Z.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..._io import brief
from ...errors import ConfigError
from ...profiles.rules import Rule
from .. import _glraw
from ..trace import SCREEN
from ._base import DROPPED, DeviceBase, check_face, check_region, check_size
from .resources import CubeMap, Framebuffer, Renderbuffer, Texture, label_of

__all__ = ["FramebufferMixin"]


def _check_attachments(label: str, color: Any, depth: Any) -> None:
    """ConfigError unless ``color`` is a colour attachment and ``depth`` a depth one."""
    if color is not None and not isinstance(color, (Texture, Renderbuffer, CubeMap)):
        raise ConfigError(
            f"framebuffer {label!r}: color= must be a Texture, Renderbuffer or CubeMap, "
            f"got {brief(color)}",
            key="color",
            value=color,
        )
    if depth is not None and not isinstance(depth, (Texture, Renderbuffer)):
        raise ConfigError(
            f"framebuffer {label!r}: depth= must be a depth Texture or Renderbuffer, "
            f"got {brief(depth)}",
            key="depth",
            value=depth,
        )
    if isinstance(color, Texture) and color.depth:
        raise ConfigError(f"framebuffer {label!r}: a depth texture goes in depth=, not color=")
    if isinstance(color, Renderbuffer) and color.depth:
        raise ConfigError(f"framebuffer {label!r}: color= needs a colour attachment")
    if isinstance(depth, Texture) and not depth.depth:
        raise ConfigError(f"framebuffer {label!r}: depth= needs a depth texture or renderbuffer")
    if isinstance(depth, Renderbuffer) and not depth.depth:
        raise ConfigError(f"framebuffer {label!r}: depth= needs a depth renderbuffer")


class FramebufferMixin(DeviceBase):
    """framebuffer, attach_cube_face, bind_framebuffer, bound, clear, read."""

    def framebuffer(
        self,
        label: str,
        color: Texture | Renderbuffer | CubeMap | None = None,
        depth: Texture | Renderbuffer | None = None,
        *,
        size: tuple[int, int] | None = None,
    ) -> Framebuffer:
        """Create a framebuffer object.

        Parameters
        ----------
        label : str
        color : Texture, Renderbuffer or CubeMap, optional
            Colour attachment 0. A CubeMap means "render into its faces": a face is chosen
            with :meth:`attach_cube_face` (face 0 is attached now).
        depth : Renderbuffer or depth Texture, optional
        size : (int, int), optional
            Needed only when neither attachment gives one.

        An attachment in a format the device cannot render to, or without storage, makes the
        framebuffer incomplete: strict raises (``format_render`` / the attachment's rule);
        emulate drops its clears and draws with a warning.
        """
        self._live("framebuffer()")
        _check_attachments(str(label), color, depth)
        sizes = [a.size for a in (color, depth) if a is not None]
        if size is None:
            if not sizes:
                raise ConfigError(f"framebuffer {brief(label)}: give an attachment or size=")
            size = sizes[0]
        size = check_size("size", size)
        if any(s != size for s in sizes):
            raise ConfigError(
                f"framebuffer {brief(label)}: attachments differ in size {sizes!r} (ES 2.0 "
                "requires equal sizes: GL_FRAMEBUFFER_INCOMPLETE_DIMENSIONS)"
            )
        label = self._label(label)
        call = f"framebuffer({label!r}, color={label_of(color)}, depth={label_of(depth)})"
        incomplete = self._attachment_rule(call, color, depth)
        self._clamp_viewport((0, 0, *size), call)
        if isinstance(color, CubeMap) or color is None or incomplete:
            # moderngl needs a real attachment of the right size; cube faces replace it by raw GL.
            color_gl = self._own(self.ctx.texture((1, 1) if incomplete else size, 4))
        else:
            color_gl = color.gl
        depth_gl = depth.gl if depth is not None and not incomplete else None
        fb = Framebuffer(
            label,
            size,
            None if isinstance(color, CubeMap) else color,
            depth,
            self._own(self.ctx.framebuffer([color_gl], depth_gl)),
            incomplete_rule=incomplete,
        )
        self._builder.create("framebuffer", label, size)
        if isinstance(color, CubeMap):
            self.attach_cube_face(fb, color, 0)
        return fb

    def _attachment_rule(self, call: str, color: Any, depth: Any) -> Rule | None:
        """The rule that makes a framebuffer of these attachments incomplete, if any."""
        p = self.profile
        incomplete: Rule | None = None
        if isinstance(color, (Texture, CubeMap)):
            if color.fmt not in p.formats.color_renderable:
                self._violate(
                    Rule.FORMAT_RENDER,
                    call,
                    f"format {color.fmt!r} is not colour-renderable on {p.name} "
                    f"({sorted(p.formats.color_renderable)}): GL_FRAMEBUFFER_UNSUPPORTED",
                )
                incomplete = Rule.FORMAT_RENDER
        for att in (color, depth):
            if att is not None and not att.allocated:
                # every unallocated resource carries the rule that left it without storage
                incomplete = incomplete or att.incomplete_rule
        return incomplete

    def attach_cube_face(self, fb: Framebuffer, cube: CubeMap, face: int | str) -> None:
        """Render into ``face`` of ``cube`` through ``fb`` (raw ``glFramebufferTexture2D``).

        Parameters
        ----------
        fb : Framebuffer
            Its size must equal the cube's face size.
        cube : CubeMap
        face : int (0..5) or str ("+x", "-x", "+y", "-y", "+z", "-z")

        If ``fb`` is the bound framebuffer, the new face counts as a framebuffer switch in the
        trace (a tiler stores the previous face).
        """
        self._live("attach_cube_face()")
        index = check_face(face)
        if not isinstance(fb, Framebuffer) or not isinstance(cube, CubeMap):
            raise ConfigError(
                f"attach_cube_face needs a Framebuffer and a CubeMap, got {brief(fb)} and "
                f"{brief(cube)}"
            )
        if fb.size != cube.size:
            raise ConfigError(
                f"framebuffer {fb.label!r} is {fb.size!r} but cube map {cube.label!r} faces are "
                f"{cube.size!r}"
            )
        if cube.fmt not in self.profile.formats.color_renderable:
            self._violate(
                Rule.FORMAT_RENDER,
                f"attach_cube_face({fb.label!r}, {cube.label!r}, {index})",
                f"format {cube.fmt!r} is not colour-renderable on {self.profile.name}",
            )
            fb.incomplete_rule = Rule.FORMAT_RENDER
        fb.cube, fb.face = cube, index
        if fb.complete and cube.allocated:
            fb.gl.use()
            _glraw.attach_cube_face(cube.gl.glo, index)
        elif not cube.allocated:
            fb.incomplete_rule = cube.incomplete_rule
        if self._bound is fb:
            self._record_bind(fb)
        else:
            self._use(self._bound)

    def bind_framebuffer(self, fb: Framebuffer | str = SCREEN) -> None:
        """Bind ``fb`` (or ``"screen"``) for the following clears and draws.

        The viewport is reset to the whole target (clamped to MAX_VIEWPORT_DIMS). A bind event
        is recorded only when the target changes (a tiler pays for changes, not repeats).
        """
        self._live("bind_framebuffer()")
        target = self._target(fb)
        changed = target is not self._bound or self._builder.target != target.target
        self._bound = target
        self._use(target)
        if changed or not self._builder.events:
            self._record_bind(target)

    def _target(self, fb: Any) -> Framebuffer:
        if isinstance(fb, str) and fb == SCREEN:
            return self.screen
        if not isinstance(fb, Framebuffer):
            raise ConfigError(
                f"fb must be a Framebuffer or 'screen', got {brief(fb)}", key="fb", value=fb
            )
        return fb

    @property
    def bound(self) -> Framebuffer:
        """The bound framebuffer (``self.screen`` for the screen)."""
        return self._bound

    def clear(
        self,
        color: tuple[float, float, float, float] | None = (0.0, 0.0, 0.0, 1.0),
        *,
        depth: bool = True,
        viewport: tuple[int, int, int, int] | None = None,
    ) -> None:
        """Clear the bound framebuffer.

        Parameters
        ----------
        color : (r, g, b, a) in [0, 1], or None
            None leaves colour untouched.
        depth : bool
            Clear depth to 1.0.
        viewport : (x, y, w, h), optional
            Scissored partial clear (GL window coordinates, inside the target); default the
            whole target. On a tiler a partial clear cannot take the fast path (recorded as
            ``whole=False``).
        """
        self._live("clear()")
        fb = self._bound
        if color is not None:
            try:
                ok = len(color) == 4 and all(math.isfinite(float(c)) for c in color)
            except (TypeError, ValueError):
                ok = False
            if not ok:
                raise ConfigError(
                    f"color must be four finite numbers, got {brief(color)}",
                    key="color",
                    value=color,
                )
        if viewport is not None:
            region = check_region("viewport", viewport, fb.size)
            viewport = self._clamp_viewport(region, f"clear(viewport={region!r})")
        px = fb.size[0] * fb.size[1] if viewport is None else viewport[2] * viewport[3]
        if color is None and not depth:
            return
        self._builder.clear(color=color is not None, depth=depth, pixels=px)
        if fb.incomplete_rule is not None:
            self._builder.warn(
                fb.incomplete_rule, f"clear() on {fb.target!r}", f"{DROPPED}, nothing is cleared"
            )
            return
        gl = fb.gl
        old_cm, old_dm = gl.color_mask, gl.depth_mask
        try:
            gl.color_mask = (True, True, True, True) if color is not None else (False,) * 4
            gl.depth_mask = bool(depth)
            r, g, b, a = color if color is not None else (0.0, 0.0, 0.0, 0.0)
            gl.clear(float(r), float(g), float(b), float(a), 1.0, viewport=viewport)
        finally:
            gl.color_mask, gl.depth_mask = old_cm, old_dm

    def read(
        self,
        fb: Framebuffer | str = SCREEN,
        *,
        components: int = 3,
        viewport: tuple[int, int, int, int] | None = None,
        bgr: bool = True,
        record: bool = True,
    ) -> np.ndarray:
        """Read pixels back (``glReadPixels``), recorded as a readback.

        Parameters
        ----------
        fb : Framebuffer or "screen"
        components : {3, 4}
        viewport : (x, y, w, h), optional
            GL window coordinates (origin bottom-left), inside the target.
        bgr : bool
            Return BGR(A) channel order (OpenCV), else RGB(A).
        record : bool
            Record a readback event (default). Pass False when the read only stands in for
            the display (taking the headless frame's picture is not something the device
            app did, and a readback serialises CPU and GPU in the cost model).

        Returns
        -------
        (H, W, components) uint8 ndarray
            Origin top-left (rows flipped from GL's bottom-left). Zeros from a framebuffer the
            device reports incomplete (emulate mode; a warning names its rule).
        """
        self._live("read()")
        target = self._target(fb)
        if components not in (3, 4):
            raise ConfigError(
                f"components must be 3 or 4, got {brief(components)}",
                key="components",
                value=components,
            )
        if viewport is None:
            vp = (0, 0, *target.size)
        else:
            vp = check_region("viewport", viewport, target.size)
        w, h = vp[2], vp[3]
        if record:
            self._builder.readback(target.target, w * h * 4, "rgba8", (w, h))
        if target.incomplete_rule is not None:
            # The desktop stand-in is 1 x 1: reading it at the device's size would return
            # whatever memory lies beyond it.
            self._builder.warn(
                target.incomplete_rule,
                f"read() from {target.target!r}",
                f"{DROPPED}, nothing is read: the pixels are zeros",
            )
            return np.zeros((h, w, components), np.uint8)
        raw = target.gl.read(viewport=vp, components=components)
        img = np.frombuffer(raw, dtype=np.uint8).reshape(h, w, components)[::-1]
        if bgr:
            img = img[..., [2, 1, 0, 3][:components]]
        return np.ascontiguousarray(img)
