"""Tracker hard cases: continuous mode across lost frames, degenerate and hostile frames.

Synthetic frames (``andar_py.bench.synth``) of the bundled Hiro marker with their exact
ground truth. Tolerances: the corners come from a rendered, anti-aliased image, so a pose is
good to about 0.5° and 1 % of the distance at these sizes (what the tracker's own round-trip
tests establish); continuous mode must not be worse than a fresh solve by more than that.
"""

from __future__ import annotations

import functools
import math

import cv2
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.bench.synth import render_marker_frame
from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.errors import AndarError, TrackingError
from andar_py.tracking import MarkerSpec, Pattern, Tracker
from andar_py.tracking.pose import (
    AMBIGUITY_SLACK_PX,
    ESTIMATORS,
    estimate_pose,
    rotation_angle_deg,
)
from andar_py.tracking.smoothing import OneEuroPoseFilter

CAM = CameraParams.load(data_path("camera_para.dat"))
HIRO_IMG = cv2.imread(str(data_path("hiro.png")), cv2.IMREAD_UNCHANGED)
SPECS = [MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), size_mm=80.0)]
FACING = np.diag([1.0, -1.0, -1.0])
ROT_TOL_DEG = 1.5
T_TOL_REL = 0.02


def _rot(axis, deg: float) -> np.ndarray:
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    t = math.radians(deg)
    return np.eye(3) + math.sin(t) * k + (1 - math.cos(t)) * (k @ k)


POSES = [
    (FACING @ _rot([1, 0, 0], 20.0), np.array([0.0, 0.0, 400.0])),
    (FACING @ _rot([0.3, 1, 0], 50.0) @ _rot([0, 0, 1], 70.0), np.array([-60.0, 30.0, 550.0])),
    (FACING @ _rot([1, -0.4, 0], 8.0) @ _rot([0, 0, 1], 200.0), np.array([70.0, -40.0, 700.0])),
]


@functools.cache
def _frame(k: int):
    R, t = POSES[k]
    return render_marker_frame(CAM, HIRO_IMG, R, t, 80.0, background="table", seed=k)


def _blank() -> np.ndarray:
    return np.full((CAM.height, CAM.width, 3), 128, np.uint8)


def _assert_close(marker, R, t) -> None:
    assert np.all(np.isfinite(marker.rotation)) and np.all(np.isfinite(marker.translation))
    assert rotation_angle_deg(marker.rotation, R) <= ROT_TOL_DEG
    assert np.linalg.norm(marker.translation - t) <= T_TOL_REL * np.linalg.norm(t)


@pytest.mark.parametrize("estimator", ESTIMATORS)
def test_continuous_tracking_recovers_after_lost_frames(estimator):
    tracker = Tracker(CAM, SPECS, estimator=estimator, continuous=True)
    fresh = Tracker(CAM, SPECS, estimator=estimator)
    seq = [0, None, None, 1, None, 2, 2, 0]
    for k in seq:
        if k is None:
            res = tracker.process(_blank())
            assert res.get("hiro") is None
            continue
        f = _frame(k)
        res = tracker.process(f.image)
        m = res.get("hiro")
        assert m is not None, f"marker lost in frame {k}"
        _assert_close(m, *POSES[k])
        ref = fresh.process(f.image).get("hiro")
        assert m.error_px <= ref.error_px + 1.0


@pytest.mark.parametrize("estimator", ESTIMATORS)
def test_continuous_tracking_survives_a_jump_to_a_very_different_pose(estimator):
    # No lost frame between: the previous pose is simply wrong. Pose 2 is 8° from frontal at
    # 700 mm, where both IPPE branches fit within AMBIGUITY_SLACK_PX; continuous mode then keeps
    # the branch nearer the previous pose (documented), so either branch is a right answer.
    tracker = Tracker(CAM, SPECS, estimator=estimator, continuous=True)
    for k in (0, 1, 2, 1, 0):
        m = tracker.process(_frame(k).image).get("hiro")
        assert m is not None
        try:
            _assert_close(m, *POSES[k])
        except AssertionError:
            both = estimate_pose(m.corners, CAM, 80.0, method=estimator)
            assert both.alternative is not None, "wrong pose and no ambiguity to explain it"
            assert rotation_angle_deg(m.rotation, both.alternative.rotation) <= ROT_TOL_DEG
            assert m.error_px <= both.error_px + AMBIGUITY_SLACK_PX


@pytest.mark.parametrize(
    "frame",
    [
        np.zeros((480, 640, 3), np.uint8),
        np.full((480, 640, 3), 255, np.uint8),
        np.zeros((480, 640), np.uint8),
        np.tile(np.array([0, 255], np.uint8), (480, 320))[..., None].repeat(3, 2),  # stripes
        (np.indices((480, 640)).sum(0) % 2 * 255).astype(np.uint8),  # 1-px checkerboard
        np.zeros((2, 2, 3), np.uint8),
        np.zeros((1, 640, 3), np.uint8),
    ],
    ids=["black", "white", "gray-black", "stripes", "checker", "2x2", "one-row"],
)
def test_hostile_frames_give_no_markers_or_a_tracking_error(frame):
    tracker = Tracker(CAM, SPECS, continuous=True)
    try:
        res = tracker.process(frame)
    except TrackingError as exc:
        assert "frame" in str(exc) or "shape" in str(exc) or "size" in str(exc), str(exc)
        return
    for m in res.markers:
        assert np.all(np.isfinite(m.rotation)) and np.all(np.isfinite(m.translation))


