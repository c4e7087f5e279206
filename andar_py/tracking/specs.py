"""What to track: :class:`MarkerSpec`, the ``NAME=PATT[:SIZE_MM]`` syntax, the size range.

``NAME=PATT[:SIZE_MM]`` is the one syntax of ``--marker`` (``andar track``, ``andar render``,
``andar bundle``), parsed by :func:`parse_marker`:

- ``NAME`` — letters, digits, ``_``, ``-`` and ``.`` (it names the marker in JSON output and
  its pattern file in a bundle), not starting with ``.`` or ``-``;
- ``PATT`` — the ``.patt`` file (it may contain ``:`` itself, e.g. ``C:/markers/x.patt``);
- ``SIZE_MM`` — optional, the printed side in millimetres, black border included: the text
  after the last ``:`` when it is a decimal number; it must lie in
  :data:`~andar_py.limits.MIN_MARKER_SIZE_MM` .. :data:`~andar_py.limits.MAX_MARKER_SIZE_MM`.
  Without it, :data:`~andar_py.limits.DEFAULT_MARKER_SIZE_MM` (80 mm, AndAR's markers).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._io import brief
from ..errors import ConfigError
from ..limits import DEFAULT_MARKER_SIZE_MM, MAX_MARKER_SIZE_MM, MIN_MARKER_SIZE_MM
from .patterns import Pattern

__all__ = [
    "DEFAULT_MARKER_SIZE_MM",
    "MarkerArg",
    "MarkerSpec",
    "marker_size_mm",
    "parse_marker",
]

_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*\Z")
# A decimal number as a user types a size: 80, 80.5, .5, 8e1 (no "inf", "nan", "1_000").
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\Z")
_NON_FINITE = {"inf", "+inf", "-inf", "infinity", "+infinity", "-infinity", "nan", "+nan", "-nan"}


def marker_size_mm(value: Any, where: str, key: str = "size") -> float:
    """``value`` as a marker side in mm, within the documented range.

    Parameters
    ----------
    value : number or str
        The side, mm.
    where : str
        What the error message names first (``"marker 'hiro'"``, ``"--marker 'k=p:5'"``).
    key : str
        The name of the value in the message (``"size"``, ``"size_mm"``).

    Raises
    ------
    ConfigError
        Not a finite number, not > 0, or outside ``MIN_MARKER_SIZE_MM`` ..
        ``MAX_MARKER_SIZE_MM`` (the message names the limit).
    """
    size = math.nan
    if not isinstance(value, bool):
        try:
            size = float(value)
        except (TypeError, ValueError, OverflowError):
            size = math.nan
    if math.isnan(size) or size <= 0.0:
        raise ConfigError(f"{where}: {key} must be > 0 mm, got {brief(value)}", value=value)
    if not MIN_MARKER_SIZE_MM <= size <= MAX_MARKER_SIZE_MM:
        raise ConfigError(
            f"{where}: {key} {brief(value)} is outside {MIN_MARKER_SIZE_MM:g}.."
            f"{MAX_MARKER_SIZE_MM:g} mm (andar_py.limits.MIN_MARKER_SIZE_MM .. "
            "MAX_MARKER_SIZE_MM)",
            value=value,
        )
    return size


@dataclass(frozen=True)
class MarkerArg:
    """A parsed ``NAME=PATT[:SIZE_MM]``: name, pattern file, printed side (mm)."""

    name: str
    pattern: Path
    size_mm: float = DEFAULT_MARKER_SIZE_MM


def parse_marker(text: str, *, option: str = "--marker") -> MarkerArg:
    """``NAME=PATT[:SIZE_MM]`` → :class:`MarkerArg` (the rules are in the module docstring).

    Parameters
    ----------
    text : str
    option : str
        The option named in error messages.

    Raises
    ------
    ConfigError
        No ``=``, an empty or unsafe name, an empty pattern, a size that is not a number of
        millimetres or is out of range.
    """
    if not isinstance(text, str):
        raise ConfigError(f"{option} must be NAME=PATT[:SIZE_MM], got {brief(text)}")
    name, sep, rest = text.partition("=")
    if not sep or not name or not rest:
        raise ConfigError(f"{option} must be NAME=PATT[:SIZE_MM], got {brief(text)}", value=text)
    where = f"{option} {brief(text)}"
    if not _NAME.match(name):
        raise ConfigError(
            f"{where}: marker name {brief(name)} must be letters, digits, '_', '-', '.' "
            "(a file name)",
            value=name,
        )
    path, colon, tail = rest.rpartition(":")
    size = DEFAULT_MARKER_SIZE_MM
    if colon and path and (_NUMBER.match(tail) or tail.lower() in _NON_FINITE):
        size = marker_size_mm(tail, where)  # "inf", "nan" and 1e400 are refused there
    elif colon and path and tail[:1].isdigit():
        # "80mm", "8O": meant as a size, not part of the file name.
        raise ConfigError(f"{where}: size {brief(tail)} is not a number of millimetres", value=tail)
    else:
        path = rest
    return MarkerArg(name, Path(path), size)


@dataclass(frozen=True)
class MarkerSpec:
    """A marker to track.

    Parameters
    ----------
    name : str
        Its name in results and JSON.
    pattern : Pattern
        The template of its interior.
    size_mm : float
        Side of the whole square (black border included), mm, within
        ``andar_py.limits.MIN_MARKER_SIZE_MM`` .. ``MAX_MARKER_SIZE_MM``; default
        ``DEFAULT_MARKER_SIZE_MM`` (80, AndAR's samples).
    """

    name: str
    pattern: Pattern
    size_mm: float = DEFAULT_MARKER_SIZE_MM

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ConfigError(f"marker name must be a non-empty string, got {brief(self.name)}")
        if not isinstance(self.pattern, Pattern):
            raise ConfigError(
                f"marker {brief(self.name)}: pattern must be a Pattern, "
                f"got {type(self.pattern).__name__}"
            )
        size = marker_size_mm(self.size_mm, f"marker {brief(self.name)}", "size_mm")
        object.__setattr__(self, "size_mm", size)
