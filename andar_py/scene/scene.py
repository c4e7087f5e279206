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
from typing import Any, NoReturn

import numpy as np

from .._io import is_file, load_yaml
from ..errors import AndarError, SceneError
from .constants import (
    CUBE_FACE_PX,
    DEFAULT_ETA,
    DEFAULT_MARKER,
    DEFAULT_MARKER_SIZE_MM,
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
    size_mm: float = DEFAULT_MARKER_SIZE_MM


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
    """R = Rz @ Ry @ Rx for XYZ Euler angles in degrees; (3, 3) float64."""
    ax, ay, az = (math.radians(a) for a in degrees_xyz)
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


# ------------------------------------------------------------------ schema reader


class _Reader:
    """Typed access to a mapping that reports errors by key path and rejects unknown keys."""

    def __init__(self, data: Any, path: str, source: str) -> None:
        self.path = path
        self.source = source
        if not isinstance(data, Mapping):
            self.fail(f"expected a mapping, got {_tname(data)} {data!r}")
        self.data = data
        self.used: set[str] = set()

    def key(self, k: str) -> str:
        return f"{self.path}.{k}" if self.path else k

    def fail(self, msg: str, key: str | None = None) -> NoReturn:
        where = self.key(key) if key is not None else (self.path or "<top>")
        raise SceneError(f"{self.source}: {where}: {msg}")

    def get(self, k: str, default: Any = None) -> Any:
        self.used.add(k)
        return self.data.get(k, default)

    def has(self, k: str) -> bool:
        return k in self.data

    def number(self, k: str, default: float, *, lo: float | None = None, lo_open=False) -> float:
        v = self.get(k, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self.fail(f"expected a finite number, got {_tname(v)} {v!r}", k)
        if lo is not None and (v < lo or (lo_open and v == lo)):
            self.fail(f"expected a number {'>' if lo_open else '>='} {lo}, got {v!r}", k)
        return float(v)

    def integer(self, k: str, default: int, lo: int, hi: int) -> int:
        v = self.get(k, default)
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(f"expected an integer, got {_tname(v)} {v!r}", k)
        if not lo <= v <= hi:
            self.fail(f"expected an integer in [{lo}, {hi}], got {v!r}", k)
        return int(v)

    def boolean(self, k: str, default: bool) -> bool:
        v = self.get(k, default)
        if not isinstance(v, bool):
            self.fail(f"expected true or false, got {_tname(v)} {v!r}", k)
        return bool(v)

    def string(self, k: str, default: str | None = None) -> str:
        v = self.get(k, default)
        if not isinstance(v, str) or not v:
            self.fail(f"expected a non-empty string, got {_tname(v)} {v!r}", k)
        return str(v)

    def choice(self, k: str, enum_type: type[enum.Enum], default: enum.Enum) -> Any:
        v = self.get(k, default.value)
        for member in enum_type:
            if member.value == v:
                return member
        self.fail(f"expected one of {[m.value for m in enum_type]}, got {v!r}", k)

    def vector(self, k: str, default: tuple[float, ...], n: int = 3) -> tuple[float, ...]:
        v = self.get(k, default)
        if isinstance(v, (int, float)) and not isinstance(v, bool) and n == 3 and k == "scale":
            v = [v, v, v]
        if (
            not isinstance(v, (list, tuple))
            or len(v) != n
            or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)
            or not all(math.isfinite(x) for x in v)
        ):
            self.fail(f"expected a list of {n} finite numbers, got {v!r}", k)
        return tuple(float(x) for x in v)

    def color(self, k: str, default: tuple[float, float, float]) -> tuple[float, float, float]:
        v = self.get(k, default)
        if isinstance(v, str) and len(v) == 7 and v.startswith("#"):
            try:
                return tuple(int(v[i : i + 2], 16) / 255.0 for i in (1, 3, 5))  # type: ignore[return-value]
            except ValueError:
                pass
        if (
            isinstance(v, (list, tuple))
            and len(v) == 3
            and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)
            and all(0.0 <= x <= 1.0 for x in v)
        ):
            return (float(v[0]), float(v[1]), float(v[2]))
        self.fail(f"expected [r, g, b] in 0..1 or '#rrggbb', got {v!r}", k)

    def child(self, k: str) -> _Reader:
        return _Reader(self.get(k, {}), self.key(k), self.source)

    def done(self) -> None:
        extra = sorted(set(map(str, self.data)) - self.used)
        if extra:
            self.fail(f"unknown key {extra[0]!r} (known: {sorted(self.used)})", extra[0])


def _tname(v: Any) -> str:
    return type(v).__name__


def _multiple_of_4(r: _Reader, n: int) -> int:
    if n % 4:
        r.fail(f"expected a multiple of 4 (a sector per face edge), got {n!r}", "front_triangles")
    return n


def _read_options(r: _Reader) -> RenderOptions:
    face = r.integer("cube_face", CUBE_FACE_PX, 16, 2048)
    if face & (face - 1):
        r.fail(f"expected a power of two, got {face!r}", "cube_face")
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


def _read_material(r: _Reader) -> Material:
    old = r.get("type")
    if isinstance(old, str) and old in _RENAMED_TYPES:
        new = _RENAMED_TYPES[old].value
        r.fail(f"material type {old!r} is now called {new!r}: write 'type: {new}'", "type")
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


