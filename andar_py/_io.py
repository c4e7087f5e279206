"""File input and output shared by every reader and writer of the package.

Input: :func:`read_limited` reads at most a documented number of bytes (:mod:`andar_py.limits`);
:func:`parse_yaml` / :func:`parse_json` (and :func:`load_yaml` / :func:`load_json`, which read
first) are the one YAML and the one JSON reader: safe types only, duplicate keys refused,
nesting and alias expansion bounded, every error naming the file and line. :func:`brief` is
the bounded ``repr`` that error messages quote values with.

Paths: :func:`as_path` turns what a caller passed as a file name into a ``Path`` or raises a
:class:`~andar_py.errors.ConfigError` (None, a number, a NUL byte), so no reader hands ``open``
a file descriptor by mistake.

Output: every file andar_py writes goes to a temporary name and is renamed; output folders are
built beside their destination and swapped in whole, replacing only a previous andar output
(:mod:`andar_py._atomic`, whose names are re-exported here: :func:`atomic_open`,
:func:`atomic_dir`, :func:`check_output_dir`, :func:`check_output_file`). A failure (an
exception, a kill) midway leaves the previous file intact and no half-written file under the
final name.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import reprlib
import stat
import sys
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from . import limits
from ._atomic import (
    OUTPUT_MARKER,
    atomic_dir,
    atomic_open,
    check_output_dir,
    check_output_file,
    commit_section,
    raise_after_commit,
    write_folder,
)
from .errors import AndarError, ConfigError, FormatError, printable_path

__all__ = [
    "OUTPUT_MARKER",
    "as_path",
    "atomic_dir",
    "atomic_open",
    "brief",
    "check_output_dir",
    "check_output_file",
    "commit_section",
    "is_dir",
    "is_file",
    "load_json",
    "load_yaml",
    "parse_json",
    "parse_yaml",
    "raise_after_commit",
    "read_limited",
    "write_bytes_atomic",
    "write_folder",
    "write_json_atomic",
    "write_png_atomic",
    "write_text_atomic",
]


def is_file(path: str | os.PathLike[str]) -> bool:
    """``Path(path).is_file()``, with unusable names (too long, NUL bytes) counting as absent.

    Python's own probe raises for ``ENAMETOOLONG`` and embedded NULs; a user-supplied name
    that cannot exist should end in the caller's "not found" error, not a traceback.
    """
    try:
        return Path(path).is_file()
    except (OSError, ValueError):
        return False


def is_dir(path: str | os.PathLike[str]) -> bool:
    """``Path(path).is_dir()``, with unusable names counting as absent (see :func:`is_file`)."""
    try:
        return Path(path).is_dir()
    except (OSError, ValueError):
        return False


# ---------------------------------------------------------------------------------------------
# reading


class _BriefRepr(reprlib.Repr):
    """A ``repr`` bounded in size and depth whatever the value (alias graphs included)."""

    def __init__(self) -> None:
        super().__init__()
        self.maxlevel = 3
        self.maxtuple = self.maxlist = self.maxarray = self.maxset = self.maxfrozenset = 6
        self.maxdict = 6
        self.maxstring = 60
        self.maxlong = 40
        self.maxother = 60

    def repr_int(self, x: int, level: int) -> str:
        try:
            return super().repr_int(x, level)
        except ValueError:  # more digits than int -> str converts (sys.get_int_max_str_digits)
            return f"<int of about {int(x.bit_length() * math.log10(2)) + 1} digits>"

    def repr1(self, x: Any, level: int) -> str:
        import numpy as np

        if isinstance(x, np.generic):  # np.float64(-700.0) -> -700.0
            return self.repr1(x.item(), level)
        if isinstance(x, np.ndarray):
            if x.size <= 16:
                return self.repr1(x.tolist(), level)
            return f"<array of shape {x.shape} {x.dtype}>"
        return super().repr1(x, level)


_BRIEF = _BriefRepr()


def brief(value: Any) -> str:
    """``repr(value)`` for an error message: at most a few dozen characters and three levels.

    Numpy scalars print as plain numbers and large arrays as their shape, so messages never
    show ``np.float64(...)`` nor expand a YAML alias graph into megabytes.
    """
    text = _BRIEF.repr(value)
    return text if len(text) <= 160 else text[:157] + "..."


_path_text = printable_path  # a printable name for a path, whatever bytes it holds


def as_path(value: Any, *, what: str = "path", key: str | None = None) -> Path:
    """``value`` as a :class:`~pathlib.Path`, or a ConfigError saying what was passed instead.

    Accepts ``str``, ``bytes`` (decoded as the OS does, so non-UTF-8 names survive) and
    ``os.PathLike``. Refuses everything else — ``None``, numbers (``open`` would take an
    ``int`` as a file descriptor and close it afterwards), lists — and names that no file can
    have: the empty string and names holding a NUL byte.

    Parameters
    ----------
    value : Any
        What the caller passed as a file name.
    what : str
        What the file is, for the message (``"camera file"``).
    key : str, optional
        The argument's name, recorded in the error's ``key`` field.

    Raises
    ------
    ConfigError
        With ``key`` and ``value`` set.
    """
    if isinstance(value, (str, bytes, os.PathLike)):
        try:
            text = os.fsdecode(value)
        except TypeError:  # an os.PathLike whose __fspath__ returns neither str nor bytes
            text = None
        if isinstance(text, str):
            if "\0" in text:
                raise ConfigError(
                    f"{what} {brief(text)} holds a NUL byte, which no file name can",
                    key=key,
                    value=text,
                )
            if not text:
                raise ConfigError(f"{what} is an empty name; give a file name", key=key, value=text)
            return Path(text)
    raise ConfigError(
        f"{what} must be a path (str, bytes or os.PathLike), got {type(value).__name__} "
        f"{brief(value)}",
        key=key,
        value=value,
    )


def read_limited(
    path: str | os.PathLike[str],
    *,
    what: str,
    limit: int,
    limit_name: str,
    error: type[AndarError] = FormatError,
) -> bytes:
    """The bytes of ``path``, refusing more than ``limit`` of them before reading them all.

    Works on regular files and on devices (``/dev/zero`` is refused after ``limit + 1`` bytes, not
    read until memory runs out). Pipes and sockets are refused at once: one that nobody writes
    to would otherwise block forever.

    Parameters
    ----------
    path : path-like
    what : str
        What the file is, for messages ("camera file").
    limit : int
        Most bytes accepted.
    limit_name : str
        The limit's name in :mod:`andar_py.limits`, quoted in the error.
    error : AndarError subclass
        Raised for a file that cannot be read or is too large.
    """
    p = as_path(path, what=what)
    name = _path_text(p)
    try:
        # O_NONBLOCK: opening a pipe nobody writes to returns at once instead of waiting forever
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with open(fd, "rb") as fh:
            mode = os.fstat(fd).st_mode
            if stat.S_ISFIFO(mode) or stat.S_ISSOCK(mode):
                raise error(
                    f"cannot read {what} {name!r}: it is a pipe, not a file; save what it "
                    "carries into a file and give that",
                    path=name,
                )
            if hasattr(os, "set_blocking"):
                os.set_blocking(fd, True)  # devices (/dev/zero) read as usual, up to the limit
            data = fh.read(limit + 1)
    except IsADirectoryError:
        raise error(f"cannot read {what} {name!r}: it is a folder, not a file", path=name) from None
    except (OSError, ValueError, TypeError) as exc:
        reason = getattr(exc, "strerror", None) or exc
        raise error(f"cannot read {what} {name!r}: {reason}", path=name) from None
    if len(data) > limit:
        raise error(
            f"{name}: {what} is larger than {limit} bytes (andar_py.limits.{limit_name}); "
            "is it the right file?",
            path=name,
            key=limit_name,
        )
    return data


def _key_text(key: Any) -> str:
    """A mapping key for an error's ``key`` field: itself when short text, else bounded."""
    return key if isinstance(key, str) and len(key) <= 80 else brief(key)


