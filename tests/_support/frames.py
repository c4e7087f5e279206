"""Synthetic-frame utilities on top of :mod:`andar_py.bench.synth`."""

from __future__ import annotations

import cv2
import numpy as np

from andar_py.bench.synth import look_at
from andar_py.tracking.patterns import Pattern


def pose_at(
    tilt_deg: float, yaw_deg: float, distance_mm: float, target=(0.0, 0.0, 0.0)
) -> tuple[np.ndarray, np.ndarray]:
    """Marker → camera pose of a camera ``distance_mm`` away, ``tilt_deg`` off the normal."""
    t, y = np.radians(tilt_deg), np.radians(yaw_deg)
    eye = distance_mm * np.array([np.sin(t) * np.sin(y), -np.sin(t) * np.cos(y), np.cos(t)])
    return look_at(eye + np.asarray(target, float), target_mm=target)


def rotation_error_deg(r_est: np.ndarray, r_true: np.ndarray) -> float:
    """Angle of ``r_est @ r_true.T``, degrees."""
    c = (np.trace(r_est @ r_true.T) - 1.0) / 2.0
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def add_glare(image: np.ndarray, centre, radius: float) -> np.ndarray:
    """A saturated white disc with a soft rim (specular glare), on a copy."""
    out = image.astype(np.float32)
    h, w = out.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w]
    d = np.hypot(xx - centre[0], yy - centre[1])
    a = np.clip((radius - d) / (0.3 * radius) + 1.0, 0.0, 1.0)[..., None]
    out = out * (1 - a) + 255.0 * a
    return np.clip(out, 0, 255).astype(np.uint8)


def marker_image_from_pattern(pattern: Pattern, side_px: int = 200) -> np.ndarray:
    """A printable BGR marker (black border 25 %) whose interior is the pattern's block 0."""
    inner = side_px // 2
    img = np.zeros((side_px, side_px, 3), np.uint8)
    interior = cv2.resize(pattern.image(0), (inner, inner), interpolation=cv2.INTER_NEAREST)
    o = (side_px - inner) // 2
    img[o : o + inner, o : o + inner] = interior
    return img
