"""andar_py's tracker against OpenCV ArUco + IPPE-square, same poses, same frames, one run.

Two frame sets, both 640x480 through the same camera (bundled K, OpenCV-model distortion), each
pose rendered twice — an 80 mm Hiro for andar_py, an 80 mm ArUco DICT_4X4_50 marker for OpenCV
— with the same paper margin, background, light, blur and noise:

- **cluttered** (``_clutter.py``): 48 poses, tilt 0-70 deg, 300-900 mm, half on crops of real
  photographs (``tests/fixtures/photos``, the AndAR and NyARToolKit photos), half on the wooden
  table; each pose under four lights (normal, dim 30-45 %, over-exposed x1.6 clipped, a strong
  gradient across the marker); plus 12 frames holding two markers (Hiro + Kanji, ArUco 7 + 23).
- **smooth table** (the earlier benchmark): 40 poses, 250-900 mm, 0-70 deg, on the table only.

Timing: each pipeline runs detect + identify + pose per frame (ArUco: ``detectMarkers`` then
``solvePnP(SOLVEPNP_IPPE_SQUARE)`` per marker found). Frame by frame, alternating between the
two pipelines, each frame is timed ``ROUNDS`` times and its fastest run kept (this shared
machine's load spikes hit single runs; alternating exposes both to the same load); reported:
the median and 90th percentile of those per-frame times, ms, and their ratios ours / ArUco,
with one OpenCV thread each (AndAR tracks in one thread; the Droid has one core) and with
OpenCV's thread pool. Accuracy: median rotation error (deg) and translation error (% of
distance) against the rendered ground truth, detection rate, identity swaps in the two-marker
frames. Targets: median ratio <= 0.8 and p90 ratio <= 1.5 on the cluttered frames in
normal light, detection >= 99 %, rotation <= 0.1 deg, translation <= 0.05 %, no swap, >= 95 %
found by default in dim, over-exposed and gradient light. Targets are reported in
``extra_info``; the assertions check that the outputs are right.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import _clutter as CL
import cv2
import numpy as np
import pytest

from andar_py.bench.synth import hiro_image, look_at, marker_corners_3d, render_marker_frame
from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.tracking import MarkerSpec, Pattern, Tracker
from andar_py.tracking.pose import rotation_angle_deg

N_POSES = 40  # smooth table
N_CLUTTER = 48
N_TWO = 12
SIZE_MM = CL.SIZE_MM
ARUCO_ID = CL.ARUCO_IDS[0]
ROUNDS = 3  # timing repetitions per frame (the fastest counts)
SWAP_PX = 10.0  # px: a reported marker whose centre is farther than this from its truth


# ---------------------------------------------------------------------- the two pipelines
def _hiro_kanji() -> list[MarkerSpec]:
    return [
        MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), SIZE_MM),
        MarkerSpec("kanji", Pattern.load(data_path("patt.kanji")), SIZE_MM),
    ]


def _aruco_detector() -> Any:
    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50)
    return cv2.aruco.ArucoDetector(dictionary, params)


def _aruco_poses(detector: Any, cam: CameraParams, image: np.ndarray) -> dict[int, tuple]:
    obj = marker_corners_3d(SIZE_MM)
    corners, ids, _ = detector.detectMarkers(image)
    out: dict[int, tuple] = {}
    if ids is None:
        return out
    for c, i in zip(corners, ids.ravel()):
        pts = c.reshape(4, 2).astype(np.float64)
        ok, rvec, tvec = cv2.solvePnP(obj, pts, cam.K, cam.dist, flags=cv2.SOLVEPNP_IPPE_SQUARE)
        if ok:
            out[int(i)] = (cv2.Rodrigues(rvec)[0], tvec.reshape(3), pts)
    return out


def _errors(rot: np.ndarray, tr: np.ndarray, frame: Any) -> tuple[float, float]:
    r_err = rotation_angle_deg(frame.rotation, rot)
    t_err = float(np.linalg.norm(tr - frame.translation) / np.linalg.norm(frame.translation))
    return r_err, t_err


def _paired_times(
    ours: Callable[[np.ndarray], Any],
    theirs: Callable[[np.ndarray], Any],
    images_ours: Sequence[np.ndarray],
    images_theirs: Sequence[np.ndarray],
) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame ms of each pipeline: warm both, then frame by frame, alternating, the
    fastest of ROUNDS runs."""
    for a, b in zip(images_ours[:2], images_theirs[:2]):
        ours(a)
        theirs(b)
    best_o = np.full(len(images_ours), np.inf)
    best_t = np.full(len(images_theirs), np.inf)
    for _ in range(ROUNDS):
        for i, (a, b) in enumerate(zip(images_ours, images_theirs)):
            t0 = time.perf_counter()
            ours(a)
            t1 = time.perf_counter()
            theirs(b)
            t2 = time.perf_counter()
            best_o[i] = min(best_o[i], t1 - t0)
            best_t[i] = min(best_t[i], t2 - t1)
    return best_o * 1e3, best_t * 1e3


