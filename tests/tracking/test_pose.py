"""Pose estimators: synthetic round trips, the ambiguity, continuous mode, hard cases."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.errors import ConfigError, TrackingError
from andar_py.tracking.pose import (
    DEFAULT_ESTIMATOR,
    ESTIMATORS,
    PoseEstimate,
    _ideal_error,
    _lm_refine,
    _solve_ippe,
    estimate_pose,
    marker_points,
    rotation_angle_deg,
)

FACING = np.diag([1.0, -1.0, -1.0])  # the marker squarely facing the camera, upright
SIZE_MM = 80.0
X = marker_points(SIZE_MM)


@pytest.fixture(scope="module")
def cam() -> CameraParams:
    """AndAR's classic 640x480 camera (v1 distortion, ~11 px at the corners)."""
    return CameraParams.load(data_path("camera_para.dat"))


def _axis_angle(axis: list[float] | np.ndarray, deg: float) -> np.ndarray:
    a = np.asarray(axis, dtype=np.float64)
    R, _ = cv2.Rodrigues(a / np.linalg.norm(a) * math.radians(deg))
    return R


def _random_pose(rng: np.random.Generator, tilt_max: float = 70.0) -> tuple[np.ndarray, np.ndarray]:
    """Tilt up to ``tilt_max`` about a random in-plane axis, any spin, 250-1000 mm away (the
    80 mm marker spans ~40-230 px with this camera), anywhere near the image centre."""
    az = rng.uniform(0.0, 2 * math.pi)
    R = (
        _axis_angle([math.cos(az), math.sin(az), 0.0], rng.uniform(0.0, tilt_max))
        @ FACING
        @ _axis_angle([0, 0, 1], rng.uniform(-180, 180))
    )
    d = rng.uniform(250.0, 1000.0)
    return R, np.array([rng.uniform(-0.15, 0.15) * d, rng.uniform(-0.1, 0.1) * d, d])


def _corners(cam: CameraParams, R: np.ndarray, t: np.ndarray) -> np.ndarray:
    return cam.project(X @ R.T + t)  # observed (distorted) pixels, TL, TR, BR, BL


def _errors(R: np.ndarray, t: np.ndarray, est: PoseEstimate) -> tuple[float, float]:
    """(rotation error in degrees, translation error in % of the distance)."""
    return (
        rotation_angle_deg(R, est.rotation),
        100.0 * float(np.linalg.norm(est.translation - t) / np.linalg.norm(t)),
    )


def test_estimator_names() -> None:
    assert ESTIMATORS == ("artoolkit", "ippe", "ippe+lm")
    assert DEFAULT_ESTIMATOR == "ippe+lm"


# --------------------------------------------------------------------------- round trips


