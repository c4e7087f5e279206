"""The reflection and refraction shaders' arithmetic, modelled in numpy at a chosen precision.

This is the *approximation under study*, not a reference: it re-evaluates the math of
``glsl_es/reflection.frag`` and ``glsl_es/refraction.frag`` (Wyman 2005) on exact inputs -- the
analytic sphere's positions and normals, back-face maps made by ray casting the analytic sphere
-- so that the only errors left are those of the approximation itself (thickness estimate,
back-normal lookup) and of whatever is injected on purpose: a number format (each operation
rounded by :func:`andar_py.studies.ref_precision.round_to`), 8-bit normal storage, or a depth
storage mode. Its results are always compared against the independent references in
:mod:`.ref_optics` (exact reflection, exact two-interface trace), never against itself.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .ref_optics import normalize, sphere_entry
from .ref_precision import FloatFormat, round_to

__all__ = ["Arith", "BackMaps", "back_maps", "reflect_model", "refract_model"]

SAFE_EPS = 1.0e-3  # glsl_es/include/safe.glsl: largest component below which a vector is zero


def fragment_units_per_mm() -> float:
    """The length unit of the object shaders' varyings per mm (object.vert: dm, 0.01)."""
    from ..render.constants import FRAGMENT_UNITS_PER_MM

    return float(FRAGMENT_UNITS_PER_MM)


