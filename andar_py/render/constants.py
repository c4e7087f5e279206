"""Defaults of the render package, each with its unit."""

from __future__ import annotations

__all__ = [
    "FOLD_MARGIN_FRACTION",
    "FOLD_MARGIN_MIN_PX",
    "FOLD_MIN_HALF_PX",
    "FOLD_SIDE_FRACTION",
    "FRAGMENT_UNITS_PER_MM",
    "FRONT_RINGS",
    "LIGHT_DIR_EYE",
    "NEAR_PAD_MM",
    "RENDER_SIZE",
    "SHADOW_GROWTH",
    "SHADOW_LIFT_MM",
    "SHADOW_STRENGTH",
]

RENDER_SIZE = (640, 480)  # px, the paper's camera preview size
# The scaled SSBB is kept this far inside the image so no side trapezoid collapses.
FOLD_MARGIN_FRACTION = 0.02  # of min(width, height)
FOLD_MARGIN_MIN_PX = 2.0  # px
FOLD_MIN_HALF_PX = 2.0  # px, smallest half-size of the back-face rectangle (SSBB at a point)
# The side faces end halfway between the SSBB corners and the image corners (the paper:
# "we then find the midpoints of the lines from the corrected SSBB and the corners of the
# image"); the ring outside that rectangle becomes the front face.
FOLD_SIDE_FRACTION = 0.5
FRONT_RINGS = 6  # rings each front-face sector is cut into (continuity between sectors)
LIGHT_DIR_EYE = (-0.35, 0.55, 0.76)  # unit-ish, toward the light, eye space (upper left, front)
NEAR_PAD_MM = 1.0  # mm, extra room around an object's depth range for packed depth
# Fragment shaders get lengths in decimetres: mediump may be fp16 (max 65504), and a squared
# eye distance in mm would overflow it. Must match FRAGMENT_UNITS_PER_MM in object.vert.
FRAGMENT_UNITS_PER_MM = 0.01  # dm per mm
# Contact shadows (scene option ``shadows: true``).
SHADOW_STRENGTH = 0.55  # alpha at the centre of the shadow of an object resting on the marker
SHADOW_GROWTH = 1.25  # the shadow's ellipse is this much wider than the object's footprint
SHADOW_LIFT_MM = 0.2  # mm above the marker plane (no depth test against the frame anyway)
