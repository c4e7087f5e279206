"""Square-marker pose estimation: ARToolKit's ``arGetTransMat``, IPPE-square, IPPE + LM.

Conventions
-----------
- ``corners``: (4, 2) **observed** (distorted) image pixels, top-left origin, y down, pixel
  centres at integers, in ARToolKit order TL, TR, BR, BL as printed on the marker. They are
  undistorted through the camera (:meth:`CameraParams.observed_to_ideal`) first; every solver
  works on ideal pixels (ARToolKit's ``AR_FITTING_TO_IDEAL``).
- Marker frame: origin at the square's centre, x right, y up, z toward the viewer, mm. Corner
  i is the marker point ``(-s/2, +s/2, 0), (+s/2, +s/2, 0), (+s/2, -s/2, 0), (-s/2, -s/2, 0)``.
- Camera frame: x right, y down, z forward. ``rotation`` and ``translation`` map marker →
  camera (the 3×4 of ``arGetTransMat``): ``X_cam = R @ X_marker + t``.

Methods (:data:`ESTIMATORS`)
----------------------------
``artoolkit``
    Port of ARToolKit 2.72's ``arGetTransMat`` (lib/SRC/AR/arGetTransMat.c and friends):
    initial rotation from the vanishing points of opposite edges (``arGetInitRot``,
    ``check_dir``, ``check_rotation``), then up to ``AR_GET_TRANS_MAT_MAX_LOOP_COUNT`` rounds of
    ``arGetTransMat3``/``arGetTransMatSub`` (linear translation, then ``arModifyMatrix``:
    coordinate descent over the ``arGetAngle``/``arGetRot`` Euler angles, 10° steps halved).
    With ``previous`` it follows ``arGetTransMatCont``.
``ippe``
    Infinitesimal Plane-based Pose Estimation (Collins & Bartoli, IJCV 2014) for the square:
    the homography's first-order expansion at the marker centre gives both physically valid
    rotations in closed form; the one with the lower reprojection error wins, and with
    ``previous`` the one that agrees with the previous rotation (the frontal "pose flip").
``ippe+lm``
    IPPE, then Levenberg–Marquardt on the ideal-pixel reprojection error (both branches,
    and from ``previous`` as well in continuous mode). The default. For speed both steps run
    in OpenCV (``solvePnPGeneric(SOLVEPNP_IPPE_SQUARE)``, ``solvePnPRefineLM``); this module's
    numpy IPPE and LM are the tested references they are checked against, and take over where
    OpenCV declines or returns a worse fit.

No result is ever NaN or infinite: degenerate input (collinear or mirrored corners, a marker
seen exactly edge-on, points behind the camera) raises :class:`~andar_py.errors.TrackingError`.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._io import brief
from ..camera import CameraParams, _float_array
from ..errors import AndarError, ConfigError, TrackingError
from ._pose_artoolkit import _solve_artoolkit
from ._posemath import (
    _ideal_error,
    _orthonormalize,
    _rms,
    _rodrigues,
    _skew,
    _translation_lsq,
    rotation_angle_deg,
)

__all__ = [
    "DEFAULT_ESTIMATOR",
    "ESTIMATORS",
    "PoseEstimate",
    "PoseMethod",
    "estimate_pose",
    "marker_points",
    "rotation_angle_deg",
]


class PoseMethod(str, enum.Enum):
    """The pose estimators, by the name the CLI and :class:`Tracker` take."""

    ARTOOLKIT = "artoolkit"
    IPPE = "ippe"
    IPPE_LM = "ippe+lm"


ESTIMATORS: tuple[str, ...] = tuple(m.value for m in PoseMethod)
DEFAULT_ESTIMATOR = PoseMethod.IPPE_LM.value  # meets the accuracy targets in benchmarks/

# Levenberg–Marquardt
LM_MAX_ITERATIONS = 30
LM_TOL_PX = 1e-8  # stop when the RMS error improves by less than this (px)
# Ambiguity: a candidate that agrees with the previous pose may cost at most this much more
# reprojection error than the best one, max(AMBIGUITY_SLACK_PX, AMBIGUITY_RATIO × best).
AMBIGUITY_SLACK_PX = 1.0  # px RMS
AMBIGUITY_RATIO = 1.0
# A branch whose IPPE error exceeds SKIP_REFINE_RATIO × the best + SKIP_REFINE_SLACK_PX cannot
# win after refinement (solve_ideal's refine_all=False skips refining it).
SKIP_REFINE_RATIO = 1.5
SKIP_REFINE_SLACK_PX = 0.25  # px RMS
# Degeneracy guards
MIN_TRIANGLE_AREA_PX2 = 1e-6  # px², each corner's triangle (its two neighbours)
MIN_TRIANGLE_AREA_RATIO = 1e-7  # × squared perimeter of the quad


def marker_points(size_mm: float) -> np.ndarray:
    """(4, 3) float64 marker-frame corners TL, TR, BR, BL of a square ``size_mm`` wide."""
    h = float(size_mm) / 2.0
    return np.array([[-h, h, 0.0], [h, h, 0.0], [h, -h, 0.0], [-h, -h, 0.0]])


@dataclass(frozen=True, eq=False)
class PoseEstimate:
    """A marker → camera pose.

    Parameters
    ----------
    rotation : (3, 3) float64
        Marker → camera rotation (orthonormal, det +1).
    translation : (3,) float64
        Marker centre in the camera frame, mm.
    error_px : float
        RMS distance in observed pixels between the input corners and the marker corners
        projected (with distortion) under this pose.
    alternative : PoseEstimate or None
        The other branch of the planar ambiguity (IPPE methods), else None.
    method : str
        The estimator that produced it.
    """

    rotation: np.ndarray
    translation: np.ndarray
    error_px: float
    alternative: PoseEstimate | None = None
    method: str = DEFAULT_ESTIMATOR

    def __post_init__(self) -> None:
        R = np.array(self.rotation, dtype=np.float64)
        t = np.array(self.translation, dtype=np.float64).reshape(-1)
        R.setflags(write=False)
        t.setflags(write=False)
        object.__setattr__(self, "rotation", R)
        object.__setattr__(self, "translation", t)
        object.__setattr__(self, "error_px", float(self.error_px))

    @property
    def matrix(self) -> np.ndarray:
        """(3, 4) float64 ``[R | t]``, ARToolKit's ``conv``."""
        return np.concatenate([self.rotation, self.translation[:, None]], axis=1)


