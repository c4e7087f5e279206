"""CameraParams: ARToolKit camera_para.dat (v1-v5), OpenCV YAML/JSON, distortion, resize, GL."""

from __future__ import annotations

import dataclasses
import json
import math
import struct
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py.camera import (
    DAT_SIZES,
    FAR_MM,
    NEAR_MM,
    CameraParams,
    DistortionModel,
)
from andar_py.data import data_path
from andar_py.errors import ConfigError, FormatError

# Values from reference/artoolkit.md §2b (and the files' own bytes for the v4 ones).
CLASSIC_MAT = [[700.95147, 0.0, 316.5], [0.0, 726.094182, 241.5], [0.0, 0.0, 1.0]]
CLASSIC_DIST = [318.5, 263.5, 26.2, 1.0127565]


def _art(fixtures_dir: Path, rel: str) -> Path:
    return fixtures_dir / "artoolkit" / rel


def _grid(w: int, h: int, n: int = 9, margin: float = 0.0) -> np.ndarray:
    gx = np.linspace(-margin * w, (1 + margin) * w - 1, n)
    gy = np.linspace(-margin * h, (1 + margin) * h - 1, n)
    X, Y = np.meshgrid(gx, gy)
    return np.stack([X.ravel(), Y.ravel()], axis=1)


@pytest.fixture
def classic(fixtures_dir: Path) -> CameraParams:
    return CameraParams.load(_art(fixtures_dir, "andar/camera_para.dat"))


@pytest.fixture
def v4cam(fixtures_dir: Path) -> CameraParams:
    return CameraParams.load(_art(fixtures_dir, "nyartoolkit/camera_para4.dat"))


# --------------------------------------------------------------------------- fixture files


@pytest.mark.parametrize("rel", ["andar/camera_para.dat", "nyartoolkit/camera_para.dat"])
def test_classic_v1_file_loads_with_reference_values(fixtures_dir: Path, rel: str) -> None:
    cam = CameraParams.load(_art(fixtures_dir, rel))
    assert cam.size == (640, 480)
    assert cam.model is DistortionModel.ARTOOLKIT_V1
    np.testing.assert_allclose(cam.K, CLASSIC_MAT, rtol=1e-8)
    np.testing.assert_allclose(cam.factors, CLASSIC_DIST, rtol=1e-7)
    assert cam.source is not None and rel.split("/")[-1] in cam.source


def test_bundled_camera_is_andars_classic_file(fixtures_dir: Path) -> None:
    assert CameraParams.load(data_path("camera_para.dat")) == CameraParams.load(
        _art(fixtures_dir, "andar/camera_para.dat")
    )


def test_v4_640x480_file_loads_with_reference_values(v4cam: CameraParams) -> None:
    assert v4cam.size == (640, 480)
    assert v4cam.model is DistortionModel.ARTOOLKIT_V4
    assert v4cam.fx == pytest.approx(540.93, abs=0.01)  # reference §2b: "fx 540.93"
    assert len(v4cam.factors) == 9
    *_, fx, fy, cx, cy, s = v4cam.factors
    # The distortion's own fx, fy are K's scaled by s (fx_d = s·fx), cx, cy are K's.
    assert fx / s == pytest.approx(v4cam.fx, rel=1e-6)
    assert fy / s == pytest.approx(v4cam.fy, rel=1e-6)
    assert (cx, cy) == pytest.approx((v4cam.cx, v4cam.cy), abs=1e-4)
    assert 0.0 < s < 1.0


@pytest.mark.parametrize("rel", ["nyartoolkit/camera_para5.dat", "artoolkitx/camera_para.dat"])
def test_v4_1280x1024_files_load_identically(fixtures_dir: Path, rel: str) -> None:
    cam = CameraParams.load(_art(fixtures_dir, rel))
    assert cam.size == (1280, 1024)
    assert cam.model is DistortionModel.ARTOOLKIT_V4
    assert cam.fx == pytest.approx(1356.59, abs=0.01)
    assert cam.fy == pytest.approx(1360.58, abs=0.01)
    other = CameraParams.load(_art(fixtures_dir, "nyartoolkit/camera_para5.dat"))
    assert cam == other


# --------------------------------------------------------------------------- .dat round trips


@pytest.mark.parametrize(
    "rel",
    [
        "andar/camera_para.dat",
        "nyartoolkit/camera_para4.dat",
        "nyartoolkit/camera_para5.dat",
        "artoolkitx/camera_para.dat",
    ],
)
def test_dat_round_trip_is_byte_identical(fixtures_dir: Path, tmp_path: Path, rel: str) -> None:
    src = _art(fixtures_dir, rel)
    cam = CameraParams.load(src)
    out = cam.save(tmp_path / "out.dat")
    assert out.read_bytes() == src.read_bytes()
    assert CameraParams.load(out) == cam


