"""Android camera buffers: layouts, BT.601 video-range colour, zero-copy grey, validation."""

from __future__ import annotations

from importlib.metadata import entry_points

import cv2
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from android_bridge import frames
from android_bridge.frames import FormatError, Plane, YuvFormat

W, H = 64, 48


def _blocky_bgr(w: int = W, h: int = H, seed: int = 0) -> np.ndarray:
    """(h, w, 3) uint8 BGR constant over 2x2 blocks, so 4:2:0 subsampling loses nothing."""
    rng = np.random.default_rng(seed)
    # Stay inside the video-range gamut so that YUV → BGR does not clip.
    small = rng.integers(20, 236, (h // 2, w // 2, 3), dtype=np.uint8)
    return np.repeat(np.repeat(small, 2, axis=0), 2, axis=1)


def _opencv_planes(bgr: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Y, U, V planes of ``bgr`` via OpenCV's COLOR_BGR2YUV_I420."""
    h, w = bgr.shape[:2]
    i420 = cv2.cvtColor(bgr, cv2.COLOR_BGR2YUV_I420).reshape(-1)
    n, c = w * h, (w // 2) * (h // 2)
    return (
        i420[:n].reshape(h, w),
        i420[n : n + c].reshape(h // 2, w // 2),
        i420[n + c :].reshape(h // 2, w // 2),
    )


def _opencv_buffer(bgr: np.ndarray, fmt: str) -> np.ndarray:
    """A packed buffer built from OpenCV's own BGR → YUV conversions (independent of frames.py)."""
    if fmt == "yv12":
        return cv2.cvtColor(bgr, cv2.COLOR_BGR2YUV_YV12).reshape(-1)
    if fmt == "i420":
        return cv2.cvtColor(bgr, cv2.COLOR_BGR2YUV_I420).reshape(-1)
    y, u, v = _opencv_planes(bgr)
    chroma = np.dstack([v, u] if fmt == "nv21" else [u, v])
    return np.concatenate([y.ravel(), chroma.ravel()])


@pytest.mark.parametrize("fmt", ["nv21", "nv12", "yv12", "i420"])
def test_bgr_to_yuv_and_back_stays_within_two_levels(fmt: str) -> None:
    bgr = _blocky_bgr()
    buf = _opencv_buffer(bgr, fmt)
    out = frames.to_bgr(buf, W, H, fmt)
    assert out.shape == (H, W, 3) and out.dtype == np.uint8
    assert int(np.abs(out.astype(int) - bgr).max()) <= 2
    rgb = frames.to_rgb(buf.tobytes(), W, H, fmt)
    np.testing.assert_array_equal(rgb, out[..., ::-1])


@pytest.mark.parametrize("fmt", ["nv21", "nv12", "yv12", "i420"])
def test_encode_bgr_matches_opencv_layouts(fmt: str) -> None:
    bgr = _blocky_bgr(seed=3)
    np.testing.assert_array_equal(frames.encode_bgr(bgr, fmt), _opencv_buffer(bgr, fmt))


@pytest.mark.parametrize("fmt", ["nv21", "nv12", "yv12", "i420"])
def test_gray_is_a_view_of_the_y_plane(fmt: str) -> None:
    buf = _opencv_buffer(_blocky_bgr(), fmt)
    gray = frames.to_gray(buf, W, H, fmt)
    assert gray.shape == (H, W) and gray.dtype == np.uint8
    assert np.shares_memory(gray, buf)
    np.testing.assert_array_equal(gray, buf[: W * H].reshape(H, W))


def test_gray_of_a_bytes_buffer_is_a_view_of_those_bytes() -> None:
    data = bytearray(frames.encode_bgr(_blocky_bgr()).tobytes())
    gray = frames.nv21_to_gray(data, W, H)
    data[5] = 250 if data[5] != 250 else 251
    assert gray[0, 5] == data[5]  # the view sees the caller's buffer


def test_nv21_chroma_for_the_gpu_is_a_view_in_vu_order() -> None:
    buf = frames.encode_bgr(_blocky_bgr(), "nv21")
    img = frames.parse(buf, W, H, "nv21")
    uv, order = img.interleaved_chroma()
    assert order == "vu" and uv.shape == (H // 2, W // 2, 2)
    assert np.shares_memory(uv, buf)
    np.testing.assert_array_equal(uv.reshape(-1), buf[W * H :])


@pytest.mark.parametrize(
    ("y", "u", "v", "bgr"),
    [
        (16, 128, 128, (0, 0, 0)),  # video-range black
        (235, 128, 128, (255, 255, 255)),  # video-range white
        (126, 128, 128, (128, 128, 128)),  # mid grey: 1.164 * (126 - 16) = 128
        (81, 90, 240, (0, 0, 255)),  # BT.601 red
    ],
)
def test_conversion_is_bt601_video_range(y: int, u: int, v: int, bgr: tuple[int, ...]) -> None:
    buf = np.concatenate([np.full(4, y, np.uint8), np.array([v, u], np.uint8)])
    out = frames.nv21_to_bgr(buf, 2, 2)
    assert np.abs(out[0, 0].astype(int) - np.array(bgr)).max() <= 1


def test_yv12_with_android_strides_decodes_like_the_unpadded_layout() -> None:
    # QCIF: width 176 → y_stride 176, c_stride ALIGN(88, 16) = 96 (ImageFormat.YV12).
    w, h = 176, 144
    ys, cs = frames.yv12_strides(w)
    assert (ys, cs) == (176, 96)
    bgr = _blocky_bgr(w, h, seed=1)
    y, u, v = _opencv_planes(bgr)
    padded = np.zeros(ys * h + 2 * cs * (h // 2), np.uint8)
    padded[: ys * h].reshape(h, ys)[:, :w] = y
    padded[ys * h : ys * h + cs * h // 2].reshape(h // 2, cs)[:, : w // 2] = v
    padded[ys * h + cs * h // 2 :].reshape(h // 2, cs)[:, : w // 2] = u
    np.testing.assert_array_equal(
        frames.to_bgr(padded, w, h, "yv12"),
        frames.to_bgr(_opencv_buffer(bgr, "yv12"), w, h, "yv12"),
    )
    assert np.shares_memory(frames.to_gray(padded, w, h, "yv12"), padded)


def test_yv12_strides_equal_the_packed_layout_for_widths_multiple_of_32() -> None:
    assert frames.yv12_strides(640) == (640, 320)
    assert frames.yv12_strides(720) == (720, 368)


def _strided_nv21_planes(bgr: np.ndarray, row_pad: int, order: str = "vu"):
    """YUV_420_888 planes as Android exposes an NV21 (or NV12) block: row stride W + row_pad,
    U and V pixel stride 2, two views one byte apart of the same interleaved memory."""
    h, w = bgr.shape[:2]
    y, u, v = _opencv_planes(bgr)
    rs = w + row_pad
    ybuf = np.zeros(rs * h, np.uint8)
    ybuf.reshape(h, rs)[:, :w] = y
    cbuf = np.zeros(rs * (h // 2), np.uint8)
    rows = cbuf.reshape(h // 2, rs)
    first, second = (v, u) if order == "vu" else (u, v)
    rows[:, 0:w:2] = first
    rows[:, 1:w:2] = second
    # Android's plane buffers do not pad the last row: length rs * (rows - 1) + 2 * (cols - 1) + 1.
    clen = rs * (h // 2 - 1) + 2 * (w // 2 - 1) + 1
    if order == "vu":
        vplane, uplane = cbuf[:clen], cbuf[1 : clen + 1]
    else:
        uplane, vplane = cbuf[:clen], cbuf[1 : clen + 1]
    return ybuf, uplane, vplane, rs


@pytest.mark.parametrize("order", ["vu", "uv"])
def test_strided_yuv_420_888_with_interleaved_chroma_converts_without_copies(order: str) -> None:
    bgr = _blocky_bgr(seed=2)
    ybuf, uplane, vplane, rs = _strided_nv21_planes(bgr, row_pad=16, order=order)
    img = frames.from_planes([Plane(ybuf, rs, 1), Plane(uplane, rs, 2), Plane(vplane, rs, 2)], W, H)
    gray = img.gray()
    assert np.shares_memory(gray, ybuf) and gray.strides == (rs, 1)
    uv, got_order = img.interleaved_chroma()
    assert got_order == order and np.shares_memory(uv, uplane)
    ref = frames.to_bgr(
        _opencv_buffer(bgr, "nv21" if order == "vu" else "nv12"),
        W,
        H,
        "nv21" if order == "vu" else "nv12",
    )
    np.testing.assert_array_equal(img.bgr(), ref)
    assert int(np.abs(img.bgr().astype(int) - bgr).max()) <= 2


def test_planar_yuv_420_888_from_bytes_matches_i420() -> None:
    bgr = _blocky_bgr(seed=4)
    y, u, v = _opencv_planes(bgr)
    rs_y, rs_c = W + 8, W // 2 + 24

    def padded(plane: np.ndarray, rs: int) -> bytes:
        rows, cols = plane.shape
        buf = np.zeros(rs * rows, np.uint8)
        buf.reshape(rows, rs)[:, :cols] = plane
        return buf[: rs * (rows - 1) + cols].tobytes()  # last row unpadded, as Android

    img = frames.from_planes(
        [(padded(y, rs_y), rs_y, 1), (padded(u, rs_c), rs_c, 1), (padded(v, rs_c), rs_c, 1)], W, H
    )
    np.testing.assert_array_equal(
        img.bgr(), frames.to_bgr(_opencv_buffer(bgr, "i420"), W, H, "i420")
    )
    np.testing.assert_array_equal(img.rgb(), img.bgr()[..., ::-1])


@given(
    w2=st.integers(1, 24),
    h2=st.integers(1, 16),
    pad_y=st.integers(0, 33),
    pad_c=st.integers(0, 17),
    interleaved=st.booleans(),
    seed=st.integers(0, 2**16),
)
def test_yuv_420_888_decodes_like_packed_i420_for_any_strides(
    w2: int, h2: int, pad_y: int, pad_c: int, interleaved: bool, seed: int
) -> None:
    w, h = 2 * w2, 2 * h2
    bgr = _blocky_bgr(w, h, seed)
    y, u, v = _opencv_planes(bgr)
    rs_y = w + pad_y
    ybuf = np.zeros(rs_y * h, np.uint8)
    ybuf.reshape(h, rs_y)[:, :w] = y
    if interleaved:
        rs_c = w + pad_c
        c = np.zeros(rs_c * (h // 2) + 1, np.uint8)
        c[: rs_c * (h // 2)].reshape(h // 2, rs_c)[:, 0:w:2] = u
        c[: rs_c * (h // 2)].reshape(h // 2, rs_c)[:, 1:w:2] = v
        planes = [Plane(ybuf, rs_y, 1), Plane(c, rs_c, 2), Plane(c[1:], rs_c, 2)]
    else:
        rs_c = w // 2 + pad_c
        ub = np.zeros(rs_c * (h // 2), np.uint8)
        vb = np.zeros(rs_c * (h // 2), np.uint8)
        ub.reshape(h // 2, rs_c)[:, : w // 2] = u
        vb.reshape(h // 2, rs_c)[:, : w // 2] = v
        planes = [Plane(ybuf, rs_y, 1), Plane(ub, rs_c, 1), Plane(vb, rs_c, 1)]
    img = frames.from_planes(planes, w, h)
    np.testing.assert_array_equal(img.gray(), y)
    np.testing.assert_array_equal(
        img.bgr(), frames.to_bgr(_opencv_buffer(bgr, "i420"), w, h, "i420")
    )


def test_decode_for_tracking_is_the_registered_raw_frame_decoder() -> None:
    (ep,) = [e for e in entry_points(group="andar.raw_frame_decoders") if e.name == "yuv"]
    decode = ep.load()
    assert decode is frames.decode_for_tracking
    buf = frames.encode_bgr(_blocky_bgr(), "nv12").tobytes()
    gray = decode(buf, W, H, "nv12")
    np.testing.assert_array_equal(gray, np.frombuffer(buf, np.uint8)[: W * H].reshape(H, W))
    with pytest.raises(FormatError, match=r"NV12 buffer for 64x48 must be 4608 bytes.*got 4607"):
        decode(buf[:-1], W, H, "nv12")


# ------------------------------------------------------------------------------------ errors


@pytest.mark.parametrize(
    ("fmt", "pattern"),
    [
        (
            "nv21",
            r"NV21 buffer for 64x48 must be 4608 bytes \(3072 Y \+ 1536 interleaved VU\), got 4600",
        ),
        (
            "i420",
            r"I420 buffer for 64x48 must be 4608 bytes \(3072 Y \+ 768 U \+ 768 V\), got 4600",
        ),
        ("yv12", r"YV12 buffer for 64x48 must be 4608 bytes \(unpadded\) or 4608 bytes.*got 4600"),
    ],
)
def test_wrong_length_names_expected_and_actual_sizes(fmt: str, pattern: str) -> None:
    with pytest.raises(FormatError, match=pattern):
        frames.parse(bytes(4600), W, H, fmt)


def test_yv12_wrong_length_names_the_android_padded_size() -> None:
    with pytest.raises(FormatError, match=r"38016 bytes \(unpadded\) or 39168 bytes"):
        frames.parse(bytes(100), 176, 144, "yv12")


@pytest.mark.parametrize(
    ("width", "height", "pattern"),
    [
        (63, 48, r"width must be even.*got 63"),
        (64, 47, r"height must be even.*got 47"),
        (0, 48, r"width must be positive, got 0"),
        (64, -2, r"height must be positive, got -2"),
        (64.0, 48, r"width must be an int, got 64\.0"),
        (True, 48, r"width must be an int, got True"),
    ],
)
def test_bad_frame_sizes_raise_format_error(width, height, pattern: str) -> None:
    with pytest.raises(FormatError, match=pattern):
        frames.parse(bytes(4608), width, height)


def test_wrong_dtype_raises_format_error() -> None:
    with pytest.raises(FormatError, match=r"NV21 buffer must be uint8, got dtype 'int16'"):
        frames.parse(np.zeros(4608, np.int16), W, H)
    with pytest.raises(FormatError, match=r"must be bytes, bytearray, memoryview.*got 'list'"):
        frames.parse([0] * 4608, W, H)  # type: ignore[arg-type]


def test_unknown_format_raises_format_error() -> None:
    with pytest.raises(FormatError, match=r"unknown YUV format 'nv16'"):
        frames.parse(bytes(4608), W, H, "nv16")
    assert YuvFormat.parse("NV21") is YuvFormat.NV21


def test_plane_too_short_names_needed_and_actual_sizes() -> None:
    y = np.zeros(W * H, np.uint8)
    c = np.zeros(W * H // 2, np.uint8)
    need = 80 * (H // 2 - 1) + 2 * (W // 2 - 1) + 1
    with pytest.raises(
        FormatError,
        match=rf"U plane for 24 rows x 32 samples \(row_stride 80, pixel_stride 2\) needs at least "
        rf"{need} bytes, got {c.size}",
    ):
        frames.from_planes([(y, W, 1), (c, 80, 2), (c, 80, 2)], W, H)


def test_row_stride_shorter_than_a_row_raises() -> None:
    y = np.zeros(W * H, np.uint8)
    c = np.zeros(W * H, np.uint8)
    with pytest.raises(
        FormatError,
        match=r"V plane row_stride 40 is shorter than a row of 32 samples at "
        r"pixel_stride 2 \(63 bytes\)",
    ):
        frames.from_planes([(y, W, 1), (c, W, 2), (c, 40, 2)], W, H)
    with pytest.raises(FormatError, match=r"Y plane row_stride must be a positive int, got 0"):
        frames.from_planes([(y, 0, 1), (c, W, 2), (c, W, 2)], W, H)


def test_y_plane_pixel_stride_must_be_one() -> None:
    y = np.zeros(2 * W * H, np.uint8)
    c = np.zeros(W * H, np.uint8)
    with pytest.raises(FormatError, match=r"Y plane pixel_stride must be 1.*got 2"):
        frames.from_planes([(y, 2 * W, 2), (c, W, 2), (c, W, 2)], W, H)


def test_plane_count_must_be_three() -> None:
    with pytest.raises(FormatError, match=r"needs 3 planes \(Y, U, V\), got 2"):
        frames.from_planes([(bytes(W * H), W, 1), (bytes(W * H), W, 2)], W, H)
    with pytest.raises(FormatError, match=r"needs 3 planes \(Y, U, V\), got 'int'"):
        frames.from_planes(3, W, H)  # type: ignore[arg-type]


# ------------------------------------------------------------------------------- GPU path


@pytest.fixture(scope="module")
def xoom_renderer(gl_context):
    """One renderer for the module (building one per test would only cost time)."""
    from andar_py.render import Renderer

    with Renderer(device="xoom", size=(640, 480), ctx=gl_context) as r:
        yield r


def _bt601_bilinear_chroma(img: frames.YuvImage) -> np.ndarray:
    """Float BGR reference for the GPU path: chroma upsampled bilinearly (what LINEAR sampling of
    the half-size LUMINANCE_ALPHA texture at full-size pixel centres does), BT.601 video range."""
    h, w = img.height, img.width

    def up(p: np.ndarray) -> np.ndarray:
        return cv2.resize(p.astype(np.float32), (w, h), interpolation=cv2.INTER_LINEAR)

    yy = 1.164383 * (img.y.astype(np.float32) - 16.0)
    cb, cr = up(img.u) - 128.0, up(img.v) - 128.0
    bgr = np.dstack([yy + 2.017232 * cb, yy - 0.391762 * cb - 0.812968 * cr, yy + 1.596027 * cr])
    return np.clip(bgr, 0.0, 255.0)


@pytest.mark.gl
@pytest.mark.parametrize("fmt", ["nv21", "nv12", "i420"])
def test_yuv_planes_render_the_same_background_as_the_bgr_frame(
    gl, xoom_renderer, fmt: str
) -> None:
    from andar_py.bench.synth import default_camera, default_frame
    from andar_py.render import YuvPlanes
    from andar_py.scene import Scene
    from andar_py.tracking import TrackingResult

    cam = default_camera()
    bgr = np.ascontiguousarray(default_frame().image)
    buf = frames.encode_bgr(bgr, fmt)
    img = frames.parse(buf, 640, 480, fmt)
    planes = frames.to_yuv_planes(img)
    assert isinstance(planes, YuvPlanes)
    assert planes.order == ("vu" if fmt == "nv21" else "uv")
    if fmt != "i420":
        assert np.shares_memory(planes.uv, buf) and np.shares_memory(planes.y, buf)
    empty = TrackingResult((), 640, 480, 0.0, cam)
    scene = Scene.from_dict({"objects": []})
    from_yuv = xoom_renderer.render(scene, planes, empty, camera=cam).image.astype(float)
    from_bgr = xoom_renderer.render(scene, img.bgr(), empty, camera=cam).image.astype(float)
    # Against the same conversion on the CPU (bilinear chroma, float BT.601): a level or two.
    exact = np.abs(from_yuv - _bt601_bilinear_chroma(img))
    assert float(exact.mean()) < 1.0 and float(exact.max()) <= 3.0
    # Against OpenCV's conversion, which repeats each chroma sample over its 2x2 block: the
    # same on average, apart at sharp colour edges only.
    diff = np.abs(from_yuv - from_bgr)
    assert float(diff.mean()) < 1.0 and float(np.percentile(diff, 99)) <= 4.0


def test_memoryviews_and_2d_arrays_are_accepted_without_copies() -> None:
    buf = frames.encode_bgr(_blocky_bgr(), "nv21")
    mv = memoryview(buf.tobytes())
    np.testing.assert_array_equal(frames.nv21_to_gray(mv, W, H), buf[: W * H].reshape(H, W))
    two_d = buf.reshape(H * 3 // 2, W)
    gray = frames.to_gray(two_d, W, H)
    assert np.shares_memory(gray, two_d)
    np.testing.assert_array_equal(frames.to_bgr(two_d, W, H), frames.to_bgr(buf, W, H))


def test_a_non_contiguous_array_is_copied_once_and_still_decodes() -> None:
    buf = frames.encode_bgr(_blocky_bgr(), "nv21")
    strided = np.zeros(2 * buf.size, np.uint8)
    strided[::2] = buf
    img = frames.parse(strided[::2], W, H)
    assert not np.shares_memory(img.gray(), strided)  # the documented unavoidable copy
    np.testing.assert_array_equal(img.bgr(), frames.to_bgr(buf, W, H))


def test_strided_yuv_420_888_gives_gpu_planes_without_copies() -> None:
    bgr = _blocky_bgr(seed=5)
    ybuf, uplane, vplane, rs = _strided_nv21_planes(bgr, row_pad=16, order="vu")
    img = frames.from_planes([(ybuf, rs, 1), (uplane, rs, 2), (vplane, rs, 2)], W, H)
    planes = img.yuv_planes()
    assert planes.order == "vu" and planes.uv.shape == (H // 2, W // 2, 2)
    assert np.shares_memory(planes.y, ybuf) and np.shares_memory(planes.uv, vplane)
    y, u, v = _opencv_planes(bgr)
    np.testing.assert_array_equal(planes.y, y)
    np.testing.assert_array_equal(planes.uv[..., 0], v)
    np.testing.assert_array_equal(planes.uv[..., 1], u)