def _timing_info(prefix: str, ms_o: np.ndarray, ms_t: np.ndarray) -> dict[str, float]:
    med_o, med_t = float(np.median(ms_o)), float(np.median(ms_t))
    p90_o, p90_t = float(np.percentile(ms_o, 90)), float(np.percentile(ms_t, 90))
    return {
        f"{prefix}ms_median_ours": round(med_o, 3),
        f"{prefix}ms_p90_ours": round(p90_o, 3),
        f"{prefix}ms_median_aruco": round(med_t, 3),
        f"{prefix}ms_p90_aruco": round(p90_t, 3),
        f"{prefix}ratio_median": round(med_o / med_t, 3),
        f"{prefix}ratio_p90": round(p90_o / p90_t, 3),
    }


def _single_thread(fn: Callable[[], Any]) -> Any:
    threads = cv2.getNumThreads()
    try:
        cv2.setNumThreads(1)
        return fn()
    finally:
        cv2.setNumThreads(threads)


# ---------------------------------------------------------------------- cluttered frames
@pytest.fixture(scope="module")
def clutter() -> tuple[list[CL.Pair], list[CL.TwoMarkers]]:
    return CL.pairs(N_CLUTTER), CL.two_marker_frames(N_TWO)


def _accuracy(tracker: Tracker, detector: Any, cam: CameraParams, pairs, light: str) -> dict:
    err_o, err_t = [], []
    for p in pairs:
        m = tracker.process(p.ours[light].image).get("hiro")
        if m is not None:
            err_o.append(_errors(m.rotation, m.translation, p.ours[light]))
        a = _aruco_poses(detector, cam, p.theirs[light].image).get(ARUCO_ID)
        if a is not None:
            err_t.append(_errors(a[0], a[1], p.theirs[light]))
    eo = np.array(err_o).reshape(-1, 2)
    et = np.array(err_t).reshape(-1, 2)

    def med(e: np.ndarray, k: int, scale: float = 1.0) -> float | None:
        return round(scale * float(np.median(e[:, k])), 4) if len(e) else None

    return {
        "found_ours": len(eo) / len(pairs),
        "found_aruco": len(et) / len(pairs),
        "rotation_deg_ours": med(eo, 0),
        "rotation_deg_aruco": med(et, 0),
        "translation_pct_ours": med(eo, 1, 100.0),
        "translation_pct_aruco": med(et, 1, 100.0),
    }


def _swaps(tracker: Tracker, detector: Any, cam: CameraParams, twos) -> dict[str, int]:
    right_o = wrong_o = right_t = wrong_t = 0
    for t in twos:
        for m in tracker.process(t.ours).markers:
            d = np.linalg.norm(m.corners.mean(0) - t.corners_ours[m.name].mean(0))
            right_o, wrong_o = (right_o + 1, wrong_o) if d < SWAP_PX else (right_o, wrong_o + 1)
        for i, (_, _, pts) in _aruco_poses(detector, cam, t.theirs).items():
            truth = t.corners_theirs.get(i)
            ok = truth is not None and np.linalg.norm(pts.mean(0) - truth.mean(0)) < SWAP_PX
            right_t, wrong_t = (right_t + 1, wrong_t) if ok else (right_t, wrong_t + 1)
    return {
        "two_marker_frames": len(twos),
        "two_marker_right_ours": right_o,
        "two_marker_wrong_ours": wrong_o,
        "two_marker_right_aruco": right_t,
        "two_marker_wrong_aruco": wrong_t,
    }


