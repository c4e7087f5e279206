"""The One Euro pose filter: less jitter at rest, little lag in motion, always a rotation."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from _support import pose_at, rotation_error_deg

from andar_py.bench.synth import default_camera, hiro_image, render_marker_frame
from andar_py.data import data_path
from andar_py.errors import ConfigError
from andar_py.geometry import modelview_from_pose
from andar_py.tracking import MarkerSpec, OneEuroPoseFilter, Pattern, Tracker


def _jittered(rng, rot, tr, deg=0.3, mm=0.5):
    rvec = rng.normal(0, np.radians(deg), 3)
    return cv2.Rodrigues(rvec)[0] @ rot, tr + rng.normal(0, mm, 3)


def test_filter_reduces_jitter_of_a_still_marker() -> None:
    rng = np.random.default_rng(0)
    rot, tr = pose_at(30, 20, 400)
    f = OneEuroPoseFilter()
    raw_err, out_err = [], []
    for k in range(90):
        r, t = _jittered(rng, rot, tr)
        fr, _ft = f("m", r, t, k / 30)
        if k > 30:
            raw_err.append(rotation_error_deg(r, rot))
            out_err.append(rotation_error_deg(fr, rot))
        np.testing.assert_allclose(fr @ fr.T, np.eye(3), atol=1e-12)
    assert np.mean(out_err) < 0.5 * np.mean(raw_err)


def test_filter_follows_a_moving_marker() -> None:
    f = OneEuroPoseFilter()
    rot, _ = pose_at(20, 0, 400)
    for k in range(60):
        tr = np.array([300.0 * k / 30, 0.0, 400.0])  # 300 mm/s
        _, ft = f("m", rot, tr, k / 30)
    assert np.linalg.norm(ft - tr) < 15.0  # under 50 ms of lag


def test_filter_rejects_bad_parameters() -> None:
    with pytest.raises(ConfigError, match="min_cutoff_hz must be"):
        OneEuroPoseFilter(min_cutoff_hz=0)
    with pytest.raises(ConfigError, match="beta_rotation must be"):
        OneEuroPoseFilter(beta_rotation=float("nan"))


def test_tracker_with_smoothing_reports_filtered_poses() -> None:
    cam = default_camera()
    specs = [MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")))]
    t = Tracker(cam, specs, smoothing=OneEuroPoseFilter())
    raw = Tracker(cam, specs)
    rot, tr = pose_at(25, 10, 400)
    frames = [
        render_marker_frame(cam, hiro_image(), rot, tr, noise_sigma=3, seed=k).image
        for k in range(3)
    ]
    for k, image in enumerate(frames):
        m = t.process(image, timestamp_s=k / 30).get("hiro")
        r = raw.process(image).get("hiro")
        assert m is not None and r is not None
        assert rotation_error_deg(m.rotation, rot) < 1.0
        # Corners and error_px are the frame's; the pose and its modelview are filtered.
        np.testing.assert_array_equal(m.corners, r.corners)
        assert m.error_px == r.error_px
        np.testing.assert_allclose(m.modelview, modelview_from_pose(m.rotation, m.translation))
        if k == 0:  # a marker's first pose passes through
            np.testing.assert_allclose(m.translation, r.translation)
        else:
            assert not np.allclose(m.translation, r.translation, rtol=0, atol=1e-9)
    t.reset()  # forgets the history: the next pose passes through again
    m = t.process(frames[2], timestamp_s=3 / 30).get("hiro")
    r = raw.process(frames[2]).get("hiro")
    assert m is not None and r is not None
    np.testing.assert_allclose(m.translation, r.translation)
