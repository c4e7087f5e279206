"""Tracking study: pose estimator × subpixel corners × threshold mode × pattern resolution.

Reference: the synthetic ground truth. Every frame is rendered by
:func:`andar_py.bench.synth.render_marker_frame` from a known marker → camera pose (a ray
cast of the marker plane, supersampled, with blur, noise and an uneven light), so the true
rotation and translation are the ones the frame was made from, not the output of any estimator.
Errors: the geodesic rotation error in degrees (median over the frames where the marker was
identified) and, in the table, the translation error in mm, the identification rate (the
marker reported as ``hiro`` with its corners, in order, within ``ID_TOLERANCE_PX`` of the truth,
while the tracker also knows a mirrored Hiro as a distractor) and the median match confidence.
Time: the median per-frame :meth:`Tracker.process` wall time here (one call per frame after a
warm-up frame; the settings take turns on each frame). Tracking runs on the CPU, so no device
model is given.
"""

from __future__ import annotations

import inspect
import itertools
from typing import Any

import numpy as np

from ..bench.synth import SynthFrame
from ..limits import DEFAULT_MARKER_SIZE_MM
from ._core import Setting, StudyConfig, StudyResult

__all__ = ["NAME", "run"]

NAME = "tracking"
ESTIMATORS = ("artoolkit", "ippe", "ippe+lm")
THRESHOLDS: tuple[int | str, ...] = (100, "otsu", "adaptive")
RESOLUTIONS = (16, 32, 64)  # pattern cells per side
ID_TOLERANCE_PX = 5.0  # px, largest corner distance that still counts as identified
FRAMES = 32  # synthetic frames in the full run
QUICK_FRAMES = 6  # under --quick
SIZE_MM = DEFAULT_MARKER_SIZE_MM  # marker side, mm
MIN_SIDE_PX = 30.0  # px, shortest projected marker side kept


def rotation_error_deg(r_est: np.ndarray, r_true: np.ndarray) -> float:
    """Geodesic angle of ``r_est @ r_true.T``, degrees (0 when equal)."""
    c = (np.trace(r_est @ r_true.T) - 1.0) * 0.5
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))


def _frames(n: int, seed: int) -> tuple[Any, list[SynthFrame]]:
    """``n`` seeded frames of the Hiro marker, each with its ground truth, and their camera."""
    from ..bench import synth

    camera = synth.default_camera()
    rng = np.random.default_rng(seed)
    out: list[SynthFrame] = []
    k = 0
    while len(out) < n:
        k += 1
        dist = rng.uniform(300.0, 1000.0)
        tilt = np.radians(rng.uniform(0.0, 70.0))
        yaw = rng.uniform(0.0, 2.0 * np.pi)
        eye = dist * np.array(
            [np.sin(tilt) * np.sin(yaw), -np.sin(tilt) * np.cos(yaw), np.cos(tilt)]
        )
        target = (rng.uniform(-25.0, 25.0), rng.uniform(-20.0, 20.0), 0.0)
        ang = rng.uniform(0.0, 2.0 * np.pi)
        up = (np.sin(ang), np.cos(ang), 0.0)
        rot, tr = synth.look_at(eye, target_mm=target, up=up)
        pts = camera.project(synth.marker_corners_3d(SIZE_MM) @ rot.T + tr)
        side = np.linalg.norm(np.roll(pts, -1, 0) - pts, axis=1).min()
        w, h = camera.width, camera.height
        if (
            side < MIN_SIDE_PX
            or pts.min() < 10
            or pts[:, 0].max() > w - 10
            or pts[:, 1].max() > h - 10
        ):
            continue  # keep every marker whole in the frame and big enough to read
        fr = synth.render_marker_frame(
            camera,
            synth.hiro_image(),
            rot,
            tr,
            SIZE_MM,
            background="table",
            noise_sigma=4.0,
            blur_sigma=1.0,
            gradient=0.3,
            seed=seed + k,
        )
        out.append(fr)
    return camera, out


def _tracker_defaults() -> dict[str, Any]:
    from ..tracking import Tracker

    sig = inspect.signature(Tracker)
    return {
        k: p.default for k, p in sig.parameters.items() if p.default is not inspect.Parameter.empty
    }


def _default_resolution() -> int:
    from ..tracking import Pattern

    p = inspect.signature(Pattern.from_image).parameters.get("resolution")
    return int(p.default) if p is not None and p.default is not inspect.Parameter.empty else 16


def _default_key(defaults: dict[str, Any]) -> tuple[str, bool, int | str, int]:
    return (
        str(defaults.get("estimator", "ippe+lm")),
        bool(defaults.get("subpixel", True)),
        defaults.get("threshold", 100),
        _default_resolution(),
    )


