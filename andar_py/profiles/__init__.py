"""Device profiles as plain data: the bottom layer that ``glsl`` and ``device`` both read.

``profile``  loads the bundled ``*.yaml`` files beside it (or a user's file) into frozen
             :class:`DeviceProfile` values;
``rules``    the one :class:`~andar_py.profiles.rules.Rule` enum: every rule a profile or the
             GLSL ES 1.00 subset imposes, with its scope, source and emulated behaviour.

Nothing here imports moderngl, OpenCV or glslang.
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