def _decode(data: bytes, source: str, what: str, error: type[AndarError]) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(
            f"{source!r}: not UTF-8 text ({exc.reason} at byte {exc.start}); a {what} is UTF-8"
        ) from None


def _text_arg(text: Any, source: str, what: str, error: type[AndarError]) -> str:
    """The text handed to a parser: ``str``, or UTF-8 ``bytes``; anything else a ConfigError."""
    if isinstance(text, str):
        return text
    if isinstance(text, (bytes, bytearray, memoryview)):
        return _decode(bytes(text), source, what, error)
    raise ConfigError(
        f"{source}: the {what} text must be str or bytes, got {type(text).__name__} {brief(text)}",
        key="text",
        value=text,
    )


def _value_reason(exc: ValueError) -> str:
    """Why a scalar could not be converted, in a file's terms (not Python's remedy)."""
    if "integer string conversion" in str(exc):  # int() past sys.get_int_max_str_digits()
        return f"an integer of more than {sys.get_int_max_str_digits()} digits"
    return str(exc)


def _yaml_loader(
    source: str,
    error: type[AndarError],
    constructors: Mapping[str, Callable[[dict[str, Any]], Any]],
    max_depth: int,
) -> Any:
    import yaml

    class Loader(yaml.SafeLoader):
        """SafeLoader that bounds nesting while composing and refuses duplicate keys."""

        _depth = 0

        def compose_node(self, parent: Any, index: Any) -> Any:
            self._depth += 1
            try:
                if self._depth > max_depth:
                    mark = self.peek_event().start_mark
                    raise error(
                        f"{source}:{mark.line + 1}: nested deeper than {max_depth} levels "
                        "(andar_py.limits.MAX_NESTING_DEPTH)",
                        key="MAX_NESTING_DEPTH",
                    )
                return super().compose_node(parent, index)
            finally:
                self._depth -= 1

        def construct_object(self, node: Any, deep: bool = False) -> Any:
            # A scalar the safe constructors cannot convert (``2020-13-45``, ``!!int x``, an
            # int of more than 4300 digits) raises a bare ValueError: name the file and line.
            try:
                return super().construct_object(node, deep)
            except AndarError:
                raise
            except ValueError as exc:
                raise error(
                    f"{source}:{node.start_mark.line + 1}: cannot read the value "
                    f"{brief(node.value)} ({_value_reason(exc)})",
                    value=node.value if isinstance(node.value, str) else None,
                ) from None

        def construct_mapping(self, node: Any, deep: bool = False) -> Any:
            if isinstance(node, yaml.MappingNode):
                seen: dict[Any, int] = {}
                for key_node, _value in node.value:
                    if key_node.tag == "tag:yaml.org,2002:merge":
                        continue
                    key = self.construct_object(key_node, deep=True)
                    line = key_node.start_mark.line + 1
                    try:
                        first = seen.get(key)
                    except TypeError:
                        raise error(
                            f"{source}:{line}: a mapping key must be a plain value, "
                            f"got {brief(key)}",
                            value=key,
                        ) from None
                    if first is not None:
                        raise error(
                            f"{source}:{line}: duplicate key {brief(key)} "
                            f"(first given on line {first}); each key may appear once",
                            key=_key_text(key),
                        )
                    seen[key] = line
            return super().construct_mapping(node, deep)

    for tag, build in constructors.items():

        def construct(loader: Any, node: Any, build: Any = build) -> Any:
            return build(loader.construct_mapping(node, deep=True))

        Loader.add_constructor(tag, construct)
    return Loader


