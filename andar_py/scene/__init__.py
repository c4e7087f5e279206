"""Scenes: meshes (OBJ + primitives), materials, and the YAML scene schema."""

from __future__ import annotations

from .materials import (
    DiffuseMaterial,
    Material,
    MaterialKind,
    ReflectionMaterial,
    RefractionMaterial,
    schlick_f0,
)
from .meshes import Mesh, cube, load_obj, plane, primitive, sphere, thickness_along_normals, torus
from .scene import (
    DepthMode,
    MarkerRef,
    RenderOptions,
    Scene,
    SceneObject,
    SsbbMode,
    ThicknessMode,
    euler_matrix,
)

__all__ = [
    "DepthMode",
    "DiffuseMaterial",
    "MarkerRef",
    "Material",
    "MaterialKind",
    "Mesh",
    "ReflectionMaterial",
    "RefractionMaterial",
    "RenderOptions",
    "Scene",
    "SceneObject",
    "SsbbMode",
    "ThicknessMode",
    "cube",
    "euler_matrix",
    "load_obj",
    "plane",
    "primitive",
    "schlick_f0",
    "sphere",
    "thickness_along_normals",
    "torus",
]
