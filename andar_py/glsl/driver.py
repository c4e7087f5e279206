"""A real OpenGL ES driver's second opinion: compile and link through EGL + libGLESv2 (ctypes).

The validator's verdict comes from glslang and the project's own rules; this module asks an
actual GLES implementation the same question. It opens an OpenGL ES 2 context on Mesa's
*surfaceless* EGL platform — the headless platform ``EGL_PLATFORM=surfaceless`` selects; here
it is chosen with ``eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, ...)`` so that the
process environment (which moderngl's own EGL context also reads) is left alone — binds
``EGL_OPENGL_ES_API``, asks for ``EGL_CONTEXT_CLIENT_VERSION 2`` and, for each program,
runs ``glCompileShader`` / ``glLinkProgram`` and reads the status and the info logs.

Mesa's llvmpipe answers with an OpenGL ES 3.2 context, which compiles GLSL ES 1.00 shaders
(with or without ``#version 100``) as ES 1.00. A desktop driver does **not** enforce GLSL ES
1.00 Appendix A (loops, indexing, packing) nor a 2010 device's limits: what it owns is the
language itself (syntax, types, scoping, linkage), which is exactly what the comparison in
:mod:`andar_py.glsl.verdicts` uses it for.

Threading: an EGL context is current per thread, so every GL call runs on one worker thread
that owns the context. Callers in any thread (including one with a moderngl context current)
submit batches to it and never have their own current context changed.

Nothing here imports moderngl.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any, TypeVar

from ..errors import ShaderError

__all__ = [
    "DRIVER_INSTALL_HINT",
    "DriverInfo",
    "DriverUnavailable",
    "DriverVerdict",
    "GlesDriver",
    "StageVerdict",
    "clear_driver_cache",
    "driver_status",
    "get_driver",
]

DRIVER_INSTALL_HINT = (
    "install Mesa's EGL and GLES libraries (Debian/Ubuntu: apt-get install libegl1 libgles2 "
    "libegl-mesa0 libgl1-mesa-dri), or pass --no-driver"
)

# EGL 1.5 / extension enums (EGL registry, eglext.h)
_EGL_PLATFORM_SURFACELESS_MESA = 0x31DD
_EGL_EXTENSIONS = 0x3055
_EGL_RENDERABLE_TYPE = 0x3040
_EGL_OPENGL_ES2_BIT = 0x0004
_EGL_SURFACE_TYPE = 0x3033
_EGL_NONE = 0x3038
_EGL_OPENGL_ES_API = 0x30A0
_EGL_CONTEXT_CLIENT_VERSION = 0x3098
# OpenGL ES 2.0 enums (gl2.h)
_GL_VERTEX_SHADER = 0x8B31
_GL_FRAGMENT_SHADER = 0x8B30
_GL_COMPILE_STATUS = 0x8B81
_GL_LINK_STATUS = 0x8B82
_GL_INFO_LOG_LENGTH = 0x8B84
_GL_VENDOR = 0x1F00
_GL_RENDERER = 0x1F01
_GL_VERSION = 0x1F02
_GL_SHADING_LANGUAGE_VERSION = 0x8B8C

_LOG_LIMIT = 64 * 1024  # bytes of one info log kept (a real log is a few hundred)

T = TypeVar("T")


class DriverUnavailable(ShaderError):
    """No OpenGL ES context could be created; the message says what failed and how to fix it."""


@dataclass(frozen=True)
class DriverInfo:
    """What the driver says it is (``glGetString``)."""

    vendor: str
    renderer: str
    version: str
    shading_language_version: str

    def describe(self) -> str:
        """``"llvmpipe (LLVM 15.0.6, 256 bits), OpenGL ES 3.2 Mesa 22.3.6"``."""
        return f"{self.renderer}, {self.version}"


@dataclass(frozen=True)
class StageVerdict:
    """``glCompileShader`` on one stage: its ``GL_COMPILE_STATUS`` and info log."""

    stage: str
    compiled: bool
    log: str


@dataclass(frozen=True)
class DriverVerdict:
    """The driver's verdict on one program (or one lone stage).

    Attributes
    ----------
    driver : str
        :meth:`DriverInfo.describe` of the driver that answered.
    vertex, fragment : StageVerdict or None
        None for a stage that was not given.
    linked : bool or None
        ``GL_LINK_STATUS``; None when the program was not linked (a stage was missing or did
        not compile).
    link_log : str
    """

    driver: str
    vertex: StageVerdict | None
    fragment: StageVerdict | None
    linked: bool | None
    link_log: str = ""

    @property
    def compiled(self) -> bool:
        """Every given stage compiled."""
        return all(s.compiled for s in (self.vertex, self.fragment) if s is not None)

    @property
    def ok(self) -> bool:
        """Every given stage compiled and, with both stages, the program linked."""
        return self.compiled and self.linked is not False

    @property
    def outcome(self) -> str:
        """``"pass"``, ``"compile_fail"`` or ``"link_fail"`` (the dEQP vocabulary)."""
        if not self.compiled:
            return "compile_fail"
        return "link_fail" if self.linked is False else "pass"

    def to_json(self) -> dict[str, Any]:
        stages = {
            s.stage: {"compiled": s.compiled, "log": s.log}
            for s in (self.vertex, self.fragment)
            if s is not None
        }
        return {
            "driver": self.driver,
            "ok": self.ok,
            "outcome": self.outcome,
            "stages": stages,
            "linked": self.linked,
            "link_log": self.link_log,
        }


def _load(names: Sequence[str], what: str) -> ctypes.CDLL:
    errors = []
    for name in names:
        try:
            return ctypes.CDLL(name)
        except OSError as exc:
            errors.append(f"{name}: {exc}")
    found = ctypes.util.find_library(names[0].split(".so")[0].removeprefix("lib"))
    if found:
        try:
            return ctypes.CDLL(found)
        except OSError as exc:
            errors.append(f"{found}: {exc}")
    raise DriverUnavailable(f"cannot load {what} ({'; '.join(errors)}); {DRIVER_INSTALL_HINT}")


def _bind(lib: ctypes.CDLL, name: str, restype: Any, *argtypes: Any) -> Any:
    try:
        fn = getattr(lib, name)
    except AttributeError:
        raise DriverUnavailable(f"{lib._name} has no {name}; {DRIVER_INSTALL_HINT}") from None
    fn.restype = restype
    fn.argtypes = list(argtypes)
    return fn


class _Gl:
    """The EGL and GLES 2 entry points, bound with their C signatures."""

    def __init__(self) -> None:
        egl = _load(["libEGL.so.1", "libEGL.so"], "libEGL")
        gles = _load(["libGLESv2.so.2", "libGLESv2.so"], "libGLESv2")
        p, i, u = ctypes.c_void_p, ctypes.c_int, ctypes.c_uint
        ip = ctypes.POINTER(ctypes.c_int)
        self.eglQueryString = _bind(egl, "eglQueryString", ctypes.c_char_p, p, i)
        self.eglGetProcAddress = _bind(egl, "eglGetProcAddress", p, ctypes.c_char_p)
        self.eglInitialize = _bind(egl, "eglInitialize", u, p, ip, ip)
        self.eglTerminate = _bind(egl, "eglTerminate", u, p)
        self.eglBindAPI = _bind(egl, "eglBindAPI", u, u)
        self.eglChooseConfig = _bind(egl, "eglChooseConfig", u, p, ip, ctypes.POINTER(p), i, ip)
        self.eglCreateContext = _bind(egl, "eglCreateContext", p, p, p, p, ip)
        self.eglDestroyContext = _bind(egl, "eglDestroyContext", u, p, p)
        self.eglMakeCurrent = _bind(egl, "eglMakeCurrent", u, p, p, p, p)
        self.eglGetError = _bind(egl, "eglGetError", i)
        self.glGetString = _bind(gles, "glGetString", ctypes.c_char_p, u)
        self.glCreateShader = _bind(gles, "glCreateShader", u, u)
        self.glShaderSource = _bind(
            gles, "glShaderSource", None, u, i, ctypes.POINTER(ctypes.c_char_p), ip
        )
        self.glCompileShader = _bind(gles, "glCompileShader", None, u)
        self.glGetShaderiv = _bind(gles, "glGetShaderiv", None, u, u, ip)
        self.glGetShaderInfoLog = _bind(gles, "glGetShaderInfoLog", None, u, i, ip, p)
        self.glDeleteShader = _bind(gles, "glDeleteShader", None, u)
        self.glCreateProgram = _bind(gles, "glCreateProgram", u)
        self.glAttachShader = _bind(gles, "glAttachShader", None, u, u)
        self.glLinkProgram = _bind(gles, "glLinkProgram", None, u)
        self.glGetProgramiv = _bind(gles, "glGetProgramiv", None, u, u, ip)
        self.glGetProgramInfoLog = _bind(gles, "glGetProgramInfoLog", None, u, i, ip, p)
        self.glDeleteProgram = _bind(gles, "glDeleteProgram", None, u)
        self.glGetError = _bind(gles, "glGetError", u)


class _Context:
    """One EGL display + GLES 2 context, current on the thread that created it."""

    def __init__(self) -> None:
        gl = self.gl = _Gl()
        client = gl.eglQueryString(None, _EGL_EXTENSIONS) or b""
        if b"EGL_MESA_platform_surfaceless" not in client.split():
            raise DriverUnavailable(
                "the EGL library does not offer Mesa's surfaceless platform "
                f"(EGL_MESA_platform_surfaceless not among {client.decode(errors='replace')!r}); "
                f"{DRIVER_INSTALL_HINT}"
            )
        get_display = ctypes.CFUNCTYPE(
            ctypes.c_void_p, ctypes.c_uint, ctypes.c_void_p, ctypes.c_void_p
        )(gl.eglGetProcAddress(b"eglGetPlatformDisplayEXT"))
        self.display = get_display(_EGL_PLATFORM_SURFACELESS_MESA, None, None)
        major, minor = ctypes.c_int(), ctypes.c_int()
        if not self.display or not gl.eglInitialize(self.display, major, minor):
            raise DriverUnavailable(
                f"eglInitialize failed on the surfaceless platform (EGL error "
                f"0x{gl.eglGetError():04x}); {DRIVER_INSTALL_HINT}"
            )
        if not gl.eglBindAPI(_EGL_OPENGL_ES_API):
            raise DriverUnavailable(f"eglBindAPI(EGL_OPENGL_ES_API) failed; {DRIVER_INSTALL_HINT}")
        # EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which no surfaceless config has; 0 = any
        attribs = (ctypes.c_int * 5)(
            _EGL_RENDERABLE_TYPE, _EGL_OPENGL_ES2_BIT, _EGL_SURFACE_TYPE, 0, _EGL_NONE
        )
        config = ctypes.c_void_p()
        count = ctypes.c_int()
        if not gl.eglChooseConfig(self.display, attribs, ctypes.byref(config), 1, count) or (
            count.value < 1
        ):
            raise DriverUnavailable(
                f"no EGL config renders OpenGL ES 2 on the surfaceless platform; "
                f"{DRIVER_INSTALL_HINT}"
            )
        ctx_attribs = (ctypes.c_int * 3)(_EGL_CONTEXT_CLIENT_VERSION, 2, _EGL_NONE)
        self.context = gl.eglCreateContext(self.display, config, None, ctx_attribs)
        if not self.context:
            raise DriverUnavailable(
                f"eglCreateContext(EGL_CONTEXT_CLIENT_VERSION 2) failed (EGL error "
                f"0x{gl.eglGetError():04x}); {DRIVER_INSTALL_HINT}"
            )
        # EGL_KHR_surfaceless_context: current without a surface (shaders need no framebuffer)
        if not gl.eglMakeCurrent(self.display, None, None, self.context):
            raise DriverUnavailable(
                f"eglMakeCurrent without a surface failed (EGL error 0x{gl.eglGetError():04x}); "
                f"{DRIVER_INSTALL_HINT}"
            )
        self.info = DriverInfo(
            vendor=self._string(_GL_VENDOR),
            renderer=self._string(_GL_RENDERER),
            version=self._string(_GL_VERSION),
            shading_language_version=self._string(_GL_SHADING_LANGUAGE_VERSION),
        )

    def _string(self, name: int) -> str:
        raw = self.gl.glGetString(name)
        return raw.decode("utf-8", errors="replace") if raw else ""

    def _log(self, getiv: Callable[..., None], getlog: Callable[..., None], obj: int) -> str:
        length = ctypes.c_int()
        getiv(obj, _GL_INFO_LOG_LENGTH, length)
        size = min(max(length.value, 0), _LOG_LIMIT)
        if size <= 1:
            return ""
        buf = ctypes.create_string_buffer(size)
        written = ctypes.c_int()
        getlog(obj, size, written, buf)
        return buf.raw[: max(written.value, 0)].decode("utf-8", errors="replace").strip()

    def compile(self, stage: str, text: str) -> tuple[int, StageVerdict]:
        gl = self.gl
        shader = gl.glCreateShader(_GL_VERTEX_SHADER if stage == "vertex" else _GL_FRAGMENT_SHADER)
        data = text.encode("utf-8", errors="surrogateescape")
        strings = (ctypes.c_char_p * 1)(data)
        lengths = (ctypes.c_int * 1)(len(data))
        gl.glShaderSource(shader, 1, strings, lengths)
        gl.glCompileShader(shader)
        status = ctypes.c_int()
        gl.glGetShaderiv(shader, _GL_COMPILE_STATUS, status)
        log = self._log(gl.glGetShaderiv, gl.glGetShaderInfoLog, shader)
        return shader, StageVerdict(stage, bool(status.value), log)

    def check(self, vertex: str | None, fragment: str | None) -> DriverVerdict:
        gl = self.gl
        shaders: list[int] = []
        verdicts: dict[str, StageVerdict] = {}
        try:
            for stage, text in (("vertex", vertex), ("fragment", fragment)):
                if text is not None:
                    shader, verdict = self.compile(stage, text)
                    shaders.append(shader)
                    verdicts[stage] = verdict
            linked: bool | None = None
            link_log = ""
            if len(verdicts) == 2 and all(v.compiled for v in verdicts.values()):
                program = gl.glCreateProgram()
                try:
                    for shader in shaders:
                        gl.glAttachShader(program, shader)
                    gl.glLinkProgram(program)
                    status = ctypes.c_int()
                    gl.glGetProgramiv(program, _GL_LINK_STATUS, status)
                    linked = bool(status.value)
                    link_log = self._log(gl.glGetProgramiv, gl.glGetProgramInfoLog, program)
                finally:
                    gl.glDeleteProgram(program)
        finally:
            for shader in shaders:
                gl.glDeleteShader(shader)
        return DriverVerdict(
            self.info.describe(), verdicts.get("vertex"), verdicts.get("fragment"), linked, link_log
        )


class GlesDriver:
    """The driver's context, owned by one worker thread; every call is a batch sent to it.

    Use :func:`get_driver` rather than constructing one: a process needs a single context.
    Verdicts are cached by the exact stage texts.
    """

    def __init__(self) -> None:
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="andar-gles-driver")
        self._context: _Context | None = None
        self._cache: dict[tuple[str | None, str | None], DriverVerdict] = {}
        self._lock = threading.Lock()
        # create the context now, on the worker thread, so an unusable driver fails here
        self.info = self._call(self._open)

    def _open(self) -> DriverInfo:
        self._context = _Context()
        return self._context.info

    def _call(self, fn: Callable[[], T]) -> T:
        future: Future[T] = self._pool.submit(fn)
        return future.result()

    def check(self, vertex: str | None, fragment: str | None) -> DriverVerdict:
        """Compile ``vertex`` and/or ``fragment`` (exact texts) and link them when both compile."""
        return self.check_many([(vertex, fragment)])[0]

    def check_many(self, programs: Sequence[tuple[str | None, str | None]]) -> list[DriverVerdict]:
        """:meth:`check` for many programs in one round trip to the driver thread."""
        for vertex, fragment in programs:
            if vertex is None and fragment is None:
                raise ShaderError("the driver needs a vertex or a fragment shader to compile")
        with self._lock:
            todo = [p for p in dict.fromkeys(programs) if p not in self._cache]
        if todo:
            context = self._context
            assert context is not None  # set by _open in __init__
            results = self._call(lambda: [context.check(v, f) for v, f in todo])
            with self._lock:
                self._cache.update(zip(todo, results))
        with self._lock:
            return [self._cache[p] for p in programs]

    def clear_cache(self) -> None:
        with self._lock:
            self._cache.clear()


_driver_lock = threading.Lock()


@functools.lru_cache(maxsize=1)
def _driver_or_reason() -> GlesDriver | DriverUnavailable:
    try:
        return GlesDriver()
    except DriverUnavailable as exc:
        return exc


def get_driver() -> GlesDriver:
    """The process's :class:`GlesDriver` (created on first use).

    Raises
    ------
    DriverUnavailable
        When libEGL / libGLESv2 cannot be loaded or no GLES 2 context can be created; the
        message names the failing step and how to install the driver.
    """
    with _driver_lock:
        found = _driver_or_reason()
    if isinstance(found, DriverUnavailable):
        raise DriverUnavailable(str(found))
    return found


def clear_driver_cache() -> None:
    """Forget the driver's cached verdicts (without creating a driver)."""
    with _driver_lock:
        if _driver_or_reason.cache_info().currsize:
            found = _driver_or_reason()
            if isinstance(found, GlesDriver):
                found.clear_cache()


def driver_status() -> tuple[bool, str]:
    """(available, what) without raising: the driver's description, or why there is none."""
    try:
        return True, get_driver().info.describe()
    except DriverUnavailable as exc:
        return False, str(exc)
