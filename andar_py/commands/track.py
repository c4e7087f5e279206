"""``andar track``: find markers in images, folders of images, videos or raw preview buffers.

``--json`` prints one object per frame per line::

    {"frame": str, "width": int, "height": int, "ms": float,
     "markers": [{"name", "confidence", "corners", "rotation", "translation",
                  "modelview" (16 floats, column-major), "error_px"}]}

FRAMES are image files, folders (their images, sorted by name) or videos (any container OpenCV
reads; frame ``k`` of ``clip.mp4`` is named ``clip.mp4#k``). Images and videos are read by
:mod:`andar_py.frames` (what is accepted, and the size limits, are listed there). Frames of
another size than the camera file are tracked with ``camera.resized(w, h)`` (correct for any
aspect change, unlike ARToolKit's ``arParamChangeSize``); a tracker is built per frame size
actually read, never for the camera file's own size. Raw buffers (``--nv21 WxH``; a folder
then holds ``.nv21``, ``.yuv``, ``.raw``, ... files) are decoded by the ``yuv`` entry point of
the ``andar.raw_frame_decoders`` group, which ``android_bridge`` provides.

Without ``--json``, a run of more than one frame ends with a line giving the frames per second
(wall time, reading included) and the median tracking time; a video longer than
``PROGRESS_MIN_S`` seconds (or more than ``PROGRESS_MIN_FRAMES`` files) shows a progress bar
on standard error when that is a terminal.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

import numpy as np

from .. import limits
from .._io import as_path, brief, is_dir, is_file, read_limited
from ..errors import AndarError, ConfigError, FileAccessError, FormatError, printable_path
from ..frames import (
    IMAGE_SUFFIXES,
    RAW_SUFFIXES,
    VIDEO_SUFFIXES,
    Video,
    check_frame_size,
    is_image_file,
    read_image,
)

HELP = "find markers in images, folders, videos or raw NV21/YV12 buffers; print their poses"

YUV_FORMATS = ("nv21", "nv12", "yv12", "i420")
PROGRESS_MIN_S = 5.0  # s of video from which a progress bar is shown
PROGRESS_MIN_FRAMES = 150  # image files from which a progress bar is shown


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from ..tracking.candidates import DEFAULT_THRESHOLD
    from ..tracking.pose import DEFAULT_ESTIMATOR, ESTIMATORS

    parser.add_argument("frames", nargs="+", metavar="FRAMES", help="images, folders or videos")
    parser.add_argument(
        "--camera", required=True, metavar="FILE", help="camera_para.dat/.yaml/.json"
    )
    parser.add_argument(
        "--marker",
        action="append",
        required=True,
        metavar="NAME=PATT[:SIZE_MM]",
        help=f"a marker to track (repeatable); size defaults to {limits.DEFAULT_MARKER_SIZE_MM:g} "
        f"mm, {limits.MIN_MARKER_SIZE_MM:g}..{limits.MAX_MARKER_SIZE_MM:g}",
    )
    parser.add_argument(
        "--estimator", default=DEFAULT_ESTIMATOR, choices=list(ESTIMATORS), help="pose estimator"
    )
    parser.add_argument(
        "--threshold",
        default=DEFAULT_THRESHOLD,
        metavar="T",
        help=f"0..255 (100: AndAR's fixed threshold), 'otsu' or 'adaptive' ({DEFAULT_THRESHOLD})",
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


def parse_size(text: str) -> tuple[int, int]:
    """``WxH`` → (width, height), both even, positive and within the frame limits."""
    w_s, sep, h_s = text.lower().partition("x")
    try:
        w, h = int(w_s), int(h_s)
    except ValueError:
        w = h = 0
    if not sep or w <= 0 or h <= 0 or w % 2 or h % 2:
        raise ConfigError(f"--nv21 must be WxH with even positive sizes, got {brief(text)}")
    try:
        check_frame_size(w, h, f"--nv21 {text}")
    except FormatError as exc:
        raise ConfigError(str(exc)) from None
    return w, h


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


def _expand(frames: list[str], raw: bool) -> list[Path]:
    """The files named by FRAMES: files as given, folders' accepted files sorted by name."""
    suffixes = RAW_SUFFIXES if raw else IMAGE_SUFFIXES
    kind = "raw buffers" if raw else "images"
    out: list[Path] = []
    for f in frames:
        p = as_path(f, what="frame")  # "" would otherwise be the current folder
        name = printable_path(p)
        if is_dir(p):
            try:
                entries = list(p.iterdir())
            except OSError as exc:
                raise FileAccessError(
                    f"cannot list folder {name!r}: {exc.strerror or exc}", path=name
                ) from None
            files = sorted(
                q
                for q in entries
                if not q.name.startswith(".") and q.suffix.lower() in suffixes and is_file(q)
            )
            if not files:
                raise ConfigError(
                    f"folder {name!r} holds no {kind} ({', '.join(suffixes)})", path=name
                )
            out += files
        elif is_file(p):
            out.append(p)
        elif os.path.exists(p):  # a device or a pipe: reading it could block or never end
            raise ConfigError(f"frame {name!r} is neither a file nor a folder", path=name)
        else:
            raise ConfigError(f"frame {name!r} does not exist", path=name)
    return out