@pytest.mark.parametrize("method", ESTIMATORS)
def test_noise_free_round_trip_is_exact(cam: CameraParams, method: str) -> None:
    # Exact corners: every estimator must recover the pose to numerical precision (~1e-10°
    # measured; ARToolKit's halving angle search gets there too, through its 5 rounds).
    rng = np.random.default_rng(10)
    for _ in range(25):
        R, t = _random_pose(rng)
        est = estimate_pose(_corners(cam, R, t), cam, SIZE_MM, method=method)
        rot, trans = _errors(R, t, est)
        assert rot < 1e-7 and trans < 1e-7
        assert est.error_px < 1e-6
        np.testing.assert_allclose(est.rotation @ est.rotation.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(est.rotation) == pytest.approx(1.0)
        assert est.method == method


# Tolerances for 300 poses with σ = 0.2 px corner noise (what subpixel line-fit corners of a
# 40-230 px marker achieve). The planar pose's rotation is poorly conditioned with only four
# points, so the medians, not the tails, are stated; each bound is ~10 % above what the
# estimator achieves on this seed, ARToolKit's coarse angle search being about twice IPPE's.
NOISY_LIMITS = {"artoolkit": (0.8, 0.25), "ippe": (0.42, 0.2), "ippe+lm": (0.4, 0.5)}


@pytest.mark.parametrize("method", ESTIMATORS)
def test_noisy_round_trip_meets_the_accuracy_targets(cam: CameraParams, method: str) -> None:
    rng = np.random.default_rng(2)
    rot, trans = [], []
    for _ in range(300):
        R, t = _random_pose(rng)
        c = _corners(cam, R, t) + rng.normal(0.0, 0.2, (4, 2))
        e = _errors(R, t, estimate_pose(c, cam, SIZE_MM, method=method))
        rot.append(e[0])
        trans.append(e[1])
    rot_limit, trans_limit = NOISY_LIMITS[method]
    # For the default estimator these are issue 2's targets: ≤ 0.4° and ≤ 0.5 % of distance.
    assert np.median(rot) <= rot_limit
    assert np.median(trans) <= trans_limit


def test_lm_improves_the_tail_over_plain_ippe(cam: CameraParams) -> None:
    rng = np.random.default_rng(4)
    worse = []
    for _ in range(100):
        R, t = _random_pose(rng)
        c = _corners(cam, R, t) + rng.normal(0.0, 0.2, (4, 2))
        a = estimate_pose(c, cam, SIZE_MM, method="ippe")
        b = estimate_pose(c, cam, SIZE_MM, method="ippe+lm")
        worse.append(b.error_px - a.error_px)
    # LM never raises the reprojection error it minimises (up to the distortion round trip).
    assert max(worse) < 1e-6


def test_distorted_corners_are_undistorted_before_solving(cam: CameraParams) -> None:
    R, t = _axis_angle([1, 1, 0], 30) @ FACING, np.array([150.0, 100.0, 400.0])  # near a corner
    c = _corners(cam, R, t)
    est = estimate_pose(c, cam, SIZE_MM)
    assert _errors(R, t, est)[0] < 1e-4
    # Ignoring the ~5 px of distortion there would cost over a degree.
    pinhole = CameraParams(cam.width, cam.height, cam.K, np.zeros(5))
    assert _errors(R, t, estimate_pose(c, pinhole, SIZE_MM))[0] > 1.0


# --------------------------------------------------------------------------- vs OpenCV


def test_ippe_matches_cv2_solvepnp_ippe_square(cam: CameraParams) -> None:
    rng = np.random.default_rng(7)
    for _ in range(40):
        R, t = _random_pose(rng)
        c = _corners(cam, R, t) + rng.normal(0.0, 0.3, (4, 2))
        ours = estimate_pose(c, cam, SIZE_MM, method="ippe")
        ok, rvec, tvec = cv2.solvePnP(
            X, cam.observed_to_ideal(c), cam.K, None, flags=cv2.SOLVEPNP_IPPE_SQUARE
        )
        assert ok
        Rc, _ = cv2.Rodrigues(rvec)
        # Same closed form: rotations agree to float precision; OpenCV computes the translation
        # its own way (from the homography), ours by least squares, hence 1e-4 relative.
        assert rotation_angle_deg(Rc, ours.rotation) < 1e-3
        np.testing.assert_allclose(ours.translation, tvec.ravel(), rtol=1e-4, atol=1e-3)


def test_lm_reaches_the_same_minimum_as_cv2_solvepnprefinelm(cam: CameraParams) -> None:
    rng = np.random.default_rng(8)
    for _ in range(20):
        R, t = _random_pose(rng)
        u = cam.observed_to_ideal(_corners(cam, R, t) + rng.normal(0.0, 0.3, (4, 2)))
        R0, t0 = _solve_ippe(cam.K, X, u, SIZE_MM)[0]
        Rl, tl = _lm_refine(cam.K, R0, t0, X, u)
        rvec, _ = cv2.Rodrigues(R0)
        rv, tv = cv2.solvePnPRefineLM(X, u, cam.K, None, rvec.copy(), t0.copy().reshape(3, 1))
        Rc, _ = cv2.Rodrigues(rv)
        # The same minimum: ours fits at least as well, and the poses differ only along the
        # flat bottom of the cost (a few 1e-4 degrees for these 4-point problems).
        assert _ideal_error(cam.K, Rl, tl, X, u) <= _ideal_error(cam.K, Rc, tv.ravel(), X, u) + 1e-9
        assert rotation_angle_deg(Rc, Rl) < 1e-2
        np.testing.assert_allclose(tl, tv.ravel(), rtol=1e-4, atol=1e-3)


# --------------------------------------------------------------------------- ambiguity


def _flip_counts(cam: CameraParams, method: str, previous: bool) -> int:
    # A near-frontal (12°), distant (1200 mm, ~47 px) marker with 0.3 px noise: the two IPPE
    # branches fit almost equally well, the frontal "pose flip".
    R = _axis_angle([1, 0.3, 0], 12.0) @ FACING
    t = np.array([20.0, 10.0, 1200.0])
    rng = np.random.default_rng(1)
    flips = 0
    for _ in range(150):
        c = _corners(cam, R, t) + rng.normal(0.0, 0.3, (4, 2))
        est = estimate_pose(c, cam, SIZE_MM, method=method, previous=(R, t) if previous else None)
        flips += rotation_angle_deg(R, est.rotation) > 18.0  # the other branch is ~24° away
    return flips


@pytest.mark.parametrize("method", ["ippe", "ippe+lm"])
def test_previous_pose_resolves_the_frontal_flip(cam: CameraParams, method: str) -> None:
    without = _flip_counts(cam, method, previous=False)
    with_prev = _flip_counts(cam, method, previous=True)
    assert without >= 15
    # Plain IPPE keeps both branches, so agreement always picks the right one. After LM a
    # noisy frame can have only one minimum left, the flipped one; that stays rare.
    assert with_prev <= (0 if method == "ippe" else without // 5)


def test_ippe_reports_the_other_branch_as_alternative(cam: CameraParams) -> None:
    R, t = _axis_angle([1, 0, 0], 20.0) @ FACING, np.array([0.0, 0.0, 600.0])
    est = estimate_pose(_corners(cam, R, t), cam, SIZE_MM, method="ippe")
    assert est.alternative is not None
    assert rotation_angle_deg(est.rotation, est.alternative.rotation) > 20.0
    assert est.alternative.error_px > est.error_px
    assert estimate_pose(_corners(cam, R, t), cam, SIZE_MM, method="artoolkit").alternative is None


# --------------------------------------------------------------------------- continuous mode


def test_artoolkit_continuous_mode_tracks_from_the_previous_pose(cam: CameraParams) -> None:
    rng = np.random.default_rng(12)
    R, t = _random_pose(rng, tilt_max=50.0)
    R2 = _axis_angle([0, 1, 0], 2.0) @ R  # the next frame, 2° on
    c = _corners(cam, R2, t)
    est = estimate_pose(c, cam, SIZE_MM, method="artoolkit", previous=(R, t))
    # arGetTransMatCont stops as soon as the mean squared error is below 1 px²
    # (AR_GET_TRANS_MAT_MAX_FIT_ERROR), so it lags the true pose a little: by design.
    assert est.error_px < 1.0
    assert rotation_angle_deg(R2, est.rotation) < 0.5
    assert rotation_angle_deg(R2, est.rotation) < rotation_angle_deg(R2, R)


def test_artoolkit_continuous_mode_falls_back_to_a_full_fit(cam: CameraParams) -> None:
    # arGetTransMatCont: a previous rotation that fits badly (err > 1 px²) triggers a fresh
    # arGetTransMat, and the better fit wins.
    R, t = _axis_angle([1, 1, 0], 30.0) @ FACING, np.array([30.0, -20.0, 400.0])
    c = _corners(cam, R, t)
    for bad in (_axis_angle([0, 0, 1], 120.0) @ R, _axis_angle([0, 1, 0], 170.0) @ R):
        est = estimate_pose(c, cam, SIZE_MM, method="artoolkit", previous=(bad, t))
        assert rotation_angle_deg(R, est.rotation) < 1e-3


def test_previous_accepts_a_pose_object(cam: CameraParams) -> None:
    R, t = _axis_angle([1, 0, 0], 25.0) @ FACING, np.array([0.0, 0.0, 500.0])
    c = _corners(cam, R, t)
    first = estimate_pose(c, cam, SIZE_MM)
    again = estimate_pose(c, cam, SIZE_MM, previous=first)
    assert rotation_angle_deg(first.rotation, again.rotation) < 1e-6


# --------------------------------------------------------------------------- hard cases


@given(
    tilt=st.floats(80.0, 89.9),
    az=st.floats(0.0, 2 * math.pi),
    dist=st.floats(60.0, 50000.0),
    size=st.floats(1.0, 300.0),
    noise=st.sampled_from([0.0, 0.05, 0.5]),
    seed=st.integers(0, 2**16),
)
def test_pose_stays_finite_at_grazing_angles_and_any_scale(
    tilt: float, az: float, dist: float, size: float, noise: float, seed: int
) -> None:
    cam = CameraParams.load(data_path("camera_para.dat"))
    with np.errstate(under="ignore"):  # hypothesis picks subnormal angles; harmless here
        R = _axis_angle([math.cos(az), math.sin(az), 0.0], tilt) @ FACING
        t = np.array([0.05 * dist, -0.03 * dist, dist])
        P = marker_points(size) @ R.T + t
    if np.any(P[:, 2] <= 1.0):
        return
    c = cam.project(P) + np.random.default_rng(seed).normal(0.0, noise, (4, 2))
    for method in ESTIMATORS:
        try:
            est = estimate_pose(c, cam, size, method=method)
        except TrackingError:
            continue
        assert np.all(np.isfinite(est.rotation)) and np.all(np.isfinite(est.translation))
        assert math.isfinite(est.error_px)
        assert est.translation[2] > 0.0


@given(
    base=st.lists(st.floats(0.0, 640.0), min_size=2, max_size=2),
    direction=st.floats(0.0, 2 * math.pi),
    spacing=st.lists(st.floats(0.0, 300.0), min_size=4, max_size=4),
    offset=st.lists(st.floats(-1e-3, 1e-3), min_size=4, max_size=4),
)
def test_nearly_collinear_corners_give_finite_pose_or_tracking_error(
    base: list[float], direction: float, spacing: list[float], offset: list[float]
) -> None:
    cam = CameraParams.load(data_path("camera_para.dat"))
    d = np.array([math.cos(direction), math.sin(direction)])
    n = np.array([-d[1], d[0]])
    with np.errstate(under="ignore"):
        c = np.array([np.asarray(base) + s * d + o * n for s, o in zip(sorted(spacing), offset)])
    for method in ESTIMATORS:
        try:
            est = estimate_pose(c, cam, SIZE_MM, method=method)
        except TrackingError:
            continue
        assert np.all(np.isfinite(est.rotation)) and np.all(np.isfinite(est.translation))


def test_tiny_and_very_distant_markers_are_solved(cam: CameraParams) -> None:
    # 10 mm at 1.5 m is ~5 px across; 80 mm at 20 m is ~3 px. Exact corners still pin the pose.
    for size, dist in ((10.0, 1500.0), (80.0, 20000.0)):
        R, t = _axis_angle([1, 0.5, 0], 35.0) @ FACING, np.array([10.0, 5.0, dist])
        c = cam.project(marker_points(size) @ R.T + t)
        for method in ESTIMATORS:
            est = estimate_pose(c, cam, size, method=method)
            assert np.linalg.norm(est.translation - t) / dist < 1e-3


def test_mirrored_or_collinear_corners_raise_tracking_error(cam: CameraParams) -> None:
    R, t = _axis_angle([1, 0, 0], 20.0) @ FACING, np.array([0.0, 0.0, 500.0])
    c = _corners(cam, R, t)
    with pytest.raises(TrackingError, match="not a convex quad in TL, TR, BR, BL order"):
        estimate_pose(c[::-1], cam, SIZE_MM)  # counter-clockwise: the marker seen from behind
    line = np.array([[100.0, 100.0], [200.0, 100.0], [300.0, 100.0], [400.0, 100.0]])
    for method in ESTIMATORS:
        with pytest.raises(TrackingError, match="convex quad"):
            estimate_pose(line, cam, SIZE_MM, method=method)


# --------------------------------------------------------------------------- bad arguments


def test_bad_arguments_raise_config_error(cam: CameraParams) -> None:
    good = _corners(cam, FACING, np.array([0.0, 0.0, 500.0]))
    with pytest.raises(ConfigError, match=r"unknown pose estimator 'epnp'"):
        estimate_pose(good, cam, SIZE_MM, method="epnp")
    with pytest.raises(ConfigError, match=r"corners must have shape \(4, 2\)"):
        estimate_pose(good[:3], cam, SIZE_MM)
    with pytest.raises(ConfigError, match="non-finite"):
        estimate_pose(np.where(good > 300, np.nan, good), cam, SIZE_MM)
    for size in (0.0, -80.0, math.nan, math.inf, "big"):
        with pytest.raises(ConfigError, match="size_mm must be a finite number > 0"):
            estimate_pose(good, cam, size)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match=r"previous pose must be rotation \(3, 3\)"):
        estimate_pose(good, cam, SIZE_MM, previous=(np.eye(2), np.zeros(3)))
    with pytest.raises(ConfigError, match="previous must be"):
        estimate_pose(good, cam, SIZE_MM, previous=42)
    with pytest.raises(ConfigError, match="camera must be a CameraParams"):
        estimate_pose(good, "camera_para.dat", SIZE_MM)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="corners must hold numbers"):
        estimate_pose([["a", "b"]] * 4, cam, SIZE_MM)
    with pytest.raises(ConfigError, match="previous rotation must hold numbers"):
        estimate_pose(good, cam, SIZE_MM, previous=("R", np.zeros(3)))


def test_ippe_lm_falls_back_to_numpy_lm_when_opencv_refinement_fails(
    cam: CameraParams, monkeypatch: pytest.MonkeyPatch
) -> None:
    rng = np.random.default_rng(21)
    R, t = _random_pose(rng)
    c = _corners(cam, R, t) + rng.normal(0.0, 0.2, (4, 2))
    reference = estimate_pose(c, cam, SIZE_MM, method="ippe+lm")

    def broken(*args: object, **kwargs: object) -> None:
        raise cv2.error("simulated failure")

    monkeypatch.setattr(cv2, "solvePnPRefineLM", broken)
    fallback = estimate_pose(c, cam, SIZE_MM, method="ippe+lm")
    assert rotation_angle_deg(reference.rotation, fallback.rotation) < 1e-2
    assert fallback.error_px == pytest.approx(reference.error_px, abs=1e-6)