# ---------------------------------------------------------------------------------------------
# IPPE


def _homography_dlt(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """Homography with ``dst ~ H @ [src, 1]`` from 4+ correspondences (DLT, SVD)."""
    n = len(src)
    A = np.zeros((2 * n, 9))
    X, Y = src[:, 0], src[:, 1]
    x, y = dst[:, 0], dst[:, 1]
    A[0::2, 0], A[0::2, 1], A[0::2, 2] = X, Y, 1.0
    A[0::2, 6], A[0::2, 7], A[0::2, 8] = -x * X, -x * Y, -x
    A[1::2, 3], A[1::2, 4], A[1::2, 5] = X, Y, 1.0
    A[1::2, 6], A[1::2, 7], A[1::2, 8] = -y * X, -y * Y, -y
    _, sv, Vt = np.linalg.svd(A)
    if sv[7] <= sv[0] * 1e-12:
        raise TrackingError("corner homography is degenerate (collinear corners)")
    return Vt[-1].reshape(3, 3)


def _ippe_rotations(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two IPPE rotations from a model-plane → normalised-image homography.

    Collins & Bartoli, "Infinitesimal Plane-Based Pose Estimation", IJCV 109(3), 2014, §4:
    at the model origin the homography's image point ``v = (p, q)`` and Jacobian ``J`` fix the
    rotation up to the sign of its third row's first two entries.
    """
    if abs(H[2, 2]) < 1e-300:
        raise TrackingError("the marker centre projects to infinity")
    p, q = H[0, 2] / H[2, 2], H[1, 2] / H[2, 2]
    J = (
        np.array(
            [
                [H[0, 0] - H[2, 0] * p, H[0, 1] - H[2, 1] * p],
                [H[1, 0] - H[2, 0] * q, H[1, 1] - H[2, 1] * q],
            ]
        )
        / H[2, 2]
    )
    # Rv turns the optical axis onto the ray through v (Rodrigues about z × v).
    s = math.hypot(p, q)
    nt = math.sqrt(p * p + q * q + 1.0)
    if s < 1e-15:
        Rv = np.eye(3)
    else:
        k = np.array([-q / s, p / s, 0.0])
        Kx = _skew(k)
        Rv = np.eye(3) + (s / nt) * Kx + (1.0 - 1.0 / nt) * (Kx @ Kx)
    B = np.array([[1.0, 0.0, -p], [0.0, 1.0, -q]]) @ Rv[:, :2]
    detB = float(np.linalg.det(B))
    if abs(detB) < 1e-300:
        raise TrackingError("IPPE: singular back-projection at the marker centre")
    A = np.linalg.solve(B, J)
    a, b, c, d = A.ravel()
    tr = a * a + b * b + c * c + d * d
    disc = math.sqrt(max(0.0, (a * a + b * b - c * c - d * d) ** 2 + 4.0 * (a * c + b * d) ** 2))
    gamma = math.sqrt(max(0.0, 0.5 * (tr + disc)))
    if not gamma > 0.0 or not math.isfinite(gamma):
        raise TrackingError("IPPE: the marker has no extent in the image")
    Rt = A / gamma
    h = np.eye(2) - Rt.T @ Rt
    b0 = math.sqrt(max(0.0, float(h[0, 0])))
    b1 = math.sqrt(max(0.0, float(h[1, 1])))
    if h[0, 1] < 0.0:
        b1 = -b1
    out = []
    for sign in (1.0, -1.0):
        c0 = np.array([Rt[0, 0], Rt[1, 0], sign * b0])
        c1 = np.array([Rt[0, 1], Rt[1, 1], sign * b1])
        # Orthonormal by construction; Gram-Schmidt only mops up rounding.
        c0 = c0 / np.linalg.norm(c0)
        c1 = c1 - (c0 @ c1) * c0
        c1 = c1 / np.linalg.norm(c1)
        out.append(Rv @ np.stack([c0, c1, np.cross(c0, c1)], axis=1))
    return out[0], out[1]


def _solve_ippe(
    K: np.ndarray, X: np.ndarray, u: np.ndarray, size_mm: float
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Both IPPE poses. The homography is computed for the canonical square (±1) for
    conditioning; scaling the model by s/2 scales the translation by s/2, rotation unchanged."""
    Kinv = np.linalg.inv(K)
    xn = (np.concatenate([u, np.ones((4, 1))], axis=1) @ Kinv.T)[:, :2]
    canon = X[:, :2] / (size_mm / 2.0)
    H = _homography_dlt(canon, xn)
    cands = []
    for R in _ippe_rotations(H):
        t = _translation_lsq(K, R, X, u)
        cands.append((R, t))
    return cands


# ---------------------------------------------------------------------------------------------
# Levenberg–Marquardt


def _lm_refine(
    K: np.ndarray, R: np.ndarray, t: np.ndarray, X: np.ndarray, u: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Levenberg–Marquardt on the ideal-pixel reprojection error, rotation updated on the left
    (``R ← exp([δ]×) R``). Steps that do not lower the error are rejected (λ grows), so the
    error never increases and the start is returned if nothing better is found."""
    fx, sk, cx = K[0]
    fy, cy = K[1, 1], K[1, 2]
    n = len(X)

    def residual(Rm: np.ndarray, tv: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        RX = X @ Rm.T
        P = RX + tv
        z = P[:, 2]
        if not np.all(z > 1e-9):
            return None
        x, y = P[:, 0] / z, P[:, 1] / z
        r = np.empty(2 * n)
        r[0::2] = fx * x + sk * y + cx - u[:, 0]
        r[1::2] = fy * y + cy - u[:, 1]
        return (r, RX) if np.all(np.isfinite(r)) else None

    first = residual(R, t)
    if first is None:
        return R, t
    r, RX = first
    cost = float(r @ r)
    lam = 1e-6  # starts near Gauss-Newton: IPPE's start is close to the minimum
    Jp = np.zeros((2 * n, 3))  # d(pixel)/d(P), rows x0, y0, x1, y1, ...
    for _ in range(LM_MAX_ITERATIONS):
        P = RX + t
        z = P[:, 2]
        Jp[0::2, 0] = fx / z
        Jp[0::2, 1] = sk / z
        Jp[0::2, 2] = -(fx * P[:, 0] + sk * P[:, 1]) / z**2
        Jp[1::2, 1] = fy / z
        Jp[1::2, 2] = -fy * P[:, 1] / z**2
        # d(exp([δ]×) R X)/dδ = -[RX]×, and a row a: a·(-[w]×) = w × a.
        w = np.repeat(RX, 2, axis=0)
        J = np.empty((2 * n, 6))
        J[:, 0] = w[:, 1] * Jp[:, 2] - w[:, 2] * Jp[:, 1]
        J[:, 1] = w[:, 2] * Jp[:, 0] - w[:, 0] * Jp[:, 2]
        J[:, 2] = w[:, 0] * Jp[:, 1] - w[:, 1] * Jp[:, 0]
        J[:, 3:] = Jp
        JtJ = J.T @ J
        g = J.T @ r
        diag = np.diag(np.diag(JtJ) + 1e-12)
        improved = False
        gain = 0.0
        for _attempt in range(10):
            try:
                delta = -np.linalg.solve(JtJ + lam * diag, g)
            except np.linalg.LinAlgError:
                lam *= 10.0
                continue
            if not np.all(np.isfinite(delta)):
                lam *= 10.0
                continue
            R_new = _rodrigues(delta[:3]) @ R
            t_new = t + delta[3:]
            nxt = residual(R_new, t_new)
            if nxt is not None:
                c_new = float(nxt[0] @ nxt[0])
                if c_new < cost:
                    gain = math.sqrt(cost / n) - math.sqrt(c_new / n)
                    R, t, (r, RX), cost = R_new, t_new, nxt, c_new
                    lam = max(lam / 10.0, 1e-12)
                    improved = True
                    break
            lam *= 10.0
        if not improved or gain < LM_TOL_PX:
            break
    return _orthonormalize(R), t


def _refine(
    K: np.ndarray,
    R: np.ndarray,
    t: np.ndarray,
    X: np.ndarray,
    u: np.ndarray,
    start: float | None = None,
) -> tuple[np.ndarray, np.ndarray, float]:
    """Levenberg–Marquardt refinement: OpenCV's ``solvePnPRefineLM`` (the same minimisation as
    :func:`_lm_refine`, checked against it in the tests, at a third of the cost), kept only
    if it is finite and does not raise the error; otherwise :func:`_lm_refine`.

    ``start`` is the ideal RMS error of ``(R, t)`` when the caller has it. Returns
    ``(rotation, translation, ideal RMS error px)``.
    """
    import cv2

    if start is None:
        start = _ideal_error(K, R, t, X, u)
    try:
        rvec, _ = cv2.Rodrigues(R)
        rv, tv = cv2.solvePnPRefineLM(X, u, K, None, rvec, t.reshape(3, 1).copy())
        Rc = np.asarray(cv2.Rodrigues(rv)[0], dtype=np.float64)  # orthonormal (Rodrigues)
        tc = np.asarray(tv, dtype=np.float64).reshape(3)
        ok = bool(np.all(np.isfinite(Rc)) and np.all(np.isfinite(tc)))
    except cv2.error:
        ok = False
    if ok:
        err = _ideal_error(K, Rc, tc, X, u)
        if err <= start:
            return Rc, tc, err
    R2, t2 = _lm_refine(K, R, t, X, u)
    return R2, t2, _ideal_error(K, R2, t2, X, u)


# ---------------------------------------------------------------------------------------------
# public entry point


def _as_previous(previous: Any) -> tuple[np.ndarray, np.ndarray] | None:
    if previous is None:
        return None
    if hasattr(previous, "rotation") and hasattr(previous, "translation"):
        R, t = previous.rotation, previous.translation
    else:
        try:
            R, t = previous
        except (TypeError, ValueError):
            raise ConfigError(
                f"previous must be (rotation, translation) or a pose object, got {brief(previous)}"
            ) from None
    R = _float_array(R, "previous rotation")
    t = _float_array(t, "previous translation").reshape(-1)
    if R.shape != (3, 3) or t.shape != (3,):
        raise ConfigError(
            f"previous pose must be rotation (3, 3) and translation (3,), "
            f"got {R.shape!r} and {t.shape!r}"
        )
    if not (np.all(np.isfinite(R)) and np.all(np.isfinite(t))):
        raise ConfigError("previous pose contains non-finite values")
    return _orthonormalize(R), t


def _check_corners(corners: np.ndarray) -> None:
    """Reject quads no pose can explain: collinear triples, non-convex or mirrored order."""
    c = corners.tolist()
    per = sum(math.hypot(c[i][0] - c[i - 1][0], c[i][1] - c[i - 1][1]) for i in range(4))
    tol = max(MIN_TRIANGLE_AREA_PX2, MIN_TRIANGLE_AREA_RATIO * per * per)
    for i in range(4):
        a, b, d = c[i - 1], c[i], c[(i + 1) % 4]
        # Signed area with y down: TL, TR, BR, BL runs clockwise on screen, which is positive
        # for this cross product.
        area = 0.5 * ((b[0] - a[0]) * (d[1] - b[1]) - (b[1] - a[1]) * (d[0] - b[0]))
        if not area > tol:
            raise TrackingError(
                f"corners {np.round(corners, 3).tolist()!r} are not a convex quad in TL, TR, "
                f"BR, BL order (corner {i} turns by area {area:.3g} px², need > {tol:.3g})"
            )


def _select(
    cands: list[tuple[np.ndarray, np.ndarray, float]],
    previous: tuple[np.ndarray, np.ndarray] | None,
) -> int:
    errs = [e for _, _, e in cands]
    best = int(np.argmin(errs))
    if previous is None:
        return best
    limit = errs[best] + max(AMBIGUITY_SLACK_PX, AMBIGUITY_RATIO * errs[best])
    ok = [i for i, e in enumerate(errs) if e <= limit]
    return min(ok, key=lambda i: rotation_angle_deg(previous[0], cands[i][0]))


def estimate_pose(
    corners: Any,
    camera: CameraParams,
    size_mm: float,
    *,
    method: str = DEFAULT_ESTIMATOR,
    previous: Any = None,
) -> PoseEstimate:
    """Estimate a square marker's pose from its four observed corners.

    Parameters
    ----------
    corners : (4, 2) float64
        Observed (distorted) pixels of the corners TL, TR, BR, BL as printed (image y down).
    camera : CameraParams
        The camera the corners were seen by (its distortion is removed first).
    size_mm : float
        Side of the black square, mm (> 0).
    method : {"artoolkit", "ippe", "ippe+lm"}
        The estimator (see the module docstring).
    previous : (rotation (3, 3), translation (3,)) or pose-like, optional
        The marker's pose in the previous frame: continuous mode (``arGetTransMatCont`` for
        ``artoolkit``; branch agreement, and an LM start, for the IPPE methods).

    Returns
    -------
    PoseEstimate
        Finite marker → camera pose; ``alternative`` holds the other IPPE branch.

    Raises
    ------
    ConfigError
        Bad arguments (shape, non-finite values, size, method).
    TrackingError
        The corners admit no finite pose (collinear, mirrored, edge-on, behind the camera).
    """
    try:
        m = PoseMethod(method)
    except ValueError:
        raise ConfigError(
            f"unknown pose estimator {brief(method)} (choose from {ESTIMATORS!r})"
        ) from None
    if not isinstance(camera, CameraParams):
        raise ConfigError(f"camera must be a CameraParams, got {type(camera).__name__}")
    c = _float_array(corners, "corners")
    if c.shape != (4, 2):
        raise ConfigError(f"corners must have shape (4, 2), got {np.shape(corners)!r}")
    if not np.all(np.isfinite(c)):
        raise ConfigError(f"corners contain non-finite values: {c.tolist()!r}")
    try:
        size = float(size_mm)
    except (TypeError, ValueError):
        size = math.nan
    if not (math.isfinite(size) and size > 0.0):
        raise ConfigError(f"size_mm must be a finite number > 0, got {brief(size_mm)}")
    prev = _as_previous(previous)
    try:
        with np.errstate(all="ignore"):
            return _estimate(c, camera, size, m, prev)
    except AndarError:
        raise
    except (FloatingPointError, ZeroDivisionError, OverflowError, np.linalg.LinAlgError) as exc:
        raise TrackingError(
            f"pose estimation failed numerically for corners {c.tolist()!r}: {exc}"
        ) from None


def _ippe_cv(K: np.ndarray, X: np.ndarray, u: np.ndarray, size: float) -> list:
    """Both IPPE-square poses from OpenCV's ``solvePnPGeneric(SOLVEPNP_IPPE_SQUARE)`` (the same
    Collins & Bartoli solution as :func:`_solve_ippe`, which the tests check it against, at a
    tenth of the cost); :func:`_solve_ippe` when OpenCV declines."""
    import cv2

    try:
        n, rvecs, tvecs, _ = cv2.solvePnPGeneric(X, u, K, None, flags=cv2.SOLVEPNP_IPPE_SQUARE)
    except cv2.error:
        n = 0
    out = []
    for k in range(int(n)):
        R = cv2.Rodrigues(rvecs[k])[0]
        t = np.asarray(tvecs[k], dtype=np.float64).reshape(3)
        if np.all(np.isfinite(R)) and np.all(np.isfinite(t)):
            out.append((R, t))
    return out if out else _solve_ippe(K, X, u, size)


def solve_ideal(
    u: np.ndarray,
    K: np.ndarray,
    size: float,
    method: PoseMethod,
    prev: tuple[np.ndarray, np.ndarray] | None = None,
    *,
    refine_all: bool = True,
) -> tuple[list[tuple[np.ndarray, np.ndarray, float]], int]:
    """The pose candidates of four **ideal** (undistorted) corners, and the chosen one.

    The core of :func:`estimate_pose` without the undistortion (the tracker already has its
    corners in ideal pixels) and without the observed-pixel error.

    Parameters
    ----------
    u : (4, 2) float64
        Ideal pixels of the corners TL, TR, BR, BL as printed.
    K : (3, 3) float64
        Camera matrix.
    size : float
        Marker side, mm.
    method : PoseMethod
    prev : (rotation (3, 3), translation (3,)), optional
        Continuous mode's previous pose (validated).
    refine_all : bool
        ``ippe+lm``: refine both IPPE branches (True), or only those whose IPPE error is within
        ``SKIP_REFINE_RATIO`` × the best + ``SKIP_REFINE_SLACK_PX`` (False: the tracker
        without a previous pose; refinement lowers a branch's error by a few percent, so a
        branch that far behind cannot win and stays unrefined in the list).

    Returns
    -------
    candidates : list of (rotation (3, 3), translation (3,), ideal RMS error px)
        Every finite solution (both IPPE branches; the previous pose's refinement too).
    chosen : int
        Index of the selected candidate (:func:`_select`).

    Raises
    ------
    TrackingError
        No finite pose (degenerate or mirrored corners, marker behind the camera).
    """
    _check_corners(u)
    X = marker_points(size)
    if method is PoseMethod.IPPE_LM:
        raw = [(R, t, _ideal_error(K, R, t, X, u)) for R, t in _ippe_cv(K, X, u, size)]
        best = min(e for _, _, e in raw)
        raw = [
            _refine(K, R, t, X, u, e)
            if refine_all or e <= SKIP_REFINE_RATIO * best + SKIP_REFINE_SLACK_PX
            else (R, t, e)
            for R, t, e in raw
        ]
        if prev is not None:
            try:
                t0 = _translation_lsq(K, prev[0], X, u)
                raw.append(_refine(K, prev[0], t0, X, u))
            except TrackingError:
                pass  # the previous rotation cannot explain these corners at all
    else:
        solved = (
            _solve_artoolkit(K, X, u, prev)
            if method is PoseMethod.ARTOOLKIT
            else _solve_ippe(K, X, u, size)
        )
        raw = [(R, t, _ideal_error(K, R, t, X, u)) for R, t in solved]
    cands = [
        (R, t, e)
        for R, t, e in raw
        if math.isfinite(e) and np.all(np.isfinite(R)) and np.all(np.isfinite(t))
    ]
    if not cands:
        raise TrackingError(
            f"no finite pose with the marker in front of the camera for corners "
            f"{u.round(3).tolist()!r} (ideal px)"
        )
    return cands, _select(cands, prev)


def _estimate(
    corners: np.ndarray,
    camera: CameraParams,
    size: float,
    method: PoseMethod,
    prev: tuple[np.ndarray, np.ndarray] | None,
) -> PoseEstimate:
    u = camera.observed_to_ideal(corners)
    cands, k = solve_ideal(u, camera.K, size, method, prev)
    X = marker_points(size)

    def finish(i: int, alt: PoseEstimate | None) -> PoseEstimate:
        R, t, ideal_err = cands[i]
        err = _rms(camera.project(X @ R.T + t), corners)
        # A lens model can blow up far outside its image; the ideal-pixel error stands in then.
        return PoseEstimate(R, t, err if math.isfinite(err) else ideal_err, alt, method.value)

    alternative = None
    others = [i for i in range(len(cands)) if i != k]
    if method is not PoseMethod.ARTOOLKIT and others:
        # The other branch of the ambiguity: the candidate whose rotation differs most.
        j = max(others, key=lambda i: rotation_angle_deg(cands[k][0], cands[i][0]))
        if rotation_angle_deg(cands[k][0], cands[j][0]) > 1e-6:
            alternative = finish(j, None)
    return finish(k, alternative)
