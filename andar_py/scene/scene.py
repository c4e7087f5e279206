"""Scenes: virtual objects bound to tracked markers, read from YAML.

A scene file::

    markers:                        # optional; "hiro" (bundled patt.hiro, 80 mm) is always known
      kanji: {pattern: patt.kanji, size_mm: 80}   # pattern path relative to this file
    render:                         # optional; every key has a default
      cube_face: 256                # texels per cube-map face (power of two, 16..2048)
      ssbb: approximate             # approximate (transformed AABB, as the paper) | exact
      ssbb_scale: 1.15              # SSBB growth before the cube fold (>= 1)
      projective: true              # projective (q) texturing of the side trapezoids
      front_triangles: 32           # triangles the image border is cut into (front face)
      depth: auto                   # auto | texture | packed (refraction's back-face depth)
      thickness: blend              # blend (Wyman's d_V / d_N interpolation) | view (d_V only)
      shadows: false                # soft contact shadows under objects on the marker plane
    objects:
      - name: ball
        marker: hiro
        mesh: {primitive: sphere, radius: 30}     # or "teapot.obj", or {obj: teapot.obj}
        transform: {translate: [0, 0, 30], rotate: [0, 0, 45], scale: 1.0}   # mm, degrees
        material: {type: refraction, eta: 1.2, fresnel: true, tint: [0.9, 1.0, 0.95]}

Materials (colours are [r, g, b] in 0..1 or "#rrggbb"):

* ``diffuse``: ``color`` (0.8 grey), ``ambient`` (0.25).
* ``reflection``: ``tint`` (white), ``highlight`` (0.6, the camera light's specular
  spot), ``fresnel`` (false); with ``fresnel: true`` the reflection is mixed over ``base``
  (dark grey) by Schlick's term with ``f0`` (0.8, a polished metal; ~0.04 for a lacquer
  look where ``base`` dominates face-on).
* ``refraction``: ``eta`` (1.2, the paper's), ``tint`` (white), ``highlight`` (0.6),
  ``fresnel`` (false; mixes in the reflection by Schlick's term), ``f0`` (default
  ((eta - 1) / (eta + 1))^2).

Transforms are relative to the marker frame (origin at the marker's centre, x right,
y up, z toward the viewer, mm); ``rotate`` is XYZ Euler angles in degrees applied
x first (R = Rz Ry Rx). Every error names the file and the key path, e.g.
``scene.yaml: objects[1].material.eta: expected a number > 0, got 'glass'``.
"""

from __future__ import annotations

import enum
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from .. import limits
from .._io import as_path, brief, is_file, load_yaml
from ..errors import AndarError, ConfigError, SceneError
from ._reader import Reader, tname
from .constants import (
    CUBE_FACE_PX,
    DEFAULT_ETA,
    DEFAULT_MARKER,
    FRONT_TRIANGLES,
    SSBB_SCALE,
)
from .materials import (
    DiffuseMaterial,
    Material,
    MaterialKind,
    ReflectionMaterial,
    RefractionMaterial,
)
from .meshes import PRIMITIVE_NAMES, Mesh, load_obj, primitive, primitive_parameters

__all__ = [
    "DepthMode",
    "MarkerRef",
    "RenderOptions",
    "Scene",
    "SceneObject",
    "SsbbMode",
    "ThicknessMode",
    "euler_matrix",
]


class SsbbMode(enum.Enum):
    """How the screen-space bounding box is found."""

    APPROXIMATE = "approximate"  # the projected AABB corners (the paper)
    EXACT = "exact"  # the projected, near-clipped triangles


class DepthMode(enum.Enum):
    """Where refraction keeps the back faces' depth."""

    AUTO = "auto"  # a depth texture where the profile has GL_OES_depth_texture, else packed
    TEXTURE = "texture"  # always a depth texture (black on Tegra 2, as in the paper)
    PACKED = "packed"  # linear depth packed into RGBA8 in the shader


class ThicknessMode(enum.Enum):
    """How the refracted ray's travel through the object is estimated (Wyman 2005)."""

    VIEW = "view"  # d_V: back depth minus front depth at the pixel (the paper's choice)
    BLEND = "blend"  # d_V and the per-vertex d_N mixed by theta_t / theta_i


