"""Square-marker tracking: AndAR's camera-frame → marker → pose → OpenGL-matrix pipeline.

Modules: :mod:`.patterns` (``.patt`` files, training, matching), :mod:`.candidates` (threshold,
contours, quads), :mod:`.screen` (cheap tests of unrefined quads), :mod:`.edges` (``arGetLine``
and subpixel side lines), :mod:`.lens` (the undistortion table), :mod:`.pose` (estimators),
:mod:`.specs` (:class:`MarkerSpec`, the one ``NAME=PATT[:SIZE_MM]`` parser, the size range),
:mod:`.tracker` (the :class:`Tracker`), :mod:`.smoothing` (pose filters).
Synthetic frames with ground truth live in :mod:`andar_py.bench.synth`.

Conventions
-----------
- Image: origin top-left, x right, y down, pixel centres at integer coordinates.
- Marker frame: origin at the square's centre, x right, y up, z toward the viewer, mm. Corners
  TL, TR, BR, BL as printed: ``(-s/2, +s/2, 0)``, ``(+s/2, +s/2, 0)``, ``(+s/2, -s/2, 0)``,
  ``(-s/2, -s/2, 0)``.
- Camera frame: x right, y down, z forward; ``rotation`` / ``translation`` map marker → camera.
- ``MarkerPose.modelview`` is the (4, 4) row-major ``arglCameraViewRH`` matrix; JSON and GL get
  it column-major (16 floats).

Example::

    import andar_py as ar
    cam = ar.CameraParams.load("camera_para.dat")
    tracker = ar.Tracker(cam, [ar.MarkerSpec("hiro", ar.Pattern.load("patt.hiro"), 80.0)])
    result = tracker.process(frame)
    hiro = result.get("hiro")
"""

from __future__ import annotations

from .patterns import MatchMode, Pattern
from .smoothing import OneEuroPoseFilter
from .specs import DEFAULT_MARKER_SIZE_MM, MarkerArg, MarkerSpec, marker_size_mm, parse_marker
from .tracker import MarkerPose, Tracker, TrackingResult

__all__ = [
    "DEFAULT_MARKER_SIZE_MM",
    "MarkerArg",
    "MarkerPose",
    "MarkerSpec",
    "MatchMode",
    "OneEuroPoseFilter",
    "Pattern",
    "Tracker",
    "TrackingResult",
    "marker_size_mm",
    "parse_marker",
]
