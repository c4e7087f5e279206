"""Refraction, first pass(es) (Wyman 2005): the object's back faces to textures.

Front faces are culled and the depth test keeps the nearest back face. Output
``back_normal[<obj>]``: RGBA8, eye-space normal as ``0.5 n + 0.5``, coverage in alpha.
Depth of the same surface goes either

* to a depth texture attached to the same framebuffer (``DepthMode.TEXTURE``; needs
  ``GL_OES_depth_texture``; on Tegra 2, which lacks it, the emulated device gives the
  paper's solid black), or
* through a second draw (:class:`RefractionDepthPass`) into an RGBA8 texture holding the
  linear depth packed by the shader (``DepthMode.PACKED``, every ES 2.0 device).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ...scene import DepthMode
from ._object import ObjectDraw, depth_range, transform_uniforms
from .base import Pass, PassTarget

if TYPE_CHECKING:
    from ..state import FrameState

__all__ = ["RefractionBackPass", "RefractionDepthPass"]


@dataclass(frozen=True, eq=False, repr=False)
class RefractionBackPass(Pass):
    """Back-face normals (and, with a depth texture, depth) of one refractive object."""

    subject: str
    draw: ObjectDraw
    depth: DepthMode = DepthMode.PACKED

    kind = "refraction_back"
    target = PassTarget.FBO
    shaders = ("refraction_back",)

    @property
    def outputs(self) -> tuple[str, ...]:
        extra = (f"back_depth[{self.subject}]",) if self.depth is DepthMode.TEXTURE else ()
        return (f"back_normal[{self.subject}]", *extra)

    def run(self, state: FrameState) -> None:
        gpu = state.gpu
        with_depth_texture = self.depth is DepthMode.TEXTURE
        target = gpu.offscreen(
            f"back[{self.subject}]", state.size, depth_texture=with_depth_texture
        )
        gpu.bind_offscreen(target)
        gpu.clear(color=(0.0, 0.0, 0.0, 0.0))
        uniforms = transform_uniforms(self.draw, state.projection)
        gpu.draw_mesh(
            gpu.program("refraction_back", {}),
            self.draw.obj.mesh,
            uniforms,
            {},
            cull="front",
        )
        state.resources[f"back_normal[{self.subject}]"] = target.color
        if with_depth_texture:
            state.resources[f"back_depth[{self.subject}]"] = target.depth
        if state.keep_intermediates:
            state.intermediates[f"back_normal[{self.subject}]"] = gpu.read_texture(target.color)
            if with_depth_texture:
                state.intermediates[f"back_depth[{self.subject}]"] = gpu.read_depth(target)


@dataclass(frozen=True, eq=False, repr=False)
class RefractionDepthPass(Pass):
    """Back-face linear depth packed into RGBA8 (devices without depth textures)."""

    subject: str
    draw: ObjectDraw

    kind = "refraction_depth"
    target = PassTarget.FBO
    shaders = ("refraction_back",)

    @property
    def outputs(self) -> tuple[str, ...]:
        return (f"back_depth[{self.subject}]",)

    def run(self, state: FrameState) -> None:
        gpu = state.gpu
        target = gpu.offscreen(f"depth[{self.subject}]", state.size, depth_texture=False)
        gpu.bind_offscreen(target)
        gpu.clear(color=(0.0, 0.0, 0.0, 0.0))
        rng = depth_range(self.draw, state.clip[0])
        uniforms = transform_uniforms(self.draw, state.projection)
        uniforms["u_depth_range"] = rng
        gpu.draw_mesh(
            gpu.program("refraction_back", {"DEPTH_PACKED": 1}),
            self.draw.obj.mesh,
            uniforms,
            {},
            cull="front",
        )
        state.resources[f"back_depth[{self.subject}]"] = target.color
        state.resources[f"depth_range[{self.subject}]"] = rng
        if state.keep_intermediates:
            state.intermediates[f"back_depth[{self.subject}]"] = gpu.read_texture(target.color)