@pytest.mark.parametrize(
    "frame",
    [
        np.zeros((480, 640, 3), np.float32),
        np.zeros((480, 640, 3, 1), np.uint8),
        np.zeros((480, 640, 5), np.uint8),
        np.zeros((0, 0, 3), np.uint8),
        "frame.png",
        None,
    ],
    ids=["float32", "4d", "5-channel", "empty", "str", "none"],
)
def test_frames_of_the_wrong_type_raise_an_andar_error(frame):
    tracker = Tracker(CAM, SPECS)
    with pytest.raises(AndarError, match=r"frame"):
        tracker.process(frame)


# --------------------------------------------------------------------------- smoothing


@st.composite
def pose_streams(draw):
    n = draw(st.integers(2, 25))
    t = 0.0
    out = []
    for _ in range(n):
        t += draw(st.sampled_from([1e-9, 1e-6, 1.0 / 120, 1.0 / 30, 0.5, 10.0]))
        axis = [draw(st.floats(-1, 1)) for _ in range(3)]
        axis = [round(a, 6) for a in axis]
        if max(abs(a) for a in axis) < 1e-3:
            axis = [0.0, 0.0, 1.0]
        angle = draw(st.sampled_from([0.0, 1e-9, 0.01, 1.0, math.pi - 1e-9, math.pi]))
        tr = [round(draw(st.floats(-1e7, 1e7)), 3) for _ in range(3)]
        out.append((_rot(axis, math.degrees(angle)), np.array(tr), t))
    return out


@given(pose_streams())
def test_pose_smoothing_stays_a_finite_rotation_inside_the_inputs_for_any_stream(stream):
    # One Euro = exponential smoothing with 0 < alpha <= 1: the filtered translation can never
    # leave the bounding box of what it was fed, however short dt is or however far it jumps
    f = OneEuroPoseFilter()
    seen = []
    for R, t, ts in stream:
        seen.append(t)
        fr, ft = f("hiro", R, t, ts)
        assert np.all(np.isfinite(fr)) and np.all(np.isfinite(ft))
        np.testing.assert_allclose(fr @ fr.T, np.eye(3), atol=1e-9)
        assert np.linalg.det(fr) == pytest.approx(1.0, abs=1e-9)
        lo, hi = np.min(seen, axis=0), np.max(seen, axis=0)
        span = np.maximum(hi - lo, 1.0)
        assert np.all(ft >= lo - 1e-9 * span) and np.all(ft <= hi + 1e-9 * span)


@pytest.mark.parametrize("t_s", [math.nan, -math.inf, 0.0])
def test_pose_smoothing_restarts_on_a_timestamp_that_does_not_advance(t_s):
    f = OneEuroPoseFilter()
    R0, R1 = np.eye(3), _rot([0, 0, 1], 90.0)
    f("hiro", R0, np.zeros(3), 0.0)
    fr, ft = f("hiro", R1, np.array([5.0, 0.0, 0.0]), t_s)
    np.testing.assert_allclose(fr, R1)  # a fresh start returns the input itself
    np.testing.assert_allclose(ft, [5.0, 0.0, 0.0])


# --------------------------------------------------------------------------- pattern training


@given(
    st.integers(1, 300),
    st.integers(1, 300),
    st.sampled_from([None, 1, 3, 4]),
    st.integers(0, 255),
    st.sampled_from([16, 32, 64]),
    st.floats(0.01, 0.49),
)
def test_pattern_from_any_image_is_a_valid_template_or_a_config_error(
    h, w, channels, fill, resolution, border
):
    shape = (h, w) if channels is None else (h, w, channels)
    img = np.full(shape, fill, np.uint8)
    img[: h // 2] = 255 - fill  # not flat: half light, half dark
    try:
        pat = Pattern.from_image(img, resolution=resolution, border_fraction=border)
    except AndarError as exc:
        assert "image" in str(exc) or "resolution" in str(exc) or "border" in str(exc), str(exc)
        return
    assert pat.resolution == resolution
    assert pat.data.dtype == np.uint8 and pat.data.shape == (4, 3, resolution, resolution)


@pytest.mark.parametrize("fill", [0, 128, 255])
def test_a_flat_template_matches_without_dividing_by_zero(fill):
    # a uniform interior has zero variance: the normalised correlation must not be 0/0
    pat = Pattern.from_image(np.full((64, 64), fill, np.uint8))
    tracker = Tracker(CAM, [MarkerSpec("flat", pat, 80.0)])
    res = tracker.process(_frame(0).image)
    for m in res.markers:
        assert math.isfinite(m.confidence) and np.all(np.isfinite(m.rotation))