@dataclass
class _Progress:
    """A tqdm bar on stderr, shown only for long inputs and only on a terminal."""

    bar: Any = None

    def start(self, total: int, unit: str) -> None:
        isatty = getattr(sys.stderr, "isatty", None)
        if self.bar is None and isatty is not None and isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total or None, unit=unit, file=sys.stderr, leave=False)

    def step(self) -> None:
        if self.bar is not None:
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None


def _video_frames(p: Path, progress: _Progress) -> Iterator[tuple[str, np.ndarray]]:
    """Frames ``name#0``, ``name#1``, ... of a video; a bar of its own when it is long and no
    bar over the files is running."""
    own = progress.bar is None
    with Video(p) as video:
        video.open()
        if own and video.fps and video.frame_count / video.fps >= PROGRESS_MIN_S:
            progress.start(video.frame_count, "frame")
        try:
            for i, frame in enumerate(video.frames()):
                yield f"{video.name}#{i}", frame
                if own:
                    progress.step()
        finally:
            if own:
                progress.close()


def _read_frames(
    paths: list[str], raw: tuple[int, int] | None, fmt: str, progress: _Progress
) -> Iterator[tuple[str, np.ndarray]]:
    decode = _yuv_decoder() if raw is not None else None
    files = _expand(paths, raw is not None)
    if len(files) >= PROGRESS_MIN_FRAMES:
        progress.start(len(files), "file")
    for p in files:
        name = printable_path(p)
        suffix = p.suffix.lower()
        if decode is not None and raw is not None:
            data = read_limited(
                p,
                what="raw buffer",
                limit=limits.MAX_IMAGE_FILE_BYTES,
                limit_name="MAX_IMAGE_FILE_BYTES",
            )
            yield name, np.asarray(decode(data, raw[0], raw[1], fmt))
        elif suffix in IMAGE_SUFFIXES or is_image_file(p):
            yield name, read_image(p)
        elif suffix in VIDEO_SUFFIXES:
            yield from _video_frames(p, progress)
        else:  # neither named nor shaped like an image: a video, or an error saying neither
            count = 0
            try:
                for item in _video_frames(p, progress):
                    count += 1
                    yield item
            except FormatError:
                if count:
                    raise
                raise FormatError(
                    f"cannot read {name!r} as an image or a video", path=name
                ) from None
        progress.step()  # one step per file of a bar over the files (no-op without one)


def _specs(texts: list[str]) -> list[Any]:
    from ..tracking import MarkerSpec, Pattern, parse_marker

    specs = []
    for text in texts:
        m = parse_marker(text)
        specs.append(MarkerSpec(m.name, Pattern.load(m.pattern), m.size_mm))
    return specs


def run(args: argparse.Namespace) -> int:
    from .._output import emit_json
    from ..camera import CameraParams
    from ..tracking import Tracker
    from ..tracking.candidates import parse_threshold

    camera = CameraParams.load(args.camera)
    check_frame_size(int(camera.width), int(camera.height), f"camera {printable_path(args.camera)}")
    specs = _specs(args.marker)
    threshold = parse_threshold(args.threshold)  # refused here, before any frame is read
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
                threshold=threshold,
            )
            trackers[(w, h)] = t
        return t

    progress = _Progress()
    track_ms: list[float] = []
    t0 = time.perf_counter()
    try:
        for name, frame in _read_frames(args.frames, raw, args.yuv_format, progress):
            if not isinstance(frame, np.ndarray) or frame.ndim < 2 or frame.size == 0:
                raise FormatError(f"frame {name!r} is empty", path=name)
            h, w = frame.shape[:2]
            result = tracker_for(w, h).process(frame)
            track_ms.append(result.ms)
            if args.json:
                emit_json(result.to_json(os.fspath(name)))
            else:
                found = ", ".join(
                    f"{m.name} (confidence {m.confidence:.2f}, t = [{m.translation[0]:.1f}, "
                    f"{m.translation[1]:.1f}, {m.translation[2]:.1f}] mm)"
                    for m in result.markers
                )
                print(f"{name}: {w}x{h}, {result.ms:.1f} ms: {found or 'no markers'}", flush=True)
    finally:
        progress.close()
    if not track_ms:
        raise AndarError("no frames were read")
    wall = time.perf_counter() - t0
    if len(track_ms) > 1 and not args.json:
        print(
            f"{len(track_ms)} frames in {wall:.2f} s: {len(track_ms) / wall:.1f} frames per "
            f"second (tracking alone: median {float(np.median(track_ms)):.1f} ms per frame)",
            flush=True,
        )
    return 0
