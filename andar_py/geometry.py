"""Pose ↔ OpenGL matrices, axis-aligned boxes and screen-space bounding boxes (pure numpy).

Conventions
-----------
- **Marker / model frame**: x right, y up, z toward the viewer, mm (ARToolKit).
- **Camera frame** (``rotation``, ``translation`` map marker → camera): x right, y down,
  z forward (ARToolKit, OpenCV).
- **GL eye space**: right-handed, x right, y up, looking down -z. ``modelview_from_pose`` is
  ARToolKit5's ``arglCameraViewRH``: it negates the camera frame's y and z rows. Pair it with
  :meth:`andar_py.camera.CameraParams.gl_projection` (``arglCameraFrustumRH``).
- **Image space** (everything called "image" or "pixel" here, including :class:`Ssbb`): origin at
  the top-left, x right, y down, pixel *centres* at integers, so the image covers
  ``[-0.5, width-0.5] × [-0.5, height-0.5]``. GL's window y points up; :func:`window_from_clip`
  does the flip: ``x = (ndc_x+1)/2·width - 0.5``, ``y = (1-ndc_y)/2·height - 0.5`` (GL's
  viewport transform, restated for pixel centres).
- Python matrices are (4, 4) float64 **row-major** and act on column vectors (``M @ p``);
  :func:`gl_column_major` makes the (16,) float32 column-major array GL and Android expect.

Invariant (tested): ``project_to_image(projection @ modelview, X, size)`` equals the pixel
``K [R|t] X`` gives, exactly for ``gl_projection(viewport_exact=True)`` and within half a pixel
for ARToolKit's own ``(w-1)``-based matrix.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._io import brief
from .camera._checks import as_points as _as_points
from .camera._checks import float_array as _float_array
from .errors import ConfigError

__all__ = [
    "Aabb",
    "Ssbb",
    "gl_column_major",
    "modelview_from_pose",
    "pose_from_modelview",
    "project_to_image",
    "ssbb_approximate",
    "ssbb_exact",
    "window_from_clip",
]

# The 12 edges of a box whose corners come from Aabb.corners() (bit i of the index = axis i at hi).
_BOX_EDGES = np.array(
    [(a, a | (1 << axis)) for a in range(8) for axis in range(3) if not a & (1 << axis)],
    dtype=np.intp,
)


def _matrix(m: Any, name: str, shape: tuple[int, ...]) -> np.ndarray:
    """``m`` as a finite float64 array of ``shape``; a (3,) vector may come as any 3 numbers."""
    arr = _float_array(m, name)
    if shape == (3,) and arr.size == 3:
        arr = arr.reshape(3)
    if arr.shape != shape:
        raise ConfigError(f"{name} must have shape {shape!r}, got {np.shape(arr)!r}", key=name)
    if not np.all(np.isfinite(arr)):
        raise ConfigError(f"{name} contains non-finite values", key=name)
    return arr


def _size(size: Any) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in size)
        ok = (w, h) == tuple(size) and w > 0 and h > 0
    except (TypeError, ValueError, OverflowError):
        ok = False
    if not ok:
        raise ConfigError(
            f"size must be (width, height) positive integers, got {brief(size)}",
            key="size",
            value=size,
        )
    return w, h


# ---------------------------------------------------------------------------------------------
# matrices


def modelview_from_pose(rotation: Any, translation: Any, *, scale: float = 1.0) -> np.ndarray:
    """GL modelview from a marker → camera pose; ARToolKit5 ``arglCameraViewRH`` (paramGL.c).

    Parameters
    ----------
    rotation : (3, 3) float64
        Marker → camera rotation (camera frame x right, y down, z forward).
    translation : (3,) float64
        Marker origin in the camera frame, mm.
    scale : float
        Multiplies the translation (``arglCameraViewRH``'s ``scale``; 1 keeps mm).

    Returns
    -------
    (4, 4) float64
        Row-major ``[[R0, t0], [-R1, -t1], [-R2, -t2], [0, 0, 0, 1]]``: y and z negated to move
        from the camera frame to GL's right-handed eye space (y up, -z forward).
    """
    R = _matrix(rotation, "rotation", (3, 3))
    t = _matrix(
        translation,
        "translation",
        (3,),
    )
    try:
        k = float(scale)
    except (TypeError, ValueError, OverflowError):
        k = math.nan
    if not math.isfinite(k):
        raise ConfigError(
            f"scale must be a finite number, got {brief(scale)}", key="scale", value=scale
        )
    with np.errstate(over="ignore", under="ignore"):
        scaled = t * k
    if not np.all(np.isfinite(scaled)):
        raise ConfigError(
            f"scale {brief(scale)} times translation {brief(t)} overflows", key="scale", value=k
        )
    M = np.eye(4)
    M[:3, :3] = R
    M[:3, 3] = scaled
    M[1:3, :] *= -1.0
    return M


def pose_from_modelview(modelview: Any) -> tuple[np.ndarray, np.ndarray]:
    """Inverse of :func:`modelview_from_pose` (scale 1): (4, 4) → (R (3, 3), t (3,))."""
    M = _matrix(modelview, "modelview", (4, 4)).copy()
    M[1:3, :] *= -1.0
    return M[:3, :3].copy(), M[:3, 3].copy()


def gl_column_major(m: Any) -> np.ndarray:
    """(4, 4) row-major float64 → (16,) float32 column-major, as ``glUniformMatrix4fv`` (with
    ``transpose=GL_FALSE``) and Android's ``float[16]`` matrices expect: element ``[i + 4·j]``
    is row i, column j."""
    M = _matrix(m, "matrix", (4, 4))
    return np.ascontiguousarray(M.T.reshape(16), dtype=np.float32)


def window_from_clip(clip: Any, size: Any) -> np.ndarray:
    """Clip-space points → image pixels (top-left origin, y down) and window depth.

    Parameters
    ----------
    clip : (N, 4) float64
        Homogeneous clip coordinates; every ``w`` must be > 0 (in front of the eye).
    size : (width, height)
        Viewport in pixels.

    Returns
    -------
    (N, 3) float64
        ``x, y`` in image pixels (pixel centres at integers) and depth in [0, 1] for points
        between the near and far planes (GL's default depth range).
    """
    w_px, h_px = _size(size)
    c = _float_array(clip, "clip")
    if c.ndim != 2 or c.shape[1] != 4:
        raise ConfigError(f"clip must have shape (N, 4), got {np.shape(clip)!r}")
    if not np.all(np.isfinite(c)):
        raise ConfigError("clip contains non-finite values")
    w = c[:, 3]
    bad = np.flatnonzero(~(w > 0.0))
    if bad.size:
        raise ConfigError(
            f"clip point {int(bad[0])} has w={float(w[bad[0]])!r} <= 0 (behind the eye); "
            "clip against the near plane first"
        )
    with np.errstate(under="ignore"):  # denormal coordinates are harmless here
        ndc = c[:, :3] / w[:, None]
        x = (ndc[:, 0] + 1.0) * 0.5 * w_px - 0.5
        y = (1.0 - ndc[:, 1]) * 0.5 * h_px - 0.5  # window y up → image y down
        z = (ndc[:, 2] + 1.0) * 0.5
    return np.stack([x, y, z], axis=1)


def project_to_image(mvp: Any, points: Any, size: Any) -> np.ndarray:
    """Model-space points through ``mvp = projection @ modelview`` to image pixels.

    Parameters
    ----------
    mvp : (4, 4) float64
        Row-major model → clip matrix.
    points : (N, 3) float64
        Model (marker) frame points, mm; all must lie in front of the eye (clip w > 0).
    size : (width, height)

    Returns
    -------
    (N, 2) float64
        Image pixels (top-left origin, y down, pixel centres at integers).
    """
    M = _matrix(mvp, "mvp", (4, 4))
    X = _as_points(points, "points", dim=3)
    with np.errstate(under="ignore"):
        clip = X @ M[:, :3].T + M[:, 3]
    return window_from_clip(clip, size)[:, :2]


# ---------------------------------------------------------------------------------------------
# boxes


@dataclass(frozen=True, eq=False)
class Aabb:
    """Axis-aligned bounding box in a model frame.

    Parameters
    ----------
    lo, hi : (3,) float64
        Minimum and maximum corners, mm; ``lo <= hi`` per axis.
    """

    lo: np.ndarray
    hi: np.ndarray

    def __post_init__(self) -> None:
        lo = _matrix(self.lo, "Aabb.lo", (3,))
        hi = _matrix(self.hi, "Aabb.hi", (3,))
        if np.any(lo > hi):
            raise ConfigError(f"Aabb needs lo <= hi per axis, got lo={brief(lo)} hi={brief(hi)}")
        lo = lo.copy()
        hi = hi.copy()
        lo.setflags(write=False)
        hi.setflags(write=False)
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Aabb):
            return NotImplemented
        return bool(np.array_equal(self.lo, other.lo) and np.array_equal(self.hi, other.hi))

    def __hash__(self) -> int:
        return hash((self.lo.tobytes(), self.hi.tobytes()))

    @classmethod
    def from_points(cls, points: Any) -> Aabb:
        """The tightest box around (N, 3) points (N ≥ 1)."""
        X = _as_points(points, "points", dim=3)
        if len(X) == 0:
            raise ConfigError("Aabb.from_points needs at least one point")
        return cls(X.min(axis=0), X.max(axis=0))

    def corners(self) -> np.ndarray:
        """(8, 3) float64 corners; corner ``i`` takes ``hi`` on axis k where bit k of i is set."""
        idx = np.arange(8)
        bits = (idx[:, None] >> np.arange(3)) & 1
        return np.where(bits == 1, self.hi, self.lo)

    @property
    def center(self) -> np.ndarray:
        return (self.lo + self.hi) / 2.0

    @property
    def extent(self) -> np.ndarray:
        return self.hi - self.lo


@dataclass(frozen=True)
class Ssbb:
    """Screen-space bounding box in image pixels (top-left origin, y down, pixel centres at
    integers), clipped to the image ``[-0.5, width-0.5] × [-0.5, height-0.5]``.

    ``x0 <= x1`` and ``y0 <= y1``; ``x0, y0`` is the top-left corner.
    """

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def width(self) -> float:
        return max(0.0, self.x1 - self.x0)

    @property
    def height(self) -> float:
        return max(0.0, self.y1 - self.y0)

    @property
    def area(self) -> float:
        return self.width * self.height

    @property
    def is_empty(self) -> bool:
        return not (self.x1 > self.x0 and self.y1 > self.y0)

    def contains(self, other: Ssbb, tol: float = 0.0) -> bool:
        """True when ``other`` lies inside this box (within ``tol`` pixels)."""
        return (
            other.x0 >= self.x0 - tol
            and other.y0 >= self.y0 - tol
            and other.x1 <= self.x1 + tol
            and other.y1 <= self.y1 + tol
        )

    def pixel_bounds(self) -> tuple[int, int, int, int]:
        """Inclusive integer pixel indices ``(i0, j0, i1, j1)`` of the pixels the box touches."""
        return (
            int(np.floor(self.x0 + 0.5)),
            int(np.floor(self.y0 + 0.5)),
            int(np.ceil(self.x1 + 0.5)) - 1,
            int(np.ceil(self.y1 + 0.5)) - 1,
        )

    def normalized(self, size: Any) -> tuple[float, float, float, float]:
        """The box as fractions of the image, ``(u0, v0, u1, v1)`` in [0, 1], v down."""
        w, h = _size(size)
        return ((self.x0 + 0.5) / w, (self.y0 + 0.5) / h, (self.x1 + 0.5) / w, (self.y1 + 0.5) / h)


def _clip_points(clip: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Points of the edge set inside the near half-space ``z_c + w_c >= 0``.

    Returns the clip-space vertices that are inside plus, for every edge crossing the near
    plane, the crossing point. Their projection's extent is the extent of the near-clipped
    polygons/solids these edges bound (the clipped shapes' vertices are exactly these points).
    """
    d = clip[:, 2] + clip[:, 3]
    inside = d >= 0.0
    a, b = edges[:, 0], edges[:, 1]
    cross = inside[a] != inside[b]
    pts = [clip[inside]]
    if np.any(cross):
        da, db = d[a[cross]], d[b[cross]]
        t = da / (da - db)
        pa, pb = clip[a[cross]], clip[b[cross]]
        pts.append(pa + t[:, None] * (pb - pa))
    out = np.concatenate(pts)
    # On the near plane w = near > 0 for a perspective matrix; drop anything an unusual matrix
    # would still put at or behind the eye.
    return out[out[:, 3] > 1e-12 * np.maximum(1.0, np.abs(out[:, :3]).max(axis=1))]


def _ssbb_from_clip(pts: np.ndarray, size: tuple[int, int]) -> Ssbb | None:
    if len(pts) == 0:
        return None
    xy = window_from_clip(pts, size)[:, :2]
    w, h = size
    x0 = max(float(xy[:, 0].min()), -0.5)
    x1 = min(float(xy[:, 0].max()), w - 0.5)
    y0 = max(float(xy[:, 1].min()), -0.5)
    y1 = min(float(xy[:, 1].max()), h - 0.5)
    if x0 > x1 or y0 > y1:
        return None  # entirely off screen
    return Ssbb(x0, y0, x1, y1)


def ssbb_approximate(aabb: Aabb, modelview: Any, projection: Any, size: Any) -> Ssbb | None:
    """Approximate SSBB: the screen extent of the model's transformed AABB.

    The 8 corners go to clip space; the box's 12 edges are clipped against the near plane
    (``z_c = -w_c``), so a box that crosses the near plane or lies partly behind the camera
    gets the extent of its visible part (never a wrapped-around, inverted box). The extent is
    intersected with the image. Contains :func:`ssbb_exact` of any mesh inside the box.

    Parameters
    ----------
    aabb : Aabb
        Model-frame box, mm.
    modelview, projection : (4, 4) float64
        Row-major GL matrices (:func:`modelview_from_pose`, ``CameraParams.gl_projection``).
    size : (width, height)
        Image / viewport size in pixels.

    Returns
    -------
    Ssbb or None
        None when no part of the box is in front of the near plane, or its extent misses the
        image.
    """
    if not isinstance(aabb, Aabb):
        raise ConfigError(f"aabb must be an Aabb, got {type(aabb).__name__}")
    sz = _size(size)
    with np.errstate(under="ignore"):
        mvp = _matrix(projection, "projection", (4, 4)) @ _matrix(modelview, "modelview", (4, 4))
        clip = aabb.corners() @ mvp[:, :3].T + mvp[:, 3]
        return _ssbb_from_clip(_clip_points(clip, _BOX_EDGES), sz)


def ssbb_exact(
    vertices: Any, faces: Any, modelview: Any, projection: Any, size: Any
) -> Ssbb | None:
    """Exact SSBB: the screen extent of the mesh's triangles clipped against the near plane.

    Parameters
    ----------
    vertices : (N, 3) float64
        Model-frame vertices, mm.
    faces : (M, 3) int
        Triangle vertex indices into ``vertices``; only vertices used by a face count.
    modelview, projection : (4, 4) float64
        Row-major GL matrices.
    size : (width, height)

    Returns
    -------
    Ssbb or None
        The extent of the near-clipped, projected triangles intersected with the image;
        None when every triangle lies behind the near plane or the extent misses the image.
    """
    V = _as_points(vertices, "vertices", dim=3)
    try:
        F = np.asarray(faces)
    except (TypeError, ValueError):
        raise ConfigError(
            f"faces must be (M, 3) integers, got {brief(faces)}", key="faces"
        ) from None
    if F.ndim != 2 or F.shape[1] != 3 or (F.size and not np.issubdtype(F.dtype, np.integer)):
        raise ConfigError(f"faces must be (M, 3) integers, got shape {F.shape!r} dtype {F.dtype}")
    if F.size and (F.min() < 0 or F.max() >= len(V)):
        raise ConfigError(
            f"faces index vertices out of range [0, {len(V)}): "
            f"min {int(F.min())}, max {int(F.max())}"
        )
    sz = _size(size)
    P = _matrix(projection, "projection", (4, 4))
    MV = _matrix(modelview, "modelview", (4, 4))
    if F.size == 0:
        return None
    used = np.unique(F)
    remap = np.full(len(V), -1, dtype=np.intp)
    remap[used] = np.arange(len(used))
    Fr = remap[F]
    edges = np.concatenate([Fr[:, [0, 1]], Fr[:, [1, 2]], Fr[:, [2, 0]]])
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    with np.errstate(under="ignore"):
        mvp = P @ MV
        clip = V[used] @ mvp[:, :3].T + mvp[:, 3]
        return _ssbb_from_clip(_clip_points(clip, edges), sz)
