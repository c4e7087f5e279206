"""Square-marker candidates: threshold, contours, quads, line fits, subpixel corners.

The pipeline follows ARToolKit 2.72's ``arDetectMarker2`` (``lib/SRC/AR/arDetectMarker2.c``) and
``arGetLine`` (``lib/SRC/AR/arUtil.c``), with OpenCV doing the pixel loops:

1. :func:`detection_image` — the image the squares are searched in: the frame itself, or the
   frame shrunk by an integer factor (ARToolKit's ``AR_IMAGE_PROC_IN_HALF`` /
   ``AR_IMAGE_PROC_FIELD_IMAGE`` labelling; the same pyramid step ArUco 3 takes, Romero-Ramirez
   et al., "Speeded up detection of squared fiducial markers", IVC 76, 2018). Corners are
   always refined in the full frame.
2. :func:`binarize` — ``arLabeling``'s "dark" test ``pix <= thresh`` (fixed, 100 as in AndAR),
   Otsu's level (ARToolKit5 ``AR_LABELING_THRESH_MODE_AUTO_OTSU``), or a local-mean threshold
   (``AR_LABELING_THRESH_MODE_AUTO_ADAPTIVE``, the default: it follows dim light,
   over-exposure and lighting gradients).
3. :func:`find_quads` — ``arLabeling`` + ``arGetContour`` + ``check_square``: outer boundaries of
   dark regions (``cv2.findContours``, 8-connected like ``labeling2``), area bounds
   (``AR_AREA_MIN`` / ``AR_AREA_MAX``), rejection of regions touching the image frame and of
   outlines too long for their area, and polygon fitting by recursive chord splitting
   (Douglas–Peucker, the same farthest-point split as ``get_vertex`` with ARToolKit's tolerance
   ``d² <= area / 75``). A five-sided outline whose shortest side is small (a corner cut off by
   glare or a thumb) keeps its four long sides. When a region's outline is not a quad (two
   markers touching, a marker running off the frame) the *inner* edge of its black border, if
   that is a quad, stands in for it (:attr:`Quad.inner`).
4. :func:`refine_quad` — :func:`~.edges.side_lines` (``arGetLine``) and, by default,
   :func:`~.edges.refine_edges` (subpixel edges from grey profiles): a :class:`Candidate`.

:func:`find_candidates` runs all four on every quad. The :class:`~.tracker.Tracker` screens the
quads first (:mod:`.screen`: border contrast and a coarse pattern score on the unrefined
corners) and refines only those that can be a registered marker.

Conventions: image origin top-left, x right, y down, pixel centres at integers. Corners are in
screen-clockwise order (y down); which corner comes first is decided by pattern matching later.
"""

from __future__ import annotations

import enum
import math
import re
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import cv2
import numpy as np

from .._io import brief
from ..errors import ConfigError, TrackingError
from .edges import (
    EDGE_SEARCH_PX,
    intersect_lines,
    outer_from_inner,
    quad_area,
    refine_edges,
    side_lines,
)
from .lens import Lens, as_lens
from .patterns import BORDER_FRACTION

if TYPE_CHECKING:
    from ..camera import CameraParams

__all__ = [
    "ANDAR_THRESHOLD",
    "DEFAULT_THRESHOLD",
    "MAX_CANDIDATES",
    "MIN_AREA_PX",
    "Candidate",
    "Lens",
    "Quad",
    "ThresholdMode",
    "as_lens",
    "auto_detect_scale",
    "binarize",
    "coarse_corners",
    "detection_image",
    "find_candidates",
    "find_quads",
    "fit_side_lines",
    "intersect_lines",
    "parse_detect_scale",
    "parse_threshold",
    "refine_edges",
    "refine_quad",
    "refine_quads",
]

