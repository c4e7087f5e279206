"""The flat entry points a JNI caller wants, over live camera frames.

:class:`Bridge` is the flat face for an embedded Python or a JNI shim: configure it once with
the camera and markers, then ``process_nv21(buffer, width, height)`` returns
``{name: float32[16]}`` (column-major ``arglCameraViewRH`` modelviews, only the markers seen)
and :attr:`Bridge.projection` the column-major float32[16] projection to load beside them —
what AndAR's ``glLoadMatrixf(glCameraMatrix)`` / ``glLoadMatrixf(glMatrix)`` took. The
module-level :func:`configure` / :func:`process_nv21` / :func:`projection` use one shared
bridge (AndAR's defaults until configured: the bundled ``camera_para.dat``, Hiro at 80 mm).
:meth:`Bridge.live` runs a bridge on a camera thread's frames through a
:class:`~android_bridge.latest_frame.LatestFrameProcessor` (AndAR's drop-never-queue worker;
also importable from here).
"""

from __future__ import annotations

import inspect
import math
import os
import threading
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from andar_py._io import brief, is_file
from andar_py.camera import FAR_MM, NEAR_MM, CameraParams
from andar_py.errors import AndarError, ConfigError, FormatError
from andar_py.geometry import gl_column_major
from andar_py.limits import DEFAULT_MARKER_SIZE_MM
from andar_py.tracking import MarkerSpec, Pattern, Tracker, TrackingResult, marker_size_mm

from .frames import Buffer, Plane, YuvFormat, from_planes, parse
from .intrinsics import DisplayTransform
from .latest_frame import LatestFrameProcessor, LiveStats

__all__ = [
    "DEFAULT_MARKER_SIZE_MM",
    "Bridge",
    "LatestFrameProcessor",
    "LiveStats",
    "configure",
    "default_bridge",
    "marker_value",
    "process_nv21",
    "projection",
]


# ------------------------------------------------------------------------------- the bridge

MarkerArg = (
    Mapping[str, "Pattern | str | os.PathLike[str] | tuple[Any, float]"]
    | Iterable[MarkerSpec]
    | None
)


def _specs(markers: Any) -> tuple[MarkerSpec, ...]:
    """MarkerSpecs from specs, or from ``{name: pattern | path | (pattern | path, size_mm)}``."""
    if markers is None:
        from andar_py.data import data_path

        return (MarkerSpec("hiro", Pattern.load(data_path("patt.hiro")), DEFAULT_MARKER_SIZE_MM),)
    if isinstance(markers, Mapping):
        out = []
        for name, value in markers.items():
            value, size = marker_value(name, value)
            if isinstance(value, Pattern):
                pattern = value
            elif isinstance(value, str | os.PathLike):
                pattern = Pattern.load(_pattern_path(value))
            else:
                raise ConfigError(
                    f"marker {brief(name)}: pattern must be a Pattern or a pattern file path, "
                    f"got {type(value).__name__!r}"
                )
            out.append(MarkerSpec(str(name), pattern, size))
        return tuple(out)
    if isinstance(markers, str | bytes) or not isinstance(markers, Iterable):
        raise ConfigError(
            f"markers must be a mapping {{name: pattern}} or MarkerSpec objects, "
            f"got {type(markers).__name__!r}"
        )
    specs = tuple(markers)
    for s in specs:
        if not isinstance(s, MarkerSpec):
            raise ConfigError(f"markers must be MarkerSpec objects, got {type(s).__name__!r}")
    return specs


def marker_value(name: Any, value: Any) -> tuple[Any, float]:
    """``(pattern, size_mm)`` of one ``{name: pattern | (pattern, size_mm)}`` entry.

    The size defaults to :data:`DEFAULT_MARKER_SIZE_MM`; ConfigError names the marker when the
    tuple is not a pair or the size is not a number.
    """
    if not isinstance(value, tuple):
        return value, DEFAULT_MARKER_SIZE_MM
    if len(value) != 2:
        raise ConfigError(
            f"marker {brief(name)}: expected pattern or (pattern, size_mm), got {brief(value)}",
            key=f"markers.{name}",
            value=value,
        )
    pattern, size = value
    if isinstance(size, bool | str | bytes):
        size = None  # float() would take "80" or True
    try:
        size_mm = float(size)
    except (TypeError, ValueError, OverflowError):
        raise ConfigError(
            f"marker {brief(name)}: size_mm must be a number, got {brief(value[1])}",
            key=f"markers.{name}",
            value=value[1],
        ) from None
    return pattern, marker_size_mm(size_mm, f"marker {brief(name)}", "size_mm")


