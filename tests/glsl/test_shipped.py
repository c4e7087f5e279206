"""Every shipped program × variant must validate on every profile where it applies."""

from __future__ import annotations

import pytest

from andar_py.device import load_profile, profile_names
from andar_py.glsl import analyze_program, load_source
from andar_py.glsl.source import MANIFEST_PATH, load_manifest


def _cases() -> list[tuple[str, str, dict[str, str], tuple[str, ...], str]]:
    if not MANIFEST_PATH.is_file():
        # Fail loudly (not skip): the shaders ship with their manifest.
        return [("<missing glsl_es/programs.yaml>", "", {}, (), "")]
    cases = []
    for program, entry in load_manifest()["programs"].items():
        for variant in entry["variants"]:
            for device in profile_names():
                cases.append(
                    (
                        program,
                        entry["vertex"] + "|" + entry["fragment"],
                        variant["defines"],
                        tuple(variant["requires"]),
                        device,
                    )
                )
    return cases


def _id(case) -> str:
    program, _, defines, _, device = case
    flags = ",".join(f"{k}={v}" for k, v in sorted(defines.items())) or "default"
    return f"{program}[{flags}]@{device}"


@pytest.mark.parametrize("case", _cases(), ids=_id)
def test_shipped_program_variant_validates_on_profile(case):
    _program, files, defines, requires, device = case
    assert MANIFEST_PATH.is_file(), f"{MANIFEST_PATH} is missing: the shaders ship without it"
    profile = load_profile(device)
    vertex_name, fragment_name = files.split("|")
    vs = load_source(vertex_name, defines, profile=profile)
    fs = load_source(fragment_name, defines, profile=profile)
    if not all(profile.has_extension(r) for r in requires):
        return  # not applicable on this profile (the renderer uses another variant)
    report = analyze_program(vs, fs, profile)
    assert report.ok, "\n".join(d.format() for d in report.diagnostics)
    limits = profile.limits
    assert report.varying_vectors <= limits["MAX_VARYING_VECTORS"]
    assert report.uniform_vectors["vertex"] <= limits["MAX_VERTEX_UNIFORM_VECTORS"]
    assert report.uniform_vectors["fragment"] <= limits["MAX_FRAGMENT_UNIFORM_VECTORS"]
    assert report.samplers["combined"] <= limits["MAX_COMBINED_TEXTURE_IMAGE_UNITS"]
    assert report.cycles_per_fragment > 0


def test_every_program_has_a_variant_for_every_profile():
    for program, entry in load_manifest()["programs"].items():
        for device in profile_names():
            profile = load_profile(device)
            assert any(
                all(profile.has_extension(r) for r in v["requires"]) for v in entry["variants"]
            ), f"program {program!r} has no variant usable on {device!r}"


def test_shipped_shaders_keep_version_100_on_line_1_as_house_style():
    # house style for the project's own files only: a user's shader without #version is
    # GLSL ES 1.00 (section 3.4) and validates as such
    from glsl_es import SHADER_DIR

    shaders = sorted([*SHADER_DIR.glob("*.vert"), *SHADER_DIR.glob("*.frag")])
    assert len(shaders) >= 10
    for path in shaders:
        assert path.read_text(encoding="utf-8").split("\n", 1)[0].strip() == "#version 100", path
