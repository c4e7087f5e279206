"""The Ropinski et al. 2004 cube-map fold, as pure numpy geometry.

The camera image is folded around the object's scaled screen-space bounding box (SSBB):

::

    +-----------------------------------+  image border
    | \\          front (ring)         / |
    |   +---------------------------+   |  M: halfway between S and the image corners
    |   | \\          +Y           / |   |
    |   |   +-------------------+   |   |  S: SSBB scaled about its centre, clamped
    |   |-X |    -Z (back)      | +X|   |
    |   |   +-------------------+   |   |
    |   | /          -Y           \\ |   |
    |   +---------------------------+   |
    | /                               \\ |
    +-----------------------------------+

The cube's frame ("fold frame") has the eye's orientation: X right, Y up, Z toward the
viewer, so the back face -Z is what lies behind the object. Directions reach it through
one of two maps (uploaded as ``u_env_from_eye``):

* :func:`env_from_eye`, for refraction: the linear map that sends the eye ray through
  any pixel of S to the texel of the -Z face showing that very pixel, so a refraction
  with eta = 1 sees exactly the background behind the object and small bends of the ray
  shift what is seen by as many pixels as they should;
* :func:`reflect_env_from_eye`, for reflection: a rotation turning the eye ray through
  S's centre to -Z, so every face spans 90 degrees of directions as in an ordinary
  environment map (a mirror ball shows the whole folded image; a mirror facing the
  camera reflects the +Z front face).

Faces and their image regions (cube corners ``(X, Y, Z)`` with entries +-1):

* -Z (back): the rectangle S; cube corner (X, Y, -1) is S's corner in direction (X, Y)
  (image y is down, so Y = +1 is S's top edge).
* +X / -X / +Y / -Y (sides): the trapezoid between S and M on that side; the face's
  corners with Z = -1 are S's corners, those with Z = +1 are M's.
* +Z (front, behind the viewer): the ring between M and the image border, cut into
  ``front_triangles`` sectors (a multiple of 4) fanned around the face centre. A
  sector's rim edge on the face boundary is the matching piece of M's boundary (so the
  front face continues the side faces without a seam) and its apex at the face centre
  the image border; in between it is cut into FRONT_RINGS rings, the point at fraction
  r of the way out showing ``lerp(border, M, r)``, so neighbouring sectors share their
  edges and the only seam left is within the innermost ring.

Each face is drawn into the cube map with its cube points mapped to the face's NDC by
GL's cube-map table (ES 2.0 §3.7.5, Table 3.21), ``(x_ndc, y_ndc) = (s_c, t_c) / |m_a|``
with the framebuffer's first row being t = 0:

=====  ========  ========
face   s_c       t_c
=====  ========  ========
+X     -Z        -Y
-X     +Z        -Y
+Y     +X        +Z
-Y     +X        -Z
+Z     +X        -Y
-Z     -X        -Y
=====  ========  ========

Texture coordinates into the camera frame are ``((u + 0.5) / W, (v + 0.5) / H)`` for
image pixel ``(u, v)`` (pixel centres at integers, v down; rows uploaded top first).
Side faces are squares on screen but trapezoids in the image, so two triangles with
affine coordinates would each get their own affine map (the paper's visible seam). With
``projective=True`` each vertex carries ``(s q, t q, q)`` with q the homography's
denominator at that vertex; the rasteriser's linear interpolation followed by the divide
then reproduces the exact square → trapezoid homography on both triangles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from ..scene.constants import FRONT_TRIANGLES, SSBB_SCALE
from .constants import (
    FOLD_MARGIN_FRACTION,
    FOLD_MARGIN_MIN_PX,
    FOLD_MIN_HALF_PX,
    FOLD_SIDE_FRACTION,
    FRONT_RINGS,
)

__all__ = [
    "FACE_NAMES",
    "FoldLayout",
    "Rect",
    "direction_from_face",
    "env_from_eye",
    "face_ndc",
    "fold_layout",
    "fold_rect",
    "reflect_env_from_eye",
]

FACE_NAMES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")  # GL_TEXTURE_CUBE_MAP_POSITIVE_X + index

# face index -> (major axis, sign, (s axis, s sign), (t axis, t sign))  ES 2.0 Table 3.21
_FACE_TABLE = {
    0: (0, 1.0, (2, -1.0), (1, -1.0)),
    1: (0, -1.0, (2, 1.0), (1, -1.0)),
    2: (1, 1.0, (0, 1.0), (2, 1.0)),
    3: (1, -1.0, (0, 1.0), (2, -1.0)),
    4: (2, 1.0, (0, 1.0), (1, -1.0)),
    5: (2, -1.0, (0, -1.0), (1, -1.0)),
}


@dataclass(frozen=True)
class Rect:
    """An axis-aligned image rectangle by centre and half-size, image pixels (v down)."""

    cx: float
    cy: float
    hw: float
    hh: float

    def point(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Image points at fold coordinates ``x, y`` in [-1, 1] (y = +1 is the top edge)."""
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        return np.stack([self.cx + x * self.hw, self.cy - y * self.hh], axis=-1)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(x0, y0, x1, y1) in image pixels."""
        return (self.cx - self.hw, self.cy - self.hh, self.cx + self.hw, self.cy + self.hh)


def face_ndc(face: int, c: np.ndarray) -> np.ndarray:
    """NDC of cube points ``c`` (N, 3) on ``face`` when drawn into that face: (N, 2) float64."""
    axis, _sign, (sa, ss), (ta, ts) = _FACE_TABLE[face]
    c = np.asarray(c, dtype=np.float64)
    ma = np.abs(c[:, axis])
    return np.stack([ss * c[:, sa] / ma, ts * c[:, ta] / ma], axis=-1)


def direction_from_face(face: int, s: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Cube-frame direction of face texel coordinates ``s, t`` in [0, 1]: (N, 3) float64.

    The inverse of GL's lookup: ``textureCube(env, d)`` reads texel (s, t) of ``face``.
    """
    axis, sign, (sa, ss), (ta, ts) = _FACE_TABLE[face]
    s = np.atleast_1d(np.asarray(s, dtype=np.float64))
    t = np.atleast_1d(np.asarray(t, dtype=np.float64))
    d = np.zeros((s.size, 3))
    d[:, axis] = sign
    d[:, sa] = ss * (2.0 * s.ravel() - 1.0)
    d[:, ta] = ts * (2.0 * t.ravel() - 1.0)
    return d


