"""Defaults and plausibility bounds of the camera package, each with its unit."""

from __future__ import annotations

from collections.abc import Mapping

from ..limits import MAX_IMAGE_SIDE_PX  # px, documented with the other limits

__all__ = [
    "DAT_SIZES",
    "FAR_MM",
    "IDENTITY_FRAME",
    "MAX_ABS_PARAM",
    "MAX_IMAGE_SIDE_PX",
    "MIN_DIST_SCALE",
    "MIN_FOCAL_PX",
    "MIN_MAT_SCALE",
    "NEAR_MM",
    "UNDISTORT_MAX_ITERATIONS",
    "UNDISTORT_TOL_PX",
]

NEAR_MM = 50.0  # mm, default GL near plane (ARToolKit AR_GL_CLIP_NEAR)
FAR_MM = 5000.0  # mm, default GL far plane (ARToolKit AR_GL_CLIP_FAR)
UNDISTORT_TOL_PX = 1e-9  # px, observed→ideal stops when the re-distorted point is this close
UNDISTORT_MAX_ITERATIONS = 50  # Newton steps at most (quadratic convergence needs < 10 in practice)
MAX_ABS_PARAM = 1e9  # px (or unitless factor), larger magnitudes are rejected as corrupt
MIN_FOCAL_PX = 1e-3  # px, smaller focal lengths are rejected as corrupt
MIN_DIST_SCALE = 1e-6  # ARToolKit's distortion scale s below this is rejected as corrupt
MIN_MAT_SCALE = 1e-12  # mat[2][2] (homogeneous scale, 1.0 in real files) below this is corrupt

#: version → (file length in bytes, number of distortion factors); paramFile.c arParamVersionInfo.
DAT_SIZES: Mapping[int, tuple[int, int]] = {
    1: (136, 4),
    2: (144, 5),
    3: (152, 6),
    4: (176, 9),
    5: (240, 17),
}

#: The identity pixel map ``(ax, bx, ay, by)`` of :attr:`CameraParams.frame`.
IDENTITY_FRAME = (1.0, 0.0, 1.0, 0.0)
