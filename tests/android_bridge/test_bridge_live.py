"""Latest-frame processing (drop, never queue) and the flat float[16] entry points."""

from __future__ import annotations

import threading

import cv2
import numpy as np
import pytest

from andar_py.bench.synth import default_camera, default_frame, marker_corners_3d
from andar_py.data import data_path
from andar_py.errors import ConfigError
from andar_py.geometry import gl_column_major, project_to_image
from andar_py.tracking import MarkerSpec, Pattern, Tracker
from android_bridge import frames, live
from android_bridge.intrinsics import DisplayTransform
from android_bridge.live import Bridge, LatestFrameProcessor

WAIT_S = 10.0  # s, generous upper bound for a thread hand-over (never a timing assumption)


class _Gate:
    """A process function that blocks on an event, so a test decides when a frame finishes."""

    def __init__(self) -> None:
        self.started = threading.Event()
        self.release = threading.Event()
        self.seen: list[object] = []

    def __call__(self, frame: object) -> object:
        self.seen.append(frame)
        self.started.set()
        if not self.release.wait(WAIT_S):
            raise RuntimeError("test never released the gate")
        return frame


def test_frames_arriving_while_busy_are_dropped_and_the_newest_is_processed_next() -> None:
    gate = _Gate()
    results: list[object] = []
    with LatestFrameProcessor(gate, on_result=results.append) as proc:
        assert proc.submit(1)
        assert gate.started.wait(WAIT_S)  # the worker holds frame 1
        for i in (2, 3, 4, 5):
            assert proc.submit(i)
        s = proc.stats
        assert (s.received, s.processed, s.dropped, s.pending, s.busy) == (5, 0, 3, 1, True)
        gate.release.set()
        assert proc.wait_idle(WAIT_S)
        s = proc.stats
        assert (s.received, s.processed, s.dropped, s.pending, s.busy) == (5, 2, 3, 0, False)
    assert gate.seen == [1, 5]
    assert results == [1, 5]
    assert proc.latest == 5


