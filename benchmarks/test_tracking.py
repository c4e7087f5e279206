"""andar_py's tracker against OpenCV ArUco + IPPE-square, same poses, same frames, one run.

Method: 40 poses (distance 250-900 mm, tilt 0-70 deg, random yaw and offset, markers 40+ px
across) are rendered into 640x480 frames through the same camera (bundled K, OpenCV-model
distortion), each pose twice: an 80 mm Hiro marker for andar_py and an 80 mm ArUco DICT_4X4_50
id 7 for OpenCV, with the same paper margin, wooden-table background, lighting gradient, blur
(sigma 0.6 px) and noise (sigma 2 grey levels, same seed). Each pipeline runs detect + identify
+ pose on all its frames inside the timed function; we report ms per frame, detection rate and
median rotation / translation errors against ground truth, and the time ratio ours / ArUco
(extra_info); each frame's time is the fastest of 5 runs, the two pipelines alternating frame by
frame. Targets (README status): detection >= 99 %, median rotation error <= 0.4 deg,
median translation error <= 0.5 % of distance, ratio <= 1.0.
"""

from __future__ import annotations

import time

import cv2
import numpy as np
import pytest

from andar_py.bench.synth import (
    default_camera,
    hiro_image,
    look_at,
    marker_corners_3d,
    render_marker_frame,
)
from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.tracking import MarkerSpec, Pattern, Tracker

N_POSES = 40
SIZE_MM = 80.0
ARUCO_ID = 7
ROUNDS = 5  # timing repetitions per frame (the fastest counts)


def _camera() -> CameraParams:
    base = default_camera()
    return CameraParams(640, 480, base.K, base.dist)  # OpenCV model: both sides see the same lens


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
def setup():
    cam = _camera()
    poses = _poses(cam)
    dictionary = cv2.aruco.getPredefinedDictionary(cv2.aruco.DICT_4X4_50)
    aruco_img = cv2.aruco.generateImageMarker(dictionary, ARUCO_ID, 240, borderBits=1)
    ours = _render(cam, hiro_image(), poses)
    theirs = _render(cam, aruco_img, poses)
    return cam, poses, dictionary, ours, theirs


def _errors(rot, tr, frame):
    c = (np.trace(rot @ frame.rotation.T) - 1) / 2
    r_err = float(np.degrees(np.arccos(np.clip(c, -1, 1))))
    t_err = float(np.linalg.norm(tr - frame.translation) / np.linalg.norm(frame.translation))
    return r_err, t_err


def _ours(tracker, frames):
    return [tracker.process(f.image).get("hiro") for f in frames]


def _aruco(detector, cam, frames):
    h = SIZE_MM / 2
    obj = np.array([[-h, h, 0], [h, h, 0], [h, -h, 0], [-h, -h, 0]], dtype=np.float64)
    out = []
    for f in frames:
        corners, ids, _ = detector.detectMarkers(f.image)
        pose = None
        if ids is not None:
            for c, i in zip(corners, ids.ravel()):
                if i == ARUCO_ID:
                    ok, rvec, tvec = cv2.solvePnP(
                        obj,
                        c.reshape(4, 2).astype(np.float64),
                        cam.K,
                        cam.dist,
                        flags=cv2.SOLVEPNP_IPPE_SQUARE,
                    )
                    if ok:
                        pose = (cv2.Rodrigues(rvec)[0], tvec.reshape(3))
        out.append(pose)
    return out


def _paired_ms(tracker, detector, cam, ours, theirs) -> tuple[float, float]:
    """Mean ms per frame of each pipeline: warm both; then, frame by frame and alternating
    between the two, time each frame ROUNDS times and keep its fastest run (this shared
    machine's load spikes hit single runs; alternating exposes both to the same load)."""
    _ours(tracker, ours[:2])
    _aruco(detector, cam, theirs[:2])
    best_ours = np.full(len(ours), np.inf)
    best_theirs = np.full(len(theirs), np.inf)
    for _ in range(ROUNDS):
        for i in range(len(ours)):
            t0 = time.perf_counter()
            _ours(tracker, ours[i : i + 1])
            best_ours[i] = min(best_ours[i], time.perf_counter() - t0)
            t0 = time.perf_counter()
            _aruco(detector, cam, theirs[i : i + 1])
            best_theirs[i] = min(best_theirs[i], time.perf_counter() - t0)
    return float(best_ours.mean()) * 1e3, float(best_theirs.mean()) * 1e3


