"""Triangle meshes: a Wavefront OBJ loader and the primitives sphere, cube, torus and plane.

Meshes live in their own object frame, in millimetres, with the marker's axis convention
(x right, y up, z out of the marker toward the viewer) so that an identity transform puts
a mesh's origin at the marker's centre. Triangles wind counter-clockwise seen from outside.
"""

from __future__ import annotations

import contextlib
import math
import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from .._io import as_path, brief, read_limited
from ..errors import ConfigError, FormatError
from .constants import MAX_COORDINATE, MAX_OBJ_BYTES, MAX_OBJ_FACES, MAX_OBJ_VERTICES
from .thickness import thickness_along_normals

__all__ = [
    "Mesh",
    "cube",
    "load_obj",
    "plane",
    "primitive",
    "sphere",
    "thickness_along_normals",
    "torus",
]

_ZERO_AREA2 = 1e-24  # mm^4: squared doubled-area below which a triangle adds no normal


@dataclass(frozen=True, eq=False)
class Mesh:
    """An indexed triangle mesh.

    Attributes
    ----------
    positions : (N, 3) float32
        Vertex positions, mm, object frame.
    normals : (N, 3) float32
        Vertex normals (unit length, or zero where the geometry defines none, e.g. a
        vertex used only by degenerate triangles; shaders treat zero as "face the eye").
    faces : (M, 3) int32
        Vertex indices of each triangle, counter-clockwise seen from outside.
    texcoords : (N, 2) float32 or None
        Texture coordinates, if the source had them.
    name : str
        Where the mesh came from ("sphere", "teapot.obj").
    """

    positions: np.ndarray
    normals: np.ndarray
    faces: np.ndarray
    texcoords: np.ndarray | None = None
    name: str = "mesh"
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        for arr in (self.positions, self.normals, self.faces, self.texcoords):
            if arr is not None:
                arr.setflags(write=False)

    @property
    def vertex_count(self) -> int:
        return int(self.positions.shape[0])

    @property
    def triangle_count(self) -> int:
        return int(self.faces.shape[0])

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi), each (3,) float64: the axis-aligned bounding box, mm (may be flat; cached)."""
        if "bounds" not in self._cache:
            if self.vertex_count == 0:
                lo = hi = np.zeros(3)
            else:
                p = self.positions.astype(np.float64)
                lo, hi = p.min(axis=0), p.max(axis=0)
            lo.setflags(write=False)
            hi.setflags(write=False)
            self._cache["bounds"] = (lo, hi)
        return self._cache["bounds"]

    @property
    def aabb(self):
        """The object-space AABB as :class:`andar_py.geometry.Aabb` (cached)."""
        if "aabb" not in self._cache:
            from ..geometry import Aabb

            lo, hi = self.bounds
            self._cache["aabb"] = Aabb(lo=lo, hi=hi)
        return self._cache["aabb"]

    def thickness_n(self) -> np.ndarray:
        """Wyman's d_N per vertex, (N,) float32 mm, read-only: see :func:`thickness_along_normals`.

        Kept on the mesh, and shared by every mesh of identical content (the same primitive in
        many objects is computed once).
        """
        if "dn" not in self._cache:
            self._cache["dn"] = thickness_along_normals(self)
        return self._cache["dn"]


def _vertex_normals(positions: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted smooth normals, (N, 3) float32; zero where no triangle has area."""
    p = positions.astype(np.float64)
    n = np.zeros_like(p)
    if faces.size:
        a, b, c = p[faces[:, 0]], p[faces[:, 1]], p[faces[:, 2]]
        fn = np.cross(b - a, c - a)  # length = 2 * area: area weighting for free
        for k in range(3):
            np.add.at(n, faces[:, k], fn)
    return _normalized(n)


