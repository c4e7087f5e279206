"""Diffuse pass: Lambert shading for objects that neither reflect nor refract."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ._object import ObjectDraw, light_direction, transform_uniforms
from .base import Pass, PassTarget

if TYPE_CHECKING:
    from ..state import FrameState

__all__ = ["DiffusePass"]


@dataclass(frozen=True, eq=False, repr=False)
class DiffusePass(Pass):
    """Draws one diffuse object on the screen (depth-tested against the others)."""

    subject: str
    draw: ObjectDraw

    kind = "diffuse"
    target = PassTarget.SCREEN
    shaders = ("diffuse",)

    @property
    def inputs(self) -> tuple[str, ...]:
        return ("screen",)

    @property
    def outputs(self) -> tuple[str, ...]:
        return ("screen",)

    def run(self, state: FrameState) -> None:
        gpu = state.gpu
        mat = self.draw.obj.material
        uniforms = transform_uniforms(self.draw, state.projection)
        uniforms.update(
            u_color=mat.color,  # type: ignore[union-attr]
            u_light_dir=light_direction(),
            u_ambient=mat.ambient,  # type: ignore[union-attr]
        )
        gpu.bind_screen()
        gpu.draw_mesh(gpu.program("diffuse", {}), self.draw.obj.mesh, uniforms, {})