@dataclass(frozen=True)
class RenderOptions:
    """Per-scene render options (see the module docstring for the YAML keys)."""

    cube_face: int = CUBE_FACE_PX  # texels
    ssbb: SsbbMode = SsbbMode.APPROXIMATE
    ssbb_scale: float = SSBB_SCALE
    projective: bool = True
    front_triangles: int = FRONT_TRIANGLES
    depth: DepthMode = DepthMode.AUTO
    # Wyman's d_V/d_N blend by default: against the analytic sphere trace it halves the exit
    # direction error of d_V alone (2.8 vs 6.2 degrees) for ~0.5 ms on the Xoom and no
    # frame time on the CPU-bound Droid and Harmony (`andar bench tradeoffs`).
    thickness: ThicknessMode = ThicknessMode.BLEND
    shadows: bool = False


@dataclass(frozen=True)
class MarkerRef:
    """A marker a scene may bind objects to: its pattern file and printed size (mm)."""

    name: str
    pattern: Path
    size_mm: float = limits.DEFAULT_MARKER_SIZE_MM


@dataclass(frozen=True, eq=False)
class SceneObject:
    """One virtual object.

    Attributes
    ----------
    transform : (4, 4) float64
        Object frame → marker frame, mm (row-major).
    """

    name: str
    marker: str
    mesh: Mesh
    material: Material
    transform: np.ndarray

    @property
    def kind(self) -> MaterialKind:
        return self.material.kind


def euler_matrix(degrees_xyz: tuple[float, float, float]) -> np.ndarray:
    """R = Rz @ Ry @ Rx for XYZ Euler angles in degrees; (3, 3) float64.

    Raises ConfigError unless ``degrees_xyz`` is three finite numbers.
    """
    try:
        angles = [float(a) for a in degrees_xyz]
        if len(angles) != 3 or any(isinstance(a, str | bytes | bool) for a in degrees_xyz):
            raise ValueError(degrees_xyz)
    except (TypeError, ValueError, OverflowError):
        angles = [math.nan]
    if len(angles) != 3 or not all(math.isfinite(a) for a in angles):
        raise ConfigError(
            f"degrees_xyz must be three finite numbers, got {brief(degrees_xyz)}",
            key="degrees_xyz",
            value=degrees_xyz,
        )
    ax, ay, az = (math.radians(a) for a in angles)
    cx, sx, cy, sy, cz, sz = (
        math.cos(ax),
        math.sin(ax),
        math.cos(ay),
        math.sin(ay),
        math.cos(az),
        math.sin(az),
    )
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


# ------------------------------------------------------------------ schema


def _multiple_of_4(r: Reader, n: int) -> int:
    if n % 4:
        r.fail(
            f"expected a multiple of 4 (a sector per face edge), got {n!r}", "front_triangles", n
        )
    return n


def _read_options(r: Reader) -> RenderOptions:
    face = r.integer("cube_face", CUBE_FACE_PX, 16, 2048)
    if face & (face - 1):
        r.fail(f"expected a power of two, got {face!r}", "cube_face", face)
    opts = RenderOptions(
        cube_face=face,
        ssbb=r.choice("ssbb", SsbbMode, SsbbMode.APPROXIMATE),
        ssbb_scale=r.number("ssbb_scale", SSBB_SCALE, lo=1.0),
        projective=r.boolean("projective", True),
        front_triangles=_multiple_of_4(r, r.integer("front_triangles", FRONT_TRIANGLES, 4, 256)),
        depth=r.choice("depth", DepthMode, DepthMode.AUTO),
        thickness=r.choice("thickness", ThicknessMode, RenderOptions.thickness),
        shadows=r.boolean("shadows", False),
    )
    r.done()
    return opts


#: Material type names of andar_py 0.1, now the effect names (one name per concept).
_RENAMED_TYPES = {"reflective": MaterialKind.REFLECTION, "refractive": MaterialKind.REFRACTION}


