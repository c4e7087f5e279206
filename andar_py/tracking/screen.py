"""Cheap tests on unrefined quads: could this be a marker at all, and which one first?

A cluttered frame holds many dark four-sided outlines (windows, book spines, shadows); refining
each one's sides to subpixel precision costs far more than reading it. So every quad is first
read through the homography of its unrefined corners (:func:`~.candidates.coarse_corners`),
all quads in one ``cv2.remap``:

- **border** — ARToolKit's square is a black band of ``BORDER_FRACTION`` of the side inside a
  lighter surround. Samples along the middle of the band and just outside the outline must
  differ by at least :data:`MIN_BORDER_STEP` grey levels, and nine in ten band samples must lie
  below the midpoint of the two (a dark blob's "band" is as light as its surroundings somewhere;
  a marker's is dark all round, also under a strong lighting gradient, which changes both sides
  of the step alike).
- **interior** — the pattern's cells must not be flat (standard deviation at least
  :data:`MIN_INTERIOR_STD`; ARToolKit5's ``CONTRAST_THRESH1`` test, which the tracker repeats on
  the refined corners).
- **coarse score** — the normalised correlation of the coarse interior with the registered
  templates (best orientation). It only *orders* the survivors (best first, so the candidate
  budget goes to likely markers): corners a pixel or two off lower the score of a small marker
  too much for it to reject anything.

The idea of rejecting candidates by cheap tests before refining them is ArUco's
(Garrido-Jurado et al., "Automatic generation and detection of highly reliable fiducial markers
under occlusion", Pattern Recognition 47(6), 2014, §3); the tests here are ARToolKit's own
marker model.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import cv2
import numpy as np

from .patterns import BORDER_FRACTION, MIN_CONTRAST, interior_grid, normalize_samples

__all__ = ["MIN_BORDER_STEP", "MIN_INTERIOR_STD", "ScreenResult", "screen_quads"]

MIN_BORDER_STEP = 12.0  # grey levels between the surround and the black band
MIN_INTERIOR_STD = 0.75 * MIN_CONTRAST  # grey levels; the coarse corners blur the interior a bit
BORDER_DARK_QUANTILE = 90.0  # percent of band samples that must lie below the step's midpoint
OUTSIDE_OFFSET = 0.06  # × side: where the surround is sampled, outside the outline
_ALONG = 8  # samples along each side, for the band and the surround


def _ring(offset: float) -> np.ndarray:
    """(4·_ALONG, 2) unit-square points on the square ``offset`` inside each side."""
    t = 0.15 + 0.7 * (np.arange(_ALONG) + 0.5) / _ALONG
    lo = np.full(_ALONG, offset)
    hi = np.full(_ALONG, 1.0 - offset)
    return np.concatenate(
        [
            np.stack([t, lo], axis=1),
            np.stack([hi, t], axis=1),
            np.stack([t[::-1], hi], axis=1),
            np.stack([lo, t[::-1]], axis=1),
        ]
    )


_BAND = _ring(0.5 * BORDER_FRACTION)
_DARK_INDEX = int(BORDER_DARK_QUANTILE / 100.0 * (len(_BAND) - 1))  # that quantile, sorted
_SURROUND = _ring(-OUTSIDE_OFFSET)
_UNIT = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32)


@dataclass(frozen=True, eq=False)
class ScreenResult:
    """Per-quad verdicts of :func:`screen_quads`.

    Attributes
    ----------
    ok : (M,) bool
        Passed the border and interior tests.
    score : (M,) float64
        Best coarse correlation with any registered template (-inf where not ``ok``).
    """

    ok: np.ndarray
    score: np.ndarray

    def order(self) -> list[int]:
        """Indices of the quads that passed, best coarse score first."""
        idx = np.flatnonzero(self.ok)
        return [int(i) for i in idx[np.argsort(-self.score[idx], kind="stable")]]


def screen_quads(
    gray: np.ndarray,
    corners: Sequence[np.ndarray | None],
    templates: Mapping[int, np.ndarray],
    *,
    grey_interior: bool = True,
) -> ScreenResult:
    """Border, interior and coarse-score tests of quads (see the module docstring).

    Parameters
    ----------
    gray : (H, W) uint8
        The full frame.
    corners : sequence of (4, 2) float64 or None
        Each quad's coarse marker corners, observed frame pixels, cyclic order; None for a quad
        without usable corners (it fails).
    templates : {resolution: (R, N·N) float64}
        Zero-mean, unit-norm grey templates (every orientation of every registered pattern of
        that resolution), as :meth:`~.patterns.Pattern.templates` gives them.
    grey_interior : bool
        Apply the flat-interior test to the grey frame (False in colour matching, where
        equiluminant colours make a pattern flat in grey).

    Returns
    -------
    ScreenResult
    """
    m = len(corners)
    ok = np.zeros(m, dtype=bool)
    score = np.full(m, -np.inf)
    live = [i for i, c in enumerate(corners) if c is not None and np.all(np.isfinite(c))]
    if not live or not templates:
        return ScreenResult(ok, score)
    grids = {res: interior_grid(res, BORDER_FRACTION, 1).reshape(-1, 2) for res in templates}
    unit_pts = np.concatenate([_BAND, _SURROUND, *grids.values()])
    homog = np.column_stack([unit_pts, np.ones(len(unit_pts))])
    hs = np.stack(
        [cv2.getPerspectiveTransform(_UNIT, np.asarray(corners[i], np.float32)) for i in live]
    )
    p = np.einsum("pk,mjk->mpj", homog, hs)  # (M, P, 3)
    with np.errstate(divide="ignore", invalid="ignore"):
        xy = p[..., :2] / p[..., 2:3]
    front = np.all(p[..., 2] > 0, axis=1) & np.all(np.isfinite(xy), axis=(1, 2))
    xy = np.where(np.isfinite(xy), xy, -1.0)
    vals = cv2.remap(
        gray,
        xy[..., 0].astype(np.float32),
        xy[..., 1].astype(np.float32),
        cv2.INTER_LINEAR,
        borderMode=cv2.BORDER_REPLICATE,
    ).astype(np.float64)
    nb = len(_BAND)
    band = np.sort(vals[:, :nb], axis=1)
    surround = np.sort(vals[:, nb : 2 * nb], axis=1)
    b_med = 0.5 * (band[:, nb // 2 - 1] + band[:, nb // 2])
    s_med = 0.5 * (surround[:, nb // 2 - 1] + surround[:, nb // 2])
    step = s_med - b_med
    dark = band[:, _DARK_INDEX] < 0.5 * (b_med + s_med)
    passed = front & (step >= MIN_BORDER_STEP) & dark
    best = np.full(len(live), -np.inf)
    start = 2 * nb
    flat = np.zeros(len(live), dtype=bool)
    for res, grid in grids.items():
        cells = vals[:, start : start + len(grid)]
        start += len(grid)
        unit, std = normalize_samples(cells)
        flat |= std < MIN_INTERIOR_STD
        best = np.maximum(best, (unit @ templates[res].T).max(axis=1))
    if grey_interior:
        passed &= ~flat
    live_idx = np.asarray(live)
    ok[live_idx] = passed
    score[live_idx] = np.where(passed, best, -np.inf)
    return ScreenResult(ok, score)
