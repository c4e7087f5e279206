"""Load the GLSL ES 1.00 shaders of ``glsl_es/`` by name, with ``#define`` variants, ``#include``.

The shader files stay valid GLSL ES on disk (``#version 100`` on line 1). Loading one
produces a :class:`ShaderSource` whose text is what a GLES 2.0 driver (or glslang) is
given:

* ``#include "x.glsl"`` lines are replaced by the file's text, found beside the including
  file, in the top-level file's ``include/`` folder, then in ``glsl_es/include`` (nesting
  limited to :data:`MAX_INCLUDE_DEPTH`; a cycle raises :class:`~andar_py.errors.ShaderError`
  naming the chain);
* the ``#define`` s of a variant are injected right after the ``#version`` line, followed by
  a ``#line`` directive, so every diagnostic keeps pointing at the file's own lines.

Line numbers are kept through ``#line <line> <source-string>`` directives: source string
0 is the top-level file and every included file gets its own number
(:attr:`ShaderSource.files`). A compiler message ``ERROR: 2:14: ...`` therefore means
line 14 of ``files[2]``; :meth:`ShaderSource.origin` does that mapping, and
:attr:`ShaderSource.line_map` maps each physical line of :attr:`ShaderSource.text` back to
its (file, line). The line after ``#line N`` is numbered N, as glslang does for every ES
profile (``lineDirectiveShouldSetNextLine``); the ES 1.00 text's "N + 1"
is not what glslang implements.

Sources are cached by (file, modification time, defines, profile name, include folders);
a cached entry is reused only while every file it read is unchanged.

``glsl_es/programs.yaml`` lists the programs the renderer uses and their variants;
:func:`load_manifest` parses and checks it.
"""

from __future__ import annotations

import os
import re
import threading
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

from glsl_es import SHADER_DIR

from .._io import as_path, brief, is_file, load_yaml, read_limited
from ..errors import FormatError, ShaderError
from ..limits import MAX_SHADER_FILE_BYTES

__all__ = [
    "INCLUDE_DIR",
    "MANIFEST_PATH",
    "MAX_INCLUDE_DEPTH",
    "ShaderSource",
    "Stage",
    "clear_cache",
    "load_manifest",
    "load_source",
    "normalize_defines",
    "stage_of",
]

Stage = Literal["vertex", "fragment"]

INCLUDE_DIR = SHADER_DIR / "include"
MANIFEST_PATH = SHADER_DIR / "programs.yaml"
MAX_INCLUDE_DEPTH = 8  # nested #include levels below the top-level shader

_STAGES: dict[str, Stage] = {".vert": "vertex", ".frag": "fragment"}
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_VERSION = re.compile(r"\s*#\s*version\b")
_INCLUDE = re.compile(r"\s*#\s*include\b(.*)$")
_INCLUDE_ARG = re.compile(r'\s*"([^"]+)"\s*(//.*)?$')

Origin = tuple[Path, int]


