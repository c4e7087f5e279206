"""Live camera frames as AndAR handled them, and the flat entry points a JNI caller wants.

AndAR (``CameraPreviewHandler``) handed each ``onPreviewFrame`` buffer to a worker only if the
worker was idle, so a slow detector never built a queue and the matrices always described a
recent frame. :class:`LatestFrameProcessor` does the same with a worker thread and a
*one-slot mailbox*: :meth:`~LatestFrameProcessor.submit` (cheap, callable from the camera's
callback thread) puts the frame in the slot, replacing (dropping) a frame still waiting there;
the worker always takes the newest frame. Nothing is ever queued, and every frame ends up
counted exactly once in :class:`LiveStats`: ``received = processed + failed + dropped +
pending`` (``pending`` is 0 or 1). The difference from AndAR, which dropped the *newcomer*, is
deliberate: the frame processed next is the newest one, never a stale one.

:class:`Bridge` is the flat face for an embedded Python or a JNI shim: configure it once with
the camera and markers, then ``process_nv21(buffer, width, height)`` returns
``{name: float32[16]}`` (column-major ``arglCameraViewRH`` modelviews, only the markers seen)
and :attr:`Bridge.projection` the column-major float32[16] projection to load beside them —
what AndAR's ``glLoadMatrixf(glCameraMatrix)`` / ``glLoadMatrixf(glMatrix)`` took. The
module-level :func:`configure` / :func:`process_nv21` / :func:`projection` use one shared
bridge (AndAR's defaults until configured: the bundled ``camera_para.dat``, Hiro at 80 mm).
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any, Generic, TypeVar

import numpy as np

from andar_py._io import is_file
from andar_py.camera import FAR_MM, NEAR_MM, CameraParams
from andar_py.errors import ConfigError
from andar_py.geometry import gl_column_major
from andar_py.limits import DEFAULT_MARKER_SIZE_MM
from andar_py.tracking import MarkerSpec, Pattern, Tracker, TrackingResult, marker_size_mm

from .frames import Buffer, Plane, YuvFormat, from_planes, parse
from .intrinsics import DisplayTransform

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

STOP_TIMEOUT_S = 5.0  # s, how long stop() waits for the frame in progress by default

F = TypeVar("F")
R = TypeVar("R")


@dataclass(frozen=True)
class LiveStats:
    """Frame counts of a :class:`LatestFrameProcessor`.

    ``received = processed + failed + dropped + pending`` at every instant.
    """

    received: int = 0
    processed: int = 0
    failed: int = 0
    dropped: int = 0
    pending: int = 0
    busy: bool = False


class LatestFrameProcessor(Generic[F, R]):
    """Process the newest frame on a worker thread; drop (and count) the ones it cannot take.

    Parameters
    ----------
    process : callable ``frame -> result``
        Runs on the worker thread, one frame at a time.
    on_result : callable ``result -> None``, optional
        Called on the worker thread after each successful frame (e.g. to hand the matrices to
        the GL thread and request a render).
    on_error : callable ``exception -> None``, optional
        Called on the worker thread when ``process`` raises; the worker carries on. The last
        error is also kept in :attr:`last_error`.
    prepare : callable ``frame -> frame``, optional
        Runs in :meth:`submit`, on the caller's thread, before the frame enters the mailbox —
        e.g. a copy, because Android reuses its preview callback buffers.
    name : str
        The worker thread's name.

    Use as a context manager (``with LatestFrameProcessor(fn) as proc: ...``) or call
    :meth:`start` / :meth:`stop`. Every method is thread-safe.
    """

    def __init__(
        self,
        process: Callable[[F], R],
        *,
        on_result: Callable[[R], None] | None = None,
        on_error: Callable[[BaseException], None] | None = None,
        prepare: Callable[[F], F] | None = None,
        name: str = "andar-live",
    ) -> None:
        if not callable(process):
            raise ConfigError(f"process must be callable, got {type(process).__name__!r}")
        self._process = process
        self._on_result = on_result
        self._on_error = on_error
        self._prepare = prepare
        self._name = name
        self._cond = threading.Condition()
        self._slot: list[F] = []  # the one-slot mailbox: empty or one frame
        self._busy = False
        self._stopping = False
        self._thread: threading.Thread | None = None
        self._received = self._processed = self._failed = self._dropped = 0
        self._latest: R | None = None
        self.last_error: BaseException | None = None

    # ---------------------------------------------------------------- lifecycle
    def start(self) -> LatestFrameProcessor[F, R]:
        """Start the worker thread (idempotent while running). Returns self."""
        with self._cond:
            if self._thread is not None and self._thread.is_alive():
                return self
            self._stopping = False
            self._thread = threading.Thread(target=self._run, name=self._name, daemon=True)
            self._thread.start()
        return self

    def stop(self, timeout: float | None = STOP_TIMEOUT_S) -> bool:
        """Stop the worker: a frame waiting in the mailbox is dropped; the one in progress is
        finished. Returns False if the worker was still busy after ``timeout`` seconds."""
        with self._cond:
            self._stopping = True
            if self._slot:
                self._slot.clear()
                self._dropped += 1
            self._cond.notify_all()
            thread = self._thread
        if thread is None or thread is threading.current_thread():
            return True
        thread.join(timeout)
        return not thread.is_alive()

    @property
    def running(self) -> bool:
        """True between :meth:`start` and :meth:`stop`."""
        with self._cond:
            return self._thread is not None and self._thread.is_alive() and not self._stopping

    def __enter__(self) -> LatestFrameProcessor[F, R]:
        return self.start()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.stop()

    # ---------------------------------------------------------------- frames
    def submit(self, frame: F) -> bool:
        """Hand over a frame; never blocks on the processing.

        Returns True if the frame went into the mailbox (replacing, and dropping, one that was
        waiting there), False if the processor is stopped (the frame is dropped).
        """
        if self._prepare is not None:
            frame = self._prepare(frame)
        with self._cond:
            self._received += 1
            if self._stopping:
                self._dropped += 1
                return False
            if self._slot:
                self._dropped += 1  # the older waiting frame is never processed
                self._slot[0] = frame
            else:
                self._slot.append(frame)
            self._cond.notify_all()
            return True

    @property
    def stats(self) -> LiveStats:
        """A consistent snapshot of the counters."""
        with self._cond:
            return LiveStats(
                self._received,
                self._processed,
                self._failed,
                self._dropped,
                len(self._slot),
                self._busy,
            )

    @property
    def latest(self) -> R | None:
        """The most recent successful result, or None."""
        with self._cond:
            return self._latest

    def wait_idle(self, timeout: float | None = None) -> bool:
        """Block until the mailbox is empty and no frame is in progress (or ``timeout`` s).

        Returns True when idle. With the worker stopped and a frame waiting, returns False at
        the timeout.
        """
        with self._cond:
            return self._cond.wait_for(lambda: not self._slot and not self._busy, timeout)

    # ---------------------------------------------------------------- worker
    def _run(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._stopping or bool(self._slot))
                if self._stopping:
                    return
                frame = self._slot.pop()
                self._busy = True
            try:
                result = self._process(frame)
            except Exception as exc:  # keep the camera thread's pipeline alive
                with self._cond:
                    self.last_error = exc
                if self._on_error is not None:
                    self._on_error(exc)
                with self._cond:
                    self._failed += 1
                    self._busy = False
                    self._cond.notify_all()
                continue
            if self._on_result is not None:
                try:
                    self._on_result(result)
                except Exception as exc:
                    with self._cond:
                        self.last_error = exc
            with self._cond:
                self._latest = result
                self._processed += 1
                self._busy = False
                self._cond.notify_all()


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
                    f"marker {name!r}: pattern must be a Pattern or a pattern file path, "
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
        raise ConfigError(f"marker {name!r}: expected pattern or (pattern, size_mm), got {value!r}")
    pattern, size = value
    try:
        size_mm = float(size)
    except (TypeError, ValueError):
        raise ConfigError(f"marker {name!r}: size_mm must be a number, got {size!r}") from None
    return pattern, marker_size_mm(size_mm, f"marker {name!r}", "size_mm")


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
    if isinstance(camera, str | os.PathLike):
        return CameraParams.load(Path(camera))
    raise ConfigError(
        f"camera must be a CameraParams or a camera file path, got {type(camera).__name__!r}"
    )


def _matrices(result: TrackingResult) -> dict[str, np.ndarray]:
    """``{name: (16,) float32}`` column-major modelviews of the markers in ``result``."""
    return {m.name: gl_column_major(m.modelview) for m in result.markers}


def _copy_if_mutable(item: tuple[Any, ...]) -> tuple[Any, ...]:
    """Copy a buffer the caller may overwrite (Android recycles preview callback buffers)."""
    buf = item[0]
    if isinstance(buf, bytearray):
        return (bytes(buf), *item[1:])
    if isinstance(buf, np.ndarray) and buf.flags.writeable:
        return (buf.copy(), *item[1:])
    if isinstance(buf, memoryview) and not buf.readonly:
        return (buf.tobytes(), *item[1:])
    return item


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
        if resize not in ("exact", "artoolkit"):
            raise ConfigError(f"resize must be 'exact' or 'artoolkit', got {resize!r}")
        self.resize = resize
        self.display = display
        self.near, self.far = float(near), float(far)
        self.camera.gl_projection(self.near, self.far)  # validate the planes now
        opts: dict[str, Any] = {"continuous": True, "threshold": 100}
        opts.update(tracker_options)
        self.tracker_options = opts
        self._lock = threading.Lock()  # one frame at a time (continuous mode keeps state)
        self._proj_lock = threading.Lock()
        self._trackers: dict[tuple[int, int], Tracker] = {}
        self._projections: dict[tuple[int, int], np.ndarray] = {}
        self.tracker_for(self.camera.width, self.camera.height)  # fail early on bad options

    # ---------------------------------------------------------------- per size
    def camera_for(self, width: int, height: int) -> CameraParams:
        """The calibration for ``width`` x ``height`` buffers."""
        if (width, height) == self.camera.size:
            return self.camera
        if self.resize == "artoolkit":
            return self.camera.artoolkit_resized(width, height)
        return self.camera.resized(width, height)

    def tracker_for(self, width: int, height: int) -> Tracker:
        """The (cached) tracker for ``width`` x ``height`` buffers."""
        key = (int(width), int(height))
        tracker = self._trackers.get(key)
        if tracker is None:
            tracker = Tracker(self.camera_for(*key), self.specs, **self.tracker_options)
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
        w = self.camera.width if width is None else int(width)
        h = self.camera.height if height is None else int(height)
        cam = self.camera_for(w, h)
        d = self._display_for(w, h)
        if d is None:
            return cam.gl_projection(self.near, self.far)
        return d.gl_projection(cam, self.near, self.far)

    def projection_for(self, width: int, height: int) -> np.ndarray:
        """(16,) float32 column-major projection for ``width`` x ``height`` buffers."""
        key = (int(width), int(height))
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
        **kwargs: Any,
    ) -> LatestFrameProcessor[tuple[Any, int, int], dict[str, np.ndarray]]:
        """A :class:`LatestFrameProcessor` over this bridge; submit ``(buffer, width, height)``.

        ``copy=True`` copies writable buffers at submission (Android reuses callback buffers);
        read-only ones (``bytes``) are taken as they are.
        """
        f = YuvFormat.parse(fmt)

        def run(item: tuple[Any, int, int]) -> dict[str, np.ndarray]:
            buffer, width, height = item
            return self.process(buffer, width, height, f)

        prepare = _copy_if_mutable if copy else None
        return LatestFrameProcessor(run, on_result=on_result, prepare=prepare, **kwargs)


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
