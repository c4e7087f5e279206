"""CameraParams: image size, pinhole intrinsics, lens distortion, resizing and GL projection.

Conventions
-----------
- **Image**: origin top-left, x right, y down, pixel *centres* at integer coordinates (OpenCV).
- **Camera frame**: x right, y down, z forward, millimetres (ARToolKit and OpenCV agree).
- **Ideal** pixels are where a pinhole camera with matrix ``K`` puts a point; **observed** pixels
  are where the real (distorted) lens puts it. ``K @ [X/Z, Y/Z, 1]`` is ideal; :meth:`project`
  returns observed pixels; :meth:`observed_to_ideal` is the undistortion every pose estimator
  needs first (ARToolKit fits poses in ideal space, ``AR_FITTING_TO_IDEAL``).

The distortion models themselves are in :mod:`andar_py.camera.distortion`, the file formats in
:mod:`andar_py.camera.formats`; this module holds the value object and its geometry.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import limits
from .._io import brief
from ..errors import ConfigError, FormatError
from ._checks import as_image_points, as_points, check_size, float_array
from .constants import (
    FAR_MM,
    IDENTITY_FRAME,
    MAX_ABS_PARAM,
    MIN_FOCAL_PX,
    MIN_MAT_SCALE,
    NEAR_MM,
)
from .distortion import (
    DistortionModel,
    distort_artoolkit,
    distort_opencv,
    fit_opencv_dist,
    undistort_newton,
    undistort_radial,
    validate_factors,
)

__all__ = ["CameraParams"]

_FIT_GRID = (21, 16)  # samples across × down the image for the OpenCV approximation fit


def _check_source(source: Any) -> None:
    if source is not None and not isinstance(source, str):
        raise ConfigError(
            f"source must be a file name (str) or None, got {type(source).__name__}",
            key="source",
        )


def _finite_number(value: Any) -> float | None:
    """``float(value)`` when it is a finite real number (not a bool or a string), else None."""
    if isinstance(value, (bool, str, bytes)):
        return None
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        return None
    return v if math.isfinite(v) else None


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
    frame: tuple[float, float, float, float] = IDENTITY_FRAME
    source: str | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        _check_source(self.source)
        where = repr(self.source) if self.source else "CameraParams"
        w, h = check_size(self.width, self.height, where, ConfigError)
        K = float_array(self.K, f"{where}: K")
        if K.shape != (3, 3):
            raise ConfigError(
                f"{where}: K must have shape (3, 3), got {np.shape(K)!r}", key="K", value=self.K
            )
        if not np.all(np.isfinite(K)):
            raise ConfigError(f"{where}: K contains non-finite values: {brief(K)}", key="K")
        if K[2, 2] == 0.0 or K[1, 0] != 0.0 or K[2, 0] != 0.0 or K[2, 1] != 0.0:
            raise ConfigError(
                f"{where}: K must be upper triangular with K[2][2] != 0, got {brief(K)}",
                key="K",
                value=K,
            )
        with np.errstate(all="ignore"):
            K = K / K[2, 2]
        if not np.all(np.isfinite(K)) or np.any(np.abs(K) > MAX_ABS_PARAM):
            raise ConfigError(
                f"{where}: implausible K {brief(K)} (|value| > {MAX_ABS_PARAM:g} after "
                "normalising K[2][2] to 1)",
                key="K",
                value=K,
            )
        if not (K[0, 0] >= MIN_FOCAL_PX and K[1, 1] >= MIN_FOCAL_PX):
            raise ConfigError(
                f"{where}: focal lengths must be >= {MIN_FOCAL_PX:g} px, "
                f"got {brief(K[0, 0])}, {brief(K[1, 1])}",
                key="K",
                value=K,
            )
        dist = float_array(self.dist, f"{where}: dist").reshape(-1).copy()
        if dist.shape == (4,):
            dist = np.append(dist, 0.0)
        if dist.shape != (5,):
            raise ConfigError(
                f"{where}: dist must be [k1, k2, p1, p2] or [k1, k2, p1, p2, k3], "
                f"got {len(dist)} values",
                key="dist",
            )
        if not np.all(np.isfinite(dist)):
            raise ConfigError(
                f"{where}: dist contains non-finite values: {brief(dist)}", key="dist"
            )
        if np.any(np.abs(dist) > MAX_ABS_PARAM):
            raise ConfigError(f"{where}: implausible dist {brief(dist)}", key="dist", value=dist)
        try:
            model = DistortionModel(self.model)
        except (ValueError, TypeError):
            raise ConfigError(
                f"{where}: unknown distortion model {brief(self.model)} "
                f"(expected one of {[m.value for m in DistortionModel]!r})",
                key="model",
                value=self.model,
            ) from None
        factors = tuple(float_array(self.factors, f"{where}: factors").reshape(-1).tolist())
        version = model.artoolkit_version
        if version is None:
            if factors:
                raise ConfigError(
                    f"{where}: OPENCV model takes no ARToolKit factors", key="factors"
                )
        else:
            validate_factors(version, factors, where)
        frame = tuple(float_array(self.frame, f"{where}: frame").reshape(-1).tolist())
        if (
            len(frame) != 4
            or not all(math.isfinite(v) for v in frame)
            or not (frame[0] > 0 and frame[2] > 0)
        ):
            raise ConfigError(
                f"{where}: frame must be 4 finite values with ax, ay > 0: {brief(frame)}",
                key="frame",
                value=frame,
            )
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
        frame: tuple[float, float, float, float] = IDENTITY_FRAME,
        source: str | None = None,
    ) -> CameraParams:
        """Build a camera from ARToolKit's ``mat`` ((3, 4) or (3, 3)) and distortion factors.

        ``dist`` is fitted to the native model (see the class docstring).
        """
        _check_source(source)
        where = repr(source) if source else "CameraParams.from_artoolkit"
        m = float_array(mat, f"{where}: mat")
        if m.shape == (3, 4):
            if np.any(m[:, 3] != 0.0):
                raise FormatError(
                    f"{where}: mat must be K [I|0] (4th column zero), got {brief(m)}", key="mat"
                )
            m = m[:, :3]
        if m.shape != (3, 3):
            raise ConfigError(
                f"{where}: mat must have shape (3, 4) or (3, 3), got {m.shape!r}", key="mat"
            )
        if not np.all(np.isfinite(m)):
            raise FormatError(f"{where}: non-finite value in mat {brief(m)}", key="mat")
        model = DistortionModel.from_version(version)
        fac = tuple(float_array(factors, f"{where}: factors").reshape(-1).tolist())
        validate_factors(int(version), fac, where)
        if m[1, 0] != 0.0 or m[2, 0] != 0.0 or m[2, 1] != 0.0:
            raise FormatError(
                f"{where}: mat is not an upper-triangular K [I|0]: {brief(m)}", key="mat"
            )
        # mat is homogeneous (ARToolKit files hold 1.0 here); a vanishing scale would overflow
        # every division by it, so it is rejected rather than divided by.
        if not abs(m[2, 2]) >= MIN_MAT_SCALE:
            raise FormatError(
                f"{where}: mat[2][2] must be a non-zero scale (|s| >= {MIN_MAT_SCALE:g}), "
                f"got {brief(m[2, 2])}",
                key="mat",
            )
        if not (m[0, 0] / m[2, 2] > 0.0 and m[1, 1] / m[2, 2] > 0.0):
            raise FormatError(f"{where}: focal lengths in mat must be > 0: {brief(m)}", key="mat")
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
        w, h = check_size(width, height, "from_fov", ConfigError)
        fovs = [("hfov_deg", hfov_deg)] + ([("vfov_deg", vfov_deg)] if vfov_deg is not None else [])
        for name, v in fovs:
            deg = _finite_number(v)
            if deg is None or not 0.0 < deg < 180.0:
                raise ConfigError(
                    f"from_fov: {name} must be in (0, 180) degrees, got {brief(v)}",
                    key=name,
                    value=v,
                )
        fx = (w / 2.0) / math.tan(math.radians(float(hfov_deg)) / 2.0)
        fy = fx if vfov_deg is None else (h / 2.0) / math.tan(math.radians(float(vfov_deg)) / 2.0)
        K = np.array([[fx, 0.0, (w - 1) / 2.0], [0.0, fy, (h - 1) / 2.0], [0.0, 0.0, 1.0]])
        return cls(w, h, K, np.zeros(5))

    # ----------------------------------------------------------------------------- mappings
    def _native_distort(self, ix: np.ndarray, iy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        version = self.model.artoolkit_version
        if version is None:
            return distort_opencv(self.K, self.dist, ix, iy)
        ax, bx, ay, by = self.frame
        ox, oy = distort_artoolkit(version, self.factors, ax * ix + bx, ay * iy + by)
        return (ox - bx) / ax, (oy - by) / ay

    def ideal_to_observed(self, pts: Any) -> np.ndarray:
        """Distort: ideal pinhole pixels → observed pixels.

        Port of arParamIdeal2Observ (paramDistortion.c) for ARToolKit models.

        Parameters
        ----------
        pts : (N, 2) float64
            Ideal pixel coordinates (x right, y down, pixel centres at integers), each within
            :data:`andar_py.limits.MAX_POINT_PX` (as :meth:`observed_to_ideal` requires too).

        Returns
        -------
        (N, 2) float64
            Observed pixel coordinates, finite.

        Raises
        ------
        ConfigError
            A point that is not finite or lies beyond ``MAX_POINT_PX``, or one where the lens
            model has no finite value (a pole of the v5 rational model); the message names it.
        """
        p = as_image_points(pts, "ideal_to_observed: pts")
        if not self.has_distortion:
            return p.copy()
        with np.errstate(all="ignore"):  # checked below: a non-finite result is refused
            ox, oy = self._native_distort(p[:, 0], p[:, 1])
        out = np.stack([ox, oy], axis=1)
        bad = np.flatnonzero(~np.all(np.isfinite(out), axis=1))
        if bad.size:
            i = int(bad[0])
            raise ConfigError(
                f"ideal_to_observed: pts: the {self.model.value} lens model has no finite value "
                f"at point {i} = {brief(p[i])}",
                key="pts",
                value=p[i],
            )
        return out

    def observed_to_ideal(self, pts: Any) -> np.ndarray:
        """Undistort: observed pixels → ideal pinhole pixels.

        Solves ``ideal_to_observed(i) = o`` for each point by damped Newton iteration in pixel
        space (:func:`~andar_py.camera.distortion.undistort_newton`; the radial v1–v3 models
        solve for the radius alone first), until the re-distorted point is within
        :data:`~andar_py.camera.UNDISTORT_TOL_PX` or
        :data:`~andar_py.camera.UNDISTORT_MAX_ITERATIONS` steps. The best point seen is
        returned, so the answer is never worse than the start and never NaN. Where the model
        folds over (an observed point no ideal point maps to, far outside a real image), the
        result is the point of least residual. ARToolKit's arParamObserv2Ideal runs a fixed 3
        (v1–v3) or 5 (v4, v5) iterations instead.

        Parameters
        ----------
        pts : (N, 2) float64
            Observed pixel coordinates, each within :data:`andar_py.limits.MAX_POINT_PX`.

        Returns
        -------
        (N, 2) float64
            Ideal pixel coordinates.

        Raises
        ------
        ConfigError
            A point that is not finite or lies beyond ``MAX_POINT_PX`` (as
            :meth:`ideal_to_observed`).
        """
        o = as_image_points(pts, "observed_to_ideal: pts")
        if not self.has_distortion or len(o) == 0:
            return o.copy()
        version = self.model.artoolkit_version
        if version in (1, 2, 3):
            return undistort_radial(version, self.factors, self.frame, o, self._native_distort)
        return undistort_newton(o, self._native_distort)

    undistort_points = observed_to_ideal
    distort_points = ideal_to_observed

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
        X = as_points(points_cam, "project: points_cam", dim=3)
        z = X[:, 2]
        bad = np.flatnonzero(~(z > 0.0))
        if bad.size:
            raise ConfigError(
                f"project: points must lie in front of the camera (z > 0); point {int(bad[0])} "
                f"has z={brief(z[bad[0]])}",
                key="points_cam",
                value=X[bad[0]],
            )
        return self.ideal_to_observed(self.project_ideal(X))

    def project_ideal(self, points_cam: Any) -> np.ndarray:
        """Pinhole projection ``K @ X / Z`` without distortion; (N, 3) mm → (N, 2) ideal px."""
        X = as_points(points_cam, "project_ideal: points_cam", dim=3)
        z = X[:, 2]
        if not np.all(z > 0.0):
            raise ConfigError(
                "project_ideal: points must lie in front of the camera (z > 0)", key="points_cam"
            )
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
            Clip distances in mm, ``0 < near < far <=``
            :data:`andar_py.limits.MAX_CLIP_MM`.

        Returns
        -------
        (4, 4) float64
            Row-major (transpose / :func:`andar_py.geometry.gl_column_major` for GL).
        """
        for name, v in (("near", near), ("far", far)):
            if _finite_number(v) is None:
                raise ConfigError(
                    f"gl_projection: {name} must be a finite number, got {brief(v)}",
                    key=name,
                    value=v,
                )
            if abs(float(v)) > limits.MAX_CLIP_MM:
                raise ConfigError(
                    f"gl_projection: {name} must be at most {limits.MAX_CLIP_MM:g} mm "
                    f"(andar_py.limits.MAX_CLIP_MM), got {brief(v)}",
                    key=name,
                    value=v,
                )
        if not isinstance(viewport_exact, (bool, np.bool_)):
            raise ConfigError(
                f"gl_projection: viewport_exact must be True or False, got {brief(viewport_exact)}",
                key="viewport_exact",
            )
        n, f = float(near), float(far)
        if not n > 0.0:
            raise ConfigError(
                f"gl_projection: near must be > 0 mm, got {brief(near)}", key="near", value=near
            )
        if not f > n:
            raise ConfigError(
                f"gl_projection: far ({brief(far)}) must be > near ({brief(near)})",
                key="far",
                value=far,
            )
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
        identity = frame == IDENTITY_FRAME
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
        w, h = check_size(width, height, "resized", ConfigError)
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
        w, h = check_size(width, height, "artoolkit_resized", ConfigError)
        k = w / self.width
        return self._with_pixel_map(w, h, k, 0.0, k, 0.0)

    # ----------------------------------------------------------------------------- fitting
    def _fit_grid(self) -> np.ndarray:
        """(336, 2) float64 ideal pixels on a 21 × 16 grid spanning the image (edge centres)."""
        gx = np.linspace(0.0, self.width - 1.0, _FIT_GRID[0])
        gy = np.linspace(0.0, self.height - 1.0, _FIT_GRID[1])
        X, Y = np.meshgrid(gx, gy)
        return np.stack([X.ravel(), Y.ravel()], axis=1)

    def _fit_opencv_dist(self) -> np.ndarray:
        """Least-squares OpenCV [k1, k2, p1, p2, k3] (with this K) for the native model."""
        where = repr(self.source) if self.source else "CameraParams"
        what = f"{self.model.value} distortion factors {brief(list(self.factors))}"
        return fit_opencv_dist(self.K, self._fit_grid(), self._native_distort, where, what)

    # ----------------------------------------------------------------------------- files
    @classmethod
    def load(cls, path: str | bytes | os.PathLike[str]) -> CameraParams:
        """Load a ``camera_para.dat`` (v1–v5 by length), ``.yaml`` / ``.yml`` or ``.json`` file.

        See :mod:`andar_py.camera.formats` for the layouts.

        Raises
        ------
        FormatError
            The file is missing, too large (``andar_py.limits.MAX_CONFIG_FILE_BYTES``),
            truncated, of a length no version has, holds non-finite or impossible values, has
            unknown / missing / duplicate keys, or ``path`` is not a path; the message names
            the file.
        """
        from . import formats

        return formats.load(path)

    @classmethod
    def from_dat_bytes(cls, data: bytes, *, source: str = "<bytes>") -> CameraParams:
        """Parse the bytes of a ``camera_para.dat`` (see :mod:`andar_py.camera.formats`)."""
        from . import formats

        return formats.from_dat_bytes(data, source=source)

    def to_dat_bytes(self, version: int | None = None) -> bytes:
        """Serialise as ``camera_para.dat`` v1 or v4 (default: v1 for v1 models, else v4).

        Exact for a camera whose model is that version (or OPENCV with k3 = 0 written as v4);
        other models are converted by a least-squares fit.
        """
        from . import formats

        return formats.to_dat_bytes(self, version)

    def to_dict(self) -> dict[str, Any]:
        """The YAML/JSON form: ``{width, height, K, dist[, artoolkit]}``, plain Python types."""
        from . import formats

        return formats.to_dict(self)

    @classmethod
    def from_dict(cls, d: Any, *, source: str = "<dict>") -> CameraParams:
        """Build from the YAML/JSON form (see :meth:`to_dict`); FormatError names the key."""
        from . import formats

        return formats.from_dict(d, source=source)

    def save(self, path: str | os.PathLike[str], *, version: int | None = None) -> Path:
        """Write atomically as ``.dat`` (v1 or v4, see :meth:`to_dat_bytes`), ``.yaml``/``.yml``
        or ``.json`` (chosen by the suffix). Returns the path."""
        from . import formats

        return formats.save(self, path, version=version)
