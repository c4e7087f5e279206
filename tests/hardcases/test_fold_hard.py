"""Cube-map fold hard cases: SSBBs touching or crossing the image edge, covering it, or with
no area at all (a point, a line), on ordinary and extreme image sizes.

The fold must stay drawable: every face region a proper convex quad inside the image, the
projective ``q`` positive and finite, the front fan finite, and both direction maps finite
and invertible (the reflection map a rotation).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.camera import CameraParams
from andar_py.errors import ConfigError
from andar_py.render.fold import env_from_eye, fold_layout, reflect_env_from_eye

SIZES = [(640, 480), (854, 480), (160, 120), (64, 64), (1920, 1080), (2048, 64), (48, 2048)]


def reals(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi).map(lambda v: round(v, 6))


def _signed_area(q: np.ndarray) -> float:
    x, y = q[:, 0], q[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def check_layout(layout, size) -> None:
    w, h = size
    inner, side = layout.inner, layout.side
    for r in (inner, side):
        assert np.all(np.isfinite([r.cx, r.cy, r.hw, r.hh])) and r.hw > 0 and r.hh > 0
        x0, y0, x1, y1 = r.bounds
        assert -0.5 - 1e-9 <= x0 < x1 <= w - 0.5 + 1e-9
        assert -0.5 - 1e-9 <= y0 < y1 <= h - 0.5 + 1e-9
    # S inside M
    assert side.bounds[0] <= inner.bounds[0] and inner.bounds[2] <= side.bounds[2]
    assert side.bounds[1] <= inner.bounds[1] and inner.bounds[3] <= side.bounds[3]
    for face, quad in layout.face_regions.items():
        assert np.all(np.isfinite(quad)), face
        area = abs(_signed_area(quad))
        assert area > 1e-6, f"face {face} folds a zero-area region {quad.tolist()!r}"
    for face, rows in layout.vertices.items():
        assert rows.dtype == np.float32 and np.all(np.isfinite(rows)), face
        q = rows[:, 4]
        assert np.all(q > 0.0), f"face {face}: q <= 0 flips the texture ({q.tolist()!r})"
        # texture coordinates (s q, t q) / q land inside the image
        st_ = rows[:, 2:4] / q[:, None]
        assert np.all(st_ >= -1e-4) and np.all(st_ <= 1 + 1e-4), face
        assert np.all(np.abs(rows[:, :2]) <= 1 + 1e-5), face


def check_maps(layout, size) -> None:
    cam = CameraParams.from_fov(*size, 60.0)
    P = cam.gl_projection(viewport_exact=True)
    m = env_from_eye(P, layout.inner, size)
    assert np.all(np.isfinite(m)) and abs(np.linalg.det(m)) > 0.0
    assert np.linalg.cond(m) < 1e12
    r = reflect_env_from_eye(P, layout.inner, size)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-9)
    assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-9)


@st.composite
def edge_ssbbs(draw, size):
    """SSBBs with at least one side on, or past, the image edge."""
    w, h = size
    x0 = (
        draw(st.sampled_from([-0.5, -50.0, -1e6]))
        if draw(st.booleans())
        else draw(reals(-0.5, w - 0.5))
    )
    x1 = draw(st.sampled_from([w - 0.5, w + 50.0, 1e6])) if draw(st.booleans()) else None
    y0 = draw(st.sampled_from([-0.5, -3.0])) if draw(st.booleans()) else draw(reals(-0.5, h - 0.5))
    y1 = draw(st.sampled_from([h - 0.5, h + 3.0])) if draw(st.booleans()) else None
    x1 = x1 if x1 is not None else draw(reals(x0, max(x0, w - 0.5)))
    y1 = y1 if y1 is not None else draw(reals(y0, max(y0, h - 0.5)))
    return (x0, y0, x1, y1)


@given(st.sampled_from(SIZES).flatmap(lambda s: st.tuples(st.just(s), edge_ssbbs(s))))
def test_fold_of_an_ssbb_touching_or_crossing_the_image_edge_stays_drawable(args):
    size, ssbb = args
    for projective in (True, False):
        layout = fold_layout(ssbb, size, scale=1.15, projective=projective, front_triangles=16)
        check_layout(layout, size)
    check_maps(layout, size)


@pytest.mark.parametrize("size", SIZES)
def test_fold_of_an_ssbb_covering_the_whole_image_stays_drawable(size):
    w, h = size
    for ssbb in ((-0.5, -0.5, w - 0.5, h - 0.5), (-1e4, -1e4, 1e4, 1e4)):
        layout = fold_layout(ssbb, size, scale=2.0)
        check_layout(layout, size)
        check_maps(layout, size)


@given(
    st.sampled_from(SIZES),
    reals(-100.0, 3000.0),
    reals(-100.0, 3000.0),
    st.sampled_from(["point", "hline", "vline"]),
    st.sampled_from([1.0, 1.15, 4.0]),
)
def test_fold_of_a_zero_area_ssbb_stays_drawable(size, x, y, shape, scale):
    x1 = x + (200.0 if shape == "hline" else 0.0)
    y1 = y + (200.0 if shape == "vline" else 0.0)
    layout = fold_layout((x, y, x1, y1), size, scale=scale, front_triangles=4)
    check_layout(layout, size)
    check_maps(layout, size)


@pytest.mark.parametrize("size", [(2, 2), (3, 2), (8, 8), (16, 2)])
def test_fold_on_tiny_images_is_drawable_or_a_config_error(size):
    try:
        layout = fold_layout((0.0, 0.0, 1.0, 1.0), size)
    except ConfigError as exc:
        assert "size" in str(exc) or "ssbb" in str(exc)
        return
    check_layout(layout, size)


@pytest.mark.parametrize(
    "ssbb, scale",
    [
        ((np.nan, 0.0, 10.0, 10.0), 1.15),
        ((0.0, 0.0, np.inf, 10.0), 1.15),
        ((10.0, 0.0, 0.0, 10.0), 1.15),
        ((0.0, 10.0, 10.0, 0.0), 1.15),
        ((0.0, 0.0, 10.0, 10.0), 0.5),
        ((0.0, 0.0, 10.0, 10.0), np.nan),
    ],
)
def test_fold_rejects_inverted_or_non_finite_ssbbs_naming_them(ssbb, scale):
    with pytest.raises(ConfigError, match=r"ssbb"):
        fold_layout(ssbb, (640, 480), scale=scale)
