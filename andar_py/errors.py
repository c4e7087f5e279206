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
    """Base of every error andar_py raises for input a user can get wrong."""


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
        msg = f"profile {profile!r} forbids {call}: rule {rule!r}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)

    def __reduce__(self):  # keep picklable despite the custom __init__
        return (type(self), (self.rule, self.call, self.profile, self.detail))
