"""Rendering: the paper's reflection and refraction on a tracked camera frame.

``Renderer.render(scene, frame, tracking)`` plans the passes the visible materials need
(:mod:`.plan`), runs them (:mod:`.passes`) through a profile-guarded
:class:`~andar_py.device.DeviceContext` and returns a :class:`Frame` (image, trace, stats).
The cube-map fold's geometry is pure numpy in :mod:`.fold`.
"""

from __future__ import annotations

from .fold import FACE_NAMES, FoldLayout, env_from_eye, fold_layout
from .frames import YuvPlanes
from .plan import DEPTH_PASSES, PASSES_FOR_MATERIAL, PassOrder, pass_names, plan
from .renderer import Frame, Renderer

__all__ = [
    "DEPTH_PASSES",
    "FACE_NAMES",
    "PASSES_FOR_MATERIAL",
    "FoldLayout",
    "Frame",
    "PassOrder",
    "Renderer",
    "YuvPlanes",
    "env_from_eye",
    "fold_layout",
    "pass_names",
    "plan",
]
