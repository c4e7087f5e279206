"""Wyman's d_N: each vertex's distance through the mesh along its inward normal.

Refraction (Wyman 2005, "An Approximate Image-Space Approach for Interactive Refraction") blends
the per-pixel back-minus-front depth d_V with d_N, a per-vertex distance from the vertex to the
mesh's far side along ``-N``, precomputed once per mesh. Casting one ray per vertex against every
triangle costs vertices × triangles (a 65k-triangle sphere: minutes and gigabytes), so the rays
are cast through a bounding-volume hierarchy instead:

- **Build** (:class:`TriangleBvh`): triangles sorted along a 30-bit Morton curve of their
  centroids (Karras 2012, "Maximizing Parallelism in the Construction of BVHs"), cut into leaves
  of :data:`LEAF_TRIANGLES` consecutive triangles, and paired level by level into a complete
  binary tree in heap order (node ``i`` has children ``2i+1``, ``2i+2``). Every step is a numpy
  sort or reduction: O(T log T), no Python loop per node.
- **Traversal**: all rays descend the tree together, one level per step, as (ray, node) pairs
  that survive a slab test (Kay & Kajiya 1986); at the leaves each (ray, triangle) pair is tested
  with the same Möller–Trumbore arithmetic and tolerances as the brute force
  (:func:`thickness_reference`), and the nearest hit per ray is kept. Pairs are processed in
  slices of at most :data:`MAX_PAIRS` so memory stays bounded whatever the mesh.

Node boxes are padded by more than the hit test's barycentric slack (an accepted hit lies at
most 3 × slack × the longest edge outside its triangle; the pad is 8 ×), so the tree never culls
a triangle the brute force would hit: both find the same nearest hit with the same float64
arithmetic, and return identical float32 values (tested for equality against the brute force on
primitives and random meshes, and against the analytic sphere).

Results are cached by mesh *content* (:func:`thickness_along_normals`), so identical meshes
(the same primitive in 500 objects, the same OBJ loaded twice) are computed once.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import limits
from ..errors import ConfigError

if TYPE_CHECKING:  # pragma: no cover
    from .meshes import Mesh

__all__ = [
    "LEAF_TRIANGLES",
    "MAX_PAIRS",
    "TriangleBvh",
    "clear_thickness_cache",
    "thickness_along_normals",
    "thickness_reference",
]

LEAF_TRIANGLES = 8  # triangles per BVH leaf (measured: 4 and 16 are 10-20 % slower here)
MAX_PAIRS = 1 << 17  # (ray, node) or (ray, triangle) pairs held at once (~45 MiB of temporaries)
CACHE_BYTES = 64 * 2**20  # bytes of d_N arrays kept by content (16M vertices)
_NUDGE = 1e-4  # ray origins move inward by this fraction of the mesh's largest extent
_DET_MIN = 1e-12  # |det| at or below this: ray parallel to the triangle (no hit)
_BARY_TOL = 1e-7  # barycentric slack: hits on shared edges and vertices (e.g. a pole) count
_BOX_PAD = 8 * _BARY_TOL  # node boxes grow by this × the longest edge (> the slack above)
_MORTON_BITS = 10  # bits per axis of the Morton code (1024 cells along each axis)
_FAR = 1e300  # 1/d for a zero direction component: an "infinite" slope that stays finite


# ------------------------------------------------------------------------------- the tree


def _spread_bits(v: np.ndarray) -> np.ndarray:
    """Insert two zero bits after each of the 10 low bits (``abc`` → ``a00b00c``), uint64."""
    v = v.astype(np.uint64)
    for shift, mask in ((16, 0x030000FF), (8, 0x0300F00F), (4, 0x030C30C3), (2, 0x09249249)):
        v = (v | (v << np.uint64(shift))) & np.uint64(mask)
    return v


def _morton_order(centroids: np.ndarray) -> np.ndarray:
    """Indices sorting (T, 3) float64 centroids along a Morton (Z-order) curve."""
    lo = centroids.min(axis=0)
    span = np.maximum(centroids.max(axis=0) - lo, 1e-300)
    cells = (1 << _MORTON_BITS) - 1
    q = np.clip(((centroids - lo) / span * cells).astype(np.int64), 0, cells)
    code = (
        (_spread_bits(q[:, 0]) << np.uint64(2))
        | (_spread_bits(q[:, 1]) << np.uint64(1))
        | _spread_bits(q[:, 2])
    )
    return np.argsort(code, kind="stable")


@dataclass(frozen=True, eq=False)
class TriangleBvh:
    """A complete binary BVH over a triangle soup, in heap order.

    Attributes
    ----------
    lo, hi : (3, 2P - 1) float64
        Padded node boxes, mm, one row per axis; ``P`` is :attr:`leaves`. Empty nodes' boxes
        are NaN.
    leaves : int
        Leaf count, a power of two; leaf ``k`` is node ``P - 1 + k`` and holds sorted triangles
        ``k·L .. k·L + L - 1`` (``L`` = :data:`LEAF_TRIANGLES`), where they exist.
    a, e1, e2 : (3, T) float64
        Each triangle's first corner and its two edges from it, in tree (Morton) order (one row
        per axis: the leaf test gathers columns).
    order : (T,) intp
        Tree position → index of the triangle in the mesh.
    """

    lo: np.ndarray
    hi: np.ndarray
    leaves: int
    a: np.ndarray
    e1: np.ndarray
    e2: np.ndarray
    order: np.ndarray

    @property
    def depth(self) -> int:
        """Levels below the root (0 for a single leaf)."""
        return self.leaves.bit_length() - 1

    @classmethod
    def build(cls, positions: np.ndarray, faces: np.ndarray) -> TriangleBvh:
        """The tree over ``faces`` ((T, 3) int, T ≥ 1) of ``positions`` ((N, 3) float, mm)."""
        p = np.asarray(positions, dtype=np.float64)
        tri = p[np.asarray(faces, dtype=np.intp)]  # (T, 3 corners, 3)
        order = _morton_order(tri.mean(axis=1))
        tri = tri[order]
        a = tri[:, 0]
        e1 = tri[:, 1] - a
        e2 = tri[:, 2] - a
        n = len(tri)
        leaves = 1 << max(0, int(np.ceil(np.log2(max(1, -(-n // LEAF_TRIANGLES))))))
        # Per-triangle boxes, padded beyond the hit test's barycentric slack.
        longest = np.sqrt(
            np.max(np.stack([np.sum(e * e, axis=1) for e in (e1, e2, e2 - e1)]), axis=0)
        )
        pad = (_BOX_PAD * longest + 1e-12 * (1.0 + np.abs(tri).max(axis=(1, 2))))[:, None]
        tlo = np.full((leaves * LEAF_TRIANGLES, 3), np.inf)
        thi = np.full((leaves * LEAF_TRIANGLES, 3), -np.inf)
        tlo[:n] = tri.min(axis=1) - pad
        thi[:n] = tri.max(axis=1) + pad
        levels_lo = [tlo.reshape(leaves, LEAF_TRIANGLES, 3).min(axis=1)]
        levels_hi = [thi.reshape(leaves, LEAF_TRIANGLES, 3).max(axis=1)]
        while len(levels_lo[-1]) > 1:
            levels_lo.append(levels_lo[-1].reshape(-1, 2, 3).min(axis=1))
            levels_hi.append(levels_hi[-1].reshape(-1, 2, 3).max(axis=1))
        lo = np.concatenate(levels_lo[::-1])
        hi = np.concatenate(levels_hi[::-1])
        # Empty nodes (padding leaves and their parents) get NaN boxes: every slab comparison
        # with NaN is false, so no ray ever enters them, without a separate test.
        empty = np.any(lo > hi, axis=1)
        lo[empty] = np.nan
        hi[empty] = np.nan
        lo, hi, a, e1, e2 = (np.ascontiguousarray(x.T) for x in (lo, hi, a, e1, e2))
        return cls(lo, hi, leaves, a, e1, e2, order)

    # --------------------------------------------------------------------------- queries
    def _enters(
        self, nodes: np.ndarray, rays: np.ndarray, q: _RayBatch, t_min: float
    ) -> np.ndarray:
        """Whether ray ``rays[i]`` meets the box of node ``nodes[i]`` at some t ≥ t_min (slabs)."""
        near = np.full(len(nodes), t_min)
        far = np.full(len(nodes), np.inf)
        for axis in range(3):
            o, inv = q.o[axis, rays], q.inv[axis, rays]
            t1 = (self.lo[axis, nodes] - o) * inv
            t2 = (self.hi[axis, nodes] - o) * inv
            near = np.maximum(near, np.minimum(t1, t2))  # NaN (an empty node) propagates ...
            far = np.minimum(far, np.maximum(t1, t2))
        return far >= near  # ... and every comparison with NaN is False

    def _leaf_hits(
        self, rays: np.ndarray, leaves: np.ndarray, q: _RayBatch, t_min: float, best: np.ndarray
    ) -> None:
        """Möller–Trumbore for every triangle of each (ray, leaf) pair; nearest t into ``best``.

        The arithmetic and tolerances are :func:`thickness_reference`'s, term for term (written
        out per component on (3, n) arrays, which is faster than ``np.cross`` on rows). Pairs
        that fail the ``u`` test are dropped before ``v`` and ``t`` are computed.
        """
        slots = (leaves - (self.leaves - 1))[:, None] * LEAF_TRIANGLES + np.arange(LEAF_TRIANGLES)
        valid = slots < self.a.shape[1]
        r = np.broadcast_to(rays[:, None], slots.shape)[valid]
        k = slots[valid]
        dx, dy, dz = q.d[:, r]
        bx, by, bz = self.e2[:, k]
        hx, hy, hz = dy * bz - dz * by, dz * bx - dx * bz, dx * by - dy * bx  # d × e2
        ax, ay, az = self.e1[:, k]
        det = hx * ax + hy * ay + hz * az
        ok = np.abs(det) > _DET_MIN
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        sx, sy, sz = q.o[:, r] - self.a[:, k]
        u = (sx * hx + sy * hy + sz * hz) * inv
        tol = _BARY_TOL
        m = ok & (u >= -tol) & (u <= 1 + tol)  # implied by the final test; drops most pairs
        r, k, u, inv = r[m], k[m], u[m], inv[m]
        sx, sy, sz, ax, ay, az = sx[m], sy[m], sz[m], ax[m], ay[m], az[m]
        qx, qy, qz = sy * az - sz * ay, sz * ax - sx * az, sx * ay - sy * ax  # s × e1
        v = (dx[m] * qx + dy[m] * qy + dz[m] * qz) * inv
        bx, by, bz = bx[m], by[m], bz[m]
        t = (bx * qx + by * qy + bz * qz) * inv
        hit = (u >= -tol) & (v >= -tol) & (u + v <= 1 + tol) & (t > t_min)
        np.minimum.at(best, r[hit], t[hit])

    def _descend(
        self, rays: np.ndarray, nodes: np.ndarray, q: _RayBatch, t_min: float, best: np.ndarray
    ) -> None:
        """Take (ray, node) pairs, all on one level, down to the leaves; hits into ``best``."""
        first_leaf = self.leaves - 1
        while len(nodes) and nodes[0] < first_leaf:
            if len(nodes) * 2 > MAX_PAIRS:  # keep the frontier bounded: finish half first
                half = len(nodes) // 2
                self._descend(rays[:half], nodes[:half], q, t_min, best)
                rays, nodes = rays[half:], nodes[half:]
                continue
            rays = np.repeat(rays, 2)
            nodes = 2 * np.repeat(nodes, 2) + np.tile(np.array([1, 2]), len(nodes))
            keep = self._enters(nodes, rays, q, t_min)
            rays, nodes = rays[keep], nodes[keep]
        step = max(1, MAX_PAIRS // LEAF_TRIANGLES)
        for s in range(0, len(nodes), step):
            self._leaf_hits(rays[s : s + step], nodes[s : s + step], q, t_min, best)

    def nearest_hits(self, origins: np.ndarray, directions: np.ndarray, t_min: float) -> np.ndarray:
        """Nearest ``t > t_min`` at which each ray ``o + t·d`` meets a triangle.

        Parameters
        ----------
        origins, directions : (R, 3) float64
            Rays, mm; directions need not be unit length (t is in units of ``|d|``).
        t_min : float
            Hits at or before it are ignored (the ray leaving its own surface).

        Returns
        -------
        (R,) float64
            ``inf`` where a ray meets nothing (a zero direction never meets anything).
        """
        o = np.asarray(origins, dtype=np.float64).reshape(-1, 3)
        d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
        best = np.full(len(o), np.inf)
        moving = np.flatnonzero(np.any(d != 0.0, axis=1))
        if moving.size == 0 or self.a.shape[1] == 0:
            return best
        with np.errstate(divide="ignore", over="ignore", invalid="ignore", under="ignore"):
            q = _RayBatch.of(o, d)
            root = np.zeros(len(moving), dtype=np.intp)
            inside = self._enters(root, moving, q, t_min)
            self._descend(moving[inside], root[inside], q, t_min, best)
        return best


@dataclass(frozen=True)
class _RayBatch:
    """Rays in the (3, R) layout the traversal gathers columns from."""

    o: np.ndarray  # (3, R) float64 origins, mm
    d: np.ndarray  # (3, R) float64 directions
    inv: np.ndarray  # (3, R) float64 1/d, with _FAR for a zero component

    @classmethod
    def of(cls, o: np.ndarray, d: np.ndarray) -> _RayBatch:
        inv = np.where(d != 0.0, 1.0 / np.where(d != 0.0, d, 1.0), _FAR)
        return cls(*(np.ascontiguousarray(x.T) for x in (o, d, inv)))


# ------------------------------------------------------------------------------- d_N


def _rays(mesh: Mesh) -> tuple[np.ndarray, np.ndarray, float]:
    """(origins, directions, eps): each vertex nudged inward along -N, and the nudge (mm)."""
    p = mesh.positions.astype(np.float64)
    nrm = -mesh.normals.astype(np.float64)
    lo, hi = mesh.bounds
    eps = _NUDGE * max(float(np.max(hi - lo)), 1e-6)
    return p + eps * nrm, nrm, eps


def _check_size(mesh: Mesh) -> None:
    from .meshes import Mesh  # at run time only: meshes imports this module

    if not isinstance(mesh, Mesh):
        raise ConfigError(f"mesh must be a Mesh, got {type(mesh).__name__}", key="mesh")
    if mesh.triangle_count > limits.MAX_REFRACTION_TRIANGLES:
        raise ConfigError(
            f"mesh {mesh.name!r} has {mesh.triangle_count} triangles; refraction's d_N "
            f"precomputation takes at most {limits.MAX_REFRACTION_TRIANGLES} "
            "(andar_py.limits.MAX_REFRACTION_TRIANGLES): decimate the mesh or use another material",
            key="MAX_REFRACTION_TRIANGLES",
            value=mesh.triangle_count,
        )


def _digest(mesh: Mesh) -> bytes:
    """A content key of the mesh's geometry (positions, normals, faces and their shapes)."""
    h = hashlib.blake2b(digest_size=20)
    for arr in (mesh.positions, mesh.normals, mesh.faces):
        h.update(repr((arr.shape, arr.dtype.str)).encode())
        h.update(np.ascontiguousarray(arr).data)
    return h.digest()


