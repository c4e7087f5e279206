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


def _masked_median(v: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """Row medians of ``v`` (S, K) over the ``valid`` entries, (S,) float64 (NaN if none)."""
    n = valid.sum(axis=1)
    srt = np.sort(np.where(valid, v, np.inf), axis=1)
    rows = np.arange(len(v))
    m = 0.5 * (srt[rows, np.maximum((n - 1) // 2, 0)] + srt[rows, np.maximum(n // 2, 0)])
    return np.where(n > 0, m, np.nan)


def _pca_lines(pts: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Principal-axis lines of S point sets at once: pts (S, K, 2), weights (S, K) → (S, 3).

    ``arMatrixPCA``'s fit in closed form: the principal axis of ``[[sxx, sxy], [sxy, syy]]``
    is at ``atan2(2 sxy, sxx - syy) / 2``. The weighted moments come from one product, taken
    about each set's first point (so no precision is lost to large pixel coordinates). Rows
    without weight give NaN.
    """
    w = weights.astype(np.float64)
    q = pts - pts[:, :1, :]
    x, y = q[..., 0], q[..., 1]
    feats = np.stack([np.ones_like(x), x, y, x * x, y * y, x * y], axis=2)
    m0, mx, my, mxx, myy, mxy = np.einsum("sk,skf->fs", w, feats)
    with np.errstate(invalid="ignore", divide="ignore"):
        cx, cy = mx / m0, my / m0
    sxx = mxx - mx * cx
    syy = myy - my * cy
    sxy = mxy - mx * cy
    theta = 0.5 * np.arctan2(2.0 * sxy, sxx - syy)
    a, b = np.sin(theta), -np.cos(theta)
    ox = cx + pts[:, 0, 0]
    oy = cy + pts[:, 0, 1]
    return np.stack([a, b, -(a * ox + b * oy)], axis=1)


def intersect_lines(lines: np.ndarray) -> np.ndarray | None:
    """Corners ``v[i] = line[i-1] × line[i]`` (``arGetLine``); None if two lines are parallel.

    Parameters
    ----------
    lines : (4, 3) float64

    Returns
    -------
    (4, 2) float64 or None
    """
    # Plain floats: four 2x2 solves cost less than the numpy calls that would vectorise them.
    ls = lines.tolist()
    out = []
    for i in range(4):
        a1, b1, c1 = ls[i - 1]
        a2, b2, c2 = ls[i]
        wv = a1 * b2 - b1 * a2
        if not (abs(wv) >= 1e-9 and math.isfinite(wv)):
            return None
        x, y = (b1 * c2 - c1 * b2) / wv, (c1 * a2 - a1 * c2) / wv
        if not (math.isfinite(x) and math.isfinite(y)):
            return None
        out.append((x, y))
    return np.array(out)


def side_lines(
    points: np.ndarray,
    sides: np.ndarray,
    camera: CameraParams | Lens | None,
    *,
    robust: bool = True,
) -> np.ndarray:
    """Port of ``arGetLine`` (``lib/SRC/AR/arUtil.c``): one ideal-space line per side.

    Each side's chain points, minus ``int((n + 1) · 0.05 + 0.5)`` at both ends, are undistorted
    and fitted by their principal axis (:func:`_robust_lines`; ``robust=False``: one fit, as
    ``arGetLine`` does, enough as the start of :func:`refine_edges`, which refits robustly).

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
    idx = []
    for st, en in sides:
        m = int(en - st + 1)
        drop = int((m + 1) * LINE_END_DROP + 0.5)
        lo, hi = int(st) + drop, int(en) - drop
        if hi - lo < 1:
            lo, hi = int(st), int(en)
        idx.append((lo, hi - lo + 1))
    counts = np.array([c for _, c in idx])
    kmax = int(counts.max())
    steps = np.arange(kmax)
    valid = steps[None, :] < counts[:, None]
    chain = (np.array([lo for lo, _ in idx])[:, None] + np.minimum(steps, counts[:, None] - 1)) % n
    ideal = as_lens(camera).to_ideal(points[chain.ravel()]).reshape(4, kmax, 2)
    return _robust_lines(ideal, valid) if robust else _pca_lines(ideal, valid)


def _robust_lines(pts: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """Principal-axis lines refitted without points over ``max(1 px, 3 robust sigmas)`` away,
    up to 3 rounds per side: pts (4, K, 2), valid (4, K) → (4, 3).

    ``arGetLine`` fits every point; a corner eaten by glare bends the chain's end into an arc
    that would tilt the line, so such points are dropped here. A side stops when a round
    changes nothing or would keep fewer than ``max(4, n // 3)`` points.
    """
    line = _pca_lines(pts, valid)
    keep = valid.copy()
    active = np.ones(len(pts), dtype=bool)
    need = np.maximum(4, valid.sum(axis=1) // 3)
    for _ in range(3):
        res = np.abs(np.einsum("skd,sd->sk", pts, line[:, :2]) + line[:, 2:3])
        mad = _masked_median(res, keep)
        new_keep = valid & (res <= np.maximum(1.0, 3.0 * 1.4826 * mad)[:, None])
        active &= (new_keep.sum(axis=1) >= need) & np.any(new_keep != keep, axis=1)
        if not active.any():
            break
        keep = np.where(active[:, None], new_keep, keep)
        line = np.where(active[:, None], _pca_lines(pts, keep), line)
    return line


def refine_edges(
    gray: np.ndarray,
    corners: np.ndarray,
    camera: CameraParams | Lens | None = None,
    *,
    light_outside: bool = True,
    search_px: float = EDGE_SEARCH_PX,
    origin: tuple[float, float] = (0.0, 0.0),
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
        The frame, or a crop of it (``origin``).
    corners : (4, 2) float64
        Current corners in ideal pixels, cyclic order.
    light_outside : bool
        True for a marker's outer outline (dark inside), False for a border's inner edge.
    search_px : float
        Half-length of the profiles, px (shortened on small quads).
    origin : (x, y)
        Frame pixel of ``gray[0, 0]`` when ``gray`` is a crop of the frame.

    Returns
    -------
    (4, 3) float64 or None
        Refined lines (``a x + b y + c = 0``, ideal pixels); None if a side has too few edges.
    """
    centre = corners.mean(axis=0)
    a = corners
    b = corners[[1, 2, 3, 0]]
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
    steps = np.arange(kmax)
    frac = 0.12 + 0.76 * np.minimum(steps[None, :], k[:, None] - 1) / (k[:, None] - 1)
    base = a[:, None, :] + frac[..., None] * d[:, None, :]  # (4, kmax, 2)
    # Each profile's samples, mapped through the lens: the distortion is smooth over a few
    # pixels, so each profile is distorted at its ends and middle only and the samples between
    # are placed by quadratic (Lagrange) interpolation (exact to the distortion's third
    # derivative over ±r, below 1e-5 px for real lenses).
    ends = np.stack([base - r * normal[:, None, :], base, base + r * normal[:, None, :]])
    mapped = as_lens(camera).to_observed(ends.reshape(-1, 2)).reshape(3, 4, kmax, 2)
    u = offsets / r
    weights = np.stack([0.5 * u * (u - 1.0), 1.0 - u * u, 0.5 * u * (u + 1.0)])  # (3, n)
    # (n, 4·kmax·2) by one matrix product, then (4, kmax, n, 2) for the two-channel map.
    obs = (weights.T @ mapped.reshape(3, -1)).reshape(len(offsets), 4, kmax, 2)
    obs -= np.asarray(origin, dtype=np.float64)
    maps = np.ascontiguousarray(obs.transpose(1, 2, 0, 3), dtype=np.float32).reshape(-1, 1, 2)
    vals = cv2.remap(gray, maps, None, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
    prof = vals.reshape(4, kmax, len(offsets)).astype(np.float64)
    deriv = np.diff(prof, axis=2)
    peak = deriv.max(axis=2)
    mids = 0.5 * (offsets[1:] + offsets[:-1])
    # Centroid of the positive derivative within 1.5 px of its peak: exact for a blurred or
    # anti-aliased step (a threshold on the derivative would bias it toward the larger half).
    at = mids[np.argmax(deriv, axis=2)]
    near = np.abs(mids[None, None, :] - at[..., None]) <= 1.5
    wgt = np.maximum(deriv, 0.0) * near
    wsum = wgt.sum(axis=2)
    shift = (wgt @ mids) / np.where(wsum > 0, wsum, 1.0)
    valid = steps[None, :] < k[:, None]
    med = _masked_median(peak, valid)
    good = valid & (peak >= EDGE_MIN_STEP) & (peak >= 0.4 * med[:, None]) & (wsum > 0)
    if np.any(good.sum(axis=1) < 4):
        return None
    p = base + shift[..., None] * normal[:, None, :]  # (4, kmax, 2) edge points
    lines = _pca_lines(p, good)
    res = np.einsum("skd,sd->sk", p, lines[:, :2]) + lines[:, 2:3]
    mad = _masked_median(np.abs(res - _masked_median(res, good)[:, None]), good)
    keep = good & (np.abs(res) <= np.maximum(3.0 * 1.4826 * mad, 0.25)[:, None])
    refit = (keep.sum(axis=1) >= 4) & (keep.sum(axis=1) < good.sum(axis=1))
    if refit.any():
        lines = np.where(refit[:, None], _pca_lines(p, keep), lines)
    return lines


def quad_area(c: np.ndarray) -> float:
    """Signed area of a (4, 2) quad, px² (positive when screen-clockwise, y down)."""
    (x0, y0), (x1, y1), (x2, y2), (x3, y3) = c.tolist()
    return 0.5 * (
        (x0 * y1 - x1 * y0) + (x1 * y2 - x2 * y1) + (x2 * y3 - x3 * y2) + (x3 * y0 - x0 * y3)
    )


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
