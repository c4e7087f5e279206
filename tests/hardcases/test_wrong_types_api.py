"""Wrong types to the public entry points of camera, geometry, scene and android_bridge.

Each entry point is called with valid arguments, then with each argument in turn replaced by a
value of a wrong type or an absurd one (None, bools, NaN, 1e308, a 400-digit integer, strings
with NUL bytes, bytes, nested lists, mappings, objects, numpy scalars and arrays). Every call
must return or raise an :class:`~andar_py.errors.AndarError` with a one-line message, within
the parse time limit: never a TypeError, AttributeError, ValueError, KeyError, OverflowError,
FloatingPointError or a numpy warning.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from andar_py import geometry as geo
from andar_py.camera import CameraParams, DistortionModel
from andar_py.data import data_path
from andar_py.errors import AndarError
from andar_py.scene import (
    Scene,
    cube,
    euler_matrix,
    load_obj,
    plane,
    primitive,
    schlick_f0,
    sphere,
    thickness_along_normals,
    torus,
)
from andar_py.scene.bundled import bundled_scene
from android_bridge import frames, intrinsics, live
from android_bridge.latest_frame import LatestFrameProcessor

from ._guards import time_limit

BAD: list[Any] = [
    None,
    True,
    -1,
    0,
    1e308,
    math.nan,
    -math.inf,
    10**400,
    "x",
    "",
    "a\0b",
    b"\0x",
    [],
    [[1, 2], [3]],
    {},
    {"a": 1},
    object(),
    np.float64(-700.0),
    np.array(["a", "b"]),
    np.zeros((2, 2, 2)),
    1j,
    print,
]

CAM = CameraParams.load(data_path("camera_para.dat"))
OPENCV = CameraParams(640, 480, [[500, 0, 320], [0, 500, 240], [0, 0, 1]], [0.1, 0, 0, 0, 0])
MV = geo.modelview_from_pose(np.eye(3), [0.0, 0.0, 400.0])
P = CAM.gl_projection()
NV21 = bytes(640 * 480 * 3 // 2)
DISPLAY = intrinsics.DisplayTransform(640, 480, 90, True)
BOX = geo.Aabb(np.zeros(3) - 10, np.zeros(3) + 10)
GRAY = np.zeros((480, 640), np.uint8)

#: name → (callable, valid positional arguments, valid keyword arguments)
ENTRY_POINTS: dict[str, tuple[Callable[..., Any], tuple[Any, ...], dict[str, Any]]] = {
    "CameraParams": (
        CameraParams,
        (640, 480, np.eye(3) * 500 + np.diag([0, 0, -499]), [0] * 5),
        {},
    ),
    "CameraParams.load": (CameraParams.load, (data_path("camera_para.dat"),), {}),
    "CameraParams.from_dat_bytes": (CameraParams.from_dat_bytes, (CAM.to_dat_bytes(),), {}),
    "CameraParams.from_dict": (CameraParams.from_dict, (OPENCV.to_dict(),), {"source": "c"}),
    "CameraParams.from_fov": (CameraParams.from_fov, (640, 480, 60.0, 45.0), {}),
    "CameraParams.from_artoolkit": (
        CameraParams.from_artoolkit,
        (640, 480, CAM.K, 1, CAM.factors),
        {"frame": (1.0, 0.0, 1.0, 0.0), "source": "x"},
    ),
    "DistortionModel.from_version": (DistortionModel.from_version, (4,), {}),
    "ideal_to_observed": (CAM.ideal_to_observed, ([[1.0, 2.0]],), {}),
    "observed_to_ideal": (OPENCV.observed_to_ideal, ([[1.0, 2.0]],), {}),
    "project": (CAM.project, ([[0.0, 0.0, 100.0]],), {}),
    "project_ideal": (CAM.project_ideal, ([[0.0, 0.0, 100.0]],), {}),
    "gl_projection": (CAM.gl_projection, (10.0, 1000.0), {"viewport_exact": True}),
    "resized": (CAM.resized, (320, 240), {}),
    "artoolkit_resized": (CAM.artoolkit_resized, (320, 240), {}),
    "to_dat_bytes": (OPENCV.to_dat_bytes, (4,), {}),
    "modelview_from_pose": (geo.modelview_from_pose, (np.eye(3), [0, 0, 400]), {"scale": 1.0}),
    "pose_from_modelview": (geo.pose_from_modelview, (MV,), {}),
    "gl_column_major": (geo.gl_column_major, (MV,), {}),
    "window_from_clip": (geo.window_from_clip, ([[0.0, 0.0, 0.0, 1.0]], (640, 480)), {}),
    "project_to_image": (geo.project_to_image, (P @ MV, [[0.0, 0.0, 0.0]], (640, 480)), {}),
    "Aabb": (geo.Aabb, (np.zeros(3), np.ones(3)), {}),
    "Aabb.from_points": (geo.Aabb.from_points, ([[0.0, 0.0, 0.0]],), {}),
    "ssbb_approximate": (geo.ssbb_approximate, (BOX, MV, P, (640, 480)), {}),
    "ssbb_exact": (
        geo.ssbb_exact,
        (cube(20).positions, cube(20).faces, MV, P, (640, 480)),
        {},
    ),
    "Ssbb.normalized": (geo.Ssbb(0, 0, 10, 10).normalized, ((640, 480),), {}),
    "Scene.load": (Scene.load, (data_path("camera_para.dat"),), {}),
    "Scene.from_dict": (Scene.from_dict, ({"objects": []},), {"source": "s", "base_dir": "."}),
    "Scene.with_options": (Scene.from_dict({}).with_options, (), {"cube_face": 64}),
    "bundled_scene": (bundled_scene, ("mixed",), {}),
    "load_obj": (load_obj, ("missing.obj",), {}),
    "primitive": (primitive, ("sphere",), {"radius": 5.0}),
    "sphere": (sphere, (5.0, 8, 4), {}),
    "cube": (cube, (5.0,), {}),
    "torus": (torus, (5.0, 1.0, 8, 4), {}),
    "plane": (plane, (5.0, 5.0), {}),
    "thickness_along_normals": (thickness_along_normals, (cube(5.0),), {"cache": False}),
    "euler_matrix": (euler_matrix, ((0.0, 0.0, 90.0),), {}),
    "schlick_f0": (schlick_f0, (1.5,), {}),
    "Bridge": (live.Bridge, (CAM, {"hiro": "patt.hiro"}), {"near": 10.0, "resize": "exact"}),
    "Bridge.process_nv21": (live.Bridge().process_nv21, (NV21, 640, 480), {}),
    "Bridge.process": (live.Bridge().process, (NV21, 640, 480, "nv21"), {}),
    "Bridge.process_planes": (
        live.Bridge().process_planes,
        ([(GRAY, 640, 1), (GRAY[:240], 640, 2), (GRAY[:240], 640, 2)], 640, 480),
        {},
    ),
    "Bridge.projection_matrix": (live.Bridge().projection_matrix, (320, 240), {}),
    "Bridge.live": (live.Bridge().live, (None,), {"fmt": "nv21", "copy": True}),
    "marker_value": (live.marker_value, ("hiro", ("patt.hiro", 80.0)), {}),
    "LatestFrameProcessor": (LatestFrameProcessor, (len,), {"name": "w"}),
    "parse": (frames.parse, (NV21, 640, 480, "nv21"), {}),
    "from_planes": (
        frames.from_planes,
        ([(GRAY, 640, 1), (GRAY[:240], 640, 2), (GRAY[:240], 640, 2)], 640, 480),
        {},
    ),
    "to_bgr": (frames.to_bgr, (NV21, 640, 480, "nv21"), {}),
    "nv21_to_gray": (frames.nv21_to_gray, (NV21, 640, 480), {}),
    "nv21_to_bgr": (frames.nv21_to_bgr, (NV21, 640, 480), {}),
    "decode_for_tracking": (frames.decode_for_tracking, (NV21, 640, 480, "yv12"), {}),
    "encode_bgr": (frames.encode_bgr, (np.zeros((4, 4, 3), np.uint8), "nv12"), {}),
    "frame_size": (frames.frame_size, (640, 480, "i420"), {}),
    "yv12_strides": (frames.yv12_strides, (640,), {}),
    "camera_from_view_angles": (
        intrinsics.camera_from_view_angles,
        (640, 480, 54.8, 42.5),
        {"angles_size": (2592, 1944)},
    ),
    "display_orientation": (intrinsics.display_orientation, (90, 0, "front"), {}),
    "DisplayTransform": (intrinsics.DisplayTransform, (640, 480, 90, True), {}),
    "DisplayTransform.for_camera": (
        intrinsics.DisplayTransform.for_camera,
        (640, 480),
        {"sensor_orientation": 90, "display_rotation": 0, "facing": "back"},
    ),
    "apply_points": (DISPLAY.apply_points, ([[1.0, 2.0]],), {}),
    "inverse_points": (DISPLAY.inverse_points, ([[1.0, 2.0]],), {}),
    "apply_image": (DISPLAY.apply_image, (np.zeros((480, 640), np.uint8),), {}),
    "apply_pose": (DISPLAY.apply_pose, (np.eye(3), np.zeros(3)), {}),
    "apply_modelview": (DISPLAY.apply_modelview, (MV,), {}),
    "apply_camera": (DISPLAY.apply_camera, (OPENCV,), {}),
    "clip_matrix": (DISPLAY.clip_matrix, (OPENCV,), {"viewport_exact": True}),
    "display_gl_projection": (DISPLAY.gl_projection, (OPENCV, 10.0, 1000.0), {}),
}


def _cases(name: str) -> list[tuple[str, tuple[Any, ...], dict[str, Any]]]:
    _fn, args, kwargs = ENTRY_POINTS[name]
    out = []
    for i in range(len(args)):
        for j, bad in enumerate(BAD):
            out.append((f"arg{i}={j}", (*args[:i], bad, *args[i + 1 :]), kwargs))
    for key in kwargs:
        for j, bad in enumerate(BAD):
            out.append((f"{key}={j}", args, {**kwargs, key: bad}))
    return out


def _call(fn: Callable[..., Any], args: tuple[Any, ...], kwargs: dict[str, Any]) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a numpy RuntimeWarning is a failure too
        with time_limit(5.0, what=getattr(fn, "__qualname__", repr(fn))):
            try:
                return fn(*args, **kwargs)
            except AndarError as exc:
                msg = str(exc)
                assert msg.strip() and "\n" not in msg, f"not one line: {msg!r}"
                assert len(msg) < 1000, f"{len(msg)}-character message"
                assert "np.float64(" not in msg and "array(" not in msg, msg
                return exc


@pytest.mark.parametrize("name", sorted(ENTRY_POINTS))
def test_valid_arguments_work(name):
    fn, args, kwargs = ENTRY_POINTS[name]
    out = _call(fn, args, kwargs)
    if name not in ("Scene.load", "load_obj"):  # these two point at the wrong kind of file
        assert not isinstance(out, AndarError), out


@pytest.mark.parametrize("name", sorted(ENTRY_POINTS))
def test_wrong_types_raise_only_andar_errors(name):
    fn = ENTRY_POINTS[name][0]
    for label, args, kwargs in _cases(name):
        try:
            out = _call(fn, args, kwargs)
        except AndarError:  # pragma: no cover - _call returns them
            raise
        except BaseException as exc:
            raise AssertionError(f"{name}({label}) raised {type(exc).__name__}: {exc}") from exc
        if isinstance(out, LatestFrameProcessor):
            out.stop()
