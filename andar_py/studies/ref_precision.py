"""Reference emulators of reduced-precision arithmetic and depth storage (numpy).

These model *number formats*, not the library's shaders: a value is computed in float64 and
then rounded the way the format would store it. They are independent of the code under test
because they depend only on the format's definition (bit counts, rounding rule, encoding),
never on a shader or on andar_py.render.

Formats
-------
``fp32``  IEEE binary32 (23 explicit mantissa bits) -- highp on the SGX530 [devices.md S6].
``fp16``  IEEE binary16 (10 mantissa bits, normal exponents -14..15, max 65504) -- mediump on
          the SGX530 and the ES 2.0 minimum for mediump [devices.md S6, S10].
``fp20``  The Tegra 2 fragment ALU, "s.6.13": 1 sign, 6 exponent (bias 31), 13 mantissa bits
          [devices.md S7, inferred there]; all three fragment precisions map to it.

Depth storage
-------------
``window_depth_quantised``  a fixed-point depth buffer of ``bits`` bits (24 on the desktop and
                           the Droid, 16 on the Tegra 2 [devices.md §1]), storing GL window depth
                           (the non-linear ``0.5 (z_ndc + 1)``), round to nearest.
``pack_rgba8`` / ``unpack_rgba8``  the byte encoding of a [0, 1) value into four 8-bit channels
                           (successive ``floor(x * 255)`` digits, decoded in Horner form, as the
                           shader's depth_pack.glsl defines it), evaluated in a chosen arithmetic
                           format.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

__all__ = [
    "FORMATS",
    "PACK_MAX",
    "FloatFormat",
    "Precision",
    "linear_from_window_depth",
    "pack_rgba8",
    "round_to",
    "unpack_rgba8",
    "window_depth",
    "window_depth_quantised",
]


@dataclass(frozen=True)
class FloatFormat:
    """A binary floating-point format: ``mantissa_bits`` explicit, normal exponents ``emin..emax``.

    Values whose magnitude falls below ``2**emin`` are flushed to zero (mobile fragment ALUs of
    the period did not keep subnormals); above the largest finite value they become +-inf.
    """

    name: str
    mantissa_bits: int
    emin: int
    emax: int

    @property
    def max_value(self) -> float:
        """Largest finite value, ``(2 - 2**-m) * 2**emax``."""
        return float((2.0 - 2.0**-self.mantissa_bits) * 2.0**self.emax)

    @property
    def epsilon(self) -> float:
        """Spacing of values just above 1 (``2**-mantissa_bits``)."""
        return float(2.0**-self.mantissa_bits)


class Precision(enum.Enum):
    """The fragment precisions the precision study compares."""

    HIGHP = "highp"  # fp32
    MEDIUMP = "mediump"  # fp16
    TEGRA2 = "fp20"  # Tegra 2 s.6.13


FORMATS: dict[Precision, FloatFormat] = {
    Precision.HIGHP: FloatFormat("fp32", 23, -126, 127),
    Precision.MEDIUMP: FloatFormat("fp16", 10, -14, 15),
    Precision.TEGRA2: FloatFormat("fp20", 13, -30, 31),
}


def round_to(x: np.ndarray | float, fmt: FloatFormat) -> np.ndarray:
    """Round ``x`` to the nearest value representable in ``fmt`` (ties to even).

    Parameters
    ----------
    x : array_like of float
        Values in float64.
    fmt : FloatFormat
        Target format.

    Returns
    -------
    (same shape) float64
        The rounded values, still stored as float64. NaN stays NaN.
    """
    a = np.asarray(x, dtype=np.float64)
    with np.errstate(all="ignore"):
        frac, exp = np.frexp(a)  # a = frac * 2**exp, 0.5 <= |frac| < 1
        scale = 2.0 ** (fmt.mantissa_bits + 1)
        frac_r = np.round(frac * scale) / scale  # np.round: ties to even
        out = np.ldexp(frac_r, exp)
        tiny = np.abs(out) < 2.0**fmt.emin
        out = np.where(tiny, np.copysign(0.0, a), out)
        big = np.abs(out) > fmt.max_value
        out = np.where(big, np.copysign(np.inf, a), out)
    return np.asarray(out, dtype=np.float64)


def window_depth(z_eye: np.ndarray, near: float, far: float) -> np.ndarray:
    """GL window depth in [0, 1] of eye-space ``z_eye`` (negative in front) for a perspective
    projection with clip planes ``near`` < ``far`` (mm), depth range [0, 1].

    ``z_ndc = (f + n) / (f - n) + 2 f n / ((f - n) z_eye)``; window depth ``0.5 (z_ndc + 1)``
    (GL ES 2.0 §2.12).
    """
    z = np.asarray(z_eye, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        z_ndc = (far + near) / (far - near) + 2.0 * far * near / ((far - near) * z)
    return np.asarray(0.5 * (z_ndc + 1.0), dtype=np.float64)


def linear_from_window_depth(d: np.ndarray, near: float, far: float) -> np.ndarray:
    """Inverse of :func:`window_depth`: eye distance ``-z_eye`` (mm, > 0) of window depth ``d``."""
    zw = 2.0 * np.asarray(d, dtype=np.float64) - 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        out = 2.0 * far * near / ((far + near) - zw * (far - near))
    return np.asarray(out, dtype=np.float64)


def window_depth_quantised(z_eye: np.ndarray, near: float, far: float, bits: int) -> np.ndarray:
    """Window depth of ``z_eye`` as a ``bits``-bit fixed-point depth buffer stores it, in [0, 1].

    The ES 2.0 conversion of a depth value to fixed point is ``round(d (2**bits - 1))`` (§2.12.1).
    """
    levels = float(2**bits - 1)
    d = np.clip(window_depth(z_eye, near, far), 0.0, 1.0)
    return np.asarray(np.round(d * levels) / levels, dtype=np.float64)


PACK_MAX = 1.0 - 1.0 / 512.0  # largest packed value (exact in fp16 and FP20)


def pack_rgba8(d: np.ndarray, fmt: FloatFormat | None = None) -> np.ndarray:
    """Encode ``d`` in [0, 1) as four bytes, the way the fragment shader packs depth into RGBA8.

    The encoding (glsl_es/include/depth_pack.glsl): ``x = clamp(d, 0, PACK_MAX) * 255``, then
    four times ``byte = floor(x)``, ``x = (x - byte) * 255``; each channel stores ``byte / 255``.
    Every arithmetic step is rounded to ``fmt`` (None: exact float64); the framebuffer stores
    each channel as an 8-bit unorm (``round(c * 255) / 255``, ES 2.0 §2.1.2).

    Parameters
    ----------
    d : (...,) float64
    fmt : FloatFormat or None

    Returns
    -------
    (..., 4) float64
        Stored channel values (multiples of 1/255).
    """

    def r(v: np.ndarray) -> np.ndarray:
        return v if fmt is None else round_to(v, fmt)

    x = r(r(np.clip(np.asarray(d, dtype=np.float64), 0.0, PACK_MAX)) * 255.0)
    out = []
    for _ in range(4):
        byte = np.floor(x)
        out.append(byte)
        x = r(r(x - byte) * 255.0)
    enc = r(np.stack(out, axis=-1) / 255.0)
    # A channel that is not finite has no defined unorm conversion in ES 2.0; stored as 0.
    enc = np.where(np.isfinite(enc), enc, 0.0)
    return np.asarray(np.round(np.clip(enc, 0.0, 1.0) * 255.0) / 255.0, dtype=np.float64)


def unpack_rgba8(enc: np.ndarray, fmt: FloatFormat | None = None) -> np.ndarray:
    """Decode :func:`pack_rgba8`'s bytes in Horner form,
    ``x + (y + (z + w / 255) / 255) / 255``, each step rounded to ``fmt``."""
    e = np.asarray(enc, dtype=np.float64)

    def r(v: np.ndarray) -> np.ndarray:
        return v if fmt is None else round_to(v, fmt)

    acc = r(e[..., 3] / 255.0)
    for k in (2, 1):
        acc = r(r(e[..., k] + acc) / 255.0)
    return np.asarray(r(e[..., 0] + acc), dtype=np.float64)
