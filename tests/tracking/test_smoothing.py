"""The One Euro pose filter: less jitter at rest, little lag in motion, always a rotation."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from _support import pose_at, rotation_error_deg

from andar_py.data import data_path
from andar_py.errors import ConfigError
from andar_py.tracking import MarkerSpec, OneEuroPoseFilter, Pattern, Tracker
from andar_py.tracking.synth import default_camera, hiro_image, render_marker_frame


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
    t = Tracker(
        cam,
        [MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")))],
        smoothing=OneEuroPoseFilter(),
    )
    rot, tr = pose_at(25, 10, 400)
    for k in range(3):
        f = render_marker_frame(cam, hiro_image(), rot, tr, noise_sigma=3, seed=k)
        m = t.process(f.image, timestamp_s=k / 30).get("hiro")
        assert m is not None
        assert rotation_error_deg(m.rotation, rot) < 1.0
        assert np.all(np.isfinite(m.modelview))
    t.reset()
