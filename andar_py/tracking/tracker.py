"""The marker tracker: frame → candidates → identities → poses → OpenGL modelviews.

One :meth:`Tracker.process` call does what AndAR's ``artoolkit_detectmarkers`` did per frame
(``AndAR/jni/AR/arToolKit.c``): ``arDetectMarker`` (candidates, pattern identification), then for
each registered marker the best-confidence match, ``arGetTransMat`` — or ``arGetTransMatCont``
seeded with the previous pose in continuous mode — and ``argConvGlpara``. Differences, on
purpose:

- The interior is sampled through a homography of the *subpixel, undistorted* corners, mapped
  back through the lens (ARToolKit samples with the raw contour vertices).
- Each candidate is assigned to at most one marker and each marker to at most one candidate,
  best confidence first (ARToolKit could report one square as two markers).
- No "history" re-emission of lost markers (``arDetectMarker`` keeps reporting a lost marker
  for up to 3 frames: ghost detections): a marker not seen in this frame is not reported.
- An accepted match below :data:`ALIGN_BELOW` has its interior re-aligned to the template
  (:meth:`Tracker._align`) before its confidence is reported: creased prints score as what
  they are.
- Flat interiors (standard deviation below :data:`~.patterns.MIN_CONTRAST`) are rejected before
  matching, as ARToolKit5 does; ARToolKit 2 matched them and produced false positives.

Conventions: see :mod:`andar_py.tracking` (image, marker, camera frames; corner order TL, TR,
BR, BL as printed).
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np

from .. import limits
from .._io import brief
from ..errors import ConfigError, TrackingError
from ..geometry import gl_column_major, modelview_from_pose
from . import candidates as _cand
from ._posemath import _project_ideal, _rms
from .lens import as_lens
from .patterns import (
    BORDER_FRACTION,
    DEFAULT_MATCH_MODE,
    MIN_CONTRAST,
    MatchMode,
    Pattern,
    _mode,
    interior_grid,
    normalize_samples,
)
from .pose import (
    DEFAULT_ESTIMATOR,
    ESTIMATORS,
    PoseMethod,
    _as_previous,
    marker_points,
    solve_ideal,
)
from .screen import screen_quads
from .smoothing import OneEuroPoseFilter
from .specs import MarkerSpec

if TYPE_CHECKING:
    from ..camera import CameraParams

__all__ = [
    "DEFAULT_ESTIMATOR",
    "MIN_CONFIDENCE",
    "MarkerPose",
    "MarkerSpec",
    "Tracker",
    "TrackingResult",
]

MIN_CONFIDENCE = 0.5  # ARToolKit's cut-off (AR_CONFIDENCE_CUTOFF_DEFAULT)
SAMPLE_SUPERSAMPLE = 2  # samples per template cell per axis when reading a candidate
ALIGN_BELOW = 0.75  # a best match under this confidence gets its interior aligned (see _align)
ALIGN_ABOVE = MIN_CONFIDENCE  # ... and only one that already passes the cut-off
ALIGN_MAX_SHIFT = 0.25  # aligned interior corners may move at most this × the interior side
_ALIGN_MARGIN = 0.1  # unit-square margin around the interior in the alignment image
_ALIGN_PX = 80  # px, side of the alignment image
_ALIGN_UP = 4  # template upsampling for the alignment
_UNIT = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32)  # the marker square


# ---------------------------------------------------------------------- value objects
@dataclass(frozen=True)
class MarkerPose:
    """One tracked marker.

    Attributes
    ----------
    name : str
    confidence : float
        Normalised correlation of the interior with the template, 0..1.
    corners : (4, 2) float64
        Observed pixels of the printed TL, TR, BR, BL corners.
    rotation : (3, 3) float64
        Marker → camera rotation (camera x right, y down, z forward).
    translation : (3,) float64
        Marker → camera translation, mm.
    modelview : (4, 4) float64
        OpenGL modelview, row-major (``arglCameraViewRH``: camera y and z negated).
    error_px : float
        RMS reprojection error of the corners, pixels.
    """

    name: str
    confidence: float
    corners: np.ndarray
    rotation: np.ndarray
    translation: np.ndarray
    modelview: np.ndarray
    error_px: float

    def __post_init__(self) -> None:
        for name in ("corners", "rotation", "translation", "modelview"):
            arr = np.array(getattr(self, name), dtype=np.float64)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    def to_json(self) -> dict[str, Any]:
        """The marker's entry in ``andar track --json`` (modelview column-major, 16 floats)."""
        return {
            "name": self.name,
            "confidence": float(self.confidence),
            "corners": [[float(x), float(y)] for x, y in self.corners],
            "rotation": [[float(v) for v in row] for row in self.rotation],
            "translation": [float(v) for v in self.translation],
            "modelview": [float(v) for v in gl_column_major(self.modelview)],
            "error_px": float(self.error_px),
        }


