"""Camera intrinsics and lens distortion: ARToolKit ``camera_para.dat`` and OpenCV-style files.

Conventions
-----------
- **Image**: origin top-left, x right, y down, pixel *centres* at integer coordinates (OpenCV).
- **Camera frame**: x right, y down, z forward, millimetres (ARToolKit and OpenCV agree).
- **Ideal** pixels are where a pinhole camera with matrix ``K`` puts a point; **observed** pixels
  are where the real (distorted) lens puts it.

Modules
-------
- :mod:`~andar_py.camera.params`: :class:`CameraParams` (size, ``K``, distortion, projection,
  undistortion, resizing, the GL projection).
- :mod:`~andar_py.camera.distortion`: :class:`DistortionModel`, the ARToolKit v1–v5 and OpenCV
  models, the undistortion solvers and the OpenCV approximation fit.
- :mod:`~andar_py.camera.formats`: ``camera_para.dat`` v1–v5, YAML / JSON and OpenCV
  ``FileStorage`` files (layouts in its docstring).
"""

from __future__ import annotations

# ``_float_array`` stays importable here under its old name: the tracking package validates
# its arrays with it.
from ._checks import float_array as _float_array  # noqa: F401
from .constants import DAT_SIZES, FAR_MM, NEAR_MM, UNDISTORT_MAX_ITERATIONS, UNDISTORT_TOL_PX
from .distortion import DistortionModel
from .params import CameraParams

__all__ = [
    "DAT_SIZES",
    "FAR_MM",
    "NEAR_MM",
    "UNDISTORT_MAX_ITERATIONS",
    "UNDISTORT_TOL_PX",
    "CameraParams",
    "DistortionModel",
]
