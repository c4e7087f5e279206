"""Android bridge hard cases: view angles at the ends of (0°, 180°), extreme preview aspects,
display rotations and mirroring, and NV21 round trips at the value extremes.

Contract: a finite camera whose projection reproduces the stated view angle, or a
ConfigError naming the value; display transforms are exact permutations of pixel centres.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.errors import AndarError, ConfigError
from android_bridge import frames
from android_bridge.intrinsics import DisplayTransform, camera_from_view_angles

sizes = st.tuples(
    st.integers(2, 8192).map(lambda v: v * 2), st.integers(1, 4096).map(lambda v: v * 2)
)
angles = st.one_of(
    st.floats(1e-6, 179.999999),
    st.sampled_from([1e-9, 1e-6, 0.01, 60.0, 90.0, 179.0, 179.9999, 179.99999999]),
)


@given(sizes, angles, st.one_of(st.none(), angles))
def test_camera_from_view_angles_is_finite_or_a_config_error(size, hfov, vfov):
    w, h = size
    try:
        cam = camera_from_view_angles(w, h, hfov, vfov)
    except ConfigError as exc:
        # the angle itself, or the focal length it implies (implausibly long or short)
        assert "deg" in str(exc) or "K" in str(exc) or "focal" in str(exc), str(exc)
        return
    assert np.all(np.isfinite(cam.K)) and cam.fx > 0 and cam.fy > 0
    assert cam.size == (w, h)
    # square pixels, and the full-width (or full-height) angle is the one reported
    assert cam.fx == pytest.approx(cam.fy, rel=1e-9)
    spans = [2 * math.degrees(math.atan((w / 2) / cam.fx))]
    spans.append(2 * math.degrees(math.atan((h / 2) / cam.fy)))
    assert any(s == pytest.approx(a, rel=1e-6, abs=1e-9) for s in spans for a in (hfov, vfov) if a)


@pytest.mark.parametrize("bad", [0.0, 180.0, -5.0, math.nan, math.inf, "wide", None])
def test_camera_from_view_angles_rejects_impossible_angles_naming_them(bad):
    with pytest.raises(ConfigError, match=r"hfov_deg"):
        camera_from_view_angles(640, 480, bad)


@given(
    st.integers(1, 64).map(lambda v: 2 * v),
    st.integers(1, 64).map(lambda v: 2 * v),
    st.sampled_from([0, 90, 180, 270]),
    st.booleans(),
)
def test_display_transform_permutes_pixel_centres_exactly(w, h, rotation, mirror):
    t = DisplayTransform(w, h, rotation, mirror)
    ys, xs = np.mgrid[0:h, 0:w]
    pts = np.stack([xs.ravel(), ys.ravel()], axis=1).astype(np.float64)
    shown = t.apply_points(pts)
    assert np.all(np.isfinite(shown))
    np.testing.assert_allclose(shown, np.round(shown), atol=1e-9)  # centres go to centres
    dw, dh = t.size
    assert shown[:, 0].min() == 0 and shown[:, 0].max() == dw - 1
    assert shown[:, 1].min() == 0 and shown[:, 1].max() == dh - 1
    assert len({tuple(p) for p in np.round(shown).astype(int)}) == w * h
    np.testing.assert_allclose(t.inverse_points(shown), pts, atol=1e-9)
    img = np.arange(w * h, dtype=np.int32).reshape(h, w)
    out = t.apply_image(img)
    sx, sy = np.round(shown).astype(int).T
    np.testing.assert_array_equal(out[sy, sx], img.ravel())


@pytest.mark.parametrize("rotation", [45, -90, 360, 90.5, "90", None])
def test_display_transform_rejects_rotations_that_are_not_quarter_turns(rotation):
    with pytest.raises(AndarError, match=r"rotation"):
        DisplayTransform(640, 480, rotation)


@given(st.sampled_from(["nv21", "nv12", "yv12", "i420"]), st.sampled_from([0, 16, 128, 235, 255]))
def test_yuv_conversion_of_extreme_values_stays_in_range(fmt, value):
    w, h = 16, 8
    buf = np.full(frames.frame_size(w, h, fmt), value, np.uint8)
    img = frames.parse(buf, w, h, fmt)
    bgr = img.bgr()
    gray = img.gray()
    assert bgr.dtype == np.uint8 and gray.dtype == np.uint8
    assert bgr.shape == (h, w, 3) and gray.shape == (h, w)
    np.testing.assert_array_equal(gray, value)  # grey is the Y plane itself


@given(st.integers(0, 2**32 - 1))
def test_bgr_to_nv21_and_back_stays_within_chroma_subsampling_error(seed):
    rng = np.random.default_rng(seed)
    # smooth colour (2x2 blocks), so subsampling loses nothing beyond rounding
    small = rng.integers(0, 256, (4, 8, 3), dtype=np.uint8)
    bgr = np.repeat(np.repeat(small, 2, axis=0), 2, axis=1)
    buf = frames.encode_bgr(bgr, "nv21")
    back = frames.parse(buf, 16, 8, "nv21").bgr()
    # BT.601 video range quantises Y to 220 and C to 225 levels, and clips out-of-gamut
    # colours: a few levels per channel, more where a channel saturates
    err = np.abs(back.astype(int) - bgr.astype(int))
    assert np.percentile(err, 95) <= 6 and err.max() <= 64