@dataclass(frozen=True)
class ShaderSource:
    """One preprocessed shader stage, ready for a GLES 2.0 compiler or glslang.

    Attributes
    ----------
    text : str
        The source handed to the compiler: includes resolved, defines injected.
    path : Path
        The top-level shader file (absolute).
    stage : {"vertex", "fragment"}
        From the suffix (``.vert`` / ``.frag``).
    defines : tuple of (str, str)
        The injected ``#define`` s, sorted by name.
    line_map : tuple of ((Path, int) or None)
        One entry per physical line of ``text`` (index 0 is line 1): the file and 1-based line it
        came from, or None for a line the loader wrote (defines, ``#line`` directives).
    files : tuple of Path
        Source-string numbers used in the ``#line`` directives: ``files[0]`` is ``path``, the
        rest are the included files in the order they were first included.
    profile : str or None
        Name of the device profile the source was loaded for (part of the cache key).
    """

    text: str
    path: Path
    stage: Stage
    defines: tuple[tuple[str, str], ...]
    line_map: tuple[Origin | None, ...]
    files: tuple[Path, ...]
    profile: str | None = None

    @property
    def name(self) -> str:
        """The file name, e.g. ``"reflection.frag"``."""
        return self.path.name

    @property
    def defines_dict(self) -> dict[str, str]:
        """The defines as a plain dict."""
        return dict(self.defines)

    def origin(self, string: int, line: int) -> Origin:
        """Map a compiler's ``<string>:<line>`` back to (file, line).

        Parameters
        ----------
        string : int
            Source-string number from the diagnostic (``ERROR: <string>:<line>: ...``).
        line : int
            Line number from the diagnostic (already adjusted by ``#line``).
        """
        if 0 <= string < len(self.files):
            return self.files[string], line
        return self.path, line

    @classmethod
    def from_text(cls, text: str, stage: Stage, name: str = "<text>") -> ShaderSource:
        """A source that is not a file (a generated or downloaded shader): ``text`` as given.

        Parameters
        ----------
        text : str
        stage : {"vertex", "fragment"}
        name : str
            What diagnostics call it (``file`` of each :class:`~andar_py.glsl.Diagnostic`).
        """
        if stage not in ("vertex", "fragment"):
            raise ShaderError(f"stage must be 'vertex' or 'fragment', got {brief(stage)}")
        if not isinstance(name, str):
            raise ShaderError(f"a shader's name must be a str, got {type(name).__name__}")
        if not isinstance(text, str):
            raise ShaderError(f"shader text for {name!r} must be a str, got {type(text).__name__}")
        path = Path(name)
        count = text.count("\n") + 1
        return cls(
            text=text,
            path=path,
            stage=stage,
            defines=(),
            line_map=tuple((path, i) for i in range(1, count + 1)),
            files=(path,),
        )

    def physical_origin(self, physical_line: int) -> Origin | None:
        """(file, line) of 1-based physical line ``physical_line`` of :attr:`text`, or None."""
        if 1 <= physical_line <= len(self.line_map):
            return self.line_map[physical_line - 1]
        return None


# --------------------------------------------------------------------------- defines


def normalize_defines(
    defines: Mapping[str, Any] | Iterable[tuple[str, Any]] | None, *, where: str = "defines"
) -> tuple[tuple[str, str], ...]:
    """Check and normalise a define set to sorted ``(name, value)`` string pairs.

    Names must be GLSL identifiers, neither starting with ``GL_`` nor containing ``__``
    (both reserved by GLSL ES 1.00 §3.4). Values are ints, floats or strings without line
    breaks; booleans become ``1`` / ``0``; None or ``""`` gives an empty define.

    Raises
    ------
    ShaderError
        On a bad name or value (quoted, with ``where``).
    """
    if defines is None:
        return ()
    if isinstance(defines, Mapping):
        items = list(defines.items())
    elif isinstance(defines, (str, bytes)) or not isinstance(defines, Iterable):
        raise ShaderError(
            f"{where}: expected a mapping of NAME to value (or NAME=VALUE pairs), got "
            f"{type(defines).__name__} {brief(defines)}"
        )
    else:
        items = list(defines)
    out: dict[str, str] = {}
    for item in items:
        try:
            name, value = item
        except (TypeError, ValueError):
            raise ShaderError(f"{where}: expected NAME=VALUE pairs, got {item!r}") from None
        if not isinstance(name, str) or not _IDENT.match(name):
            raise ShaderError(f"{where}: define name {name!r} is not a GLSL identifier")
        if name.startswith("GL_") or "__" in name:
            raise ShaderError(
                f"{where}: define name {name!r} is reserved (GL_ prefix or '__', GLSL ES §3.4)"
            )
        if isinstance(value, bool):
            text = "1" if value else "0"
        elif value is None:
            text = ""
        elif isinstance(value, int | float):
            text = repr(value)
        elif isinstance(value, str):
            text = value.strip()
        else:
            raise ShaderError(
                f"{where}: define {name}={value!r} must be an int, float or string, "
                f"not {type(value).__name__}"
            )
        if any(c in text for c in "\r\n\\") or "//" in text or "/*" in text:
            raise ShaderError(
                f"{where}: define {name}={text!r} must not contain a line break, "
                f"a backslash or a comment"
            )
        if name in out and out[name] != text:
            raise ShaderError(f"{where}: define {name!r} given twice ({out[name]!r}, {text!r})")
        out[name] = text
    return tuple(sorted(out.items()))