def _read_material(r: Reader) -> Material:
    old = r.get("type")
    if isinstance(old, str) and old in _RENAMED_TYPES:
        new = _RENAMED_TYPES[old].value
        r.fail(f"material type {old!r} is now called {new!r}: write 'type: {new}'", "type", old)
    kind = r.choice("type", MaterialKind, MaterialKind.DIFFUSE)
    if not r.has("type"):
        kinds = " | ".join(m.value for m in MaterialKind)
        r.fail(f"missing required key 'type' ({kinds})", "type")
    mat: Material
    if kind is MaterialKind.DIFFUSE:
        mat = DiffuseMaterial(
            color=r.color("color", DiffuseMaterial.color),
            ambient=r.number("ambient", DiffuseMaterial.ambient, lo=0.0),
        )
    elif kind is MaterialKind.REFLECTION:
        mat = ReflectionMaterial(
            tint=r.color("tint", ReflectionMaterial.tint),
            fresnel=r.boolean("fresnel", False),
            f0=r.number("f0", ReflectionMaterial.f0, lo=0.0),
            base=r.color("base", ReflectionMaterial.base),
            highlight=r.number("highlight", ReflectionMaterial.highlight, lo=0.0),
        )
    else:
        f0 = r.get("f0")
        mat = RefractionMaterial(
            eta=r.number("eta", DEFAULT_ETA, lo=0.0, lo_open=True),
            tint=r.color("tint", RefractionMaterial.tint),
            fresnel=r.boolean("fresnel", False),
            f0=None if f0 is None else r.number("f0", 0.0, lo=0.0),
            highlight=r.number("highlight", RefractionMaterial.highlight, lo=0.0),
        )
    r.done()
    return mat


#: Cache key of a primitive: its kind and parameters.
_PrimitiveKey = tuple[str, tuple[tuple[str, float], ...]]


def _read_primitive(r: Reader, shared: dict[_PrimitiveKey, Mesh]) -> Mesh:
    kind = r.string("primitive")
    if kind not in PRIMITIVE_NAMES:
        r.fail(
            f"unknown primitive {brief(kind)} (known: {list(PRIMITIVE_NAMES)})", "primitive", kind
        )
    params: dict[str, Any] = {}
    for name in primitive_parameters(kind):
        if r.has(name):
            if name in ("segments", "rings", "sides"):
                params[name] = r.integer(name, 0, 3 if name != "rings" else 2, 1024)
            else:
                params[name] = r.number(name, 0.0, lo=0.0)
    r.done()
    # Identical primitives in one scene are one Mesh: built once, one d_N, one vertex buffer.
    key = (kind, tuple(sorted(params.items())))
    mesh = shared.get(key)
    if mesh is None:
        mesh = shared[key] = primitive(kind, **params)
    return mesh


def _read_mesh(
    spec: Any, parent: Reader, base_dir: Path, shared: dict[_PrimitiveKey, Mesh]
) -> Mesh:
    if isinstance(spec, str):
        spec = {"obj": spec}
    r = parent.child_reader(spec, "mesh")
    if r.has("obj") == r.has("primitive"):
        r.fail("expected exactly one of 'primitive' or 'obj'")
    try:
        if r.has("primitive"):
            return _read_primitive(r, shared)
        rel = r.string("obj")
        path = (base_dir / rel) if not os.path.isabs(rel) else Path(rel)
        if not is_file(path):
            r.fail(f"OBJ file {str(path)!r} not found", "obj", rel)
        r.done()
        return load_obj(path)
    except SceneError:
        raise
    except AndarError as exc:  # FormatError from the OBJ, ConfigError from a primitive
        raise r.error(str(exc), value=exc.value) from exc


#: Triangle cap per material, with the name of its limit (andar_py.limits).
_TRIANGLE_LIMITS = {
    MaterialKind.DIFFUSE: "MAX_DIFFUSE_TRIANGLES",
    MaterialKind.REFLECTION: "MAX_REFLECTION_TRIANGLES",
    MaterialKind.REFRACTION: "MAX_REFRACTION_TRIANGLES",
}


def _check_mesh_size(r: Reader, mesh: Mesh, kind: MaterialKind) -> None:
    name = _TRIANGLE_LIMITS[kind]
    cap = getattr(limits, name)
    if mesh.triangle_count > cap:
        r.fail(
            f"{mesh.triangle_count} triangles: a {kind.value} mesh may have at most {cap} "
            f"(andar_py.limits.{name}); decimate it or use fewer segments",
            "mesh",
            mesh.triangle_count,
        )


def _bounded(
    r: Reader, k: str, values: tuple[float, ...], hi: float, limit: str, unit: str
) -> None:
    for v in values:
        if abs(v) > hi:
            r.fail(
                f"expected |value| <= {hi:g} {unit} (andar_py.limits.{limit}), got {brief(v)}",
                k,
                list(values),
            )


