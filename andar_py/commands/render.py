"""``andar render``: track one camera frame, render a scene on it, write the PNG.

``--json`` prints::

    {"passes": [names in order], "fragments": int, "trace_events": int,
     "cost": {"droid": {"ms", "fps"}, "harmony": {...}, "xoom": {...}},
     "out": str, "device": str, "markers": [names found]}

Defaults: the bundled AndAR camera (``camera_para.dat``) resized to the frame, and every
marker the scene's objects use (``hiro`` = bundled ``patt.hiro``, 80 mm, unless the scene
declares otherwise); ``--marker NAME=PATT[:SIZE]`` adds one or replaces its pattern / size.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

import numpy as np

from .._io import as_path, is_file
from ..errors import ConfigError, FormatError, printable_path

HELP = "track a frame, render a scene's reflective/refractive objects on it, write a PNG"

COST_DEVICES = ("droid", "harmony", "xoom")  # profiles the --json cost is modelled for


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("scene", metavar="SCENE.yaml", help="scene file")
    parser.add_argument("--frame", required=True, metavar="IMG", help="camera frame (image)")
    parser.add_argument(
        "--camera", metavar="FILE", help="camera_para.dat/.yaml/.json (default: bundled)"
    )
    parser.add_argument(
        "--marker",
        action="append",
        default=[],
        metavar="NAME=PATT[:SIZE_MM]",
        help="track this marker too / instead of the scene's (repeatable)",
    )
    parser.add_argument("--device", default="xoom", help="device profile (default xoom)")
    parser.add_argument("--mode", default="emulate", choices=("emulate", "strict"))
    parser.add_argument("--out", required=True, metavar="PNG", help="output image")


def load_frame(path: str | Path) -> np.ndarray:
    """Read an image file as (H, W, 3) uint8 BGR: what ``andar track`` accepts
    (:mod:`andar_py.frames`: its declared size checked before decoding), grey made BGR."""
    import cv2

    from ..frames import read_image

    p = as_path(path, what="frame")  # "" would otherwise be the current folder
    if not is_file(p):
        # A folder, a device or a pipe exists but is no image file (a pipe would block).
        reason = "not a regular file" if os.path.exists(p) else "no such file"
        raise FormatError(f"frame {printable_path(p)!r}: {reason}", path=printable_path(p))
    img = read_image(p)
    return cv2.cvtColor(img, cv2.COLOR_GRAY2BGR) if img.ndim == 2 else img


def marker_specs(scene: Any, extra: list[str]) -> list[Any]:
    """MarkerSpecs for the markers the scene's objects use, overridden / extended by
    NAME=PATT[:SIZE] strings (markers declared but unused are not tracked)."""
    from ..tracking import MarkerSpec, Pattern, parse_marker

    table: dict[str, tuple[Path, float]] = {
        name: (scene.markers[name].pattern, scene.markers[name].size_mm)
        for name in scene.marker_names
    }
    for text in extra:
        m = parse_marker(text)
        table[m.name] = (m.pattern, m.size_mm)
    return [MarkerSpec(name, Pattern.load(path), size) for name, (path, size) in table.items()]


def track_and_render(
    scene: Any,
    frame: np.ndarray,
    *,
    camera: Any = None,
    markers: list[str] | None = None,
    device: str = "xoom",
    mode: str = "emulate",
    renderer: Any = None,
) -> tuple[Any, Any]:
    """Track ``frame`` for the scene's markers and render ``scene`` on it.

    Returns
    -------
    (Frame, TrackingResult)
    """
    from ..camera import CameraParams
    from ..data import data_path
    from ..render import Renderer
    from ..tracking import Tracker

    h, w = frame.shape[:2]
    cam = camera if camera is not None else CameraParams.load(data_path("camera_para.dat"))
    if (cam.width, cam.height) != (w, h):
        cam = cam.resized(w, h)
    tracking = Tracker(cam, marker_specs(scene, markers or [])).process(frame)
    r = renderer if renderer is not None else Renderer(device, (w, h), mode)
    try:
        out = r.render(scene, frame, tracking, camera=cam)
    finally:
        if renderer is None:
            r.close()
    return out, tracking


def cost_summary(trace: Any) -> dict[str, dict[str, float]]:
    """Modelled ms / FPS of ``trace`` on each of COST_DEVICES."""
    from ..device import estimate

    out = {}
    for name in COST_DEVICES:
        c = estimate(trace, name)
        out[name] = {"ms": round(float(c.ms), 3), "fps": round(float(c.fps), 2)}
    return out


def run(args: argparse.Namespace) -> int:
    from .._io import write_png_atomic
    from .._output import emit_json
    from ..camera import CameraParams
    from ..scene import Scene

    out_path = Path(args.out)
    if out_path.suffix.lower() != ".png":
        raise ConfigError(f"--out must be a .png file, got {args.out!r}")
    scene = Scene.load(args.scene)
    frame = load_frame(args.frame)
    camera = CameraParams.load(args.camera) if args.camera else None
    out, tracking = track_and_render(
        scene, frame, camera=camera, markers=args.marker, device=args.device, mode=args.mode
    )
    write_png_atomic(out_path, out.image)
    found = [m.name for m in tracking.markers]
    if args.json:
        emit_json(
            {
                "passes": out.passes,
                "fragments": int(out.stats["fragments"]),
                "trace_events": int(out.stats["trace_events"]),
                "cost": cost_summary(out.trace),
                "out": str(out_path),
                "device": args.device,
                "markers": found,
            }
        )
    else:
        print(
            f"wrote {out_path} ({args.device}, markers: {', '.join(found) or 'none'}; "
            f"passes: {', '.join(out.passes)})",
            flush=True,
        )
    return 0
