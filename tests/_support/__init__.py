"""Helpers shared by the tests: synthetic marker frames and their ground truth."""

from __future__ import annotations

from .frames import (
    add_glare,
    frontal_canvas,
    marker_image_from_pattern,
    pose_at,
    rotation_error_deg,
)

__all__ = [
    "add_glare",
    "frontal_canvas",
    "marker_image_from_pattern",
    "pose_at",
    "rotation_error_deg",
]
