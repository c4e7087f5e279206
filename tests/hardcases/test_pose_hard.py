"""Pose hard cases: grazing angles, degenerate quads, tiny / distant markers, noise, the frontal
two-fold ambiguity and continuous mode after a lost frame.

Every estimate must be finite, a proper rotation (orthonormal, det +1) with the marker in front
of the camera, or else a :class:`~andar_py.errors.TrackingError` (the documented answer for
corners no pose explains). Synthetic corners come from the camera's own ``project`` (with the
bundled camera's v1 distortion), so noise-free corners have an exact answer.

Tolerances (stated per estimator)
---------------------------------
- Exact corners, IPPE methods: reprojection ≤ 1e-5 px, rotation ≤ 1e-3°, translation ≤ 1e-6
  relative. Both solve the exact homography in closed form (+ LM), so only float64 rounding
  through the undistortion (1e-9 px) and the SVD remains; grazing angles amplify it by
  ~1/cos(tilt) ≤ 600, and plain IPPE (no LM polish) keeps ~2e-6 px at 80° and 150 mm.
- Exact corners, ``artoolkit``: reprojection ≤ 1.05 px. arGetTransMat (and arGetTransMatCont)
  stop once the mean squared ideal-pixel error is below 1 px² (``AR_GET_TRANS_MAT_MAX_FIT_ERROR``),
  so that is all they promise; the distortion stretches it by up to 5 % in observed pixels.
- Noisy corners, ``ippe+lm`` on a distortion-free camera: the RMS residual is at most the RMS
  of the noise itself (the true pose is a candidate the least-squares fit can only improve on),
  plus 1e-6 px.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.errors import TrackingError
from andar_py.tracking.pose import (
    AMBIGUITY_SLACK_PX,
    ESTIMATORS,
    PoseEstimate,
    estimate_pose,
    marker_points,
    rotation_angle_deg,
)

CAM = CameraParams.load(data_path("camera_para.dat"))  # AndAR's v1 camera, 640x480
PINHOLE = CameraParams.from_fov(640, 480, 60.0)
SIZE_MM = 80.0
FACING = np.diag([1.0, -1.0, -1.0])  # marker frame (y up, z to viewer) → camera (y down, z fwd)

EXACT_PX = 1e-5
EXACT_DEG = 1e-3
EXACT_REL_T = 1e-6
# arGetTransMat's threshold is 1 px RMS in *ideal* pixels; the bundled camera's v1 distortion
# maps that to at most 5 % more in the observed pixels error_px is measured in
ARTOOLKIT_FIT_PX = 1.05


def reals(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Floats in [lo, hi] rounded to 1e-9: no subnormals, whose squares would underflow."""
    return st.floats(lo, hi).map(lambda v: round(v, 9))


def axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def tilted(tilt_deg: float, axis_deg: float, spin_deg: float = 0.0) -> np.ndarray:
    """Marker → camera rotation: facing the camera, spun about its normal, then tilted by
    ``tilt_deg`` about an in-plane axis at ``axis_deg``."""
    ax = math.radians(axis_deg)
    tilt = axis_angle(np.array([math.cos(ax), math.sin(ax), 0.0]), math.radians(tilt_deg))
    spin = axis_angle(np.array([0.0, 0.0, 1.0]), math.radians(spin_deg))
    return FACING @ tilt @ spin


def corners_of(cam: CameraParams, R: np.ndarray, t: np.ndarray, size: float = SIZE_MM):
    return cam.project(marker_points(size) @ R.T + t)


def assert_valid_pose(p: PoseEstimate) -> None:
    R, t = p.rotation, p.translation
    assert np.all(np.isfinite(R)) and np.all(np.isfinite(t)) and math.isfinite(p.error_px)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-9)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-9)
    assert t[2] > 0.0, f"marker behind the camera: t={t!r}"
    assert p.error_px >= 0.0


