"""Android view angles → intrinsics; display rotation and mirroring kept consistent."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.errors import ConfigError
from andar_py.geometry import modelview_from_pose, project_to_image
from android_bridge.intrinsics import (
    ROTATIONS,
    DisplayTransform,
    camera_from_view_angles,
    display_orientation,
)

# Marker corners TL, TR, BR, BL (80 mm), marker frame x right, y up.
CORNERS_MM = np.array(
    [[-40.0, 40.0, 0.0], [40.0, 40.0, 0.0], [40.0, -40.0, 0.0], [-40.0, -40.0, 0.0]]
)
POSE_R = cv2.Rodrigues(np.array([0.35, -0.4, 0.2]))[0]
POSE_T = np.array([25.0, -30.0, 420.0])


V5_FACTORS = (
    *(0.1, -0.05, 0.002, -0.003, 0.01, 0.02, -0.01, 0.005),  # k1 k2 p1 p2 k3 k4 k5 k6
    *(0.001, -0.0005, -0.002, 0.0007),  # s1 s2 s3 s4 (thin prism)
    *(600.0, 612.0, 331.0, 236.5, 1.0),  # fx fy cx cy s
)


def _cameras() -> dict[str, CameraParams]:
    v1 = CameraParams.load(data_path("camera_para.dat"))
    K = [[600.0, 0.0, 331.0], [0.0, 612.0, 236.5], [0.0, 0.0, 1.0]]
    return {
        "artoolkit-v1": v1,
        "artoolkit-v1-resized-16:9": v1.resized(320, 180),  # non-identity calibration frame
        "opencv-tangential": CameraParams(640, 480, K, [0.12, -0.05, 0.002, -0.003, 0.01]),
        "artoolkit-v4": CameraParams.from_artoolkit(
            640, 480, K, 4, [0.1, -0.05, 0.002, -0.003, 600.0, 612.0, 331.0, 236.5, 1.0]
        ),
        "artoolkit-v5": CameraParams.from_artoolkit(
            640,
            480,
            K,
            5,
            V5_FACTORS,
        ),
        "artoolkit-v3": CameraParams.from_artoolkit(
            640, 480, K, 3, [330.0, 240.0, 1.0, 1.0, 80.0, 4.0]
        ),
    }


CAMERAS = _cameras()
CASES = [(r, m) for r in ROTATIONS for m in (False, True)]


def _observed(cam: CameraParams) -> np.ndarray:
    return cam.project(CORNERS_MM @ POSE_R.T + POSE_T)


# ------------------------------------------------------------------------------- view angles


def test_view_angles_of_a_4_3_preview_span_both_angles() -> None:
    h = 2 * math.degrees(math.atan(0.75 * math.tan(math.radians(30.0))))
    cam = camera_from_view_angles(640, 480, 60.0, h)
    assert cam.fx == pytest.approx(320.0 / math.tan(math.radians(30.0)))
    assert cam.fy == pytest.approx(cam.fx)
    assert (cam.cx, cam.cy) == (319.5, 239.5)


def test_a_16_9_preview_of_a_4_3_sensor_keeps_the_width_and_crops_the_height() -> None:
    hfov, vfov = 60.0, 2 * math.degrees(math.atan(0.75 * math.tan(math.radians(30.0))))
    cam = camera_from_view_angles(1280, 720, hfov, vfov)
    assert cam.fx == pytest.approx(640.0 / math.tan(math.radians(30.0)))
    assert cam.fy == pytest.approx(cam.fx)  # square pixels, not stretched
    preview_vfov = 2 * math.degrees(math.atan(360.0 / cam.fy))
    assert preview_vfov < vfov - 5.0
    stretched = CameraParams.from_fov(1280, 720, hfov, vfov)  # the classic mistake
    assert stretched.fy / cam.fy == pytest.approx(0.75)  # 25 % off in y


def test_a_preview_taller_than_the_sensor_keeps_the_height() -> None:
    hfov, vfov = 60.0, 2 * math.degrees(math.atan(0.75 * math.tan(math.radians(30.0))))
    cam = camera_from_view_angles(352, 288, hfov, vfov)  # CIF, 11:9 < 4:3
    assert cam.fy == pytest.approx(144.0 / math.tan(math.radians(vfov / 2)))
    assert cam.fx == pytest.approx(cam.fy)


def test_angles_size_decides_the_crop_and_supplies_a_missing_vertical_angle() -> None:
    cam = camera_from_view_angles(640, 640, 60.0, angles_size=(2048, 1536))
    t = math.tan(math.radians(30.0)) * 0.75
    assert cam.fy == pytest.approx(320.0 / t)  # 1:1 preview of a 4:3 sensor: full height
    only_h = camera_from_view_angles(640, 640, 60.0)
    assert only_h.fx == pytest.approx(320.0 / math.tan(math.radians(30.0)))


@pytest.mark.parametrize("bad", [0.0, 180.0, -5.0, float("nan"), "wide"])
def test_view_angles_out_of_range_raise_config_error(bad) -> None:
    with pytest.raises(
        ConfigError, match=r"hfov_deg must be (in \(0, 180\) degrees|a number of degrees), got"
    ):
        camera_from_view_angles(640, 480, bad)


# ------------------------------------------------------------------------ display transform


def test_display_orientation_follows_androids_recipe() -> None:
    assert display_orientation(90, 0, "back") == 90  # typical phone, portrait
    assert display_orientation(90, 90, "back") == 0  # landscape
    assert display_orientation(90, 270, "back") == 180
    assert display_orientation(270, 0, "front") == 90
    assert display_orientation(270, 90, "front") == 0
    t = DisplayTransform.for_camera(
        640, 480, sensor_orientation=270, display_rotation=0, facing="front"
    )
    assert (t.rotation, t.mirror, t.size, t.front_face) == (90, True, (480, 640), "cw")


@pytest.mark.parametrize(("rotation", "mirror"), CASES)
def test_transformed_image_puts_each_pixel_where_apply_points_says(rotation, mirror) -> None:
    t = DisplayTransform(8, 6, rotation, mirror)
    rng = np.random.default_rng(7)
    img = rng.integers(0, 256, (6, 8, 3), dtype=np.uint8)
    out = t.apply_image(img)
    assert out.shape[1::-1] == t.size
    ys, xs = np.mgrid[0:6, 0:8]
    pts = np.stack([xs.ravel(), ys.ravel()], axis=1).astype(float)
    dst = np.rint(t.apply_points(pts)).astype(int)
    np.testing.assert_array_equal(out[dst[:, 1], dst[:, 0]], img[ys.ravel(), xs.ravel()])
    np.testing.assert_allclose(t.inverse_points(t.apply_points(pts)), pts)


@pytest.mark.parametrize("cam_name", sorted(CAMERAS))
@pytest.mark.parametrize(("rotation", "mirror"), CASES)
def test_rotated_intrinsics_reproject_corners_onto_the_rotated_image(cam_name, rotation, mirror):
    cam = CAMERAS[cam_name]
    t = DisplayTransform(cam.width, cam.height, rotation, mirror)
    shown = t.apply_camera(cam)
    assert shown.size == t.size
    assert shown.fx > 0 and shown.fy > 0
    R2, t2 = t.apply_pose(POSE_R, POSE_T)
    assert np.linalg.det(R2) == pytest.approx(-1.0 if mirror else 1.0)
    got = shown.project(CORNERS_MM @ R2.T + t2)  # distortion included
    np.testing.assert_allclose(got, t.apply_points(_observed(cam)), atol=1e-9)


@pytest.mark.parametrize("cam_name", ["artoolkit-v1", "opencv-tangential"])
@pytest.mark.parametrize(("rotation", "mirror"), CASES)
def test_display_projection_maps_tracker_modelviews_onto_the_rotated_image(
    cam_name, rotation, mirror
) -> None:
    cam = CAMERAS[cam_name]
    t = DisplayTransform(cam.width, cam.height, rotation, mirror)
    mv = modelview_from_pose(POSE_R, POSE_T)  # the tracker's, in the camera's frame
    ideal = t.apply_points(cam.project_ideal(CORNERS_MM @ POSE_R.T + POSE_T))
    # GL's viewport convention, checked with the library's own window transform.
    P = t.gl_projection(cam, viewport_exact=True)
    np.testing.assert_allclose(project_to_image(P @ mv, CORNERS_MM, t.size), ideal, atol=1e-7)
    # ARToolKit's convention (NDC ±1 on the edge pixel centres).
    clip = np.c_[CORNERS_MM, np.ones(4)] @ (t.gl_projection(cam) @ mv).T
    ndc = clip[:, :2] / clip[:, 3:]
    w2, h2 = t.size
    pix = np.c_[(ndc[:, 0] + 1) / 2 * (w2 - 1), (1 - ndc[:, 1]) / 2 * (h2 - 1)]
    np.testing.assert_allclose(pix, ideal, atol=1e-7)
    # Route (b): rotated intrinsics with the rotated modelview give the same clip coordinates.
    P_b = t.apply_camera(cam).gl_projection(viewport_exact=True)
    np.testing.assert_allclose(P_b @ t.apply_modelview(mv), P @ mv, atol=1e-9)


@pytest.mark.parametrize(("rotation", "mirror"), CASES)
def test_clip_matrix_is_a_signed_permutation(rotation, mirror) -> None:
    cam = CAMERAS["artoolkit-v1"]
    C = DisplayTransform(cam.width, cam.height, rotation, mirror).clip_matrix(cam)
    assert set(np.unique(C)) <= {-1.0, 0.0, 1.0}
    assert np.linalg.det(C) == pytest.approx(-1.0 if mirror else 1.0)


def test_invalid_rotation_raises_config_error() -> None:
    with pytest.raises(ConfigError, match=r"rotation must be one of \(0, 90, 180, 270\).*got 45"):
        DisplayTransform(640, 480, 45)


def test_rotating_a_skewed_camera_by_90_degrees_is_refused() -> None:
    cam = CameraParams(640, 480, [[600.0, 2.0, 320.0], [0.0, 600.0, 240.0], [0, 0, 1]], [0] * 5)
    with pytest.raises(ConfigError, match=r"cannot rotate a camera with skew 2\.0 by 90 degrees"):
        DisplayTransform(640, 480, 90).apply_camera(cam)
    assert abs(DisplayTransform(640, 480, 180, True).apply_camera(cam).K[0, 1]) == pytest.approx(
        2.0
    )


def test_camera_of_another_size_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"camera is 640x480 but the transform is for 320x240"):
        DisplayTransform(320, 240, 90).apply_camera(CAMERAS["artoolkit-v1"])


@pytest.mark.parametrize("rotation", [90, 180, 270])
def test_tracking_the_rotated_image_with_rotated_intrinsics_gives_the_rotated_pose(rotation):
    from andar_py.bench.synth import default_camera, default_frame
    from andar_py.tracking import MarkerSpec, Pattern, Tracker

    cam, frame = default_camera(), default_frame()
    spec = MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), 80.0)
    t = DisplayTransform(cam.width, cam.height, rotation)
    seen = Tracker(t.apply_camera(cam), [spec]).process(t.apply_image(frame.image)).get("hiro")
    assert seen is not None
    # The corners are the camera image's corners moved by the pixel map (within 0.5 px) ...
    np.testing.assert_allclose(seen.corners, t.apply_points(frame.corners), atol=0.5)
    # ... and the pose is the true pose turned about the optical axis.
    R2, t2 = t.apply_pose(frame.rotation, frame.translation)
    np.testing.assert_allclose(seen.translation, t2, atol=0.02 * np.linalg.norm(t2))
    angle = np.degrees(np.arccos(np.clip((np.trace(seen.rotation @ R2.T) - 1) / 2, -1, 1)))
    assert angle < 2.0


def test_a_v3_camera_with_an_aspect_factor_rotates_by_180_but_not_by_90() -> None:
    K = [[600.0, 0.0, 331.0], [0.0, 612.0, 236.5], [0.0, 0.0, 1.0]]
    cam = CameraParams.from_artoolkit(640, 480, K, 3, [330.0, 240.0, 1.0, 1.02, 80.0, 4.0])
    t = DisplayTransform(640, 480, 180, True)
    R2, t2 = t.apply_pose(POSE_R, POSE_T)
    got = t.apply_camera(cam).project(CORNERS_MM @ R2.T + t2)
    np.testing.assert_allclose(got, t.apply_points(_observed(cam)), atol=1e-9)
    with pytest.raises(ConfigError, match=r"v3 camera with aspect factor ar=1\.02 by 90 degrees"):
        DisplayTransform(640, 480, 90).apply_camera(cam)


@pytest.mark.parametrize(
    ("points", "message"),
    [
        ([[1.0, 2.0, 3.0]], r"points must have shape \(N, 2\), got \(1, 3\)"),
        ([["a", "b"]], r"points must be \(N, 2\) numbers, got \[\['a', 'b'\]\]"),
    ],
)
def test_bad_points_raise_config_error_both_ways(points: object, message: str) -> None:
    t = DisplayTransform(640, 480, 90)
    with pytest.raises(ConfigError, match=message):
        t.apply_points(points)
    with pytest.raises(ConfigError, match=message):
        t.inverse_points(points)
