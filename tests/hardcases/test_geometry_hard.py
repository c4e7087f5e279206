"""Geometry hard cases: screen-space bounding boxes at the near plane, behind the camera,
filling the screen and collapsing to a point.

Reference
---------
The near-clipped box is a convex polytope whose vertices lie on the box's 12 edges (the
corners in front of the near plane plus the edges' crossings of it), so the reference extent
is that of densely sampled edge points in front of the near plane (``z_eye <= -near``),
projected with the pinhole ``K`` directly (not through the GL matrices under test).

Tolerances
----------
- ``EDGE_SAMPLES`` points per edge: the sampled extent can fall short of the true one by the
  projected sample spacing, so ``ssbb`` must contain the reference within 1e-6 px and exceed
  it by at most one sample step's projection (bounded by ``_sample_tol``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from andar_py.camera import CameraParams
from andar_py.errors import ConfigError
from andar_py.geometry import (
    Aabb,
    Ssbb,
    modelview_from_pose,
    project_to_image,
    ssbb_approximate,
    ssbb_exact,
)

SIZE = (640, 480)
CAM = CameraParams.from_fov(*SIZE, 60.0)
NEAR, FAR = 50.0, 5000.0
PROJ = CAM.gl_projection(NEAR, FAR, viewport_exact=True)
EDGE_SAMPLES = 4001
CONTAIN_TOL_PX = 1e-6

# box triangles for ssbb_exact: two per face, corners indexed as Aabb.corners() (bit k = axis k)
_BOX_FACES = np.array(
    [
        (0, 2, 3), (0, 3, 1), (4, 5, 7), (4, 7, 6),  # z = lo, z = hi
        (0, 1, 5), (0, 5, 4), (2, 6, 7), (2, 7, 3),  # y = lo, y = hi
        (0, 4, 6), (0, 6, 2), (1, 3, 7), (1, 7, 5),  # x = lo, x = hi
    ],
    dtype=np.int64,
)  # fmt: skip
_BOX_EDGES = [(a, a | (1 << k)) for a in range(8) for k in range(3) if not a & (1 << k)]


def reals(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Floats in [lo, hi] rounded to 1e-9: no subnormals, whose squares would underflow."""
    return st.floats(lo, hi).map(lambda v: round(v, 9))


@st.composite
def rotations(draw):
    q = np.array([draw(reals(-1.0, 1.0)) for _ in range(4)])
    n = float(np.linalg.norm(q))
    assume(n > 0.1)
    w, x, y, z = q / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


boxes = st.tuples(reals(1.0, 400.0), reals(1.0, 400.0), reals(1.0, 400.0)).map(
    lambda e: Aabb(-np.array(e) / 2, np.array(e) / 2)
)


def _reference_extent(aabb: Aabb, R: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, float] | None:
    """Extent (x0, y0, x1, y1) of the near-clipped box by edge sampling, and the sample tol."""
    c = aabb.corners()
    s = np.linspace(0.0, 1.0, EDGE_SAMPLES)[:, None]
    pts = np.concatenate([c[a] + s * (c[b] - c[a]) for a, b in _BOX_EDGES])
    cam_pts = pts @ R.T + t  # camera frame, z forward
    front = cam_pts[cam_pts[:, 2] >= NEAR]
    if len(front) == 0:
        return None
    K = CAM.K
    u = K[0, 0] * front[:, 0] / front[:, 2] + K[0, 2]
    v = K[1, 1] * front[:, 1] / front[:, 2] + K[1, 2]
    ext = np.array([u.min(), v.min(), u.max(), v.max()])
    # one sample step on the longest edge, seen at the near plane
    step = float(np.max(aabb.extent)) / (EDGE_SAMPLES - 1)
    return ext, 2.0 * K[0, 0] * step / NEAR + 1e-6


def _clip_to_image(ext: np.ndarray) -> np.ndarray | None:
    w, h = SIZE
    out = np.array(
        [max(ext[0], -0.5), max(ext[1], -0.5), min(ext[2], w - 0.5), min(ext[3], h - 0.5)]
    )
    if out[0] > out[2] or out[1] > out[3]:
        return None
    return out