def solve(corners, cam, size=SIZE_MM, **kw) -> PoseEstimate | TrackingError:
    """estimate_pose, with TrackingError (the documented fallback) returned instead of raised."""
    try:
        p = estimate_pose(corners, cam, size, **kw)
    except TrackingError as exc:
        assert "corners" in str(exc) or "pose" in str(exc), str(exc)
        return exc
    assert_valid_pose(p)
    if p.alternative is not None:
        assert_valid_pose(p.alternative)
    return p


def assert_exact(p: PoseEstimate, R: np.ndarray, t: np.ndarray, method: str) -> None:
    if method == "artoolkit":
        assert p.error_px <= ARTOOLKIT_FIT_PX
        return
    assert p.error_px <= EXACT_PX
    assert rotation_angle_deg(p.rotation, R) <= EXACT_DEG
    assert np.linalg.norm(p.translation - t) <= EXACT_REL_T * np.linalg.norm(t)


methods = st.sampled_from(ESTIMATORS)


@given(
    reals(80.0, 89.9),
    reals(0.0, 360.0),
    reals(0.0, 360.0),
    reals(-0.3, 0.3),
    reals(-0.3, 0.3),
    reals(150.0, 1500.0),
    methods,
)
def test_pose_stays_exact_when_the_marker_is_nearly_edge_on(tilt, axis, spin, fx, fy, z, method):
    R = tilted(tilt, axis, spin)
    t = np.array([fx * z, fy * z, z])
    assume(np.all((marker_points(SIZE_MM) @ R.T + t)[:, 2] > 10.0))
    p = solve(corners_of(CAM, R, t), CAM, method=method)
    if isinstance(p, TrackingError):
        # only a quad that has collapsed to (almost) a line may be refused
        assert "convex quad" in str(p) or "front of the camera" in str(p)
        return
    assert_exact(p, R, t, method)


@given(reals(0.0, 60.0), reals(0.0, 360.0), st.integers(0, 3), reals(-1.0, 1.0), methods)
def test_pose_of_nearly_collinear_corners_is_finite_or_a_tracking_error(
    tilt, axis, k, offset_exp, method
):
    # move corner k onto the line through its two neighbours, then off it by ±10^(-9..0) px
    R = tilted(tilt, axis)
    t = np.array([10.0, -5.0, 500.0])
    c = corners_of(CAM, R, t).copy()
    a, b = c[k - 1], c[(k + 1) % 4]
    d = (b - a) / np.linalg.norm(b - a)
    normal = np.array([-d[1], d[0]])
    c[k] = (a + b) / 2 + math.copysign(10.0 ** (-9.0 + 9.0 * abs(offset_exp)), offset_exp) * normal
    solve(c, CAM, method=method)


@pytest.mark.parametrize("method", ESTIMATORS)
@pytest.mark.parametrize(
    "corners",
    [
        [[100.0, 100.0], [200.0, 100.0], [300.0, 100.0], [400.0, 100.0]],  # all on one line
        [[100.0, 100.0], [100.0, 100.0], [200.0, 200.0], [100.0, 200.0]],  # a repeated corner
        [[100.0, 100.0], [100.0, 200.0], [200.0, 200.0], [200.0, 100.0]],  # mirrored order
        [[100.0, 100.0], [300.0, 300.0], [300.0, 100.0], [100.0, 300.0]],  # bow tie
        [[5.0, 5.0], [5.0, 5.0], [5.0, 5.0], [5.0, 5.0]],  # a point
    ],
    ids=["collinear", "repeated", "mirrored", "bowtie", "point"],
)
def test_pose_of_degenerate_quads_is_a_tracking_error(corners, method):
    with pytest.raises(TrackingError, match=r"corners .* not a convex quad"):
        estimate_pose(np.array(corners), CAM, SIZE_MM, method=method)


@given(reals(0.0, 60.0), reals(0.0, 360.0), st.floats(3.0, 6.0), methods)
def test_pose_of_a_very_distant_marker_is_finite_and_points_at_it(tilt, axis, log_z, method):
    # 80 mm at 1 m .. 1 km: from 56 px down to a twentieth of a pixel
    z = 10.0**log_z
    R = tilted(tilt, axis)
    t = np.array([0.05 * z, -0.03 * z, z])
    p = solve(corners_of(CAM, R, t), CAM, method=method)
    if isinstance(p, TrackingError):
        return
    # the direction to the marker is what the corners fix; depth and rotation may be weak
    cos = float(p.translation @ t) / (np.linalg.norm(p.translation) * np.linalg.norm(t))
    assert cos >= math.cos(math.radians(0.1))
    if method != "artoolkit":
        assert p.error_px <= 1e-3