def test_cluttered_frames_against_aruco(benchmark, clutter) -> None:
    pairs, twos = clutter
    cam = CL.camera()
    tracker = Tracker(cam, _hiro_kanji())
    detector = _aruco_detector()
    ours_imgs = [p.ours["normal"].image for p in pairs]
    theirs_imgs = [p.theirs["normal"].image for p in pairs]

    def run_ours(img: np.ndarray) -> Any:
        return tracker.process(img)

    def run_theirs(img: np.ndarray) -> Any:
        return _aruco_poses(detector, cam, img)

    ms_o, ms_t = _single_thread(lambda: _paired_times(run_ours, run_theirs, ours_imgs, theirs_imgs))
    results = _single_thread(
        lambda: benchmark.pedantic(lambda: [run_ours(i) for i in ours_imgs], rounds=1, iterations=1)
    )
    ms_o_mt, ms_t_mt = _paired_times(run_ours, run_theirs, ours_imgs, theirs_imgs)
    photo = np.array([p.photo for p in pairs])
    info: dict[str, Any] = {
        "frames": len(pairs),
        "opencv_threads": cv2.getNumThreads(),
        **_timing_info("", ms_o, ms_t),
        **_timing_info("photo_", ms_o[photo], ms_t[photo]),
        **_timing_info("table_", ms_o[~photo], ms_t[~photo]),
        **_timing_info("all_threads_", ms_o_mt, ms_t_mt),
        **_accuracy(tracker, detector, cam, pairs, "normal"),
        **_swaps(tracker, detector, cam, twos),
    }
    benchmark.extra_info.update(info)
    print(info)
    # Outputs must be right (the targets are reported above, not timed assertions).
    assert sum(r.get("hiro") is not None for r in results) >= 0.95 * len(pairs)
    assert all(r.get("kanji") is None for r in results)
    assert info["rotation_deg_ours"] < 0.3 and info["translation_pct_ours"] < 0.2
    assert info["two_marker_wrong_ours"] == 0
    assert info["two_marker_right_ours"] >= 0.95 * 2 * len(twos)


def test_light_variants_default_against_andar_threshold(benchmark, clutter) -> None:
    """Dim (30-45 %), over-exposed (x1.6, clipped) and a strong gradient across the marker:
    the default threshold against AndAR's fixed 100, and ArUco, on the cluttered poses."""
    pairs, _ = clutter
    cam = CL.camera()
    default = Tracker(cam, _hiro_kanji())
    andar = Tracker(cam, _hiro_kanji(), threshold=100)
    detector = _aruco_detector()
    info: dict[str, Any] = {"frames": len(pairs)}
    for light in CL.LIGHTS:
        acc = _accuracy(default, detector, cam, pairs, light)
        found_100 = sum(
            andar.process(p.ours[light].image).get("hiro") is not None for p in pairs
        ) / len(pairs)
        info[light] = {**acc, "found_threshold_100": round(found_100, 4)}
    for light in CL.LIGHTS[1:]:
        ours_imgs = [p.ours[light].image for p in pairs]
        theirs_imgs = [p.theirs[light].image for p in pairs]
        ms_o, ms_t = _single_thread(
            lambda o=ours_imgs, t=theirs_imgs: _paired_times(
                default.process, lambda i: _aruco_poses(detector, cam, i), o, t
            )
        )
        info.update(_timing_info(f"{light}_", ms_o, ms_t))
    dim_imgs = [p.ours["dim"].image for p in pairs]
    dim_results = benchmark.pedantic(
        lambda: [default.process(i) for i in dim_imgs], rounds=1, iterations=1
    )
    benchmark.extra_info.update(info)
    print(info)
    for light in CL.LIGHTS:
        assert info[light]["found_ours"] >= 0.95, (light, info[light])
        assert info[light]["rotation_deg_ours"] < 0.5, (light, info[light])
    # The timed run's own output: the marker in the dim frames, and never the absent Kanji.
    assert sum(r.get("hiro") is not None for r in dim_results) >= 0.95 * len(pairs)
    assert all(r.get("kanji") is None for r in dim_results)


# ---------------------------------------------------------------------- smooth table
def _poses(cam: CameraParams):
    rng = np.random.default_rng(2024)
    out = []
    while len(out) < N_POSES:
        tilt = np.radians(rng.uniform(0, 70))
        yaw = rng.uniform(0, 2 * np.pi)
        dist = rng.uniform(250, 900)
        eye = dist * np.array(
            [np.sin(tilt) * np.sin(yaw), -np.sin(tilt) * np.cos(yaw), np.cos(tilt)]
        )
        target = np.append(rng.uniform(-40, 40, 2), 0.0)
        rot, tr = look_at(eye + target, target_mm=target, up=(np.sin(yaw), np.cos(yaw), 0))
        pts = cam.project(marker_corners_3d(SIZE_MM) @ rot.T + tr)
        side = np.linalg.norm(np.roll(pts, -1, 0) - pts, axis=1).min()
        if side < 40 or pts.min() < 20 or pts[:, 0].max() > 620 or pts[:, 1].max() > 460:
            continue
        out.append((rot, tr))
    return out


