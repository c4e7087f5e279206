"""The andar_py exception tree.

Every failure a user can cause (a bad file, YAML key, image, buffer, shader
source or CLI flag) raises a subclass of :class:`AndarError` whose message
names the offending file, key or value (quoted with ``!r``). The ``andar``
CLI turns any ``AndarError`` into one line on stderr and exit status 2.

::

    AndarError
    ├── FormatError        a file or buffer is malformed (camera_para.dat, .patt, OBJ, YUV)
    ├── FileAccessError    a file or folder cannot be read or written (the OS's reason)
    ├── ConfigError        a value or option is invalid (unknown estimator, bad size, ...)
    ├── TrackingError      a frame cannot be tracked (wrong shape / dtype)
    ├── ShaderError        a shader cannot be loaded, compiled or validated
    ├── ProfileViolation   a GL call breaks a device profile's rule (strict mode)
    ├── ProfileError       a device profile file is malformed or unknown
    ├── SceneError         a scene YAML is malformed
    └── RenderError        rendering failed for a reason other than the above
"""

from __future__ import annotations

import os
from typing import Any

__all__ = [
    "AndarError",
    "ConfigError",
    "FileAccessError",
    "FormatError",
    "ProfileError",
    "ProfileViolation",
    "RenderError",
    "SceneError",
    "ShaderError",
    "TrackingError",
]


class AndarError(Exception):
    """Base of every error andar_py raises for input a user can get wrong.

    Parameters
    ----------
    message : str
        The one-line explanation, naming the file, key or value.
    path : str, optional
        The file (or folder) the error is about.
    key : str, optional
        The key path inside it (``objects[1].material.eta``) or the argument's name.
    value : Any, optional
        The offending value (kept as given; JSON output shows its bounded ``repr``).

    The fields are optional and machine-readable: ``andar ... --json`` reports them beside the
    message, and callers can branch on them without parsing the text.
    """

    def __init__(
        self, message: str = "", *, path: Any = None, key: str | None = None, value: Any = None
    ) -> None:
        super().__init__(message)
        self.path = None if path is None else printable_path(path)
        self.key = key
        self.value = value

    def fields(self) -> dict[str, Any]:
        """``{"path", "key", "value"}`` that are set; ``value`` as a bounded ``repr`` string."""
        out: dict[str, Any] = {}
        if self.path is not None:
            out["path"] = self.path
        if self.key is not None:
            out["key"] = self.key
        if self.value is not None:
            from ._io import brief

            out["value"] = brief(self.value)
        return out

    def __reduce__(self) -> Any:  # keep the fields through pickling (e.g. multiprocessing)
        return (_rebuild, (type(self), str(self), self.path, self.key, self.value))


def printable_path(path: Any) -> str:
    r"""A printable, valid-UTF-8 name for ``path``, under any locale.

    Bytes that are not UTF-8 (a Latin-1 ``caf\xe9.png``, or the surrogate escapes Python
    decodes them to) show as ``\xNN``; names never fail to print, even where the file-system
    encoding is ASCII (``LC_ALL=C``).
    """
    if isinstance(path, os.PathLike):
        path = os.fspath(path)
    if isinstance(path, str):
        path = path.encode("utf-8", "surrogateescape")
    if isinstance(path, bytes):
        return path.decode("utf-8", "backslashreplace")
    return str(path)


def _rebuild(cls: type[AndarError], message: str, path: Any, key: Any, value: Any) -> AndarError:
    err = cls.__new__(cls)
    AndarError.__init__(err, message, path=path, key=key, value=value)
    return err


class FormatError(AndarError):
    """A file or buffer does not have the expected format (names the file and what is wrong)."""


class FileAccessError(AndarError):
    """A file or folder cannot be read or written (names the path and the OS's reason)."""


class ConfigError(AndarError, ValueError):
    """An argument or option value is invalid (names the parameter and the value)."""


class TrackingError(AndarError):
    """A frame cannot be tracked: wrong shape, dtype or size."""


class ShaderError(AndarError):
    """A shader cannot be found, preprocessed, compiled or validated, or glslang is missing."""


class ProfileError(AndarError):
    """A device profile is unknown or its file is malformed (names the file and key)."""


class SceneError(AndarError):
    """A scene description is malformed (names the file and the key path)."""


class RenderError(AndarError):
    """Rendering failed (e.g. no GL context could be created)."""


class ProfileViolation(AndarError):
    """A GL operation breaks a rule of the active device profile (strict mode).

    Parameters
    ----------
    rule : str
        Machine-readable rule name, e.g. ``"npot_wrap"`` or ``"depth_texture"``.
    call : str
        The call that broke it, e.g. ``"texture(size=(640, 480), wrap='repeat')"``.
    profile : str
        The profile's name, e.g. ``"harmony"``.
    detail : str
        A human-readable explanation (what the device would have done).
    """

    def __init__(self, rule: str, call: str, profile: str, detail: str = "") -> None:
        self.rule = rule
        self.call = call
        self.profile = profile
        self.detail = detail
        msg = f"profile {profile!r} forbids {call}: rule {str(rule)!r}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg, key=str(rule), value=call)

    def fields(self) -> dict[str, Any]:
        return {"rule": str(self.rule), "call": self.call, "profile": self.profile}

    def __reduce__(self) -> Any:  # keep picklable despite the custom __init__
        return (type(self), (self.rule, self.call, self.profile, self.detail))
