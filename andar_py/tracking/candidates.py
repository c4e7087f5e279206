"""Square-marker candidates: threshold, contours, quads, line fits, subpixel corners.

The pipeline follows ARToolKit 2.72's ``arDetectMarker2`` (``lib/SRC/AR/arDetectMarker2.c``) and
``arGetLine`` (``lib/SRC/AR/arUtil.c``), with OpenCV doing the pixel loops:

1. :func:`binarize` — ``arLabeling``'s "dark" test ``pix <= thresh`` (fixed, default 100 as in
   AndAR), or ARToolKit5's Otsu / adaptive modes.
2. :func:`find_quads` — ``arLabeling`` + ``arGetContour`` + ``check_square``: outer boundaries of
   dark regions (``cv2.findContours``, 8-connected like ``labeling2``), area bounds
   (``AR_AREA_MIN`` / ``AR_AREA_MAX``), rejection of regions touching the image frame, and
   polygon fitting by recursive chord splitting (Douglas–Peucker, the same farthest-point split as
   ``get_vertex`` with ARToolKit's tolerance ``d² <= area / 75``). A five-sided outline whose
   shortest side is small (a corner cut off by glare or a thumb) keeps its four long sides. When a
   region's outline is not a quad (two markers touching, a marker running off the frame) the
   *inner* edge of its black border, if that is a quad, stands in for it (:attr:`Candidate.inner`).
3. :func:`fit_side_lines` — port of ``arGetLine``: each side's contour points minus
   ``(n + 1) · 0.05 + 0.5`` at both ends, undistorted (``arParamObserv2Ideal``), a principal-axis
   line fit (``arMatrixPCA``); corners are neighbouring lines' intersections.
4. :func:`refine_edges` — subpixel: grey profiles across each side (bilinear, sampled in ideal
   coordinates and mapped through the distortion), the edge placed at the centroid of the
   dark→light derivative, a robust line refit. ARToolKit stops at step 3, whose lines run
   through the dark pixels' centres, about half a pixel inside the true edge.

Conventions: image origin top-left, x right, y down, pixel centres at integers. Corners are in
screen-clockwise order (y down); which corner comes first is decided by pattern matching later.
"""

from __future__ import annotations

import enum
import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import cv2
import numpy as np

from ..errors import ConfigError
from .patterns import BORDER_FRACTION

if TYPE_CHECKING:
    from ..camera import CameraParams

__all__ = [
    "DEFAULT_THRESHOLD",
    "MAX_CANDIDATES",
    "MIN_AREA_PX",
    "Candidate",
    "Lens",
    "Quad",
    "ThresholdMode",
    "as_lens",
    "binarize",
    "find_candidates",
    "find_quads",
    "fit_side_lines",
    "intersect_lines",
    "parse_threshold",
    "refine_edges",
]

DEFAULT_THRESHOLD = 100  # grey level; AndAR's fixed `thresh` (AR_DEFAULT_LABELING_THRESH)
MIN_AREA_PX = 100.0  # px², smallest quad kept (a 10×10 px marker)
MAX_AREA_FRACTION = 0.95  # of the image area, largest quad kept
MAX_CANDIDATES = 30  # quads kept per frame, largest first (AR_SQUARE_MAX)
FRAME_MARGIN_PX = 1  # a region reaching this close to the image edge is cut off (arDetectMarker2)
VERTEX_TOLERANCE = 1.0 / 75.0  # check_square: squared chord distance <= area · this
LINE_END_DROP = 0.05  # arGetLine: fraction of a side's points dropped at each end
CHAMFER_MAX = 0.35  # a 5th side shorter than this × mean side is a cut-off corner
ADAPTIVE_BIAS = 7  # grey levels below the local mean that count as dark (AR5 bias -7)
EDGE_SEARCH_PX = 3.0  # px, half-length of the profiles across an edge (first pass)
EDGE_STEP_PX = 0.5  # px between profile samples
EDGE_MIN_STEP = 4.0  # grey levels per EDGE_STEP_PX: weaker profiles carry no edge
EDGE_SAMPLES_MAX = 48  # profiles per side
LENS_TABLE_MAX_PX = 1_500_000  # undistortion-table entries at most (larger frames: every k px)


