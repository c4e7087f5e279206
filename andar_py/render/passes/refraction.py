"""Refraction, last pass (Wyman 2005): front faces refract through two interfaces.

The ray from the eye refracts into the object with 1/eta, travels the thickness (d_V from
the back-face depth at the pixel, or Wyman's d_V/d_N blend with ``thickness: blend``),
refracts out through the back-face normal read where the exit point projects, and looks
up the cube map. Total internal reflection, zero thickness and an exit point off screen
fall back explicitly (see glsl_es/refraction.frag's header).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ...scene import DepthMode, ThicknessMode
from ..constants import FRAGMENT_UNITS_PER_MM
from ._object import ObjectDraw, depth_range, light_direction, transform_uniforms
from .base import Pass, PassTarget

if TYPE_CHECKING:
    from ..state import FrameState

__all__ = ["RefractionPass"]

_DEPTH_DEFINE = {DepthMode.TEXTURE: "DEPTH_TEXTURE", DepthMode.PACKED: "DEPTH_PACKED"}


@dataclass(frozen=True, eq=False, repr=False)
class RefractionPass(Pass):
    """Draws one refractive object on the screen."""

    subject: str
    draw: ObjectDraw
    depth: DepthMode = DepthMode.PACKED

    kind = "refraction"
    target = PassTarget.SCREEN
    shaders = ("refraction",)

    @property
    def inputs(self) -> tuple[str, ...]:
        return (
            f"cube[{self.draw.marker}]",
            f"back_normal[{self.subject}]",
            f"back_depth[{self.subject}]",
            "screen",
        )

    @property
    def outputs(self) -> tuple[str, ...]:
        return ("screen",)

    def defines(self, thickness: ThicknessMode) -> dict[str, int]:
        """The ``refraction`` variant this object needs."""
        d = {_DEPTH_DEFINE[self.depth]: 1}
        if self.draw.obj.material.fresnel:  # type: ignore[union-attr]
            d["FRESNEL"] = 1
        if thickness is ThicknessMode.BLEND:
            d["THICKNESS_DN"] = 1
        return d

    def run(self, state: FrameState) -> None:
        gpu = state.gpu
        mat = self.draw.obj.material
        marker = self.draw.marker
        p = state.projection
        uniforms = transform_uniforms(self.draw, p)
        rng = state.resources.get(f"depth_range[{self.subject}]") or depth_range(
            self.draw, state.clip[0]
        )
        uniforms.update(
            u_env_from_eye=state.resources[f"env_from_eye[{marker}]"],
            u_reflect_from_eye=state.resources[f"reflect_env[{marker}]"],
            u_proj_x=(p[0, 0], p[0, 1], p[0, 2]),
            u_proj_y=(p[1, 1], p[1, 2]),
            u_viewport=(float(state.size[0]), float(state.size[1])),
            u_clip=(state.clip[0] * FRAGMENT_UNITS_PER_MM, state.clip[1] * FRAGMENT_UNITS_PER_MM),
            u_depth_range=rng,
            u_eta=mat.eta,  # type: ignore[union-attr]
            u_tint=mat.tint,  # type: ignore[union-attr]
            u_light_dir=light_direction(),
            u_highlight=mat.highlight,  # type: ignore[union-attr]
            u_f0=mat.reflectance,  # type: ignore[union-attr]
        )
        textures = {
            "u_env": state.resources[f"cube[{marker}]"],
            "u_back_normal": state.resources[f"back_normal[{self.subject}]"],
            "u_back_depth": state.resources[f"back_depth[{self.subject}]"],
        }
        thickness = state.options.thickness
        gpu.bind_screen()
        gpu.draw_mesh(
            gpu.program("refraction", self.defines(thickness)),
            self.draw.obj.mesh,
            uniforms,
            textures,
            with_thickness=thickness is ThicknessMode.BLEND,
        )
