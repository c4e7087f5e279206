"""Reference optics in float64 numpy: rays, a sphere, reflection and exact two-interface refraction.

Independent of the code under test: everything here follows from Snell's law, the law of
reflection and the ray/sphere intersection in closed form. It reads no shader, no mesh and no
depth buffer; the sphere is the analytic surface ``|p - c| = r`` (not a tessellation), so its
normals, thicknesses and exit points are exact. The two GLSL built-ins are reimplemented from
their definition in the GLSL ES 1.00 specification §8.4 (``reflect``, ``refract``).

Conventions: GL eye space (x right, y up, the camera looks down -z), millimetres. An eye ray for
image pixel ``(x, y)`` (top-left origin, y down, pixel centres at integers) is
``K^-1 (x, y, 1)`` in the camera frame (x right, y down, z forward) with y and z negated.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Path",
    "SphereTrace",
    "eye_rays",
    "normalize",
    "reflect",
    "refract",
    "sphere_entry",
    "trace_sphere",
]


def normalize(v: np.ndarray) -> np.ndarray:
    """``v / |v|`` along the last axis; zero vectors stay zero."""
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.asarray(np.divide(v, n, out=np.zeros_like(v), where=n > 0), dtype=np.float64)


def reflect(i: np.ndarray, n: np.ndarray) -> np.ndarray:
    """GLSL ``reflect(I, N) = I - 2 dot(N, I) N`` (GLSL ES 1.00 §8.4); N unit, shape (..., 3)."""
    d = np.sum(n * i, axis=-1, keepdims=True)
    return np.asarray(i - 2.0 * d * n, dtype=np.float64)


def refract(i: np.ndarray, n: np.ndarray, eta: float | np.ndarray) -> np.ndarray:
    """GLSL ``refract(I, N, eta)`` (GLSL ES 1.00 §8.4); I and N unit, shape (..., 3).

    ``k = 1 - eta^2 (1 - dot(N, I)^2)``; total internal reflection (``k < 0``) returns the zero
    vector, otherwise ``eta I - (eta dot(N, I) + sqrt(k)) N``. ``eta`` is the ratio
    n_incident / n_transmitted.
    """
    eta_a = np.asarray(eta, dtype=np.float64)
    if eta_a.ndim > 0:
        eta_a = eta_a[..., None]
    d = np.sum(n * i, axis=-1, keepdims=True)
    k = 1.0 - eta_a * eta_a * (1.0 - d * d)
    root = np.sqrt(np.maximum(k, 0.0))
    t = eta_a * i - (eta_a * d + root) * n
    return np.asarray(np.where(k < 0.0, 0.0, t), dtype=np.float64)


def eye_rays(k_matrix: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Unit eye-space ray directions through every pixel centre.

    Parameters
    ----------
    k_matrix : (3, 3) float64
        Pinhole intrinsics (ideal pixels, no distortion).
    size : (width, height)

    Returns
    -------
    (height, width, 3) float64
        GL eye-space unit directions (z < 0).
    """
    w, h = size
    xs, ys = np.meshgrid(np.arange(w, dtype=np.float64), np.arange(h, dtype=np.float64))
    pix = np.stack([xs, ys, np.ones_like(xs)], axis=-1)
    cam = pix @ np.linalg.inv(k_matrix).T
    eye = cam * np.array([1.0, -1.0, -1.0])
    return normalize(eye)


def sphere_entry(
    origin: np.ndarray, dirs: np.ndarray, centre: np.ndarray, radius: float
) -> tuple[np.ndarray, np.ndarray]:
    """First intersection of rays ``origin + t dirs`` (t > 0) with a sphere seen from outside.

    Returns
    -------
    t : (...,) float64
        Distance along each unit ray to the entry point; NaN where the ray misses.
    hit : (...,) bool
    """
    oc = origin - centre
    b = np.sum(dirs * oc, axis=-1)
    c = np.sum(oc * oc, axis=-1) - radius * radius
    disc = b * b - c
    hit = disc >= 0.0
    t = -b - np.sqrt(np.where(hit, disc, 0.0))
    hit &= t > 0.0
    return np.where(hit, t, np.nan), hit


class Path(enum.IntEnum):
    """How a pixel's ray leaves the sphere."""

    MISS = 0  # the eye ray misses the sphere
    REFRACTED = 1  # refracted in, refracted out (the two-interface path)
    ENTRY_TIR = 2  # total internal reflection at entry (eta < 1): reflected off the surface
    INTERNAL_TIR = 3  # refracted in, totally reflected inside at least once, then out


