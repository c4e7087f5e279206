"""Benchmark workloads: synthetic camera frames with ground truth, the bench scenes, the
recorded frames the device cost model prices, and its calibration against the paper.

This package sits above ``tracking`` and ``render`` (it uses both); nothing below imports it.
"""

from __future__ import annotations

from .calibration import (
    FITS,
    Fit,
    FittedValue,
    calibration_traces,
    check_calibration,
    fit_calibration,
)
from .devices import EffectCost, price_effects
from .scenes import BACKGROUND, EFFECTS, bench_frame, bench_scene
from .synth import (
    SynthFrame,
    default_camera,
    default_frame,
    hiro_image,
    look_at,
    marker_corners_3d,
    render_marker_frame,
)
from .workloads import Workbench, bench_trace, record_trace

__all__ = [
    "BACKGROUND",
    "EFFECTS",
    "FITS",
    "EffectCost",
    "Fit",
    "FittedValue",
    "SynthFrame",
    "Workbench",
    "bench_frame",
    "bench_scene",
    "bench_trace",
    "calibration_traces",
    "check_calibration",
    "default_camera",
    "default_frame",
    "fit_calibration",
    "hiro_image",
    "look_at",
    "marker_corners_3d",
    "price_effects",
    "record_trace",
    "render_marker_frame",
]
