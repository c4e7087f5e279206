"""DeviceContext: a moderngl (EGL) context that behaves like a 2010-era GLES 2.0 device.

The renderer creates every texture, cube map, depth texture, renderbuffer, framebuffer and
program through a :class:`DeviceContext`, and issues every clear, draw and readback through it.
Each call is checked against the :class:`~andar_py.device.DeviceProfile` and recorded in a
:class:`~andar_py.device.FrameTrace` (fragment counts from samples-passed queries).

Modes
-----
``"strict"``
    A call the device could not do raises :class:`~andar_py.errors.ProfileViolation`
    ``(rule, call, profile, detail)``.
``"emulate"``
    The call does what the device did, and a warning (rule, call, detail) is recorded in the
    trace. What the device did, per rule (``rule`` names in quotes):

    ============================ ==========================================================
    rule                         emulate
    ============================ ==========================================================
    ``texture_size``,            GL_INVALID_VALUE: the texture gets no image, so it is
    ``cube_map_size``            incomplete and samples (0, 0, 0, 1); uploads are ignored.
    ``renderbuffer_size``        no storage: a framebuffer using it is incomplete; clears
                                 and draws into it are dropped (GL_INVALID_FRAMEBUFFER_OPERATION).
    ``viewport_size``            the viewport is clamped to MAX_VIEWPORT_DIMS.
    ``npot_wrap``,               ES 2.0 §3.8.2: the NPOT texture is incomplete and samples
    ``npot_mipmap``              (0, 0, 0, 1) -- a black texture is bound in its place.
    ``npot_generate_mipmap``     GL_INVALID_OPERATION: no mipmaps are made.
    ``mipmap_incomplete``        a mipmap filter without mipmaps: incomplete, samples black.
    ``format_sample``            the format cannot be a texture: no image, samples black.
    ``format_filter``            LINEAR on a float format without ``*_linear``: samples black.
    ``format_render``            framebuffer incomplete (unsupported): its draws are dropped.
    ``depth_texture``            no GL_OES_depth_texture: rendering into it "works", sampling
                                 it gives solid black -- the paper's refraction result.
    ``depth_renderbuffer_bits``  the depth format is invalid: framebuffer incomplete.
    ``feedback_loop``            ES 2.0 §4.4.3 undefined: the draw samples the texture's
                                 *previous* contents (what a tiler does), via a snapshot.
    ``fragment_highp``,          compile/link failures on the device; emulate records the
    ``vertex_texture_fetch``,    warning and renders anyway so the rest of the frame can be
    ``uniform_packing``,         inspected (llvmpipe has the resources). Rule names are the
    ``varying_packing``,         shader validator's (andar_py.glsl.analyze_program).
    ``attribute_count``,
    ``sampler_count``
    ``texture_units``            more samplers than MAX_TEXTURE_IMAGE_UNITS: extra ones black.
    ``element_index_uint``       32-bit indices without GL_OES_element_index_uint:
                                 GL_INVALID_ENUM, draws of that geometry do nothing.
    ============================ ==========================================================

Conventions
-----------
- The "screen" is an offscreen RGBA8 framebuffer of ``size`` with a depth renderbuffer of the
  profile's depth bits (16 on Tegra 2, so its z-fighting shows). Headless: nothing is shown.
  Depth *textures* are 24-bit (only the desktop profile can sample them).
- Texture rows are uploaded in order: ``data[0]`` becomes texture row t = 0 (GL's bottom row).
  :meth:`DeviceContext.read` returns images with origin top-left (rows flipped from GL).
- Matrices passed as ``uniforms`` may be numpy (4, 4) / (3, 3) row-major (transposed to GL's
  column-major here) or flat (16,) / (9,) already column-major float32.
- Cube faces are numbered as GL: 0..5 = +X, -X, +Y, -Y, +Z, -Z.
"""

from __future__ import annotations

import enum
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ..errors import ConfigError, ProfileViolation, RenderError, ShaderError
from ..profiles import DeviceProfile, load_profile
from . import _glraw
from .trace import SCREEN, Draw, FrameTrace, TraceBuilder

if TYPE_CHECKING:
    import moderngl

    from ..glsl.source import ShaderSource

__all__ = [
    "CUBE_FACES",
    "FALLBACK_CYCLES_PER_FRAGMENT",
    "CubeMap",
    "DeviceContext",
    "Framebuffer",
    "Geometry",
    "Mode",
    "Program",
    "Renderbuffer",
    "Texture",
]

#: Cube faces in GL order (GL_TEXTURE_CUBE_MAP_POSITIVE_X + i).
CUBE_FACES: tuple[str, ...] = ("+x", "-x", "+y", "-y", "+z", "-z")

#: Shader ALU cycles per fragment on one pipe, used only when the shader validator's static
#: op count (andar_py.glsl.analyze_program) is not available. A textured pass with a few
#: arithmetic ops costs about this on a 2010 mobile pipe (devices.md calibration hints).
FALLBACK_CYCLES_PER_FRAGMENT = 8.0  # cycles / fragment
#: ...plus this many per texture lookup found in the fragment source (fallback only).
FALLBACK_CYCLES_PER_LOOKUP = 2.0  # cycles / lookup

