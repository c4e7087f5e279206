"""Numpy mirrors of the shader formulas in ``glsl_es/include/*.glsl`` and of GLSL built-ins.

Each function follows the GLSL text operation by operation. ``p`` selects a float format:
every intermediate result is rounded to its significand and overflows to ±inf past its
range, which is how a GPU with that precision evaluates the same expression (no fused
operations, round to nearest even).

Formats (``Precision``)
-----------------------
``FP64``  reference maths.
``FP32``  highp: IEEE single (SGX530 USSE, llvmpipe).
``FP20``  Tegra 2's fragment ALUs (Harmony, Xoom): assumed s1e6m13 — 14 significant bits,
          range about ±2^32 ([S7] in reference/devices.md says "FP20"; the split is inferred).
``FP16``  mediump as the ES 1.00 spec allows it and the Droid profile states it (16 bits:
          11 significant bits, range ±65504; the spec itself only guarantees ±2^14).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Precision:
    name: str
    bits: int  # significant bits, the implicit one included
    max_value: float

    def __str__(self) -> str:
        return self.name


FP64 = Precision("fp64", 53, float(np.finfo(np.float64).max))
FP32 = Precision("fp32", 24, float(np.finfo(np.float32).max))
FP20 = Precision("fp20", 14, 2.0**32)
FP16 = Precision("fp16", 11, 65504.0)

SAFE_EPS = 1.0e-3  # glsl_es/include/safe.glsl
PACK_MAX = 1.0 - 1.0 / 512.0  # glsl_es/include/depth_pack.glsl


def rnd(x, p: Precision = FP64) -> np.ndarray:
    """Round to ``p``'s significand (nearest even); beyond its range → ±inf."""
    a = np.asarray(x, dtype=np.float64)
    if p is FP64:
        return a.copy()
    with np.errstate(all="ignore"):
        m, e = np.frexp(a)
        r = np.ldexp(np.round(m * 2.0**p.bits) / 2.0**p.bits, e)
        return np.where(np.abs(r) > p.max_value, np.copysign(np.inf, r), r)


def _dot(a: np.ndarray, b: np.ndarray, p: Precision) -> np.ndarray:
    with np.errstate(all="ignore"):
        acc = rnd(a[..., 0] * b[..., 0], p)
        for k in range(1, a.shape[-1]):
            acc = rnd(acc + rnd(a[..., k] * b[..., k], p), p)
        return acc


def dot(a, b, p: Precision = FP64) -> np.ndarray:
    return _dot(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64), p)


def safe_normalize(v, fallback, p: Precision = FP64) -> np.ndarray:
    """safe.glsl: ``m = max |v_i|``; ``m < SAFE_EPS ? fallback : u * inversesqrt(dot(u, u))``
    with ``u = v / m``; (N, 3) → (N, 3)."""
    v = rnd(v, p)
    fb = np.broadcast_to(rnd(fallback, p), v.shape)
    m = np.max(np.abs(v), axis=-1)
    small = m < SAFE_EPS
    with np.errstate(all="ignore"):
        u = rnd(v / np.where(small, 1.0, m)[..., None], p)
        inv = rnd(1.0 / np.sqrt(dot(u, u, p)), p)
        out = rnd(u * inv[..., None], p)
    return np.where(small[..., None], fb, out)


def reflect(i, n, p: Precision = FP64) -> np.ndarray:
    """GLSL ``reflect(I, N) = I - 2 dot(N, I) N``."""
    i, n = rnd(i, p), rnd(n, p)
    d = dot(n, i, p)
    with np.errstate(all="ignore"):
        return rnd(i - rnd(rnd(2.0 * d, p)[..., None] * n, p), p)


def refract(i, n, eta, p: Precision = FP64) -> np.ndarray:
    """GLSL ``refract``: ``k = 1 - η²(1 - dot(N,I)²)``; 0 when k < 0 (total internal
    reflection), else ``η I - (η dot(N,I) + √k) N``."""
    i, n = rnd(i, p), rnd(n, p)
    eta = rnd(np.broadcast_to(np.asarray(eta, dtype=np.float64), i.shape[:-1]), p)
    d = dot(n, i, p)
    with np.errstate(all="ignore"):
        k = rnd(1.0 - rnd(rnd(eta * eta, p) * rnd(1.0 - rnd(d * d, p), p), p), p)
        s = rnd(np.sqrt(np.maximum(k, 0.0)), p)
        t = rnd(rnd(eta[..., None] * i, p) - rnd(rnd(eta * d + s, p)[..., None] * n, p), p)
    return np.where((k < 0.0)[..., None], 0.0, t)


def fresnel_schlick(cos_theta, f0, p: Precision = FP64) -> np.ndarray:
    """safe.glsl: ``F0 + (1 - F0) m^5`` with ``m = clamp(1 - cos θ, 0, 1)``."""
    c, f0 = rnd(cos_theta, p), rnd(f0, p)
    m = np.clip(rnd(1.0 - c, p), 0.0, 1.0)
    m2 = rnd(m * m, p)
    return rnd(f0 + rnd(rnd(rnd(rnd(1.0 - f0, p) * m2, p) * m2, p) * m, p), p)


def pack_depth(d, p: Precision = FP64) -> np.ndarray:
    """depth_pack.glsl ``pack_depth``: (N,) depth → (N, 4) RGBA in [0, 1) (before storage).

    ``x = clamp(d, 0, PACK_MAX) * 255``, then four times ``byte = floor(x)``,
    ``x = (x - byte) * 255``; the result is ``bytes / 255``.
    """
    hi = rnd(PACK_MAX, p)
    x = rnd(np.minimum(np.maximum(rnd(d, p), 0.0), hi) * 255.0, p)
    out = []
    with np.errstate(all="ignore"):
        for k in range(4):
            b = np.floor(x)
            out.append(b)
            if k < 3:
                x = rnd(rnd(x - b, p) * 255.0, p)
        return rnd(np.stack(out, axis=-1) / 255.0, p)


def unpack_depth(enc, p: Precision = FP64) -> np.ndarray:
    """depth_pack.glsl ``unpack_depth`` (Horner): (N, 4) RGBA → (N,) depth."""
    e = rnd(enc, p)
    with np.errstate(all="ignore"):
        acc = rnd(e[..., 2] + rnd(e[..., 3] / 255.0, p), p)
        acc = rnd(e[..., 1] + rnd(acc / 255.0, p), p)
        return rnd(e[..., 0] + rnd(acc / 255.0, p), p)


def to_rgba8(enc) -> np.ndarray:
    """What an RGBA8 colour buffer stores for shader output ``enc``: round(clamp(c)·255)."""
    return np.round(np.clip(np.asarray(enc, dtype=np.float64), 0.0, 1.0) * 255.0).astype(np.uint8)


def from_rgba8(b) -> np.ndarray:
    """What a shader samples from RGBA8 bytes: b / 255."""
    return np.asarray(b, dtype=np.float64) / 255.0
