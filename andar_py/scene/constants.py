"""Defaults of the scene package, each with its unit."""

from __future__ import annotations

# The size limits are documented with the package's other limits; re-exported here.
from ..limits import MAX_COORDINATE, MAX_OBJ_BYTES, MAX_OBJ_FACES, MAX_OBJ_VERTICES

__all__ = [
    "CUBE_FACE_PX",
    "DEFAULT_ETA",
    "DEFAULT_MARKER",
    "FRONT_TRIANGLES",
    "MAX_COORDINATE",
    "MAX_OBJ_BYTES",
    "MAX_OBJ_FACES",
    "MAX_OBJ_VERTICES",
    "SSBB_SCALE",
]

CUBE_FACE_PX = 256  # texels per cube-map face edge (the paper's Droid-friendly size)
SSBB_SCALE = 1.15  # SSBB growth about its centre before the cube fold (unitless, > 1)
# Triangles the image border is cut into for the front face. 32, not 16: `andar bench
# tradeoffs` puts 32 at 0.86 mean levels from the exact fold against 1.07 for 16 (front face
# 3.7 vs 5.0) at no measurable cost here and none in the device cost model.
FRONT_TRIANGLES = 32
DEFAULT_ETA = 1.2  # index of refraction of refractive materials (the paper's value)
DEFAULT_MARKER = "hiro"  # marker known to every scene: bundled patt.hiro
