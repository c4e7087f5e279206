"""Camera intrinsics and lens distortion: ARToolKit ``camera_para.dat`` and OpenCV-style files.

Conventions
-----------
- **Image**: origin top-left, x right, y down, pixel *centres* at integer coordinates (OpenCV).
- **Camera frame**: x right, y down, z forward, millimetres (ARToolKit and OpenCV agree).
- **Ideal** pixels are where a pinhole camera with matrix ``K`` puts a point; **observed** pixels
  are where the real (distorted) lens puts it. ``K @ [X/Z, Y/Z, 1]`` is ideal; :meth:`project`
  returns observed pixels; :meth:`observed_to_ideal` is the undistortion every pose estimator
  needs first (ARToolKit fits poses in ideal space, ``AR_FITTING_TO_IDEAL``).

``camera_para.dat`` (ARToolKit, all fields big-endian)
------------------------------------------------------
``int32 xsize, int32 ysize, float64 mat[3][4]`` (row-major ``K [I|0]``) followed by the
distortion factors. The version is told apart by the file length (``paramFile.c``):

======== ====== ======= ==========================================================================
version  bytes  factors meaning of the factors, in file order
======== ====== ======= ==========================================================================
1        136    4       ``x0, y0, f, s`` (ARToolKit 2.x): centre, radial factor ×1e-8, scale.
                        ideal→observed: ``x = (ix-x0)·s``, ``d = 1 - f/1e8·(x²+y²)``,
                        ``ox = x·d + x0``. (artoolkitX swaps f and s *in memory*; the file keeps
                        this order.)
2        144    5       ``x0, y0, s, f1, f2``: ``d = 1 - f1/1e8·l - f2/1e13·l²``, ``l = x²+y²``.
3        152    6       ``x0, y0, s, ar, f1, f2``: as v2, the observed x offset times ``ar``.
4        176    9       ``k1, k2, p1, p2, fx, fy, cx, cy, s``: OpenCV radial+tangential model on
                        ``x = (ix-cx)·s/fx``, ``y = (iy-cy)·s/fy``; ``ox = x'·fx + cx``.
5        240    17      ``k1..k2, p1, p2, k3..k6, s1..s4, fx, fy, cx, cy, s``: OpenCV rational
                        model with thin-prism terms, same ``s``/``fx``/``cx`` convention.
======== ====== ======= ==========================================================================

Only the exact lengths above are accepted (a file holding several parameter sets is rejected).
v1 and v4 can be written.

OpenCV-style YAML / JSON
------------------------
``{width, height, K: [[fx, 0, cx], [0, fy, cy], [0, 0, 1]], dist: [k1, k2, p1, p2, k3]}``;
optionally ``artoolkit: {version, factors[, frame]}`` (written for cameras that came from a
``.dat``, so that a YAML round trip keeps the exact native model). OpenCV ``FileStorage`` files
(``%YAML:1.0``, ``camera_matrix`` / ``distortion_coefficients`` as ``!!opencv-matrix``,
``image_width`` / ``image_height``) are read too.

For cameras with an ARToolKit model, :attr:`CameraParams.dist` is a least-squares OpenCV
approximation (for tools such as ``cv2.undistort``); andar_py's own mappings always use the exact
native model.
"""

from __future__ import annotations

import contextlib
import enum
import json
import math
import os
import struct
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import limits
from ._io import brief, parse_json, parse_yaml, read_limited, write_bytes_atomic, write_text_atomic
from .errors import ConfigError, FormatError

__all__ = [
    "DAT_SIZES",
    "FAR_MM",
    "NEAR_MM",
    "UNDISTORT_MAX_ITERATIONS",
    "UNDISTORT_TOL_PX",
    "CameraParams",
    "DistortionModel",
]

# ---------------------------------------------------------------------------------------------
# Constants (units beside each)
NEAR_MM = 50.0  # mm, default GL near plane (ARToolKit AR_GL_CLIP_NEAR)
FAR_MM = 5000.0  # mm, default GL far plane (ARToolKit AR_GL_CLIP_FAR)
UNDISTORT_TOL_PX = 1e-9  # px, observed→ideal stops when the re-distorted point is this close
UNDISTORT_MAX_ITERATIONS = 50  # Newton steps at most (quadratic convergence needs < 10 in practice)
_JACOBIAN_STEP_PX = 1e-3  # px, central-difference step for the distortion Jacobian
_FIT_GRID = (21, 16)  # samples across × down the image for the OpenCV approximation fit
MAX_IMAGE_SIDE_PX = 1 << 16  # px, larger sizes are rejected as corrupt
MAX_ABS_PARAM = 1e9  # px (or unitless factor), larger magnitudes are rejected as corrupt
MIN_FOCAL_PX = 1e-3  # px, smaller focal lengths are rejected as corrupt
MIN_DIST_SCALE = 1e-6  # ARToolKit's distortion scale s below this is rejected as corrupt
MIN_MAT_SCALE = 1e-12  # mat[2][2] (homogeneous scale, 1.0 in real files) below this is corrupt
_HEADER = struct.Struct(">ii12d")
# (version → (file length in bytes, number of distortion factors)), paramFile.c arParamVersionInfo
DAT_SIZES: Mapping[int, tuple[int, int]] = {
    1: (136, 4),
    2: (144, 5),
    3: (152, 6),
    4: (176, 9),
    5: (240, 17),
}
_IDENTITY_FRAME = (1.0, 0.0, 1.0, 0.0)


class DistortionModel(enum.Enum):
    """The lens model a camera's distortion factors belong to."""

    OPENCV = "opencv"  # K and dist [k1, k2, p1, p2, k3] (no ARToolKit factors)
    ARTOOLKIT_V1 = "artoolkit-v1"
    ARTOOLKIT_V2 = "artoolkit-v2"
    ARTOOLKIT_V3 = "artoolkit-v3"
    ARTOOLKIT_V4 = "artoolkit-v4"
    ARTOOLKIT_V5 = "artoolkit-v5"

    @property
    def artoolkit_version(self) -> int | None:
        """The ``camera_para.dat`` distortion-function version, or None for OPENCV."""
        if self is DistortionModel.OPENCV:
            return None
        return int(self.value[-1])

    @classmethod
    def from_version(cls, version: int) -> DistortionModel:
        # int() would also take "1" or 1.5 (as v1) and raise TypeError for None or a list.
        if isinstance(version, (int, np.integer)) and not isinstance(version, bool):
            with contextlib.suppress(ValueError):
                return cls(f"artoolkit-v{int(version)}")
        raise ConfigError(f"unknown ARToolKit distortion version {version!r} (expected 1..5)")