# --------------------------------------------------------------------------- resolution


def stage_of(path: str | os.PathLike[str]) -> Stage:
    """Shader stage from a file suffix: ``.vert`` → vertex, ``.frag`` → fragment."""
    suffix = Path(path).suffix
    try:
        return _STAGES[suffix]
    except KeyError:
        raise ShaderError(
            f"shader {str(path)!r}: cannot tell the stage from suffix {suffix!r} "
            f"(use .vert or .frag)"
        ) from None


def _resolve_shader(name_or_path: str | os.PathLike[str]) -> Path:
    raw = as_path(name_or_path, what="shader", key="path")
    # "reflection.frag" (a shipped name), a path, or "glsl_es/reflection.frag" from anywhere
    candidates = [raw] if raw.is_absolute() else [SHADER_DIR / raw, raw, SHADER_DIR.parent / raw]
    for cand in candidates:
        if is_file(cand):
            return cand.resolve()
    raise ShaderError(
        f"shader {str(name_or_path)!r} not found (looked in {str(SHADER_DIR)!r} and as a path)"
    )


def _read(path: Path, *, context: str) -> str:
    data = read_limited(
        path,
        what=f"shader ({context})",
        limit=MAX_SHADER_FILE_BYTES,
        limit_name="MAX_SHADER_FILE_BYTES",
        error=ShaderError,
    )
    try:
        # NUL bytes and non-ASCII characters decode: the validator reports them (§3.1)
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ShaderError(
            f"{context}: {str(path)!r} is not UTF-8 text ({exc})", path=path
        ) from None


class _Builder:
    """Accumulates the output text and its line map while includes are expanded."""

    def __init__(self, top: Path, include_dirs: Sequence[Path]) -> None:
        self.top = top
        self.include_dirs = include_dirs
        self.lines: list[str] = []
        self.origins: list[Origin | None] = []
        self.files: list[Path] = [top]
        self.deps: dict[Path, int] = {}

    def emit(self, text: str, origin: Origin | None) -> None:
        self.lines.append(text)
        self.origins.append(origin)

    def string_number(self, path: Path) -> int:
        if path not in self.files:
            self.files.append(path)
        return self.files.index(path)

    def find_include(self, name: str, including: Path, where: str) -> Path:
        if Path(name).is_absolute() or ".." in Path(name).parts:
            raise ShaderError(f"{where}: #include {name!r} must be a relative name inside include/")
        for folder in (including.parent, *self.include_dirs):
            cand = folder / name
            if is_file(cand):
                return cand.resolve()
        looked = ", ".join(repr(str(d)) for d in (including.parent, *self.include_dirs))
        raise ShaderError(f"{where}: #include {name!r} not found (looked in {looked})")

    def expand(self, path: Path, text: str, chain: tuple[Path, ...]) -> None:
        """Emit ``text`` (of ``path``) with its includes expanded; ``chain`` ends with ``path``."""
        string = self.string_number(path)
        for lineno, line in enumerate(text.splitlines(), start=1):
            m = _INCLUDE.match(line)
            if m is None:
                if len(chain) > 1 and _VERSION.match(line):
                    # An include file may carry #version to stay valid on its own; the
                    # top-level file's #version is the one that counts.
                    self.emit("", (path, lineno))
                else:
                    self.emit(line, (path, lineno))
                continue
            where = f"{path}:{lineno}"
            arg = _INCLUDE_ARG.match(m.group(1))
            if arg is None:
                raise ShaderError(
                    f'{where}: malformed #include {line.strip()!r} (use #include "x.glsl")'
                )
            target = self.find_include(arg.group(1), path, where)
            if target in chain:
                names = " -> ".join(p.name for p in (*chain, target))
                raise ShaderError(f"{where}: #include cycle: {names}")
            if len(chain) > MAX_INCLUDE_DEPTH:
                names = " -> ".join(p.name for p in (*chain, target))
                raise ShaderError(
                    f"{where}: #include nested deeper than {MAX_INCLUDE_DEPTH} levels: {names}"
                )
            body = _read(target, context=where)
            self.deps[target] = _mtime(target)
            sub = self.string_number(target)
            self.emit(f"#line 1 {sub}", None)
            self.expand(target, body, (*chain, target))
            self.emit(f"#line {lineno + 1} {string}", None)


