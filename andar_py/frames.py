"""Camera frames from files: images checked by their declared size and decoded from memory,
and videos read frame by frame.

What is accepted (``andar track`` and ``andar render --frame`` read frames through here):

- **images** — PNG, JPEG, BMP, TIFF (classic, not BigTIFF), WebP and PNM/PGM/PPM, recognised by
  their first bytes, whatever their name; 8-bit and 16-bit integer samples (16-bit scaled to
  8-bit by ``/ 257``), or floating-point samples in 0..1 (scaled by 255; any other float range,
  NaN or infinity is refused); grey, grey + alpha, BGR or BGRA (alpha dropped). The size the
  file *declares* is checked against :data:`~andar_py.limits.MAX_FRAME_SIDE_PX` and
  :data:`~andar_py.limits.MAX_FRAME_PIXELS` before anything is decoded, and the file against
  :data:`~andar_py.limits.MAX_IMAGE_FILE_BYTES` before it is read whole.
- **videos** — any container OpenCV's FFmpeg backend opens; the frame size is checked against
  the same limits before the first frame is decoded.

File names are never handed to a decoder as text that is not valid UTF-8: images are read as
bytes (any name works), and a video whose name is not valid UTF-8 (a Latin-1 ``café.mp4``) is
opened through a temporary link with an ASCII name. While a codec runs, what libpng, libjpeg,
FFmpeg or OpenCV print on the process's standard error is captured (file descriptor 2 is
redirected), so a corrupt file gives one :class:`~andar_py.errors.FormatError` naming it, with
the codec's first line quoted, instead of native noise. (The capture is process-wide for its
duration: another thread's writes to fd 2 in that window land in it too.)

Frames come out as (H, W) uint8 grey or (H, W, 3) uint8 BGR, origin top-left.
"""

from __future__ import annotations

import contextlib
import os
import struct
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from . import limits
from ._io import brief, read_limited
from .errors import FormatError, printable_path

__all__ = [
    "ACCEPTED_IMAGES",
    "IMAGE_SUFFIXES",
    "RAW_SUFFIXES",
    "VIDEO_SUFFIXES",
    "Video",
    "check_frame_size",
    "declared_image_size",
    "is_image_file",
    "read_image",
    "to_uint8",
]

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".pgm", ".ppm", ".pnm")
VIDEO_SUFFIXES = (".mp4", ".avi", ".mov", ".mkv", ".webm", ".m4v", ".mpg", ".mpeg")
RAW_SUFFIXES = (".nv21", ".nv12", ".yv12", ".i420", ".yuv", ".raw", ".bin")
ACCEPTED_IMAGES = (
    "PNG, JPEG, BMP, TIFF, WebP or PNM with 8- or 16-bit samples, or float samples in 0..1"
)
_NATIVE_LOG_BYTES = 4096  # of a codec's captured output, kept for the error message


# ---------------------------------------------------------------------- declared sizes
def _png(data: bytes) -> tuple[int, int] | None:
    if len(data) >= 24 and data[12:16] == b"IHDR":
        return struct.unpack(">II", data[16:24])
    return None


_JPEG_SOF = {0xC0, 0xC1, 0xC2, 0xC3, 0xC5, 0xC6, 0xC7, 0xC9, 0xCA, 0xCB, 0xCD, 0xCE, 0xCF}


def _jpeg(data: bytes) -> tuple[int, int] | None:
    """The first start-of-frame segment's size (ITU-T T.81 §B.2.2: SOFn = P, Y, X, ...)."""
    i, n = 2, len(data)
    while i + 4 <= n:
        if data[i] != 0xFF:
            return None
        marker = data[i + 1]
        if marker == 0xFF:  # fill byte
            i += 1
            continue
        if marker in (0x01, *range(0xD0, 0xD9)):  # standalone markers
            i += 2
            continue
        (length,) = struct.unpack(">H", data[i + 2 : i + 4])
        if marker in _JPEG_SOF:
            if i + 9 > n:
                return None
            height, width = struct.unpack(">HH", data[i + 5 : i + 9])
            return width, height
        if marker == 0xDA or length < 2:  # scan data before any frame header
            return None
        i += 2 + length
    return None


def _bmp(data: bytes) -> tuple[int, int] | None:
    if len(data) < 26:
        return None
    (header,) = struct.unpack("<I", data[14:18])
    if header == 12:  # BITMAPCOREHEADER
        return struct.unpack("<HH", data[18:22])
    width, height = struct.unpack("<ii", data[18:26])
    return abs(width), abs(height)  # negative height: rows stored top-down


