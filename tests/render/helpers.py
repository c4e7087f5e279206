"""Test data for the renderer: poses, tracking results and environment images by hand."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from andar_py.camera import CameraParams
from andar_py.geometry import modelview_from_pose

SIZE = (160, 120)  # px: small renders keep the GL tests fast on llvmpipe


@dataclass(frozen=True)
class Pose:
    """The part of MarkerPose the renderer reads."""

    name: str
    modelview: np.ndarray


@dataclass(frozen=True)
class Tracking:
    """A TrackingResult stand-in with hand-made poses (get / camera / markers)."""

    markers: tuple[Pose, ...] = ()
    camera: CameraParams | None = field(default=None)

    def get(self, name: str) -> Pose | None:
        for m in self.markers:
            if m.name == name:
                return m
        return None


def camera(size: tuple[int, int] = SIZE, hfov: float = 60.0) -> CameraParams:
    return CameraParams.from_fov(size[0], size[1], hfov)


def rot_x(deg: float) -> np.ndarray:
    a = np.radians(deg)
    return np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])


def rot_y(deg: float) -> np.ndarray:
    a = np.radians(deg)
    return np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])


# Marker frame (z toward the viewer) → camera frame (y down, z forward), marker facing the camera.
FACING = np.diag([1.0, -1.0, -1.0])


def facing_pose(
    distance: float = 400.0,
    *,
    tilt: float = 0.0,
    yaw: float = 0.0,
    offset: tuple[float, float] = (0.0, 0.0),
) -> tuple[np.ndarray, np.ndarray]:
    """Marker → camera (R, t): facing the camera ``distance`` mm away, tilted about its x."""
    r = FACING @ rot_y(yaw) @ rot_x(tilt)
    return r, np.array([offset[0], offset[1], distance])


def tracking(*poses: tuple[str, np.ndarray, np.ndarray], size=SIZE) -> Tracking:
    return Tracking(tuple(Pose(n, modelview_from_pose(r, t)) for n, r, t in poses), camera(size))


def gradient_image(size: tuple[int, int] = SIZE, *, floor: int = 40) -> np.ndarray:
    """A smooth BGR image with no channel below ``floor`` (black would mean NaN)."""
    w, h = size
    yy, xx = np.mgrid[0:h, 0:w].astype(np.float64)
    img = np.empty((h, w, 3), np.uint8)
    span = 255 - floor
    img[..., 0] = (floor + span * xx / (w - 1)).astype(np.uint8)
    img[..., 1] = (floor + span * yy / (h - 1)).astype(np.uint8)
    img[..., 2] = (floor + span * (0.5 + 0.5 * np.sin(xx / 9.0) * np.cos(yy / 7.0))).astype(
        np.uint8
    )
    return img


def sphere_scene(
    material: dict,
    *,
    radius: float = 30.0,
    z: float | None = None,
    render: dict | None = None,
    marker: str = "hiro",
    name: str = "ball",
) -> dict:
    return {
        "render": render or {"cube_face": 64},
        "objects": [
            {
                "name": name,
                "marker": marker,
                "mesh": {"primitive": "sphere", "radius": radius, "segments": 32, "rings": 16},
                "transform": {"translate": [0, 0, radius if z is None else z]},
                "material": material,
            }
        ],
    }
