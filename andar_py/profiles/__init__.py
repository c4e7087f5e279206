"""Device profiles as plain data: the bottom layer that ``glsl`` and ``device`` both read.

``profile``  loads the bundled ``*.yaml`` files beside it (or a user's file) into frozen
             :class:`DeviceProfile` values; nothing here imports moderngl, OpenCV or glslang.
"""

from __future__ import annotations

from .profile import (
    COLOR_FORMATS,
    DEPTH_FORMATS,
    LIMIT_KEYS,
    PROFILE_DIR,
    CalibratedParameter,
    CpuSpec,
    DeviceProfile,
    Display,
    DriverFactors,
    Formats,
    GpuRates,
    NpotRules,
    RendererKind,
    TrackingCost,
    load_profile,
    profile_names,
)

__all__ = [
    "COLOR_FORMATS",
    "DEPTH_FORMATS",
    "LIMIT_KEYS",
    "PROFILE_DIR",
    "CalibratedParameter",
    "CpuSpec",
    "DeviceProfile",
    "Display",
    "DriverFactors",
    "Formats",
    "GpuRates",
    "NpotRules",
    "RendererKind",
    "TrackingCost",
    "load_profile",
    "profile_names",
]