def _normalized(v: np.ndarray) -> np.ndarray:
    """Rows scaled to unit length; rows of (almost) zero length become exactly zero."""
    v = np.asarray(v, dtype=np.float64)
    len2 = np.einsum("ij,ij->i", v, v)
    ok = len2 > _ZERO_AREA2
    out = np.zeros_like(v)
    out[ok] = v[ok] / np.sqrt(len2[ok])[:, None]
    return out.astype(np.float32)


def _snap(a) -> np.ndarray:
    """float32 copy with |x| < 1e-12 set to 0 (sin(pi) residues would underflow when squared)."""
    a = np.asarray(a, dtype=np.float64)
    return np.ascontiguousarray(np.where(np.abs(a) < 1e-12, 0.0, a), dtype=np.float32)


def _make(positions, normals, faces, texcoords=None, name="mesh") -> Mesh:
    return Mesh(
        positions=_snap(positions),
        normals=_snap(normals),
        faces=np.ascontiguousarray(faces, dtype=np.int32).reshape(-1, 3),
        texcoords=None if texcoords is None else np.ascontiguousarray(texcoords, np.float32),
        name=name,
    )


# --------------------------------------------------------------------------- OBJ


_INDEX = re.compile(r"^(-?\d+)(?:/(-?\d*))?(?:/(-?\d*))?$")
#: Statements read and ignored (grouping, materials, smoothing, lines, points, free-form).
_IGNORED = frozenset({"o", "g", "s", "usemtl", "mtllib", "l", "p", "vp", "cstype", "deg"})