def fold_rect(ssbb: tuple[float, float, float, float], size: tuple[int, int], scale: float) -> Rect:
    """The back-face rectangle S: the SSBB scaled about its centre and clamped.

    Parameters
    ----------
    ssbb : (x0, y0, x1, y1)
        Image pixels; may be a point, cover the whole image, or extend past it.
    size : (width, height)
    scale : float
        Growth factor >= 1 about the centre.

    Returns
    -------
    Rect
        Kept ``margin = max(FOLD_MARGIN_MIN_PX, FOLD_MARGIN_FRACTION * min(W, H))`` inside
        the image extent ``[-0.5, W - 0.5] x [-0.5, H - 0.5]`` so every trapezoid keeps an
        area, and at least ``FOLD_MIN_HALF_PX`` in half-size (both capped at a quarter of
        the short side on tiny images).
    """
    w, h = size
    x0, y0, x1, y1 = (float(v) for v in ssbb)
    if not all(np.isfinite([x0, y0, x1, y1])) or x1 < x0 or y1 < y0:
        raise ConfigError(f"ssbb must be finite with x0 <= x1, y0 <= y1, got {ssbb!r}")
    if not (np.isfinite(scale) and scale >= 1.0):
        raise ConfigError(f"ssbb scale must be >= 1, got {scale!r}")
    # On tiny images both are capped at a quarter of the short side, so the clamp range
    # never inverts (lo + min_half <= hi - min_half always holds).
    short = float(min(w, h))
    margin = min(max(FOLD_MARGIN_MIN_PX, FOLD_MARGIN_FRACTION * short), short / 4.0)
    mh = min(FOLD_MIN_HALF_PX, short / 4.0)
    lo_x, hi_x = -0.5 + margin, w - 0.5 - margin
    lo_y, hi_y = -0.5 + margin, h - 0.5 - margin
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    hw, hh = 0.5 * (x1 - x0) * scale, 0.5 * (y1 - y0) * scale
    bx0, bx1 = max(cx - hw, lo_x), min(cx + hw, hi_x)
    by0, by1 = max(cy - hh, lo_y), min(cy + hh, hi_y)
    # Collapsed (a point, or entirely clamped away): grow around the clamped centre.
    ccx = min(max(0.5 * (bx0 + bx1), lo_x + mh), hi_x - mh)
    ccy = min(max(0.5 * (by0 + by1), lo_y + mh), hi_y - mh)
    if bx1 - bx0 < 2 * mh:
        bx0, bx1 = ccx - mh, ccx + mh
    if by1 - by0 < 2 * mh:
        by0, by1 = ccy - mh, ccy + mh
    return Rect(0.5 * (bx0 + bx1), 0.5 * (by0 + by1), 0.5 * (bx1 - bx0), 0.5 * (by1 - by0))