_WRAPS = ("clamp", "repeat", "mirror")
_MIN_FILTERS = (
    "nearest",
    "linear",
    "nearest_mipmap_nearest",
    "linear_mipmap_nearest",
    "nearest_mipmap_linear",
    "linear_mipmap_linear",
)
_MAG_FILTERS = ("nearest", "linear")
_DTYPES = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}
_BASE = {1: "luminance", 2: "luminance_alpha", 3: "rgb", 4: "rgba"}
_BITS = {"f1": "8", "f2": "16f", "f4": "32f"}
# Formats stored in 8-bit channels on the desktop (the device's packed formats).
_PACKED = {"rgb565": 3, "rgba4": 4, "rgb5_a1": 4, "alpha8": 1}
_MODES = {
    "points": ("POINTS", lambda v: v),
    "lines": ("LINES", lambda v: v // 2),
    "line_strip": ("LINE_STRIP", lambda v: max(v - 1, 0)),
    "line_loop": ("LINE_LOOP", lambda v: v if v > 1 else 0),
    "triangles": ("TRIANGLES", lambda v: v // 3),
    "triangle_strip": ("TRIANGLE_STRIP", lambda v: max(v - 2, 0)),
    "triangle_fan": ("TRIANGLE_FAN", lambda v: max(v - 2, 0)),
}
_DEPTH_FUNCS = {"<", "<=", ">", ">=", "==", "!=", "always", "never"}
_SAMPLER_GL_TYPES = (0x8B5E, 0x8B60)  # GL_SAMPLER_2D, GL_SAMPLER_CUBE


class Mode(str, enum.Enum):
    """How a :class:`DeviceContext` treats a call the device could not do."""

    STRICT = "strict"
    EMULATE = "emulate"


def _is_pot(n: int) -> bool:
    return n > 0 and (n & (n - 1)) == 0


@dataclass(eq=False)
class Texture:
    """A 2D texture (or depth texture) created by :meth:`DeviceContext.texture`.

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
    complete : bool
        False when the device would sample it as (0, 0, 0, 1).
    incomplete_rule : str or None
        The rule that made it incomplete.
    gl : moderngl.Texture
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
    complete: bool = True
    incomplete_rule: str | None = None
    allocated: bool = True

    @property
    def npot(self) -> bool:
        """True when either side is not a power of two."""
        return not (_is_pot(self.size[0]) and _is_pot(self.size[1]))

    @property
    def bytes_per_texel(self) -> int:
        """Bytes per texel as the device stores it."""
        if self.depth:
            return 4 if self.fmt == "depth32" else (3 if self.fmt == "depth24" else 2)
        if self.fmt in ("rgb565", "rgba4", "rgb5_a1"):
            return 2
        return self.components * {"f1": 1, "f2": 2, "f4": 4}[self.dtype]


@dataclass(eq=False)
class CubeMap:
    """A cube map created by :meth:`DeviceContext.cube_map` (``face_size`` texels square)."""

    label: str
    face_size: int
    components: int
    dtype: str
    fmt: str
    min_filter: str
    mag_filter: str
    gl: Any
    complete: bool = True
    incomplete_rule: str | None = None
    allocated: bool = True

    @property
    def size(self) -> tuple[int, int]:
        """(face_size, face_size)."""
        return (self.face_size, self.face_size)


@dataclass(eq=False)
class Renderbuffer:
    """A colour or depth renderbuffer created by :meth:`DeviceContext.renderbuffer`."""

    label: str
    size: tuple[int, int]
    depth: bool
    bits: int
    fmt: str
    gl: Any
    allocated: bool = True


@dataclass(eq=False)
class Framebuffer:
    """A framebuffer object created by :meth:`DeviceContext.framebuffer`.

    ``face`` is the cube face (0..5) attached with :meth:`DeviceContext.attach_cube_face`, and
    ``cube`` the cube map; ``complete`` is False when the device would report it incomplete
    (``incomplete_rule`` says why).
    """

    label: str
    size: tuple[int, int]
    color: Texture | Renderbuffer | None
    depth: Texture | Renderbuffer | None
    gl: Any
    cube: CubeMap | None = None
    face: int | None = None
    complete: bool = True
    incomplete_rule: str | None = None

    @property
    def target(self) -> str:
        """The trace name of what this framebuffer draws into (``label`` or ``label:+x``)."""
        return self.label if self.face is None else f"{self.label}:{CUBE_FACES[self.face]}"

    def attached(self, tex: Any) -> bool:
        """Whether ``tex`` is one of this framebuffer's attachments."""
        return (
            tex is self.color or tex is self.depth or (tex is self.cube and self.face is not None)
        )


@dataclass(eq=False)
class Program:
    """A linked program created by :meth:`DeviceContext.program`.

    Attributes
    ----------
    label : str
    vertex, fragment : ShaderSource
    gl : moderngl.Program
    cycles_per_fragment : float
        Static ALU cycles per fragment (the shader validator's count, or the fallback).
    texture_lookups_per_fragment : float
    report : ProgramReport or None
        The shader validator's report, when available.
    violations : tuple of str
        Rules the program breaks on this profile (emulate mode only; strict raised).
    """

    label: str
    vertex: Any
    fragment: Any
    gl: Any
    cycles_per_fragment: float
    texture_lookups_per_fragment: float
    report: Any = None
    violations: tuple[str, ...] = ()
    samplers: tuple[str, ...] = ()


@dataclass(eq=False)
class Geometry:
    """Vertex data for :meth:`DeviceContext.draw`: one buffer per attribute (+ indices).

    VAOs are built per program on first use (attributes a program does not use are skipped).
    """

    label: str
    arrays: dict[str, tuple[Any, int]]  # attribute → (moderngl.Buffer, components)
    vertex_count: int
    index_buffer: Any = None
    index_count: int = 0
    invalid_rule: str | None = None
    _vaos: dict[int, Any] = field(default_factory=dict)

    @property
    def count(self) -> int:
        """Vertices a full draw issues (indices when indexed)."""
        return self.index_count if self.index_buffer is not None else self.vertex_count


class DeviceContext:
    """A profile-guarded GLES 2.0 context over moderngl, recording a :class:`FrameTrace`.

    Parameters
    ----------
    profile : DeviceProfile or str
        A profile or a bundled name (``"droid"``, ``"harmony"``, ``"xoom"``, ``"es2-minimum"``,
        ``"desktop"``) or a YAML path.
    mode : {"emulate", "strict"}
        See the module docstring.
    size : (int, int), optional
        Screen size in pixels; default the profile's display size.
    ctx : moderngl.Context, optional
        An existing context to share (tests pass one session context). Default: a new
        standalone EGL context, released by :meth:`release`.

    Raises
    ------
    RenderError
        No EGL context could be created (with an install hint).
    ProfileViolation
        strict mode and ``size`` exceeds MAX_VIEWPORT_DIMS.

    Examples
    --------
    >>> dc = DeviceContext("droid", "emulate", size=(854, 480))            # doctest: +SKIP
    >>> cam = dc.texture("camera", (640, 480), 3)                           # NPOT, clamp, linear
    >>> dc.upload(cam, frame_rgb)                                           # (480, 640, 3) uint8
    >>> dc.bind_framebuffer("screen"); dc.clear((0, 0, 0, 1))
    >>> dc.draw(prog, quad, textures={"u_camera": cam}, depth_test=False)
    >>> trace = dc.end_frame()
    """

    def __init__(
        self,
        profile: DeviceProfile | str,
        mode: Mode | str = "emulate",
        *,
        size: tuple[int, int] | None = None,
        ctx: moderngl.Context | None = None,
    ) -> None:
        self.profile = load_profile(profile)
        try:
            self.mode = Mode(mode)
        except ValueError:
            raise ConfigError(f"mode must be 'strict' or 'emulate', got {mode!r}") from None
        if size is None:
            size = self.profile.display.size
        self.size = self._check_size_arg("size", size)
        self._labels: set[str] = set()
        self._builder = TraceBuilder(self._meta())
        # (event index, samples-passed query) of draws whose count is read only when the
        # trace is (``draw(..., count=False)``): reading a query right after its draw makes
        # the driver finish the whole frame so far, once per draw.
        self._pending: list[tuple[int, Any]] = []
        self._black: dict[str, Any] = {}
        self._programs_bound: str | None = None
        # the window may exceed MAX_VIEWPORT_DIMS (strict raises before any GL object exists)
        self._clamp_viewport((0, 0, *self.size), f"DeviceContext(size={self.size!r})")
        import moderngl as _mgl

        self._mgl = _mgl
        self._own_ctx = ctx is None
        if ctx is None:
            try:
                ctx = _mgl.create_standalone_context(backend="egl")  # type: ignore[arg-type]
            except Exception as exc:
                raise RenderError(
                    f"no EGL OpenGL context could be created ({exc}); install Mesa's EGL and "
                    "llvmpipe: 'apt-get install libegl-mesa0 libgl1-mesa-dri' (Debian/Ubuntu)"
                ) from exc
        self.ctx: Any = ctx
        self.make_current()  # a shared ctx may not be the current one (see make_current)
        color = ctx.renderbuffer(self.size, 4)
        depth = ctx.depth_renderbuffer(self.size)
        if self.profile.depth_bits != 24:
            _glraw.set_depth_storage(depth.glo, self.profile.depth_bits, self.size)
        self.screen = Framebuffer(
            SCREEN,
            self.size,
            Renderbuffer("screen.color", self.size, False, 0, "rgba8", color),
            Renderbuffer("screen.depth", self.size, True, self.profile.depth_bits, "", depth),
            ctx.framebuffer([color], depth),
        )
        self._bound: Framebuffer = self.screen
        self._use(self.screen)  # GL's own binding must match: a standalone ctx has no window
        self._owned: list[Any] = [color, depth, self.screen.gl]

    # ------------------------------------------------------------------------------------
    # frames and traces

    def _meta(self) -> dict[str, Any]:
        return {
            "device": self.profile.name,
            "mode": self.mode.value,
            "size": tuple(self.size),
            "depth_bits": self.profile.depth_bits,
        }

    @property
    def trace(self) -> FrameTrace:
        """The events recorded since :meth:`begin_frame` (a snapshot)."""
        self._resolve_pending()
        return self._builder.build()

    def _resolve_pending(self) -> None:
        """Read the deferred samples-passed queries into their draw events."""
        pending, self._pending = self._pending, []
        for index, query in pending:
            try:
                event = self._builder.events[index]
                if isinstance(event, Draw):
                    self._builder.events[index] = replace(event, fragments=int(query.samples))
            finally:
                _release_query(query)

    @property
    def strict(self) -> bool:
        """True in strict mode."""
        return self.mode is Mode.STRICT

    def begin_frame(self, **meta: Any) -> None:
        """Start a new trace. ``meta`` (e.g. ``camera_size=(640, 480)``) is stored with it.

        The currently bound framebuffer stays bound; a bind event for it is recorded first so
        the trace is self-contained.
        """
        self.make_current()
        self._resolve_pending()
        self._builder = TraceBuilder({**self._meta(), **meta})
        self._programs_bound = None
        self._record_bind(self._bound)

    def end_frame(self) -> FrameTrace:
        """Finish the frame (``ctx.finish()``) and return its trace; a new one begins."""
        self.ctx.finish()
        self._resolve_pending()
        out = self._builder.build()
        self._builder = TraceBuilder(self._meta())
        self._programs_bound = None
        return out

    def warn(self, rule: str, call: str, detail: str) -> None:
        """Record a warning in the trace (used by the rules; callers may add their own)."""
        self._builder.warn(rule, call, detail)

    def _violate(self, rule: str, call: str, detail: str) -> None:
        """Strict: raise ProfileViolation. Emulate: record the warning and return."""
        if self.strict:
            raise ProfileViolation(rule, call, self.profile.name, detail)
        self._builder.warn(rule, call, detail)

    def make_current(self) -> None:
        """Make this object's GL context the calling thread's current one.

        GL calls go to whichever context is current, and creating a second standalone
        context (a second :class:`DeviceContext` or ``Renderer``) makes that one current:
        without this, the first would draw into the second's objects. :meth:`begin_frame`
        and :meth:`release` call it, so a frame's calls always reach their own context.
        """
        self.ctx.__enter__()
        # Another DeviceContext on the same moderngl context may have bound its own target.
        bound = getattr(self, "_bound", None)
        if bound is not None:
            self._use(bound)

    def release(self) -> None:
        """Release every GL object made here (and the context if this object created it)."""
        self.make_current()
        try:
            # moderngl re-binds the "current" framebuffer after creating others: make it the
            # context's default one, not one of ours that is about to be deleted.
            self.ctx.detect_framebuffer(0).use()
        except Exception:  # no default framebuffer to park on: nothing to protect
            pass
        for obj in self._owned:
            try:
                obj.release()
            except Exception:  # already released with its owner
                pass
        self._owned.clear()
        if self._own_ctx:
            self.ctx.release()

    def __enter__(self) -> DeviceContext:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()

    # ------------------------------------------------------------------------------------
    # argument checks

    def _label(self, label: str) -> str:
        if not isinstance(label, str) or not label or label == SCREEN or ":" in label:
            raise ConfigError(
                f"label must be a non-empty string other than 'screen' and without ':', "
                f"got {label!r}"
            )
        base, n = label, 2
        while label in self._labels:  # labels are unique so traces stay unambiguous
            label = f"{base}#{n}"
            n += 1
        self._labels.add(label)
        return label

    @staticmethod
    def _check_size_arg(name: str, size: Any) -> tuple[int, int]:
        try:
            w, h = size
        except (TypeError, ValueError):
            raise ConfigError(f"{name} must be (width, height), got {size!r}") from None
        if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in (w, h)):
            raise ConfigError(f"{name} must be two integers, got {size!r}")
        if w < 1 or h < 1:
            raise ConfigError(f"{name} must be positive, got {size!r}")
        return (int(w), int(h))

    @staticmethod
    def _choice(name: str, value: Any, allowed: Sequence[str]) -> str:
        if value not in allowed:
            raise ConfigError(f"{name} must be one of {list(allowed)}, got {value!r}")
        return str(value)

    def _clamp_viewport(
        self, vp: tuple[int, int, int, int], call: str
    ) -> tuple[int, int, int, int]:
        limit = self.profile.limits["MAX_VIEWPORT_DIMS"]
        x, y, w, h = vp
        if w > limit or h > limit:
            self._violate(
                "viewport_size",
                call,
                f"viewport {w}x{h} exceeds MAX_VIEWPORT_DIMS {limit}; the device clamps it",
            )
            w, h = min(w, limit), min(h, limit)
        return (x, y, w, h)

    def _format_name(self, components: int, dtype: str, fmt: str | None) -> str:
        if fmt is not None:
            if fmt in _PACKED:
                if _PACKED[fmt] != components or dtype != "f1":
                    raise ConfigError(
                        f"fmt {fmt!r} needs components={_PACKED[fmt]} and dtype='f1', got "
                        f"components={components!r}, dtype={dtype!r}"
                    )
                return fmt
            expected = f"{_BASE[components]}{_BITS[dtype]}"
            if fmt != expected:
                raise ConfigError(
                    f"fmt {fmt!r} does not match components={components!r}, dtype={dtype!r} "
                    f"(that is {expected!r})"
                )
            return fmt
        return f"{_BASE[components]}{_BITS[dtype]}"

    def _black_texture(self, kind: str) -> Any:
        """The (0, 0, 0, 1) texture bound in place of an incomplete one."""
        tex = self._black.get(kind)
        if tex is None:
            px = bytes([0, 0, 0, 255])
            if kind == "cube":
                tex = self.ctx.texture_cube((1, 1), 4)
                for f in range(6):
                    tex.write(f, px)
            else:
                tex = self.ctx.texture((1, 1), 4, px)
            tex.filter = (self._mgl.NEAREST, self._mgl.NEAREST)
            self._black[kind] = tex
            self._owned.append(tex)
        return tex

    # ------------------------------------------------------------------------------------
    # resources

    def texture(
        self,
        label: str,
        size: tuple[int, int],
        components: int = 4,
        *,
        dtype: Literal["f1", "f2", "f4"] = "f1",
        data: np.ndarray | bytes | None = None,
        wrap: Literal["clamp", "repeat", "mirror"] = "clamp",
        min_filter: str = "linear",
        mag_filter: str = "linear",
        mipmap: bool = False,
        fmt: str | None = None,
    ) -> Texture:
        """Create a 2D colour texture (``glTexImage2D``), optionally with initial data.

        Parameters
        ----------
        label : str
            Name in the trace (made unique with ``#2``, ``#3``... if reused).
        size : (int, int)
            (width, height) in texels.
        components : {1, 2, 3, 4}
            LUMINANCE, LUMINANCE_ALPHA, RGB, RGBA.
        dtype : {"f1", "f2", "f4"}
            Unsigned byte, half float (GL_OES_texture_half_float), float (GL_OES_texture_float).
        data : (H, W, components) uint8 / float16 / float32 ndarray or bytes, optional
            Initial contents (recorded as an upload). Rows in order: ``data[0]`` is t = 0.
        wrap : {"clamp", "repeat", "mirror"}
            Both axes. NPOT textures need ``"clamp"`` in core ES 2.0.
        min_filter : {"nearest", "linear", "*_mipmap_*"}
            A mipmap filter needs ``mipmap=True`` (and, for NPOT, the extension).
        mag_filter : {"nearest", "linear"}
        mipmap : bool
            Generate mipmaps after each upload (``glGenerateMipmap``).
        fmt : str, optional
            A profile format name, e.g. ``"rgb565"`` (stored as 8-bit here); default from
            ``components`` and ``dtype`` (``"rgb8"``, ``"rgba16f"``, ...).

        Returns
        -------
        Texture

        Raises
        ------
        ConfigError
            Bad arguments (size, components, dtype, names).
        ProfileViolation
            strict mode: ``texture_size``, ``npot_wrap``, ``npot_mipmap``,
            ``npot_generate_mipmap``, ``mipmap_incomplete``, ``format_sample``, ``format_filter``.
        """
        label = self._label(label)
        size = self._check_size_arg("size", size)
        if components not in _BASE:
            raise ConfigError(f"components must be 1, 2, 3 or 4, got {components!r}")
        self._choice("dtype", dtype, tuple(_DTYPES))
        self._choice("wrap", wrap, _WRAPS)
        self._choice("min_filter", min_filter, _MIN_FILTERS)
        self._choice("mag_filter", mag_filter, _MAG_FILTERS)
        name = self._format_name(components, dtype, fmt)
        call = (
            f"texture({label!r}, size={size!r}, components={components}, dtype={dtype!r}, "
            f"wrap={wrap!r}, min_filter={min_filter!r}, mipmap={mipmap!r})"
        )
        p = self.profile
        limit = p.limits["MAX_TEXTURE_SIZE"]
        allocated = True
        incomplete: str | None = None
        if max(size) > limit:
            self._violate(
                "texture_size",
                call,
                f"{size[0]}x{size[1]} exceeds MAX_TEXTURE_SIZE {limit}: GL_INVALID_VALUE, the "
                "texture has no image and samples (0, 0, 0, 1)",
            )
            allocated, incomplete = False, "texture_size"
        if name not in p.formats.color_sampleable:
            self._violate(
                "format_sample",
                call,
                f"format {name!r} cannot be a texture on {p.name} (sampleable: "
                f"{sorted(p.formats.color_sampleable)}): no image, samples (0, 0, 0, 1)",
            )
            allocated, incomplete = False, incomplete or "format_sample"
        if allocated and min_filter != "nearest" and name not in p.formats.color_filterable:
            self._violate(
                "format_filter",
                call,
                f"format {name!r} cannot be filtered with {min_filter!r} on {p.name}: the "
                "texture is incomplete and samples (0, 0, 0, 1)",
            )
            incomplete = incomplete or "format_filter"
        npot = not (_is_pot(size[0]) and _is_pot(size[1]))
        uses_mips = "mipmap" in min_filter
        if npot and wrap != "clamp" and not p.npot.repeat:
            self._violate(
                "npot_wrap",
                call,
                f"NPOT {size[0]}x{size[1]} with wrap {wrap!r}: core ES 2.0 needs CLAMP_TO_EDGE; "
                "the texture is incomplete and samples (0, 0, 0, 1)",
            )
            incomplete = incomplete or "npot_wrap"
        made_mips = bool(mipmap)
        if npot and mipmap and not p.npot.mipmap:
            self._violate(
                "npot_generate_mipmap",
                call,
                f"glGenerateMipmap on NPOT {size[0]}x{size[1]} without an NPOT-mipmap extension: "
                "GL_INVALID_OPERATION, no mipmaps are made",
            )
            made_mips = False
        if npot and uses_mips and not p.npot.mipmap and mipmap:
            self._violate(
                "npot_mipmap",
                call,
                f"NPOT {size[0]}x{size[1]} with min_filter {min_filter!r}: core ES 2.0 allows "
                "only NEAREST or LINEAR; the texture is incomplete and samples (0, 0, 0, 1)",
            )
            incomplete = incomplete or "npot_mipmap"
        elif uses_mips and not mipmap:
            self._violate(
                "mipmap_incomplete",
                call,
                f"min_filter {min_filter!r} without mipmaps: the texture is incomplete and "
                "samples (0, 0, 0, 1)",
            )
            incomplete = incomplete or "mipmap_incomplete"
        gl_size = size if allocated else (1, 1)
        tex_gl = self.ctx.texture(gl_size, components, dtype=dtype)
        _luminance_swizzle(tex_gl, components)
        self._owned.append(tex_gl)
        self._apply_sampling(
            tex_gl, wrap, min_filter if made_mips else _no_mip(min_filter), mag_filter
        )
        tex = Texture(
            label=label,
            size=size,
            components=components,
            dtype=dtype,
            fmt=name,
            wrap=wrap,
            min_filter=min_filter,
            mag_filter=mag_filter,
            mipmap=made_mips,
            depth=False,
            gl=tex_gl,
            complete=incomplete is None,
            incomplete_rule=incomplete,
            allocated=allocated,
        )
        self._builder.create("texture", label, size, name, size[0] * size[1] * tex.bytes_per_texel)
        if data is not None:
            self.upload(tex, data)
        return tex

    def _apply_sampling(self, tex_gl: Any, wrap: str, min_filter: str, mag_filter: str) -> None:
        mgl = self._mgl
        tex_gl.filter = (getattr(mgl, min_filter.upper()), getattr(mgl, mag_filter.upper()))
        # moderngl has no MIRRORED_REPEAT switch; "mirror" renders as REPEAT on the desktop.
        tex_gl.repeat_x = tex_gl.repeat_y = wrap != "clamp"

    def cube_map(
        self,
        label: str,
        face_size: int,
        components: int = 4,
        *,
        dtype: Literal["f1", "f2", "f4"] = "f1",
        min_filter: str = "linear",
        mag_filter: str = "linear",
    ) -> CubeMap:
        """Create a cube map of six ``face_size`` x ``face_size`` faces (CLAMP_TO_EDGE).

        Faces are filled by rendering (:meth:`attach_cube_face`) or by :meth:`upload` with
        ``face=``. A cube map must be square POT-or-clamped; ES 2.0 cube maps are always
        CLAMP_TO_EDGE here, and ``min_filter`` may not be a mipmap filter (no cube mipmaps are
        generated).

        Raises
        ------
        ProfileViolation
            strict mode: ``cube_map_size`` (face_size > MAX_CUBE_MAP_TEXTURE_SIZE),
            ``format_sample``, ``format_render`` is checked when attached.
        """
        label = self._label(label)
        if (
            isinstance(face_size, bool)
            or not isinstance(face_size, (int, np.integer))
            or face_size < 1
        ):
            raise ConfigError(f"face_size must be a positive integer, got {face_size!r}")
        face_size = int(face_size)
        if components not in _BASE:
            raise ConfigError(f"components must be 1, 2, 3 or 4, got {components!r}")
        self._choice("dtype", dtype, tuple(_DTYPES))
        self._choice("min_filter", min_filter, ("nearest", "linear"))
        self._choice("mag_filter", mag_filter, _MAG_FILTERS)
        name = self._format_name(components, dtype, None)
        call = (
            f"cube_map({label!r}, face_size={face_size}, components={components}, dtype={dtype!r})"
        )
        p = self.profile
        limit = p.limits["MAX_CUBE_MAP_TEXTURE_SIZE"]
        allocated, incomplete = True, None
        if face_size > limit:
            self._violate(
                "cube_map_size",
                call,
                f"face {face_size} exceeds MAX_CUBE_MAP_TEXTURE_SIZE {limit}: GL_INVALID_VALUE, "
                "the cube map has no image and samples (0, 0, 0, 1)",
            )
            allocated, incomplete = False, "cube_map_size"
        if name not in p.formats.color_sampleable:
            self._violate(
                "format_sample",
                call,
                f"format {name!r} cannot be a texture on {p.name}: samples (0, 0, 0, 1)",
            )
            allocated, incomplete = False, incomplete or "format_sample"
        n = face_size if allocated else 1
        cube_gl = self.ctx.texture_cube((n, n), components, dtype=dtype)
        _luminance_swizzle(cube_gl, components)
        self._owned.append(cube_gl)
        mgl = self._mgl
        cube_gl.filter = (getattr(mgl, min_filter.upper()), getattr(mgl, mag_filter.upper()))
        cube = CubeMap(
            label,
            face_size,
            components,
            dtype,
            name,
            min_filter,
            mag_filter,
            cube_gl,
            complete=incomplete is None,
            incomplete_rule=incomplete,
            allocated=allocated,
        )
        nbytes = 6 * face_size * face_size * components * {"f1": 1, "f2": 2, "f4": 4}[dtype]
        self._builder.create("cube_map", label, (face_size, face_size), name, nbytes)
        return cube

    def depth_texture(
        self, label: str, size: tuple[int, int], *, bits: int | None = None
    ) -> Texture:
        """Create a depth texture (GL_OES_depth_texture) to render depth into and sample.

        Parameters
        ----------
        label : str
        size : (int, int)
        bits : {16, 24, 32}, optional
            Default: the profile's depth bits.

        Without GL_OES_depth_texture (Droid, Harmony, Xoom, es2-minimum): strict raises
        ``ProfileViolation('depth_texture', ...)``; emulate creates it, renders depth into it,
        and samples it as solid black (0, 0, 0, 1) -- what the paper saw. Use
        ``profile.depth_texture`` to choose the RGBA8-packed path instead.
        """
        label = self._label(label)
        size = self._check_size_arg("size", size)
        bits = self.profile.depth_bits if bits is None else bits
        if bits not in (16, 24, 32):
            raise ConfigError(f"bits must be 16, 24 or 32, got {bits!r}")
        name = f"depth{bits}"
        call = f"depth_texture({label!r}, size={size!r}, bits={bits})"
        p = self.profile
        incomplete: str | None = None
        if not p.depth_texture:
            self._violate(
                "depth_texture",
                call,
                f"{p.name} has no GL_OES_depth_texture: the depth render completes but sampling "
                "the texture gives solid black (0, 0, 0, 1)",
            )
            incomplete = "depth_texture"
        elif name not in p.formats.depth_sampleable:
            self._violate(
                "depth_texture",
                call,
                f"{name!r} is not a sampleable depth format on {p.name} "
                f"({sorted(p.formats.depth_sampleable)}): samples (0, 0, 0, 1)",
            )
            incomplete = "depth_texture"
        limit = p.limits["MAX_TEXTURE_SIZE"]
        allocated = True
        if max(size) > limit:
            self._violate(
                "texture_size", call, f"{size[0]}x{size[1]} exceeds MAX_TEXTURE_SIZE {limit}"
            )
            allocated, incomplete = False, incomplete or "texture_size"
        tex_gl = self.ctx.depth_texture(size if allocated else (1, 1))
        tex_gl.compare_func = ""  # sampled as a plain sampler2D (d, d, d, 1), not a shadow map
        tex_gl.filter = (self._mgl.NEAREST, self._mgl.NEAREST)
        tex_gl.repeat_x = tex_gl.repeat_y = False
        self._owned.append(tex_gl)
        tex = Texture(
            label,
            size,
            1,
            "f4",
            name,
            "clamp",
            "nearest",
            "nearest",
            False,
            True,
            tex_gl,
            complete=incomplete is None,
            incomplete_rule=incomplete,
            allocated=allocated,
        )
        self._builder.create(
            "depth_texture", label, size, name, size[0] * size[1] * tex.bytes_per_texel
        )
        return tex

    def renderbuffer(
        self,
        label: str,
        size: tuple[int, int],
        *,
        depth: bool = False,
        bits: int | None = None,
        fmt: str = "rgba8",
    ) -> Renderbuffer:
        """Create a renderbuffer: colour (``fmt``) or depth (``depth=True``, ``bits``).

        Parameters
        ----------
        bits : {16, 24, 32}, optional
            Depth bits; default the profile's ``depth_bits``. Tegra 2 has only 16
            (``depth_renderbuffer_bits``).

        Raises
        ------
        ProfileViolation
            strict: ``renderbuffer_size``, ``depth_renderbuffer_bits``, ``format_render``.
        """
        label = self._label(label)
        size = self._check_size_arg("size", size)
        p = self.profile
        call = f"renderbuffer({label!r}, size={size!r}, depth={depth!r}, bits={bits!r})"
        allocated = True
        limit = p.limits["MAX_RENDERBUFFER_SIZE"]
        if max(size) > limit:
            self._violate(
                "renderbuffer_size",
                call,
                f"{size[0]}x{size[1]} exceeds MAX_RENDERBUFFER_SIZE {limit}: GL_INVALID_VALUE, "
                "no storage; a framebuffer using it is incomplete",
            )
            allocated = False
        if depth:
            bits = p.depth_bits if bits is None else bits
            if bits not in (16, 24, 32):
                raise ConfigError(f"bits must be 16, 24 or 32, got {bits!r}")
            name = f"depth{bits}"
            if bits not in p.depth_renderbuffer_bits:
                self._violate(
                    "depth_renderbuffer_bits",
                    call,
                    f"{bits}-bit depth renderbuffers do not exist on {p.name} (has "
                    f"{sorted(p.depth_renderbuffer_bits)}): GL_INVALID_ENUM, no storage",
                )
                allocated = False
            rb_gl = self.ctx.depth_renderbuffer(size if allocated else (1, 1))
            if allocated and bits != 24:
                _glraw.set_depth_storage(rb_gl.glo, bits, size)
        else:
            bits = 0
            name = self._choice("fmt", fmt, sorted(k for k in _fmt_components()))
            if name not in p.formats.color_renderable:
                self._violate(
                    "format_render",
                    call,
                    f"format {name!r} is not colour-renderable on {p.name} "
                    f"({sorted(p.formats.color_renderable)}): no storage",
                )
                allocated = False
            comps, dt = _fmt_components()[name]
            rb_gl = self.ctx.renderbuffer(size if allocated else (1, 1), comps, dtype=dt)
        self._owned.append(rb_gl)
        rb = Renderbuffer(label, size, depth, bits, name, rb_gl, allocated)
        self._builder.create("renderbuffer", label, size, name, 0)
        return rb

    def framebuffer(
        self,
        label: str,
        color: Texture | Renderbuffer | CubeMap | None = None,
        depth: Texture | Renderbuffer | None = None,
        *,
        size: tuple[int, int] | None = None,
    ) -> Framebuffer:
        """Create a framebuffer object.

        Parameters
        ----------
        label : str
        color : Texture, Renderbuffer or CubeMap, optional
            Colour attachment 0. A CubeMap means "render into its faces": a face is chosen
            with :meth:`attach_cube_face` (face 0 is attached now).
        depth : Renderbuffer or depth Texture, optional
        size : (int, int), optional
            Needed only when neither attachment gives one.

        An attachment in a format the device cannot render to, or without storage, makes the
        framebuffer incomplete: strict raises (``format_render`` / the attachment's rule);
        emulate drops its clears and draws with a warning.
        """
        label = self._label(label)
        p = self.profile
        call = f"framebuffer({label!r}, color={_name(color)}, depth={_name(depth)})"
        sizes = [a.size for a in (color, depth) if a is not None]
        if size is None:
            if not sizes:
                raise ConfigError(f"framebuffer {label!r}: give an attachment or size=")
            size = sizes[0]
        size = self._check_size_arg("size", size)
        if any(s != size for s in sizes):
            raise ConfigError(
                f"framebuffer {label!r}: attachments differ in size {sizes!r} (ES 2.0 requires "
                "equal sizes: GL_FRAMEBUFFER_INCOMPLETE_DIMENSIONS)"
            )
        incomplete: str | None = None
        if isinstance(color, (Texture, CubeMap)) and not getattr(color, "depth", False):
            if color.fmt not in p.formats.color_renderable:
                self._violate(
                    "format_render",
                    call,
                    f"format {color.fmt!r} is not colour-renderable on {p.name} "
                    f"({sorted(p.formats.color_renderable)}): GL_FRAMEBUFFER_UNSUPPORTED",
                )
                incomplete = "format_render"
            if not color.allocated:
                incomplete = incomplete or (color.incomplete_rule or "attachment")
        if isinstance(color, Texture) and color.depth:
            raise ConfigError(f"framebuffer {label!r}: a depth texture goes in depth=, not color=")
        for att in (color, depth):
            if isinstance(att, Renderbuffer) and not att.allocated:
                incomplete = incomplete or "renderbuffer_size"
            if isinstance(att, Texture) and att.depth and not att.allocated:
                incomplete = incomplete or "texture_size"
        if isinstance(depth, Texture) and not depth.depth:
            raise ConfigError(
                f"framebuffer {label!r}: depth= needs a depth texture or renderbuffer"
            )
        if isinstance(depth, Renderbuffer) and not depth.depth:
            raise ConfigError(f"framebuffer {label!r}: depth= needs a depth renderbuffer")
        if isinstance(color, Renderbuffer) and color.depth:
            raise ConfigError(f"framebuffer {label!r}: color= needs a colour attachment")
        self._clamp_viewport((0, 0, *size), call)
        dummy = None
        gl_size = (1, 1) if incomplete else size
        if isinstance(color, CubeMap) or color is None or incomplete:
            # moderngl needs a real attachment of the right size; cube faces replace it by raw GL.
            dummy = self.ctx.texture(gl_size, 4)
            self._owned.append(dummy)
            color_gl = dummy
        else:
            color_gl = color.gl
        depth_gl = None
        if depth is not None and not incomplete:
            depth_gl = depth.gl
        fbo_gl = self.ctx.framebuffer([color_gl], depth_gl)
        self._owned.append(fbo_gl)
        fb = Framebuffer(
            label,
            size,
            color if not isinstance(color, CubeMap) else None,
            depth,
            fbo_gl,
            complete=incomplete is None,
            incomplete_rule=incomplete,
        )
        fb._dummy = dummy  # type: ignore[attr-defined]
        fb._has_color = color is not None  # type: ignore[attr-defined]
        self._builder.create("framebuffer", label, size)
        if isinstance(color, CubeMap):
            self.attach_cube_face(fb, color, 0)
        return fb

    def attach_cube_face(self, fb: Framebuffer, cube: CubeMap, face: int | str) -> None:
        """Render into ``face`` of ``cube`` through ``fb`` (raw ``glFramebufferTexture2D``).

        Parameters
        ----------
        fb : Framebuffer
            Its size must equal the cube's face size.
        cube : CubeMap
        face : int (0..5) or str ("+x", "-x", "+y", "-y", "+z", "-z")

        If ``fb`` is the bound framebuffer, the new face counts as a framebuffer switch in the
        trace (a tiler stores the previous face).
        """
        if isinstance(face, str):
            if face not in CUBE_FACES:
                raise ConfigError(f"face must be 0..5 or one of {list(CUBE_FACES)}, got {face!r}")
            face = CUBE_FACES.index(face)
        if isinstance(face, bool) or not isinstance(face, (int, np.integer)) or not 0 <= face < 6:
            raise ConfigError(f"face must be 0..5 or one of {list(CUBE_FACES)}, got {face!r}")
        if fb.size != cube.size:
            raise ConfigError(
                f"framebuffer {fb.label!r} is {fb.size!r} but cube map {cube.label!r} faces are "
                f"{cube.size!r}"
            )
        if cube.fmt not in self.profile.formats.color_renderable:
            self._violate(
                "format_render",
                f"attach_cube_face({fb.label!r}, {cube.label!r}, {face})",
                f"format {cube.fmt!r} is not colour-renderable on {self.profile.name}",
            )
            fb.complete, fb.incomplete_rule = False, "format_render"
        fb.cube, fb.face = cube, int(face)
        if fb.complete and cube.allocated:
            fb.gl.use()
            _glraw.attach_cube_face(cube.gl.glo, int(face))
        elif not cube.allocated:
            fb.complete, fb.incomplete_rule = False, cube.incomplete_rule
        if self._bound is fb:
            self._record_bind(fb)
        else:
            self._use(self._bound)

    # ------------------------------------------------------------------------------------
    # uploads and readback

    def upload(
        self,
        tex: Texture | CubeMap,
        data: np.ndarray | bytes,
        *,
        face: int | str | None = None,
        viewport: tuple[int, int, int, int] | None = None,
    ) -> None:
        """Upload texels (``glTexImage2D`` / ``glTexSubImage2D`` with ``viewport``).

        Parameters
        ----------
        tex : Texture or CubeMap
        data : (H, W, components) ndarray or bytes
            uint8 for ``dtype="f1"``, float16 / float32 for ``"f2"`` / ``"f4"`` (float32 data
            for a half-float texture is converted). ``data[0]`` becomes texture row t = 0.
        face : int or str, optional
            The cube face (required for a CubeMap).
        viewport : (x, y, w, h), optional
            Sub-image region (``glTexSubImage2D``).

        Records an ``upload`` event with the bytes the device would copy.
        """
        if isinstance(tex, Texture) and tex.depth:
            raise ConfigError(f"texture {tex.label!r} is a depth texture: render into it instead")
        if isinstance(tex, CubeMap):
            if face is None:
                raise ConfigError(f"upload to cube map {tex.label!r} needs face=")
            face = CUBE_FACES.index(face) if isinstance(face, str) and face in CUBE_FACES else face
            if not isinstance(face, (int, np.integer)) or not 0 <= int(face) < 6:
                raise ConfigError(f"face must be 0..5 or one of {list(CUBE_FACES)}, got {face!r}")
        w, h = (viewport[2], viewport[3]) if viewport else tex.size
        expected_dtype = _DTYPES[tex.dtype]
        if isinstance(data, (bytes, bytearray, memoryview)):
            raw = bytes(data)
            need = w * h * tex.components * np.dtype(expected_dtype).itemsize
            if len(raw) != need:
                raise ConfigError(
                    f"upload to {tex.label!r}: {len(raw)} bytes given, {need} needed for "
                    f"{w}x{h}x{tex.components} {tex.dtype}"
                )
            arr = np.frombuffer(raw, dtype=expected_dtype)
        else:
            arr = np.asarray(data)
            shape = (h, w, tex.components)
            if arr.shape != shape and not (tex.components == 1 and arr.shape == (h, w)):
                raise ConfigError(
                    f"upload to {tex.label!r}: data shape {arr.shape!r} does not match {shape!r}"
                )
            if tex.dtype == "f1" and arr.dtype != np.uint8:
                raise ConfigError(f"upload to {tex.label!r}: expected uint8 data, got {arr.dtype}")
            if tex.dtype != "f1" and arr.dtype.kind != "f":
                raise ConfigError(f"upload to {tex.label!r}: expected float data, got {arr.dtype}")
            if tex.dtype != "f1" and not np.all(np.isfinite(arr)):
                raise ConfigError(f"upload to {tex.label!r}: float data must be finite")
        if tex.dtype != "f1" and self.profile.formats.float_stored_as_half:
            # Tegra 2 stores OES_texture_float as fp16 internally ([S22]).
            arr = arr.astype(np.float16)
        arr = np.ascontiguousarray(arr.astype(expected_dtype, copy=False))
        nbytes = (
            w
            * h
            * (
                2
                if tex.fmt in ("rgb565", "rgba4", "rgb5_a1")
                else tex.components * np.dtype(expected_dtype).itemsize
            )
        )
        self._builder.upload(tex.label, nbytes, tex.fmt, (w, h))
        if not tex.allocated:
            return  # the device rejected the texture: the upload has nowhere to go
        if isinstance(tex, CubeMap):
            tex.gl.write(int(face), arr.tobytes(), viewport=viewport)  # type: ignore[arg-type]
        else:
            tex.gl.write(arr.tobytes(), viewport=viewport)
            if tex.mipmap:
                tex.gl.build_mipmaps()

    def read(
        self,
        fb: Framebuffer | str = SCREEN,
        *,
        components: int = 3,
        viewport: tuple[int, int, int, int] | None = None,
        bgr: bool = True,
        record: bool = True,
    ) -> np.ndarray:
        """Read pixels back (``glReadPixels``), recorded as a readback.

        Parameters
        ----------
        fb : Framebuffer or "screen"
        components : {3, 4}
        viewport : (x, y, w, h), optional
            GL window coordinates (origin bottom-left).
        bgr : bool
            Return BGR(A) channel order (OpenCV), else RGB(A).
        record : bool
            Record a readback event (default). Pass False when the read only stands in for
            the display (taking the headless frame's picture is not something the device
            app did, and a readback serialises CPU and GPU in the cost model).

        Returns
        -------
        (H, W, components) uint8 ndarray
            Origin top-left (rows flipped from GL's bottom-left).
        """
        target = self.screen if fb == SCREEN else fb
        if not isinstance(target, Framebuffer):
            raise ConfigError(f"fb must be a Framebuffer or 'screen', got {fb!r}")
        if components not in (3, 4):
            raise ConfigError(f"components must be 3 or 4, got {components!r}")
        vp = viewport or (0, 0, *target.size)
        w, h = vp[2], vp[3]
        if record:
            self._builder.readback(target.target, w * h * 4, "rgba8", (w, h))
        raw = target.gl.read(viewport=vp, components=components)
        img = np.frombuffer(raw, dtype=np.uint8).reshape(h, w, components)[::-1]
        if bgr:
            img = img[..., [2, 1, 0, 3][:components]]
        return np.ascontiguousarray(img)

    def read_texture(self, tex: Texture | CubeMap, *, face: int | None = None) -> np.ndarray:
        """Read a texture's stored texels (debugging / tests; not a GLES 2.0 call, not traced).

        Returns (H, W, components) in the texture's dtype, rows as uploaded (t = 0 first).
        """
        if isinstance(tex, CubeMap):
            if face is None:
                raise ConfigError(f"read_texture of cube map {tex.label!r} needs face=")
            raw = tex.gl.read(int(face))
            n = tex.face_size if tex.allocated else 1
            return np.frombuffer(raw, dtype=_DTYPES[tex.dtype]).reshape(n, n, tex.components).copy()
        w, h = tex.size if tex.allocated else (1, 1)
        if tex.depth:
            return np.frombuffer(tex.gl.read(), dtype=np.float32).reshape(h, w).copy()
        raw = tex.gl.read()
        return np.frombuffer(raw, dtype=_DTYPES[tex.dtype]).reshape(h, w, tex.components).copy()

    # ------------------------------------------------------------------------------------
    # binding and clearing

    def _use(self, fb: Framebuffer) -> None:
        fb.gl.use()
        vp = self._clamp_viewport_silent((0, 0, *fb.size))
        fb.gl.viewport = vp

    def _clamp_viewport_silent(self, vp: tuple[int, int, int, int]) -> tuple[int, int, int, int]:
        limit = self.profile.limits["MAX_VIEWPORT_DIMS"]
        return (vp[0], vp[1], min(vp[2], limit), min(vp[3], limit))

    def _record_bind(self, fb: Framebuffer) -> None:
        cbpp = 4
        if isinstance(fb.color, Texture):
            cbpp = fb.color.bytes_per_texel
        dbpp = 0
        if fb is self.screen:
            dbpp = self.profile.depth_bits // 8
        elif isinstance(fb.depth, Renderbuffer):
            dbpp = fb.depth.bits // 8
        elif isinstance(fb.depth, Texture):
            dbpp = fb.depth.bytes_per_texel
        self._builder.bind_framebuffer(
            fb.target, fb.size, color_bytes_per_pixel=cbpp, depth_bytes_per_pixel=dbpp
        )

    def bind_framebuffer(self, fb: Framebuffer | str = SCREEN) -> None:
        """Bind ``fb`` (or ``"screen"``) for the following clears and draws.

        The viewport is reset to the whole target (clamped to MAX_VIEWPORT_DIMS). A bind event
        is recorded only when the target changes (a tiler pays for changes, not repeats).
        """
        target = self.screen if fb == SCREEN else fb
        if not isinstance(target, Framebuffer):
            raise ConfigError(f"fb must be a Framebuffer or 'screen', got {fb!r}")
        changed = target is not self._bound or self._builder.target != target.target
        self._bound = target
        self._use(target)
        if changed or not self._builder.events:
            self._record_bind(target)

    @property
    def bound(self) -> Framebuffer:
        """The bound framebuffer (``self.screen`` for the screen)."""
        return self._bound

    def clear(
        self,
        color: tuple[float, float, float, float] | None = (0.0, 0.0, 0.0, 1.0),
        *,
        depth: bool = True,
        viewport: tuple[int, int, int, int] | None = None,
    ) -> None:
        """Clear the bound framebuffer.

        Parameters
        ----------
        color : (r, g, b, a) in [0, 1], or None
            None leaves colour untouched.
        depth : bool
            Clear depth to 1.0.
        viewport : (x, y, w, h), optional
            Scissored partial clear (GL window coordinates); default the whole target. On a
            tiler a partial clear cannot take the fast path (recorded as ``whole=False``).
        """
        fb = self._bound
        if color is not None:
            if len(color) != 4 or not all(math.isfinite(float(c)) for c in color):
                raise ConfigError(f"color must be four finite numbers, got {color!r}")
        if viewport is not None:
            x, y, w, h = (int(v) for v in viewport)
            viewport = self._clamp_viewport((x, y, w, h), f"clear(viewport={viewport!r})")
        px = (
            fb.size[0] * fb.size[1]
            if viewport is None
            else max(viewport[2], 0) * max(viewport[3], 0)
        )
        if color is None and not depth:
            return
        self._builder.clear(color=color is not None, depth=depth, pixels=px)
        if not fb.complete:
            self.warn(
                fb.incomplete_rule or "framebuffer_incomplete",
                f"clear() on {fb.target!r}",
                "the framebuffer is incomplete on the device: GL_INVALID_FRAMEBUFFER_OPERATION, "
                "nothing is cleared",
            )
            return
        gl = fb.gl
        old_cm, old_dm = gl.color_mask, gl.depth_mask
        try:
            gl.color_mask = (True, True, True, True) if color is not None else (False,) * 4
            gl.depth_mask = bool(depth)
            r, g, b, a = color if color is not None else (0.0, 0.0, 0.0, 0.0)
            gl.clear(float(r), float(g), float(b), float(a), 1.0, viewport=viewport)
        finally:
            gl.color_mask, gl.depth_mask = old_cm, old_dm

    # ------------------------------------------------------------------------------------
    # programs

    def program(self, label: str, vertex: ShaderSource, fragment: ShaderSource) -> Program:
        """Compile and link a program from two loaded sources (``andar_py.render.programs``).

        The program is checked on the profile by the shader validator
        (``andar_py.glsl.analyze_program``: precision, vertex texture fetch, §7 uniform /
        varying packing, attribute and sampler counts) when it is available, otherwise by a
        simpler built-in check. Its static ``cycles_per_fragment`` and texture lookups are kept
        for the trace.

        Raises
        ------
        ShaderError
            The desktop compiler rejected the source (with the file's own line numbers).
        ProfileViolation
            strict: a rule the program breaks on this profile (``fragment_highp``,
            ``vertex_texture_fetch``, ``uniform_packing``, ``varying_packing``,
            ``attribute_count``, ``sampler_count``, ...).
        """
        label = self._label(label)
        for name, src, stage in (("vertex", vertex, "vertex"), ("fragment", fragment, "fragment")):
            if getattr(src, "stage", None) != stage or not isinstance(
                getattr(src, "text", None), str
            ):
                raise ConfigError(
                    f"program {label!r}: {name} must be a {stage} ShaderSource "
                    f"(andar_py.render.programs.load_source), got {src!r}"
                )
        try:
            prog_gl = self.ctx.program(vertex_shader=vertex.text, fragment_shader=fragment.text)
        except Exception as exc:
            raise ShaderError(
                f"program {label!r} ({vertex.path.name} + {fragment.path.name}) failed to "
                f"compile or link: {str(exc).strip()}"
            ) from exc
        self._owned.append(prog_gl)
        call = f"program({label!r}, {vertex.path.name}, {fragment.path.name})"
        cycles, lookups, report, problems = self._analyze(vertex, fragment, prog_gl)
        broken = []
        for rule, detail in problems:
            self._violate(rule, call, detail)
            broken.append(rule)
        samplers = tuple(
            name
            for name in prog_gl
            if isinstance(prog_gl[name], self._mgl.Uniform)
            and getattr(prog_gl[name], "gl_type", 0) in _SAMPLER_GL_TYPES
        )
        self._builder.create("program", label)
        return Program(
            label, vertex, fragment, prog_gl, cycles, lookups, report, tuple(broken), samplers
        )

    def _analyze(
        self, vertex: Any, fragment: Any, prog_gl: Any
    ) -> tuple[float, float, Any, list[tuple[str, str]]]:
        analyze = _analyzer()
        if analyze is not None:
            try:
                report = analyze(vertex, fragment, self.profile)
            except Exception:  # the validator cannot run here (e.g. glslang missing)
                report = None
            if report is not None:
                problems = [
                    (str(d.rule), f"{d.message} ({d.file}:{d.line})")
                    for d in report.diagnostics
                    if d.severity == "error"
                ]
                return (
                    float(report.cycles_per_fragment),
                    float(report.texture_lookups_per_fragment),
                    report,
                    problems,
                )
        return _fallback_analysis(vertex.text, fragment.text, prog_gl, self.profile)

    # ------------------------------------------------------------------------------------
    # geometry and draws

    def geometry(
        self,
        label: str,
        arrays: Mapping[str, np.ndarray],
        *,
        indices: np.ndarray | None = None,
    ) -> Geometry:
        """Upload vertex arrays for :meth:`draw`.

        Parameters
        ----------
        label : str
        arrays : mapping attribute name → (N, k) float32 ndarray (k in 1..4)
            e.g. ``{"a_position": (N, 3), "a_texcoord": (N, 2)}``. All N equal.
        indices : (M,) or (M/3, 3) integer ndarray, optional
            Index buffer (uint16 in ES 2.0 unless GL_OES_element_index_uint).
        """
        label = self._label(label)
        if not arrays:
            raise ConfigError(f"geometry {label!r}: give at least one attribute array")
        bufs: dict[str, tuple[Any, int]] = {}
        n: int | None = None
        for name, a in arrays.items():
            arr = np.asarray(a, dtype=np.float32)
            if arr.ndim == 1:
                arr = arr[:, None]
            if arr.ndim != 2 or not 1 <= arr.shape[1] <= 4:
                raise ConfigError(
                    f"geometry {label!r}: {name!r} must be (N, 1..4), got {arr.shape}"
                )
            if not np.all(np.isfinite(arr)):
                raise ConfigError(f"geometry {label!r}: {name!r} has non-finite values")
            if n is not None and arr.shape[0] != n:
                raise ConfigError(f"geometry {label!r}: {name!r} has {arr.shape[0]} rows, not {n}")
            n = arr.shape[0]
            buf = self.ctx.buffer(np.ascontiguousarray(arr).tobytes())
            self._owned.append(buf)
            bufs[name] = (buf, arr.shape[1])
        assert n is not None
        ibuf, icount = None, 0
        invalid: str | None = None
        if indices is not None:
            idx = np.asarray(indices).reshape(-1)
            if idx.dtype.kind not in "iu" or (idx.size and (idx.min() < 0 or idx.max() >= n)):
                raise ConfigError(f"geometry {label!r}: indices must be integers in [0, {n})")
            if (
                idx.size
                and idx.max() > 0xFFFF
                and not self.profile.has_extension("GL_OES_element_index_uint")
            ):
                self._violate(
                    "element_index_uint",
                    f"geometry({label!r}, indices up to {int(idx.max())})",
                    "ES 2.0 indices are 16-bit without GL_OES_element_index_uint: "
                    "GL_INVALID_ENUM, draws of this geometry do nothing",
                )
                invalid = "element_index_uint"
            ibuf = self.ctx.buffer(idx.astype(np.uint32).tobytes())
            self._owned.append(ibuf)
            icount = int(idx.size)
        return Geometry(label, bufs, int(n), ibuf, icount, invalid_rule=invalid)

    def _vao(self, program: Program, geom: Geometry) -> Any:
        key = id(program.gl)
        vao = geom._vaos.get(key)
        if vao is None:
            content = [
                (buf, f"{k}f", name)
                for name, (buf, k) in geom.arrays.items()
                if name in program.gl and isinstance(program.gl[name], self._mgl.Attribute)
            ]
            if geom.index_buffer is not None:
                vao = self.ctx.vertex_array(
                    program.gl, content, geom.index_buffer, index_element_size=4
                )
            else:
                vao = self.ctx.vertex_array(program.gl, content)
            geom._vaos[key] = vao
            self._owned.append(vao)
        return vao

    def draw(
        self,
        program: Program,
        geometry: Geometry | Any,
        *,
        textures: Mapping[str, Texture | CubeMap] | None = None,
        uniforms: Mapping[str, Any] | None = None,
        mode: str = "triangles",
        depth_test: bool = True,
        depth_func: str = "<",
        depth_write: bool = True,
        cull: Literal["back", "front"] | None = None,
        blend: bool = False,
        vertices: int | None = None,
        first: int = 0,
        count: bool = True,
    ) -> int:
        """Draw ``geometry`` with ``program`` into the bound framebuffer.

        Parameters
        ----------
        program : Program
        geometry : Geometry or moderngl.VertexArray
        textures : mapping sampler uniform → Texture or CubeMap
            Units are assigned in order. Incomplete textures sample (0, 0, 0, 1) (a black
            texture is bound instead, emulating the device).
        uniforms : mapping name → value
            Numbers, tuples, or numpy arrays ((4, 4) / (3, 3) row-major matrices are sent
            column-major). Names the program does not use are ignored (optimised away).
        mode : {"triangles", "triangle_strip", "triangle_fan", "lines", "line_strip", "points"}
        depth_test : bool
        depth_func : {"<", "<=", ">", ">=", "==", "!=", "always", "never"}
            ``">"`` with a 0.0 clear renders back faces first (Wyman's back pass).
        depth_write : bool
        cull : {"back", "front"} or None
            Face culling (counter-clockwise front faces).
        blend : bool
            SRC_ALPHA, ONE_MINUS_SRC_ALPHA.
        vertices, first : int
            Draw a sub-range (default: all).
        count : bool
            True: read the fragment count now and return it. False: leave the query pending
            and fill the count in when :attr:`trace` or :meth:`end_frame` is read (no
            per-draw pipeline stall), and return 0. The trace is exact either way.

        Returns
        -------
        int
            Fragments that passed the depth test (samples-passed query), also recorded in the
            trace with the program's cycles per fragment and texture lookups; 0 with
            ``count=False``.
        """
        if not isinstance(program, Program):
            raise ConfigError(
                f"program must be a Program from DeviceContext.program, got {program!r}"
            )
        if mode not in _MODES:
            raise ConfigError(f"mode must be one of {list(_MODES)}, got {mode!r}")
        if depth_func not in _DEPTH_FUNCS:
            raise ConfigError(
                f"depth_func must be one of {sorted(_DEPTH_FUNCS)}, got {depth_func!r}"
            )
        if cull not in (None, "back", "front"):
            raise ConfigError(f"cull must be None, 'back' or 'front', got {cull!r}")
        mgl = self._mgl
        fb = self._bound
        textures = dict(textures or {})
        call = f"draw({program.label!r} into {fb.target!r})"
        # program bind
        if self._programs_bound != program.label:
            self._programs_bound = program.label
            self._builder.bind_program(program.label)
        # textures
        unit_limit = self.profile.limits["MAX_TEXTURE_IMAGE_UNITS"]
        snapshots: list[Any] = []
        for unit, (uname, tex) in enumerate(textures.items()):
            if not isinstance(tex, (Texture, CubeMap)):
                raise ConfigError(
                    f"{call}: textures[{uname!r}] must be a Texture or CubeMap, got {tex!r}"
                )
            kind = "cube" if isinstance(tex, CubeMap) else "2d"
            gl_tex = tex.gl
            if unit >= unit_limit:
                self._violate(
                    "texture_units",
                    call,
                    f"sampler {uname!r} needs unit {unit}, MAX_TEXTURE_IMAGE_UNITS is {unit_limit}",
                )
                gl_tex = self._black_texture(kind)
            elif not tex.complete:
                rule = tex.incomplete_rule or "incomplete"
                self.warn(
                    rule,
                    f"{call}: sampling {tex.label!r}",
                    f"{tex.label!r} is incomplete on {self.profile.name} ({rule}): it samples "
                    "(0, 0, 0, 1)",
                )
                gl_tex = self._black_texture(kind)
            elif fb.attached(tex):
                self._violate(
                    "feedback_loop",
                    call,
                    f"{tex.label!r} is attached to the bound framebuffer {fb.target!r} and sampled "
                    "(ES 2.0 §4.4.3 undefined); emulated as its previous contents",
                )
                gl_tex = self._snapshot(tex)
                snapshots.append(gl_tex)
            gl_tex.use(unit)
            self._builder.bind_texture(tex.label, unit)
            if uname in program.gl:
                program.gl[uname].value = unit
        # uniforms
        for name, value in (uniforms or {}).items():
            if name not in program.gl:
                continue
            member = program.gl[name]
            if not isinstance(member, mgl.Uniform):
                continue
            _set_uniform(member, name, value, program.label)
        # vao
        if isinstance(geometry, Geometry):
            vao = self._vao(program, geometry)
            total = geometry.count
        else:
            vao = geometry
            total = int(getattr(geometry, "vertices", 0))
        n_vertices = total - first if vertices is None else int(vertices)
        if n_vertices < 0 or first < 0:
            raise ConfigError(f"{call}: bad range first={first!r}, vertices={vertices!r}")
        prims = _MODES[mode][1](n_vertices)
        flags = 0
        if depth_test:
            flags |= mgl.DEPTH_TEST
        if cull:
            flags |= mgl.CULL_FACE
        if blend:
            flags |= mgl.BLEND
        fragments = 0
        measured = False
        bad_geometry = getattr(geometry, "invalid_rule", None)
        if bad_geometry:
            self.warn(
                bad_geometry,
                call,
                "the device rejects this geometry's 32-bit indices (GL_INVALID_ENUM): the draw "
                "does nothing",
            )
        elif not fb.complete:
            self.warn(
                fb.incomplete_rule or "framebuffer_incomplete",
                call,
                "the framebuffer is incomplete on the device: GL_INVALID_FRAMEBUFFER_OPERATION, "
                "the draw does nothing",
            )
        elif n_vertices > 0:
            self.ctx.enable_only(flags)
            if depth_test:
                self.ctx.depth_func = {"always": "1", "never": "0"}.get(depth_func, depth_func)
            if cull:
                self.ctx.cull_face = cull
            if blend:
                self.ctx.blend_func = mgl.SRC_ALPHA, mgl.ONE_MINUS_SRC_ALPHA
            old_dm = fb.gl.depth_mask
            fb.gl.depth_mask = bool(depth_write)
            query = self.ctx.query(samples=True)
            try:
                with query:
                    vao.render(getattr(mgl, _MODES[mode][0]), vertices=n_vertices, first=first)
                if count:
                    fragments = int(query.samples)
                measured = True
            finally:
                fb.gl.depth_mask = old_dm
                if count or not measured:
                    _release_query(query)
                    query = None
        for s in snapshots:
            s.release()
        self._builder.draw(
            program.label,
            fragments=fragments,
            cycles_per_fragment=program.cycles_per_fragment,
            lookups=program.texture_lookups_per_fragment,
            vertices=n_vertices,
            primitives=prims,
            mode=mode,
            textures=[t.label for t in textures.values()],
            depth_test=depth_test,
            measured=measured,
        )
        if measured and not count:
            self._pending.append((len(self._builder.events) - 1, query))
        return fragments

    def _snapshot(self, tex: Texture | CubeMap) -> Any:
        """A copy of ``tex``'s current texels (the "previous contents" of a feedback loop)."""
        copy: Any
        if isinstance(tex, CubeMap):
            n = tex.face_size if tex.allocated else 1
            copy = self.ctx.texture_cube((n, n), tex.components, dtype=tex.dtype)
            for f in range(6):
                copy.write(f, tex.gl.read(f))
        elif tex.depth:
            copy = self.ctx.depth_texture(tex.gl.size)
            copy.write(tex.gl.read())
            copy.compare_func = ""
        else:
            copy = self.ctx.texture(tex.gl.size, tex.components, tex.gl.read(), dtype=tex.dtype)
        copy.filter = tex.gl.filter
        if not (isinstance(tex, Texture) and tex.depth):
            _luminance_swizzle(copy, tex.components)
        return copy


# ----------------------------------------------------------------------------------------
# helpers


def _luminance_swizzle(tex_gl: Any, components: int) -> None:
    """Make 1- and 2-component textures sample as GLES LUMINANCE / LUMINANCE_ALPHA.

    Desktop GL stores them as R8 / RG8, which sample (r, 0, 0, 1) / (r, g, 0, 1); GLES gives
    (L, L, L, 1) / (L, L, L, A).
    """
    if components == 1:
        tex_gl.swizzle = "RRR1"
    elif components == 2:
        tex_gl.swizzle = "RRRG"


def _release_query(query: Any) -> None:
    """Release a samples-passed query where moderngl's Query has ``release`` (5.13 has not)."""
    release = getattr(query, "release", None)
    if release is not None:
        release()


def _no_mip(min_filter: str) -> str:
    return min_filter.split("_mipmap_")[0] if "_mipmap_" in min_filter else min_filter


def _name(obj: Any) -> str:
    return repr(getattr(obj, "label", None)) if obj is not None else "None"


def _fmt_components() -> dict[str, tuple[int, str]]:
    out: dict[str, tuple[int, str]] = {
        "rgb565": (3, "f1"),
        "rgba4": (4, "f1"),
        "rgb5_a1": (4, "f1"),
    }
    for comps, base in _BASE.items():
        for dt, bits in _BITS.items():
            out[f"{base}{bits}"] = (comps, dt)
    return out


def _set_uniform(member: Any, name: str, value: Any, program: str) -> None:
    try:
        if isinstance(value, np.ndarray):
            arr = value
            if arr.ndim == 2 and arr.shape[0] == arr.shape[1] and arr.shape[0] in (2, 3, 4):
                arr = arr.T  # row-major (Python) → column-major (GL)
            if member.dimension > 1 or member.array_length > 1:
                member.write(np.ascontiguousarray(arr, dtype=np.float32).tobytes())
            else:
                member.value = float(arr.reshape(-1)[0])
        elif isinstance(value, (list, tuple)):
            member.value = tuple(float(v) for v in value)
        else:
            member.value = value
    except Exception as exc:
        raise ConfigError(
            f"program {program!r}: cannot set uniform {name!r} to {value!r} ({exc})"
        ) from exc


def _analyzer() -> Any:
    """``andar_py.glsl.analyze_program`` if the shader validator provides it, else None."""
    try:
        from .. import glsl
    except ImportError:
        return None
    return getattr(glsl, "analyze_program", None)


_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)
_LOOKUP = re.compile(r"\b(texture2D|texture2DProj|texture2DLod|textureCube|textureCubeLod)\s*\(")
_VARYING = re.compile(
    r"^\s*varying\s+(?:(?:lowp|mediump|highp)\s+)?(\w+)\s+(\w+)\s*(?:\[\s*(\d+)\s*\])?", re.M
)
_ROWS = {"float": 1, "vec2": 1, "vec3": 1, "vec4": 1, "mat2": 2, "mat3": 3, "mat4": 4}


