"""Triangle meshes: a Wavefront OBJ loader and the primitives sphere, cube, torus and plane.

Meshes live in their own object frame, in millimetres, with the marker's axis convention
(x right, y up, z out of the marker toward the viewer) so that an identity transform puts
a mesh's origin at the marker's centre. Triangles wind counter-clockwise seen from outside.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ConfigError, FormatError
from .constants import MAX_COORDINATE, MAX_OBJ_BYTES, MAX_OBJ_FACES, MAX_OBJ_VERTICES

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
        """Wyman's d_N per vertex, (N,) float32 mm (cached): see :func:`thickness_along_normals`."""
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
        no faces, or more than MAX_OBJ_BYTES / MAX_OBJ_VERTICES / MAX_OBJ_FACES.
    """
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as exc:
        raise FormatError(f"{str(p)!r}: cannot read OBJ file ({exc.strerror})") from None
    if size > MAX_OBJ_BYTES:
        raise FormatError(f"{str(p)!r}: OBJ file of {size} bytes exceeds {MAX_OBJ_BYTES}")
    try:
        text = p.read_text(encoding="utf-8", errors="replace")
    except OSError as exc:
        raise FormatError(f"{str(p)!r}: cannot read OBJ file ({exc.strerror})") from None

    vs: list[list[float]] = []
    vts: list[list[float]] = []
    vns: list[list[float]] = []
    corners: dict[tuple[int, int, int], int] = {}
    corner_list: list[tuple[int, int, int]] = []
    tris: list[tuple[int, int, int]] = []

    def where(lineno: int) -> str:
        return f"{p}:{lineno}"

    def floats(parts: list[str], lineno: int, lo: int, hi: int) -> list[float]:
        if not lo <= len(parts) <= hi:
            raise FormatError(
                f"{where(lineno)}: expected {lo}..{hi} numbers, got {len(parts)}: {parts!r}"
            )
        try:
            vals = [float(x) for x in parts]
        except ValueError:
            raise FormatError(f"{where(lineno)}: not a number in {parts!r}") from None
        if not all(np.isfinite(vals)):
            raise FormatError(f"{where(lineno)}: non-finite value in {parts!r}")
        if any(abs(v) > MAX_COORDINATE for v in vals):
            raise FormatError(
                f"{where(lineno)}: value beyond +-{MAX_COORDINATE:g} in {parts!r} "
                "(no float32 vertex buffer holds it usefully)"
            )
        return vals

    def resolve(tok: str, count: int, lineno: int, what: str) -> int:
        k = int(tok)
        idx = k - 1 if k > 0 else count + k
        if k == 0 or not 0 <= idx < count:
            raise FormatError(f"{where(lineno)}: {what} index {tok!r} out of range (have {count})")
        return idx

    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        key, args = parts[0], parts[1:]
        if key == "v":
            vals = floats(args, lineno, 3, 4)
            w = vals[3] if len(vals) == 4 else 1.0
            if w == 0.0:
                raise FormatError(f"{where(lineno)}: vertex with w = 0: {args!r}")
            vs.append([vals[0] / w, vals[1] / w, vals[2] / w])
        elif key == "vt":
            vals = floats(args, lineno, 1, 3)
            vts.append([vals[0], vals[1] if len(vals) > 1 else 0.0])
        elif key == "vn":
            vns.append(floats(args, lineno, 3, 3))
        elif key == "f":
            if len(args) < 3:
                raise FormatError(f"{where(lineno)}: a face needs 3 corners, got {args!r}")
            ids = []
            for tok in args:
                m = _INDEX.match(tok)
                if m is None:
                    raise FormatError(f"{where(lineno)}: malformed face corner {tok!r}")
                vi = resolve(m.group(1), len(vs), lineno, "vertex")
                ti = resolve(m.group(2), len(vts), lineno, "texcoord") if m.group(2) else -1
                ni = resolve(m.group(3), len(vns), lineno, "normal") if m.group(3) else -1
                key3 = (vi, ti, ni)
                idx = corners.get(key3)
                if idx is None:
                    idx = len(corner_list)
                    if idx >= MAX_OBJ_VERTICES:
                        raise FormatError(f"{p}: more than {MAX_OBJ_VERTICES} vertices")
                    corners[key3] = idx
                    corner_list.append(key3)
                ids.append(idx)
            for k in range(1, len(ids) - 1):
                tris.append((ids[0], ids[k], ids[k + 1]))
            if len(tris) > MAX_OBJ_FACES:
                raise FormatError(f"{p}: more than {MAX_OBJ_FACES} triangles")
        elif key in ("o", "g", "s", "usemtl", "mtllib", "l", "p", "vp", "cstype", "deg"):
            continue
        else:
            raise FormatError(f"{where(lineno)}: unknown OBJ statement {key!r}")

    if not tris:
        raise FormatError(f"{str(p)!r}: OBJ file has no faces")
    c = np.asarray(corner_list, dtype=np.int64)
    pos_all = np.asarray(vs, dtype=np.float64)
    positions = pos_all[c[:, 0]]
    faces = np.asarray(tris, dtype=np.int32)
    has_t = c[:, 1] >= 0
    texcoords = None
    if vts and has_t.all():
        texcoords = np.asarray(vts, dtype=np.float64)[c[:, 1]]
    has_n = c[:, 2] >= 0
    normals = np.zeros_like(positions)
    if vns:
        normals[has_n] = np.asarray(vns, dtype=np.float64)[c[has_n, 2]]
    normals = _normalized(normals).astype(np.float64)
    if not has_n.all():
        # Smooth normals over *positions* (not corners), so split texcoords don't crease.
        pos_faces = c[:, 0][faces]
        smooth = _vertex_normals(pos_all, pos_faces)
        normals[~has_n] = smooth[c[~has_n, 0]]
    return _make(positions, normals, faces, texcoords, name=p.name)


# --------------------------------------------------------------------- primitives


def _positive(name: str, value: float) -> float:
    v = float(value)
    if not np.isfinite(v) or v < 0 or v > MAX_COORDINATE:
        raise ConfigError(
            f"{name} must be a finite number in [0, {MAX_COORDINATE:g}] mm, got {value!r}"
        )
    return v


def _count(name: str, value: int, lo: int, hi: int = 1024) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not lo <= value <= hi:
        raise ConfigError(f"{name} must be an integer in [{lo}, {hi}], got {value!r}")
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
    fn = _PRIMITIVES.get(kind)
    if fn is None:
        raise ConfigError(f"unknown primitive {kind!r} (known: {sorted(_PRIMITIVES)})")
    return fn(**params)


def primitive_parameters(kind: str) -> tuple[str, ...]:
    """Names of the keyword parameters the primitive ``kind`` accepts."""
    import inspect

    return tuple(inspect.signature(_PRIMITIVES[kind]).parameters)


PRIMITIVE_NAMES = tuple(_PRIMITIVES)


# ------------------------------------------------------------------ thickness d_N


def thickness_along_normals(mesh: Mesh, *, chunk: int = 256) -> np.ndarray:
    """Wyman's d_N: distance from each vertex to the mesh's far side along -N.

    A ray from each vertex (nudged inward by 1e-4 of the mesh size) along its inward
    normal is intersected with every triangle (Möller–Trumbore); the nearest hit is
    kept. Vertices whose ray hits nothing (open meshes, zero normals) get 0.

    Returns
    -------
    (N,) float32, mm
    """
    p = mesh.positions.astype(np.float64)
    nrm = -mesh.normals.astype(np.float64)
    lo, hi = mesh.bounds
    eps = 1e-4 * max(float(np.max(hi - lo)), 1e-6)
    f = mesh.faces
    out = np.zeros(len(p))
    if len(f) == 0 or len(p) == 0:
        return out.astype(np.float32)
    a = p[f[:, 0]]
    e1 = p[f[:, 1]] - a
    e2 = p[f[:, 2]] - a
    for s in range(0, len(p), chunk):
        o = p[s : s + chunk, None, :] + eps * nrm[s : s + chunk, None, :]
        d = nrm[s : s + chunk, None, :]
        h = np.cross(d, e2[None])
        det = np.einsum("ijk,jk->ij", h, e1)
        ok = np.abs(det) > 1e-12
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        sv = o - a[None]
        u = np.einsum("ijk,ijk->ij", sv, h) * inv
        q = np.cross(sv, e1[None])
        v = np.einsum("ijk,ijk->ij", d, q) * inv
        t = np.einsum("jk,ijk->ij", e2, q) * inv
        tol = 1e-7  # accept hits on shared edges and vertices (e.g. a pole)
        hit = ok & (u >= -tol) & (v >= -tol) & (u + v <= 1 + tol) & (t > eps)
        t = np.where(hit, t, np.inf)
        best = t.min(axis=1)
        out[s : s + chunk] = np.where(np.isfinite(best), best + eps, 0.0)
    return out.astype(np.float32)
