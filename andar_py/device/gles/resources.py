"""The GL objects a :class:`~andar_py.device.DeviceContext` hands out, and the format tables.

Each value here is a plain record of what the *device* was asked for (size, format, sampling)
and what it made of it (``allocated``, ``complete`` and the :class:`~andar_py.profiles.rules.Rule`
that made it incomplete), beside the moderngl object that stands in for it on the desktop
(``gl``). The :class:`DeviceContext` owns every ``gl`` object and releases them all together.

Texture formats are named as the profiles name them: ``<base><bits>`` with base ``luminance``,
``luminance_alpha``, ``rgb``, ``rgba`` and bits ``8`` (unsigned byte), ``16f``
(GL_OES_texture_half_float), ``32f`` (GL_OES_texture_float), plus the packed 16-bit formats
``rgb565``, ``rgba4``, ``rgb5_a1`` (stored as 8-bit channels on the desktop).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...profiles.rules import Rule

__all__ = [
    "BASE_FORMATS",
    "COLOR_FORMATS",
    "CUBE_FACES",
    "DEPTH_BITS",
    "DTYPES",
    "MAG_FILTERS",
    "MIN_FILTERS",
    "PACKED_FORMATS",
    "WRAPS",
    "CubeMap",
    "Framebuffer",
    "Geometry",
    "Program",
    "Renderbuffer",
    "Texture",
    "is_pot",
    "label_of",
]

#: Cube faces in GL order (GL_TEXTURE_CUBE_MAP_POSITIVE_X + i).
CUBE_FACES: tuple[str, ...] = ("+x", "-x", "+y", "-y", "+z", "-z")

WRAPS = ("clamp", "repeat", "mirror")
MIN_FILTERS = (
    "nearest",
    "linear",
    "nearest_mipmap_nearest",
    "linear_mipmap_nearest",
    "nearest_mipmap_linear",
    "linear_mipmap_linear",
)
MAG_FILTERS = ("nearest", "linear")
#: Texel dtype name (moderngl's) → numpy dtype of the data uploaded.
DTYPES: dict[str, type[np.generic]] = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}
#: Components → ES 2.0 base internal format.
BASE_FORMATS = {1: "luminance", 2: "luminance_alpha", 3: "rgb", 4: "rgba"}
_BITS = {"f1": "8", "f2": "16f", "f4": "32f"}
#: Formats named by themselves → their components: unsigned-byte data, stored in 8-bit
#: channels on the desktop (the first three are 16 bits per texel on the device).
PACKED_FORMATS = {"rgb565": 3, "rgba4": 4, "rgb5_a1": 4, "alpha8": 1}
_SIXTEEN_BIT = ("rgb565", "rgba4", "rgb5_a1")
#: Every colour-renderable candidate format name → (components, dtype) it is created with.
COLOR_FORMATS: dict[str, tuple[int, str]] = {
    **{name: (PACKED_FORMATS[name], "f1") for name in _SIXTEEN_BIT},
    **{
        f"{base}{bits}": (comps, dt)
        for comps, base in BASE_FORMATS.items()
        for dt, bits in _BITS.items()
    },
}
#: Depth formats a texture or renderbuffer may ask for, bits.
DEPTH_BITS = (16, 24, 32)
_BYTES = {"f1": 1, "f2": 2, "f4": 4}


def is_pot(n: int) -> bool:
    """True when ``n`` is a positive power of two."""
    return n > 0 and (n & (n - 1)) == 0


def format_name(components: int, dtype: str) -> str:
    """The profile format name of ``components`` channels of ``dtype`` (``"rgb8"``, ...)."""
    return f"{BASE_FORMATS[components]}{_BITS[dtype]}"


def color_bytes_per_texel(fmt: str, components: int, dtype: str) -> int:
    """Bytes per texel as the device stores ``fmt`` (2 for the packed 16-bit formats)."""
    if fmt in _SIXTEEN_BIT:
        return 2
    return components * _BYTES[dtype]


def label_of(obj: Any) -> str:
    """``repr`` of an attachment's label for call descriptions (``"None"`` when absent)."""
    return repr(getattr(obj, "label", None)) if obj is not None else "None"


@dataclass(eq=False)
class Texture:
    """A 2D texture (or depth texture) created by ``DeviceContext.texture`` / ``depth_texture``.

    Attributes
    ----------
    label : str
    size : (int, int)
        (width, height) in texels.
    components : int
    dtype : {"f1", "f2", "f4"}
    fmt : str
        Profile format name (``"rgba8"``, ``"rgb16f"``, ``"depth24"``, ...).
    wrap, min_filter, mag_filter : str
    mipmap : bool
        Whether mipmaps exist (generated).
    depth : bool
        A depth texture.
    gl : moderngl.Texture
        A 1 x 1 stand-in when the device gave the texture no image (``allocated`` False).
    incomplete_rule : Rule or None
        The rule that makes the device sample it as (0, 0, 0, 1) (see :attr:`complete`).
    allocated : bool
        False when the device gave it no image (its uploads go nowhere).
    """

    label: str
    size: tuple[int, int]
    components: int
    dtype: str
    fmt: str
    wrap: str
    min_filter: str
    mag_filter: str
    mipmap: bool
    depth: bool
    gl: Any
    incomplete_rule: Rule | None = None
    allocated: bool = True

    @property
    def complete(self) -> bool:
        """False when the device would sample it as (0, 0, 0, 1) (``incomplete_rule`` says why)."""
        return self.incomplete_rule is None

    @property
    def npot(self) -> bool:
        """True when either side is not a power of two."""
        return not (is_pot(self.size[0]) and is_pot(self.size[1]))

    @property
    def bytes_per_texel(self) -> int:
        """Bytes per texel as the device stores it."""
        if self.depth:
            return {"depth32": 4, "depth24": 3}.get(self.fmt, 2)
        return color_bytes_per_texel(self.fmt, self.components, self.dtype)


