"""What the object passes share: per-object draw data and the transform uniforms."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ...scene import SceneObject
from ..constants import FRAGMENT_UNITS_PER_MM, LIGHT_DIR_EYE, NEAR_PAD_MM

__all__ = ["ObjectDraw", "depth_range", "light_direction", "transform_uniforms"]


@dataclass(frozen=True, eq=False)
class ObjectDraw:
    """One visible object as planned.

    Attributes
    ----------
    modelview : (4, 4) float64
        Object → eye: the marker's modelview @ the object's transform (row-major).
    """

    obj: SceneObject
    modelview: np.ndarray

    @property
    def name(self) -> str:
        return self.obj.name

    @property
    def marker(self) -> str:
        return self.obj.marker


def _normal_matrix(modelview: np.ndarray) -> np.ndarray:
    m = modelview[:3, :3]
    det = float(np.linalg.det(m))
    if not np.isfinite(det) or abs(det) < 1e-12:
        return np.eye(3)
    return np.linalg.inv(m).T


def transform_uniforms(draw: ObjectDraw, projection: np.ndarray) -> dict[str, Any]:
    """``u_modelview``, ``u_projection``, ``u_normal_matrix`` as row-major float64 arrays.

    The context uploads matrices column-major (GLSL's layout), i.e. transposed.
    """
    return {
        "u_modelview": draw.modelview,
        "u_projection": projection,
        "u_normal_matrix": _normal_matrix(draw.modelview),
    }


def depth_range(draw: ObjectDraw, near: float, pad: float = NEAR_PAD_MM) -> tuple[float, float]:
    """(nearest, 1 / (farthest - nearest)) eye distance of the object's box, in fragment units.

    Packed depth stores ``(-z - nearest) / (farthest - nearest)``: the RGBA8 bits cover the
    object's own depth, not the frustum's. ``near`` and ``pad`` are mm; the result is in
    the fragment stage's decimetres (:data:`~andar_py.render.constants.FRAGMENT_UNITS_PER_MM`).
    """
    corners = draw.obj.mesh.aabb.corners()
    eye = corners @ draw.modelview[:3, :3].T + draw.modelview[:3, 3]
    dist = -eye[:, 2]
    nearest = max(float(dist.min()) - pad, near)
    farthest = max(float(dist.max()) + pad, nearest + 2.0 * pad)
    k = FRAGMENT_UNITS_PER_MM
    return nearest * k, 1.0 / ((farthest - nearest) * k)


_LIGHT = np.asarray(LIGHT_DIR_EYE, dtype=np.float64) / np.linalg.norm(LIGHT_DIR_EYE)
_LIGHT.setflags(write=False)


def light_direction() -> np.ndarray:
    """Unit vector toward the camera-fixed light, eye space, (3,) float64 (read-only)."""
    return _LIGHT