def _as_array(b: Ssbb) -> np.ndarray:
    return np.array([b.x0, b.y0, b.x1, b.y1])


def _check_ssbb(b: Ssbb) -> None:
    w, h = SIZE
    v = _as_array(b)
    assert np.all(np.isfinite(v))
    assert -0.5 <= b.x0 <= b.x1 <= w - 0.5 and -0.5 <= b.y0 <= b.y1 <= h - 0.5


@given(boxes, rotations(), reals(-1.0, 1.0), reals(-1.0, 1.0), reals(-0.45, 0.45))
def test_ssbb_of_a_box_crossing_the_near_plane_is_the_extent_of_its_visible_part(
    aabb, R, fx, fy, fz
):
    # place the box centre within half its size of the near plane, so it straddles it
    half = float(np.linalg.norm(aabb.extent)) / 2
    centre_cam = np.array([fx * 100.0, fy * 100.0, NEAR + fz * half * 2])
    t = centre_cam  # aabb is centred on the origin
    corners_z = (aabb.corners() @ R.T + t)[:, 2]
    assume(corners_z.min() < NEAR < corners_z.max())
    mv = modelview_from_pose(R, t)
    ref = _reference_extent(aabb, R, t)
    got = ssbb_approximate(aabb, mv, PROJ, SIZE)
    exact = ssbb_exact(aabb.corners(), _BOX_FACES, mv, PROJ, SIZE)
    want = None if ref is None else _clip_to_image(ref[0])
    if want is None:
        assert got is None and exact is None
        return
    assert got is not None and exact is not None
    for b in (got, exact):
        _check_ssbb(b)
        v = _as_array(b)
        tol = ref[1]
        assert np.all(v[:2] <= want[:2] + CONTAIN_TOL_PX) and np.all(v[2:] >= want[2:] - 1e-6)
        assert np.all(v[:2] >= want[:2] - tol) and np.all(v[2:] <= want[2:] + tol)


@given(boxes, rotations(), reals(-2000.0, 2000.0), reals(-2000.0, 2000.0))
def test_ssbb_of_a_box_entirely_behind_the_near_plane_is_none(aabb, R, x, y):
    half = float(np.linalg.norm(aabb.extent)) / 2
    for z in (NEAR - half - 1e-3, min(0.0, NEAR - half - 1.0), -half - 1.0, -1e6):
        t = np.array([x, y, z])
        mv = modelview_from_pose(R, t)
        assert ssbb_approximate(aabb, mv, PROJ, SIZE) is None
        assert ssbb_exact(aabb.corners(), _BOX_FACES, mv, PROJ, SIZE) is None


@given(rotations(), reals(-0.28, 0.28), reals(-0.28, 0.28), reals(-0.28, 0.28))
def test_ssbb_of_a_box_around_the_camera_covers_the_whole_screen(R, fx, fy, fz):
    size = 1000.0
    aabb = Aabb(np.full(3, -size / 2), np.full(3, size / 2))
    # |t| <= 0.49 size: the eye is inside the box's inscribed sphere, whatever R is
    t = np.array([fx, fy, fz]) * size
    mv = modelview_from_pose(R, t)
    full = np.array([-0.5, -0.5, SIZE[0] - 0.5, SIZE[1] - 0.5])
    for b in (
        ssbb_approximate(aabb, mv, PROJ, SIZE),
        ssbb_exact(aabb.corners(), _BOX_FACES, mv, PROJ, SIZE),
    ):
        assert b is not None
        _check_ssbb(b)
        np.testing.assert_allclose(_as_array(b), full, atol=1e-9)