@dataclass(eq=False)
class CubeMap:
    """A cube map created by ``DeviceContext.cube_map`` (``face_size`` texels square).

    Attributes are those of :class:`Texture` that apply (always CLAMP_TO_EDGE, no mipmaps).
    """

    label: str
    face_size: int
    components: int
    dtype: str
    fmt: str
    min_filter: str
    mag_filter: str
    gl: Any
    incomplete_rule: Rule | None = None
    allocated: bool = True

    @property
    def complete(self) -> bool:
        """False when the device would sample it as (0, 0, 0, 1) (``incomplete_rule`` says why)."""
        return self.incomplete_rule is None

    @property
    def size(self) -> tuple[int, int]:
        """(face_size, face_size)."""
        return (self.face_size, self.face_size)

    @property
    def bytes_per_texel(self) -> int:
        """Bytes per texel as the device stores it."""
        return color_bytes_per_texel(self.fmt, self.components, self.dtype)


@dataclass(eq=False)
class Renderbuffer:
    """A colour or depth renderbuffer created by ``DeviceContext.renderbuffer``.

    ``bits`` is the depth size (0 for colour); ``allocated`` is False when the device gave it
    no storage, and ``incomplete_rule`` then says why (a framebuffer using it is incomplete).
    """

    label: str
    size: tuple[int, int]
    depth: bool
    bits: int
    fmt: str
    gl: Any
    allocated: bool = True
    incomplete_rule: Rule | None = None


@dataclass(eq=False)
class Framebuffer:
    """A framebuffer object created by ``DeviceContext.framebuffer``.

    ``face`` is the cube face (0..5) attached with ``DeviceContext.attach_cube_face``, and
    ``cube`` the cube map; ``incomplete_rule`` is the rule that makes the device report it
    incomplete (:attr:`complete` False: its clears and draws are then dropped).
    """

    label: str
    size: tuple[int, int]
    color: Texture | Renderbuffer | None
    depth: Texture | Renderbuffer | None
    gl: Any
    cube: CubeMap | None = None
    face: int | None = None
    incomplete_rule: Rule | None = None

    @property
    def complete(self) -> bool:
        """False when the device would report it incomplete (``incomplete_rule`` says why)."""
        return self.incomplete_rule is None

    @property
    def target(self) -> str:
        """The trace name of what this framebuffer draws into (``label`` or ``label:+x``)."""
        return self.label if self.face is None else f"{self.label}:{CUBE_FACES[self.face]}"

    def attached(self, tex: Any) -> bool:
        """Whether ``tex`` is one of this framebuffer's attachments."""
        return (
            tex is self.color or tex is self.depth or (tex is self.cube and self.face is not None)
        )

    @property
    def color_bytes_per_pixel(self) -> int:
        """Bytes per pixel of the colour attachment (RGBA8 unless a texture says otherwise)."""
        if isinstance(self.color, Texture):
            return self.color.bytes_per_texel
        return 4

    @property
    def depth_bytes_per_pixel(self) -> int:
        """Bytes per pixel of the depth attachment (0 without one)."""
        if isinstance(self.depth, Renderbuffer):
            return self.depth.bits // 8
        if isinstance(self.depth, Texture):
            return self.depth.bytes_per_texel
        return 0


@dataclass(eq=False)
class Program:
    """A linked program created by ``DeviceContext.program``.

    Attributes
    ----------
    label : str
    vertex, fragment : ShaderSource
    gl : moderngl.Program
    cycles_per_fragment : float
        Static ALU cycles per fragment on one pipe (the shader validator's count).
    texture_lookups_per_fragment : float
    report : ProgramReport
        The shader validator's report (``andar_py.glsl.analyze_program``).
    violations : tuple of Rule
        Rules the program breaks on this profile (emulate mode only; strict raised).
    samplers : tuple of str
        The program's active sampler uniforms.
    """

    label: str
    vertex: Any
    fragment: Any
    gl: Any
    cycles_per_fragment: float
    texture_lookups_per_fragment: float
    report: Any = None
    violations: tuple[Rule, ...] = ()
    samplers: tuple[str, ...] = ()


@dataclass(eq=False)
class Geometry:
    """Vertex data for ``DeviceContext.draw``: one float32 buffer per attribute (+ indices).

    Attributes
    ----------
    label : str
    arrays : dict
        Attribute name → (moderngl.Buffer, components): each buffer holds ``vertex_count``
        rows of ``components`` float32.
    vertex_count : int
    index_buffer : moderngl.Buffer or None
        uint32 indices (the device's 16-bit limit is checked, not the storage).
    index_count : int
    invalid_rule : Rule or None
        Why the device rejects this geometry's draws (``element_index_uint``).

    VAOs are built per program on first use (attributes a program does not use are skipped).
    """

    label: str
    arrays: dict[str, tuple[Any, int]]
    vertex_count: int
    index_buffer: Any = None
    index_count: int = 0
    invalid_rule: Rule | None = None
    _vaos: dict[int, Any] = field(default_factory=dict)

    @property
    def count(self) -> int:
        """Vertices a full draw issues (indices when indexed)."""
        return self.index_count if self.index_buffer is not None else self.vertex_count