def _render(cam, marker, poses):
    return [
        render_marker_frame(
            cam,
            marker,
            rot,
            tr,
            SIZE_MM,
            background="table",
            noise_sigma=2.0,
            blur_sigma=0.6,
            gradient=0.3,
            seed=k,
        )
        for k, (rot, tr) in enumerate(poses)
    ]


@pytest.fixture(scope="module")
def smooth():
    cam = CL.camera()  # OpenCV model: both sides see the same lens
    poses = _poses(cam)
    ours = _render(cam, hiro_image(), poses)
    theirs = _render(cam, CL.aruco_image(ARUCO_ID), poses)
    return cam, ours, theirs


def test_smooth_table_against_aruco(benchmark, smooth) -> None:
    cam, ours, theirs = smooth
    tracker = Tracker(cam, [MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), SIZE_MM)])
    detector = _aruco_detector()
    imgs_o = [f.image for f in ours]
    imgs_t = [f.image for f in theirs]

    def run_theirs(img: np.ndarray) -> Any:
        return _aruco_poses(detector, cam, img)

    ms_o, ms_t = _single_thread(lambda: _paired_times(tracker.process, run_theirs, imgs_o, imgs_t))
    res_ours = _single_thread(
        lambda: benchmark.pedantic(
            lambda: [tracker.process(i).get("hiro") for i in imgs_o], rounds=1, iterations=1
        )
    )
    res_theirs = [run_theirs(i).get(ARUCO_ID) for i in imgs_t]
    ms_o_mt, ms_t_mt = _paired_times(tracker.process, run_theirs, imgs_o, imgs_t)
    err_ours = [_errors(m.rotation, m.translation, f) for m, f in zip(res_ours, ours) if m]
    err_theirs = [_errors(p[0], p[1], f) for p, f in zip(res_theirs, theirs) if p]
    rot_ours, tr_ours = np.median(np.array(err_ours), axis=0)
    rot_theirs, tr_theirs = np.median(np.array(err_theirs), axis=0)
    info = {
        "frames": len(ours),
        **_timing_info("", ms_o, ms_t),
        **_timing_info("all_threads_", ms_o_mt, ms_t_mt),
        "opencv_threads": cv2.getNumThreads(),
        "detection_ours": sum(m is not None for m in res_ours) / len(ours),
        "detection_aruco": sum(p is not None for p in res_theirs) / len(theirs),
        "median_rotation_error_deg_ours": round(float(rot_ours), 4),
        "median_rotation_error_deg_aruco": round(float(rot_theirs), 4),
        "median_translation_error_pct_ours": round(100 * float(tr_ours), 4),
        "median_translation_error_pct_aruco": round(100 * float(tr_theirs), 4),
    }
    # What accuracy costs: every estimator, the contour-only corners (subpixel off), and
    # AndAR's fixed threshold.
    variants = (
        ("artoolkit", True, None),
        ("ippe", True, None),
        ("ippe+lm", False, None),
        ("ippe+lm", True, 100),
    )
    for estimator, subpixel, threshold in variants:
        kw: dict[str, Any] = {} if threshold is None else {"threshold": threshold}
        t = Tracker(
            cam,
            [MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), SIZE_MM)],
            estimator=estimator,
            subpixel=subpixel,
            **kw,
        )
        ms_v, _ = _single_thread(lambda t=t: _paired_times(t.process, run_theirs, imgs_o, imgs_t))
        res = [t.process(i).get("hiro") for i in imgs_o]
        errs = np.array([_errors(m.rotation, m.translation, f) for m, f in zip(res, ours) if m])
        key = f"{estimator}{'' if subpixel else '_no_subpixel'}"
        key += f"_threshold_{threshold}" if threshold is not None else ""
        variant = {
            "ms_median": round(float(np.median(ms_v)), 3),
            "detection": sum(m is not None for m in res) / len(ours),
            "median_rotation_error_deg": round(float(np.median(errs[:, 0])), 4),
            "median_translation_error_pct": round(100 * float(np.median(errs[:, 1])), 4),
        }
        info[f"variant_{key}"] = variant
        # Every variant must still track (contour-only corners cost about 1 % of distance).
        assert variant["detection"] >= 0.95, (key, variant)
        assert variant["median_rotation_error_deg"] < 1.0, (key, variant)
        assert variant["median_translation_error_pct"] < 2.0, (key, variant)
    benchmark.extra_info.update(info)
    print(info)
    det_ours = info["detection_ours"]
    assert det_ours >= 0.95
    assert rot_ours < 1.0 and tr_ours < 0.01
    assert all(np.all(np.isfinite(m.modelview)) for m in res_ours if m)