def _tiff(data: bytes) -> tuple[int, int] | None:
    """ImageWidth (256) and ImageLength (257) of the first IFD (TIFF 6.0 §2)."""
    e = "<" if data[:2] == b"II" else ">"
    if len(data) < 8:
        return None
    (ifd,) = struct.unpack(e + "I", data[4:8])
    if ifd + 2 > len(data):
        return None
    (count,) = struct.unpack(e + "H", data[ifd : ifd + 2])
    size: dict[int, int] = {}
    for k in range(count):
        at = ifd + 2 + 12 * k
        if at + 12 > len(data):
            return None
        tag, kind = struct.unpack(e + "HH", data[at : at + 4])
        if tag in (256, 257):
            fmt = e + ("H" if kind == 3 else "I")
            size[tag] = struct.unpack(fmt, data[at + 8 : at + 8 + struct.calcsize(fmt)])[0]
    if 256 in size and 257 in size:
        return size[256], size[257]
    return None


def _webp(data: bytes) -> tuple[int, int] | None:
    """The VP8X canvas, or the VP8 / VP8L bitstream's frame size (RFC 9649 §2.5-2.7)."""
    chunk = data[12:16]
    if chunk == b"VP8X" and len(data) >= 30:
        w = int.from_bytes(data[24:27], "little") + 1
        h = int.from_bytes(data[27:30], "little") + 1
        return w, h
    if chunk == b"VP8 " and len(data) >= 30 and data[23:26] == b"\x9d\x01\x2a":
        w, h = struct.unpack("<HH", data[26:30])
        return w & 0x3FFF, h & 0x3FFF
    if chunk == b"VP8L" and len(data) >= 25 and data[20] == 0x2F:
        bits = int.from_bytes(data[21:25], "little")
        return (bits & 0x3FFF) + 1, ((bits >> 14) & 0x3FFF) + 1
    return None


def _pnm(data: bytes) -> tuple[int, int] | None:
    """Width and height of a Netpbm header (whitespace- and comment-separated ASCII)."""
    fields: list[int] = []
    i, n = 2, min(len(data), 4096)
    while len(fields) < 2 and i < n:
        c = data[i : i + 1]
        if c == b"#":
            while i < n and data[i : i + 1] not in (b"\n", b"\r"):
                i += 1
        elif c.isdigit():
            j = i
            while j < n and data[j : j + 1].isdigit():
                j += 1
            fields.append(int(data[i:j]))
            i = j
            continue
        elif not c.isspace():
            return None
        i += 1
    return (fields[0], fields[1]) if len(fields) == 2 else None


_FORMATS = (
    ("PNG", lambda d: d[:8] == b"\x89PNG\r\n\x1a\n", _png),
    ("JPEG", lambda d: d[:3] == b"\xff\xd8\xff", _jpeg),
    ("BMP", lambda d: d[:2] == b"BM", _bmp),
    ("TIFF", lambda d: d[:4] in (b"II*\x00", b"MM\x00*"), _tiff),
    ("WebP", lambda d: d[:4] == b"RIFF" and d[8:12] == b"WEBP", _webp),
    ("PNM", lambda d: d[:1] == b"P" and d[1:2] in b"123456" and d[2:3].isspace(), _pnm),
)


def declared_image_size(data: bytes) -> tuple[str, int | None, int | None] | None:
    """``(format, width, height)`` an image file declares in its header, without decoding.

    Returns None when the bytes are none of the accepted formats, and ``(format, None, None)``
    when the format is recognised but its header does not state a size (truncated, or a JPEG
    whose scan starts before any frame header).
    """
    for name, match, size in _FORMATS:
        if match(data):
            got = size(data)
            return (name, None, None) if got is None else (name, int(got[0]), int(got[1]))
    return None


def check_frame_size(width: int, height: int, name: str) -> None:
    """Refuse a frame (or camera) size past the documented limits, naming the limit."""
    if width < 1 or height < 1:
        raise FormatError(f"{name}: declares an empty {width}x{height} frame", path=name)
    if max(width, height) > limits.MAX_FRAME_SIDE_PX:
        raise FormatError(
            f"{name}: a {width}x{height} frame is wider or taller than "
            f"{limits.MAX_FRAME_SIDE_PX} px (andar_py.limits.MAX_FRAME_SIDE_PX)",
            path=name,
            key="MAX_FRAME_SIDE_PX",
        )
    if width * height > limits.MAX_FRAME_PIXELS:
        raise FormatError(
            f"{name}: a {width}x{height} frame has more than {limits.MAX_FRAME_PIXELS} pixels "
            "(andar_py.limits.MAX_FRAME_PIXELS)",
            path=name,
            key="MAX_FRAME_PIXELS",
        )


