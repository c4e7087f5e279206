"""The tracker on synthetic frames, on real photos, and on hard and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest
from _support import add_glare, marker_image_from_pattern, pose_at, rotation_error_deg
from hypothesis import given, settings
from hypothesis import strategies as st

import andar_py as ar
from andar_py.bench.synth import (
    default_camera,
    default_frame,
    hiro_image,
    render_marker_frame,
)
from andar_py.camera import CameraParams
from andar_py.data import data_path
from andar_py.errors import ConfigError, TrackingError
from andar_py.tracking import MarkerSpec, Pattern, Tracker

HIRO = Pattern.load(data_path("patt.hiro"))
KANJI = Pattern.load(data_path("patt.kanji"))


@pytest.fixture(scope="module")
def camera() -> CameraParams:
    return default_camera()


@pytest.fixture(scope="module")
def tracker(camera: CameraParams) -> Tracker:
    return Tracker(camera, [MarkerSpec("hiro", HIRO, 80.0), MarkerSpec("kanji", KANJI, 80.0)])


def _all_finite(result: ar.TrackingResult) -> bool:
    return all(
        np.all(np.isfinite(m.corners))
        and np.all(np.isfinite(m.rotation))
        and np.all(np.isfinite(m.translation))
        and np.all(np.isfinite(m.modelview))
        and np.isfinite(m.error_px)
        and np.isfinite(m.confidence)
        for m in result.markers
    )


# ---------------------------------------------------------------------- round trips
@pytest.mark.parametrize(
    ("tilt", "yaw", "dist", "noise", "blur"),
    [(0, 0, 300, 0, 0), (35, 20, 400, 2, 0.7), (60, -50, 350, 3, 0.8), (45, 130, 700, 2, 0.5)],
)
def test_synthetic_round_trip_recovers_corners_and_pose(
    camera, tracker, tilt, yaw, dist, noise, blur
) -> None:
    # Tolerances: 0.35 px per corner is ~7x the edge-fit noise at sigma 3 grey levels; the
    # pose tolerances (0.6 deg, 0.8 % of distance) are what 0.35 px on a >= 60 px side allows.
    rot, tr = pose_at(tilt, yaw, dist, target=(5.0, -3.0, 0.0))
    f = render_marker_frame(
        camera,
        hiro_image(),
        rot,
        tr,
        80.0,
        background="table",
        noise_sigma=noise,
        blur_sigma=blur,
        gradient=0.3,
        seed=tilt + yaw,
    )
    r = tracker.process(f.image)
    m = r.get("hiro")
    assert m is not None and r.get("kanji") is None
    assert m.confidence > 0.7
    assert np.max(np.linalg.norm(m.corners - f.corners, axis=1)) < 0.35
    assert rotation_error_deg(m.rotation, f.rotation) < 0.6
    assert np.linalg.norm(m.translation - f.translation) < 0.008 * np.linalg.norm(f.translation)
    assert m.error_px < 0.5


def test_projection_times_modelview_lands_on_the_detected_corners(camera, tracker) -> None:
    f = default_frame()
    m = tracker.process(np.array(f.image)).get("hiro")
    assert m is not None
    proj = camera.gl_projection()
    pts = np.array([[-40, 40, 0, 1], [40, 40, 0, 1], [40, -40, 0, 1], [-40, -40, 0, 1.0]])
    clip = pts @ (proj @ m.modelview).T
    ndc = clip[:, :2] / clip[:, 3:4]
    ideal = np.stack(
        [(ndc[:, 0] + 1) / 2 * (camera.width - 1), (1 - ndc[:, 1]) / 2 * (camera.height - 1)], 1
    )
    np.testing.assert_allclose(camera.ideal_to_observed(ideal), m.corners, atol=0.5)


def test_result_json_matches_the_cli_contract(tracker) -> None:
    r = tracker.process(np.array(default_frame().image))
    obj = json.loads(json.dumps(r.to_json("f.png")))
    assert set(obj) == {"frame", "width", "height", "ms", "markers"}
    assert (obj["frame"], obj["width"], obj["height"]) == ("f.png", 640, 480)
    (mk,) = obj["markers"]
    assert set(mk) == {
        "name",
        "confidence",
        "corners",
        "rotation",
        "translation",
        "modelview",
        "error_px",
    }
    assert len(mk["modelview"]) == 16 and len(mk["corners"]) == 4
    m = r.get("hiro")
    # column-major: element [12..14] is the translation column of the modelview
    np.testing.assert_allclose(mk["modelview"][12:15], m.modelview[:3, 3], rtol=1e-6)
    np.testing.assert_allclose(mk["modelview"][12:15], m.translation * [1, -1, -1], rtol=1e-6)


@pytest.mark.parametrize("estimator", ["artoolkit", "ippe", "ippe+lm"])
def test_every_estimator_gives_the_same_pose_on_a_clean_frame(camera, estimator) -> None:
    f = default_frame()
    t = Tracker(camera, [MarkerSpec("hiro", HIRO)], estimator=estimator)
    m = t.process(np.array(f.image)).get("hiro")
    assert m is not None
    assert rotation_error_deg(m.rotation, f.rotation) < 1.0
    assert np.linalg.norm(m.translation - f.translation) < 0.01 * np.linalg.norm(f.translation)


def test_continuous_mode_keeps_a_frontal_pose_stable(camera) -> None:
    t = Tracker(camera, [MarkerSpec("hiro", HIRO)], continuous=True)
    normals = []
    for k in range(4):
        rot, tr = pose_at(3.0 + 0.3 * k, 10.0, 500.0)
        f = render_marker_frame(camera, hiro_image(), rot, tr, noise_sigma=2, seed=k)
        m = t.process(f.image).get("hiro")
        assert m is not None
        normals.append(m.rotation[:, 2])
        assert rotation_error_deg(m.rotation, f.rotation) < 2.0
    t.reset()
    assert np.all(np.array(normals)[:, 2] < -0.95)


def test_grey_and_colour_frames_and_modes_agree(camera) -> None:
    img = np.array(default_frame().image)
    gray = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
    for mode in ("gray", "color"):
        t = Tracker(camera, [MarkerSpec("hiro", HIRO)], match_mode=mode)
        a, b = t.process(img).get("hiro"), t.process(gray).get("hiro")
        assert a is not None and b is not None
        np.testing.assert_allclose(a.corners, b.corners, atol=0.05)


@pytest.mark.parametrize("threshold", [100, "otsu", "adaptive"])
def test_every_threshold_mode_finds_the_default_frame(camera, threshold) -> None:
    t = Tracker(camera, [MarkerSpec("hiro", HIRO)], threshold=threshold)
    m = t.process(np.array(default_frame().image)).get("hiro")
    assert m is not None
    assert np.max(np.abs(m.corners - default_frame().corners)) < 0.5


# ---------------------------------------------------------------------- real photos
def test_nyartoolkit_photo_finds_hiro_on_the_square_corners(fixtures_dir: Path) -> None:
    d = fixtures_dir / "artoolkit" / "nyartoolkit"
    cam = CameraParams.load(d / "camera_para4.dat").resized(320, 240)
    img = cv2.imread(str(d / "320x240ABGR.png"))
    r = Tracker(cam, [MarkerSpec("hiro", Pattern.load(d / "patt.hiro"), 80.0)]).process(img)
    m = r.get("hiro")
    assert m is not None
    assert m.confidence >= 0.7
    # The black square's corners, TL TR BR BL as printed (the print is upside down in the
    # photo: "Hiro" reads bottom-to-top). Determined independently of the tracker: corners
    # picked by eye on 12x zooms ((178, 21), (267, 134), (153, 219), (57, 92)), then each side's
    # middle 60 % measured by the 50 % grey-level crossing on 40 profiles and the lines
    # intersected. The paper is creased, so the sides are not quite straight: the fit residual
    # reaches 1.7 px on the left side, which is why 1.5 px is the tolerance.
    truth = np.array([[177.72, 21.35], [266.74, 134.42], [153.54, 218.48], [57.25, 92.00]])
    # The tracker's first corner is the printed TL; match cyclically to compare positions.
    d_all = np.linalg.norm(m.corners[:, None, :] - truth[None, :, :], axis=2)
    assert np.all(d_all.min(axis=1) < 1.5)
    assert np.max(np.linalg.norm(m.corners - truth, axis=1)) < 1.5
    # NyARToolkit's golden pose (RawFileTest.java): t ≈ (4.63, 0.32, 145.94) mm, R[2][2] -0.964
    assert np.linalg.norm(m.translation - [4.63, 0.32, 145.94]) < 5.0
    assert m.rotation[2, 2] == pytest.approx(-0.964, abs=0.03)


def test_andar_photo_identifies_android_and_barcode(fixtures_dir: Path) -> None:
    d = fixtures_dir / "artoolkit" / "andar"
    img = cv2.imread(str(d / "screenshot1.jpg"))
    h, w = img.shape[:2]
    # No camera file exists for this photo: a 60-degree lens is assumed; identity and corners only.
    cam = CameraParams.from_fov(w, h, 60.0)
    specs = [MarkerSpec(n, Pattern.load(d / f"{n}.patt")) for n in ("android", "barcode")]
    r = Tracker(cam, specs).process(img)
    android, barcode = r.get("android"), r.get("barcode")
    assert android is not None and barcode is not None
    assert android.confidence > 0.75 and barcode.confidence > 0.75
    # By eye: the android marker's black square spans x 25..130, y 238..316; the "L" (barcode)
    # marker's spans x 350..462, y 204..284.
    assert np.all((android.corners[:, 0] > 20) & (android.corners[:, 0] < 135))
    assert np.all((android.corners[:, 1] > 233) & (android.corners[:, 1] < 321))
    assert np.all((barcode.corners[:, 0] > 345) & (barcode.corners[:, 0] < 467))
    assert np.all((barcode.corners[:, 1] > 199) & (barcode.corners[:, 1] < 289))


# ---------------------------------------------------------------------- hard cases
@pytest.mark.parametrize("tilt", [80.0, 84.0, 88.0])
def test_grazing_tilt_never_gives_nan(camera, tracker, tilt) -> None:
    rot, tr = pose_at(tilt, 15.0, 250.0)
    f = render_marker_frame(camera, hiro_image(), rot, tr, noise_sigma=2, seed=1)
    r = tracker.process(f.image)
    assert _all_finite(r)


@pytest.mark.parametrize("shift", [(-290.0, 0.0), (0.0, 200.0), (240.0, 170.0)])
def test_marker_partly_outside_the_frame_is_handled(camera, tracker, shift) -> None:
    rot, tr = pose_at(20.0, 10.0, 350.0)
    tr = tr + np.array([shift[0] * 350 / camera.fx, shift[1] * 350 / camera.fy, 0.0])
    f = render_marker_frame(camera, hiro_image(), rot, tr, noise_sigma=1, seed=2)
    r = tracker.process(f.image)
    assert _all_finite(r)
    m = r.get("hiro")
    if m is not None:  # found from the border's inner edge: corners must still be right
        assert np.max(np.linalg.norm(m.corners - f.corners, axis=1)) < 3.0


@pytest.mark.parametrize("dist", [1400.0, 2500.0, 4000.0])
def test_tiny_markers_do_not_crash(camera, tracker, dist) -> None:
    rot, tr = pose_at(10.0, 0.0, dist)
    f = render_marker_frame(camera, hiro_image(), rot, tr, noise_sigma=1, seed=3)
    assert np.ptp(f.corners[:, 0]) < 45
    r = tracker.process(f.image)
    assert _all_finite(r)
    assert r.get("kanji") is None


def test_two_touching_markers_are_both_found(fixtures_dir: Path) -> None:
    cam = CameraParams.from_fov(640, 480, 60.0)
    canvas = np.full((480, 640, 3), 235, np.uint8)
    android = Pattern.load(fixtures_dir / "artoolkit/andar/android.patt")
    other = marker_image_from_pattern(android, 160)
    hiro = cv2.resize(hiro_image()[..., :3], (160, 160), interpolation=cv2.INTER_AREA)
    canvas[160:320, 160:320] = hiro
    canvas[160:320, 320:480] = other  # borders touch along x = 320: one dark outline
    canvas = cv2.GaussianBlur(canvas, (0, 0), 0.7)
    t = Tracker(cam, [MarkerSpec("hiro", HIRO), MarkerSpec("android", android)])
    r = t.process(canvas)
    assert _all_finite(r)
    assert r.get("hiro") is not None and r.get("android") is not None
    h = r.get("hiro").corners
    assert np.max(np.abs(np.sort(h[:, 0]) - [159.5, 159.5, 319.5, 319.5])) < 2.5


def test_marker_inside_another_marker_is_found() -> None:
    cam = CameraParams.from_fov(640, 480, 60.0)
    canvas = np.full((480, 640, 3), 235, np.uint8)
    canvas[40:440, 120:520] = 0  # a big black square, border 100 px
    canvas[140:340, 220:420] = 235  # its white interior
    canvas[180:300, 260:380] = marker_image_from_pattern(KANJI, 120)  # a kanji marker inside
    t = Tracker(cam, [MarkerSpec("hiro", HIRO), MarkerSpec("kanji", KANJI)])
    r = t.process(canvas)
    assert _all_finite(r)
    assert r.get("kanji") is not None and r.get("hiro") is None
    assert np.all(np.abs(r.get("kanji").corners - [320, 240]) < 62)


def test_glare_over_a_corner_keeps_the_marker_and_its_corners(camera, tracker) -> None:
    f = default_frame()
    glared = add_glare(np.array(f.image), f.corners[1] + [-4.0, 4.0], 11.0)
    m = tracker.process(glared).get("hiro")
    assert m is not None
    assert np.max(np.linalg.norm(m.corners - f.corners, axis=1)) < 2.0


@pytest.mark.parametrize("value", [0, 255, 100, 101, 37])
def test_constant_frames_have_no_markers(tracker, value) -> None:
    r = tracker.process(np.full((480, 640, 3), value, np.uint8))
    assert r.markers == ()


def test_noise_frames_have_no_markers(tracker) -> None:
    rng = np.random.default_rng(0)
    r = tracker.process(rng.integers(0, 256, (480, 640), dtype=np.uint8))
    assert r.markers == ()


# ---------------------------------------------------------------------- bad input
def test_four_channel_and_non_contiguous_frames_are_tracked(tracker) -> None:
    img = np.array(default_frame().image)
    bgra = cv2.cvtColor(img, cv2.COLOR_BGR2BGRA)
    wide = np.zeros((480, 700, 3), np.uint8)
    wide[:, :640] = img
    view = wide[:, :640]
    assert not view.flags.c_contiguous
    for frame in (bgra, view, img[..., :1]):
        assert tracker.process(frame).get("hiro") is not None


@pytest.mark.parametrize(
    ("frame", "match"),
    [
        (np.zeros((0, 0), np.uint8), "too small"),
        (np.zeros((480, 640), np.float32), "must be uint8"),
        (np.zeros((480, 640, 2), np.uint8), r"got shape \(480, 640, 2\)"),
        (np.zeros((240, 320, 3), np.uint8), r"frame is 320x240 but the camera is 640x480"),
        ([[1, 2], [3, 4]], "must be a numpy array"),
    ],
)
def test_bad_frames_raise_tracking_errors(tracker, frame, match) -> None:
    with pytest.raises(TrackingError, match=match):
        tracker.process(frame)


def test_bad_tracker_options_raise_config_errors(camera) -> None:
    spec = MarkerSpec("hiro", HIRO)
    with pytest.raises(ConfigError, match="unknown estimator 'pnp'"):
        Tracker(camera, [spec], estimator="pnp")
    with pytest.raises(ConfigError, match="threshold must be"):
        Tracker(camera, [spec], threshold="mean")
    with pytest.raises(ConfigError, match=r"threshold must be 0\.\.255, got 300"):
        Tracker(camera, [spec], threshold=300)
    with pytest.raises(ConfigError, match=r"repeated: \['hiro'\]"):
        Tracker(camera, [spec, spec])
    with pytest.raises(ConfigError, match="size_mm must be > 0"):
        MarkerSpec("x", HIRO, -3)
    with pytest.raises(ConfigError, match="non-empty string"):
        MarkerSpec("", HIRO)
    with pytest.raises(ConfigError, match=r"sequence of MarkerSpec \(e\.g\. \[spec\]\).*'hiro'"):
        Tracker(camera, spec)  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="sequence of MarkerSpec, got NoneType"):
        Tracker(camera, None)  # type: ignore[arg-type]


@pytest.mark.parametrize("ts", ["x", float("nan"), float("inf"), [0.1]])
def test_bad_timestamps_raise_config_errors(tracker, ts) -> None:
    with pytest.raises(ConfigError, match="timestamp_s must be a finite number"):
        tracker.process(np.array(default_frame().image), timestamp_s=ts)


def test_tracker_without_markers_returns_empty_results(camera) -> None:
    r = Tracker(camera, []).process(np.array(default_frame().image))
    assert r.markers == () and r.get("hiro") is None and r.camera is camera


# ---------------------------------------------------------------------- properties
@given(
    tilt=st.integers(0, 895).map(lambda v: v / 10),
    yaw=st.integers(-180, 180),
    dist=st.integers(120, 3000),
    dx=st.integers(-250, 250),
    dy=st.integers(-200, 200),
    noise=st.integers(0, 6),
)
@settings(max_examples=25)
def test_any_pose_gives_finite_results_and_found_markers_are_right(
    camera, tracker, tilt, yaw, dist, dx, dy, noise
) -> None:
    rot, tr = pose_at(tilt, yaw, dist)
    tr = tr + np.array([dx * tr[2] / camera.fx, dy * tr[2] / camera.fy, 0.0])
    f = render_marker_frame(
        camera, hiro_image(), rot, tr, noise_sigma=noise, seed=int(tilt), supersample=1
    )
    r = tracker.process(f.image)
    assert _all_finite(r)
    assert r.get("kanji") is None
    m = r.get("hiro")
    if m is not None:
        # Whatever is reported is the marker, not a neighbouring blob: its centre is within a
        # quarter of the marker's size of the true centre, and rotations are proper.
        side = np.linalg.norm(f.corners[1] - f.corners[0])
        assert np.linalg.norm(m.corners.mean(0) - f.corners.mean(0)) < 0.25 * max(side, 8.0)
        np.testing.assert_allclose(m.rotation @ m.rotation.T, np.eye(3), atol=1e-9)


# ---------------------------------------------------------------------- several markers
def test_two_markers_in_one_frame_are_told_apart(camera) -> None:
    rot_a, tr_a = pose_at(30.0, 20.0, 450.0, target=(-70.0, 0.0, 0.0))
    rot_b, tr_b = pose_at(30.0, 20.0, 450.0, target=(70.0, 0.0, 0.0))
    a = render_marker_frame(camera, hiro_image(), rot_a, tr_a, background="table", seed=1)
    kanji_img = marker_image_from_pattern(KANJI, 240)
    # The first frame is the second one's background: both markers, one frame.
    b = render_marker_frame(
        camera, kanji_img, rot_b, tr_b, background=a.image, noise_sigma=2.0, seed=2
    )
    r = Tracker(camera, [MarkerSpec("hiro", HIRO), MarkerSpec("kanji", KANJI)]).process(b.image)
    assert [m.name for m in r.markers] == ["hiro", "kanji"]
    assert np.max(np.linalg.norm(r.get("hiro").corners - a.corners, axis=1)) < 0.6
    assert np.max(np.linalg.norm(r.get("kanji").corners - b.corners, axis=1)) < 0.6


def test_a_marker_that_is_not_registered_is_not_reported(camera) -> None:
    rot, tr = pose_at(20.0, 0.0, 400.0)
    f = render_marker_frame(
        camera, marker_image_from_pattern(KANJI, 240), rot, tr, background="table", seed=3
    )
    assert Tracker(camera, [MarkerSpec("hiro", HIRO)]).process(f.image).markers == ()


@pytest.mark.parametrize("resolution", [32, 64])
def test_finer_templates_track_too(camera, resolution) -> None:
    fine = Pattern.from_image(hiro_image(), resolution=resolution)
    t = Tracker(camera, [MarkerSpec("hiro", fine), MarkerSpec("kanji", KANJI)])
    f = default_frame()
    m = t.process(np.array(f.image)).get("hiro")
    assert m is not None and m.confidence > 0.9
    assert np.max(np.linalg.norm(m.corners - f.corners, axis=1)) < 0.5


def test_automatic_thresholds_rescue_a_dim_frame(camera) -> None:
    # Lit at ~35 %: the paper is darker than AndAR's fixed threshold of 100, so the black border
    # merges with its surroundings; Otsu and the adaptive threshold follow the light.
    rot, tr = pose_at(25.0, 30.0, 400.0)
    f = render_marker_frame(camera, hiro_image(), rot, tr, noise_sigma=1.0, seed=4)
    dim = np.rint(f.image.astype(np.float64) * 0.35).astype(np.uint8)
    specs = [MarkerSpec("hiro", HIRO)]
    assert Tracker(camera, specs, threshold=100).process(dim).get("hiro") is None
    for mode in ("otsu", "adaptive"):
        m = Tracker(camera, specs, threshold=mode).process(dim).get("hiro")
        assert m is not None
        assert np.max(np.linalg.norm(m.corners - f.corners, axis=1)) < 0.6


def test_colour_mode_tells_apart_markers_that_look_the_same_in_grey() -> None:
    # Red (0, 0, 255) and green (0, 130, 0) have the same luma (~76): in grey both interiors
    # are flat (rejected for contrast); in colour, halves and a checkerboard correlate below
    # the cut-off.
    cam = CameraParams.from_fov(640, 480, 60.0)
    red, green = (0, 0, 255), (0, 130, 0)
    a_img = np.zeros((200, 200, 3), np.uint8)
    a_img[50:150, 50:100], a_img[50:150, 100:150] = red, green
    b_img = np.zeros((200, 200, 3), np.uint8)
    b_img[50:150, 50:150] = green
    b_img[50:100, 50:100], b_img[100:150, 100:150] = red, red
    a, b = Pattern.from_image(a_img), Pattern.from_image(b_img)
    assert max(b.match(a.image(j), "color")[0] for j in range(4)) < 0.4  # under the cut-off
    rot, tr = pose_at(20.0, 0.0, 400.0)
    specs = [MarkerSpec("a", a), MarkerSpec("b", b)]
    for img, name in ((a_img, "a"), (b_img, "b")):
        f = render_marker_frame(cam, img, rot, tr, noise_sigma=1.0, seed=5)
        colour = Tracker(cam, specs, match_mode="color").process(f.image)
        assert [m.name for m in colour.markers] == [name]
    assert Tracker(cam, specs, match_mode="gray").process(f.image).markers == ()
