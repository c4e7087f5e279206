"""Shadow pass: a soft contact shadow on the marker plane under one object.

Not part of the paper; it grounds virtual objects in the camera image. The shadow is an
ellipse covering the object's footprint (its AABB, in the marker frame, projected onto
the marker plane z = 0), darkest at the centre and fading with the object's height above
the plane. Drawn with blending and without depth writes, right after the background and
before any object, so objects always cover it. Enabled by the scene option
``shadows: true``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..constants import SHADOW_GROWTH, SHADOW_LIFT_MM, SHADOW_STRENGTH
from ._object import ObjectDraw
from .base import Pass, PassTarget

if TYPE_CHECKING:
    from ..state import FrameState

__all__ = ["ShadowPass", "shadow_quad"]


def shadow_quad(draw: ObjectDraw) -> tuple[np.ndarray, float]:
    """Unit square → marker plane map for the object's shadow, and the shadow's alpha.

    Returns
    -------
    quad : (4, 4) float64
        Maps ``(u, v, 0, 1)``, u, v in [-1, 1], to the marker frame (mm), row-major.
    strength : float
        ``SHADOW_STRENGTH`` scaled down with the object's height above the plane.
    """
    corners = draw.obj.mesh.aabb.corners()
    t = draw.obj.transform
    marker_pts = corners @ t[:3, :3].T + t[:3, 3]
    mn, mx = marker_pts.min(axis=0), marker_pts.max(axis=0)
    centre = 0.5 * (mn + mx)
    half = np.maximum(0.5 * (mx - mn)[:2] * SHADOW_GROWTH, 1e-3)
    size = float(max(half.max(), 1e-3))
    height = max(float(mn[2]), 0.0)
    strength = SHADOW_STRENGTH * float(np.exp(-height / size))
    quad = np.eye(4)
    quad[0, 0], quad[1, 1] = half
    quad[:3, 3] = (centre[0], centre[1], SHADOW_LIFT_MM)
    return quad, strength


@dataclass(frozen=True, eq=False, repr=False)
class ShadowPass(Pass):
    """Darkens the marker plane under one object (blended, no depth writes)."""

    subject: str
    draw: ObjectDraw
    marker_modelview: np.ndarray  # (4, 4) float64, marker → eye

    kind = "shadow"
    target = PassTarget.SCREEN
    shaders = ("shadow",)

    @property
    def inputs(self) -> tuple[str, ...]:
        return ("screen",)

    @property
    def outputs(self) -> tuple[str, ...]:
        return ("screen",)

    def run(self, state: FrameState) -> None:
        quad, strength = shadow_quad(self.draw)
        if strength <= 0.0:
            return
        gpu = state.gpu
        gpu.bind_screen()
        gpu.draw_shadow(
            gpu.program("shadow", {}),
            state.projection @ self.marker_modelview @ quad,
            strength,
        )
