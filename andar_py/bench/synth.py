"""Synthetic camera frames of a square marker at a known pose.

:func:`render_marker_frame` ray-casts every output pixel onto the marker's plane: observed pixel →
ideal pixel (the camera's undistortion, through :class:`~andar_py.tracking.lens.Lens`'s
table) → plane point through the inverse of ``K [r1 r2 t]`` → the marker image, a white paper
margin around it, and beyond that the background (a screen-space image, a procedural wooden
table lying in the marker's plane, or flat grey). Rendering is supersampled and area-averaged, so
edges are anti-aliased with their true sub-pixel position; then a lighting gradient, Gaussian
blur and Gaussian noise are applied, all from one seed. The returned corners are the marker
corners projected through :meth:`CameraParams.project` (with distortion), the ground truth.

Conventions: marker frame origin at the square's centre, x right, y up, z toward the viewer,
millimetres; corners TL, TR, BR, BL as printed, i.e. ``(-s/2, +s/2)``, ``(+s/2, +s/2)``,
``(+s/2, -s/2)``, ``(-s/2, -s/2)``. ``rotation`` / ``translation`` map marker to camera
(x right, y down, z forward). Images: origin top-left, pixel centres at integers. The marker
image spans the square exactly: its pixel ``(x, y)`` covers ``[x - 0.5, x + 0.5]`` of ``W`` px.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np

from .._io import brief
from ..camera import CameraParams
from ..camera._checks import as_points, check_size, float_array
from ..errors import ConfigError
from ..limits import DEFAULT_MARKER_SIZE_MM
from ..tracking.lens import as_lens
from ..tracking.pose import marker_points

__all__ = [
    "DEFAULT_SIZE_MM",
    "Exposure",
    "SynthFrame",
    "default_camera",
    "default_frame",
    "look_at",
    "marker_corners_3d",
    "photo_background",
    "render_marker_frame",
    "render_marker_frames",
    "table_texture",
]

DEFAULT_SIZE_MM = DEFAULT_MARKER_SIZE_MM  # mm (andar_py.limits), AndAR's sample marker width
PAPER_MARGIN = 0.25  # white paper around the marker, × marker side, per side
PAPER_GREY = 236  # grey level of the paper
SUPERSAMPLE = 2  # samples per output pixel per axis
BACKGROUND_GREY = 128  # grey level of the plain background
_LUT_STEP = 8  # px, spacing of the coarse undistortion grid for non-table-size frames


def _as_float(value: Any) -> float:
    """``float(value)`` for a real number (not a bool or a string), else NaN."""
    if isinstance(value, (bool, str, bytes)):
        return math.nan
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError):
        return math.nan


def _number(value: Any, name: str, *, minimum: float = -math.inf) -> float:
    """``value`` as a finite float ``>= minimum``; a ConfigError naming ``name`` otherwise."""
    x = _as_float(value)
    if not (math.isfinite(x) and x >= minimum):
        bound = "" if minimum == -math.inf else f" >= {minimum:g}"
        raise ConfigError(f"{name} must be a finite number{bound}, got {brief(value)}")
    return x


def _whole(value: Any, name: str, low: int, high: float = math.inf) -> int:
    """``value`` as an int in ``low..high`` (an integral float counts); a ConfigError else."""
    x = _as_float(value)
    if not (math.isfinite(x) and x == int(x) and low <= x <= high):
        span = f"an integer >= {low}" if high == math.inf else f"{low}..{high:g}"
        raise ConfigError(f"{name} must be {span}, got {brief(value)}")
    return int(x)


def _frame_size(size: Any, where: str) -> tuple[int, int]:
    """A ``(width, height)`` argument as two ints in ``[2, MAX_IMAGE_SIDE_PX]``."""
    try:
        width, height = size
    except (TypeError, ValueError):
        raise ConfigError(f"{where}: size must be (width, height), got {brief(size)}") from None
    return check_size(width, height, where)


@dataclass(frozen=True)
class SynthFrame:
    """A rendered frame and its ground truth.

    Attributes
    ----------
    image : (H, W, 3) uint8
        BGR frame.
    corners : (4, 2) float64
        Observed pixels of the marker's TL, TR, BR, BL corners.
    rotation : (3, 3) float64
        Marker → camera rotation.
    translation : (3,) float64
        Marker → camera translation, mm.
    size_mm : float
        Marker side, mm.
    """

    image: np.ndarray
    corners: np.ndarray
    rotation: np.ndarray
    translation: np.ndarray
    size_mm: float


def marker_corners_3d(size_mm: float) -> np.ndarray:
    """Marker-frame corners TL, TR, BR, BL, (4, 3) float64 mm (z = 0): the pose model's."""
    return marker_points(size_mm)