def _mtime(path: Path) -> int:
    try:
        return path.stat().st_mtime_ns
    except OSError:
        return -1


# --------------------------------------------------------------------------- cache + entry


# (file, its mtime, defines, include folders) -> (every file read with its mtime, the source
# per profile name): the text does not depend on the profile, so one build serves them all
_CacheKey = tuple[Path, int, tuple[tuple[str, str], ...], tuple[Path, ...]]
_cache: dict[_CacheKey, tuple[dict[Path, int], dict[str | None, ShaderSource]]] = {}
_cache_lock = threading.Lock()


def clear_cache() -> None:
    """Forget every cached :class:`ShaderSource`."""
    with _cache_lock:
        _cache.clear()


def _profile_name(profile: Any) -> str | None:
    if profile is None:
        return None
    if isinstance(profile, str):
        return profile
    name = getattr(profile, "name", None)
    if not isinstance(name, str):
        raise ShaderError(f"profile must be a name or a DeviceProfile, got {profile!r}")
    return name


def load_source(
    name_or_path: str | os.PathLike[str],
    defines: Mapping[str, str | int | float] | None = None,
    *,
    profile: Any = None,
    include_dirs: Sequence[str | os.PathLike[str]] = (),
) -> ShaderSource:
    """Load a shader by name (``"reflection.frag"``, looked up in ``glsl_es/``) or by path.

    Parameters
    ----------
    name_or_path : str or path-like
        A file name inside ``glsl_es/`` or a path to a ``.vert`` / ``.frag`` file.
    defines : mapping, optional
        ``#define NAME VALUE`` lines injected after ``#version`` (see :func:`normalize_defines`).
    profile : DeviceProfile or str, optional
        The device profile the source is meant for; only its name is used (cache key and
        :attr:`ShaderSource.profile`), the text does not depend on it.
    include_dirs : sequence of path-like, optional
        Extra folders searched for ``#include`` after the including file's folder and before
        the top-level file's ``include/`` folder and ``glsl_es/include``.

    Returns
    -------
    ShaderSource

    Raises
    ------
    ShaderError
        Missing file, unknown suffix, bad define, unresolvable / cyclic / too deep ``#include``.
    """
    path = _resolve_shader(name_or_path)
    stage = stage_of(path)
    defs = normalize_defines(defines, where=f"defines for {path.name}")
    prof = _profile_name(profile)
    dirs: list[Path] = [Path(d).resolve() for d in include_dirs]
    for extra in (path.parent / "include", INCLUDE_DIR):
        if extra.resolve() not in dirs:
            dirs.append(extra.resolve())
    key: _CacheKey = (path, _mtime(path), defs, tuple(dirs))
    with _cache_lock:
        hit = _cache.get(key)
    if hit is not None and all(_mtime(p) == m for p, m in hit[0].items()):
        by_profile = hit[1]
        with _cache_lock:
            source = by_profile.get(prof)
            if source is None:
                source = by_profile[prof] = replace(next(iter(by_profile.values())), profile=prof)
        return source

    text = _read(path, context=f"shader {path.name!r}")
    builder = _Builder(path, dirs)
    builder.deps[path] = key[1]
    builder.expand(path, text, (path,))
    lines, origins = builder.lines, builder.origins
    if defs:
        # GLSL ES 1.00 §3.3: #version must come first, so the defines go right after it;
        # the #line resumes numbering at the file's line 2 (source string 0).
        injected = [f"#define {k} {v}".rstrip() for k, v in defs]
        if lines and _VERSION.match(lines[0]):
            lines = [lines[0], *injected, "#line 2 0", *lines[1:]]
            origins = [origins[0], *([None] * len(injected)), None, *origins[1:]]
        else:
            lines = [*injected, "#line 1 0", *lines]
            origins = [*([None] * len(injected)), None, *origins]
    source = ShaderSource(
        text="\n".join(lines) + "\n",
        path=path,
        stage=stage,
        defines=defs,
        line_map=tuple(origins),
        files=tuple(builder.files),
        profile=prof,
    )
    with _cache_lock:
        _cache[key] = (dict(builder.deps), {prof: source})
    return source