def _read_transform(r: Reader, mesh: Mesh) -> np.ndarray:
    """The (4, 4) object → marker matrix, every part inside the documented physical ranges."""
    t = r.vector("translate", (0.0, 0.0, 0.0))
    rot = r.vector("rotate", (0.0, 0.0, 0.0))
    s = r.vector("scale", (1.0, 1.0, 1.0))
    _bounded(r, "translate", t, limits.MAX_TRANSLATION_MM, "MAX_TRANSLATION_MM", "mm")
    _bounded(r, "rotate", rot, limits.MAX_ROTATION_DEG, "MAX_ROTATION_DEG", "degrees")
    if any(abs(x) < 1e-9 for x in s):
        r.fail(f"scale must not be zero, got {brief(list(s))}", "scale", list(s))
    if any(not limits.MIN_SCALE <= abs(x) <= limits.MAX_SCALE for x in s):
        r.fail(
            f"expected |scale| in [{limits.MIN_SCALE:g}, {limits.MAX_SCALE:g}] per axis "
            f"(andar_py.limits.MIN_SCALE, MAX_SCALE), got {brief(list(s))}",
            "scale",
            list(s),
        )
    r.done()
    m = np.eye(4)
    m[:3, :3] = euler_matrix((rot[0], rot[1], rot[2])) @ np.diag(s)
    m[:3, 3] = t
    # The placed mesh must stay where float32 vertex buffers are meaningful (1 mm steps).
    reach = float(np.abs(mesh.aabb.corners() @ m[:3, :3].T + m[:3, 3]).max())
    if reach > limits.MAX_COORDINATE:
        r.fail(
            f"places the mesh {reach:.3g} mm from the marker, beyond "
            f"{limits.MAX_COORDINATE:g} mm (andar_py.limits.MAX_COORDINATE)",
            value=reach,
        )
    return m


def _default_markers() -> dict[str, MarkerRef]:
    from ..data import data_path

    return {
        DEFAULT_MARKER: MarkerRef(
            DEFAULT_MARKER, data_path("patt.hiro"), limits.DEFAULT_MARKER_SIZE_MM
        )
    }


def _read_markers(mr: Reader, base: Path) -> dict[str, MarkerRef]:
    """The ``markers:`` mapping, on top of the default Hiro marker."""
    markers = _default_markers()
    for name in mr.data:
        mr.used.add(name)
        r = mr.child_reader(mr.data[name], str(name))
        pat = r.string("pattern")
        ppath = base / pat if not os.path.isabs(pat) else Path(pat)
        if not is_file(ppath):
            from ..data import data_path

            bundled = data_path(pat)
            if not is_file(bundled):
                r.fail(f"pattern file {str(ppath)!r} not found", "pattern", pat)
            ppath = bundled
        size = r.number(
            "size_mm",
            limits.DEFAULT_MARKER_SIZE_MM,
            lo=limits.MIN_MARKER_SIZE_MM,
            hi=limits.MAX_MARKER_SIZE_MM,
            limit="MAX_MARKER_SIZE_MM",
        )
        r.done()
        markers[str(name)] = MarkerRef(str(name), ppath, size)
    return markers


def _read_object(
    r: Reader,
    i: int,
    markers: Mapping[str, MarkerRef],
    base: Path,
    shared: dict[_PrimitiveKey, Mesh],
) -> SceneObject:
    """Object ``i`` of ``objects:`` (its name's uniqueness is the caller's check)."""
    name = r.string("name", f"object{i}")
    marker = r.string("marker", DEFAULT_MARKER)
    if marker not in markers:
        r.fail(f"unknown marker {brief(marker)} (known: {sorted(markers)})", "marker", marker)
    if not r.has("mesh"):
        r.fail("missing required key 'mesh'", "mesh")
    mesh = _read_mesh(r.get("mesh"), r, base, shared)
    if not r.has("material"):
        r.fail("missing required key 'material'", "material")
    material = _read_material(r.child("material"))
    _check_mesh_size(r, mesh, material.kind)
    transform = _read_transform(r.child("transform"), mesh)
    r.done()
    return SceneObject(name, marker, mesh, material, transform)


# ------------------------------------------------------------------------- Scene


