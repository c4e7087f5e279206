"""Device profiles, the profile-guarded GLES context, frame traces and the cost model.

``profile``  re-exported from :mod:`andar_py.profiles` (the data layer below this one);
``gles``     :class:`DeviceContext`, the only way the renderer creates GL objects and draws
             (a package: resources, textures, framebuffers, programs, draws, frames);
``trace``    :class:`FrameTrace`, the ordered record of a frame's GL events;
``cost``     :func:`estimate`, a trace × a profile → :class:`FrameCost` (pure arithmetic).

Names are imported lazily so that loading a profile never imports moderngl.
"""

from __future__ import annotations

import importlib
from typing import Any

from ..profiles import (
    CalibratedParameter,
    DeviceProfile,
    RendererKind,
    load_profile,
    profile_names,
)

_LAZY = {
    "DeviceContext": "andar_py.device.gles",
    "Mode": "andar_py.device.gles",
    "FrameTrace": "andar_py.device.trace",
    "TraceBuilder": "andar_py.device.trace",
    "FrameCost": "andar_py.device.cost",
    "estimate": "andar_py.device.cost",
    "calibration_report": "andar_py.device.cost",
}

__all__ = [
    "CalibratedParameter",
    "DeviceProfile",
    "RendererKind",
    "load_profile",
    "profile_names",
    *sorted(_LAZY),
]


def __getattr__(name: str) -> Any:
    target = _LAZY.get(name)
    if target is None:
        raise AttributeError(f"module 'andar_py.device' has no attribute {name!r}")
    value = getattr(importlib.import_module(target), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
