"""Reflection pass: the eye ray reflected about the interpolated normal looks up the cube map.

The paper: "we calculate the ray from the eye position to the object and reflect it about
the normal interpolated across the face. GL returns the color at the point where the
reflected ray intersects the cube map". ``u_env_from_eye`` takes the eye-space ray into
the fold frame by a rotation (:func:`andar_py.render.fold.reflect_env_from_eye`), so each
face spans 90 degrees as in an ordinary environment map; optional Schlick Fresnel.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ._object import ObjectDraw, light_direction, transform_uniforms
from .base import Pass, PassTarget

if TYPE_CHECKING:
    from ..state import FrameState

__all__ = ["ReflectionPass"]


@dataclass(frozen=True, eq=False, repr=False)
class ReflectionPass(Pass):
    """Draws one reflective object on the screen."""

    subject: str
    draw: ObjectDraw

    kind = "reflection"
    target = PassTarget.SCREEN
    shaders = ("reflection",)

    @property
    def inputs(self) -> tuple[str, ...]:
        return (f"cube[{self.draw.marker}]", "screen")

    @property
    def outputs(self) -> tuple[str, ...]:
        return ("screen",)

    def run(self, state: FrameState) -> None:
        gpu = state.gpu
        mat = self.draw.obj.material
        marker = self.draw.marker
        defines = {"FRESNEL": 1} if mat.fresnel else {}  # type: ignore[union-attr]
        uniforms = transform_uniforms(self.draw, state.projection)
        uniforms.update(
            u_env_from_eye=state.resources[f"reflect_env[{marker}]"],
            u_tint=mat.tint,  # type: ignore[union-attr]
            u_light_dir=light_direction(),
            u_highlight=mat.highlight,  # type: ignore[union-attr]
            u_base=mat.base,  # type: ignore[union-attr]
            u_f0=mat.f0,  # type: ignore[union-attr]
        )
        textures = {"u_env": state.resources[f"cube[{marker}]"]}
        gpu.bind_screen()
        gpu.draw_mesh(gpu.program("reflection", defines), self.draw.obj.mesh, uniforms, textures)
