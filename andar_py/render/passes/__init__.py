"""Render passes, one module and one class each (see :mod:`.base` for the protocol)."""

from __future__ import annotations

from .background import BackgroundPass
from .base import Pass, PassTarget
from .cube_map import CubeMapPass
from .diffuse import DiffusePass
from .reflection import ReflectionPass
from .refraction import RefractionPass
from .refraction_back import RefractionBackPass, RefractionDepthPass
from .shadow import ShadowPass
from .ssbb import SsbbPass

__all__ = [
    "BackgroundPass",
    "CubeMapPass",
    "DiffusePass",
    "Pass",
    "PassTarget",
    "ReflectionPass",
    "RefractionBackPass",
    "RefractionDepthPass",
    "RefractionPass",
    "ShadowPass",
    "SsbbPass",
]
