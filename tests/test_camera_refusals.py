"""CameraParams refusals: duplicate keys, numpy-free messages, error fields, the point range."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from andar_py.camera import CameraParams, DistortionModel
from andar_py.data import data_path
from andar_py.errors import ConfigError, FormatError


def _art(fixtures_dir: Path, rel: str) -> Path:
    return fixtures_dir / "artoolkit" / rel


# --------------------------------------------------------------------------- refusals and messages


def test_camera_yaml_with_a_duplicate_key_is_refused_naming_both_lines(tmp_path: Path) -> None:
    # Last-wins would silently change the camera (a second K moved a pose 4x): refused instead.
    p = tmp_path / "dup.yaml"
    p.write_text(
        "width: 640\nheight: 480\n"
        "K: [[500, 0, 320], [0, 500, 240], [0, 0, 1]]\n"
        "K: [[2000, 0, 320], [0, 2000, 240], [0, 0, 1]]\n"
    )
    with pytest.raises(
        FormatError, match=r"dup\.yaml:4: duplicate key 'K' \(first given on line 3"
    ):
        CameraParams.load(p)


def test_opencv_storage_yaml_with_a_duplicate_key_is_refused(tmp_path: Path) -> None:
    p = tmp_path / "calib.yml"
    p.write_text(
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\nimage_width: 320\n"
        "camera_matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
        "  data: [500., 0., 320., 0., 500., 240., 0., 0., 1.]\n"
    )
    with pytest.raises(FormatError, match=r"calib\.yml:5: duplicate key 'image_width'"):
        CameraParams.load(p)


@pytest.mark.parametrize(
    ("build", "match"),
    [
        (lambda: CameraParams(np.int64(640), 480, np.eye(3), np.zeros(5)), None),
        (
            lambda: CameraParams(640, 480, np.diag([np.float64(-700.0), 1.0, 1.0]), np.zeros(5)),
            r"got -700\.0, 1\.0",
        ),
        (lambda: CameraParams(np.float64(0.5), 480, np.eye(3), np.zeros(5)), r"got 0\.5 x 480"),
        (
            lambda: CameraParams.from_fov(640, 480, np.float64(-700.0)),
            r"hfov_deg must be in \(0, 180\) degrees, got -700\.0",
        ),
        (
            lambda: CameraParams.from_fov(640, 480, 60.0).gl_projection(np.float64(-700.0)),
            r"near must be > 0 mm, got -700\.0",
        ),
        (
            lambda: CameraParams.from_fov(640, 480, 60.0).project([[0.0, 0.0, np.float64(-7.0)]]),
            r"has z=-7\.0",
        ),
        (
            lambda: CameraParams.from_artoolkit(
                640, 480, np.eye(3), 1, [np.float64(-700.0), 0.0, 1.0, np.float64(-2.0)]
            ),
            r"scale s must be >= 1e-06, got -2\.0",
        ),
    ],
)
def test_camera_messages_quote_numpy_values_as_plain_numbers(build, match) -> None:
    if match is None:  # valid: numpy integers are accepted as sizes
        assert build().width == 640
        return
    with pytest.raises((ConfigError, FormatError), match=match) as info:
        build()
    assert "np." not in str(info.value) and "array(" not in str(info.value)


def test_camera_errors_carry_the_key_and_value() -> None:
    with pytest.raises(ConfigError, match="near must be > 0 mm") as info:
        CameraParams.from_fov(640, 480, 60.0).gl_projection(-1.0)
    assert (info.value.key, info.value.value) == ("near", -1.0)
    with pytest.raises(ConfigError, match="must hold numbers") as info:
        CameraParams.from_fov(640, 480, 60.0).ideal_to_observed("x")
    assert info.value.key == "pts"


def test_camera_file_errors_name_the_file_in_their_path_field(tmp_path: Path) -> None:
    p = tmp_path / "cam.json"
    p.write_text('{"width": 640, "height": "480", "K": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}')
    with pytest.raises(FormatError, match=r"key 'height' must be an integer, got '480'") as info:
        CameraParams.load(p)
    assert info.value.path == str(p) and info.value.key == "height"


@pytest.mark.parametrize("bad", [None, 5, 1.5, ["camera_para.dat"], object()])
def test_load_refuses_what_is_not_a_path(bad: object) -> None:
    with pytest.raises(ConfigError, match=r"camera file must be a path"):
        CameraParams.load(bad)  # type: ignore[arg-type]


def test_load_takes_bytes_paths_and_refuses_nul_bytes(fixtures_dir: Path) -> None:
    path = _art(fixtures_dir, "andar/camera_para.dat")
    assert CameraParams.load(bytes(path)) == CameraParams.load(path)
    with pytest.raises(ConfigError, match=r"camera file .* holds a NUL byte"):
        CameraParams.load(str(path) + "\0.dat")


def _v5_camera() -> CameraParams:
    # k4 < 0 puts a pole of the rational model (1 + k4·l = 0) at l = 1 (normalised radius 1).
    f = [0.0] * 17
    f[5] = -1.0  # k4
    f[12:] = [500.0, 500.0, 320.0, 240.0, 1.0]  # fx, fy, cx, cy, s
    K = [[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]]
    return CameraParams(640, 480, K, np.zeros(5), DistortionModel.ARTOOLKIT_V5, tuple(f))


@pytest.mark.parametrize(
    "camera",
    [
        CameraParams.from_fov(640, 480, 60.0),
        CameraParams(640, 480, [[500, 0, 320], [0, 500, 240], [0, 0, 1]], [0.1, 0.01, 0, 0, 0]),
        CameraParams.load(data_path("camera_para.dat")),
    ],
    ids=["pinhole", "opencv", "artoolkit-v1"],
)
@pytest.mark.parametrize("point", [[1e300, -1e300], [1e8 + 1e3, 0.0], [0.0, -2e8]])
def test_both_distortion_directions_refuse_points_beyond_max_point_px(camera, point) -> None:
    for direction in (camera.ideal_to_observed, camera.observed_to_ideal):
        with pytest.raises(
            ConfigError, match=r"point 0 = \[.*\] lies beyond \+-1e\+08 px .*MAX_POINT_PX"
        ) as info:
            direction([point])
        assert info.value.key == "pts"


def test_distorting_at_a_pole_of_the_rational_model_is_refused_not_nan() -> None:
    cam = _v5_camera()
    assert np.all(np.isfinite(cam.ideal_to_observed([[320.0 + 250.0, 240.0]])))
    with pytest.raises(
        ConfigError, match=r"artoolkit-v5 lens model has no finite value at point 1"
    ):
        cam.ideal_to_observed([[320.0, 240.0], [820.0, 240.0]])  # l = 1 exactly: the pole


@pytest.mark.parametrize(("near", "far"), [(50.0, 1e308), (1e16, 1e17)])
def test_clip_planes_past_max_clip_mm_are_refused_instead_of_giving_an_infinite_matrix(near, far):
    cam = CameraParams.from_fov(640, 480, 60.0)
    with pytest.raises(
        ConfigError, match=r"must be at most 1e\+15 mm \(andar_py\.limits\.MAX_CLIP"
    ):
        cam.gl_projection(near, far)
    assert np.all(np.isfinite(cam.gl_projection(1e-6, 1e15)))


def test_viewport_exact_must_be_a_bool() -> None:
    with pytest.raises(ConfigError, match="viewport_exact must be True or False"):
        CameraParams.from_fov(640, 480, 60.0).gl_projection(viewport_exact=np.ones(2))
