"""Typed access to one mapping of a scene file, reporting errors by key path.

Every error is a :class:`~andar_py.errors.SceneError` whose message reads
``scene.yaml: objects[1].material.eta: expected a number > 0, got 'glass'`` and whose fields
carry the same facts for machines: ``path`` (the scene file, when there is one), ``key`` (the
key path) and ``value`` (the offending value). Values are quoted with
:func:`andar_py._io.brief`, so an alias graph or a numpy scalar never turns into a megabyte of
text or ``np.float64(...)``.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from typing import Any, NoReturn

from .._io import brief
from ..errors import SceneError

__all__ = ["Reader", "tname"]

_UNSET: Any = object()  # ``value`` not given (None is a value a scene can hold)


def tname(v: Any) -> str:
    """The type name a message shows for ``v`` (``str``, ``int``, ``NoneType``, ...)."""
    return type(v).__name__


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_finite_number(v: Any) -> bool:
    """A real number a float holds: not a bool, NaN, infinity or an int beyond 1.8e308.

    ``math.isfinite`` raises OverflowError for such an int, which YAML reads from a long
    run of digits (``radius: 1000...0``); it must be refused like any other bad value.
    """
    if not _is_number(v):
        return False
    try:
        return math.isfinite(v)
    except OverflowError:
        return False


class Reader:
    """One mapping of a scene at key path ``path``; rejects keys nobody asked for.

    Parameters
    ----------
    data : Any
        The mapping (anything else is refused at once).
    path : str
        Its key path, ``""`` for the top level.
    source : str
        What every message starts with: the file name, ``<dict>`` or ``<bundled:name>``.
    file : str, optional
        The scene file, for the errors' ``path`` field (None when the scene is not a file).
    """

    def __init__(self, data: Any, path: str, source: str, file: str | None = None) -> None:
        self.path = path
        self.source = source
        self.file = file
        if not isinstance(data, Mapping):
            self.fail(f"expected a mapping, got {tname(data)} {brief(data)}", value=data)
        self.data = data
        self.used: set[str] = set()

    def key(self, k: str) -> str:
        """The key path of ``k`` inside this mapping."""
        return f"{self.path}.{k}" if self.path else k

    def error(self, msg: str, key: str | None = None, value: Any = _UNSET) -> SceneError:
        """The SceneError for ``msg`` about key ``key`` (this mapping itself when None)."""
        where = self.key(key) if key is not None else (self.path or "<top>")
        return SceneError(
            f"{self.source}: {where}: {msg}",
            path=self.file,
            key=where,
            value=None if value is _UNSET else value,
        )

    def fail(self, msg: str, key: str | None = None, value: Any = _UNSET) -> NoReturn:
        raise self.error(msg, key, value)

    def child_reader(self, data: Any, k: str) -> Reader:
        """A Reader for ``data`` found under key ``k`` (which need not be in this mapping)."""
        return Reader(data, self.key(k), self.source, self.file)

    def get(self, k: str, default: Any = None) -> Any:
        self.used.add(k)
        return self.data.get(k, default)

    def has(self, k: str) -> bool:
        return k in self.data

    def number(
        self,
        k: str,
        default: float,
        *,
        lo: float | None = None,
        lo_open: bool = False,
        hi: float | None = None,
        limit: str | None = None,
    ) -> float:
        """A finite real number, ``>= lo`` (``> lo`` when ``lo_open``) and ``<= hi``.

        ``limit`` names the :mod:`andar_py.limits` constant ``hi`` comes from, for the message.
        """
        v = self.get(k, default)
        if not _is_finite_number(v):
            self.fail(f"expected a finite number, got {tname(v)} {brief(v)}", k, v)
        if lo is not None and (v < lo or (lo_open and v == lo)):
            self.fail(f"expected a number {'>' if lo_open else '>='} {lo}, got {brief(v)}", k, v)
        if hi is not None and v > hi:
            named = f" (andar_py.limits.{limit})" if limit else ""
            self.fail(f"expected a number <= {hi:g}{named}, got {brief(v)}", k, v)
        return float(v)

    def integer(self, k: str, default: int, lo: int, hi: int) -> int:
        v = self.get(k, default)
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(f"expected an integer, got {tname(v)} {brief(v)}", k, v)
        if not lo <= v <= hi:
            self.fail(f"expected an integer in [{lo}, {hi}], got {brief(v)}", k, v)
        return int(v)

    def boolean(self, k: str, default: bool) -> bool:
        v = self.get(k, default)
        if not isinstance(v, bool):
            self.fail(f"expected true or false, got {tname(v)} {brief(v)}", k, v)
        return bool(v)

    def string(self, k: str, default: str | None = None) -> str:
        v = self.get(k, default)
        if not isinstance(v, str) or not v:
            self.fail(f"expected a non-empty string, got {tname(v)} {brief(v)}", k, v)
        return str(v)

    def choice(self, k: str, enum_type: type[enum.Enum], default: enum.Enum) -> Any:
        v = self.get(k, default.value)
        for member in enum_type:
            if member.value == v:
                return member
        self.fail(f"expected one of {[m.value for m in enum_type]}, got {brief(v)}", k, v)

    def vector(self, k: str, default: tuple[float, ...], n: int = 3) -> tuple[float, ...]:
        """``n`` finite numbers (a single number too for ``scale``, meaning all three)."""
        v = self.get(k, default)
        if _is_number(v) and n == 3 and k == "scale":
            v = [v, v, v]
        if (
            not isinstance(v, (list, tuple))
            or len(v) != n
            or not all(_is_finite_number(x) for x in v)
        ):
            self.fail(f"expected a list of {n} finite numbers, got {brief(v)}", k, v)
        return tuple(float(x) for x in v)

    def color(self, k: str, default: tuple[float, float, float]) -> tuple[float, float, float]:
        """``[r, g, b]`` in 0..1 or ``"#rrggbb"``."""
        v = self.get(k, default)
        if isinstance(v, str) and len(v) == 7 and v.startswith("#"):
            try:
                return tuple(int(v[i : i + 2], 16) / 255.0 for i in (1, 3, 5))  # type: ignore[return-value]
            except ValueError:
                pass
        if (
            isinstance(v, (list, tuple))
            and len(v) == 3
            and all(_is_number(x) for x in v)
            and all(0.0 <= x <= 1.0 for x in v)
        ):
            return (float(v[0]), float(v[1]), float(v[2]))
        self.fail(f"expected [r, g, b] in 0..1 or '#rrggbb', got {brief(v)}", k, v)

    def child(self, k: str) -> Reader:
        """The mapping under key ``k`` (an empty one when absent)."""
        return self.child_reader(self.get(k, {}), k)

    def done(self) -> None:
        """Refuse the first key of this mapping that no accessor asked for."""
        extra = sorted(set(map(str, self.data)) - self.used)
        if extra:
            self.fail(f"unknown key {brief(extra[0])} (known: {sorted(self.used)})", extra[0])
