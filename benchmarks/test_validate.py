"""Shader validation: every shipped program on every profile, and a 1,000-program corpus.

Each round starts cold — the source, lexer, glslang, driver-verdict and report caches are
cleared (the driver's EGL context stays, as it does through one ``andar validate`` run) — and
validates in one batch, as ``andar validate`` does: glslang runs once per batch of stages (a
stage that reads no ``gl_Max*`` constant compiles once for every profile), batches in parallel,
and the driver compiles every program in one round trip to its thread.

* shipped: every program × variant of ``glsl_es/programs.yaml`` on every profile where it
  applies (84 programs), with and without the real driver, and one program at a time (the
  pre-batching way) in the same session so that batching's gain is a ratio;
* corpus: the first 1,000 dEQP GLES2 cases of ``tests/glsl/deqp/`` (2,000 shaders) with the
  driver; the output is checked against dEQP's expectations;
* cached: the ``analyze_program`` calls a ``DeviceContext`` makes, warm.

Every benchmark asserts its reports are right; times are recorded, never compared with a
fixed number of milliseconds (the README states what a user measures).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from andar_py.glsl import analyze_program, load_source, validate_programs, validate_sources
from andar_py.glsl import lexer as glsl_lexer
from andar_py.glsl import source as glsl_source
from andar_py.glsl import validate as glsl_validate
from andar_py.glsl.deqp import agreement, judge, parse_file
from andar_py.glsl.driver import get_driver
from andar_py.glsl.source import ShaderSource, load_manifest
from andar_py.profiles import load_profile, profile_names

DEQP = Path(__file__).resolve().parents[1] / "tests" / "glsl" / "deqp"
CORPUS_PROGRAMS = 1000


def _cold() -> None:
    glsl_validate.clear_cache()
    glsl_source.clear_cache()
    glsl_lexer.lex.cache_clear()


def _shipped():
    manifest = load_manifest()
    programs = []
    for name in profile_names():
        profile = load_profile(name)
        for entry in manifest["programs"].values():
            for variant in entry["variants"]:
                if all(profile.has_extension(r) for r in variant["requires"]):
                    programs.append((entry, variant["defines"], profile))
    return programs


def _load(programs):
    return [
        (
            load_source(entry["vertex"], defines, profile=profile),
            load_source(entry["fragment"], defines, profile=profile),
            profile,
        )
        for entry, defines, profile in programs
    ]


def _batched(driver: bool):
    _cold()
    return validate_programs(_load(_shipped()), driver=driver)


def _one_at_a_time():
    _cold()
    return [validate_sources(v, f, p) for v, f, p in _load(_shipped())]


def _check(reports, driver: bool):
    assert len(reports) == 84  # every applicable program x variant x profile
    bad = [d.format() for r in reports for d in r.errors]
    assert not bad, bad
    assert all(r.ok and r.cycles_per_fragment > 0 for r in reports)
    if driver:
        assert all(r.driver is not None and r.driver.ok for r in reports)
        assert not any(r.disagreements for r in reports)


def test_validate_every_shipped_program_on_every_profile(benchmark):
    reports = benchmark.pedantic(_batched, args=(False,), rounds=3, iterations=1)
    _check(reports, driver=False)


def test_validate_every_shipped_program_with_the_driver(benchmark):
    get_driver()  # the context is made once per process, as in one `andar validate` run
    reports = benchmark.pedantic(_batched, args=(True,), rounds=3, iterations=1)
    _check(reports, driver=True)


def test_validate_every_shipped_program_one_at_a_time(benchmark):
    reports = benchmark.pedantic(_one_at_a_time, rounds=2, iterations=1)
    _check(reports, driver=False)


def _corpus():
    cases = [case for path in sorted(DEQP.glob("*.test")) for case in parse_file(path)]
    cases = cases[:CORPUS_PROGRAMS]
    profile = dataclasses.replace(
        load_profile("es2-minimum"), name="es2-minimum+highp", fragment_highp=True
    )
    jobs = []
    for case in cases:
        vs, fs = case.program()
        jobs.append(
            (
                ShaderSource.from_text(vs, "vertex", f"{case.full_name}.vert"),
                ShaderSource.from_text(fs, "fragment", f"{case.full_name}.frag"),
                profile,
            )
        )
    return cases, jobs


def test_validate_a_1000_program_corpus_with_the_driver(benchmark):
    cases, jobs = _corpus()
    get_driver()

    def run():
        _cold()
        return validate_programs(jobs, driver=True)

    reports = benchmark.pedantic(run, rounds=1, iterations=1)
    assert len(reports) == CORPUS_PROGRAMS
    result = agreement(judge(c, r.outcome) for c, r in zip(cases, reports))
    assert result.rate >= 0.99, result.summary()
    assert all(r.driver is not None for r in reports)
    benchmark.extra_info["programs"] = len(reports)
    benchmark.extra_info["shaders"] = 2 * len(reports)
    benchmark.extra_info["agreement"] = result.summary()


def test_cached_analysis_is_free_for_the_device_context(benchmark):
    # DeviceContext calls analyze_program on every program it creates: a warm cache hit
    programs = _load(_shipped())
    _cold()
    validate_programs(programs)
    reports = benchmark(lambda: [analyze_program(v, f, p) for v, f, p in programs])
    _check(reports, driver=False)
