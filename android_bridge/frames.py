"""Android camera buffers → grey, BGR/RGB and GPU planes.

Layouts (``W`` x ``H`` pixels, both even; every sample one byte; 4:2:0 chroma, one U (Cb) and
one V (Cr) sample per 2x2 block of pixels)::

    nv21  Y (W*H), then VU interleaved (W*H/2)        Camera.onPreviewFrame default
                                                      (ImageFormat.NV21 / PixelFormat.YCbCr_420_SP)
    nv12  Y (W*H), then UV interleaved (W*H/2)
    yv12  Y, then V (Cr), then U (Cb) planes          ImageFormat.YV12; Android pads the rows:
                                                      y_stride = ALIGN(W, 16),
                                                      c_stride = ALIGN(y_stride / 2, 16)
    i420  Y, then U, then V planes, unpadded          ("YU12"; what OpenCV's BGR2YUV_I420 gives)
    YUV_420_888  three android.media.Image planes, each with a row stride and a pixel stride
                 (Y's pixel stride is 1; U and V are 1 (planar) or 2 (interleaved, usually two
                 views of one NV12/NV21 block)); see :func:`from_planes`

Colour is BT.601 *video* range (Y in 16..235, chroma in 16..240), which is what Android
cameras deliver; OpenCV's ``COLOR_YUV2BGR_NV21`` family uses exactly that matrix
(R = 1.164 (Y-16) + 1.596 (V-128), ...), so the conversions here call it.

Copies. Grey is always a *view* of the buffer's Y samples (``np.shares_memory`` holds), strided
when the rows are padded (YV12 with Android strides, YUV_420_888 with ``row_stride > W``).
A copy is unavoidable only (a) when the caller hands a non-contiguous numpy array as a packed
buffer, (b) for BGR/RGB and GPU chroma when U and V are separate planes (YV12, I420, planar
YUV_420_888): OpenCV's two-plane converter and a LUMINANCE_ALPHA texture need U and V
interleaved, so the quarter-size chroma is interleaved into a new array (the Y plane is never
copied). NV21/NV12 and interleaved YUV_420_888 (pixel stride 2, U and V one byte apart in the
same memory) convert with no copy at all.

Image convention (DESIGN.md): origin top-left, x right, y down, pixel centres at integers.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeAlias

import cv2
import numpy as np
from numpy.lib.stride_tricks import as_strided

from andar_py._io import brief
from andar_py.camera.constants import MAX_IMAGE_SIDE_PX
from andar_py.errors import FormatError

if TYPE_CHECKING:  # pragma: no cover
    from andar_py.render import YuvPlanes

__all__ = [
    "ANDROID_YV12_ALIGN",
    "Buffer",
    "Plane",
    "YuvFormat",
    "YuvImage",
    "decode_for_tracking",
    "encode_bgr",
    "frame_size",
    "from_planes",
    "nv21_to_bgr",
    "nv21_to_gray",
    "parse",
    "to_bgr",
    "to_gray",
    "to_rgb",
    "to_yuv_planes",
    "yv12_strides",
]

#: Row alignment of Android's YV12 (ImageFormat.YV12): Y and chroma strides are multiples of it.
ANDROID_YV12_ALIGN = 16  # bytes

#: Anything holding the raw bytes of a frame: ``bytes`` / ``bytearray`` / ``memoryview`` (a Java
#: ``byte[]`` crossing JNI) or a uint8 numpy array of any shape.
Buffer: TypeAlias = "bytes | bytearray | memoryview | np.ndarray"


class YuvFormat(str, enum.Enum):
    """The packed 4:2:0 layouts a preview buffer can have (values are the CLI spellings)."""

    NV21 = "nv21"
    NV12 = "nv12"
    YV12 = "yv12"
    I420 = "i420"

    @classmethod
    def parse(cls, value: str | YuvFormat) -> YuvFormat:
        """The format named ``value`` (case-insensitive); FormatError if there is none."""
        if isinstance(value, YuvFormat):
            return value
        try:
            return cls(str(value).lower())
        except ValueError:
            names = ", ".join(repr(f.value) for f in cls)
            raise FormatError(
                f"unknown YUV format {brief(value)}: expected one of {names}",
                key="fmt",
                value=value,
            ) from None


# OpenCV codes for two-plane conversion, by the order of the interleaved chroma bytes.
_TWO_PLANE = {
    ("vu", "bgr"): cv2.COLOR_YUV2BGR_NV21,
    ("uv", "bgr"): cv2.COLOR_YUV2BGR_NV12,
    ("vu", "rgb"): cv2.COLOR_YUV2RGB_NV21,
    ("uv", "rgb"): cv2.COLOR_YUV2RGB_NV12,
}
# ... and for whole packed buffers (one (3H/2, W) array).
_WHOLE = {
    (YuvFormat.NV21, "bgr"): cv2.COLOR_YUV2BGR_NV21,
    (YuvFormat.NV12, "bgr"): cv2.COLOR_YUV2BGR_NV12,
    (YuvFormat.YV12, "bgr"): cv2.COLOR_YUV2BGR_YV12,
    (YuvFormat.I420, "bgr"): cv2.COLOR_YUV2BGR_I420,
    (YuvFormat.NV21, "rgb"): cv2.COLOR_YUV2RGB_NV21,
    (YuvFormat.NV12, "rgb"): cv2.COLOR_YUV2RGB_NV12,
    (YuvFormat.YV12, "rgb"): cv2.COLOR_YUV2RGB_YV12,
    (YuvFormat.I420, "rgb"): cv2.COLOR_YUV2RGB_I420,
}


def _align(n: int, a: int) -> int:
    return (n + a - 1) // a * a


def _check_size(width: Any, height: Any) -> tuple[int, int]:
    for name, v in (("width", width), ("height", height)):
        if isinstance(v, bool) or not isinstance(v, int | np.integer):
            raise FormatError(f"YUV frame {name} must be an int, got {brief(v)}", key=name, value=v)
        if v <= 0:
            raise FormatError(f"YUV frame {name} must be positive, got {brief(v)}", key=name)
        if v > MAX_IMAGE_SIDE_PX:  # no camera is that large: refuse before sizing buffers
            raise FormatError(
                f"YUV frame {name} must be at most {MAX_IMAGE_SIDE_PX} px (the largest image "
                f"side a camera may have), got {brief(v)}",
                key=name,
                value=v,
            )
        if v % 2:
            raise FormatError(
                f"YUV 4:2:0 frame {name} must be even (one chroma sample per 2x2 pixels), "
                f"got {int(v)!r}"
            )
    return int(width), int(height)


def _as_bytes_array(data: Any, what: str) -> np.ndarray:
    """A flat uint8 view of ``data`` (a copy only for a non-contiguous numpy array)."""
    if isinstance(data, np.ndarray):
        if data.dtype != np.uint8:
            raise FormatError(f"{what} must be uint8, got dtype {data.dtype.name!r}")
        flat = data.reshape(-1)
        # A view when contiguous; otherwise the one (documented) copy of the whole buffer.
        return flat if flat.flags.c_contiguous else np.ascontiguousarray(flat)
    if isinstance(data, bytes | bytearray | memoryview):
        mv = memoryview(data)
        if not mv.c_contiguous:
            raise FormatError(f"{what} must be a contiguous buffer")
        return np.frombuffer(mv.cast("B") if mv.format not in ("B", "b", "c") else mv, np.uint8)
    raise FormatError(
        f"{what} must be bytes, bytearray, memoryview or a uint8 numpy array, "
        f"got {type(data).__name__!r}"
    )


def yv12_strides(width: int) -> tuple[int, int]:
    """Android's YV12 row strides for a frame ``width`` pixels wide.

    Returns ``(y_stride, c_stride)`` in bytes: ``ALIGN(width, 16)`` and
    ``ALIGN(y_stride / 2, 16)`` (ImageFormat.YV12; the camera preview callback uses the
    smallest such stride). For widths that are multiples of 32 they equal the packed
    ``(width, width / 2)``.
    """
    if isinstance(width, bool) or not isinstance(width, int | np.integer) or width <= 0:
        raise FormatError(f"YV12 width must be a positive int, got {brief(width)}", key="width")
    y_stride = _align(int(width), ANDROID_YV12_ALIGN)
    return y_stride, _align(y_stride // 2, ANDROID_YV12_ALIGN)


def frame_size(width: int, height: int, fmt: str | YuvFormat = "nv21") -> int:
    """Bytes in a packed ``fmt`` frame of ``width`` x ``height`` (``W*H*3/2``).

    For ``yv12`` this is the unpadded size; :func:`parse` also accepts Android's padded YV12
    (see :func:`yv12_strides`).
    """
    YuvFormat.parse(fmt)
    w, h = _check_size(width, height)
    return w * h * 3 // 2


def _plane_view(
    flat: np.ndarray, offset: int, rows: int, cols: int, row_stride: int, pixel_stride: int = 1
) -> np.ndarray:
    """(rows, cols) read-only view of ``flat`` starting at ``offset`` with the given strides.

    ``flat`` is 1-D contiguous and long enough (checked by the callers); ``np.ndarray`` over its
    buffer is a few times cheaper than ``as_strided`` and refuses an out-of-bounds view.
    """
    view = np.ndarray(
        (rows, cols), np.uint8, buffer=flat, offset=offset, strides=(row_stride, pixel_stride)
    )
    view.flags.writeable = False
    return view


@dataclass(frozen=True, eq=False)
class YuvImage:
    """Views of the samples of one 4:2:0 frame (no data is copied to build one).

    Attributes
    ----------
    y : (H, W) uint8
        Luma, a view of the buffer (strided when rows are padded).
    u, v : (H/2, W/2) uint8
        Cb and Cr, views of the buffer (pixel stride 2 when interleaved).
    layout : str
        ``"nv21"``, ``"nv12"``, ``"yv12"``, ``"i420"`` or ``"yuv_420_888"``.
    whole : (3H/2, W) uint8 or None
        The whole packed buffer when it is one of OpenCV's layouts (fastest conversion path).
    """

    y: np.ndarray
    u: np.ndarray
    v: np.ndarray
    layout: str
    whole: np.ndarray | None = None

    @property
    def width(self) -> int:
        return int(self.y.shape[1])

    @property
    def height(self) -> int:
        return int(self.y.shape[0])

    def gray(self) -> np.ndarray:
        """(H, W) uint8 grey: the Y plane itself, a view (what ARToolKit's MONO mode reads)."""
        return self.y

    def interleaved_chroma(self) -> tuple[np.ndarray, str]:
        """Chroma as one (H/2, W/2, 2) uint8 array and its byte order, ``"vu"`` or ``"uv"``.

        A view when U and V are already interleaved in one block of memory (NV21, NV12,
        YUV_420_888 with pixel stride 2 and U, V one byte apart); otherwise a new array
        interleaving the two planes, in ``"uv"`` order.
        """
        u, v = self.u, self.v
        if u.strides == v.strides and u.strides[1] == 2:
            pu = u.__array_interface__["data"][0]
            pv = v.__array_interface__["data"][0]
            if pv - pu == 1:
                return _pair_view(u), "uv"
            if pu - pv == 1:
                return _pair_view(v), "vu"
        uv = np.empty((u.shape[0], u.shape[1], 2), np.uint8)
        uv[..., 0] = u
        uv[..., 1] = v
        return uv, "uv"

    def _convert(self, space: str) -> np.ndarray:
        if self.whole is not None:
            return cv2.cvtColor(self.whole, _WHOLE[(YuvFormat(self.layout), space)])
        uv, order = self.interleaved_chroma()
        return cv2.cvtColorTwoPlane(self.y, uv, _TWO_PLANE[(order, space)])

    def bgr(self) -> np.ndarray:
        """(H, W, 3) uint8 BGR, BT.601 video range (a new array)."""
        return self._convert("bgr")

    def rgb(self) -> np.ndarray:
        """(H, W, 3) uint8 RGB, BT.601 video range (a new array)."""
        return self._convert("rgb")

    def yuv_planes(self) -> YuvPlanes:
        """The GPU path's input: ``andar_py.render.YuvPlanes(y, uv, order)``.

        ``y`` (H, W) uploads as a LUMINANCE texture, ``uv`` (H/2, W/2, 2) as LUMINANCE_ALPHA;
        the background shader's YUV variant converts them (BT.601 video range). Both are views
        for NV21/NV12 (see :meth:`interleaved_chroma`).
        """
        from andar_py.render import YuvPlanes

        uv, order = self.interleaved_chroma()
        return YuvPlanes(self.y, uv, order)


def _pair_view(first: np.ndarray) -> np.ndarray:
    """(H/2, W/2, 2) view of the interleaved chroma block whose first byte ``first`` starts at."""
    rows, cols = first.shape
    return as_strided(
        first, shape=(rows, cols, 2), strides=(first.strides[0], 2, 1), writeable=False
    )


def parse(data: Buffer, width: int, height: int, fmt: str | YuvFormat = "nv21") -> YuvImage:
    """Split a packed preview buffer into Y, U, V views (nothing is copied).

    Parameters
    ----------
    data : bytes-like or uint8 ndarray
        The buffer, e.g. the ``byte[]`` of ``Camera.onPreviewFrame``.
    width, height : int
        Frame size in pixels, both even and positive.
    fmt : {"nv21", "nv12", "yv12", "i420"}
        The layout. ``yv12`` accepts the unpadded size ``W*H*3/2`` or Android's padded one
        (``y_stride*H + 2*c_stride*H/2``, see :func:`yv12_strides`); the length decides.

    Raises
    ------
    FormatError
        On an unknown format, odd or non-positive size, wrong dtype, or a length other than
        the expected one (the message names both).
    """
    f = YuvFormat.parse(fmt)
    w, h = _check_size(width, height)
    flat = _as_bytes_array(data, f"{f.value.upper()} buffer")
    n_y, cw, ch = w * h, w // 2, h // 2
    n_c = cw * ch
    packed = n_y + 2 * n_c
    got = int(flat.size)
    if f is YuvFormat.YV12:
        ys, cs = yv12_strides(w)
        padded = ys * h + 2 * cs * ch
        if got == packed:
            ys, cs = w, cw
        elif got != padded:
            raise FormatError(
                f"YV12 buffer for {w}x{h} must be {packed} bytes (unpadded) or {padded} bytes "
                f"(Android strides: Y {ys}, chroma {cs}), got {got}"
            )
        y = _plane_view(flat, 0, h, w, ys)
        v = _plane_view(flat, ys * h, ch, cw, cs)
        u = _plane_view(flat, ys * h + cs * ch, ch, cw, cs)
        whole = flat.reshape(h * 3 // 2, w) if got == packed else None
        return YuvImage(y, u, v, f.value, whole)
    if got != packed:
        layout = {
            YuvFormat.NV21: f"{n_y} Y + {2 * n_c} interleaved VU",
            YuvFormat.NV12: f"{n_y} Y + {2 * n_c} interleaved UV",
            YuvFormat.I420: f"{n_y} Y + {n_c} U + {n_c} V",
        }[f]
        raise FormatError(
            f"{f.value.upper()} buffer for {w}x{h} must be {packed} bytes ({layout}), got {got}"
        )
    whole = flat.reshape(h * 3 // 2, w)
    y = whole[:h]
    if f is YuvFormat.I420:
        u = flat[n_y : n_y + n_c].reshape(ch, cw)
        v = flat[n_y + n_c :].reshape(ch, cw)
    else:
        chroma = flat[n_y:].reshape(ch, cw, 2)
        first, second = chroma[..., 0], chroma[..., 1]
        v, u = (first, second) if f is YuvFormat.NV21 else (second, first)
    return YuvImage(y, u, v, f.value, whole)


@dataclass(frozen=True)
class Plane:
    """One plane of an ``android.media.Image`` (Image.Plane): bytes plus strides.

    Attributes
    ----------
    buffer : bytes-like or uint8 ndarray
        ``Plane.getBuffer()``'s contents. Android does not pad the last row, so its minimum
        length is ``row_stride * (rows - 1) + pixel_stride * (cols - 1) + 1``.
    row_stride : int
        Bytes between the starts of consecutive rows (``getRowStride()``).
    pixel_stride : int
        Bytes between consecutive samples of a row (``getPixelStride()``): 1 for Y, 1 or 2
        for U and V.
    """

    buffer: Buffer
    row_stride: int
    pixel_stride: int = 1


def _plane_from(plane: Plane | tuple[Any, ...], name: str, rows: int, cols: int) -> np.ndarray:
    if not isinstance(plane, Plane):
        try:
            plane = Plane(*plane)
        except TypeError:
            raise FormatError(
                f"YUV_420_888 {name} plane must be a Plane or (buffer, row_stride, pixel_stride),"
                f" got {type(plane).__name__!r}"
            ) from None
    flat = _as_bytes_array(plane.buffer, f"YUV_420_888 {name} plane")
    rs, ps = plane.row_stride, plane.pixel_stride
    for what, val in (("row_stride", rs), ("pixel_stride", ps)):
        if isinstance(val, bool) or not isinstance(val, int | np.integer) or val <= 0:
            raise FormatError(
                f"YUV_420_888 {name} plane {what} must be a positive int, got {brief(val)}"
            )
    rs, ps = int(rs), int(ps)
    row_bytes = ps * (cols - 1) + 1
    if rs < row_bytes:
        raise FormatError(
            f"YUV_420_888 {name} plane row_stride {rs} is shorter than a row of {cols} samples "
            f"at pixel_stride {ps} ({row_bytes} bytes)"
        )
    need = rs * (rows - 1) + row_bytes
    if flat.size < need:
        raise FormatError(
            f"YUV_420_888 {name} plane for {rows} rows x {cols} samples (row_stride {rs}, "
            f"pixel_stride {ps}) needs at least {need} bytes, got {flat.size}"
        )
    return _plane_view(flat, 0, rows, cols, rs, ps)


def from_planes(planes: Sequence[Plane | tuple[Any, ...]], width: int, height: int) -> YuvImage:
    """Views of an ``ImageFormat.YUV_420_888`` image given as its three planes (Y, U, V).

    Parameters
    ----------
    planes : sequence of 3 :class:`Plane` or ``(buffer, row_stride, pixel_stride)``
        In ``Image.getPlanes()`` order: Y, U (Cb), V (Cr).
    width, height : int
        ``Image.getWidth()``, ``Image.getHeight()``; even and positive.

    Returns
    -------
    YuvImage
        Grey is a (possibly strided) view of the Y plane. When U and V are numpy views one
        byte apart in one block (how Android exposes an NV21/NV12 buffer), chroma is not copied
        either.

    Raises
    ------
    FormatError
        On a plane count other than 3, a Y pixel stride other than 1, a stride shorter than a
        row, or a buffer shorter than its strides need (the message names both sizes).
    """
    w, h = _check_size(width, height)
    n = None if isinstance(planes, str | bytes) or not hasattr(planes, "__len__") else len(planes)
    if n != 3:
        got = type(planes).__name__ if n is None else n
        raise FormatError(f"YUV_420_888 needs 3 planes (Y, U, V), got {got!r}")
    planes = list(planes)
    y = _plane_from(planes[0], "Y", h, w)
    if y.strides[1] != 1:
        raise FormatError(
            f"YUV_420_888 Y plane pixel_stride must be 1 (Android guarantees it), "
            f"got {y.strides[1]}"
        )
    u = _plane_from(planes[1], "U", h // 2, w // 2)
    v = _plane_from(planes[2], "V", h // 2, w // 2)
    return YuvImage(y, u, v, "yuv_420_888")


def _image(data: Buffer | YuvImage, width: int | None, height: int | None, fmt: Any) -> YuvImage:
    if isinstance(data, YuvImage):
        return data
    if width is None or height is None:
        raise FormatError("width and height are needed to decode a raw YUV buffer")
    return parse(data, width, height, fmt)


def to_gray(
    data: Buffer | YuvImage,
    width: int | None = None,
    height: int | None = None,
    fmt: str | YuvFormat = "nv21",
) -> np.ndarray:
    """(H, W) uint8 grey of a frame: a view of its Y plane, no copy (see :func:`parse`)."""
    return _image(data, width, height, fmt).gray()


def to_bgr(
    data: Buffer | YuvImage,
    width: int | None = None,
    height: int | None = None,
    fmt: str | YuvFormat = "nv21",
) -> np.ndarray:
    """(H, W, 3) uint8 BGR of a frame (BT.601 video range), a new array."""
    return _image(data, width, height, fmt).bgr()


def to_rgb(
    data: Buffer | YuvImage,
    width: int | None = None,
    height: int | None = None,
    fmt: str | YuvFormat = "nv21",
) -> np.ndarray:
    """(H, W, 3) uint8 RGB of a frame (BT.601 video range), a new array."""
    return _image(data, width, height, fmt).rgb()


def to_yuv_planes(
    data: Buffer | YuvImage,
    width: int | None = None,
    height: int | None = None,
    fmt: str | YuvFormat = "nv21",
) -> YuvPlanes:
    """``andar_py.render.YuvPlanes`` for the renderer's YUV background (see YuvImage.yuv_planes)."""
    return _image(data, width, height, fmt).yuv_planes()


def nv21_to_gray(data: Buffer, width: int, height: int) -> np.ndarray:
    """(H, W) uint8 grey view of an NV21 preview buffer (no copy)."""
    whole = _fast_nv21(data, width, height)
    if whole is not None:
        return whole[:height]
    return parse(data, width, height, YuvFormat.NV21).gray()


def nv21_to_bgr(data: Buffer, width: int, height: int) -> np.ndarray:
    """(H, W, 3) uint8 BGR of an NV21 preview buffer (one ``cv2.cvtColor`` on the buffer).

    The per-frame path: the same checks as :func:`parse` (FormatError on a wrong length,
    size or dtype) without building the plane views.
    """
    whole = _fast_nv21(data, width, height)
    if whole is not None:
        return cv2.cvtColor(whole, cv2.COLOR_YUV2BGR_NV21)
    return parse(data, width, height, YuvFormat.NV21).bgr()


def _fast_nv21(data: Any, width: Any, height: Any) -> np.ndarray | None:
    """(3H/2, W) view of a well-formed ``bytes`` NV21 buffer, else None (take the full path).

    The per-frame case (a Java byte[] arriving as bytes) with the checks reduced to what this
    case needs; anything unusual goes through :func:`parse` and its error messages.
    """
    if isinstance(data, bytes) and type(width) is int and type(height) is int:
        if width > 0 and height > 0 and not (width | height) & 1:
            if len(data) == width * height * 3 // 2:
                return np.frombuffer(data, np.uint8).reshape(height * 3 // 2, width)
    return None


def decode_for_tracking(data: bytes, width: int, height: int, fmt: str) -> np.ndarray:
    """(H, W) uint8 grey for the tracker from a raw buffer (``andar track --nv21``).

    The ``andar.raw_frame_decoders`` entry point. ARToolKit in AndAR read only the Y plane
    (``AR_PIXEL_FORMAT_MONO``), so this is a view of the buffer's Y samples. ``fmt`` is one of
    ``nv21``, ``nv12``, ``yv12``, ``i420``. Raises FormatError on a wrong length.
    """
    return parse(data, width, height, fmt).gray()


def encode_bgr(bgr: np.ndarray, fmt: str | YuvFormat = "nv21") -> np.ndarray:
    """Encode (H, W, 3) uint8 BGR as a packed ``fmt`` buffer, (3H/2 * W,) uint8 (BT.601 video).

    Uses OpenCV's ``COLOR_BGR2YUV_I420`` / ``_YV12`` (chroma averaged over 2x2 blocks) and
    interleaves the chroma for NV21/NV12. YV12 is written unpadded. For tests and for feeding
    the bridge with synthetic preview frames.
    """
    f = YuvFormat.parse(fmt)
    if not isinstance(bgr, np.ndarray):
        raise FormatError(f"encode_bgr needs a numpy array, got {type(bgr).__name__}", key="bgr")
    arr = bgr
    if arr.dtype != np.uint8 or arr.ndim != 3 or arr.shape[2] != 3:
        raise FormatError(
            f"encode_bgr needs (H, W, 3) uint8 BGR, got shape {arr.shape!r} "
            f"dtype {arr.dtype.name!r}",
            key="bgr",
        )
    h, w = arr.shape[:2]
    _check_size(w, h)
    if f is YuvFormat.YV12:
        return cv2.cvtColor(arr, cv2.COLOR_BGR2YUV_YV12).reshape(-1)
    i420 = cv2.cvtColor(arr, cv2.COLOR_BGR2YUV_I420).reshape(-1)
    if f is YuvFormat.I420:
        return i420
    n_y, n_c = w * h, (w // 2) * (h // 2)
    out = np.empty_like(i420)
    out[:n_y] = i420[:n_y]
    u, v = i420[n_y : n_y + n_c], i420[n_y + n_c :]
    first, second = (v, u) if f is YuvFormat.NV21 else (u, v)
    out[n_y::2] = first
    out[n_y + 1 :: 2] = second
    return out