def _dat(version: int, factors: list[float], w: int = 640, h: int = 480) -> bytes:
    mat = [500.0, 0.0, 320.0, 0.0, 0.0, 510.0, 240.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    return struct.pack(">ii12d", w, h, *mat) + struct.pack(f">{len(factors)}d", *factors)


V2_FACTORS = [320.0, 240.0, 1.0, 20.0, 5.0]
V3_FACTORS = [320.0, 240.0, 1.0, 1.01, 20.0, 5.0]
V5_FACTORS = [0.05, -0.1, 0.001, -0.0005, 0.02, 0.01, -0.02, 0.005]
V5_FACTORS += [0.001, 0.0, -0.001, 0.0, 495.0, 505.0, 320.0, 240.0, 0.99]


@pytest.mark.parametrize(
    ("version", "factors"), [(2, V2_FACTORS), (3, V3_FACTORS), (5, V5_FACTORS)]
)
def test_v2_v3_v5_files_are_told_apart_by_length(
    tmp_path: Path, version: int, factors: list[float]
) -> None:
    data = _dat(version, factors)
    assert len(data) == DAT_SIZES[version][0]
    p = tmp_path / "cam.dat"
    p.write_bytes(data)
    cam = CameraParams.load(p)
    assert cam.model.artoolkit_version == version
    assert cam.factors == tuple(factors)
    pts = _grid(640, 480)
    np.testing.assert_allclose(cam.ideal_to_observed(cam.observed_to_ideal(pts)), pts, atol=1e-7)


def test_v2_model_matches_reference_formula() -> None:
    cam = CameraParams.from_dat_bytes(_dat(2, V2_FACTORS))
    ix, iy = 600.0, 50.0
    x0, y0, s, f1, f2 = V2_FACTORS
    x, y = (ix - x0) * s, (iy - y0) * s
    l = x * x + y * y
    d = 1 - f1 / 1e8 * l - f2 / 1e13 * l * l
    np.testing.assert_allclose(cam.ideal_to_observed([[ix, iy]]), [[x * d + x0, y * d + y0]])


def test_opencv_camera_writes_exact_v4(tmp_path: Path) -> None:
    K = [[500.0, 0.0, 319.5], [0.0, 505.0, 239.5], [0.0, 0.0, 1.0]]
    cam = CameraParams(640, 480, K, [0.1, -0.05, 0.001, 0.002, 0.0])
    back = CameraParams.load(cam.save(tmp_path / "c.dat"))
    assert back.model is DistortionModel.ARTOOLKIT_V4
    pts = _grid(640, 480)
    np.testing.assert_allclose(back.ideal_to_observed(pts), cam.ideal_to_observed(pts), atol=1e-9)


def test_opencv_camera_with_k3_cannot_be_written_as_v4(tmp_path: Path) -> None:
    cam = CameraParams(640, 480, np.diag([500.0, 500.0, 1.0]), [0.1, 0, 0, 0, 0.3])
    with pytest.raises(ConfigError, match=r"k3=0\.3"):
        cam.save(tmp_path / "c.dat")


def test_v4_camera_written_as_v1_approximates_its_distortion(
    v4cam: CameraParams, tmp_path: Path
) -> None:
    v1 = CameraParams.load(v4cam.save(tmp_path / "c.dat", version=1))
    assert v1.model is DistortionModel.ARTOOLKIT_V1
    pts = _grid(640, 480)
    err = np.abs(v1.ideal_to_observed(pts) - v4cam.ideal_to_observed(pts)).max()
    # Radial-only v1 cannot express v4's tangential terms and k2: a few pixels at the corners
    # (4.4 px measured) against ~9 px of total displacement.
    assert err < 6.0


def test_unsupported_dat_version_is_rejected(classic: CameraParams, tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="version 1 or 4"):
        classic.save(tmp_path / "c.dat", version=5)


# --------------------------------------------------------------------------- YAML / JSON


@pytest.mark.parametrize("suffix", [".yaml", ".yml", ".json"])
@pytest.mark.parametrize("rel", ["andar/camera_para.dat", "nyartoolkit/camera_para4.dat"])
def test_text_round_trip_keeps_the_native_model(
    fixtures_dir: Path, tmp_path: Path, rel: str, suffix: str
) -> None:
    cam = CameraParams.load(_art(fixtures_dir, rel))
    back = CameraParams.load(cam.save(tmp_path / f"cam{suffix}"))
    assert back == cam


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_text_round_trip_of_opencv_camera(tmp_path: Path, suffix: str) -> None:
    cam = CameraParams(
        1280,
        720,
        [[900.0, 0.0, 640.2], [0, 905.5, 360.1], [0, 0, 1]],
        [0.1, -0.2, 0.001, -0.002, 0.05],
    )
    p = cam.save(tmp_path / f"cam{suffix}")
    back = CameraParams.load(p)
    assert back == cam
    text = p.read_text()
    assert "artoolkit" not in text
    if suffix == ".json":
        assert set(json.loads(text)) == {"width", "height", "K", "dist"}


def test_resized_v1_camera_round_trips_through_yaml(classic: CameraParams, tmp_path: Path) -> None:
    cam = classic.resized(240, 160)  # aspect change: v1 factors kept with an affine frame
    assert cam.frame != (1.0, 0.0, 1.0, 0.0)
    assert CameraParams.load(cam.save(tmp_path / "c.yaml")) == cam


def test_opencv_filestorage_yaml_is_read(tmp_path: Path) -> None:
    p = tmp_path / "calib.yml"
    p.write_text(
        "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
        "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
        "   data: [ 600., 0., 320., 0., 610., 240., 0., 0., 1. ]\n"
        "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
        "   data: [ 0.1, -0.2, 0., 0., 0.05 ]\n"
        "avg_reprojection_error: 0.3\n"
    )
    cam = CameraParams.load(p)
    assert (cam.fx, cam.fy, cam.cx, cam.cy) == (600.0, 610.0, 320.0, 240.0)
    np.testing.assert_array_equal(cam.dist, [0.1, -0.2, 0.0, 0.0, 0.05])


def test_four_dist_coefficients_mean_k3_zero(tmp_path: Path) -> None:
    p = tmp_path / "c.json"
    p.write_text(
        json.dumps({"width": 64, "height": 48, "K": np.eye(3).tolist(), "dist": [1, 2, 3, 4]})
    )
    np.testing.assert_array_equal(CameraParams.load(p).dist, [1, 2, 3, 4, 0])


BAD_TEXT = [
    ({"width": 640, "height": 480, "K": np.eye(3).tolist(), "focal": 3}, r"unknown key.*'focal'"),
    ({"width": 640, "K": np.eye(3).tolist()}, r"missing key 'height'"),
    ({"width": 640.5, "height": 480, "K": np.eye(3).tolist()}, r"'width' must be an integer"),
    ({"width": True, "height": 480, "K": np.eye(3).tolist()}, r"'width' must be an integer"),
    ({"width": 640, "height": 480, "K": [[1, 0], [0, 1]]}, r"'K' must be 3x3"),
    (
        {"width": 640, "height": 480, "K": [["a", 0, 0], [0, 1, 0], [0, 0, 1]]},
        r"'K' must hold numbers",
    ),
    ({"width": 640, "height": 480, "K": np.eye(3).tolist(), "dist": [0, 0, 0]}, r"'dist' must be"),
    (
        {"width": 640, "height": 480, "K": np.eye(3).tolist(), "dist": [0, "x", 0, 0]},
        r"'dist' must hold",
    ),
    ({"width": 640, "height": 480, "K": [[0, 0, 0], [0, 1, 0], [0, 0, 1]]}, r"focal lengths"),
    ({"width": 0, "height": 480, "K": np.eye(3).tolist()}, r"image size"),
    (
        {
            "width": 640,
            "height": 480,
            "K": np.eye(3).tolist(),
            "artoolkit": {"version": 7, "factors": [1.0]},
        },
        r"unknown ARToolKit distortion version 7",
    ),
    (
        {
            "width": 640,
            "height": 480,
            "K": np.eye(3).tolist(),
            "artoolkit": {"version": [1], "factors": [320.0, 240.0, 1.0, 1.0]},
        },
        r"'artoolkit.version' must be an integer 1..5, got \[1\]",
    ),
    (
        {
            "width": 640,
            "height": 480,
            "K": np.eye(3).tolist(),
            "artoolkit": {"version": None, "factors": [320.0, 240.0, 1.0, 1.0]},
        },
        r"'artoolkit.version' must be an integer 1..5, got None",
    ),
    (
        {
            "width": 640,
            "height": 480,
            "K": np.eye(3).tolist(),
            "artoolkit": {"version": 1.5, "factors": [320.0, 240.0, 1.0, 1.0]},
        },
        r"'artoolkit.version' must be an integer 1..5, got 1\.5",
    ),
    (
        {
            "width": 640,
            "height": 480,
            "K": np.eye(3).tolist(),
            "artoolkit": {"version": "1", "factors": [320.0, 240.0, 1.0, 1.0]},
        },
        r"'artoolkit.version' must be an integer 1..5, got '1'",
    ),
    ([1, 2, 3], r"expected a mapping"),
]


@pytest.mark.parametrize(("doc", "match"), BAD_TEXT)
def test_bad_json_keys_raise_format_error_naming_file(
    tmp_path: Path, doc: object, match: str
) -> None:
    p = tmp_path / "bad_cam.json"
    p.write_text(json.dumps(doc))
    with pytest.raises(FormatError, match=match) as info:
        CameraParams.load(p)
    assert "bad_cam.json" in str(info.value)


def test_non_finite_json_values_raise_format_error(tmp_path: Path) -> None:
    p = tmp_path / "nan.json"
    p.write_text('{"width": 640, "height": 480, "K": [[NaN, 0, 0], [0, 1, 0], [0, 0, 1]]}')
    with pytest.raises(FormatError, match=r"nan\.json.*non-finite"):
        CameraParams.load(p)


def test_invalid_yaml_raises_format_error(tmp_path: Path) -> None:
    p = tmp_path / "broken.yaml"
    p.write_text("width: [640\nheight: 480\n")
    with pytest.raises(FormatError, match=r"broken\.yaml.*invalid YAML"):
        CameraParams.load(p)


def test_missing_file_raises_format_error(tmp_path: Path) -> None:
    with pytest.raises(FormatError, match=r"cannot read camera file .*nope\.dat"):
        CameraParams.load(tmp_path / "nope.dat")


# --------------------------------------------------------------------------- bad .dat files


@pytest.mark.parametrize("length", [0, 7, 8, 100, 135, 137, 143, 175, 200, 272])
def test_wrong_length_dat_raises_format_error_with_file_name(
    classic: CameraParams, tmp_path: Path, length: int
) -> None:
    data = (classic.to_dat_bytes() * 3)[:length]
    p = tmp_path / "short_camera_para.dat"
    p.write_bytes(data)
    with pytest.raises(FormatError, match=rf"short_camera_para\.dat.*{length} bytes"):
        CameraParams.load(p)


@pytest.mark.parametrize(
    ("slot", "value", "match"),
    [
        (0, math.nan, "non-finite"),  # mat[0][0]
        (5, math.inf, "non-finite"),  # mat[1][1]
        (12 + 3, -1.0, "scale s"),  # v1 s
        (0, 0.0, "focal"),
        (3, 5.0, "4th column"),  # mat[0][3]
        (4, 1.0, "upper-triangular"),  # mat[1][0]
        (0, 1e300, "implausible"),
    ],
)
def test_impossible_values_in_dat_raise_format_error(
    classic: CameraParams, slot: int, value: float, match: str
) -> None:
    raw = bytearray(classic.to_dat_bytes())
    struct.pack_into(">d", raw, 8 + 8 * slot, value)
    with pytest.raises(FormatError, match=rf"'cam\.dat'.*{match}"):
        CameraParams.from_dat_bytes(bytes(raw), source="cam.dat")


def test_impossible_image_size_in_dat_names_the_header(classic: CameraParams) -> None:
    raw = bytearray(classic.to_dat_bytes())
    struct.pack_into(">i", raw, 0, -640)
    with pytest.raises(FormatError, match=r"'x\.dat'.*image size.*big-endian"):
        CameraParams.from_dat_bytes(bytes(raw), source="x.dat")


# --------------------------------------------------------------------------- v1 distortion


def test_v1_ideal_to_observed_matches_reference_formula(classic: CameraParams) -> None:
    x0, y0, f, s = CLASSIC_DIST
    for ix, iy in [(0.0, 0.0), (639.0, 479.0), (100.0, 400.0)]:
        x, y = (ix - x0) * s, (iy - y0) * s
        d = 1.0 - f / 1e8 * (x * x + y * y)
        np.testing.assert_allclose(
            classic.ideal_to_observed([[ix, iy]]), [[x * d + x0, y * d + y0]], rtol=1e-6
        )
    # At the distortion centre the model returns the centre itself.
    np.testing.assert_allclose(classic.ideal_to_observed([[x0, y0]]), [[x0, y0]], rtol=1e-6)


def _artoolkit_observ2ideal_v1(
    factors: tuple[float, ...], ox: float, oy: float
) -> tuple[float, float]:
    """ARToolKit 2.x arParamObserv2Ideal, verbatim: three fixed Newton steps (PD_LOOP = 3)."""
    x0, y0, f, s = factors
    px, py = ox - x0, oy - y0
    p = f / 1e8
    z02 = px * px + py * py
    q = z0 = math.sqrt(z02)
    for i in range(1, 4):
        if z0 == 0.0:
            px = py = 0.0
            break
        z = z0 - ((1.0 - p * z02) * z0 - q) / (1.0 - 3.0 * p * z02)
        px, py = px * z / z0, py * z / z0
        if i == 3:
            break
        z02 = px * px + py * py
        z0 = math.sqrt(z02)
    return px / s + x0, py / s + y0


def test_v1_undistortion_converges_across_the_whole_image(classic: CameraParams) -> None:
    obs = _grid(640, 480, n=25, margin=0.1)  # the image plus 10 % beyond every edge
    ideal = classic.observed_to_ideal(obs)
    np.testing.assert_allclose(classic.ideal_to_observed(ideal), obs, atol=1e-7)


def test_v1_undistortion_beats_artoolkits_three_iterations_on_strong_distortion() -> None:
    # A strongly barrel-distorting lens (f = 80, ~14 % radial shrink at the far corner, still
    # invertible over the whole image).
    strong = CameraParams.from_artoolkit(640, 480, CLASSIC_MAT, 1, (318.5, 263.5, 80.0, 1.0))
    obs = np.array([[0.0, 0.0], [639.0, 479.0], [639.0, 0.0]])
    ours = strong.observed_to_ideal(obs)
    ours_err = np.abs(strong.ideal_to_observed(ours) - obs).max()
    ar = np.array([_artoolkit_observ2ideal_v1(strong.factors, *o) for o in obs])
    ar_err = np.abs(strong.ideal_to_observed(ar) - obs).max()
    assert ours_err < 1e-8
    assert ar_err > 1e-3  # three fixed steps stop short at the corners
    # And on the mild classic lens both agree, as they should.
    classic = CameraParams.from_artoolkit(640, 480, CLASSIC_MAT, 1, CLASSIC_DIST)
    np.testing.assert_allclose(
        classic.observed_to_ideal(obs),
        [_artoolkit_observ2ideal_v1(classic.factors, *o) for o in obs],
        atol=1e-6,
    )


@given(
    f=st.floats(-200.0, 80.0),  # up to f = 80 every image pixel has a preimage
    s=st.floats(0.9, 1.1),
    ox=st.floats(0.0, 639.0),
    oy=st.floats(0.0, 479.0),
)
def test_v1_undistortion_round_trips_for_any_lens_in_image(
    f: float, s: float, ox: float, oy: float
) -> None:
    cam = CameraParams.from_artoolkit(640, 480, CLASSIC_MAT, 1, (318.5, 263.5, f, s))
    ideal = cam.observed_to_ideal([[ox, oy]])
    assert np.abs(cam.ideal_to_observed(ideal) - [[ox, oy]]).max() <= 1e-6


def test_undistortion_beyond_the_fold_is_finite_and_never_worse_than_the_start() -> None:
    # f = 3000: the model folds back at r ≈ 1/sqrt(3p) ≈ 105 px; observed radii beyond its peak
    # (~70 px) have no preimage. The solver must return the closest finite point.
    cam = CameraParams.from_artoolkit(640, 480, CLASSIC_MAT, 1, (320.0, 240.0, 3000.0, 1.0))
    obs = np.array([[320.0 + 300.0, 240.0], [0.0, 0.0], [330.0, 245.0]])
    ideal = cam.observed_to_ideal(obs)
    assert np.all(np.isfinite(ideal))
    start_err = np.hypot(*(cam.ideal_to_observed(obs) - obs).T)
    end_err = np.hypot(*(cam.ideal_to_observed(ideal) - obs).T)
    assert np.all(end_err <= start_err + 1e-12)
    assert end_err[2] < 1e-8  # inside the fold it still converges


# --------------------------------------------------------------------------- v4 / OpenCV distortion


def test_v4_ideal_to_observed_matches_reference_formula(v4cam: CameraParams) -> None:
    k1, k2, p1, p2, fx, fy, cx, cy, s = v4cam.factors
    ix, iy = 20.0, 460.0
    x, y = (ix - cx) * s / fx, (iy - cy) * s / fy
    l = x * x + y * y
    ox = (x * (1 + k1 * l + k2 * l * l) + 2 * p1 * x * y + p2 * (l + 2 * x * x)) * fx + cx
    oy = (y * (1 + k1 * l + k2 * l * l) + p1 * (l + 2 * y * y) + 2 * p2 * x * y) * fy + cy
    np.testing.assert_allclose(v4cam.ideal_to_observed([[ix, iy]]), [[ox, oy]], rtol=1e-12)


def test_v4_undistortion_converges_across_the_whole_image(v4cam: CameraParams) -> None:
    # 5 % beyond each edge; at 10 % the far corner passes the fold of this lens's k2 < 0 model.
    obs = _grid(640, 480, n=25, margin=0.05)
    np.testing.assert_allclose(
        v4cam.ideal_to_observed(v4cam.observed_to_ideal(obs)), obs, atol=1e-7
    )


def test_opencv_model_projects_like_cv2_projectpoints() -> None:
    K = np.array([[800.0, 0.0, 330.0], [0.0, 790.0, 250.0], [0.0, 0.0, 1.0]])
    dist = np.array([-0.25, 0.1, 0.001, -0.0015, -0.02])
    cam = CameraParams(640, 480, K, dist)
    rng = np.random.default_rng(3)
    X = np.column_stack(
        [rng.uniform(-150, 150, 50), rng.uniform(-110, 110, 50), rng.uniform(400, 900, 50)]
    )
    ref, _ = cv2.projectPoints(X, np.zeros(3), np.zeros(3), K, dist)
    np.testing.assert_allclose(cam.project(X), ref.reshape(-1, 2), atol=1e-9)
    ours = cam.observed_to_ideal(ref.reshape(-1, 2))
    np.testing.assert_allclose(ours, cam.project_ideal(X), atol=1e-7)


def test_approximate_opencv_dist_of_v1_camera_is_within_a_pixel_or_so(
    classic: CameraParams,
) -> None:
    ideal = _grid(640, 480, n=15)
    K = classic.K
    xn = np.column_stack([(ideal - K[:2, 2]) / [K[0, 0], K[1, 1]], np.ones(len(ideal))])
    ref, _ = cv2.projectPoints(xn, np.zeros(3), np.zeros(3), K, classic.dist)
    # The v1 model has its own centre and scale that OpenCV's model cannot express exactly.
    assert np.abs(ref.reshape(-1, 2) - classic.ideal_to_observed(ideal)).max() < 1.5


# --------------------------------------------------------------------------- resizing


@pytest.mark.parametrize("size", [(320, 240), (1280, 960), (240, 160), (640, 360), (480, 640)])
@pytest.mark.parametrize("rel", ["andar/camera_para.dat", "nyartoolkit/camera_para4.dat"])
def test_resized_projects_onto_the_rescaled_image(
    fixtures_dir: Path, rel: str, size: tuple[int, int]
) -> None:
    cam = CameraParams.load(_art(fixtures_dir, rel))
    small = cam.resized(*size)
    sx, sy = size[0] / cam.width, size[1] / cam.height
    rng = np.random.default_rng(5)
    X = np.column_stack(
        [rng.uniform(-200, 200, 40), rng.uniform(-150, 150, 40), rng.uniform(500, 900, 40)]
    )
    expected = (cam.project(X) + 0.5) * [sx, sy] - 0.5
    np.testing.assert_allclose(small.project(X), expected, atol=1e-8)
    obs = _grid(*size)
    np.testing.assert_allclose(
        small.observed_to_ideal(obs),
        (cam.observed_to_ideal((obs + 0.5) / [sx, sy] - 0.5) + 0.5) * [sx, sy] - 0.5,
        atol=1e-6,
    )


def test_resized_there_and_back_is_the_same_camera(classic: CameraParams) -> None:
    back = classic.resized(240, 160).resized(640, 480)
    pts = _grid(640, 480)
    np.testing.assert_allclose(
        back.ideal_to_observed(pts), classic.ideal_to_observed(pts), atol=1e-9
    )
    np.testing.assert_allclose(back.K, classic.K, atol=1e-12)


def test_uniform_resize_of_v1_rewrites_factors(classic: CameraParams) -> None:
    half = classic.resized(320, 240)
    assert half.frame == (1.0, 0.0, 1.0, 0.0)
    x0, y0, f, s = half.factors
    assert (x0, y0) == pytest.approx(((318.5 + 0.5) / 2 - 0.5, (263.5 + 0.5) / 2 - 0.5))
    assert f == pytest.approx(26.2 * 4) and s == pytest.approx(CLASSIC_DIST[3])


def test_artoolkit_resized_reproduces_arparamchangesize_and_its_flaw(classic: CameraParams) -> None:
    # AndAR's 240x160 fallback preview with the 640x480 file: one scale k = 240/640 for both axes.
    k = 240 / 640
    ar = classic.artoolkit_resized(240, 160)
    assert ar.size == (240, 160)
    np.testing.assert_allclose(
        ar.K,
        [[700.9514703 * k, 0, 316.5 * k], [0, 726.09418165 * k, 241.5 * k], [0, 0, 1]],
        rtol=1e-8,
    )
    x0, y0, f, s = ar.factors
    assert (x0, y0, f, s) == pytest.approx((318.5 * k, 263.5 * k, 26.2 / k**2, CLASSIC_DIST[3]))
    # The flaw: y was scaled by 0.375 where the image shrank by 1/3, ~12.5 % too much.
    right = classic.resized(240, 160)
    assert ar.fy / right.fy == pytest.approx(0.375 / (160 / 480), rel=1e-12)
    assert ar.fx == pytest.approx(right.fx)


def test_artoolkit_resized_v4_scales_both_axes_by_x() -> None:
    cam = CameraParams(640, 480, [[500.0, 0, 320], [0, 500, 240], [0, 0, 1]], [0.1, 0, 0, 0, 0])
    v4 = CameraParams.from_dat_bytes(cam.to_dat_bytes(4))
    ar = v4.artoolkit_resized(320, 320)
    np.testing.assert_allclose(ar.factors[4:8], [250.0, 250.0, 160.0, 120.0])


@pytest.mark.parametrize("size", [(0, 10), (10, -1), (2.5, 10), ("a", 1), (1 << 20, 10)])
def test_resized_rejects_bad_sizes(classic: CameraParams, size: tuple) -> None:
    with pytest.raises(ConfigError, match="image size"):
        classic.resized(*size)


# --------------------------------------------------------------------------- GL projection


def _arglCameraFrustumRH(K: np.ndarray, w: int, h: int, near: float, far: float) -> np.ndarray:
    """Literal transcription of paramGL.c arglCameraFrustumRH (reference §2e), for mat = K[I|0]."""
    icpara = np.concatenate([K, np.zeros((3, 1))], axis=1)  # arParamDecompMat of K[I|0]
    trans = np.concatenate([np.eye(3), np.zeros((3, 1))], axis=1)
    icpara[1] = (h - 1) * icpara[2] - icpara[1]
    p = icpara[:, :3] / icpara[2, 2]
    q = np.zeros((4, 4))
    q[0, 0] = 2.0 * p[0, 0] / (w - 1)
    q[0, 1] = 2.0 * p[0, 1] / (w - 1)
    q[0, 2] = -((2.0 * p[0, 2] / (w - 1)) - 1.0)
    q[1, 1] = -(2.0 * p[1, 1] / (h - 1))
    q[1, 2] = -((2.0 * p[1, 2] / (h - 1)) - 1.0)
    q[2, 2] = (far + near) / (near - far)
    q[2, 3] = 2.0 * far * near / (near - far)
    q[3, 2] = -1.0
    m = np.zeros(16)
    for i in range(4):
        for j in range(3):
            m[i + j * 4] = q[i, 0] * trans[0, j] + q[i, 1] * trans[1, j] + q[i, 2] * trans[2, j]
        m[i + 12] = q[i, 0] * trans[0, 3] + q[i, 1] * trans[1, 3] + q[i, 2] * trans[2, 3] + q[i, 3]
    return m.reshape(4, 4, order="F")


@pytest.mark.parametrize("rel", ["andar/camera_para.dat", "nyartoolkit/camera_para5.dat"])
def test_gl_projection_is_arglcamerafrustumrh(fixtures_dir: Path, rel: str) -> None:
    cam = CameraParams.load(_art(fixtures_dir, rel))
    np.testing.assert_allclose(
        cam.gl_projection(),
        _arglCameraFrustumRH(cam.K, cam.width, cam.height, NEAR_MM, FAR_MM),
        atol=1e-12,
    )
    np.testing.assert_allclose(
        cam.gl_projection(10.0, 100.0),
        _arglCameraFrustumRH(cam.K, cam.width, cam.height, 10.0, 100.0),
        atol=1e-12,
    )


def test_gl_projection_maps_near_and_far_to_depth_bounds(classic: CameraParams) -> None:
    P = classic.gl_projection(50.0, 5000.0)
    for z, ndc in ((50.0, -1.0), (5000.0, 1.0)):
        clip = P @ np.array([0.0, 0.0, -z, 1.0])  # eye space looks down -z
        assert clip[2] / clip[3] == pytest.approx(ndc)


@pytest.mark.parametrize(
    ("near", "far", "match"),
    [
        (0.0, 100.0, "near must be > 0"),
        (-1.0, 100.0, "near must be > 0"),
        (100.0, 100.0, "far .* must be > near"),
        (100.0, 50.0, "far .* must be > near"),
        (math.nan, 100.0, "near must be a finite"),
        (1.0, math.inf, "far must be a finite"),
        ("x", 100.0, "near must be a finite"),
    ],
)
def test_gl_projection_rejects_bad_clip_planes(
    classic: CameraParams, near: object, far: object, match: str
) -> None:
    with pytest.raises(ConfigError, match=match):
        classic.gl_projection(near, far)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- from_fov, project


def test_from_fov_gives_edge_to_edge_field_of_view() -> None:
    cam = CameraParams.from_fov(640, 480, 90.0)
    assert cam.fx == pytest.approx(320.0) and cam.fy == pytest.approx(320.0)
    assert (cam.cx, cam.cy) == (319.5, 239.5)
    cam2 = CameraParams.from_fov(640, 480, 60.0, 50.0)
    assert cam2.fy == pytest.approx(240.0 / math.tan(math.radians(25.0)))
    assert not cam2.has_distortion
    # A point on the horizontal FOV's edge ray lands on the image's outer edge (-0.5 / w-0.5).
    x = cam.project_ideal([[math.tan(math.radians(45.0)), 0.0, 1.0]])
    assert x[0, 0] == pytest.approx(639.5)


@pytest.mark.parametrize(
    ("h", "v"), [(0.0, None), (180.0, None), (math.nan, None), (60.0, -5.0), ("wide", None)]
)
def test_from_fov_rejects_bad_angles(h: object, v: object) -> None:
    with pytest.raises(ConfigError, match="fov_deg must be in"):
        CameraParams.from_fov(640, 480, h, v)  # type: ignore[arg-type]


def test_project_rejects_points_behind_the_camera(classic: CameraParams) -> None:
    with pytest.raises(ConfigError, match=r"point 1 has z=-5\.0"):
        classic.project([[0, 0, 100], [0, 0, -5]])
    with pytest.raises(ConfigError, match=r"shape \(N, 3\)"):
        classic.project([[0, 0]])
    with pytest.raises(ConfigError, match="non-finite"):
        classic.observed_to_ideal([[math.nan, 0.0]])


def test_camera_is_frozen_and_its_arrays_read_only(classic: CameraParams) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        classic.width = 10  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        classic.K[0, 0] = 1.0
    assert hash(classic) == hash(CameraParams.load(data_path("camera_para.dat")))


def test_constructor_validates_intrinsics() -> None:
    with pytest.raises(ConfigError, match=r"K must have shape \(3, 3\)"):
        CameraParams(640, 480, np.eye(2), np.zeros(5))
    with pytest.raises(ConfigError, match="upper triangular"):
        CameraParams(640, 480, [[1, 0, 0], [1, 1, 0], [0, 0, 1]], np.zeros(5))
    with pytest.raises(ConfigError, match="dist must be"):
        CameraParams(640, 480, np.eye(3), np.zeros(3))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"K": "abc"}, r"K must hold numbers, got 'abc'"),
        ({"K": [[1, 2], [3]]}, r"K must hold numbers"),
        ({"dist": ["k1", 0, 0, 0]}, r"dist must hold numbers"),
        ({"model": "fisheye"}, r"unknown distortion model 'fisheye'"),
        ({"model": "artoolkit-v1", "factors": ["a"]}, r"factors must hold numbers"),
        ({"frame": 1}, r"frame must be 4 finite values"),
    ],
)
def test_non_numeric_constructor_arguments_raise_config_errors(kwargs: dict, match: str) -> None:
    args = {"K": [[500.0, 0, 320], [0, 500, 240], [0, 0, 1]], "dist": np.zeros(5), **kwargs}
    with pytest.raises(ConfigError, match=match):
        CameraParams(640, 480, **args)


def test_non_numeric_points_raise_config_errors() -> None:
    cam = CameraParams.from_fov(640, 480, 60.0)
    with pytest.raises(ConfigError, match=r"project: points_cam must hold numbers"):
        cam.project("abc")
    with pytest.raises(ConfigError, match=r"observed_to_ideal: pts must hold numbers"):
        cam.observed_to_ideal([["a", "b"]])
    with pytest.raises(ConfigError, match=r"mat must hold numbers"):
        CameraParams.from_artoolkit(640, 480, "abc", 1, [320.0, 240.0, 1.0, 1.0])
