"""RenderContext: the renderer's resources on a profile-guarded DeviceContext.

Every texture, cube map, framebuffer, program and draw goes through
:class:`andar_py.device.DeviceContext` (profile rules, FrameTrace, fragment counts). This
module only caches what a frame reuses, so a steady stream of frames creates no GL
objects after the first: programs by (name, defines), mesh buffers per mesh, the camera
textures per size, one cube map per marker, one framebuffer for all cube faces of a size,
and the back-face targets per object.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import RenderError
from ..scene import Mesh
from .programs import load_manifest, load_source

__all__ = ["Offscreen", "RenderContext"]


@dataclass(eq=False)
class Offscreen:
    """An RGBA8 colour texture plus depth (a depth texture or a renderbuffer) and their FBO."""

    fb: Any
    color: Any
    depth: Any
    depth_is_texture: bool


# Two triangles covering [-1, 1]^2: NDC for the full-screen quad, the unit square the
# shadow's mvp maps onto the marker plane.
_UNIT_SQUARE = np.array([[-1, -1], [1, -1], [1, 1], [-1, -1], [1, 1], [-1, 1]], np.float32)


def _label_for(name: str, defines: Mapping[str, int]) -> str:
    return name + "".join(f"+{k}" for k in sorted(defines))


class RenderContext:
    """Cached GL resources for the passes (see the module docstring).

    Parameters
    ----------
    device : DeviceContext
    """

    def __init__(self, device: Any) -> None:
        self.device = device
        self._manifest = load_manifest()["programs"]
        self._programs: dict[tuple[str, tuple[tuple[str, int], ...]], Any] = {}
        self._meshes: dict[tuple[int, bool], tuple[Mesh, Any]] = {}
        self._dynamic: dict[tuple[str, int], Any] = {}
        self._camera: dict[tuple[Any, ...], dict[str, Any]] = {}
        self._cubes: dict[tuple[str, int], Any] = {}
        self._cube_fbos: dict[int, Any] = {}
        self._offscreen: dict[tuple[str, tuple[int, int], bool], Offscreen] = {}
        self._quad: Any = None
        self._shadow_quad: Any = None

    # ------------------------------------------------------------------ programs
    def program(self, name: str, defines: Mapping[str, int]) -> Any:
        """The linked program ``name`` of glsl_es/programs.yaml with ``defines`` (cached)."""
        key = (name, tuple(sorted(defines.items())))
        prog = self._programs.get(key)
        if prog is None:
            entry = self._manifest.get(name)
            if entry is None:
                raise RenderError(f"program {name!r} is not in glsl_es/programs.yaml")
            profile = self.device.profile
            vs = load_source(entry["vertex"], dict(defines), profile=profile)
            fs = load_source(entry["fragment"], dict(defines), profile=profile)
            prog = self.device.program(_label_for(name, defines), vs, fs)
            self._programs[key] = prog
        return prog

    # ------------------------------------------------------------------ geometry
    def _mesh_geometry(self, mesh: Mesh, with_thickness: bool) -> Any:
        key = (id(mesh), with_thickness)
        hit = self._meshes.get(key)
        if hit is None:
            arrays = {"a_position": mesh.positions, "a_normal": mesh.normals}
            if with_thickness:
                arrays["a_thickness_n"] = mesh.thickness_n()[:, None]
            geom = self.device.geometry(f"mesh.{mesh.name}", arrays, indices=mesh.faces)
            hit = (mesh, geom)  # keep the mesh alive so its id stays unique
            self._meshes[key] = hit
        return hit[1]

    def _dynamic_geometry(self, label: str, arrays: dict[str, np.ndarray]) -> Any:
        """Geometry whose contents change every frame: buffers are rewritten, not recreated.

        The rewrite goes through ``DeviceContext.update_geometry`` on every frame, the first
        included, so each frame's trace holds the same vertex upload (what the device app
        pays per frame for triangles it computes on the CPU).
        """
        n = len(next(iter(arrays.values())))
        key = (label, n)
        geom = self._dynamic.get(key)
        if geom is None:
            geom = self.device.geometry(label, arrays)
            self._dynamic[key] = geom
        self.device.update_geometry(geom, arrays)
        return geom

    def _fullscreen_quad(self) -> Any:
        if self._quad is None:
            self._quad = self.device.geometry("quad", {"a_position": _UNIT_SQUARE})
        return self._quad

    # ------------------------------------------------------------------ textures
    def upload_camera(self, frame: Any) -> dict[str, Any]:
        """Upload a camera frame; returns its sampler → texture mapping.

        Parameters
        ----------
        frame : (H, W, 3) uint8 BGR ndarray or YuvPlanes
            BGR is reordered to RGB on the CPU (ES 2.0 has no BGR upload format).
        """
        from .frames import YuvPlanes

        dev = self.device
        if isinstance(frame, YuvPlanes):
            h, w = frame.y.shape
            key: tuple[Any, ...] = ("yuv", w, h)
            tex = self._camera.get(key)
            if tex is None:
                tex = {
                    "u_luma": dev.texture("camera.y", (w, h), 1),
                    "u_chroma": dev.texture("camera.uv", (w // 2, h // 2), 2),
                }
                self._camera[key] = tex
            dev.upload(tex["u_luma"], np.ascontiguousarray(frame.y)[:, :, None])
            dev.upload(tex["u_chroma"], np.ascontiguousarray(frame.uv))
            return tex
        h, w = frame.shape[:2]
        key = ("rgb", w, h)
        tex = self._camera.get(key)
        if tex is None:
            tex = {"u_camera": dev.texture("camera", (w, h), 3)}
            self._camera[key] = tex
        dev.upload(tex["u_camera"], np.ascontiguousarray(frame[:, :, ::-1]))
        return tex

    def cube_map(self, label: str, face_px: int) -> Any:
        """The RGBA8 cube map ``label`` with ``face_px`` faces (cached)."""
        key = (label, face_px)
        cube = self._cubes.get(key)
        if cube is None:
            cube = self.device.cube_map(label.replace(":", "_"), face_px, 4)
            self._cubes[key] = cube
        return cube

    def offscreen(self, label: str, size: tuple[int, int], *, depth_texture: bool) -> Offscreen:
        """An NPOT-safe (clamp, nearest, no mipmap) RGBA8 target with depth (cached)."""
        key = (label, tuple(size), depth_texture)
        hit = self._offscreen.get(key)  # type: ignore[arg-type]
        if hit is None:
            dev = self.device
            color = dev.texture(
                f"{label}.color", size, 4, min_filter="nearest", mag_filter="nearest"
            )
            if depth_texture:
                depth = dev.depth_texture(f"{label}.depth", size)
            else:
                depth = dev.renderbuffer(f"{label}.depth", size, depth=True)
            fb = dev.framebuffer(label, color, depth)
            hit = Offscreen(fb, color, depth, depth_texture)
            self._offscreen[key] = hit  # type: ignore[index]
        return hit

    # ------------------------------------------------------------------ binding
    def bind_screen(self) -> None:
        self.device.bind_framebuffer("screen")

    def bind_offscreen(self, target: Offscreen) -> None:
        self.device.bind_framebuffer(target.fb)

    def bind_cube_face(self, cube: Any, face: int) -> None:
        """Attach ``face`` of ``cube`` to the one cube framebuffer of its size and bind it."""
        n = cube.face_size
        fb = self._cube_fbos.get(n)
        if fb is None:
            fb = self.device.framebuffer(f"cube_fbo{n}", cube)
            self._cube_fbos[n] = fb
        # Always (re)bind: attach_cube_face is a raw call on the *GL-bound* framebuffer, and
        # another Renderer on the same context may have bound its own since (a repeated bind
        # of the same target records no event).
        self.device.bind_framebuffer(fb)
        if fb.cube is not cube or fb.face != face:  # a new FBO already holds face 0
            self.device.attach_cube_face(fb, cube, face)
            self.device.bind_framebuffer(fb)

    def clear(self, *, color: tuple[float, float, float, float]) -> None:
        """Clear the bound target's colour to ``color`` and its depth to 1."""
        self.device.clear(color, depth=True)

    # ------------------------------------------------------------------ draws
    # Draws pass count=False: the fragment count (a samples-passed query) is resolved when
    # the frame's trace is built, so llvmpipe is not made to finish after every draw.
    def draw_quad(self, program: Any, textures: Mapping[str, Any]) -> int:
        """A full-screen quad without depth test."""
        return int(
            self.device.draw(
                program,
                self._fullscreen_quad(),
                textures=dict(textures),
                depth_test=False,
                count=False,
            )
        )

    def draw_triangles(self, program: Any, rows: np.ndarray, textures: Mapping[str, Any]) -> int:
        """Triangles from rows ``x_ndc, y_ndc, s q, t q, q`` (K, 5) float32, no depth test."""
        geom = self._dynamic_geometry(
            f"fold{len(rows)}", {"a_position": rows[:, :2], "a_texcoord": rows[:, 2:5]}
        )
        return int(
            self.device.draw(program, geom, textures=dict(textures), depth_test=False, count=False)
        )

    def draw_mesh(
        self,
        program: Any,
        mesh: Mesh,
        uniforms: Mapping[str, Any],
        textures: Mapping[str, Any],
        *,
        cull: str = "back",
        with_thickness: bool = False,
    ) -> int:
        """An indexed mesh with depth test (LESS) and face culling."""
        if mesh.triangle_count == 0:
            return 0
        u = {
            k: (np.asarray(v, dtype=np.float64) if isinstance(v, np.ndarray) else v)
            for k, v in uniforms.items()
        }
        return int(
            self.device.draw(
                program,
                self._mesh_geometry(mesh, with_thickness),
                textures=dict(textures),
                uniforms=u,
                depth_test=True,
                cull=cull,  # type: ignore[arg-type]
                count=False,
            )
        )

    def draw_shadow(self, program: Any, mvp: np.ndarray, strength: float) -> int:
        """The unit square through ``mvp`` (4, 4), blended, depth-tested but not written."""
        if self._shadow_quad is None:
            self._shadow_quad = self.device.geometry("shadow_quad", {"a_position": _UNIT_SQUARE})
        return int(
            self.device.draw(
                program,
                self._shadow_quad,
                uniforms={"u_mvp": np.asarray(mvp, dtype=np.float64), "u_strength": strength},
                depth_test=False,
                depth_write=False,
                blend=True,
                count=False,
            )
        )

    # ------------------------------------------------------------------ readback
    def read_screen(self) -> np.ndarray:
        """The screen as (H, W, 3) uint8 BGR, origin top-left.

        Not recorded in the trace: it stands in for the display (the device app shows the
        frame; a glReadPixels would add a stall the paper's frame rates never paid).
        """
        return self.device.read("screen", components=3, bgr=True, record=False)

    def read_cube(self, cube: Any) -> np.ndarray:
        """All six faces, (6, N, N, 3) uint8 RGB, GL face order, rows t = 0 first."""
        return np.stack([self.device.read_texture(cube, face=f)[..., :3] for f in range(6)])

    def read_texture(self, tex: Any) -> np.ndarray:
        """A 2D texture's texels, rows t = 0 first (GL's bottom row first)."""
        return self.device.read_texture(tex)

    def read_depth(self, target: Offscreen) -> np.ndarray:
        """What sampling the depth texture gives, (H, W) float32, rows t = 0 first.

        A depth texture the device cannot sample (no GL_OES_depth_texture, emulated) reads
        as 0 here, as the shader would see it (solid black).
        """
        tex = target.depth
        if not getattr(tex, "complete", True):
            return np.zeros((tex.size[1], tex.size[0]), dtype=np.float32)
        return self.device.read_texture(tex)