@given(st.floats(-3.0, 2.0), reals(0.0, 60.0), methods)
def test_pose_of_a_very_small_marker_is_finite_or_a_tracking_error(log_size, tilt, method):
    size = 10.0**log_size  # 1 µm .. 100 mm at 500 mm
    R = tilted(tilt, 30.0)
    t = np.array([5.0, 5.0, 500.0])
    p = solve(corners_of(CAM, R, t, size), CAM, size=size, method=method)
    if isinstance(p, TrackingError):
        assert size < 1.0, "a 1 mm marker at 500 mm is still 1.4 px wide"
        return
    if size >= 1.0:
        assert_exact(p, R, t, method)


@given(
    reals(0.0, 70.0),
    reals(0.0, 360.0),
    reals(200.0, 2000.0),
    st.floats(0.01, 1.0),
    st.integers(0, 2**32 - 1),
)
def test_pose_residual_never_exceeds_the_corner_noise(tilt, axis, z, sigma, seed):
    R = tilted(tilt, axis, 17.0)
    t = np.array([0.1 * z, -0.05 * z, z])
    clean = corners_of(PINHOLE, R, t)
    noise = np.random.default_rng(seed).normal(0.0, sigma, (4, 2))
    p = solve(clean + noise, PINHOLE, method="ippe+lm")
    if isinstance(p, TrackingError):
        return
    noise_rms = float(np.sqrt(np.mean(np.sum(noise**2, axis=1))))
    assert p.error_px <= noise_rms + 1e-6


@given(reals(0.0, 89.0), reals(0.0, 360.0), st.floats(0.0, 2.0), st.integers(0, 999), methods)
def test_pose_of_noisy_corners_is_finite_for_every_estimator(tilt, axis, sigma, seed, method):
    R = tilted(tilt, axis)
    t = np.array([-20.0, 30.0, 600.0])
    c = corners_of(CAM, R, t) + np.random.default_rng(seed).normal(0.0, sigma, (4, 2))
    solve(c, CAM, method=method)


@given(st.floats(0.0, 4.0), st.floats(-4.0, 4.0), st.floats(-4.0, 4.0))
def test_homography_stays_conditioned_for_far_off_centre_pixel_coordinates(log_side, ux, uy):
    # a 16-megapixel camera with the marker near an image corner, a few px to 10k px wide:
    # an unnormalised DLT mixes 1 and 1e8 in one matrix and loses the pose
    cam = CameraParams.from_fov(16384, 16384, 50.0)
    side_px = 4.0 * 10.0**log_side
    z = cam.fx * SIZE_MM / side_px
    R = tilted(25.0, 40.0)
    t = np.array([ux * 0.1 * z, uy * 0.1 * z, z])
    c = corners_of(cam, R, t)
    assume(np.all(np.abs(c - 8191.5) < 8192.0))
    for method in ("ippe", "ippe+lm"):
        p = solve(c, cam, method=method)
        if isinstance(p, TrackingError):
            assert side_px < 4.0
            continue
        assert p.error_px <= 1e-6 * max(1.0, side_px)