class _ObjReader:
    """The state of one OBJ file being read: its elements so far and their unique corners.

    Each ``v`` / ``vt`` / ``vn`` / ``f`` line goes to the method of that name; corners
    ``(v, vt, vn)`` are deduplicated into vertices as faces arrive.
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self.lineno = 0
        self.vs: list[list[float]] = []
        self.vts: list[list[float]] = []
        self.vns: list[list[float]] = []
        self.corners: dict[tuple[int, int, int], int] = {}
        self.corner_list: list[tuple[int, int, int]] = []
        self.tris: list[tuple[int, int, int]] = []

    def fail(self, message: str, value: Any = None) -> NoReturn:
        raise FormatError(
            f"{self.path}:{self.lineno}: {message}", path=self.path, key="obj", value=value
        )

    def floats(self, parts: list[str], lo: int, hi: int) -> list[float]:
        if not lo <= len(parts) <= hi:
            self.fail(f"expected {lo}..{hi} numbers, got {len(parts)}: {brief(parts)}")
        try:
            vals = [float(x) for x in parts]
        except ValueError:
            self.fail(f"not a number in {brief(parts)}")
        if not all(math.isfinite(v) for v in vals):
            self.fail(f"non-finite value in {brief(parts)}")
        if any(abs(v) > MAX_COORDINATE for v in vals):
            self.fail(
                f"value beyond +-{MAX_COORDINATE:g} in {brief(parts)} "
                "(no float32 vertex buffer holds it usefully)"
            )
        return vals

    def v(self, args: list[str]) -> None:
        vals = self.floats(args, 3, 4)
        w = vals[3] if len(vals) == 4 else 1.0
        if w == 0.0:
            self.fail(f"vertex with w = 0: {brief(args)}")
        self.vs.append([vals[0] / w, vals[1] / w, vals[2] / w])

    def vt(self, args: list[str]) -> None:
        vals = self.floats(args, 1, 3)
        self.vts.append([vals[0], vals[1] if len(vals) > 1 else 0.0])

    def vn(self, args: list[str]) -> None:
        self.vns.append(self.floats(args, 3, 3))

    def _index(self, tok: str, count: int, what: str) -> int:
        """0-based index of the 1-based (or negative, relative) OBJ index ``tok``."""
        k = int(tok) if len(tok) <= 20 else 0  # more digits than any index (int() refuses 4300+)
        idx = k - 1 if k > 0 else count + k
        if k == 0 or not 0 <= idx < count:
            self.fail(f"{what} index {brief(tok)} out of range (have {count})")
        return idx

    def _corner(self, tok: str) -> int:
        m = _INDEX.match(tok)
        if m is None:
            self.fail(f"malformed face corner {brief(tok)}")
        vi = self._index(m.group(1), len(self.vs), "vertex")
        ti = self._index(m.group(2), len(self.vts), "texcoord") if m.group(2) else -1
        ni = self._index(m.group(3), len(self.vns), "normal") if m.group(3) else -1
        key = (vi, ti, ni)
        idx = self.corners.get(key)
        if idx is None:
            idx = len(self.corner_list)
            if idx >= MAX_OBJ_VERTICES:
                raise FormatError(
                    f"{self.path}: more than {MAX_OBJ_VERTICES} vertices "
                    "(andar_py.limits.MAX_OBJ_VERTICES)",
                    path=self.path,
                    key="MAX_OBJ_VERTICES",
                )
            self.corners[key] = idx
            self.corner_list.append(key)
        return idx

    def f(self, args: list[str]) -> None:
        if len(args) < 3:
            self.fail(f"a face needs 3 corners, got {brief(args)}")
        ids = [self._corner(tok) for tok in args]
        # A fan from the first corner: exact for the convex polygons OBJ exporters write.
        self.tris.extend((ids[0], ids[k], ids[k + 1]) for k in range(1, len(ids) - 1))
        if len(self.tris) > MAX_OBJ_FACES:
            raise FormatError(
                f"{self.path}: more than {MAX_OBJ_FACES} triangles (andar_py.limits.MAX_OBJ_FACES)",
                path=self.path,
                key="MAX_OBJ_FACES",
            )

    def read(self, text: str) -> None:
        statements = {"v": self.v, "vt": self.vt, "vn": self.vn, "f": self.f}
        for lineno, raw in enumerate(text.splitlines(), start=1):
            self.lineno = lineno
            parts = raw.split("#", 1)[0].split()
            if not parts:
                continue
            handle = statements.get(parts[0])
            if handle is not None:
                handle(parts[1:])
            elif parts[0] not in _IGNORED:
                self.fail(f"unknown OBJ statement {brief(parts[0])}")

    def mesh(self) -> Mesh:
        """The triangles read so far as a Mesh (FormatError when there are none)."""
        if not self.tris:
            raise FormatError(f"{str(self.path)!r}: OBJ file has no faces", path=self.path)
        c = np.asarray(self.corner_list, dtype=np.int64)
        pos_all = np.asarray(self.vs, dtype=np.float64)
        positions = pos_all[c[:, 0]]
        faces = np.asarray(self.tris, dtype=np.int32)
        texcoords = None
        if self.vts and bool(np.all(c[:, 1] >= 0)):
            texcoords = np.asarray(self.vts, dtype=np.float64)[c[:, 1]]
        has_n = c[:, 2] >= 0
        normals = np.zeros_like(positions)
        if self.vns:
            normals[has_n] = np.asarray(self.vns, dtype=np.float64)[c[has_n, 2]]
        normals = _normalized(normals).astype(np.float64)
        if not has_n.all():
            # Smooth normals over *positions* (not corners), so split texcoords don't crease.
            smooth = _vertex_normals(pos_all, c[:, 0][faces])
            normals[~has_n] = smooth[c[~has_n, 0]]
        return _make(positions, normals, faces, texcoords, name=self.path.name)


def _read_obj_text(path: Path) -> str:
    """The text of an OBJ file, read at most MAX_OBJ_BYTES (undecodable bytes replaced)."""
    try:
        data = read_limited(path, what="OBJ file", limit=MAX_OBJ_BYTES, limit_name="MAX_OBJ_BYTES")
    except FormatError as exc:
        if exc.key != "MAX_OBJ_BYTES":
            raise
        raise FormatError(
            f"{str(path)!r}: OBJ file exceeds {MAX_OBJ_BYTES} bytes "
            "(andar_py.limits.MAX_OBJ_BYTES)",
            path=path,
            key="MAX_OBJ_BYTES",
        ) from None
    return data.decode("utf-8", errors="replace")


def load_obj(path: str | os.PathLike[str]) -> Mesh:
    """Load a Wavefront OBJ file as a triangle mesh.

    Reads ``v`` (x y z [w]), ``vt`` (u [v [w]]), ``vn`` and ``f`` with any of the
    ``v``, ``v/vt``, ``v//vn``, ``v/vt/vn`` corner forms and negative (relative)
    indices. Polygons are triangulated as fans from their first corner (exact for the
    convex polygons OBJ exporters write). Normals missing on any corner are computed
    as area-weighted smooth normals of the positions. ``o``, ``g``, ``s``, ``usemtl``,
    ``mtllib``, ``l`` and ``p`` are read and ignored.

    Parameters
    ----------
    path : path-like
        The ``.obj`` file.

    Returns
    -------
    Mesh

    Raises
    ------
    FormatError
        Missing or unreadable file, a malformed line or index (message ``file:line``),
        no faces, or more than ``andar_py.limits`` MAX_OBJ_BYTES / MAX_OBJ_VERTICES /
        MAX_OBJ_FACES.
    ConfigError
        ``path`` is not a path.
    """
    p = as_path(path, what="OBJ file", key="path")
    reader = _ObjReader(p)
    reader.read(_read_obj_text(p))
    return reader.mesh()


# --------------------------------------------------------------------- primitives


def _positive(name: str, value: float) -> float:
    """A size in mm: a real number in [0, MAX_COORDINATE]; ConfigError naming ``name``."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    v = math.nan
    if ok:
        with contextlib.suppress(OverflowError):
            v = float(value)
    if not math.isfinite(v) or v < 0 or v > MAX_COORDINATE:
        raise ConfigError(
            f"{name} must be a finite number in [0, {MAX_COORDINATE:g}] mm, got {brief(value)}",
            key=name,
            value=value,
        )
    return v


