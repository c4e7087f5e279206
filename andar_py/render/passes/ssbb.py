"""SSBB pass: each reflective / refractive object's screen-space bounding box (CPU).

Approximate (the paper, after Ropinski et al.): the extent of the object's AABB corners
after the modelview and projection. Exact: the extent of the mesh's triangles. Both come
from :mod:`andar_py.geometry`, which clips against the near plane first, so a box crossing
the near plane gets the extent of its visible part and a box behind the camera gets None;
so does a box wholly beyond the far plane. The approximate box always contains the exact one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ...geometry import Ssbb, ssbb_approximate, ssbb_exact
from ...scene import SceneObject, SsbbMode
from .base import Pass, PassTarget

if TYPE_CHECKING:
    from ..state import FrameState

__all__ = ["SsbbPass", "object_ssbb", "union"]


def object_ssbb(
    obj: SceneObject,
    modelview: np.ndarray,
    projection: np.ndarray,
    size: tuple[int, int],
    mode: SsbbMode,
) -> Ssbb | None:
    """The SSBB of one object, or None when nothing of it is in front of the eye on screen.

    Parameters
    ----------
    modelview : (4, 4) float64
        Object → eye (marker modelview @ object transform), row-major.
    projection : (4, 4) float64
    """
    if _beyond_far_plane(obj, modelview, projection):
        return None
    if mode is SsbbMode.EXACT:
        box = ssbb_exact(obj.mesh.positions, obj.mesh.faces, modelview, projection, size)
    else:
        box = ssbb_approximate(obj.mesh.aabb, modelview, projection, size)
    return box


def _beyond_far_plane(obj: SceneObject, modelview: np.ndarray, projection: np.ndarray) -> bool:
    """True when every corner of the object's AABB is beyond the far plane (clip z > w).

    The SSBB clips only against the near plane; an object wholly past the far plane would
    otherwise keep a box (and passes) although the depth clip removes every fragment.
    """
    with np.errstate(under="ignore"):  # denormal inputs: underflow is harmless here
        mvp = projection @ modelview
        clip = obj.mesh.aabb.corners() @ mvp[:, :3].T + mvp[:, 3]
    return bool(np.all(clip[:, 2] > clip[:, 3]))


def union(boxes: list[Ssbb]) -> Ssbb:
    """The smallest box containing all ``boxes`` (non-empty list)."""
    return Ssbb(
        min(b.x0 for b in boxes),
        min(b.y0 for b in boxes),
        max(b.x1 for b in boxes),
        max(b.y1 for b in boxes),
    )


@dataclass(frozen=True, eq=False, repr=False)
class SsbbPass(Pass):
    """Publishes the SSBB the cube fold of one marker uses (computed while planning).

    ``box`` is the union of the SSBBs of the marker's visible reflective and refractive
    objects; ``per_object`` holds each one's own box.
    """

    subject: str
    box: Ssbb
    per_object: tuple[tuple[str, Ssbb], ...]

    kind = "ssbb"
    target = PassTarget.CPU
    shaders = ()

    @property
    def inputs(self) -> tuple[str, ...]:
        return ("tracking",)

    @property
    def outputs(self) -> tuple[str, ...]:
        return (f"ssbb[{self.subject}]",)

    def run(self, state: FrameState) -> None:
        state.resources[f"ssbb[{self.subject}]"] = self.box
        state.stats.setdefault("ssbb", {})[self.subject] = [
            self.box.x0,
            self.box.y0,
            self.box.x1,
            self.box.y1,
        ]
