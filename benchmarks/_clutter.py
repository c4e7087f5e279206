"""Cluttered benchmark frames for ``test_tracking.py``: the same poses for andar_py and ArUco.

Each pose is rendered once per marker (the Hiro print for andar_py, an ArUco DICT_4X4_50
marker of the same size for OpenCV) on the same background, then seen under four lights:

- ``normal`` — a 30 % lighting gradient across the frame;
- ``dim`` — 30–45 % of the light (a dim room), the sensor's noise unchanged;
- ``over`` — ×1.6, clipped at 255 (over-exposed);
- ``gradient`` — a strong gradient across the marker itself: over the marker's diagonal the
  light falls from 100 % to 30 %.

Half the poses have a crop of a real photograph as background (``tests/fixtures/photos/``,
``tests/fixtures/artoolkit/``: cropped, scaled and turned by
:func:`andar_py.bench.synth.photo_background`), the other half the procedural wooden table.
Poses: tilt 0–70°, distance 300–900 mm, random yaw and offset, the marker whole in the frame;
noise σ 2 grey levels, blur σ 0.6 px. A second set holds two markers per frame (Hiro and Kanji
for andar_py, ArUco ids 7 and 23 for OpenCV) for the identity check. Everything is seeded.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from andar_py.bench.synth import (
    Exposure,
    SynthFrame,
    default_camera,
    hiro_image,
    look_at,
    marker_corners_3d,
    photo_background,
    render_marker_frame,
    render_marker_frames,
)
from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.tracking import Pattern

FIXTURES = Path(__file__).resolve().parent.parent / "tests" / "fixtures"
PHOTOS = (
    *sorted((FIXTURES / "photos").glob("*.png")),
    *sorted((FIXTURES / "photos").glob("*.jpg")),
    FIXTURES / "artoolkit" / "andar" / "screenshot1.jpg",
    FIXTURES / "artoolkit" / "nyartoolkit" / "320x240ABGR.png",
)
SIZE_MM = 80.0
ARUCO_IDS = (7, 23)
LIGHTS = ("normal", "dim", "over", "gradient")
NOISE_SIGMA = 2.0
BLUR_SIGMA = 0.6


@dataclass(frozen=True)
class Pair:
    """One pose seen by both pipelines: ``ours[light]`` and ``theirs[light]``."""

    ours: dict[str, SynthFrame]
    theirs: dict[str, SynthFrame]
    photo: bool


@dataclass(frozen=True)
class TwoMarkers:
    """A frame with two markers: truth corners per name (andar_py) and per ArUco id."""

    ours: np.ndarray
    theirs: np.ndarray
    corners_ours: dict[str, np.ndarray]
    corners_theirs: dict[int, np.ndarray]


def camera() -> CameraParams:
    """The bundled camera's K with its distortion as an OpenCV model: both pipelines see the
    same lens, and ArUco's solvePnP can undistort it."""
    base = default_camera()
    return CameraParams(640, 480, base.K, base.dist)


def photos() -> list[np.ndarray]:
    out = []
    for p in PHOTOS:
        img = cv2.imread(str(p), cv2.IMREAD_COLOR)
        if img is None:
            raise FileNotFoundError(f"benchmark photo {p} is missing (see tests/fixtures)")
        out.append(img)
    return out