class Arith:
    """Vector arithmetic with every result rounded to ``fmt`` (None: float64)."""

    def __init__(self, fmt: FloatFormat | None) -> None:
        self.fmt = fmt

    def r(self, x: np.ndarray | float) -> np.ndarray:
        a = np.asarray(x, dtype=np.float64)
        return a if self.fmt is None else round_to(a, self.fmt)

    def dot(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        p = self.r(a * b)
        acc = p[..., 0]
        for k in range(1, p.shape[-1]):
            acc = self.r(acc + p[..., k])
        return acc

    def normalize(self, v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
        """safe.glsl's safe_normalize: ``u = v / max|v_i|``, ``u * inversesqrt(dot(u, u))``, or
        ``fallback`` when the largest component is below ``SAFE_EPS``."""
        m = self.r(np.max(np.abs(v), axis=-1))
        short = ~(m >= SAFE_EPS)
        with np.errstate(divide="ignore", invalid="ignore"):
            u = self.r(v / np.where(short, 1.0, m)[..., None])
            inv = self.r(1.0 / np.sqrt(self.dot(u, u)))
            out = self.r(u * inv[..., None])
        return np.where(short[..., None], fallback, out)

    def reflect(self, i: np.ndarray, n: np.ndarray) -> np.ndarray:
        d = self.dot(n, i)
        return self.r(i - self.r(self.r(2.0 * d)[..., None] * n))

    def refract(self, i: np.ndarray, n: np.ndarray, eta: float) -> np.ndarray:
        e = float(self.r(eta))
        d = self.dot(n, i)
        k = self.r(1.0 - self.r(e * e * self.r(1.0 - self.r(d * d))))
        with np.errstate(invalid="ignore"):
            root = self.r(np.sqrt(np.maximum(k, 0.0)))
        t = self.r(self.r(e * i) - self.r(self.r(self.r(e * d) + root)[..., None] * n))
        return np.where((k < 0.0)[..., None], 0.0, t)

    def matvec(self, m: np.ndarray, v: np.ndarray) -> np.ndarray:
        mm = self.r(m)
        return np.stack([self.dot(v, np.broadcast_to(mm[i], v.shape)) for i in range(3)], -1)


def reflect_model(
    arith: Arith, eye_pos: np.ndarray, eye_normal: np.ndarray, env_from_eye: np.ndarray
) -> np.ndarray:
    """reflection.frag's lookup direction for ``eye_pos`` (mm) and ``eye_normal`` (N, 3); the
    position is handed over in the shaders' varying unit (:func:`fragment_units_per_mm`)."""
    pos = arith.r(eye_pos * fragment_units_per_mm())
    nrm = arith.r(eye_normal)
    view = arith.normalize(pos, np.array([0.0, 0.0, -1.0]))
    n = arith.normalize(nrm, -view)
    return arith.matvec(env_from_eye, arith.reflect(view, n))


@dataclass(frozen=True)
class BackMaps:
    """What the back-face pass leaves for the front pass, per pixel (image rows, top first).

    ``normal``: (H, W, 3) outward back-surface normal; ``distance``: (H, W) eye distance -z of
    the back surface, mm; ``covered``: (H, W) bool.
    """

    normal: np.ndarray
    distance: np.ndarray
    covered: np.ndarray


def back_maps(dirs: np.ndarray, centre: np.ndarray, radius: float) -> BackMaps:
    """Ray-cast back-face maps of the analytic sphere: the far intersection of each eye ray."""
    _, hit = sphere_entry(np.zeros(3), dirs, centre, radius)
    oc = -centre
    b = np.sum(dirs * oc, axis=-1)
    c = float(oc @ oc) - radius * radius
    t_far = -b + np.sqrt(np.maximum(b * b - c, 0.0))
    p = dirs * t_far[..., None]
    return BackMaps(normalize(p - centre), np.where(hit, -p[..., 2], np.nan), hit)


def refract_model(
    arith: Arith,
    eye_pos: np.ndarray,
    eye_normal: np.ndarray,
    pixels: np.ndarray,
    back: BackMaps,
    decode_distance: Callable[[np.ndarray], np.ndarray],
    projection: np.ndarray,
    size: tuple[int, int],
    eta: float,
    *,
    thickness_n: np.ndarray | None = None,
    normal_bits: int | None = 8,
) -> tuple[np.ndarray, np.ndarray]:
    """refraction.frag's exit direction (eye space) for fragments at ``pixels`` (N, 2) int.

    ``decode_distance(distance)`` returns what the shader reads back as the back surface's eye
    distance in mm (storage mode applied). Positions, distances and ``thickness_n`` (mm) are
    converted to the shader's varying unit before any rounding. ``thickness_n`` (N,) switches
    on Wyman's d_V / d_N blend. Back normals are stored as ``0.5 n + 0.5`` in
    ``normal_bits``-bit channels (None: exact).

    Returns
    -------
    exit_dir : (N, 3) float64
    exit_tir : (N,) bool
        The exit refraction was total internal reflection (fallback: reflect about -N2).
    """
    w_img, h_img = size
    units = fragment_units_per_mm()  # lengths in the shader's varying unit (dm)
    pos = arith.r(eye_pos * units)
    view = arith.normalize(pos, np.array([0.0, 0.0, -1.0]))
    n1 = arith.normalize(arith.r(eye_normal), -view)
    reflected = arith.reflect(view, n1)
    t1 = arith.refract(view, n1, 1.0 / eta)
    entry_tir = np.sum(t1 * t1, axis=-1) < 0.5
    px, py = pixels[:, 0], pixels[:, 1]
    covered_here = back.covered[py, px]
    dist_here = arith.r(decode_distance(np.where(covered_here, back.distance[py, px], 0.0)) * units)
    thickness = arith.r(dist_here + pos[:, 2])
    d = arith.r(thickness / np.maximum(-view[:, 2], 0.05))
    if thickness_n is not None:
        cos_i = np.clip(arith.dot(-view, n1), 0.0, 1.0)
        cos_t = np.clip(arith.dot(t1, -n1), 0.0, 1.0)
        theta_i = arith.r(np.arccos(cos_i))
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(theta_i > 1.0e-2, arith.r(np.arccos(cos_t) / theta_i), 1.0 / eta)
        d = arith.r(arith.r(ratio * d) + arith.r((1.0 - ratio) * arith.r(thickness_n * units)))
    p2 = arith.r(pos + arith.r(d[:, None] * t1))
    clip = p2 @ projection[[0, 1, 3], :3].T
    w = clip[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (clip[:, 0] / w + 1.0) * 0.5 * w_img - 0.5
        v = (1.0 - clip[:, 1] / w) * 0.5 * h_img - 0.5
    on = (w > 1.0e-3) & (u >= -0.5) & (u <= w_img - 0.5) & (v >= -0.5) & (v <= h_img - 0.5)
    iu = np.clip(np.nan_to_num(np.round(u)), 0, w_img - 1).astype(np.int64)
    iv = np.clip(np.nan_to_num(np.round(v)), 0, h_img - 1).astype(np.int64)
    hit2 = on & back.covered[iv, iu]
    n2 = back.normal[iv, iu]
    if normal_bits is not None:
        levels = float(2**normal_bits - 1)
        n2 = (np.round((0.5 * n2 + 0.5) * levels) / levels) * 2.0 - 1.0
    n2 = arith.normalize(arith.r(n2), -t1)
    t2 = arith.refract(t1, -n2, eta)
    exit_tir = np.sum(t2 * t2, axis=-1) < 0.5
    out2 = np.where(exit_tir[:, None], arith.reflect(t1, -n2), t2)
    thin = ~covered_here | ~(thickness > 1.0e-3)
    out = np.where(hit2[:, None], out2, t1)
    out = np.where(thin[:, None], view, out)
    out = np.where(entry_tir[:, None], reflected, out)
    return normalize(out), exit_tir & hit2 & ~thin & ~entry_tir
