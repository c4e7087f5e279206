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
    "MAX_CLIP_MM",
    "MAX_CONFIG_FILE_BYTES",
    "MAX_COORDINATE",
    "MAX_DEQP_FILE_BYTES",
    "MAX_DIFFUSE_TRIANGLES",
    "MAX_EXPRESSION_DEPTH",
    "MAX_FRAME_PIXELS",
    "MAX_FRAME_SIDE_PX",
    "MAX_IMAGE_FILE_BYTES",
    "MAX_IMAGE_SIDE_PX",
    "MAX_MACRO_NESTING",
    "MAX_MARKER_SIZE_MM",
    "MAX_NESTING_DEPTH",
    "MAX_OBJ_BYTES",
    "MAX_OBJ_FACES",
    "MAX_OBJ_VERTICES",
    "MAX_PATTERN_FILE_BYTES",
    "MAX_POINT_PX",
    "MAX_PREPROCESSED_TOKENS",
    "MAX_REFLECTION_TRIANGLES",
    "MAX_REFRACTION_TRIANGLES",
    "MAX_RENDER_SIZE_PX",
    "MAX_ROTATION_DEG",
    "MAX_SCALE",
    "MAX_SHADER_FILE_BYTES",
    "MAX_STRUCTURE_VALUES",
    "MAX_TRACE_FILE_BYTES",
    "MAX_TRANSLATION_MM",
    "MIN_MARKER_SIZE_MM",
    "MIN_SCALE",
]

#: Camera files (``camera_para.dat``, YAML, JSON), scene, device-profile, shader-manifest and
#: bundle-manifest files, and the ``.andar-output.json`` marker of an output folder.
MAX_CONFIG_FILE_BYTES = 4 * 2**20  # bytes (a real one is under 50 KB)
#: ARToolKit ``.patt`` files (a 64x64 pattern is about 200 KB).
MAX_PATTERN_FILE_BYTES = 2 * 2**20  # bytes
#: Recorded ``FrameTrace`` JSON files.
MAX_TRACE_FILE_BYTES = 256 * 2**20  # bytes
#: GLSL source files (each ``#include`` counted on its own).
MAX_SHADER_FILE_BYTES = 2**20  # bytes
#: dEQP shader-library ``.test`` files (the largest GLES2 one is about 190 KB).
MAX_DEQP_FILE_BYTES = 4 * 2**20  # bytes
#: Tokens of one shader stage after preprocessing (a real shader has a few thousand; the cap
#: stops exponential macro definitions such as ``#define B A A`` chains).
MAX_PREPROCESSED_TOKENS = 200_000  # tokens
#: Open blocks plus the operators of one statement in a shader stage: an upper bound on the
#: depth of glslang's syntax tree, whose text dump grows with the square of the depth (a
#: 500-term expression is 500 deep and dumps about 0.5 MB; 20,000 would dump 800 MB).
MAX_EXPRESSION_DEPTH = 2_000  # levels
#: Macro invocations nested inside macro arguments, ``F(F(F(...)))`` (real shaders: under 5).
MAX_MACRO_NESTING = 256  # levels
#: Levels of nested mappings and lists in a YAML or JSON file.
MAX_NESTING_DEPTH = 64  # levels (real files use at most 6)
#: Values (scalars, lists and mappings) a YAML file holds once its aliases are expanded.
MAX_STRUCTURE_VALUES = 200_000  # values (a 500-object scene holds about 15,000)
#: Width and height of a Renderer's screen (an 8192 x 8192 RGBA8 target is 256 MiB).
MAX_RENDER_SIZE_PX = 8192  # px per side

# ---------------------------------------------------------------------------------------------
# camera

#: Largest pixel coordinate (either axis, ideal or observed) the lens models take: 150,000 times
#: a 640-pixel image. Below it every polynomial model andar_py reads evaluates to a finite
#: number for any plausible factors (``|factor| <= 1e9``, focal length >= 1e-3 px); beyond it
#: the squared radius can overflow. ``ideal_to_observed`` and ``observed_to_ideal`` both
#: refuse points past it.
MAX_POINT_PX = 1e8  # px
#: GL near and far clip distances (1e9 km): far beyond anything a depth buffer resolves, and
#: small enough that every entry of the projection matrix stays finite (``2·far·near`` at most
#: 2e30, where ``far = 1e308`` overflowed to infinity).
MAX_CLIP_MM = 1e15  # mm

# ---------------------------------------------------------------------------------------------
# meshes and scenes

#: Largest coordinate of a mesh, a primitive's size and a placed object's reach from its
#: marker, mm (or an OBJ file's own units): float32 vertex buffers keep 1 mm steps up to
#: 2**24 = 1.7e7, and squared lengths stay finite in fp32.
MAX_COORDINATE = 1e7  # mm
#: ``transform.translate`` of a scene object, per axis: an object a kilometre from its marker
#: is far beyond any GL far plane (ARToolKit's default is 5 m).
MAX_TRANSLATION_MM = 1e6  # mm
#: ``transform.rotate`` Euler angles, per axis.
MAX_ROTATION_DEG = 360.0  # degrees
#: ``transform.scale``, per axis (magnitude; a negative scale mirrors).
MIN_SCALE = 1e-6  # unitless
#: ``transform.scale``, per axis (magnitude).
MAX_SCALE = 1e6  # unitless

#: Wavefront OBJ files (the Stanford bunny is 3 MB, a 1M-triangle scan about 80 MB).
MAX_OBJ_BYTES = 64 * 1024 * 1024  # bytes
#: Unique ``(v, vt, vn)`` corners of one OBJ mesh.
MAX_OBJ_VERTICES = 2_000_000  # vertices
#: Triangles of one OBJ mesh, after polygons are fanned into triangles.
MAX_OBJ_FACES = 4_000_000  # triangles

# Triangles of one scene object's mesh, by material (checked when the scene is read, before any
# rendering). Diffuse and reflective meshes only fill vertex buffers (2M-triangle primitives,
# the largest ``sphere``/``torus`` a scene can ask for, are well inside). A refractive mesh also
# needs d_N, Wyman's per-vertex thickness, ray cast through a BVH before its first frame: about
# 2-4 s per 65k triangles on a two-core machine, so the cap keeps that under a minute there.
#: Triangles of a mesh with a ``diffuse`` material.
MAX_DIFFUSE_TRIANGLES = 4_000_000  # triangles
#: Triangles of a mesh with a ``reflection`` material.
MAX_REFLECTION_TRIANGLES = 4_000_000  # triangles
#: Triangles of a mesh with a ``refraction`` material (8x the Stanford bunny).
MAX_REFRACTION_TRIANGLES = 500_000  # triangles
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

#: Width and height a camera file (``camera_para.dat``, YAML, JSON) may state; larger sizes are
#: refused as corrupt (``andar track`` further bounds what it builds by MAX_FRAME_PIXELS).
MAX_IMAGE_SIDE_PX = 1 << 16  # px
