"""Shared test utilities: synthetic marker poses, glare and marker images.

The synthetic frames themselves come from the library (:mod:`andar_py.bench.synth`, also used
by the demo and the benchmarks); tests import them from there.
"""

from __future__ import annotations

from .frames import add_glare, marker_image_from_pattern, pose_at, rotation_error_deg

__all__ = ["add_glare", "marker_image_from_pattern", "pose_at", "rotation_error_deg"]