def _image_rect(size: tuple[int, int]) -> Rect:
    w, h = size
    return Rect((w - 1) / 2.0, (h - 1) / 2.0, w / 2.0, h / 2.0)


def _side_rect(inner: Rect, size: tuple[int, int], fraction: float) -> Rect:
    outer = _image_rect(size)
    lerp = lambda a, b: a + fraction * (b - a)  # noqa: E731
    return Rect(
        lerp(inner.cx, outer.cx),
        lerp(inner.cy, outer.cy),
        lerp(inner.hw, outer.hw),
        lerp(inner.hh, outer.hh),
    )


def _homography(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """3x3 H with dst ~ H [src, 1] for 4 point pairs (DLT with h33 = 1)."""
    a = []
    b = []
    for (x, y), (u, v) in zip(src, dst):
        a.append([x, y, 1, 0, 0, 0, -u * x, -u * y])
        a.append([0, 0, 0, x, y, 1, -v * x, -v * y])
        b += [u, v]
    hv = np.linalg.solve(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64))
    return np.append(hv, 1.0).reshape(3, 3)


@dataclass(frozen=True)
class FoldLayout:
    """Everything the cube-map pass draws, and what a CPU reference needs to fold the same.

    Attributes
    ----------
    size : (width, height)
        Image size, px.
    inner, side : Rect
        S (back face) and M (outer edge of the side faces), image pixels.
    face_regions : dict face -> (4, 2) float64
        Image-pixel quad of faces 0..3 and 5 in the order of ``face_corners``.
    face_corners : dict face -> (4, 3) float64
        The matching cube corners (entries +-1).
    vertices : dict face -> (K, 5) float32
        Triangle-list vertex rows ``x_ndc, y_ndc, s q, t q, q`` for each face 0..5.
    projective : bool
    front_triangles : int
    """

    size: tuple[int, int]
    inner: Rect
    side: Rect
    face_regions: dict[int, np.ndarray]
    face_corners: dict[int, np.ndarray]
    vertices: dict[int, np.ndarray]
    projective: bool
    front_triangles: int


def _face_square(face: int) -> np.ndarray:
    axis, sign, (sa, _), (ta, _) = _FACE_TABLE[face]
    out = np.zeros((4, 3))
    out[:, axis] = sign
    for i, (a, b) in enumerate(((-1, -1), (1, -1), (1, 1), (-1, 1))):
        out[i, sa] = a
        out[i, ta] = b
    return out