def _active_text(text: str, defined_extra: set[str]) -> str:
    """The source with inactive ``#ifdef`` branches removed (a small preprocessor).

    Knows ``#define`` / ``#ifdef`` / ``#ifndef`` / ``#else`` / ``#endif``; ``#if`` / ``#elif``
    expressions are treated as true (conservative for counting).
    """
    text = _COMMENT.sub(" ", text)
    defined = set(defined_extra)
    stack: list[tuple[bool, bool]] = []  # (parent active, this branch active)
    out = []
    active = True
    for line in text.splitlines():
        s = line.strip()
        parts = s.split()
        if s.startswith("#"):
            d = parts[0][1:] if parts[0] != "#" else (parts[1] if len(parts) > 1 else "")
            args = parts[1:] if parts[0] != "#" else parts[2:]
            if d in ("ifdef", "ifndef"):
                cond = bool(args) and (args[0] in defined) == (d == "ifdef")
                stack.append((active, cond))
                active = active and cond
            elif d == "if":
                stack.append((active, True))
            elif d in ("else", "elif") and stack:
                parent, cond = stack[-1]
                stack[-1] = (parent, not cond if d == "else" else True)
                active = parent and stack[-1][1]
            elif d == "endif" and stack:
                active = stack.pop()[0]
            elif d == "define" and active and args:
                defined.add(args[0].split("(")[0])
            elif d == "undef" and active and args:
                defined.discard(args[0])
            continue
        if active:
            out.append(line)
    return "\n".join(out)