@given(
    reals(0.0, 8.0),
    reals(0.0, 360.0),
    reals(400.0, 3000.0),
    st.floats(0.05, 0.5),
    st.integers(0, 999),
    st.sampled_from(["ippe", "ippe+lm"]),
)
def test_both_ippe_solutions_are_valid_near_the_frontal_ambiguity(
    tilt, axis, z, sigma, seed, method
):
    R = tilted(tilt, axis, 5.0)
    t = np.array([20.0, -10.0, z])
    c = corners_of(CAM, R, t) + np.random.default_rng(seed).normal(0.0, sigma, (4, 2))
    p = solve(c, CAM, method=method)
    if isinstance(p, TrackingError):
        return
    branches = [p] + ([p.alternative] if p.alternative is not None else [])
    # the winner explains the corners about as well as the noise allows (plain IPPE, a
    # first-order centre-tangent solution without the LM polish, may be 0.5 px off that);
    # the other branch (already checked to be a valid pose) is the other local fit, so it
    # can only be worse — selection is by ideal-pixel error, error_px is in observed pixels
    slack = 0.5 if method == "ippe" else 0.0
    assert p.error_px <= 4.0 * sigma + slack + 1e-6
    if p.alternative is not None:
        assert p.alternative.error_px >= p.error_px - 1e-3
    # with the true pose as the previous frame, continuous mode keeps the branch nearer to it
    q = solve(c, CAM, method=method, previous=(R, t))
    assert isinstance(q, PoseEstimate)
    nearest = min(rotation_angle_deg(b.rotation, R) for b in branches)
    assert rotation_angle_deg(q.rotation, R) <= nearest + 1e-6
    assert q.error_px <= p.error_px + AMBIGUITY_SLACK_PX


@given(
    reals(10.0, 60.0),
    reals(0.0, 360.0),
    reals(1.0, 15.0),
    reals(300.0, 900.0),
    st.integers(2, 6),
    methods,
)
def test_continuous_mode_after_lost_frames_recovers_the_current_pose(
    tilt, axis, step_deg, z, lost, method
):
    # frames k-lost .. k-1 were lost: the previous pose is `lost` steps of motion old
    def truth(k: int):  # tilt grows by 2° a frame (≤ 72°): the marker stays a proper quad
        return tilted(tilt + 2.0 * k, axis + k * step_deg), np.array(
            [4.0 * k, -3.0 * k, z + 10.0 * k]
        )

    R0, t0 = truth(0)
    first = solve(corners_of(CAM, R0, t0), CAM, method=method)
    assert isinstance(first, PoseEstimate)
    R1, t1 = truth(lost)
    again = solve(corners_of(CAM, R1, t1), CAM, method=method, previous=first)
    assert isinstance(again, PoseEstimate)
    if method == "artoolkit":
        # arGetTransMatCont refits from scratch when the continuous fit is worse than 1 px²
        assert again.error_px <= ARTOOLKIT_FIT_PX
    else:
        assert again.error_px <= AMBIGUITY_SLACK_PX + EXACT_PX


@given(
    reals(0.0, 360.0),
    reals(0.0, 180.0),
    reals(-2000.0, 2000.0),
    reals(-2000.0, 2000.0),
    reals(-2000.0, 5000.0),
    st.sampled_from(["ippe", "ippe+lm"]),
)
def test_continuous_mode_with_a_wrong_previous_pose_still_fits_the_corners(
    axis, angle, x, y, z, method
):
    R = tilted(40.0, 20.0)
    t = np.array([30.0, -20.0, 400.0])
    prev = (axis_angle(np.array([math.cos(axis), math.sin(axis), 0.3]), math.radians(angle)),)
    p = solve(corners_of(CAM, R, t), CAM, method=method, previous=(*prev, np.array([x, y, z])))
    assert isinstance(p, PoseEstimate)
    assert p.error_px <= AMBIGUITY_SLACK_PX + EXACT_PX


@given(reals(0.0, 360.0), reals(90.0, 180.0))
def test_artoolkit_continuous_mode_with_a_back_facing_previous_pose_falls_back_to_a_full_fit(
    axis, angle
):
    # arGetTransMatCont: when the fit from the previous pose is worse than 1 px², ARToolKit
    # runs arGetTransMat from scratch and keeps the better of the two.
    R = tilted(40.0, 20.0)
    t = np.array([30.0, -20.0, 400.0])
    prev_R = axis_angle(np.array([math.cos(axis), math.sin(axis), 0.0]), math.radians(angle)) @ R
    p = solve(corners_of(CAM, R, t), CAM, method="artoolkit", previous=(prev_R, t))
    assert isinstance(p, PoseEstimate), f"refused: {p}"
    assert p.error_px <= ARTOOLKIT_FIT_PX
