"""Vertex data and draws on a DeviceContext.

Every draw is counted: a samples-passed query gives the fragments that passed the depth
test, recorded in the trace with the program's static cycles per fragment and texture
lookups (what the cost model prices). What the device would sample is bound in the
program's units: a black (0, 0, 0, 1) texture for an incomplete one or one past
MAX_TEXTURE_IMAGE_UNITS, and a snapshot of the previous contents for a texture that is also
attached to the bound framebuffer (ES 2.0 §4.4.3 leaves that feedback loop undefined; a
tiler samples what the texture held before the pass).

Conventions: vertex attributes are float32; indices are stored as uint32 (the 16-bit limit
of core ES 2.0 is a rule, ``element_index_uint``, not a storage format). Matrices passed as
``uniforms`` may be numpy (4, 4) / (3, 3) row-major (transposed to GL's column-major here)
or flat (16,) / (9,) already column-major float32.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

import moderngl
import numpy as np

from ..._io import brief
from ...errors import ConfigError
from ...profiles.rules import Rule
from ._base import DROPPED, DeviceBase, check_choice
from .frames import release_query
from .resources import CubeMap, Framebuffer, Geometry, Program, Texture
from .textures import luminance_swizzle

__all__ = ["DRAW_MODES", "DrawMixin"]

#: Draw mode → (moderngl primitive name, primitives drawn from n vertices).
DRAW_MODES = {
    "points": ("POINTS", lambda v: v),
    "lines": ("LINES", lambda v: v // 2),
    "line_strip": ("LINE_STRIP", lambda v: max(v - 1, 0)),
    "line_loop": ("LINE_LOOP", lambda v: v if v > 1 else 0),
    "triangles": ("TRIANGLES", lambda v: v // 3),
    "triangle_strip": ("TRIANGLE_STRIP", lambda v: max(v - 2, 0)),
    "triangle_fan": ("TRIANGLE_FAN", lambda v: max(v - 2, 0)),
}
_DEPTH_FUNCS = ("<", "<=", ">", ">=", "==", "!=", "always", "never")


def _vertex_array(label: str, name: str, values: Any, rows: int | None) -> np.ndarray:
    """One attribute's data as contiguous (N, k) float32, k in 1..4, finite, N == ``rows``."""
    try:
        arr = np.asarray(values, dtype=np.float32)
    except (TypeError, ValueError):
        raise ConfigError(
            f"geometry {label!r}: {name!r} must be numbers, got {brief(values)}", key=name
        ) from None
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2 or not 1 <= arr.shape[1] <= 4:
        raise ConfigError(f"geometry {label!r}: {name!r} must be (N, 1..4), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ConfigError(f"geometry {label!r}: {name!r} has non-finite values")
    if rows is not None and arr.shape[0] != rows:
        raise ConfigError(f"geometry {label!r}: {name!r} has {arr.shape[0]} rows, not {rows}")
    return np.ascontiguousarray(arr)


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
    except Exception as exc:  # moderngl's struct errors name neither the uniform nor the value
        raise ConfigError(
            f"program {program!r}: cannot set uniform {name!r} to {brief(value)} ({exc})",
            key=name,
            value=value,
        ) from exc


class DrawMixin(DeviceBase):
    """geometry, update_geometry, draw."""

    _black: dict[str, Any]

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

        Returns
        -------
        Geometry
            Its buffers can be rewritten with :meth:`update_geometry`.
        """
        self._live("geometry()")
        if not isinstance(arrays, Mapping) or not arrays:
            raise ConfigError(f"geometry {brief(label)}: give at least one attribute array")
        data: dict[str, np.ndarray] = {}
        n: int | None = None
        for name, values in arrays.items():
            data[name] = _vertex_array(str(label), name, values, n)
            n = data[name].shape[0]
        assert n is not None  # arrays is not empty
        if n == 0:
            raise ConfigError(f"geometry {brief(label)}: the arrays hold no vertices")
        label = self._label(label)
        bufs = {
            name: (self._own(self.ctx.buffer(arr.tobytes())), arr.shape[1])
            for name, arr in data.items()
        }
        ibuf, icount = None, 0
        invalid: Rule | None = None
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
                    Rule.ELEMENT_INDEX_UINT,
                    f"geometry({label!r}, indices up to {int(idx.max())})",
                    "ES 2.0 indices are 16-bit without GL_OES_element_index_uint: "
                    "GL_INVALID_ENUM, draws of this geometry do nothing",
                )
                invalid = Rule.ELEMENT_INDEX_UINT
            ibuf = self._own(self.ctx.buffer(idx.astype(np.uint32).tobytes()))
            icount = int(idx.size)
        return Geometry(label, bufs, int(n), ibuf, icount, invalid_rule=invalid)

    def update_geometry(self, geometry: Geometry, arrays: Mapping[str, np.ndarray]) -> None:
        """Rewrite vertex buffers of ``geometry`` in place (``glBufferSubData``).

        For geometry whose contents change every frame (the cube-map fold's triangles):
        the buffers are rewritten, not recreated, and each rewrite is an upload the device
        pays for.

        Parameters
        ----------
        geometry : Geometry
            From :meth:`geometry` on this context.
        arrays : mapping attribute name → (N, k) float32 ndarray
            Some or all of the geometry's attributes, each with the N rows and k components
            it was created with.

        Records one ``upload`` event per buffer (``resource="buffer"``, ``fmt`` float32xk,
        ``size`` (N, 1), bytes N * k * 4).
        """
        self._live("update_geometry()")
        if not isinstance(geometry, Geometry):
            raise ConfigError(
                f"update_geometry needs a Geometry from DeviceContext.geometry, got "
                f"{brief(geometry)}",
                key="geometry",
                value=geometry,
            )
        if not isinstance(arrays, Mapping) or not arrays:
            raise ConfigError(f"update_geometry {geometry.label!r}: give at least one array")
        data: dict[str, np.ndarray] = {}
        for name, values in arrays.items():
            if name not in geometry.arrays:
                raise ConfigError(
                    f"update_geometry {geometry.label!r}: it has no attribute {brief(name)} "
                    f"(has {sorted(geometry.arrays)})",
                    key=str(name),
                )
            arr = _vertex_array(geometry.label, name, values, geometry.vertex_count)
            components = geometry.arrays[name][1]
            if arr.shape[1] != components:
                raise ConfigError(
                    f"update_geometry {geometry.label!r}: {name!r} has {arr.shape[1]} components "
                    f"per vertex, the buffer holds {components}"
                )
            data[name] = arr
        for name, arr in data.items():  # all checked before any is written
            geometry.arrays[name][0].write(arr.tobytes())
            self._builder.upload(
                f"{geometry.label}.{name}",
                arr.nbytes,
                f"float32x{arr.shape[1]}",
                (arr.shape[0], 1),
                resource="buffer",
            )

    def _vao(self, program: Program, geom: Geometry) -> Any:
        key = id(program.gl)
        vao = geom._vaos.get(key)
        if vao is None:
            content = [
                (buf, f"{k}f", name)
                for name, (buf, k) in geom.arrays.items()
                if name in program.gl and isinstance(program.gl[name], moderngl.Attribute)
            ]
            if geom.index_buffer is not None:
                vao = self.ctx.vertex_array(
                    program.gl, content, geom.index_buffer, index_element_size=4
                )
            else:
                vao = self.ctx.vertex_array(program.gl, content)
            geom._vaos[key] = vao
            self._own(vao)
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
            Draw a sub-range (default: all), inside the geometry's vertices (indices when
            indexed).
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
        self._live("draw()")
        if not isinstance(program, Program):
            raise ConfigError(
                f"program must be a Program from DeviceContext.program, got {brief(program)}",
                key="program",
                value=program,
            )
        check_choice("mode", mode, tuple(DRAW_MODES))
        check_choice("depth_func", depth_func, _DEPTH_FUNCS)
        if cull not in (None, "back", "front"):
            raise ConfigError(f"cull must be None, 'back' or 'front', got {brief(cull)}")
        for name, arg in (("textures", textures), ("uniforms", uniforms)):
            if arg is not None and not isinstance(arg, Mapping):
                raise ConfigError(
                    f"{name} must be a mapping keyed by uniform name, got {brief(arg)}",
                    key=name,
                    value=arg,
                )
        fb = self._bound
        textures = dict(textures or {})
        call = f"draw({program.label!r} into {fb.target!r})"
        if self._programs_bound != program.label:
            self._programs_bound = program.label
            self._builder.bind_program(program.label)
        snapshots = self._bind_textures(call, program, fb, textures)
        try:
            for name, value in (uniforms or {}).items():
                member = program.gl[name] if name in program.gl else None
                if isinstance(member, moderngl.Uniform):
                    _set_uniform(member, name, value, program.label)
            vao, n_vertices = self._vertex_range(call, program, geometry, vertices, first)
            fragments, query, measured = self._issue(
                call,
                fb,
                geometry,
                vao,
                (mode, n_vertices, first),
                (depth_test, depth_func, depth_write, cull, blend),
                count=count,
            )
        finally:
            for s in snapshots:
                s.release()
        self._builder.draw(
            program.label,
            fragments=fragments,
            cycles_per_fragment=program.cycles_per_fragment,
            lookups=program.texture_lookups_per_fragment,
            vertices=n_vertices,
            primitives=DRAW_MODES[mode][1](n_vertices),
            mode=mode,
            textures=[t.label for t in textures.values()],
            depth_test=depth_test,
            measured=measured,
        )
        if query is not None:
            self._pending.append((len(self._builder.events) - 1, query))
        return fragments

    def _bind_textures(
        self, call: str, program: Program, fb: Framebuffer, textures: dict[str, Any]
    ) -> list[Any]:
        """Bind each texture (or what the device would sample instead) to its unit.

        Returns the snapshots made for feedback loops (released after the draw).
        """
        unit_limit = self.profile.limits["MAX_TEXTURE_IMAGE_UNITS"]
        snapshots: list[Any] = []
        for unit, (uname, tex) in enumerate(textures.items()):
            if not isinstance(tex, (Texture, CubeMap)):
                raise ConfigError(
                    f"{call}: textures[{uname!r}] must be a Texture or CubeMap, got {brief(tex)}"
                )
            kind = "cube" if isinstance(tex, CubeMap) else "2d"
            gl_tex = tex.gl
            if unit >= unit_limit:
                self._violate(
                    Rule.TEXTURE_UNITS,
                    call,
                    f"sampler {uname!r} needs unit {unit}, MAX_TEXTURE_IMAGE_UNITS is {unit_limit}",
                )
                gl_tex = self._black_texture(kind)
            elif tex.incomplete_rule is not None:
                self._builder.warn(
                    tex.incomplete_rule,
                    f"{call}: sampling {tex.label!r}",
                    f"{tex.label!r} is incomplete on {self.profile.name} ({tex.incomplete_rule}): "
                    "it samples (0, 0, 0, 1)",
                )
                gl_tex = self._black_texture(kind)
            elif fb.attached(tex):
                self._violate(
                    Rule.FEEDBACK_LOOP,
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
        return snapshots

    def _vertex_range(
        self, call: str, program: Program, geometry: Any, vertices: int | None, first: int
    ) -> tuple[Any, int]:
        """The vertex array to render and the vertices a draw of it issues."""
        if isinstance(geometry, Geometry):
            vao, total = self._vao(program, geometry), geometry.count
        elif isinstance(geometry, moderngl.VertexArray):
            vao, total = geometry, int(geometry.vertices)
        else:
            raise ConfigError(
                f"{call}: geometry must be a Geometry from DeviceContext.geometry, got "
                f"{brief(geometry)}",
                key="geometry",
                value=geometry,
            )
        counts = (first,) if vertices is None else (first, vertices)
        if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in counts):
            raise ConfigError(
                f"{call}: first and vertices must be integers, got first={brief(first)}, "
                f"vertices={brief(vertices)}"
            )
        n_vertices = total - int(first) if vertices is None else int(vertices)
        if n_vertices < 0 or first < 0 or first + n_vertices > total:
            raise ConfigError(
                f"{call}: bad range first={first!r}, vertices={vertices!r} (the geometry has "
                f"{total} vertices)"
            )
        return vao, n_vertices

    def _issue(
        self,
        call: str,
        fb: Framebuffer,
        geometry: Any,
        vao: Any,
        what: tuple[str, int, int],
        raster: tuple[bool, str, bool, str | None, bool],
        *,
        count: bool,
    ) -> tuple[int, Any, bool]:
        """Render (unless the device would drop the draw): (fragments, pending query, measured)."""
        mode, n_vertices, first = what
        depth_test, depth_func, depth_write, cull, blend = raster
        bad_geometry = getattr(geometry, "invalid_rule", None)
        if bad_geometry is not None:
            self._builder.warn(
                bad_geometry,
                call,
                "the device rejects this geometry's 32-bit indices (GL_INVALID_ENUM): the draw "
                "does nothing",
            )
            return 0, None, False
        if fb.incomplete_rule is not None:
            self._builder.warn(fb.incomplete_rule, call, f"{DROPPED}, the draw does nothing")
            return 0, None, False
        if n_vertices <= 0:
            return 0, None, False
        ctx = self.ctx
        ctx.enable_only(
            (moderngl.DEPTH_TEST if depth_test else 0)
            | (moderngl.CULL_FACE if cull else 0)
            | (moderngl.BLEND if blend else 0)
        )
        if depth_test:
            ctx.depth_func = {"always": "1", "never": "0"}.get(depth_func, depth_func)
        if cull:
            ctx.cull_face = cull
        if blend:
            ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        old_dm = fb.gl.depth_mask
        fb.gl.depth_mask = bool(depth_write)
        query = ctx.query(samples=True)
        try:
            with query:
                vao.render(getattr(moderngl, DRAW_MODES[mode][0]), vertices=n_vertices, first=first)
        except BaseException:
            release_query(query)
            raise
        finally:
            fb.gl.depth_mask = old_dm
        if not count:
            return 0, query, True
        try:
            return int(query.samples), None, True
        finally:
            release_query(query)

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
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._black[kind] = self._own(tex)
        return tex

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
            luminance_swizzle(copy, tex.components)
        return copy
