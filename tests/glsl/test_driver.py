"""The real OpenGL ES driver (EGL surfaceless + libGLESv2 through ctypes): verdicts and logs,
batches and caching, thread isolation, and a clear message when there is no driver. These run
on the machine's Mesa for real (CI has it); without it they fail with the install hint."""

from __future__ import annotations

import ctypes
import threading

import pytest

from andar_py.glsl import driver as driver_module
from andar_py.glsl.driver import (
    DRIVER_INSTALL_HINT,
    DriverUnavailable,
    DriverVerdict,
    GlesDriver,
    StageVerdict,
)
from andar_py.glsl.source import ShaderSource
from andar_py.glsl.validate import validate_sources
from andar_py.glsl.verdicts import DRIVER_COMPARABLE, OWNER, VerdictSource, compare
from andar_py.profiles.rules import Rule, Scope

from .conftest import require_gles_driver

VS = "attribute vec4 p;\nvarying float v;\nvoid main() { v = p.x; gl_Position = p; }\n"
FS = "precision mediump float;\nvarying float v;\nvoid main() { gl_FragColor = vec4(v); }\n"


def test_the_driver_is_an_opengl_es_context_that_compiles_es_100():
    d = require_gles_driver()
    assert "OpenGL ES" in d.info.version
    verdict = d.check(VS, FS)
    assert verdict.ok and verdict.outcome == "pass" and verdict.linked is True


def test_a_compile_error_comes_back_with_the_drivers_log():
    d = require_gles_driver()
    verdict = d.check(
        VS, "precision mediump float;\nvoid main() { float x = 1; gl_FragColor = vec4(x); }\n"
    )
    assert verdict.outcome == "compile_fail" and verdict.linked is None
    assert verdict.fragment is not None and not verdict.fragment.compiled
    assert "int" in verdict.fragment.log and "float" in verdict.fragment.log


def test_a_link_error_comes_back_with_the_link_log():
    d = require_gles_driver()
    verdict = d.check(
        VS, FS.replace("varying float v", "varying vec2 v").replace("vec4(v)", "vec4(v, v)")
    )
    assert verdict.outcome == "link_fail" and verdict.link_log


def test_one_stage_is_compiled_without_linking():
    d = require_gles_driver()
    verdict = d.check(None, FS)
    assert verdict.vertex is None and verdict.linked is None and verdict.ok


def test_many_programs_go_in_one_batch_and_repeats_come_from_the_cache():
    d = require_gles_driver()
    programs = [(VS, FS + "\n" * i) for i in range(20)]
    first = d.check_many(programs)
    assert [v.ok for v in first] == [True] * 20
    assert d.check_many(programs) == first


