"""The per-frame state passes read and write."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..scene import DepthMode, RenderOptions

if TYPE_CHECKING:
    from .context import RenderContext

__all__ = ["FrameState"]


@dataclass(eq=False)
class FrameState:
    """What one frame's passes share.

    Attributes
    ----------
    gpu : RenderContext
        GL resources through the profile-guarded DeviceContext.
    projection : (4, 4) float64
        GL projection (row-major) of the render size; eye space is arglCameraViewRH's.
    size : (width, height)
        Render (screen) size, px.
    clip : (near, far)
        Clip distances of ``projection``, mm.
    options : RenderOptions
        The scene's render options.
    depth_mode : DepthMode
        TEXTURE or PACKED, already resolved from ``options.depth`` and the profile.
    camera_defines : dict
        Defines of the camera-sampling variant (``{}`` or ``{"CAMERA_YUV": 1, ...}``).
    resources : dict
        Named intermediate results (textures, boxes) by the pass that made them.
    keep_intermediates : bool
        Read every intermediate back into ``intermediates`` (tests, studies).
    """

    gpu: RenderContext
    projection: np.ndarray
    size: tuple[int, int]
    clip: tuple[float, float]
    options: RenderOptions
    depth_mode: DepthMode
    camera_defines: dict[str, int]
    resources: dict[str, Any] = field(default_factory=dict)
    stats: dict[str, Any] = field(default_factory=dict)
    keep_intermediates: bool = False
    intermediates: dict[str, np.ndarray] = field(default_factory=dict)
