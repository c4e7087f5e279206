"""Textures on a DeviceContext: 2D colour, cube maps, depth textures and renderbuffers.

Each creation call checks the profile's limits and formats (``texture_size``,
``cube_map_size``, ``renderbuffer_size``, ``format_sample``, ``format_filter``,
``format_render``, ``depth_texture``, ``depth_renderbuffer_bits``) and ES 2.0's NPOT and
mipmap completeness rules (§3.7.10, §3.8.2), then makes the moderngl object that stands in
for the device's. A texture the device would leave without an image gets a 1 x 1 stand-in
(``allocated`` False); one it would sample as (0, 0, 0, 1) is marked incomplete and a black
texture is bound in its place at draw time.

Rows are uploaded in order: ``data[0]`` becomes texture row t = 0 (GL's bottom row).
"""

from __future__ import annotations

from typing import Any, Literal

import moderngl
import numpy as np

from ..._io import brief
from ...errors import ConfigError
from ...profiles.rules import Rule
from .. import _glraw
from ._base import DeviceBase, check_choice, check_face, check_region, check_size
from .resources import (
    BASE_FORMATS,
    COLOR_FORMATS,
    DEPTH_BITS,
    DTYPES,
    MAG_FILTERS,
    MIN_FILTERS,
    PACKED_FORMATS,
    WRAPS,
    CubeMap,
    Renderbuffer,
    Texture,
    format_name,
    is_pot,
)

__all__ = ["TextureMixin", "luminance_swizzle"]


def luminance_swizzle(tex_gl: Any, components: int) -> None:
    """Make 1- and 2-component textures sample as GLES LUMINANCE / LUMINANCE_ALPHA.

    Desktop GL stores them as R8 / RG8, which sample (r, 0, 0, 1) / (r, g, 0, 1); GLES gives
    (L, L, L, 1) / (L, L, L, A).
    """
    if components == 1:
        tex_gl.swizzle = "RRR1"
    elif components == 2:
        tex_gl.swizzle = "RRRG"


def _no_mip(min_filter: str) -> str:
    return min_filter.split("_mipmap_")[0] if "_mipmap_" in min_filter else min_filter


def _filters(min_filter: str, mag_filter: str) -> tuple[int, int]:
    return (getattr(moderngl, min_filter.upper()), getattr(moderngl, mag_filter.upper()))


def _check_components(components: Any) -> int:
    if (
        isinstance(components, bool)
        or not isinstance(components, (int, np.integer))
        or int(components) not in BASE_FORMATS
    ):
        raise ConfigError(
            f"components must be 1, 2, 3 or 4, got {brief(components)}",
            key="components",
            value=components,
        )
    return int(components)


def _check_bits(bits: Any) -> int:
    if isinstance(bits, bool) or bits not in DEPTH_BITS:
        raise ConfigError(f"bits must be 16, 24 or 32, got {brief(bits)}", key="bits", value=bits)
    return int(bits)


def _check_format(components: int, dtype: str, fmt: str | None) -> str:
    """The profile format name for the arguments (``fmt`` checked against them)."""
    expected = format_name(components, dtype)
    if fmt is None:
        return expected
    if fmt in PACKED_FORMATS:
        if PACKED_FORMATS[fmt] != components or dtype != "f1":
            raise ConfigError(
                f"fmt {fmt!r} needs components={PACKED_FORMATS[fmt]} and dtype='f1', got "
                f"components={components!r}, dtype={dtype!r}",
                key="fmt",
                value=fmt,
            )
        return fmt
    if fmt != expected:
        raise ConfigError(
            f"fmt {brief(fmt)} does not match components={components!r}, dtype={dtype!r} "
            f"(that is {expected!r})",
            key="fmt",
            value=fmt,
        )
    return fmt


