"""android_bridge: what crosses the boundary between andar_py and an Android app.

In: camera preview buffers (NV21 / NV12 / YV12 / I420 byte arrays, ``YUV_420_888`` planes)
and the camera's view angles. Out: column-major ``float[16]`` matrices and a per-device
asset bundle (resolved, validated shaders; profile; camera; patterns; manifest).

::

    from android_bridge import Bridge, camera_from_view_angles
    cam = camera_from_view_angles(640, 480, hfov_deg=54.8, vfov_deg=42.5)
    bridge = Bridge(cam, markers={"hiro": "patt.hiro"})
    mats = bridge.process_nv21(data, 640, 480)     # {"hiro": float32[16]}, column-major
    projection = bridge.projection                 # float32[16]

Modules: :mod:`~android_bridge.frames` (buffers → grey / BGR / GPU planes),
:mod:`~android_bridge.intrinsics` (view angles, display rotation and mirroring),
:mod:`~android_bridge.live` (latest-frame processing from a camera thread, the flat entry
points), :mod:`~android_bridge.bundle` (``andar bundle``). Depends on andar_py, never the
reverse.
"""

from __future__ import annotations

import importlib
from typing import Any

_LAZY = {
    "FormatError": "andar_py.errors",
    "Plane": "android_bridge.frames",
    "YuvFormat": "android_bridge.frames",
    "YuvImage": "android_bridge.frames",
    "decode_for_tracking": "android_bridge.frames",
    "encode_bgr": "android_bridge.frames",
    "from_planes": "android_bridge.frames",
    "nv21_to_bgr": "android_bridge.frames",
    "nv21_to_gray": "android_bridge.frames",
    "parse": "android_bridge.frames",
    "to_bgr": "android_bridge.frames",
    "to_gray": "android_bridge.frames",
    "to_rgb": "android_bridge.frames",
    "to_yuv_planes": "android_bridge.frames",
    "DisplayTransform": "android_bridge.intrinsics",
    "Facing": "android_bridge.intrinsics",
    "camera_from_view_angles": "android_bridge.intrinsics",
    "display_orientation": "android_bridge.intrinsics",
    "Bridge": "android_bridge.live",
    "LatestFrameProcessor": "android_bridge.live",
    "LiveStats": "android_bridge.live",
    "process_nv21": "android_bridge.live",
    "BundleReport": "android_bridge.bundle",
    "build_bundle": "android_bridge.bundle",
    "verify_bundle": "android_bridge.bundle",
}

__all__ = sorted(_LAZY)


def __getattr__(name: str) -> Any:
    target = _LAZY.get(name)
    if target is None:
        raise AttributeError(f"module 'android_bridge' has no attribute {name!r}")
    value = getattr(importlib.import_module(target), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
