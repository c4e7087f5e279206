"""Lens distortion: the ARToolKit v1–v5 models, OpenCV's model, undistortion and fitting.

All functions work in pixels of the calibration's own grid and are vectorised over points.
**Ideal** pixels are where a pinhole camera puts a point, **observed** pixels where the real
lens puts it; "distort" maps ideal → observed. The factor layouts per version are in
:mod:`andar_py.camera.formats` (they are the ``camera_para.dat`` file order).
"""

from __future__ import annotations

import contextlib
import enum
import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .._io import brief
from ..errors import ConfigError, FormatError
from .constants import (
    DAT_SIZES,
    MAX_ABS_PARAM,
    MIN_DIST_SCALE,
    MIN_FOCAL_PX,
    UNDISTORT_MAX_ITERATIONS,
    UNDISTORT_TOL_PX,
)

__all__ = [
    "DistortionModel",
    "distort_artoolkit",
    "distort_opencv",
    "fit_opencv_dist",
    "undistort_newton",
    "undistort_radial",
    "validate_factors",
]

_JACOBIAN_STEP_PX = 1e-3  # px, central-difference step for the distortion Jacobian
_STEP_HALVINGS = 30  # line-search halvings per Newton step before a point counts as stuck

#: ``ideal (N, 2) px → observed (N, 2) px`` of one camera.
Distort = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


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
    def from_version(cls, version: Any) -> DistortionModel:
        """The ARToolKit model of ``camera_para.dat`` version ``version`` (an int 1..5)."""
        # int() would also take "1" or 1.5 (as v1) and raise TypeError for None or a list.
        if isinstance(version, (int, np.integer)) and not isinstance(version, bool):
            with contextlib.suppress(ValueError):
                return cls(f"artoolkit-v{int(version)}")
        raise ConfigError(
            f"unknown ARToolKit distortion version {brief(version)} (expected 1..5)",
            key="version",
            value=version,
        )


# ---------------------------------------------------------------------------------------------
# ideal → observed


