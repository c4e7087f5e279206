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
                           (``fract(d * 255^k)`` with the carry correction, then the framebuffer's
                           round-to-nearest of each channel to k/255), evaluated in a chosen
                           arithmetic format.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

__all__ = [
    "FORMATS",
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


_SHIFT = np.array([1.0, 255.0, 65025.0, 16581375.0])
_MASK = np.array([1.0 / 255.0, 1.0 / 255.0, 1.0 / 255.0, 0.0])
_UNSHIFT = np.array([1.0, 1.0 / 255.0, 1.0 / 65025.0, 1.0 / 16581375.0])


def pack_rgba8(d: np.ndarray, fmt: FloatFormat | None = None) -> np.ndarray:
    """Encode ``d`` in [0, 1) as four bytes, the way a fragment shader packs depth into RGBA8.

    Each arithmetic step is rounded to ``fmt`` (None: exact float64), then each channel is
    stored as an 8-bit unorm (``round(c * 255) / 255``, ES 2.0 §2.1.2).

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

    dd = r(np.clip(np.asarray(d, dtype=np.float64), 0.0, 0.999999))[..., None]
    with np.errstate(invalid="ignore"):
        prod = r(dd * r(_SHIFT))
        enc = r(prod - np.floor(prod))
    carry = r(enc[..., [1, 2, 3, 3]] * _MASK)
    enc = r(enc - carry)
    # A channel that overflowed (fp16 cannot hold 255^3: the constant itself becomes inf and
    # fract(inf) is NaN) has no defined unorm conversion in ES 2.0; it is stored as 0 here.
    enc = np.where(np.isfinite(enc), enc, 0.0)
    return np.asarray(np.round(np.clip(enc, 0.0, 1.0) * 255.0) / 255.0, dtype=np.float64)


def unpack_rgba8(enc: np.ndarray, fmt: FloatFormat | None = None) -> np.ndarray:
    """Decode :func:`pack_rgba8`'s bytes: ``dot(enc, (1, 1/255, 1/255^2, 1/255^3))`` in ``fmt``."""
    e = np.asarray(enc, dtype=np.float64)
    if fmt is None:
        return np.asarray(e @ _UNSHIFT, dtype=np.float64)
    terms = round_to(e * round_to(_UNSHIFT, fmt), fmt)
    acc = terms[..., 0]
    for k in range(1, 4):
        acc = round_to(acc + terms[..., k], fmt)
    return np.asarray(acc, dtype=np.float64)