def look_at(
    eye_mm: Any, target_mm: Any = (0.0, 0.0, 0.0), up: Any = (0.0, 1.0, 0.0)
) -> tuple[np.ndarray, np.ndarray]:
    """Marker → camera pose of a camera at ``eye_mm`` (marker frame) looking at ``target_mm``.

    ``up`` (marker frame) appears upward in the image. Returns ``(rotation (3, 3), translation
    (3,))`` float64 with ``p_cam = rotation @ p_marker + translation``.
    """
    eye = as_points(eye_mm, "look_at: eye_mm", 3)[0]
    z = as_points(target_mm, "look_at: target_mm", 3)[0] - eye
    nz = np.linalg.norm(z)
    if not nz > 0:
        raise ConfigError(f"look_at: eye {eye.tolist()!r} equals the target")
    z = z / nz
    x = np.cross(z, as_points(up, "look_at: up", 3)[0])
    nx = np.linalg.norm(x)
    if nx < 1e-9:
        raise ConfigError(f"look_at: up {brief(up)} is parallel to the viewing direction")
    x = x / nx
    y = np.cross(z, x)
    rot = np.stack([x, y, z])
    return rot, -rot @ eye


@functools.lru_cache(maxsize=4)
def _noise_tile(seed: int, size: int = 256) -> np.ndarray:
    rng = np.random.default_rng(seed)
    tile = rng.standard_normal((size, size)).astype(np.float32)
    # Blur a 3×3 tiling and keep the middle: a seamless (periodic) smooth noise.
    big = cv2.GaussianBlur(np.tile(tile, (3, 3)), (0, 0), 3.0)
    tile = np.ascontiguousarray(big[size : 2 * size, size : 2 * size])
    return tile / max(float(tile.std()), 1e-6)


def table_texture(x_mm: np.ndarray, y_mm: np.ndarray, seed: int = 0) -> np.ndarray:
    """Procedural wood at plane points (mm): light planks with grain, (…, 3) float32 BGR 0..255.

    Planks run along x, 60 mm wide, each with its own tint; the grain is rings warped by smooth
    noise. Kept lighter than AndAR's threshold (grey ≈ 150) so only the grain's darkest lines
    look like ink.
    """
    tile = _noise_tile(int(seed))
    n = tile.shape[0]
    # Smooth noise sampled with wrap-around at 4 mm per texel, and a fine one at 0.5 mm.
    u = np.mod(x_mm / 4.0, n).astype(np.float32)
    v = np.mod(y_mm / 4.0, n).astype(np.float32)
    coarse = cv2.remap(tile, u, v, cv2.INTER_LINEAR, borderMode=cv2.BORDER_WRAP)
    uf = np.mod(x_mm * 2.0 + 37.0, n).astype(np.float32)
    vf = np.mod(y_mm * 8.0 + 91.0, n).astype(np.float32)
    fine = cv2.remap(tile, uf, vf, cv2.INTER_LINEAR, borderMode=cv2.BORDER_WRAP)
    plank = np.floor(y_mm / 60.0)
    tint = np.sin(plank * 12.9898 + seed) * 0.5 + 0.5  # deterministic per plank
    grain = np.sin((y_mm + 4.0 * coarse) * 0.9 + 2.0 * np.sin(x_mm * 0.01 + plank)) ** 8
    gap = (np.abs(np.mod(y_mm, 60.0) - 30.0) > 29.3).astype(np.float32)
    shade = 1.0 - 0.18 * grain - 0.05 * fine - 0.06 * tint - 0.45 * gap
    base = np.array([118.0, 160.0, 196.0], dtype=np.float32)  # BGR light oak
    return (shade[..., None] * base).astype(np.float32)