def _count(name: str, value: int, lo: int, hi: int = 1024) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= value <= hi:
        raise ConfigError(
            f"{name} must be an integer in [{lo}, {hi}], got {brief(value)}", key=name, value=value
        )
    return int(value)


def sphere(radius: float = 30.0, segments: int = 48, rings: int = 24) -> Mesh:
    """A UV sphere centred on the origin.

    Parameters
    ----------
    radius : float
        mm (0 gives a degenerate point-sized mesh; its normals stay radial).
    segments, rings : int
        Subdivisions around z (longitude) and from pole to pole (latitude).
    """
    r = _positive("radius", radius)
    seg = _count("segments", segments, 3)
    rng = _count("rings", rings, 2)
    theta = np.linspace(0.0, np.pi, rng + 1)  # from +z pole down
    phi = np.linspace(0.0, 2.0 * np.pi, seg + 1)
    th, ph = np.meshgrid(theta, phi, indexing="ij")
    n = np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], axis=-1)
    uv = np.stack([ph / (2 * np.pi), 1.0 - th / np.pi], axis=-1)
    idx = np.arange((rng + 1) * (seg + 1)).reshape(rng + 1, seg + 1)
    a, b = idx[:-1, :-1], idx[:-1, 1:]
    c, d = idx[1:, :-1], idx[1:, 1:]
    # Counter-clockwise from outside: down the meridian, then east.
    faces = np.concatenate(
        [np.stack([a, c, d], -1).reshape(-1, 3), np.stack([a, d, b], -1).reshape(-1, 3)]
    )
    # Drop the zero-area triangles at the poles (two corners on the same pole row).
    row = faces // (seg + 1)
    at_pole = (row == 0) | (row == rng)
    faces = faces[at_pole.sum(axis=1) < 2]
    n = n.reshape(-1, 3)
    return _make(n * r, n, faces, uv.reshape(-1, 2), name="sphere")


