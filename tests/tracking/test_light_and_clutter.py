"""The default tracker in dim light, over-exposed, under a gradient and on real-photo clutter;
the screen of unrefined quads; the detection scale; the camera size bound."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest
from _support import pose_at

from andar_py.bench.synth import (
    Exposure,
    default_camera,
    hiro_image,
    photo_background,
    render_marker_frame,
    render_marker_frames,
)
from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.errors import ConfigError
from andar_py.tracking import MarkerSpec, Pattern, Tracker
from andar_py.tracking import candidates as C
from andar_py.tracking.screen import screen_quads

HIRO = Pattern.load(data_path("patt.hiro"))
KANJI = Pattern.load(data_path("patt.kanji"))
# 0.6 px: what blur, noise and a clipped or darkened step leave of the corner precision here
# (the benchmark's medians are ~0.1 px); a wrong square is tens of pixels off.
CORNER_TOL_PX = 0.6


@pytest.fixture(scope="module")
def camera() -> CameraParams:
    return default_camera()


@pytest.fixture(scope="module")
def lit(camera):
    """One pose under normal, dim, over-exposed and marker-gradient light."""
    rot, tr = pose_at(35.0, 25.0, 450.0)
    corners = camera.project(np.array([[-40, 40, 0], [40, 40, 0], [40, -40, 0.0]]) @ rot.T + tr)
    diag = float(np.linalg.norm(corners[2] - corners[0]))
    centre = tuple(float(v) for v in corners.mean(axis=0))
    lights = [
        Exposure(gradient=0.3),
        Exposure(gradient=0.3, gain=0.3),
        Exposure(gradient=0.3, gain=1.6),
        Exposure(gradient=0.7, gradient_span_px=diag, gradient_centre=centre),
    ]
    frames = render_marker_frames(
        camera, hiro_image(), rot, tr, 80.0, lights, background="table", noise_sigma=2.0,
        blur_sigma=0.6, seed=11,
    )  # fmt: skip
    return dict(zip(("normal", "dim", "over", "gradient"), frames))


@pytest.mark.parametrize("light", ["normal", "dim", "over", "gradient"])
def test_the_default_threshold_finds_the_marker_in_every_light(camera, lit, light) -> None:
    f = lit[light]
    m = Tracker(camera, [MarkerSpec("hiro", HIRO), MarkerSpec("kanji", KANJI)]).process(f.image)
    assert [x.name for x in m.markers] == ["hiro"]
    assert np.max(np.linalg.norm(m.get("hiro").corners - f.corners, axis=1)) < CORNER_TOL_PX


@pytest.mark.parametrize("light", ["dim", "gradient"])
def test_andars_fixed_threshold_is_still_available_and_goes_blind_in_dim_light(
    camera, lit, light
) -> None:
    t = Tracker(camera, [MarkerSpec("hiro", HIRO)], threshold=100)
    assert t.process(lit["normal"].image).get("hiro") is not None
    assert t.process(lit[light].image).get("hiro") is None


def test_the_exposure_darkens_clips_and_keeps_the_scene(lit) -> None:
    normal, dim, over = (lit[k].image.astype(float) for k in ("normal", "dim", "over"))
    assert 0.25 < dim.mean() / normal.mean() < 0.36
    assert over.max() == 255 and (over == 255).mean() > 10 * (normal == 255).mean()
    np.testing.assert_array_equal(lit["dim"].corners, lit["normal"].corners)


@pytest.mark.parametrize("photo", ["coffee.png", "gravel.png", "camera.png"])
def test_a_marker_on_a_real_photo_crop_is_found_and_nothing_else(
    camera, fixtures_dir: Path, photo
) -> None:
    img = cv2.imread(str(fixtures_dir / "photos" / photo), cv2.IMREAD_COLOR)
    rng = np.random.default_rng(3)
    bg = photo_background(img, (640, 480), rng, zoom=(1.2, 1.4))
    rot, tr = pose_at(40.0, 60.0, 600.0, target=(20.0, -10.0, 0.0))
    f = render_marker_frame(
        camera, hiro_image(), rot, tr, background=bg, noise_sigma=2.0, blur_sigma=0.6, seed=5
    )
    r = Tracker(camera, [MarkerSpec("hiro", HIRO), MarkerSpec("kanji", KANJI)]).process(f.image)
    assert [m.name for m in r.markers] == ["hiro"]
    assert np.max(np.linalg.norm(r.get("hiro").corners - f.corners, axis=1)) < CORNER_TOL_PX


def test_photo_backgrounds_are_seeded_crops_of_the_photo(fixtures_dir: Path) -> None:
    img = cv2.imread(str(fixtures_dir / "photos" / "coffee.png"), cv2.IMREAD_COLOR)
    a = photo_background(img, (320, 240), np.random.default_rng(1))
    b = photo_background(img, (320, 240), np.random.default_rng(1))
    c = photo_background(img, (320, 240), np.random.default_rng(2))
    assert a.shape == (240, 320, 3) and a.dtype == np.uint8
    np.testing.assert_array_equal(a, b)
    assert np.abs(a.astype(int) - c).mean() > 5


def test_the_screen_passes_the_marker_and_refuses_flat_and_borderless_squares(camera) -> None:
    rot, tr = pose_at(20.0, 0.0, 450.0)
    f = render_marker_frame(camera, hiro_image(), rot, tr, noise_sigma=1.0, seed=2)
    gray = cv2.cvtColor(f.image, cv2.COLOR_BGR2GRAY)
    flat = gray.copy()
    flat[40:140, 40:140] = 20  # a dark square, flat inside
    flat[300:420, 480:600] = 20  # a dark square on a dark surround: no light border step
    flat[290:430, 470:610][flat[290:430, 470:610] > 20] = 60
    templates = {16: HIRO.templates("gray")}
    marker = f.corners
    square = np.array([[40.0, 40], [139, 40], [139, 139], [40, 139]])
    dark = np.array([[480.0, 300], [599, 300], [599, 419], [480, 419]])
    verdict = screen_quads(flat, [marker, square, dark, None], templates)
    assert verdict.ok.tolist() == [True, False, False, False]
    assert verdict.order() == [0] and verdict.score[0] > 0.5


def test_outlines_far_longer_than_their_area_allows_are_not_quads() -> None:
    img = np.full((240, 320), 230, np.uint8)
    img[60:180, 60:180] = 10
    # A comb: the same square with deep slits, so its outline is long for its area.
    comb = img.copy()
    comb[60:175, 65:175:6] = 230
    assert len(C.find_quads(C.binarize(img, 100))) == 1
    assert C.find_quads(C.binarize(comb, 100)) == []


@pytest.mark.parametrize("scale", [1, 2])
def test_half_size_detection_refines_to_the_same_corners(camera, lit, scale) -> None:
    f = lit["normal"]
    m = Tracker(camera, [MarkerSpec("hiro", HIRO)], detect_scale=scale).process(f.image)
    assert np.max(np.linalg.norm(m.get("hiro").corners - f.corners, axis=1)) < CORNER_TOL_PX


def test_detection_scale_defaults_to_half_for_full_size_frames() -> None:
    assert C.auto_detect_scale(640, 480) == 2
    assert C.auto_detect_scale(320, 240) == 1
    assert C.auto_detect_scale(1280, 400) == 1


@pytest.mark.parametrize(
    ("scale", "match"), [(0, "1..4"), (5, "1..4"), (1.5, "integer"), ("2", "integer")]
)
def test_bad_detection_scales_are_config_errors(camera, scale, match) -> None:
    with pytest.raises(ConfigError, match=f"detect_scale must be .*{match}"):
        Tracker(camera, [MarkerSpec("hiro", HIRO)], detect_scale=scale)


def test_a_camera_larger_than_any_frame_is_refused_before_any_table_is_built() -> None:
    huge = CameraParams.from_fov(65536, 65536, 60.0)
    with pytest.raises(ConfigError, match=r"camera is 65536x65536.*MAX_FRAME_SIDE_PX"):
        Tracker(huge, [MarkerSpec("hiro", HIRO)])


def test_every_vendored_photo_is_listed_with_its_origin_and_licence(fixtures_dir: Path) -> None:
    folder = fixtures_dir / "photos"
    table = (folder / "SOURCES.md").read_text(encoding="utf-8")
    rows = [line.split("|") for line in table.splitlines() if line.startswith("| ")]
    listed = {r[1].strip(): r[4].strip() for r in rows if r[1].strip() not in ("file",)}
    on_disk = {p.name for p in folder.iterdir() if p.name != "SOURCES.md"}
    assert set(listed) == on_disk
    assert all(("CC0" in lic or "public domain" in lic) for lic in listed.values())


_POSE = pose_at(20.0, 0.0, 450.0)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda c: render_marker_frame(c, hiro_image(), *_POSE, "abc"), r"size_mm must be a fin"),
        (lambda c: render_marker_frame(c, hiro_image(), *_POSE, np.inf), r"size_mm must be a fin"),
        (lambda c: render_marker_frame(c, hiro_image(), *_POSE, supersample="x"), r"supersample"),
        (lambda c: render_marker_frame(c, hiro_image(), *_POSE, supersample=2.5), r"1\.\.4"),
        (lambda c: render_marker_frame(c, hiro_image(), *_POSE, size=(10,)), r"\(width, height\)"),
        (lambda c: render_marker_frame(c, hiro_image(), *_POSE, exposure="x"), r"an Exposure"),
        (lambda c: render_marker_frame(c, hiro_image(), *_POSE, gradient="x"), r"gradient must"),
        (lambda c: render_marker_frame(c, hiro_image(), *_POSE, seed=-1), r"seed must be an int"),
        (lambda c: render_marker_frame(c, hiro_image(), *_POSE, noise_sigma="x"), r"noise_sigma"),
        (lambda c: render_marker_frame(c, hiro_image(), _POSE[0], "abc"), r"translation must h"),
        (lambda c: render_marker_frame(None, hiro_image(), *_POSE), r"camera must be a Camera"),
        (lambda c: render_marker_frames(c, hiro_image(), *_POSE, 80.0, [1]), r"sequence of Expo"),
        (lambda c: Exposure(gain="x"), r"Exposure: gain must be a finite number"),
        (lambda c: Exposure(gain=-1.0), r"gradient 0\.\.1 and gain > 0"),
        (lambda c: photo_background(hiro_image(), (0, 0), np.random.default_rng(0)), r"size"),
        (lambda c: photo_background(hiro_image(), (64, 48), None), r"numpy\.random\.Generator"),
    ],
)
def test_wrong_synthetic_frame_arguments_are_config_errors_naming_the_argument(
    camera, call, match
) -> None:
    with pytest.raises(ConfigError, match=match):
        call(camera)
