"""The Ropinski fold as numpy geometry: face table, rectangles, q coordinates, direction maps."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.camera import CameraParams
from andar_py.errors import ConfigError
from andar_py.render.fold import (
    direction_from_face,
    env_from_eye,
    face_ndc,
    fold_layout,
    fold_rect,
    reflect_env_from_eye,
)

SIZE = (640, 480)


@pytest.mark.parametrize("face", range(6))
def test_face_ndc_inverts_direction_from_face(face):
    s, t = np.meshgrid(np.linspace(0.05, 0.95, 5), np.linspace(0.1, 0.9, 4))
    d = direction_from_face(face, s.ravel(), t.ravel())
    ndc = face_ndc(face, d * 3.7)  # any positive scale: only the direction counts
    assert np.allclose(ndc[:, 0], 2 * s.ravel() - 1) and np.allclose(ndc[:, 1], 2 * t.ravel() - 1)
    # The face's major axis really is the largest component (GL picks the face by it).
    axis = np.argmax(np.abs(d), axis=1)
    assert np.all(axis == face // 2)


def test_gl_table_examples():
    # ES 2.0 Table 3.21: +X face has s_c = -r_z, t_c = -r_y.
    assert np.allclose(face_ndc(0, np.array([[1.0, 0.5, -0.25]])), [[0.25, -0.5]])
    # -Z face: s_c = -r_x, t_c = -r_y.
    assert np.allclose(face_ndc(5, np.array([[0.5, 0.25, -1.0]])), [[-0.5, -0.25]])


def test_fold_rect_scales_about_the_centre():
    r = fold_rect((300, 200, 340, 280), SIZE, 1.5)
    assert (r.cx, r.cy, r.hw, r.hh) == pytest.approx((320, 240, 30, 60))


def test_fold_rect_clamps_a_box_covering_the_whole_image():
    r = fold_rect((-0.5, -0.5, 639.5, 479.5), SIZE, 1.2)
    x0, y0, x1, y1 = r.bounds
    assert x0 > -0.5 and y0 > -0.5 and x1 < 639.5 and y1 < 479.5
    assert x1 - x0 > 600


def test_fold_rect_grows_a_point_to_the_minimum_size():
    r = fold_rect((100, 100, 100, 100), SIZE, 1.15)
    assert r.hw >= 2.0 and r.hh >= 2.0 and (r.cx, r.cy) == (100, 100)


def test_fold_rect_rejects_bad_input():
    with pytest.raises(ConfigError, match="ssbb must be finite"):
        fold_rect((10, 10, 5, 20), SIZE, 1.1)
    with pytest.raises(ConfigError, match="ssbb scale must be >= 1"):
        fold_rect((0, 0, 5, 5), SIZE, 0.5)


@given(
    x0=st.floats(-2000, 2000),
    y0=st.floats(-2000, 2000),
    w=st.floats(0, 4000),
    h=st.floats(0, 4000),
    scale=st.floats(1.0, 3.0),
)
def test_fold_layout_is_finite_and_inside_the_image_for_any_box(x0, y0, w, h, scale):
    lay = fold_layout((x0, y0, x0 + w, y0 + h), SIZE, scale=scale)
    for v in lay.vertices.values():
        assert np.all(np.isfinite(v))
        assert np.all(v[:, 4] > 0)  # q > 0: no sign flip in the divide
        uv = v[:, 2:4] / v[:, 4:5]
        assert np.all(uv >= 0.0) and np.all(uv <= 1.0)
        assert np.all(np.abs(v[:, :2]) <= 1.0 + 1e-6)
    x0_, y0_, x1_, y1_ = lay.inner.bounds
    assert -0.5 < x0_ < x1_ < 639.5 and -0.5 < y0_ < y1_ < 479.5


def _triangle_area(v):
    p = v[:, :2].astype(np.float64).reshape(-1, 3, 2)
    a = p[:, 1] - p[:, 0]
    b = p[:, 2] - p[:, 0]
    return 0.5 * np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])


@pytest.mark.parametrize("face", range(6))
def test_every_face_is_covered_exactly_once(face):
    lay = fold_layout((250, 180, 390, 300), SIZE, front_triangles=12)
    assert _triangle_area(lay.vertices[face]).sum() == pytest.approx(4.0)


def _homography_point(quad_ndc, quad_img, p):
    import cv2

    h = cv2.getPerspectiveTransform(quad_ndc.astype(np.float32), quad_img.astype(np.float32))
    q = h @ np.array([p[0], p[1], 1.0])
    return q[:2] / q[2]


def test_projective_coordinates_reproduce_the_homography_on_both_triangles():
    lay = fold_layout((250, 180, 390, 300), SIZE, projective=True)
    aff = fold_layout((250, 180, 390, 300), SIZE, projective=False)
    v = lay.vertices[0].astype(np.float64)
    va = aff.vertices[0].astype(np.float64)
    quad_ndc = v[[0, 1, 2, 5], :2]
    quad_tex = v[[0, 1, 2, 5], 2:4] / v[[0, 1, 2, 5], 4:5]
    errs_proj, errs_aff = [], []
    for tri in (v[0:3], v[3:6]):
        tri_a = va[0:3] if tri is v[0:3] else va[3:6]
        for bary in ((1 / 3, 1 / 3, 1 / 3), (0.6, 0.2, 0.2), (0.1, 0.45, 0.45)):
            b = np.asarray(bary)
            p = b @ tri[:, :2]
            want = _homography_point(quad_ndc, quad_tex, p)
            interp = b @ tri[:, 2:5]
            errs_proj.append(np.abs(interp[:2] / interp[2] - want).max())
            interp_a = b @ tri_a[:, 2:5]
            errs_aff.append(np.abs(interp_a[:2] / interp_a[2] - want).max())
    assert max(errs_proj) < 1e-5
    assert max(errs_aff) > 1e-3  # the paper's seam: affine triangles disagree with the quad


def _pixel_ray(cam, u, v):
    d = np.linalg.solve(cam.K, np.array([u, v, 1.0]))
    return np.array([d[0], -d[1], -d[2]])  # camera (y down, z forward) → eye


@pytest.mark.parametrize("principal", [(319.5, 239.5), (300.0, 260.0)])
def test_env_from_eye_sends_the_rays_through_s_to_the_back_face(principal):
    cam = CameraParams.from_fov(640, 480, 60.0)
    k = cam.K.copy()
    k[0, 2], k[1, 2] = principal
    cam = CameraParams(width=640, height=480, K=k, dist=np.zeros(5))
    p = cam.gl_projection(viewport_exact=True)
    lay = fold_layout((200, 150, 330, 260), SIZE)
    s = lay.inner
    m = env_from_eye(p, s, SIZE)
    for fx, fy in ((-1, 1), (1, 1), (1, -1), (0, 0), (0.3, -0.7)):
        u, v = s.cx + fx * s.hw, s.cy - fy * s.hh
        c = m @ _pixel_ray(cam, u, v)
        assert c[2] < 0
        assert c[:2] / -c[2] == pytest.approx((fx, fy), abs=1e-9)


def test_reflect_env_from_eye_is_a_rotation_aiming_minus_z_at_s():
    cam = CameraParams.from_fov(640, 480, 60.0)
    k = cam.K.copy()
    k[0, 2], k[1, 2] = 280.0, 200.0
    cam = CameraParams(width=640, height=480, K=k, dist=np.zeros(5))
    p = cam.gl_projection(viewport_exact=True)
    lay = fold_layout((400, 300, 500, 400), SIZE)
    r = reflect_env_from_eye(p, lay.inner, SIZE)
    assert np.allclose(r @ r.T, np.eye(3), atol=1e-12) and np.linalg.det(r) == pytest.approx(1.0)
    c = r @ _pixel_ray(cam, lay.inner.cx, lay.inner.cy)
    assert c / np.linalg.norm(c) == pytest.approx((0, 0, -1), abs=1e-9)


def test_front_triangles_must_be_a_multiple_of_four():
    with pytest.raises(ConfigError, match="front_triangles must be a multiple of 4"):
        fold_layout((0, 0, 10, 10), SIZE, front_triangles=6)
