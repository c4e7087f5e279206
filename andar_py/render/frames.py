"""Camera frames the renderer accepts: BGR images or Y + interleaved-chroma planes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ConfigError

__all__ = ["YuvPlanes", "check_frame"]

_ORDERS = ("vu", "uv")


@dataclass(frozen=True, eq=False)
class YuvPlanes:
    """A YUV 4:2:0 frame as two planes, uploaded as-is and converted in the shader.

    Attributes
    ----------
    y : (H, W) uint8
        Luma, BT.601 video range (16..235).
    uv : (H/2, W/2, 2) uint8
        Interleaved chroma at half resolution in both directions.
    order : {"vu", "uv"}
        Byte order of each chroma pair: ``"vu"`` for Android's NV21 (Cr first), ``"uv"``
        for NV12 (Cb first). Selects the ``CHROMA_VU`` shader variant; no CPU swizzle.
    """

    y: np.ndarray
    uv: np.ndarray
    order: str = "vu"

    def __post_init__(self) -> None:
        y, uv = self.y, self.uv
        if not isinstance(y, np.ndarray) or y.ndim != 2 or y.dtype != np.uint8:
            raise ConfigError(
                f"YuvPlanes.y must be an (H, W) uint8 array, got "
                f"{getattr(y, 'shape', None)!r} {getattr(y, 'dtype', type(y).__name__)}"
            )
        h, w = y.shape
        if h % 2 or w % 2 or h == 0 or w == 0:
            raise ConfigError(f"YuvPlanes.y must have even, non-zero sides, got {y.shape!r}")
        if (
            not isinstance(uv, np.ndarray)
            or uv.dtype != np.uint8
            or uv.shape != (h // 2, w // 2, 2)
        ):
            raise ConfigError(
                f"YuvPlanes.uv must be ({h // 2}, {w // 2}, 2) uint8, got "
                f"{getattr(uv, 'shape', None)!r} {getattr(uv, 'dtype', type(uv).__name__)}"
            )
        if self.order not in _ORDERS:
            raise ConfigError(f"YuvPlanes.order must be 'vu' or 'uv', got {self.order!r}")

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) of the full-resolution frame."""
        return (int(self.y.shape[1]), int(self.y.shape[0]))

    @property
    def defines(self) -> dict[str, int]:
        """The camera-sampling shader defines for these planes."""
        return {"CAMERA_YUV": 1, **({"CHROMA_VU": 1} if self.order == "vu" else {})}


def check_frame(frame: Any) -> np.ndarray | YuvPlanes:
    """Validate a camera frame: (H, W, 3) uint8 BGR, (H, W) uint8 gray, or YuvPlanes.

    A gray frame is returned as BGR (three equal channels).
    """
    if isinstance(frame, YuvPlanes):
        return frame
    if not isinstance(frame, np.ndarray) or frame.dtype != np.uint8:
        raise ConfigError(
            "frame must be an (H, W, 3) uint8 BGR array, an (H, W) uint8 gray array or "
            f"YuvPlanes, got {type(frame).__name__} {getattr(frame, 'dtype', '')}"
        )
    if frame.ndim == 2:
        frame = np.repeat(frame[:, :, None], 3, axis=2)
    if frame.ndim != 3 or frame.shape[2] != 3 or frame.shape[0] < 2 or frame.shape[1] < 2:
        raise ConfigError(f"frame must have shape (H, W, 3), got {frame.shape!r}")
    return frame