@given(
    rotations(),
    reals(-1.0, 1.0),
    reals(-1.0, 1.0),
    reals(NEAR * 1.001, FAR),
    st.sampled_from([0.0, 1e-9, 1e-6]),
)
def test_ssbb_of_a_box_collapsing_to_a_point_is_finite_and_has_no_area(R, fx, fy, z, extent):
    aabb = Aabb(np.full(3, -extent / 2), np.full(3, extent / 2))
    t = np.array([fx * z * 0.5, fy * z * 0.4, z])
    mv = modelview_from_pose(R, t)
    b = ssbb_approximate(aabb, mv, PROJ, SIZE)
    centre = project_to_image(PROJ @ mv, np.zeros((1, 3)), SIZE)[0]
    w, h = SIZE
    inside = -0.5 <= centre[0] <= w - 0.5 and -0.5 <= centre[1] <= h - 0.5
    if not inside:
        assert b is None or b.area <= 1e-3
        return
    assert b is not None
    _check_ssbb(b)
    assert b.area <= 1e-3 and b.width <= 1e-3 and b.height <= 1e-3
    assert abs(b.x0 - centre[0]) <= 1e-3 and abs(b.y0 - centre[1]) <= 1e-3
    if extent == 0.0:
        assert b.is_empty


@given(reals(1e4, 1e12))
def test_ssbb_of_a_very_distant_box_stays_finite(z):
    aabb = Aabb(np.full(3, -40.0), np.full(3, 40.0))
    mv = modelview_from_pose(np.eye(3), np.array([0.0, 0.0, z]))
    b = ssbb_approximate(aabb, mv, CAM.gl_projection(NEAR, max(FAR, 2 * z)), SIZE)
    assert b is not None
    assert np.all(np.isfinite(_as_array(b)))
    assert b.width <= 80.0 * CAM.fx / z + 1.0


@pytest.mark.parametrize("dz", [0.0, 1e-9, 1e-6, 1e-3])
def test_ssbb_of_a_flat_box_on_the_near_plane_is_none_or_its_full_extent(dz):
    # Exactly on the plane rounding decides (GL's clipper is no different); a hair in front
    # the whole quad must be kept with its full width.
    aabb = Aabb(np.array([-10.0, -10.0, 0.0]), np.array([10.0, 10.0, 0.0]))
    mv = modelview_from_pose(np.eye(3), np.array([0.0, 0.0, NEAR + dz]))
    b = ssbb_approximate(aabb, mv, PROJ, SIZE)
    if dz == 0.0 and b is None:
        return
    assert b is not None
    _check_ssbb(b)
    assert b.width == pytest.approx(20.0 * CAM.fx / (NEAR + dz), rel=1e-6)


@pytest.mark.parametrize(
    "bad",
    [np.full((4, 4), np.nan), np.eye(3), np.full((4, 4), np.inf)],
    ids=["nan", "shape", "inf"],
)
def test_ssbb_rejects_non_finite_or_misshapen_matrices(bad):
    aabb = Aabb(np.full(3, -1.0), np.full(3, 1.0))
    with pytest.raises(ConfigError, match=r"modelview"):
        ssbb_approximate(aabb, bad, PROJ, SIZE)


def test_ssbb_exact_of_a_mesh_without_faces_is_none():
    mv = modelview_from_pose(np.eye(3), np.array([0.0, 0.0, 500.0]))
    assert ssbb_exact(np.zeros((3, 3)), np.zeros((0, 3), dtype=np.int64), mv, PROJ, SIZE) is None


@given(reals(0.0, 2 * math.pi), reals(NEAR * 1.5, 3000.0))
def test_exact_ssbb_lies_inside_the_approximate_one_at_any_angle(angle, z):
    c, s = math.cos(angle), math.sin(angle)
    R = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    aabb = Aabb(np.array([-60.0, -30.0, -10.0]), np.array([60.0, 30.0, 90.0]))
    mv = modelview_from_pose(R, np.array([0.0, 0.0, z]))
    a = ssbb_approximate(aabb, mv, PROJ, SIZE)
    e = ssbb_exact(aabb.corners(), _BOX_FACES, mv, PROJ, SIZE)
    assert (a is None) == (e is None)
    if a is not None:
        assert a.contains(e, tol=1e-6)
