"""The documented limits on what andar_py reads, each with its unit.

Every limit is enforced before the work it protects starts, and the error that enforces it
names the limit (``andar_py.limits.MAX_CONFIG_FILE_BYTES``), the file and the value found. The
numbers are far above anything a real file of that kind holds; they exist so that a hostile or
broken input (``/dev/zero``, a YAML alias bomb, a 1,000-level nesting) fails fast and small
instead of running the machine out of memory.
"""

from __future__ import annotations

__all__ = [
    "DEFAULT_MARKER_SIZE_MM",
    "MAX_CONFIG_FILE_BYTES",
    "MAX_FRAME_PIXELS",
    "MAX_FRAME_SIDE_PX",
    "MAX_IMAGE_FILE_BYTES",
    "MAX_MARKER_SIZE_MM",
    "MAX_NESTING_DEPTH",
    "MAX_PATTERN_FILE_BYTES",
    "MAX_SHADER_FILE_BYTES",
    "MAX_STRUCTURE_VALUES",
    "MAX_TRACE_FILE_BYTES",
    "MIN_MARKER_SIZE_MM",
]

#: Camera YAML/JSON, scene, device-profile, shader-manifest and bundle-manifest files.
MAX_CONFIG_FILE_BYTES = 4 * 2**20  # bytes (a real one is under 50 KB)
#: ARToolKit ``.patt`` files and ``camera_para.dat`` (a 64x64 pattern is about 200 KB).
MAX_PATTERN_FILE_BYTES = 2 * 2**20  # bytes
#: Recorded ``FrameTrace`` JSON files.
MAX_TRACE_FILE_BYTES = 256 * 2**20  # bytes
#: GLSL source files (each ``#include`` counted on its own).
MAX_SHADER_FILE_BYTES = 2**20  # bytes
#: Levels of nested mappings and lists in a YAML or JSON file.
MAX_NESTING_DEPTH = 64  # levels (real files use at most 6)
#: Values (scalars, lists and mappings) a YAML file holds once its aliases are expanded.
MAX_STRUCTURE_VALUES = 200_000  # values (a 500-object scene holds about 15,000)
#: Image files read as camera frames (``andar track``, ``andar render --frame``).
MAX_IMAGE_FILE_BYTES = 512 * 2**20  # bytes (a 64-megapixel PNG is under 200 MB)
#: Width or height of a camera frame (image, video frame, raw buffer) and of a camera model.
MAX_FRAME_SIDE_PX = 16384  # px (an 8K video frame is 7680 wide)
#: Pixels of a camera frame, checked against the size a file *declares* before decoding it.
MAX_FRAME_PIXELS = 64 * 2**20  # px (about 8K x 8K; a 200-megapixel photo needs 0.6 GB as BGR)
#: Printed side of a square marker, black border included (``MarkerSpec``, ``--marker``, scene
#: and bundle markers): from a fingernail to a building's wall.
MIN_MARKER_SIZE_MM = 1.0  # mm
MAX_MARKER_SIZE_MM = 100_000.0  # mm (100 m)
#: The side assumed when none is given: AndAR's sample markers (``ARObject``'s markerWidth),
#: the bundled Hiro print.
DEFAULT_MARKER_SIZE_MM = 80.0  # mm