@dataclass(frozen=True, eq=False)
class Scene:
    """A set of objects bound to markers, plus render options.

    Build with :meth:`load` (YAML file) or :meth:`from_dict`.
    """

    objects: tuple[SceneObject, ...] = ()
    markers: Mapping[str, MarkerRef] = field(default_factory=_default_markers)
    options: RenderOptions = field(default_factory=RenderOptions)
    source: str = "<dict>"

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Scene:
        """Read a scene YAML file; OBJ and pattern paths are relative to its folder.

        Raises
        ------
        SceneError
            Missing file, bad YAML, unknown key, wrong type, a value outside its documented
            range (:mod:`andar_py.limits`), missing OBJ/pattern file, unknown marker; the
            message names the file and the key path, and the error's ``path``, ``key`` and
            ``value`` fields carry the same.
        ConfigError
            ``path`` is not a path.
        """
        p = as_path(path, what="scene file", key="path")
        data = load_yaml(p, what="scene file", error=SceneError)
        return cls._build(data if data is not None else {}, str(p), p.parent, str(p))

    @classmethod
    def from_dict(
        cls,
        d: Mapping[str, Any],
        *,
        source: str = "<dict>",
        base_dir: str | os.PathLike[str] | None = None,
    ) -> Scene:
        """Build a scene from the YAML structure (see the module docstring).

        ``{"objects": []}`` (or ``{}``) is a valid, empty scene. ``source`` starts every error
        message; OBJ and pattern paths are relative to ``base_dir`` (default: the working
        folder).

        Raises
        ------
        SceneError
            As :meth:`load` (with no ``path`` field: the scene is not a file).
        ConfigError
            ``source`` is not a string or ``base_dir`` not a path.
        """
        if not isinstance(source, str):
            raise ConfigError(f"source must be a string, got {tname(source)}", key="source")
        if base_dir is not None and not isinstance(base_dir, (str, os.PathLike)):
            raise ConfigError(
                f"base_dir must be a folder path, got {tname(base_dir)}", key="base_dir"
            )
        return cls._build(d, source, Path(base_dir) if base_dir is not None else Path.cwd(), None)

    @classmethod
    def _build(cls, d: Any, source: str, base: Path, file: str | None) -> Scene:
        top = Reader(d, "", source, file)
        markers = _read_markers(top.child("markers"), base)
        options = _read_options(top.child("render"))
        raw_objects = top.get("objects", [])
        if raw_objects is None:
            raw_objects = []
        if not isinstance(raw_objects, list):
            top.fail(
                f"expected a list, got {tname(raw_objects)} {brief(raw_objects)}",
                "objects",
                raw_objects,
            )
        objects: list[SceneObject] = []
        names: set[str] = set()
        shared: dict[_PrimitiveKey, Mesh] = {}
        for i, raw in enumerate(raw_objects):
            obj = _read_object(top.child_reader(raw, f"objects[{i}]"), i, markers, base, shared)
            if obj.name in names:
                raise top.error(
                    f"duplicate object name {brief(obj.name)}", f"objects[{i}].name", obj.name
                )
            names.add(obj.name)
            objects.append(obj)
        top.done()
        return cls(tuple(objects), markers, options, source)

    def with_options(self, **changes: Any) -> Scene:
        """A copy with some render options replaced (e.g. ``depth=DepthMode.PACKED``).

        Enum options take the member or its YAML string (``depth="packed"``).

        Raises
        ------
        SceneError
            An unknown option or a value the scene file would not accept for it.
        """
        known = {f.name for f in fields(RenderOptions)}
        bad = sorted(set(changes) - known)
        if bad:
            raise SceneError(
                f"{self.source}: render.{bad[0]}: unknown render option",
                key=f"render.{bad[0]}",
                value=changes[bad[0]],
            )
        # Checked as the YAML ``render:`` mapping is, so a wrong value is a SceneError naming
        # the option, not a silently ignored string or a KeyError at render time.
        merged = {**{f: getattr(self.options, f) for f in known}, **changes}
        raw = {k: v.value if isinstance(v, enum.Enum) else v for k, v in merged.items()}
        opts = _read_options(Reader(raw, "render", self.source))
        return Scene(self.objects, self.markers, opts, self.source)

    @property
    def marker_names(self) -> tuple[str, ...]:
        """Markers that have at least one object, in first-use order."""
        return tuple(dict.fromkeys(o.marker for o in self.objects))
