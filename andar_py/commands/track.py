"""``andar track``: find markers in images, folders of images, videos or raw preview buffers.

``--json`` prints one object per frame per line::

    {"frame": str, "width": int, "height": int, "ms": float,
     "markers": [{"name", "confidence", "corners", "rotation", "translation",
                  "modelview" (16 floats, column-major), "error_px"}]}

FRAMES are image files, folders (their images, sorted by name) or videos (any container OpenCV
reads; frame ``k`` of ``clip.mp4`` is named ``clip.mp4#k``). Frames of another size than the
camera file are tracked with ``camera.resized(w, h)`` (correct for any aspect change, unlike
ARToolKit's ``arParamChangeSize``). Raw buffers (``--nv21 WxH``) are decoded by the ``yuv``
entry point of the ``andar.raw_frame_decoders`` group, which ``android_bridge`` provides.
"""

from __future__ import annotations

import argparse
import contextlib
import os
from collections.abc import Callable, Iterator
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

import numpy as np

from .._io import is_dir, is_file
from ..errors import AndarError, ConfigError, FormatError

HELP = "find markers in images, folders, videos or raw NV21/YV12 buffers; print their poses"

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".pgm", ".ppm")
VIDEO_SUFFIXES = (".mp4", ".avi", ".mov", ".mkv", ".webm", ".m4v", ".mpg", ".mpeg")
YUV_FORMATS = ("nv21", "nv12", "yv12", "i420")
DEFAULT_SIZE_MM = 80.0  # mm, AndAR's sample marker width


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from ..tracking.pose import ESTIMATORS
    from ..tracking.tracker import DEFAULT_ESTIMATOR

    parser.add_argument("frames", nargs="+", metavar="FRAMES", help="images, folders or videos")
    parser.add_argument(
        "--camera", required=True, metavar="FILE", help="camera_para.dat/.yaml/.json"
    )
    parser.add_argument(
        "--marker",
        action="append",
        required=True,
        metavar="NAME=PATT[:SIZE_MM]",
        help="a marker to track (repeatable); size defaults to 80 mm",
    )
    parser.add_argument(
        "--estimator", default=DEFAULT_ESTIMATOR, choices=list(ESTIMATORS), help="pose estimator"
    )
    parser.add_argument(
        "--threshold", default="100", metavar="T", help="0..255, 'otsu' or 'adaptive' (100)"
    )
    parser.add_argument(
        "--continuous", action="store_true", help="seed each pose with the previous frame's"
    )
    parser.add_argument(
        "--nv21", metavar="WxH", default=None, help="FRAMES are raw camera preview buffers of WxH"
    )
    parser.add_argument(
        "--yuv-format", default="nv21", choices=YUV_FORMATS, help="layout of --nv21 buffers"
    )


def parse_marker(text: str) -> tuple[str, Path, float]:
    """``NAME=PATT[:SIZE_MM]`` → (name, pattern path, size in mm)."""
    name, sep, rest = text.partition("=")
    if not sep or not name or not rest:
        raise ConfigError(f"--marker must be NAME=PATT[:SIZE_MM], got {text!r}")
    size = DEFAULT_SIZE_MM
    path_s, colon, size_s = rest.rpartition(":")
    if colon and path_s and not size_s.startswith(("\\", "/")):
        try:
            size = float(size_s)
        except ValueError:
            raise ConfigError(
                f"--marker {text!r}: size {size_s!r} is not a number of millimetres"
            ) from None
        if not (np.isfinite(size) and size > 0):
            raise ConfigError(f"--marker {text!r}: size must be > 0 mm, got {size_s!r}")
    else:
        path_s = rest
    return name, Path(path_s), size


def parse_size(text: str) -> tuple[int, int]:
    """``WxH`` → (width, height), both even and positive."""
    w_s, sep, h_s = text.lower().partition("x")
    try:
        w, h = int(w_s), int(h_s)
    except ValueError:
        w = h = 0
    if not sep or w <= 0 or h <= 0 or w % 2 or h % 2:
        raise ConfigError(f"--nv21 must be WxH with even positive sizes, got {text!r}")
    return w, h


@contextlib.contextmanager
def _opencv_log_level(cv2: Any, level: str) -> Iterator[None]:
    """Set OpenCV's own log level (e.g. ``"LOG_LEVEL_ERROR"``) for the block, then restore it."""
    logging = getattr(getattr(cv2, "utils", None), "logging", None)
    if logging is None:  # an OpenCV build without the logging module
        yield
        return
    old = logging.getLogLevel()
    logging.setLogLevel(getattr(logging, level))
    try:
        yield
    finally:
        logging.setLogLevel(old)


