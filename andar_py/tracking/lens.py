"""Observed ↔ ideal pixel mappings of a camera for the tracker (an undistortion table).

Conventions: image origin top-left, x right, y down, pixel centres at integers. *Observed*
pixels are what the (distorting) lens delivers; *ideal* pixels are those of the pinhole camera
``K`` (ARToolKit's ``arParamObserv2Ideal`` / ``arParamIdeal2Observ``).
"""

from __future__ import annotations

import functools
import math
from typing import TYPE_CHECKING

import cv2
import numpy as np

if TYPE_CHECKING:
    from ..camera import CameraParams

__all__ = ["LENS_TABLE_MAX_PX", "Lens", "as_lens"]

LENS_TABLE_MAX_PX = 1_500_000  # undistortion-table entries at most (larger frames: every k px)


class Lens:
    """Observed ↔ ideal pixel mappings of a camera, with an undistortion table.

    ``CameraParams.observed_to_ideal`` is an iterative inverse; contour points are integer
    pixels, so the tracker looks them up in a table computed once per camera (exact at the
    pixel centres, bilinear between them) instead of iterating per frame. Frames over
    :data:`LENS_TABLE_MAX_PX` pixels get a table every ``step`` pixels (bilinear: the error is
    the distortion's curvature over a few pixels, far below 0.01 px).

    Parameters
    ----------
    camera : CameraParams or None
        None means no distortion (ideal = observed).
    """

    def __init__(self, camera: CameraParams | None) -> None:
        self.camera = camera
        self.distorted = _has_distortion(camera)
        self._lut: np.ndarray | None = None
        self.step = 1
        if camera is not None:
            area = int(camera.width) * int(camera.height)
            self.step = max(1, math.ceil(math.sqrt(area / LENS_TABLE_MAX_PX)))

    def table(self) -> np.ndarray:
        """(h, w, 2) float64 ideal coordinates of the observed pixels ``(step·i, step·j)``.

        Covers the whole image (the last row / column may lie past the edge); built lazily.
        """
        if self._lut is None:
            assert self.camera is not None
            s = self.step
            w = (int(self.camera.width) - 1) // s + 2 if s > 1 else int(self.camera.width)
            h = (int(self.camera.height) - 1) // s + 2 if s > 1 else int(self.camera.height)
            ys, xs = np.mgrid[0:h, 0:w]
            pts = np.stack([xs.ravel(), ys.ravel()], axis=1).astype(np.float64) * s
            ideal = np.asarray(self.camera.observed_to_ideal(pts), dtype=np.float64)
            self._lut = ideal.reshape(h, w, 2)
        return self._lut

    def ideal_grid(self, gx: np.ndarray, gy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Ideal coordinates of a dense grid of observed points (bilinear, for rendering)."""
        lut = self.table().astype(np.float32)
        s = float(self.step)
        m = cv2.remap(
            lut,
            (gx / s).astype(np.float32),
            (gy / s).astype(np.float32),
            cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_REPLICATE,
        )
        return m[..., 0].astype(np.float64), m[..., 1].astype(np.float64)

    def to_ideal(self, pts: np.ndarray) -> np.ndarray:
        """(N, 2) observed px → (N, 2) float64 ideal px."""
        p = np.asarray(pts, dtype=np.float64)
        if not self.distorted or p.size == 0:
            return p
        assert self.camera is not None
        lut = self.table()
        q = p / self.step
        if self.step == 1 and np.all(q == np.round(q)):
            h, w = lut.shape[:2]
            inside = (q[:, 0] >= 0) & (q[:, 1] >= 0) & (q[:, 0] <= w - 1) & (q[:, 1] <= h - 1)
            if inside.all():
                ii = q.astype(np.int64)
                return lut[ii[:, 1], ii[:, 0]]
        return _lookup(lut, q, p, self.camera.observed_to_ideal)

    def to_observed(self, pts: np.ndarray) -> np.ndarray:
        """(N, 2) ideal px → (N, 2) float64 observed px (closed form)."""
        p = np.asarray(pts, dtype=np.float64)
        if not self.distorted or p.size == 0:
            return p
        assert self.camera is not None
        return np.asarray(self.camera.ideal_to_observed(p), dtype=np.float64)


def _lookup(table: np.ndarray, q: np.ndarray, p: np.ndarray, exact) -> np.ndarray:
    """Bilinear interpolation of ``table`` (h, w, 2) at grid positions ``q`` (N, 2), in
    float64 (``cv2.remap`` would round positions to 1/32 px); ``exact(p)`` off the table."""
    h, w = table.shape[:2]
    inside = (q[:, 0] >= 0) & (q[:, 1] >= 0) & (q[:, 0] <= w - 1) & (q[:, 1] <= h - 1)
    out = np.empty_like(p)
    if inside.any():
        qi = q[inside]
        x0 = np.minimum(qi[:, 0].astype(np.int64), w - 2)
        y0 = np.minimum(qi[:, 1].astype(np.int64), h - 2)
        fx = (qi[:, 0] - x0)[:, None]
        fy = (qi[:, 1] - y0)[:, None]
        top = table[y0, x0] * (1 - fx) + table[y0, x0 + 1] * fx
        bot = table[y0 + 1, x0] * (1 - fx) + table[y0 + 1, x0 + 1] * fx
        out[inside] = top * (1 - fy) + bot * fy
    if not inside.all():
        out[~inside] = exact(p[~inside])
    return out


def _has_distortion(camera: CameraParams | None) -> bool:
    if camera is None:
        return False
    flag = getattr(camera, "has_distortion", None)
    if isinstance(flag, bool):
        return flag
    return bool(np.any(np.asarray(getattr(camera, "dist", np.zeros(5))) != 0.0))


@functools.lru_cache(maxsize=8)
def _cached_lens(camera: CameraParams) -> Lens:
    return Lens(camera)


def as_lens(camera: CameraParams | Lens | None) -> Lens:
    """Wrap a camera (or None) as a :class:`Lens`; a Lens is returned as is.

    The Lens of a camera is cached (its undistortion table costs one Newton solve per pixel),
    so the tracker, the renderer and repeated :func:`find_candidates` calls share one.
    """
    if isinstance(camera, Lens):
        return camera
    if camera is None:
        return Lens(None)
    try:
        return _cached_lens(camera)
    except TypeError:  # an unhashable camera-like object
        return Lens(camera)