ANDAR_THRESHOLD = 100  # grey level; AndAR's fixed `thresh` (AR_DEFAULT_LABELING_THRESH)
# The default binarisation: the local mean follows dim rooms, over-exposure and lighting
# gradients, where AndAR's fixed 100 goes blind (benchmarks/test_tracking.py measures both).
DEFAULT_THRESHOLD = "adaptive"
MIN_AREA_PX = 100.0  # px², smallest quad kept (a 10×10 px marker)
MAX_AREA_FRACTION = 0.95  # of the image area, largest quad kept
MAX_CANDIDATES = 30  # quads refined per frame (AR_SQUARE_MAX)
FRAME_MARGIN_PX = 1  # a region reaching this close to the image edge is cut off (arDetectMarker2)
VERTEX_TOLERANCE = 1.0 / 75.0  # check_square: squared chord distance <= area · this
CHAMFER_MAX = 0.35  # a 5th side shorter than this × mean side is a cut-off corner
# Grey levels below the local mean that count as dark. ARToolKit5's adaptive mode uses 7; 16
# leaves a wood grain's or a noisy sensor's texture (a few levels) out of the mask, which
# divides the outlines of a cluttered frame by four, while a marker's border stays 60+ levels
# darker than its paper even at 30 % of the light (benchmarks/test_tracking.py: the same
# markers are found with 7, 12 or 16, dim frames included).
ADAPTIVE_BIAS = 16
ADAPTIVE_WINDOW_FRACTION = 1.0 / 8.0  # local-mean window, × the shorter image side
# A quad of area A has a perimeter of at least 4 sqrt(A); an outline much longer than that
# (a torn, textured blob) cannot be a marker's square. A square seen at 80° of tilt is a
# 1:5.8 quad, perimeter 5.6 sqrt(A), and an 8-connected chain has at most one point per pixel
# of perimeter (the benchmark's markers, 0-70°, stay under 4.3).
MAX_OUTLINE_PER_SQRT_AREA = 6.0
MAX_DETECT_SCALE = 4  # largest shrink factor of the detection image
HALF_SCALE_MIN_SIDE_PX = 480  # frames at least this tall (and wide) are labelled at half size
MIN_CANDIDATE_AREA_FRACTION = 0.5  # of min_area: a refined quad smaller than this is dropped
_INTEGER = re.compile(r"[+-]?[0-9]+\Z")  # a threshold typed as a number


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
        # ASCII digits and one sign only: str.isdigit() also takes "²" and lstrip("+-") takes
        # "--5", which int() then refused with a ValueError.
        if not _INTEGER.match(key):
            raise ConfigError(
                f"threshold must be 0..255, 'otsu' or 'adaptive', got {brief(threshold)}"
            )
        try:
            threshold = int(key)
        except ValueError:  # more digits than int() converts (sys.get_int_max_str_digits)
            raise ConfigError(f"threshold must be 0..255, got {brief(threshold)}") from None
    if isinstance(threshold, bool) or not isinstance(threshold, (int, np.integer)):
        raise ConfigError(f"threshold must be 0..255, 'otsu' or 'adaptive', got {brief(threshold)}")
    if not 0 <= int(threshold) <= 255:
        raise ConfigError(f"threshold must be 0..255, got {brief(threshold)}")
    return int(threshold)


def parse_detect_scale(scale: int | None) -> int | None:
    """Validate a detection scale: None (automatic) or an integer 1..``MAX_DETECT_SCALE``."""
    if scale is None:
        return None
    if isinstance(scale, bool) or not isinstance(scale, (int, np.integer)):
        raise ConfigError(
            f"detect_scale must be None (automatic) or an integer 1..{MAX_DETECT_SCALE}, "
            f"got {brief(scale)}"
        )
    if not 1 <= int(scale) <= MAX_DETECT_SCALE:
        raise ConfigError(f"detect_scale must be 1..{MAX_DETECT_SCALE}, got {brief(scale)}")
    return int(scale)


def auto_detect_scale(width: int, height: int) -> int:
    """The automatic detection scale of a frame: 2 (half size) from ``HALF_SCALE_MIN_SIDE_PX``
    on (a 640×480 camera frame is labelled at 320×240, as ARToolKit's field mode does), else 1.
    """
    return 2 if min(int(width), int(height)) >= HALF_SCALE_MIN_SIDE_PX else 1