def _fallback_analysis(
    vtext: str, ftext: str, prog_gl: Any, profile: DeviceProfile
) -> tuple[float, float, Any, list[tuple[str, str]]]:
    """Built-in checks used until ``andar_py.glsl.analyze_program`` exists."""
    import moderngl as mgl

    base = {"GL_ES"}
    fdefs = base | ({"GL_FRAGMENT_PRECISION_HIGH"} if profile.fragment_highp else set())
    f_act = _active_text(ftext, fdefs)
    v_act = _active_text(vtext, fdefs)
    problems: list[tuple[str, str]] = []
    lim = profile.limits
    if not profile.fragment_highp and re.search(r"\bhighp\b", f_act):
        problems.append(
            (
                "fragment_highp",
                "the fragment shader uses highp outside #ifdef GL_FRAGMENT_PRECISION_HIGH; "
                f"{profile.name} has no fragment highp (compile error)",
            )
        )
    if lim["MAX_VERTEX_TEXTURE_IMAGE_UNITS"] == 0 and _LOOKUP.search(v_act):
        problems.append(
            (
                "vertex_texture_fetch",
                f"the vertex shader samples a texture; {profile.name} has "
                "MAX_VERTEX_TEXTURE_IMAGE_UNITS 0 (link error)",
            )
        )
    uvec = {"vertex": 0, "fragment": 0}
    samplers = {"vertex": 0, "fragment": 0}
    attrs = 0
    for name in prog_gl:
        m = prog_gl[name]
        if isinstance(m, mgl.Attribute):
            attrs += {16: 4, 9: 3}.get(m.dimension, 1) * max(m.array_length, 1)
        elif isinstance(m, mgl.Uniform):
            n = {16: 4, 9: 3}.get(m.dimension, 1) * max(m.array_length, 1)
            is_sampler = getattr(m, "gl_type", 0) in _SAMPLER_GL_TYPES
            for stage, t in (("vertex", v_act), ("fragment", f_act)):
                if re.search(rf"\b{re.escape(name.split('[')[0])}\b", t):
                    if is_sampler:
                        samplers[stage] += max(m.array_length, 1)
                    else:
                        uvec[stage] += n
    varyings = sum(_ROWS.get(t, 1) * int(n or 1) for t, _, n in _VARYING.findall(v_act))
    checks = (
        ("attribute_count", attrs, "MAX_VERTEX_ATTRIBS"),
        ("uniform_packing", uvec["vertex"], "MAX_VERTEX_UNIFORM_VECTORS"),
        ("uniform_packing", uvec["fragment"], "MAX_FRAGMENT_UNIFORM_VECTORS"),
        ("varying_packing", varyings, "MAX_VARYING_VECTORS"),
        ("sampler_count", samplers["fragment"], "MAX_TEXTURE_IMAGE_UNITS"),
        ("sampler_count", samplers["vertex"], "MAX_VERTEX_TEXTURE_IMAGE_UNITS"),
        (
            "sampler_count",
            samplers["vertex"] + samplers["fragment"],
            "MAX_COMBINED_TEXTURE_IMAGE_UNITS",
        ),
    )
    for rule, used, key in checks:
        if used > lim[key]:
            problems.append((rule, f"uses {used}, {key} is {lim[key]} on {profile.name}"))
    lookups = float(len(_LOOKUP.findall(f_act)))
    cycles = FALLBACK_CYCLES_PER_FRAGMENT + FALLBACK_CYCLES_PER_LOOKUP * lookups
    return cycles, lookups, None, problems
