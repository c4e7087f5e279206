"""Shared test utilities: synthetic marker frames and their ground truth.

The renderer itself lives in the library (:mod:`andar_py.bench.synth`, also used by the demo
and the benchmarks); it is re-exported here with the test-only utilities.
"""

from __future__ import annotations

from andar_py.bench.synth import (
    SynthFrame,
    default_camera,
    default_frame,
    hiro_image,
    look_at,
    marker_corners_3d,
    render_marker_frame,
)

from .frames import (
    add_glare,
    frontal_canvas,
    marker_image_from_pattern,
    pose_at,
    rotation_error_deg,
)

__all__ = [
    "SynthFrame",
    "add_glare",
    "default_camera",
    "default_frame",
    "frontal_canvas",
    "hiro_image",
    "look_at",
    "marker_corners_3d",
    "marker_image_from_pattern",
    "pose_at",
    "render_marker_frame",
    "rotation_error_deg",
]