def detection_image(gray: np.ndarray, scale: int) -> np.ndarray:
    """The frame shrunk by ``scale`` (area average), (H // scale, W // scale) uint8.

    Detection pixel ``(i, j)`` averages frame pixels ``scale·i .. scale·i + scale - 1``, so its
    centre is frame pixel ``scale·i + (scale - 1) / 2`` (:attr:`Quad.points`).
    """
    if scale == 1:
        return gray
    h, w = gray.shape[:2]
    return cv2.resize(gray, (w // scale, h // scale), interpolation=cv2.INTER_AREA)


def binarize(
    gray: np.ndarray, threshold: int | str | ThresholdMode = DEFAULT_THRESHOLD
) -> np.ndarray:
    """Mark dark pixels (port of ``arLabeling``'s test ``pix <= thresh``).

    Parameters
    ----------
    gray : (H, W) uint8
    threshold : int, "otsu" or "adaptive"
        Fixed grey level (AndAR: ``ANDAR_THRESHOLD`` = 100), Otsu's level for the frame, or a
        local-mean threshold (the default: pixels ``ADAPTIVE_BIAS`` below the mean of a window
        ``ADAPTIVE_WINDOW_FRACTION`` of the shorter side).

    Returns
    -------
    (H, W) uint8
        255 where dark, 0 elsewhere; the 1-pixel frame is cleared as ``labeling2`` does.
    """
    t = parse_threshold(threshold)
    if t is ThresholdMode.OTSU:
        _, mask = cv2.threshold(gray, 0, 255, cv2.THRESH_BINARY_INV | cv2.THRESH_OTSU)
    elif t is ThresholdMode.ADAPTIVE:
        block = max(9, int(min(gray.shape[:2]) * ADAPTIVE_WINDOW_FRACTION) | 1)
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
    """A four-sided outline found in the (possibly shrunk) binary image.

    Attributes
    ----------
    contour : (n, 2) int32
        The boundary pixels (x, y) of the detection image, in chain order.
    sides : (4, 2) int64
        ``[start, end]`` contour indices of each side in cyclic order (``end`` may exceed ``n``,
        indices wrap).
    area : float
        px² of the frame, polygon area of the contour (for an inner edge: of the marker it
        implies).
    inner : bool
        The outline is the inner edge of a black border (dark outside, light inside).
    scale : int
        Frame pixels per detection pixel (:func:`detection_image`).
    """

    contour: np.ndarray
    sides: np.ndarray
    area: float
    inner: bool = False
    scale: int = 1

    def points(self) -> np.ndarray:
        """(n, 2) float64 chain points in frame pixels."""
        s = self.scale
        pts = self.contour.astype(np.float64)
        return pts if s == 1 else pts * s + 0.5 * (s - 1)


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


# ---------------------------------------------------------------------- quads
def _polygon_sides(contour: np.ndarray, area: float) -> np.ndarray | None:
    """Four side index ranges of a contour, or None (``check_square``'s role).

    ``contour`` is (n, 1, 2) int32 as ``cv2.findContours`` returns it; ``area`` its area in the
    same pixels.
    """
    eps = max(1.0, float(np.sqrt(area * VERTEX_TOLERANCE)))
    approx = cv2.approxPolyDP(contour, eps, True)
    k = len(approx)
    if k not in (4, 5):
        return None
    if not cv2.isContourConvex(approx):
        return None
    # Map polygon vertices back to contour indices (approxPolyDP keeps original points): one
    # integer key per point, each (x, y) int32 pair viewed as one int64, compared with all
    # vertices at once.
    keys = np.ascontiguousarray(contour, dtype=np.int32).reshape(-1, 2).view(np.int64)[:, 0]
    vkeys = np.ascontiguousarray(approx, dtype=np.int32).reshape(-1, 2).view(np.int64)[:, 0]
    hit = keys[:, None] == vkeys[None, :]
    if not hit.any(axis=0).all():  # pragma: no cover - approxPolyDP returns contour points
        return None
    idx = hit.argmax(axis=0)
    order = np.argsort(idx)
    idx = idx[order]
    n = len(keys)
    if k == 5:
        verts = approx.reshape(-1, 2)[order].astype(np.float64)
        seg = np.hypot(*(verts[[1, 2, 3, 4, 0]] - verts).T)
        s = int(np.argmin(seg))
        if seg[s] > CHAMFER_MAX * seg.mean():
            return None
        # Drop side s (vertex s → s+1): the four remaining sides are the long ones.
        keep = [(i % 5) for i in range(s + 1, s + 5)]
        starts = idx[keep]
        ends = idx[[(i + 1) % 5 for i in keep]]
    else:
        starts = idx
        ends = idx[[1, 2, 3, 0]]
    ends = np.where(ends <= starts, ends + n, ends)
    if np.any(ends - starts < 3):
        return None
    return np.stack([starts, ends], axis=1)


def _inside_frame(c: np.ndarray, w: int, h: int) -> bool:
    x, y, bw, bh = cv2.boundingRect(c)
    m = FRAME_MARGIN_PX
    return x > m and y > m and x + bw < w - m and y + bh < h - m


def _concentric(hole: np.ndarray, parent: np.ndarray, parent_area: float) -> bool:
    """The bounding boxes of ``hole`` and ``parent`` share their centre (to 10 % of the side)."""
    x, y, bw, bh = cv2.boundingRect(hole)
    px, py, pw, ph = cv2.boundingRect(parent)
    dx = (x + 0.5 * bw) - (px + 0.5 * pw)
    dy = (y + 0.5 * bh) - (py + 0.5 * ph)
    return bool(math.hypot(dx, dy) < 0.1 * math.sqrt(parent_area))


def find_quads(
    mask: np.ndarray,
    *,
    min_area: float = MIN_AREA_PX,
    max_area: float | None = None,
    scale: int = 1,
) -> list[Quad]:
    """Four-sided outlines of the dark regions of ``mask`` (largest first).

    Port of the square search in ``arDetectMarker2`` (``arDetectMarker2.c``): area bounds,
    regions touching the image frame dropped, ``check_square``'s polygon test. Outer outlines
    come first; the inner edge of a region's border is used only when the outer outline failed.
    Outlines are rejected by their length alone (too short for ``min_area``, too long for
    their area) before any polygon work.

    Parameters
    ----------
    mask : (H, W) uint8
        255 where dark (:func:`binarize`), of the detection image.
    min_area, max_area : float
        px² **of the frame**, bounds on the outline's area (``max_area`` defaults to 95 % of
        the frame).
    scale : int
        Frame pixels per mask pixel (:func:`detection_image`).
    """
    h, w = mask.shape[:2]
    s2 = float(scale * scale)
    lo = min_area / s2
    hi = (MAX_AREA_FRACTION * h * w) if max_area is None else max_area / s2
    contours, hier = cv2.findContours(mask, cv2.RETR_CCOMP, cv2.CHAIN_APPROX_NONE)
    if hier is None or not contours:
        return []
    hier = hier.reshape(-1, 4)
    lens = np.fromiter(map(len, contours), dtype=np.int64, count=len(contours))
    # A quad of area A has a perimeter of at least 4 sqrt(A); an 8-connected chain needs at
    # least perimeter / sqrt(2) points. Cheap rejection before any per-contour work.
    idx = np.flatnonzero(lens >= int(2.5 * np.sqrt(lo)))
    outer_ok: set[int] = set()
    quads: list[Quad] = []
    holes: list[int] = []
    for i in map(int, idx):
        if hier[i, 3] >= 0:
            holes.append(i)
            continue
        c = contours[i]
        area = float(cv2.contourArea(c))
        if not lo <= area <= hi or lens[i] > MAX_OUTLINE_PER_SQRT_AREA * np.sqrt(area):
            continue
        if not _inside_frame(c, w, h):
            continue
        sides = _polygon_sides(c, area)
        if sides is None:
            continue
        outer_ok.add(i)
        quads.append(Quad(c.reshape(-1, 2), sides, area * s2, inner=False, scale=scale))
    # Inner edges of borders whose outer outline was not usable (touching markers, frame edge).
    inner_scale = 1.0 / (1.0 - 2.0 * BORDER_FRACTION) ** 2
    for i in holes:
        c = contours[i]
        area = float(cv2.contourArea(c))
        parent = int(hier[i, 3])
        if parent in outer_ok:
            # A marker's own interior (a quarter of its area) adds nothing, nor does the hole
            # of a local-mean threshold's ring (a thick border is dark only near its edges: a
            # concentric hole of any size). A parent holding an off-centre quad hole is
            # several touching markers merged into one outline.
            parent_area = max(float(cv2.contourArea(contours[parent])), 1.0)
            ratio = area / parent_area
            if 0.16 <= ratio <= 0.40 or _concentric(c, contours[parent], parent_area):
                continue
        if not lo <= area * inner_scale <= hi or lens[i] > MAX_OUTLINE_PER_SQRT_AREA * np.sqrt(
            area
        ):
            continue
        if not _inside_frame(c, w, h):
            continue
        sides = _polygon_sides(c, area)
        if sides is None:
            continue
        quads.append(Quad(c.reshape(-1, 2), sides, area * inner_scale * s2, True, scale))
    quads.sort(key=lambda q: -q.area)
    return quads


# ---------------------------------------------------------------------- corners
def coarse_corners(quad: Quad) -> np.ndarray | None:
    """The quad's unrefined marker corners, (4, 2) float64 observed frame pixels.

    Each side is the chord between its end vertices; neighbouring chords are intersected (for
    a four-sided outline: its vertices; for a chamfered one, the cut corner restored). An inner
    edge is extrapolated to the marker's outer corners. Good to a pixel or two of the
    detection image: enough to screen the quad (:mod:`.screen`), not for a pose.
    """
    n = len(quad.contour)
    start = quad.sides[:, 0] % n
    end = quad.sides[:, 1] % n
    s = quad.scale
    if np.array_equal(end, start[[1, 2, 3, 0]]):  # four sides meeting at their vertices
        corners = quad.contour[start] * float(s) + 0.5 * (s - 1)
        return outer_from_inner(corners) if quad.inner else corners
    a = quad.contour[start] * float(s) + 0.5 * (s - 1)
    b = quad.contour[end] * float(s) + 0.5 * (s - 1)
    ones = np.ones((4, 1))
    lines = np.cross(np.hstack([a, ones]), np.hstack([b, ones]))  # homogeneous chords
    norm = np.hypot(lines[:, 0], lines[:, 1])
    if np.any(norm <= 0):
        return None
    corners = intersect_lines(lines / norm[:, None])
    if corners is None:
        return None
    if quad.inner:
        corners = outer_from_inner(corners)
    return corners


def fit_side_lines(
    quad: Quad, camera: CameraParams | Lens | None = None, *, robust: bool = True
) -> np.ndarray:
    """Port of ``arGetLine``: one ideal-space line per side (:func:`~.edges.side_lines`).

    Returns
    -------
    (4, 3) float64
        ``(a, b, c)`` with ``a x + b y + c = 0`` in ideal frame pixels, unit normals.
    """
    return side_lines(quad.points(), quad.sides, camera, robust=robust)


def _refine_crop(gray: np.ndarray, quad: Quad) -> tuple[np.ndarray, tuple[int, int]]:
    """The frame as float32 for :func:`refine_edges`: as is when it already is float32, else
    the crop around the quad's outline that its profiles can reach (converting the whole
    frame would cost more than the refinement)."""
    if gray.dtype == np.float32:
        return gray, (0, 0)
    s = quad.scale
    lo = quad.contour.min(axis=0) * s
    hi = quad.contour.max(axis=0) * s + s
    pad = int(np.ceil(EDGE_SEARCH_PX * 2 + 2 * s + 2))
    x0, y0 = (max(0, int(v) - pad) for v in lo)
    x1 = min(gray.shape[1], int(hi[0]) + pad)
    y1 = min(gray.shape[0], int(hi[1]) + pad)
    return gray[y0:y1, x0:x1].astype(np.float32), (x0, y0)


def refine_quad(
    quad: Quad,
    lens: Lens,
    gray_f32: np.ndarray | None,
    *,
    min_area: float = MIN_AREA_PX,
    frame_size: tuple[int, int],
) -> Candidate | None:
    """The candidate of one quad: ``arGetLine``'s corners, refined from grey profiles.

    Parameters
    ----------
    quad : Quad
    lens : Lens
        The camera's lens (lines are fitted in its ideal pixels).
    gray_f32 : (H, W) float32 or uint8, or None
        The full frame for subpixel refinement (:func:`~.edges.refine_edges`; uint8 is
        converted around the quad only); None: the contour lines only (``arGetLine``).
    min_area : float
        px²; a refined quad under half of it is dropped.
    frame_size : (width, height)
        Corners far outside the frame mean a degenerate fit and are dropped.

    Returns
    -------
    Candidate or None
        None when the lines do not make a finite, large enough quad.
    """
    # Subpixel refinement refits robustly from grey profiles: its start needs no robust fit.
    lines = fit_side_lines(quad, lens, robust=gray_f32 is None)
    corners = intersect_lines(lines)
    if corners is None:
        return None
    if gray_f32 is not None:
        image, origin = _refine_crop(gray_f32, quad)
        refined = refine_edges(image, corners, lens, light_outside=not quad.inner, origin=origin)
        if refined is not None:
            better = intersect_lines(refined)
            # A shrunk detection image puts the contour lines up to ~scale px off.
            if better is not None and np.max(np.abs(better - corners)) < 3.0 * quad.scale:
                corners = better
    if quad.inner:
        outer = outer_from_inner(corners)
        if outer is None:
            return None
        corners = outer
    area = quad_area(corners)
    if area < 0:
        corners = corners[[0, 3, 2, 1]]
        area = -area
    if not np.all(np.isfinite(corners)) or area < MIN_CANDIDATE_AREA_FRACTION * min_area:
        return None
    span = max(frame_size)
    if np.any(corners < -span) or np.any(corners > 2 * span):
        return None
    observed = lens.to_observed(corners)
    if not np.all(np.isfinite(observed)):
        return None
    return Candidate(observed, corners, area, quad.inner)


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
    detect_scale: int = 1,
) -> list[Candidate]:
    """Square-marker candidates in a grey frame, largest first (no pattern screening).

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
    detect_scale : int
        Search the squares in the frame shrunk by this factor (:func:`detection_image`).

    Returns
    -------
    list of Candidate
        Corners finite, screen-clockwise, inside a generous neighbourhood of the frame.
    """
    # The frame checks of Tracker.process (as_gray_frame), for callers of this stage alone.
    if not (
        isinstance(gray, np.ndarray)
        and gray.dtype == np.uint8
        and gray.ndim == 2
        and min(gray.shape) >= 3
    ):
        got = (
            f"{gray.dtype} array of shape {gray.shape!r}"
            if isinstance(gray, np.ndarray)
            else type(gray).__name__
        )
        raise TrackingError(
            f"find_candidates: gray must be an (H, W) uint8 frame of at least 3x3, got {got}"
        )
    h, w = gray.shape[:2]
    lens = as_lens(camera)
    scale = parse_detect_scale(detect_scale) or 1
    mask = binarize(detection_image(gray, scale), threshold)
    quads = find_quads(mask, min_area=min_area, max_area=max_area, scale=scale)
    gf = (gray.astype(np.float32) if gray_f32 is None else gray_f32) if subpixel else None
    return refine_quads(
        quads, lens, gf, min_area=min_area, max_candidates=max_candidates, frame_size=(w, h)
    )


def refine_quads(
    quads: Iterable[Quad],
    lens: Lens,
    gray_f32: np.ndarray | None,
    *,
    min_area: float,
    max_candidates: int,
    frame_size: tuple[int, int],
) -> list[Candidate]:
    """:func:`refine_quad` on each quad in the order given, until ``max_candidates`` distinct
    candidates are found (a candidate whose corners repeat an earlier one's is dropped).

    ``find_candidates`` passes the quads largest first, the tracker those that pass the screen,
    best coarse score first; the other parameters are :func:`refine_quad`'s.
    """
    out: list[Candidate] = []
    for quad in quads:
        if len(out) >= max_candidates:
            break
        cand = refine_quad(quad, lens, gray_f32, min_area=min_area, frame_size=frame_size)
        if cand is not None and not duplicate(cand, out):
            out.append(cand)
    return out


def duplicate(cand: Candidate, found: list[Candidate]) -> bool:
    """True when every corner of ``cand`` lies within 2 px of a corner of one in ``found``."""
    for c in found:
        diff = np.linalg.norm(c.ideal[None, :, :] - cand.ideal[:, None, :], axis=2)
        if np.all(diff.min(axis=1) < 2.0):
            return True
    return False