def poses(cam: CameraParams, n: int, seed: int, margin: float = 20.0) -> list:
    """``n`` marker → camera poses: tilt 0–70°, 300–900 mm, the marker whole in the frame."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        tilt = np.radians(rng.uniform(0, 70))
        yaw = rng.uniform(0, 2 * np.pi)
        dist = rng.uniform(300, 900)
        eye = dist * np.array(
            [np.sin(tilt) * np.sin(yaw), -np.sin(tilt) * np.cos(yaw), np.cos(tilt)]
        )
        target = np.append(rng.uniform(-40, 40, 2), 0.0)
        spin = rng.uniform(0, 2 * np.pi)
        rot, tr = look_at(eye + target, target_mm=target, up=(np.sin(spin), np.cos(spin), 0))
        pts = cam.project(marker_corners_3d(SIZE_MM) @ rot.T + tr)
        if pts.min() < margin or pts[:, 0].max() > 640 - margin or pts[:, 1].max() > 480 - margin:
            continue
        out.append((rot, tr))
    return out


def exposures(cam: CameraParams, rot: np.ndarray, tr: np.ndarray, rng) -> list[Exposure]:
    corners = cam.project(marker_corners_3d(SIZE_MM) @ rot.T + tr)
    diagonal = float(np.linalg.norm(corners[2] - corners[0]))
    centre = tuple(float(v) for v in corners.mean(axis=0))
    return [
        Exposure(gradient=0.3),
        Exposure(gradient=0.3, gain=float(rng.uniform(0.30, 0.45))),
        Exposure(gradient=0.3, gain=1.6),
        Exposure(gradient=0.7, gradient_span_px=diagonal, gradient_centre=centre),
    ]


def aruco_image(marker_id: int) -> np.ndarray:
    dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50)
    return cv2.aruco.generateImageMarker(dictionary, marker_id, 240, borderBits=1)


def kanji_image() -> np.ndarray:
    """The Kanji marker as printed: its template inside a black border of a quarter side."""
    pat = Pattern.load(data_path("patt.kanji"))
    inner = cv2.resize(pat.image(0), (120, 120), interpolation=cv2.INTER_NEAREST)
    img = np.zeros((240, 240, 3), np.uint8)
    img[60:180, 60:180] = inner
    return img


def pairs(n: int, seed: int = 2012) -> list[Pair]:
    """``n`` poses under the four lights, for both pipelines (see the module docstring)."""
    cam = camera()
    bgs = photos()
    hiro, aruco = hiro_image(), aruco_image(ARUCO_IDS[0])
    out = []
    for k, (rot, tr) in enumerate(poses(cam, n, seed)):
        rng = np.random.default_rng([seed, k])
        photo = k % 2 == 0
        bg = photo_background(bgs[(k // 2) % len(bgs)], (640, 480), rng) if photo else "table"
        lights = exposures(cam, rot, tr, rng)
        common = {
            "background": bg,
            "noise_sigma": NOISE_SIGMA,
            "blur_sigma": BLUR_SIGMA,
            "seed": seed + k,
        }
        ours = render_marker_frames(cam, hiro, rot, tr, SIZE_MM, lights, **common)
        theirs = render_marker_frames(cam, aruco, rot, tr, SIZE_MM, lights, **common)
        out.append(Pair(dict(zip(LIGHTS, ours)), dict(zip(LIGHTS, theirs)), photo))
    return out


def two_marker_frames(n: int, seed: int = 2013) -> list[TwoMarkers]:
    """``n`` frames with two markers 150 mm apart on one plane (first rendered, then used as the
    second's background), half on photo crops."""
    cam = camera()
    bgs = photos()
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        tilt = np.radians(rng.uniform(0, 55))
        yaw = rng.uniform(0, 2 * np.pi)
        dist = rng.uniform(450, 700)
        eye = dist * np.array(
            [np.sin(tilt) * np.sin(yaw), -np.sin(tilt) * np.cos(yaw), np.cos(tilt)]
        )
        spin = rng.uniform(0, 2 * np.pi)
        up = (np.sin(spin), np.cos(spin), 0)
        rot, tr = look_at(eye, up=up)
        offsets = (np.array([-75.0, 0.0, 0.0]), np.array([75.0, 0.0, 0.0]))
        bg = photo_background(bgs[k % len(bgs)], (640, 480), rng) if k % 2 == 0 else "table"
        frames = {}
        for who, images in (
            ("ours", (hiro_image(), kanji_image())),
            ("theirs", (aruco_image(ARUCO_IDS[0]), aruco_image(ARUCO_IDS[1]))),
        ):
            first = render_marker_frame(
                cam, images[0], rot, tr + rot @ offsets[0], SIZE_MM, background=bg, seed=k
            )
            second = render_marker_frame(
                cam,
                images[1],
                rot,
                tr + rot @ offsets[1],
                SIZE_MM,
                background=first.image,
                noise_sigma=NOISE_SIGMA,
                blur_sigma=BLUR_SIGMA,
                gradient=0.3,
                seed=k,
            )
            frames[who] = (second.image, first.corners, second.corners)
        out.append(
            TwoMarkers(
                frames["ours"][0],
                frames["theirs"][0],
                {"hiro": frames["ours"][1], "kanji": frames["ours"][2]},
                {ARUCO_IDS[0]: frames["theirs"][1], ARUCO_IDS[1]: frames["theirs"][2]},
            )
        )
    return out