def distort_artoolkit(
    version: int, f: Sequence[float], ix: np.ndarray, iy: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Port of arParamIdeal2Observ (paramDistortion.c) for versions 1–5, vectorised.

    Parameters
    ----------
    version : int
        1..5.
    f : sequence of float
        The factors in ``camera_para.dat`` order (:data:`DAT_SIZES` gives their count).
    ix, iy : (N,) float64
        Ideal pixels in the calibration's grid.

    Returns
    -------
    ox, oy : (N,) float64
        Observed pixels.
    """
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


def distort_opencv(
    K: np.ndarray, dist: np.ndarray, ix: np.ndarray, iy: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """OpenCV's 5-coefficient model (cv2.projectPoints) applied to ideal pixels.

    ``K`` (3, 3) float64 with ``K[2, 2] = 1``; ``dist`` (5,) ``[k1, k2, p1, p2, k3]``;
    ``ix, iy`` (N,) float64 ideal pixels. Returns the observed ``(ox, oy)``.
    """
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


def validate_factors(version: int, f: Sequence[float], where: str) -> None:
    """Refuse factors no real ``camera_para.dat`` of ``version`` holds (FormatError).

    A wrong count is a ConfigError (the caller's mistake); non-finite, huge (beyond
    ``MAX_ABS_PARAM``) or vanishing scales and focal lengths are FormatErrors (a corrupt file).
    """
    n = DAT_SIZES[version][1]
    if len(f) != n:
        raise ConfigError(
            f"{where}: distortion v{version} needs {n} factors, got {len(f)}", key="factors"
        )
    if not all(math.isfinite(v) for v in f):
        raise FormatError(
            f"{where}: non-finite distortion factor in {brief(list(f))}", key="factors", value=f
        )
    big = [v for v in f if abs(v) > MAX_ABS_PARAM]
    if big:
        raise FormatError(
            f"{where}: implausible distortion factor {brief(big[0])} (|value| > {MAX_ABS_PARAM:g})",
            key="factors",
            value=big[0],
        )
    if version in (1, 2, 3):
        scale = f[3] if version == 1 else f[2]
        if not scale >= MIN_DIST_SCALE:
            raise FormatError(
                f"{where}: distortion scale s must be >= {MIN_DIST_SCALE:g}, got {brief(scale)}",
                key="factors",
                value=scale,
            )
        if version == 3 and not f[3] >= MIN_DIST_SCALE:
            raise FormatError(
                f"{where}: distortion aspect ar must be >= {MIN_DIST_SCALE:g}, got {brief(f[3])}",
                key="factors",
                value=f[3],
            )
    else:
        fx, fy, s = f[-5], f[-4], f[-1]
        if not (fx >= MIN_FOCAL_PX and fy >= MIN_FOCAL_PX and s >= MIN_DIST_SCALE):
            raise FormatError(
                f"{where}: distortion fx, fy must be >= {MIN_FOCAL_PX:g} px and s >= "
                f"{MIN_DIST_SCALE:g}, got {brief(fx)}, {brief(fy)}, {brief(s)}",
                key="factors",
                value=(fx, fy, s),
            )


# ---------------------------------------------------------------------------------------------
# observed → ideal


def _residual(distort: Distort, i: np.ndarray, o: np.ndarray) -> np.ndarray:
    ox, oy = distort(i[:, 0], i[:, 1])
    return np.stack([ox, oy], axis=1) - o


def undistort_radial(
    version: int,
    f: Sequence[float],
    frame: tuple[float, float, float, float],
    o: np.ndarray,
    distort: Distort,
) -> np.ndarray:
    """Observed → ideal for the radial v1–v3 models: solve for the radius alone.

    In the scaled ideal radius r the model is ``ro = r·(1 - p1·r² - p2·r⁴)``; Newton from
    ``r = ro`` (as ARToolKit's arParamObserv2Ideal does) converges monotonically for these
    models while the derivative stays positive. Points that do not converge to the
    tolerance (beyond the model's fold) go to :func:`undistort_newton`.

    Parameters
    ----------
    version : {1, 2, 3}
    f : sequence of float
        The factors in file order.
    frame : (ax, bx, ay, by)
        The camera's pixel map into the factors' grid (:attr:`CameraParams.frame`).
    o : (N, 2) float64
        Observed pixels of the camera.
    distort : callable
        The camera's ideal → observed map (the residual of the fallback solver).

    Returns
    -------
    (N, 2) float64
        Ideal pixels.
    """
    if version == 1:
        x0, y0, p1, s = f[0], f[1], f[2] / 1e8, f[3]
        p2, ar = 0.0, 1.0
    elif version == 2:
        x0, y0, s, p1, p2 = f[0], f[1], f[2], f[3] / 1e8, f[4] / 1e13
        ar = 1.0
    else:
        x0, y0, s, ar, p1, p2 = f[0], f[1], f[2], f[3], f[4] / 1e8, f[5] / 1e13
    ax, bx, ay, by = frame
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
        res = _residual(distort, ideal, o)
        bad = ~(np.hypot(res[:, 0], res[:, 1]) <= UNDISTORT_TOL_PX)
    if np.any(bad):
        ideal[bad] = undistort_newton(o[bad], distort)
    return ideal


def _newton_step(distort: Distort, x: np.ndarray, ra: np.ndarray, tgt: np.ndarray) -> np.ndarray:
    """The Newton step ``J⁻¹·(-r)`` per point, (n, 2); zero where it is not finite."""
    h = _JACOBIAN_STEP_PX
    offsets = np.array([[h, 0.0], [-h, 0.0], [0.0, h], [0.0, -h]])
    n = len(x)
    # Central differences, all four probes in one evaluation.
    probes = (x[None, :, :] + offsets[:, None, :]).reshape(-1, 2)
    rp = _residual(distort, probes, np.tile(tgt, (4, 1))).reshape(4, n, 2)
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
    return step


def undistort_newton(o: np.ndarray, distort: Distort) -> np.ndarray:
    """Observed → ideal for any model by damped Newton iteration in pixel space.

    Starts at ``i = o`` and iterates until the re-distorted point is within
    :data:`UNDISTORT_TOL_PX` or :data:`UNDISTORT_MAX_ITERATIONS` steps (Jacobian by central
    differences). Each accepted step must not increase the residual (steps are halved until it
    does not), and the best point seen is returned, so the answer is never worse than the start
    and never NaN; where the model folds over, it is the point of least residual.

    Parameters
    ----------
    o : (N, 2) float64
        Observed pixels.
    distort : callable
        The camera's ideal → observed map.

    Returns
    -------
    (N, 2) float64
        Ideal pixels.
    """
    # Overflow, NaN and underflow in probes far from the answer are expected; the line search
    # only ever accepts a finite residual smaller than the current one.
    with np.errstate(all="ignore"):
        best = o.copy()
        r = _residual(distort, best, o)
        err = np.hypot(r[:, 0], r[:, 1])
        active = np.flatnonzero(err > UNDISTORT_TOL_PX)
        for _ in range(UNDISTORT_MAX_ITERATIONS):
            if active.size == 0:
                break
            x = best[active]
            ra = r[active]
            tgt = o[active]
            step = _newton_step(distort, x, ra, tgt)
            cur_err = err[active]
            new = x.copy()
            new_r = ra.copy()
            new_err = cur_err.copy()
            pending = np.ones(len(active), dtype=bool)
            t = 1.0
            for _halving in range(_STEP_HALVINGS):
                cand = x[pending] + t * step[pending]
                rc = _residual(distort, cand, tgt[pending])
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


# ---------------------------------------------------------------------------------------------
# fitting


def fit_opencv_dist(
    K: np.ndarray, ideal: np.ndarray, distort: Distort, where: str, what: str
) -> np.ndarray:
    """Least-squares OpenCV ``[k1, k2, p1, p2, k3]`` (with intrinsics ``K``) for a native model.

    Parameters
    ----------
    K : (3, 3) float64
        The camera's intrinsics (``K[2, 2] = 1``).
    ideal : (N, 2) float64
        The ideal pixels the fit is taken over (a grid across the image).
    distort : callable
        The native ideal → observed map.
    where, what : str
        The camera and its model's factors ("the artoolkit-v1 distortion factors [...]"), for
        the error message.

    Returns
    -------
    (5,) float64

    Raises
    ------
    ConfigError
        If the model gives non-finite or implausible (beyond ``MAX_ABS_PARAM``) coefficients.
    """
    coef = None
    with np.errstate(all="ignore"):
        ox, oy = distort(ideal[:, 0], ideal[:, 1])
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
        if np.all(np.isfinite(A)) and np.all(np.isfinite(b)):
            with contextlib.suppress(np.linalg.LinAlgError):
                coef, *_ = np.linalg.lstsq(A, b, rcond=None)
    if coef is None or not np.all(np.isfinite(coef)) or np.any(np.abs(coef) > MAX_ABS_PARAM):
        raise ConfigError(
            f"{where}: the {what} give non-finite or implausible projections over the image",
            key="factors",
        )
    return coef
