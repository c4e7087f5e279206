"""Render passes, one module and one class each (see :mod:`.base` for the protocol)."""

from __future__ import annotations

from .background import BackgroundPass
from .base import Pass, PassTarget
from .cube_map import CubeMapPass
from .diffuse import DiffusePass
from .reflect import ReflectPass
from .refract import RefractPass
from .refract_back import RefractBackPass, RefractDepthPass
from .shadow import ShadowPass
from .ssbb import SsbbPass

__all__ = [
    "BackgroundPass",
    "CubeMapPass",
    "DiffusePass",
    "Pass",
    "PassTarget",
    "ReflectPass",
    "RefractBackPass",
    "RefractDepthPass",
    "RefractPass",
    "ShadowPass",
    "SsbbPass",
]