def cube(size: float = 40.0) -> Mesh:
    """An axis-aligned cube of edge ``size`` mm centred on the origin, flat-shaded (24 vertices)."""
    s = _positive("size", size) / 2.0
    pos: list[np.ndarray] = []
    nrm: list[np.ndarray] = []
    uv: list[tuple[float, float]] = []
    faces: list[tuple[int, int, int]] = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            nvec = np.zeros(3)
            nvec[axis] = sign
            u = np.zeros(3)
            u[(axis + 1) % 3] = 1.0
            v = np.cross(nvec, u)
            base = len(pos)
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                pos.append((nvec + du * u + dv * v) * s)
                nrm.append(nvec)
                uv.append(((du + 1) / 2, (dv + 1) / 2))
            faces += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return _make(pos, nrm, faces, uv, name="cube")


def torus(
    major_radius: float = 30.0, minor_radius: float = 10.0, segments: int = 48, sides: int = 24
) -> Mesh:
    """A torus around the z axis (lying flat on the marker), mm."""
    big = _positive("major_radius", major_radius)
    small = _positive("minor_radius", minor_radius)
    seg = _count("segments", segments, 3)
    sd = _count("sides", sides, 3)
    u = np.linspace(0.0, 2 * np.pi, seg + 1)
    v = np.linspace(0.0, 2 * np.pi, sd + 1)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    n = np.stack([np.cos(vv) * np.cos(uu), np.cos(vv) * np.sin(uu), np.sin(vv)], -1)
    centre = np.stack([np.cos(uu), np.sin(uu), np.zeros_like(uu)], -1) * big
    pos = centre + n * small
    idx = np.arange((seg + 1) * (sd + 1)).reshape(seg + 1, sd + 1)
    a, b = idx[:-1, :-1], idx[1:, :-1]
    c, d = idx[1:, 1:], idx[:-1, 1:]
    faces = np.concatenate(
        [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
    )
    uv = np.stack([uu / (2 * np.pi), vv / (2 * np.pi)], -1)
    return _make(pos.reshape(-1, 3), n.reshape(-1, 3), faces, uv.reshape(-1, 2), name="torus")


def plane(width: float = 80.0, height: float = 80.0) -> Mesh:
    """A flat rectangle in the marker plane (z = 0), normal +z, centred on the origin.

    Its AABB is degenerate (zero extent in z) on purpose: the SSBB code must cope.
    """
    w = _positive("width", width) / 2.0
    h = _positive("height", height) / 2.0
    pos = [(-w, -h, 0.0), (w, -h, 0.0), (w, h, 0.0), (-w, h, 0.0)]
    nrm = [(0.0, 0.0, 1.0)] * 4
    uv = [(0, 0), (1, 0), (1, 1), (0, 1)]
    return _make(pos, nrm, [(0, 1, 2), (0, 2, 3)], uv, name="plane")


_PRIMITIVES: dict[str, Callable[..., Mesh]] = {
    "sphere": sphere,
    "cube": cube,
    "torus": torus,
    "plane": plane,
}


def primitive(kind: str, **params: float) -> Mesh:
    """Build a primitive by name (sphere, cube, torus, plane) with its parameters."""
    fn = _PRIMITIVES.get(kind) if isinstance(kind, str) else None
    if fn is None:
        raise ConfigError(
            f"unknown primitive {brief(kind)} (known: {sorted(_PRIMITIVES)})",
            key="kind",
            value=kind,
        )
    unknown = sorted(set(params) - set(primitive_parameters(kind)))
    if unknown:
        raise ConfigError(
            f"primitive {kind!r} takes {', '.join(primitive_parameters(kind))}, "
            f"not {brief(unknown[0])}",
            key=unknown[0],
        )
    return fn(**params)


def primitive_parameters(kind: str) -> tuple[str, ...]:
    """Names of the keyword parameters the primitive ``kind`` accepts."""
    import inspect

    return tuple(inspect.signature(_PRIMITIVES[kind]).parameters)


PRIMITIVE_NAMES = tuple(_PRIMITIVES)