def _tex(points: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Camera texture coordinates of image pixels ``points`` (..., 2): pixel centres."""
    w, h = size
    return np.stack([(points[..., 0] + 0.5) / w, (points[..., 1] + 0.5) / h], axis=-1)


def fold_layout(
    ssbb: tuple[float, float, float, float],
    size: tuple[int, int],
    *,
    scale: float = SSBB_SCALE,
    projective: bool = True,
    front_triangles: int = FRONT_TRIANGLES,
    side_fraction: float = FOLD_SIDE_FRACTION,
) -> FoldLayout:
    """Lay out the six cube faces for one SSBB (see the module docstring).

    Parameters
    ----------
    ssbb : (x0, y0, x1, y1)
        The (unscaled) screen-space bounding box, image pixels.
    size : (width, height)
        Image size, px.
    scale : float
        SSBB growth (>= 1).
    projective : bool
        Projective (q) texture coordinates for the side trapezoids, else affine.
    front_triangles : int
        Triangles of the front-face fan, a multiple of 4 in [4, 256].
    side_fraction : float
        Where the side faces end between S (0) and the image border (1).
    """
    if front_triangles % 4 or not 4 <= front_triangles <= 256:
        raise ConfigError(
            f"front_triangles must be a multiple of 4 in [4, 256], got {front_triangles!r}"
        )
    if not 0.0 < side_fraction < 1.0:
        raise ConfigError(f"side_fraction must be in (0, 1), got {side_fraction!r}")
    inner = fold_rect(ssbb, size, scale)
    side = _side_rect(inner, size, side_fraction)
    regions: dict[int, np.ndarray] = {}
    corners: dict[int, np.ndarray] = {}
    verts: dict[int, np.ndarray] = {}
    for face in (0, 1, 2, 3, 5):
        c = _face_square(face)
        img = np.where(
            (c[:, 2] < 0)[:, None], inner.point(c[:, 0], c[:, 1]), side.point(c[:, 0], c[:, 1])
        )
        ndc = face_ndc(face, c)
        tex = _tex(img, size)
        if projective:
            hmat = _homography(ndc, tex)
            q = (np.hstack([ndc, np.ones((4, 1))]) @ hmat.T)[:, 2]
            q = q / np.mean(q)  # scale-free; the mean is positive for a convex quad
        else:
            q = np.ones(4)
        rows = np.hstack([ndc, tex * q[:, None], q[:, None]])
        verts[face] = rows[[0, 1, 2, 0, 2, 3]].astype(np.float32)
        regions[face] = img
        corners[face] = c
    verts[4] = _front_fan(inner, side, size, front_triangles)
    return FoldLayout(size, inner, side, regions, corners, verts, projective, front_triangles)


def _perimeter(n: int) -> np.ndarray:
    """n + 1 points walking the square [-1, 1]^2 boundary once, corners included: (n+1, 2)."""
    per_side = n // 4
    t = np.linspace(-1.0, 1.0, per_side + 1)[:-1]
    one = np.ones_like(t)
    sides = [
        np.stack([t, -one], -1),  # bottom, left → right
        np.stack([one, t], -1),  # right, bottom → top
        np.stack([-t, one], -1),  # top, right → left
        np.stack([-one, -t], -1),  # left, top → bottom
    ]
    pts = np.concatenate(sides)
    return np.vstack([pts, pts[:1]])


def _front_fan(inner: Rect, side: Rect, size: tuple[int, int], n: int) -> np.ndarray:
    """The front face: n sectors around its centre, each cut into FRONT_RINGS rings.

    A front-face point at fraction r of the way from the centre to the rim point F(tau)
    shows the image point ``lerp(B(tau), M(tau), r)``: the rim is M's boundary (seamless
    with the side faces), the centre the image border B. Sectors share their edges, so
    the only discontinuity left is inside the innermost ring, where every B(tau) meets.
    """
    outer = _image_rect(size)
    rim = _perimeter(n)  # (n + 1, 2)
    radii = np.linspace(0.0, 1.0, FRONT_RINGS + 1)
    # Grid of (sector edge k, ring j) vertices, plus each sector's apex at its mid-point.
    pts = rim[:, None, :]  # (n + 1, 1, 2)
    r = radii[None, :, None]  # (1, R + 1, 1)
    face_xy = pts * r  # (n + 1, R + 1, 2) points on the +Z face
    img = (1.0 - r) * outer.point(pts[..., 0], pts[..., 1]) + r * side.point(
        pts[..., 0], pts[..., 1]
    )
    mid = 0.5 * (rim[:-1] + rim[1:])  # (n, 2)
    apex_img = outer.point(mid[:, 0], mid[:, 1])  # (n, 2)

    def rows(xy: np.ndarray, im: np.ndarray) -> np.ndarray:
        # +Z face: s_c = +X, t_c = -Y (ES 2.0 Table 3.21), |m_a| = 1.
        ndc = np.stack([xy[..., 0], -xy[..., 1]], axis=-1)
        return np.concatenate([ndc, _tex(im, size), np.ones((*xy.shape[:-1], 1))], axis=-1)

    grid = rows(face_xy, img)  # (n + 1, R + 1, 5)
    apex = rows(np.zeros((n, 2)), apex_img)  # (n, 5)
    a0, a1 = grid[:-1, :-1], grid[:-1, 1:]  # sector edge k, rings j and j + 1
    b0, b1 = grid[1:, :-1], grid[1:, 1:]  # sector edge k + 1
    # The centre: one triangle per sector (a quad would be degenerate there).
    centre = np.stack([apex, a1[:, 0], b1[:, 0]], axis=1)  # (n, 3, 5)
    quads = np.stack([a0, a1, b1, a0, b1, b0], axis=2)[:, 1:]  # (n, R - 1, 6, 5)
    out = np.concatenate([centre, quads.reshape(n, -1, 5)], axis=1)
    return out.reshape(-1, 5).astype(np.float32)


def env_from_eye(projection: np.ndarray, inner: Rect, size: tuple[int, int]) -> np.ndarray:
    """The eye → fold-frame direction map, (3, 3) float64 row-major (``u_env_from_eye``).

    For an eye direction d with clip ``(c_x, c_y, ., w) = P (d, 0)``, the image pixel is
    ``u = (c_x / w + 1) W / 2 - 0.5``, ``v = (1 - c_y / w) H / 2 - 0.5`` (GL viewport), and
    its back-face fold coordinates are ``X = (u - S.cx) / S.hw``, ``Y = -(v - S.cy) / S.hh``,
    ``Z = -1``. Multiplying through by w > 0 makes this linear in d; the same matrix
    extends the fold to directions toward the viewer (w <= 0 → Z >= 0, the front face).

    Parameters
    ----------
    projection : (4, 4) float64
        The GL projection (row-major) the objects are drawn with.
    inner : Rect
        S, from :func:`fold_rect`.
    """
    p = np.asarray(projection, dtype=np.float64)
    w, h = size
    p0, p1, p3 = p[0, :3], p[1, :3], p[3, :3]
    row_x = (0.5 * w * p0 + (0.5 * w - 0.5 - inner.cx) * p3) / inner.hw
    row_y = (0.5 * h * p1 - (0.5 * h - 0.5 - inner.cy) * p3) / inner.hh
    return np.stack([row_x, row_y, -p3])


def reflect_env_from_eye(projection: np.ndarray, inner: Rect, size: tuple[int, int]) -> np.ndarray:
    """Rotation taking the eye ray through S's centre to -Z, eye +Y kept up: (3, 3) float64.

    Parameters as :func:`env_from_eye`. Proper (det +1): directions keep their angles.
    """
    p = np.asarray(projection, dtype=np.float64)
    w, h = size
    # Eye direction through S's centre: invert the projection of (x_ndc, y_ndc) at z = -1.
    x_ndc = 2.0 * (inner.cx + 0.5) / w - 1.0
    y_ndc = 1.0 - 2.0 * (inner.cy + 0.5) / h
    a = np.array([[p[0, 0], p[0, 1]], [0.0, p[1, 1]]])
    # P (x, y, -1, 0) has w = 1: x_ndc = P00 x + P01 y - P02, y_ndc = P11 y - P12.
    xy = np.linalg.solve(a, np.array([x_ndc + p[0, 2], y_ndc + p[1, 2]]))
    fwd = np.array([xy[0], xy[1], -1.0])
    back = -fwd / np.linalg.norm(fwd)  # the fold frame's +Z (toward the viewer)
    up = np.array([0.0, 1.0, 0.0])
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    return np.stack([right, up, back])