def _observed_grid(
    camera: CameraParams, w: int, h: int, ss: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    """Ideal coordinates of the jittered supersample grid of a ``w`` × ``h`` frame.

    Each sample sits at a random point of its sub-pixel cell (stratified jitter), so an edge's
    rendered position is unbiased whatever its phase against the pixel grid; a regular grid
    would quantise axis-aligned edges to ``1/ss`` px.
    """
    xs = (np.arange(w * ss) + 0.5) / ss - 0.5
    ys = (np.arange(h * ss) + 0.5) / ss - 0.5
    gx, gy = np.meshgrid(xs, ys)
    gx = gx + rng.uniform(-0.5, 0.5, gx.shape) / ss
    gy = gy + rng.uniform(-0.5, 0.5, gy.shape) / ss
    if not camera.has_distortion:
        return gx, gy
    if (w, h) == (int(camera.width), int(camera.height)):
        return as_lens(camera).ideal_grid(gx, gy)
    cx = np.arange(-_LUT_STEP, w + 2 * _LUT_STEP, _LUT_STEP, dtype=np.float64)
    cy = np.arange(-_LUT_STEP, h + 2 * _LUT_STEP, _LUT_STEP, dtype=np.float64)
    px, py = np.meshgrid(cx, cy)
    ideal = camera.observed_to_ideal(np.stack([px.ravel(), py.ravel()], axis=1))
    coarse = ideal.reshape(len(cy), len(cx), 2).astype(np.float32)
    mx = ((gx + _LUT_STEP) / _LUT_STEP).astype(np.float32)
    my = ((gy + _LUT_STEP) / _LUT_STEP).astype(np.float32)
    m = cv2.remap(coarse, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    return m[..., 0].astype(np.float64), m[..., 1].astype(np.float64)


def _as_bgr(image: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    img = np.asarray(image)
    if img.dtype != np.uint8 or img.ndim not in (2, 3) or img.size == 0:
        raise ConfigError(
            f"marker image must be (H, W[, 3|4]) uint8, got shape {img.shape!r} dtype {img.dtype!s}"
        )
    alpha = None
    if img.ndim == 2:
        img = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)
    elif img.shape[2] == 4:
        alpha = img[..., 3]
        img = img[..., :3]
    elif img.shape[2] != 3:
        raise ConfigError(f"marker image must have 1, 3 or 4 channels, got shape {img.shape!r}")
    return np.ascontiguousarray(img), alpha


def _pose_arrays(rotation: Any, translation: Any) -> tuple[np.ndarray, np.ndarray]:
    rot = float_array(rotation, "rotation")
    tr = float_array(translation, "translation").reshape(-1)
    if (
        rot.shape != (3, 3)
        or tr.shape != (3,)
        or not (np.all(np.isfinite(rot)) and np.all(np.isfinite(tr)))
    ):
        raise ConfigError(
            f"rotation must be finite (3, 3) and translation finite (3,), got {rot.shape!r} "
            f"and {tr.shape!r}"
        )
    return rot, tr


def _shrunk_texture(
    marker_bgr: np.ndarray, alpha: np.ndarray | None, side_px: float
) -> tuple[np.ndarray, np.ndarray | None]:
    """Pre-shrink the marker texture to about twice its on-screen size (a bilinear remap
    cannot minify well)."""
    mh, mw = marker_bgr.shape[:2]
    target = max(32, int(2 * side_px))
    if max(mh, mw) <= target:
        return marker_bgr, alpha
    k = target / max(mh, mw)
    size = (max(8, round(mw * k)), max(8, round(mh * k)))
    marker_bgr = cv2.resize(marker_bgr, size, interpolation=cv2.INTER_AREA)
    if alpha is not None:
        alpha = cv2.resize(alpha, size, interpolation=cv2.INTER_AREA)
    return marker_bgr, alpha


def _plane_points(
    camera: CameraParams, rot: np.ndarray, tr: np.ndarray, w: int, h: int, ss: int, seed: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Marker-plane points (mm) seen by each supersample: ``(px, py, front)``, (h·ss, w·ss)."""
    ix, iy = _observed_grid(camera, w, h, ss, np.random.default_rng([int(seed), 1]))
    hom = camera.K @ np.column_stack([rot[:, 0], rot[:, 1], tr])
    try:
        inv = np.linalg.inv(hom)
    except np.linalg.LinAlgError:
        raise ConfigError("the marker plane passes through the camera centre") from None
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        pw = inv[2, 0] * ix + inv[2, 1] * iy + inv[2, 2]
        front = pw > 1e-12
        safe = np.where(front, pw, 1.0)
        px = (inv[0, 0] * ix + inv[0, 1] * iy + inv[0, 2]) / safe
        py = (inv[1, 0] * ix + inv[1, 1] * iy + inv[1, 2]) / safe
    return np.where(front, px, 1e9), np.where(front, py, 1e9), front


def _background_layer(
    background: np.ndarray | str | None,
    planes: tuple[np.ndarray, np.ndarray, np.ndarray],
    shape: tuple[int, int],
    seed: int,
) -> np.ndarray:
    """The layer behind the paper, (H, W, 3) float32 at the supersampled size ``shape``."""
    hs, ws = shape
    px, py, front = planes
    if isinstance(background, str):
        if background != "table":
            raise ConfigError(
                f"background must be an image, 'table' or None, got {brief(background)}"
            )
        wall_top = np.array([92.0, 84.0, 78.0], dtype=np.float32)
        wall_low = np.array([150.0, 146.0, 140.0], dtype=np.float32)
        t = np.linspace(0.0, 1.0, hs, dtype=np.float32)[:, None, None]
        wall = np.broadcast_to(wall_top + (wall_low - wall_top) * t, (hs, ws, 3))
        far = np.hypot(px, py) > 3000.0  # mm: the table ends; the wall behind it shows
        wood = table_texture(np.where(far, 0.0, px), np.where(far, 0.0, py), seed)
        # Fade the wood into the wall with distance, like fog on a long table.
        dist = np.clip((np.hypot(px, py) - 1500.0) / 1500.0, 0.0, 1.0).astype(np.float32)
        dist[~front] = 1.0
        return wood * (1.0 - dist[..., None]) + wall * dist[..., None]
    if background is None:
        return np.full((hs, ws, 3), float(BACKGROUND_GREY), dtype=np.float32)
    bg = np.asarray(background)
    if bg.dtype != np.uint8 or bg.ndim != 3 or bg.shape[2] != 3:
        raise ConfigError(
            f"background image must be (H, W, 3) uint8 BGR, got shape {bg.shape!r} "
            f"dtype {bg.dtype!s}"
        )
    return cv2.resize(bg, (ws, hs), interpolation=cv2.INTER_LINEAR).astype(np.float32)


def _draw_marker(
    frame: np.ndarray,
    planes: tuple[np.ndarray, np.ndarray, np.ndarray],
    marker: tuple[np.ndarray, np.ndarray | None],
    s: float,
    paper_margin: float,
) -> None:
    """Paint the paper and the marker (alpha-blended over the paper) into ``frame``."""
    px, py, front = planes
    marker_bgr, alpha = marker
    mh, mw = marker_bgr.shape[:2]
    half = 0.5 * s
    paper = half * (1.0 + 2.0 * float(paper_margin))
    on_paper = front & (np.abs(px) <= paper) & (np.abs(py) <= paper)
    frame[on_paper] = float(PAPER_GREY)
    # Marker image coordinates: u right (x), v down (-y), spanning the image exactly.
    mx = ((px + half) / s * mw - 0.5).astype(np.float32)
    my = ((half - py) / s * mh - 0.5).astype(np.float32)
    on_marker = front & (np.abs(px) <= half) & (np.abs(py) <= half)
    tex = cv2.remap(marker_bgr, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    if alpha is None:
        frame[on_marker] = tex[on_marker]
        return
    a = cv2.remap(alpha, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    a = a.astype(np.float32)[..., None] / 255.0
    blended = tex.astype(np.float32) * a + frame * (1.0 - a)
    frame[on_marker] = blended[on_marker]


@dataclass(frozen=True)
class Exposure:
    """The light and the sensor of a synthetic frame (applied after the scene is rendered).

    Attributes
    ----------
    gradient : float
        Lighting fall-off 0..1 along a seeded direction: the darkest end gets ``1 - gradient``
        of the light (0.4: 60 %).
    gradient_span_px : float or None
        Pixels over which the fall-off happens, centred on ``gradient_centre``; beyond, the
        light stays at its end values. None: across the whole frame, centred on it.
    gradient_centre : (x, y) or None
        Pixel the fall-off is centred on (None: the frame's centre).
    gain : float
        Exposure, × the light (0.35: a dim room; 1.6: over-exposed); the sensor clips at 255
        before its noise is added.
    """

    gradient: float = 0.0
    gradient_span_px: float | None = None
    gradient_centre: tuple[float, float] | None = None
    gain: float = 1.0

    def __post_init__(self) -> None:
        gradient = _number(self.gradient, "Exposure: gradient", minimum=0.0)
        gain = _number(self.gain, "Exposure: gain")
        if not (gradient <= 1.0 and gain > 0.0):
            raise ConfigError(f"exposure must have gradient 0..1 and gain > 0, got {brief(self)}")
        object.__setattr__(self, "gradient", gradient)
        object.__setattr__(self, "gain", gain)
        if self.gradient_span_px is not None:
            span = _number(self.gradient_span_px, "Exposure: gradient_span_px")
            if not span > 0.0:
                raise ConfigError(f"Exposure: gradient_span_px must be > 0, got {span:g}")
            object.__setattr__(self, "gradient_span_px", span)
        if self.gradient_centre is not None:
            centre = as_points(self.gradient_centre, "Exposure: gradient_centre")
            if centre.shape != (1, 2):
                raise ConfigError(
                    f"Exposure: gradient_centre must be one (x, y) pixel, got "
                    f"{brief(self.gradient_centre)}"
                )
            object.__setattr__(self, "gradient_centre", (float(centre[0, 0]), float(centre[0, 1])))


def _camera_effects(
    frame: np.ndarray,
    exposure: Exposure,
    blur_sigma: float,
    noise_sigma: float,
    rng: np.random.Generator,
) -> np.ndarray:
    """Light, lens blur, sensor saturation and noise: (H, W, 3) float32 → uint8."""
    h, w = frame.shape[:2]
    if exposure.gradient:
        ang = rng.uniform(0.0, 2.0 * np.pi)
        cx, cy = exposure.gradient_centre or (w / 2, h / 2)
        yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
        ramp = (xx - cx) * np.cos(ang) + (yy - cy) * np.sin(ang)
        if exposure.gradient_span_px is None:
            span = 2.0 * (float(np.abs(ramp).max()) or 1.0)
        else:
            span = float(exposure.gradient_span_px)
        light = 1.0 - float(exposure.gradient) * np.clip(ramp / span + 0.5, 0.0, 1.0)
        frame = frame * light[..., None]
    if blur_sigma and blur_sigma > 0:
        frame = cv2.GaussianBlur(frame, (0, 0), float(blur_sigma))
    if exposure.gain != 1.0:
        frame = np.minimum(frame * float(exposure.gain), 255.0)
    if noise_sigma and noise_sigma > 0:
        frame = frame + rng.normal(0.0, float(noise_sigma), frame.shape).astype(np.float32)
    return np.clip(np.rint(frame), 0, 255).astype(np.uint8)


def render_marker_frame(
    camera: CameraParams,
    marker_image: np.ndarray,
    rotation: Any,
    translation: Any,
    size_mm: float = DEFAULT_SIZE_MM,
    *,
    size: tuple[int, int] | None = None,
    background: np.ndarray | str | None = None,
    paper_margin: float = PAPER_MARGIN,
    noise_sigma: float = 0.0,
    blur_sigma: float = 0.0,
    gradient: float = 0.0,
    seed: int = 0,
    supersample: int = SUPERSAMPLE,
    exposure: Exposure | None = None,
) -> SynthFrame:
    """Render ``marker_image`` at a pose into a camera frame.

    Parameters
    ----------
    camera : CameraParams
        Intrinsics and distortion (applied: the frame is what the real lens would see).
    marker_image : (h, w[, 3|4]) uint8
        The whole marker, black border included, spanning the square; alpha (if any) blends
        it over the paper.
    rotation : (3, 3) float64
        Marker → camera rotation.
    translation : (3,) float64
        Marker → camera translation, mm.
    size_mm : float
        Marker side, mm.
    size : (width, height), optional
        Frame size; defaults to the camera's (the camera is used as is, not resized).
    background : (H, W, 3) uint8, "table" or None
        Screen-space image, a wooden table in the marker's plane (wall colour above its
        horizon), or flat grey.
    paper_margin : float
        White paper around the marker, × side, per side (0 for none).
    noise_sigma : float
        Gaussian noise, grey levels.
    blur_sigma : float
        Gaussian blur, px.
    gradient : float
        Lighting fall-off across the frame in a seeded direction, 0..1 (0.4: the darkest
        corner gets 60 % of the light); ``exposure.gradient`` instead when ``exposure`` is
        given.
    seed : int
        Seeds the noise, the gradient's direction and the table's grain.
    supersample : int
        Samples per pixel per axis, 1..4.
    exposure : Exposure, optional
        Light and sensor (gradient over a chosen span, gain with saturation); default: only
        ``gradient``.

    Returns
    -------
    SynthFrame
    """
    if exposure is not None and not isinstance(exposure, Exposure):
        raise ConfigError(f"exposure must be an Exposure or None, got {type(exposure).__name__}")
    light = exposure if exposure is not None else Exposure(gradient=gradient)
    (frame_f,) = render_marker_frames(
        camera,
        marker_image,
        rotation,
        translation,
        size_mm,
        [light],
        size=size,
        background=background,
        paper_margin=paper_margin,
        noise_sigma=noise_sigma,
        blur_sigma=blur_sigma,
        seed=seed,
        supersample=supersample,
    )
    return frame_f


def render_marker_frames(
    camera: CameraParams,
    marker_image: np.ndarray,
    rotation: Any,
    translation: Any,
    size_mm: float,
    exposures: Sequence[Exposure],
    *,
    size: tuple[int, int] | None = None,
    background: np.ndarray | str | None = None,
    paper_margin: float = PAPER_MARGIN,
    noise_sigma: float = 0.0,
    blur_sigma: float = 0.0,
    seed: int = 0,
    supersample: int = SUPERSAMPLE,
) -> list[SynthFrame]:
    """The same scene as :func:`render_marker_frame` under several exposures (rendered once).

    ``exposures[k]`` gives frame ``k``; each frame's noise and gradient direction are drawn
    from ``seed`` afresh, so the frames differ only by their light. Other parameters as in
    :func:`render_marker_frame`.
    """
    if not isinstance(camera, CameraParams):
        raise ConfigError(f"camera must be a CameraParams, got {type(camera).__name__}")
    rot, tr = _pose_arrays(rotation, translation)
    s = _number(size_mm, "size_mm")
    if not s > 0:
        raise ConfigError(f"size_mm must be > 0, got {brief(size_mm)}")
    ss = _whole(supersample, "supersample", 1, 4)
    w, h = (
        (int(camera.width), int(camera.height))
        if size is None
        else _frame_size(size, "render_marker_frames")
    )
    if not isinstance(exposures, Sequence) or not all(isinstance(e, Exposure) for e in exposures):
        raise ConfigError(f"exposures must be a sequence of Exposure, got {brief(exposures)}")
    paper_margin = _number(paper_margin, "paper_margin", minimum=0.0)
    noise_sigma = _number(noise_sigma, "noise_sigma", minimum=0.0)
    blur_sigma = _number(blur_sigma, "blur_sigma", minimum=0.0)
    seed = _whole(seed, "seed", 0)
    marker_bgr, alpha = _as_bgr(marker_image)
    corners = camera.project((marker_corners_3d(s) @ rot.T) + tr)
    side_px = float(np.max(np.linalg.norm(np.roll(corners, -1, 0) - corners, axis=1))) * ss
    marker = _shrunk_texture(marker_bgr, alpha, side_px)
    planes = _plane_points(camera, rot, tr, w, h, ss, seed)
    frame = _background_layer(background, planes, (h * ss, w * ss), seed)
    _draw_marker(frame, planes, marker, s, paper_margin)
    if ss > 1:
        frame = cv2.resize(frame, (w, h), interpolation=cv2.INTER_AREA)
    out = []
    for light in exposures:
        rng = np.random.default_rng(int(seed))
        image = _camera_effects(frame, light, blur_sigma, noise_sigma, rng)
        out.append(SynthFrame(image, corners, rot.copy(), tr.copy(), s))
    return out


def photo_background(
    photo: np.ndarray,
    size: tuple[int, int],
    rng: np.random.Generator,
    *,
    zoom: tuple[float, float] = (0.6, 1.4),
) -> np.ndarray:
    """A crop of a photograph, scaled and rotated, as a frame's background.

    The frame looks at a random point of the photo's central half, turned by a random angle,
    at a random scale (photo pixels per frame pixel, × the scale at which the photo's shorter
    side just fits the frame's, drawn from ``zoom``); what falls outside the photo is its
    mirror image.

    Parameters
    ----------
    photo : (h, w) or (h, w, 3) uint8
        The photograph (grey or BGR).
    size : (width, height)
        Frame size, px.
    rng : numpy.random.Generator
        Draws the centre, angle and scale.
    zoom : (low, high)
        Range of the scale factor (> 1 shows more of the photo, smaller).

    Returns
    -------
    (height, width, 3) uint8
        BGR background.
    """
    img, _ = _as_bgr(np.asarray(photo))
    w, h = _frame_size(size, "photo_background")
    if not isinstance(rng, np.random.Generator):
        raise ConfigError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    zoom_px = as_points(zoom, "photo_background: zoom")
    if zoom_px.shape != (1, 2) or not 0.0 < zoom_px[0, 0] <= zoom_px[0, 1]:
        raise ConfigError(f"zoom must be (low, high) with 0 < low <= high, got {brief(zoom)}")
    ph, pw = img.shape[:2]
    scale = rng.uniform(zoom_px[0, 0], zoom_px[0, 1]) * min(pw / w, ph / h)
    ang = rng.uniform(-np.pi, np.pi)
    cx, cy = rng.uniform(0.25, 0.75) * pw, rng.uniform(0.25, 0.75) * ph
    c, s = np.cos(ang) * scale, np.sin(ang) * scale
    # frame (x, y) → photo: the frame's centre lands on (cx, cy), turned and scaled.
    m = np.array(
        [[c, -s, cx - c * w / 2 + s * h / 2], [s, c, cy - s * w / 2 - c * h / 2]], dtype=np.float64
    )
    return cv2.warpAffine(
        img, m, (w, h), flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP, borderMode=cv2.BORDER_REFLECT
    )


def default_camera() -> CameraParams:
    """The bundled AndAR camera (``camera_para.dat``, 640×480, ARToolKit v1 distortion)."""
    from ..camera import CameraParams
    from ..data import data_path

    return CameraParams.load(data_path("camera_para.dat"))


def hiro_image() -> np.ndarray:
    """The bundled Hiro marker image, (276, 277, 4) uint8 BGRA, black border included."""
    from ..data import data_path

    img = cv2.imread(str(data_path("hiro.png")), cv2.IMREAD_UNCHANGED)
    if img is None:  # pragma: no cover - broken install
        raise ConfigError(f"cannot read the bundled marker image {str(data_path('hiro.png'))!r}")
    return img


@functools.lru_cache(maxsize=1)
def _default_frame_cached() -> SynthFrame:
    cam = default_camera()
    # A camera 320 mm from a point on the table 70 mm beyond the marker, 62° from the table's
    # normal and turned 30° about it, held level (image up = the table's normal): the marker
    # sits left of centre on its paper with the planks receding to the top of the frame.
    tilt, yaw, dist = np.radians(62.0), np.radians(30.0), 320.0
    eye = dist * np.array([np.sin(tilt) * np.sin(yaw), -np.sin(tilt) * np.cos(yaw), np.cos(tilt)])
    rot, tr = look_at(eye, target_mm=(25.0, 70.0, 0.0), up=(0.0, 0.0, 1.0))
    frame = render_marker_frame(
        cam,
        hiro_image(),
        rot,
        tr,
        DEFAULT_SIZE_MM,
        background="table",
        noise_sigma=1.5,
        blur_sigma=0.6,
        gradient=0.25,
        seed=7,
        supersample=3,
    )
    frame.image.setflags(write=False)
    return frame


def default_frame() -> SynthFrame:
    """The bundled demo frame: Hiro (80 mm) on a wooden table, 640×480, oblique, lit unevenly.

    About 62° from frontal, the marker ~190 px across left of centre, planks receding to the
    top of the frame (something for reflections and refractions to show).

    Deterministic (fixed seed) and cached; the image is read-only — copy it to draw on it.
    Rendered with :func:`default_camera`.
    """
    return _default_frame_cached()