@dataclass(frozen=True)
class TrackingResult:
    """The markers found in one frame.

    Attributes
    ----------
    markers : tuple of MarkerPose
        At most one per registered marker, in registration order.
    width, height : int
        Frame size, pixels.
    ms : float
        Wall time of :meth:`Tracker.process`, milliseconds.
    camera : CameraParams
        The camera the poses are relative to.
    """

    markers: tuple[MarkerPose, ...]
    width: int
    height: int
    ms: float
    camera: CameraParams = field(repr=False)

    def get(self, name: str) -> MarkerPose | None:
        """The marker called ``name``, or None when it was not found."""
        for m in self.markers:
            if m.name == name:
                return m
        return None

    def __len__(self) -> int:
        return len(self.markers)

    def __iter__(self):
        return iter(self.markers)

    def to_json(self, frame_name: str) -> dict[str, Any]:
        """One line of ``andar track --json``::

        {"frame": str, "width": int, "height": int, "ms": float,
         "markers": [{"name", "confidence", "corners", "rotation", "translation",
                      "modelview" (16 floats, column-major), "error_px"}]}
        """
        return {
            "frame": str(frame_name),
            "width": int(self.width),
            "height": int(self.height),
            "ms": float(self.ms),
            "markers": [m.to_json() for m in self.markers],
        }


# ---------------------------------------------------------------------- utilities
def as_gray_frame(frame: Any) -> tuple[np.ndarray, np.ndarray | None]:
    """Validate a frame; return ``(gray (H, W) uint8, bgr (H, W, 3) uint8 or None)``.

    Accepts (H, W) or (H, W, 1) grey, (H, W, 3) BGR and (H, W, 4) BGRA (alpha dropped), uint8,
    any strides. Raises TrackingError naming the shape / dtype otherwise.
    """
    if not isinstance(frame, np.ndarray):
        raise TrackingError(f"frame must be a numpy array, got {type(frame).__name__}")
    if frame.dtype != np.uint8:
        raise TrackingError(
            f"frame must be uint8 (grey or BGR), got dtype {frame.dtype!s} with shape "
            f"{frame.shape!r}"
        )
    if frame.ndim == 3 and frame.shape[2] == 1:
        frame = frame[..., 0]
    if frame.ndim != 2 and (frame.ndim != 3 or frame.shape[2] not in (3, 4)):
        raise TrackingError(
            f"frame must be (H, W) grey, (H, W, 3) BGR or (H, W, 4) BGRA, got shape {frame.shape!r}"
        )
    if frame.shape[0] < 3 or frame.shape[1] < 3:
        raise TrackingError(f"frame is too small to track: shape {frame.shape!r}")
    if frame.ndim == 2:
        return np.ascontiguousarray(frame), None
    bgr = np.ascontiguousarray(frame[..., :3])
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2GRAY), bgr