def _grid(quick: bool, defaults: dict[str, Any]) -> list[tuple[str, bool, int | str, int]]:
    d = _default_key(defaults)
    if not quick:
        return list(itertools.product(ESTIMATORS, (True, False), THRESHOLDS, RESOLUTIONS))
    # One factor at a time around the default.
    grid = [d]
    grid += [(e, d[1], d[2], d[3]) for e in ESTIMATORS if e != d[0]]
    grid += [(d[0], not d[1], d[2], d[3])]
    grid += [(d[0], d[1], t, d[3]) for t in THRESHOLDS if t != d[2]]
    grid += [(d[0], d[1], d[2], r) for r in RESOLUTIONS if r != d[3]]
    return grid


def label(estimator: str, subpixel: bool, threshold: int | str, resolution: int) -> str:
    """The setting's name in the tables: ``ippe+lm/subpix/100/16``."""
    return f"{estimator}/{'subpix' if subpixel else 'pixel'}/{threshold}/{resolution}"


def steps(cfg: StudyConfig) -> int:
    """Progress steps this study takes."""
    return 1 + len(_grid(cfg.quick, _tracker_defaults()))


def run(cfg: StudyConfig) -> StudyResult:
    """Run the tracking study (see the module docstring)."""
    import time

    from ..bench import synth
    from ..tracking import MarkerSpec, Pattern, Tracker

    defaults = _tracker_defaults()
    camera, frames = _frames(QUICK_FRAMES if cfg.quick else FRAMES, cfg.seed)
    cfg.tick("tracking: frames")
    hiro = synth.hiro_image()
    patterns = {r: Pattern.from_image(hiro, resolution=r) for r in RESOLUTIONS}
    # A distractor: the same marker mirrored, so identification has something to get wrong.
    mirrored = {
        r: Pattern.from_image(np.ascontiguousarray(hiro[:, ::-1]), resolution=r)
        for r in RESOLUTIONS
    }
    default_key = _default_key(defaults)
    grid = _grid(cfg.quick, defaults)
    trackers = []
    for est, sub, thr, res in grid:
        specs = [
            MarkerSpec("hiro", patterns[res], size_mm=SIZE_MM),
            MarkerSpec("hiro-mirrored", mirrored[res], size_mm=SIZE_MM),
        ]
        tracker = Tracker(camera, specs, estimator=est, subpixel=sub, threshold=thr)
        tracker.process(frames[0].image)  # warm-up
        trackers.append(tracker)
    # Round-robin: every frame goes through every setting in turn, so a change in the
    # machine's load lands on all settings alike.
    outputs: list[list[Any]] = [[] for _ in grid]
    times: list[list[float]] = [[] for _ in grid]
    for fr in frames:
        for k, tracker in enumerate(trackers):
            t0 = time.perf_counter()
            outputs[k].append(tracker.process(fr.image))
            times[k].append((time.perf_counter() - t0) * 1e3)
    settings = []
    for k, (est, sub, thr, res) in enumerate(grid):
        rot_err, tr_err, corner_err, confidence = [], [], [], []
        found = 0
        for fr, res_ in zip(frames, outputs[k], strict=True):
            m = res_.get("hiro")
            if m is None:
                continue
            dc = float(np.max(np.linalg.norm(np.asarray(m.corners) - fr.corners, axis=1)))
            if dc > ID_TOLERANCE_PX:
                continue
            found += 1
            confidence.append(float(m.confidence))
            corner_err.append(dc)
            rot_err.append(rotation_error_deg(np.asarray(m.rotation), fr.rotation))
            tr_err.append(float(np.linalg.norm(np.asarray(m.translation) - fr.translation)))
        rate = 100.0 * found / len(frames)
        settings.append(
            Setting(
                value=label(est, sub, thr, res),
                error=float(np.median(rot_err)) if rot_err else float("nan"),
                error_unit="deg",
                ms=float(np.median(times[k])),
                ms_model=None,
                default=(est, sub, thr, res) == default_key,
                details={
                    "translation mm": float(np.median(tr_err)) if tr_err else float("nan"),
                    "identified %": rate,
                    "corner px": float(np.median(corner_err)) if corner_err else float("nan"),
                    "confidence": float(np.median(confidence)) if confidence else float("nan"),
                },
            )
        )
        cfg.tick(f"tracking: {label(est, sub, thr, res)}")
    return StudyResult(
        name=NAME,
        knob="estimator/subpixel/threshold/pattern resolution",
        title="Tracking: pose estimator, subpixel corners, threshold, pattern resolution",
        error_unit="deg",
        reference="synthetic ground-truth pose of each rendered frame",
        timed="Tracker.process per 640x480 frame, median over frames, settings interleaved",
        settings=tuple(settings),
        detail_columns=("translation mm", "identified %", "corner px", "confidence"),
        notes=(
            f"{len(frames)} frames, 300-1000 mm, 0-70 deg tilt, table background, "
            "noise 4 grey levels, blur 1 px, 30 % light gradient, seeded; every marker whole "
            f"in the frame with sides of at least {MIN_SIDE_PX:g} px.",
        ),
    )
