"""ARToolKit ``.patt`` templates: reading, writing, training and matching.

File layout (``arSavePatt`` / ``arLoadPatt``, ARToolKit 2.72 ``lib/SRC/AR/arDetectMarker.c`` and
``arGetCode.c``; ARToolKit5 ``Source/ARX/AR/arPattLoad.c``): four orientation blocks, each of three
colour planes in the order **B, G, R**, each plane ``N`` rows of ``N`` integers 0..255 (grey
levels; black is small). Block ``j`` is block 0 rotated by ``90° × j`` counter-clockwise. Readers
tokenise on whitespace, so LF and CRLF files are the same; ``N`` (16 in ARToolKit 2, 16..64 in
ARToolKit5) follows from the value count ``4 × 3 × N × N``.

The template covers the marker's *interior*: the square inside a black border that takes
``border_fraction`` (0.25, ARToolKit's ``AR_PATT_RATIO = 0.5``) of the side on each side.

Matching is ARToolKit's normalised cross-correlation (``pattern_match`` in ``arGetCode.c``, AR5
``arPattGetID.c``): both the template and the sample have their mean removed and are divided by
their norm; the confidence is their dot product, in [-1, 1], maximised over the four orientations.
ARToolKit inverts both sides (``255 - v``) first, which cancels out, so it is not done here.

Two match modes (:class:`MatchMode`):

- ``COLOR`` — ARToolKit's default (``AR_TEMPLATE_MATCHING_COLOR``): the sample's three planes are
  correlated with the template's three planes. A grey sample is replicated into the three planes,
  which is exactly what AndAR did: it fed the NV21 Y plane to a MONO build of ARToolKit that still
  matched the colour templates.
- ``GRAY`` — ARToolKit's ``AR_TEMPLATE_MATCHING_MONO``: the template's planes are averaged and
  correlated with the grey sample (the 2.72 bug that skips pattern 0 in this branch is not
  reproduced).

**Default: GRAY.** Printed ARToolKit markers are black and white and AndAR never saw colour
(its detector only read the Y plane), so colour carries no identity. The shipped templates were
trained under tinted light (``patt.hiro``'s white is bluish); colour correlation counts that
tint as mismatch against a camera with a different white balance, while grey correlation is
unaffected by it. Grey matching also costs a third. For a grey sample and a colour template the
COLOR confidence equals the GRAY one times ``sqrt(3 Σ m²) / sqrt(Σ_c Σ t_c²) <= 1`` (m the plane
mean): the same ranking, deflated by the template's colourfulness.
"""

from __future__ import annotations

import enum
import functools
import os
import re
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from .. import limits
from .._io import as_path, brief, read_limited, write_bytes_atomic
from ..errors import ConfigError, FormatError

__all__ = [
    "BORDER_FRACTION",
    "DEFAULT_MATCH_MODE",
    "MAX_RESOLUTION",
    "MIN_CONTRAST",
    "MIN_RESOLUTION",
    "MatchMode",
    "Pattern",
    "interior_grid",
    "normalize_samples",
]

MIN_RESOLUTION = 16  # template cells per side (ARToolKit AR_PATT_SIZE1)
MAX_RESOLUTION = 64  # template cells per side (ARToolKit5 AR_PATT_SIZE1_MAX)
BORDER_FRACTION = 0.25  # black border width / marker side, per side (AR_PATT_RATIO 0.5)
MIN_CONTRAST = 15.0  # grey levels: std per value below this is "no pattern" (AR5 CONTRAST_THRESH1)
SUPERSAMPLE = 4  # samples per template cell per axis when training from an image

_WS = re.compile(rb"\S+")


class MatchMode(enum.Enum):
    """How a sample is correlated with a template (see the module docstring)."""

    COLOR = "color"
    GRAY = "gray"


DEFAULT_MATCH_MODE = MatchMode.GRAY


def _mode(mode: MatchMode | str) -> MatchMode:
    if isinstance(mode, MatchMode):
        return mode
    try:
        return MatchMode(str(mode).lower())
    except ValueError:
        raise ConfigError(
            f"unknown match mode {mode!r}; expected one of {[m.value for m in MatchMode]}"
        ) from None