# ---------------------------------------------------------------------- native output
class _NativeLog:
    """Captures what native code writes to file descriptor 2 while :meth:`capture` is active
    (see the module docstring); :attr:`text` holds it afterwards. One temporary file serves
    every capture of the log (a video's frames); :meth:`close` removes it."""

    def __init__(self) -> None:
        self.text = ""
        self._sink: Any = None

    @contextlib.contextmanager
    def capture(self) -> Iterator[None]:
        import sys

        with contextlib.suppress(AttributeError, ValueError, OSError):
            sys.stderr.flush()
        try:
            saved = os.dup(2)
        except OSError:  # no fd 2 at all: nothing to capture
            yield
            return
        if self._sink is None:
            self._sink = tempfile.TemporaryFile()
        sink = self._sink
        sink.seek(0)
        sink.truncate()
        os.dup2(sink.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            if len(self.text) < _NATIVE_LOG_BYTES:
                self.text += sink.read(_NATIVE_LOG_BYTES).decode("utf-8", "replace")

    def close(self) -> None:
        if self._sink is not None:
            self._sink.close()
            self._sink = None

    def first_line(self) -> str:
        """The first non-empty captured line, bounded, or ``""``."""
        for line in self.text.splitlines():
            if line.strip():
                return brief(line.strip())
        return ""


def _with_native(message: str, log: _NativeLog) -> str:
    line = log.first_line()
    return f"{message} (the decoder said: {line})" if line else message


# ---------------------------------------------------------------------- images
def to_uint8(image: np.ndarray, name: str) -> np.ndarray:
    """A decoded image as (H, W) uint8 grey or (H, W, 3) uint8 BGR (see the module docstring).

    Raises
    ------
    FormatError
        A sample type or range that is not accepted, or an unusual channel count.
    """
    img = np.asarray(image)
    if img.ndim == 3 and img.shape[2] in (1, 2):
        img = img[..., 0]  # grey (+ alpha)
    elif img.ndim == 3 and img.shape[2] == 4:
        img = img[..., :3]  # BGRA: alpha dropped
    elif not (img.ndim == 2 or (img.ndim == 3 and img.shape[2] == 3)):
        raise FormatError(
            f"{name}: an image of shape {img.shape!r} is not a camera frame", path=name
        )
    if img.dtype == np.uint8:
        return np.ascontiguousarray(img)
    if img.dtype == np.uint16:
        return np.rint(img.astype(np.float32) / 257.0).astype(np.uint8)
    if img.dtype in (np.float16, np.float32, np.float64):
        finite = bool(np.all(np.isfinite(img)))
        lo = float(img.min()) if finite else float("nan")
        hi = float(img.max()) if finite else float("nan")
        if not (finite and lo >= 0.0 and hi <= 1.0):
            raise FormatError(
                f"{name}: floating-point samples must lie in 0..1, found {lo:g}..{hi:g} "
                f"(accepted: {ACCEPTED_IMAGES})",
                path=name,
            )
        return np.rint(img.astype(np.float32) * 255.0).astype(np.uint8)
    raise FormatError(
        f"{name}: {img.dtype} samples are not accepted (accepted: {ACCEPTED_IMAGES})", path=name
    )


def read_image(path: str | os.PathLike[str]) -> np.ndarray:
    """Read one image file as a camera frame: (H, W) uint8 grey or (H, W, 3) uint8 BGR.

    The bytes are read here (bounded by ``MAX_IMAGE_FILE_BYTES``), the declared size is checked
    against the frame limits, then OpenCV decodes from memory with its output captured.

    Raises
    ------
    FormatError
        Unreadable, too large, not an accepted format, declaring too large a frame, corrupt.
    """
    import cv2

    name = printable_path(path)
    data = read_limited(
        path, what="image", limit=limits.MAX_IMAGE_FILE_BYTES, limit_name="MAX_IMAGE_FILE_BYTES"
    )
    declared = declared_image_size(data)
    if declared is None:
        raise FormatError(
            f"cannot read {name!r}: not an image andar_py reads ({ACCEPTED_IMAGES})", path=name
        )
    fmt, width, height = declared
    if width is None or height is None:
        raise FormatError(f"{name}: a {fmt} file without a readable image size", path=name)
    check_frame_size(width, height, name)
    log = _NativeLog()
    try:
        with log.capture():
            try:
                img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_UNCHANGED)
            except cv2.error:
                img = None
    finally:
        log.close()
    if img is None or img.size == 0:
        raise FormatError(_with_native(f"{name}: a corrupt {fmt} file", log), path=name)
    check_frame_size(int(img.shape[1]), int(img.shape[0]), name)
    return to_uint8(img, name)