def test_counts_add_up_when_many_threads_submit_at_once() -> None:
    gate = _Gate()
    gate.release.set()  # never blocks: frames flow as fast as the threads hand them over
    proc = LatestFrameProcessor(gate).start()
    barrier = threading.Barrier(4)

    def feed(base: int) -> None:
        barrier.wait()
        for i in range(200):
            proc.submit(base + i)

    threads = [threading.Thread(target=feed, args=(k * 1000,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert proc.wait_idle(WAIT_S)
    proc.stop()
    s = proc.stats
    assert s.received == 800
    assert s.processed + s.failed + s.dropped + s.pending == 800
    assert s.processed == len(gate.seen) >= 1


def test_a_failing_frame_is_counted_and_the_worker_carries_on() -> None:
    errors: list[BaseException] = []

    def fragile(x: int) -> int:
        if x == 1:
            raise ValueError("bad frame")
        return x

    with LatestFrameProcessor(fragile, on_error=errors.append) as proc:
        proc.submit(1)
        assert proc.wait_idle(WAIT_S)
        proc.submit(2)
        assert proc.wait_idle(WAIT_S)
    s = proc.stats
    assert (s.processed, s.failed) == (1, 1)
    assert isinstance(proc.last_error, ValueError) and errors == [proc.last_error]
    assert proc.latest == 2


def test_stop_drops_the_waiting_frame_and_later_frames() -> None:
    gate = _Gate()
    proc = LatestFrameProcessor(gate).start()
    proc.submit("a")
    assert gate.started.wait(WAIT_S)
    proc.submit("b")  # waits in the mailbox
    gate.release.set()
    proc.stop(WAIT_S)
    assert not proc.running
    assert proc.submit("c") is False
    s = proc.stats
    assert s.received == 3 and s.processed + s.dropped == 3 and s.pending == 0
    assert "c" not in gate.seen


def test_submitted_buffers_are_copied_when_the_camera_may_reuse_them() -> None:
    gate = _Gate()
    bridge_like = LatestFrameProcessor(gate, prepare=live._copy_if_mutable)
    buf = bytearray(b"\x01" * 8)
    bridge_like.submit((buf, 2, 2))  # not started: stays in the mailbox
    buf[:] = b"\x02" * 8  # the camera overwrites its callback buffer
    gate.release.set()
    with bridge_like:
        assert bridge_like.wait_idle(WAIT_S)
    assert gate.seen[0][0] == b"\x01" * 8


def test_process_must_be_callable() -> None:
    with pytest.raises(ConfigError, match=r"process must be callable, got 'int'"):
        LatestFrameProcessor(3)  # type: ignore[arg-type]


# ------------------------------------------------------------------------------- the bridge


@pytest.fixture(scope="module")
def hiro_nv21() -> tuple[bytes, np.ndarray]:
    """The synthetic Hiro frame as an NV21 preview buffer (via OpenCV's BGR → I420)."""
    image = default_frame().image
    return frames.encode_bgr(np.ascontiguousarray(image), "nv21").tobytes(), image


@pytest.fixture(scope="module")
def hiro_spec() -> MarkerSpec:
    return MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), 80.0)


def test_tracking_a_raw_nv21_buffer_matches_tracking_the_bgr_frame(hiro_nv21, hiro_spec) -> None:
    data, image = hiro_nv21
    cam = default_camera()
    from_bgr = Tracker(cam, [hiro_spec]).process(image).get("hiro")
    gray = frames.decode_for_tracking(data, 640, 480, "nv21")
    from_nv21 = Tracker(cam, [hiro_spec]).process(gray).get("hiro")
    assert from_bgr is not None and from_nv21 is not None
    # Video-range Y (16..235) is an affine remap of BGR2GRAY; subpixel edges are insensitive.
    assert np.abs(from_nv21.corners - from_bgr.corners).max() < 0.5
    assert np.abs(from_nv21.corners - default_frame().corners).max() < 0.5


def test_process_nv21_returns_column_major_modelviews_and_projection(hiro_nv21) -> None:
    data, _ = hiro_nv21
    bridge = Bridge(markers={"hiro": data_path("patt.hiro")})
    mats = bridge.process_nv21(data, 640, 480)
    assert set(mats) == {"hiro"}
    mv = mats["hiro"]
    assert mv.dtype == np.float32 and mv.shape == (16,)
    P = bridge.projection
    assert P.dtype == np.float32 and P.shape == (16,)
    np.testing.assert_array_equal(P, gl_column_major(bridge.camera.gl_projection()))
    # What GL does with them: column-major float[16] → matrices → corners on the image.
    mvp = P.reshape(4, 4).T.astype(np.float64) @ mv.reshape(4, 4).T.astype(np.float64)
    clip = np.c_[marker_corners_3d(80.0), np.ones(4)] @ mvp.T
    ndc = clip[:, :2] / clip[:, 3:]
    ideal = np.c_[(ndc[:, 0] + 1) / 2 * 639, (1 - ndc[:, 1]) / 2 * 479]
    expected = bridge.camera.observed_to_ideal(default_frame().corners)
    assert np.abs(ideal - expected).max() < 0.5


def test_display_rotation_reaches_the_projection(hiro_nv21) -> None:
    data, _ = hiro_nv21
    plain = Bridge()
    cam = plain.camera
    for rotation, mirror in ((90, False), (270, True)):
        t = DisplayTransform(640, 480, rotation, mirror)
        bridge = Bridge(display=t, resize="exact")
        mv = bridge.process_nv21(data, 640, 480)["hiro"].reshape(4, 4).T.astype(np.float64)
        P = bridge.projection_matrix()
        got = project_to_image(
            t.clip_matrix(cam, viewport_exact=True) @ cam.gl_projection(viewport_exact=True) @ mv,
            marker_corners_3d(80.0),
            t.size,
        )
        clip = np.c_[marker_corners_3d(80.0), np.ones(4)] @ (P @ mv).T
        ndc = clip[:, :2] / clip[:, 3:]
        w2, h2 = t.size
        pix = np.c_[(ndc[:, 0] + 1) / 2 * (w2 - 1), (1 - ndc[:, 1]) / 2 * (h2 - 1)]
        ideal = t.apply_points(cam.observed_to_ideal(default_frame().corners))
        assert np.abs(pix - ideal).max() < 0.5
        assert np.abs(got - ideal).max() < 0.5
        assert np.allclose(bridge.projection, gl_column_major(P))


def test_buffers_of_another_size_use_the_rescaled_camera(hiro_nv21) -> None:
    _, image = hiro_nv21
    small = cv2.resize(np.ascontiguousarray(image), (320, 240), interpolation=cv2.INTER_AREA)
    data = frames.encode_bgr(small, "nv21").tobytes()
    bridge = Bridge()
    assert "hiro" in bridge.process_nv21(data, 320, 240)
    np.testing.assert_array_equal(
        bridge.projection_for(320, 240),
        gl_column_major(bridge.camera.resized(320, 240).gl_projection()),
    )
    aa = Bridge(resize="artoolkit").projection_for(320, 240)
    np.testing.assert_array_equal(
        aa, gl_column_major(bridge.camera.artoolkit_resized(320, 240).gl_projection())
    )


def test_module_level_entry_points_use_andars_defaults(hiro_nv21) -> None:
    data, _ = hiro_nv21
    try:
        live.configure()  # bundled camera_para.dat, Hiro 80 mm
        mats = live.process_nv21(data, 640, 480)
        assert list(mats) == ["hiro"]
        assert live.projection().shape == (16,)
        assert live.projection(320, 240).shape == (16,)
        assert live.process_nv21(bytes(640 * 480 * 3 // 2), 640, 480) == {}  # grey: no marker
    finally:
        live._default = None


def test_live_bridge_tracks_frames_from_a_camera_thread(hiro_nv21) -> None:
    data, _ = hiro_nv21
    got: list[dict[str, np.ndarray]] = []
    done = threading.Event()

    def on_result(mats: dict[str, np.ndarray]) -> None:
        got.append(mats)
        done.set()

    bridge = Bridge()
    with bridge.live(on_result) as proc:
        camera_thread = threading.Thread(target=proc.submit, args=((bytearray(data), 640, 480),))
        camera_thread.start()
        camera_thread.join()
        assert done.wait(WAIT_S)
        assert proc.wait_idle(WAIT_S)
    assert "hiro" in got[0] and proc.stats.processed == 1


def test_wrong_buffer_length_reaches_the_caller_as_format_error() -> None:
    with pytest.raises(frames.FormatError, match=r"must be 460800 bytes .* got 460799"):
        Bridge().process_nv21(bytes(460799), 640, 480)


def test_bad_bridge_options_raise_config_error() -> None:
    with pytest.raises(ConfigError, match=r"resize must be 'exact' or 'artoolkit', got 'nearest'"):
        Bridge(resize="nearest")
    with pytest.raises(ConfigError, match=r"camera must be a CameraParams or a camera file path"):
        Bridge(camera=42)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("markers", "message"),
    [
        ({"hiro": ("patt.hiro", "big")}, r"marker 'hiro': size_mm must be a number, got 'big'"),
        ({"hiro": 5}, r"marker 'hiro': pattern must be a Pattern or a pattern file path"),
        (5, r"markers must be a mapping .* got 'int'"),
    ],
)
def test_bad_markers_raise_config_error_naming_the_marker(markers: object, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        Bridge(markers=markers)  # type: ignore[arg-type]


def test_an_unusable_pattern_name_is_a_format_error_not_an_os_error() -> None:
    with pytest.raises(frames.FormatError, match=r"cannot read pattern file"):
        Bridge(markers={"hiro": "p" * 5000})


def test_a_bare_pattern_name_means_the_bundled_pattern() -> None:
    bridge = Bridge(markers={"kanji": ("patt.kanji", 60.0)})
    (spec,) = bridge.specs
    assert (spec.name, spec.size_mm) == ("kanji", 60.0)
    np.testing.assert_array_equal(spec.pattern.data, Pattern.load(data_path("patt.kanji")).data)


def test_package_exports_resolve_lazily() -> None:
    import android_bridge

    assert android_bridge.Bridge is Bridge
    assert android_bridge.decode_for_tracking is frames.decode_for_tracking
    assert "DisplayTransform" in dir(android_bridge)
    with pytest.raises(AttributeError, match="no attribute 'Nope'"):
        _ = android_bridge.Nope


def test_process_planes_tracks_a_strided_yuv_420_888_image(hiro_nv21) -> None:
    data, _ = hiro_nv21
    rs = 672  # row stride > width, as camera2 pads rows
    flat = np.frombuffer(data, np.uint8)
    ybuf = np.zeros(rs * 480, np.uint8)
    ybuf.reshape(480, rs)[:, :640] = flat[: 640 * 480].reshape(480, 640)
    cbuf = np.zeros(rs * 240, np.uint8)
    cbuf.reshape(240, rs)[:, :640] = flat[640 * 480 :].reshape(240, 640)
    planes = [frames.Plane(ybuf, rs, 1), frames.Plane(cbuf[1:], rs, 2), frames.Plane(cbuf, rs, 2)]
    bridge = Bridge()
    got = bridge.process_planes(planes, 640, 480)
    bridge.reset()
    ref = bridge.process_nv21(data, 640, 480)
    np.testing.assert_array_equal(got["hiro"], ref["hiro"])


# ------------------------------------------------------------------ failures never go silent


def _balanced(s: live.LiveStats) -> bool:
    return s.received == s.processed + s.failed + s.dropped + s.pending + s.in_progress


def test_an_on_error_that_raises_is_counted_and_the_worker_carries_on() -> None:
    def fragile(x: int) -> int:
        if x == 1:
            raise ValueError("bad frame")
        return x

    def broken_handler(exc: BaseException) -> None:
        raise RuntimeError("handler bug")

    with LatestFrameProcessor(fragile, on_error=broken_handler) as proc:
        proc.submit(1)
        assert proc.wait_idle(WAIT_S)
        assert proc.running
        assert isinstance(proc.last_error, RuntimeError)
        proc.submit(2)
        assert proc.wait_idle(WAIT_S)
        s = proc.stats
    assert (s.processed, s.failed, s.callback_errors, s.busy) == (1, 1, 1, False)
    assert _balanced(s) and proc.latest == 2


def test_an_on_result_that_raises_keeps_the_frame_processed() -> None:
    def broken(result: int) -> None:
        raise ValueError("consumer bug")

    with LatestFrameProcessor(lambda x: x, on_result=broken) as proc:
        proc.submit(7)
        assert proc.wait_idle(WAIT_S)
        s = proc.stats
        assert proc.running
    assert (s.processed, s.failed, s.callback_errors) == (1, 0, 1) and _balanced(s)
    assert isinstance(proc.last_error, ValueError) and proc.latest == 7


@pytest.mark.parametrize("fatal", [SystemExit, KeyboardInterrupt])
@pytest.mark.parametrize("where", ["process", "on_error", "on_result"])
def test_a_fatal_exception_ends_the_worker_with_the_counts_intact(fatal, where) -> None:
    gate = _Gate()
    errors: list[BaseException] = []

    def process(x: int) -> int:
        gate(x)
        if x == 1 and where in ("process", "on_error"):
            raise fatal() if where == "process" else ValueError("bad frame")
        return x

    def on_error(exc: BaseException) -> None:
        errors.append(exc)
        if where == "on_error":
            raise fatal()

    def on_result(x: int) -> None:
        if where == "on_result":
            raise fatal()

    proc = LatestFrameProcessor(process, on_error=on_error, on_result=on_result).start()
    proc.submit(1)
    assert gate.started.wait(WAIT_S)
    proc.submit(2)  # waits in the mailbox while frame 1 is processed
    gate.release.set()
    assert proc.wait_idle(WAIT_S)  # the worker ended: nothing pending, nothing in progress
    assert not proc.running
    s = proc.stats
    assert (s.received, s.pending, s.busy, s.dropped) == (2, 0, False, 1)
    assert s.processed + s.failed == 1 and _balanced(s)
    assert isinstance(proc.fatal_error, fatal)
    assert proc.submit(3) is False and _balanced(proc.stats)  # dropped, counted
    assert proc.stop(WAIT_S)
    proc.start()  # a new worker; the fatal error is cleared
    assert proc.running and proc.fatal_error is None
    proc.submit(4)
    assert proc.wait_idle(WAIT_S)
    assert 4 in gate.seen and _balanced(proc.stats)
    proc.stop(WAIT_S)


def test_counts_stay_balanced_whatever_the_callbacks_raise() -> None:
    rng = np.random.default_rng(15)
    kinds = [None, ValueError, SystemExit, KeyboardInterrupt]
    for _trial in range(20):
        plan = {i: kinds[k] for i, k in enumerate(rng.integers(0, 4, size=3))}

        def process(x: int, plan=plan) -> int:
            if plan[0] is not None and x % 3 == 0:
                raise plan[0]()
            return x

        def on_error(exc: BaseException, plan=plan) -> None:
            if plan[1] is not None:
                raise plan[1]()

        def on_result(x: int, plan=plan) -> None:
            if plan[2] is not None and x % 2:
                raise plan[2]()

        proc = LatestFrameProcessor(process, on_error=on_error, on_result=on_result).start()
        for i in range(30):
            proc.submit(i)
            assert _balanced(proc.stats)
        assert proc.wait_idle(WAIT_S)
        proc.stop(WAIT_S)
        s = proc.stats
        assert _balanced(s) and s.received == 30 and not s.busy and s.pending == 0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"on_result": 5}, r"on_result must be callable or None, got 'int'"),
        ({"on_error": "log"}, r"on_error must be callable or None, got 'str'"),
        ({"prepare": [1]}, r"prepare must be callable or None"),
        ({"name": 3}, r"name must be a string"),
    ],
)
def test_processor_options_are_checked_at_construction(kwargs, match) -> None:
    with pytest.raises(ConfigError, match=match):
        LatestFrameProcessor(lambda x: x, **kwargs)