def test_tracking_against_aruco_ippe(benchmark, setup) -> None:
    cam, _poses_used, dictionary, ours, theirs = setup
    tracker = Tracker(cam, [MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), SIZE_MM)])
    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    detector = cv2.aruco.ArucoDetector(dictionary, params)
    # The headline ratio is one thread each (cv2.setNumThreads(1)): AndAR tracks in one
    # thread, and the Droid has one core. OpenCV's ArUco detector also parallelises its
    # adaptive thresholds over the thread pool, which andar_py's pipeline does not; that
    # ratio is reported beside it (all_threads), measured in the same run.
    threads = cv2.getNumThreads()
    try:
        cv2.setNumThreads(1)
        ms_ours, ms_theirs = _paired_ms(tracker, detector, cam, ours, theirs)
        res_ours = benchmark.pedantic(_ours, args=(tracker, ours), rounds=1, iterations=1)
        res_theirs = _aruco(detector, cam, theirs)
    finally:
        cv2.setNumThreads(threads)
    ms_ours_mt, ms_theirs_mt = _paired_ms(tracker, detector, cam, ours, theirs)

    err_ours = [_errors(m.rotation, m.translation, f) for m, f in zip(res_ours, ours) if m]
    err_theirs = [_errors(p[0], p[1], f) for p, f in zip(res_theirs, theirs) if p]
    det_ours = sum(m is not None for m in res_ours) / len(ours)
    det_theirs = sum(p is not None for p in res_theirs) / len(theirs)
    rot_ours, tr_ours = np.median(np.array(err_ours), axis=0)
    rot_theirs, tr_theirs = np.median(np.array(err_theirs), axis=0)
    info = {
        "frames": len(ours),
        "ms_per_frame_ours": round(ms_ours, 3),
        "ms_per_frame_aruco_ippe": round(ms_theirs, 3),
        "time_ratio_ours_over_aruco": round(ms_ours / ms_theirs, 3),
        "threads": 1,
        "ms_per_frame_ours_all_threads": round(ms_ours_mt, 3),
        "ms_per_frame_aruco_ippe_all_threads": round(ms_theirs_mt, 3),
        "time_ratio_ours_over_aruco_all_threads": round(ms_ours_mt / ms_theirs_mt, 3),
        "opencv_threads": threads,
        "detection_ours": det_ours,
        "detection_aruco": det_theirs,
        "median_rotation_error_deg_ours": round(float(rot_ours), 4),
        "median_rotation_error_deg_aruco": round(float(rot_theirs), 4),
        "median_translation_error_pct_ours": round(100 * float(tr_ours), 4),
        "median_translation_error_pct_aruco": round(100 * float(tr_theirs), 4),
    }
    # What accuracy costs: every estimator, and the contour-only corners (subpixel off).
    for estimator, subpixel in (("artoolkit", True), ("ippe", True), ("ippe+lm", False)):
        t = Tracker(
            cam,
            [MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), SIZE_MM)],
            estimator=estimator,
            subpixel=subpixel,
        )
        _ours(t, ours[:2])
        best = np.full(len(ours), np.inf)
        for _ in range(ROUNDS):
            for i in range(len(ours)):
                t0 = time.perf_counter()
                _ours(t, ours[i : i + 1])
                best[i] = min(best[i], time.perf_counter() - t0)
        res = _ours(t, ours)
        ms = float(best.mean()) * 1e3
        errs = np.array([_errors(m.rotation, m.translation, f) for m, f in zip(res, ours) if m])
        key = f"{estimator}{'' if subpixel else '_no_subpixel'}"
        variant = {
            "ms_per_frame": round(ms, 3),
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
    # Outputs must be right (the targets themselves are reported, not timed assertions).
    assert det_ours >= 0.95
    assert rot_ours < 1.0 and tr_ours < 0.01
    assert all(np.all(np.isfinite(m.modelview)) for m in res_ours if m)
