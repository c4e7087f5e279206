"""Camera intrinsics the way an Android app knows them, and the display rotation / mirror.

Field of view → :class:`~andar_py.camera.CameraParams`
------------------------------------------------------
``Camera.Parameters.getHorizontalViewAngle()`` / ``getVerticalViewAngle()`` describe the
sensor's full output (the still-picture aspect, usually 4:3), while the preview size often has
another aspect (16:9, 3:2, 11:9, ...). The camera's scaler produces a preview of a different
aspect by a *centre crop* of the largest rectangle of the preview's aspect that fits the
sensor (the full width for a wider preview, the full height for a taller one), then scales it.
So :func:`camera_from_view_angles` computes, with square pixels:

- the sensor's aspect ``A = tan(hfov/2) / tan(vfov/2)`` (or ``angles_size``'s ``w/h`` when the
  size the angles were reported for is known, e.g. ``getPictureSize()``);
- for a preview with ``W/H >= A`` (wider or equal): the preview spans the full horizontal
  angle, ``f = (W/2) / tan(hfov/2)``, and its vertical angle is narrower than ``vfov``;
- for ``W/H < A`` (taller): it spans the full vertical angle, ``f = (H/2) / tan(vfov/2)``.

Stretching instead (``fx != fy``, the preview filling both angles) is what a naive
``from_fov(W, H, hfov, vfov)`` gives; it is wrong by the aspect ratio of the mismatch (about
25 % in y for a 16:9 preview of a 4:3 sensor) and is the classic offset of AR overlays. With
only ``hfov`` known (``vfov_deg=None``) the preview is assumed to span the full width.

Display rotation and front-camera mirroring
-------------------------------------------
A :class:`DisplayTransform` maps the camera image (what the tracker sees, and what the
ARToolKit calibration describes) to what the screen shows, with Android's
``Camera.setDisplayOrientation`` semantics: a front camera's preview is first *mirrored*
about the image's vertical centre line, then *rotated clockwise* by ``rotation`` degrees
(0/90/180/270). Track on the camera image (a mirrored image would not match the patterns);
then either

(a) keep the tracker's modelviews and load :meth:`DisplayTransform.gl_projection` (the
    camera's projection followed by a rotation / mirror of clip space), or
(b) use :meth:`DisplayTransform.apply_camera` (intrinsics of the displayed image) with
    :meth:`DisplayTransform.apply_pose` / :meth:`DisplayTransform.apply_modelview`.

Both put every marker point on the pixel where :meth:`DisplayTransform.apply_points` puts its
tracked image point and :meth:`DisplayTransform.apply_image` puts the image. Mirroring flips
the handedness: the mirrored camera frame is left-handed, ``apply_pose`` returns an improper
rotation (det -1), and front faces wind clockwise on screen (:attr:`DisplayTransform.front_face`
— call ``glFrontFace(GL_CW)`` or swap culling).

Conventions (DESIGN.md): image origin top-left, x right, y down, pixel centres at integers;
camera frame x right, y down, z forward; GL eye space as ``arglCameraViewRH``.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np

from andar_py._io import brief
from andar_py.camera import FAR_MM, NEAR_MM, CameraParams
from andar_py.camera._checks import float_array
from andar_py.camera.constants import MAX_IMAGE_SIDE_PX
from andar_py.errors import ConfigError

__all__ = [
    "ROTATIONS",
    "DisplayTransform",
    "Facing",
    "camera_from_view_angles",
    "display_orientation",
]

#: Display rotations Android allows (degrees clockwise).
ROTATIONS = (0, 90, 180, 270)

# GL eye space = camera frame with y and z flipped (arglCameraViewRH).
_EYE_FLIP = np.diag([1.0, -1.0, -1.0])


class Facing(str, enum.Enum):
    """Which way a camera faces (``Camera.CameraInfo.facing``)."""

    BACK = "back"
    FRONT = "front"


def _angle(name: str, value: Any) -> float:
    try:
        if isinstance(value, bool | str | bytes):
            raise TypeError(name)  # float() would take "54.8" or True
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ConfigError(
            f"{name} must be a number of degrees, got {brief(value)}", key=name, value=value
        ) from None
    if not (math.isfinite(v) and 0.0 < v < 180.0):
        raise ConfigError(
            f"{name} must be in (0, 180) degrees, got {brief(value)}", key=name, value=value
        )
    return v


def _positive_size(name: str, value: Any) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in value)
        ok = (
            all(int(v) == v and not isinstance(v, bool | str | bytes) for v in value)
            and 0 < w <= MAX_IMAGE_SIDE_PX
            and 0 < h <= MAX_IMAGE_SIDE_PX
        )
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise ConfigError(
            f"{name} must be (width, height) integers in [1, {MAX_IMAGE_SIDE_PX}], "
            f"got {brief(value)}",
            key=name,
            value=value,
        )
    return w, h


def camera_from_view_angles(
    width: int,
    height: int,
    hfov_deg: float,
    vfov_deg: float | None = None,
    *,
    angles_size: tuple[int, int] | None = None,
) -> CameraParams:
    """Intrinsics of a ``width`` x ``height`` preview from Android's view angles.

    Parameters
    ----------
    width, height : int
        The preview size (``Camera.Parameters.getPreviewSize()``), pixels.
    hfov_deg, vfov_deg : float
        ``getHorizontalViewAngle()``, ``getVerticalViewAngle()`` in degrees, for the sensor's
        full output. ``vfov_deg=None``: the preview spans the full horizontal angle.
    angles_size : (int, int), optional
        The size the angles were reported for (e.g. ``getPictureSize()``); its aspect decides
        the crop instead of ``tan(hfov/2)/tan(vfov/2)``. With it, a missing ``vfov_deg`` is
        derived from it.

    Returns
    -------
    CameraParams
        Distortion-free, square pixels, principal point at the image centre
        ``((W-1)/2, (H-1)/2)``; see the module docstring for the crop model.

    Raises
    ------
    ConfigError
        On an angle outside (0, 180) degrees or a non-positive size.
    """
    w, h = _positive_size("preview size", (width, height))
    th = math.tan(math.radians(_angle("hfov_deg", hfov_deg)) / 2.0)
    tv = None if vfov_deg is None else math.tan(math.radians(_angle("vfov_deg", vfov_deg)) / 2.0)
    if angles_size is not None:
        aw, ah = _positive_size("angles_size", angles_size)
        sensor_aspect = aw / ah
        if tv is None:
            tv = th / sensor_aspect
    elif tv is not None:
        sensor_aspect = th / tv
    else:
        sensor_aspect = 0.0  # hfov only: always the full width
    if w / h >= sensor_aspect or tv is None:
        f = (w / 2.0) / th
    else:
        f = (h / 2.0) / tv
    hfov = math.degrees(2.0 * math.atan((w / 2.0) / f))
    vfov = math.degrees(2.0 * math.atan((h / 2.0) / f))
    return CameraParams.from_fov(w, h, hfov, vfov)


def display_orientation(
    sensor_orientation: int, display_rotation: int, facing: Facing | str = Facing.BACK
) -> int:
    """The clockwise rotation to show the preview upright (``setDisplayOrientation``'s argument).

    Android's recipe (``Camera.setDisplayOrientation`` documentation): with
    ``CameraInfo.orientation`` ``o`` and ``Display.getRotation()`` in degrees ``d``, a back
    camera needs ``(o - d) mod 360``; a front camera, whose preview is mirrored first,
    ``(360 - (o + d) mod 360) mod 360``.
    """
    o = _rotation("sensor_orientation", sensor_orientation)
    d = _rotation("display_rotation", display_rotation)
    side = _facing(facing)
    if side is Facing.FRONT:
        return (360 - (o + d) % 360) % 360
    return (o - d) % 360


def _facing(value: Any) -> Facing:
    """``value`` as a Facing (the member or ``"back"`` / ``"front"``); ConfigError otherwise."""
    try:
        return Facing(value)
    except (ValueError, TypeError):
        names = ", ".join(repr(f.value) for f in Facing)
        raise ConfigError(
            f"facing must be one of {names}, got {brief(value)}", key="facing", value=value
        ) from None


def _camera_arg(camera: Any) -> CameraParams:
    if not isinstance(camera, CameraParams):
        raise ConfigError(
            f"camera must be a CameraParams, got {type(camera).__name__!r}", key="camera"
        )
    return camera


def _rotation(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value not in ROTATIONS:
        raise ConfigError(
            f"{name} must be one of {ROTATIONS!r} degrees, got {brief(value)}",
            key=name,
            value=value,
        )
    return int(value)


# Linear parts (2x2, acting on (x, y) with y down) of a clockwise image rotation.
_ROT_LINEAR = {
    0: np.eye(2),
    90: np.array([[0.0, -1.0], [1.0, 0.0]]),
    180: -np.eye(2),
    270: np.array([[0.0, 1.0], [-1.0, 0.0]]),
}
#: Sample types cv2.flip / cv2.rotate take.
_CV_DTYPES = frozenset(
    np.dtype(t) for t in (np.uint8, np.int8, np.uint16, np.int16, np.int32, np.float32, np.float64)
)
_CV_ROTATE = {
    90: cv2.ROTATE_90_CLOCKWISE,
    180: cv2.ROTATE_180,
    270: cv2.ROTATE_90_COUNTERCLOCKWISE,
}


@dataclass(frozen=True)
class DisplayTransform:
    """Camera image → displayed image: mirror (front camera) first, then rotate clockwise.

    Parameters
    ----------
    width, height : int
        The camera image size (what the tracker and the calibration see), pixels.
    rotation : {0, 90, 180, 270}
        Clockwise degrees, as passed to ``Camera.setDisplayOrientation`` (see
        :func:`display_orientation`).
    mirror : bool
        Mirror about the vertical centre line before rotating (front cameras).
    """

    width: int
    height: int
    rotation: int = 0
    mirror: bool = False

    def __post_init__(self) -> None:
        _positive_size("DisplayTransform size", (self.width, self.height))
        _rotation("rotation", self.rotation)
        if not isinstance(self.mirror, bool | np.bool_):
            raise ConfigError(
                f"mirror must be a bool, got {brief(self.mirror)}", key="mirror", value=self.mirror
            )

    @classmethod
    def for_camera(
        cls,
        width: int,
        height: int,
        *,
        sensor_orientation: int,
        display_rotation: int,
        facing: Facing | str = Facing.BACK,
    ) -> DisplayTransform:
        """The transform Android applies for this camera and display (see display_orientation)."""
        side = _facing(facing)
        rot = display_orientation(sensor_orientation, display_rotation, side)
        return cls(width, height, rot, side is Facing.FRONT)

    # ------------------------------------------------------------------ geometry
    @property
    def size(self) -> tuple[int, int]:
        """(width, height) of the displayed image, pixels."""
        if self.rotation in (90, 270):
            return (self.height, self.width)
        return (self.width, self.height)

    @property
    def linear(self) -> np.ndarray:
        """(2, 2) float64: the signed permutation acting on directions (x, y), y down."""
        m = _ROT_LINEAR[self.rotation]
        if self.mirror:
            m = m @ np.diag([-1.0, 1.0])
        return m.copy()

    @property
    def pixel_matrix(self) -> np.ndarray:
        """(3, 3) float64 ``A``: homogeneous camera pixel → displayed pixel."""
        m = self.linear
        # The image rectangle's corner pixels (0, 0) and (W-1, H-1) must land on corners of the
        # displayed rectangle: choose the translation that maps the bounding box onto [0, W'-1].
        corners = np.array([[0.0, 0.0], [self.width - 1.0, self.height - 1.0]])
        mapped = corners @ m.T
        a = -mapped.min(axis=0)
        A = np.eye(3)
        A[:2, :2] = m
        A[:2, 2] = a
        return A

    @property
    def camera_matrix(self) -> np.ndarray:
        """(3, 3) float64 ``M``: camera-frame point of the camera → of the displayed image.

        A rotation about the optical axis, times ``diag(-1, 1, 1)`` when mirrored (det -1).
        """
        M = np.eye(3)
        M[:2, :2] = self.linear
        return M

    @property
    def front_face(self) -> str:
        """``"ccw"``, or ``"cw"`` when mirrored (the winding of front faces on screen)."""
        return "cw" if self.mirror else "ccw"

    def apply_points(self, points: Any) -> np.ndarray:
        """(N, 2) float64 camera-image pixels → displayed-image pixels."""
        p = _points(points)
        A = self.pixel_matrix
        return p @ A[:2, :2].T + A[:2, 2]

    def apply_image(self, image: np.ndarray) -> np.ndarray:
        """The displayed image ((H', W'[, C]) uint8) of a camera image ((H, W[, C]))."""
        img = np.asarray(image) if isinstance(image, np.ndarray) else None
        if img is None or img.dtype not in _CV_DTYPES:
            raise ConfigError(
                "image must be a numpy array of one of the dtypes OpenCV flips and rotates "
                f"({', '.join(sorted(d.name for d in _CV_DTYPES))}), got "
                + (type(image).__name__ if img is None else f"dtype {img.dtype.name}"),
                key="image",
            )
        if img.ndim not in (2, 3) or img.shape[:2] != (self.height, self.width):
            raise ConfigError(
                f"image must be ({self.height}, {self.width}[, C]) for this transform, "
                f"got shape {img.shape!r}"
            )
        out = cv2.flip(img, 1) if self.mirror else img
        if self.rotation:
            out = cv2.rotate(out, _CV_ROTATE[self.rotation])
        return np.ascontiguousarray(out)

    def apply_pose(self, rotation: Any, translation: Any) -> tuple[np.ndarray, np.ndarray]:
        """A marker → camera pose expressed in the displayed image's camera frame.

        Returns ``(M @ rotation, M @ translation)``; with ``mirror`` the rotation part is an
        improper (det -1) matrix, since the displayed camera frame is left-handed.
        """
        R = float_array(rotation, "apply_pose: rotation")
        t = float_array(translation, "apply_pose: translation").reshape(-1)
        if R.shape != (3, 3) or t.shape != (3,):
            raise ConfigError(
                f"pose must be rotation (3, 3) and translation (3,), got {R.shape!r}, {t.shape!r}"
            )
        M = self.camera_matrix
        return M @ R, M @ t

    @property
    def eye_matrix(self) -> np.ndarray:
        """(4, 4) float64: GL eye space of the camera → of the displayed image (left-multiply)."""
        G = np.eye(4)
        G[:3, :3] = _EYE_FLIP @ self.camera_matrix @ _EYE_FLIP
        return G

    def apply_modelview(self, modelview: Any) -> np.ndarray:
        """(4, 4) float64 modelview for the displayed camera (pair with :meth:`apply_camera`)."""
        mv = float_array(modelview, "apply_modelview: modelview")
        if mv.shape != (4, 4):
            raise ConfigError(f"modelview must have shape (4, 4), got {mv.shape!r}")
        return self.eye_matrix @ mv

    # ------------------------------------------------------------------ intrinsics
    def apply_camera(self, camera: CameraParams) -> CameraParams:
        """Intrinsics and distortion of the displayed image.

        ``K' = A K M^-1``. The distortion is carried over exactly: radial terms do not change;
        the tangential pair acts as the vector ``(p2, p1)`` and the thin-prism pairs as
        ``(s1, s3)``, ``(s2, s4)``, each mapped by the same signed permutation; ARToolKit v1–v3
        centres move with the image and their calibration grid is rotated with it.

        Raises
        ------
        ConfigError
            If the camera size differs from the transform's, or for a 90/270 rotation of a
            camera with skew (the rotated ``K`` would not be upper triangular) or with a v3
            aspect factor ``ar != 1`` (not expressible by v3's factors).
        """
        camera = _camera_arg(camera)
        if camera.size != (self.width, self.height):
            raise ConfigError(
                f"camera is {camera.width}x{camera.height} but the transform is for "
                f"{self.width}x{self.height}"
            )
        m = self.linear
        A = self.pixel_matrix
        M = self.camera_matrix
        K2 = A @ camera.K @ M.T  # M is orthogonal: M^-1 = M^T
        if abs(K2[1, 0]) > 0.0:
            if abs(K2[1, 0]) > 1e-12 * abs(K2[0, 0]):
                raise ConfigError(
                    f"cannot rotate a camera with skew {brief(float(camera.K[0, 1]))} by "
                    f"{self.rotation} degrees (the intrinsics would not be upper triangular)"
                )
            K2[1, 0] = 0.0
        w2, h2 = self.size
        version = camera.model.artoolkit_version
        if version is None:
            k1, k2, p1, p2, k3 = (float(v) for v in camera.dist)
            q = m @ np.array([p2, p1])
            dist = np.array([k1, k2, q[1], q[0], k3])
            return CameraParams(w2, h2, K2, dist, source=camera.source)
        f = list(camera.factors)
        ax, bx, ay, by = camera.frame
        # Calibration grid cal = D p + b; rotate it with the image: cal' = m cal, which is
        # cal' = (m D m^T) p' + (m b - m D m^T a) for p' = A p = m p + a.
        D = np.diag([ax, ay])
        D2 = m @ D @ m.T
        b2 = m @ np.array([bx, by]) - D2 @ A[:2, 2]
        frame = (float(D2[0, 0]), float(b2[0]), float(D2[1, 1]), float(b2[1]))
        if version in (1, 2, 3):
            if version == 3 and f[3] != 1.0 and self.rotation in (90, 270):
                raise ConfigError(
                    f"cannot rotate an ARToolKit v3 camera with aspect factor ar={brief(f[3])} by "
                    f"{self.rotation} degrees"
                )
            c = m @ np.array([f[0], f[1]])
            f[0], f[1] = float(c[0]), float(c[1])
        else:
            perm = np.abs(m)
            fxy = perm @ np.array([f[-5], f[-4]])
            cxy = m @ np.array([f[-3], f[-2]])
            f[-5], f[-4], f[-3], f[-2] = float(fxy[0]), float(fxy[1]), float(cxy[0]), float(cxy[1])
            q = m @ np.array([f[3], f[2]])
            f[2], f[3] = float(q[1]), float(q[0])
            if version == 5:
                s13 = m @ np.array([f[8], f[10]])
                s24 = m @ np.array([f[9], f[11]])
                f[8], f[10] = float(s13[0]), float(s13[1])
                f[9], f[11] = float(s24[0]), float(s24[1])
        return CameraParams.from_artoolkit(
            w2, h2, K2, version, f, frame=frame, source=camera.source
        )

    # ------------------------------------------------------------------ GL
    def clip_matrix(self, camera: CameraParams, *, viewport_exact: bool = False) -> np.ndarray:
        """(4, 4) float64 ``C``: clip space of the camera's projection → of the display.

        A rotation of clip space about z by the display rotation (and ``x → -x`` when
        mirrored), derived from the pixel map so that it honours ``gl_projection``'s pixel
        convention (``viewport_exact``) exactly.
        """
        Ns = _ndc_to_pixel(_camera_arg(camera), viewport_exact)
        Nd = _ndc_to_pixel(self.apply_camera(camera), viewport_exact)
        C3 = np.linalg.solve(Nd, self.pixel_matrix @ Ns)
        # Exact in theory (a signed permutation for both pixel conventions); drop the rounding.
        snapped = np.rint(C3)
        C3 = np.where(np.abs(C3 - snapped) < 1e-9, snapped, C3)
        C = np.eye(4)
        C[np.ix_([0, 1, 3], [0, 1, 3])] = C3
        return C

    def gl_projection(
        self,
        camera: CameraParams,
        near: float = NEAR_MM,
        far: float = FAR_MM,
        *,
        viewport_exact: bool = False,
    ) -> np.ndarray:
        """(4, 4) float64 projection for the display that takes the tracker's modelviews.

        ``clip_matrix(camera) @ camera.gl_projection(near, far)``: the tracker's (camera-frame)
        modelviews project onto the displayed image. Row-major; see
        :func:`andar_py.geometry.gl_column_major` for GL.
        """
        P = _camera_arg(camera).gl_projection(near, far, viewport_exact=viewport_exact)
        return self.clip_matrix(camera, viewport_exact=viewport_exact) @ P

    def inverse_points(self, points: Any) -> np.ndarray:
        """(N, 2) float64 displayed-image pixels → camera-image pixels (e.g. a touch point)."""
        p = _points(points)
        A = self.pixel_matrix
        return (p - A[:2, 2]) @ A[:2, :2]


def _points(points: Any) -> np.ndarray:
    """``points`` as (N, 2) float64; ConfigError naming the shape or value otherwise."""
    try:
        p = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise ConfigError(
            f"points must be (N, 2) numbers, got {brief(points)}", key="points", value=points
        ) from None
    if p.ndim != 2 or p.shape[1] != 2:
        raise ConfigError(f"points must have shape (N, 2), got {p.shape!r}", key="points")
    return p


def _ndc_to_pixel(camera: CameraParams, viewport_exact: bool) -> np.ndarray:
    """(3, 3) affine NDC (x, y, 1) → ideal pixel of ``camera.gl_projection`` (fitted exactly)."""
    P = camera.gl_projection(viewport_exact=viewport_exact)
    pts = np.array([[0.0, 0.0, 1000.0], [100.0, 0.0, 1000.0], [0.0, 100.0, 1000.0]])
    eye = pts @ _EYE_FLIP.T
    clip = np.c_[eye, np.ones(3)] @ P.T
    ndc = clip[:, :2] / clip[:, 3:4]
    pix = camera.project_ideal(pts)
    G = np.linalg.solve(np.c_[ndc, np.ones(3)], pix).T  # pix = G @ [ndc, 1]
    N = np.eye(3)
    N[:2] = G
    return N
