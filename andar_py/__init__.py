"""andar_py: AndAR's marker-to-matrix pipeline and its GLES 2.0 reflection and
refraction shaders, run headless under emulated 2010-era Android GPU profiles.

Public contract::

    import andar_py as ar
    cam = ar.CameraParams.load("camera_para.dat")
    hiro = ar.Pattern.load("patt.hiro")
    tracker = ar.Tracker(cam, [ar.MarkerSpec("hiro", hiro, size_mm=80.0)])
    result = tracker.process(frame)                 # TrackingResult
    scene = ar.Scene.load("scene.yaml")
    renderer = ar.Renderer(device="xoom", size=(640, 480))
    out = renderer.render(scene, frame, result)     # Frame(image, trace, stats)
    cost = ar.estimate(out.trace, "droid")          # FrameCost
    report = ar.validate_shader("glsl_es/reflection.frag", device="droid")

Names are imported lazily so that ``import andar_py`` stays cheap and the
tracking half never loads moderngl.
"""

from __future__ import annotations

import importlib
from typing import Any

from .errors import (
    AndarError,
    ConfigError,
    FileAccessError,
    FormatError,
    ProfileError,
    ProfileViolation,
    RenderError,
    SceneError,
    ShaderError,
    TrackingError,
)

__version__ = "0.1.0"

_LAZY = {
    "CameraParams": "andar_py.camera",
    "Pattern": "andar_py.tracking",
    "MarkerSpec": "andar_py.tracking",
    "MarkerPose": "andar_py.tracking",
    "Tracker": "andar_py.tracking",
    "TrackingResult": "andar_py.tracking",
    "Scene": "andar_py.scene",
    "Renderer": "andar_py.render",
    "Frame": "andar_py.render",
    "DeviceProfile": "andar_py.device",
    "DeviceContext": "andar_py.device",
    "load_profile": "andar_py.device",
    "FrameTrace": "andar_py.device",
    "FrameCost": "andar_py.device",
    "estimate": "andar_py.device",
    "validate_shader": "andar_py.glsl",
}

__all__ = [
    "AndarError",
    "ConfigError",
    "FileAccessError",
    "FormatError",
    "ProfileError",
    "ProfileViolation",
    "RenderError",
    "SceneError",
    "ShaderError",
    "TrackingError",
    "__version__",
    *sorted(_LAZY),
]


def __getattr__(name: str) -> Any:
    target = _LAZY.get(name)
    if target is None:
        raise AttributeError(f"module 'andar_py' has no attribute {name!r}")
    value = getattr(importlib.import_module(target), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