class _ContentCache:
    """Least-recently-used d_N arrays by mesh content, bounded by :data:`CACHE_BYTES`."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._items: OrderedDict[bytes, np.ndarray] = OrderedDict()
        self._bytes = 0

    def get(self, key: bytes) -> np.ndarray | None:
        with self._lock:
            value = self._items.get(key)
            if value is not None:
                self._items.move_to_end(key)
            return value

    def put(self, key: bytes, value: np.ndarray) -> None:
        with self._lock:
            if key in self._items or value.nbytes > CACHE_BYTES:
                return
            self._items[key] = value
            self._bytes += value.nbytes
            while self._bytes > CACHE_BYTES:
                _, old = self._items.popitem(last=False)
                self._bytes -= old.nbytes

    def clear(self) -> None:
        with self._lock:
            self._items.clear()
            self._bytes = 0

    def __len__(self) -> int:
        with self._lock:
            return len(self._items)


_CACHE = _ContentCache()


def clear_thickness_cache() -> None:
    """Forget every cached d_N array (e.g. to time the computation)."""
    _CACHE.clear()


def thickness_along_normals(mesh: Mesh, *, cache: bool = True) -> np.ndarray:
    """Wyman's d_N: distance from each vertex to the mesh's far side along -N.

    A ray from each vertex (nudged inward by 1e-4 of the mesh size) along its inward normal is
    cast through a :class:`TriangleBvh`; the nearest triangle hit beyond the nudge is kept
    (Möller–Trumbore, hits on shared edges and vertices included). Vertices whose ray hits
    nothing (open meshes, zero normals) get 0. Equal to :func:`thickness_reference` to float32
    rounding, at O((V + T) log T) instead of O(V·T).

    Parameters
    ----------
    mesh : Mesh
    cache : bool
        Reuse (and keep) the result for meshes of identical content.

    Returns
    -------
    (N,) float32, mm
        Read-only.

    Raises
    ------
    ConfigError
        More than :data:`andar_py.limits.MAX_REFRACTION_TRIANGLES` triangles.
    """
    _check_size(mesh)
    if not isinstance(cache, bool):
        raise ConfigError(f"cache must be True or False, got {type(cache).__name__}", key="cache")
    key = _digest(mesh) if cache else b""
    hit = _CACHE.get(key) if cache else None
    if hit is not None:
        return hit
    out = np.zeros(mesh.vertex_count)
    if mesh.triangle_count and mesh.vertex_count:
        o, d, eps = _rays(mesh)
        t = TriangleBvh.build(mesh.positions, mesh.faces).nearest_hits(o, d, eps)
        out = np.where(np.isfinite(t), t + eps, 0.0)
    dn = out.astype(np.float32)
    dn.setflags(write=False)
    if cache:
        _CACHE.put(key, dn)
    return dn


def thickness_reference(mesh: Mesh, *, max_pairs: int = MAX_PAIRS) -> np.ndarray:
    """d_N by brute force: every vertex's ray against every triangle, O(V·T).

    The definition :func:`thickness_along_normals` is tested against (andar_py 0.1 computed
    d_N this way). Rays are taken in chunks of at most ``max_pairs`` (ray, triangle) pairs, so
    memory stays bounded; time does not (a 65k-triangle mesh takes minutes).

    Returns
    -------
    (N,) float32, mm
    """
    _check_size(mesh)
    o_all, nrm, eps = _rays(mesh)
    f = mesh.faces
    out = np.zeros(mesh.vertex_count)
    if len(f) == 0 or mesh.vertex_count == 0:
        return out.astype(np.float32)
    p = mesh.positions.astype(np.float64)
    a = p[f[:, 0]]
    e1 = p[f[:, 1]] - a
    e2 = p[f[:, 2]] - a
    chunk = max(1, max_pairs // len(f))
    for s in range(0, mesh.vertex_count, chunk):
        o = o_all[s : s + chunk, None, :]
        d = nrm[s : s + chunk, None, :]
        h = np.cross(d, e2[None])
        det = np.einsum("ijk,jk->ij", h, e1)
        ok = np.abs(det) > _DET_MIN
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        sv = o - a[None]
        u = np.einsum("ijk,ijk->ij", sv, h) * inv
        q = np.cross(sv, e1[None])
        v = np.einsum("ijk,ijk->ij", d, q) * inv
        t = np.einsum("jk,ijk->ij", e2, q) * inv
        tol = _BARY_TOL
        hit = ok & (u >= -tol) & (v >= -tol) & (u + v <= 1 + tol) & (t > eps)
        best = np.where(hit, t, np.inf).min(axis=1)
        out[s : s + chunk] = np.where(np.isfinite(best), best + eps, 0.0)
    return out.astype(np.float32)