def _pattern_path(value: str | os.PathLike[str]) -> Path:
    """A pattern path; a bare name that is not a file here may name a bundled pattern."""
    path = Path(value)
    if not os.path.exists(path) and not path.is_absolute() and len(path.parts) == 1:
        from andar_py.data import data_path

        bundled = data_path(path.name)
        if is_file(bundled):
            return bundled
    return path


def _camera(camera: Any) -> CameraParams:
    if camera is None:
        from andar_py.data import data_path

        return CameraParams.load(data_path("camera_para.dat"))
    if isinstance(camera, CameraParams):
        return camera
    if isinstance(camera, str | bytes | os.PathLike):
        return CameraParams.load(camera)
    raise ConfigError(
        f"camera must be a CameraParams or a camera file path, got {type(camera).__name__!r}"
    )


def _matrices(result: TrackingResult) -> dict[str, np.ndarray]:
    """``{name: (16,) float32}`` column-major modelviews of the markers in ``result``."""
    return {m.name: gl_column_major(m.modelview) for m in result.markers}


def _copy_if_mutable(item: tuple[Any, ...]) -> tuple[Any, ...]:
    """Copy a buffer the caller may overwrite (Android recycles preview callback buffers)."""
    if not isinstance(item, tuple) or not item:
        return item  # not a frame: the worker fails it with a FormatError
    buf = item[0]
    if isinstance(buf, bytearray):
        return (bytes(buf), *item[1:])
    if isinstance(buf, np.ndarray) and buf.flags.writeable:
        return (buf.copy(), *item[1:])
    if isinstance(buf, memoryview) and not buf.readonly:
        return (buf.tobytes(), *item[1:])
    return item


#: Bridge's own keyword options; every other keyword goes to the Tracker.
_BRIDGE_OPTIONS = ("display", "near", "far", "resize")
#: AndAR ran ARToolKit continuously (arGetTransMatCont) with a fixed threshold of 100.
_ANDAR_TRACKER_DEFAULTS: Mapping[str, Any] = {"continuous": True, "threshold": 100}


def _tracker_option_names() -> tuple[str, ...]:
    """The keyword-only options :class:`~andar_py.tracking.Tracker` takes."""
    params = inspect.signature(Tracker.__init__).parameters.values()
    return tuple(p.name for p in params if p.kind is inspect.Parameter.KEYWORD_ONLY)


def _tracker_options(options: Mapping[str, Any]) -> dict[str, Any]:
    """AndAR's defaults updated with ``options``; ConfigError naming an unknown option."""
    known = _tracker_option_names()
    for name in options:
        if name not in known:
            raise ConfigError(
                f"Bridge: unknown option {brief(name)} (Bridge takes {', '.join(_BRIDGE_OPTIONS)}"
                f" and the Tracker options {', '.join(sorted(known))})",
                key=name,
                value=options[name],
            )
    return {**_ANDAR_TRACKER_DEFAULTS, **options}


def _clip_planes(near: Any, far: Any) -> tuple[float, float]:
    """(near, far) in mm, finite, ``0 < near < far``; ConfigError naming the plane."""
    planes = {}
    for name, value in (("near", near), ("far", far)):
        ok = not isinstance(value, bool) and isinstance(
            value, int | float | np.integer | np.floating
        )
        try:
            v = float(value) if ok else math.nan
        except OverflowError:  # an int past float's range
            v = math.nan
        if not math.isfinite(v):
            raise ConfigError(
                f"Bridge: {name} must be a finite number of mm, got {brief(value)}",
                key=name,
                value=value,
            )
        planes[name] = v
    if not planes["near"] > 0.0:
        raise ConfigError(f"Bridge: near must be > 0 mm, got {brief(near)}", key="near", value=near)
    if not planes["far"] > planes["near"]:
        raise ConfigError(
            f"Bridge: far ({brief(far)}) must be > near ({brief(near)})", key="far", value=far
        )
    return planes["near"], planes["far"]


def _buffer_size(width: Any, height: Any) -> tuple[int, int]:
    """(width, height) of a buffer as positive ints; ConfigError otherwise."""
    for name, v in (("width", width), ("height", height)):
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or v <= 0:
            raise ConfigError(
                f"buffer {name} must be a positive integer, got {brief(v)}", key=name, value=v
            )
    return int(width), int(height)


