"""Benchmark workloads: synthetic camera frames with ground truth, and the scenes the
benchmarks, ``andar bench devices``, calibration and the studies render.

This package sits above ``tracking`` and ``render`` (it uses both); nothing below imports it.
"""

from __future__ import annotations

from .scenes import BENCH_EFFECTS, bench_frame, bench_scene, bench_trace
from .synth import (
    SynthFrame,
    default_camera,
    default_frame,
    hiro_image,
    look_at,
    marker_corners_3d,
    render_marker_frame,
)

__all__ = [
    "BENCH_EFFECTS",
    "SynthFrame",
    "bench_frame",
    "bench_scene",
    "bench_trace",
    "default_camera",
    "default_frame",
    "hiro_image",
    "look_at",
    "marker_corners_3d",
    "render_marker_frame",
]
