"""Reference Ropinski fold evaluated exactly per texel on the CPU (numpy).

What is shared with the code under test is only the *definition* of the fold, i.e. which image
region belongs to which cube face: the back-face rectangle S (the scaled, clamped SSBB) and the
rectangle M where the side faces end, both taken from
:func:`andar_py.render.fold.fold_layout` (``layout.inner`` / ``layout.side``). How a texel is
mapped into its region is computed here from first principles, with no triangles, no
rasteriser, no texture-coordinate interpolation and no q-coordinates:

* back face -Z: the linear map of the face square onto S;
* side faces +-X, +-Y: the exact projective map (homography, Heckbert's closed-form square →
  quad) of the face square onto its trapezoid, face corners with Z = -1 on S and Z = +1 on M;
* front face +Z: the continuous limit of the fan the renderer cuts into ``n`` triangles. A face
  point ``rho * e`` (``e`` on the face boundary, ``rho = max(|X|, |Y|)`` in [0, 1]) maps to
  ``(1 - rho) B(e) + rho M(e)``, ``B`` and ``M`` being the image border and M's boundary in
  direction ``e``: at the rim the front face continues the side faces, at its centre it shows
  the image border in that direction. A fan of ``n`` triangles with affine coordinates equals
  this map on its rim and differs inside by ``(1 - rho) |B(mid) - B(e)|``, which shrinks as 1/n.

The fold is continuous across every edge (the regions meet), and seamless in parametrisation
across the edges with the back and front faces; along the diagonal edges between two side
faces each trapezoid's homography spaces the same image segment differently, the projective
fold's inherent seam.

Texels are addressed by the GL cube-map table (:mod:`.ref_cubemap`); the camera frame is
sampled bilinearly at the exact image point with edge clamping, as a LINEAR, CLAMP_TO_EDGE
texture would be. Fold frame: X right, Y up, Z toward the viewer; image pixels: origin
top-left, y down, pixel centres at integers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .ref_cubemap import face_directions

__all__ = [
    "FoldRegions",
    "bilinear",
    "fold_cube",
    "fold_lookup",
    "fold_points",
    "square_to_quad",
]


@dataclass(frozen=True)
class FoldRegions:
    """The fold's two rectangles by centre and half-size (image pixels) and the image size."""

    inner: tuple[float, float, float, float]  # S: cx, cy, hw, hh
    side: tuple[float, float, float, float]  # M: cx, cy, hw, hh
    size: tuple[int, int]  # width, height

    @classmethod
    def from_layout(cls, layout: Any) -> FoldRegions:
        """Take S and M from a :class:`andar_py.render.fold.FoldLayout`."""
        i, s = layout.inner, layout.side
        return cls(
            (i.cx, i.cy, i.hw, i.hh),
            (s.cx, s.cy, s.hw, s.hh),
            tuple(layout.size),  # type: ignore[arg-type]
        )

    @property
    def border(self) -> tuple[float, float, float, float]:
        """The image's outer edge ``[-0.5, W - 0.5] x [-0.5, H - 0.5]`` as centre/half-size."""
        w, h = self.size
        return ((w - 1) / 2.0, (h - 1) / 2.0, w / 2.0, h / 2.0)


def _rect_point(r: tuple[float, float, float, float], x: np.ndarray, y: np.ndarray) -> np.ndarray:
    cx, cy, hw, hh = r
    return np.stack([cx + x * hw, cy - y * hh], axis=-1)