class TextureMixin(DeviceBase):
    """texture, cube_map, depth_texture, renderbuffer, upload, read_texture."""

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
        self._live("texture()")
        size = check_size("size", size)
        components = _check_components(components)
        check_choice("dtype", dtype, tuple(DTYPES))
        check_choice("wrap", wrap, WRAPS)
        check_choice("min_filter", min_filter, MIN_FILTERS)
        check_choice("mag_filter", mag_filter, MAG_FILTERS)
        if not isinstance(mipmap, bool):
            raise ConfigError(f"mipmap must be True or False, got {brief(mipmap)}", key="mipmap")
        name = _check_format(components, dtype, fmt)
        label = self._label(label)
        call = (
            f"texture({label!r}, size={size!r}, components={components}, dtype={dtype!r}, "
            f"wrap={wrap!r}, min_filter={min_filter!r}, mipmap={mipmap!r})"
        )
        allocated, incomplete = self._image_rules(call, size, name, min_filter)
        made_mips, incomplete = self._mipmap_rules(call, size, wrap, min_filter, mipmap, incomplete)
        tex_gl = self._own(self.ctx.texture(size if allocated else (1, 1), components, dtype=dtype))
        luminance_swizzle(tex_gl, components)
        tex_gl.filter = _filters(min_filter if made_mips else _no_mip(min_filter), mag_filter)
        # moderngl has no MIRRORED_REPEAT switch; "mirror" renders as REPEAT on the desktop.
        tex_gl.repeat_x = tex_gl.repeat_y = wrap != "clamp"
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
            incomplete_rule=incomplete,
            allocated=allocated,
        )
        self._builder.create("texture", label, size, name, size[0] * size[1] * tex.bytes_per_texel)
        if data is not None:
            self.upload(tex, data)
        return tex

    def _image_rules(
        self, call: str, size: tuple[int, int], name: str, min_filter: str
    ) -> tuple[bool, Rule | None]:
        """Size and format rules of a 2D texture: (allocated, the rule making it incomplete)."""
        p = self.profile
        limit = p.limits["MAX_TEXTURE_SIZE"]
        allocated, incomplete = True, None
        if max(size) > limit:
            self._violate(
                Rule.TEXTURE_SIZE,
                call,
                f"{size[0]}x{size[1]} exceeds MAX_TEXTURE_SIZE {limit}: GL_INVALID_VALUE, the "
                "texture has no image and samples (0, 0, 0, 1)",
            )
            allocated, incomplete = False, Rule.TEXTURE_SIZE
        if name not in p.formats.color_sampleable:
            self._violate(
                Rule.FORMAT_SAMPLE,
                call,
                f"format {name!r} cannot be a texture on {p.name} (sampleable: "
                f"{sorted(p.formats.color_sampleable)}): no image, samples (0, 0, 0, 1)",
            )
            allocated, incomplete = False, incomplete or Rule.FORMAT_SAMPLE
        if allocated and min_filter != "nearest" and name not in p.formats.color_filterable:
            self._violate(
                Rule.FORMAT_FILTER,
                call,
                f"format {name!r} cannot be filtered with {min_filter!r} on {p.name}: the "
                "texture is incomplete and samples (0, 0, 0, 1)",
            )
            incomplete = incomplete or Rule.FORMAT_FILTER
        return allocated, incomplete

    def _mipmap_rules(
        self,
        call: str,
        size: tuple[int, int],
        wrap: str,
        min_filter: str,
        mipmap: bool,
        incomplete: Rule | None,
    ) -> tuple[bool, Rule | None]:
        """ES 2.0 NPOT and mipmap rules: (mipmaps made, the rule making it incomplete)."""
        p = self.profile
        w, h = size
        npot = not (is_pot(w) and is_pot(h))
        uses_mips = "mipmap" in min_filter
        if npot and wrap != "clamp" and not p.npot.repeat:
            self._violate(
                Rule.NPOT_WRAP,
                call,
                f"NPOT {w}x{h} with wrap {wrap!r}: core ES 2.0 needs CLAMP_TO_EDGE; the texture "
                "is incomplete and samples (0, 0, 0, 1)",
            )
            incomplete = incomplete or Rule.NPOT_WRAP
        made_mips = mipmap
        if npot and not p.npot.mipmap:
            if mipmap:
                self._violate(
                    Rule.NPOT_GENERATE_MIPMAP,
                    call,
                    f"glGenerateMipmap on NPOT {w}x{h} without an NPOT-mipmap extension: "
                    "GL_INVALID_OPERATION, no mipmaps are made",
                )
                made_mips = False
            if uses_mips:
                # §3.8.2: the filter alone makes an NPOT texture incomplete, mipmaps or not.
                self._violate(
                    Rule.NPOT_MIPMAP,
                    call,
                    f"NPOT {w}x{h} with min_filter {min_filter!r}: core ES 2.0 allows only "
                    "NEAREST or LINEAR; the texture is incomplete and samples (0, 0, 0, 1)",
                )
                incomplete = incomplete or Rule.NPOT_MIPMAP
        elif uses_mips and not mipmap:
            self._violate(
                Rule.MIPMAP_INCOMPLETE,
                call,
                f"min_filter {min_filter!r} without mipmaps: the texture is incomplete and "
                "samples (0, 0, 0, 1)",
            )
            incomplete = incomplete or Rule.MIPMAP_INCOMPLETE
        return made_mips, incomplete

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

        Faces are filled by rendering (``attach_cube_face``) or by :meth:`upload` with
        ``face=``. ES 2.0 cube maps are always CLAMP_TO_EDGE here, and ``min_filter`` may not
        be a mipmap filter (no cube mipmaps are generated).

        Raises
        ------
        ProfileViolation
            strict mode: ``cube_map_size`` (face_size > MAX_CUBE_MAP_TEXTURE_SIZE),
            ``format_sample``; ``format_render`` is checked when a face is attached.
        """
        self._live("cube_map()")
        if (
            isinstance(face_size, bool)
            or not isinstance(face_size, (int, np.integer))
            or face_size < 1
        ):
            raise ConfigError(
                f"face_size must be a positive integer, got {brief(face_size)}",
                key="face_size",
                value=face_size,
            )
        face_size = int(face_size)
        components = _check_components(components)
        check_choice("dtype", dtype, tuple(DTYPES))
        check_choice("min_filter", min_filter, ("nearest", "linear"))
        check_choice("mag_filter", mag_filter, MAG_FILTERS)
        name = format_name(components, dtype)
        label = self._label(label)
        call = (
            f"cube_map({label!r}, face_size={face_size}, components={components}, dtype={dtype!r})"
        )
        p = self.profile
        limit = p.limits["MAX_CUBE_MAP_TEXTURE_SIZE"]
        allocated, incomplete = True, None
        if face_size > limit:
            self._violate(
                Rule.CUBE_MAP_SIZE,
                call,
                f"face {face_size} exceeds MAX_CUBE_MAP_TEXTURE_SIZE {limit}: GL_INVALID_VALUE, "
                "the cube map has no image and samples (0, 0, 0, 1)",
            )
            allocated, incomplete = False, Rule.CUBE_MAP_SIZE
        if name not in p.formats.color_sampleable:
            self._violate(
                Rule.FORMAT_SAMPLE,
                call,
                f"format {name!r} cannot be a texture on {p.name}: samples (0, 0, 0, 1)",
            )
            allocated, incomplete = False, incomplete or Rule.FORMAT_SAMPLE
        n = face_size if allocated else 1
        cube_gl = self._own(self.ctx.texture_cube((n, n), components, dtype=dtype))
        luminance_swizzle(cube_gl, components)
        cube_gl.filter = _filters(min_filter, mag_filter)
        cube = CubeMap(
            label,
            face_size,
            components,
            dtype,
            name,
            min_filter,
            mag_filter,
            cube_gl,
            incomplete_rule=incomplete,
            allocated=allocated,
        )
        nbytes = 6 * face_size * face_size * cube.bytes_per_texel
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
        self._live("depth_texture()")
        size = check_size("size", size)
        bits = _check_bits(self.profile.depth_bits if bits is None else bits)
        label = self._label(label)
        name = f"depth{bits}"
        call = f"depth_texture({label!r}, size={size!r}, bits={bits})"
        p = self.profile
        incomplete: Rule | None = None
        if not p.depth_texture:
            self._violate(
                Rule.DEPTH_TEXTURE,
                call,
                f"{p.name} has no GL_OES_depth_texture: the depth render completes but sampling "
                "the texture gives solid black (0, 0, 0, 1)",
            )
            incomplete = Rule.DEPTH_TEXTURE
        elif name not in p.formats.depth_sampleable:
            self._violate(
                Rule.DEPTH_TEXTURE,
                call,
                f"{name!r} is not a sampleable depth format on {p.name} "
                f"({sorted(p.formats.depth_sampleable)}): samples (0, 0, 0, 1)",
            )
            incomplete = Rule.DEPTH_TEXTURE
        limit = p.limits["MAX_TEXTURE_SIZE"]
        allocated = True
        if max(size) > limit:
            self._violate(
                Rule.TEXTURE_SIZE, call, f"{size[0]}x{size[1]} exceeds MAX_TEXTURE_SIZE {limit}"
            )
            allocated, incomplete = False, incomplete or Rule.TEXTURE_SIZE
        tex_gl = self._own(self.ctx.depth_texture(size if allocated else (1, 1)))
        tex_gl.compare_func = ""  # sampled as a plain sampler2D (d, d, d, 1), not a shadow map
        tex_gl.filter = (moderngl.NEAREST, moderngl.NEAREST)
        tex_gl.repeat_x = tex_gl.repeat_y = False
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
        self._live("renderbuffer()")
        size = check_size("size", size)
        p = self.profile
        if depth:
            bits = _check_bits(p.depth_bits if bits is None else bits)
            name = f"depth{bits}"
        else:
            bits = 0
            name = check_choice("fmt", fmt, sorted(COLOR_FORMATS))
        label = self._label(label)
        call = f"renderbuffer({label!r}, size={size!r}, depth={depth!r}, bits={bits!r})"
        incomplete: Rule | None = None
        limit = p.limits["MAX_RENDERBUFFER_SIZE"]
        if max(size) > limit:
            self._violate(
                Rule.RENDERBUFFER_SIZE,
                call,
                f"{size[0]}x{size[1]} exceeds MAX_RENDERBUFFER_SIZE {limit}: GL_INVALID_VALUE, "
                "no storage; a framebuffer using it is incomplete",
            )
            incomplete = Rule.RENDERBUFFER_SIZE
        if depth and bits not in p.depth_renderbuffer_bits:
            self._violate(
                Rule.DEPTH_RENDERBUFFER_BITS,
                call,
                f"{bits}-bit depth renderbuffers do not exist on {p.name} (has "
                f"{sorted(p.depth_renderbuffer_bits)}): GL_INVALID_ENUM, no storage",
            )
            incomplete = incomplete or Rule.DEPTH_RENDERBUFFER_BITS
        if not depth and name not in p.formats.color_renderable:
            self._violate(
                Rule.FORMAT_RENDER,
                call,
                f"format {name!r} is not colour-renderable on {p.name} "
                f"({sorted(p.formats.color_renderable)}): no storage",
            )
            incomplete = incomplete or Rule.FORMAT_RENDER
        gl_size = size if incomplete is None else (1, 1)
        if depth:
            rb_gl = self._own(self.ctx.depth_renderbuffer(gl_size))
            if incomplete is None and bits != 24:
                _glraw.set_depth_storage(rb_gl.glo, bits, size)
        else:
            comps, dt = COLOR_FORMATS[name]
            rb_gl = self._own(self.ctx.renderbuffer(gl_size, comps, dtype=dt))
        rb = Renderbuffer(
            label, size, bool(depth), bits, name, rb_gl, incomplete is None, incomplete
        )
        self._builder.create("renderbuffer", label, size, name, 0)
        return rb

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
            Sub-image region (``glTexSubImage2D``), inside the texture.

        Records an ``upload`` event with the bytes the device would copy.
        """
        self._live("upload()")
        if not isinstance(tex, (Texture, CubeMap)):
            raise ConfigError(
                f"upload needs a Texture or CubeMap from this DeviceContext, got {brief(tex)}",
                key="tex",
                value=tex,
            )
        if isinstance(tex, Texture) and tex.depth:
            raise ConfigError(f"texture {tex.label!r} is a depth texture: render into it instead")
        index: int | None = None
        if isinstance(tex, CubeMap):
            if face is None:
                raise ConfigError(f"upload to cube map {tex.label!r} needs face=")
            index = check_face(face)
        elif face is not None:
            raise ConfigError(
                f"upload to texture {tex.label!r}: face= is for cube maps, got {brief(face)}",
                key="face",
                value=face,
            )
        if viewport is not None:
            viewport = check_region("viewport", viewport, tex.size)
        w, h = (viewport[2], viewport[3]) if viewport else tex.size
        arr = self._texel_array(tex, data, w, h)
        self._builder.upload(tex.label, w * h * tex.bytes_per_texel, tex.fmt, (w, h))
        if not tex.allocated:
            return  # the device rejected the texture: the upload has nowhere to go
        if index is not None:
            tex.gl.write(index, arr.tobytes(), viewport=viewport)
        else:
            tex.gl.write(arr.tobytes(), viewport=viewport)
            if isinstance(tex, Texture) and tex.mipmap:
                tex.gl.build_mipmaps()

    def _texel_array(self, tex: Texture | CubeMap, data: Any, w: int, h: int) -> np.ndarray:
        """``data`` checked against a ``w`` x ``h`` region of ``tex``, in the stored dtype."""
        expected = np.dtype(DTYPES[tex.dtype])
        if isinstance(data, (bytes, bytearray, memoryview)):
            raw = bytes(data)
            need = w * h * tex.components * expected.itemsize
            if len(raw) != need:
                raise ConfigError(
                    f"upload to {tex.label!r}: {len(raw)} bytes given, {need} needed for "
                    f"{w}x{h}x{tex.components} {tex.dtype}"
                )
            arr = np.frombuffer(raw, dtype=expected)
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
        return np.ascontiguousarray(arr.astype(expected, copy=False))

    def read_texture(self, tex: Texture | CubeMap, *, face: int | None = None) -> np.ndarray:
        """Read a texture's stored texels (debugging / tests; not a GLES 2.0 call, not traced).

        Returns
        -------
        (H, W, components) ndarray in the texture's dtype, or (H, W) float32 for depth
            Rows as uploaded (t = 0 first); 1 x 1 when the device gave it no image.
        """
        self._live("read_texture()")
        if isinstance(tex, CubeMap):
            if face is None:
                raise ConfigError(f"read_texture of cube map {tex.label!r} needs face=")
            raw = tex.gl.read(check_face(face))
            n = tex.face_size if tex.allocated else 1
            return np.frombuffer(raw, dtype=DTYPES[tex.dtype]).reshape(n, n, tex.components).copy()
        if not isinstance(tex, Texture):
            raise ConfigError(
                f"read_texture needs a Texture or CubeMap, got {brief(tex)}", key="tex", value=tex
            )
        w, h = tex.size if tex.allocated else (1, 1)
        if tex.depth:
            return np.frombuffer(tex.gl.read(), dtype=np.float32).reshape(h, w).copy()
        raw = tex.gl.read()
        return np.frombuffer(raw, dtype=DTYPES[tex.dtype]).reshape(h, w, tex.components).copy()