def interior_grid(
    resolution: int, border_fraction: float = BORDER_FRACTION, supersample: int = SUPERSAMPLE
) -> np.ndarray:
    """Unit-square sample points covering the marker interior, ``supersample²`` per cell.

    The marker square is ``[0, 1]²`` with ``(0, 0)`` its printed top-left corner, u right, v down.
    Like ``arGetPatt`` (``arGetCode.c``), sample ``(i + 0.5) / n`` of the interior region.

    Returns
    -------
    (resolution * supersample, resolution * supersample, 2) float64
        ``[..., 0]`` = u, ``[..., 1]`` = v; row index follows v.
    """
    n = resolution * supersample
    t = border_fraction + (1.0 - 2.0 * border_fraction) * (np.arange(n) + 0.5) / n
    u, v = np.meshgrid(t, t)
    return np.stack([u, v], axis=-1)


def bin_average(samples: np.ndarray, resolution: int, supersample: int) -> np.ndarray:
    """Average ``(R*s, R*s[, C])`` samples into ``(R, R[, C])`` cells (float64)."""
    s = supersample
    a = np.asarray(samples, dtype=np.float64)
    if a.ndim == 2:
        return a.reshape(resolution, s, resolution, s).mean(axis=(1, 3))
    return a.reshape(resolution, s, resolution, s, a.shape[2]).mean(axis=(1, 3))


