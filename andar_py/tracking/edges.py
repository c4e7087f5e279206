"""Side lines and corners of a square candidate: ``arGetLine``'s contour fit, subpixel edges.

- :func:`side_lines` — port of ``arGetLine`` (ARToolKit 2.72 ``lib/SRC/AR/arUtil.c``): each
  side's contour points minus ``(n + 1) · 0.05 + 0.5`` at both ends, undistorted
  (``arParamObserv2Ideal``), a principal-axis line fit (``arMatrixPCA``), refitted without
  outliers; corners are neighbouring lines' intersections (:func:`intersect_lines`).
- :func:`refine_edges` — subpixel: grey profiles across each side (bilinear, sampled in ideal
  coordinates and mapped through the distortion), the edge placed at the centroid of the
  dark→light derivative, a robust line refit. ARToolKit stops at ``arGetLine``, whose lines run
  through the dark pixels' centres, about half a pixel inside the true edge.

Conventions: image origin top-left, x right, y down, pixel centres at integers; lines
``(a, b, c)`` with ``a x + b y + c = 0`` and ``a² + b² = 1``, in ideal pixels.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import cv2
import numpy as np

from .lens import Lens, as_lens
from .patterns import BORDER_FRACTION

if TYPE_CHECKING:
    from ..camera import CameraParams

__all__ = [
    "EDGE_SEARCH_PX",
    "intersect_lines",
    "outer_from_inner",
    "quad_area",
    "refine_edges",
    "side_lines",
]

LINE_END_DROP = 0.05  # arGetLine: fraction of a side's points dropped at each end
EDGE_SEARCH_PX = 3.0  # px, half-length of the profiles across an edge (first pass)
EDGE_STEP_PX = 0.5  # px between profile samples
EDGE_MIN_STEP = 4.0  # grey levels per EDGE_STEP_PX: weaker profiles carry no edge
EDGE_SAMPLES_MAX = 48  # profiles per side


def _median(x: np.ndarray) -> float:
    """Median of a 1-D array (``np.partition``: a tenth of ``np.median``'s overhead)."""
    n = len(x)
    if n == 0:
        return math.nan
    h = n // 2
    if n % 2:
        return float(np.partition(x, h)[h])
    p = np.partition(x, [h - 1, h])
    return 0.5 * float(p[h - 1] + p[h])


def _pca_line(pts: np.ndarray, weights: np.ndarray | None = None) -> np.ndarray:
    """Line ``(a, b, c)``, ``a² + b² = 1``, ``a x + b y + c = 0``, by principal axis.

    Port of the fit in ``arGetLine`` (``arMatrixPCA``); the 2×2 eigenvector in closed form: the
    principal axis of ``[[sxx, sxy], [sxy, syy]]`` is at ``atan2(2 sxy, sxx - syy) / 2``.
    """
    if weights is None:
        mean = pts.mean(axis=0)
        d = pts - mean
        sxx = float(np.dot(d[:, 0], d[:, 0]))
        syy = float(np.dot(d[:, 1], d[:, 1]))
        sxy = float(np.dot(d[:, 0], d[:, 1]))
    else:
        wsum = weights.sum()
        mean = (weights[:, None] * pts).sum(axis=0) / wsum
        d = pts - mean
        sxx = float(np.dot(weights * d[:, 0], d[:, 0]))
        syy = float(np.dot(weights * d[:, 1], d[:, 1]))
        sxy = float(np.dot(weights * d[:, 0], d[:, 1]))
    theta = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
    dx, dy = math.cos(theta), math.sin(theta)
    a, b = dy, -dx
    return np.array([a, b, -(a * mean[0] + b * mean[1])])


def intersect_lines(lines: np.ndarray) -> np.ndarray | None:
    """Corners ``v[i] = line[i-1] × line[i]`` (``arGetLine``); None if two lines are parallel.

    Parameters
    ----------
    lines : (4, 3) float64

    Returns
    -------
    (4, 2) float64 or None
    """
    prev = np.roll(lines, 1, axis=0)
    a1, b1, c1 = prev[:, 0], prev[:, 1], prev[:, 2]
    a2, b2, c2 = lines[:, 0], lines[:, 1], lines[:, 2]
    wv = a1 * b2 - b1 * a2
    if np.any(np.abs(wv) < 1e-9) or not np.all(np.isfinite(wv)):
        return None
    corners = np.stack([b1 * c2 - c1 * b2, c1 * a2 - a1 * c2], axis=1) / wv[:, None]
    if not np.all(np.isfinite(corners)):
        return None
    return corners


def side_lines(
    points: np.ndarray, sides: np.ndarray, camera: CameraParams | Lens | None
) -> np.ndarray:
    """Port of ``arGetLine`` (``lib/SRC/AR/arUtil.c``): one ideal-space line per side.

    Each side's chain points, minus ``int((n + 1) · 0.05 + 0.5)`` at both ends, are undistorted
    and fitted by their principal axis (:func:`_robust_line`).

    Parameters
    ----------
    points : (n, 2) float64
        The outline's chain points, observed pixels of the frame.
    sides : (4, 2) int64
        ``[start, end]`` chain indices of each side (``end`` may exceed ``n``; indices wrap).
    camera : CameraParams or Lens, optional
        The lens (None: no distortion).

    Returns
    -------
    (4, 3) float64
        ``(a, b, c)`` with ``a x + b y + c = 0`` in ideal pixels, unit normals.
    """
    n = len(points)
    chunks = []
    for s, e in sides:
        m = int(e - s + 1)
        drop = int((m + 1) * LINE_END_DROP + 0.5)
        lo, hi = int(s) + drop, int(e) - drop
        if hi - lo < 1:
            lo, hi = int(s), int(e)
        chunks.append(np.arange(lo, hi + 1) % n)
    counts = [len(c) for c in chunks]
    ideal = as_lens(camera).to_ideal(points[np.concatenate(chunks)])
    lines = np.empty((4, 3))
    start = 0
    for k, cnt in enumerate(counts):
        lines[k] = _robust_line(ideal[start : start + cnt])
        start += cnt
    return lines


def _robust_line(pts: np.ndarray) -> np.ndarray:
    """PCA line refitted without points over ``max(1 px, 3 robust sigmas)`` away, 3 rounds.

    ``arGetLine`` fits every point; a corner eaten by glare bends the chain's end into an arc
    that would tilt the line, so such points are dropped here.
    """
    line = _pca_line(pts)
    keep = np.ones(len(pts), dtype=bool)
    for _ in range(3):
        res = np.abs(pts @ line[:2] + line[2])
        mad = _median(res[keep])
        new_keep = res <= max(1.0, 3.0 * 1.4826 * mad)
        if new_keep.sum() < max(4, len(pts) // 3) or np.array_equal(new_keep, keep):
            break
        keep = new_keep
        line = _pca_line(pts[keep])
    return line


def refine_edges(
    gray: np.ndarray,
    corners: np.ndarray,
    camera: CameraParams | Lens | None = None,
    *,
    light_outside: bool = True,
    search_px: float = EDGE_SEARCH_PX,
) -> np.ndarray | None:
    """Subpixel side lines from grey profiles across each side.

    For each side, up to ``EDGE_SAMPLES_MAX`` profiles perpendicular to it (away from its ends)
    are sampled bilinearly at ``EDGE_STEP_PX`` steps over ``±search_px`` in ideal coordinates and
    mapped to observed pixels through the distortion. The edge on each profile is the centroid
    of the dark→light derivative within 1.5 px of its peak (exact for a blurred or
    anti-aliased step); weak profiles (glare, a touching marker) are skipped, the line is
    fitted by principal axis and refitted without residuals above 3 robust sigmas.

    Parameters
    ----------
    gray : (H, W) float32
        The frame.
    corners : (4, 2) float64
        Current corners in ideal pixels, cyclic order.
    light_outside : bool
        True for a marker's outer outline (dark inside), False for a border's inner edge.

    Returns
    -------
    (4, 3) float64 or None
        Refined lines (``a x + b y + c = 0``, ideal pixels); None if a side has too few edges.
    """
    centre = corners.mean(axis=0)
    a = corners
    b = np.roll(corners, -1, axis=0)
    d = b - a
    length = np.linalg.norm(d, axis=1)
    if np.any(length < 4.0):
        return None
    t_dir = d / length[:, None]
    normal = np.stack([t_dir[:, 1], -t_dir[:, 0]], axis=1)
    mid = 0.5 * (a + b)
    out = np.einsum("ij,ij->i", normal, mid - centre) > 0
    sign = np.where(out == light_outside, 1.0, -1.0)
    normal = normal * sign[:, None]
    r = float(min(search_px, max(1.0, 0.12 * length.min())))
    offsets = np.arange(-r, r + 1e-9, EDGE_STEP_PX)
    k = np.clip((length / 2.0).astype(int), 6, EDGE_SAMPLES_MAX)
    kmax = int(k.max())
    # (4, kmax) positions along each side, 12 %..88 % of its length, padded with the last one.
    frac = np.empty((4, kmax))
    for i in range(4):
        f = np.linspace(0.12, 0.88, int(k[i]))
        frac[i, : k[i]] = f
        frac[i, k[i] :] = f[-1]
    base = a[:, None, :] + frac[..., None] * d[:, None, :]  # (4, kmax, 2)
    pts = base[:, :, None, :] + offsets[None, None, :, None] * normal[:, None, None, :]
    flat = pts.reshape(-1, 2)
    obs = as_lens(camera).to_observed(flat)
    mx = obs[:, 0].astype(np.float32).reshape(-1, 1)
    my = obs[:, 1].astype(np.float32).reshape(-1, 1)
    vals = cv2.remap(gray, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    prof = vals.reshape(4, kmax, len(offsets)).astype(np.float64)
    deriv = np.diff(prof, axis=2)
    peak = deriv.max(axis=2)
    mids = 0.5 * (offsets[1:] + offsets[:-1])
    # Centroid of the positive derivative within 1.5 px of its peak: exact for a blurred or
    # anti-aliased step (a threshold on the derivative would bias it toward the larger half).
    at = mids[np.argmax(deriv, axis=2)]
    near = np.abs(mids[None, None, :] - at[..., None]) <= 1.5
    wgt = np.where(near, np.clip(deriv, 0.0, None), 0.0)
    wsum = wgt.sum(axis=2)
    safe = np.where(wsum > 0, wsum, 1.0)
    shift = (wgt * mids).sum(axis=2) / safe
    lines = np.empty((4, 3))
    for i in range(4):
        ki = int(k[i])
        pk = peak[i, :ki]
        good = (pk >= EDGE_MIN_STEP) & (pk >= 0.4 * _median(pk)) & (wsum[i, :ki] > 0)
        if good.sum() < 4:
            return None
        p = base[i, :ki][good] + shift[i, :ki][good, None] * normal[i]
        line = _pca_line(p)
        res = p @ line[:2] + line[2]
        mad = _median(np.abs(res - _median(res)))
        keep = np.abs(res) <= max(3.0 * 1.4826 * mad, 0.25)
        if keep.sum() >= 4 and not keep.all():
            line = _pca_line(p[keep])
        lines[i] = line
    return lines


def quad_area(c: np.ndarray) -> float:
    """Signed area of a (4, 2) quad, px² (positive when screen-clockwise, y down)."""
    x, y = c[:, 0], c[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def outer_from_inner(inner: np.ndarray) -> np.ndarray | None:
    """Marker corners from the border's inner corners, through the square's homography."""
    b = BORDER_FRACTION
    src = np.array([[b, b], [1 - b, b], [1 - b, 1 - b], [b, 1 - b]], dtype=np.float64)
    hmat = cv2.getPerspectiveTransform(src.astype(np.float32), inner.astype(np.float32))
    unit = np.array([[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=np.float64)
    p = unit @ hmat.T
    if np.any(p[:, 2] <= 1e-9):
        return None
    return p[:, :2] / p[:, 2:3]
