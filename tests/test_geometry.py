"""geometry: GL matrices from poses, the projection invariant, AABBs and SSBBs."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.errors import ConfigError
from andar_py.geometry import (
    Aabb,
    Ssbb,
    gl_column_major,
    modelview_from_pose,
    pose_from_modelview,
    project_to_image,
    ssbb_approximate,
    ssbb_exact,
    window_from_clip,
)

FACING = np.diag([1.0, -1.0, -1.0])  # marker z toward the camera, marker y up = camera y down
SIZE = (640, 480)


@pytest.fixture(scope="module")
def cam() -> CameraParams:
    return CameraParams.load(data_path("camera_para.dat"))


def _rot(rvec: np.ndarray) -> np.ndarray:
    R, _ = cv2.Rodrigues(np.asarray(rvec, dtype=np.float64))
    return R


def _pose(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    R = _rot(rng.normal(0.0, 0.5, 3)) @ FACING
    t = np.array([rng.uniform(-80, 80), rng.uniform(-60, 60), rng.uniform(300, 900)])
    return R, t


def _marker_cube(size: float = 80.0) -> tuple[np.ndarray, np.ndarray]:
    """A cube standing on the marker (z from 0 up to size), 8 vertices, 12 triangles."""
    h = size / 2
    V = np.array([[x, y, z] for z in (0.0, size) for y in (-h, h) for x in (-h, h)])
    F = np.array(
        [
            [0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
            [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3],
        ]
    )  # fmt: skip
    return V, F


# --------------------------------------------------------------------------- matrices


def test_modelview_is_the_pose_with_y_and_z_rows_negated() -> None:
    R = _rot([0.1, 0.2, 0.3])
    t = np.array([1.0, 2.0, 3.0])
    M = modelview_from_pose(R, t)
    np.testing.assert_array_equal(M[0, :3], R[0])
    np.testing.assert_array_equal(M[1:3, :3], -R[1:3])
    np.testing.assert_array_equal(M[:3, 3], [1.0, -2.0, -3.0])
    np.testing.assert_array_equal(M[3], [0, 0, 0, 1])
    np.testing.assert_allclose(
        modelview_from_pose(R, t, scale=0.001)[:3, 3], [0.001, -0.002, -0.003]
    )
    R2, t2 = pose_from_modelview(M)
    np.testing.assert_array_equal(R2, R)
    np.testing.assert_array_equal(t2, t)


def test_gl_column_major_puts_translation_in_elements_12_to_14() -> None:
    M = modelview_from_pose(np.eye(3), [10.0, 20.0, 30.0])
    m = gl_column_major(M)
    assert m.dtype == np.float32 and m.shape == (16,)
    np.testing.assert_array_equal(m[12:15], [10.0, -20.0, -30.0])
    np.testing.assert_array_equal(m.reshape(4, 4).T, M.astype(np.float32))


def test_marker_in_front_of_the_camera_is_in_front_of_the_gl_eye() -> None:
    M = modelview_from_pose(FACING, [0.0, 0.0, 500.0])
    eye = M @ np.array([0.0, 0.0, 0.0, 1.0])
    assert eye[2] == pytest.approx(-500.0)  # GL looks down -z
    top = M @ np.array([0.0, 40.0, 0.0, 1.0])  # marker +y (up on paper) is GL eye +y
    assert top[1] > 0.0


@pytest.mark.parametrize("seed", range(5))
def test_projection_times_modelview_lands_on_the_pixels_k_r_t_gives(
    cam: CameraParams, seed: int
) -> None:
    rng = np.random.default_rng(seed)
    R, t = _pose(rng)
    X = np.column_stack(
        [rng.uniform(-40, 40, 20), rng.uniform(-40, 40, 20), rng.uniform(0, 40, 20)]
    )
    expected = cam.project_ideal(X @ R.T + t)  # K [R|t] X
    mv = modelview_from_pose(R, t)
    exact = project_to_image(cam.gl_projection(viewport_exact=True) @ mv, X, cam.size)
    np.testing.assert_allclose(exact, expected, atol=1e-9)
    # ARToolKit's own (w-1)/(h-1) matrix is off by at most half a pixel at the image border.
    art = project_to_image(cam.gl_projection() @ mv, X, cam.size)
    assert np.abs(art - expected).max() <= 0.5 + 1e-9


def test_window_y_is_flipped_to_image_rows() -> None:
    out = window_from_clip(np.array([[0.0, 1.0, 0.0, 1.0], [-1.0, -1.0, -1.0, 1.0]]), (100, 50))
    np.testing.assert_allclose(out, [[49.5, -0.5, 0.5], [-0.5, 49.5, 0.0]])


def test_window_from_clip_rejects_points_behind_the_eye() -> None:
    with pytest.raises(ConfigError, match=r"w=-1\.0 <= 0"):
        window_from_clip(np.array([[0.0, 0.0, 0.0, -1.0]]), (10, 10))


@pytest.mark.parametrize("bad", [np.eye(3), np.full((4, 4), np.nan)])
def test_matrices_are_validated(bad: np.ndarray) -> None:
    with pytest.raises(ConfigError, match="matrix"):
        gl_column_major(bad)


# --------------------------------------------------------------------------- boxes


def test_aabb_corners_and_from_points() -> None:
    box = Aabb.from_points([[1, 2, 3], [-1, 5, 0], [0, 0, 1]])
    np.testing.assert_array_equal(box.lo, [-1, 0, 0])
    np.testing.assert_array_equal(box.hi, [1, 5, 3])
    c = box.corners()
    assert c.shape == (8, 3)
    assert {tuple(p) for p in c} == {(x, y, z) for x in (-1, 1) for y in (0, 5) for z in (0, 3)}
    with pytest.raises(ConfigError, match="lo <= hi"):
        Aabb([1, 0, 0], [0, 1, 1])
    with pytest.raises(ConfigError, match="at least one point"):
        Aabb.from_points(np.zeros((0, 3)))


def test_ssbb_of_a_fully_visible_cube_is_its_projected_extent(cam: CameraParams) -> None:
    V, F = _marker_cube()
    R, t = _rot([0.3, -0.2, 0.1]) @ FACING, np.array([10.0, -20.0, 500.0])
    mv, P = modelview_from_pose(R, t), cam.gl_projection()
    px = project_to_image(P @ mv, V, SIZE)
    exact = ssbb_exact(V, F, mv, P, SIZE)
    approx = ssbb_approximate(Aabb.from_points(V), mv, P, SIZE)
    assert exact is not None and approx is not None
    ref = (px[:, 0].min(), px[:, 1].min(), px[:, 0].max(), px[:, 1].max())
    np.testing.assert_allclose((exact.x0, exact.y0, exact.x1, exact.y1), ref, atol=1e-9)
    np.testing.assert_allclose((approx.x0, approx.y0, approx.x1, approx.y1), ref, atol=1e-9)
    assert exact.width > 0 and exact.height > 0 and not exact.is_empty
    assert exact.area == pytest.approx(exact.width * exact.height)


def test_box_entirely_behind_the_camera_has_no_ssbb(cam: CameraParams) -> None:
    V, F = _marker_cube()
    mv = modelview_from_pose(FACING, [0.0, 0.0, -500.0])  # behind the camera
    P = cam.gl_projection()
    assert ssbb_approximate(Aabb.from_points(V), mv, P, SIZE) is None
    assert ssbb_exact(V, F, mv, P, SIZE) is None


def test_box_off_screen_has_no_ssbb(cam: CameraParams) -> None:
    V, F = _marker_cube()
    mv = modelview_from_pose(FACING, [3000.0, 0.0, 500.0])
    P = cam.gl_projection()
    assert ssbb_approximate(Aabb.from_points(V), mv, P, SIZE) is None
    assert ssbb_exact(V, F, mv, P, SIZE) is None


def test_camera_inside_the_box_sees_the_whole_screen(cam: CameraParams) -> None:
    box = Aabb([-500, -500, -500], [500, 500, 500])
    mv = modelview_from_pose(FACING, [0.0, 0.0, 100.0])
    s = ssbb_approximate(box, mv, cam.gl_projection(), SIZE)
    assert s == Ssbb(-0.5, -0.5, 639.5, 479.5)


def test_box_crossing_the_near_plane_gets_the_extent_of_its_visible_part(cam: CameraParams) -> None:
    # The cube's front face is 20 mm from the camera, its back 100 mm: the near plane (50 mm)
    # cuts it. A naive projection of the 8 corners would include points behind the near plane.
    V, F = _marker_cube(80.0)
    R = FACING
    t = np.array([60.0, 0.0, 100.0])  # cube z in marker (0..80) → camera z 100..20
    mv, P = modelview_from_pose(R, t), cam.gl_projection(50.0, 5000.0)
    approx = ssbb_approximate(Aabb.from_points(V), mv, P, SIZE)
    exact = ssbb_exact(V, F, mv, P, SIZE)
    assert approx is not None and exact is not None
    assert approx.contains(exact, tol=1e-6)
    # Dense samples of the cube's visible volume all fall inside both boxes (the visible part is
    # convex here, so the exact box equals the sampled extent up to the sampling density).
    rng = np.random.default_rng(0)
    pts = rng.uniform(V.min(axis=0), V.max(axis=0), size=(20000, 3))
    cam_z = (pts @ R.T + t)[:, 2]
    vis = pts[cam_z >= 50.0]
    px = project_to_image(P @ mv, vis, SIZE)
    px = px[(px[:, 0] >= -0.5) & (px[:, 0] <= 639.5) & (px[:, 1] >= -0.5) & (px[:, 1] <= 479.5)]
    sampled = Ssbb(px[:, 0].min(), px[:, 1].min(), px[:, 0].max(), px[:, 1].max())
    assert exact.contains(sampled, tol=1e-6)
    assert sampled.x0 - exact.x0 < 5.0 and exact.y1 - sampled.y1 < 5.0


def test_triangles_behind_the_near_plane_do_not_count(cam: CameraParams) -> None:
    # Two triangles: one visible, one wholly behind the camera.
    V = np.array(
        [[0, 0, 500], [20, 0, 500], [0, 20, 500], [0, 0, -100], [500, 0, -100], [0, 500, -100.0]]
    )
    F = np.array([[0, 1, 2], [3, 4, 5]])
    mv = modelview_from_pose(np.eye(3), np.zeros(3))
    P = cam.gl_projection()
    only_front = ssbb_exact(V, F[:1], mv, P, SIZE)
    assert ssbb_exact(V, F, mv, P, SIZE) == only_front


@st.composite
def _scene(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    lo = rng.uniform(-60, 0, 3)
    hi = lo + rng.uniform(1, 120, 3)
    V = rng.uniform(lo, hi, size=(12, 3))
    F = rng.integers(0, 12, size=(10, 3))
    R = _rot(rng.normal(0.0, 1.0, 3)) @ FACING
    # Distances from behind the camera, through the near plane, to far away.
    z = draw(st.floats(-150.0, 1500.0))
    t = np.array([draw(st.floats(-300, 300)), draw(st.floats(-300, 300)), z])
    return V, F, R, t


@given(_scene())
def test_approximate_ssbb_contains_exact_ssbb(scene: tuple[np.ndarray, ...]) -> None:
    V, F, R, t = scene
    cam = CameraParams.load(data_path("camera_para.dat"))
    mv, P = modelview_from_pose(R, t), cam.gl_projection()
    exact = ssbb_exact(V, F, mv, P, SIZE)
    approx = ssbb_approximate(Aabb.from_points(V), mv, P, SIZE)
    if exact is not None:
        assert approx is not None
        assert approx.contains(exact, tol=1e-6)
        for s in (exact, approx):
            assert -0.5 <= s.x0 <= s.x1 <= 639.5 and -0.5 <= s.y0 <= s.y1 <= 479.5
            assert all(math.isfinite(v) for v in (s.x0, s.y0, s.x1, s.y1))


def test_ssbb_helpers() -> None:
    s = Ssbb(-0.5, -0.5, 9.5, 4.5)
    assert s.pixel_bounds() == (0, 0, 9, 4)
    assert s.normalized((10, 5)) == (0.0, 0.0, 1.0, 1.0)
    assert Ssbb(1.0, 1.0, 1.0, 2.0).is_empty


def test_ssbb_exact_validates_faces(cam: CameraParams) -> None:
    V, _ = _marker_cube()
    mv, P = modelview_from_pose(FACING, [0, 0, 500.0]), cam.gl_projection()
    with pytest.raises(ConfigError, match="out of range"):
        ssbb_exact(V, np.array([[0, 1, 8]]), mv, P, SIZE)
    with pytest.raises(ConfigError, match=r"faces must be \(M, 3\) integers"):
        ssbb_exact(V, np.array([[0.0, 1.0, 2.0]]), mv, P, SIZE)
    with pytest.raises(ConfigError, match="size must be"):
        ssbb_exact(V, np.array([[0, 1, 2]]), mv, P, (0, 10))
    assert ssbb_exact(V, np.zeros((0, 3), dtype=int), mv, P, SIZE) is None


def test_non_numeric_or_non_finite_arguments_raise_config_errors() -> None:
    with pytest.raises(ConfigError, match=r"rotation must hold numbers"):
        modelview_from_pose("R", [0.0, 0.0, 400.0])
    for scale in ("a", float("nan"), float("inf")):
        with pytest.raises(ConfigError, match=r"scale must be a finite number"):
            modelview_from_pose(np.eye(3), [0.0, 0.0, 400.0], scale=scale)
    with pytest.raises(ConfigError, match=r"Aabb\.lo must hold numbers"):
        Aabb("lo", [1.0, 1.0, 1.0])
