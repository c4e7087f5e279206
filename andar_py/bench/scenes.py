"""The bench scenes: what ``andar bench devices``, the calibration and the benchmarks render.

The bench effects are ``background`` (the camera frame alone) plus one per material kind the
planner knows (:data:`andar_py.render.plan.PASSES_FOR_MATERIAL`), so a new material effect
appears here, in ``andar bench devices`` and in the calibration checks without an edit.

A bench scene is the README's quick-start scene: one 30 mm sphere (the primitive's default
tessellation) resting on the bundled Hiro marker, with the effect's material and the library's
default render options. Contact shadows are off by default, as in the library
(``RenderOptions.shadows``) and in the paper's application, which drew none; ``shadows=True``
gives the same frame with them. The camera frame is the bundled Hiro frame with its
ground-truth pose, so no tracking error enters a render.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from typing import Any

from .._io import brief
from ..errors import ConfigError
from ..render import PASSES_FOR_MATERIAL
from ..scene import Scene

__all__ = [
    "BACKGROUND",
    "EFFECTS",
    "SPHERE_RADIUS_MM",
    "bench_frame",
    "bench_scene",
    "check_effect",
]

#: The effect with no object: the camera frame drawn to the screen.
BACKGROUND = "background"
#: Every bench effect: the background, then the planner's material kinds in table order.
EFFECTS: tuple[str, ...] = (BACKGROUND, *(kind.value for kind in PASSES_FOR_MATERIAL))

#: The bench object: the quick start's sphere (mm), resting on the marker plane.
SPHERE_RADIUS_MM = 30.0  # mm
_SPHERE: Mapping[str, Any] = {"primitive": "sphere", "radius": SPHERE_RADIUS_MM}


def check_effect(effect: Any) -> str:
    """``effect`` if it is one of :data:`EFFECTS`.

    Raises
    ------
    ConfigError
        ``effect`` is not one of :data:`EFFECTS` (key ``effect``).
    """
    if effect not in EFFECTS:
        raise ConfigError(
            f"effect must be one of {list(EFFECTS)}, got {brief(effect)}",
            key="effect",
            value=effect,
        )
    return str(effect)


def bench_scene(effect: str, *, shadows: bool = False) -> Scene:
    """The bench scene of ``effect``: one sphere on ``hiro`` with that material, or none.

    Parameters
    ----------
    effect : str
        One of :data:`EFFECTS`; the object (if any) is named after it.
    shadows : bool
        Draw a contact shadow under the sphere (``render: {shadows: true}``).

    Raises
    ------
    ConfigError
        ``effect`` is not one of :data:`EFFECTS`.
    """
    check_effect(effect)
    objects = []
    if effect != BACKGROUND:
        objects.append(
            {
                "name": effect,
                "mesh": dict(_SPHERE),
                "transform": {"translate": [0.0, 0.0, SPHERE_RADIUS_MM]},
                "material": {"type": effect},
            }
        )
    return Scene.from_dict(
        {"render": {"shadows": bool(shadows)}, "objects": objects},
        source=f"<bench:{effect}{'+shadows' if shadows else ''}>",
    )


@lru_cache(maxsize=1)
def bench_frame() -> tuple[Any, Any]:
    """The bundled Hiro frame and its ground-truth tracking (no tracking error enters).

    Returns
    -------
    image : (480, 640, 3) uint8
        BGR (:func:`andar_py.bench.synth.default_frame`).
    tracking : TrackingResult
        The frame's ground-truth pose of ``hiro``, with the frame's camera.
    """
    from ..geometry import modelview_from_pose
    from ..tracking import MarkerPose, TrackingResult
    from .synth import default_camera, default_frame

    synth = default_frame()
    cam = default_camera()
    mv = modelview_from_pose(synth.rotation, synth.translation)
    pose = MarkerPose("hiro", 1.0, synth.corners, synth.rotation, synth.translation, mv, 0.0)
    h, w = synth.image.shape[:2]
    return synth.image, TrackingResult((pose,), w, h, 0.0, cam)