def _expanded_values(root: Any, cap: int) -> int | None:
    """Values in the YAML node graph ``root`` once aliases are expanded, capped at ``cap + 1``.

    Aliases share node objects, so the count is memoised per node: linear in the graph, not in
    its (possibly exponential) expansion. Returns None for a recursive graph (an alias inside
    its own anchor), which no finite document can hold.
    """
    import yaml

    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()
    stack: list[tuple[Any, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if isinstance(node, yaml.ScalarNode):
            sizes[key] = 1
            continue
        children = (
            [c for pair in node.value for c in pair]
            if isinstance(node, yaml.MappingNode)
            else list(node.value)
        )
        if done:
            open_nodes.discard(key)
            sizes[key] = min(1 + sum(sizes[id(c)] for c in children), cap + 1)
            continue
        if key in sizes:
            continue
        if key in open_nodes:
            return None
        open_nodes.add(key)
        stack.append((node, True))
        for child in children:
            if id(child) in open_nodes:
                return None
            if id(child) not in sizes:
                stack.append((child, False))
    return sizes[id(root)]


def parse_yaml(
    text: str | bytes,
    source: str,
    *,
    what: str = "YAML file",
    error: type[AndarError] = FormatError,
    constructors: Mapping[str, Callable[[dict[str, Any]], Any]] | None = None,
    max_depth: int = limits.MAX_NESTING_DEPTH,
    max_values: int = limits.MAX_STRUCTURE_VALUES,
) -> Any:
    """The one YAML reader: safe types, no duplicate keys, bounded nesting and expansion.

    Parameters
    ----------
    text : str or bytes
        The document (bytes must be UTF-8).
    source : str
        The file name (or ``<scene>``) every message starts with.
    what : str
        What the file is, for messages.
    error : AndarError subclass
        The exception raised (``FormatError``; ``SceneError`` for scenes, ...).
    constructors : {tag: callable}, optional
        Extra tags (e.g. OpenCV's ``tag:yaml.org,2002:opencv-matrix``), each built from the
        node's mapping.
    max_depth, max_values : int
        :data:`andar_py.limits.MAX_NESTING_DEPTH` and :data:`~andar_py.limits.MAX_STRUCTURE_VALUES`.

    Returns
    -------
    Any
        ``None`` for an empty document.

    Raises
    ------
    ``error``
        Invalid YAML (with the line), a duplicate key, more than one document, nesting past
        ``max_depth`` or more than ``max_values`` values after alias expansion.
    ConfigError
        ``text`` is neither ``str`` nor UTF-8 ``bytes``.
    """
    import yaml

    text = _text_arg(text, source, what, error)
    loader = None
    try:
        loader = _yaml_loader(source, error, constructors or {}, max_depth)(text)
        node = loader.get_single_node()
        if node is None:
            return None
        values = _expanded_values(node, max_values)
        if values is None:
            raise error(f"{source}: an alias refers to the node that holds it (recursive YAML)")
        if values > max_values:
            raise error(
                f"{source}: holds more than {max_values} values once its aliases are expanded "
                "(andar_py.limits.MAX_STRUCTURE_VALUES); a YAML alias bomb?",
                key="MAX_STRUCTURE_VALUES",
            )
        return loader.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"{source}:{mark.line + 1}" if mark is not None else source
        raise error(f"{where}: invalid YAML ({exc.problem or exc}) in this {what}") from None
    except yaml.YAMLError as exc:
        raise error(f"{source}: invalid YAML ({exc}) in this {what}") from None
    except RecursionError:
        raise error(
            f"{source}: nested too deeply (andar_py.limits.MAX_NESTING_DEPTH = {max_depth})",
            key="MAX_NESTING_DEPTH",
        ) from None
    finally:
        if loader is not None:
            loader.dispose()


def _json_depth(obj: Any, max_depth: int) -> int:
    depth = 0
    stack: list[tuple[Any, int]] = [(obj, 1)]
    while stack:
        value, level = stack.pop()
        if isinstance(value, dict):
            items: Any = value.values()
        elif isinstance(value, list):
            items = value
        else:
            continue
        depth = max(depth, level)
        if depth > max_depth:
            return depth
        stack.extend((v, level + 1) for v in items)
    return depth


def parse_json(
    text: str | bytes,
    source: str,
    *,
    what: str = "JSON file",
    error: type[AndarError] = FormatError,
    max_depth: int = limits.MAX_NESTING_DEPTH,
) -> Any:
    """The one JSON reader: no duplicate keys, no NaN/Infinity, bounded nesting.

    Raises ``error`` naming ``source`` and the line for invalid JSON, a duplicate key, a
    non-finite constant or nesting past ``max_depth``, and ConfigError when ``text`` is neither
    ``str`` nor UTF-8 ``bytes``.
    """

    text = _text_arg(text, source, what, error)

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for k, v in items:
            if k in out:
                raise error(
                    f"{source}: duplicate key {brief(k)} in {what}; each key may appear once",
                    key=_key_text(k),
                )
            out[k] = v
        return out

    def constant(name: str) -> Any:
        raise error(
            f"{source}: {name} is not JSON (non-finite numbers are not allowed)", value=name
        )

    try:
        obj = json.loads(text, object_pairs_hook=pairs, parse_constant=constant)
    except json.JSONDecodeError as exc:
        raise error(
            f"{source}:{exc.lineno}: invalid JSON ({exc.msg}, column {exc.colno}) in this {what}"
        ) from None
    except AndarError:
        raise
    except ValueError as exc:  # a number int() refuses: more than 4300 digits
        raise error(
            f"{source}: cannot read a value of this {what} ({_value_reason(exc)})"
        ) from None
    except RecursionError:
        obj = None
        depth = max_depth + 1
    else:
        depth = _json_depth(obj, max_depth)
    if depth > max_depth:
        raise error(
            f"{source}: nested deeper than {max_depth} levels (andar_py.limits.MAX_NESTING_DEPTH)",
            key="MAX_NESTING_DEPTH",
        )
    return obj


def load_yaml(
    path: str | os.PathLike[str],
    *,
    what: str,
    error: type[AndarError] = FormatError,
    limit: int = limits.MAX_CONFIG_FILE_BYTES,
    limit_name: str = "MAX_CONFIG_FILE_BYTES",
    constructors: Mapping[str, Callable[[dict[str, Any]], Any]] | None = None,
) -> Any:
    """Read (at most ``limit`` bytes of) ``path`` and :func:`parse_yaml` it."""
    data = read_limited(path, what=what, limit=limit, limit_name=limit_name, error=error)
    source = _path_text(path)
    with _about_file(source):
        return parse_yaml(
            _decode(data, source, what, error),
            source,
            what=what,
            error=error,
            constructors=constructors,
        )


def load_json(
    path: str | os.PathLike[str],
    *,
    what: str,
    error: type[AndarError] = FormatError,
    limit: int = limits.MAX_CONFIG_FILE_BYTES,
    limit_name: str = "MAX_CONFIG_FILE_BYTES",
) -> Any:
    """Read (at most ``limit`` bytes of) ``path`` and :func:`parse_json` it."""
    data = read_limited(path, what=what, limit=limit, limit_name=limit_name, error=error)
    source = _path_text(path)
    with _about_file(source):
        return parse_json(_decode(data, source, what, error), source, what=what, error=error)


@contextlib.contextmanager
def _about_file(source: str) -> Iterator[None]:
    """Fill the ``path`` field of the errors raised while parsing the file ``source``."""
    try:
        yield
    except AndarError as exc:
        if exc.path is None:
            exc.path = source
        raise


# ---------------------------------------------------------------------------------------------
# writing (the atomic primitives live in andar_py._atomic)


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and return the path."""
    with atomic_open(path) as fh:
        fh.write(data)
    return as_path(path, what="output file")


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically and return the path."""
    return write_bytes_atomic(path, text.encode("utf-8"))


def write_json_atomic(path: str | os.PathLike[str], obj: Any, *, indent: int = 2) -> Path:
    """Write ``obj`` as JSON to ``path`` atomically and return the path."""
    return write_text_atomic(path, json.dumps(obj, indent=indent, sort_keys=False) + "\n")


def write_png_atomic(path: str | os.PathLike[str], image: Any) -> Path:
    """Encode ``image`` ((H, W) or (H, W, 3|4) uint8, BGR(A)) as PNG and write it atomically."""
    import cv2
    import numpy as np

    arr = np.ascontiguousarray(image)
    if (
        arr.dtype != np.uint8
        or arr.ndim not in (2, 3)
        or (arr.ndim == 3 and arr.shape[2] not in (1, 3, 4))
    ):
        raise FormatError(
            f"cannot write {str(path)!r} as PNG: expected (H, W[, 3|4]) uint8, "
            f"got shape {arr.shape!r} dtype {arr.dtype!s}"
        )
    ok, buf = cv2.imencode(".png", arr)
    if not ok:
        raise FormatError(f"OpenCV could not encode {str(path)!r} as PNG")
    return write_bytes_atomic(path, buf.tobytes())