def is_image_file(path: str | os.PathLike[str]) -> bool:
    """True when the file starts like one of the accepted image formats."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(32)
    except OSError:
        return False
    return any(match(head) for _, match, _ in _FORMATS)


# ---------------------------------------------------------------------- videos
class Video:
    """A video file's frames, read one at a time (a context manager).

    Parameters
    ----------
    path : path-like
        Any name (see the module docstring for names that are not UTF-8).

    Attributes
    ----------
    name : str
        Printable name.
    width, height : int
        Frame size (checked against the frame limits when opened).
    frame_count : int
        Frames the container declares (0 when unknown).
    fps : float
        Frames per second it declares (0 when unknown).
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.name = printable_path(path)
        self.width = self.height = self.frame_count = 0
        self.fps = 0.0
        self._cap: Any = None
        self._link_dir: tempfile.TemporaryDirectory[str] | None = None
        self._log = _NativeLog()

    def _open_name(self) -> str:
        name: str | bytes = os.fspath(self.path)
        raw = name if isinstance(name, bytes) else name.encode("utf-8", "surrogateescape")
        try:
            raw.decode("utf-8")
            return os.fsdecode(raw)
        except UnicodeDecodeError:
            pass
        # Not UTF-8: OpenCV would get surrogate escapes. Link it under an ASCII name instead.
        self._link_dir = tempfile.TemporaryDirectory(prefix="andar-video-")
        link = Path(self._link_dir.name) / ("video" + _ascii_suffix(self.path))
        try:
            os.symlink(os.path.abspath(self.path), link)
        except OSError as exc:
            raise FormatError(
                f"{self.name}: the name is not valid UTF-8 and cannot be linked under another "
                f"({exc.strerror}); rename the file",
                path=self.name,
            ) from None
        return str(link)

    def open(self) -> Video:
        """Open the container and check its frame size; FormatError if it cannot be read."""
        import cv2

        target = self._open_name()
        with self._log.capture():
            try:
                self._cap = cv2.VideoCapture(target)
            except cv2.error:
                self._cap = None
        if self._cap is None or not self._cap.isOpened():
            self.close()
            raise FormatError(
                _with_native(f"cannot open video {self.name!r}", self._log), path=self.name
            )
        self.width = int(self._cap.get(cv2.CAP_PROP_FRAME_WIDTH))
        self.height = int(self._cap.get(cv2.CAP_PROP_FRAME_HEIGHT))
        self.frame_count = max(0, int(self._cap.get(cv2.CAP_PROP_FRAME_COUNT)))
        fps = float(self._cap.get(cv2.CAP_PROP_FPS))
        self.fps = fps if np.isfinite(fps) and fps > 0 else 0.0
        try:
            check_frame_size(self.width, self.height, self.name)
        except FormatError:
            self.close()
            raise
        return self

    def frames(self) -> Iterator[np.ndarray]:
        """The frames in order, (H, W, 3) uint8 BGR; FormatError if there is none."""
        if self._cap is None:
            self.open()
        count = 0
        while True:
            with self._log.capture():
                ok, frame = self._cap.read()
            if not ok or frame is None:
                break
            count += 1
            yield to_uint8(frame, self.name)
        if count == 0:
            raise FormatError(
                _with_native(f"video {self.name!r} has no readable frames", self._log),
                path=self.name,
            )

    def close(self) -> None:
        if self._cap is not None:
            self._cap.release()
            self._cap = None
        if self._link_dir is not None:
            self._link_dir.cleanup()
            self._link_dir = None
        self._log.close()

    def __enter__(self) -> Video:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _ascii_suffix(path: Path) -> str:
    suffix = path.suffix
    return suffix if suffix.isascii() and suffix.isprintable() else ".video"
