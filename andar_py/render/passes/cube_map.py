"""Cube-map pass: the camera frame folded around the SSBB into six faces (Ropinski 2004).

The geometry (which image region goes to which face, the face orientation against GL's
cube-map table, projective versus affine texture coordinates, the front-face fan) is
pure numpy in :mod:`andar_py.render.fold`; this pass draws it. All six faces go through
one framebuffer object, each face attached in turn (``DeviceContext.attach_cube_face``),
so a tiler pays one resolve per face and no framebuffer is created per frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..fold import env_from_eye, fold_layout, reflect_env_from_eye
from .base import Pass, PassTarget

if TYPE_CHECKING:
    from ..state import FrameState

__all__ = ["CubeMapPass"]


@dataclass(frozen=True, eq=False, repr=False)
class CubeMapPass(Pass):
    """Builds ``cube[<marker>]`` from the camera frame.

    Also publishes the two direction maps into the cube's frame: ``env_from_eye[<marker>]``
    (refraction) and ``reflect_env[<marker>]`` (reflection); see :mod:`andar_py.render.fold`.
    """

    subject: str  # marker name: one cube map per marker, shared by its objects
    objects: tuple[str, ...] = ()

    kind = "cube_map"
    target = PassTarget.FBO
    shaders = ("cube_map",)

    @property
    def inputs(self) -> tuple[str, ...]:
        return ("camera", f"ssbb[{self.subject}]")

    @property
    def outputs(self) -> tuple[str, ...]:
        return (f"cube[{self.subject}]",)

    def run(self, state: FrameState) -> None:
        gpu = state.gpu
        opts = state.options
        box = state.resources[f"ssbb[{self.subject}]"]
        layout = fold_layout(
            (box.x0, box.y0, box.x1, box.y1),
            state.size,
            scale=opts.ssbb_scale,
            projective=opts.projective,
            front_triangles=opts.front_triangles,
        )
        cube = gpu.cube_map(f"cube[{self.subject}]", opts.cube_face)
        prog = gpu.program("cube_map", state.camera_defines)
        for face in range(6):
            gpu.bind_cube_face(cube, face)
            gpu.draw_triangles(prog, layout.vertices[face], state.resources["camera"])
        state.resources[f"cube[{self.subject}]"] = cube
        state.resources[f"fold[{self.subject}]"] = layout
        state.resources[f"env_from_eye[{self.subject}]"] = env_from_eye(
            state.projection, layout.inner, state.size
        )
        state.resources[f"reflect_env[{self.subject}]"] = reflect_env_from_eye(
            state.projection, layout.inner, state.size
        )
        if state.keep_intermediates:
            state.intermediates[f"cube[{self.subject}]"] = gpu.read_cube(cube)