@dataclass(frozen=True)
class SphereTrace:
    """Exact per-pixel ray trace of a refractive sphere (all arrays (H, W[, 3]) float64).

    ``entry``/``n_entry``: front-surface point and outward normal; ``t1``: the refracted
    direction inside (zero at entry TIR); ``exit``/``n_exit``: first back-surface point and its
    outward normal; ``direction``: the unit direction leaving the sphere for good;
    ``thickness_view``: the chord length along the eye ray (both surfaces, this pixel);
    ``depth_front``/``depth_back``: eye distances ``-z`` (mm) of the two surfaces on the eye ray;
    ``path``: (H, W) int8 :class:`Path`.
    """

    hit: np.ndarray
    entry: np.ndarray
    n_entry: np.ndarray
    t1: np.ndarray
    exit: np.ndarray
    n_exit: np.ndarray
    direction: np.ndarray
    depth_front: np.ndarray
    depth_back: np.ndarray
    path: np.ndarray


def trace_sphere(
    dirs: np.ndarray,
    centre: np.ndarray,
    radius: float,
    eta: float,
    *,
    max_bounces: int = 16,
) -> SphereTrace:
    """Trace eye rays through a sphere of index ``eta`` in air, exactly.

    Entry: Snell refraction with ratio ``1 / eta``; if that is total internal reflection
    (possible only for ``eta < 1``) the ray reflects off the surface and leaves. Inside, the ray
    meets the far side at ``t = -2 (p - c) . d``; it refracts out with ratio ``eta`` or, at
    TIR, reflects and travels on (up to ``max_bounces`` times; for a sphere with ``eta > 1``
    the internal angle at exit equals the internal angle at entry, so this never happens).

    Parameters
    ----------
    dirs : (H, W, 3) float64
        Unit eye rays from the eye at the origin.
    centre : (3,) float64
        Sphere centre in eye space, mm.
    radius : float
        mm, > 0.
    eta : float
        Index of refraction of the sphere (air outside = 1).
    """
    origin = np.zeros(3)
    t, hit = sphere_entry(origin, dirs, centre, radius)
    tt = np.where(hit, t, 0.0)[..., None]
    p1 = dirs * tt
    n1 = normalize(p1 - centre)
    t1 = refract(dirs, n1, 1.0 / eta)
    entry_tir = hit & (np.sum(t1 * t1, axis=-1) < 0.5)
    # Chord along the eye ray itself: the far intersection of the straight line.
    oc = -centre
    b = np.sum(dirs * oc, axis=-1)
    c = float(np.dot(oc, oc)) - radius * radius
    far_t = -b + np.sqrt(np.maximum(b * b - c, 0.0))
    depth_front = np.where(hit, -p1[..., 2], np.nan)
    depth_back = np.where(hit, -(dirs * far_t[..., None])[..., 2], np.nan)

    direction = np.where(entry_tir[..., None], reflect(dirs, n1), 0.0)
    inside = hit & ~entry_tir
    pos = p1.copy()
    d = np.where(inside[..., None], t1, 0.0)
    exit_pt = np.full_like(p1, np.nan)
    n_exit = np.full_like(p1, np.nan)
    bounced = np.zeros(hit.shape, dtype=bool)
    active = inside.copy()
    for bounce in range(max_bounces + 1):
        if not active.any():
            break
        dist = -2.0 * np.sum((pos - centre) * d, axis=-1)
        nxt = pos + d * np.where(active, dist, 0.0)[..., None]
        n2 = normalize(nxt - centre)
        if bounce == 0:
            exit_pt = np.where(active[..., None], nxt, exit_pt)
            n_exit = np.where(active[..., None], n2, n_exit)
        out = refract(d, -n2, eta)
        tir = active & (np.sum(out * out, axis=-1) < 0.5)
        leaves = active & ~tir
        direction = np.where(leaves[..., None], out, direction)
        if bounce == max_bounces:
            direction = np.where(tir[..., None], reflect(d, -n2), direction)
            tir = np.zeros_like(tir)
        bounced |= tir
        d = np.where(tir[..., None], reflect(d, -n2), d)
        pos = np.where(active[..., None], nxt, pos)
        active = tir
    path = np.full(hit.shape, Path.MISS, dtype=np.int8)
    path[inside] = Path.REFRACTED
    path[inside & bounced] = Path.INTERNAL_TIR
    path[entry_tir] = Path.ENTRY_TIR
    return SphereTrace(
        hit=hit,
        entry=np.where(hit[..., None], p1, np.nan),
        n_entry=np.where(hit[..., None], n1, np.nan),
        t1=np.where(inside[..., None], t1, 0.0),
        exit=exit_pt,
        n_exit=n_exit,
        direction=normalize(direction),
        depth_front=depth_front,
        depth_back=depth_back,
        path=path,
    )
