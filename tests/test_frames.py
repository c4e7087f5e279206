"""andar_py.frames: declared sizes, limits before decoding, sample types, names, codec noise."""

from __future__ import annotations

import os
import struct
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from andar_py import frames, limits
from andar_py.errors import FormatError, printable_path

IMG = (np.random.default_rng(0).random((48, 64, 3)) * 255).astype(np.uint8)


def _latin1(folder: Path, name: str) -> str:
    """A path whose file name is ``name`` encoded in Latin-1 (not valid UTF-8)."""
    return os.fsdecode(os.fsencode(folder) + b"/" + name.encode("latin-1"))


@pytest.mark.parametrize("ext", ["png", "jpg", "bmp", "tif", "webp", "ppm"])
def test_every_accepted_format_declares_its_size_and_reads_as_bgr(tmp_path, ext) -> None:
    p = tmp_path / f"a.{ext}"
    assert cv2.imwrite(str(p), IMG)
    fmt, w, h = frames.declared_image_size(p.read_bytes())
    assert (w, h) == (64, 48) and fmt
    out = frames.read_image(p)
    assert out.shape == (48, 64, 3) and out.dtype == np.uint8


def test_grey_16_bit_and_float_images_become_8_bit(tmp_path) -> None:
    cv2.imwrite(str(tmp_path / "g.pgm"), IMG[..., 0])
    cv2.imwrite(str(tmp_path / "w.png"), IMG.astype(np.uint16) * 257)
    cv2.imwrite(str(tmp_path / "f.tif"), IMG.astype(np.float32) / 255.0)
    assert frames.read_image(tmp_path / "g.pgm").shape == (48, 64)
    np.testing.assert_array_equal(frames.read_image(tmp_path / "w.png"), IMG)
    np.testing.assert_array_equal(frames.read_image(tmp_path / "f.tif"), IMG)


def test_float_images_outside_0_1_are_refused_saying_what_is_accepted(tmp_path) -> None:
    cv2.imwrite(str(tmp_path / "f.tif"), IMG.astype(np.float32))
    with pytest.raises(FormatError, match=r"f\.tif: floating-point samples must lie in 0\.\.1"):
        frames.read_image(tmp_path / "f.tif")


def _jpeg_declaring(tmp_path: Path, w: int, h: int) -> Path:
    _, buf = cv2.imencode(".jpg", IMG)
    data = buf.tobytes()
    i = data.index(b"\xff\xc0")
    p = tmp_path / "big.jpg"
    p.write_bytes(data[: i + 5] + struct.pack(">HH", h, w) + data[i + 9 :])
    return p


def test_a_jpeg_declaring_20000x20000_is_refused_before_it_reaches_the_decoder(
    tmp_path, monkeypatch
) -> None:
    p = _jpeg_declaring(tmp_path, 20000, 20000)

    def no_decoding(*_a, **_k):
        raise AssertionError("the decoder was called")

    monkeypatch.setattr(cv2, "imdecode", no_decoding)
    with pytest.raises(FormatError, match=r"big\.jpg: a 20000x20000 frame .*MAX_FRAME_SIDE_PX"):
        frames.read_image(p)


def test_frames_past_the_pixel_limit_are_refused(tmp_path) -> None:
    side = int(np.sqrt(limits.MAX_FRAME_PIXELS)) + 16
    p = _jpeg_declaring(tmp_path, side, side)
    with pytest.raises(FormatError, match=r"MAX_FRAME_PIXELS"):
        frames.read_image(p)


def test_a_corrupt_png_is_one_format_error_and_nothing_on_stderr(tmp_path, capfd) -> None:
    _, buf = cv2.imencode(".png", IMG)
    data = bytearray(buf.tobytes())
    data[40] ^= 0xFF  # inside IDAT: libpng reports it on stderr
    (tmp_path / "bad.png").write_bytes(bytes(data))
    with pytest.raises(FormatError, match=r"bad\.png: a corrupt PNG file"):
        frames.read_image(tmp_path / "bad.png")
    assert capfd.readouterr().err == ""


def test_files_that_are_no_accepted_image_say_what_is_accepted(tmp_path) -> None:
    (tmp_path / "x.png").write_bytes(b"GIF89a not accepted")
    accepted = r"cannot read .*x\.png.*: not an image andar_py reads \(PNG, JPEG"
    with pytest.raises(FormatError, match=accepted):
        frames.read_image(tmp_path / "x.png")
    assert frames.declared_image_size(b"\x89PNG\r\n\x1a\n") == ("PNG", None, None)


def test_image_names_that_are_not_utf8_are_read(tmp_path) -> None:
    p = _latin1(tmp_path, "café.png")
    cv2.imencode(".png", IMG)[1].tofile(p)
    out = frames.read_image(p)
    assert out.shape == (48, 64, 3)
    assert printable_path(p).endswith("caf\\xe9.png")


def _video(path: str, n: int = 3) -> None:
    tmp = Path(os.path.dirname(path)) / "tmp_clip.avi"
    vw = cv2.VideoWriter(str(tmp), cv2.VideoWriter_fourcc(*"MJPG"), 5, (64, 48))
    for _ in range(n):
        vw.write(IMG)
    vw.release()
    os.rename(tmp, path)


def test_video_names_that_are_not_utf8_are_opened_through_a_link(tmp_path) -> None:
    p = _latin1(tmp_path, "café.avi")
    _video(p)
    with frames.Video(p) as v:
        got = list(v.frames())
        assert (v.width, v.height, v.frame_count) == (64, 48, 3)
        assert v._link_dir is not None
        link_dir = v._link_dir.name
    assert len(got) == 3 and got[0].shape == (48, 64, 3)
    assert not os.path.exists(link_dir)  # the temporary link is gone
    assert os.listdir(os.fsencode(tmp_path)) == ["café.avi".encode("latin-1")]


def test_a_broken_video_is_one_format_error_and_nothing_on_stderr(tmp_path, capfd) -> None:
    p = tmp_path / "broken.mp4"
    p.write_bytes(os.urandom(200))
    with pytest.raises(FormatError, match=r"cannot open video .*broken\.mp4"), frames.Video(p) as v:
        v.open()
    assert capfd.readouterr().err == ""


@given(data=st.binary(max_size=64))
def test_declared_sizes_of_arbitrary_bytes_never_raise(data) -> None:
    for prefix in (b"", b"\x89PNG\r\n\x1a\n", b"\xff\xd8\xff", b"BM", b"II*\x00", b"P6 "):
        got = frames.declared_image_size(prefix + data)
        assert got is None or (isinstance(got[0], str) and len(got) == 3)