def normalize_samples(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Zero-mean, unit-norm rows (the normalisation of ``pattern_match``).

    Parameters
    ----------
    values : (M, D) float
        One flattened sample or template per row.

    Returns
    -------
    unit : (M, D) float64
        ``(v - mean) / ||v - mean||``; rows with zero power stay zero.
    std : (M,) float64
        Standard deviation per value (grey levels), the contrast ARToolKit5 tests against 15.
    """
    v = np.asarray(values, dtype=np.float64)
    v = v - v.mean(axis=1, keepdims=True)
    power = np.sqrt(np.einsum("ij,ij->i", v, v))
    safe = np.where(power > 0.0, power, 1.0)
    return v / safe[:, None], power / np.sqrt(v.shape[1])


@dataclass(frozen=True, eq=False)
class Pattern:
    """A square-marker template, as stored in an ARToolKit ``.patt`` file.

    Parameters
    ----------
    data : (4, 3, N, N) uint8
        Orientation (block ``j`` = block 0 rotated 90°·j counter-clockwise), colour plane
        (B, G, R, ARToolKit's order), row, column. Grey levels; black is small.
    source : str
        Where it came from (a file name or ``"<image>"``), for messages.
    """

    data: np.ndarray
    source: str = "<pattern>"

    def __post_init__(self) -> None:
        d = np.asarray(self.data)
        if (
            d.ndim != 4
            or d.shape[:2] != (4, 3)
            or d.shape[2] != d.shape[3]
            or not MIN_RESOLUTION <= d.shape[2] <= MAX_RESOLUTION
        ):
            raise FormatError(
                f"pattern {self.source!r}: data must be (4, 3, N, N) with N in "
                f"{MIN_RESOLUTION}..{MAX_RESOLUTION}, got shape {d.shape!r}"
            )
        if d.dtype != np.uint8:
            if not np.all(np.isfinite(d)) or d.min() < 0 or d.max() > 255:
                raise FormatError(f"pattern {self.source!r}: values must be 0..255")
            d = np.rint(d).astype(np.uint8)
        d = np.ascontiguousarray(d)
        d.setflags(write=False)
        object.__setattr__(self, "data", d)

    # ------------------------------------------------------------------ properties
    @property
    def resolution(self) -> int:
        """Cells per side ``N`` (16 for classic ARToolKit files)."""
        return int(self.data.shape[2])

    def image(self, orientation: int = 0) -> np.ndarray:
        """The template of one orientation (an int, taken modulo 4: 0..3 are the ARToolKit
        orientations) as an image, (N, N, 3) uint8 BGR."""
        if isinstance(orientation, bool) or not isinstance(orientation, (int, np.integer)):
            raise ConfigError(
                f"Pattern.image: orientation must be an int 0..3, got "
                f"{type(orientation).__name__} {brief(orientation)}",
                key="orientation",
                value=orientation,
            )
        return np.ascontiguousarray(self.data[int(orientation) % 4].transpose(1, 2, 0))

    @functools.cached_property
    def _templates(self) -> dict[MatchMode, np.ndarray]:
        color = self.data.reshape(4, -1).astype(np.float64)
        gray = self.data.astype(np.float64).mean(axis=1).reshape(4, -1)
        return {
            MatchMode.COLOR: normalize_samples(color)[0],
            MatchMode.GRAY: normalize_samples(gray)[0],
        }

    def templates(self, mode: MatchMode | str = DEFAULT_MATCH_MODE) -> np.ndarray:
        """Normalised templates, one row per orientation.

        Returns
        -------
        (4, D) float64
            ``D = 3 N²`` (COLOR, planes B, G, R, each row-major) or ``N²`` (GRAY).
        """
        return self._templates[_mode(mode)]

    # ------------------------------------------------------------------ matching
    def match(
        self, sample: np.ndarray, mode: MatchMode | str = DEFAULT_MATCH_MODE
    ) -> tuple[float, int]:
        """Correlate a sampled marker interior with this template over the four orientations.

        Port of ``pattern_match`` (ARToolKit 2.72 ``lib/SRC/AR/arGetCode.c``).

        Parameters
        ----------
        sample : (N, N) or (N, N, 3) uint8 or float
            The interior, grey or BGR, with the candidate's first corner at the top-left.
        mode : MatchMode or {"gray", "color"}

        Returns
        -------
        confidence : float
            Normalised correlation in [-1, 1]; -1 for a flat sample (ARToolKit's ``cf = -1``).
        orientation : int
            ``j`` such that the sample looks like block ``j``: the printed top-left corner is the
            candidate's corner ``(4 - j) % 4`` (``arGetTransMat``'s ``vertex[(4 - dir) % 4]``).
        """
        m = _mode(mode)
        vec = self.sample_vector(sample, m)
        unit, std = normalize_samples(vec[None, :])
        if std[0] == 0.0:
            return -1.0, 0
        scores = self.templates(m) @ unit[0]
        j = int(np.argmax(scores))
        return float(scores[j]), j

    def sample_vector(self, sample: np.ndarray, mode: MatchMode | str) -> np.ndarray:
        """Flatten a sample into the layout :meth:`templates` uses (float64 vector)."""
        m = _mode(mode)
        s = np.asarray(sample, dtype=np.float64)
        n = self.resolution
        if s.shape not in ((n, n), (n, n, 3), (n, n, 1)):
            raise ConfigError(
                f"sample for pattern {self.source!r} must be ({n}, {n}) or ({n}, {n}, 3), "
                f"got shape {s.shape!r}"
            )
        if s.shape == (n, n, 1):
            s = s.reshape(n, n)
        if m is MatchMode.GRAY:
            return (s.mean(axis=2) if s.ndim == 3 else s).reshape(-1)
        if s.ndim == 2:
            s = np.repeat(s[..., None], 3, axis=2)
        return s.transpose(2, 0, 1).reshape(-1)

    # ------------------------------------------------------------------ training
    @classmethod
    def from_image(
        cls,
        image: np.ndarray,
        resolution: int = MIN_RESOLUTION,
        border_fraction: float = BORDER_FRACTION,
        *,
        source: str = "<image>",
    ) -> Pattern:
        """Train a template from a frontal image of the whole marker (black border included).

        Like ``arSavePatt``: the interior (inside ``border_fraction`` of the side on each side) is
        averaged into ``resolution²`` cells; the four orientations are its 90° rotations.

        Parameters
        ----------
        image : (H, W), (H, W, 3) or (H, W, 4) uint8
            Grey, BGR or BGRA (alpha ignored); the image spans the marker square exactly.
        resolution : int
            Cells per side, 16..64.
        border_fraction : float
            Border width / side, in (0, 0.5).
        """
        img = np.asarray(image)
        if img.dtype != np.uint8 or img.ndim not in (2, 3) or img.size == 0:
            raise ConfigError(
                f"marker image must be (H, W[, 3|4]) uint8, got shape {img.shape!r} "
                f"dtype {img.dtype!s}"
            )
        if img.ndim == 3:
            if img.shape[2] == 4:
                img = img[..., :3]
            elif img.shape[2] == 1:
                img = img[..., 0]
            elif img.shape[2] != 3:
                raise ConfigError(f"marker image must have 1, 3 or 4 channels, got {img.shape!r}")
        if not isinstance(resolution, (int, np.integer)) or not (
            MIN_RESOLUTION <= resolution <= MAX_RESOLUTION
        ):
            raise ConfigError(
                f"resolution must be an integer {MIN_RESOLUTION}..{MAX_RESOLUTION}, "
                f"got {resolution!r}"
            )
        try:
            bf_ok = 0.0 < float(border_fraction) < 0.5
        except (TypeError, ValueError):
            bf_ok = False
        if not bf_ok:
            raise ConfigError(f"border_fraction must be in (0, 0.5), got {border_fraction!r}")
        h, w = img.shape[:2]
        grid = interior_grid(int(resolution), float(border_fraction), SUPERSAMPLE)
        # Unit square → image: the image spans the square, pixel centres at integers.
        mx = (grid[..., 0] * w - 0.5).astype(np.float32)
        my = (grid[..., 1] * h - 0.5).astype(np.float32)
        warped = cv2.remap(
            np.ascontiguousarray(img), mx, my, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE
        )
        cells = bin_average(warped, int(resolution), SUPERSAMPLE)
        if cells.ndim == 2:
            cells = np.repeat(cells[..., None], 3, axis=2)
        planes = np.rint(cells).clip(0, 255).astype(np.uint8).transpose(2, 0, 1)  # (3, N, N)
        blocks = np.stack([np.rot90(planes, j, axes=(1, 2)) for j in range(4)])
        return cls(blocks, source=source)

    # ------------------------------------------------------------------ file I/O
    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Pattern:
        """Read an ARToolKit ``.patt`` file (LF or CRLF, N = 16..64 from the value count).

        Raises
        ------
        FormatError
            Unreadable file, a non-integer or out-of-range value (names the line), or a value
            count that is not ``12 N²`` for N in 16..64.
        """
        p = as_path(path, what="pattern file", key="path")
        raw = read_limited(
            p,
            what="pattern file",
            limit=limits.MAX_PATTERN_FILE_BYTES,
            limit_name="MAX_PATTERN_FILE_BYTES",
        )
        return cls.parse(raw, source=str(p))

    @classmethod
    def parse(cls, text: bytes | str, *, source: str = "<text>") -> Pattern:
        """Parse the text of a ``.patt`` file (see :meth:`load`)."""
        if not isinstance(text, (str, bytes, bytearray, memoryview)):
            raise ConfigError(
                f"Pattern.parse: text must be the str or bytes of a .patt file, got "
                f"{type(text).__name__} {brief(text)}",
                key="text",
                value=text,
            )
        raw = text.encode("utf-8") if isinstance(text, str) else bytes(text)
        tokens = _WS.findall(raw)
        try:
            values = np.array(tokens, dtype=np.int64) if tokens else np.zeros(0, np.int64)
        except (ValueError, OverflowError):
            values = None
        if values is None or values.size != len(tokens):
            for tok_start in _WS.finditer(raw):
                tok = tok_start.group()
                line = raw.count(b"\n", 0, tok_start.start()) + 1
                text = tok.decode("utf-8", "replace")
                if not re.fullmatch(rb"[+-]?[0-9]+", tok):
                    raise FormatError(
                        f"pattern file {source!r}, line {line}: value {text[:40]!r} is not an "
                        "integer"
                    ) from None
                if not 0 <= int(tok) <= 255:
                    raise FormatError(
                        f"pattern file {source!r}, line {line}: value {text[:40]} is outside 0..255"
                    ) from None
            raise FormatError(f"pattern file {source!r}: unreadable values")  # pragma: no cover
        bad = np.flatnonzero((values < 0) | (values > 255))
        if bad.size:
            k = int(bad[0])
            m = list(_WS.finditer(raw))[k]
            line = raw.count(b"\n", 0, m.start()) + 1
            raise FormatError(
                f"pattern file {source!r}, line {line}: value {int(values[k])!r} is outside 0..255"
            )
        n = values.size
        side = round(float(np.sqrt(n / 12.0))) if n else 0
        if n == 0 or 12 * side * side != n or not MIN_RESOLUTION <= side <= MAX_RESOLUTION:
            lines = raw.count(b"\n") + (0 if raw.endswith(b"\n") else 1)
            raise FormatError(
                f"pattern file {source!r}: {n} values in {lines} lines; a pattern holds "
                f"4 orientations × 3 colour planes × N × N values with N from {MIN_RESOLUTION} "
                f"to {MAX_RESOLUTION} (3072 for 16×16) — truncated or not a .patt file?"
            )
        return cls(values.reshape(4, 3, side, side).astype(np.uint8), source=source)

    def to_text(self, line_ending: str = "\n") -> str:
        """The ``.patt`` text: ``%4d`` values, a row per line, a blank line after each block."""
        if line_ending not in ("\n", "\r\n"):
            raise ConfigError(f"line_ending must be '\\n' or '\\r\\n', got {line_ending!r}")
        out: list[str] = []
        for block in self.data:
            for plane in block:
                out.extend("".join(f"{int(v):4d}" for v in row) for row in plane)
            out.append("")
        return line_ending.join(out) + line_ending

    def save(self, path: str | os.PathLike[str], *, line_ending: str = "\n") -> Path:
        """Write the pattern as an ARToolKit ``.patt`` file, atomically; returns the path."""
        return write_bytes_atomic(path, self.to_text(line_ending).encode("ascii"))

    def __repr__(self) -> str:
        return f"Pattern(source={self.source!r}, resolution={self.resolution})"