class Bridge:
    """A configured tracker behind flat, JNI-shaped calls.

    Parameters
    ----------
    camera : CameraParams or path, optional
        The calibration (default: the bundled ``camera_para.dat``, AndAR's). Buffers of another
        size use it rescaled (see ``resize``), as AndAR called ``arParamChangeSize``.
    markers : mapping or sequence of MarkerSpec, optional
        ``{name: pattern | path | (pattern | path, size_mm)}`` or MarkerSpecs (default: Hiro,
        80 mm). A bare file name that does not exist names a bundled pattern (``"patt.kanji"``).
    display : DisplayTransform, optional
        The screen's rotation / mirror for :attr:`projection` (built for each buffer size from
        its rotation and mirror). Modelviews stay in the camera's frame.
    near, far : float
        GL clip planes, mm.
    resize : {"exact", "artoolkit"}
        How the camera follows a buffer size: :meth:`CameraParams.resized` (correct for any
        aspect) or :meth:`CameraParams.artoolkit_resized` (AndAR's exact behaviour).
    **tracker_options
        Passed to :class:`~andar_py.tracking.Tracker`; ``continuous`` defaults to True and
        ``threshold`` to 100, as AndAR ran ARToolKit (``arGetTransMatCont``, fixed threshold).
    """

    def __init__(
        self,
        camera: CameraParams | str | os.PathLike[str] | None = None,
        markers: MarkerArg = None,
        *,
        display: DisplayTransform | None = None,
        near: float = NEAR_MM,
        far: float = FAR_MM,
        resize: str = "exact",
        **tracker_options: Any,
    ) -> None:
        self.camera = _camera(camera)
        self.specs = _specs(markers)
        if not isinstance(resize, str) or resize not in ("exact", "artoolkit"):
            raise ConfigError(
                f"resize must be 'exact' or 'artoolkit', got {brief(resize)}",
                key="resize",
                value=resize,
            )
        self.resize = resize
        if display is not None and not isinstance(display, DisplayTransform):
            raise ConfigError(
                f"display must be a DisplayTransform or None, got {type(display).__name__!r}",
                key="display",
                value=display,
            )
        self.display = display
        self.near, self.far = _clip_planes(near, far)
        self.tracker_options = _tracker_options(tracker_options)
        self._lock = threading.Lock()  # one frame at a time (continuous mode keeps state)
        self._proj_lock = threading.Lock()
        self._trackers: dict[tuple[int, int], Tracker] = {}
        self._projections: dict[tuple[int, int], np.ndarray] = {}
        self.tracker_for(self.camera.width, self.camera.height)  # option values checked now

    # ---------------------------------------------------------------- per size
    def camera_for(self, width: int, height: int) -> CameraParams:
        """The calibration for ``width`` x ``height`` buffers."""
        width, height = _buffer_size(width, height)
        if (width, height) == self.camera.size:
            return self.camera
        if self.resize == "artoolkit":
            return self.camera.artoolkit_resized(width, height)
        return self.camera.resized(width, height)

    def tracker_for(self, width: int, height: int) -> Tracker:
        """The (cached) tracker for ``width`` x ``height`` buffers."""
        key = _buffer_size(width, height)
        tracker = self._trackers.get(key)
        if tracker is None:
            camera = self.camera_for(*key)
            try:
                tracker = Tracker(camera, self.specs, **self.tracker_options)
            except AndarError:
                raise
            except (TypeError, ValueError) as exc:  # a value Tracker does not check itself
                raise ConfigError(
                    f"Bridge: tracker options {brief(self.tracker_options)}: {exc}",
                    key="tracker_options",
                ) from None
            self._trackers[key] = tracker
        return tracker

    def _display_for(self, width: int, height: int) -> DisplayTransform | None:
        d = self.display
        if d is None:
            return None
        if (d.width, d.height) == (width, height):
            return d
        return DisplayTransform(width, height, d.rotation, d.mirror)

    def projection_matrix(self, width: int | None = None, height: int | None = None) -> np.ndarray:
        """(4, 4) float64 row-major projection for buffers of this size (display applied)."""
        w, h = _buffer_size(
            self.camera.width if width is None else width,
            self.camera.height if height is None else height,
        )
        cam = self.camera_for(w, h)
        d = self._display_for(w, h)
        if d is None:
            return cam.gl_projection(self.near, self.far)
        return d.gl_projection(cam, self.near, self.far)

    def projection_for(self, width: int, height: int) -> np.ndarray:
        """(16,) float32 column-major projection for ``width`` x ``height`` buffers."""
        key = _buffer_size(width, height)
        with self._proj_lock:
            p = self._projections.get(key)
            if p is None:
                p = gl_column_major(self.projection_matrix(*key))
                p.setflags(write=False)
                self._projections[key] = p
        return p

    @property
    def projection(self) -> np.ndarray:
        """(16,) float32 column-major projection for the calibration's own size."""
        return self.projection_for(self.camera.width, self.camera.height)

    # ---------------------------------------------------------------- frames
    def track(
        self, buffer: Buffer, width: int, height: int, fmt: str | YuvFormat = YuvFormat.NV21
    ) -> TrackingResult:
        """Track the grey (Y) plane of a raw buffer; serialised (continuous mode keeps state)."""
        return self._track_gray(parse(buffer, width, height, fmt).gray())

    def _track_gray(self, gray: np.ndarray) -> TrackingResult:
        height, width = gray.shape
        with self._lock:
            return self.tracker_for(width, height).process(gray)

    def process(
        self, buffer: Buffer, width: int, height: int, fmt: str | YuvFormat = YuvFormat.NV21
    ) -> dict[str, np.ndarray]:
        """``{name: (16,) float32}`` column-major modelviews of the markers seen in a buffer."""
        return _matrices(self.track(buffer, width, height, fmt))

    def process_nv21(self, buffer: Buffer, width: int, height: int) -> dict[str, np.ndarray]:
        """:meth:`process` for an NV21 ``Camera.onPreviewFrame`` buffer."""
        return self.process(buffer, width, height, YuvFormat.NV21)

    def process_planes(
        self, planes: Sequence[Plane | tuple[Any, ...]], width: int, height: int
    ) -> dict[str, np.ndarray]:
        """:meth:`process` for a camera2 ``YUV_420_888`` image given as its three planes."""
        return _matrices(self._track_gray(from_planes(planes, width, height).gray()))

    def reset(self) -> None:
        """Forget previous poses (continuous mode starts afresh on the next frame)."""
        with self._lock:
            for t in self._trackers.values():
                t.reset()

    def live(
        self,
        on_result: Callable[[dict[str, np.ndarray]], None] | None = None,
        *,
        fmt: str | YuvFormat = YuvFormat.NV21,
        copy: bool = True,
        on_error: Callable[[BaseException], None] | None = None,
        name: str = "andar-live",
    ) -> LatestFrameProcessor[tuple[Any, int, int], dict[str, np.ndarray]]:
        """A :class:`LatestFrameProcessor` over this bridge; submit ``(buffer, width, height)``.

        ``copy=True`` copies writable buffers at submission (Android reuses callback buffers);
        read-only ones (``bytes``) are taken as they are. ``on_error`` and ``name`` are passed
        to the processor. A submitted item that is not ``(buffer, width, height)`` fails its
        frame with a FormatError (counted, and handed to ``on_error``).
        """
        f = YuvFormat.parse(fmt)
        if not isinstance(copy, bool):
            raise ConfigError(f"copy must be True or False, got {brief(copy)}", key="copy")

        def run(item: tuple[Any, int, int]) -> dict[str, np.ndarray]:
            if not isinstance(item, tuple) or len(item) != 3:
                raise FormatError(
                    f"a live frame must be (buffer, width, height), got {type(item).__name__}",
                    key="frame",
                )
            buffer, width, height = item
            return self.process(buffer, width, height, f)

        prepare = _copy_if_mutable if copy else None
        return LatestFrameProcessor(
            run, on_result=on_result, on_error=on_error, prepare=prepare, name=name
        )


# ------------------------------------------------------------------ module-level convenience
_default_lock = threading.Lock()
_default: Bridge | None = None


def configure(
    camera: CameraParams | str | os.PathLike[str] | None = None,
    markers: MarkerArg = None,
    **options: Any,
) -> Bridge:
    """Replace the shared bridge used by :func:`process_nv21` / :func:`projection`; returns it."""
    global _default
    bridge = Bridge(camera, markers, **options)
    with _default_lock:
        _default = bridge
    return bridge


def default_bridge() -> Bridge:
    """The shared bridge (AndAR's defaults until :func:`configure` is called)."""
    global _default
    with _default_lock:
        if _default is None:
            _default = Bridge()
        return _default


def process_nv21(buffer: Buffer, width: int, height: int) -> dict[str, np.ndarray]:
    """``{name: (16,) float32}`` column-major modelviews from an NV21 buffer (shared bridge)."""
    return default_bridge().process_nv21(buffer, width, height)


def projection(width: int | None = None, height: int | None = None) -> np.ndarray:
    """(16,) float32 column-major projection of the shared bridge (for this buffer size)."""
    b = default_bridge()
    if width is None or height is None:
        return b.projection
    return b.projection_for(width, height)