def test_the_drivers_context_is_never_current_on_the_callers_thread():
    d = require_gles_driver()
    egl = ctypes.CDLL("libEGL.so.1")
    egl.eglGetCurrentContext.restype = ctypes.c_void_p
    seen = []
    before = egl.eglGetCurrentContext()  # e.g. a moderngl context another test left current

    def worker() -> None:
        d.check(VS, FS + "// " + threading.current_thread().name)
        seen.append(egl.eglGetCurrentContext())

    threads = [threading.Thread(target=worker) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    d.check(VS, FS + "// main thread")
    assert seen == [None, None, None]
    assert egl.eglGetCurrentContext() == before


def test_missing_libraries_raise_driver_unavailable_with_the_install_hint(monkeypatch):
    monkeypatch.setattr(
        driver_module,
        "_load",
        lambda names, what: (_ for _ in ()).throw(
            DriverUnavailable(f"cannot load {what} (no such file); {DRIVER_INSTALL_HINT}")
        ),
    )
    with pytest.raises(DriverUnavailable, match=r"cannot load libEGL.*apt-get install"):
        GlesDriver()


def test_driver_status_reports_the_reason_instead_of_raising(monkeypatch):
    reason = DriverUnavailable(f"no EGL here; {DRIVER_INSTALL_HINT}")
    monkeypatch.setattr(driver_module, "_driver_or_reason", lambda: reason)
    available, what = driver_module.driver_status()
    assert not available and "no EGL here" in what and "--no-driver" in what
    with pytest.raises(DriverUnavailable, match="no EGL here"):
        driver_module.get_driver()


# --------------------------------------------------------------------------- verdicts


def test_every_validator_rule_has_one_owner_and_the_driver_is_compared_on_the_language_only():
    assert set(OWNER) == {r for r in Rule if r.scope is not Scope.GL}
    assert OWNER[Rule.GLSLANG] is VerdictSource.GLSLANG
    assert OWNER[Rule.INVARIANCE] is VerdictSource.PROJECT
    assert OWNER[Rule.UNIFORM_PACKING] is VerdictSource.PROJECT
    assert Rule.LOOP not in DRIVER_COMPARABLE and Rule.INDEX not in DRIVER_COMPARABLE
    assert not any(r.scope is Scope.SHADER for r in DRIVER_COMPARABLE)


def _report(vs: str, fs: str, profile: str = "es2-minimum"):
    return validate_sources(
        ShaderSource.from_text(vs, "vertex", "a.vert"),
        ShaderSource.from_text(fs, "fragment", "a.frag"),
        profile,
        driver=True,
    )


def test_agreeing_verdicts_have_no_disagreement():
    require_gles_driver()
    report = _report(VS, FS)
    assert report.driver is not None and report.driver.ok and report.disagreements == ()


def test_appendix_a_and_device_limits_are_not_disagreements():
    require_gles_driver()
    loop = (
        "precision mediump float;\nuniform int n;\nvarying float v;\n"
        "void main() { float s = 0.0; for (int i = 0; i < n; i++) s += v; gl_FragColor = "
        "vec4(s); }\n"
    )
    report = _report(VS, loop)
    assert not report.ok and report.driver is not None and report.driver.ok
    assert report.disagreements == ()
    highp = FS.replace("precision mediump float", "precision highp float")
    report = _report(VS, highp, "es2-minimum")
    assert {d.rule for d in report.errors} == {"fragment_highp"} and report.disagreements == ()


def test_a_language_verdict_the_driver_does_not_share_is_flagged_with_both_sides():
    require_gles_driver()
    # GLSL ES 1.00 section 4.2.2 lets a body declaration hide a parameter; Mesa applies the
    # GLSL ES 3.00 rule and rejects it: whichever it does, the flag follows the two verdicts
    fs = (
        "precision mediump float;\nvarying float v;\nfloat f(float x) { float x = 2.0; return "
        "x; }\n"
        "void main() { gl_FragColor = vec4(f(v)); }\n"
    )
    report = _report(VS, fs)
    assert report.ok and report.driver is not None
    assert bool(report.disagreements) == (not report.driver.ok)
    for d in report.disagreements:
        assert (d.stage, d.validator, d.driver) == ("fragment", "compiles", "does not compile")


def _verdict(fragment_ok: bool, linked: bool | None, log: str = "") -> DriverVerdict:
    return DriverVerdict(
        "test driver",
        StageVerdict("vertex", True, ""),
        StageVerdict("fragment", fragment_ok, log),
        linked,
        "link failed" if linked is False else "",
    )


def test_compare_flags_a_compile_verdict_on_either_side_and_names_the_reason():
    passing = _report(VS, FS)
    (d,) = compare(passing, _verdict(False, None, "0:3: error: something"))
    assert (d.stage, d.validator, d.driver) == ("fragment", "compiles", "does not compile")
    assert d.detail == "driver log: 0:3: error: something"
    failing = _report(VS, FS.replace("vec4(v)", "vec4(v, v, v, v, v)"))
    (d,) = compare(failing, _verdict(True, True))
    assert (d.validator, d.driver) == ("does not compile", "compiles")
    assert d.detail.startswith("glslang: ")


def test_compare_flags_a_link_verdict_only_when_both_stages_compile():
    passing = _report(VS, FS)
    (d,) = compare(passing, _verdict(True, False))
    assert (d.stage, d.validator, d.driver) == ("program", "links", "does not link")
    linking = _report(
        VS.replace("invariant", ""), FS.replace("varying float v", "invariant varying float v")
    )
    assert not linking.ok and linking.outcome == "link_fail"
    assert compare(linking, _verdict(True, False)) == ()
    (d,) = compare(linking, _verdict(True, True))
    assert (d.validator, d.driver) == ("does not link", "links") and d.detail.startswith(
        "invariance"
    )


def test_each_source_gives_its_own_verdict():
    from andar_py.glsl.verdicts import by_source

    loop = (
        "precision mediump float;\nuniform int n;\nvarying float v;\nvoid main() { float s = 0.0;"
        " for (int i = 0; i < n; i++) s += v; gl_FragColor = vec4(s); }\n"
    )
    report = _report(VS.replace("varying float v", "invariant varying float v"), loop)
    # Appendix A is glslang's (a compile error), invariance the project's (a link error)
    assert by_source(report) == {
        "glslang": "compile_fail",
        "project": "link_fail",
        "driver": report.driver.outcome,
    }
    assert report.driver.outcome == "link_fail"  # the driver sees the invariance, not the loop
