"""Background pass: the camera frame, drawn as a full-screen quad on the screen.

The frame is an NPOT texture (640x480): created with CLAMP_TO_EDGE and LINEAR filtering
and no mipmaps, the only NPOT state core ES 2.0 samples (devices.md §4; anything else is
an incomplete texture that samples black). A :class:`~andar_py.render.YuvPlanes` frame is
drawn with the ``CAMERA_YUV`` variant: Y as LUMINANCE, chroma as LUMINANCE_ALPHA,
converted in the shader (BT.601 video range).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from .base import Pass, PassTarget

if TYPE_CHECKING:
    from ..state import FrameState

__all__ = ["BackgroundPass"]


@dataclass(frozen=True, eq=False, repr=False)
class BackgroundPass(Pass):
    """Clears the screen and draws the camera frame over it."""

    subject: str = ""

    kind = "background"
    target = PassTarget.SCREEN
    shaders = ("background",)

    @property
    def inputs(self) -> tuple[str, ...]:
        return ("camera",)

    @property
    def outputs(self) -> tuple[str, ...]:
        return ("screen",)

    def run(self, state: FrameState) -> None:
        gpu = state.gpu
        gpu.bind_screen()
        gpu.clear(color=(0.0, 0.0, 0.0, 1.0))
        prog = gpu.program("background", state.camera_defines)
        gpu.draw_quad(prog, state.resources["camera"])