def _yuv_decoder() -> Callable[[bytes, int, int, str], Any]:
    eps = [ep for ep in entry_points(group="andar.raw_frame_decoders") if ep.name == "yuv"]
    if not eps:
        raise ConfigError(
            "raw frames (--nv21) need a 'yuv' decoder in the 'andar.raw_frame_decoders' entry "
            "points; install andar_py with its android_bridge package"
        )
    try:
        fn = eps[0].load()
    except (ImportError, AttributeError) as exc:
        raise ConfigError(
            f"the raw frame decoder {eps[0].value!r} cannot be loaded ({exc}); "
            "android_bridge is needed for --nv21"
        ) from None
    return fn


def _expand(frames: list[str]) -> Iterator[Path]:
    for f in frames:
        p = Path(f)
        if is_dir(p):
            files = sorted(
                q for q in p.iterdir() if q.is_file() and q.suffix.lower() in IMAGE_SUFFIXES
            )
            if not files:
                raise ConfigError(
                    f"folder {str(p)!r} holds no images ({', '.join(IMAGE_SUFFIXES)})"
                )
            yield from files
        elif is_file(p):
            yield p
        else:
            raise ConfigError(f"frame {str(p)!r} does not exist")


def _video_frames(cv2: Any, p: Path, *, named_video: bool) -> Iterator[tuple[str, Any]]:
    """Frames ``p#0``, ``p#1``, ... of a video; FormatError when it yields none.

    ``named_video``: ``p`` has a video suffix (else it is a file OpenCV could not read as an
    image, probed as a video).
    """
    # Probing a file that is no video makes OpenCV's FFmpeg backend log a warning on stderr;
    # the error below says it better, in one line.
    with _opencv_log_level(cv2, "LOG_LEVEL_ERROR"):
        cap = cv2.VideoCapture(str(p))
    try:
        if not cap.isOpened() and named_video:
            raise FormatError(f"cannot open video {str(p)!r}")
        i = 0
        while True:
            ok, frame = cap.read()
            if not ok:
                break
            yield f"{p}#{i}", frame
            i += 1
    finally:
        cap.release()
    if i == 0:
        if named_video:
            raise FormatError(f"video {str(p)!r} has no readable frames")
        raise FormatError(f"cannot read {str(p)!r} as an image or a video")


def _read_frames(
    paths: list[str], raw: tuple[int, int] | None, fmt: str
) -> Iterator[tuple[str, Any]]:
    import cv2

    decode = _yuv_decoder() if raw is not None else None
    for p in _expand(paths):
        if decode is not None and raw is not None:
            gray = decode(p.read_bytes(), raw[0], raw[1], fmt)
            yield str(p), np.asarray(gray)
            continue
        if p.suffix.lower() in VIDEO_SUFFIXES:
            yield from _video_frames(cv2, p, named_video=True)
            continue
        img = cv2.imread(str(p), cv2.IMREAD_UNCHANGED)
        if img is None:
            yield from _video_frames(cv2, p, named_video=False)
            continue
        if img.dtype != np.uint8:
            img = cv2.convertScaleAbs(img, alpha=255.0 / max(1.0, float(img.max())))
        yield str(p), img


def run(args: argparse.Namespace) -> int:
    from .._output import emit_json
    from ..camera import CameraParams
    from ..tracking import MarkerSpec, Pattern, Tracker

    camera = CameraParams.load(args.camera)
    specs = []
    for text in args.marker:
        name, path, size = parse_marker(text)
        specs.append(MarkerSpec(name, Pattern.load(path), size))
    raw = parse_size(args.nv21) if args.nv21 else None
    trackers: dict[tuple[int, int], Tracker] = {}

    def tracker_for(w: int, h: int) -> Tracker:
        t = trackers.get((w, h))
        if t is None:
            cam = camera if (w, h) == (camera.width, camera.height) else camera.resized(w, h)
            t = Tracker(
                cam,
                specs,
                estimator=args.estimator,
                continuous=args.continuous,
                threshold=args.threshold,
            )
            trackers[(w, h)] = t
        return t

    # Validate the options once before reading any frame.
    tracker_for(camera.width, camera.height)
    n = 0
    for name, frame in _read_frames(args.frames, raw, args.yuv_format):
        if not isinstance(frame, np.ndarray) or frame.ndim < 2 or frame.size == 0:
            raise FormatError(f"frame {name!r} is empty")
        h, w = frame.shape[:2]
        result = tracker_for(w, h).process(frame)
        n += 1
        if args.json:
            emit_json(result.to_json(os.fspath(name)))
        else:
            found = ", ".join(
                f"{m.name} (confidence {m.confidence:.2f}, "
                f"t = [{m.translation[0]:.1f}, {m.translation[1]:.1f}, {m.translation[2]:.1f}] mm)"
                for m in result.markers
            )
            print(f"{name}: {w}x{h}, {result.ms:.1f} ms: {found or 'no markers'}", flush=True)
    if n == 0:
        raise AndarError("no frames were read")
    return 0