@pytest.mark.parametrize("timeout", ["1", -1.0, float("nan"), [1]])
def test_bad_timeouts_raise_config_error(timeout) -> None:
    proc = LatestFrameProcessor(lambda x: x)
    with pytest.raises(ConfigError, match="timeout must be"):
        proc.stop(timeout)
    with pytest.raises(ConfigError, match="timeout must be"):
        proc.wait_idle(timeout)


def test_a_live_item_that_is_not_a_frame_fails_as_a_format_error() -> None:
    errors: list[BaseException] = []
    with Bridge().live(on_error=errors.append) as proc:
        proc.submit("not a frame")  # type: ignore[arg-type]
        assert proc.wait_idle(WAIT_S)
    assert proc.stats.failed == 1
    assert isinstance(errors[0], frames.FormatError)
    assert "must be (buffer, width, height)" in str(errors[0])


@pytest.mark.parametrize(
    ("kwargs", "key", "match"),
    [
        ({"near": "x"}, "near", r"Bridge: near must be a finite number of mm, got 'x'"),
        ({"far": np.float64(-700.0)}, "far", r"Bridge: far \(-700\.0\) must be > near \(50\.0\)"),
        ({"near": 0}, "near", r"Bridge: near must be > 0 mm"),
        ({"far": float("inf")}, "far", r"far must be a finite number"),
        ({"bogus": 1}, "bogus", r"Bridge: unknown option 'bogus' \(Bridge takes display, near"),
        ({"display": (640, 480)}, "display", r"display must be a DisplayTransform or None"),
        ({"resize": ["exact"]}, "resize", r"resize must be 'exact' or 'artoolkit'"),
    ],
)
def test_bridge_options_are_checked_at_construction_naming_the_option(kwargs, key, match) -> None:
    with pytest.raises(ConfigError, match=match) as info:
        Bridge(**kwargs)
    assert info.value.key == key


def test_tracker_options_reach_the_tracker_and_bad_values_fail_at_construction() -> None:
    assert Bridge(min_confidence=0.7).tracker_for(640, 480).min_confidence == 0.7
    with pytest.raises(ConfigError, match=r"unknown estimator 'nonsense'"):
        Bridge(estimator="nonsense")


@pytest.mark.parametrize("size", [("640", 480), (640.0, 480), (0, 480), (None, 1), (True, 480)])
def test_bridge_per_size_calls_refuse_sizes_that_are_not_positive_ints(size) -> None:
    bridge = Bridge()
    for call in (bridge.tracker_for, bridge.projection_for, bridge.camera_for):
        with pytest.raises(ConfigError, match=r"buffer (width|height) must be a positive integer"):
            call(*size)
