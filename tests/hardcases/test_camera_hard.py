"""Camera hard cases: strong distortion at the image corners, extreme resizes, bad clip planes.

Tolerances
----------
- Distortion round trips: 1e-6 px. The Newton undistortion stops at 1e-9 px
  (``UNDISTORT_TOL_PX``); 1e-6 px leaves three orders of magnitude for the central-difference
  Jacobian and for float64 cancellation at coordinates of a few thousand pixels.
- Resize consistency: 1e-6 px relative to the image size (pure affine rescale of float64 values).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.errors import ConfigError
from andar_py.limits import MAX_POINT_PX

ROUND_TRIP_TOL_PX = 1e-6

BUNDLED = CameraParams.load(data_path("camera_para.dat"))


def _v1_camera(width: int, height: int, f: float, s: float, dx: float, dy: float) -> CameraParams:
    """A v1 camera whose distortion centre is offset by (dx, dy) px from the image centre."""
    fx = 1.1 * width
    K = np.array([[fx, 0.0, (width - 1) / 2.0], [0.0, fx, (height - 1) / 2.0], [0.0, 0.0, 1.0]])
    x0 = (width - 1) / 2.0 + dx
    y0 = (height - 1) / 2.0 + dy
    return CameraParams.from_artoolkit(width, height, K, 1, (x0, y0, f, s))


def _max_monotonic_f(cam_w: int, cam_h: int, s: float, dx: float, dy: float) -> float:
    """Largest v1 factor f for which r·(1 - f/1e8·s²r²) still increases out to every corner.

    d/dr [r (1 - a r²)] = 1 - 3 a r² > 0  ⇔  a < 1 / (3 r²), with a = f s² / 1e8 and r the
    (scaled) distance from the distortion centre to the farthest image corner.
    """
    x0 = (cam_w - 1) / 2.0 + dx
    y0 = (cam_h - 1) / 2.0 + dy
    r2 = max((cx - x0) ** 2 + (cy - y0) ** 2 for cx in (0, cam_w - 1) for cy in (0, cam_h - 1))
    return 1e8 / (3.0 * r2 * s * s)


def _max_invertible_f(cam_w: int, cam_h: int, s: float, dx: float, dy: float) -> float:
    """Largest v1 factor f for which every observed image corner has an ideal pre-image.

    With u = s·r, the observed radius u (1 - b u²), b = f / 1e8, peaks at u = 1/√(3b) with
    value (2/3)/√(3b); an observed corner at distance r_c is reached only while that peak
    exceeds r_c, i.e. b < 4 / (27 r_c²) (4 s²/9 of the monotonic limit). Beyond it the
    documented answer is the least-residual point.
    """
    return _max_monotonic_f(cam_w, cam_h, 1.0, dx, dy) * 4.0 / 9.0


def _image_corners_and_edges(w: int, h: int) -> np.ndarray:
    xs = [0.0, (w - 1) / 2.0, w - 1.0]
    ys = [0.0, (h - 1) / 2.0, h - 1.0]
    pts = [(x, y) for x in xs for y in ys]
    pts += [(-0.5, -0.5), (w - 0.5, h - 0.5), (-0.5, h - 0.5), (w - 0.5, -0.5)]
    return np.array(pts, dtype=np.float64)


strong_v1 = st.tuples(
    st.sampled_from([(640, 480), (320, 240), (1920, 1080), (176, 144)]),
    st.floats(0.05, 0.97),  # fraction of the largest factor that stays monotonic
    st.floats(0.8, 1.25),  # s
    st.floats(-20.0, 20.0),
    st.floats(-20.0, 20.0),
)


@given(strong_v1)
def test_v1_undistort_round_trip_converges_at_image_corners_with_strong_distortion(params):
    (w, h), frac, s, dx, dy = params
    f_mono = _max_monotonic_f(w, h, s, dx, dy)
    # observed image corners → ideal → observed, as strong as still invertible at the corners
    cam = _v1_camera(w, h, frac * _max_invertible_f(w, h, s, dx, dy), s, dx, dy)
    observed = _image_corners_and_edges(w, h)
    ideal = cam.observed_to_ideal(observed)
    assert np.all(np.isfinite(ideal))
    back = cam.ideal_to_observed(ideal)
    np.testing.assert_allclose(back, observed, atol=ROUND_TRIP_TOL_PX, rtol=0)
    # ideal image corners → observed → ideal, as strong as still monotonic at the corners
    cam = _v1_camera(w, h, frac * f_mono, s, dx, dy)
    obs2 = cam.ideal_to_observed(observed)
    np.testing.assert_allclose(
        cam.observed_to_ideal(obs2), observed, atol=ROUND_TRIP_TOL_PX, rtol=0
    )


@given(strong_v1)
def test_v1_distortion_is_monotonic_along_rays_to_the_image_corners(params):
    (w, h), frac, s, dx, dy = params
    f = frac * _max_monotonic_f(w, h, s, dx, dy)
    cam = _v1_camera(w, h, f, s, dx, dy)
    x0, y0 = cam.factors[0], cam.factors[1]
    for cx, cy in ((0, 0), (w - 1, 0), (w - 1, h - 1), (0, h - 1)):
        t = np.linspace(0.0, 1.0, 200)[:, None]
        ideal = np.array([x0, y0]) + t * np.array([cx - x0, cy - y0])
        obs = cam.ideal_to_observed(ideal)
        r_obs = np.hypot(obs[:, 0] - x0, obs[:, 1] - y0)
        assert np.all(np.diff(r_obs) > 0.0), "ideal→observed folds over inside the image"
        # the undistortion of the observed ray is monotonic too, and inverts it
        und = cam.observed_to_ideal(obs)
        r_und = np.hypot(und[:, 0] - x0, und[:, 1] - y0)
        assert np.all(np.diff(r_und) > 0.0)
        np.testing.assert_allclose(und, ideal, atol=ROUND_TRIP_TOL_PX, rtol=0)


@given(st.floats(1.0, 50.0))
def test_v1_undistort_beyond_the_fold_returns_a_finite_least_residual_point(overshoot):
    # Past the fold no ideal point maps to the observed one; the documented answer is the point
    # of least residual, finite, never worse than the start.
    cam = _v1_camera(640, 480, _max_monotonic_f(640, 480, 1.0, 0.0, 0.0) * 0.9, 1.0, 0.0, 0.0)
    far = np.array([[319.5 + 400.0 * overshoot, 239.5 + 300.0 * overshoot]])
    ideal = cam.observed_to_ideal(far)
    assert np.all(np.isfinite(ideal))
    start_res = np.linalg.norm(cam.ideal_to_observed(far) - far)
    res = np.linalg.norm(cam.ideal_to_observed(ideal) - far)
    assert res <= start_res + 1e-9


@given(st.integers(0, 3), st.floats(-0.5, 0.5))
def test_bundled_camera_round_trips_at_the_corners(corner, sub):
    w, h = BUNDLED.size
    pt = np.array([[(0, w - 1, w - 1, 0)[corner] + sub, (0, 0, h - 1, h - 1)[corner] + sub]])
    back = BUNDLED.ideal_to_observed(BUNDLED.observed_to_ideal(pt))
    np.testing.assert_allclose(back, pt, atol=ROUND_TRIP_TOL_PX, rtol=0)


extreme_sizes = st.tuples(st.integers(2, 65536), st.integers(2, 65536)).filter(
    lambda wh: max(wh) / min(wh) >= 8.0 or max(wh) >= 16384 or min(wh) <= 4
)


@given(extreme_sizes)
def test_resize_to_extreme_aspects_stays_finite_and_consistent(size):
    w, h = size
    for base in (BUNDLED, CameraParams.from_fov(640, 480, 60.0)):
        cam = base.resized(w, h)
        assert cam.size == (w, h)
        assert np.all(np.isfinite(cam.K)) and cam.fx > 0 and cam.fy > 0
        sx, sy = w / base.width, h / base.height
        # the principal point moves with the image: x' = sx (x + 0.5) - 0.5
        assert math.isclose(cam.cx, sx * (base.cx + 0.5) - 0.5, rel_tol=1e-12, abs_tol=1e-9)
        assert math.isclose(cam.cy, sy * (base.cy + 0.5) - 0.5, rel_tol=1e-12, abs_tol=1e-9)
        # projections agree with the old camera's mapped through the same rescale
        X = np.array([[0.0, 0.0, 500.0], [40.0, -30.0, 400.0], [-60.0, 45.0, 700.0]])
        old = base.project(X)
        new = cam.project(X)
        assert np.all(np.isfinite(new))
        expect = np.stack([sx * (old[:, 0] + 0.5) - 0.5, sy * (old[:, 1] + 0.5) - 0.5], axis=1)
        tol = 1e-6 * max(w, h)
        np.testing.assert_allclose(new, expect, atol=tol, rtol=0)
        P = cam.gl_projection()
        assert np.all(np.isfinite(P))


@given(extreme_sizes)
def test_artoolkit_resize_to_extreme_aspects_stays_finite(size):
    cam = BUNDLED.artoolkit_resized(*size)
    assert np.all(np.isfinite(cam.K)) and cam.fx > 0 and cam.fy > 0
    assert all(math.isfinite(v) for v in cam.factors)
    pts = _image_corners_and_edges(*size)
    assert np.all(np.isfinite(cam.observed_to_ideal(pts)))


@pytest.mark.parametrize("size", [(1, 480), (640, 0), (65537, 2), (-4, 4), (2.5, 4)])
def test_resize_to_an_impossible_size_is_a_config_error(size):
    with pytest.raises(ConfigError, match=r"image size"):
        BUNDLED.resized(*size)


@given(
    st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False),
    st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False),
)
def test_projection_with_near_not_positive_or_far_not_beyond_near_is_a_config_error(near, far):
    assume(near <= 0.0 or far <= near)
    with pytest.raises(ConfigError, match=r"gl_projection: (near|far)"):
        BUNDLED.gl_projection(near, far)


@pytest.mark.parametrize(
    "near, far",
    [
        (0.0, 100.0),
        (-1.0, 100.0),
        (100.0, 100.0),
        (100.0, 99.999),
        (math.nan, 100.0),
        (1.0, math.inf),
        (-math.inf, 1.0),
        ("near", 100.0),
        (None, 100.0),
    ],
)
def test_projection_rejects_degenerate_clip_planes_naming_the_value(near, far):
    with pytest.raises(ConfigError, match=r"gl_projection: (near|far) .*" + "|" + r"must be"):
        BUNDLED.gl_projection(near, far)


@given(st.floats(1e-6, 1e3), st.floats(1.0001, 1e9))
def test_projection_with_extreme_but_valid_clip_planes_is_finite_and_maps_them_to_ndc_bounds(
    near, ratio
):
    far = near * ratio
    assume(math.isfinite(far))
    P = BUNDLED.gl_projection(near, far)
    assert np.all(np.isfinite(P))
    for z, ndc in ((-near, -1.0), (-far, 1.0)):
        clip = P @ np.array([0.0, 0.0, z, 1.0])
        # depth precision: the relative error of (f+n)/(n-f) grows like f/n · eps
        tol = 1e-9 + 4 * np.finfo(float).eps * ratio
        assert abs(clip[2] / clip[3] - ndc) <= tol


@given(
    st.sampled_from(["bundled", "fov"]),
    extreme_sizes | st.sampled_from([(640, 480), (320, 240), (1920, 1080)]),
    st.sampled_from([".yaml", ".json", ".dat"]),
)
def test_save_and_load_round_trip_the_mapping_at_extreme_sizes(kind, size, suffix):
    import tempfile
    from pathlib import Path

    base = BUNDLED if kind == "bundled" else CameraParams.from_fov(640, 480, 60.0)
    cam = base.resized(*size)
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / f"cam{suffix}"
        try:
            cam.save(p)
        except ConfigError as exc:
            # a v1 model resized to another aspect cannot be written as a .dat exactly
            assert suffix == ".dat" and "cannot" in str(exc), str(exc)
            return
        back = CameraParams.load(p)
    assert back.size == cam.size
    pts = _image_corners_and_edges(*size)
    if suffix in (".yaml", ".json"):
        # the text forms keep the native model: the mapping is reproduced exactly
        np.testing.assert_allclose(back.K, cam.K, rtol=1e-15, atol=0)
        np.testing.assert_allclose(
            back.ideal_to_observed(pts), cam.ideal_to_observed(pts), atol=1e-9
        )
    else:
        # .dat (v1 for v1 models, else v4): the pinhole part is exact
        np.testing.assert_allclose(back.K, cam.K, rtol=1e-12)
        assert np.all(np.isfinite(back.ideal_to_observed(pts)))


# ------------------------------------------------------------- the representable range of points

_FACTOR = st.floats(-1e9, 1e9)
_SCALE = st.floats(1e-6, 1e9)
_FOCAL = st.floats(1e-3, 1e9)
_COORD = st.floats(-MAX_POINT_PX, MAX_POINT_PX)


def _factors(version: int, draw) -> tuple[float, ...]:
    if version == 1:
        return (draw(_FACTOR), draw(_FACTOR), draw(_FACTOR), draw(_SCALE))
    if version == 2:
        return (draw(_FACTOR), draw(_FACTOR), draw(_SCALE), draw(_FACTOR), draw(_FACTOR))
    if version == 3:
        return (
            draw(_FACTOR),
            draw(_FACTOR),
            draw(_SCALE),
            draw(_SCALE),
            draw(_FACTOR),
            draw(_FACTOR),
        )
    ks = tuple(draw(_FACTOR) for _ in range(4))
    return (*ks, draw(_FOCAL), draw(_FOCAL), draw(_FACTOR), draw(_FACTOR), draw(_SCALE))


@given(st.integers(1, 4), st.data(), st.tuples(_COORD, _COORD))
def test_polynomial_lens_models_stay_finite_everywhere_below_max_point_px(version, data, point):
    # The claim behind andar_py.limits.MAX_POINT_PX: with factors anywhere in the plausible
    # range, the polynomial models (v1-v4) cannot overflow for a point inside it.
    f = _factors(version, data.draw)
    cam = CameraParams(
        640, 480, np.eye(3) * [[1e3], [1e3], [1]], np.zeros(5), f"artoolkit-v{version}", f
    )
    out = cam.ideal_to_observed([point])
    assert np.all(np.isfinite(out))


@given(st.tuples(_COORD, _COORD), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5))
def test_opencv_model_stays_finite_everywhere_below_max_point_px(point, k1, k3):
    cam = CameraParams(640, 480, [[1e-3, 1e9, 0], [0, 1e-3, 0], [0, 0, 1]], [k1, 1e9, 1, 1, k3])
    assert np.all(np.isfinite(cam.ideal_to_observed([point])))
    assert np.all(np.isfinite(cam.observed_to_ideal([point])))


@given(st.floats(MAX_POINT_PX, 1e308, exclude_min=True), st.booleans())
def test_points_past_max_point_px_are_refused_by_both_directions_alike(coord, negative):
    p = [[-coord if negative else coord, 0.0]]
    messages = []
    for direction in (BUNDLED.ideal_to_observed, BUNDLED.observed_to_ideal):
        with pytest.raises(ConfigError, match=r"lies beyond \+-1e\+08 px") as info:
            direction(p)
        messages.append(str(info.value).split(":", 1)[1])
    assert messages[0] == messages[1]  # the same words, only the function's name differs
