"""Validating every shipped shader on every device profile (glslang in parallel).

Each round starts cold (source and result caches cleared) and checks every program ×
variant of glsl_es/programs.yaml on every profile where it applies: one
``glslangValidator -l -i`` per program and profile, on a thread pool. The serial run is
measured in the same session so the parallel speed-up is a ratio, not a fixed time.
"""

from __future__ import annotations

from andar_py.device import load_profile, profile_names
from andar_py.glsl import analyze_program, load_source
from andar_py.glsl import source as glsl_source
from andar_py.glsl import validate as glsl_validate
from andar_py.glsl.source import load_manifest


def _jobs():
    manifest = load_manifest()
    jobs = []
    for name in profile_names():
        profile = load_profile(name)
        for entry in manifest["programs"].values():
            for variant in entry["variants"]:
                if not all(profile.has_extension(r) for r in variant["requires"]):
                    continue

                def job(entry=entry, variant=variant, profile=profile):
                    vs = load_source(entry["vertex"], variant["defines"], profile=profile)
                    fs = load_source(entry["fragment"], variant["defines"], profile=profile)
                    return analyze_program(vs, fs, profile)

                jobs.append(job)
    return jobs


def _validate_all(max_workers: int | None):
    glsl_validate.clear_cache()
    glsl_source.clear_cache()
    return glsl_validate.validate_many(_jobs(), max_workers=max_workers)


def _check(reports):
    assert len(reports) >= 5 * 6  # every program on every profile at least once
    bad = [d.format() for r in reports for d in r.diagnostics if d.severity == "error"]
    assert not bad, bad
    assert all(r.ok and r.cycles_per_fragment > 0 for r in reports)


def test_validate_every_shipped_shader_on_every_profile(benchmark):
    reports = benchmark.pedantic(_validate_all, args=(None,), rounds=3, iterations=1)
    _check(reports)


def test_validate_every_shipped_shader_serially(benchmark):
    reports = benchmark.pedantic(_validate_all, args=(1,), rounds=2, iterations=1)
    _check(reports)


def test_cached_analysis_is_free_for_the_device_context(benchmark):
    # DeviceContext calls analyze_program on every program it creates: a warm cache hit
    _validate_all(None)
    jobs = _jobs()
    reports = benchmark(lambda: [job() for job in jobs])
    _check(reports)