def square_to_quad(quad: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Projective map of the unit square onto ``quad`` (Heckbert 1989, "Fundamentals of Texture
    Mapping and Image Warping", §2.2.3): corners (0,0), (1,0), (1,1), (0,1) → quad[0..3].

    Parameters
    ----------
    quad : (4, 2) float64
    u, v : (...,) float64
        Square coordinates in [0, 1].

    Returns
    -------
    (..., 2) float64
    """
    (x0, y0), (x1, y1), (x2, y2), (x3, y3) = np.asarray(quad, dtype=np.float64)
    sx, sy = x0 - x1 + x2 - x3, y0 - y1 + y2 - y3
    if abs(sx) < 1e-12 and abs(sy) < 1e-12:
        g = h = 0.0
        a, b, c = x1 - x0, x3 - x0, x0
        d, e, f = y1 - y0, y3 - y0, y0
    else:
        dx1, dx2, dy1, dy2 = x1 - x2, x3 - x2, y1 - y2, y3 - y2
        den = dx1 * dy2 - dx2 * dy1
        g = (sx * dy2 - dx2 * sy) / den
        h = (dx1 * sy - sx * dy1) / den
        a, b, c = x1 - x0 + g * x1, x3 - x0 + h * x3, x0
        d, e, f = y1 - y0 + g * y1, y3 - y0 + h * y3, y0
    w = g * u + h * v + 1.0
    return np.stack([(a * u + b * v + c) / w, (d * u + e * v + f) / w], axis=-1)


# Side faces: (major axis, sign, in-face axis) -- the in-face axis is X or Y, the other is Z.
_SIDES = {0: (0, 1.0, 1), 1: (0, -1.0, 1), 2: (1, 1.0, 0), 3: (1, -1.0, 0)}


def fold_points(regions: FoldRegions, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Image point that the exact fold assigns to each fold-frame direction.

    Parameters
    ----------
    regions : FoldRegions
    d : (N, 3) float64
        Fold-frame directions (any length > 0).

    Returns
    -------
    points : (N, 2) float64
        Image pixels.
    face : (N,) int64
        Cube face (GL order +X, -X, +Y, -Y, +Z, -Z) by the direction's major axis.
    """
    d = np.asarray(d, dtype=np.float64).reshape(-1, 3)
    a = np.abs(d)
    major = np.argmax(a, axis=1)  # ties: x, then y, then z
    sign = np.sign(d[np.arange(len(d)), major])
    face = np.where(
        major == 0,
        np.where(sign >= 0, 0, 1),
        np.where(major == 1, np.where(sign >= 0, 2, 3), np.where(sign >= 0, 4, 5)),
    )
    m = a[np.arange(len(d)), major]
    c = d / np.where(m > 0, m, 1.0)[:, None]  # cube point, major entry +-1
    out = np.zeros((len(d), 2))
    # Back face: linear onto S.
    sel = face == 5
    out[sel] = _rect_point(regions.inner, c[sel, 0], c[sel, 1])
    # Side faces: homography of the (in-face, Z) square onto the trapezoid.
    for f, (axis, sgn, along) in _SIDES.items():
        sel = face == f
        if not sel.any():
            continue
        corners_cube = []  # (along, Z) for square corners (0,0), (1,0), (1,1), (0,1)
        for along_v, z_v in ((-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)):
            p = np.zeros(3)
            p[axis] = sgn
            p[along] = along_v
            p[2] = z_v
            corners_cube.append(p)
        quad = np.array(
            [
                _rect_point(
                    regions.inner if p[2] < 0 else regions.side, np.array(p[0]), np.array(p[1])
                )
                for p in corners_cube
            ]
        )
        u = 0.5 * (c[sel, along] + 1.0)
        v = 0.5 * (c[sel, 2] + 1.0)
        out[sel] = square_to_quad(quad, u, v)
    # Front face: (1 - rho) B(e) + rho M(e).
    sel = face == 4
    if sel.any():
        x, y = c[sel, 0], c[sel, 1]
        rho = np.maximum(np.abs(x), np.abs(y))
        safe = np.where(rho > 0, rho, 1.0)
        ex, ey = np.where(rho > 0, x / safe, 1.0), np.where(rho > 0, y / safe, 0.0)
        out[sel] = (1.0 - rho)[:, None] * _rect_point(regions.border, ex, ey) + rho[
            :, None
        ] * _rect_point(regions.side, ex, ey)
    return out, face.astype(np.int64)


def bilinear(image: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Bilinear sample of ``image`` (H, W[, C]) at pixel ``points`` (N, 2), edges clamped.

    Pixel centres are at integers, as a LINEAR texture sampled at ``((x + 0.5) / W, (y + 0.5)
    / H)``. Returns (N, C) float64 (C = 1 for a grey image).
    """
    img = np.asarray(image, dtype=np.float64)
    if img.ndim == 2:
        img = img[..., None]
    h, w = img.shape[:2]
    x = np.clip(points[:, 0], 0.0, w - 1.0)
    y = np.clip(points[:, 1], 0.0, h - 1.0)
    x0 = np.minimum(np.floor(x).astype(np.int64), w - 2 if w > 1 else 0)
    y0 = np.minimum(np.floor(y).astype(np.int64), h - 2 if h > 1 else 0)
    x1 = np.minimum(x0 + 1, w - 1)
    y1 = np.minimum(y0 + 1, h - 1)
    fx = (x - x0)[:, None]
    fy = (y - y0)[:, None]
    top = img[y0, x0] * (1 - fx) + img[y0, x1] * fx
    bot = img[y1, x0] * (1 - fx) + img[y1, x1] * fx
    return np.asarray(top * (1 - fy) + bot * fy, dtype=np.float64)


def fold_cube(image: np.ndarray, regions: FoldRegions, face_px: int) -> np.ndarray:
    """The whole cube map the exact fold produces at ``face_px`` texels per face edge.

    Returns
    -------
    (6, face_px, face_px, C) float64
        GL face order; row j holds t in [j / S, (j + 1) / S) (see :mod:`.ref_cubemap`).
    """
    dirs = face_directions(face_px).reshape(-1, 3)
    pts, _ = fold_points(regions, dirs)
    vals = bilinear(image, pts)
    return vals.reshape(6, face_px, face_px, -1)


def fold_lookup(image: np.ndarray, regions: FoldRegions, d: np.ndarray) -> np.ndarray:
    """``textureCube`` of an infinitely fine exact fold: the frame sampled where the fold maps
    each fold-frame direction ``d`` (..., 3). Returns (..., C) float64."""
    shape = d.shape[:-1]
    pts, _ = fold_points(regions, d.reshape(-1, 3))
    vals = bilinear(image, pts)
    return vals.reshape(*shape, -1)