# --------------------------------------------------------------------------- manifest

_PROGRAM_KEYS = {"vertex", "fragment", "variants", "description"}
_VARIANT_KEYS = {"defines", "requires", "description"}


def load_manifest(path: str | os.PathLike[str] | None = None) -> dict[str, Any]:
    """Parse and check ``glsl_es/programs.yaml`` (or ``path``).

    The format::

        programs:
          refraction:
            vertex: object.vert
            fragment: refraction.frag
            variants:                       # optional; default: one variant without defines
              - defines: {DEPTH_TEXTURE: 1}
                requires: [GL_OES_depth_texture]   # not applicable on profiles without it
              - defines: {DEPTH_PACKED: 1}

    Returns
    -------
    dict
        ``{"programs": {name: {"vertex": str, "fragment": str, "variants": [{"defines":
        {str: str}, "requires": [str, ...]}, ...]}}}`` with every key present.

    Raises
    ------
    FormatError
        The file is missing, is not YAML, or a key is missing or has a bad value (the message
        names the key path, e.g. ``programs.background.variants[1].defines``).
    """
    mpath = as_path(path, what="shader manifest", key="path") if path is not None else MANIFEST_PATH
    raw = load_yaml(mpath, what="shader manifest")
    where = str(mpath)
    if not isinstance(raw, dict) or "programs" not in raw:
        raise FormatError(f"{where}: top level must be a mapping with key 'programs'")
    programs = raw["programs"]
    if not isinstance(programs, dict) or not programs:
        raise FormatError(f"{where}: 'programs' must be a non-empty mapping, got {programs!r}")
    out: dict[str, Any] = {}
    for name, prog in programs.items():
        key = f"programs.{name}"
        if not isinstance(name, str) or not _IDENT.match(name):
            raise FormatError(f"{where}: program name {name!r} must be an identifier")
        if not isinstance(prog, dict):
            raise FormatError(f"{where}: {key} must be a mapping, got {prog!r}")
        unknown = sorted(set(prog) - _PROGRAM_KEYS, key=str)
        if unknown:
            raise FormatError(f"{where}: {key}: unknown key {unknown[0]!r}")
        entry: dict[str, Any] = {}
        for stage_key, suffix in (("vertex", ".vert"), ("fragment", ".frag")):
            file = prog.get(stage_key)
            if not isinstance(file, str) or not file.endswith(suffix):
                raise FormatError(
                    f"{where}: {key}.{stage_key} must be a {suffix} file name, got {file!r}"
                )
            if not is_file(mpath.parent / file):
                raise FormatError(f"{where}: {key}.{stage_key}: file {file!r} does not exist")
            entry[stage_key] = file
        variants = prog.get("variants", [{"defines": {}}])
        if not isinstance(variants, list) or not variants:
            raise FormatError(f"{where}: {key}.variants must be a non-empty list, got {variants!r}")
        entry["variants"] = [
            _check_variant(v, f"{key}.variants[{i}]", where) for i, v in enumerate(variants)
        ]
        out[name] = entry
    return {"programs": out}


def _check_variant(variant: Any, key: str, where: str) -> dict[str, Any]:
    if variant is None:
        variant = {}
    if not isinstance(variant, dict):
        raise FormatError(f"{where}: {key} must be a mapping, got {variant!r}")
    unknown = sorted(set(variant) - _VARIANT_KEYS, key=str)
    if unknown:
        raise FormatError(f"{where}: {key}: unknown key {unknown[0]!r}")
    defines = variant.get("defines") or {}
    if not isinstance(defines, dict):
        raise FormatError(f"{where}: {key}.defines must be a mapping, got {defines!r}")
    try:
        defs = normalize_defines(defines, where=f"{where}: {key}.defines")
    except ShaderError as exc:
        raise FormatError(str(exc)) from None
    requires = variant.get("requires") or []
    if not isinstance(requires, list) or not all(
        isinstance(r, str) and r.startswith("GL_") for r in requires
    ):
        raise FormatError(
            f"{where}: {key}.requires must be a list of extension names (GL_...), got {requires!r}"
        )
    return {"defines": dict(defs), "requires": list(requires)}