def _read_mesh(spec: Any, key: str, source: str, base_dir: Path) -> Mesh:
    if isinstance(spec, str):
        spec = {"obj": spec}
    r = _Reader(spec, key, source)
    if r.has("obj") == r.has("primitive"):
        r.fail("expected exactly one of 'primitive' or 'obj'")
    try:
        if r.has("obj"):
            rel = r.string("obj")
            path = (base_dir / rel) if not os.path.isabs(rel) else Path(rel)
            if not is_file(path):
                r.fail(f"OBJ file {str(path)!r} not found", "obj")
            r.done()
            return load_obj(path)
        kind = r.string("primitive")
        if kind not in PRIMITIVE_NAMES:
            r.fail(f"unknown primitive {kind!r} (known: {list(PRIMITIVE_NAMES)})", "primitive")
        params: dict[str, Any] = {}
        for name in primitive_parameters(kind):
            if r.has(name):
                if name in ("segments", "rings", "sides"):
                    params[name] = r.integer(name, 0, 3 if name != "rings" else 2, 1024)
                else:
                    params[name] = r.number(name, 0.0, lo=0.0)
        r.done()
        return primitive(kind, **params)
    except SceneError:
        raise
    except AndarError as exc:  # FormatError from the OBJ, ConfigError from a primitive
        raise SceneError(f"{source}: {key}: {exc}") from exc


def _read_transform(r: _Reader) -> np.ndarray:
    t = r.vector("translate", (0.0, 0.0, 0.0))
    rot = r.vector("rotate", (0.0, 0.0, 0.0))
    s = r.vector("scale", (1.0, 1.0, 1.0))
    if any(abs(x) < 1e-9 for x in s):
        r.fail(f"scale must not be zero, got {list(s)!r}", "scale")
    r.done()
    m = np.eye(4)
    m[:3, :3] = euler_matrix((rot[0], rot[1], rot[2])) @ np.diag(s)
    m[:3, 3] = t
    return m


def _default_markers() -> dict[str, MarkerRef]:
    from ..data import data_path

    return {
        DEFAULT_MARKER: MarkerRef(DEFAULT_MARKER, data_path("patt.hiro"), DEFAULT_MARKER_SIZE_MM)
    }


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
            Missing file, bad YAML, unknown key, wrong type, missing OBJ/pattern file,
            unknown marker; the message names the file and the key path.
        """
        p = Path(path)
        data = load_yaml(p, what="scene file", error=SceneError)
        return cls.from_dict(data if data is not None else {}, source=str(p), base_dir=p.parent)

    @classmethod
    def from_dict(
        cls,
        d: Mapping[str, Any],
        *,
        source: str = "<dict>",
        base_dir: str | os.PathLike[str] | None = None,
    ) -> Scene:
        """Build a scene from the YAML structure (see the module docstring).

        ``{"objects": []}`` (or ``{}``) is a valid, empty scene.
        """
        base = Path(base_dir) if base_dir is not None else Path.cwd()
        top = _Reader(d, "", source)
        markers = _default_markers()
        mr = top.child("markers")
        for name in mr.data:
            mr.used.add(name)
            r = _Reader(mr.data[name], mr.key(str(name)), source)
            pat = r.string("pattern")
            ppath = base / pat if not os.path.isabs(pat) else Path(pat)
            if not is_file(ppath):
                from ..data import data_path

                bundled = data_path(pat)
                if not is_file(bundled):
                    r.fail(f"pattern file {str(ppath)!r} not found", "pattern")
                ppath = bundled
            size = r.number("size_mm", DEFAULT_MARKER_SIZE_MM, lo=0.0, lo_open=True)
            r.done()
            markers[str(name)] = MarkerRef(str(name), ppath, size)
        options = _read_options(top.child("render"))
        raw_objects = top.get("objects", [])
        if raw_objects is None:
            raw_objects = []
        if not isinstance(raw_objects, list):
            top.fail(f"expected a list, got {_tname(raw_objects)} {raw_objects!r}", "objects")
        objects = []
        names: set[str] = set()
        for i, raw in enumerate(raw_objects):
            key = f"objects[{i}]"
            r = _Reader(raw, key, source)
            name = r.string("name", f"object{i}")
            if name in names:
                r.fail(f"duplicate object name {name!r}", "name")
            names.add(name)
            marker = r.string("marker", DEFAULT_MARKER)
            if marker not in markers:
                r.fail(f"unknown marker {marker!r} (known: {sorted(markers)})", "marker")
            if not r.has("mesh"):
                r.fail("missing required key 'mesh'", "mesh")
            mesh = _read_mesh(r.get("mesh"), r.key("mesh"), source, base)
            if not r.has("material"):
                r.fail("missing required key 'material'", "material")
            material = _read_material(r.child("material"))
            transform = _read_transform(r.child("transform"))
            r.done()
            objects.append(SceneObject(name, marker, mesh, material, transform))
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
            raise SceneError(f"{self.source}: render.{bad[0]}: unknown render option")
        # Checked as the YAML ``render:`` mapping is, so a wrong value is a SceneError naming
        # the option, not a silently ignored string or a KeyError at render time.
        merged = {**{f: getattr(self.options, f) for f in known}, **changes}
        raw = {k: v.value if isinstance(v, enum.Enum) else v for k, v in merged.items()}
        opts = _read_options(_Reader(raw, "render", self.source))
        return Scene(self.objects, self.markers, opts, self.source)

    @property
    def marker_names(self) -> tuple[str, ...]:
        """Markers that have at least one object, in first-use order."""
        return tuple(dict.fromkeys(o.marker for o in self.objects))