# ---------------------------------------------------------------------- the tracker
class Tracker:
    """Track square markers in camera frames.

    Parameters
    ----------
    camera : CameraParams
        Intrinsics and distortion of the frames (their size must match; see
        :meth:`CameraParams.resized`).
    specs : sequence of MarkerSpec
        The markers to look for (names unique; the same pattern may be used twice).
    estimator : str
        A pose estimator of :mod:`andar_py.tracking.pose` by name (``ESTIMATORS``). The default,
        ``"ippe+lm"`` (IPPE-square, the ambiguity resolved by reprojection error, then
        Levenberg–Marquardt on the corners), meets the accuracy targets of
        ``benchmarks/test_tracking.py``.
    continuous : bool
        Seed each marker's pose with its previous frame's (``arGetTransMatCont``); resolves the
        planar ambiguity by agreement with the previous pose. Reset with :meth:`reset`.
    threshold : int, "otsu" or "adaptive"
        Binarisation. The default, ``"adaptive"`` (a local mean, ARToolKit5's
        ``AR_LABELING_THRESH_MODE_AUTO_ADAPTIVE``), finds markers in dim rooms, over-exposed
        frames and under strong lighting gradients; ``100`` is AndAR's fixed threshold.
    detect_scale : int, optional
        Search the squares in the frame shrunk by this factor (1: full size; 2: half, as
        ARToolKit's ``AR_IMAGE_PROC_IN_HALF``); corners are always refined in the full frame.
        Default: 2 for frames at least 480 px high and wide, else 1
        (:func:`~.candidates.auto_detect_scale`); always 1 without ``subpixel`` (corners from
        the contour alone are only as precise as the image it was traced in).
    subpixel : bool
        Refine the sides from grey profiles (else ``arGetLine``'s contour-pixel lines).
    match_mode : MatchMode or {"gray", "color"}
        Template correlation mode (default grey; see :mod:`~andar_py.tracking.patterns`).
    min_confidence : float
        Matches below this are dropped (ARToolKit: 0.5).
    max_candidates : int
        Squares refined per frame (ARToolKit: 30), those whose coarse pattern score is best
        first; every square is screened before (:mod:`~andar_py.tracking.screen`).
    min_area : float
        px², smallest square examined.
    smoothing : OneEuroPoseFilter, optional
        Filters each marker's reported pose (and modelview) over time against jitter; corners
        and ``error_px`` stay those of the frame. A marker that is lost starts afresh.
    """

    def __init__(
        self,
        camera: CameraParams,
        specs: Iterable[MarkerSpec],
        *,
        estimator: str = DEFAULT_ESTIMATOR,
        continuous: bool = False,
        threshold: int | str | _cand.ThresholdMode = _cand.DEFAULT_THRESHOLD,
        detect_scale: int | None = None,
        subpixel: bool = True,
        match_mode: MatchMode | str = DEFAULT_MATCH_MODE,
        min_confidence: float = MIN_CONFIDENCE,
        max_candidates: int = _cand.MAX_CANDIDATES,
        min_area: float = _cand.MIN_AREA_PX,
        smoothing: OneEuroPoseFilter | None = None,
    ) -> None:
        for attr in ("K", "width", "height", "ideal_to_observed", "observed_to_ideal"):
            if not hasattr(camera, attr):
                raise ConfigError(
                    f"camera must be a CameraParams, got {type(camera).__name__} (no {attr!r})"
                )
        _check_camera_size(camera)
        self.camera = camera
        if isinstance(specs, MarkerSpec):
            raise ConfigError(
                f"specs must be a sequence of MarkerSpec (e.g. [spec]), got the single "
                f"MarkerSpec {brief(specs.name)}"
            )
        try:
            self.specs: tuple[MarkerSpec, ...] = tuple(specs)
        except TypeError:
            raise ConfigError(
                f"specs must be a sequence of MarkerSpec, got {type(specs).__name__}"
            ) from None
        for s in self.specs:
            if not isinstance(s, MarkerSpec):
                raise ConfigError(f"specs must be MarkerSpec objects, got {type(s).__name__}")
        names = [s.name for s in self.specs]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ConfigError(f"marker names must be unique, repeated: {brief(sorted(dup))}")
        if estimator not in ESTIMATORS:
            raise ConfigError(
                f"unknown estimator {brief(estimator)}; expected one of {list(ESTIMATORS)!r}"
            )
        self.estimator = estimator
        self.continuous = bool(continuous)
        self.threshold = _cand.parse_threshold(threshold)
        self.detect_scale = _cand.parse_detect_scale(detect_scale)
        self.subpixel = bool(subpixel)
        self.match_mode = _mode(match_mode)
        try:
            mc = float(min_confidence)
        except (TypeError, ValueError):
            mc = math.nan
        if not -1.0 <= mc <= 1.0:
            raise ConfigError(f"min_confidence must be in [-1, 1], got {brief(min_confidence)}")
        self.min_confidence = mc
        if isinstance(max_candidates, bool) or not isinstance(max_candidates, (int, np.integer)):
            raise ConfigError(
                f"max_candidates must be an integer >= 1, got {brief(max_candidates)}"
            )
        if max_candidates < 1:
            raise ConfigError(f"max_candidates must be >= 1, got {brief(max_candidates)}")
        self.max_candidates = int(max_candidates)
        try:
            ma = float(min_area)
        except (TypeError, ValueError):
            ma = math.nan
        if not (math.isfinite(ma) and ma >= 16.0):
            raise ConfigError(f"min_area must be >= 16 px², got {brief(min_area)}")
        self.min_area = ma
        self._lens = as_lens(camera)
        if self._lens.distorted:
            self._lens.table()  # built here, once per camera, not inside the first frame's time
        # Templates grouped by resolution: (rows = spec × orientation) matrices.
        self._groups: dict[int, tuple[np.ndarray, list[int]]] = {}
        for res in sorted({s.pattern.resolution for s in self.specs}):
            idx = [i for i, s in enumerate(self.specs) if s.pattern.resolution == res]
            mats = np.concatenate([self.specs[i].pattern.templates(self.match_mode) for i in idx])
            self._groups[res] = (mats, idx)
        self._grids = {}
        for res in self._groups:
            grid = interior_grid(res, BORDER_FRACTION, SAMPLE_SUPERSAMPLE).reshape(-1, 2)
            self._grids[res] = np.column_stack([grid, np.ones(len(grid))])
        # Grey templates per resolution for the coarse screen (whatever the match mode).
        self._screen_templates = {
            res: np.concatenate([self.specs[i].pattern.templates(MatchMode.GRAY) for i in idx])
            for res, (_, idx) in self._groups.items()
        }
        if smoothing is not None and not isinstance(smoothing, OneEuroPoseFilter):
            raise ConfigError(
                f"smoothing must be a OneEuroPoseFilter or None, got {type(smoothing).__name__}"
            )
        self.smoothing = smoothing
        self._previous: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self._frames = 0

    def reset(self) -> None:
        """Forget the previous poses (continuous mode and smoothing start afresh)."""
        self._previous.clear()
        self._frames = 0
        if self.smoothing is not None:
            self.smoothing.reset()

    # ------------------------------------------------------------------ sampling
    def _sample(self, image: np.ndarray, cands: Sequence[_cand.Candidate], res: int) -> np.ndarray:
        """Interiors of the candidates, (M, D) float64 in the template layout of ``res``."""
        g1 = self._grids[res]  # (D·s², 3) homogeneous unit-square points
        n = res * SAMPLE_SUPERSAMPLE
        hs = np.stack(
            [cv2.getPerspectiveTransform(_UNIT, c.ideal.astype(np.float32)) for c in cands]
        )
        p = np.einsum("pk,mjk->mpj", g1, hs)
        pts = p[..., :2] / p[..., 2:3]
        obs = self._lens.to_observed(pts.reshape(-1, 2))
        mx = obs[:, 0].astype(np.float32).reshape(len(cands) * n, n)
        my = obs[:, 1].astype(np.float32).reshape(len(cands) * n, n)
        vals = cv2.remap(image, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        s = SAMPLE_SUPERSAMPLE
        if vals.ndim == 2:
            cells = vals.reshape(len(cands), res, s, res, s).astype(np.float64).mean(axis=(2, 4))
            return cells.reshape(len(cands), -1)
        cells = vals.reshape(len(cands), res, s, res, s, 3).astype(np.float64).mean(axis=(2, 4))
        return cells.transpose(0, 3, 1, 2).reshape(len(cands), -1)  # planes B, G, R

    def _align(
        self, gray: np.ndarray, cand: _cand.Candidate, pattern: Pattern, orientation: int
    ) -> _cand.Candidate | None:
        """Re-fit the sampling homography of the interior to the template (ECC).

        A creased or curled print, or corners cut by glare, bend the interior away from the
        homography of the outer corners by a few pixels, which costs the correlation much more
        than it costs the pose. ``cv2.findTransformECC`` (whose objective is the normalised
        correlation itself) moves the interior's four corners by at most
        ``ALIGN_MAX_SHIFT`` of its side; the candidate returned samples the aligned interior.
        Only run for a candidate's best match that already passes the cut-off and is below
        ``ALIGN_BELOW``: alignment raises the confidence of accepted matches (the NyARToolKit
        photo of a creased Hiro: 0.61 → 0.91) but never admits a new one.
        """
        b = BORDER_FRACTION
        lo, span = b - _ALIGN_MARGIN, 1.0 - 2.0 * b + 2.0 * _ALIGN_MARGIN
        n = _ALIGN_PX
        t = lo + span * (np.arange(n) + 0.5) / n
        u, v = np.meshgrid(t, t)
        h_unit = cv2.getPerspectiveTransform(_UNIT, cand.ideal.astype(np.float32))
        g = np.stack([u.ravel(), v.ravel(), np.ones(u.size)], axis=1) @ h_unit.T
        obs = self._lens.to_observed(g[:, :2] / g[:, 2:3])
        mx = obs[:, 0].astype(np.float32).reshape(n, n)
        my = obs[:, 1].astype(np.float32).reshape(n, n)
        patch = cv2.remap(gray, mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
        res = pattern.resolution
        tmpl = pattern.data[orientation].astype(np.float32).mean(axis=0)
        m = res * _ALIGN_UP
        tmpl = cv2.resize(tmpl, (m, m), interpolation=cv2.INTER_LINEAR)
        a = (1.0 - 2.0 * b) / m * n / span
        c = ((1.0 - 2.0 * b) * 0.5 / m + _ALIGN_MARGIN) * n / span - 0.5
        warp0 = np.array([[a, 0, c], [0, a, c], [0, 0, 1]], dtype=np.float32)
        crit = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 40, 1e-4)
        try:
            _, found = cv2.findTransformECC(
                tmpl,
                patch.astype(np.float32),
                warp0,
                cv2.MOTION_HOMOGRAPHY,
                crit,
                np.full((n, n), 255, np.uint8),
                1,
            )
        except cv2.error:
            return None
        warp = np.asarray(found, dtype=np.float64)
        if not np.all(np.isfinite(warp)):
            return None
        e = m - 0.5
        tc = np.array([[-0.5, -0.5, 1], [e, -0.5, 1], [e, e, 1], [-0.5, e, 1]])
        k = tc @ warp.T
        if np.any(k[:, 2] <= 1e-9):
            return None
        k = k[:, :2] / k[:, 2:3]
        new_unit = lo + (k + 0.5) / n * span
        old_unit = np.array([[b, b], [1 - b, b], [1 - b, 1 - b], [b, 1 - b]])
        if np.max(np.abs(new_unit - old_unit)) > ALIGN_MAX_SHIFT * (1.0 - 2.0 * b):
            return None
        p = np.column_stack([new_unit, np.ones(4)]) @ h_unit.T
        if np.any(p[:, 2] <= 1e-9):
            return None
        inner = p[:, :2] / p[:, 2:3]
        outer = _cand.outer_from_inner(inner)
        if outer is None or not np.all(np.isfinite(outer)):
            return None
        return _cand.Candidate(cand.corners, outer, cand.area, cand.inner)

    # ------------------------------------------------------------------ main entry
    def process(self, frame: np.ndarray, *, timestamp_s: float | None = None) -> TrackingResult:
        """Find the registered markers in one frame.

        Parameters
        ----------
        frame : (H, W) uint8 grey, (H, W, 3) uint8 BGR or (H, W, 4) uint8 BGRA
            Must be the camera's size. Any strides.
        timestamp_s : float, optional
            Capture time, seconds, for ``smoothing``; default: frame count / 30 fps.

        Returns
        -------
        TrackingResult
            Never contains NaN or inf; empty for frames without markers (including constant
            frames).

        Raises
        ------
        TrackingError
            Wrong dtype, shape, or a size that differs from the camera's.
        ConfigError
            A ``timestamp_s`` that is not a finite number.
        """
        t0 = time.perf_counter()
        if timestamp_s is not None:
            try:
                ts_ok = math.isfinite(float(timestamp_s))
            except (TypeError, ValueError):
                ts_ok = False
            if not ts_ok:
                raise ConfigError(
                    f"timestamp_s must be a finite number of seconds, got {brief(timestamp_s)}"
                )
        gray, bgr = as_gray_frame(frame)
        h, w = gray.shape
        if (w, h) != (int(self.camera.width), int(self.camera.height)):
            raise TrackingError(
                f"frame is {w}x{h} but the camera is {self.camera.width}x{self.camera.height}; "
                f"use camera.resized({w}, {h})"
            )
        markers: list[MarkerPose] = []
        found: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        if self.specs:
            cands = self._candidates(gray)
            if cands:
                markers = self._identify_and_pose(gray, bgr, cands, found)
        if self.continuous:
            self._previous = found
        if self.smoothing is not None:
            ts = self._frames / 30.0 if timestamp_s is None else float(timestamp_s)
            markers = [self._smooth(mk, ts) for mk in markers]
            for spec in self.specs:
                if spec.name not in found:
                    self.smoothing.reset(spec.name)
        self._frames += 1
        ms = (time.perf_counter() - t0) * 1e3
        return TrackingResult(tuple(markers), w, h, ms, self.camera)

    def _candidates(self, gray: np.ndarray) -> list[_cand.Candidate]:
        """Squares of the frame that pass the screen, refined, best coarse score first."""
        h, w = gray.shape
        # Contour-only corners (subpixel off) are as precise as the image they are traced in.
        auto = _cand.auto_detect_scale(w, h) if self.subpixel else 1
        scale = self.detect_scale or auto
        mask = _cand.binarize(_cand.detection_image(gray, scale), self.threshold)
        quads = _cand.find_quads(mask, min_area=self.min_area, scale=scale)
        if not quads:
            return []
        verdict = screen_quads(
            gray,
            [_cand.coarse_corners(q) for q in quads],
            self._screen_templates,
            grey_interior=self.match_mode is not MatchMode.COLOR,
        )
        return _cand.refine_quads(
            (quads[i] for i in verdict.order()),
            self._lens,
            gray if self.subpixel else None,  # refine_quad converts around each quad
            min_area=self.min_area,
            max_candidates=self.max_candidates,
            frame_size=(w, h),
        )

    def _smooth(self, mk: MarkerPose, t_s: float) -> MarkerPose:
        assert self.smoothing is not None
        rot, tr = self.smoothing(mk.name, mk.rotation, mk.translation, t_s)
        return MarkerPose(
            mk.name, mk.confidence, mk.corners, rot, tr, _modelview(rot, tr), mk.error_px
        )

    def _identify_and_pose(
        self,
        gray: np.ndarray,
        bgr: np.ndarray | None,
        cands: list[_cand.Candidate],
        found: dict[str, tuple[np.ndarray, np.ndarray]],
    ) -> list[MarkerPose]:
        color = self.match_mode is MatchMode.COLOR
        image = bgr if (color and bgr is not None) else gray
        m = len(cands)
        n_specs = len(self.specs)
        conf = np.full((m, n_specs), -np.inf)
        orient = np.zeros((m, n_specs), dtype=np.int64)
        for res, (mats, idx) in self._groups.items():
            vec = self._sample(image, cands, res)
            if color and image.ndim == 2:
                vec = np.tile(vec, (1, 3))  # AndAR: grey in all three planes
            unit, std = normalize_samples(vec)
            scores = unit @ mats.T  # (m, len(idx) * 4)
            scores = scores.reshape(m, len(idx), 4)
            best = scores.argmax(axis=2)
            val = np.take_along_axis(scores, best[..., None], axis=2)[..., 0]
            val[std < MIN_CONTRAST] = -np.inf
            conf[:, idx] = val
            orient[:, idx] = best
        # Bent or badly lit interiors: align the best match's template and re-score it.
        if not color:
            for ci in range(m):
                si = int(np.argmax(conf[ci]))
                if not max(ALIGN_ABOVE, self.min_confidence) <= conf[ci, si] < ALIGN_BELOW:
                    continue
                pat = self.specs[si].pattern
                aligned = self._align(gray, cands[ci], pat, int(orient[ci, si]))
                if aligned is None:
                    continue
                vec = self._sample(gray, [aligned], pat.resolution)
                unit, std = normalize_samples(vec)
                if std[0] < MIN_CONTRAST:
                    continue
                j = int(orient[ci, si])
                score = float(pat.templates(self.match_mode)[j] @ unit[0])
                conf[ci, si] = max(conf[ci, si], score)
        # Greedy one-to-one assignment, best confidence first.
        order = np.argsort(-conf, axis=None)
        used_c: set[int] = set()
        used_s: set[int] = set()
        assigned: dict[int, tuple[int, float, int]] = {}
        for flat in order:
            ci, si = divmod(int(flat), n_specs)
            c = float(conf[ci, si])
            if not c >= self.min_confidence:
                break
            if ci in used_c or si in used_s:
                continue
            used_c.add(ci)
            used_s.add(si)
            assigned[si] = (ci, c, int(orient[ci, si]))
        out: list[MarkerPose] = []
        for si, spec in enumerate(self.specs):
            if si not in assigned:
                continue
            ci, c, j = assigned[si]
            cand = cands[ci]
            # Block j matched: the printed top-left is candidate corner (4 - j) % 4.
            order4 = [(4 - j) % 4, (5 - j) % 4, (6 - j) % 4, (7 - j) % 4]
            corners = cand.corners[order4]
            pose = self._pose(corners, cand.ideal[order4], spec, self._previous.get(spec.name))
            if pose is None:
                continue
            rot, tr, err = pose
            mv = _modelview(rot, tr)
            if not (
                np.all(np.isfinite(rot))
                and np.all(np.isfinite(tr))
                and np.all(np.isfinite(mv))
                and math.isfinite(err)
            ):
                continue
            found[spec.name] = (rot, tr)
            out.append(MarkerPose(spec.name, min(1.0, c), corners, rot, tr, mv, err))
        return out

    def _pose(
        self,
        corners: np.ndarray,
        ideal: np.ndarray,
        spec: MarkerSpec,
        previous: tuple[np.ndarray, np.ndarray] | None,
    ) -> tuple[np.ndarray, np.ndarray, float] | None:
        """Pose of one identified candidate: ``(rotation, translation, RMS error px)``.

        The same solution as :func:`~.pose.estimate_pose` (``solve_ideal``), from the ideal
        corners the candidate already has (no second undistortion); the error is measured in
        observed pixels through the lens.
        """
        prev = _as_previous(previous) if self.continuous and previous is not None else None
        method = PoseMethod(self.estimator)
        try:
            with np.errstate(all="ignore"):
                cands, k = solve_ideal(
                    ideal, self.camera.K, spec.size_mm, method, prev, refine_all=prev is not None
                )
                rot, tr, ideal_err = cands[k]
                X = marker_points(spec.size_mm)
                err = _rms(
                    self._lens.to_observed(_project_ideal(self.camera.K, rot, tr, X)), corners
                )
        except (TrackingError, np.linalg.LinAlgError, FloatingPointError, ArithmeticError):
            # Degenerate corners (edge-on, mirrored): no pose, not a crash.
            return None
        return rot, tr, float(err if math.isfinite(err) else ideal_err)


def _check_camera_size(camera: CameraParams) -> None:
    """Refuse camera models past the frame limits before any table is built for them."""
    w, h = int(camera.width), int(camera.height)
    if max(w, h) > limits.MAX_FRAME_SIDE_PX or w * h > limits.MAX_FRAME_PIXELS:
        raise ConfigError(
            f"camera is {w}x{h}, larger than any frame andar_py reads "
            f"(andar_py.limits.MAX_FRAME_SIDE_PX = {limits.MAX_FRAME_SIDE_PX}, MAX_FRAME_PIXELS "
            f"= {limits.MAX_FRAME_PIXELS}); use camera.resized(width, height) for your frames",
            value=f"{w}x{h}",
        )


def _modelview(rot: np.ndarray, tr: np.ndarray) -> np.ndarray:
    return np.asarray(modelview_from_pose(rot, tr), dtype=np.float64)
