"""The scenes ``andar demo`` renders, built in code (no data files to go missing).

All sit on the bundled Hiro marker (80 mm): objects rest on the marker plane (z up).
"""

from __future__ import annotations

from typing import Any

from .._io import brief
from ..errors import SceneError
from .scene import Scene

__all__ = ["BUNDLED_SCENES", "bundled_scene"]

_RENDER = {"cube_face": 256, "front_triangles": 32, "shadows": True}

#: Scene dictionaries by name (see :meth:`Scene.from_dict`).
BUNDLED_SCENES: dict[str, dict[str, Any]] = {
    "reflective_sphere": {
        "render": _RENDER,
        "objects": [
            {
                "name": "chrome_ball",
                "marker": "hiro",
                "mesh": {"primitive": "sphere", "radius": 30, "segments": 64, "rings": 32},
                "transform": {"translate": [0, 0, 30]},
                "material": {"type": "reflection", "tint": [0.95, 0.95, 0.97]},
            }
        ],
    },
    "refractive_sphere": {
        "render": _RENDER,
        "objects": [
            {
                "name": "glass_ball",
                "marker": "hiro",
                "mesh": {"primitive": "sphere", "radius": 30, "segments": 64, "rings": 32},
                "transform": {"translate": [0, 0, 30]},
                "material": {
                    "type": "refraction",
                    "eta": 1.2,
                    "fresnel": True,
                    "tint": [0.93, 0.98, 1.0],
                },
            }
        ],
    },
    "mixed": {
        "render": _RENDER,
        "objects": [
            {
                "name": "chrome_ball",
                "mesh": {"primitive": "sphere", "radius": 17, "segments": 48, "rings": 24},
                "transform": {"translate": [-21, 19, 17]},
                "material": {"type": "reflection", "tint": [0.95, 0.95, 0.97]},
            },
            {
                "name": "glass_ball",
                "mesh": {"primitive": "sphere", "radius": 17, "segments": 48, "rings": 24},
                "transform": {"translate": [21, 19, 17]},
                "material": {"type": "refraction", "eta": 1.2, "fresnel": True},
            },
            {
                "name": "red_cube",
                "mesh": {"primitive": "cube", "size": 24},
                "transform": {"translate": [0, -20, 12], "rotate": [0, 0, 30]},
                "material": {"type": "diffuse", "color": [0.85, 0.28, 0.18]},
            },
        ],
    },
}


def bundled_scene(name: str) -> Scene:
    """One of :data:`BUNDLED_SCENES` as a Scene."""
    d = BUNDLED_SCENES.get(name) if isinstance(name, str) else None
    if d is None:
        raise SceneError(
            f"unknown bundled scene {brief(name)} (known: {sorted(BUNDLED_SCENES)})",
            key="name",
            value=name,
        )
    return Scene.from_dict(d, source=f"<bundled:{name}>")