class ThresholdMode(enum.Enum):
    """Automatic threshold modes (ARToolKit5 ``AR_LABELING_THRESH_MODE_AUTO_*``)."""

    OTSU = "otsu"
    ADAPTIVE = "adaptive"


def parse_threshold(threshold: int | str | ThresholdMode) -> int | ThresholdMode:
    """Validate a threshold: an int 0..255, ``"otsu"``, ``"adaptive"`` (or a numeric string)."""
    if isinstance(threshold, ThresholdMode):
        return threshold
    if isinstance(threshold, str):
        key = threshold.strip().lower()
        for mode in ThresholdMode:
            if key == mode.value:
                return mode
        if key.lstrip("+-").isdigit():
            threshold = int(key)
        else:
            raise ConfigError(f"threshold must be 0..255, 'otsu' or 'adaptive', got {threshold!r}")
    if isinstance(threshold, bool) or not isinstance(threshold, (int, np.integer)):
        raise ConfigError(f"threshold must be 0..255, 'otsu' or 'adaptive', got {threshold!r}")
    if not 0 <= int(threshold) <= 255:
        raise ConfigError(f"threshold must be 0..255, got {threshold!r}")
    return int(threshold)


def binarize(
    gray: np.ndarray, threshold: int | str | ThresholdMode = DEFAULT_THRESHOLD
) -> np.ndarray:
    """Mark dark pixels (port of ``arLabeling``'s test ``pix <= thresh``).

    Parameters
    ----------
    gray : (H, W) uint8
    threshold : int, "otsu" or "adaptive"
        Fixed grey level (AndAR: 100), Otsu's level for the frame, or a local-mean threshold
        (pixels ``ADAPTIVE_BIAS`` below the mean of a window ~1/8 of the frame).

    Returns
    -------
    (H, W) uint8
        255 where dark, 0 elsewhere; the 1-pixel frame is cleared as ``labeling2`` does.
    """
    t = parse_threshold(threshold)
    if t is ThresholdMode.OTSU:
        _, mask = cv2.threshold(gray, 0, 255, cv2.THRESH_BINARY_INV | cv2.THRESH_OTSU)
    elif t is ThresholdMode.ADAPTIVE:
        block = max(9, (min(gray.shape[:2]) // 8) | 1)
        mask = cv2.adaptiveThreshold(
            gray, 255, cv2.ADAPTIVE_THRESH_MEAN_C, cv2.THRESH_BINARY_INV, block, ADAPTIVE_BIAS
        )
    else:
        _, mask = cv2.threshold(gray, int(t), 255, cv2.THRESH_BINARY_INV)
    mask[0, :] = 0
    mask[-1, :] = 0
    mask[:, 0] = 0
    mask[:, -1] = 0
    return mask


@dataclass(frozen=True)
class Quad:
    """A four-sided outline found in the binary image.

    Attributes
    ----------
    contour : (n, 2) int32
        The boundary pixels (x, y) in chain order.
    sides : (4, 2) int64
        ``[start, end]`` contour indices of each side in cyclic order (``end`` may exceed ``n``,
        indices wrap).
    area : float
        px², polygon area of the contour.
    inner : bool
        The outline is the inner edge of a black border (dark outside, light inside).
    """

    contour: np.ndarray
    sides: np.ndarray
    area: float
    inner: bool = False


@dataclass(frozen=True)
class Candidate:
    """A square-marker candidate.

    Attributes
    ----------
    corners : (4, 2) float64
        Observed (distorted) image pixels of the marker's outer corners, screen-clockwise.
    ideal : (4, 2) float64
        The same corners in ideal (undistorted, pinhole) pixels.
    area : float
        px², area of the ideal quad.
    inner : bool
        Corners extrapolated from the inner edge of the black border (the outer outline was
        broken: touching markers, the frame edge); less precise.
    """

    corners: np.ndarray
    ideal: np.ndarray
    area: float
    inner: bool = False


# ---------------------------------------------------------------------- lens mappings
class Lens:
    """Observed ↔ ideal pixel mappings of a camera, with an undistortion table.

    ``CameraParams.observed_to_ideal`` is an iterative inverse; contour points are integer
    pixels, so the tracker looks them up in a table computed once per camera (exact at the
    pixel centres, bilinear between them) instead of iterating per frame. Frames over
    :data:`LENS_TABLE_MAX_PX` pixels get a table every ``step`` pixels (bilinear: the error is
    the distortion's curvature over a few pixels, far below 0.01 px).

    Parameters
    ----------
    camera : CameraParams or None
        None means no distortion (ideal = observed).
    """

    def __init__(self, camera: CameraParams | None) -> None:
        self.camera = camera
        self.distorted = _has_distortion(camera)
        self._lut: np.ndarray | None = None
        self.step = 1
        if camera is not None:
            area = int(camera.width) * int(camera.height)
            self.step = max(1, math.ceil(math.sqrt(area / LENS_TABLE_MAX_PX)))

    def table(self) -> np.ndarray:
        """(h, w, 2) float64 ideal coordinates of the observed pixels ``(step·i, step·j)``.

        Covers the whole image (the last row / column may lie past the edge); built lazily.
        """
        if self._lut is None:
            assert self.camera is not None
            s = self.step
            w = (int(self.camera.width) - 1) // s + 2 if s > 1 else int(self.camera.width)
            h = (int(self.camera.height) - 1) // s + 2 if s > 1 else int(self.camera.height)
            ys, xs = np.mgrid[0:h, 0:w]
            pts = np.stack([xs.ravel(), ys.ravel()], axis=1).astype(np.float64) * s
            ideal = np.asarray(self.camera.observed_to_ideal(pts), dtype=np.float64)
            self._lut = ideal.reshape(h, w, 2)
        return self._lut

    def ideal_grid(self, gx: np.ndarray, gy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Ideal coordinates of a dense grid of observed points (bilinear, for rendering)."""
        lut = self.table().astype(np.float32)
        s = float(self.step)
        m = cv2.remap(
            lut,
            (gx / s).astype(np.float32),
            (gy / s).astype(np.float32),
            cv2.INTER_LINEAR,
            borderMode=cv2.BORDER_REPLICATE,
        )
        return m[..., 0].astype(np.float64), m[..., 1].astype(np.float64)

    def to_ideal(self, pts: np.ndarray) -> np.ndarray:
        """(N, 2) observed px → (N, 2) float64 ideal px."""
        p = np.asarray(pts, dtype=np.float64)
        if not self.distorted or p.size == 0:
            return p
        assert self.camera is not None
        lut = self.table()
        s = self.step
        h, w = lut.shape[:2]
        q = p / s
        inside = (q[:, 0] >= 0) & (q[:, 1] >= 0) & (q[:, 0] <= w - 1) & (q[:, 1] <= h - 1)
        out = np.empty_like(p)
        if inside.any():
            qi = q[inside]
            if s == 1 and np.all(qi == np.round(qi)):
                ii = qi.astype(np.int64)
                out[inside] = lut[ii[:, 1], ii[:, 0]]
            else:  # bilinear in float64 (cv2.remap would round positions to 1/32 px)
                x0 = np.minimum(np.floor(qi[:, 0]).astype(np.int64), w - 2)
                y0 = np.minimum(np.floor(qi[:, 1]).astype(np.int64), h - 2)
                fx = (qi[:, 0] - x0)[:, None]
                fy = (qi[:, 1] - y0)[:, None]
                top = lut[y0, x0] * (1 - fx) + lut[y0, x0 + 1] * fx
                bot = lut[y0 + 1, x0] * (1 - fx) + lut[y0 + 1, x0 + 1] * fx
                out[inside] = top * (1 - fy) + bot * fy
        if not inside.all():
            out[~inside] = self.camera.observed_to_ideal(p[~inside])
        return out

    def to_observed(self, pts: np.ndarray) -> np.ndarray:
        """(N, 2) ideal px → (N, 2) float64 observed px (closed form)."""
        p = np.asarray(pts, dtype=np.float64)
        if not self.distorted or p.size == 0:
            return p
        assert self.camera is not None
        return np.asarray(self.camera.ideal_to_observed(p), dtype=np.float64)


def _has_distortion(camera: CameraParams | None) -> bool:
    if camera is None:
        return False
    flag = getattr(camera, "has_distortion", None)
    if isinstance(flag, bool):
        return flag
    return bool(np.any(np.asarray(getattr(camera, "dist", np.zeros(5))) != 0.0))


@functools.lru_cache(maxsize=8)
def _cached_lens(camera: CameraParams) -> Lens:
    return Lens(camera)


def as_lens(camera: CameraParams | Lens | None) -> Lens:
    """Wrap a camera (or None) as a :class:`Lens`; a Lens is returned as is.

    The Lens of a camera is cached (its undistortion table costs one Newton solve per pixel),
    so the tracker, the renderer and repeated :func:`find_candidates` calls share one.
    """
    if isinstance(camera, Lens):
        return camera
    if camera is None:
        return Lens(None)
    try:
        return _cached_lens(camera)
    except TypeError:  # an unhashable camera-like object
        return Lens(camera)


# ---------------------------------------------------------------------- quads
def _polygon_sides(contour: np.ndarray, area: float) -> np.ndarray | None:
    """Four side index ranges of a contour, or None (``check_square``'s role)."""
    eps = max(1.0, float(np.sqrt(area * VERTEX_TOLERANCE)))
    approx = cv2.approxPolyDP(contour, eps, True)
    k = len(approx)
    if k not in (4, 5):
        return None
    if not cv2.isContourConvex(approx):
        return None
    # Map polygon vertices back to contour indices (approxPolyDP keeps original points).
    pts = contour.reshape(-1, 2)
    verts = approx.reshape(-1, 2)
    idx = np.empty(k, dtype=np.int64)
    for i, v in enumerate(verts):
        hits = np.flatnonzero((pts[:, 0] == v[0]) & (pts[:, 1] == v[1]))
        if hits.size == 0:  # pragma: no cover - approxPolyDP returns contour points
            return None
        idx[i] = hits[0]
    order = np.argsort(idx)
    idx = idx[order]
    verts = verts[order]
    n = len(pts)
    if k == 5:
        seg = np.linalg.norm(np.roll(verts, -1, axis=0) - verts, axis=1)
        s = int(np.argmin(seg))
        if seg[s] > CHAMFER_MAX * seg.mean():
            return None
        # Drop side s (vertex s → s+1): the four remaining sides are the long ones.
        keep = [(i % 5) for i in range(s + 1, s + 5)]
        starts = idx[keep]
        ends = np.array([idx[(i + 1) % 5] for i in keep])
    else:
        starts = idx
        ends = np.roll(idx, -1)
    ends = np.where(ends <= starts, ends + n, ends)
    if np.any(ends - starts < 3):
        return None
    return np.stack([starts, ends], axis=1)


def find_quads(
    mask: np.ndarray,
    *,
    min_area: float = MIN_AREA_PX,
    max_area: float | None = None,
) -> list[Quad]:
    """Four-sided outlines of the dark regions of ``mask`` (largest first).

    Port of the square search in ``arDetectMarker2`` (``arDetectMarker2.c``): area bounds,
    regions touching the image frame dropped, ``check_square``'s polygon test. Outer outlines
    come first; the inner edge of a region's border is used only when the outer outline failed.

    Parameters
    ----------
    mask : (H, W) uint8
        255 where dark (:func:`binarize`).
    min_area, max_area : float
        px² bounds on the outline's area (``max_area`` defaults to 95 % of the image).
    """
    h, w = mask.shape[:2]
    if max_area is None:
        max_area = MAX_AREA_FRACTION * h * w
    contours, hier = cv2.findContours(mask, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_NONE)
    if hier is None or not contours:
        return []
    hier = hier.reshape(-1, 4)
    lens = np.fromiter((len(c) for c in contours), dtype=np.int64, count=len(contours))
    # A quad of area A has a perimeter of at least 4 sqrt(A); an 8-connected chain needs at
    # least perimeter / sqrt(2) points. Cheap rejection before any per-contour work.
    min_len = int(2.5 * np.sqrt(min_area))
    idx = np.flatnonzero(lens >= min_len)
    outer_ok: set[int] = set()
    quads: list[Quad] = []
    holes: list[int] = []
    for i in map(int, idx):
        is_hole = hier[i, 3] >= 0
        if is_hole:
            holes.append(i)
            continue
        c = contours[i]
        x, y, bw, bh = cv2.boundingRect(c)
        if x <= FRAME_MARGIN_PX or y <= FRAME_MARGIN_PX:
            continue
        if x + bw >= w - FRAME_MARGIN_PX or y + bh >= h - FRAME_MARGIN_PX:
            continue
        area = float(cv2.contourArea(c))
        if not min_area <= area <= max_area:
            continue
        sides = _polygon_sides(c, area)
        if sides is None:
            continue
        outer_ok.add(i)
        quads.append(Quad(c.reshape(-1, 2), sides, area, inner=False))
    # Inner edges of borders whose outer outline was not usable (touching markers, frame edge).
    inner_scale = 1.0 / (1.0 - 2.0 * BORDER_FRACTION) ** 2
    for i in holes:
        c = contours[i]
        area = float(cv2.contourArea(c))
        parent = int(hier[i, 3])
        if parent in outer_ok:
            # A marker's own interior (a quarter of its area) adds nothing; a parent holding a
            # differently sized quad hole is several touching markers merged into one outline.
            ratio = area / max(float(cv2.contourArea(contours[parent])), 1.0)
            if 0.16 <= ratio <= 0.40:
                continue
        if not min_area <= area * inner_scale <= max_area:
            continue
        x, y, bw, bh = cv2.boundingRect(c)
        if x <= FRAME_MARGIN_PX or y <= FRAME_MARGIN_PX:
            continue
        if x + bw >= w - FRAME_MARGIN_PX or y + bh >= h - FRAME_MARGIN_PX:
            continue
        sides = _polygon_sides(c, area)
        if sides is None:
            continue
        quads.append(Quad(c.reshape(-1, 2), sides, area * inner_scale, inner=True))
    quads.sort(key=lambda q: -q.area)
    return quads


# ---------------------------------------------------------------------- lines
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


def fit_side_lines(quad: Quad, camera: CameraParams | Lens | None = None) -> np.ndarray:
    """Port of ``arGetLine`` (``lib/SRC/AR/arUtil.c``): one ideal-space line per side.

    Each side's chain points, minus ``int((n + 1) · 0.05 + 0.5)`` at both ends, are undistorted
    and fitted by their principal axis.

    Returns
    -------
    (4, 3) float64
        ``(a, b, c)`` with ``a x + b y + c = 0`` in ideal pixels, unit normals.
    """
    pts = quad.contour.astype(np.float64)
    n = len(pts)
    chunks = []
    for s, e in quad.sides:
        m = int(e - s + 1)
        drop = int((m + 1) * LINE_END_DROP + 0.5)
        lo, hi = int(s) + drop, int(e) - drop
        if hi - lo < 1:
            lo, hi = int(s), int(e)
        chunks.append(np.arange(lo, hi + 1) % n)
    counts = [len(c) for c in chunks]
    ideal = as_lens(camera).to_ideal(pts[np.concatenate(chunks)])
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
        mad = float(np.median(res[keep]))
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
        good = (pk >= EDGE_MIN_STEP) & (pk >= 0.4 * np.median(pk)) & (wsum[i, :ki] > 0)
        if good.sum() < 4:
            return None
        p = base[i, :ki][good] + shift[i, :ki][good, None] * normal[i]
        line = _pca_line(p)
        res = p @ line[:2] + line[2]
        mad = np.median(np.abs(res - np.median(res)))
        keep = np.abs(res) <= max(3.0 * 1.4826 * mad, 0.25)
        if keep.sum() >= 4 and not keep.all():
            line = _pca_line(p[keep])
        lines[i] = line
    return lines


# ---------------------------------------------------------------------- candidates
def _quad_area(c: np.ndarray) -> float:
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


def find_candidates(
    gray: np.ndarray,
    camera: CameraParams | Lens | None = None,
    *,
    threshold: int | str | ThresholdMode = DEFAULT_THRESHOLD,
    min_area: float = MIN_AREA_PX,
    max_area: float | None = None,
    max_candidates: int = MAX_CANDIDATES,
    subpixel: bool = True,
    gray_f32: np.ndarray | None = None,
) -> list[Candidate]:
    """Square-marker candidates in a grey frame, largest first.

    Parameters
    ----------
    gray : (H, W) uint8
        The frame (contiguous).
    camera : CameraParams or Lens, optional
        Lines are fitted in its ideal (undistorted) pixels; without it, in observed pixels. A
        :class:`Lens` keeps its undistortion table across frames (the tracker passes one).
    threshold : int, "otsu" or "adaptive"
        See :func:`binarize`.
    min_area, max_area : float
        px² bounds on each candidate's area.
    max_candidates : int
        At most this many (``AR_SQUARE_MAX``), largest first.
    subpixel : bool
        Refine the sides from grey profiles (:func:`refine_edges`); else ``arGetLine`` only.
    gray_f32 : (H, W) float32, optional
        ``gray`` as float32, if the caller already has it.

    Returns
    -------
    list of Candidate
        Corners finite, screen-clockwise, inside a generous neighbourhood of the frame.
    """
    h, w = gray.shape[:2]
    lens = as_lens(camera)
    mask = binarize(gray, threshold)
    quads = find_quads(mask, min_area=min_area, max_area=max_area)
    out: list[Candidate] = []
    gf = gray_f32
    for quad in quads:
        if len(out) >= max_candidates:
            break
        lines = fit_side_lines(quad, lens)
        corners = intersect_lines(lines)
        if corners is None:
            continue
        if subpixel:
            if gf is None:
                gf = gray.astype(np.float32)
            refined = refine_edges(gf, corners, lens, light_outside=not quad.inner)
            if refined is not None:
                better = intersect_lines(refined)
                if better is not None and np.max(np.abs(better - corners)) < 3.0:
                    corners = better
        if quad.inner:
            outer = outer_from_inner(corners)
            if outer is None:
                continue
            corners = outer
        area = _quad_area(corners)
        if area < 0:
            corners = corners[[0, 3, 2, 1]]
            area = -area
        if not np.all(np.isfinite(corners)) or area < 0.5 * min_area:
            continue
        # Corners far outside the frame mean a degenerate fit.
        span = max(h, w)
        if np.any(corners < -span) or np.any(corners > 2 * span):
            continue
        if _duplicate(corners, out):
            continue
        observed = lens.to_observed(corners)
        if not np.all(np.isfinite(observed)):
            continue
        out.append(Candidate(observed, corners, area, quad.inner))
    return out


def _duplicate(corners: np.ndarray, found: list[Candidate]) -> bool:
    for c in found:
        diff = np.linalg.norm(c.ideal[None, :, :] - corners[:, None, :], axis=2)
        if np.all(diff.min(axis=1) < 2.0):
            return True
    return False