# ---------------------------------------------------------------------------------------------
# Native distortion models: ideal → observed, vectorised, in the calibration's pixel grid.


def _distort_artoolkit(
    version: int, f: Sequence[float], ix: np.ndarray, iy: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Port of arParamIdeal2Observ (paramDistortion.c) for versions 1–5, vectorised."""
    if version in (1, 2, 3):
        if version == 1:
            x0, y0, f1, s = f
            f2, ar = 0.0, 1.0
        elif version == 2:
            x0, y0, s, f1, f2 = f
            ar = 1.0
        else:
            x0, y0, s, ar, f1, f2 = f
        x = (ix - x0) * s
        y = (iy - y0) * s
        l = x * x + y * y
        d = 1.0 - f1 / 1e8 * l - f2 / 1e8 / 1e5 * l * l
        return x * d * ar + x0, y * d + y0
    if version == 4:
        k1, k2, p1, p2, fx, fy, cx, cy, s = f
        k3 = k4 = k5 = k6 = s1 = s2 = s3 = s4 = 0.0
    else:
        k1, k2, p1, p2, k3, k4, k5, k6, s1, s2, s3, s4, fx, fy, cx, cy, s = f
    x = (ix - cx) * s / fx
    y = (iy - cy) * s / fy
    l = x * x + y * y
    radial = (1.0 + l * (k1 + l * (k2 + l * k3))) / (1.0 + l * (k4 + l * (k5 + l * k6)))
    ox = x * radial + 2.0 * p1 * x * y + p2 * (l + 2.0 * x * x) + s1 * l + s2 * l * l
    oy = y * radial + p1 * (l + 2.0 * y * y) + 2.0 * p2 * x * y + s3 * l + s4 * l * l
    return ox * fx + cx, oy * fy + cy


def _distort_opencv(
    K: np.ndarray, dist: np.ndarray, ix: np.ndarray, iy: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """OpenCV's 5-coefficient model (cv2.projectPoints) applied to ideal pixels."""
    fx, skew, cx = K[0]
    fy, cy = K[1, 1], K[1, 2]
    k1, k2, p1, p2, k3 = (float(v) for v in dist)
    y = (iy - cy) / fy
    x = (ix - cx - skew * y) / fx
    l = x * x + y * y
    radial = 1.0 + l * (k1 + l * (k2 + l * k3))
    xd = x * radial + 2.0 * p1 * x * y + p2 * (l + 2.0 * x * x)
    yd = y * radial + p1 * (l + 2.0 * y * y) + 2.0 * p2 * x * y
    return fx * xd + skew * yd + cx, fy * yd + cy


def _float_array(value: Any, name: str) -> np.ndarray:
    """``value`` as a float64 array (not copied when it is one); ConfigError naming ``name``
    when it holds no numbers (strings, ragged nesting, None inside)."""
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must hold numbers, got {value!r:.80}") from None


def _as_points(pts: Any, name: str, dim: int = 2) -> np.ndarray:
    arr = _float_array(pts, name)
    if arr.ndim == 1 and arr.shape[0] == dim:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != dim:
        raise ConfigError(f"{name} must have shape (N, {dim}), got {np.shape(pts)!r}")
    if not np.all(np.isfinite(arr)):
        raise ConfigError(f"{name} contains non-finite values: {arr[~np.isfinite(arr)][:4]!r}")
    return arr


def _check_size(width: Any, height: Any, where: str, exc: type[Exception]) -> tuple[int, int]:
    try:
        w, h = int(width), int(height)
    except (TypeError, ValueError):
        raise exc(f"{where}: image size must be integers, got {width!r} x {height!r}") from None
    if (
        w != width
        or h != height
        or not (2 <= w <= MAX_IMAGE_SIDE_PX and 2 <= h <= MAX_IMAGE_SIDE_PX)
    ):
        raise exc(
            f"{where}: image size must be integers in [2, {MAX_IMAGE_SIDE_PX}], "
            f"got {width!r} x {height!r}"
        )
    return w, h


def _validate_factors(version: int, f: Sequence[float], where: str) -> None:
    n = DAT_SIZES[version][1]
    if len(f) != n:
        raise ConfigError(f"{where}: distortion v{version} needs {n} factors, got {len(f)}")
    if not all(math.isfinite(v) for v in f):
        raise FormatError(f"{where}: non-finite distortion factor in {list(f)!r}")
    big = [v for v in f if abs(v) > MAX_ABS_PARAM]
    if big:
        raise FormatError(
            f"{where}: implausible distortion factor {big[0]!r} (|value| > {MAX_ABS_PARAM:g})"
        )
    if version in (1, 2, 3):
        scale = f[3] if version == 1 else f[2]
        if not scale >= MIN_DIST_SCALE:
            raise FormatError(
                f"{where}: distortion scale s must be >= {MIN_DIST_SCALE:g}, got {scale!r}"
            )
        if version == 3 and not f[3] >= MIN_DIST_SCALE:
            raise FormatError(
                f"{where}: distortion aspect ar must be >= {MIN_DIST_SCALE:g}, got {f[3]!r}"
            )
    else:
        fx, fy, s = f[-5], f[-4], f[-1]
        if not (fx >= MIN_FOCAL_PX and fy >= MIN_FOCAL_PX and s >= MIN_DIST_SCALE):
            raise FormatError(
                f"{where}: distortion fx, fy must be >= {MIN_FOCAL_PX:g} px and s >= "
                f"{MIN_DIST_SCALE:g}, got {fx!r}, {fy!r}, {s!r}"
            )


# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class CameraParams:
    """A camera: image size, pinhole intrinsics and lens distortion.

    Parameters
    ----------
    width, height : int
        Image size in pixels.
    K : (3, 3) float64
        Ideal pinhole intrinsics ``[[fx, skew, cx], [0, fy, cy], [0, 0, 1]]`` in pixels, pixel
        centres at integers (for a ``.dat`` this is ``mat[:, :3]``).
    dist : (5,) float64
        OpenCV coefficients ``[k1, k2, p1, p2, k3]``. The model itself when
        ``model is DistortionModel.OPENCV``; otherwise a least-squares approximation of the
        ARToolKit model (for OpenCV tools), not used by this class's own mappings.
    model : DistortionModel
        Where the distortion came from; decides how :meth:`ideal_to_observed` works.
    factors : tuple of float
        The ARToolKit distortion factors in ``camera_para.dat`` file order (see the module
        docstring); empty for OPENCV.
    frame : (ax, bx, ay, by)
        Affine map from this camera's pixels to the pixel grid the ``factors`` apply in
        (``x_cal = ax·x + bx``, ``y_cal = ay·y + by``). Identity except after an aspect-changing
        :meth:`resized` of a v1–v3 model, whose radially symmetric factors cannot express it.
    source : str or None
        The file the camera was loaded from (for messages); not part of equality.
    """

    width: int
    height: int
    K: np.ndarray
    dist: np.ndarray
    model: DistortionModel = DistortionModel.OPENCV
    factors: tuple[float, ...] = ()
    frame: tuple[float, float, float, float] = _IDENTITY_FRAME
    source: str | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        where = repr(self.source) if self.source else "CameraParams"
        w, h = _check_size(self.width, self.height, where, ConfigError)
        K = _float_array(self.K, f"{where}: K")
        if K.shape != (3, 3):
            raise ConfigError(f"{where}: K must have shape (3, 3), got {np.shape(self.K)!r}")
        if not np.all(np.isfinite(K)):
            raise ConfigError(f"{where}: K contains non-finite values: {K.tolist()!r}")
        if K[2, 2] == 0.0 or K[1, 0] != 0.0 or K[2, 0] != 0.0 or K[2, 1] != 0.0:
            raise ConfigError(
                f"{where}: K must be upper triangular with K[2][2] != 0, got {K.tolist()!r}"
            )
        with np.errstate(all="ignore"):
            K = K / K[2, 2]
        if not np.all(np.isfinite(K)) or np.any(np.abs(K) > MAX_ABS_PARAM):
            raise ConfigError(
                f"{where}: implausible K {K.tolist()!r} (|value| > {MAX_ABS_PARAM:g} after "
                "normalising K[2][2] to 1)"
            )
        if not (K[0, 0] >= MIN_FOCAL_PX and K[1, 1] >= MIN_FOCAL_PX):
            raise ConfigError(
                f"{where}: focal lengths must be >= {MIN_FOCAL_PX:g} px, "
                f"got {K[0, 0]!r}, {K[1, 1]!r}"
            )
        dist = _float_array(self.dist, f"{where}: dist").reshape(-1).copy()
        if dist.shape == (4,):
            dist = np.append(dist, 0.0)
        if dist.shape != (5,):
            raise ConfigError(
                f"{where}: dist must be [k1, k2, p1, p2] or [k1, k2, p1, p2, k3], "
                f"got {len(dist)} values"
            )
        if not np.all(np.isfinite(dist)):
            raise ConfigError(f"{where}: dist contains non-finite values: {dist.tolist()!r}")
        if np.any(np.abs(dist) > MAX_ABS_PARAM):
            raise ConfigError(f"{where}: implausible dist {dist.tolist()!r}")
        try:
            model = DistortionModel(self.model)
        except ValueError:
            raise ConfigError(
                f"{where}: unknown distortion model {self.model!r} "
                f"(expected one of {[m.value for m in DistortionModel]!r})"
            ) from None
        factors = tuple(_float_array(self.factors, f"{where}: factors").reshape(-1).tolist())
        version = model.artoolkit_version
        if version is None:
            if factors:
                raise ConfigError(f"{where}: OPENCV model takes no ARToolKit factors")
        else:
            _validate_factors(version, factors, where)
        frame = tuple(_float_array(self.frame, f"{where}: frame").reshape(-1).tolist())
        if (
            len(frame) != 4
            or not all(math.isfinite(v) for v in frame)
            or not (frame[0] > 0 and frame[2] > 0)
        ):
            raise ConfigError(f"{where}: frame must be 4 finite values with ax, ay > 0: {frame!r}")
        K.setflags(write=False)
        dist.setflags(write=False)
        for name, value in (
            ("width", w),
            ("height", h),
            ("K", K),
            ("dist", dist),
            ("model", model),
            ("factors", factors),
            ("frame", frame),
        ):
            object.__setattr__(self, name, value)

    # ----------------------------------------------------------------------------- identity
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, CameraParams):
            return NotImplemented
        return (
            self.width == other.width
            and self.height == other.height
            and np.array_equal(self.K, other.K)
            and np.array_equal(self.dist, other.dist)
            and self.model is other.model
            and self.factors == other.factors
            and self.frame == other.frame
        )

    def __hash__(self) -> int:
        return hash(
            (
                self.width,
                self.height,
                self.K.tobytes(),
                self.dist.tobytes(),
                self.model,
                *self.factors,
                *self.frame,
            )
        )

    def __repr__(self) -> str:
        return (
            f"CameraParams({self.width}x{self.height}, fx={self.fx:.6g}, fy={self.fy:.6g}, "
            f"cx={self.cx:.6g}, cy={self.cy:.6g}, model={self.model.value}"
            + (f", source={self.source!r})" if self.source else ")")
        )

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels."""
        return (self.width, self.height)

    @property
    def fx(self) -> float:
        return float(self.K[0, 0])

    @property
    def fy(self) -> float:
        return float(self.K[1, 1])

    @property
    def cx(self) -> float:
        return float(self.K[0, 2])

    @property
    def cy(self) -> float:
        return float(self.K[1, 2])

    @property
    def has_distortion(self) -> bool:
        """False when ideal and observed pixels coincide exactly."""
        if self.model is DistortionModel.OPENCV:
            return bool(np.any(self.dist != 0.0))
        return True

    # ----------------------------------------------------------------------------- construction
    @classmethod
    def from_artoolkit(
        cls,
        width: int,
        height: int,
        mat: Any,
        version: int,
        factors: Sequence[float],
        *,
        frame: tuple[float, float, float, float] = _IDENTITY_FRAME,
        source: str | None = None,
    ) -> CameraParams:
        """Build a camera from ARToolKit's ``mat`` ((3, 4) or (3, 3)) and distortion factors.

        ``dist`` is fitted to the native model (see the class docstring).
        """
        where = repr(source) if source else "CameraParams.from_artoolkit"
        m = _float_array(mat, f"{where}: mat")
        if m.shape == (3, 4):
            if np.any(m[:, 3] != 0.0):
                raise FormatError(
                    f"{where}: mat must be K [I|0] (4th column zero), got {m.tolist()!r}"
                )
            m = m[:, :3]
        if m.shape != (3, 3):
            raise ConfigError(f"{where}: mat must have shape (3, 4) or (3, 3), got {m.shape!r}")
        if not np.all(np.isfinite(m)):
            raise FormatError(f"{where}: non-finite value in mat {m.tolist()!r}")
        model = DistortionModel.from_version(version)
        fac = tuple(_float_array(factors, f"{where}: factors").reshape(-1).tolist())
        _validate_factors(int(version), fac, where)
        if m[1, 0] != 0.0 or m[2, 0] != 0.0 or m[2, 1] != 0.0:
            raise FormatError(f"{where}: mat is not an upper-triangular K [I|0]: {m.tolist()!r}")
        # mat is homogeneous (ARToolKit files hold 1.0 here); a vanishing scale would overflow
        # every division by it, so it is rejected rather than divided by.
        if not abs(m[2, 2]) >= MIN_MAT_SCALE:
            raise FormatError(
                f"{where}: mat[2][2] must be a non-zero scale (|s| >= {MIN_MAT_SCALE:g}), "
                f"got {m[2, 2]!r}"
            )
        if not (m[0, 0] / m[2, 2] > 0.0 and m[1, 1] / m[2, 2] > 0.0):
            raise FormatError(f"{where}: focal lengths in mat must be > 0: {m.tolist()!r}")
        cam = cls(width, height, m, np.zeros(5), model, fac, frame, source)
        return cls(width, height, cam.K, cam._fit_opencv_dist(), model, fac, frame, source)

    @classmethod
    def from_fov(
        cls, width: int, height: int, hfov_deg: float, vfov_deg: float | None = None
    ) -> CameraParams:
        """A distortion-free camera from its horizontal (and optionally vertical) field of view.

        The field of view spans the image edge to edge: ``fx = (width/2) / tan(hfov/2)``.
        Without ``vfov_deg`` pixels are square (``fy = fx``). The principal point is the image
        centre ``((width-1)/2, (height-1)/2)`` in the pixel-centre convention.
        """
        w, h = _check_size(width, height, "from_fov", ConfigError)
        fovs = [("hfov_deg", hfov_deg)] + ([("vfov_deg", vfov_deg)] if vfov_deg is not None else [])
        for name, v in fovs:
            try:
                ok = math.isfinite(float(v)) and 0.0 < float(v) < 180.0
            except (TypeError, ValueError):
                ok = False
            if not ok:
                raise ConfigError(f"from_fov: {name} must be in (0, 180) degrees, got {v!r}")
        fx = (w / 2.0) / math.tan(math.radians(float(hfov_deg)) / 2.0)
        fy = fx if vfov_deg is None else (h / 2.0) / math.tan(math.radians(float(vfov_deg)) / 2.0)
        K = np.array([[fx, 0.0, (w - 1) / 2.0], [0.0, fy, (h - 1) / 2.0], [0.0, 0.0, 1.0]])
        return cls(w, h, K, np.zeros(5))

    # ----------------------------------------------------------------------------- mappings
    def _native_distort(self, ix: np.ndarray, iy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        version = self.model.artoolkit_version
        if version is None:
            return _distort_opencv(self.K, self.dist, ix, iy)
        ax, bx, ay, by = self.frame
        ox, oy = _distort_artoolkit(version, self.factors, ax * ix + bx, ay * iy + by)
        return (ox - bx) / ax, (oy - by) / ay

    def ideal_to_observed(self, pts: Any) -> np.ndarray:
        """Distort: ideal pinhole pixels → observed pixels.

        Parameters
        ----------
        pts : (N, 2) float64
            Ideal pixel coordinates (x right, y down, pixel centres at integers).

        Returns
        -------
        (N, 2) float64
            Observed pixel coordinates. Port of arParamIdeal2Observ (paramDistortion.c) for
            ARToolKit models.
        """
        p = _as_points(pts, "ideal_to_observed: pts")
        if not self.has_distortion:
            return p.copy()
        with np.errstate(under="ignore"):  # denormal offsets from the centre are harmless
            ox, oy = self._native_distort(p[:, 0], p[:, 1])
        return np.stack([ox, oy], axis=1)

    def observed_to_ideal(self, pts: Any) -> np.ndarray:
        """Undistort: observed pixels → ideal pinhole pixels.

        Solves ``ideal_to_observed(i) = o`` for each point by damped Newton iteration in pixel
        space (Jacobian by central differences), starting at ``i = o``, until the re-distorted
        point is within :data:`UNDISTORT_TOL_PX` or :data:`UNDISTORT_MAX_ITERATIONS` steps.
        Each accepted step must not increase the residual (steps are halved until it does not),
        and the best point seen is returned, so the answer is never worse than the start and
        never NaN. Where the model folds over (an observed point no ideal point maps to, far
        outside a real image), the result is the point of least residual. ARToolKit's
        arParamObserv2Ideal runs a fixed 3 (v1–v3) or 5 (v4, v5) iterations instead.

        Parameters
        ----------
        pts : (N, 2) float64
            Observed pixel coordinates.

        Returns
        -------
        (N, 2) float64
            Ideal pixel coordinates.
        """
        o = _as_points(pts, "observed_to_ideal: pts")
        if not self.has_distortion or len(o) == 0:
            return o.copy()
        if self.model.artoolkit_version in (1, 2, 3):
            return self._undistort_radial(o)
        return self._undistort(o)

    undistort_points = observed_to_ideal
    distort_points = ideal_to_observed

    def _residual(self, i: np.ndarray, o: np.ndarray) -> np.ndarray:
        ox, oy = self._native_distort(i[:, 0], i[:, 1])
        return np.stack([ox, oy], axis=1) - o

    def _undistort_radial(self, o: np.ndarray) -> np.ndarray:
        """v1–v3 fast path: the models are radial, so solve for the radius alone.

        In the scaled ideal radius r the model is ``ro = r·(1 - p1·r² - p2·r⁴)``; Newton from
        ``r = ro`` (as ARToolKit's arParamObserv2Ideal does) converges monotonically for these
        models while the derivative stays positive. Points that do not converge to the
        tolerance (beyond the model's fold) go to the general solver.
        """
        version = self.model.artoolkit_version
        f = self.factors
        if version == 1:
            x0, y0, p1, s = f[0], f[1], f[2] / 1e8, f[3]
            p2, ar = 0.0, 1.0
        elif version == 2:
            x0, y0, s, p1, p2 = f[0], f[1], f[2], f[3] / 1e8, f[4] / 1e13
            ar = 1.0
        else:
            x0, y0, s, ar, p1, p2 = f[0], f[1], f[2], f[3], f[4] / 1e8, f[5] / 1e13
        ax, bx, ay, by = self.frame
        with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
            px = (ax * o[:, 0] + bx - x0) / ar
            py = ay * o[:, 1] + by - y0
            ro = np.hypot(px, py)
            r = ro.copy()
            for _ in range(UNDISTORT_MAX_ITERATIONS):
                r2 = r * r
                g = r * (1.0 - p1 * r2 - p2 * r2 * r2) - ro
                if np.all(np.abs(g) <= UNDISTORT_TOL_PX * 0.1):
                    break
                dg = 1.0 - 3.0 * p1 * r2 - 5.0 * p2 * r2 * r2
                r = np.where(dg > 0.0, r - g / dg, r)
            scale = np.where(ro > 0.0, r / ro, 1.0)
            ix = (px * scale / s + x0 - bx) / ax
            iy = (py * scale / s + y0 - by) / ay
            ideal = np.stack([ix, iy], axis=1)
            res = self._residual(ideal, o)
            bad = ~(np.hypot(res[:, 0], res[:, 1]) <= UNDISTORT_TOL_PX)
        if np.any(bad):
            ideal[bad] = self._undistort(o[bad])
        return ideal

    def _undistort(self, o: np.ndarray) -> np.ndarray:
        h = _JACOBIAN_STEP_PX
        offsets = np.array([[h, 0.0], [-h, 0.0], [0.0, h], [0.0, -h]])
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            best = o.copy()
            r = self._residual(best, o)
            err = np.hypot(r[:, 0], r[:, 1])
            active = np.flatnonzero(err > UNDISTORT_TOL_PX)
            for _ in range(UNDISTORT_MAX_ITERATIONS):
                if active.size == 0:
                    break
                x = best[active]
                ra = r[active]
                tgt = o[active]
                n = len(active)
                # Central differences, all four probes in one evaluation.
                probes = (x[None, :, :] + offsets[:, None, :]).reshape(-1, 2)
                rp = self._residual(probes, np.tile(tgt, (4, 1))).reshape(4, n, 2)
                jx = (rp[0] - rp[1]) / (2 * h)
                jy = (rp[2] - rp[3]) / (2 * h)
                # Solve J·delta = -r per point (2x2, Cramer); Levenberg term keeps it regular.
                a, b, c, d = jx[:, 0], jy[:, 0], jx[:, 1], jy[:, 1]
                det = a * d - b * c
                lam = 1e-12 * (a * a + b * b + c * c + d * d + 1.0)
                det = np.where(np.abs(det) > lam, det, np.where(det >= 0.0, lam, -lam))
                dx = -(d * ra[:, 0] - b * ra[:, 1]) / det
                dy = -(-c * ra[:, 0] + a * ra[:, 1]) / det
                step = np.stack([dx, dy], axis=1)
                step[~np.all(np.isfinite(step), axis=1)] = 0.0
                cur_err = err[active]
                new = x.copy()
                new_r = ra.copy()
                new_err = cur_err.copy()
                pending = np.ones(n, dtype=bool)
                t = 1.0
                for _halving in range(30):
                    cand = x[pending] + t * step[pending]
                    rc = self._residual(cand, tgt[pending])
                    ec = np.hypot(rc[:, 0], rc[:, 1])
                    ok = np.isfinite(ec) & (ec < cur_err[pending])
                    idx = np.flatnonzero(pending)[ok]
                    new[idx] = cand[ok]
                    new_r[idx] = rc[ok]
                    new_err[idx] = ec[ok]
                    pending[idx] = False
                    if not pending.any():
                        break
                    t *= 0.5
                improved = new_err < cur_err
                best[active] = new
                err[active] = new_err
                r[active] = new_r
                # Converged, or stuck (no step decreases the residual: a fold or the float floor).
                keep = improved & (new_err > UNDISTORT_TOL_PX)
                active = active[keep]
        return best

    def project(self, points_cam: Any) -> np.ndarray:
        """Project camera-frame points to observed (distorted) pixels.

        Parameters
        ----------
        points_cam : (N, 3) float64
            Points in the camera frame (x right, y down, z forward), mm; every z must be > 0.

        Returns
        -------
        (N, 2) float64
            Observed pixel coordinates (``K`` projection, then :meth:`ideal_to_observed`).
        """
        X = _as_points(points_cam, "project: points_cam", dim=3)
        z = X[:, 2]
        bad = np.flatnonzero(~(z > 0.0))
        if bad.size:
            raise ConfigError(
                f"project: points must lie in front of the camera (z > 0); point {int(bad[0])} "
                f"has z={float(z[bad[0]])!r}"
            )
        return self.ideal_to_observed(self.project_ideal(X))

    def project_ideal(self, points_cam: Any) -> np.ndarray:
        """Pinhole projection ``K @ X / Z`` without distortion; (N, 3) mm → (N, 2) ideal px."""
        X = _as_points(points_cam, "project_ideal: points_cam", dim=3)
        z = X[:, 2]
        if not np.all(z > 0.0):
            raise ConfigError("project_ideal: points must lie in front of the camera (z > 0)")
        K = self.K
        with np.errstate(under="ignore"):
            xn = X[:, 0] / z
            yn = X[:, 1] / z
            return np.stack([K[0, 0] * xn + K[0, 1] * yn + K[0, 2], K[1, 1] * yn + K[1, 2]], axis=1)

    # ----------------------------------------------------------------------------- OpenGL
    def gl_projection(
        self, near: float = NEAR_MM, far: float = FAR_MM, *, viewport_exact: bool = False
    ) -> np.ndarray:
        """OpenGL projection matrix, ARToolKit5's ``arglCameraFrustumRH`` (paramGL.c).

        Right-handed eye space (x right, y up, looking down -z), paired with
        :func:`andar_py.geometry.modelview_from_pose` (``arglCameraViewRH``). ARToolKit divides
        by ``width-1`` / ``height-1``, so NDC ±1 lands on the *centres* of the edge pixels
        (ideal pixel ``u = (ndc_x+1)/2·(width-1)``), while GL's viewport puts NDC ±1 on the
        outer pixel edges: the ARToolKit matrix is off by up to half a pixel at the image border.
        ``viewport_exact=True`` builds the matrix for GL's viewport convention instead
        (``u = (ndc_x+1)/2·width - 0.5``, ``v = (1-ndc_y)/2·height - 0.5``), which is what
        :func:`andar_py.geometry.project_to_image` assumes.

        Parameters
        ----------
        near, far : float
            Clip distances in mm, ``0 < near < far``, finite.

        Returns
        -------
        (4, 4) float64
            Row-major (transpose / :func:`andar_py.geometry.gl_column_major` for GL).
        """
        for name, v in (("near", near), ("far", far)):
            try:
                finite = math.isfinite(float(v))
            except (TypeError, ValueError):
                finite = False
            if not finite:
                raise ConfigError(f"gl_projection: {name} must be a finite number, got {v!r}")
        n, f = float(near), float(far)
        if not n > 0.0:
            raise ConfigError(f"gl_projection: near must be > 0 mm, got {near!r}")
        if not f > n:
            raise ConfigError(f"gl_projection: far ({far!r}) must be > near ({near!r})")
        w, h = self.width, self.height
        fx, skew, cx = self.K[0]
        fy, cy = self.K[1, 1], self.K[1, 2]
        # K is already "decomposed" (mat = K [I|0]); flipping row 1 as ARToolKit does gives
        # [0, -fy, (h-1) - cy]; the q matrix below is written out for that flipped row.
        if viewport_exact:
            sx, sy, ox, oy = float(w), float(h), 0.5, 0.5
        else:
            sx, sy, ox, oy = float(w - 1), float(h - 1), 0.0, 0.0
        P = np.zeros((4, 4))
        P[0, 0] = 2.0 * fx / sx
        P[0, 1] = -2.0 * skew / sx  # eye y = -camera y
        P[0, 2] = -(2.0 * (cx + ox) / sx - 1.0)
        P[1, 1] = 2.0 * fy / sy
        P[1, 2] = 2.0 * (cy + oy) / sy - 1.0
        P[2, 2] = (f + n) / (n - f)
        P[2, 3] = 2.0 * f * n / (n - f)
        P[3, 2] = -1.0
        return P

    # ----------------------------------------------------------------------------- resizing
    def _with_pixel_map(
        self, width: int, height: int, sx: float, ox: float, sy: float, oy: float
    ) -> CameraParams:
        """This camera seen through the pixel map ``x' = sx·x + ox``, ``y' = sy·y + oy``."""
        K = self.K.copy()
        K[0] *= sx
        K[0, 2] += ox
        K[1] *= sy
        K[1, 2] += oy
        version = self.model.artoolkit_version
        if version is None:
            return CameraParams(width, height, K, self.dist, source=self.source)
        f = list(self.factors)
        frame = self.frame
        identity = frame == _IDENTITY_FRAME
        if version in (4, 5):  # fx, fy, cx, cy are separate: exact for any map
            f[-5] *= sx
            f[-4] *= sy
            f[-3] = f[-3] * sx + ox
            f[-2] = f[-2] * sy + oy
        elif identity and sx == sy:  # isotropic: centre moves, radial factors scale by 1/k²
            f[0] = f[0] * sx + ox
            f[1] = f[1] * sy + oy
            if version == 1:
                f[2] /= sx * sx
            else:
                ri = 3 if version == 2 else 4
                f[ri] /= sx * sx
                f[ri + 1] /= sx**4
        else:  # keep the factors; remember how to reach their pixel grid
            ax, bx, ay, by = frame
            frame = (ax / sx, bx - ax * ox / sx, ay / sy, by - ay * oy / sy)
        return CameraParams.from_artoolkit(
            width, height, K, version, f, frame=frame, source=self.source
        )

    def resized(self, width: int, height: int) -> CameraParams:
        """The same camera for the image rescaled to ``width`` × ``height`` (any aspect change).

        x and y scale independently (``sx = width/self.width``, ``sy = height/self.height``),
        respecting the pixel-centre convention as ``cv2.resize`` does:
        ``x' = sx·(x + 0.5) - 0.5``. The distortion centre and scale move with the image, so
        ``resized(w, h).project(X)`` equals the old projection mapped through the same rescale.
        v4/v5 factors (separate fx, fy, cx, cy) are rewritten exactly; v1–v3 factors are
        rewritten for uniform scales and otherwise kept with an affine :attr:`frame`.
        """
        w, h = _check_size(width, height, "resized", ConfigError)
        sx, sy = w / self.width, h / self.height
        return self._with_pixel_map(w, h, sx, 0.5 * sx - 0.5, sy, 0.5 * sy - 0.5)

    def artoolkit_resized(self, width: int, height: int) -> CameraParams:
        """Reproduce ARToolKit 2.x ``arParamChangeSize`` (paramChangeSize.c) exactly, as AndAR.

        ARToolKit uses one scale, ``k = width / self.width``, for *both* axes: ``mat`` rows 0
        and 1 are multiplied by ``k``, v1 factors become ``x0·k, y0·k, f/k², s``, and pixel
        coordinates are scaled about the corner, not the pixel centres. The flaw: when the
        aspect ratio changes, ``height`` is ignored and fy, cy come out wrong by the ratio of
        the two scales (AndAR's 240×160 fallback preview with the 640×480 file: fy and cy are
        scaled by 0.375 where the image shrank by 1/3, about 12 % off). Use :meth:`resized`
        for a correct result. (artoolkitX's version scales y by the y ratio but still ignores
        the half-pixel.)
        """
        w, h = _check_size(width, height, "artoolkit_resized", ConfigError)
        k = w / self.width
        return self._with_pixel_map(w, h, k, 0.0, k, 0.0)

    # ----------------------------------------------------------------------------- fitting
    def _fit_grid(self) -> np.ndarray:
        gx = np.linspace(0.0, self.width - 1.0, _FIT_GRID[0])
        gy = np.linspace(0.0, self.height - 1.0, _FIT_GRID[1])
        X, Y = np.meshgrid(gx, gy)
        return np.stack([X.ravel(), Y.ravel()], axis=1)

    def _fit_opencv_dist(self) -> np.ndarray:
        """Least-squares OpenCV [k1, k2, p1, p2, k3] (with this K) for the native model."""
        where = repr(self.source) if self.source else "CameraParams"
        ideal = self._fit_grid()
        K = self.K
        with np.errstate(all="ignore"):
            ox, oy = self._native_distort(ideal[:, 0], ideal[:, 1])
            yn = (ideal[:, 1] - K[1, 2]) / K[1, 1]
            xn = (ideal[:, 0] - K[0, 2] - K[0, 1] * yn) / K[0, 0]
            yd = (oy - K[1, 2]) / K[1, 1]
            xd = (ox - K[0, 2] - K[0, 1] * yd) / K[0, 0]
            l = xn * xn + yn * yn
            # xd - xn = xn(k1 l + k2 l² + k3 l³) + 2 p1 xn yn + p2 (l + 2 xn²); likewise for y.
            ax = np.stack([xn * l, xn * l**2, 2 * xn * yn, l + 2 * xn**2, xn * l**3], axis=1)
            ay = np.stack([yn * l, yn * l**2, l + 2 * yn**2, 2 * xn * yn, yn * l**3], axis=1)
            A = np.concatenate([ax, ay])
            b = np.concatenate([xd - xn, yd - yn])
            ok = bool(np.all(np.isfinite(A)) and np.all(np.isfinite(b)))
            coef = None
            if ok:
                try:
                    coef, *_ = np.linalg.lstsq(A, b, rcond=None)
                except np.linalg.LinAlgError:
                    coef = None
        if coef is None or not np.all(np.isfinite(coef)) or np.any(np.abs(coef) > MAX_ABS_PARAM):
            raise ConfigError(
                f"{where}: the {self.model.value} distortion factors {list(self.factors)!r} "
                "give non-finite or implausible projections over the image"
            )
        return coef

    def _v1_factors(self) -> tuple[float, ...]:
        """v1 factors [x0, y0, f, s] for writing: exact for a v1 model, else a fit."""
        if self.model is DistortionModel.ARTOOLKIT_V1 and self.frame == _IDENTITY_FRAME:
            return self.factors
        # o - c = (i - c)(a + b r²) with c = (cx, cy): a = s, b = -f s³ / 1e8 (linear in a, b).
        ideal = self._fit_grid()
        obs = self.ideal_to_observed(ideal)
        c = np.array([self.cx, self.cy])
        d = ideal - c
        r2 = np.sum(d * d, axis=1)
        A = np.concatenate(
            [np.stack([d[:, 0], d[:, 0] * r2], 1), np.stack([d[:, 1], d[:, 1] * r2], 1)]
        )
        b = np.concatenate([obs[:, 0] - c[0], obs[:, 1] - c[1]])
        (a, bb), *_ = np.linalg.lstsq(A, b, rcond=None)
        if not a > 0.0:
            raise ConfigError(f"cannot express this camera's distortion as ARToolKit v1 (s={a!r})")
        return (float(c[0]), float(c[1]), float(-bb * 1e8 / a**3), float(a))

    def _v4_factors(self) -> tuple[float, ...]:
        """v4 factors [k1, k2, p1, p2, fx, fy, cx, cy, s] for writing."""
        if self.model is DistortionModel.ARTOOLKIT_V4:
            return self.factors
        if self.K[0, 1] != 0.0:
            raise ConfigError("cannot write a camera with skew (K[0][1] != 0) as ARToolKit v4")
        if self.model is DistortionModel.OPENCV and self.dist[4] != 0.0:
            raise ConfigError(
                f"cannot write k3={float(self.dist[4])!r} to ARToolKit v4 (k1, k2, p1, p2 only)"
            )
        k1, k2, p1, p2 = (float(v) for v in self.dist[:4])
        return (k1, k2, p1, p2, self.fx, self.fy, self.cx, self.cy, 1.0)

    # ----------------------------------------------------------------------------- files
    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> CameraParams:
        """Load a ``camera_para.dat`` (v1–v5 by length), ``.yaml`` / ``.yml`` or ``.json`` file.

        Raises
        ------
        FormatError
            The file is missing, truncated, of a length no version has, holds non-finite or
            impossible values, or has unknown / missing keys; the message names the file.
        """
        p = Path(path)
        data = read_limited(
            p,
            what="camera file",
            limit=limits.MAX_CONFIG_FILE_BYTES,
            limit_name="MAX_CONFIG_FILE_BYTES",
        )
        suffix = p.suffix.lower()
        if suffix in (".yaml", ".yml", ".json"):
            return cls._from_text(data, str(p), suffix)
        return cls.from_dat_bytes(data, source=str(p))

    @classmethod
    def from_dat_bytes(cls, data: bytes, *, source: str = "<bytes>") -> CameraParams:
        """Parse the bytes of a ``camera_para.dat`` (see the module docstring for the layout)."""
        n = len(data)
        versions = {size: v for v, (size, _) in DAT_SIZES.items()}
        if n not in versions:
            expected = ", ".join(f"{s} (v{v})" for v, (s, _) in DAT_SIZES.items())
            what = "truncated or empty" if n < DAT_SIZES[1][0] else "wrong length"
            raise FormatError(
                f"{source!r} is not an ARToolKit camera_para.dat: {what}, {n} bytes "
                f"(expected {expected})"
            )
        version = versions[n]
        xsize, ysize, *mat = _HEADER.unpack_from(data, 0)
        nf = DAT_SIZES[version][1]
        factors = struct.unpack_from(f">{nf}d", data, _HEADER.size)
        try:
            _check_size(xsize, ysize, repr(source), FormatError)
        except FormatError as exc:
            raise FormatError(f"{exc} (big-endian int32 header of a v{version} file)") from None
        vals = np.array(mat + list(factors))
        if not np.all(np.isfinite(vals)):
            raise FormatError(
                f"{source!r}: non-finite value in camera parameters "
                f"(mat={list(mat)!r}, dist_factor={list(factors)!r})"
            )
        try:
            return cls.from_artoolkit(
                xsize, ysize, np.reshape(mat, (3, 4)), version, factors, source=source
            )
        except ConfigError as exc:
            raise FormatError(str(exc)) from None

    def to_dat_bytes(self, version: int | None = None) -> bytes:
        """Serialise as ``camera_para.dat`` v1 or v4 (default: v1 for v1 models, else v4).

        Exact for a camera whose model is that version (or OPENCV with k3 = 0 written as v4);
        other models are converted by a least-squares fit.
        """
        if version is None:
            version = 1 if self.model is DistortionModel.ARTOOLKIT_V1 else 4
        if version not in (1, 4):
            raise ConfigError(f"can write camera_para.dat version 1 or 4 only, not {version!r}")
        if version == 1 and self.K[0, 1] != 0.0:
            raise ConfigError("cannot write a camera with skew (K[0][1] != 0) as ARToolKit v1")
        factors = self._v1_factors() if version == 1 else self._v4_factors()
        mat = np.zeros((3, 4))
        mat[:, :3] = self.K
        return _HEADER.pack(self.width, self.height, *mat.ravel()) + struct.pack(
            f">{len(factors)}d", *factors
        )

    def to_dict(self) -> dict[str, Any]:
        """The YAML/JSON form: ``{width, height, K, dist[, artoolkit]}``, plain Python types."""
        d: dict[str, Any] = {
            "width": self.width,
            "height": self.height,
            "K": self.K.tolist(),
            "dist": self.dist.tolist(),
        }
        version = self.model.artoolkit_version
        if version is not None:
            art: dict[str, Any] = {"version": version, "factors": list(self.factors)}
            if self.frame != _IDENTITY_FRAME:
                art["frame"] = list(self.frame)
            d["artoolkit"] = art
        return d

    @classmethod
    def from_dict(cls, d: Any, *, source: str = "<dict>") -> CameraParams:
        """Build from the YAML/JSON form (see :meth:`to_dict`); FormatError names the key."""
        if not isinstance(d, Mapping):
            raise FormatError(
                f"{source!r}: expected a mapping at the top level, got {type(d).__name__}"
            )
        d = _normalise_opencv_storage(d)
        allowed = {"width", "height", "K", "dist", "artoolkit"}
        unknown = sorted(set(map(str, d)) - allowed)
        if unknown:
            raise FormatError(
                f"{source!r}: unknown key(s) {unknown!r} (allowed: {sorted(allowed)!r})"
            )
        for key in ("width", "height", "K"):
            if key not in d:
                raise FormatError(f"{source!r}: missing key {key!r}")
        w, h = d["width"], d["height"]
        for key, v in (("width", w), ("height", h)):
            if isinstance(v, bool) or not isinstance(v, int):
                raise FormatError(f"{source!r}: key {key!r} must be an integer, got {v!r}")
        K = _numeric_array(d["K"], source, "K")
        if K.size == 9:
            K = K.reshape(3, 3)
        if K.shape != (3, 3):
            raise FormatError(f"{source!r}: key 'K' must be 3x3, got shape {K.shape!r}")
        dist = _numeric_array(d.get("dist", [0.0] * 5), source, "dist").reshape(-1)
        if len(dist) == 4:
            dist = np.append(dist, 0.0)
        if len(dist) == 8 and np.all(dist[5:] == 0.0):
            dist = dist[:5]
        if len(dist) != 5:
            raise FormatError(
                f"{source!r}: key 'dist' must be [k1, k2, p1, p2, k3], got {len(dist)} values"
            )
        try:
            if "artoolkit" in d:
                art = d["artoolkit"]
                if not isinstance(art, Mapping) or set(art) - {"version", "factors", "frame"}:
                    raise FormatError(
                        f"{source!r}: key 'artoolkit' must be a mapping of version, factors"
                        f"[, frame], got {art!r}"
                    )
                if "version" not in art or "factors" not in art:
                    raise FormatError(f"{source!r}: key 'artoolkit' needs 'version' and 'factors'")
                fac = _numeric_array(art["factors"], source, "artoolkit.factors").reshape(-1)
                frame = _numeric_array(art.get("frame", _IDENTITY_FRAME), source, "artoolkit.frame")
                if frame.shape != (4,):
                    raise FormatError(f"{source!r}: key 'artoolkit.frame' must hold 4 numbers")
                version = art["version"]
                if isinstance(version, bool) or not isinstance(version, int):
                    raise FormatError(
                        f"{source!r}: key 'artoolkit.version' must be an integer 1..5, "
                        f"got {version!r}"
                    )
                model = DistortionModel.from_version(version)
                cam = cls(w, h, K, dist, model, tuple(fac), tuple(frame), source)  # type: ignore[arg-type]
                return cam
            return cls(w, h, K, dist, source=source)
        except ConfigError as exc:
            raise FormatError(str(exc) if source in str(exc) else f"{source!r}: {exc}") from None

    @classmethod
    def _from_text(cls, data: bytes, source: str, suffix: str) -> CameraParams:
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise FormatError(f"{source!r} is not UTF-8 text: {exc}") from None
        if suffix == ".json":
            obj = parse_json(text, source, what="camera file")
        else:
            obj = _load_yaml(text, source)
        return cls.from_dict(obj, source=source)

    def save(self, path: str | os.PathLike[str], *, version: int | None = None) -> Path:
        """Write atomically as ``.dat`` (v1 or v4, see :meth:`to_dat_bytes`), ``.yaml``/``.yml``
        or ``.json`` (chosen by the suffix). Returns the path."""
        p = Path(path)
        suffix = p.suffix.lower()
        if suffix in (".yaml", ".yml", ".json"):
            if version is not None:
                raise ConfigError(f"version={version!r} applies to .dat files, not {str(p)!r}")
            if suffix == ".json":
                return write_text_atomic(p, json.dumps(self.to_dict(), indent=2) + "\n")
            import yaml

            return write_text_atomic(p, yaml.safe_dump(self.to_dict(), sort_keys=False))
        return write_bytes_atomic(p, self.to_dat_bytes(version))


# ---------------------------------------------------------------------------------------------
# text-format helpers


def _numeric_array(v: Any, source: str, key: str) -> np.ndarray:
    try:
        obj = np.array(v, dtype=object)
        ok = obj.size > 0 and all(
            isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool)
            for x in obj.ravel()
        )
        arr = np.array(v, dtype=np.float64) if ok else None
    except (TypeError, ValueError):
        arr = None
    if arr is None:
        raise FormatError(f"{source!r}: key {key!r} must hold numbers, got {brief(v)}")
    if not np.all(np.isfinite(arr)):
        raise FormatError(f"{source!r}: key {key!r} holds non-finite values: {brief(v)}")
    return arr


def _normalise_opencv_storage(d: Mapping[str, Any]) -> Mapping[str, Any]:
    """Map cv2.FileStorage calibration keys onto {width, height, K, dist}."""
    names = {
        "image_width": "width",
        "image_height": "height",
        "camera_matrix": "K",
        "distortion_coefficients": "dist",
    }
    if not any(k in d for k in names):
        return d
    out: dict[str, Any] = {}
    for k, v in d.items():
        if k in names:
            out[names[k]] = v
        elif k in ("calibration_time", "nframes", "flags", "avg_reprojection_error"):
            continue
        else:
            out[k] = v
    return out


def _load_yaml(text: str, source: str) -> Any:
    """Camera YAML through the package's one reader, with OpenCV's ``!!opencv-matrix`` tag."""

    def opencv_matrix(m: dict[str, Any]) -> Any:
        try:
            return np.reshape(
                np.array(m["data"], dtype=np.float64), (int(m["rows"]), int(m["cols"]))
            )
        except (KeyError, TypeError, ValueError):
            raise FormatError(f"{source!r}: malformed !!opencv-matrix {brief(m)}") from None

    if text.startswith("%YAML:"):  # cv2.FileStorage's header, which PyYAML does not accept
        text = "\n" + text.split("\n", 1)[1] if "\n" in text else ""
    return parse_yaml(
        text,
        source,
        what="camera file",
        constructors={"tag:yaml.org,2002:opencv-matrix": opencv_matrix},
    )
